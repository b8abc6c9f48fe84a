//! `cdpr stiffness` (SPEC §7.5, issue 17 item 1) and `cdpr workspace --criterion stiffness`
//! (item 3): JSON keys and shapes, table and CSV, a file of poses with a bad row, the
//! compliance under `--wrench`, and the usage errors (exit code 2).

use serde_json::Value;

#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, json, temp};

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn json_has_the_spec_keys_and_the_compliance_solves_k_dx_equals_dw() {
    let dw = [0.0, 0.0, -100.0, 2.0, 0.0, 0.0];
    let wrench = format!("--wrench={}", dw.map(|v| v.to_string()).join(","));
    let v = json(&cdpr(&[
        "stiffness",
        "tho8",
        "--pose=0.1,-0.2,1.0,0.01,0.02,-0.03",
        &wrench,
        "--format",
        "json",
    ]));
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    for k in [
        "pose",
        "status",
        "stiffness_matrix",
        "length_m",
        "natural_frequencies_hz",
        "compliance_displacement",
    ] {
        assert!(keys.contains(&k), "{k} missing in {keys:?}");
    }
    assert_eq!(v["status"], "ok");
    assert_eq!(v["cable_model"], "elastic-catenary");
    assert_eq!(v["coupling"], "coupled");
    assert_eq!(numbers(&v["pose"]), [0.1, -0.2, 1.0, 0.01, 0.02, -0.03]);
    let k: Vec<Vec<f64>> = v["stiffness_matrix"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect();
    assert_eq!((k.len(), k[0].len()), (6, 6));
    assert_eq!(numbers(&v["length_m"]).len(), 8);
    let f = numbers(&v["natural_frequencies_hz"]);
    assert_eq!(f.len(), 6);
    assert!(f.windows(2).all(|w| w[0] <= w[1]) && f[0] > 0.0, "{f:?}");
    let dx = numbers(&v["compliance_displacement"]);
    for (i, row) in k.iter().enumerate() {
        let kdx: f64 = row.iter().zip(&dx).map(|(a, b)| a * b).sum();
        assert!(
            (kdx - dw[i]).abs() < 1e-8 * 100.0,
            "row {i}: {kdx} vs {}",
            dw[i]
        );
    }
    // Without --wrench: null.
    let v = json(&cdpr(&[
        "stiffness",
        "tho8",
        "--pose=0,0,1,0,0,0",
        "--format",
        "json",
    ]));
    assert!(v["compliance_displacement"].is_null());
}

#[test]
fn table_planar_pattern_and_decoupled() {
    let out = cdpr(&["stiffness", "planar4", "--pose", "0.1,0,1.1,0,0.05,0"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "status ok",
        "stiffness K",
        "natural frequencies (Hz)",
        "smallest translational stiffness",
        "lengths held fixed",
    ] {
        assert!(text.contains(needle), "{needle:?} in\n{text}");
    }
    let v = json(&cdpr(&[
        "stiffness",
        "planar4",
        "--pose",
        "0.1,0,1.1,0,0.05,0",
        "--cable",
        "catenary",
        "--coupling",
        "decoupled",
        "--format",
        "json",
    ]));
    assert_eq!(v["stiffness_matrix"].as_array().unwrap().len(), 3);
    assert_eq!(v["coupling"], "decoupled");
    assert!(v["equilibrium_residual"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_file_of_poses_streams_one_row_each_with_statuses() {
    let file = temp("poses.csv");
    std::fs::write(
        &file,
        "x,y,z,rx,ry,rz\n0,0,1,0,0,0\n2.4,0,0.2,0,0,0\n0.2,a,1,0,0,0\n0.3,0.1,1.2,0,0,0.02\n",
    )
    .unwrap();
    let out = cdpr(&["stiffness", "tho8", "--poses", file.to_str().unwrap()]);
    assert!(out.status.success());
    let rows: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let status: Vec<&str> = rows.iter().map(|r| r["status"].as_str().unwrap()).collect();
    assert_eq!(status, ["ok", "infeasible", "error", "ok"]);
    assert!(rows[1]["message"].as_str().unwrap().contains("tension"));
    let out = cdpr(&[
        "stiffness",
        "tho8",
        "--poses",
        file.to_str().unwrap(),
        "--cable",
        "elastic",
        "--format",
        "csv",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"k_x_x") && header.contains(&"k_rz_rz"));
    assert!(header.contains(&"frequency_5_hz") && header.contains(&"compliance_rz"));
    assert_eq!(text.lines().count(), 5);
    for line in text.lines().skip(1) {
        assert_eq!(line.split(',').count(), header.len(), "{line}");
    }
}

#[test]
fn usage_errors_exit_2() {
    for (args, needle) in [
        (vec!["--cable", "straight"], "rigid"),
        (vec!["--cable", "rope"], "unknown cable model"),
        (vec!["--coupling", "loose"], "--coupling"),
        (vec!["--wrench", "1,2"], "--wrench"),
    ] {
        let mut a = vec!["stiffness", "tho8", "--pose=0,0,1,0,0,0"];
        a.extend(args);
        let out = cdpr(&a);
        assert_eq!(out.status.code(), Some(2), "{a:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains(needle), "{needle:?} in {err}");
    }
}

#[test]
fn workspace_stiffness_criterion() {
    let csv = temp("ws.csv");
    let out = cdpr(&[
        "workspace",
        "tho8",
        "--criterion",
        "stiffness",
        "--min-stiffness-n-per-m",
        "3e5",
        "--grid=-1:1:3,-1:1:3,1:2:2",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = String::from_utf8(out.stdout).unwrap();
    assert!(
        summary.contains("criterion stiffness") && summary.contains("N/m"),
        "{summary}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "x,y,z,rx,ry,rz,feasible,margin");
    let mut feasible = 0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let margin: f64 = f[7].parse().unwrap_or(f64::NEG_INFINITY);
        assert_eq!(f[6] == "true", margin >= 0.0, "{line}");
        feasible += (f[6] == "true") as usize;
        // The centre line at z = 1 m: the library's smallest translational stiffness.
        if f[..3] == ["0", "0", "1"] {
            let v = json(&cdpr(&[
                "stiffness",
                "tho8",
                "--pose=0,0,1,0,0,0",
                "--format",
                "json",
            ]));
            let k = v["min_translational_stiffness_n_per_m"].as_f64().unwrap();
            assert!((margin + 3e5 - k).abs() < 1e-6 * k, "{margin} vs {k}");
        }
    }
    assert!(feasible > 0 && feasible < 18, "{feasible}");
    for args in [
        vec!["--criterion", "stiffness"],
        vec!["--criterion", "wfw", "--min-stiffness-n-per-m", "1"],
        vec![
            "--criterion",
            "stiffness",
            "--min-stiffness-n-per-m",
            "1",
            "--cable",
            "straight",
        ],
        vec!["--criterion", "wfw", "--cable", "elastic"],
    ] {
        let mut a = vec!["workspace", "tho8", "--grid=0:0:1,0:0:1,1:1:1", "--out"];
        a.push(csv.to_str().unwrap());
        a.extend(args);
        assert_eq!(cdpr(&a).status.code(), Some(2), "{a:?}");
    }
}
