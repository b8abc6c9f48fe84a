//! The sagging forward problem by Newton's method on all its unknowns together: the pose
//! `q` (the motion pattern's components) and every cable's `(H_i, V_i)` at its fixed `L0_i`.
//!
//! Equations: each cable's end point `e_i(H_i, V_i, L0_i) = (x_m, z_m)_i(q)` (2 per cable)
//! and the equilibrium `F(q, H, V) = Σ_i [f_i ; (R b_i) × f_i] + w(q) = 0`,
//! `f_i = −(H_i x̂_i + V_i ẑ_i)`. Linearised, a cable's end-point rows give
//! `δ(H, V)_i = S_i ([x̂ᵀ ; ẑᵀ] δp_i − r_i)` with `S_i = E_HV⁻¹` (its in-plane stiffness,
//! [`crate::cable::CableSensitivity::d_force_d_end`]) and `r_i` its end-point residual, so
//! `δf_i = K_i δp_i + x̂ (S r)_H + ẑ (S r)_V`, `K_i = ∂f_i/∂p_i` at fixed `L0`
//! ([`CablePlane::force_jacobian`]). What is left is the equilibrium's `n × n` system in
//! `δq`, with the pose Jacobian of the eliminating method (module docs of
//! [`super::sagging_fk`]) — one evaluation of each cable per step instead of a given-length
//! solve, so a step costs what one evaluation of the eliminated residual costs. Where a
//! cable's stiffness is singular (a vertical inextensible cable) or a step fails to reduce
//! the residuals, the caller falls back to the eliminating method.

// Dense kernels over fixed arrays read more clearly with index loops.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix2, Matrix3, Matrix6, Rotation3, Vector2, Vector3, Vector6};

use super::SagFkSettings;
use crate::cable::elastic_catenary::{end_point_jacobian_from, integrals, Integrals};
use crate::cable::{CablePlane, CableSolution, CableSolver, CableState};
use crate::kinematics::rotation_and_rate;
use crate::statics::{external_wrench, Load};
use crate::{Pose, Robot};

/// One cable's unknowns and linearisation.
#[derive(Debug, Clone, Copy)]
pub(super) struct Lane {
    pub h: f64,
    pub v: f64,
    plane: CablePlane,
    rb: Vector3<f64>,
    it: Integrals,
    residual: Vector2<f64>,
    stiffness: Matrix2<f64>,
    d_force: Matrix3<f64>,
    force: Vector3<f64>,
    /// `max |r_i| / L_s`.
    relative: f64,
}

/// The joint Newton's scratch (one lane per cable).
#[derive(Debug, Clone, Default)]
pub(super) struct Joint {
    lanes: Vec<Lane>,
    saved: Vec<(f64, f64)>,
    /// Each cable's `δ(H, V)` of the current step.
    steps: Vec<Vector2<f64>>,
    /// `R` and `E(α)` at the pose of the last evaluation (the lanes' pose).
    rotation: Matrix3<f64>,
    rate: Matrix3<f64>,
    /// Rest poses already found: a solve whose iterate comes within a centimetre (or 0.01
    /// rad) of one stops there, [`Joint::joined`] (it is in that pose's basin). Set by the
    /// caller for one solve; empty: every solve runs to its end.
    pub known: Vec<Pose>,
    /// The last solve stopped next to one of [`Joint::known`].
    pub joined: bool,
}

/// Converged: the pose, the steps taken and the equilibrium residual.
pub(super) struct Converged {
    pub pose: Pose,
    pub iterations: usize,
    pub residual_n: f64,
    /// The residual tolerance over the smallest stiffness: how far the pose could be from
    /// the exact equilibrium, m or rad — an upper bound (at most `indeterminate_m`) where
    /// that is below the settings' `indeterminate_m`, exact above it.
    pub uncertainty_m: f64,
    /// `None` for a stable equilibrium (positive definite stiffness), else the pose
    /// direction (full six components, largest entry 1) of its most negative stiffness.
    pub unstable_direction: Option<[f64; 6]>,
    /// Every cable's `(H, V)`.
    pub forces: Vec<(f64, f64)>,
}

impl Converged {
    /// Whether the equilibrium is stable.
    pub fn stable(&self) -> bool {
        self.unstable_direction.is_none()
    }
}

/// The symmetric part `K_s` (leading `n × n` block) of the stiffness in the generalised
/// coordinates, `K = −∂Q/∂q` with `Q` = the force and the moment along each angle's axis
/// `e_k` (columns of `E(α)`; the moment itself vanishes at the equilibrium), from the wrench
/// Jacobian `jac = ∂[F ; M]/∂(r, α)` and `E(α)`.
fn symmetric_stiffness(jac: &Matrix6<f64>, e: &Matrix3<f64>, rows: &[usize]) -> [[f64; 6]; 6] {
    let n = rows.len();
    let mut k = [[0.0; 6]; 6];
    for (a, &ra) in rows.iter().enumerate() {
        for (b, &cb) in rows.iter().enumerate() {
            k[a][b] = -if ra < 3 {
                jac[(ra, cb)]
            } else {
                (0..3).map(|j| e[(j, ra - 3)] * jac[(3 + j, cb)]).sum()
            };
        }
    }
    let mut sym = [[0.0; 6]; 6];
    for a in 0..n {
        for b in 0..n {
            sym[a][b] = (k[a][b] + k[b][a]) * 0.5;
        }
    }
    sym
}

/// Stability of the equilibrium with symmetric stiffness `sym` ([`symmetric_stiffness`]):
/// `K` must be positive definite on the pattern — `K_s` has no eigenvalue below `−1e-9` of
/// the largest. `None` if it is, else the eigenvector of the most negative eigenvalue as a
/// pose direction.
///
/// The usual case costs one Cholesky factorisation: the largest eigenvalue is at least
/// `‖K_s‖_F / √n`, so if `K_s + 1e-9 ‖K_s‖_F/√n · I` is positive definite the equilibrium
/// is stable; only otherwise the eigen-decomposition decides (and gives the direction).
fn unstable_direction(sym: &[[f64; 6]; 6], rows: &[usize]) -> Option<[f64; 6]> {
    let n = rows.len();
    let frobenius: f64 = sym[..n].iter().flat_map(|r| &r[..n]).map(|x| x * x).sum();
    let shift = 1e-9 * (frobenius / n.max(1) as f64).sqrt();
    if positive_definite(sym, n, shift) {
        return None;
    }
    let sym = nalgebra::DMatrix::from_fn(n, n, |a, b| sym[a][b]);
    let eig = sym.symmetric_eigen();
    let top = eig.eigenvalues.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let (worst, value) =
        (eig.eigenvalues.iter().enumerate()).fold((0, f64::INFINITY), |a, (i, v)| {
            if *v < a.1 {
                (i, *v)
            } else {
                a
            }
        });
    if value >= -1e-9 * top {
        return None;
    }
    let v = eig.eigenvectors.column(worst);
    let big = v.iter().fold(0.0_f64, |a, x| a.max(x.abs())).max(1e-300);
    let mut out = [0.0; 6];
    for (c, &k) in rows.iter().enumerate() {
        out[k] = v[c] / big;
    }
    Some(out)
}

/// Whether the leading `n × n` block of the symmetric `a` plus `shift · I` is positive
/// definite (its Cholesky factorisation has positive pivots).
fn positive_definite(a: &[[f64; 6]; 6], n: usize, shift: f64) -> bool {
    let mut l = [[0.0; 6]; 6];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i][j] + if i == j { shift } else { 0.0 };
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                // Also false for NaN.
                if s.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                    return false;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    true
}

/// A bound on how far the pose could move within the residual tolerance `tol`: `tol / σ_min`
/// of the pattern's `n × n` Jacobian (the leading block of `padded`, whose other diagonal
/// entries are 1). Exact (singular values) only where the cheap upper bound
/// `tol ‖J⁻¹‖_F ≥ tol / σ_min` exceeds `limit`, so the comparison with `limit` is the exact
/// one's; infinite for a singular `J`.
fn uncertainty(padded: &Matrix6<f64>, n: usize, tol: f64, limit: f64) -> f64 {
    if let Some(inv) = padded.try_inverse() {
        let fro = inv.view((0, 0), (n, n)).norm();
        if tol * fro <= limit {
            return tol * fro;
        }
    }
    let sv = padded.view((0, 0), (n, n)).clone_owned().singular_values();
    tol / sv.iter().fold(f64::INFINITY, |a, v| a.min(*v))
}

/// `a × b`, as nalgebra's `cross` computes it.
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a · b`, as nalgebra's `dot` computes it.
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a x = b` by Gaussian elimination with partial pivoting: nalgebra's `LU::new` and
/// `LU::solve` operation for operation (the same values), on the fixed 6 × 6 (no
/// permutation sequence, no views). `None` for a zero pivot.
fn lu_solve(mut a: Matrix6<f64>, mut b: Vector6<f64>) -> Option<Vector6<f64>> {
    let mut swaps = [(0, 0); 6];
    let mut count = 0;
    for i in 0..6 {
        // The first entry of largest magnitude on or below the diagonal.
        let mut piv = i;
        for r in i + 1..6 {
            if a[(r, i)].abs() > a[(piv, i)].abs() {
                piv = r;
            }
        }
        let diag = a[(piv, i)];
        if diag == 0.0 {
            continue;
        }
        if piv != i {
            swaps[count] = (i, piv);
            count += 1;
            for k in 0..=i {
                a.swap((i, k), (piv, k));
            }
        }
        let inv = 1.0 / diag;
        for r in i + 1..6 {
            a[(r, i)] *= inv;
        }
        for k in i + 1..6 {
            a.swap((i, k), (piv, k));
            let p = a[(i, k)];
            for r in i + 1..6 {
                a[(r, k)] += -p * a[(r, i)];
            }
        }
    }
    for &(i, j) in &swaps[..count] {
        b.swap_rows(i, j);
    }
    for i in 0..5 {
        let c = b[i];
        for r in i + 1..6 {
            b[r] += -c * a[(r, i)];
        }
    }
    for i in (0..6).rev() {
        let diag = a[(i, i)];
        if diag == 0.0 {
            return None;
        }
        let c = b[i] / diag;
        b[i] = c;
        for r in 0..i {
            b[r] += -c * a[(r, i)];
        }
    }
    Some(b)
}

impl Joint {
    /// Newton from pose `q0` and cable forces `hv0` (one `(H, V)` per cable); `None` if it
    /// does not converge (the caller falls back).
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        robot: &Robot,
        solvers: &[CableSolver],
        lengths: &[f64],
        load: &Load,
        q0: &[f64; 6],
        hv0: &[(f64, f64)],
        settings: &SagFkSettings,
        iterations: &mut usize,
    ) -> Option<Converged> {
        let rows = robot.motion().rows();
        let m = robot.cable_count();
        let up = CablePlane::up(robot.gravity_m_s2())?;
        if self.lanes.len() != m {
            self.lanes = vec![placeholder(); m];
        }
        for (lane, &(h, v)) in self.lanes.iter_mut().zip(hv0) {
            (lane.h, lane.v) = (h, v);
        }
        self.joined = false;
        let mut q = *q0;
        let mut f = self.evaluate(robot, solvers, lengths, load, &q, &up)?;
        let w_scale = f.1.max(1.0);
        let tol = settings.relative_tolerance * w_scale;
        let merit = |f: &(Vector6<f64>, f64), lanes: &[Lane]| {
            let eq = rows.iter().map(|&k| f.0[k] * f.0[k]).sum::<f64>().sqrt();
            let end = lanes.iter().fold(0.0_f64, |a, l| a.max(l.relative));
            (eq, eq / w_scale + end)
        };
        let (mut eq, mut score) = merit(&f, &self.lanes);
        let start = *iterations;
        loop {
            let end = self.lanes.iter().fold(0.0_f64, |a, l| a.max(l.relative));
            if eq <= tol && end <= 1e-13 {
                let pose = Pose::from_slice(&q).ok()?;
                // How far the pose could move within the tolerance: the tolerance over the
                // smallest stiffness (singular value of the equilibrium's pose Jacobian).
                let (jac, _, full) = self.reduced(robot, &f.0, rows)?;
                let n = rows.len();
                let sym = symmetric_stiffness(&full, &self.rate, rows);
                let limit = settings.indeterminate_m;
                // Both tests by one Cholesky factorisation where they pass with a margin: on
                // the full pattern `K = −diag(I, Eᵀ) J` with `‖E‖₂ ≤ ‖E‖_F = √3`, and
                // `‖K x‖ ≥ xᵀ K_s x`, so `K_s − √3 tol/limit · I` positive definite means a
                // stable equilibrium with `tol/σ_min(J) < limit`.
                let (uncertainty_m, unstable) =
                    if n == 6 && positive_definite(&sym, n, -(3f64.sqrt()) * tol / limit) {
                        (limit, None)
                    } else {
                        let u = uncertainty(&jac, n, tol, limit);
                        (u, unstable_direction(&sym, rows))
                    };
                return Some(Converged {
                    pose,
                    iterations: *iterations - start,
                    residual_n: eq,
                    uncertainty_m,
                    unstable_direction: unstable,
                    forces: self.lanes.iter().map(|l| (l.h, l.v)).collect(),
                });
            }
            if *iterations - start >= settings.max_iterations {
                return None;
            }
            *iterations += 1;
            let dq = self.step(robot, &f.0, rows)?;
            let big = dq.iter().fold(0.0_f64, |a, d| a.max(d.abs()));
            let mut alpha = if big > settings.max_step {
                settings.max_step / big
            } else {
                1.0
            };
            self.force_steps(&dq, rows);
            self.saved.clear();
            self.saved.extend(self.lanes.iter().map(|l| (l.h, l.v)));
            let mut accepted = None;
            for _ in 0..12 {
                let mut trial = q;
                for (c, &k) in rows.iter().enumerate() {
                    trial[k] += alpha * dq[c];
                }
                let steps = self.saved.iter().zip(&self.steps);
                for (lane, (&(h, v), d)) in self.lanes.iter_mut().zip(steps) {
                    lane.h = h + alpha * d.x;
                    lane.v = v + alpha * d.y;
                }
                if let Some(ft) = self.evaluate(robot, solvers, lengths, load, &trial, &up) {
                    let (e2, s2) = merit(&ft, &self.lanes);
                    if s2 < score {
                        accepted = Some((trial, ft, e2, s2));
                        break;
                    }
                }
                alpha *= 0.5;
            }
            let (trial, ft, e2, s2) = accepted?;
            q = trial;
            f = ft;
            (eq, score) = (e2, s2);
            if !self.known.is_empty() {
                let pose = Pose::from_slice(&q).ok()?;
                if self
                    .known
                    .iter()
                    .any(|k| super::pose_gap(k, &pose) <= super::JOIN_RADIUS)
                {
                    self.joined = true;
                    return None;
                }
            }
        }
    }

    /// Every cable at the pose `q` and its current `(H, V)`: the total wrench (six rows) and
    /// `‖w‖`; `None` if a cable has no plane or its equations are singular there.
    fn evaluate(
        &mut self,
        robot: &Robot,
        solvers: &[CableSolver],
        lengths: &[f64],
        load: &Load,
        q: &[f64; 6],
        up: &Vector3<f64>,
    ) -> Option<(Vector6<f64>, f64)> {
        let pose = Pose::from_slice(q).ok()?;
        let (rotation, rate) = rotation_and_rate(q[3], q[4], q[5]);
        (self.rotation, self.rate) = (rotation, rate);
        let rot = Rotation3::from_matrix_unchecked(rotation);
        let w6 = external_wrench(robot, &rot, load);
        let mut total = w6;
        for (((lane, c), solver), &l0) in (self.lanes.iter_mut())
            .zip(robot.cables())
            .zip(solvers)
            .zip(lengths)
        {
            let rb = rot * c.attachment_m;
            let plane = CablePlane::with_up(&c.anchor_m, &(pose.position_m + rb), up)?;
            let (w, cc) = solver.model.effective(&solver.params);
            if !(lane.h.is_finite() && lane.v.is_finite() && lane.h >= 0.0) {
                return None;
            }
            let it = integrals(lane.h, lane.v, l0, w);
            let (e, j) = end_point_jacobian_from(&it, lane.h, lane.v, l0, cc);
            let residual = Vector2::new(e.x - plane.x_m, e.y - plane.z_m);
            let ehv = Matrix2::new(j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)]);
            let det = ehv.determinant();
            if det.abs().partial_cmp(&(1e-12 * ehv.norm_squared()))
                != Some(std::cmp::Ordering::Greater)
            {
                return None;
            }
            let stiffness = ehv.try_inverse()?;
            let d_force = plane.force_point_jacobian(lane.h, &stiffness);
            let force = plane.force_on_platform(lane.h, lane.v);
            let mom = rb.cross(&force);
            for k in 0..3 {
                total[k] += force[k];
                total[k + 3] += mom[k];
            }
            lane.plane = plane;
            lane.rb = rb;
            lane.it = it;
            lane.residual = residual;
            lane.stiffness = stiffness;
            lane.d_force = d_force;
            lane.force = force;
            lane.relative = residual.x.abs().max(residual.y.abs()) / plane.chord_m();
            let finite = residual.iter().chain(d_force.iter()).all(|x| x.is_finite());
            if !finite {
                return None;
            }
        }
        Some((total, w6.norm()))
    }

    /// `δq` of the reduced system `J δq = −F − Σ [g_i ; R b_i × g_i]` at the lanes' pose.
    fn step(&self, robot: &Robot, f: &Vector6<f64>, rows: &[usize]) -> Option<[f64; 6]> {
        let (reduced, r, _) = self.reduced(robot, f, rows)?;
        let d = lu_solve(reduced, r)?;
        let out: [f64; 6] = d.into();
        out.iter().all(|x| x.is_finite()).then_some(out)
    }

    /// The reduced system's matrix `J` (the pattern's rows and columns in the leading
    /// `n × n` block, the identity in the rest; finite), its right-hand side (zero past `n`),
    /// and the full 6 × 6 `∂[F ; M]/∂(r, α)`, at the lanes' pose.
    ///
    /// With `X = [R b]×` and `K = ∂f/∂p` per cable, `∂p/∂α = −X E`, so
    /// `∂F/∂(r, α) = Σ [K, −K X E]` and `∂M/∂(r, α) = Σ [X K, ([f]× X − X K X) E]`: four
    /// 3 × 3 sums, `E` applied once.
    fn reduced(
        &self,
        robot: &Robot,
        f: &Vector6<f64>,
        rows: &[usize],
    ) -> Option<(Matrix6<f64>, Vector6<f64>, Matrix6<f64>)> {
        // The four sums as plain arrays (`[row][column]`), entry by entry: column j of X K is
        // rb × (column j of K), row a of K X is −(rb × k_a)ᵀ (k_a the rows of K), column j
        // of X K X is rb × (column j of K X), and [f]× [rb]× = rb fᵀ − (f·rb) I.
        let mut sum_k = [[0.0; 3]; 3];
        let mut sum_xk = [[0.0; 3]; 3];
        let mut sum_kx = [[0.0; 3]; 3];
        let mut sum_turn = [[0.0; 3]; 3];
        let mut rhs = -f;
        for lane in &self.lanes {
            let k = &lane.d_force;
            let (fo, rb) = (lane.force.into(), lane.rb.into());
            let mut kx = [[0.0; 3]; 3];
            for a in 0..3 {
                let column = [k[(0, a)], k[(1, a)], k[(2, a)]];
                let xk = cross(rb, column);
                let row = cross(rb, [k[(a, 0)], k[(a, 1)], k[(a, 2)]]);
                for j in 0..3 {
                    sum_k[j][a] += column[j];
                    sum_xk[j][a] += xk[j];
                    kx[a][j] = -row[j];
                    sum_kx[a][j] += kx[a][j];
                }
            }
            let d = dot(fo, rb);
            for j in 0..3 {
                let xkx = cross(rb, [kx[0][j], kx[1][j], kx[2][j]]);
                for a in 0..3 {
                    let fx = rb[a] * fo[j] - if a == j { d } else { 0.0 };
                    sum_turn[a][j] += fx - xkx[a];
                }
            }
            let sr = lane.stiffness * lane.residual;
            let g = lane.plane.x_hat * sr.x + lane.plane.z_hat * sr.y;
            let gm = lane.rb.cross(&g);
            for a in 0..3 {
                rhs[a] -= g[a];
                rhs[a + 3] -= gm[a];
            }
        }
        let matrix = |m: [[f64; 3]; 3]| Matrix3::from_fn(|a, b| m[a][b]);
        let (sum_k, sum_xk, sum_kx, sum_turn) = (
            matrix(sum_k),
            matrix(sum_xk),
            matrix(sum_kx),
            matrix(sum_turn),
        );
        // The platform weight's moment (R c) × m g turns with the platform:
        // ∂/∂α_j = (e_j × R c) × m g = [m g]× [R c]× e_j.
        let fg = robot.platform().mass_kg * robot.gravity_m_s2();
        let rc = self.rotation * robot.platform().com_m;
        let mut weight = rc * fg.transpose();
        let d = fg.dot(&rc);
        for a in 0..3 {
            weight[(a, a)] -= d;
        }
        let e = &self.rate;
        let force_angle = -(sum_kx * e);
        let moment_angle = (sum_turn + weight) * e;
        let mut jac = Matrix6::<f64>::zeros();
        jac.fixed_view_mut::<3, 3>(0, 0).copy_from(&sum_k);
        jac.fixed_view_mut::<3, 3>(3, 0).copy_from(&sum_xk);
        jac.fixed_view_mut::<3, 3>(0, 3).copy_from(&force_angle);
        jac.fixed_view_mut::<3, 3>(3, 3).copy_from(&moment_angle);
        let (reduced, r) = if rows.len() == 6 {
            (jac, rhs)
        } else {
            let mut reduced = Matrix6::identity();
            let mut r = Vector6::zeros();
            for (a, &ra) in rows.iter().enumerate() {
                r[a] = rhs[ra];
                for (b, &rb) in rows.iter().enumerate() {
                    reduced[(a, b)] = jac[(ra, rb)];
                }
            }
            (reduced, r)
        };
        let finite = reduced
            .as_slice()
            .iter()
            .chain(r.as_slice())
            .all(|x| x.is_finite());
        finite.then_some((reduced, r, jac))
    }

    /// Each cable's `δ(H, V) = S ([x̂ᵀ ; ẑᵀ] δp − r)` for the pose step `dq`, into
    /// `self.steps`.
    fn force_steps(&mut self, dq: &[f64; 6], rows: &[usize]) {
        let mut dr = Vector3::zeros();
        let mut da = Vector3::zeros();
        for (c, &k) in rows.iter().enumerate() {
            if k < 3 {
                dr[k] = dq[c];
            } else {
                da[k - 3] = dq[c];
            }
        }
        let omega = self.rate * da;
        self.steps.clear();
        self.steps.extend(self.lanes.iter().map(|l| {
            let dp = dr + omega.cross(&l.rb);
            let de = Vector2::new(l.plane.x_hat.dot(&dp), l.plane.z_hat.dot(&dp));
            l.stiffness * (de - l.residual)
        }));
    }

    /// The cables at the converged state, with every SPEC §1 quantity.
    pub fn cables(
        &self,
        solvers: &[CableSolver],
        lengths: &[f64],
        iterations: usize,
    ) -> Vec<CableSolution> {
        self.lanes
            .iter()
            .zip(solvers)
            .zip(lengths)
            .map(|((l, s), &l0)| {
                let st = CableState {
                    h_n: l.h,
                    v_n: l.v,
                    length_m: l0,
                };
                s.solution_from(
                    st,
                    &l.it,
                    (l.plane.x_m, l.plane.z_m),
                    l.relative,
                    iterations,
                )
            })
            .collect()
    }
}

fn placeholder() -> Lane {
    Lane {
        h: 0.0,
        v: 0.0,
        plane: CablePlane {
            anchor_m: Vector3::zeros(),
            x_hat: Vector3::x(),
            z_hat: Vector3::z(),
            x_m: 1.0,
            z_m: 0.0,
        },
        rb: Vector3::zeros(),
        it: integrals(1.0, 0.0, 1.0, 0.0),
        residual: Vector2::zeros(),
        stiffness: Matrix2::zeros(),
        d_force: Matrix3::zeros(),
        force: Vector3::zeros(),
        relative: f64::NAN,
    }
}
