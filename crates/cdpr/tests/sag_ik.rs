//! Robot-level sag: decoupled IK keeps the straight tensions; coupled IK reaches equilibrium
//! with the catenary end forces (≤ 1e-9 N); sagging FK of the coupled lengths returns the pose
//! (≤ 1e-9 m); everything tends to the straight cable as the cable weight → 0.

use cdpr::cable::CableModel;
use cdpr::kinematics::FkStatus;
use cdpr::model::builtin;
use cdpr::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{sagging_fk, CoupledSettings, Coupling, SagFkSettings};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::{Pose, Robot};
use proptest::prelude::*;

fn settings(
    method: TensionMethod,
    reference: TensionReference,
    cable: CableModel,
    coupling: Coupling,
) -> PipelineSettings {
    PipelineSettings {
        tension: TensionSettings { method, reference },
        cable,
        coupling,
        coupled: CoupledSettings::default(),
        warm_start: false,
        load: Load::default(),
        surrogate: None,
    }
}

fn solve(robot: &Robot, s: PipelineSettings, pose: [f64; 6]) -> IkReport {
    Pipeline::new(robot, s).solve(robot, &pose)
}

/// A pose in the central region of each spatial built-in, from unit samples.
fn pose_in(robot: &Robot, s: [f64; 6]) -> [f64; 6] {
    let (half, z0, z1, ang) = match robot.name() {
        "tho8" => (1.2, 0.6, 1.6, 0.06),
        "large16" => (4.0, 1.0, 4.0, 0.05),
        _ => unreachable!(),
    };
    [
        half * (2.0 * s[0] - 1.0),
        half * (2.0 * s[1] - 1.0),
        z0 + (z1 - z0) * s[2],
        ang * (2.0 * s[3] - 1.0),
        ang * (2.0 * s[4] - 1.0),
        ang * (2.0 * s[5] - 1.0),
    ]
}

const METHODS: [(TensionMethod, bool); 3] = [
    (TensionMethod::Dsa, false),
    (TensionMethod::Qpa, false),
    (TensionMethod::Qpa, true),
];

fn reference(mid: bool) -> TensionReference {
    if mid {
        TensionReference::Mid
    } else {
        TensionReference::Min
    }
}

#[test]
fn decoupled_keeps_straight_tensions() {
    let robot = builtin("tho8").unwrap();
    let pose = [0.3, -0.4, 1.2, 0.02, -0.01, 0.03];
    for (m, mid) in METHODS {
        let straight = solve(
            &robot,
            settings(m, reference(mid), CableModel::Straight, Coupling::Decoupled),
            pose,
        );
        for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
            let sag = solve(
                &robot,
                settings(m, reference(mid), model, Coupling::Decoupled),
                pose,
            );
            assert_eq!(sag.status, IkStatus::Ok);
            for (a, b) in straight.cables.iter().zip(&sag.cables) {
                assert_eq!(a.tension_n, b.tension_n);
                assert_eq!(a.chord_m, b.chord_m);
                assert!(b.sag_correction_m > 0.0);
            }
            // The catenary end forces are not along u_i: a residual is left.
            assert!(
                sag.equilibrium_residual > 1e-3,
                "{}",
                sag.equilibrium_residual
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn coupled_reaches_equilibrium_and_fk_returns_the_pose(
        big in any::<bool>(),
        which in 0usize..3,
        elastic in any::<bool>(),
        s in prop::array::uniform6(0.0f64..1.0),
    ) {
        let robot = builtin(if big { "large16" } else { "tho8" }).unwrap();
        let (m, mid) = METHODS[which];
        let model = if elastic { CableModel::ElasticCatenary } else { CableModel::Catenary };
        let pose = pose_in(&robot, s);
        let r = solve(&robot, settings(m, reference(mid), model, Coupling::Coupled), pose);
        prop_assume!(r.status == IkStatus::Ok);
        prop_assert!(r.equilibrium_residual <= 1e-9, "residual {}", r.equilibrium_residual);
        for c in &r.cables {
            prop_assert!(c.tension_n >= robot.cables()[c.index].props.tension_min_n - 1e-9);
            prop_assert!(c.tension_n <= robot.cables()[c.index].props.tension_max_n + 1e-9);
        }
        let lengths: Vec<f64> = r.cables.iter().map(|c| c.length_m).collect();
        let fk = sagging_fk(&robot, model, &lengths, &Load::default(), None, &SagFkSettings::default()).unwrap();
        prop_assert_eq!(fk.status, FkStatus::Converged);
        let err = fk.pose.to_array().iter().zip(pose).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        prop_assert!(err <= 1e-9, "FK(coupled IK(x)) error {} m at {:?}", err, pose);
    }
}

#[test]
fn coupled_tends_to_straight_as_weight_vanishes() {
    let text = builtin("tho8")
        .unwrap()
        .to_toml()
        .replace("material = \"steel\"", "linear_density_kg_per_m = 1e-9");
    let light = Robot::from_toml(&text, "light").unwrap();
    let pose = [0.2, 0.1, 1.0, 0.0, 0.01, -0.02];
    let s = solve(
        &light,
        settings(
            TensionMethod::Qpa,
            TensionReference::Min,
            CableModel::Straight,
            Coupling::Decoupled,
        ),
        pose,
    );
    let c = solve(
        &light,
        settings(
            TensionMethod::Qpa,
            TensionReference::Min,
            CableModel::Catenary,
            Coupling::Coupled,
        ),
        pose,
    );
    assert_eq!(c.status, IkStatus::Ok);
    for (a, b) in s.cables.iter().zip(&c.cables) {
        assert!(
            (a.tension_n - b.tension_n).abs() < 1e-6,
            "{} vs {}",
            a.tension_n,
            b.tension_n
        );
        assert!((a.length_m - b.length_m).abs() < 1e-9);
    }
}

#[test]
fn coupled_moves_tensions_away_from_decoupled_on_large_robot() {
    let robot = builtin("large16").unwrap();
    let pose = [2.0, 1.0, 2.0, 0.0, 0.0, 0.05];
    let d = solve(
        &robot,
        settings(
            TensionMethod::Qpa,
            TensionReference::Min,
            CableModel::Catenary,
            Coupling::Decoupled,
        ),
        pose,
    );
    let c = solve(
        &robot,
        settings(
            TensionMethod::Qpa,
            TensionReference::Min,
            CableModel::Catenary,
            Coupling::Coupled,
        ),
        pose,
    );
    assert_eq!(c.status, IkStatus::Ok);
    assert!(c.equilibrium_residual <= 1e-9);
    assert!(
        d.equilibrium_residual > 1.0,
        "decoupled residual {}",
        d.equilibrium_residual
    );
    let diff = d
        .cables
        .iter()
        .zip(&c.cables)
        .map(|(a, b)| (a.tension_n - b.tension_n).abs())
        .fold(0.0, f64::max);
    assert!(diff > 0.1, "tensions should change: {diff}");
}

#[test]
fn sagging_fk_for_every_model() {
    let robot = builtin("tho8").unwrap();
    let pose = [0.4, 0.3, 1.1, 0.01, 0.0, 0.02];
    for model in [
        CableModel::Elastic,
        CableModel::Catenary,
        CableModel::ElasticCatenary,
    ] {
        let r = solve(
            &robot,
            settings(
                TensionMethod::Qpa,
                TensionReference::Min,
                model,
                Coupling::Coupled,
            ),
            pose,
        );
        assert_eq!(r.status, IkStatus::Ok, "{model:?}: {:?}", r.message);
        let lengths: Vec<f64> = r.cables.iter().map(|c| c.length_m).collect();
        let fk = sagging_fk(
            &robot,
            model,
            &lengths,
            &Load::default(),
            None,
            &SagFkSettings::default(),
        )
        .unwrap();
        assert_eq!(fk.status, FkStatus::Converged, "{model:?}");
        for (a, b) in fk.pose.to_array().iter().zip(pose) {
            assert!((a - b).abs() < 1e-9, "{model:?}: {:?}", fk.pose);
        }
        for (c, t) in fk.cables.iter().zip(&r.cables) {
            assert!(
                (c.tension_n - t.tension_n).abs() < 1e-5,
                "{model:?} tension {} vs {}",
                c.tension_n,
                t.tension_n
            );
        }
    }
    // Straight: the geometric forward kinematics.
    let r = solve(
        &robot,
        settings(
            TensionMethod::Qpa,
            TensionReference::Min,
            CableModel::Straight,
            Coupling::Decoupled,
        ),
        pose,
    );
    let lengths: Vec<f64> = r.cables.iter().map(|c| c.length_m).collect();
    let fk = sagging_fk(
        &robot,
        CableModel::Straight,
        &lengths,
        &Load::default(),
        None,
        &SagFkSettings::default(),
    )
    .unwrap();
    assert_eq!(fk.status, FkStatus::Converged);
}

#[test]
fn uncompensated_lengths_let_the_platform_drop() {
    // Command chord lengths (no sag compensation) to the real (elastic-catenary) robot.
    let robot = builtin("large16").unwrap();
    let pose = [0.0, 0.0, 2.0, 0.0, 0.0, 0.0];
    let r = solve(
        &robot,
        settings(
            TensionMethod::Qpa,
            TensionReference::Min,
            CableModel::Straight,
            Coupling::Decoupled,
        ),
        pose,
    );
    let chords: Vec<f64> = r.cables.iter().map(|c| c.chord_m).collect();
    let fk = sagging_fk(
        &robot,
        CableModel::ElasticCatenary,
        &chords,
        &Load::default(),
        None,
        &SagFkSettings::default(),
    )
    .unwrap();
    assert_eq!(fk.status, FkStatus::Converged);
    let p = fk.pose.to_array();
    // Chord lengths leave no length for the sag: the cables cannot reach and pull the platform up.
    assert!(p[2] > 2.0 + 1e-3, "platform should rise: z = {}", p[2]);
    let _ = Pose::from_slice(&p).unwrap();
}

#[test]
fn infeasible_and_bad_poses_are_statuses() {
    let robot = builtin("tho8").unwrap();
    let s = settings(
        TensionMethod::Dsa,
        TensionReference::Min,
        CableModel::Catenary,
        Coupling::Coupled,
    );
    let r = solve(&robot, s.clone(), [10.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    assert_eq!(r.status, IkStatus::Infeasible);
    let r = solve(&robot, s, [f64::NAN, 0.0, 1.0, 0.0, 0.0, 0.0]);
    assert_eq!(r.status, IkStatus::Error);
}
