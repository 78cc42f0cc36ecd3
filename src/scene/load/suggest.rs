//! "Did you mean" suggestions: the closest known name to a misspelt one, by edit distance.
//!
//! It knows only strings; which names are known in a given place is the caller's business.

/// The known name closest to `unknown`, if it is close enough to be a plausible misspelling.
///
/// Names are compared case-insensitively, so `fieldofview` finds `fieldOfView` at distance 0.
/// A name is close enough when at most a third of its letters (and at least one) would have to
/// change; further than that a suggestion misleads more than it helps.
pub fn closest<'a>(unknown: &str, known: &[&'a str]) -> Option<&'a str> {
    let lower = unknown.to_lowercase();
    let limit = (unknown.chars().count() / 3).max(1);
    known
        .iter()
        .map(|&k| (distance(&lower, &k.to_lowercase()), k))
        .filter(|&(dist, _)| dist <= limit)
        .min_by_key(|&(dist, _)| dist)
        .map(|(_, k)| k)
}

/// The Levenshtein distance between two strings, counted in characters: the fewest insertions,
/// deletions and substitutions that turn `a` into `b`.
pub fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    // One row of the dynamic-programming table: `row[j]` is the distance between the prefix of
    // `a` read so far and the first `j` characters of `b`.
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitution = diagonal + usize::from(ca != cb);
            diagonal = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(diagonal + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_counts_single_edits() {
        // One substitution, one insertion, one deletion, and the classic kitten/sitting (3).
        assert_eq!(distance("radius", "radios"), 1);
        assert_eq!(distance("fuzz", "fuzzz"), 1);
        assert_eq!(distance("refIdx", "refdx"), 1);
        assert_eq!(distance("kitten", "sitting"), 3);
        assert_eq!(distance("", "abc"), 3);
    }

    #[test]
    fn closest_ignores_case_and_rejects_far_names() {
        let known = ["fieldOfView", "aperture", "samples"];
        assert_eq!(closest("fieldofview", &known), Some("fieldOfView"));
        assert_eq!(closest("sample", &known), Some("samples"));
        assert_eq!(closest("zoom", &known), None);
    }
}
