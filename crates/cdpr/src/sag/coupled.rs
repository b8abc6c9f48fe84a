//! Coupled sag inverse kinematics (SPEC §3.4, Kozak et al. 2006 style).
//!
//! For a fixed pose the catenary of cable i — and so the unit direction `d_i(τ_i)` of its pull
//! on the platform — depends only on its own platform-end tension `τ_i`. The coupled problem
//! is a tension distribution with a tension-dependent structure matrix,
//! `A_cat(τ) τ + w = 0`, column i = `[d_i ; (R b_i) × d_i]`.
//!
//! **Which redundancy resolution is computed.** The solution is the fixed point
//! `τ* = T(τ*)`, where `T(τ)` is the chosen tension method (dsa: min Σ τ; qpa: min ½‖τ − τ_ref‖²;
//! cf/icf: their formulas) applied to the frozen matrix `A_cat(τ)` within the tension bounds.
//! So `τ*` is exactly what the method would pick if it knew the true cable directions at
//! `τ*`. It is found by iterating `τ ← T(τ)` from the straight-cable solution, accelerated by
//! Anderson mixing ([`super::anderson`]); it stops when both the equilibrium residual
//! `‖A_cat(τ) τ + w‖` and the fixed-point change `‖T(τ) − τ‖∞` are below tolerance.

use nalgebra::{DMatrix, DVector, Vector3, Vector6};

use super::anderson::Anderson;
use super::equilibrium_residual;
use crate::cable::{CablePlane, CableSolution, CableSolver, CableState};
use crate::tension::{TensionProblem, TensionSolution, TensionSolver, TensionStatus};
use crate::{Robot, StraightIk};

/// Settings of the coupled solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledSettings {
    /// Equilibrium residual target `‖A_cat(τ) τ + w‖`, N. Default `1e-9` (SPEC §3.4).
    pub tolerance_n: f64,
    /// Fixed-point change target `‖T(τ) − τ‖∞`, N. Default `1e-9`.
    pub fixed_point_tolerance_n: f64,
    /// Iteration cap (each iteration: m catenary solves and one tension solve). Default 100;
    /// Anderson-accelerated poses take 3–15.
    pub max_iterations: usize,
    /// Anderson depth (0: plain iteration). Default 4.
    pub anderson_depth: usize,
}

impl Default for CoupledSettings {
    fn default() -> Self {
        CoupledSettings {
            tolerance_n: 1e-9,
            fixed_point_tolerance_n: 1e-9,
            max_iterations: 100,
            anderson_depth: 4,
        }
    }
}

crate::named_enum! {
    /// Outcome of a coupled solve.
    pub enum CoupledStatus: "coupled status", success = Converged {
        /// Fixed point found within tolerance.
        Converged = "converged",
        /// The tension method has no solution within bounds (straight start or on the way).
        Infeasible = "infeasible",
        /// A cable's catenary could not be solved for its tension.
        CableFailure = "cable_failure",
        /// Iteration cap reached; the result is the last iterate.
        MaxIterations = "max_iterations",
    }
}

/// Summary of a coupled solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledOutcome {
    /// Status.
    pub status: CoupledStatus,
    /// Fixed-point iterations.
    pub iterations: usize,
    /// Final equilibrium residual `‖A_cat(τ) τ + w‖`, N.
    pub residual_n: f64,
    /// The tension method's status on the last solve.
    pub tension_status: TensionStatus,
}

/// One pose's coupled problem: the straight kinematics and cable planes of the pose, the
/// per-cable solvers, the wrench and the tension bounds.
#[derive(Debug, Clone, Copy)]
pub struct CoupledProblem<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// Straight IK at the pose (`R b_i`, platform points).
    pub ik: &'a StraightIk,
    /// Each cable's vertical plane at the pose.
    pub planes: &'a [CablePlane],
    /// Each cable's solver (the cable model).
    pub solvers: &'a [CableSolver],
    /// The full six-component external wrench `w`.
    pub w6: &'a Vector6<f64>,
    /// `w` on the motion pattern's rows (what the tension problem balances).
    pub wrench: &'a [f64],
    /// Lower tension bounds, N.
    pub tension_min_n: &'a [f64],
    /// Upper tension bounds, N.
    pub tension_max_n: &'a [f64],
}

/// Scratch of the coupled solve for one robot (reused across poses).
#[derive(Debug, Clone)]
pub struct CoupledSolver {
    settings: CoupledSettings,
    structure: DMatrix<f64>,
    next: TensionSolution,
    anderson: Anderson,
    forces: Vec<Vector3<f64>>,
}

impl CoupledSolver {
    /// Scratch for `robot`.
    pub fn new(robot: &Robot, settings: CoupledSettings) -> CoupledSolver {
        let (n, m) = (robot.dof(), robot.cable_count());
        CoupledSolver {
            settings,
            structure: DMatrix::zeros(n, m),
            next: TensionSolution::new(m),
            anderson: Anderson::new(settings.anderson_depth),
            forces: vec![Vector3::zeros(); m],
        }
    }

    /// Solves the coupled problem at the pose of `problem.ik` (already computed).
    /// `solution` holds the starting tensions on entry (status feasible; normally the
    /// straight-cable tension solution, or any tensions within the bounds, e.g. mid-range
    /// when the straight problem is infeasible) and the coupled tensions on exit; `cables`
    /// receives each cable's catenary at its final tension.
    pub fn solve(
        &mut self,
        problem: &CoupledProblem,
        tension: &mut TensionSolver,
        solution: &mut TensionSolution,
        cables: &mut [CableSolution],
    ) -> CoupledOutcome {
        let CoupledProblem {
            robot,
            ik,
            planes,
            solvers,
            w6,
            wrench: problem_wrench,
            tension_min_n: tmin,
            tension_max_n: tmax,
        } = *problem;
        let m = robot.cable_count();
        let rows = robot.motion().rows();
        let mut outcome = CoupledOutcome {
            status: CoupledStatus::Infeasible,
            iterations: 0,
            residual_n: f64::NAN,
            tension_status: solution.status,
        };
        if solution.status != TensionStatus::Feasible {
            return outcome;
        }
        self.anderson.reset();
        let mut tau = DVector::from_column_slice(&solution.tensions_n);
        let mut warm: Option<Vec<CableState>> = None;
        for it in 0..self.settings.max_iterations {
            outcome.iterations = it;
            // Catenaries at the current tensions → A_cat(τ).
            for i in 0..m {
                let (x, z) = (planes[i].x_m, planes[i].z_m);
                let sol = match &warm {
                    Some(s) => solvers[i].solve_tension_warm(x, z, tau[i], &s[i]),
                    None => solvers[i].solve_tension(x, z, tau[i]),
                };
                if !sol.status.is_converged() {
                    outcome.status = CoupledStatus::CableFailure;
                    return outcome;
                }
                let Some(d) = planes[i].pull_direction(sol.h_n, sol.v_n) else {
                    outcome.status = CoupledStatus::CableFailure;
                    return outcome;
                };
                self.forces[i] = planes[i].force_on_platform(sol.h_n, sol.v_n);
                let mom = ik.rb[i].cross(&d);
                let col = [d.x, d.y, d.z, mom.x, mom.y, mom.z];
                for (r, &k) in rows.iter().enumerate() {
                    self.structure[(r, i)] = col[k];
                }
                cables[i] = sol;
            }
            warm = Some(cables.iter().map(|c| c.state()).collect());
            outcome.residual_n = equilibrium_residual(robot, &ik.rb, &self.forces, w6);
            // T(τ): the tension method on the frozen A_cat(τ).
            let problem = TensionProblem {
                structure: &self.structure,
                wrench: problem_wrench,
                tension_min_n: tmin,
                tension_max_n: tmax,
            };
            tension.solve(&problem, &mut self.next);
            outcome.tension_status = self.next.status;
            if self.next.status != TensionStatus::Feasible {
                outcome.status = CoupledStatus::Infeasible;
                return outcome;
            }
            let t_next = DVector::from_column_slice(&self.next.tensions_n);
            let change = (&t_next - &tau).amax();
            if outcome.residual_n <= self.settings.tolerance_n
                && change <= self.settings.fixed_point_tolerance_n
            {
                outcome.status = CoupledStatus::Converged;
                solution.status = TensionStatus::Feasible;
                solution.tensions_n.copy_from_slice(tau.as_slice());
                solution.residual_n = outcome.residual_n;
                solution.objective = self.next.objective;
                solution.iterations = it;
                return outcome;
            }
            let mut mixed = self.anderson.step(&tau, &t_next);
            for i in 0..m {
                // Stay inside the bounds (and positive) so every catenary exists.
                let lo = tmin[i].max(1e-9 * tmax[i].max(1.0));
                mixed[i] = mixed[i].clamp(lo, tmax[i]);
            }
            tau = mixed;
        }
        outcome.status = CoupledStatus::MaxIterations;
        outcome.iterations = self.settings.max_iterations;
        solution.tensions_n.copy_from_slice(tau.as_slice());
        solution.residual_n = outcome.residual_n;
        outcome
    }
}
