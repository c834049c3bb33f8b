//! Vertical and static stability (paper, section 3): on flat ground the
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

/// Once walking (every leg has made its first step from the start posture), at least three
/// legs are always on the ground, and the body's height stays within a quarter of its
/// nominal height, at every speed.
///
/// One step: before the load condition of lift-off (`LoadGate`), the change from the start
/// posture (a moment of the slow walk, `DEFAULT_START`) into the tripod took the second step
/// at 100 mm/s, and 8 of the tuning seeds 4000–4049 had a moment with two legs down in it; with
/// the load condition none of them has one after the first step, at 80, 90 or 100 mm/s, nor
/// loses support at any time.
#[test]
fn always_three_legs_down_and_body_height_within_a_quarter_of_nominal() {
    for v in speeds() {
        let s = walk(v, 20.0);
        let trace = record(&s);
        let nominal = s.body.nominal_height();
        let walking = after_steps(&trace, 1).unwrap();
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

/// The smallest margin asserted once walking, mm: the load condition of lift-off keeps the
/// centre of mass 1.5 mm inside the polygon of the tarsi that stay down when a leg lifts
/// (`LoadGate::margin`), and the walk then moves it a little closer to an edge. Measured over
/// seeds 0–19, 20 s each, every 10 mm/s: worst 1.37 mm (at 100 mm/s; 1.33 mm before
/// contralateral rule 3 lost its onset). Before the load condition, 2 runs of 20 at
/// 100 mm/s lost support for 5 ms (worst margin −2.15 mm).
const MIN_MARGIN: f64 = 0.5;

/// From the default start with 20 seeds of the legs' variability (seeds 0–19; the tuning saw
/// 1000–1002 and 4000–6059 only), once every leg has made its first step, the centre of mass
/// stays inside the support polygon at every time step (no `SupportLost` event, no sample
/// unsupported) with at least `MIN_MARGIN` to spare, at every 10 mm/s of the range. Prints the
/// worst margin per speed.
#[test]
fn once_walking_the_centre_of_mass_stays_inside_the_support_polygon_at_every_speed() {
    let mut failures = Vec::new();
    for v in speeds() {
        let mut worst = f64::INFINITY;
        for seed in 0..20 {
            let mut s = walk(v, 20.0);
            s.seed = seed;
            let trace = record(&s);
            let walking = after_steps(&trace, 1).unwrap();
            let m = GaitMetrics::compute(&trace, walking);
            worst = worst.min(m.min_stability_margin);
            if m.support_losses > 0
                || m.time_unsupported > 0.0
                || m.min_stability_margin < MIN_MARGIN
            {
                failures.push(format!(
                    "{v} mm/s, seed {seed}: margin {:.2} mm, {} losses, {:.3} s unsupported",
                    m.min_stability_margin, m.support_losses, m.time_unsupported
                ));
            }
        }
        eprintln!("{v:5} mm/s: worst margin {worst:.2} mm over 20 seeds");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The flag, the events and the metrics agree with the margin, and the body's documented
/// response to lost support (it sinks towards the ground) happens, when support is lost: with
/// all rules off and without the load condition of lift-off the legs step as independent
/// clocks and the insect loses its support.
#[test]
fn lost_support_is_flagged_counted_and_the_body_sinks() {
    let mut s = walk(60.0, 20.0);
    s.coordination.enable_only(&[]);
    s.step.load_gate.enabled = false;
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

/// With all rules off, the load condition of lift-off alone keeps the insect on its legs:
/// the legs are held in stance by their load again and again, and support is never lost.
#[test]
fn with_all_rules_off_the_load_condition_alone_keeps_support() {
    let mut s = walk(60.0, 20.0);
    s.coordination.enable_only(&[]);
    let m = GaitMetrics::compute(&record(&s), 2.0);
    assert_eq!(m.support_losses, 0);
    assert!(m.load_holds > 20, "{} load holds", m.load_holds);
}

/// Random starts too: once recovered (five steps of every leg), support holds at every time
/// step at every 10 mm/s, for 20 seeds each (seeds 100–119; before the load condition of
/// lift-off, 4 of 200 runs lost it for moments).
#[test]
fn after_random_starts_support_holds_once_recovered() {
    let mut failures = Vec::new();
    let mut worst = f64::INFINITY;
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
            worst = worst.min(m.min_stability_margin);
            if m.support_losses > 0
                || m.time_unsupported > 0.0
                || m.min_stability_margin < MIN_MARGIN
            {
                failures.push(format!(
                    "{v} mm/s, seed {seed}: {:.3} s unsupported, margin {:.2}",
                    m.time_unsupported, m.min_stability_margin
                ));
            }
        }
    }
    eprintln!("random starts: worst margin {worst:.2} mm once recovered");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
