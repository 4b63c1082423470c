//! At most [`MAX_PER_CODE`] diagnostics of one code: a mistake repeated all
//! over a large file (a parallel edge on every line) would otherwise bury
//! the rest and make one editor notification as large as the file. What is
//! left out is counted in one diagnostic per code.

use std::collections::HashMap;

use coplan_diagnostics::{Code, Diagnostic, Severity, Span};

/// Diagnostics of one code that are kept; the rest are counted.
pub const MAX_PER_CODE: usize = 100;

/// Keeps the first [`MAX_PER_CODE`] diagnostics of each code (in the order
/// given) and adds, for each code with more, one diagnostic of that code at
/// the first one left out, saying how many were left out. Its severity is the
/// gravest of those it stands for.
pub fn cap_per_code(diagnostics: Vec<Diagnostic>) -> Vec<Diagnostic> {
    let mut kept_per_code: HashMap<&'static str, usize> = HashMap::new();
    let mut dropped: Vec<Dropped> = Vec::new();
    let mut kept = Vec::with_capacity(diagnostics.len().min(4 * MAX_PER_CODE));
    for d in diagnostics {
        let count = kept_per_code.entry(d.code.code).or_default();
        if *count < MAX_PER_CODE {
            *count += 1;
            kept.push(d);
            continue;
        }
        match dropped.iter_mut().find(|g| g.code == d.code) {
            Some(group) => {
                group.count += 1;
                group.severity = group.severity.min(d.severity);
            }
            None => dropped.push(Dropped {
                code: d.code,
                severity: d.severity,
                first: d.span,
                count: 1,
            }),
        }
    }
    kept.extend(dropped.into_iter().map(Dropped::summary));
    kept
}

/// The diagnostics of one code that were left out.
struct Dropped {
    code: Code,
    severity: Severity,
    first: Span,
    count: usize,
}

impl Dropped {
    fn summary(self) -> Diagnostic {
        Diagnostic::new(
            self.code,
            self.severity,
            self.first,
            format!(
                "{} more diagnostics `{} {}` not shown",
                self.count, self.code.code, self.code.name
            ),
        )
        .with_note(format!(
            "at most {MAX_PER_CODE} diagnostics of one code are reported; this is the first one left out, fix the others and check again"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn code(code: &'static str) -> Code {
        Code { code, name: "x" }
    }

    #[test]
    fn each_code_keeps_its_first_hundred_and_counts_the_rest() {
        let mut all = Vec::new();
        for i in 0..250 {
            all.push(Diagnostic::warning(
                code("CP1102"),
                Span::new(i, i),
                "parallel",
            ));
        }
        all.push(Diagnostic::error(code("CP1001"), Span::new(7, 8), "other"));
        all.push(Diagnostic::error(
            code("CP1102"),
            Span::new(300, 300),
            "worse",
        ));
        let capped = cap_per_code(all);
        let of = |c: &str| capped.iter().filter(|d| d.code.code == c).count();
        assert_eq!(of("CP1102"), MAX_PER_CODE + 1);
        assert_eq!(of("CP1001"), 1);
        let summary = capped.last().unwrap();
        assert_eq!(summary.message, "151 more diagnostics `CP1102 x` not shown");
        assert_eq!(summary.severity, Severity::Error);
        assert_eq!(summary.span, Span::new(100, 100));
    }

    #[test]
    fn few_diagnostics_are_left_alone() {
        let all: Vec<_> = (0..MAX_PER_CODE)
            .map(|i| Diagnostic::info(code("CP1104"), Span::new(i, i), "chain"))
            .collect();
        assert_eq!(cap_per_code(all.clone()), all);
    }
}
