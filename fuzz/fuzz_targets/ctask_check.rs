//! Feeds arbitrary bytes through the whole `.ctask` front end; the body, in
//! `checks/ctask_check.rs`, says how.

#![no_main]

#[path = "../checks/ctask_check.rs"]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| checks::run_target(data));
