//! Lowering of the tree-sitter tree into the typed [`ast`](crate::ast).
//!
//! Lowering never fails: what did not parse becomes `None`/`Missing` in the
//! tree, and the reasons are reported by [`crate::errors`]. Checks that need
//! the structure but no names (section order, pose arity, matching
//! interpolation keywords) are made here.
//!
//! Cost: every step through a tree-sitter tree goes through its C API (a
//! cursor move costs several hundred instructions), so the walk asks for as
//! little as it can. Node kinds are compared by id, child lookups by field
//! share one cursor, and nodes without a syntax error take shortcuts: their
//! children stand where the grammar puts them (positions instead of field
//! lookups), a number literal without a unit is its own text, and a pose of
//! plain numbers is read from the text. `tests` checks the shortcuts against
//! the general path.

use coplan_diagnostics::{Diagnostic, Span};
use tree_sitter::{Node, TreeCursor};

use crate::ast::*;
use crate::codes;

/// Order of the sections (LANGUAGE.md §2).
const SECTION_ORDER: [&str; 6] = [
    "task_section",
    "environment_section",
    "graph_section",
    "relations_section",
    "global_constraint_section",
    "termination_conditions_section",
];

fn section_keyword(kind: &str) -> &'static str {
    match kind {
        "task_section" => "TASK",
        "environment_section" => "ENVIRONMENT",
        "graph_section" => "GRAPH",
        "relations_section" => "RELATIONS",
        "global_constraint_section" => "GLOBAL_CONSTRAINT",
        _ => "TERMINATION_CONDITIONS",
    }
}

type FieldId = std::num::NonZeroU16;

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
    identifier: u16,
    comment: u16,
    unit: u16,
    transpose: u16,
    pose_literal: u16,
    termination_clause: u16,
    frame_declaration: u16,
    edge_declaration: u16,
    relation_item: u16,
    termination_item: u16,
    overall_condition_item: u16,
    /// The sections in the order of [`SECTION_ORDER`].
    sections: [u16; 6],
    binary_constraint: u16,
    not_constraint: u16,
    parenthesized_constraint: u16,
    fixed_constraint: u16,
    start_constraint: u16,
    goal_constraint: u16,
    interpolation_constraint: u16,
    comparison_constraint: u16,
    range_constraint: u16,
    track_constraint: u16,
    number_literal: u16,
    pi_literal: u16,
    vector_literal: u16,
    parenthesized_expression: u16,
    unary_expression: u16,
    binary_expression: u16,
    call_expression: u16,
    member_expression: u16,
    end_condition: u16,
    condition_reference: u16,
    not_condition: u16,
    parenthesized_condition: u16,
    binary_condition: u16,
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

pub(crate) fn span(node: Node<'_>) -> Span {
    Span::new(node.start_byte(), node.end_byte())
}

/// True for the reserved words of [`crate::builtins::KEYWORDS`].
fn is_keyword(text: &str) -> bool {
    // Every keyword is upper-case ASCII with underscores: most names fail this
    // test at their first lower-case letter or digit.
    text.len() >= 2
        && text.bytes().all(|b| b.is_ascii_uppercase() || b == b'_')
        && crate::builtins::is_reserved(text)
}

/// The first token of `node` (where a `nesting-too-deep` report points: the
/// construct itself may span the rest of the file). Only a few steps down:
/// beyond that, the start of the node.
fn first_token(node: Node<'_>) -> Span {
    let mut n = node;
    for _ in 0..16 {
        match n.child(0) {
            Some(c) => n = c,
            None => return span(n),
        }
    }
    Span::empty(node.start_byte())
}

/// A chain's first operand and steps: a chain is taken apart (its steps
/// continue), anything else is the first operand of a new chain.
fn split_chain(e: Expr) -> (Box<Expr>, Vec<BinaryStep>) {
    match e.kind {
        ExprKind::Binary { first, rest } => (first, rest),
        kind => (Box::new(Expr { kind, span: e.span }), Vec::new()),
    }
}

/// The n-ary `AND`/`OR` nodes of constraints and termination conditions.
trait Junction: Sized {
    /// `Some(true)` for an `AND` list, `Some(false)` for an `OR` list.
    fn junction(&self) -> Option<bool>;
    /// A list of `items` under `and`, ending at `span`.
    fn join(items: Vec<Self>, and: bool, span: Span) -> Self;
    /// The list's items.
    fn items(&mut self) -> Option<&mut Vec<Self>>;
    fn span_mut(&mut self) -> &mut Span;
    fn missing() -> Self;
}

/// Adds the next operand of a chain (read bottom-up from its left spine) to
/// `acc`: it joins the list of the same operator; a change of operator
/// (`a AND b OR c`) puts the list so far into a new node, which is one more
/// level of nesting (the return value).
fn join<T: Junction>(acc: &mut T, and: bool, right: T, span: Span) -> bool {
    let current = acc.junction();
    if current == Some(and) {
        if let Some(items) = acc.items() {
            items.push(right);
        }
        *acc.span_mut() = span;
        return false;
    }
    let left = std::mem::replace(acc, T::missing());
    *acc = T::join(vec![left, right], and, span);
    current.is_some()
}

impl Junction for Constraint {
    fn junction(&self) -> Option<bool> {
        match self.kind {
            ConstraintKind::And(_) => Some(true),
            ConstraintKind::Or(_) => Some(false),
            _ => None,
        }
    }

    fn join(items: Vec<Self>, and: bool, span: Span) -> Self {
        let kind = if and {
            ConstraintKind::And(items)
        } else {
            ConstraintKind::Or(items)
        };
        Constraint { kind, span }
    }

    fn items(&mut self) -> Option<&mut Vec<Self>> {
        match &mut self.kind {
            ConstraintKind::And(items) | ConstraintKind::Or(items) => Some(items),
            _ => None,
        }
    }

    fn span_mut(&mut self) -> &mut Span {
        &mut self.span
    }

    fn missing() -> Self {
        Constraint {
            kind: ConstraintKind::Missing,
            span: Span::default(),
        }
    }
}

impl Junction for Overall {
    fn junction(&self) -> Option<bool> {
        match self.kind {
            OverallKind::And(_) => Some(true),
            OverallKind::Or(_) => Some(false),
            _ => None,
        }
    }

    fn join(items: Vec<Self>, and: bool, span: Span) -> Self {
        let kind = if and {
            OverallKind::And(items)
        } else {
            OverallKind::Or(items)
        };
        Overall { kind, span }
    }

    fn items(&mut self) -> Option<&mut Vec<Self>> {
        match &mut self.kind {
            OverallKind::And(items) | OverallKind::Or(items) => Some(items),
            _ => None,
        }
    }

    fn span_mut(&mut self) -> &mut Span {
        &mut self.span
    }

    fn missing() -> Self {
        Overall {
            kind: OverallKind::Missing,
            span: Span::default(),
        }
    }
}

pub(crate) struct Lowerer<'a, 't> {
    pub text: &'a str,
    pub diagnostics: Vec<Diagnostic>,
    /// The one cursor of the walk: every child lookup resets it to the node
    /// it reads (no cursor is allocated per node).
    cursor: TreeCursor<'t>,
    /// Child nodes of the constructs being lowered (a stack: each call
    /// pushes the children it needs and truncates back before returning).
    scratch: Vec<Node<'t>>,
    /// Take the shortcuts for nodes without syntax errors (positions instead
    /// of field lookups, numeric poses read from the text). Off only in the
    /// test that checks them against the general path.
    fast: bool,
    /// Nesting levels above the construct being lowered (see [`MAX_NESTING`]).
    depth: usize,
    /// How many constructs were too deep (reported up to [`MAX_DEPTH_REPORTS`]).
    too_deep: usize,
    /// Counts the constructs entered; a construct too deep is reported
    /// unless the last report was made since the last entry (it is then a
    /// sibling of the construct reported, under the same parent).
    entered: usize,
    reported_at: Option<usize>,
}

/// At most this many `nesting-too-deep` diagnostics per file: each names
/// one place, and a generated file can have thousands.
const MAX_DEPTH_REPORTS: usize = 8;

/// The kinds of nested constructs, for the `nesting-too-deep` message.
#[derive(Clone, Copy)]
enum Nested {
    Expression,
    Constraint,
    Condition,
}

impl<'a, 't> Lowerer<'a, 't> {
    pub fn new(text: &'a str, root: Node<'t>) -> Self {
        Lowerer {
            text,
            diagnostics: Vec::new(),
            cursor: root.walk(),
            scratch: Vec::new(),
            fast: true,
            depth: 0,
            too_deep: 0,
            entered: 0,
            reported_at: None,
        }
    }

    fn text(&self, node: Node<'_>) -> &'a str {
        self.text
            .get(node.start_byte()..node.end_byte())
            .unwrap_or("")
    }

    /// The first child of `node` under each of `wanted` (as
    /// `child_by_field_id` would find them), in one pass over the children.
    fn find_fields<const N: usize>(
        &mut self,
        node: Node<'t>,
        wanted: [FieldId; N],
    ) -> [Option<Node<'t>>; N] {
        let mut found = [None; N];
        let cursor = &mut self.cursor;
        cursor.reset(node);
        if cursor.goto_first_child() {
            loop {
                if let Some(field) = cursor.field_id() {
                    for (slot, want) in found.iter_mut().zip(wanted) {
                        if want == field && slot.is_none() {
                            *slot = Some(cursor.node());
                        }
                    }
                }
                if !cursor.goto_next_sibling() {
                    break;
                }
            }
        }
        found
    }

    /// Children `indices` of `node` if it has no syntax error and exactly
    /// `count` children. The grammar then fixes what stands where (a comment
    /// among the children changes the count), so positions stand in for
    /// field lookups, each of which walks the children again.
    fn at<const N: usize>(
        &self,
        node: Node<'t>,
        count: usize,
        indices: [usize; N],
    ) -> Option<[Option<Node<'t>>; N]> {
        if !self.fast || node.child_count() != count || node.has_error() {
            return None;
        }
        Some(indices.map(|i| node.child(i)))
    }

    /// Whether `node` is a unit.
    fn is_unit(node: Option<Node<'_>>) -> bool {
        node.is_some_and(|u| u.kind_id() == kinds().unit)
    }

    /// The first child of `node` under `field`.
    fn find_field(&mut self, node: Node<'t>, field: FieldId) -> Option<Node<'t>> {
        let [found] = self.find_fields(node, [field]);
        found
    }

    /// Pushes the children of `node` under `field` (all of them, in order) on
    /// the scratch stack; returns where they start.
    fn push_field_children(&mut self, node: Node<'t>, field: FieldId) -> usize {
        let start = self.scratch.len();
        let cursor = &mut self.cursor;
        cursor.reset(node);
        if cursor.goto_first_child() {
            loop {
                if cursor.field_id() == Some(field) {
                    self.scratch.push(cursor.node());
                }
                if !cursor.goto_next_sibling() {
                    break;
                }
            }
        }
        start
    }

    /// Pushes the items of a list (`field` of `node`: the elements of a pose
    /// or vector, the arguments of a call, the poses of an interpolation) on
    /// the scratch stack; returns where they start. Without a syntax error the
    /// items are the named children other than comments (and, for `pose`, the
    /// interpolation's keywords); otherwise the field decides.
    fn push_items(&mut self, node: Node<'t>, field: FieldId) -> usize {
        if !self.fast || node.has_error() {
            return self.push_field_children(node, field);
        }
        let start = self.scratch.len();
        let k = kinds();
        let poses = field == fields().pose;
        // One cursor pass (`named_child(i)` walks the children from the
        // first each time: quadratic in a long list).
        let cursor = &mut self.cursor;
        cursor.reset(node);
        if cursor.goto_first_child() {
            loop {
                let child = cursor.node();
                let id = child.kind_id();
                let item = if poses {
                    id == k.pose_literal
                } else {
                    id != k.comment && id != k.transpose
                };
                if child.is_named() && item {
                    self.scratch.push(child);
                }
                if !cursor.goto_next_sibling() {
                    break;
                }
            }
        }
        start
    }

    /// Pushes the named children of `node` of kind `kind` on the scratch
    /// stack; returns where they start.
    fn push_named_children(&mut self, node: Node<'t>, kind: Option<u16>) -> usize {
        let start = self.scratch.len();
        let cursor = &mut self.cursor;
        cursor.reset(node);
        if cursor.goto_first_child() {
            loop {
                let child = cursor.node();
                if child.is_named() && kind.is_none_or(|k| child.kind_id() == k) {
                    self.scratch.push(child);
                }
                if !cursor.goto_next_sibling() {
                    break;
                }
            }
        }
        start
    }

    /// Whether a construct entered at the current depth lies too deep; if so
    /// it is reported (at its first token) and left out of the tree.
    fn too_deep(&mut self, node: Node<'t>, what: Nested) -> bool {
        if self.depth < MAX_NESTING {
            self.entered += 1;
            return false;
        }
        self.report_too_deep(node, what);
        true
    }

    fn report_too_deep(&mut self, node: Node<'t>, what: Nested) {
        if self.reported_at == Some(self.entered) {
            return;
        }
        self.reported_at = Some(self.entered);
        self.too_deep += 1;
        if self.too_deep <= MAX_DEPTH_REPORTS {
            let what = match what {
                Nested::Expression => "expression",
                Nested::Constraint => "constraint",
                Nested::Condition => "termination condition",
            };
            self.diagnostics.push(
                Diagnostic::error(
                    codes::NESTING_TOO_DEEP.code,
                    first_token(node),
                    format!("{what} nested deeper than {MAX_NESTING} levels"),
                )
                .with_help("write it with fewer levels: a flat chain (`a + b + c`, `A AND B AND C`) is one level however long; what lies deeper is not read")
                .with_note(format!("coplan reads expressions, constraints and termination conditions up to {MAX_NESTING} levels deep")),
            );
        }
    }

    /// The `AND`/`OR` nodes of a chain: `first`, then each `(node,
    /// operator, right)` of `spine` from the bottom up.
    #[allow(clippy::type_complexity)]
    fn junctions<T: Junction>(
        &mut self,
        first: T,
        spine: &[(Node<'t>, Option<Node<'t>>, Option<Node<'t>>)],
        what: Nested,
        lower: fn(&mut Self, Node<'t>, Option<Node<'t>>) -> T,
    ) -> T {
        let mut acc = first;
        let mut levels = 0;
        for &(n, operator, right) in spine.iter().rev() {
            let and = operator.is_some_and(|o| self.text(o) == "AND");
            let right = lower(self, n, right);
            if join(&mut acc, and, right, span(n)) {
                levels += 1;
                if self.depth + levels >= MAX_NESTING {
                    self.report_too_deep(n, what);
                    return T::missing();
                }
            }
        }
        acc
    }

    fn ident(&mut self, node: Option<Node<'_>>) -> Option<Ident> {
        let node = node?;
        if node.is_missing() || node.kind_id() != kinds().identifier {
            return None;
        }
        let text = self.text(node);
        if is_keyword(text) {
            self.diagnostics.push(
                Diagnostic::error(codes::KEYWORD_AS_NAME.code, span(node), format!("`{text}` is a keyword, not a name"))
                    .with_help("choose another name; keywords are written in upper case, names may use any case"),
            );
        }
        Some(Ident {
            text: text.to_string(),
            span: span(node),
        })
    }

    pub fn task(&mut self, root: Node<'t>) -> Task {
        let mut task = Task {
            span: span(root),
            ..Task::default()
        };
        let mut highest: Option<(usize, Node<'_>)> = None;
        let mut seen: [Option<Span>; 6] = [None; 6];
        let start = self.push_named_children(root, None);
        for i in start..self.scratch.len() {
            let node = self.scratch[i];
            let Some(order) = kinds().sections.iter().position(|k| *k == node.kind_id()) else {
                continue;
            };
            let keyword = section_keyword(SECTION_ORDER[order]);
            let keyword_span = node.child(0).map_or(span(node), span);
            if let Some(first) = seen[order] {
                self.diagnostics.push(
                    Diagnostic::error(
                        codes::DUPLICATE_SECTION.code,
                        keyword_span,
                        format!("section `{keyword}` appears twice"),
                    )
                    .with_label(first, "first given here")
                    .with_help("merge the two sections into the first one"),
                );
                continue;
            }
            seen[order] = Some(keyword_span);
            if let Some((high, high_node)) = highest {
                if order < high {
                    self.diagnostics.push(
                        Diagnostic::error(
                            codes::SECTION_OUT_OF_ORDER.code,
                            keyword_span,
                            format!(
                                "section `{keyword}` must come before `{}`",
                                section_keyword(SECTION_ORDER[high])
                            ),
                        )
                        .with_label(high_node.child(0).map_or(span(high_node), span), "this section comes later in the order")
                        .with_note("sections appear in the order TASK, ENVIRONMENT, GRAPH, RELATIONS, GLOBAL_CONSTRAINT, TERMINATION_CONDITIONS"),
                    );
                }
            }
            if highest.is_none_or(|(h, _)| order > h) {
                highest = Some((order, node));
            }
            match order {
                0 => {
                    let name = self.find_field(node, fields().name);
                    task.name = self.ident(name);
                }
                1 => {
                    let name = self.find_field(node, fields().name);
                    task.environment = self.ident(name);
                }
                2 => task.graph = Some(self.graph(node, keyword_span)),
                3 => task.relations = Some(self.relations(node, keyword_span)),
                4 => {
                    let body = self.find_field(node, fields().body);
                    task.global_constraint = Some(GlobalConstraint {
                        body: body.map(|b| self.constraint(b)),
                        keyword_span,
                        span: span(node),
                    })
                }
                _ => {
                    task.termination_conditions =
                        Some(self.termination_conditions(node, keyword_span))
                }
            }
        }
        self.scratch.truncate(start);
        let end = Span::empty(self.text.len());
        for (order, required) in [(0, true), (1, true), (2, true), (3, true)] {
            if required && seen[order].is_none() {
                let keyword = section_keyword(SECTION_ORDER[order]);
                self.diagnostics.push(
                    Diagnostic::error(codes::MISSING_SECTION.code, if order == 0 { Span::empty(0) } else { end }, format!("missing section `{keyword}`"))
                        .with_help(format!("every task has `{keyword}:`; the sections are TASK, ENVIRONMENT, GRAPH, RELATIONS, then the optional GLOBAL_CONSTRAINT and TERMINATION_CONDITIONS")),
                );
            }
        }
        task
    }

    fn graph(&mut self, node: Node<'t>, keyword_span: Span) -> Graph {
        let mut items = Vec::new();
        let start = self.push_named_children(node, None);
        for i in start..self.scratch.len() {
            let child = self.scratch[i];
            let kind = child.kind_id();
            if kind == kinds().frame_declaration {
                let kind_node = self.find_field(child, fields().kind);
                let kind = match kind_node.map(|k| self.text(k)) {
                    Some("EFFECTOR") => FrameKind::Effector,
                    Some("OBJECT") => FrameKind::Object,
                    _ => FrameKind::Auxiliary,
                };
                let names_start = self.push_field_children(child, fields().name);
                let mut names = Vec::with_capacity(self.scratch.len() - names_start);
                for j in names_start..self.scratch.len() {
                    if let Some(name) = self.ident(Some(self.scratch[j])) {
                        names.push(name);
                    }
                }
                self.scratch.truncate(names_start);
                items.push(GraphItem::Frames(FrameDeclaration {
                    kind,
                    kind_span: kind_node.map_or(span(child), span),
                    names,
                    span: span(child),
                }));
            } else if kind == kinds().edge_declaration {
                // `name : source -> target`
                let [name, source, target] = match self.at(child, 5, [0, 2, 4]) {
                    Some(parts) => parts,
                    None => {
                        self.find_fields(child, [fields().name, fields().source, fields().target])
                    }
                };
                let (Some(name), Some(source), Some(target)) =
                    (self.ident(name), self.ident(source), self.ident(target))
                else {
                    continue;
                };
                items.push(GraphItem::Edge(Edge {
                    name,
                    source,
                    target,
                    span: span(child),
                }));
            }
        }
        self.scratch.truncate(start);
        Graph {
            items,
            keyword_span,
            span: span(node),
        }
    }

    fn relations(&mut self, node: Node<'t>, keyword_span: Span) -> Relations {
        let start = self.push_named_children(node, Some(kinds().relation_item));
        let mut items = Vec::with_capacity(self.scratch.len() - start);
        for i in start..self.scratch.len() {
            let child = self.scratch[i];
            // `name : body? termination?`
            let k = kinds();
            let fast = match child.child_count() {
                3 => self.at(child, 3, [0, 2]).and_then(|[name, last]| {
                    let last = last?;
                    match last.kind_id() {
                        id if id == k.comment => None,
                        id if id == k.termination_clause => Some([name, None, Some(last)]),
                        _ => Some([name, Some(last), None]),
                    }
                }),
                4 => self
                    .at(child, 4, [0, 2, 3])
                    .filter(|[_, body, termination]| {
                        body.is_some_and(|b| b.kind_id() != k.comment)
                            && termination.is_some_and(|t| t.kind_id() == k.termination_clause)
                    }),
                _ => None,
            };
            let [name, body, termination] = match fast {
                Some(parts) => parts,
                None => {
                    self.find_fields(child, [fields().name, fields().body, fields().termination])
                }
            };
            let Some(name) = self.ident(name) else {
                continue;
            };
            let body = body.map(|b| self.constraint(b));
            let termination = termination.map(|t| self.termination_clause(t));
            items.push(Relation {
                name,
                body,
                termination,
                span: span(child),
            });
        }
        self.scratch.truncate(start);
        Relations {
            items,
            keyword_span,
            span: span(node),
        }
    }

    /// The `name : body` children of `node` of kind `kind`, each made into
    /// an item by `make` (entries without a name are skipped).
    fn named_items<T>(
        &mut self,
        node: Node<'t>,
        kind: u16,
        make: impl Fn(&mut Self, Ident, Option<Node<'t>>, Span) -> T,
    ) -> Vec<T> {
        let start = self.push_named_children(node, Some(kind));
        let mut items = Vec::with_capacity(self.scratch.len() - start);
        for j in start..self.scratch.len() {
            let i = self.scratch[j];
            // `name : body`
            let [name, body] = match self.at(i, 3, [0, 2]) {
                Some(parts) => parts,
                None => self.find_fields(i, [fields().name, fields().body]),
            };
            let Some(name) = self.ident(name) else {
                continue;
            };
            items.push(make(self, name, body, span(i)));
        }
        self.scratch.truncate(start);
        items
    }

    fn termination_clause(&mut self, t: Node<'t>) -> TerminationClause {
        let items = self.named_items(t, kinds().termination_item, |this, name, body, span| {
            TerminationItem {
                name,
                body: body.map(|b| this.constraint(b)),
                span,
            }
        });
        let keyword_span = t.child(0).map_or(span(t), span);
        if items.is_empty() {
            self.diagnostics.push(
                Diagnostic::error(codes::EMPTY_TERMINATION.code, keyword_span, "`TERMINATION:` without entries")
                    .with_help("add entries `NAME : condition`, indented further than the relation's name, or remove `TERMINATION:`"),
            );
        }
        TerminationClause {
            items,
            keyword_span,
            span: span(t),
        }
    }

    fn termination_conditions(
        &mut self,
        node: Node<'t>,
        keyword_span: Span,
    ) -> TerminationConditions {
        let items = self.named_items(
            node,
            kinds().overall_condition_item,
            |this, name, body, span| OverallItem {
                name,
                body: body.map(|b| this.overall(b)),
                span,
            },
        );
        TerminationConditions {
            items,
            keyword_span,
            span: span(node),
        }
    }

    fn overall(&mut self, node: Node<'t>) -> Overall {
        if self.too_deep(node, Nested::Condition) {
            return Overall {
                kind: OverallKind::Missing,
                span: span(node),
            };
        }
        self.depth += 1;
        let kind = self.overall_kind(node);
        self.depth -= 1;
        Overall {
            kind,
            span: span(node),
        }
    }

    fn overall_kind(&mut self, node: Node<'t>) -> OverallKind {
        let k = kinds();
        let id = node.kind_id();
        if id == k.end_condition {
            self.end_condition(node);
            OverallKind::End
        } else if id == k.condition_reference {
            match self.ident(node.named_child(0)) {
                Some(i) => OverallKind::Reference(i),
                None => OverallKind::Missing,
            }
        } else if id == k.not_condition {
            let body = self.find_field(node, fields().body);
            OverallKind::Not(Box::new(self.overall_or_missing(node, body)))
        } else if id == k.parenthesized_condition {
            let body = self.find_field(node, fields().body);
            OverallKind::Paren(Box::new(self.overall_or_missing(node, body)))
        } else if id == k.binary_condition {
            let (left, spine) = self.spine(node, k.binary_condition);
            let bottom = spine.last().map_or(node, |s| s.0);
            let first = self.overall_or_missing(bottom, left);
            self.junctions(first, &spine, Nested::Condition, Self::overall_or_missing)
                .kind
        } else {
            OverallKind::Missing
        }
    }

    /// `T = value`: only `T = 1` is an overall condition.
    fn end_condition(&mut self, node: Node<'t>) {
        let value = self.find_field(node, fields().value);
        let text = value.map_or("1", |v| self.text(v));
        if text.parse::<f64>().ok() != Some(1.0) {
            self.diagnostics.push(
                Diagnostic::error(codes::END_CONDITION_NOT_ONE.code, value.map_or(span(node), span), format!("`T = {text}` is not an overall condition"))
                    .with_help("formal time ends at `T = 1`; other moments are single conditions of a relation (e.g. `DURATION > 20 s`)")
                    .with_suggestion("write `T = 1`", value.map_or(span(node), span), "1"),
            );
        }
    }

    /// `child` lowered, or a missing condition at the end of `node`.
    fn overall_or_missing(&mut self, node: Node<'t>, child: Option<Node<'t>>) -> Overall {
        match child {
            Some(n) => self.overall(n),
            None => Overall {
                kind: OverallKind::Missing,
                span: Span::empty(node.end_byte()),
            },
        }
    }

    /// `child` lowered, or a missing constraint at the end of `node`.
    fn constraint_or_missing(&mut self, node: Node<'t>, child: Option<Node<'t>>) -> Constraint {
        match child {
            Some(n) => self.constraint(n),
            None => Constraint {
                kind: ConstraintKind::Missing,
                span: Span::empty(node.end_byte()),
            },
        }
    }

    pub fn constraint(&mut self, node: Node<'t>) -> Constraint {
        if self.too_deep(node, Nested::Constraint) {
            return Constraint {
                kind: ConstraintKind::Missing,
                span: span(node),
            };
        }
        self.depth += 1;
        let kind = self.constraint_kind(node);
        self.depth -= 1;
        Constraint {
            kind,
            span: span(node),
        }
    }

    /// `a AND b OR c …`: the left spine of binary constraints.
    fn constraint_chain(&mut self, node: Node<'t>) -> ConstraintKind {
        let (left, spine) = self.spine(node, kinds().binary_constraint);
        let bottom = spine.last().map_or(node, |s| s.0);
        let first = self.constraint_or_missing(bottom, left);
        self.junctions(
            first,
            &spine,
            Nested::Constraint,
            Self::constraint_or_missing,
        )
        .kind
    }

    /// One level of a constraint (each kind in a function of its own, as
    /// [`Self::expr_kind`]).
    fn constraint_kind(&mut self, node: Node<'t>) -> ConstraintKind {
        let k = kinds();
        let id = node.kind_id();
        if id == k.binary_constraint {
            self.constraint_chain(node)
        } else if id == k.not_constraint {
            ConstraintKind::Not(Box::new(self.constraint_body(node, 2)))
        } else if id == k.parenthesized_constraint {
            ConstraintKind::Paren(Box::new(self.constraint_body(node, 3)))
        } else if id == k.fixed_constraint {
            ConstraintKind::Fixed(self.pose_field(node))
        } else if id == k.start_constraint {
            ConstraintKind::Start(self.pose_field(node))
        } else if id == k.goal_constraint {
            ConstraintKind::Goal(self.pose_field(node))
        } else if id == k.interpolation_constraint {
            self.interpolation(node)
        } else if id == k.comparison_constraint {
            self.comparison(node)
        } else if id == k.range_constraint {
            self.range(node)
        } else if id == k.track_constraint {
            self.track(node)
        } else {
            ConstraintKind::Missing
        }
    }

    /// The body of `NOT c` (2 children) or `( c )` (3 children).
    fn constraint_body(&mut self, node: Node<'t>, count: usize) -> Constraint {
        let body = match self.at(node, count, [1]) {
            Some([body]) => body,
            None => self.find_field(node, fields().body),
        };
        self.constraint_or_missing(node, body)
    }

    fn comparison(&mut self, node: Node<'t>) -> ConstraintKind {
        let fast = match node.child_count() {
            3 => self.at(node, 3, [0, 1, 2]).map(|[l, o, r]| [l, o, r, None]),
            _ => self
                .at(node, 4, [0, 1, 2, 3])
                .filter(|c| Self::is_unit(c[3])),
        };
        let [left, operator, right, unit] = match fast {
            Some(children) => children,
            None => self.find_fields(
                node,
                [
                    fields().left,
                    fields().operator,
                    fields().right,
                    fields().unit,
                ],
            ),
        };
        ConstraintKind::Compare(Box::new(Comparison {
            left: self.expr_or_missing(node, left),
            op: operator
                .and_then(|o| CompareOp::from_text(self.text(o)))
                .unwrap_or(CompareOp::Eq),
            op_span: operator.map_or(span(node), span),
            right: self.expr_or_missing(node, right),
            unit: self.unit(unit),
        }))
    }

    fn range(&mut self, node: Node<'t>) -> ConstraintKind {
        // `value IN [ lower , upper ] unit?`
        let fast = match node.child_count() {
            7 => self.at(node, 7, [0, 3, 5]).map(|[v, l, u]| [v, l, u, None]),
            _ => self
                .at(node, 8, [0, 3, 5, 7])
                .filter(|c| Self::is_unit(c[3])),
        };
        let [value, lower, upper, unit] = match fast {
            Some(children) => children,
            None => self.find_fields(
                node,
                [
                    fields().value,
                    fields().lower,
                    fields().upper,
                    fields().unit,
                ],
            ),
        };
        ConstraintKind::Range(Box::new(RangeConstraint {
            value: self.expr_or_missing(node, value),
            lower: self.expr_or_missing(node, lower),
            upper: self.expr_or_missing(node, upper),
            unit: self.unit(unit),
        }))
    }

    fn track(&mut self, node: Node<'t>) -> ConstraintKind {
        let dof = match self.at(node, 4, [2]) {
            Some([dof]) => dof,
            None => self.find_field(node, fields().dof),
        };
        match self.ident(dof) {
            Some(dof) => ConstraintKind::Track(dof),
            None => ConstraintKind::Missing,
        }
    }

    fn interpolation(&mut self, node: Node<'t>) -> ConstraintKind {
        let [kind_node, end] = self.find_fields(node, [fields().kind, fields().end]);
        let kind = kind_node
            .and_then(|k| InterpolationKind::from_keyword(self.text(k)))
            .unwrap_or(InterpolationKind::Linear);
        let kind_span = kind_node.map_or(span(node), span);
        let start = self.push_items(node, fields().pose);
        let mut poses = Vec::with_capacity(self.scratch.len() - start);
        for i in start..self.scratch.len() {
            let pose = self.pose(self.scratch[i]);
            poses.push(pose);
        }
        self.scratch.truncate(start);
        if let Some(end) = end {
            let end_text = self.text(end);
            if !end.is_missing()
                && !end.has_error()
                && end_text != "END_INTERPOLATED"
                && end_text.strip_prefix("END_") != Some(kind.keyword())
            {
                self.diagnostics.push(
                    Diagnostic::error(
                        codes::INTERPOLATION_END_MISMATCH.code,
                        span(end),
                        format!("`{end_text}` closes a `{}`", kind.keyword()),
                    )
                    .with_label(kind_span, "opened here")
                    .with_suggestion(
                        format!("close with `END_{}`", kind.keyword()),
                        span(end),
                        format!("END_{}", kind.keyword()),
                    )
                    .with_help(format!(
                        "close with `END_INTERPOLATED` or `END_{}`",
                        kind.keyword()
                    )),
                );
            }
        }
        if poses.len() < 2 && !node.has_error() {
            self.diagnostics.push(
                Diagnostic::error(codes::INTERPOLATION_TOO_SHORT.code, span(node), format!("`{}` needs at least two poses", kind.keyword()))
                    .with_help("an interpolation runs through two or more support poses; for a constant transform write the pose alone or `FIXED : (…)`"),
            );
        }
        ConstraintKind::Interpolated(Interpolation {
            kind,
            kind_span,
            poses,
        })
    }

    fn pose_field(&mut self, node: Node<'t>) -> Pose {
        // `START : pose`, `GOAL : pose`, `FIXED :? pose` or the pose alone.
        let last = node.child_count().wrapping_sub(1);
        let fast = match last {
            0..=2 => self
                .at(node, last + 1, [last])
                .filter(|[p]| p.is_some_and(|p| p.kind_id() == kinds().pose_literal)),
            _ => None,
        };
        let value = match fast {
            Some([value]) => value,
            None => self.find_field(node, fields().value),
        };
        match value {
            Some(p) => self.pose(p),
            None => Pose {
                elements: Vec::new(),
                span: Span::empty(node.end_byte()),
            },
        }
    }

    /// The expressions under the repeated `field` of `node`.
    fn exprs(&mut self, node: Node<'t>, field: FieldId) -> Vec<Expr> {
        let start = self.push_items(node, field);
        let mut exprs = Vec::with_capacity(self.scratch.len() - start);
        for i in start..self.scratch.len() {
            let expr = self.expr(self.scratch[i]);
            exprs.push(expr);
        }
        self.scratch.truncate(start);
        exprs
    }

    fn pose(&mut self, node: Node<'t>) -> Pose {
        let elements = match self.numeric_pose(node) {
            Some(elements) => elements,
            None => self.exprs(node, fields().element),
        };
        if elements.len() != 6 && !node.has_error() {
            self.diagnostics.push(
                Diagnostic::error(codes::POSE_ARITY.code, span(node), format!("a pose has six values, this one has {}", elements.len()))
                    .with_help("write `(TX, TY, TZ, RX, RY, RZ)`: translation in mm, rotation in degrees (roll-pitch-yaw about x, y, z)"),
            );
        }
        Pose {
            elements,
            span: span(node),
        }
    }

    /// The elements of a pose of plain numbers with optional signs, such as
    /// `(0, -450.5, 100, 0, 0, 90)`, read from the text: most poses are like
    /// that, and walking the tree's list nodes costs more than the parse of
    /// the pose. `None` for anything else (comments, units, expressions, a
    /// number out of range, a syntax error), which the general path lowers.
    /// Without a syntax error the tree of such a pose is fixed: an element is
    /// a `number_literal` or a `unary_expression` of one.
    fn numeric_pose(&self, node: Node<'t>) -> Option<Vec<Expr>> {
        if !self.fast || node.has_error() {
            return None;
        }
        let start = node.start_byte();
        let text = self.text(node);
        let inner = text.strip_prefix('(')?.strip_suffix(')')?;
        let mut elements = Vec::with_capacity(6);
        let mut offset = start + 1;
        for part in inner.split(',') {
            elements.push(numeric_element(part, offset)?);
            offset += part.len() + 1;
        }
        Some(elements)
    }

    fn unit(&mut self, node: Option<Node<'_>>) -> Option<UnitLit> {
        let node = node?;
        let unit = Unit::parse(self.text(node))?;
        Some(UnitLit {
            unit,
            span: span(node),
        })
    }

    /// `child` lowered, or a missing expression at the end of `node`.
    fn expr_or_missing(&mut self, node: Node<'t>, child: Option<Node<'t>>) -> Expr {
        match child {
            Some(n) => self.expr(n),
            None => Expr {
                kind: ExprKind::Missing,
                span: Span::empty(node.end_byte()),
            },
        }
    }

    pub fn expr(&mut self, node: Node<'t>) -> Expr {
        if self.too_deep(node, Nested::Expression) {
            return Expr {
                kind: ExprKind::Missing,
                span: span(node),
            };
        }
        self.depth += 1;
        let kind = self.expr_kind(node);
        self.depth -= 1;
        Expr {
            kind,
            span: span(node),
        }
    }

    /// The binary nodes of kind `kind` down the left operands from `node`,
    /// top first, each with its operator and right operand; and the left
    /// operand at the bottom. A flat chain is one spine, walked without
    /// recursion.
    #[allow(clippy::type_complexity)]
    fn spine(
        &mut self,
        node: Node<'t>,
        kind: u16,
    ) -> (
        Option<Node<'t>>,
        Vec<(Node<'t>, Option<Node<'t>>, Option<Node<'t>>)>,
    ) {
        let mut spine = Vec::new();
        let mut left = Some(node);
        while let Some(n) = left.filter(|n| n.kind_id() == kind) {
            let [l, operator, right] = match self.at(n, 3, [0, 1, 2]) {
                Some(children) => children,
                None => self.find_fields(n, [fields().left, fields().operator, fields().right]),
            };
            spine.push((n, operator, right));
            left = l;
        }
        (left, spine)
    }

    /// `a op b op c …`: one chain for the left spine of binary expressions.
    ///
    /// A cross product counts a level of nesting for the operands: its
    /// canonical spelling `CROSS(a, b)` nests (`a × b × c` is formatted
    /// `CROSS(CROSS(a, b), c)`), and a formatted file must not nest deeper
    /// than the file it came from.
    fn binary_chain(&mut self, node: Node<'t>) -> ExprKind {
        let (left, spine) = self.spine(node, kinds().binary_expression);
        let crosses = spine
            .iter()
            .filter(|s| s.1.is_some_and(|o| self.text(o) == "×"))
            .count();
        self.depth += crosses;
        let kind = self.binary_operands(node, left, &spine);
        self.depth -= crosses;
        kind
    }

    #[allow(clippy::type_complexity)]
    fn binary_operands(
        &mut self,
        node: Node<'t>,
        left: Option<Node<'t>>,
        spine: &[(Node<'t>, Option<Node<'t>>, Option<Node<'t>>)],
    ) -> ExprKind {
        let bottom = spine.last().map_or(node, |s| s.0);
        let first = self.expr_or_missing(bottom, left);
        let (first, mut rest) = split_chain(first);
        rest.reserve(spine.len());
        for &(n, operator, right) in spine.iter().rev() {
            let op = match operator.map(|o| self.text(o)) {
                Some("+") => BinaryOp::Add,
                Some("-") => BinaryOp::Sub,
                Some("/") => BinaryOp::Div,
                Some("×") => BinaryOp::Cross,
                _ => BinaryOp::Mul,
            };
            let right = self.expr_or_missing(n, right);
            rest.push(BinaryStep {
                op,
                right,
                span: span(n),
            });
        }
        ExprKind::Binary { first, rest }
    }

    /// One level of an expression. Every kind is lowered by a function of
    /// its own, so that the functions on the recursive path keep few locals:
    /// a level then costs little stack, even in a debug build.
    fn expr_kind(&mut self, node: Node<'t>) -> ExprKind {
        let k = kinds();
        let id = node.kind_id();
        if id == k.number_literal {
            self.number(node)
        } else if id == k.pi_literal {
            ExprKind::Pi
        } else if id == k.identifier {
            match self.ident(Some(node)) {
                Some(i) => ExprKind::Name(i),
                None => ExprKind::Missing,
            }
        } else if id == k.vector_literal {
            self.vector(node)
        } else if id == k.parenthesized_expression {
            self.paren_expr(node)
        } else if id == k.unary_expression {
            self.unary(node)
        } else if id == k.binary_expression {
            self.binary_chain(node)
        } else if id == k.call_expression {
            self.call(node)
        } else if id == k.member_expression {
            self.member(node)
        } else {
            ExprKind::Missing
        }
    }

    fn number(&mut self, node: Node<'t>) -> ExprKind {
        // Without a unit the literal is its number (no child to look up).
        let [number, unit] = match node.child_count() {
            1 if self.fast && !node.has_error() => [Some(node), None],
            _ => match self.at(node, 2, [0, 1]).filter(|c| Self::is_unit(c[1])) {
                Some(children) => children,
                None => self.find_fields(node, [fields().value, fields().unit]),
            },
        };
        let text = number.map_or("", |n| self.text(n));
        let value = match text.parse::<f64>() {
            Ok(v) if v.is_finite() => v,
            _ => {
                if !text.is_empty() {
                    self.diagnostics.push(
                        Diagnostic::error(
                            codes::NUMBER_OUT_OF_RANGE.code,
                            span(node),
                            format!("number `{text}` is out of range"),
                        )
                        .with_help("numbers must be finite 64-bit floating-point values"),
                    );
                }
                0.0
            }
        };
        ExprKind::Number {
            value,
            unit: self.unit(unit),
        }
    }

    fn vector(&mut self, node: Node<'t>) -> ExprKind {
        let elements = self.exprs(node, fields().element);
        if elements.len() != 3 && !node.has_error() {
            self.vector_arity(node, elements.len());
        }
        ExprKind::Vector(elements)
    }

    fn vector_arity(&mut self, node: Node<'t>, count: usize) {
        self.diagnostics.push(
            Diagnostic::error(codes::VECTOR_ARITY.code, span(node), format!("a vector has three components, this one has {count}"))
                .with_help("write `(x, y, z)`; a pose `(TX, TY, TZ, RX, RY, RZ)` is a constraint of its own, not a value"),
        );
    }

    fn paren_expr(&mut self, node: Node<'t>) -> ExprKind {
        let body = match self.at(node, 3, [1]) {
            Some([body]) => body,
            None => self.find_field(node, fields().body),
        };
        ExprKind::Paren(Box::new(self.expr_or_missing(node, body)))
    }

    fn unary(&mut self, node: Node<'t>) -> ExprKind {
        let [operator, operand] = match self.at(node, 2, [0, 1]) {
            Some(children) => children,
            None => self.find_fields(node, [fields().operator, fields().operand]),
        };
        let op = match operator.map(|o| self.text(o)) {
            Some("+") => UnaryOp::Plus,
            _ => UnaryOp::Neg,
        };
        ExprKind::Unary {
            op,
            operand: Box::new(self.expr_or_missing(node, operand)),
        }
    }

    fn member(&mut self, node: Node<'t>) -> ExprKind {
        let [object, member] = self.member_parts(node);
        match (self.ident(object), self.ident(member)) {
            (Some(object), Some(member)) => ExprKind::Member { object, member },
            _ => ExprKind::Missing,
        }
    }

    /// `object . member`.
    fn member_parts(&mut self, node: Node<'t>) -> [Option<Node<'t>>; 2] {
        match self.at(node, 3, [0, 2]) {
            Some(parts) => parts,
            None => self.find_fields(node, [fields().object, fields().member]),
        }
    }

    fn call(&mut self, node: Node<'t>) -> ExprKind {
        let Some((qualifier, function, arguments)) = self.call_parts(node) else {
            return ExprKind::Missing;
        };
        let args = match arguments {
            Some(list) => self.exprs(list, fields().argument),
            None => Vec::new(),
        };
        call_kind(qualifier, function, args, span(node))
    }

    /// The qualifier, function name and argument list of a call.
    #[allow(clippy::type_complexity)]
    fn call_parts(&mut self, node: Node<'t>) -> Option<(Option<Ident>, Ident, Option<Node<'t>>)> {
        let [function_node, arguments] = match self.at(node, 2, [0, 1]) {
            Some(children) => children,
            None => self.find_fields(node, [fields().function, fields().arguments]),
        };
        let function_node = function_node?;
        let (qualifier, function) = if function_node.kind_id() == kinds().member_expression {
            let [object, member] = self.member_parts(function_node);
            (self.ident(object), self.ident(member))
        } else {
            (None, self.ident(Some(function_node)))
        };
        Some((qualifier, function?, arguments))
    }
}

/// A call of `function` (at `span`): canonical function names, and
/// `CROSS(a, b)` as the step `× b` after `a` (continuing `a` when it is a
/// chain, as `a × b` does).
fn call_kind(
    qualifier: Option<Ident>,
    mut function: Ident,
    mut args: Vec<Expr>,
    span: Span,
) -> ExprKind {
    if qualifier.is_none() {
        let canonical = canonical_function(&function.text);
        if canonical != function.text {
            function.text = canonical.to_string();
        }
        if function.text == "CROSS" && args.len() == 2 {
            let right = args.pop();
            let left = args.pop();
            if let (Some(left), Some(right)) = (left, right) {
                let (first, mut rest) = split_chain(left);
                rest.push(BinaryStep {
                    op: BinaryOp::Cross,
                    right,
                    span,
                });
                return ExprKind::Binary { first, rest };
            }
        }
    }
    ExprKind::Call {
        qualifier,
        function,
        args,
    }
}

/// The blanks between tokens (the grammar's extras other than comments).
fn is_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\r' | b'\x0b' | b'\x0c')
}

/// Length of the `number` token at the start of `s` (the grammar's
/// `(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?`), if there is one.
fn number_length(s: &[u8]) -> Option<usize> {
    let digits = |from: usize| s[from..].iter().take_while(|b| b.is_ascii_digit()).count();
    let mut i = digits(0);
    if s.get(i) == Some(&b'.') {
        let fraction = digits(i + 1);
        if i == 0 && fraction == 0 {
            return None;
        }
        i += 1 + fraction;
    } else if i == 0 {
        return None;
    }
    if matches!(s.get(i), Some(b'e' | b'E')) {
        let mut j = i + 1;
        if matches!(s.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        let exponent = digits(j);
        if exponent > 0 {
            i = j + exponent;
        }
    }
    Some(i)
}

/// One element of a numeric pose: `part` is the text between two commas (or
/// a parenthesis and a comma), starting at byte `offset`. A number, or `-`/`+`
/// and a number, with blanks around; `None` for anything else.
fn numeric_element(part: &str, offset: usize) -> Option<Expr> {
    let bytes = part.as_bytes();
    let lead = bytes.iter().take_while(|b| is_blank(**b)).count();
    let trail = bytes.iter().rev().take_while(|b| is_blank(**b)).count();
    if lead + trail >= bytes.len() {
        return None;
    }
    let token = &bytes[lead..bytes.len() - trail];
    let (op, number_start) = match token[0] {
        b'-' | b'+' => {
            let blanks = token[1..].iter().take_while(|b| is_blank(**b)).count();
            (Some(token[0]), 1 + blanks)
        }
        _ => (None, 0),
    };
    let number = &token[number_start..];
    if number_length(number)? != number.len() {
        return None;
    }
    let number_text = std::str::from_utf8(number).ok()?;
    let value = number_text.parse::<f64>().ok().filter(|v| v.is_finite())?;
    let token_start = offset + lead;
    let number_span = Span::new(token_start + number_start, token_start + token.len());
    let literal = Expr {
        kind: ExprKind::Number { value, unit: None },
        span: number_span,
    };
    Some(match op {
        None => literal,
        Some(op) => Expr {
            kind: ExprKind::Unary {
                op: if op == b'+' {
                    UnaryOp::Plus
                } else {
                    UnaryOp::Neg
                },
                operand: Box::new(literal),
            },
            span: Span::new(token_start, token_start + token.len()),
        },
    })
}

#[cfg(test)]
#[path = "../benches/generate.rs"]
mod bench_task;

#[cfg(test)]
mod tests {
    use super::*;

    /// Lowers `text` with and without the shortcuts; both must agree.
    fn check(name: &str, text: &str) {
        let mut parser = tree_sitter::Parser::new();
        parser.set_language(&crate::language()).unwrap();
        let tree = parser.parse(text, None).unwrap();
        let root = tree.root_node();
        let mut fast = Lowerer::new(text, root);
        let fast_ast = fast.task(root);
        let mut general = Lowerer::new(text, root);
        general.fast = false;
        let general_ast = general.task(root);
        assert_eq!(
            fast_ast, general_ast,
            "{name}: the shortcuts change the AST"
        );
        assert_eq!(
            fast.diagnostics, general.diagnostics,
            "{name}: the shortcuts change the diagnostics"
        );
    }

    fn files(dir: &str, extension: &str) -> Vec<(String, String)> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
        let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == extension))
            .map(|p| {
                (
                    p.display().to_string(),
                    std::fs::read_to_string(&p).unwrap(),
                )
            })
            .collect();
        out.sort();
        out
    }

    #[test]
    fn shortcuts_agree_with_the_general_path_on_files() {
        let mut inputs = files("../../tasks", "coplan");
        inputs.extend(files("tests/broken", "coplan"));
        for (path, corpus) in files("../../tree-sitter-coplan/test/corpus", "txt") {
            // The input of a case runs from its header to the `---` line.
            for (i, case) in corpus.split("\n---").enumerate() {
                let input = case.rsplit("=\n").next().unwrap_or("");
                inputs.push((format!("{path} case {i}"), input.to_string()));
            }
        }
        for (name, text) in &inputs {
            check(name, text);
        }
    }

    #[test]
    fn shortcuts_agree_with_the_general_path_on_edited_tasks() {
        // Every line removed, every word removed, truncated after every word:
        // syntax errors in all places, next to error-free constructs.
        for (name, text) in files("../../tasks", "coplan") {
            let lines: Vec<&str> = text.lines().collect();
            for k in 0..lines.len() {
                let mut edited = lines.clone();
                edited.remove(k);
                check(&format!("{name} without line {k}"), &edited.join("\n"));
            }
            let mut at = 0;
            for word in text.split_inclusive(char::is_whitespace) {
                let w = word.trim_end();
                if !w.is_empty() {
                    let removed = format!("{}{}", &text[..at], &text[at + w.len()..]);
                    check(&format!("{name} without the word at {at}"), &removed);
                    check(
                        &format!("{name} cut at {}", at + w.len()),
                        &text[..at + w.len()],
                    );
                }
                at += word.len();
            }
        }
    }

    #[test]
    fn numeric_poses_read_from_the_text_match_the_tree() {
        let poses = [
            "(0, -450.5, 100, 0, 0, 90)",
            "(1., .5, 1e5, 1E+5, 2.5e-3, 7)",
            "( - 5 , + 6,\n\t-7\n)",
            "(1, 2)",
            "(1, 2, 3, 4, 5, 6, 7, 8)",
            "(1e999, 0, 0, 0, 0, 0)",
            "(1, 2 mm, 3, 0, 0, 0)",
            "(1, # note\n 2, 3, 0, 0, 0)",
            "(1 + 2, -x, (3), 0, 0, 0)",
            "(--1, 0, 0, 0, 0, 0)",
            "(1e, 0, 0, 0, 0, 0)",
            "(1,, 0, 0, 0, 0)",
            "(., 0, 0, 0, 0, 0)",
            "(١, 0, 0, 0, 0, 0)",
        ];
        for pose in poses {
            let text = format!(
                "TASK: T\nENVIRONMENT: E\nGRAPH:\n  R : A -> B\nRELATIONS:\n  R : START : {pose} AND\n    LINEAR_INTERPOLATED : {pose}, {pose} END_INTERPOLATED\n"
            );
            check(pose, &text);
        }
    }

    #[test]
    fn shortcuts_agree_with_the_general_path_on_the_benchmark_task() {
        check("generated task", &super::bench_task::generated_task(300));
    }

    const HEAD: &str = "TASK: T\nENVIRONMENT: E\nGRAPH:\n  R : A -> B\nRELATIONS:\n";

    fn deep_reports(text: &str) -> Vec<Diagnostic> {
        crate::parse(text)
            .diagnostics
            .into_iter()
            .filter(|d| d.code == codes::NESTING_TOO_DEEP.code)
            .collect()
    }

    #[test]
    fn nesting_is_read_up_to_the_limit_and_reported_where_it_crosses_it() {
        // The overall condition is level 1, each parenthesis one more: 255
        // parentheses put `A` at level 256, 256 put it at 257.
        let condition = |n: usize| {
            format!(
                "{HEAD}  R : TZ = 1\n    TERMINATION:\n      A : TZ = 2\nTERMINATION_CONDITIONS:\n  E : {}A{}\n",
                "(".repeat(n),
                ")".repeat(n)
            )
        };
        assert!(deep_reports(&condition(MAX_NESTING - 1)).is_empty());
        let text = condition(MAX_NESTING);
        let reports = deep_reports(&text);
        assert_eq!(reports.len(), 1, "{reports:?}");
        let at = text.rfind('A').unwrap();
        assert_eq!(reports[0].span, Span::new(at, at + 1));
        assert_eq!(
            reports[0].message,
            "termination condition nested deeper than 256 levels"
        );
        check("at the limit", &condition(MAX_NESTING - 1));
        check("over the limit", &text);

        // What lies deeper is missing from the tree; the levels above are there.
        let parse = crate::parse(&text);
        let mut body = &parse.ast.termination_conditions.unwrap().items[0]
            .body
            .clone()
            .unwrap();
        let mut parentheses = 0;
        while let OverallKind::Paren(inner) = &body.kind {
            body = inner;
            parentheses += 1;
        }
        assert_eq!(parentheses, MAX_NESTING);
        assert_eq!(body.kind, OverallKind::Missing);

        // Expressions and constraints count together, from the relation.
        let mixed = format!(
            "{HEAD}  R : {}TZ = {}1{}{}\n",
            "NOT (".repeat(100),
            "-".repeat(200),
            "",
            ")".repeat(100)
        );
        let reports = deep_reports(&mixed);
        assert_eq!(reports.len(), 1, "{reports:?}");
        assert_eq!(
            reports[0].message,
            "expression nested deeper than 256 levels"
        );
    }

    #[test]
    fn a_long_chain_is_one_node_however_long() {
        let relation = |body: String| {
            let parse = crate::parse(&format!("{HEAD}  R : TZ = 0 AND {body}\n"));
            assert!(
                parse.diagnostics.is_empty(),
                "{:?}",
                &parse.diagnostics[..1]
            );
            let body = parse.ast.relations.unwrap().items[0].body.clone().unwrap();
            let ConstraintKind::And(items) = body.kind else {
                panic!("not a conjunction");
            };
            items
        };
        let items = relation(format!("TX < {}", vec!["1"; 100_000].join(" + ")));
        let ConstraintKind::Compare(cmp) = &items[1].kind else {
            panic!()
        };
        let ExprKind::Binary { rest, .. } = &cmp.right.kind else {
            panic!()
        };
        assert_eq!(rest.len(), 99_999);
        assert_eq!(relation(vec!["TX < 1"; 50_000].join(" AND ")).len(), 50_001);
    }

    #[test]
    fn chains_keep_the_order_of_their_operations() {
        let parse = crate::parse(&format!("{HEAD}  R : TZ = 1 + 2 - 3 * 4 / 5\n"));
        let body = parse.ast.relations.unwrap().items[0].body.clone().unwrap();
        let ConstraintKind::Compare(cmp) = body.kind else {
            panic!()
        };
        let ExprKind::Binary { first, rest } = &cmp.right.kind else {
            panic!()
        };
        assert!(matches!(first.kind, ExprKind::Number { value, .. } if value == 1.0));
        let ops: Vec<BinaryOp> = rest.iter().map(|s| s.op).collect();
        assert_eq!(ops, [BinaryOp::Add, BinaryOp::Sub]);
        // `3 * 4 / 5` is the right operand of `-`: a chain of its own.
        let ExprKind::Binary { rest: inner, .. } = &rest[1].right.kind else {
            panic!()
        };
        let ops: Vec<BinaryOp> = inner.iter().map(|s| s.op).collect();
        assert_eq!(ops, [BinaryOp::Mul, BinaryOp::Div]);
        // Each step spans the operation up to it, as a binary node would.
        let text = "1 + 2 - 3 * 4 / 5";
        let start = first.span.start;
        assert_eq!(rest[0].span, Span::new(start, start + "1 + 2".len()));
        assert_eq!(rest[1].span, Span::new(start, start + text.len()));
        assert_eq!(cmp.right.span, rest[1].span);
    }

    #[test]
    fn junctions_nest_only_where_the_operator_changes() {
        let parse = crate::parse(&format!(
            "{HEAD}  R : TX < 1 AND TY < 1 OR TZ < 1 AND RX < 1 OR RY < 1\n"
        ));
        let body = parse.ast.relations.unwrap().items[0].body.clone().unwrap();
        let ConstraintKind::Or(items) = body.kind else {
            panic!("{:?}", body.kind)
        };
        assert_eq!(items.len(), 3);
        assert!(matches!(&items[0].kind, ConstraintKind::And(a) if a.len() == 2));
        assert!(matches!(&items[1].kind, ConstraintKind::And(a) if a.len() == 2));
        assert!(matches!(&items[2].kind, ConstraintKind::Compare(_)));
    }

    #[test]
    fn a_cross_product_counts_a_level_per_product() {
        // `a × b × c` is formatted `CROSS(CROSS(a, b), c)`: as deep as that.
        let chain = |n: usize| format!("{HEAD}  R : TZ = {}\n", vec!["X_AXIS"; n].join(" × "));
        assert!(deep_reports(&chain(200)).is_empty());
        assert_eq!(deep_reports(&chain(400)).len(), 1);
        let text = chain(200);
        let formatted = crate::format::format_text(&text).unwrap();
        assert!(formatted.contains("CROSS(CROSS(CROSS("));
        assert!(crate::parse(&formatted).diagnostics.is_empty());
    }
}
