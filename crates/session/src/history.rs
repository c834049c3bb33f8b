//! Going back through the run: the session keeps the samples of at least the last
//! [`HISTORY`] seconds (the recorder's window) and, to pose the insect at any
//! moment of them, a snapshot of the whole simulation every [`SNAPSHOT_EVERY`] seconds. The
//! model is deterministic, so the state at a past moment is the nearest snapshot before it
//! stepped on to that moment, with the interventions made since: the same bits as the live run
//! had then.
//!
//! Scrubbing shows such a moment (paused): the 3D view and every plot show the window ending
//! there. From there the user goes on (the run restored to that moment, the interventions
//! after it dropped from the timeline, so the link replays the new run exactly) or returns to
//! the live run's end, which was left as it was.

use std::collections::VecDeque;

use carausius_sim::Simulation;

use crate::{Command, HISTORY, HISTORY_SNAPSHOTS, Session};

/// Simulated time between two snapshots, s: a moment is at most this far from a snapshot, so
/// showing it costs at most this much simulation (about a millisecond).
pub const SNAPSHOT_EVERY: f64 = 1.0;

/// Seconds an arrow key moves the moment shown on the timeline, and with Shift.
pub const KEY_STEP: f64 = 0.1;
pub const KEY_STEP_SHIFT: f64 = 1.0;
/// Seconds Page Up and Page Down move it.
pub const KEY_PAGE: f64 = 5.0;

/// Snapshots of the run, oldest first, every [`SNAPSHOT_EVERY`] s of the history kept.
#[derive(Clone, Debug)]
pub(crate) struct Snapshots {
    sims: VecDeque<Simulation>,
    /// Time steps between two snapshots.
    every: u64,
}

impl Snapshots {
    /// The snapshots of a run starting with `sim`.
    pub(crate) fn new(sim: &Simulation) -> Snapshots {
        let every = (crate::libm_round(SNAPSHOT_EVERY / sim.settings().dt)).max(1);
        let mut sims = VecDeque::with_capacity(HISTORY_SNAPSHOTS);
        sims.push_back(sim.clone());
        Snapshots { sims, every }
    }

    /// Time steps from `sim` to the next snapshot due.
    pub(crate) fn steps_to_next(&self, sim: &Simulation) -> u64 {
        let last = self.sims.back().map_or(0, |s| s.step_index());
        (last + self.every).saturating_sub(sim.step_index()).max(1)
    }

    /// Takes a snapshot of `sim` if one is due, and drops those no longer needed for a moment
    /// at or after `kept_from` (the oldest sample kept): one at or before it stays.
    pub(crate) fn take(&mut self, sim: &Simulation, kept_from: f64) {
        let last = self.sims.back().map_or(0, |s| s.step_index());
        if sim.step_index() >= last + self.every {
            self.sims.push_back(sim.clone());
        }
        while self.sims.len() > 1 && self.sims[1].t <= kept_from {
            self.sims.pop_front();
        }
    }

    /// Drops the snapshots after step `step` (the run goes on from there otherwise).
    pub(crate) fn drop_after(&mut self, step: u64) {
        while self.sims.len() > 1 && self.sims.back().is_some_and(|s| s.step_index() > step) {
            self.sims.pop_back();
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.sims.len()
    }

    /// The state of the run `live` at time step `step` (at or before `live`'s, and at or
    /// after the oldest snapshot): the nearest snapshot before it, with `live`'s interventions
    /// made since, stepped on to it. `near`, a state of the same run at or before `step`, is
    /// stepped on instead where it is nearer (a drag along the timeline).
    pub(crate) fn replay(
        &self,
        live: &Simulation,
        step: u64,
        near: Option<Simulation>,
    ) -> Simulation {
        let i = self
            .sims
            .iter()
            .rposition(|s| s.step_index() <= step)
            .unwrap_or(0);
        let snapshot = &self.sims[i];
        let mut sim = match near {
            Some(n) if n.step_index() <= step && n.step_index() >= snapshot.step_index() => n,
            _ => {
                let mut sim = snapshot.clone();
                let applied = sim.interventions_applied();
                let future = live.scenario().timeline.get(applied..).unwrap_or(&[]);
                sim.set_future(future.iter().copied());
                sim
            }
        };
        while sim.step_index() < step {
            sim.step();
        }
        sim
    }

    /// Bytes the snapshots hold (their own size; the few vectors inside each are small).
    pub(crate) fn bytes(&self) -> usize {
        self.sims.capacity() * std::mem::size_of::<Simulation>()
            + self
                .sims
                .iter()
                .map(|s| {
                    s.scenario().timeline.capacity()
                        * std::mem::size_of::<carausius_sim::Intervention>()
                })
                .sum::<usize>()
    }
}

/// A moment of the past on screen.
#[derive(Clone, Debug)]
pub(crate) struct Scrub {
    /// The run's state at the moment shown.
    pub(crate) sim: Simulation,
    /// Whether the clock was playing before scrubbing began.
    pub(crate) was_playing: bool,
}

impl Session {
    /// The simulated time on screen: the moment scrubbed to, or the live run's.
    pub fn shown_time(&self) -> f64 {
        self.shown().t
    }

    /// The run as it is on screen: at the moment scrubbed to, or live.
    pub fn shown(&self) -> &Simulation {
        self.scrub.as_ref().map_or(self.sim(), |s| &s.sim)
    }

    /// Viewing a moment of the past.
    pub fn scrubbing(&self) -> bool {
        self.scrub.is_some()
    }

    /// The moments one can scrub to, s: from the oldest sample kept to the live run's time.
    pub fn history_range(&self) -> (f64, f64) {
        let first = self.history().samples.first().map_or(0.0, |s| s.t);
        (first, self.sim().t)
    }

    /// Bytes the history holds: its samples, events and snapshots (the capacity reserved).
    pub fn history_bytes(&self) -> usize {
        let trace = self.history();
        trace.samples.capacity() * std::mem::size_of::<carausius_sim::Sample>()
            + trace.events.capacity() * std::mem::size_of::<carausius_sim::StepEvent>()
            + self.snapshots.bytes()
    }

    /// Snapshots held now (one a simulated second of the history, and one before it).
    pub fn snapshots(&self) -> usize {
        self.snapshots.len()
    }

    /// The command of a key pressed on the timeline (a slider over the history): the arrow
    /// keys move the moment shown by [`KEY_STEP`] s (with Shift by [`KEY_STEP_SHIFT`] s), Page
    /// Up and Down by [`KEY_PAGE`] s, Home and End go to the oldest moment kept and to the live
    /// end. None for any other key.
    pub fn scrub_key(&self, key: &str, shift: bool) -> Option<Command> {
        let (first, last) = self.history_range();
        let by = if shift { KEY_STEP_SHIFT } else { KEY_STEP };
        let t = self.shown_time();
        let t = match key {
            "ArrowLeft" | "ArrowDown" => t - by,
            "ArrowRight" | "ArrowUp" => t + by,
            "PageDown" => t - KEY_PAGE,
            "PageUp" => t + KEY_PAGE,
            "Home" => first,
            "End" => last,
            _ => return None,
        };
        Some(Command::Scrub {
            t: t.clamp(first, last),
        })
    }

    /// The timeline as a slider, in words: the moment shown, and whether it is the live one.
    pub fn history_text(&self) -> String {
        let (first, last) = self.history_range();
        match &self.scrub {
            Some(s) => format!(
                "t = {:.2} s, viewing the past ({first:.0} to {last:.2} s kept)",
                s.sim.t
            ),
            None => format!("t = {last:.2} s, live ({first:.0} to {last:.2} s kept)"),
        }
    }

    /// Shows the moment `t` (to the nearest sample, within the history kept), paused.
    pub(crate) fn scrub_to(&mut self, t: f64) {
        let (first, last) = self.history_range();
        if !t.is_finite() {
            let shown = self.shown_time();
            self.status = format!("no moment t = {t} s: still viewing t = {shown:.2} s");
            return;
        }
        let dt = self.sim().settings().dt;
        let every = self.history().sample_interval;
        // To the nearest sample, then within the history (its ends are samples or the live
        // run's time).
        let nearest = crate::libm_round(t.max(0.0) / every) as f64 * every;
        let step = crate::libm_round(nearest.clamp(first, last) / dt);
        let (near, was_playing) = match self.scrub.take() {
            Some(s) => (Some(s.sim), s.was_playing),
            None => (None, self.clock.playing),
        };
        let sim = self.snapshots.replay(self.sim(), step, near);
        self.scrub = Some(Scrub { sim, was_playing });
        self.clock.playing = false;
        let shown = self.shown_time();
        self.status = if t < first - every / 2.0 {
            format!(
                "only the last {HISTORY:.0} s are kept: viewing t = {shown:.2} s, the oldest (paused)"
            )
        } else if t > last + every / 2.0 {
            format!(
                "t = {t:.2} s has not happened yet: viewing t = {shown:.2} s, the live end (paused)"
            )
        } else {
            format!("Viewing t = {shown:.2} s (paused)")
        };
        self.update_metrics();
    }

    /// Goes on from the moment shown (see [`Command::GoOn`]).
    pub(crate) fn go_on(&mut self) {
        let Some(Scrub { mut sim, .. }) = self.scrub.take() else {
            return;
        };
        let step = sim.step_index();
        let dt = sim.settings().dt;
        let future: Vec<_> = sim.future().to_vec();
        let kept: Vec<_> = future
            .iter()
            .copied()
            .filter(|e| e.step_index(dt) <= step)
            .collect();
        let dropped = future.len() - kept.len();
        sim.set_future(kept);
        let lost = self.sim().t - sim.t;
        self.snapshots.drop_after(step);
        self.recorder.rewind(sim);
        self.owed = 0.0;
        self.applied = self.sim().interventions_applied();
        if dropped > 0 {
            self.changed();
        } else {
            self.revision += 1;
        }
        self.status = match dropped {
            0 => format!(
                "going on from t = {:.2} s: the {lost:.2} s that followed are replaced by a new run",
                self.sim().t
            ),
            n => format!(
                "going on from t = {:.2} s: the {lost:.2} s that followed are replaced by a new run, without the {n} later change{} you made",
                self.sim().t,
                if n == 1 { "" } else { "s" }
            ),
        };
        self.update_metrics();
    }

    /// Back to the live run's end, playing or not.
    pub(crate) fn live(&mut self, playing: bool) {
        self.scrub = None;
        self.clock.playing = playing;
        self.status = format!("back to live at t = {:.2} s", self.sim().t);
        self.update_metrics();
    }
}
