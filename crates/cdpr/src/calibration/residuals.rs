//! The pose residuals of a candidate model and their Jacobian with respect to the
//! parameters.
//!
//! For measurement `j` the model predicts the pose `q_j(θ)` where the platform settles under
//! the commanded lengths (plus the offsets) and the measurement's payload; the residual is
//! the pose error over the motion pattern's components, in metres:
//!
//! ```text
//! position:     Δr = r_pred − r_meas                                  (m)
//! orientation:  ℓ · δθ,  δθ = log(R_pred R_measᵀ) ∈ ℝ³ (3R3T, in B)   (rad × ℓ = m)
//!               ℓ · (α_pred − α_meas) on the angle rows of the other patterns
//! ```
//!
//! `ℓ` ([`super::CalibrationSettings::orientation_weight_m`]) turns radians into the metres
//! a rotation moves a point at distance `ℓ` from the platform origin; the default, the
//! platform's largest attachment radius, weights a measured orientation like the positions
//! of the attachment points it implies. `∂δθ/∂α = J_l⁻¹(δθ) E(α)` (`J_l` the left Jacobian
//! of SO(3), `E` the Euler-rate matrix).

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::derivatives::{equilibrium_jacobians, straight_pose_derivative};
use super::params::Layout;
use super::Measurement;
use crate::cable::{cable_solvers, CableModel, CableSolver};
use crate::kinematics::{euler_rate_matrix, forward_kinematics, FkSettings, FkStatus};
use crate::sag::{sagging_fk, SagFkSettings, SagFkSolution};
use crate::{Pose, Robot};

/// Predicted poses, stacked weighted residuals and (optionally) their Jacobian.
#[derive(Debug, Clone)]
pub(super) struct Evaluation {
    /// Predicted pose per measurement.
    pub poses: Vec<Pose>,
    /// Per measurement: mean platform-end tension of each cable, N (NaN for straight).
    pub tensions_n: Vec<Vec<f64>>,
    /// Stacked residuals, `n` per measurement, m.
    pub residual: DVector<f64>,
    /// `∂residual/∂θ` (rows × parameters), when asked for.
    pub jacobian: Option<DMatrix<f64>>,
    /// `∂q/∂θ` of the pattern's pose components (same rows), with the Jacobian: predicts
    /// the poses of the next trial model, the warm starts of its forward solves.
    pub pose_jacobian: Option<DMatrix<f64>>,
}

impl Evaluation {
    /// The poses to first order at `θ + δθ`: `q + (∂q/∂θ) δθ` (the current poses without a
    /// pose Jacobian, or where the prediction is not a valid pose).
    pub(super) fn predict(&self, rows: &[usize], dtheta: &DVector<f64>) -> Vec<Pose> {
        let Some(pj) = &self.pose_jacobian else {
            return self.poses.clone();
        };
        let dq = pj * dtheta;
        let n = rows.len();
        self.poses
            .iter()
            .enumerate()
            .map(|(j, p)| {
                let mut q = p.to_array();
                for (a, &k) in rows.iter().enumerate() {
                    q[k] += dq[j * n + a];
                }
                Pose::from_slice(&q).unwrap_or(*p)
            })
            .collect()
    }
}

/// Why a candidate model cannot be evaluated.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct EvalFailure {
    /// Index into the measurements given.
    pub index: usize,
    /// What went wrong.
    pub reason: String,
}

/// One measurement's predicted pose, its cable tensions and (with the Jacobian) `∂q/∂θ`.
type Prediction = (Pose, Vec<f64>, Option<DMatrix<f64>>);

/// The problem data shared by every evaluation.
pub(super) struct Problem<'a> {
    pub nominal: &'a Robot,
    pub layout: &'a Layout,
    pub model: CableModel,
    pub weight_m: f64,
    pub fk: SagFkSettings,
}

impl Problem<'_> {
    /// The candidate robot at `theta`, or why it is not a valid robot.
    pub(super) fn robot(&self, theta: &[f64]) -> Result<Robot, String> {
        let spec = self.layout.apply(self.nominal, theta);
        Robot::from_spec(spec, "calibrated model").map_err(|e| e.to_string())
    }

    /// Residuals rows per measurement.
    pub(super) fn rows(&self) -> usize {
        self.nominal.motion().rows().len()
    }

    /// Predicts every measurement at `theta`, each solve started from `guesses[j]`.
    ///
    /// [`Evaluation::predict`] of the last evaluation gives the best guesses for a nearby
    /// `theta`.
    pub(super) fn evaluate(
        &self,
        theta: &[f64],
        measurements: &[&Measurement],
        guesses: &[Pose],
        with_jacobian: bool,
    ) -> Result<Evaluation, EvalFailure> {
        let robot = self.robot(theta).map_err(|reason| EvalFailure {
            index: usize::MAX,
            reason,
        })?;
        let solvers = cable_solvers(&robot, self.model);
        let n = self.rows();
        let count = measurements.len();
        let mut residual = DVector::zeros(n * count);
        let mut jacobian = with_jacobian.then(|| DMatrix::zeros(n * count, self.layout.len()));
        let mut pose_jacobian = jacobian.clone();
        let mut poses = Vec::with_capacity(count);
        let mut tensions_n = Vec::with_capacity(count);
        for (j, meas) in measurements.iter().enumerate() {
            let fail = |reason: String| EvalFailure { index: j, reason };
            let (pose, tensions, dq) = self
                .predict(&robot, &solvers, meas, &guesses[j], with_jacobian)
                .map_err(fail)?;
            let (res, dres_dq) = pose_residual(&robot, &pose, &meas.pose, self.weight_m);
            residual.rows_mut(j * n, n).copy_from(&res);
            if let (Some(jac), Some(pj)) = (jacobian.as_mut(), pose_jacobian.as_mut()) {
                let dq = dq.ok_or_else(|| {
                    fail("the equilibrium is singular at the predicted pose".into())
                })?;
                jac.rows_mut(j * n, n).copy_from(&(dres_dq * &dq));
                pj.rows_mut(j * n, n).copy_from(&dq);
            }
            tensions_n.push(tensions);
            poses.push(pose);
        }
        Ok(Evaluation {
            poses,
            tensions_n,
            residual,
            jacobian,
            pose_jacobian,
        })
    }

    /// One measurement's predicted pose (the forward problem of `robot`, started from
    /// `guess`), the cable tensions and (with the Jacobian) `∂q/∂θ`.
    fn predict(
        &self,
        robot: &Robot,
        solvers: &[CableSolver],
        meas: &Measurement,
        guess: &Pose,
        with_jacobian: bool,
    ) -> Result<Prediction, String> {
        let load = meas.load();
        // From the warm start; if that fails (a trial model far from the last one), from the
        // measured pose. (Never from a default start: with slack-prone heavy cables it may
        // settle in another equilibrium than the measured one.)
        let solve = |guess: &Pose| match self.model {
            CableModel::Straight => straight_fk(robot, &meas.lengths_m, guess),
            model => sagging_fk(robot, model, &meas.lengths_m, &load, Some(guess), &self.fk),
        };
        // An equilibrium to within 1e-9 of the weight is one, whatever status the Newton
        // iteration ended with (it reports `singular` when it stalls at round-off with a step
        // above its step tolerance, as it may on a poorly conditioned pose).
        let weight_n = (robot.platform().mass_kg + meas.payload_kg) * robot.gravity_m_s2().norm();
        let usable = |s: &SagFkSolution| {
            s.status == FkStatus::Converged || s.residual <= 1e-9 * weight_n.max(1.0)
        };
        let mut sol = solve(guess).map_err(|e| e.to_string())?;
        if !usable(&sol) {
            if let Ok(s) = solve(&meas.pose) {
                sol = s;
            }
        }
        if !usable(&sol) {
            return Err(format!(
                "forward problem {} (residual {:.3e})",
                sol.status.name(),
                sol.residual
            ));
        }
        let dq = if !with_jacobian {
            None
        } else if self.model == CableModel::Straight {
            straight_pose_derivative(robot, &sol.pose, self.layout)
        } else {
            equilibrium_jacobians(robot, solvers, &sol.pose, &sol.cables, self.layout)
                .and_then(|e| e.pose_derivative())
        };
        let tensions = sol.cables.iter().map(|c| c.tension_n).collect();
        Ok((sol.pose, tensions, dq))
    }
}

/// The straight-cable pose of the commands (plus the offsets): the least-squares fit of the
/// chords from `guess`. Lengths a sagging robot produced are inconsistent for a rigid
/// geometry, so the fit stops on no progress, not on a zero residual: it is accepted
/// (as converged) unless singular, after at most 25 iterations from the warm start (it
/// reaches the round-off floor in under ten).
fn straight_fk(
    robot: &Robot,
    lengths_m: &[f64],
    guess: &Pose,
) -> Result<SagFkSolution, crate::PoseError> {
    let true_lengths: Vec<f64> = (lengths_m.iter().zip(robot.cables()))
        .map(|(l, c)| l + c.length_offset_m)
        .collect();
    let settings = FkSettings {
        max_iterations: 25,
        ..FkSettings::default()
    };
    let sol = forward_kinematics(robot, &true_lengths, Some(guess), &settings)?;
    Ok(SagFkSolution {
        pose: sol.pose,
        status: match sol.status {
            FkStatus::Singular => FkStatus::Singular,
            _ => FkStatus::Converged,
        },
        residual: sol.residual_m,
        iterations: sol.iterations,
        cables: Vec::new(),
        alternatives: Vec::new(),
    })
}

/// The weighted residual of `pred` against `meas` (pattern rows) and its derivative with
/// respect to the pattern components of `pred` (see the module docs).
pub(super) fn pose_residual(
    robot: &Robot,
    pred: &Pose,
    meas: &Pose,
    weight_m: f64,
) -> (DVector<f64>, DMatrix<f64>) {
    let rows = robot.motion().rows();
    let n = rows.len();
    let mut res = DVector::zeros(n);
    let mut d = DMatrix::zeros(n, n);
    let full = rows.len() == 6;
    let (dth, dth_da) = if full {
        let err = pred.rotation() * meas.rotation().inverse();
        let phi = err.scaled_axis();
        (
            phi,
            left_jacobian_inverse(&phi) * euler_rate_matrix(&pred.angles_rad),
        )
    } else {
        (pred.angles_rad - meas.angles_rad, Matrix3::identity())
    };
    for (a, &k) in rows.iter().enumerate() {
        if k < 3 {
            res[a] = pred.position_m[k] - meas.position_m[k];
            d[(a, a)] = 1.0;
        } else {
            res[a] = weight_m * dth[k - 3];
            for (b, &l) in rows.iter().enumerate() {
                if l >= 3 {
                    d[(a, b)] = weight_m * dth_da[(k - 3, l - 3)];
                }
            }
        }
    }
    (res, d)
}

/// Position error `|Δr|` (m) and rotation angle between the two orientations (rad).
pub(super) fn pose_errors(pred: &Pose, meas: &Pose) -> (f64, f64) {
    let dp = (pred.position_m - meas.position_m).norm();
    let dr = (pred.rotation() * meas.rotation().inverse()).angle();
    (dp, dr)
}

/// `J_l⁻¹(φ) = I − ½[φ]× + (1/θ² − (1 + cos θ)/(2θ sin θ)) [φ]×²`, the series for small θ.
fn left_jacobian_inverse(phi: &Vector3<f64>) -> Matrix3<f64> {
    let th = phi.norm();
    let k = phi.cross_matrix();
    let c = if th < 1e-4 {
        1.0 / 12.0 + th * th / 720.0
    } else {
        1.0 / (th * th) - (1.0 + th.cos()) / (2.0 * th * th.sin())
    };
    Matrix3::identity() - 0.5 * k + c * k * k
}
