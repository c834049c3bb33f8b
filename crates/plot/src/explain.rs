//! Why a leg switched when it did: asked of a lift-off or a touchdown on the step pattern, the
//! threshold in force at that moment and each rule path's part in it.
//!
//! A leg lifts off (ends its power stroke) when its tarsus reaches the shifted thPEP, or when
//! it reaches the end of its workspace; it touches down after its return stroke has reached the
//! shifted thAEP (or full extension) and the tarsus has come down onto the ground. The shifts
//! are the coordination rules' (see `carausius_sim::coordination`): rules 1 to 3 shift thPEP,
//! rule 4 (targeting) thAEP.
//!
//! A pure function over the samples and events of a run, so that the page, the CLI and the
//! tests ask the same question the same way.

use std::fmt;

use carausius_sim::coordination::{ACTING_SHIFT, PathId, PerPath};
use carausius_sim::step_generator::StepParams;
use carausius_sim::{EventKind, LegId, StepEvent};

/// Which switch of the step cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Switch {
    /// The end of the power stroke: the tarsus leaves the ground (PEP).
    LiftOff,
    /// The start of the power stroke: the tarsus lands (AEP).
    TouchDown,
}

/// What ended the stroke.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cause {
    /// The tarsus reached the threshold (thPEP for a lift-off, thAEP before a touchdown).
    Threshold,
    /// The leg reached the end of its workspace first.
    FullExtension,
}

/// The explanation of one lift-off or touchdown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Why {
    pub leg: LegId,
    pub switch: Switch,
    /// When the tarsus left or reached the ground, s.
    pub t: f64,
    /// When the stroke ended at its threshold, s: the lift-off itself, or for a touchdown the
    /// moment the return stroke reached thAEP.
    pub t_threshold: f64,
    pub cause: Cause,
    /// Tarsus x in the body frame at `t_threshold`, mm.
    pub x: f64,
    /// The threshold in force (thPEP for a lift-off, thAEP for a touchdown), body x, mm.
    pub threshold: f64,
    /// The threshold of the leg's step plan, before any shift, mm.
    pub unshifted: f64,
    /// Each rule path's shift of this threshold, mm, in the order of [`PathId::ALL`]
    /// (zero for the paths that move the other threshold).
    pub parts: PerPath<f64>,
    /// What the rules do not account for, mm: the leg's own step-to-step scatter (see
    /// `Scenario::variability`) and thPEP kept L/6 behind thAEP.
    pub rest: f64,
    /// How far the tarsus and a threshold that follows a neighbour's tarsus (rules 3 and 4)
    /// close in on each other in the time step that ended the stroke, mm: a threshold further
    /// beyond the tarsus than this was not reached but jumped past it.
    pub travel: f64,
    /// For a lift-off: when the leg's load first held it in stance in this power stroke
    /// (`EventKind::LoadHeld`: the other legs could not yet carry the body), s.
    pub load_held: Option<f64>,
}

impl Why {
    /// The rule paths acting, largest part first: (short key, shift mm).
    pub fn acting(&self) -> Vec<(&'static str, f64)> {
        let mut out: Vec<(&'static str, f64)> = PathId::ALL
            .iter()
            .zip(self.parts)
            .filter(|(_, v)| v.abs() > ACTING_SHIFT)
            .map(|(path, v)| (path.key(), v))
            .collect();
        carausius_sim::order::sort_by(&mut out, |a, b| b.1.abs().total_cmp(&a.1.abs()));
        out
    }
}

impl fmt::Display for Why {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = match self.switch {
            Switch::LiftOff => "thPEP",
            Switch::TouchDown => "thAEP",
        };
        match (self.switch, self.cause) {
            (Switch::LiftOff, Cause::Threshold) if self.jumped() => write!(
                f,
                "{} lifted off at {:.2} s: its {name} moved forward past the tarsus (at x = {:.1} mm) as the rules shifted it, before the tarsus got there.",
                self.leg, self.t, self.x
            )?,
            (Switch::LiftOff, Cause::Threshold) => write!(
                f,
                "{} lifted off at {:.2} s: its tarsus reached {name} at x = {:.1} mm.",
                self.leg, self.t, self.x
            )?,
            (Switch::TouchDown, Cause::Threshold) if self.jumped() => write!(
                f,
                "{} touched down at {:.2} s: its {name} moved back past the tarsus (at x = {:.1} mm) at {:.2} s as the rules shifted it, which ended the return stroke; then it came down onto the ground.",
                self.leg, self.t, self.x, self.t_threshold
            )?,
            (Switch::LiftOff, Cause::FullExtension) => write!(
                f,
                "{} lifted off at {:.2} s at full extension (x = {:.1} mm), before reaching {name}.",
                self.leg, self.t, self.x
            )?,
            (Switch::TouchDown, Cause::Threshold) => write!(
                f,
                "{} touched down at {:.2} s: its return stroke reached {name} at x = {:.1} mm at {:.2} s, then it came down onto the ground.",
                self.leg, self.t, self.x, self.t_threshold
            )?,
            (Switch::TouchDown, Cause::FullExtension) => write!(
                f,
                "{} touched down at {:.2} s: its return stroke ended at full extension (x = {:.1} mm) at {:.2} s.",
                self.leg, self.t, self.x, self.t_threshold
            )?,
        }
        if self.cause == Cause::Threshold {
            write!(
                f,
                " {name} {:.1} mm = unshifted {:.1}",
                self.threshold, self.unshifted
            )?;
            for (key, v) in self.acting() {
                write!(f, " {} rule {key} {:.1}", sign(v), v.abs())?;
            }
            if self.rest.abs() > ACTING_SHIFT {
                write!(
                    f,
                    " {} own scatter and limits {:.1}",
                    sign(self.rest),
                    self.rest.abs()
                )?;
            }
            f.write_str(".")?;
            if self.acting().is_empty() {
                f.write_str(" No rule moved it.")?;
            }
        }
        if let Some(t) = self.load_held {
            write!(
                f,
                " Its load held it on the ground from {t:.2} s: until then the other legs could not carry the body."
            )?;
        }
        Ok(())
    }
}

impl Why {
    /// The threshold moved past the tarsus (rather than the tarsus reaching it): thPEP ahead of
    /// it at a lift-off, thAEP behind it at the end of a return stroke.
    pub fn jumped(&self) -> bool {
        match self.switch {
            Switch::LiftOff => self.threshold - self.x > self.travel + 1e-9,
            Switch::TouchDown => self.x - self.threshold > self.travel + 1e-9,
        }
    }
}

fn sign(v: f64) -> char {
    if v < 0.0 { '−' } else { '+' }
}

/// The lift-off or touchdown of `leg` nearest to time `t` (within `within` s), explained from
/// the `events` of a run: the threshold in force and the rule paths' shifts are those of the
/// time step in which the stroke ended. None if no switch is that near.
pub fn why(
    events: &[StepEvent],
    step: &StepParams,
    dt: f64,
    leg: LegId,
    t: f64,
    within: f64,
) -> Option<Why> {
    let switch = |e: &StepEvent| match e.kind {
        EventKind::LiftOff | EventKind::ExtendedLiftOff => Some(Switch::LiftOff),
        EventKind::TouchDown => Some(Switch::TouchDown),
        _ => None,
    };
    let (at, event, sw) = events
        .iter()
        .enumerate()
        .filter(|(_, e)| e.leg == leg && (e.t - t).abs() <= within)
        .filter_map(|(k, e)| switch(e).map(|sw| (k, e, sw)))
        .min_by(|a, b| (a.1.t - t).abs().total_cmp(&(b.1.t - t).abs()))?;
    let plan = step.plan(leg.segment());
    // The event at the threshold: the lift-off itself, or the end of the return stroke that
    // came before the touchdown.
    let (end, cause, unshifted, paths) = match sw {
        Switch::LiftOff => {
            let cause = if event.kind == EventKind::LiftOff {
                Cause::Threshold
            } else {
                Cause::FullExtension
            };
            (event, cause, plan.pep, 0..6)
        }
        Switch::TouchDown => {
            let end = events[..at]
                .iter()
                .rev()
                .take_while(|e| !(e.leg == leg && switch(e) == Some(Switch::LiftOff)))
                .find(|e| e.leg == leg && e.kind == EventKind::AepReached)?;
            // At full extension the threshold is set to where the leg is.
            let cause = if end.threshold == end.pos.x {
                Cause::FullExtension
            } else {
                Cause::Threshold
            };
            (end, cause, plan.aep, 6..7)
        }
    };
    let mut parts = [0.0; 7];
    for k in paths {
        parts[k] = end.shifts[k];
    }
    let rest = end.threshold - unshifted - parts.iter().sum::<f64>();
    let load_held = match sw {
        Switch::LiftOff => events[..at]
            .iter()
            .rev()
            .filter(|e| e.leg == leg)
            .take_while(|e| e.kind != EventKind::TouchDown)
            .find(|e| e.kind == EventKind::LoadHeld)
            .map(|e| e.t),
        Switch::TouchDown => None,
    };
    Some(Why {
        travel: (end.vx.abs() + end.speed.abs()) * dt,
        load_held,
        leg,
        switch: sw,
        t: event.t,
        t_threshold: end.t,
        cause,
        x: end.pos.x,
        threshold: end.threshold,
        unshifted,
        parts,
        rest,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use carausius_sim::{Scenario, Trace};

    /// The words agree with the numbers: a tarsus said to reach its threshold is within a
    /// step's travel of it, and a threshold that jumped past the tarsus is said to have; over
    /// the default walk at three speeds, both happen.
    #[test]
    fn an_explanation_never_contradicts_its_numbers() {
        let (mut reached, mut jumped) = (0, 0);
        for speed in [20.0, 40.0, 80.0] {
            let s = Scenario {
                speed,
                duration: 12.0,
                ..Scenario::default()
            };
            let trace = run(&s);
            for e in trace
                .events
                .iter()
                .filter(|e| matches!(e.kind, EventKind::LiftOff | EventKind::TouchDown))
            {
                let Some(w) = why(&trace.events, &s.step, s.dt, e.leg, e.t, 0.0005) else {
                    continue;
                };
                if w.cause != Cause::Threshold {
                    continue;
                }
                let text = w.to_string();
                let gap = match w.switch {
                    Switch::LiftOff => w.threshold - w.x,
                    Switch::TouchDown => w.x - w.threshold,
                };
                if w.jumped() {
                    jumped += 1;
                    assert!(gap > w.travel, "{text}");
                    assert!(
                        text.contains("past the tarsus") && !text.contains("reached"),
                        "{text}"
                    );
                } else {
                    reached += 1;
                    assert!(text.contains("reached"), "{text}");
                    assert!(gap <= w.travel + 1e-9, "{text}");
                }
            }
        }
        assert!(
            reached > 50 && jumped > 10,
            "reached {reached}, jumped {jumped}"
        );
    }

    #[test]
    fn a_lift_off_held_back_by_load_says_so() {
        // Rule 1 off: legs are held in stance by their load (see `tests/rules.rs`).
        let mut s = Scenario {
            speed: 80.0,
            ..Scenario::default()
        };
        s.coordination.rule1.enabled = false;
        let trace = run(&s);
        let held: Vec<_> = trace
            .events
            .iter()
            .filter(|e| e.kind == EventKind::LoadHeld)
            .collect();
        assert!(!held.is_empty());
        for h in held {
            let lift = trace
                .events
                .iter()
                .find(|e| {
                    e.leg == h.leg
                        && e.t >= h.t
                        && matches!(e.kind, EventKind::LiftOff | EventKind::ExtendedLiftOff)
                })
                .expect("a held leg lifts later");
            let w = why(&trace.events, &s.step, s.dt, lift.leg, lift.t, 0.001).unwrap();
            assert_eq!(w.load_held, Some(h.t), "{w:?}");
            assert!(w.to_string().contains("Its load held it"), "{w}");
        }
        // Rule 1 on at 40 mm/s the load never holds a leg: no lift-off says so.
        let s = Scenario::default();
        let trace = run(&s);
        for e in &trace.events {
            if let Some(w) = why(&trace.events, &s.step, s.dt, e.leg, e.t, 0.001) {
                assert_eq!(w.load_held, None);
            }
        }
    }

    fn run(s: &Scenario) -> Trace {
        let mut s = s.clone();
        s.duration = 8.0;
        Trace::record(&s, 0.01).unwrap()
    }

    #[test]
    fn every_switch_is_explained_by_its_threshold_and_the_rules() {
        // Speeds and seeds across the range, noise-free and with the insect's scatter.
        let mut explained = 0;
        let mut limited = 0;
        for (k, speed) in [15.0, 35.0, 55.0, 75.0, 95.0].into_iter().enumerate() {
            for variability in [0.0, 1.0] {
                let s = Scenario {
                    speed,
                    seed: 100 + k as u64,
                    variability,
                    ..Scenario::default()
                };
                let trace = run(&s);
                for e in trace.events.iter().filter(|e| e.t > 1.0) {
                    let sw = match e.kind {
                        EventKind::LiftOff | EventKind::ExtendedLiftOff => Switch::LiftOff,
                        EventKind::TouchDown => Switch::TouchDown,
                        _ => continue,
                    };
                    // Asked a little after the switch, as a click would.
                    let w = why(&trace.events, &s.step, s.dt, e.leg, e.t + 0.004, 0.01)
                        .unwrap_or_else(|| panic!("{speed} mm/s: no explanation for {e:?}"));
                    assert_eq!((w.leg, w.switch, w.t), (e.leg, sw, e.t));
                    assert!(w.t_threshold <= w.t);
                    if w.cause == Cause::Threshold && sw == Switch::LiftOff {
                        // The tarsus is at or behind thPEP when it lifts.
                        assert!(w.x <= w.threshold + 1e-9, "{w:?}");
                    }
                    let sum: f64 = w.parts.iter().sum();
                    assert!((w.unshifted + sum + w.rest - w.threshold).abs() < 1e-9);
                    if variability == 0.0 && w.cause == Cause::Threshold {
                        // Noise-free, the rules account for the threshold exactly, except
                        // where thPEP is kept L/6 behind thAEP.
                        let plan = s.step.plan(e.leg.segment());
                        if w.rest.abs() > 1e-9 {
                            let end = trace
                                .events
                                .iter()
                                .find(|x| x.t == w.t_threshold && x.leg == e.leg)
                                .unwrap();
                            let aep = plan.aep + end.shifts[6];
                            let limit = aep - s.coordination.min_stance * plan.length();
                            assert!(sw == Switch::LiftOff && w.rest < 0.0, "{w:?}");
                            assert!((w.threshold - limit).abs() < 1e-9, "{w:?}");
                            limited += 1;
                        }
                    }
                    let text = w.to_string();
                    assert!(text.starts_with(e.leg.name()) && !text.contains("NaN"));
                    explained += 1;
                }
            }
        }
        assert!(explained > 1000, "{explained}");
        eprintln!(
            "{explained} switches explained; {limited} noise-free lift-offs at the L/6 limit"
        );
    }

    #[test]
    fn the_text_names_exactly_the_rules_that_acted() {
        // With the legs' variability (the default): noise-free at 40 mm/s rule 3 alone keeps
        // each side's order, and rule 1 never holds a lift-off back.
        let s = Scenario {
            speed: 40.0,
            ..Scenario::default()
        };
        let trace = run(&s);
        let mut by_rule = [0; PathId::COUNT];
        for e in trace.events.iter().filter(|e| e.kind == EventKind::LiftOff) {
            let w = why(&trace.events, &s.step, s.dt, e.leg, e.t, 0.0).unwrap();
            let text = w.to_string();
            for (k, key) in PathId::ALL.map(PathId::key).iter().enumerate() {
                let named = text.contains(&format!("rule {key} "));
                assert_eq!(named, w.parts[k].abs() > ACTING_SHIFT, "{key}: {text}");
                by_rule[k] += named as usize;
            }
            // thAEP's rule 4 has no part in a lift-off.
            assert_eq!(w.parts[6], 0.0);
        }
        // At 40 mm/s lift-offs are brought forward by rules 2 and 3 and now and then held back
        // by rule 1.
        for k in [0, 2, 4] {
            assert!(by_rule[k] > 0, "{by_rule:?}");
        }
        assert!(why(&trace.events, &s.step, s.dt, LegId::L1, 100.0, 0.5).is_none());
        assert!(why(&[], &s.step, s.dt, LegId::L1, 1.0, 0.5).is_none());
    }
}
