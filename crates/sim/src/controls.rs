//! The controls: one home for every fact of a number a user can set (its scenario field, link
//! key, allowed range, default, unit and label). The page sets its inputs from this table, the
//! CLI checks its flags against it, the link codec writes its keys and
//! [`Scenario::validate`](crate::Scenario::validate) / [`Scenario::clamp`](crate::Scenario::clamp)
//! hold scenarios to its ranges.

use crate::terrain;

/// A number a user can set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Control {
    /// The field of the scenario, as `validate` names it (`speed`, `holds[].duration`).
    pub field: &'static str,
    /// The key in links and in `--at` (empty when the link writes the field by its path).
    pub key: &'static str,
    /// What the page and the CLI call it.
    pub label: &'static str,
    /// Unit, for messages and labels ("" when it has none).
    pub unit: &'static str,
    /// Allowed values, inclusive.
    pub range: (f64, f64),
    /// The value a fresh scenario (or an empty control) takes.
    pub default: f64,
    /// The step of the page's input.
    pub step: f64,
    /// Why the range ends where it does, when that is not plain ("" otherwise).
    pub reason: &'static str,
}

impl Control {
    /// `v` with its unit, to the control's step: "40 mm/s".
    pub fn text(&self, v: f64) -> String {
        let decimals = (-self.step.log10()).ceil().max(0.0) as usize;
        format!("{v:.decimals$} {}", self.unit)
            .trim_end()
            .to_string()
    }

    /// True if `v` is a finite number within the range.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && v >= self.range.0 && v <= self.range.1
    }

    /// `v` moved into the range (the lower end for a non-number).
    pub fn clamp(&self, v: f64) -> f64 {
        if v.is_finite() {
            v.clamp(self.range.0, self.range.1)
        } else {
            self.range.0
        }
    }

    /// "between LO and HI UNIT (REASON)": what is allowed, for messages.
    pub fn allowed(&self) -> String {
        allowed(self.range, &self.unit_and_reason())
    }

    /// The unit, with the reason for the range after it.
    pub fn unit_and_reason(&self) -> String {
        if self.reason.is_empty() {
            self.unit.to_string()
        } else {
            format!("{} ({})", self.unit, self.reason)
        }
    }

    /// Checks `v`, with a message naming the control and what is allowed.
    pub fn check(&self, v: f64) -> Result<f64, String> {
        if self.contains(v) {
            Ok(v)
        } else {
            Err(format!("{} must be {}", self.label, self.allowed()))
        }
    }

    /// Parses and checks a number in text.
    pub fn parse(&self, text: &str) -> Result<f64, String> {
        let v: f64 = text
            .trim()
            .parse()
            .map_err(|_| format!("{} must be a number", self.label))?;
        self.check(v)
    }
}

/// "between LO and HI UNIT".
pub fn allowed((lo, hi): (f64, f64), unit: &str) -> String {
    if unit.is_empty() {
        format!("between {lo} and {hi}")
    } else {
        format!("between {lo} and {hi} {unit}")
    }
}

/// Why walking speed stops at 100 mm/s, for messages.
pub const SPEED_LIMIT_REASON: &str = "faster, the power stroke becomes hardly longer than the \
    return stroke, so that fewer than three legs would carry the body at times and the gait \
    breaks down";

/// Walking speed of the body. The default is a slow walk, in the wave gait of Fig. 3. The top
/// is where the model's gait stays normal and statically stable with the animal's step-to-step
/// variability (see [`SPEED_LIMIT_REASON`] and the tests in `tests/speed_and_gait.rs`,
/// `tests/stability.rs`); it is already a tripod there. The whole range walks: from 5 mm/s up
/// random and contralateral-equal starts come back to the default step pattern (at least 57
/// of 60 test starts at every 5 mm/s, `tests/arbitrary_start.rs`), and the default walk keeps
/// its support at every 10 mm/s to 90 mm/s (`tests/stability.rs`). 0 is standing.
pub const SPEED: Control = Control {
    field: "speed",
    key: "s",
    label: "speed",
    unit: "mm/s",
    range: (0.0, 100.0),
    default: 40.0,
    step: 1.0,
    reason: SPEED_LIMIT_REASON,
};

/// Why turning stops at the tightest curve offered, for messages.
pub const TURN_LIMIT_REASON: &str = "tighter, at the fastest walk ipsilateral neighbours come \
    to swing together at times";

/// Curvature of the body's path, 1/m: positive turns left (counter-clockwise seen from above),
/// negative right, 0 straight; 5, the tightest, is a circle of 200 mm radius (about three body
/// lengths). The body's origin keeps to the circle; the stance tarsi stand still in the world
/// while it turns over them, so they move on arcs about the turning centre in the body's frame
/// ([`crate::Simulation`], stage 1). The range ends where the whole speed range walks
/// normally (on seeds 1–6: at 6 1/m and 100 mm/s one run in six has ipsilateral neighbours
/// swinging together; below 100 mm/s every run walked normally up to 8 1/m: docs/model.md).
pub const TURN: Control = Control {
    field: "turn",
    key: "turn",
    label: "turn",
    unit: "1/m",
    range: (-5.0, 5.0),
    default: 0.0,
    step: 0.5,
    reason: TURN_LIMIT_REASON,
};

/// A curvature in words: "straight", "left, 4 1/m (a circle of 250 mm radius)".
pub fn turn_text(turn: f64) -> String {
    if turn == 0.0 || !turn.is_finite() {
        return "straight".to_string();
    }
    let side = if turn > 0.0 { "left" } else { "right" };
    let radius = 1000.0 / turn.abs();
    format!(
        "{side}, {} {} (radius {radius:.0} mm)",
        turn.abs(),
        TURN.unit
    )
}

/// The step of the steering keys, 1/m: the page's `a` and `d` turn by it.
pub const TURN_KEY_STEP: f64 = 1.0;

/// Simulated time of a recorded run (the page walks on past it).
pub const DURATION: Control = Control {
    field: "duration",
    key: "d",
    label: "duration",
    unit: "s",
    range: (0.0, 3600.0),
    default: 20.0,
    step: 1.0,
    reason: "",
};

/// The fixed time step.
pub const DT: Control = Control {
    field: "dt",
    key: "dt",
    label: "time step",
    unit: "s",
    range: (1e-4, 5e-3),
    default: 0.001,
    step: 1e-4,
    reason: "",
};

/// Step-to-step variability of the legs, in units of the stick insect's scatter (1 = the
/// walking animal's, 0 = the noise-free model; up to three times the animal's).
pub const VARIABILITY: Control = Control {
    field: "variability",
    key: "variability",
    label: "variability",
    unit: "",
    range: (0.0, 3.0),
    default: 1.0,
    step: 0.1,
    reason: "",
};

/// Seed of every random choice. The page offers seeds up to a billion.
pub const SEED: Control = Control {
    field: "seed",
    key: "seed",
    label: "seed",
    unit: "",
    range: (0.0, 1e9),
    default: 1.0,
    step: 1.0,
    reason: "",
};

/// Gain of a rule path, in step lengths (each path's default is in `Coordination::default`;
/// the tuned gains have two decimals).
pub const GAIN: Control = Control {
    field: "coordination.*.gain",
    key: "g",
    label: "gain",
    unit: "",
    range: (0.0, 2.0),
    default: 1.0,
    step: 0.01,
    reason: "",
};

/// When a hold starts.
pub const HOLD_START: Control = Control {
    field: "holds[].start",
    key: "h",
    label: "hold start",
    unit: "s",
    range: DURATION.range,
    default: 0.0,
    step: 0.1,
    reason: "",
};

/// How long a hold lasts (Fig. 4a holds R2 for 0.5 s).
pub const HOLD_DURATION: Control = Control {
    field: "holds[].duration",
    key: "h",
    label: "hold duration",
    unit: "s",
    range: (0.0, 60.0),
    default: 0.5,
    step: 0.1,
    reason: "",
};

/// Time of an intervention of the timeline.
pub const AT: Control = Control {
    field: "timeline[].t",
    key: "at",
    label: "intervention time",
    unit: "s",
    range: DURATION.range,
    default: 0.0,
    step: 0.1,
    reason: "",
};

/// Start of an obstacle or a hole, world x (the body starts at 0).
pub const TERRAIN_X0: Control = Control {
    field: "terrain.x0",
    key: "t",
    label: "terrain x0",
    unit: "mm",
    range: (-1e4, 1e4),
    default: 60.0,
    step: 5.0,
    reason: "",
};

/// Length of an obstacle or a hole.
pub const TERRAIN_LENGTH: Control = Control {
    field: "terrain.length",
    key: "t",
    label: "terrain length",
    unit: "mm",
    range: (0.5, 1e4),
    default: 20.0,
    step: 5.0,
    reason: "",
};

/// Height of an obstacle (the step generator reaches over up to this).
pub const OBSTACLE_HEIGHT: Control = Control {
    field: "terrain.height",
    key: "t",
    label: "obstacle height",
    unit: "mm",
    range: (0.0, terrain::MAX_STEP_HEIGHT),
    default: 4.0,
    step: 0.5,
    reason: "",
};

/// Why trenches end at 3 mm (`tests/footing.rs` walks every depth up to it, over every length
/// to 40 mm and every speed, with each foot on the surface and no foot faster than its
/// controller; at 4–8 mm 12 of 70 runs of 40 mm trenches failed).
pub const HOLE_DEPTH_REASON: &str = "deeper, a leg standing on the trench's floor reaches it with its height spring stretched past its rest length: it carries nothing, and the body, left on the legs outside, tips and sinks as they step";

/// Depth of a hole.
pub const HOLE_DEPTH: Control = Control {
    field: "terrain.depth",
    key: "t",
    label: "hole depth",
    unit: "mm",
    range: (0.0, terrain::MAX_HOLE_DEPTH),
    default: 3.0,
    step: 0.5,
    reason: HOLE_DEPTH_REASON,
};

/// Amplitude of rough ground.
pub const ROUGH_AMPLITUDE: Control = Control {
    field: "terrain.amplitude",
    key: "t",
    label: "rough amplitude",
    unit: "mm",
    range: (0.0, terrain::MAX_ROUGH_AMPLITUDE),
    default: 1.5,
    step: 0.5,
    reason: "",
};

/// Wavelength of rough ground.
pub const ROUGH_WAVELENGTH: Control = Control {
    field: "terrain.wavelength",
    key: "t",
    label: "rough wavelength",
    unit: "mm",
    range: (4.0, 200.0),
    default: 12.0,
    step: 1.0,
    reason: "",
};

/// Playback rate of the page: simulated seconds per real second. Not part of the scenario.
pub const RATE: Control = Control {
    field: "rate",
    key: "",
    label: "rate",
    unit: "×",
    range: (0.1, 4.0),
    default: 1.0,
    step: 0.1,
    reason: "",
};

/// Time between the samples of a trace the CLI writes or Python returns, s. Not a field of
/// the scenario: how a run is looked at, not what runs.
pub const SAMPLE_INTERVAL: Control = Control {
    field: "",
    key: "",
    label: "sample interval",
    unit: "s",
    range: (0.001, 1.0),
    default: 0.01,
    step: 0.001,
    reason: "",
};

/// A setting a user can switch on or off (a number is a [`Control`]). Its default is in the
/// scenario's own type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switch {
    /// The field of the scenario, by its path.
    pub field: &'static str,
    /// The key in links, in `--at` and on the CLI (`KEY=on`, `KEY=off`).
    pub key: &'static str,
    /// What the page and the CLI call it.
    pub label: &'static str,
    /// What it is, for the page's tooltip and the CLI's help.
    pub title: &'static str,
}

impl Switch {
    /// The word for a state: `on` or `off`.
    pub fn word(on: bool) -> &'static str {
        if on { "on" } else { "off" }
    }

    /// Reads `on` or `off` (also `true`/`false`, `1`/`0`), with a message naming the switch.
    pub fn parse(&self, text: &str) -> Result<bool, String> {
        match text.trim() {
            "on" | "true" | "1" => Ok(true),
            "off" | "false" | "0" => Ok(false),
            _ => Err(format!("{} ({}) must be on or off", self.key, self.label)),
        }
    }
}

/// The load condition of lift-off ([`crate::step_generator::LoadGate`], on by default): an
/// addition to the 1992 paper. Off, the legs are the paper's own.
pub const LOAD: Switch = Switch {
    field: "step.load_gate.enabled",
    key: "load",
    label: "load holds lift-off",
    title: "an addition to the 1992 paper: a leg lifts off only when the others carry the body \
        (Bässler 1977; Dean 1991)",
};

/// Every switch, for lists and tests.
pub const SWITCHES: [&Switch; 1] = [&LOAD];

/// Every control, for lists and tests.
pub const ALL: [&Control; 17] = [
    &SPEED,
    &TURN,
    &VARIABILITY,
    &DURATION,
    &DT,
    &SEED,
    &GAIN,
    &HOLD_START,
    &HOLD_DURATION,
    &AT,
    &TERRAIN_X0,
    &TERRAIN_LENGTH,
    &OBSTACLE_HEIGHT,
    &HOLE_DEPTH,
    &ROUGH_AMPLITUDE,
    &ROUGH_WAVELENGTH,
    &RATE,
];

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn every_default_is_in_its_range_and_bad_values_are_named() {
        for c in ALL {
            assert!(c.contains(c.default), "{}", c.label);
            assert!(c.range.0 < c.range.1 && c.step > 0.0, "{}", c.label);
        }
        assert_eq!(SPEED.parse("80"), Ok(80.0));
        assert_eq!(
            SPEED.parse("400").unwrap_err(),
            format!("speed must be between 0 and 100 mm/s ({SPEED_LIMIT_REASON})")
        );
        assert!(SPEED.parse("NaN").is_err());
        assert_eq!(SPEED.clamp(f64::NAN), 0.0);
        assert_eq!(HOLD_DURATION.clamp(99.0), 60.0);
    }

    #[test]
    fn a_switch_reads_on_and_off_and_names_itself_otherwise() {
        assert_eq!(LOAD.parse("off"), Ok(false));
        assert_eq!(LOAD.parse(" on"), Ok(true));
        assert_eq!(LOAD.parse("false"), Ok(false));
        assert_eq!(
            LOAD.parse("maybe").unwrap_err(),
            "load (load holds lift-off) must be on or off"
        );
        assert_eq!(Switch::word(false), "off");
        let keys: Vec<&str> = ALL.iter().map(|c| c.key).collect();
        for s in SWITCHES {
            assert!(!keys.contains(&s.key), "{} is a control's key", s.key);
        }
    }
}
