//! The page's inputs: which element is which control of the registry
//! ([`carausius_sim::controls`]), the command each gives, the values they show, and the keys of
//! the page.

use carausius_sim::controls::{self, Control};
use carausius_sim::coordination::{PathId, PerPath};
use carausius_sim::presets::ViewHint;
use carausius_sim::{LegId, Terrain};

use super::{Page, PageCommand, Prop, Value, start_shown, terrain_with};
use crate::Command;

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

/// The page's buttons and the command of a click on each.
pub const BUTTONS: [(&str, PageCommand); 20] = [
    ("play", PageCommand::Walk(Command::TogglePlay)),
    ("embed-play", PageCommand::Walk(Command::TogglePlay)),
    ("step", PageCommand::Walk(Command::Step)),
    ("reset", PageCommand::Walk(Command::Reset)),
    ("sweep-run", PageCommand::Walk(Command::ToggleSweep)),
    ("go-on", PageCommand::Walk(Command::GoOn)),
    ("back-to-live", PageCommand::Walk(Command::Live)),
    (
        "view-orbit",
        PageCommand::Walk(Command::SetView {
            view: ViewHint::Orbit,
        }),
    ),
    (
        "view-side",
        PageCommand::Walk(Command::SetView {
            view: ViewHint::Side,
        }),
    ),
    (
        "view-top",
        PageCommand::Walk(Command::SetView {
            view: ViewHint::Top,
        }),
    ),
    ("hold", PageCommand::HoldChosen),
    ("warning-close", PageCommand::DismissWarnings),
    ("compare", PageCommand::ToggleCompare),
    ("lesson-back", PageCommand::LessonStep(-1)),
    ("lesson-next", PageCommand::LessonStep(1)),
    ("lesson-close", PageCommand::CloseLesson),
    ("why-close", PageCommand::CloseWhy),
    ("readout-close", PageCommand::CloseReadout),
    ("drawer", PageCommand::ToggleDrawer),
    ("copy-link", PageCommand::WriteLink),
];

/// The command input `id` gives with `value`, if it gives one.
pub(super) fn command(page: &mut Page, id: &str, value: Input) -> Option<PageCommand> {
    let walk = |c| Some(PageCommand::Walk(c));
    let on = matches!(value, Input::Checked(true));
    let text = value.text().unwrap_or("").to_string();
    if let Some((path, gain)) = super::rule_input(id) {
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
        "hold-duration" => {
            page.hold_duration = number;
            None
        }
        "terrain" | "terrain-x0" | "terrain-length" | "terrain-size" => {
            let s = page.controlled();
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
        "side" => {
            page.side = text.parse().unwrap_or_default();
            None
        }
        "lesson" => Some(PageCommand::OpenLesson(text)),
        _ => None,
    }
}

/// Every input set to the settings in force of the insect the controls show.
pub(super) fn show(page: &Page, v: &mut super::PageView) {
    let s = page.controlled();
    let now = s.settings();
    let number = |v: &mut super::PageView, id, x: f64| v.set(id, Prop::Value, Value::Number(x));
    let flag = |v: &mut super::PageView, id, on: bool| v.set(id, Prop::Checked, Value::Bool(on));
    let menu = |v: &mut super::PageView, id, t: String| v.set(id, Prop::Value, Value::Text(t));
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
    number(v, "hold-duration", page.hold_duration);
    flag(v, "follow", view.follow);
    flag(v, "contacts", view.contacts);
    flag(v, "trails", view.footprints);
}

/// The page's command for key `key` pressed on an element with tag `tag` (upper case, as the
/// document names it): none while typing into a field (but Escape), nor for Space and Enter on
/// a button or summary (they press it, as everywhere else); else the session's
/// ([`crate::Session::key_command`]).
pub fn key_command(page: &Page, key: &str, tag: &str) -> Option<PageCommand> {
    let typing = matches!(tag, "INPUT" | "SELECT" | "TEXTAREA") && key != "Escape";
    let pressing = matches!(tag, "BUTTON" | "SUMMARY") && matches!(key, " " | "Enter");
    if typing || pressing {
        return None;
    }
    page.a.key_command(key).map(PageCommand::Walk)
}
