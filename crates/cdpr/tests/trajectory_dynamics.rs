//! Inverse dynamics along trajectories: the equilibrium with the inertial wrench, rest =
//! statics, cable speeds and accelerations against finite differences, winch angles, the
//! cable-length hook, continuity (dsa vs qpa), reduced patterns, invalid poses.

use approx::assert_relative_eq;
use std::sync::{Arc, Mutex};

use cdpr::cable::{
    CableModel, CableSolution, CableSolver, CableStatus, SagInputs, SagModel, SagScratch,
};
use cdpr::dynamics::required_cable_wrench;
use cdpr::model::builtin;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionSettings};
use cdpr::trajectory::{
    plan, InverseDynamics, InverseDynamicsSettings, Path, Sampling, TimeScaling, TimedPath,
    TrajectorySettings,
};
use cdpr::{Robot, StraightIk};
use nalgebra::{DVector, Vector3};

fn tho8_circle(sampling: Sampling, scaling: TimeScaling) -> cdpr::trajectory::Trajectory {
    let path = Path::Circle {
        center_m: Vector3::new(0.0, 0.0, 1.0),
        radius_m: 1.0,
        tilt_x_deg: 0.0,
        orientation_rad: Vector3::zeros(),
    };
    plan(
        &path,
        &TrajectorySettings {
            time_scaling: scaling,
            sampling,
            ..TrajectorySettings::default()
        },
    )
    .unwrap()
}

const FAST: TimeScaling = TimeScaling::Trapezoidal {
    max_velocity_m_s: 1.0,
    max_acceleration_m_s2: 2.0,
};

fn settings(method: TensionMethod) -> InverseDynamicsSettings {
    InverseDynamicsSettings {
        pipeline: PipelineSettings {
            tension: TensionSettings {
                method,
                ..TensionSettings::default()
            },
            load: Load {
                payload_kg: 20.0,
                ..Load::default()
            },
            ..PipelineSettings::default()
        },
        home_length_m: None,
    }
}

fn with_cable(mut s: InverseDynamicsSettings, cable: CableModel) -> InverseDynamicsSettings {
    s.pipeline.cable = cable;
    s
}

#[test]
fn tensions_balance_the_inertial_wrench_on_a_circle() {
    let robot = builtin("tho8").unwrap();
    let traj = tho8_circle(Sampling::Nodes(126), FAST);
    let s = settings(TensionMethod::Qpa);
    let mut id = InverseDynamics::new(&robot, s.clone()).unwrap();
    let report = id.solve(&robot, &traj);
    assert_eq!(report.nodes.len(), 126);
    assert_eq!(report.failed_nodes, 0);
    let mut ik = StraightIk::new(&robot);
    for (node, sample) in report.nodes.iter().zip(&traj.samples) {
        assert_eq!(node.status, IkStatus::Ok);
        ik.compute(&robot, &sample.pose).unwrap();
        let tau = DVector::from_column_slice(&node.tensions_n);
        let supplied = &ik.structure * tau;
        let required = required_cable_wrench(
            &robot,
            &s.pipeline.load,
            &ik.rotation,
            &sample.velocity,
            &sample.acceleration,
        );
        for k in 0..6 {
            assert!(
                (supplied[k] - required[k]).abs() < 1e-8,
                "A τ ≠ M v̇ + C v − w"
            );
        }
        assert!(node.residual_n < 1e-8);
        for (t, c) in node.tensions_n.iter().zip(robot.cables()) {
            assert!(*t >= c.props.tension_min_n - 1e-9 && *t <= c.props.tension_max_n + 1e-9);
        }
        // Straight cables: L0 is the chord (the cable model computes it from the cable
        // plane's coordinates, the kinematics from the 3-D vector: equal to round-off).
        for (l, c) in node.length_m.iter().zip(&node.chord_m) {
            assert_relative_eq!(*l, *c, max_relative = 4.0 * f64::EPSILON);
        }
    }
    // The inertial wrench matters: centripetal force m v²/R at cruise speed ~ 100 N.
    let peak = report
        .nodes
        .iter()
        .map(|n| (n.momentum_rate[0].powi(2) + n.momentum_rate[1].powi(2)).sqrt())
        .fold(0.0, f64::max);
    assert!(peak > 50.0, "peak horizontal inertial force {peak} N");
}

#[test]
fn at_rest_the_tensions_are_the_static_ones() {
    let robot = builtin("tho8").unwrap();
    let traj = tho8_circle(Sampling::Nodes(10), FAST);
    let s = settings(TensionMethod::Qpa);
    let report = InverseDynamics::new(&robot, s.clone())
        .unwrap()
        .solve(&robot, &traj);
    let mut ik = Pipeline::new(
        &robot,
        PipelineSettings {
            tension: s.pipeline.tension.clone(),
            cable: CableModel::Straight,
            coupling: Coupling::Decoupled,
            coupled: CoupledSettings::default(),
            warm_start: false,
            surrogate: None,
            load: s.pipeline.load,
        },
    );
    let statics = ik.solve(&robot, &traj.samples[0].pose.to_array());
    for (a, b) in report.nodes[0].tensions_n.iter().zip(&statics.cables) {
        assert_relative_eq!(*a, b.tension_n, epsilon = 1e-9);
    }
}

#[test]
fn cable_speeds_and_accelerations_match_finite_differences() {
    let robot = builtin("tho8").unwrap();
    let path = Path::Polyline {
        waypoints: vec![
            cdpr::Pose::from_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]).unwrap(),
            cdpr::Pose::from_slice(&[0.6, -0.4, 1.3, 0.05, -0.04, 0.08]).unwrap(),
        ],
    };
    let ts = TrajectorySettings {
        time_scaling: TimeScaling::Quintic {
            max_velocity_m_s: 0.8,
            max_acceleration_m_s2: 2.0,
        },
        sampling: Sampling::Period(0.05),
        ..TrajectorySettings::default()
    };
    let timed = TimedPath::new(&path, &ts).unwrap();
    let traj = timed.sample(ts.sampling).unwrap();
    let report = InverseDynamics::new(&robot, settings(TensionMethod::Qpa))
        .unwrap()
        .solve(&robot, &traj);
    let mut ik = StraightIk::new(&robot);
    let mut chords = |t: f64| {
        ik.compute(&robot, &timed.evaluate(t).pose).unwrap();
        ik.chord_m.clone()
    };
    let h = 1e-4;
    let winch = robot.winch();
    for node in report.nodes.iter().skip(1).take(traj.samples.len() - 2) {
        let (lm, l0, lp) = (
            chords(node.time_s - h),
            chords(node.time_s),
            chords(node.time_s + h),
        );
        let (sm, sp) = (chords(node.time_s - 1e-6), chords(node.time_s + 1e-6));
        for i in 0..8 {
            assert_relative_eq!(
                node.chord_speed_m_s[i],
                (sp[i] - sm[i]) / 2e-6,
                epsilon = 1e-9
            );
            let acc = (lp[i] - 2.0 * l0[i] + lm[i]) / (h * h);
            assert_relative_eq!(node.chord_accel_m_s2[i], acc, epsilon = 1e-5);
            assert_relative_eq!(
                node.motor_speed_rad_s[i],
                node.chord_speed_m_s[i] * winch.gear_ratio / winch.drum_radius_m,
                epsilon = 1e-12
            );
            let r = node.winch_reference(i);
            assert_eq!(r.angle_rad, node.motor_angle_rad[i]);
            assert_eq!(r.velocity_rad_s, node.motor_speed_rad_s[i]);
            assert_relative_eq!(
                r.acceleration_rad_s2,
                node.chord_accel_m_s2[i] * winch.gear_ratio / winch.drum_radius_m,
                epsilon = 1e-12
            );
        }
    }
}

#[test]
fn winch_angles_follow_the_paid_out_length() {
    let robot = builtin("tho8").unwrap();
    let traj = tho8_circle(Sampling::Nodes(40), FAST);
    let s = with_cable(settings(TensionMethod::Qpa), CableModel::Elastic);
    let report = InverseDynamics::new(&robot, s)
        .unwrap()
        .solve(&robot, &traj);
    assert_eq!(report.cable_model, "elastic");
    assert_eq!(report.home_length_m, report.nodes[0].length_m);
    let w = robot.winch();
    for node in &report.nodes {
        for i in 0..8 {
            let paid = node.length_m[i] - report.home_length_m[i];
            assert_relative_eq!(
                node.drum_angle_rad[i],
                paid / w.drum_radius_m,
                epsilon = 1e-12
            );
            assert_relative_eq!(
                node.motor_angle_rad[i],
                w.gear_ratio * paid / w.drum_radius_m,
                epsilon = 1e-11
            );
            // Elastic: L0 = L_s / (1 + τ/EA), shorter than the chord.
            let ea = robot.cables()[i].props.axial_stiffness_n().unwrap();
            assert_relative_eq!(
                node.length_m[i],
                node.chord_m[i] / (1.0 + node.tensions_n[i] / ea),
                epsilon = 1e-14
            );
            assert!(node.length_m[i] < node.chord_m[i]);
        }
    }
    assert!(report.nodes[0].motor_angle_rad.iter().all(|&a| a == 0.0));
    // A given home: the angles are relative to it.
    let home = vec![4.0; 8];
    let s = InverseDynamicsSettings {
        home_length_m: Some(home.clone()),
        ..with_cable(settings(TensionMethod::Qpa), CableModel::Elastic)
    };
    let r2 = InverseDynamics::new(&robot, s)
        .unwrap()
        .solve(&robot, &traj);
    assert_relative_eq!(
        r2.nodes[3].drum_angle_rad[2],
        (r2.nodes[3].length_m[2] - 4.0) / w.drum_radius_m,
        epsilon = 1e-12
    );
}

/// A cable model (a [`SagModel`] like the surrogates) that records what the pipeline gives
/// it and fails on request.
#[derive(Debug)]
struct Recorder {
    calls: Mutex<Vec<(usize, f64, f64)>>,
    fail_cable: Option<usize>,
}

impl SagModel for Recorder {
    fn name(&self) -> &'static str {
        "recorder"
    }
    fn exact_model(&self) -> Option<CableModel> {
        None
    }
    fn check(&self, _robot: &cdpr::Robot) -> Result<(), String> {
        Ok(())
    }
    fn scratch(&self) -> SagScratch {
        Box::new(())
    }
    fn solve(
        &self,
        inputs: &SagInputs,
        _warm: bool,
        _scratch: &mut SagScratch,
        out: &mut [CableSolution],
    ) -> Option<bool> {
        let robot = builtin("tho8").unwrap();
        let pose = cdpr::Pose::from_slice(inputs.pose).unwrap();
        let mut ik = StraightIk::new(&robot);
        ik.compute(&robot, &pose).unwrap();
        let solver = CableSolver::new(CableModel::Straight, inputs.params[0]);
        for (i, c) in out.iter_mut().enumerate() {
            let chord = inputs.chords_m[i];
            assert_relative_eq!(ik.chord_m[i], chord, epsilon = 1e-12);
            assert_relative_eq!(inputs.planes[i].chord_m(), chord, epsilon = 1e-12);
            let tau = inputs.tensions_n[i];
            self.calls.lock().unwrap().push((i, tau, chord));
            *c = solver.solve_tension(inputs.planes[i].x_m, inputs.planes[i].z_m, tau);
            c.length_m = chord + 1e-3;
            if Some(i) == self.fail_cable {
                c.status = CableStatus::NotProgressing;
            }
        }
        Some(true)
    }
}

fn recording(fail_cable: Option<usize>) -> (Arc<Recorder>, InverseDynamicsSettings) {
    let rec = Arc::new(Recorder {
        calls: Mutex::new(Vec::new()),
        fail_cable,
    });
    let mut s = settings(TensionMethod::Qpa);
    s.pipeline.surrogate = Some(rec.clone());
    (rec, s)
}

#[test]
fn cable_stage_gets_each_cable_tension_and_geometry() {
    let robot = builtin("tho8").unwrap();
    let traj = tho8_circle(Sampling::Nodes(5), FAST);
    let (rec, s) = recording(None);
    let report = InverseDynamics::new(&robot, s)
        .unwrap()
        .solve(&robot, &traj);
    assert_eq!(report.cable_model, "recorder");
    let calls = rec.calls.lock().unwrap().clone();
    assert_eq!(calls.len(), 5 * 8);
    for (k, node) in report.nodes.iter().enumerate() {
        for i in 0..8 {
            let (idx, tau, chord) = calls[8 * k + i];
            assert_eq!(idx, i);
            assert_eq!(tau, node.tensions_n[i]);
            assert_eq!(node.length_m[i], chord + 1e-3);
        }
    }
    let (_, s) = recording(Some(3));
    let report = InverseDynamics::new(&robot, s)
        .unwrap()
        .solve(&robot, &traj);
    assert_eq!(report.failed_nodes, 5);
    assert!(report
        .nodes
        .iter()
        .all(|n| n.status == IkStatus::Infeasible && n.length_m[3].is_nan()));
    assert!(report.nodes[0]
        .message
        .as_ref()
        .unwrap()
        .contains("cable 3"));
}

fn max_step(report: &cdpr::trajectory::DynamicsReport) -> f64 {
    report
        .nodes
        .windows(2)
        .flat_map(|p| (0..8).map(move |i| (p[1].tensions_n[i] - p[0].tensions_n[i]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn continuity_is_reported_and_qpa_is_smoother_than_dsa() {
    let robot = builtin("tho8").unwrap();
    let traj = tho8_circle(Sampling::Nodes(126), FAST);
    let run = |m| {
        InverseDynamics::new(&robot, settings(m))
            .unwrap()
            .solve(&robot, &traj)
    };
    let (dsa, qpa) = (run(TensionMethod::Dsa), run(TensionMethod::Qpa));
    for r in [&dsa, &qpa] {
        assert_eq!(r.failed_nodes, 0);
        assert_eq!(r.max_tension_step_n, max_step(r));
        let per: f64 = r
            .max_tension_step_per_cable_n
            .iter()
            .copied()
            .fold(0.0, f64::max);
        assert_eq!(per, r.max_tension_step_n);
    }
    assert!(
        qpa.max_tension_step_n < dsa.max_tension_step_n,
        "qpa {} N vs dsa {} N",
        qpa.max_tension_step_n,
        dsa.max_tension_step_n
    );
}

#[test]
fn planar_robot_on_a_vertical_circle() {
    let robot: Robot = builtin("planar4").unwrap();
    let path = Path::Circle {
        center_m: Vector3::new(0.0, 0.0, 1.0),
        radius_m: 0.3,
        tilt_x_deg: 90.0,
        orientation_rad: Vector3::zeros(),
    };
    let traj = plan(
        &path,
        &TrajectorySettings {
            sampling: Sampling::Nodes(60),
            ..TrajectorySettings::default()
        },
    )
    .unwrap();
    let s = InverseDynamicsSettings::default();
    let report = InverseDynamics::new(&robot, s.clone())
        .unwrap()
        .solve(&robot, &traj);
    assert_eq!(report.failed_nodes, 0);
    let mut ik = StraightIk::new(&robot);
    for (node, sample) in report.nodes.iter().zip(&traj.samples) {
        ik.compute(&robot, &sample.pose).unwrap();
        let supplied = &ik.structure * DVector::from_column_slice(&node.tensions_n);
        let req = node.cable_wrench;
        for (r, &k) in robot.motion().rows().iter().enumerate() {
            assert!((supplied[r] - req[k]).abs() < 1e-8);
        }
        assert_eq!(supplied.len(), 3);
    }
}

#[test]
fn invalid_poses_are_per_node_errors() {
    // A horizontal circle leaves the planar robot's x–z plane.
    let robot = builtin("planar4").unwrap();
    let path = Path::Circle {
        center_m: Vector3::new(0.0, 0.0, 1.0),
        radius_m: 0.3,
        tilt_x_deg: 0.0,
        orientation_rad: Vector3::zeros(),
    };
    let traj = plan(
        &path,
        &TrajectorySettings {
            sampling: Sampling::Nodes(4),
            ..TrajectorySettings::default()
        },
    )
    .unwrap();
    let report = InverseDynamics::new(&robot, InverseDynamicsSettings::default())
        .unwrap()
        .solve(&robot, &traj);
    // φ = 0 and π lie on the x axis (y = 0 exactly? sin π ≠ 0 in floating point).
    assert_eq!(report.nodes[0].status, IkStatus::Ok);
    assert_eq!(report.nodes[1].status, IkStatus::Error);
    assert!(report.nodes[1].message.as_ref().unwrap().contains("`y`"));
    assert!(report.failed_nodes >= 2);
    assert_eq!(report.max_tension_step_n, 0.0);
}

#[test]
fn sag_models_through_the_hook_match_decoupled_ik() {
    let robot = builtin("tho8").unwrap();
    let traj = tho8_circle(Sampling::Nodes(20), FAST);
    let s = settings(TensionMethod::Qpa);
    let closed = InverseDynamics::new(&robot, with_cable(s.clone(), CableModel::Elastic))
        .unwrap()
        .solve(&robot, &traj);
    // Elastic catenary: at rest (first node) the same L0 as the decoupled `ik` pipeline.
    let report = InverseDynamics::new(&robot, with_cable(s.clone(), CableModel::ElasticCatenary))
        .unwrap()
        .solve(&robot, &traj);
    assert_eq!(report.failed_nodes, 0);
    assert_eq!(report.cable_model, "elastic-catenary");
    let mut ik = Pipeline::new(
        &robot,
        PipelineSettings {
            tension: s.pipeline.tension.clone(),
            cable: CableModel::ElasticCatenary,
            coupling: Coupling::Decoupled,
            coupled: CoupledSettings::default(),
            warm_start: false,
            surrogate: None,
            load: s.pipeline.load,
        },
    );
    let at_rest = ik.solve(&robot, &traj.samples[0].pose.to_array());
    for (i, c) in at_rest.cables.iter().enumerate() {
        assert_relative_eq!(
            report.nodes[0].length_m[i],
            c.length_m,
            max_relative = 1e-10
        );
    }
    // Sag makes the cables longer than the elastic straight ones.
    for (n_sag, n_el) in report.nodes.iter().zip(&closed.nodes) {
        for i in 0..8 {
            assert!(n_sag.length_m[i] > n_el.length_m[i]);
        }
    }
}

#[test]
fn bad_home_lengths_are_errors() {
    use cdpr::TrajectoryError;
    let robot = builtin("tho8").unwrap();
    for (home, needle) in [
        (vec![4.0; 7], "expected 8 values"),
        (vec![f64::NAN; 8], "finite"),
    ] {
        let s = InverseDynamicsSettings {
            home_length_m: Some(home),
            ..InverseDynamicsSettings::default()
        };
        match InverseDynamics::new(&robot, s) {
            Err(TrajectoryError::InvalidParameter { name, reason }) => {
                assert_eq!(name, "home_length_m");
                assert!(reason.contains(needle), "{reason}");
            }
            Ok(_) => panic!("accepted a bad home length"),
        }
    }
}
