//! Forward kinematics from the default start on real robot geometries (SPEC §7.2, issue
//! #15.2): the built-ins and the two imported published robots (CoGiRo, IPAnema 1) at random
//! wrench-feasible poses; the round trip ik → fk returns the pose to 1e-9 m with every cable
//! model (lengths from the coupled IK for the sagging ones, which leaves no model error).
//! Random robots (`fk_any_start.rs`) have lengths with two stable rest poses; these do not.

use cdpr::cable::CableModel;
use cdpr::kinematics::FkStatus;
use cdpr::model::{builtin_names, load_robot};
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{is_stable_equilibrium, sagging_fk, Coupling, SagFkSettings};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::Robot;
use cdpr_testkit::{feasible_poses, pose_distance, Rng};

fn robots() -> Vec<(String, Robot)> {
    let mut out: Vec<(String, Robot)> = (builtin_names().into_iter())
        .map(|n| (n.to_string(), load_robot(n).unwrap()))
        .collect();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/robots");
    for name in ["cogiro", "ipanema1"] {
        let path = format!("{dir}/{name}.toml");
        out.push((name.to_string(), load_robot(&path).unwrap()));
    }
    out
}

#[test]
fn fk_from_the_default_start_finds_the_pose_on_real_robots() {
    let mut rng = Rng::new(7);
    let models = [
        CableModel::Straight,
        CableModel::Elastic,
        CableModel::Catenary,
        CableModel::ElasticCatenary,
    ];
    let mut report = Vec::new();
    let (mut total, mut exact) = (0, 0);
    for (name, robot) in robots() {
        let poses = feasible_poses(&robot, &mut rng, 60, 6000);
        for model in models {
            // A sagging cable cannot hang at 0 N (SPEC §7.1).
            if model.is_heavy() && robot.tension_min_n().iter().any(|&t| t < 1.0) {
                continue;
            }
            let settings = PipelineSettings {
                tension: TensionSettings {
                    method: TensionMethod::Qpa,
                    reference: TensionReference::Min,
                },
                cable: model,
                coupling: Coupling::Coupled,
                ..PipelineSettings::default()
            };
            let mut ik = Pipeline::new(&robot, settings);
            let (mut n, mut ok, mut statuses) = (0, 0, std::collections::BTreeMap::new());
            for pose in &poses {
                let r = ik.solve(&robot, &pose.to_array());
                if r.status != IkStatus::Ok {
                    continue;
                }
                let lengths: Vec<f64> = r.cables.iter().map(|c| c.length_m).collect();
                let load = Load::default();
                if model != CableModel::Straight
                    && is_stable_equilibrium(&robot, model, &lengths, &load, pose) != Some(true)
                {
                    continue;
                }
                let fk = sagging_fk(
                    &robot,
                    model,
                    &lengths,
                    &load,
                    None,
                    &SagFkSettings::default(),
                )
                .unwrap();
                n += 1;
                let hit = fk.status == FkStatus::Converged && pose_distance(&fk.pose, pose) <= 1e-9;
                ok += usize::from(hit);
                if !hit {
                    *statuses.entry(fk.status.name()).or_insert(0) += 1;
                }
            }
            report.push(format!("{name} {model}: {ok}/{n} {statuses:?}"));
            (total, exact) = (total + n, exact + ok);
        }
    }
    println!("{}", report.join("\n"));
    println!("{exact} of {total} exact");
    assert!(total >= 1000, "{total}");
    assert_eq!(exact, total, "{}", report.join("\n"));
}
