//! First-order sensitivities of a solved cable, by the implicit function theorem on the
//! end-point map `e(H, V, L0) = (x, z)` with Jacobian `E = [E_H E_V E_L]` (2 × 3,
//! [`super::elastic_catenary::end_point_jacobian`]):
//!
//! ```text
//! fixed L0:      E_HV δ(H, V) + E_L δL0 = δe   ⇒  ∂(H,V)/∂e = E_HV⁻¹,  ∂(H,V)/∂L0 = −E_HV⁻¹ E_L
//! fixed end, τ:  [E ; (H/τ, V/τ, 0)] δ(H, V, L0) = (0, 0, δτ)
//! ```
//!
//! These are what Newton methods on the robot-level problems need: the in-plane stiffness
//! of the cable at the platform (`−∂(H,V)/∂e`, since the cable pulls with `−(H, V)`), the
//! force change per metre of paid-out cable, and how the pull direction turns with the
//! tension in the coupled inverse kinematics (SPEC §3.4).

use nalgebra::{Matrix2, Matrix2x3, Matrix3, Vector2, Vector3};

use super::elastic_catenary::end_point_jacobian;
use super::{CableSolution, CableSolver, CableStatus};

/// Sensitivities of a solved cable (see the module docs). Units: N/m, N/m, and (1, 1, m/N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableSensitivity {
    /// `∂(H, V)/∂(x_m, z_m)` at fixed unstrained length, N/m (columns: `x_m`, `z_m`).
    pub d_force_d_end: Matrix2<f64>,
    /// `∂(H, V)/∂L0` at a fixed end point, N/m.
    pub d_force_d_length: Vector2<f64>,
    /// `∂(H, V, L0)/∂τ` at a fixed end point (the given-tension problem), `(1, 1, m/N)`.
    pub d_state_d_tension: Vector3<f64>,
}

impl CableSolver {
    /// Sensitivities at a solution of this solver (converged or closed form). `None` if
    /// the solution is not converged or the equations are singular there (an inextensible
    /// massless cable, whose force does not depend on its end point; or a folded vertical
    /// cable).
    pub fn sensitivity(&self, sol: &CableSolution) -> Option<CableSensitivity> {
        let (e, inv) = self.end_inverse(sol)?;
        let el = Vector2::new(e[(0, 2)], e[(1, 2)]);
        let tau = sol.tension_n;
        if tau <= 0.0 {
            return None;
        }
        let full = Matrix3::new(
            e[(0, 0)],
            e[(0, 1)],
            e[(0, 2)],
            e[(1, 0)],
            e[(1, 1)],
            e[(1, 2)],
            sol.h_n / tau,
            sol.v_n / tau,
            0.0,
        );
        let d_state_d_tension = full.lu().solve(&Vector3::z())?;
        let out = CableSensitivity {
            d_force_d_end: inv,
            d_force_d_length: -(inv * el),
            d_state_d_tension,
        };
        let finite = out.d_force_d_end.iter().all(|x| x.is_finite())
            && out.d_force_d_length.iter().all(|x| x.is_finite())
            && out.d_state_d_tension.iter().all(|x| x.is_finite());
        finite.then_some(out)
    }

    /// [`CableSensitivity::d_force_d_end`] alone, `∂(H, V)/∂(x_m, z_m)` at fixed `L0` (the
    /// in-plane stiffness a pose Jacobian needs), for about half the cost of
    /// [`CableSolver::sensitivity`]: the same value, `None` under the same conditions except
    /// the given-tension part's.
    pub fn d_force_d_end(&self, sol: &CableSolution) -> Option<Matrix2<f64>> {
        let (_, inv) = self.end_inverse(sol)?;
        (sol.tension_n > 0.0 && inv.iter().all(|x| x.is_finite())).then_some(inv)
    }

    /// The end-point Jacobian `E` (2 × 3) of a converged solution and `E_HV⁻¹`; `None` if not
    /// converged, not finite or `E_HV` singular.
    fn end_inverse(&self, sol: &CableSolution) -> Option<(Matrix2x3<f64>, Matrix2<f64>)> {
        if sol.status != CableStatus::Converged {
            return None;
        }
        let (w, c) = self.model.effective(&self.params);
        let (_, e) = end_point_jacobian(sol.h_n, sol.v_n, sol.length_m, w, c);
        if !e.iter().all(|x| x.is_finite()) {
            return None;
        }
        let ehv = Matrix2::new(e[(0, 0)], e[(0, 1)], e[(1, 0)], e[(1, 1)]);
        let det = ehv.determinant();
        if det.is_nan() || det.abs() <= 1e-12 * ehv.norm_squared() {
            return None;
        }
        Some((e, ehv.try_inverse()?))
    }
}

/// How a solved cable's platform-end force changes with its physical parameters at a
/// fixed end point and unstrained length (what calibration needs): from
/// `E_HV δ(H, V) + e_w δw + e_c δc = 0`, `δ(H, V) = −E_HV⁻¹ (e_w δw + e_c δc)` with
///
/// ```text
/// e_c = ∂(x, z)/∂c = (H L0, L0 (V + V_a)/2)                       (c = 1/EA)
/// e_w = ∂(x, z)/∂w = ((L0 H/T_a − x₀)/w, (L0 V_a/T_a − z₀)/w − c L0²/2)
/// ```
///
/// where `(x₀, z₀)` is the inextensible part of the end point. `e_w` follows from the
/// scaling `x₀(H, V, λL0, w/λ) = λ x₀(H, V, L0, w)` (Euler: `L0 ∂x₀/∂L0 − w ∂x₀/∂w = x₀`,
/// with `∂x₀/∂L0 = H/T_a`, `∂z₀/∂L0 = V_a/T_a`); it cancels to relative precision
/// `ε·T/(w L0)`, ample for any cable with weight. Zero for a parameter the model does not
/// use (`w` of a massless model, `c` of an inextensible one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterSensitivity {
    /// `∂(H, V)/∂w` (weight per unstrained metre), m.
    pub d_force_d_weight: Vector2<f64>,
    /// `∂(H, V)/∂c` (compliance `1/EA`), N².
    pub d_force_d_compliance: Vector2<f64>,
}

impl CableSolver {
    /// [`ParameterSensitivity`] at a converged solution `sol` whose
    /// [`CableSolver::sensitivity`] is `sens`.
    pub fn parameter_sensitivity(
        &self,
        sol: &CableSolution,
        sens: &CableSensitivity,
    ) -> ParameterSensitivity {
        let (w, c) = self.model.effective(&self.params);
        let (h, v, l0) = (sol.h_n, sol.v_n, sol.length_m);
        let it = super::elastic_catenary::integrals(h, v, l0, w);
        let inv = &sens.d_force_d_end;
        let e_c = Vector2::new(h * l0, 0.5 * l0 * (v + it.va));
        let d_force_d_compliance = if self.model.is_elastic() {
            -(inv * e_c)
        } else {
            Vector2::zeros()
        };
        let d_force_d_weight = if self.model.is_heavy() && w > 0.0 && it.ta > 0.0 {
            let x0 = if h == 0.0 { 0.0 } else { h * it.phi };
            let e_w = Vector2::new(
                (l0 * h / it.ta - x0) / w,
                (l0 * it.va / it.ta - it.z) / w - 0.5 * c * l0 * l0,
            );
            -(inv * e_w)
        } else {
            Vector2::zeros()
        };
        ParameterSensitivity {
            d_force_d_weight,
            d_force_d_compliance,
        }
    }
}
