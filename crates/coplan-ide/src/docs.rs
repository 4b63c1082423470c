//! One line of documentation for every keyword and selector, with the
//! thesis section it comes from (hover, completion details), read from the
//! language's vocabulary table ([`coplan_syntax::builtins`]).

use coplan_syntax::builtins;

/// The documentation of a keyword or selector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KeywordDoc {
    /// The keyword's main spelling.
    pub keyword: &'static str,
    /// For selectors: the type and unit (`Real, mm`); empty for keywords.
    pub signature: &'static str,
    /// One line: what it means.
    pub summary: &'static str,
    /// Where the thesis introduces it (`5.2.1`).
    pub thesis: &'static str,
}

/// The documentation of a section or constraint keyword, in any spelling.
pub fn keyword_doc(keyword: &str) -> Option<KeywordDoc> {
    let k = builtins::keyword_named(keyword)?;
    Some(KeywordDoc {
        keyword: k.name,
        signature: "",
        summary: k.doc,
        thesis: k.thesis,
    })
}

/// The documentation of a selector or function, in any spelling (`sin` is `SIN`).
pub fn selector_doc(name: &str) -> Option<KeywordDoc> {
    let b = builtins::builtin_named(name)?;
    Some(KeywordDoc {
        keyword: b.name,
        signature: b.signature,
        summary: b.doc,
        thesis: b.thesis,
    })
}
