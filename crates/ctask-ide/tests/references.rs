//! References, highlights and rename for every kind of name; hover comments, folding,
//! workspace symbols, range formatting and the diagnostics of imported files.

use ctask_ide::{
    Analysis, FoldKind, MemoryLoader, analyze, folding_ranges, format_range, highlights, hover,
    import_diagnostics, prepare_rename, references, rename, workspace_symbols,
};

mod common;
use common::{Fs, at, example};
use ctask_syntax::Severity;

/// Each reference as the text of its line (trimmed), with `*` before a definition.
fn refs(a: &Analysis, offset: usize) -> Vec<String> {
    references(a, offset, true)
        .into_iter()
        .map(|r| {
            let f = a.sources.get(r.span.file);
            let line = f.line_of(r.span.start as usize);
            let text = f.text[f.line_range(line)].trim();
            format!("{}{text}", if r.is_def { "*" } else { "" })
        })
        .collect()
}

/// The text after applying a rename's edits to the analysed file.
fn renamed(a: &Analysis, offset: usize, new: &str) -> Result<String, String> {
    let spans = rename(a, offset, new)?;
    let mut text = a.sources.get(ctask_ide::MAIN).text.clone();
    for s in spans.iter().rev() {
        assert_eq!(s.file, ctask_ide::MAIN, "{spans:?}");
        text.replace_range(s.range(), new);
    }
    Ok(text)
}

#[test]
fn references_of_an_action_include_its_binding() {
    let (text, a) = example("blocks_rearrange.ctask");
    let r = refs(&a, at(&text, "action grasp(", 0, 8));
    assert_eq!(
        r,
        [
            "action grasp-block(b)                     -> grasp(b)",
            "*action grasp(o: block) = sequence {",
        ]
    );
    // Without the declaration; from a use.
    let uses = references(&a, at(&text, "-> grasp(b)", 0, 4), false);
    assert_eq!(uses.len(), 1);
}

#[test]
fn references_of_entities_reach_plan_and_task_goals() {
    let (text, a) = example("blocks_rearrange.ctask");
    let r = refs(&a, at(&text, "object C:", 0, 7));
    assert_eq!(
        r[0],
        "*object C: box(0.05, 0.05, 0.05) at (0.6, -0.1, 0.825) as block"
    );
    let goal = "plan blocks goal (and (on A T) (on C T) (next-to C A) (on B C))";
    assert_eq!(r.iter().filter(|l| *l == goal).count(), 3, "{r:#?}");
    assert!(
        r.contains(&"goal blocks.on(B, C) and blocks.next-to(C, A)".to_string()),
        "{r:#?}"
    );
    // A surface, used as a placement and in goals.
    let r = refs(&a, at(&text, "on T at (0.0, -0.1)", 0, 3));
    assert!(r[0].starts_with("*surface T:"), "{r:#?}");
    assert!(
        r.iter().filter(|l| l.starts_with("object")).count() == 2,
        "{r:#?}"
    );
}

#[test]
fn references_of_groups_and_configurations() {
    let (text, a) = example("blocks_rearrange.ctask");
    let r = refs(&a, at(&text, "move arm to home", 0, 13));
    assert_eq!(
        r,
        [
            "*config home: arm = [0, -0.78, 0, -2.36, 0, 1.57, 0.78]",
            "move arm to home"
        ]
    );
    let r = refs(&a, at(&text, "chain arm", 0, 7));
    assert_eq!(r[0], "*chain arm from base at (0, 0, 0.75) {");
    for user in [
        "hand gripper on arm { open 0.08 closed 0.0 tcp (0, 0, 0.1) }",
        "config home: arm = [0, -0.78, 0, -2.36, 0, 1.57, 0.78]",
        "move arm to home",
    ] {
        assert!(r.contains(&user.to_string()), "{user}: {r:#?}");
    }
    assert!(r.iter().filter(|l| l.starts_with("poses arm")).count() >= 2);
}

#[test]
fn references_of_pddl_names_span_the_domain_its_binding_and_goals() {
    let (text, a) = example("blocks_rearrange.ctask");
    // The predicate `next-to`: its declaration, effects and preconditions, its binding,
    // the plan goal and the task goal.
    let r = refs(&a, at(&text, "(next-to ?x ?y", 0, 1));
    assert!(r[0].starts_with("*(holding ?x - block) (next-to"), "{r:#?}");
    assert!(r.contains(&"predicate next-to(x, y) = distance(x, y) < 0.08".to_string()));
    assert!(
        r.contains(&"plan blocks goal (and (on A T) (on C T) (next-to C A) (on B C))".to_string())
    );
    assert!(r.contains(&"goal blocks.on(B, C) and blocks.next-to(C, A)".to_string()));
    assert_eq!(r.len(), 8, "{r:#?}");
    // The same set from any occurrence: the binding, the task goal.
    assert_eq!(refs(&a, at(&text, "predicate next-to", 0, 12)), r);
    assert_eq!(refs(&a, at(&text, "blocks.next-to", 0, 8)), r);
    // The type `table`: declared, used in a parameter list, bound.
    let r = refs(&a, at(&text, "(:types block table)", 0, 15));
    assert_eq!(
        r,
        [
            "*(:types block table)",
            ":parameters (?a - block ?t - table)",
            ":parameters (?a ?b - block ?t - table)",
            "type table = surface",
        ]
    );
    // A PDDL action and its binding.
    let r = refs(&a, at(&text, "(:action place-block-on-table", 0, 10));
    assert_eq!(
        r,
        [
            "*(:action place-block-on-table",
            "action place-block-on-table(a, t)         -> place_on(a, t)",
        ]
    );
}

#[test]
fn highlights_stay_in_the_file_and_mark_the_definition() {
    let (text, a) = example("blocks_rearrange.ctask");
    let h = highlights(&a, at(&text, "attach o to", 0, 7));
    // `o` of `grasp`: the parameter and its three uses in the body.
    assert_eq!(h.len(), 3, "{h:?}");
    assert!(h[0].is_def && h[1..].iter().all(|r| !r.is_def));
    assert!(highlights(&a, at(&text, "hand close", 0, 1)).is_empty());
}

#[test]
fn rename_edits_every_occurrence_and_the_result_checks_clean() {
    let (text, a) = example("blocks_rearrange.ctask");
    for (needle, inside, new) in [
        ("action grasp(", 8, "take"),
        ("object C:", 7, "Cube"),
        ("move arm to home", 13, "rest"),
        ("chain arm", 7, "manipulator"),
        ("(next-to ?x ?y", 1, "beside"),
        ("(:types block table)", 15, "counter"),
        ("(:action place-block-on-table", 10, "put-down"),
        ("attach o to", 7, "item"),
        ("as block", 3, "cube"),
        ("?b - block)", 0, "?blk"),
    ] {
        let off = at(&text, needle, 0, inside);
        let span = prepare_rename(&a, off).unwrap_or_else(|e| panic!("{needle}: {e}"));
        assert!(span.start as usize <= off && off <= span.end as usize);
        let out = renamed(&a, off, new).unwrap_or_else(|e| panic!("{needle}: {e}"));
        assert!(out.contains(new), "{needle}");
        let path = format!("{}/../../examples/x.ctask", env!("CARGO_MANIFEST_DIR"));
        let b = analyze(&path, &out, &mut Fs);
        assert!(
            b.diagnostics.is_empty(),
            "{needle} → {new}: {:#?}",
            b.diagnostics
        );
    }
}

#[test]
fn rename_refuses_keywords_builtins_non_names_and_clashes() {
    let (text, a) = example("blocks_rearrange.ctask");
    let grasp = at(&text, "action grasp(", 0, 8);
    for (new, why) in [
        ("sequence", "keyword"),
        ("action", "keyword"),
        ("birrt", "built-in"),
        ("resting_on", "built-in"),
        ("two words", "not a name"),
        ("9lives", "not a name"),
        ("place_on", "already the name of the action `place_on`"),
        ("A", "already the name of the object `A`"),
    ] {
        let e = rename(&a, grasp, new).unwrap_err();
        assert!(e.contains(why), "{new}: {e}");
    }
    // A parameter cannot take the name of another parameter of its action, nor of a
    // global its body uses (that use would come to mean the parameter).
    let o = at(&text, "detach o onto s", 0, 7);
    assert!(rename(&a, o, "s").unwrap_err().contains("parameter `s`"));
    let o = at(&text, "attach o to gripper", 0, 7);
    assert!(
        rename(&a, o, "gripper")
            .unwrap_err()
            .contains("hand `gripper`")
    );
    // A global that a parameter of the new name would capture.
    let hand = at(&text, "hand gripper on", 0, 6);
    let e = rename(&a, hand, "o").unwrap_err();
    assert!(e.contains("would then mean the parameter `o`"), "{e}");
    // PDDL names of one domain share a namespace, case aside; a variable keeps its `?`.
    let holding = at(&text, "(holding ?x - block)", 0, 1);
    assert!(
        rename(&a, holding, "ON")
            .unwrap_err()
            .contains("PDDL predicate `on`")
    );
    assert!(rename(&a, holding, "and").unwrap_err().contains("keyword"));
    let var = at(&text, "?b - block)", 0, 0);
    assert!(rename(&a, var, "b").unwrap_err().contains("`?`"));
    // `base` and built-ins cannot be renamed at all.
    assert!(prepare_rename(&a, at(&text, "from base", 0, 6)).is_err());
    assert!(prepare_rename(&a, at(&text, "via birrt", 0, 5)).is_err());
}

#[test]
fn rename_reaches_into_imported_files() {
    let mut loader = MemoryLoader::new().with(
        "/p/lib.ctask",
        "action helper(o: object) = hand open\naction twice(o: object) = sequence { helper(o) helper(o) }\n",
    );
    let text = "import \"lib.ctask\"\naction main_one(o: object) = helper(o)\n";
    let a = analyze("/p/main.ctask", text, &mut loader);
    assert!(
        a.diagnostics.iter().all(|d| d.severity != Severity::Error),
        "{:?}",
        a.diagnostics
    );
    let spans = rename(&a, at(text, "helper(o)", 0, 1), "assist").unwrap();
    let files: Vec<&str> = spans
        .iter()
        .map(|s| a.sources.get(s.file).path.as_str())
        .collect();
    assert_eq!(
        files,
        [
            "/p/main.ctask",
            "/p/lib.ctask",
            "/p/lib.ctask",
            "/p/lib.ctask"
        ]
    );
    // A clash with a name of the imported file is refused too.
    assert!(rename(&a, at(text, "main_one", 0, 1), "twice").is_err());
}

#[test]
fn hover_shows_the_comment_above_a_definition() {
    let (text, a) = example("blocks_rearrange.ctask");
    let h = hover(&a, at(&text, "-> place_on(a, b)", 0, 4)).unwrap();
    assert_eq!(
        h.doc.as_deref(),
        Some("Put the held block on top of another block or on the table.")
    );
    let h = hover(&a, at(&text, "action grasp(", 0, 8)).unwrap();
    assert_eq!(h.doc, None);
    // Several lines, markers and one space removed; a blank line ends the block.
    let text = "// not this\n\n// Opens\n//  the hand.\naction a(o: object) = hand open\ntask t in w = a(x)\n";
    let a = analyze("/x.ctask", text, &mut MemoryLoader::new());
    let h = hover(&a, at(text, "= a(x)", 0, 2)).unwrap();
    assert_eq!(h.doc.as_deref(), Some("Opens\n the hand."));
}

#[test]
fn folding_follows_items_blocks_imports_and_comments() {
    let (text, a) = example("blocks_rearrange.ctask");
    let f = folding_ranges(&a);
    let line = |needle: &str| text[..at(&text, needle, 0, 0)].matches('\n').count() as u32;
    let has = |start: &str, kind: FoldKind| {
        f.iter()
            .any(|r| r.start_line == line(start) && r.kind == kind && r.end_line > r.start_line)
    };
    assert!(has("robot panda", FoldKind::Region));
    assert!(has("chain arm", FoldKind::Region));
    assert!(has("domain blocks", FoldKind::Region));
    assert!(has("(:action grasp-block", FoldKind::Region));
    assert!(has("task rearrange", FoldKind::Region));
    assert!(has("// Symbolic table", FoldKind::Comment));
    let mut sorted = f.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(f, sorted);

    let text = "import \"a.ctask\"\nimport \"b.ctask\"\n\naction a(o: object) = hand open\n";
    let a = analyze("/x.ctask", text, &mut MemoryLoader::new());
    let f = folding_ranges(&a);
    assert!(
        f.iter()
            .any(|r| r.kind == FoldKind::Imports && r.start_line == 0 && r.end_line == 1),
        "{f:?}"
    );
}

#[test]
fn workspace_symbols_cover_imported_files_and_filter_by_query() {
    let mut loader = MemoryLoader::new().with(
        "/p/lib.ctask",
        "action helper(o: object) = hand open\naction other(o: object) = hand close\n",
    );
    let text = "import \"lib.ctask\"\naction main_help(o: object) = helper(o)\n";
    let a = analyze("/p/main.ctask", text, &mut loader);
    let s = workspace_symbols(&a, "HELP", 100);
    let names: Vec<(&str, &str)> = s
        .iter()
        .map(|s| (s.name.as_str(), s.path.as_str()))
        .collect();
    assert_eq!(
        names,
        [("main_help", "/p/main.ctask"), ("helper", "/p/lib.ctask")]
    );
    assert_eq!(workspace_symbols(&a, "", 100).len(), 3);
    assert_eq!(workspace_symbols(&a, "", 1).len(), 1);
    // Parameters are not workspace symbols.
    assert!(
        workspace_symbols(&a, "o", 100)
            .iter()
            .all(|s| s.name != "o")
    );
}

#[test]
fn range_formatting_touches_only_the_lines_of_the_range() {
    let text = "action a(o: object) = sequence {\n        hand open\n      hand close\n}\n";
    // The second line only.
    let start = at(text, "hand open", 0, 2);
    let (old, new) = format_range(text, start, start).unwrap();
    assert_eq!(&text[old.clone()], "        hand open\n");
    assert_eq!(new, "  hand open\n");
    // Both lines of the body.
    let (old, new) = format_range(text, start, at(text, "close", 0, 0)).unwrap();
    assert_eq!(&text[old], "        hand open\n      hand close\n");
    assert_eq!(new, "  hand open\n  hand close\n");
    // Formatted lines need no edit.
    assert_eq!(format_range(text, 0, 3), None);
}

#[test]
fn diagnostics_of_imported_files_show_on_the_import_line() {
    let mut loader = MemoryLoader::new()
        .with(
            "/p/lib.ctask",
            "import \"deep.ctask\"\naction helper(o: object) = nope(o)\n",
        )
        .with(
            "/p/deep.ctask",
            b"action d(o: object) = hand open\n\xff\n".to_vec(),
        )
        .with("/p/fine.ctask", "action fine(o: object) = hand open\n");
    let text = "import \"fine.ctask\"\nimport \"lib.ctask\"\naction m(o: object) = helper(o)\n";
    let c = ctask_ide::check("/p/main.ctask", text, &mut loader);
    assert!(
        c.diagnostics
            .iter()
            .all(|d| d.span.file != ctask_ide::MAIN || d.severity != Severity::Error),
        "{:#?}",
        c.diagnostics
    );
    let s = import_diagnostics(&c.sources, &c.names, &c.diagnostics);
    assert_eq!(s.len(), 1, "{s:#?}");
    let d = &s[0];
    assert_eq!(d.code, ctask_ide::IN_READ_FILE);
    assert_eq!(d.severity, Severity::Error);
    assert_eq!(&text[d.span.range()], "\"lib.ctask\"");
    // The bytes that are not UTF-8, in the file lib.ctask imports, as a label where they
    // are (the checker then leaves names it cannot place alone).
    assert!(
        d.message.starts_with("1 error in /p/deep.ctask"),
        "{}",
        d.message
    );
    assert_eq!(d.labels.len(), 1);
    assert_eq!(c.sources.get(d.labels[0].span.file).path, "/p/deep.ctask");

    // An unknown action in the imported file itself; a warning alone is a warning.
    let mut loader = MemoryLoader::new()
        .with(
            "/p/lib.ctask",
            "action helper(o: object) = nope(o)
",
        )
        .with(
            "/p/warn.ctask",
            "action unused_one(o: object) = hand open
",
        );
    let text = "import \"lib.ctask\"\nimport \"warn.ctask\"\n";
    let c = ctask_ide::check("/p/main.ctask", text, &mut loader);
    let s = import_diagnostics(&c.sources, &c.names, &c.diagnostics);
    let shown: Vec<(&str, Severity)> = s
        .iter()
        .map(|d| (&text[d.span.range()], d.severity))
        .collect();
    assert_eq!(shown, [("\"lib.ctask\"", Severity::Error)], "{s:#?}");
    assert!(
        s[0].message.contains("unknown action `nope`"),
        "{}",
        s[0].message
    );
}

#[test]
fn a_placeholder_measured_by_a_cost_is_renamed_there_too() {
    let (text, a) = example("inspection_tour.ctask");
    let line = "  action drive(a, b) -> drive_to(a, b) cost distance(a, b)";
    assert!(text.contains(line));
    // From the use inside the cost, the placeholder `a` and its three uses.
    let offset = at(&text, "cost distance(a, b)", 0, "cost distance(".len());
    let edited = renamed(&a, offset, "src").expect("a placeholder can be renamed");
    assert!(
        edited.contains("  action drive(src, b) -> drive_to(src, b) cost distance(src, b)"),
        "{edited}"
    );
}
