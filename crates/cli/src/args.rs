//! The scenario flags shared by the subcommands, their parsers, and one-line usage errors.

use std::path::PathBuf;

use carausius_sim::amputation::Lost;
use carausius_sim::controls;
use carausius_sim::{Hold, Intervention, Scenario, StartError, StartPosture, Terrain};

/// A one-line error about the command line or its input.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl UsageError {
    /// The first line of clap's message, without its own "error: " prefix.
    pub fn from_clap(e: &clap::Error) -> Self {
        let text = e.to_string();
        let line = text.lines().next().unwrap_or("invalid arguments");
        UsageError(line.trim_start_matches("error: ").to_string())
    }

    pub fn scenario(e: &StartError) -> Self {
        UsageError(format!("invalid scenario: {e}"))
    }
}

/// Flags that describe a scenario. Each overrides the scenario file.
#[derive(clap::Args, Debug, Default)]
pub struct ScenarioArgs {
    /// Start from this scenario (JSON; fields left out take their defaults).
    #[arg(long, value_name = "FILE.json", conflicts_with_all = ["url", "preset"])]
    pub scenario: Option<PathBuf>,
    /// Start from the scenario of a link (a whole link, or just its fragment `v2&…`), with its
    /// timeline.
    #[arg(long, value_name = "LINK", conflicts_with = "preset")]
    pub url: Option<String>,
    /// Which insect of a comparison's link (`v2&…&vs&v2&…`) to run: a or b.
    #[arg(long, value_name = "a|b", requires = "url", default_value = "a")]
    pub side: carausius_sim::link::Insect,
    /// Start from a preset, by its id (fig2, fig3a, …; an unknown id lists them all).
    #[arg(long, value_name = "ID", value_parser = preset)]
    pub preset: Option<Scenario>,
    #[arg(long, value_name = "MM_PER_S", value_parser = speed, allow_negative_numbers = true,
        help = format!("Walking speed, {}", controls::SPEED.allowed()))]
    pub speed: Option<f64>,
    #[arg(long, value_name = "PER_M", value_parser = turn, allow_negative_numbers = true,
        help = format!("Curvature of the body's path, positive turns left, negative right: {}", controls::TURN.allowed()))]
    pub turn: Option<f64>,
    #[arg(long, value_name = "S", value_parser = duration, allow_negative_numbers = true,
        help = format!("Simulated time, {}", controls::DURATION.allowed()))]
    pub duration: Option<f64>,
    /// Seed of the random start, of the legs' step-to-step variability and of rough ground.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Step-to-step variability of the legs: 1 the default, 0 the noise-free model of the paper.
    #[arg(long, value_name = "FACTOR", value_parser = variability, allow_negative_numbers = true)]
    pub variability: Option<f64>,
    /// Start posture: default, random or contralateral-equal.
    #[arg(long, value_name = "POSTURE", value_parser = start)]
    pub start: Option<StartPosture>,
    #[arg(long, value_name = "LEGS", value_parser = without,
        help = format!("Walk with legs lost: {}", Lost::ALLOWED))]
    pub without: Option<Lost>,
    /// Hold a leg: LEG:START_S:DURATION_S, e.g. R2:4.0:0.6 (repeatable).
    #[arg(long, value_name = "LEG:START_S:DURATION_S", value_parser = hold)]
    pub hold: Vec<Hold>,
    /// Terrain: flat, obstacle:X0:LENGTH:HEIGHT, hole:X0:LENGTH:DEPTH or rough:AMPLITUDE
    /// (mm; x world, ahead of the start).
    #[arg(long, value_name = "TERRAIN", value_parser = terrain)]
    pub terrain: Option<Terrain>,
    /// Coordination rules that stay on: a comma-separated subset of 1,2,3,4, or none.
    #[arg(long, value_name = "1,2,3,4|none", value_parser = rules)]
    pub rules: Option<RuleSet>,
    /// The load condition of lift-off ("load holds lift-off"): on (the default) or off, the
    /// paper's own legs. An addition to the 1992 paper: a leg lifts off only when the others
    /// carry the body (Bässler 1977; Dean 1991).
    #[arg(long, value_name = "on|off", value_parser = load)]
    pub load: Option<bool>,
    /// An intervention at a simulated time: T:KEY=VALUE with the link's keys, e.g. 10:s=80,
    /// 8:off=1,1c (these paths off from then), 9:on=1c, 6.4:h=R2:0.5 (hold R2 for 0.5 s),
    /// 5:g2=0.5, 7:load=off (repeatable; added to the timeline of a link).
    #[arg(long, value_name = "T:KEY=VALUE", value_parser = at, allow_negative_numbers = true)]
    pub at: Vec<Intervention>,
}

/// A set of rule numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleSet(pub Vec<u8>);

impl ScenarioArgs {
    /// The scenario file (or the default) with the flags applied, validated.
    pub fn build(&self) -> Result<Scenario, UsageError> {
        let mut s = match &self.scenario {
            None if self.url.is_some() => {
                let url = self.url.as_deref().unwrap_or_default();
                carausius_sim::link::open(url, self.side)
                    .map_err(|e| UsageError(format!("--url: {e}")))?
            }
            None if self.preset.is_some() => self.preset.clone().unwrap_or_default(),
            Some(path) => {
                let text = std::fs::read_to_string(path).map_err(|e| {
                    UsageError(format!("--scenario: cannot read {}: {e}", path.display()))
                })?;
                Scenario::from_json(&text).map_err(|e| {
                    UsageError(format!(
                        "--scenario: {} is not a scenario: {e}",
                        path.display()
                    ))
                })?
            }
            None => Scenario::default(),
        };
        if let Some(v) = self.turn {
            s.turn = v;
        }
        if let Some(v) = self.speed {
            s.speed = v;
        }
        if let Some(v) = self.duration {
            s.duration = v;
        }
        if let Some(v) = self.seed {
            s.seed = v;
        }
        if let Some(v) = self.variability {
            s.variability = v;
        }
        if let Some(v) = &self.start {
            s.start = v.clone();
        }
        if let Some(v) = self.without {
            s.without = v;
        }
        if !self.hold.is_empty() {
            s.holds = self.hold.clone();
        }
        if let Some(t) = &self.terrain {
            s.terrain = match t {
                Terrain::Rough {
                    amplitude,
                    wavelength,
                    ..
                } => Terrain::Rough {
                    amplitude: *amplitude,
                    wavelength: *wavelength,
                    seed: s.seed,
                },
                other => other.clone(),
            };
        }
        if let Some(RuleSet(rules)) = &self.rules {
            s.coordination.enable_only(rules);
        }
        if let Some(on) = self.load {
            s.step.load_gate.enabled = on;
        }
        s.timeline.extend(self.at.iter().copied());
        s.timeline.sort_by(|a, b| a.t.total_cmp(&b.t));
        s.validate()
            .map_err(|e| UsageError(format!("invalid scenario: {e}")))?;
        Ok(s)
    }
}

/// A number in text within the range of `control`.
fn within(s: &str, control: &controls::Control) -> Result<f64, String> {
    control.parse(s)
}

pub fn turn(s: &str) -> Result<f64, String> {
    within(s, &controls::TURN)
}

pub fn speed(s: &str) -> Result<f64, String> {
    within(s, &controls::SPEED)
}

pub fn variability(s: &str) -> Result<f64, String> {
    within(s, &controls::VARIABILITY)
}

pub fn duration(s: &str) -> Result<f64, String> {
    within(s, &controls::DURATION)
}

pub fn sample_interval(s: &str) -> Result<f64, String> {
    within(s, &controls::SAMPLE_INTERVAL)
}

pub fn non_negative_seconds(s: &str) -> Result<f64, String> {
    within(
        s,
        &controls::Control {
            label: "time",
            ..controls::DURATION
        },
    )
}

pub fn preset(s: &str) -> Result<Scenario, String> {
    carausius_sim::presets::scenario(s)
}

pub fn start(s: &str) -> Result<StartPosture, String> {
    s.parse()
}

pub fn without(s: &str) -> Result<Lost, String> {
    s.parse()
}

pub fn hold(s: &str) -> Result<Hold, String> {
    let h: Hold = s.parse()?;
    controls::HOLD_START.check(h.start)?;
    controls::HOLD_DURATION.check(h.duration)?;
    Ok(h)
}

/// An intervention (`T:KEY=VALUE`) whose values are in their ranges.
pub fn at(s: &str) -> Result<Intervention, String> {
    let e: Intervention = s.parse()?;
    let one = Scenario {
        timeline: vec![e],
        ..Scenario::default()
    };
    one.validate()
        .map_err(|e| format!("--at {s}: {}", e.to_string().replace("timeline[0].", "")))?;
    Ok(e)
}

/// A terrain in the text form of links (see `Terrain`'s `FromStr`), inside its ranges.
pub fn terrain(s: &str) -> Result<Terrain, String> {
    let t: Terrain = s.parse()?;
    carausius_sim::scenario::check_terrain(&t).map_err(|e| e.to_string())?;
    Ok(t)
}

/// `on` or `off`, read as the link reads its `load` key.
pub fn load(s: &str) -> Result<bool, String> {
    controls::LOAD.parse(s)
}

pub fn rules(s: &str) -> Result<RuleSet, String> {
    let s = s.trim();
    if s == "none" {
        return Ok(RuleSet(Vec::new()));
    }
    let mut out = Vec::new();
    for part in s.split(',') {
        match part.trim() {
            "1" => out.push(1),
            "2" => out.push(2),
            "3" => out.push(3),
            "4" => out.push(4),
            _ => return Err("rules must be a comma-separated subset of 1,2,3,4, or none".into()),
        }
    }
    Ok(RuleSet(out))
}

#[cfg(test)]
mod tests {
    use super::*;
    use carausius_sim::LegId;

    #[test]
    fn parsers_accept_good_and_name_bad_values() {
        assert_eq!(speed("40").unwrap(), 40.0);
        assert!(speed("400").unwrap_err().contains("between 0 and 100"));
        assert!(speed("NaN").is_err());
        assert_eq!(hold("R2:4.0:0.6").unwrap().leg, LegId::R2);
        assert!(hold("R7:1:1").is_err());
        assert!(matches!(
            terrain("obstacle:30:20:4").unwrap(),
            Terrain::Obstacle { height: 4.0, .. }
        ));
        assert!(terrain("obstacle:30:20:40").unwrap_err().contains("height"));
        assert_eq!(rules("1,3").unwrap(), RuleSet(vec![1, 3]));
        assert_eq!(rules("none").unwrap(), RuleSet(vec![]));
        assert!(rules("5").is_err());
        assert_eq!(at("10:s=80").unwrap().t, 10.0);
        assert!(at("10:s=800").unwrap_err().contains("between 0 and 100"));
        assert!(at("-1:s=80").unwrap_err().contains("t must be"));
        assert!(at("6.4:h=R2:0.5").is_ok());
        assert!(start("contra").is_ok() && start("sideways").is_err());
        assert_eq!(load("off"), Ok(false));
        assert!(load("no").unwrap_err().contains("on or off"));
        assert!(at("7:load=off").is_ok() && at("7:load=no").is_err());
    }
}
