//! The formatter on every example: idempotent, and the token stream never changes.

use ctask_ide::format;
use ctask_syntax::FileId;
use ctask_syntax::ctask::tokenize;

fn tokens(text: &str) -> Vec<(ctask_syntax::ctask::TokenKind, String)> {
    tokenize(FileId(0), text)
        .into_iter()
        .map(|t| {
            let s = &text[t.span.range()];
            // The PDDL block is one token; its text may only lose trailing blanks.
            let s = if t.kind == ctask_syntax::ctask::TokenKind::Pddl {
                s.lines()
                    .map(str::trim_end)
                    .collect::<Vec<_>>()
                    .join("\n")
                    .trim()
                    .to_string()
            } else {
                s.to_string()
            };
            (t.kind, s)
        })
        .collect()
}

fn check(name: &str, text: &str) {
    let once = format(text).expect("an example formats");
    assert_eq!(tokens(text), tokens(&once), "{name}: tokens changed");
    assert_eq!(
        format(&once).as_ref(),
        Some(&once),
        "{name}: not idempotent"
    );
}

#[test]
fn every_example_keeps_its_tokens_and_formats_idempotently() {
    let dir = format!("{}/../../examples", env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "ctask") {
            let text = std::fs::read_to_string(&p).unwrap();
            check(&p.display().to_string(), &text);
            // A scrambled copy (indentation stripped, tabs, blank runs) keeps its tokens too.
            let scrambled: String = text
                .lines()
                .enumerate()
                .map(|(i, l)| match i % 3 {
                    0 => format!("{}\n", l.trim_start()),
                    1 => format!("\t{l}   \n\n\n"),
                    _ => format!("{l}\r\n"),
                })
                .collect();
            check(&format!("{} (scrambled)", p.display()), &scrambled);
            n += 1;
        }
    }
    assert!(n >= 4);
}
