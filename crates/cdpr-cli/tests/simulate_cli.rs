//! `cdpr simulate` end to end: one row per node, the coupled model matching the quasi-static
//! plant, the summary against the uncompensated baseline, determinism and usage errors.

#[path = "support/cli.rs"]
mod cli;
use cli::cdpr;

const CIRCLE: [&str; 9] = [
    "--path",
    "circle",
    "--center=0,0,1",
    "--radius",
    "0.8",
    "--nodes",
    "8",
    "--tension",
    "qpa",
];

#[test]
fn quasi_static_coupled_rows_and_summary() {
    let mut args = vec!["simulate", "tho8"];
    args.extend(CIRCLE);
    args.extend([
        "--compensation",
        "coupled",
        "--quasi-static",
        "--payload-kg",
        "30",
    ]);
    let o = cdpr(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 9);
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    for line in &lines[1..] {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[col("status")], "ok");
        let e: f64 = f[col("position_error_m")].parse().unwrap();
        assert!(e <= 1e-6, "{e}");
        let t: f64 = f[col("tension_n_7")].parse().unwrap();
        assert!(t > 0.0);
    }
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("coupled") && err.contains("none"), "{err}");
    assert!(err.contains("quasi-static"), "{err}");
}

#[test]
fn dynamic_jsonl_is_deterministic() {
    let args = [
        "simulate",
        "tho8",
        "--path",
        "line",
        "--start",
        "-0.1,0,1",
        "--end",
        "-0.06,0,1",
        "--nodes",
        "3",
        "--max-velocity-m-s",
        "0.2",
        "--max-acceleration-m-s2",
        "0.5",
        "--compensation",
        "elastic-trda",
        "--format",
        "jsonl",
        "--no-baseline",
    ];
    let a = cdpr(&args);
    let b = cdpr(&args);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert_eq!(a.stdout, b.stdout);
    let rows: Vec<serde_json::Value> = std::str::from_utf8(&a.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[2]["desired"][0], -0.06);
    for r in &rows {
        assert_eq!(r["status"], "ok");
        assert!(r["position_error_m"].as_f64().unwrap() < 2e-3);
    }
    let summary = String::from_utf8_lossy(&a.stderr);
    assert!(summary.contains("steps of 1 ms"), "{summary}");
    // The real-time factor: simulated seconds per wall second, a positive number.
    let rtf = summary
        .split("real-time factor ")
        .nth(1)
        .and_then(|t| t.split('×').next())
        .and_then(|x| x.parse::<f64>().ok());
    assert!(rtf.is_some_and(|x| x > 0.0), "{summary}");
}

#[test]
fn bad_flags_exit_2_with_a_message() {
    let cases: [(&[&str], &str); 5] = [
        (
            &["--compensation", "icspa:/nonexistent/icspa.json"],
            "/nonexistent/icspa.json",
        ),
        (&["--compensation", "cspa:"], "needs a model file"),
        (&["--compensation", "magic"], "--compensation"),
        (&["--step-s", "0"], "--step-s"),
        (&["--payload-kg", "-3"], "--payload-kg"),
    ];
    for (extra, needle) in cases {
        let mut args = vec!["simulate", "tho8"];
        args.extend(CIRCLE);
        args.extend_from_slice(extra);
        let o = cdpr(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let o = cdpr(&["simulate", "tho8", "--path", "line", "--start", "0,0,1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--end"));
}

#[test]
fn period_sampling_reports_the_end_pose_after_the_motion() {
    let o = cdpr(&[
        "simulate",
        "tho8",
        "--path",
        "line",
        "--start",
        "0,0,1",
        "--end",
        "0.1,0,1",
        "--period-s",
        "0.1",
        "--compensation",
        "coupled",
        "--quasi-static",
        "--no-baseline",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    // T = 2 √(0.1 m / 1 m/s²) = 0.632 s: samples at 0, 0.1, …, 0.7 s.
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 8);
    let last = rows.last().unwrap();
    assert!((last[1].parse::<f64>().unwrap() - 0.7).abs() < 1e-12);
    assert_eq!(last[3], "0.1");
    assert_eq!(last[2], "ok");
}

#[test]
fn surrogate_compensation_runs_quasi_static() {
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/icspa.json");
    let comp = format!("icspa:{model}");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args([
            "simulate",
            "tho8",
            "--path",
            "circle",
            "--center",
            "0,0,1",
            "--radius",
            "1",
            "--nodes",
            "12",
            "--quasi-static",
            "--compensation",
            &comp,
            "--format",
            "jsonl",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows: Vec<serde_json::Value> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len(), 12);
    for r in &rows {
        assert_eq!(r["status"], "ok");
        // ICSPA reproduces the inextensible catenary (trda): sub-millimetre on tho8.
        assert!(r["position_error_m"].as_f64().unwrap() < 2e-3);
    }
    let wrong = std::process::Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args([
            "simulate", "tho8", "--path", "circle", "--center", "0,0,1", "--radius", "1",
            "--nodes", "4",
        ])
        .args(["--compensation", &format!("cspa:{model}")])
        .output()
        .unwrap();
    assert_eq!(wrong.status.code(), Some(2));
}
