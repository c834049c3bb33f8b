//! Fig. 4b, arbitrary start: from random leg positions, and from the hard case of
//! contralateral neighbours at the same x, normal coordination returns after a few steps, at
//! every 5 mm/s of the speed range.
//!
//! Seeds: the random starts use seeds 0–49 and the contralateral-equal starts 0–9 at each
//! speed; the gains were tuned on other seeds (see `Coordination`'s documentation).

use carausius_sim::scenario::SPEED_RANGE;
use carausius_sim::{StartPosture, Trace, metrics};
use carausius_tests::*;

/// Random starts per speed (two speeds per 10 mm/s band: 100 per band).
const RANDOM_STARTS: u64 = 50;
/// Contralateral-equal starts per speed.
const EQUAL_STARTS: u64 = 10;

/// The check: once every leg has made five steps, and over the three step periods after that,
/// ipsilateral neighbours never swing together and every leg's phase in every cycle is within
/// 0.1 of the default run's pattern or of its mirror image.
fn recovers(trace: &Trace, normal: &[f64; 6]) -> Result<(), String> {
    let settled = after_steps(trace, 5).ok_or("fewer than five steps")?;
    let lifts = metrics::lift_offs(trace);
    let reference = &lifts[metrics::REFERENCE_LEG.index()];
    let first = reference
        .iter()
        .position(|&t| t >= settled)
        .ok_or("no cycle")?;
    let end = *reference
        .get(first + 3)
        .ok_or("fewer than three cycles after five steps")?;
    let swings = metrics::swings(trace);
    let overlaps = metrics::ipsilateral_overlaps(&swings, settled)
        - metrics::ipsilateral_overlaps(&swings, end);
    if overlaps > 0 {
        return Err(format!(
            "{overlaps} ipsilateral overlaps after {settled:.2} s"
        ));
    }
    let cycles: Vec<_> = metrics::phases_per_cycle(trace, settled)
        .into_iter()
        .filter(|(t0, _)| *t0 < end)
        .collect();
    let worst = |sig: &[f64; 6]| {
        cycles
            .iter()
            .flat_map(|(_, row)| {
                row.iter()
                    .zip(sig)
                    .filter_map(|(p, s)| p.map(|p| metrics::phase_distance(p, *s)))
            })
            .fold(0.0, f64::max)
    };
    let (direct, mirror) = (worst(normal), worst(&mirrored(normal)));
    if direct.min(mirror) > 0.1 {
        return Err(format!(
            "phase error {direct:.3} (mirror {mirror:.3}) after {settled:.2} s"
        ));
    }
    Ok(())
}

/// Failures at one speed, as messages.
fn failures(speed: f64) -> Vec<String> {
    let normal = signature(&record(&walk(speed, 40.0)), 15.0);
    let mut out = Vec::new();
    let starts = (0..RANDOM_STARTS)
        .map(|seed| (StartPosture::Random, seed))
        .chain((0..EQUAL_STARTS).map(|seed| (StartPosture::ContralateralEqual, seed)));
    for (start, seed) in starts {
        // Long enough for five steps of the slowest start and three periods after.
        let mut s = walk(speed, 40.0 * 16.0 / speed.max(16.0) + 4.0);
        s.start = start.clone();
        s.seed = seed;
        if let Err(e) = recovers(&record(&s), &normal) {
            out.push(format!("{speed} mm/s, {start:?} start, seed {seed}: {e}"));
        }
    }
    out
}

fn speeds() -> impl Iterator<Item = f64> {
    (2..)
        .map(|k| 5.0 * k as f64)
        .take_while(|v| *v <= SPEED_RANGE.1)
}

#[test]
fn random_and_contralateral_equal_starts_recover_at_every_5_mm_per_s() {
    let mut all = Vec::new();
    for v in speeds() {
        let f = failures(v);
        eprintln!(
            "{v:5} mm/s: {} of {} starts recover",
            RANDOM_STARTS + EQUAL_STARTS - f.len() as u64,
            RANDOM_STARTS + EQUAL_STARTS
        );
        all.extend(f);
    }
    assert!(all.is_empty(), "{}", all.join("\n"));
}
