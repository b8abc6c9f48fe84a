//! Robots we did not design, end to end (issue #15): zero minimum tension (SPEC §7.1).

use std::path::PathBuf;
use std::process::{Command, Output};

/// tho8 with `tension_min_n = 0`, written by `cdpr show` and edited.
#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, json_lines, ok_stdout, repo, temp_file};

fn tho8_zero_min() -> PathBuf {
    let toml = ok_stdout(&cdpr(&["show", "tho8"]));
    assert!(toml.contains("tension_min_n = 50.0"));
    temp_file(
        "tho8-zero.toml",
        toml.replace("tension_min_n = 50.0", "tension_min_n = 0.0"),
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
            let rows = json_lines(&cdpr(&[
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

fn example(name: &str) -> String {
    repo(&format!("examples/robots/{name}.toml"))
        .to_str()
        .unwrap()
        .to_string()
}

/// `cdpr import caspr` run in examples/robots (so the provenance note names the sources as
/// the committed files do).
fn import(name: &str, stem: &str, extra: &[&str]) -> Output {
    let bodies = format!("caspr/{stem}_bodies.xml");
    let cables = format!("caspr/{stem}_cables.xml");
    let mut args = vec!["import", "caspr", &bodies, &cables, "--name", name];
    args.extend_from_slice(extra);
    Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .current_dir(repo("examples/robots"))
        .args(&args)
        .output()
        .expect("run cdpr")
}

#[test]
fn example_robots_are_what_the_importer_writes() {
    for (name, stem) in [("cogiro", "CoGiRo"), ("ipanema1", "IPAnema_1")] {
        let text = ok_stdout(&import(name, stem, &[]));
        let committed = std::fs::read_to_string(example(name)).unwrap();
        assert_eq!(
            text, committed,
            "{name}: re-run `cdpr import caspr` (docs/import.md)"
        );
        assert!(text.starts_with("# imported from CASPR: caspr/"));
        // And it is a robot every command accepts.
        assert!(ok_stdout(&cdpr(&["show", &example(name)])).contains(&format!("name = \"{name}\"")));
    }
}

#[test]
fn import_errors_exit_2_naming_the_file() {
    let bad = temp_file(
        "bad_bodies.xml",
        "<bodies_system><links>\n<link_rigid>\n</bodies_system>",
    );
    let cables = repo("examples/robots/caspr/CoGiRo_cables.xml");
    let o = cdpr(&[
        "import",
        "caspr",
        bad.to_str().unwrap(),
        cables.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad_bodies.xml:3:") && err.contains("malformed XML"),
        "{err}"
    );
    let bodies = repo("examples/robots/caspr/CoGiRo_bodies.xml");
    let o = cdpr(&[
        "import",
        "caspr",
        bodies.to_str().unwrap(),
        cables.to_str().unwrap(),
        "--cable-set",
        "x",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no cable set `x`"));
    let o = cdpr(&[
        "import",
        "caspr",
        bodies.to_str().unwrap(),
        cables.to_str().unwrap(),
        "--material",
        "hemp",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

/// Poses inside each example robot's workspace (and the robot file to use).
fn pipeline_cases() -> Vec<(String, Vec<[f64; 6]>)> {
    let cogiro = vec![
        [0.0, 0.0, 2.0, 0.0, 0.0, 0.0],
        [1.5, -1.0, 2.5, 0.02, -0.01, 0.05],
        [-2.0, 1.5, 1.5, 0.0, 0.03, -0.02],
    ];
    let ipanema = vec![
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.4, -0.3, 1.2, 0.02, -0.01, 0.03],
        [-0.5, 0.5, 0.8, 0.0, 0.0, 0.05],
    ];
    // IPAnema 1 as imported (force_min 0) and with --tension-min-n 10 (written once: the
    // tests run in parallel).
    static RAISED: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    let raised = RAISED.get_or_init(|| {
        let text = ok_stdout(&import("ipanema1", "IPAnema_1", &["--tension-min-n", "10"]));
        temp_file("ipanema1-10.toml", &text)
    });
    vec![
        (example("cogiro"), cogiro),
        (example("ipanema1"), ipanema.clone()),
        (raised.to_str().unwrap().to_string(), ipanema),
    ]
}

fn poses_file(name: &str, poses: &[[f64; 6]]) -> PathBuf {
    let mut text = String::from("x,y,z,rx,ry,rz\n");
    for p in poses {
        let row: Vec<String> = p.iter().map(|v| v.to_string()).collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    temp_file(name, &text)
}

#[test]
fn imported_robots_run_ik_with_every_method_and_model() {
    let icspa = repo("models/icspa.json");
    let icspa = format!("icspa:{}", icspa.to_str().unwrap());
    for (k, (robot, poses)) in pipeline_cases().iter().enumerate() {
        let zero_min = robot.ends_with("examples/robots/ipanema1.toml");
        let file = poses_file(&format!("pipeline-{k}.csv"), poses);
        let file = file.to_str().unwrap();
        for tension in ["dsa", "qpa", "cf", "icf"] {
            let models = [
                "straight",
                "elastic",
                "catenary",
                "elastic-catenary",
                icspa.as_str(),
            ];
            for cable in models {
                let couplings: &[&str] = if cable.contains("catenary") {
                    &["decoupled", "coupled"]
                } else {
                    &["decoupled"]
                };
                for coupling in couplings {
                    let rows = json_lines(&cdpr(&[
                        "ik",
                        robot,
                        "--poses",
                        file,
                        "--tension",
                        tension,
                        "--cable",
                        cable,
                        "--coupling",
                        coupling,
                    ]));
                    let what = format!("{robot} {tension} {cable} {coupling}");
                    assert_eq!(rows.len(), poses.len(), "{what}");
                    for r in &rows {
                        let msg = r["message"].as_str().unwrap_or("");
                        assert_ne!(r["status"], "error", "{what}: {r}");
                        assert!(!msg.contains("invalid_input"), "{what}: {r}");
                        let sagging = cable.contains("catenary") || cable.starts_with("icspa");
                        let exact = tension == "dsa" || tension == "qpa";
                        if r["status"] == "ok" {
                            for c in r["cables"].as_array().unwrap() {
                                assert!(c["length_m"].as_f64().unwrap() > 0.0, "{what}: {r}");
                            }
                        } else if zero_min && sagging && exact {
                            // SPEC §7.1: the reason is given.
                            assert!(msg.contains("tension_min_n > 0"), "{what}: {r}");
                        } else if exact {
                            // The exact methods hold every pose of these workspaces.
                            panic!("{what}: {r}");
                        } else {
                            assert!(msg.starts_with("tension distribution"), "{what}: {r}");
                        }
                    }
                    // QPA holds every pose with every physical model once the minimum
                    // tension is above zero.
                    if tension == "qpa" && !zero_min {
                        assert!(rows.iter().all(|r| r["status"] == "ok"), "{what}");
                    }
                }
            }
        }
    }
}

/// The pose of `fk` for `lengths`, started at `guess`.
fn fk_pose(robot: &str, lengths: &[f64], cable: &str, guess: &[f64; 6]) -> (String, Vec<f64>) {
    let l: Vec<String> = lengths.iter().map(|v| format!("{v:?}")).collect();
    let g: Vec<String> = guess.iter().map(|v| v.to_string()).collect();
    let o = cdpr(&[
        "fk",
        robot,
        "--lengths",
        &l.join(","),
        "--cable",
        cable,
        &format!("--guess={}", g.join(",")),
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&ok_stdout(&o)).unwrap();
    let pose = v["pose"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    (v["status"].as_str().unwrap().to_string(), pose)
}

fn ik_lengths(robot: &str, pose: &[f64; 6], cable: &str, coupling: &str) -> Vec<f64> {
    let p: Vec<String> = pose.iter().map(|v| v.to_string()).collect();
    let o = cdpr(&[
        "ik",
        robot,
        &format!("--pose={}", p.join(",")),
        "--cable",
        cable,
        "--coupling",
        coupling,
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&ok_stdout(&o)).unwrap();
    assert_eq!(v["status"], "ok", "{v}");
    v["cables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["length_m"].as_f64().unwrap())
        .collect()
}

#[test]
fn imported_robots_fk_from_a_nearby_guess() {
    // A guess a few centimetres off: FK from the default start on these robots is issue
    // #15 item 2 (see `fk_from_the_default_start_on_imported_robots`). The inextensible
    // catenary FK is left out: on these stiff robots it reports `singular` (noted for the
    // sagging-FK work).
    for (robot, poses) in pipeline_cases()
        .iter()
        .skip(1)
        .chain(pipeline_cases().iter().take(1))
    {
        if robot.ends_with("examples/robots/ipanema1.toml") {
            continue; // its sagging models need the raised minimum tension
        }
        let pose = poses[1];
        let mut guess = pose;
        guess[0] -= 0.03;
        guess[2] += 0.04;
        guess[5] -= 0.01;
        for (cable, coupling) in [("straight", "decoupled"), ("elastic-catenary", "coupled")] {
            let lengths = ik_lengths(robot, &pose, cable, coupling);
            let (status, got) = fk_pose(robot, &lengths, cable, &guess);
            assert_eq!(status, "converged", "{robot} {cable}");
            for (a, b) in got.iter().zip(pose) {
                assert!((a - b).abs() < 1e-9, "{robot} {cable}: {got:?} vs {pose:?}");
            }
        }
    }
}

#[test]
#[ignore = "needs FK from any start (issue #15 item 2, owned by the perf helper)"]
fn fk_from_the_default_start_on_imported_robots() {
    for (robot, poses) in pipeline_cases().iter().take(1) {
        for pose in poses {
            let lengths = ik_lengths(robot, pose, "straight", "decoupled");
            let l: Vec<String> = lengths.iter().map(|v| format!("{v:?}")).collect();
            let o = cdpr(&["fk", robot, "--lengths", &l.join(","), "--format", "json"]);
            let v: serde_json::Value = serde_json::from_str(&ok_stdout(&o)).unwrap();
            assert_eq!(v["status"], "converged", "{robot} {pose:?}: {v}");
        }
    }
}

#[test]
fn imported_robots_workspace_and_simulate() {
    let cases = pipeline_cases();
    let (cogiro, ipanema10) = (&cases[0].0, &cases[2].0);
    for (robot, grid) in [
        (cogiro, "-3:3:4,-3:3:4,1:3:3"),
        (ipanema10, "-1:1:3,-1:1:3,0.6:1.4:3"),
    ] {
        for cable in ["straight", "catenary"] {
            let out = temp_file("ws.csv", "");
            let o = cdpr(&[
                "workspace",
                robot,
                "--criterion",
                "wfw",
                &format!("--grid={grid}"),
                "--cable",
                cable,
                "--out",
                out.to_str().unwrap(),
            ]);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let text = std::fs::read_to_string(&out).unwrap();
            let rows: Vec<&str> = text.lines().skip(1).collect();
            assert!(rows.len() >= 18, "{robot} {cable}");
            let feasible = rows.iter().filter(|r| r.contains(",true,")).count();
            assert!(
                feasible * 2 > rows.len(),
                "{robot} {cable}: {feasible}/{}",
                rows.len()
            );
        }
    }
    // Quasi-static plant (elastic catenary): the coupled compensation removes the error,
    // the decoupled elastic one nearly, the chords leave millimetres.
    for (robot, center, radius) in [(cogiro, "0,0,2", "1"), (ipanema10, "0,0,1", "0.3")] {
        let mut max_error = Vec::new();
        for comp in ["coupled", "elastic-trda", "none"] {
            let rows = json_lines(&cdpr(&[
                "simulate",
                robot,
                "--path",
                "circle",
                "--center",
                center,
                "--radius",
                radius,
                "--nodes",
                "8",
                "--tension",
                "qpa",
                "--compensation",
                comp,
                "--quasi-static",
                "--no-baseline",
                "--format",
                "jsonl",
            ]));
            assert_eq!(rows.len(), 8, "{robot} {comp}");
            assert!(rows.iter().all(|r| r["status"] == "ok"), "{robot} {comp}");
            let worst = rows
                .iter()
                .map(|r| r["position_error_m"].as_f64().unwrap())
                .fold(0.0, f64::max);
            max_error.push(worst);
        }
        assert!(max_error[0] < 1e-6, "{robot}: {max_error:?}");
        assert!(
            max_error[1] < max_error[2] && max_error[2] > 1e-3,
            "{robot}: {max_error:?}"
        );
    }
}
