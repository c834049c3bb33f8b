//! The scenario: everything that determines a run. A URL, a preset, a
//! test and a CLI invocation all describe one of these; the same scenario gives the same run,
//! bit for bit, on every platform.

use std::ops::ControlFlow;

use serde::{Deserialize, Serialize};

use crate::amputation::Lost;
use crate::body::BodyParams;
use crate::controls;
use crate::coordination::{Coordination, PathId, PerPath};
use crate::geometry::{Geometry, LegId};
use crate::step_generator::StepParams;
use crate::terrain::Terrain;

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
#[serde(
    tag = "kind",
    rename_all = "snake_case",
    deny_unknown_fields,
    try_from = "StartPostureJson"
)]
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

/// The form [`StartPosture`] is read from (see [`crate::tagged`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StartPostureJson {
    kind: StartPostureKind,
    x: Option<[f64; 6]>,
}

#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum StartPostureKind {
    Default,
    Explicit,
    Random,
    ContralateralEqual,
}

impl TryFrom<StartPostureJson> for StartPosture {
    type Error = String;

    fn try_from(j: StartPostureJson) -> Result<StartPosture, String> {
        use crate::tagged::{need, only};
        let given = [("x", j.x.is_some())];
        let (kind, posture) = match j.kind {
            StartPostureKind::Default => ("default", StartPosture::Default),
            StartPostureKind::Random => ("random", StartPosture::Random),
            StartPostureKind::ContralateralEqual => {
                ("contralateral_equal", StartPosture::ContralateralEqual)
            }
            StartPostureKind::Explicit => {
                only("explicit", &["x"], &given)?;
                return Ok(StartPosture::Explicit {
                    x: need("explicit", "x", j.x)?,
                });
            }
        };
        only(kind, &[], &given)?;
        Ok(posture)
    }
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

/// The text form of links and the CLI: `default`, `random`, `contralateral-equal`, or
/// `x:X1,…,X6` (mm, L1 … R3).
impl std::fmt::Display for StartPosture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartPosture::Default => f.write_str("default"),
            StartPosture::Random => f.write_str("random"),
            StartPosture::ContralateralEqual => f.write_str("contralateral-equal"),
            StartPosture::Explicit { x } => {
                f.write_str("x:")?;
                for (i, v) in x.iter().enumerate() {
                    if i > 0 {
                        f.write_str(",")?;
                    }
                    write!(f, "{v}")?;
                }
                Ok(())
            }
        }
    }
}

/// Reads the text form of [`Display`](std::fmt::Display); `contra` (the word of v1 links) is
/// read as `contralateral-equal`.
impl std::str::FromStr for StartPosture {
    type Err = String;

    fn from_str(v: &str) -> Result<StartPosture, String> {
        let form = "start must be default, random, contralateral-equal or x:X1,X2,X3,X4,X5,X6";
        Ok(match v.trim() {
            "default" => StartPosture::Default,
            "random" => StartPosture::Random,
            "contralateral-equal" | "contra" => StartPosture::ContralateralEqual,
            other => {
                let n: Option<Vec<f64>> = other
                    .strip_prefix("x:")
                    .ok_or(form)?
                    .split(',')
                    .map(|x| x.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
                    .collect();
                StartPosture::Explicit {
                    x: n.and_then(|n| n.try_into().ok()).ok_or(form)?,
                }
            }
        })
    }
}

/// A live change of the experiment (an intervention). Its text form is the link's
/// `KEY=VALUE`: `s=80` (speed, mm/s), `off=1,1c` / `on=1c` (rule paths switched off / on from
/// now on, the others as they are), `g2=0.5` (a rule path's gain), `h=R2:0.5` (hold a leg for
/// 0.5 s from now), `load=off` / `load=on` (the load condition of lift-off, [`controls::LOAD`]),
/// `turn=5` (the path's curvature, 1/m, [`controls::TURN`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename_all = "snake_case",
    deny_unknown_fields,
    try_from = "ChangeJson"
)]
pub enum Change {
    /// Walking speed from now on, mm/s (a speed schedule ends here).
    Speed { speed: f64 },
    /// The rule paths marked, in the order of [`PathId::ALL`], are switched off from now on.
    Off { paths: PerPath<bool> },
    /// The rule paths marked are switched on from now on.
    On { paths: PerPath<bool> },
    /// The gain of rule path `path` from now on (in files: its index in [`PathId::ALL`]).
    Gain { path: PathId, gain: f64 },
    /// Hold a leg for `duration` s from now (as [`Hold`]).
    Hold { leg: LegId, duration: f64 },
    /// The load condition of lift-off ([`controls::LOAD`]) on or off from now on.
    Load { on: bool },
    /// The curvature of the body's path from now on, 1/m ([`controls::TURN`]).
    Turn { turn: f64 },
}

/// The form [`Change`] is read from (see [`crate::tagged`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ChangeJson {
    kind: ChangeKind,
    speed: Option<f64>,
    paths: Option<PerPath<bool>>,
    path: Option<PathId>,
    gain: Option<f64>,
    leg: Option<LegId>,
    duration: Option<f64>,
    on: Option<bool>,
    turn: Option<f64>,
}

#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum ChangeKind {
    Speed,
    Off,
    On,
    Gain,
    Hold,
    Load,
    Turn,
}

impl TryFrom<ChangeJson> for Change {
    type Error = String;

    fn try_from(j: ChangeJson) -> Result<Change, String> {
        use crate::tagged::{need, only};
        let given = [
            ("speed", j.speed.is_some()),
            ("paths", j.paths.is_some()),
            ("path", j.path.is_some()),
            ("gain", j.gain.is_some()),
            ("leg", j.leg.is_some()),
            ("duration", j.duration.is_some()),
            ("on", j.on.is_some()),
            ("turn", j.turn.is_some()),
        ];
        Ok(match j.kind {
            ChangeKind::Speed => {
                only("speed", &["speed"], &given)?;
                Change::Speed {
                    speed: need("speed", "speed", j.speed)?,
                }
            }
            ChangeKind::Off => {
                only("off", &["paths"], &given)?;
                Change::Off {
                    paths: need("off", "paths", j.paths)?,
                }
            }
            ChangeKind::On => {
                only("on", &["paths"], &given)?;
                Change::On {
                    paths: need("on", "paths", j.paths)?,
                }
            }
            ChangeKind::Gain => {
                only("gain", &["path", "gain"], &given)?;
                Change::Gain {
                    path: need("gain", "path", j.path)?,
                    gain: need("gain", "gain", j.gain)?,
                }
            }
            ChangeKind::Hold => {
                only("hold", &["leg", "duration"], &given)?;
                Change::Hold {
                    leg: need("hold", "leg", j.leg)?,
                    duration: need("hold", "duration", j.duration)?,
                }
            }
            ChangeKind::Load => {
                only("load", &["on"], &given)?;
                Change::Load {
                    on: need("load", "on", j.on)?,
                }
            }
            ChangeKind::Turn => {
                only("turn", &["turn"], &given)?;
                Change::Turn {
                    turn: need("turn", "turn", j.turn)?,
                }
            }
        })
    }
}

impl std::fmt::Display for Change {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Change::Speed { speed } => write!(f, "{}={speed}", controls::SPEED.key),
            Change::Off { paths } | Change::On { paths } => {
                let key = if matches!(self, Change::On { .. }) {
                    "on"
                } else {
                    "off"
                };
                let keys = crate::coordination::path_keys(paths);
                write!(f, "{key}={}", keys.join(","))
            }
            Change::Gain { path, gain } => write!(f, "{}{path}={gain}", controls::GAIN.key),
            Change::Hold { leg, duration } => {
                write!(f, "{}={leg}:{duration}", controls::HOLD_DURATION.key)
            }
            Change::Load { on } => {
                write!(f, "{}={}", controls::LOAD.key, controls::Switch::word(on))
            }
            Change::Turn { turn } => write!(f, "{}={turn}", controls::TURN.key),
        }
    }
}

impl std::str::FromStr for Change {
    type Err = String;

    fn from_str(text: &str) -> Result<Change, String> {
        let form = || {
            format!(
                "a change is s=SPEED, turn=CURVATURE, off=PATH,…, on=PATH,…, gPATH=GAIN, h=LEG:DURATION or load=on|off (PATH one of {})",
                PathId::keys_text()
            )
        };
        let (key, value) = text.trim().split_once('=').ok_or_else(form)?;
        let number = |v: &str| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{key}={v:.40}: not a number"))
        };
        let path = PathId::parse;
        match key {
            "s" => Ok(Change::Speed {
                speed: number(value)?,
            }),
            "off" | "on" => {
                let mut paths = [false; PathId::COUNT];
                for k in value.split(',').filter(|k| !k.is_empty()) {
                    let p = path(k.trim()).ok_or_else(|| format!("{key}: no rule path {k:.8}"))?;
                    paths[p.index()] = true;
                }
                Ok(if key == "on" {
                    Change::On { paths }
                } else {
                    Change::Off { paths }
                })
            }
            "h" => {
                let (leg, duration) = value.split_once(':').ok_or_else(form)?;
                Ok(Change::Hold {
                    leg: LegId::parse(leg.trim()).ok_or_else(|| format!("h: no leg {leg:.8}"))?,
                    duration: number(duration)?,
                })
            }
            k if k == controls::LOAD.key => Ok(Change::Load {
                on: controls::LOAD.parse(value)?,
            }),
            k if k == controls::TURN.key => Ok(Change::Turn {
                turn: number(value)?,
            }),
            k => match k.strip_prefix('g').and_then(path) {
                Some(path) => Ok(Change::Gain {
                    path,
                    gain: number(value)?,
                }),
                None => Err(form()),
            },
        }
    }
}

/// A change at a simulated time: it takes effect before the time step that starts at `t`
/// (rounded to the nearest step), so live changes and their replay from a link act at the
/// same step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Intervention {
    pub t: f64,
    pub change: Change,
}

impl Intervention {
    /// The index of the time step before which it acts.
    pub fn step_index(&self, dt: f64) -> u64 {
        libm::round(self.t / dt).max(0.0) as u64
    }
}

/// The text form of `--at` and of links: `T:KEY=VALUE`, e.g. `10:s=80`, `8:off=1,1c`,
/// `6.4:h=R2:0.5`.
impl std::fmt::Display for Intervention {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.t, self.change)
    }
}

impl std::str::FromStr for Intervention {
    type Err = String;

    fn from_str(text: &str) -> Result<Intervention, String> {
        let (t, change) = text
            .split_once(':')
            .ok_or("an intervention is T:KEY=VALUE, e.g. 10:s=80")?;
        let t = t
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|t| t.is_finite())
            .ok_or_else(|| format!("{t:.20}: the time of an intervention must be a number"))?;
        Ok(Intervention {
            t,
            change: change.parse()?,
        })
    }
}

/// Everything that determines a run: the initial settings and the timeline of interventions.
/// `Default` is a standard straight walk.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Walking speed of the body at t = 0, mm/s.
    pub speed: f64,
    /// Further speeds over time; empty for a constant speed.
    pub speed_schedule: Vec<SpeedPoint>,
    /// Curvature of the body's path at t = 0, 1/m, positive to the left ([`controls::TURN`]).
    pub turn: f64,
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
    /// The legs removed (none, one, or both middle legs): [`crate::amputation`].
    pub without: Lost,
    pub holds: Vec<Hold>,
    pub coordination: Coordination,
    pub step: StepParams,
    pub body: BodyParams,
    pub geometry: Geometry,
    /// Live changes at their simulated times, in time order.
    pub timeline: Vec<Intervention>,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            speed: controls::SPEED.default,
            speed_schedule: Vec::new(),
            turn: controls::TURN.default,
            duration: controls::DURATION.default,
            dt: controls::DT.default,
            seed: controls::SEED.default as u64,
            variability: controls::VARIABILITY.default,
            terrain: Terrain::Flat,
            start: StartPosture::Default,
            without: Lost::NONE,
            holds: Vec::new(),
            coordination: Coordination::default(),
            step: StepParams::default(),
            body: BodyParams::default(),
            geometry: Geometry::default(),
            timeline: Vec::new(),
        }
    }
}

/// Simulated time a run fingerprint covers, s: the first seconds of a run, or the seconds
/// after its last intervention (see [`Scenario::fingerprint_time`]).
pub const FINGERPRINT_TIME: f64 = 10.0;

/// Limits of the values a scenario may hold (see [`controls`]). Outside them the model is not
/// meant to work (or a run would take unreasonably long); `validate` names the field and the
/// range.
pub const SPEED_RANGE: (f64, f64) = controls::SPEED.range;
pub const SPEED_LIMIT_REASON: &str = controls::SPEED_LIMIT_REASON;
pub const DURATION_RANGE: (f64, f64) = controls::DURATION.range;
pub const DT_RANGE: (f64, f64) = controls::DT.range;
pub const GAIN_RANGE: (f64, f64) = controls::GAIN.range;
pub const VARIABILITY_RANGE: (f64, f64) = controls::VARIABILITY.range;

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

/// Visits one bounded number: its field's name (made only when needed), the value, its
/// allowed range and unit. `Break` stops the walk.
type Visit<'a> = dyn FnMut(&dyn Fn() -> String, &mut f64, (f64, f64), &str) -> ControlFlow<()> + 'a;

/// Walks the terrain's bounded numbers.
fn walk_terrain(t: &mut Terrain, v: &mut Visit<'_>) -> ControlFlow<()> {
    let mut visit = |c: &controls::Control, x: &mut f64| v(&|| c.field.into(), x, c.range, c.unit);
    match t {
        Terrain::Flat => {}
        Terrain::Obstacle { x0, length, height } => {
            visit(&controls::TERRAIN_X0, x0)?;
            visit(&controls::TERRAIN_LENGTH, length)?;
            visit(&controls::OBSTACLE_HEIGHT, height)?;
        }
        Terrain::Hole { x0, length, depth } => {
            visit(&controls::TERRAIN_X0, x0)?;
            visit(&controls::TERRAIN_LENGTH, length)?;
            visit(&controls::HOLE_DEPTH, depth)?;
        }
        Terrain::Rough {
            amplitude,
            wavelength,
            ..
        } => {
            visit(&controls::ROUGH_AMPLITUDE, amplitude)?;
            visit(&controls::ROUGH_WAVELENGTH, wavelength)?;
        }
    }
    ControlFlow::Continue(())
}

/// The first number out of its range, as an error.
fn first_error(walk: impl FnOnce(&mut Visit<'_>) -> ControlFlow<()>) -> Result<(), ScenarioError> {
    let mut error = None;
    let _ = walk(&mut |field, v, range, unit| {
        if v.is_finite() && *v >= range.0 && *v <= range.1 {
            ControlFlow::Continue(())
        } else {
            error = Some(ScenarioError {
                field: field(),
                allowed: controls::allowed(range, unit),
                range: Some(range),
            });
            ControlFlow::Break(())
        }
    });
    error.map_or(Ok(()), Err)
}

/// Checks the terrain's parameters against their ranges; errors name the field.
pub fn check_terrain(t: &Terrain) -> Result<(), ScenarioError> {
    first_error(|v| walk_terrain(&mut t.clone(), v))
}

impl Scenario {
    /// Walking speed at time `t`, from the schedule (interventions aside: see
    /// [`Simulation::speed`](crate::Simulation::speed)).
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

    /// Simulated time the run fingerprint covers, s: the first [`FINGERPRINT_TIME`] seconds
    /// (at most the duration), or up to [`FINGERPRINT_TIME`] after the last intervention, so
    /// that every change shows in it.
    pub fn fingerprint_time(&self) -> f64 {
        let after = FINGERPRINT_TIME;
        match self.timeline.last() {
            Some(last) => last.t + after,
            None => self.duration.min(after),
        }
    }

    /// The settings alone: the same initial settings without the timeline.
    pub fn without_timeline(&self) -> Scenario {
        Scenario {
            timeline: Vec::new(),
            ..self.clone()
        }
    }

    /// Walks every bounded number a user can set, in a fixed order (a range may depend on a
    /// field before it). The one list [`validate`](Scenario::validate) and
    /// [`clamp`](Scenario::clamp) share.
    fn walk(&mut self, v: &mut Visit<'_>) -> ControlFlow<()> {
        use controls::*;
        let c = |c: &'static Control| move || c.field.to_string();
        let speed = SPEED.unit_and_reason();
        v(&c(&SPEED), &mut self.speed, SPEED.range, &speed)?;
        let turn = TURN.unit_and_reason();
        v(&c(&TURN), &mut self.turn, TURN.range, &turn)?;
        v(
            &c(&DURATION),
            &mut self.duration,
            DURATION.range,
            DURATION.unit,
        )?;
        v(&c(&DT), &mut self.dt, DT.range, DT.unit)?;
        v(
            &c(&VARIABILITY),
            &mut self.variability,
            VARIABILITY.range,
            VARIABILITY.unit,
        )?;
        let mut last = 0.0;
        for (i, p) in self.speed_schedule.iter_mut().enumerate() {
            v(
                &|| format!("speed_schedule[{i}].speed"),
                &mut p.speed,
                SPEED.range,
                &speed,
            )?;
            v(
                &|| format!("speed_schedule[{i}].t"),
                &mut p.t,
                (last, DURATION.range.1),
                "s",
            )?;
            last = p.t;
        }
        walk_terrain(&mut self.terrain, v)?;
        for (i, h) in self.holds.iter_mut().enumerate() {
            let r = (HOLD_START.range, HOLD_DURATION.range);
            v(&|| format!("holds[{i}].start"), &mut h.start, r.0, "s")?;
            v(
                &|| format!("holds[{i}].duration"),
                &mut h.duration,
                r.1,
                "s",
            )?;
        }
        let co = &mut self.coordination;
        for (id, path) in PathId::ALL.into_iter().zip(co.paths_mut()) {
            v(
                &|| format!("coordination.{}.gain", id.field()),
                &mut path.gain,
                GAIN.range,
                GAIN.unit,
            )?;
        }
        let unit = (0.0, 1.0);
        let onset = (0.0, 0.99);
        for (name, x, range, u) in [
            ("rule1_tail", &mut co.rule1_tail, unit, "s"),
            ("rule2_delay", &mut co.rule2_delay, unit, "s"),
            ("rule2_duration", &mut co.rule2_duration, unit, "s"),
            (
                "rule2_contra_lag",
                &mut co.rule2_contra_lag,
                (0.0, 50.0),
                "mm",
            ),
            (
                "rule2_contra_from",
                &mut co.rule2_contra_from,
                (1.0, 1000.0),
                "mm/s",
            ),
            ("rule3_onset_slow", &mut co.rule3_onset_slow, onset, ""),
            ("rule3_onset_fast", &mut co.rule3_onset_fast, onset, ""),
            ("rule3_contra_onset", &mut co.rule3_contra_onset, onset, ""),
            ("fast_speed", &mut co.fast_speed, (1.0, 1000.0), "mm/s"),
            ("min_stance", &mut co.min_stance, (0.05, 0.9), ""),
        ] {
            v(&|| format!("coordination.{name}"), x, range, u)?;
        }
        let s = &mut self.step;
        for (name, x, range, u) in [
            ("swing_speed", &mut s.swing_speed, (20.0, 2000.0), "mm/s"),
            ("tau_x", &mut s.tau_x, (1e-3, 0.2), "s"),
            ("tau_z", &mut s.tau_z, (1e-3, 0.2), "s"),
            ("swing_height", &mut s.swing_height, (0.5, 15.0), "mm"),
            ("pep_scatter", &mut s.pep_scatter, (0.0, 5.0), "mm"),
            ("aep_scatter", &mut s.aep_scatter, (0.0, 5.0), "mm"),
            ("leg_scatter", &mut s.leg_scatter, (0.0, 5.0), "mm"),
        ] {
            v(&|| format!("step.{name}"), x, range, u)?;
        }
        for (i, p) in s.plans.iter_mut().enumerate() {
            v(
                &|| format!("step.plans[{i}].lateral"),
                &mut p.lateral,
                (4.0, 30.0),
                "mm",
            )?;
            // The PEP first, so that the AEP's range (and the start positions' ranges, from
            // both) is a range.
            v(
                &|| format!("step.plans[{i}].pep"),
                &mut p.pep,
                (-80.0, 80.0),
                "mm",
            )?;
            let range = (p.pep + 2.0, p.pep + 40.0);
            v(
                &|| format!("step.plans[{i}].aep"),
                &mut p.aep,
                range,
                "mm (2 to 40 mm ahead of pep)",
            )?;
        }
        // After the step plans: each start position's range comes from its leg's plan.
        if let StartPosture::Explicit { x } = &mut self.start {
            for (i, (leg, x)) in LegId::ALL.iter().zip(x).enumerate() {
                let plan = self.step.plan(leg.segment());
                let range = (
                    plan.pep - plan.length() / 4.0,
                    plan.aep + plan.length() / 4.0,
                );
                v(
                    &|| format!("start.x[{i}]"),
                    x,
                    range,
                    &format!("mm ({leg})"),
                )?;
            }
        }
        let b = &mut self.body;
        v(
            &|| "body.rest_length".into(),
            &mut b.rest_length,
            (3.0, 20.0),
            "mm",
        )?;
        let weight = (0.0, 3.0 * b.rest_length);
        v(&|| "body.weight".into(), &mut b.weight, weight, "mm")?;
        v(
            &|| "body.centre_of_mass_x".into(),
            &mut b.centre_of_mass_x,
            (-20.0, 20.0),
            "mm",
        )?;
        v(
            &|| "body.tilt_regularisation".into(),
            &mut b.tilt_regularisation,
            (0.01, 1e4),
            "",
        )?;
        v(
            &|| "body.wait_margin".into(),
            &mut b.wait_margin,
            (0.1, 10.0),
            "mm",
        )?;
        for (i, m) in self.geometry.legs.iter_mut().enumerate() {
            for (name, x) in [
                ("coxa", &mut m.coxa),
                ("femur", &mut m.femur),
                ("tibia", &mut m.tibia),
            ] {
                v(
                    &|| format!("geometry.legs[{i}].{name}"),
                    x,
                    (0.1, 40.0),
                    "mm",
                )?;
            }
        }
        let mut last = 0.0;
        for (i, e) in self.timeline.iter_mut().enumerate() {
            v(
                &|| format!("timeline[{i}].t"),
                &mut e.t,
                (last, AT.range.1),
                "s",
            )?;
            last = e.t;
            match &mut e.change {
                Change::Speed { speed: x } => {
                    v(&|| format!("timeline[{i}].speed"), x, SPEED.range, &speed)?
                }
                Change::Gain { gain, .. } => v(
                    &|| format!("timeline[{i}].gain"),
                    gain,
                    GAIN.range,
                    GAIN.unit,
                )?,
                Change::Hold { duration, .. } => v(
                    &|| format!("timeline[{i}].duration"),
                    duration,
                    HOLD_DURATION.range,
                    HOLD_DURATION.unit,
                )?,
                Change::Turn { turn } => {
                    let unit = TURN.unit_and_reason();
                    v(&|| format!("timeline[{i}].turn"), turn, TURN.range, &unit)?
                }
                Change::Off { .. } | Change::On { .. } | Change::Load { .. } => {}
            }
        }
        ControlFlow::Continue(())
    }

    /// Reads a scenario from its JSON (fields left out take their defaults), not yet
    /// validated. The error names the field that does not read: `speed: invalid type: …`.
    pub fn from_json(text: &str) -> Result<Scenario, String> {
        let mut de = serde_json::Deserializer::from_str(text);
        let s: Scenario = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            match e.path().to_string().as_str() {
                "." => e.inner().to_string(),
                path => format!("{path}: {}", e.inner()),
            }
        })?;
        de.end().map_err(|e| e.to_string())?;
        Ok(s)
    }

    /// Checks every field a user can set against its range. Errors name the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let lost = |field: String, leg: LegId| {
            Err(ScenarioError {
                field,
                allowed: format!(
                    "a leg the insect has ({leg} is lost: without={})",
                    self.without
                ),
                range: None,
            })
        };
        for (i, h) in self.holds.iter().enumerate() {
            if self.without.contains(h.leg) {
                return lost(format!("holds[{i}].leg"), h.leg);
            }
        }
        for (i, e) in self.timeline.iter().enumerate() {
            if let Change::Hold { leg, .. } = e.change
                && self.without.contains(leg)
            {
                return lost(format!("timeline[{i}].leg"), leg);
            }
        }
        first_error(|v| self.clone().walk(v))
    }

    /// Moves every number outside its range into it (the lower end for a non-number), so that
    /// the scenario is valid. Returns one line
    /// per change, naming the field and the value it now has.
    pub fn clamp(&mut self) -> Vec<String> {
        let mut notes = Vec::new();
        let without = self.without;
        let before = self.holds.len() + self.timeline.len();
        self.holds.retain(|h| !without.contains(h.leg));
        self.timeline
            .retain(|e| !matches!(e.change, Change::Hold { leg, .. } if without.contains(leg)));
        if self.holds.len() + self.timeline.len() < before {
            notes.push(format!(
                "holds: a hold of a lost leg was dropped (without={without})"
            ));
        }
        let _ = self.walk(&mut |field, v, range, unit| {
            if !(v.is_finite() && *v >= range.0 && *v <= range.1) {
                let fixed = if v.is_finite() {
                    v.clamp(range.0, range.1)
                } else {
                    range.0
                };
                notes.push(format!(
                    "{} must be {}: clamped to {fixed}",
                    field(),
                    controls::allowed(range, unit)
                ));
                *v = fixed;
            }
            ControlFlow::Continue(())
        });
        notes
    }
}

/// The scenario's JSON Schema (draft 2020-12), made from what is said once elsewhere: the
/// shape and defaults from `Scenario::default()`'s JSON, the range and unit of each bounded
/// number from the walk `validate` checks. Fields whose text forms the link defines (terrain,
/// start, holds, timeline) are described, not spelled out.
pub fn json_schema() -> serde_json::Value {
    use serde_json::{Map, Value, json};
    fn shape(v: &Value) -> Value {
        let mut s = match v {
            Value::Bool(_) => json!({"type": "boolean"}),
            Value::Number(n) if n.is_u64() => json!({"type": "integer", "minimum": 0}),
            Value::Number(_) => json!({"type": "number"}),
            Value::String(_) => json!({"type": "string"}),
            Value::Array(items) if items.is_empty() => json!({"type": "array"}),
            Value::Array(items) => json!({
                "type": "array",
                "prefixItems": items.iter().map(shape).collect::<Vec<_>>(),
                "minItems": items.len(),
                "maxItems": items.len(),
            }),
            Value::Object(fields) => json!({
                "type": "object",
                "properties": fields.iter().map(|(k, v)| (k.clone(), shape(v))).collect::<Map<_, _>>(),
                "additionalProperties": false,
            }),
            Value::Null => json!({}),
        };
        s["default"] = v.clone();
        s
    }
    let default = Scenario::default();
    let mut schema = shape(&serde_json::to_value(&default).unwrap_or_default());
    let _ = default.clone().walk(&mut |field, _, range, unit| {
        let path = field();
        let mut node = &mut schema;
        for part in path.split('.') {
            let (name, index) = match part.split_once('[') {
                Some((n, i)) => (n, i.trim_end_matches(']').parse::<usize>().ok()),
                None => (part, None),
            };
            node = &mut node["properties"][name];
            if let Some(i) = index {
                node = &mut node["prefixItems"][i];
            }
        }
        if node.is_object() {
            node["minimum"] = json!(range.0);
            node["maximum"] = json!(range.1);
            if !unit.is_empty() {
                node["description"] = json!(unit);
            }
        }
        ControlFlow::Continue(())
    });
    let forms = [
        (
            "terrain",
            "flat, or {\"kind\": \"obstacle\" | \"hole\" | \"rough\", …}; the link's text forms: obstacle:X0:LENGTH:HEIGHT, hole:X0:LENGTH:DEPTH, rough:AMPLITUDE",
        ),
        (
            "start",
            "default, random, contralateral_equal or {\"explicit\": {\"x\": [six body-frame x, mm]}}",
        ),
        (
            "holds",
            "legs held still in their power stroke: [{\"leg\": \"R2\", \"start\": s, \"duration\": s}]",
        ),
        (
            "timeline",
            "live changes at their times, in time order, as the link's at=T:KEY=VALUE",
        ),
    ];
    for (field, text) in forms {
        schema["properties"][field]["description"] = json!(text);
    }
    schema["$schema"] = json!("https://json-schema.org/draft/2020-12/schema");
    schema["title"] = json!("carausius scenario");
    schema
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Each value's JSON reads back as itself, and each `(json, words)` is refused with an
    /// error containing `words`.
    fn reads_back<T>(all: &[T], refused: &[(&str, &str)])
    where
        T: Serialize + for<'de> Deserialize<'de> + PartialEq + std::fmt::Debug,
    {
        for v in all {
            let json = serde_json::to_string(v).unwrap();
            assert_eq!(&serde_json::from_str::<T>(&json).unwrap(), v, "{json}");
        }
        for (bad, says) in refused {
            let e = serde_json::from_str::<T>(bad).unwrap_err().to_string();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn every_start_posture_round_trips_and_takes_only_its_fields() {
        let x = [1.0, -2.0, 3.5, 4.0, 0.0, -6.25];
        reads_back(
            &[
                StartPosture::Default,
                StartPosture::Explicit { x },
                StartPosture::Random,
                StartPosture::ContralateralEqual,
            ],
            &[
                (r#"{"kind":"random","x":[1,2,3,4,5,6]}"#, "no field `x`"),
                (r#"{"kind":"explicit"}"#, "missing field `x`"),
                (r#"{"kind":"explicit","x":[1,2,3]}"#, "invalid length 3"),
                (r#"{"kind":"default","seed":1}"#, "unknown field `seed`"),
                (r#"{"kind":"tripod"}"#, "unknown variant `tripod`"),
            ],
        );
        assert_eq!(
            serde_json::to_string(&StartPosture::ContralateralEqual).unwrap(),
            r#"{"kind":"contralateral_equal"}"#
        );
    }

    #[test]
    fn every_change_round_trips_and_takes_only_its_fields() {
        let mut paths = [false; PathId::COUNT];
        paths[2] = true;
        reads_back(
            &[
                Change::Speed { speed: 80.0 },
                Change::Off { paths },
                Change::On { paths },
                Change::Gain {
                    path: PathId::Rule2Contra,
                    gain: 0.5,
                },
                Change::Hold {
                    leg: LegId::R2,
                    duration: 0.6,
                },
                Change::Load { on: false },
            ],
            &[
                (r#"{"kind":"speed","speed":80,"gain":1}"#, "no field `gain`"),
                (r#"{"kind":"load","on":true,"speed":3}"#, "no field `speed`"),
                (r#"{"kind":"load"}"#, "missing field `on`"),
                (
                    r#"{"kind":"gain","path":1,"gain":1,"leg":"R2"}"#,
                    "no field `leg`",
                ),
                (
                    r#"{"kind":"hold","leg":"R2","speed":3,"duration":1}"#,
                    "no field `speed`",
                ),
                (
                    r#"{"kind":"off","paths":[true,false,false,false,false,false,false],"path":1}"#,
                    "no field `path`",
                ),
                (r#"{"kind":"hold","leg":"R2"}"#, "missing field `duration`"),
                (r#"{"kind":"on"}"#, "missing field `paths`"),
                (
                    r#"{"kind":"speed","speed":80,"rate":2}"#,
                    "unknown field `rate`",
                ),
                (r#"{"kind":"jump"}"#, "unknown variant `jump`"),
            ],
        );
    }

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
