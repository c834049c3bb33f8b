//! What is drawn, as plain data: the insect posed from the simulation's joint angles, tarsus
//! contacts and trails, and the part of the ground around it. No GPU here, so it is tested
//! natively like any other code.

use carausius_sim::{LegId, Simulation, Terrain};
use glam::{DVec3, Mat4, Quat, Vec3};

/// The solids the renderer knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Unit cylinder along +z, radius 1, from z = 0 to z = 1.
    Cylinder,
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

/// Options of what to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneOptions {
    /// Draw a dot under each tarsus that is on the ground.
    pub contacts: bool,
    /// Highlight this leg (selected or held).
    pub highlight: Option<LegId>,
}

impl Default for SceneOptions {
    fn default() -> Self {
        SceneOptions {
            contacts: true,
            highlight: None,
        }
    }
}

/// A scene: the solids, the ground, and the point the camera follows.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub parts: Vec<Part>,
    pub terrain: Terrain,
    /// The body's origin, world mm.
    pub focus: Vec3,
}

/// Body radii of each part, mm: head, prothorax, mesothorax, metathorax, abdomen.
const RADII: [f32; 5] = [1.1, 0.9, 1.0, 1.1, 0.9];
const LEG_RADIUS: [f32; 3] = [0.55, 0.45, 0.35]; // coxa, femur, tibia

fn v(p: DVec3) -> Vec3 {
    p.as_vec3()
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
            parts.push(ball(
                Vec3::new(t.x, t.y, t.z + 0.05),
                Vec3::new(1.3, 1.3, 0.15),
                Quat::IDENTITY,
                [0.1, 0.1, 0.1],
            ));
        }
    }
    Scene {
        parts,
        terrain: sim.scenario().terrain.clone(),
        focus: v(frame.to_world(DVec3::new(0.0, 0.0, 0.0))),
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

/// The leg whose drawn segments pass nearest to the pixel `at` (within `radius` pixels), given
/// a projection of world points to pixels.
pub fn pick_leg(
    joints: &[[Vec3; 4]; 6],
    project: impl Fn(Vec3) -> Option<glam::Vec2>,
    at: glam::Vec2,
    radius: f32,
) -> Option<LegId> {
    let mut best: Option<(f32, LegId)> = None;
    for (leg, j) in LegId::ALL.iter().zip(joints) {
        for k in 1..3 {
            let (Some(a), Some(b)) = (project(j[k]), project(j[k + 1])) else {
                continue;
            };
            let ab = b - a;
            let t = ((at - a).dot(ab) / ab.length_squared().max(1e-6)).clamp(0.0, 1.0);
            let d = (a + ab * t - at).length();
            if d <= radius && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, *leg));
            }
        }
    }
    best.map(|(_, leg)| leg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use carausius_sim::Scenario;

    #[test]
    fn legs_are_posed_from_the_joint_angles_and_end_at_the_tarsus() {
        let sim = Simulation::new(&Scenario::default()).unwrap();
        let joints = leg_joints(&sim);
        for leg in LegId::ALL {
            let tarsus = sim.legs[leg.index()].world.as_vec3();
            assert!((joints[leg.index()][3] - tarsus).length() < 1e-3, "{leg}");
        }
        let s = scene(&sim, &SceneOptions::default());
        // Five body parts, and for each leg three segments, a knee and a contact dot.
        assert_eq!(s.parts.len(), 5 + 6 * 5);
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
        assert_eq!(
            pick_leg(&joints, project, project(mid).unwrap(), 8.0),
            Some(LegId::R3)
        );
        assert_eq!(
            pick_leg(&joints, project, glam::Vec2::new(1e4, 1e4), 8.0),
            None
        );
    }
}
