//! Scenarios as links: the whole [`Scenario`] in a URL fragment, so that a link *is* the
//! experiment (as in Falstad's circuit simulator).
//!
//! Format, version 2: `v2` followed by `&key=value` pairs for every field that differs from the
//! default, so a preset's link is short, then one `at=T:KEY=VALUE` per intervention of the
//! timeline, in time order. Values are in plain units (mm, s, mm/s):
//!
//! | key | field | example |
//! | --- | --- | --- |
//! | `s` | walking speed, mm/s | `s=100` |
//! | `sp` | speed schedule, `T:V` points | `sp=10:80,20:20` |
//! | `d`, `dt` | duration and time step, s | `d=60` |
//! | `seed` | seed | `seed=3` |
//! | `t` | terrain | `t=obstacle:60:20:4`, `t=hole:80:40:3`, `t=rough:2:12:5` |
//! | `st` | start posture | `st=random`, `st=contralateral-equal`, `st=x:30,2,-12,25,6,-20` |
//! | `h` | holds, `LEG:START:DURATION` | `h=R2:6.43:0.5,L1:9:1` |
//! | `off` | rule paths switched off (of those on by default) | `off=1,4` |
//! | `on` | rule paths switched on (of those off by default) | `on=1c` |
//! | `g1` … `g4`, `g1c` … `g3c` | rule path gains (step lengths) | `g2=0.5` |
//! | `load` | the load condition of lift-off ([`controls::LOAD`], on by default) | `load=off` |
//! | `at` | an intervention (see [`Intervention`]) | `at=12.5:s=80`, `at=20:off=4`, `at=21:on=1c`, `at=6.4:h=R2:0.5`, `at=8:load=off` |
//! | any other field, by its path | e.g. `step.swing_speed=150`, `step.plans.0.aep=30` |
//!
//! Version 1 (no timeline, `st=contra`) still opens: a v1 link meant the defaults of its time,
//! so it is read over [`v1_defaults`].
//!
//! Decoding never fails: an unknown version, garbage, a field out of range or of the wrong type
//! gives a warning naming the field and what was done (default used, value clamped), and a
//! valid scenario.

use serde::Deserialize;
use serde_json::Value;

use crate::controls::{self, Switch};
use crate::coordination::PATHS;
use crate::scenario::{Hold, Intervention, Scenario, SpeedPoint, StartPosture};
use crate::terrain::Terrain;

/// The current version of the link format.
pub const VERSION: u32 = 2;

/// The scenario a v1 link was written against: the defaults of that version, in which every
/// rule path was on (rule 1's contralateral path too) and the legs stepped without scatter.
pub fn v1_defaults() -> Scenario {
    let mut s = Scenario {
        variability: 0.0,
        ..Scenario::default()
    };
    for p in s.coordination.paths_mut() {
        p.enabled = true;
    }
    s
}

/// A decoded link: always a valid scenario, and what had to be done to get it.
#[derive(Clone, Debug, PartialEq)]
pub struct Decoded {
    pub scenario: Scenario,
    /// One line per problem, naming the field and what was done.
    pub warnings: Vec<String>,
}

/// Fields with their own short key, not written by path.
const SHORT: [&str; 9] = [
    "timeline",
    "speed",
    "speed_schedule",
    "duration",
    "dt",
    "seed",
    "terrain",
    "start",
    "holds",
];

/// True for the fields the short keys cover.
fn has_short_key(path: &str) -> bool {
    let under = |p: &str| path == p || path.starts_with(&format!("{p}."));
    SHORT.iter().any(|p| under(p))
        || controls::SWITCHES.iter().any(|s| path == s.field)
        || PATHS
            .iter()
            .any(|(_, p)| under(&format!("coordination.{p}")))
}

fn num(v: f64) -> String {
    format!("{v}")
}

/// Characters that must be escaped in a fragment value.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for b in s.bytes() {
        match b {
            b'A'..=b'Z'
            | b'a'..=b'z'
            | b'0'..=b'9'
            | b'-'
            | b'.'
            | b'_'
            | b'~'
            | b':'
            | b','
            | b'['
            | b']' => out.push(b as char),
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    out
}

fn unescape(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (bytes[i], hex) {
            (b'%', Some(b)) => {
                out.push(b);
                i += 3;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Flattens JSON into (path, leaf) pairs; arrays whose length differs from the default's are
/// kept whole.
fn flatten(prefix: &str, v: &Value, default: Option<&Value>, out: &mut Vec<(String, Value)>) {
    match (v, default) {
        (Value::Object(m), d) => {
            for (k, x) in m {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&p, x, d.and_then(|d| d.get(k)), out);
            }
        }
        (Value::Array(a), Some(Value::Array(d))) if a.len() == d.len() => {
            for (i, x) in a.iter().enumerate() {
                flatten(&format!("{prefix}.{i}"), x, d.get(i), out);
            }
        }
        _ => out.push((prefix.to_string(), v.clone())),
    }
}

fn leaves(v: &Value, default: &Value) -> Vec<(String, Value)> {
    let mut out = Vec::new();
    flatten("", v, Some(default), &mut out);
    out
}

/// The link of `s`: a fragment without the `#`.
pub fn encode(s: &Scenario) -> String {
    let d = Scenario::default();
    let mut parts = vec![format!("v{VERSION}")];
    if s.speed != d.speed {
        parts.push(format!("s={}", num(s.speed)));
    }
    if !s.speed_schedule.is_empty() {
        let pts: Vec<String> = s
            .speed_schedule
            .iter()
            .map(|p| format!("{}:{}", num(p.t), num(p.speed)))
            .collect();
        parts.push(format!("sp={}", pts.join(",")));
    }
    if s.duration != d.duration {
        parts.push(format!("d={}", num(s.duration)));
    }
    if s.dt != d.dt {
        parts.push(format!("dt={}", num(s.dt)));
    }
    if s.seed != d.seed {
        parts.push(format!("seed={}", s.seed));
    }
    if s.terrain != d.terrain {
        parts.push(format!("t={}", s.terrain));
    }
    if s.start != d.start {
        parts.push(format!("st={}", s.start));
    }
    if !s.holds.is_empty() {
        let hs: Vec<String> = s.holds.iter().map(Hold::to_string).collect();
        parts.push(format!("h={}", hs.join(",")));
    }
    let (mut off, mut on) = (Vec::new(), Vec::new());
    let defaults = d.coordination.paths();
    for (((key, _), p), q) in PATHS.iter().zip(s.coordination.paths()).zip(defaults) {
        if !p.enabled && q.enabled {
            off.push(*key);
        }
        if p.enabled && !q.enabled {
            on.push(*key);
        }
        if p.gain != q.gain {
            parts.push(format!("g{key}={}", num(p.gain)));
        }
    }
    if !off.is_empty() {
        parts.push(format!("off={}", off.join(",")));
    }
    if !on.is_empty() {
        parts.push(format!("on={}", on.join(",")));
    }
    let load = s.step.load_gate.enabled;
    if load != d.step.load_gate.enabled {
        parts.push(format!("{}={}", controls::LOAD.key, Switch::word(load)));
    }
    let (sv, dv) = (
        serde_json::to_value(s).expect("scenarios serialise"),
        serde_json::to_value(&d).expect("scenarios serialise"),
    );
    let defaults: std::collections::BTreeMap<String, Value> =
        leaves(&dv, &dv).into_iter().collect();
    for (path, v) in leaves(&sv, &dv) {
        if has_short_key(&path) {
            continue;
        }
        if defaults.get(&path) != Some(&v) {
            let text = match &v {
                Value::String(x) => x.clone(),
                other => other.to_string(),
            };
            parts.push(format!("{path}={}", escape(&text)));
        }
    }
    // Interventions last, in time order; their text needs no escaping.
    for e in &s.timeline {
        parts.push(format!("at={e}"));
    }
    parts.join("&")
}

/// The fragment of a link: after the `#` if there is one, else the whole text.
fn fragment(link: &str) -> &str {
    let link = link.trim();
    link.split_once('#').map_or(link, |(_, f)| f)
}

/// Decodes a link (a whole URL or just its fragment). Never fails; see [`Decoded`].
pub fn decode(link: &str) -> Decoded {
    let mut warnings = Vec::new();
    let frag = fragment(link);
    let mut pairs = frag.split('&').filter(|p| !p.is_empty());
    let version = pairs.next().unwrap_or("");
    let mut s = match version
        .strip_prefix('v')
        .and_then(|v| v.parse::<u32>().ok())
    {
        Some(VERSION) => Scenario::default(),
        Some(1) => v1_defaults(),
        Some(v) => {
            warnings.push(format!(
                "link version v{v} is not known (this version reads v1 and v{VERSION}): opened the default walk"
            ));
            return Decoded {
                scenario: Scenario::default(),
                warnings,
            };
        }
        None => {
            if !frag.trim().is_empty() {
                warnings.push(format!(
                    "the link has no version marker (expected it to start with v{VERSION}): opened the default walk"
                ));
            }
            return Decoded {
                scenario: Scenario::default(),
                warnings,
            };
        }
    };
    let mut generic: Vec<(String, String)> = Vec::new();
    for pair in pairs {
        let (key, raw) = pair.split_once('=').unwrap_or((pair, ""));
        let key = unescape(key);
        let value = unescape(raw);
        let bad = |what: &str| format!("{key}={value:.40}: {what}; the default is used");
        match key.as_str() {
            "s" => match value.parse::<f64>() {
                Ok(v) if v.is_finite() => s.speed = v,
                _ => warnings.push(bad("not a number")),
            },
            "d" => match value.parse::<f64>() {
                Ok(v) if v.is_finite() => s.duration = v,
                _ => warnings.push(bad("not a number")),
            },
            "dt" => match value.parse::<f64>() {
                Ok(v) if v.is_finite() => s.dt = v,
                _ => warnings.push(bad("not a number")),
            },
            "seed" => match value.parse::<u64>() {
                Ok(v) => s.seed = v,
                _ => warnings.push(bad("not a whole number")),
            },
            "sp" => match parse_schedule(&value) {
                Some(v) => s.speed_schedule = v,
                None => warnings.push(bad("not a list of T:SPEED points")),
            },
            "t" => match value.parse::<Terrain>() {
                Ok(t) => s.terrain = t,
                Err(_) => warnings.push(bad(
                    "not a terrain (flat, obstacle:X0:L:H, hole:X0:L:D, rough:A:W:SEED)",
                )),
            },
            "st" => match value.parse::<StartPosture>() {
                Ok(v) => s.start = v,
                Err(_) => warnings.push(bad(
                    "not a start posture (default, random, contralateral-equal, x:…)",
                )),
            },
            "h" => match parse_holds(&value) {
                Some(v) => s.holds = v,
                None => warnings.push(bad("not a list of LEG:START:DURATION holds")),
            },
            "off" | "on" => {
                for k in value.split(',').filter(|k| !k.is_empty()) {
                    match s.coordination.path_mut(k) {
                        Some(p) => p.enabled = key == "on",
                        None => warnings
                            .push(format!("{key}={value:.40}: no rule path {k:.8}; ignored")),
                    }
                }
            }
            k if k == controls::LOAD.key => match controls::LOAD.parse(&value) {
                Ok(on) => s.step.load_gate.enabled = on,
                Err(_) => warnings.push(bad("not on or off")),
            },
            "at" => match value.parse::<Intervention>() {
                Ok(e) => s.timeline.push(e),
                Err(why) => warnings.push(format!("at={value:.40}: {why}; ignored")),
            },
            k if k.starts_with('g') && PATHS.iter().any(|(p, _)| *p == &k[1..]) => {
                match (value.parse::<f64>(), s.coordination.path_mut(&k[1..])) {
                    (Ok(v), Some(p)) if v.is_finite() => p.gain = v,
                    _ => warnings.push(bad("not a number")),
                }
            }
            _ => generic.push((key, value)),
        }
    }
    // Fields by path: set each in the scenario's JSON, keeping only those that fit its type.
    if !generic.is_empty() {
        let mut json = serde_json::to_value(&s).expect("scenarios serialise");
        for (path, value) in generic {
            let parsed = leaf_value(&value);
            let old = match slot(&mut json, &path) {
                Err(why) => {
                    warnings.push(format!("{path:.60}: {why}; ignored"));
                    continue;
                }
                Ok(at) => std::mem::replace(at, parsed),
            };
            if let Err(e) = Scenario::deserialize(&json) {
                warnings.push(format!(
                    "{path:.60}={value:.40}: wrong type ({e}); the default is used"
                ));
                if let Ok(at) = slot(&mut json, &path) {
                    *at = old;
                }
            }
        }
        s = Scenario::deserialize(&json).unwrap_or_default();
    }
    crate::order::sort_by(&mut s.timeline, |a, b| a.t.total_cmp(&b.t));
    warnings.extend(s.clamp());
    if let Err(e) = s.validate() {
        warnings.push(format!("{e}: opened the default walk"));
        s = Scenario::default();
    }
    Decoded {
        scenario: s,
        warnings,
    }
}

/// A value written by path: a number (parsed exactly), true or false, a JSON list or object,
/// or else a string.
fn leaf_value(text: &str) -> Value {
    if let Some(n) = text
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .and_then(serde_json::Number::from_f64)
    {
        // Whole numbers stay integers, so that integer fields (seeds) read them.
        return match text.parse::<u64>() {
            Ok(u) => Value::from(u),
            Err(_) => Value::Number(n),
        };
    }
    match text {
        "true" => Value::Bool(true),
        "false" => Value::Bool(false),
        _ if text.starts_with('[') || text.starts_with('{') => {
            serde_json::from_str(text).unwrap_or_else(|_| Value::String(text.to_string()))
        }
        _ => Value::String(text.to_string()),
    }
}

fn numbers(text: &str, sep: char) -> Option<Vec<f64>> {
    text.split(sep)
        .map(|x| x.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect()
}

fn parse_schedule(v: &str) -> Option<Vec<SpeedPoint>> {
    v.split(',')
        .filter(|p| !p.is_empty())
        .map(|p| match numbers(p, ':')?.as_slice() {
            [t, speed] => Some(SpeedPoint {
                t: *t,
                speed: *speed,
            }),
            _ => None,
        })
        .collect()
}

fn parse_holds(v: &str) -> Option<Vec<Hold>> {
    v.split(',')
        .filter(|p| !p.is_empty())
        .map(|p| p.parse().ok())
        .collect()
}

/// The leaf at a dotted path that exists in `json`.
fn slot<'a>(json: &'a mut Value, path: &str) -> Result<&'a mut Value, String> {
    let mut at = json;
    for part in path.split('.') {
        at = match at {
            Value::Object(m) => m
                .get_mut(part)
                .ok_or_else(|| format!("no field {part:.30}"))?,
            Value::Array(a) => {
                let i: usize = part
                    .parse()
                    .map_err(|_| format!("{part:.30} is not an index"))?;
                let len = a.len();
                a.get_mut(i)
                    .ok_or_else(|| format!("index {i} beyond {len}"))?
            }
            _ => return Err(format!("no field {part:.30}")),
        };
    }
    Ok(at)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::PRESETS;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_default_walk_is_just_the_version() {
        assert_eq!(encode(&Scenario::default()), "v2");
        assert_eq!(
            decode("v2"),
            Decoded {
                scenario: Scenario::default(),
                warnings: vec![]
            }
        );
        assert_eq!(decode("v1").scenario, v1_defaults());
        assert_eq!(
            decode(""),
            Decoded {
                scenario: Scenario::default(),
                warnings: vec![]
            }
        );
    }

    #[test]
    fn preset_links_are_short_and_decode_to_the_preset() {
        for p in PRESETS {
            let s = (p.scenario)();
            let link = encode(&s);
            assert!(link.len() < 120, "{}: {link}", p.id);
            let d = decode(&format!("https://example.org/carausius/#{link}"));
            assert!(d.warnings.is_empty(), "{}: {:?}", p.id, d.warnings);
            assert_eq!(d.scenario, s, "{}", p.id);
        }
    }

    #[test]
    fn every_field_has_a_way_into_the_link() {
        let mut s = Scenario::default();
        s.step.swing_speed = 150.0;
        s.step.plans[1].aep = 10.0;
        s.coordination.rule2_delay = 0.01;
        s.coordination.graph.contralateral.pop();
        s.geometry.legs[2].femur = 14.0;
        s.body.weight = 3.5;
        s.speed_schedule = vec![SpeedPoint {
            t: 5.0,
            speed: 90.0,
        }];
        s.start = StartPosture::Explicit {
            x: [30.0, 2.0, -22.0, 25.0, 6.0, -30.0],
        };
        s.coordination.rule1_contra.enabled = true;
        s.coordination.rule4.enabled = false;
        s.variability = 0.5;
        let link = encode(&s);
        let d = decode(&link);
        assert!(d.warnings.is_empty(), "{link}: {:?}", d.warnings);
        assert_eq!(d.scenario, s, "{link}");
    }

    #[test]
    fn the_load_condition_has_its_own_key_written_only_when_off() {
        let mut s = Scenario::default();
        s.step.load_gate.enabled = false;
        s.coordination.rule1.enabled = false;
        s.timeline.push(Intervention {
            t: 8.0,
            change: crate::Change::Load { on: true },
        });
        let link = encode(&s);
        assert_eq!(link, "v2&off=1&load=off&at=8:load=on");
        let d = decode(&link);
        assert!(d.warnings.is_empty(), "{:?}", d.warnings);
        assert_eq!(d.scenario, s);
        // The default (on) is not written; `load=on` and the field's path still read.
        assert_eq!(decode("v2&load=on").scenario, Scenario::default());
        assert_eq!(
            decode("v2&step.load_gate.enabled=false")
                .scenario
                .step
                .load_gate,
            s.step.load_gate
        );
        // A bad value: a warning naming the key, and the default kept.
        let d = decode("v2&load=maybe&s=30");
        assert!(d.scenario.step.load_gate.enabled);
        assert_eq!(d.scenario.speed, 30.0);
        assert_eq!(
            d.warnings,
            vec!["load=maybe: not on or off; the default is used".to_string()]
        );
        let d = decode("v2&at=3:load=1x");
        assert!(d.scenario.timeline.is_empty());
        assert!(d.warnings[0].contains("load"), "{:?}", d.warnings);
    }

    #[test]
    fn bad_input_warns_names_the_field_and_still_gives_a_valid_walk() {
        let d = decode("v9&s=10");
        assert_eq!(d.scenario, Scenario::default());
        assert!(d.warnings[0].contains("v9"));
        let d = decode("garbage%%%&&&==");
        assert_eq!(d.scenario, Scenario::default());
        assert_eq!(d.warnings.len(), 1);
        let d = decode(
            "v1&s=900&t=obstacle:60:20:40&h=R9:1:1&g2=abc&step.swing_speed=fast&nonsense.field=3&seed=-1",
        );
        assert!(d.scenario.validate().is_ok());
        assert_eq!(d.scenario.speed, crate::scenario::SPEED_RANGE.1);
        let all = d.warnings.join("\n");
        for field in [
            "speed",
            "terrain.height",
            "h=R9",
            "g2=abc",
            "step.swing_speed",
            "nonsense.field",
            "seed=-1",
        ] {
            assert!(all.contains(field), "{field} in {all}");
        }
        assert!(all.contains("clamped"));
    }
}
