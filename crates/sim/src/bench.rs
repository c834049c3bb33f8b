//! The walk that the time-step benchmarks time, one home for every place that measures it: the
//! divan and wasm-bindgen-test benches (`benches/step.rs`), `carausius bench-step` natively and
//! `carausius_bench_step` in the page (the e2e figures test prints the two side by side).
//!
//! The clock is the caller's (`Instant` natively, `performance.now()` in the browser): this
//! crate does no I/O.

use crate::{Scenario, Simulation, Terrain};

/// Walking speed of the benchmarked walk, mm/s (the default scenario's middle speed).
pub const SPEED: f64 = 40.0;
/// Steps walked before timing, so that the step timed is a typical one of a settled walk (5 s).
pub const SETTLE_STEPS: u32 = 5000;
/// Rounds timed, one after another on the same walk; the figure is their fastest and median.
pub const ROUNDS: usize = 9;
/// Steps per round (20 s walked; 9 rounds take about 0.1–0.3 s on the machines measured).
pub const STEPS: u32 = 20_000;

/// A simulation walking at `speed` mm/s on `terrain`, settled for [`SETTLE_STEPS`].
pub fn walking(speed: f64, terrain: Terrain) -> Option<Simulation> {
    let s = Scenario {
        speed,
        duration: 3600.0,
        terrain,
        ..Scenario::default()
    };
    let mut sim = Simulation::new(&s).ok()?;
    for _ in 0..SETTLE_STEPS {
        sim.step();
    }
    Some(sim)
}

/// Nanoseconds per step of each round, and their fastest and median.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StepTimes {
    pub fastest_ns: f64,
    pub median_ns: f64,
    pub rounds_ns: Vec<f64>,
}

/// Times [`ROUNDS`] rounds of [`STEPS`] steps of the walk at [`SPEED`] on flat ground, with the
/// clock `now_ms` (milliseconds).
pub fn time_steps(mut now_ms: impl FnMut() -> f64) -> Option<StepTimes> {
    let mut sim = walking(SPEED, Terrain::Flat)?;
    let mut rounds_ns = Vec::with_capacity(ROUNDS);
    for _ in 0..ROUNDS {
        let t0 = now_ms();
        for _ in 0..STEPS {
            sim.step();
        }
        rounds_ns.push((now_ms() - t0) * 1e6 / f64::from(STEPS));
    }
    let mut sorted = rounds_ns.clone();
    crate::order::sort_by(&mut sorted, |a, b| a.total_cmp(b));
    Some(StepTimes {
        fastest_ns: sorted[0],
        median_ns: sorted[ROUNDS / 2],
        rounds_ns,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounds_are_timed_by_the_clock_given() {
        // Reading n of this clock is n² ms, so round r (readings 2r and 2r + 1) takes 4r + 1 ms.
        let mut n = 0.0_f64;
        let times = time_steps(|| {
            n += 1.0;
            (n - 1.0) * (n - 1.0)
        })
        .unwrap();
        let ns = |ms: f64| ms * 1e6 / f64::from(STEPS);
        let expected: Vec<f64> = (0..ROUNDS).map(|r| ns(4.0 * r as f64 + 1.0)).collect();
        assert_eq!(times.rounds_ns, expected);
        assert_eq!(times.fastest_ns, ns(1.0));
        assert_eq!(times.median_ns, ns(17.0));
    }
}
