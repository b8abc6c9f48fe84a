//! The two roots of the given-tension problem (issue #15): for a fixed end point, the
//! platform-end tension of a heavy cable as a function of its unstrained length, `τ(L0)`,
//! falls from `+∞` (a cable as short as it can be: the chord, or shorter if elastic) to a
//! minimum `τ*` and rises again to `+∞` (an ever longer cable hanging in an ever deeper U,
//! whose weight the platform end carries). So every `τ > τ*` has two lengths:
//!
//! - the **taut** root, on the falling side (`dL0/dτ < 0`: paying out cable lowers the
//!   tension) — the one [`CableSolver::solve_tension`] returns and the one a robot uses;
//! - the **slack** root, on the rising side (`dL0/dτ > 0`), a longer cable with the same
//!   tension.
//!
//! `τ < τ*` has none (infeasible); massless cables have only the taut root. Which side a
//! solution lies on follows from the sign of `dL0/dτ` at a fixed end point, by the implicit
//! function theorem on `[e(H, V, L0) = (x, z); √(H² + V²) = τ]` (a 3 × 3 determinant,
//! [`CableSolver::branch_info`]). A vertical cable (`x_m = 0`) is taut when straight and
//! slack when folded (`V > 0 > V_a`: down from the anchor and back up to the platform), both
//! in closed form.
//!
//! [`CableSolver::solve_tension_branch`] finds the root of a chosen branch: the usual solve,
//! and if that lands on the other side, Newton/dogleg from the exact inextensible shape of
//! the wanted branch, and, for the slack root, a bracketing search along `L0` on the
//! given-length solve (`τ(L0) − τ` changes sign once past the taut root).

use super::catenary;
use super::dogleg;
use super::elastic_catenary::end_point_jacobian;
use super::trda::{self, TensionSystem};
use super::{CableSolution, CableSolver, CableState, CableStatus};

crate::named_enum! {
    /// Which root of the given-tension problem (module docs). Serialises as its name.
    pub enum CatenaryBranch: "catenary branch" {
        /// The shorter cable, on the falling side of `τ(L0)`.
        Taut = "taut",
        /// The longer cable, on the rising side of `τ(L0)` (past the tension minimum).
        Slack = "slack",
    }
}

impl CatenaryBranch {
    /// The other branch.
    pub fn other(self) -> CatenaryBranch {
        match self {
            CatenaryBranch::Taut => CatenaryBranch::Slack,
            CatenaryBranch::Slack => CatenaryBranch::Taut,
        }
    }
}

/// Which branch a solution lies on, and whether the same end point and tension have a root
/// on the other branch too.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BranchInfo {
    /// The solution's branch.
    pub branch: CatenaryBranch,
    /// A root with the same end point and tension exists on the other branch: always for a
    /// heavy cable off the tension minimum, never for a massless one.
    pub other_exists: bool,
}

impl CableSolver {
    /// The branch of a converged solution (of any solve: given tension or given length) and
    /// whether the other branch has a root for the same end point and tension (module
    /// docs). `None` if the solution is not converged or its derivatives are not finite.
    /// Massless cables: taut, no other root. At the tension minimum itself (the two roots
    /// merge): taut, no other root.
    pub fn branch_info(&self, sol: &CableSolution) -> Option<BranchInfo> {
        if !sol.status.is_converged() {
            return None;
        }
        let (w, c) = self.model.effective(&self.params);
        let (h, v, l0, tau) = (sol.h_n, sol.v_n, sol.length_m, sol.tension_n);
        let info = |branch, other_exists| {
            Some(BranchInfo {
                branch,
                other_exists,
            })
        };
        if w == 0.0 {
            return info(CatenaryBranch::Taut, false);
        }
        if h == 0.0 {
            // Vertical: folded is slack, straight (hanging or standing) is taut; the other
            // shape in closed form.
            let folded = v > 0.0 && v - w * l0 < 0.0;
            let other = if folded {
                vertical_straight(w, c, sol.z_m, tau)
            } else {
                vertical_folded(w, c, sol.z_m, tau)
            };
            let branch = if folded {
                CatenaryBranch::Slack
            } else {
                CatenaryBranch::Taut
            };
            return info(branch, other.is_some());
        }
        // dL0/dτ = num/det from [E ; (H/τ, V/τ, 0)] δ(H, V, L0) = (0, 0, δτ).
        let (_, e) = end_point_jacobian(h, v, l0, w, c);
        let (nh, nv) = (h / tau, v / tau);
        let det = -e[(0, 0)] * e[(1, 2)] * nv
            + e[(0, 1)] * e[(1, 2)] * nh
            + e[(0, 2)] * (e[(1, 0)] * nv - e[(1, 1)] * nh);
        let num = e[(0, 0)] * e[(1, 1)] - e[(0, 1)] * e[(1, 0)];
        if !(det.is_finite() && num.is_finite()) {
            return None;
        }
        if det == 0.0 {
            return info(CatenaryBranch::Taut, false);
        }
        if num * det > 0.0 {
            info(CatenaryBranch::Slack, true)
        } else {
            info(CatenaryBranch::Taut, true)
        }
    }

    /// [`CableSolver::solve_tension`] on the chosen branch (module docs): `Taut` is
    /// `solve_tension` itself (unless it lands on the slack side); `Slack` is the longer
    /// cable with the same platform-end tension. A branch with no root (a massless cable's
    /// slack branch, or a tension below the minimum) is [`CableStatus::Infeasible`]; a
    /// root the solver cannot reach is [`CableStatus::NotProgressing`]. Only a converged
    /// solution carries numbers (the others are NaN apart from `x_m`, `z_m`, `chord_m`).
    pub fn solve_tension_branch(
        &self,
        x_m: f64,
        z_m: f64,
        tension_n: f64,
        branch: CatenaryBranch,
    ) -> CableSolution {
        let first = self.solve_tension(x_m, z_m, tension_n);
        let on = |s: &CableSolution| self.branch_info(s).map(|i| i.branch) == Some(branch);
        if !first.status.is_converged() || on(&first) {
            // No root at all (or bad input): the same answer on either branch.
            return first;
        }
        let (w, c) = self.model.effective(&self.params);
        if w == 0.0 {
            return no_root(self, x_m, z_m, CableStatus::Infeasible);
        }
        if x_m == 0.0 {
            let st = match branch {
                CatenaryBranch::Slack => vertical_folded(w, c, z_m, tension_n),
                CatenaryBranch::Taut => vertical_straight(w, c, z_m, tension_n),
            };
            return match st {
                Some(st) => {
                    let sys = TensionSystem::new(w, c, x_m, z_m, tension_n);
                    let r = trda::tension_residual(&sys, &st);
                    let sol =
                        trda::heavy_solution(self, CableStatus::Converged, st, x_m, z_m, r, 0);
                    trda::finalize(self, sol)
                }
                None => no_root(self, x_m, z_m, CableStatus::Infeasible),
            };
        }
        let sys = TensionSystem::new(w, c, x_m, z_m, tension_n);
        let shape = match branch {
            CatenaryBranch::Slack => catenary::given_tension_slack(w, x_m, z_m, tension_n),
            CatenaryBranch::Taut => catenary::given_tension(w, x_m, z_m, tension_n),
        };
        let guess = shape.map(|(h, v, l)| CableState {
            h_n: h,
            v_n: v,
            length_m: l / (1.0 + c * (tension_n - 0.5 * w * z_m).max(0.0)),
        });
        if let Some(sol) = guess.and_then(|g| polish(self, &sys, g)).filter(&on) {
            return sol;
        }
        if branch == CatenaryBranch::Slack {
            if let Some(sol) = slack_by_length(self, &sys, &first).filter(&on) {
                return sol;
            }
        }
        no_root(self, x_m, z_m, CableStatus::NotProgressing)
    }
}

/// Newton (then the dogleg) on the given-tension system from `start`: the converged,
/// physical solution, if any.
fn polish(solver: &CableSolver, sys: &TensionSystem, start: CableState) -> Option<CableSolution> {
    let settings = &solver.settings.dogleg;
    let y0 = sys.scale(&start);
    let sol = dogleg::newton(sys, y0, settings, settings.newton_steps)
        .filter(|s| trda::physical(&sys.unscale(&s.x)))
        .unwrap_or_else(|| dogleg::solve(sys, y0, settings));
    let st = sys.unscale(&sol.x);
    let ok = trda::map_status(sol.status).is_converged() && trda::physical(&st);
    ok.then(|| {
        let s = trda::converged(solver, sys, st, sol.residual, sol.iterations);
        trda::finalize(solver, s)
    })
    .filter(|s| s.status.is_converged())
}

/// The slack root by bracketing along `L0` past the taut root `taut`: `τ(L0) < τ` just past
/// it, `τ(L0) → ∞` as `L0` grows, one crossing in between (module docs). Then polished on
/// the given-tension system.
fn slack_by_length(
    solver: &CableSolver,
    sys: &TensionSystem,
    taut: &CableSolution,
) -> Option<CableSolution> {
    let (x, z, tau) = (sys.x_m, sys.z_m, sys.tension_n);
    let excess = |l0: f64| {
        let s = solver.solve_length(x, z, l0);
        s.status.is_converged().then_some((s.tension_n - tau, s))
    };
    let mut a = taut.length_m * (1.0 + 1e-6);
    if excess(a)?.0 >= 0.0 {
        return None;
    }
    let mut step = 0.05 * taut.length_m;
    let mut b = a + step;
    let mut hi = None;
    for _ in 0..60 {
        let (f, s) = excess(b)?;
        if f >= 0.0 {
            hi = Some(s);
            break;
        }
        a = b;
        step *= 2.0;
        b = a + step;
    }
    let mut best = hi?;
    for _ in 0..200 {
        if b - a <= 1e-14 * b {
            break;
        }
        let mid = 0.5 * (a + b);
        let (f, s) = excess(mid)?;
        if f >= 0.0 {
            b = mid;
            best = s;
        } else {
            a = mid;
        }
    }
    polish(solver, sys, best.state())
}

/// Vertical cable, straight (hanging below the anchor, or standing above it): see
/// `trda::vertical_tension`.
fn vertical_straight(w: f64, c: f64, z: f64, tau: f64) -> Option<CableState> {
    trda::vertical_tension(w, c, z, tau)
}

/// Vertical cable, folded (down from the anchor to the vertex and up to the platform,
/// `V = τ > 0 > V_a = τ − w L0`): `z = (2τ − w L0)(1/w + c L0/2)`, i.e.
/// `(c w/2) L0² + (1 − c τ) L0 + (z − 2τ/w) = 0`, the root with `L0 > τ/w`.
fn vertical_folded(w: f64, c: f64, z: f64, tau: f64) -> Option<CableState> {
    let (qa, qb, qc) = (0.5 * c * w, 1.0 - c * tau, z - 2.0 * tau / w);
    let roots = if qa == 0.0 {
        [-qc / qb, f64::NAN]
    } else {
        let d = qb * qb - 4.0 * qa * qc;
        if d < 0.0 {
            return None;
        }
        let q = -0.5 * (qb + d.sqrt().copysign(qb));
        [q / qa, qc / q]
    };
    let l0 = roots
        .into_iter()
        .filter(|&l| l.is_finite() && l > tau / w)
        .fold(f64::INFINITY, f64::min);
    l0.is_finite().then_some(CableState {
        h_n: 0.0,
        v_n: tau,
        length_m: l0,
    })
}

/// A solution without a root: NaN numbers but the end point and chord.
fn no_root(solver: &CableSolver, x: f64, z: f64, status: CableStatus) -> CableSolution {
    let mut s = trda::infeasible(solver, x, z);
    s.status = status;
    s
}
