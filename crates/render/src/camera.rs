//! The camera the user drives: orbit, zoom and pan around a target, a follow mode that keeps
//! the insect in view, and fixed side and top views like the paper's Fig. 5. World frame: x
//! forward, y left, z up, millimetres.

use glam::{Mat4, Vec2, Vec3, Vec4, Vec4Swizzles};

/// How the camera is placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Free orbit around the target.
    Orbit,
    /// From the insect's right side, looking along +y (Fig. 5, lower part).
    Side,
    /// From above, looking down (Fig. 5, upper part).
    Top,
}

/// An orbit camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub view: View,
    /// Point looked at, world mm.
    pub target: Vec3,
    /// Azimuth around z from the −y axis (0: looking from the right side), radians.
    pub yaw: f32,
    /// Elevation above the ground plane, radians.
    pub pitch: f32,
    /// Distance from the target, mm.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov: f32,
    /// Keep the target on the insect as it walks.
    pub follow: bool,
    /// Where the target lies from the point followed, world mm: set by [`Camera::frame`] so
    /// that the insect, not the point followed, is in the middle of the image.
    pub offset: Vec3,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            view: View::Orbit,
            target: Vec3::new(0.0, 0.0, 5.0),
            // Nearly from the side, a little from the front: the insect's long axis lies
            // along the page's wide view, which it then fills. Chosen on the default walk's
            // poses at 1 to 3 s (2 s left out: the render crate's first-view test) in a
            // 900 × 320 view: at yaw -0.6 it covered 6 to 9 %, at -0.15 with pitch 0.6 12 to
            // 15 %, with pitch 0.5 13 to 16 % (the near and far feet leave less ground between
            // them); at 0.35 more, but the far legs are then drawn behind the body.
            yaw: -0.15,
            // High enough that the legs on the far side are seen against the ground above
            // the body.
            pitch: 0.5,
            distance: 140.0,
            fov: 0.7,
            follow: true,
            offset: Vec3::ZERO,
        }
    }
}

pub const MIN_DISTANCE: f32 = 30.0;
pub const MAX_DISTANCE: f32 = 600.0;

impl Camera {
    /// The first orbit for an image of aspect `aspect` (width / height): nearly from the side
    /// in a wide view (the default), where the insect's long axis lies along the width; more
    /// from the front and from above in a squarer one (a phone), where from the side the
    /// insect would fill a band across the middle and leave the rest to the ground's far end.
    pub fn first_orbit(self, aspect: f32) -> Camera {
        let d = Camera::default();
        // 0 from an aspect of 2.4 up (the page's wide view), 1 at a square and below.
        let k = if aspect.is_finite() {
            ((2.4 - aspect) / 1.4).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Camera {
            yaw: d.yaw - 0.55 * k,
            pitch: d.pitch + 0.3 * k,
            ..self
        }
    }

    /// Where the eye is.
    pub fn eye(&self) -> Vec3 {
        let (yaw, pitch) = match self.view {
            View::Orbit => (self.yaw, self.pitch),
            View::Side => (0.0, 0.0),
            View::Top => (0.0, std::f32::consts::FRAC_PI_2 - 1e-3),
        };
        let dir = Vec3::new(
            libm::sinf(yaw) * libm::cosf(pitch),
            -libm::cosf(yaw) * libm::cosf(pitch),
            libm::sinf(pitch),
        );
        self.target + dir * self.distance
    }

    /// View-projection matrix for an image of the given aspect ratio (width / height).
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        let up = if self.view == View::Top {
            Vec3::X
        } else {
            Vec3::Z
        };
        perspective(self.fov, aspect.max(0.1), 1.0, 4000.0) * look_at(self.eye(), self.target, up)
    }

    /// Turns the orbit by a drag of (dx, dy) pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.view = View::Orbit;
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-0.1, 1.5);
    }

    /// Zooms by a factor (> 1 moves away).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(MIN_DISTANCE, MAX_DISTANCE);
        }
    }

    /// Moves the target in the image plane by a drag of (dx, dy) pixels in an image `height`
    /// pixels high; stops following.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        self.follow = false;
        let (right, true_up) = self.image_axes();
        let scale = 2.0 * self.distance * libm::tanf(self.fov / 2.0) / height.max(1.0);
        self.target += (-right * dx + true_up * dy) * scale;
    }

    /// Frames `points` (world mm; the insect's outline) in an image of aspect `aspect` (width /
    /// height), in this view's direction: the target moves (and [`Camera::offset`] with it) so
    /// that the points' image is centred, and the distance becomes the one at which every point
    /// lies within the middle `fill` (0 to 1) of the image. The insect then fills the view
    /// whatever the canvas's shape. Non-finite points or aspect leave the camera as it is.
    pub fn frame(&mut self, points: &[Vec3], aspect: f32, fill: f32) {
        let valid = !points.is_empty() && points.iter().all(|p| p.is_finite());
        if !valid || !aspect.is_finite() || aspect <= 0.0 {
            return;
        }
        // The points' extent in normalised device coordinates, if all are in front.
        let extent = |c: &Camera| {
            let m = c.view_projection(aspect);
            let (mut lo, mut hi) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
            for p in points {
                let clip = m * p.extend(1.0);
                if clip.w <= 0.0 {
                    return None;
                }
                let ndc = clip.xy() / clip.w;
                lo = lo.min(ndc);
                hi = hi.max(ndc);
            }
            Some((lo, hi))
        };
        let fits = |c: &Camera| {
            extent(c).is_some_and(|(lo, hi)| lo.min_element() >= -fill && hi.max_element() <= fill)
        };
        let fit_distance = |c: &mut Camera| {
            let (mut near, mut far) = (MIN_DISTANCE, MAX_DISTANCE);
            let mut probe = *c;
            for _ in 0..30 {
                probe.distance = 0.5 * (near + far);
                if fits(&probe) {
                    far = probe.distance;
                } else {
                    near = probe.distance;
                }
            }
            c.distance = far;
        };
        fit_distance(self);
        // Centre the image of the points, then fit again; a few rounds settle it (the shift is
        // exact at the target's depth, perspective moves the rest a little).
        for _ in 0..4 {
            let Some((lo, hi)) = extent(self) else { break };
            let centre = 0.5 * (lo + hi);
            let (right, up) = self.image_axes();
            let half_height = self.distance * libm::tanf(self.fov / 2.0);
            let shift = right * centre.x * half_height * aspect + up * centre.y * half_height;
            self.target += shift;
            self.offset += shift;
            fit_distance(self);
        }
    }

    /// The image plane's right and up directions in the world.
    fn image_axes(&self) -> (Vec3, Vec3) {
        let forward = (self.target - self.eye()).normalize_or_zero();
        let up = if self.view == View::Top {
            Vec3::X
        } else {
            Vec3::Z
        };
        let right = forward.cross(up).normalize_or_zero();
        (right, right.cross(forward))
    }

    /// Follows the insect: the target moves to `focus` (in follow mode only).
    pub fn track(&mut self, focus: Vec3) {
        if self.follow {
            self.target = focus + self.offset;
        }
    }

    /// The pixel position of a world point in an image of `size` pixels, if it is in front of
    /// the camera.
    pub fn project(&self, p: Vec3, size: Vec2) -> Option<Vec2> {
        let clip = self.view_projection(size.x / size.y) * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.xy() / clip.w;
        Some(Vec2::new(
            (ndc.x + 1.0) * 0.5 * size.x,
            (1.0 - ndc.y) * 0.5 * size.y,
        ))
    }
}

/// Right-handed view matrix looking from `eye` at `target`.
pub fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Mat4 {
    let f = (target - eye).normalize_or_zero();
    let s = f.cross(up).normalize_or_zero();
    let u = s.cross(f);
    Mat4::from_cols(
        Vec4::new(s.x, u.x, -f.x, 0.0),
        Vec4::new(s.y, u.y, -f.y, 0.0),
        Vec4::new(s.z, u.z, -f.z, 0.0),
        Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// Right-handed perspective projection with depth in [0, 1], as wgpu expects.
pub fn perspective(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let h = 1.0 / libm::tanf(0.5 * fov_y);
    let w = h / aspect;
    let r = far / (near - far);
    Mat4::from_cols(
        Vec4::new(w, 0.0, 0.0, 0.0),
        Vec4::new(0.0, h, 0.0, 0.0),
        Vec4::new(0.0, 0.0, r, -1.0),
        Vec4::new(0.0, 0.0, r * near, 0.0),
    )
}

#[cfg(test)]
mod first_orbit_tests {
    use super::*;

    /// The share of an image of aspect `aspect` that the bounding box of the insect's outline
    /// covers, framed from `camera`'s angles.
    fn covered(camera: Camera, aspect: f32) -> f32 {
        let (_, s, _) = crate::reference_view();
        let mut c = Camera {
            target: s.focus,
            ..camera
        };
        c.frame(&s.outline, aspect, crate::FIRST_VIEW_FILL);
        let size = Vec2::new(aspect * 400.0, 400.0);
        let (lo, hi) = s.outline.iter().filter_map(|p| c.project(*p, size)).fold(
            (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)),
            |(lo, hi), p| (lo.min(p), hi.max(p)),
        );
        let d = (hi.min(size) - lo.max(Vec2::ZERO)).max(Vec2::ZERO);
        d.x * d.y / (size.x * size.y)
    }

    /// On a phone's nearly square view the first orbit shows the insect larger than the wide
    /// view's angles would; on the page's wide view it is the default.
    #[test]
    fn a_square_view_sees_the_insect_from_higher_and_more_from_the_front() {
        let wide = 900.0 / 320.0;
        assert_eq!(Camera::default().first_orbit(wide), Camera::default());
        for aspect in [390.0 / 388.0, 1.2, 4.0 / 3.0] {
            let (side, turned) = (
                covered(Camera::default(), aspect),
                covered(Camera::default().first_orbit(aspect), aspect),
            );
            assert!(
                turned > 1.2 * side,
                "aspect {aspect}: {side:.2} of the view from the side, {turned:.2} turned"
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_projects_to_the_image_centre_in_every_view() {
        for view in [View::Orbit, View::Side, View::Top] {
            let c = Camera {
                view,
                ..Camera::default()
            };
            let p = c.project(c.target, Vec2::new(800.0, 600.0)).unwrap();
            assert!(
                (p - Vec2::new(400.0, 300.0)).length() < 0.5,
                "{view:?}: {p}"
            );
        }
    }

    #[test]
    fn framing_fits_the_points_snugly_in_every_view_and_aspect() {
        let points: Vec<Vec3> = (0..40)
            .map(|k| {
                let f = k as f32 / 39.0;
                Vec3::new(
                    -70.0 + 95.0 * f,
                    30.0 * (7.0 * f).sin(),
                    12.0 * f * (1.0 - f),
                )
            })
            .collect();
        for view in [View::Orbit, View::Side, View::Top] {
            for aspect in [0.6, 1.0, 1.6, 2.4] {
                let mut c = Camera {
                    view,
                    target: Vec3::new(-22.0, 0.0, 5.0),
                    ..Camera::default()
                };
                c.frame(&points, aspect, 0.9);
                let size = Vec2::new(1000.0 * aspect, 1000.0);
                let (mut lo, mut hi) = (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN));
                for p in &points {
                    let px = c.project(*p, size).unwrap();
                    lo = lo.min(px);
                    hi = hi.max(px);
                }
                // Inside the image, and reaching the 90 % frame on one side or another.
                assert!(
                    lo.cmpge(Vec2::ZERO).all() && hi.cmple(size).all(),
                    "{view:?} {aspect}"
                );
                let edge = (lo / size)
                    .min_element()
                    .min((1.0 - hi / size).min_element());
                assert!(edge < 0.06, "{view:?} {aspect}: {edge} from the edge");
            }
        }
        // Nonsense leaves the camera as it was.
        let mut c = Camera::default();
        c.frame(&[Vec3::splat(f32::NAN)], 1.0, 0.9);
        c.frame(&[], 1.0, 0.9);
        c.frame(&points, f32::NAN, 0.9);
        assert_eq!(c, Camera::default());
    }

    #[test]
    fn the_side_view_looks_along_y_and_zoom_is_bounded() {
        let mut c = Camera {
            view: View::Side,
            ..Camera::default()
        };
        let e = c.eye() - c.target;
        assert!(e.x.abs() < 1e-3 && e.z.abs() < 1e-3 && e.y < 0.0);
        c.zoom(1e6);
        assert_eq!(c.distance, MAX_DISTANCE);
        c.zoom(f32::NAN);
        assert_eq!(c.distance, MAX_DISTANCE);
        c.pan(10.0, 0.0, 600.0);
        assert!(!c.follow);
    }
}
