//! The grammar's field and node-kind ids, looked up once.

use super::*;

pub(crate) type FieldId = std::num::NonZeroU16;

/// The grammar's field ids, looked up once (by-name lookups compare strings).
pub(crate) struct Fields {
    pub argument: FieldId,
    pub arguments: FieldId,
    pub body: FieldId,
    pub dof: FieldId,
    pub element: FieldId,
    pub end: FieldId,
    pub function: FieldId,
    pub kind: FieldId,
    pub left: FieldId,
    pub lower: FieldId,
    pub member: FieldId,
    pub name: FieldId,
    pub object: FieldId,
    pub operand: FieldId,
    pub operator: FieldId,
    pub pose: FieldId,
    pub right: FieldId,
    pub source: FieldId,
    pub target: FieldId,
    pub termination: FieldId,
    pub unit: FieldId,
    pub upper: FieldId,
    pub value: FieldId,
}

pub(crate) fn fields() -> &'static Fields {
    static FIELDS: std::sync::OnceLock<Fields> = std::sync::OnceLock::new();
    FIELDS.get_or_init(|| {
        let language = crate::language();
        let id = |name: &str| {
            language
                .field_id_for_name(name)
                .unwrap_or_else(|| panic!("grammar has no field `{name}`"))
        };
        Fields {
            argument: id("argument"),
            arguments: id("arguments"),
            body: id("body"),
            dof: id("dof"),
            element: id("element"),
            end: id("end"),
            function: id("function"),
            kind: id("kind"),
            left: id("left"),
            lower: id("lower"),
            member: id("member"),
            name: id("name"),
            object: id("object"),
            operand: id("operand"),
            operator: id("operator"),
            pose: id("pose"),
            right: id("right"),
            source: id("source"),
            target: id("target"),
            termination: id("termination"),
            unit: id("unit"),
            upper: id("upper"),
            value: id("value"),
        }
    })
}

/// The grammar's node kinds that lowering dispatches on, looked up once
/// (comparing `kind_id`s is cheaper than comparing `kind()` strings).
pub(crate) struct Kinds {
    pub(crate) identifier: u16,
    pub(crate) comment: u16,
    pub(crate) unit: u16,
    pub(crate) transpose: u16,
    pub(crate) pose_literal: u16,
    pub(crate) termination_clause: u16,
    pub(crate) frame_declaration: u16,
    pub(crate) edge_declaration: u16,
    pub(crate) relation_item: u16,
    pub(crate) termination_item: u16,
    pub(crate) overall_condition_item: u16,
    /// The sections in the order of [`SECTION_ORDER`].
    pub(crate) sections: [u16; 6],
    pub(crate) binary_constraint: u16,
    pub(crate) not_constraint: u16,
    pub(crate) parenthesized_constraint: u16,
    pub(crate) fixed_constraint: u16,
    pub(crate) start_constraint: u16,
    pub(crate) goal_constraint: u16,
    pub(crate) interpolation_constraint: u16,
    pub(crate) comparison_constraint: u16,
    pub(crate) range_constraint: u16,
    pub(crate) track_constraint: u16,
    pub(crate) number_literal: u16,
    pub(crate) pi_literal: u16,
    pub(crate) vector_literal: u16,
    pub(crate) parenthesized_expression: u16,
    pub(crate) unary_expression: u16,
    pub(crate) binary_expression: u16,
    pub(crate) call_expression: u16,
    pub(crate) member_expression: u16,
    pub(crate) end_condition: u16,
    pub(crate) condition_reference: u16,
    pub(crate) not_condition: u16,
    pub(crate) parenthesized_condition: u16,
    pub(crate) binary_condition: u16,
}

pub(crate) fn kinds() -> &'static Kinds {
    static KINDS: std::sync::OnceLock<Kinds> = std::sync::OnceLock::new();
    KINDS.get_or_init(|| {
        let language = crate::language();
        let id = |name: &str| match language.id_for_node_kind(name, true) {
            0 => panic!("grammar has no node kind `{name}`"),
            id => id,
        };
        Kinds {
            identifier: id("identifier"),
            comment: id("comment"),
            unit: id("unit"),
            transpose: id("transpose"),
            pose_literal: id("pose_literal"),
            termination_clause: id("termination_clause"),
            frame_declaration: id("frame_declaration"),
            edge_declaration: id("edge_declaration"),
            relation_item: id("relation_item"),
            termination_item: id("termination_item"),
            overall_condition_item: id("overall_condition_item"),
            sections: SECTION_ORDER.map(id),
            binary_constraint: id("binary_constraint"),
            not_constraint: id("not_constraint"),
            parenthesized_constraint: id("parenthesized_constraint"),
            fixed_constraint: id("fixed_constraint"),
            start_constraint: id("start_constraint"),
            goal_constraint: id("goal_constraint"),
            interpolation_constraint: id("interpolation_constraint"),
            comparison_constraint: id("comparison_constraint"),
            range_constraint: id("range_constraint"),
            track_constraint: id("track_constraint"),
            number_literal: id("number_literal"),
            pi_literal: id("pi_literal"),
            vector_literal: id("vector_literal"),
            parenthesized_expression: id("parenthesized_expression"),
            unary_expression: id("unary_expression"),
            binary_expression: id("binary_expression"),
            call_expression: id("call_expression"),
            member_expression: id("member_expression"),
            end_condition: id("end_condition"),
            condition_reference: id("condition_reference"),
            not_condition: id("not_condition"),
            parenthesized_condition: id("parenthesized_condition"),
            binary_condition: id("binary_condition"),
        }
    })
}
