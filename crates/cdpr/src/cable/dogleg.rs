//! Powell's hybrid method: a trust-region dogleg solver for square nonlinear systems
//! `F(x) = 0`, `F: ℝᴺ → ℝᴺ`, on fixed-size nalgebra types (no allocation).
//!
//! The algorithm follows MINPACK `hybrj` (Moré, Garbow, Hillstrom 1980), with an analytic
//! Jacobian at every accepted iterate instead of Broyden rank-1 updates (exact Jacobians
//! are cheap for the 2–3 unknowns of a cable):
//!
//! 1. `J = Q R` (Householder). Scaling `D = diag(d_j)`, `d_j = max` over the iterations of
//!    the Euclidean norm of column `j` of `J` (MINPACK "mode 1").
//! 2. Dogleg step `p` minimising `‖F + J p‖` subject to `‖D p‖ ≤ Δ`: the Gauss–Newton step
//!    `p_GN = −R⁻¹ Qᵀ F` if it fits, otherwise the convex combination of the scaled
//!    steepest-descent (Cauchy) point and `p_GN` that lies on the trust-region boundary.
//! 3. Ratio `ρ = actual / predicted` reduction of `‖F‖²`; `Δ ← Δ/2` if `ρ < 0.1`,
//!    `Δ ← max(Δ, 2‖D p‖)` if `ρ ≥ 0.5` (or after two successes), `Δ ← 2‖D p‖` if
//!    `|ρ − 1| ≤ 0.1`; the step is accepted if `ρ ≥ 10⁻⁴`.
//! 4. Initial radius `Δ₀ = factor · ‖D x₀‖` (or `factor` if `x₀ = 0`), clipped to the first
//!    step length.
//!
//! Termination: [`DoglegStatus::Converged`] when `‖F‖∞ ≤ ftol`; otherwise the MINPACK
//! progress tests (no reduction ≥ 0.1 % in 10 trials, no reduction ≥ 10 % in 5 Jacobian
//! evaluations, trust region below `xtol · ‖D x‖` or machine precision) give
//! [`DoglegStatus::NotProgressing`], and the evaluation budget gives
//! [`DoglegStatus::MaxIterations`]. A trial point where the system cannot be evaluated
//! (returns `None`, e.g. outside the physical domain) is treated as a failed step.

use nalgebra::{SMatrix, SVector};

/// A square system `F(x) = 0` with its analytic Jacobian.
pub trait DoglegSystem<const N: usize> {
    /// Residual `F(x)` and Jacobian `J(x)`, `J_ij = ∂F_i/∂x_j`; `None` if the system cannot
    /// be evaluated at `x` (the solver then shrinks its trust region).
    fn eval(&self, x: &SVector<f64, N>) -> Option<(SVector<f64, N>, SMatrix<f64, N, N>)>;
}

/// Settings of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoglegSettings {
    /// Convergence when the max-norm of the residual is at most `ftol` (the residual's own
    /// units; the cable systems are scaled so this is a relative residual). Default `1e-13`:
    /// two decades above the round-off floor of the cable equations and one below the
    /// SPEC §6 target.
    pub ftol: f64,
    /// Stop (not progressing) when the trust radius falls below `xtol · ‖D x‖`. Default
    /// `1e-15`: at this point further steps are pure round-off.
    pub xtol: f64,
    /// Budget of residual evaluations (accepted plus rejected trial points). Default 100;
    /// the cable systems need 3–8 from a cold start.
    pub max_evaluations: usize,
    /// Initial trust radius factor (MINPACK `factor`, range 0.1–100). Default 100.
    pub factor: f64,
    /// Plain Newton steps tried before the trust-region solve when a caller starts from a
    /// physical guess (the cable solves: from the parabolic or exact-catenary guess 2–4
    /// steps reach `ftol`). Default 8.
    pub newton_steps: usize,
}

impl Default for DoglegSettings {
    fn default() -> Self {
        DoglegSettings {
            ftol: 1e-13,
            xtol: 1e-15,
            max_evaluations: 100,
            factor: 100.0,
            newton_steps: 8,
        }
    }
}

crate::named_enum! {
    /// Outcome of [`solve`].
    pub enum DoglegStatus: "dogleg status", success = Converged {
        /// `‖F‖∞ ≤ ftol`.
        Converged = "converged",
        /// The evaluation budget ran out.
        MaxIterations = "max_iterations",
        /// The iteration stalled (see the module docs): typically no root nearby.
        NotProgressing = "not_progressing",
        /// The system cannot be evaluated at the starting point.
        EvaluationFailed = "evaluation_failed",
    }
}

/// Result of [`solve`]: the last accepted iterate, whatever the status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoglegSolution<const N: usize> {
    /// Outcome.
    pub status: DoglegStatus,
    /// Last accepted iterate (the solution if converged).
    pub x: SVector<f64, N>,
    /// Residual at `x`.
    pub f: SVector<f64, N>,
    /// `‖F(x)‖∞`.
    pub residual: f64,
    /// Accepted steps (= Jacobian factorisations after the first).
    pub iterations: usize,
    /// Residual evaluations, including the starting point and rejected trials.
    pub evaluations: usize,
}

fn norm_inf<const N: usize>(v: &SVector<f64, N>) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

fn all_finite<const N: usize, const M: usize>(m: &SMatrix<f64, N, M>) -> bool {
    m.iter().all(|x| x.is_finite())
}

/// Householder QR of a square matrix: `a = q r`, `q` orthogonal, `r` upper triangular.
fn householder_qr<const N: usize>(
    a: &SMatrix<f64, N, N>,
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    let mut r = *a;
    let mut q = SMatrix::<f64, N, N>::identity();
    for k in 0..N {
        let mut norm2 = 0.0;
        for i in k..N {
            norm2 += r[(i, k)] * r[(i, k)];
        }
        let norm = norm2.sqrt();
        if norm == 0.0 {
            continue;
        }
        let alpha = if r[(k, k)] > 0.0 { -norm } else { norm };
        let mut v = [0.0; N];
        for i in k..N {
            v[i] = r[(i, k)];
        }
        v[k] -= alpha;
        let vn2: f64 = v[k..].iter().map(|x| x * x).sum();
        if vn2 == 0.0 {
            continue;
        }
        for j in k..N {
            let s: f64 = (k..N).map(|i| v[i] * r[(i, j)]).sum();
            let c = 2.0 * s / vn2;
            for i in k..N {
                r[(i, j)] -= c * v[i];
            }
        }
        for i in 0..N {
            let s: f64 = (k..N).map(|l| q[(i, l)] * v[l]).sum();
            let c = 2.0 * s / vn2;
            for l in k..N {
                q[(i, l)] -= c * v[l];
            }
        }
        for i in (k + 1)..N {
            r[(i, k)] = 0.0;
        }
    }
    (q, r)
}

/// The dogleg direction `x` (MINPACK sign: the step is `−x`) minimising `‖R x − qtf‖`
/// subject to `‖D x‖ ≤ delta`.
fn dogleg_direction<const N: usize>(
    r: &SMatrix<f64, N, N>,
    diag: &SVector<f64, N>,
    qtf: &SVector<f64, N>,
    delta: f64,
) -> SVector<f64, N> {
    let eps = f64::EPSILON;
    // Gauss–Newton direction by back substitution; a zero pivot is replaced by a tiny one.
    let mut gn = SVector::<f64, N>::zeros();
    for j in (0..N).rev() {
        let sum: f64 = ((j + 1)..N).map(|i| r[(j, i)] * gn[i]).sum();
        let mut d = r[(j, j)];
        if d == 0.0 {
            d = (0..=j).fold(0.0_f64, |m, i| m.max(r[(i, j)].abs())) * eps;
            if d == 0.0 {
                d = eps;
            }
        }
        gn[j] = (qtf[j] - sum) / d;
    }
    let qnorm = diag.component_mul(&gn).norm();
    if qnorm <= delta {
        return gn;
    }
    // Scaled gradient direction D⁻¹ Rᵀ qtf.
    let mut g = r.transpose() * qtf;
    for j in 0..N {
        g[j] /= diag[j];
    }
    let gnorm = g.norm();
    if gnorm == 0.0 {
        return gn * (delta / qnorm);
    }
    let mut dir = g / gnorm;
    for j in 0..N {
        dir[j] /= diag[j];
    }
    let rd = (r * dir).norm();
    let sgnorm = (gnorm / rd) / rd; // minimiser along the scaled gradient
    if sgnorm.is_nan() || sgnorm >= delta {
        return dir * delta;
    }
    let bnorm = qtf.norm();
    let dq = delta / qnorm;
    let sd = sgnorm / delta;
    let mut temp = (bnorm / gnorm) * (bnorm / qnorm) * sd;
    temp = temp - dq * sd * sd + ((temp - dq).powi(2) + (1.0 - dq * dq) * (1.0 - sd * sd)).sqrt();
    let alpha = dq * (1.0 - sd * sd) / temp;
    dir * ((1.0 - alpha) * sgnorm) + gn * alpha
}

/// The fast path tried before [`solve`] from a good initial guess: undamped Newton steps
/// `x ← x − J⁻¹F`, each of which must lower `‖F‖∞` (at most `max_steps`). Returns the
/// converged solution (`‖F‖∞ ≤ ftol`), or `None` as soon as a step fails to reduce the
/// residual, the Jacobian is singular or an evaluation fails — the caller then runs the
/// full trust-region method. From the cable solvers' physical guesses the trust region
/// never binds (`Δ₀ = 100‖D x₀‖`), so the dogleg would take these same Gauss–Newton steps;
/// this skips its QR factorisations, scaling and ratio bookkeeping.
pub(crate) fn newton<S: DoglegSystem<N>, const N: usize>(
    system: &S,
    x0: SVector<f64, N>,
    settings: &DoglegSettings,
    max_steps: usize,
) -> Option<DoglegSolution<N>> {
    let mut it = Newton::start(system, x0)?;
    while !it.advance(system, settings, max_steps)? {}
    Some(it.solution())
}

/// [`newton`] one step at a time, so that several independent systems can advance in
/// lockstep (one step of each in turn: their long dependency chains then overlap in the
/// CPU). The same arithmetic in the same order as [`newton`], so the same bits.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Newton<const N: usize> {
    x: SVector<f64, N>,
    f: SVector<f64, N>,
    jac: SMatrix<f64, N, N>,
    res: f64,
    iterations: usize,
    evaluations: usize,
}

impl<const N: usize> Default for Newton<N> {
    fn default() -> Self {
        Newton {
            x: SVector::zeros(),
            f: SVector::zeros(),
            jac: SMatrix::zeros(),
            res: f64::NAN,
            iterations: 0,
            evaluations: 0,
        }
    }
}

impl<const N: usize> Newton<N> {
    /// Evaluates the system at `x0`; `None` if it cannot be evaluated there.
    pub(crate) fn start<S: DoglegSystem<N>>(system: &S, x0: SVector<f64, N>) -> Option<Self> {
        let mut it = Newton::default();
        it.restart(system, x0).then_some(it)
    }

    /// [`Newton::start`] in place (a batch of these is reused from solve to solve);
    /// `false` if the system cannot be evaluated at `x0`.
    pub(crate) fn restart<S: DoglegSystem<N>>(&mut self, system: &S, x0: SVector<f64, N>) -> bool {
        if !all_finite(&x0) {
            return false;
        }
        let Some((f, jac)) = evaluate(system, &x0) else {
            return false;
        };
        (self.x, self.f, self.jac) = (x0, f, jac);
        self.res = norm_inf(&f);
        (self.iterations, self.evaluations) = (0, 1);
        true
    }

    /// `Some(true)`: converged (`‖F‖∞ ≤ ftol`, nothing done); `Some(false)`: one step taken;
    /// `None`: the fast path failed (see [`newton`]).
    pub(crate) fn advance<S: DoglegSystem<N>>(
        &mut self,
        system: &S,
        settings: &DoglegSettings,
        max_steps: usize,
    ) -> Option<bool> {
        if self.res <= settings.ftol {
            return Some(true);
        }
        if self.iterations >= max_steps || self.evaluations >= settings.max_evaluations {
            return None;
        }
        let step = self.jac.try_inverse()? * self.f;
        let xt = self.x - step;
        self.evaluations += 1;
        let (ft, jt) = evaluate(system, &xt)?;
        let rt = norm_inf(&ft);
        if rt >= self.res {
            return None;
        }
        (self.x, self.f, self.jac, self.res) = (xt, ft, jt, rt);
        self.iterations += 1;
        Some(false)
    }

    /// The current iterate as a converged solution.
    pub(crate) fn solution(&self) -> DoglegSolution<N> {
        DoglegSolution {
            status: DoglegStatus::Converged,
            x: self.x,
            f: self.f,
            residual: self.res,
            iterations: self.iterations,
            evaluations: self.evaluations,
        }
    }
}

/// `F` and `J` at `x`, `None` unless the system evaluates to finite numbers there.
fn evaluate<S: DoglegSystem<N>, const N: usize>(
    system: &S,
    x: &SVector<f64, N>,
) -> Option<(SVector<f64, N>, SMatrix<f64, N, N>)> {
    system
        .eval(x)
        .filter(|(f, j)| all_finite(f) && all_finite(j))
}

/// Solves `F(x) = 0` from `x0` by Powell's hybrid trust-region dogleg (see the module docs).
/// Never panics; a failed solve is a status with the last accepted iterate.
pub fn solve<S: DoglegSystem<N>, const N: usize>(
    system: &S,
    x0: SVector<f64, N>,
    settings: &DoglegSettings,
) -> DoglegSolution<N> {
    let mut sol = DoglegSolution {
        status: DoglegStatus::EvaluationFailed,
        x: x0,
        f: SVector::from_element(f64::NAN),
        residual: f64::NAN,
        iterations: 0,
        evaluations: 1,
    };
    let evaluate = |x: &SVector<f64, N>| evaluate(system, x);
    if !all_finite(&x0) {
        return sol;
    }
    let Some((mut f, mut jac)) = evaluate(&x0) else {
        return sol;
    };
    let mut x = x0;
    sol.f = f;
    sol.residual = norm_inf(&f);
    if sol.residual <= settings.ftol {
        sol.status = DoglegStatus::Converged;
        return sol;
    }
    let mut diag = SVector::<f64, N>::zeros();
    let mut delta = 0.0;
    let mut xnorm = 0.0;
    let mut first = true;
    let (mut ncsuc, mut nslow1, mut nslow2) = (0usize, 0usize, 0usize);
    let finish = |sol: &mut DoglegSolution<N>, status, x, f: SVector<f64, N>| {
        sol.status = status;
        sol.x = x;
        sol.f = f;
        sol.residual = norm_inf(&f);
    };
    loop {
        // Outer iteration: factorise the Jacobian at the current iterate.
        let (q, r) = householder_qr(&jac);
        for j in 0..N {
            let cn = jac.column(j).norm();
            if sol.iterations == 0 {
                diag[j] = if cn == 0.0 { 1.0 } else { cn };
            } else {
                diag[j] = diag[j].max(cn);
            }
        }
        if sol.iterations == 0 {
            xnorm = diag.component_mul(&x).norm();
            delta = settings.factor * xnorm;
            if delta == 0.0 {
                delta = settings.factor;
            }
        }
        let qtf = q.transpose() * f;
        let fnorm = f.norm();
        let mut jeval = true;
        loop {
            // Inner iteration: dogleg step within the current trust region.
            let p = -dogleg_direction(&r, &diag, &qtf, delta);
            let pnorm = diag.component_mul(&p).norm();
            if first {
                delta = delta.min(pnorm);
            }
            let xt = x + p;
            sol.evaluations += 1;
            let trial = evaluate(&xt);
            let fnorm1 = trial.as_ref().map_or(f64::INFINITY, |(ft, _)| ft.norm());
            let actred = if fnorm1 < fnorm {
                1.0 - (fnorm1 / fnorm).powi(2)
            } else {
                -1.0
            };
            let lin = (r * p + qtf).norm();
            let prered = if lin < fnorm {
                1.0 - (lin / fnorm).powi(2)
            } else {
                0.0
            };
            let ratio = if prered > 0.0 { actred / prered } else { 0.0 };
            if ratio < 0.1 {
                ncsuc = 0;
                delta *= 0.5;
            } else {
                ncsuc += 1;
                if ratio >= 0.5 || ncsuc > 1 {
                    delta = delta.max(pnorm / 0.5);
                }
                if (ratio - 1.0).abs() <= 0.1 {
                    delta = pnorm / 0.5;
                }
            }
            let accepted = ratio >= 1e-4 && trial.is_some();
            if accepted {
                let (ft, jt) = trial.expect("checked above");
                x = xt;
                f = ft;
                jac = jt;
                xnorm = diag.component_mul(&x).norm();
                first = false;
                sol.iterations += 1;
            }
            nslow1 += 1;
            if actred >= 1e-3 {
                nslow1 = 0;
            }
            if jeval {
                nslow2 += 1;
            }
            if actred >= 0.1 {
                nslow2 = 0;
            }
            if accepted && norm_inf(&f) <= settings.ftol {
                finish(&mut sol, DoglegStatus::Converged, x, f);
                return sol;
            }
            if delta <= settings.xtol * xnorm
                || 0.1 * (0.1 * delta).max(pnorm) <= f64::EPSILON * xnorm
                || nslow2 >= 5
                || nslow1 >= 10
                || delta.is_nan()
                || delta <= 0.0
            {
                finish(&mut sol, DoglegStatus::NotProgressing, x, f);
                return sol;
            }
            if sol.evaluations >= settings.max_evaluations {
                finish(&mut sol, DoglegStatus::MaxIterations, x, f);
                return sol;
            }
            if accepted {
                break;
            }
            // The Jacobian is exact at x, so a failed step only shrinks the region (MINPACK
            // re-evaluates its Broyden approximation after two consecutive failures).
            jeval = false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    struct Rosenbrock;
    impl DoglegSystem<2> for Rosenbrock {
        fn eval(&self, x: &Vector2<f64>) -> Option<(Vector2<f64>, Matrix2<f64>)> {
            let f = Vector2::new(10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]);
            let j = Matrix2::new(-20.0 * x[0], 10.0, -1.0, 0.0);
            Some((f, j))
        }
    }

    #[test]
    fn qr_reconstructs() {
        let a = nalgebra::Matrix3::new(1.0, 2.0, 3.0, -4.0, 5.0, 6.0, 7.0, 8.0, -9.0);
        let (q, r) = householder_qr(&a);
        assert!((q * r - a).norm() < 1e-13);
        assert!((q.transpose() * q - nalgebra::Matrix3::identity()).norm() < 1e-14);
        assert_eq!(r[(1, 0)], 0.0);
        assert_eq!(r[(2, 1)], 0.0);
    }

    #[test]
    fn rosenbrock_converges() {
        let sol = solve(
            &Rosenbrock,
            Vector2::new(-1.2, 1.0),
            &DoglegSettings::default(),
        );
        assert_eq!(sol.status, DoglegStatus::Converged);
        assert!((sol.x - Vector2::new(1.0, 1.0)).norm() < 1e-12);
    }
}
