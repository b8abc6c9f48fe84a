//! The analytic residual Jacobian against central differences of whole forward solves
//! (the independent reference; the calibration itself never differentiates a solve).

use super::params::{Layout, ParamKind};
use super::residuals::Problem;
use super::synthetic::{lissajous_poses, measurements, perturbed_robot, Noise, Perturbation};
use super::{Measurement, ParamGroup};
use crate::cable::CableModel;
use crate::model::builtin;
use crate::pipeline::{IkStatus, Pipeline, PipelineSettings};
use crate::sag::{Coupling, SagFkSettings};
use crate::statics::Load;
use crate::{Pose, Robot};

/// Measurements on tho8 as built; for models other than the elastic catenary (which the
/// synthetic data follow) the drawing itself is the robot measured, with the commands of
/// its own coupled IK, so that every model can hold every pose.
fn data(model: CableModel) -> (Robot, Vec<Measurement>) {
    let nominal = builtin("tho8").unwrap();
    let truth = Robot::from_spec(
        perturbed_robot(&nominal, &Perturbation::default(), 3),
        "truth",
    )
    .unwrap();
    let poses: Vec<(Pose, f64)> = [
        [0.3, -0.2, 1.1, 0.02, -0.03, 0.04],
        [-0.8, 0.5, 0.8, -0.04, 0.01, -0.02],
        [0.6, 0.9, 1.4, 0.05, 0.04, 0.0],
    ]
    .iter()
    .enumerate()
    .map(|(j, q)| (Pose::from_slice(q).unwrap(), 10.0 * j as f64))
    .collect();
    if model == CableModel::ElasticCatenary {
        return (nominal, measurements(&truth, &poses, &Noise::default(), 4));
    }
    let meas = poses
        .iter()
        .map(|(pose, payload_kg)| {
            let load = Load {
                payload_kg: *payload_kg,
                wrench: [0.0; 6],
            };
            let settings = PipelineSettings {
                cable: model,
                coupling: Coupling::Coupled,
                load,
                ..PipelineSettings::default()
            };
            let r = Pipeline::new(&nominal, settings).solve(&nominal, &pose.to_array());
            assert_eq!(r.status, IkStatus::Ok, "{:?}", r.message);
            Measurement {
                lengths_m: r.cables.iter().map(|c| c.length_m).collect(),
                pose: *pose,
                payload_kg: *payload_kg,
            }
        })
        .collect();
    (nominal, meas)
}

fn check(model: CableModel, groups: &[ParamGroup], size: f64) {
    let (nominal, meas) = data(model);
    assert_eq!(meas.len(), 3);
    let layout = Layout::new(&nominal, groups, None).unwrap();
    let fk = SagFkSettings {
        relative_tolerance: 1e-15,
        ..SagFkSettings::default()
    };
    let problem = Problem {
        nominal: &nominal,
        layout: &layout,
        model,
        weight_m: 0.5,
        fk,
    };
    let refs: Vec<&Measurement> = meas.iter().collect();
    let guesses: Vec<Pose> = meas.iter().map(|m| m.pose).collect();
    // A point away from the nominal model, so every term is exercised.
    let theta: Vec<f64> = (0..layout.len())
        .map(|k| size * ((k * 7 % 11) as f64 - 5.0) / 5.0)
        .collect();
    let ev = problem.evaluate(&theta, &refs, &guesses, true).unwrap();
    let jac = ev.jacobian.unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..layout.len() {
        let h = if layout.params[k].kind.is_material() {
            3e-3
        } else {
            1e-6
        };
        let mut tp = theta.clone();
        let mut tm = theta.clone();
        tp[k] += h;
        tm[k] -= h;
        let rp = problem
            .evaluate(&tp, &refs, &ev.poses, false)
            .unwrap()
            .residual;
        let rm = problem
            .evaluate(&tm, &refs, &ev.poses, false)
            .unwrap()
            .residual;
        let fd = (rp - rm) / (2.0 * h);
        let col = jac.column(k);
        let err = (&fd - col).amax() / fd.amax().max(col.amax()).max(1e-12);
        worst = worst.max(err);
        assert!(
            err < 1e-4,
            "{model:?} {}: analytic {:?} vs differences {:?}",
            layout.params[k].name(),
            col.as_slice(),
            fd.as_slice()
        );
    }
    assert!(worst < 1e-4, "worst relative column error {worst:e}");
    eprintln!("{model:?}: worst relative column error {worst:e}");
}

#[test]
fn sagging_jacobian_matches_differences_of_the_forward_problem() {
    check(CableModel::ElasticCatenary, &ParamGroup::ALL, 1e-3);
}

#[test]
fn catenary_and_elastic_jacobians_match() {
    // Small moves: these cables are exactly as long as the IK made them, and an
    // inextensible or massless cable leaves little room before it cannot reach or goes slack.
    let groups = [
        ParamGroup::Anchors,
        ParamGroup::LinearDensity,
        ParamGroup::LengthOffsets,
    ];
    check(CableModel::Catenary, &groups, 1e-5);
    let groups = [ParamGroup::Attachments, ParamGroup::AxialStiffness];
    check(CableModel::Elastic, &groups, 1e-5);
}

/// The inverse-problem start (no forward solve) on noise-free tho8 data: worst anchor and
/// offset error with the sagging model's corrections and with none (straight chords).
fn inverse_start_errors(model: CableModel) -> (f64, f64) {
    let nominal = builtin("tho8").unwrap();
    let truth = Robot::from_spec(
        perturbed_robot(&nominal, &Perturbation::default(), 5),
        "truth",
    )
    .unwrap();
    let poses = lissajous_poses(30, 1.1, (1.1, 0.45), 0.05, 30.0);
    let noise = Noise {
        position_m: 0.0,
        orientation_rad: 0.0,
    };
    let meas = measurements(&truth, &poses, &noise, 6);
    assert_eq!(meas.len(), 30);
    let refs: Vec<&Measurement> = meas.iter().collect();
    let layout = Layout::new(
        &nominal,
        &[ParamGroup::Anchors, ParamGroup::LengthOffsets],
        None,
    )
    .unwrap();
    let theta = super::inverse::start(&nominal, &layout, model, &refs).unwrap();
    let (mut anchor, mut offset) = (0.0_f64, 0.0_f64);
    for (p, t) in layout.params.iter().zip(&theta) {
        let c = &truth.cables()[p.cable];
        match p.kind {
            ParamKind::Anchor(k) => anchor = anchor.max((p.value(*t) - c.anchor_m[k]).abs()),
            _ => offset = offset.max((p.value(*t) - c.length_offset_m).abs()),
        }
    }
    (anchor, offset)
}

#[test]
fn inverse_start_lands_near_the_truth() {
    let (anchor, offset) = inverse_start_errors(CableModel::ElasticCatenary);
    let (anchor_s, offset_s) = inverse_start_errors(CableModel::Straight);
    eprintln!(
        "inverse start: anchors {:.3} mm, offsets {:.3} mm off (straight chords: {:.3} mm, \
         {:.3} mm; the drawing: up to 5 mm, 20 mm)",
        anchor * 1e3,
        offset * 1e3,
        anchor_s * 1e3,
        offset_s * 1e3
    );
    assert!(anchor < 1e-3 && offset < 1e-3, "{anchor:e} {offset:e}");
    assert!(offset_s > 3.0 * offset);
}
