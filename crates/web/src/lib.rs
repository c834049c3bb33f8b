//! # carausius-web: the walking model in the page
//!
//! A thin wasm-bindgen layer over `carausius-sim`, `carausius-plot` and `carausius-render`: it
//! owns time (a `requestAnimationFrame` loop stepping the simulation at its fixed time step, in
//! real time times the playback rate), reads the controls of `web/index.html`, and draws the
//! insect in 3D, the live plots and the gait metrics. Nothing here changes the model.

#[cfg(target_arch = "wasm32")]
mod app;
#[cfg(target_arch = "wasm32")]
mod dom;
#[cfg(target_arch = "wasm32")]
mod page;
#[cfg(target_arch = "wasm32")]
mod view3d;
