//! The page's inputs: which element is which control of the registry
//! ([`carausius_sim::controls`]), the command each gives, the values they show, and the keys of
//! the page.

use carausius_sim::controls::{self, Control};
use carausius_sim::coordination::{PathId, PerPath};
use carausius_sim::{LegId, Scenario, StartPosture, Terrain};

use super::view::{PageView, Prop, Value};
use crate::compare::Side;
use crate::{Command, Session};

/// What an input gives.
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// A number field or slider (NaN when empty or not a number).
    Number(f64),
    Checked(bool),
    /// A menu's choice.
    Text(String),
}

impl Input {
    pub fn number(&self) -> f64 {
        match self {
            Input::Number(v) => *v,
            Input::Text(t) => t.parse().unwrap_or(f64::NAN),
            Input::Checked(_) => f64::NAN,
        }
    }

    pub fn text(&self) -> Option<&str> {
        match self {
            Input::Text(t) => Some(t),
            _ => None,
        }
    }
}

/// How the page reads an input, and on which event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// A slider: its number, as it moves.
    Slider,
    /// A number field: its number, when changed.
    Number,
    Checkbox,
    Menu,
}

/// The rule paths' inputs: (checkbox id, gain input id).
pub const RULE_INPUTS: PerPath<(&str, &str)> = [
    ("rule1", "gain-rule1"),
    ("rule1-contra", "gain-rule1-contra"),
    ("rule2", "gain-rule2"),
    ("rule2-contra", "gain-rule2-contra"),
    ("rule3", "gain-rule3"),
    ("rule3-contra", "gain-rule3-contra"),
    ("rule4", "gain-rule4"),
];

/// The numeric inputs and their controls: each takes its range and step from there.
pub const NUMBERS: [(&str, &Control); 7] = [
    ("speed", &controls::SPEED),
    ("turn", &controls::TURN),
    ("rate", &controls::RATE),
    ("seed", &controls::SEED),
    ("hold-duration", &controls::HOLD_DURATION),
    ("terrain-x0", &controls::TERRAIN_X0),
    ("terrain-length", &controls::TERRAIN_LENGTH),
];

/// Every input but the rules' (see [`RULE_INPUTS`]).
pub const INPUTS: [(&str, InputKind); 19] = [
    ("speed", InputKind::Slider),
    ("turn", InputKind::Slider),
    ("rate", InputKind::Number),
    ("seed", InputKind::Number),
    ("hold-duration", InputKind::Number),
    ("terrain-x0", InputKind::Number),
    ("terrain-length", InputKind::Number),
    ("terrain-size", InputKind::Number),
    ("load", InputKind::Checkbox),
    ("follow", InputKind::Checkbox),
    ("contacts", InputKind::Checkbox),
    ("trails", InputKind::Checkbox),
    ("start", InputKind::Menu),
    ("without", InputKind::Menu),
    ("terrain", InputKind::Menu),
    ("leg", InputKind::Menu),
    ("preset", InputKind::Menu),
    ("side", InputKind::Menu),
    ("lesson", InputKind::Menu),
];

/// What an input asks of the page.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    Walk(Command),
    HoldDuration(f64),
    Side(Side),
    OpenLesson(String),
}

/// What input `id` asks with `value`, given the insect the controls show, if anything.
pub fn action(s: &Session, id: &str, value: Input) -> Option<Action> {
    let walk = |c| Some(Action::Walk(c));
    let on = matches!(value, Input::Checked(true));
    let text = value.text().unwrap_or("").to_string();
    if let Some((path, gain)) = rule_input(id) {
        return walk(if gain {
            Command::SetGain {
                path,
                gain: value.number(),
            }
        } else {
            Command::SetRule { path, on }
        });
    }
    let number = value.number();
    match id {
        "speed" => walk(Command::SetSpeed { speed: number }),
        "turn" => walk(Command::SetTurn { turn: number }),
        "rate" => walk(Command::SetRate { rate: number }),
        "seed" => walk(Command::SetSeed {
            seed: match number {
                v if v.is_finite() => v.max(0.0) as u64,
                _ => controls::SEED.default as u64,
            },
        }),
        "hold-duration" => Some(Action::HoldDuration(number)),
        "terrain" | "terrain-x0" | "terrain-length" | "terrain-size" => {
            let terrain = terrain_with(&s.settings().terrain, id, &value, s.scenario().seed);
            walk(Command::SetTerrain { terrain })
        }
        "load" => walk(Command::SetLoad { on }),
        "follow" => walk(Command::SetFollow { follow: on }),
        "contacts" => walk(Command::ShowContacts { on }),
        "trails" => walk(Command::ShowFootprints { on }),
        "start" => walk(Command::SetStart {
            start: text.parse().unwrap_or_default(),
        }),
        "without" => walk(Command::SetWithout {
            without: text.parse().unwrap_or_default(),
        }),
        "leg" => walk(Command::SelectLeg {
            leg: LegId::parse(&text).unwrap_or(LegId::R1),
        }),
        "preset" => walk(Command::ApplyPreset { id: text }),
        "side" => Some(Action::Side(text.parse().unwrap_or_default())),
        "lesson" => Some(Action::OpenLesson(text)),
        _ => None,
    }
}

/// Every input set to `now`, the settings in force of `s` as the controls show them (the
/// insect the controls show), and the hold's duration.
pub fn show(s: &Session, now: &Scenario, hold_duration: f64, v: &mut PageView) {
    let number = |v: &mut PageView, id, x: f64| v.set(id, Prop::Value, Value::Number(x));
    let flag = |v: &mut PageView, id, on: bool| v.set(id, Prop::Checked, Value::Bool(on));
    let menu = |v: &mut PageView, id, t: String| v.set(id, Prop::Value, Value::Text(t));
    for (id, c) in NUMBERS {
        v.attr(id, "min", c.range.0.to_string());
        v.attr(id, "max", c.range.1.to_string());
        v.attr(id, "step", c.step.to_string());
    }
    // Height, depth or amplitude: one field for three controls of one step.
    v.attr(
        "terrain-size",
        "step",
        controls::OBSTACLE_HEIGHT.step.to_string(),
    );
    for path in PathId::ALL {
        let gain = RULE_INPUTS[path.index()].1;
        v.attr(gain, "min", controls::GAIN.range.0.to_string());
        v.attr(gain, "max", controls::GAIN.range.1.to_string());
        v.attr(gain, "step", controls::GAIN.step.to_string());
    }
    let speed = s.sim().speed();
    number(v, "speed", speed);
    v.text("speed-value", controls::SPEED.text(speed));
    let turn = now.turn;
    number(v, "turn", turn);
    v.text("turn-value", controls::turn_text(turn));
    for (path, p) in PathId::ALL.into_iter().zip(now.coordination.paths()) {
        let (on, gain) = RULE_INPUTS[path.index()];
        flag(v, on, p.enabled);
        number(v, gain, p.gain);
    }
    flag(v, "load", now.step.load_gate.enabled);
    v.text("load-name", controls::LOAD.label);
    v.attr("load-label", "title", controls::LOAD.title);
    v.attr("without", "title", carausius_sim::amputation::Lost::ALLOWED);
    menu(v, "start", start_shown(&now.start).to_string());
    menu(v, "without", now.without.to_string());
    number(v, "seed", now.seed as f64);
    let (kind, x0, length, size, name) = match now.terrain {
        Terrain::Flat => ("flat", None, None, None, "height / depth"),
        Terrain::Obstacle { x0, length, height } => {
            ("obstacle", Some(x0), Some(length), Some(height), "height")
        }
        Terrain::Hole { x0, length, depth } => {
            ("hole", Some(x0), Some(length), Some(depth), "depth")
        }
        Terrain::Rough { amplitude, .. } => ("rough", None, None, Some(amplitude), "amplitude"),
    };
    menu(v, "terrain", kind.into());
    v.text("terrain-size-name", name);
    // The fields this terrain has show its values; the others are disabled and hold the
    // defaults a switch to another terrain starts from.
    for (id, x, default) in [
        ("terrain-x0", x0, controls::TERRAIN_X0.default),
        ("terrain-length", length, controls::TERRAIN_LENGTH.default),
        ("terrain-size", size, controls::OBSTACLE_HEIGHT.default),
    ] {
        number(v, id, x.unwrap_or(default));
        v.set(id, Prop::Disabled, Value::Bool(x.is_none()));
    }
    let view = s.view();
    menu(v, "leg", view.leg.name().into());
    number(v, "rate", s.clock().rate);
    number(v, "hold-duration", hold_duration);
    flag(v, "follow", view.follow);
    flag(v, "contacts", view.contacts);
    flag(v, "trails", view.footprints);
}

/// The page's command for key `key` pressed on an element with tag `tag` (upper case, as the
/// document names it): none while typing into a field (but Escape), nor for Space and Enter on
/// a button or summary (they press it, as everywhere else); else the session's
/// ([`Session::key_command`]).
pub fn key_command(s: &Session, key: &str, tag: &str) -> Option<Command> {
    let typing = matches!(tag, "INPUT" | "SELECT" | "TEXTAREA") && key != "Escape";
    let pressing = matches!(tag, "BUTTON" | "SUMMARY") && matches!(key, " " | "Enter");
    if typing || pressing {
        return None;
    }
    s.key_command(key)
}

/// The terrain `now` with one of the page's terrain fields changed: `kind` (flat, obstacle,
/// hole, rough; fields it has keep their values, the others take their defaults), `x0`,
/// `length` or `size` (height, depth or amplitude). Out-of-range values are the session's to
/// clamp; rough ground takes the experiment's seed.
pub fn terrain_with(now: &Terrain, field: &str, value: &Input, seed: u64) -> Terrain {
    let (mut kind, mut x0, mut length, mut size) = match *now {
        Terrain::Flat => ("flat", None, None, None),
        Terrain::Obstacle { x0, length, height } => {
            ("obstacle", Some(x0), Some(length), Some(height))
        }
        Terrain::Hole { x0, length, depth } => ("hole", Some(x0), Some(length), Some(depth)),
        Terrain::Rough { amplitude, .. } => ("rough", None, None, Some(amplitude)),
    };
    let number = value.number();
    match field {
        "terrain" => kind = value.text().unwrap_or("flat"),
        "terrain-x0" => x0 = Some(number),
        "terrain-length" => length = Some(number),
        _ => size = Some(number),
    }
    let x0 = x0.unwrap_or(controls::TERRAIN_X0.default);
    let length = length.unwrap_or(controls::TERRAIN_LENGTH.default);
    let text = match kind {
        "obstacle" => format!(
            "obstacle:{x0}:{length}:{}",
            size.unwrap_or(controls::OBSTACLE_HEIGHT.default)
        ),
        "hole" => format!(
            "hole:{x0}:{length}:{}",
            size.unwrap_or(controls::HOLE_DEPTH.default)
        ),
        "rough" => format!(
            "rough:{}:{}:{seed}",
            size.unwrap_or(controls::ROUGH_AMPLITUDE.default),
            controls::ROUGH_WAVELENGTH.default
        ),
        _ => "flat".into(),
    };
    text.parse().unwrap_or(Terrain::Flat)
}

/// The start posture the controls show (an explicit one is the default's form).
pub fn start_shown(start: &StartPosture) -> StartPosture {
    match start {
        StartPosture::Explicit { .. } => StartPosture::Default,
        s => s.clone(),
    }
}

/// The rule path of a rule input id, and whether it is the gain's.
pub fn rule_input(id: &str) -> Option<(PathId, bool)> {
    PathId::ALL.into_iter().find_map(|p| {
        let (on, gain) = RULE_INPUTS[p.index()];
        (id == on)
            .then_some((p, false))
            .or((id == gain).then_some((p, true)))
    })
}
