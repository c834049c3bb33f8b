//! # carausius-web: the walking model in the page
//!
//! A thin wasm-bindgen adapter over a [`carausius_session::Session`]: DOM events of
//! `web/index.html` become the session's commands, a `requestAnimationFrame` loop gives it the
//! elapsed time, and its state becomes DOM, SVG and frames of the 3D view (`carausius-render`).
//! The experiment, its windows, metrics, link and sweep live in the session, which runs natively
//! under `cargo test` too.

#[cfg(target_arch = "wasm32")]
mod app;
#[cfg(target_arch = "wasm32")]
mod controls;
#[cfg(target_arch = "wasm32")]
mod dom;
#[cfg(target_arch = "wasm32")]
mod page;
#[cfg(target_arch = "wasm32")]
mod view3d;
