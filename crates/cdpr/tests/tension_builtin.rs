//! Tension distribution on the built-in robots and on hand-made edge cases: tho8 at the
//! workspace centre is feasible for every method; warm start along a tho8 circle gives the
//! cold-start answers (with fewer iterations); malformed input gives a status, not a panic.

mod tension_common;

use cdpr::tension::{
    solve_tensions, TensionMethod, TensionReference, TensionSettings, TensionSolution,
    TensionSolver, TensionStatus,
};
use nalgebra::DMatrix;
use tension_common::{bound_violation, residual, robot_problem, settings, RobotProblem};

fn all_settings() -> Vec<TensionSettings> {
    vec![
        settings(TensionMethod::Dsa, TensionReference::Min),
        settings(TensionMethod::Qpa, TensionReference::Min),
        settings(TensionMethod::Qpa, TensionReference::Mid),
        settings(
            TensionMethod::Qpa,
            TensionReference::Given(vec![120.0, 80.0, 150.0, 60.0, 120.0, 80.0, 150.0, 60.0]),
        ),
        settings(TensionMethod::ClosedForm, TensionReference::Min),
        settings(TensionMethod::ImprovedClosedForm, TensionReference::Min),
    ]
}

#[test]
fn tho8_centre_is_feasible_for_every_method() {
    let robot = cdpr::model::builtin("tho8").unwrap();
    let rp = robot_problem(&robot, &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]).unwrap();
    let weight = 80.0 * 9.81;
    for s in all_settings() {
        let sol = solve_tensions(&s, &rp.problem());
        assert_eq!(sol.status, TensionStatus::Feasible, "{:?}", s.method);
        assert!(
            sol.residual_n <= 1e-12 * weight,
            "{:?}: {}",
            s.method,
            sol.residual_n
        );
        assert!(residual(&rp, &sol.tensions_n) <= 1e-12 * weight);
        // Degenerate basic cables may sit at a bound up to round-off.
        assert!(
            bound_violation(&rp, &sol.tensions_n) <= 1e-10,
            "{:?}",
            s.method
        );
        // The cables carry the weight: Σ τ_i u_z,i = m g.
        let lift: f64 = (0..8).map(|j| rp.a[(2, j)] * sol.tensions_n[j]).sum();
        assert!((lift - weight).abs() < 1e-9, "{:?}", s.method);
    }
}

/// A circle of 126 poses (Ø 1.6 m at z = 1 m, SPEC §5 `fig4-27`) with a small orientation
/// wobble so that the structure matrix changes in every row.
fn tho8_circle() -> Vec<[f64; 6]> {
    (0..126)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / 126.0;
            [
                0.8 * t.cos(),
                0.8 * t.sin(),
                1.0 + 0.1 * (2.0 * t).sin(),
                0.04 * t.sin(),
                -0.03 * t.cos(),
                0.05 * (3.0 * t).sin(),
            ]
        })
        .collect()
}

#[test]
fn warm_start_gives_the_cold_start_answer_along_a_trajectory() {
    let robot = cdpr::model::builtin("tho8").unwrap();
    let poses = tho8_circle();
    for s in all_settings() {
        let mut solver = TensionSolver::new(s.clone(), 6, 8);
        let mut warm = TensionSolution::new(8);
        let (mut warm_iters, mut cold_iters) = (0, 0);
        for pose in &poses {
            let rp = robot_problem(&robot, pose).unwrap();
            solver.solve(&rp.problem(), &mut warm);
            let cold = solve_tensions(&s, &rp.problem());
            warm_iters += warm.iterations;
            cold_iters += cold.iterations;
            assert_eq!(warm.status, cold.status, "{:?} at {pose:?}", s.method);
            assert_eq!(
                warm.status,
                TensionStatus::Feasible,
                "{:?} at {pose:?}",
                s.method
            );
            let rel = (warm.objective - cold.objective).abs() / cold.objective.abs().max(1.0);
            assert!(rel < 1e-11, "{:?} at {pose:?}: objective {rel:e}", s.method);
            if s.method != TensionMethod::Dsa {
                // The QP and closed forms have a unique solution; the LP may have ties.
                for (a, b) in warm.tensions_n.iter().zip(&cold.tensions_n) {
                    assert!(
                        (a - b).abs() < 1e-9,
                        "{:?} at {pose:?}: {a} vs {b}",
                        s.method
                    );
                }
            }
        }
        // The simplex saves pivots; the QP's cold start (clamped EQP) is often already
        // optimal on tho8, so warm can only tie there.
        if matches!(s.method, TensionMethod::Dsa | TensionMethod::Qpa) {
            let strict = s.method == TensionMethod::Dsa;
            assert!(
                warm_iters < cold_iters || (!strict && warm_iters <= cold_iters),
                "{:?}: warm {warm_iters} vs cold {cold_iters} iterations",
                s.method
            );
        }
    }
}

/// Like SPEC §5 `large16-circle` (centre (0, 0, 2), tilted 5° about x, 126 nodes) but Ø 12 m,
/// with a 150 kg payload and `τ_min` raised to 150 N, so that the QP has active bounds along
/// the way and the warm start has a working set to carry.
#[test]
fn warm_start_matches_cold_on_a_large16_circle_with_active_bounds() {
    let robot = cdpr::model::builtin("large16").unwrap();
    let tilt = 5f64.to_radians();
    let load = cdpr::statics::Load {
        payload_kg: 150.0,
        wrench: [0.0; 6],
    };
    let (mut clamped, mut feasible, mut iters) = (0, 0, [0, 0]);
    for s in all_settings() {
        if matches!(s.reference, TensionReference::Given(_)) {
            continue;
        }
        let mut solver = TensionSolver::new(s.clone(), 6, 8);
        let mut warm = TensionSolution::new(8);
        for k in 0..126 {
            let t = 2.0 * std::f64::consts::PI * k as f64 / 126.0;
            let (x, y) = (6.0 * t.cos(), 6.0 * t.sin());
            let pose = [x, y * tilt.cos(), 2.0 + y * tilt.sin(), tilt, 0.0, 0.0];
            let mut rp = tension_common::robot_problem_with(&robot, &pose, &load).unwrap();
            rp.lo = vec![150.0; 8];
            solver.solve(&rp.problem(), &mut warm);
            let cold = solve_tensions(&s, &rp.problem());
            assert_eq!(warm.status, cold.status, "{:?} node {k}", s.method);
            if s.method == TensionMethod::Qpa {
                iters[0] += warm.iterations;
                iters[1] += cold.iterations;
            }
            if warm.status != TensionStatus::Feasible {
                continue;
            }
            let rel = (warm.objective - cold.objective).abs() / cold.objective.abs().max(1.0);
            assert!(rel < 1e-11, "{:?} node {k}: objective {rel:e}", s.method);
            if s.method == TensionMethod::Qpa {
                feasible += 1;
                for (a, b) in warm.tensions_n.iter().zip(&cold.tensions_n) {
                    assert!((a - b).abs() < 1e-8, "{:?} node {k}: {a} vs {b}", s.method);
                }
                clamped += warm
                    .tensions_n
                    .iter()
                    .zip(&rp.lo)
                    .filter(|(t, l)| (*t - *l).abs() < 1e-9)
                    .count();
            }
        }
    }
    assert!(feasible > 100, "{feasible} feasible qpa nodes");
    assert!(
        clamped > 0,
        "the QP never had an active bound: the test is too easy"
    );
    assert!(
        iters[0] < iters[1],
        "qpa iterations warm {} vs cold {}",
        iters[0],
        iters[1]
    );
}

#[test]
fn warm_start_survives_an_infeasible_stretch_and_a_reset() {
    let robot = cdpr::model::builtin("tho8").unwrap();
    // Centre, far outside the frame (infeasible for suspended cables), centre again.
    let poses = [
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 5.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 3.9, 0.0, 0.0, 0.8],
        [0.1, 0.0, 1.0, 0.0, 0.0, 0.0],
    ];
    for s in all_settings() {
        let mut solver = TensionSolver::new(s.clone(), 6, 8);
        let mut out = TensionSolution::new(8);
        for (k, pose) in poses.iter().enumerate() {
            let rp = robot_problem(&robot, pose).unwrap();
            solver.solve(&rp.problem(), &mut out);
            let cold = solve_tensions(&s, &rp.problem());
            assert_eq!(out.status, cold.status, "{:?} pose {k}", s.method);
            if k == 1 {
                assert_ne!(out.status, TensionStatus::Feasible, "{:?}", s.method);
            }
            if out.status == TensionStatus::Feasible {
                assert!((out.objective - cold.objective).abs() < 1e-9 * cold.objective.max(1.0));
            }
        }
        solver.reset_warm_start();
        let rp = robot_problem(&robot, &poses[0]).unwrap();
        solver.solve(&rp.problem(), &mut out);
        let cold = solve_tensions(&s, &rp.problem());
        assert_eq!(
            out, cold,
            "{:?}: after reset the solve is a cold start",
            s.method
        );
    }
}

fn small_problem() -> RobotProblem {
    // Two cables pulling a point mass in 1-D from both sides: τ0 − τ1 = 10.
    RobotProblem {
        a: DMatrix::from_row_slice(1, 2, &[1.0, -1.0]),
        w: vec![-10.0],
        lo: vec![1.0, 1.0],
        hi: vec![100.0, 100.0],
    }
}

#[test]
fn one_dimensional_problem_has_the_textbook_answers() {
    let rp = small_problem();
    let p = rp.problem();
    let dsa = solve_tensions(&settings(TensionMethod::Dsa, TensionReference::Min), &p);
    assert_eq!(dsa.status, TensionStatus::Feasible);
    assert_eq!(dsa.tensions_n, vec![11.0, 1.0]);
    assert_eq!(dsa.objective, 12.0);
    // QP with τ_ref = τ_min: min ½((τ0 − 1)² + (τ1 − 1)²) on τ0 − τ1 = 10 ⇒ (6, −4) → clamp:
    // τ1 = 1 is active, τ0 = 11.
    let qmin = solve_tensions(&settings(TensionMethod::Qpa, TensionReference::Min), &p);
    assert_eq!(qmin.tensions_n, vec![11.0, 1.0]);
    assert_eq!(qmin.objective, 50.0);
    // QP with τ_ref = mid = 50.5: (55.5, 45.5), interior.
    let qmid = solve_tensions(&settings(TensionMethod::Qpa, TensionReference::Mid), &p);
    assert!((qmid.tensions_n[0] - 55.5).abs() < 1e-12 && (qmid.tensions_n[1] - 45.5).abs() < 1e-12);
    assert!((qmid.objective - 25.0).abs() < 1e-10);
    let cf = solve_tensions(
        &settings(TensionMethod::ClosedForm, TensionReference::Min),
        &p,
    );
    assert_eq!(cf.status, TensionStatus::Feasible);
    assert!((cf.tensions_n[0] - 55.5).abs() < 1e-12);
    // Infeasible: τ0 − τ1 = 200 > 100 − 1.
    let mut bad = rp.clone();
    bad.w = vec![-200.0];
    for s in [
        settings(TensionMethod::Dsa, TensionReference::Min),
        settings(TensionMethod::Qpa, TensionReference::Mid),
        settings(TensionMethod::ClosedForm, TensionReference::Min),
        settings(TensionMethod::ImprovedClosedForm, TensionReference::Min),
    ] {
        let sol = solve_tensions(&s, &bad.problem());
        assert_eq!(sol.status, TensionStatus::Infeasible, "{:?}", s.method);
        assert!(sol.residual_n.is_finite());
    }
}

#[test]
fn icf_clamps_where_cf_leaves_the_bounds() {
    // τ0 + τ1 + τ2 = 30, bounds [1, 100] but τ2 ≤ 5: cf gives 10 each (τ2 violates),
    // icf clamps τ2 = 5 and splits the rest: 12.5 each.
    let rp = RobotProblem {
        a: DMatrix::from_row_slice(1, 3, &[1.0, 1.0, 1.0]),
        w: vec![-30.0],
        lo: vec![1.0, 1.0, 1.0],
        hi: vec![19.0, 19.0, 5.0],
    };
    let cf = solve_tensions(
        &settings(TensionMethod::ClosedForm, TensionReference::Min),
        &rp.problem(),
    );
    assert_eq!(cf.status, TensionStatus::Infeasible);
    let icf = solve_tensions(
        &settings(TensionMethod::ImprovedClosedForm, TensionReference::Min),
        &rp.problem(),
    );
    assert_eq!(icf.status, TensionStatus::Feasible);
    assert_eq!(icf.iterations, 2);
    for (t, want) in icf.tensions_n.iter().zip([12.5, 12.5, 5.0]) {
        assert!((t - want).abs() < 1e-12, "{t} vs {want}");
    }
    // ½‖τ − τ_mid‖² with τ_mid = (10, 10, 3).
    assert!((icf.objective - 0.5 * (2.5f64.powi(2) * 2.0 + 4.0)).abs() < 1e-12);
}

#[test]
fn rank_deficient_structure_matrix_is_singular() {
    // Row 2 = row 0: rank 2 < 3. Also m < n.
    let a = DMatrix::from_row_slice(
        3,
        4,
        &[
            1.0, -1.0, 0.5, 0.2, 0.3, 0.1, -1.0, 0.4, 1.0, -1.0, 0.5, 0.2,
        ],
    );
    let rp = RobotProblem {
        a,
        w: vec![0.0, 0.0, 0.0],
        lo: vec![1.0; 4],
        hi: vec![10.0; 4],
    };
    let thin = RobotProblem {
        a: DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
        w: vec![1.0, 1.0, 1.0],
        lo: vec![1.0; 2],
        hi: vec![10.0; 2],
    };
    for s in all_settings() {
        if matches!(s.reference, TensionReference::Given(_)) {
            continue;
        }
        for p in [&rp, &thin] {
            let sol = solve_tensions(&s, &p.problem());
            assert_eq!(sol.status, TensionStatus::Singular, "{:?}", s.method);
            assert_eq!(sol.tensions_n.len(), p.a.ncols());
        }
    }
}

#[test]
fn malformed_input_is_a_status_not_a_panic() {
    let rp = small_problem();
    let nan_a = RobotProblem {
        a: DMatrix::from_row_slice(1, 2, &[f64::NAN, -1.0]),
        ..rp.clone()
    };
    let inf_w = RobotProblem {
        w: vec![f64::INFINITY],
        ..rp.clone()
    };
    let nan_bound = RobotProblem {
        hi: vec![100.0, f64::NAN],
        ..rp.clone()
    };
    let short_w = RobotProblem {
        w: vec![],
        ..rp.clone()
    };
    let long_bounds = RobotProblem {
        lo: vec![1.0; 3],
        ..rp.clone()
    };
    let empty = RobotProblem {
        a: DMatrix::zeros(0, 0),
        w: vec![],
        lo: vec![],
        hi: vec![],
    };
    for s in all_settings() {
        for bad in [&nan_a, &inf_w, &nan_bound, &short_w, &long_bounds, &empty] {
            let mut solver = TensionSolver::new(s.clone(), 1, 2);
            let mut out = TensionSolution::new(2);
            solver.solve(&bad.problem(), &mut out);
            assert_eq!(
                out.status,
                TensionStatus::InvalidInput,
                "{:?} {bad:?}",
                s.method
            );
            assert_eq!(out.tensions_n.len(), bad.a.ncols());
            // The solver is still usable afterwards.
            solver.solve(&rp.problem(), &mut out);
            let want = if matches!(s.reference, TensionReference::Given(_)) {
                TensionStatus::InvalidInput // the given τ_ref has 8 entries, not 2
            } else {
                TensionStatus::Feasible
            };
            assert_eq!(out.status, want, "{:?}", s.method);
        }
    }
    // Crossed bounds are a well-formed but infeasible problem.
    let crossed = RobotProblem {
        lo: vec![50.0, 1.0],
        hi: vec![40.0, 100.0],
        ..rp.clone()
    };
    for s in all_settings() {
        let sol = solve_tensions(&s, &crossed.problem());
        let want = if matches!(s.reference, TensionReference::Given(_)) {
            TensionStatus::InvalidInput
        } else {
            TensionStatus::Infeasible
        };
        assert_eq!(sol.status, want, "{:?}", s.method);
    }
}

#[test]
fn solver_resizes_for_other_dimensions_and_keeps_out_length() {
    let robot = cdpr::model::builtin("tho8").unwrap();
    let rp8 = robot_problem(&robot, &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]).unwrap();
    let rp2 = small_problem();
    let mut solver = TensionSolver::new(TensionSettings::default(), 6, 8);
    let mut out = TensionSolution::new(8);
    solver.solve(&rp8.problem(), &mut out);
    let first = out.clone();
    let ptr = out.tensions_n.as_ptr();
    solver.solve(&rp8.problem(), &mut out);
    assert_eq!(
        out.tensions_n.as_ptr(),
        ptr,
        "right length: no reallocation of τ"
    );
    assert_eq!(out.status, first.status);
    solver.solve(&rp2.problem(), &mut out);
    assert_eq!(out.status, TensionStatus::Feasible);
    assert_eq!(out.tensions_n, vec![11.0, 1.0]);
    solver.solve(&rp8.problem(), &mut out);
    assert_eq!(out.tensions_n.len(), 8);
    for (a, b) in out.tensions_n.iter().zip(&first.tensions_n) {
        assert!((a - b).abs() < 1e-9);
    }
}

#[test]
fn names_round_trip() {
    for m in TensionMethod::ALL {
        assert_eq!(m.name().parse::<TensionMethod>().ok(), Some(m));
    }
    assert_eq!(
        ("fcdf").parse::<TensionMethod>().ok(),
        Some(TensionMethod::ClosedForm)
    );
    assert_eq!(TensionStatus::InvalidInput.name(), "invalid_input");
    assert!(TensionStatus::Feasible.is_feasible());
    assert!(!TensionStatus::Singular.is_feasible());
}

mod garbage {
    //! Arbitrary numbers (NaN, ±∞, huge, subnormal) and arbitrary, possibly mismatched,
    //! dimensions: every method returns a status and never panics.
    use super::*;
    use proptest::prelude::*;

    fn any_number() -> impl Strategy<Value = f64> {
        prop_oneof![
            4 => -1e3..1e3f64,
            1 => any::<f64>(),
            1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300, -1e300, 1e-310, 0.0]),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 1000,
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x7e45_4044),
            failure_persistence: Some(Box::new(
                proptest::test_runner::FileFailurePersistence::Direct(
                    "proptest-regressions/tension_garbage.txt",
                ),
            )),
            ..ProptestConfig::default()
        })]
        #[test]
        fn never_panics(
            n in 0usize..=8,
            m in 0usize..=12,
            a in prop::collection::vec(any_number(), 0..=96),
            w in prop::collection::vec(any_number(), 0..=8),
            lo in prop::collection::vec(any_number(), 0..=12),
            hi in prop::collection::vec(any_number(), 0..=12),
        ) {
            let mut data = a.clone();
            data.resize(n * m, 0.5);
            let rp = RobotProblem { a: DMatrix::from_column_slice(n, m, &data), w, lo, hi };
            let consistent = (1..=6).contains(&n) && m >= 1 && rp.w.len() == n
                && rp.lo.len() == m && rp.hi.len() == m;
            let finite = data.iter().chain(&rp.w).chain(&rp.lo).chain(&rp.hi).all(|x| x.is_finite());
            for s in all_settings() {
                let sol = solve_tensions(&s, &rp.problem());
                prop_assert_eq!(sol.tensions_n.len(), m);
                let given_ok = !matches!(&s.reference, TensionReference::Given(v) if v.len() != m);
                if !(consistent && finite && given_ok) {
                    prop_assert_eq!(sol.status, TensionStatus::InvalidInput);
                } else {
                    prop_assert_ne!(sol.status, TensionStatus::InvalidInput);
                    if sol.status == TensionStatus::Feasible {
                        // Huge data may overflow the residual, but a feasible answer is finite.
                        prop_assert!(sol.tensions_n.iter().all(|t| t.is_finite()));
                    }
                }
            }
        }
    }
}
