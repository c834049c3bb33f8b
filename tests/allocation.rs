//! A time step allocates nothing: `allocation_counter::measure` (a counting allocator around
//! the system's) over 20,000 steps of settled walks (straight at 10, 40 and 100 mm/s, the tightest curve, four legs, rough
//! ground and a leg held), each after 5 s of walking.

use carausius_sim::{Change, LegId, Scenario, Simulation, Terrain};

fn walked(s: Scenario) -> Simulation {
    let mut sim = Simulation::new(&Scenario {
        duration: 3600.0,
        ..s
    })
    .unwrap();
    for _ in 0..5000 {
        sim.step();
    }
    sim
}

#[test]
fn a_time_step_allocates_nothing() {
    let walk = |speed| Scenario {
        speed,
        ..Scenario::default()
    };
    let mut curve = walked(walk(60.0));
    curve.intervene(Change::Turn { turn: 5.0 });
    let mut held = walked(walk(40.0));
    held.intervene(Change::Hold {
        leg: LegId::R2,
        duration: 30.0,
    });
    let sims = [
        ("10 mm/s", walked(walk(10.0))),
        ("40 mm/s", walked(walk(40.0))),
        ("100 mm/s", walked(walk(100.0))),
        ("a curve", curve),
        (
            "four legs",
            walked(Scenario {
                without: "L2+R2".parse().unwrap(),
                ..walk(30.0)
            }),
        ),
        (
            "rough ground",
            walked(Scenario {
                terrain: Terrain::Rough {
                    amplitude: 2.0,
                    wavelength: 12.0,
                    seed: 1,
                },
                ..walk(40.0)
            }),
        ),
        ("R2 held", held),
    ];
    for (name, mut sim) in sims {
        let info = allocation_counter::measure(|| {
            for _ in 0..20_000 {
                sim.step();
            }
        });
        assert_eq!(
            info.count_total, 0,
            "{name}: {} allocations in 20,000 steps",
            info.count_total
        );
    }
}
