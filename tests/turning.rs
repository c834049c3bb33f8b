//! Curve walking (`turn`, [`carausius_sim::controls::TURN`]): at five curvatures each way and
//! every 10 mm/s from 10 to 100, over several seeds, the body keeps to the commanded circle,
//! a full circle ends where it began, the inner legs make shorter steps than the outer ones,
//! the stance tarsi stand still in the world as the body turns over them, no ipsilateral
//! neighbours swing together and support holds; random starts recover as on straight walks.
//!
//! The range (±5 1/m) was chosen on seeds 1–6; this grid uses seeds 300–303 (and 310–319 for
//! the random starts).

use carausius_sim::{GaitMetrics, LegId, Scenario, Simulation, StartPosture};
use carausius_tests::*;

const CURVATURES: [f64; 10] = [-5.0, -4.0, -3.0, -2.0, -1.0, 1.0, 2.0, 3.0, 4.0, 5.0];
const SEEDS: std::ops::Range<u64> = 300..304;
const SETTLE: f64 = 5.0;

fn curve(turn: f64, speed: f64, seed: u64) -> Scenario {
    Scenario {
        turn,
        speed,
        seed,
        duration: 30.0,
        ..Scenario::default()
    }
}

/// The farthest a stance tarsus moves sideways in the world (across the body's heading)
/// between two samples of one stance, mm. Along the heading it glides after touchdown, as in
/// the paper (its velocity controller starts slower than the body); across it, a tarsus that
/// stands still while the body turns over it moves only as on a straight walk: the model keeps
/// a stance tarsus's body-frame x and y while the body settles in roll (small angles), so a
/// tarsus slides sideways by its height times the change of roll. A turn rolls the body more
/// (the polygon changes more from step to step): up to 0.1 mm more per sample of 5 ms than on
/// the straight walk at the same speed and seed (0.04–0.07 mm there); the test allows 0.15.
fn sideways_slip(trace: &carausius_sim::Trace) -> f64 {
    let mut slip = 0.0f64;
    for w in trace.samples_since(SETTLE).windows(2) {
        let (s, c) = (w[0].yaw.sin(), w[0].yaw.cos());
        for i in 0..6 {
            let (a, b) = (&w[0].legs[i], &w[1].legs[i]);
            if a.contact && b.contact {
                let (dx, dy) = (b.world[0] - a.world[0], b.world[1] - a.world[1]);
                slip = slip.max((c * dy - s * dx).abs());
            }
        }
    }
    slip
}

/// The radius of the circle through three points of the plane.
fn circumradius(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    let d = |p: (f64, f64), q: (f64, f64)| f64::hypot(p.0 - q.0, p.1 - q.1);
    let cross = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
    d(a, b) * d(b, c) * d(c, a) / (2.0 * cross.abs())
}

#[test]
fn the_insect_walks_curves_over_the_whole_range() {
    let mut failures = Vec::new();
    let (mut worst_radius, mut worst_slip, mut worst_margin) = (0.0f64, 0.0f64, f64::MAX);
    let (mut runs, mut shorter_inside) = (0, 0);
    let mut worst_ratio = 0.0f64;
    let mut added = 0.0f64;
    for v in EVERY_10_MM_S {
        for seed in SEEDS {
            let straight = sideways_slip(&record(&curve(0.0, v, seed)));
            for turn in CURVATURES {
                runs += 1;
                let s = curve(turn, v, seed);
                let trace = record(&s);
                let m = GaitMetrics::compute(&trace, SETTLE);
                // The body's path: the circle through three of its points, 10 s apart.
                let at = |t: f64| {
                    let x = &trace.samples[trace.samples.partition_point(|x| x.t < t)];
                    (x.body_x, x.body_y)
                };
                let commanded = 1000.0 / turn.abs();
                let radius = circumradius(at(10.0), at(20.0), at(29.9));
                let radius_error = (radius / commanded - 1.0).abs();
                worst_radius = worst_radius.max(radius_error);
                // A stance tarsus stands still in the world as the body turns over it.
                let slip = sideways_slip(&trace);
                worst_slip = worst_slip.max(slip);
                added = added.max(slip - straight);
                worst_margin = worst_margin.min(m.min_stability_margin);
                // The inner legs' steps are shorter: the side towards the turning centre.
                let length = |l: LegId| m.legs[l.index()].aep - m.legs[l.index()].pep;
                let side = |legs: [LegId; 3]| legs.iter().map(|l| length(*l)).sum::<f64>() / 3.0;
                let (left, right) = (
                    side([LegId::L1, LegId::L2, LegId::L3]),
                    side([LegId::R1, LegId::R2, LegId::R3]),
                );
                let (inner, outer) = if turn > 0.0 {
                    (left, right)
                } else {
                    (right, left)
                };
                worst_ratio = worst_ratio.max(inner / outer);
                shorter_inside += (inner < outer) as usize;
                let ok = radius_error <= 0.1
                    && m.time_unsupported == 0.0
                    && m.ipsilateral_overlaps == 0
                    && slip <= straight + 0.15
                    && (turn.abs() < 2.0 || inner < outer);
                if !ok {
                    failures.push(format!(
                        "turn {turn}, {v} mm/s, seed {seed}: radius {radius:.1} of {commanded:.0} mm, \
                         unsupported {} s, overlaps {}, sideways slip {slip:.4} mm (straight {straight:.4}), \
                         steps inner {inner:.1} outer {outer:.1} mm",
                        m.time_unsupported, m.ipsilateral_overlaps
                    ));
                }
            }
        }
    }
    eprintln!(
        "curves: {} of {runs} runs fail; radius within {:.2} % of the command; stance tarsi \
         move sideways at most {worst_slip:.4} mm between samples, {added:.4} mm more than \
         on the straight walk; worst margin \
         {worst_margin:.2} mm; \
         inner steps shorter in {shorter_inside} of {runs} runs, at most {worst_ratio:.2} of \
         the outer ones",
        failures.len(),
        100.0 * worst_radius
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn a_full_circle_ends_where_it_began() {
    // The tightest curve at 40 and 100 mm/s: a circle of 200 mm radius takes 31 s and 13 s.
    for (turn, v) in [(5.0, 40.0), (-5.0, 40.0), (5.0, 100.0), (-5.0, 100.0)] {
        let mut s = curve(turn, v, 300);
        s.duration = 60.0;
        let mut sim = Simulation::new(&s).unwrap();
        let start = (sim.pose.x, sim.pose.y);
        while sim.pose.yaw.abs() < std::f64::consts::TAU && !sim.finished() {
            sim.step();
        }
        assert!(sim.t < 60.0, "turn {turn}, {v} mm/s: not round in 60 s");
        let d = f64::hypot(sim.pose.x - start.0, sim.pose.y - start.1);
        // Within a step length of the start (the middle leg's step, 16 mm).
        assert!(
            d < 16.0,
            "turn {turn}, {v} mm/s: {d:.2} mm from the start after a circle"
        );
    }
}

#[test]
fn random_starts_recover_on_curves_as_on_straight_walks() {
    let mut worst = (0usize, 0usize);
    for turn in [-5.0, -3.0, 0.0, 3.0, 5.0] {
        for v in [10.0, 40.0, 70.0, 100.0] {
            for seed in 310..320 {
                let s = Scenario {
                    start: StartPosture::Random,
                    ..curve(turn, v, seed)
                };
                let m = GaitMetrics::compute(&record(&s), 0.0);
                let steps = m.steps_to_recovery.unwrap_or_else(|| {
                    panic!("turn {turn}, {v} mm/s, seed {seed}: no recovery in 30 s")
                });
                let k = (turn != 0.0) as usize;
                let w = if k == 1 { &mut worst.1 } else { &mut worst.0 };
                *w = (*w).max(steps);
            }
        }
    }
    eprintln!(
        "steps to recovery from random starts, worst: straight {}, curves {}",
        worst.0, worst.1
    );
    // As on straight walks: within the straight walks' worst, and a step or two more.
    assert!(worst.1 <= worst.0 + 2, "{worst:?}");
}

#[test]
fn a_turn_is_an_intervention_that_replays() {
    let mut s = curve(0.0, 40.0, 1);
    s.timeline.push("5:turn=4".parse().unwrap());
    s.timeline.push("15:turn=-2.5".parse().unwrap());
    let link = carausius_sim::link::encode(&s);
    assert!(
        link.contains("at=5:turn=4") && link.contains("at=15:turn=-2.5"),
        "{link}"
    );
    let d = carausius_sim::link::decode(&link);
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
    let (a, b) = (record(&s), record(&d.scenario));
    assert_eq!(a.digest(), b.digest());
    let last = a.samples.last().unwrap();
    assert!(last.yaw.abs() > 0.1 && last.body_y.abs() > 1.0, "it turned");
    // A curve out of range is clamped in a link, refused by the scenario, with its reason.
    let d = carausius_sim::link::decode("v2&turn=30");
    assert_eq!(d.scenario.turn, 5.0);
    assert!(d.warnings[0].contains("turn"), "{:?}", d.warnings);
    let e = Simulation::new(&curve(30.0, 40.0, 1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("turn") && e.contains("between -5 and 5"), "{e}");
}

#[test]
fn a_straight_walk_never_turns() {
    let trace = record(&curve(0.0, 60.0, 1));
    assert!(
        trace
            .samples
            .iter()
            .all(|s| s.body_y == 0.0 && s.yaw == 0.0)
    );
}
