//! The cable plane: local coordinates, vertical cables, and the force/tangent maps.

use cdpr::cable::{CableModel, CableParams, CablePlane, CableSolver};
use nalgebra::{Vector2, Vector3};

const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

#[test]
fn local_coordinates() {
    let a = Vector3::new(-2.5, -2.25, 4.0);
    let m = Vector3::new(0.5, 1.75, 1.0);
    let p = CablePlane::new(&a, &m, &G).unwrap();
    assert!((p.x_m - 5.0).abs() < 1e-15 && (p.z_m + 3.0).abs() < 1e-15);
    assert!((p.x_hat - Vector3::new(0.6, 0.8, 0.0)).norm() < 1e-15);
    assert_eq!(p.z_hat, Vector3::z());
    assert!((p.to_base(&p.end_point()) - m).norm() < 1e-15);
    assert!((p.chord_m() - (a - m).norm()).abs() < 1e-15);
}

#[test]
fn vertical_cable_has_a_horizontal_x_hat_and_zero_x() {
    let a = Vector3::new(1.0, 2.0, 5.0);
    for m in [Vector3::new(1.0, 2.0, 1.0), Vector3::new(1.0, 2.0, 9.0)] {
        let p = CablePlane::new(&a, &m, &G).unwrap();
        assert_eq!(p.x_m, 0.0);
        assert!((p.x_hat.norm() - 1.0).abs() < 1e-15 && p.x_hat.dot(&p.z_hat).abs() < 1e-15);
        assert!((p.to_base(&p.end_point()) - m).norm() < 1e-15);
        // The cable model gives H = 0, so the force is vertical whatever x̂ is.
        let s = CableSolver::new(CableModel::ElasticCatenary, CableParams::steel(0.005, 9.81));
        let sol = s.solve_tension(p.x_m, p.z_m, 100.0);
        let f = p.force_on_platform(sol.h_n, sol.v_n);
        assert!(f.x == 0.0 && f.y == 0.0);
        // Hanging below the anchor the cable pulls up; standing above it pulls down.
        assert_eq!(f.z.signum(), (a.z - m.z).signum());
    }
    assert!(CablePlane::new(&a, &a, &G).is_none());
    assert!(CablePlane::new(&a, &Vector3::new(f64::NAN, 0.0, 0.0), &G).is_none());
}

#[test]
fn force_tangent_and_pull_direction() {
    let a = Vector3::new(0.0, 0.0, 4.0);
    let m = Vector3::new(3.0, 4.0, 1.0);
    let p = CablePlane::new(&a, &m, &G).unwrap();
    let (h, v) = (150.0, -80.0);
    let f = p.force_on_platform(h, v);
    // −(H x̂ + V ẑ): towards the anchor horizontally, upwards since V < 0.
    assert!((f - Vector3::new(-90.0, -120.0, 80.0)).norm() < 1e-12);
    let t = p.tangent_at_platform(h, v).unwrap();
    assert!((t.norm() - 1.0).abs() < 1e-15);
    assert!((p.pull_direction(h, v).unwrap() * f64::hypot(h, v) - f).norm() < 1e-12);
    assert!(p.tangent_at_platform(0.0, 0.0).is_none());
    // Straight cable: the pull is along u = (a − M)/|a − M|, as in the structure matrix.
    let s = CableSolver::new(CableModel::Straight, CableParams::new(0.0, None));
    let sol = s.solve_tension(p.x_m, p.z_m, 100.0);
    let u = (a - m).normalize();
    assert!((p.pull_direction(sol.h_n, sol.v_n).unwrap() - u).norm() < 1e-15);
    // Curve points map into B between the anchor and the platform point.
    let c = CableSolver::new(CableModel::Catenary, CableParams::steel(0.005, 9.81));
    let sol = c.solve_tension(p.x_m, p.z_m, 60.0);
    let pts = c.curve_points(sol.h_n, sol.v_n, sol.length_m, 5);
    assert!((p.to_base(&pts[0]) - a).norm() < 1e-15);
    assert!((p.to_base(&pts[4]) - m).norm() < 1e-11);
    assert!((p.to_base(&Vector2::new(1.0, 0.0)) - a - p.x_hat).norm() < 1e-15);
}

#[test]
fn tilted_gravity_defines_up() {
    let g = Vector3::new(0.0, -9.81, 0.0);
    let p = CablePlane::new(&Vector3::zeros(), &Vector3::new(3.0, -4.0, 0.0), &g).unwrap();
    assert_eq!(p.z_hat, Vector3::y());
    assert!((p.x_m - 3.0).abs() < 1e-15 && (p.z_m + 4.0).abs() < 1e-15);
}

#[test]
fn force_jacobian_in_base_matches_finite_differences() {
    let s = CableSolver::new(CableModel::ElasticCatenary, CableParams::steel(0.005, 9.81));
    let a = Vector3::new(-2.5, -2.25, 4.0);
    for m in [
        Vector3::new(0.3, 0.4, 1.2),
        Vector3::new(-2.0, -1.0, 0.5),
        Vector3::new(1.0, 1.0, 4.5),
    ] {
        let p = CablePlane::new(&a, &m, &G).unwrap();
        let sol = s.solve_tension(p.x_m, p.z_m, 150.0);
        let l0 = sol.length_m;
        let (df_dm, df_dl) = p.force_jacobian(sol.h_n, &s.sensitivity(&sol).unwrap());
        let force = |m: Vector3<f64>, l0: f64| {
            let q = CablePlane::new(&a, &m, &G).unwrap();
            let r = s.solve_length(q.x_m, q.z_m, l0);
            assert!(r.status.is_converged());
            q.force_on_platform(r.h_n, r.v_n)
        };
        let h = 1e-7;
        for k in 0..3 {
            let e = Vector3::ith(k, h);
            let fd = (force(m + e, l0) - force(m - e, l0)) / (2.0 * h);
            assert!(
                (df_dm.column(k) - fd).norm() < 1e-5 * df_dm.norm(),
                "col {k}: {fd:?} vs {:?}",
                df_dm.column(k)
            );
        }
        let fd = (force(m, l0 + h) - force(m, l0 - h)) / (2.0 * h);
        assert!((df_dl - fd).norm() < 1e-5 * df_dl.norm());
    }
}

#[test]
fn vertical_up_gives_the_general_formula_bit_for_bit() {
    // Gravity along −z takes a shortcut (no products by ẑ's zero components): the same
    // numbers as the general projection `z = d·ẑ`, `d_h = d − z ẑ`.
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 8.0 - 4.0
    };
    for _ in 0..2000 {
        let a = Vector3::new(next(), next(), next());
        let m = Vector3::new(next(), next(), next());
        let p = CablePlane::with_up(&a, &m, &Vector3::z()).unwrap();
        let d = m - a;
        let z = Vector3::z();
        let z_m = d.dot(&z);
        let dh = d - z * z_m;
        let hn = dh.norm();
        assert_eq!(p.z_m.to_bits(), z_m.to_bits());
        assert_eq!(p.x_m.to_bits(), hn.to_bits());
        for (x, y) in p.x_hat.iter().zip((dh / hn).iter()) {
            assert_eq!(x.to_bits(), y.to_bits());
        }
    }
}
