//! The run fingerprints of every preset and of seeded random scenarios are the same natively
//! and in WebAssembly. This test runs natively and in WebAssembly (`wasm-pack test --headless
//! --chrome crates/sim`, in headless Chromium); both compare against the same pinned file,
//! `golden/fingerprints.json` (name → fingerprint, the JSON `carausius fingerprints --random 8`
//! prints), so a pass on both means the native and the wasm runs are identical.
//!
//! After a deliberate change to the model, rewrite the file with
//! `CARAUSIUS_BLESS=1 cargo test -p carausius-sim --test fingerprints` (natively), or with
//! `cargo run -p carausius-cli -- fingerprints --random 8 > crates/sim/tests/golden/fingerprints.json`
//! (the file is compared as JSON, so either form passes).

use std::collections::BTreeMap;

use carausius_sim::Trace;
use carausius_sim::presets::{self, PRESETS};

const GOLDEN: &str = include_str!("golden/fingerprints.json");

/// How many seeded random scenarios (`presets::random(0..RANDOM)`) are pinned.
const RANDOM: u64 = 8;

/// Every preset by its id and `random-SEED` for the random scenarios, with its fingerprint as
/// `carausius fingerprints` writes it (16 hex digits).
fn fingerprints() -> BTreeMap<String, String> {
    let mut cases: Vec<(String, carausius_sim::Scenario)> = PRESETS
        .iter()
        .map(|p| (p.id.to_string(), (p.scenario)()))
        .collect();
    cases.extend((0..RANDOM).map(|seed| (format!("random-{seed}"), presets::random(seed))));
    cases
        .into_iter()
        .map(|(name, s)| {
            let f = Trace::fingerprint(&s).unwrap_or_else(|e| panic!("{name}: {e}"));
            (name, format!("{f:016x}"))
        })
        .collect()
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn run_fingerprints_match_the_pinned_ones() {
    let actual = fingerprints();
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("CARAUSIUS_BLESS").is_some() {
        let text = serde_json::to_string_pretty(&actual).unwrap() + "\n";
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/golden/fingerprints.json"
        );
        std::fs::write(path, text).unwrap();
        return;
    }
    let pinned: BTreeMap<String, String> =
        serde_json::from_str(GOLDEN).expect("golden/fingerprints.json: a JSON object of strings");
    let differ: Vec<String> = actual
        .keys()
        .chain(pinned.keys().filter(|k| !actual.contains_key(*k)))
        .filter(|k| actual.get(*k) != pinned.get(*k))
        .map(|k| {
            let or_none = |v: Option<&String>| v.map_or("none".to_string(), Clone::clone);
            format!(
                "{k}: run {}, pinned {}",
                or_none(actual.get(k)),
                or_none(pinned.get(k))
            )
        })
        .collect();
    assert!(
        differ.is_empty(),
        "the run fingerprints differ from crates/sim/tests/golden/fingerprints.json:\n  {}\n\
         after a deliberate change to the model, rewrite the file natively with \
         `CARAUSIUS_BLESS=1 cargo test -p carausius-sim --test fingerprints`",
        differ.join("\n  ")
    );
}
