//! The optional `[winch]` table: defaults, round trip, and one test per validation message.

use cdpr::model::{builtin, builtin_names, Winch};
use cdpr::Robot;

const BASE: &str = r#"
name = "t"
motion = "3T"
[platform]
mass_kg = 2.0
inertia_kg_m2 = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
[cable]
diameter_m = 0.002
material = "steel"
tension_min_n = 1.0
tension_max_n = 100.0
[[cables]]
anchor_m = [-1.0, -1.0, 2.0]
attachment_m = [0.0, 0.0, 0.0]
[[cables]]
anchor_m = [1.0, -1.0, 2.0]
attachment_m = [0.0, 0.0, 0.0]
[[cables]]
anchor_m = [0.0, 1.0, 2.0]
attachment_m = [0.0, 0.0, 0.0]
"#;

fn with_winch(table: &str) -> String {
    format!("{BASE}\n[winch]\n{table}\n")
}

fn err_of(text: &str) -> String {
    match Robot::from_toml(text, "w.toml") {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn assert_err(table: &str, needles: &[&str]) {
    let msg = err_of(&with_winch(table));
    assert!(
        msg.starts_with("w.toml"),
        "message must name the file: {msg}"
    );
    for n in needles {
        assert!(msg.contains(n), "message `{msg}` should contain `{n}`");
    }
}

#[test]
fn absent_table_gives_documented_defaults() {
    let r = Robot::from_toml(BASE, "w.toml").unwrap();
    let w = r.winch();
    assert_eq!(w, &Winch::default());
    assert_eq!(w.drum_radius_m, 0.05);
    assert_eq!(w.gear_ratio, 10.0);
    assert_eq!(w.inertia_kg_m2, 1e-3);
    assert_eq!(w.viscous_friction_n_m_s_per_rad, 1e-3);
    assert_eq!(w.coulomb_friction_n_m, 0.05);
    assert_eq!(w.kp_n_m_per_rad, 15.8);
    assert_eq!(w.ki_n_m_per_rad_s, 0.0);
    assert_eq!(w.kd_n_m_s_per_rad, 0.25);
    assert_eq!(w.torque_limit_n_m, None);
    assert!(w.feedforward_tension && w.feedforward_friction && w.feedforward_inertia);
    // No table written back when absent.
    assert!(!r.to_toml().contains("[winch]"));
}

#[test]
fn builtins_use_defaults() {
    for name in builtin_names() {
        assert_eq!(builtin(name).unwrap().winch(), &Winch::default(), "{name}");
    }
}

#[test]
fn empty_table_gives_defaults() {
    let r = Robot::from_toml(&with_winch(""), "w.toml").unwrap();
    assert_eq!(r.winch(), &Winch::default());
}

#[test]
fn given_values_are_used_and_round_trip() {
    let text = with_winch(
        "drum_radius_m = 0.04\ngear_ratio = 5.0\ninertia_kg_m2 = 2e-3\n\
         viscous_friction_n_m_s_per_rad = 0.0\ncoulomb_friction_n_m = 0.0\n\
         kp_n_m_per_rad = 30.0\nki_n_m_per_rad_s = 1.0\nkd_n_m_s_per_rad = 0.5\n\
         torque_limit_n_m = 8.0\nfeedforward_friction = false",
    );
    let r = Robot::from_toml(&text, "w.toml").unwrap();
    let w = r.winch();
    assert_eq!(w.drum_radius_m, 0.04);
    assert_eq!(w.gear_ratio, 5.0);
    assert_eq!(w.inertia_kg_m2, 2e-3);
    assert_eq!(w.viscous_friction_n_m_s_per_rad, 0.0);
    assert_eq!(w.coulomb_friction_n_m, 0.0);
    assert_eq!(w.kp_n_m_per_rad, 30.0);
    assert_eq!(w.ki_n_m_per_rad_s, 1.0);
    assert_eq!(w.kd_n_m_s_per_rad, 0.5);
    assert_eq!(w.torque_limit_n_m, Some(8.0));
    assert!(!w.feedforward_friction && w.feedforward_tension);
    let back = Robot::from_toml(&r.to_toml(), "back.toml").unwrap();
    assert_eq!(back, r);
}

#[test]
fn conversions_are_consistent() {
    let w = Winch::default();
    // 0.05 m paid out on a 0.05 m drum = 1 rad at the drum = 10 rad at the motor.
    assert!((w.motor_angle_rad(0.05) - 10.0).abs() < 1e-12);
    assert!((w.paid_out_m(10.0) - 0.05).abs() < 1e-15);
    assert!((w.tension_torque_n_m(100.0) - 0.5).abs() < 1e-12);
}

#[test]
fn unknown_key_is_rejected() {
    assert_err("drum_diameter_m = 0.1", &["drum_diameter_m"]);
}

#[test]
fn non_positive_radius() {
    assert_err("drum_radius_m = 0.0", &["winch.drum_radius_m", "positive"]);
    assert_err("drum_radius_m = -0.1", &["winch.drum_radius_m", "positive"]);
}

#[test]
fn non_positive_gear_ratio() {
    assert_err("gear_ratio = 0.0", &["winch.gear_ratio", "positive"]);
}

#[test]
fn non_positive_inertia() {
    assert_err(
        "inertia_kg_m2 = -1e-3",
        &["winch.inertia_kg_m2", "positive"],
    );
}

#[test]
fn negative_viscous_friction() {
    assert_err(
        "viscous_friction_n_m_s_per_rad = -0.1",
        &["winch.viscous_friction_n_m_s_per_rad", "≥ 0"],
    );
}

#[test]
fn negative_coulomb_friction() {
    assert_err(
        "coulomb_friction_n_m = -0.1",
        &["winch.coulomb_friction_n_m", "≥ 0"],
    );
}

#[test]
fn negative_gains() {
    assert_err("kp_n_m_per_rad = -1.0", &["winch.kp_n_m_per_rad", "≥ 0"]);
    assert_err(
        "ki_n_m_per_rad_s = -1.0",
        &["winch.ki_n_m_per_rad_s", "≥ 0"],
    );
    assert_err(
        "kd_n_m_s_per_rad = -1.0",
        &["winch.kd_n_m_s_per_rad", "≥ 0"],
    );
}

#[test]
fn non_positive_torque_limit() {
    assert_err(
        "torque_limit_n_m = 0.0",
        &["winch.torque_limit_n_m", "positive"],
    );
}

#[test]
fn non_finite_values() {
    assert_err("drum_radius_m = nan", &["winch.drum_radius_m"]);
    assert_err(
        "coulomb_friction_n_m = inf",
        &["winch.coulomb_friction_n_m"],
    );
}
