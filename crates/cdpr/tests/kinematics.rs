//! Straight-cable kinematics: FK(IK(x)) = x, J = −Aᵀ against central differences of the
//! chord lengths, motion-pattern checks, statics with a COM offset.

use cdpr::kinematics::{forward_kinematics, FkSettings, FkStatus};
use cdpr::model::{builtin, builtin_names};
use cdpr::statics::{external_wrench, Load};
use cdpr::{Pose, PoseError, Robot, StraightIk};
use proptest::prelude::*;

fn pose_for(robot: &Robot, v: [f64; 6]) -> Pose {
    let mut a = v;
    for (k, x) in a.iter_mut().enumerate() {
        if !robot.motion().rows().contains(&k) {
            *x = 0.0;
        }
    }
    Pose::from_slice(&a).unwrap()
}

/// A pose inside each built-in robot's frame, from unit-interval samples.
fn sample_pose(robot: &Robot, s: [f64; 6]) -> Pose {
    let (half, zc, zr, ang) = match robot.name() {
        "tho8" => (1.2, 1.1, 0.5, 0.1),
        "large16" => (4.0, 3.0, 1.5, 0.1),
        "planar4" => (0.5, 1.0, 0.5, 0.3),
        _ => (3.0, 2.0, 1.5, 0.0),
    };
    pose_for(
        robot,
        [
            half * (2.0 * s[0] - 1.0),
            half * (2.0 * s[1] - 1.0),
            zc + zr * (2.0 * s[2] - 1.0),
            ang * (2.0 * s[3] - 1.0),
            ang * (2.0 * s[4] - 1.0),
            ang * (2.0 * s[5] - 1.0),
        ],
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn fk_inverts_ik(robot_idx in 0usize..4, s in prop::array::uniform6(0.0f64..1.0)) {
        let name = builtin_names()[robot_idx];
        let robot = builtin(name).unwrap();
        let pose = sample_pose(&robot, s);
        let mut ik = StraightIk::new(&robot);
        ik.compute(&robot, &pose).unwrap();
        // Start from a nearby pose (a controller knows where it was).
        let mut g = pose.to_array();
        for (k, v) in g.iter_mut().enumerate() {
            if robot.motion().rows().contains(&k) {
                *v += if k < 3 { 0.05 } else { 0.02 };
            }
        }
        let guess = Pose::from_slice(&g).unwrap();
        let sol = forward_kinematics(&robot, &ik.chord_m, Some(&guess), &FkSettings::default()).unwrap();
        prop_assert_eq!(sol.status, FkStatus::Converged);
        let err = sol.pose.to_array().iter().zip(pose.to_array()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        prop_assert!(err <= 1e-9, "{} pose error {} at {:?}", name, err, pose);
    }

    #[test]
    fn jacobian_matches_central_differences(robot_idx in 0usize..4, s in prop::array::uniform6(0.0f64..1.0)) {
        let robot = builtin(builtin_names()[robot_idx]).unwrap();
        let pose = sample_pose(&robot, s);
        let mut ik = StraightIk::new(&robot);
        ik.compute(&robot, &pose).unwrap();
        let jac = ik.jacobian();
        // l̇ = J v with v = [ṙ; ω] (ω in B). Perturb by a small rigid motion.
        let h = 1e-6;
        let rows = robot.motion().rows();
        for (col, &k) in rows.iter().enumerate() {
            let mut plus = StraightIk::new(&robot);
            let mut minus = StraightIk::new(&robot);
            let (pp, pm) = perturb(&pose, k, h);
            plus.compute(&robot, &pp).unwrap();
            minus.compute(&robot, &pm).unwrap();
            for i in 0..robot.cable_count() {
                let fd = (plus.chord_m[i] - minus.chord_m[i]) / (2.0 * h);
                prop_assert!((fd - jac[(i, col)]).abs() < 1e-6, "cable {} dof {}: fd {} vs J {}", i, k, fd, jac[(i, col)]);
            }
        }
    }
}

/// The pose moved by `±h` along velocity component `k` (translation, or rotation about the
/// fixed base axis `k − 3`, composed on the left: R' = exp(±h ê) R).
fn perturb(pose: &Pose, k: usize, h: f64) -> (Pose, Pose) {
    let mv = |s: f64| {
        let mut p = *pose;
        if k < 3 {
            p.position_m[k] += s * h;
        } else {
            let mut axis = nalgebra::Vector3::zeros();
            axis[k - 3] = 1.0;
            let r = nalgebra::Rotation3::from_scaled_axis(axis * (s * h)) * pose.rotation();
            let (rx, ry, rz) = r.euler_angles();
            p.angles_rad = nalgebra::Vector3::new(rx, ry, rz);
        }
        p
    };
    (mv(1.0), mv(-1.0))
}

#[test]
fn structure_matrix_rows_follow_motion_pattern() {
    for name in builtin_names() {
        let robot = builtin(name).unwrap();
        let mut ik = StraightIk::new(&robot);
        ik.compute(&robot, &sample_pose(&robot, [0.5; 6])).unwrap();
        assert_eq!(ik.structure.nrows(), robot.dof());
        assert_eq!(ik.structure.ncols(), robot.cable_count());
        for i in 0..robot.cable_count() {
            assert!((ik.u[i].norm() - 1.0).abs() < 1e-14);
            assert!((ik.l[i].norm() - ik.chord_m[i]).abs() < 1e-14);
        }
    }
}

#[test]
fn tho8_home_chords() {
    let robot = builtin("tho8").unwrap();
    let mut ik = StraightIk::new(&robot);
    ik.compute(
        &robot,
        &Pose::from_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]).unwrap(),
    )
    .unwrap();
    // cable 0: a = (-2.5,-2.25,4), M = (-0.3,0.3,1.2) → l = (-2.2,-2.55,2.8)
    let expect = (2.2f64.powi(2) + 2.55f64.powi(2) + 2.8f64.powi(2)).sqrt();
    assert!((ik.chord_m[0] - expect).abs() < 1e-14);
}

#[test]
fn pose_outside_motion_pattern_is_an_error() {
    let robot = builtin("planar4").unwrap();
    let p = Pose::from_slice(&[0.0, 0.1, 1.0, 0.0, 0.0, 0.0]).unwrap();
    assert!(matches!(
        p.check_for(&robot),
        Err(PoseError::NotInMotionPattern { .. })
    ));
    let p = Pose::from_slice(&[0.0, 0.0, 1.0, 0.0, 0.2, 0.0]).unwrap();
    assert!(p.check_for(&robot).is_ok());
}

#[test]
fn nan_pose_is_an_error() {
    let e = Pose::from_slice(&[0.0, f64::NAN, 1.0, 0.0, 0.0, 0.0]).unwrap_err();
    assert!(e.to_string().contains("`y`"), "{e}");
    assert!(Pose::from_slice(&[0.0; 5]).is_err());
}

#[test]
fn fk_bad_lengths_are_errors_not_panics() {
    let robot = builtin("tho8").unwrap();
    assert!(forward_kinematics(&robot, &[1.0; 3], None, &FkSettings::default()).is_err());
    assert!(forward_kinematics(&robot, &[f64::NAN; 8], None, &FkSettings::default()).is_err());
    // Unreachable lengths: a status, not a panic.
    let sol = forward_kinematics(&robot, &[0.1; 8], None, &FkSettings::default()).unwrap();
    assert_ne!(sol.status, FkStatus::Converged);
}

#[test]
fn fk_default_guess_finds_tho8_pose() {
    let robot = builtin("tho8").unwrap();
    let pose = Pose::from_slice(&[0.3, -0.2, 1.3, 0.02, -0.03, 0.05]).unwrap();
    let mut ik = StraightIk::new(&robot);
    ik.compute(&robot, &pose).unwrap();
    let sol = forward_kinematics(&robot, &ik.chord_m, None, &FkSettings::default()).unwrap();
    assert_eq!(sol.status, FkStatus::Converged);
    for (a, b) in sol.pose.to_array().iter().zip(pose.to_array()) {
        assert!((a - b).abs() < 1e-9);
    }
}

#[test]
fn gravity_wrench_with_com_offset_and_payload() {
    let text = builtin("tho8")
        .unwrap()
        .to_toml()
        .replace("com_m = [0.0, 0.0, 0.0]", "com_m = [0.1, 0.0, 0.0]");
    let robot = Robot::from_toml(&text, "x").unwrap();
    let pose = Pose::from_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2]).unwrap();
    let load = Load {
        payload_kg: 10.0,
        wrench: [1.0, 0.0, 0.0, 0.0, 0.0, 2.0],
    };
    let w = external_wrench(&robot, &pose.rotation(), &load);
    let fz = -9.81 * 90.0;
    assert!((w[2] - fz).abs() < 1e-12);
    assert!((w[0] - 1.0).abs() < 1e-12);
    // COM rotated by 90° about z lies at (0, 0.1, 0): m = (0,0.1,0) × (0,0,-784.8) = (-78.48, 0, 0).
    assert!((w[3] - (-0.1 * 9.81 * 80.0)).abs() < 1e-9, "{}", w[3]);
    assert!(w[4].abs() < 1e-9);
    assert!((w[5] - 2.0).abs() < 1e-12);
}
