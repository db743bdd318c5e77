//! A cancellable check (as the editor server runs it) gives up once asked, and otherwise
//! gives exactly what `check` gives.

use std::sync::atomic::{AtomicUsize, Ordering};

use ctask_check::ctask::{MemoryLoader, check, check_cancellable};
use ctask_syntax::SourceMap;

fn example(name: &str) -> Vec<u8> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    std::fs::read(path).expect("the example")
}

/// A large program: the example's items many times over, with errors (duplicates) too.
fn large() -> Vec<u8> {
    let one = example("table_clearing.ctask");
    let mut text = Vec::new();
    for _ in 0..40 {
        text.extend_from_slice(&one);
        text.push(b'\n');
    }
    text
}

#[test]
fn a_check_never_cancelled_gives_what_check_gives() {
    for bytes in [example("blocks_rearrange.ctask"), large()] {
        let mut a = SourceMap::new();
        let plain = check(&mut a, "x.ctask", &bytes, &mut MemoryLoader::new());
        let mut b = SourceMap::new();
        let polls = AtomicUsize::new(0);
        let never = || {
            polls.fetch_add(1, Ordering::Relaxed);
            false
        };
        let c = check_cancellable(&mut b, "x.ctask", &bytes, &mut MemoryLoader::new(), &never)
            .expect("not cancelled");
        assert_eq!(plain.diagnostics, c.diagnostics);
        assert_eq!(plain.model, c.model);
        assert!(polls.load(Ordering::Relaxed) > 0, "the check asks");
    }
}

#[test]
fn a_cancelled_check_gives_up() {
    let bytes = large();
    // How often a whole check asks.
    let polls = AtomicUsize::new(0);
    let count = || {
        polls.fetch_add(1, Ordering::Relaxed);
        false
    };
    let mut s = SourceMap::new();
    check_cancellable(&mut s, "x.ctask", &bytes, &mut MemoryLoader::new(), &count)
        .expect("not cancelled");
    let total = polls.load(Ordering::Relaxed);
    assert!(total >= 3, "{total}");
    // At once, halfway (in the parse or the checker), and at the last question.
    for after in [0, total / 2, total - 1] {
        let polls = AtomicUsize::new(0);
        let cancel = || polls.fetch_add(1, Ordering::Relaxed) >= after;
        let mut s = SourceMap::new();
        let r = check_cancellable(&mut s, "x.ctask", &bytes, &mut MemoryLoader::new(), &cancel);
        assert!(r.is_none(), "cancelled after {after} polls");
    }
}
