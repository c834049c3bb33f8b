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

/// "wave gait; L3, L2, L1 R3, … lift in turn; 2 legs in swing at most; TCS 0.12".
pub fn step_pattern(m: &GaitMetrics) -> String {
    let order = lift_order(m);
    let lifting = if order.is_empty() {
        "no complete steps yet".to_string()
    } else {
        format!("{} lift in turn", order.join(", then "))
    };
    format!(
        "{} gait; {lifting}; {} legs in swing at most; tripod coordination strength {:.2}",
        m.gait, m.max_legs_in_swing, m.tcs
    )
}
