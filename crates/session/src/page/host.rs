//! The embed driven by the page it is embedded in (its host), with `postMessage`: versioned
//! JSON messages in, the embed's time, gait and steps out. Messages come from the embed's own
//! origin, or from the one origin its link allows (`?embed&host=https://example.org`); any
//! other is ignored. `docs/host.md` lists the messages; `docs/host-example.html` is a host.

use carausius_sim::coordination::PathId;
use carausius_sim::{EventKind, LegId};

use crate::{Command, Session};

/// The version of the messages, in the `carausius` field of each.
pub const VERSION: u64 = 1;
/// Real time between two reports of the embed's time, s.
pub const TIME_EVERY: f64 = 0.5;

/// A message from the host: its fields as the page reads them off the posted object (a field
/// missing or of another type is None). `kind` is its `type`: play, pause, speed (`value`,
/// mm/s), rule (`path`, a rule path's key, and `on`), hold (`leg`, `duration` s), seek (`t` s),
/// load (`link`), subscribe (`steps`: each lift-off and touchdown reported from now on, or not).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Message {
    pub version: Option<f64>,
    pub kind: Option<String>,
    pub value: Option<f64>,
    pub path: Option<String>,
    pub on: Option<bool>,
    pub leg: Option<String>,
    pub duration: Option<f64>,
    pub t: Option<f64>,
    pub link: Option<String>,
    pub steps: Option<bool>,
}

/// What a host's message asks of the page.
#[derive(Clone, Debug, PartialEq)]
pub enum Order {
    Walk(Command),
    /// Show simulated time `t` (walk on to it, or show it from the history kept).
    Seek(f64),
    /// Open this experiment.
    Load(String),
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
            .map(carausius_sim::link::unescape)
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

    /// What message `m` asks, or an error sent back to the host.
    pub fn read(&mut self, m: &Message) -> Option<Order> {
        if m.version != Some(VERSION as f64) {
            self.error(&format!(
                "not a message of this embed's version (\"carausius\": {VERSION})"
            ));
            return None;
        }
        let order = match m.kind.as_deref() {
            Some("play") => Some(Order::Walk(Command::Play)),
            Some("pause") => Some(Order::Walk(Command::Pause)),
            Some("speed") => m
                .value
                .map(|speed| Order::Walk(Command::SetSpeed { speed })),
            Some("rule") => m
                .path
                .as_deref()
                .and_then(PathId::parse)
                .zip(m.on)
                .map(|(path, on)| Order::Walk(Command::SetRule { path, on })),
            Some("hold") => m
                .leg
                .as_deref()
                .and_then(LegId::parse)
                .zip(m.duration)
                .map(|(leg, duration)| Order::Walk(Command::Hold { leg, duration })),
            Some("seek") => m.t.map(Order::Seek),
            Some("load") => m.link.clone().map(Order::Load),
            Some("subscribe") => {
                self.steps = m.steps.unwrap_or(false);
                return None;
            }
            _ => {
                self.error("no such message: type is one of play, pause, speed, rule, hold, seek, load, subscribe");
                return None;
            }
        };
        if order.is_none() {
            self.error(&format!(
                "{}: a field is missing or wrong (rule: path {} and on; hold: leg L1 … R3 and duration; speed: value; seek: t; load: link)",
                m.kind.as_deref().unwrap_or(""),
                PathId::keys_text()
            ));
        }
        order
    }

    fn error(&mut self, message: &str) {
        let text: String = message
            .chars()
            .map(|c| {
                if c == '"' || c == '\\' || c.is_control() {
                    '\''
                } else {
                    c
                }
            })
            .collect();
        self.send(&format!(r#""type":"error","message":"{text}""#));
    }

    /// Sends a message of these JSON fields (the version added).
    fn send(&mut self, fields: &str) {
        self.outbox
            .push(format!(r#"{{"carausius":{VERSION},{fields}}}"#));
    }

    /// After a frame `real` s long: the time every [`TIME_EVERY`], the gait's name when it
    /// changes, and (subscribed) each lift-off and touchdown since the last frame.
    pub fn frame(&mut self, s: &Session, real: f64) {
        let t = s.shown_time();
        self.since_time += real.max(0.0);
        if self.since_time >= TIME_EVERY {
            self.since_time = 0.0;
            let playing = s.clock().playing;
            self.send(&format!(r#""type":"time","t":{t},"playing":{playing}"#));
        }
        if let Some(g) = s.metrics().map(|m| m.gait.as_str())
            && self.gait.as_deref() != Some(g)
        {
            self.send(&format!(r#""type":"gait","gait":"{g}","t":{t}"#));
            self.gait = Some(g.to_string());
        }
        if self.steps && t > self.reported_to {
            let events: Vec<String> = s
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
                    let (leg, at) = (e.leg.name(), e.t);
                    Some(format!(
                        r#""type":"step","event":"{kind}","leg":"{leg}","t":{at}"#
                    ))
                })
                .collect();
            events.iter().for_each(|e| self.send(e));
        }
        self.reported_to = t;
    }

    /// The messages to send since this was last asked.
    pub fn take(&mut self) -> Vec<String> {
        std::mem::take(&mut self.outbox)
    }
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

    fn message(kind: &str) -> Message {
        Message {
            version: Some(1.0),
            kind: Some(kind.into()),
            ..Message::default()
        }
    }

    #[test]
    fn messages_become_commands_and_bad_ones_are_answered() {
        let mut h = Host::new(&[]);
        let speed = Message {
            value: Some(70.0),
            ..message("speed")
        };
        assert_eq!(
            h.read(&speed),
            Some(Order::Walk(Command::SetSpeed { speed: 70.0 }))
        );
        let rule = Message {
            path: Some("1c".into()),
            on: Some(true),
            ..message("rule")
        };
        let on = Order::Walk(Command::SetRule {
            path: PathId::Rule1Contra,
            on: true,
        });
        assert_eq!(h.read(&rule), Some(on));
        assert_eq!(h.take(), Vec::<String>::new());
        for bad in [
            Message {
                version: Some(2.0),
                ..message("play")
            },
            message("fly"),
            Message {
                path: Some("9".into()),
                on: Some(true),
                ..message("rule")
            },
            Message {
                leg: Some("X9".into()),
                duration: Some(1.0),
                ..message("hold")
            },
            Message::default(),
        ] {
            assert_eq!(h.read(&bad), None, "{bad:?}");
            let out = h.take();
            assert_eq!(out.len(), 1, "{bad:?}");
            assert!(
                out[0].starts_with(r#"{"carausius":1,"type":"error","message":""#),
                "{}",
                out[0]
            );
        }
    }

    #[test]
    fn the_embed_reports_its_time_gait_and_steps() {
        let mut s = Session::new();
        let mut h = Host::new(&[]);
        let subscribe = Message {
            steps: Some(true),
            ..message("subscribe")
        };
        assert_eq!(h.read(&subscribe), None);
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
