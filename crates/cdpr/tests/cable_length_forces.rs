//! The given-length end forces for time integration (`CableSolver::solve_length_forces`):
//! plain Newton from a nearby state agrees with the full warm-started solve to round-off,
//! and everything the shortcut does not cover (no guess, a vertical or massless cable, a far
//! guess, bad input) gives the full solve's answer or status.

use cdpr::cable::{CableModel, CableParams, CableSolver, CableState, CableStatus};

fn solver(model: CableModel) -> CableSolver {
    CableSolver::new(model, CableParams::steel(0.004, 9.81))
}

/// `(x, z, L0)` end points and lengths of taut and sagging spans, and a nearby guess: the
/// solution of a slightly moved end point and length (as in one integration step).
fn cases() -> Vec<(f64, f64, f64, f64, f64, f64)> {
    let mut v = Vec::new();
    for (x, z) in [(3.0, 1.5), (4.2, -2.0), (1.0, 3.5), (6.0, 0.1), (0.3, -4.0)] {
        let chord = f64::hypot(x, z);
        for stretch in [-2e-3, 0.0, 1e-3, 2e-2] {
            let l0 = chord * (1.0 + stretch);
            v.push((x, z, l0, x - 2e-4, z + 1e-4, l0 + 1e-4));
        }
    }
    v
}

#[test]
fn newton_from_a_nearby_state_matches_the_full_solve() {
    for model in [CableModel::ElasticCatenary, CableModel::Catenary] {
        let s = solver(model);
        for (x, z, l0, xp, zp, lp) in cases() {
            let previous = s.solve_length(xp, zp, lp);
            if !previous.status.is_converged() {
                continue;
            }
            let guess = previous.state();
            let full = s.solve_length_warm(x, z, l0, &guess);
            let fast = s.solve_length_forces(x, z, l0, Some(&guess));
            if !full.status.is_converged() {
                assert_eq!(fast, Err(full.status), "{model:?} {x} {z} {l0}");
                continue;
            }
            let f = fast.unwrap();
            let scale = full.tension_n.max(1.0);
            for (a, b) in [
                (f.h_n, full.h_n),
                (f.v_n, full.v_n),
                (f.tension_n, full.tension_n),
                (f.tension_anchor_n, full.tension_anchor_n),
            ] {
                assert!(
                    (a - b).abs() <= 1e-8 * scale,
                    "{model:?} {x} {z} {l0}: {a} vs {b}"
                );
            }
            // The answer solves the equations: its end point is the requested one.
            let check = s.forward(f.h_n, f.v_n, l0);
            assert!((check.x_m - x).abs().max((check.z_m - z).abs()) < 1e-11 * l0);
            assert_eq!(f.state(l0).length_m, l0);
        }
    }
}

#[test]
fn cases_outside_the_shortcut_give_the_full_solve() {
    let s = solver(CableModel::ElasticCatenary);
    let full_forces = |x: f64, z: f64, l0: f64, g: Option<&CableState>| {
        let sol = match g {
            Some(g) => s.solve_length_warm(x, z, l0, g),
            None => s.solve_length(x, z, l0),
        };
        (sol.status, sol.h_n, sol.v_n, sol.tension_n)
    };
    let far = CableState {
        h_n: 1e6,
        v_n: -1e6,
        length_m: 4.0,
    };
    let zero_h = CableState {
        h_n: 0.0,
        v_n: 10.0,
        length_m: 4.0,
    };
    for (x, z, l0, g) in [
        (3.0, 1.5, 3.36, None),
        (3.0, 1.5, 3.36, Some(&far)),
        (3.0, 1.5, 3.36, Some(&zero_h)),
        (0.0, 2.0, 2.001, Some(&far)),
    ] {
        let (status, h, v, t) = full_forces(x, z, l0, g);
        let f = s.solve_length_forces(x, z, l0, g).expect("converges");
        assert_eq!(status, CableStatus::Converged);
        assert_eq!((f.h_n, f.v_n, f.tension_n), (h, v, t));
    }
    // Bad input: the full solve's status, no panic.
    let nan = s.solve_length_forces(f64::NAN, 1.0, 2.0, Some(&far));
    assert_eq!(nan, Err(CableStatus::InvalidInput));
    let negative = s.solve_length_forces(2.0, 1.0, -1.0, None);
    assert_eq!(negative, Err(CableStatus::InvalidInput));
    // A massless cable: its closed form (a slack straight cable pulls nothing).
    let straight = solver(CableModel::Straight);
    let slack = straight.solve_length_forces(3.0, 0.0, 3.5, Some(&far));
    let full = straight.solve_length(3.0, 0.0, 3.5);
    match slack {
        Ok(f) => assert_eq!(f.tension_n, full.tension_n),
        Err(status) => assert_eq!(status, full.status),
    }
}

#[test]
fn prediction_from_the_previous_solve_is_second_order_close() {
    let s = solver(CableModel::ElasticCatenary);
    let (x, z, l0) = (3.0, 1.5, 3.36);
    let previous = s.solve_length_forces(x, z, l0, None).unwrap();
    assert_eq!(previous.end_m, (x, z, l0));
    let mut errors = Vec::new();
    for d in [1e-3, 1e-4] {
        let (x1, z1, l1) = (x + d, z - 0.5 * d, l0 + 0.3 * d);
        let exact = s.solve_length(x1, z1, l1);
        let guess = previous.predict(x1, z1, l1);
        assert_eq!(guess.length_m, l1);
        let err = (guess.h_n - exact.h_n)
            .abs()
            .max((guess.v_n - exact.v_n).abs());
        let plain = (previous.h_n - exact.h_n)
            .abs()
            .max((previous.v_n - exact.v_n).abs());
        // First order exact: the error is O(d²), below the step's O(d) change.
        assert!(err < 0.1 * plain, "d = {d}: {err} N vs {plain} N");
        errors.push(err);
        let f = s.solve_length_forces(x1, z1, l1, Some(&guess)).unwrap();
        assert!((f.h_n - exact.h_n).abs() <= 1e-8 * exact.tension_n);
    }
    // Ten times closer, a hundred times smaller (second order).
    assert!(errors[1] < errors[0] / 50.0, "{errors:?}");
    // No Jacobian (a massless cable): the previous state itself.
    let straight = solver(CableModel::Elastic);
    let p = straight.solve_length_forces(3.0, 1.5, 3.35, None).unwrap();
    assert_eq!(p.predict(3.1, 1.4, 3.34).h_n, p.h_n);
}
