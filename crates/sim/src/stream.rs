//! One run streamed: each sample at a fixed interval and each time step's events handed on as
//! they are made, the gait metrics and the run fingerprint taken on the way, nothing kept. The
//! CLI's `run` writes its CSV from it and Python fills its arrays from it, so both give the
//! same numbers from the same loop.

use crate::metrics::{GaitAccumulator, GaitMetrics};
use crate::scenario::Scenario;
use crate::simulation::{Simulation, StartError, StepEvent};
use crate::trace::{self, FingerprintDigest, Sample};

/// What a streamed run hands on and works out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Time between samples, s (rounded to whole time steps, see [`trace::steps_per_sample`]).
    pub sample: f64,
    /// Start of the window the gait metrics are measured over, s (see [`default_settle`]).
    pub settle: f64,
    /// Whole samples to the sink; without it the sink is given only what the metrics read
    /// ([`Sample::for_least_margin`]), which makes a run for its metrics alone cheaper.
    pub samples: bool,
    /// Digest the run fingerprint on the way.
    pub fingerprint: bool,
}

/// What a streamed run ends with.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub metrics: GaitMetrics,
    /// The run fingerprint, where asked for. A fingerprint that covers more than the run (10 s
    /// after an intervention near its end) runs the model on past the end for it.
    pub fingerprint: Option<u64>,
}

/// The start of the metrics' window when none is given: a quarter of the run, at most 5 s, so
/// that the start does not count.
pub fn default_settle(scenario: &Scenario) -> f64 {
    (scenario.duration / 4.0).min(5.0)
}

/// How many samples a run of `scenario` gives at `sample` s (the first at t = 0 included).
pub fn sample_count(scenario: &Scenario, sample: f64) -> u64 {
    scenario.steps() / trace::steps_per_sample(scenario, sample) + 1
}

/// Runs `scenario` to its end. `sample` is given each sample in time order, `events` each time
/// step's events; the first error either returns stops the run and is returned.
pub fn run<E: From<StartError>>(
    scenario: &Scenario,
    o: &Options,
    mut sample: impl FnMut(&Sample) -> Result<(), E>,
    mut events: impl FnMut(&mut dyn Iterator<Item = &StepEvent>) -> Result<(), E>,
) -> Result<Outcome, E> {
    let mut sim = Simulation::new(scenario)?;
    let mut digest = o.fingerprint.then(|| FingerprintDigest::new(&sim));
    let every = trace::steps_per_sample(scenario, o.sample);
    let mut metrics =
        GaitAccumulator::new(o.settle.min(scenario.duration), every as f64 * scenario.dt);
    let mut take = |sim: &Simulation, metrics: &mut GaitAccumulator| {
        let s = if o.samples {
            Sample::of(sim)
        } else {
            Sample::for_least_margin(sim, metrics.margin_floor(sim.t))
        };
        metrics.sample(&s);
        sample(&s)
    };
    take(&sim, &mut metrics)?;
    while !sim.finished() {
        sim.step();
        if let Some(d) = &mut digest {
            d.step(&sim);
        }
        metrics.events(sim.events());
        events(&mut sim.events())?;
        if sim.step_index().is_multiple_of(every) {
            take(&sim, &mut metrics)?;
        }
    }
    let fingerprint = digest.map(|mut d| {
        loop {
            if let Some(f) = d.value(&sim) {
                break f;
            }
            sim.step();
            d.step(&sim);
        }
    });
    Ok(Outcome {
        metrics: metrics.finish(),
        fingerprint,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::Trace;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The streamed run is the recorded one: the same samples, events, metrics and
    /// fingerprint, and as many samples as `sample_count` says.
    #[test]
    fn a_streamed_run_is_the_recorded_run() {
        let s = Scenario {
            duration: 3.0,
            timeline: vec!["2.5:s=60".parse().unwrap()],
            ..Scenario::default()
        };
        let o = Options {
            sample: 0.02,
            settle: 1.0,
            samples: true,
            fingerprint: true,
        };
        let (mut samples, mut evs) = (Vec::new(), Vec::new());
        let out = run::<StartError>(
            &s,
            &o,
            |x| {
                samples.push(*x);
                Ok(())
            },
            |e| {
                evs.extend(e.cloned());
                Ok(())
            },
        )
        .unwrap();
        let trace = Trace::record(&s, 0.02).unwrap();
        assert_eq!(samples, trace.samples);
        assert_eq!(evs, trace.events);
        assert_eq!(samples.len() as u64, sample_count(&s, 0.02));
        assert_eq!(out.metrics, GaitMetrics::compute(&trace, 1.0));
        // The fingerprint covers 10 s after the intervention at 2.5 s: past the run's end.
        assert_eq!(out.fingerprint, Some(Trace::fingerprint(&s).unwrap()));
    }
}
