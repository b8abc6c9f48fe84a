//! `cdpr view` end to end: the page of a pose and of a trajectory carries the library's
//! catenary points (rebuilt from the stored chord coordinates with the page's exaggeration
//! formula), the file's times, poses and tensions; `--path` and `--trajectory` of the same
//! trajectory give the same data; bad input exits with code 2.

use base64::Engine;
use nalgebra::Vector3;
use serde_json::Value;

use cdpr::cable::cable_solvers;
use cdpr::cable::{CableModel, CablePlane};
use cdpr::pipeline::{Pipeline, PipelineSettings};
use cdpr::{Pose, Robot, StraightIk};

/// Runs `cdpr view …` and returns the scene JSON of the page it wrote.
#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, temp, temp_arg};

fn view(args: &[&str], out: &str) -> Value {
    let mut all = vec!["view"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", out]);
    let o = cdpr(&all);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = std::fs::read_to_string(out).unwrap();
    let key = "id=\"cdpr-scene\">";
    let start = html.find(key).unwrap() + key.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

fn bytes(v: &Value) -> Vec<u8> {
    base64::engine::general_purpose::STANDARD
        .decode(v.as_str().unwrap())
        .unwrap()
}

fn f32s(v: &Value) -> Vec<f64> {
    bytes(v)
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64)
        .collect()
}

/// Checks every stored curve point of every node against the library's catenary through
/// the stored platform point for the stored tension, at exaggeration 1, and the
/// exaggeration formula `a + t c + s δ n̂` at s = 50 (the chord foot kept, the deviation
/// ×50). Returns the largest deviation from the chord seen, m.
fn check_curves(scene: &Value, robot: &Robot, model: CableModel) -> f64 {
    let (n, m) = (
        scene["nodes"].as_u64().unwrap() as usize,
        robot.cable_count(),
    );
    let k_pts = scene["curve_points"].as_u64().unwrap() as usize;
    let a = &scene["arrays"];
    let (end, curve, cable) = (f32s(&a["end_m"]), f32s(&a["curve"]), f32s(&a["cable"]));
    assert_eq!(end.len(), n * m * 3);
    assert_eq!(curve.len(), n * m * (k_pts - 2) * 2);
    assert_eq!(cable.len(), n * m * 7);
    let up = Vector3::z();
    let solvers = cable_solvers(robot, model);
    let mut worst = 0.0_f64;
    for j in 0..n {
        for i in 0..m {
            let anchor = robot.cables()[i].anchor_m;
            let e = 3 * (j * m + i);
            let mp = Vector3::new(end[e], end[e + 1], end[e + 2]);
            let tau = cable[7 * (j * m + i) + 3];
            // The library, for the stored platform point and tension.
            let plane = CablePlane::new(&anchor, &mp, robot.gravity_m_s2()).unwrap();
            let sol = solvers[i].solve_tension(plane.x_m, plane.z_m, tau);
            assert!(sol.status.is_converged());
            let lib: Vec<Vector3<f64>> = solvers[i]
                .curve_points(sol.h_n, sol.v_n, sol.length_m, k_pts)
                .iter()
                .map(|p| plane.to_base(p))
                .collect();
            let c = mp - anchor;
            let chat = c.normalize();
            let nhat = (up - chat * up.dot(&chat)).normalize();
            for (k, want) in lib.iter().enumerate().take(k_pts - 1).skip(1) {
                let at = 2 * ((k_pts - 2) * (j * m + i) + (k - 1));
                let (t, delta) = (curve[at], curve[at + 1]);
                let drawn = |s: f64| anchor + c * t + nhat * (s * delta);
                let err = (drawn(1.0) - want).norm();
                assert!(
                    err < 4e-6 * (1.0 + c.norm()),
                    "node {j} cable {i} point {k}: {err:e}"
                );
                let foot = anchor + c * ((want - anchor).dot(&c) / c.norm_squared());
                let scaled = foot + (want - foot) * 50.0;
                assert!((drawn(50.0) - scaled).norm() < 50.0 * 4e-6 * (1.0 + c.norm()));
                worst = worst.max((want - foot).norm());
            }
            // The stored deflection is the library's.
            let defl = cable[7 * (j * m + i) + 2];
            assert!((defl - sol.max_deflection_m).abs() <= 1e-6 * defl + 1e-9);
        }
    }
    worst
}

#[test]
fn pose_page_holds_the_library_catenary_of_the_ik() {
    let robot = cdpr::model::load_robot("tho8").unwrap();
    let pose = [0.3, 0.2, 1.2, 0.0, 0.0, 0.05];
    let out = temp_arg("pose.html");
    let scene = view(
        &["tho8", "--pose", "0.3,0.2,1.2,0,0,0.05", "--tension", "qpa"],
        &out,
    );
    assert_eq!(scene["format"], "cdpr-view/1");
    assert_eq!(scene["nodes"], 1);
    assert_eq!(scene["cable_model"], "catenary");
    assert_eq!(scene["labels"]["tension_method"], "qpa");
    assert!(scene["arrays"]["time_s"].is_null(), "one pose is untimed");
    assert_eq!(bytes(&scene["arrays"]["node_status"]), vec![0]);
    // The tensions are the IK's.
    let mut ik = Pipeline::new(
        &robot,
        PipelineSettings {
            cable: CableModel::Catenary,
            ..PipelineSettings::default()
        },
    );
    ik.solve(&robot, &pose);
    let cable = f32s(&scene["arrays"]["cable"]);
    for (i, c) in ik.cable_solutions().iter().enumerate() {
        assert!((cable[7 * i + 3] - c.tension_n).abs() < 1e-6 * c.tension_n);
        assert!((cable[7 * i] - c.length_m).abs() < 1e-6 * c.length_m);
        assert!((cable[7 * i + 4] - c.tension_anchor_n).abs() < 1e-6 * c.tension_anchor_n);
    }
    // The platform points are the straight IK's.
    let mut sk = StraightIk::new(&robot);
    sk.compute(&robot, &Pose::from_slice(&pose).unwrap())
        .unwrap();
    let end = f32s(&scene["arrays"]["end_m"]);
    for i in 0..8 {
        for d in 0..3 {
            assert!((end[3 * i + d] - sk.platform_point_m[i][d]).abs() < 1e-6);
        }
    }
    let worst = check_curves(&scene, &robot, CableModel::Catenary);
    assert!(worst > 1e-3, "tho8 cables sag by millimetres: {worst}");
}

#[test]
fn random_robot_file_pages_hold_the_library_catenary() {
    let mut rng = cdpr_testkit::Rng::new(22);
    let mut checked = 0;
    for k in 0..12 {
        if checked == 3 {
            break;
        }
        let robot = cdpr_testkit::random_robot(&mut rng, cdpr_testkit::RobotShape::Suspended, 8);
        let Some(pose) = cdpr_testkit::feasible_poses(&robot, &mut rng, 1, 2000).pop() else {
            continue;
        };
        let file = temp_arg(&format!("random{k}.toml"));
        std::fs::write(&file, robot.to_toml()).unwrap();
        let p = pose.to_array().map(|x| x.to_string()).join(",");
        let scene = view(
            &[
                &file,
                "--pose",
                &p,
                "--tension-ref",
                "mid",
                "--cable",
                "elastic-catenary",
            ],
            &temp_arg(&format!("random{k}.html")),
        );
        check_curves(&scene, &robot, CableModel::ElasticCatenary);
        checked += 1;
    }
    assert_eq!(checked, 3, "random robots with a feasible pose");
}

#[test]
fn trajectory_file_and_path_give_the_same_scene() {
    let robot = cdpr::model::load_robot("tho8").unwrap();
    let circle = [
        "--path", "circle", "--center", "0,0,1", "--radius", "1", "--nodes", "40",
    ];
    let jsonl = temp_arg("circle.jsonl");
    let mut args = vec!["trajectory", "tho8"];
    args.extend_from_slice(&circle);
    args.extend_from_slice(&["--cable", "catenary", "--format", "jsonl", "--out", &jsonl]);
    assert!(cdpr(&args).status.success());
    let from_file = view(&["tho8", "--trajectory", &jsonl], &temp_arg("file.html"));
    let mut args = vec!["tho8"];
    args.extend_from_slice(&circle);
    let from_path = view(&args, &temp_arg("path.html"));
    assert_eq!(from_file["nodes"], 40);
    for key in [
        "time_s",
        "pose",
        "end_m",
        "curve",
        "cable",
        "cable_status",
        "node_status",
    ] {
        assert_eq!(from_file["arrays"][key], from_path["arrays"][key], "{key}");
    }
    // Times, poses and tensions are the file's.
    let rows: Vec<Value> = std::fs::read_to_string(&jsonl)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let (time, pose, cable) = (
        f32s(&from_file["arrays"]["time_s"]),
        f32s(&from_file["arrays"]["pose"]),
        f32s(&from_file["arrays"]["cable"]),
    );
    for (j, r) in rows.iter().enumerate() {
        assert_eq!(time[j], r["t_s"].as_f64().unwrap() as f32 as f64);
        for q in 0..6 {
            assert_eq!(
                pose[6 * j + q],
                r["pose"][q].as_f64().unwrap() as f32 as f64
            );
        }
        for i in 0..8 {
            let t = r["tension_n"][i].as_f64().unwrap();
            assert_eq!(cable[7 * (8 * j + i) + 3], t as f32 as f64);
        }
    }
    check_curves(&from_file, &robot, CableModel::Catenary);
}

#[test]
fn ik_jsonl_rows_are_nodes_too() {
    let poses = temp_arg("poses.csv");
    std::fs::write(
        &poses,
        "x,y,z,rx,ry,rz\n0,0,1,0,0,0\n0.5,0,1.2,0,0,0.1\n9,9,9,0,0,0\n0,0,nan,0,0,0\n",
    )
    .unwrap();
    let jsonl = temp_arg("ik.jsonl");
    let o = cdpr(&[
        "ik", "tho8", "--poses", &poses, "--cable", "catenary", "--format", "jsonl",
    ]);
    assert!(o.status.success());
    std::fs::write(&jsonl, &o.stdout).unwrap();
    let scene = view(&["tho8", "--trajectory", &jsonl], &temp_arg("ik.html"));
    assert_eq!(scene["nodes"], 4);
    assert!(scene["arrays"]["time_s"].is_null());
    assert_eq!(scene["labels"]["tension_method"], "qpa");
    // The pose above the frame is infeasible, the NaN row an error (no cables in the
    // row): statuses, their messages kept, nothing dropped.
    assert_eq!(bytes(&scene["arrays"]["node_status"]), vec![0, 0, 1, 2]);
    assert_eq!(scene["messages"][0][0], 2);
    assert_eq!(scene["messages"][1][0], 3);
    assert!(scene["messages"][1][1]
        .as_str()
        .unwrap()
        .contains("not finite"));
}

fn fails_with_2(args: &[&str], says: &str) {
    let o = cdpr(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(says),
        "{args:?}: `{err}` does not say `{says}`"
    );
    assert!(!err.contains("panicked"));
}

#[test]
fn bad_input_exits_with_2() {
    let out = temp_arg("bad.html");
    let bad = |name: &str, text: &str| {
        let p = temp_arg(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let t8 = "[1,1,1,1,1,1,1,1]";
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["nosuchrobot".into(), "--pose".into(), "0,0,1,0,0,0".into()], "nosuchrobot"),
        (vec!["tho8".into()], "give --pose"),
        (vec!["tho8".into(), "--pose".into(), "0,0,1".into()], "--pose: expected 6"),
        (vec!["tho8".into(), "--pose".into(), "0,0,nan,0,0,0".into()], "--pose"),
        (vec!["tho8".into(), "--pose=0,0,1,0,0,0".into(), "--cable".into(), "rope".into()], "--cable"),
        (vec!["tho8".into(), "--pose=0,0,1,0,0,0".into(), "--cable".into(), "icspa:models/icspa.json".into()], "surrogate"),
        (vec!["tho8".into(), "--pose=0,0,1,0,0,0".into(), "--curve-points".into(), "2".into()], "curve points"),
        (vec!["tho8".into(), "--path".into(), "circle".into(), "--center".into(), "0,0,1".into()], "--radius"),
        (vec!["tho8".into(), "--trajectory".into(), temp_arg("missing.jsonl")], "missing.jsonl"),
        (vec!["tho8".into(), "--trajectory".into(), bad("empty.jsonl", "\n")], "no rows"),
        (vec!["tho8".into(), "--trajectory".into(), bad("garbage.jsonl", &format!("{{\"pose\":[0,0,1,0,0,0],\"tension_n\":{t8}}}\nnot json\n"))], "line 2"),
        (vec!["tho8".into(), "--trajectory".into(), bad("short.jsonl", "{\"pose\":[0,0,1],\"tension_n\":[1]}\n")], "`pose` has 3"),
        (vec!["tho8".into(), "--trajectory".into(), bad("count.jsonl", "{\"pose\":[0,0,1,0,0,0],\"tension_n\":[1,2]}\n")], "2 tensions, but robot `tho8` has 8"),
        (vec!["tho8".into(), "--trajectory".into(), bad("none.jsonl", "{\"pose\":[0,0,1,0,0,0]}\n")], "no tensions"),
        (vec!["tho8".into(), "--trajectory".into(), bad("status.jsonl", &format!("{{\"pose\":[0,0,1,0,0,0],\"tension_n\":{t8},\"status\":\"fine\"}}\n"))], "unknown status `fine`"),
        (vec!["tho8".into(), "--trajectory".into(), bad("time.jsonl", &format!("{{\"t_s\":1,\"pose\":[0,0,1,0,0,0],\"tension_n\":{t8}}}\n{{\"t_s\":0.5,\"pose\":[0,0,1,0,0,0],\"tension_n\":{t8}}}\n"))], "decreases"),
    ];
    for (args, says) in &cases {
        let mut all: Vec<&str> = vec!["view"];
        all.extend(args.iter().map(String::as_str));
        all.extend(["--out", &out]);
        fails_with_2(&all, says);
    }
    // --pose with --path conflict, and an unwritable --out.
    fails_with_2(
        &[
            "view",
            "tho8",
            "--pose=0,0,1,0,0,0",
            "--path",
            "line",
            "--out",
            &out,
        ],
        "cannot be used with",
    );
    fails_with_2(
        &[
            "view",
            "tho8",
            "--pose=0,0,1,0,0,0",
            "--out",
            "/nonexistent-dir/x.html",
        ],
        "--out",
    );
}

#[test]
fn help_lists_the_sources_and_the_output() {
    let o = cdpr(&["view", "--help"]);
    let text = String::from_utf8_lossy(&o.stdout);
    for s in [
        "--pose",
        "--trajectory",
        "--path",
        "--cable",
        "--tension",
        "--out",
        "--curve-points",
    ] {
        assert!(text.contains(s), "help lacks {s}");
    }
}

#[test]
fn experiment_report_embeds_the_large16_circle_view() {
    let out = temp("experiment");
    let o = cdpr(&[
        "experiment",
        "large16-circle",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = std::fs::read_to_string(out.join("large16-circle-view.html")).unwrap();
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    // The report holds the page itself, in an iframe's srcdoc (no file needed beside it).
    let srcdoc = format!("srcdoc=\"{}\"></iframe>", cdpr_view::page::escape(&page));
    assert!(
        report.contains(&srcdoc),
        "report.html embeds large16-circle-view.html"
    );
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("(large16-circle-view.html)"));
    // The view is the section's circle: 126 nodes of large16, QPA, catenary.
    let key = "id=\"cdpr-scene\">";
    let start = page.find(key).unwrap() + key.len();
    let end = start + page[start..].find("</script>").unwrap();
    let scene: Value = serde_json::from_str(&page[start..end]).unwrap();
    assert_eq!(scene["robot"], "large16");
    assert_eq!(scene["nodes"], 126);
    assert_eq!(scene["cable_model"], "catenary");
    assert_eq!(scene["labels"]["tension_method"], "qpa");
    assert_eq!(bytes(&scene["arrays"]["node_status"]), vec![0; 126]);
    let robot = cdpr::model::load_robot("large16").unwrap();
    let worst = check_curves(&scene, &robot, CableModel::Catenary);
    assert!(worst > 0.05, "large16 cables sag by centimetres: {worst}");
}

/// A robot with guide pulleys: the page carries each pulley and, per cable, the swivel and
/// tangent angle of the IK's solution over it — the wrap `r (π − φ)` the page shows and the
/// whole unstrained length are what `cdpr ik` reports for the same pose.
#[test]
fn pulley_robot_page_has_the_iks_wraps_and_lengths() {
    let robot = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/robots/tho8-pulleys.toml"
    );
    let pose = "0.3,0.2,1.2,0,0,0.05";
    let scene = view(&[robot, "--pose", pose], &temp_arg("pulleys.html"));
    let o = cdpr(&[
        "ik", robot, "--pose", pose, "--cable", "catenary", "--format", "json",
    ]);
    assert!(o.status.success());
    let ik: Value = serde_json::from_slice(&o.stdout).unwrap();
    let pulley = f32s(&scene["arrays"]["pulley"]);
    let cable = f32s(&scene["arrays"]["cable"]);
    assert_eq!(pulley.len(), 5 * 8);
    for i in 0..8 {
        let r = scene["cables"][i]["pulley"]["radius_m"].as_f64().unwrap();
        assert_eq!(r, 0.03);
        let wrap = r * (std::f64::consts::PI - pulley[5 * i + 3]);
        let want = &ik["cables"][i];
        assert!(
            (wrap - want["wrap_m"].as_f64().unwrap()).abs() < 1e-7,
            "cable {i}: wrap {wrap}"
        );
        let l0 = want["length_m"].as_f64().unwrap();
        assert!((cable[7 * i] - l0).abs() < 1e-6 * l0, "cable {i}: length");
    }
}
