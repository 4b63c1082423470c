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

mod constraints;
mod exprs;
mod sections;
mod tree;

use tree::FieldId;
pub(crate) use tree::{fields, kinds};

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
}

#[cfg(test)]
#[path = "../../benches/generate.rs"]
mod bench_task;

#[cfg(test)]
mod tests;
