//! Leg geometry: the natural proportions of *Carausius morosus*, the tilted α axis, closed-form
//! inverse and forward kinematics, joint limits and reach.
//!
//! Frames: body frame x forward along the long axis, y to the left, z up, origin at
//! the midpoint between the two middle-leg insertions. Millimetres and radians throughout.
//!
//! ## The joints and our convention for the α axis
//! Each leg has three hinge joints (paper, Fig. 1d):
//! - **α**, thorax–coxa: protraction (+) / retraction (−), the forward–backward swing of the leg;
//! - **β**, coxa–trochanter: levation (+) / depression (−), all up–down movement;
//! - **γ**, femur–tibia: flexion, 0 with the tibia straight in line with the femur, positive as
//!   the tibia folds down. β and γ axes are parallel.
//!
//! The α axis is not orthogonal to the body frame. We build it from the Walknet/Hector mounting
//! angles: the leg-plane azimuth φ (angle of the leg's outward direction `o` from the forward
//! long axis, mirrored on the right side) and the tilt ψ, by which the α axis leans from the
//! vertical in the vertical plane that contains `o`:
//! `a = cos ψ · ẑ + sin ψ · o`. With ψ = −30° the axis leans towards the body's midline and the
//! coxa, always perpendicular to it, points outward and 30° upward at α = 0. The coxa, femur and
//! tibia then lie in one plane that contains the α axis (the *leg plane*); α turns that plane
//! about `a`. The zero offset χ is where the joint's own α reading is zero:
//! `α = α_plane + χ`, with `α_plane` the turn of the leg plane from azimuth φ.
//!
//! This makes the inverse kinematics closed form: the component of the tarsus along `a` and the
//! direction of the rest give α; the distance in the leg plane gives γ by the law of cosines
//! and β by two `atan2`. Transcendental functions come from `libm`, so that the same bits come
//! out on every platform.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// One of the six legs. Order (used in every array, in the trace and in the CSV): L1 L2 L3 R1 R2
/// R3; 1 = front (prothoracic), 2 = middle (mesothoracic), 3 = hind (metathoracic).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum LegId {
    L1,
    L2,
    L3,
    R1,
    R2,
    R3,
}

/// Which side of the body a leg is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
}

/// Which thoracic segment carries a leg.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Segment {
    Front = 0,
    Middle = 1,
    Hind = 2,
}

impl LegId {
    /// All legs in their canonical order.
    pub const ALL: [LegId; 6] = [
        LegId::L1,
        LegId::L2,
        LegId::L3,
        LegId::R1,
        LegId::R2,
        LegId::R3,
    ];

    pub const fn index(self) -> usize {
        self as usize
    }

    pub const fn from_index(i: usize) -> LegId {
        LegId::ALL[i % 6]
    }

    pub const fn name(self) -> &'static str {
        ["L1", "L2", "L3", "R1", "R2", "R3"][self as usize]
    }

    pub const fn side(self) -> Side {
        if (self as usize) < 3 {
            Side::Left
        } else {
            Side::Right
        }
    }

    pub const fn segment(self) -> Segment {
        // A match rather than a table indexed by `self as usize % 3`: the table was built on
        // the stack at every call in the time step.
        match self {
            LegId::L1 | LegId::R1 => Segment::Front,
            LegId::L2 | LegId::R2 => Segment::Middle,
            LegId::L3 | LegId::R3 => Segment::Hind,
        }
    }

    /// +1 on the left (y > 0), −1 on the right.
    pub const fn sign(self) -> f64 {
        match self.side() {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The leg on the other side of the same segment.
    pub const fn contralateral(self) -> LegId {
        LegId::from_index((self as usize + 3) % 6)
    }

    /// The next leg towards the head on the same side, if any.
    pub const fn rostral(self) -> Option<LegId> {
        match self.segment() {
            Segment::Front => None,
            _ => Some(LegId::from_index(self as usize - 1)),
        }
    }

    /// The next leg towards the tail on the same side, if any.
    pub const fn caudal(self) -> Option<LegId> {
        match self.segment() {
            Segment::Hind => None,
            _ => Some(LegId::from_index(self as usize + 1)),
        }
    }

    /// Parses `L1`…`R3` (case-insensitive).
    pub fn parse(s: &str) -> Option<LegId> {
        LegId::ALL
            .into_iter()
            .find(|l| l.name().eq_ignore_ascii_case(s.trim()))
    }
}

impl std::fmt::Display for LegId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Measured morphology of one leg pair and the mounting of its α axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegMorphology {
    /// Insertion (thorax–coxa joint) along the long axis, mm.
    pub insertion_x: f64,
    /// Insertion distance from the midline, mm (mirrored on the right).
    pub insertion_y: f64,
    /// Segment lengths, mm.
    pub coxa: f64,
    pub femur: f64,
    pub tibia: f64,
    /// Leg-plane azimuth φ from the forward long axis, radians.
    pub azimuth: f64,
    /// Tilt ψ of the α axis from the vertical, radians (see the module doc).
    pub tilt: f64,
    /// Zero offset χ of the α reading, radians.
    pub zero_offset: f64,
}

/// Range of motion of each joint, radians, in the joint's own reading (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointLimits {
    pub alpha: [f64; 2],
    pub beta: [f64; 2],
    pub gamma: [f64; 2],
}

/// Lengths of the body segments, mm, front to back.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyMorphology {
    pub head: f64,
    pub prothorax: f64,
    pub mesothorax: f64,
    pub metathorax: f64,
    pub abdomen: f64,
    /// Radius of the (round, slender) body, mm; for clearance over the ground.
    pub radius: f64,
}

impl BodyMorphology {
    /// The x extent of each body part in the body frame, head first:
    /// head, prothorax, mesothorax, metathorax, abdomen. The mesothorax ends at the middle-leg
    /// insertions (x = 0); the others follow on either side.
    pub fn parts(&self) -> [(f64, f64); 5] {
        let meso = (0.0, self.mesothorax);
        let pro = (meso.1, meso.1 + self.prothorax);
        let head = (pro.1, pro.1 + self.head);
        let meta = (-self.metathorax, 0.0);
        let abdomen = (meta.0 - self.abdomen, meta.0);
        [
            (head.1, head.0),
            (pro.1, pro.0),
            (meso.1, meso.0),
            (meta.1, meta.0),
            (abdomen.1, abdomen.0),
        ]
    }

    /// Foremost and hindmost x of the body.
    pub fn extent(&self) -> (f64, f64) {
        let p = self.parts();
        (p[0].0, p[4].1)
    }
}

/// The insect's geometry, from the literature (sources below).
///
/// Sources: segment lengths and insertions from the measured morphology of one adult
/// *Carausius morosus* (Dürr lab motion-capture data); α-axis mounting (φ, ψ, χ) from the
/// Walknet robot Hector, a scaled stick insect. Joint limits are ours: wide enough for the
/// walking workspace with a margin, narrow enough that "full extension" means something.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Geometry {
    /// Front, middle, hind leg pair.
    pub legs: [LegMorphology; 3],
    /// Front, middle, hind joint limits.
    pub limits: [JointLimits; 3],
    pub body: BodyMorphology,
}

const fn deg(d: f64) -> f64 {
    d * std::f64::consts::PI / 180.0
}

impl Default for Geometry {
    fn default() -> Self {
        let leg = |x, coxa, femur, tibia, azimuth, zero| LegMorphology {
            insertion_x: x,
            insertion_y: 2.5,
            coxa,
            femur,
            tibia,
            azimuth: deg(azimuth),
            tilt: deg(-30.0),
            zero_offset: deg(zero),
        };
        let limits = |alpha: [f64; 2]| JointLimits {
            alpha: [deg(alpha[0]), deg(alpha[1])],
            beta: [deg(-70.0), deg(90.0)],
            gamma: [deg(12.0), deg(165.0)],
        };
        Geometry {
            legs: [
                leg(18.0, 1.5, 16.6, 15.3, 80.0, 11.5),
                leg(0.0, 1.5, 11.4, 11.2, 90.0, 0.0),
                leg(-11.0, 1.5, 14.5, 14.4, 115.0, -28.3),
            ],
            // α ranges differ with the zero offsets χ and the step plans; each spans the leg's
            // walking range with some 20° to spare. (The tarsus planes lie only 10–12 mm
            // outside the insertions, so the leg plane turns through a wide angle in a step.)
            limits: [
                limits([-60.0, 100.0]),
                limits([-75.0, 75.0]),
                limits([-100.0, 55.0]),
            ],
            body: BodyMorphology {
                head: 4.2,
                prothorax: 3.7,
                mesothorax: 17.3,
                metathorax: 11.7,
                abdomen: 35.0,
                radius: 1.0,
            },
        }
    }
}

/// The three joint angles of one leg, radians.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointAngles {
    pub alpha: f64,
    pub beta: f64,
    pub gamma: f64,
}

/// Why a tarsus position has no inverse kinematic solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unreachable {
    /// Farther than coxa + femur + tibia allow.
    TooFar,
    /// Closer to the coxa–trochanter joint than |femur − tibia|.
    TooClose,
    /// On the α axis itself, where α is undefined.
    OnAxis,
}

impl std::fmt::Display for Unreachable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Unreachable::TooFar => "target beyond the leg's full extension",
            Unreachable::TooClose => "target closer than the folded leg can reach",
            Unreachable::OnAxis => "target on the alpha axis",
        })
    }
}

/// Positions of the joints of a posed leg, body frame: insertion (α), coxa end (β), knee (γ),
/// tarsus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegPose {
    pub insertion: DVec3,
    pub coxa_end: DVec3,
    pub knee: DVec3,
    pub tarsus: DVec3,
}

/// One leg's kinematic chain, precomputed from its morphology: the α axis `axis`, the coxa
/// direction at α_plane = 0 `u0`, and `f0`, the direction into which protraction turns it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegKinematics {
    pub origin: DVec3,
    pub axis: DVec3,
    u0: DVec3,
    f0: DVec3,
    pub coxa: f64,
    pub femur: f64,
    pub tibia: f64,
    zero_offset: f64,
    pub limits: JointLimits,
    /// Directions (cos, sin) of the α_plane limits, for the trig-free reach test.
    alpha_lo: (f64, f64),
    alpha_hi: (f64, f64),
    /// cos of the γ limits: γ ≥ γ_min ⇔ cos γ ≤ cos_gamma_min.
    cos_gamma_min: f64,
    cos_gamma_max: f64,
    /// Distance of the tarsus from the coxa's end at the γ limits (folded, extended), mm.
    nearest: f64,
    farthest: f64,
}

/// Distance from the α axis below which a tarsus counts as on it (α undefined), mm.
const ON_AXIS: f64 = 1e-9;

/// What [`LegKinematics::reach_clearance`] leaves for rounding, mm: far more than the error of
/// its arithmetic (about 10⁻¹⁴ mm), far less than a time step's movement.
pub const REACH_SLACK: f64 = 1e-6;

/// A ball of tarsus positions known to lie within a leg's reach, so that the reach test of a
/// position inside it needs no arithmetic beyond a distance: the test runs for every leg in
/// every time step, and a leg moves a fraction of a millimetre per step, mostly well inside
/// its reach. The answer is the one [`LegKinematics::within_reach`] gives, bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachBall {
    centre: DVec3,
    radius_sq: f64,
}

impl ReachBall {
    /// No position known yet.
    pub const EMPTY: ReachBall = ReachBall {
        centre: DVec3::ZERO,
        radius_sq: -1.0,
    };

    /// [`LegKinematics::within_reach`], from the ball where it answers, else computed (and
    /// the ball moved to `p`).
    pub fn within_reach(&mut self, kin: &LegKinematics, p: DVec3) -> bool {
        if (p - self.centre).length_squared() < self.radius_sq {
            return true;
        }
        match kin.reach_clearance(p) {
            Some(d) => {
                *self = ReachBall {
                    centre: p,
                    radius_sq: d * d,
                };
                true
            }
            None => false,
        }
    }
}

impl LegKinematics {
    pub fn new(leg: LegId, geometry: &Geometry) -> Self {
        let m = &geometry.legs[leg.segment() as usize];
        let s = leg.sign();
        let origin = DVec3::new(m.insertion_x, s * m.insertion_y, 0.0);
        let outward = DVec3::new(libm::cos(m.azimuth), s * libm::sin(m.azimuth), 0.0);
        let axis = DVec3::Z * libm::cos(m.tilt) + outward * libm::sin(m.tilt);
        let u0 = outward * libm::cos(m.tilt) - DVec3::Z * libm::sin(m.tilt);
        let mut f0 = axis.cross(u0);
        if f0.x < 0.0 {
            f0 = -f0;
        }
        let limits = geometry.limits[leg.segment() as usize];
        let (f, t) = (m.femur, m.tibia);
        let reach =
            |gamma: f64| f64::sqrt((f * f + t * t + 2.0 * f * t * libm::cos(gamma)).max(0.0));
        let plane = |a: f64| {
            let p = a - m.zero_offset;
            (libm::cos(p), libm::sin(p))
        };
        LegKinematics {
            origin,
            axis,
            u0,
            f0,
            coxa: m.coxa,
            femur: m.femur,
            tibia: m.tibia,
            zero_offset: m.zero_offset,
            limits,
            alpha_lo: plane(limits.alpha[0]),
            alpha_hi: plane(limits.alpha[1]),
            cos_gamma_min: libm::cos(limits.gamma[0]),
            cos_gamma_max: libm::cos(limits.gamma[1]),
            nearest: reach(limits.gamma[1]),
            farthest: reach(limits.gamma[0]),
        }
    }

    /// The leg-plane coordinates of a tarsus position: (cos, sin) components of the plane's
    /// direction scaled by the distance from the axis, the radial distance beyond the coxa, and
    /// the height along the axis.
    fn plane_coordinates(&self, p: DVec3) -> (f64, f64, f64, f64) {
        let d = p - self.origin;
        let h = d.dot(self.axis);
        let perp = d - self.axis * h;
        let cu = perp.dot(self.u0);
        let cf = perp.dot(self.f0);
        (cu, cf, h, f64::sqrt(cu * cu + cf * cf))
    }

    /// Closed-form inverse kinematics: joint angles that put the tarsus at `p` (body frame), or
    /// why none exist. The knee points up (γ ≥ 0), as in the insect.
    pub fn inverse(&self, p: DVec3) -> Result<JointAngles, Unreachable> {
        let (cu, cf, h, rho) = self.plane_coordinates(p);
        if rho < ON_AXIS {
            return Err(Unreachable::OnAxis);
        }
        let r = rho - self.coxa;
        let cos_gamma = self.cos_gamma(r, h);
        if cos_gamma > 1.0 {
            return Err(Unreachable::TooFar);
        }
        if cos_gamma < -1.0 {
            return Err(Unreachable::TooClose);
        }
        Ok(self.angles(cu, cf, h, r, cos_gamma))
    }

    /// The posture nearest to an unreachable target: the leg fully extended (or folded) towards
    /// it. Equal to [`Self::inverse`] where that succeeds.
    pub fn inverse_nearest(&self, p: DVec3) -> JointAngles {
        let (cu, cf, h, rho) = self.plane_coordinates(p);
        let (cu, cf) = if rho < ON_AXIS { (1.0, 0.0) } else { (cu, cf) };
        let r = rho - self.coxa;
        let cos_gamma = self.cos_gamma(r, h).clamp(-1.0, 1.0);
        self.angles(cu, cf, h, r, cos_gamma)
    }

    /// The angles from leg-plane coordinates, once cos γ is known to lie in [−1, 1].
    fn angles(&self, cu: f64, cf: f64, h: f64, r: f64, cos_gamma: f64) -> JointAngles {
        let (f, t) = (self.femur, self.tibia);
        let gamma = libm::acos(cos_gamma);
        let beta = libm::atan2(h, r) + libm::atan2(t * libm::sin(gamma), f + t * cos_gamma);
        JointAngles {
            alpha: libm::atan2(cf, cu) + self.zero_offset,
            beta,
            gamma,
        }
    }

    /// cos γ for leg-plane coordinates (r beyond the coxa, h along the axis): law of cosines.
    fn cos_gamma(&self, r: f64, h: f64) -> f64 {
        let (f, t) = (self.femur, self.tibia);
        (r * r + h * h - f * f - t * t) / (2.0 * f * t)
    }

    /// Forward kinematics: where each joint and the tarsus are for the given angles.
    pub fn pose(&self, q: JointAngles) -> LegPose {
        let a = q.alpha - self.zero_offset;
        let u = self.u0 * libm::cos(a) + self.f0 * libm::sin(a);
        let dir = |angle: f64| u * libm::cos(angle) + self.axis * libm::sin(angle);
        let coxa_end = self.origin + u * self.coxa;
        let knee = coxa_end + dir(q.beta) * self.femur;
        let tarsus = knee + dir(q.beta - q.gamma) * self.tibia;
        LegPose {
            insertion: self.origin,
            coxa_end,
            knee,
            tarsus,
        }
    }

    /// Forward kinematics of the tarsus alone.
    pub fn forward(&self, q: JointAngles) -> DVec3 {
        self.pose(q).tarsus
    }

    /// True when the tarsus at `p` can be reached with α and γ inside their limits. This is the
    /// model's reach: a stance leg that cannot retract further is *fully extended*. It runs every
    /// time step, so it avoids trigonometry: α is tested against the limit directions by cross
    /// products, γ by its cosine.
    pub fn within_reach(&self, p: DVec3) -> bool {
        let (cu, cf, h, rho) = self.plane_coordinates(p);
        if rho < ON_AXIS {
            return false;
        }
        let cross = |a: (f64, f64), b: (f64, f64)| a.0 * b.1 - a.1 * b.0;
        if cross(self.alpha_lo, (cu, cf)) < 0.0 || cross((cu, cf), self.alpha_hi) < 0.0 {
            return false;
        }
        let cos_gamma = self.cos_gamma(rho - self.coxa, h);
        cos_gamma <= self.cos_gamma_min && cos_gamma >= self.cos_gamma_max
    }

    /// The reach test of [`Self::within_reach`] with a clearance: `Some(d)` when `p` is within
    /// reach and so is every point closer to it than `d` (mm); `None` when `p` is out of reach.
    ///
    /// Each condition of the test is a function of `p` that changes no faster than `p` moves
    /// (its gradient has length at most 1): the distance from the α axis; the two cross products
    /// of the α limits, which are components of the tarsus's offset from the axis along unit
    /// vectors; and the distance from the tarsus to the circle the coxa's end turns on, whose
    /// square fixes cos γ. So the smallest of their margins is a distance the tarsus can move
    /// without leaving the reach, less [`REACH_SLACK`] for rounding.
    pub fn reach_clearance(&self, p: DVec3) -> Option<f64> {
        if !self.within_reach(p) {
            return None;
        }
        let (cu, cf, h, rho) = self.plane_coordinates(p);
        let cross = |a: (f64, f64), b: (f64, f64)| a.0 * b.1 - a.1 * b.0;
        let r = rho - self.coxa;
        let d = f64::sqrt(r * r + h * h);
        use crate::minmax::{max, min};
        let margin = min(
            min(
                min(
                    min(rho - ON_AXIS, cross(self.alpha_lo, (cu, cf))),
                    cross((cu, cf), self.alpha_hi),
                ),
                d - self.nearest,
            ),
            self.farthest - d,
        );
        Some(max(margin - REACH_SLACK, 0.0))
    }

    /// True when the angles lie inside all three joint limits.
    pub fn within_limits(&self, q: JointAngles) -> bool {
        let l = &self.limits;
        let inside = |v: f64, r: [f64; 2]| v >= r[0] && v <= r[1];
        inside(q.alpha, l.alpha) && inside(q.beta, l.beta) && inside(q.gamma, l.gamma)
    }
}

/// The kinematic chains of all six legs.
pub fn all_legs(geometry: &Geometry) -> [LegKinematics; 6] {
    LegId::ALL.map(|leg| LegKinematics::new(leg, geometry))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn leg_naming_and_neighbours() {
        assert_eq!(LegId::R2.contralateral(), LegId::L2);
        assert_eq!(LegId::L2.rostral(), Some(LegId::L1));
        assert_eq!(LegId::R3.caudal(), None);
        assert_eq!(LegId::parse("r3"), Some(LegId::R3));
        assert_eq!(LegId::parse("X9"), None);
    }

    #[test]
    fn inverse_then_forward_round_trips_and_reports_unreachable() {
        let g = Geometry::default();
        for k in all_legs(&g) {
            let p = k.origin + DVec3::new(3.0, 10.0 * k.origin.y.signum(), -8.0);
            let q = k.inverse(p).expect("reachable");
            assert!((k.forward(q) - p).length() < 1e-9);
            let far = k.origin + DVec3::new(0.0, 100.0 * k.origin.y.signum(), 0.0);
            assert_eq!(k.inverse(far), Err(Unreachable::TooFar));
            assert!(!k.within_reach(far));
        }
    }

    #[test]
    fn the_reach_ball_answers_as_the_reach_test() {
        // Random walks through each leg's workspace and beyond, with steps from a micrometre
        // to several millimetres, crossing the reach's boundary many times.
        let g = Geometry::default();
        let mut rng = crate::rng::SplitMix64::new(12);
        let (mut inside, mut outside, mut cached) = (0, 0, 0);
        for k in all_legs(&g) {
            let mut ball = ReachBall::EMPTY;
            let side = k.origin.y.signum();
            let mut p = k.origin + DVec3::new(0.0, 12.0 * side, -9.0);
            for n in 0..40_000 {
                let step = [1e-3, 0.05, 0.3, 3.0][n % 4];
                let dir = DVec3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                );
                p += dir * step;
                // Drawn back towards the workspace when it strays far.
                if (p - k.origin).length() > 40.0 {
                    p = k.origin
                        + DVec3::new(rng.range(-25.0, 25.0), 12.0 * side, rng.range(-15.0, 5.0));
                }
                let before = ball;
                let answer = ball.within_reach(&k, p);
                assert_eq!(answer, k.within_reach(p), "{p:?}");
                cached += (ball == before && answer) as usize;
                if answer {
                    inside += 1;
                } else {
                    outside += 1;
                }
            }
        }
        assert!(
            inside > 10_000 && outside > 10_000,
            "{inside} in, {outside} out"
        );
        assert!(cached > 10_000, "the ball answered {cached} times");
    }

    #[test]
    fn body_parts_are_contiguous() {
        let b = Geometry::default().body;
        let parts = b.parts();
        for w in parts.windows(2) {
            assert_eq!(w[0].1, w[1].0);
        }
        assert_eq!(parts[2].1, 0.0);
    }
}
