//! Where a cell file defines its entries: the byte spans of every robot,
//! obstacle and object name and of every named frame, for editors that jump
//! from a task's name to its place in the cell file.

use std::ops::Range;

use super::raw::{RawBody, RawCell};

/// One entry of a cell file and where its text stands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CellEntrySpan {
    /// What the entry is.
    pub kind: CellEntryKind,
    /// The name a task uses for it (`Puma_1`, `Block`, `Greifpunkt_1`).
    pub name: String,
    /// The body a named frame belongs to; `None` for robots and bodies.
    pub owner: Option<String>,
    /// Byte range in the file: the name's string for robots and bodies, the
    /// pose of a named frame (the key has no span of its own in TOML).
    pub span: Range<usize>,
}

/// The kinds of entries [`cell_entry_spans`] lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellEntryKind {
    /// A `[[robot]]`: its name is a manipulator of tasks.
    Robot,
    /// An `[[obstacle]]`.
    Obstacle,
    /// An `[[object]]`.
    Object,
    /// A named frame of an obstacle or an object.
    NamedFrame,
}

/// The entries of a cell file's text, in file order per kind; empty when
/// the text is no valid cell table (loading it reports why).
pub fn cell_entry_spans(text: &str) -> Vec<CellEntrySpan> {
    let Ok(raw) = toml::from_str::<RawCell>(text) else {
        return Vec::new();
    };
    let mut out: Vec<CellEntrySpan> = raw
        .robot
        .iter()
        .map(|r| CellEntrySpan {
            kind: CellEntryKind::Robot,
            name: r.name.get_ref().clone(),
            owner: None,
            span: r.name.span(),
        })
        .collect();
    for (kind, bodies) in [
        (CellEntryKind::Obstacle, &raw.obstacle),
        (CellEntryKind::Object, &raw.object),
    ] {
        for body in bodies {
            out.push(CellEntrySpan {
                kind,
                name: body.name.get_ref().clone(),
                owner: None,
                span: body.name.span(),
            });
            out.extend(frame_spans(body));
        }
    }
    out
}

fn frame_spans(body: &RawBody) -> impl Iterator<Item = CellEntrySpan> + '_ {
    body.frames.iter().map(|(name, pose)| CellEntrySpan {
        kind: CellEntryKind::NamedFrame,
        name: name.clone(),
        owner: Some(body.name.get_ref().clone()),
        span: pose.span(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_robots_bodies_and_named_frames_with_their_text() {
        let text = r#"
[[robot]]
name = "Puma_1"
urdf = "puma560"
base = [0, 0, 0, 0, 0, 0]

[[object]]
name = "Block"
shape = [{ kind = "box", size_mm = [1, 1, 1] }]
frames = { Griff = [1, 2, 3, 0, 0, 0] }
"#;
        let spans = cell_entry_spans(text);
        let at = |name: &str| {
            let e = spans.iter().find(|e| e.name == name).unwrap();
            (e.kind, e.owner.clone(), &text[e.span.clone()])
        };
        assert_eq!(at("Puma_1"), (CellEntryKind::Robot, None, "\"Puma_1\""));
        assert_eq!(at("Block"), (CellEntryKind::Object, None, "\"Block\""));
        assert_eq!(
            at("Griff"),
            (
                CellEntryKind::NamedFrame,
                Some("Block".into()),
                "[1, 2, 3, 0, 0, 0]"
            )
        );
        assert!(cell_entry_spans("not = [toml").is_empty());
    }
}
