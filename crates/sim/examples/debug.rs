use carausius_sim::*;
fn main() {
    let v: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(100.0);
    let t_end: f64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(2.0);
    let sc = Scenario {
        speed: v,
        duration: t_end,
        ..Scenario::default()
    };
    let tr = Trace::record(&sc, 0.01).unwrap();
    let from: f64 = std::env::args()
        .nth(3)
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.0);
    for s in tr.samples.iter().filter(|s| s.t >= from).step_by(1) {
        let st: String = s
            .legs
            .iter()
            .map(|l| if l.contact { '_' } else { '^' })
            .collect();
        println!(
            "{:5.2} h{:6.2} p{:6.3} r{:6.3} {} x:{}",
            s.t,
            s.body_z,
            s.pitch,
            s.roll,
            st,
            s.legs
                .iter()
                .map(|l| format!("{:6.1}/{:5.1}", l.pos[0], l.pos[2]))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
}
