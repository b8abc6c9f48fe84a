//! The heavy inextensible cable (thesis eq. 4.38) in closed and reduced forms: the
//! parabolic (small-sag) approximation and one-dimensional reductions of the exact
//! catenary, used as physical initial guesses and as feasibility certificates for TRDA.
//!
//! Inextensible catenary facts used here (anchor at the origin, platform at `(x, z)`):
//! the tension is `T = w·y` with `y` the height above the directrix, so `T_a = τ − w z`;
//! `a = H/w`; and for a span `x` with arc length `L`, `√(L² − z²) = 2a sinh(x/2a)`, the
//! platform-end slope being `V/H = sinh(atanh(z/L) + x/2a)`.

use super::elastic_catenary::integrals;

/// Parabolic (small-sag) approximation of the sag correction `ΔL = arc − chord` of a cable
/// of weight `w` (N/m) under chord tension `τ` (N) over a chord `L_s` whose horizontal
/// projection is `x = L_s cos θ`: `ΔL ≈ w² L_s³ cos²θ / (24 τ²)` (transverse load
/// `w cos θ` on a string of tension `τ`).
pub fn parabolic_sag_correction_m(
    weight_per_m_n: f64,
    chord_m: f64,
    horizontal_m: f64,
    tension_n: f64,
) -> f64 {
    let q = weight_per_m_n * horizontal_m / chord_m;
    q * q * chord_m.powi(3) / (24.0 * tension_n * tension_n)
}

/// Parabolic initial guess for the given-tension problem, `x > 0`: the platform-end tangent
/// is the chord direction `θ` turned up by `δ = atan(w L cos θ / 2τ)`, `L = L_s + ΔL`, and the
/// unstrained length divides by the stretch under the mean tension `τ − w z/2`.
/// Returns `(H, V, L0)`.
pub(crate) fn parabolic_guess(w: f64, c: f64, x: f64, z: f64, tau: f64) -> (f64, f64, f64) {
    let chord = chord(x, z);
    let arc = chord + parabolic_sag_correction_m(w, chord, x, tau);
    // Chord direction (cos θ, sin θ) turned up by δ, tan δ = k.
    let (ct, st) = (x / chord, z / chord);
    let k = w * arc * ct / (2.0 * tau);
    let n = (1.0 + k * k).sqrt();
    let (cp, sp) = ((ct - k * st) / n, (st + k * ct) / n);
    let (h, v) = if cp > 0.0 {
        (tau * cp, tau * sp)
    } else {
        (0.0, tau)
    };
    let l0 = arc / (1.0 + c * (tau - 0.5 * w * z).max(0.0));
    (h, v, l0)
}

/// The exact inextensible catenary for a given platform-end tension, reduced to one unknown.
///
/// With `T_a = τ − w z > 0` and `H ≤ H_max = min(τ, T_a)`, the path parameter `t ∈ (0, 2)`
/// runs over all shapes: for `t ≤ 1`, `H = H_max t` and both ends on the same side of the
/// vertex (`V, V_a` of the sign of `z`: the taut branch, on which the span grows with `H`);
/// for `t > 1`, `H = H_max (2 − t)` and the vertex between the ends (`V > 0 > V_a`). The
/// taut solution is the smallest `t` whose span equals `x`. Returns `(H, V, L)`, or `None`
/// if no shape reaches `x` (the tension cannot hold the cable over this span).
pub(crate) fn given_tension(w: f64, x: f64, z: f64, tau: f64) -> Option<(f64, f64, f64)> {
    let ta = tau - w * z;
    if !(w > 0.0 && ta > 0.0 && x > 0.0) {
        return None;
    }
    let hmax = tau.min(ta);
    let shape = |t: f64| -> (f64, f64, f64, f64) {
        let (h, sv, sva) = if t <= 1.0 {
            let s = if z < 0.0 { -1.0 } else { 1.0 };
            (hmax * t, s, s)
        } else {
            (hmax * (2.0 - t), 1.0, -1.0)
        };
        let v = sv * (tau * tau - h * h).max(0.0).sqrt();
        let va = sva * (ta * ta - h * h).max(0.0).sqrt();
        let l = (v - va) / w;
        let span = if h == 0.0 {
            0.0
        } else {
            h * integrals(h, v, l, w).phi
        };
        (span, h, v, l)
    };
    let bisect = |mut lo: f64, mut hi: f64| {
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if shape(mid).0 < x {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (_, h, v, l) = shape(0.5 * (lo + hi));
        (h, v, l)
    };
    if shape(1.0).0 >= x {
        return Some(bisect(0.0, 1.0));
    }
    // Vertex between the ends: golden-section search for the largest span on (1, 2).
    let g = 0.5 * (5.0_f64.sqrt() - 1.0);
    let (mut a, mut b) = (1.0, 2.0);
    let mut c1 = b - g * (b - a);
    let mut c2 = a + g * (b - a);
    let (mut f1, mut f2) = (shape(c1).0, shape(c2).0);
    for _ in 0..60 {
        if f1 >= x || f2 >= x {
            break;
        }
        if f1 > f2 {
            b = c2;
            c2 = c1;
            f2 = f1;
            c1 = b - g * (b - a);
            f1 = shape(c1).0;
        } else {
            a = c1;
            c1 = c2;
            f1 = f2;
            c2 = a + g * (b - a);
            f2 = shape(c2).0;
        }
    }
    let top = if f1 >= x {
        c1
    } else if f2 >= x {
        c2
    } else {
        return None;
    };
    Some(bisect(1.0, top))
}

/// `ln(sinh(u)/u)` for `u > 0`, without overflow.
fn ln_sinhc(u: f64) -> f64 {
    if u < 1e-3 {
        let u2 = u * u;
        u2 / 6.0 - u2 * u2 / 180.0
    } else if u > 20.0 {
        u - (2.0 * u).ln() + (-(-2.0 * u).exp()).ln_1p()
    } else {
        (u.sinh() / u).ln()
    }
}

/// `coth(u) − 1/u` for `u > 0`.
fn coth_minus_inv(u: f64) -> f64 {
    if u < 1e-3 {
        u / 3.0 - u * u * u / 45.0
    } else {
        1.0 / u.tanh() - 1.0 / u
    }
}

/// Initial guess `(H, V)` for the given-length problem, `x > 0`: the inextensible catenary
/// `√(L_e² − z²) = 2a sinh(x/2a)` whose length `L_e = L0 (1 + c T̄)` includes the stretch
/// under the straight-cable mean tension `T̄ = H L_s/x`. In `u = x/2a = w x/2H` this is
/// `G(u) = ln(sinh u/u) − ln(√(L_e² − z²)/x) = 0`, increasing in `u`, solved by safeguarded
/// Newton in `ln u`. `None` if there is no root (an inextensible cable not longer than the
/// chord).
pub(crate) fn length_guess(w: f64, c: f64, x: f64, z: f64, l0: f64) -> Option<(f64, f64)> {
    let chord = x.hypot(z);
    if !(w > 0.0 && x > 0.0 && l0 > 0.0) || (c == 0.0 && l0 <= chord) {
        return None;
    }
    let k = 0.5 * c * w * chord; // L_e = L0 (1 + k/u)
    let eval = |u: f64| -> (f64, f64) {
        let le = l0 * (1.0 + k / u);
        let r2 = le * le - z * z;
        if r2.is_nan() || r2 <= 0.0 {
            return (f64::INFINITY, 0.0);
        }
        let g = ln_sinhc(u) - 0.5 * (r2 / (x * x)).ln();
        let dle = -l0 * k / (u * u);
        let dg = coth_minus_inv(u) - le * dle / r2;
        (g, u * dg) // derivative with respect to ln u
    };
    // Starting point: straight elastic stretch if the cable is shorter than the chord,
    // else the small-sag relation sinh(u)/u ≈ 1 + u²/6.
    let u0 = if l0 < chord && c > 0.0 {
        k / (chord / l0 - 1.0)
    } else {
        let r0 = ((l0 * l0 - z * z).max(0.0)).sqrt() / x;
        (6.0 * (r0 - 1.0)).max(0.0).sqrt()
    }
    .clamp(1e-12, 1e3);
    let mut s = u0.ln();
    let (mut g, mut dg) = eval(u0);
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for _ in 0..100 {
        if g == 0.0 {
            break;
        }
        if g < 0.0 {
            lo = s;
        } else {
            hi = s;
        }
        let mut next = if dg > 0.0 && dg.is_finite() && g.is_finite() {
            s - g / dg
        } else {
            f64::NAN
        };
        if !(next > lo && next < hi) {
            next = match (lo.is_finite(), hi.is_finite()) {
                (true, true) => 0.5 * (lo + hi),
                (true, false) => s + 2.0,
                _ => s - 2.0,
            };
        }
        if (next - s).abs() < 1e-13 || !(-700.0..=700.0).contains(&next) {
            s = next.clamp(-700.0, 700.0);
            break;
        }
        s = next;
        (g, dg) = eval(s.exp());
    }
    let u = s.exp();
    let h = w * x / (2.0 * u);
    let le = l0 * (1.0 + k / u);
    let m = (z / le).clamp(-1.0, 1.0).atanh();
    let v = h * (m + u).sinh();
    (h.is_finite() && v.is_finite()).then_some((h, v))
}

/// The chord `√(x² + z²)` of an end point `(x, z)` in the cable plane, m.
pub(crate) fn chord(x: f64, z: f64) -> f64 {
    (x * x + z * z).sqrt()
}
