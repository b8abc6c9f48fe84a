//! `cdpr fk` on lengths with two stable rest poses (SPEC §7.2, issue #15.2): the first random
//! robot pose (the population of `crates/cdpr/tests/fk_any_start.rs`) whose sagging forward
//! problem the library reports `ambiguous` is `ambiguous` on the command line too, with the
//! library's other poses as `alternative_poses` (the first also as `alternative_pose`, JSON)
//! and one `also fits:` line each (table); and
//! `--spread-starts` reports a second rest pose that the default search does not find.

use std::process::Command;

use cdpr::cable::CableModel;
use cdpr::kinematics::FkStatus;
use cdpr::sag::{is_stable_equilibrium, sagging_fk, SagFkSettings, SagFkSolution};
use cdpr::statics::Load;
use cdpr::Robot;
use cdpr_testkit::{fk_population, sagging_cables_can_hang, RoundTripIk};

fn temp_file(name: &str, text: &str) -> String {
    cdpr_testkit::temp_file("fk-ambiguous", name, text)
        .to_str()
        .unwrap()
        .to_string()
}

fn fk(robot: &str, lengths: &str, format: &str, extra: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args(["fk", robot, "--lengths", lengths, "--cable", "catenary"])
        .args(["--format", format])
        .args(extra)
        .output()
        .expect("run cdpr");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// The robot written to `name` in the test's folder, and the lengths as `--lengths` text.
fn cli_inputs(name: &str, robot: &Robot, lengths: &[f64]) -> (String, String) {
    let text: Vec<String> = lengths.iter().map(|l| format!("{l:?}")).collect();
    (temp_file(name, &robot.to_toml()), text.join(","))
}

fn array(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The first robot and coupled-IK catenary lengths of the population where `pick` holds.
fn first_case(pick: impl Fn(&Robot, &[f64]) -> bool) -> Option<(Robot, Vec<f64>)> {
    for (robot, poses) in fk_population(16, 240, 8) {
        if !sagging_cables_can_hang(&robot) {
            continue;
        }
        let mut ik = RoundTripIk::new(&robot, CableModel::Catenary);
        for pose in &poses {
            let Some((_, lengths)) = ik.solve(&robot, pose) else {
                continue;
            };
            if pick(&robot, &lengths) {
                return Some((robot, lengths));
            }
        }
    }
    None
}

fn catenary_fk(robot: &Robot, lengths: &[f64], spread_starts: usize) -> SagFkSolution {
    let settings = SagFkSettings {
        spread_starts,
        ..SagFkSettings::default()
    };
    let load = Load::default();
    sagging_fk(robot, CableModel::Catenary, lengths, &load, None, &settings).unwrap()
}

#[test]
fn ambiguous_sagging_lengths_print_both_poses() {
    let ambiguous = |r: &Robot, l: &[f64]| catenary_fk(r, l, 0).status == FkStatus::Ambiguous;
    let (robot, lengths) =
        first_case(ambiguous).expect("no ambiguous sagging lengths among the random robots");
    let lib = catenary_fk(&robot, &lengths, 0);
    let (file, text) = cli_inputs("robot.toml", &robot, &lengths);
    let json: serde_json::Value = serde_json::from_str(&fk(&file, &text, "json", &[])).unwrap();
    assert_eq!(json["status"], "ambiguous", "{json}");
    assert_eq!(array(&json["pose"]), lib.pose.to_array().to_vec());
    let other = lib.alternative().unwrap().to_array().to_vec();
    assert_eq!(array(&json["alternative_pose"]), other);
    // Every other rest pose, the first one `alternative_pose`.
    let all = json["alternative_poses"]
        .as_array()
        .expect("alternative_poses");
    assert_eq!(all.len(), lib.alternatives.len());
    for (printed, p) in all.iter().zip(&lib.alternatives) {
        assert_eq!(array(printed), p.to_array().to_vec());
    }
    let table = fk(&file, &text, "table", &[]);
    assert!(table.contains("status ambiguous"), "{table}");
    let also = table.matches("also fits: pose (").count();
    assert_eq!(also, lib.alternatives.len(), "{table}");
}

/// `--spread-starts N`: lengths whose default search ends `converged` but which have a
/// second rest pose that the spread starts find are `ambiguous`, as in the library.
#[test]
fn spread_starts_report_a_rest_pose_the_default_search_misses() {
    let missed = |r: &Robot, l: &[f64]| {
        catenary_fk(r, l, 0).status == FkStatus::Converged
            && catenary_fk(r, l, 16).status == FkStatus::Ambiguous
    };
    let (robot, lengths) = first_case(missed).expect("no such lengths among the random robots");
    let lib = catenary_fk(&robot, &lengths, 16);
    let (file, text) = cli_inputs("spread.toml", &robot, &lengths);
    let plain: serde_json::Value = serde_json::from_str(&fk(&file, &text, "json", &[])).unwrap();
    assert_eq!(plain["status"], "converged", "{plain}");
    let spread = ["--spread-starts", "16"];
    let json: serde_json::Value = serde_json::from_str(&fk(&file, &text, "json", &spread)).unwrap();
    assert_eq!(json["status"], "ambiguous", "{json}");
    // The default search's pose stays the answer; the other is a stable rest pose.
    assert_eq!(json["pose"], plain["pose"]);
    let other = lib.alternative().unwrap();
    assert_eq!(array(&json["alternative_pose"]), other.to_array().to_vec());
    let load = Load::default();
    let stable = is_stable_equilibrium(&robot, CableModel::Catenary, &lengths, &load, &other);
    assert_eq!(stable, Some(true));
}
