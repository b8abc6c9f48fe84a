//! Tangent stiffness of the platform at fixed unstrained cable lengths, its compliance and
//! its natural frequencies (SPEC §7.5).
//!
//! ```text
//! K = −∂(w_cables + w_load)/∂x    at fixed L0,    x = (δr, δθ),  R' = exp([δθ]×) R
//! ```
//!
//! is minus the pose Jacobian of the equilibrium residual ([`super::equilibrium`]) with the
//! rotation increments taken as small rotations about the base axes. Rows are the wrench
//! `[f ; m]` in B about `O_p`, columns the translation (m) and the rotation (rad); `K δx = δw`
//! is the first-order response of the platform to a small extra wrench `δw` with the winches
//! locked. Per cable (`K_i = −∂f_i/∂p_i`, [`crate::cable::CablePlane::force_jacobian`]):
//!
//! - **in-plane**: the catenary's exact 2-D tangent flexibility `∂(x_m, z_m)/∂(H, V)` at fixed
//!   `L0` (Irvine's elastic catenary, [`crate::cable::elastic_catenary`]) inverted. For a
//!   massless elastic cable this is `EA/L0` along the chord and `τ/L` across it; sag makes a
//!   long cable much softer along its chord than `EA/L0` (Irvine's λ²).
//! - **out of plane**: the cable plane turns about the vertical through the anchor, `H/x_m`
//!   (`τ/L` for a straight cable).
//! - **geometric terms of the rotation**: `−[f_i]×[R b_i]×` (the pull's moment arm turns) and
//!   the weight's `−[m g]×[R c]×` with an offset centre of mass.
//!
//! **Symmetry.** Every per-cable `K_i` is symmetric (the end-point map of a cable derives
//! from its complementary energy: `∂x_m/∂V = ∂z_m/∂H`), and so are the translational and
//! coupling blocks of `K`. The rotational block's geometric part
//! `−Σ [f_i]×[p_i]× − [m g]×[R c]×` (`p_i = R b_i`; `[a]×[b]× = b aᵀ − (a·b) I`) has the
//! antisymmetric part `½ [M]×`, with `M = Σ p_i × f_i + (R c) × m g` the moment about `O_p` of
//! the cable pulls and the weight, so exactly `K − Kᵀ = [[0, 0], [0, [M]×]]`. At an
//! equilibrium `M = −m_ext`: `K` is symmetric under conservative loads (gravity, an offset
//! COM, a payload, a constant force at `O_p`) and `K − Kᵀ = −[m_ext]×` when a constant
//! external moment (not conservative on SO(3)) is balanced; off equilibrium (decoupled sag
//! IK) `M` is whatever moment the IK leaves.
//!
//! **Natural frequencies.** `K φ = ω² M φ` with the platform's mass matrix at the pose
//! ([`crate::dynamics::RigidBody::mass_matrix`], centre-of-mass offset included), pattern rows
//! only. The modes use the symmetric part of `K` (`K` itself when symmetric; the report gives
//! the asymmetry). An eigenvalue `ω² ≤ 0` is an unstable (divergent) direction: it is
//! reported as the negative frequency `−√|ω²|/2π`.
//!
//! **Smallest translational stiffness.** A force `F d` at `O_p` (unit direction `d`, no
//! moment, the platform free to rotate) moves `O_p` along `d` by `F dᵀ C_tt d` with
//! `C = K⁻¹`; the stiffness along `d` is `1/(dᵀ C_tt d)`, the smallest over all `d` is
//! `1/λ_max(sym C_tt)` (translation rows of the pattern).
//!
//! Everything here is allocation-free: fixed 6 × 6 matrices whose top-left `n × n` block holds
//! the pattern's rows (padded with the identity where a factorisation needs it).

use nalgebra::{Matrix6, Vector3, Vector6};

use super::equilibrium::{CablePull, WrenchJacobian};
use crate::cable::pulley::{PulleyCable, PulleySolution};
use crate::cable::{CablePlane, CableSolution, CableSolver, CableStatus};
use crate::model::Motion;
use crate::{Pose, Robot};

/// Why a stiffness cannot be computed at a pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StiffnessIssue {
    /// A taut cable without a finite stiffness: inextensible and massless (straight cables,
    /// or an elastic model of a cable with no Young's modulus). The platform is rigid.
    Rigid {
        /// The cable.
        cable: usize,
    },
    /// A cable whose solution is not usable (not converged, or singular equations).
    Cable {
        /// The cable.
        cable: usize,
        /// Its status.
        status: CableStatus,
    },
    /// The pose has no cable plane for this cable (non-finite numbers or a zero chord).
    Geometry {
        /// The cable.
        cable: usize,
    },
}

/// `K` (6 × 6, all rows and columns, see the module docs) at `pose` for cables solved there
/// (`cables[i]` by `solvers[i]`, e.g. by the inverse kinematics: their `L0` are the lengths
/// held fixed). A converged cable with zero tension (a massless cable at `τ_min = 0`) counts
/// as slack: it cannot push, so it adds nothing. A cable over a guide pulley (SPEC §7.3)
/// takes its pull and its stiffness from `pulley(i)`, its solution over the pulley
/// ([`pulley::sensitivity`]: the free span's start moves with the swivel and the wrap);
/// `|_| None` for a robot without pulleys.
pub fn tangent_stiffness<'a>(
    robot: &Robot,
    pose: &Pose,
    solvers: &[CableSolver],
    cables: &[CableSolution],
    pulley: impl Fn(usize) -> Option<&'a PulleySolution>,
) -> Result<Matrix6<f64>, StiffnessIssue> {
    let rot = pose.rotation();
    let mut jac = WrenchJacobian::base_axes();
    let up = CablePlane::up(robot.gravity_m_s2());
    for (i, c) in robot.cables().iter().enumerate() {
        let rb = rot * c.attachment_m;
        let point = pose.position_m + rb;
        let sol = &cables[i];
        let unusable = |status| {
            if status == CableStatus::Converged && is_rigid(&solvers[i]) {
                StiffnessIssue::Rigid { cable: i }
            } else {
                StiffnessIssue::Cable { cable: i, status }
            }
        };
        let pull = if c.pulley.is_some() {
            let ps = pulley(i).ok_or(StiffnessIssue::Cable {
                cable: i,
                status: sol.status,
            })?;
            let up = up.ok_or(StiffnessIssue::Geometry { cable: i })?;
            let cable = PulleyCable::of(c, &solvers[i], up).ok_or(StiffnessIssue::Cable {
                cable: i,
                status: ps.status,
            })?;
            if ps.status == CableStatus::Converged && ps.span.tension_n == 0.0 {
                CablePull::slack()
            } else {
                CablePull::over_pulley(&cable, &point, ps).ok_or_else(|| unusable(ps.status))?
            }
        } else {
            let plane = up
                .and_then(|up| CablePlane::with_up(&c.anchor_m, &point, &up))
                .ok_or(StiffnessIssue::Geometry { cable: i })?;
            if sol.status == CableStatus::Converged && sol.tension_n == 0.0 {
                CablePull::slack()
            } else {
                CablePull::new(&plane, &solvers[i], sol).ok_or_else(|| unusable(sol.status))?
            }
        };
        jac.add_cable(&rb, &pull);
    }
    jac.add_weight(robot, &rot);
    Ok(-jac.matrix)
}

fn is_rigid(solver: &CableSolver) -> bool {
    let (w, c) = solver.model.effective(&solver.params);
    w == 0.0 && c == 0.0
}

/// An `n × n` block of the pattern's rows and columns, stored top-left in a 6 × 6 matrix
/// (the rest zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatternMatrix {
    /// Rows/columns `0..n` hold the block.
    pub matrix: Matrix6<f64>,
    /// The pattern's dimension.
    pub n: usize,
}

impl PatternMatrix {
    /// The pattern rows and columns of `m6`.
    pub fn reduce(motion: Motion, m6: &Matrix6<f64>) -> PatternMatrix {
        let rows = motion.rows();
        let mut matrix = Matrix6::zeros();
        for (a, &ra) in rows.iter().enumerate() {
            for (b, &rb) in rows.iter().enumerate() {
                matrix[(a, b)] = m6[(ra, rb)];
            }
        }
        PatternMatrix {
            matrix,
            n: rows.len(),
        }
    }

    /// `(i, j)` of the block.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.matrix[(i, j)]
    }

    /// The block padded with the identity outside it (same inverse, factorisations on the
    /// block).
    fn padded(&self) -> Matrix6<f64> {
        let mut m = self.matrix;
        for k in self.n..6 {
            m[(k, k)] = 1.0;
        }
        m
    }

    /// `‖B − Bᵀ‖_F / ‖B‖_F` (0 for a symmetric block, 0 for a zero block).
    pub fn asymmetry(&self) -> f64 {
        let a = self.matrix - self.matrix.transpose();
        let norm = self.matrix.norm();
        if norm > 0.0 {
            a.norm() / norm
        } else {
            0.0
        }
    }

    /// `x` with `B x = b` (first `n` entries of `b`); `None` if `B` is singular.
    pub fn solve(&self, b: &Vector6<f64>) -> Option<Vector6<f64>> {
        let mut rhs = *b;
        for k in self.n..6 {
            rhs[k] = 0.0;
        }
        let x = self.padded().lu().solve(&rhs)?;
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

/// What [`analyse`] finds from `K` and `M` on the pattern's rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessAnalysis {
    /// Natural frequencies `√(ω²)/2π`, Hz, ascending (first `n`); an unstable direction
    /// (`ω² ≤ 0`) as `−√|ω²|/2π`.
    pub frequencies_hz: [f64; 6],
    /// Whether every `ω² > 0` (the symmetric part of `K` is positive definite).
    pub stable: bool,
    /// Smallest translational stiffness along any direction, N/m (see the module docs); 0
    /// when `K` is singular or not positive definite.
    pub min_translational_n_per_m: f64,
    /// `‖K − Kᵀ‖_F / ‖K‖_F`.
    pub asymmetry: f64,
}

/// Natural frequencies, stability and the smallest translational stiffness of the pattern
/// stiffness `k` and mass matrix `mass` (both `n × n`, `mass` positive definite). `None` if
/// `mass` is not positive definite or the numbers are not finite.
pub fn analyse(
    motion: Motion,
    k: &PatternMatrix,
    mass: &PatternMatrix,
) -> Option<StiffnessAnalysis> {
    let n = k.n;
    if !k.matrix.iter().all(|v| v.is_finite()) {
        return None;
    }
    // K φ = ω² M φ  ⇔  (L⁻¹ K_s L⁻ᵀ) ψ = ω² ψ with M = L Lᵀ, ψ = Lᵀ φ.
    let l = mass.padded().cholesky()?.unpack();
    let ks = (k.matrix + k.matrix.transpose()) * 0.5;
    let linv = l.solve_lower_triangular(&Matrix6::identity())?;
    let a = linv * ks * linv.transpose();
    let mut omega2 = symmetric_eigenvalues(&a, n);
    omega2[..n].sort_by(f64::total_cmp);
    let stable = omega2[..n].iter().all(|&w| w > 0.0);
    let mut frequencies_hz = [0.0; 6];
    for (f, &w) in frequencies_hz.iter_mut().zip(&omega2[..n]) {
        *f = w.abs().sqrt().copysign(w) / (2.0 * std::f64::consts::PI);
    }
    let min_translational_n_per_m = if stable {
        translational_stiffness(motion, &k.padded()).unwrap_or(0.0)
    } else {
        0.0
    };
    Some(StiffnessAnalysis {
        frequencies_hz,
        stable,
        min_translational_n_per_m,
        asymmetry: k.asymmetry(),
    })
}

/// The smallest translational stiffness along any direction, `1/λ_max(sym C_tt)` with
/// `C = K⁻¹` (see the module docs), N/m: `None` when the symmetric part of `K` is not positive
/// definite (an unstable equilibrium has no stiffness) or `K` is singular, or the pattern has
/// no translation. Cheaper than [`analyse`] (no mass matrix, no eigenvalues of `K`).
pub fn min_translational_stiffness(motion: Motion, k: &PatternMatrix) -> Option<f64> {
    let padded = k.padded();
    ((padded + padded.transpose()) * 0.5).cholesky()?;
    translational_stiffness(motion, &padded)
}

/// `1/λ_max(sym C_tt)` of a padded `K` known to be stable: `C_tt` column by column from one
/// LU factorisation.
fn translational_stiffness(motion: Motion, padded: &Matrix6<f64>) -> Option<f64> {
    let nt = motion.rows().iter().filter(|&&r| r < 3).count();
    if nt == 0 {
        return None;
    }
    let lu = padded.lu();
    let mut c = Matrix6::zeros();
    for j in 0..nt {
        let col = lu.solve(&Vector6::ith(j, 1.0))?;
        for i in 0..nt {
            c[(i, j)] = col[i];
        }
    }
    let ctt = (c + c.transpose()) * 0.5;
    let ev = symmetric_eigenvalues(&ctt, nt);
    let largest = ev[..nt].iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (largest > 0.0 && largest.is_finite()).then(|| 1.0 / largest)
}

/// Eigenvalues of the symmetric top-left `n × n` block of `a` (unsorted, in the first `n`
/// entries): Householder reduction to tridiagonal form, then the implicit QL iteration with
/// Wilkinson shifts (EISPACK `tred1`/`tql1`; Numerical Recipes §11.3–11.4), eigenvalues only,
/// on the stack. About 0.3 µs for 6 × 6; accurate to round-off of `‖a‖`. An eigenvalue whose
/// QL iteration does not converge in 60 steps (never seen) is NaN.
pub fn symmetric_eigenvalues(a: &Matrix6<f64>, n: usize) -> [f64; 6] {
    let mut z = [[0.0f64; 6]; 6];
    for (i, row) in z.iter_mut().enumerate().take(n) {
        for (j, v) in row.iter_mut().enumerate().take(n) {
            *v = a[(i, j)];
        }
    }
    let (mut d, mut e) = ([0.0f64; 6], [0.0f64; 6]);
    tridiagonalise(&mut z, n, &mut d, &mut e);
    tridiagonal_eigenvalues(&mut d, &mut e, n);
    d
}

/// Householder reduction of the symmetric `z` (lower triangle used) to a tridiagonal matrix
/// with diagonal `d` and sub-diagonal `e[1..n]`. (Index loops: each step reads and writes
/// two rows and a column of `z` at once, as the textbook algorithm does.)
#[allow(clippy::needless_range_loop)]
fn tridiagonalise(z: &mut [[f64; 6]; 6], n: usize, d: &mut [f64; 6], e: &mut [f64; 6]) {
    for i in (1..n).rev() {
        let l = i - 1;
        let mut h = 0.0;
        if l > 0 {
            let scale: f64 = z[i][..=l].iter().map(|v| v.abs()).sum();
            if scale == 0.0 {
                e[i] = z[i][l];
            } else {
                for k in 0..=l {
                    z[i][k] /= scale;
                    h += z[i][k] * z[i][k];
                }
                let f = z[i][l];
                let g = if f >= 0.0 { -h.sqrt() } else { h.sqrt() };
                e[i] = scale * g;
                h -= f * g;
                z[i][l] = f - g;
                let mut f = 0.0;
                for j in 0..=l {
                    let mut g = 0.0;
                    for k in 0..=j {
                        g += z[j][k] * z[i][k];
                    }
                    for k in j + 1..=l {
                        g += z[k][j] * z[i][k];
                    }
                    e[j] = g / h;
                    f += e[j] * z[i][j];
                }
                let hh = f / (h + h);
                for j in 0..=l {
                    let f = z[i][j];
                    let g = e[j] - hh * f;
                    e[j] = g;
                    for k in 0..=j {
                        z[j][k] -= f * e[k] + g * z[i][k];
                    }
                }
            }
        } else {
            e[i] = z[i][l];
        }
        d[i] = h;
    }
    e[0] = 0.0;
    for i in 0..n {
        d[i] = z[i][i];
    }
}

/// Eigenvalues of the symmetric tridiagonal matrix (`d`, sub-diagonal `e[1..n]`) into `d`,
/// by the implicit QL method with Wilkinson shifts.
fn tridiagonal_eigenvalues(d: &mut [f64; 6], e: &mut [f64; 6], n: usize) {
    for i in 1..n {
        e[i - 1] = e[i];
    }
    if n > 0 {
        e[n - 1] = 0.0;
    }
    for l in 0..n {
        let mut iterations = 0;
        loop {
            let mut m = l;
            while m + 1 < n {
                let dd = d[m].abs() + d[m + 1].abs();
                if e[m].abs() <= f64::EPSILON * dd {
                    break;
                }
                m += 1;
            }
            if m == l {
                break;
            }
            iterations += 1;
            if iterations > 60 {
                d[l] = f64::NAN;
                break;
            }
            let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            let mut r = if g.abs() < 1e150 {
                (g * g + 1.0).sqrt()
            } else {
                g.abs()
            };
            g = d[m] - d[l] + e[l] / (g + r.copysign(g));
            let (mut s, mut c, mut p) = (1.0, 1.0, 0.0);
            let mut deflated = false;
            for i in (l..m).rev() {
                let f = s * e[i];
                let b = c * e[i];
                // √(f² + g²) without `hypot` (a slow library call); the entries are forces
                // and moments far from overflow.
                r = (f * f + g * g).sqrt();
                e[i + 1] = r;
                if r == 0.0 {
                    // Underflow: the matrix splits here; restart from l.
                    d[i + 1] -= p;
                    e[m] = 0.0;
                    deflated = true;
                    break;
                }
                s = f / r;
                c = g / r;
                g = d[i + 1] - p;
                r = (d[i] - g) * s + 2.0 * c * b;
                p = s * r;
                d[i + 1] = g + p;
                g = c * r - b;
            }
            if deflated {
                continue;
            }
            d[l] -= p;
            e[l] = g;
            e[m] = 0.0;
        }
    }
}

/// The rotation vector `δθ` with `R₁ = exp([δθ]×) R₀` and the translation `r₁ − r₀`: the
/// pose difference in the coordinates of `K` (for comparing with `K⁻¹ δw`). The angle comes
/// from `atan2(|s|, (tr D − 1)/2)` with `s` the axial vector of the skew part of
/// `D = R₁ R₀ᵀ`, accurate for the tiny rotations of a compliance (the arccosine of the trace
/// alone loses half the digits near the identity). Valid below π.
pub fn pose_increment(from: &Pose, to: &Pose) -> Vector6<f64> {
    let d = (to.rotation() * from.rotation().inverse()).into_inner();
    let s = 0.5
        * Vector3::new(
            d[(2, 1)] - d[(1, 2)],
            d[(0, 2)] - d[(2, 0)],
            d[(1, 0)] - d[(0, 1)],
        );
    let sin = s.norm();
    let cos = 0.5 * (d.trace() - 1.0);
    let angle = sin.atan2(cos);
    let theta = if sin > 0.0 { s * (angle / sin) } else { s };
    let dr = to.position_m - from.position_m;
    Vector6::new(dr.x, dr.y, dr.z, theta.x, theta.y, theta.z)
}
