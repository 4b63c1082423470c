//! Hover texts (markdown).

use std::fmt::Write as _;

use coplan_diagnostics::Span;
use coplan_sema::ir::{EdgeKind, FrameRole, PoseConstraint, RelationId, TaskIr};
use coplan_sema::types::describe_dim;

use super::symbols::NameKind;
use super::{Document, docs, tokens};

/// A hover: the span it is about and a markdown text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hover {
    /// The hovered name or keyword.
    pub span: Span,
    /// Markdown.
    pub markdown: String,
}

/// The hover at `offset`: a selector (type, unit, meaning), a frame (kind,
/// declaration), a relation (reference frame, transform at t = 0 / t = 1,
/// closed chains), a termination condition, a real variable, or a keyword
/// (a line of documentation with the thesis section).
pub fn hover(doc: &Document, offset: usize) -> Option<Hover> {
    let offset = doc.clamp(offset);
    if let Some(occ) = doc.index.at(offset) {
        let name = occ.name.as_str();
        let markdown = match occ.kind {
            NameKind::Selector => selector(doc, name, offset)?,
            NameKind::Frame => frame(doc, name),
            NameKind::Relation => relation(doc, name),
            NameKind::SingleTermination => single_termination(doc, name),
            NameKind::OverallTermination => format!(
                "**{name}** — overall termination condition\n\nThe result name reported when it fires (thesis 4.5)."
            ),
            NameKind::Variable => variable(doc, name),
            NameKind::Time => "**t** — formal time, `t ∈ [0, 1]`: 0 at the task's start, 1 at its end; real time comes from time scaling after planning (thesis 4.3)".to_string(),
            NameKind::Task => format!("**TASK {name}**\n\n{}", docs::keyword_doc("TASK").map_or("", |d| d.summary)),
            NameKind::Environment => environment(doc, name),
        };
        return Some(Hover {
            span: occ.span,
            markdown,
        });
    }
    let span = tokens::keyword_at(doc, offset).or_else(|| tokens::name_at(doc, offset))?;
    let word = &doc.text[span.start..span.end];
    let d = docs::keyword_doc(word).or_else(|| docs::selector_doc(word))?;
    Some(Hover {
        span,
        markdown: format!("**{}** — {} (thesis {})", word, d.summary, d.thesis),
    })
}

fn selector(doc: &Document, name: &str, offset: usize) -> Option<String> {
    let d = docs::selector_doc(name)?;
    let mut s = format!(
        "**{}** `{}`\n\n{} (thesis {})",
        d.keyword, d.signature, d.summary, d.thesis
    );
    if let (Some(ir), Some(rel)) = (&doc.analysis.ir, enclosing_relation(doc, offset)) {
        let r = &ir.relations[rel];
        let _ = write!(
            s,
            "\n\nHere: of relation `{}`, the pose of `{}` in `{}`'s coordinates.",
            r.name, ir.frames[r.source].name, ir.frames[r.target].name
        );
    }
    Some(s)
}

/// The relation whose RELATIONS entry contains `offset`.
fn enclosing_relation(doc: &Document, offset: usize) -> Option<RelationId> {
    let rels = doc.analysis.parse.ast.relations.as_ref()?;
    let item = rels.items.iter().find(|r| r.span.contains(offset))?;
    doc.analysis.ir.as_ref()?.relation_id(&item.name.text)
}

fn line_of(doc: &Document, span: Span) -> usize {
    doc.line_index.line_of(span.start) + 1
}

fn frame(doc: &Document, name: &str) -> String {
    let Some(ir) = &doc.analysis.ir else {
        return format!("**{name}** — frame");
    };
    let Some(id) = ir.frame_id(name) else {
        return format!("**{name}** — frame (not declared)");
    };
    let f = &ir.frames[id];
    let env = doc.analysis.environment.as_ref();
    let role = match &f.role {
        FrameRole::World => "the world frame".to_string(),
        FrameRole::Effector { manipulator } => match env {
            Some(e) if !e.has_manipulator(manipulator) => format!(
                "meant as a manipulator, but `{manipulator}` is not a manipulator of the environment `{}`",
                e.name
            ),
            None => format!("meant as manipulator `{manipulator}` (the environment was not found)"),
            Some(_) => format!("tool centre point of manipulator `{manipulator}`"),
        },
        FrameRole::Object { cell_object } => match env {
            Some(e) if e.object(cell_object).is_none() => format!(
                "meant as a cell object, but `{cell_object}` is not an object of the environment `{}`",
                e.name
            ),
            None => format!("meant as cell object `{cell_object}` (the environment was not found)"),
            Some(_) => format!("origin frame of cell object `{cell_object}`"),
        },
        FrameRole::NamedFrame { object, .. } => match object {
            Some(o) => format!("named frame of cell object `{o}` (fixed to it)"),
            None => "named frame of a cell object".to_string(),
        },
        FrameRole::Auxiliary => "auxiliary frame, positioned by the task's relations".to_string(),
    };
    let mut s = format!(
        "**{name}** — `{}` frame: {role}\n\nDeclared on line {}.",
        f.kind.keyword(),
        line_of(doc, f.span)
    );
    let rels: Vec<String> = ir
        .relations
        .iter()
        .filter(|r| r.source == id || r.target == id)
        .map(|r| {
            format!(
                "`{} : {} -> {}`",
                r.name, ir.frames[r.source].name, ir.frames[r.target].name
            )
        })
        .collect();
    if !rels.is_empty() {
        let _ = write!(s, "\n\nRelations: {}", rels.join(", "));
    }
    s
}

fn relation(doc: &Document, name: &str) -> String {
    let Some(ir) = &doc.analysis.ir else {
        return format!("**{name}** — relation");
    };
    let Some(id) = ir.relation_id(name) else {
        return format!("**{name}** — relation (not an edge of the graph)");
    };
    let r = &ir.relations[id];
    let (src, dst) = (&ir.frames[r.source].name, &ir.frames[r.target].name);
    let mut s = format!(
        "**{name}** : `{src} -> {dst}` — relation\n\nThe pose of `{src}` in the coordinates of its reference frame `{dst}` (`{dst}_from_{src}`).\n"
    );
    let c = &r.constraints;
    let (t0, t1) = if let Some(f) = &c.fixed {
        (Some(f), Some(f))
    } else if let Some(i) = &c.interpolation {
        (i.poses.first(), i.poses.last())
    } else {
        (c.start.as_ref(), c.goal.as_ref())
    };
    let _ = write!(s, "\n- t = 0: {}", pose_text(t0));
    let _ = write!(s, "\n- t = 1: {}", pose_text(t1));
    let _ = write!(
        s,
        "\n\n(TX, TY, TZ in mm; RX, RY, RZ in degrees, Paul's roll-pitch-yaw)"
    );
    if !r.described {
        s.push_str("\n\nNot described in RELATIONS.");
    }
    let cycles = cycles_of(ir, id);
    if cycles.is_empty() {
        s.push_str("\n\nNot part of a closed chain.");
    } else {
        s.push_str("\n\nClosed chains:");
        for c in cycles {
            let _ = write!(s, "\n- {c}");
        }
    }
    if !r.terminations.is_empty() {
        let names: Vec<String> = r
            .terminations
            .iter()
            .filter_map(|&t| ir.single_terminations.get(t))
            .map(|t| format!("`{}`", t.name))
            .collect();
        let _ = write!(s, "\n\nTermination conditions: {}", names.join(", "));
    }
    s
}

/// The closed chains that contain relation `id`, as `A → B → … → A`.
pub(crate) fn cycles_of(ir: &TaskIr, id: RelationId) -> Vec<String> {
    ir.graph
        .cycles
        .iter()
        .filter(|c| {
            c.edges
                .iter()
                .any(|&e| matches!(ir.graph.edges.get(e).map(|e| &e.kind), Some(EdgeKind::Relation(r)) if *r == id))
        })
        .map(|c| cycle_text(ir, &c.frames))
        .collect()
}

pub(crate) fn cycle_text(ir: &TaskIr, frames: &[usize]) -> String {
    let mut names: Vec<&str> = frames
        .iter()
        .filter_map(|&f| ir.frames.get(f).map(|f| f.name.as_str()))
        .collect();
    if let Some(first) = names.first().copied() {
        names.push(first);
    }
    names.join(" → ")
}

fn pose_text(p: Option<&PoseConstraint>) -> String {
    match p.and_then(|p| p.dofs_si) {
        Some(d) => format!("`{}`", pose_tuple(&d)),
        None if p.is_some() => "given, depends on real variables".to_string(),
        None => "not known".to_string(),
    }
}

/// A pose of six SI DOF values as the language writes it, `(x, y, z, rx, ry, rz)` in mm and deg.
pub(crate) fn pose_tuple(dofs_si: &[f64; 6]) -> String {
    let parts: Vec<String> = coplan_values::pose::dofs_to_language(dofs_si)
        .iter()
        .map(|x| number(*x))
        .collect();
    format!("({})", parts.join(", "))
}

pub(crate) fn number(x: f64) -> String {
    let r = (x * 1000.0).round() / 1000.0;
    let r = if r == 0.0 { 0.0 } else { r };
    let s = format!("{r:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn single_termination(doc: &Document, name: &str) -> String {
    let Some(ir) = &doc.analysis.ir else {
        return format!("**{name}** — single termination condition");
    };
    let Some((idx, t)) = ir
        .single_terminations
        .iter()
        .enumerate()
        .find(|(_, t)| t.name == name)
    else {
        return format!("**{name}** — not a single termination condition");
    };
    let rel = ir
        .relations
        .get(t.relation)
        .map_or("?", |r| r.name.as_str());
    let used: Vec<String> = ir
        .overall_terminations
        .iter()
        .filter(|o| overall_uses(&o.condition, idx))
        .map(|o| format!("`{}`", o.result))
        .collect();
    let mut s = format!(
        "**{name}** — single termination condition of relation `{rel}` (thesis 5.5.1)\n\nDeclared on line {}.",
        line_of(doc, t.span)
    );
    if used.is_empty() {
        s.push_str("\n\nNo overall condition uses it.");
    } else {
        let _ = write!(s, "\n\nUsed by: {}", used.join(", "));
    }
    s
}

fn overall_uses(o: &coplan_sema::ir::Overall, idx: usize) -> bool {
    use coplan_sema::ir::Overall as O;
    match o {
        O::Single(i) => *i == idx,
        O::Not(a) => overall_uses(a, idx),
        O::And(a, b) | O::Or(a, b) => overall_uses(a, idx) || overall_uses(b, idx),
        O::End | O::Invalid => false,
    }
}

fn variable(doc: &Document, name: &str) -> String {
    let v = doc
        .analysis
        .ir
        .as_ref()
        .and_then(|ir| ir.real_variables.iter().find(|v| v.name == name));
    let mut s = format!("**{name}** — real variable: a fixed but unspecified value (thesis 5.2.1)");
    if let Some(v) = v {
        if let Some(d) = v.dimension {
            let _ = write!(s, "\n\nDimension: {}", describe_dim(d));
        }
        let _ = write!(s, "\n\nUsed {} time(s).", v.uses.len());
    }
    // The check's CP1009 says where the value comes from (the project's coplan.toml).
    let info = v.and_then(|v| {
        doc.analysis.diagnostics.iter().find(|d| {
            d.code == coplan_sema::codes::REAL_VARIABLE.code && Some(&d.span) == v.uses.first()
        })
    });
    match info {
        Some(d) => {
            for line in d.notes.iter().chain(&d.help) {
                let _ = write!(s, "\n\n{line}");
            }
        }
        None => {
            let _ = write!(
                s,
                "\n\nA build needs a value: `coplanc build --set {name}=…`."
            );
        }
    }
    s
}

fn environment(doc: &Document, name: &str) -> String {
    match &doc.analysis.environment {
        Some(env) => {
            let objects: Vec<&str> = env.objects.iter().map(|o| o.name.as_str()).collect();
            format!(
                "**ENVIRONMENT {name}** — cell\n\nManipulators: {}\n\nObjects: {}",
                env.manipulators.join(", "),
                if objects.is_empty() {
                    "none".to_string()
                } else {
                    objects.join(", ")
                }
            )
        }
        None => format!("**ENVIRONMENT {name}** — no such cell was found in the cell search path"),
    }
}
