//! Shared by the image tests: reading a pixel, and where the body's middle is drawn.

use carausius_render::Camera;
use carausius_sim::Simulation;
use glam::Vec2;

/// RGB of the pixel at `p` of an RGBA image `w` × `h`, clamped to the image.
pub fn pixel(pixels: &[u8], (w, h): (u32, u32), p: Vec2) -> [i32; 3] {
    let i = ((p.y as u32).min(h - 1) * w + (p.x as u32).min(w - 1)) as usize * 4;
    [pixels[i] as i32, pixels[i + 1] as i32, pixels[i + 2] as i32]
}

/// Where the body's middle (20 mm behind the origin) is drawn in an image of `size` pixels.
pub fn body_in_image(camera: &Camera, sim: &Simulation, (w, h): (u32, u32)) -> Vec2 {
    let p = sim.frame().to_world(glam::DVec3::new(-20.0, 0.0, 0.0));
    camera
        .project(p.as_vec3(), Vec2::new(w as f32, h as f32))
        .expect("the body is in front of the camera")
}

/// The body's colour (green over red and blue).
pub fn greenish([r, g, b]: [i32; 3]) -> bool {
    g > r && g - b > 20
}

/// How far from `body` (pixels) the nearest pixel in the body's colour is, looked for within
/// 8 px: a leg or a rule arrow in front of the body may cover the one pixel where its middle
/// projects.
pub fn nearest_body_colour(pixels: &[u8], size: (u32, u32), body: Vec2) -> f32 {
    (-8i32..=8)
        .flat_map(|dy| (-8i32..=8).map(move |dx| Vec2::new(dx as f32, dy as f32)))
        .filter(|d| greenish(pixel(pixels, size, body + *d)))
        .map(|d| d.length())
        .fold(f32::INFINITY, f32::min)
}
