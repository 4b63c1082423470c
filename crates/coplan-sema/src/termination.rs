//! Overall termination conditions (thesis 4.4, LANGUAGE.md §2.4): names,
//! duplicates, tautologies and contradictions, unused single conditions.
//!
//! **Decision.** `T = 1` always ends the task (LANGUAGE.md §1). When no
//! overall condition mentions `T = 1`, the IR gets an implicit last entry
//! `OK : T = 1`; when one does (`NICHT_GEFUNDEN : T = 1`), that entry's name is
//! the result at the end of formal time. A formula is checked as a boolean
//! function of its atoms (the single conditions and `T = 1`, taken as
//! independent): false for every assignment is `termination-never-true`,
//! true for every assignment is `termination-always-true`.

use coplan_diagnostics::Span;
use coplan_syntax::ast::{self, OverallKind};
use coplan_syntax::suggest::did_you_mean;

use crate::Checker;
use crate::codes::{self, diag};
use crate::ir::{Overall, OverallTermination};
use crate::names::NameKind;

impl Checker<'_> {
    pub(crate) fn lower_overall(&mut self) {
        let mut used = vec![false; self.ir.single_terminations.len()];
        let mut mentions_end = false;
        if let Some(tc) = &self.ast.termination_conditions {
            let mut names: std::collections::HashMap<&str, Span> = std::collections::HashMap::new();
            for item in &tc.items {
                if let Some(&prev) = names.get(item.name.text.as_str()) {
                    if let Some(b) = &item.body {
                        // Resolve its names anyway: no follow-up `unused-termination`.
                        let _ = self.overall(b, &mut used);
                    }
                    self.emit(
                        diag(
                            &codes::DUPLICATE_OVERALL,
                            item.name.span,
                            format!("overall condition `{}` is defined twice", item.name.text),
                        )
                        .with_label(prev, "first defined here")
                        .with_help("combine the two with `OR`"),
                    );
                    continue;
                }
                names.insert(item.name.text.as_str(), item.name.span);
                let condition = match &item.body {
                    Some(b) => self.overall(b, &mut used),
                    None => Overall::Invalid,
                };
                if contains_end(&condition) {
                    mentions_end = true;
                }
                self.check_truth(&condition, item);
                self.ir.overall_terminations.push(OverallTermination {
                    result: item.name.text.clone(),
                    condition,
                    span: item.span,
                });
            }
        }
        if !mentions_end {
            self.ir.overall_terminations.push(OverallTermination {
                result: "OK".into(),
                condition: Overall::End,
                span: Span::default(),
            });
        }
        for (i, u) in used.iter().enumerate() {
            if !u {
                let s = &self.ir.single_terminations[i];
                let d = diag(
                    &codes::UNUSED_TERMINATION,
                    s.span,
                    format!(
                        "single termination condition `{}` is used by no overall condition",
                        s.name
                    ),
                )
                .with_help(format!(
                    "use it in TERMINATION_CONDITIONS (`ENDE : {} OR (T = 1)`) or remove it",
                    s.name
                ));
                self.emit(d);
            }
        }
    }

    fn overall(&mut self, o: &ast::Overall, used: &mut [bool]) -> Overall {
        match &o.kind {
            OverallKind::End => Overall::End,
            OverallKind::Reference(id) => self.reference(id, used),
            OverallKind::Not(x) => Overall::Not(Box::new(self.overall(x, used))),
            OverallKind::And(items) => {
                let items = items.iter().map(|x| self.overall(x, used)).collect();
                balanced(items, Overall::And)
            }
            OverallKind::Or(items) => {
                let items = items.iter().map(|x| self.overall(x, used)).collect();
                balanced(items, Overall::Or)
            }
            OverallKind::Paren(x) => self.overall(x, used),
            OverallKind::Missing => Overall::Invalid,
        }
    }

    /// A single condition named in an overall condition.
    fn reference(&mut self, id: &ast::Ident, used: &mut [bool]) -> Overall {
        match self.single_names.get(&id.text).copied() {
            Some(i) => {
                used[i] = true;
                Overall::Single(i)
            }
            // Defined in a relation dropped for an error reported there.
            None if self.declared().is(&id.text, NameKind::SingleTermination) => Overall::Invalid,
            None => {
                if let Some((kind, at)) = self
                    .declared()
                    .other_kind(&id.text, NameKind::SingleTermination)
                {
                    let d = self
                        .wrong_kind(id, kind, at, "a single termination condition")
                        .with_help("an overall condition combines the single conditions named in the relations' `TERMINATION:` lists (and `T = 1`)");
                    self.emit(d);
                    return Overall::Invalid;
                }
                let mut d = diag(
                    &codes::UNDEFINED_TERMINATION,
                    id.span,
                    format!(
                        "no relation defines a single termination condition `{}`",
                        id.text
                    ),
                );
                let names: Vec<&str> = self
                    .ir
                    .single_terminations
                    .iter()
                    .map(|s| s.name.as_str())
                    .collect();
                if let Some(s) = did_you_mean(&id.text, names) {
                    let s = s.to_string();
                    d = d
                        .with_help(format!("did you mean the condition `{s}`?"))
                        .with_suggestion(format!("replace with `{s}`"), id.span, s);
                } else {
                    d = d.with_help(
                        "single conditions are defined in a relation's `TERMINATION:` list",
                    );
                }
                self.emit(d);
                Overall::Invalid
            }
        }
    }

    fn check_truth(&mut self, c: &Overall, item: &ast::OverallItem) {
        let mut atoms = Vec::new();
        let mut nodes = 0;
        if !collect_atoms(c, &mut atoms, &mut nodes) {
            return;
        }
        let n = atoms.len();
        // Every assignment of the atoms evaluates the whole formula: skip
        // formulas too large for that (a generated chain of thousands).
        if nodes << n > MAX_TRUTH_TABLE_WORK {
            return;
        }
        let (mut any_true, mut any_false) = (false, false);
        for mask in 0u32..(1 << n) {
            if eval(c, &atoms, mask) {
                any_true = true;
            } else {
                any_false = true;
            }
        }
        let span = item.body.as_ref().map_or(item.span, |b| b.span);
        if !any_true {
            self.emit(
                diag(
                    &codes::OVERALL_NEVER_TRUE,
                    span,
                    format!("overall condition `{}` can never be true", item.name.text),
                )
                .with_note("it is false whatever its single conditions are"),
            );
        } else if !any_false {
            self.emit(
                diag(
                    &codes::OVERALL_ALWAYS_TRUE,
                    span,
                    format!("overall condition `{}` is always true", item.name.text),
                )
                .with_note("it would end the task at t = 0"),
            );
        }
    }
}

fn contains_end(c: &Overall) -> bool {
    match c {
        Overall::End => true,
        Overall::Not(x) => contains_end(x),
        Overall::And(a, b) | Overall::Or(a, b) => contains_end(a) || contains_end(b),
        _ => false,
    }
}

/// At most this many atoms are checked for tautologies and contradictions.
const MAX_TRUTH_TABLE_ATOMS: usize = 12;

/// At most this many formula nodes times assignments are evaluated.
const MAX_TRUTH_TABLE_WORK: usize = 1 << 22;

/// `items` (at least one) joined by `join` as a balanced tree: a chain of
/// thousands of operands is a few dozen levels deep, not thousands.
fn balanced(mut items: Vec<Overall>, join: fn(Box<Overall>, Box<Overall>) -> Overall) -> Overall {
    while items.len() > 1 {
        let mut next = Vec::with_capacity(items.len().div_ceil(2));
        let mut pairs = items.into_iter();
        while let Some(a) = pairs.next() {
            next.push(match pairs.next() {
                Some(b) => join(Box::new(a), Box::new(b)),
                None => a,
            });
        }
        items = next;
    }
    items.pop().unwrap_or(Overall::Invalid)
}

/// Atoms: `None` is `T = 1`, `Some(i)` a single condition; `nodes` counts
/// the formula's nodes. False when invalid or when there are more than
/// [`MAX_TRUTH_TABLE_ATOMS`] atoms.
fn collect_atoms(c: &Overall, atoms: &mut Vec<Option<usize>>, nodes: &mut usize) -> bool {
    let mut add = |a: Option<usize>| {
        if !atoms.contains(&a) {
            atoms.push(a);
        }
        atoms.len() <= MAX_TRUTH_TABLE_ATOMS
    };
    *nodes += 1;
    match c {
        Overall::End => add(None),
        Overall::Single(i) => add(Some(*i)),
        Overall::Not(x) => collect_atoms(x, atoms, nodes),
        Overall::And(a, b) | Overall::Or(a, b) => {
            collect_atoms(a, atoms, nodes) && collect_atoms(b, atoms, nodes)
        }
        Overall::Invalid => false,
    }
}

fn eval(c: &Overall, atoms: &[Option<usize>], mask: u32) -> bool {
    let bit = |a: Option<usize>| {
        atoms
            .iter()
            .position(|x| *x == a)
            .is_some_and(|i| mask & (1 << i) != 0)
    };
    match c {
        Overall::End => bit(None),
        Overall::Single(i) => bit(Some(*i)),
        Overall::Not(x) => !eval(x, atoms, mask),
        Overall::And(a, b) => eval(a, atoms, mask) && eval(b, atoms, mask),
        Overall::Or(a, b) => eval(a, atoms, mask) || eval(b, atoms, mask),
        Overall::Invalid => false,
    }
}
