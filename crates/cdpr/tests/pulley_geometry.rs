//! Straight-cable geometry over a swivelling pulley (SPEC §7.3): against an independent
//! reference (the shortest wrapped path found by direct minimisation over the leaving
//! angle), the exact derivative `∂L/∂M = −u`, the platform point on the swivel axis, and a
//! point inside the pulley.

use cdpr::kinematics::pulley::{pulley_geometry, PulleyStatus};
use cdpr::model::Pulley;
use cdpr_testkit::Rng;
use nalgebra::Vector3;
use std::f64::consts::PI;

fn unit(rng: &mut Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        if v.norm() > 0.2 && v.norm() < 1.0 {
            return v.normalize();
        }
    }
}

/// Length of the path A → round the circle by `beta` → straight to M, for the swivel facing
/// M; infinite if the straight part would cut through the pulley (M not visible from the
/// point where the cable leaves the circle).
fn path_length(p: &Pulley, a: &Vector3<f64>, m: &Vector3<f64>, beta: f64) -> f64 {
    let e = p.axis;
    let l = m - a;
    let perp = l - e * l.dot(&e);
    let u = perp.normalize();
    let c = a + u * p.radius_m;
    let th = PI - beta;
    let point = c + (u * th.cos() + e * th.sin()) * p.radius_m;
    if (m - point).normalize().dot(&(point - c)) < -1e-15 {
        return f64::INFINITY;
    }
    p.radius_m * beta + (m - point).norm()
}

/// The shortest such path: dense scan of β ∈ [0, 2π) then golden-section refinement.
fn shortest(p: &Pulley, a: &Vector3<f64>, m: &Vector3<f64>) -> (f64, f64) {
    let n = 4_000;
    let (mut best, mut arg) = (f64::INFINITY, 0.0);
    for k in 0..n {
        let b = 2.0 * PI * k as f64 / n as f64;
        let f = path_length(p, a, m, b);
        if f < best {
            best = f;
            arg = b;
        }
    }
    let (mut lo, mut hi) = (
        (arg - 2.0 * PI / n as f64).max(0.0),
        arg + 2.0 * PI / n as f64,
    );
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if path_length(p, a, m, x1) < path_length(p, a, m, x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    let len = path_length(p, a, m, 0.5 * (lo + hi));
    // The minimum is flat (f − f* ~ r (β − β*)³/6), so β is located where the straight part
    // starts to clear the pulley, by bisection on that visibility condition.
    let (mut lo, mut hi) = ((arg - 2.0 * PI / n as f64).max(0.0), arg);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if path_length(p, a, m, mid).is_finite() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (hi, len)
}

#[test]
fn matches_the_shortest_wrapped_path_on_random_pulleys() {
    let mut rng = Rng::new(11);
    let mut worst_len = 0.0_f64;
    let mut worst_beta = 0.0_f64;
    for _ in 0..300 {
        let p = Pulley::new(rng.range(0.01, 0.3), unit(&mut rng)).unwrap();
        let a = Vector3::new(
            rng.range(-5.0, 5.0),
            rng.range(-5.0, 5.0),
            rng.range(0.0, 5.0),
        );
        let m = a + unit(&mut rng) * rng.range(0.5, 10.0);
        let Ok(g) = pulley_geometry(&p, &a, &m) else {
            continue;
        };
        let (beta, len) = shortest(&p, &a, &m);
        worst_len = worst_len.max((g.length_m() - len).abs());
        worst_beta = worst_beta.max((g.wrap_rad - beta).abs());
        // Invariants: û ⊥ e, |C − c| = r, (C − c) ⊥ (M − C), β ∈ [0, 2π), L = rβ + |M − C|.
        assert!(g.swivel.dot(&p.axis).abs() < 1e-12);
        assert!(((g.tangent_point_m - g.centre_m).norm() - p.radius_m).abs() < 1e-12);
        assert!((g.tangent_point_m - g.centre_m).dot(&g.direction).abs() < 1e-12);
        assert!((0.0..2.0 * PI).contains(&g.wrap_rad));
        assert!(((m - g.tangent_point_m).norm() - g.span_m).abs() < 1e-12);
        assert!((g.length_m() - p.radius_m * g.wrap_rad - g.span_m).abs() < 1e-15);
        // The span leaves along the circle's tangent in the direction of travel.
        let th = g.phi_rad;
        let t = g.swivel * th.sin() - p.axis * th.cos();
        assert!((t + g.direction).norm() < 1e-9, "{t} vs {}", -g.direction);
    }
    assert!(worst_len < 1e-12, "length vs shortest path: {worst_len:e}");
    assert!(worst_beta < 1e-9, "wrap vs shortest path: {worst_beta:e}");
}

#[test]
fn length_derivative_is_minus_u() {
    let mut rng = Rng::new(5);
    let mut worst = 0.0_f64;
    for _ in 0..200 {
        let p = Pulley::new(rng.range(0.01, 0.3), unit(&mut rng)).unwrap();
        let a = Vector3::new(
            rng.range(-5.0, 5.0),
            rng.range(-5.0, 5.0),
            rng.range(0.0, 5.0),
        );
        let m = a + unit(&mut rng) * rng.range(0.5, 10.0);
        let Ok(g) = pulley_geometry(&p, &a, &m) else {
            continue;
        };
        let h = 1e-6;
        for k in 0..3 {
            let mut d = Vector3::zeros();
            d[k] = h;
            let lp = pulley_geometry(&p, &a, &(m + d)).unwrap().length_m();
            let lm = pulley_geometry(&p, &a, &(m - d)).unwrap().length_m();
            worst = worst.max(((lp - lm) / (2.0 * h) + g.direction[k]).abs());
        }
    }
    assert!(worst < 1e-7, "central difference of L vs −u: {worst:e}");
}

#[test]
fn spec_example_and_a_hand_case() {
    // M straight below the centre of a pulley fed from above: the cable leaves after
    // β = asin(r/d) on the side of the axis, L = rβ + √(d² − r²).
    let r = 0.05;
    let p = Pulley::new(r, Vector3::new(0.0, 0.0, -2.0)).unwrap();
    assert_eq!(p.axis, Vector3::new(0.0, 0.0, -1.0));
    let a = Vector3::new(1.0, 2.0, 3.0);
    let m = a + Vector3::new(r, 0.0, -3.0);
    let g = pulley_geometry(&p, &a, &m).unwrap();
    let beta = (r / 3.0).asin();
    assert!((g.wrap_rad - beta).abs() < 1e-14);
    assert!((g.length_m() - (r * beta + (9.0 - r * r).sqrt())).abs() < 1e-14);
    assert!((g.centre_m - (a + Vector3::new(r, 0.0, 0.0))).norm() < 1e-15);
    // Horizontal exit at the bottom of the pulley: a quarter turn.
    let m = a + Vector3::new(4.0, 0.0, -r);
    let g = pulley_geometry(&p, &a, &m).unwrap();
    assert!((g.wrap_rad - PI / 2.0).abs() < 1e-14);
    assert!((g.tangent_point_m - (a + Vector3::new(r, 0.0, -r))).norm() < 1e-14);
    assert!((g.length_m() - (r * PI / 2.0 + 4.0 - r)).abs() < 1e-14);
}

#[test]
fn platform_point_on_the_swivel_axis() {
    let p = Pulley::new(0.1, Vector3::new(0.3, -0.2, 0.9)).unwrap();
    let a = Vector3::new(0.5, 0.5, 2.0);
    let e = p.axis;
    // Beyond the entry point: straight on, no wrap.
    let m = a + e * 2.0;
    let g = pulley_geometry(&p, &a, &m).unwrap();
    assert_eq!(g.wrap_rad, 0.0);
    assert!((g.tangent_point_m - a).norm() < 1e-15);
    assert!((g.length_m() - 2.0).abs() < 1e-15);
    assert!((g.direction + e).norm() < 1e-15);
    // Nearby points converge to it.
    let side = e.cross(&Vector3::x()).normalize();
    for eps in [1e-3, 1e-6, 1e-9] {
        let gn = pulley_geometry(&p, &a, &(m + side * eps)).unwrap();
        assert!((gn.length_m() - 2.0).abs() < 2.0 * eps, "{eps}");
    }
    // Behind it: the cable turns back round the pulley; any swivel gives the same length,
    // and points near the axis converge to it.
    let m = a - e * 2.0;
    let g = pulley_geometry(&p, &a, &m).unwrap();
    let s = 2.0_f64;
    let phi = -PI + 2.0 * (s / 0.1).atan();
    assert!((g.wrap_rad - (PI - phi)).abs() < 1e-12);
    assert!((g.length_m() - (0.1 * (PI - phi) + s)).abs() < 1e-12);
    for eps in [1e-4, 1e-7] {
        let gn = pulley_geometry(&p, &a, &(m + side * eps)).unwrap();
        assert!(
            (gn.length_m() - g.length_m()).abs() < 1e-3 * eps.sqrt().max(eps),
            "{eps}"
        );
    }
}

#[test]
fn point_inside_the_pulley_is_a_status() {
    let p = Pulley::new(0.1, Vector3::new(0.0, 0.0, -1.0)).unwrap();
    let a = Vector3::zeros();
    let inside = Vector3::new(0.1, 0.0, -0.05);
    match pulley_geometry(&p, &a, &inside) {
        Err(PulleyStatus::InsidePulley { distance_m }) => {
            assert!((distance_m - 0.05).abs() < 1e-15)
        }
        other => panic!("expected inside_pulley, got {other:?}"),
    }
    assert!(pulley_geometry(&p, &a, &Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
    assert!(Pulley::new(0.0, Vector3::z()).is_none());
    assert!(Pulley::new(0.1, Vector3::zeros()).is_none());
    assert!(Pulley::new(f64::INFINITY, Vector3::z()).is_none());
}
