//! The scenario: everything that determines a run (MODEL.md section 5). A URL, a preset, a
//! test and a CLI invocation all describe one of these; the same scenario gives the same run,
//! bit for bit, on every platform.

use serde::{Deserialize, Serialize};

use crate::body::BodyParams;
use crate::coordination::Coordination;
use crate::geometry::{Geometry, LegId};
use crate::step_generator::StepParams;
use crate::terrain::{self, Terrain};

/// A point of the speed schedule: from time `t` the walking speed ramps linearly to reach
/// `speed` at the next point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedPoint {
    pub t: f64,
    pub speed: f64,
}

/// How the legs stand at t = 0. All legs start in their power stroke, on the ground.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum StartPosture {
    /// A normal posture: the legs spread over their steps as in an ongoing slow walk.
    #[default]
    Default,
    /// Each leg's tarsus x (body frame, mm), in the order L1 L2 L3 R1 R2 R3.
    Explicit { x: [f64; 6] },
    /// Each leg at a seeded random place within its step.
    Random,
    /// The hard case of Fig. 4b: contralateral neighbours at the same x, each pair at a seeded
    /// random place within its step.
    ContralateralEqual,
}

/// Hold one leg: its movement is interrupted for `duration` s from time `start`, so its tarsus
/// stays where it is in body coordinates (a held stance leg drags on the ground; Fig. 4a).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hold {
    pub leg: LegId,
    pub start: f64,
    pub duration: f64,
}

/// The short text form used by links and the CLI: `LEG:START:DURATION`, e.g. `R2:4:0.6`.
impl std::fmt::Display for Hold {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.leg, self.start, self.duration)
    }
}

impl std::str::FromStr for Hold {
    type Err = String;

    fn from_str(v: &str) -> Result<Hold, String> {
        let form = "hold must be LEG:START_S:DURATION_S with LEG one of L1 L2 L3 R1 R2 R3, e.g. R2:4.0:0.6";
        let parts: Vec<&str> = v.split(':').collect();
        let [leg, start, duration] = parts[..] else {
            return Err(form.into());
        };
        let number = |x: &str| x.trim().parse::<f64>().ok().filter(|x| x.is_finite());
        match (LegId::parse(leg), number(start), number(duration)) {
            (Some(leg), Some(start), Some(duration)) => Ok(Hold {
                leg,
                start,
                duration,
            }),
            _ => Err(form.into()),
        }
    }
}

/// Everything that determines a run. `Default` is a standard straight walk.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Walking speed of the body at t = 0, mm/s.
    pub speed: f64,
    /// Further speeds over time; empty for a constant speed.
    pub speed_schedule: Vec<SpeedPoint>,
    /// Simulated time, s.
    pub duration: f64,
    /// Fixed time step, s.
    pub dt: f64,
    /// Seed of every random choice (random starts, step-to-step variability; rough ground
    /// takes its own).
    pub seed: u64,
    /// Step-to-step variability of the legs, as a factor on the intrinsic scatter of
    /// [`StepParams`] (1 = the default, which leaves the PEP scattering by up to about 1 mm,
    /// less than in the animal; see there; 0 = the noise-free model of the paper). Range
    /// [`VARIABILITY_RANGE`].
    pub variability: f64,
    pub terrain: Terrain,
    pub start: StartPosture,
    pub holds: Vec<Hold>,
    pub coordination: Coordination,
    pub step: StepParams,
    pub body: BodyParams,
    pub geometry: Geometry,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            speed: 40.0,
            speed_schedule: Vec::new(),
            duration: 20.0,
            dt: 0.001,
            seed: 1,
            variability: 1.0,
            terrain: Terrain::Flat,
            start: StartPosture::Default,
            holds: Vec::new(),
            coordination: Coordination::default(),
            step: StepParams::default(),
            body: BodyParams::default(),
            geometry: Geometry::default(),
        }
    }
}

/// Limits of the values a scenario may hold. Outside them the model is not meant to work (or
/// a run would take unreasonably long); `validate` names the field and the range.
///
/// Walking speed, mm/s. The top is where the model's gait stays normal and statically stable
/// with the animal's step-to-step variability (see [`SPEED_LIMIT_REASON`] and the tests in
/// `tests/speed_and_gait.rs`, `tests/stability.rs`); it is already a tripod there.
pub const SPEED_RANGE: (f64, f64) = (0.0, 100.0);
/// Why walking speed stops at `SPEED_RANGE.1`, for messages.
pub const SPEED_LIMIT_REASON: &str = "faster, the power stroke becomes hardly longer than the \
    return stroke, so that fewer than three legs would carry the body at times and the gait \
    breaks down";
pub const DURATION_RANGE: (f64, f64) = (0.0, 3600.0);
pub const DT_RANGE: (f64, f64) = (1e-4, 5e-3);
pub const GAIN_RANGE: (f64, f64) = (0.0, 2.0);
/// Range of [`Scenario::variability`]: up to three times the animal's scatter.
pub const VARIABILITY_RANGE: (f64, f64) = (0.0, 3.0);

/// A field of a scenario outside its allowed range.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// The field, as a path (`coordination.rule1.gain`, `holds[0].start`).
    pub field: String,
    /// What is allowed.
    pub allowed: String,
    /// The allowed range of a numeric field.
    pub range: Option<(f64, f64)>,
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} must be {}", self.field, self.allowed)
    }
}

impl std::error::Error for ScenarioError {}

impl ScenarioError {
    /// The same error with the reason for the range added to what is allowed.
    fn because(mut self, reason: &str) -> Self {
        self.allowed = format!("{} ({reason})", self.allowed);
        self
    }
}

fn check(field: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<(), ScenarioError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(ScenarioError {
            field: field.to_string(),
            allowed: format!("between {lo} and {hi}{unit}"),
            range: Some((lo, hi)),
        })
    }
}

/// Checks the terrain's parameters against their ranges; errors name the field.
pub fn check_terrain(t: &Terrain) -> Result<(), ScenarioError> {
    match *t {
        Terrain::Flat => {}
        Terrain::Obstacle { x0, length, height } => {
            check("terrain.x0", x0, (-1e4, 1e4), " mm")?;
            check("terrain.length", length, (0.5, 1e4), " mm")?;
            check(
                "terrain.height",
                height,
                (0.0, terrain::MAX_STEP_HEIGHT),
                " mm",
            )?;
        }
        Terrain::Hole { x0, length, depth } => {
            check("terrain.x0", x0, (-1e4, 1e4), " mm")?;
            check("terrain.length", length, (0.5, 1e4), " mm")?;
            check(
                "terrain.depth",
                depth,
                (0.0, terrain::MAX_HOLE_DEPTH),
                " mm",
            )?;
        }
        Terrain::Rough {
            amplitude,
            wavelength,
            ..
        } => {
            check(
                "terrain.amplitude",
                amplitude,
                (0.0, terrain::MAX_ROUGH_AMPLITUDE),
                " mm",
            )?;
            check("terrain.wavelength", wavelength, (4.0, 200.0), " mm")?;
        }
    }
    Ok(())
}

impl Scenario {
    /// Walking speed at time `t`, from the schedule.
    pub fn speed_at(&self, t: f64) -> f64 {
        let mut prev = SpeedPoint {
            t: 0.0,
            speed: self.speed,
        };
        for &p in &self.speed_schedule {
            if t < p.t {
                let span = p.t - prev.t;
                if span <= 0.0 {
                    return prev.speed;
                }
                return prev.speed + (p.speed - prev.speed) * ((t - prev.t) / span);
            }
            prev = p;
        }
        prev.speed
    }

    /// Number of fixed time steps in the run.
    pub fn steps(&self) -> u64 {
        libm::round(self.duration / self.dt) as u64
    }

    /// Checks every field a user can set against its range. Errors name the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        check("speed", self.speed, SPEED_RANGE, " mm/s")
            .map_err(|e| e.because(SPEED_LIMIT_REASON))?;
        check("duration", self.duration, DURATION_RANGE, " s")?;
        check("dt", self.dt, DT_RANGE, " s")?;
        check("variability", self.variability, VARIABILITY_RANGE, "")?;
        let mut last = 0.0;
        for (i, p) in self.speed_schedule.iter().enumerate() {
            check(
                &format!("speed_schedule[{i}].speed"),
                p.speed,
                SPEED_RANGE,
                " mm/s",
            )
            .map_err(|e| e.because(SPEED_LIMIT_REASON))?;
            check(
                &format!("speed_schedule[{i}].t"),
                p.t,
                (last, DURATION_RANGE.1),
                " s",
            )?;
            last = p.t;
        }
        check_terrain(&self.terrain)?;
        if let StartPosture::Explicit { x } = &self.start {
            for (i, (leg, &v)) in LegId::ALL.iter().zip(x).enumerate() {
                let plan = self.step.plan(leg.segment());
                let range = (
                    plan.pep - plan.length() / 4.0,
                    plan.aep + plan.length() / 4.0,
                );
                check(&format!("start.x[{i}]"), v, range, &format!(" mm ({leg})"))?;
            }
        }
        for (i, h) in self.holds.iter().enumerate() {
            check(&format!("holds[{i}].start"), h.start, DURATION_RANGE, " s")?;
            check(
                &format!("holds[{i}].duration"),
                h.duration,
                (0.0, 60.0),
                " s",
            )?;
        }
        let c = &self.coordination;
        for (name, path) in [
            ("rule1", c.rule1),
            ("rule1_contra", c.rule1_contra),
            ("rule2_ipsi", c.rule2_ipsi),
            ("rule2_contra", c.rule2_contra),
            ("rule3_ipsi", c.rule3_ipsi),
            ("rule3_contra", c.rule3_contra),
            ("rule4", c.rule4),
        ] {
            check(
                &format!("coordination.{name}.gain"),
                path.gain,
                GAIN_RANGE,
                "",
            )?;
        }
        check("coordination.rule1_tail", c.rule1_tail, (0.0, 1.0), " s")?;
        check("coordination.rule2_delay", c.rule2_delay, (0.0, 1.0), " s")?;
        check(
            "coordination.rule2_duration",
            c.rule2_duration,
            (0.0, 1.0),
            " s",
        )?;
        check(
            "coordination.rule3_onset_slow",
            c.rule3_onset_slow,
            (0.0, 0.99),
            "",
        )?;
        check(
            "coordination.rule3_onset_fast",
            c.rule3_onset_fast,
            (0.0, 0.99),
            "",
        )?;
        check(
            "coordination.rule3_contra_onset",
            c.rule3_contra_onset,
            (0.0, 0.99),
            "",
        )?;
        check(
            "coordination.fast_speed",
            c.fast_speed,
            (1.0, 1000.0),
            " mm/s",
        )?;
        check("coordination.min_stance", c.min_stance, (0.05, 0.9), "")?;
        let s = &self.step;
        check("step.swing_speed", s.swing_speed, (20.0, 2000.0), " mm/s")?;
        check("step.tau_x", s.tau_x, (1e-3, 0.2), " s")?;
        check("step.tau_z", s.tau_z, (1e-3, 0.2), " s")?;
        check("step.swing_height", s.swing_height, (0.5, 15.0), " mm")?;
        check("step.pep_scatter", s.pep_scatter, (0.0, 5.0), " mm")?;
        check("step.aep_scatter", s.aep_scatter, (0.0, 5.0), " mm")?;
        check("step.leg_scatter", s.leg_scatter, (0.0, 5.0), " mm")?;
        for (i, p) in s.plans.iter().enumerate() {
            check(
                &format!("step.plans[{i}].lateral"),
                p.lateral,
                (4.0, 30.0),
                " mm",
            )?;
            check(
                &format!("step.plans[{i}].aep"),
                p.aep,
                (p.pep + 2.0, p.pep + 40.0),
                " mm (2 to 40 mm ahead of pep)",
            )?;
        }
        let b = &self.body;
        check("body.rest_length", b.rest_length, (3.0, 20.0), " mm")?;
        check("body.weight", b.weight, (0.0, 3.0 * b.rest_length), " mm")?;
        check(
            "body.centre_of_mass_x",
            b.centre_of_mass_x,
            (-20.0, 20.0),
            " mm",
        )?;
        check(
            "body.tilt_regularisation",
            b.tilt_regularisation,
            (0.01, 1e4),
            "",
        )?;
        for (i, m) in self.geometry.legs.iter().enumerate() {
            for (name, v) in [("coxa", m.coxa), ("femur", m.femur), ("tibia", m.tibia)] {
                check(&format!("geometry.legs[{i}].{name}"), v, (0.1, 40.0), " mm")?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn default_is_valid_and_round_trips_through_json() {
        let s = Scenario::default();
        s.validate().unwrap();
        let json = serde_json::to_string(&s).unwrap();
        let back: Scenario = serde_json::from_str(&json).unwrap();
        assert_eq!(back, s);
        let partial: Scenario = serde_json::from_str(r#"{"speed": 80}"#).unwrap();
        assert_eq!(partial.speed, 80.0);
        assert_eq!(partial.dt, s.dt);
    }

    #[test]
    fn speed_schedule_ramps_between_points() {
        let s = Scenario {
            speed: 10.0,
            speed_schedule: vec![SpeedPoint {
                t: 10.0,
                speed: 100.0,
            }],
            ..Scenario::default()
        };
        assert_eq!(s.speed_at(0.0), 10.0);
        assert_eq!(s.speed_at(5.0), 55.0);
        assert_eq!(s.speed_at(20.0), 100.0);
    }

    #[test]
    fn out_of_range_fields_are_named() {
        let s = Scenario {
            speed: 900.0,
            ..Scenario::default()
        };
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "speed");
        assert!(e.to_string().contains("between 0 and 100 mm/s ("));
        let mut s = Scenario::default();
        s.coordination.rule2_contra.gain = f64::NAN;
        assert_eq!(
            s.validate().unwrap_err().field,
            "coordination.rule2_contra.gain"
        );
    }

    #[test]
    fn variability_is_validated_and_zero_gives_the_noise_free_model() {
        let mut s = Scenario {
            variability: 3.5,
            ..Scenario::default()
        };
        assert_eq!(s.validate().unwrap_err().field, "variability");
        s.variability = 0.0;
        s.duration = 3.0;
        let t = crate::Trace::record(&s, 0.01).unwrap();
        // From the default start the seed draws only the legs' variability: without it the
        // seed changes nothing, with it the run differs.
        let mut other = s.clone();
        other.seed = 99;
        assert_eq!(
            crate::Trace::record(&other, 0.01).unwrap().digest(),
            t.digest()
        );
        s.variability = 1.0;
        other.variability = 1.0;
        assert_ne!(
            crate::Trace::record(&s, 0.01).unwrap().digest(),
            crate::Trace::record(&other, 0.01).unwrap().digest()
        );
    }
}
