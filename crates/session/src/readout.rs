//! "Since you changed it": what a rule path switched off (or back on) does, told in the measure
//! its loss shows in (the table of `tests/rules.rs` and docs/testing.md), over the seconds before the
//! change and since, over the 3D view's lower edge; with the counts of what the step pattern marks
//! (legs held by their load, support lost) and of ipsilateral neighbours swinging together.
//! Read off the experiment's timeline, so a link that switches a rule replays its readout too.

use carausius_sim::coordination::{PerPath, path_keys};

use crate::notes::capitalised;
use carausius_sim::{Change, GaitMetrics, Intervention, Trace};

/// The measure a rule path's loss shows in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measure {
    /// Lift-offs held back by the load condition (the rule's work taken over).
    LoadHolds,
    /// How much the legs' phases wander from step to step.
    PhaseScatter,
    /// How far the two sides are from alternating.
    ContralateralError,
    /// How far touchdowns land from where the leg in front stands, mm.
    TargetingScatter,
}

impl Measure {
    fn of(self, m: &GaitMetrics) -> f64 {
        match self {
            Measure::LoadHolds => m.load_holds as f64,
            Measure::PhaseScatter => m.phase_scatter,
            Measure::ContralateralError => m.contralateral_phase_error,
            Measure::TargetingScatter => m.targeting_scatter,
        }
    }

    /// The measure in words.
    fn name(self) -> &'static str {
        match self {
            Measure::LoadHolds => "lift-offs held back by the leg's load",
            Measure::PhaseScatter => "how much the legs' step timing wanders (phase scatter)",
            Measure::ContralateralError => {
                "how far left and right are from alternating (0 alternating, 0.5 together)"
            }
            Measure::TargetingScatter => {
                "how far touchdowns land from where the leg in front stands (scatter, mm)"
            }
        }
    }

    fn text(self, v: f64) -> String {
        match self {
            Measure::LoadHolds => format!("{v:.0}"),
            Measure::TargetingScatter => format!("{v:.2}"),
            _ => format!("{v:.3}"),
        }
    }
}

/// What each rule path does, the measure its loss shows in, and the walking speed at which that
/// shows most clearly within 10 s, mm/s, in the order of `PathId::ALL`. The speeds were chosen on seeds
/// 0–9 at 20, 40 and 80 mm/s (rule 3 also at 10, 15 and 30) and are tested on seeds 100–119
/// (rule 3 on 200–219; see `docs/readout.md`).
pub const ROLES: PerPath<(&str, Measure, f64)> = [
    (
        "keeps a leg on the ground while the leg behind it swings",
        Measure::LoadHolds,
        20.0,
    ),
    (
        "keeps a leg on the ground while the leg beside it swings",
        Measure::LoadHolds,
        20.0,
    ),
    (
        "urges a leg to lift when the leg behind it has just landed, which holds the wave steady",
        Measure::PhaseScatter,
        20.0,
    ),
    (
        "urges a leg to lift when the leg beside it has just landed, which keeps the sides alternating",
        Measure::ContralateralError,
        80.0,
    ),
    (
        "urges a leg to lift when the leg in front is far back, so that it lands where that one stands",
        Measure::TargetingScatter,
        15.0,
    ),
    (
        "urges a leg to lift when the leg beside it is far back, which keeps the sides alternating",
        Measure::ContralateralError,
        20.0,
    ),
    (
        "aims a swinging leg at where the leg in front stands",
        Measure::TargetingScatter,
        40.0,
    ),
];

/// Seconds compared before the change, at most.
pub const BEFORE: f64 = 10.0;
/// Seconds of walking after the change before the measures are compared.
pub const SETTLE: f64 = 2.0;

/// The part of `history` from `t0` to `t1` s.
fn part(history: &Trace, t0: f64, t1: f64) -> Trace {
    let mut t = history.since(t0);
    t.samples.retain(|s| s.t <= t1);
    t.events.retain(|e| e.t < t1);
    t
}

/// The readout at time `now` of the last rule change on `timeline` at or before it, measured
/// in `history` (the kept seconds of the run); None if no rule path was switched.
pub fn readout(history: &Trace, timeline: &[Intervention], now: f64) -> Option<String> {
    let (tc, paths, on) = timeline.iter().rev().find_map(|e| match e.change {
        Change::Off { paths } if e.t <= now => Some((e.t, paths, false)),
        Change::On { paths } if e.t <= now => Some((e.t, paths, true)),
        _ => None,
    })?;
    let keys = path_keys(paths);
    let first = paths.iter().position(|p| *p)?;
    let (does, measure, clearest) = ROLES[first];
    let mut out = format!(
        "Since rule {} went {} at {tc:.1} s: rule {} {does}.",
        keys.join(", "),
        if on { "back on" } else { "off" },
        keys[0]
    );
    let start = history.samples.first().map_or(0.0, |s| s.t);
    if now - tc < SETTLE {
        out.push_str(" Measuring…");
        return Some(out);
    }
    let since = GaitMetrics::compute(&part(history, tc, now), tc);
    // The span before: up to BEFORE s, after the start and after any change before this one
    // (and the seconds the walk takes to settle after it), so that it is the walk as it was.
    let previous = timeline
        .iter()
        .filter(|e| e.t < tc)
        .map(|e| e.t + SETTLE)
        .fold(start, f64::max);
    let t0 = (tc - BEFORE).max(previous);
    let before = (tc - t0 >= SETTLE).then(|| GaitMetrics::compute(&part(history, t0, tc), t0));
    let v = measure.of(&since);
    match before {
        Some(b) => {
            let u = measure.of(&b);
            let (a, c) = (measure.text(u), measure.text(v));
            let verdict = verdict(v, u);
            out.push_str(&format!(
                " {}: {a} in the {:.0} s before, {c} in the {:.0} s since: {verdict}.",
                capitalised(measure.name()),
                tc - t0,
                now - tc
            ));
        }
        None => out.push_str(&format!(
            " {}: {} in the {:.0} s since.",
            capitalised(measure.name()),
            measure.text(v),
            now - tc
        )),
    }
    out.push_str(&format!(
        " Since then: {} held back by load, support lost {} times, ipsilateral neighbours swung together {} times.",
        plural(since.load_holds, "lift-off", "lift-offs"),
        since.support_losses,
        since.ipsilateral_overlaps
    ));
    let speed = history.samples.last().map_or(0.0, |s| s.speed);
    if !on && (speed - clearest).abs() > 1.0 {
        out.push_str(&format!(
            " Its loss shows most clearly at {clearest:.0} mm/s."
        ));
    }
    Some(out)
}

/// "worse" where `since` is at least a quarter above `before` (the margin of `tests/rules.rs`:
/// with no change, the measures of two 10 s spans differ so in about one of ten seeds),
/// "better" where it is a fifth below, "about the same" otherwise.
fn verdict(since: f64, before: f64) -> &'static str {
    if since > before && since >= 1.25 * before {
        "worse"
    } else if since < before && since <= 0.8 * before {
        "better"
    } else {
        "about the same"
    }
}

fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Command, Session};
    use carausius_sim::coordination::PathId;

    /// Each rule path switched off at 12 s: the readout names it, what it does and its
    /// measure before and since, from 2 s after the change; with every rule on it says nothing.
    #[test]
    fn a_rule_switched_off_is_read_out_before_and_since() {
        let mut s = Session::new();
        s.fast_forward(12.0);
        assert_eq!(s.readout(), None);
        for path in PathId::ALL {
            let (k, key) = (path.index(), path.key());
            let mut s = Session::new();
            s.fast_forward(12.0);
            s.apply(Command::SetRule { path, on: false });
            s.fast_forward(1.0);
            let early = s.readout().expect("a readout");
            assert!(
                early.contains(&format!("rule {key} went off")) && early.ends_with("Measuring…")
            );
            s.fast_forward(9.0);
            let text = s.readout().unwrap();
            assert!(text.contains(ROLES[k].0), "{text}");
            assert!(
                text.contains(": worse.")
                    || text.contains(": about the same.")
                    || text.contains(": better."),
                "{text}"
            );
            assert!(
                text.contains("in the 10 s before") && text.contains("since:"),
                "{text}"
            );
            assert!(text.contains("held back by load"), "{text}");
            s.apply(Command::SetRule { path, on: true });
            s.fast_forward(3.0);
            assert!(s.readout().unwrap().contains("went back on"));
        }
    }
}

#[cfg(test)]
mod shows {
    use super::*;
    use crate::{Command, Session};
    use carausius_sim::coordination::PathId;

    /// At its speed of [`ROLES`], each rule path switched off (but 1c, off to begin with) reads
    /// out "worse" within 10 s in at least 15 of 20 seeds the speeds were not chosen on
    /// (100–119; rule 3 on 200–219, as its speed was chosen again after 100–119 had been seen).
    /// In the page's default seed all but rule 3 do (printed).
    #[test]
    fn each_rule_s_loss_reads_out_worse_at_its_speed() {
        let default_seed = carausius_sim::controls::SEED.default as u64;
        for path in PathId::ALL {
            if path == PathId::Rule1Contra {
                continue;
            }
            let key = path.key();
            let speed = ROLES[path.index()].2;
            let worse = |seed: u64| {
                let mut s = Session::new();
                s.apply(Command::OpenLink {
                    link: format!("v2&s={speed}&seed={seed}"),
                });
                s.fast_forward(12.0);
                s.apply(Command::SetRule { path, on: false });
                s.fast_forward(10.0);
                s.readout().unwrap().contains(": worse.")
            };
            let seeds = if path == PathId::Rule3 {
                200..220
            } else {
                100..120
            };
            let n = seeds.filter(|&seed| worse(seed)).count();
            eprintln!("rule {key} off at {speed} mm/s: worse in {n} of 20");
            assert!(n >= 15, "rule {key} at {speed} mm/s: worse in {n} of 20");
            eprintln!("rule {key}: the default seed {}", worse(default_seed));
            // The page's own flow (its e2e test): the default walk, the rule off at 4 s, the
            // readout's speed followed at 7 s with the rule on again, off at 19 s.
            let mut s = Session::new();
            s.fast_forward(4.0);
            s.apply(Command::SetRule { path, on: false });
            s.fast_forward(3.0);
            let mut off = 4.0;
            if s.readout().unwrap().contains("shows most clearly") {
                s.apply(Command::SetRule { path, on: true });
                s.apply(Command::SetSpeed { speed });
                s.fast_forward(19.0 - s.sim().t);
                s.apply(Command::SetRule { path, on: false });
                off = 19.0;
            }
            s.fast_forward(off + 10.0 - s.sim().t);
            let text = s.readout().unwrap();
            eprintln!("rule {key}, the page's flow: {}", text.contains(": worse."));
            assert!(path == PathId::Rule3 || text.contains(": worse."), "{text}");
        }
    }
}
