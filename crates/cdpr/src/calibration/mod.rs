//! Sag-aware calibration from measured poses (SPEC §7.6).
//!
//! A real robot's anchors, attachments, winch zero offsets and cable properties differ from
//! its drawing. Given measurements — the commanded unstrained lengths `l_j` (winch
//! readings), the platform pose a tracker measured, and optionally a payload — this module
//! identifies per-cable parameters so that the model reproduces the measured poses: the
//! true unstrained length is `l_i + length_offset_m_i`, and the platform settles where the
//! forward problem with the chosen cable model puts it ([`crate::sag::sagging_fk`]).
//!
//! * Parameters ([`ParamGroup`]): anchors (3 per cable), attachments (3), length offsets
//!   (1), axial stiffness `EA` (1), linear density (1); written back as per-cable overrides
//!   in `[[cables]]` ([`Calibration::spec`]).
//! * Residuals: pose errors over the motion pattern, orientation weighted into metres
//!   ([`CalibrationSettings::orientation_weight_m`], see `residuals.rs`).
//! * Derivatives: through the equilibrium by the implicit function theorem,
//!   `dq/dθ = −(∂R/∂q)⁻¹ ∂R/∂θ`, both analytic from the per-cable sensitivities
//!   (`derivatives.rs`); no finite differences at all.
//! * Identification: Levenberg–Marquardt restricted to the identifiable subspace; the
//!   unidentifiable directions are found by an SVD of the equilibrated Jacobian at the
//!   nominal model, named, and kept at the nominal values (`identify.rs`, `lm.rs`).
//! * Uncertainty: `Cov = σ̂² (JᵀJ)⁻¹` on the identifiable part at the solution, with
//!   `σ̂² = ‖r‖² / (residuals − identified directions)`; rank and condition reported.

mod checks;
mod derivatives;
mod identify;
mod inverse;
mod lm;
mod params;
mod residuals;
mod stages;
mod summary;
pub mod synthetic;

pub use identify::UnidentifiableDirection;
pub use lm::CalibrationStatus;
pub use params::ParamGroup;

use serde::Serialize;
use thiserror::Error;

use crate::cable::CableModel;
use crate::sag::SagFkSettings;
use crate::{Pose, Robot, RobotSpec};
use params::Layout;
use residuals::Problem;

/// One measurement: what the winches were commanded and where the platform was measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// Commanded unstrained lengths (winch readings), one per cable, m.
    pub lengths_m: Vec<f64>,
    /// Measured platform pose (in B).
    pub pose: Pose,
    /// Point mass at the platform origin during the measurement, kg (≥ 0).
    pub payload_kg: f64,
}

impl Measurement {
    /// The payload as a load on the platform.
    pub fn load(&self) -> crate::statics::Load {
        crate::statics::Load {
            payload_kg: self.payload_kg,
            wrench: [0.0; 6],
        }
    }
}

/// Settings of [`calibrate`].
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationSettings {
    /// Parameter groups to identify. Default [`ParamGroup::DEFAULT`] (anchors, length offsets).
    pub groups: Vec<ParamGroup>,
    /// Cables whose parameters are identified (the others keep their nominal values).
    /// Default `None`: every cable.
    pub cables: Option<Vec<usize>>,
    /// Cable model of the forward problem. Default [`CableModel::ElasticCatenary`].
    pub cable_model: CableModel,
    /// `ℓ`, m: orientation residuals are `ℓ · δθ`. Default `None`: the platform's largest
    /// attachment radius `max |b_i|` (0.1 m if every attachment is at the origin), so an
    /// orientation error counts like the displacement it causes at the attachments.
    pub orientation_weight_m: Option<f64>,
    /// Fraction of the measurements held out of the fit and used to report the prediction
    /// error, in [0, 1). Evenly spread over the rows (row `j` is held out when
    /// `⌊(j+1)F⌋ > ⌊jF⌋`). Default 0.
    pub holdout_fraction: f64,
    /// Levenberg–Marquardt iteration cap. Default 60 (a 60-pose, 64-parameter problem takes
    /// 5–15).
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost `½‖r‖²` by less than `tolerance · σ̂²/2`
    /// (`σ̂²` the residual variance): the step then moves the estimate by about
    /// `√tolerance` standard deviations. Default 1e-3 (3 % of a standard deviation: a
    /// weakly determined `EA` whose cost valley flattens towards an inextensible cable is
    /// otherwise followed for dozens of iterations that change nothing measurable).
    pub tolerance: f64,
    /// Initial trust radius: the largest change of any parameter in the first step, m (the
    /// log of `EA` and density: 0.1 is 10 %). Default `∞`: the first Gauss–Newton step from
    /// the drawing is usually the best one (on tho8 it removes 99.9 % of the cost at once,
    /// even when it moves a weakly determined `EA` a lot); a rejected step bounds the
    /// radius to half its size from then on.
    pub initial_step: f64,
    /// Singular values of the equilibrated Jacobian below this fraction of the largest mark
    /// unidentifiable directions. Default 1e-7: far above round-off (1e-14), far below what
    /// any measured effect gives.
    pub rank_tolerance: f64,
    /// Forward-problem settings.
    pub fk: SagFkSettings,
}

impl Default for CalibrationSettings {
    fn default() -> Self {
        CalibrationSettings {
            groups: ParamGroup::DEFAULT.to_vec(),
            cables: None,
            cable_model: CableModel::ElasticCatenary,
            orientation_weight_m: None,
            holdout_fraction: 0.0,
            max_iterations: 60,
            tolerance: 1e-3,
            initial_step: f64::INFINITY,
            rank_tolerance: 1e-7,
            fk: SagFkSettings::default(),
        }
    }
}

/// Malformed calibration input (a solve that does not converge is a status instead).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CalibrationError {
    /// A measurement that cannot be used with the robot.
    #[error("measurement {index}: {reason}")]
    Measurement {
        /// Index of the measurement (0-based, in the order given).
        index: usize,
        /// Why.
        reason: String,
    },
    /// A setting out of range or a parameter set that cannot be built.
    #[error("{field}: {reason}")]
    Settings {
        /// The setting.
        field: String,
        /// Why.
        reason: String,
    },
    /// Fewer distinct measurements than the parameters need.
    #[error(
        "{distinct} distinct usable measurement(s) give {residuals} residuals for {parameters} \
         parameters: need at least {needed} distinct poses (or fewer parameters)"
    )]
    TooFewMeasurements {
        /// Distinct usable fitting measurements.
        distinct: usize,
        /// Residuals they give.
        residuals: usize,
        /// Parameters asked for.
        parameters: usize,
        /// Distinct measurements needed.
        needed: usize,
    },
}

/// A quantity before and after the calibration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BeforeAfter {
    /// With the nominal model.
    pub before: f64,
    /// With the calibrated model.
    pub after: f64,
}

/// One identified parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterEstimate {
    /// e.g. `cables[3].anchor_m.z`, `cables[0].axial_stiffness_n`.
    pub name: String,
    /// The drawing's value (SI).
    pub nominal: f64,
    /// The estimate (SI).
    pub value: f64,
    /// Its standard deviation (SI; 0 along fixed directions only).
    pub std: f64,
}

/// A measurement left out, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExcludedMeasurement {
    /// Index of the measurement (0-based).
    pub index: usize,
    /// Why.
    pub reason: String,
}

/// Pose errors of a set of measurements, before and after.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseErrors {
    /// Measurements the statistics are over.
    pub measurements: usize,
    /// Those whose forward problem failed with the nominal or the calibrated model (left out
    /// of the numbers).
    pub failed: usize,
    /// RMS position error `√mean |Δr|²`, m.
    pub rms_position_m: BeforeAfter,
    /// Largest position error, m.
    pub max_position_m: BeforeAfter,
    /// RMS rotation angle between predicted and measured orientation, rad.
    pub rms_orientation_rad: BeforeAfter,
}

/// The calibration report (SPEC §7.6; written as JSON by `cdpr calibrate --report`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CalibrationReport {
    /// Outcome of the identification.
    pub status: CalibrationStatus,
    /// Detail when the status is not `converged`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// Cable model of the forward problem.
    pub cable_model: &'static str,
    /// Parameter groups identified.
    pub groups: Vec<ParamGroup>,
    /// Number of parameters.
    pub parameter_count: usize,
    /// Directions identified (fitted): the parameters minus the unidentifiable directions.
    pub identified: usize,
    /// Numerical rank of the equilibrated Jacobian at the solution.
    pub rank: usize,
    /// Its condition number over the identified directions.
    pub condition_number: f64,
    /// Directions the measurements do not determine, kept at the nominal model.
    pub unidentifiable: Vec<UnidentifiableDirection>,
    /// `ℓ`, m (orientation residual weight).
    pub orientation_weight_m: f64,
    /// Levenberg–Marquardt iterations (geometric stage and all-parameter stage together).
    pub iterations: usize,
    /// Noise level estimated from the final residuals, `σ̂`, m.
    pub noise_std_m: f64,
    /// RMS position residual over the fitting measurements, m (SPEC: `rms_residual_m`).
    pub rms_residual_m: BeforeAfter,
    /// Pose errors of the fitting measurements.
    pub fit: PoseErrors,
    /// Pose errors of the held-out measurements (when some are held out).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub holdout: Option<PoseErrors>,
    /// Measurements left out of the fit (the forward problem of the first estimate has no
    /// solution there).
    pub excluded: Vec<ExcludedMeasurement>,
    /// Every identified parameter.
    pub parameters: Vec<ParameterEstimate>,
}

impl CalibrationReport {
    /// The report as pretty-printed JSON (what `cdpr calibrate --report` writes; non-finite
    /// numbers become `null`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a report always serialises")
    }
}

/// The calibrated model and the report.
#[derive(Debug, Clone)]
pub struct Calibration {
    /// The robot file with the estimates written in as per-cable overrides.
    pub spec: RobotSpec,
    /// The calibrated robot.
    pub robot: Robot,
    /// What was identified, how well, and the errors before and after.
    pub report: CalibrationReport,
}

/// Identifies the parameters of `settings.groups` from `measurements` (see the module docs).
pub fn calibrate(
    robot: &Robot,
    measurements: &[Measurement],
    settings: &CalibrationSettings,
) -> Result<Calibration, CalibrationError> {
    checks::check_settings(settings)?;
    for (index, m) in measurements.iter().enumerate() {
        checks::check_measurement(robot, m)
            .map_err(|reason| CalibrationError::Measurement { index, reason })?;
    }
    let layout = Layout::new(robot, &settings.groups, settings.cables.as_deref()).map_err(|e| {
        CalibrationError::Settings {
            field: "parameters".into(),
            reason: e.to_string(),
        }
    })?;
    let weight_m = settings
        .orientation_weight_m
        .unwrap_or_else(|| checks::default_weight(robot));
    let problem = Problem {
        nominal: robot,
        layout: &layout,
        model: settings.cable_model,
        weight_m,
        fk: settings.fk,
    };
    let f = settings.holdout_fraction;
    let held = |j: usize| ((j + 1) as f64 * f).floor() > (j as f64 * f).floor();
    let fit_idx: Vec<usize> = (0..measurements.len()).filter(|&j| !held(j)).collect();
    let hold_idx: Vec<usize> = (0..measurements.len()).filter(|&j| held(j)).collect();
    let np = layout.len();
    checks::enough(measurements, &fit_idx, problem.rows(), np)?;

    let staged = stages::run(&problem, measurements, fit_idx, settings)?;
    let fit = &staged.fit;
    let select =
        |idx: &[usize]| -> Vec<&Measurement> { idx.iter().map(|&j| &measurements[j]).collect() };
    let meas = select(&staged.fit_idx);
    let analysis = &staged.analysis;
    let per_cable = summary::cable_summary(robot, &meas, &staged.start);
    let unidentifiable =
        identify::name_null_space(analysis, robot, &layout, &per_cable, settings.cable_model);
    let jac = fit
        .eval
        .jacobian
        .as_ref()
        .expect("evaluated with a Jacobian");
    let typical: Vec<f64> = layout.params.iter().map(|p| p.typical()).collect();
    let final_analysis = identify::analyse(jac, settings.rank_tolerance, &vec![true; np], &typical);
    let identified = analysis.range.ncols();
    let dof = (fit.eval.residual.len() as f64 - identified as f64).max(1.0);
    let sigma2 = fit.eval.residual.norm_squared() / dof;
    let cov = lm::covariance(jac, &analysis.scale, &analysis.range, sigma2);
    let parameters = layout
        .params
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let t = fit.theta[k];
            let std_theta = cov.as_ref().map_or(f64::NAN, |c| c[(k, k)].max(0.0).sqrt());
            ParameterEstimate {
                name: p.name(),
                nominal: p.nominal,
                value: p.value(t),
                std: std_theta * p.derivative(t).abs(),
            }
        })
        .collect();
    let spec = layout.apply(robot, &fit.theta);
    let calibrated = Robot::from_spec(spec.clone(), "calibrated model").map_err(|e| {
        CalibrationError::Settings {
            field: "robot".into(),
            reason: e.to_string(),
        }
    })?;
    let fit_errors = summary::compare(&problem, &meas, &fit.theta);
    let holdout =
        (!hold_idx.is_empty()).then(|| summary::compare(&problem, &select(&hold_idx), &fit.theta));
    let message = match fit.status {
        CalibrationStatus::Converged => None,
        _ => Some(match &fit.last_failure {
            Some(e) => format!(
                "{} after {} iterations; last rejected trial: measurement {}: {}",
                fit.status.name(),
                fit.iterations,
                staged
                    .fit_idx
                    .get(e.index)
                    .map_or("?".into(), |j| j.to_string()),
                e.reason
            ),
            None => format!("{} after {} iterations", fit.status.name(), fit.iterations),
        }),
    };
    let groups = ParamGroup::normalised(&settings.groups);
    let report = CalibrationReport {
        status: fit.status,
        message,
        cable_model: settings.cable_model.name(),
        groups,
        parameter_count: np,
        identified,
        rank: final_analysis.rank,
        condition_number: final_analysis.condition,
        unidentifiable,
        orientation_weight_m: weight_m,
        iterations: staged.iterations,
        noise_std_m: sigma2.sqrt(),
        rms_residual_m: fit_errors.rms_position_m,
        fit: fit_errors,
        holdout,
        excluded: staged.excluded.clone(),
        parameters,
    };
    Ok(Calibration {
        spec,
        robot: calibrated,
        report,
    })
}

#[cfg(test)]
mod tests;
