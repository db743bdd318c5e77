//! Feeds arbitrary bytes through the whole PDDL front end; the body, in
//! `checks/pddl_parse.rs`, says how.

#![no_main]

#[path = "../checks/pddl_parse.rs"]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| checks::run_target(data));
