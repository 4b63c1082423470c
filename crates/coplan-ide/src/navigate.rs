//! Go to definition, find references, rename: frames, relations (GRAPH edge
//! and RELATIONS entry), single and overall termination conditions, real
//! variables.

use coplan_diagnostics::Span;

use super::symbols::Occurrence;
use super::{Document, TextEdit};

fn target(doc: &Document, offset: usize) -> Option<&Occurrence> {
    doc.index
        .at(doc.clamp(offset))
        .filter(|o| o.kind.is_navigable())
}

/// The declaration of the name at `offset`: a frame's declaration, a
/// relation's GRAPH edge (from its RELATIONS entry and its uses; from the
/// edge, its RELATIONS entry), a termination condition's entry, a real
/// variable's first use.
pub fn definition(doc: &Document, offset: usize) -> Option<Span> {
    let occ = target(doc, offset)?;
    let def = occ.definition?;
    if def == occ.span && occ.kind == super::NameKind::Relation {
        // On the edge itself: jump to the description.
        return doc
            .index
            .all_of(occ.kind, &occ.name)
            .find(|o| !o.is_definition)
            .map(|o| o.span)
            .or(Some(def));
    }
    Some(def)
}

/// Every occurrence of the name at `offset`, in source order (with or
/// without the declaration).
pub fn references(doc: &Document, offset: usize, include_declaration: bool) -> Vec<Span> {
    let Some(occ) = target(doc, offset) else {
        return Vec::new();
    };
    doc.index
        .all_of(occ.kind, &occ.name)
        .filter(|o| include_declaration || !o.is_definition)
        .map(|o| o.span)
        .collect()
}

/// The span of the renameable name at `offset`.
pub fn prepare_rename(doc: &Document, offset: usize) -> Option<Span> {
    target(doc, offset).map(|o| o.span)
}

/// Why a rename is refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum RenameError {
    /// Nothing renameable at the position.
    #[error("no frame, relation, termination condition or real variable here")]
    NothingToRename,
    /// The new name is not a name of the language.
    #[error("`{0}` is not a valid name (letters, digits and `_`, not starting with a digit)")]
    InvalidName(String),
    /// The new name is a keyword or selector.
    #[error("`{0}` is a keyword or selector of the language")]
    Reserved(String),
    /// The new name is already used by another name of the same kind.
    #[error("`{0}` is already used in this task")]
    Taken(String),
    /// The frame's name binds it to the cell (a manipulator, an object, a
    /// named frame, the world), and the new name binds nothing there.
    #[error(
        "`{name}` is {what} of the cell `{cell}`, and `{new_name}` is not: renaming it in the task would break the task; choose one of {choices}, or rename it in the cell file"
    )]
    BoundToCell {
        /// The frame.
        name: String,
        /// What the name is in the cell (`the manipulator`, …).
        what: &'static str,
        /// The cell.
        cell: String,
        /// The refused new name.
        new_name: String,
        /// The names of that kind the cell has, listed.
        choices: String,
    },
}

/// The cell names a cell-bound frame can be renamed to, and what the frame
/// is in the cell; `None` for frames the task alone positions (and when no
/// cell was found: then nothing binds the name).
fn cell_binding(doc: &Document, frame: &str) -> Option<(&'static str, String, Vec<String>)> {
    use coplan_sema::ir::FrameRole;
    let ir = doc.analysis.ir.as_ref()?;
    let env = doc.analysis.environment.as_ref()?;
    let role = &ir.frames[ir.frame_id(frame)?].role;
    let (what, names): (&'static str, Vec<String>) = match role {
        FrameRole::World => ("the world", vec!["Welt".into(), "World".into()]),
        FrameRole::Effector { .. } => ("a manipulator", env.manipulators.clone()),
        FrameRole::Object { .. } => (
            "an object",
            env.objects.iter().map(|o| o.name.clone()).collect(),
        ),
        FrameRole::NamedFrame { .. } => (
            "a named frame",
            env.objects
                .iter()
                .chain(&env.obstacles)
                .flat_map(|o| o.frames.iter().map(|f| f.name.clone()))
                .collect(),
        ),
        FrameRole::Auxiliary => return None,
    };
    Some((what, env.name.clone(), names))
}

/// The edits that rename the name at `offset` to `new_name` everywhere.
pub fn rename(doc: &Document, offset: usize, new_name: &str) -> Result<Vec<TextEdit>, RenameError> {
    let occ = target(doc, offset).ok_or(RenameError::NothingToRename)?;
    let mut chars = new_name.chars();
    let valid = chars
        .next()
        .is_some_and(|c| c == '_' || unicode_ident_start(c))
        && chars.all(|c| c == '_' || c.is_alphanumeric());
    if !valid {
        return Err(RenameError::InvalidName(new_name.to_string()));
    }
    if super::symbols::is_selector(new_name)
        || super::docs::keyword_doc(new_name).is_some()
        || new_name == "t"
    {
        return Err(RenameError::Reserved(new_name.to_string()));
    }
    if occ.kind == super::NameKind::Frame && new_name != occ.name {
        if let Some((what, cell, names)) = cell_binding(doc, &occ.name) {
            if !names.iter().any(|n| n == new_name) {
                let choices = names
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(RenameError::BoundToCell {
                    name: occ.name.clone(),
                    what,
                    cell,
                    new_name: new_name.to_string(),
                    choices: if choices.is_empty() {
                        "none".into()
                    } else {
                        choices
                    },
                });
            }
        }
    }
    if new_name != occ.name
        && doc
            .index
            .occurrences
            .iter()
            .any(|o| o.kind.is_navigable() && o.name == new_name)
    {
        return Err(RenameError::Taken(new_name.to_string()));
    }
    Ok(doc
        .index
        .all_of(occ.kind, &occ.name)
        .map(|o| TextEdit {
            span: o.span,
            new_text: new_name.to_string(),
        })
        .collect())
}

fn unicode_ident_start(c: char) -> bool {
    c.is_alphabetic()
}
