//! Forward kinematics with straight cables (SPEC §3.1, §7.2): the pose whose chord lengths
//! equal the given lengths, by Levenberg–Marquardt on the length residuals `|l_i(x)| − L_i`
//! over the motion pattern's pose components, with the analytic Jacobian. A cable over a
//! pulley has the length `r β + |M_i − C_i|` ([`super::pulley`]), whose gradient is again
//! `−u_i`.
//!
//! **Start (SPEC §7.2).** Without a guess the solve does not rely on the anchors' layout: a
//! closed-form linear estimate of the position from the squared-length equations with the
//! orientation at zero, `|c_i − r|² = L_i²`, `c_i = a_i − b_i`. Subtracting their mean
//! removes `|r|²`:
//!
//! ```text
//! 2 (c_i − c̄)ᵀ d = |c_i − c̄|² − mean|c − c̄|² − (L_i² − mean L²),     r = c̄ + d
//! ```
//!
//! a linear least-squares problem. Its directions with little spread of the anchors (all
//! anchors of a suspended robot at nearly one height: the vertical) are fixed by the mean
//! equation `|d|² = mean L² − mean|c − c̄|²` instead, which has two roots — one on each side
//! of the anchors. Newton (Levenberg–Marquardt) runs from each root, and from a few rotated
//! and shifted restarts if neither converges. When two distinct poses fit the lengths the
//! status is [`FkStatus::Ambiguous`] and the other pose is in
//! [`FkSolution::alternative`] (the sagging forward problem, which knows the load, keeps the
//! one whose weight the cables can hold).
//!
//! **Cost.** A trial step is judged by its length residuals alone; only an accepted one
//! accumulates `JᵀJ` (its upper triangle, over all six components) and `Jᵀr` cable by cable
//! from them (no `m × n` matrix). The damped `n × n` normal equations are solved by Cholesky
//! (unrolled for each `n`). The only allocation is one scratch vector of residuals per solve.

// Dense kernels over fixed arrays read more clearly with index loops.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::Pose;
use crate::{PoseError, Robot};

crate::named_enum! {
    /// Outcome of a forward-kinematics solve.
    pub enum FkStatus: "forward kinematics status", success = Converged {
        /// Residual below the tolerance.
        Converged = "converged",
        /// Iteration limit reached; the pose is the best found.
        MaxIterations = "max_iterations",
        /// The Jacobian lost rank (the lengths do not determine the pose here).
        Singular = "singular",
        /// Two distinct poses fit the lengths (the other is in the solution's
        /// `alternative`).
        Ambiguous = "ambiguous",
        /// Sagging forward problem: the only equilibrium found is unstable (the platform
        /// would not rest there).
        Unstable = "unstable",
    }
}

/// Settings of [`forward_kinematics`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkSettings {
    /// Stop when the largest length residual is below this, m. Default `1e-12`: far below
    /// any winch resolution, still above round-off for 10–100 m cables.
    pub tolerance_m: f64,
    /// Iteration limit per start. Default 100 (converged poses take 3–10).
    pub max_iterations: usize,
    /// Damping increases tried per iteration before the solve gives up. Default 30.
    pub max_damping_tries: usize,
    /// Two solutions closer than this (m or rad, largest component) are the same pose.
    /// Default `1e-6`.
    pub distinct_m: f64,
}

impl Default for FkSettings {
    fn default() -> Self {
        FkSettings {
            tolerance_m: 1e-12,
            max_iterations: 100,
            max_damping_tries: 30,
            distinct_m: 1e-6,
        }
    }
}

/// A forward-kinematics result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkSolution {
    /// The pose found (components outside the motion pattern are 0).
    pub pose: Pose,
    /// Status.
    pub status: FkStatus,
    /// Largest `| |l_i| − L_i |`, m.
    pub residual_m: f64,
    /// Iterations used (all starts).
    pub iterations: usize,
    /// With [`FkStatus::Ambiguous`]: the other pose that fits the lengths.
    pub alternative: Option<Pose>,
}

/// The starts of a default solve: the linear estimate's one or two roots (see the module
/// docs), as full poses with zero orientation; `None` entries are unused.
pub fn default_starts(robot: &Robot, lengths_m: &[f64]) -> [Option<Pose>; 2] {
    let rows = robot.motion().rows();
    let pos: Vec<usize> = rows.iter().copied().filter(|&k| k < 3).collect();
    let m = robot.cable_count();
    let mf = m as f64;
    let c: Vec<Vector3<f64>> = (robot.cables().iter())
        .map(|c| {
            let mut v = c.anchor_m - c.attachment_m;
            for k in 0..3 {
                if !pos.contains(&k) {
                    v[k] = 0.0;
                }
            }
            v
        })
        .collect();
    let cbar = c.iter().sum::<Vector3<f64>>() / mf;
    let spread = c.iter().map(|ci| (ci - cbar).norm_squared()).sum::<f64>() / mf;
    let l2 = lengths_m.iter().map(|l| l * l).sum::<f64>() / mf;
    // Normal equations of 2 (c_i − c̄)ᵀ d = b_i.
    let mut normal = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for (ci, li) in c.iter().zip(lengths_m) {
        let e = ci - cbar;
        let b = e.norm_squared() - spread - (li * li - l2);
        normal += 4.0 * e * e.transpose();
        rhs += 2.0 * e * b;
    }
    let eig = SymmetricEigen::new(normal);
    let top = eig.eigenvalues.iter().fold(0.0_f64, |a, v| a.max(*v));
    let mut d = Vector3::zeros();
    let mut weak = None;
    for k in 0..3 {
        let v: Vector3<f64> = eig.eigenvectors.column(k).into();
        // A direction outside the pattern has no spread at all: skip it.
        if pos.iter().all(|&i| v[i].abs() < 1e-12) && v.norm() > 0.0 {
            continue;
        }
        let lam = eig.eigenvalues[k];
        if lam > 1e-2 * top && lam > 0.0 {
            d += v * (v.dot(&rhs) / lam);
        } else if weak.is_none() {
            weak = Some(v);
        }
    }
    let make = |d: Vector3<f64>| -> Option<Pose> {
        let r = cbar + d;
        let mut q = [0.0; 6];
        for &k in &pos {
            q[k] = r[k];
        }
        Pose::from_slice(&q).ok()
    };
    match weak {
        Some(v) => {
            let a2 = l2 - spread - d.norm_squared();
            let a = a2.max(0.0).sqrt();
            // The root below the anchors first (where a suspended robot hangs).
            let v = if v.z > 0.0 { -v } else { v };
            [
                make(d + v * a),
                (a > 0.0).then(|| make(d - v * a)).flatten(),
            ]
        }
        None => [make(d), None],
    }
}

/// The first default start ([`default_starts`]): the linear estimate's root on the
/// physical side of a suspended robot's anchors.
pub fn default_guess(robot: &Robot, lengths_m: &[f64]) -> Pose {
    default_starts(robot, lengths_m)[0].unwrap_or(Pose {
        position_m: Vector3::zeros(),
        angles_rad: Vector3::zeros(),
    })
}

/// `JᵀJ`, `Jᵀr`, `½‖r‖²` and `max |r_i|` of the length residuals at `q` (pattern columns).
struct Normal {
    jtj: [[f64; 6]; 6],
    jtr: [f64; 6],
    cost: f64,
    max_residual: f64,
}

/// One cable's length residual at a pose: `R b_i`, the unit vector `u_i` along the cable
/// toward the anchor (over a pulley: toward its leaving point) and `r_i = |l_i| − L_i`.
#[derive(Debug, Clone, Copy)]
struct CableFit {
    rb: Vector3<f64>,
    u: Vector3<f64>,
    r: f64,
}

/// The length residuals at `q`, into `fits` (one per cable): their `½‖r‖²`, `max |r_i|`
/// and `E(α)` — what a trial step needs to be accepted or rejected; [`normal_equations`]
/// completes them.
fn residuals(
    robot: &Robot,
    q: &[f64; 6],
    lengths: &[f64],
    fits: &mut Vec<CableFit>,
) -> (f64, f64, Matrix3<f64>) {
    let position = Vector3::new(q[0], q[1], q[2]);
    let (rot, e) = rotation_and_rate(q[3], q[4], q[5]);
    let (mut cost, mut max_residual) = (0.0, 0.0_f64);
    fits.clear();
    for (c, &len) in robot.cables().iter().zip(lengths) {
        let rb = rot * c.attachment_m;
        let (norm, u) = match &c.pulley {
            None => {
                let l = c.anchor_m - position - rb;
                let norm = l.norm();
                (norm, l / norm.max(1e-300))
            }
            // Over a pulley: L = rβ + |M − C|, ∂L/∂M = −u (kinematics::pulley). A point
            // inside the pulley has no length: the step is rejected.
            Some(pulley) => {
                let point = position + rb;
                match super::pulley::pulley_geometry(pulley, &c.anchor_m, &point) {
                    Ok(g) => (g.length_m(), g.direction),
                    Err(_) => (f64::NAN, Vector3::from_element(f64::NAN)),
                }
            }
        };
        let r = norm - len;
        cost += 0.5 * r * r;
        max_residual = max_residual.max(r.abs());
        fits.push(CableFit { rb, u, r });
    }
    (cost, max_residual, e)
}

/// The normal equations of the residuals `fits` (with their cost, largest residual and
/// `E(α)` from [`residuals`]); cost and largest residual infinite where something is not
/// finite.
fn normal_equations(
    robot: &Robot,
    fits: &[CableFit],
    e: &Matrix3<f64>,
    cost: f64,
    max_residual: f64,
) -> Normal {
    let rows = robot.motion().rows();
    let mut out = Normal {
        jtj: [[0.0; 6]; 6],
        jtr: [0.0; 6],
        cost,
        max_residual,
    };
    // All six components (fixed size: cheaper than the pattern's), the upper triangle of the
    // symmetric `JᵀJ`; the pattern's rows and columns below.
    let mut jtj = [[0.0; 6]; 6];
    let mut jtr = [0.0; 6];
    for &CableFit { rb, u, r } in fits {
        // ∂|l|/∂r = −u, ∂|l|/∂α_k = −(R b × u)·e_k.
        let m = e.transpose() * rb.cross(&u);
        let g = [-u.x, -u.y, -u.z, -m.x, -m.y, -m.z];
        for a in 0..6 {
            jtr[a] += g[a] * r;
            for b in a..6 {
                jtj[a][b] += g[a] * g[b];
            }
        }
    }
    for a in 1..6 {
        for b in 0..a {
            jtj[a][b] = jtj[b][a];
        }
    }
    if rows.len() == 6 {
        (out.jtj, out.jtr) = (jtj, jtr);
    } else {
        for (a, &ra) in rows.iter().enumerate() {
            out.jtr[a] = jtr[ra];
            for (b, &rb) in rows.iter().enumerate() {
                out.jtj[a][b] = jtj[ra][rb];
            }
        }
    }
    if !(out.cost.is_finite() && out.jtj.iter().flatten().all(|v| v.is_finite())) {
        out.cost = f64::INFINITY;
        out.max_residual = f64::INFINITY;
    }
    out
}

/// The rotation `R(α)` ([`Pose::rotation`]) and `E(α)` ([`super::euler_rate_matrix`]) from one
/// evaluation of the angles' sines and cosines, entry for entry the same values.
pub(crate) fn rotation_and_rate(roll: f64, pitch: f64, yaw: f64) -> (Matrix3<f64>, Matrix3<f64>) {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    let rot = Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    );
    let rate = Matrix3::new(cy * cp, -sy, 0.0, sy * cp, cy, 0.0, -sp, 0.0, 1.0);
    (rot, rate)
}

/// Solves the `n × n` symmetric positive definite system `a x = b` (Cholesky); `None` if
/// a pivot is not positive relative to `rel` times the largest diagonal entry.
fn cholesky_solve(a: &[[f64; 6]; 6], b: &[f64; 6], n: usize, rel: f64) -> Option<[f64; 6]> {
    // The size as a constant: the loops unroll.
    match n {
        6 => cholesky_solve_n::<6>(a, b, rel),
        5 => cholesky_solve_n::<5>(a, b, rel),
        4 => cholesky_solve_n::<4>(a, b, rel),
        3 => cholesky_solve_n::<3>(a, b, rel),
        2 => cholesky_solve_n::<2>(a, b, rel),
        1 => cholesky_solve_n::<1>(a, b, rel),
        _ => Some([0.0; 6]),
    }
}

fn cholesky_solve_n<const N: usize>(a: &[[f64; 6]; 6], b: &[f64; 6], rel: f64) -> Option<[f64; 6]> {
    // `s − Σ_k x_k y_k`, subtracting in the order of `k` (slices: no bounds checks).
    let minus = |s: f64, x: &[f64], y: &[f64]| x.iter().zip(y).fold(s, |s, (x, y)| s - x * y);
    let mut l = [[0.0; N]; N];
    let dmax = (0..N).fold(0.0_f64, |m, k| m.max(a[k][k]));
    for i in 0..N {
        for j in 0..i {
            l[i][j] = minus(a[i][j], &l[i][..j], &l[j][..j]) / l[j][j];
        }
        let s = minus(a[i][i], &l[i][..i], &l[i][..i]);
        if s.partial_cmp(&(rel * dmax)) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        l[i][i] = s.sqrt();
    }
    let mut y = [0.0; N];
    for i in 0..N {
        y[i] = minus(b[i], &l[i][..i], &y[..i]) / l[i][i];
    }
    let mut x = [0.0; 6];
    for i in (0..N).rev() {
        let mut s = y[i];
        for k in i + 1..N {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    Some(x)
}

/// A run ends after this many accepted steps in a row that decrease the cost by less than
/// [`STALL_DECREASE`] of itself (a solution decreases it quadratically).
const STALLED_STEPS: usize = 3;

/// See [`STALLED_STEPS`].
const STALL_DECREASE: f64 = 1e-9;

/// One Levenberg–Marquardt run from `start`: the pose, its status (converged, max
/// iterations or singular), largest residual and iterations.
fn solve_from(
    robot: &Robot,
    lengths: &[f64],
    start: &[f64; 6],
    settings: &FkSettings,
    fits: &mut Vec<CableFit>,
) -> ([f64; 6], FkStatus, f64, usize) {
    let rows = robot.motion().rows();
    let n = rows.len();
    let mut q = *start;
    let (cost, max_residual, e) = residuals(robot, &q, lengths, fits);
    let mut cur = normal_equations(robot, fits, &e, cost, max_residual);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    // Accepted steps in a row that left the cost practically unchanged: a local minimum
    // with a positive residual (e.g. the root of the linear estimate on the wrong side of
    // the anchors) ends the run instead of spending the iteration cap on it.
    let mut stalled = 0;
    while iterations < settings.max_iterations && stalled < STALLED_STEPS {
        if cur.max_residual <= settings.tolerance_m {
            return (q, FkStatus::Converged, cur.max_residual, iterations);
        }
        iterations += 1;
        let mut accepted = false;
        for _ in 0..settings.max_damping_tries {
            let mut a = cur.jtj;
            for k in 0..n {
                a[k][k] += lambda * cur.jtj[k][k].max(1e-9);
            }
            let mut g = [0.0; 6];
            for k in 0..n {
                g[k] = -cur.jtr[k];
            }
            let Some(step) = cholesky_solve(&a, &g, n, 1e-300) else {
                lambda *= 10.0;
                continue;
            };
            let mut trial = q;
            for (col, &k) in rows.iter().enumerate() {
                trial[k] += step[col];
            }
            // The residuals decide; the normal equations only for an accepted step (their
            // cost is the residuals' unless something is not finite).
            let next = trial.iter().all(|v| v.is_finite()).then(|| {
                let (cost, max_residual, e) = residuals(robot, &trial, lengths, fits);
                let cost = if cost.is_finite() {
                    cost
                } else {
                    f64::INFINITY
                };
                (cost <= cur.cost).then(|| normal_equations(robot, fits, &e, cost, max_residual))
            });
            if let Some(next) = next.flatten().filter(|next| next.cost <= cur.cost) {
                if cur.cost - next.cost <= STALL_DECREASE * cur.cost {
                    stalled += 1;
                } else {
                    stalled = 0;
                }
                q = trial;
                cur = next;
                lambda = (lambda * 0.2).max(1e-12);
                accepted = true;
                break;
            }
            lambda *= 10.0;
        }
        if !accepted {
            break;
        }
    }
    if cur.max_residual <= settings.tolerance_m {
        return (q, FkStatus::Converged, cur.max_residual, iterations);
    }
    // Rank of J: the smallest singular value below 1e-10 of the largest (squared: 1e-20).
    let zero = [0.0; 6];
    let status = if cur.cost.is_finite() && cholesky_solve(&cur.jtj, &zero, n, 1e-20).is_some() {
        FkStatus::MaxIterations
    } else {
        FkStatus::Singular
    };
    (q, status, cur.max_residual, iterations)
}

/// Restarts tried when neither root of the linear estimate converges: the first root
/// rotated about each axis by ±0.3 rad, and shifted by ±10 % of the mean length vertically.
fn restarts(robot: &Robot, first: &Pose, lengths: &[f64]) -> Vec<[f64; 6]> {
    let rows = robot.motion().rows();
    let mean = lengths.iter().sum::<f64>() / lengths.len() as f64;
    let base = first.to_array();
    let mut out = Vec::new();
    for k in 2..6 {
        if !rows.contains(&k) {
            continue;
        }
        let delta = if k == 2 { 0.1 * mean } else { 0.3 };
        for s in [1.0, -1.0] {
            let mut q = base;
            q[k] += s * delta;
            out.push(q);
        }
    }
    out
}

/// Solves forward kinematics for `lengths_m` (one per cable) from `guess`, or from the
/// default starts (module docs) without one, or when the guess does not converge.
pub fn forward_kinematics(
    robot: &Robot,
    lengths_m: &[f64],
    guess: Option<&Pose>,
    settings: &FkSettings,
) -> Result<FkSolution, PoseError> {
    solve(robot, lengths_m, guess, None, settings)
}

/// [`forward_kinematics`] without a guess from the given roots instead of
/// [`default_starts`]'s (e.g. those of them a caller that knows the load finds plausible;
/// `None` entries unused): the runs from them, then restarts from the first if neither
/// converges.
pub fn forward_kinematics_from(
    robot: &Robot,
    lengths_m: &[f64],
    roots: &[Option<Pose>; 2],
    settings: &FkSettings,
) -> Result<FkSolution, PoseError> {
    solve(robot, lengths_m, None, Some(roots), settings)
}

fn solve(
    robot: &Robot,
    lengths_m: &[f64],
    guess: Option<&Pose>,
    roots: Option<&[Option<Pose>; 2]>,
    settings: &FkSettings,
) -> Result<FkSolution, PoseError> {
    let m = robot.cable_count();
    if lengths_m.len() != m {
        return Err(PoseError::DimensionMismatch {
            expected: m,
            got: lengths_m.len(),
        });
    }
    for (i, &l) in lengths_m.iter().enumerate() {
        if !l.is_finite() || l < 0.0 {
            return Err(PoseError::NotFinite {
                component: format!("L{i}"),
                value: l,
            });
        }
    }
    if let Some(g) = guess {
        g.check_for(robot)?;
    }
    let mut iterations = 0;
    // The runs' scratch: each cable's residual at the trial pose.
    let mut fits = Vec::with_capacity(m);
    let mut best: Option<([f64; 6], FkStatus, f64)> = None;
    let keep = |q: [f64; 6], status: FkStatus, res: f64, best: &mut Option<_>| {
        let better = match best {
            None => true,
            Some((_, s, r)) => {
                (status == FkStatus::Converged && *s != FkStatus::Converged)
                    || (status == *s && res < *r)
            }
        };
        if better {
            *best = Some((q, status, res));
        }
    };
    if let Some(g) = guess {
        let (q, s, r, it) = solve_from(robot, lengths_m, &g.to_array(), settings, &mut fits);
        iterations += it;
        if s == FkStatus::Converged {
            return Ok(solution(q, s, r, iterations, None));
        }
        keep(q, s, r, &mut best);
    }
    // The default starts: both roots (to see whether two poses fit), then restarts.
    let starts = match roots {
        Some(r) => *r,
        None => default_starts(robot, lengths_m),
    };
    // The distinct converged poses and their residuals.
    let mut found: Vec<([f64; 6], f64)> = Vec::new();
    for start in starts.iter().flatten() {
        let (q, s, r, it) = solve_from(robot, lengths_m, &start.to_array(), settings, &mut fits);
        iterations += it;
        if s == FkStatus::Converged && !found.iter().any(|f| same(&f.0, &q, settings)) {
            found.push((q, r));
        }
        keep(q, s, r, &mut best);
    }
    if found.is_empty() {
        if let Some(first) = starts.iter().flatten().next() {
            for start in restarts(robot, first, lengths_m) {
                let (q, s, r, it) = solve_from(robot, lengths_m, &start, settings, &mut fits);
                iterations += it;
                keep(q, s, r, &mut best);
                if s == FkStatus::Converged {
                    found.push((q, r));
                    break;
                }
            }
        }
    }
    let (q, status, res) = match found.len() {
        0 => best.unwrap_or(([0.0; 6], FkStatus::Singular, f64::INFINITY)),
        1 => (found[0].0, FkStatus::Converged, found[0].1),
        _ => {
            let other = Pose::from_slice(&found[1].0).ok();
            return Ok(solution(
                found[0].0,
                FkStatus::Ambiguous,
                found[0].1,
                iterations,
                other,
            ));
        }
    };
    Ok(solution(q, status, res, iterations, None))
}

fn same(a: &[f64; 6], b: &[f64; 6], settings: &FkSettings) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= settings.distinct_m)
}

/// The local least-squares fit from `start` alone (one Levenberg–Marquardt run, no restarts):
/// for a caller that knows which side it wants, e.g. the sagging forward problem, whose
/// lengths fit no straight pose exactly. `lengths_m` must have one entry per cable.
pub fn local_fit(
    robot: &Robot,
    lengths_m: &[f64],
    start: &Pose,
    settings: &FkSettings,
) -> FkSolution {
    let (q, status, residual, iterations) = solve_from(
        robot,
        lengths_m,
        &start.to_array(),
        settings,
        &mut Vec::new(),
    );
    solution(q, status, residual, iterations, None)
}

fn solution(
    q: [f64; 6],
    status: FkStatus,
    residual_m: f64,
    iterations: usize,
    alternative: Option<Pose>,
) -> FkSolution {
    // Every accepted iterate is finite (the runs reject non-finite trials).
    let pose = Pose::from_slice(&q).unwrap_or(Pose {
        position_m: Vector3::zeros(),
        angles_rad: Vector3::zeros(),
    });
    FkSolution {
        pose,
        status,
        residual_m,
        iterations,
        alternative,
    }
}
