//! Calibration on synthetic measurements (issue #23): a robot as built (anchors ±5 mm,
//! offsets ±20 mm, EA ±10 % from its drawing) measured with noise (0.1 mm per position
//! component, 0.2 mrad per rotation component) through the sagging forward problem.
//!
//! * The sag-aware calibration recovers every parameter within its noise-propagated
//!   standard deviation: the normalised errors `(estimate − truth)/std` have an RMS near 1
//!   (the standard deviations are honest, neither optimistic nor padded) and none exceeds
//!   4.5; the calibrated model predicts held-out poses to the noise level.
//! * A straight-cable calibration of the same data is biased: its held-out error stays at
//!   millimetres and its estimates sit many standard deviations from the truth.

mod calibration_common;

use calibration_common::*;
use cdpr::cable::CableModel;
use cdpr::calibration::synthetic::{Noise, Perturbation};
use cdpr::calibration::{
    calibrate, Calibration, CalibrationSettings, CalibrationStatus, Measurement, ParamGroup,
};
use cdpr::model::builtin;
use cdpr::Robot;
use cdpr_testkit::{feasible_poses, random_robot, Rng, RobotShape};

/// Tracker noise matched to the residual weighting (0.1 mm per position component, 0.1 mm/ℓ
/// per rotation component), so `σ̂` estimates 0.1 mm.
fn noise_for(robot: &Robot) -> Noise {
    Noise::matched(robot, 1e-4)
}

/// `√3 σ_p`: the RMS of a noisy 3-D position about the truth.
fn noise_rms_m(noise: &Noise) -> f64 {
    3f64.sqrt() * noise.position_m
}

fn run(
    robot: &Robot,
    meas: &[Measurement],
    groups: &[ParamGroup],
    model: CableModel,
) -> Calibration {
    let settings = CalibrationSettings {
        groups: groups.to_vec(),
        cable_model: model,
        holdout_fraction: 0.25,
        ..CalibrationSettings::default()
    };
    calibrate(robot, meas, &settings).unwrap()
}

/// The estimates are within their standard deviations and the held-out poses are
/// predicted to the noise level.
fn assert_recovered(cal: &Calibration, truth: &Robot, noise: &Noise, what: &str) {
    let r = &cal.report;
    assert_eq!(
        r.status,
        CalibrationStatus::Converged,
        "{what}: {:?}",
        r.message
    );
    assert!(
        r.unidentifiable.is_empty(),
        "{what}: {:?}",
        r.unidentifiable
    );
    assert_eq!(r.identified, r.parameter_count);
    let z = normalised_errors(cal, truth);
    let zs: Vec<f64> = z.iter().map(|(_, z, _)| *z).collect();
    let (rms, max) = rms_max(&zs);
    let worst = z
        .iter()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .unwrap();
    let h = r.holdout.as_ref().unwrap();
    eprintln!(
        "{what}: {} parameters, normalised errors rms {rms:.2} max {max:.2} ({}); σ̂ {:.4} mm; \
         held-out rms {:.4} mm (nominal {:.2} mm, noise {:.4} mm); {} iterations",
        r.parameter_count,
        worst.0,
        r.noise_std_m * 1e3,
        h.rms_position_m.after * 1e3,
        h.rms_position_m.before * 1e3,
        noise_rms_m(noise) * 1e3,
        r.iterations
    );
    assert!(
        (0.5..1.6).contains(&rms) && max < 4.5,
        "{what}: normalised errors rms {rms:.2}, max {max:.2} ({worst:?})"
    );
    // σ̂ estimates the noise (per residual component).
    assert!(
        (0.8 * noise.position_m..1.25 * noise.position_m).contains(&r.noise_std_m),
        "{what}: σ̂ = {:e}",
        r.noise_std_m
    );
    assert_eq!(h.failed, 0);
    let level = noise_rms_m(noise);
    assert!(
        h.rms_position_m.after < 1.3 * level,
        "{what}: held-out rms {:.4} mm vs noise {:.4} mm",
        h.rms_position_m.after * 1e3,
        level * 1e3
    );
    assert!(
        h.rms_position_m.before > 20.0 * level,
        "{what}: the nominal model was already good"
    );
}

#[test]
fn tho8_anchors_attachments_offsets_and_stiffness_are_recovered() {
    let nominal = builtin("tho8").unwrap();
    let poses = box_poses(80, 1.2, (0.6, 1.6), 0.06, 40.0, 1);
    let noise = noise_for(&nominal);
    let (truth, meas) = as_built(&nominal, &Perturbation::default(), &poses, &noise, 7);
    assert_eq!(meas.len(), 80);
    let groups = [
        ParamGroup::Anchors,
        ParamGroup::Attachments,
        ParamGroup::LengthOffsets,
        ParamGroup::AxialStiffness,
    ];
    let cal = run(&nominal, &meas, &groups, CableModel::ElasticCatenary);
    assert_eq!(cal.report.parameter_count, 64);
    assert_recovered(&cal, &truth, &noise, "tho8");
    // The calibrated file loads to the calibrated robot, and has the estimates in it.
    let back = Robot::from_toml(&cal.spec.to_toml(), "calibrated.toml").unwrap();
    assert_eq!(back, cal.robot);
    for p in &cal.report.parameters {
        assert!((true_value(&back, &p.name) - p.value).abs() <= 1e-9 * p.value.abs().max(1.0));
    }
}

#[test]
fn large16_anchors_and_offsets_are_recovered_and_straight_cables_are_biased() {
    let nominal = builtin("large16").unwrap();
    let poses = box_poses(60, 4.0, (1.0, 4.0), 0.05, 50.0, 2);
    let noise = noise_for(&nominal);
    let (truth, meas) = as_built(&nominal, &Perturbation::default(), &poses, &noise, 11);
    assert_eq!(meas.len(), 60);
    let sag = run(
        &nominal,
        &meas,
        &ParamGroup::DEFAULT,
        CableModel::ElasticCatenary,
    );
    assert_recovered(&sag, &truth, &noise, "large16");

    // The same data, calibrated with straight cables: the sag is folded into wrong
    // geometry. The held-out error stays at millimetres, the residuals are far above the
    // noise, and the estimates are off by centimetres — many times the standard deviations
    // of the sag-aware estimates (the straight fit's own standard deviations are inflated
    // by its misfit).
    let straight = run(&nominal, &meas, &ParamGroup::DEFAULT, CableModel::Straight);
    let hs = straight.report.holdout.as_ref().unwrap();
    let hg = sag.report.holdout.as_ref().unwrap();
    let errors: Vec<f64> = normalised_errors(&straight, &truth)
        .iter()
        .map(|x| x.2)
        .collect();
    let sag_std: Vec<f64> = sag.report.parameters.iter().map(|p| p.std).collect();
    let (erms, emax) = rms_max(&errors);
    let zmax = errors
        .iter()
        .zip(&sag_std)
        .map(|(e, s)| (e / s).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "large16 held-out rms: straight {:.3} mm, sag-aware {:.3} mm; straight σ̂ {:.3} mm; \
         straight estimates off by {:.1} mm rms, {:.1} mm max = {zmax:.0} sag-aware σ",
        hs.rms_position_m.after * 1e3,
        hg.rms_position_m.after * 1e3,
        straight.report.noise_std_m * 1e3,
        erms * 1e3,
        emax * 1e3
    );
    // Measured: straight 6.7 mm held-out rms (sag-aware 0.16 mm), σ̂ 3.2 mm (the noise is
    // 0.1 mm), estimates 56 mm rms and up to 114 mm off (93 sag-aware standard deviations).
    assert!(hs.rms_position_m.after > 20.0 * hg.rms_position_m.after);
    assert!(hs.rms_position_m.after > 3e-3);
    assert!(straight.report.noise_std_m > 10.0 * noise.position_m);
    assert!(emax > 0.05 && zmax > 50.0);
}

#[test]
fn a_random_robot_is_recovered() {
    // The first random suspended robot (seeded) whose drawing gives 50 feasible poses, at
    // 40 or more of which the robot as built rests in a stable equilibrium (a measured pose
    // is a stable one: the sagging forward problem reports an unstable equilibrium as
    // `unstable`, and random attachments often give one that can tip).
    let mut rng = Rng::new(2024);
    let (nominal, truth, meas, noise) = loop {
        let robot = random_robot(&mut rng, RobotShape::Suspended, 8);
        if robot.cables().iter().any(|c| c.props.tension_min_n < 1.0) {
            continue; // sagging models need a positive minimum tension (SPEC §7.1)
        }
        let poses = feasible_poses(&robot, &mut rng, 50, 5000);
        if poses.len() < 50 {
            continue;
        }
        let poses: Vec<_> = poses.into_iter().map(|p| (p, 0.0)).collect();
        let noise = noise_for(&robot);
        let (truth, meas) = as_built(&robot, &Perturbation::default(), &poses, &noise, 5);
        if meas.len() >= 40 {
            break (robot, truth, meas, noise);
        }
    };
    let groups = [
        ParamGroup::Anchors,
        ParamGroup::LengthOffsets,
        ParamGroup::AxialStiffness,
    ];
    let cal = run(&nominal, &meas, &groups, CableModel::ElasticCatenary);
    assert_recovered(&cal, &truth, &noise, "random robot");
}
