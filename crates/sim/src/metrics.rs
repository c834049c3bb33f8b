//! Gait measures that do not depend on the eye: step events per leg, swing
//! and stance durations, the phase of each leg relative to a reference leg, how many legs swing
//! at once, the tripod coordination strength and the static stability margin.
//!
//! - **Phase** of a leg: the time of its lift-off within the reference leg's step cycle
//!   (lift-off to lift-off), as a fraction in [0, 1). Reference leg: L1.
//! - **TCS**, tripod coordination strength (Wosnitza, Bockemühl, Dübbert, Scholz & Büschges
//!   2013): for each step of a tripod (L1 R2 L3, or R1 L2 R3), the time all three of its legs
//!   swing together divided by the time from the group's first lift-off to its last touchdown;
//!   1 for a perfect tripod, 0 when the three never swing together.

use serde::{Deserialize, Serialize};

use crate::geometry::LegId;
use crate::simulation::EventKind;
use crate::trace::Trace;

mod online;
pub use online::GaitAccumulator;

/// The reference leg for phases.
pub const REFERENCE_LEG: LegId = LegId::L1;

/// The two tripods, middle leg second.
pub const TRIPODS: [[LegId; 3]; 2] = [
    [LegId::L1, LegId::R2, LegId::L3],
    [LegId::R1, LegId::L2, LegId::R3],
];

/// One return stroke: lift-off to touchdown, s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Swing {
    pub lift_off: f64,
    pub touchdown: f64,
}

impl Swing {
    pub fn duration(&self) -> f64 {
        self.touchdown - self.lift_off
    }

    fn mid(&self) -> f64 {
        0.5 * (self.lift_off + self.touchdown)
    }
}

/// The complete return strokes of each leg, in time order.
pub fn swings(trace: &Trace) -> [Vec<Swing>; 6] {
    let mut out: [Vec<Swing>; 6] = Default::default();
    let mut open: [Option<f64>; 6] = [None; 6];
    for e in &trace.events {
        let i = e.leg.index();
        match e.kind {
            EventKind::LiftOff | EventKind::ExtendedLiftOff => open[i] = Some(e.t),
            EventKind::TouchDown => {
                if let Some(lift_off) = open[i].take() {
                    out[i].push(Swing {
                        lift_off,
                        touchdown: e.t,
                    });
                }
            }
            _ => {}
        }
    }
    out
}

/// Lift-off times of each leg.
pub fn lift_offs(trace: &Trace) -> [Vec<f64>; 6] {
    let mut out: [Vec<f64>; 6] = Default::default();
    for e in &trace.events {
        if matches!(e.kind, EventKind::LiftOff | EventKind::ExtendedLiftOff) {
            out[e.leg.index()].push(e.t);
        }
    }
    out
}

/// The phase of every leg in each step cycle of the reference leg that starts at or after
/// `from`: one row per cycle, `None` where a leg did not lift off in it.
pub fn phases_per_cycle(trace: &Trace, from: f64) -> Vec<(f64, [Option<f64>; 6])> {
    let lifts = lift_offs(trace);
    let reference = &lifts[REFERENCE_LEG.index()];
    let mut rows = Vec::new();
    for w in reference.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t0 < from {
            continue;
        }
        let mut row = [None; 6];
        for (i, l) in lifts.iter().enumerate() {
            if let Some(&t) = l.iter().find(|&&t| t >= t0 && t < t1) {
                row[i] = Some((t - t0) / (t1 - t0));
            }
        }
        rows.push((t0, row));
    }
    rows
}

/// Circular mean of phases in [0, 1).
pub fn circular_mean(phases: impl Iterator<Item = f64>) -> Option<f64> {
    let mut m = CircularMean::default();
    phases.for_each(|p| m.add(p));
    m.value()
}

/// Running circular mean of phases in [0, 1).
#[derive(Clone, Copy, Debug, Default)]
struct CircularMean {
    sin: f64,
    cos: f64,
    n: usize,
}

impl CircularMean {
    fn add(&mut self, p: f64) {
        let a = 2.0 * std::f64::consts::PI * p;
        self.sin += libm::sin(a);
        self.cos += libm::cos(a);
        self.n += 1;
    }

    /// Circular standard deviation, as a fraction of the cycle (0 with fewer than two).
    fn circular_sd(&self) -> f64 {
        let n = self.n as f64;
        if n < 2.0 {
            return 0.0;
        }
        let r = (f64::sqrt(self.sin * self.sin + self.cos * self.cos) / n).clamp(1e-12, 1.0);
        f64::sqrt(-2.0 * libm::log(r)) / (2.0 * std::f64::consts::PI)
    }

    fn value(&self) -> Option<f64> {
        if self.n == 0 {
            return None;
        }
        let m = libm::atan2(self.sin, self.cos) / (2.0 * std::f64::consts::PI);
        Some(if m < 0.0 { m + 1.0 } else { m })
    }
}

/// Distance between two phases on the circle, in [0, 0.5].
pub fn phase_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(1.0);
    d.min(1.0 - d)
}

/// Per-leg measures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegMetrics {
    pub leg: LegId,
    /// Removed ([`crate::amputation`]): no steps, and left out of the means over the legs.
    #[serde(default)]
    pub lost: bool,
    /// Complete steps (return strokes) in the window.
    pub steps: usize,
    /// Mean durations, s.
    pub swing_duration: f64,
    pub stance_duration: f64,
    pub period: f64,
    /// Mean phase relative to the reference leg (circular mean).
    pub phase: f64,
    /// Mean lift-off (PEP) and touchdown (AEP) x, body frame, mm.
    pub pep: f64,
    pub aep: f64,
}

/// Measures of a whole run, over the window [from, to].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitMetrics {
    pub from: f64,
    pub to: f64,
    pub legs: Vec<LegMetrics>,
    /// Tripod coordination strength, mean over both tripods' steps.
    pub tcs: f64,
    /// Fraction of the time with k = 0 … 6 legs in their return stroke.
    pub legs_in_swing: [f64; 7],
    pub max_legs_in_swing: usize,
    pub min_legs_in_contact: usize,
    /// Mean over legs, s.
    pub swing_duration: f64,
    pub stance_duration: f64,
    pub period: f64,
    /// Lowest static stability margin over the window, mm: the worst margin.
    pub min_stability_margin: f64,
    /// Time over the window with the centre of mass outside the support polygon, s.
    pub time_unsupported: f64,
    /// Times static support was lost in the window.
    pub support_losses: usize,
    /// Power strokes in the window in which a leg's load held it in stance past the point
    /// where it would have lifted ([`crate::EventKind::LoadHeld`]): how often the load
    /// condition of lift-off, rather than the rules, kept the insect on its legs.
    pub load_holds: usize,
    /// Steps to recovery: the fewest steps n such that, once every leg has made n steps, no
    /// ipsilateral neighbours swing together and support is never lost to the end of the run
    /// (whole run, not only the window); `None` if that never happens.
    pub steps_to_recovery: Option<usize>,
    pub body_height_min: f64,
    pub body_height_max: f64,
    pub body_height_mean: f64,
    /// The body's mean walking speed over the window, mm/s: the commanded speed, less where
    /// the body waited for its legs ([`crate::Simulation::body_speed`]).
    pub mean_speed: f64,
    /// Pairs of ipsilateral neighbours swinging at the same time, counted once per overlap.
    pub ipsilateral_overlaps: usize,
    /// How far the two legs of a segment are from alternating: the mean over their steps of
    /// the distance of the right leg's lift-off phase, in the left leg's step cycle, from 1/2
    /// (0 to 0.5). Degrades without the contralateral rules 2c and 3c.
    pub contralateral_phase_error: f64,
    /// How much the phases drift from cycle to cycle: the mean over legs of the circular
    /// standard deviation of their per-cycle phases. Degrades when the ipsilateral rules 2 and
    /// 3 no longer hold the legs in their wave.
    pub phase_scatter: f64,
    /// How precisely each caudal leg steps where its rostral neighbour stands: the standard
    /// deviation over touchdowns of the caudal tarsus' world x minus the rostral tarsus' (or,
    /// while that one swings, its last foothold's), mm. Degrades without targeting, rule 4.
    pub targeting_scatter: f64,
    /// A name for the coordination: "tripod", "tetrapod", "wave" or "irregular".
    pub gait: String,
}

#[cfg(test)]
fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for x in v {
        s += x;
        n += 1;
    }
    if n == 0 { 0.0 } else { s / n as f64 }
}

impl GaitMetrics {
    /// Measures `trace` over [from, end], by feeding it to a [`GaitAccumulator`] as a run
    /// would: the events of each time step after the samples before it.
    pub fn compute(trace: &Trace, from: f64) -> GaitMetrics {
        let mut acc = GaitAccumulator::new(from, trace.sample_interval);
        let (events, mut i) = (&trace.events, 0);
        let mut steps_before = |acc: &mut GaitAccumulator, before: f64| {
            while i < events.len() && events[i].t < before {
                let n = events[i..]
                    .iter()
                    .take_while(|e| e.t == events[i].t)
                    .count();
                acc.events(&events[i..i + n]);
                i += n;
            }
        };
        for s in &trace.samples {
            steps_before(&mut acc, s.t);
            acc.sample(s);
        }
        steps_before(&mut acc, f64::INFINITY);
        acc.finish()
    }

    /// Names the coordination from the measures: irregular when ipsilateral neighbours swing
    /// together in more than one step in twenty, or four legs or more swing at once for more
    /// than 2 % of the time; otherwise a tripod when TCS ≥ 0.6; a tetrapod when two legs or
    /// more swinging together is commoner than one alone (this includes the transition to the
    /// tripod, where three swing together at times); else a wave gait.
    pub fn name(&self) -> &'static str {
        let steps: usize = self.legs.iter().map(|l| l.steps).sum();
        if self.ipsilateral_overlaps * 20 > steps.max(1)
            || self.legs_in_swing[4..].iter().sum::<f64>() > 0.02
        {
            "irregular"
        } else if self.tcs >= 0.6 {
            "tripod"
        } else if self.legs_in_swing[2..].iter().sum::<f64>() > self.legs_in_swing[1] {
            "tetrapod"
        } else {
            "wave"
        }
    }
}

/// Fraction of [from, to] with k legs swinging, and the most at once, from whole lists of
/// return strokes (the definition; [`GaitAccumulator`] computes the same in bounded memory).
#[cfg(test)]
fn swing_counts(swings: &[Vec<Swing>; 6], from: f64, to: f64) -> ([f64; 7], usize) {
    let mut edges: Vec<(f64, i32)> = Vec::new();
    for s in swings.iter().flatten() {
        let (a, b) = (s.lift_off.max(from), s.touchdown.min(to));
        if b > a {
            edges.push((a, 1));
            edges.push((b, -1));
        }
    }
    crate::order::sort_by(&mut edges, |x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let mut hist = [0.0; 7];
    let (mut count, mut last, mut max) = (0i32, from, 0usize);
    for (t, d) in edges {
        hist[count.clamp(0, 6) as usize] += t - last;
        last = t;
        count += d;
        max = max.max(count.max(0) as usize);
    }
    hist[count.clamp(0, 6) as usize] += to - last;
    let span = (to - from).max(1e-12);
    (hist.map(|h| h / span), max)
}

/// How often ipsilateral neighbours are in their return strokes at the same time.
pub fn ipsilateral_overlaps(swings: &[Vec<Swing>; 6], from: f64) -> usize {
    let mut n = 0;
    for leg in LegId::ALL {
        if let Some(c) = leg.caudal() {
            for a in swings[leg.index()].iter().filter(|s| s.lift_off >= from) {
                n += swings[c.index()]
                    .iter()
                    .filter(|b| b.lift_off < a.touchdown && a.lift_off < b.touchdown)
                    .count();
            }
        }
    }
    n
}

/// The TCS of one step of a tripod: the time its three return strokes overlap over the time
/// from the first lift-off to the last touchdown.
fn tripod_overlap(group: [Swing; 3]) -> f64 {
    let first = group
        .iter()
        .map(|g| g.lift_off)
        .fold(f64::INFINITY, f64::min);
    let last = group
        .iter()
        .map(|g| g.touchdown)
        .fold(f64::NEG_INFINITY, f64::max);
    let start = group
        .iter()
        .map(|g| g.lift_off)
        .fold(f64::NEG_INFINITY, f64::max);
    let end = group
        .iter()
        .map(|g| g.touchdown)
        .fold(f64::INFINITY, f64::min);
    (end - start).max(0.0) / (last - first).max(1e-12)
}

/// Mean TCS over the steps of both tripods in [from, to], from whole lists of return strokes
/// (the definition; [`GaitAccumulator`] computes the same in bounded memory).
#[cfg(test)]
fn tcs(swings: &[Vec<Swing>; 6], from: f64, to: f64) -> f64 {
    let mut values = Vec::new();
    for tripod in TRIPODS {
        let [a, m, b] = tripod.map(|l| &swings[l.index()]);
        for s in m.iter().filter(|s| s.lift_off >= from && s.touchdown <= to) {
            let nearest = |v: &Vec<Swing>| {
                v.iter()
                    .min_by(|x, y| {
                        (x.mid() - s.mid())
                            .abs()
                            .total_cmp(&(y.mid() - s.mid()).abs())
                    })
                    .copied()
            };
            let (Some(x), Some(y)) = (nearest(a), nearest(b)) else {
                continue;
            };
            values.push(tripod_overlap([x, *s, y]));
        }
    }
    mean(values.into_iter())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn circular_mean_wraps() {
        let m = circular_mean([0.95, 0.05].into_iter()).unwrap();
        assert!(phase_distance(m, 0.0) < 1e-9);
        assert!((phase_distance(0.9, 0.1) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn swing_counts_measure_overlap() {
        let mut s: [Vec<Swing>; 6] = Default::default();
        s[0].push(Swing {
            lift_off: 1.0,
            touchdown: 2.0,
        });
        s[1].push(Swing {
            lift_off: 1.5,
            touchdown: 2.5,
        });
        let (h, max) = swing_counts(&s, 0.0, 4.0);
        assert_eq!(max, 2);
        assert!((h[2] - 0.125).abs() < 1e-12 && (h[0] - 0.625).abs() < 1e-12);
        assert_eq!(ipsilateral_overlaps(&s, 0.0), 1);
    }

    #[test]
    fn tcs_is_one_for_a_perfect_tripod_and_zero_for_none() {
        let mut s: [Vec<Swing>; 6] = Default::default();
        for leg in TRIPODS[0] {
            s[leg.index()].push(Swing {
                lift_off: 1.0,
                touchdown: 1.1,
            });
        }
        assert!((tcs(&s, 0.0, 2.0) - 1.0).abs() < 1e-12);
        s[LegId::L3.index()][0] = Swing {
            lift_off: 1.2,
            touchdown: 1.3,
        };
        assert_eq!(tcs(&s, 0.0, 2.0), 0.0);
    }

    /// The measures from whole lists of events and samples: the definition that the
    /// accumulator must match.
    #[cfg(not(target_arch = "wasm32"))]
    fn batch(trace: &Trace, from: f64) -> GaitMetrics {
        let to = trace.duration();
        let all_swings = swings(trace);
        let in_window = |s: &&Swing| s.lift_off >= from && s.touchdown <= to;
        let lifts = lift_offs(trace);
        let cycles = phases_per_cycle(trace, from);

        let legs: Vec<LegMetrics> = LegId::ALL
            .iter()
            .map(|&leg| {
                let i = leg.index();
                let sw: Vec<&Swing> = all_swings[i].iter().filter(in_window).collect();
                let stances = all_swings[i]
                    .windows(2)
                    .filter(|w| w[0].touchdown >= from)
                    .map(|w| w[1].lift_off - w[0].touchdown);
                let periods = lifts[i]
                    .windows(2)
                    .filter(|w| w[0] >= from)
                    .map(|w| w[1] - w[0]);
                let events = |kind: EventKind| {
                    mean(
                        trace
                            .events_of(leg, kind)
                            .filter(|e| e.t >= from)
                            .map(|e| e.pos.x),
                    )
                };
                LegMetrics {
                    leg,
                    lost: trace.samples.first().is_some_and(|s| s.legs[i].state == 0),
                    steps: sw.len(),
                    swing_duration: mean(sw.iter().map(|s| s.duration())),
                    stance_duration: mean(stances),
                    period: mean(periods),
                    phase: circular_mean(cycles.iter().filter_map(|(_, r)| r[i])).unwrap_or(0.0),
                    pep: events(EventKind::LiftOff),
                    aep: events(EventKind::TouchDown),
                }
            })
            .collect();

        let (legs_in_swing, max_legs_in_swing) = swing_counts(&all_swings, from, to);
        let window: Vec<_> = trace.samples.iter().filter(|s| s.t >= from).collect();
        let min_legs_in_contact = window.iter().map(|s| s.contacts()).min().unwrap_or(6);
        let heights = window.iter().map(|s| s.body_z);
        let ipsilateral_overlaps = ipsilateral_overlaps(&all_swings, from);
        let tcs = tcs(&all_swings, from, to);
        let time_unsupported =
            window.iter().filter(|s| !s.supported).count() as f64 * trace.sample_interval;
        let count = |kind| {
            let events = trace.events.iter();
            events.filter(|e| e.kind == kind && e.t >= from).count()
        };
        let support_losses = count(EventKind::SupportLost);
        let load_holds = count(EventKind::LoadHeld);
        let lost: [bool; 6] = std::array::from_fn(|i| legs[i].lost);
        let kept = || legs.iter().filter(|l| !l.lost);
        let mut m = GaitMetrics {
            contralateral_phase_error: contralateral_phase_error(&lifts, from),
            phase_scatter: phase_scatter(&cycles, &lost),
            targeting_scatter: targeting_scatter(trace, from),
            time_unsupported,
            support_losses,
            load_holds,
            steps_to_recovery: steps_to_recovery(trace, &all_swings, &lifts),
            from,
            to,
            swing_duration: mean(kept().map(|l| l.swing_duration)),
            stance_duration: mean(kept().map(|l| l.stance_duration)),
            period: mean(kept().map(|l| l.period)),
            legs,
            tcs,
            legs_in_swing,
            max_legs_in_swing,
            min_legs_in_contact,
            min_stability_margin: window
                .iter()
                .map(|s| s.stability_margin)
                .fold(f64::INFINITY, f64::min),
            body_height_min: heights.clone().fold(f64::INFINITY, f64::min),
            body_height_max: heights.clone().fold(f64::NEG_INFINITY, f64::max),
            body_height_mean: mean(heights),
            mean_speed: mean(window.iter().map(|s| s.speed)),
            ipsilateral_overlaps,
            gait: String::new(),
        };
        m.gait = m.name().to_string();
        m
    }

    /// See [`GaitMetrics::steps_to_recovery`].
    #[cfg(not(target_arch = "wasm32"))]
    fn steps_to_recovery(
        trace: &Trace,
        swings: &[Vec<Swing>; 6],
        lifts: &[Vec<f64>; 6],
    ) -> Option<usize> {
        let steps = lifts.iter().map(|l| l.len()).min().unwrap_or(0);
        // The last moment anything abnormal happened: an ipsilateral overlap's later lift-off, or
        // a sample without support.
        let mut last_bad = f64::NEG_INFINITY;
        for leg in LegId::ALL {
            if let Some(c) = leg.caudal() {
                for a in &swings[leg.index()] {
                    for b in swings[c.index()]
                        .iter()
                        .filter(|b| b.lift_off < a.touchdown && a.lift_off < b.touchdown)
                    {
                        last_bad = last_bad.max(a.lift_off.max(b.lift_off));
                    }
                }
            }
        }
        if let Some(s) = trace.samples.iter().rev().find(|s| !s.supported) {
            last_bad = last_bad.max(s.t);
        }
        (1..steps).find(|&n| {
            let done = lifts.iter().map(|l| l[n - 1]).fold(0.0, f64::max);
            done > last_bad
        })
    }

    /// See [`GaitMetrics::contralateral_phase_error`].
    #[cfg(not(target_arch = "wasm32"))]
    fn contralateral_phase_error(lifts: &[Vec<f64>; 6], from: f64) -> f64 {
        let mut errors = Vec::new();
        for left in [LegId::L1, LegId::L2, LegId::L3] {
            let right = &lifts[left.contralateral().index()];
            for w in lifts[left.index()].windows(2).filter(|w| w[0] >= from) {
                if let Some(&t) = right.iter().find(|&&t| t >= w[0] && t < w[1]) {
                    errors.push(phase_distance((t - w[0]) / (w[1] - w[0]), 0.5));
                }
            }
        }
        mean(errors.into_iter())
    }

    /// See [`GaitMetrics::phase_scatter`].
    #[cfg(not(target_arch = "wasm32"))]
    fn phase_scatter(cycles: &[(f64, [Option<f64>; 6])], lost: &[bool; 6]) -> f64 {
        let sd = |i: usize| {
            let (mut s, mut c, mut n) = (0.0, 0.0, 0.0);
            for p in cycles.iter().filter_map(|(_, r)| r[i]) {
                let a = 2.0 * std::f64::consts::PI * p;
                s += libm::sin(a);
                c += libm::cos(a);
                n += 1.0;
            }
            if n < 2.0 {
                return 0.0;
            }
            let r = (f64::sqrt(s * s + c * c) / n).clamp(1e-12, 1.0);
            f64::sqrt(-2.0 * libm::log(r)) / (2.0 * std::f64::consts::PI)
        };
        mean(
            (0..6)
                .filter(|&i| i != REFERENCE_LEG.index() && !lost[i])
                .map(sd),
        )
    }

    /// See [`GaitMetrics::targeting_scatter`].
    #[cfg(not(target_arch = "wasm32"))]
    fn targeting_scatter(trace: &Trace, from: f64) -> f64 {
        let mut d = Vec::new();
        let mut foothold = [f64::NAN; 6];
        let mut k = 0;
        for e in &trace.events {
            // The samples up to the event give each leg's tarsus while it stands.
            while k < trace.samples.len() && trace.samples[k].t <= e.t {
                for (i, l) in trace.samples[k].legs.iter().enumerate() {
                    if l.contact {
                        foothold[i] = l.world[0];
                    }
                }
                k += 1;
            }
            if e.kind == EventKind::TouchDown
                && e.t >= from
                && let Some(r) = e.leg.rostral()
                && foothold[r.index()].is_finite()
            {
                d.push(e.world.x - foothold[r.index()]);
            }
        }
        let m = mean(d.iter().copied());
        f64::sqrt(mean(d.iter().map(|x| (x - m) * (x - m))))
    }

    /// The scenarios the accumulator's tests run: every preset, and random scenarios 100–111
    /// (holds, rough ground, random starts).
    #[cfg(not(target_arch = "wasm32"))]
    fn presets_and_random() -> Vec<crate::Scenario> {
        let mut scenarios: Vec<_> = crate::presets::PRESETS
            .iter()
            .map(|p| (p.scenario)())
            .collect();
        scenarios.extend((100..112).map(crate::presets::random));
        scenarios
    }

    /// The accumulator gives the measures of the whole-list definition, over the paper's
    /// presets and random scenarios (holds, rough ground, random starts), from several
    /// settling times, with the trace sampled at several intervals. (Natively only: it checks
    /// logic, not arithmetic, and takes a minute in the wasm test build.)
    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn the_accumulator_matches_the_definition() {
        let scenarios = presets_and_random();
        for (k, s) in scenarios.iter().enumerate() {
            let trace = Trace::record(s, [0.01, 0.05, 0.037][k % 3]).unwrap();
            for from in [0.0, 3.0, s.duration / 2.0] {
                let (a, b) = (GaitMetrics::compute(&trace, from), batch(&trace, from));
                let close = |x: f64, y: f64| x == y || (x - y).abs() <= 1e-12 * x.abs().max(1.0);
                let fields = |m: &GaitMetrics| {
                    let mut v = vec![
                        m.from,
                        m.to,
                        m.tcs,
                        m.swing_duration,
                        m.stance_duration,
                        m.period,
                    ];
                    v.extend(m.legs_in_swing);
                    v.extend([
                        m.min_stability_margin,
                        m.time_unsupported,
                        m.contralateral_phase_error,
                        m.phase_scatter,
                        m.targeting_scatter,
                        m.body_height_min,
                        m.body_height_max,
                        m.body_height_mean,
                        m.mean_speed,
                    ]);
                    for l in &m.legs {
                        v.extend([
                            l.swing_duration,
                            l.stance_duration,
                            l.period,
                            l.phase,
                            l.pep,
                            l.aep,
                        ]);
                    }
                    v
                };
                let (fa, fb) = (fields(&a), fields(&b));
                let what = format!("scenario {k}, from {from}: {a:?} vs {b:?}");
                assert!(fa.iter().zip(&fb).all(|(x, y)| close(*x, *y)), "{what}");
                assert_eq!(
                    (
                        a.max_legs_in_swing,
                        a.min_legs_in_contact,
                        a.ipsilateral_overlaps,
                        &a.gait,
                        a.support_losses,
                        a.load_holds,
                        a.steps_to_recovery,
                    ),
                    (
                        b.max_legs_in_swing,
                        b.min_legs_in_contact,
                        b.ipsilateral_overlaps,
                        &b.gait,
                        b.support_losses,
                        b.load_holds,
                        b.steps_to_recovery,
                    ),
                    "{what}"
                );
                let steps = |m: &GaitMetrics| m.legs.iter().map(|l| l.steps).collect::<Vec<_>>();
                assert_eq!(steps(&a), steps(&b), "{what}");
            }
        }
    }

    /// A run whose samples only the metrics read ([`crate::trace::Sample::for_least_margin`]:
    /// the fields they read, the stability margin exactly only where it may be the least)
    /// measures the same, bit for bit, as its recorded trace (every field of every sample),
    /// over the presets and random scenarios; and the margin such a sample carries is the
    /// exact one, or a lower bound above the floor and 0 (which some samples take).
    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn samples_for_the_metrics_measure_the_same() {
        use crate::simulation::Simulation;
        use crate::trace::{Sample, steps_per_sample};
        let scenarios = presets_and_random();
        let mut bounds = 0;
        for (k, s) in scenarios.iter().enumerate() {
            let from = (s.duration / 4.0).min(5.0);
            let recorded = GaitMetrics::compute(&Trace::record(s, 0.01).unwrap(), from);
            let mut sim = Simulation::new(s).unwrap();
            let every = steps_per_sample(s, 0.01);
            let mut acc = GaitAccumulator::new(from, every as f64 * s.dt);
            let mut take = |sim: &Simulation, acc: &mut GaitAccumulator| {
                let floor = acc.margin_floor(sim.t);
                let sample = Sample::for_least_margin(sim, floor);
                let exact = sim.stability_margin();
                let m = sample.stability_margin;
                if m != exact {
                    assert!(
                        m < exact && m > floor && m > 0.0,
                        "scenario {k}: {m} {exact}"
                    );
                    bounds += 1;
                }
                acc.sample(&sample);
            };
            take(&sim, &mut acc);
            while !sim.finished() {
                sim.step();
                acc.events(sim.events());
                if sim.step_index().is_multiple_of(every) {
                    take(&sim, &mut acc);
                }
            }
            let streamed = acc.finish();
            assert_eq!(
                format!("{streamed:?}"),
                format!("{recorded:?}"),
                "scenario {k}"
            );
        }
        assert!(bounds > 0);
    }
}
