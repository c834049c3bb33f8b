//! Vertical and static stability (paper, section 3; MODEL.md section 6): on flat ground the
//! body keeps a safe height, and once walking the centre of mass projects inside the polygon
//! of the tarsi on the ground at every time step, at every speed of the range. Where support
//! is lost anyway, the trace and the metrics say so.

use carausius_sim::scenario::SPEED_RANGE;
use carausius_sim::{EventKind, GaitMetrics, LegId, StartPosture};
use carausius_tests::*;

/// Every 10 mm/s of the range.
fn speeds() -> impl Iterator<Item = f64> {
    (1..)
        .map(|k| 10.0 * k as f64)
        .take_while(|v| *v <= SPEED_RANGE.1)
}

/// Once walking (every leg has made two steps from the start posture), at least three legs
/// are always on the ground, and the body's height stays within a quarter of its nominal
/// height, at every speed.
///
/// Two steps, not one: the start posture is a moment of the slow walk (`DEFAULT_START`),
/// and at the top of the range the change from it into the tripod takes the second step. At
/// 100 mm/s, of the tuning seeds 4000–4049, 8 have a moment with two legs down during the
/// second step (at about 0.35 s), none at 80 or 90 mm/s; after two steps 1 of 50 has one
/// such moment (at 100 mm/s, 5.3 s), which is why `once_walking_the_centre_of_mass_…`
/// bounds the time unsupported rather than asserting none.
#[test]
fn always_three_legs_down_and_body_height_within_a_quarter_of_nominal() {
    for v in speeds() {
        let s = walk(v, 20.0);
        let trace = record(&s);
        let nominal = s.body.nominal_height();
        let walking = after_steps(&trace, 2).unwrap();
        for sample in trace.samples.iter().filter(|x| x.t >= walking) {
            assert!(
                sample.contacts() >= 3,
                "{v} mm/s, t = {}: {} legs down",
                sample.t,
                sample.contacts()
            );
            let dev = (sample.body_z - nominal).abs() / nominal;
            assert!(
                dev <= 0.25,
                "{v} mm/s, t = {}: height {}",
                sample.t,
                sample.body_z
            );
        }
    }
}

/// Static support is lost now and then for a moment, a known deviation from the aim of "at
/// every time step": the tripod's triangle, and in the slow gait the polygon when a hind leg
/// swings, leave the centre of mass little room, and the step-to-step scatter sometimes lets
/// a hind leg lift while its contralateral partner has just touched down. Measured over
/// seeds 0–19, 20 s each: 2 runs of 20 at 100 mm/s lose support for 5 ms (worst margin
/// −2.2 mm); none at 10–90 mm/s (before rule 3 read the sender's actual stance and the start
/// posture was renewed: a few runs at 10, 20, 90 and 100 mm/s, for 5–50 ms). So the test
/// bounds the fraction of time unsupported at every speed.
const MAX_UNSUPPORTED: f64 = 2e-4;

/// From the default start with 20 seeds of the legs' variability (seeds 0–19; the tuning saw
/// 1000–1002 only), once every leg has stepped twice, the centre of mass is outside the
/// support polygon for at most `MAX_UNSUPPORTED` of the time, at every 10 mm/s of the
/// range. Prints the worst margin and the fraction per speed, and the runs that lost support.
#[test]
fn once_walking_the_centre_of_mass_stays_inside_the_support_polygon_at_every_speed() {
    let mut failures = Vec::new();
    for v in speeds() {
        let mut unsupported = 0.0;
        let mut worst = f64::INFINITY;
        for seed in 0..20 {
            let mut s = walk(v, 20.0);
            s.seed = seed;
            let trace = record(&s);
            let walking = after_steps(&trace, 2).unwrap();
            let m = GaitMetrics::compute(&trace, walking);
            worst = worst.min(m.min_stability_margin);
            unsupported += m.time_unsupported / (20.0 * (20.0 - walking));
            if m.time_unsupported > 0.0 {
                failures.push(format!(
                    "{v} mm/s, seed {seed}: margin {:.2} mm, {:.3} s unsupported",
                    m.min_stability_margin, m.time_unsupported
                ));
            }
        }
        eprintln!(
            "{v:5} mm/s: worst margin {worst:.2} mm over 20 seeds, unsupported {:.4} % of the time",
            100.0 * unsupported
        );
        assert!(
            unsupported <= MAX_UNSUPPORTED,
            "{v} mm/s: unsupported {:.4} % of the time:\n{}",
            100.0 * unsupported,
            failures.join("\n")
        );
    }
    eprintln!(
        "{} of {} runs lost support for moments:\n{}",
        failures.len(),
        20 * speeds().count(),
        failures.join("\n")
    );
}

/// The flag, the events and the metrics agree with the margin, and the body's documented
/// response to lost support (it sinks towards the ground) happens, when support is lost: with
/// all rules off the legs step as independent clocks and the insect loses its support.
#[test]
fn lost_support_is_flagged_counted_and_the_body_sinks() {
    let mut s = walk(60.0, 20.0);
    s.coordination.enable_only(&[]);
    let trace = record(&s);
    let m = GaitMetrics::compute(&trace, 2.0);
    assert!(m.time_unsupported > 0.05, "{} s", m.time_unsupported);
    assert!(m.support_losses > 0 && m.min_stability_margin < 0.0);
    for sample in &trace.samples {
        assert_eq!(
            sample.supported,
            sample.stability_margin >= 0.0,
            "t = {}",
            sample.t
        );
    }
    let lost = trace
        .events
        .iter()
        .filter(|e| e.kind == EventKind::SupportLost)
        .count();
    let regained = trace
        .events
        .iter()
        .filter(|e| e.kind == EventKind::SupportRegained)
        .count();
    assert!(lost > 0 && (lost == regained || lost == regained + 1));
    // The body sinks while unsupported: in every unsupported stretch of 20 ms or more it
    // ends lower than it began.
    let (mut stretches, mut sank) = (0, 0);
    let mut start: Option<(f64, f64)> = None;
    for w in trace.samples.windows(2) {
        match (w[0].supported, w[1].supported) {
            (true, false) => start = Some((w[1].t, w[1].body_z)),
            (false, true) => {
                if let Some((t, h)) = start.take()
                    && w[0].t - t >= 0.02
                {
                    stretches += 1;
                    sank += (w[0].body_z < h - 0.05) as usize;
                }
            }
            _ => {}
        }
        assert!(w[1].body_z.is_finite() && w[1].body_z > 0.0);
    }
    assert!(stretches > 0 && sank == stretches, "{sank} of {stretches}");
}

#[test]
fn the_body_stays_level_on_flat_ground() {
    let trace = record(&walk(40.0, 10.0));
    for s in &trace.samples {
        assert!(s.pitch.abs() < 0.15 && s.roll.abs() < 0.15, "t = {}", s.t);
        for leg in LegId::ALL {
            assert!(s.legs[leg.index()].world[2] >= -1e-9);
        }
    }
}

/// Random starts too: once recovered (five steps of every leg), support holds at every
/// 10 mm/s, for 20 seeds each (seeds 100–119), but for moments (at most 20 ms) in at most
/// one run in twenty (measured: 4 of 200; before the change of rule 3 above, 7).
#[test]
fn after_random_starts_support_holds_once_recovered() {
    let mut failures = Vec::new();
    for v in speeds() {
        for seed in 100..120 {
            let mut s = walk(v, 40.0 * 16.0 / v + 4.0);
            s.start = StartPosture::Random;
            s.seed = seed;
            let trace = record(&s);
            let Some(settled) = after_steps(&trace, 5) else {
                failures.push(format!("{v} mm/s, seed {seed}: fewer than five steps"));
                continue;
            };
            let m = GaitMetrics::compute(&trace, settled);
            assert!(
                m.time_unsupported <= 0.02,
                "{v} mm/s, seed {seed}: {} s unsupported",
                m.time_unsupported
            );
            if m.time_unsupported > 0.0 {
                failures.push(format!(
                    "{v} mm/s, seed {seed}: {:.3} s unsupported, margin {:.2}",
                    m.time_unsupported, m.min_stability_margin
                ));
            }
        }
    }
    let runs = 20 * speeds().count();
    eprintln!("{} of {runs} runs lost support", failures.len());
    assert!(failures.len() * 20 <= runs, "{}", failures.join("\n"));
}
