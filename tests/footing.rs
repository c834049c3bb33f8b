//! Every foot on the ground it touches: over boxes 0.5–6 mm high and 2–40 mm long, trenches
//! 1–3 mm deep (the depths the page offers: `controls::HOLE_DEPTH_REASON`), and rough ground,
//! at speeds over the whole range, with three seeds of the legs' variability, every stance tarsus is on
//! the surface at every time step (on a box's top, at a wall's foot, on a rim: within
//! 0.05 mm of it), no tarsus moves faster between two steps than its controller commands, and
//! the body keeps its support.

use carausius_sim::{Scenario, Simulation, Terrain};
use carausius_tests::*;
use glam::DVec3;

const SPEEDS: [f64; 5] = [10.0, 30.0, 55.0, 80.0, 100.0];
const SEEDS: [u64; 3] = [0, 1, 2];

fn terrains() -> Vec<Terrain> {
    let mut t = Vec::new();
    for length in [2.0, 10.0, 40.0] {
        for height in [0.5, 2.0, 4.0, 6.0] {
            t.push(Terrain::Obstacle {
                x0: 40.0,
                length,
                height,
            });
        }
        for depth in [1.0, 2.0, 3.0] {
            t.push(Terrain::Hole {
                x0: 40.0,
                length,
                depth,
            });
        }
    }
    // Fig. 5's box.
    t.push(Terrain::Obstacle {
        x0: 60.0,
        length: 20.0,
        height: 4.0,
    });
    for (amplitude, seed) in [(1.0, 3), (2.0, 4)] {
        t.push(Terrain::Rough {
            amplitude,
            wavelength: 12.0,
            seed,
        });
    }
    t
}

/// Distance of a world point from the surface of `terrain`, mm: from the ground under it, or
/// from a wall of a box or a trench (a vertical segment at its edge between the two levels).
fn from_surface(terrain: &Terrain, p: DVec3) -> f64 {
    let mut d = (p.z - terrain.height(p.x, p.y)).abs();
    for edge in terrain.edges().into_iter().flatten() {
        let (a, b) = (
            terrain.height(edge - 1e-9, p.y),
            terrain.height(edge + 1e-9, p.y),
        );
        let (lo, hi) = (a.min(b), a.max(b));
        let dz = if p.z < lo {
            lo - p.z
        } else if p.z > hi {
            p.z - hi
        } else {
            0.0
        };
        d = d.min(((p.x - edge).powi(2) + dz * dz).sqrt());
    }
    d
}

struct Worst {
    off_surface: f64,
    speed_ratio: f64,
    unsupported: f64,
}

fn run(s: &Scenario) -> Worst {
    let mut sim = Simulation::new(s).unwrap();
    let st = &s.step;
    let mut w = Worst {
        off_surface: 0.0,
        speed_ratio: 0.0,
        unsupported: 0.0,
    };
    let mut before = sim.legs.map(|l| l.world);
    while !sim.finished() {
        sim.step();
        // The fastest a tarsus is commanded to move: forward at the swing speed on a body at
        // walking speed, and up or down as fast as the height filter can turn from a search
        // three swing heights deep (or at the search speed).
        let allowed = s.dt * (st.swing_speed + s.speed + st.swing_height * 4.0 / st.tau_z + 50.0);
        for (leg, was) in sim.legs.iter().zip(&mut before) {
            w.speed_ratio = w.speed_ratio.max((leg.world - *was).length() / allowed);
            *was = leg.world;
            if leg.contact {
                w.off_surface = w.off_surface.max(from_surface(&s.terrain, leg.world));
            }
        }
        if sim.t > 1.0 && !sim.supported() {
            w.unsupported += s.dt;
        }
    }
    w
}

#[test]
fn every_stance_foot_stands_on_the_surface_and_no_foot_jumps() {
    let mut failed = Vec::new();
    let (mut n, mut off, mut ratio) = (0, 0.0f64, 0.0f64);
    for terrain in terrains() {
        for (v, seed) in SPEEDS.into_iter().flat_map(|v| SEEDS.map(|s| (v, s))) {
            let mut s = walk(v, (160.0 / v).clamp(3.0, 16.0));
            s.terrain = terrain.clone();
            s.seed = seed;
            let w = run(&s);
            n += 1;
            off = off.max(w.off_surface);
            ratio = ratio.max(w.speed_ratio);
            if w.off_surface > 0.05 || w.speed_ratio > 1.0 || w.unsupported > 0.0 {
                failed.push(format!(
                    "{terrain} at {v} mm/s, seed {seed}: {:.3} mm off the surface, {:.2} of the allowed step, {:.3} s unsupported",
                    w.off_surface, w.speed_ratio, w.unsupported
                ));
            }
        }
    }
    println!(
        "{n} runs: {} failed; worst {off:.4} mm off the surface, {ratio:.2} of the allowed step",
        failed.len()
    );
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}
