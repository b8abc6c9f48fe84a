//! WFW with sagging cables: feasibility through the coupled sag model (SPEC §3.4, §3.7).
//!
//! A pose is feasible iff, for every required wrench, the coupled sag IK
//! `A_cat(τ) τ + w = 0` ([`CoupledSolver`]) converges with tensions within
//! `[τ_min, τ_max]` for the chosen tension method (the fixed point `τ* = T(τ*)` of that method
//! on the tension-dependent structure matrix). The required wrenches are the external wrench
//! (gravity, payload, extra wrench) and, with a wrench box, each of its `2ᵏ` vertices (`k`
//! rows with a positive half-width).
//!
//! **The vertex method is approximate here.** With straight cables the set of feasible
//! wrenches is convex (a zonotope cut by the bounds), so a box is feasible iff its vertices
//! are. With sagging cables `A_cat` depends on `τ`: the set of wrenches the coupled model can
//! balance need not be convex, so a box whose vertices are all feasible may still contain an
//! infeasible wrench. The check is exact for a single wrench (no box).
//!
//! **Margin.** The tension distance to the bounds of the coupled solution,
//! `min_v min_i min(τ*_i − τ_min,i, τ_max,i − τ*_i)` over the required wrenches `v`, N: how
//! far the solution the method actually picks stays from the bounds. It is `≥ 0` inside the
//! workspace and `−∞` outside (no solution, no distance). Note that it depends on the method:
//! a dual-simplex (DSA) solution is a vertex with `m − n` cables at a bound, so its margin is
//! 0 whenever `m > n`; a QPA solution with `τ_ref = τ_min` is 0 whenever a cable rests on
//! `τ_min`. Use the straight-cable tension distance ([`super::WfwMargin::TensionDistance`])
//! for a method-independent margin.
//!
//! **Start.** Each coupled solve starts from the method's straight-cable solution; when the
//! straight problem is infeasible (a pose that sag might still make feasible), or the solve
//! from there fails, it starts (again) from mid-range tensions `(τ_min + τ_max)/2`. This
//! matters for DSA: on large16 near the ceiling (z = 7 m) its straight solution leaves many
//! long cables at `τ_min`, whose sag makes the first frozen problem `A_cat(τ) τ + w = 0`
//! infeasible although the coupled fixed point exists. A rank-deficient straight `A` is
//! infeasible. The warm start of the tension method is reset for every wrench, so a grid's
//! result does not depend on the order or the thread its points run on.
//!
//! **DSA vs QPA.** Feasibility is per method (the fixed point of *that* method must exist and
//! be reached), so the two can differ even though both are exact on a frozen matrix: DSA's
//! vertex solution drops cables to `τ_min`, where their sag is largest, and on some poses the
//! frozen problem at those tensions has no solution from either start — e.g. large16 at
//! (1.72…1.94, 0, 7) m and tho8 at (1.62, 0, 0.6) m are feasible for QPA and straight cables
//! but not for DSA with sagging cables.
//!
//! **Non-convergence.** The Anderson-accelerated fixed point sometimes stalls on poses that
//! are well inside the workspace (on large16 at z = 4 m, QPA, e.g. (−2.5, 6.25) m: 100
//! iterations leave a residual of 5.5e-3 N). A solve that hits its cap is therefore retried
//! with the plain iteration `τ ← T(τ)` (no mixing, linear convergence) and
//! [`FALLBACK_ITERATION_FACTOR`] × the cap; a pose that still does not converge counts as
//! infeasible.

use nalgebra::Vector6;

use super::PointResult;
use crate::cable::cable_solvers;
use crate::cable::{CableModel, CablePlane, CableSolution, CableSolver};
use crate::sag::{CoupledProblem, CoupledSettings, CoupledSolver, CoupledStatus};
use crate::tension::{
    TensionProblem, TensionSettings, TensionSolution, TensionSolver, TensionStatus,
};
use crate::{Robot, StraightIk};

/// The plain-iteration retry gets this many times [`CoupledSettings::max_iterations`].
pub const FALLBACK_ITERATION_FACTOR: usize = 4;

/// The sagging-cable model a workspace is computed with.
#[derive(Debug, Clone, PartialEq)]
pub struct SaggingCables {
    /// Cable physics. Default: elastic catenary (Irvine). A massless model (straight,
    /// elastic) makes the coupled solve a plain tension solve on the straight `A`: the
    /// per-wrench check of the chosen tension method, a cross-check of the straight path.
    pub model: CableModel,
    /// Tension method and reference that resolve the redundancy. Default: QPA with
    /// `τ_ref = τ_min`.
    pub tension: TensionSettings,
    /// Tolerances and iteration cap of the coupled fixed point. Default:
    /// [`CoupledSettings::default`] (residual `1e-9` N, 100 iterations).
    pub coupled: CoupledSettings,
}

impl Default for SaggingCables {
    fn default() -> Self {
        SaggingCables {
            model: CableModel::ElasticCatenary,
            tension: TensionSettings::default(),
            coupled: CoupledSettings::default(),
        }
    }
}

/// Per-thread state of the sagging-cable check.
pub(super) struct SagState {
    solvers: Vec<CableSolver>,
    planes: Vec<CablePlane>,
    cables: Vec<CableSolution>,
    tension: TensionSolver,
    solution: TensionSolution,
    coupled: CoupledSolver,
    /// Plain iteration with a larger cap, for solves the accelerated one leaves unconverged.
    fallback: CoupledSolver,
    start: Vec<f64>,
    wrench: Vec<f64>,
}

impl SagState {
    pub(super) fn new(robot: &Robot, s: &SaggingCables) -> SagState {
        let (n, m) = (robot.dof(), robot.cable_count());
        let solvers = cable_solvers(robot, s.model);
        let probe = solvers[0].forward(1.0, 0.0, 1.0);
        SagState {
            solvers,
            planes: Vec::with_capacity(m),
            cables: vec![probe; m],
            tension: TensionSolver::new(s.tension.clone(), n, m),
            solution: TensionSolution::new(m),
            coupled: CoupledSolver::new(robot, s.coupled),
            fallback: CoupledSolver::new(
                robot,
                CoupledSettings {
                    anderson_depth: 0,
                    max_iterations: FALLBACK_ITERATION_FACTOR * s.coupled.max_iterations,
                    ..s.coupled
                },
            ),
            start: vec![0.0; m],
            wrench: vec![0.0; n],
        }
    }

    /// WFW at the pose of `ik` (computed) for the wrench box `w ± half_widths` (reduced
    /// rows; `w6` is the full external wrench `w` came from).
    pub(super) fn evaluate(
        &mut self,
        robot: &Robot,
        ik: &StraightIk,
        w6: &Vector6<f64>,
        w: &[f64],
        half_widths: &[f64; 6],
        (tmin, tmax): (&[f64], &[f64]),
    ) -> PointResult {
        self.planes.clear();
        for (i, c) in robot.cables().iter().enumerate() {
            match CablePlane::new(&c.anchor_m, &ik.platform_point_m[i], robot.gravity_m_s2()) {
                Some(p) => self.planes.push(p),
                None => {
                    return PointResult {
                        feasible: false,
                        margin: f64::NAN,
                    }
                }
            }
        }
        let rows = robot.motion().rows();
        let n = w.len();
        let mut active = [0usize; 6];
        let mut count = 0;
        for (r, &h) in half_widths.iter().enumerate().take(n) {
            if h > 0.0 {
                active[count] = r;
                count += 1;
            }
        }
        let infeasible = PointResult {
            feasible: false,
            margin: f64::NEG_INFINITY,
        };
        let mut margin = f64::INFINITY;
        for mask in 0..1usize << count {
            let mut wv6 = *w6;
            self.wrench.copy_from_slice(w);
            for (bit, &r) in active[..count].iter().enumerate() {
                let delta = if mask >> bit & 1 == 1 { 1.0 } else { -1.0 } * half_widths[r];
                self.wrench[r] += delta;
                wv6[rows[r]] += delta;
            }
            match self.solve_one(robot, ik, &wv6, (tmin, tmax)) {
                Some(slack) => margin = margin.min(slack),
                None => return infeasible,
            }
        }
        PointResult {
            feasible: true,
            margin,
        }
    }

    /// The coupled solve for the wrench in `self.wrench`: the solution's tension slack, or
    /// `None` when it does not converge within the bounds.
    fn solve_one(
        &mut self,
        robot: &Robot,
        ik: &StraightIk,
        w6: &Vector6<f64>,
        (tmin, tmax): (&[f64], &[f64]),
    ) -> Option<f64> {
        self.tension.reset_warm_start();
        let problem = TensionProblem {
            structure: &ik.structure,
            wrench: &self.wrench,
            tension_min_n: tmin,
            tension_max_n: tmax,
        };
        self.tension.solve(&problem, &mut self.solution);
        let straight_start = match self.solution.status {
            TensionStatus::Feasible => true,
            TensionStatus::Infeasible | TensionStatus::MaxIterations => false,
            TensionStatus::Singular | TensionStatus::InvalidInput => return None,
        };
        let mut out = None;
        for from_straight in [true, false] {
            if from_straight {
                if !straight_start {
                    continue;
                }
                self.start.copy_from_slice(&self.solution.tensions_n);
            } else {
                for ((t, lo), hi) in self.start.iter_mut().zip(tmin).zip(tmax) {
                    *t = 0.5 * (lo + hi);
                }
            }
            for plain in [false, true] {
                self.solution.tensions_n.copy_from_slice(&self.start);
                self.solution.status = TensionStatus::Feasible;
                self.tension.reset_warm_start();
                let solver = if plain {
                    &mut self.fallback
                } else {
                    &mut self.coupled
                };
                let problem = CoupledProblem {
                    robot,
                    ik,
                    planes: &self.planes,
                    solvers: &self.solvers,
                    w6,
                    wrench: &self.wrench,
                    tension_min_n: tmin,
                    tension_max_n: tmax,
                };
                let o = solver.solve(
                    &problem,
                    &mut self.tension,
                    &mut self.solution,
                    &mut self.cables,
                );
                out = Some(o.status);
                if o.status != CoupledStatus::MaxIterations {
                    break;
                }
            }
            if out == Some(CoupledStatus::Converged) {
                break;
            }
        }
        if out != Some(CoupledStatus::Converged) {
            return None;
        }
        let slack = self
            .solution
            .tensions_n
            .iter()
            .zip(tmin)
            .zip(tmax)
            .map(|((t, lo), hi)| (t - lo).min(hi - t))
            .fold(f64::INFINITY, f64::min);
        Some(slack)
    }
}
