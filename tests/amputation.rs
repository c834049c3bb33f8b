//! Walking with both middle legs lost ([`carausius_sim::amputation`]): over the speed range and
//! many seeds, with the load condition, the four legs keep static support, every one of them
//! steps, the front and hind leg of each side never swing together (they are neighbours across
//! the gap), no two legs swing at once in more than a few per cent of the time, and the pattern
//! is named. Each leg alone is refused with a message naming the field.
//!
//! Not yet as in the animal, and printed rather than asserted: the legs of one side are often
//! held by their load for long stretches (the fewest steps of a leg over the most, worst of 8
//! seeds: 0.08 at 10 mm/s, 0.2–0.3 at 50–60, 0.5–0.95 elsewhere); docs/model.md, "A leg lost".
//!
//! `amputation::GAP_REACH` was chosen on seeds 1–3; this grid uses seeds 200–207.

use carausius_sim::amputation::Lost;
use carausius_sim::{GaitMetrics, LegId, Scenario, Simulation};
use carausius_tests::*;

const SPEEDS: [f64; 10] = [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0];
const SEEDS: std::ops::Range<u64> = 200..208;

fn four_legged(speed: f64, seed: u64) -> Scenario {
    Scenario {
        speed,
        seed,
        duration: 30.0,
        without: "L2+R2".parse().unwrap(),
        ..Scenario::default()
    }
}

#[test]
fn four_legs_walk_supported_over_the_speed_range() {
    let (mut failures, mut worst_margin, mut lowest, mut slowest) =
        (Vec::new(), f64::MAX, 1.0f64, 1.0f64);
    let mut two_at_once = 0.0f64;
    let mut n = 0;
    // The fewest steps of a leg over the most steps of a leg, per run.
    let mut evenness = Vec::new();
    for v in SPEEDS {
        for seed in SEEDS {
            let s = four_legged(v, seed);
            let m = GaitMetrics::compute(&record(&s), 5.0);
            n += 1;
            let kept = [LegId::L1, LegId::L3, LegId::R1, LegId::R3];
            let fewest = kept.iter().map(|l| m.legs[l.index()].steps).min().unwrap();
            let most = kept.iter().map(|l| m.legs[l.index()].steps).max().unwrap();
            evenness.push((v, fewest as f64 / most.max(1) as f64));
            let lost_steps = m.legs[LegId::L2.index()].steps + m.legs[LegId::R2.index()].steps;
            let together: f64 = m.legs_in_swing[2..].iter().sum();
            worst_margin = worst_margin.min(m.min_stability_margin);
            lowest = lowest.min(m.body_height_min / s.body.nominal_height());
            slowest = slowest.min(m.mean_speed / v);
            two_at_once = two_at_once.max(together);
            let ok = m.time_unsupported == 0.0
                && fewest >= 1
                && lost_steps == 0
                && m.ipsilateral_overlaps == 0
                && together < 0.05
                && m.body_height_min >= 0.8 * s.body.nominal_height()
                && m.name() != "irregular";
            if !ok {
                failures.push(format!(
                    "{v} mm/s seed {seed}: unsupported {} s, fewest steps {fewest}, overlaps {}, \
                     two at once {together:.3}, lowest {:.2} mm, {}",
                    m.time_unsupported,
                    m.ipsilateral_overlaps,
                    m.body_height_min,
                    m.name()
                ));
            }
        }
    }
    eprintln!(
        "four legs: {} of {n} runs fail; worst margin {worst_margin:.2} mm, lowest body {lowest:.2} \
         of its height, most time with two legs up {two_at_once:.3}, slowest body {slowest:.2} of \
         the commanded speed",
        failures.len()
    );
    for v in SPEEDS {
        let e: Vec<f64> = evenness.iter().filter(|x| x.0 == v).map(|x| x.1).collect();
        let worst = e.iter().cloned().fold(1.0, f64::min);
        eprintln!("{v} mm/s: fewest over most steps of a leg, worst {worst:.2}");
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn a_lost_leg_carries_nothing_and_is_never_in_the_air() {
    let s = four_legged(40.0, 200);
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
fn one_leg_alone_is_refused_by_name() {
    for text in ["R2", "L1", "L3+R3"] {
        let e = text.parse::<Lost>().unwrap_err();
        assert!(e.starts_with("without must be"), "{e}");
    }
    let d = carausius_sim::link::decode("v2&without=R2&s=30");
    assert_eq!(d.scenario.without, Lost::NONE);
    assert_eq!(d.scenario.speed, 30.0);
    assert!(d.warnings[0].starts_with("without=R2"), "{:?}", d.warnings);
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
    let mut s = four_legged(40.0, 1);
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
    let s = four_legged(40.0, 1);
    let link = carausius_sim::link::encode(&s);
    assert!(link.contains("without=L2+R2"), "{link}");
    assert_eq!(carausius_sim::link::decode(&link).scenario, s);
}
