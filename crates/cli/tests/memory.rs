//! A run's memory does not grow with its length: `carausius run` streams the CSV and measures
//! the gait as it goes. Its own test binary, so that the peak resident size of this process's
//! children (getrusage) is that of the runs below and no other test's.

#![cfg(unix)]

use std::process::Command;

use nix::sys::resource::{UsageWho, getrusage};

/// Peak resident size of every child waited for so far, KB.
fn children_peak_kb() -> i64 {
    getrusage(UsageWho::RUSAGE_CHILDREN)
        .expect("getrusage")
        .max_rss()
}

/// Runs the binary to its end and returns the children's peak resident size after it.
fn run(args: &[&str]) -> i64 {
    let out = Command::new(env!("CARGO_BIN_EXE_carausius"))
        .args(args)
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    children_peak_kb()
}

#[test]
fn an_hour_walked_takes_no_more_memory_than_ten_minutes() {
    // The shorter run first: after it the peak is its own, after the longer one the larger of
    // the two, so a longer run that needed more memory shows.
    for csv in [None, Some("/dev/null")] {
        let peak = |duration: &str| {
            let mut args = vec!["run", "--duration", duration, "--summary"];
            if let Some(path) = csv {
                args.extend(["--csv", path, "--sample", "0.01"]);
            }
            run(&args)
        };
        let (short, long) = (peak("600"), peak("3600"));
        eprintln!("peak resident size, CSV {csv:?}: 600 s {short} KB, 3600 s {long} KB");
        assert!(
            long as f64 <= 1.1 * short as f64,
            "CSV {csv:?}: 3600 s needed {long} KB, 600 s {short} KB (more than 10 % more)"
        );
        assert!(long < 32 * 1024, "CSV {csv:?}: 3600 s needed {long} KB");
    }
}
