//! Levenberg–Marquardt on the stacked pose residuals, restricted to the identifiable
//! subspace.
//!
//! Unknowns `φ` with `θ = S Z φ` (`S` the column equilibration, `Z` an orthonormal basis of
//! the identifiable directions, [`super::identify`]): the steps never move the model along
//! an unidentifiable direction. The damped Gauss–Newton step solves
//! `(J_φᵀ J_φ + μ diag(J_φᵀ J_φ)) δφ = −J_φᵀ r` (`J_φ = J S Z`: at the nominal model
//! `J_φᵀ J_φ` is diagonal, the squared singular values, so Marquardt's scaling damps every
//! direction relative to its own curvature); `μ` follows the gain ratio `ρ` (actual over
//! predicted decrease): `μ ← μ/30` when `ρ > 3/4`, `2μ` when `ρ < 1/4`, `μ ← μν, ν ← 2ν`
//! when the step is rejected. Every trial re-solves the forward problem of
//! every measurement, warm-started at the current predicted poses.

use nalgebra::{DMatrix, DVector};

use super::residuals::{EvalFailure, Evaluation, Problem};
use super::Measurement;

crate::named_enum! {
    /// Outcome of the identification.
    pub enum CalibrationStatus: "calibration status", success = Converged {
        /// The cost stopped decreasing (see [`super::CalibrationSettings::tolerance`]).
        Converged = "converged",
        /// The iteration cap was reached; the parameters are the best found.
        MaxIterations = "max_iterations",
        /// No step decreased the cost any more although the tolerance was not met (e.g. a
        /// trial model whose forward problem fails for some measurement in every direction).
        NotProgressing = "not_progressing",
    }
}

/// Result of [`fit`].
pub(super) struct Fit {
    pub theta: Vec<f64>,
    pub eval: Evaluation,
    pub iterations: usize,
    pub status: CalibrationStatus,
    /// The last trial that could not be evaluated, if any (for the report).
    pub last_failure: Option<EvalFailure>,
}

/// Minimises `½‖r(θ)‖²` from `θ = 0` whose evaluation is `start` (with its Jacobian).
pub(super) fn fit(
    problem: &Problem,
    measurements: &[&Measurement],
    start: Evaluation,
    scale: &DVector<f64>,
    range: &DMatrix<f64>,
    max_iterations: usize,
    tolerance: f64,
) -> Fit {
    let np = scale.len();
    let mut theta = vec![0.0; np];
    let mut eval = start;
    let mut status = CalibrationStatus::MaxIterations;
    let mut last_failure = None;
    let reduced = |ev: &Evaluation| -> DMatrix<f64> {
        let mut j = ev
            .jacobian
            .clone()
            .expect("evaluations in the fit carry a Jacobian");
        for (k, mut c) in j.column_iter_mut().enumerate() {
            c /= scale[k];
        }
        j * range
    };
    let mut jphi = reduced(&eval);
    let mut cost = 0.5 * eval.residual.norm_squared();
    let r = range.ncols();
    // Residual degrees of freedom: cost / dof ≈ σ̂²/2.
    let dof = (eval.residual.len() as f64 - r as f64).max(1.0);
    let mut mu = 1e-3;
    let mut nu = 2.0;
    let mut iterations = 0;
    if r == 0 {
        status = CalibrationStatus::Converged;
    }
    while r > 0 && iterations < max_iterations {
        iterations += 1;
        let a = jphi.transpose() * &jphi;
        let g = jphi.transpose() * &eval.residual;
        if g.amax() <= 1e-15 * (1.0 + cost) {
            status = CalibrationStatus::Converged;
            break;
        }
        let mut damped = a.clone();
        for k in 0..r {
            damped[(k, k)] += mu * a[(k, k)].max(1e-300);
        }
        let Some(chol) = damped.cholesky() else {
            mu *= nu;
            nu *= 2.0;
            continue;
        };
        let dphi = chol.solve(&(-&g));
        let predicted = -(g.dot(&dphi) + 0.5 * dphi.dot(&(&a * &dphi)));
        let dtheta_eq = range * &dphi;
        let trial: Vec<f64> = (0..np)
            .map(|k| theta[k] + dtheta_eq[k] / scale[k])
            .collect();
        let step_small = dtheta_eq.norm() <= 1e-12 * (1.0 + equilibrated_norm(&theta, scale));
        match problem.evaluate(&trial, measurements, &eval.poses, true) {
            Ok(ev) => {
                let new_cost = 0.5 * ev.residual.norm_squared();
                let rho = if predicted > 0.0 {
                    (cost - new_cost) / predicted
                } else {
                    -1.0
                };
                if new_cost < cost && rho > 0.0 {
                    let decrease = cost - new_cost;
                    theta = trial;
                    eval = ev;
                    jphi = reduced(&eval);
                    cost = new_cost;
                    mu *= if rho > 0.75 {
                        1.0 / 30.0
                    } else if rho < 0.25 {
                        2.0
                    } else {
                        1.0
                    };
                    nu = 2.0;
                    if decrease <= tolerance * cost / dof || step_small {
                        status = CalibrationStatus::Converged;
                        break;
                    }
                    continue;
                }
                if step_small || (cost - new_cost).abs() <= tolerance * cost / dof {
                    // At the floor of the forward solves' precision.
                    status = CalibrationStatus::Converged;
                    break;
                }
            }
            Err(e) => last_failure = Some(e),
        }
        mu *= nu;
        nu *= 2.0;
        if !mu.is_finite() || mu > 1e30 {
            status = CalibrationStatus::NotProgressing;
            break;
        }
    }
    Fit {
        theta,
        eval,
        iterations,
        status,
        last_failure,
    }
}

fn equilibrated_norm(theta: &[f64], scale: &DVector<f64>) -> f64 {
    theta
        .iter()
        .zip(scale.iter())
        .map(|(t, s)| (t * s) * (t * s))
        .sum::<f64>()
        .sqrt()
}

/// `σ̂² (J_φᵀ J_φ)⁻¹` mapped back to `θ`: the covariance of the estimate, zero along the
/// fixed directions. `None` if the identifiable part is singular at the final point.
pub(super) fn covariance(
    jac: &DMatrix<f64>,
    scale: &DVector<f64>,
    range: &DMatrix<f64>,
    sigma2: f64,
) -> Option<DMatrix<f64>> {
    let np = scale.len();
    let mut jn = jac.clone();
    for (k, mut c) in jn.column_iter_mut().enumerate() {
        c /= scale[k];
    }
    let jphi = jn * range;
    let inv = (jphi.transpose() * &jphi).cholesky()?.inverse();
    let mut c = range * inv * range.transpose() * sigma2;
    for i in 0..np {
        for k in 0..np {
            c[(i, k)] /= scale[i] * scale[k];
        }
    }
    Some(c)
}
