//! Lowering of constraints, interpolations and poses.

use coplan_diagnostics::{Diagnostic, Span};
use tree_sitter::Node;

use super::exprs::numeric_element;
use super::*;
use crate::codes;

impl<'t> Lowerer<'_, 't> {
    /// `child` lowered, or a missing constraint at the end of `node`.
    pub(super) fn constraint_or_missing(
        &mut self,
        node: Node<'t>,
        child: Option<Node<'t>>,
    ) -> Constraint {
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
    pub(super) fn constraint_chain(&mut self, node: Node<'t>) -> ConstraintKind {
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
    pub(super) fn constraint_kind(&mut self, node: Node<'t>) -> ConstraintKind {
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
    pub(super) fn constraint_body(&mut self, node: Node<'t>, count: usize) -> Constraint {
        let body = match self.at(node, count, [1]) {
            Some([body]) => body,
            None => self.find_field(node, fields().body),
        };
        self.constraint_or_missing(node, body)
    }

    pub(super) fn comparison(&mut self, node: Node<'t>) -> ConstraintKind {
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

    pub(super) fn range(&mut self, node: Node<'t>) -> ConstraintKind {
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

    pub(super) fn track(&mut self, node: Node<'t>) -> ConstraintKind {
        let dof = match self.at(node, 4, [2]) {
            Some([dof]) => dof,
            None => self.find_field(node, fields().dof),
        };
        match self.ident(dof) {
            Some(dof) => ConstraintKind::Track(dof),
            None => ConstraintKind::Missing,
        }
    }

    pub(super) fn interpolation(&mut self, node: Node<'t>) -> ConstraintKind {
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

    pub(super) fn pose_field(&mut self, node: Node<'t>) -> Pose {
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
    pub(super) fn exprs(&mut self, node: Node<'t>, field: FieldId) -> Vec<Expr> {
        let start = self.push_items(node, field);
        let mut exprs = Vec::with_capacity(self.scratch.len() - start);
        for i in start..self.scratch.len() {
            let expr = self.expr(self.scratch[i]);
            exprs.push(expr);
        }
        self.scratch.truncate(start);
        exprs
    }

    pub(super) fn pose(&mut self, node: Node<'t>) -> Pose {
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
    pub(super) fn numeric_pose(&self, node: Node<'t>) -> Option<Vec<Expr>> {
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

    pub(super) fn unit(&mut self, node: Option<Node<'_>>) -> Option<UnitLit> {
        let node = node?;
        let unit = Unit::parse(self.text(node))?;
        Some(UnitLit {
            unit,
            span: span(node),
        })
    }
}
