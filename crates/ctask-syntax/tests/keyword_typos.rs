//! A misspelt block keyword (`sequnce {`) is a syntax error whose hint names the keyword.

use ctask_syntax::FileId;
use ctask_syntax::ctask::parse;

fn hints(text: &str) -> Vec<(String, Option<String>)> {
    let (_, d) = parse(FileId(0), text);
    d.into_iter().map(|d| (d.message, d.hint)).collect()
}

#[test]
fn a_misspelt_block_keyword_gets_did_you_mean() {
    for (typo, keyword) in [
        ("sequnce", "sequence"),
        ("paralel", "parallel"),
        ("repaet", "repeat"),
        ("automaton_", "automaton"),
    ] {
        let d = hints(&format!("action a() = {typo} {{ hand open }}\n"));
        assert_eq!(d.len(), 1, "{typo}: {d:?}");
        assert_eq!(
            d[0].1.as_deref(),
            Some(format!("`{typo}` is not a keyword: did you mean `{keyword}`?").as_str()),
            "{typo}"
        );
    }
}

#[test]
fn a_word_far_from_every_keyword_gets_no_hint() {
    let d = hints("action a() = tidy { hand open }\n");
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0].1, None);
    // The keyword itself parses.
    assert!(hints("action a() = sequence { hand open }\n").is_empty());
}
