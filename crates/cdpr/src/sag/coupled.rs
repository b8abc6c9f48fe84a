//! Coupled sag inverse kinematics (SPEC §3.4, Kozak et al. 2006 style).
//!
//! For a fixed pose the catenary of cable i — and so the unit direction `d_i(τ_i)` of its pull
//! on the platform — depends only on its own platform-end tension `τ_i`. The coupled problem
//! is a tension distribution with a tension-dependent structure matrix,
//! `A_cat(τ) τ + w = 0`, column i = `[d_i ; (R b_i) × d_i]`.
//!
//! **Which redundancy resolution is computed.** The fixed point `τ* = T(τ*)`, where `T(τ)` is
//! the chosen tension method (dsa: min Σ τ; qpa: min ½‖τ − τ_ref‖²; cf/icf: their formulas)
//! applied to the frozen matrix `A_cat(τ)` within the tension bounds: the tensions the method
//! would pick if it knew the true cable directions at `τ*`. The bounds are those of the robot
//! with one addition: a cable's upper bound limits the larger of its two end tensions (for a
//! cable hanging from a high anchor, the anchor end, which carries the cable's weight; SPEC
//! §1), its lower bound the platform-end tension.
//!
//! **How it is found.** The fixed point satisfies the optimality conditions of the frozen
//! problem, which for a given active set (the cables at a bound; for dsa the basis) are
//! smooth equations in the cables' unknowns `(H_i, V_i, L0_i)`: end points, equilibrium,
//! bounds, and for qpa/cf/icf `τ_F = τ_ref,F + A_cat,Fᵀ λ`. Newton's method solves them with
//! the analytic catenary Jacobians (`kkt.rs`), starting from the straight-cable
//! solution's active set (and, for qpa, its multipliers) and the cables' physical initial
//! guesses at its tensions, whose end points are corrected once where the sag is small
//! (`w L0/τ ≤ 0.12`): from a 1 % change of direction 2–5 steps reach 1e-12 N. At
//! convergence the active set is checked with the method's own optimality test (qpa: bound
//! multipliers; dsa: reduced costs; cf: the bounds; icf: its clamping, by running it); if it
//! fails, the method on `A_cat` at the new point gives the next active set and Newton
//! continues. When the frozen problem has no solution within the bounds at the current
//! point (a start from straight tensions at `τ_min` whose sag is large, or a pose whose
//! straight problem is infeasible: the solve then starts from mid-range tensions), a
//! feasibility phase first finds tensions that balance the platform with the true
//! catenaries — the method's problem on the linearised equilibrium
//! `Σ_i ∂f_i/∂τ_i (τ_i − τ_i⁰) = −E(τ⁰)`, repeated — after which the frozen problem is
//! feasible by construction. The solve stops when the equilibrium residual
//! is below [`CoupledSettings::tolerance_n`], the active-set conditions below
//! [`CoupledSettings::fixed_point_tolerance_n`] and each cable's end point within its
//! solver's tolerance.

use nalgebra::{DMatrix, Vector3, Vector6};

use super::equilibrium_residual;
use super::extrapolate::HISTORY;
mod anderson;
mod fixed_point;
mod kkt;
mod over_pulleys;

use crate::cable::pulley::PulleySolution;
use crate::cable::{CablePlane, CableSolution, CableSolver, CableState};
use crate::tension::{
    TensionMethod, TensionProblem, TensionReference, TensionSettings, TensionSolution,
    TensionSolver, TensionStatus, VarState,
};
use crate::{Robot, StraightIk};
use kkt::{equilibrium, optimal, Kind, Lane, Residuals, System, Vect, NMAX};

/// The largest `w L0/τ` of a cold start's cables for which the start's end points are
/// corrected first ([`CoupledSolver::correct_end_points`]). Measured: on `tho8` (bench
/// poses ≤ 0.07) the correction saves the third Newton step of a cold solve; on `large16`
/// (≥ 0.13) the tension's own nonlinearity needs the three steps anyway, and the correction
/// would only add a cable evaluation.
const END_POINT_CORRECTION_SAG: f64 = 0.12;

/// Settings of the coupled solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledSettings {
    /// Equilibrium residual target `‖A_cat(τ) τ + w‖`, N. Default `1e-9` (SPEC §3.4).
    pub tolerance_n: f64,
    /// Target for the active-set conditions (a bounded end tension minus its bound; for
    /// qpa/cf/icf `τ_i − τ_ref,i − c_iᵀλ` of a free cable), N. Default `1e-9`.
    pub fixed_point_tolerance_n: f64,
    /// Cap on Newton steps (each: one evaluation of every cable and one small solve),
    /// feasibility-phase steps included. Default 100; poses take 3–8.
    pub max_iterations: usize,
    /// Cap on plain fixed-point steps `τ ← T(τ)` (each: a tension solve and a given-tension
    /// solve per cable), taken only where Newton on the current active set fails or its
    /// solution is not optimal. Default 400; most poses take none.
    pub max_fixed_point_steps: usize,
}

impl Default for CoupledSettings {
    fn default() -> Self {
        CoupledSettings {
            tolerance_n: 1e-9,
            fixed_point_tolerance_n: 1e-9,
            max_iterations: 100,
            max_fixed_point_steps: 400,
        }
    }
}

crate::named_enum! {
    /// Outcome of a coupled solve.
    pub enum CoupledStatus: "coupled status", success = Converged {
        /// Fixed point found within tolerance.
        Converged = "converged",
        /// The tension method has no solution within bounds (no tensions within the bounds
        /// balance the platform with the catenaries' pulls, as far as the solve can tell).
        Infeasible = "infeasible",
        /// A cable has no catenary on the way (e.g. a tension too small to hold it over its
        /// span, or a folded vertical cable), or the Newton iteration could not proceed.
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
    /// Newton iterations (feasibility phase included).
    pub iterations: usize,
    /// Final equilibrium residual `‖A_cat(τ) τ + w‖`, N.
    pub residual_n: f64,
    /// The tension method's status on its last solve (feasible if it was not needed).
    pub tension_status: TensionStatus,
}

/// One pose's coupled problem: the pose's straight kinematics and cable planes, the cables,
/// the load and the bounds.
#[derive(Debug, Clone, Copy)]
pub struct CoupledProblem<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// Straight kinematics at the pose (`R b_i`).
    pub ik: &'a StraightIk,
    /// Each cable's plane at the pose.
    pub planes: &'a [CablePlane],
    /// Each cable's model and parameters.
    pub solvers: &'a [CableSolver],
    /// The full six-component external wrench `w`.
    pub w6: &'a Vector6<f64>,
    /// `w` reduced to the motion pattern's rows.
    pub wrench: &'a [f64],
    /// Lower bounds (platform-end tension), N.
    pub tension_min_n: &'a [f64],
    /// Upper bounds (larger end tension), N.
    pub tension_max_n: &'a [f64],
}

/// The per-pose constants of a solve ([`CoupledSolver::set_up`]).
struct Frame {
    kind: Kind,
    /// The wrench, pattern rows, zero past `n`.
    wrench: Vect,
    n: usize,
    /// Force scale of the merit, N.
    scale: f64,
    /// Primal tolerance of the optimality test, N.
    tol_p: f64,
}

/// How a Newton run on one active set ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Run {
    Converged,
    Failed,
    Cap,
}

/// One converged pose as a warm start keeps it.
#[derive(Debug, Clone, Default)]
struct Converged {
    /// The cables, the active set, the multipliers and the cables' end points.
    states: Vec<CableState>,
    active: Vec<VarState>,
    lambda: Vect,
    ends: Vec<(f64, f64)>,
    /// The distance of `ends` from the next older pose's (when it was stored).
    step: f64,
}

/// What a warm start keeps: the last converged poses, newest first (up to [`HISTORY`], all
/// on one active set). Along a trajectory the solution moves smoothly with the cables' end
/// points, so it is extrapolated from them to the next pose's end points (a cubic through
/// the last four: from a start that close, one Newton step converges).
#[derive(Debug, Clone, Default)]
struct WarmStart {
    /// Newest first; the first `count` are on one active set (their buffers are reused).
    poses: [Converged; HISTORY],
    count: usize,
}

impl WarmStart {
    /// Records a converged pose; the history keeps only poses on its active set.
    fn push(&mut self, lanes: &[Lane], active: &[VarState], lambda: &Vect) {
        self.poses.rotate_right(1);
        let step = if self.count > 0 && self.poses[1].ends.len() == lanes.len() {
            let ends = lanes.iter().zip(&self.poses[1].ends);
            super::extrapolate::distance(ends.map(|(l, e)| ([l.end.0, l.end.1], [e.0, e.1])))
        } else {
            f64::NAN
        };
        let entry = &mut self.poses[0];
        entry.step = step;
        entry.states.clear();
        entry.states.extend(lanes.iter().map(|l| l.state));
        entry.active.clear();
        entry.active.extend_from_slice(active);
        entry.lambda = *lambda;
        entry.ends.clear();
        entry.ends.extend(lanes.iter().map(|l| l.end));
        let older = self.count.min(HISTORY - 1);
        self.count = 1
            + (1..=older)
                .take_while(|&j| self.poses[j].active == self.poses[0].active)
                .count();
    }

    /// Lagrange weights of the stored poses for the lanes' end points
    /// ([`super::extrapolate::weights`]).
    fn weights(&self, lanes: &[Lane]) -> [f64; HISTORY] {
        if self.count < 2 {
            return [1.0, 0.0, 0.0, 0.0];
        }
        let [p1, p2, ..] = &self.poses;
        let coordinates = lanes.iter().zip(&p1.ends).zip(&p2.ends);
        let (t, d1) = super::extrapolate::along(
            coordinates.map(|((l, p), q)| ([l.end.0, l.end.1], [p.0, p.1], [q.0, q.1])),
        );
        // `d₁` and, before it, the steps the older poses stored.
        let mut steps = [d1; HISTORY - 1];
        for (s, older) in steps.iter_mut().zip(&self.poses).skip(1) {
            *s = older.step;
        }
        super::extrapolate::weights(t, &steps[..self.count - 1])
    }

    /// The start for `lanes`: the stored poses' cables and multipliers by
    /// [`WarmStart::weights`]; the active set is the last pose's.
    fn predict(&self, lanes: &mut [Lane], lambda: &mut Vect) {
        let w = self.weights(lanes);
        let used = &self.poses[..self.count];
        for (k, lane) in lanes.iter_mut().enumerate() {
            let mut s = CableState {
                h_n: 0.0,
                v_n: 0.0,
                length_m: 0.0,
            };
            for (c, wj) in used.iter().zip(w) {
                s.h_n += wj * c.states[k].h_n;
                s.v_n += wj * c.states[k].v_n;
                s.length_m += wj * c.states[k].length_m;
            }
            lane.state = s;
        }
        *lambda = [0.0; NMAX];
        for (c, wj) in used.iter().zip(w) {
            for (l, cl) in lambda.iter_mut().zip(&c.lambda) {
                *l += wj * cl;
            }
        }
    }
}

/// Scratch of the coupled solve for one robot (reused across poses).
#[derive(Debug, Clone)]
pub struct CoupledSolver {
    settings: CoupledSettings,
    warm_start: bool,
    lanes: Vec<Lane>,
    saved: Vec<CableState>,
    origin: Vec<CableState>,
    states: Vec<VarState>,
    delta_tau: Vec<f64>,
    pivots: Vec<f64>,
    lambda: Vect,
    reference: Vec<f64>,
    upper: Vec<f64>,
    start: Vec<f64>,
    target: Vec<f64>,
    rhs: Vec<f64>,
    structure: DMatrix<f64>,
    next: TensionSolution,
    forces: Vec<Vector3<f64>>,
    /// The last converged poses (warm starts).
    warm: WarmStart,
    iterations: usize,
    /// A robot with guide pulleys: the fixed point over the pulleys instead of Newton.
    over_pulleys: Option<over_pulleys::OverPulleys>,
}

impl CoupledSolver {
    /// Scratch for `robot`.
    pub fn new(robot: &Robot, settings: CoupledSettings) -> CoupledSolver {
        let (n, m) = (robot.dof(), robot.cable_count());
        CoupledSolver {
            settings,
            warm_start: false,
            lanes: vec![Lane::default(); m],
            saved: Vec::with_capacity(m),
            origin: Vec::with_capacity(m),
            states: vec![VarState::Basic; m],
            delta_tau: vec![0.0; m],
            pivots: vec![0.0; m],
            lambda: [0.0; NMAX],
            reference: vec![0.0; m],
            upper: vec![0.0; m],
            start: vec![0.0; m],
            target: vec![0.0; m],
            rhs: vec![0.0; n],
            structure: DMatrix::zeros(n, m),
            next: TensionSolution::new(m),
            forces: vec![Vector3::zeros(); m],
            warm: WarmStart::default(),
            iterations: 0,
            over_pulleys: robot
                .has_pulleys()
                .then(|| over_pulleys::OverPulleys::new(robot)),
        }
    }

    /// The last solve's solution of cable `i` over its pulley (`None` for a cable without
    /// one, or before it was solved).
    pub fn pulley_solution(&self, i: usize) -> Option<&PulleySolution> {
        self.over_pulleys.as_ref()?.pulley_solution(i)
    }

    /// Keeps each converged pose's cables and active set for [`CoupledSolver::solve_warm`]
    /// (along a trajectory: 1–2 Newton steps, no straight-cable tension solve). Off by
    /// default, so that a pose's result does not depend on the poses solved before it.
    pub fn with_warm_start(mut self, on: bool) -> CoupledSolver {
        self.warm_start = on;
        self
    }

    /// Forgets the previous pose (the next warm-started solve starts cold).
    pub fn reset_warm_start(&mut self) {
        self.warm.count = 0;
    }

    /// Solves the coupled problem cold (the warm start, if any, is forgotten). `solution`
    /// holds the straight-cable tension solution of the pose on entry (`tension` having just
    /// produced it: its active set is the start; if it is infeasible the solve starts from
    /// mid-range tensions; singular or invalid input gives [`CoupledStatus::Infeasible`])
    /// and the coupled tensions on exit; `cables` receives each cable's catenary at its
    /// final tension. On every exit all of `cables` and the tensions are this pose's (the
    /// last iterate when not converged), never a previous pose's.
    pub fn solve(
        &mut self,
        p: &CoupledProblem,
        tension: &mut TensionSolver,
        solution: &mut TensionSolution,
        cables: &mut [CableSolution],
    ) -> CoupledOutcome {
        if let Some(over) = &mut self.over_pulleys {
            return over.solve(&self.settings, p, tension, solution, cables);
        }
        let (lo, hi) = (p.tension_min_n, p.tension_max_n);
        let mut outcome = CoupledOutcome {
            status: CoupledStatus::Infeasible,
            iterations: 0,
            residual_n: f64::NAN,
            tension_status: solution.status,
        };
        let settings = tension.settings().clone();
        let Frame {
            kind,
            wrench,
            n,
            scale,
            tol_p,
        } = self.set_up(p, &settings);

        let straight_ok = solution.status == TensionStatus::Feasible;
        if matches!(
            solution.status,
            TensionStatus::Singular | TensionStatus::InvalidInput
        ) {
            return self.fail(p, outcome, CoupledStatus::Infeasible, solution, cables);
        }
        if self.lanes.iter().all(|l| l.is_massless()) {
            return self.massless(p, outcome, solution, cables);
        }

        // Start: the straight solution, else mid-range.
        self.warm.count = 0;
        self.cold_start(p, solution, tension, straight_ok);
        let mut phase_one = !straight_ok;
        if !self.evaluate_all() {
            return self.fail(p, outcome, CoupledStatus::CableFailure, solution, cables);
        }
        if straight_ok {
            self.correct_end_points();
        }
        // Plain fixed-point steps taken, steps since the active set last changed, and how
        // many stable steps Newton waits for after a failure.
        let (mut plain, mut stable, mut wait) = (0, 0, 0);
        let mut semismooth = true;
        let mut newton_due = true;
        loop {
            if phase_one {
                let status = self.feasibility_phase(p, tension, &wrench, scale);
                outcome.tension_status = self.next.status;
                if status != CoupledStatus::Converged {
                    return self.fail(p, outcome, status, solution, cables);
                }
                if self.frozen_solve(p, tension) != TensionStatus::Feasible {
                    outcome.tension_status = self.next.status;
                    return self.fail(p, outcome, CoupledStatus::Infeasible, solution, cables);
                }
                self.states.copy_from_slice(tension.active_set());
                self.lambda = [0.0; NMAX];
                phase_one = false;
                newton_due = true;
            }
            if newton_due {
                newton_due = false;
                match self.newton(kind, lo, hi, &wrench, n, scale) {
                    Run::Cap => {
                        return self.fail(
                            p,
                            outcome,
                            CoupledStatus::MaxIterations,
                            solution,
                            cables,
                        )
                    }
                    // No solution of this active set's equations from here (the fixed point
                    // has another one, or is too far): fixed-point steps until the method's
                    // active set has settled.
                    Run::Failed => wait = (2 * wait).max(2),
                    Run::Converged => {
                        let ok = self.optimal(kind, lo, hi, &wrench, n, tol_p);
                        match settings.method {
                            TensionMethod::Dsa | TensionMethod::Qpa if ok => {
                                return self.finish(p, outcome, kind, solution, cables)
                            }
                            TensionMethod::ClosedForm => {
                                // cf has no active set: its fixed point is within the bounds or
                                // there is none.
                                let status = if ok {
                                    return self.finish(p, outcome, kind, solution, cables);
                                } else {
                                    CoupledStatus::Infeasible
                                };
                                return self.fail(p, outcome, status, solution, cables);
                            }
                            // Not the fixed point: back to where Newton started, and the
                            // fixed-point steps from there find the next active set (a
                            // Newton solution on the wrong active set can lie where they
                            // cycle). Newton waits for T's active set to settle.
                            _ => {
                                self.restore_origin();
                                wait = if wait == 0 { 1 } else { 2 * wait };
                            }
                        }
                    }
                }
            }
            // A fixed-point step from T(τ): the method on the frozen problem here. The
            // semismooth steps first; if they have not converged after a quarter of the
            // budget (a local minimum of ‖τ − T(τ)‖, or a cycle between two active sets),
            // the plain iteration from the cold start, as robust as the iteration itself.
            if plain >= self.settings.max_fixed_point_steps {
                return self.fail(p, outcome, CoupledStatus::MaxIterations, solution, cables);
            }
            if semismooth && plain >= self.settings.max_fixed_point_steps / 4 {
                semismooth = false;
                self.cold_start(p, solution, tension, straight_ok);
                phase_one = !straight_ok;
                (stable, wait) = (0, 3);
                if !self.evaluate_all() {
                    return self.fail(p, outcome, CoupledStatus::CableFailure, solution, cables);
                }
                if phase_one {
                    continue;
                }
            }
            plain += 1;
            let status = self.frozen_solve(p, tension);
            outcome.tension_status = status;
            if status != TensionStatus::Feasible {
                phase_one = true;
                continue;
            }
            let same = tension.active_set() == self.states.as_slice();
            if self.fixed_point_change() <= self.settings.fixed_point_tolerance_n
                && self.balanced(&wrench, n)
            {
                // The plain iteration's own stopping rule: τ = T(τ), equilibrium holds.
                self.states.copy_from_slice(tension.active_set());
                return self.finish(p, outcome, kind, solution, cables);
            }
            self.states.copy_from_slice(tension.active_set());
            if !self.fixed_point_step(p, tension, kind, semismooth) {
                return self.fail(p, outcome, CoupledStatus::CableFailure, solution, cables);
            }
            stable = if same { stable + 1 } else { 0 };
            if stable >= wait {
                self.lambda = [0.0; NMAX];
                newton_due = true;
            }
        }
    }

    /// Per pose: the lanes' geometry, the method's reference tensions and the solve's scales.
    fn set_up(&mut self, p: &CoupledProblem, settings: &TensionSettings) -> Frame {
        let m = p.robot.cable_count();
        let n = p.robot.dof();
        let rows = p.robot.motion().rows();
        let rows = (rows != [0, 1, 2, 3, 4, 5]).then_some(rows);
        let (lo, hi) = (p.tension_min_n, p.tension_max_n);
        self.iterations = 0;
        for k in 0..m {
            self.lanes[k].set_geometry(&p.planes[k], &p.ik.rb[k], rows, &p.solvers[k]);
        }
        match (settings.method, &settings.reference) {
            (TensionMethod::Qpa, TensionReference::Min) => self.reference.copy_from_slice(lo),
            (TensionMethod::Qpa, TensionReference::Given(v)) if v.len() == m => {
                self.reference.copy_from_slice(v)
            }
            _ => {
                for k in 0..m {
                    self.reference[k] = 0.5 * (lo[k] + hi[k]);
                }
            }
        }
        let kind = match settings.method {
            TensionMethod::Dsa => Kind::Vertex,
            _ => Kind::MinNorm,
        };
        let mut wrench = [0.0; NMAX];
        wrench[..n].copy_from_slice(&p.wrench[..n]);
        let b_max = abs_max(p.wrench);
        let r_max = abs_max(&self.reference);
        let bound_max = abs_max(lo).max(abs_max(hi));
        let scale = 1.0 + bound_max.max(b_max);
        let tol_p = 1e-10
            * if kind == Kind::MinNorm {
                scale.max(1.0 + r_max)
            } else {
                scale
            };
        Frame {
            kind,
            wrench,
            n,
            scale,
            tol_p,
        }
    }

    /// Whether [`CoupledSolver::solve_warm`] has a previous pose to start from.
    pub fn has_warm_start(&self) -> bool {
        self.warm_start && self.warm.count > 0 && self.over_pulleys.is_none()
    }

    /// The warm-started solve along a trajectory: Newton on the last converged pose's active
    /// set from its cables and multipliers extrapolated along the trajectory (the last
    /// three poses' solutions, a quadratic in the cables' end points), so that a pose next
    /// to the previous one takes 1–2 Newton steps. It needs neither the
    /// straight-cable tension solution nor `tension` beyond its settings. `Some` when it
    /// converged to the fixed point (same tolerances and optimality test as
    /// [`CoupledSolver::solve`]; `solution` and `cables` then hold this pose's result);
    /// `None` otherwise, `solution` and `cables` untouched and the warm start forgotten: the
    /// caller solves the pose cold with [`CoupledSolver::solve`].
    pub fn solve_warm(
        &mut self,
        p: &CoupledProblem,
        settings: &TensionSettings,
        solution: &mut TensionSolution,
        cables: &mut [CableSolution],
    ) -> Option<CoupledOutcome> {
        if !self.has_warm_start() {
            return None;
        }
        let m = p.robot.cable_count();
        if self.warm.poses[0].states.len() != m {
            self.warm.count = 0;
            return None;
        }
        let Frame {
            kind,
            wrench,
            n,
            scale,
            tol_p,
        } = self.set_up(p, settings);
        if self.lanes.iter().all(|l| l.is_massless()) {
            return None;
        }
        self.warm.predict(&mut self.lanes, &mut self.lambda);
        self.states.copy_from_slice(&self.warm.poses[0].active);
        let (lo, hi) = (p.tension_min_n, p.tension_max_n);
        let converged = self.evaluate_all()
            && self.newton(kind, lo, hi, &wrench, n, scale) == Run::Converged
            && self.optimal(kind, lo, hi, &wrench, n, tol_p);
        if !converged || settings.method == TensionMethod::ImprovedClosedForm {
            self.warm.count = 0;
            return None;
        }
        let outcome = CoupledOutcome {
            status: CoupledStatus::Infeasible,
            iterations: 0,
            residual_n: f64::NAN,
            tension_status: TensionStatus::Feasible,
        };
        let out = self.finish(p, outcome, kind, solution, cables);
        (out.status == CoupledStatus::Converged).then_some(out)
    }

    /// Cold start: the straight solution's tensions and active set, or mid-range tensions.
    fn cold_start(
        &mut self,
        p: &CoupledProblem,
        solution: &TensionSolution,
        tension: &TensionSolver,
        straight_ok: bool,
    ) {
        let m = self.lanes.len();
        if straight_ok {
            self.start.copy_from_slice(&solution.tensions_n);
            self.states.copy_from_slice(tension.active_set());
        } else {
            for k in 0..m {
                self.start[k] = 0.5 * (p.tension_min_n[k] + p.tension_max_n[k]);
            }
            self.states.fill(VarState::Basic);
        }
        // qpa: the straight optimum's multipliers (the free cables' conditions then start
        // off by the sag's turn of the columns only, not by `c_kᵀλ`).
        self.lambda = [0.0; NMAX];
        if let (true, Some(lambda)) = (straight_ok, tension.multipliers()) {
            self.lambda[..lambda.len()].copy_from_slice(lambda);
        }
        for k in 0..m {
            let lane = &mut self.lanes[k];
            let tau = self.start[k].max(1e-9 * p.tension_max_n[k].max(1.0));
            lane.state = p.solvers[k].cold_start_state(lane.end.0, lane.end.1, tau);
        }
    }

    /// One Newton correction of every cable's end point at its start tension (`s += a`), for
    /// cables of small sag (`w L0/τ ≤` [`END_POINT_CORRECTION_SAG`] for all): the start
    /// state (parabolic or inextensible) misses its end point by up to ~1e-4 of the chord,
    /// which costs the coupled Newton a third step where the tension's own nonlinearity
    /// would let two suffice. Kept only if every cable evaluates and the largest end-point
    /// residual falls; else the start is restored.
    fn correct_end_points(&mut self) {
        // (`max` skips a NaN ratio; the end-point test below still guards such a cable.)
        let sag = self.lanes.iter().fold(0.0_f64, |a, l| a.max(l.sag_ratio()));
        if sag > END_POINT_CORRECTION_SAG {
            return;
        }
        let before = self
            .lanes
            .iter()
            .fold(0.0_f64, |a, l| a.max(l.end_residual));
        self.saved.clear();
        self.saved.extend(self.lanes.iter().map(|l| l.state));
        for (lane, from) in self.lanes.iter_mut().zip(&self.saved) {
            lane.set_step(0.0);
            lane.advance(from, 1.0);
        }
        if self.evaluate_all()
            && self
                .lanes
                .iter()
                .fold(0.0_f64, |a, l| a.max(l.end_residual))
                < before
        {
            return;
        }
        for (lane, s) in self.lanes.iter_mut().zip(&self.saved) {
            lane.state = *s;
            lane.evaluate();
        }
    }

    fn evaluate_all(&mut self) -> bool {
        self.lanes.iter_mut().all(|l| l.evaluate())
    }

    /// Whether the converged lanes are the tension method's optimum on this active set
    /// (primal feasibility to `tol_p`, dual to 1e-11; [`optimal`]).
    fn optimal(&self, kind: Kind, lo: &[f64], hi: &[f64], w: &Vect, n: usize, tol_p: f64) -> bool {
        let sys = System {
            kind,
            states: &self.states,
            lo,
            hi,
            reference: &self.reference,
            wrench: w,
            n,
        };
        optimal(&sys, &self.lanes, &self.lambda, tol_p, 1e-11)
    }

    /// Newton on the current active set from the evaluated and linearised lanes. On
    /// [`Run::Converged`] the lanes are evaluated at the solution but not linearised there
    /// (nothing reads the linearisation of a converged point; a caller that steps on from it
    /// evaluates again).
    fn newton(&mut self, kind: Kind, lo: &[f64], hi: &[f64], w: &Vect, n: usize, f: f64) -> Run {
        let cable_tol = 1e-13;
        let sys = System {
            kind,
            states: &self.states,
            lo,
            hi,
            reference: &self.reference,
            wrench: w,
            n,
        };
        // A failed run leaves the lanes where it started: its iterates may have wandered.
        self.origin.clear();
        self.origin.extend(self.lanes.iter().map(|l| l.state));
        let mut res = sys.residuals(&mut self.lanes, &self.lambda);
        // Steps that did not halve the merit in a row: Newton has lost its quadratic
        // convergence (no solution of these equations nearby).
        let mut slow = 0;
        loop {
            if converged(&res, &self.settings, cable_tol) {
                return Run::Converged;
            }
            if self.iterations >= self.settings.max_iterations {
                return Run::Cap;
            }
            let mut dl = [0.0; NMAX];
            if !sys.step(
                &self.lanes,
                &res.e,
                &mut self.delta_tau,
                &mut dl,
                &mut self.pivots,
            ) {
                self.restore_origin();
                return Run::Failed;
            }
            self.iterations += 1;
            let merit = res.merit(f);
            self.saved.clear();
            self.saved.extend(self.lanes.iter().map(|l| l.state));
            // The Newton direction, fixed for the line search (a trial's linearisation, where
            // one is made, is the next step's).
            for (lane, &d) in self.lanes.iter_mut().zip(&self.delta_tau) {
                lane.set_step(d);
            }
            let mut alpha = 1.0;
            let mut accepted = None;
            for _ in 0..12 {
                for (k, lane) in self.lanes.iter_mut().enumerate() {
                    lane.advance(&self.saved[k], alpha);
                }
                // The trial's linearisation only where Newton steps on from it: a converged
                // point needs none.
                if self.lanes.iter_mut().all(|l| l.evaluate_point()) {
                    let mut lambda = self.lambda;
                    for i in 0..NMAX {
                        lambda[i] += alpha * dl[i];
                    }
                    let r = sys.residuals(&mut self.lanes, &lambda);
                    if converged(&r, &self.settings, cable_tol)
                        || (r.merit(f) < merit && self.lanes.iter_mut().all(|l| l.linearise()))
                    {
                        accepted = Some((r, lambda));
                        break;
                    }
                }
                alpha *= 0.5;
            }
            let Some((r, lambda)) = accepted else {
                self.restore_origin();
                return Run::Failed;
            };
            slow = if r.merit(f) > 0.5 * merit {
                slow + 1
            } else {
                0
            };
            res = r;
            self.lambda = lambda;
            if slow >= 4 {
                self.restore_origin();
                return Run::Failed;
            }
        }
    }

    /// The tensions and active set the method picks on the frozen problem at the lanes'
    /// current catenaries (upper bounds tightened by each cable's anchor-end excess).
    fn frozen_solve(&mut self, p: &CoupledProblem, tension: &mut TensionSolver) -> TensionStatus {
        let n = p.robot.dof();
        for (k, lane) in self.lanes.iter().enumerate() {
            for i in 0..n {
                self.structure[(i, k)] = lane.col[i];
            }
        }
        self.set_upper(p);
        let problem = TensionProblem {
            structure: &self.structure,
            wrench: p.wrench,
            tension_min_n: p.tension_min_n,
            tension_max_n: &self.upper,
        };
        let refs = (p.tension_min_n, p.tension_max_n);
        tension.solve_with_reference(&problem, refs, &mut self.next);
        self.next.status
    }

    /// Platform-end upper bounds that keep the larger end within `tension_max_n`.
    fn set_upper(&mut self, p: &CoupledProblem) {
        for (k, lane) in self.lanes.iter().enumerate() {
            let excess = (lane.tau_a - lane.tau).max(0.0);
            self.upper[k] = (p.tension_max_n[k] - excess).max(p.tension_min_n[k]);
        }
    }

    /// Puts the lanes back where the last Newton run started.
    fn restore_origin(&mut self) {
        for (lane, s) in self.lanes.iter_mut().zip(&self.origin) {
            lane.state = *s;
            lane.evaluate();
        }
    }

    /// Whether the lanes balance the platform and meet their end points (to the solve's
    /// tolerances).
    fn balanced(&self, w: &Vect, n: usize) -> bool {
        let e = equilibrium(&self.lanes, w);
        let eq = (0..n).map(|i| e[i] * e[i]).sum::<f64>().sqrt();
        eq <= self.settings.tolerance_n && self.lanes.iter().all(|l| l.end_residual <= 1e-13)
    }

    /// `‖T(τ) − τ‖∞` of the last frozen solve.
    fn fixed_point_change(&self) -> f64 {
        self.lanes
            .iter()
            .zip(&self.next.tensions_n)
            .fold(0.0, |a, (l, t)| a.max((l.tau - t).abs()))
    }

    /// Steps on the linearised equilibrium with the tension method's problem
    /// (`Σ_k g̃_k τ'_k = Σ_k g̃_k τ_k − E − Σ_k G_k a_k`, within the bounds) until the lanes
    /// balance the platform: [`CoupledStatus::Converged`] then, else why not.
    fn feasibility_phase(
        &mut self,
        p: &CoupledProblem,
        tension: &mut TensionSolver,
        w: &Vect,
        f: f64,
    ) -> CoupledStatus {
        let n = p.robot.dof();
        let cable_tol = 1e-13;
        let mut first = true;
        loop {
            let e = equilibrium(&self.lanes, w);
            let eq = (0..n).map(|i| e[i] * e[i]).sum::<f64>().sqrt();
            let end = self
                .lanes
                .iter()
                .fold(0.0_f64, |a, l| a.max(l.end_residual));
            // Done as soon as the frozen problem has a solution here (the caller's next
            // step), at the latest once the lanes balance the platform.
            let balanced = eq <= self.settings.tolerance_n && end <= cable_tol;
            if balanced || (!first && self.frozen_solve(p, tension) == TensionStatus::Feasible) {
                return CoupledStatus::Converged;
            }
            first = false;
            if self.iterations >= self.settings.max_iterations {
                return CoupledStatus::MaxIterations;
            }
            self.iterations += 1;
            self.rhs[..n].copy_from_slice(&e[..n]);
            for (k, lane) in self.lanes.iter().enumerate() {
                for i in 0..n {
                    self.structure[(i, k)] = lane.gt[i];
                    self.rhs[i] += lane.ga[i] - lane.gt[i] * lane.tau;
                }
            }
            self.set_upper(p);
            let problem = TensionProblem {
                structure: &self.structure,
                wrench: &self.rhs,
                tension_min_n: p.tension_min_n,
                tension_max_n: &self.upper,
            };
            let refs = (p.tension_min_n, p.tension_max_n);
            tension.solve_with_reference(&problem, refs, &mut self.next);
            if self.next.status != TensionStatus::Feasible {
                return CoupledStatus::Infeasible;
            }
            self.saved.clear();
            self.saved.extend(self.lanes.iter().map(|l| l.state));
            let merit = eq / f + end;
            // The direction at this point's linearisation, fixed for the line search (a
            // trial is linearised only once accepted: the next step's).
            for (k, lane) in self.lanes.iter_mut().enumerate() {
                lane.set_step(self.next.tensions_n[k] - lane_tau(&self.saved[k]));
            }
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..12 {
                for (k, lane) in self.lanes.iter_mut().enumerate() {
                    lane.advance(&self.saved[k], alpha);
                }
                if self.lanes.iter_mut().all(|l| l.evaluate_point()) {
                    let e = equilibrium(&self.lanes, w);
                    let eq = (0..n).map(|i| e[i] * e[i]).sum::<f64>().sqrt();
                    let end = self
                        .lanes
                        .iter()
                        .fold(0.0_f64, |a, l| a.max(l.end_residual));
                    if eq / f + end < merit && self.lanes.iter_mut().all(|l| l.linearise()) {
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if !accepted {
                for (lane, s) in self.lanes.iter_mut().zip(&self.saved) {
                    lane.state = *s;
                    lane.evaluate();
                }
                return CoupledStatus::CableFailure;
            }
        }
    }

    /// Converged: the reports, the tensions and the warm start.
    fn finish(
        &mut self,
        p: &CoupledProblem,
        mut outcome: CoupledOutcome,
        kind: Kind,
        solution: &mut TensionSolution,
        cables: &mut [CableSolution],
    ) -> CoupledOutcome {
        for (k, lane) in self.lanes.iter().enumerate() {
            let sol = &mut cables[k];
            *sol = p.solvers[k].solution_from(
                lane.state,
                &lane.report_integrals(),
                lane.end,
                lane.end_residual,
                self.iterations,
            );
            if !(sol.status.is_converged() && lane.state.h_n >= 0.0) {
                return self.fail(p, outcome, CoupledStatus::CableFailure, solution, cables);
            }
            self.forces[k] = p.planes[k].force_on_platform(sol.h_n, sol.v_n);
        }
        outcome.status = CoupledStatus::Converged;
        outcome.iterations = self.iterations;
        outcome.residual_n = equilibrium_residual(p.robot, &p.ik.rb, &self.forces, p.w6);
        outcome.tension_status = TensionStatus::Feasible;
        for (t, lane) in solution.tensions_n.iter_mut().zip(&self.lanes) {
            *t = lane.tau;
        }
        solution.status = TensionStatus::Feasible;
        solution.residual_n = outcome.residual_n;
        solution.iterations = self.iterations;
        solution.objective = match kind {
            Kind::Vertex => solution.tensions_n.iter().sum(),
            Kind::MinNorm => {
                0.5 * solution
                    .tensions_n
                    .iter()
                    .zip(&self.reference)
                    .map(|(t, r)| (t - r) * (t - r))
                    .sum::<f64>()
            }
        };
        if self.warm_start {
            self.warm.push(&self.lanes, &self.states, &self.lambda);
        }
        outcome
    }

    /// Not converged: `solution` keeps the straight-cable tensions it came with and every
    /// cable is solved (cold) at them — what the decoupled pipeline reports for the pose —
    /// so that nothing of another pose, and nothing of the iteration's path, is reported.
    /// The residual is that of the last iterate.
    fn fail(
        &mut self,
        p: &CoupledProblem,
        mut outcome: CoupledOutcome,
        status: CoupledStatus,
        solution: &mut TensionSolution,
        cables: &mut [CableSolution],
    ) -> CoupledOutcome {
        self.warm.count = 0;
        outcome.status = status;
        outcome.iterations = self.iterations;
        let mut evaluated = true;
        for (k, lane) in self.lanes.iter().enumerate() {
            evaluated &= lane.tau.is_finite();
            self.forces[k] = p.planes[k].force_on_platform(lane.state.h_n, lane.state.v_n);
            cables[k] = p.solvers[k].solve_tension(lane.end.0, lane.end.1, solution.tensions_n[k]);
        }
        outcome.residual_n = if evaluated {
            equilibrium_residual(p.robot, &p.ik.rb, &self.forces, p.w6)
        } else {
            f64::NAN
        };
        outcome
    }

    /// Massless cables pull along the chord whatever their tension: the coupled problem is
    /// the straight one.
    fn massless(
        &mut self,
        p: &CoupledProblem,
        mut outcome: CoupledOutcome,
        solution: &mut TensionSolution,
        cables: &mut [CableSolution],
    ) -> CoupledOutcome {
        if solution.status != TensionStatus::Feasible {
            return self.fail(p, outcome, CoupledStatus::Infeasible, solution, cables);
        }
        for (k, lane) in self.lanes.iter().enumerate() {
            cables[k] = p.solvers[k].solve_tension(lane.end.0, lane.end.1, solution.tensions_n[k]);
            if !cables[k].status.is_converged() {
                return self.fail(p, outcome, CoupledStatus::CableFailure, solution, cables);
            }
            self.forces[k] = p.planes[k].force_on_platform(cables[k].h_n, cables[k].v_n);
        }
        outcome.status = CoupledStatus::Converged;
        outcome.residual_n = equilibrium_residual(p.robot, &p.ik.rb, &self.forces, p.w6);
        outcome.tension_status = TensionStatus::Feasible;
        outcome
    }
}

/// The largest `|x|` (0 for none; NaN entries skipped, as `f64::max` does) by plain
/// comparisons: cheaper than `f64::max`'s NaN handling, the same numbers.
fn abs_max(xs: &[f64]) -> f64 {
    xs.iter()
        .fold(0.0, |a, x| if x.abs() > a { x.abs() } else { a })
}

fn lane_tau(s: &CableState) -> f64 {
    s.h_n.hypot(s.v_n)
}

fn converged(r: &Residuals, s: &CoupledSettings, cable_tol: f64) -> bool {
    r.equilibrium_n <= s.tolerance_n
        && r.condition_n <= s.fixed_point_tolerance_n
        && r.end_point <= cable_tol
}
