//! Coupled sag IK (Newton on the active-set system) against independent references:
//! the plain fixed-point iteration `τ ← T(τ)` of the documented redundancy resolution
//! (tension method on the frozen `A_cat(τ)`, catenaries by TRDA), an SLP feasibility check
//! (finite-difference cable pulls, microlp) for "a reachable pose is never infeasible", and
//! the invariants of every `ok` row (equilibrium ≤ 1e-9 N, both end tensions within the
//! bounds, `T(τ*) = τ*`), on the built-ins and on random robots.

use cdpr::cable::cable_solvers;
use cdpr::cable::{CableModel, CablePlane, CableSolver, CableStatus};
use cdpr::model::builtin;
use cdpr::pipeline::{IkReport, IkStatus, Pipeline as IkSolver, PipelineSettings as IkSettings};
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::statics::{external_wrench, reduce_wrench, Load};
use cdpr::tension::{
    TensionMethod, TensionProblem, TensionReference, TensionSettings, TensionSolution,
    TensionSolver, TensionStatus,
};
use cdpr::{Pose, Robot, StraightIk};
use cdpr_testkit::{feasible_poses, fk_population, random_pose, random_robot, Rng, RobotShape};
use nalgebra::{DMatrix, Vector3};

fn settings(tension: &TensionSettings, cable: CableModel) -> IkSettings {
    IkSettings {
        tension: tension.clone(),
        cable,
        coupling: Coupling::Coupled,
        coupled: CoupledSettings::default(),
        ..IkSettings::default()
    }
}

fn methods() -> Vec<TensionSettings> {
    let s = |method, reference| TensionSettings { method, reference };
    vec![
        s(TensionMethod::Dsa, TensionReference::Min),
        s(TensionMethod::Qpa, TensionReference::Min),
        s(TensionMethod::Qpa, TensionReference::Mid),
        s(TensionMethod::ClosedForm, TensionReference::Min),
        s(TensionMethod::ImprovedClosedForm, TensionReference::Min),
    ]
}

/// The pose's straight kinematics, cable planes, solvers and reduced wrench.
struct PoseData {
    ik: StraightIk,
    planes: Vec<CablePlane>,
    solvers: Vec<CableSolver>,
    wrench: Vec<f64>,
}

fn pose_data(robot: &Robot, model: CableModel, pose: &Pose) -> Option<PoseData> {
    let mut ik = StraightIk::new(robot);
    ik.compute(robot, pose).ok()?;
    let planes = (robot.cables().iter().enumerate())
        .map(|(i, c)| CablePlane::new(&c.anchor_m, &ik.platform_point_m[i], robot.gravity_m_s2()))
        .collect::<Option<Vec<_>>>()?;
    let w6 = external_wrench(robot, &ik.rotation, &Load::default());
    let mut wrench = vec![0.0; robot.dof()];
    reduce_wrench(robot, &w6, &mut wrench);
    Some(PoseData {
        ik,
        planes,
        solvers: cable_solvers(robot, model),
        wrench,
    })
}

/// `A_cat(τ)` from cold TRDA solves at `τ`, and each cable's anchor-end excess `τ_a − τ`.
fn frozen(robot: &Robot, d: &PoseData, tau: &[f64]) -> Option<(DMatrix<f64>, Vec<f64>)> {
    let rows = robot.motion().rows();
    let m = robot.cable_count();
    let mut a = DMatrix::zeros(rows.len(), m);
    let mut excess = vec![0.0; m];
    for k in 0..m {
        let p = &d.planes[k];
        let sol = d.solvers[k].solve_tension(p.x_m, p.z_m, tau[k]);
        if sol.status != CableStatus::Converged {
            return None;
        }
        let u = p.pull_direction(sol.h_n, sol.v_n)?;
        let mom = d.ik.rb[k].cross(&u);
        let col = [u.x, u.y, u.z, mom.x, mom.y, mom.z];
        for (r, &i) in rows.iter().enumerate() {
            a[(r, k)] = col[i];
        }
        excess[k] = (sol.tension_anchor_n - tau[k]).max(0.0);
    }
    Some((a, excess))
}

/// `T(τ)`: the method on the frozen `A_cat(τ)`, upper bounds tightened by the anchor excess,
/// the reference from the robot's bounds.
fn map_t(
    robot: &Robot,
    d: &PoseData,
    solver: &mut TensionSolver,
    tau: &[f64],
) -> Option<TensionSolution> {
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    let (a, excess) = frozen(robot, d, tau)?;
    let upper: Vec<f64> = hi.iter().zip(&excess).map(|(h, e)| h - e).collect();
    let problem = TensionProblem {
        structure: &a,
        wrench: &d.wrench,
        tension_min_n: &lo,
        tension_max_n: &upper,
    };
    let mut out = TensionSolution::new(robot.cable_count());
    solver.reset_warm_start();
    solver.solve_with_reference(&problem, (&lo, &hi), &mut out);
    (out.status == TensionStatus::Feasible).then_some(out)
}

/// The plain fixed-point iteration from the straight solution, to a change below 1e-11 N
/// (`None` if it leaves the feasible set, a cable fails or it does not settle).
fn fixed_point(robot: &Robot, t: &TensionSettings, d: &PoseData) -> Option<Vec<f64>> {
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    let mut solver = TensionSolver::new(t.clone(), robot.dof(), robot.cable_count());
    let mut sol = TensionSolution::new(robot.cable_count());
    let problem = TensionProblem {
        structure: &d.ik.structure,
        wrench: &d.wrench,
        tension_min_n: &lo,
        tension_max_n: &hi,
    };
    solver.solve(&problem, &mut sol);
    if sol.status != TensionStatus::Feasible {
        return None;
    }
    let mut tau = sol.tensions_n;
    for _ in 0..3000 {
        let next = map_t(robot, d, &mut solver, &tau)?;
        let change = next
            .tensions_n
            .iter()
            .zip(&tau)
            .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()));
        tau = next.tensions_n;
        if change <= 1e-11 {
            return Some(tau);
        }
    }
    None
}

/// Invariants of an `ok` coupled row: equilibrium residual, tension bounds at both ends
/// (the upper one on the larger end), and `T(τ*) = τ*` (the documented resolution).
fn check_ok_row(robot: &Robot, t: &TensionSettings, model: CableModel, pose: &Pose, r: &IkReport) {
    assert_eq!(r.status, IkStatus::Ok, "{:?}", r.message);
    assert!(
        r.equilibrium_residual <= 1e-9,
        "residual {}",
        r.equilibrium_residual
    );
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    for (k, c) in r.cables.iter().enumerate() {
        let tol = 1e-9 * (1.0 + hi[k]);
        assert!(
            c.tension_n >= lo[k] - tol,
            "cable {k}: {} < {}",
            c.tension_n,
            lo[k]
        );
        let top = c.tension_n.max(c.tension_anchor_n);
        assert!(
            top <= hi[k] + tol,
            "cable {k}: larger end {top} > {}",
            hi[k]
        );
    }
    let d = pose_data(robot, model, pose).unwrap();
    let tau: Vec<f64> = r.cables.iter().map(|c| c.tension_n).collect();
    let mut solver = TensionSolver::new(t.clone(), robot.dof(), robot.cable_count());
    let next = map_t(robot, &d, &mut solver, &tau).expect("T(τ*) is feasible");
    let change = next
        .tensions_n
        .iter()
        .zip(&tau)
        .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()));
    match t.method {
        // A vertex may differ on ties; the objective may not.
        TensionMethod::Dsa => {
            let (sum_t, sum_tau): (f64, f64) = (next.tensions_n.iter().sum(), tau.iter().sum());
            assert!(
                (sum_t - sum_tau).abs() <= 1e-7 * (1.0 + sum_tau),
                "{sum_t} vs {sum_tau}"
            );
        }
        _ => assert!(change <= 1e-7, "‖T(τ*) − τ*‖ = {change:e} at {pose:?}"),
    }
}

/// Solves `poses` with every method and heavy model and compares with the fixed point;
/// returns (rows that agree, rows with another fixed point, largest |Δτ| N, largest |ΔL| m
/// where they agree).
fn compare(robot: &Robot, poses: &[Pose]) -> (usize, usize, f64, f64) {
    let (mut count, mut other, mut dt, mut dl) = (0, 0, 0.0_f64, 0.0_f64);
    for t in methods() {
        for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
            let mut ik = IkSolver::new(robot, settings(&t, model));
            for pose in poses {
                let r = ik.solve(robot, &pose.to_array());
                let Some(d) = pose_data(robot, model, pose) else {
                    continue;
                };
                let reference = fixed_point(robot, &t, &d);
                if r.status == IkStatus::Ok {
                    check_ok_row(robot, &t, model, pose, &r);
                }
                let Some(tau) = reference else {
                    continue;
                };
                assert_eq!(
                    r.status,
                    IkStatus::Ok,
                    "{} {:?} {model:?} at {pose:?}: the fixed point exists, {:?}",
                    robot.name(),
                    t.method,
                    r.message
                );
                let worst = (r.cables.iter().zip(&tau))
                    .fold(0.0_f64, |a, (c, t)| a.max((c.tension_n - t).abs()));
                if worst > 1e-6 {
                    // The fixed point need not be unique where the catenaries' pulls turn
                    // strongly with the tension (cables spanning metres at a fraction of their
                    // weight below the anchors): both are fixed points (`check_ok_row` showed
                    // it for Newton's). Counted; rare (asserted by the callers).
                    println!(
                        "{} {:?} {model:?} at {:?}: another fixed point (|Δτ| {worst:.3} N)",
                        robot.name(),
                        t.method,
                        pose.to_array(),
                    );
                    other += 1;
                    continue;
                }
                count += 1;
                for (k, c) in r.cables.iter().enumerate() {
                    dt = dt.max((c.tension_n - tau[k]).abs());
                    let p = &d.planes[k];
                    let l = d.solvers[k].solve_tension(p.x_m, p.z_m, tau[k]).length_m;
                    dl = dl.max((c.length_m - l).abs());
                }
            }
        }
    }
    (count, other, dt, dl)
}

/// Up to `n` random poses of the robot's motion pattern where the straight qpa (τ_ref = mid)
/// problem is feasible.
fn pattern_poses(robot: &Robot, rng: &mut Rng, n: usize) -> Vec<Pose> {
    if robot.dof() == 6 {
        return feasible_poses(robot, rng, n, 40 * n);
    }
    let straight = IkSettings {
        tension: TensionSettings {
            method: TensionMethod::Qpa,
            reference: TensionReference::Mid,
        },
        ..IkSettings::default()
    };
    let mut ik = IkSolver::new(robot, straight);
    let rows = robot.motion().rows();
    let mut out = Vec::new();
    for _ in 0..40 * n {
        let mut q = random_pose(robot, rng).to_array();
        for (k, v) in q.iter_mut().enumerate() {
            if !rows.contains(&k) {
                *v = 0.0;
            }
        }
        if ik.solve(robot, &q).status == IkStatus::Ok && out.len() < n {
            out.push(Pose::from_slice(&q).unwrap());
        }
    }
    out
}

#[test]
fn newton_matches_the_fixed_point_on_the_builtins() {
    let mut rng = Rng::new(11);
    for name in ["tho8", "large16", "planar4", "camera4"] {
        let robot = builtin(name).unwrap();
        let poses = pattern_poses(&robot, &mut rng, 12);
        assert!(poses.len() >= 6, "{name}: {} poses", poses.len());
        let (count, other, dt, dl) = compare(&robot, &poses);
        println!(
            "{name}: {count} rows, max |Δτ| = {dt:.2e} N, max |ΔL| = {dl:.2e} m; {other} other"
        );
        assert!(count >= 4 * poses.len(), "{name}: {count} rows compared");
        assert!(other * 20 <= count, "{name}: {other} other fixed points");
        assert!(dt <= 1e-7 && dl <= 1e-9, "{name}: |Δτ| {dt:e}, |ΔL| {dl:e}");
    }
}

#[test]
fn newton_matches_the_fixed_point_on_random_robots() {
    let mut rng = Rng::new(5);
    let (mut robots, mut rows, mut others) = (0, 0, 0);
    let (mut dt, mut dl) = (0.0_f64, 0.0_f64);
    for k in 0..40 {
        let shape = if k % 3 == 2 {
            RobotShape::FullyConstrained
        } else {
            RobotShape::Suspended
        };
        let robot = random_robot(&mut rng, shape, 8);
        // A sagging cable cannot hang at 0 N (SPEC §7.1).
        if robot.tension_min_n().iter().any(|&t| t < 1.0) {
            continue;
        }
        let poses = feasible_poses(&robot, &mut rng, 4, 400);
        if poses.is_empty() {
            continue;
        }
        robots += 1;
        let (c, o, t, l) = compare(&robot, &poses);
        rows += c;
        others += o;
        dt = dt.max(t);
        dl = dl.max(l);
    }
    println!(
        "{robots} random robots, {rows} rows, max |Δτ| = {dt:.2e} N, max |ΔL| = {dl:.2e} m; \
         {others} rows with another fixed point"
    );
    assert!(robots >= 8 && rows >= 100, "{robots} robots, {rows} rows");
    assert!(others * 20 <= rows, "{others} other fixed points");
    assert!(dt <= 1e-7 && dl <= 1e-9, "|Δτ| {dt:e}, |ΔL| {dl:e}");
}

/// Whether some tensions within the bounds (the upper on the larger end) balance the
/// platform with the catenaries' pulls: sequential LP on the coupled equilibrium with
/// central-difference pull derivatives, each LP (microlp) maximising the distance to the
/// bounds of the linearised problem. `Some(τ)` with `‖E(τ)‖ ≤ 1e-8 N` and every bound held
/// with a margin of at least 1e-6 of the range, `None` otherwise.
fn reachable(robot: &Robot, d: &PoseData) -> Option<Vec<f64>> {
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    let rows = robot.motion().rows();
    let m = robot.cable_count();
    let pull = |k: usize, tau: f64| -> Option<(Vector3<f64>, f64)> {
        let p = &d.planes[k];
        let s = d.solvers[k].solve_tension(p.x_m, p.z_m, tau);
        (s.status == CableStatus::Converged)
            .then(|| (p.force_on_platform(s.h_n, s.v_n), s.tension_anchor_n - tau))
    };
    let wrench_of = |k: usize, f: &Vector3<f64>| {
        let mo = d.ik.rb[k].cross(f);
        let full = [f.x, f.y, f.z, mo.x, mo.y, mo.z];
        rows.iter().map(|&i| full[i]).collect::<Vec<f64>>()
    };
    let mut tau: Vec<f64> = (0..m).map(|k| 0.5 * (lo[k] + hi[k])).collect();
    for _ in 0..40 {
        let mut e = d.wrench.clone();
        let mut jac = DMatrix::zeros(rows.len(), m);
        let mut excess = vec![0.0; m];
        for k in 0..m {
            let (f, ex) = pull(k, tau[k])?;
            excess[k] = ex.max(0.0);
            for (r, v) in wrench_of(k, &f).into_iter().enumerate() {
                e[r] += v;
            }
            let h = 1e-6 * tau[k].max(1.0);
            let (fp, _) = pull(k, tau[k] + h)?;
            let (fm, _) = pull(k, (tau[k] - h).max(1e-9))?;
            let df = (fp - fm) / (tau[k] + h - (tau[k] - h).max(1e-9));
            for (r, v) in wrench_of(k, &df).into_iter().enumerate() {
                jac[(r, k)] = v;
            }
        }
        let norm = e.iter().map(|x| x * x).sum::<f64>().sqrt();
        let margin_ok = (0..m).all(|k| {
            let band = 1e-6 * (hi[k] - lo[k]);
            tau[k] >= lo[k] + band && tau[k] + excess[k] <= hi[k] - band
        });
        if norm <= 1e-8 && margin_ok {
            return Some(tau);
        }
        // max t s.t. J (τ' − τ) = −E, lo + t·range ≤ τ' ≤ hi − excess − t·range, t ≤ 1e-3.
        let mut lp = Problem::new(OptimizationDirection::Maximize);
        let t = lp.add_var(1.0, (-1.0, 1e-3));
        let vars: Vec<_> = (0..m)
            .map(|k| lp.add_var(0.0, (lo[k] - 1e4, hi[k] + 1e4)))
            .collect();
        for k in 0..m {
            let range = hi[k] - lo[k];
            lp.add_constraint(vec![(vars[k], 1.0), (t, -range)], ComparisonOp::Ge, lo[k]);
            let top = hi[k] - excess[k];
            lp.add_constraint(vec![(vars[k], 1.0), (t, range)], ComparisonOp::Le, top);
        }
        for r in 0..rows.len() {
            let row: Vec<_> = (0..m).map(|k| (vars[k], jac[(r, k)])).collect();
            let rhs = (0..m).map(|k| jac[(r, k)] * tau[k]).sum::<f64>() - e[r];
            lp.add_constraint(row, ComparisonOp::Eq, rhs);
        }
        let sol = lp.solve().ok()?.into_solution().ok()?;
        if sol[t] < 0.0 {
            return None;
        }
        tau = vars.iter().map(|&v| sol[v]).collect();
    }
    None
}

/// Grid lines of the workspace study (tho8 z-slices, large16 near the floor and the
/// ceiling, where DSA's straight solution leaves long cables at τ_min): every pose the SLP
/// check proves reachable is `ok` for the coupled IK with qpa (τ_ref = min and mid), and
/// every `ok` row holds the invariants.
#[test]
fn reachable_poses_are_never_infeasible_on_the_workspace_grids() {
    let grids: [(&str, f64, f64, f64, usize); 4] = [
        ("tho8", 0.6, -2.4, 2.4, 25),
        ("tho8", 1.5, -2.4, 2.4, 25),
        ("large16", 7.0, 0.0, 7.8, 40),
        ("large16", 4.0, 4.0, 7.5, 36),
    ];
    let mut counts = (0, 0);
    for (name, z, x0, x1, nx) in grids {
        let robot = builtin(name).unwrap();
        for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
            for t in methods() {
                let mut ik = IkSolver::new(&robot, settings(&t, model));
                for i in 0..nx {
                    for y in [0.0, 0.5 * x1] {
                        let x = x0 + (x1 - x0) * i as f64 / (nx - 1) as f64;
                        let pose = Pose::from_slice(&[x, y, z, 0.0, 0.0, 0.0]).unwrap();
                        let r = ik.solve(&robot, &pose.to_array());
                        if r.status == IkStatus::Ok {
                            counts.0 += 1;
                            check_ok_row(&robot, &t, model, &pose, &r);
                            continue;
                        }
                        if !matches!(t.method, TensionMethod::Qpa | TensionMethod::Dsa) {
                            continue;
                        }
                        let d = pose_data(&robot, model, &pose).unwrap();
                        counts.1 += 1;
                        if let Some(tau) = reachable(&robot, &d) {
                            panic!(
                                "{name} {model:?} {:?} at {:?}: reachable (τ = {tau:?}) but {:?}",
                                t,
                                pose.to_array(),
                                r.message
                            );
                        }
                    }
                }
            }
        }
    }
    println!(
        "ok rows {}, infeasible qpa rows checked {}",
        counts.0, counts.1
    );
}

/// Random-robot poses (`fk_population`, seeds 17 and 18) whose coupled IK came back
/// `infeasible` while the feasibility phase's line search halved along the linearisation
/// of the trial it had just rejected instead of along its own step: each is `ok` now, with
/// the invariants of every ok row (equilibrium, bounds, `T(τ*) = τ*` by the plain fixed-point
/// map).
#[test]
fn the_feasibility_phase_backtracks_along_its_own_step() {
    let min = |method| TensionSettings {
        method,
        reference: TensionReference::Min,
    };
    for (seed, robot_index, pose_index, t, model) in [
        (
            17,
            64,
            3,
            min(TensionMethod::Qpa),
            CableModel::ElasticCatenary,
        ),
        (18, 52, 2, min(TensionMethod::Dsa), CableModel::Catenary),
        (
            18,
            52,
            2,
            min(TensionMethod::Dsa),
            CableModel::ElasticCatenary,
        ),
    ] {
        let (robot, poses) = fk_population(seed, 240, 8).swap_remove(robot_index);
        let pose = &poses[pose_index];
        let r = IkSolver::new(&robot, settings(&t, model)).solve(&robot, &pose.to_array());
        check_ok_row(&robot, &t, model, pose, &r);
    }
}
