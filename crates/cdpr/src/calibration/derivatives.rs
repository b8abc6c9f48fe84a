//! How the predicted pose of one measurement moves with the parameters: the implicit
//! function theorem on the equilibrium the forward problem solves.
//!
//! **Sagging (and massless elastic) cables.** At fixed commanded lengths the platform
//! settles where `R(q, θ) = Σ_i [f_i ; (R b_i) × f_i] + w(q) = 0` (pattern rows), so
//! `dq/dθ = −(∂R/∂q)⁻¹ ∂R/∂θ`. Both factors are analytic, cable by cable, from the cable's
//! [`CableSensitivity`] through [`CablePlane::force_jacobian`]: with `K_i = ∂f_i/∂M_i` and
//! `f_L = ∂f_i/∂L0` (`M_i = r + R b_i` the platform point, `a_i` the anchor),
//!
//! ```text
//! ∂f/∂a_i = −K_i            ∂f/∂b_i = K_i R          ∂f/∂o_i = f_L   (L0 = l + o)
//! ∂f/∂c_i = −(x̂ ∂H/∂c + ẑ ∂V/∂c)   ∂f/∂w_i = −(x̂ ∂H/∂w + ẑ ∂V/∂w)   (ParameterSensitivity)
//! ∂M/∂θ  = ∂(R b_i)/∂θ × f_i + (R b_i) × ∂f/∂θ      (only b_i moves R b_i: ∂(R b)/∂b = R)
//! ```
//!
//! and `∂R/∂q` is the pose Jacobian of the forward problem (positions: `∂M_i/∂r = I`;
//! angles: `∂M_i/∂α_j = e_j × R b_i`, `e_j` the columns of the Euler-rate matrix, plus the
//! turn of the weight's moment). The material parameters enter through `dc/dθ = c₀`
//! (`c = c₀(1 + θ)`) and `dw/dθ = w` (`w = w₀ e^θ`). Nothing here differentiates a whole forward solve.
//!
//! **Straight cables.** The forward kinematics is the least-squares fit of the chords to the
//! lengths, `g_i(q, θ) = |a_i − r − R b_i| − (l_i + o_i)`; its stationarity `G_qᵀ g = 0`
//! gives, at the Gauss–Newton level (exact when the lengths are consistent, as for m = n),
//! `dq/dθ = −(G_qᵀ G_q)⁻¹ G_qᵀ G_θ`.

use std::ops::AddAssign;

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3};

use super::params::{Layout, ParamKind};
use crate::cable::{CablePlane, CableSolution, CableSolver, CableStatus};
use crate::kinematics::euler_rate_matrix;
use crate::{Pose, Robot};

/// The derivatives of the equilibrium residual `R` (pattern rows; N, N·m) at a pose:
/// `∂R/∂q` (n × n) and `∂R/∂θ` (n × parameters).
pub(super) struct EquilibriumJacobians {
    /// `∂R/∂q`.
    pub d_pose: DMatrix<f64>,
    /// `∂R/∂θ`.
    pub d_params: DMatrix<f64>,
}

impl EquilibriumJacobians {
    /// `dq/dθ = −(∂R/∂q)⁻¹ ∂R/∂θ`; `None` if `∂R/∂q` is singular.
    pub(super) fn pose_derivative(&self) -> Option<DMatrix<f64>> {
        let sol = self.d_pose.clone().lu().solve(&(-&self.d_params))?;
        sol.iter().all(|v| v.is_finite()).then_some(sol)
    }
}

/// [`EquilibriumJacobians`] for the cables `cables` (solved by `solvers` at `pose`);
/// `None` if a cable is unsolved or has no sensitivity. (The load does not enter: a payload
/// at the platform origin has no moment arm, and the platform weight's turn is included.)
pub(super) fn equilibrium_jacobians(
    robot: &Robot,
    solvers: &[CableSolver],
    pose: &Pose,
    cables: &[CableSolution],
    layout: &Layout,
) -> Option<EquilibriumJacobians> {
    let rot = pose.rotation();
    let rm = *rot.matrix();
    let e = euler_rate_matrix(&pose.angles_rad);
    let cols: [Vector3<f64>; 3] = [e.column(0).into(), e.column(1).into(), e.column(2).into()];
    let np = layout.len();
    let mut dq = Matrix6::<f64>::zeros();
    let mut dp = DMatrix::<f64>::zeros(6, np);
    let put = |dp: &mut DMatrix<f64>, col: usize, df: &Vector3<f64>, dm: &Vector3<f64>| {
        for r in 0..3 {
            dp[(r, col)] += df[r];
            dp[(r + 3, col)] += dm[r];
        }
    };
    for (i, c) in robot.cables().iter().enumerate() {
        let sol = cables.get(i)?;
        if sol.status == CableStatus::Slack {
            // A slack massless cable pulls with zero force whatever its parameters.
            continue;
        }
        if sol.status != CableStatus::Converged {
            return None;
        }
        let rb = rot * c.attachment_m;
        let plane = CablePlane::new(&c.anchor_m, &(pose.position_m + rb), robot.gravity_m_s2())?;
        let sens = solvers[i].sensitivity(sol)?;
        let (k, f_l) = plane.force_jacobian(sol.h_n, &sens);
        let f = plane.force_on_platform(sol.h_n, sol.v_n);
        let rbx = rb.cross_matrix();
        dq.fixed_view_mut::<3, 3>(0, 0).add_assign(&k);
        dq.fixed_view_mut::<3, 3>(3, 0).add_assign(&(rbx * k));
        for (j, ej) in cols.iter().enumerate() {
            let dpj = ej.cross(&rb);
            let df = k * dpj;
            let dm = dpj.cross(&f) + rb.cross(&df);
            for r in 0..3 {
                dq[(r, 3 + j)] += df[r];
                dq[(r + 3, 3 + j)] += dm[r];
            }
        }
        let in_plane = |d: nalgebra::Vector2<f64>| -(plane.x_hat * d[0] + plane.z_hat * d[1]);
        let ps = if layout.by_cable[i]
            .iter()
            .any(|&p| layout.params[p].kind.is_material())
        {
            Some(solvers[i].parameter_sensitivity(sol, &sens))
        } else {
            None
        };
        for &p in &layout.by_cable[i] {
            let param = &layout.params[p];
            match param.kind {
                ParamKind::Anchor(a) => {
                    let df = -k.column(a).into_owned();
                    put(&mut dp, p, &df, &rb.cross(&df));
                }
                ParamKind::Attachment(a) => {
                    let drb: Vector3<f64> = rm.column(a).into_owned();
                    let df = k * drb;
                    put(&mut dp, p, &df, &(drb.cross(&f) + rb.cross(&df)));
                }
                ParamKind::LengthOffset => put(&mut dp, p, &f_l, &rb.cross(&f_l)),
                ParamKind::AxialStiffness => {
                    // c = c₀ (1 + θ): dc/dθ = c₀ = 1/EA₀.
                    let df = in_plane(ps?.d_force_d_compliance) / param.nominal;
                    put(&mut dp, p, &df, &rb.cross(&df));
                }
                ParamKind::LinearDensity => {
                    // θ = ln ρ, w = ρ|g|: dw/dθ = w.
                    let w = solvers[i].params.weight_per_m_n;
                    let df = in_plane(ps?.d_force_d_weight) * w;
                    put(&mut dp, p, &df, &rb.cross(&df));
                }
            }
        }
    }
    let fg = robot.platform().mass_kg * robot.gravity_m_s2();
    let rc = rot * robot.platform().com_m;
    for (j, ej) in cols.iter().enumerate() {
        let dm = ej.cross(&rc).cross(&fg);
        for r in 0..3 {
            dq[(r + 3, 3 + j)] += dm[r];
        }
    }
    let rows = robot.motion().rows();
    let n = rows.len();
    Some(EquilibriumJacobians {
        d_pose: DMatrix::from_fn(n, n, |x, y| dq[(rows[x], rows[y])]),
        d_params: DMatrix::from_fn(n, np, |x, y| dp[(rows[x], y)]),
    })
}

/// `dq/dθ` (pattern rows × parameters) of the straight-cable forward kinematics at `pose`
/// (Gauss–Newton level, see the module docs); `None` if `G_qᵀ G_q` is singular.
pub(super) fn straight_pose_derivative(
    robot: &Robot,
    pose: &Pose,
    layout: &Layout,
) -> Option<DMatrix<f64>> {
    let rot = pose.rotation();
    let rm: Matrix3<f64> = *rot.matrix();
    let e = euler_rate_matrix(&pose.angles_rad);
    let rows = robot.motion().rows();
    let (m, n, np) = (robot.cable_count(), rows.len(), layout.len());
    let mut gq = DMatrix::<f64>::zeros(m, n);
    let mut gp = DMatrix::<f64>::zeros(m, np);
    for (i, c) in robot.cables().iter().enumerate() {
        let rb = rot * c.attachment_m;
        let l = c.anchor_m - pose.position_m - rb;
        let len = l.norm();
        if len == 0.0 {
            return None;
        }
        let u = l / len;
        for (col, &k) in rows.iter().enumerate() {
            gq[(i, col)] = if k < 3 {
                -u[k]
            } else {
                let ej: Vector3<f64> = e.column(k - 3).into_owned();
                -u.dot(&ej.cross(&rb))
            };
        }
        for &p in &layout.by_cable[i] {
            gp[(i, p)] = match layout.params[p].kind {
                ParamKind::Anchor(a) => u[a],
                ParamKind::Attachment(a) => -u.dot(&rm.column(a).into_owned()),
                ParamKind::LengthOffset => -1.0,
                ParamKind::AxialStiffness | ParamKind::LinearDensity => 0.0,
            };
        }
    }
    let gtg = gq.transpose() * &gq;
    let rhs = -(gq.transpose() * gp);
    let sol = gtg.cholesky()?.solve(&rhs);
    sol.iter().all(|v| v.is_finite()).then_some(sol)
}
