//! Forward kinematics from the default start on real robot geometries (SPEC §7.2, issue
//! #15.2): the built-ins and the two imported published robots (CoGiRo, IPAnema 1) at random
//! wrench-feasible poses; the round trip ik → fk returns the pose to 1e-9 m with every cable
//! model (lengths from the coupled IK for the sagging ones, which leaves no model error).
//! The lengths of random robots (`fk_any_start.rs`) often have a second stable rest pose near
//! the first that the default search finds (`ambiguous`); these have none near. With spread
//! starts (`SagFkSettings::spread_starts`) the answer stays the same, and some lengths turn
//! out to have a second rest pose far off in orientation (counts in the test).

use cdpr::cable::CableModel;
use cdpr::kinematics::FkStatus;
use cdpr::model::{builtin_names, load_robot};
use cdpr::sag::{is_stable_equilibrium, sagging_fk, SagFkSettings};
use cdpr::statics::Load;
use cdpr::Robot;
use cdpr_testkit::{feasible_poses, pose_distance, sagging_cables_can_hang, Rng, RoundTripIk};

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
    let (mut total, mut exact, mut seconds) = (0, 0, 0);
    let mut tilts = Vec::new();
    for (name, robot) in robots() {
        let poses = feasible_poses(&robot, &mut rng, 60, 6000);
        for model in models {
            // A sagging cable cannot hang at 0 N (SPEC §7.1).
            if model.is_heavy() && !sagging_cables_can_hang(&robot) {
                continue;
            }
            let mut ik = RoundTripIk::new(&robot, model);
            let (mut n, mut ok, mut statuses) = (0, 0, std::collections::BTreeMap::new());
            let mut second = 0;
            for pose in &poses {
                let Some((_, lengths)) = ik.solve(&robot, pose) else {
                    continue;
                };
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
                // With spread starts: the same answer, `ambiguous` where they find another
                // stable rest pose.
                if model != CableModel::Straight {
                    let wide = SagFkSettings {
                        spread_starts: 16,
                        ..SagFkSettings::default()
                    };
                    let more = sagging_fk(&robot, model, &lengths, &load, None, &wide).unwrap();
                    assert_eq!(more.pose, fk.pose, "{name} {model}");
                    if let Some(other) = more.alternative().filter(|_| fk.alternative().is_none()) {
                        assert_eq!(more.status, FkStatus::Ambiguous);
                        let stable = is_stable_equilibrium(&robot, model, &lengths, &load, &other);
                        assert_eq!(stable, Some(true), "{name} {model}");
                        second += 1;
                        tilts.push(other.rotation().angle());
                    }
                }
            }
            let tilts_text: Vec<String> = tilts.iter().map(|t| format!("{t:.2}")).collect();
            tilts.clear();
            report.push(format!(
                "{name} {model}: {ok}/{n} {statuses:?}; spread starts: {second} with a second \
                 rest pose, tilted {}",
                tilts_text.join(" ")
            ));
            (total, exact, seconds) = (total + n, exact + ok, seconds + second);
        }
    }
    println!("{}", report.join("\n"));
    println!("{exact} of {total} exact");
    assert!(total >= 1000, "{total}");
    assert_eq!(exact, total, "{}", report.join("\n"));
    // Measured: 16 spread starts find a second stable rest pose for 1 of tho8's 60 catenary
    // poses, 8 of its elastic catenary ones (tilted 0.8–1.2 rad, poses near the top of the
    // workspace) and 4 of planar4's 60 elastic ones (upside down, 2.9–3.1 rad); none on the
    // others. The default search's answer is the IK pose for all.
    assert!(seconds >= 10, "{seconds}: {}", report.join("\n"));
}
