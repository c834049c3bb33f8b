//! What is drawn, as plain data: the insect posed from the simulation's joint angles, tarsus
//! contacts and trails, the support polygon and the centre of mass, the coordination rules'
//! arrows, and the part of the ground around it. No GPU here, so it is tested natively like any
//! other code.

use carausius_sim::coordination::{ACTING_SHIFT, Neighbours, PathId, PerPath};
use carausius_sim::{LegId, Simulation, Terrain};
use glam::{DVec3, Mat4, Quat, Vec3};

/// The solids the renderer knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Unit cylinder along +z, radius 1, from z = 0 to z = 1.
    Cylinder,
    /// Unit cone along +z, base radius 1 at z = 0, apex at z = 1.
    Cone,
    /// Unit sphere.
    Sphere,
}

/// One solid: its shape, where it is and its colour (linear RGB; alpha unused).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Part {
    pub shape: Shape,
    pub model: Mat4,
    pub colour: [f32; 4],
}

/// Colours of the six legs, as in the plots (L1 … R3).
pub const LEG_COLOURS: [[f32; 3]; 6] = [
    [0.70, 0.09, 0.17],
    [0.84, 0.38, 0.30],
    [0.96, 0.65, 0.51],
    [0.13, 0.40, 0.67],
    [0.26, 0.58, 0.76],
    [0.57, 0.77, 0.87],
];
/// The body's colour: a green-brown stick.
pub const BODY_COLOUR: [f32; 3] = [0.42, 0.50, 0.20];
pub const GROUND_COLOUR: [f32; 3] = [0.93, 0.91, 0.85];
pub const BACKGROUND: [f64; 3] = [0.80, 0.86, 0.92];
/// Colours of the seven rule paths, in the order of [`PathId::ALL`], as in the plots
/// (`carausius_plot::svg::RULE_COLOURS`): one hue per rule, the contralateral path lighter.
pub const RULE_COLOURS: PerPath<[f32; 3]> = [
    [0.851, 0.373, 0.008],
    [0.992, 0.722, 0.388],
    [0.106, 0.620, 0.467],
    [0.498, 0.804, 0.733],
    [0.459, 0.439, 0.702],
    [0.737, 0.741, 0.863],
    [0.906, 0.161, 0.541],
];
/// The support polygon's edges while the centre of mass is inside it, and when it is not.
pub const SUPPORT_COLOUR: [f32; 3] = [0.10, 0.55, 0.25];
pub const UNSTABLE_COLOUR: [f32; 3] = [0.84, 0.10, 0.11];
/// A stance foot its load holds on the ground past its thPEP, as the step pattern's orange
/// squares (`#f28e2b`): its contact dot, larger.
pub const LOAD_HELD_COLOUR: [f32; 3] = [0.949, 0.557, 0.169];

/// Options of what to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneOptions {
    /// Draw a dot under each tarsus that is on the ground.
    pub contacts: bool,
    /// Highlight this leg (selected or held).
    pub highlight: Option<LegId>,
    /// Draw the support polygon (the convex hull of the stance tarsi) and the centre of mass
    /// on the ground: green edges while the centre of mass is inside, red when it is not.
    pub support: bool,
    /// Draw each leg's shadow straight below it, so that legs far from the camera stand out
    /// from the ground.
    pub shadows: bool,
    /// Draw an arrow from sender to receiver for each rule path acting now (see
    /// [`rule_arrows`]).
    pub rule_arrows: bool,
}

impl Default for SceneOptions {
    fn default() -> Self {
        SceneOptions {
            contacts: true,
            highlight: None,
            support: true,
            shadows: true,
            rule_arrows: true,
        }
    }
}

/// A scene: the solids, the ground, and the point the camera follows.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub parts: Vec<Part>,
    pub terrain: Terrain,
    /// The body's middle (halfway between head and abdomen tip), world mm: the point the
    /// camera looks at and follows.
    pub focus: Vec3,
    /// The insect's outline for framing, world mm: every joint of every leg, the ends of the
    /// body parts, and each leg's joints at the ends of its step ([`step_reach`]), so that a
    /// view framed on it holds the insect in every pose of its walk, whenever it is framed.
    pub outline: Vec<Vec3>,
    /// The rule arrows drawn.
    pub arrows: Vec<RuleArrow>,
    /// The support polygon's edges drawn.
    pub support_edges: usize,
    /// In compare mode, the terrain of the second insect, whose ground is drawn beside this
    /// one's (moved by [`BESIDE`]).
    pub beside: Option<Terrain>,
}

/// Where a second insect (compare mode's B) walks, relative to the first, world mm: more than a
/// body length with its legs' reach ahead and a little to the right, so that in no view (orbit,
/// side, top) one hides the other (the test `a_second_insect_is_never_hidden_by_the_first`),
/// and both are seen at about the same distance.
pub const BESIDE: Vec3 = Vec3::new(130.0, -20.0, 0.0);

impl Scene {
    /// Adds `other`, the scene of a second insect on its own ground, moved by [`BESIDE`]: the
    /// view then follows and frames both.
    pub fn add_beside(&mut self, other: Scene) {
        let shift = Mat4::from_translation(BESIDE);
        self.parts.extend(other.parts.into_iter().map(|mut p| {
            p.model = shift * p.model;
            p
        }));
        self.focus = (self.focus + other.focus + BESIDE) * 0.5;
        self.beside = Some(other.terrain);
        self.outline
            .extend(other.outline.into_iter().map(|p| p + BESIDE));
    }
}

/// Body radii of each part, mm: head, prothorax, mesothorax, metathorax, abdomen.
const RADII: [f32; 5] = [1.5, 1.3, 1.4, 1.5, 1.3];
/// Leg radii, mm: coxa, femur, tibia; about twice life, so that every leg reads at the size
/// of a page's view.
const LEG_RADIUS: [f32; 3] = [1.1, 1.0, 0.9];

fn v(p: DVec3) -> Vec3 {
    p.as_vec3()
}

/// A flat cylinder from `a` to `b` lying on the ground, `r` wide on each side (a shadow).
pub fn stripe(a: Vec3, b: Vec3, r: f32, colour: [f32; 3]) -> Part {
    let d = b - a;
    let side = Vec3::Z.cross(d).normalize_or(Vec3::Y);
    let up = d.cross(side).normalize_or(Vec3::Z);
    Part {
        shape: Shape::Cylinder,
        model: Mat4::from_cols(
            (up * 0.02).extend(0.0),
            (side * r).extend(0.0),
            d.extend(0.0),
            a.extend(1.0),
        ),
        colour: [colour[0], colour[1], colour[2], 1.0],
    }
}

/// An arrow from `a` to `b`: a shaft of radius `r` and a head three times as wide.
pub fn arrow(a: Vec3, b: Vec3, r: f32, colour: [f32; 3]) -> [Part; 2] {
    let d = b - a;
    let len = d.length().max(1e-6);
    let head = (4.0 * r + 0.8).min(0.5 * len);
    let neck = a + d * ((len - head) / len);
    let rot = Quat::from_rotation_arc(Vec3::Z, d / len);
    [
        segment(a, neck, r, colour),
        Part {
            shape: Shape::Cone,
            model: Mat4::from_scale_rotation_translation(
                Vec3::new(3.0 * r, 3.0 * r, head),
                rot,
                neck,
            ),
            colour: [colour[0], colour[1], colour[2], 1.0],
        },
    ]
}

/// A cylinder from `a` to `b` of radius `r`.
pub fn segment(a: Vec3, b: Vec3, r: f32, colour: [f32; 3]) -> Part {
    let d = b - a;
    let len = d.length().max(1e-6);
    let rot = Quat::from_rotation_arc(Vec3::Z, d / len);
    Part {
        shape: Shape::Cylinder,
        model: Mat4::from_scale_rotation_translation(Vec3::new(r, r, len), rot, a),
        colour: [colour[0], colour[1], colour[2], 1.0],
    }
}

/// A sphere (ellipsoid with `scale`) at `c`.
pub fn ball(c: Vec3, scale: Vec3, rot: Quat, colour: [f32; 3]) -> Part {
    Part {
        shape: Shape::Sphere,
        model: Mat4::from_scale_rotation_translation(scale, rot, c),
        colour: [colour[0], colour[1], colour[2], 1.0],
    }
}

/// The world positions of each leg's joints, from the simulation's joint angles by forward
/// kinematics: insertion, coxa end, knee, tarsus.
pub fn leg_joints(sim: &Simulation) -> [[Vec3; 4]; 6] {
    let frame = sim.frame();
    LegId::ALL.map(|leg| {
        let q = sim.joint_angles(leg);
        let p = sim.kinematics()[leg.index()].pose(q);
        [p.insertion, p.coxa_end, p.knee, p.tarsus].map(|x| v(frame.to_world(x)))
    })
}

/// Where the view's labels stand, world mm: each leg's name a little above its knee (the
/// leg's highest joint) and "head" just in front of the head.
pub fn label_points(sim: &Simulation) -> [(&'static str, Vec3); 7] {
    let joints = leg_joints(sim);
    let frame = sim.frame();
    let (front, _) = sim.scenario().geometry.body.extent();
    let mut out = [("head", v(frame.to_world(DVec3::new(front + 3.0, 0.0, 2.0)))); 7];
    for leg in LegId::ALL {
        out[leg.index()] = (leg.name(), joints[leg.index()][2] + Vec3::Z * 3.0);
    }
    out
}

/// Each leg's joints (world mm) with its tarsus along its step: from its plan's PEP to its AEP,
/// a millimetre beyond each (where the turning points fall), in quarters, on the ground of its
/// stance legs and a millimetre over swing height above it (where the body's height varies);
/// the leg's tarsus plane is where it is now.
pub fn step_reach(sim: &Simulation) -> Vec<Vec3> {
    let frame = sim.frame();
    let step = &sim.settings().step;
    let ground = sim
        .legs
        .iter()
        .map(|l| l.pos.z)
        .fold(f64::INFINITY, f64::min);
    let mut out = Vec::with_capacity(6 * 10 * 3);
    for leg in LegId::ALL.into_iter().filter(|l| !sim.legs[l.index()].lost) {
        let plan = step.plan(leg.segment());
        let y = sim.legs[leg.index()].pos.y;
        let k = &sim.kinematics()[leg.index()];
        let (back, front) = (plan.pep - 1.0, plan.aep + 1.0);
        for f in [0.0, 0.25, 0.5, 0.75, 1.0] {
            for z in [ground, ground + step.swing_height + 1.0] {
                let x = back + f * (front - back);
                let p = k.pose(k.inverse_nearest(DVec3::new(x, y, z)));
                out.extend([p.coxa_end, p.knee, p.tarsus].map(|x| v(frame.to_world(x))));
            }
        }
    }
    out.retain(|p| p.is_finite());
    out
}

/// The insect as solids, posed from the simulation.
pub fn scene(sim: &Simulation, options: &SceneOptions) -> Scene {
    let frame = sim.frame();
    let morph = &sim.scenario().geometry.body;
    let mut parts = Vec::with_capacity(64);
    let rot = {
        let axis = v(frame.to_world(DVec3::X) - frame.to_world(DVec3::ZERO));
        Quat::from_rotation_arc(Vec3::X, axis.normalize_or_zero())
    };
    for ((front, back), r) in morph.parts().iter().zip(RADII) {
        let a = v(frame.to_world(DVec3::new(*front, 0.0, 0.0)));
        let b = v(frame.to_world(DVec3::new(*back, 0.0, 0.0)));
        let centre = (a + b) * 0.5;
        let half = (a - b).length() * 0.5;
        parts.push(ball(centre, Vec3::new(half, r, r), rot, BODY_COLOUR));
    }
    for (leg, joints) in LegId::ALL.iter().zip(leg_joints(sim)) {
        let mut colour = LEG_COLOURS[leg.index()];
        if options.highlight == Some(*leg) {
            colour = [1.0, 0.85, 0.1];
        }
        if sim.legs[leg.index()].lost {
            // Removed at the coxa: a stump.
            parts.push(segment(joints[0], joints[1], LEG_RADIUS[0], colour));
            continue;
        }
        for k in 0..3 {
            parts.push(segment(joints[k], joints[k + 1], LEG_RADIUS[k], colour));
        }
        parts.push(ball(
            joints[2],
            Vec3::splat(LEG_RADIUS[1] * 1.1),
            Quat::IDENTITY,
            colour,
        ));
        let state = &sim.legs[leg.index()];
        if options.contacts && state.contact {
            let t = joints[3];
            let (r, colour) = if state.load_held {
                (2.4, LOAD_HELD_COLOUR)
            } else {
                (1.3, [0.1, 0.1, 0.1])
            };
            parts.push(ball(
                Vec3::new(t.x, t.y, t.z + 0.05),
                Vec3::new(r, r, 0.15),
                Quat::IDENTITY,
                colour,
            ));
        }
    }
    let terrain = &sim.scenario().terrain;
    let ground = |p: Vec3| terrain.height(p.x as f64, p.y as f64) as f32;
    let joints = leg_joints(sim);
    if options.shadows {
        let shade = GROUND_COLOUR.map(|c| c * 0.62);
        for j in &joints {
            for k in 0..3 {
                let flat = |p: Vec3| Vec3::new(p.x, p.y, ground(p) + 0.02);
                parts.push(stripe(flat(j[k]), flat(j[k + 1]), LEG_RADIUS[k], shade));
            }
        }
    }
    let support_edges = if options.support {
        add_support(&mut parts, sim, &ground)
    } else {
        0
    };
    let ends = morph
        .parts()
        .into_iter()
        .flat_map(|(f, b)| [f, b])
        .map(|x| v(frame.to_world(DVec3::new(x, 0.0, 0.0))));
    let outline: Vec<Vec3> = joints
        .iter()
        .flatten()
        .copied()
        .chain(ends)
        .chain(step_reach(sim))
        .collect();
    let mut scene = Scene {
        parts,
        terrain: terrain.clone(),
        focus: {
            let (front, back) = morph.extent();
            v(frame.to_world(DVec3::new(0.5 * (front + back), 0.0, 0.0)))
        },
        outline,
        arrows: Vec::new(),
        support_edges,
        beside: None,
    };
    if options.rule_arrows {
        let shifts = LegId::ALL.map(|leg| sim.rule_shifts(leg));
        add_rule_arrows(&mut scene, sim, &rule_arrows(sim, &shifts));
    }
    scene
}

/// The support polygon's edges just above the ground at the stance tarsi, and the centre of
/// mass: a plumb line down to a disc on the ground. Returns the number of edges.
fn add_support(parts: &mut Vec<Part>, sim: &Simulation, ground: &impl Fn(Vec3) -> f32) -> usize {
    let stance: Vec<(f64, f64)> = sim
        .legs
        .iter()
        .filter(|l| l.contact)
        .map(|l| (l.world.x, l.world.y))
        .collect();
    let mut hull = [(0.0, 0.0); 6];
    let n = carausius_sim::body::convex_hull(&stance, &mut hull);
    let stable = sim.stability_margin() >= 0.0;
    let colour = if stable {
        SUPPORT_COLOUR
    } else {
        UNSTABLE_COLOUR
    };
    let lift = |(x, y): (f64, f64)| {
        let p = Vec3::new(x as f32, y as f32, 0.0);
        Vec3::new(p.x, p.y, ground(p) + 0.15)
    };
    if n >= 2 {
        for k in 0..n {
            let (a, b) = (lift(hull[k]), lift(hull[(k + 1) % n]));
            parts.push(segment(a, b, 0.3, colour));
        }
    }
    let c = v(sim.centre_of_mass());
    let foot = Vec3::new(c.x, c.y, ground(c) + 0.1);
    let mark = if stable {
        [0.1, 0.1, 0.1]
    } else {
        UNSTABLE_COLOUR
    };
    parts.push(segment(foot, c, 0.12, [0.3, 0.3, 0.3]));
    parts.push(ball(foot, Vec3::new(1.2, 1.2, 0.12), Quat::IDENTITY, mark));
    if n >= 2 { n } else { 0 }
}

/// One rule path acting on one receiver: the leg it hears (sender), the leg whose threshold it
/// shifts (receiver), and the shift, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RuleArrow {
    pub path: PathId,
    pub sender: LegId,
    pub receiver: LegId,
    pub shift: f64,
}

/// The rule paths acting now: for each receiver and path whose shift exceeds
/// [`ACTING_SHIFT`], one arrow from each of its senders in the scenario's neighbour graph.
/// `shifts[receiver][path]` are the shifts of each path, mm, in the order of [`PathId::ALL`].
pub fn rule_arrows(sim: &Simulation, shifts: &[PerPath<f64>; 6]) -> Vec<RuleArrow> {
    let neighbours = Neighbours::new(&sim.scenario().coordination.graph);
    let mut out = Vec::new();
    for receiver in LegId::ALL {
        let acting = PathId::ALL
            .into_iter()
            .zip(shifts[receiver.index()])
            .filter(|(_, s)| s.abs() > ACTING_SHIFT);
        for (path, shift) in acting {
            let mask = neighbours.senders(path, receiver.index());
            for sender in LegId::ALL
                .into_iter()
                .filter(|s| mask & (1 << s.index()) != 0)
            {
                out.push(RuleArrow {
                    path,
                    sender,
                    receiver,
                    shift,
                });
            }
        }
    }
    out
}

/// Draws `arrows` above the legs, from the sender's knee to the receiver's, coloured by rule
/// path ([`RULE_COLOURS`]), thicker for larger shifts. Arrows between the same two legs are
/// set side by side, so that opposite and simultaneous ones stay apart.
pub fn add_rule_arrows(scene: &mut Scene, sim: &Simulation, arrows: &[RuleArrow]) {
    let joints = leg_joints(sim);
    let knee = |leg: LegId| joints[leg.index()][2] + Vec3::new(0.0, 0.0, 2.0);
    let mut drawn: Vec<(LegId, LegId)> = Vec::new();
    for a in arrows {
        let pair = if a.sender.index() < a.receiver.index() {
            (a.sender, a.receiver)
        } else {
            (a.receiver, a.sender)
        };
        let slot = drawn.iter().filter(|p| **p == pair).count() as f32;
        drawn.push(pair);
        let (from, to) = (knee(a.sender), knee(a.receiver));
        let d = to - from;
        let side = Vec3::new(d.y, -d.x, 0.0).normalize_or_zero() * (0.8 + 1.1 * slot);
        // Thin, so that the arrows do not bury the insect; a larger shift a little thicker.
        let r = (0.1 + 0.02 * a.shift.abs() as f32).min(0.35);
        let parts = arrow(
            from + d * 0.12 + side,
            to - d * 0.12 + side,
            r,
            RULE_COLOURS[a.path.index()],
        );
        scene.parts.extend(parts);
        scene.arrows.push(*a);
    }
}

/// Adds footprints, the places where tarsi touched down (trails), as small flat dots in each
/// leg's colour, older ones fainter towards the ground colour.
pub fn add_footprints(scene: &mut Scene, footprints: &[(LegId, Vec3)]) {
    let n = footprints.len().max(1) as f32;
    for (k, (leg, p)) in footprints.iter().enumerate() {
        let fresh = 0.35 + 0.65 * (k as f32 + 1.0) / n;
        let c = LEG_COLOURS[leg.index()];
        let g = GROUND_COLOUR;
        let colour = [0, 1, 2].map(|i| g[i] + (c[i] - g[i]) * fresh);
        scene.parts.push(ball(
            Vec3::new(p.x, p.y, p.z + 0.03),
            Vec3::new(0.9, 0.9, 0.05),
            Quat::IDENTITY,
            colour,
        ));
    }
}

/// The leg drawn under the pixel `at`, given a projection of world points to pixels and the
/// eye's position: of the legs whose drawn segments pass within `ON_LEG_PX` of the pixel, the
/// one nearest the eye (where two legs cross on screen, the one in front); otherwise the leg
/// passing nearest to the pixel, within `radius` pixels.
///
/// A click on the body (`body`: its parts as segments with their radius, see
/// [`body_segments`]) picks a leg only where the leg is drawn in front of it.
pub fn pick_leg(
    joints: &[[Vec3; 4]; 6],
    body: &[(Vec3, Vec3, f32)],
    project: impl Fn(Vec3) -> Option<glam::Vec2>,
    eye: Vec3,
    at: glam::Vec2,
    radius: f32,
) -> Option<LegId> {
    /// Within this many pixels of its drawn axis, the pointer is on a leg's tube.
    const ON_LEG_PX: f32 = 4.0;
    // Each leg's nearest point on screen: (pixels away, distance from the eye).
    let mut nearest: Vec<(f32, f32, LegId)> = Vec::with_capacity(6);
    for (leg, j) in LegId::ALL.iter().zip(joints) {
        let mut best: Option<(f32, f32)> = None;
        for k in 1..3 {
            let (Some(a), Some(b)) = (project(j[k]), project(j[k + 1])) else {
                continue;
            };
            let ab = b - a;
            let t = ((at - a).dot(ab) / ab.length_squared().max(1e-6)).clamp(0.0, 1.0);
            let d = (a + ab * t - at).length();
            let depth = (j[k] + (j[k + 1] - j[k]) * t).distance(eye);
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, depth));
            }
        }
        if let Some((d, depth)) = best.filter(|(d, _)| *d <= radius) {
            nearest.push((d, depth, *leg));
        }
    }
    let in_front = nearest
        .iter()
        .filter(|(d, _, _)| *d <= ON_LEG_PX)
        .min_by(|a, b| a.1.total_cmp(&b.1));
    // The body under the pointer: the distance from the eye of the nearest part hit.
    let on_body = body
        .iter()
        .filter_map(|&(a, b, r)| {
            let (pa, pb) = (project(a)?, project(b)?);
            let ab = pb - pa;
            let t = ((at - pa).dot(ab) / ab.length_squared().max(1e-6)).clamp(0.0, 1.0);
            let p = a + (b - a) * t;
            // The part's radius as drawn there: its centre to a point one radius across.
            let across = (b - a).cross(p - eye).normalize_or_zero() * r;
            let drawn = (project(p + across)? - project(p)?).length();
            ((pa + ab * t - at).length() <= drawn).then(|| p.distance(eye) - r)
        })
        .min_by(f32::total_cmp);
    match (in_front, on_body) {
        (Some(l), Some(d)) if l.1 <= d => Some(l.2),
        (_, Some(_)) => None,
        (Some(l), None) => Some(l.2),
        (None, None) => nearest
            .iter()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, _, leg)| *leg),
    }
}

/// The body's parts as segments along its axis with their radius, world mm (as [`scene`]
/// draws them): what a click on the body falls on.
pub fn body_segments(sim: &Simulation) -> Vec<(Vec3, Vec3, f32)> {
    let frame = sim.frame();
    sim.scenario()
        .geometry
        .body
        .parts()
        .iter()
        .zip(RADII)
        .map(|((front, back), r)| {
            let a = v(frame.to_world(DVec3::new(*front, 0.0, 0.0)));
            let b = v(frame.to_world(DVec3::new(*back, 0.0, 0.0)));
            (a, b, r)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use carausius_sim::Scenario;

    /// In compare mode, framed on both, the second insect's image never overlaps the first's,
    /// in any view, at any moment of the walk and at any speed.
    #[test]
    fn a_second_insect_is_never_hidden_by_the_first() {
        use crate::{Camera, FIRST_VIEW_FILL, View};
        use glam::Vec2;
        let size = Vec2::new(900.0, 320.0);
        let mut closest = f32::MAX;
        for speed in [10.0, 40.0, 100.0] {
            let mut sim = Simulation::new(&Scenario {
                speed,
                ..Scenario::default()
            })
            .unwrap();
            for step in 0..4000 {
                if step % 400 == 0 {
                    let a = scene(&sim, &SceneOptions::default());
                    let b = a.clone();
                    let mut both = a.clone();
                    both.add_beside(b.clone());
                    for view in [View::Orbit, View::Side, View::Top] {
                        let mut c = Camera {
                            view,
                            target: both.focus,
                            ..Camera::default()
                        };
                        c.frame(&both.outline, size.x / size.y, FIRST_VIEW_FILL);
                        let bbox = |points: &mut dyn Iterator<Item = Vec3>| {
                            points.filter_map(|p| c.project(p, size)).fold(
                                (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)),
                                |(lo, hi), p| (lo.min(p), hi.max(p)),
                            )
                        };
                        let (lo_a, hi_a) = bbox(&mut a.outline.iter().copied());
                        let (lo_b, hi_b) = bbox(&mut b.outline.iter().map(|p| p + BESIDE));
                        // The gap between the two boxes, along the axis they are apart on.
                        let gap = (lo_b - hi_a).max(lo_a - hi_b).max_element();
                        assert!(
                            gap > 0.0,
                            "{speed} mm/s, step {step}, {view:?}: A {lo_a}–{hi_a}, B {lo_b}–{hi_b}"
                        );
                        closest = closest.min(gap);
                    }
                }
                sim.step();
            }
        }
        println!("closest gap between A and B on screen: {closest:.0} px");
    }

    /// The page frames its view once, on whatever pose the first frame shows; the outline's
    /// step reach makes that framing hold every later pose of the walk, at any speed, in a wide
    /// and a squarer view.
    #[test]
    fn a_view_framed_at_any_moment_holds_every_later_pose_of_the_walk() {
        use crate::{Camera, FIRST_VIEW_FILL, View};
        for speed in [10.0, 40.0, 70.0, 100.0] {
            for aspect in [900.0 / 320.0, 4.0 / 3.0] {
                let mut sim = Simulation::new(&Scenario {
                    speed,
                    ..Scenario::default()
                })
                .unwrap();
                let mut cameras: Vec<Camera> = Vec::new();
                let mut worst = 0.0f32;
                for step in 0..6000 {
                    if step % 600 == 0 {
                        let s = scene(&sim, &SceneOptions::default());
                        let mut c = Camera {
                            view: View::Orbit,
                            target: s.focus,
                            ..Camera::default()
                        };
                        c.frame(&s.outline, aspect, FIRST_VIEW_FILL);
                        cameras.push(c);
                    }
                    if step % 10 == 0 {
                        let s = scene(&sim, &SceneOptions::default());
                        for c in cameras.iter_mut() {
                            c.track(s.focus);
                            let m = c.view_projection(aspect);
                            for p in leg_joints(&sim).iter().flatten() {
                                let clip = m * p.extend(1.0);
                                let ndc = (clip.truncate().truncate() / clip.w).abs();
                                worst = worst.max(ndc.max_element());
                            }
                        }
                    }
                    sim.step();
                }
                assert!(
                    worst <= 1.0,
                    "{speed} mm/s, aspect {aspect}: a leg at {worst}"
                );
            }
        }
    }

    #[test]
    fn legs_are_posed_from_the_joint_angles_and_end_at_the_tarsus() {
        let sim = Simulation::new(&Scenario::default()).unwrap();
        let joints = leg_joints(&sim);
        for leg in LegId::ALL {
            let tarsus = sim.legs[leg.index()].world.as_vec3();
            assert!((joints[leg.index()][3] - tarsus).length() < 1e-3, "{leg}");
        }
        let bare = SceneOptions {
            support: false,
            shadows: false,
            rule_arrows: false,
            ..SceneOptions::default()
        };
        let s = scene(&sim, &bare);
        // Five body parts, and for each leg three segments, a knee and a contact dot.
        assert_eq!(s.parts.len(), 5 + 6 * 5);
        // The outline holds every joint; the focus lies between the body's ends.
        for p in joints.iter().flatten() {
            assert!(s.outline.contains(p));
        }
        let xs = s.outline.iter().map(|p| p.x);
        let (lo, hi) = xs.fold((f32::MAX, f32::MIN), |(a, b), x| (a.min(x), b.max(x)));
        assert!((lo..=hi).contains(&s.focus.x));
        // Shadows: three stripes per leg, each on the ground below its segment.
        let shaded = scene(
            &sim,
            &SceneOptions {
                shadows: true,
                ..bare
            },
        );
        assert_eq!(shaded.parts.len(), s.parts.len() + 18);
        for p in &shaded.parts[s.parts.len()..] {
            assert!(
                p.model.w_axis.z.abs() < 0.1,
                "a shadow starts on the ground"
            );
        }
    }

    /// The parts in `colour`.
    fn coloured(s: &Scene, colour: [f32; 3]) -> usize {
        s.parts
            .iter()
            .filter(|p| p.colour[..3] == colour[..])
            .count()
    }

    /// A foot its load holds in stance is marked in the step pattern's orange, and only then.
    #[test]
    fn a_foot_held_by_its_load_is_marked_orange() {
        let mut sim = Simulation::new(&Scenario::default()).unwrap();
        for _ in 0..3000 {
            sim.step();
        }
        let leg = LegId::ALL
            .into_iter()
            .find(|l| sim.legs[l.index()].contact)
            .unwrap();
        let orange = |sim: &Simulation| {
            scene(sim, &SceneOptions::default())
                .parts
                .iter()
                .filter(|p| p.colour[..3] == LOAD_HELD_COLOUR)
                .count()
        };
        for l in &mut sim.legs {
            l.load_held = false;
        }
        assert_eq!(orange(&sim), 0);
        sim.legs[leg.index()].load_held = true;
        assert_eq!(orange(&sim), 1);
    }

    #[test]
    fn the_support_polygon_joins_the_stance_tarsi_and_turns_red_when_support_is_lost() {
        let mut sim = Simulation::new(&Scenario::default()).unwrap();
        for _ in 0..1500 {
            sim.step();
        }
        let s = scene(&sim, &SceneOptions::default());
        let stance = sim.legs.iter().filter(|l| l.contact).count();
        assert!(sim.stability_margin() > 0.0 && stance >= 3);
        let edges = coloured(&s, SUPPORT_COLOUR);
        assert!(
            (3..=stance).contains(&edges),
            "{edges} edges on {stance} legs"
        );
        // Every edge's ends are stance tarsi.
        let tarsi: Vec<Vec3> = sim
            .legs
            .iter()
            .filter(|l| l.contact)
            .map(|l| l.world.as_vec3())
            .collect();
        for p in s
            .parts
            .iter()
            .filter(|p| p.colour[..3] == SUPPORT_COLOUR[..])
        {
            let a = p.model.w_axis.truncate();
            let b = a + p.model.z_axis.truncate();
            for end in [a, b] {
                assert!(
                    tarsi
                        .iter()
                        .any(|t| (t.truncate() - end.truncate()).length() < 1e-3)
                );
            }
        }
        assert_eq!(coloured(&s, UNSTABLE_COLOUR), 0);
        // Three legs in the air on one side: the centre of mass is outside, all red.
        for leg in [LegId::L1, LegId::L2, LegId::L3] {
            sim.legs[leg.index()].contact = false;
        }
        let s = scene(&sim, &SceneOptions::default());
        assert!(sim.stability_margin() < 0.0);
        assert_eq!(coloured(&s, SUPPORT_COLOUR), 0);
        assert!(coloured(&s, UNSTABLE_COLOUR) >= 2);
    }

    #[test]
    fn a_walking_insect_shows_the_arrows_of_the_rules_acting_on_it() {
        let mut sim = Simulation::new(&Scenario::default()).unwrap();
        let mut seen = [false; 7];
        for step in 0..4000 {
            sim.step();
            if step % 10 != 0 {
                continue;
            }
            let shifts = LegId::ALL.map(|leg| sim.rule_shifts(leg));
            let arrows = rule_arrows(&sim, &shifts);
            for a in &arrows {
                seen[a.path.index()] = true;
                let acting = shifts[a.receiver.index()][a.path.index()].abs() > ACTING_SHIFT;
                assert!(acting && a.sender != a.receiver);
            }
            let with = scene(&sim, &SceneOptions::default());
            let without = scene(
                &sim,
                &SceneOptions {
                    rule_arrows: false,
                    ..SceneOptions::default()
                },
            );
            assert_eq!(with.parts.len(), without.parts.len() + 2 * arrows.len());
            assert_eq!(with.arrows, arrows);
        }
        // Every path switched on by default shows up within 4 s of walking.
        let on = sim.scenario().coordination.paths().map(|p| p.enabled);
        for (path, (on, seen)) in on.iter().zip(seen).enumerate() {
            assert_eq!(*on, seen, "path {path}");
        }
    }

    #[test]
    fn rule_arrows_run_from_each_sender_to_its_receiver_in_the_rule_colour() {
        use LegId::*;
        let sim = Simulation::new(&Scenario::default()).unwrap();
        let mut shifts = [[0.0; PathId::COUNT]; 6];
        shifts[L2.index()][0] = -16.0; // rule 1: L2 hears L3
        shifts[L2.index()][1] = -16.0; // rule 1c: L2 hears R2
        shifts[L2.index()][4] = 4.0; // rule 3: L2 hears L1
        shifts[L3.index()][6] = 2.0; // rule 4: L3 hears L2
        shifts[R1.index()][2] = 0.01; // below the acting shift
        let arrows = rule_arrows(&sim, &shifts);
        let pairs: Vec<(usize, LegId, LegId)> = arrows
            .iter()
            .map(|a| (a.path.index(), a.sender, a.receiver))
            .collect();
        assert_eq!(
            pairs,
            vec![(0, L3, L2), (1, R2, L2), (4, L1, L2), (6, L2, L3)]
        );
        let mut s = scene(
            &sim,
            &SceneOptions {
                rule_arrows: false,
                ..SceneOptions::default()
            },
        );
        let before = s.parts.len();
        add_rule_arrows(&mut s, &sim, &arrows);
        assert_eq!(s.parts.len(), before + 2 * arrows.len());
        // The heads point at the receivers; the shafts are thicker for larger shifts.
        let joints = leg_joints(&sim);
        let new = &s.parts[before..];
        for (a, pair) in arrows.iter().zip(new.chunks(2)) {
            assert_eq!(pair[0].colour[..3], RULE_COLOURS[a.path.index()][..]);
            assert_eq!(pair[1].shape, Shape::Cone);
            let tip = (pair[1].model * glam::Vec4::new(0.0, 0.0, 1.0, 1.0)).truncate();
            let to = (tip - joints[a.receiver.index()][2]).length();
            let from = (tip - joints[a.sender.index()][2]).length();
            assert!(to < from, "{a:?}");
        }
        let width = |k: usize| new[2 * k].model.x_axis.length();
        assert!(width(0) > width(2) && width(2) > width(3));
    }

    #[test]
    fn footprints_add_one_dot_each() {
        let sim = Simulation::new(&Scenario::default()).unwrap();
        let mut s = scene(&sim, &SceneOptions::default());
        let before = s.parts.len();
        add_footprints(&mut s, &[(LegId::L1, Vec3::ZERO), (LegId::R3, Vec3::X)]);
        assert_eq!(s.parts.len(), before + 2);
    }

    #[test]
    fn a_click_on_a_leg_picks_it() {
        let sim = Simulation::new(&Scenario::default()).unwrap();
        let joints = leg_joints(&sim);
        // Top-down orthographic projection: pixel = 10 × (x, −y).
        let project = |p: Vec3| Some(glam::Vec2::new(10.0 * p.x, -10.0 * p.y));
        let r3 = joints[LegId::R3.index()];
        let mid = (r3[2] + r3[3]) * 0.5;
        let eye = Vec3::new(0.0, 0.0, 1000.0);
        assert_eq!(
            pick_leg(&joints, &[], project, eye, project(mid).unwrap(), 8.0),
            Some(LegId::R3)
        );
        assert_eq!(
            pick_leg(&joints, &[], project, eye, glam::Vec2::new(1e4, 1e4), 8.0),
            None
        );
    }

    /// A click on the body, as the page's first view draws it, holds no leg (the page's reach
    /// is 14 px): along its axis from the hind legs' roots to the front legs'.
    #[test]
    fn a_click_on_the_body_picks_no_leg() {
        let (sim, _, camera) = crate::reference_view();
        let size = glam::Vec2::new(900.0, 320.0);
        let joints = leg_joints(&sim);
        for x in [-20.0, -15.0, -10.0, -5.0, 0.0, 5.0] {
            let p = sim
                .frame()
                .to_world(glam::DVec3::new(x, 0.0, 0.0))
                .as_vec3();
            let at = camera.project(p, size).unwrap();
            let body = body_segments(&sim);
            let project = |p| camera.project(p, size);
            let picked = pick_leg(&joints, &body, project, camera.eye(), at, 14.0);
            assert_eq!(picked, None, "body x = {x}");
        }
    }

    /// Where two legs cross on screen, a click there picks the one in front.
    #[test]
    fn where_two_legs_cross_the_one_in_front_is_picked() {
        let sim = Simulation::new(&Scenario::default()).unwrap();
        let mut joints = leg_joints(&sim);
        // Seen from the side (the eye far out on the right, y < 0): pixel = 10 × (x, −z).
        let project = |p: Vec3| Some(glam::Vec2::new(10.0 * p.x, -10.0 * p.z));
        let eye = Vec3::new(0.0, -1000.0, 0.0);
        // L2's tibia laid exactly behind R2's, a little nearer the pixel than R2's own axis.
        let (r2, l2) = (LegId::R2.index(), LegId::L2.index());
        joints[l2] = joints[r2].map(|p| p + Vec3::new(0.01, 40.0, 0.0));
        let mid = (joints[r2][2] + joints[r2][3]) * 0.5 + Vec3::new(0.01, 0.0, 0.0);
        assert_eq!(
            pick_leg(&joints, &[], project, eye, project(mid).unwrap(), 8.0),
            Some(LegId::R2)
        );
    }
}
