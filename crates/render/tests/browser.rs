//! The renderer in headless Chromium, on WebGPU (`--enable-unsafe-webgpu`, see
//! `webdriver.json`) and on WebGL2: draw a frame of a known pose offscreen, read the pixels
//! back, and find the insect where it should be.
//!
//! `cargo test -p carausius-render --target wasm32-unknown-unknown --test browser`
#![cfg(target_arch = "wasm32")]

use std::cell::Cell;
use std::rc::Rc;

use carausius_render::{Camera, Offscreen, Renderer};
use carausius_sim::Simulation;
use glam::Vec2;
use wasm_bindgen_test::*;

mod support;

wasm_bindgen_test_configure!(run_in_browser);

const W: u32 = 256;
const H: u32 = 192;

/// Yields to the browser's event loop for a moment.
async fn tick() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        let _ = web_sys::window()
            .unwrap()
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, 5);
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

async fn draw(backends: wgpu::Backends) -> Result<(Vec<u8>, String, Camera, Simulation), String> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = backends;
    let instance = if backends.contains(wgpu::Backends::BROWSER_WEBGPU) {
        wgpu::util::new_instance_with_webgpu_detection(desc).await
    } else {
        wgpu::Instance::new(desc)
    };
    let canvas = if backends == wgpu::Backends::GL {
        // WebGL needs a canvas to make its context.
        let doc = web_sys::window().unwrap().document().unwrap();
        let c: web_sys::HtmlCanvasElement =
            wasm_bindgen::JsCast::dyn_into(doc.create_element("canvas").unwrap()).unwrap();
        Some(
            instance
                .create_surface(wgpu::SurfaceTarget::Canvas(c))
                .map_err(|e| e.to_string())?,
        )
    } else {
        None
    };
    let adapter = instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::LowPower,
            force_fallback_adapter: false,
            compatible_surface: canvas.as_ref(),
            apply_limit_buckets: false,
        })
        .await
        .map_err(|e| e.to_string())?;
    let backend = format!("{:?}", adapter.get_info().backend);
    let (device, queue) = carausius_render::device_for(&adapter).await?;
    let (sim, s, camera) = carausius_render::reference_view();
    device.on_uncaptured_error(std::sync::Arc::new(|e: wgpu::Error| {
        web_sys::console::error_1(&format!("wgpu: {e}").into());
    }));
    let mut renderer = Renderer::new(device, queue, carausius_render::OFFSCREEN_FORMAT);
    let off = Offscreen::new(&renderer.device, W, H);
    off.render(&mut renderer, &s, &camera);
    let done = Rc::new(Cell::new(None));
    let flag = done.clone();
    off.map(move |ok| flag.set(Some(ok)));
    // On WebGL the mapping completes only if the device is polled across event-loop turns.
    for _ in 0..400 {
        let _ = renderer.device.poll(wgpu::PollType::Poll);
        if done.get().is_some() {
            break;
        }
        tick().await;
    }
    if done.get() != Some(true) {
        return Err("read-back never mapped".into());
    }
    Ok((off.pixels().ok_or("no pixels")?, backend, camera, sim))
}

fn check(pixels: &[u8], camera: &Camera, sim: &Simulation) {
    // The body's middle is drawn in the body's colour, within a few pixels of where it
    // projects (as in the native golden test); a corner shows background or ground.
    let at = |p: Vec2| support::pixel(pixels, (W, H), p);
    let body = support::body_in_image(camera, sim, (W, H));
    let nearest = support::nearest_body_colour(pixels, (W, H), body);
    assert!(
        nearest <= 6.0,
        "the body's colour within 6 px of its middle at {body}: nearest {nearest} px"
    );
    assert!(
        !support::greenish(at(Vec2::new(2.0, 2.0))),
        "a corner is not the body"
    );
    let distinct = pixels
        .chunks(4)
        .filter(|p| (p[1] as i32 - p[2] as i32) > 20)
        .count();
    assert!(distinct > 50, "insect pixels: {distinct}");
}

#[wasm_bindgen_test]
async fn draws_the_insect_on_webgpu() {
    let (pixels, backend, camera, sim) =
        draw(wgpu::Backends::BROWSER_WEBGPU).await.expect("WebGPU");
    assert_eq!(backend, "BrowserWebGpu");
    check(&pixels, &camera, &sim);
}

#[wasm_bindgen_test]
async fn draws_the_insect_on_webgl2() {
    let (pixels, backend, camera, sim) = draw(wgpu::Backends::GL).await.expect("WebGL2");
    assert_eq!(backend, "Gl");
    check(&pixels, &camera, &sim);
}
