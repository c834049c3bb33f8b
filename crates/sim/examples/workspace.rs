use carausius_sim::geometry::*;
use glam::DVec3;
fn main() {
    let g = Geometry::default();
    let sp = carausius_sim::step_generator::StepParams::default();
    for leg in [LegId::L1, LegId::L2, LegId::L3, LegId::R2] {
        let k = LegKinematics::new(leg, &g);
        let plan = sp.plan(leg.segment());
        println!("{leg} axis {:?}", k.axis);
        for z in [-9.0, -4.0] {
            let mut x = plan.pep - 8.0;
            while x <= plan.aep + 8.0 {
                let p = DVec3::new(x, leg.sign() * plan.lateral, z);
                let q = k.inverse(p);
                match q {
                    Ok(q) => println!(
                        "  z{z} x{x:6.1} a{:6.1} b{:6.1} g{:6.1} reach {}",
                        q.alpha.to_degrees(),
                        q.beta.to_degrees(),
                        q.gamma.to_degrees(),
                        k.within_reach(p)
                    ),
                    Err(e) => println!("  x{x:6.1} {e}"),
                }
                x += 2.0;
            }
        }
    }
}
