use serde::Serialize;

/// A stable diagnostic code such as `CP0003 unclosed-interpolation`.
///
/// Every kind of diagnostic is one `Code` constant with its documentation, so
/// that `docs/diagnostics.md` can be generated from the code itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Code {
    /// `CP` and four digits; the first digit is the phase.
    pub code: &'static str,
    /// Kebab-case name of the problem.
    pub name: &'static str,
}

impl std::fmt::Display for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.code)
    }
}

/// The documentation of one code: what it means, why, an example, what to do.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct CodeInfo {
    /// The code.
    pub code: Code,
    /// The default severity (`error`, `warning`, `info`).
    pub severity: crate::Severity,
    /// What it means (one sentence).
    pub summary: &'static str,
    /// Why it matters (markdown).
    pub why: &'static str,
    /// A task fragment that triggers it.
    pub example: &'static str,
    /// What to write instead (markdown).
    pub fix: &'static str,
}
