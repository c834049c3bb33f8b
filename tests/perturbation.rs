//! Fig. 4a, perturbation: the right middle leg is held briefly during its power stroke. Normal
//! coordination is back immediately after release (within two steps).

use carausius_sim::{EventKind, Hold, LegId};
use carausius_tests::*;

#[test]
fn r2_held_half_a_second_in_its_power_stroke_recovers_within_two_steps() {
    let undisturbed = walk(40.0, 16.0);
    let reference = record(&undisturbed);
    let normal = signature(&reference, 4.0);
    // Hold R2 shortly after a touchdown, so the whole hold falls in its power stroke.
    let touchdown = reference
        .events_of(LegId::R2, EventKind::TouchDown)
        .find(|e| e.t > 6.0)
        .unwrap()
        .t;
    let hold = Hold {
        leg: LegId::R2,
        start: touchdown + 0.02,
        duration: 0.5,
    };
    let mut held = undisturbed.clone();
    held.holds = vec![hold];
    let trace = record(&held);
    let release = hold.start + hold.duration;
    // The held leg stays where it is in the body frame: its trace is flat, as in Fig. 4a.
    let during: Vec<_> = trace
        .samples
        .iter()
        .filter(|s| s.t > hold.start + 0.01 && s.t < release)
        .map(|s| s.legs[LegId::R2.index()].pos[0])
        .collect();
    assert!(during.iter().all(|x| (x - during[0]).abs() < 1e-12));
    assert!(
        trace
            .samples
            .iter()
            .filter(|s| s.t > hold.start && s.t < release)
            .all(|s| s.legs[LegId::R2.index()].contact)
    );
    // The run differs from the undisturbed one ...
    assert_ne!(trace.digest(), reference.digest());
    // ... and within two steps of release every leg is back at its normal phase.
    let lifts = carausius_sim::metrics::lift_offs(&trace);
    let second_step = lifts
        .iter()
        .map(|l| l.iter().copied().filter(|t| *t > release).nth(1).unwrap())
        .fold(0.0, f64::max);
    let worst = worst_cycle_distance(&trace, second_step, &normal);
    assert!(
        worst <= 0.1,
        "phase error {worst} after two steps past release"
    );
}
