//! The link decoder never panics and always gives a valid scenario, whatever the input.
//! `cargo +nightly fuzz run link_decode fuzz/corpus/link_decode` (from the repository root:
//! `cd fuzz && cargo +nightly fuzz run link_decode`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let d = carausius_sim::link::decode(&text);
    assert!(d.scenario.validate().is_ok());
    // What decodes encodes to a link that decodes to the same scenario.
    let again = carausius_sim::link::decode(&carausius_sim::link::encode(&d.scenario));
    assert!(again.warnings.is_empty());
    assert_eq!(again.scenario, d.scenario);
});
