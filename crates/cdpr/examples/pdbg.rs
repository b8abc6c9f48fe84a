use cdpr::cable::pulley::{solve_tension, PulleyCable};
use cdpr::cable::{CableModel, CableParams, CablePlane, CableSolver};
use cdpr::kinematics::pulley::pulley_geometry;
use cdpr::model::Pulley;
use nalgebra::Vector3;
fn main() {
    let p = Pulley::new(0.13945827741308017, Vector3::new(0.0, 0.0, 1.0)).unwrap();
    let a = Vector3::new(4.886487270928409, -4.563133954700122, 6.34487029410597);
    let m = Vector3::new(4.540713049370972, -4.384451256069203, 5.769084993790819);
    let tau = 5.0;
    for d in [0.002, 0.004, 0.006, 0.008] {
        let solver = CableSolver::new(CableModel::ElasticCatenary, CableParams::steel(d, 9.81));
        let e = p.axis;
        let r = p.radius_m;
        let w = solver.params.weight_per_m_n;
        let g = pulley_geometry(&p, &a, &m).unwrap();
        let (mut swivel, mut phi) = (g.swivel, g.phi_rad);
        println!("d {d} w {w} straight phi {phi} swivel {:?}", swivel);
        for it in 0..30 {
            let c = a + (swivel * (1.0 + phi.cos()) + e * phi.sin()) * r;
            let plane = CablePlane::new(&c, &m, &Vector3::new(0.0, 0.0, -9.81)).unwrap();
            let sol = solver.solve_tension(plane.x_m, plane.z_m, tau);
            let va = sol.v_n - w * sol.length_m;
            let t = (plane.x_hat * sol.h_n + plane.z_hat * va).normalize();
            let perp = t - e * t.dot(&e);
            swivel = perp.normalize() * perp.dot(&swivel).signum();
            phi = t.dot(&swivel).atan2(-t.dot(&e));
            if it < 8 || it % 5 == 0 {
                println!(
                    " it {it} phi {phi} H {} V {} Va {va} x {} z {} swivel {:?}",
                    sol.h_n,
                    sol.v_n,
                    plane.x_m,
                    plane.z_m,
                    swivel.transpose()
                );
            }
        }
        let s = solve_tension(
            &PulleyCable {
                solver: &solver,
                pulley: &p,
                entry_m: a,
                up: Vector3::z(),
            },
            &m,
            tau,
            None,
        );
        println!(
            " ours phi {} H {} V {} L0s {} status {:?}",
            s.phi_rad, s.span.h_n, s.span.v_n, s.span.length_m, s.status
        );
    }
}
