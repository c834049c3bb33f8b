use carausius_sim::metrics::*;
use carausius_sim::*;
fn sig(tr: &Trace, from: f64) -> [f64; 6] {
    let c = phases_per_cycle(tr, from);
    LegId::ALL
        .map(|l| circular_mean(c.iter().filter_map(|(_, r)| r[l.index()])).unwrap_or(f64::NAN))
}
fn mirrored(s: &[f64; 6]) -> [f64; 6] {
    let r1 = s[3];
    LegId::ALL.map(|l| (s[l.contralateral().index()] - r1).rem_euclid(1.0))
}
fn worst(tr: &Trace, from: f64, s: &[f64; 6]) -> f64 {
    phases_per_cycle(tr, from)
        .iter()
        .flat_map(|(_, r)| {
            r.iter()
                .zip(s)
                .filter_map(|(p, q)| p.map(|p| phase_distance(p, *q)))
        })
        .fold(0.0, f64::max)
}
fn after(tr: &Trace, n: usize) -> f64 {
    lift_offs(tr)
        .iter()
        .map(|l| l.get(n - 1).copied().unwrap_or(1e9))
        .fold(0.0, f64::max)
}
fn fails(base: &Scenario, v: f64) -> usize {
    let normal = sig(
        &Trace::record(
            &Scenario {
                speed: v,
                duration: 40.0,
                ..base.clone()
            },
            0.01,
        )
        .unwrap(),
        15.0,
    );
    let mut n = 0;
    for (start, seeds) in [
        (StartPosture::Random, 0..50u64),
        (StartPosture::ContralateralEqual, 0..5),
    ] {
        for seed in seeds {
            let s = Scenario {
                speed: v,
                duration: 40.0 * 16.0 / v.max(16.0) + 4.0,
                seed,
                start: start.clone(),
                ..base.clone()
            };
            let tr = Trace::record(&s, 0.01).unwrap();
            let t = after(&tr, 5);
            let ov = ipsilateral_overlaps(&swings(&tr), t);
            let e = worst(&tr, t, &normal).min(worst(&tr, t, &mirrored(&normal)));
            if ov > 0 || e > 0.1 {
                n += 1;
            }
        }
    }
    n
}
fn main() {
    let base: Scenario = std::env::var("SCN")
        .ok()
        .map(|j| serde_json::from_str(&j).unwrap())
        .unwrap_or_default();
    let mut variants = Vec::new();
    for g2i in [0.35, 0.4] {
        for g3i in [0.15, 0.25] {
            for on in [0.75, 0.8, 0.85] {
                for g1 in [1.0] {
                    let mut s = base.clone();
                    s.coordination.rule2_ipsi.gain = g2i;
                    s.coordination.rule3_ipsi.gain = g3i;
                    s.coordination.rule3_onset_slow = on;
                    s.coordination.rule1.gain = g1;
                    s.coordination.rule1_contra.gain = g1;
                    variants.push((format!("g2i{g2i} g3i{g3i} on{on} g1{g1}"), s));
                }
            }
        }
    }
    for (name, sc) in variants {
        let f20 = fails(&sc, 20.0);
        let f80 = fails(&sc, 80.0);
        let mut line = String::new();
        for v in [10.0, 100.0] {
            let tr = Trace::record(
                &Scenario {
                    speed: v,
                    duration: 30.0,
                    ..sc.clone()
                },
                0.01,
            )
            .unwrap();
            let m = GaitMetrics::compute(&tr, 8.0);
            line += &format!(
                " v{v}: tcs{:.2} mx{} mg{:.1}",
                m.tcs, m.max_legs_in_swing, m.min_stability_margin
            );
        }
        println!("{name:34} f20 {f20:2} f80 {f80:2} {line}");
    }
}
