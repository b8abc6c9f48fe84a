//! Forward kinematics with straight cables: the pose whose chord lengths equal the given
//! lengths, by Levenberg–Marquardt on the length residuals `|l_i(x)| − L_i` over the motion
//! pattern's pose components, with the analytic Jacobian.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::Pose;
use crate::{PoseError, Robot};

crate::named_enum! {
    /// Outcome of a forward-kinematics solve.
    pub enum FkStatus: "forward kinematics status", success = Converged {
        /// Residual below the tolerance.
        Converged = "converged",
        /// Iteration limit reached; the pose is the best found.
        MaxIterations = "max_iterations",
        /// The Jacobian lost rank (the lengths do not determine the pose here).
        Singular = "singular",
    }
}

/// Settings of [`forward_kinematics`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkSettings {
    /// Stop when the largest length residual is below this, m. Default `1e-12`: far below
    /// any winch resolution, still above round-off for 10–100 m cables.
    pub tolerance_m: f64,
    /// Iteration limit. Default 100 (converged poses take 5–15).
    pub max_iterations: usize,
}

impl Default for FkSettings {
    fn default() -> Self {
        FkSettings {
            tolerance_m: 1e-12,
            max_iterations: 100,
        }
    }
}

/// A forward-kinematics result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkSolution {
    /// The pose found (components outside the motion pattern are 0).
    pub pose: Pose,
    /// Status.
    pub status: FkStatus,
    /// Largest `| |l_i| − L_i |`, m.
    pub residual_m: f64,
    /// Iterations used.
    pub iterations: usize,
}

/// The default initial pose: the centroid of the anchors, lowered below them when they all
/// hang at one height (a suspended robot), so the solve starts on the physical side.
pub fn default_guess(robot: &Robot, lengths_m: &[f64]) -> Pose {
    let m = robot.cable_count() as f64;
    let mut c = robot
        .cables()
        .iter()
        .map(|c| c.anchor_m)
        .sum::<Vector3<f64>>()
        / m;
    let zmin = robot
        .cables()
        .iter()
        .map(|c| c.anchor_m.z)
        .fold(f64::INFINITY, f64::min);
    let zmax = robot
        .cables()
        .iter()
        .map(|c| c.anchor_m.z)
        .fold(f64::NEG_INFINITY, f64::max);
    if zmax - zmin < 1e-9 && robot.motion().rows().contains(&2) {
        let mean_len = lengths_m.iter().sum::<f64>() / m;
        c.z -= 0.7 * mean_len;
    }
    let mut a = [c.x, c.y, c.z, 0.0, 0.0, 0.0];
    let rows = robot.motion().rows();
    for (k, v) in a.iter_mut().enumerate() {
        if !rows.contains(&k) {
            *v = 0.0;
        }
    }
    Pose::from_slice(&a).expect("finite guess")
}

fn skew(v: Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Residuals `|l_i| − L_i` and their Jacobian with respect to the pattern's components.
fn residuals(
    robot: &Robot,
    q: &[f64; 6],
    lengths: &[f64],
    r: &mut DVector<f64>,
    jac: &mut DMatrix<f64>,
) {
    let (rx, ry, rz) = (q[3], q[4], q[5]);
    let rot_x = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), rx).into_inner();
    let rot_y = nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), ry).into_inner();
    let rot_z = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), rz).into_inner();
    let rot = rot_z * rot_y * rot_x;
    let d_rot = [
        rot * skew(Vector3::x()),
        rot_z * skew(Vector3::y()) * rot_y * rot_x,
        skew(Vector3::z()) * rot,
    ];
    let p = Vector3::new(q[0], q[1], q[2]);
    let rows = robot.motion().rows();
    for (i, c) in robot.cables().iter().enumerate() {
        let l = c.anchor_m - p - rot * c.attachment_m;
        let len = l.norm().max(1e-300);
        let u = l / len;
        r[i] = len - lengths[i];
        for (col, &k) in rows.iter().enumerate() {
            jac[(i, col)] = if k < 3 {
                -u[k]
            } else {
                -u.dot(&(d_rot[k - 3] * c.attachment_m))
            };
        }
    }
}

/// Solves forward kinematics for `lengths_m` (one per cable) from `guess` (default:
/// [`default_guess`]).
pub fn forward_kinematics(
    robot: &Robot,
    lengths_m: &[f64],
    guess: Option<&Pose>,
    settings: &FkSettings,
) -> Result<FkSolution, PoseError> {
    let m = robot.cable_count();
    if lengths_m.len() != m {
        return Err(PoseError::DimensionMismatch {
            expected: m,
            got: lengths_m.len(),
        });
    }
    for (i, &l) in lengths_m.iter().enumerate() {
        if !l.is_finite() || l < 0.0 {
            return Err(PoseError::NotFinite {
                component: format!("L{i}"),
                value: l,
            });
        }
    }
    let start = match guess {
        Some(g) => {
            g.check_for(robot)?;
            *g
        }
        None => default_guess(robot, lengths_m),
    };
    let rows = robot.motion().rows();
    let n = rows.len();
    let mut q = start.to_array();
    let mut r = DVector::zeros(m);
    let mut jac = DMatrix::zeros(m, n);
    residuals(robot, &q, lengths_m, &mut r, &mut jac);
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    let mut status = FkStatus::MaxIterations;
    let mut iterations = 0;
    while iterations < settings.max_iterations {
        if r.amax() <= settings.tolerance_m {
            status = FkStatus::Converged;
            break;
        }
        iterations += 1;
        let jtj = jac.transpose() * &jac;
        let g = jac.transpose() * &r;
        let mut improved = false;
        for _ in 0..30 {
            let mut a = jtj.clone();
            for k in 0..n {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-9);
            }
            let Some(step) = a.cholesky().map(|c| c.solve(&(-&g))) else {
                lambda *= 10.0;
                continue;
            };
            let mut q_new = q;
            for (col, &k) in rows.iter().enumerate() {
                q_new[k] += step[col];
            }
            let mut r_new = DVector::zeros(m);
            let mut jac_new = DMatrix::zeros(m, n);
            residuals(robot, &q_new, lengths_m, &mut r_new, &mut jac_new);
            let cost_new = r_new.norm_squared();
            if cost_new.is_finite() && cost_new <= cost {
                q = q_new;
                r = r_new;
                jac = jac_new;
                cost = cost_new;
                lambda = (lambda * 0.2).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    if status != FkStatus::Converged {
        let sv = jac.clone().svd(false, false).singular_values;
        let smax = sv.max();
        let smin = sv.min();
        if smin <= 1e-10 * smax.max(1e-300) {
            status = FkStatus::Singular;
        }
    }
    Ok(FkSolution {
        pose: Pose::from_slice(&q).map_err(|_| PoseError::NotFinite {
            component: "pose".into(),
            value: f64::NAN,
        })?,
        status,
        residual_m: r.amax(),
        iterations,
    })
}
