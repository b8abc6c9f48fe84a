//! TRDA: the cable equations solved by the trust-region dogleg ([`super::dogleg`]), with
//! physical initial guesses, closed forms for vertical cables and input validation.
//!
//! Given tension (thesis eq. 4.38 with Irvine's elastic terms), unknowns `(H, V, L0)`:
//!
//! ```text
//! F1 = H/w·[asinh(V/H) − asinh((V − wL0)/H)] + H L0/EA − x_m
//! F2 = 1/w·[√(H²+V²) − √(H²+(V − wL0)²)] + (V L0 − w L0²/2)/EA − z_m
//! F3 = √(H²+V²) − τ
//! ```
//!
//! scaled as `(F1/L_s, F2/L_s, F3/τ)` in the variables `(H/τ, V/τ, L0/L_s)`. Given length,
//! unknowns `(H, V)`, equations `(F1/L_s, F2/L_s)` in `(H/T₀, V/T₀)` with `T₀` the initial
//! tension estimate. The residual reported is the max-norm of these scaled equations.
//!
//! Vertical cables (`x_m = 0`, `H = 0`): with `s = V + V_a = 2V − wL0`, the rise is
//! piecewise linear in `s`: `z = −L0 + c L0 s/2` (hanging, `V ≤ 0`), `z = s (1/w + c L0/2)`
//! (folded, `V > 0 > V_a`), `z = L0 + c L0 s/2` (standing, `V_a ≥ 0`), solved in closed form.

use std::cell::Cell;

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use super::catenary::{self, chord};
use super::dogleg::{self, DoglegStatus, DoglegSystem, Newton};
use super::elastic_catenary::{self as ec, end_point_jacobian, Integrals};
use super::straight;
use super::{CableEndForces, CableSolution, CableSolver, CableState, CableStatus};

/// The given-tension system in scaled variables `y = (H/τ, V/τ, L0/L_s)`.
#[derive(Debug, Clone, PartialEq)]
pub struct TensionSystem {
    /// Weight per unstrained metre `w`, N/m.
    pub w: f64,
    /// Compliance `1/EA`, 1/N (0: inextensible, thesis eq. 4.38).
    pub c: f64,
    /// End point `x_m`, m.
    pub x_m: f64,
    /// End point `z_m`, m.
    pub z_m: f64,
    /// Platform-end tension `τ`, N.
    pub tension_n: f64,
    /// Chord `L_s`, m.
    pub chord_m: f64,
    /// The state of the last evaluation and its integrals: the converged state's report
    /// reuses them instead of evaluating the cable once more.
    last: Cell<Option<(CableState, Integrals)>>,
}

impl TensionSystem {
    /// The system for weight `w`, compliance `c`, end point and tension.
    pub fn new(w: f64, c: f64, x_m: f64, z_m: f64, tension_n: f64) -> TensionSystem {
        TensionSystem {
            w,
            c,
            x_m,
            z_m,
            tension_n,
            chord_m: chord(x_m, z_m),
            last: Cell::new(None),
        }
    }

    /// The integrals at `st`: those of the last evaluation if it was at `st`.
    fn integrals_at(&self, st: &CableState) -> Integrals {
        match self.last.get() {
            Some((s, it)) if s == *st => it,
            _ => ec::integrals(st.h_n, st.v_n, st.length_m, self.w),
        }
    }

    /// Scaled variables of a state.
    pub fn scale(&self, s: &CableState) -> Vector3<f64> {
        Vector3::new(
            s.h_n / self.tension_n,
            s.v_n / self.tension_n,
            s.length_m / self.chord_m,
        )
    }

    /// State of scaled variables.
    pub fn unscale(&self, y: &Vector3<f64>) -> CableState {
        CableState {
            h_n: y[0] * self.tension_n,
            v_n: y[1] * self.tension_n,
            length_m: y[2] * self.chord_m,
        }
    }
}

impl DoglegSystem<3> for TensionSystem {
    fn eval(&self, y: &Vector3<f64>) -> Option<(Vector3<f64>, Matrix3<f64>)> {
        let s = self.unscale(y);
        let it = ec::integrals(s.h_n, s.v_n, s.length_m, self.w);
        self.last.set(Some((s, it)));
        let (e, j) = ec::end_point_jacobian_from(&it, s.h_n, s.v_n, s.length_m, self.c);
        let r = (y[0] * y[0] + y[1] * y[1]).sqrt();
        let (l, t) = (self.chord_m, self.tension_n);
        let f = Vector3::new((e.x - self.x_m) / l, (e.y - self.z_m) / l, r - 1.0);
        let jac = Matrix3::new(
            j[(0, 0)] * t / l,
            j[(0, 1)] * t / l,
            j[(0, 2)],
            j[(1, 0)] * t / l,
            j[(1, 1)] * t / l,
            j[(1, 2)],
            y[0] / r,
            y[1] / r,
            0.0,
        );
        Some((f, jac))
    }
}

/// The given-length system in scaled variables `y = (H/T₀, V/T₀)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LengthSystem {
    /// Weight per unstrained metre `w`, N/m.
    pub w: f64,
    /// Compliance `1/EA`, 1/N.
    pub c: f64,
    /// End point `x_m`, m.
    pub x_m: f64,
    /// End point `z_m`, m.
    pub z_m: f64,
    /// Unstrained length `L0`, m.
    pub length_m: f64,
    /// Chord `L_s`, m.
    pub chord_m: f64,
    /// Force scale `T₀`, N.
    pub force_scale_n: f64,
}

impl LengthSystem {
    /// The system for weight `w`, compliance `c`, end point, length and force scale `T₀ > 0`.
    pub fn new(
        w: f64,
        c: f64,
        x_m: f64,
        z_m: f64,
        length_m: f64,
        force_scale_n: f64,
    ) -> LengthSystem {
        LengthSystem {
            w,
            c,
            x_m,
            z_m,
            length_m,
            chord_m: chord(x_m, z_m),
            force_scale_n,
        }
    }
}

impl DoglegSystem<2> for LengthSystem {
    fn eval(&self, y: &Vector2<f64>) -> Option<(Vector2<f64>, Matrix2<f64>)> {
        let (h, v) = (y[0] * self.force_scale_n, y[1] * self.force_scale_n);
        let (e, j) = end_point_jacobian(h, v, self.length_m, self.w, self.c);
        let k = self.force_scale_n / self.chord_m;
        let f = Vector2::new(
            (e.x - self.x_m) / self.chord_m,
            (e.y - self.z_m) / self.chord_m,
        );
        let jac = Matrix2::new(j[(0, 0)] * k, j[(0, 1)] * k, j[(1, 0)] * k, j[(1, 1)] * k);
        Some((f, jac))
    }
}

/// All sag quantities of a heavy cable with known `(H, V, L0)` and end point `(x, z)`.
pub(super) fn heavy_solution(
    solver: &CableSolver,
    status: CableStatus,
    st: CableState,
    x: f64,
    z: f64,
    residual: f64,
    iterations: usize,
) -> CableSolution {
    let w = solver.model.effective(&solver.params).0;
    let it = ec::integrals(st.h_n, st.v_n, st.length_m, w);
    heavy_solution_from(solver, status, st, &it, x, z, residual, iterations)
}

/// [`heavy_solution`] from the integrals at `st`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn heavy_solution_from(
    solver: &CableSolver,
    status: CableStatus,
    st: CableState,
    it: &Integrals,
    x: f64,
    z: f64,
    residual: f64,
    iterations: usize,
) -> CableSolution {
    let (w, c) = solver.model.effective(&solver.params);
    let (h, v, l0) = (st.h_n, st.v_n, st.length_m);
    let arc = l0 + c * it.t_int;
    let chord = chord(x, z);
    CableSolution {
        status,
        model: solver.model,
        h_n: h,
        v_n: v,
        x_m: x,
        z_m: z,
        chord_m: chord,
        length_m: l0,
        arc_length_m: arc,
        sag_correction_m: (arc - chord).max(0.0),
        elongation_m: arc - l0,
        max_deflection_m: ec::max_deflection_at(
            h,
            l0,
            w,
            c,
            &Vector2::new(x, z),
            chord,
            (it.va, it.ta),
        ),
        tension_n: end_tension(it.t, h, v),
        tension_anchor_n: end_tension(it.ta, h, v - w * l0),
        residual,
        iterations,
    }
}

/// The end tension `√(H² + V²)` of the integrals (`t`), or `hypot(H, V)` where the squares
/// underflow (below ~1e-150 N): a platform-end tension of 1e-300 N must not be reported as
/// 0 (issue 21, F8). Only that case pays for `hypot`.
#[inline]
fn end_tension(t: f64, h: f64, v: f64) -> f64 {
    if t < 1e-150 {
        h.hypot(v)
    } else {
        t
    }
}

fn finite_nonneg(x: f64) -> bool {
    x.is_finite() && x >= 0.0
}

fn valid_end(x: f64, z: f64) -> bool {
    let chord = chord(x, z);
    finite_nonneg(x) && z.is_finite() && chord > 0.0 && chord.is_finite()
}

/// A converged answer must be finite and within tolerance; inputs so extreme that the
/// equations overflow are reported as [`CableStatus::InvalidInput`] instead.
#[inline]
pub(crate) fn finalize(solver: &CableSolver, mut sol: CableSolution) -> CableSolution {
    let tol = solver.settings.dogleg.ftol.max(1e-12);
    let finite = super::all_finite([
        sol.h_n,
        sol.v_n,
        sol.length_m,
        sol.arc_length_m,
        sol.tension_n,
        sol.tension_anchor_n,
    ]);
    if sol.status == CableStatus::Converged && !(finite && sol.residual <= tol) {
        sol.status = CableStatus::InvalidInput;
    }
    sol
}

/// Forward map for any model.
pub(crate) fn forward(solver: &CableSolver, h: f64, v: f64, l0: f64) -> CableSolution {
    let model = solver.model;
    if !(solver.params.is_valid()
        && finite_nonneg(h)
        && v.is_finite()
        && l0.is_finite()
        && l0 > 0.0)
    {
        return CableSolution::invalid(model, CableStatus::InvalidInput);
    }
    let (w, c) = model.effective(&solver.params);
    if w == 0.0 {
        return straight::forward(model, h, v, l0, c);
    }
    let e = ec::end_point(h, v, l0, w, c);
    let st = CableState {
        h_n: h,
        v_n: v,
        length_m: l0,
    };
    heavy_solution(solver, CableStatus::Converged, st, e.x, e.y, 0.0, 0)
}

/// Scaled residual of the given-tension equations at a state.
pub(super) fn tension_residual(sys: &TensionSystem, st: &CableState) -> f64 {
    sys.eval(&sys.scale(st)).map_or(f64::NAN, |(f, _)| {
        f.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
    })
}

pub(super) fn map_status(s: DoglegStatus) -> CableStatus {
    match s {
        DoglegStatus::Converged => CableStatus::Converged,
        DoglegStatus::MaxIterations => CableStatus::MaxIterations,
        DoglegStatus::NotProgressing | DoglegStatus::EvaluationFailed => {
            CableStatus::NotProgressing
        }
    }
}

/// Vertical cable with given tension: `V = ∓τ`, `L0` from the hanging/standing quadratic.
pub(super) fn vertical_tension(w: f64, c: f64, z: f64, tau: f64) -> Option<CableState> {
    let b = 1.0 + c * tau;
    if z < 0.0 {
        // z = −L0 − c L0 (2τ + w L0)/2
        let l0 = -2.0 * z / (b + (b * b - 2.0 * c * w * z).sqrt());
        Some(CableState {
            h_n: 0.0,
            v_n: -tau,
            length_m: l0,
        })
    } else {
        // z = L0 + c L0 (2τ − w L0)/2, standing: τ − w L0 ≥ 0
        let disc = b * b - 2.0 * c * w * z;
        if disc < 0.0 {
            return None;
        }
        let l0 = 2.0 * z / (b + disc.sqrt());
        (tau - w * l0 >= 0.0).then_some(CableState {
            h_n: 0.0,
            v_n: tau,
            length_m: l0,
        })
    }
}

/// Vertical cable with given length: invert the piecewise-linear `z(s)`, `s = 2V − wL0`.
fn vertical_length(w: f64, c: f64, z: f64, l0: f64) -> Result<CableState, CableStatus> {
    let wl = w * l0;
    let z1 = -l0 - 0.5 * c * wl * l0;
    let z2 = l0 + 0.5 * c * wl * l0;
    let s = if z <= z1 {
        if c > 0.0 {
            2.0 * (z + l0) / (c * l0)
        } else if z == z1 {
            return Err(CableStatus::Indeterminate);
        } else {
            return Err(CableStatus::Infeasible);
        }
    } else if z >= z2 {
        if c > 0.0 {
            2.0 * (z - l0) / (c * l0)
        } else if z == z2 {
            return Err(CableStatus::Indeterminate);
        } else {
            return Err(CableStatus::Infeasible);
        }
    } else {
        z / (1.0 / w + 0.5 * c * l0)
    };
    Ok(CableState {
        h_n: 0.0,
        v_n: 0.5 * (s + wl),
        length_m: l0,
    })
}

/// A converged given-tension solution must be the physical one: `H ≥ 0`, `L0 > 0`.
pub(super) fn physical(st: &CableState) -> bool {
    st.h_n >= 0.0 && st.length_m > 0.0
}

/// How a given-tension solve is started.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Start<'a> {
    /// Physical initial guess.
    Cold,
    /// A given state (for the given-tension problem its force is rescaled to the new tension).
    State(&'a CableState),
    /// The previous node of a trajectory: the parabolic guess for the new inputs plus the
    /// previous node's defect (solution − parabolic guess at the previous inputs).
    Previous(&'a CableSolution),
}

/// Inputs a given-tension solve accepts (else [`CableStatus::InvalidInput`]).
pub(super) fn valid_tension_input(solver: &CableSolver, x: f64, z: f64, tau: f64) -> bool {
    solver.params.is_valid() && valid_end(x, z) && tau.is_finite() && tau > 0.0
}

/// The parabolic initial guess as a state.
fn parabolic_state(w: f64, c: f64, x: f64, z: f64, tau: f64) -> CableState {
    let (h, v, l0) = catenary::parabolic_guess(w, c, x, z, tau);
    CableState {
        h_n: h,
        v_n: v,
        length_m: l0,
    }
}

/// Moderate sag (`w L_s/τ ≤ 0.5`): a cold solve starts from the parabolic guess, else from
/// the exact inextensible shape.
fn moderate_sag(sys: &TensionSystem) -> bool {
    sys.w * sys.chord_m / sys.tension_n <= 0.5
}

/// The solution at a converged, physical state `st` of `sys` (the last evaluation's
/// integrals reused).
pub(super) fn converged(
    solver: &CableSolver,
    sys: &TensionSystem,
    st: CableState,
    residual: f64,
    iterations: usize,
) -> CableSolution {
    let it = sys.integrals_at(&st);
    let (x, z) = (sys.x_m, sys.z_m);
    let status = CableStatus::Converged;
    heavy_solution_from(solver, status, st, &it, x, z, residual, iterations)
}

/// The physical starting state a cold given-tension solve begins from (heavy model, valid
/// inputs): the closed form of a vertical cable, the parabolic guess for moderate sag, else
/// the exact inextensible shape (the parabolic guess if that does not exist).
pub(crate) fn cold_start_state(solver: &CableSolver, x: f64, z: f64, tau: f64) -> CableState {
    let (w, c) = solver.model.effective(&solver.params);
    if x == 0.0 {
        if let Some(st) = vertical_tension(w, c, z, tau) {
            return st;
        }
    }
    let parabolic = parabolic_state(w, c, x, z, tau);
    if moderate_sag(&TensionSystem::new(w, c, x, z, tau)) {
        return parabolic;
    }
    catenary::given_tension(w, x, z, tau)
        .map(|(h, v, l)| CableState {
            h_n: h,
            v_n: v,
            length_m: l / (1.0 + c * (tau - 0.5 * w * z).max(0.0)),
        })
        .unwrap_or(parabolic)
}

/// Given tension: see [`CableSolver::solve_tension`].
pub(crate) fn solve_tension(
    solver: &CableSolver,
    x: f64,
    z: f64,
    tau: f64,
    start: Start,
) -> CableSolution {
    let model = solver.model;
    if tau == 0.0 && solver.params.is_valid() && valid_end(x, z) {
        return zero_tension(solver, x, z);
    }
    if !valid_tension_input(solver, x, z, tau) {
        return CableSolution::invalid(model, CableStatus::InvalidInput);
    }
    let (w, c) = model.effective(&solver.params);
    if w == 0.0 {
        return straight::solve_tension(model, x, z, tau, c);
    }
    let sys = TensionSystem::new(w, c, x, z, tau);
    if x == 0.0 {
        return match vertical_tension(w, c, z, tau) {
            Some(st) => {
                let r = tension_residual(&sys, &st);
                heavy_solution(solver, CableStatus::Converged, st, x, z, r, 0)
            }
            None => infeasible(solver, x, z),
        };
    }
    let settings = &solver.settings.dogleg;
    let mut best: Option<(CableStatus, CableState, f64, usize)> = None;
    let mut iterations = 0;
    let mut attempt = |st: CableState| -> Option<CableSolution> {
        let y0 = sys.scale(&st);
        // Newton first (the usual case from a physical guess), the full dogleg if it stalls.
        let sol = dogleg::newton(&sys, y0, settings, settings.newton_steps)
            .filter(|s| physical(&sys.unscale(&s.x)))
            .unwrap_or_else(|| dogleg::solve(&sys, y0, settings));
        iterations += sol.iterations;
        let st = sys.unscale(&sol.x);
        let status = map_status(sol.status);
        if status == CableStatus::Converged && physical(&st) {
            return Some(converged(solver, &sys, st, sol.residual, iterations));
        }
        let better = best.as_ref().is_none_or(|b| sol.residual < b.2);
        if better && sol.residual.is_finite() {
            let s = if status == CableStatus::Converged {
                CableStatus::NotProgressing
            } else {
                status
            };
            best = Some((s, st, sol.residual, iterations));
        }
        None
    };
    let parabolic = parabolic_state(w, c, x, z, tau);
    let warm = match start {
        Start::Cold => None,
        Start::State(g) => {
            let t = g.h_n.hypot(g.v_n);
            let k = if t > 0.0 { tau / t } else { 1.0 };
            Some(CableState {
                h_n: g.h_n * k,
                v_n: g.v_n * k,
                length_m: g.length_m,
            })
        }
        Start::Previous(p) if p.status.is_converged() && p.x_m > 0.0 && p.tension_n > 0.0 => {
            let q = parabolic_state(w, c, p.x_m, p.z_m, p.tension_n);
            Some(CableState {
                h_n: (parabolic.h_n + p.h_n - q.h_n).max(0.0),
                v_n: parabolic.v_n + p.v_n - q.v_n,
                length_m: parabolic.length_m + p.length_m - q.length_m,
            })
        }
        Start::Previous(p) => Some(p.state()),
    };
    if let Some(g) = warm.filter(|g| g.h_n.is_finite() && g.v_n.is_finite() && g.length_m > 0.0) {
        if let Some(sol) = attempt(g) {
            return sol;
        }
    }
    let exact = || {
        catenary::given_tension(w, x, z, tau).map(|(h, v, l)| CableState {
            h_n: h,
            v_n: v,
            length_m: l / (1.0 + c * (tau - 0.5 * w * z).max(0.0)),
        })
    };
    // Parabolic guess for moderate sag (w L_s/τ ≤ 0.5), else the exact inextensible shape.
    let moderate = moderate_sag(&sys);
    if moderate {
        if let Some(sol) = attempt(parabolic) {
            return sol;
        }
    }
    let inext = exact();
    if let Some(g) = inext {
        if let Some(sol) = attempt(g) {
            return sol;
        }
    }
    if !moderate {
        if let Some(sol) = attempt(parabolic) {
            return sol;
        }
    }
    if inext.is_none() && c == 0.0 {
        return infeasible(solver, x, z);
    }
    match best {
        Some((status, st, r, it)) if inext.is_some() => {
            heavy_solution(solver, status, st, x, z, r, it)
        }
        Some((_, st, r, it)) => heavy_solution(solver, CableStatus::Infeasible, st, x, z, r, it),
        None => infeasible(solver, x, z),
    }
}

/// Scratch of [`TensionBatch::solve_cold`], reused from call to call.
#[derive(Debug, Default)]
pub struct TensionBatch {
    lanes: Vec<Lane>,
}

/// One cable of a [`TensionBatch::solve_cold`]: its system and Newton iteration from the
/// parabolic guess, updated in place.
#[derive(Debug)]
struct Lane {
    sys: TensionSystem,
    newton: Newton<3>,
    state: LaneState,
}

/// Where a lane of a lockstep batch is (this module's [`TensionBatch`], the pulley spans'
/// `PulleyBatch`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum LaneState {
    /// Off the fast path, or it failed: the whole scalar solve (e.g. [`solve_tension`]).
    Scalar,
    /// Newton still stepping.
    Running,
    /// Newton converged.
    Converged,
}

impl Default for Lane {
    fn default() -> Lane {
        Lane {
            sys: TensionSystem::new(0.0, 0.0, 0.0, 0.0, 0.0),
            newton: Newton::default(),
            state: LaneState::Scalar,
        }
    }
}

impl TensionBatch {
    /// Cold given-tension solves of several cables, `ends[i] = (x_m, z_m, τ)` for `solvers[i]`,
    /// into `out[i]`: bit for bit what [`super::CableSolver::solve_tension`] gives cable by cable,
    /// faster. A cold solve of a moderately sagging cable is Newton steps from the parabolic
    /// guess; here those steps run in lockstep over the cables (one step of each cable in turn),
    /// so the long latency chains of independent cables overlap in the CPU instead of following
    /// one another. A cable off that path, or whose Newton phase fails, takes the whole
    /// cold solve (trust-region dogleg and the other starts). Solves
    /// `min(solvers.len(), ends.len(), out.len())` cables.
    pub fn solve_cold(
        &mut self,
        solvers: &[CableSolver],
        ends: &[(f64, f64, f64)],
        out: &mut [CableSolution],
    ) {
        let count = solvers.len().min(ends.len()).min(out.len());
        if self.lanes.len() < count {
            self.lanes.resize_with(count, Lane::default);
        }
        let lanes = &mut self.lanes[..count];
        for ((lane, solver), &(x, z, tau)) in lanes.iter_mut().zip(solvers).zip(ends) {
            lane.state = LaneState::Scalar;
            let (w, c) = solver.model.effective(&solver.params);
            // The cases `solve_tension` starts with Newton from the parabolic guess.
            if !(valid_tension_input(solver, x, z, tau) && w != 0.0 && x != 0.0) {
                continue;
            }
            lane.sys = TensionSystem::new(w, c, x, z, tau);
            if !moderate_sag(&lane.sys) {
                continue;
            }
            let y0 = lane.sys.scale(&parabolic_state(w, c, x, z, tau));
            if lane.newton.restart(&lane.sys, y0) {
                lane.state = LaneState::Running;
            }
        }
        let mut running = true;
        while running {
            running = false;
            for (lane, solver) in lanes.iter_mut().zip(solvers) {
                if lane.state == LaneState::Running {
                    let settings = &solver.settings.dogleg;
                    lane.state =
                        match lane
                            .newton
                            .advance(&lane.sys, settings, settings.newton_steps)
                        {
                            Some(false) => {
                                running = true;
                                LaneState::Running
                            }
                            Some(true) => LaneState::Converged,
                            None => LaneState::Scalar,
                        };
                }
            }
        }
        for (((lane, solver), &(x, z, tau)), out) in lanes.iter().zip(solvers).zip(ends).zip(out) {
            let fast = match lane {
                Lane {
                    sys,
                    newton,
                    state: LaneState::Converged,
                } => {
                    let sol = newton.solution();
                    let st = sys.unscale(&sol.x);
                    physical(&st).then(|| converged(solver, sys, st, sol.residual, sol.iterations))
                }
                _ => None,
            };
            *out = match fast {
                Some(sol) => finalize(solver, sol),
                None => solver.solve_tension(x, z, tau),
            };
        }
    }
}

/// Given tension `τ = 0` (SPEC §7.1, robots with `tension_min_n = 0`): a massless cable is
/// at the edge of slack — straight, exactly as long as its chord, carrying nothing — which
/// is a solution ([`CableStatus::Converged`], `H = V = 0`, `L0 = L_s`); a heavy cable cannot
/// hang at 0 N at the platform end ([`CableStatus::Infeasible`], see
/// [`super::ZERO_TENSION_REASON`]).
fn zero_tension(solver: &CableSolver, x: f64, z: f64) -> CableSolution {
    let (w, c) = solver.model.effective(&solver.params);
    if w == 0.0 {
        straight::solve_tension(solver.model, x, z, 0.0, c)
    } else {
        infeasible(solver, x, z)
    }
}

pub(super) fn infeasible(solver: &CableSolver, x: f64, z: f64) -> CableSolution {
    let mut s = CableSolution::invalid(solver.model, CableStatus::Infeasible);
    s.x_m = x;
    s.z_m = z;
    s.chord_m = x.hypot(z);
    s
}

/// First-order prediction of `(H, V)` at a new end point and length from a previous
/// solution: `(H, V) + E_HV⁻¹ (Δe − E_L ΔL0)` with `E` the end-point Jacobian there.
fn length_predictor(w: f64, c: f64, p: &CableSolution, x: f64, z: f64, l0: f64) -> (f64, f64) {
    let (e, j) = end_point_jacobian(p.h_n, p.v_n, p.length_m, w, c);
    let ehv = Matrix2::new(j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)]);
    let dl = l0 - p.length_m;
    let rhs = Vector2::new(x - e.x - j[(0, 2)] * dl, z - e.y - j[(1, 2)] * dl);
    match ehv.try_inverse() {
        Some(inv) if p.status.is_converged() => {
            let d = inv * rhs;
            (p.h_n + d[0], p.v_n + d[1])
        }
        _ => (p.h_n, p.v_n),
    }
}

/// Given length: see [`CableSolver::solve_length`].
pub(crate) fn solve_length(
    solver: &CableSolver,
    x: f64,
    z: f64,
    l0: f64,
    start: Start,
) -> CableSolution {
    let model = solver.model;
    if !(solver.params.is_valid() && valid_end(x, z) && l0.is_finite() && l0 > 0.0) {
        return CableSolution::invalid(model, CableStatus::InvalidInput);
    }
    let (w, c) = model.effective(&solver.params);
    if w == 0.0 {
        return straight::solve_length(model, x, z, l0, c);
    }
    let chord = x.hypot(z);
    let residual_of = |st: &CableState| {
        let e = ec::end_point(st.h_n, st.v_n, st.length_m, w, c);
        ((e.x - x).abs().max((e.y - z).abs())) / chord
    };
    if x == 0.0 {
        return match vertical_length(w, c, z, l0) {
            Ok(st) => {
                let r = residual_of(&st);
                heavy_solution(solver, CableStatus::Converged, st, x, z, r, 0)
            }
            Err(status) => {
                let mut s = infeasible(solver, x, z);
                s.status = status;
                s.length_m = l0;
                s
            }
        };
    }
    if c == 0.0 && l0 <= chord {
        let mut s = infeasible(solver, x, z);
        s.length_m = l0;
        return s;
    }
    let settings = &solver.settings.dogleg;
    let mut iterations = 0;
    let mut best: Option<(CableStatus, CableState, f64)> = None;
    let mut attempt = |h: f64, v: f64| -> Option<CableSolution> {
        let t0 = h.hypot(v).max(w * l0);
        let sys = LengthSystem::new(w, c, x, z, l0, t0);
        let sol = dogleg::solve(&sys, Vector2::new(h / t0, v / t0), settings);
        iterations += sol.iterations;
        let st = CableState {
            h_n: sol.x[0] * t0,
            v_n: sol.x[1] * t0,
            length_m: l0,
        };
        let status = map_status(sol.status);
        if status == CableStatus::Converged && st.h_n >= 0.0 {
            return Some(heavy_solution(
                solver,
                status,
                st,
                x,
                z,
                sol.residual,
                iterations,
            ));
        }
        if sol.residual.is_finite() && best.as_ref().is_none_or(|b| sol.residual < b.2) {
            let s = if status == CableStatus::Converged {
                CableStatus::NotProgressing
            } else {
                status
            };
            best = Some((s, st, sol.residual));
        }
        None
    };
    let warm = match start {
        Start::Cold => None,
        Start::State(g) => Some((g.h_n, g.v_n)),
        Start::Previous(p) => Some(length_predictor(w, c, p, x, z, l0)),
    };
    if let Some((h, v)) = warm.filter(|g| g.0.is_finite() && g.1.is_finite() && g.0 > 0.0) {
        if let Some(sol) = attempt(h, v) {
            return sol;
        }
    }
    if let Some((h, v)) = catenary::length_guess(w, c, x, z, l0) {
        if let Some(sol) = attempt(h, v) {
            return sol;
        }
    }
    match best {
        Some((status, st, r)) => heavy_solution(solver, status, st, x, z, r, iterations),
        None => {
            let mut s = infeasible(solver, x, z);
            s.status = CableStatus::NotProgressing;
            s.length_m = l0;
            s
        }
    }
}

/// Given length by plain Newton from a nearby `guess` (the previous solve of the same cable
/// in a time integration): the same scaled equations and convergence test as
/// [`solve_length`] (`max(|Δx|, |Δz|)/L_s ≤ ftol`, `H ≥ 0`), at most
/// `newton_steps` steps with the 2 × 2 end-point Jacobian, without the trust region or the
/// sag quantities of a [`CableSolution`]. `None` where [`solve_length`] must decide (a
/// massless or vertical cable, an invalid input, a guess too far away): the caller falls
/// back to it.
pub(crate) fn length_newton(
    solver: &CableSolver,
    x: f64,
    z: f64,
    l0: f64,
    guess: &CableState,
) -> Option<CableEndForces> {
    let (w, c) = solver.model.effective(&solver.params);
    let (mut h, mut v) = (guess.h_n, guess.v_n);
    let inputs_ok = w > 0.0 && x > 0.0 && z.is_finite() && l0.is_finite() && l0 > 0.0;
    if !(inputs_ok && solver.params.is_valid() && h.is_finite() && h > 0.0 && v.is_finite()) {
        return None;
    }
    let chord = chord(x, z);
    if !chord.is_finite() {
        return None;
    }
    let settings = &solver.settings.dogleg;
    let tol = settings.ftol;
    for step in 0..=settings.newton_steps {
        let it = ec::integrals(h, v, l0, w);
        let (e, j) = ec::end_point_jacobian_from(&it, h, v, l0, c);
        let (dx, dz) = (e.x - x, e.y - z);
        let residual = dx.abs().max(dz.abs()) / chord;
        if residual <= tol && h >= 0.0 && it.t.is_finite() && it.ta.is_finite() {
            return Some(CableEndForces {
                h_n: h,
                v_n: v,
                tension_n: end_tension(it.t, h, v),
                tension_anchor_n: end_tension(it.ta, h, it.va),
                end_m: (x, z, l0),
                end_jacobian: j,
            });
        }
        if step == settings.newton_steps || !residual.is_finite() {
            return None;
        }
        let (dh, dv) = ec::hv_step(&j, dx, dz)?;
        h -= dh;
        v -= dv;
    }
    None
}
