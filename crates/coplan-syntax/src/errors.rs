//! Syntax diagnostics from the `ERROR` and `MISSING` nodes of the tree.
//!
//! Each says what was expected and, for constructs that are left open,
//! where the construct began ("expected `END_INTERPOLATED` to close the
//! interpolation opened on line 12").

use coplan_diagnostics::{Diagnostic, LineIndex, Span};
use tree_sitter::{Language, Node};

use crate::codes;
use crate::lower::span;

const SECTION_KEYWORDS: [&str; 6] = [
    "TASK",
    "ENVIRONMENT",
    "GRAPH",
    "RELATIONS",
    "GLOBAL_CONSTRAINT",
    "TERMINATION_CONDITIONS",
];

/// The keywords that close an interpolation (LANGUAGE.md 5.3.3).
const INTERPOLATION_ENDS: [&str; 5] = [
    "END_INTERPOLATED",
    "END_LINEAR_INTERPOLATED",
    "END_QUADRATIC_INTERPOLATED",
    "END_CUBIC_INTERPOLATED",
    "END_SPLINE_INTERPOLATED",
];

pub(crate) struct ErrorCollector<'a> {
    pub text: &'a str,
    pub index: &'a LineIndex,
    pub language: &'a Language,
    pub diagnostics: Vec<Diagnostic>,
    /// Spans already reported (an `ERROR` inside an `ERROR` is not reported again).
    reported: Vec<Span>,
}

/// At most this many syntax errors per file: after that, the rest is noise.
const MAX_ERRORS: usize = 50;

impl<'a> ErrorCollector<'a> {
    pub fn new(text: &'a str, index: &'a LineIndex, language: &'a Language) -> Self {
        ErrorCollector {
            text,
            index,
            language,
            diagnostics: Vec::new(),
            reported: Vec::new(),
        }
    }

    fn text_of(&self, node: Node<'_>) -> &'a str {
        self.text
            .get(node.start_byte()..node.end_byte())
            .unwrap_or("")
    }

    fn line(&self, offset: usize) -> usize {
        self.index.line_of(offset) + 1
    }

    /// Reports the `ERROR` and `MISSING` nodes under `root`, in source order.
    ///
    /// One cursor walks the parts of the tree that contain an error and keeps
    /// the path of ancestors: tree-sitter finds a node's parent or sibling by
    /// descending from the root again, which costs the depth of the tree for
    /// every step up.
    pub fn collect(&mut self, root: Node<'_>) {
        if !root.has_error() {
            return;
        }
        let mut cursor = root.walk();
        let mut ancestors: Vec<Node<'_>> = Vec::new();
        'walk: loop {
            if self.diagnostics.len() >= MAX_ERRORS {
                break;
            }
            let node = cursor.node();
            if node.is_missing() {
                self.missing(node, &ancestors);
            } else if node.is_error() {
                // MISSING nodes inside an error are part of the same problem.
                self.error(node, &ancestors);
            } else if node.has_error() && cursor.goto_first_child() {
                ancestors.push(node);
                continue;
            }
            loop {
                if cursor.goto_next_sibling() {
                    continue 'walk;
                }
                if !cursor.goto_parent() {
                    break 'walk;
                }
                ancestors.pop();
            }
        }
        self.diagnostics.sort_by_key(|d| d.span.start);
    }

    fn push(&mut self, diagnostic: Diagnostic) {
        if self.reported.iter().any(|s| {
            s.start <= diagnostic.span.start && diagnostic.span.end <= s.end && !s.is_empty()
        }) {
            return;
        }
        self.reported.push(diagnostic.span);
        self.diagnostics.push(diagnostic);
    }

    /// A MISSING node; `ancestors` are its ancestors, the root first.
    fn missing(&mut self, node: Node<'_>, ancestors: &[Node<'_>]) {
        let kind = node.kind();
        let at = Span::empty(node.start_byte());
        let mut up = ancestors.len();
        let mut parent = ancestors.last().copied();
        // An operand that is missing altogether is recovered as an empty
        // number literal around a MISSING number: say what is missing in the
        // construct around it (a pose, a comparison), not in the literal.
        if kind == "number"
            && parent
                .is_some_and(|p| p.kind() == "number_literal" && p.start_byte() == p.end_byte())
        {
            up -= 1;
            parent = up.checked_sub(1).map(|i| ancestors[i]);
        }
        if kind.starts_with("END_") || kind == "interpolation_end" {
            let open = ancestors[..up]
                .iter()
                .rev()
                .find(|a| first_child_of_kind(**a, "interpolation_kind").is_some());
            if let Some(open) = open {
                self.push(self.unclosed_interpolation(at, *open));
                return;
            }
        }
        if kind == ")" || kind == "]" {
            let opener = if kind == ")" { "(" } else { "[" };
            if let Some(open) = parent.and_then(|p| first_child_of_kind(p, opener)) {
                let line = self.line(open.start_byte());
                self.push(
                    Diagnostic::error(
                        codes::UNCLOSED_DELIMITER.code,
                        at,
                        format!("expected `{kind}` to close the `{opener}` opened on line {line}"),
                    )
                    .with_label(span(open), "opened here")
                    .with_suggestion(format!("insert `{kind}`"), at, kind),
                );
                return;
            }
        }
        let what = describe_symbol(kind);
        let context = parent
            .map(|p| describe_construct(p.kind()))
            .unwrap_or_default();
        let mut d = Diagnostic::error(
            codes::MISSING_TOKEN.code,
            at,
            format!("expected {what}{context}"),
        );
        if let Some(p) = parent {
            d = d.with_label(
                Span::new(p.start_byte(), p.start_byte()),
                format!("{} starts here", construct_name(p.kind())),
            );
        }
        if kind.chars().all(|c| !c.is_alphanumeric())
            || kind.chars().all(|c| c.is_ascii_uppercase() || c == '_')
        {
            d = d.with_suggestion(format!("insert `{kind}`"), at, kind);
        }
        self.push(d);
    }

    fn unclosed_interpolation(&self, at: Span, open: Node<'_>) -> Diagnostic {
        let kind_node = first_child_of_kind(open, "interpolation_kind").unwrap_or(open);
        let keyword = self.text_of(kind_node);
        let line = self.line(kind_node.start_byte());
        let d = Diagnostic::error(
            codes::UNCLOSED_INTERPOLATION.code,
            at,
            format!("expected `END_INTERPOLATED` to close the interpolation opened on line {line}"),
        )
        .with_label(span(kind_node), format!("`{keyword}` opened here"));
        if let Some((word, closer)) = self.misspelt_closer(at) {
            let mut d = d;
            d.span = word;
            return d
                .with_help(format!(
                    "`{}` is no closing keyword: did you mean `{closer}`?",
                    self.text_of_span(word)
                ))
                .with_suggestion(format!("replace with `{closer}`"), word, closer);
        }
        d.with_suggestion("insert `END_INTERPOLATED`", at, "END_INTERPOLATED")
            .with_help(
                "an interpolation lists its poses and ends with `END_INTERPOLATED` (or `END_<TYPE>`)",
            )
    }

    /// The word just before `at` when it is a misspelt closing keyword
    /// (`END_INTERPOLATE`), with the keyword it stands for: replacing it
    /// closes the interpolation, inserting another closer after it would not.
    fn misspelt_closer(&self, at: Span) -> Option<(Span, &'static str)> {
        let before = self.text.get(..at.start)?.trim_end_matches([' ', '\t']);
        let start = before
            .rfind(|c: char| !(c.is_alphanumeric() || c == '_'))
            .map_or(0, |i| {
                i + before[i..].chars().next().map_or(1, char::len_utf8)
            });
        let word = &before[start..];
        if word.is_empty() || INTERPOLATION_ENDS.contains(&word) {
            return None;
        }
        let closer = crate::suggest::did_you_mean(word, INTERPOLATION_ENDS.iter().copied())
            .or_else(|| is_upper_word(word).then_some("END_INTERPOLATED"))
            .filter(|_| word.to_uppercase().starts_with("END"))?;
        Some((Span::new(start, before.len()), closer))
    }

    fn text_of_span(&self, s: Span) -> &'a str {
        self.text.get(s.start..s.end).unwrap_or("")
    }

    /// An ERROR node; `ancestors` are its ancestors, the root first. The
    /// first recogniser of a known mistake that matches says what it is.
    fn error(&mut self, node: Node<'_>, ancestors: &[Node<'_>]) {
        let first = first_leaf(node);
        let diagnostic = self
            .never_ended_interpolation(node)
            .or_else(|| self.hyphenated_name(node))
            .or_else(|| first.and_then(|f| self.unknown_section(f, ancestors)))
            .or_else(|| first.and_then(|f| self.keyword_without_colon(f)))
            .or_else(|| self.edge_without_arrow(node, ancestors))
            .or_else(|| first.and_then(|f| self.stray_closer(f)))
            .or_else(|| self.trailing_connective(node))
            .or_else(|| self.unclosed_delimiter(node))
            .or_else(|| first.and_then(|f| self.cell_file_name(f)))
            .or_else(|| first.and_then(|f| self.misspelt_unit(f)))
            .unwrap_or_else(|| self.unexpected(node, first, ancestors));
        self.push(diagnostic);
    }

    /// An interpolation that never ends.
    fn never_ended_interpolation(&self, node: Node<'_>) -> Option<Diagnostic> {
        let kind_node = find_descendant(node, "interpolation_kind")?;
        if find_descendant(node, "interpolation_end").is_some() {
            return None;
        }
        let open = kind_node.parent().unwrap_or(kind_node);
        Some(self.unclosed_interpolation(Span::empty(node.end_byte()), open))
    }

    /// An unknown section keyword at the top level: `RELATION:`.
    fn unknown_section(&self, first: Node<'_>, ancestors: &[Node<'_>]) -> Option<Diagnostic> {
        let word = self.text_of(first);
        let at_top = ancestors.last().is_none_or(|p| p.kind() == "source_file");
        let followed_by_colon = self.text[first.end_byte()..]
            .trim_start_matches([' ', '\t'])
            .starts_with(':');
        if !(at_top && followed_by_colon && is_upper_word(word)) || SECTION_KEYWORDS.contains(&word)
        {
            return None;
        }
        let mut d = Diagnostic::error(codes::UNKNOWN_SECTION.code, span(first), format!("unknown section `{word}`"))
            .with_note("the sections are TASK, ENVIRONMENT, GRAPH, RELATIONS, GLOBAL_CONSTRAINT and TERMINATION_CONDITIONS");
        if let Some(best) = crate::suggest::did_you_mean(word, SECTION_KEYWORDS.iter().copied()) {
            d = d
                .with_help(format!("did you mean `{best}`?"))
                .with_suggestion(format!("replace with `{best}`"), span(first), best);
        }
        Some(d)
    }

    /// `START (…)`: a keyword without its colon.
    fn keyword_without_colon(&self, first: Node<'_>) -> Option<Diagnostic> {
        let word = self.text_of(first);
        let rest = self.text[first.end_byte()..].trim_start_matches([' ', '\t']);
        if !(matches!(word, "START" | "GOAL" | "ZIEL" | "FIXED") && rest.starts_with('(')) {
            return None;
        }
        let at = Span::empty(first.end_byte());
        Some(
            Diagnostic::error(
                codes::MISSING_TOKEN.code,
                at,
                format!("expected `:` after `{word}`"),
            )
            .with_label(
                span(first),
                format!("`{word}` is followed by `:` and a pose"),
            )
            .with_suggestion("insert `:`", at, " :"),
        )
    }

    /// `R : A B` in the graph: the arrow is missing.
    fn edge_without_arrow(&self, node: Node<'_>, ancestors: &[Node<'_>]) -> Option<Diagnostic> {
        let parent = ancestors.last().copied();
        let in_graph = ancestors.iter().any(|a| a.kind() == "graph_section")
            || previous_sibling(node, parent).is_some_and(|p| p.kind() == "graph_section");
        if !in_graph {
            return None;
        }
        let text = self.text_of(node);
        let words: Vec<&str> = text.split_whitespace().collect();
        let has_arrow = text.contains("->") || text.contains('→');
        if words.len() < 4 || words[1] != ":" || has_arrow {
            return None;
        }
        let target = words[3];
        let at = text
            .find(target)
            .map_or(node.start_byte(), |p| node.start_byte() + p);
        let at = Span::empty(at);
        Some(
            Diagnostic::error(codes::MISSING_TOKEN.code, at, format!("expected `->` between `{}` and `{target}`", words[2]))
                .with_help("an edge is `Relation : Frame -> ReferenceFrame`: the arrow points at the frame the relation is described in")
                .with_suggestion("insert `->`", at, "-> "),
        )
    }

    /// A closer that closes nothing.
    fn stray_closer(&self, first: Node<'_>) -> Option<Diagnostic> {
        let word = self.text_of(first);
        let opener = match word {
            ")" => "(",
            "]" => "[",
            _ => return None,
        };
        Some(
            Diagnostic::error(
                codes::SYNTAX_ERROR.code,
                span(first),
                format!("unexpected `{word}`: no `{opener}` is open here"),
            )
            .with_suggestion(format!("remove `{word}`"), span(first), ""),
        )
    }

    /// `… AND` with nothing after it.
    fn trailing_connective(&self, node: Node<'_>) -> Option<Diagnostic> {
        let last = last_leaf(node)?;
        let word = self.text_of(last);
        if !matches!(word, "AND" | "OR" | "NOT") {
            return None;
        }
        Some(
            Diagnostic::error(codes::MISSING_TOKEN.code, span(last), format!("expected a constraint after `{word}`"))
                .with_help(format!("remove the trailing `{word}` or add the constraint it combines; a `Name :` at the relation's column starts the next relation")),
        )
    }

    /// `ENVIRONMENT: Zwei_Pumas.toml`: the cell's file instead of its name.
    fn cell_file_name(&self, first: Node<'_>) -> Option<Diagnostic> {
        let dot = first.start_byte();
        let line_start = self.text[..dot].rfind('\n').map_or(0, |i| i + 1);
        let before = self.text[line_start..dot].trim_start();
        let extension = self.text[dot..].get(..5)?;
        let after = self.text[dot + 5..].chars().next();
        if self.text_of(first) != "."
            || !before.starts_with("ENVIRONMENT")
            || !extension.eq_ignore_ascii_case(".toml")
            || after.is_some_and(|c| c.is_alphanumeric() || c == '_')
        {
            return None;
        }
        let extension = Span::new(dot, dot + 5);
        Some(
            Diagnostic::error(
                codes::SYNTAX_ERROR.code,
                extension,
                "unexpected `.`: an ENVIRONMENT names a cell, not its file",
            )
            .with_help("write the cell's name without `.toml`")
            .with_suggestion("remove `.toml`", extension, ""),
        )
    }

    /// `10 Mm`: a word after a number that misspells a unit.
    fn misspelt_unit(&self, first: Node<'_>) -> Option<Diagnostic> {
        let word = self.text_of(first);
        let after_number = self.text[..first.start_byte()]
            .trim_end_matches([' ', '\t'])
            .ends_with(|c: char| c.is_ascii_digit());
        if !after_number || !word.chars().all(char::is_alphabetic) {
            return None;
        }
        let units = crate::builtins::UNITS.iter().map(|u| u.text);
        let unit = crate::suggest::did_you_mean(word, units)?;
        Some(
            Diagnostic::error(
                codes::SYNTAX_ERROR.code,
                span(first),
                format!("unknown unit `{word}`"),
            )
            .with_help(format!("did you mean `{unit}`?"))
            .with_suggestion(format!("replace with `{unit}`"), span(first), unit),
        )
    }

    /// An opening parenthesis that is never closed.
    fn unclosed_delimiter(&self, node: Node<'_>) -> Option<Diagnostic> {
        let open = unmatched_open(node, self.text)?;
        let line = self.line(open.start);
        let opener = &self.text[open.start..open.end];
        let closer = if opener == "(" { ")" } else { "]" };
        Some(
            Diagnostic::error(
                codes::UNCLOSED_DELIMITER.code,
                Span::empty(node.end_byte()),
                format!("expected `{closer}` to close the `{opener}` opened on line {line}"),
            )
            .with_label(open, "opened here"),
        )
    }

    /// Anything else: say what was found and what could have come.
    fn unexpected(
        &self,
        node: Node<'_>,
        first: Option<Node<'_>>,
        ancestors: &[Node<'_>],
    ) -> Diagnostic {
        let error_span = span(node);
        let shown = first.map_or(self.text_of(node), |f| self.text_of(f));
        let shown: String = shown.chars().take(40).collect();
        let found = if shown.trim().is_empty() {
            "end of file".to_string()
        } else {
            format!("`{shown}`")
        };
        let primary = first.map_or(error_span, span);
        let mut d = Diagnostic::error(
            codes::SYNTAX_ERROR.code,
            primary,
            format!("unexpected {found}"),
        );
        if let Some(expected) = self.expected_before(node, ancestors) {
            d = d.with_help(format!("expected {expected}"));
        }
        if let Some(p) = ancestors.last().filter(|p| p.kind() != "source_file") {
            let line = self.line(p.start_byte());
            d = d.with_note(format!(
                "in the {} that starts on line {line}",
                construct_name(p.kind())
            ));
        }
        if error_span.len() > primary.len() {
            d = d.with_label(error_span, "the parser skipped this text");
        }
        d
    }

    fn hyphenated_name(&self, node: Node<'_>) -> Option<Diagnostic> {
        // Look for `name-name` without spaces in or right around the error.
        let start = node.start_byte().saturating_sub(64);
        let start = (0..=start)
            .rev()
            .find(|&i| self.text.is_char_boundary(i))
            .unwrap_or(0);
        let end = (node.end_byte() + 64).min(self.text.len());
        let end = (end..=self.text.len())
            .find(|&i| self.text.is_char_boundary(i))
            .unwrap_or(self.text.len());
        let window = &self.text[start..end];
        let bytes = window.as_bytes();
        for (i, _) in window.match_indices('-') {
            let abs = start + i;
            if abs < node.start_byte().saturating_sub(1) || abs > node.end_byte() {
                continue;
            }
            let before = window[..i].chars().next_back();
            let after = window[i + 1..].chars().next();
            let is_name = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
            if is_name(before) && after.is_some_and(|c| c.is_alphabetic() || c == '_') {
                // Extend to the whole name.
                let left = window[..i]
                    .rfind(|c: char| !(c.is_alphanumeric() || c == '_' || c == '-'))
                    .map_or(0, |p| {
                        p + window[p..].chars().next().map_or(1, char::len_utf8)
                    });
                let right = window[i..]
                    .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == '-'))
                    .map_or(window.len(), |p| i + p);
                let name = &window[left..right];
                if name.starts_with(|c: char| c.is_ascii_digit()) || bytes.is_empty() {
                    continue;
                }
                let fixed = name.replace('-', "_");
                let name_span = Span::new(start + left, start + right);
                return Some(
                    Diagnostic::error(
                        codes::HYPHEN_IN_NAME.code,
                        name_span,
                        format!("`{name}` is not a name: a hyphen cannot be part of a name"),
                    )
                    .with_help(format!(
                        "write `{fixed}`; in an expression, put spaces around `-` for a subtraction"
                    ))
                    .with_suggestion(
                        format!("replace with `{fixed}`"),
                        name_span,
                        fixed,
                    ),
                );
            }
        }
        None
    }

    /// What the parser would have accepted just before `node`.
    fn expected_before(&self, node: Node<'_>, ancestors: &[Node<'_>]) -> Option<String> {
        let previous = previous_leaf(node, ancestors)?;
        let state = previous.next_parse_state();
        let mut iter = self.language.lookahead_iterator(state)?;
        let mut names: Vec<String> = Vec::new();
        for name in iter.iter_names() {
            if name.starts_with('_') || matches!(name, "comment" | "ERROR" | "end") {
                continue;
            }
            // tree-sitter's helper symbols for repetitions (`pose_literal_repeat1`)
            // are no construct a user writes.
            if is_repetition_helper(name) {
                continue;
            }
            let described = describe_symbol(name);
            if !names.contains(&described) {
                names.push(described);
            }
        }
        if names.is_empty() || names.len() > 12 {
            return None;
        }
        names.sort();
        Some(match names.len() {
            1 => names.remove(0),
            _ => format!("one of {}", names.join(", ")),
        })
    }
}

/// `name_repeat1`, `name_repeat2`, …: the hidden symbols tree-sitter makes for
/// `repeat(…)`, which appear among the symbols a parse state accepts.
fn is_repetition_helper(name: &str) -> bool {
    name.rsplit_once("_repeat")
        .is_some_and(|(_, n)| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
}

fn is_upper_word(word: &str) -> bool {
    word.len() > 1 && word.chars().all(|c| c.is_ascii_uppercase() || c == '_')
}

/// A token or rule name as the user reads it.
fn describe_symbol(kind: &str) -> String {
    match kind {
        "identifier" | "condition_reference" => "a name".into(),
        "number" | "number_literal" => "a number".into(),
        "unit" => "a unit".into(),
        "pose_literal" => "a pose `(TX, TY, TZ, RX, RY, RZ)`".into(),
        "comparison_operator" => "a comparison operator".into(),
        "interpolation_end" => "`END_INTERPOLATED`".into(),
        "frame_kind" => "`EFFECTOR`, `OBJECT` or `FRAME`".into(),
        other if other.chars().any(|c| c.is_ascii_lowercase()) && other.contains('_') => {
            other.replace('_', " ")
        }
        other => format!("`{other}`"),
    }
}

fn construct_name(kind: &str) -> String {
    match kind {
        "relation_item" => "relation".into(),
        "termination_item" => "termination condition".into(),
        "overall_condition_item" => "overall termination condition".into(),
        "edge_declaration" => "graph edge".into(),
        "frame_declaration" => "frame declaration".into(),
        "pose_literal" => "pose".into(),
        "interpolation_constraint" => "interpolation".into(),
        "binary_condition" | "not_condition" | "parenthesized_condition" => {
            "overall condition".into()
        }
        "binary_constraint" | "not_constraint" | "parenthesized_constraint" => "constraint".into(),
        k if k.ends_with("_section") => format!(
            "`{}` section",
            k.trim_end_matches("_section").to_uppercase()
        ),
        k => k.replace('_', " "),
    }
}

fn describe_construct(kind: &str) -> String {
    match kind {
        "source_file" | "ERROR" => String::new(),
        k => format!(" in this {}", construct_name(k)),
    }
}

fn first_child_of_kind<'t>(node: Node<'t>, kind: &str) -> Option<Node<'t>> {
    let mut cursor = node.walk();
    node.children(&mut cursor).find(|c| c.kind() == kind)
}

fn find_descendant<'t>(node: Node<'t>, kind: &str) -> Option<Node<'t>> {
    let mut stack = vec![node];
    while let Some(n) = stack.pop() {
        if n.kind() == kind {
            return Some(n);
        }
        let mut cursor = n.walk();
        stack.extend(n.children(&mut cursor));
    }
    None
}

fn first_leaf(node: Node<'_>) -> Option<Node<'_>> {
    let mut n = node;
    while n.child_count() > 0 {
        n = n.child(0)?;
    }
    if n.id() == node.id() && node.child_count() == 0 && node.is_error() {
        return None;
    }
    Some(n)
}

fn last_leaf(node: Node<'_>) -> Option<Node<'_>> {
    let mut n = node;
    while n.child_count() > 0 {
        n = n.child(n.child_count() - 1)?;
    }
    (n.id() != node.id()).then_some(n)
}

/// The sibling before `node` under `parent` (one pass over the children).
fn previous_sibling<'t>(node: Node<'t>, parent: Option<Node<'t>>) -> Option<Node<'t>> {
    let parent = parent?;
    let mut cursor = parent.walk();
    let mut previous = None;
    for child in parent.children(&mut cursor) {
        if child.id() == node.id() {
            return previous;
        }
        previous = Some(child);
    }
    None
}

/// The leaf just before `node`, whose ancestors are `ancestors` (root first).
fn previous_leaf<'t>(node: Node<'t>, ancestors: &[Node<'t>]) -> Option<Node<'t>> {
    let mut n = node;
    for (i, parent) in ancestors.iter().enumerate().rev() {
        if let Some(prev) = previous_sibling(n, Some(*parent)) {
            let mut leaf = prev;
            while leaf.child_count() > 0 {
                leaf = leaf.child(leaf.child_count() - 1)?;
            }
            return Some(leaf);
        }
        n = ancestors[i];
    }
    None
}

/// The last `(` or `[` in the error that no closer matches.
fn unmatched_open(node: Node<'_>, text: &str) -> Option<Span> {
    let mut stack: Vec<Span> = Vec::new();
    let mut leaves = vec![node];
    let mut ordered = Vec::new();
    while let Some(n) = leaves.pop() {
        if n.child_count() == 0 {
            ordered.push(n);
            continue;
        }
        let mut cursor = n.walk();
        let children: Vec<Node<'_>> = n.children(&mut cursor).collect();
        leaves.extend(children.into_iter().rev());
    }
    for leaf in ordered {
        if leaf.is_missing() {
            continue;
        }
        match text.get(leaf.start_byte()..leaf.end_byte()) {
            Some("(") | Some("[") => stack.push(span(leaf)),
            Some(")") | Some("]") => {
                stack.pop();
            }
            _ => {}
        }
    }
    stack.first().copied()
}
