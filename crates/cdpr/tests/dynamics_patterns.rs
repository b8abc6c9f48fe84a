//! Reduced motion patterns and inverse dynamics along planned trajectories: the wrench
//! `M v̇ + C v` of a trajectory, fed to a forward RK4 integration, reproduces the trajectory.

use approx::assert_relative_eq;
use cdpr::dynamics::{reduce_matrix, required_cable_wrench, RigidBody};
use cdpr::model::{builtin, Motion};
use cdpr::statics::{external_wrench, Load};
use cdpr::trajectory::{Path, TimeScaling, TimedPath, TrajectorySettings};
use cdpr::Pose;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3, Vector6};

fn planar_body() -> RigidBody {
    // COM offset in the x–z plane, no products of inertia coupling y: planar motion stays planar.
    RigidBody {
        mass_kg: 5.0,
        com_m: Vector3::new(0.03, 0.0, -0.02),
        inertia_kg_m2: Matrix3::new(0.02, 0.0, 0.004, 0.0, 0.03, 0.0, 0.004, 0.0, 0.025),
    }
}

#[test]
fn planar_pattern_rows_agree_with_full_dynamics() {
    let b = planar_body();
    for k in 0..10 {
        let ry = -0.4 + 0.09 * k as f64;
        let r = Rotation3::from_euler_angles(0.0, ry, 0.0);
        let v = Vector6::new(0.3, 0.0, -0.2, 0.0, 1.5 - 0.2 * k as f64, 0.0);
        let w = Vector6::new(2.0, 0.0, -30.0, 0.0, 0.7, 0.0);
        let full = b.acceleration(&r, &v, &w).unwrap();
        // The full 6-D motion stays in the pattern …
        for &k in &[1usize, 3, 5] {
            assert!(full[k].abs() < 1e-12, "component {k}: {}", full[k]);
        }
        // … and equals the reduced forward dynamics on the rows fx, fz, my.
        let red = b
            .acceleration_in_pattern(Motion::Planar3, &r, &v, &w)
            .unwrap();
        assert_relative_eq!(full, red, epsilon = 1e-12);
        let m3 = reduce_matrix(Motion::Planar3, &b.mass_matrix(&r));
        assert_eq!(m3.shape(), (3, 3));
        assert_eq!(m3[(0, 2)], b.mass_matrix(&r)[(0, 4)]);
        assert!(m3.symmetric_eigenvalues().min() > 0.0);
    }
}

#[test]
fn point_mass_pattern_is_newton() {
    let robot = builtin("camera4").unwrap();
    let b = RigidBody::for_robot(&robot, &Load::default());
    let r = Rotation3::identity();
    let v = Vector6::new(0.5, -0.2, 0.1, 0.0, 0.0, 0.0);
    let w = Vector6::new(1.0, 2.0, -49.05, 0.3, 0.1, 0.0);
    let a = b
        .acceleration_in_pattern(Motion::Point3, &r, &v, &w)
        .unwrap();
    assert_relative_eq!(
        a,
        Vector6::new(0.2, 0.4, -9.81, 0.0, 0.0, 0.0),
        epsilon = 1e-12
    );
}

#[test]
fn required_wrench_at_rest_balances_gravity_and_payload() {
    let robot = builtin("tho8").unwrap();
    let load = Load {
        payload_kg: 20.0,
        wrench: [1.0, 0.0, 0.0, 0.0, 0.5, 0.0],
    };
    let r = Rotation3::from_euler_angles(0.05, -0.03, 0.02);
    let z = Vector6::zeros();
    let w = required_cable_wrench(&robot, &load, &r, &z, &z);
    assert_relative_eq!(w, -external_wrench(&robot, &r, &load), epsilon = 1e-12);
    assert_relative_eq!(w[2], 100.0 * 9.81, epsilon = 1e-9);
    // A vertical acceleration adds (m + m_p) a.
    let a = Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    let w2 = required_cable_wrench(&robot, &load, &r, &z, &a);
    assert_relative_eq!(w2[2] - w[2], 100.0, epsilon = 1e-9);
}

/// Integrates `v̇ = M⁻¹(w_req(t) − C v)` with RK4, `w_req` from the trajectory's own
/// `M v̇ + C v`, and returns the largest position and orientation deviation.
fn track(body: &RigidBody, timed: &TimedPath, motion: Motion, dt: f64) -> (f64, f64) {
    let w_req = |t: f64| {
        let s = timed.evaluate(t);
        let r = s.pose.rotation();
        body.momentum_rate(&r, &s.velocity, &s.acceleration)
    };
    let s0 = timed.evaluate(0.0);
    let mut r = s0.pose.position_m;
    let mut q = *UnitQuaternion::from_rotation_matrix(&s0.pose.rotation()).quaternion();
    let mut v = s0.velocity;
    let rotq =
        |q: &nalgebra::Quaternion<f64>| UnitQuaternion::from_quaternion(*q).to_rotation_matrix();
    let deriv = |t: f64, q: &nalgebra::Quaternion<f64>, v: &Vector6<f64>| {
        let w = Vector3::new(v[3], v[4], v[5]);
        let qd = nalgebra::Quaternion::from_parts(0.0, w) * q * 0.5;
        let a = body
            .acceleration_in_pattern(motion, &rotq(q), v, &w_req(t))
            .unwrap();
        (Vector3::new(v[0], v[1], v[2]), qd, a)
    };
    let steps = (timed.duration_s() / dt).ceil() as usize;
    let (mut dp, mut da) = (0.0f64, 0.0f64);
    for k in 0..steps {
        let t = k as f64 * dt;
        let h = dt / 2.0;
        let k1 = deriv(t, &q, &v);
        let k2 = deriv(t + h, &(q + k1.1 * h), &(v + k1.2 * h));
        let k3 = deriv(t + h, &(q + k2.1 * h), &(v + k2.2 * h));
        let k4 = deriv(t + dt, &(q + k3.1 * dt), &(v + k3.2 * dt));
        r += (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * (dt / 6.0);
        q += (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * (dt / 6.0);
        q /= q.norm();
        v += (k1.2 + k2.2 * 2.0 + k3.2 * 2.0 + k4.2) * (dt / 6.0);
        let s = timed.evaluate(t + dt);
        dp = dp.max((s.pose.position_m - r).norm());
        // sin of the angle between the rotations (acos-based angles lose precision near 0).
        let d = s.pose.rotation().matrix().transpose() * rotq(&q).matrix();
        let sk = Vector3::new(
            d[(2, 1)] - d[(1, 2)],
            d[(0, 2)] - d[(2, 0)],
            d[(1, 0)] - d[(0, 1)],
        );
        da = da.max(0.5 * sk.norm());
    }
    (dp, da)
}

/// One smooth quintic segment tracked with RK4 at 2 ms: the error is at round-off level
/// (~1e-11 m). `M` and `C v` are checked independently in `dynamics_rigid_body.rs`; here the
/// check is that the trajectory's `v`, `v̇` (Euler-rate map and its `Ė α̇` term) are the
/// rigid-body motion of its poses, and that the reduced pattern rows reproduce it.
fn assert_tracks(body: &RigidBody, timed: &TimedPath, motion: Motion) {
    let (p, a) = track(body, timed, motion, 2e-3);
    assert!(p < 1e-9 && a < 1e-9, "position {p} m, angle {a} rad");
}

#[test]
fn spatial_trajectory_is_reproduced_by_forward_integration() {
    let robot = builtin("tho8").unwrap();
    let mut body = RigidBody::for_robot(
        &robot,
        &Load {
            payload_kg: 10.0,
            ..Load::default()
        },
    );
    body.com_m = Vector3::new(0.05, -0.04, 0.1);
    body.inertia_kg_m2[(0, 1)] = 0.3;
    body.inertia_kg_m2[(1, 0)] = 0.3;
    let w = |v: [f64; 6]| Pose::from_slice(&v).unwrap();
    let path = Path::Polyline {
        waypoints: vec![
            w([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
            w([0.4, -0.2, 1.3, 0.3, -0.25, 0.4]),
        ],
    };
    let settings = TrajectorySettings {
        time_scaling: TimeScaling::Quintic {
            max_velocity_m_s: 0.6,
            max_acceleration_m_s2: 1.5,
        },
        ..TrajectorySettings::default()
    };
    let timed = TimedPath::new(&path, &settings).unwrap();
    assert_tracks(&body, &timed, Motion::Spatial6);
}

#[test]
fn planar_trajectory_is_reproduced_in_the_pattern() {
    let robot = builtin("planar4").unwrap();
    let mut body = RigidBody::for_robot(&robot, &Load::default());
    body.com_m = Vector3::new(0.03, 0.0, -0.02);
    let w = |v: [f64; 6]| Pose::from_slice(&v).unwrap();
    let path = Path::Polyline {
        waypoints: vec![
            w([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
            w([0.3, 0.0, 1.2, 0.0, 0.4, 0.0]),
        ],
    };
    let settings = TrajectorySettings {
        time_scaling: TimeScaling::Quintic {
            max_velocity_m_s: 0.5,
            max_acceleration_m_s2: 2.0,
        },
        ..TrajectorySettings::default()
    };
    let timed = TimedPath::new(&path, &settings).unwrap();
    assert_tracks(&body, &timed, Motion::Planar3);
    // The planned circle in the x–z plane too (constant orientation).
    let circle = Path::Circle {
        center_m: Vector3::new(0.0, 0.0, 1.0),
        radius_m: 0.3,
        tilt_x_deg: 90.0,
        orientation_rad: Vector3::zeros(),
    };
    let timed = TimedPath::new(&circle, &settings).unwrap();
    let (dp, da) = track(&body, &timed, Motion::Planar3, 2e-3);
    assert!(dp < 1e-9 && da < 1e-12, "position {dp} m, angle {da} rad");
}

#[test]
fn library_rk4_step_tracks_trajectories_and_keeps_the_pattern() {
    use cdpr::dynamics::PlatformState;
    let w = |v: [f64; 6]| Pose::from_slice(&v).unwrap();
    let settings = TrajectorySettings {
        time_scaling: TimeScaling::Quintic {
            max_velocity_m_s: 0.5,
            max_acceleration_m_s2: 2.0,
        },
        ..TrajectorySettings::default()
    };
    for (name, end) in [
        ("tho8", [0.4, -0.2, 1.3, 0.3, -0.25, 0.4]),
        ("planar4", [0.3, 0.0, 1.2, 0.0, 0.4, 0.0]),
    ] {
        let robot = builtin(name).unwrap();
        let mut body = RigidBody::for_robot(&robot, &Load::default());
        body.com_m = Vector3::new(0.03, 0.0, -0.02);
        let path = Path::Polyline {
            waypoints: vec![w([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]), w(end)],
        };
        let timed = TimedPath::new(&path, &settings).unwrap();
        let mut state = PlatformState::at_rest(&timed.evaluate(0.0).pose);
        let mut wrench = |t: f64, _s: &PlatformState| {
            let s = timed.evaluate(t);
            body.momentum_rate(&s.pose.rotation(), &s.velocity, &s.acceleration)
        };
        let dt = 2e-3;
        let steps = (timed.duration_s() / dt).ceil() as usize;
        let mut worst: f64 = 0.0;
        for k in 0..steps {
            let t = k as f64 * dt;
            state = body
                .rk4_step(robot.motion(), &state, t, dt, &mut wrench)
                .unwrap();
            let p = state.pose();
            p.check_for(&robot).unwrap();
            let want = timed.evaluate(t + dt).pose;
            worst = worst.max((p.position_m - want.position_m).norm());
            worst = worst.max((p.angles_rad - want.angles_rad).norm());
        }
        assert!(worst < 1e-9, "{name}: {worst}");
        assert!((state.pose().position_m - Vector3::new(end[0], end[1], end[2])).norm() < 1e-9);
    }
}

#[test]
fn rk4_step_from_the_first_wrench_is_rk4_step() {
    use cdpr::dynamics::PlatformState;
    let robot = builtin("tho8").unwrap();
    let body = RigidBody::for_robot(&robot, &Load::default());
    let pose = Pose::from_slice(&[0.1, -0.2, 1.1, 0.05, -0.03, 0.2]).unwrap();
    let mut state = PlatformState::at_rest(&pose);
    state.velocity = Vector6::new(0.3, -0.1, 0.2, 0.4, -0.2, 0.1);
    // A wrench that depends on the state (a spring towards `pose` and damping) and time.
    let mut wrench = |t: f64, s: &PlatformState| {
        let d = s.position_m - pose.position_m;
        let f = -d * 400.0 - s.velocity.fixed_rows::<3>(0) * 5.0;
        Vector6::new(f.x, f.y, f.z + 785.0 * (1.0 + 0.1 * t), 0.2, -0.1, 0.3 * t)
    };
    let (t, dt) = (0.37, 1e-3);
    let plain = body
        .rk4_step(robot.motion(), &state, t, dt, &mut wrench)
        .unwrap();
    let first = wrench(t, &state);
    let from = body
        .rk4_step_from(robot.motion(), &state, &first, t, dt, &mut wrench)
        .unwrap();
    assert_eq!(plain, from);
    // A different first wrench changes the step: it is used, not re-evaluated.
    let other = body
        .rk4_step_from(robot.motion(), &state, &(first * 1.1), t, dt, &mut wrench)
        .unwrap();
    assert!((other.position_m - plain.position_m).norm() > 1e-8);
}
