//! Lowering of the tree-sitter tree into the typed [`ast`](crate::ast).
//!
//! Lowering never fails: what did not parse becomes `None`/`Missing` in the
//! tree, and the reasons are reported by [`crate::errors`]. Checks that need
//! the structure but no names (section order, pose arity, matching
//! interpolation keywords) are made here.

use coplan_diagnostics::{Diagnostic, Span};
use tree_sitter::Node;

use crate::ast::*;
use crate::codes;

pub(crate) struct Lowerer<'a> {
    pub text: &'a str,
    pub diagnostics: Vec<Diagnostic>,
}

/// Words that are keywords of the language and never names.
pub(crate) const KEYWORDS: &[&str] = &[
    "TASK",
    "ENVIRONMENT",
    "GRAPH",
    "RELATIONS",
    "GLOBAL_CONSTRAINT",
    "TERMINATION_CONDITIONS",
    "TERMINATION",
    "EFFECTOR",
    "OBJECT",
    "FRAME",
    "AND",
    "OR",
    "NOT",
    "START",
    "GOAL",
    "ZIEL",
    "FIXED",
    "TRACK",
    "IN",
    "PI",
    "LINEAR_INTERPOLATED",
    "QUADRATIC_INTERPOLATED",
    "CUBIC_INTERPOLATED",
    "SPLINE_INTERPOLATED",
    "END_INTERPOLATED",
    "END_LINEAR_INTERPOLATED",
    "END_QUADRATIC_INTERPOLATED",
    "END_CUBIC_INTERPOLATED",
    "END_SPLINE_INTERPOLATED",
];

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

pub(crate) fn span(node: Node<'_>) -> Span {
    Span::new(node.start_byte(), node.end_byte())
}

impl<'a> Lowerer<'a> {
    fn text(&self, node: Node<'_>) -> &'a str {
        self.text
            .get(node.start_byte()..node.end_byte())
            .unwrap_or("")
    }

    fn ident(&mut self, node: Option<Node<'_>>) -> Option<Ident> {
        let node = node?;
        if node.is_missing() || node.kind() != "identifier" {
            return None;
        }
        let text = self.text(node);
        if KEYWORDS.contains(&text) {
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

    pub fn task(&mut self, root: Node<'_>) -> Task {
        let mut task = Task {
            span: span(root),
            ..Task::default()
        };
        let mut cursor = root.walk();
        let mut highest: Option<(usize, Node<'_>)> = None;
        let mut seen: [Option<Span>; 6] = [None; 6];
        for node in root.named_children(&mut cursor) {
            let Some(order) = SECTION_ORDER.iter().position(|k| *k == node.kind()) else {
                continue;
            };
            let keyword = section_keyword(node.kind());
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
                0 => task.name = self.ident(node.child_by_field_id(fields().name.get())),
                1 => task.environment = self.ident(node.child_by_field_id(fields().name.get())),
                2 => task.graph = Some(self.graph(node, keyword_span)),
                3 => task.relations = Some(self.relations(node, keyword_span)),
                4 => {
                    task.global_constraint = Some(GlobalConstraint {
                        body: node
                            .child_by_field_id(fields().body.get())
                            .map(|b| self.constraint(b)),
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

    fn graph(&mut self, node: Node<'_>, keyword_span: Span) -> Graph {
        let mut items = Vec::new();
        let mut cursor = node.walk();
        for child in node.named_children(&mut cursor) {
            match child.kind() {
                "frame_declaration" => {
                    let kind_node = child.child_by_field_id(fields().kind.get());
                    let kind = match kind_node.map(|k| self.text(k)) {
                        Some("EFFECTOR") => FrameKind::Effector,
                        Some("OBJECT") => FrameKind::Object,
                        _ => FrameKind::Auxiliary,
                    };
                    let mut c = child.walk();
                    let names = child
                        .children_by_field_id(fields().name, &mut c)
                        .filter_map(|n| self.ident(Some(n)))
                        .collect();
                    items.push(GraphItem::Frames(FrameDeclaration {
                        kind,
                        kind_span: kind_node.map_or(span(child), span),
                        names,
                        span: span(child),
                    }));
                }
                "edge_declaration" => {
                    let (Some(name), Some(source), Some(target)) = (
                        self.ident(child.child_by_field_id(fields().name.get())),
                        self.ident(child.child_by_field_id(fields().source.get())),
                        self.ident(child.child_by_field_id(fields().target.get())),
                    ) else {
                        continue;
                    };
                    items.push(GraphItem::Edge(Edge {
                        name,
                        source,
                        target,
                        span: span(child),
                    }));
                }
                _ => {}
            }
        }
        Graph {
            items,
            keyword_span,
            span: span(node),
        }
    }

    fn relations(&mut self, node: Node<'_>, keyword_span: Span) -> Relations {
        let mut items = Vec::new();
        let mut cursor = node.walk();
        for child in node.named_children(&mut cursor) {
            if child.kind() != "relation_item" {
                continue;
            }
            let Some(name) = self.ident(child.child_by_field_id(fields().name.get())) else {
                continue;
            };
            let body = child
                .child_by_field_id(fields().body.get())
                .map(|b| self.constraint(b));
            let termination = child.child_by_field_id(fields().termination.get()).map(|t| {
                let mut c = t.walk();
                let items = t
                    .named_children(&mut c)
                    .filter(|i| i.kind() == "termination_item")
                    .filter_map(|i| {
                        Some(TerminationItem {
                            name: self.ident(i.child_by_field_id(fields().name.get()))?,
                            body: i.child_by_field_id(fields().body.get()).map(|b| self.constraint(b)),
                            span: span(i),
                        })
                    })
                    .collect::<Vec<_>>();
                let keyword_span = t.child(0).map_or(span(t), span);
                if items.is_empty() {
                    self.diagnostics.push(
                        Diagnostic::error(codes::EMPTY_TERMINATION.code, keyword_span, "`TERMINATION:` without entries")
                            .with_help("add entries `NAME : condition`, indented further than the relation's name, or remove `TERMINATION:`"),
                    );
                }
                TerminationClause { items, keyword_span, span: span(t) }
            });
            items.push(Relation {
                name,
                body,
                termination,
                span: span(child),
            });
        }
        Relations {
            items,
            keyword_span,
            span: span(node),
        }
    }

    fn termination_conditions(
        &mut self,
        node: Node<'_>,
        keyword_span: Span,
    ) -> TerminationConditions {
        let mut cursor = node.walk();
        let items = node
            .named_children(&mut cursor)
            .filter(|i| i.kind() == "overall_condition_item")
            .filter_map(|i| {
                Some(OverallItem {
                    name: self.ident(i.child_by_field_id(fields().name.get()))?,
                    body: i
                        .child_by_field_id(fields().body.get())
                        .map(|b| self.overall(b)),
                    span: span(i),
                })
            })
            .collect();
        TerminationConditions {
            items,
            keyword_span,
            span: span(node),
        }
    }

    fn overall(&mut self, node: Node<'_>) -> Overall {
        let kind = match node.kind() {
            "end_condition" => {
                let value = node.child_by_field_id(fields().value.get());
                let text = value.map_or("1", |v| self.text(v));
                if text.parse::<f64>().ok() != Some(1.0) {
                    self.diagnostics.push(
                        Diagnostic::error(codes::END_CONDITION_NOT_ONE.code, value.map_or(span(node), span), format!("`T = {text}` is not an overall condition"))
                            .with_help("formal time ends at `T = 1`; other moments are single conditions of a relation (e.g. `DURATION > 20 s`)")
                            .with_suggestion("write `T = 1`", value.map_or(span(node), span), "1"),
                    );
                }
                OverallKind::End
            }
            "condition_reference" => match self.ident(node.named_child(0)) {
                Some(i) => OverallKind::Reference(i),
                None => OverallKind::Missing,
            },
            "not_condition" => OverallKind::Not(Box::new(self.overall_field(node, fields().body))),
            "parenthesized_condition" => {
                OverallKind::Paren(Box::new(self.overall_field(node, fields().body)))
            }
            "binary_condition" => {
                let left = Box::new(self.overall_field(node, fields().left));
                let right = Box::new(self.overall_field(node, fields().right));
                match node
                    .child_by_field_id(fields().operator.get())
                    .map(|o| self.text(o))
                {
                    Some("AND") => OverallKind::And(left, right),
                    _ => OverallKind::Or(left, right),
                }
            }
            _ => OverallKind::Missing,
        };
        Overall {
            kind,
            span: span(node),
        }
    }

    fn overall_field(&mut self, node: Node<'_>, field: FieldId) -> Overall {
        match node.child_by_field_id(field.get()) {
            Some(n) => self.overall(n),
            None => Overall {
                kind: OverallKind::Missing,
                span: Span::empty(node.end_byte()),
            },
        }
    }

    fn constraint_field(&mut self, node: Node<'_>, field: FieldId) -> Constraint {
        match node.child_by_field_id(field.get()) {
            Some(n) => self.constraint(n),
            None => Constraint {
                kind: ConstraintKind::Missing,
                span: Span::empty(node.end_byte()),
            },
        }
    }

    pub fn constraint(&mut self, node: Node<'_>) -> Constraint {
        let kind = match node.kind() {
            "binary_constraint" => {
                let left = Box::new(self.constraint_field(node, fields().left));
                let right = Box::new(self.constraint_field(node, fields().right));
                match node
                    .child_by_field_id(fields().operator.get())
                    .map(|o| self.text(o))
                {
                    Some("AND") => ConstraintKind::And(left, right),
                    _ => ConstraintKind::Or(left, right),
                }
            }
            "not_constraint" => {
                ConstraintKind::Not(Box::new(self.constraint_field(node, fields().body)))
            }
            "parenthesized_constraint" => {
                ConstraintKind::Paren(Box::new(self.constraint_field(node, fields().body)))
            }
            "fixed_constraint" => ConstraintKind::Fixed(self.pose_field(node)),
            "start_constraint" => ConstraintKind::Start(self.pose_field(node)),
            "goal_constraint" => ConstraintKind::Goal(self.pose_field(node)),
            "interpolation_constraint" => self.interpolation(node),
            "comparison_constraint" => {
                let op_node = node.child_by_field_id(fields().operator.get());
                ConstraintKind::Compare(Comparison {
                    left: self.expr_field(node, fields().left),
                    op: op_node
                        .and_then(|o| CompareOp::from_text(self.text(o)))
                        .unwrap_or(CompareOp::Eq),
                    op_span: op_node.map_or(span(node), span),
                    right: self.expr_field(node, fields().right),
                    unit: self.unit(node.child_by_field_id(fields().unit.get())),
                })
            }
            "range_constraint" => ConstraintKind::Range(RangeConstraint {
                value: self.expr_field(node, fields().value),
                lower: self.expr_field(node, fields().lower),
                upper: self.expr_field(node, fields().upper),
                unit: self.unit(node.child_by_field_id(fields().unit.get())),
            }),
            "track_constraint" => match self.ident(node.child_by_field_id(fields().dof.get())) {
                Some(dof) => ConstraintKind::Track(dof),
                None => ConstraintKind::Missing,
            },
            _ => ConstraintKind::Missing,
        };
        Constraint {
            kind,
            span: span(node),
        }
    }

    fn interpolation(&mut self, node: Node<'_>) -> ConstraintKind {
        let kind_node = node.child_by_field_id(fields().kind.get());
        let kind = kind_node
            .and_then(|k| InterpolationKind::from_keyword(self.text(k)))
            .unwrap_or(InterpolationKind::Linear);
        let kind_span = kind_node.map_or(span(node), span);
        let mut cursor = node.walk();
        let pose_nodes: Vec<Node<'_>> = node
            .children_by_field_id(fields().pose, &mut cursor)
            .collect();
        let poses: Vec<Pose> = pose_nodes.into_iter().map(|p| self.pose(p)).collect();
        if let Some(end) = node.child_by_field_id(fields().end.get()) {
            let end_text = self.text(end);
            if !end.is_missing()
                && !end.has_error()
                && end_text != "END_INTERPOLATED"
                && end_text != format!("END_{}", kind.keyword())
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

    fn pose_field(&mut self, node: Node<'_>) -> Pose {
        match node.child_by_field_id(fields().value.get()) {
            Some(p) => self.pose(p),
            None => Pose {
                elements: Vec::new(),
                span: Span::empty(node.end_byte()),
            },
        }
    }

    fn pose(&mut self, node: Node<'_>) -> Pose {
        let mut cursor = node.walk();
        let element_nodes: Vec<Node<'_>> = node
            .children_by_field_id(fields().element, &mut cursor)
            .collect();
        let elements: Vec<Expr> = element_nodes.into_iter().map(|e| self.expr(e)).collect();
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

    fn unit(&mut self, node: Option<Node<'_>>) -> Option<UnitLit> {
        let node = node?;
        let unit = Unit::parse(self.text(node))?;
        Some(UnitLit {
            unit,
            span: span(node),
        })
    }

    fn expr_field(&mut self, node: Node<'_>, field: FieldId) -> Expr {
        match node.child_by_field_id(field.get()) {
            Some(n) => self.expr(n),
            None => Expr {
                kind: ExprKind::Missing,
                span: Span::empty(node.end_byte()),
            },
        }
    }

    pub fn expr(&mut self, node: Node<'_>) -> Expr {
        let kind = match node.kind() {
            "number_literal" => {
                let number = node.child_by_field_id(fields().value.get());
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
                    unit: self.unit(node.child_by_field_id(fields().unit.get())),
                }
            }
            "pi_literal" => ExprKind::Pi,
            "identifier" => match self.ident(Some(node)) {
                Some(i) => ExprKind::Name(i),
                None => ExprKind::Missing,
            },
            "vector_literal" => {
                let mut cursor = node.walk();
                let nodes: Vec<Node<'_>> = node
                    .children_by_field_id(fields().element, &mut cursor)
                    .collect();
                let elements: Vec<Expr> = nodes.into_iter().map(|e| self.expr(e)).collect();
                if elements.len() != 3 && !node.has_error() {
                    self.diagnostics.push(
                        Diagnostic::error(codes::VECTOR_ARITY.code, span(node), format!("a vector has three components, this one has {}", elements.len()))
                            .with_help("write `(x, y, z)`; a pose `(TX, TY, TZ, RX, RY, RZ)` is a constraint of its own, not a value"),
                    );
                }
                ExprKind::Vector(elements)
            }
            "parenthesized_expression" => {
                ExprKind::Paren(Box::new(self.expr_field(node, fields().body)))
            }
            "unary_expression" => ExprKind::Unary {
                op: match node
                    .child_by_field_id(fields().operator.get())
                    .map(|o| self.text(o))
                {
                    Some("+") => UnaryOp::Plus,
                    _ => UnaryOp::Neg,
                },
                operand: Box::new(self.expr_field(node, fields().operand)),
            },
            "binary_expression" => ExprKind::Binary {
                op: match node
                    .child_by_field_id(fields().operator.get())
                    .map(|o| self.text(o))
                {
                    Some("+") => BinaryOp::Add,
                    Some("-") => BinaryOp::Sub,
                    Some("/") => BinaryOp::Div,
                    Some("×") => BinaryOp::Cross,
                    _ => BinaryOp::Mul,
                },
                left: Box::new(self.expr_field(node, fields().left)),
                right: Box::new(self.expr_field(node, fields().right)),
            },
            "call_expression" => self.call(node),
            "member_expression" => {
                match (
                    self.ident(node.child_by_field_id(fields().object.get())),
                    self.ident(node.child_by_field_id(fields().member.get())),
                ) {
                    (Some(object), Some(member)) => ExprKind::Member { object, member },
                    _ => ExprKind::Missing,
                }
            }
            _ => ExprKind::Missing,
        };
        Expr {
            kind,
            span: span(node),
        }
    }

    fn call(&mut self, node: Node<'_>) -> ExprKind {
        let Some(function_node) = node.child_by_field_id(fields().function.get()) else {
            return ExprKind::Missing;
        };
        let (qualifier, function) = match function_node.kind() {
            "member_expression" => (
                self.ident(function_node.child_by_field_id(fields().object.get())),
                self.ident(function_node.child_by_field_id(fields().member.get())),
            ),
            _ => (None, self.ident(Some(function_node))),
        };
        let Some(mut function) = function else {
            return ExprKind::Missing;
        };
        let mut args = Vec::new();
        if let Some(list) = node.child_by_field_id(fields().arguments.get()) {
            let mut cursor = list.walk();
            let nodes: Vec<Node<'_>> = list
                .children_by_field_id(fields().argument, &mut cursor)
                .collect();
            args = nodes.into_iter().map(|a| self.expr(a)).collect();
        }
        if qualifier.is_none() {
            let canonical = canonical_function(&function.text);
            if canonical != function.text {
                function.text = canonical.to_string();
            }
            if function.text == "CROSS" && args.len() == 2 {
                let right = args.pop().map(Box::new);
                let left = args.pop().map(Box::new);
                if let (Some(left), Some(right)) = (left, right) {
                    return ExprKind::Binary {
                        op: BinaryOp::Cross,
                        left,
                        right,
                    };
                }
            }
        }
        ExprKind::Call {
            qualifier,
            function,
            args,
        }
    }
}
