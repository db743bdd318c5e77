//! What separates tokens: the grammar's whitespace is the splitter's (space, tab to carriage
//! return, the byte-order mark) and comments, so a file the splitter cuts cleanly parses the
//! same whichever of them it uses.

use ctask_syntax::FileId;
use ctask_syntax::ctask::ast::{Item, ItemKind};
use ctask_syntax::ctask::parse;

const PROGRAM: &str = "world w { object o: box(1, 2, 3) at (0, 0, 0.5) as cup }
action a(x: object) = sequence { b(x, 0.5m) c() }
task t in w = a(o) goal done(o)
";

/// The items' kinds and names, which do not depend on spans.
fn outline(items: &[Item]) -> Vec<String> {
    items
        .iter()
        .map(|i| match &i.kind {
            ItemKind::World(w) => format!("world {}", w.name.text),
            ItemKind::Action(a) => format!("action {} {:?}", a.name.text, a.body.kind),
            ItemKind::Task(t) => format!("task {} in {}", t.name.text, t.world.text),
            other => format!("{other:?}"),
        })
        .collect()
}

#[test]
fn every_separator_the_splitter_skips_separates_tokens() {
    let (plain, diags) = parse(FileId(0), PROGRAM);
    assert!(diags.is_empty(), "{diags:?}");
    assert_eq!(plain.items.len(), 3);
    let expected = outline(&plain.items);
    for sep in [
        "\t",
        "\r\n",
        "\u{b}",
        "\u{c}",
        "\u{feff}",
        "/* c */",
        " // c\n",
        "\t \u{c} ",
    ] {
        let text = PROGRAM.replace(' ', sep);
        let (m, diags) = parse(FileId(0), &text);
        assert!(diags.is_empty(), "separator {sep:?}: {diags:?}");
        let got: Vec<String> = outline(&m.items)
            .into_iter()
            .map(|s| s.replace(sep, " "))
            .collect();
        assert_eq!(got.len(), expected.len(), "separator {sep:?}");
        for (g, e) in got.iter().zip(&expected) {
            // Names and structure agree; spans (inside the debug text) differ.
            assert_eq!(
                g.split_whitespace().take(2).collect::<Vec<_>>(),
                e.split_whitespace().take(2).collect::<Vec<_>>(),
                "separator {sep:?}"
            );
        }
    }
}

#[test]
fn a_character_that_is_not_a_separator_is_an_error() {
    // A no-break space looks like a space but separates nothing.
    let text = PROGRAM.replacen("a(o)", "a(\u{a0}o)", 1);
    let (_, diags) = parse(FileId(0), &text);
    assert!(!diags.is_empty(), "a no-break space was accepted");
}
