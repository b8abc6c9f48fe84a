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
//! when the step is rejected. A trust radius `δ` bounds the largest change of any parameter
//! per step (m, or the log of `EA` and density; μ is raised until the step fits): on a
//! robot whose measurements leave a direction weakly determined, the first Gauss–Newton
//! step from the drawing can otherwise move anchors by decimetres into models where some
//! measurement has no equilibrium. `δ` starts at [`super::CalibrationSettings::initial_step`],
//! grows ×4 (to at least four times the step) after a good step (`ρ > 3/4`), halves after a
//! poor one and becomes half the step after a rejection. Every trial re-solves the forward problem of
//! every measurement, warm-started at its predicted pose to first order, `q + (∂q/∂θ) δθ`.

use nalgebra::{DMatrix, DVector};

use super::residuals::{EvalFailure, Evaluation};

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

/// The model evaluation a fit minimises: residuals (and Jacobian) at `θ`, each
/// measurement's solve started from the given poses.
pub(super) type Evaluate<'a> =
    dyn Fn(&[f64], &[crate::Pose]) -> Result<Evaluation, EvalFailure> + 'a;

/// Minimises `½‖r(θ)‖²` from `theta` whose evaluation is `start` (with its Jacobian).
/// `radius` is the initial step bound (largest change of any `θ_k`, m or log units).
#[allow(clippy::too_many_arguments)]
pub(super) fn fit(
    evaluate: &Evaluate,
    rows: &[usize],
    theta: Vec<f64>,
    start: Evaluation,
    scale: &DVector<f64>,
    range: &DMatrix<f64>,
    max_iterations: usize,
    tolerance: f64,
    radius: f64,
) -> Fit {
    let np = scale.len();
    let mut theta = theta;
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
    let (mut mu, mut nu, mut delta) = (1e-3, 2.0, radius);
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
        // The damped step, with μ raised until no parameter moves by more than δ.
        let mut step = None;
        for _ in 0..40 {
            let mut damped = a.clone();
            for k in 0..r {
                damped[(k, k)] += mu * a[(k, k)].max(1e-300);
            }
            if let Some(chol) = damped.cholesky() {
                let dphi = chol.solve(&(-&g));
                let dtheta = (range * &dphi).component_div(scale);
                if dtheta.amax() <= delta {
                    step = Some((dphi, dtheta));
                    break;
                }
            }
            mu = (4.0 * mu).max(1e-12);
        }
        let Some((dphi, dtheta)) = step else {
            status = CalibrationStatus::NotProgressing;
            break;
        };
        let predicted = -(g.dot(&dphi) + 0.5 * dphi.dot(&(&a * &dphi)));
        let trial: Vec<f64> = (0..np).map(|k| theta[k] + dtheta[k]).collect();
        let size = dtheta.amax();
        let step_small = size <= 1e-13 * (1.0 + theta.iter().fold(0.0, |m: f64, t| m.max(t.abs())));
        let guesses = eval.predict(rows, &dtheta);
        match evaluate(&trial, &guesses) {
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
                    if rho > 0.75 {
                        mu /= 30.0;
                        delta = delta.max(4.0 * size);
                    } else if rho < 0.25 {
                        mu *= 2.0;
                        delta = 0.5 * delta.max(size);
                    }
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
        // Rejected: a shorter, more damped step.
        mu *= nu;
        nu *= 2.0;
        delta = 0.5 * size;
        if !mu.is_finite() || mu > 1e30 || delta < 1e-14 {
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
