//! The coupled solve on a robot with guide pulleys (SPEC §7.3): the fixed point `τ ← T(τ)`
//! itself, accelerated by Anderson mixing ([`super::anderson`]), from the straight-cable
//! solution. The Newton lanes of the main solve ([`super::kkt`]) carry a cable's unknowns
//! `(H, V, L0)` from a fixed anchor; a cable over a pulley has more (the swivel and the wrap),
//! so it is solved here as a function of its own tension alone: its catenary leaves the
//! pulley's tangent point, which moves with `τ_i` ([`crate::cable::pulley::solve_tension`]),
//! and its column of `A_cat` is the pull direction at the platform end of that span.
//!
//! Each iteration: every cable for its current tension, the equilibrium residual, and the
//! tension method on the frozen `A_cat(τ)`; it stops when both the residual and the
//! fixed-point change `‖T(τ) − τ‖∞` are below the settings' tolerances. As in the main
//! solve, `tension_max_n` bounds each cable's larger end: the tension method runs on
//! platform-end upper bounds lowered by each cable's anchor-end excess at the current
//! catenaries ([`crate::sag::larger_end_excess`]; over a pulley the anchor end is the span's
//! at the tangent point, whose tension the wrap and the winch carry).

use nalgebra::{DMatrix, DVector, Vector3};

use super::anderson::Anderson;
use super::{CoupledOutcome, CoupledProblem, CoupledSettings, CoupledStatus};
use crate::cable::pulley::{self, PulleyCable, PulleySolution};
use crate::cable::{CablePlane, CableSolution, CableState, CableStatus};
use crate::sag::{equilibrium_residual, larger_end_excess};
use crate::tension::{TensionProblem, TensionSolution, TensionSolver, TensionStatus};
use crate::Robot;

/// Anderson depth of the iteration.
const ANDERSON_DEPTH: usize = 4;

/// Scratch of the fixed point over pulleys for one robot.
#[derive(Debug, Clone)]
pub(super) struct OverPulleys {
    structure: DMatrix<f64>,
    next: TensionSolution,
    anderson: Anderson,
    forces: Vec<Vector3<f64>>,
    pulleys: Vec<Option<PulleySolution>>,
    /// Platform-end upper bounds that keep the larger ends within `tension_max_n`, N.
    upper: Vec<f64>,
}

impl OverPulleys {
    pub(super) fn new(robot: &Robot) -> OverPulleys {
        let (n, m) = (robot.dof(), robot.cable_count());
        OverPulleys {
            structure: DMatrix::zeros(n, m),
            next: TensionSolution::new(m),
            anderson: Anderson::new(ANDERSON_DEPTH),
            forces: vec![Vector3::zeros(); m],
            pulleys: vec![None; m],
            upper: vec![0.0; m],
        }
    }

    /// The last solve's solution of cable `i` over its pulley.
    pub(super) fn pulley_solution(&self, i: usize) -> Option<&PulleySolution> {
        self.pulleys.get(i).and_then(|p| p.as_ref())
    }

    /// The coupled solve (see the module docs); the arguments are those of
    /// [`super::CoupledSolver::solve`]. Every cable and the tensions are this pose's on exit.
    pub(super) fn solve(
        &mut self,
        settings: &CoupledSettings,
        p: &CoupledProblem,
        tension: &mut TensionSolver,
        solution: &mut TensionSolution,
        cables: &mut [CableSolution],
    ) -> CoupledOutcome {
        let robot = p.robot;
        let m = robot.cable_count();
        let rows = robot.motion().rows();
        let mut outcome = CoupledOutcome {
            status: CoupledStatus::Infeasible,
            iterations: 0,
            residual_n: f64::NAN,
            tension_status: solution.status,
        };
        self.pulleys.iter_mut().for_each(|s| *s = None);
        // Nothing of an earlier pose may show in a row that fails.
        for (c, solver) in cables.iter_mut().zip(p.solvers) {
            *c = CableSolution::invalid(solver.model, CableStatus::InvalidInput);
        }
        if solution.status != TensionStatus::Feasible {
            return outcome;
        }
        self.anderson.reset();
        let mut tau = DVector::from_column_slice(&solution.tensions_n);
        let mut warm: Option<Vec<CableState>> = None;
        let up = CablePlane::up(robot.gravity_m_s2()).unwrap_or_else(Vector3::z);
        for it in 0..settings.max_iterations {
            outcome.iterations = it;
            // Catenaries at the current tensions → A_cat(τ).
            for i in 0..m {
                let (sol, plane) = match PulleyCable::of(&robot.cables()[i], &p.solvers[i], up) {
                    None => {
                        let (x, z) = (p.planes[i].x_m, p.planes[i].z_m);
                        let sol = match &warm {
                            Some(s) => p.solvers[i].solve_tension_warm(x, z, tau[i], &s[i]),
                            None => p.solvers[i].solve_tension(x, z, tau[i]),
                        };
                        (sol, p.planes[i])
                    }
                    Some(cable) => {
                        let point = &p.ik.platform_point_m[i];
                        let s =
                            pulley::solve_tension(&cable, point, tau[i], self.pulleys[i].as_ref());
                        self.pulleys[i] = Some(s);
                        (s.cable(), s.plane)
                    }
                };
                cables[i] = sol;
                if !sol.status.is_converged() {
                    outcome.status = CoupledStatus::CableFailure;
                    return outcome;
                }
                let Some(d) = plane.pull_direction(sol.h_n, sol.v_n) else {
                    outcome.status = CoupledStatus::CableFailure;
                    return outcome;
                };
                self.forces[i] = plane.force_on_platform(sol.h_n, sol.v_n);
                let mom = p.ik.rb[i].cross(&d);
                let col = [d.x, d.y, d.z, mom.x, mom.y, mom.z];
                for (r, &k) in rows.iter().enumerate() {
                    self.structure[(r, i)] = col[k];
                }
            }
            warm = Some(cables.iter().map(|c| c.state()).collect());
            outcome.residual_n = equilibrium_residual(robot, &p.ik.rb, &self.forces, p.w6);
            // T(τ): the tension method on the frozen A_cat(τ), the upper bounds lowered by
            // the anchor-end excesses.
            let tensions = tau.as_slice();
            let (lo, hi) = (p.tension_min_n, p.tension_max_n);
            larger_end_excess(lo, hi, tensions, cables, &mut self.upper);
            let problem = TensionProblem {
                structure: &self.structure,
                wrench: p.wrench,
                tension_min_n: lo,
                tension_max_n: &self.upper,
            };
            tension.solve_with_reference(&problem, (lo, hi), &mut self.next);
            outcome.tension_status = self.next.status;
            if self.next.status != TensionStatus::Feasible {
                outcome.status = CoupledStatus::Infeasible;
                solution.tensions_n.copy_from_slice(tau.as_slice());
                return outcome;
            }
            let t_next = DVector::from_column_slice(&self.next.tensions_n);
            let change = (&t_next - &tau).amax();
            if outcome.residual_n <= settings.tolerance_n
                && change <= settings.fixed_point_tolerance_n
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
                let lo = p.tension_min_n[i].max(1e-9 * p.tension_max_n[i].max(1.0));
                mixed[i] = mixed[i].clamp(lo, self.upper[i].max(lo));
            }
            tau = mixed;
        }
        outcome.status = CoupledStatus::MaxIterations;
        outcome.iterations = settings.max_iterations;
        solution.tensions_n.copy_from_slice(tau.as_slice());
        solution.residual_n = outcome.residual_n;
        outcome
    }
}
