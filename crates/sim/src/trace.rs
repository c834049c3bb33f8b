//! The trace of a run: samples at a fixed interval, every step event, and the run's digest.

use serde::{Deserialize, Serialize};

use crate::geometry::LegId;
use crate::scenario::Scenario;
use crate::simulation::{EventKind, Simulation, StartError, StepEvent};

/// One leg at one sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegSample {
    /// +1 return stroke, −1 power stroke.
    pub state: i8,
    /// Tarsus on the ground.
    pub contact: bool,
    /// Tarsus, body frame (x, y, z), mm.
    pub pos: [f64; 3],
    /// Tarsus, world frame (x, y, z), mm.
    pub world: [f64; 3],
    /// α, β, γ, radians.
    pub angles: [f64; 3],
    /// Shifted thresholds (thAEP, thPEP), body x, mm.
    pub thresholds: [f64; 2],
}

/// The insect at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub t: f64,
    /// World x and height of the body's origin, mm.
    pub body_x: f64,
    pub body_z: f64,
    /// Radians, nose up / left side up positive.
    pub pitch: f64,
    pub roll: f64,
    /// Walking speed, mm/s.
    pub speed: f64,
    /// Static stability margin, mm (negative outside the support polygon; −∞ on fewer than
    /// three legs).
    pub stability_margin: f64,
    pub legs: [LegSample; 6],
}

impl Sample {
    /// The insect as it is now.
    pub fn of(sim: &Simulation) -> Sample {
        let legs = LegId::ALL.map(|id| {
            let l = &sim.legs[id.index()];
            let q = sim.joint_angles(id);
            LegSample {
                state: l.stroke.value() as i8,
                contact: l.contact,
                pos: l.pos.to_array(),
                world: l.world.to_array(),
                angles: [q.alpha, q.beta, q.gamma],
                thresholds: [l.th_aep, l.th_pep],
            }
        });
        Sample {
            t: sim.t,
            body_x: sim.pose.x,
            body_z: sim.pose.height,
            pitch: sim.pose.pitch,
            roll: sim.pose.roll,
            speed: sim.speed(),
            stability_margin: sim.stability_margin(),
            legs,
        }
    }

    /// Number of tarsi on the ground.
    pub fn contacts(&self) -> usize {
        self.legs.iter().filter(|l| l.contact).count()
    }
}

/// A whole run.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// Time step of the simulation, s.
    pub dt: f64,
    /// Time between samples, s (a whole number of time steps).
    pub sample_interval: f64,
    pub samples: Vec<Sample>,
    /// Every event of every step, in time order.
    pub events: Vec<StepEvent>,
}

/// Simulated time a run fingerprint covers, s.
pub const FINGERPRINT_TIME: f64 = 10.0;

impl Trace {
    /// The run fingerprint of a scenario: the digest of its trace (sampled every 0.01 s) over
    /// its first [`FINGERPRINT_TIME`] seconds. Equal fingerprints mean the same run, bit for
    /// bit, wherever it ran.
    pub fn fingerprint(scenario: &Scenario) -> Result<u64, StartError> {
        let mut s = scenario.clone();
        s.duration = s.duration.min(FINGERPRINT_TIME);
        Ok(Trace::record(&s, 0.01)?.digest())
    }

    /// Runs `scenario` to its end, sampling every `sample_interval` s (rounded to whole time
    /// steps, at least one).
    pub fn record(scenario: &Scenario, sample_interval: f64) -> Result<Trace, StartError> {
        let mut r = Recorder::new(scenario, sample_interval)?;
        while !r.advance(u64::MAX) {}
        Ok(r.finish())
    }

    /// Simulated time covered.
    pub fn duration(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t)
    }

    /// Events of one leg and kind.
    pub fn events_of(&self, leg: LegId, kind: EventKind) -> impl Iterator<Item = &StepEvent> {
        self.events
            .iter()
            .filter(move |e| e.leg == leg && e.kind == kind)
    }

    /// A 64-bit FNV-1a digest of every number in the trace: equal digests mean equal runs, bit
    /// for bit.
    pub fn digest(&self) -> u64 {
        let mut h = Fnv::new();
        for s in &self.samples {
            for v in [
                s.t,
                s.body_x,
                s.body_z,
                s.pitch,
                s.roll,
                s.speed,
                s.stability_margin,
            ] {
                h.f64(v);
            }
            for l in &s.legs {
                h.byte(l.state as u8);
                h.byte(l.contact as u8);
                for v in l.pos.iter().chain(&l.world).chain(&l.angles) {
                    h.f64(*v);
                }
                h.f64(l.thresholds[0]);
                h.f64(l.thresholds[1]);
            }
        }
        for e in &self.events {
            h.byte(e.leg.index() as u8);
            h.byte(e.kind as u8);
            for v in [e.t, e.threshold, e.vx, e.speed] {
                h.f64(v);
            }
            for v in e.pos.to_array().iter().chain(&e.world.to_array()) {
                h.f64(*v);
            }
        }
        h.0
    }

    /// The trace as CSV: a header row, then one row per sample. Columns: `t`, `body_x`,
    /// `body_z`, `pitch`, `roll`; for each leg L1 … R3: `_state`, `_contact`, `_x`, `_y`, `_z`
    /// (body frame), `_wx`, `_wy`, `_wz` (world), `_alpha`, `_beta`, `_gamma`, `_thaep`,
    /// `_thpep`; then `speed`, `stability_margin`. Numbers are written exactly (shortest
    /// round-trip form).
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(self.samples.len() * 1400 + 1024);
        csv_header(&mut out);
        for s in &self.samples {
            csv_row(&mut out, s);
        }
        out
    }
}

/// Records a run a few steps at a time (so that a page can spread a run over frames).
#[derive(Clone, Debug)]
pub struct Recorder {
    sim: Simulation,
    every: u64,
    trace: Trace,
}

impl Recorder {
    /// Starts `scenario`, to be sampled every `sample_interval` s (rounded to whole time steps,
    /// at least one).
    pub fn new(scenario: &Scenario, sample_interval: f64) -> Result<Recorder, StartError> {
        let sim = Simulation::new(scenario)?;
        let every = steps_per_sample(scenario, sample_interval);
        let mut trace = Trace {
            dt: scenario.dt,
            sample_interval: every as f64 * scenario.dt,
            samples: Vec::with_capacity((scenario.steps() / every + 1) as usize),
            events: Vec::new(),
        };
        trace.samples.push(Sample::of(&sim));
        Ok(Recorder { sim, every, trace })
    }

    /// Takes up to `steps` time steps; true once the scenario's duration is simulated.
    pub fn advance(&mut self, steps: u64) -> bool {
        let mut n = 0;
        while n < steps && !self.sim.finished() {
            self.sim.step();
            self.trace.events.extend(self.sim.events().copied());
            if self.sim.step_index().is_multiple_of(self.every) {
                self.trace.samples.push(Sample::of(&self.sim));
            }
            n += 1;
        }
        self.sim.finished()
    }

    /// The fraction of the run done, 0 to 1.
    pub fn progress(&self) -> f64 {
        let total = self.sim.scenario().steps().max(1);
        self.sim.step_index() as f64 / total as f64
    }

    pub fn finish(self) -> Trace {
        self.trace
    }
}

/// Time steps between samples: `sample_interval` s rounded to whole time steps, at least one.
pub fn steps_per_sample(scenario: &Scenario, sample_interval: f64) -> u64 {
    (libm::round(sample_interval / scenario.dt) as u64).max(1)
}

/// The CSV header row (see [`Trace::to_csv`]).
pub fn csv_header(out: &mut String) {
    out.push_str("t,body_x,body_z,pitch,roll");
    for leg in LegId::ALL {
        for col in [
            "state", "contact", "x", "y", "z", "wx", "wy", "wz", "alpha", "beta", "gamma", "thaep",
            "thpep",
        ] {
            out.push(',');
            out.push_str(leg.name());
            out.push('_');
            out.push_str(col);
        }
    }
    out.push_str(",speed,stability_margin\n");
}

/// One CSV row (see [`Trace::to_csv`]).
pub fn csv_row(out: &mut String, s: &Sample) {
    use std::fmt::Write;
    let _ = write!(
        out,
        "{},{},{},{},{}",
        s.t, s.body_x, s.body_z, s.pitch, s.roll
    );
    for l in &s.legs {
        let _ = write!(out, ",{},{}", l.state, l.contact as u8);
        for v in l.pos.iter().chain(&l.world).chain(&l.angles) {
            let _ = write!(out, ",{v}");
        }
        let _ = write!(out, ",{},{}", l.thresholds[0], l.thresholds[1]);
    }
    let _ = writeln!(out, ",{},{}", s.speed, s.stability_margin);
}

/// FNV-1a, 64 bit.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    fn byte(&mut self, b: u8) {
        self.0 = (self.0 ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
    }

    fn f64(&mut self, v: f64) {
        for b in v.to_bits().to_le_bytes() {
            self.byte(b);
        }
    }
}
