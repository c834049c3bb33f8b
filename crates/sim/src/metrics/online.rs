//! The measures of [`GaitMetrics`] taken while a run goes on, in memory that does not grow with
//! the run: each time step's events and each sample are folded into running sums, and only the
//! return strokes that a later measure can still need are kept (in steady walking a few per
//! leg; more only while some leg stays in one return stroke for long, e.g. while it is held).
//!
//! [`GaitMetrics::compute`] measures a recorded [`Trace`](crate::Trace) by feeding it through
//! the same accumulator, so a streamed run and a recorded one give the same figures.

use std::collections::VecDeque;

use super::{CircularMean, GaitMetrics, LegMetrics, REFERENCE_LEG, Swing, TRIPODS, phase_distance};
use crate::geometry::LegId;
use crate::simulation::{EventKind, StepEvent};
use crate::trace::Sample;

/// Running mean: the sum in arrival order, then one division.
#[derive(Clone, Copy, Debug, Default)]
struct Mean {
    sum: f64,
    n: usize,
}

impl Mean {
    fn add(&mut self, x: f64) {
        self.sum += x;
        self.n += 1;
    }

    fn value(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.sum / self.n as f64
        }
    }
}

/// One leg's running measures.
#[derive(Clone, Debug, Default)]
struct LegTally {
    swing: Mean,
    stance: Mean,
    period: Mean,
    phase: CircularMean,
    pep: Mean,
    aep: Mean,
    /// Lift-off of the open return stroke.
    open: Option<f64>,
    last_swing: Option<Swing>,
    last_lift_off: Option<f64>,
    /// First lift-off since the reference leg's last lift-off.
    first_lift_off: Option<f64>,
    /// Complete return strokes still needed by the overlap count or the TCS.
    recent: VecDeque<Swing>,
}

/// A complete return stroke counted in the legs-in-swing histogram: `a` is its clipped
/// lift-off; `opened` once its rising edge is swept.
#[derive(Clone, Copy, Debug)]
struct Counted {
    a: f64,
    b: f64,
    opened: bool,
}

/// Builds [`GaitMetrics`] over [from, last sample] from a run fed step by step.
#[derive(Clone, Debug)]
pub struct GaitAccumulator {
    from: f64,
    sample_interval: f64,
    now: f64,
    last_sample: Option<f64>,
    legs: [LegTally; 6],
    /// The legs lost, as the samples show them (state 0), a mask over `LegId::index`: the
    /// ipsilateral neighbours of the overlap count are those across their gap.
    lost: u8,
    cycle_start: Option<f64>,
    /// Return strokes done but not yet followed by a sample (a run's measures end at its last
    /// sample).
    unreleased: VecDeque<(LegId, Swing)>,
    // Legs-in-swing histogram: a sweep over the edges of complete return strokes.
    counted: Vec<Counted>,
    edges: Vec<(f64, i32)>,
    hist: [f64; 7],
    in_swing: i32,
    swept_to: f64,
    max_in_swing: usize,
    overlaps: usize,
    /// Per tripod: middle legs' return strokes waiting for the neighbours' next ones.
    waiting: [VecDeque<Swing>; 2],
    tcs: [Mean; 2],
    min_contacts: usize,
    min_margin: f64,
    unsupported_samples: usize,
    support_losses: usize,
    load_holds: usize,
    /// Steps to recovery: the last time anything abnormal happened (an ipsilateral overlap's
    /// later lift-off, a sample without support), how many steps every leg has made, and the
    /// step counts n with the time every leg had made n steps, later than that: the first (the
    /// answer unless something abnormal happens again) and those late enough to become it.
    last_bad: f64,
    lift_offs: [usize; 6],
    steps_done: usize,
    recovery: VecDeque<(usize, f64)>,
    height_min: f64,
    height_max: f64,
    height: Mean,
    speed: Mean,
    /// Contralateral phase error, per segment: the left leg's last lift-off, the right leg's
    /// first since, and the errors so far.
    left_lift_off: [Option<f64>; 3],
    right_first: [Option<f64>; 3],
    contralateral: [Mean; 3],
    /// Targeting: each leg's last foothold (world x while in contact, from the samples) and the
    /// running mean and sum of squares (Welford) of caudal touchdowns minus rostral footholds.
    foothold: [f64; 6],
    targeting: (usize, f64, f64),
    buf: Vec<StepEvent>,
}

impl GaitAccumulator {
    /// Measures from `from` s on, of a run sampled every `sample_interval` s.
    pub fn new(from: f64, sample_interval: f64) -> GaitAccumulator {
        GaitAccumulator {
            from,
            sample_interval,
            now: f64::NEG_INFINITY,
            last_sample: None,
            legs: Default::default(),
            lost: 0,
            cycle_start: None,
            unreleased: VecDeque::new(),
            counted: Vec::new(),
            edges: Vec::new(),
            hist: [0.0; 7],
            in_swing: 0,
            swept_to: from,
            max_in_swing: 0,
            overlaps: 0,
            waiting: Default::default(),
            tcs: [Mean::default(); 2],
            min_contacts: 6,
            min_margin: f64::INFINITY,
            unsupported_samples: 0,
            support_losses: 0,
            load_holds: 0,
            last_bad: f64::NEG_INFINITY,
            lift_offs: [0; 6],
            steps_done: 0,
            recovery: VecDeque::new(),
            height_min: f64::INFINITY,
            height_max: f64::NEG_INFINITY,
            height: Mean::default(),
            speed: Mean::default(),
            left_lift_off: [None; 3],
            right_first: [None; 3],
            contralateral: [Mean::default(); 3],
            foothold: [f64::NAN; 6],
            targeting: (0, 0.0, 0.0),
            buf: Vec::new(),
        }
    }

    /// The events of one time step (all at one time, after the samples before it).
    pub fn events<'a>(&mut self, events: impl IntoIterator<Item = &'a StepEvent>) {
        let mut events = events.into_iter().peekable();
        if events.peek().is_none() {
            // Most steps have no events; nothing changed since the last pruning.
            return;
        }
        let mut buf = std::mem::take(&mut self.buf);
        buf.clear();
        buf.extend(events);
        let is_lift =
            |e: &StepEvent| matches!(e.kind, EventKind::LiftOff | EventKind::ExtendedLiftOff);
        // The reference leg's lift-off opens a new cycle before the other legs' lift-offs of the
        // same instant are placed in it.
        for e in buf.iter().filter(|e| is_lift(e)) {
            if e.leg == REFERENCE_LEG {
                self.cycle(e.t);
            }
            if e.leg.index() < 3 {
                self.left_cycle(e.leg.index(), e.t);
            }
        }
        for e in &buf {
            self.now = self.now.max(e.t);
            self.event(e);
        }
        self.buf = buf;
        self.prune();
    }

    /// One sample, in time order with the events.
    pub fn sample(&mut self, s: &Sample) {
        self.now = self.now.max(s.t);
        self.last_sample = Some(s.t);
        let kept = (self.unreleased.len(), self.recovery.len());
        self.release(s.t);
        if !s.supported {
            self.bad(s.t);
        }
        for (i, l) in s.legs.iter().enumerate() {
            self.lost |= ((l.state == 0) as u8) << i;
        }
        for (f, l) in self.foothold.iter_mut().zip(&s.legs) {
            if l.contact {
                *f = l.world[0];
            }
        }
        if s.t >= self.from {
            self.unsupported_samples += !s.supported as usize;
            self.min_contacts = self.min_contacts.min(s.contacts());
            self.min_margin = self.min_margin.min(s.stability_margin);
            self.height_min = self.height_min.min(s.body_z);
            self.height_max = self.height_max.max(s.body_z);
            self.height.add(s.body_z);
            self.speed.add(s.speed);
        }
        let open = self.legs.iter().filter_map(|l| l.open).fold(s.t, f64::min);
        self.sweep(open, None);
        // What `prune` reads is as it left it (it ran after the last events or sample, and
        // prunes to a fixed point) unless a stroke was released or a step count dropped here,
        // or no leg is in a return stroke (then its bound is the time, which moved on).
        if open == s.t || (self.unreleased.len(), self.recovery.len()) != kept {
            self.prune();
        }
    }

    /// The least stability margin a sample taken at `t` can change: where the sample's margin
    /// is above this, only its being above is read (see [`Sample::for_least_margin`]). Before
    /// the window no margin is read.
    pub fn margin_floor(&self, t: f64) -> f64 {
        if t >= self.from {
            self.min_margin
        } else {
            f64::NEG_INFINITY
        }
    }

    /// The measures over [from, last sample].
    pub fn finish(mut self) -> GaitMetrics {
        let (from, to) = (self.from, self.last_sample.unwrap_or(0.0));
        self.release(to);
        self.unreleased.clear();
        self.sweep(f64::INFINITY, Some(to));
        self.hist[self.in_swing.clamp(0, 6) as usize] += to - self.swept_to;
        let span = (to - from).max(1e-12);
        for t in 0..2 {
            while let Some(s) = self.waiting[t].pop_front() {
                self.tripod(t, s, true);
            }
        }
        let legs: Vec<LegMetrics> = LegId::ALL
            .iter()
            .map(|&leg| {
                let l = &self.legs[leg.index()];
                LegMetrics {
                    leg,
                    lost: self.lost & (1 << leg.index()) != 0,
                    steps: l.swing.n,
                    swing_duration: l.swing.value(),
                    stance_duration: l.stance.value(),
                    period: l.period.value(),
                    phase: l.phase.value().unwrap_or(0.0),
                    pep: l.pep.value(),
                    aep: l.aep.value(),
                }
            })
            .collect();
        let mean_of = |f: fn(&LegMetrics) -> f64| {
            let mut m = Mean::default();
            legs.iter().filter(|l| !l.lost).for_each(|l| m.add(f(l)));
            m.value()
        };
        let pooled = |m: &[Mean]| Mean {
            sum: m.iter().map(|m| m.sum).sum(),
            n: m.iter().map(|m| m.n).sum(),
        };
        let tcs = pooled(&self.tcs);
        let mut phase_scatter = Mean::default();
        for (i, l) in self.legs.iter().enumerate() {
            if i != REFERENCE_LEG.index() && self.lost & (1 << i) == 0 {
                phase_scatter.add(l.phase.circular_sd());
            }
        }
        let (n, _, m2) = self.targeting;
        let targeting_scatter = if n == 0 {
            0.0
        } else {
            f64::sqrt(m2 / n as f64)
        };
        let mut m = GaitMetrics {
            from,
            to,
            swing_duration: mean_of(|l| l.swing_duration),
            stance_duration: mean_of(|l| l.stance_duration),
            period: mean_of(|l| l.period),
            legs,
            tcs: tcs.value(),
            legs_in_swing: self.hist.map(|h| h / span),
            max_legs_in_swing: self.max_in_swing,
            min_legs_in_contact: self.min_contacts,
            min_stability_margin: self.min_margin,
            contralateral_phase_error: pooled(&self.contralateral).value(),
            phase_scatter: phase_scatter.value(),
            targeting_scatter,
            time_unsupported: self.unsupported_samples as f64 * self.sample_interval,
            support_losses: self.support_losses,
            load_holds: self.load_holds,
            steps_to_recovery: self
                .recovery
                .front()
                .filter(|&&(n, _)| n < self.steps_done)
                .map(|&(n, _)| n),
            body_height_min: self.height_min,
            body_height_max: self.height_max,
            body_height_mean: self.height.value(),
            mean_speed: self.speed.value(),
            ipsilateral_overlaps: self.overlaps,
            gait: String::new(),
        };
        m.gait = m.name().to_string();
        m
    }

    /// The reference leg lifted off at `t`: the cycle since its last lift-off is complete.
    fn cycle(&mut self, t: f64) {
        if let Some(t0) = self.cycle_start.filter(|&t0| t0 >= self.from) {
            for l in &mut self.legs {
                if let Some(lift) = l.first_lift_off.filter(|&x| x < t) {
                    l.phase.add((lift - t0) / (t - t0));
                }
            }
        }
        for l in &mut self.legs {
            l.first_lift_off = l.first_lift_off.filter(|&x| x >= t);
        }
        self.cycle_start = Some(t);
    }

    /// The left leg of segment `k` lifted off at `t`: where in its step cycle since its last
    /// lift-off the right leg lifted off.
    fn left_cycle(&mut self, k: usize, t: f64) {
        if let Some(t0) = self.left_lift_off[k].filter(|&t0| t0 >= self.from)
            && let Some(r) = self.right_first[k].filter(|&r| r < t)
        {
            self.contralateral[k].add(phase_distance((r - t0) / (t - t0), 0.5));
        }
        self.right_first[k] = self.right_first[k].filter(|&r| r >= t);
        self.left_lift_off[k] = Some(t);
    }

    fn event(&mut self, e: &StepEvent) {
        let from = self.from;
        let i = e.leg.index();
        let l = &mut self.legs[i];
        match e.kind {
            EventKind::LiftOff | EventKind::ExtendedLiftOff => {
                if e.kind == EventKind::LiftOff && e.t >= from {
                    l.pep.add(e.pos.x);
                }
                if let Some(p) = l.last_lift_off.filter(|&p| p >= from) {
                    l.period.add(e.t - p);
                }
                l.last_lift_off = Some(e.t);
                l.first_lift_off.get_or_insert(e.t);
                l.open = Some(e.t);
                if i >= 3 {
                    self.right_first[i - 3].get_or_insert(e.t);
                }
                self.lift_offs[i] += 1;
                let steps = self.lift_offs.iter().copied().min().unwrap_or(0);
                if steps > self.steps_done {
                    // Every leg has now made `steps` steps.
                    self.steps_done = steps;
                    if e.t > self.last_bad {
                        self.recovery.push_back((steps, e.t));
                    }
                }
            }
            EventKind::SupportLost if e.t >= from => self.support_losses += 1,
            EventKind::LoadHeld if e.t >= from => self.load_holds += 1,
            EventKind::TouchDown => {
                if e.t >= from {
                    l.aep.add(e.pos.x);
                    if let Some(r) = e.leg.rostral()
                        && self.foothold[r.index()].is_finite()
                    {
                        let d = e.world.x - self.foothold[r.index()];
                        let (n, mean, m2) = &mut self.targeting;
                        *n += 1;
                        let delta = d - *mean;
                        *mean += delta / *n as f64;
                        *m2 += delta * (d - *mean);
                    }
                }
                if let Some(lift_off) = l.open.take() {
                    self.complete(
                        e.leg,
                        Swing {
                            lift_off,
                            touchdown: e.t,
                        },
                    );
                }
            }
            _ => {}
        }
    }

    /// A return stroke of `leg` is complete.
    fn complete(&mut self, leg: LegId, s: Swing) {
        let from = self.from;
        let l = &mut self.legs[leg.index()];
        if let Some(prev) = l.last_swing.filter(|p| p.touchdown >= from) {
            l.stance.add(s.lift_off - prev.touchdown);
        }
        l.last_swing = Some(s);
        // Ipsilateral overlaps: each pair found when its later stroke is complete; counted
        // when the rostral stroke is in the window, abnormal wherever it is.
        let overlap = |a: &Swing, b: &Swing| b.lift_off < a.touchdown && a.lift_off < b.touchdown;
        let mut bad = f64::NEG_INFINITY;
        let mut pair = |a: &Swing, b: &Swing, n: &mut usize| {
            if overlap(a, b) {
                bad = bad.max(a.lift_off.max(b.lift_off));
                *n += (a.lift_off >= from) as usize;
            }
        };
        let mut n = 0;
        let lost = self.lost;
        let across = |next: fn(LegId) -> Option<LegId>| {
            next(leg).and_then(|l| {
                if lost & (1 << l.index()) != 0 {
                    next(l)
                } else {
                    Some(l)
                }
            })
        };
        if let Some(c) = across(LegId::caudal) {
            self.legs[c.index()]
                .recent
                .iter()
                .for_each(|b| pair(&s, b, &mut n));
        }
        if let Some(r) = across(LegId::rostral) {
            self.legs[r.index()]
                .recent
                .iter()
                .for_each(|a| pair(a, &s, &mut n));
        }
        self.overlaps += n;
        self.bad(bad);
        self.legs[leg.index()].recent.push_back(s);
        let a = s.lift_off.max(from);
        if s.touchdown > a {
            self.counted.push(Counted {
                a,
                b: s.touchdown,
                opened: false,
            });
        }
        self.unreleased.push_back((leg, s));
        self.resolve();
    }

    /// Something abnormal happened at `t`: recovery starts after it.
    fn bad(&mut self, t: f64) {
        self.last_bad = self.last_bad.max(t);
        while self
            .recovery
            .front()
            .is_some_and(|&(_, d)| d <= self.last_bad)
        {
            self.recovery.pop_front();
        }
    }

    /// Strokes done by a sample at `t` count in the window.
    fn release(&mut self, t: f64) {
        let mut waiting = false;
        while let Some(&(leg, s)) = self.unreleased.front() {
            if s.touchdown > t {
                break;
            }
            self.unreleased.pop_front();
            if s.lift_off >= self.from {
                self.legs[leg.index()].swing.add(s.duration());
                if let Some(t) = TRIPODS.iter().position(|g| g[1] == leg) {
                    self.waiting[t].push_back(s);
                    waiting = true;
                }
            }
        }
        // The waiting strokes were resolved as far as they can be when the last stroke came
        // (`complete`); only a stroke new among them can change that.
        if waiting {
            self.resolve();
        }
    }

    /// Sweeps the legs-in-swing histogram over the edges before `until`, or over all edges
    /// clipped to the window's end `to`.
    fn sweep(&mut self, until: f64, to: Option<f64>) {
        let mut edges = std::mem::take(&mut self.edges);
        edges.clear();
        self.counted.retain_mut(|c| {
            let b = to.map_or(c.b, |to| c.b.min(to));
            if b <= c.a {
                return false;
            }
            if !c.opened && c.a < until {
                edges.push((c.a, 1));
                c.opened = true;
            }
            if b < until {
                edges.push((b, -1));
                return false;
            }
            true
        });
        // By time, ends before starts: an insertion sort, for the few edges of a sample as fast
        // as the standard sort and about 1.7 KB less of the page's download (BENCHMARKS.md).
        // Edges that compare equal are equal, so the order is the standard sort's.
        let after =
            |x: &(f64, i32), y: &(f64, i32)| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).is_gt();
        for k in 1..edges.len() {
            let mut j = k;
            while j > 0 && after(&edges[j - 1], &edges[j]) {
                edges.swap(j - 1, j);
                j -= 1;
            }
        }
        for &(t, d) in &edges {
            self.hist[self.in_swing.clamp(0, 6) as usize] += t - self.swept_to;
            self.swept_to = t;
            self.in_swing += d;
            self.max_in_swing = self.max_in_swing.max(self.in_swing.max(0) as usize);
        }
        self.edges = edges;
    }

    /// TCS of the waiting middle-leg strokes whose neighbours' nearest strokes are known.
    fn resolve(&mut self) {
        for t in 0..2 {
            while let Some(&s) = self.waiting[t].front() {
                if !self.tripod(t, s, false) {
                    break;
                }
                self.waiting[t].pop_front();
            }
        }
    }

    /// The TCS of middle-leg stroke `s` of tripod `t`; false while a neighbour's nearest
    /// stroke may still come (unless `last`).
    fn tripod(&mut self, t: usize, s: Swing, last: bool) -> bool {
        let [a, _, b] = TRIPODS[t];
        let nearest = |leg: LegId| -> Option<Option<Swing>> {
            let recent = &self.legs[leg.index()].recent;
            let next = recent.iter().position(|x| x.mid() > s.mid());
            if next.is_none() && !last {
                return None;
            }
            let before = next.map_or(recent.len(), |n| n).checked_sub(1);
            let (p, q) = (before.map(|i| recent[i]), next.map(|i| recent[i]));
            Some(match (p, q) {
                (Some(p), Some(q)) => {
                    let d = |x: Swing| (x.mid() - s.mid()).abs();
                    Some(if d(p).total_cmp(&d(q)).is_le() { p } else { q })
                }
                (p, q) => p.or(q),
            })
        };
        let (Some(x), Some(y)) = (nearest(a), nearest(b)) else {
            return false;
        };
        if let (Some(x), Some(y)) = (x, y) {
            self.tcs[t].add(super::tripod_overlap([x, s, y]));
        }
        true
    }

    /// Forgets the complete strokes that no later measure can need.
    fn prune(&mut self) {
        let open = self
            .legs
            .iter()
            .filter_map(|l| l.open)
            .fold(self.now, f64::min);
        let waiting = self
            .waiting
            .iter()
            .flatten()
            .chain(self.unreleased.iter().map(|(_, s)| s))
            .map(Swing::mid)
            .fold(open, f64::min);
        // Anything abnormal yet to be found happens at `open` or later, so of the step counts
        // reached before that only the first can still be the answer.
        while self.recovery.len() >= 2 && self.recovery[1].1 <= open {
            self.recovery.remove(1);
        }
        for l in &mut self.legs {
            // A stroke is kept while a later stroke of a neighbour may overlap it, and while it
            // may be the nearest to a middle leg's stroke yet to be measured.
            while l.recent.len() >= 2
                && l.recent[0].touchdown <= open
                && l.recent[1].mid() <= waiting
            {
                l.recent.pop_front();
            }
        }
    }
}
