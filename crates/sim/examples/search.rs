use carausius_sim::metrics::*;
use carausius_sim::*;
fn cv(trace: &Trace, from: f64) -> f64 {
    let sw = swings(trace);
    let mut worst: f64 = 0.0;
    for s in sw.iter() {
        let st: Vec<f64> = s
            .windows(2)
            .filter(|w| w[0].touchdown >= from)
            .map(|w| w[1].lift_off - w[0].touchdown)
            .collect();
        if st.len() < 2 {
            return 9.0;
        }
        let m = st.iter().sum::<f64>() / st.len() as f64;
        let v = st.iter().map(|x| (x - m).powi(2)).sum::<f64>() / st.len() as f64;
        worst = worst.max(v.sqrt() / m);
    }
    worst
}
fn main() {
    let base: Scenario = std::env::var("SCN")
        .ok()
        .map(|j| serde_json::from_str(&j).unwrap())
        .unwrap_or_default();
    let variants: Vec<(String, Scenario)> = {
        let mut v = Vec::new();
        for g2i in [0.3, 0.5] {
            for g3c in [0.1, 0.2, 0.3] {
                for g2c in [0.14, 0.3] {
                    for g3i in [0.25, 0.4] {
                        let mut s = base.clone();
                        s.coordination.rule2_ipsi.gain = g2i;
                        s.coordination.rule3_contra.gain = g3c;
                        s.coordination.rule2_contra.gain = g2c;
                        s.coordination.rule3_ipsi.gain = g3i;
                        v.push((format!("g2i{g2i} g3c{g3c} g2c{g2c} g3i{g3i}"), s));
                    }
                }
            }
        }
        v
    };
    for (name, sc) in variants {
        let mut line = format!("{name:40}");
        for v in [10.0, 20.0, 40.0, 70.0, 100.0] {
            let s = Scenario {
                speed: v,
                duration: 40.0,
                ..sc.clone()
            };
            let tr = Trace::record(&s, 0.01).unwrap();
            let m = GaitMetrics::compute(&tr, 15.0);
            line += &format!(
                " | v{v}: tcs{:.2} cv{:.2} mx{} ov{} mg{:.1} c{:.2}",
                m.tcs,
                cv(&tr, 15.0),
                m.max_legs_in_swing,
                m.ipsilateral_overlaps,
                m.min_stability_margin,
                phase_distance(m.legs[3].phase, 0.0)
            );
        }
        println!("{line}");
    }
}
