//! The two roots of the given-tension problem (issue #15 item 3): the slack branch against
//! an independent computation — a scan of `τ(L0)` by the given-length solve, refined by
//! bisection — and against the taut branch's physics (both roots reach the end point with
//! the tension asked for, through the forward map).

use cdpr::cable::{CableModel, CableParams, CableSolver, CableStatus, CatenaryBranch};
use cdpr::Material;
use cdpr_testkit::Rng;

const HEAVY: [CableModel; 2] = [CableModel::Catenary, CableModel::ElasticCatenary];

/// The roots of `τ(L0) = τ` along `L0 ∈ [lo, hi]` (a log grid plus the points `extra`,
/// then bisection), by the given-length solve only.
fn scanned_roots(
    s: &CableSolver,
    (x, z, tau): (f64, f64, f64),
    (lo, hi): (f64, f64),
    extra: &[f64],
) -> Vec<f64> {
    let n = 400;
    let excess = |l: f64| {
        let sol = s.solve_length(x, z, l);
        assert!(
            sol.status.is_converged(),
            "solve_length({x}, {z}, {l}): {sol:?}"
        );
        sol.tension_n - tau
    };
    let mut grid: Vec<f64> = (0..=n)
        .map(|k| lo * (hi / lo).powf(k as f64 / n as f64))
        .chain(extra.iter().copied())
        .collect();
    grid.sort_by(f64::total_cmp);
    let n = grid.len() - 1;
    let values: Vec<f64> = grid.iter().map(|&l| excess(l)).collect();
    let mut roots = Vec::new();
    for k in 0..n {
        if (values[k] < 0.0) != (values[k + 1] < 0.0) {
            let (mut a, mut b) = (grid[k], grid[k + 1]);
            let fa_neg = values[k] < 0.0;
            for _ in 0..100 {
                let m = 0.5 * (a + b);
                if (excess(m) < 0.0) == fa_neg {
                    a = m;
                } else {
                    b = m;
                }
            }
            roots.push(0.5 * (a + b));
        }
    }
    roots
}

/// Both roots satisfy the end point and the tension through the forward map.
fn check_physics(s: &CableSolver, x: f64, z: f64, tau: f64, sol: &cdpr::cable::CableSolution) {
    assert!(sol.status.is_converged(), "{sol:?}");
    let chord = x.hypot(z);
    let f = s.forward(sol.h_n, sol.v_n, sol.length_m);
    assert!((f.x_m - x).abs() <= 1e-10 * chord, "{f:?}");
    assert!((f.z_m - z).abs() <= 1e-10 * chord, "{f:?}");
    assert!((sol.h_n.hypot(sol.v_n) - tau).abs() <= 1e-10 * tau);
    assert!((sol.tension_n - tau).abs() <= 1e-10 * tau);
}

#[test]
fn slack_root_matches_a_scan_of_the_given_length_solve() {
    let mut rng = Rng::new(153);
    let mut checked = 0;
    for case in 0..60 {
        let material = if rng.chance(0.6) {
            Material::Steel
        } else {
            Material::Dyneema
        };
        let d = rng.range(0.001, 0.008);
        let params = CableParams::of_material(material, d, 9.81);
        let x = rng.range(0.3, 15.0);
        let z = x * rng.range(-1.5, 1.0);
        let chord = x.hypot(z);
        // A tension from a cable some way past the chord, on whichever side it falls.
        let model = HEAVY[case % 2];
        let s = CableSolver::new(model, params);
        let l0 = chord * (1.0 + rng.range(1e-4, 0.3));
        let tau = s.solve_length(x, z, l0).tension_n;
        let taut = s.solve_tension_branch(x, z, tau, CatenaryBranch::Taut);
        let slack = s.solve_tension_branch(x, z, tau, CatenaryBranch::Slack);
        let what = format!("case {case} {model:?} x {x} z {z} τ {tau} d {d}");
        check_physics(&s, x, z, tau, &taut);
        check_physics(&s, x, z, tau, &slack);
        assert!(slack.length_m > taut.length_m, "{what}");
        let ti = s.branch_info(&taut).unwrap();
        let si = s.branch_info(&slack).unwrap();
        assert_eq!(ti.branch, CatenaryBranch::Taut, "{what}");
        assert_eq!(si.branch, CatenaryBranch::Slack, "{what}");
        assert!(ti.other_exists && si.other_exists, "{what}");
        // The default solve is the taut root.
        let default = s.solve_tension(x, z, tau);
        assert_eq!(
            default.length_m.to_bits(),
            taut.length_m.to_bits(),
            "{what}"
        );
        // Independent: the crossings of τ(L0) = τ along L0.
        // (An inextensible cable cannot be shorter than its chord.)
        let lo = match model {
            CableModel::Catenary => chord + 0.01 * (taut.length_m - chord),
            _ => 0.5 * taut.length_m,
        };
        let hi = 2.0 * slack.length_m;
        // Near the tension minimum the roots are closer than the grid: also sample between
        // the two (a sign change there is still found by the given-length solve alone).
        let (t, k) = (taut.length_m, slack.length_m);
        let extra = [t * (1.0 - 1e-7), 0.5 * (t + k), k * (1.0 + 1e-7)];
        let roots = scanned_roots(&s, (x, z, tau), (lo, hi), &extra);
        assert_eq!(
            roots.len(),
            2,
            "{what}: roots {roots:?} taut {} slack {} l0 {l0} chord {chord}",
            taut.length_m,
            slack.length_m
        );
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(
            rel(roots[0], taut.length_m) < 1e-9,
            "{what}: {roots:?} {taut:?}"
        );
        assert!(
            rel(roots[1], slack.length_m) < 1e-9,
            "{what}: {roots:?} {slack:?}"
        );
        // The length we started from is one of the two.
        assert!(
            rel(l0, taut.length_m) < 1e-9 || rel(l0, slack.length_m) < 1e-9,
            "{what}"
        );
        checked += 1;
    }
    assert_eq!(checked, 60);
}

#[test]
fn a_tension_below_the_minimum_has_no_root_on_either_branch() {
    let s = CableSolver::new(CableModel::Catenary, CableParams::steel(0.006, 9.81));
    let w = s.params.weight_per_m_n;
    // Over a 10 m level span the tension cannot be below ~w·10/2·… ; 0.1 w·10 is far below.
    for branch in CatenaryBranch::ALL {
        let sol = s.solve_tension_branch(10.0, 0.0, 0.1 * w * 10.0, branch);
        assert_eq!(sol.status, CableStatus::Infeasible, "{branch:?}");
        assert!(
            sol.length_m.is_nan() && sol.h_n.is_nan(),
            "no stale numbers"
        );
    }
}

#[test]
fn massless_cables_have_no_slack_root() {
    for model in [CableModel::Straight, CableModel::Elastic] {
        let s = CableSolver::new(model, CableParams::steel(0.004, 9.81));
        let taut = s.solve_tension_branch(3.0, -2.0, 200.0, CatenaryBranch::Taut);
        assert!(taut.status.is_converged());
        let info = s.branch_info(&taut).unwrap();
        assert_eq!(info.branch, CatenaryBranch::Taut);
        assert!(!info.other_exists);
        let slack = s.solve_tension_branch(3.0, -2.0, 200.0, CatenaryBranch::Slack);
        assert_eq!(slack.status, CableStatus::Infeasible);
        assert!(slack.length_m.is_nan());
    }
}

#[test]
fn vertical_cables_fold_on_the_slack_branch() {
    for model in HEAVY {
        let s = CableSolver::new(model, CableParams::steel(0.005, 9.81));
        let w = s.params.weight_per_m_n;
        for (z, tau) in [(-3.0, 50.0), (2.0, 40.0), (-0.5, 5.0)] {
            let taut = s.solve_tension_branch(0.0, z, tau, CatenaryBranch::Taut);
            let slack = s.solve_tension_branch(0.0, z, tau, CatenaryBranch::Slack);
            for sol in [&taut, &slack] {
                assert!(sol.status.is_converged(), "{model:?} {z}: {sol:?}");
                let f = s.forward(sol.h_n, sol.v_n, sol.length_m);
                assert!(f.x_m.abs() < 1e-12 && (f.z_m - z).abs() < 1e-10, "{f:?}");
                assert!((sol.tension_n - tau).abs() < 1e-10 * tau);
            }
            // Folded: down from the anchor and back up, V > 0 > V_a.
            assert!(slack.v_n > 0.0 && slack.v_n - w * slack.length_m < 0.0);
            assert!(slack.length_m > taut.length_m);
            assert_eq!(s.branch_info(&slack).unwrap().branch, CatenaryBranch::Slack);
            let ti = s.branch_info(&taut).unwrap();
            assert_eq!(ti.branch, CatenaryBranch::Taut);
            assert!(ti.other_exists);
            // The inextensible folded cable: L0 = 2τ/w − z.
            if model == CableModel::Catenary {
                let l = 2.0 * tau / w - z;
                assert!((slack.length_m - l).abs() < 1e-12 * l);
            }
        }
    }
}

#[test]
fn given_length_solutions_say_which_side_they_are_on() {
    let s = CableSolver::new(CableModel::ElasticCatenary, CableParams::steel(0.005, 9.81));
    let (x, z): (f64, f64) = (6.0, -2.0);
    let chord = x.hypot(z);
    let near = s.solve_length(x, z, chord * 1.0005);
    let far = s.solve_length(x, z, chord * 1.6);
    assert_eq!(s.branch_info(&near).unwrap().branch, CatenaryBranch::Taut);
    assert_eq!(s.branch_info(&far).unwrap().branch, CatenaryBranch::Slack);
    // And the slack solve at the far cable's tension returns the far cable.
    let back = s.solve_tension_branch(x, z, far.tension_n, CatenaryBranch::Slack);
    assert!((back.length_m - far.length_m).abs() < 1e-9 * far.length_m);
}
