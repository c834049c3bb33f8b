//! What the CLI's test binaries share: running the binary, and the peak memory of its runs.
#![allow(dead_code)]

use std::process::{Command, Output};

/// The `carausius` binary run with `args`, to its end.
pub fn carausius(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_carausius"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The binary run with `args`, which must succeed.
pub fn succeeds(args: &[&str]) {
    let out = carausius(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Peak resident size of every child waited for so far, KB.
#[cfg(unix)]
pub fn children_peak_kb() -> i64 {
    use nix::sys::resource::{UsageWho, getrusage};
    getrusage(UsageWho::RUSAGE_CHILDREN)
        .expect("getrusage")
        .max_rss()
}
