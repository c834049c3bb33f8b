//! Fig. 6: the joint angles of a hind leg over an undisturbed walk on a horizontal plane are
//! periodic, smooth and within the joint limits.

use carausius_sim::{EventKind, LegId, Simulation};
use carausius_tests::*;

#[test]
fn hind_leg_angles_are_periodic_smooth_and_within_limits() {
    // The paper's model has no step-to-step variability: its steps repeat exactly.
    let s = carausius_sim::Scenario {
        variability: 0.0,
        ..walk(40.0, 12.0)
    };
    let trace = record(&s);
    let sim = Simulation::new(&s).unwrap();
    let leg = LegId::L3;
    let kin = &sim.kinematics()[leg.index()];
    let window: Vec<_> = trace.samples.iter().filter(|x| x.t >= 4.0).collect();
    // Within limits, every sample.
    for x in &window {
        let [a, b, g] = x.legs[leg.index()].angles;
        assert!(
            kin.within_limits(carausius_sim::JointAngles {
                alpha: a,
                beta: b,
                gamma: g
            }),
            "t = {}",
            x.t
        );
    }
    // Smooth: continuous everywhere (no jumps between samples 5 ms apart), and between the
    // step generators' switches the rate of change itself changes gradually. Where a state
    // switches (lift-off, thAEP reached) the height reference's filter input steps and its
    // rate with it, at touchdown the descent stops at once, and at another leg's lift-off or
    // touchdown the body starts to settle to a new balance: there the curves may have a
    // corner, as in the paper's model.
    let switches: Vec<f64> = trace
        .events
        .iter()
        .filter(|e| {
            matches!(
                e.kind,
                EventKind::LiftOff | EventKind::AepReached | EventKind::TouchDown
            )
        })
        .map(|e| e.t)
        .collect();
    let near_switch = |t: f64| switches.iter().any(|s| (s - t).abs() <= 0.011);
    for w in window.windows(3) {
        for k in 0..3 {
            let (p, q, r) = (
                w[0].legs[leg.index()].angles[k],
                w[1].legs[leg.index()].angles[k],
                w[2].legs[leg.index()].angles[k],
            );
            assert!((q - p).abs() < 0.25, "joint {k} jumps at t = {}", w[1].t);
            if !near_switch(w[1].t) {
                assert!(
                    (r - 2.0 * q + p).abs() < 0.03,
                    "joint {k} kinks at t = {}",
                    w[1].t
                );
            }
        }
    }
    // Periodic: every step cycle (lift-off to lift-off), resampled at the same phases, follows
    // the mean cycle closely.
    let lifts: Vec<f64> = trace
        .events_of(leg, EventKind::LiftOff)
        .map(|e| e.t)
        .filter(|t| *t > 4.0)
        .collect();
    assert!(lifts.len() >= 10);
    const N: usize = 50;
    let at = |t: f64, k: usize| {
        let i = ((t / trace.sample_interval).round() as usize).min(trace.samples.len() - 1);
        trace.samples[i].legs[leg.index()].angles[k]
    };
    for k in 0..3 {
        let cycles: Vec<Vec<f64>> = lifts
            .windows(2)
            .map(|w| {
                (0..N)
                    .map(|j| at(w[0] + (w[1] - w[0]) * j as f64 / N as f64, k))
                    .collect()
            })
            .collect();
        let mean: Vec<f64> = (0..N)
            .map(|j| cycles.iter().map(|c| c[j]).sum::<f64>() / cycles.len() as f64)
            .collect();
        let range = mean.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - mean.iter().copied().fold(f64::INFINITY, f64::min);
        let rms = (cycles
            .iter()
            .flat_map(|c| c.iter().zip(&mean).map(|(a, b)| (a - b).powi(2)))
            .sum::<f64>()
            / (cycles.len() * N) as f64)
            .sqrt();
        assert!(range > 0.1, "joint {k} moves: range {range} rad");
        assert!(
            rms < 0.05 * range,
            "joint {k}: cycles deviate by {rms} rad rms from the mean cycle (range {range})"
        );
    }
}
