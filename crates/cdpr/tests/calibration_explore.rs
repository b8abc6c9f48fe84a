mod calibration_common;
use cdpr::calibration::synthetic::{measurements, perturbed_robot, Noise, Perturbation};
use cdpr::calibration::{calibrate, CalibrationSettings, ParamGroup};
use cdpr::model::builtin;
use cdpr::{Pose, Robot};

#[test]
fn explore() {
    let n = 40;
    let nominal = builtin("tho8").unwrap();
    let truth = Robot::from_spec(
        perturbed_robot(&nominal, &Perturbation::default(), 21),
        "truth",
    )
    .unwrap();
    let poses: Vec<(Pose, f64)> = (0..n)
        .map(|j| {
            let t = j as f64 / n as f64 * std::f64::consts::TAU;
            let q = [
                1.0 * (3.0 * t).cos(),
                1.0 * (2.0 * t).sin(),
                1.1 + 0.4 * (5.0 * t).sin(),
                0.05 * (7.0 * t).sin(),
                0.05 * (4.0 * t).cos(),
                0.05 * (6.0 * t).sin(),
            ];
            (
                Pose::from_slice(&q).unwrap(),
                if j % 3 == 2 { 20.0 } else { 0.0 },
            )
        })
        .collect();
    let noise = Noise {
        position_m: 1e-4,
        orientation_rad: 2e-4,
    };
    let meas = measurements(&truth, &poses, &noise, 22);
    let settings = CalibrationSettings {
        groups: vec![
            ParamGroup::Anchors,
            ParamGroup::LengthOffsets,
            ParamGroup::AxialStiffness,
        ],
        holdout_fraction: 0.25,
        ..CalibrationSettings::default()
    };
    let cal = calibrate(&nominal, &meas, &settings).unwrap();
    let mut r = cal.report.clone();
    r.parameters.clear();
    eprintln!("{}", serde_json::to_string_pretty(&r).unwrap());
}
