//! The canonical layout of a task file (`coplanc fmt`).
//!
//! One layout, idempotent, comments kept, aliases in their main spelling
//! (`GOAL`, `DIST`, `IN`, `*`, `CROSS(a, b)`, `<=`, `>=`, `<>`, `->`, `^T`,
//! `PI`, `END_INTERPOLATED`, upper-case function names):
//!
//! ```text
//! TASK: Glasplattentransport
//! ENVIRONMENT: Zwei_Pumas
//! GRAPH:
//!   EFFECTOR Puma_1, Puma_2
//!   Transport : Glasplatte -> Welt
//! RELATIONS:
//!   Greifpunkt_1 : (0, 0, -40, 0, 0, 0)
//!   Transport :
//!     START : (100, -450, 100, 0, 0, 0) AND
//!     GOAL : (400, 800, 100, 0, 0, 0)
//!     TERMINATION:
//!       STEHT_AN : FORCE(TZ) < -F N
//! TERMINATION_CONDITIONS:
//!   FERTIG : STEHT_AN OR (T = 1)
//! ```
//!
//! A relation whose constraint is one elementary constraint stays on the
//! relation's line; a conjunction (or disjunction) at the top puts one operand
//! per line with the operator at the end of the line; interpolations list one
//! pose per line. Files with syntax errors are not formatted by [`format()`];
//! [`format_around_errors`] (the editor's formatting) formats their
//! well-formed sections and leaves the broken ones as they are.

mod partial;

use tree_sitter::Node;

use crate::Parse;

pub use partial::{Partial, format_around_errors};

/// Why a file was not formatted.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum FormatError {
    /// The file has syntax errors; formatting would guess at their meaning.
    SyntaxErrors {
        /// How many.
        count: usize,
    },
}

impl std::fmt::Display for FormatError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FormatError::SyntaxErrors { count } => {
                write!(f, "not formatted: the file has {count} syntax error(s)")
            }
        }
    }
}

impl std::error::Error for FormatError {}

/// Formats a parsed file.
pub fn format(text: &str, parse: &Parse) -> Result<String, FormatError> {
    if parse.tree.root_node().has_error() || parse.has_errors() {
        let count = parse
            .diagnostics
            .iter()
            .filter(|d| d.severity == coplan_diagnostics::Severity::Error)
            .count();
        return Err(FormatError::SyntaxErrors {
            count: count.max(1),
        });
    }
    let root = parse.tree.root_node();
    let mut comments = Vec::new();
    collect_comments(root, &mut comments);
    let mut f = Formatter {
        text,
        out: Vec::new(),
        comments,
        next_comment: 0,
        emitted_to: 0,
    };
    f.source_file(root);
    f.flush_comments(usize::MAX, 0);
    let mut out = f.out.join("\n");
    out.push('\n');
    Ok(out)
}

/// Parses and formats a text.
pub fn format_text(text: &str) -> Result<String, FormatError> {
    format(text, &crate::parse(text))
}

const INDENT: &str = "  ";

struct Comment {
    start: usize,
    text: String,
    trailing: bool,
}

fn collect_comments(node: Node<'_>, out: &mut Vec<(usize, usize)>) {
    let mut cursor = node.walk();
    let mut stack = vec![node];
    while let Some(n) = stack.pop() {
        if n.kind() == "comment" {
            out.push((n.start_byte(), n.end_byte()));
            continue;
        }
        stack.extend(
            n.children(&mut cursor)
                .collect::<Vec<_>>()
                .into_iter()
                .rev(),
        );
    }
    out.sort_unstable();
}

struct Formatter<'a> {
    text: &'a str,
    out: Vec<String>,
    comments: Vec<(usize, usize)>,
    next_comment: usize,
    /// Source offset up to which text has been emitted (for blank lines).
    emitted_to: usize,
}

impl<'a> Formatter<'a> {
    /// Keeps one blank line where the source had at least one before `at`.
    fn blank_line_before(&mut self, at: usize) {
        let from = self.emitted_to.min(at);
        let gap = &self.text[from..at.min(self.text.len())];
        let segments: Vec<&str> = gap.split('\n').collect();
        let blank = segments.len() > 2
            && segments[1..segments.len() - 1]
                .iter()
                .any(|l| l.trim().is_empty());
        if blank && self.out.last().is_some_and(|l| !l.is_empty()) {
            self.out.push(String::new());
        }
    }

    fn src(&self, node: Node<'_>) -> &'a str {
        self.text
            .get(node.start_byte()..node.end_byte())
            .unwrap_or("")
    }

    fn comment_at(&self, index: usize) -> Comment {
        let (start, end) = self.comments[index];
        let line_start = self.text[..start].rfind('\n').map_or(0, |p| p + 1);
        let trailing = !self.text[line_start..start].trim().is_empty();
        Comment {
            start,
            text: self.text[start..end].trim_end().to_string(),
            trailing,
        }
    }

    /// Emits every comment before `offset`: trailing ones at the end of the
    /// previous line, the others on lines of their own at `depth`.
    fn flush_comments(&mut self, offset: usize, depth: usize) {
        while self.next_comment < self.comments.len() && self.comments[self.next_comment].0 < offset
        {
            let comment = self.comment_at(self.next_comment);
            let comment_end = self.comments[self.next_comment].1;
            self.next_comment += 1;
            if !comment.trailing {
                self.blank_line_before(comment.start);
            }
            self.emitted_to = comment_end;
            match self.out.last_mut() {
                Some(last) if comment.trailing && !last.trim_start().starts_with('#') => {
                    last.push_str("  ");
                    last.push_str(&comment.text);
                }
                _ => {
                    // Keep one blank line before a comment block that had one.
                    self.out
                        .push(format!("{}{}", INDENT.repeat(depth), comment.text));
                }
            }
        }
    }

    fn line(&mut self, at: usize, depth: usize, content: String) {
        self.flush_comments(at, depth);
        self.blank_line_before(at);
        // `emitted_to` is the end of a source line (or 0): a line starting
        // before it ends there too. Looking for the end again would scan a
        // long source line once per output line.
        if at >= self.emitted_to {
            self.emitted_to = line_end(self.text, at);
        }
        self.out
            .push(format!("{}{}", INDENT.repeat(depth), content));
    }

    fn source_file(&mut self, root: Node<'_>) {
        let mut cursor = root.walk();
        let sections: Vec<Node<'_>> = root
            .named_children(&mut cursor)
            .filter(|n| n.kind() != "comment")
            .collect();
        for section in sections {
            self.section(section);
        }
    }

    fn named_children(node: Node<'_>) -> Vec<Node<'_>> {
        let mut cursor = node.walk();
        node.named_children(&mut cursor)
            .filter(|n| n.kind() != "comment")
            .collect()
    }

    fn field_text(&self, node: Node<'_>, field: &str) -> &'a str {
        node.child_by_field_name(field).map_or("", |n| self.src(n))
    }

    fn section(&mut self, node: Node<'_>) {
        let at = node.start_byte();
        match node.kind() {
            "task_section" => self.line(at, 0, format!("TASK: {}", self.field_text(node, "name"))),
            "environment_section" => self.line(
                at,
                0,
                format!("ENVIRONMENT: {}", self.field_text(node, "name")),
            ),
            "graph_section" => {
                self.line(at, 0, "GRAPH:".into());
                let items = Self::named_children(node);
                // Edge names are padded to one column, as in LANGUAGE.md §2.1.
                let width = items
                    .iter()
                    .filter(|i| i.kind() == "edge_declaration")
                    .map(|i| self.field_text(*i, "name").chars().count())
                    .max()
                    .unwrap_or(0);
                for item in items {
                    let content = match item.kind() {
                        "frame_declaration" => {
                            let mut cursor = item.walk();
                            let names: Vec<&str> = item
                                .children_by_field_name("name", &mut cursor)
                                .map(|n| self.src(n))
                                .collect();
                            format!("{:<8} {}", self.field_text(item, "kind"), names.join(", "))
                        }
                        _ => {
                            let name = self.field_text(item, "name");
                            let pad = " ".repeat(width.saturating_sub(name.chars().count()));
                            format!(
                                "{name}{pad} : {} -> {}",
                                self.field_text(item, "source"),
                                self.field_text(item, "target")
                            )
                        }
                    };
                    self.line(item.start_byte(), 1, content);
                }
            }
            "relations_section" => {
                self.line(at, 0, "RELATIONS:".into());
                for item in Self::named_children(node) {
                    self.relation(item);
                }
            }
            "global_constraint_section" => {
                self.line(at, 0, "GLOBAL_CONSTRAINT:".into());
                if let Some(body) = node.child_by_field_name("body") {
                    self.constraint_block(body, 1, None);
                }
            }
            "termination_conditions_section" => {
                self.line(at, 0, "TERMINATION_CONDITIONS:".into());
                for item in Self::named_children(node) {
                    let body = item
                        .child_by_field_name("body")
                        .map_or(String::new(), |b| self.overall(b));
                    self.line(
                        item.start_byte(),
                        1,
                        format!("{} : {body}", self.field_text(item, "name")),
                    );
                }
            }
            _ => {}
        }
    }

    fn relation(&mut self, item: Node<'_>) {
        let name = self.field_text(item, "name");
        match item.child_by_field_name("body") {
            None => self.line(item.start_byte(), 1, format!("{name} :")),
            Some(body) if !is_split(body) => {
                let content = self.constraint(body);
                self.line(item.start_byte(), 1, format!("{name} : {content}"));
            }
            Some(body) => {
                self.line(item.start_byte(), 1, format!("{name} :"));
                self.constraint_block(body, 2, None);
            }
        }
        if let Some(clause) = item.child_by_field_name("termination") {
            self.line(clause.start_byte(), 2, "TERMINATION:".into());
            for entry in Self::named_children(clause) {
                let name = self.field_text(entry, "name");
                let body = entry
                    .child_by_field_name("body")
                    .map_or(String::new(), |b| self.constraint(b));
                self.line(entry.start_byte(), 3, format!("{name} : {body}"));
            }
        }
    }

    /// Lines for a constraint at `depth`: the top-level chain one operand a line.
    fn constraint_block(&mut self, node: Node<'_>, depth: usize, suffix: Option<&str>) {
        let operator = top_operator(node);
        let mut operands = Vec::new();
        match operator {
            Some(op) => flatten(node, op, &mut operands),
            None => operands.push(node),
        }
        let count = operands.len();
        for (i, operand) in operands.into_iter().enumerate() {
            let end = if i + 1 < count {
                operator.map(|op| format!(" {op}"))
            } else {
                suffix.map(|s| format!(" {s}"))
            };
            let end = end.unwrap_or_default();
            if operand.kind() == "interpolation_constraint" {
                self.interpolation_lines(operand, depth, &end);
            } else {
                let content = self.constraint(operand);
                self.line(operand.start_byte(), depth, format!("{content}{end}"));
            }
        }
    }

    fn interpolation_lines(&mut self, node: Node<'_>, depth: usize, end: &str) {
        self.line(
            node.start_byte(),
            depth,
            format!("{} :", self.field_text(node, "kind")),
        );
        let mut cursor = node.walk();
        let poses: Vec<Node<'_>> = node.children_by_field_name("pose", &mut cursor).collect();
        let count = poses.len();
        for (i, pose) in poses.into_iter().enumerate() {
            let comma = if i + 1 < count { "," } else { "" };
            let content = self.expr(pose);
            self.line(pose.start_byte(), depth + 1, format!("{content}{comma}"));
        }
        let at = node
            .child_by_field_name("end")
            .map_or(node.end_byte(), |e| e.start_byte());
        self.line(at, depth, format!("END_INTERPOLATED{end}"));
    }

    /// A constraint on one line.
    fn constraint(&self, node: Node<'_>) -> String {
        let mut out = String::new();
        self.write_constraint(node, &mut out);
        out
    }

    /// Writes a constraint on one line. A chain (`a AND b OR c`) is written
    /// from its left spine, without recursion; every other level recurses
    /// (lowering has bounded the depth, see `ast::MAX_NESTING`).
    fn write_constraint(&self, node: Node<'_>, out: &mut String) {
        match node.kind() {
            "binary_constraint" => self.write_constraint_chain(node, out),
            "not_constraint" => {
                out.push_str("NOT ");
                self.sub_constraint(node, "body", out);
            }
            "parenthesized_constraint" => {
                out.push('(');
                self.sub_constraint(node, "body", out);
                out.push(')');
            }
            "fixed_constraint" => {
                if node.child(0).is_some_and(|c| c.kind() == "FIXED") {
                    out.push_str("FIXED : ");
                }
                self.sub_expr(node, "value", out);
            }
            "start_constraint" => {
                out.push_str("START : ");
                self.sub_expr(node, "value", out);
            }
            "goal_constraint" => {
                out.push_str("GOAL : ");
                self.sub_expr(node, "value", out);
            }
            "interpolation_constraint" => self.write_inline_interpolation(node, out),
            "comparison_constraint" => self.write_comparison(node, out),
            "range_constraint" => self.write_range(node, out),
            "track_constraint" => {
                out.push_str("TRACK(");
                out.push_str(self.field_text(node, "dof"));
                out.push(')');
            }
            _ => out.push_str(self.src(node)),
        }
    }

    fn sub_constraint(&self, node: Node<'_>, field: &str, out: &mut String) {
        if let Some(n) = node.child_by_field_name(field) {
            self.write_constraint(n, out);
        }
    }

    fn sub_expr(&self, node: Node<'_>, field: &str, out: &mut String) {
        if let Some(n) = node.child_by_field_name(field) {
            self.write_expr(n, out);
        }
    }

    /// An expression (or pose) on one line.
    fn expr(&self, node: Node<'_>) -> String {
        let mut out = String::new();
        self.write_expr(node, &mut out);
        out
    }

    fn write_expr(&self, node: Node<'_>, out: &mut String) {
        match node.kind() {
            "number_literal" => self.write_number(node, out),
            "pi_literal" => out.push_str("PI"),
            "identifier" => out.push_str(self.src(node)),
            "pose_literal" | "vector_literal" => self.write_list(node, out),
            "parenthesized_expression" => {
                out.push('(');
                self.sub_expr(node, "body", out);
                out.push(')');
            }
            "unary_expression" => {
                out.push_str(self.field_text(node, "operator"));
                self.sub_expr(node, "operand", out);
            }
            "binary_expression" => self.write_binary(node, out),
            "call_expression" => self.write_call(node, out),
            "member_expression" => {
                out.push_str(self.field_text(node, "object"));
                out.push('.');
                out.push_str(self.field_text(node, "member"));
            }
            _ => out.push_str(self.src(node)),
        }
    }

    fn write_constraint_chain(&self, node: Node<'_>, out: &mut String) {
        let spine = left_spine(node, "binary_constraint");
        let bottom = spine.last().copied().unwrap_or(node);
        if let Some(left) = bottom.child_by_field_name("left") {
            self.write_constraint(left, out);
        }
        for n in spine.iter().rev() {
            out.push(' ');
            out.push_str(self.field_text(*n, "operator"));
            out.push(' ');
            if let Some(right) = n.child_by_field_name("right") {
                self.write_constraint(right, out);
            }
        }
    }

    fn write_inline_interpolation(&self, node: Node<'_>, out: &mut String) {
        out.push_str(self.field_text(node, "kind"));
        out.push_str(" : ");
        let mut cursor = node.walk();
        for (i, p) in node.children_by_field_name("pose", &mut cursor).enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            self.write_expr(p, out);
        }
        out.push_str(" END_INTERPOLATED");
    }

    fn write_comparison(&self, node: Node<'_>, out: &mut String) {
        let op = node
            .child_by_field_name("operator")
            .map_or("=", |o| canonical_comparison(self.src(o)));
        self.sub_expr(node, "left", out);
        out.push(' ');
        out.push_str(op);
        out.push(' ');
        self.sub_expr(node, "right", out);
        if let Some(unit) = node.child_by_field_name("unit") {
            out.push(' ');
            out.push_str(&canonical_unit(self.src(unit)));
        }
    }

    fn write_range(&self, node: Node<'_>, out: &mut String) {
        self.sub_expr(node, "value", out);
        out.push_str(" IN [");
        self.sub_expr(node, "lower", out);
        out.push_str(", ");
        self.sub_expr(node, "upper", out);
        out.push(']');
        if let Some(unit) = node.child_by_field_name("unit") {
            out.push(' ');
            out.push_str(&canonical_unit(self.src(unit)));
        }
    }

    fn write_number(&self, node: Node<'_>, out: &mut String) {
        out.push_str(self.field_text(node, "value"));
        if let Some(unit) = node.child_by_field_name("unit") {
            out.push(' ');
            out.push_str(&canonical_unit(self.src(unit)));
        }
    }

    fn write_list(&self, node: Node<'_>, out: &mut String) {
        out.push('(');
        let mut cursor = node.walk();
        for (i, e) in node
            .children_by_field_name("element", &mut cursor)
            .enumerate()
        {
            if i > 0 {
                out.push_str(", ");
            }
            self.write_expr(e, out);
        }
        out.push(')');
        if node.child_by_field_name("transpose").is_some() {
            out.push_str("^T");
        }
    }

    fn write_binary(&self, node: Node<'_>, out: &mut String) {
        // `a × b × c` is `CROSS(CROSS(a, b), c)`: the outermost
        // product opens first.
        let spine = left_spine(node, "binary_expression");
        for n in &spine {
            if self.field_text(*n, "operator") == "×" {
                out.push_str("CROSS(");
            }
        }
        let bottom = spine.last().copied().unwrap_or(node);
        self.sub_expr(bottom, "left", out);
        for n in spine.iter().rev() {
            match self.field_text(*n, "operator") {
                "×" => {
                    out.push_str(", ");
                    self.sub_expr(*n, "right", out);
                    out.push(')');
                }
                op => {
                    out.push(' ');
                    out.push_str(if op == "·" { "*" } else { op });
                    out.push(' ');
                    self.sub_expr(*n, "right", out);
                }
            }
        }
    }

    fn write_call(&self, node: Node<'_>, out: &mut String) {
        match node.child_by_field_name("function") {
            Some(f) if f.kind() == "identifier" => {
                out.push_str(crate::ast::canonical_function(self.src(f)));
            }
            Some(f) => self.write_expr(f, out),
            None => {}
        }
        out.push('(');
        if let Some(list) = node.child_by_field_name("arguments") {
            let mut cursor = list.walk();
            for (i, a) in list
                .children_by_field_name("argument", &mut cursor)
                .enumerate()
            {
                if i > 0 {
                    out.push_str(", ");
                }
                self.write_expr(a, out);
            }
        }
        out.push(')');
    }

    fn write_overall_chain(&self, node: Node<'_>, out: &mut String) {
        let spine = left_spine(node, "binary_condition");
        let bottom = spine.last().copied().unwrap_or(node);
        if let Some(left) = bottom.child_by_field_name("left") {
            self.write_overall(left, out);
        }
        for n in spine.iter().rev() {
            out.push(' ');
            out.push_str(self.field_text(*n, "operator"));
            out.push(' ');
            if let Some(right) = n.child_by_field_name("right") {
                self.write_overall(right, out);
            }
        }
    }

    fn overall(&self, node: Node<'_>) -> String {
        let mut out = String::new();
        self.write_overall(node, &mut out);
        out
    }

    fn write_overall(&self, node: Node<'_>, out: &mut String) {
        let sub = |field: &str, out: &mut String| {
            if let Some(n) = node.child_by_field_name(field) {
                self.write_overall(n, out);
            }
        };
        match node.kind() {
            "end_condition" => out.push_str("T = 1"),
            "condition_reference" => out.push_str(self.src(node)),
            "not_condition" => {
                out.push_str("NOT ");
                sub("body", out);
            }
            "binary_condition" => self.write_overall_chain(node, out),
            "parenthesized_condition" => {
                out.push('(');
                sub("body", out);
                out.push(')');
            }
            _ => out.push_str(self.src(node)),
        }
    }
}

/// The binary nodes of kind `kind` down the left operands from `node`, top
/// first (a flat chain `a + b + … + z` is one such spine).
fn left_spine<'t>(node: Node<'t>, kind: &str) -> Vec<Node<'t>> {
    let mut spine = Vec::new();
    let mut n = Some(node);
    while let Some(b) = n.filter(|b| b.kind() == kind) {
        spine.push(b);
        n = b.child_by_field_name("left");
    }
    spine
}

/// The offset of the end of the line containing `at`.
fn line_end(text: &str, at: usize) -> usize {
    let at = at.min(text.len());
    text[at..].find('\n').map_or(text.len(), |p| at + p)
}

/// The operator of a top-level chain (`AND`/`OR`), if the node is one.
fn top_operator(node: Node<'_>) -> Option<&'static str> {
    if node.kind() != "binary_constraint" {
        return None;
    }
    let op = node.child_by_field_name("operator")?;
    Some(if op.kind() == "AND" { "AND" } else { "OR" })
}

/// The operands of the chain of `op` at `node`, in order (an explicit
/// stack: a chain may be as long as the file).
fn flatten<'t>(node: Node<'t>, op: &str, out: &mut Vec<Node<'t>>) {
    let mut stack = vec![node];
    while let Some(n) = stack.pop() {
        if top_operator(n) == Some(op) {
            if let Some(right) = n.child_by_field_name("right") {
                stack.push(right);
            }
            if let Some(left) = n.child_by_field_name("left") {
                stack.push(left);
            }
        } else {
            out.push(n);
        }
    }
}

/// Whether a relation's body goes on lines of its own.
fn is_split(node: Node<'_>) -> bool {
    top_operator(node).is_some() || node.kind() == "interpolation_constraint"
}

fn canonical_comparison(op: &str) -> &str {
    match op {
        "≤" => "<=",
        "≥" => ">=",
        "≠" => "<>",
        other => other,
    }
}

fn canonical_unit(unit: &str) -> String {
    unit.replace("/s²", "/s^2")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalises_aliases_and_layout() {
        let text = "TASK: T\nENVIRONMENT: E\nGRAPH:\n  A : B → C\nRELATIONS:\n  A:\n    START: (1,2,3,4,5,6) AND ZIEL: (1,2,3,4,5,6) AND DISTANCE(x.ORIGIN, y.ORIGIN) ≤ 3 AND TX ∈ [1, 2] mm AND (1,0,0)ᵀ · (a × b) ≥ π AND sin(t) ≠ 0\n";
        let out = format_text(text).unwrap();
        insta::assert_snapshot!(out, @r"
        TASK: T
        ENVIRONMENT: E
        GRAPH:
          A : B -> C
        RELATIONS:
          A :
            START : (1, 2, 3, 4, 5, 6) AND
            GOAL : (1, 2, 3, 4, 5, 6) AND
            DIST(x.ORIGIN, y.ORIGIN) <= 3 AND
            TX IN [1, 2] mm AND
            (1, 0, 0)^T * (CROSS(a, b)) >= PI AND
            SIN(t) <> 0
        ");
        assert_eq!(format_text(&out).unwrap(), out);
    }

    #[test]
    fn keeps_comments() {
        let text = "# head\n\n\nTASK: T # the name\nENVIRONMENT: E\nGRAPH:\n  # edges\n  A : B -> C\n  Long : B -> C\n  EFFECTOR P\nRELATIONS:\n  A : (0,0,0,0,0,0)\n\n  B :\n# tail\n";
        let out = format_text(text).unwrap();
        assert_eq!(
            out,
            "# head\n\nTASK: T  # the name\nENVIRONMENT: E\nGRAPH:\n  # edges\n  A    : B -> C\n  Long : B -> C\n  EFFECTOR P\nRELATIONS:\n  A : (0, 0, 0, 0, 0, 0)\n\n  B :\n# tail\n"
        );
        assert_eq!(format_text(&out).unwrap(), out);
    }

    #[test]
    fn chains_are_written_flat_and_cross_products_nested() {
        let head = "TASK: T\nENVIRONMENT: E\nGRAPH:\n  A : B -> C\nRELATIONS:\n";
        let text = format!(
            "{head}  A : TX * (a × b × c + d · e - f) > 1 AND ZIEL: (1,2,3,4,5,6) OR TRACK(TZ) AND TY < 2\n"
        );
        let out = format_text(&text).unwrap();
        assert_eq!(
            out,
            format!(
                "{head}  A :\n    TX * (CROSS(CROSS(a, b), c) + d * e - f) > 1 AND GOAL : (1, 2, 3, 4, 5, 6) OR\n    TRACK(TZ) AND TY < 2\n"
            )
        );
        assert_eq!(format_text(&out).unwrap(), out);
        // A chain of a hundred thousand terms, in linear time.
        let long = format!("{head}  A : TX < {}\n", vec!["1"; 100_000].join("+"));
        let out = format_text(&long).unwrap();
        assert_eq!(out, long.replace('+', " + "));
    }

    #[test]
    fn refuses_files_with_errors() {
        assert!(matches!(
            format_text("TASK: (\n"),
            Err(FormatError::SyntaxErrors { .. })
        ));
    }
}
