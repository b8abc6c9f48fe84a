//! Regression tests of the library-side fuzzing findings of issue 21, one test per finding
//! (named after it). The CLI side (exit codes, CSV rows) is in
//! crates/cdpr-cli/tests/fuzz_findings_cli.rs.

use std::sync::mpsc;
use std::time::Duration;

use cdpr::cable::{cable_solvers, CableModel, CableStatus};
use cdpr::kinematics::{forward_kinematics, FkSettings, FkStatus};
use cdpr::sag::{sagging_fk, SagFkSettings};
use cdpr::simulation::{simulate, SimulationMode, SimulationSettings};
use cdpr::statics::{external_wrench, reduce_wrench, Load};
use cdpr::stream::StreamSettings;
use cdpr::tension::{
    TensionMethod, TensionProblem, TensionReference, TensionSettings, TensionSolution,
    TensionSolver, TensionStatus, MAX_TENSION_N,
};
use cdpr::trajectory::{Path, Sampling, TimeScaling, TimedPath, TrajectorySettings, MAX_SAMPLES};
use cdpr::workspace::{evaluate_grid, GridAxis, WorkspaceGrid, WorkspaceSettings};
use cdpr::{Pose, Robot, StraightIk, TrajectoryError};
use cdpr_testkit::{random_pose, random_robot_spec, Rng, RobotShape};
use nalgebra::Vector3;

fn builtin(name: &str) -> Robot {
    cdpr::model::builtin(name).unwrap()
}

/// Runs `f` on another thread and fails if it takes longer than `budget`.
fn within<T: Send + 'static>(budget: Duration, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(budget)
        .expect("call did not return within its time budget (hang)")
}

fn parse_error(text: &str) -> String {
    Robot::from_toml(text, "bad.toml")
        .expect_err("must be rejected")
        .to_string()
}

#[test]
fn f1_fk_with_a_huge_guess_returns_at_once() {
    let lengths = [4.4, 4.6, 4.4, 4.6, 4.4, 4.6, 4.4, 4.6];
    for guess in [
        [1e155, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1e300, 0.0, 0.0, 0.0],
        [-1e200, 1e200, -1e300, 0.0, 0.0, 0.0],
        [1e154, 0.0, 1.0, 0.0, 0.0, 0.0],
    ] {
        for model in [CableModel::Straight, CableModel::ElasticCatenary] {
            within(Duration::from_secs(20), move || {
                let robot = builtin("tho8");
                let g = Pose::from_slice(&guess).unwrap();
                if model == CableModel::Straight {
                    let settings = FkSettings::default();
                    let s = forward_kinematics(&robot, &lengths, Some(&g), &settings).unwrap();
                    // The guess, then the two default starts and at most eight restarts
                    // (SPEC §7.2): bounded work whatever the guess.
                    assert!(s.iterations <= 11 * settings.max_iterations, "{s:?}");
                    if s.status == FkStatus::Converged {
                        assert!(s.residual_m <= settings.tolerance_m, "{s:?}");
                    }
                } else if let Ok(s) = sagging_fk(
                    &robot,
                    model,
                    &lengths,
                    &Load::default(),
                    Some(&g),
                    &SagFkSettings::default(),
                ) {
                    if s.status == FkStatus::Converged {
                        assert!(s.residual.is_finite() && s.residual < 1e-6, "{:?}", s.pose);
                    }
                }
            });
        }
    }
}

#[test]
fn f2_a_workspace_grid_too_large_to_hold_is_refused() {
    let robot = builtin("tho8");
    let axis = GridAxis::new(0.0, 1.0, 100_000);
    let grid = WorkspaceGrid::positions(axis, axis, axis, [0.0; 3]);
    let e = grid.check_for(&robot).expect_err("1e15 points").to_string();
    assert!(e.contains("1000000000000000 points"), "{e}");
    let e = evaluate_grid(&robot, &WorkspaceSettings::default(), &grid, &|_| {})
        .expect_err("refused before allocating");
    assert!(e.to_string().contains("limit"), "{e}");
    // The limit itself is accepted.
    let ok = GridAxis::new(0.0, 1.0, 100);
    let edge = WorkspaceGrid::positions(ok, ok, GridAxis::new(0.0, 1.0, 10_000), [0.0; 3]);
    assert_eq!(edge.len(), WorkspaceGrid::MAX_POINTS);
    assert!(edge.check_for(&robot).is_ok());
}

#[test]
fn f2_a_trajectory_too_large_to_hold_is_refused() {
    let line = Path::Line {
        start_m: Vector3::new(0.0, 0.0, 1.0),
        end_m: Vector3::new(0.5, 0.0, 1.0),
        orientation_rad: Vector3::zeros(),
    };
    let timed = TimedPath::new(&line, &TrajectorySettings::default()).unwrap();
    let Err(TrajectoryError::InvalidParameter { name, .. }) =
        timed.sample(Sampling::Nodes(100_000_000))
    else {
        panic!("1e8 nodes accepted")
    };
    assert_eq!(name, "nodes");
    assert!(timed.sample(Sampling::Period(1e-9)).is_err());
    assert!(timed.sample(Sampling::Nodes(MAX_SAMPLES + 1)).is_err());
    const { assert!(MAX_SAMPLES <= 1_000_000) };
}

#[test]
fn f3_arrays_of_the_wrong_length_are_rejected() {
    let text = builtin("tho8").to_toml();
    let cases = [
        (
            "anchor_m = [-2.5, -2.25, 4.0]",
            "anchor_m = [-2.5, -2.25, 4.0, 1.0]",
        ),
        (
            "anchor_m = [-2.5, -2.25, 4.0]",
            "anchor_m = [-2.5, -2.25, 4.0, 1.0, 2.0, 3.0, 4.0]",
        ),
        (
            "attachment_m = [-0.3, 0.3, 0.2]",
            "attachment_m = [-0.3, 0.3, 0.2, 0.0]",
        ),
        ("com_m = [0.0, 0.0, 0.0]", "com_m = [0.0, 0.0, 0.0, 0.0]"),
        (
            "inertia_kg_m2 = [3.467, 3.467, 4.8, 0.0, 0.0, 0.0]",
            "inertia_kg_m2 = [3.467, 3.467, 4.8, 0.0, 0.0, 0.0, 9.0]",
        ),
        ("anchor_m = [-2.5, -2.25, 4.0]", "anchor_m = [-2.5, -2.25]"),
        (
            "name = \"tho8\"",
            "name = \"tho8\"\ngravity_m_s2 = [0.0, 0.0, -9.81, 0.0]",
        ),
    ];
    for (from, to) in cases {
        assert!(text.contains(from), "{from}");
        let e = parse_error(&text.replacen(from, to, 1));
        assert!(
            e.contains("bad.toml") && e.contains("invalid length"),
            "{to}: {e}"
        );
    }
    // Exact lengths still load, the optional gravity included.
    let g = text.replacen(
        "name = \"tho8\"",
        "name = \"tho8\"\ngravity_m_s2 = [0.0, 0.0, -9.8]",
        1,
    );
    assert_eq!(
        Robot::from_toml(&g, "g.toml").unwrap().gravity_m_s2().z,
        -9.8
    );
}

#[test]
fn f4_absurd_tension_bounds_are_rejected_with_a_message() {
    let text = builtin("camera4").to_toml();
    for tmax in ["1e12", "1e300", "1.7976931348623157e308"] {
        let e =
            parse_error(&text.replace("tension_max_n = 500.0", &format!("tension_max_n = {tmax}")));
        assert!(
            e.contains("tension_max_n") && e.contains("breaking load"),
            "{e}"
        );
    }
    let ok = text.replace("tension_max_n = 500.0", "tension_max_n = 1e9");
    assert!(Robot::from_toml(&ok, "ok.toml").is_ok());
    // The solver itself refuses such bounds instead of reporting nulls as feasible.
    let robot = builtin("camera4");
    let (ik, w) = straight(&robot, &[1.0, 2.0, 2.0, 0.0, 0.0, 0.0]);
    let lo = robot.tension_min_n();
    for method in TensionMethod::ALL {
        let hi = vec![1e12; 4];
        let out = solve(method, TensionReference::Mid, &ik, &w, &lo, &hi);
        assert_eq!(out.status, TensionStatus::InvalidInput, "{method:?}");
    }
}

fn straight(robot: &Robot, q: &[f64; 6]) -> (StraightIk, Vec<f64>) {
    let mut ik = StraightIk::new(robot);
    ik.compute(robot, &Pose::from_slice(q).unwrap()).unwrap();
    let mut w = vec![0.0; robot.dof()];
    reduce_wrench(
        robot,
        &external_wrench(robot, &ik.rotation, &Load::default()),
        &mut w,
    );
    (ik, w)
}

fn solve(
    method: TensionMethod,
    reference: TensionReference,
    ik: &StraightIk,
    w: &[f64],
    lo: &[f64],
    hi: &[f64],
) -> TensionSolution {
    let m = lo.len();
    let problem = TensionProblem {
        structure: &ik.structure,
        wrench: w,
        tension_min_n: lo,
        tension_max_n: hi,
    };
    let mut solver = TensionSolver::new(TensionSettings { method, reference }, w.len(), m);
    let mut out = TensionSolution::new(m);
    solver.solve(&problem, &mut out);
    out
}

/// The documented bound tolerance of `tension/mod.rs`.
fn documented_eps(lo: &[f64], w: &[f64], tau: &[f64], reference: &[f64]) -> f64 {
    let max = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    1e-10 * (1.0 + max(lo).max(max(w)).max(max(tau))) + 64.0 * f64::EPSILON * max(reference)
}

#[test]
fn f4_feasible_tensions_keep_their_bounds_whatever_tension_max_n() {
    let mut rng = Rng::new(2104);
    let mut robots: Vec<Robot> = ["camera4", "tho8", "planar4", "large16"]
        .iter()
        .map(|n| builtin(n))
        .collect();
    for k in 0..6 {
        let shape = if k % 2 == 0 {
            RobotShape::Suspended
        } else {
            RobotShape::FullyConstrained
        };
        robots.push(Robot::from_spec(random_robot_spec(&mut rng, shape, 8), "r.toml").unwrap());
    }
    let (mut checked, mut worst) = (0, 0.0f64);
    for base in &robots {
        for tmax in [1e3, 1e6, MAX_TENSION_N] {
            let mut spec = base.spec().clone();
            spec.cable.tension_max_n = Some(tmax);
            for c in &mut spec.cables {
                c.tension_max_n = None;
            }
            let tmin = spec.cable.tension_min_n.unwrap_or(1.0);
            spec.cable.tension_min_n = Some(tmin.max(1.0));
            let robot = Robot::from_spec(spec, "big.toml").unwrap();
            let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
            for _ in 0..25 {
                let pose = random_pose(&robot, &mut rng).to_array();
                let mut ik = StraightIk::new(&robot);
                if ik
                    .compute(&robot, &Pose::from_slice(&pose).unwrap())
                    .is_err()
                {
                    continue;
                }
                let (ik, w) = straight(&robot, &pose);
                for (method, reference) in [
                    (TensionMethod::Dsa, TensionReference::Min),
                    (TensionMethod::Qpa, TensionReference::Min),
                    (TensionMethod::Qpa, TensionReference::Mid),
                    (TensionMethod::ClosedForm, TensionReference::Mid),
                    (TensionMethod::ImprovedClosedForm, TensionReference::Mid),
                ] {
                    let mid: Vec<f64> = lo.iter().zip(&hi).map(|(l, h)| 0.5 * (l + h)).collect();
                    let r = match (method, &reference) {
                        (TensionMethod::Dsa, _) => vec![0.0],
                        (TensionMethod::Qpa, TensionReference::Min) => lo.clone(),
                        _ => mid,
                    };
                    let out = solve(method, reference, &ik, &w, &lo, &hi);
                    if !out.status.is_feasible() {
                        continue;
                    }
                    checked += 1;
                    let tau = &out.tensions_n;
                    let eps = 2.0 * documented_eps(&lo, &w, tau, &r);
                    for (i, &t) in tau.iter().enumerate() {
                        let short = (lo[i] - t).max(t - hi[i]);
                        worst = worst.max(short / eps);
                        assert!(
                            short <= eps,
                            "{} {method:?} τ_max {tmax:e}: cable {i} τ = {t} outside \
                             [{}, {}] by {short:e} N (ε = {eps:e})",
                            robot.name(),
                            lo[i],
                            hi[i]
                        );
                    }
                    let wn = w.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                    let tmax_used = tau.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                    assert!(
                        out.residual_n <= 1e-12 * (1.0 + wn.max(tmax_used)),
                        "{} {method:?} τ_max {tmax:e}: residual {:e} N (|w| {wn:e}, max τ {tmax_used:e})",
                        robot.name(),
                        out.residual_n
                    );
                }
            }
        }
    }
    assert!(checked > 500, "only {checked} feasible solves");
    eprintln!("f4: {checked} feasible solves, worst bound excess {worst:.3} of the tolerance");
}

#[test]
fn f5_stream_safety_limits_must_be_finite_and_positive() {
    let with = |f: fn(&mut StreamSettings)| {
        let mut s = StreamSettings::default();
        f(&mut s);
        s.invalid_field()
    };
    assert_eq!(
        with(|s| s.max_cable_speed_m_s = f64::INFINITY),
        Some("max_cable_speed_m_s")
    );
    assert_eq!(
        with(|s| s.max_cable_speed_m_s = 0.0),
        Some("max_cable_speed_m_s")
    );
    assert_eq!(
        with(|s| s.max_time_jump_s = f64::INFINITY),
        Some("max_time_jump_s")
    );
    assert_eq!(with(|s| s.watchdog_s = f64::INFINITY), Some("watchdog_s"));
    assert_eq!(
        with(|s| s.tension_tolerance_n = f64::INFINITY),
        Some("tension_tolerance_n")
    );
    assert_eq!(with(|_| {}), None);
}

#[test]
fn f6_a_denormal_speed_or_acceleration_is_refused_not_turned_into_t_inf() {
    let circle = Path::Circle {
        center_m: Vector3::new(0.0, 0.0, 1.0),
        radius_m: 0.5,
        tilt_x_deg: 0.0,
        orientation_rad: Vector3::zeros(),
    };
    for (v, a, flag) in [
        (5e-324, 1.0, "max_velocity_m_s"),
        (0.5, 5e-324, "max_acceleration_m_s2"),
    ] {
        for time_scaling in [
            TimeScaling::Trapezoidal {
                max_velocity_m_s: v,
                max_acceleration_m_s2: a,
            },
            TimeScaling::Quintic {
                max_velocity_m_s: v,
                max_acceleration_m_s2: a,
            },
        ] {
            let settings = TrajectorySettings {
                time_scaling,
                ..TrajectorySettings::default()
            };
            let Err(TrajectoryError::InvalidParameter { name, reason }) =
                TimedPath::new(&circle, &settings)
            else {
                panic!("{time_scaling:?} accepted")
            };
            assert_eq!(name, flag, "{reason}");
        }
    }
}

#[test]
fn f8_a_vanishing_tension_is_reported_not_rounded_to_zero() {
    let robot = builtin("tho8");
    for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
        let solver = &cable_solvers(&robot, model)[0];
        for tau in [1e-300, 1e-200, 1e-160, 5e-324] {
            let s = solver.solve_tension(0.0, -2.0, tau);
            assert_eq!(s.status, CableStatus::Converged, "{model:?} {tau:e}");
            assert_eq!(s.tension_n, tau, "{model:?}");
            assert!(
                s.tension_anchor_n > 1.9,
                "the anchor carries the cable's weight"
            );
        }
    }
}

#[test]
fn lesser_simulate_step_too_long_for_the_winch_loop_is_refused() {
    let robot = builtin("tho8");
    let line = Path::Line {
        start_m: Vector3::new(0.0, 0.0, 1.0),
        end_m: Vector3::new(0.2, 0.0, 1.0),
        orientation_rad: Vector3::zeros(),
    };
    let timed = TimedPath::new(&line, &TrajectorySettings::default()).unwrap();
    let nodes = timed.sample(Sampling::Nodes(5)).unwrap();
    for step_s in [1e300, 1.0, 0.01] {
        let settings = SimulationSettings {
            step_s,
            mode: SimulationMode::Dynamic,
            ..SimulationSettings::default()
        };
        let Err(TrajectoryError::InvalidParameter { name, reason }) =
            simulate(&robot, &timed, &nodes, &settings)
        else {
            panic!("step {step_s} accepted")
        };
        assert_eq!(name, "step_s");
        assert!(reason.contains("winch"), "{reason}");
    }
    let quasi = SimulationSettings {
        step_s: 1e300,
        mode: SimulationMode::QuasiStatic,
        ..SimulationSettings::default()
    };
    assert!(
        simulate(&robot, &timed, &nodes, &quasi).is_ok(),
        "quasi-static has no step"
    );
    assert!(cdpr::control::max_control_period_s(robot.winch()) >= 1e-3);
}
