//! First-order sensitivities of a cable over its pulley, by the implicit function theorem on
//! the span system ([`super::span`]) in its 4 × 4 form whatever the axis (so that the swivel
//! the swivel follows a sideways move of the platform point), and the closed forms of massless
//! cables.

use nalgebra::{Matrix3, Vector3, Vector4};

use super::span::SpanSystem;
use super::{Given, PulleyCable, PulleySolution};
use crate::cable::CableStatus;
use crate::kinematics::pulley::{pulley_geometry, PulleyGeometry};

/// First-order sensitivities of a cable over its pulley at a solution, for robot-level Newton
/// methods (forward kinematics, coupled inverse kinematics, stiffness). `f` is the pull on
/// the platform ([`crate::cable::CablePlane::force_on_platform`] of the span), `L0` the whole
/// unstrained length from the entry point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulleySensitivity {
    /// `∂f/∂M` at a fixed whole unstrained length, N/m (minus the cable's translational
    /// stiffness at the platform point, the tangent point and the swivel moving with it).
    pub d_force_d_point: Matrix3<f64>,
    /// `∂f/∂L0` at a fixed platform point, N/m.
    pub d_force_d_length: Vector3<f64>,
    /// `∂f/∂τ` at a fixed platform point along the given-tension solutions (`τ` the
    /// platform-end tension), 1.
    pub d_force_d_tension: Vector3<f64>,
    /// `∂L0/∂τ` at a fixed platform point along the given-tension solutions, m/N.
    pub d_length_d_tension: f64,
}

/// Sensitivities at `sol`, a converged solution of `cable` at `point_m`. `None` for an
/// inextensible massless cable (no force law), an unconverged solution or a singular system.
pub fn sensitivity(
    cable: &PulleyCable,
    point_m: &Vector3<f64>,
    sol: &PulleySolution,
) -> Option<PulleySensitivity> {
    if !sol.status.is_converged() {
        return None;
    }
    let solver = cable.solver;
    let (w, c) = solver.model.effective(&solver.params);
    let g = pulley_geometry(cable.pulley, &cable.entry_m, point_m).ok()?;
    if w == 0.0 {
        return massless_sensitivity(cable, point_m, &g, sol, c);
    }
    let mut sys = SpanSystem::new(cable, point_m, &g, Given::Length(sol.length_m), w, c);
    let mut x = sol.unknowns;
    if sys.vertical {
        // The swivel is the straight one (δ = 0); the 4 × 4 form lets it turn with M.
        x[0] = 0.0;
        sys.vertical = false;
    }
    let (a, b) = (x[1], x[2]);
    sys.force_scale = a.hypot(b);
    let (_, jac) = sys.full(&sys.scale(&x))?;
    let lu = jac.lu();
    let (t0, ls) = (sys.force_scale, sys.length_scale);
    // ∂x/∂p = S ∂y/∂p, ∂y/∂p = −J⁻¹ ∂F/∂p.
    let unscale =
        |dy: Vector4<f64>, t0: f64| Vector4::new(dy[0], dy[1] * t0, dy[2] * t0, dy[3] * ls);
    let (u, du) = sys.swivel(x[0]);
    // f = −(F_a + w L0s ẑ), F_a = a û + b e: its Jacobian in the unscaled unknowns.
    let df = [-(du * a), -u, -sys.e, -sys.z * w];
    let df_dx = |dx: &Vector4<f64>| df[0] * dx[0] + df[1] * dx[1] + df[2] * dx[2] + df[3] * dx[3];
    let mut d_force_d_point = Matrix3::zeros();
    for k in 0..3 {
        // ∂F/∂M_k: the position rows, −e_k/L_s.
        let mut rhs = Vector4::zeros();
        rhs[k] = 1.0 / ls;
        let dx = unscale(lu.solve(&rhs)?, t0);
        d_force_d_point.set_column(k, &df_dx(&dx));
    }
    // ∂F/∂L0: the closure row, −1/L_s.
    let dx_dl = unscale(lu.solve(&Vector4::new(0.0, 0.0, 0.0, 1.0 / ls))?, t0);
    let d_force_d_length = df_dx(&dx_dl);
    // Given tension: the same position rows with the closure T/τ − 1, ∂/∂τ = −1/τ.
    let tau = sol.span.tension_n;
    sys.given = Given::Tension(tau);
    sys.force_scale = tau;
    let (_, tjac) = sys.full(&sys.scale(&x))?;
    let dy = tjac.lu().solve(&Vector4::new(0.0, 0.0, 0.0, 1.0 / tau))?;
    let dx_dt = unscale(dy, tau);
    // L0 = L0s + r β/(1 + c τ_a), β = π − atan2(a, −b).
    let ta = a.hypot(b);
    let t2 = ta * ta;
    let s = 1.0 / (1.0 + c * ta);
    let beta = std::f64::consts::PI - a.atan2(-b);
    let ds = -c * s * s / ta;
    let r = sys.r;
    let dl_dx = Vector4::new(
        0.0,
        r * (b / t2 * s + beta * ds * a),
        r * (-a / t2 * s + beta * ds * b),
        1.0,
    );
    let out = PulleySensitivity {
        d_force_d_point,
        d_force_d_length,
        d_force_d_tension: df_dx(&dx_dt),
        d_length_d_tension: dl_dx.dot(&dx_dt),
    };
    let finite = out.d_force_d_point.iter().all(|v| v.is_finite())
        && out.d_force_d_length.iter().all(|v| v.is_finite())
        && out.d_force_d_tension.iter().all(|v| v.is_finite())
        && out.d_length_d_tension.is_finite();
    finite.then_some(out)
}

/// [`sensitivity`] of a massless cable: `f = τ u`, `τ = (L/L0 − 1)/c` (elastic; slack: 0),
/// `∂L/∂M = −uᵀ`, and `∂u/∂M` from [`PulleyGeometry::direction_jacobian`].
fn massless_sensitivity(
    cable: &PulleyCable,
    point: &Vector3<f64>,
    g: &PulleyGeometry,
    sol: &PulleySolution,
    c: f64,
) -> Option<PulleySensitivity> {
    let u = g.direction;
    let d_force_d_tension = u;
    let d_length_d_tension = -c * sol.length_m / (1.0 + c * sol.span.tension_n);
    if c == 0.0 {
        return None;
    }
    if sol.status == CableStatus::Slack {
        return Some(PulleySensitivity {
            d_force_d_point: Matrix3::zeros(),
            d_force_d_length: Vector3::zeros(),
            d_force_d_tension,
            d_length_d_tension,
        });
    }
    let uu = u * u.transpose();
    let du = g.direction_jacobian(cable.pulley, &cable.entry_m, point);
    let l0 = sol.length_m;
    let tau = sol.span.tension_n;
    Some(PulleySensitivity {
        d_force_d_point: -uu / (c * l0) + du * tau,
        d_force_d_length: -u * (g.length_m() / (c * l0 * l0)),
        d_force_d_tension,
        d_length_d_tension,
    })
}
