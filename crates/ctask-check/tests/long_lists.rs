//! Long lists a program (or a generator) may write: thousands of parameters, states, joints,
//! entities or mutually calling actions. The checks over them are linear (their timing is in
//! docs/benchmarks.md, from `bench/ctask/hostile.sh`); here, that their results stay right.

use ctask_check::ctask::{Checked, MemoryLoader, SourceLoader, check};
use ctask_check::model::{Model, WorldKind};
use ctask_syntax::{Diagnostic, SourceMap};

const N: usize = 3000;

fn run(text: &str) -> (Model, Vec<Diagnostic>) {
    let c = run_with(text, &mut MemoryLoader::new());
    (c.model, c.diagnostics)
}

fn run_with(text: &str, loader: &mut dyn SourceLoader) -> Checked {
    check(
        &mut SourceMap::new(),
        "input.ctask",
        text.as_bytes(),
        loader,
    )
}

/// `line(i)` for each `i` below `n`, joined.
fn lines(n: usize, line: impl Fn(usize) -> String) -> String {
    (0..n).map(line).collect()
}

/// `world w { … }` holding objects `o0` … `o{n-1}` one above the other; with `classes`,
/// `oI` is of class `cI`.
fn world_of(n: usize, classes: bool) -> String {
    let mut text = String::from("world w {\n");
    text += &lines(n, |i| {
        let class = if classes {
            format!(" as c{i}")
        } else {
            String::new()
        };
        // Stacked a metre apart, the first one standing on the floor.
        format!("  object o{i}: box(0.1, 0.1, 0.1) at (0, 0, {i}.05){class}\n")
    });
    text + "}\n"
}

fn errors(d: &[Diagnostic]) -> Vec<String> {
    d.iter()
        .filter(|d| d.severity == ctask_syntax::Severity::Error)
        .map(|d| format!("{} {}", d.code, d.message))
        .collect()
}

#[test]
fn a_stack_written_top_first_is_placed_bottom_up() {
    let mut text = String::from("world w {\n  surface floor: box(1, 1, 0.1) at (0, 0, 0)\n");
    text += &lines(N, |i| {
        format!(
            "  object o{i}: box(0.1, 0.1, 0.1) on o{} at (0, 0)\n",
            i + 1
        )
    });
    text += &format!("  object o{N}: box(0.1, 0.1, 0.1) on floor at (0, 0)\n}}\n");
    let (model, d) = run(&text);
    assert!(errors(&d).is_empty(), "{:?}", errors(&d));
    let WorldKind::Scene(scene) = &model.worlds[0].kind else {
        panic!("a scene");
    };
    let z = |name: &str| {
        let e = scene.entity(name).expect("defined");
        scene.entities[e.idx()].pose.translation[2]
    };
    // The floor's top is at 0.05; each box is 0.1 high and rests on the one below.
    let bottom = z(&format!("o{N}"));
    let top = z("o0");
    assert!((bottom - 0.1).abs() < 1e-6, "bottom at {bottom}");
    assert!(
        (top - (0.1 + N as f64 * 0.1)).abs() < 1e-6,
        "top at {top}, expected {}",
        0.1 + N as f64 * 0.1
    );
}

#[test]
fn a_duplicate_among_thousands_of_parameters_is_found() {
    let params: Vec<String> = (0..N).map(|i| format!("p{i}: object")).collect();
    let text = format!(
        "action a({}, p{}: object) = sequence {{ }}\n",
        params.join(", "),
        N / 2
    );
    let (_, d) = run(&text);
    let e = errors(&d);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(
        e[0].contains(&format!("`p{}` is declared twice", N / 2)),
        "{e:?}"
    );
}

#[test]
fn a_duplicate_among_thousands_of_fields_is_found() {
    // A `tsr` block of thousands of distinct fields (all unknown but one) and one given
    // twice: the duplicate is found by name, at its second place, pointing at the first.
    let fields: Vec<String> = (0..N).map(|i| format!("f{i}: 0")).collect();
    let text = format!(
        "robot r {{ chain arm from base {{ joint j revolute }} }}\n\
         world w {{ robot r at (0, 0) }}\n\
         task t in w = sequence {{ tsr arm {{ {}, f{}: 1 }} }}\n",
        fields.join(", "),
        N / 2
    );
    let (_, d) = run(&text);
    let twice: Vec<&Diagnostic> = d
        .iter()
        .filter(|d| d.message.contains("is given twice"))
        .collect();
    assert_eq!(twice.len(), 1, "{:?}", errors(&d));
    assert_eq!(
        twice[0].message,
        format!("the field `f{}` is given twice", N / 2)
    );
    let at = |s: ctask_syntax::Span| &text[s.start as usize..s.end as usize];
    assert_eq!(at(twice[0].span), format!("f{}", N / 2));
    let first = twice[0].labels[0].span;
    assert!(first.start < twice[0].span.start, "{first:?}");
    assert_eq!(at(first), format!("f{}", N / 2));
}

#[test]
fn a_long_chain_of_states_is_reachable() {
    let mut text = String::from("world w { }\naction f() = sequence { }\n");
    text += "task t in w = automaton {\n  start s0\n";
    text += &lines(N, |i| format!("  state s{i} {{ f() -> s{} }}\n", i + 1));
    text += &format!("  accept s{N}\n}}\n");
    let (_, d) = run(&text);
    assert!(d.is_empty(), "{:?}", errors(&d));
}

#[test]
fn a_robot_with_thousands_of_joints_and_groups() {
    let mut text = String::from("robot r {\n  chain arm from base {\n");
    text += &lines(N, |i| {
        format!("    joint j{i} revolute axis z limit -1..1\n")
    });
    text += "  }\n";
    text += &lines(N, |i| format!("  group g{i} = [j{i}]\n"));
    text += &format!("  group g{} = [j0]\n", N / 3);
    text += &format!("  config c: g{} = [0.5]\n}}\n", N - 1);
    let (model, d) = run(&text);
    let e = errors(&d);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].contains(&format!("the group `g{}` is defined twice", N / 3)));
    let r = &model.robots[0];
    assert_eq!(r.joints.len(), N);
    assert_eq!(r.configs.len(), 1);
}

#[test]
fn a_chain_listed_thousands_of_times_in_a_group_adds_its_joints_once() {
    let mut text = String::from("robot r {\n  chain arm from base {\n");
    text += &lines(N, |i| {
        format!("    joint j{i} revolute axis z limit -1..1\n")
    });
    text += "  }\n  group sub = [arm, arm]\n  group g = [";
    text += &vec!["arm, sub"; N].join(", ");
    text += "]\n}\n";
    let (model, d) = run(&text);
    assert!(errors(&d).is_empty(), "{:?}", errors(&d));
    let r = &model.robots[0];
    let g = r.group("g").expect("the group");
    match &r.groups[g.idx()].kind {
        ctask_check::model::GroupKind::Joints(j) => {
            assert_eq!(j.len(), N);
            assert!(
                j.iter().enumerate().all(|(i, x)| x.idx() == i),
                "in chain order"
            );
        }
        other => panic!("joints expected, found {other:?}"),
    }
}

#[test]
fn a_ring_of_thousands_of_actions_is_one_short_cycle_report() {
    let mut text = String::new();
    text += &lines(N, |i| format!("action a{i}() = a{}()\n", (i + 1) % N));
    let (_, d) = run(&text);
    let e = errors(&d);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].contains(&format!("({N} definitions)")), "{e:?}");
    assert!(e[0].len() < 200, "the message stays short: {}", e[0]);
    assert!(d[0].labels.len() <= 8);
}

#[test]
fn thousands_of_unknown_surfaces_stop_at_the_cap() {
    let mut text = String::from("world w {\n");
    text += &lines(N, |i| {
        format!("  object o{i}: box(0.1, 0.1, 0.1) on zz{i} at (0, 0)\n")
    });
    text += "}\n";
    let (_, d) = run(&text);
    // The first reports, with a suggestion where one is close; then the cap's diagnostic.
    assert_eq!(d.len(), ctask_check::ctask::MAX_DIAGNOSTICS + 1);
    assert_eq!(d.last().map(|d| d.code), Some("C0004"));
    assert!(
        d[0].message.contains("unknown surface `zz0`"),
        "{}",
        d[0].message
    );
}

#[test]
fn suggestions_for_unknown_names_have_a_budget() {
    // Each report would compare its name with all 20 000 entities; the first reports still
    // get their suggestion, and the check stops suggesting long before the hundredth.
    let mut text = String::from("world w {\n");
    text += &lines(20_000, |i| format!("object o{i}: box(1,1,1) at (0,0,0)\n"));
    text += &lines(100, |i| {
        format!("  object q{i}: box(1, 1, 1) on o{i}x at (0, 0)\n")
    });
    text += "}\n";
    let (_, d) = run(&text);
    let unknown: Vec<&Diagnostic> = d
        .iter()
        .filter(|d| d.message.starts_with("unknown surface"))
        .collect();
    assert_eq!(unknown.len(), 100);
    assert_eq!(unknown[0].hint.as_deref(), Some("did you mean `o0`?"));
    let hinted = unknown.iter().filter(|d| d.hint.is_some()).count();
    assert!(
        (1..20).contains(&hinted),
        "{hinted} reports have a suggestion"
    );
}

/// `n` diagnostics of `code`, each further on than the one before.
fn assert_reported_in_order(d: &[Diagnostic], code: &str, n: usize) {
    let found: Vec<_> = d.iter().filter(|d| d.code == code).collect();
    assert_eq!(found.len(), n, "{:?}", errors(d));
    assert!(found.windows(2).all(|w| w[0].span.start < w[1].span.start));
}

/// A loader that counts its reads.
struct Counting {
    inner: MemoryLoader,
    reads: usize,
}

impl SourceLoader for Counting {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, Vec<u8>), String> {
        self.reads += 1;
        self.inner.load(from, path)
    }

    fn resolve(&mut self, from: &str, path: &str) -> Option<String> {
        self.inner.resolve(from, path)
    }
}

#[test]
fn an_import_written_thousands_of_times_is_read_once() {
    let mut text = "import \"lib.ctask\"\n".repeat(N);
    text += &"import \"missing.ctask\"\n".repeat(3);
    let mut loader = Counting {
        inner: MemoryLoader::new().with("lib.ctask", "world w { }\n"),
        reads: 0,
    };
    let c = run_with(&text, &mut loader);
    assert_eq!(loader.reads, 2, "one read per distinct import");
    // Every import of the missing file is reported, each at its own line.
    assert_reported_in_order(&c.diagnostics, "C0901", 3);
}

#[test]
fn more_distinct_imports_than_the_limit_are_not_read() {
    let limit = ctask_check::ctask::MAX_IMPORTS;
    let text: String = (0..limit + 10)
        .map(|i| format!("import \"m{i}.ctask\"\n"))
        .collect();
    // Files that exist, so that the limit's report is not hidden behind a hundred others.
    let mut inner = MemoryLoader::new();
    for i in 0..limit + 10 {
        inner = inner.with(&format!("m{i}.ctask"), format!("fact f{i}()\n"));
    }
    let mut loader = Counting { inner, reads: 0 };
    let c = run_with(&text, &mut loader);
    assert_eq!(loader.reads, limit);
    let over = c
        .diagnostics
        .iter()
        .filter(|d| d.message.starts_with(&format!("more than {limit} imports")))
        .count();
    assert_eq!(over, 1, "the limit is reported once");
}

#[test]
fn the_import_limit_counts_files_not_import_lines() {
    // A chain of files that each import a shared library and the next file: twice as many
    // import lines as files, and more lines than the limit.
    let limit = ctask_check::ctask::MAX_IMPORTS;
    let m = limit * 2 / 3;
    let mut inner = MemoryLoader::new().with("lib.ctask", "fact shared()\n");
    for i in 0..m {
        let next = if i + 1 < m {
            format!("import \"m{}.ctask\"\n", i + 1)
        } else {
            String::new()
        };
        inner = inner.with(
            &format!("m{i}.ctask"),
            format!("import \"./lib.ctask\"\n{next}fact f{i}()\n"),
        );
    }
    let mut loader = Counting { inner, reads: 0 };
    let c = run_with("import \"m0.ctask\"\nimport \"lib.ctask\"\n", &mut loader);
    assert_eq!(errors(&c.diagnostics), Vec::<String>::new());
    assert_eq!(loader.reads, m + 1, "each file read once");
    assert_eq!(c.modules.len(), m + 2);
}

#[test]
fn thousands_of_tasks_in_one_large_world() {
    let mut text = world_of(N, false);
    text += "action f(x: object) = sequence { }\n";
    text += &lines(N, |i| format!("task t{i} in w = f(o{i})\n"));
    // One task asks for an entity the world does not have.
    text += "task bad in w = f(nothing)\n";
    let (model, d) = run(&text);
    let e = errors(&d);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].contains("`nothing`"), "{e:?}");
    assert_eq!(model.tasks.len(), N + 1);
    // The world each task was checked against is still the model's, whole.
    let WorldKind::Scene(scene) = &model.worlds[0].kind else {
        panic!("a scene");
    };
    assert_eq!(model.worlds[0].name, "w");
    assert_eq!(scene.entities.len(), N);
}

#[test]
fn planning_instances_stop_at_the_budget_with_one_error() {
    // 2 000 actions and a robot per plan instance: 300 tasks need about 600 000 elements,
    // more than the budget.
    let n = 2000;
    let mut text = String::from(
        "robot r { chain arm from base { joint j revolute } }\nworld w { robot r at (0, 0) object o1: box(1, 1, 1) at (0, 0, 0) }\naction f(x: object) = sequence { }\n",
    );
    text += "domain d = pddl { (define (domain d) (:predicates (p ?x))";
    text += &lines(n, |i| {
        format!(" (:action a{i} :parameters (?x) :precondition (p ?x) :effect (not (p ?x)))")
    });
    text += ") }\nbind d { type object = object predicate p(x) = true";
    text += &lines(n, |i| format!(" action a{i}(x) -> f(x)"));
    text += " }\n";
    text += &lines(300, |i| format!("task t{i} in w = plan d goal (p o1)\n"));
    let (_, d) = run(&text);
    let over: Vec<_> = d.iter().filter(|d| d.code == "C0905").collect();
    assert_eq!(over.len(), 1, "{:?}", errors(&d));
    let budget = ctask_check::ctask::PLAN_BUDGET;
    assert!(over[0].message.contains(&budget.to_string()));
}

const URDF: &str = r#"<?xml version="1.0"?>
<robot name="mini">
  <link name="root"/>
  <link name="tip"/>
  <joint name="a" type="revolute"><parent link="root"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"#;

const PDDL: &str = "(define (domain d) (:predicates (p ?x)) (:action go :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))\n";

#[test]
fn a_urdf_or_pddl_file_named_thousands_of_times_is_read_once() {
    let mut text = lines(N, |i| format!("robot r{i} = urdf \"arm.urdf\"\n"));
    text += &lines(N, |i| format!("domain d{i} = pddl file \"d.pddl\"\n"));
    text += &"robot gone = urdf \"missing.urdf\"\n".repeat(3);
    let mut loader = Counting {
        inner: MemoryLoader::new()
            .with("arm.urdf", URDF)
            .with("d.pddl", PDDL),
        reads: 0,
    };
    let c = run_with(&text, &mut loader);
    assert_eq!(loader.reads, 3, "one read per distinct file");
    // Each reference still makes a robot or domain of its own, built from the file.
    assert_eq!(c.model.robots.len(), N + 3);
    assert!(c.model.robots[..N].iter().all(|r| r.joints.len() == 1));
    assert_eq!(c.model.domains.len(), N);
    assert!(c.model.domains.iter().all(|d| d.lifted.actions.len() == 1));
    // Every reference of the missing file is reported, each at its own line.
    assert_reported_in_order(&c.diagnostics, "C0901", 3);
}

#[test]
fn a_urdf_or_pddl_file_named_in_several_spellings_is_read_once() {
    let spell = [
        "arm.urdf",
        "./arm.urdf",
        "x/../arm.urdf",
        "./x/.././arm.urdf",
    ];
    let mut text = lines(N, |i| format!("robot r{i} = urdf \"{}\"\n", spell[i % 4]));
    let spell = ["d.pddl", "./d.pddl", "y/../d.pddl"];
    text += &lines(N, |i| {
        format!("domain d{i} = pddl file \"{}\"\n", spell[i % 3])
    });
    let mut loader = Counting {
        inner: MemoryLoader::new()
            .with("arm.urdf", URDF)
            .with("d.pddl", PDDL),
        reads: 0,
    };
    let mut sources = SourceMap::new();
    let c = check(&mut sources, "input.ctask", text.as_bytes(), &mut loader);
    // Only warnings (each robot and domain is unused), past the diagnostic cap.
    assert!(
        errors(&c.diagnostics)
            .iter()
            .all(|e| e.starts_with("C0004")),
        "{:?}",
        errors(&c.diagnostics)
    );
    assert_eq!(loader.reads, 2, "one read per file, in any spelling");
    assert_eq!(c.model.robots.len(), N);
    assert!(c.model.robots.iter().all(|r| r.joints.len() == 1));
    assert_eq!(c.model.domains.len(), N);
    assert!(c.model.domains.iter().all(|d| d.lifted.actions.len() == 1));
    // The sources hold the input and each file once.
    assert_eq!(sources.files().count(), 3);
}

#[test]
fn file_references_past_the_budget_are_not_read() {
    let budget = ctask_check::ctask::REFERENCE_BUDGET;
    // A domain made large by a comment, so that a few references reach the budget.
    let big = format!(";{}\n{PDDL}", "x".repeat(budget / 4 - 1000));
    let text = lines(6, |i| format!("domain d{i} = pddl file \"big.pddl\"\n"));
    let mut loader = Counting {
        inner: MemoryLoader::new().with("big.pddl", big),
        reads: 0,
    };
    let c = run_with(&text, &mut loader);
    assert_eq!(loader.reads, 1);
    // Four references fit in the budget; the fifth is reported, once, and not read.
    let over: Vec<_> = c.diagnostics.iter().filter(|d| d.code == "C0906").collect();
    assert_eq!(over.len(), 1, "{:?}", errors(&c.diagnostics));
    assert_eq!(over[0].span.start as usize, text.find("d4").unwrap() + 15);
    let read: Vec<usize> = c
        .model
        .domains
        .iter()
        .map(|d| d.lifted.actions.len())
        .collect();
    assert_eq!(read, [1, 1, 1, 1, 0, 0]);
}

#[test]
fn a_urdf_chain_of_thousands_of_links() {
    let mut urdf =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"long\">\n<link name=\"l0\"/>\n");
    // Joints written last first: placing them from the root must not depend on the order.
    for i in 1..=N {
        urdf += &format!("<link name=\"l{i}\"/>\n");
    }
    for i in (1..=N).rev() {
        urdf += &format!(
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1
        );
    }
    urdf += "</robot>\n";
    let text = format!("robot r = urdf \"long.urdf\" {{ group all = [j1, j{N}] }}\n");
    let mut loader = MemoryLoader::new().with("long.urdf", urdf);
    let c = run_with(&text, &mut loader);
    assert_eq!(errors(&c.diagnostics), Vec::<String>::new());
    let r = &c.model.robots[0];
    assert_eq!(r.joints.len(), N);
    // Each joint hangs from the link the one before it moves.
    for (k, j) in r.joints.iter().enumerate() {
        assert_eq!(j.name, format!("j{}", k + 1));
        assert_eq!(j.parent.idx(), k);
        assert_eq!(j.child.idx(), k + 1);
    }
}

#[test]
fn thousands_of_entity_uses_over_a_large_world() {
    let mut text = world_of(N, false);
    // An entity of another world only.
    text += "world v { object elsewhere: box(0.1, 0.1, 0.1) at (0, 0, 0.05) }\n";
    text += "action f(x: object) = sequence { }\ntask t in w = sequence {\n";
    text += &lines(N, |i| format!("  f(o{})\n", N - 1 - i));
    text += "  f(elsewhere)\n}\n";
    let (_, d) = run(&text);
    assert_eq!(
        errors(&d),
        ["C0903 the world `w` has no entity `elsewhere`"],
        "only the missing entity is reported"
    );
}

#[test]
fn thousands_of_moves_over_a_robot_of_many_groups_and_configurations() {
    let mut text =
        String::from("robot r {\n  chain arm from base { joint j revolute axis z limit -1..1 }\n");
    text += &lines(N, |i| format!("  group g{i} = [j]\n"));
    text += &lines(N, |i| format!("  config c{i}: g{i} = [0]\n"));
    text += "}\nworld w { robot r at (0, 0) }\ntask t in w = sequence {\n";
    text += &lines(N, |i| format!("  move g{i} to c{i}\n"));
    // A configuration of another group, and a hand the robot lacks.
    text += "  move g0 to c1\n  hand h open\n}\n";
    let (_, d) = run(&text);
    let e = errors(&d);
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(e[0].starts_with("C0102") && e[0].contains("c1"), "{e:?}");
    assert!(e[1].contains("hand `h`"), "{e:?}");
}

#[test]
fn a_file_imported_in_several_spellings_is_read_once() {
    use ctask_check::ctask::{FsLoader, normal_path};
    use std::path::Path;
    assert_eq!(normal_path(Path::new("a/./b/../c")), Path::new("a/c"));
    assert_eq!(normal_path(Path::new("../a/..")), Path::new(".."));
    assert_eq!(normal_path(Path::new("/../a")), Path::new("/a"));
    assert_eq!(normal_path(Path::new("a/..")), Path::new("."));
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("ctask-spellings-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("lib.ctask"), "fact f()\n").unwrap();
    let text = "import \"lib.ctask\"\nimport \"./lib.ctask\"\nimport \"sub/../lib.ctask\"\n\
                import \"././sub/.././lib.ctask\"\nimport \"./root.ctask\"\n";
    std::fs::write(dir.join("root.ctask"), text).unwrap();
    let root = dir.join("root.ctask").display().to_string();
    let c = check(&mut SourceMap::new(), &root, text.as_bytes(), &mut FsLoader);
    std::fs::remove_dir_all(&dir).unwrap();
    // The root and the library, each once: no definition is reported twice.
    assert_eq!(c.modules.len(), 2);
    assert_eq!(errors(&c.diagnostics), Vec::<String>::new());
}

#[test]
fn a_plan_over_a_large_world_selects_by_name_sets_and_finds_each_object() {
    let mut text = String::from("world w {\n");
    // Mixed case: PDDL objects are the names in lower case.
    text += &lines(N, |i| {
        format!(
            "  object Obj{i}: box(0.1, 0.1, 0.1) at (0, 0, {i}.05) as c{}\n",
            i % 3
        )
    });
    text += "}\naction f(x: object) = sequence { }\n";
    text += "domain d = pddl { (define (domain d) (:types a b) (:predicates (p ?x))";
    text += " (:action go :parameters (?x - a) :precondition (p ?x) :effect (not (p ?x)))) }\n";
    // Type `a`: the even entities by name; type `b`: class c1 (odd ones of it not taken).
    let evens: Vec<String> = (0..N).step_by(2).map(|i| format!("Obj{i}")).collect();
    text += &format!(
        "bind d {{ type a = {{{}}} type b = c1 predicate p(x) = true action go(x) -> f(x) }}\n",
        evens.join(", ")
    );
    text += "task t in w = plan d goal (p obj0)\n";
    let (model, d) = run(&text);
    assert_eq!(errors(&d), Vec::<String>::new());
    let inst = &model.tasks[0].plans[0];
    let expected = (0..N).filter(|i| i % 2 == 0 || i % 3 == 1).count();
    assert_eq!(inst.task.objects.len(), expected);
    // Each object maps back to the entity of its name, in any case.
    for (o, e) in inst.task.objects.iter().zip(&inst.entities) {
        let e = e.expect("every object is an entity");
        let scene = model.worlds[0].scene().unwrap();
        assert_eq!(scene.entities[e.idx()].name.to_ascii_lowercase(), o.name);
    }
}

/// A domain whose types `t0 … t{n-1}` form one chain of subtypes (`t{i+1}` under `t{i}`),
/// with predicates `(p ?x - t0)` and `(q ?x - t0)`.
fn chain_domain(n: usize) -> String {
    let types: Vec<String> = (1..n).map(|i| format!("t{i} - t{}", i - 1)).collect();
    format!(
        "domain d = pddl {{ (define (domain d) (:requirements :typing) (:types {} t0) \
         (:predicates (p ?x - t0) (q ?x - t0))) }}\n",
        types.join(" ")
    )
}

#[test]
fn a_long_chain_of_subtypes_covers_its_leaf() {
    let mut text = String::from(
        "world w {\n  object g: box(0.1, 0.1, 0.1) at (0, 0, 1) as glass\n  \
         object c: box(0.1, 0.1, 0.1) at (1, 0, 1) as cup\n}\n",
    );
    text += "predicate is_glass(x: glass) = attached(x)\npredicate is_cup(x: cup) = attached(x)\n";
    text += &chain_domain(N);
    // Only the leaf is bound; `t0`, at the top of the chain, covers the glass through it.
    text += &format!(
        "bind d {{ type t{} = glass predicate p(x) = is_glass(x) predicate q(x) = is_cup(x) }}\n",
        N - 1
    );
    text += "task t in w = sequence { } goal d.p(g) and d.q(g) and d.p(c)\n";
    let (_, d) = run(&text);
    let e = errors(&d);
    // `q` passes a glass where a cup is wanted; `d.p(c)` passes a cup as a `t0`.
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(e[0].starts_with("C0404") && e[0].contains("`x`"), "{e:?}");
    assert!(e[1].contains("`c`") && e[1].contains("t0"), "{e:?}");
}

#[test]
fn a_long_chain_of_types_that_each_name_a_class_runs_out_of_budget() {
    // Types t0 … t{n-1} in one chain, each bound to a class of its own: each type covers
    // the classes of all those below it, n²/2 in all.
    let program = |n: usize, goal: &str| {
        let mut text = world_of(n, true);
        text += &chain_domain(n);
        text += "bind d {\n";
        text += &lines(n, |i| format!("  type t{i} = c{i}\n"));
        text += "  predicate p(x) = attached(x)\n  predicate q(x) = attached(x)\n}\n";
        text + &format!("task t in w = sequence {{ }} goal {goal}\n")
    };
    let (_, d) = run(&program(3000, "d.p(o0)"));
    let e = errors(&d);
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].starts_with("C0907"), "{e:?}");

    // A shorter chain fits, and its top covers every class.
    let (_, d) = run(&program(1000, "d.p(o0) and d.q(o999)"));
    assert_eq!(errors(&d), Vec::<String>::new());
}

#[test]
fn thousands_of_types_each_bound_to_a_class() {
    // A flat hierarchy: `object` covers every class, each type its own.
    let mut text = world_of(N, true);
    let types: Vec<String> = (0..N).map(|i| format!("t{i}")).collect();
    text += &format!(
        "domain d = pddl {{ (define (domain d) (:requirements :typing) (:types {}) \
         (:predicates (p ?x) (q ?x - t7) (r ?x - (either t1 t2)))) }}\n",
        types.join(" ")
    );
    text += "bind d {\n";
    text += &lines(N, |i| format!("  type t{i} = c{i}\n"));
    // `p`'s placeholder covers all classes, which every kind admits.
    let all: Vec<String> = (0..N).map(|i| format!("c{i}")).collect();
    text += &format!(
        "  predicate p(x) = all_of(x)\n  predicate q(x) = all_of(x)\n  predicate r(x) = one_two(x)\n}}\n\
         predicate all_of(x: {}) = attached(x)\npredicate one_two(x: c1 | c2) = attached(x)\n",
        all.join(" | ")
    );
    // Uses: o7 fits `q`, o2 fits `r`, o3 does not.
    text +=
        "task t in w = sequence { } goal d.p(o5) and d.q(o7) and d.r(o2) and d.r(o3) and d.q(o8)\n";
    let (_, d) = run(&text);
    let e = errors(&d);
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(e[0].contains("`o3`"), "{e:?}");
    assert!(e[1].contains("`o8`"), "{e:?}");
    // The messages list a dozen classes, not thousands.
    assert!(d.iter().all(|d| d.message.len() < 400), "{e:?}");

    // A placeholder covering every class passed where only some are taken.
    let text = text.replace("predicate p(x) = all_of(x)", "predicate p(x) = one_two(x)");
    let (_, d) = run(&text);
    let e = errors(&d);
    assert_eq!(e.len(), 3, "{e:?}");
    assert!(e[0].starts_with("C0404") && e[0].contains("`x`"), "{e:?}");
    assert!(e[0].len() < 400, "{e:?}");
}

#[test]
fn a_duplicate_among_thousands_of_placeholders_is_found() {
    let mut names: Vec<String> = (0..N).map(|i| format!("x{i}")).collect();
    names.push("x17".into());
    let text = format!(
        "domain d = pddl {{ (define (domain d) (:predicates (p ?x))) }}\n\
         bind d {{ type object = object predicate p({}) = true }}\n",
        names.join(", ")
    );
    let (_, d) = run(&text);
    let e = errors(&d);
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(
        e[0].contains(&format!("{} are written here", N + 1)),
        "{e:?}"
    );
    assert!(e[1].contains("`x17` is written twice"), "{e:?}");
}

#[test]
fn thousands_of_positional_sampler_arguments() {
    let args: Vec<String> = (0..N).map(|_| "g".to_string()).collect();
    let text = format!(
        "world w {{ object g: box(0.1, 0.1, 0.1) at (0, 0, 1) }}\n\
         action a() = poses arm from grasps({}, g)\n",
        args.join(", ")
    );
    let (_, d) = run(&text);
    let e = errors(&d);
    // The action names no robot's group, which is reported too.
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(e[0].starts_with("C0102"), "{e:?}");
    assert!(e[1].contains(&format!("but {} are given", N + 1)), "{e:?}");
}

#[test]
fn thousands_of_unknown_pddl_names_are_reported_up_to_the_cap_with_suggestions_first() {
    let preds: String = (0..N).map(|i| format!("(p{i} ?x) ")).collect();
    let uses: String = (0..N).map(|i| format!("(q{i} ?x) ")).collect();
    let text = format!(
        "domain d = pddl {{ (define (domain d) (:predicates {preds}) \
         (:action a :parameters (?x) :precondition (and {uses}) :effect (p0 ?x))) }}\n"
    );
    let (_, d) = run(&text);
    let unknown: Vec<_> = d.iter().filter(|d| d.code == "P0201").collect();
    assert_eq!(unknown.len(), 100, "{:?}", errors(&d));
    assert_eq!(unknown[0].hint.as_deref(), Some("did you mean `p0`?"));
    assert!(d.iter().any(|d| d.code == "C0004"));
}

#[test]
fn a_long_type_cycle_is_named_by_its_first_types() {
    // t0 - t1 - … - t99 - t0: one cycle of a hundred types, and a type of its own.
    let types: String = (0..100)
        .map(|i| format!("t{i} - t{} ", (i + 1) % 100))
        .collect();
    let text = format!(
        "domain d = pddl {{ (define (domain d) (:requirements :typing) (:types {types} u) \
         (:predicates (p ?x - u))) }}\n"
    );
    let (_, d) = run(&text);
    let cycles: Vec<_> = d.iter().filter(|d| d.code == "P0403").collect();
    assert_eq!(cycles.len(), 1, "{:?}", errors(&d));
    assert!(
        cycles[0].message.contains("(101 types)"),
        "{}",
        cycles[0].message
    );
    assert!(
        cycles[0]
            .message
            .starts_with("the type hierarchy has a cycle: t0 - t1 - t2")
    );
    assert!(cycles[0].message.len() < 300, "{}", cycles[0].message);
}

#[test]
fn a_type_with_thousands_of_parents_that_close_cycles() {
    // t0 - t1, t1 - t2, …, and t{n} - (either t0 … t{n-1}): every parent of t{n} closes a
    // cycle through the chain.
    let n = N;
    let chain: String = (0..n).map(|i| format!("t{i} - t{} ", i + 1)).collect();
    let all: String = (0..n).map(|i| format!("t{i} ")).collect();
    let text = format!(
        "domain d = pddl {{ (define (domain d) (:requirements :typing) \
         (:types {chain} t{n} - (either {all})) (:predicates (p ?x - t0))) }}\n"
    );
    let (_, d) = run(&text);
    let cycles = d.iter().filter(|d| d.code == "P0403").count();
    assert_eq!(cycles, 100, "reported up to the cap");
    assert!(d.iter().all(|d| d.message.len() < 400));
}

#[test]
fn thousands_of_parameters_and_quantified_variables_resolve_innermost_first() {
    let params: String = (0..N).map(|i| format!("?x{i} ")).collect();
    // `?x7` is shadowed by a quantified variable of type `b`: `(q ?x7)` there takes a `b`.
    let text = format!(
        "domain d = pddl {{ (define (domain d) (:requirements :typing :universal-preconditions) \
         (:types a b) (:predicates (p ?x - a) (q ?x - b)) \
         (:action go :parameters ({params}- a) \
          :precondition (and (p ?x{}) (forall (?x7 - b) (q ?x7)) (q ?x7) (p ?nope)) \
          :effect (p ?x0))) }}\n",
        N - 1
    );
    let (_, d) = run(&text);
    let e = errors(&d);
    // Outside the `forall`, `?x7` is the parameter again, an `a`; and `?nope` is unknown.
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(
        e[0].starts_with("P0402") || e[1].starts_with("P0402"),
        "{e:?}"
    );
    assert!(
        e.iter().any(|x| x.contains("unknown variable `?nope`")),
        "{e:?}"
    );
}

#[test]
fn configurations_of_a_group_of_thousands_of_joints() {
    let joints: String = (0..N)
        .map(|i| format!("joint j{i} revolute axis z limit -1..1 "))
        .collect();
    let mut values = vec!["0"; N];
    values[N - 1] = "2";
    let text = format!(
        "robot r {{ chain arm from base {{ {joints}}} group g = [arm] \
         config a: g = [0] config b: g = [{}] }}\n",
        values.join(", ")
    );
    let (_, d) = run(&text);
    let e = errors(&d);
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(
        e[0].contains(&format!("has {N} degrees of freedom, but 1 value is")),
        "{e:?}"
    );
    assert!(
        e[1].contains(&format!("outside the limits of `j{}`", N - 1)),
        "{e:?}"
    );
}

#[test]
fn an_automaton_with_thousands_of_unreachable_accepting_states_labels_a_few() {
    // States named only by `accept`, one per line: no transition reaches them.
    let accepts: String = (0..N).map(|i| format!("accept s{i}\n")).collect();
    let text =
        format!("world w {{ }}\ntask t in w = automaton {{ start z state z {{ }}\n{accepts}}}\n");
    let (_, d) = run(&text);
    let none: Vec<_> = d.iter().filter(|d| d.code == "C0503").collect();
    assert_eq!(none.len(), 1, "{:?}", errors(&d));
    assert_eq!(none[0].labels.len(), 8);
    assert_eq!(
        none[0].hint.as_deref(),
        Some(format!("{} more accepting states are unreachable too", N - 8).as_str())
    );
}

#[test]
fn plans_reached_through_one_long_chain_from_many_tasks() {
    // A chain of actions ending in a plan; tasks in two worlds call its head.
    let mut text = String::from(
        "world w { object o: box(0.1, 0.1, 0.1) at (0, 0, 1) }\n\
         world v { object o: box(0.1, 0.1, 0.1) at (0, 0, 1) }\n\
         domain d = pddl { (define (domain d) (:predicates (p ?x))) }\n\
         bind d { type object = object predicate p(x) = attached(x) }\n",
    );
    text += &lines(N, |i| format!("action a{i}() = a{}()\n", i + 1));
    text += &format!("action a{N}() = plan d goal (p o)\n");
    text += &lines(300, |i| {
        format!(
            "task t{i} in {} = a0()\n",
            if i % 2 == 0 { "w" } else { "v" }
        )
    });
    let (model, d) = run(&text);
    assert_eq!(errors(&d), Vec::<String>::new());
    assert!(model.tasks.iter().all(|t| t.plans.len() == 1));
}

#[test]
fn the_plan_budget_counts_the_text_of_long_preconditions() {
    // One action whose precondition is 10 000 atoms (about 7 800 units of the budget per
    // instance): 80 tasks planning with it would lower 800 000 atoms.
    let atoms: String = (0..10_000).map(|i| format!("(p o{:05}) ", i % 7)).collect();
    let mut text = format!(
        "world w {{ object o00000: box(0.1, 0.1, 0.1) at (0, 0, 1) }}\n\
         domain d = pddl {{ (define (domain d) (:constants o00000 o00001 o00002 o00003 o00004 o00005 o00006) \
         (:predicates (p ?x)) (:action go :parameters () :precondition (and {atoms}) :effect (p o00000))) }}\n\
         bind d {{ type object = object predicate p(x) = attached(x) action go() -> sequence {{ }} }}\n"
    );
    text += &lines(80, |i| format!("task t{i} in w = plan d goal (p o00000)\n"));
    let (model, d) = run(&text);
    let over: Vec<_> = d.iter().filter(|d| d.code == "C0905").collect();
    assert_eq!(over.len(), 1, "{:?}", errors(&d));
    let planned = model.tasks.iter().filter(|t| !t.plans.is_empty()).count();
    assert!((50..80).contains(&planned), "{planned} tasks planned");
}

#[test]
fn many_worlds_over_one_long_chain_of_actions_check_what_the_chain_needs() {
    // A chain of wrappers whose last action uses the entity `o`; every world but one has it.
    let mut text = lines(N, |i| format!("action a{i}() = a{}()\n", i + 1));
    text += &format!("action a{N}() = g(o)\naction g(x: object) = sequence {{ }}\n");
    text += &lines(300, |i| {
        let o = if i == 7 { "p" } else { "o" };
        format!(
            "world w{i} {{ object {o}: box(0.1, 0.1, 0.1) at (0, 0, 1) }}\ntask t{i} in w{i} = a0()\n"
        )
    });
    let (_, d) = run(&text);
    let e = errors(&d);
    assert_eq!(
        e,
        vec!["C0903 the world `w7` has no entity `o`".to_string()]
    );
}

#[test]
fn many_worlds_over_a_chain_whose_every_action_needs_a_hand() {
    let robot = |name: &str, hand: &str| {
        format!(
            "robot {name} {{ chain arm from base {{ joint j revolute axis z limit -1..1 }} \
             hand {hand} on arm {{ open 0.08 closed 0 tcp (0, 0, 0.1) }} }}\n"
        )
    };
    let mut text = robot("r1", "gripper") + &robot("r2", "claw");
    text += &lines(50, |i| {
        format!(
            "action a{i}() = sequence {{ hand gripper open a{}() }}\n",
            i + 1
        )
    });
    text += "action a50() = sequence { }\n";
    text += &lines(300, |i| {
        let r = if i == 7 { "r2" } else { "r1" };
        format!("world w{i} {{ robot {r} at (0, 0) }}\ntask t{i} in w{i} = a0()\n")
    });
    let (_, d) = run(&text);
    let e = errors(&d);
    // Each use of the hand, in the one world whose robot lacks it.
    assert_eq!(e.len(), 50, "{e:?}");
    assert!(
        e.iter()
            .all(|x| x == "C0903 the robot `r2` of world `w7` has no hand `gripper`"),
        "{e:?}"
    );
}

#[test]
fn messages_naming_very_long_names_are_cut_short() {
    // Twelve classes of 5 000-character names, and a call passing a surface where only
    // they are taken: the message would list all twelve.
    let names: Vec<String> = (0..12)
        .map(|i| format!("c{i}{}", "x".repeat(5000)))
        .collect();
    let mut text = String::from("world w {\n  surface table: box(1, 1, 0.1) at (0, 0, 0.5)\n");
    for (i, n) in names.iter().enumerate() {
        text += &format!("  object o{i}: box(0.1, 0.1, 0.1) at ({i}, 0, 1) as {n}\n");
    }
    text += "}\n";
    text += &format!("action f(x: {}) = sequence {{ }}\n", names.join(" | "));
    text += "task t in w = f(table)\n";
    let (_, d) = run(&text);
    let e: Vec<_> = d.iter().filter(|d| d.code == "C0302").collect();
    assert_eq!(e.len(), 1, "{:?}", errors(&d));
    assert!(
        e[0].message.len() <= ctask_syntax::MAX_MESSAGE + 3,
        "{}",
        e[0].message.len()
    );
    assert!(e[0].message.ends_with('…'));
    assert!(
        e[0].message.starts_with("`table` is a surface"),
        "{}",
        &e[0].message[..80]
    );
}

#[test]
fn urdf_text_past_its_budget_is_not_read() {
    let budget = ctask_check::ctask::URDF_BUDGET;
    let big = URDF.replace(
        "<robot name=\"mini\">",
        &format!("<robot name=\"mini\"><!--{}-->", "x".repeat(budget)),
    );
    let text =
        "robot a = urdf \"big.urdf\"\nrobot b = urdf \"big.urdf\"\nrobot c = urdf \"arm.urdf\"\n";
    let mut loader = Counting {
        inner: MemoryLoader::new()
            .with("big.urdf", big)
            .with("arm.urdf", URDF),
        reads: 0,
    };
    let c = run_with(text, &mut loader);
    let over: Vec<_> = c.diagnostics.iter().filter(|d| d.code == "C0906").collect();
    assert_eq!(over.len(), 2, "{:?}", errors(&c.diagnostics));
    assert!(over[0].message.contains("URDF"), "{}", over[0].message);
    // The small file is still read into a robot.
    assert_eq!(c.model.robots[2].joints.len(), 1);
    assert!(c.model.robots[0].joints.is_empty());
}

#[test]
fn named_files_that_are_not_regular_files_are_refused_before_they_are_read() {
    use ctask_check::ctask::FsLoader;
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("ctask-devices-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A FIFO with no writer: opening it would wait for ever.
    let fifo = dir.join("pipe.ctask");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    let text = "import \"pipe.ctask\"\nrobot r = urdf \"/dev/zero\" { }\n\
                domain d = pddl file \"/dev/zero\"\n";
    let root = dir.join("root.ctask").display().to_string();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let c = check(&mut SourceMap::new(), &root, text.as_bytes(), &mut FsLoader);
        let _ = tx.send(c.diagnostics);
    });
    let diags = rx
        .recv_timeout(std::time::Duration::from_secs(60))
        .expect("the check ends instead of waiting on the FIFO or reading /dev/zero");
    std::fs::remove_dir_all(&dir).unwrap();
    let refused: Vec<&str> = diags
        .iter()
        .filter(|d| d.code == "C0901" && d.message.contains("not a regular file"))
        .map(|d| d.message.as_str())
        .collect();
    let expected = if made { 3 } else { 2 };
    if !made {
        ctask_testenv::skip(
            "named_files_that_are_not_regular_files_are_refused_before_they_are_read",
            "mkfifo is not available: only the two /dev/zero references are tested",
        );
    }
    assert_eq!(refused.len(), expected, "{diags:?}");
}

#[test]
fn imported_text_past_its_budget_is_not_read() {
    let budget = ctask_check::ctask::IMPORT_BUDGET;
    // Two libraries of comments that fit one at a time but not together, then a small one.
    let big = format!("// {}\nfact f()\n", "x".repeat(budget / 2 + 10));
    let text = "import \"a.ctask\"\nimport \"b.ctask\"\nimport \"c.ctask\"\n";
    let mut loader = MemoryLoader::new()
        .with("a.ctask", big.clone())
        .with("b.ctask", big)
        .with("c.ctask", "fact g()\n");
    let c = run_with(text, &mut loader);
    let over: Vec<_> = c.diagnostics.iter().filter(|d| d.code == "C0906").collect();
    assert_eq!(over.len(), 2, "{:?}", errors(&c.diagnostics));
    assert!(
        over[0].message.contains("imported text"),
        "{}",
        over[0].message
    );
    // The root and the first library are read; what comes after the budget is not.
    assert_eq!(c.modules.len(), 2);
}
