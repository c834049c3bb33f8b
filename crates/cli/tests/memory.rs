//! A run's memory does not grow with its length: `carausius run` streams the CSV and measures
//! the gait as it goes. Its own test binary, so that the peak resident size of this process's
//! children (getrusage) is that of the runs below and no other test's.
//!
//! A process's peak resident size varies from one run to the next by up to a tenth of what this
//! one needs (3.5–3.9 MB for the same run on the machine that wrote this: the pages of the binary
//! and its libraries that happen to be mapped), as much as the test's bound. So the short runs go
//! several times, and their peak is the largest of them, at the top of that noise: a long run
//! that needs no more memory cannot pass it by more than the noise's last few percent.

#![cfg(unix)]

mod support;
use support::children_peak_kb;

/// Short runs of each kind: the largest peak of ten is near the top of the noise.
const SHORT_REPEATS: usize = 5;

/// Runs the binary for `duration` s, with or without the CSV, to its end.
fn run(duration: &str, csv: bool) {
    let mut args = vec!["run", "--duration", duration, "--summary"];
    if csv {
        args.extend(["--csv", "/dev/null", "--sample", "0.01"]);
    }
    support::succeeds(&args);
}

#[test]
fn an_hour_walked_takes_no_more_memory_than_ten_minutes() {
    // The short runs first: after them the peak is theirs; after each long run it is the larger
    // of theirs and its own, so a long run that needed more memory shows.
    for _ in 0..SHORT_REPEATS {
        run("600", false);
        run("600", true);
    }
    let short = children_peak_kb();
    for csv in [false, true] {
        run("3600", csv);
        let long = children_peak_kb();
        eprintln!("peak resident size: 600 s runs {short} KB, 3600 s (CSV {csv}) {long} KB");
        assert!(
            long as f64 <= 1.1 * short as f64,
            "CSV {csv}: 3600 s needed {long} KB, 600 s {short} KB (more than 10 % more)"
        );
        assert!(long < 32 * 1024, "CSV {csv}: 3600 s needed {long} KB");
    }
}
