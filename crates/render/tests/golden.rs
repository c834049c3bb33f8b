//! Golden image of the renderer, natively and offscreen (lavapipe in CI): a fixed pose and
//! camera compared with `golden/insect.png` under a tolerance. On failure the actual image and
//! a difference image are written beside the reference (`*.actual.png`, `*.difference.png`);
//! a missing reference is written (and the test fails, so that it is looked at and committed).

use std::path::{Path, PathBuf};

use carausius_render::{Camera, Offscreen, Renderer};
use carausius_sim::Simulation;
use glam::Vec2;

mod support;

const W: u32 = 320;
const H: u32 = 240;

fn png_read(path: &Path) -> Option<Vec<u8>> {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).ok()?));
    let mut reader = decoder.read_info().ok()?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).ok()?;
    (info.width == W && info.height == H && info.color_type == png::ColorType::Rgba)
        .then(|| buf[..info.buffer_size()].to_vec())
}

fn png_write(path: &Path, rgba: &[u8]) {
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), W, H);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(rgba).unwrap();
}

fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    path.with_extension(format!("{suffix}.png"))
}

/// The insect after 2 s of walking at 40 mm/s, seen from the front right.
fn render() -> (Vec<u8>, Camera, Simulation) {
    let (sim, s, camera) = carausius_render::reference_view();
    let (device, queue, info) = pollster::block_on(carausius_render::headless(
        wgpu::Backends::VULKAN | wgpu::Backends::GL,
    ))
    .expect("a graphics adapter (install mesa-vulkan-drivers for lavapipe)");
    eprintln!("adapter: {} ({:?})", info.name, info.backend);
    let mut renderer = Renderer::new(device, queue, carausius_render::OFFSCREEN_FORMAT);
    let off = Offscreen::new(&renderer.device, W, H);
    off.render(&mut renderer, &s, &camera);
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = done.clone();
    off.map(move |ok| flag.store(ok, std::sync::atomic::Ordering::SeqCst));
    renderer
        .device
        .poll(wgpu::PollType::wait_indefinitely())
        .unwrap();
    assert!(
        done.load(std::sync::atomic::Ordering::SeqCst),
        "read-back mapped"
    );
    (off.pixels().unwrap(), camera, sim)
}

#[test]
fn the_insect_is_drawn_where_it_stands_and_matches_the_golden_image() {
    let (pixels, camera, sim) = render();
    let px = |p: Vec2| support::pixel(&pixels, (W, H), p);
    // The body's middle is drawn in the body's colour: within a few pixels of where it projects
    // (a leg or a rule arrow in front of it may cover the one pixel there); a corner shows
    // background or ground.
    let body = support::body_in_image(&camera, &sim, (W, H));
    let nearest = support::nearest_body_colour(&pixels, (W, H), body);
    assert!(
        nearest <= 6.0,
        "the body's colour within 6 px of its middle at {body}: nearest {nearest} px"
    );
    assert!(
        !support::greenish(px(Vec2::new(2.0, 2.0))),
        "a corner is not the body"
    );

    let reference = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/insect.png");
    let Some(expected) = png_read(&reference) else {
        png_write(&reference, &pixels);
        panic!(
            "no reference image: wrote {}; look at it and commit it",
            reference.display()
        );
    };
    let mut differing = 0usize;
    let mut diff = vec![0u8; pixels.len()];
    for (i, (a, e)) in pixels.chunks(4).zip(expected.chunks(4)).enumerate() {
        let d = (0..3)
            .map(|k| (a[k] as i32 - e[k] as i32).unsigned_abs())
            .max()
            .unwrap();
        if d > 48 {
            differing += 1;
        }
        let v = (d * 4).min(255) as u8;
        diff[i * 4..i * 4 + 4].copy_from_slice(&[v, v, v, 255]);
    }
    let share = differing as f64 / (W * H) as f64;
    if share > 0.01 {
        png_write(&with_suffix(&reference, "actual"), &pixels);
        png_write(&with_suffix(&reference, "difference"), &diff);
        panic!(
            "{:.2} % of pixels differ from the golden image; see insect.actual.png",
            100.0 * share
        );
    }
}

/// The page's first view at 1280 × 800 (a canvas of about 900 × 320 CSS pixels) and two less
/// wide ones: the insect, framed as the page frames it (centred on its step reach, seen nearly
/// from the side), covers a fair share of the view. At 900 × 320 and 900 × 420 it covers about
/// 13 %, and the 12 % is asserted; a 4:3 view (a narrow window), where the side view
/// leaves air above and below, about 9 %, and 8 % is asserted there. (Yaw and pitch were
/// chosen on the default walk's other poses from 1 to 3 s; this pose is at 2 s.)
#[test]
fn the_first_view_is_filled_by_the_insect() {
    let (device, queue, _) = pollster::block_on(carausius_render::headless(
        wgpu::Backends::VULKAN | wgpu::Backends::GL,
    ))
    .expect("a graphics adapter");
    let mut renderer = Renderer::new(device, queue, carausius_render::OFFSCREEN_FORMAT);
    let (sim, scene, _) = carausius_render::reference_view();
    let mut shares = Vec::new();
    for (w, h) in [(900u32, 320u32), (900, 420), (640, 480)] {
        let mut camera = Camera {
            target: scene.focus,
            follow: false,
            ..Camera::default()
        };
        camera.frame(
            &scene.outline,
            w as f32 / h as f32,
            carausius_render::FIRST_VIEW_FILL,
        );
        let draw = |renderer: &mut Renderer, s: &carausius_render::Scene| {
            let off = Offscreen::new(&renderer.device, w, h);
            off.render(renderer, s, &camera);
            off.map(|_| {});
            renderer
                .device
                .poll(wgpu::PollType::wait_indefinitely())
                .unwrap();
            off.pixels().unwrap()
        };
        let insect = draw(&mut renderer, &scene);
        let empty = draw(
            &mut renderer,
            &carausius_render::Scene {
                parts: Vec::new(),
                ..scene.clone()
            },
        );
        let differ = insect
            .chunks(4)
            .zip(empty.chunks(4))
            .filter(|(a, b)| (0..3).any(|k| (a[k] as i32 - b[k] as i32).abs() > 24))
            .count();
        let share = differ as f64 / (w * h) as f64;
        eprintln!(
            "{w}×{h}: the insect covers {:.1} % of the view",
            100.0 * share
        );
        shares.push(share);
        let _ = &sim;
    }
    assert!(
        shares[0] >= 0.12 && shares[1] >= 0.12 && shares[2] >= 0.08,
        "{shares:?}"
    );
}
