//! One time step of the whole insect (six legs, all rules on), natively and in WebAssembly.
//! Natively the allocation profiler reports allocations per step: there should be none.
//!
//! `cargo bench -p carausius-sim --bench step` (divan), and the same walk at 40 mm/s in
//! WebAssembly in node: `cargo bench -p carausius-sim --bench step --target
//! wasm32-unknown-unknown` (wasm-bindgen-test's benchmark runner). `scripts/bench-step.sh`
//! runs both and prints them side by side.

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    native::main();
}

/// wasm-bindgen-test's runner calls the benchmark of [`wasm`].
#[cfg(target_arch = "wasm32")]
fn main() {}

/// A simulation already walking at `speed`, so the step measured is a typical one (the walk of
/// `carausius_sim::bench`, which `carausius bench-step` and the page's bench time too).
fn walking(speed: f64, terrain: carausius_sim::Terrain) -> carausius_sim::Simulation {
    carausius_sim::bench::walking(speed, terrain).unwrap()
}

#[cfg(target_arch = "wasm32")]
mod wasm {
    use carausius_sim::Terrain;
    use wasm_bindgen_test::{Criterion, wasm_bindgen_bench};

    #[wasm_bindgen_bench]
    fn step_flat_40(c: &mut Criterion) {
        let mut sim = super::walking(carausius_sim::bench::SPEED, Terrain::Flat);
        c.bench_function("step_flat 40", |b| b.iter(|| sim.step()));
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use super::walking;
    use carausius_sim::Terrain;

    #[global_allocator]
    static ALLOC: divan::AllocProfiler = divan::AllocProfiler::system();

    pub fn main() {
        divan::main();
    }

    #[divan::bench(args = [10.0, 40.0, 100.0])]
    fn step_flat(bencher: divan::Bencher, speed: f64) {
        let mut sim = walking(speed, Terrain::Flat);
        bencher.bench_local(|| sim.step());
    }

    /// Walking the tightest curve offered (`controls::TURN`'s end).
    #[divan::bench(args = [40.0, 100.0])]
    fn step_turning(bencher: divan::Bencher, speed: f64) {
        let mut sim = walking(speed, Terrain::Flat);
        let turn = carausius_sim::controls::TURN.range.1;
        sim.intervene(carausius_sim::Change::Turn { turn });
        bencher.bench_local(|| sim.step());
    }

    /// Walking on four legs (both middle legs lost).
    #[divan::bench]
    fn step_four_legs(bencher: divan::Bencher) {
        let s = carausius_sim::Scenario {
            speed: 40.0,
            duration: 3600.0,
            without: "L2+R2".parse().unwrap(),
            ..carausius_sim::Scenario::default()
        };
        let mut sim = carausius_sim::Simulation::new(&s).unwrap();
        for _ in 0..carausius_sim::bench::SETTLE_STEPS {
            sim.step();
        }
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
