//! Plots in words: the text alternative of the step pattern, from the gait metrics of the
//! window (what a screen reader says, and what the page shows under the plot).

use carausius_sim::GaitMetrics;

/// Legs whose mean phases are closer than this (fraction of a step cycle) lift together.
const TOGETHER: f64 = 0.08;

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
    let mut groups: Vec<(f64, Vec<&str>)> = Vec::new();
    for (phase, leg) in legs {
        match groups.last_mut() {
            Some((last, g)) if phase - *last < TOGETHER => {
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
            && first + 1.0 - last < TOGETHER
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
    if m.legs.iter().any(|l| l.steps < STEPS_TO_NAME_A_GAIT) {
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
}
