//! Completion that knows where the cursor is: section keywords at the start
//! of a line, the DOFs a sensor accepts inside `FORCE(` / `TORQUE(`, members
//! after `name.`, frame and relation names where they fit, units that fit
//! the quantity on the left of a comparison.

use std::collections::{BTreeSet, HashSet};

use coplan_syntax::ast::Dimension;
use coplan_syntax::builtins::{
    Argument, BUILTINS, Builtin, BuiltinKind, KEYWORDS, KeywordKind, UNITS, builtin_named,
};
use coplan_values::Dof;

use super::symbols::NameKind;
use super::{Document, docs};

/// What a completion item is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CompletionKind {
    /// A keyword.
    Keyword,
    /// A DOF or component selector.
    Selector,
    /// A built-in function or sensor.
    Function,
    /// A frame.
    Frame,
    /// A relation.
    Relation,
    /// A termination condition.
    Termination,
    /// A real variable.
    Variable,
    /// A unit.
    Unit,
}

/// One completion item.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompletionItem {
    /// What is shown and inserted.
    pub label: String,
    /// What it is.
    pub kind: CompletionKind,
    /// A short description.
    pub detail: Option<String>,
}

/// The keywords of one kind, in table order.
fn keywords(kind: KeywordKind) -> impl Iterator<Item = &'static str> {
    KEYWORDS
        .iter()
        .filter(move |k| k.kind == kind)
        .map(|k| k.name)
}

/// The built-ins of the kinds `wanted` accepts, in table order.
fn builtins_where(wanted: fn(BuiltinKind) -> bool) -> impl Iterator<Item = &'static Builtin> {
    BUILTINS.iter().filter(move |b| wanted(b.kind))
}

/// The frame components (after `F.`).
fn is_component(kind: BuiltinKind) -> bool {
    matches!(kind, BuiltinKind::Component(_))
}

/// The DOF selectors.
fn is_dof(kind: BuiltinKind) -> bool {
    matches!(kind, BuiltinKind::Dof(_))
}

/// What an expression may start with: DOFs, sensors, real-time selectors,
/// measures, functions (components follow a frame's name).
fn is_expression(kind: BuiltinKind) -> bool {
    !is_component(kind)
}

/// The names of the DOFs of the DOF selectors.
fn dof_names(dofs: &[Dof]) -> Vec<&'static str> {
    dofs.iter().map(|d| d.as_str()).collect()
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Section {
    None,
    Task,
    Environment,
    Graph,
    Relations,
    Global,
    Terminations,
}

/// The completion items at `offset`.
pub fn completions(doc: &Document, offset: usize) -> Vec<CompletionItem> {
    let offset = doc.clamp(offset);
    let text = doc.text.as_str();
    let line = doc.line_index.line_of(offset);
    let line_start = doc.line_index.line_start(line);
    let before_cursor = &text[line_start..offset];
    // The word being typed.
    let word_start = before_cursor
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_alphanumeric() || *c == '_')
        .last()
        .map_or(before_cursor.len(), |(i, _)| i);
    let before = &before_cursor[..word_start];
    let section = section_at(doc, line);
    let mut out = Items::default();

    // At the very start of a line: the next sections.
    if before.is_empty() {
        for s in keywords(KeywordKind::Section) {
            out.keyword(s);
        }
        if section == Section::None {
            return out.items;
        }
    }
    // Inside `NAME(`: what the call accepts.
    if let Some(function) = open_call(before) {
        let argument = match function.as_str() {
            "TRACK" => Some(Argument::Dof {
                dofs: &Dof::ALL,
                optional: false,
            }),
            f => builtin_named(f).map(|b| b.argument),
        };
        match argument {
            Some(Argument::Dof { dofs, .. }) => out.all(&dof_names(dofs), CompletionKind::Selector),
            Some(Argument::Time) => out.all(&["t", "0", "1"], CompletionKind::Keyword),
            Some(Argument::Components) => {
                names(doc, &mut out, NameKind::Frame);
                names(doc, &mut out, NameKind::Relation);
            }
            _ => expression(doc, &mut out, section),
        }
        return out.items;
    }
    // After `name.`: components and qualified DOFs.
    if let Some(object) = before.strip_suffix('.') {
        let is_relation = doc
            .index
            .occurrences
            .iter()
            .any(|o| o.kind == NameKind::Relation && object.ends_with(o.name.as_str()));
        let names = |wanted| builtins_where(wanted).map(|b| b.name).collect::<Vec<_>>();
        out.all(&names(is_component), CompletionKind::Selector);
        if is_relation || section == Section::Global {
            out.all(&names(is_dof), CompletionKind::Selector);
        }
        return out.items;
    }
    let trimmed = before.trim_end();
    match section {
        Section::None | Section::Task => {}
        Section::Environment => {
            for c in coplan_world::CellSearchPath::builtin_cells() {
                out.push(c, CompletionKind::Keyword, Some("cell"));
            }
        }
        Section::Graph => {
            if trimmed.is_empty() {
                let declarations: Vec<_> = keywords(KeywordKind::FrameDeclaration).collect();
                out.all(&declarations, CompletionKind::Keyword);
                // Relations described in RELATIONS but missing from the graph.
                undeclared_relations(doc, &mut out);
            } else if trimmed.ends_with("EFFECTOR")
                || (trimmed.ends_with(',') && trimmed.trim_start().starts_with("EFFECTOR"))
            {
                if let Some(env) = &doc.analysis.environment {
                    for m in &env.manipulators {
                        out.push(m, CompletionKind::Frame, Some("manipulator"));
                    }
                }
            } else if trimmed.ends_with("OBJECT")
                || (trimmed.ends_with(',') && trimmed.trim_start().starts_with("OBJECT"))
            {
                if let Some(env) = &doc.analysis.environment {
                    for o in &env.objects {
                        out.push(&o.name, CompletionKind::Frame, Some("cell object"));
                    }
                }
            } else if trimmed.ends_with("FRAME")
                || (trimmed.ends_with(',') && trimmed.trim_start().starts_with("FRAME"))
            {
                out.push("Welt", CompletionKind::Frame, Some("the world"));
                if let Some(env) = &doc.analysis.environment {
                    for o in &env.objects {
                        for f in &o.frames {
                            out.push(&f.name, CompletionKind::Frame, Some("named frame"));
                        }
                    }
                }
            } else if trimmed.ends_with(':') || trimmed.ends_with("->") || trimmed.ends_with('→')
            {
                names(doc, &mut out, NameKind::Frame);
            }
        }
        Section::Relations | Section::Global => {
            if let Some(units) = units_here(before) {
                for u in units {
                    out.push(&u, CompletionKind::Unit, None);
                }
                return out.items;
            }
            if trimmed.is_empty() && section == Section::Relations {
                undescribed_relations(doc, &mut out);
            }
            expression(doc, &mut out, section);
        }
        Section::Terminations => {
            names(doc, &mut out, NameKind::SingleTermination);
            out.all(&["T", "AND", "OR", "NOT"], CompletionKind::Keyword);
        }
    }
    out.items
}

/// The completions so far, each label once (a task may have thousands of names).
#[derive(Default)]
struct Items {
    items: Vec<CompletionItem>,
    labels: HashSet<String>,
}

impl Items {
    fn push(&mut self, label: &str, kind: CompletionKind, detail: Option<&str>) {
        if !self.labels.insert(label.to_string()) {
            return;
        }
        self.items.push(CompletionItem {
            label: label.to_string(),
            kind,
            detail: detail.map(str::to_string),
        });
    }

    fn keyword(&mut self, k: &str) {
        let detail = docs::keyword_doc(k).map(|d| d.summary);
        self.push(k, CompletionKind::Keyword, detail);
    }

    fn all(&mut self, labels: &[&str], kind: CompletionKind) {
        for l in labels {
            let detail = docs::selector_doc(l).map(|d| d.signature);
            self.push(l, kind, detail);
        }
    }
}

fn names(doc: &Document, out: &mut Items, kind: NameKind) {
    let (ckind, detail) = match kind {
        NameKind::Frame => (CompletionKind::Frame, "frame"),
        NameKind::Relation => (CompletionKind::Relation, "relation"),
        NameKind::SingleTermination => (CompletionKind::Termination, "termination condition"),
        NameKind::Variable => (CompletionKind::Variable, "real variable"),
        _ => return,
    };
    let set: BTreeSet<&str> = doc
        .index
        .occurrences
        .iter()
        .filter(|o| o.kind == kind)
        .map(|o| o.name.as_str())
        .collect();
    for n in set {
        out.push(n, ckind, Some(detail));
    }
}

fn expression(doc: &Document, out: &mut Items, section: Section) {
    for k in KEYWORDS {
        let fits = match k.kind {
            KeywordKind::RelationClause => section != Section::Global,
            KeywordKind::Interpolation | KeywordKind::Operator | KeywordKind::Constant => true,
            _ => false,
        };
        if fits {
            out.keyword(k.name);
        }
    }
    for b in builtins_where(is_expression) {
        let kind = if is_dof(b.kind) {
            CompletionKind::Selector
        } else {
            CompletionKind::Function
        };
        out.push(b.name, kind, Some(b.signature));
    }
    names(doc, out, NameKind::Frame);
    names(doc, out, NameKind::Relation);
    names(doc, out, NameKind::Variable);
}

fn undescribed_relations(doc: &Document, out: &mut Items) {
    if let Some(ir) = &doc.analysis.ir {
        for r in ir.relations.iter().filter(|r| !r.described) {
            out.push(
                &r.name,
                CompletionKind::Relation,
                Some("GRAPH edge without description"),
            );
        }
    }
}

fn undeclared_relations(doc: &Document, out: &mut Items) {
    let edges: BTreeSet<&str> = doc
        .index
        .occurrences
        .iter()
        .filter(|o| o.kind == NameKind::Relation && o.is_definition)
        .map(|o| o.name.as_str())
        .collect();
    if let Some(rels) = &doc.analysis.parse.ast.relations {
        for r in &rels.items {
            if !edges.contains(r.name.text.as_str()) {
                out.push(
                    &r.name.text,
                    CompletionKind::Relation,
                    Some("described, not in the graph"),
                );
            }
        }
    }
}

/// The section the line belongs to: the last section keyword at the start of
/// a line at or above it.
fn section_at(doc: &Document, line: usize) -> Section {
    for l in (0..=line).rev() {
        let span = doc.line_index.line_span(&doc.text, l);
        let s = &doc.text[span.start..span.end];
        let head: String = s
            .chars()
            .take_while(|c| c.is_ascii_uppercase() || *c == '_')
            .collect();
        if head.is_empty() || !s[head.len()..].trim_start().starts_with(':') {
            continue;
        }
        return match head.as_str() {
            "TASK" => Section::Task,
            "ENVIRONMENT" => Section::Environment,
            "GRAPH" => Section::Graph,
            "RELATIONS" => Section::Relations,
            "GLOBAL_CONSTRAINT" => Section::Global,
            "TERMINATION_CONDITIONS" => Section::Terminations,
            _ => continue,
        };
    }
    Section::None
}

/// The function name before the innermost `(` that is still open in `before`.
fn open_call(before: &str) -> Option<String> {
    let mut depth = 0i32;
    for (i, c) in before.char_indices().rev() {
        match c {
            ')' => depth += 1,
            '(' if depth > 0 => depth -= 1,
            '(' => {
                let head = before[..i].trim_end();
                let name: String = head
                    .chars()
                    .rev()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                    .collect();
                return (!name.is_empty()).then_some(name);
            }
            _ => {}
        }
    }
    None
}

/// Units fitting the quantity on the left, when the cursor follows a number
/// (or a value) on the right side of a comparison.
fn units_here(before: &str) -> Option<Vec<String>> {
    let t = before.trim_end();
    if t.len() == before.len() {
        return None; // no space after the value
    }
    let last = t.chars().last()?;
    if !(last.is_alphanumeric() || last == ')') {
        return None;
    }
    let last_word: String = t
        .chars()
        .rev()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    let last_word: String = last_word.chars().rev().collect();
    if docs::keyword_doc(&last_word).is_some()
        || coplan_syntax::ast::Unit::parse(&last_word).is_some()
    {
        return None;
    }
    // The left side of the last comparison.
    let ops = ["<=", ">=", "<>", "≤", "≥", "≠", "=", "<", ">", " IN "];
    let (pos, _) = ops
        .iter()
        .filter_map(|op| t.rfind(op).map(|p| (p, op)))
        .max_by_key(|(p, _)| *p)?;
    let mut left = &t[..pos];
    for sep in [" AND ", " OR ", "NOT ", ":"] {
        if let Some(p) = left.rfind(sep) {
            left = &left[p + sep.len()..];
        }
    }
    let left = left.trim();
    Some(units_for(left))
}

/// The units of the quantity `left` stands for: the first built-in it
/// uses that gives a quantity with a unit, else its bare DOF, else any unit.
fn units_for(left: &str) -> Vec<String> {
    let rotational = ["(RX", "(RY", "(RZ"].iter().any(|d| left.contains(d));
    let measured = BUILTINS
        .iter()
        .filter(|b| !matches!(b.kind, BuiltinKind::Dof(_) | BuiltinKind::Function(_)))
        .filter_map(|b| Some((b, b.result.dimension(rotational)?)))
        .find(|(b, _)| {
            std::iter::once(&b.name)
                .chain(b.aliases)
                .any(|n| left.contains(n))
        });
    if let Some((_, (dimension, rate))) = measured {
        return units_of(dimension, rate);
    }
    let bare = left.rsplit('.').next().unwrap_or(left);
    let dof = Dof::ALL.into_iter().find(|d| bare.starts_with(d.as_str()));
    match dof {
        Some(d) if d.is_rotational() => units_of(Dimension::Angle, 0),
        Some(_) => units_of(Dimension::Length, 0),
        None => {
            let mut all: Vec<String> = UNITS.iter().map(|u| u.text.to_string()).collect();
            all.extend(units_of(Dimension::Length, 1));
            all.extend(units_of(Dimension::Angle, 1));
            all
        }
    }
}

/// The spellings of a dimension's units, per second `rate` times (rates in
/// their ASCII spellings).
fn units_of(dimension: Dimension, rate: u8) -> Vec<String> {
    let suffix = ["", "/s", "/s^2"][usize::from(rate.min(2))];
    UNITS
        .iter()
        .filter(|u| u.dimension == dimension && (rate == 0 || (u.has_rates && u.text.is_ascii())))
        .map(|u| format!("{}{suffix}", u.text))
        .collect()
}
