//! Workspace symbols: the tasks (`*.coplan`) and cells (`*.toml` that are
//! cell files) under the workspace folders, and the open documents, matched
//! against a query. The walk is bounded ([`WorkspaceLimits`]) so that a
//! huge folder costs a bounded time; hidden directories, `target` and
//! `node_modules` are skipped and symbolic links are not followed.

use std::path::{Path, PathBuf};

use coplan_diagnostics::Span;
use coplan_world::CellEntryKind;

use super::Document;
use super::outline::{DocumentSymbol, SymbolKind, task_symbols};

/// Bounds of one workspace-symbol search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WorkspaceLimits {
    /// Files read at most.
    pub max_files: usize,
    /// Directories deep below a folder at most.
    pub max_depth: usize,
    /// Symbols returned at most.
    pub max_results: usize,
    /// Larger files are passed over.
    pub max_file_bytes: u64,
}

impl Default for WorkspaceLimits {
    fn default() -> Self {
        WorkspaceLimits {
            max_files: 2000,
            max_depth: 8,
            max_results: 500,
            max_file_bytes: 1 << 20,
        }
    }
}

/// One symbol of a task or a cell.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WorkspaceSymbol {
    /// The name.
    pub name: String,
    /// What it is (robots, obstacles, objects and named frames of a cell are
    /// frames of the tasks that use it).
    pub kind: SymbolKind,
    /// The task, cell or cell body it belongs to.
    pub container: Option<String>,
    /// Where in its file's text.
    pub span: Span,
}

/// The matching symbols of one file that is not open, with its text (for
/// positions).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SymbolFile {
    /// The file.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// Its symbols that match.
    pub symbols: Vec<WorkspaceSymbol>,
}

/// True when `query` matches `name`: its characters appear in `name` in
/// order, ignoring case (an empty query matches everything).
pub fn matches_query(name: &str, query: &str) -> bool {
    let mut chars = name.chars().flat_map(char::to_lowercase);
    query
        .chars()
        .flat_map(char::to_lowercase)
        .all(|q| chars.any(|c| c == q))
}

/// The symbols of an open document that match `query`.
pub fn document_workspace_symbols(doc: &Document, query: &str) -> Vec<WorkspaceSymbol> {
    task_workspace_symbols(&task_symbols(&doc.analysis.parse.ast), query)
}

/// The matching symbols of the tasks and cells under `roots` (skipping the
/// files for which `is_open` holds: their open documents answer instead),
/// at most `limits.max_results` in all.
pub fn workspace_symbols(
    roots: &[PathBuf],
    is_open: &dyn Fn(&Path) -> bool,
    query: &str,
    limits: WorkspaceLimits,
) -> Vec<SymbolFile> {
    let mut out = Vec::new();
    let mut results = 0;
    for path in files_under(roots, limits) {
        if results >= limits.max_results {
            break;
        }
        if is_open(&path) {
            continue;
        }
        let Some(text) = read_small(&path, limits.max_file_bytes) else {
            continue;
        };
        let mut symbols = if path.extension().is_some_and(|e| e == "coplan") {
            task_workspace_symbols(&task_symbols(&coplan_syntax::parse(&text).ast), query)
        } else {
            cell_workspace_symbols(&path, &text, query)
        };
        symbols.truncate(limits.max_results - results);
        results += symbols.len();
        if !symbols.is_empty() {
            out.push(SymbolFile {
                path,
                text,
                symbols,
            });
        }
    }
    out
}

fn read_small(path: &Path, max_bytes: u64) -> Option<String> {
    let meta = std::fs::metadata(path).ok()?;
    if !meta.is_file() || meta.len() > max_bytes {
        return None;
    }
    std::fs::read_to_string(path).ok()
}

/// The `*.coplan` and `*.toml` files under `roots`, breadth first, at most
/// `limits.max_files`.
fn files_under(roots: &[PathBuf], limits: WorkspaceLimits) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut queue: std::collections::VecDeque<(PathBuf, usize)> =
        roots.iter().map(|r| (r.clone(), 0)).collect();
    while let Some((dir, depth)) = queue.pop_front() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut entries: Vec<_> = entries.filter_map(Result::ok).collect();
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            let Ok(kind) = e.file_type() else { continue };
            let name = e.file_name();
            let name = name.to_string_lossy();
            let path = e.path();
            if kind.is_dir() {
                let skipped = name.starts_with('.') || name == "target" || name == "node_modules";
                if !skipped && depth < limits.max_depth {
                    queue.push_back((path, depth + 1));
                }
            } else if kind.is_file() && (name.ends_with(".coplan") || name.ends_with(".toml")) {
                files.push(path);
                if files.len() >= limits.max_files {
                    return files;
                }
            }
        }
    }
    files
}

/// The frames, relations (their GRAPH edges) and termination conditions of
/// an outline, with the task as their container.
fn task_workspace_symbols(outline: &[DocumentSymbol], query: &str) -> Vec<WorkspaceSymbol> {
    let task = outline
        .iter()
        .find(|s| s.kind == SymbolKind::Module && s.detail.as_deref() == Some("TASK"))
        .map(|s| s.name.clone());
    let mut out = Vec::new();
    for s in outline {
        match s.kind {
            SymbolKind::Module if s.detail.as_deref() == Some("TASK") => {
                push_match(&mut out, s, None, query);
            }
            SymbolKind::Section => {
                for c in &s.children {
                    // A relation's RELATIONS entry repeats its GRAPH edge.
                    if !(s.name == "RELATIONS" && c.kind == SymbolKind::Relation) {
                        push_match(&mut out, c, task.clone(), query);
                    }
                    for t in &c.children {
                        push_match(&mut out, t, Some(c.name.clone()), query);
                    }
                }
            }
            _ => {}
        }
    }
    out
}

fn push_match(
    out: &mut Vec<WorkspaceSymbol>,
    s: &DocumentSymbol,
    container: Option<String>,
    query: &str,
) {
    if matches_query(&s.name, query) {
        out.push(WorkspaceSymbol {
            name: s.name.clone(),
            kind: s.kind,
            container,
            span: s.selection_span,
        });
    }
}

/// The cell itself (named by its file) and its robots, bodies and named
/// frames; nothing for a TOML file that is no cell.
fn cell_workspace_symbols(path: &Path, text: &str, query: &str) -> Vec<WorkspaceSymbol> {
    let entries = coplan_world::cell_entry_spans(text);
    if entries.is_empty() {
        return Vec::new();
    }
    let cell = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut out = Vec::new();
    if matches_query(&cell, query) {
        out.push(WorkspaceSymbol {
            name: cell.clone(),
            kind: SymbolKind::Module,
            container: Some("cell".into()),
            span: Span::empty(0),
        });
    }
    for e in entries
        .into_iter()
        .filter(|e| matches_query(&e.name, query))
    {
        let container = match (e.kind, e.owner) {
            (CellEntryKind::NamedFrame, Some(owner)) => owner,
            _ => cell.clone(),
        };
        out.push(WorkspaceSymbol {
            name: e.name,
            kind: SymbolKind::Frame,
            container: Some(container),
            span: Span::new(e.span.start, e.span.end),
        });
    }
    out
}
