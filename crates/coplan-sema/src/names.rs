//! Names (CP10xx): frames, relations, descriptions, the environment's
//! manipulators, objects and named frames, real variables.

use std::collections::HashMap;

use coplan_diagnostics::Span;
use coplan_syntax::ast::{self, FrameKind, GraphItem};
use coplan_syntax::suggest::did_you_mean;

use crate::codes::{self, diag};
use crate::ir::{Frame, FrameRole, Relation, RelationConstraints};
use crate::{Checker, ir};

impl Checker<'_> {
    /// `EFFECTOR`/`OBJECT`/`FRAME` lines.
    pub(crate) fn declare_frames(&mut self) {
        let Some(graph) = &self.ast.graph else { return };
        for item in &graph.items {
            let GraphItem::Frames(decl) = item else {
                continue;
            };
            for name in &decl.names {
                if let Some(&previous) = self.frame_names.get(&name.text) {
                    let prev_span = self.ir.frames[previous].span;
                    self.emit(
                        diag(
                            &codes::DUPLICATE_FRAME,
                            name.span,
                            format!("frame `{}` is declared twice", name.text),
                        )
                        .with_label(prev_span, "first declared here")
                        .with_help("a frame is declared once, with one kind: remove this declaration or rename the frame"),
                    );
                    continue;
                }
                let world = Self::is_world_name(&name.text);
                if world && decl.kind != FrameKind::Auxiliary {
                    self.emit(
                        diag(
                            &codes::WORLD_DECLARED_AS,
                            name.span,
                            format!(
                                "the world `{}` is declared as {}",
                                name.text,
                                decl.kind.keyword()
                            ),
                        )
                        .with_help(
                            "the world is an auxiliary frame: write `FRAME Welt` or leave it out",
                        ),
                    );
                }
                let role = if world {
                    FrameRole::World
                } else {
                    match decl.kind {
                        FrameKind::Effector => {
                            self.check_manipulator(name);
                            FrameRole::Effector {
                                manipulator: name.text.clone(),
                            }
                        }
                        FrameKind::Object => {
                            self.check_object(name);
                            FrameRole::Object {
                                cell_object: name.text.clone(),
                            }
                        }
                        FrameKind::Auxiliary => FrameRole::Auxiliary,
                    }
                };
                let kind = if world {
                    FrameKind::Auxiliary
                } else {
                    decl.kind
                };
                self.frame_names
                    .insert(name.text.clone(), self.ir.frames.len());
                self.ir.frames.push(Frame {
                    name: name.text.clone(),
                    kind,
                    span: name.span,
                    role,
                });
            }
        }
    }

    fn check_manipulator(&mut self, name: &ast::Ident) {
        let Some(env) = self.env else { return };
        if env.has_manipulator(&name.text) {
            return;
        }
        let mut d = diag(
            &codes::UNKNOWN_MANIPULATOR,
            name.span,
            format!(
                "`{}` is not a manipulator of the environment `{}`",
                name.text, env.name
            ),
        );
        let free = env
            .manipulators
            .iter()
            .map(String::as_str)
            .filter(|m| !self.frame_names.contains_key(*m));
        if let Some(s) = did_you_mean(&name.text, free) {
            d = d.with_help(rename_help(&name.text, s));
        }
        d = d.with_help(format!(
            "the manipulators of `{}` are {}",
            env.name,
            list(env.manipulators.iter().map(String::as_str))
        ));
        self.emit(d);
    }

    fn check_object(&mut self, name: &ast::Ident) {
        let Some(env) = self.env else { return };
        if env.object(&name.text).is_some() {
            return;
        }
        let mut d = diag(
            &codes::UNKNOWN_OBJECT,
            name.span,
            format!(
                "`{}` is not an object of the environment `{}`",
                name.text, env.name
            ),
        );
        let free = env
            .objects
            .iter()
            .map(|o| o.name.as_str())
            .filter(|o| !self.frame_names.contains_key(*o));
        if let Some(s) = did_you_mean(&name.text, free) {
            d = d.with_help(rename_help(&name.text, s));
        }
        d = d.with_help(format!(
            "the objects of `{}` are {}",
            env.name,
            list(env.objects.iter().map(|o| o.name.as_str()))
        ));
        self.emit(d);
    }

    /// Resolves a frame name of an edge; the world exists without declaration.
    fn resolve_edge_frame(&mut self, name: &ast::Ident) -> Option<ir::FrameId> {
        if let Some(&id) = self.frame_names.get(&name.text) {
            return Some(id);
        }
        if Self::is_world_name(&name.text) {
            return Some(self.world_frame(name.span, &name.text));
        }
        let mut candidates: Vec<&str> = self.ir.frames.iter().map(|f| f.name.as_str()).collect();
        if !self.ir.frames.iter().any(|f| f.role == FrameRole::World) {
            candidates.extend(["Welt", "World"]);
        }
        let close = did_you_mean(&name.text, candidates).map(str::to_owned);
        let d = match self.declared().other_kind(&name.text, NameKind::Frame) {
            Some((kind, at)) => {
                let d = self.wrong_kind(name, kind, at, "a frame");
                match &close {
                    Some(_) => d,
                    None => d.with_help(format!(
                        "an edge `R : A -> B` connects two frames: name one of {}, or declare a frame with `FRAME`",
                        list(self.ir.frames.iter().take(8).map(|f| f.name.as_str()))
                    )),
                }
            }
            None => {
                let d = diag(
                    &codes::UNDEFINED_FRAME,
                    name.span,
                    format!("frame `{}` is not declared", name.text),
                );
                match &close {
                    Some(_) => d,
                    None => d.with_help(format!(
                        "declare it with `EFFECTOR {0}`, `OBJECT {0}` or `FRAME {0}`",
                        name.text
                    )),
                }
            }
        };
        let d = match close {
            Some(s) => d
                .with_help(format!("did you mean the frame `{s}`?"))
                .with_suggestion(format!("replace with `{s}`"), name.span, s),
            None => d,
        };
        self.emit(d);
        None
    }

    /// The world frame, added (undeclared) on first use.
    pub(crate) fn world_frame(&mut self, span: Span, name: &str) -> ir::FrameId {
        if let Some(id) = self
            .ir
            .frames
            .iter()
            .position(|f| f.role == FrameRole::World)
        {
            return id;
        }
        let id = self.ir.frames.len();
        self.frame_names.insert(name.to_string(), id);
        self.ir.frames.push(Frame {
            name: name.to_string(),
            kind: FrameKind::Auxiliary,
            span,
            role: FrameRole::World,
        });
        id
    }

    /// `R : A -> B` lines.
    pub(crate) fn declare_edges(&mut self) {
        let Some(graph) = &self.ast.graph else { return };
        let mut pairs: HashMap<(ir::FrameId, ir::FrameId), usize> = HashMap::new();
        for item in &graph.items {
            let GraphItem::Edge(edge) = item else {
                continue;
            };
            let source = self.resolve_edge_frame(&edge.source);
            let target = self.resolve_edge_frame(&edge.target);
            if let Some(&previous) = self.relation_names.get(&edge.name.text) {
                let prev = self.ir.relations[previous].edge_span;
                self.emit(
                    diag(
                        &codes::DUPLICATE_RELATION,
                        edge.name.span,
                        format!("relation `{}` is an edge twice", edge.name.text),
                    )
                    .with_label(prev, "first edge here")
                    .with_help("a relation is one edge: rename this one (and its description in RELATIONS)"),
                );
                continue;
            }
            let (Some(source), Some(target)) = (source, target) else {
                self.dropped_edges.insert(edge.name.text.clone());
                continue;
            };
            if source == target {
                self.dropped_edges.insert(edge.name.text.clone());
                self.emit(
                    diag(
                        &codes::SELF_LOOP,
                        edge.span,
                        format!(
                            "relation `{}` connects `{}` with itself",
                            edge.name.text, edge.source.text
                        ),
                    )
                    .with_help("an edge `R : A -> B` gives the pose of A in B; point it at the reference frame"),
                );
                continue;
            }
            let key = (source.min(target), source.max(target));
            let id = self.ir.relations.len();
            if let Some(&other) = pairs.get(&key) {
                let other_rel = &self.ir.relations[other];
                let (oname, ospan) = (other_rel.name.clone(), other_rel.edge_span);
                self.emit(
                    diag(
                        &codes::DUPLICATE_EDGE,
                        edge.span,
                        format!(
                            "relations `{}` and `{}` both connect `{}` and `{}`",
                            oname, edge.name.text, edge.source.text, edge.target.text
                        ),
                    )
                    .with_label(ospan, format!("`{oname}` is here"))
                    .with_help("merge the constraints into one relation with `AND`"),
                );
            }
            pairs.entry(key).or_insert(id);
            self.relation_names.insert(edge.name.text.clone(), id);
            self.relation_name_spans.push(edge.name.span);
            self.ir.relations.push(Relation {
                name: edge.name.text.clone(),
                edge_span: edge.span,
                span: edge.span,
                source,
                target,
                described: false,
                constraints: RelationConstraints::default(),
                terminations: Vec::new(),
            });
        }
    }

    /// Maps `RELATIONS` entries to edges.
    pub(crate) fn attach_descriptions(&mut self) {
        let Some(relations) = &self.ast.relations else {
            return;
        };
        let mut seen: Vec<Option<Span>> = vec![None; self.ir.relations.len()];
        // A misspelt entry is corrected only to an edge that no entry
        // describes: renaming it to a described edge describes that twice.
        let described: std::collections::HashSet<&str> = relations
            .items
            .iter()
            .map(|r| r.name.text.as_str())
            .collect();
        for rel in &relations.items {
            match self.relation_names.get(&rel.name.text) {
                Some(&id) => {
                    if let Some(prev) = seen[id] {
                        self.emit(
                            diag(
                                &codes::DUPLICATE_RELATION,
                                rel.name.span,
                                format!("relation `{}` is described twice", rel.name.text),
                            )
                            .with_label(prev, "first described here")
                            .with_help("join the constraints with `AND` in one description"),
                        );
                        continue;
                    }
                    seen[id] = Some(rel.name.span);
                    self.ir.relations[id].described = true;
                    self.ir.relations[id].span = rel.span;
                }
                None if self.dropped_edges.contains(&rel.name.text) => {}
                None if self
                    .declared()
                    .other_kind(&rel.name.text, NameKind::Relation)
                    .is_some() =>
                {
                    self.description_of_another_kind(&rel.name);
                }
                None => {
                    let mut d = diag(
                        &codes::RELATION_NOT_AN_EDGE,
                        rel.name.span,
                        format!("relation `{}` is not an edge of the graph", rel.name.text),
                    );
                    let names: Vec<&str> = self
                        .ir
                        .relations
                        .iter()
                        .map(|r| r.name.as_str())
                        .filter(|n| !described.contains(n))
                        .collect();
                    if let Some(k) = misspelt_clause_keyword(&rel.name.text) {
                        d = d
                            .with_help(format!("did you mean the keyword `{k}`?"))
                            .with_suggestion(format!("replace with `{k}`"), rel.name.span, k);
                    } else if let Some(s) = did_you_mean(&rel.name.text, names) {
                        let s = s.to_string();
                        d = d
                            .with_help(format!("did you mean the relation `{s}`?"))
                            .with_suggestion(format!("replace with `{s}`"), rel.name.span, s);
                    } else {
                        d = d.with_help(format!(
                            "add an edge `{} : <frame> -> <reference frame>` to the GRAPH",
                            rel.name.text
                        ));
                    }
                    self.emit(d);
                }
            }
        }
        let anchor = relations.keyword_span;
        for id in 0..self.ir.relations.len() {
            if !self.ir.relations[id].described {
                let r = &self.ir.relations[id];
                let d = diag(
                    &codes::EDGE_NOT_DESCRIBED,
                    self.relation_name_spans[id],
                    format!("edge `{}` is not described in RELATIONS", r.name),
                )
                .with_label(anchor, "RELATIONS starts here")
                .with_help(format!(
                    "describe it, or write `{} :` for an unconstrained relation",
                    r.name
                ));
                self.emit(d);
            }
        }
    }

    /// `CP1015` for a RELATIONS entry named after a frame (or a
    /// termination condition): it says which relations there are at it.
    fn description_of_another_kind(&mut self, name: &ast::Ident) {
        let Some((kind, at)) = self.declared().other_kind(&name.text, NameKind::Relation) else {
            return;
        };
        let at_frame: Vec<&str> = match self.frame_names.get(&name.text) {
            Some(&f) => self
                .ir
                .relations
                .iter()
                .filter(|r| r.source == f || r.target == f)
                .map(|r| r.name.as_str())
                .collect(),
            None => Vec::new(),
        };
        let help = if at_frame.is_empty() {
            "RELATIONS describes the edges of the graph by their relation names (`R : A -> B` is described as `R : …`)".to_string()
        } else {
            format!(
                "RELATIONS describes the edges by their relation names; the relations at `{}` are {}",
                name.text,
                list(at_frame.iter().copied())
            )
        };
        let d = self
            .wrong_kind(name, kind, at, "a relation")
            .with_help(help);
        self.emit(d);
    }

    /// Auxiliary frames that no relation positions are named frames of cell
    /// objects; declared frames without edges are unused.
    pub(crate) fn classify_named_frames(&mut self) {
        // Frames of edges dropped for an error reported there are not unused.
        let ast = self.ast;
        let in_edges: std::collections::HashSet<&str> = ast
            .graph
            .iter()
            .flat_map(|g| &g.items)
            .filter_map(|item| match item {
                GraphItem::Edge(e) => Some([e.source.text.as_str(), e.target.text.as_str()]),
                GraphItem::Frames(_) => None,
            })
            .flatten()
            .collect();
        let n = self.ir.frames.len();
        let mut is_source = vec![false; n];
        let mut touched = vec![false; n];
        for r in &self.ir.relations {
            is_source[r.source] = true;
            touched[r.source] = true;
            touched[r.target] = true;
        }
        for id in 0..n {
            let frame = &self.ir.frames[id];
            if frame.role == FrameRole::World {
                continue;
            }
            if !touched[id] && !in_edges.contains(frame.name.as_str()) {
                let d = diag(
                    &codes::UNUSED_FRAME,
                    frame.span,
                    format!("frame `{}` takes part in no relation", frame.name),
                )
                .with_help("remove the declaration or add the relation that uses it");
                self.emit(d);
                continue;
            }
            if !touched[id] || frame.role != FrameRole::Auxiliary || is_source[id] {
                continue;
            }
            let name = frame.name.clone();
            let span = frame.span;
            match self.env {
                None => {
                    self.ir.frames[id].role = FrameRole::NamedFrame {
                        object: None,
                        object_from_frame: None,
                        world_from_frame: None,
                    };
                }
                Some(env) => match env.named_frame(&name) {
                    Some((object, f)) => {
                        self.ir.frames[id].role = FrameRole::NamedFrame {
                            object: Some(object.name.clone()),
                            object_from_frame: Some(f.object_from_frame),
                            world_from_frame: object
                                .world_from_object
                                .map(|w| w * f.object_from_frame),
                        };
                    }
                    None => {
                        let all: Vec<String> = env
                            .objects
                            .iter()
                            .flat_map(|o| {
                                o.frames
                                    .iter()
                                    .map(move |f| format!("{}.{}", o.name, f.name))
                            })
                            .collect();
                        let short: Vec<&str> = env
                            .objects
                            .iter()
                            .chain(&env.obstacles)
                            .flat_map(|o| o.frames.iter().map(|f| f.name.as_str()))
                            .collect();
                        let mut d = diag(
                            &codes::UNKNOWN_NAMED_FRAME,
                            span,
                            format!(
                                "`{name}` is positioned by no relation and is no named frame of an object of `{}`",
                                env.name
                            ),
                        );
                        let short = short
                            .into_iter()
                            .filter(|f| !self.frame_names.contains_key(*f));
                        if let Some(s) = did_you_mean(&name, short) {
                            d = d.with_help(rename_help(&name, s));
                        }
                        d = d.with_help(if all.is_empty() {
                            format!("the objects of `{}` have no named frames; position `{name}` by a relation (`R : {name} -> …`)", env.name)
                        } else {
                            format!(
                                "named frames of `{}`: {}; or position `{name}` by a relation",
                                env.name,
                                list(all.iter().map(String::as_str))
                            )
                        });
                        self.emit(d);
                    }
                },
            }
        }
    }

    /// Records a use of a real variable.
    pub(crate) fn use_variable(&mut self, name: &str, span: Span) {
        if let Some(&i) = self.variables.get(name) {
            self.ir.real_variables[i].uses.push(span);
            return;
        }
        self.variables
            .insert(name.to_string(), self.ir.real_variables.len());
        self.ir.real_variables.push(ir::RealVariable {
            name: name.to_string(),
            dimension: None,
            uses: vec![span],
        });
    }

    /// One information per real variable.
    pub(crate) fn report_variables(&mut self) {
        let vars = self.ir.real_variables.clone();
        for v in &vars {
            let quantity = v
                .dimension
                .map(|d| format!(" ({})", crate::types::describe_dim(d)))
                .unwrap_or_default();
            let mut d = diag(
                &codes::REAL_VARIABLE,
                v.uses[0],
                format!("`{}` is a real variable{quantity}", v.name),
            )
            .with_help(format!(
                "a build needs a value for it: `{0} = …` under `[variables]` in the project's coplan.toml, or `coplanc build --set {0}=…`",
                v.name
            ));
            for u in &v.uses[1..] {
                d = d.with_label(*u, "used again here");
            }
            self.emit(d);
        }
    }
}

/// The clause keyword (`START`, `FIXED` …) that an upper-case RELATIONS
/// entry such as `STRAT :` misspells: the parser read it as a relation name.
fn misspelt_clause_keyword(name: &str) -> Option<&'static str> {
    use coplan_syntax::builtins::{KEYWORDS, KeywordKind};
    if name.len() < 2 || !name.chars().all(|c| c.is_ascii_uppercase() || c == '_') {
        return None;
    }
    let clauses = KEYWORDS
        .iter()
        .filter(|k| {
            matches!(
                k.kind,
                KeywordKind::RelationClause | KeywordKind::Interpolation
            )
        })
        .flat_map(|k| std::iter::once(k.name).chain(k.aliases.iter().copied()));
    did_you_mean(name, clauses)
}

/// The help for a declaration that is probably a misspelt name of the cell.
/// It is no machine-applicable fix: the declaration and every use of it are
/// renamed together, and a fix is one replacement.
fn rename_help(written: &str, meant: &str) -> String {
    format!("did you mean `{meant}`? rename `{written}` here and where it is used")
}

/// `a`, `b` and `c` in backticks.
pub(crate) fn list<'s>(items: impl IntoIterator<Item = &'s str>) -> String {
    let items: Vec<String> = items.into_iter().map(|s| format!("`{s}`")).collect();
    if items.is_empty() {
        "none".to_string()
    } else {
        items.join(", ")
    }
}

/// What kind of thing a name is declared as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum NameKind {
    /// `EFFECTOR`, `OBJECT` or `FRAME`.
    Frame,
    /// The name of an edge of the graph.
    Relation,
    /// A name in a relation's `TERMINATION:` list.
    SingleTermination,
    /// A name in `TERMINATION_CONDITIONS`.
    OverallTermination,
}

impl NameKind {
    /// The kind with its article, for messages.
    pub(crate) fn described(self) -> &'static str {
        match self {
            NameKind::Frame => "a frame",
            NameKind::Relation => "a relation",
            NameKind::SingleTermination => "a single termination condition",
            NameKind::OverallTermination => "an overall termination condition",
        }
    }
}

/// Every name the task text declares, with its kind and the place of its
/// first declaration, whether or not the declaration survived the checks:
/// a name that is of another kind than a place needs is said to be so, and
/// a name whose declaration was dropped for an error already reported is
/// not reported again where it is used.
#[derive(Debug, Default)]
pub(crate) struct Declared {
    names: HashMap<String, Vec<(NameKind, Span)>>,
}

impl Declared {
    fn of(task: &ast::Task) -> Declared {
        let mut d = Declared::default();
        if let Some(graph) = &task.graph {
            for item in &graph.items {
                match item {
                    GraphItem::Frames(decl) => {
                        for n in &decl.names {
                            d.add(n, NameKind::Frame);
                        }
                    }
                    GraphItem::Edge(e) => d.add(&e.name, NameKind::Relation),
                }
            }
        }
        for r in task.relations.iter().flat_map(|r| &r.items) {
            // A description without an edge is reported where it stands;
            // one named after a frame stays that frame.
            if !d.names.contains_key(&r.name.text) {
                d.add(&r.name, NameKind::Relation);
            }
            for t in r.termination.iter().flat_map(|t| &t.items) {
                d.add(&t.name, NameKind::SingleTermination);
            }
        }
        for o in task.termination_conditions.iter().flat_map(|t| &t.items) {
            d.add(&o.name, NameKind::OverallTermination);
        }
        d
    }

    fn add(&mut self, name: &ast::Ident, kind: NameKind) {
        let kinds = self.names.entry(name.text.clone()).or_default();
        if !kinds.iter().any(|(k, _)| *k == kind) {
            kinds.push((kind, name.span));
        }
    }

    /// Whether the text declares `name` as `kind` (even where the
    /// declaration was dropped).
    pub(crate) fn is(&self, name: &str, kind: NameKind) -> bool {
        self.names
            .get(name)
            .is_some_and(|k| k.iter().any(|(x, _)| *x == kind))
    }

    /// The first kind other than `wanted` that `name` is declared as, with
    /// the place; `None` when it is declared as `wanted` or not at all.
    pub(crate) fn other_kind(&self, name: &str, wanted: NameKind) -> Option<(NameKind, Span)> {
        let kinds = self.names.get(name)?;
        if kinds.iter().any(|(k, _)| *k == wanted) {
            return None;
        }
        kinds.first().copied()
    }
}

impl Checker<'_> {
    /// The names of the task by kind.
    pub(crate) fn declared(&self) -> &Declared {
        self.declared.get_or_init(|| Declared::of(self.ast))
    }

    /// `CP1015`: `name` is of another kind than the place needs.
    pub(crate) fn wrong_kind(
        &self,
        name: &ast::Ident,
        kind: NameKind,
        declared_at: Span,
        wanted: &str,
    ) -> coplan_diagnostics::Diagnostic {
        diag(
            &codes::NAME_OF_ANOTHER_KIND,
            name.span,
            format!("`{}` is {}, not {wanted}", name.text, kind.described()),
        )
        .with_label(
            declared_at,
            format!("`{}` is declared here as {}", name.text, kind.described()),
        )
    }
}
