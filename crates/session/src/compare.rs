//! Compare mode: two insects, A and B, each its own experiment, on one clock. They start
//! together at t = 0, play, pause, step and change rate together, so what differs between
//! their step patterns is what differs between their experiments.
//!
//! A comparison's link is A's link and B's joined by [`JOIN`]: `v2&…&vs&v2&off=1`. Either
//! side opens alone too ([`split`]), which is how the CLI runs one side of such a link.

use crate::{Command, Session};

pub use carausius_sim::link::{JOIN, split};

/// Which insect a command is for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Side {
    #[default]
    Both,
    A,
    B,
}

impl std::str::FromStr for Side {
    type Err = String;
    fn from_str(s: &str) -> Result<Side, String> {
        match s.to_ascii_lowercase().as_str() {
            "a" => Ok(Side::A),
            "b" => Ok(Side::B),
            "both" => Ok(Side::Both),
            other => Err(format!("no side {other:.10} (a, b or both)")),
        }
    }
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Side::Both => "both",
            Side::A => "a",
            Side::B => "b",
        })
    }
}

/// The link of a comparison.
pub fn link(a: &Session, b: &Session) -> String {
    format!("{}{JOIN}{}", a.link(), b.link())
}

/// The sessions of a link (as a fresh page opened from it): A, and B for a comparison.
pub fn open(link: &str) -> (Session, Option<Session>) {
    let (la, lb) = split(link);
    let mut a = Session::from_link(la);
    let b = lb.map(|lb| {
        let mut b = Session::from_link(lb);
        follow_clock(&a, &mut b);
        b.set_compared(true);
        b
    });
    a.set_compared(b.is_some());
    (a, b)
}

/// Starts comparing: A's experiment restarts from t = 0 and B starts as its copy, on A's clock.
pub fn begin(a: &mut Session) -> Session {
    let link = a.link();
    let preset = a.preset().map(|p| p.id);
    match preset {
        Some(id) => a.apply(Command::ApplyPreset { id: id.into() }),
        None => a.apply(Command::OpenLink { link: link.clone() }),
    }
    let mut b = Session::from_link(&link);
    follow_clock(a, &mut b);
    a.set_compared(true);
    b.set_compared(true);
    b
}

/// Sets B's clock (playing, rate) to A's.
pub fn follow_clock(a: &Session, b: &mut Session) {
    b.apply(Command::SetRate {
        rate: a.clock().rate,
    });
    b.apply(if a.clock().playing {
        Command::Play
    } else {
        Command::Pause
    });
}

/// True for the commands of the shared clock and of the whole page (they go to both insects,
/// whatever side is chosen).
fn shared(c: &Command) -> bool {
    c.watches()
        || matches!(
            c,
            Command::SetRate { .. }
                | Command::SelectLeg { .. }
                | Command::SetView { .. }
                | Command::SetFollow { .. }
                | Command::ShowContacts { .. }
                | Command::ShowFootprints { .. }
        )
}

/// Gives `command` to the insects of `side`. Commands of the clock go to both; a restart of
/// one side (reset, a new start or ground, a link, a preset) restarts the other with it, so
/// the two stay on one clock from t = 0.
pub fn apply(a: &mut Session, b: &mut Session, side: Side, command: Command) {
    if shared(&command) || side == Side::Both {
        a.apply(command.clone());
        b.apply(command);
        follow_clock(a, b);
        return;
    }
    let (target, other) = match side {
        Side::B => (b, a),
        _ => (a, b),
    };
    let restarts = target.restarts();
    target.apply(command);
    if target.restarts() != restarts {
        // The other insect restarts at t = 0 with its own experiment.
        let link = other.link();
        other.apply(Command::OpenLink { link });
    }
}

/// Advances both insects by `real_seconds` on one clock (A's, which B follows, also where A's
/// key moment slows or pauses it).
pub fn advance(a: &mut Session, b: &mut Session, real_seconds: f64) {
    a.advance(real_seconds);
    if a.clock() != b.clock() {
        follow_clock(a, b);
    }
    // B walks to A's time (which A's key moment may have cut short), then does its share of
    // background work.
    b.run_to(a.sim().t);
    b.advance(0.0);
}

/// What differs between the two experiments, in the link's words ("off=1,1c" on B), or
/// "the same experiment".
pub fn difference(a: &Session, b: &Session) -> String {
    let pa: Vec<String> = a.link().split('&').skip(1).map(String::from).collect();
    let pb: Vec<String> = b.link().split('&').skip(1).map(String::from).collect();
    let only = |x: &[String], y: &[String]| -> Vec<String> {
        x.iter().filter(|p| !y.contains(p)).cloned().collect()
    };
    let (oa, ob) = (only(&pa, &pb), only(&pb, &pa));
    let shared: Vec<String> = pa.iter().filter(|p| pb.contains(p)).cloned().collect();
    if oa.is_empty() && ob.is_empty() {
        return "the same experiment".into();
    }
    let words = |v: &[String]| v.iter().map(|p| in_words(p)).collect::<Vec<_>>().join(", ");
    let both = if shared.is_empty() {
        String::new()
    } else {
        format!("both: {} · ", words(&shared))
    };
    match (oa.is_empty(), ob.is_empty()) {
        (true, _) => format!("{both}B: {}", words(&ob)),
        (false, true) => format!("{both}A: {} · B: without these", words(&oa)),
        (false, false) => format!("{both}A: {} · B: {}", words(&oa), words(&ob)),
    }
}

/// One part of a link (`key=value`) in words: `off=1` "rule 1 off", `at=1.6:off=1` "rule 1 off
/// from 1.6 s", `s=20` "20 mm/s"; a part it does not know, as it is.
pub fn in_words(part: &str) -> String {
    let (key, value) = part.split_once('=').unwrap_or((part, ""));
    let paths = |v: &str| v.replace(',', ", ");
    match key {
        "s" => format!("{value} mm/s"),
        "d" => format!("{value} s long"),
        "seed" => format!("seed {value}"),
        "variability" => format!("step-to-step variability {value}"),
        "load" if value == "off" => "without load holds lift-off".into(),
        "load" => "with load holds lift-off".into(),
        "off" => format!("rule {} off", paths(value)),
        "on" => format!("rule {} on", paths(value)),
        "st" => format!("{} start", value.replace('-', " ")),
        "t" => format!("terrain {}", value.split(':').next().unwrap_or(value)),
        "h" => {
            let f: Vec<&str> = value.split(':').collect();
            match f[..] {
                [leg, start, duration] => format!("{leg} held at {start} s for {duration} s"),
                _ => format!("hold {value}"),
            }
        }
        "at" => match value.split_once(':') {
            Some((t, change)) => {
                let t = t
                    .parse::<f64>()
                    .map_or(t.to_string(), |t| format!("{t:.1}"));
                match change.split_once('=') {
                    Some(("h", hold)) => {
                        let (leg, d) = hold.split_once(':').unwrap_or((hold, "?"));
                        format!("{leg} held at {t} s for {d} s")
                    }
                    _ => format!("{} from {t} s", in_words(change)),
                }
            }
            None => part.to_string(),
        },
        k if k.starts_with('g') => format!("rule {} gain {value}", &k[1..]),
        _ => part.to_string(),
    }
}

#[cfg(test)]
mod words {
    use super::*;
    use crate::Command;
    use carausius_sim::coordination::PathId;

    /// The labels of a comparison say what differs in words, and what both share.
    #[test]
    fn a_comparison_is_labelled_in_words() {
        assert_eq!(in_words("off=1,1c"), "rule 1, 1c off");
        assert_eq!(in_words("at=1.649:off=1"), "rule 1 off from 1.6 s");
        assert_eq!(in_words("at=6.4:h=R2:0.5"), "R2 held at 6.4 s for 0.5 s");
        assert_eq!(in_words("g2=0.5"), "rule 2 gain 0.5");
        assert_eq!(in_words("load=off"), "without load holds lift-off");
        let (mut a, _) = open("v2&s=20&load=off");
        let mut b = begin(&mut a);
        a.fast_forward(1.649);
        b.fast_forward(1.649);
        b.apply(Command::SetRule {
            path: PathId::Rule1,
            on: false,
        });
        let text = difference(&a, &b);
        assert_eq!(
            text,
            "both: 20 mm/s, without load holds lift-off · B: rule 1 off from 1.6 s"
        );
        assert!(!text.contains('=') && !text.contains("defaults"));
    }
}
