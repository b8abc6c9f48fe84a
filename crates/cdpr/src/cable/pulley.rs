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
//! The free span is a catenary from `C` to `M` whose tangent at `C` is `t`. We parametrise the
//! catenary by its **anchor-end** force `F_a = τ_a t` (so the tangency holds by construction)
//! and its unstrained length `L0s`. With `H = |F_a,h|` (horizontal part), `V_a = F_a·ẑ`,
//! `V = V_a + w L0s` and Irvine's integrals `Φ, P, Q, Z`
//! ([`super::elastic_catenary`]), the catenary's displacement from `C` to its platform end is
//!
//! ```text
//! D = (Φ + c L0s) F_a,h + [Z + c L0s (V + V_a)/2] ẑ      (x = HΦ + cHL0 is odd in H: smooth at H = 0)
//! ```
//!
//! and the unknowns `(ψ, φ, τ_a, L0s)` solve
//!
//! ```text
//! C(ψ, φ) + D(ψ, φ, τ_a, L0s) − M = 0                         (3 equations)
//! √(H² + V²) − τ = 0                     given the platform-end tension τ, or
//! L0s + r β/(1 + c τ_a) − L0 = 0         given the whole unstrained length L0
//! ```
//!
//! The wrapped part carries the span's anchor-end tension `τ_a` (constant round a frictionless
//! pulley), so its unstrained length is `r β/(1 + c τ_a)`; it lies on the pulley, so it does
//! not sag.
//!
//! **Vertical swivel axis** (`e = ±ẑ`): the pulley plane is the vertical plane through `A` and
//! `M`, so `ψ` is known exactly (`û` the horizontal direction from `A` towards `M`) and the
//! span lies in the pulley plane; the equation normal to it holds identically, leaving the
//! 3 × 3 system in `(φ, τ_a, L0s)` — the 1-D tangency condition on `φ` solved together with
//! the catenary. **General axis**: the full 4 × 4 system; its first three equations say that
//! the catenary that leaves `C` along the pulley's tangent reaches `M`, i.e. both conditions
//! at once: the catenary's tangent at `C` lies in the pulley plane (the swivel `ψ`) and is
//! tangent to the circle (the wrap `φ`).
//!
//! Both are solved by Newton's method with the analytic Jacobian (chain rule through
//! [`super::elastic_catenary`]'s derivatives; `∂Φ/∂H = −P/H`, `∂Φ/∂V = −Q`,
//! `∂Φ/∂L0 = 1/T_a`), falling back to the trust-region dogleg ([`super::dogleg`]), from
//! the physical guess: the straight pulley geometry, the parabolic (given tension) or
//! small-sag (given length) catenary over its span, and that catenary's anchor tangent turned
//! into the pulley plane. If that fails, the exact catenary over the straight span
//! ([`CableSolver::solve_tension`] / [`CableSolver::solve_length`]) gives the start instead.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

use super::dogleg::{self, DoglegStatus, DoglegSystem};
use super::elastic_catenary::{self as ec, Integrals};
use super::{catenary, CablePlane, CableSolution, CableSolver, CableStatus};
use crate::kinematics::pulley::{normal_to, pulley_geometry, PulleyGeometry};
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
    /// `(ψ, φ, τ_a, L0s)` for warm starts (sagging models).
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

#[derive(Debug, Clone, Copy, PartialEq)]
enum Given {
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

fn solve(
    cable: &PulleyCable,
    point: &Vector3<f64>,
    given: Given,
    warm: Option<&PulleySolution>,
) -> PulleySolution {
    let solver = cable.solver;
    let value = match given {
        Given::Tension(t) | Given::Length(t) => t,
    };
    let finite = point
        .iter()
        .chain(cable.entry_m.iter())
        .chain(cable.up.iter());
    if !(value.is_finite() && value > 0.0 && finite.into_iter().all(|x| x.is_finite())) {
        return PulleySolution::failed(solver, CableStatus::InvalidInput, false);
    }
    let geometry = match pulley_geometry(cable.pulley, &cable.entry_m, point) {
        Ok(g) => g,
        Err(_) => return PulleySolution::failed(solver, CableStatus::InvalidInput, true),
    };
    let (w, c) = solver.model.effective(&solver.params);
    if w == 0.0 {
        return massless(cable, point, &geometry, given, c);
    }
    if matches!(given, Given::Length(l) if c == 0.0 && l <= geometry.length_m()) {
        // The straight path over the pulley is the shortest: an inextensible cable this
        // short cannot reach.
        return PulleySolution::failed(solver, CableStatus::Infeasible, false);
    }
    let sys = SpanSystem::new(cable, point, &geometry, given, w, c);
    sys.solve(cable, &geometry, warm)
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

/// `P/H²` (finite at `H = 0`, where `P = H² L0 g/(T T_a)` on the branch without a vertex).
fn p_over_h2(it: &Integrals, h: f64, v: f64, l0: f64, w: f64) -> f64 {
    let h2 = h * h;
    if h2 > 0.0 {
        return it.p / h2;
    }
    if w * l0 == 0.0 {
        return l0 / (it.t * it.t * it.t);
    }
    let den = v * it.ta + it.va * it.t;
    if v * it.va >= 0.0 && den != 0.0 {
        l0 * (v + it.va) / den / (it.t * it.ta)
    } else {
        f64::INFINITY
    }
}

/// The span system of the module docs in the scaled unknowns `y = (ψ, φ, τ_a/T₀, L0s/L_s)`,
/// residuals `((C + D − M)/L_s, closure)` with the closure `T/τ − 1` or `(L0s + rβ/(1+cτ_a) − L0)/L_s`.
#[derive(Debug, Clone, Copy)]
struct SpanSystem {
    w: f64,
    c: f64,
    r: f64,
    entry: Vector3<f64>,
    point: Vector3<f64>,
    e: Vector3<f64>,
    z: Vector3<f64>,
    b1: Vector3<f64>,
    b2: Vector3<f64>,
    given: Given,
    force_scale: f64,
    length_scale: f64,
    /// Vertical swivel axis: `ψ` fixed at this value, the 3 × 3 system.
    psi_fixed: Option<f64>,
}

impl SpanSystem {
    fn new(
        cable: &PulleyCable,
        point: &Vector3<f64>,
        g: &PulleyGeometry,
        given: Given,
        w: f64,
        c: f64,
    ) -> SpanSystem {
        let e = cable.pulley.axis;
        let b1 = normal_to(&e);
        let b2 = e.cross(&b1);
        let psi0 = g.swivel.dot(&b2).atan2(g.swivel.dot(&b1));
        let vertical = e.cross(&cable.up).norm() <= 1e-12;
        let force_scale = match given {
            Given::Tension(t) => t,
            Given::Length(_) => 1.0,
        };
        SpanSystem {
            w,
            c,
            r: cable.pulley.radius_m,
            entry: cable.entry_m,
            point: *point,
            e,
            z: cable.up,
            b1,
            b2,
            given,
            force_scale,
            length_scale: g.span_m.max(1e-9 * (1.0 + point.norm())),
            psi_fixed: vertical.then_some(psi0),
        }
    }

    fn swivel(&self, psi: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (s, c) = psi.sin_cos();
        (self.b1 * c + self.b2 * s, self.b2 * c - self.b1 * s)
    }

    /// Tangent point, tangent and anchor-end force of the unscaled unknowns.
    fn start_of(&self, x: &Vector4<f64>) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let (u, _) = self.swivel(x[0]);
        let (sp, cp) = x[1].sin_cos();
        let tangent_point = self.entry + (u * (1.0 + cp) + self.e * sp) * self.r;
        (u, tangent_point, u * sp - self.e * cp)
    }

    fn unscale(&self, y: &Vector4<f64>) -> Vector4<f64> {
        Vector4::new(
            y[0],
            y[1],
            y[2] * self.force_scale,
            y[3] * self.length_scale,
        )
    }

    fn scale(&self, x: &Vector4<f64>) -> Vector4<f64> {
        Vector4::new(
            x[0],
            x[1],
            x[2] / self.force_scale,
            x[3] / self.length_scale,
        )
    }

    /// Residual and Jacobian in the full scaled unknowns.
    fn full(&self, y: &Vector4<f64>) -> Option<(Vector4<f64>, Matrix4<f64>)> {
        let x = self.unscale(y);
        let (psi, phi, ta, l0) = (x[0], x[1], x[2], x[3]);
        if !(ta > 0.0 && l0 > 0.0) {
            return None;
        }
        let (w, c, r, e, z) = (self.w, self.c, self.r, self.e, self.z);
        let (t0, ls) = (self.force_scale, self.length_scale);
        let (u, du) = self.swivel(psi);
        let (sp, cp) = phi.sin_cos();
        let tangent_point = self.entry + (u * (1.0 + cp) + e * sp) * r;
        let dc_dpsi = du * (r * (1.0 + cp));
        let dc_dphi = (e * cp - u * sp) * r;
        let t = u * sp - e * cp;
        let dt_dpsi = du * sp;
        let dt_dphi = u * cp + e * sp;
        let fa = t * ta;
        let va = fa.dot(&z);
        let fh = fa - z * va;
        let h = fh.norm();
        let v = va + w * l0;
        let it = ec::integrals(h, v, l0, w);
        let k = it.phi + c * l0;
        let dz = it.z + 0.5 * c * l0 * (v + va);
        let disp = fh * k + z * dz;
        let pos = (tangent_point + disp - self.point) / ls;
        // G = ∂D/∂F_a: D_h = k F_h, ∂k/∂F_a = −(P/H²) F_hᵀ − Q ẑᵀ; ∂D_z/∂F_a = −Q F_hᵀ + (P + cL0s) ẑᵀ.
        let ph2 = p_over_h2(&it, h, v, l0, w);
        let grad_k = -(fh * ph2) - z * it.q;
        let grad_dz = z * (it.p + c * l0) - fh * it.q;
        let horizontal = Matrix3::identity() - z * z.transpose();
        let g = horizontal * k + fh * grad_k.transpose() + z * grad_dz.transpose();
        // ∂D/∂L0s at a fixed anchor force (V = V_a + w L0s moves).
        let dk_dl = 1.0 / it.ta - w * it.q + c;
        let ddz_dl = va / it.ta + c * va + w * (it.p + c * l0);
        let d_dl = fh * dk_dl + z * ddz_dl;
        let cols = [
            (dc_dpsi + g * dt_dpsi * ta) / ls,
            (dc_dphi + g * dt_dphi * ta) / ls,
            g * t * (t0 / ls),
            d_dl,
        ];
        let (closure, dclose) = match self.given {
            Given::Tension(tau) => {
                let grad_t = (fh + z * v) / it.t;
                (
                    it.t / tau - 1.0,
                    [
                        grad_t.dot(&dt_dpsi) * ta / tau,
                        grad_t.dot(&dt_dphi) * ta / tau,
                        grad_t.dot(&t) * t0 / tau,
                        w * v / it.t * ls / tau,
                    ],
                )
            }
            Given::Length(total) => {
                let beta = std::f64::consts::PI - phi;
                let s = 1.0 / (1.0 + c * ta);
                (
                    (l0 + r * beta * s - total) / ls,
                    [0.0, -r * s / ls, -r * beta * c * s * s * t0 / ls, 1.0],
                )
            }
        };
        let f = Vector4::new(pos.x, pos.y, pos.z, closure);
        let mut jac = Matrix4::zeros();
        for (j, col) in cols.iter().enumerate() {
            for i in 0..3 {
                jac[(i, j)] = col[i];
            }
            jac[(3, j)] = dclose[j];
        }
        Some((f, jac))
    }

    /// The starting unknowns (unscaled) from a catenary guess `(H, V, L0s)` over the span
    /// plane `plane`: its anchor-end force turned into the pulley plane on the side of `û₀`.
    fn start_from(
        &self,
        plane: &CablePlane,
        swivel0: &Vector3<f64>,
        h: f64,
        v: f64,
        l0: f64,
    ) -> Vector4<f64> {
        let va = v - self.w * l0;
        let fa = plane.x_hat * h + plane.z_hat * va;
        let ta = fa.norm();
        let t = fa / ta;
        let along = t.dot(&self.e);
        let swivel = match self.psi_fixed {
            Some(_) => *swivel0,
            None => {
                let perp = t - self.e * along;
                let n = perp.norm();
                if n > 1e-9 {
                    let s = if perp.dot(swivel0) < 0.0 { -1.0 } else { 1.0 };
                    perp * (s / n)
                } else {
                    *swivel0
                }
            }
        };
        let psi = swivel.dot(&self.b2).atan2(swivel.dot(&self.b1));
        let phi = t.dot(&swivel).atan2(-along);
        Vector4::new(psi, phi, ta, l0)
    }

    fn solve(
        mut self,
        cable: &PulleyCable,
        g: &PulleyGeometry,
        warm: Option<&PulleySolution>,
    ) -> PulleySolution {
        let solver = cable.solver;
        let Some(plane0) = CablePlane::with_up(&g.tangent_point_m, &self.point, &self.z) else {
            return PulleySolution::failed(solver, CableStatus::InvalidInput, false);
        };
        let mut starts: [Option<Vector4<f64>>; 3] = [None; 3];
        if let Some(p) = warm.filter(|p| p.status.is_converged() && p.unknowns[2] > 0.0) {
            let mut x = p.unknowns;
            if let Given::Tension(tau) = self.given {
                x[2] *= tau / p.span.tension_n;
            }
            if let Some(psi) = self.psi_fixed {
                x[0] = psi;
            }
            starts[0] = Some(x);
        }
        starts[1] = self.physical_guess(&plane0, g);
        if let Given::Length(_) = self.given {
            // Force scale from the best start available.
            let t = starts
                .iter()
                .flatten()
                .map(|x| x[2])
                .find(|t| t.is_finite() && *t > 0.0);
            self.force_scale = t.unwrap_or(self.w * self.length_scale).max(1e-300);
        }
        let mut best: Option<(CableStatus, Vector4<f64>, f64, usize)> = None;
        let mut iterations = 0;
        for k in 0..3 {
            if k == 2 {
                starts[2] = self.exact_guess(&plane0, g);
            }
            let Some(x0) = starts[k].filter(|x| x.iter().all(|v| v.is_finite())) else {
                continue;
            };
            let (status, x, res, its) = self.attempt(solver, &x0);
            iterations += its;
            if status == CableStatus::Converged {
                return self.finish(cable, x, CableStatus::Converged, res, iterations);
            }
            if res.is_finite() && best.as_ref().is_none_or(|b| res < b.2) {
                best = Some((status, x, res, iterations));
            }
        }
        match best {
            Some((status, x, res, its)) => self.finish(cable, x, status, res, its),
            None => PulleySolution::failed(solver, CableStatus::NotProgressing, false),
        }
    }

    /// Newton, then the dogleg, from the unscaled start `x0`.
    fn attempt(
        &self,
        solver: &CableSolver,
        x0: &Vector4<f64>,
    ) -> (CableStatus, Vector4<f64>, f64, usize) {
        let settings = &solver.settings.dogleg;
        let ok =
            |x: &Vector4<f64>| x[2] > 0.0 && x[3] > 0.0 && std::f64::consts::PI - x[1] > -1e-12;
        macro_rules! run {
            ($sys:expr, $y0:expr, $back:expr) => {{
                let sys = $sys;
                let y0 = $y0;
                let sol = dogleg::newton(&sys, y0, settings, 8)
                    .filter(|s| ok(&$back(&s.x)))
                    .unwrap_or_else(|| dogleg::solve(&sys, y0, settings));
                let x = $back(&sol.x);
                let status = match sol.status {
                    DoglegStatus::Converged if ok(&x) => CableStatus::Converged,
                    DoglegStatus::Converged => CableStatus::Infeasible,
                    DoglegStatus::MaxIterations => CableStatus::MaxIterations,
                    _ => CableStatus::NotProgressing,
                };
                (status, x, sol.residual, sol.iterations)
            }};
        }
        let y0 = self.scale(x0);
        match self.psi_fixed {
            Some(psi) => run!(
                Vertical(self),
                nalgebra::Vector3::new(y0[1], y0[2], y0[3]),
                |y: &Vector3<f64>| self.unscale(&Vector4::new(psi, y[0], y[1], y[2]))
            ),
            None => run!(General(self), y0, |y: &Vector4<f64>| self.unscale(y)),
        }
    }

    /// The parabolic (given tension) or small-sag (given length) catenary over the straight
    /// span, turned into the pulley plane.
    fn physical_guess(&self, plane: &CablePlane, g: &PulleyGeometry) -> Option<Vector4<f64>> {
        let (x, z) = (plane.x_m, plane.z_m);
        let (h, v, l0) = match self.given {
            Given::Tension(tau) => {
                if x > 0.0 {
                    catenary::parabolic_guess(self.w, self.c, x, z, tau)
                } else {
                    (0.0, if z < 0.0 { -tau } else { tau }, z.abs())
                }
            }
            Given::Length(total) => {
                let l0 = total - g.wrap_m;
                let (h, v) = catenary::length_guess(self.w, self.c, x, z, l0)?;
                (h, v, l0)
            }
        };
        (l0 > 0.0).then(|| self.start_from(plane, &g.swivel, h, v, l0))
    }

    /// The exact catenary over the straight span (the robust per-cable solvers), turned into
    /// the pulley plane.
    fn exact_guess(&self, plane: &CablePlane, g: &PulleyGeometry) -> Option<Vector4<f64>> {
        let solver = CableSolver::new(
            super::CableModel::ElasticCatenary,
            super::CableParams::new(self.w, (self.c > 0.0).then(|| 1.0 / self.c)),
        );
        let sol = match self.given {
            Given::Tension(tau) => solver.solve_tension(plane.x_m, plane.z_m, tau),
            Given::Length(total) => {
                solver.solve_length(plane.x_m, plane.z_m, (total - g.wrap_m).max(1e-9 * total))
            }
        };
        sol.status
            .is_converged()
            .then(|| self.start_from(plane, &g.swivel, sol.h_n, sol.v_n, sol.length_m))
    }

    /// The solution at the unscaled unknowns `x`.
    fn finish(
        &self,
        cable: &PulleyCable,
        x: Vector4<f64>,
        status: CableStatus,
        residual: f64,
        iterations: usize,
    ) -> PulleySolution {
        let solver = cable.solver;
        let (swivel, tangent_point, t) = self.start_of(&x);
        let (ta, l0) = (x[2], x[3]);
        let fa = t * ta;
        let va = fa.dot(&self.z);
        let h = (fa - self.z * va).norm();
        let v = va + self.w * l0;
        let Some(plane) = CablePlane::with_up(&tangent_point, &self.point, &self.z) else {
            return PulleySolution::failed(solver, CableStatus::InvalidInput, false);
        };
        let mut span = solver.forward(h, v, l0);
        span.x_m = plane.x_m;
        span.z_m = plane.z_m;
        span.chord_m = plane.chord_m();
        span.sag_correction_m = (span.arc_length_m - span.chord_m).max(0.0);
        span.residual = residual;
        span.iterations = iterations;
        span.status = status;
        let beta = (std::f64::consts::PI - x[1]).max(0.0);
        let wrap = self.r * beta;
        let wrap_unstrained = wrap / (1.0 + self.c * ta);
        PulleySolution {
            status,
            inside_pulley: false,
            swivel,
            phi_rad: x[1],
            wrap_rad: beta,
            wrap_m: wrap,
            wrap_unstrained_m: wrap_unstrained,
            tangent_point_m: tangent_point,
            plane,
            span,
            length_m: l0 + wrap_unstrained,
            residual,
            iterations,
            unknowns: x,
        }
    }
}

/// First-order sensitivities of a cable over its pulley at a solution, for robot-level Newton
/// methods (forward kinematics, coupled inverse kinematics, stiffness). `f` is the pull on
/// the platform ([`CablePlane::force_on_platform`] of the span), `L0` the whole unstrained
/// length from the entry point.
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

/// Sensitivities at `sol`, a converged solution of `cable` at `point_m` (module docs: the
/// implicit function theorem on the span system, in its 4 × 4 form whatever the axis, so
/// that `ψ` follows a sideways move of `M`). `None` for an inextensible massless cable (no
/// force law), an unconverged solution or a singular system.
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
    sys.psi_fixed = None;
    sys.force_scale = sol.unknowns[2];
    let x = sol.unknowns;
    let (_, jac) = sys.full(&sys.scale(&x))?;
    let lu = jac.lu();
    let (t0, ls) = (sys.force_scale, sys.length_scale);
    // ∂x/∂p = S ∂y/∂p, ∂y/∂p = −J⁻¹ ∂F/∂p.
    let unscale = |dy: Vector4<f64>| Vector4::new(dy[0], dy[1], dy[2] * t0, dy[3] * ls);
    let (_, _, t) = sys.start_of(&x);
    let (u, du) = sys.swivel(x[0]);
    let (sp, cp) = x[1].sin_cos();
    let ta = x[2];
    // f = −(τ_a t + w L0s ẑ): its Jacobian in the unscaled unknowns.
    let df = [-(du * sp) * ta, -(u * cp + sys.e * sp) * ta, -t, -sys.z * w];
    let df_dx = |dx: &Vector4<f64>| df[0] * dx[0] + df[1] * dx[1] + df[2] * dx[2] + df[3] * dx[3];
    let mut d_force_d_point = Matrix3::zeros();
    for k in 0..3 {
        // ∂F/∂M_k: the position rows, −e_k/L_s.
        let mut rhs = Vector4::zeros();
        rhs[k] = 1.0 / ls;
        let dx = unscale(lu.solve(&rhs)?);
        d_force_d_point.set_column(k, &df_dx(&dx));
    }
    // ∂F/∂L0: the closure row, −1/L_s.
    let dx_dl = unscale(lu.solve(&Vector4::new(0.0, 0.0, 0.0, 1.0 / ls))?);
    let d_force_d_length = df_dx(&dx_dl);
    // Given tension: the same position rows with the closure T/τ − 1, ∂/∂τ = −1/τ.
    let mut tsys = sys;
    let tau = sol.span.tension_n;
    tsys.given = Given::Tension(tau);
    tsys.force_scale = tau;
    let (_, tjac) = tsys.full(&tsys.scale(&x))?;
    let dy = tjac.lu().solve(&Vector4::new(0.0, 0.0, 0.0, 1.0 / tau))?;
    let dx_dt = Vector4::new(dy[0], dy[1], dy[2] * tau, dy[3] * ls);
    let s = 1.0 / (1.0 + c * ta);
    let beta = std::f64::consts::PI - x[1];
    let dl_dx = Vector4::new(0.0, -sys.r * s, -sys.r * beta * c * s * s, 1.0);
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

/// The general-axis 4 × 4 system.
struct General<'a>(&'a SpanSystem);

impl DoglegSystem<4> for General<'_> {
    fn eval(&self, y: &Vector4<f64>) -> Option<(Vector4<f64>, Matrix4<f64>)> {
        self.0.full(y)
    }
}

/// The vertical-axis 3 × 3 system in `(φ, τ_a/T₀, L0s/L_s)`: the residual's components along
/// `û` and `e` (the pulley plane, which holds the span) and the closure.
struct Vertical<'a>(&'a SpanSystem);

impl DoglegSystem<3> for Vertical<'_> {
    fn eval(&self, y: &Vector3<f64>) -> Option<(Vector3<f64>, Matrix3<f64>)> {
        let s = self.0;
        let psi = s.psi_fixed?;
        let (f, j) = s.full(&Vector4::new(psi, y[0], y[1], y[2]))?;
        let (u, _) = s.swivel(psi);
        let rows = [u, s.e];
        let mut out = Vector3::zeros();
        let mut jac = Matrix3::zeros();
        for (i, d) in rows.iter().enumerate() {
            out[i] = d.x * f[0] + d.y * f[1] + d.z * f[2];
            for k in 0..3 {
                jac[(i, k)] = d.x * j[(0, k + 1)] + d.y * j[(1, k + 1)] + d.z * j[(2, k + 1)];
            }
        }
        out[2] = f[3];
        for k in 0..3 {
            jac[(2, k)] = j[(3, k + 1)];
        }
        Some((out, jac))
    }
}
