//! Property tests: TRDA converges over the whole ICSPA domain (and beyond), and impossible
//! or malformed inputs give a non-converged status, never a panic or a wrong number.

use cdpr::cable::{CableModel, CableParams, CableSolver, CableStatus};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

/// Largest span an inextensible catenary with platform-end tension `tau` can reach with the
/// platform `z` above the anchor, by a dense scan of the raw closed form over the
/// horizontal tension (independent of the library's solver).
fn max_span_scan(w: f64, z: f64, tau: f64) -> f64 {
    let ta = tau - w * z;
    if ta <= 0.0 {
        return 0.0;
    }
    let (yp, ya) = (tau / w, ta / w);
    let amax = yp.min(ya);
    let mut best: f64 = 0.0;
    for k in 1..=20000 {
        let a = amax * k as f64 / 20000.0;
        let (p, q) = ((yp / a).max(1.0).acosh(), (ya / a).max(1.0).acosh());
        best = best.max(a * (p + q)).max(a * (p - q).abs());
    }
    best
}

fn any_model() -> impl Strategy<Value = CableModel> {
    prop_oneof![
        Just(CableModel::Catenary),
        Just(CableModel::ElasticCatenary)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig {
        // 2000 by default; `PROPTEST_CASES=100000` for a long run.
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(2000),
        max_global_rejects: 1_000_000,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "tests/proptest-regressions/cable_proptest.txt",
        ))),
        ..ProptestConfig::default()
    })]

    /// ICSPA domain: chord ∈ [0.5, 20] m, z/chord ∈ [−1, 1], τ ∈ [50, 1000] N,
    /// d ∈ [2, 8] mm steel, w·chord/τ ≤ 0.2 (cases outside are rejected).
    #[test]
    fn converges_on_the_icspa_domain(
        model in any_model(),
        chord in 0.5f64..20.0,
        ratio in prop_oneof![Just(-1.0f64), Just(1.0f64), -1.0f64..1.0],
        tau in 50.0f64..1000.0,
        d in 0.002f64..0.008,
    ) {
        let params = CableParams::steel(d, 9.81);
        prop_assume!(params.weight_per_m_n * chord / tau <= 0.2);
        let x = if ratio.abs() == 1.0 { 0.0 } else { chord * (1.0 - ratio * ratio).sqrt() };
        let z = chord * ratio;
        let solver = CableSolver::new(model, params);
        let sol = solver.solve_tension(x, z, tau);
        prop_assert_eq!(sol.status, CableStatus::Converged);
        prop_assert!(sol.residual <= 1e-12, "residual {}", sol.residual);
        prop_assert!(sol.sag_correction_m >= 0.0 && sol.length_m > 0.0 && sol.h_n >= 0.0);
        prop_assert!((sol.tension_n - tau).abs() <= 1e-12 * tau);
        // The forward map reproduces the end point.
        let f = solver.forward(sol.h_n, sol.v_n, sol.length_m);
        prop_assert!((f.x_m - x).abs() <= 1e-12 * chord && (f.z_m - z).abs() <= 1e-12 * chord);
        // Warm start from a nearby node converges in few iterations to the same cable.
        let near = solver.solve_tension(x * 1.001, z, tau * 1.001);
        let warm = solver.solve_tension_warm(x, z, tau, &near.state());
        prop_assert_eq!(warm.status, CableStatus::Converged);
        prop_assert!((warm.length_m - sol.length_m).abs() <= 1e-10);
        prop_assert!(warm.iterations <= 4);
        let next = solver.solve_tension_next(x, z, tau, &near);
        prop_assert_eq!(next.status, CableStatus::Converged);
        prop_assert!((next.length_m - sol.length_m).abs() <= 1e-10);
        prop_assert!(next.iterations <= 3, "next took {}", next.iterations);
        // Given the length back: converged with the same residual target.
        let back = solver.solve_length(x, z, sol.length_m);
        if !(x == 0.0 && model == CableModel::Catenary) {
            prop_assert_eq!(back.status, CableStatus::Converged);
            prop_assert!(back.residual <= 1e-12);
            // A small step (as late in a Newton solve on the pose): L0 − chord, the sag
            // correction, can be as small as 1e-8 L_s, so the step must be smaller still.
            let prev = solver.solve_length(x * (1.0 + 1e-9), z, sol.length_m * (1.0 + 1e-10));
            let next = solver.solve_length_next(x, z, sol.length_m, &prev);
            prop_assert_eq!(next.status, CableStatus::Converged);
            // For an inextensible cable τ is only determined to δτ/τ ≈ δL/(2ΔL), with δL the
            // position residual and ΔL the sag correction.
            let cond = if model.is_elastic() { 0.0 } else { 1e-12 * chord / sol.sag_correction_m };
            prop_assert!((next.tension_n - back.tension_n).abs() <= (1e-6 + cond) * tau);
        }
    }

    /// Beyond the domain (very low tensions, heavy sag, w·chord/τ up to ~100): a converged
    /// solution exactly when an independent scan of the catenary's reach says one exists,
    /// `Infeasible` otherwise.
    #[test]
    fn low_tension_is_solved_or_infeasible(
        model in any_model(),
        chord in 0.5f64..20.0,
        ratio in -0.999f64..0.999,
        tau in 0.5f64..60.0,
        d in 0.002f64..0.008,
    ) {
        let params = CableParams::steel(d, 9.81);
        let w = params.weight_per_m_n;
        let x = chord * (1.0 - ratio * ratio).sqrt();
        let z = chord * ratio;
        // (The scan is inextensible; steel stretches < 1e-5 at these tensions, well inside
        // the ±0.1 % band left undecided.)
        let sol = CableSolver::new(model, params).solve_tension(x, z, tau);
        let reach = max_span_scan(w, z, tau);
        if x < 0.999 * reach {
            prop_assert_eq!(sol.status, CableStatus::Converged, "x {} reach {}", x, reach);
            prop_assert!(sol.residual <= 1e-12);
        } else if x > 1.001 * reach {
            prop_assert_eq!(sol.status, CableStatus::Infeasible);
        }
    }

    /// Given lengths from nearly taut (stretched) to very slack always converge.
    #[test]
    fn given_length_converges(
        model in any_model(),
        chord in 0.5f64..20.0,
        ratio in -0.9999f64..0.9999,
        slack in prop_oneof![0.0f64..1e-6, 0.0f64..1e-3, 0.0f64..3.0],
        d in 0.002f64..0.008,
    ) {
        let params = CableParams::steel(d, 9.81);
        let x = chord * (1.0 - ratio * ratio).sqrt();
        let z = chord * ratio;
        let l0 = chord * (1.0 + slack) + if model.is_elastic() { -1e-4 * chord } else { 1e-12 * chord };
        let sol = CableSolver::new(model, params).solve_length(x, z, l0);
        prop_assert_eq!(sol.status, CableStatus::Converged);
        prop_assert!(sol.residual <= 1e-12, "residual {}", sol.residual);
    }

    /// Arbitrary numbers (NaN, ±∞, negative, zero, huge) never panic, and anything not
    /// converged says so.
    #[test]
    fn arbitrary_inputs_never_panic(
        model in prop_oneof![Just(CableModel::Straight), Just(CableModel::Elastic), any_model()],
        w in prop_oneof![Just(f64::NAN), Just(-1.0), Just(0.0), 0.0f64..10.0, Just(f64::INFINITY)],
        ea in prop_oneof![Just(None), Just(Some(f64::NAN)), Just(Some(-5.0)), Just(Some(0.0)), (1.0f64..1e9).prop_map(Some)],
        a in prop_oneof![any::<f64>(), -100.0f64..100.0, Just(0.0)],
        b in prop_oneof![any::<f64>(), -100.0f64..100.0, Just(0.0)],
        c in prop_oneof![any::<f64>(), -100.0f64..1000.0, Just(0.0)],
    ) {
        let solver = CableSolver::new(model, CableParams::new(w, ea));
        for sol in [
            solver.solve_tension(a, b, c),
            solver.solve_length(a, b, c),
            solver.forward(a, b, c),
            solver.solve_tension_warm(a, b, c, &cdpr::cable::CableState { h_n: b, v_n: a, length_m: c }),
        ] {
            if sol.status == CableStatus::Converged {
                prop_assert!(sol.residual.is_finite() && sol.residual <= 1e-12);
                prop_assert!(sol.length_m.is_finite() && sol.tension_n.is_finite());
            }
        }
        let params_ok = CableParams::new(w, ea).is_valid();
        if !params_ok {
            prop_assert_eq!(solver.solve_tension(3.0, -1.0, 100.0).status, CableStatus::InvalidInput);
        }
    }
}

#[test]
fn impossible_inputs_give_a_status() {
    let s = CableSolver::new(CableModel::ElasticCatenary, CableParams::steel(0.005, 9.81));
    let w = s.params.weight_per_m_n;
    for (x, z, t) in [
        (f64::NAN, 1.0, 100.0),
        (1.0, f64::INFINITY, 100.0),
        (-1.0, 1.0, 100.0),
        (0.0, 0.0, 100.0),
        (3.0, 1.0, -5.0),
        (3.0, 1.0, 0.0),
        (3.0, 1.0, f64::NAN),
    ] {
        if t != 0.0 {
            assert_eq!(
                s.solve_tension(x, z, t).status,
                CableStatus::InvalidInput,
                "({x}, {z}, {t})"
            );
        }
        assert_eq!(
            s.solve_length(x, z, t).status,
            CableStatus::InvalidInput,
            "({x}, {z}, {t})"
        );
    }
    // SPEC §7.1: zero tension is not an invalid input but a sagging cable cannot hang at
    // it (the length 0 above stays invalid).
    assert_eq!(
        s.solve_tension(3.0, 1.0, 0.0).status,
        CableStatus::Infeasible
    );
    // A tension below the weight of the cable hanging up to the platform.
    let up = s.solve_tension(0.0, 10.0, 0.5 * w * 10.0);
    assert_eq!(up.status, CableStatus::Infeasible);
    let up = s.solve_tension(1.0, 10.0, 0.9 * w * 10.0);
    assert_eq!(up.status, CableStatus::Infeasible);
    assert!(up.length_m.is_nan() || !up.status.is_converged());
    // A long span at a tension that cannot hold it.
    let span = s.solve_tension(20.0, 0.0, 0.5 * w * 20.0 / 2.0);
    assert_eq!(span.status, CableStatus::Infeasible);
    // An inextensible cable shorter than its chord.
    let c = CableSolver::new(CableModel::Catenary, s.params);
    assert_eq!(
        c.solve_length(3.0, -4.0, 4.9).status,
        CableStatus::Infeasible
    );
    // Regression (found by `arbitrary_inputs_never_panic`): a vertical closed form at
    // magnitudes that overflow used to report `Converged` with a non-finite residual.
    let huge = CableSolver::new(
        CableModel::Catenary,
        CableParams::new(0.8527685095866315, Some(1.0)),
    );
    for sol in [
        huge.solve_tension(0.0, -5.593666266626401e57, 3.03031172070182e221),
        huge.solve_length(0.0, -5.593666266626401e57, 3.03031172070182e221),
    ] {
        assert!(sol.status != CableStatus::Converged || sol.residual <= 1e-12);
    }
    // Forward with a negative horizontal force or length.
    assert_eq!(s.forward(-1.0, 0.0, 1.0).status, CableStatus::InvalidInput);
    assert_eq!(s.forward(1.0, 0.0, -1.0).status, CableStatus::InvalidInput);
}
