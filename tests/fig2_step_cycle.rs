//! Fig. 2: the tarsus over one step cycle. PEP equals thPEP; the turning points lie beyond the
//! thresholds; the tarsus touches down slower than the body and glides; over a hole it descends
//! below the zero level until contact; on an obstacle it touches down early and high.

use carausius_sim::{EventKind, LegId, StepEvent, Terrain};
use carausius_tests::*;

fn events(trace: &carausius_sim::Trace, kind: EventKind) -> Vec<StepEvent> {
    trace
        .events
        .iter()
        .filter(|e| e.kind == kind && e.t > 2.0)
        .copied()
        .collect()
}

#[test]
fn pep_equals_thpep_and_turning_points_lie_beyond_the_thresholds() {
    let s = walk(40.0, 10.0);
    let trace = record(&s);
    let lift_offs = events(&trace, EventKind::LiftOff);
    assert!(lift_offs.len() > 60);
    let step = s.speed * s.dt;
    // The state switches in the very time step the tarsus reaches thPEP (or a neighbour's
    // signal moves thPEP past it), never later: no sample finds a leg in its power stroke
    // more than one step's travel behind the thPEP in force. (A late switch, or one that
    // ignored the shifted threshold, fails here.)
    for sample in &trace.samples {
        for (leg, l) in LegId::ALL.iter().zip(&sample.legs) {
            if l.state == -1 && l.contact {
                assert!(
                    l.pos[0] >= l.thresholds[1] - step - 1e-9,
                    "{leg} at t = {}: x {} behind thPEP {}",
                    sample.t,
                    l.pos[0],
                    l.thresholds[1]
                );
            }
        }
    }

    // With the coordination off, thPEP stays put and every lift-off is the tarsus running
    // into it: the gap is at most one step's travel. (The load condition of lift-off, off
    // here, would hold some legs past it: independent clocks often lift together.)
    let mut single = s.clone();
    single.coordination.enable_only(&[]);
    single.step.load_gate.enabled = false;
    let single = record(&single);
    let alone = events(&single, EventKind::LiftOff);
    assert!(alone.len() > 60);
    for e in &alone {
        let gap = e.threshold - e.pos.x;
        assert!(
            (0.0..=step + 1e-9).contains(&gap),
            "PEP {} vs thPEP {}",
            e.pos.x,
            e.threshold
        );
    }
    // The rectified height filter lifts the tarsus in the very step the state switches: no
    // sample finds a leg in its return stroke still on the ground. So PEP = thPEP.
    for sample in &trace.samples {
        for l in &sample.legs {
            assert!(
                !(l.state == 1 && l.contact),
                "return stroke on the ground at {}",
                sample.t
            );
        }
    }
    let mut behind = Vec::new();
    let mut ahead = Vec::new();
    for leg in LegId::ALL {
        let mine = |k| {
            trace
                .events
                .iter()
                .filter(move |e: &&StepEvent| e.leg == leg && e.kind == k && e.t > 2.0)
        };
        for turn in mine(EventKind::PosteriorTurn) {
            let lift = mine(EventKind::LiftOff).rfind(|l| l.t <= turn.t).unwrap();
            behind.push(lift.threshold - turn.pos.x);
        }
        for turn in mine(EventKind::AnteriorTurn) {
            let switch = mine(EventKind::AepReached)
                .rfind(|a| a.t <= turn.t)
                .unwrap();
            ahead.push(turn.pos.x - switch.threshold);
        }
    }
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        min(&behind) > 0.1,
        "aPEP behind thPEP by at least 0.1 mm, got {}",
        min(&behind)
    );
    assert!(
        min(&ahead) > 0.1,
        "aAEP ahead of thAEP by at least 0.1 mm, got {}",
        min(&ahead)
    );
}

#[test]
fn the_tarsus_touches_down_slower_than_the_body_and_glides() {
    let s = walk(40.0, 10.0);
    let trace = record(&s);
    let touchdowns = events(&trace, EventKind::TouchDown);
    assert!(touchdowns.len() > 60);
    for e in &touchdowns {
        // Retraction relative to the body is slower than the body's speed over the ground:
        // the tarsus still moves forward in the world.
        assert!(-e.vx < e.speed, "retraction {} vs body {}", -e.vx, e.speed);
    }
    // Gliding: after touchdown the tarsus slides forward on the ground for a while.
    let mut glides = Vec::new();
    for e in touchdowns.iter().filter(|e| e.t < s.duration - 0.1) {
        let i = e.leg.index();
        let later = trace.samples.iter().find(|x| x.t >= e.t + 0.04).unwrap();
        assert!(later.legs[i].contact);
        glides.push(later.legs[i].world[0] - e.world.x);
    }
    let mean = glides.iter().sum::<f64>() / glides.len() as f64;
    assert!(mean > 0.2, "mean glide {mean} mm");
    assert!(glides.iter().all(|g| *g > 0.0));
}

#[test]
fn over_a_hole_the_tarsus_descends_below_zero_until_it_finds_the_ground() {
    let depth = 2.5;
    let mut s = walk(30.0, 8.0);
    s.terrain = Terrain::Hole {
        x0: 60.0,
        length: 40.0,
        depth,
    };
    let trace = record(&s);
    let in_hole: Vec<_> = LegId::ALL
        .iter()
        .flat_map(|&l| touchdowns(&trace, l))
        .filter(|(_, w)| w[0] > 60.0 && w[0] < 100.0)
        .collect();
    assert!(
        in_hole.len() >= 6,
        "legs stepped into the hole: {}",
        in_hole.len()
    );
    for (_, w) in &in_hole {
        assert!(
            (w[2] + depth).abs() < 1e-6,
            "touchdown on the hole's floor, z = {}",
            w[2]
        );
    }
    // On flat ground the same legs touch down at z = 0.
    let flat: Vec<_> = touchdowns(&trace, LegId::L2)
        .into_iter()
        .filter(|(_, w)| w[0] < 50.0)
        .collect();
    assert!(flat.iter().all(|(_, w)| w[2].abs() < 1e-6));
}

/// Fig. 2a: a front leg stepping onto an obstacle touches down sooner after its switch to the
/// power stroke (thAEP) than on flat ground, since its descent meets the raised surface. The
/// step that counts is each front leg's first onto the obstacle, made with the body still at
/// its flat-ground height, against that leg's steps on flat ground before it; later steps on
/// the obstacle are made with the body raised over it, and are flat-ground steps for the leg.
#[test]
fn on_an_obstacle_the_tarsus_touches_down_early_and_high() {
    let height = 3.0;
    let mut s = walk(30.0, 8.0);
    s.terrain = Terrain::Obstacle {
        x0: 80.0,
        length: 30.0,
        height,
    };
    let trace = record(&s);
    let (mut on, mut off) = (Vec::new(), Vec::new());
    for leg in [LegId::L1, LegId::R1] {
        let switches: Vec<_> = trace.events_of(leg, EventKind::AepReached).collect();
        // Time from the switch to the power stroke to each touchdown after the first second,
        // and whether it was on the obstacle, up to the first one that was.
        for td in trace.events_of(leg, EventKind::TouchDown) {
            let Some(sw) = switches.iter().rfind(|a| a.t <= td.t) else {
                continue;
            };
            if td.t < 1.0 {
                continue;
            }
            if (td.world.z - height).abs() < 1e-6 {
                on.push(td.t - sw.t);
                break;
            }
            off.push(td.t - sw.t);
        }
    }
    assert!(
        on.len() == 2 && off.len() >= 2,
        "steps on {} off {}",
        on.len(),
        off.len()
    );
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(
        mean(&on) < 0.8 * mean(&off),
        "touchdown on the obstacle after {:.3} s, on flat ground after {:.3} s",
        mean(&on),
        mean(&off)
    );
}
