//! Walking with legs lost ([`carausius_sim::amputation`]): each middle leg, and both, removed,
//! at 10–100 mm/s over many seeds, with the load condition: static support throughout, every
//! remaining leg stepping, neighbours (as the rules join them across the gap) in the air
//! together in no run of the four-legged insect and in at most one run in twenty with one
//! middle leg lost (measured: 3 of 160, each one or two overlaps of tens of milliseconds, on
//! the intact side), and the pattern named. A front or hind leg is refused with its reason,
//! and so is anything else the model does not walk on.
//!
//! `amputation::GAP_REACH` was chosen on seeds 1–3; this grid uses seeds 200–207.

use carausius_sim::amputation::Lost;
use carausius_sim::coordination::NeighbourGraph;
use carausius_sim::{EventKind, GaitMetrics, LegId, Scenario, Simulation, Trace};
use carausius_tests::*;

const SEEDS: std::ops::Range<u64> = 200..208;
/// The measures start once the start's first steps are over, s.
const SETTLE: f64 = 5.0;

fn without(lost: Lost, speed: f64, seed: u64) -> Scenario {
    Scenario {
        speed,
        seed,
        duration: 30.0,
        without: lost,
        ..Scenario::default()
    }
}

/// Each leg's return strokes (lift-off, touchdown) after `SETTLE`.
fn swings(trace: &Trace) -> [Vec<(f64, f64)>; 6] {
    let mut out: [Vec<(f64, f64)>; 6] = Default::default();
    let mut open = [None; 6];
    for e in &trace.events {
        let i = e.leg.index();
        match e.kind {
            EventKind::LiftOff | EventKind::ExtendedLiftOff => open[i] = Some(e.t),
            EventKind::TouchDown => {
                if let Some(a) = open[i].take().filter(|a| *a >= SETTLE) {
                    out[i].push((a, e.t));
                }
            }
            _ => {}
        }
    }
    out
}

/// Return strokes of two neighbours (as the rules join them) that overlap in time.
fn neighbours_together(lost: Lost, swings: &[Vec<(f64, f64)>; 6]) -> usize {
    let g = lost.bridge(&NeighbourGraph::default());
    g.ipsilateral
        .iter()
        .chain(&g.contralateral)
        .map(|(a, b)| {
            swings[a.index()]
                .iter()
                .map(|x| {
                    swings[b.index()]
                        .iter()
                        .filter(|y| y.0 < x.1 && x.0 < y.1)
                        .count()
                })
                .sum::<usize>()
        })
        .sum()
}

#[test]
fn with_one_or_both_middle_legs_lost_the_insect_walks_on_supported() {
    let mut failures = Vec::new();
    let mut table = Vec::new();
    for lost in Lost::CHOICES.into_iter().filter(|l| !l.is_empty()) {
        let (mut worst_margin, mut lowest, mut slowest, mut evenest) =
            (f64::MAX, 1.0f64, 1.0f64, 1.0f64);
        let (mut together_runs, mut names) = (0, std::collections::BTreeMap::new());
        for v in EVERY_10_MM_S {
            for seed in SEEDS {
                let s = without(lost, v, seed);
                let trace = record(&s);
                let m = GaitMetrics::compute(&trace, SETTLE);
                let kept: Vec<LegId> = LegId::ALL
                    .into_iter()
                    .filter(|l| !lost.contains(*l))
                    .collect();
                let steps: Vec<usize> = kept.iter().map(|l| m.legs[l.index()].steps).collect();
                let (fewest, most) = (*steps.iter().min().unwrap(), *steps.iter().max().unwrap());
                let together = neighbours_together(lost, &swings(&trace));
                worst_margin = worst_margin.min(m.min_stability_margin);
                lowest = lowest.min(m.body_height_min / s.body.nominal_height());
                slowest = slowest.min(m.mean_speed / v);
                evenest = evenest.min(fewest as f64 / most.max(1) as f64);
                together_runs += (together > 0) as usize;
                *names.entry(m.name()).or_insert(0) += 1;
                let ok = m.time_unsupported == 0.0
                    && fewest >= 3
                    && (together == 0 || lost.legs().count() == 1)
                    && m.body_height_min >= 0.8 * s.body.nominal_height();
                if !ok {
                    failures.push(format!(
                        "without {lost}, {v} mm/s, seed {seed}: unsupported {} s, steps {steps:?}, \
                         neighbours together {together}, lowest {:.2} mm",
                        m.time_unsupported, m.body_height_min
                    ));
                }
            }
        }
        let runs = EVERY_10_MM_S.len() * SEEDS.count();
        if together_runs * 20 > runs {
            failures.push(format!(
                "without {lost}: neighbours together in {together_runs} of {runs} runs"
            ));
        }
        table.push(format!(
            "| {lost} | {} | {worst_margin:.2} mm | {lowest:.2} | {slowest:.2} | {evenest:.2} | {together_runs} | {names:?} |",
            runs
        ));
    }
    eprintln!(
        "| lost | runs | worst margin | lowest body | slowest body | fewest / most steps | runs with neighbours together | patterns |"
    );
    for row in &table {
        eprintln!("{row}");
    }
    assert!(
        failures.is_empty(),
        "{} failures: {failures:#?}",
        failures.len()
    );
}

#[test]
fn a_lost_leg_carries_nothing_and_is_never_in_the_air() {
    let s = without("L2+R2".parse().unwrap(), 40.0, 200);
    let mut sim = Simulation::new(&s).unwrap();
    while sim.t < 10.0 {
        sim.step();
        for l in [LegId::L2, LegId::R2] {
            let leg = &sim.legs[l.index()];
            assert!(leg.lost && !leg.contact);
        }
        assert!(!sim.events().any(|e| matches!(e.leg, LegId::L2 | LegId::R2)));
    }
    let trace = record(&s);
    assert!(
        trace
            .samples
            .iter()
            .all(|x| x.legs[LegId::L2.index()].state == 0)
    );
}

#[test]
fn a_front_leg_or_another_pair_is_refused_with_the_reason() {
    for text in ["R1", "L1", "L3", "R3", "L3+R3", "L1+R1"] {
        let e = text.parse::<Lost>().unwrap_err();
        assert!(
            e.starts_with("without must be") && e.contains("centre of mass"),
            "{e}"
        );
    }
    let e = "L2+L3".parse::<Lost>().unwrap_err();
    assert!(
        e.starts_with("without must be") && e.contains("centre"),
        "{e}"
    );
    let d = carausius_sim::link::decode("v2&without=R1&s=30");
    assert_eq!(d.scenario.without, Lost::NONE);
    assert_eq!(d.scenario.speed, 30.0);
    assert!(d.warnings[0].starts_with("without=R1"), "{:?}", d.warnings);
    let d = carausius_sim::link::decode("v2&without=L2+R2&h=L2:3:1,L1:4:0.5");
    assert_eq!(
        d.scenario.holds.len(),
        1,
        "the hold of a lost leg is dropped"
    );
    assert!(
        d.warnings.iter().any(|w| w.contains("lost leg")),
        "{:?}",
        d.warnings
    );
    let mut s = without("R2".parse().unwrap(), 40.0, 1);
    s.holds.push(carausius_sim::Hold {
        leg: LegId::R2,
        start: 1.0,
        duration: 1.0,
    });
    let e = Simulation::new(&s).unwrap_err().to_string();
    assert!(
        e.contains("holds[0].leg") && e.contains("R2 is lost"),
        "{e}"
    );
}

#[test]
fn the_link_carries_the_lost_legs() {
    for lost in Lost::CHOICES {
        let s = without(lost, 40.0, 1);
        let link = carausius_sim::link::encode(&s);
        assert_eq!(link.contains("without="), !lost.is_empty(), "{link}");
        assert_eq!(carausius_sim::link::decode(&link).scenario, s);
    }
}
