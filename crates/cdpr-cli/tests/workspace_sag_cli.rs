//! `cdpr workspace … --cable catenary|elastic-catenary`: the coupled sag model decides WFW,
//! the CSV gains a `feasible_straight` column and the summary counts the changed points.

use std::path::PathBuf;

#[path = "support/cli.rs"]
mod cli;
use cli::{cdpr, temp};

fn rows(path: &PathBuf) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

/// The number before `needle` in `text` (e.g. "17 points change").
fn count_before(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} in {text}"));
    text[..at]
        .split_whitespace()
        .last()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn catenary_workspace_reports_the_difference_to_straight_cables() {
    let out = temp("sag.csv");
    // large16 along y = 0 at z = 0.5 m across the WFW boundary near x = 5.96 m (5 mm steps)
    let o = cdpr(&[
        "workspace",
        "large16",
        "--criterion",
        "wfw",
        "--grid",
        "5.8:6.1:61,0:0:1,0.5:0.5:1",
        "--cable",
        "catenary",
        "--out",
        out.to_str().unwrap(),
    ]);
    let s = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(s.contains("cable catenary"), "{s}");
    assert!(s.contains("coupled sag IK (qpa)"), "{s}");
    let r = rows(&out);
    assert_eq!(
        r[0],
        [
            "x",
            "y",
            "z",
            "rx",
            "ry",
            "rz",
            "feasible",
            "margin",
            "feasible_straight"
        ]
    );
    assert_eq!(r.len(), 1 + 61);
    let only_straight = r[1..]
        .iter()
        .filter(|v| v[8] == "true" && v[6] == "false")
        .count();
    let only_sag = r[1..]
        .iter()
        .filter(|v| v[6] == "true" && v[8] == "false")
        .count();
    assert_eq!(count_before(&s, "points change"), only_straight + only_sag);
    assert_eq!(
        count_before(&s, "feasible only with straight"),
        only_straight
    );
    assert_eq!(count_before(&s, "only with sagging"), only_sag);
    assert!(only_sag > 0, "sag moves this boundary outwards: {s}");
    for v in &r[1..] {
        let m: f64 = v[7].parse().unwrap();
        if v[6] == "true" {
            assert!(m >= 0.0, "tension slack of a feasible point: {v:?}");
        } else {
            assert_eq!(m, f64::NEG_INFINITY, "{v:?}");
        }
    }
}

#[test]
fn dsa_and_a_wrench_box_work_with_elastic_catenary() {
    let out = temp("box.csv");
    let plot = temp("box.png");
    let o = cdpr(&[
        "workspace",
        "tho8",
        "--criterion",
        "wfw",
        "--grid=-1:1:3,-1:1:3,1:2:2",
        "--cable",
        "elastic-catenary",
        "--tension",
        "dsa",
        "--wrench-box",
        "10,10,10,0,0,0",
        "--out",
        out.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    let s = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(s.contains("coupled sag IK (dsa)"), "{s}");
    assert!(s.contains("points change"), "{s}");
    let r = rows(&out);
    assert_eq!(r.len(), 1 + 18);
    // the centre of tho8 holds ±10 N with sagging cables too
    assert!(r[1..]
        .iter()
        .any(|v| v[0] == "0" && v[1] == "0" && v[6] == "true"));
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
}

#[test]
fn sagging_flags_are_checked() {
    let o = temp("bad.csv");
    let o = o.to_str().unwrap();
    for (args, needle) in [
        (
            vec!["--criterion", "wcw", "--cable", "catenary"],
            "wfw only",
        ),
        (vec!["--criterion", "wfw", "--tension", "qpa"], "sagging"),
        (vec!["--criterion", "wfw", "--cable", "elastic"], "elastic"),
        (
            vec![
                "--criterion",
                "wfw",
                "--cable",
                "catenary",
                "--tension",
                "cf",
            ],
            "cf",
        ),
    ] {
        let full = [
            &[
                "workspace",
                "tho8",
                "--grid",
                "0:1:2,0:0:1,1:1:1",
                "--out",
                o,
            ][..],
            &args[..],
        ]
        .concat();
        let r = cdpr(&full);
        assert_eq!(r.status.code(), Some(2), "{full:?}");
        let e = String::from_utf8_lossy(&r.stderr);
        assert!(e.contains(needle), "{full:?}: {e}");
    }
}

/// The status of every pose row of a `cdpr ik --format csv` output (one line per cable).
fn ik_statuses(csv: &str) -> Vec<String> {
    let mut statuses: Vec<String> = Vec::new();
    for line in csv.lines().skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        let row: usize = v[0].parse().unwrap();
        if row == statuses.len() {
            statuses.push(v[7].to_string());
        } else {
            assert_eq!(statuses[row], v[7], "one status per row: {line}");
        }
    }
    statuses
}

/// #19.1: the workspace decides through the same pipeline as `cdpr ik --coupling coupled`,
/// so on the workspace's grid every reachable pose is `ok` in `ik` and every unreachable one
/// `infeasible` (both tension methods, both sagging models, two robots, grids across the
/// boundary and up to the ceiling where the DSA fixed point used to fail).
#[test]
fn coupled_ik_agrees_with_the_sagging_workspace_on_its_grid() {
    let cases = [
        ("tho8", "--grid=-2.4:2.4:9,-2.4:2.4:9,0.5:2.5:3"),
        ("large16", "--grid=-6.4:6.4:9,-6.4:6.4:9,0.5:7:3"),
        ("large16", "--grid=5.8:6.1:31,0:0:1,0.5:0.5:1"),
    ];
    for (robot, grid) in cases {
        for method in ["qpa", "dsa"] {
            for model in ["catenary", "elastic-catenary"] {
                let ws = temp(&format!("agree-{robot}-{method}-{model}.csv"));
                let o = cdpr(&[
                    "workspace",
                    robot,
                    "--criterion",
                    "wfw",
                    grid,
                    "--cable",
                    model,
                    "--tension",
                    method,
                    "--out",
                    ws.to_str().unwrap(),
                ]);
                assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
                let r = rows(&ws);
                let poses = temp(&format!("agree-{robot}-{method}-{model}-poses.csv"));
                let text: String = std::iter::once("x,y,z,rx,ry,rz\n".to_string())
                    .chain(r[1..].iter().map(|v| v[..6].join(",") + "\n"))
                    .collect();
                std::fs::write(&poses, text).unwrap();
                let o = cdpr(&[
                    "ik",
                    robot,
                    "--poses",
                    poses.to_str().unwrap(),
                    "--format",
                    "csv",
                    "--coupling",
                    "coupled",
                    "--cable",
                    model,
                    "--tension",
                    method,
                ]);
                assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
                let statuses = ik_statuses(&String::from_utf8_lossy(&o.stdout));
                assert_eq!(statuses.len(), r.len() - 1);
                let mut reachable = 0;
                for (v, status) in r[1..].iter().zip(&statuses) {
                    let feasible = v[6] == "true";
                    reachable += feasible as usize;
                    let expected = if feasible { "ok" } else { "infeasible" };
                    assert_eq!(status, expected, "{robot} {method} {model} at {v:?}");
                }
                assert!(
                    reachable > 0 && reachable < statuses.len(),
                    "the grid crosses the boundary: {robot} {grid} {reachable}"
                );
            }
        }
    }
}
