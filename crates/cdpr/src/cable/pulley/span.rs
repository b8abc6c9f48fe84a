//! The sagging free span over a pulley: the system of the module docs ([`super`]) in the
//! unknowns `(δ, a, b, L0s)` and its solve. The swivel is parametrised without trigonometry
//! about the straight geometry's `û₀`: `û(δ) = (û₀ + δ n₀)/√(1 + δ²)`, `n₀ = e × û₀`
//! (`δ = tan(ψ − ψ₀)`: the sag turns the swivel by far less than 90°).

use std::cell::Cell;

use nalgebra::{Matrix3, Matrix4, Vector2, Vector3, Vector4};

use super::{Given, PulleyCable, PulleySolution};
use crate::cable::dogleg::{self, DoglegSettings, DoglegStatus, DoglegSystem, Newton};
use crate::cable::elastic_catenary::{self as ec, Integrals};
use crate::cable::{
    catenary, trda, CableModel, CableParams, CablePlane, CableSolver, CableState, CableStatus,
};
use crate::kinematics::pulley::PulleyGeometry;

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

/// `β = π − φ` with `φ = atan2(a, −b)` (`sin φ = a/τ_a`, `cos φ = −b/τ_a`), and its
/// derivatives with respect to `(a, b)`.
fn wrap_angle(a: f64, b: f64) -> (f64, f64, f64) {
    let t2 = a * a + b * b;
    (std::f64::consts::PI - a.atan2(-b), b / t2, -a / t2)
}

/// Whether converged unknowns are a cable: a non-zero anchor force and a positive length.
pub(super) fn admissible(x: &Vector4<f64>) -> bool {
    x[1].abs() + x[2].abs() > 0.0 && x[3] > 0.0
}

/// The span system of the module docs in the scaled unknowns
/// `y = (δ, a/T₀, b/T₀, L0s/L_s)`, residuals `((C + D − M)/L_s, closure)` with the closure
/// `T/τ − 1` or `(L0s + rβ/(1+cτ_a) − L0)/L_s`.
#[derive(Debug, Clone)]
pub(super) struct SpanSystem {
    pub(super) w: f64,
    pub(super) c: f64,
    pub(super) r: f64,
    entry: Vector3<f64>,
    point: Vector3<f64>,
    pub(super) e: Vector3<f64>,
    pub(super) z: Vector3<f64>,
    /// The swivel of the straight geometry `û₀` (the exact one for a vertical axis).
    swivel0: Vector3<f64>,
    /// `n₀ = e × û₀`, the normal of the straight geometry's pulley plane.
    normal0: Vector3<f64>,
    pub(super) given: Given,
    pub(super) force_scale: f64,
    pub(super) length_scale: f64,
    /// Vertical swivel axis: the swivel held at the straight geometry's (`δ = 0`), the
    /// 3 × 3 system.
    pub(super) vertical: bool,
    /// `e·ẑ` (±1 for a vertical axis).
    s: f64,
    /// The platform point in the pulley plane of a vertical axis: along `û₀`, along `ẑ`.
    plane_point: Vector2<f64>,
    /// The unscaled unknowns of the last evaluation and the catenary's integrals there: the
    /// converged solution's report reuses them.
    last: Cell<Option<(Vector4<f64>, Integrals)>>,
}

impl SpanSystem {
    #[inline]
    pub(super) fn new(
        cable: &PulleyCable,
        point: &Vector3<f64>,
        g: &PulleyGeometry,
        given: Given,
        w: f64,
        c: f64,
    ) -> SpanSystem {
        let e = cable.pulley.axis;
        let z = cable.up;
        let vertical = e.cross(&z).norm() <= 1e-12;
        let force_scale = match given {
            Given::Tension(t) => t,
            Given::Length(_) => 1.0,
        };
        let rel = point - cable.entry_m;
        SpanSystem {
            w,
            c,
            r: cable.pulley.radius_m,
            entry: cable.entry_m,
            point: *point,
            e,
            z,
            swivel0: g.swivel,
            normal0: e.cross(&g.swivel),
            given,
            force_scale,
            length_scale: g.span_m.max(1e-9 * (1.0 + point.norm())),
            vertical,
            s: e.dot(&z),
            plane_point: Vector2::new(rel.dot(&g.swivel), rel.dot(&z)),
            last: Cell::new(None),
        }
    }

    /// `û(δ)` and `∂û/∂δ = (n₀ − δ û₀)/(1 + δ²)^{3/2}`.
    pub(super) fn swivel(&self, delta: f64) -> (Vector3<f64>, Vector3<f64>) {
        let q = 1.0 / (1.0 + delta * delta).sqrt();
        let (u0, n0) = (self.swivel0, self.normal0);
        ((u0 + n0 * delta) * q, (n0 - u0 * delta) * (q * q * q))
    }

    /// The `δ` of a swivel `û` (on the side of `û₀`; 0 when it is not).
    pub(super) fn delta_of(&self, u: &Vector3<f64>) -> f64 {
        let c = u.dot(&self.swivel0);
        if c > 0.0 {
            u.dot(&self.normal0) / c
        } else {
            0.0
        }
    }

    /// Swivel, tangent point and anchor-end force `a û + b e` of the unscaled unknowns.
    pub(super) fn start_of(&self, x: &Vector4<f64>) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let u = if self.vertical {
            self.swivel0
        } else {
            self.swivel(x[0]).0
        };
        let (a, b) = (x[1], x[2]);
        let ta = (a * a + b * b).sqrt();
        let tangent_point = self.entry + (u * (1.0 - b / ta) + self.e * (a / ta)) * self.r;
        (u, tangent_point, u * a + self.e * b)
    }

    pub(super) fn unscale(&self, y: &Vector4<f64>) -> Vector4<f64> {
        let (t0, ls) = (self.force_scale, self.length_scale);
        Vector4::new(y[0], y[1] * t0, y[2] * t0, y[3] * ls)
    }

    /// The unscaled unknowns of the vertical-axis system's `(a/T₀, b/T₀, L0s/L_s)` (`δ = 0`).
    fn unvertical(&self, y: &Vector3<f64>) -> Vector4<f64> {
        self.unscale(&Vector4::new(0.0, y[0], y[1], y[2]))
    }

    pub(super) fn scale(&self, x: &Vector4<f64>) -> Vector4<f64> {
        let (t0, ls) = (self.force_scale, self.length_scale);
        Vector4::new(x[0], x[1] / t0, x[2] / t0, x[3] / ls)
    }

    /// The given-length closure `(L0s + rβ/(1 + cτ_a) − L0)/L_s` and its derivatives with
    /// respect to `(a, b, L0s)` (unscaled).
    fn length_closure(&self, total: f64, a: f64, b: f64, l0: f64) -> (f64, [f64; 3]) {
        let ls = self.length_scale;
        let (beta, db_da, db_db) = wrap_angle(a, b);
        let ta = a.hypot(b);
        let s = 1.0 / (1.0 + self.c * ta);
        let ds = -self.c * s * s / ta;
        let r = self.r;
        (
            (l0 + r * beta * s - total) / ls,
            [
                r * (db_da * s + beta * ds * a) / ls,
                r * (db_db * s + beta * ds * b) / ls,
                1.0 / ls,
            ],
        )
    }

    /// Vertical axis: residual and Jacobian in `y = (a/T₀, b/T₀, L0s/L_s)`, in the pulley
    /// plane's coordinates (along `û₀`, along `ẑ`) with the signed `H = a`, `V_a = s b`.
    fn vertical_eval(&self, y: &Vector3<f64>) -> Option<(Vector3<f64>, Matrix3<f64>)> {
        let (t0, ls) = (self.force_scale, self.length_scale);
        let (a, b, l0) = (y[0] * t0, y[1] * t0, y[2] * ls);
        let ta2 = a * a + b * b;
        if !(l0 > 0.0 && ta2 > 0.0) {
            return None;
        }
        let (w, c, r, s) = (self.w, self.c, self.r, self.s);
        let ta = ta2.sqrt();
        let ta3 = ta2 * ta;
        let va = s * b;
        let v = va + w * l0;
        let it = ec::integrals(a, v, l0, w);
        // (Even in H: the integrals of the signed H = a are those of |a|.)
        self.last.set(Some((Vector4::new(0.0, a, b, l0), it)));
        let (end, j) = ec::end_point_jacobian_from(&it, a, v, l0, c);
        // C − A = r [(1 − b/τ_a) û + (a/τ_a) e], e = s ẑ.
        let cx = r * (1.0 - b / ta);
        let cz = s * r * a / ta;
        let (dcx_da, dcx_db) = (r * a * b / ta3, -r * a * a / ta3);
        let (dcz_da, dcz_db) = (s * r * b * b / ta3, -s * r * a * b / ta3);
        let m = &self.plane_point;
        let (closure, dclose) = match self.given {
            Given::Tension(tau) => {
                let t = it.t;
                (
                    t / tau - 1.0,
                    [a / t / tau, s * v / t / tau, w * v / t / tau],
                )
            }
            Given::Length(total) => self.length_closure(total, a, b, l0),
        };
        let f = Vector3::new((cx + end.x - m.x) / ls, (cz + end.y - m.y) / ls, closure);
        let k = t0 / ls;
        let jac = Matrix3::new(
            (dcx_da + j[(0, 0)]) * k,
            (dcx_db + s * j[(0, 1)]) * k,
            j[(0, 2)] + w * j[(0, 1)],
            (dcz_da + j[(1, 0)]) * k,
            (dcz_db + s * j[(1, 1)]) * k,
            j[(1, 2)] + w * j[(1, 1)],
            dclose[0] * t0,
            dclose[1] * t0,
            dclose[2] * ls,
        );
        Some((f, jac))
    }

    /// General axis: residual and Jacobian in the full scaled unknowns (also the form the
    /// sensitivities use, whatever the axis).
    pub(super) fn full(&self, y: &Vector4<f64>) -> Option<(Vector4<f64>, Matrix4<f64>)> {
        let mut at = FullPoint::default();
        let f = self.residual(y, &mut at)?;
        Some((f, self.jacobian(&at)))
    }

    #[inline]
    /// The general-axis residual at the scaled unknowns `y` (`None` unless finite), and in
    /// `at` what its Jacobian needs.
    fn residual(&self, y: &Vector4<f64>, at: &mut FullPoint) -> Option<Vector4<f64>> {
        let x = self.unscale(y);
        let (delta, a, b, l0) = (x[0], x[1], x[2], x[3]);
        let ta2 = a * a + b * b;
        if !(l0 > 0.0 && ta2 > 0.0) {
            return None;
        }
        let (w, c, r, e, z) = (self.w, self.c, self.r, self.e, self.z);
        let ls = self.length_scale;
        let ta = ta2.sqrt();
        let (u, du) = self.swivel(delta);
        let fa = u * a + e * b;
        let tangent_point = self.entry + (u * (1.0 - b / ta) + e * (a / ta)) * r;
        let va = fa.dot(&z);
        let fh = fa - z * va;
        let h = fh.norm();
        let v = va + w * l0;
        let it = ec::integrals(h, v, l0, w);
        self.last.set(Some((x, it)));
        let k = it.phi + c * l0;
        let dz = it.z + 0.5 * c * l0 * (v + va);
        let pos = (tangent_point + fh * k + z * dz - self.point) * (1.0 / ls);
        let closure = match self.given {
            Given::Tension(tau) => it.t / tau - 1.0,
            Given::Length(total) => self.length_closure(total, a, b, l0).0,
        };
        *at = FullPoint {
            x,
            ta,
            u,
            du,
            fh,
            h,
            va,
            v,
            k,
            it,
        };
        let f = Vector4::new(pos.x, pos.y, pos.z, closure);
        f.iter().all(|v| v.is_finite()).then_some(f)
    }

    #[inline]
    /// The general-axis Jacobian at a point [`SpanSystem::residual`] evaluated.
    fn jacobian(&self, at: &FullPoint) -> Matrix4<f64> {
        let (a, b, l0) = (at.x[1], at.x[2], at.x[3]);
        let (w, c, r, e, z) = (self.w, self.c, self.r, self.e, self.z);
        let (t0, ls) = (self.force_scale, self.length_scale);
        let FullPoint {
            ta,
            u,
            du,
            fh,
            h,
            va,
            v,
            k,
            it,
            ..
        } = *at;
        let ta3 = ta * ta * ta;
        let dc_ddelta = du * (r * (1.0 - b / ta));
        let dc_da = (u * (a * b) + e * (b * b)) * (r / ta3);
        let dc_db = -(u * (a * a) + e * (a * b)) * (r / ta3);
        // G = ∂D/∂F_a: D_h = k F_h, ∂k/∂F_a = −(P/H²) F_hᵀ − Q ẑᵀ; ∂D_z/∂F_a = −Q F_hᵀ + (P + cL0s) ẑᵀ.
        let ph2 = p_over_h2(&it, h, v, l0, w);
        // G v = k (v − (ẑ·v) ẑ) + (∇k·v) F_h + (∇D_z·v) ẑ, without forming G.
        let pz = it.p + c * l0;
        let g = |v: &Vector3<f64>| {
            let (zv, hv) = (z.dot(v), fh.dot(v));
            v * k + fh * (-ph2 * hv - it.q * zv) + z * ((pz - k) * zv - it.q * hv)
        };
        // ∂D/∂L0s at a fixed anchor force (V = V_a + w L0s moves).
        let dk_dl = 1.0 / it.ta - w * it.q + c;
        let ddz_dl = va / it.ta + c * va + w * (it.p + c * l0);
        let d_dl = fh * dk_dl + z * ddz_dl;
        let inv_ls = 1.0 / ls;
        let cols = [
            (dc_ddelta + g(&du) * a) * inv_ls,
            (dc_da + g(&u)) * (t0 * inv_ls),
            (dc_db + g(&e)) * (t0 * inv_ls),
            d_dl,
        ];
        let dclose = match self.given {
            Given::Tension(tau) => {
                let inv_t = 1.0 / it.t;
                let grad_t = (fh + z * v) * (inv_t / tau);
                [
                    grad_t.dot(&du) * a,
                    grad_t.dot(&u) * t0,
                    grad_t.dot(&e) * t0,
                    w * v * inv_t * ls / tau,
                ]
            }
            Given::Length(total) => {
                let (_, d) = self.length_closure(total, a, b, l0);
                [0.0, d[0] * t0, d[1] * t0, d[2] * ls]
            }
        };
        let mut jac = Matrix4::zeros();
        for (j, col) in cols.iter().enumerate() {
            for i in 0..3 {
                jac[(i, j)] = col[i];
            }
            jac[(3, j)] = dclose[j];
        }
        jac
    }

    /// The starting unknowns (unscaled) from a catenary guess `(H, V, L0s)` over the span
    /// plane `plane`: its anchor-end force turned into the pulley plane on the side of `û₀`.
    fn start_from(&self, plane: &CablePlane, h: f64, v: f64, l0: f64) -> Vector4<f64> {
        let fa = plane.x_hat * h + plane.z_hat * (v - self.w * l0);
        let b = fa.dot(&self.e);
        if self.vertical {
            return Vector4::new(0.0, fa.dot(&self.swivel0), b, l0);
        }
        let perp = fa - self.e * b;
        let n = perp.norm();
        let swivel = if n > 1e-9 * fa.norm() {
            let s = if perp.dot(&self.swivel0) < 0.0 {
                -1.0
            } else {
                1.0
            };
            perp * (s / n)
        } else {
            self.swivel0
        };
        Vector4::new(self.delta_of(&swivel), fa.dot(&swivel), b, l0)
    }

    pub(super) fn solve(
        mut self,
        cable: &PulleyCable,
        g: &PulleyGeometry,
        warm: Option<&PulleySolution>,
    ) -> PulleySolution {
        let solver = cable.solver;
        let Some(plane0) = self.straight_plane(g) else {
            return PulleySolution::failed(solver, CableStatus::InvalidInput, false);
        };
        // Starts: the warm one, the physical guess, the exact guess — each computed only when
        // the ones before it fail (the physical guess first where the warm start gives no
        // force scale).
        let mut starts: [Option<Vector4<f64>>; 3] = [None; 3];
        starts[0] = self.warm_guess(warm);
        let force = |x: &Vector4<f64>| Some(x[1].hypot(x[2])).filter(|t| t.is_finite() && *t > 0.0);
        if let Given::Length(_) = self.given {
            // Force scale from the best start available.
            let mut t = starts[0].as_ref().and_then(force);
            if t.is_none() {
                starts[1] = self.physical_guess(&plane0, g);
                t = starts[1].as_ref().and_then(force);
            }
            self.force_scale = t.unwrap_or(self.w * self.length_scale).max(1e-300);
        }
        let mut best: Option<(CableStatus, Vector4<f64>, f64, usize)> = None;
        let mut iterations = 0;
        for k in 0..3 {
            if k == 1 && starts[1].is_none() {
                starts[1] = self.physical_guess(&plane0, g);
            }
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

    /// A previous solution's unknowns as a start at this point (the swivel's `δ` taken
    /// relative to this point's straight swivel, the force scaled to the given tension).
    pub(super) fn warm_guess(&self, warm: Option<&PulleySolution>) -> Option<Vector4<f64>> {
        let p = warm.filter(|p| p.status.is_converged() && p.unknowns[3] > 0.0)?;
        let mut x = p.unknowns;
        x[0] = if self.vertical {
            0.0
        } else {
            self.delta_of(&p.swivel)
        };
        if let Given::Tension(tau) = self.given {
            let k = tau / p.span.tension_n;
            x[1] *= k;
            x[2] *= k;
        }
        Some(x)
    }

    /// Newton's fast path from the unscaled start `x0` to its end: the admissible converged
    /// unknowns, their residual and the steps, or `None` (then the dogleg runs).
    fn newton(
        &self,
        x0: &Vector4<f64>,
        settings: &DoglegSettings,
    ) -> Option<(Vector4<f64>, f64, usize)> {
        let mut it = SpanNewton::for_system(self);
        if !it.restart(self, x0) {
            return None;
        }
        while !it.advance(self, settings)? {}
        it.converged(self)
    }

    /// Newton, then the dogleg, from the unscaled start `x0`.
    fn attempt(
        &self,
        solver: &CableSolver,
        x0: &Vector4<f64>,
    ) -> (CableStatus, Vector4<f64>, f64, usize) {
        let settings = &solver.settings.dogleg;
        if let Some((x, residual, iterations)) = self.newton(x0, settings) {
            return (CableStatus::Converged, x, residual, iterations);
        }
        let ok = admissible;
        let y0 = self.scale(x0);
        let (sol_status, x, residual, iterations) = if self.vertical {
            let y0 = Vector3::new(y0[1], y0[2], y0[3]);
            let sol = dogleg::solve(&Vertical(self), y0, settings);
            (
                sol.status,
                self.unvertical(&sol.x),
                sol.residual,
                sol.iterations,
            )
        } else {
            let sol = dogleg::solve(&General(self), y0, settings);
            (
                sol.status,
                self.unscale(&sol.x),
                sol.residual,
                sol.iterations,
            )
        };
        let status = match sol_status {
            DoglegStatus::Converged if ok(&x) => CableStatus::Converged,
            DoglegStatus::Converged => CableStatus::Infeasible,
            DoglegStatus::MaxIterations => CableStatus::MaxIterations,
            _ => CableStatus::NotProgressing,
        };
        (status, x, residual, iterations)
    }

    /// The straight free span's plane (from the straight tangent point).
    pub(super) fn straight_plane(&self, g: &PulleyGeometry) -> Option<CablePlane> {
        CablePlane::with_up(&g.tangent_point_m, &self.point, &self.z)
    }

    /// The parabolic (given tension) or small-sag (given length) catenary over the straight
    /// span, turned into the pulley plane.
    pub(super) fn physical_guess(
        &self,
        plane: &CablePlane,
        g: &PulleyGeometry,
    ) -> Option<Vector4<f64>> {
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
        (l0 > 0.0).then(|| self.start_from(plane, h, v, l0))
    }

    /// The exact catenary over the straight span (the robust per-cable solvers), turned into
    /// the pulley plane.
    fn exact_guess(&self, plane: &CablePlane, g: &PulleyGeometry) -> Option<Vector4<f64>> {
        let solver = CableSolver::new(
            CableModel::ElasticCatenary,
            CableParams::new(self.w, (self.c > 0.0).then(|| 1.0 / self.c)),
        );
        let sol = match self.given {
            Given::Tension(tau) => solver.solve_tension(plane.x_m, plane.z_m, tau),
            Given::Length(total) => {
                solver.solve_length(plane.x_m, plane.z_m, (total - g.wrap_m).max(1e-9 * total))
            }
        };
        sol.status
            .is_converged()
            .then(|| self.start_from(plane, sol.h_n, sol.v_n, sol.length_m))
    }

    /// The solution at the unscaled unknowns `x`.
    pub(super) fn finish(
        &self,
        cable: &PulleyCable,
        x: Vector4<f64>,
        status: CableStatus,
        residual: f64,
        iterations: usize,
    ) -> PulleySolution {
        let solver = cable.solver;
        let (swivel, tangent_point, fa) = self.start_of(&x);
        let (a, b, l0) = (x[1], x[2], x[3]);
        let (h, v) = if self.vertical {
            (a.abs(), self.s * b + self.w * l0)
        } else {
            let va = fa.dot(&self.z);
            ((fa - self.z * va).norm(), va + self.w * l0)
        };
        let Some(plane) = CablePlane::with_up(&tangent_point, &self.point, &self.z) else {
            return PulleySolution::failed(solver, CableStatus::InvalidInput, false);
        };
        let key = if self.vertical {
            Vector4::new(0.0, a, b, l0)
        } else {
            x
        };
        let it = match self.last.get() {
            Some((k, it)) if k == key => it,
            _ => ec::integrals(h, v, l0, self.w),
        };
        let state = CableState {
            h_n: h,
            v_n: v,
            length_m: l0,
        };
        let (px, pz) = (plane.x_m, plane.z_m);
        let span =
            trda::heavy_solution_from(solver, status, state, &it, px, pz, residual, iterations);
        let (beta, _, _) = wrap_angle(a, b);
        let wrap = self.r * beta;
        let wrap_unstrained = wrap / (1.0 + self.c * (a * a + b * b).sqrt());
        PulleySolution {
            status,
            inside_pulley: false,
            swivel,
            phi_rad: std::f64::consts::PI - beta,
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

/// Newton's fast path on a span system, one step at a time ([`SpanNewton::advance`]), so
/// that [`super::batch::PulleyBatch`] can step a pose's cables in lockstep: on the vertical
/// axis the 3 × 3 system by [`dogleg::Newton`], on a general axis the 4 × 4 one by
/// [`GeneralNewton`]. The scalar solve ([`SpanSystem::solve`]) runs it to its end: the same
/// arithmetic in the same order either way.
/// (Unboxed variants: a batch's lanes hold one each, reused in place, with no allocation.)
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy)]
pub(super) enum SpanNewton {
    Vertical(Newton<3>),
    General(GeneralNewton),
}

impl SpanNewton {
    /// A fresh iteration for `sys`'s axis (not started).
    pub(super) fn for_system(sys: &SpanSystem) -> SpanNewton {
        if sys.vertical {
            SpanNewton::Vertical(Newton::default())
        } else {
            SpanNewton::General(GeneralNewton::default())
        }
    }

    /// Evaluates `sys` at the unscaled start `x0`, in place (a batch's lanes are reused
    /// from pose to pose); `false` if it cannot be evaluated there.
    pub(super) fn restart(&mut self, sys: &SpanSystem, x0: &Vector4<f64>) -> bool {
        if sys.vertical != matches!(self, SpanNewton::Vertical(_)) {
            *self = SpanNewton::for_system(sys);
        }
        let y0 = sys.scale(x0);
        match self {
            SpanNewton::Vertical(it) => {
                it.restart(&Vertical(sys), Vector3::new(y0[1], y0[2], y0[3]))
            }
            SpanNewton::General(it) => it.restart(sys, &y0),
        }
    }

    /// `Some(true)`: converged; `Some(false)`: one step taken; `None`: the fast path failed.
    pub(super) fn advance(&mut self, sys: &SpanSystem, settings: &DoglegSettings) -> Option<bool> {
        if self.propose(sys, settings)? {
            return Some(true);
        }
        self.try_trial(sys)?;
        Some(false)
    }

    /// The first half of [`SpanNewton::advance`] (a batch runs each half over all its lanes
    /// in turn): on a general axis the trial point, on a vertical one the whole step.
    pub(super) fn propose(&mut self, sys: &SpanSystem, settings: &DoglegSettings) -> Option<bool> {
        match self {
            SpanNewton::Vertical(it) => it.advance(&Vertical(sys), settings, settings.newton_steps),
            SpanNewton::General(it) => it.propose(sys, settings),
        }
    }

    /// The second half of [`SpanNewton::advance`]: on a general axis the trial point
    /// evaluated and taken (`None` if it does not lower the residual).
    pub(super) fn try_trial(&mut self, sys: &SpanSystem) -> Option<()> {
        match self {
            SpanNewton::Vertical(_) => Some(()),
            SpanNewton::General(it) => it.try_trial(sys),
        }
    }

    /// After convergence: the unscaled unknowns if admissible, their residual and the steps.
    pub(super) fn converged(&self, sys: &SpanSystem) -> Option<(Vector4<f64>, f64, usize)> {
        let (x, residual, iterations) = match self {
            SpanNewton::Vertical(it) => {
                let sol = it.solution();
                (sys.unvertical(&sol.x), sol.residual, sol.iterations)
            }
            SpanNewton::General(it) => (sys.unscale(&it.y), it.res, it.iterations),
        };
        admissible(&x).then_some((x, residual, iterations))
    }
}

/// [`dogleg::Newton`] on the general-axis system with the Jacobian evaluated only where a
/// step is taken (not at the converged point): the same iterates, one Jacobian fewer; the
/// 4 × 4 step by the adjugate ([`newton_step`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct GeneralNewton {
    /// The current point and the trial, alternating (`at[cur]` the current one).
    at: [FullPoint; 2],
    cur: usize,
    y: Vector4<f64>,
    f: Vector4<f64>,
    res: f64,
    /// The next step's trial point ([`GeneralNewton::propose`]).
    trial: Vector4<f64>,
    iterations: usize,
    evaluations: usize,
}

impl Default for GeneralNewton {
    fn default() -> Self {
        GeneralNewton {
            at: [FullPoint::default(); 2],
            cur: 0,
            y: Vector4::zeros(),
            f: Vector4::zeros(),
            res: f64::NAN,
            trial: Vector4::zeros(),
            iterations: 0,
            evaluations: 0,
        }
    }
}

impl GeneralNewton {
    /// Evaluates the residual at the scaled `y0`, in place; `false` unless finite.
    fn restart(&mut self, sys: &SpanSystem, y0: &Vector4<f64>) -> bool {
        if !y0.iter().all(|v| v.is_finite()) {
            return false;
        }
        let Some(f) = sys.residual(y0, &mut self.at[0]) else {
            return false;
        };
        (self.cur, self.y, self.f, self.res) = (0, *y0, f, norm_inf(&f));
        (self.iterations, self.evaluations) = (0, 1);
        true
    }

    /// As the start of [`dogleg::Newton::advance`] (`settings.newton_steps` steps at most):
    /// `Some(true)` converged, `Some(false)` the trial point of the next step computed.
    fn propose(&mut self, sys: &SpanSystem, settings: &DoglegSettings) -> Option<bool> {
        if self.res <= settings.ftol {
            return Some(true);
        }
        if self.iterations >= settings.newton_steps || self.evaluations >= settings.max_evaluations
        {
            return None;
        }
        // (A non-finite Jacobian gives a non-finite step, which `newton_step` refuses.)
        let jac = sys.jacobian(&self.at[self.cur]);
        self.trial = self.y - newton_step(&jac, &self.f)?;
        self.evaluations += 1;
        Some(false)
    }

    /// The trial point evaluated and taken if it lowers the residual (the first step: if it
    /// raises it less than [`FIRST_STEP_GROWTH`]-fold), else `None`.
    fn try_trial(&mut self, sys: &SpanSystem) -> Option<()> {
        let ft = sys.residual(&self.trial, &mut self.at[1 - self.cur])?;
        let rt = norm_inf(&ft);
        let bound = if self.iterations == 0 {
            FIRST_STEP_GROWTH * self.res
        } else {
            self.res
        };
        if rt >= bound {
            return None;
        }
        (self.y, self.f, self.res, self.cur) = (self.trial, ft, rt, 1 - self.cur);
        self.iterations += 1;
        Some(())
    }
}

/// How much the first Newton step may raise the residual and still be taken (later steps
/// must lower it). From a warm start (the solution at the last trial pose of a forward
/// solve, residual ~1e-4) the full step often overshoots on the closure while landing in
/// Newton's quadratic basin; refusing it sent most such solves to the dogleg (5,889 of 6,918
/// fallbacks on `tho8-pulleys`). A step that does not converge still ends in the dogleg.
const FIRST_STEP_GROWTH: f64 = 1e3;

/// `max |v_i|`.
fn norm_inf(v: &Vector4<f64>) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// The Newton step `J⁻¹ F` by the adjugate: the 2 × 2 minors of rows 0–1 and 2–3 (Laplace
/// expansion), one division by the determinant. Short dependency chains (against
/// elimination's serial pivots and row swaps through memory) and under half the
/// instructions of nalgebra's cofactor inverse; `None` for a singular or non-finite `J`.
fn newton_step(jac: &Matrix4<f64>, f: &Vector4<f64>) -> Option<Vector4<f64>> {
    let m = |i: usize, j: usize| jac[(i, j)];
    let s0 = m(0, 0) * m(1, 1) - m(1, 0) * m(0, 1);
    let s1 = m(0, 0) * m(1, 2) - m(1, 0) * m(0, 2);
    let s2 = m(0, 0) * m(1, 3) - m(1, 0) * m(0, 3);
    let s3 = m(0, 1) * m(1, 2) - m(1, 1) * m(0, 2);
    let s4 = m(0, 1) * m(1, 3) - m(1, 1) * m(0, 3);
    let s5 = m(0, 2) * m(1, 3) - m(1, 2) * m(0, 3);
    let c5 = m(2, 2) * m(3, 3) - m(3, 2) * m(2, 3);
    let c4 = m(2, 1) * m(3, 3) - m(3, 1) * m(2, 3);
    let c3 = m(2, 1) * m(3, 2) - m(3, 1) * m(2, 2);
    let c2 = m(2, 0) * m(3, 3) - m(3, 0) * m(2, 3);
    let c1 = m(2, 0) * m(3, 2) - m(3, 0) * m(2, 2);
    let c0 = m(2, 0) * m(3, 1) - m(3, 0) * m(2, 1);
    let det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
    if det == 0.0 {
        return None;
    }
    // The adjugate's rows (row i of adj(J) is column i of the cofactors).
    let adj = [
        [
            m(1, 1) * c5 - m(1, 2) * c4 + m(1, 3) * c3,
            -m(0, 1) * c5 + m(0, 2) * c4 - m(0, 3) * c3,
            m(3, 1) * s5 - m(3, 2) * s4 + m(3, 3) * s3,
            -m(2, 1) * s5 + m(2, 2) * s4 - m(2, 3) * s3,
        ],
        [
            -m(1, 0) * c5 + m(1, 2) * c2 - m(1, 3) * c1,
            m(0, 0) * c5 - m(0, 2) * c2 + m(0, 3) * c1,
            -m(3, 0) * s5 + m(3, 2) * s2 - m(3, 3) * s1,
            m(2, 0) * s5 - m(2, 2) * s2 + m(2, 3) * s1,
        ],
        [
            m(1, 0) * c4 - m(1, 1) * c2 + m(1, 3) * c0,
            -m(0, 0) * c4 + m(0, 1) * c2 - m(0, 3) * c0,
            m(3, 0) * s4 - m(3, 1) * s2 + m(3, 3) * s0,
            -m(2, 0) * s4 + m(2, 1) * s2 - m(2, 3) * s0,
        ],
        [
            -m(1, 0) * c3 + m(1, 1) * c1 - m(1, 2) * c0,
            m(0, 0) * c3 - m(0, 1) * c1 + m(0, 2) * c0,
            -m(3, 0) * s3 + m(3, 1) * s1 - m(3, 2) * s0,
            m(2, 0) * s3 - m(2, 1) * s1 + m(2, 2) * s0,
        ],
    ];
    let inv_det = 1.0 / det;
    let x = adj.map(|r| (r[0] * f[0] + r[1] * f[1] + r[2] * f[2] + r[3] * f[3]) * inv_det);
    x.iter().all(|v| v.is_finite()).then(|| Vector4::from(x))
}

/// A general-axis evaluation point: the unscaled unknowns and the quantities of the
/// residual the Jacobian reuses.
#[derive(Debug, Clone, Copy)]
struct FullPoint {
    x: Vector4<f64>,
    ta: f64,
    u: Vector3<f64>,
    du: Vector3<f64>,
    fh: Vector3<f64>,
    h: f64,
    va: f64,
    v: f64,
    k: f64,
    it: Integrals,
}

impl Default for FullPoint {
    fn default() -> Self {
        let v = Vector3::zeros();
        FullPoint {
            x: Vector4::zeros(),
            ta: 0.0,
            u: v,
            du: v,
            fh: v,
            h: 0.0,
            va: 0.0,
            v: 0.0,
            k: 0.0,
            it: Integrals {
                t: 0.0,
                ta: 0.0,
                va: 0.0,
                phi: 0.0,
                p: 0.0,
                q: 0.0,
                z: 0.0,
                t_int: 0.0,
            },
        }
    }
}

/// The general-axis 4 × 4 system.
pub(super) struct General<'a>(pub(super) &'a SpanSystem);

impl DoglegSystem<4> for General<'_> {
    fn eval(&self, y: &Vector4<f64>) -> Option<(Vector4<f64>, Matrix4<f64>)> {
        self.0.full(y)
    }
}

/// The vertical-axis 3 × 3 system in `(a/T₀, b/T₀, L0s/L_s)`.
pub(super) struct Vertical<'a>(pub(super) &'a SpanSystem);

impl DoglegSystem<3> for Vertical<'_> {
    fn eval(&self, y: &Vector3<f64>) -> Option<(Vector3<f64>, Matrix3<f64>)> {
        self.0.vertical_eval(y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_step_solves_the_system() {
        // Deterministic pseudo-random matrices (diagonally weighted and not), against LU.
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for k in 0..200 {
            let mut j = Matrix4::from_fn(|_, _| next());
            if k % 2 == 0 {
                j += Matrix4::identity() * 3.0;
            }
            let f = Vector4::from_fn(|_, _| next());
            let x = newton_step(&j, &f).expect("regular");
            let r = j * x - f;
            assert!(norm_inf(&r) <= 1e-12 * (1.0 + norm_inf(&x)), "{k}: {r}");
            let lu = j.lu().solve(&f).expect("regular");
            assert!(norm_inf(&(x - lu)) <= 1e-9 * (1.0 + norm_inf(&lu)), "{k}");
        }
        assert!(newton_step(&Matrix4::zeros(), &Vector4::from_element(1.0)).is_none());
        let nan = Matrix4::from_element(f64::NAN);
        assert!(newton_step(&nan, &Vector4::from_element(1.0)).is_none());
    }

    /// The general-axis Jacobian against central differences, given tension and given length
    /// (tho8 with pulleys, tilted swivel axes).
    #[test]
    fn general_jacobian_matches_differences() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/robots/tho8-pulleys.toml"
        );
        let robot = crate::model::load_robot(path).unwrap();
        let solvers =
            crate::cable::cable_solvers(&robot, crate::cable::CableModel::ElasticCatenary);
        let up = crate::cable::CablePlane::up(robot.gravity_m_s2()).unwrap();
        let mut worst: f64 = 0.0;
        for (i, c) in robot.cables().iter().enumerate() {
            let cable = PulleyCable::of(c, &solvers[i], up).unwrap();
            let point = Vector3::new(0.8, -0.3, 1.1) + c.attachment_m;
            let sol = super::super::solve_tension(&cable, &point, 180.0, None);
            assert!(sol.status.is_converged());
            let g =
                crate::kinematics::pulley::pulley_geometry(cable.pulley, &cable.entry_m, &point)
                    .unwrap();
            let (w, cc) = cable.solver.model.effective(&cable.solver.params);
            for given in [Given::Tension(180.0), Given::Length(sol.length_m)] {
                let mut sys = SpanSystem::new(&cable, &point, &g, given, w, cc);
                if sys.vertical {
                    continue;
                }
                if let Given::Length(_) = given {
                    sys.force_scale = sol.unknowns[1].hypot(sol.unknowns[2]);
                }
                // Off the solution a little, where Newton starts.
                let mut x = sol.unknowns;
                x[1] *= 1.01;
                x[2] *= 0.99;
                x[3] *= 1.001;
                let y = sys.scale(&x);
                let (_, jac) = sys.full(&y).unwrap();
                for j in 0..4 {
                    let h = 1e-6 * (1.0 + y[j].abs());
                    let (mut yp, mut ym) = (y, y);
                    yp[j] += h;
                    ym[j] -= h;
                    let fd = (sys.full(&yp).unwrap().0 - sys.full(&ym).unwrap().0) / (2.0 * h);
                    for r in 0..4 {
                        let err = (fd[r] - jac[(r, j)]).abs() / (1.0 + fd[r].abs());
                        if err > 1e-5 {
                            println!("cable {i} {given:?} d f{r}/d y{j}: analytic {:.6e} differences {:.6e}", jac[(r, j)], fd[r]);
                        }
                        worst = worst.max(err);
                    }
                }
            }
        }
        assert!(worst < 1e-5, "{worst}");
    }
}
