//! # carausius-web: the walking model in the page
//!
//! A thin wasm-bindgen adapter over the page's state ([`carausius_session::page::Page`]): DOM
//! events of `web/index.html` become its commands, a `requestAnimationFrame` loop gives it the
//! elapsed time, its view is written to the document where it changed, and its walk is drawn
//! in 3D (`carausius-render`). Every decision of the page is the state's, tested natively.

#[cfg(target_arch = "wasm32")]
mod app;
#[cfg(target_arch = "wasm32")]
mod dom;
#[cfg(target_arch = "wasm32")]
mod page;
#[cfg(target_arch = "wasm32")]
mod view3d;
