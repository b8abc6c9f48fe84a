//! `TensionSolver::multipliers` (the coupled IK's qpa cold start): at a feasible qpa optimum
//! the free cables satisfy `τ_j = τ_ref,j + a_jᵀλ` and the cables at a bound have
//! multipliers `μ_j = τ_j − τ_ref,j − a_jᵀλ` of the bound's sign; the other methods have none.

use cdpr::statics::{external_wrench, reduce_wrench, Load};
use cdpr::tension::{
    TensionMethod, TensionProblem, TensionReference, TensionSettings, TensionSolution,
    TensionSolver, VarState,
};
use cdpr::{Pose, StraightIk};

#[test]
fn qpa_multipliers_satisfy_the_optimality_conditions() {
    for name in ["tho8", "large16"] {
        let robot = cdpr::model::builtin(name).unwrap();
        let (n, m) = (robot.dof(), robot.cable_count());
        let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
        let span = if name == "tho8" { 1.2 } else { 5.0 };
        let z0 = if name == "tho8" { 1.0 } else { 2.0 };
        for reference in [TensionReference::Min, TensionReference::Mid] {
            let settings = TensionSettings {
                method: TensionMethod::Qpa,
                reference,
            };
            let mut solver = TensionSolver::new(settings, n, m);
            let mut out = TensionSolution::new(m);
            let mut ik = StraightIk::new(&robot);
            let (mut feasible, mut bounded) = (0, 0);
            for k in 0..125 {
                let (i, j, l) = (k % 5, (k / 5) % 5, k / 25);
                let pose = Pose::from_slice(&[
                    span * (i as f64 / 2.0 - 1.0),
                    span * (j as f64 / 2.0 - 1.0),
                    z0 + 0.3 * (l as f64 - 2.0),
                    0.05,
                    -0.03,
                    0.04,
                ])
                .unwrap();
                ik.compute(&robot, &pose).unwrap();
                let mut w = vec![0.0; n];
                let w6 = external_wrench(&robot, &ik.rotation, &Load::default());
                reduce_wrench(&robot, &w6, &mut w);
                let problem = TensionProblem {
                    structure: &ik.structure,
                    wrench: &w,
                    tension_min_n: &lo,
                    tension_max_n: &hi,
                };
                solver.solve(&problem, &mut out);
                if !out.status.is_feasible() {
                    continue;
                }
                feasible += 1;
                let lambda = solver.multipliers().expect("qpa has multipliers");
                assert_eq!(lambda.len(), n);
                let tol = 1e-8 * (1.0 + hi.iter().fold(0.0_f64, |a, x| a.max(x.abs())));
                for c in 0..m {
                    let a_lambda: f64 = (0..n).map(|r| ik.structure[(r, c)] * lambda[r]).sum();
                    let mu = out.tensions_n[c] - solver.reference()[c] - a_lambda;
                    match solver.active_set()[c] {
                        VarState::Basic => {
                            assert!(mu.abs() <= tol, "{name} pose {k} cable {c}: {mu:e}")
                        }
                        VarState::Lower => {
                            bounded += 1;
                            assert!(
                                mu >= -tol,
                                "{name} pose {k} cable {c} at its lower bound: {mu:e}"
                            )
                        }
                        VarState::Upper => {
                            bounded += 1;
                            assert!(
                                mu <= tol,
                                "{name} pose {k} cable {c} at its upper bound: {mu:e}"
                            )
                        }
                    }
                }
            }
            assert!(feasible > 60, "{name}: only {feasible} feasible poses");
            assert!(
                bounded > 0,
                "{name}: no cable at a bound: the test sees no working set"
            );
        }
    }
}

#[test]
fn only_qpa_has_multipliers() {
    let robot = cdpr::model::builtin("tho8").unwrap();
    for method in [
        TensionMethod::Dsa,
        TensionMethod::ClosedForm,
        TensionMethod::ImprovedClosedForm,
    ] {
        let settings = TensionSettings {
            method,
            reference: TensionReference::Min,
        };
        let solver = TensionSolver::new(settings, robot.dof(), robot.cable_count());
        assert!(solver.multipliers().is_none(), "{method:?}");
    }
}
