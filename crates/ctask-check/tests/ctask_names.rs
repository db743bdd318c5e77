//! The table of names a check records: definitions, and uses that point at them, in the
//! checked file and in the files it imports.

use ctask_check::ctask::names::{DefId, DefKind, Names};
use ctask_check::ctask::{Checked, MemoryLoader, check, check_with_names};
use ctask_syntax::SourceMap;

const LIB: &str = "\
robot r {
  chain arm from base at (0, 0, 0) {
    joint j1 revolute axis z limit -1..1 link capsule(r: 0.05, len: 0.3)
  }
  hand h on arm { open 0.08 closed 0.0 tcp (0, 0, 0.1) }
  config home: arm = [0]
}
action helper(o: object) = sequence { move arm to home  attach o to h }
";

const MAIN: &str = "\
import \"lib.ctask\"
world w {
  robot r at (0, 0)
  surface t: box(1, 1, 0.1) at (0, 0, 0.5)
  object g: box(0.05, 0.05, 0.05) on t at (0, 0) as glass
}
domain d = pddl {
  (define (domain d) (:requirements :typing :negative-preconditions) (:types glass) (:predicates (held ?x - glass))
    (:action take :parameters (?x - glass) :precondition (not (held ?x)) :effect (held ?x)))
}
bind d {
  type glass = glass
  predicate held(x) = attached(x)
  action take(x) -> helper(x)
}
action twice(o: glass) = sequence { helper(o)  helper(o) }
task main in w = sequence { plan d goal (held g)  twice(g) }
";

/// `text` checked as `/p/main.ctask` beside the library, with its table of names.
fn check_main(text: &str) -> (SourceMap, Checked) {
    let mut files = MemoryLoader::new().with("/p/lib.ctask", LIB);
    let mut sources = SourceMap::new();
    let c = check_with_names(
        &mut sources,
        "/p/main.ctask",
        text.as_bytes(),
        &mut files,
        &|| false,
    )
    .expect("not cancelled");
    (sources, c)
}

/// `text` checked plainly (without PDDL names) as `/p/main.ctask` beside `lib` as
/// `/p/lib.ctask`.
fn check_beside(lib: &str, text: &str) -> Checked {
    let mut files = MemoryLoader::new().with("/p/lib.ctask", lib);
    let mut sources = SourceMap::new();
    check(&mut sources, "/p/main.ctask", text.as_bytes(), &mut files)
}

/// Every definition of the table.
fn def_ids(n: &Names) -> impl Iterator<Item = DefId> + '_ {
    (0..n.defs.len()).map(DefId::from_idx)
}

fn names() -> (SourceMap, Names) {
    let (sources, c) = check_main(MAIN);
    assert!(c.diagnostics.is_empty(), "{:?}", c.diagnostics);
    (sources, c.names)
}

fn the(n: &Names, name: &str, kind: DefKind) -> DefId {
    let found: Vec<_> = def_ids(n)
        .filter(|d| n.def(*d).name == name && n.def(*d).kind == kind)
        .collect();
    assert_eq!(found.len(), 1, "{name} as {kind:?}: {found:?}");
    found[0]
}

#[test]
fn uses_point_at_their_definition_in_every_file() {
    let (sources, n) = names();
    let helper = the(&n, "helper", DefKind::Action);
    assert_eq!(
        sources.get(n.def(helper).name_span.file).path,
        "/p/lib.ctask"
    );
    // Two calls in the checked file and one in the binding.
    let uses: Vec<_> = n.uses_of(helper).collect();
    assert_eq!(uses.len(), 3, "{uses:?}");
    for u in &uses {
        let f = sources.get(u.span.file);
        assert_eq!(f.path, "/p/main.ctask");
        assert_eq!(&f.text[u.span.range()], "helper");
    }
    // Uses inside the imported file resolve too: the robot's chain, hand and configuration.
    for (name, kind) in [
        ("arm", DefKind::Chain),
        ("h", DefKind::Hand),
        ("home", DefKind::Config),
    ] {
        let d = the(&n, name, kind);
        assert!(
            n.uses_of(d)
                .any(|u| sources.get(u.span.file).path == "/p/lib.ctask"),
            "{name}"
        );
    }
}

#[test]
fn pddl_names_resolve_in_the_domain_the_binding_and_the_goal() {
    let (sources, n) = names();
    let text = |s: ctask_syntax::Span| sources.get(s.file).text[s.range()].to_string();
    let held = the(&n, "held", DefKind::PddlPredicate);
    // In the precondition, the effect, the binding and the task's goal.
    assert_eq!(n.uses_of(held).count(), 4);
    assert_eq!(n.def(held).arity, Some(1));
    assert!(
        n.def(held)
            .binding
            .as_deref()
            .unwrap()
            .contains("attached(x)")
    );
    let glass_type = the(&n, "glass", DefKind::PddlType);
    assert!(n.uses_of(glass_type).count() >= 3);
    // The goal's `g` is the world's object.
    let g = the(&n, "g", DefKind::Object);
    assert!(n.uses_of(g).any(|u| text(u.span) == "g"));
    // A PDDL variable resolves within its action.
    let x_uses: usize = def_ids(&n)
        .filter(|d| n.def(*d).kind == DefKind::PddlVariable)
        .map(|d| n.uses_of(d).count())
        .sum();
    assert_eq!(x_uses, 2);
}

#[test]
fn imports_are_file_links_and_occurrences_are_sorted() {
    let (sources, n) = names();
    assert!(
        n.file_links
            .iter()
            .any(|l| l.target == "/p/lib.ctask" && sources.get(l.span.file).path == "/p/main.ctask")
    );
    for w in n.occurrences.windows(2) {
        assert!((w[0].span.file, w[0].span.start) <= (w[1].span.file, w[1].span.start));
    }
}

#[test]
fn a_plain_check_resolves_the_same_ctask_names_without_pddl_names_or_file_links() {
    let c = check_beside(LIB, MAIN);
    let (_, n) = names();
    let ctask_defs: Vec<_> = n
        .defs
        .iter()
        .filter(|d| !d.kind.is_pddl())
        .cloned()
        .collect();
    assert!(ctask_defs.len() < n.defs.len());
    assert_eq!(c.names.defs, ctask_defs);
    // The same uses of the same definitions, which have other indices.
    let uses = |x: &Names| -> Vec<_> {
        x.occurrences
            .iter()
            .filter(|o| !x.def(o.def).kind.is_pddl())
            .map(|o| (o.span, o.is_def, x.def(o.def).clone()))
            .collect()
    };
    assert_eq!(uses(&c.names), uses(&n));
    assert!(c.names.file_links.is_empty() && !n.file_links.is_empty());
}

#[test]
fn truncated_programs_record_names_within_their_files() {
    for cut in (0..=MAIN.len()).step_by(5) {
        let (sources, c) = check_main(&MAIN[..cut]);
        for o in &c.names.occurrences {
            let f = sources.get(o.span.file);
            let spelled = f.text.get(o.span.range()).expect("in the file");
            let def = c.names.def(o.def);
            assert!(
                spelled.eq_ignore_ascii_case(&def.name) || def.kind == DefKind::Base,
                "cut {cut}: {spelled:?} → {:?}",
                def.name
            );
        }
    }
}

#[test]
fn repeated_locals_mean_their_first_and_accepted_names_are_states() {
    let text = "\
action a(o: object, o: object) = automaton {
  start s
  state s { hand open -> s -> fin }
  state s { hand close -> fin }
  accept fin
}
";
    let mut files = MemoryLoader::new();
    let mut sources = SourceMap::new();
    let c = check(&mut sources, "/p/a.ctask", text.as_bytes(), &mut files);
    let n = &c.names;
    let defs = |kind: DefKind, name: &str| -> Vec<_> {
        def_ids(n)
            .filter(|d| n.def(*d).kind == kind && n.def(*d).name == name)
            .collect()
    };
    let states = defs(DefKind::State, "s");
    assert_eq!(states.len(), 2);
    // `start s` and both transitions to `s` mean the first state `s`.
    assert_eq!(n.uses_of(states[0]).count(), 2);
    assert_eq!(n.uses_of(states[1]).count(), 0);
    // `fin` is defined where it is accepted, and the transitions to it are its uses.
    let fin = defs(DefKind::State, "fin");
    assert_eq!(fin.len(), 1);
    assert_eq!(n.uses_of(fin[0]).count(), 2);
    assert_eq!(defs(DefKind::Param, "o").len(), 2);
}

#[test]
fn an_entity_name_means_its_first_entity_in_imported_files_first() {
    // `g` is a surface in the imported world and an object in the checked file's: its
    // uses mean the imported surface, as the checker lowers imported files first. `h` is
    // an object, then a surface, in one world: its uses mean the object.
    let lib = "\
world w1 {
  surface g: box(1, 1, 0.1) at (0, 0, 0.5)
}
";
    let main = "\
import \"lib.ctask\"
world w2 {
  object g: box(0.05, 0.05, 0.05) at (0, 0, 1) as cup
  object h: box(0.05, 0.05, 0.05) at (0, 0, 2) as cup
  surface h: box(1, 1, 0.1) at (0, 0, 0.5)
}
action look(o: object) = sequence { }
action take(c: cup) = sequence { look(c) }
task main in w2 = sequence { look(g)  look(h)  take(h) }
";
    let c = check_beside(lib, main);
    let messages: Vec<&str> = c.diagnostics.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        messages,
        [
            "the entity `h` is defined twice in this world",
            "`g` is a surface, but `o` takes object",
        ]
    );
}

#[test]
fn group_names_come_from_every_robot_with_suggestions() {
    // The groups of the imported robot `r` (`arm`) and of the checked file's (its base and
    // the group `both`) are known, whichever robot the task's world has; a misspelt one
    // gets the closest of them.
    let main = "\
import \"lib.ctask\"
robot q {
  base planar { x: -1.0..1.0, y: -1.0..1.0, yaw: free }
  chain leg from base at (0, 0, 0) {
    joint k1 revolute axis z limit -1..1 link capsule(r: 0.05, len: 0.3)
  }
  group both = [base, k1]
}
action go() = sequence { move arm to home  move both to home  move bth to home  move base to home }
task main in w = go()
world w { robot q at (0, 0) }
";
    let c = check_beside(LIB, main);
    let reports: Vec<(&str, Option<&str>)> = c
        .diagnostics
        .iter()
        .map(|d| (d.message.as_str(), d.hint.as_deref()))
        .collect();
    assert_eq!(
        reports,
        [
            ("`both` has no configuration `home`", None),
            ("unknown joint group `bth`", Some("did you mean `both`?")),
            ("`base` has no configuration `home`", None),
            ("the robot `q` of world `w` has no group `arm`", None),
        ]
    );
}

#[test]
fn hand_names_are_the_hands_a_robot_mounted() {
    // `h` of the imported robot is mounted and known; `loose` is on no chain of `q`, so a
    // body naming it is told it is unknown, with the mounted `h` as the closest.
    let main = "\
import \"lib.ctask\"
robot q {
  hand loose on nowhere { open 0.05 }
}
action grab(o: object) = sequence { hand h open  hand loose open  attach o to hh }
";
    let c = check_beside(LIB, main);
    let reports: Vec<(&str, Option<&str>)> = c
        .diagnostics
        .iter()
        .filter(|d| d.code == "C0102")
        .map(|d| (d.message.as_str(), d.hint.as_deref()))
        .collect();
    assert_eq!(
        reports,
        [
            ("unknown chain or link `nowhere`", None),
            ("unknown hand `loose`", None),
            ("unknown hand `hh`", Some("did you mean `h`?")),
        ]
    );
}
