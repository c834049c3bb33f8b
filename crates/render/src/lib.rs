//! # carausius-render: the insect in 3D
//!
//! A wgpu renderer of the stick insect (its true lengths, legs and body drawn about twice as
//! thick, to be readable) and of the ground it walks on.
//! The legs are posed every frame from the simulation's joint angles by forward kinematics, so
//! what is drawn is what the inverse kinematics computed. It draws into a browser canvas
//! (WebGPU, or WebGL2 where WebGPU is missing) or offscreen (natively on lavapipe for image
//! tests).
//!
//! - [`scene`]: what is drawn, as plain data built from a `Simulation`;
//! - [`camera`]: orbit, zoom, pan, follow, side and top views;
//! - [`mesh`]: the unit solids and the ground height field;
//! - [`gpu`]: the pipeline, and offscreen images with pixel read-back.

pub mod camera;
pub mod gpu;
pub mod mesh;
pub mod scene;

pub use camera::{Camera, View};
pub use gpu::{OFFSCREEN_FORMAT, Offscreen, Renderer};
pub use scene::{
    RuleArrow, Scene, SceneOptions, add_rule_arrows, body_segments, pick_leg, rule_arrows, scene,
};

/// Requests a device on `adapter` with limits the adapter (WebGL2 included) can give.
pub async fn device_for(adapter: &wgpu::Adapter) -> Result<(wgpu::Device, wgpu::Queue), String> {
    let limits = wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
    adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some("carausius"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            experimental_features: Default::default(),
            memory_hints: wgpu::MemoryHints::MemoryUsage,
            trace: Default::default(),
        })
        .await
        .map_err(|e| format!("no device: {e}"))
}

/// A device without any window, for offscreen images (natively: Vulkan, e.g. lavapipe, or GL).
pub async fn headless(
    backends: wgpu::Backends,
) -> Result<(wgpu::Device, wgpu::Queue, wgpu::AdapterInfo), String> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = backends;
    let instance = wgpu::Instance::new(desc);
    let adapter = instance
        .request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::LowPower,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        })
        .await
        .map_err(|e| format!("no graphics adapter: {e}"))?;
    let info = adapter.get_info();
    let (device, queue) = device_for(&adapter).await?;
    Ok((device, queue, info))
}

/// How much of the image the first view's framing fills (see [`Camera::frame`]).
pub const FIRST_VIEW_FILL: f32 = 0.96;

/// The known pose and camera of the image tests: the default walk after 2 s (2,000 steps),
/// seen from the right front as the page's first view, framed for a 4:3 image, not following.
pub fn reference_view() -> (carausius_sim::Simulation, Scene, Camera) {
    let mut sim = carausius_sim::Simulation::new(&carausius_sim::Scenario::default())
        .expect("the default scenario is valid");
    for _ in 0..2000 {
        sim.step();
    }
    let s = scene(&sim, &SceneOptions::default());
    let mut camera = Camera {
        view: View::Orbit,
        target: s.focus,
        follow: false,
        ..Camera::default()
    };
    camera.frame(&s.outline, 4.0 / 3.0, FIRST_VIEW_FILL);
    (sim, s, camera)
}
