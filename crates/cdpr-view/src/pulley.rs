//! Guide pulleys in the view (SPEC §7.3, issue #16): what the page stores per node for a
//! cable over a pulley, and the circle the page draws from it.
//!
//! A cable over a pulley is solved with the library over its pulley
//! ([`cdpr::cable::pulley::solve_tension_at`], given its platform-end tension: the catenary
//! free span leaves the pulley along the pulley's tangent; massless models in the straight
//! pulley geometry's closed form). Per node and cable the page holds [`PULLEY_FIELDS`]: the
//! swivel direction `û`, the tangent-point angle `φ` and the free span's unstrained length.
//! With the entry point `A` (the cable's `anchor_m`), the radius `r` and the axis `e` of
//! [`PulleyMeta`], the pulley at that node is the circle
//!
//! ```text
//! p(θ) = c + r (cos θ û + sin θ e),   c = A + r û      (its plane: span(û, e), swivelling)
//! ```
//!
//! through the entry point `A = p(π)` and the tangent point `C = p(φ)`
//! ([`circle_point`]); the cable wraps it from `A` to `C` (`θ` from `π` down to `φ`, the
//! wrap `r (π − φ)`), and its free span is drawn from `C` to the platform point in chord
//! coordinates relative to `C` (as a cable without pulley is relative to its anchor).

use nalgebra::Vector3;
use serde::Serialize;

use cdpr::cable::pulley::PulleySolution;
use cdpr::kinematics::pulley::PulleyGeometry;
use cdpr::model::Pulley;

/// Numbers stored per node for each cable over a pulley, in this order (NaN for a cable
/// without pulley or a node without platform points; the span length NaN for a cable whose
/// curve is not drawn, which then shows the straight pulley geometry).
pub const PULLEY_FIELDS: [&str; 5] = [
    "swivel_x",
    "swivel_y",
    "swivel_z",
    "phi_rad",
    "span_length_m",
];

/// A cable's guide pulley, as the page reads it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PulleyMeta {
    /// Radius `r` to the cable's centre line, m.
    pub radius_m: f64,
    /// Unit swivel axis `e`: the direction in which the cable runs into the pulley.
    pub axis: [f64; 3],
}

impl From<&Pulley> for PulleyMeta {
    fn from(p: &Pulley) -> PulleyMeta {
        PulleyMeta {
            radius_m: p.radius_m,
            axis: [p.axis.x, p.axis.y, p.axis.z],
        }
    }
}

/// `p(θ) = A + r û + r (cos θ û + sin θ e)`: the point at angle `θ` on the circle of the
/// pulley with entry point `entry_m` (`A`) swivelled to `swivel` (`û`); `θ = π` is `A`,
/// `θ = φ` the tangent point `C` (module docs).
pub fn circle_point(
    pulley: &PulleyMeta,
    entry_m: &Vector3<f64>,
    swivel: &Vector3<f64>,
    theta_rad: f64,
) -> Vector3<f64> {
    let e = Vector3::from(pulley.axis);
    let r = pulley.radius_m;
    entry_m + swivel * (r * (1.0 + theta_rad.cos())) + e * (r * theta_rad.sin())
}

/// The [`PULLEY_FIELDS`] of a solved cable.
pub(crate) fn solved_fields(sol: &PulleySolution) -> [f64; 5] {
    let u = sol.swivel;
    [u.x, u.y, u.z, sol.phi_rad, sol.span.length_m]
}

/// The [`PULLEY_FIELDS`] of the straight geometry (a cable whose curve is not drawn).
pub(crate) fn straight_fields(g: &PulleyGeometry) -> [f64; 5] {
    let u = g.swivel;
    [u.x, u.y, u.z, g.phi_rad, f64::NAN]
}
