//! Scenarios as links: the whole [`Scenario`] in a URL fragment, so that a link *is* the
//! experiment. Version 2 is `v2`, then `&key=value` for every field that differs from the
//! default, then one `at=T:KEY=VALUE` per intervention, in time order (plain units: mm, s,
//! mm/s). Version 1 links (no timeline) are read over [`v1_defaults`], the defaults of their
//! time. Decoding never fails: a bad value gives a warning naming the field and what was done
//! (default used, value clamped), and a valid scenario.
//!
//! | key | field | example |
//! | --- | --- | --- |
//! | `s`, `sp` | walking speed, mm/s; speed schedule, `T:V` points | `s=100`, `sp=10:80,20:20` |
//! | `turn` (by its path) | curvature of the path, 1/m, positive to the left ([`controls::TURN`]) | `turn=5`, `turn=-2.5` |
//! | `d`, `dt`, `seed` | duration and time step, s; seed | `d=60`, `seed=3` |
//! | `t` | terrain | `t=obstacle:60:20:4`, `t=hole:80:40:3`, `t=rough:2:12:5` |
//! | `st` | start posture | `st=random`, `st=contralateral-equal`, `st=x:30,2,-12,25,6,-20` |
//! | `without` | the legs removed ([`Lost`]) | `without=R2`, `without=L2+R2` |
//! | `h` | holds, `LEG:START:DURATION` | `h=R2:6.43:0.5,L1:9:1` |
//! | `off`, `on` | rule paths switched off (of those on by default), on (of those off) | `off=1,4`, `on=1c` |
//! | `g1` … `g4`, `g1c` … `g3c` | rule path gains | `g2=0.5` |
//! | `load` | the load condition of lift-off ([`controls::LOAD`]) | `load=off` |
//! | `at` | an intervention ([`Intervention`]) | `at=12.5:s=80`, `at=6.4:h=R2:0.5` |
//! | any other field, by its path | a number, `true`/`false`, a seed or a leg | `step.plans.0.aep=30` |
//!
//! The codec reads and writes the fields directly (`fields`), not through the scenario's JSON
//! form, which would put a second copy of the serde code into the page.

use crate::amputation::Lost;
use crate::controls::{self, Switch};
use crate::coordination::PathId;
use crate::geometry::LegId;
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
const SHORT: [&str; 10] = [
    "timeline",
    "speed",
    "speed_schedule",
    "duration",
    "dt",
    "seed",
    "terrain",
    "start",
    "without",
    "holds",
];

/// True for the fields the short keys cover.
fn has_short_key(path: &str) -> bool {
    let under = |path: &str, p: &str| {
        path.strip_prefix(p)
            .is_some_and(|rest| rest.is_empty() || rest.starts_with('.'))
    };
    SHORT.iter().any(|p| under(path, p))
        || controls::SWITCHES.iter().any(|s| path == s.field)
        || path
            .strip_prefix("coordination.")
            .is_some_and(|rule| PathId::ALL.iter().any(|p| under(rule, p.field())))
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

/// `s` with its `%XX` escapes decoded.
pub fn unescape(s: &str) -> String {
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
    if s.without != d.without {
        parts.push(format!("without={}", s.without));
    }
    if !s.holds.is_empty() {
        let hs: Vec<String> = s.holds.iter().map(Hold::to_string).collect();
        parts.push(format!("h={}", hs.join(",")));
    }
    let (mut off, mut on) = (Vec::new(), Vec::new());
    let defaults = d.coordination.paths();
    for ((path, p), q) in PathId::ALL.iter().zip(s.coordination.paths()).zip(defaults) {
        let key = path.key();
        if !p.enabled && q.enabled {
            off.push(key);
        }
        if p.enabled && !q.enabled {
            on.push(key);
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
    parts.extend(by_path(s, &d));
    // Interventions last, in time order; their text needs no escaping.
    for e in &s.timeline {
        parts.push(format!("at={e}"));
    }
    parts.join("&")
}

/// What joins A's link to B's in the link of a comparison of two insects:
/// `v2&…&vs&v2&off=1`.
pub const JOIN: &str = "&vs&";

/// A link split into A's part and, for a comparison, B's (each without the `#`).
pub fn split(link: &str) -> (&str, Option<&str>) {
    match fragment(link).split_once(JOIN) {
        Some((a, b)) => (a, Some(b)),
        None => (fragment(link), None),
    }
}

/// One insect of a comparison's link.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Insect {
    #[default]
    A,
    B,
}

impl std::str::FromStr for Insect {
    type Err = String;
    fn from_str(s: &str) -> Result<Insect, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "a" => Ok(Insect::A),
            "b" => Ok(Insect::B),
            other => Err(format!("side must be a or b, not {other:.10}")),
        }
    }
}

/// One insect's part of a link: A's or B's experiment (B of a single link is that link).
pub fn part(link: &str, insect: Insect) -> &str {
    match (split(link), insect) {
        ((_, Some(b)), Insect::B) => b,
        ((a, _), _) => a,
    }
}

/// The experiment of one insect of a link, refused where the link had to be mended to open
/// (the CLI's `--url`, Python's `run`): the decoder's warnings joined, each naming its field.
pub fn open(link: &str, insect: Insect) -> Result<Scenario, String> {
    let d = decode(part(link, insect));
    if d.warnings.is_empty() {
        Ok(d.scenario)
    } else {
        Err(d.warnings.join("; "))
    }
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
            "without" => match value.parse::<Lost>() {
                Ok(v) => s.without = v,
                Err(_) => warnings.push(bad(&format!("not legs to remove ({})", Lost::ALLOWED))),
            },
            "h" => match parse_holds(&value) {
                Some(v) => s.holds = v,
                None => warnings.push(bad("not a list of LEG:START:DURATION holds")),
            },
            "off" | "on" => {
                for k in value.split(',').filter(|k| !k.is_empty()) {
                    match PathId::parse(k) {
                        Some(p) => s.coordination.path_mut(p).enabled = key == "on",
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
            k if let Some(path) = k.strip_prefix('g').and_then(PathId::parse) => {
                match value.parse::<f64>() {
                    Ok(v) if v.is_finite() => s.coordination.path_mut(path).gain = v,
                    _ => warnings.push(bad("not a number")),
                }
            }
            _ => generic.push((key, value)),
        }
    }
    // Fields by path, after the short keys (so that a path has the last word), all in one walk
    // over the scenario's fields; each in the link's order where several name one field.
    let mut set: Vec<Option<Result<(), &str>>> = vec![None; generic.len()];
    if !generic.is_empty() {
        fields(&mut s, &mut |p, mut field| {
            for ((path, value), set) in generic.iter().zip(&mut set) {
                if path == p {
                    *set = Some(field.set(value));
                }
            }
        });
    }
    for ((path, value), set) in generic.iter().zip(set) {
        match set {
            None if has_short_key(path) => warnings.push(format!(
                "{path:.60}: not a field by path (its short key sets it); ignored"
            )),
            None => warnings.push(format!("{path:.60}: no such field; ignored")),
            Some(Err(what)) => warnings.push(format!(
                "{path:.60}={value:.40}: {what}; the default is used"
            )),
            Some(Ok(())) => {}
        }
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

/// A field that a link writes by its path, the path of the field in the scenario's JSON form
/// (`step.plans.0.aep`, `coordination.graph.ipsilateral.1.0`).
enum Field<'a> {
    Number(&'a mut f64),
    /// `true` or `false`.
    Flag(&'a mut bool),
    Whole(&'a mut u64),
    Leg(&'a mut LegId),
    /// A list of the neighbour graph, in its JSON form (`[["L1","R1"],["L2","R2"]]`): written
    /// whole when it has another length than the default's, else leg by leg.
    Pairs(&'a mut Vec<(LegId, LegId)>),
}

impl Field<'_> {
    /// The value as the link writes it.
    fn text(&self) -> String {
        match self {
            Field::Number(v) => num(**v),
            Field::Flag(v) => v.to_string(),
            Field::Whole(v) => v.to_string(),
            Field::Leg(l) => l.name().to_string(),
            Field::Pairs(list) => {
                let pairs: Vec<String> = list
                    .iter()
                    .map(|(a, b)| format!("[\"{a}\",\"{b}\"]"))
                    .collect();
                format!("[{}]", pairs.join(","))
            }
        }
    }

    /// Sets the value read from `text` (as exactly as the JSON form reads it), or says what
    /// it should have been.
    fn set(&mut self, text: &str) -> Result<(), &'static str> {
        match self {
            Field::Number(v) => {
                **v = text
                    .parse()
                    .ok()
                    .filter(|v: &f64| v.is_finite())
                    .ok_or("not a number")?;
            }
            Field::Flag(v) => **v = text.parse().map_err(|_| "not true or false")?,
            Field::Whole(v) => **v = text.parse().map_err(|_| "not a whole number")?,
            Field::Leg(l) => {
                **l = LegId::ALL
                    .into_iter()
                    .find(|l| l.name() == text)
                    .ok_or("not a leg (L1 … R3)")?;
            }
            Field::Pairs(list) => {
                **list = Some(text)
                    .filter(|t| t.starts_with('['))
                    .and_then(|t| serde_json::from_str(t).ok())
                    .ok_or("not a list of leg pairs ([[\"L1\",\"L2\"],…])")?;
            }
        }
        Ok(())
    }
}

/// Calls `f` with every field of `s` that a link can write by its path (those with a short
/// key too), in the order of the scenario's types. `tests::the_paths_are_those_of_the_json_form`
/// holds this list to the fields of the JSON form.
fn fields(s: &mut Scenario, visit: &mut dyn FnMut(&str, Field<'_>)) {
    // Each path is put together in one buffer, without an allocation per field (a decode
    // walks the fields once, an encode twice).
    let mut path = String::new();
    let mut f = |parts: &[&str], field: Field<'_>| {
        path.clear();
        parts.iter().for_each(|p| path.push_str(p));
        visit(&path, field);
    };
    const INDEX: [&str; 3] = ["0", "1", "2"];
    use Field::Number as N;
    for (name, v) in [
        ("speed", &mut s.speed),
        ("turn", &mut s.turn),
        ("duration", &mut s.duration),
        ("dt", &mut s.dt),
        ("variability", &mut s.variability),
    ] {
        f(&[name], N(v));
    }
    f(&["seed"], Field::Whole(&mut s.seed));
    let c = &mut s.coordination;
    for (path, p) in PathId::ALL.iter().zip(c.paths_mut()) {
        let name = path.field();
        f(
            &["coordination.", name, ".enabled"],
            Field::Flag(&mut p.enabled),
        );
        f(&["coordination.", name, ".gain"], N(&mut p.gain));
    }
    for (name, v) in [
        ("rule1_tail", &mut c.rule1_tail),
        ("rule2_delay", &mut c.rule2_delay),
        ("rule2_duration", &mut c.rule2_duration),
        ("rule2_contra_lag", &mut c.rule2_contra_lag),
        ("rule2_contra_from", &mut c.rule2_contra_from),
        ("rule3_onset_slow", &mut c.rule3_onset_slow),
        ("rule3_onset_fast", &mut c.rule3_onset_fast),
        ("rule3_contra_onset", &mut c.rule3_contra_onset),
        ("fast_speed", &mut c.fast_speed),
        ("min_stance", &mut c.min_stance),
    ] {
        f(&["coordination.", name], N(v));
    }
    let g = &mut c.graph;
    for (name, list) in [
        ("ipsilateral", &mut g.ipsilateral),
        ("contralateral", &mut g.contralateral),
    ] {
        f(&["coordination.graph.", name], Field::Pairs(list));
        for (i, (a, b)) in list.iter_mut().enumerate() {
            let i = i.to_string();
            f(&["coordination.graph.", name, ".", &i, ".0"], Field::Leg(a));
            f(&["coordination.graph.", name, ".", &i, ".1"], Field::Leg(b));
        }
    }
    let st = &mut s.step;
    for (i, p) in INDEX.iter().zip(&mut st.plans) {
        for (name, v) in [
            ("lateral", &mut p.lateral),
            ("aep", &mut p.aep),
            ("pep", &mut p.pep),
        ] {
            f(&["step.plans.", i, ".", name], N(v));
        }
    }
    for (name, v) in [
        ("swing_speed", &mut st.swing_speed),
        ("tau_x", &mut st.tau_x),
        ("tau_z", &mut st.tau_z),
        ("swing_height", &mut st.swing_height),
        ("pep_scatter", &mut st.pep_scatter),
        ("aep_scatter", &mut st.aep_scatter),
        ("leg_scatter", &mut st.leg_scatter),
        ("load_gate.margin", &mut st.load_gate.margin),
        ("load_gate.horizon", &mut st.load_gate.horizon),
    ] {
        f(&["step.", name], N(v));
    }
    f(
        &[controls::LOAD.field],
        Field::Flag(&mut st.load_gate.enabled),
    );
    let b = &mut s.body;
    for (name, v) in [
        ("rest_length", &mut b.rest_length),
        ("weight", &mut b.weight),
        ("centre_of_mass_x", &mut b.centre_of_mass_x),
        ("settling_time", &mut b.settling_time),
        ("tilt_regularisation", &mut b.tilt_regularisation),
        ("wait_margin", &mut b.wait_margin),
    ] {
        f(&["body.", name], N(v));
    }
    let g = &mut s.geometry;
    for (i, l) in INDEX.iter().zip(&mut g.legs) {
        for (name, v) in [
            ("insertion_x", &mut l.insertion_x),
            ("insertion_y", &mut l.insertion_y),
            ("coxa", &mut l.coxa),
            ("femur", &mut l.femur),
            ("tibia", &mut l.tibia),
            ("azimuth", &mut l.azimuth),
            ("tilt", &mut l.tilt),
            ("zero_offset", &mut l.zero_offset),
        ] {
            f(&["geometry.legs.", i, ".", name], N(v));
        }
    }
    for (i, l) in INDEX.iter().zip(&mut g.limits) {
        for (name, [lo, hi]) in [
            ("alpha", &mut l.alpha),
            ("beta", &mut l.beta),
            ("gamma", &mut l.gamma),
        ] {
            f(&["geometry.limits.", i, ".", name, ".0"], N(lo));
            f(&["geometry.limits.", i, ".", name, ".1"], N(hi));
        }
    }
    let m = &mut g.body;
    for (name, v) in [
        ("head", &mut m.head),
        ("prothorax", &mut m.prothorax),
        ("mesothorax", &mut m.mesothorax),
        ("metathorax", &mut m.metathorax),
        ("abdomen", &mut m.abdomen),
        ("radius", &mut m.radius),
    ] {
        f(&["geometry.body.", name], N(v));
    }
}

/// The fields of `s` by path: the text the link writes and, for a list, its length.
fn texts(s: &Scenario) -> Vec<(String, String, Option<usize>)> {
    let mut out = Vec::new();
    fields(&mut s.clone(), &mut |path, field| {
        let len = match &field {
            Field::Pairs(list) => Some(list.len()),
            _ => None,
        };
        out.push((path.to_string(), field.text(), len));
    });
    out
}

/// The `path=value` parts of the fields without a short key that differ from the default `d`:
/// a list whole if it has another length than the default's, else leg by leg.
fn by_path(s: &Scenario, d: &Scenario) -> Vec<String> {
    let defaults = texts(d);
    let mut parts = Vec::new();
    let mut whole: Vec<String> = Vec::new();
    for (path, text, len) in texts(s) {
        let default = defaults.iter().find(|(p, ..)| *p == path);
        let in_whole = whole.iter().any(|w| path.starts_with(&format!("{w}.")));
        if has_short_key(&path) || in_whole {
            continue;
        }
        match (default, len) {
            (Some((_, _, dlen)), Some(_)) if *dlen != len => {
                parts.push(format!("{path}={}", escape(&text)));
                whole.push(path);
            }
            (Some((_, dtext, None)), None) if *dtext != text => {
                parts.push(format!("{path}={}", escape(&text)));
            }
            _ => {}
        }
    }
    parts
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
    fn the_paths_are_those_of_the_json_form() {
        // The leaves of the scenario's JSON form, but for the fields only their short keys
        // write (whose parts are not fields by path).
        fn leaves(path: String, v: &serde_json::Value, out: &mut Vec<String>) {
            let at = |k: &dyn std::fmt::Display| match path.as_str() {
                "" => k.to_string(),
                p => format!("{p}.{k}"),
            };
            match v {
                serde_json::Value::Object(m) => m.iter().for_each(|(k, x)| leaves(at(k), x, out)),
                serde_json::Value::Array(a) => a
                    .iter()
                    .enumerate()
                    .for_each(|(i, x)| leaves(at(&i), x, out)),
                _ => out.push(path),
            }
        }
        let json = serde_json::to_value(Scenario::default()).unwrap();
        let mut want = Vec::new();
        leaves(String::new(), &json, &mut want);
        let whole = [
            "terrain",
            "start",
            "without",
            "holds",
            "speed_schedule",
            "timeline",
        ];
        want.retain(|p| {
            !whole
                .iter()
                .any(|w| p == w || p.starts_with(&format!("{w}.")))
        });
        let mut got = Vec::new();
        fields(&mut Scenario::default(), &mut |path, field| {
            // Each field is of its type in the JSON form, and its text reads back.
            let v = json
                .pointer(&format!("/{}", path.replace('.', "/")))
                .unwrap();
            let kind = match &field {
                Field::Number(_) => v.is_f64(),
                Field::Flag(_) => v.is_boolean(),
                Field::Whole(_) => v.is_u64(),
                Field::Leg(_) => v.is_string(),
                Field::Pairs(_) => v.is_array(),
            };
            assert!(kind, "{path}: {v}");
            if !matches!(field, Field::Pairs(_)) {
                got.push(path.to_string());
            }
        });
        want.sort();
        got.sort();
        assert_eq!(got, want);
    }

    #[test]
    fn a_list_of_the_graph_is_written_leg_by_leg_or_whole() {
        let mut s = Scenario::default();
        s.coordination.graph.ipsilateral[1].1 = crate::LegId::R3;
        assert_eq!(encode(&s), "v2&coordination.graph.ipsilateral.1.1=R3");
        s.coordination.graph.contralateral.pop();
        let link = encode(&s);
        assert_eq!(
            link,
            "v2&coordination.graph.ipsilateral.1.1=R3\
             &coordination.graph.contralateral=[[%22L1%22,%22R1%22],[%22L2%22,%22R2%22]]"
        );
        assert_eq!(
            decode(&link),
            Decoded {
                scenario: s,
                warnings: vec![]
            }
        );
        // Links as they were written through the JSON form: numbers with a point.
        let d = decode("v2&step.swing_speed=150.0&body.weight=0.0&seed=7&variability=0.5");
        assert!(d.warnings.is_empty(), "{:?}", d.warnings);
        assert_eq!(
            (d.scenario.step.swing_speed, d.scenario.body.weight),
            (150.0, 0.0)
        );
        assert_eq!((d.scenario.seed, d.scenario.variability), (7, 0.5));
        // Values of the wrong kind (the seed's short key first), and parts of the fields with
        // short keys.
        let d = decode(
            "v2&coordination.graph.ipsilateral=[[%22L1%22]]&coordination.graph.ipsilateral.0.1=l2\
             &step.swing_speed=true&step.load_gate.enabled=1&seed=2.5&terrain.x0=3&step.plans.3.aep=1",
        );
        assert_eq!(d.scenario, Scenario::default());
        assert_eq!(
            d.warnings,
            [
                "seed=2.5: not a whole number; the default is used",
                "coordination.graph.ipsilateral=[[\"L1\"]]: not a list of leg pairs ([[\"L1\",\"L2\"],…]); the default is used",
                "coordination.graph.ipsilateral.0.1=l2: not a leg (L1 … R3); the default is used",
                "step.swing_speed=true: not a number; the default is used",
                "step.load_gate.enabled=1: not true or false; the default is used",
                "terrain.x0: not a field by path (its short key sets it); ignored",
                "step.plans.3.aep: no such field; ignored",
            ]
        );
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
