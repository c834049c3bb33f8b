//! For a student who cannot see the view: what changes in the walk, said in a polite live region
//! at most every [`SAY_EVERY`] s of real time (the gait's name, a leg held or let go, support
//! lost or regained, a rule path or the load condition switched); which legs are on the ground,
//! in words; and each touchdown heard as a tone, one pitch per leg.

use carausius_sim::coordination::{PathId, PerPath};
use carausius_sim::{EventKind, LegId, Simulation};

use crate::Session;

/// Least real time between two things said, s (a screen reader is not to be flooded).
pub const SAY_EVERY: f64 = 2.0;
/// The tone of each leg's touchdown, Hz, L1 … R3: a pentatonic scale, the left legs low and the
/// right high, so the wave's six beats roll and the tripod's two triples ring as chords.
pub const PITCHES: [f64; 6] = [392.0, 440.0, 523.25, 587.33, 659.25, 783.99];

/// What was last said of, and what waits to be said.
#[derive(Clone, Debug, Default)]
pub struct Announcer {
    restarts: u64,
    gait: Option<String>,
    held: Vec<LegId>,
    supported: bool,
    paths: PerPath<bool>,
    load: bool,
    pending: Vec<String>,
    since: f64,
    said: String,
}

impl Announcer {
    /// What `s` is now, taken as known (nothing of it is said).
    pub fn new(s: &Session) -> Announcer {
        let mut a = Announcer::default();
        a.know(s);
        a.since = SAY_EVERY;
        a
    }

    fn know(&mut self, s: &Session) {
        let now = s.settings();
        self.restarts = s.restarts();
        self.gait = s.metrics().map(|m| m.gait.clone());
        self.held = held_now(s.shown());
        self.supported = s.shown().supported();
        self.paths = now.coordination.paths().map(|p| p.enabled);
        self.load = now.step.load_gate.enabled;
    }

    /// After a frame `real` s long: what changed in `s` is queued, and said once [`SAY_EVERY`]
    /// has passed since the last thing said.
    pub fn frame(&mut self, s: &Session, real: f64) {
        self.since += real.max(0.0);
        if s.restarts() != self.restarts {
            let before = std::mem::take(&mut self.pending);
            self.know(s);
            self.pending = before;
            self.pending.push("the walk starts again".into());
        } else {
            self.queue_changes(s);
        }
        if !self.pending.is_empty() && self.since >= SAY_EVERY {
            self.said = sentence(&self.pending);
            self.pending.clear();
            self.since = 0.0;
        }
    }

    fn queue_changes(&mut self, s: &Session) {
        let now = s.settings();
        if let Some(name) = s.metrics().map(|m| m.gait.as_str())
            && self.gait.as_deref() != Some(name)
        {
            self.pending.retain(|p| !p.ends_with(" gait"));
            self.pending.push(format!("{name} gait"));
            self.gait = Some(name.to_string());
        }
        let held = held_now(s.shown());
        for leg in held.iter().filter(|l| !self.held.contains(l)) {
            self.pending.push(format!("{leg} held"));
        }
        for leg in self.held.iter().filter(|l| !held.contains(l)) {
            self.pending.push(format!("{leg} let go"));
        }
        self.held = held;
        let supported = s.shown().supported();
        if supported != self.supported {
            self.pending.push(
                if supported {
                    "support regained"
                } else {
                    "support lost"
                }
                .into(),
            );
            self.supported = supported;
        }
        let paths = now.coordination.paths().map(|p| p.enabled);
        for path in PathId::ALL {
            let on = paths[path.index()];
            if on != self.paths[path.index()] {
                let word = if on { "on" } else { "off" };
                self.pending.push(format!("{} {word}", path.label()));
            }
        }
        self.paths = paths;
        let load = now.step.load_gate.enabled;
        if load != self.load {
            let word = if load { "on" } else { "off" };
            self.pending
                .push(format!("{} {word}", carausius_sim::controls::LOAD.label));
            self.load = load;
        }
    }

    /// What was said last (the live region's text).
    pub fn said(&self) -> &str {
        &self.said
    }
}

/// The legs held in stance now.
fn held_now(sim: &Simulation) -> Vec<LegId> {
    let t = sim.t;
    sim.settings()
        .holds
        .iter()
        .filter(|h| h.start <= t && t < h.start + h.duration)
        .map(|h| h.leg)
        .collect()
}

/// "Tripod gait; R2 held." from its parts.
fn sentence(parts: &[String]) -> String {
    crate::notes::capitalised(&parts.join("; ")) + "."
}

/// Which legs are on the ground, which swing, and which are lost, in words (the 3D view's text
/// description).
pub fn on_ground(sim: &Simulation) -> String {
    let names = |keep: &dyn Fn(usize) -> bool| -> Vec<&str> {
        LegId::ALL
            .into_iter()
            .filter(|l| keep(l.index()))
            .map(LegId::name)
            .collect()
    };
    let legs = &sim.legs;
    let ground = names(&|i| !legs[i].lost && legs[i].contact);
    let air = names(&|i| !legs[i].lost && !legs[i].contact);
    let lost = names(&|i| legs[i].lost);
    let list = |v: &[&str]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    let mut out = format!(
        "On the ground: {}. Swinging: {}.",
        list(&ground),
        list(&air)
    );
    if !lost.is_empty() {
        out += &format!(" Lost: {}.", list(&lost));
    }
    if !sim.supported() {
        out += " Support lost: the body tips.";
    }
    out
}

/// The legs that touched down in `[from, to)` of simulated time, in order, and when.
pub fn touchdowns(s: &Session, from: f64, to: f64) -> impl Iterator<Item = (LegId, f64)> + '_ {
    s.history()
        .events_since(from)
        .iter()
        .take_while(move |e| e.t < to)
        .filter(|e| e.kind == EventKind::TouchDown)
        .map(|e| (e.leg, e.t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Command;
    use carausius_sim::coordination::PathId;

    #[test]
    fn changes_are_said_together_at_most_every_say_every() {
        let mut s = Session::new();
        s.fast_forward(3.0);
        let mut a = Announcer::new(&s);
        s.apply(Command::SetRule {
            path: PathId::Rule2,
            on: false,
        });
        a.frame(&s, 0.1);
        assert_eq!(a.said(), "Rule 2 off.");
        s.apply(Command::Hold {
            leg: LegId::R2,
            duration: 2.0,
        });
        s.run_for(0.3);
        a.frame(&s, 0.5);
        assert_eq!(a.said(), "Rule 2 off.", "not yet");
        a.frame(&s, 1.6);
        assert!(a.said().contains("R2 held"), "{}", a.said());
        s.apply(Command::SetSpeed { speed: 100.0 });
        s.fast_forward(8.0);
        a.frame(&s, 3.0);
        assert!(a.said().contains("R2 let go"), "{}", a.said());
        assert!(
            a.said().to_lowercase().contains("tripod gait"),
            "{}",
            a.said()
        );
    }

    #[test]
    fn the_view_in_words_names_the_legs_on_the_ground() {
        let mut s = Session::new();
        s.fast_forward(2.0);
        let text = on_ground(s.sim());
        for leg in LegId::ALL {
            assert!(text.contains(leg.name()), "{text}");
        }
        let down = s.sim().legs.iter().filter(|l| l.contact).count();
        let listed = text
            .split("On the ground: ")
            .nth(1)
            .and_then(|t| t.split('.').next())
            .map_or(0, |t| t.split(", ").count());
        assert_eq!(listed, down, "{text}");
    }

    #[test]
    fn touchdowns_are_the_model_s_events() {
        let mut s = Session::new();
        s.fast_forward(10.0);
        let heard = touchdowns(&s, 2.0, 8.0).count();
        let events = s
            .history()
            .events
            .iter()
            .filter(|e| e.kind == EventKind::TouchDown && (2.0..8.0).contains(&e.t))
            .count();
        assert_eq!(heard, events);
        assert!(touchdowns(&s, 2.0, 8.0).all(|(_, t)| (2.0..8.0).contains(&t)));
        assert!(heard >= 20, "{heard}");
    }
}
