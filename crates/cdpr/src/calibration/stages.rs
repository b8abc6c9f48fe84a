//! The order of the fits, from the drawing to the estimate.
//!
//! 1. **Equilibrium stage** (sagging and elastic models; geometric parameters): the poses
//!    one Newton step from the measured ones ([`Problem::evaluate_linearized`]) — no
//!    forward solve, so no lost equilibrium in a model far from the truth. It brings a
//!    drawing whose errors leave cables slack or overloaded at the measured poses near the
//!    estimate; where it does not help (stiff cables, drawing far off), the drawing stays
//!    the start: the better of the two, judged by the pose residuals, starts stage 2.
//! 2. **Pose residuals, geometric parameters** (anchors, attachments, offsets): the forward
//!    problem of every measurement. Measurements whose forward problem has no solution at
//!    the start are left out (and reported).
//! 3. **Pose residuals, all parameters** (adding `EA` and density): from the geometric
//!    estimate, where the cables carry the tensions they carry on the robot — at the drawing
//!    a cable the wrong offsets leave slack shows no stiffness at all, and its `EA` looks
//!    unidentifiable or, equilibrated, sends the first steps to absurd values.
//!
//! The identifiability analysis of the last stage (at its start) names and fixes the
//! unidentifiable directions and gives the covariance.

use super::identify::{self, Analysis};
use super::lm::{self, Fit};
use super::residuals::{Evaluation, Problem};
use super::{CalibrationError, CalibrationSettings, ExcludedMeasurement, Measurement};
use crate::cable::CableModel;
use crate::Pose;

/// What the stages leave.
pub(super) struct Staged {
    /// The last fit.
    pub fit: Fit,
    /// The last stage's analysis (at its start).
    pub analysis: Analysis,
    /// The last stage's starting evaluation (for naming the null space).
    pub start: Evaluation,
    /// Iterations of the equilibrium stage.
    pub equilibrium_iterations: usize,
    /// Iterations of the pose-residual stages.
    pub iterations: usize,
    /// Measurements left out.
    pub excluded: Vec<ExcludedMeasurement>,
    /// The fitting measurements kept (indices into the given ones).
    pub fit_idx: Vec<usize>,
}

/// Runs the stages on the measurements `fit_idx` of `all`.
pub(super) fn run(
    problem: &Problem,
    all: &[Measurement],
    mut fit_idx: Vec<usize>,
    settings: &CalibrationSettings,
) -> Result<Staged, CalibrationError> {
    let layout = problem.layout;
    let np = layout.len();
    let rows = problem.nominal.motion().rows();
    let typical: Vec<f64> = layout.params.iter().map(|p| p.typical()).collect();
    let geometric: Vec<bool> = layout
        .params
        .iter()
        .map(|p| !p.kind.is_material())
        .collect();
    let everything = vec![true; np];
    let mut stages: Vec<&[bool]> = Vec::new();
    if geometric.iter().any(|&g| g) && geometric.iter().any(|&g| !g) {
        stages.push(&geometric);
    }
    stages.push(&everything);
    let select = |idx: &[usize]| -> Vec<&Measurement> { idx.iter().map(|&j| &all[j]).collect() };
    let fit = |evaluate: &lm::Evaluate, theta: Vec<f64>, start: Evaluation, a: &Analysis| {
        lm::fit(
            evaluate,
            rows,
            theta,
            start,
            &a.scale,
            &a.range,
            settings.max_iterations,
            settings.tolerance,
            settings.initial_step,
        )
    };

    // 1. The equilibrium stage.
    let theta0 = vec![0.0; np];
    let mut theta1 = None;
    let mut equilibrium_iterations = 0;
    if problem.model != CableModel::Straight {
        let meas = select(&fit_idx);
        if let Ok(ev) = problem.evaluate_linearized(&theta0, &meas) {
            let jac = ev.jacobian.as_ref().expect("with a Jacobian");
            let a = identify::analyse(jac, settings.rank_tolerance, stages[0], &typical);
            let evaluate = |t: &[f64], _: &[Pose]| problem.evaluate_linearized(t, &meas);
            let f = fit(&evaluate, theta0.clone(), ev, &a);
            equilibrium_iterations = f.iterations;
            theta1 = Some(f.theta);
        }
    }

    // 2. The start of the pose-residual stages: the better of the drawing and stage 1.
    let mut excluded = Vec::new();
    let (mut theta, mut start) = loop {
        let meas = select(&fit_idx);
        let guesses: Vec<Pose> = meas.iter().map(|m| m.pose).collect();
        let cost = |r: &Result<Evaluation, _>| match r {
            Ok(e) => e.residual.norm_squared(),
            Err(_) => f64::INFINITY,
        };
        let at0 = problem.evaluate(&theta0, &meas, &guesses, true);
        let (theta, result) = match &theta1 {
            Some(t1) => {
                let at1 = problem.evaluate(t1, &meas, &guesses, true);
                if cost(&at1) <= cost(&at0) {
                    (t1.clone(), at1)
                } else {
                    (theta0.clone(), at0)
                }
            }
            None => (theta0.clone(), at0),
        };
        match result {
            Ok(ev) => break (theta, ev),
            Err(e) if e.index < fit_idx.len() => {
                excluded.push(ExcludedMeasurement {
                    index: fit_idx[e.index],
                    reason: e.reason,
                });
                fit_idx.remove(e.index);
                super::checks::enough(all, &fit_idx, problem.rows(), np)?;
            }
            Err(e) => {
                return Err(CalibrationError::Settings {
                    field: "robot".into(),
                    reason: e.reason,
                })
            }
        }
    };

    // 3. The pose-residual stages.
    let meas = select(&fit_idx);
    let evaluate = |t: &[f64], g: &[Pose]| problem.evaluate(t, &meas, g, true);
    let mut iterations = 0;
    for (k, active) in stages.iter().enumerate() {
        let jac = start.jacobian.as_ref().expect("evaluated with a Jacobian");
        let a = identify::analyse(jac, settings.rank_tolerance, active, &typical);
        let f = fit(&evaluate, theta.clone(), start.clone(), &a);
        iterations += f.iterations;
        if k + 1 == stages.len() {
            return Ok(Staged {
                fit: f,
                analysis: a,
                start,
                equilibrium_iterations,
                iterations,
                excluded,
                fit_idx,
            });
        }
        // The next stage starts where this one ended.
        theta = f.theta;
        start = f.eval;
    }
    unreachable!("the last stage returns")
}
