//! Name occurrences: every use of a frame, relation, termination
//! condition, real variable, selector, the time `t`, the task's and the
//! environment's name, with the definition each resolves to (the IDE's
//! navigation, highlighting and rename read this instead of resolving names
//! themselves). It works on the syntax tree alone, so that a file with
//! syntax errors still has its names.

use std::collections::{HashMap, HashSet};

use coplan_diagnostics::Span;
use coplan_syntax::ast::{
    self, Constraint, ConstraintKind, Expr, ExprKind, GraphItem, Overall, OverallKind, Pose,
};
use coplan_syntax::builtins;
use serde::Serialize;

use crate::TaskIr;

/// What a name names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum NameKind {
    /// A coordinate frame (declared in GRAPH, or the world).
    Frame,
    /// A relation (a GRAPH edge and its RELATIONS entry).
    Relation,
    /// A single termination condition of a relation.
    SingleTermination,
    /// An overall termination condition (its result name).
    OverallTermination,
    /// A real variable (a free parameter of the task).
    Variable,
    /// A built-in selector or function (`TZ`, `FORCE`, `ORIGIN`, `DIST`, …).
    Selector,
    /// The formal time `t`.
    Time,
    /// The task's name.
    Task,
    /// The ENVIRONMENT's name (a cell).
    Environment,
}

impl NameKind {
    /// True for the kinds that go-to-definition, references and rename know.
    pub fn is_navigable(self) -> bool {
        matches!(
            self,
            NameKind::Frame
                | NameKind::Relation
                | NameKind::SingleTermination
                | NameKind::OverallTermination
                | NameKind::Variable
        )
    }
}

/// One occurrence of a name.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Occurrence {
    /// What it names.
    pub kind: NameKind,
    /// The name.
    pub name: String,
    /// Where.
    pub span: Span,
    /// True at the declaration (a frame in `EFFECTOR/OBJECT/FRAME`, a
    /// relation's GRAPH edge, a termination entry, the first use of a world
    /// frame that is not declared, the first use of a real variable).
    pub is_definition: bool,
    /// Where the name it resolves to is defined (the span of the defining
    /// occurrence; itself at a definition), for the kinds that are
    /// [navigable](NameKind::is_navigable); `None` for built-ins and for
    /// names without a definition.
    pub definition: Option<Span>,
}

struct Builder<'a> {
    frames: HashSet<&'a str>,
    relations: HashSet<&'a str>,
    out: Vec<Occurrence>,
}

/// Every name occurrence of `task` in source order, each with the definition
/// it resolves to. `ir` (when semantic analysis ran) adds the frames it knows
/// beyond the declarations, such as the world used only as a qualifier.
pub fn occurrences(task: &ast::Task, ir: Option<&TaskIr>) -> Vec<Occurrence> {
    let mut b = Builder {
        frames: HashSet::new(),
        relations: HashSet::new(),
        out: Vec::new(),
    };
    if let Some(ir) = ir {
        for f in &ir.frames {
            b.frames.insert(f.name.as_str());
        }
    }
    if let Some(n) = &task.name {
        b.push(NameKind::Task, n, true);
    }
    if let Some(n) = &task.environment {
        b.push(NameKind::Environment, n, true);
    }
    if let Some(graph) = &task.graph {
        for item in &graph.items {
            match item {
                GraphItem::Frames(decl) => {
                    for n in &decl.names {
                        b.frames.insert(n.text.as_str());
                        b.push(NameKind::Frame, n, true);
                    }
                }
                GraphItem::Edge(e) => {
                    b.relations.insert(e.name.text.as_str());
                    b.frames.insert(e.source.text.as_str());
                    b.frames.insert(e.target.text.as_str());
                    b.push(NameKind::Relation, &e.name, true);
                    b.push(NameKind::Frame, &e.source, false);
                    b.push(NameKind::Frame, &e.target, false);
                }
            }
        }
    }
    if let Some(rels) = &task.relations {
        for r in &rels.items {
            b.push(NameKind::Relation, &r.name, false);
            if let Some(c) = &r.body {
                b.constraint(c);
            }
            if let Some(t) = &r.termination {
                for item in &t.items {
                    b.push(NameKind::SingleTermination, &item.name, true);
                    if let Some(c) = &item.body {
                        b.constraint(c);
                    }
                }
            }
        }
    }
    if let Some(g) = &task.global_constraint {
        if let Some(c) = &g.body {
            b.constraint(c);
        }
    }
    if let Some(tc) = &task.termination_conditions {
        for item in &tc.items {
            b.push(NameKind::OverallTermination, &item.name, true);
            if let Some(o) = &item.body {
                b.overall(o);
            }
        }
    }
    let mut out = b.out;
    out.sort_by_key(|o| (o.span.start, o.span.end));
    // A name that is used but never declared (the world, a real
    // variable) is defined at its first occurrence.
    let mut defined: HashSet<(NameKind, String)> = out
        .iter()
        .filter(|o| o.is_definition)
        .map(|o| (o.kind, o.name.clone()))
        .collect();
    for o in &mut out {
        if matches!(o.kind, NameKind::Frame | NameKind::Variable)
            && defined.insert((o.kind, o.name.clone()))
        {
            o.is_definition = true;
        }
    }
    link_definitions(&mut out);
    out
}

/// Sets every navigable occurrence's `definition` to the span of the
/// defining occurrence of the same kind and name.
fn link_definitions(out: &mut [Occurrence]) {
    let definitions: HashMap<(NameKind, String), Span> = out
        .iter()
        .filter(|o| o.is_definition && o.kind.is_navigable())
        .map(|o| ((o.kind, o.name.clone()), o.span))
        .rev()
        .collect();
    for o in out.iter_mut().filter(|o| o.kind.is_navigable()) {
        o.definition = definitions.get(&(o.kind, o.name.clone())).copied();
    }
}

impl<'a> Builder<'a> {
    fn push(&mut self, kind: NameKind, ident: &ast::Ident, is_definition: bool) {
        if ident.text.is_empty() {
            return;
        }
        self.out.push(Occurrence {
            kind,
            name: ident.text.clone(),
            span: ident.span,
            is_definition,
            definition: None,
        });
    }

    /// A frame or relation name used as a qualifier or member object.
    fn qualifier(&mut self, ident: &ast::Ident) {
        let kind = if self.relations.contains(ident.text.as_str()) {
            NameKind::Relation
        } else {
            NameKind::Frame
        };
        self.push(kind, ident, false);
    }

    fn constraint(&mut self, c: &Constraint) {
        match &c.kind {
            ConstraintKind::And(items) | ConstraintKind::Or(items) => {
                for x in items {
                    self.constraint(x);
                }
            }
            ConstraintKind::Not(a) | ConstraintKind::Paren(a) => self.constraint(a),
            ConstraintKind::Fixed(p) | ConstraintKind::Start(p) | ConstraintKind::Goal(p) => {
                self.pose(p)
            }
            ConstraintKind::Interpolated(i) => {
                for p in &i.poses {
                    self.pose(p);
                }
            }
            ConstraintKind::Compare(cmp) => {
                self.expr(&cmp.left);
                self.expr(&cmp.right);
            }
            ConstraintKind::Range(r) => {
                self.expr(&r.value);
                self.expr(&r.lower);
                self.expr(&r.upper);
            }
            ConstraintKind::Track(dof) => self.push(NameKind::Selector, dof, false),
            ConstraintKind::Missing => {}
        }
    }

    fn pose(&mut self, p: &Pose) {
        for e in &p.elements {
            self.expr(e);
        }
    }

    fn expr(&mut self, e: &Expr) {
        match &e.kind {
            ExprKind::Name(ident) => {
                let name = ident.text.as_str();
                let kind = if builtins::builtin_named(name).is_some() {
                    NameKind::Selector
                } else if name == "t" {
                    NameKind::Time
                } else if self.relations.contains(name) {
                    NameKind::Relation
                } else if self.frames.contains(name) {
                    NameKind::Frame
                } else {
                    NameKind::Variable
                };
                self.push(kind, ident, false);
            }
            ExprKind::Vector(items) => {
                for i in items {
                    self.expr(i);
                }
            }
            ExprKind::Paren(a) => self.expr(a),
            ExprKind::Unary { operand, .. } => self.expr(operand),
            ExprKind::Binary { first, rest } => {
                self.expr(first);
                for step in rest {
                    self.expr(&step.right);
                }
            }
            ExprKind::Call {
                qualifier,
                function,
                args,
            } => {
                if let Some(q) = qualifier {
                    self.qualifier(q);
                }
                // `CROSS(a, b)` is lowered to a binary expression; anything
                // else in function position is a selector or function.
                self.push(NameKind::Selector, function, false);
                for a in args {
                    self.expr(a);
                }
            }
            ExprKind::Member { object, member } => {
                self.qualifier(object);
                self.push(NameKind::Selector, member, false);
            }
            ExprKind::Number { .. } | ExprKind::Pi | ExprKind::Missing => {}
        }
    }

    fn overall(&mut self, o: &Overall) {
        match &o.kind {
            OverallKind::Reference(ident) => self.push(NameKind::SingleTermination, ident, false),
            OverallKind::Not(a) | OverallKind::Paren(a) => self.overall(a),
            OverallKind::And(items) | OverallKind::Or(items) => {
                for x in items {
                    self.overall(x);
                }
            }
            OverallKind::End | OverallKind::Missing => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_use_resolves_to_its_definition() {
        let text = "TASK: T\nENVIRONMENT: Zwei_Pumas\nGRAPH:\n  OBJECT Block\n  Transport : Block -> Welt\nRELATIONS:\n  Transport : DIST(Block.ORIGIN, Welt.ORIGIN) < h\n";
        let parse = coplan_syntax::parse(text);
        let all = occurrences(&parse.ast, None);
        let block_decl = text.find("Block").unwrap();
        let edge = text.find("Transport").unwrap();
        for o in &all {
            match (o.kind, o.name.as_str()) {
                (NameKind::Frame, "Block") => {
                    assert_eq!(o.definition.map(|d| d.start), Some(block_decl))
                }
                (NameKind::Relation, _) => assert_eq!(o.definition.map(|d| d.start), Some(edge)),
                (NameKind::Variable, "h") => assert_eq!(o.definition, Some(o.span)),
                (NameKind::Selector, _) => assert_eq!(o.definition, None),
                _ => {}
            }
        }
        assert_eq!(all.iter().filter(|o| o.kind == NameKind::Frame).count(), 5);
    }
}
