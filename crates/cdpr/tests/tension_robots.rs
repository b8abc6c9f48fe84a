//! Property tests on random robots and poses, and on every motion pattern: the tension
//! problems of real structure matrices (from `StraightIk`) and gravity wrenches (from
//! `statics`), every method cross-checked against microlp, clarabel and the SVD
//! pseudo-inverse (see `tension_common::cross_check`).

mod tension_common;

use cdpr::model::{CableDefaultsSpec, CableSpec, PlatformSpec, RobotSpec};
use cdpr::statics::Load;
use cdpr::Robot;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed, TestRunner};
use std::cell::RefCell;
use tension_common::{cross_check, robot_problem_with, Worst};

fn runner(cases: u32, file: &'static str) -> TestRunner {
    TestRunner::new(Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(file))),
        rng_seed: RngSeed::Fixed(0x7e45_2022),
        ..Config::default()
    })
}

fn spec(motion: &str, mass: f64, lo: f64, hi: f64, cables: Vec<([f64; 3], [f64; 3])>) -> RobotSpec {
    RobotSpec {
        name: "random".into(),
        motion: motion.into(),
        gravity_m_s2: None,
        winch: None,
        platform: PlatformSpec {
            mass_kg: mass,
            com_m: [0.0; 3],
            inertia_kg_m2: [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
        },
        cable: CableDefaultsSpec {
            diameter_m: Some(0.004),
            material: Some("steel".into()),
            tension_min_n: Some(lo),
            tension_max_n: Some(hi),
            ..CableDefaultsSpec::default()
        },
        cables: cables
            .into_iter()
            .map(|(anchor_m, attachment_m)| CableSpec {
                anchor_m,
                attachment_m,
                diameter_m: None,
                material: None,
                linear_density_kg_per_m: None,
                youngs_modulus_pa: None,
                tension_min_n: None,
                tension_max_n: None,
                pulley: None,
                length_offset_m: None,
            })
            .collect(),
    }
}

fn point3() -> impl Strategy<Value = [f64; 3]> + Clone {
    [-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64]
}

/// A random 6-DOF robot: 6..=12 cables, anchors anywhere in a 6 × 6 × 4 m frame (some pull
/// up, some down), attachments within ±0.3 m, a pose near the frame centre (±0.4 m,
/// ±0.15 rad), a platform of 10–100 kg, bounds 1–50 N to +100–2000 N, and a random extra
/// wrench of up to ±100 N / ±20 N·m.
fn random_spatial_case() -> impl Strategy<Value = (Robot, [f64; 6], Load)> {
    (
        prop::collection::vec((point3(), point3()), 6..=12),
        [-0.4..0.4f64, -0.4..0.4f64, -0.4..0.4f64],
        [-0.15..0.15f64, -0.15..0.15f64, -0.15..0.15f64],
        10.0..100.0f64,
        1.0..50.0f64,
        100.0..2000.0f64,
        [
            -100.0..100.0f64,
            -100.0..100.0,
            -100.0..100.0,
            -20.0..20.0,
            -20.0..20.0,
            -20.0..20.0,
        ],
    )
        .prop_filter_map("valid robot", |(cables, p, r, mass, lo, range, wrench)| {
            let cables = cables
                .into_iter()
                .map(|(a, b)| {
                    (
                        [3.0 * a[0], 3.0 * a[1], 2.0 + 2.0 * a[2]],
                        [0.3 * b[0], 0.3 * b[1], 0.3 * b[2]],
                    )
                })
                .collect();
            let robot =
                Robot::from_spec(spec("3R3T", mass, lo, lo + range, cables), "random").ok()?;
            let pose = [p[0], p[1], 2.0 + p[2], r[0], r[1], r[2]];
            Some((
                robot,
                pose,
                Load {
                    payload_kg: 0.0,
                    wrench,
                },
            ))
        })
}

#[test]
fn random_robots_agree_with_references() {
    let worst = RefCell::new(Worst::default());
    let result = runner(750, "proptest-regressions/tension_robots.txt").run(
        &random_spatial_case(),
        |(robot, pose, load)| {
            let Some(rp) = robot_problem_with(&robot, &pose, &load) else {
                return Ok(());
            };
            cross_check(&rp, &mut worst.borrow_mut()).map_err(TestCaseError::fail)?;
            Ok(())
        },
    );
    eprintln!("random robots: {:?}", worst.borrow());
    if let Err(e) = result {
        panic!("{e}");
    }
    assert!(worst.borrow().cases >= 600);
    assert!(worst.borrow().feasible >= 20 && worst.borrow().infeasible >= 20);
}

/// A robot of each motion pattern with the pose components it may move.
fn pattern_robots() -> Vec<(Robot, [(f64, f64); 6])> {
    let tho8 = cdpr::model::builtin("tho8").unwrap();
    let mut tho8_5 = tho8.spec().clone();
    tho8_5.motion = "2R3T".into();
    let tho8_5 = Robot::from_spec(tho8_5, "tho8-2R3T").unwrap();
    let planar_point = Robot::from_spec(
        spec(
            "2T",
            5.0,
            5.0,
            500.0,
            vec![
                ([-1.0, 0.0, 2.0], [0.0; 3]),
                ([1.0, 0.0, 2.0], [0.0; 3]),
                ([1.0, 0.0, 0.0], [0.0; 3]),
                ([-1.0, 0.0, 0.0], [0.0; 3]),
            ],
        ),
        "planar-point",
    )
    .unwrap();
    let z = (0.0, 0.0);
    // Ranges reach beyond the feasible workspaces so that both statuses are exercised.
    vec![
        // 3R3T, 8 cables.
        (
            tho8.clone(),
            [
                (-2.2, 2.2),
                (-2.2, 2.2),
                (0.3, 3.0),
                (-0.3, 0.3),
                (-0.3, 0.3),
                (-0.3, 0.3),
            ],
        ),
        // 2R3T: tho8 with the yaw row dropped (rz = 0).
        (
            tho8_5,
            [
                (-2.2, 2.2),
                (-2.2, 2.2),
                (0.3, 3.0),
                (-0.3, 0.3),
                (-0.3, 0.3),
                z,
            ],
        ),
        // 3T: camera4.
        (
            cdpr::model::builtin("camera4").unwrap(),
            [(-4.8, 4.8), (-4.8, 4.8), (0.5, 4.8), z, z, z],
        ),
        // 1R2T: planar4 (x, z, ry).
        (
            cdpr::model::builtin("planar4").unwrap(),
            [(-0.85, 0.85), z, (0.15, 1.85), z, (-0.6, 0.6), z],
        ),
        // 2T: a planar point with four cables.
        (planar_point, [(-0.95, 0.95), z, (0.05, 1.95), z, z, z]),
    ]
}

#[test]
fn every_motion_pattern_agrees_with_references() {
    for (robot, ranges) in pattern_robots() {
        let strategy = (
            prop::array::uniform6(0.0..1.0f64),
            0.0..100.0f64,
            prop::array::uniform3(-50.0..50.0f64),
        );
        let worst = RefCell::new(Worst::default());
        let result = runner(360, "proptest-regressions/tension_patterns.txt").run(
            &strategy,
            |(f, payload, force)| {
                let mut pose = [0.0; 6];
                for k in 0..6 {
                    pose[k] = ranges[k].0 + f[k] * (ranges[k].1 - ranges[k].0);
                }
                let load = Load {
                    payload_kg: payload,
                    wrench: [force[0], force[1], force[2], 0.0, 0.0, 0.0],
                };
                let rp = robot_problem_with(&robot, &pose, &load)
                    .ok_or_else(|| TestCaseError::fail("pose rejected"))?;
                assert_eq!(rp.a.nrows(), robot.motion().dof());
                cross_check(&rp, &mut worst.borrow_mut()).map_err(TestCaseError::fail)?;
                Ok(())
            },
        );
        eprintln!(
            "{} ({}): {:?}",
            robot.name(),
            robot.motion().name(),
            worst.borrow()
        );
        if let Err(e) = result {
            panic!("{} ({}): {e}", robot.name(), robot.motion().name());
        }
        let w = worst.borrow();
        assert!(w.feasible >= 10, "{}: too few feasible cases", robot.name());
    }
}
