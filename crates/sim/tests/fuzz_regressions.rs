//! The link decoder on every input the fuzzer keeps: the corpus of real links it starts from
//! (fuzz/corpus/link_decode) and any input that once crashed it (fuzz/regressions/link_decode).
//! Whatever the input, the decoder gives a valid scenario and does not panic.
#![cfg(not(target_arch = "wasm32"))]

use std::path::Path;

#[test]
fn the_decoder_takes_every_kept_input() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let mut n = 0;
    for dir in ["corpus/link_decode", "regressions/link_decode"] {
        for entry in std::fs::read_dir(root.join(dir)).expect("the fuzz directory") {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "md") {
                continue;
            }
            let bytes = std::fs::read(&path).unwrap();
            let d = carausius_sim::link::decode(&String::from_utf8_lossy(&bytes));
            assert!(d.scenario.validate().is_ok(), "{}", path.display());
            n += 1;
        }
    }
    assert!(n >= 10, "the corpus of real links is there ({n} inputs)");
}
