//! The coupled solve's fallback where Newton on one active set fails (the fixed point lies
//! on another active set, or the equations of this one have no solution nearby): a
//! semismooth Newton step on the fixed-point residual `F(τ) = τ − T(τ)` itself, with `T`
//! re-evaluated (its own active set) at every trial point, and a plain step `τ ← T(τ)` when
//! the line search fails.
//!
//! On the piece where `T(τ)`'s active set is `S` (free cables `F`, the rest `W` at bounds),
//! only column `j` of `A_cat` depends on `τ_j`, with `∂c_j/∂τ_j = c'_j`
//! ([`super::kkt::Lane::column_turn`]). Differentiating the frozen problem's solution `t`:
//!
//! ```text
//! min-norm (qpa, cf, icf):  t_F = r_F + C_Fᵀλ,  C_F t_F = b − C_W t_W,  G = C_F C_Fᵀ
//!     ∂t/∂τ_j = [j ∈ F] e_j (c'_jᵀλ) + C_Fᵀ G⁻¹ (−c'_j t_j − [j ∈ F] c_j c'_jᵀλ)
//! vertex (dsa):             t_B = B⁻¹ (b − C_N t_N)
//!     ∂t_B/∂τ_j = −B⁻¹ c'_j t_j
//! ```
//!
//! and the step solves `(I − ∂T/∂τ) δ = T(τ) − τ`. Trial points stay within the bounds; a
//! step is accepted when `‖F‖₂` decreases.

// Dense kernels over fixed arrays read more clearly with index loops.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, DVector};

use super::kkt::{solve_dense, Kind, Vect, NMAX};
use super::{CoupledProblem, CoupledSolver};
use crate::tension::{TensionSolver, TensionStatus, VarState};

impl CoupledSolver {
    /// From the lanes at `τ` (solved catenaries) and `T(τ)` in `self.next` (its active set in
    /// `self.states`): moves the lanes to the next iterate, by the semismooth step if
    /// `semismooth` and it decreases `‖τ − T(τ)‖₂`, else by the plain step. `false` if a
    /// cable has no catenary at the plain step's tensions.
    pub(super) fn fixed_point_step(
        &mut self,
        p: &CoupledProblem,
        tension: &mut TensionSolver,
        kind: Kind,
        semismooth: bool,
    ) -> bool {
        let m = self.lanes.len();
        let t: Vec<f64> = self.next.tensions_n.clone();
        let tau: Vec<f64> = self.lanes.iter().map(|l| l.tau).collect();
        let f0 = norm_diff(&tau, &t);
        let direction = semismooth
            .then(|| self.semismooth_direction(p.robot.dof(), kind, &t))
            .flatten();
        if let Some(delta) = direction {
            let saved: Vec<_> = self.lanes.iter().map(|l| l.state).collect();
            let lower = |k: usize| p.tension_min_n[k].max(1e-9 * p.tension_max_n[k].max(1.0));
            // The step to the first bound it meets (the fixed point may sit on it while the
            // piece's own equations have no solution), then the full step and halvings.
            let mut to_bound = f64::INFINITY;
            for k in 0..m {
                let room = if delta[k] < 0.0 {
                    (lower(k) - tau[k]) / delta[k]
                } else {
                    (p.tension_max_n[k] - tau[k]) / delta[k]
                };
                if room > 1e-12 && room.is_finite() {
                    to_bound = to_bound.min(room);
                }
            }
            let candidates = [to_bound, 1.0, 0.5, 0.25, 0.125];
            for &alpha in candidates.iter().filter(|a| **a <= 1.0) {
                for k in 0..m {
                    self.target[k] =
                        (tau[k] + alpha * delta[k]).clamp(lower(k), p.tension_max_n[k]);
                }
                if self.move_lanes(p) && self.frozen_solve(p, tension) == TensionStatus::Feasible {
                    let now: Vec<f64> = self.lanes.iter().map(|l| l.tau).collect();
                    if norm_diff(&now, &self.next.tensions_n) < (1.0 - 1e-4 * alpha) * f0 {
                        return true;
                    }
                }
                for (lane, s) in self.lanes.iter_mut().zip(&saved) {
                    lane.state = *s;
                    lane.evaluate();
                }
            }
        }
        // Plain step.
        self.target.copy_from_slice(&t);
        self.move_lanes(p)
    }

    /// `δ` of `(I − ∂T/∂τ) δ = T(τ) − τ` on the piece of `self.states`; `None` if a matrix
    /// on the way is singular.
    fn semismooth_direction(&self, n: usize, kind: Kind, t: &[f64]) -> Option<DVector<f64>> {
        let m = self.lanes.len();
        let states = &self.states;
        let turns: Vec<Vect> = self.lanes.iter().map(|l| l.column_turn()).collect();
        // The n × n matrix of the free (or basic) columns and its inverse.
        let mut mat = [[0.0; NMAX]; NMAX];
        let mut lambda = [0.0; NMAX];
        let mut basic = Vec::with_capacity(n);
        for (k, lane) in self.lanes.iter().enumerate() {
            if states[k] != VarState::Basic {
                continue;
            }
            basic.push(k);
            match kind {
                Kind::MinNorm => {
                    let d = t[k] - self.reference[k];
                    for i in 0..n {
                        lambda[i] += lane.col[i] * d;
                        for j in 0..n {
                            mat[i][j] += lane.col[i] * lane.col[j];
                        }
                    }
                }
                Kind::Vertex => {
                    if basic.len() > n {
                        return None;
                    }
                    for i in 0..n {
                        mat[i][basic.len() - 1] = lane.col[i];
                    }
                }
            }
        }
        if kind == Kind::Vertex && basic.len() != n {
            return None;
        }
        let inverse = invert(&mat, n)?;
        let apply = |v: &Vect| -> Vect {
            let mut out = [0.0; NMAX];
            for i in 0..n {
                out[i] = (0..n).map(|j| inverse[i][j] * v[j]).sum();
            }
            out
        };
        if kind == Kind::MinNorm {
            lambda = apply(&lambda);
        }
        let mut jac = DMatrix::<f64>::identity(m, m);
        for j in 0..m {
            let cj = &turns[j];
            let free_j = states[j] == VarState::Basic;
            let mut rhs = [0.0; NMAX];
            let mut own = 0.0;
            match kind {
                Kind::MinNorm => {
                    own = if free_j { dot(cj, &lambda) } else { 0.0 };
                    for i in 0..n {
                        rhs[i] = -cj[i] * t[j]
                            - if free_j {
                                self.lanes[j].col[i] * own
                            } else {
                                0.0
                            };
                    }
                }
                Kind::Vertex => {
                    for i in 0..n {
                        rhs[i] = -cj[i] * t[j];
                    }
                }
            }
            let dl = apply(&rhs);
            for (row, &k) in basic.iter().enumerate() {
                let d = match kind {
                    Kind::MinNorm => dot(&self.lanes[k].col, &dl) + if k == j { own } else { 0.0 },
                    Kind::Vertex => dl[row],
                };
                jac[(k, j)] -= d;
            }
        }
        let tau = DVector::from_iterator(m, self.lanes.iter().map(|l| l.tau));
        let rhs = DVector::from_column_slice(t) - tau;
        let delta = jac.lu().solve(&rhs)?;
        delta.iter().all(|d| d.is_finite()).then_some(delta)
    }

    /// Moves every cable to its tension in `self.target` (TRDA, warm-started from its
    /// current state); `false` if a cable has no catenary there.
    pub(super) fn move_lanes(&mut self, p: &CoupledProblem) -> bool {
        for (k, lane) in self.lanes.iter_mut().enumerate() {
            let (x, z) = lane.end;
            let sol = p.solvers[k].solve_tension_warm(x, z, self.target[k], &lane.state);
            if !sol.status.is_converged() {
                return false;
            }
            lane.state = sol.state();
            if !lane.evaluate() {
                return false;
            }
        }
        true
    }
}

fn dot(x: &Vect, y: &Vect) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

fn norm_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// The inverse of the leading `n × n` block (column by column).
fn invert(mat: &[[f64; NMAX]; NMAX], n: usize) -> Option<[[f64; NMAX]; NMAX]> {
    let mut inv = [[0.0; NMAX]; NMAX];
    for c in 0..n {
        let mut a = *mat;
        let mut e = [0.0; NMAX];
        e[c] = 1.0;
        if !solve_dense(&mut a, &mut e, n) {
            return None;
        }
        for r in 0..n {
            inv[r][c] = e[r];
        }
    }
    Some(inv)
}
