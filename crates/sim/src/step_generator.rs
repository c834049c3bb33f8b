//! The single leg's step generator: a relaxation oscillator in tarsus coordinates (paper,
//! section 2; Cruse 1985a).
//!
//! Vocabulary, from the paper:
//! - **power stroke** (stance, state s = −1): the tarsus is on the ground, supports the body and
//!   moves backward relative to it; **return stroke** (swing, s = +1): lifted, moving forward.
//! - **thPEP / thAEP**, threshold posterior / anterior extreme position: the x positions (body
//!   frame) that, when reached, switch the state to return / power stroke.
//! - **PEP / AEP**: where the tarsus actually leaves / touches the ground.
//! - **aPEP / aAEP**: the absolute turning points of the x movement.
//!
//! The x movement is a velocity controller whose reference is a low-pass-filtered copy of the
//! state, so direction changes are rounded (Fig. 2a) and aPEP, aAEP lie beyond thPEP, thAEP.
//! The height during the return stroke follows another low-pass-filtered state. At the power →
//! return change the filter starts from the rectified state (zero), so the tarsus lifts at
//! once and PEP = thPEP. At return → power it is not rectified: the reference runs on below the
//! lift-off level until a touchdown signal ends the descent. In the power stroke the height is
//! a spring between body and ground (see [`crate::body`]).

use serde::{Deserialize, Serialize};

use crate::geometry::Segment;

/// Stroke state of a step generator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Stroke {
    /// Return stroke, swing: s = +1.
    Return,
    /// Power stroke, stance: s = −1.
    Power,
}

impl Stroke {
    /// The paper's state value: +1 return stroke, −1 power stroke.
    pub const fn value(self) -> f64 {
        match self {
            Stroke::Return => 1.0,
            Stroke::Power => -1.0,
        }
    }
}

/// Where one leg pair steps, body frame, mm: the vertical plane the tarsus moves in, and the
/// unshifted thresholds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepPlan {
    /// Distance of the tarsus plane from the midline.
    pub lateral: f64,
    /// Unshifted thAEP.
    pub aep: f64,
    /// Unshifted thPEP.
    pub pep: f64,
}

impl StepPlan {
    /// The default step length L = thAEP − thPEP, the unit of the coordination shifts.
    pub fn length(&self) -> f64 {
        self.aep - self.pep
    }
}

/// Parameters of the step generators.
///
/// The paper gives the form of the controller, not its constants; ours are chosen so that the
/// paper's results (the README's "What the tests show") come out of the dynamics:
/// - Step plans: tarsus planes 13–15 mm from the midline and 16 mm steps (Cruse 1976b:
///   middle-leg steps about 15–20 mm). Front legs step ahead of their insertion, middle legs
///   mostly behind theirs and hind legs well behind theirs, as in the walking animal, whose
///   hind legs reach far back under the abdomen: this places the support polygon around the
///   centre of mass, which lies between the middle and hind coxae ([`crate::body`]; why:
///   docs/tuning.md).
/// - Swing speed 300 mm/s: with the filters this gives return strokes of about 0.07–0.1 s,
///   nearly independent of walking speed, as Graham (1972) found (swing duration about
///   constant, stance duration falling with speed).
/// - τx = 12 ms, τz = 14 ms: the turning points fall a millimetre or so beyond the thresholds
///   and the velocity reference crosses zero just above the ground, as in Fig. 2b.
/// - Swing height 5 mm above the lift-off level: clears the 4 mm obstacle of Fig. 5.
/// - Variability (legs are not identical clocks): in the walking animal
///   PEP and AEP scatter from step to step by a few millimetres, the AEP less than the PEP,
///   since targeting places each touchdown near the rostral leg's tarsus (Cruse 1976b, 1979;
///   Dean & Wendler 1983; Dürr 2005). Part of that measured scatter is the coordination's own
///   doing (the rule shifts differ from step to step); the rest is intrinsic. We take an
///   intrinsic standard deviation of 1 mm for thPEP and 0.5 mm for thAEP, drawn afresh for
///   every step, and a fixed offset of each leg's thPEP with a standard deviation of 0.5 mm
///   (left and right legs, and individuals, differ: Cruse 1976b), which gives each leg its own
///   step length and so its own free period. All are scaled by
///   [`crate::Scenario::variability`]. A deviation: the model's PEP then scatters by under
///   1.3 mm, less than the animal's few millimetres; the default is the largest scatter the
///   coordination held (docs/tuning.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StepParams {
    /// Front, middle, hind.
    pub plans: [StepPlan; 3],
    /// Forward speed of the tarsus relative to the body in the return stroke, mm/s.
    pub swing_speed: f64,
    /// Time constant of the low-pass filter on the velocity reference, s.
    pub tau_x: f64,
    /// Time constant of the low-pass filter on the height reference, s.
    pub tau_z: f64,
    /// Height of the return stroke above the lift-off level, mm (the filtered reference's
    /// scale: the tarsus approaches this height, and descends as far below it).
    pub swing_height: f64,
    /// Standard deviation of thPEP from step to step, mm (at variability 1).
    pub pep_scatter: f64,
    /// Standard deviation of thAEP from step to step, mm (at variability 1).
    pub aep_scatter: f64,
    /// Standard deviation of each leg's fixed thPEP offset, mm (at variability 1).
    pub leg_scatter: f64,
    /// The load condition of lift-off: a stance leg begins its return stroke only if the
    /// others can carry the body meanwhile ([`LoadGate`]).
    pub load_gate: LoadGate,
}

/// The load condition of lift-off. In the animal a leg that carries load does not begin its
/// return stroke: load signalled by the campaniform sensilla inhibits the start of the return
/// stroke (Bässler 1977; Dean 1991a; Cruse 1985a), and Walknet gates the return stroke on
/// ground contact and load (Cruse et al. 1998). In the paper's model a leg's lift-off is
/// already conditional (at full extension it lifts only if no neighbour swings); this is a
/// condition of that kind, in the model's quasi-static terms: a stance leg may begin its
/// return stroke (at thPEP, or at full extension) only if the tarsi that stay on the ground
/// carry the body for the next `horizon` seconds: the centre of mass, now and where the
/// walking body will have carried it by then, projects inside their polygon by at least
/// `margin`. Until it may, the leg goes on pushing (past thPEP, then dragged at full
/// extension), as a leg waiting for a swinging neighbour does. At full extension only the
/// present centre of mass is tested (no horizon): two front legs held at full extension could
/// otherwise wait for each other for ever (random starts at 90–100 mm/s stalled so).
///
/// An addition to the 1992 model, which names load and leaves it out ("The role of load in
/// modifying this criterion will not be considered here (Bässler, 1977; Cruse, 1983; Dean,
/// 1991a)"): on by default because without it static support is lost for moments in the
/// tripod at 100 mm/s and after a few random starts, and two random starts (tuning seeds 6017,
/// 5017) settle into a lasting abnormal pattern. `enabled: false` gives the paper's legs.
/// With all rules on it rarely acts (seeds 3000–3019, 20 s: once at 10 mm/s, 31 times at
/// 100 mm/s, never at 20–80 mm/s); with rule 1 off it holds legs hundreds of times
/// (`tests/rules.rs`).
/// - `margin` 1.5 mm: chosen on the recovery from arbitrary starts, seeds 4000–4059,
///   5000–5059 and 6000–6059 at every 5 mm/s (abnormal starts of 3,600: 2 at 0.5 mm, 1 at
///   1.0 mm, none at 1.5 mm).
/// - `horizon` 0.13 s: the longest return stroke of the range (not tuned).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LoadGate {
    pub enabled: bool,
    /// The least margin the remaining polygon must leave the centre of mass, mm.
    pub margin: f64,
    /// How far ahead the remaining legs must carry the body, s: about one return stroke
    /// (0.1–0.125 s over the range, see [`StepParams`]).
    pub horizon: f64,
}

impl Default for LoadGate {
    fn default() -> Self {
        LoadGate {
            enabled: true,
            margin: 1.5,
            horizon: 0.13,
        }
    }
}

impl Default for StepParams {
    fn default() -> Self {
        StepParams {
            plans: [
                StepPlan {
                    lateral: 13.0,
                    aep: 28.0,
                    pep: 12.0,
                },
                StepPlan {
                    lateral: 15.0,
                    aep: 3.0,
                    pep: -13.0,
                },
                StepPlan {
                    lateral: 14.0,
                    aep: -20.0,
                    pep: -36.0,
                },
            ],
            swing_speed: 160.0,
            tau_x: 0.012,
            tau_z: 0.014,
            swing_height: 5.0,
            pep_scatter: 1.0,
            aep_scatter: 0.5,
            leg_scatter: 0.5,
            load_gate: LoadGate::default(),
        }
    }
}

impl StepParams {
    pub fn plan(&self, segment: Segment) -> &StepPlan {
        &self.plans[segment as usize]
    }
}

/// The filters of one step generator, advanced by one time step.
///
/// `gain_x`, `gain_z` are the discrete first-order low-pass gains 1 − exp(−dt/τ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Filters {
    /// Filtered state for the velocity reference, in [−1, 1].
    pub rx: f64,
    /// Filtered (at lift-off rectified) state for the height reference.
    pub rz: f64,
}

impl Filters {
    /// The x velocity of the tarsus relative to the body: the filtered state scaled by the
    /// swing speed when positive and by the walking speed when negative (power stroke: the
    /// tarsus moves back as fast as the body moves forward). Continuous at rx = 0.
    pub fn velocity(&self, swing_speed: f64, walking_speed: f64) -> f64 {
        if self.rx > 0.0 {
            self.rx * swing_speed
        } else {
            self.rx * walking_speed
        }
    }

    pub fn advance(&mut self, stroke: Stroke, gain_x: f64, gain_z: f64) {
        let s = stroke.value();
        self.rx += (s - self.rx) * gain_x;
        self.rz += (s - self.rz) * gain_z;
    }

    /// The power → return change: the height filter starts from the rectified state, zero.
    pub fn rectify_for_lift_off(&mut self) {
        self.rz = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn velocity_reference_is_rounded_and_continuous() {
        let mut f = Filters { rx: -1.0, rz: 0.0 };
        let g = 1.0 - (-0.001f64 / 0.012).exp();
        let mut last = f.velocity(300.0, 20.0);
        for _ in 0..200 {
            f.advance(Stroke::Return, g, g);
            let v = f.velocity(300.0, 20.0);
            assert!(v >= last && v - last < 300.0 * 0.1);
            last = v;
        }
        assert!(last > 299.0);
    }

    #[test]
    fn height_reference_rises_after_rectification_and_falls_below_zero_unrectified() {
        let mut f = Filters { rx: -1.0, rz: -1.0 };
        f.rectify_for_lift_off();
        f.advance(Stroke::Return, 0.1, 0.1);
        assert!(f.rz > 0.0, "lifts at once");
        for _ in 0..50 {
            f.advance(Stroke::Return, 0.1, 0.1);
        }
        for _ in 0..50 {
            f.advance(Stroke::Power, 0.1, 0.1);
        }
        assert!(f.rz < -0.9, "descends below the lift-off level");
    }
}
