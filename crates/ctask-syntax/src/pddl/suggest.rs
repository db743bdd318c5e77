//! "Did you mean …?" suggestions by edit distance.

/// The Levenshtein distance between two strings, in characters, or `None` once it exceeds
/// `limit` (which keeps the comparison cheap for long, unrelated names).
pub fn edit_distance(a: &str, b: &str, limit: usize) -> Option<usize> {
    // The length test needs no allocation: most candidates of a large file end here.
    if a.chars().count().abs_diff(b.chars().count()) > limit {
        return None;
    }
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    if a.len().abs_diff(b.len()) > limit {
        return None;
    }
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        let mut row_min = cur[0];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
            row_min = row_min.min(cur[j + 1]);
        }
        if row_min > limit {
            return None;
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    let d = prev[b.len()];
    (d <= limit).then_some(d)
}

/// How many edits a suggestion for `name` may be away: a third of its length in characters,
/// rounded up, and at least one.
pub fn suggestion_limit(name: &str) -> usize {
    name.chars().count().div_ceil(3).max(1)
}

/// The candidate closest to `name`, if one is close enough to be a plausible typo: within a
/// third of the name's length (rounded up) (at least one edit), ties going to the candidate
/// that sorts first, so the answer does not depend on the candidates' order.
/// Candidates differing only by `-` versus `_` count as one edit.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    // Very long names are never typos worth suggesting for, and comparing them is costly.
    if name.len() > 64 {
        return None;
    }
    let limit = suggestion_limit(name);
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        if c == name || c.len() > 64 {
            continue;
        }
        if let Some(d) = edit_distance(name, c, limit)
            && best.is_none_or(|(bd, bc)| d < bd || (d == bd && c < bc))
        {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("kitten", "sitting", 5), Some(3));
        assert_eq!(edit_distance("", "abc", 5), Some(3));
        assert_eq!(edit_distance("abc", "abc", 0), Some(0));
        assert_eq!(edit_distance("abcdef", "uvwxyz", 2), None);
    }

    #[test]
    fn suggests_close_names_only() {
        let cands = ["on-table", "clear", "holding"];
        assert_eq!(did_you_mean("ontable", cands), Some("on-table"));
        assert_eq!(did_you_mean("clera", cands), Some("clear"));
        assert_eq!(did_you_mean("zzz", cands), None);
        // Ties go to the name that sorts first, whatever the order of the candidates.
        assert_eq!(did_you_mean("ab", ["ac", "aa"]), Some("aa"));
        assert_eq!(did_you_mean("ab", ["aa", "ac"]), Some("aa"));
        assert_eq!(did_you_mean("clear", cands), None);
    }
}
