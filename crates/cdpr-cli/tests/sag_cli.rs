//! `cdpr sag`, `cdpr ik --cable … --coupling …` and `cdpr fk --cable …` end to end.

use std::process::Output;

#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, json, json_lines, temp_file};

/// The numbers of a `sag` row after its inputs.
const KEYS: [&str; 10] = [
    "H_n",
    "V_n",
    "chord_m",
    "length_m",
    "arc_length_m",
    "sag_correction_m",
    "elongation_m",
    "max_deflection_m",
    "tension_n",
    "tension_anchor_n",
];

#[test]
fn sag_one_cable_has_every_key() {
    let v = json(&cdpr(&[
        "sag",
        "--horizontal-m",
        "4",
        "--vertical-m",
        "-2",
        "--tension-n",
        "150",
        "--robot",
        "tho8",
        "--format",
        "json",
    ]));
    assert_eq!(v["status"], "ok");
    for k in KEYS {
        assert!(v[k].is_number(), "{k}: {v}");
    }
    let h = v["H_n"].as_f64().unwrap();
    let vv = v["V_n"].as_f64().unwrap();
    assert!((h.hypot(vv) - 150.0).abs() < 1e-9);
    assert!(v["sag_correction_m"].as_f64().unwrap() > 0.0);
}

#[test]
fn sag_flags_agree_with_robot_cable() {
    let a = json(&cdpr(&[
        "sag",
        "--horizontal-m",
        "4",
        "--vertical-m",
        "-2",
        "--tension-n",
        "150",
        "--robot",
        "tho8",
        "--format",
        "json",
    ]));
    let b = json(&cdpr(&[
        "sag",
        "--horizontal-m",
        "4",
        "--vertical-m",
        "-2",
        "--tension-n",
        "150",
        "--diameter-m",
        "0.005",
        "--format",
        "json",
    ]));
    assert_eq!(a["length_m"], b["length_m"]);
}

#[test]
fn sag_csv_one_row_per_input_row() {
    let p = temp_file(
        "cables.csv",
        "horizontal_m,vertical_m,tension_n,diameter_m\n4,-2,150,0.005\n0,-3,100,0.004\n4,x,150,0.005\n5,-1,0.01,0.004\n",
    );
    let o = cdpr(&["sag", "--input", p.to_str().unwrap()]);
    assert!(o.status.success());
    let rows: Vec<serde_json::Value> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let st: Vec<&str> = rows.iter().map(|r| r["status"].as_str().unwrap()).collect();
    assert_eq!(st, ["ok", "ok", "error", "infeasible"]);
    assert_eq!(rows[1]["H_n"], 0.0, "vertical cable");
    let o = cdpr(&["sag", "--input", p.to_str().unwrap(), "--format", "csv"]);
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 5);
}

#[test]
fn sag_bad_usage_exits_2() {
    for args in [
        vec![
            "sag",
            "--horizontal-m",
            "4",
            "--vertical-m",
            "-2",
            "--tension-n",
            "150",
        ],
        vec![
            "sag",
            "--horizontal-m",
            "4",
            "--vertical-m",
            "-2",
            "--tension-n",
            "150",
            "--diameter-m",
            "-1",
        ],
        vec![
            "sag",
            "--horizontal-m",
            "4",
            "--vertical-m",
            "-2",
            "--tension-n",
            "150",
            "--robot",
            "tho8",
            "--model",
            "rope",
        ],
        vec![
            "sag",
            "--horizontal-m",
            "4",
            "--vertical-m",
            "-2",
            "--tension-n",
            "150",
            "--robot",
            "tho8",
            "--cable-index",
            "9",
        ],
        vec![
            "sag",
            "--input",
            "/nonexistent.csv",
            "--diameter-m",
            "0.005",
        ],
    ] {
        let o = cdpr(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!o.stderr.is_empty());
    }
}

#[test]
fn ik_coupled_reaches_equilibrium_and_fk_returns_pose() {
    let v = json(&cdpr(&[
        "ik",
        "tho8",
        "--pose=-0.3,0.4,1.2,0.01,0,0.02",
        "--cable",
        "elastic-catenary",
        "--coupling",
        "coupled",
        "--format",
        "json",
    ]));
    assert_eq!(v["status"], "ok");
    assert_eq!(v["coupling"], "coupled");
    assert!(v["equilibrium_residual"].as_f64().unwrap() <= 1e-9);
    let lengths: Vec<String> = v["cables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["length_m"].to_string())
        .collect();
    let f = json(&cdpr(&[
        "fk",
        "tho8",
        "--lengths",
        &lengths.join(","),
        "--cable",
        "elastic-catenary",
        "--format",
        "json",
    ]));
    assert_eq!(f["status"], "converged");
    let pose: Vec<f64> = f["pose"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for (a, b) in pose.iter().zip([-0.3, 0.4, 1.2, 0.01, 0.0, 0.02]) {
        assert!((a - b).abs() < 1e-9, "{pose:?}");
    }
    assert_eq!(f["cables"].as_array().unwrap().len(), 8);
}

#[test]
fn ik_decoupled_keeps_tension_command_tensions() {
    let t = json(&cdpr(&[
        "tension",
        "tho8",
        "--pose",
        "0.2,0.2,1,0,0,0",
        "--tension",
        "dsa",
        "--format",
        "json",
    ]));
    let v = json(&cdpr(&[
        "ik",
        "tho8",
        "--pose",
        "0.2,0.2,1,0,0,0",
        "--tension",
        "dsa",
        "--cable",
        "catenary",
        "--format",
        "json",
    ]));
    let tensions: Vec<f64> = v["cables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["tension_n"].as_f64().unwrap())
        .collect();
    let expect: Vec<f64> = t["tension_n"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(tensions, expect);
    assert!(v["equilibrium_residual"].as_f64().unwrap() > 1e-6);
}

#[test]
fn ik_bad_coupling_exits_2() {
    let o = cdpr(&["ik", "tho8", "--pose", "0,0,1,0,0,0", "--coupling", "tight"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--coupling"));
}

/// `cdpr sag --input FILE --diameter-m 0.005 EXTRA…`.
fn sag_file(path: &std::path::Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "sag",
        "--input",
        path.to_str().unwrap(),
        "--diameter-m",
        "0.005",
    ];
    args.extend_from_slice(extra);
    cdpr(&args)
}

fn sag_json(extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["sag", "--diameter-m", "0.005", "--format", "json"];
    args.extend_from_slice(extra);
    json(&cdpr(&args))
}

fn num(v: &serde_json::Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or_else(|| panic!("{k}: {v}"))
}

#[test]
fn sag_branches_and_the_given_length_direction() {
    let end = ["--horizontal-m", "6", "--vertical-m", "-2"];
    let taut = sag_json(&[&end[..], &["--tension-n", "40"]].concat());
    let slack = sag_json(&[&end[..], &["--tension-n", "40", "--branch", "slack"]].concat());
    assert_eq!(taut["branch"], "taut");
    assert_eq!(slack["branch"], "slack");
    assert_eq!(taut["other_branch_exists"], true);
    assert_eq!(slack["other_branch_exists"], true);
    assert!(num(&slack, "length_m") > num(&taut, "length_m") + 0.01);
    for v in [&taut, &slack] {
        assert!((num(v, "tension_n") - 40.0).abs() < 1e-9);
    }
    // The other direction: each length gives back its forces and its branch.
    for v in [&taut, &slack] {
        let l = v["length_m"].to_string();
        let back = sag_json(&[&end[..], &["--length-m", &l]].concat());
        assert_eq!(back["status"], "ok");
        assert_eq!(back["branch"], v["branch"]);
        for k in ["H_n", "V_n", "tension_n", "tension_anchor_n"] {
            let (a, b) = (num(&back, k), num(v, k));
            assert!((a - b).abs() <= 1e-8 * b.abs().max(1.0), "{k}: {a} vs {b}");
        }
    }
    // Massless cables have one root.
    let s = sag_json(&[&end[..], &["--tension-n", "40", "--model", "straight"]].concat());
    assert_eq!(
        (&s["branch"], &s["other_branch_exists"]),
        (&"taut".into(), &false.into())
    );
    let s = sag_json(
        &[
            &end[..],
            &[
                "--tension-n",
                "40",
                "--model",
                "straight",
                "--branch",
                "slack",
            ],
        ]
        .concat(),
    );
    assert_eq!(s["status"], "infeasible");
    assert!(s["message"].as_str().unwrap().contains("no slack branch"));
    assert!(s["length_m"].is_null() && s["branch"].is_null());
}

#[test]
fn sag_rows_that_are_not_ok_carry_no_numbers() {
    let p = temp_file(
        "not-ok.csv",
        "horizontal_m,vertical_m,tension_n\n10,0,0.5\n4,-2,0\n4,-2,150\n",
    );
    let rows = json_lines(&sag_file(&p, &[]));
    assert_eq!(rows[0]["status"], "infeasible");
    assert_eq!(rows[1]["status"], "infeasible");
    assert!(rows[1]["message"]
        .as_str()
        .unwrap()
        .contains("sagging models need tension_min_n > 0"));
    for r in &rows[..2] {
        let solved = KEYS.iter().chain(&["branch", "other_branch_exists"]);
        for k in solved {
            assert!(r[k].is_null(), "{k}: {r}");
        }
        assert!(r["horizontal_m"].is_number() && r["vertical_m"].is_number());
    }
    assert_eq!(rows[2]["status"], "ok");
    // CSV: empty fields.
    let text = String::from_utf8(sag_file(&p, &["--format", "csv"]).stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(header.contains(&"branch") && header.contains(&"other_branch_exists"));
    let first: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = |k: &str| first[header.iter().position(|h| *h == k).unwrap()];
    assert_eq!((at("length_m"), at("H_n"), at("branch")), ("", "", ""));
}

#[test]
fn sag_length_column_and_header_checks() {
    let p = temp_file(
        "lengths.csv",
        "horizontal_m,vertical_m,length_m\n4,-2,4.5\n4,-2,4.0\n",
    );
    let rows = json_lines(&sag_file(&p, &[]));
    assert_eq!(rows[0]["status"], "ok");
    assert_eq!(rows[0]["length_m"], 4.5);
    // An inextensible cable shorter than its chord (√20 m) cannot reach.
    assert_eq!(rows[1]["status"], "infeasible");
    let both = temp_file(
        "both.csv",
        "horizontal_m,vertical_m,tension_n,length_m\n4,-2,100,4.5\n",
    );
    let neither = temp_file("neither.csv", "horizontal_m,vertical_m\n4,-2\n");
    let slack: &[&str] = &["--branch", "slack"];
    for (f, extra) in [(&both, &[][..]), (&neither, &[]), (&p, slack)] {
        let o = sag_file(f, extra);
        assert_eq!(o.status.code(), Some(2), "{f:?} {extra:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(f.to_str().unwrap()));
    }
}

#[test]
fn sag_elastic_models_without_stiffness_exit_2() {
    let base = [
        "sag",
        "--horizontal-m",
        "4",
        "--vertical-m",
        "-2",
        "--tension-n",
        "150",
    ];
    for model in ["elastic-catenary", "elastic"] {
        let o = cdpr(
            &[
                &base[..],
                &["--linear-density-kg-per-m", "0.1", "--model", model],
            ]
            .concat(),
        );
        assert_eq!(o.status.code(), Some(2), "{model}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("no axial stiffness"));
    }
    // A stiffness makes it fine; the inextensible models do not need one.
    for extra in [
        &[
            "--linear-density-kg-per-m",
            "0.1",
            "--model",
            "elastic-catenary",
            "--axial-stiffness-n",
            "1e6",
        ][..],
        &["--linear-density-kg-per-m", "0.1", "--model", "catenary"][..],
    ] {
        let o = cdpr(&[&base[..], extra].concat());
        assert_eq!(o.status.code(), Some(0), "{extra:?}");
    }
    // A robot whose cables have a density but no modulus.
    let toml = String::from_utf8(cdpr(&["show", "planar4"]).stdout)
        .unwrap()
        .replace("material = \"steel\"", "linear_density_kg_per_m = 0.01");
    let robot = temp_file("no-modulus.toml", &toml);
    let o = cdpr(
        &[
            &base[..],
            &[
                "--robot",
                robot.to_str().unwrap(),
                "--model",
                "elastic-catenary",
            ],
        ]
        .concat(),
    );
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("Young's modulus"));
}
