//! One point of a speed sweep (as Graham 1972 measured the stick insect): an experiment run at
//! one constant walking speed and measured after it has settled. The CLI's `sweep` runs many in
//! parallel, the page a few steps per frame; both run this one.

use crate::metrics::GaitMetrics;
use crate::scenario::{Change, Scenario};
use crate::simulation::StartError;
use crate::trace::Recorder;

/// Time between the samples a sweep point measures, s.
pub const SAMPLE: f64 = 0.05;
/// A sweep's speeds unless asked for others: `SPEEDS.0` to `SPEEDS.1` mm/s, `SPEEDS.2` of
/// them evenly spaced (the CLI's `--speeds` default and the page's sweep).
pub const SPEEDS: (f64, f64, usize) = (10.0, 100.0, 10);
/// Where a sweep point's measuring window starts unless asked otherwise, s.
pub const SETTLE: f64 = 5.0;
/// How long each run of the page's sweep walks, s.
pub const PAGE_RUN: f64 = 20.0;

/// The speeds `(from, to, count)`, evenly spaced (one value: `from`).
pub fn speeds((from, to, count): (f64, f64, usize)) -> Vec<f64> {
    let span = count.saturating_sub(1).max(1) as f64;
    (0..count)
        .map(|k| from + (to - from) * k as f64 / span)
        .collect()
}

/// The experiment `base` at a constant `speed`: its speed schedule and the speed changes of its
/// timeline are dropped (its other interventions stay).
pub fn at_speed(base: &Scenario, speed: f64) -> Scenario {
    let mut s = base.clone();
    s.speed = speed;
    s.speed_schedule.clear();
    s.timeline
        .retain(|e| !matches!(e.change, Change::Speed { .. }));
    s
}

/// A sweep point being run, a few steps at a time.
#[derive(Clone, Debug)]
pub struct SweepRun {
    recorder: Recorder,
    settle: f64,
}

impl SweepRun {
    /// Starts `base` at `speed` (see [`at_speed`]), to be measured from `settle` s on.
    pub fn new(base: &Scenario, speed: f64, settle: f64) -> Result<SweepRun, StartError> {
        let s = at_speed(base, speed);
        Ok(SweepRun {
            settle: settle.min(s.duration),
            recorder: Recorder::new(&s, SAMPLE)?,
        })
    }

    /// The scenario of this point.
    pub fn scenario(&self) -> &Scenario {
        self.recorder.sim().scenario()
    }

    /// Takes up to `steps` time steps; the metrics once the run is done.
    pub fn advance(&mut self, steps: u64) -> Option<GaitMetrics> {
        self.recorder
            .advance(steps)
            .then(|| GaitMetrics::compute(self.recorder.trace(), self.settle))
    }

    /// Runs the point to its end.
    pub fn run(base: &Scenario, speed: f64, settle: f64) -> Result<GaitMetrics, StartError> {
        let mut r = SweepRun::new(base, speed, settle)?;
        loop {
            if let Some(m) = r.advance(u64::MAX) {
                return Ok(m);
            }
        }
    }
}
