//! Fig. 4b, arbitrary start: from random leg positions, and from the hard case of
//! contralateral neighbours at the same x, normal coordination returns after a few steps.

use carausius_sim::{StartPosture, metrics};
use carausius_tests::*;

/// The check: after five steps of every leg, ipsilateral neighbours never swing together and
/// every leg's phase is within 0.1 of the default run's pattern or of its mirror image.
fn recovers(speed: f64, start: StartPosture, seed: u64, normal: &[f64; 6]) -> Result<(), String> {
    let mut s = walk(speed, 40.0 * 16.0 / speed.max(16.0) + 4.0);
    s.start = start;
    s.seed = seed;
    let trace = record(&s);
    let settled = after_steps(&trace, 5).ok_or("fewer than five steps")?;
    let swings = metrics::swings(&trace);
    let overlaps = metrics::ipsilateral_overlaps(&swings, settled);
    if overlaps > 0 {
        return Err(format!(
            "{overlaps} ipsilateral overlaps after {settled:.2} s"
        ));
    }
    let direct = worst_cycle_distance(&trace, settled, normal);
    let mirror = worst_cycle_distance(&trace, settled, &mirrored(normal));
    if direct.min(mirror) > 0.1 {
        return Err(format!(
            "phase error {:.3} (mirror {:.3}) after {settled:.2} s",
            direct, mirror
        ));
    }
    Ok(())
}

fn check(speed: f64) {
    let normal = signature(&record(&walk(speed, 40.0)), 15.0);
    let mut failures = Vec::new();
    for seed in 0..50 {
        if let Err(e) = recovers(speed, StartPosture::Random, seed, &normal) {
            failures.push(format!("random start, seed {seed}: {e}"));
        }
    }
    for seed in 0..5 {
        if let Err(e) = recovers(speed, StartPosture::ContralateralEqual, seed, &normal) {
            failures.push(format!("contralateral-equal start, seed {seed}: {e}"));
        }
    }
    assert!(
        failures.is_empty(),
        "{speed} mm/s:\n{}",
        failures.join("\n")
    );
}

#[test]
fn random_and_contralateral_equal_starts_recover_at_20_mm_per_s() {
    check(20.0);
}

#[test]
fn random_and_contralateral_equal_starts_recover_at_80_mm_per_s() {
    check(80.0);
}
