//! The coupled sag IK's Newton method on a fixed active set (see [`super::CoupledSolver`]).
//!
//! Unknowns: every cable's state `s_k = (H_k, V_k, L0_k)` and, for the norm-minimising
//! methods, the multipliers `λ` of the equilibrium. Equations, for an active set that fixes
//! each cable as free, at its lower or at its upper bound:
//!
//! ```text
//! e_k(s_k) = (x_m, z_m)_k                          end point of cable k (2 per cable)
//! E = Σ_k G_k (H_k, V_k) + w = 0                   equilibrium (n), linear in (H, V)
//! τ_k − r_k − c_k(s_k)ᵀ λ = 0                      free cable, qpa/cf/icf (KKT of the frozen QP)
//! φ_k(s_k) = bound_k                               cable at a bound
//! ```
//!
//! with `G_k` the n × 2 map from `(H, V)` to the wrench on the platform (`f = −(H x̂ + V ẑ)`
//! and its moment about `O_p`), `τ_k = |(H_k, V_k)|`, `c_k = G_k (H_k, V_k)/τ_k` the column
//! of `A_cat` and `φ_k` the platform-end tension at a lower bound, the larger of the two end
//! tensions at an upper bound. For dsa the free (basic) cables carry no equation: the `n`
//! equilibrium rows fix their tensions, the LP's dual conditions only decide whether the
//! basis is optimal.
//!
//! **Elimination.** Per cable, the end-point rows and `δτ_k = (H δH + V δV)/τ` form the
//! 3 × 3 matrix of the given-tension problem, so `δs_k = a_k + b_k δτ_k` (`a_k` corrects the
//! end point at fixed tension, `b_k = ∂s_k/∂τ_k`, [`crate::cable::CableSensitivity`]'s
//! `d_state_d_tension`). A bound fixes `δτ_k`; a free qpa cable gives
//! `δτ_k = (ρ_k + c_kᵀ δλ)/D_k` with `D_k = 1 − gᵀP b/τ`, `ρ_k = −(τ_k − r_k − c_kᵀλ) +
//! gᵀP a/τ` (`g = G_kᵀλ`, `P = I − uuᵀ` the turn of `u = (H, V)/τ`). The equilibrium rows
//! then leave one `n × n` system: `Σ_free g̃_k c_kᵀ/D_k · δλ = −E − Σ G_k a_k − …` with
//! `g̃_k = G_k b_k` the pull's change per newton of tension (qpa), or
//! `[g̃_k]_basic δτ_B = −E − …` (dsa). So a Newton step costs one evaluation of each cable
//! and one small dense solve, and converges quadratically.

// Dense kernels over several parallel arrays read more clearly with index loops.
#![allow(clippy::needless_range_loop)]

use nalgebra::Vector3;

use crate::cable::elastic_catenary::{
    end_point_from, end_point_jacobian_from, integrals, integrals_without_tension,
    tension_integral, Integrals,
};
use crate::cable::{all_finite, all_finite_slice, max_into, CablePlane, CableSolver, CableState};
use crate::tension::VarState;

/// Largest number of rows (degrees of freedom).
pub(super) const NMAX: usize = 6;
/// A vector of at most [`NMAX`] entries, zero past `n`.
pub(super) type Vect = [f64; NMAX];

#[inline]
fn dot(x: &Vect, y: &Vect) -> f64 {
    let mut s = 0.0;
    for i in 0..NMAX {
        s += x[i] * y[i];
    }
    s
}

/// Which redundancy resolution the free cables follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    /// dsa: `n` basic cables, no equation of their own.
    Vertex,
    /// qpa, cf, icf: free cables `τ = r + c_kᵀλ`.
    MinNorm,
}

/// One cable's unknowns and their linearisation at the last evaluation.
#[derive(Debug, Clone, Copy)]
pub(super) struct Lane {
    /// The unknowns `(H, V, L0)`.
    pub state: CableState,
    /// Platform end in the cable plane, m.
    pub end: (f64, f64),
    chord: f64,
    w: f64,
    c: f64,
    /// `∂(wrench)/∂H` and `∂(wrench)/∂V`, pattern rows.
    gh: Vect,
    gv: Vect,
    /// Integrals at `state` but for `∫T ds` ([`Lane::report_integrals`] adds it).
    it: Integrals,
    /// Platform-end and anchor-end tensions, N.
    pub tau: f64,
    pub tau_a: f64,
    /// `u = (H, V)/τ`, the pull's direction in the cable plane, and `1/τ`.
    u: (f64, f64),
    inv_tau: f64,
    /// A free min-norm cable's `(gh·λ, gv·λ, c_kᵀλ)` at the multipliers of the last
    /// [`System::residuals`] ([`Lane::dual`]), for the step.
    g: (f64, f64, f64),
    /// `max(|Δx|, |Δz|)/L_s` of the end point.
    pub end_residual: f64,
    /// The end point's miss `(Δx, Δz)`, m.
    r: (f64, f64),
    a: Vector3<f64>,
    b: Vector3<f64>,
    /// The state's step in a line search ([`Lane::set_step`]).
    step: Vector3<f64>,
    /// Column of `A_cat`: the pull's unit wrench.
    pub col: Vect,
    /// `G b`: the pull's change per newton of tension.
    pub gt: Vect,
    /// `G a`: the pull's change from the end-point correction.
    pub ga: Vect,
}

impl Default for Lane {
    fn default() -> Lane {
        Lane {
            state: CableState {
                h_n: 0.0,
                v_n: 0.0,
                length_m: 0.0,
            },
            end: (0.0, 0.0),
            chord: 0.0,
            w: 0.0,
            c: 0.0,
            gh: [0.0; NMAX],
            gv: [0.0; NMAX],
            it: integrals(1.0, 0.0, 1.0, 0.0),
            tau: 0.0,
            tau_a: 0.0,
            u: (0.0, 0.0),
            inv_tau: 0.0,
            g: (0.0, 0.0, 0.0),
            end_residual: f64::NAN,
            r: (0.0, 0.0),
            a: Vector3::zeros(),
            b: Vector3::zeros(),
            step: Vector3::zeros(),
            col: [0.0; NMAX],
            gt: [0.0; NMAX],
            ga: [0.0; NMAX],
        }
    }
}

impl Lane {
    /// Sets the pose-dependent data: the cable plane, `R b` and the solver's weight and
    /// compliance. `rows`: the motion pattern's rows of the wrench, `None` for all six.
    #[inline(always)]
    pub fn set_geometry(
        &mut self,
        plane: &CablePlane,
        rb: &Vector3<f64>,
        rows: Option<&[usize]>,
        solver: &CableSolver,
    ) {
        self.end = (plane.x_m, plane.z_m);
        // Nothing of a previous pose survives: unevaluated until `evaluate`.
        self.tau = f64::NAN;
        self.tau_a = f64::NAN;
        self.end_residual = f64::NAN;
        self.chord = (plane.x_m * plane.x_m + plane.z_m * plane.z_m).sqrt();
        (self.w, self.c) = solver.model.effective(&solver.params);
        let (fx, fz) = (-plane.x_hat, -plane.z_hat);
        let (mx, mz) = (rb.cross(&fx), rb.cross(&fz));
        let full_h = [fx.x, fx.y, fx.z, mx.x, mx.y, mx.z];
        let full_v = [fz.x, fz.y, fz.z, mz.x, mz.y, mz.z];
        let Some(rows) = rows else {
            (self.gh, self.gv) = (full_h, full_v);
            return;
        };
        self.gh = [0.0; NMAX];
        self.gv = [0.0; NMAX];
        for (r, &k) in rows.iter().enumerate() {
            self.gh[r] = full_h[k];
            self.gv[r] = full_v[k];
        }
    }

    /// Evaluates the cable at `state` and linearises it there ([`Lane::evaluate_point`],
    /// then [`Lane::linearise`]).
    #[inline(always)]
    pub fn evaluate(&mut self) -> bool {
        self.evaluate_point() && self.linearise()
    }

    /// Evaluates the cable at `state` — its integrals, tensions, end-point residual and
    /// column of `A_cat`, what the residuals and the report read — without the
    /// linearisation a Newton step needs; `false` if the state is not a usable catenary
    /// (non-finite, non-positive tension or length).
    #[inline(always)]
    pub fn evaluate_point(&mut self) -> bool {
        let CableState {
            h_n: h,
            v_n: v,
            length_m: l,
        } = self.state;
        if !(l > 0.0 && all_finite([h, v, l])) {
            return false;
        }
        self.it = integrals_without_tension(h, v, l, self.w);
        let e = end_point_from(&self.it, h, v, l, self.c);
        let tau = self.it.t;
        if !(tau > 0.0 && tau < f64::INFINITY) {
            return false;
        }
        let (rx, rz) = (e.x - self.end.0, e.y - self.end.1);
        let inv_tau = 1.0 / tau;
        let u = (h * inv_tau, v * inv_tau);
        self.r = (rx, rz);
        self.tau = tau;
        self.tau_a = self.it.ta;
        self.u = u;
        self.inv_tau = inv_tau;
        self.end_residual = rx.abs().max(rz.abs()) / self.chord;
        for i in 0..NMAX {
            self.col[i] = self.gh[i] * u.0 + self.gv[i] * u.1;
        }
        all_finite([self.end_residual, self.tau_a])
    }

    /// The linearisation at the last [`Lane::evaluate_point`]: the end-point correction `a`
    /// and `b = ∂s/∂τ`, and their pulls `G a`, `G b`; `false` if the given-tension matrix is
    /// singular or the result not finite.
    #[inline(always)]
    pub fn linearise(&mut self) -> bool {
        let CableState {
            h_n: h,
            v_n: v,
            length_m: l,
        } = self.state;
        let j = end_point_jacobian_from(&self.it, h, v, l, self.c).1;
        let ((rx, rz), u) = (self.r, self.u);
        // The given-tension matrix M = [E_(H,V,L0) ; (uᵀ, 0)] by its adjugate (M₃₃ = 0):
        // a = −M⁻¹ (rx, rz, 0), b = M⁻¹ (0, 0, 1). The (H, V) part of `a` keeps the
        // tension: it is normal to u.
        let (j00, j01, j02) = (j[(0, 0)], j[(0, 1)], j[(0, 2)]);
        let (j10, j11, j12) = (j[(1, 0)], j[(1, 1)], j[(1, 2)]);
        let det = u.0 * (j01 * j12 - j11 * j02) + u.1 * (j02 * j10 - j00 * j12);
        if det == 0.0 {
            return false;
        }
        let inv_det = 1.0 / det;
        let k = (j12 * rx - j02 * rz) * inv_det;
        self.a = Vector3::new(
            u.1 * k,
            -u.0 * k,
            -((j10 * u.1 - j11 * u.0) * rx + (j01 * u.0 - j00 * u.1) * rz) * inv_det,
        );
        self.b = Vector3::new(
            (j01 * j12 - j11 * j02) * inv_det,
            (j02 * j10 - j00 * j12) * inv_det,
            (j00 * j11 - j10 * j01) * inv_det,
        );
        for i in 0..NMAX {
            self.gt[i] = self.gh[i] * self.b.x + self.gv[i] * self.b.y;
            self.ga[i] = self.gh[i] * self.a.x + self.gv[i] * self.a.y;
        }
        all_finite([self.a.x, self.a.y, self.a.z, self.b.x, self.b.y, self.b.z])
    }

    /// The integrals at the last evaluation with `∫T ds` (the strained arc of the report).
    pub fn report_integrals(&self) -> Integrals {
        let CableState {
            h_n: h,
            v_n: v,
            length_m: l,
        } = self.state;
        let mut it = self.it;
        it.t_int = tension_integral(&it, h, v, l, self.w);
        it
    }

    /// `w L0/τ` at the last evaluation: the cable's weight over its tension, how strongly a
    /// change of tension reshapes it.
    pub fn sag_ratio(&self) -> f64 {
        self.w * self.state.length_m / self.tau
    }

    /// Whether the cable model is massless (its pull does not turn with the tension).
    pub fn is_massless(&self) -> bool {
        self.w == 0.0
    }

    /// The larger end tension (what an upper bound limits), N.
    pub fn upper_end(&self) -> f64 {
        self.tau.max(self.tau_a)
    }

    /// `δτ` that brings the bounded end tension to `bound` to first order: the platform
    /// end at a lower bound, the larger end at an upper bound.
    fn bound_step(&self, side: VarState, bound: f64) -> f64 {
        if side == VarState::Upper && self.tau_a > self.tau {
            let (h, va, ta) = (self.state.h_n, self.it.va, self.tau_a);
            let grad = Vector3::new(h / ta, va / ta, -self.w * va / ta);
            (bound - ta - grad.dot(&self.a)) / grad.dot(&self.b)
        } else {
            bound - self.tau
        }
    }

    /// The bounded end tension minus its bound (see [`Lane::bound_step`]).
    fn bound_residual(&self, side: VarState, bound: f64) -> f64 {
        if side == VarState::Upper {
            self.upper_end() - bound
        } else {
            self.tau - bound
        }
    }

    /// `g = G_kᵀλ` as `(gh·λ, gv·λ)` and `u·g = c_kᵀλ`.
    fn dual(&self, lambda: &Vect) -> (f64, f64, f64) {
        let (gh, gv) = (dot(&self.gh, lambda), dot(&self.gv, lambda));
        (gh, gv, self.u.0 * gh + self.u.1 * gv)
    }

    /// `gᵀ P x / τ` for the (H, V) part of `x`: how the column's turn changes `c_kᵀλ`.
    fn turn(&self, g: (f64, f64), x: &Vector3<f64>) -> f64 {
        let u = self.u;
        let ux = u.0 * x.x + u.1 * x.y;
        (g.0 * (x.x - u.0 * ux) + g.1 * (x.y - u.1 * ux)) * self.inv_tau
    }

    /// `∂c_k/∂τ_k` at a fixed end point: how the column of `A_cat` turns with the tension
    /// (`G P b/τ`; exact where the end point is solved, as after TRDA).
    pub fn column_turn(&self) -> Vect {
        let u = self.u;
        let ub = u.0 * self.b.x + u.1 * self.b.y;
        let (ph, pv) = (
            (self.b.x - u.0 * ub) / self.tau,
            (self.b.y - u.1 * ub) / self.tau,
        );
        let mut out = [0.0; NMAX];
        for i in 0..NMAX {
            out[i] = self.gh[i] * ph + self.gv[i] * pv;
        }
        out
    }

    /// Sets the step [`Lane::advance`] moves along: `a + b δτ` at the last linearisation for
    /// a tension change `δτ`.
    pub fn set_step(&mut self, delta_tau: f64) {
        self.step = self.a + self.b * delta_tau;
    }

    /// Moves the state to `from + α` times the step of [`Lane::set_step`].
    pub fn advance(&mut self, from: &CableState, alpha: f64) {
        let d = self.step * alpha;
        self.state = CableState {
            h_n: from.h_n + d.x,
            v_n: from.v_n + d.y,
            length_m: from.length_m + d.z,
        };
    }
}

/// Residuals of the active-set system at the lanes' last evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Residuals {
    /// `‖E‖₂`, N.
    pub equilibrium_n: f64,
    /// Largest scaled end-point residual.
    pub end_point: f64,
    /// Largest |bound or free-cable condition|, N.
    pub condition_n: f64,
    /// The equilibrium `E` itself (for the step).
    pub e: Vect,
}

impl Residuals {
    /// One number for the line search: the N parts relative to `force_scale_n`.
    pub fn merit(&self, force_scale_n: f64) -> f64 {
        (self.equilibrium_n.max(self.condition_n) / force_scale_n).max(self.end_point)
    }
}

/// The data a step needs besides the lanes.
pub(super) struct System<'a> {
    pub kind: Kind,
    pub states: &'a [VarState],
    pub lo: &'a [f64],
    pub hi: &'a [f64],
    pub reference: &'a [f64],
    /// External wrench, pattern rows, zero past `n`.
    pub wrench: &'a Vect,
    pub n: usize,
}

impl System<'_> {
    /// `E = w + Σ c_k τ_k` at the lanes' evaluation.
    pub fn equilibrium(&self, lanes: &[Lane]) -> Vect {
        equilibrium(lanes, self.wrench)
    }

    /// The residuals of the system at the lanes' evaluation and multipliers `lambda` (the
    /// free min-norm lanes keep their duals at `lambda` for [`System::step`]).
    pub fn residuals(&self, lanes: &mut [Lane], lambda: &Vect) -> Residuals {
        let e = self.equilibrium(lanes);
        let mut end_point = 0.0_f64;
        let mut condition = 0.0_f64;
        for (k, lane) in lanes.iter_mut().enumerate() {
            end_point = max_into(end_point, lane.end_residual);
            let r = match self.states[k] {
                VarState::Lower => lane.bound_residual(VarState::Lower, self.lo[k]),
                VarState::Upper => lane.bound_residual(VarState::Upper, self.hi[k]),
                VarState::Basic => match self.kind {
                    Kind::Vertex => 0.0,
                    Kind::MinNorm => {
                        lane.g = lane.dual(lambda);
                        lane.tau - self.reference[k] - lane.g.2
                    }
                },
            };
            condition = max_into(condition, r.abs());
        }
        Residuals {
            equilibrium_n: dot(&e, &e).sqrt(),
            end_point,
            condition_n: condition,
            e,
        }
    }

    /// The Newton step at the lanes' evaluation and the multipliers of their last
    /// [`System::residuals`] (`e` their equilibrium, [`Residuals::e`]): `delta_tau` per cable
    /// and `delta_lambda`; `false` if the reduced system is singular or the step not finite.
    pub fn step(
        &self,
        lanes: &[Lane],
        e: &Vect,
        delta_tau: &mut [f64],
        delta_lambda: &mut Vect,
        pivots: &mut [f64],
    ) -> bool {
        let n = self.n;
        let mut rhs = [0.0; NMAX];
        for i in 0..NMAX {
            rhs[i] = -e[i];
        }
        let mut mat = [[0.0; NMAX]; NMAX];
        let mut basic = 0;
        let mut basic_cable = [0usize; NMAX];
        for (k, lane) in lanes.iter().enumerate() {
            for i in 0..NMAX {
                rhs[i] -= lane.ga[i];
            }
            let fixed = match self.states[k] {
                VarState::Lower => Some(lane.bound_step(VarState::Lower, self.lo[k])),
                VarState::Upper => Some(lane.bound_step(VarState::Upper, self.hi[k])),
                VarState::Basic => None,
            };
            if let Some(d) = fixed {
                delta_tau[k] = d;
                for i in 0..NMAX {
                    rhs[i] -= lane.gt[i] * d;
                }
                continue;
            }
            match self.kind {
                Kind::Vertex => {
                    if basic == n {
                        return false;
                    }
                    for i in 0..NMAX {
                        mat[i][basic] = lane.gt[i];
                    }
                    basic_cable[basic] = k;
                    basic += 1;
                }
                Kind::MinNorm => {
                    let (gh, gv, cl) = lane.g;
                    let d = 1.0 - lane.turn((gh, gv), &lane.b);
                    let rho = -(lane.tau - self.reference[k] - cl) + lane.turn((gh, gv), &lane.a);
                    pivots[k] = d;
                    delta_tau[k] = rho;
                    let inv_d = 1.0 / d;
                    for i in 0..NMAX {
                        let gi = lane.gt[i] * inv_d;
                        rhs[i] -= gi * rho;
                        for j in 0..NMAX {
                            mat[i][j] += gi * lane.col[j];
                        }
                    }
                }
            }
        }
        match self.kind {
            Kind::Vertex => {
                if basic != n || !solve_dense(&mut mat, &mut rhs, n) {
                    return false;
                }
                *delta_lambda = [0.0; NMAX];
                for (&k, &d) in basic_cable[..n].iter().zip(&rhs) {
                    delta_tau[k] = d;
                }
            }
            Kind::MinNorm => {
                if !solve_dense(&mut mat, &mut rhs, n) {
                    return false;
                }
                *delta_lambda = rhs;
                for (k, lane) in lanes.iter().enumerate() {
                    if self.states[k] == VarState::Basic {
                        delta_tau[k] = (delta_tau[k] + dot(&lane.col, delta_lambda)) / pivots[k];
                    }
                }
            }
        }
        all_finite_slice(delta_tau) && all_finite(*delta_lambda)
    }
}

/// `E = w + Σ c_k τ_k = w + Σ G_k (H_k, V_k)` at the lanes' evaluation.
pub(super) fn equilibrium(lanes: &[Lane], wrench: &Vect) -> Vect {
    let mut e = *wrench;
    for lane in lanes {
        for i in 0..NMAX {
            e[i] += lane.col[i] * lane.tau;
        }
    }
    e
}

/// Solves the leading `n × n` block `a x = b` in place (`b` becomes `x`) by Gaussian
/// elimination with partial pivoting; `false` if a pivot is below `1e-13` of the largest
/// entry (or NaN). The block is padded to `NMAX × NMAX` with the identity (entries past `n`
/// of `b` zeroed), so that every loop has a constant trip count.
pub(super) fn solve_dense(a: &mut [[f64; NMAX]; NMAX], b: &mut Vect, n: usize) -> bool {
    let n = n.min(NMAX);
    let mut scale = 0.0_f64;
    for row in &a[..n] {
        for v in &row[..n] {
            scale = max_into(scale, v.abs());
        }
    }
    if n < NMAX {
        for (i, row) in a.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                if i >= n || j >= n {
                    *v = if i == j { 1.0 } else { 0.0 };
                }
            }
        }
        b[n..].fill(0.0);
    }
    let tol = 1e-13 * scale;
    // One call per column (`NMAX` of them), so that every loop's bounds are constants; each
    // leaves its pivot's reciprocal for the back substitution.
    const _: () = assert!(NMAX == 6);
    let mut inv = [0.0; NMAX];
    let eliminated = eliminate::<0>(a, b, tol, &mut inv)
        && eliminate::<1>(a, b, tol, &mut inv)
        && eliminate::<2>(a, b, tol, &mut inv)
        && eliminate::<3>(a, b, tol, &mut inv)
        && eliminate::<4>(a, b, tol, &mut inv)
        && eliminate::<5>(a, b, tol, &mut inv);
    if !eliminated {
        return false;
    }
    for col in (0..NMAX).rev() {
        let mut s = b[col];
        for c in 0..NMAX {
            if c > col {
                s -= a[col][c] * b[c];
            }
        }
        b[col] = s * inv[col];
    }
    true
}

/// Column `COL` of [`solve_dense`]'s elimination: the pivot (the largest entry at or below
/// the diagonal; `false` if not above `tol`, or NaN) swapped up, its reciprocal left in
/// `inv[COL]`, then subtracted from the rows below it, right of column `COL` (the entries
/// left of it are no longer read).
#[inline(always)]
fn eliminate<const COL: usize>(
    a: &mut [[f64; NMAX]; NMAX],
    b: &mut Vect,
    tol: f64,
    inv: &mut Vect,
) -> bool {
    let mut p = COL;
    let mut best = a[COL][COL].abs();
    for r in COL + 1..NMAX {
        if a[r][COL].abs() > best {
            best = a[r][COL].abs();
            p = r;
        }
    }
    // `!(x > tol)` also catches NaN.
    if best.partial_cmp(&tol) != Some(std::cmp::Ordering::Greater) {
        return false;
    }
    if p != COL {
        a.swap(COL, p);
        b.swap(COL, p);
    }
    let pivot = a[COL];
    inv[COL] = 1.0 / pivot[COL];
    let bc = b[COL];
    for r in COL + 1..NMAX {
        let f = a[r][COL] * inv[COL];
        for c in COL + 1..NMAX {
            a[r][c] -= f * pivot[c];
        }
        b[r] -= f * bc;
    }
    true
}

/// The LP duals `y` of a basis: `c_kᵀ y = 1` for the basic cables; `None` if singular.
pub(super) fn vertex_duals(lanes: &[Lane], states: &[VarState], n: usize) -> Option<Vect> {
    let mut mat = [[0.0; NMAX]; NMAX];
    let mut rhs = [0.0; NMAX];
    let mut row = 0;
    for (lane, s) in lanes.iter().zip(states) {
        if *s == VarState::Basic {
            if row == n {
                return None;
            }
            mat[row][..n].copy_from_slice(&lane.col[..n]);
            rhs[row] = 1.0;
            row += 1;
        }
    }
    (row == n && solve_dense(&mut mat, &mut rhs, n)).then_some(rhs)
}

/// Whether the converged lanes with multipliers `lambda` (min-norm) or basis duals (vertex)
/// satisfy the optimality conditions of the frozen problem at `A_cat(τ)` with the
/// tolerances the tension solvers use: free cables within their bounds (the larger end
/// below the upper one), and bound multipliers (qpa: `μ = τ − r − c_kᵀλ`) or reduced costs
/// (dsa: `d = 1 − c_kᵀy`) of the right sign.
pub(super) fn optimal(sys: &System, lanes: &[Lane], lambda: &Vect, tol_p: f64, tol_d: f64) -> bool {
    let y = match sys.kind {
        Kind::Vertex => match vertex_duals(lanes, sys.states, sys.n) {
            Some(y) => y,
            None => return false,
        },
        Kind::MinNorm => *lambda,
    };
    lanes.iter().enumerate().all(|(k, lane)| {
        let (lo, hi) = (sys.lo[k], sys.hi[k]);
        match sys.states[k] {
            VarState::Basic => lane.tau >= lo - tol_p && lane.upper_end() <= hi + tol_p,
            side => {
                let mu = match sys.kind {
                    Kind::MinNorm => lane.tau - sys.reference[k] - lane.dual(&y).2,
                    // Reduced cost of the LP min Σ τ: a cable at its lower bound must not
                    // lower the objective when raised, one at its upper bound when lowered.
                    Kind::Vertex => 1.0 - lane.dual(&y).2,
                };
                let tol = match sys.kind {
                    Kind::MinNorm => tol_p,
                    Kind::Vertex => tol_d,
                };
                if side == VarState::Lower {
                    mu >= -tol
                } else {
                    mu <= tol
                }
            }
        }
    })
}
