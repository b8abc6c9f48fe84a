//! Small dense linear algebra for the tension solvers (`n ≤ 6` rows, a few tens of
//! columns). Square matrices are fixed `6 × 6` arrays of which the leading `n × n` block is
//! used (no heap, no bounds checks in the inner loops); the structure matrix
//! `A` is nalgebra's column-major storage, so column `j` is `a[j·n .. (j+1)·n]`.
//!
//! Nothing here allocates; every routine takes its scratch from the caller.

// Dense kernels over several parallel arrays read more clearly with index loops.
#![allow(clippy::needless_range_loop)]
// `!(x > tol)` is deliberate: it is also true for NaN, which must count as singular.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

/// Column `j` of the column-major `n × m` matrix `a`.
#[inline]
pub(crate) fn column(a: &[f64], n: usize, j: usize) -> &[f64] {
    &a[j * n..(j + 1) * n]
}

/// `x · y` over the padded length (entries past `n` are zero): fixed trip count, no bounds
/// checks; the same sum, in the same order, as over the first `n` entries.
#[inline]
pub(crate) fn dot6(x: &Vect, y: &Vect) -> f64 {
    let mut s = 0.0;
    for i in 0..NMAX {
        s += x[i] * y[i];
    }
    s
}

/// `max |v|` over the slices (0 if all are empty; NaN entries ignored, as `f64::max` ignores
/// them): the same value as folding `f64::max`, from four independent running maxima and
/// plain comparisons. A single chain of `f64::max` (a NaN-aware sequence each) was a quarter
/// of a cold dual simplex solve.
pub(crate) fn max_abs(slices: &[&[f64]]) -> f64 {
    let mut m = [0.0_f64; 4];
    for values in slices {
        let chunks = values.chunks_exact(4);
        let rest = chunks.remainder();
        for c in chunks {
            for k in 0..4 {
                let a = c[k].abs();
                if a > m[k] {
                    m[k] = a;
                }
            }
        }
        for (k, v) in rest.iter().enumerate() {
            let a = v.abs();
            if a > m[k] {
                m[k] = a;
            }
        }
    }
    let larger = |a: f64, b: f64| if b > a { b } else { a };
    larger(larger(m[0], m[1]), larger(m[2], m[3]))
}

/// Relative feasibility tolerance of every tension method (see [`feasibility_tol`]).
pub(crate) const PRIMAL_TOL: f64 = 1e-10;

/// Round-off allowance for values computed from a large reference `τ_ref` (`τ = τ_ref + Aᵀλ`
/// cancels digits of `τ_ref`): 64 machine epsilons of `max |τ_ref|`.
pub(crate) const REFERENCE_ROUNDOFF: f64 = 64.0 * f64::EPSILON;

/// The tolerance, N, within which a tension counts as inside its bounds:
/// `rel · (1 + max(|τ_min|, |b|, |x|)) + 64 ε · max|τ_ref|` for the iterate `x`, where
/// `base = 1 + max(|τ_min|, |b|)` and `reference = max|τ_ref|` are computed once per solve.
/// It scales with the numbers that enter the computation, not with `τ_max`: a bound of
/// 10⁶ N that no cable reaches must not loosen the lower bounds (issue 21, F4).
#[inline]
pub(crate) fn feasibility_tol(rel: f64, base: f64, x: &[f64], reference: f64) -> f64 {
    let scale = 1.0 + max_abs(&[x]);
    rel * if scale > base { scale } else { base } + REFERENCE_ROUNDOFF * reference
}

/// Copies the column-major `n × m` matrix `a` into padded columns (`cols.len() = m`).
pub(crate) fn load_columns(a: &[f64], n: usize, cols: &mut [Vect]) {
    for (j, c) in cols.iter_mut().enumerate() {
        *c = [0.0; NMAX];
        c[..n].copy_from_slice(column(a, n, j));
    }
}

/// Largest number of rows `n` (degrees of freedom) the tension solvers take.
pub(crate) const NMAX: usize = 6;

/// A square matrix of at most [`NMAX`] rows, row-major; only the leading `n × n` block is used.
pub(crate) type Mat = [[f64; NMAX]; NMAX];

/// A vector of at most [`NMAX`] entries; only the first `n` are used.
pub(crate) type Vect = [f64; NMAX];

/// `out = M⁻¹` for the leading `n × n` block of `m` by Gauss–Jordan elimination with
/// partial pivoting (`n ≤ NMAX`). Returns `false` if a pivot is at most
/// `rel_tol · max|M_ij|` (numerically singular), or NaN appears.
pub(crate) fn invert(m: &Mat, n: usize, out: &mut Mat, rel_tol: f64) -> bool {
    let n = n.min(NMAX);
    let mut a = *m;
    let mut scale = 0.0_f64;
    for row in a.iter().take(n) {
        for v in row.iter().take(n) {
            scale = scale.max(v.abs());
        }
    }
    if !(scale > 0.0) || !scale.is_finite() {
        return false;
    }
    let tol = rel_tol * scale;
    *out = [[0.0; NMAX]; NMAX];
    for (k, row) in out.iter_mut().enumerate().take(n) {
        row[k] = 1.0;
    }
    for k in 0..n {
        let mut p = k;
        let mut best = a[k][k].abs();
        for i in k + 1..n {
            let v = a[i][k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > tol) {
            return false;
        }
        a.swap(k, p);
        out.swap(k, p);
        let inv = 1.0 / a[k][k];
        let (ak, ok) = (a[k], out[k]);
        let mut ak_s = [0.0; NMAX];
        let mut ok_s = [0.0; NMAX];
        for j in 0..NMAX {
            ak_s[j] = ak[j] * inv;
            ok_s[j] = ok[j] * inv;
        }
        a[k] = ak_s;
        out[k] = ok_s;
        for i in 0..n {
            if i == k {
                continue;
            }
            let f = a[i][k];
            if f != 0.0 {
                for j in 0..NMAX {
                    a[i][j] -= f * ak_s[j];
                    out[i][j] -= f * ok_s[j];
                }
            }
        }
    }
    true
}

/// In-place Cholesky factorisation `M = L Lᵀ` of the symmetric leading `n × n` block of `g`
/// (only the lower triangle is read; `L` overwrites it). Returns `false` if a pivot `d_k`
/// satisfies `d_k ≤ rel_tol · max_i M_ii` (numerically singular or not positive definite).
pub(crate) fn cholesky(g: &mut Mat, n: usize, rel_tol: f64) -> bool {
    let n = n.min(NMAX);
    let mut scale = 0.0_f64;
    for i in 0..n {
        scale = scale.max(g[i][i]);
    }
    if !(scale > 0.0) || !scale.is_finite() {
        return false;
    }
    let tol = rel_tol * scale;
    for j in 0..n {
        let mut d = g[j][j];
        for k in 0..j {
            d -= g[j][k] * g[j][k];
        }
        if !(d > tol) {
            return false;
        }
        let ljj = d.sqrt();
        g[j][j] = ljj;
        for i in j + 1..n {
            let mut s = g[i][j];
            for k in 0..j {
                s -= g[i][k] * g[j][k];
            }
            g[i][j] = s / ljj;
        }
    }
    true
}

/// Solves `L Lᵀ x = b` in place with the factor of [`cholesky`].
pub(crate) fn cholesky_solve(l: &Mat, n: usize, b: &mut Vect) {
    let n = n.min(NMAX);
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// Crash basis: picks `n` linearly independent columns of the padded columns `cols` (`m` of
/// them) by Gauss–Jordan elimination with column pivoting on a copy in `work` (length ≥ `m`):
/// for row `k`, the unused column with the largest remaining entry in that row. Writes the
/// chosen columns to `basis` (slot `k` ↔ row `k`) and, from the same row operations applied to
/// the identity, `binv = B⁻¹` for `B = [a_basis[0] … a_basis[n−1]]`. `col_used` has length
/// ≥ `m`. Returns `false` if `rank A < n`: a row whose remaining entries are all at most
/// `rel_tol · max|a_ij|` is (numerically) a combination of the other rows.
pub(crate) fn crash_basis(
    cols: &[Vect],
    n: usize,
    work: &mut [Vect],
    col_used: &mut [bool],
    basis: &mut [usize],
    binv: &mut Mat,
    rel_tol: f64,
) -> bool {
    let m = cols.len();
    if m < n || n > NMAX || work.len() < m || col_used.len() < m {
        return false;
    }
    work[..m].copy_from_slice(cols);
    let scale = max_abs(&[cols.as_flattened()]);
    if !(scale > 0.0) || !scale.is_finite() {
        return false;
    }
    let tol = rel_tol * scale;
    col_used[..m].fill(false);
    // Columns of E (the accumulated row operations), E = I to start.
    let mut e = [[0.0; NMAX]; NMAX];
    for (c, ec) in e.iter_mut().enumerate().take(n) {
        ec[c] = 1.0;
    }
    for (k, slot) in basis.iter_mut().enumerate().take(n) {
        let (mut bj, mut best) = (usize::MAX, 0.0_f64);
        for j in 0..m {
            let v = work[j][k].abs();
            if !col_used[j] && v > best {
                best = v;
                bj = j;
            }
        }
        if !(best > tol) {
            return false;
        }
        col_used[bj] = true;
        *slot = bj;
        // Row k ← row k / p, row i ← row i − pc_i · (new row k): on every column v,
        // t = v_k / p, v ← v − g t with g = pc except g_k = p − 1.
        let pc = work[bj];
        let inv = 1.0 / pc[k];
        let mut g = pc;
        g[k] = pc[k] - 1.0;
        for j in 0..m {
            if col_used[j] {
                continue;
            }
            let t = work[j][k] * inv;
            if t != 0.0 {
                for i in 0..NMAX {
                    work[j][i] -= g[i] * t;
                }
            }
        }
        for ec in e.iter_mut().take(n) {
            let t = ec[k] * inv;
            if t != 0.0 {
                for i in 0..NMAX {
                    ec[i] -= g[i] * t;
                }
            }
        }
    }
    *binv = [[0.0; NMAX]; NMAX];
    for (c, ec) in e.iter().enumerate().take(n) {
        for i in 0..n {
            binv[i][c] = ec[i];
        }
    }
    true
}
