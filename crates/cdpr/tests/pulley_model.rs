//! `pulley = { radius_m, axis }` in robot files (SPEC §7.3): per cable or as a `[cable]`
//! default, validation naming the cable, and the round trip through `to_toml`.

use cdpr::{ModelError, Robot};
use nalgebra::Vector3;

const BASE: &str = r#"
name = "p"
motion = "3T"
[platform]
mass_kg = 2.0
inertia_kg_m2 = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
[cable]
diameter_m = 0.002
material = "steel"
tension_min_n = 1.0
tension_max_n = 100.0
DEFAULT
[[cables]]
anchor_m = [-1.0, -1.0, 2.0]
attachment_m = [0.0, 0.0, 0.0]
ONE
[[cables]]
anchor_m = [1.0, -1.0, 2.0]
attachment_m = [0.0, 0.0, 0.0]
[[cables]]
anchor_m = [0.0, 1.0, 2.0]
attachment_m = [0.0, 0.0, 0.0]
"#;

fn robot(default: &str, one: &str) -> Result<Robot, ModelError> {
    let text = BASE.replace("DEFAULT", default).replace("ONE", one);
    Robot::from_toml(&text, "p.toml")
}

fn err(default: &str, one: &str) -> String {
    robot(default, one)
        .expect_err("must be rejected")
        .to_string()
}

#[test]
fn per_cable_and_default_pulleys() {
    let r = robot("", "pulley = { radius_m = 0.05, axis = [0.0, 0.0, -2.0] }").unwrap();
    assert!(r.has_pulleys());
    let p = r.cables()[0].pulley.unwrap();
    assert_eq!(p.radius_m, 0.05);
    assert_eq!(p.axis, Vector3::new(0.0, 0.0, -1.0));
    assert!(r.cables()[1].pulley.is_none() && r.cables()[2].pulley.is_none());

    // A default for every cable; a cable's own pulley replaces it whole.
    let r = robot(
        "pulley = { radius_m = 0.04, axis = [0.0, 0.0, -1.0] }",
        "pulley = { radius_m = 0.08, axis = [1.0, 0.0, 0.0] }",
    )
    .unwrap();
    assert_eq!(r.cables()[0].pulley.unwrap().radius_m, 0.08);
    assert_eq!(r.cables()[0].pulley.unwrap().axis, Vector3::x());
    for c in &r.cables()[1..] {
        assert_eq!(c.pulley.unwrap().radius_m, 0.04);
    }
    let plain = robot("", "").unwrap();
    assert!(!plain.has_pulleys());
}

#[test]
fn round_trips_through_toml() {
    for (d, o) in [
        ("", "pulley = { radius_m = 0.05, axis = [0.3, 0.0, -1.0] }"),
        (
            "pulley = { radius_m = 0.04, axis = [0.0, 0.0, -1.0] }",
            "pulley = { radius_m = 0.08, axis = [1.0, 0.0, 0.0] }",
        ),
    ] {
        let r = robot(d, o).unwrap();
        let text = r.to_toml();
        assert!(text.contains("radius_m"), "{text}");
        let back = Robot::from_toml(&text, "back.toml").unwrap();
        assert_eq!(back, r);
    }
}

#[test]
fn bad_pulleys_name_the_cable_and_field() {
    let cases = [
        (
            "pulley = { radius_m = 0.0, axis = [0.0, 0.0, -1.0] }",
            "cables[0].pulley.radius_m",
            "positive",
        ),
        (
            "pulley = { radius_m = -0.1, axis = [0.0, 0.0, -1.0] }",
            "cables[0].pulley.radius_m",
            "positive",
        ),
        (
            "pulley = { radius_m = nan, axis = [0.0, 0.0, -1.0] }",
            "cables[0].pulley.radius_m",
            "finite",
        ),
        (
            "pulley = { radius_m = 0.1, axis = [0.0, 0.0, 0.0] }",
            "cables[0].pulley.axis",
            "non-zero",
        ),
        (
            "pulley = { radius_m = 0.1, axis = [0.0, inf, 0.0] }",
            "cables[0].pulley.axis",
            "finite",
        ),
        // The platform point (home pose: the attachment) inside the pulley.
        (
            "pulley = { radius_m = 2.0, axis = [1.0, 1.0, 0.0] }",
            "cables[0].pulley",
            "inside the pulley",
        ),
        ("pulley = { radius_m = 0.1 }", "p.toml", "axis"),
        (
            "pulley = { radius_m = 0.1, axis = [0.0, 0.0, 1.0], width_m = 0.01 }",
            "p.toml",
            "width_m",
        ),
    ];
    for (one, field, reason) in cases {
        let msg = err("", one);
        assert!(msg.starts_with("p.toml"), "{msg}");
        assert!(
            msg.contains(field) && msg.contains(reason),
            "`{one}` → {msg}"
        );
    }
    // A bad default names the first cable that uses it.
    let msg = err("pulley = { radius_m = -1.0, axis = [0.0, 0.0, 1.0] }", "");
    assert!(msg.contains("cables[0].pulley.radius_m"), "{msg}");
}
