//! The link decoder never panics and always gives a valid scenario, whatever the input.
//! (That what decodes encodes to a link that decodes to the same scenario is the property test
//! in tests/links.rs: encoding costs several times the decoding, so it stays out of the loop
//! that must reach a million inputs in CI.)
//!
//! `scripts/fuzz.sh` runs it (cargo-fuzz on the pinned toolchain, see there).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let d = carausius_sim::link::decode(&text);
    assert!(d.scenario.validate().is_ok(), "{text:?} decoded to an invalid scenario");
});
