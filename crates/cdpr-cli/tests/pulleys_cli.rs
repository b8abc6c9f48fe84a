//! Robots with guide pulleys from the command line (SPEC §7.3): `show` round trip, `ik`
//! output (`wrap_m` only when the robot has pulleys; CSV keeps its columns), bad pulleys exit
//! 2 naming the cable, `fk` inverting `ik`, and the other pipelines running on a pulley robot.

#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, example, stderr, stdout, temp_file};

#[test]
fn show_round_trips_pulleys() {
    for name in ["large16-pulleys.toml", "tho8-pulleys.toml"] {
        let o = cdpr(&["show", &example(name)]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stdout(&o).contains("radius_m"), "{}", stdout(&o));
        let p = temp_file(name, stdout(&o));
        let again = cdpr(&["show", p.to_str().unwrap()]);
        assert_eq!(stdout(&o), stdout(&again));
    }
}

#[test]
fn ik_reports_the_wrap_only_with_pulleys() {
    let robot = example("large16-pulleys.toml");
    let o = cdpr(&[
        "ik",
        &robot,
        "--pose",
        "1,0.5,2,0,0,0.05",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["status"], "ok");
    for c in v["cables"].as_array().unwrap() {
        let (chord, wrap, len) = (
            c["chord_m"].as_f64().unwrap(),
            c["wrap_m"].as_f64().unwrap(),
            c["length_m"].as_f64().unwrap(),
        );
        // Straight cables: the whole length is the free span plus the wrap.
        assert!(wrap > 0.0 && wrap < 0.075 * std::f64::consts::PI);
        assert!((len - chord - wrap).abs() < 1e-12, "{c}");
    }
    // Without pulleys: no wrap_m anywhere.
    let o = cdpr(&[
        "ik",
        "large16",
        "--pose",
        "1,0.5,2,0,0,0.05",
        "--format",
        "json",
    ]);
    assert!(!stdout(&o).contains("wrap_m"));
    // CSV: the column is there for every row, also for a row that failed.
    let poses = temp_file(
        "poses.csv",
        "x,y,z,rx,ry,rz\n1,0.5,2,0,0,0\n1,0.5,nan,0,0,0\n",
    );
    let o = cdpr(&[
        "ik",
        &robot,
        "--poses",
        poses.to_str().unwrap(),
        "--format",
        "csv",
        "--cable",
        "catenary",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(header.contains(&"wrap_m"));
    for line in lines {
        assert_eq!(line.split(',').count(), header.len(), "{line}");
    }
    let o = cdpr(&[
        "ik",
        "large16",
        "--poses",
        poses.to_str().unwrap(),
        "--format",
        "csv",
    ]);
    assert!(!stdout(&o).lines().next().unwrap().contains("wrap_m"));
}

#[test]
fn bad_pulleys_exit_2_naming_the_cable() {
    let text = std::fs::read_to_string(example("tho8-pulleys.toml")).unwrap();
    for (from, to, needle) in [
        (
            "radius_m = 0.03",
            "radius_m = -0.03",
            "cables[0].pulley.radius_m",
        ),
        (
            "axis = [0.525588, 0.473029, -0.707107]",
            "axis = [0.0, 0.0, 0.0]",
            "cables[0].pulley.axis",
        ),
        ("radius_m = 0.03", "radius_m = 40.0", "inside the pulley"),
    ] {
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text, "{from}");
        let p = temp_file("bad-pulley.toml", &bad);
        let o = cdpr(&["ik", p.to_str().unwrap(), "--pose", "0,0,1,0,0,0"]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{}", stderr(&o));
    }
    // A pose that puts a platform point inside a pulley is a row error naming the cable.
    let o = cdpr(&[
        "ik",
        &example("tho8-pulleys.toml"),
        "--pose",
        "-2.22007,-2.52770,3.8,0,0,0",
        "--format",
        "json",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["status"], "error", "{v}");
    assert!(
        v["message"].as_str().unwrap().contains("inside its pulley"),
        "{v}"
    );
}

#[test]
fn fk_inverts_ik_over_pulleys() {
    let robot = example("tho8-pulleys.toml");
    for cable in ["straight", "elastic-catenary"] {
        let o = cdpr(&[
            "ik",
            &robot,
            "--pose",
            "0.3,-0.2,1.2,0,0,0.02",
            "--format",
            "json",
            "--cable",
            cable,
            "--coupling",
            "coupled",
        ]);
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert_eq!(v["status"], "ok", "{v}");
        let lengths: Vec<String> = v["cables"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| format!("{:?}", c["length_m"].as_f64().unwrap()))
            .collect();
        let o = cdpr(&[
            "fk",
            &robot,
            "--lengths",
            &lengths.join(","),
            "--cable",
            cable,
            "--guess",
            "0.2,-0.1,1.1,0,0,0",
            "--format",
            "json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let f: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let pose: Vec<f64> = f["pose"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        for (a, b) in pose.iter().zip([0.3, -0.2, 1.2, 0.0, 0.0, 0.02]) {
            assert!((a - b).abs() < 1e-8, "{cable}: {pose:?}");
        }
    }
}
