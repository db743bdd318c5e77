//! Under an address-space limit (`ulimit -v`, a cluster job's memory cap) every search
//! stops with memory exhausted when one of its structures cannot grow, instead of
//! aborting the process. This test binary holds only this test, because the limit it sets
//! applies to the whole process.

mod common;

use common::*;
use ctask_strips::*;

/// n switches that can be turned on and off, and a goal that asks for one switch both on
/// and off: reachable in the relaxation, so no heuristic prunes it, and never true, so
/// every search enumerates the 2^n states until a budget stops it.
fn switches(n: usize) -> LiftedTask {
    let mut b = B::new();
    let obj = OBJECT_TYPE;
    let on = b.pred("on", &[obj]);
    let off = b.pred("off", &[obj]);
    b.action(
        "set",
        &[obj],
        1,
        at(off, &[v(0)]),
        Effect::And(vec![add(on, &[v(0)]), del(off, &[v(0)])]),
    );
    b.action(
        "clear",
        &[obj],
        1,
        at(on, &[v(0)]),
        Effect::And(vec![add(off, &[v(0)]), del(on, &[v(0)])]),
    );
    let ids: Vec<ObjectId> = (0..n).map(|i| b.obj(&format!("s{i}"), obj)).collect();
    for &s in &ids {
        b.init(off, &[s]);
    }
    b.t.goal = Formula::And(vec![at(on, &[o(ids[0])]), at(off, &[o(ids[0])])]);
    b.t
}

/// The process's address space now, in KiB (Linux `/proc`).
fn address_space_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmSize:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Set in the child process that runs the searches under the limit.
const CHILD: &str = "CTASK_STRIPS_UNDER_LIMIT";

#[test]
fn searches_under_an_address_space_limit_stop_with_memory_exhausted() {
    if std::env::var_os(CHILD).is_some() {
        run_searches();
        return;
    }
    let Some(now) = address_space_kib() else {
        println!("skipped: no /proc/self/status on this system");
        return;
    };
    // The same test binary again, in a shell that limits its address space to 256 MiB
    // more than this process holds: far below the searches' own bound, so only a failed
    // allocation can stop them. A process that aborts fails here.
    let exe = std::env::current_exe().expect("the test binary's path");
    let limit = now + (256 << 10);
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {limit} && exec \"$0\" --exact --test-threads=1 --nocapture \
             searches_under_an_address_space_limit_stop_with_memory_exhausted"
        ))
        .arg(&exe)
        .env(CHILD, "1")
        .output()
        .expect("sh runs");
    assert!(
        out.status.success(),
        "the searches under the limit failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(stdout.matches("stopped: memory").count(), 4, "{stdout}");
}

fn run_searches() {
    let t = switches(40);
    let (g, _) = ground(&t, &GroundConfig::default()).expect("grounding succeeds");
    for (search, heuristic) in [
        (SearchKind::EagerGbfs, HeuristicKind::Blind),
        (SearchKind::LazyGbfs, HeuristicKind::Blind),
        (SearchKind::LazyGbfs, HeuristicKind::Landmarks),
        (SearchKind::AStar, HeuristicKind::Blind),
    ] {
        let config = PlannerConfig {
            search,
            heuristic,
            costs: None,
        };
        let (outcome, stats) = plan(&g, &g.init, &g.goal, config, &Budget::seconds(600.0));
        assert_eq!(
            outcome,
            Outcome::Exhausted(Exhausted::Memory),
            "{config:?} after {} states",
            stats.registered
        );
        println!(
            "{config:?} stopped: memory after {} states",
            stats.registered
        );
    }
}
