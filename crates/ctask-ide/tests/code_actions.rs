//! Quick fixes: each one is applied to the text, and the text is checked again.

use ctask_ide::{Analysis, MAIN, MemoryLoader, analyze, code_actions};

fn blocks() -> String {
    let path = format!(
        "{}/../../examples/blocks_rearrange.ctask",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).expect("the example exists")
}

fn check(text: &str) -> Analysis {
    analyze("/x.ctask", text, &mut MemoryLoader::new())
}

/// `text` with its `nth` occurrence of `from` replaced by `to`.
fn edit(text: &str, from: &str, to: &str) -> String {
    let at = text
        .find(from)
        .unwrap_or_else(|| panic!("{from:?} is in the text"));
    format!("{}{to}{}", &text[..at], &text[at + from.len()..])
}

fn codes(a: &Analysis) -> Vec<&'static str> {
    a.diagnostics.iter().map(|d| d.code).collect()
}

/// Applies the one fix offered for the diagnostic with `code` and returns the new text.
fn apply_fix(text: &str, code: &str) -> (String, String) {
    let a = check(text);
    let (i, d) = a
        .diagnostics
        .iter()
        .enumerate()
        .find(|(_, d)| d.code == code)
        .unwrap_or_else(|| panic!("{code} is reported: {:?}", a.diagnostics));
    let fixes: Vec<_> = code_actions(&a, d.span.start as usize, d.span.start as usize)
        .into_iter()
        .filter(|f| f.diagnostic == i)
        .collect();
    assert_eq!(fixes.len(), 1, "one fix for {d:?}");
    let mut edits = fixes[0].edits.clone();
    assert!(edits.iter().all(|e| e.span.file == MAIN));
    edits.sort_by_key(|e| std::cmp::Reverse(e.span.start));
    let mut out = text.to_string();
    for e in edits {
        out.replace_range(e.span.range(), &e.text);
    }
    (out, fixes[0].title.clone())
}

/// Breaking the example with `from` → `to` reports `code`; its fix gives back a file that
/// checks clean.
fn fixes_clean(from: &str, to: &str, code: &str) -> String {
    let text = edit(&blocks(), from, to);
    let (fixed, title) = apply_fix(&text, code);
    let a = check(&fixed);
    assert!(
        a.diagnostics.is_empty(),
        "after `{title}`: {:?}\n{fixed}",
        a.diagnostics
    );
    fixed
}

#[test]
fn the_example_is_clean_to_begin_with() {
    assert_eq!(codes(&check(&blocks())), Vec::<&str>::new());
}

#[test]
fn did_you_mean_replaces_the_name() {
    // A misspelt action in a binding, a misspelt entity, a misspelt PDDL predicate, a
    // misspelt requirement and a misspelt block keyword.
    let fixed = fixes_clean("-> grasp(b)", "-> grap(b)", "C0101");
    assert!(fixed.contains("-> grasp(b)"));
    fixes_clean("(on B C))", "(on B CC))", "P0203");
    fixes_clean(
        ":precondition (holding ?a)",
        ":precondition (holdin ?a)",
        "P0201",
    );
    fixes_clean(":typing :negative", ":typnig :negative", "P0102");
    fixes_clean("(:predicates (on", "(:predicats (on", "P0007");
    fixes_clean(
        ":precondition (holding ?a)",
        ":precondtion (holding ?a)",
        "P0002",
    );
    fixes_clean("(graspable ?x - block)", "(graspable ?x - blok)", "P0202");
    fixes_clean("= sequence {\n  poses", "= sequnce {\n  poses", "C0002");
}

#[test]
fn an_unbound_predicate_action_or_type_gets_its_binding_line() {
    let fixed = fixes_clean("  predicate holding(x)    = attached(x)\n", "", "C0401");
    assert!(
        fixed.contains("  predicate holding(x) = true\n}"),
        "{fixed}"
    );
    let fixed = fixes_clean(
        "  action place-block-on-table(a, t)         -> place_on(a, t)\n",
        "",
        "C0402",
    );
    assert!(
        fixed.contains("  action place-block-on-table(a, t) -> sequence {}\n}"),
        "{fixed}"
    );
    let fixed = fixes_clean(
        "  type block = block            // the objects tagged `as block`\n",
        "",
        "C0403",
    );
    assert!(fixed.contains("  type block = block\n}"), "{fixed}");
}

#[test]
fn a_missing_requirement_is_added_to_the_domain() {
    let fixed = fixes_clean(
        ":typing :negative-preconditions :equality",
        ":typing :negative-preconditions",
        "P0501",
    );
    assert!(fixed.contains(":conditional-effects :equality)"), "{fixed}");
}

#[test]
fn fixes_are_offered_only_where_the_cursor_is() {
    let text = edit(&blocks(), "-> grasp(b)", "-> grap(b)");
    let a = check(&text);
    assert!(code_actions(&a, 0, 0).is_empty());
    let at = text.find("grap(b)").unwrap();
    assert_eq!(code_actions(&a, at, at + 2).len(), 1);
}
