//! Renderers: rustc/ruff-style text and JSON.

pub mod human;
pub mod json;

/// One source file as the renderers see it.
#[derive(Clone, Copy, Debug)]
pub struct Source<'a> {
    /// The path shown to the user.
    pub path: &'a str,
    /// The whole text.
    pub text: &'a str,
}
