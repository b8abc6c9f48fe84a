//! Sagging cables over swivelling pulleys (SPEC §7.3, `cable::pulley`): the free span is a
//! catenary from the tangent point `C` whose tangent there is the pulley's. Checked by the
//! conditions themselves (the catenary's tangent at `C` lies in the pulley plane and is
//! tangent to the circle, and the catenary reaches the platform point), against an
//! independent fixed-point iteration over the per-cable TRDA solver, through the
//! given-length inverse, and in the limits (tiny pulley: the cable from the entry point;
//! weightless cable: the straight pulley geometry).

use cdpr::cable::pulley::{solve_length, solve_tension, PulleyCable, PulleySolution};
use cdpr::cable::{CableModel, CableParams, CablePlane, CableSolver};
use cdpr::kinematics::pulley::pulley_geometry;
use cdpr::model::Pulley;
use cdpr_testkit::Rng;
use nalgebra::Vector3;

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

struct Case {
    solver: CableSolver,
    pulley: Pulley,
    entry: Vector3<f64>,
    point: Vector3<f64>,
    tension: f64,
}

impl Case {
    fn cable(&self) -> PulleyCable<'_> {
        PulleyCable {
            solver: &self.solver,
            pulley: &self.pulley,
            entry_m: self.entry,
            up: Vector3::z(),
        }
    }
}

/// A random steel cable (d 2–8 mm, sagging or elastic-sagging) over a pulley of radius
/// 2–20 cm with a vertical or a random axis, to a platform point 0.5–15 m away, at a
/// tension that keeps `w L/τ` below 0.3.
fn random_case(rng: &mut Rng, vertical: bool) -> Case {
    let d = rng.range(0.002, 0.008);
    let model = if rng.chance(0.5) {
        CableModel::Catenary
    } else {
        CableModel::ElasticCatenary
    };
    let solver = CableSolver::new(model, CableParams::steel(d, 9.81));
    let axis = if vertical {
        Vector3::new(0.0, 0.0, if rng.chance(0.5) { -1.0 } else { 1.0 })
    } else {
        unit(rng)
    };
    let pulley = Pulley::new(rng.range(0.02, 0.2), axis).unwrap();
    let entry = Vector3::new(
        rng.range(-8.0, 8.0),
        rng.range(-8.0, 8.0),
        rng.range(2.0, 8.0),
    );
    let point = entry + unit(rng) * rng.range(0.5, 15.0);
    let w = solver.params.weight_per_m_n;
    let len = (point - entry).norm();
    let tension = (w * len / rng.range(0.01, 0.3)).max(5.0);
    Case {
        solver,
        pulley,
        entry,
        point,
        tension,
    }
}

/// The conditions of SPEC §7.3 checked from the solution's reported numbers with the
/// cable's forward map; returns the worst (tangent-in-plane, tangent-to-circle, reach)
/// residuals (rad, rad, relative).
fn conditions(case: &Case, s: &PulleySolution) -> (f64, f64, f64) {
    let e = case.pulley.axis;
    let r = case.pulley.radius_m;
    assert!(s.swivel.dot(&e).abs() < 1e-12 && (s.swivel.norm() - 1.0).abs() < 1e-12);
    let centre = case.entry + s.swivel * r;
    assert!(((s.tangent_point_m - centre).norm() - r).abs() < 1e-12);
    let span = &s.span;
    let plane = CablePlane::new(
        &s.tangent_point_m,
        &case.point,
        &Vector3::new(0.0, 0.0, -9.81),
    )
    .unwrap();
    // The catenary with the reported (H, V, L0s) reaches M from C.
    let fwd = case.solver.forward(span.h_n, span.v_n, span.length_m);
    let reach = (fwd.x_m - plane.x_m).abs().max((fwd.z_m - plane.z_m).abs()) / plane.chord_m();
    // Its tangent at C (anchor end, towards M).
    let w = case.solver.params.weight_per_m_n;
    let va = span.v_n - w * span.length_m;
    let t = (plane.x_hat * span.h_n + plane.z_hat * va).normalize();
    let normal = s.swivel.cross(&e);
    let in_plane = t.dot(&normal).abs();
    let radial = (s.tangent_point_m - centre) / r;
    let tangent = t.dot(&radial).abs();
    // Direction of travel: the circle's tangent at φ.
    let travel = s.swivel * s.phi_rad.sin() - e * s.phi_rad.cos();
    assert!(
        t.dot(&travel) > 0.999_999,
        "leaves backwards: {}",
        t.dot(&travel)
    );
    assert!((s.wrap_rad - (std::f64::consts::PI - s.phi_rad)).abs() < 1e-15 || s.wrap_rad == 0.0);
    (in_plane, tangent, reach)
}

fn check_given_tension(vertical: bool, seed: u64) {
    let mut rng = Rng::new(seed);
    let (mut worst, mut solved) = ([0.0_f64; 3], 0);
    for _ in 0..150 {
        let case = random_case(&mut rng, vertical);
        if pulley_geometry(&case.pulley, &case.entry, &case.point).is_err() {
            continue;
        }
        let s = solve_tension(&case.cable(), &case.point, case.tension, None);
        assert!(s.status.is_converged(), "{:?}: {}", s.status, s.residual);
        solved += 1;
        let (a, b, c) = conditions(&case, &s);
        worst = [worst[0].max(a), worst[1].max(b), worst[2].max(c)];
        // The platform-end tension is the given one; the whole length adds the wrap,
        // stretched by the span's anchor-end tension.
        assert!((s.span.tension_n - case.tension).abs() <= 1e-11 * case.tension);
        let ea = case.solver.params.axial_stiffness_n;
        let stretch = match (case.solver.model, ea) {
            (CableModel::ElasticCatenary, Some(ea)) => 1.0 + s.span.tension_anchor_n / ea,
            _ => 1.0,
        };
        let wrap = case.pulley.radius_m * s.wrap_rad;
        assert!((s.length_m - s.span.length_m - wrap / stretch).abs() < 1e-12 * s.length_m);
        let whole = s.cable();
        assert!((whole.length_m - s.length_m).abs() == 0.0);
        assert!((whole.arc_length_m - (s.span.arc_length_m + wrap)).abs() < 1e-12);
    }
    assert!(solved > 100, "{solved}");
    assert!(
        worst[0] < 1e-9 && worst[1] < 1e-9 && worst[2] < 1e-9,
        "{worst:?}"
    );
}

#[test]
fn vertical_axis_given_tension_meets_the_tangency_conditions() {
    check_given_tension(true, 3);
}

#[test]
fn general_axis_given_tension_meets_the_tangency_conditions() {
    check_given_tension(false, 4);
}

/// Independent reference: the pulley's tangent at `C(ψ, φ)` must be the anchor tangent of
/// the catenary that the per-cable TRDA solver hangs from `C` to `M`. `G(ψ, φ)` = the
/// `(ψ, φ)` that tangent asks for, minus `(ψ, φ)`; solved by Newton with a finite-difference
/// Jacobian (for a vertical axis `ψ` is held: the span is in the vertical plane through A and
/// M). Plain iteration of the map is not enough: for wraps beyond ~90° over a short span it
/// is unstable in `ψ`.
fn fixed_point(case: &Case) -> (f64, Vector3<f64>) {
    let e = case.pulley.axis;
    let r = case.pulley.radius_m;
    let g = pulley_geometry(&case.pulley, &case.entry, &case.point).unwrap();
    let b1 = if e.z.abs() < 0.9 {
        Vector3::z().cross(&e).normalize()
    } else {
        Vector3::x()
    };
    let b1 = (b1 - e * b1.dot(&e)).normalize();
    let b2 = e.cross(&b1);
    let vertical = e.cross(&Vector3::z()).norm() < 1e-12;
    let w = case.solver.params.weight_per_m_n;
    let stretch_of = |ta: f64| match (case.solver.model, case.solver.params.axial_stiffness_n) {
        (CableModel::ElasticCatenary, Some(ea)) => 1.0 + ta / ea,
        _ => 1.0,
    };
    // (C, asked (ψ, φ), whole length) at (ψ, φ).
    let map = |psi: f64, phi: f64| {
        let swivel = b1 * psi.cos() + b2 * psi.sin();
        let c = case.entry + (swivel * (1.0 + phi.cos()) + e * phi.sin()) * r;
        let plane = CablePlane::new(&c, &case.point, &Vector3::new(0.0, 0.0, -9.81)).unwrap();
        let sol = case
            .solver
            .solve_tension(plane.x_m, plane.z_m, case.tension);
        assert!(sol.status.is_converged());
        let va = sol.v_n - w * sol.length_m;
        let t = (plane.x_hat * sol.h_n + plane.z_hat * va).normalize();
        let perp = t - e * t.dot(&e);
        let s = (perp.normalize() * perp.dot(&swivel).signum()).normalize();
        let mut psi_new = s.dot(&b2).atan2(s.dot(&b1));
        while psi_new - psi > std::f64::consts::PI {
            psi_new -= 2.0 * std::f64::consts::PI;
        }
        while psi_new - psi < -std::f64::consts::PI {
            psi_new += 2.0 * std::f64::consts::PI;
        }
        let phi_new = t.dot(&s).atan2(-t.dot(&e));
        let length =
            sol.length_m + r * (std::f64::consts::PI - phi) / stretch_of(sol.tension_anchor_n);
        (c, psi_new - psi, phi_new - phi, length)
    };
    let mut psi = g.swivel.dot(&b2).atan2(g.swivel.dot(&b1));
    let mut phi = g.phi_rad;
    for _ in 0..40 {
        let (_, gp, gf, _) = map(psi, phi);
        if gp.abs().max(gf.abs()) < 1e-15 {
            break;
        }
        let h = 1e-7;
        if vertical {
            let (_, _, gf2, _) = map(psi, phi + h);
            phi -= gf / ((gf2 - gf) / h);
        } else {
            let (_, a1, b1_, _) = map(psi + h, phi);
            let (_, a2, b2_, _) = map(psi, phi + h);
            let j = nalgebra::Matrix2::new(
                (a1 - gp) / h,
                (a2 - gp) / h,
                (b1_ - gf) / h,
                (b2_ - gf) / h,
            );
            let d = j.try_inverse().unwrap() * nalgebra::Vector2::new(gp, gf);
            psi -= d[0];
            phi -= d[1];
        }
    }
    let (c, _, _, length) = map(psi, phi);
    (length, c)
}

#[test]
fn agrees_with_a_fixed_point_iteration_over_trda() {
    let mut rng = Rng::new(9);
    let mut worst = (0.0_f64, 0.0_f64);
    let mut n = 0;
    for k in 0..60 {
        let case = random_case(&mut rng, k % 2 == 0);
        if pulley_geometry(&case.pulley, &case.entry, &case.point).is_err() {
            continue;
        }
        let s = solve_tension(&case.cable(), &case.point, case.tension, None);
        let (length, c) = fixed_point(&case);
        if (s.length_m - length).abs() > 1e-9 {
            eprintln!("k {k} axis {:?} r {} A {:?} M {:?} tau {} model {:?}: ours L {} beta {} C {:?}; fp L {} C {:?}; straight beta {}",
                case.pulley.axis, case.pulley.radius_m, case.entry, case.point, case.tension, case.solver.model,
                s.length_m, s.wrap_rad, s.tangent_point_m, length, c,
                pulley_geometry(&case.pulley, &case.entry, &case.point).unwrap().wrap_rad);
        }
        worst.0 = worst.0.max((s.length_m - length).abs());
        worst.1 = worst.1.max((s.tangent_point_m - c).norm());
        n += 1;
    }
    assert!(n > 40);
    assert!(worst.0 < 1e-10 && worst.1 < 1e-10, "{worst:?}");
}

#[test]
fn given_length_inverts_given_tension() {
    let mut rng = Rng::new(21);
    let mut worst = (0.0_f64, 0.0_f64);
    for k in 0..120 {
        let case = random_case(&mut rng, k % 3 == 0);
        if pulley_geometry(&case.pulley, &case.entry, &case.point).is_err() {
            continue;
        }
        let s = solve_tension(&case.cable(), &case.point, case.tension, None);
        let b = solve_length(&case.cable(), &case.point, s.length_m, None);
        assert!(b.status.is_converged(), "{:?}", b.status);
        worst.0 = worst
            .0
            .max((b.span.tension_n - case.tension).abs() / case.tension);
        worst.1 = worst.1.max((b.tangent_point_m - s.tangent_point_m).norm());
        conditions(&case, &b);
        // Warm start from a nearby solution gives the same answer (the point moved 2 mm
        // towards the pulley, so that an inextensible cable still reaches it).
        let near = case.point + (case.entry - case.point).normalize() * 2e-3;
        let cold = solve_length(&case.cable(), &near, s.length_m, None);
        let warm = solve_length(&case.cable(), &near, s.length_m, Some(&b));
        assert!(cold.status.is_converged() && warm.status.is_converged());
        let d = (cold.span.tension_n - warm.span.tension_n).abs();
        assert!(d < 1e-8 * case.tension, "{d:e}");
    }
    // The tension of a nearly taut cable is sensitive to its length (EA/L ~ 1e5 N/m), so
    // the relative agreement is limited by the length's rounding.
    assert!(worst.0 < 1e-8 && worst.1 < 1e-9, "{worst:?}");
}

#[test]
fn limits_tiny_pulley_and_weightless_cable() {
    let mut rng = Rng::new(33);
    for k in 0..40 {
        let mut case = random_case(&mut rng, k % 2 == 0);
        // Tiny pulley: the catenary from the entry point.
        case.pulley = Pulley::new(1e-9, case.pulley.axis).unwrap();
        if pulley_geometry(&case.pulley, &case.entry, &case.point).is_err() {
            continue;
        }
        let s = solve_tension(&case.cable(), &case.point, case.tension, None);
        let plane =
            CablePlane::new(&case.entry, &case.point, &Vector3::new(0.0, 0.0, -9.81)).unwrap();
        let plain = case
            .solver
            .solve_tension(plane.x_m, plane.z_m, case.tension);
        assert!(
            (s.length_m - plain.length_m).abs() < 1e-7,
            "{} vs {}",
            s.length_m,
            plain.length_m
        );
    }
    for k in 0..40 {
        let mut case = random_case(&mut rng, k % 2 == 0);
        // Nearly weightless: the straight geometry, stretched under τ.
        case.solver.params.weight_per_m_n = 1e-9;
        let Ok(g) = pulley_geometry(&case.pulley, &case.entry, &case.point) else {
            continue;
        };
        let s = solve_tension(&case.cable(), &case.point, case.tension, None);
        let stretch = match (case.solver.model, case.solver.params.axial_stiffness_n) {
            (CableModel::ElasticCatenary, Some(ea)) => 1.0 + case.tension / ea,
            _ => 1.0,
        };
        assert!((s.length_m - g.length_m() / stretch).abs() < 1e-8);
        assert!((s.wrap_rad - g.wrap_rad).abs() < 1e-7);
    }
}

#[test]
fn massless_models_are_the_straight_geometry() {
    let mut rng = Rng::new(44);
    for k in 0..50 {
        let mut case = random_case(&mut rng, k % 2 == 0);
        let Ok(g) = pulley_geometry(&case.pulley, &case.entry, &case.point) else {
            continue;
        };
        for model in [CableModel::Straight, CableModel::Elastic] {
            case.solver.model = model;
            let s = solve_tension(&case.cable(), &case.point, case.tension, None);
            let ea = case.solver.params.axial_stiffness_n.unwrap();
            let stretch = if model == CableModel::Elastic {
                1.0 + case.tension / ea
            } else {
                1.0
            };
            assert!((s.length_m - g.length_m() / stretch).abs() < 1e-12);
            assert_eq!(s.wrap_m, g.wrap_m);
            assert!((s.span.chord_m - g.span_m).abs() < 1e-12);
            if model == CableModel::Elastic {
                let b = solve_length(&case.cable(), &case.point, s.length_m, None);
                assert!((b.span.tension_n - case.tension).abs() < 1e-6 * case.tension);
                let slack = solve_length(&case.cable(), &case.point, g.length_m() * 1.01, None);
                assert_eq!(slack.status, cdpr::cable::CableStatus::Slack);
            }
        }
    }
}

#[test]
fn inside_pulley_and_bad_inputs_are_statuses() {
    let solver = CableSolver::new(CableModel::Catenary, CableParams::steel(0.004, 9.81));
    let pulley = Pulley::new(0.1, Vector3::new(0.0, 0.0, -1.0)).unwrap();
    let cable = PulleyCable {
        solver: &solver,
        pulley: &pulley,
        entry_m: Vector3::zeros(),
        up: Vector3::z(),
    };
    let s = solve_tension(&cable, &Vector3::new(0.1, 0.0, -0.05), 100.0, None);
    assert!(s.inside_pulley);
    assert_eq!(s.status_name(), "inside_pulley");
    let s = solve_tension(&cable, &Vector3::new(3.0, 0.0, -1.0), f64::NAN, None);
    assert!(!s.status.is_converged() && !s.inside_pulley);
    let s = solve_length(&cable, &Vector3::new(3.0, 0.0, -1.0), -1.0, None);
    assert!(!s.status.is_converged());
    // Too short to reach (shorter than the straight path over the pulley): infeasible.
    let s = solve_length(&cable, &Vector3::new(3.0, 0.0, -1.0), 3.1, None);
    assert_eq!(s.status, cdpr::cable::CableStatus::Infeasible);
}

/// The pull on the platform of a solution, in B.
fn pull(s: &PulleySolution) -> Vector3<f64> {
    s.plane.force_on_platform(s.span.h_n, s.span.v_n)
}

#[test]
fn sensitivities_match_central_differences() {
    use cdpr::cable::pulley::sensitivity;
    let mut rng = Rng::new(55);
    let mut worst = [0.0_f64; 4];
    let mut n = 0;
    for k in 0..80 {
        let mut case = random_case(&mut rng, k % 2 == 0);
        if k % 5 == 4 {
            case.solver.model = CableModel::Elastic;
        }
        if pulley_geometry(&case.pulley, &case.entry, &case.point).is_err() {
            continue;
        }
        let cable = case.cable();
        let s = solve_tension(&cable, &case.point, case.tension, None);
        let Some(sens) = sensitivity(&cable, &case.point, &s) else {
            panic!("no sensitivity for {:?}", case.solver.model);
        };
        n += 1;
        let scale = case.tension;
        // Central differences with one Richardson step: the stiffness of a taut cable
        // changes fast with the end point, so plain O(h²) differences are not enough.
        let rich = |f: &dyn Fn(f64) -> Vector3<f64>, h: f64| {
            let d1 = (f(h) - f(-h)) / (2.0 * h);
            let d2 = (f(h / 2.0) - f(-h / 2.0)) / h;
            (d2 * 4.0 - d1) / 3.0
        };
        for j in 0..3 {
            let mut d = Vector3::zeros();
            d[j] = 1.0;
            let at = |t: f64| {
                pull(&solve_length(
                    &cable,
                    &(case.point + d * t),
                    s.length_m,
                    Some(&s),
                ))
            };
            let fd = rich(&at, 2e-6);
            let col = sens.d_force_d_point.column(j).into_owned();
            // Relative to the stiffness scale (EA/L can reach 1e6 N/m).
            let stiff = sens.d_force_d_point.norm().max(1.0);
            worst[0] = worst[0].max((fd - col).norm() / stiff);
        }
        let at = |t: f64| pull(&solve_length(&cable, &case.point, s.length_m + t, Some(&s)));
        let fd = rich(&at, 2e-7 * s.length_m);
        worst[1] = worst[1].max((fd - sens.d_force_d_length).norm() / sens.d_force_d_length.norm());
        // Large enough that the change of L0 stands out of the solves' 1e-13 tolerance.
        let ht = 1e-4 * scale;
        let at = |t: f64| {
            let st = solve_tension(&cable, &case.point, case.tension + t, Some(&s));
            let f = pull(&st);
            Vector3::new(f.x, f.y, f.z)
        };
        let fd = rich(&at, ht);
        worst[2] = worst[2].max((fd - sens.d_force_d_tension).norm());
        let len = |t: f64| {
            let st = solve_tension(&cable, &case.point, case.tension + t, Some(&s));
            Vector3::new(st.length_m, 0.0, 0.0)
        };
        let fd = rich(&len, ht).x;
        worst[3] = worst[3]
            .max((fd - sens.d_length_d_tension).abs() / sens.d_length_d_tension.abs().max(1e-12));
    }
    assert!(n > 50);
    assert!(worst.iter().all(|w| *w < 1e-5), "{worst:?}");
}
