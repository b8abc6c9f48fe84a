//! CASPR import (SPEC §7.4, issue #15 item 4): the mapping of mass, centre of mass, inertia
//! (with its reference point), anchors, attachments (from the joint or the COM) and force
//! bounds; planar models by the stated axis change; malformed and multi-link files as
//! errors naming the file, line and element.

use std::path::PathBuf;

use cdpr::model::import::caspr::{self, CasprImport, CasprOptions, PlanarGravity, XmlFile};
use cdpr::model::import::ImportError;
use cdpr::{Motion, Robot, RobotSpec};

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn import_example(name: &str, options: &CasprOptions) -> CasprImport {
    let dir = repo("examples/robots/caspr");
    caspr::import_files(
        &dir.join(format!("{name}_bodies.xml")),
        &dir.join(format!("{name}_cables.xml")),
        options,
    )
    .unwrap()
}

fn import_text(
    bodies: &str,
    cables: &str,
    options: &CasprOptions,
) -> Result<CasprImport, ImportError> {
    caspr::import(
        XmlFile {
            file: "b.xml",
            text: bodies,
        },
        XmlFile {
            file: "c.xml",
            text: cables,
        },
        options,
    )
}

/// A one-link bodies file.
fn bodies(
    joint: &str,
    com: &str,
    inertia_ref: &str,
    inertia: [f64; 6],
    extra_link: bool,
) -> String {
    let link = |num: usize| {
        let mut s = format!(
            "<link_rigid num=\"{num}\" name=\"L{num}\"><joint type=\"{joint}\" q_initial=\"0 0 0 0 0 0\"/>\
             <physical><mass>10</mass><com_location>{com}</com_location><end_location>0 0 0</end_location>\
             <inertia ref=\"{inertia_ref}\">"
        );
        for (k, v) in ["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"]
            .iter()
            .zip(inertia)
        {
            s.push_str(&format!("<{k}>{v}</{k}>"));
        }
        s.push_str(&format!(
            "</inertia></physical><parent><num>{}</num><location>0 0 0</location></parent></link_rigid>\n",
            num - 1
        ));
        s
    };
    let mut s = String::from("<?xml version=\"1.0\"?>\n<bodies_system>\n<links>\n");
    s.push_str(&link(1));
    if extra_link {
        s.push_str(&link(2));
    }
    s.push_str("</links>\n</bodies_system>\n");
    s
}

/// A cables file with one set of `cables` given as (anchor, attachment) texts.
fn cables(reference: &str, cables: &[(&str, &str)], tag: &str, attachment: &str) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<cables default_cable_set=\"s\">\n<cable_set id=\"s\">\n",
    );
    for (i, (a, b)) in cables.iter().enumerate() {
        s.push_str(&format!(
            "<{tag} name=\"c{i}\" attachment_reference=\"{reference}\">\n<properties><force_min>{}</force_min><force_max>500</force_max><K>1000</K></properties>\n\
             <attachments><{attachment}><link>0</link><location>{a}</location></{attachment}>\
             <attachment><link>1</link><location>{b}</location></attachment></attachments></{tag}>\n",
            i as f64
        ));
    }
    s.push_str("</cable_set>\n</cables>\n");
    s
}

const CUBE: [(&str, &str); 8] = [
    ("-2 -2 3", "-0.2 -0.2 0.1"),
    ("2 -2 3", "0.2 -0.2 0.1"),
    ("2 2 3", "0.2 0.2 0.1"),
    ("-2 2 3", "-0.2 0.2 0.1"),
    ("-2 -2 0", "-0.2 -0.2 -0.1"),
    ("2 -2 0", "0.2 -0.2 -0.1"),
    ("2 2 0", "0.2 0.2 -0.1"),
    ("-2 2 0", "-0.2 0.2 -0.1"),
];

#[test]
fn cogiro_maps_every_number() {
    let imported = import_example("CoGiRo", &CasprOptions::default());
    let s = &imported.spec;
    assert_eq!(s.name, "CoGiRo");
    assert_eq!(s.motion, "3R3T");
    assert_eq!(s.gravity_m_s2, None);
    assert_eq!(s.platform.mass_kg, 91.058);
    assert_eq!(s.platform.com_m, [-0.034, -0.013, 0.264]);
    // Given about the COM: tensor entries as they are.
    assert_eq!(
        s.platform.inertia_kg_m2,
        [36.598, 35.982, 25.439, -0.453, 3.012, -1.539]
    );
    assert_eq!(s.cables.len(), 8);
    assert_eq!(s.cables[0].anchor_m, [-7.1775, -5.4361, 5.3911]);
    assert_eq!(s.cables[5].attachment_m, [0.4998, -0.3404, 0.9991]);
    assert_eq!(s.cable.tension_min_n, Some(100.0));
    assert_eq!(s.cable.tension_max_n, Some(5000.0));
    assert_eq!(s.cable.diameter_m, Some(0.004));
    assert_eq!(imported.cable_set, "original");
    // The TOML (notes as comments) loads back to the same robot.
    let text = imported.to_toml();
    assert!(text.starts_with("# imported from CASPR: "));
    assert_eq!(RobotSpec::from_toml(&text, "t.toml").unwrap(), *s);
    let robot = Robot::from_toml(&text, "t.toml").unwrap();
    assert_eq!(robot.motion(), Motion::Spatial6);
}

#[test]
fn ipanema_cable_sets_and_per_cable_bounds() {
    let original = import_example("IPAnema_1", &CasprOptions::default());
    assert_eq!(original.spec.cable.tension_min_n, Some(0.0));
    assert_eq!(original.spec.cable.tension_max_n, Some(720.0));
    let options = CasprOptions {
        cable_set: Some("IROS_CASPR_2016".into()),
        tension_min_n: Some(10.0),
        name: Some("ipa".into()),
        ..CasprOptions::default()
    };
    let iros = import_example("IPAnema_1", &options);
    let s = &iros.spec;
    assert_eq!(s.name, "ipa");
    assert_eq!(s.cables[0].anchor_m, [-2.0, 3.0, 5.0]);
    // Cable 6 has its own maximum: bounds become per cable.
    assert_eq!(s.cable.tension_max_n, None);
    assert_eq!(s.cables[5].tension_max_n, Some(200.0));
    assert_eq!(s.cables[0].tension_max_n, Some(720.0));
    // --tension-min-n raised CASPR's 0 N.
    assert_eq!(s.cable.tension_min_n, Some(10.0));
    assert!(iros.notes.iter().any(|n| n.contains("raised to 10 N")));
    let robot = Robot::from_spec(s.clone(), "ipa.toml").unwrap();
    assert!(robot.tension_max_n()[5] == 200.0 && robot.tension_min_n()[5] == 10.0);
}

#[test]
fn inertia_about_the_joint_and_attachments_from_the_com() {
    // I_G about the COM; CASPR's "joint" reference adds m (|r|² 1 − r rᵀ).
    let (m, r) = (10.0, [0.1, -0.05, 0.2]);
    let ig = [1.0, 1.2, 0.8, 0.05, -0.02, 0.03];
    let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    let io = [
        ig[0] + m * (r2 - r[0] * r[0]),
        ig[1] + m * (r2 - r[1] * r[1]),
        ig[2] + m * (r2 - r[2] * r[2]),
        ig[3] - m * r[0] * r[1],
        ig[4] - m * r[0] * r[2],
        ig[5] - m * r[1] * r[2],
    ];
    let com = "0.1 -0.05 0.2";
    let b = bodies("SPATIAL_EULER_XYZ", com, "joint", io, false);
    let c = cables("com", &CUBE, "cable_ideal", "attachment");
    let imp = import_text(&b, &c, &CasprOptions::default()).unwrap();
    for (got, want) in imp.spec.platform.inertia_kg_m2.iter().zip(ig) {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
    // Attachments given from the COM: ours are from the platform origin.
    assert_eq!(
        imp.spec.cables[0].attachment_m,
        [-0.1, -0.25, 0.30000000000000004]
    );
    // Per-cable minimum tensions 0, 1, …, 7 N: bounds per cable.
    assert_eq!(imp.spec.cables[3].tension_min_n, Some(3.0));
    assert_eq!(imp.spec.cable.tension_max_n, Some(500.0));
    // A linear spring's K is not mapped, and said so.
    let c = cables("joint", &CUBE, "cable_linear_spring", "attachment");
    let imp = import_text(&b, &c, &CasprOptions::default()).unwrap();
    assert!(imp.notes.iter().any(|n| n.contains("K not mapped")));
}

#[test]
fn planar_xy_model_by_the_stated_axis_change() {
    let dir = repo("crates/cdpr/tests/data/caspr");
    let (b, c) = (
        dir.join("KNTU_planar_bodies.xml"),
        dir.join("KNTU_planar_cables.xml"),
    );
    let imp = caspr::import_files(&b, &c, &CasprOptions::default()).unwrap();
    let s = &imp.spec;
    assert_eq!(s.motion, "1R2T");
    // (x, y, z) → (x, −z, y): the anchor (−1.12, −1.05, 0) is at x = −1.12, z = −1.05.
    assert_eq!(s.cables[0].anchor_m, [-1.12, 0.0, -1.05]);
    assert_eq!(s.cables[2].attachment_m, [0.15, 0.0, 0.0]);
    // CASPR's gravity −9.81 ẑ is normal to the plane: our +y after the axis change.
    assert_eq!(s.gravity_m_s2, Some([0.0, 9.81, 0.0]));
    // Izz about the plane's normal is our Iyy; the unused zeros were filled.
    assert_eq!(s.platform.inertia_kg_m2[1], 0.1);
    assert!(imp.notes.iter().any(|n| n.contains("inertia entries")));
    assert_eq!(s.cable.tension_min_n, Some(0.001));
    let robot = Robot::from_spec(s.clone(), "kntu.toml").unwrap();
    assert_eq!(robot.dof(), 3);
    // Standing in a vertical plane instead.
    let options = CasprOptions {
        planar_gravity: PlanarGravity::InPlane,
        ..CasprOptions::default()
    };
    let imp = caspr::import_files(&b, &c, &options).unwrap();
    assert_eq!(imp.spec.gravity_m_s2, None);
}

/// The error's text, which must name the file, the line and the element.
fn error_text(b: &str, c: &str) -> String {
    import_text(b, c, &CasprOptions::default())
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_files_are_errors_that_name_file_line_and_element() {
    let good_b = bodies(
        "SPATIAL_EULER_XYZ",
        "0 0 0",
        "com",
        [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
        false,
    );
    let good_c = cables("joint", &CUBE, "cable_ideal", "attachment");
    assert!(import_text(&good_b, &good_c, &CasprOptions::default()).is_ok());
    // Malformed XML: line and column.
    let e = error_text("<bodies_system><links>\n<link_rigid></links>", &good_c);
    assert!(
        e.starts_with("b.xml:2:") && e.contains("malformed XML"),
        "{e}"
    );
    // Several links.
    let multi = bodies(
        "SPATIAL_EULER_XYZ",
        "0 0 0",
        "com",
        [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
        true,
    );
    let e = error_text(&multi, &good_c);
    assert!(
        e.starts_with("b.xml:5: <link_rigid>: not supported: 2 links"),
        "{e}"
    );
    // A joint type we have no motion pattern for.
    let e = error_text(&good_b.replace("SPATIAL_EULER_XYZ", "R_X"), &good_c);
    assert!(
        e.contains("b.xml:4: <joint>: not supported: joint type `R_X`"),
        "{e}"
    );
    // A number that is not one.
    let e = error_text(
        &good_b.replace("<mass>10</mass>", "<mass>ten</mass>"),
        &good_c,
    );
    assert!(
        e.contains("b.xml:4: <mass>: expected 1 finite number(s), got `ten`"),
        "{e}"
    );
    // A missing element names its parent.
    let e = error_text(&good_b, &good_c.replacen("<force_min>0</force_min>", "", 1));
    assert!(
        e.contains("c.xml:5: <force_min>: missing (inside <properties>)"),
        "{e}"
    );
    // Cable types, pulleys and routing we do not map.
    let e = error_text(
        &good_b,
        &cables("joint", &CUBE, "cable_passive_linear_spring", "attachment"),
    );
    assert!(
        e.contains("<cable_passive_linear_spring>: not supported: cable type"),
        "{e}"
    );
    let e = error_text(
        &good_b,
        &cables("joint", &CUBE, "cable_ideal", "attachment_base_pulley"),
    );
    assert!(
        e.contains("<attachment_base_pulley>: not supported: only point attachments"),
        "{e}"
    );
    let three = good_c.replacen(
        "</attachments>",
        "<attachment><link>1</link><location>0 0 0</location></attachment></attachments>",
        1,
    );
    let e = error_text(&good_b, &three);
    assert!(
        e.contains("3 attachments") && e.contains("multi-segment"),
        "{e}"
    );
    // Attachment references and cable sets.
    let e = error_text(&good_b, &good_c.replace("\"joint\"", "\"tip\""));
    assert!(
        e.contains("<cable_ideal@attachment_reference>: expected `joint` or `com`"),
        "{e}"
    );
    let options = CasprOptions {
        cable_set: Some("other".into()),
        ..CasprOptions::default()
    };
    let e = import_text(&good_b, &good_c, &options)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no cable set `other` (the file has: s)"), "{e}");
    // Wrong files swapped.
    let e = error_text(&good_c, &good_b);
    assert!(
        e.contains("b.xml:2: <cables>: the root element of a CASPR bodies file"),
        "{e}"
    );
    // A valid-looking file that is not a valid robot (an anchor on its attachment).
    let same = [("0.2 0.2 0.1", "0.2 0.2 0.1"); 8];
    let e = import_text(
        &good_b,
        &cables("joint", &same, "cable_ideal", "attachment"),
        &CasprOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, ImportError::Invalid(_)), "{e}");
    // Files that do not exist.
    let e = caspr::import_files(
        &repo("nope_bodies.xml"),
        &repo("nope_cables.xml"),
        &CasprOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, ImportError::Io { .. }), "{e}");
}
