use carausius_sim::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let speeds: Vec<f64> = if args.len() > 1 {
        args[1..].iter().map(|s| s.parse().unwrap()).collect()
    } else {
        vec![10.0, 20.0, 40.0, 60.0, 80.0, 100.0]
    };
    for v in speeds {
        let base: Scenario = std::env::var("SCN")
            .ok()
            .map(|j| serde_json::from_str(&j).unwrap())
            .unwrap_or_default();
        let sc = Scenario {
            speed: v,
            duration: 30.0,
            ..base
        };
        let tr = match Trace::record(&sc, 0.01) {
            Ok(t) => t,
            Err(e) => {
                println!("err {e}");
                return;
            }
        };
        let m = GaitMetrics::compute(&tr, 10.0);
        println!(
            "v={v:5} tcs={:.2} gait={} swing={:.3} stance={:.3} period={:.3} maxsw={} minc={} margin={:.2} h=[{:.2},{:.2}] ipsi_ov={} hist={:?}",
            m.tcs,
            m.gait,
            m.swing_duration,
            m.stance_duration,
            m.period,
            m.max_legs_in_swing,
            m.min_legs_in_contact,
            m.min_stability_margin,
            m.body_height_min,
            m.body_height_max,
            m.ipsilateral_overlaps,
            m.legs_in_swing.map(|x| (x * 100.0).round() / 100.0)
        );
        for l in &m.legs {
            print!(
                " {}:ph{:.2} st{} pep{:.1} aep{:.1}",
                l.leg, l.phase, l.steps, l.pep, l.aep
            );
        }
        println!();
        let ext = tr
            .events
            .iter()
            .filter(|e| e.kind == EventKind::ExtendedLiftOff)
            .count();
        println!("  extended lift-offs {ext}");
    }
}
