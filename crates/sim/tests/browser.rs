//! The model's WebAssembly tests in a browser, where the page runs the model: the determinism
//! digests and the run fingerprints against the native ones, from the same source files as in
//! node, in headless Chromium.
//!
//! `cargo test -p carausius-sim --target wasm32-unknown-unknown --test browser` (with
//! `CHROMEDRIVER` and `CARAUSIUS_NATIVE_FINGERPRINTS` set, as `scripts/test.sh` does), or
//! `wasm-pack test --headless --chrome crates/sim`, which runs this suite and skips the node
//! ones.
#![cfg(target_arch = "wasm32")]

wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

#[path = "determinism.rs"]
mod determinism;
#[path = "fingerprints.rs"]
mod fingerprints;
