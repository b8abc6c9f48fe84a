//! A cable over a swivelling guide pulley (SPEC §7.3): where its free span starts, how much
//! of it is wrapped, and the free span itself — for every cable model, given the
//! platform-end tension (inverse kinematics) or the whole unstrained length (forward
//! kinematics, simulation plant).
//!
//! This is the per-cable "free span start point + wrap" stage the robot-level solvers call:
//! [`solve_tension`] and [`solve_length`] return a [`PulleySolution`] whose
//! [`PulleySolution::plane`] is the free span's cable plane (origin at the tangent point
//! `C`, so [`CablePlane::force_on_platform`] gives the pull on the platform as for a cable
//! without pulley) and whose [`PulleySolution::span`] is the free span's [`CableSolution`];
//! [`PulleySolution::cable`] is the whole cable in the report's terms.
//!
//! # Geometry
//! Pulley: entry point `A` on the swivel axis (unit `e`, the direction in which the cable runs
//! into the pulley), radius `r`, swivel direction `û(ψ) = cos ψ b₁ + sin ψ b₂` (`b₁, b₂` a
//! fixed orthonormal basis normal to `e`), centre `c = A + r û`. The cable leaves the circle
//! at angle `φ` (see [`crate::kinematics::pulley`]):
//!
//! ```text
//! C(ψ, φ) = A + r [(1 + cos φ) û + sin φ e],   t(ψ, φ) = sin φ û − cos φ e,   β = π − φ
//! ```
//!
//! `t` is the unit tangent of the circle at `C` in the direction of travel: the free span must
//! leave `C` along `t` (in the pulley plane and tangent to the circle).
//!
//! # Massless cables (`straight`, `elastic`)
//! The free span is the straight tangent of [`crate::kinematics::pulley::pulley_geometry`];
//! the tension is the same along the span and round the frictionless pulley, so the whole
//! unstrained length is `L0 = (r β + |M − C|)/(1 + τ/EA)`, and given `L0` the tension follows in
//! closed form (slack if `L0 ≥ r β + |M − C|`).
//!
//! # Sagging cables (`catenary`, `elastic-catenary`)
//! The free span is a catenary from `C` to `M` whose tangent at `C` is `t`. We parametrise it
//! by its **anchor-end force** in the pulley plane, `F_a = a û + b e` (so the tangency holds
//! by construction: `t = F_a/τ_a`, `τ_a = √(a² + b²)`, `sin φ = a/τ_a`, `cos φ = −b/τ_a`, and
//! `C = A + r [(1 − b/τ_a) û + (a/τ_a) e]` — no trigonometry in the iteration), and its
//! unstrained length `L0s`. With `H = |F_a,h|` (horizontal part), `V_a = F_a·ẑ`,
//! `V = V_a + w L0s` and Irvine's integrals `Φ, P, Q, Z` ([`super::elastic_catenary`]), the
//! catenary's displacement from `C` to its platform end is
//!
//! ```text
//! D = (Φ + c L0s) F_a,h + [Z + c L0s (V + V_a)/2] ẑ      (x = HΦ + cHL0 is odd in H: smooth at H = 0)
//! ```
//!
//! and the unknowns `(ψ, a, b, L0s)` solve (`ψ` the swivel angle; the code uses
//! `δ = tan(ψ − ψ₀)` about the straight geometry's, see `span`)
//!
//! ```text
//! C + D − M = 0                                            (3 equations)
//! √(H² + V²) − τ = 0                     given the platform-end tension τ, or
//! L0s + r β/(1 + c τ_a) − L0 = 0         given the whole unstrained length L0, β = π − atan2(a, −b)
//! ```
//!
//! The wrapped part carries the span's anchor-end tension `τ_a` (constant round a frictionless
//! pulley), so its unstrained length is `r β/(1 + c τ_a)`; it lies on the pulley, so it does
//! not sag.
//!
//! **Vertical swivel axis** (`e = ±ẑ`): the pulley plane is the vertical plane through `A` and
//! `M`, so the swivel `ψ` is known exactly (`û` the horizontal direction from `A` towards `M`) and the
//! span lies in the pulley plane; the equation normal to it holds identically, leaving the
//! 3 × 3 system in `(a, b, L0s)`, solved in the plane's 2-D coordinates (the catenary's own
//! end-point map with a signed `H = a`): the 1-D tangency condition on `φ` solved together
//! with the catenary. **General axis**: the full 4 × 4 system; its first three equations say
//! that the catenary that leaves `C` along the pulley's tangent reaches `M`, i.e. both
//! conditions at once: the catenary's tangent at `C` lies in the pulley plane (the swivel `ψ`)
//! and is tangent to the circle (the wrap, through `a : b`).
//!
//! Both are solved by Newton's method with the analytic Jacobian (chain rule through
//! [`super::elastic_catenary`]'s derivatives; `∂Φ/∂H = −P/H`, `∂Φ/∂V = −Q`,
//! `∂Φ/∂L0 = 1/T_a`), falling back to the trust-region dogleg ([`super::dogleg`]), from
//! the physical guess: the straight pulley geometry, the parabolic (given tension) or
//! small-sag (given length) catenary over its span, and that catenary's anchor-end force
//! turned into the pulley plane. If that fails, the exact catenary over the straight span
//! ([`CableSolver::solve_tension`] / [`CableSolver::solve_length`]) gives the start instead.
//! The general-axis Newton evaluates the Jacobian only where it takes a step (not at the
//! converged point) and solves the 4 × 4 step by the adjugate (one division): from the
//! physical guess (scaled residual ~1e-4) it takes 2 steps per cable on tho8-pulleys (axes
//! tilted 45°). The pipeline's decoupled solves of a pose's cables run their Newton steps in
//! lockstep (`batch`, [`PulleyBatch`]), as the cables without pulleys do
//! ([`super::TensionBatch`]).
//!
//! Files: this one (the solutions and the massless closed forms), `span` (the sagging span's
//! system and its solve), `batch` (a pose's cables in lockstep), `sensitivity` (derivatives
//! for robot-level Newton methods).

mod batch;
mod sensitivity;
mod span;

pub use batch::{PulleyBatch, PulleyInputs};
pub use sensitivity::{sensitivity, PulleySensitivity};

use nalgebra::{Vector3, Vector4};

use super::{CablePlane, CableSolution, CableSolver, CableState, CableStatus};
use crate::kinematics::pulley::{pulley_geometry, PulleyGeometry};
use crate::model::Pulley;
/// A cable over its pulley, solved (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulleySolution {
    /// Outcome; [`CableStatus::InvalidInput`] with [`PulleySolution::inside_pulley`] set when
    /// the platform point is inside the pulley.
    pub status: CableStatus,
    /// The platform point lies inside the pulley circle: no cable can leave it towards it.
    pub inside_pulley: bool,
    /// Swivel direction `û` (unit, normal to the axis), B.
    pub swivel: Vector3<f64>,
    /// Angle `φ` of the tangent point on the circle, rad.
    pub phi_rad: f64,
    /// Wrap angle `β = π − φ`, rad.
    pub wrap_rad: f64,
    /// Wrapped arc `r β` (strained: the cable's centre line on the pulley), m.
    pub wrap_m: f64,
    /// Unstrained length of the wrapped part, `r β/(1 + c τ_a)`, m.
    pub wrap_unstrained_m: f64,
    /// Tangent point `C` where the free span starts, B, m.
    pub tangent_point_m: Vector3<f64>,
    /// The free span's cable plane (origin at `C`).
    pub plane: CablePlane,
    /// The free span from `C` to the platform point (its `length_m` is the span's only).
    pub span: CableSolution,
    /// Whole unstrained length from the entry point `A`: span plus wrap, m.
    pub length_m: f64,
    /// Residual of the solved system (scaled max-norm; 0 for closed forms).
    pub residual: f64,
    /// Newton / dogleg steps taken.
    pub iterations: usize,
    /// `(δ, a, b, L0s)` for warm starts and sensitivities (sagging models; see `span`).
    unknowns: Vector4<f64>,
}

impl PulleySolution {
    /// The whole cable in the terms of the reports (SPEC §7.3): `chord_m` and
    /// `sag_correction_m` are the free span's, `length_m` is the whole unstrained length from
    /// the entry point, `arc_length_m` the whole strained length (span arc plus wrap, so that
    /// `arc_length = chord + wrap + sag_correction`), `elongation_m = arc_length − length_m`;
    /// forces and tensions are the span's (the anchor-end tension is also the wrap's).
    pub fn cable(&self) -> CableSolution {
        let mut c = self.span;
        c.status = self.status;
        c.length_m = self.length_m;
        c.arc_length_m = self.span.arc_length_m + self.wrap_m;
        c.elongation_m = c.arc_length_m - c.length_m;
        c.residual = self.residual;
        c.iterations = self.iterations;
        c
    }

    /// `inside_pulley`, else the status's name.
    pub fn status_name(&self) -> &'static str {
        if self.inside_pulley {
            "inside_pulley"
        } else {
            self.status.name()
        }
    }

    fn failed(solver: &CableSolver, status: CableStatus, inside: bool) -> PulleySolution {
        let nan = f64::NAN;
        let v = Vector3::from_element(nan);
        PulleySolution {
            status,
            inside_pulley: inside,
            swivel: v,
            phi_rad: nan,
            wrap_rad: nan,
            wrap_m: nan,
            wrap_unstrained_m: nan,
            tangent_point_m: v,
            plane: CablePlane {
                anchor_m: v,
                x_hat: v,
                z_hat: v,
                x_m: nan,
                z_m: nan,
            },
            span: CableSolution::invalid(solver.model, status),
            length_m: nan,
            residual: nan,
            iterations: 0,
            unknowns: Vector4::from_element(nan),
        }
    }
}

/// One cable and its pulley: the inputs of [`solve_tension`] and [`solve_length`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulleyCable<'a> {
    /// The cable's model and parameters.
    pub solver: &'a CableSolver,
    /// The pulley.
    pub pulley: &'a Pulley,
    /// Entry point `A` (the cable's `anchor_m`), B, m.
    pub entry_m: Vector3<f64>,
    /// Unit vertical `ẑ = −g/|g|` ([`CablePlane::up`]).
    pub up: Vector3<f64>,
}

impl<'a> PulleyCable<'a> {
    /// The robot's cable `cable` over its pulley with model `solver`, `up` the unit vertical;
    /// `None` for a cable without a pulley.
    pub fn of(
        cable: &'a crate::model::Cable,
        solver: &'a CableSolver,
        up: Vector3<f64>,
    ) -> Option<PulleyCable<'a>> {
        Some(PulleyCable {
            solver,
            pulley: cable.pulley.as_ref()?,
            entry_m: cable.anchor_m,
            up,
        })
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Given {
    Tension(f64),
    Length(f64),
}

/// The cable over its pulley reaching `point_m` (`M`) with platform-end tension `tension_n`
/// (N, > 0); `warm`: a previous solution of the same cable to start from (trajectories,
/// coupled iterations).
pub fn solve_tension(
    cable: &PulleyCable,
    point_m: &Vector3<f64>,
    tension_n: f64,
    warm: Option<&PulleySolution>,
) -> PulleySolution {
    solve(cable, point_m, Given::Tension(tension_n), warm)
}

/// [`solve_tension`] given the straight geometry at `point_m` (as [`crate::StraightIk`] keeps
/// it in [`crate::StraightIk::pulley_geometry`]), which it does not compute again.
pub fn solve_tension_at(
    cable: &PulleyCable,
    point_m: &Vector3<f64>,
    geometry: &PulleyGeometry,
    tension_n: f64,
    warm: Option<&PulleySolution>,
) -> PulleySolution {
    if !(tension_n.is_finite() && tension_n >= 0.0) {
        return PulleySolution::failed(cable.solver, CableStatus::InvalidInput, false);
    }
    solve_from(cable, point_m, geometry, Given::Tension(tension_n), warm)
}

/// The cable over its pulley reaching `point_m` (`M`) with whole unstrained length
/// `length_m` (m, > 0, from the entry point); `warm` as in [`solve_tension`].
pub fn solve_length(
    cable: &PulleyCable,
    point_m: &Vector3<f64>,
    length_m: f64,
    warm: Option<&PulleySolution>,
) -> PulleySolution {
    solve(cable, point_m, Given::Length(length_m), warm)
}

/// A robot's cable `cable` (its anchor, or its pulley's entry point) reaching `point_m` with
/// whole unstrained length `length_m`: over its guide pulley if it has one ([`solve_length`],
/// from `pulley_warm`), else the plain given-length solve from the anchor (from `warm`). The
/// span's solution, its cable plane and, over a pulley, the pulley solution; `None` when the
/// cable has no plane (a zero chord, non-finite numbers, a zero gravity). What the forward
/// problem and the dynamic plant evaluate per cable.
pub fn solve_cable_length(
    cable: &crate::model::Cable,
    solver: &CableSolver,
    point_m: &Vector3<f64>,
    length_m: f64,
    gravity_m_s2: &Vector3<f64>,
    warm: Option<&CableState>,
    pulley_warm: Option<&PulleySolution>,
) -> Option<(CableSolution, CablePlane, Option<PulleySolution>)> {
    if cable.pulley.is_some() {
        let over = PulleyCable::of(cable, solver, CablePlane::up(gravity_m_s2)?)?;
        let s = solve_length(&over, point_m, length_m, pulley_warm);
        return Some((s.cable(), s.plane, Some(s)));
    }
    let plane = CablePlane::new(&cable.anchor_m, point_m, gravity_m_s2)?;
    let (x, z) = (plane.x_m, plane.z_m);
    let sol = match warm {
        Some(w) => solver.solve_length_warm(x, z, length_m, w),
        None => solver.solve_length(x, z, length_m),
    };
    Some((sol, plane, None))
}

fn solve(
    cable: &PulleyCable,
    point: &Vector3<f64>,
    given: Given,
    warm: Option<&PulleySolution>,
) -> PulleySolution {
    let solver = cable.solver;
    // A tension of exactly 0 N is a slack massless cable (SPEC §7.1); `solve_from` refuses
    // it for a sagging one, which cannot hang at 0 N.
    let value_ok = match given {
        Given::Tension(t) => t.is_finite() && t >= 0.0,
        Given::Length(l) => l.is_finite() && l > 0.0,
    };
    let finite = point
        .iter()
        .chain(cable.entry_m.iter())
        .chain(cable.up.iter());
    if !(value_ok && finite.into_iter().all(|x| x.is_finite())) {
        return PulleySolution::failed(solver, CableStatus::InvalidInput, false);
    }
    let geometry = match pulley_geometry(cable.pulley, &cable.entry_m, point) {
        Ok(g) => g,
        Err(_) => return PulleySolution::failed(solver, CableStatus::InvalidInput, true),
    };
    solve_from(cable, point, &geometry, given, warm)
}

/// [`solve`] from the straight geometry at `point` (already computed, e.g. by
/// [`crate::StraightIk`]).
fn solve_from(
    cable: &PulleyCable,
    point: &Vector3<f64>,
    geometry: &PulleyGeometry,
    given: Given,
    warm: Option<&PulleySolution>,
) -> PulleySolution {
    let solver = cable.solver;
    let (w, c) = solver.model.effective(&solver.params);
    if w == 0.0 {
        return massless(cable, point, geometry, given, c);
    }
    if given == Given::Tension(0.0) {
        return PulleySolution::failed(solver, CableStatus::InvalidInput, false);
    }
    if matches!(given, Given::Length(l) if c == 0.0 && l <= geometry.length_m()) {
        // The straight path over the pulley is the shortest: an inextensible cable this
        // short cannot reach.
        return PulleySolution::failed(solver, CableStatus::Infeasible, false);
    }
    let sys = span::SpanSystem::new(cable, point, geometry, given, w, c);
    sys.solve(cable, geometry, warm)
}

/// Straight or elastic cable over the pulley: closed form (module docs).
fn massless(
    cable: &PulleyCable,
    point: &Vector3<f64>,
    g: &PulleyGeometry,
    given: Given,
    c: f64,
) -> PulleySolution {
    let solver = cable.solver;
    let Some(plane) = CablePlane::with_up(&g.tangent_point_m, point, &cable.up) else {
        return PulleySolution::failed(solver, CableStatus::InvalidInput, false);
    };
    let (span, length) = match given {
        Given::Tension(t) => {
            let span = solver.solve_tension(plane.x_m, plane.z_m, t);
            (span, span.length_m + g.wrap_m / (1.0 + c * t))
        }
        Given::Length(l) => {
            // The span's share of the length: the same stretch (or slack) as the whole cable.
            let share = l * g.span_m / (g.span_m + g.wrap_m);
            (solver.solve_length(plane.x_m, plane.z_m, share), l)
        }
    };
    PulleySolution {
        status: span.status,
        inside_pulley: false,
        swivel: g.swivel,
        phi_rad: g.phi_rad,
        wrap_rad: g.wrap_rad,
        wrap_m: g.wrap_m,
        wrap_unstrained_m: length - span.length_m,
        tangent_point_m: g.tangent_point_m,
        plane,
        span,
        length_m: length,
        residual: span.residual,
        iterations: 0,
        unknowns: Vector4::from_element(f64::NAN),
    }
}
