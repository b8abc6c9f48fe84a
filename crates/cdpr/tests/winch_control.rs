//! Winch and joint controller (thesis Fig. 5.6): ramp tracking with feed-forward, the
//! steady-state error that friction feed-forward (or an integral term) removes, stiction,
//! viscous spin-down, torque limit.

use approx::assert_relative_eq;
use cdpr::control::{friction_torque, Winch, WinchReference, WinchState};

const DT: f64 = 1e-4;

/// Runs the loop on the ramp `θ_ref = ω t` for `t_end` seconds under a constant tension and
/// returns the final error and the largest |error| over the last half.
fn ramp(winch: &Winch, omega: f64, tension: f64, t_end: f64) -> (f64, f64) {
    let mut s = WinchState::at_rest(0.0);
    let steps = (t_end / DT).round() as usize;
    let mut worst: f64 = 0.0;
    let mut last = 0.0;
    for k in 0..steps {
        let t = k as f64 * DT;
        let r = WinchReference {
            angle_rad: omega * t,
            velocity_rad_s: omega,
            acceleration_rad_s2: 0.0,
        };
        let out = s.step(winch, &r, tension, tension, DT);
        last = out.error_rad;
        if k > steps / 2 {
            worst = worst.max(out.error_rad.abs());
        }
    }
    (last, worst)
}

#[test]
fn ramp_is_tracked_with_full_feedforward() {
    let w = Winch::default();
    for &(omega, tension) in &[(10.0, 500.0), (-6.0, 120.0), (25.0, 1000.0)] {
        let (_, worst) = ramp(&w, omega, tension, 1.0);
        assert!(worst < 1e-9, "ω = {omega}: error {worst} rad");
    }
}

#[test]
fn pd_without_friction_feedforward_has_the_predicted_steady_state_error() {
    let w = Winch {
        feedforward_friction: false,
        ..Winch::default()
    };
    for &omega in &[10.0, -4.0] {
        let (e, _) = ramp(&w, omega, 400.0, 1.0);
        let predicted = (w.viscous_friction_n_m_s_per_rad * omega
            + w.coulomb_friction_n_m * f64::signum(omega))
            / w.kp_n_m_per_rad;
        assert_relative_eq!(e, predicted, max_relative = 1e-6);
        assert!(e.abs() > 1e-3);
    }
    // The friction feed-forward removes it.
    let (_, worst) = ramp(&Winch::default(), 10.0, 400.0, 1.0);
    assert!(worst < 1e-9);
}

#[test]
fn missing_tension_feedforward_shifts_the_error_by_the_tension_torque() {
    let w = Winch {
        feedforward_tension: false,
        ..Winch::default()
    };
    let (e, _) = ramp(&w, 10.0, 500.0, 1.0);
    // Friction is fed forward; the tension torque τ r/N = 2.5 N·m is taken by k_p e.
    assert_relative_eq!(
        e,
        -w.tension_torque_n_m(500.0) / w.kp_n_m_per_rad,
        max_relative = 1e-6
    );
}

#[test]
fn integral_action_removes_the_error_without_friction_feedforward() {
    let w = Winch {
        feedforward_friction: false,
        ki_n_m_per_rad_s: 200.0,
        ..Winch::default()
    };
    let (e, _) = ramp(&w, 10.0, 400.0, 3.0);
    let pd_error = 0.06 / w.kp_n_m_per_rad;
    assert!(e.abs() < 1e-3 * pd_error, "error {e} rad");
}

#[test]
fn smooth_reference_with_varying_tension() {
    // Quintic rest-to-rest motion of 0.2 m of cable in 1 s while the tension varies.
    let w = Winch::default();
    let (len, t_end) = (0.2, 1.0);
    let reference = |t: f64| {
        let x = (t / t_end).clamp(0.0, 1.0);
        let s = len * (10.0 * x.powi(3) - 15.0 * x.powi(4) + 6.0 * x.powi(5));
        let v = len / t_end * (30.0 * x.powi(2) - 60.0 * x.powi(3) + 30.0 * x.powi(4));
        let a = len / t_end.powi(2) * (60.0 * x - 180.0 * x.powi(2) + 120.0 * x.powi(3));
        WinchReference::from_cable(&w, s, v, a)
    };
    let tension = |t: f64| 300.0 + 150.0 * (3.0 * t).sin();
    let run = |winch: &Winch| {
        let mut s = WinchState::at_rest(0.0);
        let mut worst: f64 = 0.0;
        for k in 0..(1.2 / DT) as usize {
            let t = k as f64 * DT;
            let out = s.step(winch, &reference(t), tension(t), tension(t), DT);
            worst = worst.max(out.error_rad.abs());
        }
        (worst, s)
    };
    let (with_ff, s) = run(&w);
    let (without, _) = run(&Winch {
        feedforward_tension: false,
        feedforward_friction: false,
        feedforward_inertia: false,
        ..w
    });
    // Cable-length error with feed-forward below 1 µm; without, above 0.5 mm.
    assert!(
        w.paid_out_m(with_ff) < 1e-6,
        "with feed-forward: {with_ff} rad"
    );
    assert!(w.paid_out_m(without) > 5e-4, "without: {without} rad");
    assert_relative_eq!(s.paid_out_m(&w), len, epsilon = 1e-6);
}

#[test]
fn stiction_holds_and_breaks_away() {
    let w = Winch::default();
    let tension = 200.0;
    let hold = -w.tension_torque_n_m(tension);
    // Net torque below f_c: the shaft stays at rest.
    let mut s = WinchState::at_rest(0.3);
    for _ in 0..1000 {
        s.advance(&w, hold + 0.9 * w.coulomb_friction_n_m, tension, DT);
    }
    assert_eq!(s.velocity_rad_s, 0.0);
    assert_eq!(s.angle_rad, 0.3);
    // Above f_c it accelerates at (net − f_c)/J (small dt: viscous negligible at first).
    let mut s = WinchState::at_rest(0.0);
    s.advance(&w, hold + 1.5 * w.coulomb_friction_n_m, tension, 1e-7);
    assert_relative_eq!(
        s.velocity_rad_s / 1e-7,
        0.5 * w.coulomb_friction_n_m / w.inertia_kg_m2,
        max_relative = 1e-6
    );
    assert_eq!(friction_torque(&w, 0.0), 0.0);
    assert_relative_eq!(
        friction_torque(&w, -2.0),
        -2.0 * 1e-3 - 0.05,
        epsilon = 1e-15
    );
}

#[test]
fn viscous_spin_down_is_exponential() {
    let w = Winch {
        coulomb_friction_n_m: 0.0,
        viscous_friction_n_m_s_per_rad: 2e-3,
        ..Winch::default()
    };
    let mut s = WinchState {
        velocity_rad_s: 50.0,
        ..WinchState::default()
    };
    let dt = 1e-5;
    for _ in 0..100_000 {
        s.advance(&w, 0.0, 0.0, dt);
    }
    // θ̇ = θ̇₀ e^{−b t/J}, θ = θ̇₀ J/b (1 − e^{−b t/J}), t = 1 s.
    let k = w.viscous_friction_n_m_s_per_rad / w.inertia_kg_m2;
    assert_relative_eq!(s.velocity_rad_s, 50.0 * (-k).exp(), max_relative = 1e-4);
    assert_relative_eq!(
        s.angle_rad,
        50.0 / k * (1.0 - (-k).exp()),
        max_relative = 1e-4
    );
}

#[test]
fn torque_limit_clips_and_freezes_the_integral() {
    let w = Winch {
        torque_limit_n_m: Some(1.0),
        ki_n_m_per_rad_s: 10.0,
        ..Winch::default()
    };
    let mut s = WinchState::at_rest(0.0);
    let far = WinchReference {
        angle_rad: 100.0,
        ..WinchReference::default()
    };
    let out = s.step(&w, &far, 0.0, 0.0, DT);
    assert!(out.saturated);
    assert_eq!(out.torque_n_m, 1.0);
    assert_eq!(s.error_integral_rad_s, 0.0);
    let near = WinchReference {
        angle_rad: s.angle_rad + 1e-3,
        ..WinchReference::default()
    };
    let out = s.step(&w, &near, 0.0, 0.0, DT);
    assert!(!out.saturated);
    assert!(s.error_integral_rad_s > 0.0);
}

#[test]
fn reference_from_cable_scales_by_gear_over_radius() {
    let w = Winch::default();
    let r = WinchReference::from_cable(&w, 0.01, 0.02, 0.03);
    assert_relative_eq!(r.angle_rad, 2.0, epsilon = 1e-12);
    assert_relative_eq!(r.velocity_rad_s, 4.0, epsilon = 1e-12);
    assert_relative_eq!(r.acceleration_rad_s2, 6.0, epsilon = 1e-12);
}

#[test]
fn winches_track_the_inverse_dynamics_references_of_a_circle() {
    use cdpr::model::builtin;
    use cdpr::trajectory::{
        plan, InverseDynamics, InverseDynamicsSettings, Path, Sampling, TrajectorySettings,
    };
    use nalgebra::Vector3;
    let robot = builtin("tho8").unwrap();
    let path = Path::Circle {
        center_m: Vector3::new(0.0, 0.0, 1.0),
        radius_m: 0.8,
        tilt_x_deg: 0.0,
        orientation_rad: Vector3::zeros(),
    };
    let period = 1e-3;
    let traj = plan(
        &path,
        &TrajectorySettings {
            sampling: Sampling::Period(period),
            ..TrajectorySettings::default()
        },
    )
    .unwrap();
    let report = InverseDynamics::new(&robot, InverseDynamicsSettings::default())
        .unwrap()
        .solve(&robot, &traj);
    assert_eq!(report.failed_nodes, 0);
    let w = robot.winch();
    let mut winches = [WinchState::at_rest(0.0); 8];
    let mut worst: f64 = 0.0;
    let mut travel: f64 = 0.0;
    for node in &report.nodes {
        for (i, s) in winches.iter_mut().enumerate() {
            let r = node.winch_reference(i);
            // The plant sees the planned tension (ideal cable); e is measured before the step.
            let out = s.step(w, &r, node.tensions_n[i], node.tensions_n[i], period);
            worst = worst.max(w.paid_out_m(out.error_rad.abs()));
            travel = travel.max(w.paid_out_m(r.angle_rad.abs()));
        }
    }
    // Cable-length tracking error at 1 kHz with feed-forward: below 20 µm (measured 6 µm) over ~1 m of
    // cable travel (the residual is the one-period lag of the zero-order hold).
    assert!(travel > 0.3, "travel {travel} m");
    assert!(worst < 2e-5, "worst cable-length error {worst} m");
}
