//! The per-cable winch zero offset `length_offset_m` (SPEC §7.6): validated finite, absent
//! = 0, round-trips through the TOML; `ik` reports commands = true unstrained length −
//! offset, and `fk` adds the offset back, so FK(IK(x)) = x whatever the offsets.

use cdpr::cable::CableModel;
use cdpr::kinematics::FkStatus;
use cdpr::model::builtin;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{sagging_fk, CoupledSettings, Coupling, SagFkSettings};
use cdpr::statics::Load;
use cdpr::{Robot, RobotSpec};

/// tho8 with offsets `k · 7 mm − 20 mm` on cable k.
fn offset_robot() -> Robot {
    let mut spec = builtin("tho8").unwrap().spec().clone();
    for (k, c) in spec.cables.iter_mut().enumerate() {
        c.length_offset_m = Some(0.007 * k as f64 - 0.02);
    }
    Robot::from_spec(spec, "offsets.toml").unwrap()
}

#[test]
fn absent_offset_is_zero_and_builtins_print_unchanged() {
    let robot = builtin("tho8").unwrap();
    assert!(robot.cables().iter().all(|c| c.length_offset_m == 0.0));
    assert!(!robot.to_toml().contains("length_offset_m"));
}

#[test]
fn offsets_round_trip_through_the_toml() {
    let robot = offset_robot();
    let text = robot.to_toml();
    assert!(text.contains("length_offset_m = -0.02"), "{text}");
    let back = Robot::from_toml(&text, "back.toml").unwrap();
    assert_eq!(back, robot);
    for (k, c) in back.cables().iter().enumerate() {
        assert_eq!(c.length_offset_m, 0.007 * k as f64 - 0.02);
    }
}

#[test]
fn non_finite_offset_is_rejected_naming_the_field() {
    let text = builtin("tho8").unwrap().to_toml();
    for bad in ["nan", "inf", "-inf"] {
        let with = text.replacen(
            "[[cables]]\n",
            &format!("[[cables]]\nlength_offset_m = {bad}\n"),
            1,
        );
        let spec = RobotSpec::from_toml(&with, "bad.toml").unwrap();
        let err = Robot::from_spec(spec, "bad.toml").unwrap_err().to_string();
        assert!(
            err.contains("bad.toml") && err.contains("cables[0].length_offset_m"),
            "{err}"
        );
    }
    let unknown = text.replacen("[[cables]]\n", "[[cables]]\nlength_offset = 0.1\n", 1);
    assert!(RobotSpec::from_toml(&unknown, "bad.toml").is_err());
}

fn ik(robot: &Robot, model: CableModel, pose: &[f64; 6]) -> (Vec<f64>, Vec<f64>) {
    let settings = PipelineSettings {
        cable: model,
        coupling: Coupling::Coupled,
        coupled: CoupledSettings::default(),
        ..PipelineSettings::default()
    };
    let mut solver = Pipeline::new(robot, settings);
    let r = solver.solve(robot, pose);
    assert_eq!(r.status, IkStatus::Ok, "{:?}", r.message);
    let reported = r.cables.iter().map(|c| c.length_m).collect();
    let true_l0 = solver
        .cable_solutions()
        .iter()
        .map(|c| c.length_m)
        .collect();
    (reported, true_l0)
}

#[test]
fn ik_subtracts_and_fk_adds_the_offset() {
    let nominal = builtin("tho8").unwrap();
    let robot = offset_robot();
    let pose = [0.3, -0.2, 1.1, 0.02, -0.01, 0.03];
    for model in [CableModel::Straight, CableModel::ElasticCatenary] {
        let (plain, _) = ik(&nominal, model, &pose);
        let (cmd, true_l0) = ik(&robot, model, &pose);
        for (k, c) in robot.cables().iter().enumerate() {
            // The physics does not change: the true length is the nominal robot's.
            assert!((true_l0[k] - plain[k]).abs() < 1e-12);
            assert!((cmd[k] - (plain[k] - c.length_offset_m)).abs() < 1e-12);
        }
        let fk_of = |r: &Robot| {
            let settings = SagFkSettings::default();
            sagging_fk(r, model, &cmd, &Load::default(), None, &settings).unwrap()
        };
        let fk = fk_of(&robot);
        assert_eq!(fk.status, FkStatus::Converged);
        let err = (fk.pose.position_m - nalgebra::Vector3::new(pose[0], pose[1], pose[2])).norm();
        assert!(err < 1e-9, "{model:?}: FK(IK(x)) off by {err:e} m");
        // The nominal robot given the same commands lands elsewhere (cm-scale offsets).
        let off = fk_of(&nominal);
        let miss = (off.pose.position_m - fk.pose.position_m).norm();
        assert!(
            miss > 1e-3,
            "{model:?}: offsets moved the pose by only {miss:e} m"
        );
    }
}
