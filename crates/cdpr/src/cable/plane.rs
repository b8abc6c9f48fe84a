//! The cable plane (SPEC §1): the vertical plane through the anchor `a_i` and the platform
//! point `M_i = r + R b_i` in which every cable model works.
//!
//! `ẑ = −g/|g|` (up), `x̂ = d_h/|d_h|` with `d = M_i − a_i` and `d_h = d − (d·ẑ) ẑ` its
//! horizontal part; the platform end is at `(x_m, z_m) = (|d_h|, d·ẑ)`, `x_m ≥ 0`. For a
//! vertical cable (`d_h = 0`) `x_m = 0` and `x̂` is any horizontal unit vector (the base `x`
//! axis projected on the horizontal plane, or `y` if that degenerates); the cable models
//! then give `H = 0`, so the choice does not matter.
//!
//! Forces: the cable pulls the platform with `f = −(H x̂ + V ẑ)`; the unit tangent at the
//! platform end pointing away from the anchor is `t = (H x̂ + V ẑ)/τ`, and `−t` replaces the
//! straight-cable `u_i` in the structure matrix (SPEC §3.4: `A_cat(τ)`).

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use super::CableSensitivity;

/// Horizontal parts below this fraction of the chord are treated as exactly vertical
/// (far below any physical resolution; avoids normalising denormal vectors).
const VERTICAL_TOL: f64 = 1e-150;

/// The vertical plane of one cable (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CablePlane {
    /// Anchor `a_i` in B, m: the origin of the plane.
    pub anchor_m: Vector3<f64>,
    /// Horizontal unit vector from the anchor towards the platform point.
    pub x_hat: Vector3<f64>,
    /// Upward unit vector `−g/|g|`.
    pub z_hat: Vector3<f64>,
    /// Horizontal distance anchor → platform point, m (≥ 0).
    pub x_m: f64,
    /// Height of the platform point above the anchor, m.
    pub z_m: f64,
}

impl CablePlane {
    /// The plane of the cable from `anchor_m` to the platform point `point_m` (both in B)
    /// under gravity `gravity_m_s2` (a zero gravity vector means `ẑ = (0, 0, 1)`). `None` if
    /// an input is not finite or the two points coincide.
    pub fn new(
        anchor_m: &Vector3<f64>,
        point_m: &Vector3<f64>,
        gravity_m_s2: &Vector3<f64>,
    ) -> Option<CablePlane> {
        Self::with_up(anchor_m, point_m, &Self::up(gravity_m_s2)?)
    }

    /// The unit vertical `ẑ = −g/|g|` ([`Vector3::z`] without gravity; `None` if `g` is not
    /// finite): [`CablePlane::new`] is [`CablePlane::with_up`] of this, which a loop over
    /// many cables computes once.
    pub fn up(gravity_m_s2: &Vector3<f64>) -> Option<Vector3<f64>> {
        if !gravity_m_s2.iter().all(|x| x.is_finite()) {
            return None;
        }
        let gn = gravity_m_s2.norm();
        Some(if gn > 0.0 {
            -gravity_m_s2 / gn
        } else {
            Vector3::z()
        })
    }

    /// [`CablePlane::new`] given the unit vertical `z_hat` ([`CablePlane::up`]).
    pub fn with_up(
        anchor_m: &Vector3<f64>,
        point_m: &Vector3<f64>,
        z_hat: &Vector3<f64>,
    ) -> Option<CablePlane> {
        if !super::all_finite([
            anchor_m.x, anchor_m.y, anchor_m.z, point_m.x, point_m.y, point_m.z,
        ]) {
            return None;
        }
        let z_hat = *z_hat;
        let d = point_m - anchor_m;
        let chord = d.norm();
        if chord == 0.0 {
            return None;
        }
        // Gravity along −z (every built-in robot): the same numbers without the products
        // by the zero components of `ẑ`.
        let (z_m, dh) = if z_hat == Vector3::z() {
            (d.z, Vector3::new(d.x, d.y, 0.0))
        } else {
            let z_m = d.dot(&z_hat);
            (z_m, d - z_hat * z_m)
        };
        let hn = dh.norm();
        let (x_hat, x_m) = if hn > VERTICAL_TOL * chord {
            (dh / hn, hn)
        } else {
            (Self::any_horizontal(&z_hat), 0.0)
        };
        Some(CablePlane {
            anchor_m: *anchor_m,
            x_hat,
            z_hat,
            x_m,
            z_m,
        })
    }

    fn any_horizontal(z_hat: &Vector3<f64>) -> Vector3<f64> {
        let px = Vector3::x() - z_hat * z_hat.x;
        if px.norm() > 0.5 {
            px.normalize()
        } else {
            (Vector3::y() - z_hat * z_hat.y).normalize()
        }
    }

    /// The platform end `(x_m, z_m)`, m.
    pub fn end_point(&self) -> Vector2<f64> {
        Vector2::new(self.x_m, self.z_m)
    }

    /// Chord `L_s = √(x_m² + z_m²)`, m.
    pub fn chord_m(&self) -> f64 {
        self.x_m.hypot(self.z_m)
    }

    /// A point `(x, z)` of the plane in B: `a + x x̂ + z ẑ`.
    pub fn to_base(&self, p: &Vector2<f64>) -> Vector3<f64> {
        self.anchor_m + self.x_hat * p.x + self.z_hat * p.y
    }

    /// The force the cable applies to the platform, in B: `−(H x̂ + V ẑ)`, N.
    pub fn force_on_platform(&self, h_n: f64, v_n: f64) -> Vector3<f64> {
        -(self.x_hat * h_n + self.z_hat * v_n)
    }

    /// Unit tangent at the platform end pointing away from the anchor, `(H x̂ + V ẑ)/τ`, in
    /// B; `None` if `τ = 0`.
    pub fn tangent_at_platform(&self, h_n: f64, v_n: f64) -> Option<Vector3<f64>> {
        let tau = h_n.hypot(v_n);
        (tau > 0.0).then(|| (self.x_hat * h_n + self.z_hat * v_n) / tau)
    }

    /// Derivatives of the force on the platform `f = −(H x̂ + V ẑ)` for a cable of fixed
    /// unstrained length, from its in-plane [`CableSensitivity`] `D = ∂(H,V)/∂(x_m, z_m)`:
    ///
    /// ```text
    /// ∂f/∂M  = −[x̂ (D₀₀ x̂ + D₀₁ ẑ)ᵀ + ẑ (D₁₀ x̂ + D₁₁ ẑ)ᵀ + (H/x_m)(I − x̂x̂ᵀ − ẑẑᵀ)]
    /// ∂f/∂L0 = −(x̂ ∂H/∂L0 + ẑ ∂V/∂L0)
    /// ```
    ///
    /// (`∂x_m/∂M = x̂ᵀ`, `∂z_m/∂M = ẑᵀ`, and `x̂` turns about `ẑ` as `M` moves sideways:
    /// `∂x̂/∂M = (I − x̂x̂ᵀ − ẑẑᵀ)/x_m`; for a vertical cable `H/x_m → D₀₀`). Returns
    /// `(∂f/∂M, ∂f/∂L0)` in B, N/m: minus the cable's translational stiffness at the
    /// platform point, and the pull change per metre paid out.
    pub fn force_jacobian(
        &self,
        h_n: f64,
        sens: &CableSensitivity,
    ) -> (Matrix3<f64>, Vector3<f64>) {
        let (x, z) = (self.x_hat, self.z_hat);
        let df_dm = self.force_point_jacobian(h_n, &sens.d_force_d_end);
        let df_dl = -(x * sens.d_force_d_length[0] + z * sens.d_force_d_length[1]);
        (df_dm, df_dl)
    }

    /// The first half of [`CablePlane::force_jacobian`], `∂f/∂M` from `D = ∂(H,V)/∂(x_m, z_m)`
    /// alone ([`crate::cable::CableSolver::d_force_d_end`]), N/m.
    pub fn force_point_jacobian(&self, h_n: f64, d: &Matrix2<f64>) -> Matrix3<f64> {
        let (x, z) = (self.x_hat, self.z_hat);
        let dh = x * d[(0, 0)] + z * d[(0, 1)];
        let dv = x * d[(1, 0)] + z * d[(1, 1)];
        let turn = if self.x_m > 0.0 {
            h_n / self.x_m
        } else {
            d[(0, 0)]
        };
        // Entry by entry (no 3 × 3 temporaries): −(x̂ dhᵀ + ẑ dvᵀ + (I − ẑẑᵀ − x̂x̂ᵀ) turn).
        Matrix3::from_fn(|a, b| {
            let identity = if a == b { 1.0 } else { 0.0 };
            let lateral = (identity - z[a] * z[b]) - x[a] * x[b];
            -((x[a] * dh[b] + z[a] * dv[b]) + lateral * turn)
        })
    }

    /// Unit direction of the pull on the platform, `−(H x̂ + V ẑ)/τ`: the sagging cable's
    /// replacement for `u_i` in the structure matrix. `None` if `τ = 0`.
    pub fn pull_direction(&self, h_n: f64, v_n: f64) -> Option<Vector3<f64>> {
        self.tangent_at_platform(h_n, v_n).map(|t| -t)
    }
}
