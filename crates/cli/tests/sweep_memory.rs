//! A sweep's memory does not grow with its length: its rows are written as the runs finish
//! (holding back only those that finish early), and without a figure asked for, no run's
//! measures are kept. Its own test binary, so that the peak resident size of this process's
//! children (getrusage) is that of the sweeps below and no other test's.
//!
//! Peak resident size varies from one process to the next (see `memory.rs`), so the short sweep
//! goes several times and its peak is the largest of them.

#![cfg(unix)]

mod support;
use support::children_peak_kb;

/// Short sweeps: the largest peak of five is near the top of the noise.
const SHORT_REPEATS: usize = 5;

/// A sweep of `speeds` speeds × 10 seeds, 8 s walked each (measured from 3 s), on two
/// threads, rows to nowhere.
fn sweep(speeds: usize) {
    let range = format!("10:100:{speeds}");
    let args = [
        "sweep",
        "--speeds",
        &range,
        "--vary",
        "seed:0:10",
        "--duration",
        "8",
        "--settle",
        "3",
        "--jobs",
        "2",
        "--out",
        "/dev/null",
    ];
    support::succeeds(&args);
}

#[test]
fn a_thousand_runs_take_no_more_memory_than_a_hundred() {
    for _ in 0..SHORT_REPEATS {
        sweep(10);
    }
    let short = children_peak_kb();
    sweep(100);
    let long = children_peak_kb();
    eprintln!("peak resident size: sweeps of 100 runs {short} KB, of 1,000 runs {long} KB");
    assert!(
        long as f64 <= 1.1 * short as f64,
        "1,000 runs needed {long} KB, 100 runs {short} KB (more than 10 % more)"
    );
}
