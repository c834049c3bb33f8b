//! Plots in words: the text alternative of the step pattern, from the gait metrics of the
//! window (what a screen reader says, and what the page shows under the plot).

use carausius_sim::{GaitMetrics, Simulation, Wait};

/// Legs whose mean phases are closer than this (fraction of a step cycle) lift together, if
/// they are also in the air together for most of a swing (see [`together`]).
const TOGETHER: f64 = 0.08;

/// The phase difference under which two legs lift together: [`TOGETHER`], or half a swing's
/// share of the step cycle if that is less. A slow walk's swings are short against its long
/// power strokes, so that legs lifting one after the other are close in phase, yet never in
/// the air together.
fn together(m: &GaitMetrics) -> f64 {
    let swing = m.swing_duration / m.period;
    if swing.is_finite() && swing > 0.0 {
        TOGETHER.min(0.5 * swing)
    } else {
        TOGETHER
    }
}

/// The body's speed, and why it is below the commanded one where it is: `40 mm/s`, or
/// `12 of 40 mm/s · the body slows: …`.
pub fn walking(sim: &Simulation) -> String {
    let (body, commanded) = (sim.body_speed(), sim.speed());
    let verb = if body < 0.5 { "waits" } else { "slows" };
    let why = match sim.wait() {
        Wait::No => return format!("{commanded:.0} mm/s"),
        Wait::Support => {
            format!("the body {verb}: the legs on the ground carry it no further until a leg lands")
        }
        Wait::Extended(leg) => {
            format!(
                "the body {verb} for {leg}, which cannot follow further until another leg lands"
            )
        }
    };
    format!("{body:.0} of {commanded:.0} mm/s · {why}")
}

/// The order in which the legs lift, as groups that lift together, starting with the group of
/// a hind leg: `["L3", "L2", "L1 R3", …]`.
pub fn lift_order(m: &GaitMetrics) -> Vec<String> {
    let mut legs: Vec<(f64, &'static str)> = m
        .legs
        .iter()
        .filter(|l| l.steps > 0 && l.phase.is_finite())
        .map(|l| (l.phase.rem_euclid(1.0), l.leg.name()))
        .collect();
    carausius_sim::order::sort_by(&mut legs, |p, q| p.0.total_cmp(&q.0));
    let together = together(m);
    let mut groups: Vec<(f64, Vec<&str>)> = Vec::new();
    for (phase, leg) in legs {
        match groups.last_mut() {
            Some((last, g)) if phase - *last < together => {
                *last = phase;
                g.push(leg);
            }
            _ => groups.push((phase, vec![leg])),
        }
    }
    // The cycle closes: a last group close to the first (across phase 1 = 0) joins it.
    if groups.len() > 1 {
        let first = groups[0].0;
        if let Some((last, _)) = groups.last()
            && first + 1.0 - last < together
        {
            let (_, g) = groups.pop().unwrap_or_default();
            groups[0].1.splice(0..0, g);
        }
    }
    let mut names: Vec<String> = groups.into_iter().map(|(_, g)| g.join(" ")).collect();
    if let Some(k) = names.iter().position(|g| g.contains('3')) {
        names.rotate_left(k);
    }
    names
}

/// Complete steps of every leg in the window before a gait is named: two steps of the reference
/// leg make the first step cycle, against which the others' phases are measured (with fewer,
/// every phase reads 0 and all six legs would seem to lift together).
const STEPS_TO_NAME_A_GAIT: usize = 2;

/// "wave gait; L3, L2, L1 R3, … lift in turn; 2 legs in swing at most; TCS 0.12"; before every
/// leg has made its first complete steps no gait is named ("no complete steps yet; 1 leg in
/// swing at most").
pub fn step_pattern(m: &GaitMetrics) -> String {
    let swing = match m.max_legs_in_swing {
        1 => "1 leg in swing at most".to_string(),
        n => format!("{n} legs in swing at most"),
    };
    if m.legs
        .iter()
        .any(|l| !l.lost && l.steps < STEPS_TO_NAME_A_GAIT)
    {
        return format!("no complete steps yet; {swing}");
    }
    let order = lift_order(m);
    format!(
        "{} gait; {} lift in turn; {swing}; tripod coordination strength {:.2}",
        m.gait,
        order.join(", then "),
        m.tcs
    )
}

#[cfg(test)]
mod tests {
    use carausius_sim::{GaitMetrics, Scenario, Trace};

    /// The metrics of the default walk at `duration`, over the window from `from` on.
    fn metrics_after(duration: f64, from: f64) -> GaitMetrics {
        let s = Scenario {
            duration,
            ..Scenario::default()
        };
        GaitMetrics::compute(&Trace::record(&s, 0.01).unwrap(), from)
    }

    /// Before the first complete steps no gait is named; after them it is, with its lift order.
    #[test]
    fn no_gait_is_named_before_the_first_complete_steps() {
        // At 0.05 s no step yet; at 1.78 s, in the page's window from 1 s on, a step of each
        // leg but no step cycle of the reference leg (every phase would read 0, and all six
        // legs seem to lift together).
        for (t, from) in [(0.05, 0.0), (1.78, 1.0)] {
            let early = super::step_pattern(&metrics_after(t, from));
            assert!(
                early.starts_with("no complete steps yet; "),
                "{t} s: {early}"
            );
            assert!(!early.contains("gait"), "{t} s: {early}");
        }
        let later = super::step_pattern(&metrics_after(8.0, 1.0));
        assert!(
            later.contains(" gait; ") && later.contains("lift in turn"),
            "{later}"
        );
    }

    /// Legs named as lifting together are in the air together: a group of n legs only where
    /// n legs swing at once, at every speed of the slider and from several seeds.
    #[test]
    fn legs_named_together_swing_together() {
        // From the slowest walk (0 is standing) to the top, every 5 mm/s.
        let (_, top) = carausius_sim::controls::SPEED.range;
        let mut speed = 5.0;
        while speed <= top {
            for seed in 0..3 {
                let s = Scenario {
                    duration: 14.0,
                    speed,
                    seed,
                    ..Scenario::default()
                };
                let m = GaitMetrics::compute(&Trace::record(&s, 0.01).unwrap(), 8.0);
                let biggest = super::lift_order(&m)
                    .iter()
                    .map(|g| g.split(' ').count())
                    .max()
                    .unwrap_or(0);
                assert!(
                    biggest <= m.max_legs_in_swing,
                    "{speed} mm/s, seed {seed}: {:?} with {} in swing at most",
                    super::lift_order(&m),
                    m.max_legs_in_swing
                );
            }
            speed += 5.0;
        }
    }

    /// A front leg held up at 60 mm/s: the body waits for it, and the clock line says so and
    /// why; once the leg is released it walks as commanded again.
    #[test]
    fn the_clock_line_says_when_and_why_the_body_waits() {
        use carausius_sim::{Hold, LegId, Simulation, Wait};
        let s = Scenario {
            speed: 60.0,
            seed: 5,
            duration: 10.0,
            holds: vec![Hold {
                leg: LegId::L1,
                start: 7.3,
                duration: 1.0,
            }],
            ..Scenario::default()
        };
        let mut sim = Simulation::new(&s).unwrap();
        let mut waited = None;
        while !sim.finished() {
            sim.step();
            let line = super::walking(&sim);
            if sim.wait() == Wait::No {
                assert_eq!(line, "60 mm/s");
            } else {
                assert!(line.contains(" of 60 mm/s · the body "), "{line}");
                waited.get_or_insert((sim.t, line));
            }
        }
        let (t, line) = waited.expect("the body waits while L1 is held");
        assert!(
            (7.3..8.3).contains(&t),
            "it waits during the hold, not at {t} s"
        );
        println!("{t:.3} s: {line}");
    }
}
