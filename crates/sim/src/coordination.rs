//! Coordination between legs: Dean's model of Cruse's (1990) rules 1–4 (paper, section 2).
//!
//! There is no central pattern. Each leg's thresholds are shifted by signals from its
//! neighbours; the gait emerges. A *sender* is the leg whose state is read, the *receiver* the
//! leg whose threshold moves. Shifts are in units of the receiver's step length L; positive
//! moves thPEP forward, so the power stroke ends earlier.
//! - **Rule 1** (ipsilateral, rostrally directed): while the next caudal leg is in its return
//!   stroke, the start of this leg's return stroke is inhibited (thPEP shifted back), with a
//!   short decaying tail after the sender's touchdown. The 1992 paper has rule 1 between
//!   ipsilateral neighbours only, and so does the default. Cruse et al. (1995, Walknet) also let
//!   it act between the two legs of a segment (Dürr 2005, Fig. 2); that path (`1c`) exists as a
//!   switch, off by default.
//! - **Rule 2** (ipsilateral rostrally directed, and contralateral): when the sender begins its
//!   power stroke (touchdown), this leg's return stroke is excited (thPEP shifted forward) for a
//!   short time.
//! - **Rule 3** (ipsilateral caudally directed, and contralateral): thPEP shifted forward
//!   according to the sender's position, graded as in Dean's model (Dean 1991b): once the
//!   sender's power stroke has progressed past an onset point, the shift grows linearly with
//!   the sender's further progress and reaches the rule's gain at the sender's thPEP; the
//!   further back the sender, the earlier this leg lifts. Progress is measured over the power
//!   stroke the sender is making, from its thAEP to the further back of its thPEP as the rules
//!   have shifted it and where it lifted off in its last step ([`stance_progress`]).
//!   Ipsilaterally the onset moves from
//!   late in the sender's stance at slow walking to early at fast walking (Dean 1991c;
//!   Walknet): the caudal leg then lifts about one return stroke before its rostral neighbour,
//!   which is the back-to-front wave. Contralaterally there is no onset: the drive grows over
//!   the sender's whole power stroke, which holds the two sides in alternation.
//! - **Rule 4**, *targeting* (ipsilateral, caudally directed): this leg's thAEP follows the
//!   next rostral leg's tarsus, moving by the sender's displacement from its own thPEP, so that
//!   it steps where that leg stands. While the sender is itself in its return stroke, the
//!   target is the place where the sender last stood (its lift-off point): the caudal leg is
//!   aimed at the rostral leg's last foothold, as the hind leg's AEP follows the middle leg's
//!   position in the animal (Cruse 1979; Dean & Wendler 1983), rather than losing its target.
//!
//! The shifted thPEP stays at least L/6 behind thAEP.

use serde::{Deserialize, Serialize};

use crate::geometry::LegId;
use crate::minmax::{max, min};
use crate::step_generator::StepPlan;

/// One path of one rule: on/off and its gain.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RulePath {
    pub enabled: bool,
    /// Shift in units of the receiver's step length L (rule 4: fraction of the sender's
    /// displacement).
    pub gain: f64,
}

impl RulePath {
    pub const fn on(gain: f64) -> Self {
        RulePath {
            enabled: true,
            gain,
        }
    }

    /// The effective gain: zero when switched off.
    pub fn value(&self) -> f64 {
        if self.enabled { self.gain } else { 0.0 }
    }
}

/// Which legs talk to which. Ipsilateral pairs are (rostral, caudal); contralateral pairs are
/// symmetric, each leg being sender and receiver.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NeighbourGraph {
    pub ipsilateral: Vec<(LegId, LegId)>,
    pub contralateral: Vec<(LegId, LegId)>,
}

impl Default for NeighbourGraph {
    /// The paper's graph: adjacent legs on each side, and the two legs of each segment.
    fn default() -> Self {
        use LegId::*;
        NeighbourGraph {
            ipsilateral: vec![(L1, L2), (L2, L3), (R1, R2), (R2, R3)],
            contralateral: vec![(L1, R1), (L2, R2), (L3, R3)],
        }
    }
}

/// Neighbour sets of each leg as bit masks over `LegId::index`, precomputed from the graph so
/// that a time step needs no allocation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Neighbours {
    /// Ipsilateral neighbours behind the leg (senders of rules 1 and 2).
    pub caudal: [u8; 6],
    /// Ipsilateral neighbours ahead of the leg (senders of rule 3).
    pub rostral: [u8; 6],
    /// The legs ahead of the leg whose tarsus it aims at (senders of rule 4): its rostral
    /// neighbours, but not across a lost leg ([`crate::amputation`]).
    pub targets: [u8; 6],
    /// Contralateral neighbours (senders of rules 2 and 3).
    pub contra: [u8; 6],
}

impl Neighbours {
    pub fn new(graph: &NeighbourGraph) -> Self {
        let mut n = Neighbours::default();
        for &(rostral, caudal) in &graph.ipsilateral {
            n.caudal[rostral.index()] |= 1 << caudal.index();
            n.rostral[caudal.index()] |= 1 << rostral.index();
        }
        n.targets = n.rostral;
        for &(a, b) in &graph.contralateral {
            n.contra[a.index()] |= 1 << b.index();
            n.contra[b.index()] |= 1 << a.index();
        }
        n
    }

    /// The senders of rule path `path` to `receiver`, as a bit mask: rules 1 and 2 hear the
    /// caudal neighbours, rule 3 the rostral ones, rule 4 the legs it targets, and the
    /// contralateral paths the other leg of the segment.
    pub fn senders(&self, path: PathId, receiver: usize) -> u8 {
        match path {
            PathId::Rule1 | PathId::Rule2 => self.caudal[receiver],
            PathId::Rule3 => self.rostral[receiver],
            PathId::Rule4 => self.targets[receiver],
            _ => self.contra[receiver],
        }
    }

    /// Every neighbour of `leg`, in any role.
    pub fn all(&self, leg: usize) -> u8 {
        self.caudal[leg] | self.rostral[leg] | self.contra[leg]
    }
}

/// What a leg signals to its neighbours.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Signal {
    /// In its return stroke: off the ground.
    pub swinging: bool,
    /// Time since its last touchdown, s (large when it has not touched down yet).
    pub since_touchdown: f64,
    /// Progress through its own power stroke, from 0 at its thAEP as now in force to 1 at
    /// the further back of its thPEP now and its last lift-off (see [`stance_progress`]).
    pub progress: f64,
    /// Its unshifted thPEP.
    pub pep: f64,
    /// Where it stands (tarsus x in its power stroke) or last stood (its lift-off x, in its
    /// return stroke): the target of rule 4.
    pub foothold: f64,
}

/// Parameters of the coordination rules.
///
/// Walknet's forms and magnitudes (Cruse et al. 1998), with shorter times for this speed
/// range, chosen by a random search and a local refinement on seeds the tests never use
/// (docs/tuning.md has the search, the values tried and each value against Walknet's):
/// - rule 1: −1.35 L while the sender swings, decaying over 9 ms after its touchdown; the
///   contralateral path (not the paper's, off by default) −1.0 L;
/// - rule 2: +0.29 L ipsilateral, +0.17 L contralateral, for 94 ms from 22 ms after the
///   sender's touchdown; the contralateral pulse comes later at slower walking (its delay
///   grows by `rule2_contra_lag` over the walking speed, less its value at
///   `rule2_contra_from`), so that it falls at about the same point of the sender's stance
///   at every speed;
/// - rule 3, graded: up to +1.24 L ipsilateral at the sender's thPEP, from an onset at 0.6 of
///   the sender's stance at rest falling linearly to 0.29 at `fast_speed` (the caudal leg
///   then lifts about one return stroke before its rostral neighbour at every speed); up to
///   +0.37 L contralateral, growing over the sender's whole power stroke (onset 0);
/// - rule 4: the receiver's thAEP moves by 0.27 of the sender's displacement from its thPEP,
///   limited to ±L/4.
///   best; at 0.4 no start kept one step pattern at 5 mm/s), the speed where it reaches
///   0.29 tried at 40, 50, 60, 70 and 100 mm/s (at 100, as before, ipsilateral neighbours
///   swung together after some starts at 35–65 mm/s; 60 had the fewest abnormal starts,
///   5 of 3,600, but three legs in swing 5.8 % of the time at 60 mm/s, past the tetrapod's
///   5 %; 80 is next, 9 of 3,600);
/// - rule 4: the receiver's thAEP moves by 0.27 of the sender's displacement from its thPEP,
///   limited to ±L/4.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Coordination {
    pub rule1: RulePath,
    pub rule1_contra: RulePath,
    /// How long rule 1's inhibition lasts, decaying, after the sender's touchdown, s.
    pub rule1_tail: f64,
    pub rule2_ipsi: RulePath,
    pub rule2_contra: RulePath,
    /// Start of rule 2's excitation after the sender's touchdown, s.
    pub rule2_delay: f64,
    /// Duration of rule 2's excitation, s.
    pub rule2_duration: f64,
    /// Start of contralateral rule 2's excitation after the sender's touchdown, as the
    /// distance the body walks in that time, mm (so the delay is this over the walking speed,
    /// and never shorter than `rule2_delay`).
    pub rule2_contra_lag: f64,
    /// Walking speed below which contralateral rule 2's delay grows, mm/s.
    pub rule2_contra_from: f64,
    pub rule3_ipsi: RulePath,
    pub rule3_contra: RulePath,
    /// Onset of ipsilateral rule 3 as progress through the sender's stance, at rest and at
    /// `fast_speed`.
    pub rule3_onset_slow: f64,
    pub rule3_onset_fast: f64,
    /// Onset of contralateral rule 3, progress through the sender's stance.
    pub rule3_contra_onset: f64,
    /// Walking speed at which rule 3's onset reaches `rule3_onset_fast`, mm/s.
    pub fast_speed: f64,
    pub rule4: RulePath,
    /// The shifted thPEP stays at least this fraction of L behind thAEP.
    pub min_stance: f64,
    pub graph: NeighbourGraph,
}

impl Default for Coordination {
    fn default() -> Self {
        Coordination {
            rule1: RulePath::on(1.35),
            rule1_contra: RulePath {
                enabled: false,
                gain: 1.0,
            },
            rule1_tail: 0.009,
            rule2_ipsi: RulePath::on(0.29),
            rule2_contra: RulePath::on(0.17),
            rule2_delay: 0.022,
            rule2_duration: 0.094,
            rule2_contra_lag: 8.0,
            rule2_contra_from: 100.0,
            rule3_ipsi: RulePath::on(1.24),
            rule3_contra: RulePath::on(0.37),
            rule3_onset_slow: 0.6,
            rule3_onset_fast: 0.29,
            rule3_contra_onset: 0.0,
            fast_speed: 80.0,
            rule4: RulePath::on(0.27),
            min_stance: 1.0 / 6.0,
            graph: NeighbourGraph::default(),
        }
    }
}

/// The parts of the rules that are the same for every receiver in a time step (see
/// [`Coordination::at_speed`]): those that depend on the walking speed, and the values every
/// receiver's thresholds would otherwise compute again (six legs, one time step: the same bits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtSpeed {
    /// Onset of ipsilateral rule 3, progress through the sender's stance.
    pub rule3_onset: f64,
    /// Start of contralateral rule 2's excitation after the sender's touchdown, s.
    pub rule2_contra_delay: f64,
    /// Each path's gain, 0 where it is off ([`RulePath::value`]), in the order of [`PathId::ALL`].
    gains: PerPath<f64>,
    /// Ends of rule 2's windows after the sender's touchdown (ipsilateral, contralateral), s.
    rule2_ends: [f64; 2],
    /// The stretches of progress rule 3's drive rises over, 1 − onset (at least 1e-9):
    /// ipsilateral, contralateral.
    rule3_spans: [f64; 2],
}

/// A rule path is said to act on its receiver while its shift exceeds this, mm (what the
/// plots and the 3D view show as acting).
pub const ACTING_SHIFT: f64 = 0.05;

/// One of the seven rule paths: Cruse's rules 1 to 4, and for rules 1 to 3 the path to the
/// other leg of the segment (contralateral). The short keys name them in links, the CLI and
/// the page: a rule's number, `c` for its contralateral path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(into = "usize", try_from = "usize")]
pub enum PathId {
    Rule1,
    Rule1Contra,
    Rule2,
    Rule2Contra,
    Rule3,
    Rule3Contra,
    Rule4,
}

impl PathId {
    /// How many rule paths there are.
    pub const COUNT: usize = 7;
    /// Every rule path, in the order of their index (arrays over paths use it).
    pub const ALL: [PathId; PathId::COUNT] = [
        PathId::Rule1,
        PathId::Rule1Contra,
        PathId::Rule2,
        PathId::Rule2Contra,
        PathId::Rule3,
        PathId::Rule3Contra,
        PathId::Rule4,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    /// The short key: `1`, `1c`, `2`, `2c`, `3`, `3c`, `4`.
    pub fn key(self) -> &'static str {
        ["1", "1c", "2", "2c", "3", "3c", "4"][self.index()]
    }

    /// The field of [`Coordination`] that holds the path (and its name in scenario files).
    pub fn field(self) -> &'static str {
        [
            "rule1",
            "rule1_contra",
            "rule2_ipsi",
            "rule2_contra",
            "rule3_ipsi",
            "rule3_contra",
            "rule4",
        ][self.index()]
    }

    /// The path's name in words: "rule 1 contralateral".
    pub fn label(self) -> &'static str {
        [
            "rule 1",
            "rule 1 contralateral",
            "rule 2",
            "rule 2 contralateral",
            "rule 3",
            "rule 3 contralateral",
            "rule 4",
        ][self.index()]
    }

    /// What the path does, as the page's switches say it after the rule's number.
    pub fn role(self) -> &'static str {
        [
            "inhibition, ipsilateral",
            "contralateral",
            "excitation, ipsilateral",
            "contralateral",
            "position, ipsilateral",
            "contralateral",
            "targeting",
        ][self.index()]
    }

    /// The rule's number, 1 to 4.
    pub fn rule(self) -> u8 {
        [1, 1, 2, 2, 3, 3, 4][self.index()]
    }

    /// True for the paths to the other leg of the segment.
    pub fn contralateral(self) -> bool {
        matches!(
            self,
            PathId::Rule1Contra | PathId::Rule2Contra | PathId::Rule3Contra
        )
    }

    /// The path with short key `key`.
    pub fn parse(key: &str) -> Option<PathId> {
        PathId::ALL.into_iter().find(|p| p.key() == key)
    }

    /// The short keys, for messages: `1 1c 2 2c 3 3c 4`.
    pub fn keys_text() -> String {
        PathId::ALL.map(PathId::key).join(" ")
    }
}

impl From<PathId> for usize {
    fn from(p: PathId) -> usize {
        p.index()
    }
}

impl TryFrom<usize> for PathId {
    type Error = String;
    fn try_from(i: usize) -> Result<PathId, String> {
        PathId::ALL
            .get(i)
            .copied()
            .ok_or_else(|| format!("no rule path {i} (an index below {})", PathId::COUNT))
    }
}

impl std::fmt::Display for PathId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// A value per rule path, in the order of [`PathId::ALL`].
pub type PerPath<T> = [T; PathId::COUNT];

/// The short keys of the paths marked in `paths`.
pub fn path_keys(paths: PerPath<bool>) -> Vec<&'static str> {
    PathId::ALL
        .into_iter()
        .filter(|p| paths[p.index()])
        .map(PathId::key)
        .collect()
}

impl Coordination {
    /// The rule paths, in the order of [`PathId::ALL`].
    pub fn paths(&self) -> PerPath<&RulePath> {
        [
            &self.rule1,
            &self.rule1_contra,
            &self.rule2_ipsi,
            &self.rule2_contra,
            &self.rule3_ipsi,
            &self.rule3_contra,
            &self.rule4,
        ]
    }

    /// The rule paths, mutable, in the order of [`PathId::ALL`].
    pub fn paths_mut(&mut self) -> PerPath<&mut RulePath> {
        [
            &mut self.rule1,
            &mut self.rule1_contra,
            &mut self.rule2_ipsi,
            &mut self.rule2_contra,
            &mut self.rule3_ipsi,
            &mut self.rule3_contra,
            &mut self.rule4,
        ]
    }

    /// The rule path `path`.
    pub fn path_mut(&mut self, path: PathId) -> &mut RulePath {
        let [a, b, c, d, e, f, g] = self.paths_mut();
        match path {
            PathId::Rule1 => a,
            PathId::Rule1Contra => b,
            PathId::Rule2 => c,
            PathId::Rule2Contra => d,
            PathId::Rule3 => e,
            PathId::Rule3Contra => f,
            PathId::Rule4 => g,
        }
    }

    /// The rule path `path`.
    pub fn path(&self, path: PathId) -> &RulePath {
        self.paths()[path.index()]
    }

    /// Switches rules on or off as a set: `rules` lists the rule numbers to keep on. The extra
    /// path `1c` is switched off with rule 1 but never on by this.
    pub fn enable_only(&mut self, rules: &[u8]) {
        let on = |n: u8| rules.contains(&n);
        self.rule1.enabled = on(1);
        self.rule1_contra.enabled &= on(1);
        self.rule2_ipsi.enabled = on(2);
        self.rule2_contra.enabled = on(2);
        self.rule3_ipsi.enabled = on(3);
        self.rule3_contra.enabled = on(3);
        self.rule4.enabled = on(4);
    }

    /// The onset of rule 3 at walking speed `v`.
    pub fn rule3_onset(&self, v: f64) -> f64 {
        let f = (v / self.fast_speed).clamp(0.0, 1.0);
        self.rule3_onset_slow + (self.rule3_onset_fast - self.rule3_onset_slow) * f
    }

    /// The start of contralateral rule 2's excitation at walking speed `v`, s.
    pub fn rule2_contra_delay(&self, v: f64) -> f64 {
        let later = self.rule2_contra_lag * (1.0 / max(v, 1e-3) - 1.0 / self.rule2_contra_from);
        self.rule2_delay + later.clamp(0.0, 1.0)
    }

    /// The parts of the rules that are the same for every receiver at walking speed `v`.
    pub fn at_speed(&self, v: f64) -> AtSpeed {
        self.with(self.rule3_onset(v), self.rule2_contra_delay(v))
    }

    /// [`AtSpeed`] with these values of ipsilateral rule 3's onset and contralateral rule 2's
    /// delay.
    fn with(&self, rule3_onset: f64, rule2_contra_delay: f64) -> AtSpeed {
        let span = |onset: f64| max(1.0 - onset, 1e-9);
        AtSpeed {
            rule3_onset,
            rule2_contra_delay,
            gains: self.paths().map(RulePath::value),
            rule2_ends: [
                self.rule2_delay + self.rule2_duration,
                rule2_contra_delay + self.rule2_duration,
            ],
            rule3_spans: [span(rule3_onset), span(self.rule3_contra_onset)],
        }
    }

    /// The receiver's shifted thresholds (thAEP, thPEP), from its plan and its neighbours'
    /// signals; `shifts` gets each rule path's share of the shift in mm, in the order of
    /// [`PathId::ALL`] (rule 4: its shift of thAEP; the others: of thPEP, before the L/6 limit).
    /// `at` is this coordination's [`Coordination::at_speed`] (it carries the paths' gains).
    pub fn thresholds(
        &self,
        receiver: usize,
        plan: &StepPlan,
        neighbours: &Neighbours,
        signals: &[Signal; 6],
        at: &AtSpeed,
        shifts: &mut PerPath<f64>,
    ) -> (f64, f64) {
        let l = plan.length();
        let g = &at.gains;
        let out = shifts;
        let mut shifts = [0.0; PathId::COUNT];
        // The senders of a bit mask, lowest first (a plain loop: this is the hot path).
        let mut mask = neighbours.caudal[receiver];
        while mask != 0 {
            let sig = &signals[mask.trailing_zeros() as usize];
            mask &= mask - 1;
            shifts[0] -= g[0] * l * self.rule1_inhibition(sig);
            shifts[2] += g[2] * l * rule2_window(sig, self.rule2_delay, at.rule2_ends[0]);
        }
        // Contralateral rule 1 (off by default: not the paper's path) only where it is on: off,
        // its terms are 0 · l · inhibition = +0, which leave its shift at +0.
        if g[1] != 0.0 {
            let mut mask = neighbours.contra[receiver];
            while mask != 0 {
                let sig = &signals[mask.trailing_zeros() as usize];
                mask &= mask - 1;
                shifts[1] -= g[1] * l * self.rule1_inhibition(sig);
            }
        }
        let mut mask = neighbours.contra[receiver];
        while mask != 0 {
            let sig = &signals[mask.trailing_zeros() as usize];
            mask &= mask - 1;
            shifts[3] += g[3] * l * rule2_window(sig, at.rule2_contra_delay, at.rule2_ends[1]);
            shifts[5] += g[5] * l * rule3_drive(sig, self.rule3_contra_onset, at.rule3_spans[1]);
        }
        let mut mask = neighbours.rostral[receiver];
        while mask != 0 {
            let sender = mask.trailing_zeros() as usize;
            let sig = &signals[sender];
            mask &= mask - 1;
            shifts[4] += g[4] * l * rule3_drive(sig, at.rule3_onset, at.rule3_spans[0]);
            // Rule 4, targeting: aim where the rostral leg stands, or last stood.
            if neighbours.targets[receiver] & (1 << sender) != 0 {
                shifts[6] = (g[6] * (sig.foothold - sig.pep)).clamp(-l / 4.0, l / 4.0);
            }
        }
        let pep_shift: f64 = shifts[..6].iter().sum();
        let aep = plan.aep + shifts[6];
        let pep = min(plan.pep + pep_shift, aep - self.min_stance * l);
        *out = shifts;
        (aep, pep)
    }

    /// Rule 1's inhibition from a sender: 1 during its return stroke, decaying linearly to 0
    /// over the tail after its touchdown.
    fn rule1_inhibition(&self, sig: &Signal) -> f64 {
        if sig.swinging {
            1.0
        } else if sig.since_touchdown < self.rule1_tail {
            1.0 - sig.since_touchdown / self.rule1_tail
        } else {
            0.0
        }
    }
}

/// 1 inside rule 2's excitation window after the sender's touchdown, from `delay` to `end`,
/// else 0.
fn rule2_window(sig: &Signal, delay: f64, end: f64) -> f64 {
    let t = sig.since_touchdown;
    if !sig.swinging && t >= delay && t < end {
        1.0
    } else {
        0.0
    }
}

/// A leg's progress through its power stroke at tarsus x: 0 at its thAEP as now in force, 1 at
/// the end of the stroke, clamped to [0, 1]. The end is the further back of its thPEP as the
/// rules have now shifted it and `last_pep`, where it lifted off at the end of its last power
/// stroke (+∞ before its first lift-off: then the thPEP alone).
///
/// Rule 3 reads it: its drive reaches the rule's gain as the sender comes to the end of the
/// power strokes it is actually making (the paper, section 2; Dean 1991b; Dürr 2005). The
/// memory of one step is a model choice; the forms tried and the seeds it was chosen and
/// checked on are in docs/tuning.md ("Rule 3's progress").
pub fn stance_progress(x: f64, th_aep: f64, th_pep: f64, last_pep: f64) -> f64 {
    // The further back of the two (`last_pep` is never NaN): a plain select, cheaper than
    // `min`'s NaN test in the hot loop.
    let end = if last_pep < th_pep { last_pep } else { th_pep };
    let span = th_aep - end;
    if span > 0.0 {
        ((th_aep - x) / span).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// Rule 3's drive from a sender, graded with its position (Dean's model): 0 until its power
/// stroke has progressed past the onset, then rising linearly to 1 at its thPEP (`span`:
/// 1 − onset, at least 1e-9).
fn rule3_drive(sig: &Signal, onset: f64, span: f64) -> f64 {
    if sig.swinging {
        0.0
    } else {
        ((sig.progress - onset) / span).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Rule 3's onset `onset`, contralateral rule 2 as ipsilateral.
    fn at(onset: f64) -> AtSpeed {
        let c = Coordination::default();
        c.with(onset, c.rule2_delay)
    }

    /// The shifted thresholds of L2 and its rule paths' shifts.
    fn thresholds(
        c: &Coordination,
        plan: &StepPlan,
        n: &Neighbours,
        s: &[Signal; 6],
        at: &AtSpeed,
    ) -> (f64, f64, PerPath<f64>) {
        let mut shifts = [f64::NAN; PathId::COUNT];
        let (aep, pep) = c.thresholds(LegId::L2.index(), plan, n, s, at, &mut shifts);
        (aep, pep, shifts)
    }

    fn standing(x: f64) -> Signal {
        Signal {
            swinging: false,
            since_touchdown: 1.0,
            progress: 0.5,
            pep: -8.0,
            foothold: x,
        }
    }

    #[test]
    fn rule1_inhibits_while_the_caudal_leg_swings() {
        let c = Coordination::default();
        let n = Neighbours::new(&c.graph);
        let plan = StepPlan {
            lateral: 15.0,
            aep: 8.0,
            pep: -8.0,
        };
        let mut s = [standing(0.0); 6];
        let (_, pep_free, _) = thresholds(&c, &plan, &n, &s, &at(0.9));
        s[LegId::L3.index()].swinging = true;
        let (_, pep_inhibited, _) = thresholds(&c, &plan, &n, &s, &at(0.9));
        assert!(pep_inhibited < pep_free - 10.0);
        let mut off = c.clone();
        off.rule1.enabled = false;
        let at_off = off.with(0.9, off.rule2_delay);
        let (_, pep_off, _) = thresholds(&off, &plan, &n, &s, &at_off);
        assert_eq!(pep_off, pep_free);
    }

    #[test]
    fn rule2_excites_after_touchdown_and_thpep_stays_behind_thaep() {
        let c = Coordination::default();
        let n = Neighbours::new(&c.graph);
        let plan = StepPlan {
            lateral: 15.0,
            aep: 8.0,
            pep: -8.0,
        };
        let mut s = [standing(0.0); 6];
        s[LegId::L3.index()].since_touchdown = 0.02;
        s[LegId::R2.index()].since_touchdown = 0.02;
        s[LegId::R2.index()].progress = 1.0;
        let (aep, pep, _) = thresholds(&c, &plan, &n, &s, &at(0.5));
        assert!(pep > plan.pep);
        assert!(pep <= aep - plan.length() / 6.0 + 1e-12);
    }

    #[test]
    fn rule3_grows_with_the_senders_progress_and_rule4_aims_at_the_last_foothold() {
        let c = Coordination::default();
        let n = Neighbours::new(&c.graph);
        let plan = StepPlan {
            lateral: 15.0,
            aep: 8.0,
            pep: -8.0,
        };
        let shift3 = |progress: f64| {
            let mut s = [standing(0.0); 6];
            s[LegId::L1.index()].progress = progress;
            thresholds(&c, &plan, &n, &s, &at(0.4)).2[4]
        };
        assert_eq!(shift3(0.3), 0.0, "nothing before the onset");
        assert!(0.0 < shift3(0.6) && shift3(0.6) < shift3(0.9), "graded");
        let full = c.rule3_ipsi.gain * plan.length();
        assert!(
            (shift3(1.0) - full).abs() < 1e-9,
            "the gain at the sender's thPEP"
        );
        // Rule 4 while the sender swings: the target stays where it last stood.
        let mut s = [standing(0.0); 6];
        s[LegId::L1.index()].foothold = -4.0;
        let standing_shift = thresholds(&c, &plan, &n, &s, &at(0.4)).2[6];
        s[LegId::L1.index()].swinging = true;
        let swinging_shift = thresholds(&c, &plan, &n, &s, &at(0.4)).2[6];
        assert_eq!(standing_shift, swinging_shift);
        assert!((standing_shift - c.rule4.gain * 4.0).abs() < 1e-9);
    }

    #[test]
    fn the_papers_paths_are_on_and_rule1_contralateral_is_off() {
        let c = Coordination::default();
        for (path, p) in PathId::ALL.into_iter().zip(c.paths()) {
            assert_eq!(p.enabled, path != PathId::Rule1Contra, "{path}");
        }
    }
}
