//! Robots we did not design, end to end (issue #15): zero minimum tension (SPEC §7.1).

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output};

fn cdpr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args(args)
        .output()
        .expect("run cdpr")
}

fn stdout(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn jsonl(o: &Output) -> Vec<serde_json::Value> {
    stdout(o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cdpr-robots-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::File::create(&p)
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    p
}

/// tho8 with `tension_min_n = 0`, written by `cdpr show` and edited.
fn tho8_zero_min() -> PathBuf {
    let toml = stdout(&cdpr(&["show", "tho8"]));
    assert!(toml.contains("tension_min_n = 50.0"));
    temp_file(
        "tho8-zero.toml",
        &toml.replace("tension_min_n = 50.0", "tension_min_n = 0.0"),
    )
}

#[test]
fn zero_minimum_tension_every_method_and_model() {
    let robot = tho8_zero_min();
    let robot = robot.to_str().unwrap();
    let mut poses = String::from("x,y,z,rx,ry,rz\n");
    for k in 0..8 {
        let t = k as f64 * 0.7;
        poses.push_str(&format!(
            "{},{},{},{},0,0\n",
            0.8 * t.cos(),
            0.6 * t.sin(),
            0.8 + 0.1 * k as f64,
            0.02 * t.sin()
        ));
    }
    let poses = temp_file("poses.csv", &poses);
    let poses = poses.to_str().unwrap();
    let mut zero_rows = 0;
    for tension in ["dsa", "qpa", "cf", "icf"] {
        for cable in ["straight", "elastic", "catenary", "elastic-catenary"] {
            let rows = jsonl(&cdpr(&[
                "ik",
                robot,
                "--poses",
                poses,
                "--tension",
                tension,
                "--cable",
                cable,
            ]));
            assert_eq!(rows.len(), 8);
            for r in &rows {
                let msg = r["message"].as_str().unwrap_or("");
                assert!(!msg.contains("invalid_input"), "{tension} {cable}: {r}");
                let zero = r["cables"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .position(|c| c["tension_n"].as_f64() == Some(0.0));
                if msg.starts_with("tension distribution") {
                    continue;
                }
                match (cable, zero) {
                    ("straight" | "elastic", _) => {
                        assert_eq!(r["status"], "ok", "{tension} {cable}: {r}")
                    }
                    (_, Some(i)) => {
                        zero_rows += 1;
                        assert_eq!(r["status"], "infeasible", "{r}");
                        assert!(msg.starts_with(&format!("cable {i}: {cable} model: ")));
                        assert!(msg.contains("sagging models need tension_min_n > 0"));
                    }
                    (_, None) => {}
                }
            }
        }
    }
    assert!(zero_rows > 0, "no row with a cable at 0 N");
}
