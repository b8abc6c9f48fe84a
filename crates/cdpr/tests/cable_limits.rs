//! Limits and closed forms of the cable models: w → 0 (straight), EA → ∞ (inextensible),
//! small sag (parabolic), the level span, vertical and nearly vertical cables.

use cdpr::cable::{CableModel, CableParams, CableSolver, CableStatus};

fn steel5() -> CableParams {
    CableParams::steel(0.005, 9.81)
}

#[test]
fn names_round_trip() {
    for m in CableModel::ALL {
        assert_eq!(m.name().parse::<CableModel>().ok(), Some(m));
    }
    assert_eq!(
        ("elastic-catenary").parse::<CableModel>().ok(),
        Some(CableModel::ElasticCatenary)
    );
    assert_eq!(("irvine").parse::<CableModel>().ok(), None);
}

#[test]
fn weightless_catenary_is_the_straight_cable() {
    let (x, z, tau) = (3.0, -4.0, 200.0);
    let straight = CableSolver::new(CableModel::Straight, steel5()).solve_tension(x, z, tau);
    assert_eq!(straight.length_m, 5.0);
    assert_eq!((straight.h_n, straight.v_n), (120.0, -160.0));
    for w in [0.0, 1e-12, 1e-9] {
        let cat = CableSolver::new(CableModel::Catenary, CableParams::new(w, None))
            .solve_tension(x, z, tau);
        assert!(cat.status.is_converged());
        assert!(
            (cat.length_m - 5.0).abs() < 1e-11 + w,
            "w = {w}: L0 {}",
            cat.length_m
        );
        assert!((cat.h_n - 120.0).abs() < 1e-8 && (cat.v_n + 160.0).abs() < 1e-8);
        assert!(cat.sag_correction_m < 1e-12 && cat.max_deflection_m < 1e-9);
    }
    // The elastic catenary tends to the massless elastic cable.
    let ea = 1.0e5;
    let el = CableSolver::new(CableModel::Elastic, CableParams::new(1.0, Some(ea)))
        .solve_tension(x, z, tau);
    assert!((el.length_m - 5.0 / (1.0 + tau / ea)).abs() < 1e-15);
    let ec = CableSolver::new(
        CableModel::ElasticCatenary,
        CableParams::new(1e-10, Some(ea)),
    )
    .solve_tension(x, z, tau);
    assert!((ec.length_m - el.length_m).abs() < 1e-10);
    assert!((ec.elongation_m - el.elongation_m).abs() < 1e-10);
}

#[test]
fn stiff_elastic_catenary_is_the_catenary() {
    let w = 0.98;
    let cat = CableSolver::new(CableModel::Catenary, CableParams::new(w, None));
    for (x, z, tau) in [(7.0, -3.0, 80.0), (10.0, 2.0, 300.0), (0.5, 12.0, 900.0)] {
        let a = cat.solve_tension(x, z, tau);
        for ea in [1e16, 1e20, f64::INFINITY] {
            let b = CableSolver::new(CableModel::ElasticCatenary, CableParams::new(w, Some(ea)))
                .solve_tension(x, z, tau);
            assert!(b.status.is_converged());
            assert!(
                (a.length_m - b.length_m).abs() < 1e-11,
                "EA {ea}: {} vs {}",
                a.length_m,
                b.length_m
            );
            assert!(b.elongation_m.abs() < 1e-11);
        }
        // Inextensible: the arc is the unstrained length.
        assert_eq!(a.arc_length_m, a.length_m);
        assert_eq!(a.elongation_m, 0.0);
    }
}

#[test]
fn small_sag_matches_the_parabola() {
    // ε = w L_s/τ = 1e-3: parabolic ΔL = w² x² L_s/(24 τ²), deflection = w x L_s/(8 τ).
    let w = 0.5;
    let solver = CableSolver::new(CableModel::Catenary, CableParams::new(w, None));
    for (x, z) in [(10.0, 0.0), (8.0, -6.0), (6.0, 8.0), (1.0, -9.0)] {
        let chord: f64 = f64::hypot(x, z);
        let tau = w * chord / 1e-3;
        let sol = solver.solve_tension(x, z, tau);
        assert!(sol.status.is_converged());
        let dl = w * w * x * x * chord / (24.0 * tau * tau);
        let sag = w * x * chord / (8.0 * tau);
        let e_dl = (sol.sag_correction_m - dl).abs() / dl;
        let e_sag = (sol.max_deflection_m - sag).abs() / sag;
        assert!(
            e_dl < 3e-3 && e_sag < 3e-3,
            "({x}, {z}): ΔL rel err {e_dl:e}, sag rel err {e_sag:e}"
        );
    }
}

#[test]
fn level_span_closed_forms() {
    for (w, l, h) in [
        (0.2_f64, 5.0_f64, 1000.0_f64),
        (1.0, 12.0, 50.0),
        (2.5, 20.0, 30.0),
        (0.6, 1.0, 0.5),
    ] {
        let u = w * l / (2.0 * h);
        let arc = 2.0 * h / w * u.sinh();
        let sag = h / w * (u.cosh() - 1.0);
        let tau = h.hypot(w * arc / 2.0);
        let solver = CableSolver::new(CableModel::Catenary, CableParams::new(w, None));
        let sol = solver.solve_tension(l, 0.0, tau);
        assert!(sol.status.is_converged());
        assert!(((sol.h_n - h) / h).abs() < 1e-10);
        assert!(
            (sol.max_deflection_m - sag).abs() < 1e-12 * l.max(sag),
            "sag {} vs {sag}",
            sol.max_deflection_m
        );
        assert!(
            (sol.sag_correction_m - (arc - l)).abs() < 1e-11 * l,
            "ΔL {} vs {}",
            sol.sag_correction_m,
            arc - l
        );
        // Both ends carry the same tension on a level span.
        assert!((sol.tension_anchor_n - tau).abs() < 1e-9 * tau);
        let back = solver.solve_length(l, 0.0, arc);
        assert!(back.status.is_converged());
        assert!(((back.h_n - h) / h).abs() < 1e-9);
    }
}

#[test]
fn vertical_cables_closed_form_and_continuity() {
    let p = steel5();
    let w = p.weight_per_m_n;
    for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
        let s = CableSolver::new(model, p);
        for (z, tau) in [(-6.0, 100.0), (6.0, 100.0), (-0.5, 50.0), (15.0, 1000.0)] {
            let v = s.solve_tension(0.0, z, tau);
            assert!(v.status.is_converged(), "{model:?} z={z}");
            assert_eq!(v.h_n, 0.0);
            assert_eq!(v.v_n, tau * z.signum());
            assert!(v.residual < 1e-15);
            assert!(v.max_deflection_m == 0.0);
            if model == CableModel::Catenary {
                assert!((v.length_m - z.abs()).abs() < 1e-15);
            }
            // Anchor tension differs by the weight of the cable.
            assert!((v.tension_anchor_n - (tau - w * z.signum() * v.length_m)).abs() < 1e-9);
            // Nearly vertical cables converge to the same cable.
            for x in [1e-12, 1e-8, 1e-5] {
                let n = s.solve_tension(x, z, tau);
                assert!(
                    n.status.is_converged() && n.residual <= 1e-12,
                    "x = {x}: {:?}",
                    n.status
                );
                assert!(
                    (n.length_m - v.length_m).abs() < 1e-9,
                    "x = {x}: {} vs {}",
                    n.length_m,
                    v.length_m
                );
                assert!(n.h_n >= 0.0 && n.h_n < 1e-3 * tau);
            }
            // Given the length back.
            let back = s.solve_length(0.0, z, v.length_m);
            if model == CableModel::ElasticCatenary {
                assert!(back.status.is_converged());
                assert!(
                    (back.v_n - v.v_n).abs() < 1e-6 * tau,
                    "{} vs {}",
                    back.v_n,
                    v.v_n
                );
            } else {
                assert_eq!(back.status, CableStatus::Indeterminate);
            }
        }
    }
}

#[test]
fn upward_and_horizontal_cables() {
    let s = CableSolver::new(CableModel::ElasticCatenary, steel5());
    // Platform above the anchor, taut: the platform-end tangent points up.
    let up = s.solve_tension(3.0, 10.0, 200.0);
    assert!(up.status.is_converged() && up.v_n > 0.0);
    assert!(up.tension_anchor_n < up.tension_n);
    // Level and nearly level spans (V changes sign along the cable).
    for z in [0.0, 1e-9, -1e-9, 1e-3] {
        let h = s.solve_tension(15.0, z, 60.0);
        assert!(h.status.is_converged() && h.residual <= 1e-12);
        assert!(h.v_n > 0.0 && h.v_n - h.length_m * s.params.weight_per_m_n < 0.0);
    }
}

#[test]
fn straight_and_elastic_given_length() {
    let p = CableParams::new(1.0, Some(1e5));
    let e = CableSolver::new(CableModel::Elastic, p);
    let sol = e.solve_length(3.0, 4.0, 4.99);
    assert!(sol.status.is_converged());
    assert!((sol.tension_n - (5.0 / 4.99 - 1.0) * 1e5).abs() < 1e-9);
    assert_eq!(e.solve_length(3.0, 4.0, 5.01).status, CableStatus::Slack);
    let s = CableSolver::new(CableModel::Straight, p);
    assert_eq!(
        s.solve_length(3.0, 4.0, 4.99).status,
        CableStatus::Infeasible
    );
    assert_eq!(
        s.solve_length(3.0, 4.0, 5.0).status,
        CableStatus::Indeterminate
    );
    assert_eq!(s.solve_length(3.0, 4.0, 5.1).status, CableStatus::Slack);
    // Catenary with a length not longer than the chord cannot hang.
    let c = CableSolver::new(CableModel::Catenary, p);
    assert_eq!(
        c.solve_length(3.0, 4.0, 5.0).status,
        CableStatus::Infeasible
    );
}

#[test]
fn curve_points_run_from_anchor_to_end_and_stay_below_chord() {
    let s = CableSolver::new(
        CableModel::ElasticCatenary,
        CableParams::new(0.62784, Some(820510.0)),
    );
    let sol = s.solve_tension(7.0, -3.0, 150.0);
    let pts = s.curve_points(sol.h_n, sol.v_n, sol.length_m, 101);
    assert_eq!(pts[0].norm(), 0.0);
    assert!((pts[100].x - 7.0).abs() < 1e-11 && (pts[100].y + 3.0).abs() < 1e-11);
    let mut max_d: f64 = 0.0;
    for p in &pts {
        // signed distance: below the chord line is negative
        let d = (p.y * 7.0 - p.x * -3.0) / 58f64.sqrt();
        assert!(d <= 1e-12);
        max_d = max_d.max(-d);
    }
    assert!(max_d <= sol.max_deflection_m + 1e-15);
    assert!(max_d > 0.98 * sol.max_deflection_m);
    // The polyline length approaches the strained arc length from below.
    let poly: f64 = pts.windows(2).map(|p| (p[1] - p[0]).norm()).sum();
    assert!(poly <= sol.arc_length_m && sol.arc_length_m - poly < 1e-5);
}
