//! Irvine's elastic catenary in the cable plane (SPEC §1, §3.3): the forward map, its
//! analytic Jacobian, arc length, curve points and the largest deflection from the chord.
//!
//! Origin at the anchor, `x̂` horizontal towards the platform, `ẑ` up. `s ∈ [0, L0]` is the
//! unstrained arc coordinate from the anchor; `w` the weight per unstrained metre and
//! `c = 1/EA` the compliance (`c = 0`: inextensible, thesis eq. 4.38). `(H, V)` are the
//! tension components at the platform end (`s = L0`) along the tangent pointing away from
//! the anchor, so the tension components along the cable are `(H, T_z(s))` with
//! `T_z(s) = V − w (L0 − s)`, `T(s) = √(H² + T_z²)`; at the anchor `V_a = V − w L0`,
//! `T_a = √(H² + V_a²)`. With `dx/ds = (H/T)(1 + cT)` and `dz/ds = (T_z/T)(1 + cT)`:
//!
//! ```text
//! x = H/w · [asinh(V/H) − asinh(V_a/H)] + c·H·L0
//! z = 1/w · [T − T_a]                    + c·(V·L0 − w·L0²/2)
//! strained arc = L0 + c ∫T ds,  ∫T ds = [V T − V_a T_a]/(2w) + H²/2 · Φ
//! ```
//!
//! These are evaluated in forms free of cancellation for small `w L0 / T` (so `w → 0` gives
//! the straight cable continuously, `w = 0` included) and for `H → 0` (vertical cable):
//!
//! ```text
//! Φ = ∫ds/T        = L0·g·asinh(w L0 g)/(w L0 g),  g = (V + V_a)/(V T_a + V_a T)   (V V_a ≥ 0)
//!                  = [asinh(V/|H|) − asinh(V_a/|H|)]/w                           (V V_a < 0)
//! P = ∫H²/T³ ds    = H² L0 g/(T T_a)  or  (V/T − V_a/T_a)/w
//! Q = ∫T_z/T³ ds   = L0 (V + V_a)/(T T_a (T + T_a))
//! Z = ∫T_z/T ds    = L0 (V + V_a)/(T + T_a)
//! x = H Φ + c H L0,   z = Z + c L0 (V + V_a)/2
//! ∂x/∂H = Φ − P + c L0    ∂x/∂V = −H Q          ∂x/∂L0 = H/T_a + c H
//! ∂z/∂H = −H Q           ∂z/∂V = P + c L0       ∂z/∂L0 = V_a/T_a + c V_a
//! ```
//!
//! `x` is odd in `H` (as the thesis's `|H|` makes it), so the map is smooth through `H = 0`
//! when `V` and `V_a` have the same sign.

use nalgebra::{Matrix2x3, Vector2};

/// `asinh(a)` for `a ≥ 0`: `ln(1 + a + a²/(1 + √(1 + a²)))`, accurate for small `a`
/// and cheaper than the library's `hypot`-based form.
#[inline]
fn asinh_pos(a: f64) -> f64 {
    if a > 1e8 {
        (2.0 * a).ln()
    } else {
        (a + a * a / (1.0 + (1.0 + a * a).sqrt())).ln_1p()
    }
}

/// `asinh(y)`.
#[inline]
pub(crate) fn asinh(y: f64) -> f64 {
    asinh_pos(y.abs()).copysign(y)
}

/// `asinh(y)/y`, continuous at 0. For `|y| ≤ 1/4` (every cable with `w L0 / T ≤ 1/4`, the
/// common case) the Maclaurin series `Σ (−1)^k C(2k,k)/(4^k (2k+1)) y^{2k}`, whose first
/// dropped term is below 1e-17: a short chain of multiply-adds instead of the square root,
/// logarithm and two divisions of the closed form, on the cable solver's critical path.
#[inline]
pub(crate) fn asinhc(y: f64) -> f64 {
    let a = y.abs();
    if a <= 0.25 {
        // Even and odd powers of u = y² as two Horner chains in u² (plain multiply-adds:
        // `mul_add` is a library call without the `fma` target feature).
        let u = a * a;
        let u2 = u * u;
        let horner = |k: usize| {
            let mut p = ASINHC[k + 12];
            for j in (0..6).rev() {
                p = p * u2 + ASINHC[k + 2 * j];
            }
            p
        };
        horner(1) * u + horner(0)
    } else {
        asinh_pos(a) / a
    }
}

/// Maclaurin coefficients of `asinh(y)/y` in `y²`: `(−1)^k C(2k,k) / (4^k (2k+1))`.
const ASINHC: [f64; 14] = [
    1.0,
    -1.0 / 2.0 / 3.0,
    3.0 / 8.0 / 5.0,
    -5.0 / 16.0 / 7.0,
    35.0 / 128.0 / 9.0,
    -63.0 / 256.0 / 11.0,
    231.0 / 1024.0 / 13.0,
    -429.0 / 2048.0 / 15.0,
    6435.0 / 32768.0 / 17.0,
    -12155.0 / 65536.0 / 19.0,
    46189.0 / 262144.0 / 21.0,
    -88179.0 / 524288.0 / 23.0,
    676039.0 / 4194304.0 / 25.0,
    -1300075.0 / 8388608.0 / 27.0,
];

/// Integrals along a heavy cable (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Integrals {
    /// Tension at the platform end `T`.
    pub t: f64,
    /// Tension at the anchor `T_a`.
    pub ta: f64,
    /// Vertical component at the anchor `V_a = V − w L0`.
    pub va: f64,
    /// `Φ = ∫ds/T` (infinite for `H = 0` with `V V_a < 0`).
    pub phi: f64,
    /// `P = ∫H²/T³ ds`.
    pub p: f64,
    /// `Q = ∫T_z/T³ ds`.
    pub q: f64,
    /// `Z = ∫T_z/T ds`, the inextensible rise from anchor to platform.
    pub z: f64,
    /// `∫T ds`.
    pub t_int: f64,
}

/// Evaluates the integrals for `(H, V, L0)` and weight `w ≥ 0`.
// Inlined so each caller computes only the fields it reads (the solver's residual and
// Jacobian never read `t_int`; the curve points read neither `p`, `q` nor `t_int`).
#[inline(always)]
pub(crate) fn integrals(h: f64, v: f64, l0: f64, w: f64) -> Integrals {
    let mut it = integrals_without_tension(h, v, l0, w);
    it.t_int = tension_integral(&it, h, v, l0, w);
    it
}

/// [`integrals`] but for `∫T ds` (`t_int` is NaN): what an iteration reads, for a caller
/// that keeps the integrals and needs `∫T ds` (the strained arc) only at the answer
/// ([`tension_integral`]).
#[inline(always)]
pub(crate) fn integrals_without_tension(h: f64, v: f64, l0: f64, w: f64) -> Integrals {
    let va = v - w * l0;
    let ta = (h * h + va * va).sqrt();
    integrals_from_anchor(h, v, l0, w, va, ta)
}

/// [`integrals_without_tension`] given the anchor end's `V_a = V − w L0` and `T_a` (a
/// sub-cable from the anchor shares them with its cable).
#[inline(always)]
fn integrals_from_anchor(h: f64, v: f64, l0: f64, w: f64, va: f64, ta: f64) -> Integrals {
    let wl = w * l0;
    let h2 = h * h;
    let t = (h2 + v * v).sqrt();
    let s = v + va;
    let tsum = t + ta;
    let z = if tsum > 0.0 { l0 * s / tsum } else { 0.0 };
    let q = if s == 0.0 {
        0.0
    } else {
        l0 * s / (t * ta * tsum)
    };
    let (phi, p);
    if wl == 0.0 {
        phi = l0 / t;
        p = if h == 0.0 { 0.0 } else { h2 * l0 / (t * t * t) };
    } else if v * va >= 0.0 {
        let den = v * ta + va * t;
        let g = if den != 0.0 {
            s / den
        } else if h != 0.0 {
            1.0 / t
        } else {
            f64::INFINITY
        };
        phi = l0 * g * asinhc(wl * g);
        p = if h == 0.0 {
            0.0
        } else {
            h2 * l0 * g / (t * ta)
        };
    } else {
        let ah = h.abs();
        phi = if ah == 0.0 {
            f64::INFINITY
        } else {
            (asinh(v / ah) - asinh(va / ah)) / w
        };
        p = (v / t - va / ta) / w;
    }
    Integrals {
        t,
        ta,
        va,
        phi,
        p,
        q,
        z,
        t_int: f64::NAN,
    }
}

/// `∫T ds` from the other integrals at `(H, V, L0)` and weight `w` (those of
/// [`integrals_without_tension`] at the same arguments; [`integrals`] is the two).
#[inline(always)]
pub(crate) fn tension_integral(it: &Integrals, h: f64, v: f64, l0: f64, w: f64) -> f64 {
    let wl = w * l0;
    let (t, ta, va) = (it.t, it.ta, it.va);
    let h2 = h * h;
    if wl == 0.0 {
        l0 * t
    } else if v * va >= 0.0 {
        let s = v + va;
        let den2 = v * t + va * ta;
        let first = if den2 != 0.0 {
            l0 * s * (h2 + v * v + va * va) / (2.0 * den2)
        } else {
            0.0
        };
        first + if h == 0.0 { 0.0 } else { 0.5 * h2 * it.phi }
    } else {
        (v * t - va * ta) / (2.0 * w) + if h == 0.0 { 0.0 } else { 0.5 * h2 * it.phi }
    }
}

/// Platform end point `(x, z)` of an elastic catenary with platform-end force `(H, V)`,
/// unstrained length `L0`, weight `w` (N/m) and compliance `c = 1/EA` (1/N):
/// `x = HΦ + cHL0`, `z = Z + cL0(V + V_a)/2` (module docs).
pub fn end_point(h: f64, v: f64, l0: f64, w: f64, c: f64) -> Vector2<f64> {
    let it = integrals(h, v, l0, w);
    end_point_from(&it, h, v, l0, c)
}

pub(crate) fn end_point_from(it: &Integrals, h: f64, v: f64, l0: f64, c: f64) -> Vector2<f64> {
    let xc = if h == 0.0 { 0.0 } else { h * it.phi };
    Vector2::new(xc + c * h * l0, it.z + 0.5 * c * l0 * (v + it.va))
}

/// End point and its Jacobian with respect to `(H, V, L0)` (columns), formulas in the
/// module docs. Entries may be infinite at `H = 0` when the cable folds (`V > 0 > V_a`).
pub fn end_point_jacobian(
    h: f64,
    v: f64,
    l0: f64,
    w: f64,
    c: f64,
) -> (Vector2<f64>, Matrix2x3<f64>) {
    end_point_jacobian_from(&integrals(h, v, l0, w), h, v, l0, c)
}

/// [`end_point_jacobian`] from the integrals at `(H, V, L0)`.
pub(crate) fn end_point_jacobian_from(
    it: &Integrals,
    h: f64,
    v: f64,
    l0: f64,
    c: f64,
) -> (Vector2<f64>, Matrix2x3<f64>) {
    let e = end_point_from(it, h, v, l0, c);
    let h_over_ta = if h == 0.0 { 0.0 } else { h / it.ta };
    let va_over_ta = if it.ta == 0.0 { 0.0 } else { it.va / it.ta };
    let j = Matrix2x3::new(
        it.phi - it.p + c * l0,
        -h * it.q,
        h_over_ta + c * h,
        -h * it.q,
        it.p + c * l0,
        va_over_ta + c * it.va,
    );
    (e, j)
}

/// `E_HV⁻¹ (dx, dz)` with `E_HV` the `(H, V)` columns of an end-point Jacobian `j`
/// ([`end_point_jacobian`]): the change of `(H, V)` that moves the end point by `(dx, dz)`
/// to first order. `None` where `E_HV` is singular or its determinant not finite.
pub(crate) fn hv_step(j: &Matrix2x3<f64>, dx: f64, dz: f64) -> Option<(f64, f64)> {
    let det = j[(0, 0)] * j[(1, 1)] - j[(0, 1)] * j[(1, 0)];
    (det.is_finite() && det != 0.0).then(|| {
        (
            (j[(1, 1)] * dx - j[(0, 1)] * dz) / det,
            (j[(0, 0)] * dz - j[(1, 0)] * dx) / det,
        )
    })
}

/// Strained arc length `L0 + c ∫T ds`.
pub fn arc_length(h: f64, v: f64, l0: f64, w: f64, c: f64) -> f64 {
    l0 + c * integrals(h, v, l0, w).t_int
}

/// Point of the curve at unstrained arc coordinate `s ∈ [0, L0]` from the anchor: the end
/// point of the sub-cable `[0, s]`, whose platform-end force is `(H, V_a + w s)`.
pub fn point_at(h: f64, v: f64, l0: f64, w: f64, c: f64, s: f64) -> Vector2<f64> {
    let va = v - w * l0;
    end_point(h, va + w * s, s, w, c)
}

/// Largest perpendicular distance between the curve and the chord line through the anchor
/// and the end point `e`. The tangent `(H, T_z(s))` is parallel to the chord where
/// `T_z(s*) = H e_z/e_x`; the distance there is `|p_x e_z − p_z e_x| / |e|` with
/// `p = point_at(s*)`. Zero for a vertical chord (`e_x = 0`) or a weightless cable.
pub fn max_deflection(h: f64, v: f64, l0: f64, w: f64, c: f64, e: &Vector2<f64>) -> f64 {
    let va = v - w * l0;
    let ta = (h * h + va * va).sqrt();
    max_deflection_at(h, l0, w, c, e, e.norm(), (va, ta))
}

/// [`max_deflection`] given the chord `|e|` and the cable's anchor end `(V_a, T_a)`, which
/// the sub-cable from the anchor to the farthest point shares.
#[inline(always)]
pub(crate) fn max_deflection_at(
    h: f64,
    l0: f64,
    w: f64,
    c: f64,
    e: &Vector2<f64>,
    chord: f64,
    (va, ta): (f64, f64),
) -> f64 {
    if w == 0.0 || e.x <= 0.0 || chord == 0.0 || l0 <= 0.0 {
        return 0.0;
    }
    // `clamp(0, L0)` without its check of the bounds (`L0 > 0` here); NaN passes.
    let s = (h * e.y / e.x - va) / w;
    let s = if s < 0.0 {
        0.0
    } else if s > l0 {
        l0
    } else {
        s
    };
    let vs = va + w * s;
    let p = end_point_from(&integrals_from_anchor(h, vs, s, w, va, ta), h, vs, s, c);
    ((p.x * e.y - p.y * e.x) / chord).abs()
}

/// Fills `out` with points of the curve at equally spaced unstrained arc coordinates from
/// the anchor (`out[0]`, `(0, 0)`) to the platform end (`out[n−1]`).
pub fn sample_curve(h: f64, v: f64, l0: f64, w: f64, c: f64, out: &mut [Vector2<f64>]) {
    let n = out.len();
    for (k, p) in out.iter_mut().enumerate() {
        let s = if n > 1 {
            l0 * k as f64 / (n - 1) as f64
        } else {
            l0
        };
        *p = point_at(h, v, l0, w, c, s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn asinhc_series_matches_the_closed_form() {
        // The series branch against the logarithm form (each within an ulp or two of the
        // true value), including both sides of the switch at 1/4.
        let mut worst = 0.0_f64;
        for k in 0..=20_000 {
            let y = 0.2501 * k as f64 / 20_000.0;
            let closed = if y == 0.0 { 1.0 } else { asinh_pos(y) / y };
            let series = asinhc(y);
            assert_eq!(series, asinhc(-y));
            worst = worst.max((series - closed).abs() / closed);
        }
        assert!(worst < 4e-16, "worst relative difference {worst:e}");
        // Independent check: the series reproduces the library asinh.
        for y in [1e-8, 1e-3, 0.01, 0.1, 0.2, 0.25] {
            let d = (asinhc(y) - f64::asinh(y) / y).abs();
            assert!(d < 4e-16, "y = {y}: {d:e}");
        }
    }

    /// Cables of both kinds of sag (the lowest point inside the span, `V V_a < 0`, and not),
    /// inextensible and elastic: `(H, V, L0, w, c)`.
    const CABLES: [(f64, f64, f64, f64, f64); 6] = [
        (200.0, 30.0, 2.5, 1.2, 0.0),
        (200.0, 30.0, 2.5, 1.2, 2e-6),
        (40.0, 5.0, 3.0, 4.0, 0.0),
        (40.0, 5.0, 3.0, 4.0, 1e-5),
        (80.0, 200.0, 2.0, 2.0, 1e-6),
        (1e-3, 50.0, 1.5, 3.0, 0.0),
    ];

    #[test]
    fn tension_integral_completes_the_integrals() {
        for (h, v, l0, w, _) in CABLES.into_iter().chain([(3.0, 4.0, 2.0, 0.0, 0.0)]) {
            let full = integrals(h, v, l0, w);
            let part = integrals_without_tension(h, v, l0, w);
            assert!(part.t_int.is_nan());
            let t_int = tension_integral(&part, h, v, l0, w);
            assert_eq!(t_int.to_bits(), full.t_int.to_bits(), "{h} {v} {l0} {w}");
            assert_eq!(Integrals { t_int, ..part }, full);
        }
    }

    #[test]
    fn max_deflection_agrees_with_the_point_of_the_curve() {
        for (h, v, l0, w, c) in CABLES {
            let e = end_point(h, v, l0, w, c);
            let d = max_deflection(h, v, l0, w, c, &e);
            // The sub-cable evaluated afresh (its own anchor end `V − w s`, as `point_at`).
            let va = v - w * l0;
            let s = ((h * e.y / e.x - va) / w).clamp(0.0, l0);
            let p = point_at(h, v, l0, w, c, s);
            let fresh = ((p.x * e.y - p.y * e.x) / e.norm()).abs();
            assert!(
                (d - fresh).abs() <= 1e-15 * (1.0 + e.norm()),
                "{d:e} vs {fresh:e}"
            );
            // And no point of the curve is farther from the chord.
            let mut curve = vec![Vector2::zeros(); 2001];
            sample_curve(h, v, l0, w, c, &mut curve);
            let far = curve.iter().fold(0.0_f64, |a, q| {
                a.max(((q.x * e.y - q.y * e.x) / e.norm()).abs())
            });
            assert!(
                far <= d * (1.0 + 1e-12) && far >= d * (1.0 - 1e-5),
                "{far:e} vs {d:e}"
            );
        }
    }
}
