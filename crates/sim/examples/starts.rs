use carausius_sim::metrics::*;
use carausius_sim::*;
fn main() {
    let v: f64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let seeds: Vec<u64> = std::env::args()
        .skip(2)
        .map(|s| s.parse().unwrap())
        .collect();
    let sig = |tr: &Trace, from: f64| {
        let c = phases_per_cycle(tr, from);
        LegId::ALL
            .map(|l| circular_mean(c.iter().filter_map(|(_, r)| r[l.index()])).unwrap_or(-1.0))
    };
    let base = Trace::record(
        &Scenario {
            speed: v,
            duration: 40.0,
            ..Scenario::default()
        },
        0.01,
    )
    .unwrap();
    println!(
        "normal {:?}",
        sig(&base, 15.0).map(|x| (x * 100.0).round() / 100.0)
    );
    if std::env::var("ROWS").is_ok() {
        rows(v, seeds[0]);
        return;
    }
    for seed in seeds {
        let s = Scenario {
            speed: v,
            duration: 40.0,
            seed,
            start: StartPosture::Random,
            ..Scenario::default()
        };
        let tr = Trace::record(&s, 0.01).unwrap();
        for from in [5.0, 10.0, 20.0, 30.0] {
            println!(
                "seed {seed} from {from}: {:?}",
                sig(&tr, from).map(|x| (x * 100.0).round() / 100.0)
            );
        }
    }
}
#[allow(dead_code)]
fn rows(v: f64, seed: u64) {
    let s = Scenario {
        speed: v,
        duration: 40.0,
        seed,
        start: StartPosture::Random,
        ..Scenario::default()
    };
    let tr = Trace::record(&s, 0.01).unwrap();
    for (t, r) in phases_per_cycle(&tr, 3.0) {
        println!(
            "{t:.2} {:?}",
            r.map(|x| x.map(|x| (x * 100.0).round() / 100.0))
        );
    }
}
