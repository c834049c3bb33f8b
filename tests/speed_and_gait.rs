//! Figs. 3 and 4b, speed and gait on flat ground with the default rules: from a slow wave gait
//! through the tetrapod to a tripod as the insect walks faster (Graham 1972). Swing duration
//! stays about constant; stance duration falls with speed. Over the whole speed range.

use carausius_sim::scenario::SPEED_RANGE;
use carausius_sim::{GaitMetrics, LegId};
use carausius_tests::*;

const SETTLE: f64 = 8.0;

/// The default walk at `speed` with the legs' variability drawn from `seed`.
fn run(speed: f64, seed: u64) -> (GaitMetrics, [f64; 6]) {
    let mut s = walk(speed, 30.0);
    s.seed = seed;
    let trace = record(&s);
    (
        GaitMetrics::compute(&trace, SETTLE),
        signature(&trace, SETTLE),
    )
}

#[test]
fn slow_walking_is_a_wave_or_tetrapod_gait_never_three_legs_up() {
    for seed in 0..5 {
        let (m, _) = run(10.0, seed);
        assert!(
            m.max_legs_in_swing <= 2,
            "seed {seed}: {} legs in swing at once",
            m.max_legs_in_swing
        );
        assert!(m.tcs <= 0.3, "seed {seed}: TCS {}", m.tcs);
        assert!(m.gait == "wave" || m.gait == "tetrapod", "{}", m.gait);
    }
}

/// At intermediate speeds a tetrapod: two legs swing together more often than one alone,
/// three only for moments at a touchdown (under 5 % of the time), and on each side the
/// rostral leg lifts about a third of a cycle after its caudal neighbour.
///
/// From 45 mm/s: with the two sides alternating (contralateral phase 0.5, as in the animal,
/// since contralateral rule 2's delay grows at slow walking), 40 mm/s is the edge of the
/// wave–tetrapod transition, one leg alone in swing about as often as two (0.50 against
/// 0.46 of the time, seeds 4000–4004); it was inside the tetrapod while the sides settled at
/// a phase of 0.2–0.3.
#[test]
fn intermediate_speeds_walk_a_tetrapod() {
    for v in [45.0, 50.0, 60.0] {
        for seed in 0..5 {
            let (m, sig) = run(v, seed);
            assert_eq!(m.gait, "tetrapod", "{v} mm/s, seed {seed}");
            let three: f64 = m.legs_in_swing[3..].iter().sum();
            assert!(
                three < 0.05,
                "{v} mm/s, seed {seed}: three legs up {three:.3}"
            );
            for leg in LegId::ALL {
                if let Some(c) = leg.caudal() {
                    let lag = (sig[leg.index()] - sig[c.index()]).rem_euclid(1.0);
                    assert!(
                        (lag - 1.0 / 3.0).abs() <= 0.1,
                        "{v} mm/s, seed {seed}: {c} → {leg} lag {lag:.2}"
                    );
                }
            }
        }
    }
}

/// At the top of the range, a tripod (TCS ≥ 0.7 on average over ten seeds, each a tripod).
#[test]
fn the_top_of_the_range_is_a_tripod() {
    let top = SPEED_RANGE.1;
    let mut sum = 0.0;
    for seed in 0..10 {
        let (m, _) = run(top, seed);
        eprintln!("{top} mm/s, seed {seed}: TCS {:.3}, {}", m.tcs, m.gait);
        assert_eq!(m.gait, "tripod", "seed {seed}: TCS {}", m.tcs);
        sum += m.tcs;
    }
    assert!(sum / 10.0 >= 0.7, "mean TCS {}", sum / 10.0);
}

#[test]
fn with_speed_tcs_rises_stance_falls_and_swing_stays_about_constant() {
    let speeds: Vec<f64> = (1..)
        .map(|k| 10.0 * k as f64)
        .take_while(|v| *v <= SPEED_RANGE.1)
        .collect();
    let runs: Vec<_> = speeds.iter().map(|&v| run(v, 1).0).collect();
    for (v, m) in speeds.iter().zip(&runs) {
        eprintln!(
            "{v:5} mm/s: TCS {:.2}  swing {:.3} s  stance {:.3} s  {}",
            m.tcs, m.swing_duration, m.stance_duration, m.gait
        );
    }
    for w in runs.windows(2) {
        assert!(
            w[1].stance_duration < w[0].stance_duration,
            "stance falls with speed"
        );
        assert!(w[1].tcs >= w[0].tcs - 0.05, "TCS does not fall with speed");
    }
    assert!(
        runs.last().unwrap().tcs - runs[0].tcs >= 0.6,
        "TCS rises from slow to fast walking"
    );
    let mean = runs.iter().map(|m| m.swing_duration).sum::<f64>() / runs.len() as f64;
    for (v, m) in speeds.iter().zip(&runs) {
        let dev = (m.swing_duration - mean).abs() / mean;
        assert!(
            dev <= 0.3,
            "swing at {v} mm/s is {:.0} % off the mean",
            100.0 * dev
        );
    }
}
