//! Lowering of the sections: task, graph, relations, termination conditions.

use coplan_diagnostics::{Diagnostic, Span};
use tree_sitter::Node;

use super::*;
use crate::codes;

impl<'t> Lowerer<'_, 't> {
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

    pub(super) fn graph(&mut self, node: Node<'t>, keyword_span: Span) -> Graph {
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

    pub(super) fn relations(&mut self, node: Node<'t>, keyword_span: Span) -> Relations {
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
    pub(super) fn named_items<T>(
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

    pub(super) fn termination_clause(&mut self, t: Node<'t>) -> TerminationClause {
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

    pub(super) fn termination_conditions(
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

    pub(super) fn overall(&mut self, node: Node<'t>) -> Overall {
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

    pub(super) fn overall_kind(&mut self, node: Node<'t>) -> OverallKind {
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
    pub(super) fn end_condition(&mut self, node: Node<'t>) {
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
    pub(super) fn overall_or_missing(
        &mut self,
        node: Node<'t>,
        child: Option<Node<'t>>,
    ) -> Overall {
        match child {
            Some(n) => self.overall(n),
            None => Overall {
                kind: OverallKind::Missing,
                span: Span::empty(node.end_byte()),
            },
        }
    }
}
