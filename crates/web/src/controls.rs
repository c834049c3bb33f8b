//! The page's controls: which input is which control of the registry
//! ([`carausius_sim::controls`]), the command each input gives, and the inputs set from the
//! session's state.

use carausius_session::{Command, Session};
use carausius_sim::amputation::Lost;
use carausius_sim::controls::{self, Control};
use carausius_sim::{LegId, StartPosture, Terrain};
use web_sys::Document;

use crate::dom::*;

/// The rule paths' inputs, in the order of `coordination::PATHS`: (checkbox id, gain input id).
pub const RULES: [(&str, &str); 7] = [
    ("rule1", "gain-rule1"),
    ("rule1-contra", "gain-rule1-contra"),
    ("rule2", "gain-rule2"),
    ("rule2-contra", "gain-rule2-contra"),
    ("rule3", "gain-rule3"),
    ("rule3-contra", "gain-rule3-contra"),
    ("rule4", "gain-rule4"),
];

/// The checkbox of the load condition of lift-off ([`controls::LOAD`]), next to the rules'.
pub const LOAD: &str = "load";

/// The numeric inputs and their controls.
const NUMBERS: [(&str, &Control); 7] = [
    ("speed", &controls::SPEED),
    ("turn", &controls::TURN),
    ("rate", &controls::RATE),
    ("seed", &controls::SEED),
    ("hold-duration", &controls::HOLD_DURATION),
    ("terrain-x0", &controls::TERRAIN_X0),
    ("terrain-length", &controls::TERRAIN_LENGTH),
];

/// The inputs that restart the walk from the settings in force, at once (their fieldset says so).
pub const RESTARTING: [&str; 7] = [
    "start",
    "without",
    "seed",
    "terrain",
    "terrain-x0",
    "terrain-length",
    "terrain-size",
];

fn set_attributes(doc: &Document, id: &str, c: &Control, value: f64) {
    if let Some(i) = input(doc, id) {
        let _ = i.set_attribute("min", &c.range.0.to_string());
        let _ = i.set_attribute("max", &c.range.1.to_string());
        let _ = i.set_attribute("step", &c.step.to_string());
        i.set_value_as_number(value);
    }
}

/// Gives every numeric input its control's range, step and default.
pub fn init(doc: &Document) {
    for (id, c) in NUMBERS {
        set_attributes(doc, id, c, c.default);
    }
    let defaults = carausius_sim::coordination::Coordination::default();
    for ((_, gain), p) in RULES.iter().zip(defaults.paths()) {
        set_attributes(doc, gain, &controls::GAIN, p.gain);
    }
    // The legs that may be lost, from their one home.
    if let Some(select) = doc.get_element_by_id("without") {
        select.set_inner_html("");
        for lost in Lost::CHOICES {
            if let Ok(o) = doc.create_element("option") {
                let _ = o.set_attribute("value", &lost.to_string());
                o.set_text_content(Some(&lost.label()));
                let _ = select.append_child(&o);
            }
        }
        let _ = select.set_attribute("title", Lost::ALLOWED);
    }
    // The load switch's name and tooltip, from its one home.
    set_text(doc, "load-name", controls::LOAD.label);
    if let Some(label) = doc.get_element_by_id("load-label") {
        let _ = label.set_attribute("title", controls::LOAD.title);
    }
}

/// The number in input `id`; NaN when it is empty or not a number (the session says so and
/// uses the control's default).
fn value(doc: &Document, id: &str) -> f64 {
    number(doc, id).unwrap_or(f64::NAN)
}

/// The command input `id` gives now, if it gives one.
pub fn command(doc: &Document, session: &Session, id: &str) -> Option<Command> {
    if let Some(path) = RULES.iter().position(|(on, _)| *on == id) {
        return Some(Command::SetRule {
            path,
            on: checked(doc, id),
        });
    }
    if let Some(path) = RULES.iter().position(|(_, gain)| *gain == id) {
        return Some(Command::SetGain {
            path,
            gain: value(doc, id),
        });
    }
    Some(match id {
        LOAD => Command::SetLoad {
            on: checked(doc, id),
        },
        "speed" => Command::SetSpeed {
            speed: value(doc, id),
        },
        "turn" => Command::SetTurn {
            turn: value(doc, id),
        },
        "rate" => Command::SetRate {
            rate: value(doc, id),
        },
        "start" => Command::SetStart {
            start: select_value(doc, id).parse().unwrap_or_default(),
        },
        "without" => Command::SetWithout {
            without: select_value(doc, id).parse().unwrap_or_default(),
        },
        "seed" => Command::SetSeed {
            seed: match value(doc, id) {
                v if v.is_finite() => v.max(0.0) as u64,
                _ => controls::SEED.default as u64,
            },
        },
        "terrain" | "terrain-x0" | "terrain-length" | "terrain-size" => Command::SetTerrain {
            terrain: terrain(doc, session),
        },
        "leg" => Command::SelectLeg { leg: leg(doc) },
        "hold" => Command::Hold {
            leg: leg(doc),
            duration: value(doc, "hold-duration"),
        },
        "preset" => Command::ApplyPreset {
            id: select_value(doc, id),
        },
        "follow" => Command::SetFollow {
            follow: checked(doc, id),
        },
        "contacts" => Command::ShowContacts {
            on: checked(doc, id),
        },
        "trails" => Command::ShowFootprints {
            on: checked(doc, id),
        },
        _ => return None,
    })
}

/// The leg in the leg selector.
pub fn leg(doc: &Document) -> LegId {
    LegId::parse(&select_value(doc, "leg")).unwrap_or(LegId::R1)
}

/// The terrain the inputs describe, in the terrain's own text form (rough ground takes the
/// experiment's seed and the default wavelength). Out-of-range values are clamped by the session.
fn terrain(doc: &Document, session: &Session) -> Terrain {
    let (x0, length, size) = (
        value(doc, "terrain-x0"),
        value(doc, "terrain-length"),
        value(doc, "terrain-size"),
    );
    let text = match select_value(doc, "terrain").as_str() {
        "obstacle" => format!("obstacle:{x0}:{length}:{size}"),
        "hole" => format!("hole:{x0}:{length}:{size}"),
        "rough" => format!(
            "rough:{size}:{}:{}",
            controls::ROUGH_WAVELENGTH.default,
            session.scenario().seed
        ),
        _ => "flat".into(),
    };
    text.parse().unwrap_or(Terrain::Flat)
}

/// Sets every input to show the session's settings in force.
pub fn show(doc: &Document, session: &Session) {
    let now = session.settings();
    let speed = session.sim().speed();
    set_number(doc, "speed", speed);
    set_text(doc, "speed-value", &format!("{speed:.0} mm/s"));
    let turn = session.sim().settings().turn;
    set_number(doc, "turn", turn);
    set_text(doc, "turn-value", &controls::turn_text(turn));
    for ((on, gain), p) in RULES.iter().zip(now.coordination.paths()) {
        set_checked(doc, on, p.enabled);
        set_number(doc, gain, p.gain);
    }
    set_checked(doc, LOAD, now.step.load_gate.enabled);
    let start = match now.start {
        StartPosture::Explicit { .. } => StartPosture::Default,
        ref s => s.clone(),
    };
    set_select(doc, "start", &start.to_string());
    set_select(doc, "without", &now.without.to_string());
    set_number(doc, "seed", now.seed as f64);
    let (kind, x0, length, size) = match now.terrain {
        Terrain::Flat => ("flat", None, None, None),
        Terrain::Obstacle { x0, length, height } => {
            ("obstacle", Some(x0), Some(length), Some(height))
        }
        Terrain::Hole { x0, length, depth } => ("hole", Some(x0), Some(length), Some(depth)),
        Terrain::Rough { amplitude, .. } => ("rough", None, None, Some(amplitude)),
    };
    set_select(doc, "terrain", kind);
    // The fields this terrain has show its values; the others are disabled and hold the
    // defaults a switch to another terrain starts from, never a value of an earlier experiment.
    let name = match now.terrain {
        Terrain::Obstacle { .. } => "height",
        Terrain::Hole { .. } => "depth",
        Terrain::Rough { .. } => "amplitude",
        Terrain::Flat => "height / depth",
    };
    set_text(doc, "terrain-size-name", name);
    for (id, v, default) in [
        ("terrain-x0", x0, controls::TERRAIN_X0.default),
        ("terrain-length", length, controls::TERRAIN_LENGTH.default),
        ("terrain-size", size, controls::OBSTACLE_HEIGHT.default),
    ] {
        set_number(doc, id, v.unwrap_or(default));
        set_disabled(doc, id, v.is_none());
    }
    let view = session.view();
    set_select(doc, "leg", view.leg.name());
    set_number(doc, "rate", session.clock().rate);
    set_checked(doc, "follow", view.follow);
    set_checked(doc, "contacts", view.contacts);
    set_checked(doc, "trails", view.footprints);
}
