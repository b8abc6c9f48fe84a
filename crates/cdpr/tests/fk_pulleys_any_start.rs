//! The sagging forward kinematics from the default start on random robots with guide pulleys
//! (SPEC §7.2 and §7.3, issue #15.2): robots of `cdpr_testkit` (anchors around a box, random
//! attachments) with a random pulley at every anchor (`PulleyAxes::Mixed`: vertical or tilted
//! swivel axes per cable), random wrench-feasible poses. Lengths from the IK (coupled for the
//! catenary models, which leaves no model error; the decoupled IK is exact for the massless
//! elastic model), then the FK of those lengths with no guess, counted as exact (`converged`
//! within 1e-9 m), `ambiguous` with the IK pose one of its two stable equilibria (the other
//! checked to be one), `converged` elsewhere, other statuses. IK poses that are unstable
//! equilibria of their own lengths are skipped (no forward solve should return them).

use std::collections::BTreeMap;

use cdpr::cable::CableModel;
use cdpr::kinematics::FkStatus;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{is_stable_equilibrium, sagging_fk, Coupling, SagFkSettings};
use cdpr::statics::Load;
use cdpr::stiffness::{StiffnessSettings, StiffnessSolver, StiffnessStatus};
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::{Pose, Robot};
use cdpr_testkit::{
    feasible_poses, pose_distance, random_robot_spec, with_random_pulleys, PulleyAxes, Rng,
    RobotShape,
};

/// Random pulley robots of both shapes with up to `per` feasible poses each.
fn cases(seed: u64, robots: usize, per: usize) -> Vec<(Robot, Vec<Pose>)> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    for k in 0..robots {
        let shape = if k % 3 == 2 {
            RobotShape::FullyConstrained
        } else {
            RobotShape::Suspended
        };
        let m = if k % 4 == 3 { 6 + k % 3 } else { 8 };
        let spec = random_robot_spec(&mut rng, shape, m);
        let spec = with_random_pulleys(&spec, &mut rng, PulleyAxes::Mixed);
        let robot = Robot::from_spec(spec, "random.toml").expect("valid pulley robot");
        let poses = feasible_poses(&robot, &mut rng, per, 40 * per);
        if !poses.is_empty() {
            out.push((robot, poses));
        }
    }
    out
}

/// The population's seed: 17, or `CDPR_FK_SEED` for the held-out runs quoted below
/// (`CDPR_FK_SEED=18 cargo test --release -p cdpr --test fk_pulleys_any_start -- --nocapture`).
fn seed() -> u64 {
    std::env::var("CDPR_FK_SEED").map_or(17, |s| s.parse().expect("CDPR_FK_SEED: a number"))
}

/// Round-trip counts of one model (module docs).
#[derive(Debug, Default)]
struct Counts {
    poses: usize,
    exact: usize,
    ambiguous: usize,
    elsewhere: usize,
    other: usize,
    unstable_skipped: usize,
}

/// The round trip ik → fk (no guess) of `model` over the random pulley robots.
fn round_trips(model: CableModel) -> Counts {
    let mut n = Counts::default();
    let mut statuses = BTreeMap::new();
    let settings = PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Qpa,
            reference: TensionReference::Min,
        },
        cable: model,
        coupling: if model.is_heavy() {
            Coupling::Coupled
        } else {
            Coupling::Decoupled
        },
        ..PipelineSettings::default()
    };
    let load = Load::default();
    for (robot, poses) in cases(seed(), 120, 6) {
        // A sagging cable cannot hang at 0 N (SPEC §7.1).
        if model.is_heavy() && robot.tension_min_n().iter().any(|&t| t < 1.0) {
            continue;
        }
        let mut ik = Pipeline::new(&robot, settings.clone());
        let mut stiffness = StiffnessSolver::new(
            &robot,
            StiffnessSettings {
                pipeline: settings.clone(),
                wrench: None,
            },
        );
        for pose in &poses {
            let r = ik.solve(&robot, &pose.to_array());
            if r.status != IkStatus::Ok {
                continue;
            }
            let lengths: Vec<f64> = r.cables.iter().map(|c| c.length_m).collect();
            let stable = is_stable_equilibrium(&robot, model, &lengths, &load, pose);
            // The stability over pulleys agrees with the tangent stiffness (`cdpr stiffness`).
            let k = stiffness.solve(&robot, &pose.to_array()).status;
            if matches!(k, StiffnessStatus::Ok | StiffnessStatus::Unstable) {
                let agree = stable == Some(k == StiffnessStatus::Ok);
                assert!(
                    agree,
                    "{model}: {stable:?} vs {k:?} at {:?}",
                    pose.to_array()
                );
            }
            if stable != Some(true) {
                n.unstable_skipped += 1;
                continue;
            }
            let s = SagFkSettings::default();
            let fk = sagging_fk(&robot, model, &lengths, &load, None, &s).unwrap();
            *statuses.entry(fk.status.name()).or_insert(0) += 1;
            n.poses += 1;
            let err = pose_distance(&fk.pose, pose);
            match fk.status {
                FkStatus::Converged if err <= 1e-9 => n.exact += 1,
                FkStatus::Converged => {
                    n.elsewhere += 1;
                    println!(
                        "{model}: converged {err:.3e} m away from {:?}",
                        pose.to_array()
                    );
                }
                FkStatus::Ambiguous => {
                    assert!(!fk.alternatives.is_empty(), "ambiguous carries the others");
                    for other in &fk.alternatives {
                        assert!(pose_distance(other, &fk.pose) > 1e-6);
                        for p in [&fk.pose, other] {
                            let stable = is_stable_equilibrium(&robot, model, &lengths, &load, p);
                            assert_eq!(stable, Some(true), "{model}: {:?}", p.to_array());
                        }
                        // From the other pose as the guess, the FK stays there.
                        let at = sagging_fk(&robot, model, &lengths, &load, Some(other), &s);
                        let at = at.unwrap();
                        // (`singular` where the lengths pin it down less than
                        // `indeterminate_m`, as in fk_any_start.rs.)
                        let stays = matches!(at.status, FkStatus::Converged | FkStatus::Singular);
                        assert!(stays, "{model}: {:?}", at.status);
                        assert!(pose_distance(&at.pose, other) <= 1e-9, "{:?}", at.pose);
                    }
                    let other = (fk.alternatives.iter())
                        .fold(f64::INFINITY, |d, a| d.min(pose_distance(a, pose)));
                    if err.min(other) <= 1e-9 {
                        n.ambiguous += 1;
                    } else {
                        n.other += 1;
                    }
                }
                _ => {
                    n.other += 1;
                    println!(
                        "{model}: {} {err:.3e} m from {:?}",
                        fk.status.name(),
                        pose.to_array()
                    );
                }
            }
        }
    }
    println!("{model}: {n:?}; statuses {statuses:?}");
    n
}

/// `exact + ambiguous` (the pose returned, alone or as one of two) over the poses.
fn returned(n: &Counts) -> f64 {
    (n.exact + n.ambiguous) as f64 / n.poses as f64
}

// Measured (seed 17, 120 robots, 6 poses each). Before the search (the eliminating method
// from the straight fit alone): elastic 228 poses, 197 exact / 0 ambiguous / 14 converged
// elsewhere / 17 other; catenary 155: 77 / 0 / 5 / 73; elastic catenary 102: 89 / 0 / 5 / 8.

#[test]
fn elastic_fk_over_pulleys_from_the_default_start() {
    let n = round_trips(CableModel::Elastic);
    assert!(n.poses >= 200, "{n:?}");
    // 147 exact, 80 ambiguous, 1 other: soft massless cables can hold the platform at a
    // second stable pose (tilted, some cables slack), found by the mirror-tilt starts.
    // Held-out seeds 18 / 19: 181 / 60 / 1 / 0 and 203 / 76 / 0 / 1.
    assert!(returned(&n) >= 0.99, "{n:?}");
    assert_eq!(n.elsewhere, 0, "{n:?}");
}

#[test]
fn catenary_fk_over_pulleys_from_the_default_start() {
    let n = round_trips(CableModel::Catenary);
    assert!(n.poses >= 140, "{n:?}");
    // 129 exact, 24 ambiguous, 2 other. The second rest poses are stable equilibria (checked
    // above), most with some cable below its `tension_min_n`, found by the starts around
    // rest poses of heavily sagging cables and by the rest search of the stiffening cables'
    // first stage (`rest_search.rs`). Before that search (the stiffening ladders alone): 143
    // / 3 / 0 / 9; held-out seeds 18 / 19: 156 / 4 / 2 / 31 and 133 / 2 / 1 / 18, now 163 /
    // 20 / 1 / 9 and 135 / 14 / 0 / 5 (seed 18's one converged elsewhere: two rest poses
    // 5.5 cm apart at a sag w·c/τ of 0.1, below the heavy-sag starts' 0.25). Before the
    // stiffening cables (`over_pulleys.rs`): 91 exact, 64 other — nearly taut inextensible
    // catenaries (w·L/τ of 1e-5 to 1e-2), whose lengths fit only a sliver of poses where
    // every cable can be evaluated.
    assert!(returned(&n) >= 0.98, "{n:?}");
    assert_eq!(n.elsewhere, 0, "{n:?}");
}

#[test]
fn elastic_catenary_fk_over_pulleys_from_the_default_start() {
    let n = round_trips(CableModel::ElasticCatenary);
    assert!(n.poses >= 90, "{n:?}");
    // 66 exact, 36 ambiguous, none other (before the starts around rest poses of heavily
    // sagging cables: 70 / 32 / 0 / 0). Held-out seeds 18 / 19: 91 / 42 / 0 / 2 and
    // 80 / 34 / 0 / 1 (before: 96 / 35 / 1 / 3 and 83 / 31 / 0 / 1).
    assert!(returned(&n) >= 0.99, "{n:?}");
    assert_eq!(n.elsewhere, 0, "{n:?}");
}

/// Spread starts (`SagFkSettings::spread_starts`) over pulleys: the default search's answer
/// stays; a second rest pose they add is a stable equilibrium and makes it `ambiguous`.
#[test]
fn spread_starts_over_pulleys_keep_the_answer() {
    let settings = PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Qpa,
            reference: TensionReference::Min,
        },
        cable: CableModel::Elastic,
        ..PipelineSettings::default()
    };
    let load = Load::default();
    let (mut n, mut second) = (0, 0);
    for (robot, poses) in cases(17, 40, 3) {
        let mut ik = Pipeline::new(&robot, settings.clone());
        for pose in &poses {
            let r = ik.solve(&robot, &pose.to_array());
            if r.status != IkStatus::Ok {
                continue;
            }
            let lengths: Vec<f64> = r.cables.iter().map(|c| c.length_m).collect();
            let model = CableModel::Elastic;
            let s = SagFkSettings::default();
            let fk = sagging_fk(&robot, model, &lengths, &load, None, &s).unwrap();
            let wide = SagFkSettings {
                spread_starts: 8,
                ..s
            };
            let more = sagging_fk(&robot, model, &lengths, &load, None, &wide).unwrap();
            n += 1;
            if matches!(fk.status, FkStatus::Converged | FkStatus::Ambiguous) {
                assert_eq!(more.pose, fk.pose);
            }
            if let Some(other) = more.alternative().filter(|_| fk.alternative().is_none()) {
                assert_eq!(more.status, FkStatus::Ambiguous);
                let stable = is_stable_equilibrium(&robot, model, &lengths, &load, &other);
                assert_eq!(stable, Some(true), "{:?}", other.to_array());
                second += 1;
            }
        }
    }
    // Measured: 34 poses, 3 with a second rest pose from the spread starts.
    println!("{n} poses, {second} with a second rest pose from the spread starts");
    assert!(n >= 25, "{n}");
}
