//! The run fingerprints of every preset and of seeded random scenarios are the same in
//! WebAssembly as natively. The native values come from the same test run:
//! `scripts/test.sh` computes them with `carausius fingerprints` and hands them to this
//! wasm build in `CARAUSIUS_NATIVE_FINGERPRINTS` (JSON, name → fingerprint).
#![cfg(target_arch = "wasm32")]

use carausius_sim::Trace;
use carausius_sim::presets::{self, PRESETS};
use wasm_bindgen_test::wasm_bindgen_test;

/// How many random scenarios `scripts/test.sh` asks `carausius fingerprints` for.
const RANDOM: u64 = 8;

#[wasm_bindgen_test]
fn wasm_fingerprints_equal_the_native_ones() {
    // Read at build time, so that a build without it still compiles and says what is missing.
    let Some(json) = option_env!("CARAUSIUS_NATIVE_FINGERPRINTS") else {
        panic!(
            "set CARAUSIUS_NATIVE_FINGERPRINTS to `carausius fingerprints --random 8` (scripts/test.sh does)"
        );
    };
    let native: serde_json::Value = serde_json::from_str(json).expect("JSON");
    let mut cases: Vec<(String, carausius_sim::Scenario)> = PRESETS
        .iter()
        .map(|p| (p.id.to_string(), (p.scenario)()))
        .collect();
    cases.extend((0..RANDOM).map(|seed| (format!("random-{seed}"), presets::random(seed))));
    for (name, s) in cases {
        let wasm = format!("{:016x}", Trace::fingerprint(&s).unwrap());
        assert_eq!(native[&name].as_str(), Some(wasm.as_str()), "{name}");
    }
}
