mod calibration_common;
use calibration_common::*;
use cdpr::cable::CableModel;
use cdpr::calibration::synthetic::{Noise, Perturbation};
use cdpr::calibration::{calibrate, CalibrationSettings, ParamGroup};
use cdpr::model::builtin;

#[test]
fn explore() {
    let nominal = builtin("tho8").unwrap();
    let poses = box_poses(80, 1.2, (0.6, 1.6), 0.06, 40.0, 1);
    let noise = Noise {
        position_m: 1e-4,
        orientation_rad: 1e-4 / 0.469,
    };
    let (truth, meas) = as_built(&nominal, &Perturbation::default(), &poses, &noise, 7);
    let groups = [
        ParamGroup::Anchors,
        ParamGroup::Attachments,
        ParamGroup::LengthOffsets,
        ParamGroup::AxialStiffness,
    ];
    let settings = CalibrationSettings {
        groups: groups.to_vec(),
        cable_model: CableModel::ElasticCatenary,
        holdout_fraction: 0.25,
        ..CalibrationSettings::default()
    };
    let t = std::time::Instant::now();
    let cal = calibrate(&nominal, &meas, &settings).unwrap();
    eprintln!("{:?}", t.elapsed());
    let mut r = cal.report.clone();
    r.parameters.clear();
    eprintln!("{}", serde_json::to_string_pretty(&r).unwrap());
    for (n, z, e) in normalised_errors(&cal, &truth) {
        if z.abs() > 2.0 {
            eprintln!("{n} z {z:.2} err {e:.2e}");
        }
    }
}
