use carausius_sim::metrics::*;
use carausius_sim::*;
fn main() {
    let base: Scenario = std::env::var("SCN")
        .ok()
        .map(|j| serde_json::from_str(&j).unwrap())
        .unwrap_or_default();
    let mut variants = Vec::new();
    for g2c in [0.14, 0.25, 0.4] {
        for g3c in [0.1, 0.2, 0.3] {
            for on in [0.4, 0.5, 0.6] {
                for d2 in [0.04, 0.08] {
                    let mut s = base.clone();
                    s.coordination.rule2_contra.gain = g2c;
                    s.coordination.rule3_contra.gain = g3c;
                    s.coordination.rule3_contra_onset = on;
                    s.coordination.rule2_duration = d2;
                    variants.push((format!("g2c{g2c} g3c{g3c} on{on} d2{d2}"), s));
                }
            }
        }
    }
    for (name, sc) in variants {
        let mut line = format!("{name:32}");
        let mut score = 0.0;
        for v in [10.0, 20.0, 50.0, 80.0, 100.0] {
            let s = Scenario {
                speed: v,
                duration: 40.0,
                ..sc.clone()
            };
            let tr = Trace::record(&s, 0.01).unwrap();
            let m = GaitMetrics::compute(&tr, 15.0);
            let c = phase_distance(m.legs[3].phase, 0.5);
            score += c;
            if v == 100.0 {
                score += (0.8 - m.tcs).max(0.0);
            }
            if v <= 20.0 && m.min_stability_margin < 0.5 {
                score += 0.3;
            }
            if v <= 20.0 && m.max_legs_in_swing > 2 {
                score += 0.3;
            }
            line += &format!(
                " | {v}: t{:.2} mx{} mg{:.1} c{:.2}",
                m.tcs, m.max_legs_in_swing, m.min_stability_margin, c
            );
        }
        println!("{score:.2} {line}");
    }
}
