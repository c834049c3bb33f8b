//! Figs. 3 and 4b, speed and gait on flat ground with the default rules: from a slow wave or
//! tetrapod gait to a tripod as the insect walks faster (Graham 1972). Swing duration stays
//! about constant; stance duration falls with speed.

use carausius_tests::*;

const SETTLE: f64 = 8.0;

#[test]
fn slow_walking_is_a_wave_or_tetrapod_gait_never_three_legs_up() {
    let m = metrics(&walk(10.0, 40.0), SETTLE);
    assert!(
        m.max_legs_in_swing <= 2,
        "{} legs in swing at once",
        m.max_legs_in_swing
    );
    assert!(m.tcs <= 0.3, "TCS {}", m.tcs);
    assert!(m.gait == "wave" || m.gait == "tetrapod", "{}", m.gait);
}

#[test]
fn fast_walking_is_a_tripod() {
    let m = metrics(&walk(100.0, 20.0), SETTLE);
    assert!(m.tcs >= 0.7, "TCS {}", m.tcs);
    assert_eq!(m.gait, "tripod");
}

#[test]
fn with_speed_tcs_rises_stance_falls_and_swing_stays_about_constant() {
    let speeds = [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0];
    let runs: Vec<_> = speeds
        .iter()
        .map(|&v| metrics(&walk(v, 30.0), SETTLE))
        .collect();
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
        runs[9].tcs - runs[0].tcs >= 0.6,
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
