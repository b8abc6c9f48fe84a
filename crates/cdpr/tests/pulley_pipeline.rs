//! Pulleys through the robot-level pipelines (SPEC §7.3, issue 16 items 2–3), on random
//! robots with guide pulleys (vertical and tilted swivel axes): straight lengths and the
//! exact `J = −Aᵀ`, forward kinematics inverting inverse kinematics (straight over pulleys;
//! sagging FK of the coupled elastic-catenary commands), the coupled residual, the
//! quasi-static accuracy simulation with the coupled commands (the plant's own physics), the
//! trajectory's cable speeds and accelerations against differences of its lengths, and the
//! limit of a vanishing pulley.

use cdpr::cable::CableModel;
use cdpr::kinematics::pulley::pulley_geometry;
use cdpr::kinematics::{forward_kinematics, FkSettings, FkStatus};
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{is_stable_equilibrium, sagging_fk, Coupling, SagFkSettings};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::{Pose, Robot, StraightIk};
use cdpr_testkit::{
    feasible_poses, random_robot_spec, with_random_pulleys, PulleyAxes, Rng, RobotShape,
};
use nalgebra::{Rotation3, Vector3, Vector6};

/// Random pulley robots with a few feasible poses each.
fn cases(seed: u64, robots: usize, poses: usize) -> Vec<(Robot, Vec<Pose>)> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    let mut k = 0;
    while out.len() < robots && k < 20 * robots {
        k += 1;
        let shape = if k % 2 == 0 {
            RobotShape::Suspended
        } else {
            RobotShape::FullyConstrained
        };
        let spec = random_robot_spec(&mut rng, shape, 8);
        let axes = if k % 3 == 0 {
            PulleyAxes::Tilted
        } else {
            PulleyAxes::Vertical
        };
        let spec = with_random_pulleys(&spec, &mut rng, axes);
        let robot = Robot::from_spec(spec, "random.toml").expect("valid pulley robot");
        // Sagging models need a positive minimum tension (SPEC §7.1).
        if robot.tension_min_n().iter().any(|&t| t < 1.0) {
            continue;
        }
        let ps = feasible_poses(&robot, &mut rng, poses, 400);
        if !ps.is_empty() {
            out.push((robot, ps));
        }
    }
    assert!(
        out.len() >= robots / 2,
        "only {} robots with poses",
        out.len()
    );
    out
}

fn ik_settings(cable: CableModel, coupling: Coupling) -> PipelineSettings {
    PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Qpa,
            reference: TensionReference::Mid,
        },
        cable,
        coupling,
        ..PipelineSettings::default()
    }
}

/// The pose after moving with twist `v = [ṙ ; ω]` (ω in B) for time `t`.
fn moved(pose: &Pose, v: &Vector6<f64>, t: f64) -> Pose {
    let w = Vector3::new(v[3], v[4], v[5]) * t;
    let rot = Rotation3::new(w) * pose.rotation();
    let (a, b, c) = rot.euler_angles();
    let p = pose.position_m + Vector3::new(v[0], v[1], v[2]) * t;
    Pose::from_slice(&[p.x, p.y, p.z, a, b, c]).unwrap()
}

fn straight_lengths(robot: &Robot, ik: &mut StraightIk, pose: &Pose) -> Vec<f64> {
    ik.compute(robot, pose).unwrap();
    (0..robot.cable_count())
        .map(|i| ik.chord_m[i] + ik.wrap_m[i])
        .collect()
}

#[test]
fn straight_lengths_and_exact_jacobian_over_pulleys() {
    let mut rng = Rng::new(77);
    let mut worst = 0.0_f64;
    let mut ik_solver_checked = 0;
    for (robot, poses) in cases(1, 16, 3) {
        let mut ik = StraightIk::new(&robot);
        let mut solver = Pipeline::new(
            &robot,
            ik_settings(CableModel::Straight, Coupling::Decoupled),
        );
        for pose in &poses {
            ik.compute(&robot, pose).unwrap();
            // The lengths are the pulley geometry's, and the IK reports them with the wrap.
            let report = solver.solve(&robot, &pose.to_array());
            if report.status == IkStatus::Ok {
                ik_solver_checked += 1;
            }
            for (i, c) in robot.cables().iter().enumerate() {
                let point = ik.platform_point_m[i];
                let g = pulley_geometry(c.pulley.as_ref().unwrap(), &c.anchor_m, &point).unwrap();
                assert!((ik.chord_m[i] + ik.wrap_m[i] - g.length_m()).abs() < 1e-12);
                let r = &report.cables[i];
                assert_eq!(r.wrap_m, Some(g.wrap_m));
                assert!((r.length_m - g.length_m()).abs() < 1e-12);
                assert!((r.chord_m - ik.chord_m[i]).abs() < 1e-12);
            }
            // l̇ = J v against central differences of the lengths along random twists.
            let jac = ik.jacobian();
            for _ in 0..3 {
                let v =
                    Vector6::from_fn(|k, _| rng.range(-1.0, 1.0) * if k < 3 { 1.0 } else { 0.3 });
                let rates = &jac * nalgebra::DVector::from_column_slice(v.as_slice());
                let h = 1e-6;
                let lp = straight_lengths(&robot, &mut ik, &moved(pose, &v, h));
                let lm = straight_lengths(&robot, &mut ik, &moved(pose, &v, -h));
                for i in 0..robot.cable_count() {
                    worst = worst.max(((lp[i] - lm[i]) / (2.0 * h) - rates[i]).abs());
                }
                ik.compute(&robot, pose).unwrap();
            }
        }
    }
    assert!(ik_solver_checked > 10);
    assert!(
        worst < 1e-7,
        "J v vs differences of the pulley lengths: {worst:e}"
    );
}

#[test]
fn straight_fk_inverts_ik_over_pulleys() {
    let mut worst = 0.0_f64;
    let mut n = 0;
    for (robot, poses) in cases(2, 12, 3) {
        let mut ik = StraightIk::new(&robot);
        for pose in &poses {
            let lengths = straight_lengths(&robot, &mut ik, pose);
            let mut g = pose.to_array();
            g[0] += 0.02;
            g[2] -= 0.01;
            g[5] += 0.01;
            let guess = Pose::from_slice(&g).unwrap();
            let fk =
                forward_kinematics(&robot, &lengths, Some(&guess), &FkSettings::default()).unwrap();
            assert_eq!(fk.status, FkStatus::Converged);
            worst = worst.max((fk.pose.position_m - pose.position_m).norm());
            n += 1;
        }
    }
    assert!(n > 10);
    assert!(worst < 1e-9, "{worst:e}");
}

#[test]
fn coupled_ik_over_pulleys_is_in_equilibrium_and_sagging_fk_inverts_it() {
    let mut worst = (0.0_f64, 0.0_f64);
    let mut n = 0;
    let fk_settings = SagFkSettings::default();
    for (robot, poses) in cases(3, 10, 3) {
        let mut solver = Pipeline::new(
            &robot,
            ik_settings(CableModel::ElasticCatenary, Coupling::Coupled),
        );
        for pose in &poses {
            let report = solver.solve(&robot, &pose.to_array());
            if report.status != IkStatus::Ok {
                continue;
            }
            worst.0 = worst.0.max(report.equilibrium_residual);
            assert!(report
                .cables
                .iter()
                .all(|c| c.wrap_m.is_some_and(|w| w >= 0.0)));
            let lengths: Vec<f64> = report.cables.iter().map(|c| c.length_m).collect();
            // An IK pose that is an unstable equilibrium of its lengths is no rest pose: the
            // FK reports it `unstable`, never `converged`.
            let model = CableModel::ElasticCatenary;
            if is_stable_equilibrium(&robot, model, &lengths, &Load::default(), pose) != Some(true)
            {
                continue;
            }
            let fk = sagging_fk(
                &robot,
                CableModel::ElasticCatenary,
                &lengths,
                &Load::default(),
                Some(pose),
                &fk_settings,
            )
            .unwrap();
            assert_eq!(fk.status, FkStatus::Converged, "{:?}", fk.residual);
            worst.1 = worst.1.max((fk.pose.position_m - pose.position_m).norm());
            n += 1;
        }
    }
    assert!(n > 8, "{n}");
    assert!(worst.0 <= 1e-9, "coupled residual {:e}", worst.0);
    assert!(
        worst.1 < 1e-8,
        "sagging FK vs the coupled pose {:e}",
        worst.1
    );
}

#[test]
fn a_vanishing_pulley_is_the_anchor() {
    let mut rng = Rng::new(8);
    for k in 0..6 {
        let spec = random_robot_spec(&mut rng, RobotShape::Suspended, 8);
        let plain = Robot::from_spec(spec.clone(), "plain.toml").unwrap();
        let mut tiny = spec;
        for (i, c) in tiny.cables.iter_mut().enumerate() {
            let s = if (i + k) % 2 == 0 { 1.0 } else { -1.0 };
            c.pulley = Some(cdpr::model::PulleySpec {
                radius_m: 1e-9,
                axis: [0.1 * s, 0.0, s],
            });
        }
        let tiny = Robot::from_spec(tiny, "tiny.toml").unwrap();
        if plain.tension_min_n().iter().any(|&t| t < 1.0) {
            continue;
        }
        for pose in feasible_poses(&plain, &mut rng, 2, 400) {
            for (cable, coupling) in [
                (CableModel::Elastic, Coupling::Decoupled),
                (CableModel::Catenary, Coupling::Decoupled),
                (CableModel::ElasticCatenary, Coupling::Coupled),
            ] {
                let a = Pipeline::new(&plain, ik_settings(cable, coupling))
                    .solve(&plain, &pose.to_array());
                let b = Pipeline::new(&tiny, ik_settings(cable, coupling))
                    .solve(&tiny, &pose.to_array());
                assert_eq!(a.status, b.status);
                if a.status != IkStatus::Ok {
                    continue;
                }
                for (x, y) in a.cables.iter().zip(&b.cables) {
                    assert!(
                        (x.length_m - y.length_m).abs() < 1e-7,
                        "{cable:?}: {} vs {}",
                        x.length_m,
                        y.length_m
                    );
                    assert!((x.tension_n - y.tension_n).abs() < 1e-5 * x.tension_n.max(1.0));
                    assert!(x.wrap_m.is_none() && y.wrap_m.is_some());
                }
            }
        }
    }
}

/// A built-in robot with pulleys at every anchor (radius 5 cm; vertical or tilted axes).
fn builtin_with_pulleys(name: &str, tilted: bool) -> Robot {
    let spec = cdpr::model::builtin(name).unwrap().spec().clone();
    let mut rng = Rng::new(5);
    let axes = if tilted {
        PulleyAxes::Tilted
    } else {
        PulleyAxes::Vertical
    };
    let mut spec = with_random_pulleys(&spec, &mut rng, axes);
    for c in &mut spec.cables {
        if let Some(p) = &mut c.pulley {
            p.radius_m = 0.05;
        }
    }
    Robot::from_spec(spec, name).unwrap()
}

#[test]
fn trajectory_cable_speeds_and_accelerations_over_pulleys() {
    use cdpr::trajectory::{
        InverseDynamics, InverseDynamicsSettings, Path, TimedPath, Trajectory, TrajectorySettings,
    };
    for tilted in [false, true] {
        let robot = builtin_with_pulleys("tho8", tilted);
        let path = Path::Circle {
            center_m: Vector3::new(0.0, 0.0, 1.0),
            radius_m: 0.8,
            tilt_x_deg: 10.0,
            orientation_rad: Vector3::new(0.02, -0.03, 0.05),
        };
        let timed = TimedPath::new(&path, &TrajectorySettings::default()).unwrap();
        let mut id = InverseDynamics::new(&robot, InverseDynamicsSettings::default()).unwrap();
        let mut ik = StraightIk::new(&robot);
        let (mut worst_v, mut worst_a) = (0.0_f64, 0.0_f64);
        for k in 1..20 {
            let t = timed.duration_s() * k as f64 / 20.0;
            let h = 1e-4;
            let samples: Vec<_> = [t - h, t, t + h]
                .iter()
                .map(|&s| timed.evaluate(s))
                .collect();
            let traj = Trajectory {
                samples: samples.clone(),
                duration_s: timed.duration_s(),
                length_m: timed.length_m(),
                closed: false,
            };
            let report = id.solve(&robot, &traj);
            let node = &report.nodes[1];
            let l: Vec<Vec<f64>> = samples
                .iter()
                .map(|s| straight_lengths(&robot, &mut ik, &s.pose))
                .collect();
            for (i, ((lm, l0), lp)) in l[0].iter().zip(&l[1]).zip(&l[2]).enumerate() {
                assert!((node.length_m[i] - l0).abs() < 1e-12);
                let v = (lp - lm) / (2.0 * h);
                let a = (lp - 2.0 * l0 + lm) / (h * h);
                worst_v = worst_v.max((node.chord_speed_m_s[i] - v).abs());
                worst_a = worst_a.max((node.chord_accel_m_s2[i] - a).abs());
            }
        }
        assert!(worst_v < 1e-8, "speeds: {worst_v:e}");
        assert!(worst_a < 1e-5, "accelerations: {worst_a:e}");
    }
}

#[test]
fn quasi_static_accuracy_over_pulleys() {
    use cdpr::simulation::{
        simulate, Compensation, NodeStatus, SimulationMode, SimulationSettings,
    };
    use cdpr::trajectory::{Path, Sampling, TimedPath, TrajectorySettings};
    for tilted in [false, true] {
        let robot = builtin_with_pulleys("tho8", tilted);
        let path = Path::Circle {
            center_m: Vector3::new(0.0, 0.0, 1.0),
            radius_m: 0.8,
            tilt_x_deg: 0.0,
            orientation_rad: Vector3::zeros(),
        };
        let timed = TimedPath::new(&path, &TrajectorySettings::default()).unwrap();
        let nodes = timed.sample(Sampling::Nodes(6)).unwrap();
        let run = |compensation| {
            let settings = SimulationSettings {
                compensation,
                mode: SimulationMode::QuasiStatic,
                ..Default::default()
            };
            simulate(&robot, &timed, &nodes, &settings).unwrap()
        };
        // The coupled commands are the plant's own physics (pulleys and sagging cables):
        // the platform settles where it was asked to.
        let coupled = run(Compensation::Coupled);
        assert!(coupled.nodes.iter().all(|n| n.status == NodeStatus::Ok));
        assert!(
            coupled.summary.max_position_error_m < 1e-7,
            "{}",
            coupled.summary.max_position_error_m
        );
        let elastic = run(Compensation::ElasticTrda);
        let none = run(Compensation::None);
        assert!(none.summary.max_position_error_m > elastic.summary.max_position_error_m);
    }
}

#[test]
fn sagging_workspace_over_pulleys_tends_to_the_straight_one() {
    use cdpr::workspace::{
        evaluate_grid, CableChoice, GridAxis, SaggingCables, WfwMargin, WorkspaceGrid,
        WorkspaceSettings,
    };
    let text = include_str!("../../../examples/robots/tho8-pulleys.toml");
    let text = text.replacen("[cable]\n", "[cable]\nlinear_density_kg_per_m = 1e-9\n", 1);
    let robot = Robot::from_toml(&text, "tho8-pulleys-weightless.toml").unwrap();
    let grid = WorkspaceGrid::positions(
        GridAxis::new(-2.4, 2.4, 6),
        GridAxis::new(-2.4, 2.4, 6),
        GridAxis::new(1.0, 2.5, 2),
        [0.0; 3],
    );
    let exact = WorkspaceSettings {
        wfw_margin: WfwMargin::TensionDistance,
        ..WorkspaceSettings::default()
    };
    let sagging = WorkspaceSettings {
        cable: CableChoice::Sagging(SaggingCables {
            model: CableModel::ElasticCatenary,
            ..SaggingCables::default()
        }),
        ..WorkspaceSettings::default()
    };
    let a = evaluate_grid(&robot, &exact, &grid, &|_| {}).unwrap();
    let b = evaluate_grid(&robot, &sagging, &grid, &|_| {}).unwrap();
    let feasible = a.iter().filter(|r| r.feasible).count();
    assert!(
        feasible > 5 && feasible < a.len() - 5,
        "{feasible} of {}",
        a.len()
    );
    for (e, s) in a.iter().zip(&b) {
        if e.margin.abs() > 1e-6 {
            assert_eq!(e.feasible, s.feasible);
        }
        if s.feasible {
            assert!(s.margin >= -1e-9 && s.margin <= e.margin + 1e-6);
        }
    }
}
