//! Exact QP tension distribution (the thesis's QPA, SPEC §3.2):
//!
//! ```text
//!     min ½‖τ − τ_ref‖²   subject to   A τ = b,   l ≤ τ ≤ u          (b = −w)
//! ```
//!
//! A **primal active-set method** with the identity Hessian. The working set `W` holds the
//! cables fixed at a bound (`τ_W = l_W` or `u_W`), `F` the free ones. For a working set the
//! equality-constrained subproblem (EQP) has the closed-form solution
//!
//! ```text
//!     (A_F A_Fᵀ) λ = b − A_W τ_W − A_F r_F,      τ_F = r_F + A_Fᵀ λ,
//! ```
//!
//! and the bound multipliers are `μ_j = τ_j − r_j − a_jᵀ λ` (`j ∈ W`); KKT optimality is
//! `μ_j ≥ 0` at a lower bound and `μ_j ≤ 0` at an upper bound. From a feasible `τ` the
//! method steps towards the EQP solution, stops at the first bound it meets (adding it to
//! `W`), and at an EQP minimiser drops the bound with the most wrongly signed multiplier.
//! Each step keeps `A_F` of full row rank, the objective strictly decreases, and the answer
//! is the EQP solution of the final working set: exact up to round-off (one step of
//! iterative refinement on the equality).
//!
//! **Start.** A feasible point with a consistent working set: the previous working set
//! (warm start; along a trajectory its EQP solution is almost always within the bounds and
//! one EQP solve is the whole work), else the empty one, each completed icf-style by
//! fixing the worst violator at its bound and re-solving until the EQP solution is within
//! the bounds. If that runs out of free cables, the optimal vertex of the [`DualSimplex`]
//! LP `min Σ τ` (itself warm-started) is the start, its nonbasic variables the working set;
//! the LP also certifies infeasibility and rank deficiency.

// Dense kernels over several parallel arrays read more clearly with index loops.
#![allow(clippy::needless_range_loop)]

use super::dual_simplex::{worst_free_violation, DualSimplex, VarState};
use super::linalg::{
    cholesky, cholesky_solve, dot6, feasibility_tol, load_columns, max_abs, Mat, Vect, NMAX,
    PRIMAL_TOL,
};
use super::{SolverOutcome, TensionStatus};

/// Relative Cholesky pivot below which `A_F A_Fᵀ` counts as singular (`cond(A_F) ≳ 3·10⁶`).
pub(crate) const GRAM_TOL: f64 = 1e-13;

/// Solver of the equality-constrained subproblem for a given working set (`n ≤ 6`), with
/// its own padded copy of `A` and `b` (see [`Eqp::load`]).
#[derive(Debug, Clone)]
pub(crate) struct Eqp {
    n: usize,
    /// Padded columns of `A`.
    pub(crate) cols: Vec<Vect>,
    bv: Vect,
    gram: Mat,
    /// Multipliers `λ` of `A τ = b` of the last solve.
    pub(crate) lambda: Vect,
}

impl Eqp {
    pub(crate) fn new(n: usize, m: usize) -> Eqp {
        Eqp {
            n: n.min(NMAX),
            cols: vec![[0.0; NMAX]; m],
            bv: [0.0; NMAX],
            gram: [[0.0; NMAX]; NMAX],
            lambda: [0.0; NMAX],
        }
    }

    /// Takes the problem data: `a` column-major `n × m`, `b` length `n`.
    pub(crate) fn load(&mut self, a: &[f64], b: &[f64]) {
        load_columns(a, self.n, &mut self.cols);
        self.bv = [0.0; NMAX];
        self.bv[..self.n].copy_from_slice(b);
    }

    /// Writes into `tau` the EQP solution of the working set `state` (fixed entries at their
    /// bounds, free ones `r_F + A_Fᵀ λ`). `false` if `A_F A_Fᵀ` is numerically singular.
    pub(crate) fn solve(
        &mut self,
        r: &[f64],
        lo: &[f64],
        hi: &[f64],
        state: &[VarState],
        tau: &mut [f64],
    ) -> bool {
        let n = self.n;
        self.gram = [[0.0; NMAX]; NMAX];
        let mut rhs = self.bv;
        for (j, (st, aj)) in state.iter().zip(&self.cols).enumerate() {
            let v = match st {
                VarState::Basic => {
                    // Lower triangle of the padded outer product (constant trip counts).
                    for i in 0..NMAX {
                        for k in 0..=i {
                            self.gram[i][k] += aj[i] * aj[k];
                        }
                    }
                    r[j]
                }
                VarState::Lower => lo[j],
                VarState::Upper => hi[j],
            };
            tau[j] = v;
            for i in 0..NMAX {
                rhs[i] -= aj[i] * v;
            }
        }
        if !cholesky(&mut self.gram, n, GRAM_TOL) {
            return false;
        }
        self.lambda = rhs;
        cholesky_solve(&self.gram, n, &mut self.lambda);
        let lambda = self.lambda;
        self.add_free_step(state, tau, &lambda);
        // One step of iterative refinement: δλ from the equality residual.
        let mut res = self.bv;
        for (aj, &t) in self.cols.iter().zip(tau.iter()) {
            for i in 0..NMAX {
                res[i] -= aj[i] * t;
            }
        }
        cholesky_solve(&self.gram, n, &mut res);
        for i in 0..NMAX {
            self.lambda[i] += res[i];
        }
        self.add_free_step(state, tau, &res);
        true
    }

    /// `τ_F += A_Fᵀ v`.
    fn add_free_step(&self, state: &[VarState], tau: &mut [f64], v: &Vect) {
        for ((t, st), aj) in tau.iter_mut().zip(state).zip(&self.cols) {
            if *st == VarState::Basic {
                *t += dot6(aj, v);
            }
        }
    }

    /// `a_jᵀ λ` of the last solve.
    pub(crate) fn column_dot_lambda(&self, j: usize) -> f64 {
        dot6(&self.cols[j], &self.lambda)
    }
}

/// Result of a clamped-EQP start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Start {
    Feasible,
    Failed,
    Cap,
}

/// The primal active-set QP solver with its warm-start working set and scratch.
#[derive(Debug, Clone)]
pub struct ActiveSetQp {
    n: usize,
    m: usize,
    state: Vec<VarState>,
    tau: Vec<f64>,
    target: Vec<f64>,
    eqp: Eqp,
    warm: bool,
    clamp_start: bool,
    max_iterations: usize,
}

/// Multiplier sign tolerance (relative, with the scale of [`feasibility_tol`]; `μ` is in N).
const DUAL_TOL: f64 = 1e-10;

/// The scales of one QP solve's tolerances: `1 + max(|l|, |b|)` and `max |r|`.
#[derive(Debug, Clone, Copy)]
struct Scales {
    base: f64,
    reference: f64,
}

impl Scales {
    /// Primal tolerance for the iterate `x`.
    fn primal(self, x: &[f64]) -> f64 {
        feasibility_tol(PRIMAL_TOL, self.base, x, self.reference)
    }

    /// Multiplier tolerance for the iterate `x`.
    fn dual(self, x: &[f64]) -> f64 {
        feasibility_tol(DUAL_TOL, self.base, x, self.reference)
    }
}

impl ActiveSetQp {
    /// A solver for `n × m` problems (`n ≤ 6`, larger is clamped); all scratch is allocated
    /// here. The cap on working-set
    /// changes defaults to `50 + 10 (m + n)`.
    pub fn new(n: usize, m: usize) -> ActiveSetQp {
        let n = n.min(NMAX);
        ActiveSetQp {
            n,
            m,
            state: vec![VarState::Basic; m],
            tau: vec![0.0; m],
            target: vec![0.0; m],
            eqp: Eqp::new(n, m),
            warm: false,
            clamp_start: true,
            max_iterations: 50 + 10 * (m + n),
        }
    }

    /// Whether to try the clamped-EQP starts before the LP vertex (default `true`). With
    /// `false` every solve that is not warm-started starts from the LP vertex: slower, the
    /// same optimum (used by the tests to exercise both paths).
    pub fn set_clamp_start(&mut self, on: bool) {
        self.clamp_start = on;
    }

    /// Sets the cap on working-set changes (at least 1).
    pub fn set_max_iterations(&mut self, max_iterations: usize) {
        self.max_iterations = max_iterations.max(1);
    }

    /// Forgets the stored working set.
    pub fn reset_warm_start(&mut self) {
        self.warm = false;
    }

    /// The last iterate (length `m`): the optimum after a feasible solve.
    pub fn solution(&self) -> &[f64] {
        &self.tau
    }

    /// The multipliers of the last EQP solve: at a feasible return, those of the optimum's
    /// working set (its optimality test used them).
    pub(crate) fn multipliers(&self) -> &Vect {
        &self.eqp.lambda
    }

    /// The working set of the last solve ([`VarState::Basic`] = free).
    pub fn states(&self) -> &[VarState] {
        &self.state
    }

    /// The iteration cap was reached before optimality.
    fn hit_cap(&mut self, iterations: usize) -> SolverOutcome {
        self.warm = false;
        SolverOutcome {
            status: TensionStatus::MaxIterations,
            iterations,
        }
    }

    /// From the working set in `self.state`: solve the EQP; while a free cable is out of
    /// bounds by more than the primal tolerance, fix the worst one at the bound it violates and solve
    /// again: [`Start::Feasible`] with the feasible EQP solution in `self.target`,
    /// [`Start::Failed`] if the working set runs out of free cables or `A_F` loses rank,
    /// [`Start::Cap`] if the iteration cap is reached first.
    fn clamped_eqp_start(
        &mut self,
        r: &[f64],
        lo: &[f64],
        hi: &[f64],
        scales: Scales,
        iterations: &mut usize,
    ) -> Start {
        let mut free = self.state.iter().filter(|s| **s == VarState::Basic).count();
        loop {
            if free < self.n || !self.eqp.solve(r, lo, hi, &self.state, &mut self.target) {
                return Start::Failed;
            }
            let tol_p = scales.primal(&self.target);
            let worst = worst_free_violation(&self.target, &self.state, lo, hi, tol_p);
            let Some((j, side)) = worst else {
                return Start::Feasible;
            };
            if *iterations >= self.max_iterations {
                return Start::Cap;
            }
            self.state[j] = side;
            free -= 1;
            *iterations += 1;
        }
    }

    /// Solves the QP with reference `r`; `lp` supplies the cold start (cost `ones` = the
    /// all-one vector of length `m`). Same conventions as [`DualSimplex::solve`].
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        a: &[f64],
        b: &[f64],
        r: &[f64],
        lo: &[f64],
        hi: &[f64],
        lp: &mut DualSimplex,
        ones: &[f64],
    ) -> SolverOutcome {
        let m = self.m;
        // Tolerances scale with the numbers in play (bounds that are active, the wrench, the
        // iterate, the round-off of subtracting `r`), not with an unused `τ_max`.
        let scales = Scales {
            base: 1.0 + max_abs(&[lo, b]),
            reference: max_abs(&[r]),
        };
        let mut iterations = 0;
        self.eqp.load(a, b);

        // Start: a feasible point with a consistent working set. First the previous working
        // set, then the empty one, each completed by clamping (as icf does); the LP vertex
        // only if both fail (it also proves infeasibility or rank deficiency).
        let mut start = Start::Failed;
        if self.warm {
            start = self.clamped_eqp_start(r, lo, hi, scales, &mut iterations);
        }
        if start == Start::Failed && self.clamp_start {
            self.state.fill(VarState::Basic);
            start = self.clamped_eqp_start(r, lo, hi, scales, &mut iterations);
        }
        if start == Start::Cap {
            return self.hit_cap(iterations);
        }
        let mut at_target = start == Start::Feasible;
        if at_target {
            self.tau.copy_from_slice(&self.target);
        } else {
            let out = lp.solve(a, b, ones, lo, hi);
            iterations += out.iterations;
            self.tau.copy_from_slice(lp.solution());
            if out.status != TensionStatus::Feasible {
                self.warm = false;
                return SolverOutcome {
                    status: out.status,
                    iterations,
                };
            }
            self.state.copy_from_slice(lp.states());
        }

        loop {
            if !at_target && !self.eqp.solve(r, lo, hi, &self.state, &mut self.target) {
                self.warm = false;
                return SolverOutcome {
                    status: TensionStatus::Singular,
                    iterations,
                };
            }
            at_target = false;
            // Longest step towards the EQP solution that keeps the free cables in bounds
            // (within tol_p: a target that grazes a bound by round-off does not block, or a
            // degenerate vertex would lose the rank of A_F).
            let tol_p = scales.primal(&self.target);
            let mut step = 1.0;
            let mut blocking = None;
            for j in 0..m {
                if self.state[j] != VarState::Basic {
                    continue;
                }
                let p = self.target[j] - self.tau[j];
                let (hit, bound, side) = if p < 0.0 && self.target[j] < lo[j] - tol_p {
                    (((lo[j] - self.tau[j]) / p).max(0.0), lo[j], VarState::Lower)
                } else if p > 0.0 && self.target[j] > hi[j] + tol_p {
                    (((hi[j] - self.tau[j]) / p).max(0.0), hi[j], VarState::Upper)
                } else {
                    continue;
                };
                if hit < step {
                    step = hit;
                    blocking = Some((j, bound, side));
                }
            }
            // Another working-set change is needed: respect the cap.
            if blocking.is_some() && iterations >= self.max_iterations {
                return self.hit_cap(iterations);
            }
            if let Some((jb, bound, side)) = blocking {
                for j in 0..m {
                    if self.state[j] == VarState::Basic {
                        self.tau[j] += step * (self.target[j] - self.tau[j]);
                    }
                }
                self.tau[jb] = bound;
                self.state[jb] = side;
                iterations += 1;
                continue;
            }
            self.tau.copy_from_slice(&self.target);
            // At the EQP minimiser: the bound multiplier with the wrong sign, if any.
            let mut worst = None;
            let mut worst_viol = scales.dual(&self.tau);
            for j in 0..m {
                let mu = match self.state[j] {
                    VarState::Basic => continue,
                    _ => self.tau[j] - r[j] - self.eqp.column_dot_lambda(j),
                };
                let viol = if self.state[j] == VarState::Lower {
                    -mu
                } else {
                    mu
                };
                if viol > worst_viol {
                    worst_viol = viol;
                    worst = Some(j);
                }
            }
            match worst {
                None => {
                    self.warm = true;
                    return SolverOutcome {
                        status: TensionStatus::Feasible,
                        iterations,
                    };
                }
                Some(_) if iterations >= self.max_iterations => {
                    return self.hit_cap(iterations);
                }
                Some(j) => {
                    self.state[j] = VarState::Basic;
                    iterations += 1;
                }
            }
        }
    }
}
