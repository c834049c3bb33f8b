//! Helpers for the scenario tests: runs, gait signatures, and checks against the surface.

use carausius_sim::metrics::{self, phase_distance};
use carausius_sim::{EventKind, GaitMetrics, LegId, Scenario, Trace};

/// Trace sample interval of the tests, s.
pub const SAMPLE: f64 = 0.005;

/// Every 10 mm/s of the speed range the page offers (`controls::SPEED`, 0 is standing).
pub const EVERY_10_MM_S: [f64; 10] = [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0];

/// A default straight walk at `speed` for `duration` s.
pub fn walk(speed: f64, duration: f64) -> Scenario {
    Scenario {
        speed,
        duration,
        ..Scenario::default()
    }
}

pub fn record(s: &Scenario) -> Trace {
    Trace::record(s, SAMPLE).expect("valid scenario")
}

pub fn metrics(s: &Scenario, from: f64) -> GaitMetrics {
    GaitMetrics::compute(&record(s), from)
}

/// Mean phase of each leg relative to L1 over the cycles starting at or after `from`.
pub fn signature(trace: &Trace, from: f64) -> [f64; 6] {
    let cycles = metrics::phases_per_cycle(trace, from);
    LegId::ALL.map(|leg| {
        metrics::circular_mean(cycles.iter().filter_map(|(_, row)| row[leg.index()]))
            .unwrap_or(f64::NAN)
    })
}

/// The same pattern with left and right exchanged, re-referenced to L1.
pub fn mirrored(sig: &[f64; 6]) -> [f64; 6] {
    let r1 = sig[LegId::R1.index()];
    LegId::ALL.map(|leg| (sig[leg.contralateral().index()] - r1).rem_euclid(1.0))
}

/// Largest phase difference between two signatures.
pub fn distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| phase_distance(*x, *y))
        .fold(0.0, f64::max)
}

/// Time by which every leg has completed `n` steps (lift-offs).
pub fn after_steps(trace: &Trace, n: usize) -> Option<f64> {
    let lifts = metrics::lift_offs(trace);
    lifts
        .iter()
        .map(|l| l.get(n.saturating_sub(1)).copied())
        .try_fold(0.0f64, |acc, t| t.map(|t| acc.max(t)))
}

/// Every per-cycle phase row starting at or after `from`, as the largest distance from `sig`
/// over legs that lifted in that cycle.
pub fn worst_cycle_distance(trace: &Trace, from: f64, sig: &[f64; 6]) -> f64 {
    metrics::phases_per_cycle(trace, from)
        .iter()
        .flat_map(|(_, row)| {
            row.iter()
                .zip(sig)
                .filter_map(|(p, s)| p.map(|p| phase_distance(p, *s)))
        })
        .fold(0.0, f64::max)
}

/// Touchdowns of one leg as (time, world position).
pub fn touchdowns(trace: &Trace, leg: LegId) -> Vec<(f64, [f64; 3])> {
    trace
        .events_of(leg, EventKind::TouchDown)
        .map(|e| (e.t, e.world.to_array()))
        .collect()
}
