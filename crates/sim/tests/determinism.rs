//! Determinism: the same scenario gives the same trace, bit for bit, run twice and on every
//! platform. These tests run natively and in WebAssembly (`wasm-pack test --headless --chrome
//! crates/sim`, in headless Chromium); both compare against the same digests in
//! `golden/digests.txt`, so a pass on both means the native and the wasm runs are identical.
//!
//! After a deliberate change to the model, rewrite the digests with
//! `CARAUSIUS_BLESS=1 cargo test -p carausius-sim --test determinism` (natively).

use carausius_sim::{Hold, LegId, Scenario, StartPosture, Terrain, Trace};

const GOLDEN: &str = include_str!("golden/digests.txt");

/// The scenarios whose digests are pinned: each exercises a different part of the model.
fn scenarios() -> Vec<(&'static str, Scenario)> {
    let walk = |speed: f64| Scenario {
        speed,
        duration: 6.0,
        ..Scenario::default()
    };
    vec![
        ("slow-walk", walk(10.0)),
        ("tripod", walk(100.0)),
        (
            "rough-random-hold",
            Scenario {
                terrain: Terrain::Rough {
                    amplitude: 2.0,
                    wavelength: 12.0,
                    seed: 9,
                },
                start: StartPosture::Random,
                seed: 42,
                holds: vec![Hold {
                    leg: LegId::R2,
                    start: 2.0,
                    duration: 0.5,
                }],
                ..walk(40.0)
            },
        ),
        (
            "obstacle",
            Scenario {
                terrain: Terrain::Obstacle {
                    x0: 40.0,
                    length: 20.0,
                    height: 4.0,
                },
                ..walk(30.0)
            },
        ),
    ]
}

fn digests() -> Vec<(&'static str, String)> {
    scenarios()
        .into_iter()
        .map(|(name, s)| {
            let t = Trace::record(&s, 0.01).unwrap();
            (name, format!("{:016x}", t.digest()))
        })
        .collect()
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_scenario_run_twice_gives_the_same_trace() {
    let (_, s) = scenarios().remove(2);
    let a = Trace::record(&s, 0.01).unwrap();
    let b = Trace::record(&s, 0.01).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.digest(), b.digest());
    let mut other = s.clone();
    other.seed += 1;
    assert_ne!(Trace::record(&other, 0.01).unwrap().digest(), a.digest());
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn traces_match_the_pinned_digests() {
    let actual = digests();
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("CARAUSIUS_BLESS").is_some() {
        let text: String = actual.iter().map(|(n, d)| format!("{n} {d}\n")).collect();
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/digests.txt");
        std::fs::write(path, text).unwrap();
        return;
    }
    for (name, digest) in &actual {
        let pinned = GOLDEN
            .lines()
            .find_map(|l| l.strip_prefix(name).map(str::trim))
            .unwrap_or_else(|| panic!("no pinned digest for {name}"));
        assert_eq!(
            digest, pinned,
            "{name}: the trace differs from the pinned one"
        );
    }
}
