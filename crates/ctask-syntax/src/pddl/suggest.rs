//! "Did you mean …?" suggestions by edit distance.

/// The Levenshtein distance between two strings, in characters, or `None` once it exceeds
/// `limit` (which keeps the comparison cheap for long, unrelated names).
pub fn edit_distance(a: &str, b: &str, limit: usize) -> Option<usize> {
    // ASCII names (nearly all) are compared as bytes, without collecting characters: a
    // report may compare its name with every name of a large file.
    if a.is_ascii() && b.is_ascii() {
        return distance(a.as_bytes(), b.as_bytes(), limit);
    }
    // The length test needs no allocation: most candidates of a large file end here.
    if a.chars().count().abs_diff(b.chars().count()) > limit {
        return None;
    }
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    distance(&a, &b, limit)
}

/// Rows this long live on the stack (suggestions are only looked for names up to 64 bytes).
const STACK_ROW: usize = 66;

fn distance<T: PartialEq>(a: &[T], b: &[T], limit: usize) -> Option<usize> {
    if a.len().abs_diff(b.len()) > limit {
        return None;
    }
    let n = b.len() + 1;
    let (mut stack_prev, mut stack_cur) = ([0usize; STACK_ROW], [0usize; STACK_ROW]);
    let (mut heap_prev, mut heap_cur) = (Vec::new(), Vec::new());
    let (mut prev, mut cur): (&mut [usize], &mut [usize]) = if n <= STACK_ROW {
        (&mut stack_prev[..n], &mut stack_cur[..n])
    } else {
        heap_prev.resize(n, 0);
        heap_cur.resize(n, 0);
        (&mut heap_prev[..], &mut heap_cur[..])
    };
    for (j, p) in prev.iter_mut().enumerate() {
        *p = j;
    }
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
        // Non-ASCII names count characters, not bytes.
        assert_eq!(edit_distance("größe", "grösse", 5), Some(2));
        assert_eq!(edit_distance("é", "e", 1), Some(1));
        let long_a = "a".repeat(100);
        let long_b = format!("{}b", "a".repeat(99));
        assert_eq!(edit_distance(&long_a, &long_b, 3), Some(1));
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
