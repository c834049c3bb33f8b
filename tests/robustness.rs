//! Robustness: over random valid scenarios (speed, terrain, start, holds), 30 s each: no NaN,
//! no tarsus or body below the surface, no panic.

use carausius_sim::scenario::SPEED_RANGE;
use carausius_sim::terrain::{MAX_HOLE_DEPTH, MAX_ROUGH_AMPLITUDE, MAX_STEP_HEIGHT};
use carausius_sim::{Hold, LegId, Scenario, Simulation, StartPosture, Terrain};
use glam::DVec3;
use proptest::prelude::*;

/// Obstacles and holes lie ahead of the start (x0 ≥ 40 mm): a leg cannot start standing on a
/// box edge it cannot reach, which `Simulation::new` reports as an error instead.
fn terrain() -> impl Strategy<Value = Terrain> {
    prop_oneof![
        Just(Terrain::Flat),
        (40.0f64..200.0, 5.0f64..60.0, 0.0f64..MAX_STEP_HEIGHT)
            .prop_map(|(x0, length, height)| Terrain::Obstacle { x0, length, height }),
        (40.0f64..200.0, 5.0f64..60.0, 0.0f64..MAX_HOLE_DEPTH)
            .prop_map(|(x0, length, depth)| Terrain::Hole { x0, length, depth }),
        (0.0f64..MAX_ROUGH_AMPLITUDE, 6.0f64..40.0, any::<u64>()).prop_map(
            |(amplitude, wavelength, seed)| {
                Terrain::Rough {
                    amplitude,
                    wavelength,
                    seed,
                }
            }
        ),
    ]
}

fn start() -> impl Strategy<Value = StartPosture> {
    prop_oneof![
        Just(StartPosture::Default),
        Just(StartPosture::Random),
        Just(StartPosture::ContralateralEqual),
    ]
}

fn holds() -> impl Strategy<Value = Vec<Hold>> {
    prop::collection::vec(
        (0usize..6, 0.0f64..25.0, 0.0f64..3.0).prop_map(|(leg, start, duration)| Hold {
            leg: LegId::from_index(leg),
            start,
            duration,
        }),
        0..3,
    )
}

fn scenario() -> impl Strategy<Value = Scenario> {
    (
        SPEED_RANGE.0..SPEED_RANGE.1,
        terrain(),
        start(),
        holds(),
        any::<u64>(),
    )
        .prop_map(|(speed, terrain, start, holds, seed)| Scenario {
            speed,
            duration: 30.0,
            terrain,
            start,
            holds,
            seed,
            ..Scenario::default()
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        // A fixed seed: CI runs the same cases every time (failures found are kept in
        // proptest-regressions/ and replayed first).
        rng_seed: proptest::test_runner::RngSeed::Fixed(1),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_valid_scenarios_stay_finite_and_above_the_surface(s in scenario()) {
        let mut sim = Simulation::new(&s).unwrap();
        let (front, back) = s.geometry.body.extent();
        while !sim.finished() {
            sim.step();
            let p = sim.pose;
            prop_assert!(p.x.is_finite() && p.height.is_finite() && p.pitch.is_finite() && p.roll.is_finite());
            for leg in &sim.legs {
                prop_assert!(leg.pos.is_finite() && leg.world.is_finite());
                let g = s.terrain.height(leg.world.x, leg.world.y);
                prop_assert!(leg.world.z >= g - 1e-9, "t = {}: tarsus {} below {}", sim.t, leg.world.z, g);
            }
            let frame = sim.frame();
            for k in 0..=8 {
                let w = frame.to_world(DVec3::new(front + (back - front) * k as f64 / 8.0, 0.0, 0.0));
                prop_assert!(w.z - s.geometry.body.radius >= s.terrain.height(w.x, w.y) - 1e-9, "t = {}: body below the surface", sim.t);
            }
        }
        for leg in LegId::ALL {
            let q = sim.joint_angles(leg);
            prop_assert!(q.alpha.is_finite() && q.beta.is_finite() && q.gamma.is_finite());
        }
        prop_assert!(sim.stability_margin().is_finite() || sim.stability_margin() == f64::NEG_INFINITY);
    }
}

/// A case the property test once found: steep, short rough ground at speed, where putting a
/// tarsus back on the surface under a tilted body needs more than one correction.
#[test]
fn steep_rough_ground_at_speed_keeps_every_tarsus_on_or_above_it() {
    let s = Scenario {
        speed: 79.2011969058378,
        duration: 30.0,
        terrain: Terrain::Rough {
            amplitude: 2.025582491087419,
            wavelength: 6.0,
            seed: 0,
        },
        seed: 0,
        ..Scenario::default()
    };
    let mut sim = Simulation::new(&s).unwrap();
    while !sim.finished() {
        sim.step();
        for leg in &sim.legs {
            assert!(
                leg.world.z >= s.terrain.height(leg.world.x, leg.world.y) - 1e-9,
                "t = {}",
                sim.t
            );
        }
    }
}
