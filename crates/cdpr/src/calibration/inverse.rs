//! A start for the fit from the inverse problem: cable by cable, the geometric parameters
//! that make the commanded lengths match the measured poses.
//!
//! At each measured pose the drawing's coupled sag IK (the settings' cable model, QPA with
//! `τ_ref = τ_min`, the measurement's payload) gives each cable's sag-and-stretch correction
//! `Δ_ij = L0_ij − |a_i − M_ij|` — the part of the unstrained length that is not chord,
//! held fixed here. Then for each cable alone its anchor, attachment and offset (whichever
//! are identified) minimise
//!
//! ```text
//! Σ_j ( |a_i − r_j − R_j b_i| + Δ_ij − (l_ij + o_i) )²
//! ```
//!
//! by a few Gauss–Newton steps (a minimum-norm step where a cable's data leave a direction
//! free). No forward solve is involved, so a drawing whose errors leave cables slack or
//! overloaded at the measured poses — where the forward problem of some measurements has no
//! equilibrium near the measured pose — still gets a start within the stretch and sag
//! differences the unknown tension distribution makes (for stiff cables a fraction of a
//! millimetre, against centimetre-scale errors). The classical straight-cable calibration
//! is this with `Δ = 0`.

use nalgebra::{DMatrix, DVector};

use super::params::{Layout, ParamKind};
use super::Measurement;
use crate::cable::CableModel;
use crate::pipeline::{IkStatus, Pipeline, PipelineSettings};
use crate::sag::Coupling;
use crate::Robot;

/// The start `θ` (material parameters 0), or `None` if no measured pose has an IK solution.
pub(super) fn start(
    robot: &Robot,
    layout: &Layout,
    model: CableModel,
    measurements: &[&Measurement],
) -> Option<Vec<f64>> {
    let m = robot.cable_count();
    // Per measurement: the correction of every cable (`None`: no IK solution there).
    let settings = PipelineSettings {
        cable: model,
        coupling: Coupling::Coupled,
        ..PipelineSettings::default()
    };
    let mut pipeline = Pipeline::new(robot, settings);
    let mut corrections: Vec<Option<Vec<f64>>> = Vec::with_capacity(measurements.len());
    for meas in measurements {
        if model == CableModel::Straight {
            corrections.push(Some(vec![0.0; m]));
            continue;
        }
        pipeline.set_load(meas.load());
        let report = pipeline.solve(robot, &meas.pose.to_array());
        corrections.push((report.status == IkStatus::Ok).then(|| {
            (pipeline.cable_solutions().iter())
                .zip(&pipeline.straight().chord_m)
                .map(|(c, chord)| c.length_m - chord)
                .collect()
        }));
    }
    if corrections.iter().all(Option::is_none) {
        return None;
    }
    let mut theta = vec![0.0; layout.len()];
    for (i, cable) in robot.cables().iter().enumerate() {
        let own: Vec<usize> = (layout.by_cable[i].iter().copied())
            .filter(|&p| !layout.params[p].kind.is_material())
            .collect();
        if own.is_empty() {
            continue;
        }
        let (mut a, mut b, mut o) = (cable.anchor_m, cable.attachment_m, cable.length_offset_m);
        for _ in 0..8 {
            let rows: Vec<(f64, Vec<f64>)> = measurements
                .iter()
                .zip(&corrections)
                .filter_map(|(meas, corr)| {
                    let corr = corr.as_ref()?;
                    let rot = meas.pose.rotation();
                    let l = a - meas.pose.position_m - rot * b;
                    let len = l.norm();
                    let u = l / len;
                    let r = len + corr[i] - (meas.lengths_m[i] + o);
                    let grad = own
                        .iter()
                        .map(|&p| match layout.params[p].kind {
                            ParamKind::Anchor(k) => u[k],
                            ParamKind::Attachment(k) => -u.dot(&rot.matrix().column(k)),
                            _ => -1.0,
                        })
                        .collect();
                    Some((r, grad))
                })
                .collect();
            let jac = DMatrix::from_fn(rows.len(), own.len(), |r, c| rows[r].1[c]);
            let res = DVector::from_iterator(rows.len(), rows.iter().map(|r| r.0));
            let step = jac.svd(true, true).solve(&(-res), 1e-9).ok()?;
            for (c, &p) in own.iter().enumerate() {
                match layout.params[p].kind {
                    ParamKind::Anchor(k) => a[k] += step[c],
                    ParamKind::Attachment(k) => b[k] += step[c],
                    _ => o += step[c],
                }
            }
            if step.amax() < 1e-10 {
                break;
            }
        }
        for &p in &own {
            theta[p] = match layout.params[p].kind {
                ParamKind::Anchor(k) => a[k] - cable.anchor_m[k],
                ParamKind::Attachment(k) => b[k] - cable.attachment_m[k],
                _ => o - cable.length_offset_m,
            };
        }
    }
    theta.iter().all(|t| t.is_finite()).then_some(theta)
}
