use std::path::PathBuf;

use coplan_driver::Io as _;

use crate::output::{Context, Status};

/// `coplanc parse`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The task file.
    file: PathBuf,
    /// Print the concrete tree-sitter tree (the default).
    #[arg(long, conflicts_with = "ast")]
    tree: bool,
    /// Print the typed AST as JSON instead.
    #[arg(long)]
    ast: bool,
}

pub fn run(ctx: &Context, args: Args) -> anyhow::Result<Status> {
    let text = ctx.io.read_text(&args.file)?;
    let parse = coplan_driver::syntax::parse(&text);
    if args.ast {
        crate::outln!("{}", serde_json_string(&parse.ast));
    } else {
        crate::out!("{}", sexp(parse.tree.root_node(), &text));
    }
    Ok(if parse.has_errors() {
        Status::Errors
    } else {
        Status::Clean
    })
}

fn serde_json_string(ast: &coplan_driver::syntax::ast::Task) -> String {
    coplan_driver::syntax::ast_json(ast)
}

/// Indentation stops growing at this depth (deeper lines name their depth), so
/// that the printed tree of a deeply nested task stays linear in its size.
const MAX_INDENT: usize = 64;

/// The indentation of a line at `depth`.
fn indent(depth: usize) -> String {
    let spaces = "  ".repeat(depth.min(MAX_INDENT));
    if depth > MAX_INDENT {
        format!("{spaces}[depth {depth}] ")
    } else {
        spaces
    }
}

/// The tree as an indented S-expression with fields and positions, like `tree-sitter parse`.
fn sexp(root: coplan_driver::syntax::tree_sitter::Node<'_>, text: &str) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let mut cursor = root.walk();
    let mut depth = 0usize;
    loop {
        let node = cursor.node();
        if node.is_named() || node.is_missing() {
            let field = cursor
                .field_name()
                .map(|f| format!("{f}: "))
                .unwrap_or_default();
            let start = node.start_position();
            let end = node.end_position();
            let kind = if node.is_missing() {
                format!("MISSING {}", node.kind())
            } else {
                node.kind().to_string()
            };
            let _ = write!(
                out,
                "{}{field}{kind} [{}, {}] - [{}, {}]",
                indent(depth),
                start.row,
                start.column,
                end.row,
                end.column
            );
            if node.child_count() == 0 && !node.is_missing() {
                let leaf = text.get(node.start_byte()..node.end_byte()).unwrap_or("");
                let _ = write!(out, " {leaf:?}");
            }
            out.push('\n');
        }
        if cursor.goto_first_child() {
            if node.is_named() || node.is_missing() {
                depth += 1;
            }
            continue;
        }
        loop {
            if cursor.goto_next_sibling() {
                break;
            }
            if !cursor.goto_parent() {
                return out;
            }
            let parent = cursor.node();
            if parent.is_named() || parent.is_missing() {
                depth = depth.saturating_sub(1);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indentation_is_capped_and_names_the_depth() {
        assert_eq!(indent(2), "    ");
        assert_eq!(indent(MAX_INDENT).len(), 2 * MAX_INDENT);
        let deep = indent(100_000);
        assert!(deep.ends_with("[depth 100000] "), "{deep}");
        assert!(deep.len() < 2 * MAX_INDENT + 20);
    }
}
