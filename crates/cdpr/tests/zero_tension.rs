//! SPEC §7.1, issue #15 item 1: robots whose model sets `tension_min_n = 0`.
//!
//! Straight and elastic cables at exactly 0 N are slack but have a length (the chord), so
//! every pose whose tension distribution is feasible is `ok`; a sagging cable (catenary,
//! elastic catenary, surrogates) cannot hang at 0 N, so such a pose is `infeasible` with a
//! message naming the cable and the reason. No tension solution ever reaches a cable model
//! as `invalid_input`. Checked on random robots (cdpr-testkit) and on a hand-made one, for
//! every tension method and cable model, decoupled and coupled.

use cdpr::cable::{CableModel, CableParams, CableSolver, CableStatus, TensionBatch};
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::Coupling;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings, TensionStatus};
use cdpr::{Pose, Robot, RobotSpec};
use cdpr_testkit::{feasible_poses, random_pose, random_robot_spec, Rng, RobotShape};

/// `spec` with every cable's minimum tension set to 0 N.
fn zero_min(mut spec: RobotSpec) -> Robot {
    spec.cable.tension_min_n = Some(0.0);
    for c in &mut spec.cables {
        c.tension_min_n = None;
    }
    Robot::from_spec(spec, "zero-min.toml").expect("valid robot")
}

/// tho8 with `tension_min_n = 0` (the hand-made robot of the issue).
fn tho8_zero() -> Robot {
    zero_min(cdpr::model::builtin("tho8").unwrap().spec().clone())
}

fn tension_settings() -> Vec<TensionSettings> {
    let mut out: Vec<TensionSettings> = TensionMethod::ALL
        .into_iter()
        .map(|method| TensionSettings {
            method,
            reference: TensionReference::Min,
        })
        .collect();
    out.push(TensionSettings {
        method: TensionMethod::Qpa,
        reference: TensionReference::Mid,
    });
    out
}

#[test]
fn cable_models_at_zero_tension() {
    let (x, z): (f64, f64) = (3.0, -2.5);
    let chord = (x * x + z * z).sqrt();
    let params = CableParams::steel(0.004, 9.81);
    let mut batch = TensionBatch::default();
    for model in CableModel::ALL {
        let solver = CableSolver::new(model, params);
        let sol = solver.solve_tension(x, z, 0.0);
        // The lockstep batch gives the same answer as the scalar solve.
        let mut out = [solver.forward(1.0, 0.5, 2.0)];
        batch.solve_cold(&[solver], &[(x, z, 0.0)], &mut out);
        assert_eq!(out[0].status, sol.status, "{model:?}");
        assert_eq!(out[0].length_m.to_bits(), sol.length_m.to_bits());
        assert_eq!(solver.holds_zero_tension(), !model.is_heavy());
        if model.is_heavy() {
            assert_eq!(sol.status, CableStatus::Infeasible, "{model:?}");
            assert!(
                sol.length_m.is_nan() && sol.h_n.is_nan(),
                "no stale numbers"
            );
            assert_eq!(sol.chord_m, chord);
        } else {
            assert_eq!(sol.status, CableStatus::Converged, "{model:?}");
            assert_eq!(
                sol.length_m, chord,
                "slack at the edge: as long as the chord"
            );
            assert_eq!(sol.arc_length_m, chord);
            assert_eq!((sol.h_n, sol.v_n, sol.tension_n), (0.0, 0.0, 0.0));
            assert_eq!(sol.elongation_m, 0.0);
            assert_eq!(sol.sag_correction_m, 0.0);
        }
        // Negative tensions are still invalid.
        assert_eq!(
            solver.solve_tension(x, z, -1e-12).status,
            CableStatus::InvalidInput
        );
    }
    // No weight (zero gravity): a catenary is a straight cable and holds 0 N.
    let weightless = CableSolver::new(CableModel::Catenary, CableParams::new(0.0, None));
    assert!(weightless.holds_zero_tension());
    assert!(weightless.solve_tension(x, z, 0.0).status.is_converged());
}

/// Checks one robot over `poses`; returns (poses with a cable at 0 N, ok poses) summed over
/// the settings.
fn check_robot(robot: &Robot, poses: &[Pose]) -> (usize, usize) {
    let (mut zero_poses, mut ok_poses) = (0, 0);
    let tmin = robot.tension_min_n();
    let tmax = robot.tension_max_n();
    for tension in tension_settings() {
        for cable in CableModel::ALL {
            for coupling in [Coupling::Decoupled, Coupling::Coupled] {
                if coupling == Coupling::Coupled && !cable.is_heavy() {
                    continue;
                }
                let settings = PipelineSettings {
                    tension: tension.clone(),
                    cable,
                    coupling,
                    ..PipelineSettings::default()
                };
                let mut ik = Pipeline::new(robot, settings);
                for pose in poses {
                    let r = ik.solve(robot, &pose.to_array());
                    let what = format!(
                        "{} {} {} pose {:?}: {:?}",
                        tension.method.name(),
                        cable.name(),
                        coupling.name(),
                        pose.to_array(),
                        r.message
                    );
                    let msg = r.message.clone().unwrap_or_default();
                    assert!(!msg.contains("invalid_input"), "{what}");
                    assert_ne!(r.status, IkStatus::Error, "{what}");
                    let sol = ik.tension_solution();
                    if coupling == Coupling::Decoupled {
                        if sol.status != TensionStatus::Feasible {
                            assert_eq!(r.status, IkStatus::Infeasible, "{what}");
                            continue;
                        }
                        // A feasible distribution is within the bounds exactly.
                        for (i, &t) in sol.tensions_n.iter().enumerate() {
                            assert!(t >= tmin[i] && t <= tmax[i], "{what}: cable {i} {t}");
                        }
                    }
                    let zero = sol.tensions_n.iter().position(|&t| t == 0.0);
                    if r.status == IkStatus::Ok {
                        ok_poses += 1;
                    }
                    match (cable.is_heavy(), zero) {
                        (false, z) => {
                            assert_eq!(r.status, IkStatus::Ok, "{what}");
                            zero_poses += z.is_some() as usize;
                            // A cable at 0 N is as long as its chord.
                            for (c, &t) in r.cables.iter().zip(&sol.tensions_n) {
                                if t == 0.0 {
                                    // (The report's chord is the 3-D distance; the cable
                                    // model's is its plane's √(x² + z²): equal to round-off.)
                                    let d = (c.length_m - c.chord_m).abs();
                                    assert!(d <= 1e-14 * c.chord_m, "{what}: {d:e}");
                                    assert_eq!(c.tension_n, 0.0);
                                }
                                assert!(c.length_m.is_finite(), "{what}");
                            }
                        }
                        (true, Some(i)) if coupling == Coupling::Decoupled => {
                            zero_poses += 1;
                            assert_eq!(r.status, IkStatus::Infeasible, "{what}");
                            assert!(msg.starts_with(&format!("cable {i}: ")), "{what}");
                            assert!(msg.contains("tension_min_n > 0"), "{what}");
                        }
                        (true, _) => {
                            if r.status == IkStatus::Ok {
                                assert!(r.cables.iter().all(|c| c.tension_n > 0.0), "{what}");
                            }
                        }
                    }
                }
            }
        }
    }
    (zero_poses, ok_poses)
}

#[test]
fn hand_made_robot_with_zero_minimum_tension() {
    let robot = tho8_zero();
    let mut rng = Rng::new(15);
    let poses: Vec<Pose> = (0..40)
        .map(|_| {
            let mut q = random_pose(&robot, &mut rng).to_array();
            // tho8's workspace: the central part of the frame.
            q[0] *= 0.4;
            q[1] *= 0.4;
            q[2] = 0.6 + q[2].clamp(0.0, 1.0);
            Pose::from_slice(&q).unwrap()
        })
        .collect();
    let (zero, ok) = check_robot(&robot, &poses);
    // DSA puts cables at 0 N on most poses: the case of the issue.
    assert!(zero > 40, "{zero} poses with a cable at 0 N");
    assert!(ok > 200, "{ok} ok poses");
    // The pose: dsa + straight was `infeasible` with `invalid_input`.
    let settings = PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Dsa,
            reference: TensionReference::Min,
        },
        ..PipelineSettings::default()
    };
    let r = Pipeline::new(&robot, settings).solve(&robot, &[0.3, 0.2, 1.2, 0.0, 0.0, 0.0]);
    assert_eq!(r.status, IkStatus::Ok, "{:?}", r.message);
    assert!(r.cables.iter().any(|c| c.tension_n == 0.0));
    // A surrogate is a sagging model too.
    let icspa = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/icspa.json");
    let surrogate = cdpr::surrogate::SagPredictor::load(icspa).unwrap();
    let settings = PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Dsa,
            reference: TensionReference::Min,
        },
        cable: CableModel::Catenary,
        surrogate: Some(std::sync::Arc::new(surrogate)),
        ..PipelineSettings::default()
    };
    let r = Pipeline::new(&robot, settings).solve(&robot, &[0.3, 0.2, 1.2, 0.0, 0.0, 0.0]);
    assert_eq!(r.status, IkStatus::Infeasible);
    let msg = r.message.unwrap();
    assert!(msg.starts_with("cable 6: icspa model: "), "{msg}");
    assert!(msg.contains("tension_min_n > 0"), "{msg}");
}

#[test]
fn random_robots_with_zero_minimum_tension() {
    let mut rng = Rng::new(2024);
    let (mut robots, mut zero_total) = (0, 0);
    for k in 0..40 {
        if robots == 6 {
            break;
        }
        let shape = if k % 2 == 0 {
            RobotShape::Suspended
        } else {
            RobotShape::FullyConstrained
        };
        let m = [6, 7, 8][k % 3];
        let robot = zero_min(random_robot_spec(&mut rng, shape, m));
        let poses = feasible_poses(&robot, &mut rng, 8, 400);
        if poses.is_empty() {
            continue;
        }
        robots += 1;
        zero_total += check_robot(&robot, &poses).0;
    }
    assert_eq!(robots, 6, "not enough random robots with feasible poses");
    assert!(zero_total > 0, "no pose put a cable at 0 N");
}

/// Cables over guide pulleys (SPEC §7.3) at exactly 0 N: straight and elastic ones are slack
/// and the pose `ok` (the pulley's closed form takes τ = 0), sagging ones `infeasible` with
/// the reason — on tho8 with pulleys and `tension_min_n = 0`, decoupled and coupled.
#[test]
fn pulleyed_cables_at_zero_tension() {
    let text = include_str!("../../../examples/robots/tho8-pulleys.toml");
    let robot = zero_min(
        Robot::from_toml(text, "tho8-pulleys.toml")
            .unwrap()
            .spec()
            .clone(),
    );
    assert!(robot.has_pulleys());
    let mut rng = Rng::new(77);
    let poses = feasible_poses(&robot, &mut rng, 40, 4000);
    assert!(poses.len() >= 20);
    let mut zeros = 0;
    for model in CableModel::ALL {
        for coupling in [Coupling::Decoupled, Coupling::Coupled] {
            let settings = PipelineSettings {
                tension: TensionSettings {
                    method: TensionMethod::Dsa,
                    reference: TensionReference::Min,
                },
                cable: model,
                coupling,
                ..PipelineSettings::default()
            };
            let mut pipeline = Pipeline::new(&robot, settings);
            for p in &poses {
                let r = pipeline.solve(&robot, &p.to_array());
                let at_zero = r.cables.iter().filter(|c| c.tension_n == 0.0).count();
                if model.is_heavy() {
                    if at_zero > 0 || r.status != IkStatus::Ok {
                        assert_eq!(r.status, IkStatus::Infeasible, "{model} {coupling}: {r:?}");
                        assert!(
                            r.message.as_deref().unwrap_or("").contains("cable"),
                            "{r:?}"
                        );
                    }
                } else {
                    assert_eq!(
                        r.status,
                        IkStatus::Ok,
                        "{model} {coupling}: {:?}",
                        r.message
                    );
                    zeros += at_zero;
                    for c in r.cables.iter().filter(|c| c.tension_n == 0.0) {
                        // Slack: the whole length is the wrap plus the free span.
                        let wrap = c.wrap_m.unwrap();
                        assert!((c.length_m - (wrap + c.chord_m)).abs() < 1e-9, "{c:?}");
                    }
                }
            }
        }
    }
    assert!(zeros > 20, "{zeros} cables at 0 N");
}
