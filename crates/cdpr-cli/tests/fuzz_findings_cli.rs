//! Regression tests of the fuzzing findings of issue 21 through the `cdpr` binary, one test
//! per finding (named after it): each now exits 2 with a message naming the problem, or gives
//! a correct per-row status; nothing hangs (every run has a time budget), nothing aborts.

use std::io::{Read, Write};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `cdpr args` (stdin from `input`) and fails if it takes longer than `budget_s`.
#[path = "support/cli.rs"]
mod cli;
use cli::{json_lines, stderr};

fn run_within(args: &[&str], input: &str, budget_s: u64) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run cdpr");
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_string();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(input.as_bytes());
    });
    // Drain both pipes while waiting, or a large output would block the child.
    let drain = |mut r: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut v = Vec::new();
            let _ = r.read_to_end(&mut v);
            v
        })
    };
    let out = drain(Box::new(child.stdout.take().unwrap()));
    let err = drain(Box::new(child.stderr.take().unwrap()));
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(budget_s) {
            let _ = child.kill();
            panic!("cdpr {args:?} ran longer than {budget_s} s (hang)");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    writer.join().unwrap();
    Output {
        status,
        stdout: out.join().unwrap(),
        stderr: err.join().unwrap(),
    }
}

fn cdpr(args: &[&str]) -> Output {
    run_within(args, "", 120)
}

/// `cdpr ik tho8 --poses FILE` on `csv`: the rows and their statuses.
fn ik_rows(name: &str, csv: &[u8]) -> (Vec<serde_json::Value>, Vec<String>) {
    let p = temp_file(name, csv);
    let rows = json_lines(&cdpr(&["ik", "tho8", "--poses", &p]));
    let statuses = rows
        .iter()
        .map(|r| r["status"].as_str().unwrap().to_string())
        .collect();
    (rows, statuses)
}

/// A small circle for `trajectory` and `simulate`.
const CIRCLE: [&str; 7] = [
    "--path",
    "circle",
    "--center=0,0,1",
    "--radius",
    "0.5",
    "--nodes",
    "5",
];

fn temp_file(name: &str, text: &[u8]) -> String {
    cdpr_testkit::temp_file("fuzz-findings", name, text)
        .to_str()
        .unwrap()
        .to_string()
}

/// Exit 2 and a message containing every `needle`.
fn usage_error(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

fn camera4_with(from: &str, to: &str) -> String {
    let text = String::from_utf8(cdpr(&["show", "camera4"]).stdout).unwrap();
    assert!(text.contains(from));
    text.replacen(from, to, 1)
}

#[test]
fn f1_fk_with_a_huge_guess_returns_at_once() {
    let lengths = "--lengths=4.4,4.6,4.4,4.6,4.4,4.6,4.4,4.6";
    for guess in ["--guess=1e155,0,1,0,0,0", "--guess=0,0,1e300,0,0,0"] {
        for cable in ["straight", "elastic-catenary"] {
            let o = run_within(&["fk", "tho8", lengths, guess, "--cable", cable], "", 60);
            assert!(
                matches!(o.status.code(), Some(0) | Some(2)),
                "{guess} {cable}: {}",
                stderr(&o)
            );
        }
    }
}

#[test]
fn f2_a_workspace_grid_too_large_to_hold_is_refused() {
    let out = temp_file("ws.csv", b"");
    let o = cdpr(&[
        "workspace",
        "tho8",
        "--criterion",
        "wcw",
        "--grid=0:1:100000,0:1:100000,0:1:100000",
        "--out",
        &out,
    ]);
    usage_error(&o, &["grid", "1000000000000000 points", "limit"]);
}

#[test]
fn f2_a_trajectory_too_large_to_hold_is_refused() {
    let o = cdpr(
        &[
            &["trajectory", "tho8"][..],
            &CIRCLE[..5],
            &["--nodes=100000000"],
        ]
        .concat(),
    );
    usage_error(&o, &["--nodes"]);
}

#[test]
fn f3_arrays_of_the_wrong_length_are_rejected() {
    for (from, to) in [
        (
            "anchor_m = [-5.0, -5.0, 5.0]",
            "anchor_m = [-5.0, -5.0, 5.0, 1.0]",
        ),
        (
            "attachment_m = [0.0, 0.0, 0.0]",
            "attachment_m = [0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0]",
        ),
        ("com_m = [0.0, 0.0, 0.0]", "com_m = [0.0, 0.0, 0.0, 0.0]"),
        (
            "inertia_kg_m2 = [0.01, 0.01, 0.01, 0.0, 0.0, 0.0]",
            "inertia_kg_m2 = [0.01, 0.01, 0.01, 0.0, 0.0, 0.0, 0.0]",
        ),
    ] {
        let file = temp_file("f3.toml", camera4_with(from, to).as_bytes());
        let o = cdpr(&["ik", &file, "--pose", "0,0,1,0,0,0"]);
        usage_error(&o, &["f3.toml", "invalid length"]);
    }
}

#[test]
fn f4_absurd_tension_bounds_are_rejected_with_a_message() {
    for tmax in ["1e12", "1e308"] {
        let robot = camera4_with("tension_max_n = 500.0", &format!("tension_max_n = {tmax}"));
        let file = temp_file("f4.toml", robot.as_bytes());
        let o = cdpr(&["ik", &file, "--pose", "0,0,1,0,0,0"]);
        usage_error(&o, &["f4.toml", "tension_max_n", "breaking load"]);
    }
}

#[test]
fn f4_ok_rows_keep_tension_min_with_a_large_tension_max() {
    // camera4 (τ_min = 1 N) with τ_max = 1e9 N: before the fix dsa and qpa min reported ok
    // rows 0.097 N below τ_min.
    let robot = camera4_with("tension_max_n = 500.0", "tension_max_n = 1e9");
    let file = temp_file("f4-big.toml", robot.as_bytes());
    let mut poses = String::from("x,y,z,rx,ry,rz\n");
    let mut s = 0x2545_f491u64;
    let mut unit = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..4000 {
        let (x, y, z) = (9.0 * unit() - 4.5, 9.0 * unit() - 4.5, 5.8 * unit() - 1.0);
        poses.push_str(&format!("{x},{y},{z},0,0,0\n"));
    }
    let poses = temp_file("f4-poses.csv", poses.as_bytes());
    for tension in [
        &["dsa"][..],
        &["qpa", "--tension-ref", "min"],
        &["qpa", "--tension-ref", "mid"],
        &["icf"],
    ] {
        let mut args = vec!["ik", &file, "--poses", &poses, "--tension"];
        args.extend_from_slice(tension);
        let o = cdpr(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let (mut ok, mut worst) = (0, 0.0f64);
        for row in json_lines(&o) {
            if row["status"] != "ok" {
                continue;
            }
            ok += 1;
            for c in row["cables"].as_array().unwrap() {
                let t = c["tension_n"].as_f64().expect("ok rows have numbers");
                worst = worst.max(1.0 - t);
            }
            assert!(row["equilibrium_residual"].as_f64().unwrap() < 1e-6);
        }
        assert!(ok > 1000, "{tension:?}: {ok} ok rows");
        assert!(
            worst <= 1e-8,
            "{tension:?}: an ok row {worst:e} N below tension_min_n"
        );
    }
}

#[test]
fn f5_stream_safety_limits_must_be_finite() {
    for v in ["inf", "Infinity", "NaN", "-1"] {
        let flag = format!("--max-cable-speed-m-s={v}");
        let o = run_within(&["stream", "tho8", &flag], "", 60);
        usage_error(&o, &["--max-cable-speed-m-s"]);
    }
}

#[test]
fn f6_a_denormal_speed_is_refused_not_turned_into_t_inf() {
    for (flag, name) in [
        ("--max-velocity-m-s=5e-324", "--max-velocity-m-s"),
        ("--max-acceleration-m-s2=5e-324", "--max-acceleration-m-s2"),
    ] {
        let o = cdpr(&[&["trajectory", "tho8"][..], &CIRCLE, &[flag]].concat());
        usage_error(&o, &[name, "finite"]);
    }
}

#[test]
fn f8_sag_with_a_vanishing_tension_reports_it() {
    let o = cdpr(&[
        "sag",
        "--horizontal-m",
        "0",
        "--vertical-m=-2",
        "--tension-n",
        "1e-300",
        "--robot",
        "tho8",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "ok");
    assert_eq!(v["tension_n"].as_f64(), Some(1e-300));
}

#[test]
fn lesser_a_row_with_more_fields_than_the_header_is_an_error_row() {
    let (rows, statuses) = ik_rows(
        "extra.csv",
        b"x,y,z,rx,ry,rz\n0,0,1,0,0,0\n0,0,1,0,0,0,5\n0.1,0,1,0,0,0\n",
    );
    assert_eq!(statuses, ["ok", "error", "ok"]);
    let msg = rows[1]["message"].as_str().unwrap();
    assert!(
        msg.contains("line 3") && msg.contains("7 fields, but the header has 6"),
        "{msg}"
    );
}

#[test]
fn lesser_an_unterminated_quote_spoils_only_its_row() {
    let (rows, statuses) = ik_rows(
        "quote.csv",
        b"x,y,z,rx,ry,rz\n0,0,\"1,0,0,0\n0.1,0,1,0,0,0\n0.2,0,1,0,0,0\n",
    );
    assert_eq!(statuses, ["error", "ok", "ok"]);
    assert!(rows[0]["message"]
        .as_str()
        .unwrap()
        .contains("unterminated quote"));
    assert_eq!(rows[2]["pose"][0], 0.2);
}

#[test]
fn lesser_a_huge_bad_field_is_echoed_cut() {
    let mut text = b"x,y,z,rx,ry,rz\n0,0,".to_vec();
    text.extend(std::iter::repeat_n(b'9', 500_000));
    text.extend(b"x");
    text.extend(std::iter::repeat_n(b'9', 500_000));
    text.extend(b",0,0,0\n0,0,1,0,0,0\n");
    let p = temp_file("huge.csv", &text);
    let rows = json_lines(&cdpr(&["ik", "tho8", "--poses", &p]));
    assert_eq!(rows.len(), 2);
    let msg = rows[0]["message"].as_str().unwrap();
    assert!(msg.len() < 200 && msg.contains('…'), "{} bytes", msg.len());
    assert_eq!(rows[1]["status"], "ok");
}

#[test]
fn lesser_simulate_with_an_absurd_step_is_refused() {
    for step in ["--step-s=1e300", "--step-s=0.5"] {
        let o = cdpr(&[&["simulate", "tho8"][..], &CIRCLE, &[step]].concat());
        usage_error(&o, &["--step-s", "winch"]);
    }
}

#[test]
fn lesser_huge_text_is_echoed_cut_in_flags_and_robot_files() {
    let long = "q".repeat(100_000);
    let robot = camera4_with("material = \"steel\"", &format!("material = \"{long}\""));
    let material = temp_file("material.toml", robot.as_bytes());
    let garbage = temp_file("garbage.toml", format!("name = {long}\n").as_bytes());
    let pose = format!("--pose=0,0,{long},0,0,0");
    let cable = format!("--cable={long}");
    for args in [
        vec!["ik", material.as_str(), "--pose", "0,0,1,0,0,0"],
        vec!["ik", garbage.as_str(), "--pose", "0,0,1,0,0,0"],
        vec!["ik", "tho8", pose.as_str()],
        vec!["ik", "tho8", "--pose", "0,0,1,0,0,0", cable.as_str()],
        vec!["ik", long.as_str(), "--pose", "0,0,1,0,0,0"],
    ] {
        let o = cdpr(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{}", &err[..err.len().min(300)]);
        assert!(err.len() < 600, "{} bytes: {}…", err.len(), &err[..300]);
    }
}
