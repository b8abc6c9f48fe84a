//! Degenerate calibration data: too few or identical poses are an error that says how many
//! are needed; parameters the data (or the cable model) cannot see are named in the report
//! and kept at the drawing's values, never silently fitted; bad measurements are errors
//! naming the measurement.

mod calibration_common;

use calibration_common::*;
use cdpr::cable::CableModel;
use cdpr::calibration::synthetic::{Noise, Perturbation};
use cdpr::calibration::{
    calibrate, CalibrationError, CalibrationSettings, CalibrationStatus, Measurement, ParamGroup,
};
use cdpr::model::builtin;
use cdpr::{Pose, Robot};

fn tho8_data(n: usize) -> (Robot, Robot, Vec<Measurement>) {
    let nominal = builtin("tho8").unwrap();
    let poses = box_poses(n, 1.2, (0.6, 1.6), 0.06, 30.0, 3);
    let noise = Noise {
        position_m: 1e-4,
        orientation_rad: 2e-4,
    };
    let (truth, meas) = as_built(&nominal, &Perturbation::default(), &poses, &noise, 9);
    (nominal, truth, meas)
}

#[test]
fn identical_poses_are_too_few() {
    let (nominal, _, meas) = tho8_data(1);
    let copies = vec![meas[0].clone(); 40];
    let err = calibrate(&nominal, &copies, &CalibrationSettings::default()).unwrap_err();
    assert_eq!(
        err,
        CalibrationError::TooFewMeasurements {
            distinct: 1,
            residuals: 6,
            parameters: 32,
            needed: 6
        }
    );
    let text = err.to_string();
    assert!(
        text.contains("1 distinct") && text.contains("at least 6 distinct poses"),
        "{text}"
    );
}

#[test]
fn too_few_poses_and_just_enough() {
    let (nominal, _, meas) = tho8_data(8);
    let five = &meas[..5];
    assert!(matches!(
        calibrate(&nominal, five, &CalibrationSettings::default()),
        Err(CalibrationError::TooFewMeasurements { distinct: 5, .. })
    ));
    // Six poses give 36 residuals for 32 parameters: identified, if barely.
    let cal = calibrate(&nominal, &meas[..6], &CalibrationSettings::default()).unwrap();
    assert_eq!(cal.report.identified, 32);
    assert_eq!(cal.report.status, CalibrationStatus::Converged);
    // Held-out rows count against the fitting set.
    let settings = CalibrationSettings {
        holdout_fraction: 0.5,
        ..CalibrationSettings::default()
    };
    assert!(matches!(
        calibrate(&nominal, &meas, &settings),
        Err(CalibrationError::TooFewMeasurements { distinct: 4, .. })
    ));
}

#[test]
fn parameters_the_cable_model_ignores_are_named_and_kept() {
    let (nominal, _, meas) = tho8_data(30);
    let settings = CalibrationSettings {
        groups: vec![
            ParamGroup::Anchors,
            ParamGroup::LengthOffsets,
            ParamGroup::LinearDensity,
        ],
        cable_model: CableModel::Straight,
        ..CalibrationSettings::default()
    };
    let cal = calibrate(&nominal, &meas, &settings).unwrap();
    let r = &cal.report;
    assert_eq!(r.parameter_count, 40);
    assert_eq!(r.identified, 32, "{:?}", r.unidentifiable);
    assert_eq!(r.unidentifiable.len(), 8);
    for (i, d) in r.unidentifiable.iter().enumerate() {
        assert_eq!(
            d.description,
            format!(
                "cables[{i}].linear_density_kg_per_m (the straight cable model does not use it)"
            )
        );
        assert_eq!(d.parameters.len(), 1);
    }
    for p in r.parameters.iter().filter(|p| p.name.contains("density")) {
        assert_eq!(p.value, p.nominal, "{} was fitted", p.name);
        assert_eq!(p.std, 0.0);
    }
    // And they are not written into the file as if identified… they are written at the
    // nominal value, which keeps the model.
    for (c, n) in cal.robot.cables().iter().zip(nominal.cables()) {
        assert_eq!(
            c.props.linear_density_kg_per_m,
            n.props.linear_density_kg_per_m
        );
    }
}

#[test]
fn one_orientation_only_leaves_anchors_and_attachments_together_weak() {
    // Every measurement at the same orientation: moving all anchors and all attachments
    // by the same vector changes nothing but the weight's moment arm. Fitting both groups
    // on such data must not produce confident estimates along that direction.
    let nominal = builtin("tho8").unwrap();
    let poses: Vec<(Pose, f64)> = box_poses(40, 1.2, (0.6, 1.6), 0.0, 0.0, 4);
    let noise = Noise {
        position_m: 1e-4,
        orientation_rad: 2e-4,
    };
    let (_, meas) = as_built(&nominal, &Perturbation::default(), &poses, &noise, 2);
    let settings = CalibrationSettings {
        groups: vec![ParamGroup::Anchors, ParamGroup::Attachments],
        ..CalibrationSettings::default()
    };
    let cal = calibrate(&nominal, &meas, &settings).unwrap();
    let anchor_std = cal
        .report
        .parameters
        .iter()
        .filter(|p| p.name.contains("anchor_m.x"))
        .map(|p| p.std)
        .fold(0.0, f64::max);
    // Measured: about a centimetre, a hundred times the noise.
    assert!(anchor_std > 2e-3, "anchor x std {anchor_std:e}");
    assert!(cal.report.condition_number > 1e3);
}

/// `robot` with every anchor and attachment moved by `t`.
fn shifted(robot: &Robot, t: [f64; 3]) -> Robot {
    let mut spec = robot.spec().clone();
    for c in &mut spec.cables {
        for (k, d) in t.iter().enumerate() {
            c.anchor_m[k] += d;
            c.attachment_m[k] += d;
        }
    }
    Robot::from_spec(spec, "shifted").unwrap()
}

#[test]
fn anchors_moved_with_their_attachments_are_named_and_fixed() {
    // camera4 only translates: moving a cable's anchor and attachment by the same vector
    // changes none of its chords, so the data cannot tell; nor, summed over the cables, a
    // common translation of the robot's frame against the tracker's.
    let nominal = builtin("camera4").unwrap();
    let poses = box_poses(30, 2.0, (1.0, 3.0), 0.0, 2.0, 5);
    let noise = Noise {
        position_m: 1e-4,
        orientation_rad: 0.0,
    };
    let perturbation = Perturbation {
        attachment_m: 0.005,
        axial_stiffness: 0.0,
        ..Perturbation::default()
    };
    let (truth, meas) = as_built(&nominal, &perturbation, &poses, &noise, 13);
    assert_eq!(meas.len(), 30);
    let settings = CalibrationSettings {
        groups: vec![
            ParamGroup::Anchors,
            ParamGroup::Attachments,
            ParamGroup::LengthOffsets,
        ],
        ..CalibrationSettings::default()
    };
    let cal = calibrate(&nominal, &meas, &settings).unwrap();
    let r = &cal.report;
    assert_eq!(r.status, CalibrationStatus::Converged, "{:?}", r.message);
    // Per cable, the anchor and the attachment moved together: 12 directions, named.
    assert_eq!((r.parameter_count, r.identified), (28, 16));
    let names: Vec<&str> = r
        .unidentifiable
        .iter()
        .map(|d| d.description.as_str())
        .collect();
    let expected: Vec<String> = (0..4)
        .flat_map(|i| {
            ["x", "y", "z"]
                .map(|a| format!("cable {i}: anchor and attachment moved together along {a}"))
        })
        .collect();
    assert_eq!(names, expected);
    // Identified: each cable's anchor relative to its attachment (split evenly between the
    // two, the sum kept at the drawing's, so its standard deviation is twice the anchor's),
    // and the offsets.
    let std = |name: String| r.parameters.iter().find(|p| p.name == name).unwrap().std;
    for (i, (c, t)) in cal.robot.cables().iter().zip(truth.cables()).enumerate() {
        let err = (c.anchor_m - c.attachment_m) - (t.anchor_m - t.attachment_m);
        for (k, a) in ["x", "y", "z"].iter().enumerate() {
            let z = err[k] / (2.0 * std(format!("cables[{i}].anchor_m.{a}")));
            assert!(
                z.abs() < 4.5,
                "cable {i}: (a − b).{a} off by {:e} m = {z:.2} std",
                err[k]
            );
        }
    }
    for (name, z, _) in normalised_errors(&cal, &truth) {
        if name.contains("length_offset_m") {
            assert!(z.abs() < 4.5, "{name}: {z:.2} std");
        }
    }
    // Fixed, not fitted: from a drawing moved along the null space, the estimate moves by
    // exactly as much (the data pull it nowhere along those directions).
    let t = [0.01, -0.02, 0.015];
    let moved = calibrate(&shifted(&nominal, t), &meas, &settings).unwrap();
    for (a, b) in moved.report.parameters.iter().zip(&r.parameters) {
        let k = match b.name.chars().last() {
            Some('x') => 0,
            Some('y') => 1,
            _ => 2,
        };
        let expected = if b.name.contains("_m.") { t[k] } else { 0.0 };
        let d = a.value - b.value;
        assert!(
            (d - expected).abs() < 1e-6,
            "{}: moved {d:e}, expected {expected:e}",
            b.name
        );
    }
}

#[test]
fn bad_measurements_name_the_measurement() {
    let (nominal, _, mut meas) = tho8_data(8);
    meas[3].lengths_m.pop();
    let err = calibrate(&nominal, &meas, &CalibrationSettings::default()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "measurement 3: 7 lengths for a robot with 8 cables"
    );
    let (_, _, mut meas) = tho8_data(8);
    meas[5].lengths_m[2] = -1.0;
    let err = calibrate(&nominal, &meas, &CalibrationSettings::default()).unwrap_err();
    assert!(
        err.to_string().starts_with("measurement 5: l2 = -1"),
        "{err}"
    );
    let (_, _, mut meas) = tho8_data(8);
    meas[1].payload_kg = f64::NAN;
    assert!(calibrate(&nominal, &meas, &CalibrationSettings::default()).is_err());
    let settings = CalibrationSettings {
        holdout_fraction: 1.0,
        ..CalibrationSettings::default()
    };
    let err = calibrate(&nominal, &meas, &settings).unwrap_err();
    assert!(err.to_string().contains("holdout_fraction"), "{err}");
}
