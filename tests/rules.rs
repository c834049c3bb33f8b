//! Each rule matters: with the legs'
//! step-to-step variability, switching one rule path off (all others on) degrades the
//! coordination within 20 s of walking from the default start, each in its own measure, at
//! two speeds over 20 seeds. The measure of each path (also in docs/testing.md):
//!
//! | path | what degrades | measure ([`GaitMetrics`]) |
//! | --- | --- | --- |
//! | `1` | legs are held in stance by their load: nothing stops a leg from lifting while the leg behind it swings, but the load condition of lift-off (the other legs could not carry the body), so ipsilateral neighbours (almost) never swing together | `load_holds` |
//! | `2` | the phases drift from cycle to cycle | `phase_scatter` |
//! | `2c` | the two sides stop alternating | `contralateral_phase_error` |
//! | `3` | touchdowns scatter: the caudal leg no longer lifts in step with its rostral neighbour, so it lands off target | `targeting_scatter` |
//! | `3c` | the two sides stop alternating | `contralateral_phase_error` |
//! | `4` | touchdowns scatter around the rostral leg's tarsus | `targeting_scatter` |
//!
//! Rule 1's contralateral path `1c` is off by default and not part of this.
//!
//! Rule 1's measure is the load holds: the load condition of lift-off stops most of the
//! overlaps that rule 1 would (without the load condition too the neighbours swing together:
//! `without_rule_1_and_the_load_condition_…`). The measures and speeds were picked on seeds
//! 3000–3019 and rule 3's on 600–619 (docs/tuning.md says how); the test runs seeds 0–19,
//! and rule 3 on 700–719, which no choice has seen. "Degrades": worse than with all rules
//! on, same seed, in at least 15 of the 20 seeds, and on average by at least a quarter (the
//! margin: at least 1 mm lower).

use carausius_sim::coordination::PathId;
use carausius_sim::{GaitMetrics, Scenario, Trace};
use carausius_tests::*;

const SEEDS: u64 = 20;
/// The test seeds: 0–19, and for rule 3 (see above) 700–719.
const TEST_SEEDS: std::ops::Range<u64> = 0..SEEDS;
const FRESH_SEEDS: std::ops::Range<u64> = 700..700 + SEEDS;

/// Which way a measure gets worse, and its value.
#[derive(Clone, Copy)]
enum Measure {
    IpsilateralOverlaps,
    LoadHolds,
    PhaseScatter,
    ContralateralPhaseError,
    WorstMargin,
    TargetingScatter,
}

impl Measure {
    fn of(self, m: &GaitMetrics) -> f64 {
        match self {
            Measure::IpsilateralOverlaps => m.ipsilateral_overlaps as f64,
            Measure::LoadHolds => m.load_holds as f64,
            Measure::PhaseScatter => m.phase_scatter,
            Measure::ContralateralPhaseError => m.contralateral_phase_error,
            Measure::WorstMargin => m.min_stability_margin.max(-50.0),
            Measure::TargetingScatter => m.targeting_scatter,
        }
    }

    /// True if `off` is worse than `on`.
    fn worse(self, off: f64, on: f64) -> bool {
        match self {
            Measure::WorstMargin => off < on,
            _ => off > on,
        }
    }

    /// True if the mean `off` is worse than the mean `on` by the test's margin.
    fn clearly_worse(self, off: f64, on: f64) -> bool {
        match self {
            Measure::WorstMargin => off <= on - 1.0,
            _ => off >= 1.25 * on && off > on,
        }
    }
}

/// The measure over 2–22 s of the default walk at `speed`, with `path` switched off.
fn measure(speed: f64, seed: u64, path: Option<&str>, m: Measure) -> f64 {
    measure_with(speed, seed, path, true, m)
}

/// As [`measure`], with the load condition of lift-off on or off.
fn measure_with(speed: f64, seed: u64, path: Option<&str>, load_gate: bool, m: Measure) -> f64 {
    let mut s = Scenario {
        speed,
        duration: 22.0,
        seed,
        ..Scenario::default()
    };
    s.step.load_gate.enabled = load_gate;
    if let Some(k) = path {
        s.coordination
            .path_mut(PathId::parse(k).expect("a rule path"))
            .enabled = false;
    }
    let trace = Trace::record(&s, SAMPLE).unwrap();
    m.of(&GaitMetrics::compute(&trace, 2.0))
}

fn check(path: &str, m: Measure, speeds: [f64; 2], seeds: std::ops::Range<u64>) {
    for v in speeds {
        let on: Vec<f64> = seeds.clone().map(|s| measure(v, s, None, m)).collect();
        let off: Vec<f64> = seeds
            .clone()
            .map(|s| measure(v, s, Some(path), m))
            .collect();
        let worse = off
            .iter()
            .zip(&on)
            .filter(|(a, b)| m.worse(**a, **b))
            .count();
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        let (a, b) = (mean(&off), mean(&on));
        eprintln!("path {path} off at {v} mm/s: {a:.3} vs {b:.3} on, worse in {worse} of {SEEDS}");
        assert!(
            worse >= 15 && m.clearly_worse(a, b),
            "path {path} at {v} mm/s: off {a:.3} vs on {b:.3}, worse in {worse} of {SEEDS}"
        );
    }
}

#[test]
fn with_all_rules_on_ipsilateral_neighbours_never_swing_together() {
    for v in [20.0, 40.0, 80.0] {
        for seed in 0..SEEDS {
            let n = measure(v, seed, None, Measure::IpsilateralOverlaps);
            assert_eq!(n, 0.0, "{v} mm/s, seed {seed}");
        }
    }
}

#[test]
fn without_rule_1_legs_are_held_by_their_load() {
    check("1", Measure::LoadHolds, [20.0, 80.0], TEST_SEEDS);
}

/// Without the load condition of lift-off as well, rule 1 off lets ipsilateral neighbours
/// swing together, in every seed, and never with rule 1 on.
#[test]
fn without_rule_1_and_the_load_condition_ipsilateral_neighbours_swing_together() {
    for v in [20.0, 80.0] {
        for seed in TEST_SEEDS {
            let m = Measure::IpsilateralOverlaps;
            let off = measure_with(v, seed, Some("1"), false, m);
            let on = measure_with(v, seed, None, false, m);
            assert!(
                off > 0.0 && on == 0.0,
                "{v} mm/s, seed {seed}: {off} vs {on}"
            );
        }
    }
}

#[test]
fn without_rule_2_the_phases_drift() {
    check("2", Measure::PhaseScatter, [20.0, 40.0], TEST_SEEDS);
}

#[test]
fn without_rule_2c_the_sides_stop_alternating() {
    check(
        "2c",
        Measure::ContralateralPhaseError,
        [80.0, 100.0],
        TEST_SEEDS,
    );
}

#[test]
fn without_rule_3_touchdowns_scatter() {
    check("3", Measure::TargetingScatter, [10.0, 20.0], FRESH_SEEDS);
}

/// Rule 3 off also costs static support at slow walking, but not in enough seeds for the
/// test's criterion (seeds 3000–3019 at 10 mm/s: worse in 18 of 20, mean worst margin 1.4 mm
/// against 3.7 mm): asserted on the mean only, over the fresh seeds.
#[test]
fn without_rule_3_the_worst_margin_falls_on_average() {
    let mean = |path| {
        FRESH_SEEDS
            .map(|s| measure(10.0, s, path, Measure::WorstMargin))
            .sum::<f64>()
            / SEEDS as f64
    };
    let (off, on) = (mean(Some("3")), mean(None));
    assert!(off <= on - 1.0, "off {off:.2} vs on {on:.2}");
}

#[test]
fn without_rule_3c_the_sides_stop_alternating() {
    check(
        "3c",
        Measure::ContralateralPhaseError,
        [20.0, 40.0],
        TEST_SEEDS,
    );
}

#[test]
fn without_rule_4_touchdowns_scatter() {
    check("4", Measure::TargetingScatter, [20.0, 80.0], TEST_SEEDS);
}

/// The page's rule 1 experiment (the `rule1-off` preset, 20 mm/s) shows what its caption
/// says within its first 10 s: legs are held in stance by their load, after every one of 20
/// seeds, and never with the same seeds and rule 1 on.
#[test]
fn the_rule_1_experiment_shows_legs_held_by_their_load() {
    let preset = carausius_sim::presets::PRESETS
        .iter()
        .find(|p| p.id == "rule1-off")
        .expect("the rule 1 experiment");
    for seed in 0..SEEDS {
        let mut off = (preset.scenario)();
        off.seed = seed;
        off.duration = 10.0;
        let mut on = off.clone();
        on.coordination.rule1.enabled = true;
        let holds = |s: &Scenario| GaitMetrics::compute(&record(s), 0.0).load_holds;
        assert!(holds(&off) > 0, "seed {seed}: no load hold without rule 1");
        assert_eq!(holds(&on), 0, "seed {seed}: load holds with rule 1");
    }
}
