//! "Did you mean" suggestions.

/// Damerau-free Levenshtein distance over Unicode scalar values, case-insensitive.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().flat_map(char::to_lowercase).collect();
    let b: Vec<char> = b.chars().flat_map(char::to_lowercase).collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut current = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        current[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cost = usize::from(ca != cb);
            current[j + 1] = (previous[j + 1] + 1)
                .min(current[j] + 1)
                .min(previous[j] + cost);
        }
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len()]
}

/// [`edit_distance`] when it is at most `limit`: only the band of the table
/// within `limit` of the diagonal is computed, so two long names cost their
/// length times the band, not the product of their lengths.
pub fn edit_distance_within(a: &str, b: &str, limit: usize) -> Option<usize> {
    let a: Vec<char> = a.chars().flat_map(char::to_lowercase).collect();
    let b: Vec<char> = b.chars().flat_map(char::to_lowercase).collect();
    if a.len().abs_diff(b.len()) > limit {
        return None;
    }
    let far = limit + 1;
    // previous[j] is the distance of a[..i] and b[..j]; cells outside the
    // band count as `far`.
    let mut previous: Vec<usize> = (0..=b.len()).map(|j| j.min(far)).collect();
    let mut current = vec![far; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        let lo = (i + 1).saturating_sub(limit);
        let hi = (i + 1 + limit).min(b.len());
        current[0] = (i + 1).min(far);
        if lo > 1 {
            current[lo - 1] = far;
        }
        for j in lo.max(1)..=hi {
            let cost = usize::from(*ca != b[j - 1]);
            current[j] = (previous[j] + 1)
                .min(current[j - 1] + 1)
                .min(previous[j - 1] + cost)
                .min(far);
        }
        if hi < b.len() {
            current[hi + 1] = far;
        }
        std::mem::swap(&mut previous, &mut current);
    }
    let d = previous[b.len()];
    (d <= limit).then_some(d)
}

/// The closest candidate within a third of the word's length (at least 1, at most 3 edits).
pub fn did_you_mean<'c>(
    word: &str,
    candidates: impl IntoIterator<Item = &'c str>,
) -> Option<&'c str> {
    let limit = (word.chars().count() / 3).clamp(1, 3);
    candidates
        .into_iter()
        .filter(|c| *c != word)
        .filter_map(|c| edit_distance_within(word, c, limit).map(|d| (d, c)))
        .min_by(|a, b| a.0.cmp(&b.0).then(a.1.cmp(b.1)))
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("Z_AXIS", "z_axis"), 0);
        assert_eq!(edit_distance("", "abc"), 3);
    }

    #[test]
    fn banded_distance_agrees_with_the_full_table() {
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
                    let banded = edit_distance_within(a, b, limit);
                    assert_eq!(
                        banded,
                        (full <= limit).then_some(full),
                        "{a:?} {b:?} {limit}"
                    );
                }
            }
        }
        let long = "x".repeat(100_000);
        let other = format!("{long}y");
        assert_eq!(edit_distance_within(&long, &other, 3), Some(1));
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
}
