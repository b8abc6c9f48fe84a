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
