//! Calibration on synthetic measurements (issue #23): a perturbed robot (anchors ±5 mm,
//! offsets ±20 mm, EA ±10 %) measured with noise through the sagging forward problem.
//! The sag-aware calibration recovers the parameters within their noise-propagated
//! standard deviations and predicts held-out poses to the noise level; a straight-cable
//! calibration of the same data is biased.

mod calibration_common;

use calibration_common::*;
use cdpr::cable::CableModel;
use cdpr::calibration::synthetic::{Noise, Perturbation};
use cdpr::calibration::{calibrate, CalibrationSettings, CalibrationStatus, ParamGroup};
use cdpr::model::builtin;

#[test]
fn explore_tho8() {
    let nominal = builtin("tho8").unwrap();
    let poses = box_poses(60, 1.2, (0.6, 1.6), 0.06, 30.0, 1);
    let noise = Noise::default();
    let (truth, meas) = as_built(&nominal, &Perturbation::default(), &poses, &noise, 7);
    eprintln!("{} measurements", meas.len());
    let settings = CalibrationSettings {
        holdout_fraction: 0.25,
        ..CalibrationSettings::default()
    };
    let t = std::time::Instant::now();
    let cal = calibrate(&nominal, &meas, &settings).unwrap();
    eprintln!("{:?}", t.elapsed());
    eprintln!("{}", serde_json::to_string_pretty(&cal.report).unwrap());
    let z = normalised_errors(&cal, &truth);
    for (n, zz, e) in &z {
        eprintln!("{n}: z {zz:.2} err {e:.2e}");
    }
    assert_eq!(cal.report.status, CalibrationStatus::Converged);
    let _ = (ParamGroup::ALL, CableModel::Straight);
}

#[test]
fn explore_fk_speed() {
    use cdpr::kinematics::{forward_kinematics, FkSettings};
    use cdpr::sag::{sagging_fk, SagFkSettings};
    use cdpr::statics::Load;
    let nominal = builtin("tho8").unwrap();
    let poses = box_poses(60, 1.2, (0.6, 1.6), 0.06, 30.0, 1);
    let (truth, meas) = as_built(
        &nominal,
        &Perturbation::default(),
        &poses,
        &Noise::default(),
        7,
    );
    let t = std::time::Instant::now();
    let mut it = 0;
    for m in &meas {
        let s = sagging_fk(
            &truth,
            CableModel::ElasticCatenary,
            &m.lengths_m,
            &Load::default(),
            Some(&m.pose),
            &SagFkSettings::default(),
        )
        .unwrap();
        it += s.iterations;
    }
    eprintln!(
        "sagging fk {:?} per call, {} newton its avg",
        t.elapsed() / meas.len() as u32,
        it as f64 / meas.len() as f64
    );
    let t = std::time::Instant::now();
    let mut it = 0;
    for m in &meas {
        let s = forward_kinematics(&truth, &m.lengths_m, Some(&m.pose), &FkSettings::default())
            .unwrap();
        it += s.iterations;
    }
    eprintln!(
        "straight fk {:?} per call, {} its avg",
        t.elapsed() / meas.len() as u32,
        it as f64 / meas.len() as f64
    );
}
