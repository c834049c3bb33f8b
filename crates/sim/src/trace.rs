//! The trace of a run: samples at a fixed interval, every step event, and the run's digest.

use serde::{Deserialize, Serialize};

use crate::coordination::{PathId, PerPath};
use crate::geometry::LegId;
use crate::scenario::{Change, Intervention, Scenario};
use crate::simulation::{EventKind, Simulation, StartError, StepEvent};

/// One leg at one sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegSample {
    /// +1 return stroke, −1 power stroke, 0 a lost leg ([`crate::amputation`]).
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
    /// Each rule path's shift of this leg's threshold, mm, in the order of
    /// [`PathId::ALL`] (see [`Simulation::rule_shifts`]).
    pub rule_shifts: PerPath<f32>,
}

/// The insect at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub t: f64,
    /// World x and height of the body's origin, mm.
    pub body_x: f64,
    pub body_z: f64,
    /// World y of the body's origin, mm, and its heading, radians (both 0 until it turns).
    pub body_y: f64,
    pub yaw: f64,
    /// Radians, nose up / left side up positive.
    pub pitch: f64,
    pub roll: f64,
    /// The body's walking speed, mm/s: the commanded one, or less where it waited for its
    /// legs ([`crate::Simulation::body_speed`]).
    pub speed: f64,
    /// Static stability margin, mm (negative outside the support polygon; −∞ on fewer than
    /// three legs).
    pub stability_margin: f64,
    /// The centre of mass projects inside the support polygon (static support).
    pub supported: bool,
    pub legs: [LegSample; 6],
}

impl Sample {
    /// The insect as it is now.
    pub fn of(sim: &Simulation) -> Sample {
        let legs = LegId::ALL.map(|id| {
            let l = &sim.legs[id.index()];
            let q = sim.joint_angles(id);
            LegSample {
                state: if l.lost { 0 } else { l.stroke.value() as i8 },
                contact: l.contact,
                pos: l.pos.to_array(),
                world: l.world.to_array(),
                angles: [q.alpha, q.beta, q.gamma],
                thresholds: [l.th_aep, l.th_pep],
                rule_shifts: sim.rule_shifts(id).map(|x| x as f32),
            }
        });
        Sample {
            t: sim.t,
            body_x: sim.pose.x,
            body_z: sim.pose.height,
            body_y: sim.pose.y,
            yaw: sim.pose.yaw,
            pitch: sim.pose.pitch,
            roll: sim.pose.roll,
            speed: sim.body_speed(),
            stability_margin: sim.stability_margin(),
            supported: sim.supported(),
            legs,
        }
    }

    /// What the gait metrics read of the insect now ([`GaitAccumulator::sample`]: the time,
    /// the body's height, support and stability margin, each leg's state, each tarsus's
    /// contact and world position; the other fields are left at zero), with the stability margin only where it
    /// may be at or below `floor`, the least margin so far
    /// ([`GaitAccumulator::margin_floor`]): elsewhere the sample carries a lower bound of it,
    /// above `floor` ([`Simulation::stability_margin_unless_above`]). For a run whose samples
    /// only the metrics read: it makes a long run's samples cheaper.
    ///
    /// [`GaitAccumulator::sample`]: crate::metrics::GaitAccumulator::sample
    /// [`GaitAccumulator::margin_floor`]: crate::metrics::GaitAccumulator::margin_floor
    pub fn for_least_margin(sim: &Simulation, floor: f64) -> Sample {
        let legs = sim.legs.map(|l| LegSample {
            state: if l.lost { 0 } else { l.stroke.value() as i8 },
            contact: l.contact,
            pos: [0.0; 3],
            world: l.world.to_array(),
            angles: [0.0; 3],
            thresholds: [0.0; 2],
            rule_shifts: [0.0; PathId::COUNT],
        });
        Sample {
            t: sim.t,
            body_x: 0.0,
            body_z: sim.pose.height,
            body_y: 0.0,
            yaw: 0.0,
            pitch: 0.0,
            roll: 0.0,
            speed: sim.body_speed(),
            stability_margin: sim.stability_margin_unless_above(floor),
            supported: sim.supported(),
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

pub use crate::scenario::FINGERPRINT_TIME;

/// Time between the samples a fingerprint digests, s.
const FINGERPRINT_SAMPLE: f64 = 0.01;

impl Trace {
    /// The run fingerprint of a scenario: a digest of its run (sampled every 0.01 s, and every
    /// event) over [`Scenario::fingerprint_time`], so over every intervention of its timeline.
    /// Equal fingerprints mean the same run, bit for bit, wherever it ran.
    pub fn fingerprint(scenario: &Scenario) -> Result<u64, StartError> {
        let mut f = Fingerprinter::new(scenario)?;
        loop {
            if let Some(v) = f.advance(u64::MAX) {
                return Ok(v);
            }
        }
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
            h.sample(s);
        }
        for e in &self.events {
            h.event(e);
        }
        h.0
    }

    /// The trace as CSV: a header row, then one row per sample. Columns: `t`, `body_x`,
    /// `body_z`, `pitch`, `roll`; for each leg L1 … R3: `_state`, `_contact`, `_x`, `_y`, `_z`
    /// (body frame), `_wx`, `_wy`, `_wz` (world), `_alpha`, `_beta`, `_gamma`, `_thaep`,
    /// `_thpep`; then `speed` (the body's), `stability_margin`, `supported` (1 or 0), `body_y`
    /// (world, mm) and `yaw` (the heading, radians; both 0 until the body turns); then
    /// for each leg L1 … R3 and each rule path of [`crate::coordination::PATHS`] its shift, mm:
    /// `L1_shift1`, `L1_shift1c`, … `R3_shift4`. Numbers are written exactly (shortest
    /// round-trip form).
    pub fn to_csv(&self) -> String {
        samples_csv(&self.samples)
    }

    /// The samples from time `t` on.
    pub fn samples_since(&self, t: f64) -> &[Sample] {
        &self.samples[self.samples.partition_point(|s| s.t < t)..]
    }

    /// The events from time `t` on.
    pub fn events_since(&self, t: f64) -> &[StepEvent] {
        &self.events[self.events.partition_point(|e| e.t < t)..]
    }

    /// The part of the trace from time `t` on.
    pub fn since(&self, t: f64) -> Trace {
        Trace {
            dt: self.dt,
            sample_interval: self.sample_interval,
            samples: self.samples_since(t).to_vec(),
            events: self.events_since(t).to_vec(),
        }
    }
}

/// Samples as CSV (see [`Trace::to_csv`]).
pub fn samples_csv(samples: &[Sample]) -> String {
    let mut out = String::with_capacity(samples.len() * 1400 + 1024);
    csv_header(&mut out);
    for s in samples {
        csv_row(&mut out, s);
    }
    out
}

/// The run fingerprint of a run that someone else steps (the CLI's own run, so that it needs
/// no second one): shown the simulation at its start and after each of its time steps, it
/// digests what [`Trace::fingerprint`] digests.
#[derive(Clone, Debug)]
pub struct FingerprintDigest {
    every: u64,
    end: u64,
    samples: Fnv,
    events: Fnv,
}

impl FingerprintDigest {
    /// Starts the digest of `sim`'s run, at its start.
    pub fn new(sim: &Simulation) -> FingerprintDigest {
        let scenario = sim.scenario();
        let mut samples = Fnv::new();
        samples.sample(&Sample::of(sim));
        FingerprintDigest {
            every: (libm::round(FINGERPRINT_SAMPLE / scenario.dt) as u64).max(1),
            end: libm::round(scenario.fingerprint_time() / scenario.dt) as u64,
            samples,
            events: Fnv::new(),
        }
    }

    /// Takes in the time step `sim` has just taken (nothing once the run is covered).
    pub fn step(&mut self, sim: &Simulation) {
        let i = sim.step_index();
        if i > self.end {
            return;
        }
        for e in sim.events() {
            self.events.event(e);
        }
        if i.is_multiple_of(self.every) {
            self.samples.sample(&Sample::of(sim));
        }
    }

    /// Time steps the fingerprint covers.
    pub fn steps(&self) -> u64 {
        self.end
    }

    /// The fingerprint, once `sim` has taken [`Self::steps`] steps (and this digest saw them).
    pub fn value(&self, sim: &Simulation) -> Option<u64> {
        (sim.step_index() >= self.end).then(|| {
            let mut h = Fnv::new();
            h.u64(self.samples.0);
            h.u64(self.events.0);
            h.0
        })
    }
}

/// The run fingerprint, computed step by step (so that a page can spread it over frames) and
/// without keeping the trace: see [`Trace::fingerprint`].
#[derive(Clone, Debug)]
pub struct Fingerprinter {
    sim: Simulation,
    digest: FingerprintDigest,
}

impl Fingerprinter {
    pub fn new(scenario: &Scenario) -> Result<Fingerprinter, StartError> {
        let sim = Simulation::new(scenario)?;
        Ok(Fingerprinter {
            digest: FingerprintDigest::new(&sim),
            sim,
        })
    }

    /// Takes up to `steps` time steps; the fingerprint once the run is covered.
    pub fn advance(&mut self, steps: u64) -> Option<u64> {
        let mut n = 0;
        while n < steps && self.sim.step_index() < self.digest.steps() {
            self.sim.step();
            self.digest.step(&self.sim);
            n += 1;
        }
        self.digest.value(&self.sim)
    }

    /// The fraction done, 0 to 1.
    pub fn progress(&self) -> f64 {
        self.sim.step_index() as f64 / self.digest.steps().max(1) as f64
    }
}

/// Records a run a few steps at a time (so that a page can spread a run over frames): either
/// the whole run to the scenario's duration ([`Recorder::new`]), or, open-ended, a bounded
/// window of its latest seconds ([`Recorder::windowed`]).
#[derive(Clone, Debug)]
pub struct Recorder {
    sim: Simulation,
    every: u64,
    trace: Trace,
    /// Seconds kept, for an open-ended recording.
    window: Option<f64>,
}

impl Recorder {
    /// Starts `scenario`, to be sampled every `sample_interval` s (rounded to whole time steps,
    /// at least one) until its duration.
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
        Ok(Recorder {
            sim,
            every,
            trace,
            window: None,
        })
    }

    /// Starts `scenario` open-ended (on past its duration: whoever owns time decides), keeping
    /// the samples and events of at least the last `window` seconds (and at most a tenth more:
    /// older ones are dropped in batches).
    pub fn windowed(
        scenario: &Scenario,
        sample_interval: f64,
        window: f64,
    ) -> Result<Recorder, StartError> {
        let mut r = Recorder::new(scenario, sample_interval)?;
        // Room for the window, its tenth more, and what one call of `advance` may add before
        // the oldest are dropped (so that the buffer never has to grow).
        let n = 1.1 * window / r.trace.sample_interval;
        r.trace.samples = Vec::with_capacity((n as usize).clamp(2, 1 << 16) + 2048);
        r.trace.samples.push(Sample::of(&r.sim));
        r.window = Some(window.max(0.0));
        Ok(r)
    }

    /// Takes up to `steps` time steps; true once the scenario's duration is simulated (never
    /// for an open-ended recording).
    pub fn advance(&mut self, steps: u64) -> bool {
        let open = self.window.is_some();
        let mut n = 0;
        while n < steps && (open || !self.sim.finished()) {
            self.sim.step();
            self.trace.events.extend(self.sim.events().copied());
            if self.sim.step_index().is_multiple_of(self.every) {
                self.trace.samples.push(Sample::of(&self.sim));
            }
            n += 1;
        }
        if let Some(w) = self.window {
            let t = self.sim.t;
            let trace = &mut self.trace;
            let stale = t - 1.1 * w;
            if trace.samples.first().is_some_and(|s| s.t < stale) {
                let k = trace.samples.partition_point(|s| s.t < t - w);
                trace.samples.drain(..k);
            }
            if trace.events.first().is_some_and(|e| e.t < stale) {
                let k = trace.events.partition_point(|e| e.t < t - w);
                trace.events.drain(..k);
            }
        }
        !open && self.sim.finished()
    }

    /// A live change, from now on (see [`Simulation::intervene`]).
    pub fn intervene(&mut self, change: Change) -> Intervention {
        self.sim.intervene(change)
    }

    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// Goes back to `sim`, a state of this run at or before its current time (a copy taken
    /// earlier and stepped on, see [`Simulation::set_future`]): the samples after it and the
    /// events of the steps after it are dropped, and the recording goes on from there.
    pub fn rewind(&mut self, sim: Simulation) {
        let t = sim.t;
        let trace = &mut self.trace;
        trace
            .samples
            .truncate(trace.samples.partition_point(|s| s.t <= t));
        // An event carries the time its step started from.
        trace
            .events
            .truncate(trace.events.partition_point(|e| e.t < t));
        self.sim = sim;
    }

    /// What is recorded so far (for a windowed recording, its window).
    pub fn trace(&self) -> &Trace {
        &self.trace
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

/// The type of one column of the trace (see [`columns`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    F64,
    F32,
    I8,
    Bool,
}

/// One value of a trace row, in its column's type (see [`cells`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    F64(f64),
    F32(f32),
    I8(i8),
    Bool(bool),
}

/// The per-leg columns after the leg's name (`L1_state` …), in order, with their types.
const LEG_COLUMNS: [(&str, Kind); 13] = [
    ("state", Kind::I8),
    ("contact", Kind::Bool),
    ("x", Kind::F64),
    ("y", Kind::F64),
    ("z", Kind::F64),
    ("wx", Kind::F64),
    ("wy", Kind::F64),
    ("wz", Kind::F64),
    ("alpha", Kind::F64),
    ("beta", Kind::F64),
    ("gamma", Kind::F64),
    ("thaep", Kind::F64),
    ("thpep", Kind::F64),
];

/// The trace's columns in order (the CSV's header, see [`Trace::to_csv`]; Python's arrays),
/// each with its type. [`cells`] gives a sample's values in this order.
pub fn columns() -> Vec<(String, Kind)> {
    let mut c: Vec<(String, Kind)> = ["t", "body_x", "body_z", "pitch", "roll"]
        .iter()
        .map(|n| (n.to_string(), Kind::F64))
        .collect();
    for leg in LegId::ALL {
        for (col, kind) in LEG_COLUMNS {
            c.push((format!("{leg}_{col}"), kind));
        }
    }
    c.push(("speed".into(), Kind::F64));
    c.push(("stability_margin".into(), Kind::F64));
    c.push(("supported".into(), Kind::Bool));
    c.push(("body_y".into(), Kind::F64));
    c.push(("yaw".into(), Kind::F64));
    for leg in LegId::ALL {
        for key in PathId::ALL.map(PathId::key) {
            c.push((format!("{leg}_shift{key}"), Kind::F32));
        }
    }
    c
}

/// Visits the values of one sample in the order of [`columns`].
#[inline]
pub fn cells(s: &Sample, mut f: impl FnMut(Cell)) {
    for v in [s.t, s.body_x, s.body_z, s.pitch, s.roll] {
        f(Cell::F64(v));
    }
    for l in &s.legs {
        f(Cell::I8(l.state));
        f(Cell::Bool(l.contact));
        for v in l.pos.iter().chain(&l.world).chain(&l.angles) {
            f(Cell::F64(*v));
        }
        f(Cell::F64(l.thresholds[0]));
        f(Cell::F64(l.thresholds[1]));
    }
    f(Cell::F64(s.speed));
    f(Cell::F64(s.stability_margin));
    f(Cell::Bool(s.supported));
    f(Cell::F64(s.body_y));
    f(Cell::F64(s.yaw));
    for l in &s.legs {
        for v in l.rule_shifts {
            f(Cell::F32(v));
        }
    }
}

/// The CSV header row (see [`Trace::to_csv`]).
pub fn csv_header(out: &mut String) {
    let names: Vec<String> = columns().into_iter().map(|(n, _)| n).collect();
    out.push_str(&names.join(","));
    out.push('\n');
}

/// One CSV row (see [`Trace::to_csv`]): each value in its shortest round-trip form, a flag
/// as 1 or 0.
pub fn csv_row(out: &mut String, s: &Sample) {
    use std::fmt::Write;
    let mut first = true;
    cells(s, |c| {
        if !first {
            out.push(',');
        }
        first = false;
        let _ = match c {
            Cell::F64(v) => write!(out, "{v}"),
            Cell::F32(v) => write!(out, "{v}"),
            Cell::I8(v) => write!(out, "{v}"),
            Cell::Bool(v) => write!(out, "{}", v as u8),
        };
    });
    out.push('\n');
}

/// FNV-1a, 64 bit.
#[derive(Clone, Debug)]
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    fn byte(&mut self, b: u8) {
        self.0 = (self.0 ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
    }

    fn u64(&mut self, v: u64) {
        for b in v.to_le_bytes() {
            self.byte(b);
        }
    }

    fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }

    fn sample(&mut self, s: &Sample) {
        for v in [
            s.t,
            s.body_x,
            s.body_z,
            s.pitch,
            s.roll,
            s.speed,
            s.stability_margin,
        ] {
            self.f64(v);
        }
        for l in &s.legs {
            self.byte(l.state as u8);
            self.byte(l.contact as u8);
            for v in l.pos.iter().chain(&l.world).chain(&l.angles) {
                self.f64(*v);
            }
            self.f64(l.thresholds[0]);
            self.f64(l.thresholds[1]);
            for v in l.rule_shifts {
                self.f64(v as f64);
            }
        }
        self.byte(s.supported as u8);
        // A walk that never turns digests as it did before the body could turn.
        if s.body_y != 0.0 || s.yaw != 0.0 {
            self.f64(s.body_y);
            self.f64(s.yaw);
        }
    }

    fn event(&mut self, e: &StepEvent) {
        self.byte(e.leg.index() as u8);
        self.byte(e.kind as u8);
        for v in [e.t, e.threshold, e.vx, e.speed] {
            self.f64(v);
        }
        for v in e.pos.to_array().iter().chain(&e.world.to_array()) {
            self.f64(*v);
        }
    }
}
