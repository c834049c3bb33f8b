//! Walking with a leg lost: the classic experiment on leg coordination (von Buddenbrock 1921;
//! Wendler 1966; Bässler 1972 and Cruse 1983, which the paper cites; Graham 1977).
//!
//! A lost leg is removed at the coxa: it has no tarsus, carries nothing, sends no signal and
//! receives none. What the rules do across the gap is this module's choice, each with its
//! source:
//! - **Ipsilateral, across a lost middle leg**: the front and the hind leg of that side become
//!   neighbours for rules 1, 2 and 3, as the front and hind legs of the stick insect step in a
//!   back-to-front sequence after a middle leg is removed (Wendler 1966; Graham 1977).
//! - **Rule 4 (targeting) is not bridged**: the hind leg cannot reach where the front leg
//!   stands, and a hind leg aimed at it would only meet its own reach.
//! - **A lost front or hind leg** leaves its ipsilateral neighbour at the end of the chain:
//!   it hears no leg ahead (or behind) of it, as the front and hind legs of the intact insect.
//! - **Contralaterally** the lost leg's partner loses its contralateral paths (the paper's
//!   contralateral influences join the two legs of one segment only).
//! - **The legs beside the gap reach into it** ([`Lost::widen`], [`GAP_REACH`]): the front leg
//!   ends its power stroke further back and the hind leg begins it further forward, so that the
//!   four legs' polygon still holds the centre of mass when a leg swings.
//! - **A leg held by its load lifts first** (`Simulation::step_leg`, on fewer than six legs):
//!   with the load condition, a leg past its thPEP does not lift while a neighbour is held by
//!   its load, nor until that neighbour has landed; otherwise two legs of a four-legged insect
//!   can hold each other for many steps (docs/model.md, "A leg lost", has the figures and why
//!   not on six legs).
//!
//! The product offers what the model walks on: one middle leg, or both (the four-legged
//! insect). A front or a hind leg is not offered ([`Lost::END_REASON`]; docs/model.md, "A leg
//! lost", has the figures).

use serde::{Deserialize, Serialize};

use crate::coordination::{NeighbourGraph, Neighbours};
use crate::geometry::LegId;

/// How far into the gap of a lost leg its ipsilateral neighbours reach, mm: about a third of
/// the middle leg's step (16 mm). A first choice, not tuned (seeds 1–3 looked at; the tests
/// use others).
pub const GAP_REACH: f64 = 6.0;

/// The legs removed, a bit mask over [`LegId::index`]. Text form: `none`, one leg (`R2`) or
/// the middle pair (`L2+R2`); see [`Lost::ALLOWED`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct Lost(u8);

impl Lost {
    /// The whole insect.
    pub const NONE: Lost = Lost(0);

    /// What may be removed, as a user reads it.
    pub const ALLOWED: &'static str = "none, one middle leg (L2, R2) or both (L2+R2)";

    /// Why a front or a hind leg cannot be removed: the centre of mass, 5 mm behind the middle
    /// legs' insertion, leaves too little of the step cycle in which the remaining legs hold it.
    pub const END_REASON: &'static str = "without a front leg the centre of mass lies ahead of \
        the polygon of the legs behind the other front leg whenever that leg would lift, unless \
        both middle legs stand ahead of it at once, and the legs lock, each held by its load; \
        without a hind leg the middle leg of that side may lift only late in the other legs' \
        strokes and is held at full extension in most steps";

    /// Every allowed choice, in the order a menu lists them.
    pub const CHOICES: [Lost; 4] = [
        Lost(0),
        Lost(1 << 1),
        Lost(1 << 4),
        Lost((1 << 1) | (1 << 4)),
    ];

    /// These legs removed, if that is one of [`Lost::CHOICES`].
    pub fn of(legs: &[LegId]) -> Result<Lost, String> {
        let mask = legs.iter().fold(0u8, |m, l| m | 1 << l.index());
        Lost::CHOICES
            .into_iter()
            .find(|c| c.0 == mask)
            .ok_or_else(|| {
                let end = legs
                    .iter()
                    .any(|l| l.segment() != crate::geometry::Segment::Middle);
                let why = if end {
                    format!(" ({})", Lost::END_REASON)
                } else {
                    String::new()
                };
                format!("without must be {}{why}", Lost::ALLOWED)
            })
    }

    /// What a menu shows for it: "all six legs", "without R2", "without L2 and R2".
    pub fn label(self) -> String {
        let names: Vec<&str> = self.legs().map(LegId::name).collect();
        match names.as_slice() {
            [] => "all six legs".to_string(),
            [one] => format!("without {one}"),
            more => format!("without {}", more.join(" and ")),
        }
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    pub fn contains(self, leg: LegId) -> bool {
        self.0 & (1 << leg.index()) != 0
    }

    /// The mask over [`LegId::index`].
    pub fn mask(self) -> u8 {
        self.0
    }

    /// The legs removed, in the order L1 … R3.
    pub fn legs(self) -> impl Iterator<Item = LegId> {
        LegId::ALL.into_iter().filter(move |l| self.contains(*l))
    }

    /// How the step of `leg` reaches into the gap a lost leg leaves, as shifts of its (thAEP,
    /// thPEP), mm: the leg ahead of the gap ends its power stroke further back, the leg behind
    /// it begins its power stroke further forward, each by [`GAP_REACH`].
    pub fn widen(self, leg: LegId) -> (f64, f64) {
        let next_lost = |l: Option<LegId>| l.is_some_and(|l| self.contains(l));
        let aep = if next_lost(leg.rostral()) {
            GAP_REACH
        } else {
            0.0
        };
        let pep = if next_lost(leg.caudal()) {
            -GAP_REACH
        } else {
            0.0
        };
        (aep, pep)
    }

    /// `graph` with every pair that names a lost leg dropped.
    fn without(self, graph: &NeighbourGraph) -> NeighbourGraph {
        let kept = |&(a, b): &(LegId, LegId)| !self.contains(a) && !self.contains(b);
        NeighbourGraph {
            ipsilateral: graph.ipsilateral.iter().copied().filter(kept).collect(),
            contralateral: graph.contralateral.iter().copied().filter(kept).collect(),
        }
    }

    /// `graph` with the lost legs taken out and the gap bridged (see the module's text): an
    /// ipsilateral chain broken by a lost middle leg is joined from the leg ahead of it to the
    /// leg behind it.
    pub fn bridge(self, graph: &NeighbourGraph) -> NeighbourGraph {
        let mut out = self.without(graph);
        for &(rostral, lost) in &graph.ipsilateral {
            if !self.contains(lost) || self.contains(rostral) {
                continue;
            }
            for &(_, caudal) in graph.ipsilateral.iter().filter(|p| p.0 == lost) {
                if !self.contains(caudal) {
                    out.ipsilateral.push((rostral, caudal));
                }
            }
        }
        out
    }

    /// The neighbour sets of the insect without these legs: those of [`Lost::bridge`], with
    /// rule 4 only between legs that were adjacent.
    pub fn neighbours(self, graph: &NeighbourGraph) -> Neighbours {
        let mut n = Neighbours::new(&self.bridge(graph));
        n.targets = Neighbours::new(&self.without(graph)).targets;
        n
    }
}

impl std::fmt::Display for Lost {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_empty() {
            return f.write_str("none");
        }
        let names: Vec<&str> = self.legs().map(LegId::name).collect();
        f.write_str(&names.join("+"))
    }
}

/// Reads `none`, `R2`, `L2+R2` (also `L2,R2`; case-insensitive).
impl std::str::FromStr for Lost {
    type Err = String;

    fn from_str(s: &str) -> Result<Lost, String> {
        let s = s.trim();
        if s.is_empty() || s.eq_ignore_ascii_case("none") {
            return Ok(Lost::NONE);
        }
        let legs: Option<Vec<LegId>> = s.split(['+', ',']).map(LegId::parse).collect();
        Lost::of(&legs.ok_or_else(|| format!("without must be {}", Lost::ALLOWED))?)
    }
}

impl TryFrom<String> for Lost {
    type Error = String;

    fn try_from(s: String) -> Result<Lost, String> {
        s.parse()
    }
}

impl From<Lost> for String {
    fn from(l: Lost) -> String {
        l.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use LegId::*;

    #[test]
    fn the_text_form_reads_back_and_only_the_offered_choices_are_read() {
        for c in Lost::CHOICES {
            assert_eq!(c.to_string().parse::<Lost>(), Ok(c));
        }
        assert_eq!("r2,l2".parse::<Lost>().unwrap().to_string(), "L2+R2");
        assert_eq!("r2".parse::<Lost>().unwrap().to_string(), "R2");
        assert_eq!("none".parse::<Lost>(), Ok(Lost::NONE));
        for bad in ["R1", "L3", "L1+L2", "R1+R3", "L7", "L2+R2+L1", "legs"] {
            let e = bad.parse::<Lost>().unwrap_err();
            assert!(e.contains("without") && e.contains("L2+R2"), "{bad}: {e}");
        }
    }

    #[test]
    fn a_lost_middle_leg_joins_its_front_and_hind_neighbours_and_leaves_its_partner_alone() {
        let g = Lost(1 << L2.index()).bridge(&NeighbourGraph::default());
        assert_eq!(g.ipsilateral, vec![(R1, R2), (R2, R3), (L1, L3)]);
        assert_eq!(g.contralateral, vec![(L1, R1), (L3, R3)]);
        let g = Lost::of(&[L2, R2])
            .unwrap()
            .bridge(&NeighbourGraph::default());
        assert_eq!(g.ipsilateral, vec![(L1, L3), (R1, R3)]);
        assert_eq!(g.contralateral, vec![(L1, R1), (L3, R3)]);
    }

    #[test]
    fn a_lost_front_or_hind_leg_ends_the_chain_there() {
        let g = Lost(1 << R1.index()).bridge(&NeighbourGraph::default());
        assert_eq!(g.ipsilateral, vec![(L1, L2), (L2, L3), (R2, R3)]);
        let g = Lost(1 << L3.index()).bridge(&NeighbourGraph::default());
        assert_eq!(g.ipsilateral, vec![(L1, L2), (R1, R2), (R2, R3)]);
        assert_eq!(g.contralateral, vec![(L1, R1), (L2, R2)]);
        assert_eq!(
            Lost::NONE.bridge(&NeighbourGraph::default()),
            NeighbourGraph::default()
        );
    }

    #[test]
    fn targeting_does_not_cross_the_gap() {
        let n = Lost(1 << R2.index()).neighbours(&NeighbourGraph::default());
        assert_eq!(
            n.rostral[R3.index()],
            1 << R1.index(),
            "rule 3 from R1 to R3"
        );
        assert_eq!(n.targets[R3.index()], 0, "no rule 4 from R1 to R3");
        assert_eq!(n.targets[L3.index()], 1 << L2.index());
        assert_eq!(n.contra[R2.index()], 0);
    }
}
