//! End-to-end tests of the `cdpr` binary: outputs, exit codes, per-row errors.

#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, stderr, stdout, temp_file};

#[test]
fn robots_lists_builtins() {
    let o = cdpr(&["robots"]);
    assert!(o.status.success());
    for n in ["tho8", "large16", "planar4", "camera4"] {
        assert!(stdout(&o).contains(n));
    }
}

#[test]
fn show_round_trips_through_a_file() {
    for n in ["tho8", "large16", "planar4", "camera4"] {
        let o = cdpr(&["show", n]);
        assert!(o.status.success());
        let p = temp_file(&format!("{n}.toml"), stdout(&o));
        let again = cdpr(&["show", p.to_str().unwrap()]);
        assert_eq!(stdout(&o), stdout(&again));
    }
}

#[test]
fn ik_json_has_spec_keys() {
    let o = cdpr(&[
        "ik",
        "tho8",
        "--pose",
        "0,0,1,0,0,0",
        "--format",
        "json",
        "--tension",
        "dsa",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for k in [
        "pose",
        "status",
        "tension_method",
        "cable_model",
        "equilibrium_residual",
        "cables",
    ] {
        assert!(v.get(k).is_some(), "missing key {k}");
    }
    assert_eq!(v["status"], "ok");
    assert_eq!(v["tension_method"], "dsa");
    let cables = v["cables"].as_array().unwrap();
    assert_eq!(cables.len(), 8);
    for k in [
        "index",
        "chord_m",
        "length_m",
        "arc_length_m",
        "sag_correction_m",
        "elongation_m",
        "max_deflection_m",
        "tension_n",
        "tension_anchor_n",
    ] {
        assert!(cables[0].get(k).is_some(), "missing cable key {k}");
    }
    assert_eq!(cables[0]["sag_correction_m"], 0.0);
}

#[test]
fn negative_values_accepted_both_ways() {
    let a = cdpr(&["ik", "tho8", "--pose=-0.5,0,1,0,0,0", "--format", "jsonl"]);
    let b = cdpr(&[
        "ik",
        "tho8",
        "--pose",
        "-0.5,0,1,0,0,0",
        "--format",
        "jsonl",
    ]);
    assert!(a.status.success() && b.status.success(), "{}", stderr(&b));
    assert_eq!(stdout(&a), stdout(&b));
    let w = cdpr(&[
        "ik",
        "tho8",
        "--pose",
        "0,0,1,0,0,0",
        "--wrench",
        "-10,0,0,0,0,-1",
    ]);
    assert!(w.status.success(), "{}", stderr(&w));
}

#[test]
fn batch_keeps_order_and_reports_bad_rows() {
    let csv = "x,y,z,rx,ry,rz\n0,0,1,0,0,0\n0.1,0,abc,0,0,0\n0.2,0,1,0,0,0\n0.3,0,1\n0,0,1,0,0,nan\n0,0,1,0,0,0.01\n";
    let p = temp_file("poses.csv", csv);
    let o = cdpr(&["ik", "tho8", "--poses", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 6);
    let statuses: Vec<&str> = lines
        .iter()
        .map(|v| v["status"].as_str().unwrap())
        .collect();
    assert_eq!(statuses, ["ok", "error", "ok", "error", "error", "ok"]);
    assert!(
        lines[1]["message"].as_str().unwrap().contains("line 3"),
        "{}",
        lines[1]
    );
    assert!(lines[1]["message"].as_str().unwrap().contains("`z`"));
    assert!(lines[4]["message"].as_str().unwrap().contains("not finite"));
    assert_eq!(lines[2]["pose"][0], 0.2);
}

#[test]
fn batch_csv_and_json_array() {
    let p = temp_file(
        "two.csv",
        "x,y,z,rx,ry,rz\n0,0,1,0,0,0\n0.1,0.1,1.2,0,0,0\n",
    );
    let o = cdpr(&[
        "ik",
        "tho8",
        "--poses",
        p.to_str().unwrap(),
        "--format",
        "csv",
    ]);
    assert!(o.status.success());
    assert_eq!(stdout(&o).lines().count(), 1 + 2 * 8);
    assert!(stdout(&o).starts_with("row,x,y,z,rx,ry,rz,status,cable,chord_m,length_m"));
    let o = cdpr(&[
        "tension",
        "tho8",
        "--poses",
        p.to_str().unwrap(),
        "--format",
        "json",
        "--tension",
        "icf",
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 2);
}

#[test]
fn bad_inputs_exit_2_with_message() {
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["ik", "nosuchrobot", "--pose", "0,0,1,0,0,0"],
            "nosuchrobot",
        ),
        (vec!["ik", "tho8", "--pose", "0,0,1"], "--pose"),
        (vec!["ik", "tho8", "--pose", "0,0,x,0,0,0"], "--pose"),
        (
            vec!["ik", "tho8", "--pose", "0,0,1,0,0,0", "--tension", "lp"],
            "lp",
        ),
        (
            vec![
                "ik",
                "tho8",
                "--pose",
                "0,0,1,0,0,0",
                "--tension-ref",
                "1,2",
            ],
            "--tension-ref",
        ),
        (
            vec!["ik", "tho8", "--pose", "0,0,1,0,0,0", "--payload-kg", "-3"],
            "--payload-kg",
        ),
        (
            vec!["ik", "tho8", "--pose", "0,0,1,0,0,0", "--cable", "rubber"],
            "rubber",
        ),
        (
            vec![
                "fk",
                "tho8",
                "--lengths",
                "4,4,4,4,4,4,4,4",
                "--spread-starts",
                "100000",
            ],
            "--spread-starts: at most 10000",
        ),
        (
            vec!["ik", "tho8", "--poses", "/nonexistent/poses.csv"],
            "/nonexistent/poses.csv",
        ),
        (vec!["fk", "tho8", "--lengths", "1,2,3"], "--lengths"),
        (vec!["show", "nosuchrobot"], "nosuchrobot"),
    ];
    for (args, needle) in cases {
        let o = cdpr(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

#[test]
fn bad_header_exits_2() {
    let p = temp_file("badheader.csv", "a,b,c\n1,2,3\n");
    let o = cdpr(&["ik", "tho8", "--poses", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("column `x`"), "{}", stderr(&o));
}

#[test]
fn bad_robot_file_exits_2_naming_field() {
    let text = stdout(&cdpr(&["show", "tho8"])).replace("mass_kg = 80.0", "mass_kg = -80.0");
    let p = temp_file("bad.toml", &text);
    let o = cdpr(&["ik", p.to_str().unwrap(), "--pose", "0,0,1,0,0,0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("platform.mass_kg"), "{}", stderr(&o));
}

#[test]
fn pose_outside_motion_pattern_is_row_error() {
    let o = cdpr(&[
        "ik",
        "planar4",
        "--pose",
        "0,0.3,1,0,0,0",
        "--format",
        "jsonl",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(v["status"], "error");
    assert!(v["message"].as_str().unwrap().contains("`y`"));
}

#[test]
fn fk_json_inverts_ik() {
    let o = cdpr(&[
        "ik",
        "tho8",
        "--pose",
        "0.2,-0.1,1.1,0.01,0,0.02",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let lengths: Vec<String> = v["cables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["length_m"].to_string())
        .collect();
    let o = cdpr(&[
        "fk",
        "tho8",
        "--lengths",
        &lengths.join(","),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let f: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(f["status"], "converged");
    assert!(f["residual"].as_f64().unwrap() < 1e-9);
    let pose: Vec<f64> = f["pose"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for (a, b) in pose.iter().zip([0.2, -0.1, 1.1, 0.01, 0.0, 0.02]) {
        assert!((a - b).abs() < 1e-9, "{pose:?}");
    }
}

#[test]
fn infeasible_pose_is_a_status() {
    // Far outside the frame: cannot be held with positive tensions.
    let o = cdpr(&[
        "ik",
        "tho8",
        "--pose",
        "10,0,1,0,0,0",
        "--format",
        "jsonl",
        "--tension",
        "dsa",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(v["status"], "infeasible");
}

#[test]
fn every_subcommand_has_help() {
    for sub in ["robots", "show", "ik", "fk", "tension"] {
        let o = cdpr(&[sub, "--help"]);
        assert!(o.status.success(), "{sub} --help: {}", stderr(&o));
    }
}
