//! Vertical stability (paper, section 3): on flat ground the body keeps a safe height and
//! support at all times.

use carausius_sim::LegId;
use carausius_tests::*;

/// Once walking (every leg has made its first step from the start posture), at least three
/// legs are always on the ground, and the body's height stays within a quarter of its nominal
/// height, at every speed.
#[test]
fn always_three_legs_down_and_body_height_within_a_quarter_of_nominal() {
    for v in [10.0, 20.0, 40.0, 60.0, 80.0, 100.0] {
        let s = walk(v, 20.0);
        let trace = record(&s);
        let nominal = s.body.nominal_height();
        let walking = after_steps(&trace, 1).unwrap();
        for sample in trace.samples.iter().filter(|x| x.t >= walking) {
            assert!(
                sample.contacts() >= 3,
                "{v} mm/s, t = {}: {} legs down",
                sample.t,
                sample.contacts()
            );
            let dev = (sample.body_z - nominal).abs() / nominal;
            assert!(
                dev <= 0.25,
                "{v} mm/s, t = {}: height {}",
                sample.t,
                sample.body_z
            );
        }
    }
}

#[test]
fn in_the_slow_gait_the_static_stability_margin_stays_positive() {
    for v in [10.0, 20.0] {
        let m = metrics(&walk(v, 30.0), 5.0);
        assert!(
            m.min_stability_margin > 0.0,
            "{v} mm/s: margin {}",
            m.min_stability_margin
        );
    }
}

#[test]
fn the_body_stays_level_on_flat_ground() {
    let trace = record(&walk(40.0, 10.0));
    for s in &trace.samples {
        assert!(s.pitch.abs() < 0.15 && s.roll.abs() < 0.15, "t = {}", s.t);
        for leg in LegId::ALL {
            assert!(s.legs[leg.index()].world[2] >= -1e-9);
        }
    }
}
