//! Calibration benchmark (issue #23 item 6): 60 measurements of an 8-cable robot (tho8 as
//! built: anchors ±5 mm, offsets ±20 mm, EA ±10 %; 0.1 mm tracker noise), identifying
//! anchors, attachments, length offsets and EA (64 parameters) with sagging
//! (elastic-catenary) cables. Target: ≤ 2 s on one core (the calibration is sequential).

use std::hint::black_box;

use cdpr::calibration::synthetic::{
    lissajous_poses, measurements, perturbed_robot, Noise, Perturbation,
};
use cdpr::calibration::{calibrate, CalibrationSettings, CalibrationStatus, ParamGroup};
use cdpr::model::builtin;
use cdpr::Robot;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let nominal = builtin("tho8").unwrap();
    let truth = Robot::from_spec(
        perturbed_robot(&nominal, &Perturbation::default(), 31),
        "truth",
    )
    .unwrap();
    // 60 poses of a Lissajous sweep of the workspace, every third with a 30 kg payload.
    let poses = lissajous_poses(60, 1.1, (1.1, 0.45), 0.05, 30.0);
    let noise = Noise {
        position_m: 1e-4,
        orientation_rad: 2e-4,
    };
    let meas = measurements(&truth, &poses, &noise, 32);
    assert_eq!(meas.len(), 60);
    let settings = CalibrationSettings {
        groups: vec![
            ParamGroup::Anchors,
            ParamGroup::Attachments,
            ParamGroup::LengthOffsets,
            ParamGroup::AxialStiffness,
        ],
        ..CalibrationSettings::default()
    };
    let check = calibrate(&nominal, &meas, &settings).unwrap();
    assert_eq!(check.report.status, CalibrationStatus::Converged);
    assert_eq!(check.report.parameter_count, 64);
    let mut g = c.benchmark_group("calibration");
    g.sample_size(10);
    g.bench_function("tho8_60_measurements_64_parameters_sagging", |b| {
        b.iter(|| calibrate(black_box(&nominal), black_box(&meas), &settings).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
