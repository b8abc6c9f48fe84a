//! The platform's equilibrium at fixed unstrained cable lengths, and its derivative with
//! respect to the pose: what the sagging forward problem ([`super::sagging_fk`], Newton on
//! the residual), the tangent stiffness ([`super::stiffness`]: minus the derivative) and the
//! implicit-function derivatives of calibration all need.
//!
//! The residual is the total wrench on the platform at `O_p` in B,
//!
//! ```text
//! R(x) = Σ_i [f_i ; (R b_i) × f_i] + w(x),     f_i = −(H_i x̂_i + V_i ẑ_i)
//! ```
//!
//! with each cable's `(H_i, V_i)` fixed by its own unstrained length `L0_i` and the platform
//! point `p_i = r + R b_i` ([`crate::cable::CableSolver::solve_length`]), and `w` the
//! external wrench ([`crate::statics::external_wrench`]; the weight's moment `(R c) × m g`
//! turns with the platform).
//!
//! **Derivative.** A pose increment is a translation `δr` and a rotation of the platform
//! about `O_p`: `δθ = Σ_j e_j δs_j` along three axes `e_j` given by the caller — the base
//! axes for small rotations `R' = exp([δθ]×) R` (stiffness), or the columns of the
//! Euler-rate matrix `E(α)` for increments of the roll-pitch-yaw angles (`ω = E α̇`, the
//! forward problem's Newton). Then `δp_i = δr + δθ × R b_i` and, with the cable's in-plane
//! sensitivity and the out-of-plane turn of its plane
//! ([`crate::cable::CablePlane::force_point_jacobian`]: `K_i = ∂f_i/∂p_i`),
//!
//! ```text
//! ∂F/∂r   = Σ K_i                    ∂F/∂s_j = Σ K_i (e_j × R b_i)
//! ∂M/∂r   = Σ [R b_i]× K_i           ∂M/∂s_j = Σ [(e_j × R b_i) × f_i + R b_i × K_i (e_j × R b_i)]
//!                                              + (e_j × R c) × m g
//! ```
//!
//! (a payload at `O_p` and the extra wrench, constant in B, add nothing).

use std::ops::AddAssign;

use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3, Vector6};

use crate::cable::pulley::{self, PulleyCable, PulleySolution};
use crate::cable::{CablePlane, CableSolution, CableSolver, CableStatus};
use crate::Robot;

/// The pull of one cable of fixed unstrained length on the platform and its derivative with
/// respect to the platform point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CablePull {
    /// The force on the platform `f = −(H x̂ + V ẑ)`, in B, N.
    pub force_n: Vector3<f64>,
    /// `∂f/∂p` at fixed `L0`, in B, N/m (minus the cable's translational stiffness at the
    /// platform point; symmetric).
    pub d_force_d_point: Matrix3<f64>,
}

impl CablePull {
    /// A slack cable: no force, no stiffness.
    pub fn slack() -> CablePull {
        CablePull {
            force_n: Vector3::zeros(),
            d_force_d_point: Matrix3::zeros(),
        }
    }

    /// The pull of `solution` (a solve of `solver` at the end point of `plane`): slack for a
    /// [`CableStatus::Slack`] solution; `None` when the solution is not converged or has no
    /// sensitivity (an inextensible massless cable, whose force does not follow from its
    /// end point; a folded vertical cable).
    pub fn new(
        plane: &CablePlane,
        solver: &CableSolver,
        solution: &CableSolution,
    ) -> Option<CablePull> {
        match solution.status {
            CableStatus::Slack => Some(CablePull::slack()),
            CableStatus::Converged => {
                let d = solver.d_force_d_end(solution)?;
                Some(CablePull {
                    force_n: plane.force_on_platform(solution.h_n, solution.v_n),
                    d_force_d_point: plane.force_point_jacobian(solution.h_n, &d),
                })
            }
            _ => None,
        }
    }

    /// The pull of a cable over its guide pulley at the platform point `point_m`, from its
    /// solution there ([`crate::cable::pulley::sensitivity`]: the tangent point and the swivel
    /// move with the point): slack for a [`CableStatus::Slack`] solution, `None` when it is
    /// not converged or has no sensitivity.
    pub fn over_pulley(
        cable: &PulleyCable,
        point_m: &Vector3<f64>,
        solution: &PulleySolution,
    ) -> Option<CablePull> {
        if solution.status == CableStatus::Slack {
            return Some(CablePull::slack());
        }
        let k = pulley::sensitivity(cable, point_m, solution)?;
        Some(CablePull {
            force_n: (solution.plane).force_on_platform(solution.span.h_n, solution.span.v_n),
            d_force_d_point: k.d_force_d_point,
        })
    }
}

/// `∂R/∂(δr, δs)` (6 × 6, all six wrench rows and pose columns) accumulated cable by cable
/// (see the module docs); allocation-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchJacobian {
    /// The matrix so far: rows `[F ; M]`, columns `[δr ; δs]`.
    pub matrix: Matrix6<f64>,
    axes: [Vector3<f64>; 3],
}

impl WrenchJacobian {
    /// An empty Jacobian for rotation increments along `axes` (base axes: small rotations
    /// `exp([δθ]×) R`; columns of `E(α)`: roll-pitch-yaw angle increments).
    pub fn new(axes: [Vector3<f64>; 3]) -> WrenchJacobian {
        WrenchJacobian {
            matrix: Matrix6::zeros(),
            axes,
        }
    }

    /// Small rotations about the base axes `x, y, z`.
    pub fn base_axes() -> WrenchJacobian {
        WrenchJacobian::new([Vector3::x(), Vector3::y(), Vector3::z()])
    }

    /// Adds the terms of one cable attached at `rb = R b_i` (in B, relative to `O_p`).
    pub fn add_cable(&mut self, rb: &Vector3<f64>, pull: &CablePull) {
        let (k, f) = (&pull.d_force_d_point, &pull.force_n);
        let full = &mut self.matrix;
        let rbx = rb.cross_matrix();
        // Position columns: ∂p/∂r = I.
        full.fixed_view_mut::<3, 3>(0, 0).add_assign(k);
        full.fixed_view_mut::<3, 3>(3, 0).add_assign(&(rbx * k));
        // Rotation columns: ∂p/∂s_j = e_j × R b.
        for (j, ej) in self.axes.iter().enumerate() {
            let dp = ej.cross(rb);
            let df = k * dp;
            let dm = dp.cross(f) + rb.cross(&df);
            for r in 0..3 {
                full[(r, 3 + j)] += df[r];
                full[(r + 3, 3 + j)] += dm[r];
            }
        }
    }

    /// Adds the turn of the platform weight's moment `(R c) × m g` (`rotation` = `R`).
    pub fn add_weight(&mut self, robot: &Robot, rotation: &Rotation3<f64>) {
        let fg = robot.platform().mass_kg * robot.gravity_m_s2();
        let rc = rotation * robot.platform().com_m;
        for (j, ej) in self.axes.iter().enumerate() {
            let dm = ej.cross(&rc).cross(&fg);
            for r in 0..3 {
                self.matrix[(r + 3, 3 + j)] += dm[r];
            }
        }
    }
}

/// `‖Σ_i [f_i ; (R b_i) × f_i] + w‖₂` over the motion pattern's rows: the equilibrium residual
/// left by the cable forces `f_i` (N, in B) applied at the platform points, with `w` the full
/// six-component external wrench.
pub fn equilibrium_residual(
    robot: &Robot,
    rb: &[Vector3<f64>],
    forces: &[Vector3<f64>],
    w6: &Vector6<f64>,
) -> f64 {
    let mut total = *w6;
    for (r, f) in rb.iter().zip(forces) {
        let m = r.cross(f);
        for k in 0..3 {
            total[k] += f[k];
            total[k + 3] += m[k];
        }
    }
    robot
        .motion()
        .rows()
        .iter()
        .map(|&k| total[k] * total[k])
        .sum::<f64>()
        .sqrt()
}
