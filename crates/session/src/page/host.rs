//! The embed driven by the page it is embedded in (its host), with `postMessage`: versioned
//! JSON messages in, the embed's time, gait and steps out. Messages come from the embed's own
//! origin, or from the one origin its link allows (`?embed&host=https://example.org`); any
//! other is ignored. `docs/host.md` lists the messages; `docs/host-example.html` is a host.

use carausius_sim::coordination::PathId;
use carausius_sim::{EventKind, LegId};
use serde::Deserialize;
use serde_json::{Value, json};

use super::PageCommand;
use crate::{Command, Session};

/// The version of the messages, in the `carausius` field of each.
pub const VERSION: u64 = 1;
/// Real time between two reports of the embed's time, s.
pub const TIME_EVERY: f64 = 0.5;

/// A message from the host.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum Message {
    Play {
        carausius: u64,
    },
    Pause {
        carausius: u64,
    },
    /// Walking speed from now on, mm/s.
    Speed {
        carausius: u64,
        value: f64,
    },
    /// A rule path (its key: `1`, `1c`, … `4`) on or off from now on.
    Rule {
        carausius: u64,
        path: String,
        on: bool,
    },
    /// Holds a leg for `duration` s.
    Hold {
        carausius: u64,
        leg: String,
        duration: f64,
    },
    /// Shows simulated time `t`: walks on to it, or shows it from the history kept.
    Seek {
        carausius: u64,
        t: f64,
    },
    /// Opens an experiment (a link or its fragment).
    Load {
        carausius: u64,
        link: String,
    },
    /// Reports each lift-off and touchdown (`steps: true`) from now on, or stops.
    Subscribe {
        carausius: u64,
        steps: bool,
    },
}

impl Message {
    fn version(&self) -> u64 {
        match *self {
            Message::Play { carausius }
            | Message::Pause { carausius }
            | Message::Speed { carausius, .. }
            | Message::Rule { carausius, .. }
            | Message::Hold { carausius, .. }
            | Message::Seek { carausius, .. }
            | Message::Load { carausius, .. }
            | Message::Subscribe { carausius, .. } => carausius,
        }
    }
}

/// What the embed knows of its host.
#[derive(Clone, Debug, Default)]
pub struct Host {
    /// The other origin allowed to drive the embed, from its link.
    allowed: Option<String>,
    steps: bool,
    /// Messages to send, as JSON text.
    outbox: Vec<String>,
    since_time: f64,
    gait: Option<String>,
    reported_to: f64,
}

impl Host {
    /// The host of an embed opened with these query keys (`host=ORIGIN` allows that origin).
    pub fn new(keys: &[String]) -> Host {
        let allowed = keys
            .iter()
            .find_map(|k| k.strip_prefix("host="))
            .map(percent_decoded)
            .filter(|o| o.starts_with("http://") || o.starts_with("https://"));
        Host {
            allowed,
            since_time: TIME_EVERY,
            ..Host::default()
        }
    }

    /// The origin the embed sends to: the allowed host's, or its own (`own`).
    pub fn target<'a>(&'a self, own: &'a str) -> &'a str {
        self.allowed.as_deref().unwrap_or(own)
    }

    /// Whether a message from `origin` is the host's: the embed's own origin `own`, or the one
    /// its link allows.
    pub fn accepts(&self, origin: &str, own: &str) -> bool {
        origin == own || self.allowed.as_deref() == Some(origin)
    }

    /// The command of message `data` (JSON), or an error sent back to the host.
    pub fn read(&mut self, data: &str) -> Option<PageCommand> {
        let m: Message = match serde_json::from_str(data) {
            Ok(m) => m,
            Err(e) => {
                self.error(format!("not a message of this embed: {e}"));
                return None;
            }
        };
        if m.version() != VERSION {
            self.error(format!(
                "version {} of the messages is not known (this embed speaks {VERSION})",
                m.version()
            ));
            return None;
        }
        let walk = |c| Some(PageCommand::Walk(c));
        match m {
            Message::Play { .. } => walk(Command::Play),
            Message::Pause { .. } => walk(Command::Pause),
            Message::Speed { value, .. } => walk(Command::SetSpeed { speed: value }),
            Message::Rule { path, on, .. } => match PathId::parse(&path) {
                Some(path) => walk(Command::SetRule { path, on }),
                None => {
                    self.error(format!(
                        "no rule path {path:.8} (one of {})",
                        PathId::keys_text()
                    ));
                    None
                }
            },
            Message::Hold { leg, duration, .. } => match LegId::parse(&leg) {
                Some(leg) => walk(Command::Hold { leg, duration }),
                None => {
                    self.error(format!("no leg {leg:.8} (L1 … R3)"));
                    None
                }
            },
            Message::Seek { t, .. } => Some(PageCommand::Seek(t)),
            Message::Load { link, .. } => Some(PageCommand::OpenLink(link)),
            Message::Subscribe { steps, .. } => {
                self.steps = steps;
                None
            }
        }
    }

    fn error(&mut self, message: String) {
        self.send(json!({"type": "error", "message": message}));
    }

    fn send(&mut self, mut m: Value) {
        m["carausius"] = json!(VERSION);
        self.outbox.push(m.to_string());
    }

    /// After a frame `real` s long: the time every [`TIME_EVERY`], the gait's name when it
    /// changes, and (subscribed) each lift-off and touchdown since the last frame.
    pub fn frame(&mut self, s: &Session, real: f64) {
        let t = s.shown_time();
        self.since_time += real.max(0.0);
        if self.since_time >= TIME_EVERY {
            self.since_time = 0.0;
            self.send(json!({"type": "time", "t": t, "playing": s.clock().playing}));
        }
        let gait = s.metrics().map(|m| m.gait.clone());
        if gait.is_some() && gait != self.gait {
            self.send(json!({"type": "gait", "gait": gait, "t": t}));
            self.gait = gait;
        }
        if self.steps && t > self.reported_to {
            let events: Vec<Value> = s
                .history()
                .events_since(self.reported_to)
                .iter()
                .take_while(|e| e.t < t)
                .filter_map(|e| {
                    let kind = match e.kind {
                        EventKind::LiftOff => "lift_off",
                        EventKind::TouchDown => "touch_down",
                        _ => return None,
                    };
                    Some(json!({"type": "step", "event": kind, "leg": e.leg.name(), "t": e.t}))
                })
                .collect();
            events.into_iter().for_each(|e| self.send(e));
        }
        self.reported_to = t;
    }

    /// The messages to send since this was last asked.
    pub fn take(&mut self) -> Vec<String> {
        std::mem::take(&mut self.outbox)
    }
}

/// `text` with its `%XX` escapes decoded (an origin in a query).
fn percent_decoded(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut k = 0;
    while k < b.len() {
        let hex = b
            .get(k + 1..k + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (b[k], hex) {
            (b'%', Some(v)) => {
                out.push(v);
                k += 3;
            }
            (c, _) => {
                out.push(c);
                k += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_own_origin_or_the_allowed_host_is_heard() {
        let own = "http://127.0.0.1:8080";
        let h = Host::new(&["embed".into()]);
        assert!(h.accepts(own, own));
        assert!(!h.accepts("https://evil.example", own));
        assert_eq!(h.target(own), own);
        let h = Host::new(&["embed".into(), "host=https%3A%2F%2Fschool.example".into()]);
        assert!(h.accepts("https://school.example", own));
        assert!(!h.accepts("https://evil.example", own));
        assert_eq!(h.target(own), "https://school.example");
        let h = Host::new(&["host=javascript:alert(1)".into()]);
        assert_eq!(h.target(own), own, "only a web origin may be allowed");
    }

    #[test]
    fn messages_become_commands_and_bad_ones_are_answered() {
        let mut h = Host::new(&[]);
        let c = h.read(r#"{"carausius":1,"type":"speed","value":70}"#);
        assert_eq!(
            c,
            Some(PageCommand::Walk(Command::SetSpeed { speed: 70.0 }))
        );
        let c = h.read(r#"{"carausius":1,"type":"rule","path":"1c","on":true}"#);
        assert_eq!(
            c,
            Some(PageCommand::Walk(Command::SetRule {
                path: PathId::Rule1Contra,
                on: true
            }))
        );
        assert_eq!(h.take(), Vec::<String>::new());
        for bad in [
            r#"{"carausius":2,"type":"play"}"#,
            r#"{"carausius":1,"type":"fly"}"#,
            r#"{"carausius":1,"type":"rule","path":"9","on":true}"#,
            r#"{"carausius":1,"type":"hold","leg":"X9","duration":1}"#,
            "not json",
        ] {
            assert_eq!(h.read(bad), None, "{bad}");
            let out = h.take();
            assert_eq!(out.len(), 1, "{bad}");
            assert!(out[0].contains(r#""type":"error""#), "{}", out[0]);
        }
    }

    #[test]
    fn the_embed_reports_its_time_gait_and_steps() {
        let mut s = Session::new();
        let mut h = Host::new(&[]);
        assert_eq!(
            h.read(r#"{"carausius":1,"type":"subscribe","steps":true}"#),
            None
        );
        let mut out = Vec::new();
        for _ in 0..180 {
            s.advance(1.0 / 60.0);
            h.frame(&s, 1.0 / 60.0);
            out.extend(h.take());
        }
        let count = |kind: &str| out.iter().filter(|m| m.contains(kind)).count();
        assert!((6..=7).contains(&count(r#""type":"time""#)), "{out:?}");
        assert!(count(r#""type":"gait""#) >= 1);
        let touchdowns = s
            .history()
            .events
            .iter()
            .filter(|e| e.kind == EventKind::TouchDown && e.t < s.sim().t)
            .count();
        assert_eq!(count("touch_down"), touchdowns);
    }
}
