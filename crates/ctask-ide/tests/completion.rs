//! Completion offers only the kinds of name that fit the cursor, most relevant first.

use ctask_ide::{
    Analysis, CompletionKind, Completions, DefKind, MAX_COMPLETIONS, MemoryLoader, analyze,
    completions,
};

mod common;
use common::example;

/// The completions right after the first occurrence of `needle`.
fn after(text: &str, a: &Analysis, needle: &str) -> Completions {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} is in the text"))
        + needle.len();
    completions(a, at)
}

fn labels(c: &Completions) -> Vec<&str> {
    c.items.iter().map(|c| c.label.as_str()).collect()
}

#[track_caller]
fn offers(c: &Completions, want: &[&str], not: &[&str]) {
    let l = labels(c);
    for w in want {
        assert!(l.contains(w), "{w} missing from {l:?}");
    }
    for n in not {
        assert!(!l.contains(n), "{n} offered in {l:?}");
    }
}

#[test]
fn each_position_offers_its_kind_of_name() {
    let (text, a) = example("pick_place.ctask");
    // A group after `move` and `poses`, a configuration after `move GROUP to`.
    offers(
        &after(&text, &a, "  move "),
        &["arm", "base"],
        &["tuck", "glass", "grasp", "sequence"],
    );
    offers(&after(&text, &a, "  poses "), &["arm", "base"], &["glass"]);
    offers(
        &after(&text, &a, "move arm to "),
        &["tuck", "ready"],
        &["arm", "glass"],
    );
    // A sampler after `from`, a planner after `via`.
    offers(
        &after(&text, &a, "poses base from "),
        &["ring", "grasps"],
        &["birrt", "glass", "resting_on"],
    );
    let via = after(&text, &a, "count 20 via ");
    offers(&via, &["birrt"], &["ring", "glass"]);
    assert!(via.items.iter().all(
        |c| c.kind == CompletionKind::Builtin || c.kind == CompletionKind::Def(DefKind::Extern)
    ));
    // Entities and parameters as arguments, and the parameters first.
    let args = after(&text, &a, "  grasp(");
    offers(
        &args,
        &["o", "s", "glass", "table_a", "wall"],
        &["grasp", "arm", "birrt"],
    );
    assert_eq!(args.items[0].relevance, 0, "{:?}", args.items[0]);
    // The start of an action: actions and action keywords, no entities.
    let start = after(&text, &a, "= sequence {\n  ");
    offers(
        &start,
        &["grasp", "drive_near", "sequence", "move", "hand"],
        &["glass", "o", "birrt", "resting_on"],
    );
    // A hand after `attach … to`, and `hand`'s settings.
    offers(
        &after(&text, &a, "attach o to "),
        &["gripper"],
        &["glass", "arm"],
    );
    let hand = completions(&a, text.find("hand close\n  attach").unwrap() + 5);
    offers(&hand, &["open", "close", "gripper"], &["glass"]);
    // A parameter's kind, a world after `task … in`, a class after `as`.
    offers(
        &after(&text, &a, "action grasp(o: "),
        &["object", "surface", "glass"],
        &["grasp", "table_a"],
    );
    offers(&after(&text, &a, " in "), &["kitchen"], &["mm", "glass"]);
}

#[test]
fn conditions_states_and_bindings() {
    let (text, a) = example("table_clearing.ctask");
    offers(
        &after(&text, &a, "-> ready when "),
        &["at_edge", "resting_on", "not"],
        &["grasp", "sequence", "clearing"],
    );
    offers(
        &after(&text, &a, "table) -> "),
        &["clearing", "ready", "done"],
        &["grasp", "plate"],
    );
    let (text, a) = example("blocks_rearrange.ctask");
    offers(
        &after(&text, &a, "predicate graspable(x)  = "),
        &["clear_above", "x", "blocks"],
        &["grasp", "sequence"],
    );
    offers(
        &after(&text, &a, "action grasp-block(b)                     -> "),
        &["grasp", "place_on", "sequence"],
        &["A", "clear_above"],
    );
    offers(&after(&text, &a, "  plan "), &["blocks"], &["grasp", "A"]);
}

#[test]
fn a_long_list_is_cut_to_the_typed_prefix_and_marked_incomplete() {
    let mut text = String::from("world w {\n  surface t: box(1, 1, 0.1) at (0, 0, 0.5)\n");
    for i in 0..MAX_COMPLETIONS + 50 {
        text.push_str(&format!(
            "  object o{i}: box(0.1, 0.1, 0.1) on t at ({i}, 0)\n"
        ));
    }
    text.push_str("}\n");
    text.push_str("action a(x: object) = attach o to hand\n");
    let a = analyze("/x.ctask", &text, &mut MemoryLoader::new());
    let at = text.find("attach o").unwrap() + "attach o".len();
    let c = completions(&a, at);
    assert!(c.incomplete);
    assert!(c.items.len() <= MAX_COMPLETIONS);
    assert!(
        c.items.iter().all(|i| i.label.starts_with('o')),
        "{:?}",
        labels(&c)
    );
    // A short list is whole.
    let at = text.find("attach ").unwrap() + "attach ".len();
    let c = completions(&a, at);
    assert!(
        c.incomplete,
        "{} entities and a parameter",
        MAX_COMPLETIONS + 51
    );
    let at = text.find("(x: ").unwrap() + "(x: ".len();
    let c = completions(&a, at);
    assert!(!c.incomplete);
    offers(&c, &["object", "region"], &["o1"]);
}
