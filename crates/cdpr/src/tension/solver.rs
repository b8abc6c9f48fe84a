//! [`TensionSolver`]: input validation, dispatch to the method, and the common outputs
//! (residual, objective). Allocation-free after construction for problems of the size it was
//! built for.

use super::active_set_qp::ActiveSetQp;
use super::closed_form::ClosedForm;
use super::dual_simplex::{DualSimplex, VarState};
use super::linalg::NMAX;
use super::{
    TensionMethod, TensionProblem, TensionReference, TensionSettings, TensionSolution,
    TensionStatus, MAX_TENSION_N,
};

/// Owns the scratch and warm-start state (last simplex basis, last QP working set) of the
/// tension methods. One solver per thread; reuse it along a trajectory.
///
/// ```
/// use cdpr::statics::{external_wrench, reduce_wrench, Load};
/// use cdpr::tension::{TensionProblem, TensionSettings, TensionSolution, TensionSolver};
/// use cdpr::{Pose, StraightIk};
///
/// let robot = cdpr::model::builtin("tho8").unwrap();
/// let pose = Pose::from_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]).unwrap();
/// let mut ik = StraightIk::new(&robot);
/// ik.compute(&robot, &pose).unwrap();
/// let mut w = vec![0.0; robot.dof()];
/// reduce_wrench(&robot, &external_wrench(&robot, &ik.rotation, &Load::default()), &mut w);
/// let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
/// let problem = TensionProblem {
///     structure: &ik.structure,
///     wrench: &w,
///     tension_min_n: &lo,
///     tension_max_n: &hi,
/// };
/// let mut solver = TensionSolver::new(TensionSettings::default(), robot.dof(), 8);
/// let mut out = TensionSolution::new(8);
/// solver.solve(&problem, &mut out);
/// assert!(out.status.is_feasible());
/// assert!(out.residual_n < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct TensionSolver {
    settings: TensionSettings,
    n: usize,
    m: usize,
    b: Vec<f64>,
    reference: Vec<f64>,
    ones: Vec<f64>,
    dsa: DualSimplex,
    qp: ActiveSetQp,
    cf: ClosedForm,
}

impl TensionSolver {
    /// A solver for `n × m` structure matrices (`n` rows of the motion pattern, `m` cables).
    /// All scratch is allocated here; a problem of another size re-sizes it (allocating
    /// once) and drops the warm start.
    pub fn new(settings: TensionSettings, n: usize, m: usize) -> TensionSolver {
        TensionSolver {
            settings,
            n,
            m,
            b: vec![0.0; n],
            reference: vec![0.0; m],
            ones: vec![1.0; m],
            dsa: DualSimplex::new(n, m),
            qp: ActiveSetQp::new(n, m),
            cf: ClosedForm::new(n, m),
        }
    }

    /// The settings.
    pub fn settings(&self) -> &TensionSettings {
        &self.settings
    }

    /// Replaces the settings and drops the warm start.
    pub fn set_settings(&mut self, settings: TensionSettings) {
        self.settings = settings;
        self.reset_warm_start();
    }

    /// Forgets the stored simplex basis and QP working set: the next solve is a cold start.
    pub fn reset_warm_start(&mut self) {
        self.dsa.reset_warm_start();
        self.qp.reset_warm_start();
    }

    /// Caps the dual simplex pivots and the QP working-set changes (start-up clamps
    /// included), each at least 1; the defaults are `50 + 10 (m + n)`. A solve that needs
    /// more returns [`TensionStatus::MaxIterations`].
    pub fn set_max_iterations(&mut self, max_iterations: usize) {
        self.dsa.set_max_iterations(max_iterations);
        self.qp.set_max_iterations(max_iterations);
    }

    /// Solves `problem` with the configured method into `out` (whose `tensions_n` is resized
    /// only if it has the wrong length). Never panics:
    /// - dimension mismatch between `A` (`n × m`), `w` (`n`), the bounds (`m`) or a given
    ///   `τ_ref` (`m`, qpa only), an empty `A`, more than 6 rows (a rigid body has at most
    ///   6 DOF), a NaN/infinite number anywhere in the input, or a bound larger than
    ///   [`MAX_TENSION_N`] in magnitude ⇒ [`TensionStatus::InvalidInput`], `τ = 0`,
    ///   objective and residual NaN;
    /// - `τ_min,i > τ_max,i` ⇒ [`TensionStatus::Infeasible`] with `τ = τ_min`;
    /// - `rank A < n` (including `m < n`) ⇒ [`TensionStatus::Singular`].
    ///
    /// Otherwise `out` holds the method's status, `τ`, objective (`Σ τ` for dsa,
    /// `½‖τ − τ_ref‖²` for qpa, `½‖τ − τ_mid‖²` for cf and icf), `‖A τ + w‖₂` and the
    /// iterations (dsa: pivots; qpa: start-up clamps and LP pivots + working-set changes; cf: 1;
    /// icf: closed-form rounds).
    pub fn solve(&mut self, p: &TensionProblem, out: &mut TensionSolution) {
        self.solve_with_reference(p, (p.tension_min_n, p.tension_max_n), out);
    }

    /// [`TensionSolver::solve`] with the reference tension (`τ_ref = τ_min` or `mid`, and the
    /// `τ_mid` of cf/icf) taken from `reference_bounds` instead of the problem's bounds (same
    /// lengths; a given `τ_ref` is unaffected). The sag-aware pipelines tighten a cable's upper
    /// bound so that its anchor-end tension stays within `tension_max_n`; the objective keeps
    /// the robot's bounds, so a pose whose solution never meets the tightened bound gets the
    /// same tensions as without it.
    pub fn solve_with_reference(
        &mut self,
        p: &TensionProblem,
        reference_bounds: (&[f64], &[f64]),
        out: &mut TensionSolution,
    ) {
        let a = p.structure;
        let (n, m) = (a.nrows(), a.ncols());
        if out.tensions_n.len() != m {
            out.tensions_n.resize(m, 0.0);
        }
        out.iterations = 0;
        let (ref_lo, ref_hi) = reference_bounds;
        let own = std::ptr::eq(ref_lo, p.tension_min_n) && std::ptr::eq(ref_hi, p.tension_max_n);
        let ref_ok = own
            || (ref_lo.len() == m
                && ref_hi.len() == m
                && ref_lo.iter().chain(ref_hi).all(|x| x.is_finite()));
        if !self.valid(p) || !ref_ok {
            out.status = TensionStatus::InvalidInput;
            out.tensions_n.fill(0.0);
            out.objective = f64::NAN;
            out.residual_n = f64::NAN;
            return;
        }
        if (n, m) != (self.n, self.m) {
            *self = TensionSolver::new(self.settings.clone(), n, m);
        }
        let (lo, hi) = (p.tension_min_n, p.tension_max_n);
        for (bi, wi) in self.b.iter_mut().zip(p.wrench) {
            *bi = -wi;
        }
        let a = a.as_slice();
        let method = self.settings.method;
        match (method, &self.settings.reference) {
            (TensionMethod::Qpa, TensionReference::Min) => self.reference.copy_from_slice(ref_lo),
            (TensionMethod::Qpa, TensionReference::Given(v)) => self.reference.copy_from_slice(v),
            _ => {
                for (r, (l, h)) in self.reference.iter_mut().zip(ref_lo.iter().zip(ref_hi)) {
                    *r = 0.5 * (l + h);
                }
            }
        }
        let (status, iterations) = if lo.iter().zip(hi).any(|(l, h)| l > h) {
            out.tensions_n.copy_from_slice(lo);
            (TensionStatus::Infeasible, 0)
        } else {
            let (status, iterations, tau) = match method {
                TensionMethod::Dsa => {
                    let o = self.dsa.solve(a, &self.b, &self.ones, lo, hi);
                    (o.status, o.iterations, self.dsa.solution())
                }
                TensionMethod::Qpa => {
                    let o = self.qp.solve(
                        a,
                        &self.b,
                        &self.reference,
                        lo,
                        hi,
                        &mut self.dsa,
                        &self.ones,
                    );
                    (o.status, o.iterations, self.qp.solution())
                }
                TensionMethod::ClosedForm => {
                    let (s, it) = self.cf.solve_cf(a, &self.b, &self.reference, lo, hi);
                    (s, it, self.cf.solution())
                }
                TensionMethod::ImprovedClosedForm => {
                    let (s, it) = self.cf.solve_icf(a, &self.b, &self.reference, lo, hi);
                    (s, it, self.cf.solution())
                }
            };
            out.tensions_n.copy_from_slice(tau);
            if status == TensionStatus::Feasible {
                // Feasible means within the bounds: the closed forms accept a cable up to
                // `tol_p` outside (and the simplex may leave round-off there), so clamp. With
                // `tension_min_n = 0` a cable at −1e-13 N would otherwise reach the cable
                // models as an invalid negative tension (SPEC §7.1).
                for (t, (&l, &h)) in out.tensions_n.iter_mut().zip(lo.iter().zip(hi)) {
                    *t = t.clamp(l, h);
                }
            }
            (status, iterations)
        };
        out.status = status;
        out.iterations = iterations;
        let tau = &out.tensions_n;
        out.objective = match method {
            TensionMethod::Dsa => tau.iter().sum(),
            _ => {
                0.5 * tau
                    .iter()
                    .zip(&self.reference)
                    .map(|(t, r)| (t - r) * (t - r))
                    .sum::<f64>()
            }
        };
        let mut res2 = 0.0;
        for i in 0..n {
            let mut s = p.wrench[i];
            for (j, t) in tau.iter().enumerate() {
                s += a[j * n + i] * t;
            }
            res2 += s * s;
        }
        out.residual_n = res2.sqrt();
    }

    /// The reference tensions of the last solve: `τ_ref` for qpa, `τ_mid` for the others
    /// (dsa's objective does not use it).
    pub fn reference(&self) -> &[f64] {
        &self.reference
    }

    /// qpa: the multipliers `λ` of the equilibrium at the last solve's optimum (`n` entries;
    /// `τ_F = τ_ref,F + A_Fᵀλ` on the free cables; meaningful after a feasible solve). `None`
    /// for the other methods.
    pub fn multipliers(&self) -> Option<&[f64]> {
        let lambda = self.qp.multipliers();
        (self.settings.method == TensionMethod::Qpa).then(|| &lambda[..self.n.min(lambda.len())])
    }

    /// Where each cable ended in the last solve: dsa: basic or nonbasic at a bound; qpa: free
    /// or in the working set at a bound; icf: free or clamped; cf: all free. After a
    /// non-feasible solve, the state the method stopped in.
    pub fn active_set(&self) -> &[VarState] {
        match self.settings.method {
            TensionMethod::Dsa => self.dsa.states(),
            TensionMethod::Qpa => self.qp.states(),
            TensionMethod::ClosedForm | TensionMethod::ImprovedClosedForm => self.cf.states(),
        }
    }

    /// Dimensions agree, every number is finite and the bounds are at most
    /// [`MAX_TENSION_N`] in magnitude.
    fn valid(&self, p: &TensionProblem) -> bool {
        let (n, m) = (p.structure.nrows(), p.structure.ncols());
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let bounded = |v: &[f64]| v.iter().all(|x| x.abs() <= MAX_TENSION_N);
        let reference_ok = match (&self.settings.method, &self.settings.reference) {
            (TensionMethod::Qpa, TensionReference::Given(v)) => v.len() == m && finite(v),
            _ => true,
        };
        n > 0
            && n <= NMAX
            && m > 0
            && p.wrench.len() == n
            && p.tension_min_n.len() == m
            && p.tension_max_n.len() == m
            && reference_ok
            && finite(p.structure.as_slice())
            && finite(p.wrench)
            && bounded(p.tension_min_n)
            && bounded(p.tension_max_n)
    }
}

/// One-shot convenience: a fresh (cold) [`TensionSolver`] for `problem`. Allocates; use a
/// solver object in loops.
pub fn solve_tensions(settings: &TensionSettings, problem: &TensionProblem) -> TensionSolution {
    let (n, m) = (problem.structure.nrows(), problem.structure.ncols());
    let mut solver = TensionSolver::new(settings.clone(), n, m);
    let mut out = TensionSolution::new(m);
    solver.solve(problem, &mut out);
    out
}
