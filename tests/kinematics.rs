//! Inverse kinematics over the reachable workspace: forward(inverse(p)) = p to 1e-9 mm, and
//! unreachable targets are reported, never NaN.

use carausius_sim::geometry::{Geometry, LegKinematics};
use carausius_sim::{JointAngles, LegId};
use glam::DVec3;
use proptest::prelude::*;

fn leg() -> impl Strategy<Value = LegId> {
    (0usize..6).prop_map(LegId::from_index)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 4000,
        // A fixed seed: CI runs the same cases every time (failures found are kept in
        // proptest-regressions/ and replayed first).
        rng_seed: proptest::test_runner::RngSeed::Fixed(2),
        ..ProptestConfig::default()
    })]

    /// Any posture inside the joint limits reaches a point; from that point the inverse
    /// kinematics finds angles that reach it again.
    #[test]
    fn forward_of_inverse_is_the_identity_over_the_workspace(
        leg in leg(), a in 0.0f64..1.0, b in 0.0f64..1.0, g in 0.0f64..1.0,
    ) {
        let k = LegKinematics::new(leg, &Geometry::default());
        let l = k.limits;
        let lerp = |r: [f64; 2], f: f64| r[0] + (r[1] - r[0]) * f;
        let q = JointAngles { alpha: lerp(l.alpha, a), beta: lerp(l.beta, b), gamma: lerp(l.gamma, g) };
        let p = k.forward(q);
        let back = k.inverse(p).expect("a reached point is reachable");
        prop_assert!((k.forward(back) - p).length() < 1e-9, "{:?} → {:?}", q, back);
    }

    /// Any point at all: either a solution that reaches it, or a reported reason; never NaN.
    #[test]
    fn every_target_is_solved_or_reported(
        leg in leg(), x in -80.0f64..80.0, y in -80.0f64..80.0, z in -80.0f64..80.0,
    ) {
        let k = LegKinematics::new(leg, &Geometry::default());
        let p = k.origin + DVec3::new(x, y, z);
        match k.inverse(p) {
            Ok(q) => {
                prop_assert!(q.alpha.is_finite() && q.beta.is_finite() && q.gamma.is_finite());
                prop_assert!((k.forward(q) - p).length() < 1e-9);
            }
            Err(_) => {
                let near = k.inverse_nearest(p);
                prop_assert!(near.alpha.is_finite() && near.beta.is_finite() && near.gamma.is_finite());
                prop_assert!(!k.within_reach(p));
            }
        }
    }
}
