//! The `calibration` scenario (issue #23, SPEC §7.6): tho8 and large16 as built (anchors
//! ±5 mm, winch offsets ±20 mm, EA ±10 % from the drawing, seeded), measured at 80 poses by
//! a tracker with 0.1 mm noise through the sagging forward problem; a quarter of the poses
//! held out. Position error on the held-out poses of the nominal model, of a straight-cable
//! calibration and of the sag-aware calibrations.

use std::time::Instant;

use crate::{Figure, Section, Series, Table};
use cdpr::cable::CableModel;
use cdpr::calibration::synthetic::{measurements, perturbed_robot, Noise, Perturbation};
use cdpr::calibration::{calibrate, Calibration, CalibrationSettings, Measurement, ParamGroup};
use cdpr::model::builtin;
use cdpr::sag::{sagging_fk, SagFkSettings};
use cdpr::{ModelError, Pose, Robot};

struct Case {
    robot: &'static str,
    /// Half-width of the x, y box, z range, angle amplitude: the desired poses.
    half_m: f64,
    z_m: (f64, f64),
    angle_rad: f64,
    payload_kg: f64,
}

const CASES: [Case; 2] = [
    Case {
        robot: "tho8",
        half_m: 1.2,
        z_m: (0.6, 1.6),
        angle_rad: 0.06,
        payload_kg: 40.0,
    },
    Case {
        robot: "large16",
        half_m: 4.0,
        z_m: (1.0, 4.0),
        angle_rad: 0.05,
        payload_kg: 50.0,
    },
];

/// Desired poses on a deterministic low-discrepancy sequence over the case's box (every
/// third with the payload).
fn poses(case: &Case, n: usize) -> Vec<(Pose, f64)> {
    // Additive recurrences with the fractional parts of √2, √3, √5, √7, √11, √13.
    let alpha = [2f64, 3.0, 5.0, 7.0, 11.0, 13.0].map(|p| p.sqrt().fract());
    (0..n)
        .map(|j| {
            let u = alpha.map(|a| ((j as f64 + 0.5) * a).fract());
            let q = [
                case.half_m * (2.0 * u[0] - 1.0),
                case.half_m * (2.0 * u[1] - 1.0),
                case.z_m.0 + (case.z_m.1 - case.z_m.0) * u[2],
                case.angle_rad * (2.0 * u[3] - 1.0),
                case.angle_rad * (2.0 * u[4] - 1.0),
                case.angle_rad * (2.0 * u[5] - 1.0),
            ];
            let payload = if j % 3 == 2 { case.payload_kg } else { 0.0 };
            (Pose::from_slice(&q).expect("finite pose"), payload)
        })
        .collect()
}

struct Variant {
    label: &'static str,
    model: CableModel,
    groups: &'static [ParamGroup],
}

const VARIANTS: [Variant; 3] = [
    Variant {
        label: "straight-cable calibration",
        model: CableModel::Straight,
        groups: &[ParamGroup::Anchors, ParamGroup::LengthOffsets],
    },
    Variant {
        label: "sag-aware (anchors, offsets)",
        model: CableModel::ElasticCatenary,
        groups: &[ParamGroup::Anchors, ParamGroup::LengthOffsets],
    },
    Variant {
        label: "sag-aware (anchors, offsets, EA)",
        model: CableModel::ElasticCatenary,
        groups: &[
            ParamGroup::Anchors,
            ParamGroup::LengthOffsets,
            ParamGroup::AxialStiffness,
        ],
    },
];

/// Largest |estimate − truth| of the parameters whose name contains `what`.
fn worst_error(cal: &Calibration, truth: &Robot, what: &str) -> f64 {
    cal.report
        .parameters
        .iter()
        .filter(|p| p.name.contains(what))
        .map(|p| {
            let i: usize = p.name["cables[".len()..p.name.find(']').unwrap_or(8)]
                .parse()
                .unwrap_or(0);
            let c = &truth.cables()[i];
            let t = if what == "anchor" {
                let k = match p.name.chars().last() {
                    Some('x') => 0,
                    Some('y') => 1,
                    _ => 2,
                };
                c.anchor_m[k]
            } else {
                c.length_offset_m
            };
            (p.value - t).abs()
        })
        .fold(0.0, f64::max)
}

/// Held-out position error of `robot` with `model` at each held-out measurement, m.
fn held_out_errors(robot: &Robot, model: CableModel, held: &[&Measurement]) -> Vec<f64> {
    held.iter()
        .map(|m| {
            match sagging_fk(
                robot,
                model,
                &m.lengths_m,
                &m.load(),
                Some(&m.pose),
                &SagFkSettings::default(),
            ) {
                Ok(s) => (s.pose.position_m - m.pose.position_m).norm(),
                Err(_) => f64::NAN,
            }
        })
        .collect()
}

/// Runs the scenario.
pub(crate) fn calibration(progress: &mut dyn FnMut(f64)) -> Result<Section, ModelError> {
    let (mut rob, mut what, mut params, mut iters, mut secs) =
        (vec![], vec![], vec![], vec![], vec![]);
    let (mut fit_rms, mut held_rms, mut held_max, mut anchor_err, mut offset_err) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut rows = Vec::new();
    let mut series = Vec::new();
    // Per robot: (held-out RMS straight, held-out RMS sag-aware, worst anchor and offset
    // errors of the straight calibration), mm.
    let mut findings = Vec::new();
    let holdout = 0.25;
    let total = (CASES.len() * VARIANTS.len()) as f64;
    let mut done = 0.0;
    for (ci, case) in CASES.iter().enumerate() {
        let nominal = builtin(case.robot).ok_or_else(|| ModelError::UnknownRobot {
            name: case.robot.into(),
            builtins: cdpr::model::builtin_names().join(", "),
        })?;
        let truth = Robot::from_spec(
            perturbed_robot(&nominal, &Perturbation::default(), 100 + ci as u64),
            "as built",
        )?;
        let noise = Noise::matched(&nominal, 1e-4);
        let meas = measurements(&truth, &poses(case, 80), &noise, 200 + ci as u64);
        let held: Vec<&Measurement> = meas
            .iter()
            .enumerate()
            .filter(|(j, _)| ((j + 1) as f64 * holdout).floor() > (*j as f64 * holdout).floor())
            .map(|(_, m)| m)
            .collect();
        // The drawing, predicting with sagging cables (the best it can do).
        let nominal_errors = held_out_errors(&nominal, CableModel::ElasticCatenary, &held);
        let (rms, max) = rms_max(&nominal_errors);
        rob.push(case.robot.to_string());
        what.push("nominal model (the drawing)".to_string());
        for v in [&mut params, &mut iters, &mut secs, &mut fit_rms] {
            v.push(f64::NAN);
        }
        held_rms.push(rms * 1e3);
        held_max.push(max * 1e3);
        anchor_err.push(5.0);
        offset_err.push(20.0);
        rows.push(format!(
            "| {} | nominal model | – | – | {:.3} | {:.3} | – | – |",
            case.robot,
            rms * 1e3,
            max * 1e3
        ));
        if case.robot == "large16" {
            series.push(Series {
                points: true,
                ..Series::line(
                    "nominal model",
                    (0..held.len()).map(|k| k as f64).collect(),
                    nominal_errors.iter().map(|e| e * 1e3).collect(),
                )
            });
        }
        let mut straight = (f64::NAN, f64::NAN, f64::NAN);
        let mut sag = f64::NAN;
        for v in &VARIANTS {
            let settings = CalibrationSettings {
                groups: v.groups.to_vec(),
                cable_model: v.model,
                holdout_fraction: holdout,
                ..CalibrationSettings::default()
            };
            let t = Instant::now();
            let cal = calibrate(&nominal, &meas, &settings).map_err(|e| ModelError::Invalid {
                file: "calibration".into(),
                field: case.robot.into(),
                reason: e.to_string(),
            })?;
            let elapsed = t.elapsed().as_secs_f64();
            let errors = held_out_errors(&cal.robot, v.model, &held);
            let (rms, max) = rms_max(&errors);
            let (ea, eo) = (
                worst_error(&cal, &truth, "anchor") * 1e3,
                worst_error(&cal, &truth, "offset") * 1e3,
            );
            if v.model == CableModel::Straight {
                straight = (rms * 1e3, ea, eo);
            } else if v.groups.len() == 3 {
                sag = rms * 1e3;
            }
            rob.push(case.robot.to_string());
            what.push(v.label.to_string());
            params.push(cal.report.parameter_count as f64);
            iters.push(cal.report.iterations as f64);
            secs.push(elapsed);
            fit_rms.push(cal.report.fit.rms_position_m.after * 1e3);
            held_rms.push(rms * 1e3);
            held_max.push(max * 1e3);
            anchor_err.push(ea);
            offset_err.push(eo);
            rows.push(format!(
                "| {} | {} | {} | {} | {:.3} | {:.3} | {:.2} | {:.2} |",
                case.robot,
                v.label,
                cal.report.parameter_count,
                cal.report.status,
                rms * 1e3,
                max * 1e3,
                ea,
                eo
            ));
            if case.robot == "large16" {
                series.push(Series {
                    points: true,
                    ..Series::line(
                        v.label,
                        (0..held.len()).map(|k| k as f64).collect(),
                        errors.iter().map(|e| e * 1e3).collect(),
                    )
                });
            }
            done += 1.0;
            progress(done / total);
        }
        findings.push(format!(
            "on {} the straight-cable calibration predicts the held-out poses to {:.2} mm RMS \
             ({:.1}× the sag-aware {:.2} mm) and leaves anchors up to {:.1} mm and offsets up \
             to {:.1} mm from the truth",
            case.robot,
            straight.0,
            straight.0 / sag,
            sag,
            straight.1,
            straight.2
        ));
    }
    let mut table = Table::new("calibration");
    table.text("robot", rob);
    table.text("model", what);
    table.num("parameters", params);
    table.num("iterations", iters);
    table.num("time_s", secs);
    table.num("fit_rms_position_mm", fit_rms);
    table.num("held_out_rms_position_mm", held_rms);
    table.num("held_out_max_position_mm", held_max);
    table.num("worst_anchor_error_mm", anchor_err);
    table.num("worst_offset_error_mm", offset_err);
    let text = format!(
        "Each robot as built differs from its drawing by up to 5 mm per anchor coordinate, \
         20 mm per winch zero offset and 10 % in EA (seeded). A tracker measures the platform at \
         80 poses (a low-discrepancy sequence over the workspace box, every third pose with a \
         payload), commanded with the true robot's coupled sag IK — as a lab teaching poses \
         with tension control would — with 0.1 mm noise per position component (and \
         0.1 mm/ℓ per rotation component, ℓ the attachment radius); 60 poses fit the model, 20 \
         are held out. Held-out error: the model's forward problem at the held-out commands \
         against the measured pose (so the noise, 0.17 mm RMS in 3-D, is the floor). The \
         nominal row predicts with sagging cables and the drawing's parameters; its \"worst \
         errors\" are the perturbation bounds.\n\n\
         | robot | model | parameters | status | held-out RMS (mm) | held-out max (mm) | worst \
         anchor error (mm) | worst offset error (mm) |\n|---|---|---|---|---|---|---|---|\n{}\n\n\
         A straight-cable calibration folds the sag into wrong geometry: {}. The sag grows \
         with the cable length, so the bias does: on the large robot the straight calibration \
         moves the parameters further from the truth than the drawing was. The sag-aware \
         calibration predicts the held-out poses to the noise level and recovers anchors and \
         offsets to a millimetre or two, within the standard deviations it reports \
         (`cdpr calibrate --report`); identifying EA as well changes little at this noise level \
         (its effect, the stretch τ L0/EA, is a fraction of a millimetre here). Times: one core \
         per calibration, including the held-out evaluation.\n",
        rows.join("\n"),
        findings.join("; ")
    );
    Ok(Section {
        heatmaps: Vec::new(),
        name: "calibration".into(),
        title: "Calibration — sag-aware versus straight-cable identification from measured poses"
            .into(),
        text,
        tables: vec![table],
        figures: vec![Figure {
            name: "calibration-large16-held-out".into(),
            title: "large16: position error at the held-out poses".into(),
            x_label: "held-out pose".into(),
            y_label: "position error (mm)".into(),
            series,
        }],
    })
}

fn rms_max(v: &[f64]) -> (f64, f64) {
    let ok: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    let rms = (ok.iter().map(|x| x * x).sum::<f64>() / ok.len().max(1) as f64).sqrt();
    (rms, ok.iter().fold(0.0, |a: f64, b| a.max(*b)))
}
