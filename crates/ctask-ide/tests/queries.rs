//! Hover, definition, symbols, completion and tokens on the examples and small inputs.

use ctask_ide::{
    Analysis, CompletionKind, DefKind, MemoryLoader, Target, TokenClass, analyze, completions,
    definition, document_symbols, hover, semantic_tokens,
};

mod common;
use common::{at, example};

fn def_line(a: &Analysis, t: &Target) -> (u32, String) {
    match t {
        Target::Span(s) => {
            let f = a.sources.get(s.file);
            (
                f.position(s.start as usize).line,
                f.text[s.range()].to_string(),
            )
        }
        Target::File(p) => (0, p.clone()),
    }
}

#[test]
fn every_example_analyses_without_diagnostics_and_with_faithful_spans() {
    let dir = format!("{}/../../examples", env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "ctask") {
            let (_, a) = example(p.file_name().unwrap().to_str().unwrap());
            assert!(a.diagnostics.is_empty(), "{p:?}: {:?}", a.diagnostics);
            assert!(!a.names.occurrences_in(ctask_ide::MAIN).is_empty());
            for o in &a.names.occurrences {
                // Occurrences lie in the file they name (the analysed one or one it reads).
                let text = &a.sources.get(o.span.file).text;
                assert!(o.span.end as usize <= text.len());
                let d = a.names.def(o.def);
                // A name occurrence spells the name it refers to (PDDL names ignore case).
                assert!(
                    text[o.span.range()].eq_ignore_ascii_case(&d.name) || d.kind == DefKind::Base,
                    "{:?} → {:?}",
                    &text[o.span.range()],
                    d.name
                );
            }
            let _ = semantic_tokens(&a);
            let _ = document_symbols(&a);
            n += 1;
        }
    }
    assert!(n >= 4);
}

#[test]
fn hover_shows_kind_signature_and_pddl_binding() {
    let (text, a) = example("blocks_rearrange.ctask");
    // `on` in the goal of `plan blocks goal (and (on A T) …)`.
    let h = hover(&a, at(&text, "(on A T)", 0, 1)).expect("hover on a PDDL predicate");
    assert_eq!(h.kind, "PDDL predicate");
    assert_eq!(h.signature, "(on ?x - block ?y - object)");
    assert!(h.notes.iter().any(|n| n == "arity 2"), "{h:?}");
    assert!(
        h.notes
            .iter()
            .any(|n| n.contains("predicate on(x, y) = resting_on(x, y)")),
        "{h:?}"
    );
    let h = hover(&a, at(&text, "place_on(a, b)", 0, 2)).unwrap();
    assert_eq!(h.kind, "action");
    assert_eq!(h.signature, "action place_on(o: block, s: block | surface)");
    // Built-ins have no definition; the hover comes from the checker's tables.
    let h = hover(&a, at(&text, "= resting_on(x, y)", 0, 3)).unwrap();
    assert_eq!(h.kind, "built-in predicate");
    assert!(h.signature.starts_with("resting_on(x: object"), "{h:?}");
    let h = hover(&a, at(&text, "via cbirrt", 0, 5)).unwrap();
    assert_eq!(h.kind, "built-in planner");
    let h = hover(&a, at(&text, "attach o", 0, 7)).unwrap();
    assert_eq!(h.kind, "parameter");
    assert_eq!(h.signature, "o: block");
}

#[test]
fn definition_reaches_actions_predicates_types_states_and_files() {
    let (text, a) = example("blocks_rearrange.ctask");
    let def = |off| {
        let t = definition(&a, off);
        assert_eq!(t.len(), 1, "at {off}");
        def_line(&a, &t[0])
    };
    // A PDDL predicate used in a binding, a PDDL type used in a parameter list, an action
    // called from a binding, and a domain named in a task goal.
    let (line, name) = def(at(&text, "predicate next-to", 0, 11));
    assert_eq!(name, "next-to");
    assert_eq!(
        line,
        text[..at(&text, "(next-to ?x ?y", 0, 0)]
            .matches('\n')
            .count() as u32
    );
    assert_eq!(def(at(&text, "?b - block", 0, 6)).1, "block");
    let (line, _) = def(at(&text, "-> grasp(b)", 0, 4));
    assert_eq!(
        line,
        text[..at(&text, "action grasp(", 0, 0)]
            .matches('\n')
            .count() as u32
    );
    assert_eq!(def(at(&text, "goal blocks.on", 0, 6)).1, "blocks");
    assert_eq!(def(at(&text, "blocks.on(B", 0, 7)).1, "on");

    let (text, a) = example("three_glasses_bin.ctask");
    let t = definition(&a, at(&text, "-> fill", 0, 4));
    assert_eq!(def_line(&a, &t[0]).1, "fill");
    assert!(matches!(&definition(&a, at(&text, "robots/mm7", 0, 2))[0],
        Target::File(p) if p.ends_with("robots/mm7.urdf")));
}

#[test]
fn imports_are_followed_through_the_loader() {
    let mut files =
        MemoryLoader::new().with("/p/lib.ctask", "action helper(o: object) = hand open\n");
    let text = "import \"lib.ctask\"\naction a(o: object) = helper(o)\n";
    let a = analyze("/p/main.ctask", text, &mut files);
    let t = definition(&a, at(text, "helper(o)", 0, 1));
    match &t[0] {
        Target::Span(s) => assert_eq!(a.sources.get(s.file).path, "/p/lib.ctask"),
        other => panic!("{other:?}"),
    }
    assert_eq!(
        definition(&a, 9),
        vec![Target::File("/p/lib.ctask".to_string())]
    );
}

#[test]
fn symbols_nest_robot_parts_world_entities_and_pddl() {
    let (_, a) = example("blocks_rearrange.ctask");
    let s = document_symbols(&a);
    let names: Vec<&str> = s.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "panda",
            "tabletop",
            "blocks",
            "blocks",
            "grasp",
            "place_on",
            "place_next_to",
            "rearrange"
        ]
    );
    let domain = &s[2];
    assert_eq!(domain.kind, DefKind::Domain);
    assert!(
        domain
            .children
            .iter()
            .any(|c| c.name == "grasp-block" && c.kind == DefKind::PddlAction)
    );
    assert!(
        s[1].children
            .iter()
            .any(|c| c.name == "C" && c.kind == DefKind::Object)
    );
    assert!(
        s[0].children
            .iter()
            .any(|c| c.name == "arm" && c.children.len() == 7)
    );
}

#[test]
fn completion_fits_the_position() {
    let (text, a) = example("blocks_rearrange.ctask");
    // After `blocks.` only the domain's predicates, with their arity.
    let c = completions(&a, at(&text, "blocks.on(B", 0, 7)).items;
    let on = c.iter().find(|c| c.label == "on").expect("`on` is offered");
    assert!(on.detail.starts_with("arity 2"), "{on:?}");
    assert!(
        c.iter()
            .all(|c| c.kind == CompletionKind::Def(DefKind::PddlPredicate))
    );
    // Inside the PDDL block: its predicates and PDDL keywords.
    let c = completions(&a, at(&text, ":precondition (holding ?a)", 0, 15)).items;
    assert!(c.iter().any(|c| c.label == "holding"));
    assert!(c.iter().any(|c| c.label == ":effect"));
    // Between items: item keywords.
    let c = completions(&a, text.len()).items;
    assert!(c.iter().any(|c| c.label == "action"));
    assert!(!c.iter().any(|c| c.label == "grasp"));
}

#[test]
fn tokens_classify_keywords_names_and_pddl() {
    let (text, a) = example("blocks_rearrange.ctask");
    let toks = semantic_tokens(&a);
    let class = |off: usize| {
        toks.iter()
            .find(|t| t.span.start as usize == off)
            .map(|t| t.class)
    };
    for (needle, inside, want) in [
        ("robot panda", 0, TokenClass::Keyword),
        ("robot panda", 6, TokenClass::Struct),
        ("(:action grasp-block", 1, TokenClass::Keyword),
        ("(:action grasp-block", 9, TokenClass::Function),
        ("(holding ?b)", 1, TokenClass::Method),
        ("(holding ?b)", 9, TokenClass::Parameter),
        ("0.75)", 0, TokenClass::Number),
    ] {
        assert_eq!(class(at(&text, needle, 0, inside)), Some(want), "{needle}");
    }
    // Sorted and disjoint, as editors require.
    for w in toks.windows(2) {
        assert!(w[0].span.end <= w[1].span.start, "{w:?}");
    }
}

#[test]
fn queries_anywhere_in_text_with_multibyte_characters_do_not_panic() {
    let text = "// é😀\naction a(o: object) = sequence { é😀 hand open }\nworld w { object 😀é: box(1,1,1) at (0,0,0) }\n";
    let a = analyze("/x.ctask", text, &mut MemoryLoader::new());
    for off in 0..=text.len() + 2 {
        let _ = hover(&a, off);
        let _ = definition(&a, off);
        let _ = completions(&a, off);
    }
    let _ = semantic_tokens(&a);
    let _ = document_symbols(&a);
    let _ = ctask_ide::format(text);
}
