//! Body mechanics over irregular ground (paper, section 2; Cruse 1976a; Cruse, Riemenschneider
//! & Stammer 1989).
//!
//! Body height is not commanded. Each leg in its power stroke controls the distance between body
//! and ground like a spring: force k·(rest length − compression length) along the body's z axis.
//! The body's pose (height, pitch, roll) is where those springs balance its weight. For small
//! angles a stance tarsus at body (xᵢ, yᵢ) on ground of height gᵢ sits at body z
//! zᵢ ≈ gᵢ − H − θ·xᵢ − ρ·yᵢ, so force and moment balance are a 3 × 3 linear system in
//! (H, θ, ρ), solved afresh each time step (quasi-static: the model is kinematic).

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Parameters of the height control.
///
/// The paper gives the form (a linear spring per stance leg), not the constants. Ours: rest
/// length 10 mm, and a weight that compresses six springs by 2/3 mm each, so the insect stands
/// 9.3 mm high on six legs and about 8.7 mm on three: a height the legs of the geometry table
/// reach comfortably in the middle of their steps, stiff enough that a tripod sags by less
/// than a tenth. The centre of mass lies between the middle and hind coxae (x = −5 mm, the
/// middle coxae at 0 and the hind coxae at −11 mm), where the long abdomen puts it: Cruse
/// (1976a) found the middle and hind legs carrying most of the weight of the standing
/// animal, and the centre of mass between their coxae. The body settles into the balance with a time constant of
/// 20 ms, a tenth of the fastest power stroke.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BodyParams {
    /// Rest length of each stance leg's spring, mm.
    pub rest_length: f64,
    /// Body weight over one leg's stiffness, mm: six legs in stance each compress by a sixth.
    pub weight: f64,
    /// Centre of mass along the long axis, body frame, mm.
    pub centre_of_mass_x: f64,
    /// Time constant with which the body settles into the balance of its springs, s: the
    /// damping of a body with mass, so that a change of support (a touchdown, a lift-off) moves
    /// it smoothly rather than in one time step.
    pub settling_time: f64,
    /// A weak restoring stiffness of pitch and roll (mm² per leg stiffness), so that the pose
    /// stays defined when the stance legs are collinear. Small against Σx² ≈ 10³ mm².
    pub tilt_regularisation: f64,
    /// The margin below which the body slows for its legs, mm (the soft velocity controller,
    /// [`walking_speed`]).
    pub wait_margin: f64,
}

impl Default for BodyParams {
    fn default() -> Self {
        BodyParams {
            rest_length: 10.0,
            weight: 4.0,
            centre_of_mass_x: -5.0,
            settling_time: 0.02,
            tilt_regularisation: 1.0,
            wait_margin: 1.0,
        }
    }
}

impl BodyParams {
    /// Body height standing on flat ground with all six legs.
    pub fn nominal_height(&self) -> f64 {
        self.rest_length - self.weight / 6.0
    }
}

/// Where the body is in the world: x of its origin, height H of its origin, pitch θ (nose up
/// positive) and roll ρ (left side up positive). The body walks straight along world x.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Pose {
    pub x: f64,
    /// World y of the body's origin, mm (0 until it turns).
    pub y: f64,
    pub height: f64,
    pub pitch: f64,
    pub roll: f64,
    /// Heading, radians from the world x axis, counter-clockwise seen from above (0 until it
    /// turns).
    pub yaw: f64,
}

/// A pose with its trigonometry evaluated once, for many transforms.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    pub pose: Pose,
    sp: f64,
    cp: f64,
    sr: f64,
    cr: f64,
    sy: f64,
    cy: f64,
    /// The body has turned or moved sideways: the heading's rotation and y are applied (on a
    /// straight walk they are skipped, which leaves every bit as it was without them).
    turned: bool,
}

impl Frame {
    pub fn new(pose: Pose) -> Self {
        let (sp, cp) = libm::sincos(pose.pitch);
        let (sr, cr) = libm::sincos(pose.roll);
        let (sy, cy) = libm::sincos(pose.yaw);
        Frame {
            pose,
            sp,
            cp,
            sr,
            cr,
            sy,
            cy,
            turned: pose.yaw != 0.0 || pose.y != 0.0,
        }
    }

    /// The same frame for a pose that differs only in position (x, height): no trigonometry.
    /// Falls back to a new frame when the angles differ.
    pub fn moved_to(&self, pose: Pose) -> Frame {
        if pose.pitch == self.pose.pitch && pose.roll == self.pose.roll && pose.yaw == self.pose.yaw
        {
            Frame {
                pose,
                turned: pose.yaw != 0.0 || pose.y != 0.0,
                ..*self
            }
        } else {
            Frame::new(pose)
        }
    }

    pub fn cos_pitch(&self) -> f64 {
        self.cp
    }

    /// Body frame → world: roll about x, then pitch about y, then the heading about z, then
    /// translation.
    pub fn to_world(&self, p: DVec3) -> DVec3 {
        let (y, z) = (p.y * self.cr - p.z * self.sr, p.y * self.sr + p.z * self.cr);
        let (x, z) = (p.x * self.cp - z * self.sp, p.x * self.sp + z * self.cp);
        if self.turned {
            let (x, y) = (x * self.cy - y * self.sy, x * self.sy + y * self.cy);
            return DVec3::new(self.pose.x + x, self.pose.y + y, self.pose.height + z);
        }
        DVec3::new(self.pose.x + x, y, self.pose.height + z)
    }

    /// World → body frame: the inverse of [`Self::to_world`].
    pub fn to_body(&self, w: DVec3) -> DVec3 {
        let (x, wy) = if self.turned {
            let (x, y) = (w.x - self.pose.x, w.y - self.pose.y);
            (x * self.cy + y * self.sy, y * self.cy - x * self.sy)
        } else {
            (w.x - self.pose.x, w.y)
        };
        let z = w.z - self.pose.height;
        let (x, z) = (x * self.cp + z * self.sp, z * self.cp - x * self.sp);
        let (y, z) = (wy * self.cr + z * self.sr, z * self.cr - wy * self.sr);
        DVec3::new(x, y, z)
    }

    /// The body's long axis in the world, as a unit vector in the ground plane (its heading).
    pub fn heading(&self) -> (f64, f64) {
        (self.cy, self.sy)
    }

    /// World height of the point (x, 0, 0) of the body's long axis: [`Self::to_world`]'s z,
    /// the same bits without its terms of y and z (each adds a zero, which changes no sum
    /// that is later taken from a nonzero radius or height).
    pub fn axis_height(&self, x: f64) -> f64 {
        self.pose.height + x * self.sp
    }

    /// Body-frame z of the point at body (x, y, ·) whose world height is `world_z`.
    pub fn body_z_at(&self, x: f64, y: f64, world_z: f64) -> f64 {
        ((world_z - self.pose.height - x * self.sp) / self.cp - y * self.sr) / self.cr
    }
}

/// The body's walking speed for a commanded one, with the load condition (the soft velocity
/// controller the paper plans: "we plan to use a soft velocity controller for the movement in
/// the x direction", section 2). The legs on the ground carry the body; it walks only as
/// far as they carry it with static support. `margin_ahead` is the centre of mass's stability
/// margin after one time step at the commanded speed, `margin_now` its margin now: where the
/// step takes it towards an edge of the support polygon and leaves less than `wait_margin`,
/// the body slows in proportion and stops with half of `wait_margin` left: the rest is a
/// reserve for what moves the polygon while the body stands (its feet follow the body's
/// settling pitch and roll). So it never walks off its legs; a touchdown widens the polygon
/// and it goes on. Away from the edges, or moving into the polygon, it walks as commanded.
pub fn walking_speed(commanded: f64, margin_now: f64, margin_ahead: f64, wait_margin: f64) -> f64 {
    if margin_ahead >= wait_margin || margin_ahead >= margin_now {
        return commanded;
    }
    let reserve = 0.5 * wait_margin;
    commanded * ((margin_ahead - reserve) / reserve).clamp(0.0, 1.0)
}

/// A stance leg as the equilibrium sees it: body-frame tarsus (x, y) and the ground height
/// under it.
#[derive(Clone, Copy, Debug, Default)]
pub struct Support {
    pub x: f64,
    pub y: f64,
    pub ground: f64,
}

/// The pose (H, θ, ρ) where the stance springs balance the weight, or `None` where no standing
/// pose exists.
///
/// A leg can push but not pull: where the balance of all stance legs would stretch a spring
/// beyond its rest length (negative force), that leg is unloaded (it keeps its foothold but
/// carries nothing) and the balance is found again without it. With fewer than three loaded
/// legs the centre of mass lies outside the support and there is no standing pose.
pub fn equilibrium(params: &BodyParams, supports: &[Support]) -> Option<(f64, f64, f64)> {
    let n = supports.len().min(6);
    // Only the first `n` flags are read.
    let mut loaded = [true; 6];
    let mut n_loaded = n;
    loop {
        if n_loaded < 3 {
            return None;
        }
        // Every leg loaded at first: summed without the flags (the same sums).
        let [h, pitch, roll] = if n_loaded == n {
            balance(params, supports[..n].iter())?
        } else {
            let on = supports.iter().zip(&loaded).filter(|(_, l)| **l);
            balance(params, on.map(|(s, _)| s))?
        };
        let force = |s: &Support| params.rest_length + s.ground - h - pitch * s.x - roll * s.y;
        // Mostly every loaded leg pushes; then so does the weakest, and this is the pose (the
        // search below would find the same; it is needed where a leg pulls or a force is NaN).
        let pushing = supports[..n].iter().zip(&loaded);
        if pushing.fold(true, |all, (s, &l)| all & (!l || force(s) >= 0.0)) {
            return Some((h, pitch, roll));
        }
        // The loaded leg with the least force (the first of equals).
        let mut weakest: Option<(usize, f64)> = None;
        for (i, s) in supports[..n].iter().enumerate() {
            if !loaded[i] {
                continue;
            }
            let force = force(s);
            if weakest.is_none_or(|(_, f)| force.total_cmp(&f).is_lt()) {
                weakest = Some((i, force));
            }
        }
        let (weakest, force) = weakest?;
        if force >= 0.0 {
            return Some((h, pitch, roll));
        }
        loaded[weakest] = false;
        n_loaded -= 1;
    }
}

/// Force and moment balance over the loaded supports:
/// Σ (L0 + gᵢ − H − θxᵢ − ρyᵢ)·(1, xᵢ, yᵢ) = (W, W·x_c, 0), written as A·(H, θ, ρ) = b.
fn balance<'a>(params: &BodyParams, loaded: impl Iterator<Item = &'a Support>) -> Option<[f64; 3]> {
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for s in loaded {
        let v = [1.0, s.x, s.y];
        let free = params.rest_length + s.ground;
        // The upper triangle: A is symmetric (vᵢvⱼ = vⱼvᵢ, summed in the same order).
        for i in 0..3 {
            for j in i..3 {
                a[i][j] += v[i] * v[j];
            }
            b[i] += v[i] * free;
        }
    }
    (a[1][0], a[2][0], a[2][1]) = (a[0][1], a[0][2], a[1][2]);
    b[0] -= params.weight;
    b[1] -= params.weight * params.centre_of_mass_x;
    a[1][1] += params.tilt_regularisation;
    a[2][2] += params.tilt_regularisation;
    solve3(a, b)
}

/// Solves a 3 × 3 system by Cramer's rule (fixed operation order: the same bits everywhere).
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&a);
    if !d.is_finite() || d.abs() < 1e-12 {
        return None;
    }
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let mut m = a;
        for i in 0..3 {
            m[i][k] = b[i];
        }
        *o = det(&m) / d;
    }
    Some(out)
}

/// Static stability margin: the distance from the ground projection of the centre of mass to
/// the nearest edge of the support polygon (the convex hull of the stance tarsi), positive
/// inside, negative outside, `-inf` with fewer than three supports. Points are world (x, y).
pub fn stability_margin(centre: (f64, f64), points: &[(f64, f64)]) -> f64 {
    let mut hull = [(0.0, 0.0); 6];
    let n = convex_hull(points, &mut hull);
    hull_margin(centre, &hull[..n])
}

/// The margin of `centre` in a counter-clockwise convex hull (as [`convex_hull`] gives it):
/// as [`stability_margin`], `-inf` with fewer than three corners.
pub fn hull_margin(centre: (f64, f64), hull: &[(f64, f64)]) -> f64 {
    let n = hull.len();
    if n < 3 {
        return f64::NEG_INFINITY;
    }
    let mut margin = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (hull[i], hull[(i + 1) % n]);
        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
        let len = f64::sqrt(ex * ex + ey * ey);
        if len < 1e-12 {
            continue;
        }
        // Counter-clockwise hull: inside is to the left of each edge.
        let d = (ex * (centre.1 - a.1) - ey * (centre.0 - a.0)) / len;
        margin = crate::minmax::min(margin, d);
    }
    margin
}

/// Monotone-chain convex hull of up to six points, counter-clockwise, into `out`; returns its
/// size. No allocation.
pub fn convex_hull(points: &[(f64, f64)], out: &mut [(f64, f64); 6]) -> usize {
    let mut p = [(0.0, 0.0); 6];
    let n = points.len().min(6);
    p[..n].copy_from_slice(&points[..n]);
    let p = &mut p[..n];
    // By x, then y: an insertion sort, for six points as fast as the standard sort and a few
    // hundred bytes of the page's download instead of about 1.7 KB (BENCHMARKS.md).
    let after =
        |a: &(f64, f64), b: &(f64, f64)| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)).is_gt();
    for k in 1..n {
        let mut j = k;
        while j > 0 && after(&p[j - 1], &p[j]) {
            p.swap(j - 1, j);
            j -= 1;
        }
    }
    if n < 3 {
        out[..n].copy_from_slice(p);
        return n;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull = [(0.0, 0.0); 12];
    let mut k = 0;
    for &q in p.iter() {
        while k >= 2 && cross(hull[k - 2], hull[k - 1], q) <= 0.0 {
            k -= 1;
        }
        hull[k] = q;
        k += 1;
    }
    let lower = k + 1;
    for &q in p.iter().rev().skip(1) {
        while k >= lower && cross(hull[k - 2], hull[k - 1], q) <= 0.0 {
            k -= 1;
        }
        hull[k] = q;
        k += 1;
    }
    let size = (k - 1).min(6);
    out[..size].copy_from_slice(&hull[..size]);
    size
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn six(ground: f64) -> Vec<Support> {
        [(25.0, 13.0), (0.0, 15.0), (-18.0, 14.0)]
            .iter()
            .flat_map(|&(x, y)| [Support { x, y, ground }, Support { x, y: -y, ground }])
            .collect()
    }

    #[test]
    fn six_legs_on_flat_ground_stand_level_at_nominal_height() {
        let p = BodyParams::default();
        let (h, pitch, roll) = equilibrium(&p, &six(0.0)).unwrap();
        assert!((h - p.nominal_height()).abs() < 0.3, "h = {h}");
        assert!(pitch.abs() < 0.02 && roll.abs() < 1e-12);
    }

    #[test]
    fn raising_the_front_legs_pitches_the_body_up() {
        let p = BodyParams::default();
        let mut s = six(0.0);
        s[0].ground = 4.0;
        s[1].ground = 4.0;
        let (_, pitch, _) = equilibrium(&p, &s).unwrap();
        assert!(pitch > 0.03);
    }

    #[test]
    fn an_unloaded_leg_carries_nothing_and_without_support_there_is_no_pose() {
        let p = BodyParams::default();
        let mut s = six(0.0);
        // Raise a front pair high: the hind legs would have to pull, so they are unloaded and
        // the body rests on the other four.
        s[0].ground = 5.0;
        s[1].ground = 5.0;
        let (h, pitch, roll) = equilibrium(&p, &s).unwrap();
        let force = |l: &Support| p.rest_length + l.ground - h - pitch * l.x - roll * l.y;
        let pushing: Vec<(f64, &Support)> = s.iter().map(|l| (force(l).max(0.0), l)).collect();
        let total: f64 = pushing.iter().map(|(f, _)| f).sum();
        let moment: f64 = pushing.iter().map(|(f, l)| f * l.x).sum();
        assert!(
            (total - p.weight).abs() < 1e-9,
            "the pushing legs carry the weight"
        );
        // Up to the weak tilt regularisation, which carries ε·θ of the moment.
        let residual = (moment - p.weight * p.centre_of_mass_x).abs();
        assert!(residual <= p.tilt_regularisation * pitch.abs() + 1e-9);
        assert!(
            pushing.iter().any(|(f, _)| *f == 0.0),
            "some leg is unloaded"
        );
        // Centre of mass behind every support: no standing pose.
        let front_only: Vec<_> = s.iter().copied().filter(|x| x.x > 10.0).collect();
        let mut ahead = front_only.clone();
        ahead.push(Support {
            x: 20.0,
            y: 0.0,
            ground: 0.0,
        });
        assert_eq!(equilibrium(&p, &ahead), None);
        assert_eq!(equilibrium(&p, &s[..2]), None);
    }

    #[test]
    fn frame_round_trip() {
        let f = Frame::new(Pose {
            x: 3.0,
            y: 0.0,
            yaw: 0.0,
            height: 9.0,
            pitch: 0.1,
            roll: -0.05,
        });
        let p = DVec3::new(12.0, -5.0, -7.0);
        let w = f.to_world(p);
        assert!((f.body_z_at(p.x, p.y, w.z) - p.z).abs() < 1e-12);
        assert!((f.to_body(w) - p).length() < 1e-12);
    }

    #[test]
    fn margin_is_positive_inside_and_negative_outside() {
        let sq = [
            (0.0, 0.0),
            (10.0, 0.0),
            (10.0, 10.0),
            (0.0, 10.0),
            (5.0, 5.0),
        ];
        assert!((stability_margin((5.0, 5.0), &sq) - 5.0).abs() < 1e-12);
        assert!(stability_margin((12.0, 5.0), &sq) < 0.0);
        assert_eq!(stability_margin((0.0, 0.0), &sq[..2]), f64::NEG_INFINITY);
    }
}
