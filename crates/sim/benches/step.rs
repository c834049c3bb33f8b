//! One time step of the whole insect (six legs, all rules on), natively. The allocation
//! profiler reports allocations per step: there should be none.
//!
//! `cargo bench -p carausius-sim --bench step`

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    native::main();
}

/// The benchmark harness runs natively only.
#[cfg(target_arch = "wasm32")]
fn main() {}

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use carausius_sim::{Scenario, Simulation, Terrain};

    #[global_allocator]
    static ALLOC: divan::AllocProfiler = divan::AllocProfiler::system();

    pub fn main() {
        divan::main();
    }

    /// A simulation already walking at `speed`, so the step measured is a typical one.
    fn walking(speed: f64, terrain: Terrain) -> Simulation {
        let s = Scenario {
            speed,
            duration: 3600.0,
            terrain,
            ..Scenario::default()
        };
        let mut sim = Simulation::new(&s).unwrap();
        for _ in 0..5000 {
            sim.step();
        }
        sim
    }

    #[divan::bench(args = [10.0, 40.0, 100.0])]
    fn step_flat(bencher: divan::Bencher, speed: f64) {
        let mut sim = walking(speed, Terrain::Flat);
        bencher.bench_local(|| sim.step());
    }

    #[divan::bench]
    fn step_rough(bencher: divan::Bencher) {
        let mut sim = walking(
            40.0,
            Terrain::Rough {
                amplitude: 2.0,
                wavelength: 12.0,
                seed: 1,
            },
        );
        bencher.bench_local(|| sim.step());
    }
}
