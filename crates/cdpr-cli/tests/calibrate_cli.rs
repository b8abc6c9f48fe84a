//! `cdpr calibrate` end to end (SPEC §7.6), and `length_offset_m` through `show`, `ik`
//! and `fk`.

use std::process::Output;

use cdpr::calibration::synthetic::{
    lissajous_poses, measurements, perturbed_robot, Noise, Perturbation,
};
use cdpr::model::builtin;
use cdpr::Robot;

/// A measurements CSV of tho8 as built (anchors ±5 mm, offsets ±20 mm, EA ±10 %): `n`
/// rows, every third with a 20 kg payload.
#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, stderr, stdout, temp, temp_file};

fn measurements_csv(n: usize) -> String {
    let nominal = builtin("tho8").unwrap();
    let truth = Robot::from_spec(
        perturbed_robot(&nominal, &Perturbation::default(), 21),
        "truth",
    )
    .unwrap();
    let poses = lissajous_poses(n, 1.0, (1.1, 0.4), 0.05, 20.0);
    let noise = Noise {
        position_m: 1e-4,
        orientation_rad: 2e-4,
    };
    let meas = measurements(&truth, &poses, &noise, 22);
    assert_eq!(meas.len(), n);
    let mut text = String::from("l0,l1,l2,l3,l4,l5,l6,l7,x,y,z,rx,ry,rz,payload_kg\n");
    for m in &meas {
        let mut row: Vec<String> = m.lengths_m.iter().map(|v| format!("{v:?}")).collect();
        row.extend(m.pose.to_array().iter().map(|v| format!("{v:?}")));
        row.push(format!("{:?}", m.payload_kg));
        text.push_str(&row.join(","));
        text.push('\n');
    }
    text
}

#[test]
fn calibrate_writes_a_model_and_a_report() {
    let csv = temp_file("meas.csv", measurements_csv(40));
    let out = temp("calibrated.toml");
    let report = temp("report.json");
    let o = cdpr(&[
        "calibrate",
        "tho8",
        "--measurements",
        csv.to_str().unwrap(),
        "--params",
        "anchors,length-offsets,axial-stiffness",
        "--out",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--holdout-fraction",
        "0.25",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = stdout(&o);
    assert!(summary.starts_with("status converged"), "{summary}");
    assert!(summary.contains("held out: 10 measurements"), "{summary}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["status"], "converged");
    assert_eq!(json["parameter_count"], 40);
    let params = json["parameters"].as_array().unwrap();
    assert_eq!(params.len(), 40);
    for p in params {
        assert!(p["name"].is_string() && p["value"].is_f64() && p["std"].is_f64());
    }
    let rms = &json["rms_residual_m"];
    let (before, after) = (
        rms["before"].as_f64().unwrap(),
        rms["after"].as_f64().unwrap(),
    );
    assert!(before > 5e-3 && after < 3e-4, "rms {before} → {after}");
    let held = json["holdout"]["rms_position_m"]["after"].as_f64().unwrap();
    assert!(held < 4e-4, "held-out rms {held}");
    // The calibrated file is a robot file: `show` round-trips it, with the offsets in it.
    let shown = cdpr(&["show", out.to_str().unwrap()]);
    assert!(shown.status.success(), "{}", stderr(&shown));
    assert!(stdout(&shown).contains("length_offset_m = "));
    let again = temp_file("again.toml", stdout(&shown));
    assert_eq!(
        stdout(&cdpr(&["show", again.to_str().unwrap()])),
        stdout(&shown)
    );
}

#[test]
fn ik_and_fk_honour_the_length_offsets() {
    let text = stdout(&cdpr(&["show", "tho8"])).replacen(
        "[[cables]]\n",
        "[[cables]]\nlength_offset_m = 0.025\n",
        1,
    );
    let robot = temp_file("offset.toml", &text);
    let robot = robot.to_str().unwrap();
    let pose = "0.2,-0.1,1.2,0,0,0";
    let lengths = |r: &str| -> Vec<f64> {
        let o = cdpr(&[
            "ik",
            r,
            "--pose",
            pose,
            "--cable",
            "elastic-catenary",
            "--coupling",
            "coupled",
            "--format",
            "json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        v["cables"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["length_m"].as_f64().unwrap())
            .collect()
    };
    let (plain, offset) = (lengths("tho8"), lengths(robot));
    assert!(
        (plain[0] - offset[0] - 0.025).abs() < 1e-9,
        "{} vs {}",
        plain[0],
        offset[0]
    );
    for k in 1..8 {
        assert!((plain[k] - offset[k]).abs() < 1e-9);
    }
    let list: Vec<String> = offset.iter().map(|v| format!("{v:?}")).collect();
    let o = cdpr(&[
        "fk",
        robot,
        "--lengths",
        &list.join(","),
        "--cable",
        "elastic-catenary",
        "--guess",
        pose,
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let p: Vec<f64> = v["pose"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        (p[0] - 0.2).abs() < 1e-7 && (p[1] + 0.1).abs() < 1e-7 && (p[2] - 1.2).abs() < 1e-7,
        "{p:?}"
    );
}

fn calibrate_file(name: &str, text: &str, extra: &[&str]) -> Output {
    let csv = temp_file(name, text);
    let out = temp(&format!("{name}.toml"));
    let mut args = vec![
        "calibrate",
        "tho8",
        "--measurements",
        csv.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    cdpr(&args)
}

#[test]
fn malformed_measurements_exit_2_naming_the_row() {
    let good = measurements_csv(12);
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let mut fields: Vec<&str> = lines[4].split(',').collect();
    fields[9] = "abc";
    lines[4] = fields.join(",");
    let o = calibrate_file("bad_number.csv", &(lines.join("\n") + "\n"), &[]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("line 5") && e.contains("data row 4") && e.contains("`y`"),
        "{e}"
    );

    let missing = good.replacen("rz,", "rq,", 1);
    let o = calibrate_file("missing.csv", &missing, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no column `rz`"), "{}", stderr(&o));

    let o = calibrate_file("empty.csv", "l0,l1,l2,l3,l4,l5,l6,l7,x,y,z,rx,ry,rz\n", &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no measurements"), "{}", stderr(&o));

    let short: String = good
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k == 2 {
                l.rsplitn(3, ',').nth(2).unwrap().to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let o = calibrate_file("short.csv", &(short + "\n"), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("data row 2"), "{}", stderr(&o));
}

#[test]
fn degenerate_data_and_bad_flags_exit_2() {
    let good = measurements_csv(12);
    let three: String = good.lines().take(4).collect::<Vec<_>>().join("\n") + "\n";
    let o = calibrate_file("three.csv", &three, &[]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("3 distinct") && e.contains("at least 6 distinct poses"),
        "{e}"
    );

    let row = good.lines().nth(1).unwrap().to_string();
    let same = format!(
        "{}\n{}\n",
        good.lines().next().unwrap(),
        vec![row; 20].join("\n")
    );
    let o = calibrate_file("same.csv", &same, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("1 distinct"), "{}", stderr(&o));

    let o = calibrate_file("flags.csv", &good, &["--params", "anchors,pulleys"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("pulleys"), "{}", stderr(&o));
    let o = calibrate_file("flags2.csv", &good, &["--holdout-fraction", "1.5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--holdout-fraction"), "{}", stderr(&o));
    let o = calibrate_file("flags3.csv", &good, &["--cable", "rope"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn unidentifiable_parameters_are_reported() {
    let good = measurements_csv(30);
    let o = calibrate_file(
        "blind.csv",
        &good,
        &[
            "--cable",
            "straight",
            "--params",
            "length-offsets,linear-density",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.contains(
            "not identifiable (kept at the nominal model): cables[0].linear_density_kg_per_m \
             (the straight cable model does not use it)"
        ),
        "{s}"
    );
    assert!(s.contains("parameters 16  identified 8"), "{s}");
}
