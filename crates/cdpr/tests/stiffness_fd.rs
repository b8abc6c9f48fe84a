//! The tangent stiffness against two independent references (SPEC §7.5, issue 17 item 2):
//!
//! 1. central differences of the equilibrium residual at fixed `L0` (every cable re-solved
//!    for its length at the displaced platform point, rotations `exp([h e_j]×) R`) — the
//!    definition `K = −∂(w_cables + w_load)/∂x`, valid at any pose, decoupled IK included;
//! 2. the displacement the sagging forward problem ([`sagging_fk`]) gives under small extra
//!    wrenches `±δw` along each pattern row: `K⁻¹` column by column — the physical meaning
//!    `K δx = δw`, at equilibria (coupled sag IK, massless elastic cables).
//!
//! On the four built-in robots (3R3T, 1R2T, 3T) and on random robots from `cdpr-testkit`
//! (suspended and fully constrained, offset centres of mass).

mod stiffness_common;

use cdpr::cable::CableModel;
use cdpr::kinematics::FkStatus;
use cdpr::model::builtin;
use cdpr::sag::stiffness::pose_increment;
use cdpr::sag::{sagging_fk, Coupling, SagFkSettings};
use cdpr::statics::Load;
use cdpr::{Pose, Robot};
use cdpr_testkit::{feasible_poses, random_robot, Rng, RobotShape};
use nalgebra::DMatrix;
use stiffness_common::{fd_step, fd_stiffness, k_matrix, rel, settings, solve};

const MODELS: [CableModel; 3] = [
    CableModel::Elastic,
    CableModel::Catenary,
    CableModel::ElasticCatenary,
];

fn builtin_cases() -> Vec<(Robot, Pose)> {
    let cases: [(&str, [f64; 6]); 7] = [
        ("tho8", [0.1, -0.2, 1.0, 0.01, 0.02, -0.03]),
        ("tho8", [0.5, 0.3, 1.4, 0.0, 0.0, 0.05]),
        ("tho8", [-0.8, 0.6, 0.8, 0.03, -0.02, 0.0]),
        ("large16", [1.0, 2.0, 3.0, 0.02, 0.0, 0.0]),
        ("large16", [-3.0, 1.0, 5.0, 0.0, 0.03, 0.01]),
        ("planar4", [0.1, 0.0, 1.1, 0.0, 0.05, 0.0]),
        ("camera4", [1.0, -1.0, 2.0, 0.0, 0.0, 0.0]),
    ];
    cases
        .iter()
        .map(|(n, p)| (builtin(n).unwrap(), Pose::from_slice(p).unwrap()))
        .collect()
}

/// `K⁻¹` from the sagging forward problem: column `a` = the displacement under `±ε e_a`
/// (central differences, Richardson-extrapolated from `ε` and `ε/2`), `ε` chosen for a
/// displacement of about `target` m.
fn fk_compliance(
    robot: &Robot,
    model: CableModel,
    lengths: &[f64],
    load: &Load,
    pose: &Pose,
    k: &DMatrix<f64>,
    target: f64,
) -> DMatrix<f64> {
    let rows = robot.motion().rows();
    let n = rows.len();
    let mut c = DMatrix::zeros(n, n);
    for a in 0..n {
        let eps = target * k[(a, a)].abs();
        let displaced = |dw: f64| {
            let mut l = *load;
            l.wrench[rows[a]] += dw;
            let s = sagging_fk(
                robot,
                model,
                lengths,
                &l,
                Some(pose),
                &SagFkSettings::default(),
            )
            .unwrap();
            assert_eq!(s.status, FkStatus::Converged, "{} {:?}", robot.name(), pose);
            pose_increment(pose, &s.pose)
        };
        let central = |e: f64| (displaced(e) - displaced(-e)) / (2.0 * e);
        let d = (central(0.5 * eps) * 4.0 - central(eps)) / 3.0;
        for (b, &rb) in rows.iter().enumerate() {
            c[(b, a)] = d[rb];
        }
    }
    c
}

#[test]
fn matches_central_differences_of_the_residual_on_builtin_robots() {
    let mut worst = 0.0f64;
    let mut count = 0;
    for (robot, pose) in builtin_cases() {
        for model in MODELS {
            for coupling in [Coupling::Coupled, Coupling::Decoupled] {
                let s = settings(model, coupling, Load::default());
                let case = solve(&robot, &s, &pose)
                    .unwrap_or_else(|| panic!("{} {:?} {}", robot.name(), pose, model.name()));
                let k = k_matrix(&case.report);
                let h = fd_step(model, &case);
                let fd = fd_stiffness(&robot, model, &case.lengths, &s.pipeline.load, &pose, h);
                let e = rel(&k, &fd);
                assert!(
                    e < 1e-6,
                    "{} {:?} {} {}: ‖K − K_fd‖/‖K_fd‖ = {e:.2e}\nK = {k:.4e}\nfd = {fd:.4e}",
                    robot.name(),
                    pose.to_array(),
                    model.name(),
                    coupling.name()
                );
                worst = worst.max(e);
                count += 1;
            }
        }
    }
    assert_eq!(count, 42);
    eprintln!("built-in robots, residual FD: worst relative difference {worst:.2e}");
}

#[test]
fn inverse_is_the_sagging_fk_displacement_under_small_wrenches_on_builtin_robots() {
    let (mut worst, mut skipped, mut tested) = (0.0f64, 0, 0);
    for (robot, pose) in builtin_cases() {
        for model in MODELS {
            for load in [
                Load::default(),
                Load {
                    payload_kg: 10.0,
                    wrench: [8.0, -5.0, 0.0, 0.0, 0.0, 0.0],
                },
            ] {
                let s = settings(model, Coupling::Coupled, load);
                let case = solve(&robot, &s, &pose).unwrap();
                // A taut inextensible catenary is linear only over a fraction of its slack
                // (planar4: 1.3e-7 m), below what the forward problem resolves (~1e-12 m
                // against 1e-8 m displacements): the residual differences cover it.
                let target = match model {
                    CableModel::Catenary => (0.05 * case.min_sag_m).min(2e-6),
                    _ => 2e-6,
                };
                if target < 1e-7 {
                    skipped += 1;
                    continue;
                }
                let (k, lengths) = (k_matrix(&case.report), case.lengths);
                let c = k.clone().try_inverse().unwrap();
                let c_fk = fk_compliance(&robot, model, &lengths, &load, &pose, &k, target);
                let e = rel(&c_fk, &c);
                assert!(
                    e < 1e-5,
                    "{} {:?} {}: ‖C_fk − K⁻¹‖/‖K⁻¹‖ = {e:.2e}",
                    robot.name(),
                    pose.to_array(),
                    model.name()
                );
                worst = worst.max(e);
                tested += 1;
            }
        }
    }
    assert_eq!((tested, skipped), (40, 2));
    eprintln!(
        "built-in robots, FK displacement: {tested} cases, worst relative difference {worst:.2e}"
    );
}

#[test]
fn random_robots_match_both_references() {
    let mut rng = Rng::new(1717);
    let (mut tested, mut worst_fd, mut worst_fk) = (0, 0.0f64, 0.0f64);
    for r in 0..12 {
        let shape = if r % 2 == 0 {
            RobotShape::Suspended
        } else {
            RobotShape::FullyConstrained
        };
        let robot = random_robot(&mut rng, shape, 8);
        for pose in feasible_poses(&robot, &mut rng, 2, 2000) {
            for model in [CableModel::Elastic, CableModel::ElasticCatenary] {
                let s = settings(model, Coupling::Coupled, Load::default());
                // A sagging cable cannot hang at τ_min = 0 (SPEC §7.1): such poses are
                // infeasible for the sagging model and skipped.
                let Some(case) = solve(&robot, &s, &pose) else {
                    continue;
                };
                // A cable at τ = 0 (τ_min = 0, massless) is at the slack boundary: its
                // stiffness is one-sided (taut when stretched, none when shortened), so
                // differences across it mix the two; K counts it as slack.
                if case.min_tension_n < 5.0 {
                    continue;
                }
                let (k, lengths, rep) = (k_matrix(&case.report), &case.lengths, &case.report);
                let fd = fd_stiffness(&robot, model, lengths, &s.pipeline.load, &pose, 1e-7);
                let e = rel(&k, &fd);
                assert!(
                    e < 1e-6,
                    "random robot {r} {:?} {}: {e:.2e}",
                    pose.to_array(),
                    model.name()
                );
                worst_fd = worst_fd.max(e);
                if rep.status == cdpr::stiffness::StiffnessStatus::Ok {
                    let c = k.clone().try_inverse().unwrap();
                    let c_fk =
                        fk_compliance(&robot, model, lengths, &s.pipeline.load, &pose, &k, 2e-6);
                    let e = rel(&c_fk, &c);
                    assert!(
                        e < 1e-5,
                        "random robot {r} {:?} {}: FK {e:.2e}",
                        pose.to_array(),
                        model.name()
                    );
                    worst_fk = worst_fk.max(e);
                }
                tested += 1;
            }
        }
    }
    assert!(tested >= 10, "only {tested} random poses tested");
    eprintln!(
        "random robots: {tested} poses, worst residual-FD {worst_fd:.2e}, worst FK {worst_fk:.2e}"
    );
}

/// Cables over guide pulleys (SPEC §7.3): `K⁻¹` against the displacement the sagging forward
/// problem over the pulleys gives under small wrenches (the coupled IK's lengths include the
/// wrap; the free span starts at the moving tangent point).
#[test]
fn pulley_robots_match_the_sagging_fk_displacement() {
    let robots = [
        (
            include_str!("../../../examples/robots/tho8-pulleys.toml"),
            [0.2, -0.3, 1.1, 0.01, -0.02, 0.03],
        ),
        (
            include_str!("../../../examples/robots/large16-pulleys.toml"),
            [1.0, 2.0, 3.0, 0.02, 0.0, 0.0],
        ),
    ];
    let mut worst = 0.0f64;
    for (text, p) in robots {
        let robot = Robot::from_toml(text, "pulleys.toml").unwrap();
        assert!(robot.has_pulleys());
        let pose = Pose::from_slice(&p).unwrap();
        for model in [CableModel::Elastic, CableModel::ElasticCatenary] {
            let load = Load::default();
            let s = settings(model, Coupling::Coupled, load);
            let case = solve(&robot, &s, &pose)
                .unwrap_or_else(|| panic!("{} {}", robot.name(), model.name()));
            let k = k_matrix(&case.report);
            let c = k.clone().try_inverse().unwrap();
            let c_fk = fk_compliance(&robot, model, &case.lengths, &load, &pose, &k, 2e-6);
            let e = rel(&c_fk, &c);
            assert!(
                e < 1e-5,
                "{} {}: ‖C_fk − K⁻¹‖/‖K⁻¹‖ = {e:.2e}\nK⁻¹ = {c:.4e}\nC_fk = {c_fk:.4e}",
                robot.name(),
                model.name()
            );
            worst = worst.max(e);
        }
    }
    eprintln!("pulley robots, FK displacement: worst relative difference {worst:.2e}");
}
