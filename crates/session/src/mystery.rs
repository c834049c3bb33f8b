//! The mystery insect: a teacher's link hides one change to the experiment (a rule off, the
//! load condition off, a leg held, a rule weakened), encoded so that the link does not show it
//! at a glance (`&mystery=TOKEN`). The insect walks with the change, bit for bit as the plain
//! link would; the controls and the page's link show the experiment without it; the student
//! names the change, is told whether that is right, and may have it revealed.

use carausius_sim::coordination::{Coordination, PathId};
use carausius_sim::{Hold, LegId, Scenario};

/// The link key of a hidden change.
pub const KEY: &str = "mystery";

/// A change that can be hidden.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Change {
    /// These rule paths off.
    RulesOff(&'static [PathId]),
    LoadOff,
    /// A leg held from 3 s for 6 s.
    Held(LegId),
    /// A rule path at this gain.
    Gain(PathId, f64),
}

/// One mystery: its id (what the token encodes), the answer's words, what shows it.
pub struct Mystery {
    pub id: &'static str,
    pub answer: &'static str,
    pub change: Change,
    /// Where the student could have seen it.
    pub clue: &'static str,
}

/// Every mystery a link may hide, in the order the answers are offered.
pub const MYSTERIES: [Mystery; 8] = [
    Mystery {
        id: "rule1",
        answer: "rule 1 is off",
        change: Change::RulesOff(&[PathId::Rule1]),
        clue: "a leg lifts while the leg behind it is still in the air, unless its load holds it: look for held feet (orange) and ■ on the step pattern",
    },
    Mystery {
        id: "rule2",
        answer: "rule 2 is off",
        change: Change::RulesOff(&[PathId::Rule2, PathId::Rule2Contra]),
        clue: "a leg is no longer urged to lift just after the leg behind it lands: steps start later and the pattern loosens",
    },
    Mystery {
        id: "rule3",
        answer: "rule 3 is off",
        change: Change::RulesOff(&[PathId::Rule3, PathId::Rule3Contra]),
        clue: "a leg no longer lifts earlier when the leg in front is far back: strokes run to their end and the wave's order slips",
    },
    Mystery {
        id: "rule4",
        answer: "rule 4 (targeting) is off",
        change: Change::RulesOff(&[PathId::Rule4]),
        clue: "a swinging leg no longer aims at where the leg in front stands: the footprints of a side scatter instead of lining up",
    },
    Mystery {
        id: "load",
        answer: "the load condition is off",
        change: Change::LoadOff,
        clue: "no foot is ever held by its load (no ■ on the step pattern, no orange foot)",
    },
    Mystery {
        id: "held-r2",
        answer: "R2 is held",
        change: Change::Held(LegId::R2),
        clue: "R2 stays on the ground from 3 s for 6 s while the others step on",
    },
    Mystery {
        id: "held-l1",
        answer: "L1 is held",
        change: Change::Held(LegId::L1),
        clue: "L1 stays on the ground from 3 s for 6 s while the others step on",
    },
    Mystery {
        id: "weak-rule3",
        answer: "rule 3 is weaker",
        change: Change::Gain(PathId::Rule3, 0.3),
        clue: "the rule 3 colour on the step pattern and the arrows between front and middle legs are faint",
    },
];

impl Mystery {
    pub fn find(id: &str) -> Option<&'static Mystery> {
        MYSTERIES.iter().find(|m| m.id == id)
    }

    /// `s` with this change made.
    pub fn hide_in(&self, s: &mut Scenario) {
        match self.change {
            Change::RulesOff(paths) => {
                for &p in paths {
                    s.coordination.path_mut(p).enabled = false;
                }
            }
            Change::LoadOff => s.step.load_gate.enabled = false,
            Change::Held(leg) => s.holds.push(Hold {
                leg,
                start: 3.0,
                duration: 6.0,
            }),
            Change::Gain(p, gain) => s.coordination.path_mut(p).gain = gain,
        }
    }

    /// `s` as it would be without this change (what the controls and the link show).
    pub fn undone(&self, s: &Scenario) -> Scenario {
        let mut s = s.clone();
        let d = Coordination::default();
        match self.change {
            Change::RulesOff(paths) => {
                for &p in paths {
                    s.coordination.path_mut(p).enabled = d.path(p).enabled;
                }
            }
            Change::LoadOff => s.step.load_gate.enabled = true,
            Change::Held(leg) => {
                if let Some(k) = s
                    .holds
                    .iter()
                    .position(|h| h.leg == leg && h.start == 3.0 && h.duration == 6.0)
                {
                    s.holds.remove(k);
                }
            }
            Change::Gain(p, _) => s.coordination.path_mut(p).gain = d.path(p).gain,
        }
        s
    }

    /// The token of this mystery in a link.
    pub fn token(&self) -> String {
        mask(self.id.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }

    /// The mystery of a link's token, if it is one.
    pub fn from_token(token: &str) -> Option<&'static Mystery> {
        let bytes: Option<Vec<u8>> = (0..token.len())
            .step_by(2)
            .map(|k| u8::from_str_radix(token.get(k..k + 2)?, 16).ok())
            .collect();
        let id = String::from_utf8(mask(&bytes?)).ok()?;
        Mystery::find(&id)
    }
}

/// `bytes` masked with a fixed stream (its own inverse): the id does not read at a glance.
fn mask(bytes: &[u8]) -> Vec<u8> {
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    bytes
        .iter()
        .map(|b| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            b ^ (x >> 24) as u8
        })
        .collect()
}

/// A link (its fragment) split into the experiment and its mystery, if it hides one.
pub fn split(fragment: &str) -> (String, Option<&'static Mystery>) {
    let mut mystery = None;
    let parts: Vec<&str> = fragment
        .split('&')
        .filter(
            |p| match p.strip_prefix(KEY).and_then(|r| r.strip_prefix('=')) {
                Some(token) => {
                    mystery = Mystery::from_token(token).or(mystery);
                    false
                }
                None => true,
            },
        )
        .collect();
    (parts.join("&"), mystery)
}

/// A student's guess.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Right,
    Wrong(&'static str),
    Revealed,
}

#[cfg(test)]
mod tests {
    use super::*;
    use carausius_sim::link;

    #[test]
    fn a_token_hides_its_id_and_opens_to_it() {
        for m in &MYSTERIES {
            let t = m.token();
            assert!(!t.contains(m.id) && t.len() == 2 * m.id.len(), "{t}");
            assert_eq!(Mystery::from_token(&t).map(|m| m.id), Some(m.id));
        }
        assert!(Mystery::from_token("zz").is_none() && Mystery::from_token("abc").is_none());
    }

    #[test]
    fn each_change_is_made_and_undone_and_leaves_the_link_plain() {
        for m in &MYSTERIES {
            let plain = Scenario::default();
            let mut s = plain.clone();
            m.hide_in(&mut s);
            assert_ne!(s, plain, "{}", m.id);
            assert_eq!(m.undone(&s), plain, "{}", m.id);
            let (rest, found) = split(&format!("v2&s=40&{KEY}={}", m.token()));
            assert_eq!(
                (rest.as_str(), found.map(|f| f.id)),
                ("v2&s=40", Some(m.id))
            );
            assert!(link::decode(&rest).warnings.is_empty());
        }
    }
}
