//! Fig. 4b, arbitrary start: from random leg positions, and from the hard case of
//! contralateral neighbours at the same x, normal coordination and the default run's step
//! pattern (or its mirror) return after a few steps, at every 5 mm/s of the speed range
//! (5–100 mm/s): for nearly every start within five steps and three periods, for every start
//! a few periods later (see `PATTERN_ONE_IN`).
//!
//! Seeds: the random starts use seeds 0–49 and the contralateral-equal starts 0–9 at each
//! speed; the gains were tuned on other seeds (see `Coordination`'s documentation and
//! `tune_on_other_seeds`).

use carausius_sim::scenario::SPEED_RANGE;
use carausius_sim::{LegId, StartPosture, Trace, metrics};
use carausius_tests::*;

/// Random starts per speed (two speeds per 10 mm/s band: 100 per band).
const RANDOM_STARTS: u64 = 50;
/// Contralateral-equal starts per speed.
const EQUAL_STARTS: u64 = 10;

/// Why a start did not come back to normal coordination.
#[derive(Debug)]
enum Failure {
    /// Ipsilateral neighbours swung together, support was lost, or a leg made fewer than
    /// five steps, to the end of the run: a lasting abnormal coordination (an abnormal
    /// attractor).
    Lasting(String),
    /// Ipsilateral neighbours swung together, support was lost, or a leg made fewer than
    /// five steps: abnormal coordination, in the three step periods after five steps.
    Abnormal(Errors, String),
    /// Coordination is normal but the step pattern differs from the default run's (another
    /// phase between the two sides, or a hind leg slipping a step against the front legs):
    /// the worst phase error, and what happened.
    Pattern(Errors, String),
}

/// A start's phase errors in the window against the default run's pattern or its mirror
/// image (the smaller of the two).
#[derive(Clone, Copy, Debug)]
struct Errors {
    /// The largest error of a leg's phase over the window (the circular mean of its phases in
    /// the window's cycles): the criterion.
    window: f64,
    /// The largest error of one leg in one cycle of the window: reported, not asserted.
    cycle: f64,
    /// Periods after five steps until three periods have the default pattern by `window`'s
    /// criterion (0: on time), if they do before the run ends.
    periods: Option<usize>,
    /// Each leg's phase over the window less the default pattern's (or its mirror's, the
    /// nearer), in (−0.5, 0.5]: what kind of pattern a late start is in (see [`kind`]).
    offsets: [f64; 6],
}

/// What kind of pattern a start with these phase offsets is in: the legs more than 0.1 off,
/// with their signed offsets, and a name for the common kinds: the right side as a whole
/// shifted against the left ("sides"), one leg alone off ("one leg"), or every offset within
/// 0.15 ("near the bound").
fn kind(offsets: &[f64; 6]) -> String {
    let off: Vec<String> = LegId::ALL
        .into_iter()
        .filter(|l| offsets[l.index()].abs() > 0.1)
        .map(|l| format!("{l:?} {:+.2}", offsets[l.index()]))
        .collect();
    let [_, l2, l3, r1, r2, r3] = *offsets;
    let name = if offsets.iter().all(|d| d.abs() <= 0.15) {
        "near the bound"
    } else if l2.abs() <= 0.1 && l3.abs() <= 0.1 && (r2 - r1).abs() <= 0.1 && (r3 - r1).abs() <= 0.1
    {
        "sides"
    } else if off.len() == 1 {
        "one leg"
    } else {
        "other"
    };
    format!("{name}: {}", off.join(", "))
}

/// The check: after the three step periods that follow five steps of every leg, to the end
/// of the run, ipsilateral neighbours never swing together and support holds (else
/// `Lasting`); once every leg has made five steps, and over the three step periods after
/// that (the window), the same (else `Abnormal`); and each leg's phase over the window lies
/// within 0.1 of the default run's pattern or of its mirror image (else `Pattern`).
///
/// "Each leg's phase over the window" is the circular mean of its phases in the window's
/// three cycles, not each cycle's phase: with step-to-step variability (on by default) the
/// default start itself strays past 0.1 in single cycles. On the tuning seeds 4000–4059,
/// 5000–5059 and 6000–6059 (default start, every 5 mm/s, against the pattern of the
/// scenario's default seed), 16 of 3,600 default starts have a cycle past 0.1 in this very
/// window (0.335 at 5 mm/s, seed 4058; up to 3 of 60 at 10 mm/s) and, six periods later,
/// up to 10 of 60 at 10–20 mm/s; the window mean passes 0.1 for 3 of 3,600. A per-cycle
/// criterion measures that noise, not recovery. For the same reason the pattern is that of
/// the default start with the same seed (`normal`): the seed draws each leg's own step
/// length as well as the start. Both criteria are reported.
///
/// On success, and with `Pattern` and `Abnormal`, the phase errors.
fn recovers(trace: &Trace, normal: &[f64; 6]) -> Result<Errors, Failure> {
    let lasting = |m: &str| Failure::Lasting(m.to_string());
    let settled = after_steps(trace, 5).ok_or(lasting("fewer than five steps"))?;
    let lifts = metrics::lift_offs(trace);
    let reference = &lifts[metrics::REFERENCE_LEG.index()];
    let first = reference
        .iter()
        .position(|&t| t >= settled)
        .ok_or(lasting("no cycle"))?;
    let end = *reference
        .get(first + 3)
        .ok_or(lasting("fewer than three cycles after five steps"))?;
    let cycles = metrics::phases_per_cycle(trace, settled);
    let mirror = mirrored(normal);
    // Each leg's phase over three periods from cycle `k` on: the circular mean of its phases
    // in those cycles; the largest error against the default pattern and against its mirror.
    // Each leg's signed offset over three periods from cycle `k` on, against `sig`.
    let offsets = |k: usize, sig: &[f64; 6]| {
        let w = cycles.get(k..k + 3)?;
        Some(LegId::ALL.map(|leg| {
            metrics::circular_mean(w.iter().filter_map(|(_, row)| row[leg.index()]))
                .map_or(0.5, |p| {
                    0.5 - (0.5 - (p - sig[leg.index()])).rem_euclid(1.0)
                })
        }))
    };
    let largest = |d: [f64; 6]| d.iter().map(|d| d.abs()).fold(0.0, f64::max);
    let over_window =
        |k: usize| Some((largest(offsets(k, normal)?), largest(offsets(k, &mirror)?)));
    let per_cycle = |sig: &[f64; 6]| {
        cycles[..3.min(cycles.len())]
            .iter()
            .flat_map(|(_, row)| {
                row.iter()
                    .zip(sig)
                    .filter_map(|(p, s)| p.map(|p| metrics::phase_distance(p, *s)))
            })
            .fold(0.0, f64::max)
    };
    let (direct, mirrored) = over_window(0).ok_or(lasting("fewer than three cycles"))?;
    let error = Errors {
        offsets: offsets(0, if direct <= mirrored { normal } else { &mirror })
            .ok_or(lasting("fewer than three cycles"))?,
        window: direct.min(mirrored),
        cycle: per_cycle(normal).min(per_cycle(&mirror)),
        periods: (0..)
            .map_while(over_window)
            .position(|(d, m)| d.min(m) <= 0.1),
    };
    let swings = metrics::swings(trace);
    let later = metrics::ipsilateral_overlaps(&swings, end);
    if later > 0 {
        return Err(Failure::Lasting(format!(
            "{later} ipsilateral overlaps after {end:.2} s"
        )));
    }
    if let Some(x) = trace.samples.iter().find(|x| x.t >= end && !x.supported) {
        return Err(Failure::Lasting(format!("support lost at {:.2} s", x.t)));
    }
    let overlaps = metrics::ipsilateral_overlaps(&swings, settled) - later;
    if overlaps > 0 {
        return Err(Failure::Abnormal(
            error,
            format!("{overlaps} ipsilateral overlaps after {settled:.2} s"),
        ));
    }
    if let Some(x) = trace
        .samples
        .iter()
        .find(|x| x.t >= settled && x.t < end && !x.supported)
    {
        return Err(Failure::Abnormal(
            error,
            format!("support lost at {:.2} s", x.t),
        ));
    }
    if error.window > 0.1 {
        return Err(Failure::Pattern(
            error,
            format!("phase error {direct:.3} (mirror {mirrored:.3}) after {settled:.2} s"),
        ));
    }
    Ok(error)
}

/// Every start at one speed: (start, seed, outcome).
fn outcomes(speed: f64) -> Vec<(StartPosture, u64, Result<Errors, Failure>)> {
    outcomes_from(walk(speed, 40.0), 0)
}

/// Every start from scenario `base`, with the seeds counted from `first_seed`.
fn outcomes_from(
    base: carausius_sim::Scenario,
    first_seed: u64,
) -> Vec<(StartPosture, u64, Result<Errors, Failure>)> {
    let seeds = |n: u64| first_seed..first_seed + n;
    let starts = seeds(RANDOM_STARTS)
        .map(|seed| (StartPosture::Random, seed))
        .chain(seeds(EQUAL_STARTS).map(|seed| (StartPosture::ContralateralEqual, seed)));
    outcomes_of(base, first_seed, starts)
}

/// These starts (posture, seed; the seeds within `RANDOM_STARTS` of `first_seed`) from
/// scenario `base`.
fn outcomes_of(
    base: carausius_sim::Scenario,
    first_seed: u64,
    starts: impl Iterator<Item = (StartPosture, u64)>,
) -> Vec<(StartPosture, u64, Result<Errors, Failure>)> {
    // The default run of the same legs: the seed draws each leg's own step length and its
    // step-to-step scatter as well as the start, so each start is held against the default
    // start with its own seed.
    let normals: Vec<[f64; 6]> = (first_seed..first_seed + RANDOM_STARTS.max(EQUAL_STARTS))
        .map(|seed| {
            let mut s = base.clone();
            s.seed = seed;
            signature(&record(&s), 15.0)
        })
        .collect();
    starts
        .map(|(start, seed)| {
            let s = start_scenario(&base, &start, seed);
            let r = recovers(&record(&s), &normals[(seed - first_seed) as usize]);
            (start, seed, r)
        })
        .collect()
}

/// The run of one start: `base` from `start` with `seed`, long enough for five steps of the
/// slowest start, the three periods after and `LATE_PERIODS` more (a period is about a step
/// length's stance plus a return stroke).
fn start_scenario(
    base: &carausius_sim::Scenario,
    start: &StartPosture,
    seed: u64,
) -> carausius_sim::Scenario {
    let mut s = base.clone();
    s.duration = 18.0 * (16.0 / base.speed + 0.12) + 2.0;
    s.start = start.clone();
    s.seed = seed;
    s
}

/// One row of phases (of `LegId::ALL`, relative to the reference leg), as text; `-` where a
/// leg did not lift off in the cycle, and two phases where it lifted twice.
fn phase_row(row: impl Iterator<Item = String>) -> String {
    LegId::ALL
        .into_iter()
        .zip(row)
        .map(|(l, p)| format!("{l:?} {p:>4}"))
        .collect::<Vec<_>>()
        .join("  ")
}

/// A start's step pattern, for `tune_on_other_seeds`: the default run's phases (`normal`),
/// then each cycle of the reference leg from the start on, every lift-off of every leg in it
/// as a phase, with the cycle in which every leg has made five steps marked.
fn step_pattern(s: &carausius_sim::Scenario, normal: &[f64; 6]) -> String {
    let trace = record(s);
    let settled = after_steps(&trace, 5).unwrap_or(f64::INFINITY);
    let lifts = metrics::lift_offs(&trace);
    let reference = &lifts[metrics::REFERENCE_LEG.index()];
    let mut out = format!(
        "      default   {}\n",
        phase_row(normal.iter().map(|p| format!("{p:.2}")))
    );
    for w in reference.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let row = lifts.iter().map(|l| {
            let p: Vec<String> = l
                .iter()
                .filter(|&&t| t >= t0 && t < t1)
                .map(|t| format!("{:.2}", (t - t0) / (t1 - t0)))
                .collect();
            if p.is_empty() {
                "-".into()
            } else {
                p.join(" ")
            }
        });
        let mark = if t0 < settled && settled <= t1 {
            '>'
        } else {
            ' '
        };
        out += &format!("    {mark} {t0:6.2} s  {}\n", phase_row(row));
    }
    out
}

/// Every 5 mm/s of the range at which the insect walks (from 5 mm/s).
fn speeds() -> impl Iterator<Item = f64> {
    (1..)
        .map(|k| 5.0 * k as f64)
        .take_while(|v| *v <= SPEED_RANGE.1)
}

/// No start may end in a lasting abnormal coordination (`Failure::Lasting`: no abnormal
/// attractor anywhere), none may be abnormal in the window (ipsilateral neighbours swinging
/// together once, or support lost), every start has the default pattern by `LATE_PERIODS`
/// periods after the window at the latest, and at most one in this many may not yet have the
/// default pattern in the window.
///
/// So the "within five steps and over the three periods after them, for every start"
/// is met for the coordination (no abnormal start) but not quite for the step pattern; these
/// are the figures. Now, with rule 3 reading the sender's progress against the further back
/// of its thPEP and its last lift-off (`coordination::stance_progress`): on the tuning seeds
/// 16000–23059 (9,600 starts, eight sets) 12 with another pattern in the window, none
/// abnormal, the latest 3 periods late, at worst 4 of a set's 1,200 (16000–16059: 0,
/// 17000: 4, 18000: 0, 19000: 2, 20000: 1, 21000: 1, 22000: 3, 23000: 1; the form chosen on
/// 20000–21059, checked on 22000–22059 and 19000–19059, the table there; the default before
/// had 42 on these sets, 4 of them abnormal, one of those lasting, and random 20034 at 30 mm/s
/// walking front leg first to the end of the run); 8 of the 12 at 5 mm/s, most near
/// the bound (one hind leg 0.10–0.18 off). This bound, one in 300, is that worst set's rate; it was one
/// in 200 before (the worst set then 6 of 1,200). The test seeds, run once: 2 of 1,200 (random
/// 12 and 20 at 5 mm/s, 1 period late), none abnormal, 6 with a cycle past 0.1. At 5 mm/s that is the criteria's own floor: the default start
/// itself, held to the same criteria (`tune_on_other_seeds` with
/// `CARAUSIUS_TUNE_DEFAULT_STARTS`, 50 seeds per speed on 17000 and 20000–23000), fails them 5
/// times in 5,000, all at 5 mm/s (5 of 250, up to 3 periods late; the step-to-step variability
/// alone carries a leg's phase over three periods past 0.1), and the random and
/// contralateral-equal starts at 5 mm/s of the same sets 6 of 300: the same rate. The history
/// follows.
///
/// Since contralateral rule 3's drive grows over the sender's whole power
/// stroke (`Coordination::rule3_contra_onset` 0, chosen on the tuning seeds 12000–15059 as
/// in `tune_on_other_seeds`, 4,800 starts), there: 15 starts with another pattern in the
/// window, none abnormal, the latest 5 periods late (at worst 6 of one set's 1,200, and
/// 57 of 60 back at one speed). Eight of the 15 are near the bound (window errors
/// 0.10–0.15); the others (`kind`): the two hind legs a step off against their sides while
/// still alternating with each other (3: L3 and R3 −0.11 to −0.34 at 40–65 mm/s), the
/// middle and hind legs behind the front legs (60 mm/s), the left middle and hind legs
/// behind (2, at 5 mm/s), once the right side against the left (35 mm/s). The test seeds, run once with
/// that default: 1 with another pattern of 1,200 (random 14 at 50 mm/s, both hind legs a step
/// off, 5 periods late), none abnormal, 4 with a cycle past 0.1.
///
/// Before, with its onset at 0.14 (from the first random search): on the same tuning seeds
/// 37 with another pattern, most often the right side as a whole 0.11–0.29 of a cycle
/// against the left, and one lasting abnormal (contralateral-equal 15004 at 30 mm/s), the
/// latest 10 periods late (random 14041 at 45 mm/s, hind legs); on the older tuning seeds
/// (4000–6059, 7000–10059) 34 of 8,400 with another pattern and one abnormal (7029 at
/// 30 mm/s: L2 lifted 11 ms before L1 touched down, its thPEP shifted forward by ipsilateral
/// rule 2 and contralateral rule 3, the load condition passing it); on the test seeds 7 and 1
/// abnormal (random 43 at 30 mm/s), at worst 4 periods late, 16 with a cycle past 0.1; and
/// these tolerances were one abnormal start in 1,000 and one late in 100.
///
/// Earlier, on 4000–6059 (60 starts per speed and set, 3,600 in all), back to the default
/// pattern within 0.1 in every cycle: before rule 3 came to read the sender's progress
/// through the stance it is actually making (`coordination::stance_progress`), with its slow
/// onset at 0.6 reaching 0.29 at 80 mm/s (`Coordination::rule3_onset_slow`, `fast_speed`),
/// and before the default start posture was read afresh off the model's own walk
/// (`DEFAULT_START`); then with those; and with the load condition of lift-off (`LoadGate`,
/// its margin 1.5 mm chosen here: 0.5 mm left 2 abnormal starts, 1.0 mm 1, 1.5 mm none):
///
/// | mm/s | 5 | 10 | 15 | 20 | 25–50 | 55–100 |
/// |---|---|---|---|---|---|---|
/// | before, of 180 | 2 | 0 | 125 | 171 | 174–180 | 174–180 |
/// | rule 3 and start, of 180 | 180 | 170 | 176 | 172 | 173–178 | 176–180 |
/// | load condition, of 180 | 179 | 171 | 178 | 171 | 174–177 | 179–180 |
///
/// Before, below 20 mm/s no start (not even the default) kept one step pattern: the hind legs
/// ran on to their own thPEP and slipped a step against the others now and then. Abnormal
/// starts then: 17 of 3,600 before, 9 with rule 3 and the start (two lasting), none with the
/// load condition.
///
/// One in 200: the worst tuning set's rate (6 of 1,200, 13000–13059), chosen with the
/// test seeds' count (1 of 1,200) in view.
///
/// On fresh seeds 16000–18059 (3,600 starts, same default): 10 with another pattern (9 of
/// them in 16000–16059), and one lasting (random 18034 at 35 mm/s), so the strict checks
/// here can fail on seeds nobody has looked at. In the longest of them (random 16038 at
/// 30 mm/s, 6 periods late; 18034; 16008 at 35 mm/s; the first periods of
/// contralateral-equal 17003 at 30 mm/s), a side steps front leg first: the middle leg
/// lifts just after the front leg touches down, and the hind leg 0.1 of a cycle before the
/// front leg (L1 0, L2 0.2–0.3, L3 0.8–0.9, against the default's L1 0, L2 0.74–0.76,
/// L3 0.48–0.54). In 18034 that lasts 6 s and ends in one ipsilateral overlap. The step
/// patterns show it (`tune_on_other_seeds` with `CARAUSIUS_TUNE_FAILURES=steps`).
///
/// Tried on 16000–17059 (2,400 starts; the default: 10 with another pattern, none
/// abnormal), one change each (another pattern, abnormal of which lasting):
/// - a factor on contralateral rules 2 and 3 by the receiver's segment (a trial field, not
///   kept; neuroWalknet's settings make them three times as strong between the hind legs
///   as between the front legs, and Dürr 2005 measured the weakest contralateral coupling
///   between the middle legs): hind 1.5: 29, 2 (1); front 0.7: 27, 5 (2); middle 0.7: 21;
///   hind 0.7: 34; front 1.3: 27, 1;
/// - ipsilateral rule 3's onset: slow 0.55 or 0.65, fast 0.25 or 0.33, `fast_speed` 70: 13
///   each; `fast_speed` 90: 11;
/// - rule 2's duration 0.12 s: 7, 1 (1) (and on 18000–18059 none; the default there: one
///   lasting); 0.15 s: 12, 1 (1);
/// - ipsilateral rule 2 0.35: 14, 3 (2); ipsilateral rule 3 1.1: 7, 6 (5); 1.4: 14, 1;
/// - contralateral rule 2's lag 6 mm: 24, 2 (2); 10 mm: 7, 2.
///
/// None had fewer starts with another pattern and none abnormal.
const PATTERN_ONE_IN: u64 = 300;

/// See `PATTERN_ONE_IN`: the latest of the tuning seeds 16000–23059 with the present default
/// (3 periods, at 5 and 10 mm/s in 17000–17059 and at 5 mm/s in 20000–20059); the test seeds'
/// latest is 1. It was 5 before: the latest of the tuning seeds 12000–15059 (random 15041 at
/// 5 mm/s) with the default then, as of the test seeds (random 14 at 50 mm/s).
const LATE_PERIODS: usize = 3;

/// At every speed at least this fraction of the starts has the default pattern in the
/// window (tuning seeds 16000–23059: at worst 57 of 60, at 5 mm/s; test seeds: 58 of 60,
/// at 5 mm/s).
const BACK_AT_EVERY_SPEED: f64 = 0.95;

#[test]
fn random_and_contralateral_equal_starts_recover_at_every_5_mm_per_s() {
    let mut lasting = Vec::new();
    let mut abnormal = Vec::new();
    let mut pattern = Vec::new();
    let mut late = Vec::new();
    // Starts by the periods they came late to the default pattern (the last: later still).
    let mut periods = [0; LATE_PERIODS + 2];
    let mut cycle_past = 0;
    for v in speeds() {
        let all = outcomes(v);
        let bad = all.iter().filter(|o| o.2.is_err()).count();
        let back = all.len() - bad;
        eprintln!(
            "{v:5} mm/s: {back} of {} starts back to the default pattern; worst phase error {:.3}",
            all.len(),
            worst_phase_error(&all)
        );
        assert!(
            back as f64 >= BACK_AT_EVERY_SPEED * all.len() as f64,
            "{v} mm/s: {back} of {} back",
            all.len()
        );
        for (start, seed, r) in all {
            let at = format!("{v} mm/s, {start:?} start, seed {seed}");
            let errors = match &r {
                Ok(e) | Err(Failure::Pattern(e, _) | Failure::Abnormal(e, _)) => Some(*e),
                Err(Failure::Lasting(_)) => None,
            };
            if let Some(e) = errors {
                cycle_past += usize::from(e.cycle > 0.1);
                let k = e
                    .periods
                    .map_or(LATE_PERIODS + 1, |k| k.min(LATE_PERIODS + 1));
                periods[k] += 1;
                if k > LATE_PERIODS {
                    late.push(format!("{at}: {:?} periods late", e.periods));
                }
            }
            match r {
                Err(Failure::Lasting(e)) => lasting.push(format!("{at}: {e}")),
                Err(Failure::Abnormal(_, e)) => abnormal.push(format!("{at}: {e}")),
                Err(Failure::Pattern(e, m)) => {
                    pattern.push(format!("{at}: {m}; {}", kind(&e.offsets)));
                }
                Ok(_) => {}
            }
        }
    }
    let total = speeds().count() as u64 * (RANDOM_STARTS + EQUAL_STARTS);
    assert!(
        lasting.is_empty(),
        "a lasting abnormal coordination:\n{}",
        lasting.join("\n")
    );
    eprintln!(
        "abnormal after {} of {total} starts:\n{}",
        abnormal.len(),
        abnormal.join("\n")
    );
    eprintln!(
        "another pattern after {} of {total} starts:\n{}",
        pattern.len(),
        pattern.join("\n")
    );
    eprintln!("starts by periods late to the default pattern (0, 1, …, later): {periods:?}");
    eprintln!("some cycle of the window past 0.1 (not asserted): {cycle_past} of {total}");
    assert!(
        late.is_empty(),
        "later than {LATE_PERIODS} periods to the default pattern:\n{}",
        late.join("\n")
    );
    assert!(
        abnormal.is_empty(),
        "abnormal in the window:\n{}",
        abnormal.join("\n")
    );
    assert!(
        pattern.len() as u64 * PATTERN_ONE_IN <= total,
        "{}",
        pattern.join("\n")
    );
}

/// A tuning aid, not a check: the same counts on seeds from 4000 on, which no test uses, with
/// the scenario patched by the JSON object in `CARAUSIUS_TUNE` (e.g.
/// `{"coordination":{"rule3_contra":{"enabled":true,"gain":0.5}}}`) at the speeds listed in
/// `CARAUSIUS_TUNE_SPEEDS` (default 10,15,20,50,55), from seed `CARAUSIUS_TUNE_FIRST_SEED`
/// (4000 and up; default 4000). `CARAUSIUS_TUNE_FAILURES` lists each failed start, with the
/// kind of its pattern ([`kind`]); set to `steps`, also its step pattern ([`step_pattern`]:
/// each cycle's lift-offs as phases, against the default run's). Each speed's line and the
/// total also give the periods late summed over the starts (see `LATENESS_CAP`). With
/// `CARAUSIUS_TUNE_DEFAULT_STARTS` set, the starts are the default start of each seed instead.
/// Run with
/// `cargo test --release -p carausius-tests --test arbitrary_start -- --ignored --nocapture`.
#[test]
#[ignore]
fn tune_on_other_seeds() {
    let patch: serde_json::Value = std::env::var("CARAUSIUS_TUNE")
        .map(|s| serde_json::from_str(&s).expect("CARAUSIUS_TUNE is a JSON object"))
        .unwrap_or(serde_json::json!({}));
    let speeds = std::env::var("CARAUSIUS_TUNE_SPEEDS").unwrap_or("10,15,20,50,55".into());
    let (mut good, mut abnormal, mut lateness) = (0, 0, 0);
    for v in speeds
        .split(',')
        .map(|v| v.trim().parse::<f64>().expect("a speed"))
    {
        let mut base = serde_json::to_value(walk(v, 40.0)).unwrap();
        merge(&mut base, &patch);
        let base: carausius_sim::Scenario = serde_json::from_value(base).expect("a scenario");
        if std::env::var("CARAUSIUS_TUNE_VERBOSE").is_ok() {
            let sig = |s: &carausius_sim::Scenario| {
                let from = s.duration - 6.0 * (16.0 / v + 0.12);
                signature(&record(s), from)
                    .map(|p| format!("{p:.2}"))
                    .join(" ")
            };
            eprintln!("default: {}", sig(&base));
            let trace = record(&base);
            let own = signature(&trace, 15.0);
            eprintln!(
                "default run against its own pattern from 15 s: worst cycle {:.3}",
                worst_cycle_distance(&trace, 15.0, &own)
            );
            for seed in 4000..4006 {
                let mut s = base.clone();
                s.seed = seed;
                let t = record(&s);
                eprintln!(
                    "default start, seed {seed}: worst cycle {:.3} from 15 s, R1 phase {:.2}",
                    worst_cycle_distance(&t, 15.0, &own).min(worst_cycle_distance(
                        &t,
                        15.0,
                        &mirrored(&own)
                    )),
                    signature(&t, 15.0)[LegId::R1.index()]
                );
            }
            for seed in 4000..4012 {
                let mut s = base.clone();
                s.duration = 40.0;
                s.start = StartPosture::Random;
                s.seed = seed;
                eprintln!("seed {seed}: {}", sig(&s));
            }
        }
        let first: u64 = std::env::var("CARAUSIUS_TUNE_FIRST_SEED").map_or(4000, |s| {
            let first = s.parse().expect("a seed");
            assert!(first >= 4000, "the tuning seeds start at 4000");
            first
        });
        // With `CARAUSIUS_TUNE_DEFAULT_STARTS`, the default start of each seed instead, held
        // to the same criteria: how often the step-to-step variability alone takes a start
        // that needs no recovery past them (the criteria's own floor).
        let all = if std::env::var_os("CARAUSIUS_TUNE_DEFAULT_STARTS").is_some() {
            let seeds = first..first + RANDOM_STARTS;
            outcomes_of(
                base.clone(),
                first,
                seeds.map(|seed| (StartPosture::Default, seed)),
            )
        } else {
            outcomes_from(base.clone(), first)
        };
        let ok = all.iter().filter(|o| o.2.is_ok()).count();
        let bad = all
            .iter()
            .filter(|o| matches!(o.2, Err(Failure::Abnormal(..) | Failure::Lasting(_))))
            .count();
        let late = all
            .iter()
            .filter_map(|o| match &o.2 {
                Ok(e) | Err(Failure::Pattern(e, _) | Failure::Abnormal(e, _)) => {
                    Some(e.periods.map_or(99, |k| k))
                }
                _ => None,
            })
            .max()
            .unwrap_or(0);
        // Periods late summed over the starts, each at most `LATENESS_CAP` (an abnormal start
        // counts as the cap): a measure of how fast starts come back that moves with every
        // start, not only with the few that fail.
        let periods_late: usize = all
            .iter()
            .map(|o| match &o.2 {
                Ok(e) | Err(Failure::Pattern(e, _)) => {
                    e.periods.map_or(LATENESS_CAP, |k| k.min(LATENESS_CAP))
                }
                Err(Failure::Abnormal(..) | Failure::Lasting(_)) => LATENESS_CAP,
            })
            .sum();
        eprintln!(
            "{v:5} mm/s: {ok} of {} back, {bad} abnormal, worst phase error {:.3}, latest {late} periods late, {periods_late} periods late in all",
            all.len(),
            worst_phase_error(&all)
        );
        if let Ok(how) = std::env::var("CARAUSIUS_TUNE_FAILURES") {
            for (start, seed, r) in &all {
                if let Err(e) = r {
                    let what = match e {
                        Failure::Pattern(e, _) | Failure::Abnormal(e, _) => kind(&e.offsets),
                        Failure::Lasting(_) => String::new(),
                    };
                    eprintln!("  {start:?} {seed}: {what}; {e:?}");
                    if how == "steps" {
                        let mut d = base.clone();
                        d.seed = *seed;
                        let normal = signature(&record(&d), 15.0);
                        eprint!(
                            "{}",
                            step_pattern(&start_scenario(&base, start, *seed), &normal)
                        );
                    }
                }
            }
        }
        good += ok;
        abnormal += bad;
        lateness += periods_late;
    }
    eprintln!("total: {good} back, {abnormal} abnormal, {lateness} periods late in all");
}

/// The most periods late one start adds to `tune_on_other_seeds`'s sum.
const LATENESS_CAP: usize = 20;

/// The largest phase error of the starts whose coordination was normal.
fn worst_phase_error(all: &[(StartPosture, u64, Result<Errors, Failure>)]) -> f64 {
    all.iter()
        .filter_map(|o| match &o.2 {
            Ok(e) | Err(Failure::Pattern(e, _)) => Some(e.window),
            Err(Failure::Abnormal(..) | Failure::Lasting(_)) => None,
        })
        .fold(0.0, f64::max)
}

fn merge(a: &mut serde_json::Value, b: &serde_json::Value) {
    match (a, b) {
        (serde_json::Value::Object(a), serde_json::Value::Object(b)) => {
            for (k, v) in b {
                merge(a.entry(k.clone()).or_insert(serde_json::Value::Null), v);
            }
        }
        (a, b) => *a = b.clone(),
    }
}
