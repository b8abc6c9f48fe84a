//! Bounded-variable dual simplex (the thesis's DSA, SPEC §3.2) for
//!
//! ```text
//!     min cᵀτ   subject to   A τ = b,   l ≤ τ ≤ u          (A: n × m, b = −w)
//! ```
//!
//! **Dual feasibility for free.** For a basis `B` (n independent columns) the simplex
//! multipliers are `y = B⁻ᵀ c_B` and the reduced costs `d_j = c_j − yᵀ a_j`. Because every
//! variable is boxed, putting each nonbasic variable at its lower bound if `d_j ≥ 0` and at its
//! upper bound if `d_j < 0` makes *any* nonsingular basis dual feasible, so no phase 1 is
//! needed and a previous basis is always a valid warm start.
//!
//! **Iteration.** With the nonbasic values fixed, `x_B = B⁻¹ (b − A_N x_N)`.
//! 1. Leaving row `r`: the basic variable with the largest bound violation (Bland mode: the
//!    violator of smallest index). None ⇒ optimal.
//! 2. Pivot row `α_j = (e_rᵀ B⁻¹) a_j`. With `s = +1` if `x_r < l_r` (it leaves at its lower
//!    bound) and `s = −1` if `x_r > u_r`, a nonbasic `j` can enter if it sits at its lower
//!    bound with `s α_j < 0` or at its upper bound with `s α_j > 0`; the dual step to its
//!    reduced cost reaching zero is `t_j = |d_j| / |α_j|`. Entering `q` = Harris two-pass ratio
//!    test (smallest `t_j` with a tolerance, then the largest `|α_j|` among the ties); in Bland
//!    mode the smallest index among the minimum ratios.
//! 3. No candidate ⇒ row `r` reads `x_r = β_r − Σ α_j x_j` and no admissible move of the
//!    nonbasic variables brings `x_r` back within its bounds: the dual is unbounded and the
//!    primal infeasible.
//! 4. `B⁻¹` is updated by the rank-1 pivot on `ᾱ_q = B⁻¹ a_q` (pivots `|α_q| ≤ 1e-9` are
//!    refused) and recomputed from `B` every [`DualSimplex::REFACTOR_EVERY`] pivots.
//!
//! **Start.** Warm: the stored basis, with `B⁻¹` recomputed for the new `A` (Gauss–Jordan,
//! partial pivoting); if that `B` is singular, a cold start. Cold: a crash basis by
//! Gauss–Jordan elimination of `A` with column pivoting (row `k` takes the unused column with
//! the largest remaining entry), which yields `B⁻¹` as a by-product and proves
//! `rank A < n` (status `Singular`) when a row runs out of pivots.
//!
//! **Anti-cycling.** After `2(m+n)` consecutive degenerate pivots (dual step ≈ 0) the solver
//! switches to Bland's rule for the rest of the solve, which cannot cycle.
//!
//! **Accuracy.** At the optimum `x_B` gets iterative refinement against the exact residual,
//! `x_B += B⁻¹ (b − A x)` (one step, two if `B⁻¹` carries rank-1 updates), so
//! `‖Aτ − b‖ ≈ 1e-15·‖b‖`.

// Dense kernels over several parallel arrays read more clearly with index loops.
#![allow(clippy::needless_range_loop)]

use super::linalg::{crash_basis, dot6, invert, load_columns, max_abs, Mat, Vect, NMAX};
use super::{SolverOutcome, TensionStatus};

/// Where a variable of the simplex (or of the active-set QP) sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarState {
    /// Basic (simplex) or free (QP working set).
    Basic,
    /// Nonbasic / active at its lower bound.
    Lower,
    /// Nonbasic / active at its upper bound.
    Upper,
}

/// The free (`Basic`) variable of `x` farthest outside its bounds by more than `tol`, and
/// the bound it violates (the first such variable on ties); `None` if all are within.
pub(crate) fn worst_free_violation(
    x: &[f64],
    state: &[VarState],
    lo: &[f64],
    hi: &[f64],
    tol: f64,
) -> Option<(usize, VarState)> {
    let mut worst = None;
    let mut worst_viol = tol;
    for (j, (&t, &s)) in x.iter().zip(state).enumerate() {
        if s != VarState::Basic {
            continue;
        }
        let (viol, side) = if t < lo[j] {
            (lo[j] - t, VarState::Lower)
        } else {
            (t - hi[j], VarState::Upper)
        };
        if viol > worst_viol {
            worst_viol = viol;
            worst = Some((j, side));
        }
    }
    worst
}

/// A bounded-variable dual simplex with a dense explicit basis inverse, sized for `n` rows
/// and `m` columns. Keeps the last basis as a warm start for the next solve.
#[derive(Debug, Clone)]
pub struct DualSimplex {
    n: usize,
    m: usize,
    basis: Vec<usize>,
    state: Vec<VarState>,
    cols: Vec<Vect>,
    bv: Vect,
    binv: Mat,
    bmat: Mat,
    x: Vec<f64>,
    d: Vec<f64>,
    y: Vect,
    alpha: Vec<f64>,
    col: Vect,
    work: Vec<Vect>,
    col_used: Vec<bool>,
    warm: bool,
    always_bland: bool,
    max_iterations: usize,
}

/// Relative pivot size below which a basis counts as singular.
const SINGULAR_TOL: f64 = 1e-11;
/// Smallest `|α_j|` accepted as a pivot (the columns of `A` are O(1)).
const PIVOT_TOL: f64 = 1e-9;
/// Dual feasibility tolerance on reduced costs (relative to `max |c_j|`).
const DUAL_TOL: f64 = 1e-11;
/// Primal feasibility tolerance (relative to `1 + max(|l|, |u|, |b|)`).
const PRIMAL_TOL: f64 = 1e-10;

impl DualSimplex {
    /// Pivots between two refactorisations of `B⁻¹`.
    pub const REFACTOR_EVERY: usize = 16;

    /// A solver for `n × m` problems, `n ≤ 6` (larger `n` is clamped to 6; the
    /// [`crate::tension::TensionSolver`] rejects such problems as invalid input); all scratch
    /// is allocated here. The iteration cap defaults to `50 + 10 (m + n)`, far above the
    /// handful of pivots a 6 × 8 robot takes.
    pub fn new(n: usize, m: usize) -> DualSimplex {
        let n = n.min(NMAX);
        DualSimplex {
            n,
            m,
            basis: vec![0; n],
            state: vec![VarState::Lower; m],
            cols: vec![[0.0; NMAX]; m],
            bv: [0.0; NMAX],
            binv: [[0.0; NMAX]; NMAX],
            bmat: [[0.0; NMAX]; NMAX],
            x: vec![0.0; m],
            d: vec![0.0; m],
            y: [0.0; NMAX],
            alpha: vec![0.0; m],
            col: [0.0; NMAX],
            work: vec![[0.0; NMAX]; m],
            col_used: vec![false; m],
            warm: false,
            always_bland: false,
            max_iterations: 50 + 10 * (m + n),
        }
    }

    /// Uses Bland's rule from the first pivot instead of only after a run of degenerate
    /// pivots (default `false`; slower, same optimum; lets the tests exercise it).
    pub fn set_always_bland(&mut self, on: bool) {
        self.always_bland = on;
    }

    /// Rows `n` and columns `m` this solver is sized for.
    pub fn dims(&self) -> (usize, usize) {
        (self.n, self.m)
    }

    /// Sets the pivot cap (at least 1).
    pub fn set_max_iterations(&mut self, max_iterations: usize) {
        self.max_iterations = max_iterations.max(1);
    }

    /// Forgets the stored basis: the next solve starts from a fresh crash basis.
    pub fn reset_warm_start(&mut self) {
        self.warm = false;
    }

    /// Whether the next solve will try the stored basis first.
    pub fn has_warm_start(&self) -> bool {
        self.warm
    }

    /// The last iterate `τ` (length `m`): the optimum after a feasible solve, the last basic
    /// solution (equilibrium holds, bounds do not) after an infeasible one.
    pub fn solution(&self) -> &[f64] {
        &self.x
    }

    /// The state of each variable at the end of the last solve.
    pub fn states(&self) -> &[VarState] {
        &self.state
    }

    /// Solves `min cᵀτ, Aτ = b, l ≤ τ ≤ u`. `a` is the column-major `n × m` matrix, `b` has
    /// length `n`, `c`, `lo`, `hi` length `m`; the caller checks dimensions, finiteness and
    /// `l ≤ u`. Status: `Feasible` (optimal), `Infeasible`, `Singular` (`rank A < n`) or
    /// `MaxIterations`. The iterate is in [`DualSimplex::solution`].
    pub fn solve(
        &mut self,
        a: &[f64],
        b: &[f64],
        c: &[f64],
        lo: &[f64],
        hi: &[f64],
    ) -> SolverOutcome {
        let (n, m) = (self.n, self.m);
        debug_assert!(a.len() == n * m && b.len() == n && c.len() == m);
        load_columns(a, n, &mut self.cols);
        self.bv = [0.0; NMAX];
        self.bv[..n].copy_from_slice(b);
        let scale = 1.0 + max_abs(&[lo, hi, b]);
        let tol_p = PRIMAL_TOL * scale;
        let tol_d = DUAL_TOL * max_abs(&[c]).max(1.0);

        // Starting basis: the stored one if still nonsingular for this A, else a crash basis.
        let mut started = self.warm && self.refactor();
        if !started {
            started = crash_basis(
                &self.cols,
                n,
                &mut self.work,
                &mut self.col_used,
                &mut self.basis,
                &mut self.binv,
                SINGULAR_TOL,
            );
            if started {
                self.state.fill(VarState::Lower);
                for &j in &self.basis {
                    self.state[j] = VarState::Basic;
                }
            }
        } else {
            // Warm: the stored states of the nonbasic variables are kept where |d_j| ≈ 0.
            for &j in &self.basis {
                self.state[j] = VarState::Basic;
            }
        }
        if !started {
            self.warm = false;
            self.x.copy_from_slice(lo);
            return SolverOutcome {
                status: TensionStatus::Singular,
                iterations: 0,
            };
        }
        self.reduced_costs(c);
        for j in 0..m {
            match self.state[j] {
                VarState::Basic => {}
                _ if self.d[j] > tol_d => self.state[j] = VarState::Lower,
                _ if self.d[j] < -tol_d => self.state[j] = VarState::Upper,
                _ => {}
            }
        }

        let mut iterations = 0;
        let mut since_refactor = 0;
        let mut degenerate_streak = 0;
        let mut bland = self.always_bland;
        loop {
            self.primal_values(lo, hi);
            let Some((r, below)) = self.leaving_row(lo, hi, tol_p, bland) else {
                // Optimal for this B⁻¹: refine x_B against the exact residual (twice if B⁻¹
                // carries rank-1 updates), then confirm.
                self.refine_basic();
                if since_refactor > 0 {
                    self.refine_basic();
                }
                if self.leaving_row(lo, hi, tol_p, bland).is_none() {
                    self.warm = true;
                    return SolverOutcome {
                        status: TensionStatus::Feasible,
                        iterations,
                    };
                }
                continue;
            };
            if iterations >= self.max_iterations {
                self.warm = false;
                return SolverOutcome {
                    status: TensionStatus::MaxIterations,
                    iterations,
                };
            }
            let s = if below { 1.0 } else { -1.0 };
            let Some((q, step)) = self.entering(r, s, tol_d, bland) else {
                self.warm = true;
                return SolverOutcome {
                    status: TensionStatus::Infeasible,
                    iterations,
                };
            };
            // ᾱ_q = B⁻¹ a_q and the rank-1 update of B⁻¹.
            let aq = self.cols[q];
            for i in 0..NMAX {
                self.col[i] = dot6(&self.binv[i], &aq);
            }
            let pivot = self.col[r];
            let leaving = self.basis[r];
            let mut row_r = self.binv[r];
            for v in row_r.iter_mut() {
                *v /= pivot;
            }
            self.binv[r] = row_r;
            for i in 0..n {
                if i != r && self.col[i] != 0.0 {
                    let f = self.col[i];
                    for (v, rv) in self.binv[i].iter_mut().zip(&row_r) {
                        *v -= f * rv;
                    }
                }
            }
            self.basis[r] = q;
            self.state[q] = VarState::Basic;
            self.state[leaving] = if below {
                VarState::Lower
            } else {
                VarState::Upper
            };
            iterations += 1;
            since_refactor += 1;
            if since_refactor >= Self::REFACTOR_EVERY {
                since_refactor = 0;
                if !self.refactor() {
                    break;
                }
            }
            if step <= tol_d {
                degenerate_streak += 1;
                if degenerate_streak > 2 * (m + n) {
                    bland = true;
                }
            } else {
                degenerate_streak = 0;
            }
            self.reduced_costs(c);
            // Round-off may leave a reduced cost of the wrong sign: flip that variable's bound
            // (legal for boxed variables, keeps the basis dual feasible).
            for j in 0..m {
                match self.state[j] {
                    VarState::Lower if self.d[j] < -tol_d => self.state[j] = VarState::Upper,
                    VarState::Upper if self.d[j] > tol_d => self.state[j] = VarState::Lower,
                    _ => {}
                }
            }
        }
        // A basis turned numerically singular mid-solve (does not happen on robot data).
        self.warm = false;
        SolverOutcome {
            status: TensionStatus::Singular,
            iterations,
        }
    }

    /// `B⁻¹` from scratch for the current basis; `false` if `B` is numerically singular.
    fn refactor(&mut self) -> bool {
        if self.basis.iter().any(|&j| j >= self.m) {
            return false;
        }
        self.bmat = [[0.0; NMAX]; NMAX];
        for (k, &j) in self.basis.iter().enumerate() {
            let cj = &self.cols[j];
            for i in 0..NMAX {
                self.bmat[i][k] = cj[i];
            }
        }
        invert(&self.bmat, self.n, &mut self.binv, SINGULAR_TOL)
    }

    /// `y = B⁻ᵀ c_B`, `d_j = c_j − yᵀ a_j` (zero for basic variables).
    fn reduced_costs(&mut self, c: &[f64]) {
        self.y = [0.0; NMAX];
        for (k, &j) in self.basis.iter().enumerate() {
            let cb = c[j];
            for (yi, bki) in self.y.iter_mut().zip(&self.binv[k]) {
                *yi += bki * cb;
            }
        }
        for (j, (d, col)) in self.d.iter_mut().zip(&self.cols).enumerate() {
            *d = if self.state[j] == VarState::Basic {
                0.0
            } else {
                c[j] - dot6(&self.y, col)
            };
        }
    }

    /// Nonbasic variables at their bounds, `x_B = B⁻¹ (b − A_N x_N)`.
    fn primal_values(&mut self, lo: &[f64], hi: &[f64]) {
        let mut rhs = self.bv;
        for (j, col) in self.cols.iter().enumerate() {
            let v = match self.state[j] {
                VarState::Basic => continue,
                VarState::Lower => lo[j],
                VarState::Upper => hi[j],
            };
            self.x[j] = v;
            for i in 0..NMAX {
                rhs[i] -= col[i] * v;
            }
        }
        for (k, &j) in self.basis.iter().enumerate() {
            self.x[j] = dot6(&self.binv[k], &rhs);
        }
    }

    /// One step of iterative refinement of `x_B`: `x_B += B⁻¹ (b − A x)`.
    fn refine_basic(&mut self) {
        let mut res = self.bv;
        for (col, &v) in self.cols.iter().zip(&self.x) {
            for i in 0..NMAX {
                res[i] -= col[i] * v;
            }
        }
        for (k, &j) in self.basis.iter().enumerate() {
            self.x[j] += dot6(&self.binv[k], &res);
        }
    }

    /// The leaving row and whether its variable is below its lower bound.
    fn leaving_row(
        &self,
        lo: &[f64],
        hi: &[f64],
        tol_p: f64,
        bland: bool,
    ) -> Option<(usize, bool)> {
        let mut best: Option<(usize, bool)> = None;
        let mut best_key = 0.0;
        for (r, &j) in self.basis.iter().enumerate() {
            let x = self.x[j];
            let (viol, below) = if x < lo[j] - tol_p {
                (lo[j] - x, true)
            } else if x > hi[j] + tol_p {
                (x - hi[j], false)
            } else {
                continue;
            };
            let better = match best {
                None => true,
                Some((rb, _)) if bland => j < self.basis[rb],
                Some(_) => viol > best_key,
            };
            if better {
                best = Some((r, below));
                best_key = viol;
            }
        }
        best
    }

    /// Bounded dual ratio test on row `r`; returns the entering column and the dual step.
    fn entering(&mut self, r: usize, s: f64, tol_d: f64, bland: bool) -> Option<(usize, f64)> {
        let rho = self.binv[r];
        // Pass 1: the largest step that keeps every reduced cost within tol_d of feasible.
        let mut t_max = f64::INFINITY;
        let mut t_min = f64::INFINITY;
        for j in 0..self.m {
            let slack = match self.state[j] {
                VarState::Basic => {
                    self.alpha[j] = 0.0;
                    continue;
                }
                VarState::Lower => self.d[j],
                VarState::Upper => -self.d[j],
            };
            let alpha = dot6(&rho, &self.cols[j]);
            self.alpha[j] = alpha;
            let sa = s * alpha;
            let admissible = match self.state[j] {
                VarState::Lower => sa < -PIVOT_TOL,
                _ => sa > PIVOT_TOL,
            };
            if !admissible {
                self.alpha[j] = 0.0;
                continue;
            }
            let slack = slack.max(0.0);
            t_max = t_max.min((slack + tol_d) / alpha.abs());
            t_min = t_min.min(slack / alpha.abs());
        }
        if !t_max.is_finite() {
            return None;
        }
        // Pass 2: among the ratios within the bound, the largest pivot (Bland: smallest index).
        let mut best: Option<(usize, f64)> = None;
        let mut best_abs = 0.0;
        for j in 0..self.m {
            let alpha = self.alpha[j];
            if alpha == 0.0 {
                continue;
            }
            let slack = match self.state[j] {
                VarState::Lower => self.d[j],
                _ => -self.d[j],
            }
            .max(0.0);
            let t = slack / alpha.abs();
            if bland {
                if t <= t_min + tol_d && best.is_none() {
                    best = Some((j, t));
                }
            } else if t <= t_max && alpha.abs() > best_abs {
                best_abs = alpha.abs();
                best = Some((j, t));
            }
        }
        best
    }
}
