//! Tension distribution (SPEC §3.2, thesis §4.2, eq. 4.1): find `τ` with `A τ = −w`,
//! `τ_min ≤ τ ≤ τ_max`.
//!
//! Public API (fixed; the implementation lives in one file per algorithm):
//! [`TensionMethod`], [`TensionReference`], [`TensionSettings`], [`TensionProblem`],
//! [`TensionSolver`] (owns warm-start state and scratch), [`TensionSolution`], [`TensionStatus`].
//!
//! | method | file | problem |
//! |---|---|---|
//! | [`TensionMethod::Dsa`] | `dual_simplex.rs` | `min Σ τ_i` s.t. `A τ = −w`, `τ_min ≤ τ ≤ τ_max` |
//! | [`TensionMethod::Qpa`] | `active_set_qp.rs` | `min ½‖τ − τ_ref‖²`, same constraints |
//! | [`TensionMethod::ClosedForm`] | `closed_form.rs` | `τ = τ_mid − A⁺(w + A τ_mid)`, `A⁺ = Aᵀ(AAᵀ)⁻¹` |
//! | [`TensionMethod::ImprovedClosedForm`] | `closed_form.rs` | clamp the worst violator, repeat |
//!
//! **Conventions shared by every method.** `b = −w`; a cable is within its bounds if
//! `τ_min − ε ≤ τ ≤ τ_max + ε` with `ε = 1e-10 · (1 + max(|τ_min|, |τ_max|, |w|))` N, which
//! is also the tolerance at which `Feasible`/`Infeasible` is decided; the equilibrium
//! residual of a feasible answer is at round-off level (`‖Aτ + w‖ ≈ 1e-15 ‖w‖`, after
//! iterative refinement). `rank A < n` (numerically: a pivot below `1e-11` of the largest
//! entry, or a Cholesky pivot of `A_F A_Fᵀ` below `1e-13` of its diagonal) is `Singular`.
//! For an infeasible problem the tensions are the method's last iterate: they balance the
//! wrench and violate a bound (dsa/qpa: the last simplex basic solution; cf/icf: the last
//! closed form).
//!
//! **Warm start.** [`TensionSolver`] keeps the last simplex basis and the last QP working
//! set; along a trajectory the next solve starts from them (one `6 × 6` inversion or one
//! equality-constrained solve when the active set does not change), falling back to a cold
//! start when the old basis is singular for the new `A`. The answer does not depend on the
//! start (the LP objective and the QP solution are unique; the LP vertex may differ on ties).

mod active_set_qp;
mod closed_form;
mod dual_simplex;
mod linalg;
mod solver;

pub use active_set_qp::ActiveSetQp;
pub use dual_simplex::{DualSimplex, VarState};
pub use solver::{solve_tensions, TensionSolver};

use nalgebra::DMatrix;

crate::named_enum! {
    /// Which tension distribution to compute.
    pub enum TensionMethod: "tension method" {
        /// Linear program `min Σ τ_i` by a bounded-variable dual simplex (thesis DSA).
        Dsa = "dsa",
        /// Quadratic program `min ½‖τ − τ_ref‖²`, exact active set (thesis QPA).
        Qpa = "qpa",
        /// Pott's closed form `τ = τ_mid − A⁺(w + A τ_mid)` (alias `fcdf`).
        ClosedForm = "cf" | "fcdf",
        /// Improved closed form: clamp the worst violator at its bound, remove it, repeat.
        ImprovedClosedForm = "icf",
    }
}

/// The reference tension `τ_ref` of the QP objective.
#[derive(Debug, Clone, PartialEq)]
pub enum TensionReference {
    /// `τ_ref = τ_min` ("as low and smooth as possible"; the default).
    Min,
    /// `τ_ref = (τ_min + τ_max)/2`.
    Mid,
    /// A given vector, one value per cable, N.
    Given(Vec<f64>),
}

crate::named_enum! {
    /// Outcome of a tension solve.
    pub enum TensionStatus: "tension status", success = Feasible {
        /// Tensions within bounds, equilibrium satisfied.
        Feasible = "feasible",
        /// No tensions within bounds balance the wrench (for `cf`: its formula leaves the bounds).
        Infeasible = "infeasible",
        /// `A` is rank-deficient: the pose is singular.
        Singular = "singular",
        /// Iteration limit reached (should not happen on well-posed problems).
        MaxIterations = "max_iterations",
        /// The problem itself is malformed: dimensions of `A`, `w`, the bounds (or a given
        /// `τ_ref`) disagree, or a number is NaN/infinite. Nothing was solved.
        InvalidInput = "invalid_input",
    }
}

impl TensionStatus {
    /// `true` for [`TensionStatus::Feasible`].
    pub fn is_feasible(self) -> bool {
        self == TensionStatus::Feasible
    }
}

/// Outcome of one inner solve (the dual simplex of `dsa`, the active-set QP of `qpa`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SolverOutcome {
    /// [`TensionStatus::Feasible`] means optimal.
    pub status: TensionStatus,
    /// Pivots (dual simplex), or LP pivots of the cold start plus working-set changes (QP).
    pub iterations: usize,
}

/// One tension problem: `A τ + w = 0`, `τ_min ≤ τ ≤ τ_max`.
#[derive(Debug, Clone, Copy)]
pub struct TensionProblem<'a> {
    /// Structure matrix `A`, `n × m`.
    pub structure: &'a DMatrix<f64>,
    /// External wrench `w`, length `n` (rows of the motion pattern).
    pub wrench: &'a [f64],
    /// Lower bounds, N, length `m`.
    pub tension_min_n: &'a [f64],
    /// Upper bounds, N, length `m`.
    pub tension_max_n: &'a [f64],
}

/// Settings of a [`TensionSolver`].
#[derive(Debug, Clone, PartialEq)]
pub struct TensionSettings {
    /// The method.
    pub method: TensionMethod,
    /// `τ_ref` for `qpa` (ignored by the others).
    pub reference: TensionReference,
}

impl Default for TensionSettings {
    fn default() -> Self {
        TensionSettings {
            method: TensionMethod::Qpa,
            reference: TensionReference::Min,
        }
    }
}

/// A tension distribution result.
#[derive(Debug, Clone, PartialEq)]
pub struct TensionSolution {
    /// Status.
    pub status: TensionStatus,
    /// Tensions `τ`, N (length `m`); for an infeasible pose the method's best attempt.
    pub tensions_n: Vec<f64>,
    /// The method's objective at `τ` (`Σ τ` for dsa, `½‖τ − τ_ref‖²` for qpa; see each method).
    pub objective: f64,
    /// Equilibrium residual `‖A τ + w‖₂`, N.
    pub residual_n: f64,
    /// Iterations (pivots, active-set changes, clamping rounds).
    pub iterations: usize,
}

impl TensionSolution {
    /// An empty solution for `m` cables (status `InvalidInput`, zeros) to be filled by
    /// [`TensionSolver::solve`].
    pub fn new(m: usize) -> TensionSolution {
        TensionSolution {
            status: TensionStatus::InvalidInput,
            tensions_n: vec![0.0; m],
            objective: f64::NAN,
            residual_n: f64::NAN,
            iterations: 0,
        }
    }
}
