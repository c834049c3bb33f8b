//! Fig. 5, obstacle: a box 4 mm high and 20 mm long. The front legs step onto it, the body
//! rises over it, nothing passes through it, and the insect walks on past it.

use carausius_sim::{LegId, Simulation, Terrain};
use carausius_tests::*;
use glam::DVec3;

const X0: f64 = 60.0;
const LENGTH: f64 = 20.0;
const HEIGHT: f64 = 4.0;

fn scenario() -> carausius_sim::Scenario {
    let mut s = walk(20.0, 12.0);
    s.terrain = Terrain::Obstacle {
        x0: X0,
        length: LENGTH,
        height: HEIGHT,
    };
    s
}

#[test]
fn front_legs_step_onto_the_obstacle_and_the_body_rises() {
    let s = scenario();
    let trace = record(&s);
    for leg in [LegId::L1, LegId::R1] {
        let on_top = touchdowns(&trace, leg)
            .iter()
            .filter(|(_, w)| (w[2] - HEIGHT).abs() < 1e-9)
            .count();
        assert!(on_top >= 1, "{leg} steps onto the obstacle");
    }
    let flat = trace
        .samples
        .iter()
        .filter(|x| x.t > 1.0 && x.body_x < X0 - 40.0);
    let before = flat.map(|x| x.body_z).fold(f64::NEG_INFINITY, f64::max);
    let over = trace
        .samples
        .iter()
        .filter(|x| x.body_x > X0 - 10.0 && x.body_x < X0 + LENGTH)
        .map(|x| x.body_z)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        over > before + 1.0,
        "body rises over the obstacle: {before:.2} → {over:.2} mm"
    );
}

#[test]
fn nothing_passes_through_the_obstacle_and_the_insect_walks_on() {
    let s = scenario();
    let mut sim = Simulation::new(&s).unwrap();
    let (front, back) = s.geometry.body.extent();
    while !sim.finished() {
        sim.step();
        let frame = sim.frame();
        for (i, leg) in sim.legs.iter().enumerate() {
            let ground = s.terrain.height(leg.world.x, leg.world.y);
            assert!(
                leg.world.z >= ground - 1e-9,
                "t = {}: {} tarsus {} below {}",
                sim.t,
                LegId::from_index(i),
                leg.world.z,
                ground
            );
        }
        for k in 0..=40 {
            let p = frame.to_world(DVec3::new(
                front + (back - front) * k as f64 / 40.0,
                0.0,
                0.0,
            ));
            let ground = s.terrain.height(p.x, p.y);
            assert!(
                p.z - s.geometry.body.radius >= ground - 1e-9,
                "t = {}: body below the surface",
                sim.t
            );
        }
    }
    // Walked on: well past the obstacle, with all legs still stepping normally.
    assert!(sim.pose.x > X0 + LENGTH + 60.0, "body at {}", sim.pose.x);
    let trace = record(&s);
    let m = carausius_sim::GaitMetrics::compute(&trace, 9.0);
    assert!(
        m.legs.iter().all(|l| l.steps >= 2),
        "all legs step after the obstacle"
    );
    assert_eq!(m.ipsilateral_overlaps, 0);
}
