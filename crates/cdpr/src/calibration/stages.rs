//! The order of the fits, from the drawing to the estimate.
//!
//! 1. **Start** ([`super::inverse`]): the drawing, or the inverse-problem start (cable by
//!    cable, the geometry that makes the commanded lengths match the measured poses), the
//!    one whose forward problem fails for the fewest measurements, then the one with the
//!    smaller pose residuals. A drawing whose offsets are centimetres off leaves stiff
//!    cables slack or overloaded by kilonewtons at the measured poses, and the forward
//!    problem of some measurements then has no equilibrium near them; the inverse start
//!    needs no forward solve. Measurements that still fail are left out (and reported).
//! 2. **Pose residuals, geometric parameters** (anchors, attachments, offsets): the forward
//!    problem of every measurement.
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
use crate::Pose;

/// What the stages leave.
pub(super) struct Staged {
    /// The last fit.
    pub fit: Fit,
    /// The last stage's analysis (at its start).
    pub analysis: Analysis,
    /// The last stage's starting evaluation (for naming the null space).
    pub start: Evaluation,
    /// Iterations of all stages.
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

    let theta0 = vec![0.0; np];

    // 1. The start: of the drawing and the inverse-problem start, the one whose forward
    //    problem fails for the fewest measurements, then the one with the smaller pose
    //    residuals. The measurements that fail there are left out.
    let meas = select(&fit_idx);
    let mut candidates = vec![theta0];
    candidates.extend(super::inverse::start(
        problem.nominal,
        layout,
        problem.model,
        &meas,
    ));
    let (theta, failures) = candidates
        .into_iter()
        .map(|t| {
            let (failures, cost) = assess(problem, &meas, &t);
            (t, failures, cost)
        })
        .min_by(|a, b| a.1.len().cmp(&b.1.len()).then(a.2.total_cmp(&b.2)))
        .map(|(t, f, _)| (t, f))
        .expect("at least the drawing");
    let mut excluded = Vec::new();
    for (k, reason) in failures.into_iter().rev() {
        excluded.push(ExcludedMeasurement {
            index: fit_idx[k],
            reason,
        });
        fit_idx.remove(k);
    }
    excluded.reverse();
    super::checks::enough(all, &fit_idx, problem.rows(), np)?;
    let meas = select(&fit_idx);
    let guesses: Vec<Pose> = meas.iter().map(|m| m.pose).collect();
    let mut theta = theta;
    let mut start = problem
        .evaluate(&theta, &meas, &guesses, true)
        .map_err(|e| CalibrationError::Settings {
            field: "robot".into(),
            reason: e.reason,
        })?;

    // 2. The pose-residual stages.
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

/// The measurements (positions in `meas`, with the reason) whose forward problem fails at
/// `theta`, and the cost `‖r‖²` of the others (each started from its measured pose).
fn assess(problem: &Problem, meas: &[&Measurement], theta: &[f64]) -> (Vec<(usize, String)>, f64) {
    let mut failures = Vec::new();
    let mut cost = 0.0;
    for (k, m) in meas.iter().enumerate() {
        match problem.evaluate(theta, &[*m], &[m.pose], false) {
            Ok(ev) => cost += ev.residual.norm_squared(),
            Err(e) => failures.push((k, e.reason)),
        }
    }
    (failures, cost)
}
