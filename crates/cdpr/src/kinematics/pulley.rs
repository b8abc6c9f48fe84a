//! Straight-cable geometry over a swivelling guide pulley (SPEC §7.3, Pott 2018, pulley
//! kinematics).
//!
//! The cable runs along the swivel axis (unit `e`) into the pulley at the entry point `A`,
//! wraps round the circle of radius `r` and leaves it at the tangent point `C` towards the
//! platform point `M`. With `l = M − A` and `l⊥ = l − (l·e) e`:
//!
//! ```text
//! û = l⊥/|l⊥|                   swivel direction (pulley plane = span(û, e))
//! c = A + r û                   centre
//! m = M − c,  p = m·û,  q = m·e,  d = √(p² + q²)   (d > r: M outside the pulley)
//! α = atan2(q, p),  φ = α + arccos(r/d)
//! β = (π − φ) mod 2π ∈ [0, 2π)  wrap angle
//! C = c + r (cos φ û + sin φ e) tangent point
//! L = r β + √(d² − r²)          cable length from A
//! u = (C − M)/|C − M|           the structure matrix's unit vector
//! ```
//!
//! The circle is parametrised by `θ ↦ c + r (cos θ û + sin θ e)`: the entry point is `θ = π`
//! (where the circle touches the axis) and the cable runs towards decreasing `θ`, so its
//! unit tangent at `θ` is `sin θ û − cos θ e` and it leaves at `θ = φ` after turning by
//! `β = π − φ`. Since `φ ∈ (−π, π]` (`α ∈ (−π, π]`, and `φ = π` only for `M` on the axis
//! beyond `A`), the `mod 2π` is the identity; a rounding of `π − φ` below 0 is clamped to 0.
//!
//! **Derivatives.** `L` is the shortest path from `A` to `M` that wraps the circle, so by the
//! envelope theorem `∂L/∂M = (M − C)/|M − C| = −u` exactly (the tangent point moves, but to
//! first order that changes neither the wrap plus the free span): the Jacobian `J = −Aᵀ`
//! built from `u` is exact for the full length `L`, and `l̇ = J v` still holds.
//!
//! **The platform point on the swivel axis** (`|l⊥| = 0`): `û` is undetermined, and any choice
//! gives the same `L`. We take the horizontal-most unit vector normal to `e` (a fixed
//! function of `e`), so the result is deterministic. Beyond `A` (`l·e > 0`) the cable runs
//! straight on: `β = 0`, `C = A`, `u = −e`.

use nalgebra::{Matrix3, Vector3};

use crate::model::Pulley;

/// Why a pulley has no geometry at a platform point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PulleyStatus {
    /// The platform point is inside the pulley circle (`d ≤ r`), or not finite: no tangent
    /// from it exists.
    InsidePulley {
        /// `d`, the distance from the pulley centre, m.
        distance_m: f64,
    },
}

impl PulleyStatus {
    /// `inside_pulley`.
    pub fn name(&self) -> &'static str {
        match self {
            PulleyStatus::InsidePulley { .. } => "inside_pulley",
        }
    }
}

/// The straight cable over a pulley at one platform point (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulleyGeometry {
    /// Swivel direction `û` (unit, normal to the axis): the pulley faces the platform point.
    pub swivel: Vector3<f64>,
    /// Pulley centre `c = A + r û`, m.
    pub centre_m: Vector3<f64>,
    /// Angle `φ` of the tangent point on the circle, rad.
    pub phi_rad: f64,
    /// Wrap angle `β = π − φ ∈ [0, 2π)`, rad.
    pub wrap_rad: f64,
    /// Wrapped length `r β`, m.
    pub wrap_m: f64,
    /// Tangent point `C` where the free span starts, m.
    pub tangent_point_m: Vector3<f64>,
    /// Free span `|M − C| = √(d² − r²)`, m.
    pub span_m: f64,
    /// Unit vector `u = (C − M)/|C − M|` from the platform point along the free span.
    pub direction: Vector3<f64>,
}

impl PulleyGeometry {
    /// The straight cable's length from the entry point, `L = r β + √(d² − r²)`, m.
    pub fn length_m(&self) -> f64 {
        self.wrap_m + self.span_m
    }

    /// `∂u/∂M` (3 × 3): as the platform point `M` moves, `u` turns by `−(I − uuᵀ)/|M − C|` in
    /// the pulley plane (the tangent point slides along `u`, which does not turn the line)
    /// and by `−κ/|M − C|` normal to it, `κ = 1 − r (1 + cos φ)/|l⊥|` (the swivel turns by
    /// `δM_⊥/|l⊥|` and carries `C`, which sits `r (1 + cos φ)` from the axis, along).
    /// Gives the second derivative of the length: `L̈ = −u·M̈ − Ṁ·(∂u/∂M) Ṁ`.
    pub fn direction_jacobian(
        &self,
        pulley: &Pulley,
        entry_m: &Vector3<f64>,
        point_m: &Vector3<f64>,
    ) -> Matrix3<f64> {
        let (radial, _) = pulley.axis_coordinates(entry_m, point_m);
        let n = self.swivel.cross(&pulley.axis);
        let kappa = if radial > 0.0 {
            1.0 - pulley.radius_m * (1.0 + self.phi_rad.cos()) / radial
        } else {
            1.0
        };
        let (uu, nn) = (
            self.direction * self.direction.transpose(),
            n * n.transpose(),
        );
        -((Matrix3::identity() - uu - nn) + nn * kappa) / self.span_m
    }
}

/// A unit vector normal to `e` (unit), as horizontal as possible (a fixed function of `e`):
/// the swivel direction when the platform point is on the axis.
pub fn normal_to(e: &Vector3<f64>) -> Vector3<f64> {
    let z = Vector3::z();
    let h = z.cross(e);
    if h.norm() > 1e-6 {
        // z × e is horizontal and normal to e.
        h.normalize()
    } else {
        (Vector3::x() - e * e.x).normalize()
    }
}

/// The straight cable over `pulley` from its entry point `entry_m` (`A`) to the platform point
/// `point_m` (`M`), both in B (module docs). [`PulleyStatus::InsidePulley`] if `d ≤ r` or an
/// input is not finite.
pub fn pulley_geometry(
    pulley: &Pulley,
    entry_m: &Vector3<f64>,
    point_m: &Vector3<f64>,
) -> Result<PulleyGeometry, PulleyStatus> {
    let (e, r) = (pulley.axis, pulley.radius_m);
    let l = point_m - entry_m;
    let along = l.dot(&e);
    let perp = l - e * along;
    let pn = perp.norm();
    let swivel = if pn > 1e-12 * (1.0 + l.norm()) {
        // Projected once more: when M is near the axis, `perp` is a small difference whose
        // rounding leaves a component along `e` that normalising would magnify.
        let s = perp / pn;
        (s - e * s.dot(&e)).normalize()
    } else {
        normal_to(&e)
    };
    let centre = entry_m + swivel * r;
    // m = M − c = l − r û.
    let (p, q) = (l.dot(&swivel) - r, along);
    let d2 = p * p + q * q;
    let d = d2.sqrt();
    if d.is_nan() || d <= r {
        return Err(PulleyStatus::InsidePulley { distance_m: d });
    }
    let span = ((d - r) * (d + r)).sqrt();
    // φ = α + γ, α = atan2(q, p), γ = arccos(r/d) = atan2(span, r), by the angle addition
    // formulas (cos α = p/d, sin α = q/d, cos γ = r/d, sin γ = span/d) and one atan2. With
    // q ≥ 0, φ ∈ (0, π]: a negative angle is the rounding of φ = π (M on the axis beyond A).
    let (cos_phi, sin_phi) = ((p * r - q * span) / d2, (q * r + p * span) / d2);
    let mut phi = sin_phi.atan2(cos_phi);
    if q >= 0.0 && phi < 0.0 {
        phi = std::f64::consts::PI;
    }
    let wrap = (std::f64::consts::PI - phi).max(0.0);
    let tangent = centre + (swivel * cos_phi + e * sin_phi) * r;
    let c_to_m = tangent - point_m;
    let cn = c_to_m.norm();
    let direction = if cn > 0.0 {
        c_to_m / cn
    } else {
        -(swivel * sin_phi - e * cos_phi)
    };
    Ok(PulleyGeometry {
        swivel,
        centre_m: centre,
        phi_rad: phi,
        wrap_rad: wrap,
        wrap_m: r * wrap,
        tangent_point_m: tangent,
        span_m: span,
        direction,
    })
}
