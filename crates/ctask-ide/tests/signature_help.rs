//! Signature help inside calls of actions, samplers and predicates.

use ctask_ide::{Analysis, signature_help};

mod common;
use common::example;

/// The signature label and the active parameter's text right after `needle`.
fn help(text: &str, a: &Analysis, needle: &str) -> Option<(String, Option<String>)> {
    let at = text.find(needle).expect("the needle is in the text") + needle.len();
    let h = signature_help(a, at)?;
    let active = h.active.map(|i| {
        let (s, e) = h.params[i];
        h.label[s..e].to_string()
    });
    Some((h.label, active))
}

#[test]
fn calls_of_actions_samplers_and_predicates() {
    let (text, a) = example("pick_place.ctask");
    // An action: the second argument.
    let (label, active) = help(&text, &a, "pick_place(glass, ").unwrap();
    assert_eq!(label, "action pick_place(o: object, s: surface)");
    assert_eq!(active.as_deref(), Some("s: surface"));
    // A built-in sampler, by position and by name.
    let (label, active) = help(&text, &a, "ring(").unwrap();
    assert!(label.starts_with("ring("), "{label}");
    assert!(active.unwrap().starts_with("around"));
    let (_, active) = help(&text, &a, "grasps(o, approach: s").unwrap();
    assert!(active.unwrap().starts_with("approach"));
    // Outside parentheses there is none.
    assert_eq!(help(&text, &a, "move arm to t"), None);

    let (text, a) = example("blocks_rearrange.ctask");
    // A built-in predicate in a binding, and a PDDL predicate through its domain.
    let at = text.find("= resting_on(x, ").unwrap() + "= resting_on(x, ".len();
    let h = signature_help(&a, at).unwrap();
    assert!(h.label.starts_with("resting_on("), "{h:?}");
    assert_eq!((h.params.len(), h.active), (2, Some(1)), "{h:?}");
    assert!(h.doc.is_some());
    let (label, active) = help(&text, &a, "blocks.next-to(C, ").unwrap();
    assert_eq!(label, "(next-to ?x ?y - block)");
    assert_eq!(active.as_deref(), Some("?y - block"));
    // Inside PDDL text there is none.
    assert_eq!(help(&text, &a, "(graspable ?b"), None);
}
