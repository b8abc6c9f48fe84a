//! Closed-form tension distributions (SPEC §3.2).
//!
//! **`cf`** — Pott's closed form ("force distribution by closed form", alias `fcdf`):
//!
//! ```text
//!     τ = τ_mid − A⁺ (w + A τ_mid),    A⁺ = Aᵀ (A Aᵀ)⁻¹,    τ_mid = (τ_min + τ_max)/2,
//! ```
//!
//! the minimiser of `½‖τ − τ_mid‖²` on `A τ = −w` with the bounds ignored. `Singular` if
//! `A Aᵀ` is singular; `Infeasible` if any `τ_i` leaves `[τ_min,i, τ_max,i]` (the tensions are
//! still reported: equilibrium holds, the bounds do not).
//!
//! **`icf`** — improved closed form: while some free cable is out of bounds, clamp the most
//! violating one (largest violation in N) at the bound it violates, move `a_i τ_i` to the
//! right-hand side and recompute the closed form of the remaining cables,
//!
//! ```text
//!     τ_F = τ_mid,F − A_F⁺ (w + A_C τ_C + A_F τ_mid,F).
//! ```
//!
//! `Feasible` when every free cable is within bounds; `Infeasible` when fewer than `n` free
//! cables remain or `A_F` loses rank (the tensions then are the last closed form, which
//! balances the wrench but violates a bound); `Singular` if the full `A` is rank-deficient.
//!
//! Objective reported for both: `½‖τ − τ_mid‖²`.

// Dense kernels over several parallel arrays read more clearly with index loops.
#![allow(clippy::needless_range_loop)]

use super::active_set_qp::Eqp;
use super::dual_simplex::{worst_free_violation, VarState};
use super::linalg::{feasibility_tol, max_abs, PRIMAL_TOL};
use super::TensionStatus;

/// Scratch of the closed-form methods.
#[derive(Debug, Clone)]
pub(crate) struct ClosedForm {
    state: Vec<VarState>,
    eqp: Eqp,
    tau: Vec<f64>,
    trial: Vec<f64>,
}

/// Outcome: status and iterations (closed-form rounds).
pub(crate) type CfOutcome = (TensionStatus, usize);

impl ClosedForm {
    pub(crate) fn new(n: usize, m: usize) -> ClosedForm {
        ClosedForm {
            state: vec![VarState::Basic; m],
            eqp: Eqp::new(n, m),
            tau: vec![0.0; m],
            trial: vec![0.0; m],
        }
    }

    /// Free (`Basic`) or clamped cables of the last solve.
    pub(crate) fn states(&self) -> &[VarState] {
        &self.state
    }

    /// The tensions of the last solve.
    pub(crate) fn solution(&self) -> &[f64] {
        &self.tau
    }

    /// Pott's closed form with `mid` = `τ_mid`.
    pub(crate) fn solve_cf(
        &mut self,
        a: &[f64],
        b: &[f64],
        mid: &[f64],
        lo: &[f64],
        hi: &[f64],
    ) -> CfOutcome {
        self.state.fill(VarState::Basic);
        self.eqp.load(a, b);
        if !self.eqp.solve(mid, lo, hi, &self.state, &mut self.tau) {
            self.tau.copy_from_slice(mid);
            return (TensionStatus::Singular, 1);
        }
        let tol_p = tolerance(lo, b, mid, &self.tau);
        let ok = self
            .tau
            .iter()
            .zip(lo.iter().zip(hi))
            .all(|(&t, (&l, &h))| t >= l - tol_p && t <= h + tol_p);
        let status = if ok {
            TensionStatus::Feasible
        } else {
            TensionStatus::Infeasible
        };
        (status, 1)
    }

    /// The improved closed form.
    pub(crate) fn solve_icf(
        &mut self,
        a: &[f64],
        b: &[f64],
        mid: &[f64],
        lo: &[f64],
        hi: &[f64],
    ) -> CfOutcome {
        let n = b.len();
        let m = mid.len();
        self.state.fill(VarState::Basic);
        self.eqp.load(a, b);
        let mut free = m;
        let mut rounds = 0;
        loop {
            rounds += 1;
            // Solve into scratch first so that a failed round keeps the last closed form.
            if !self.eqp.solve(mid, lo, hi, &self.state, &mut self.trial) {
                if rounds == 1 {
                    self.tau.copy_from_slice(mid);
                    return (TensionStatus::Singular, rounds);
                }
                return (TensionStatus::Infeasible, rounds);
            }
            self.tau.copy_from_slice(&self.trial);
            let tol_p = tolerance(lo, b, mid, &self.tau);
            let worst = worst_free_violation(&self.tau, &self.state, lo, hi, tol_p);
            let Some((j, side)) = worst else {
                return (TensionStatus::Feasible, rounds);
            };
            if free <= n {
                return (TensionStatus::Infeasible, rounds);
            }
            self.state[j] = side;
            free -= 1;
        }
    }
}

/// The feasibility tolerance of a closed form `tau` computed from `mid` (see
/// [`feasibility_tol`]).
fn tolerance(lo: &[f64], b: &[f64], mid: &[f64], tau: &[f64]) -> f64 {
    feasibility_tol(PRIMAL_TOL, 1.0 + max_abs(&[lo, b]), tau, max_abs(&[mid]))
}
