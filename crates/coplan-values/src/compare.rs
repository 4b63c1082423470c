//! Comparison operators of constraints and termination conditions.

use serde::{Deserialize, Serialize};

/// A comparison operator (`≤ ≥ ≠` are spellings of `<= >= <>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CompareOp {
    /// `=`.
    Eq,
    /// `<>`, `≠`.
    Ne,
    /// `<`.
    Lt,
    /// `<=`, `≤`.
    Le,
    /// `>`.
    Gt,
    /// `>=`, `≥`.
    Ge,
}

impl CompareOp {
    /// Every operator.
    pub const ALL: [CompareOp; 6] = [
        CompareOp::Eq,
        CompareOp::Ne,
        CompareOp::Lt,
        CompareOp::Le,
        CompareOp::Gt,
        CompareOp::Ge,
    ];

    /// The ASCII spelling: `=`, `<>`, `<`, `<=`, `>`, `>=`.
    pub fn as_str(self) -> &'static str {
        match self {
            CompareOp::Eq => "=",
            CompareOp::Ne => "<>",
            CompareOp::Lt => "<",
            CompareOp::Le => "<=",
            CompareOp::Gt => ">",
            CompareOp::Ge => ">=",
        }
    }

    /// Parses the ASCII spellings only (the program formats' grammar).
    pub fn parse(text: &str) -> Option<CompareOp> {
        CompareOp::ALL.into_iter().find(|op| op.as_str() == text)
    }

    /// Parses any spelling of the task language, `≠ ≤ ≥` included.
    pub fn from_text(text: &str) -> Option<CompareOp> {
        match text {
            "≠" => Some(CompareOp::Ne),
            "≤" => Some(CompareOp::Le),
            "≥" => Some(CompareOp::Ge),
            _ => CompareOp::parse(text),
        }
    }

    /// Whether `left op right` holds.
    pub fn holds(self, left: f64, right: f64) -> bool {
        match self {
            CompareOp::Eq => left == right,
            CompareOp::Ne => left != right,
            CompareOp::Lt => left < right,
            CompareOp::Le => left <= right,
            CompareOp::Gt => left > right,
            CompareOp::Ge => left >= right,
        }
    }
}

impl std::fmt::Display for CompareOp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spellings_round_trip() {
        for op in CompareOp::ALL {
            assert_eq!(CompareOp::parse(op.as_str()), Some(op));
            assert_eq!(CompareOp::from_text(op.as_str()), Some(op));
        }
        assert_eq!(CompareOp::from_text("≤"), Some(CompareOp::Le));
        assert_eq!(CompareOp::parse("≤"), None);
        assert_eq!(CompareOp::parse("=="), None);
    }

    #[test]
    fn holds_is_the_comparison() {
        assert!(CompareOp::Lt.holds(1.0, 2.0) && !CompareOp::Lt.holds(2.0, 2.0));
        assert!(CompareOp::Le.holds(2.0, 2.0) && CompareOp::Ge.holds(2.0, 2.0));
        assert!(CompareOp::Ne.holds(1.0, 2.0) && !CompareOp::Eq.holds(1.0, 2.0));
        assert!(CompareOp::Gt.holds(3.0, 2.0));
    }
}
