//! Every validation rule of SPEC §2 has a test that checks its message names the field.

use cdpr::model::{builtin, builtin_names, load_robot};
use cdpr::{ModelError, Robot};

const BASE: &str = r#"
name = "t"
motion = "3T"
[platform]
mass_kg = 2.0
com_m = [0.0, 0.0, 0.0]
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

fn load(text: &str) -> Result<Robot, ModelError> {
    Robot::from_toml(text, "test.toml")
}

fn err_of(text: &str) -> String {
    match load(text) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn assert_err(text: &str, needles: &[&str]) {
    let msg = err_of(text);
    assert!(
        msg.starts_with("test.toml"),
        "message must name the file: {msg}"
    );
    for n in needles {
        assert!(msg.contains(n), "message `{msg}` should contain `{n}`");
    }
}

#[test]
fn base_model_is_valid() {
    let r = load(BASE).unwrap();
    assert_eq!(r.cable_count(), 3);
    assert_eq!(r.dof(), 3);
    let p = r.cables()[0].props;
    assert!((p.linear_density_kg_per_m - 4000.0 * 0.002 * 0.002).abs() < 1e-15);
    assert_eq!(p.youngs_modulus_pa, Some(100e9));
}

#[test]
fn unknown_key_rejected() {
    assert_err(
        &BASE.replace("mass_kg = 2.0", "mass_kg = 2.0\ncolour = 3"),
        &["colour"],
    );
    assert_err(&format!("extra = 1\n{BASE}"), &["extra"]);
    assert_err(
        &BASE.replace(
            "attachment_m = [0.0, 0.0, 0.0]\n[[cables]]\nanchor_m = [1.0",
            "attachment_m = [0.0, 0.0, 0.0]\nlenght = 2\n[[cables]]\nanchor_m = [1.0",
        ),
        &["lenght"],
    );
}

#[test]
fn missing_key_rejected() {
    assert_err(&BASE.replace("mass_kg = 2.0\n", ""), &["mass_kg"]);
    assert_err(&BASE.replace("motion = \"3T\"\n", ""), &["motion"]);
    assert_err(
        &BASE.replace("tension_min_n = 1.0\n", ""),
        &["tension_min_n", "missing"],
    );
    assert_err(
        &BASE.replace("diameter_m = 0.002\n", ""),
        &["diameter_m", "missing"],
    );
    assert_err(
        &BASE.replace("material = \"steel\"\n", ""),
        &["linear_density_kg_per_m", "missing"],
    );
}

#[test]
fn wrong_motion_pattern() {
    assert_err(&BASE.replace("\"3T\"", "\"4T\""), &["motion", "4T"]);
}

#[test]
fn fewer_cables_than_dof() {
    assert_err(
        &BASE.replace("\"3T\"", "\"3R3T\""),
        &["cables", "at least 6"],
    );
}

#[test]
fn non_finite_numbers() {
    assert_err(
        &BASE.replace("mass_kg = 2.0", "mass_kg = nan"),
        &["platform.mass_kg", "finite"],
    );
    assert_err(
        &BASE.replace(
            "anchor_m = [-1.0, -1.0, 2.0]",
            "anchor_m = [-1.0, inf, 2.0]",
        ),
        &["cables[0].anchor_m", "finite"],
    );
    assert_err(
        &BASE.replace("tension_max_n = 100.0", "tension_max_n = inf"),
        &["tension_max_n", "finite"],
    );
}

#[test]
fn negative_min_tension() {
    assert_err(
        &BASE.replace("tension_min_n = 1.0", "tension_min_n = -1.0"),
        &["tension_min_n", "≥ 0"],
    );
}

#[test]
fn min_above_max_tension() {
    assert_err(
        &BASE.replace("tension_min_n = 1.0", "tension_min_n = 200.0"),
        &["tension_max_n", "exceeds"],
    );
}

#[test]
fn non_positive_mass_diameter_density() {
    assert_err(
        &BASE.replace("mass_kg = 2.0", "mass_kg = 0.0"),
        &["platform.mass_kg", "positive"],
    );
    assert_err(
        &BASE.replace("diameter_m = 0.002", "diameter_m = -0.002"),
        &["diameter_m", "positive"],
    );
    assert_err(
        &BASE.replace("material = \"steel\"", "linear_density_kg_per_m = 0.0"),
        &["linear_density_kg_per_m", "positive"],
    );
    assert_err(
        &BASE.replace(
            "material = \"steel\"",
            "linear_density_kg_per_m = 0.1\nyoungs_modulus_pa = -5.0",
        ),
        &["youngs_modulus_pa", "positive"],
    );
}

#[test]
fn inertia_not_positive_definite() {
    assert_err(
        &BASE.replace(
            "[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]",
            "[1.0, 1.0, 1.0, 2.0, 0.0, 0.0]",
        ),
        &["platform.inertia_kg_m2", "positive definite"],
    );
    assert_err(
        &BASE.replace(
            "[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]",
            "[1.0, -1.0, 1.0, 0.0, 0.0, 0.0]",
        ),
        &["platform.inertia_kg_m2"],
    );
}

#[test]
fn coincident_anchor_and_attachment() {
    assert_err(
        &BASE.replace("anchor_m = [-1.0, -1.0, 2.0]", "anchor_m = [0.0, 0.0, 0.0]"),
        &["cables[0].attachment_m", "coincides"],
    );
}

#[test]
fn unknown_material() {
    assert_err(
        &BASE.replace("\"steel\"", "\"kevlar\""),
        &["material", "kevlar"],
    );
}

#[test]
fn syntax_error_names_file() {
    assert_err("name = \"x\nmotion", &[]);
}

#[test]
fn per_cable_overrides() {
    let text = BASE.replacen(
        "attachment_m = [0.0, 0.0, 0.0]",
        "attachment_m = [0.0, 0.0, 0.0]\nmaterial = \"dyneema\"\ndiameter_m = 0.004\ntension_max_n = 50.0",
        1,
    );
    let r = load(&text).unwrap();
    let p0 = r.cables()[0].props;
    let p1 = r.cables()[1].props;
    assert!((p0.linear_density_kg_per_m - 640.0 * 0.004f64.powi(2)).abs() < 1e-15);
    assert_eq!(p0.youngs_modulus_pa, Some(30e9));
    assert_eq!(p0.tension_max_n, 50.0);
    assert_eq!(p0.tension_min_n, 1.0);
    assert_eq!(p1.youngs_modulus_pa, Some(100e9));
    assert_eq!(p1.diameter_m, 0.002);
}

#[test]
fn density_without_modulus_is_inextensible() {
    let r = load(&BASE.replace("material = \"steel\"", "linear_density_kg_per_m = 0.05")).unwrap();
    assert_eq!(r.cables()[0].props.youngs_modulus_pa, None);
    assert_eq!(r.cables()[0].props.axial_stiffness_n(), None);
}

#[test]
fn unknown_robot_name() {
    let e = load_robot("no-such-robot").unwrap_err().to_string();
    assert!(e.contains("no-such-robot") && e.contains("tho8"), "{e}");
}

#[test]
fn builtins_round_trip_through_toml() {
    for name in builtin_names() {
        let r = builtin(name).unwrap();
        let text = r.to_toml();
        let back = Robot::from_toml(&text, "roundtrip").unwrap();
        assert_eq!(r, back, "{name} does not round-trip");
    }
}

#[test]
fn base_round_trips() {
    let r = load(BASE).unwrap();
    assert_eq!(Robot::from_toml(&r.to_toml(), "x").unwrap(), r);
}
