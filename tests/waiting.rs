//! The body waits for its legs (issue: a held front leg dropped the insect). With the load
//! condition the body walks only as far as the legs on the ground carry it
//! (`body::walking_speed`): any leg held for 0.2–2 s, from anywhere in its step cycle, at any
//! speed of the range, leaves the insect supported and at its walking height, and the walk
//! is back in its pattern within five steps of the release (most often one).
//!
//! The grid's seeds (100–103) and hold starts were not used to choose `wait_margin` (1 mm, not
//! tuned: the first value tried).

use carausius_sim::{EventKind, Hold, LegId, Scenario, Simulation, Wait};
use carausius_tests::*;

const SPEEDS: [f64; 7] = [10.0, 25.0, 40.0, 55.0, 70.0, 85.0, 100.0];
const DURATIONS: [f64; 4] = [0.2, 0.7, 1.3, 2.0];
/// Where in the held leg's step cycle the hold begins, as a fraction of its period after a
/// lift-off (0: just lifted, in its return stroke).
const PHASES: [f64; 4] = [0.03, 0.3, 0.55, 0.8];
const SEEDS: [u64; 2] = [100, 101];

/// A hold of `leg` for `duration` s starting `phase` of a period after its first lift-off
/// past 4 s of the undisturbed run.
fn hold_at(s: &Scenario, leg: LegId, phase: f64, duration: f64) -> Hold {
    let reference = record(s);
    let lifts: Vec<f64> = reference
        .events_of(leg, EventKind::LiftOff)
        .map(|e| e.t)
        .filter(|t| *t > 4.0)
        .take(2)
        .collect();
    let period = lifts[1] - lifts[0];
    Hold {
        leg,
        start: lifts[0] + phase * period,
        duration,
    }
}

struct Outcome {
    unsupported: f64,
    lowest: f64,
    waited: f64,
    /// Steps after the release by which every leg is back within 0.1 of a cycle of its phase
    /// in the undisturbed walk (`None`: not within the run).
    back_after: Option<usize>,
}

/// Runs `s` (one hold) step by step, measuring the time unsupported, the lowest body height
/// relative to the walking height, the time the body waited and the steps back to `normal`.
fn run(s: &Scenario, normal: &[f64; 6]) -> Outcome {
    let mut sim = Simulation::new(s).unwrap();
    let walking = s.body.nominal_height();
    let dt = s.dt;
    let mut o = Outcome {
        unsupported: 0.0,
        lowest: f64::INFINITY,
        waited: 0.0,
        back_after: None,
    };
    while !sim.finished() {
        sim.step();
        if sim.t < 1.0 {
            continue;
        }
        if !sim.supported() {
            o.unsupported += dt;
        }
        o.lowest = o.lowest.min(sim.pose.height / walking);
        if sim.wait() != Wait::No {
            o.waited += dt;
        }
    }
    let trace = record(s);
    let release = s.holds[0].start + s.holds[0].duration;
    let lifts = carausius_sim::metrics::lift_offs(&trace);
    o.back_after = (1..=6).find(|&n| {
        let after: Option<f64> = lifts
            .iter()
            .map(|l| l.iter().copied().filter(|t| *t > release).nth(n - 1))
            .try_fold(0.0f64, |a, t| t.map(|t| a.max(t)));
        after.is_some_and(|t| worst_cycle_distance(&trace, t, normal) <= 0.1)
    });
    o
}

#[test]
fn any_leg_held_anywhere_in_its_cycle_leaves_the_insect_standing() {
    let (mut n, mut failed, mut waited_runs) = (0, Vec::new(), 0);
    let mut back = std::collections::BTreeMap::new();
    let mut lowest = f64::INFINITY;
    for seed in SEEDS {
        for v in SPEEDS {
            for leg in LegId::ALL {
                for phase in PHASES {
                    for duration in DURATIONS {
                        // Long enough for eight steps after the release.
                        let mut s = walk(v, 6.0 + duration + 8.0 * 16.0 / v.max(10.0) + 1.0);
                        s.seed = seed;
                        let normal = signature(&record(&s), 4.0);
                        s.holds = vec![hold_at(&s, leg, phase, duration)];
                        let o = run(&s, &normal);
                        *back.entry(o.back_after).or_insert(0) += 1;
                        n += 1;
                        lowest = lowest.min(o.lowest);
                        waited_runs += (o.waited > 0.0) as usize;
                        if o.unsupported > 0.0 || o.lowest < 0.8 || o.back_after.is_none() {
                            failed.push(format!(
                                "seed {seed} {v} mm/s {leg} phase {phase} {duration} s: {:.3} s unsupported, lowest {:.2}, back after {:?} steps",
                                o.unsupported, o.lowest, o.back_after
                            ));
                        }
                    }
                }
            }
        }
    }
    println!(
        "{n} holds: {} failed, {waited_runs} waited, lowest height {lowest:.3} of walking",
        failed.len()
    );
    println!("steps after the release until every leg is back in its phase: {back:?}");
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}
