//! `cdpr fk` on lengths with two stable rest poses (SPEC §7.2, issue #15.2): the first random
//! robot pose (the population of `crates/cdpr/tests/fk_any_start.rs`) whose sagging forward
//! problem the library reports `ambiguous` is `ambiguous` on the command line too, with the
//! library's other pose as `alternative_pose` (JSON) and an `also fits:` line (table).

use std::process::Command;

use cdpr::cable::CableModel;
use cdpr::kinematics::FkStatus;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{sagging_fk, Coupling, SagFkSettings};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr_testkit::{feasible_poses, random_robot_spec, Rng, RobotShape};

fn temp_file(name: &str, text: &str) -> String {
    cdpr_testkit::temp_file("fk-ambiguous", name, text)
        .to_str()
        .unwrap()
        .to_string()
}

fn fk(robot: &str, lengths: &str, format: &str) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_cdpr"))
        .args(["fk", robot, "--lengths", lengths, "--cable", "catenary"])
        .args(["--format", format])
        .output()
        .expect("run cdpr");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

#[test]
fn ambiguous_sagging_lengths_print_both_poses() {
    let settings = PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Qpa,
            reference: TensionReference::Min,
        },
        coupling: Coupling::Coupled,
        cable: CableModel::Catenary,
        ..PipelineSettings::default()
    };
    let mut rng = Rng::new(16);
    for k in 0..240 {
        let shape = if k % 3 == 2 {
            RobotShape::FullyConstrained
        } else {
            RobotShape::Suspended
        };
        let spec = random_robot_spec(&mut rng, shape, if k % 4 == 3 { 6 + k % 5 } else { 8 });
        let robot = cdpr::Robot::from_spec(spec.clone(), "r.toml").unwrap();
        let poses = feasible_poses(&robot, &mut rng, 8, 320);
        if robot.tension_min_n().iter().any(|&t| t < 1.0) {
            continue;
        }
        let mut ik = Pipeline::new(&robot, settings.clone());
        for pose in &poses {
            let r = ik.solve(&robot, &pose.to_array());
            if r.status != IkStatus::Ok {
                continue;
            }
            let lengths: Vec<f64> = r.cables.iter().map(|c| c.length_m).collect();
            let load = Load::default();
            let lib = sagging_fk(
                &robot,
                CableModel::Catenary,
                &lengths,
                &load,
                None,
                &SagFkSettings::default(),
            )
            .unwrap();
            if lib.status != FkStatus::Ambiguous {
                continue;
            }
            let file = temp_file("robot.toml", &spec.to_toml());
            let text: Vec<String> = lengths.iter().map(|l| format!("{l:?}")).collect();
            let text = text.join(",");
            let json: serde_json::Value = serde_json::from_str(&fk(&file, &text, "json")).unwrap();
            assert_eq!(json["status"], "ambiguous", "{json}");
            let array = |v: &serde_json::Value| -> Vec<f64> {
                v.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            };
            assert_eq!(array(&json["pose"]), lib.pose.to_array().to_vec());
            let other = lib.alternative.unwrap().to_array().to_vec();
            assert_eq!(array(&json["alternative_pose"]), other);
            let table = fk(&file, &text, "table");
            assert!(table.contains("status ambiguous"), "{table}");
            assert!(table.contains("also fits: pose ("), "{table}");
            return;
        }
    }
    panic!("no ambiguous sagging lengths among the random robots");
}
