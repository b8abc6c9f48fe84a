//! Input checks of [`super::calibrate`]: settings, measurements, whether the data can
//! determine the parameters at all, and the default orientation weight.

use super::{CalibrationError, CalibrationSettings, Measurement};
use crate::Robot;

pub(super) fn check_settings(s: &CalibrationSettings) -> Result<(), CalibrationError> {
    let bad = |field: &str, reason: String| {
        Err(CalibrationError::Settings {
            field: field.into(),
            reason,
        })
    };
    if !(0.0..1.0).contains(&s.holdout_fraction) {
        return bad(
            "holdout_fraction",
            format!("must be in [0, 1), got {}", s.holdout_fraction),
        );
    }
    if let Some(w) = s.orientation_weight_m {
        if !(w.is_finite() && w > 0.0) {
            return bad("orientation_weight_m", format!("must be positive, got {w}"));
        }
    }
    if s.groups.is_empty() {
        return bad("groups", "no parameter group given".into());
    }
    if s.initial_step.is_nan() || s.initial_step <= 0.0 {
        return bad(
            "initial_step",
            format!("must be positive, got {}", s.initial_step),
        );
    }
    if !(s.rank_tolerance.is_finite() && s.rank_tolerance > 0.0 && s.rank_tolerance < 1.0) {
        return bad(
            "rank_tolerance",
            format!("must be in (0, 1), got {}", s.rank_tolerance),
        );
    }
    Ok(())
}

pub(super) fn check_measurement(robot: &Robot, m: &Measurement) -> Result<(), String> {
    if m.lengths_m.len() != robot.cable_count() {
        return Err(format!(
            "{} lengths for a robot with {} cables",
            m.lengths_m.len(),
            robot.cable_count()
        ));
    }
    if let Some((i, l)) = m
        .lengths_m
        .iter()
        .enumerate()
        .find(|(_, l)| !(l.is_finite() && **l > 0.0))
    {
        return Err(format!("l{i} = {l} is not a positive length"));
    }
    if !(m.payload_kg.is_finite() && m.payload_kg >= 0.0) {
        return Err(format!("payload_kg = {} must be ≥ 0", m.payload_kg));
    }
    m.pose.check_for(robot).map_err(|e| format!("pose: {e}"))
}

pub(super) fn default_weight(robot: &Robot) -> f64 {
    let r = robot
        .cables()
        .iter()
        .map(|c| c.attachment_m.norm())
        .fold(0.0, f64::max);
    if r > 1e-3 {
        r
    } else {
        0.1
    }
}

/// Errors out unless the distinct fitting measurements give more residuals than parameters.
pub(super) fn enough(
    all: &[Measurement],
    idx: &[usize],
    rows: usize,
    parameters: usize,
) -> Result<(), CalibrationError> {
    let mut distinct: Vec<&Measurement> = Vec::new();
    for &j in idx {
        let m = &all[j];
        let same = |o: &&Measurement| {
            o.payload_kg == m.payload_kg
                && o.lengths_m
                    .iter()
                    .zip(&m.lengths_m)
                    .all(|(a, b)| (a - b).abs() <= 1e-9)
        };
        if !distinct.iter().any(same) {
            distinct.push(m);
        }
    }
    let residuals = distinct.len() * rows;
    if residuals > parameters {
        Ok(())
    } else {
        Err(CalibrationError::TooFewMeasurements {
            distinct: distinct.len(),
            residuals,
            parameters,
            needed: parameters / rows + 1,
        })
    }
}
