//! "Did you mean" suggestions: the one place that decides which known name
//! a misspelt one stands for, for every kind of name (frames, relations,
//! selectors, functions, keywords, units, cells, named frames, termination
//! names).

/// Names longer than this get no suggestion: the distance costs the product
/// of the two lengths, and a name that long is not a typing slip.
pub const MAX_SUGGESTED_CHARS: usize = 64;

/// Damerau–Levenshtein distance over Unicode scalar values, ignoring case:
/// a swapped pair of neighbouring letters is one edit, like a missing,
/// extra or wrong letter, and `welt` is 0 edits from `Welt`.
pub fn edit_distance(a: &str, b: &str) -> usize {
    strsim::damerau_levenshtein(&fold(a), &fold(b))
}

/// [`edit_distance`] when it is at most `limit`; `None` without computing
/// the distance when the lengths alone differ by more, or a name is longer
/// than [`MAX_SUGGESTED_CHARS`].
pub fn edit_distance_within(a: &str, b: &str, limit: usize) -> Option<usize> {
    // A scalar value is at most 4 bytes: longer texts are too long unread.
    if a.len().max(b.len()) > 4 * MAX_SUGGESTED_CHARS {
        return None;
    }
    let (a, b) = (fold(a), fold(b));
    let (la, lb) = (a.chars().count(), b.chars().count());
    if la.abs_diff(lb) > limit || la.max(lb) > MAX_SUGGESTED_CHARS {
        return None;
    }
    let d = strsim::damerau_levenshtein(&a, &b);
    (d <= limit).then_some(d)
}

/// The edits a name of `chars` characters may be away from what it stands
/// for: a third of its length, at least 1 and at most 3.
pub fn edit_limit(chars: usize) -> usize {
    (chars / 3).clamp(1, 3)
}

/// The closest candidate within [`edit_limit`] edits of `word` (an exact
/// match is no suggestion; a case-only difference is the best one). Ties go
/// to the alphabetically first candidate, so the answer never depends on
/// the order of the candidates.
pub fn did_you_mean<'c>(
    word: &str,
    candidates: impl IntoIterator<Item = &'c str>,
) -> Option<&'c str> {
    let limit = edit_limit(word.chars().count());
    candidates
        .into_iter()
        .filter(|c| *c != word)
        .filter_map(|c| edit_distance_within(word, c, limit).map(|d| (d, c)))
        .min_by(|a, b| a.0.cmp(&b.0).then(a.1.cmp(b.1)))
        .map(|(_, c)| c)
}

fn fold(s: &str) -> String {
    s.chars().flat_map(char::to_lowercase).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("Z_AXIS", "z_axis"), 0);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("Blcok", "Block"), 1);
        assert_eq!(edit_distance("Peilöffnung", "Peilöfnfung"), 1);
    }

    #[test]
    fn the_limit_check_agrees_with_the_distance() {
        let words = [
            "",
            "a",
            "ab",
            "abc",
            "kitten",
            "sitting",
            "Z_AXIS",
            "z_axes",
            "XY_PLANE",
            "YZ_PLANE",
            "Greifpunkt",
            "Greifpunkte",
            "reifpunkt",
            "Peilöffnung",
            "Peiloffnung",
            "ß",
            "SS",
        ];
        for a in words {
            for b in words {
                for limit in 0..5 {
                    let full = edit_distance(a, b);
                    assert_eq!(
                        edit_distance_within(a, b, limit),
                        (full <= limit).then_some(full),
                        "{a:?} {b:?} {limit}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_megabyte_name_costs_nothing() {
        let long = "x".repeat(1_000_000);
        let other = format!("{long}y");
        let started = std::time::Instant::now();
        assert_eq!(edit_distance_within(&long, &other, 3), None);
        assert_eq!(did_you_mean(&long, [other.as_str()]), None);
        assert!(started.elapsed() < std::time::Duration::from_secs(1));
    }

    #[test]
    fn suggestions() {
        assert_eq!(
            did_you_mean("RELATION", ["RELATIONS", "GRAPH"]),
            Some("RELATIONS")
        );
        assert_eq!(did_you_mean("Z_KOORD", ["Z_AXIS", "Z_VECTOR"]), None);
        assert_eq!(
            did_you_mean("Z_AXES", ["Z_AXIS", "Z_VECTOR"]),
            Some("Z_AXIS")
        );
        assert_eq!(did_you_mean("XYZ", ["GRAPH"]), None);
    }

    #[test]
    fn case_swaps_and_dropped_letters_are_suggested() {
        assert_eq!(did_you_mean("welt", ["Welt", "Block"]), Some("Welt"));
        assert_eq!(did_you_mean("Wlet", ["Welt", "Block"]), Some("Welt"));
        assert_eq!(did_you_mean("Blcok", ["Welt", "Block"]), Some("Block"));
        assert_eq!(did_you_mean("Blok", ["Welt", "Block"]), Some("Block"));
        assert_eq!(
            did_you_mean("zwei_pumas", ["Zwei_Pumas", "Zwei_Pumas_mit_Tisch"]),
            Some("Zwei_Pumas")
        );
        assert_eq!(
            did_you_mean("Zwie_Pumas", ["Zwei_Pumas_mit_Tisch", "Zwei_Pumas"]),
            Some("Zwei_Pumas")
        );
        assert_eq!(did_you_mean("Welt", ["Welt"]), None);
    }
}
