//! `cdpr trajectory` end to end: node counts, tidy CSV, jsonl, polyline files, flags that
//! start with a minus sign, and usage errors (exit code 2).

use std::process::Output;

#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, temp_file};

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

#[test]
fn circle_of_126_nodes_gives_126_tidy_rows() {
    let o = cdpr(&[
        "trajectory",
        "tho8",
        "--path",
        "circle",
        "--center",
        "0,0,1",
        "--radius",
        "1",
        "--nodes",
        "126",
        "--tension",
        "dsa",
        "--cable",
        "catenary",
    ]);
    let text = ok(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 127, "header + 126 rows");
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(
        &header[..9],
        ["node", "t", "x", "y", "z", "rx", "ry", "rz", "status"]
    );
    for name in [
        "tension_n_0",
        "tension_n_7",
        "length_m_7",
        "cable_speed_m_s_3",
        "motor_angle_rad_5",
    ] {
        assert!(header.contains(&name), "missing {name}");
    }
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (k, line) in lines[1..].iter().enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), header.len());
        assert_eq!(f[0], k.to_string());
        assert_eq!(f[col("status")], "ok");
        // On the circle of radius 1 about (0, 0, 1).
        let (x, y): (f64, f64) = (f[2].parse().unwrap(), f[3].parse().unwrap());
        assert!((x.hypot(y) - 1.0).abs() < 1e-12);
        // The catenary pays out more than the chord.
        let (l, c): (f64, f64) = (
            f[col("length_m_0")].parse().unwrap(),
            f[col("chord_m_0")].parse().unwrap(),
        );
        assert!(l > c);
    }
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("126 nodes"), "{err}");
    assert!(
        err.contains("max |Δτ|") && err.contains("dsa") && err.contains("qpa"),
        "{err}"
    );
}

#[test]
fn jsonl_line_with_negative_values_and_out_file() {
    let out = temp_file("line.jsonl", "");
    let o = cdpr(&[
        "trajectory",
        "tho8",
        "--path",
        "line",
        "--start=-0.5,0,1",
        "--end",
        "-0.1,-0.2,1.2",
        "--orientation",
        "0,0,-0.02",
        "--nodes",
        "7",
        "--timing",
        "quintic",
        "--cable",
        "elastic-catenary",
        "--coupling",
        "coupled",
        "--format",
        "jsonl",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok(&o).is_empty(), "rows go to the file");
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 7);
    assert_eq!(rows[0]["pose"][0], -0.5);
    assert_eq!(rows[6]["pose"][1], -0.2);
    assert_eq!(rows[3]["pose"][5], -0.02);
    for r in &rows {
        assert_eq!(r["status"], "ok");
        assert_eq!(r["tension_n"].as_array().unwrap().len(), 8);
        // Coupled: equilibrium with the catenary end forces.
        assert!(r["residual_n"].as_f64().unwrap() < 1e-6, "{r}");
    }
    // Rest at both ends of a quintic.
    for k in [0, 6] {
        for s in rows[k]["cable_speed_m_s"].as_array().unwrap() {
            assert!(s.as_f64().unwrap().abs() < 1e-12);
        }
    }
}

#[test]
fn polyline_from_a_waypoint_file_and_period_sampling() {
    let wp = temp_file(
        "wp.csv",
        "x,y,z,rx,ry,rz\n0,0,1,0,0,0\n0.2,0,1,0,0,0\n0.2,0.2,1.1,0,0,0.05\n",
    );
    let o = cdpr(&[
        "trajectory",
        "tho8",
        "--path",
        "polyline",
        "--waypoints",
        wp.to_str().unwrap(),
        "--period-s",
        "0.1",
        "--max-velocity-m-s",
        "0.2",
        "--max-acceleration-m-s2",
        "0.5",
    ]);
    let text = ok(&o);
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert!(rows.len() > 5);
    let t: Vec<f64> = rows
        .iter()
        .map(|r| r.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    for (k, tk) in t.iter().enumerate() {
        assert!((tk - 0.1 * k as f64).abs() < 1e-12);
    }
    let last: Vec<f64> = rows
        .last()
        .unwrap()
        .split(',')
        .skip(2)
        .take(6)
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(last, [0.2, 0.2, 1.1, 0.0, 0.0, 0.05]);
}

#[test]
fn bad_flags_exit_2_with_a_message() {
    let cases: [(&[&str], &str); 7] = [
        (&["--path", "circle", "--radius", "1"], "--center"),
        (
            &["--path", "circle", "--center", "0,0,1", "--radius", "-1"],
            "--radius",
        ),
        (
            &["--path", "circle", "--center", "0,0", "--radius", "1"],
            "--center",
        ),
        (
            &["--path", "line", "--start", "0,0,1", "--end", "0,0,1"],
            "--end",
        ),
        (
            &[
                "--path", "line", "--start", "0,0,1", "--end", "1,0,1", "--radius", "2",
            ],
            "--radius",
        ),
        (
            &[
                "--path", "circle", "--center", "0,0,1", "--radius", "1", "--cable", "rope",
            ],
            "--cable",
        ),
        (
            &[
                "--path", "circle", "--center", "0,0,1", "--radius", "1", "--nodes", "1",
            ],
            "--nodes",
        ),
    ];
    for (args, needle) in cases {
        let mut all = vec!["trajectory", "tho8"];
        all.extend_from_slice(args);
        let o = cdpr(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{all:?}: {err}");
    }
    let o = cdpr(&["trajectory", "tho8", "--path", "spiral"]);
    assert_eq!(o.status.code(), Some(2));
}
