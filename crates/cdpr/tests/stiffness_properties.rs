//! Properties of the tangent stiffness (SPEC §7.5, issue 17 items 1–2): where it is symmetric
//! and where not (and by exactly how much), the closed form of massless elastic cables, the
//! limits w → 0 and EA → ∞, the natural frequencies, the compliance, the smallest
//! translational stiffness, and the statuses (rigid, unstable, infeasible, error).

mod stiffness_common;

use cdpr::cable::CableModel;
use cdpr::dynamics::RigidBody;
use cdpr::model::builtin;
use cdpr::sag::stiffness::symmetric_eigenvalues;
use cdpr::sag::Coupling;
use cdpr::statics::Load;
use cdpr::stiffness::{StiffnessSolver, StiffnessStatus};
use cdpr::{Pose, Robot};
use cdpr_testkit::{feasible_poses, random_robot, Rng, RobotShape};
use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3};
use stiffness_common::{
    fd_step, fd_stiffness, k_matrix, rel, residual, set_cable, set_com, settings, solve, variant,
};

fn pose(v: [f64; 6]) -> Pose {
    Pose::from_slice(&v).unwrap()
}

/// The rotational block of `K − Kᵀ` and the largest entry of the other blocks.
fn antisymmetry(k: &DMatrix<f64>) -> (Matrix3<f64>, f64) {
    let d = k - k.transpose();
    let mut rot = Matrix3::zeros();
    let mut other = 0.0f64;
    for i in 0..6 {
        for j in 0..6 {
            if i >= 3 && j >= 3 {
                rot[(i - 3, j - 3)] = d[(i, j)];
            } else {
                other = other.max(d[(i, j)].abs());
            }
        }
    }
    (rot, other)
}

#[test]
fn symmetric_at_equilibria_under_conservative_loads() {
    // Offset centre of mass, payload and a constant force at O_p: all conservative.
    let robot = variant(&builtin("tho8").unwrap(), |t| {
        set_com(t, [0.05, -0.03, 0.1])
    });
    let load = Load {
        payload_kg: 10.0,
        wrench: [20.0, -10.0, 5.0, 0.0, 0.0, 0.0],
    };
    for model in [CableModel::Elastic, CableModel::ElasticCatenary] {
        let s = settings(model, Coupling::Coupled, load);
        let case = solve(&robot, &s, &pose([0.3, -0.2, 1.2, 0.02, -0.03, 0.05])).unwrap();
        assert!(case.report.equilibrium_residual < 1e-8);
        assert!(case.report.asymmetry < 1e-12, "{}", case.report.asymmetry);
    }
    // Random robots (every one has an offset centre of mass).
    let mut rng = Rng::new(99);
    let mut tested = 0;
    for _ in 0..30 {
        if tested >= 4 {
            break;
        }
        let robot = random_robot(&mut rng, RobotShape::Suspended, 8);
        for p in feasible_poses(&robot, &mut rng, 2, 2000) {
            let s = settings(
                CableModel::ElasticCatenary,
                Coupling::Coupled,
                Load::default(),
            );
            if let Some(case) = solve(&robot, &s, &p) {
                assert!(case.report.asymmetry < 1e-11, "{}", case.report.asymmetry);
                tested += 1;
            }
        }
    }
    assert!(tested >= 4, "{tested}");
}

#[test]
fn antisymmetric_part_is_the_moment_of_the_cables_and_the_weight() {
    // K − Kᵀ = [[0, 0], [0, [M]×]] with M = Σ (R b_i) × f_i + (R c) × m g, the moment about
    // O_p of the conservative loads. (1) At an equilibrium balancing a constant external
    // moment m_ext (not conservative on SO(3)): M = −m_ext, so K is not symmetric.
    let robot = builtin("tho8").unwrap();
    let m_ext = [3.0, -2.0, 1.5];
    let load = Load {
        payload_kg: 0.0,
        wrench: [0.0, 0.0, 0.0, m_ext[0], m_ext[1], m_ext[2]],
    };
    let s = settings(CableModel::ElasticCatenary, Coupling::Coupled, load);
    let case = solve(&robot, &s, &pose([0.2, 0.1, 1.1, 0.01, 0.0, -0.02])).unwrap();
    let k = k_matrix(&case.report);
    let (rot, other) = antisymmetry(&k);
    let want = -Vector3::from(m_ext).cross_matrix();
    assert!((rot - want).norm() < 1e-8 * want.norm(), "{rot} vs {want}");
    assert!(other < 1e-12 * k.norm(), "{other}");
    assert!(case.report.asymmetry > 1e-7);
    // (2) Decoupled sag IK: the platform is not in equilibrium at the pose; M is whatever the
    // catenary end forces and the weight leave (here: the residual's moment).
    for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
        let s = settings(model, Coupling::Decoupled, Load::default());
        let p = pose([-0.6, 0.4, 0.9, 0.04, -0.03, 0.05]);
        let case = solve(&robot, &s, &p).unwrap();
        assert!(case.report.equilibrium_residual > 1e-3);
        let k = k_matrix(&case.report);
        let r = residual(
            &robot,
            model,
            &case.lengths,
            &Load::default(),
            &p.position_m,
            &p.rotation(),
        );
        let want = Vector3::new(r[3], r[4], r[5]).cross_matrix();
        let (rot, other) = antisymmetry(&k);
        assert!(
            (rot - want).norm() < 1e-6 * want.norm().max(1e-9),
            "{rot} vs {want}"
        );
        assert!(other < 1e-12 * k.norm(), "{other}");
        assert!(case.report.asymmetry > 1e-9, "{}", case.report.asymmetry);
    }
}

/// The textbook stiffness of massless elastic cables (e.g. Behzadipour & Khajepour 2006),
/// written independently of the library's assembly: per cable `k_i = EA/L0` along `u` and
/// `τ/L` across it, `K_p = k u uᵀ + (τ/L)(I − u uᵀ)`, then
/// `K = Σ [[K_p, −K_p [p]×], [[p]× K_p, −[p]× K_p [p]× − [τu]×[p]×]] − [[0,0],[0,[m g]×[R c]×]]`.
fn elastic_closed_form(robot: &Robot, p: &Pose, tensions: &[f64], lengths: &[f64]) -> DMatrix<f64> {
    let rot = p.rotation();
    let mut k = Matrix6::zeros();
    for (i, c) in robot.cables().iter().enumerate() {
        let pb = rot * c.attachment_m;
        let l = c.anchor_m - (p.position_m + pb);
        let (len, u) = (l.norm(), l.normalize());
        let ea = c.props.axial_stiffness_n().unwrap();
        let tau = tensions[i];
        let kp = u * u.transpose() * (ea / lengths[i])
            + (Matrix3::identity() - u * u.transpose()) * (tau / len);
        let px = pb.cross_matrix();
        let fx = (u * tau).cross_matrix();
        let blocks = [
            (0, 0, kp),
            (0, 3, -kp * px),
            (3, 0, px * kp),
            (3, 3, -px * kp * px - fx * px),
        ];
        for (r0, c0, b) in blocks {
            let mut v = k.fixed_view_mut::<3, 3>(r0, c0);
            v += b;
        }
    }
    let fg = robot.platform().mass_kg * robot.gravity_m_s2();
    let g = -fg.cross_matrix() * (rot * robot.platform().com_m).cross_matrix();
    let mut v = k.fixed_view_mut::<3, 3>(3, 3);
    v += g;
    let rows = robot.motion().rows();
    DMatrix::from_fn(rows.len(), rows.len(), |a, b| k[(rows[a], rows[b])])
}

#[test]
fn massless_elastic_cables_match_the_closed_form() {
    let mut cases: Vec<(Robot, Pose)> = vec![
        (
            builtin("tho8").unwrap(),
            pose([0.1, -0.2, 1.0, 0.01, 0.02, -0.03]),
        ),
        (
            variant(&builtin("tho8").unwrap(), |t| {
                set_com(t, [0.04, 0.02, -0.08])
            }),
            pose([-0.5, 0.4, 1.3, -0.03, 0.02, 0.04]),
        ),
        (
            builtin("large16").unwrap(),
            pose([2.0, -1.0, 4.0, 0.0, 0.02, 0.03]),
        ),
        (
            builtin("planar4").unwrap(),
            pose([0.1, 0.0, 1.1, 0.0, 0.05, 0.0]),
        ),
        (
            builtin("camera4").unwrap(),
            pose([1.0, -1.0, 2.0, 0.0, 0.0, 0.0]),
        ),
    ];
    let mut rng = Rng::new(5);
    for shape in [RobotShape::Suspended, RobotShape::FullyConstrained] {
        for _ in 0..3 {
            let robot = random_robot(&mut rng, shape, 8);
            if let Some(p) = feasible_poses(&robot, &mut rng, 1, 2000).first() {
                cases.push((robot.clone(), *p));
            }
        }
    }
    assert!(cases.len() >= 8);
    let mut compared = 0;
    for (robot, p) in &cases {
        let s = settings(CableModel::Elastic, Coupling::Coupled, Load::default());
        let mut solver = StiffnessSolver::new(robot, s);
        let r = solver.solve(robot, &p.to_array());
        let ik = solver.ik_report();
        if ik.status != cdpr::pipeline::IkStatus::Ok {
            // The random robots' poses are feasible for qpa with τ_ref = mid, a few not for
            // the massless elastic model's (here: τ_ref = min) solution.
            continue;
        }
        let tensions: Vec<f64> = ik.cables.iter().map(|c| c.tension_n).collect();
        let want = elastic_closed_form(robot, p, &tensions, &r.length_m);
        let got = k_matrix(&r);
        // Cables at τ = 0 (τ_min = 0) are slack in K but would add EA/L0 u uᵀ here.
        if tensions.contains(&0.0) {
            continue;
        }
        assert!(
            rel(&got, &want) < 1e-10,
            "{} {:?}: {:.2e}",
            robot.name(),
            p,
            rel(&got, &want)
        );
        compared += 1;
    }
    eprintln!("closed form: {compared} of {} cases compared", cases.len());
    assert!(compared >= 6, "{compared}");
}

#[test]
fn elastic_catenary_tends_to_the_elastic_cable_as_the_weight_vanishes() {
    let tho8 = builtin("tho8").unwrap();
    let p = pose([0.3, 0.2, 1.1, 0.02, -0.01, 0.03]);
    let s = settings(CableModel::Elastic, Coupling::Coupled, Load::default());
    let k_el = k_matrix(&solve(&tho8, &s, &p).unwrap().report);
    let mut last = f64::INFINITY;
    for rho in [1e-1, 1e-3, 1e-5, 1e-7] {
        let light = variant(&tho8, |t| set_cable(t, "linear_density_kg_per_m", rho));
        let s = settings(
            CableModel::ElasticCatenary,
            Coupling::Coupled,
            Load::default(),
        );
        let k = k_matrix(&solve(&light, &s, &p).unwrap().report);
        let e = rel(&k, &k_el);
        eprintln!("ρ = {rho:e} kg/m: ‖K_ec − K_elastic‖/‖K_elastic‖ = {e:.2e}");
        assert!(e < last, "{e} ≥ {last}");
        last = e;
    }
    assert!(last < 1e-6, "{last}");
}

#[test]
fn elastic_catenary_tends_to_the_inextensible_catenary_as_ea_grows() {
    let tho8 = builtin("tho8").unwrap();
    let p = pose([0.3, 0.2, 1.1, 0.02, -0.01, 0.03]);
    let s = settings(CableModel::Catenary, Coupling::Coupled, Load::default());
    let k_cat = k_matrix(&solve(&tho8, &s, &p).unwrap().report);
    let mut last = f64::INFINITY;
    for e_pa in [1e11, 1e13, 1e15, 1e17] {
        let stiff = variant(&tho8, |t| set_cable(t, "youngs_modulus_pa", e_pa));
        let s = settings(
            CableModel::ElasticCatenary,
            Coupling::Coupled,
            Load::default(),
        );
        let k = k_matrix(&solve(&stiff, &s, &p).unwrap().report);
        let e = rel(&k, &k_cat);
        eprintln!("E = {e_pa:e} Pa: ‖K_ec − K_catenary‖/‖K_catenary‖ = {e:.2e}");
        assert!(e < last, "{e} ≥ {last}");
        last = e;
    }
    assert!(last < 1e-5, "{last}");
}

#[test]
fn sag_softens_long_cables() {
    // Irvine: a sagging cable is softer along its chord than EA/L0; on large16 (cables up to
    // 13 m, 6 mm steel) the platform's smallest translational stiffness drops.
    let robot = builtin("large16").unwrap();
    for v in [
        [0.0, 0.0, 2.0, 0.0, 0.0, 0.0],
        [3.0, -2.0, 4.0, 0.0, 0.02, 0.0],
    ] {
        let p = pose(v);
        let get = |model| {
            let s = settings(model, Coupling::Coupled, Load::default());
            solve(&robot, &s, &p).unwrap().report
        };
        let (el, ec) = (get(CableModel::Elastic), get(CableModel::ElasticCatenary));
        let (k_el, k_ec) = (
            el.min_translational_stiffness_n_per_m,
            ec.min_translational_stiffness_n_per_m,
        );
        eprintln!("large16 {v:?}: elastic {k_el:.4e} N/m, elastic catenary {k_ec:.4e} N/m");
        assert!(k_ec < k_el && k_ec > 0.0);
        assert!(ec.natural_frequencies_hz[0] < el.natural_frequencies_hz[0]);
    }
}

#[test]
fn natural_frequencies_solve_the_generalised_eigenproblem() {
    let tho8 = variant(&builtin("tho8").unwrap(), |t| {
        set_com(t, [0.03, -0.02, 0.12])
    });
    let load = Load {
        payload_kg: 15.0,
        wrench: [0.0; 6],
    };
    for (robot, v) in [
        (tho8, [0.2, -0.3, 1.2, 0.03, -0.02, 0.04]),
        (builtin("planar4").unwrap(), [0.1, 0.0, 1.1, 0.0, 0.05, 0.0]),
        (builtin("large16").unwrap(), [1.0, 2.0, 3.0, 0.02, 0.0, 0.0]),
    ] {
        let p = pose(v);
        let s = settings(CableModel::ElasticCatenary, Coupling::Coupled, load);
        let r = solve(&robot, &s, &p).unwrap().report;
        let k = k_matrix(&r);
        let n = k.nrows();
        let m6 = RigidBody::for_robot(&robot, &load).mass_matrix(&p.rotation());
        let rows = robot.motion().rows();
        let m = DMatrix::from_fn(n, n, |a, b| m6[(rows[a], rows[b])]);
        // Reference: nalgebra's symmetric eigensolver on L⁻¹ K Lᵀ⁻¹ (M = L Lᵀ).
        let l = m.clone().cholesky().unwrap().l();
        let li = l.try_inverse().unwrap();
        let a = &li * &k * li.transpose();
        let mut want: Vec<f64> = a
            .symmetric_eigenvalues()
            .iter()
            .map(|w| w.sqrt() / (2.0 * std::f64::consts::PI))
            .collect();
        want.sort_by(f64::total_cmp);
        let got = &r.natural_frequencies_hz;
        assert_eq!(got.len(), n);
        assert!(got.windows(2).all(|w| w[0] <= w[1]), "ascending: {got:?}");
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() < 1e-9 * w, "{g} vs {w}");
            // det(K − ω² M) = 0: the smallest singular value vanishes.
            let omega2 = (2.0 * std::f64::consts::PI * g).powi(2);
            let sv = (&k - &m * omega2).singular_values();
            assert!(sv.min() < 1e-8 * sv.max(), "{}", sv.min() / sv.max());
        }
        eprintln!("{} {v:?}: {got:.4?} Hz", robot.name());
    }
    // A point mass (camera4, 3T): ω² = eigenvalues of K / m.
    let robot = builtin("camera4").unwrap();
    let s = settings(
        CableModel::ElasticCatenary,
        Coupling::Coupled,
        Load::default(),
    );
    let r = solve(&robot, &s, &pose([1.0, -1.0, 2.0, 0.0, 0.0, 0.0]))
        .unwrap()
        .report;
    let mut want: Vec<f64> = k_matrix(&r)
        .symmetric_eigenvalues()
        .iter()
        .map(|l| (l / 5.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    want.sort_by(f64::total_cmp);
    for (g, w) in r.natural_frequencies_hz.iter().zip(&want) {
        assert!((g - w).abs() < 1e-10 * w, "{g} vs {w}");
    }
}

#[test]
fn tridiagonal_ql_eigenvalues_match_nalgebra() {
    let mut rng = Rng::new(3);
    for n in 1..=6 {
        for _ in 0..20 {
            let mut a = Matrix6::zeros();
            for i in 0..n {
                for j in 0..=i {
                    let v = rng.range(-1.0, 1.0) * 10f64.powf(rng.range(-3.0, 6.0));
                    a[(i, j)] = v;
                    a[(j, i)] = v;
                }
            }
            let mut got = symmetric_eigenvalues(&a, n)[..n].to_vec();
            got.sort_by(f64::total_cmp);
            let block = DMatrix::from_fn(n, n, |i, j| a[(i, j)]);
            let mut want: Vec<f64> = block.symmetric_eigenvalues().iter().copied().collect();
            want.sort_by(f64::total_cmp);
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() <= 1e-12 * block.norm(), "n {n}: {g} vs {w}");
            }
        }
    }
}

#[test]
fn compliance_solves_k_dx_equals_dw_and_min_stiffness_is_the_worst_direction() {
    let dw = [10.0, -5.0, 20.0, 1.0, -2.0, 0.5];
    let mut rng = Rng::new(11);
    for (name, v) in [
        ("tho8", [0.1, -0.2, 1.0, 0.01, 0.02, -0.03]),
        ("large16", [-3.0, 1.0, 5.0, 0.0, 0.03, 0.01]),
        ("planar4", [0.1, 0.0, 1.1, 0.0, 0.05, 0.0]),
        ("camera4", [1.0, -1.0, 2.0, 0.0, 0.0, 0.0]),
    ] {
        let robot = builtin(name).unwrap();
        let mut s = settings(
            CableModel::ElasticCatenary,
            Coupling::Coupled,
            Load::default(),
        );
        s.wrench = Some(dw);
        let r = solve(&robot, &s, &pose(v)).unwrap().report;
        let k = k_matrix(&r);
        let rows = robot.motion().rows();
        let want = nalgebra::DVector::from_iterator(rows.len(), rows.iter().map(|&i| dw[i]));
        let dx = nalgebra::DVector::from_vec(r.compliance_displacement.clone().unwrap());
        assert!((&k * &dx - &want).norm() < 1e-10 * want.norm());
        // 1/(dᵀ C_tt d) over random unit directions d of the pattern's translations: never
        // below the reported minimum, and close to it for the best sample.
        let c = k.clone().try_inverse().unwrap();
        let nt = rows.iter().filter(|&&i| i < 3).count();
        let kmin = r.min_translational_stiffness_n_per_m;
        let mut best = f64::INFINITY;
        for _ in 0..20_000 {
            let d: Vec<f64> = (0..nt).map(|_| rng.range(-1.0, 1.0)).collect();
            let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
            let mut q = 0.0;
            for i in 0..nt {
                for j in 0..nt {
                    q += d[i] * c[(i, j)] * d[j] / (norm * norm);
                }
            }
            let stiffness = 1.0 / q;
            assert!(stiffness >= kmin * (1.0 - 1e-12), "{stiffness} < {kmin}");
            best = best.min(stiffness);
        }
        assert!(
            best < kmin * 1.02,
            "{name}: best sample {best}, minimum {kmin}"
        );
    }
}

#[test]
fn statuses_rigid_unstable_infeasible_error() {
    let tho8 = builtin("tho8").unwrap();
    let at = [0.1, -0.2, 1.0, 0.01, 0.02, -0.03];
    let run = |robot: &Robot, model, v: &[f64]| {
        let s = settings(model, Coupling::Coupled, Load::default());
        StiffnessSolver::new(robot, s).solve(robot, v)
    };
    // Straight cables, and an elastic model of cables without a Young's modulus: rigid.
    let r = run(&tho8, CableModel::Straight, &at);
    assert_eq!(r.status, StiffnessStatus::Rigid);
    assert!(r.message.unwrap().contains("inextensible"));
    assert_eq!(r.length_m.len(), 8);
    let stiff = variant(&tho8, |t| {
        let c = t.get_mut("cable").unwrap().as_table_mut().unwrap();
        c.remove("material");
        c.insert("linear_density_kg_per_m".into(), toml::Value::Float(0.1));
    });
    assert_eq!(
        run(&stiff, CableModel::Elastic, &at).status,
        StiffnessStatus::Rigid
    );
    // ... while an inextensible heavy cable has a finite stiffness (its sag).
    assert_eq!(
        run(&stiff, CableModel::ElasticCatenary, &at).status,
        StiffnessStatus::Ok
    );
    // A centre of mass far above the platform origin: an inverted pendulum, unstable; K is
    // still the derivative of the residual (the weight's turn included).
    let top = variant(&tho8, |t| {
        set_com(t, [0.0, 0.0, 1.0]);
        // Attachments within 6 mm of O_p: little rotational stiffness from the cables.
        for c in t.get_mut("cables").unwrap().as_array_mut().unwrap() {
            let b = c.get_mut("attachment_m").unwrap().as_array_mut().unwrap();
            for v in b.iter_mut() {
                *v = toml::Value::Float(v.as_float().unwrap() * 0.02);
            }
        }
    });
    let r = run(
        &top,
        CableModel::ElasticCatenary,
        &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
    );
    assert_eq!(
        r.status,
        StiffnessStatus::Unstable,
        "{:?}",
        r.natural_frequencies_hz
    );
    assert!(r.natural_frequencies_hz[0] < 0.0);
    assert_eq!(r.min_translational_stiffness_n_per_m, 0.0);
    let p = pose([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    let s = settings(
        CableModel::ElasticCatenary,
        Coupling::Coupled,
        Load::default(),
    );
    let case = solve(&top, &s, &p).unwrap();
    let fd = fd_stiffness(
        &top,
        CableModel::ElasticCatenary,
        &case.lengths,
        &Load::default(),
        &p,
        fd_step(CableModel::ElasticCatenary, &case),
    );
    assert!(rel(&k_matrix(&case.report), &fd) < 1e-6);
    // Infeasible pose, NaN pose, pose outside the motion pattern.
    let r = run(
        &tho8,
        CableModel::ElasticCatenary,
        &[2.4, 0.0, 0.2, 0.0, 0.0, 0.0],
    );
    assert_eq!(r.status, StiffnessStatus::Infeasible);
    assert!(r.stiffness_matrix.is_empty());
    let r = run(
        &tho8,
        CableModel::ElasticCatenary,
        &[f64::NAN, 0.0, 1.0, 0.0, 0.0, 0.0],
    );
    assert_eq!(r.status, StiffnessStatus::Error);
    let planar = builtin("planar4").unwrap();
    let r = run(
        &planar,
        CableModel::ElasticCatenary,
        &[0.1, 0.2, 1.1, 0.0, 0.0, 0.0],
    );
    assert_eq!(r.status, StiffnessStatus::Error);
    assert!(r.message.unwrap().contains('y'));
    // Decoupled: the residual is reported; coupled: equilibrium.
    let mut s = settings(
        CableModel::ElasticCatenary,
        Coupling::Decoupled,
        Load::default(),
    );
    let dec = StiffnessSolver::new(&tho8, s.clone()).solve(&tho8, &at);
    assert!(dec.equilibrium_residual > 1e-3 && dec.coupling == Coupling::Decoupled);
    s.pipeline.coupling = Coupling::Coupled;
    let cou = StiffnessSolver::new(&tho8, s).solve(&tho8, &at);
    assert!(cou.equilibrium_residual < 1e-8 && cou.coupling == Coupling::Coupled);
}

#[test]
fn workspace_criterion_is_the_reports_smallest_stiffness() {
    use cdpr::workspace::{
        CableChoice, Criterion, SaggingCables, StiffnessLimit, WorkspaceEvaluator,
        WorkspaceSettings,
    };
    let robot = builtin("large16").unwrap();
    let limit = StiffnessLimit {
        min_n_per_m: 5e4,
        load: Load {
            payload_kg: 20.0,
            wrench: [0.0; 6],
        },
    };
    let straight = WorkspaceSettings {
        criterion: Criterion::Stiffness(limit),
        ..WorkspaceSettings::default()
    };
    assert!(WorkspaceEvaluator::new(&robot, straight.clone()).is_err());
    // Limits between the stiffness at the centre and at the edges of each model.
    for (model, min) in [
        (CableModel::Elastic, 3e5),
        (CableModel::ElasticCatenary, 5e4),
    ] {
        let limit = StiffnessLimit {
            min_n_per_m: min,
            ..limit
        };
        let s = WorkspaceSettings {
            criterion: Criterion::Stiffness(limit),
            cable: CableChoice::Sagging(SaggingCables {
                model,
                ..SaggingCables::default()
            }),
            ..straight.clone()
        };
        let mut e = WorkspaceEvaluator::new(&robot, s).unwrap();
        let mut seen = [false; 2];
        for v in [
            [0.0, 0.0, 2.0, 0.0, 0.0, 0.0],
            [5.0, 4.0, 6.0, 0.0, 0.0, 0.0],
            [-6.0, 1.0, 3.0, 0.0, 0.0, 0.0],
            [7.9, 7.9, 7.9, 0.0, 0.0, 0.0],
        ] {
            let p = pose(v);
            let got = e.evaluate(&robot, &p);
            let sset = settings(model, Coupling::Coupled, limit.load);
            let r = StiffnessSolver::new(&robot, sset).solve(&robot, &v);
            if r.status == StiffnessStatus::Ok {
                let k = r.min_translational_stiffness_n_per_m;
                assert_eq!(got.margin, k - min, "{v:?}");
                assert_eq!(got.feasible, k >= min);
                seen[got.feasible as usize] = true;
            } else {
                assert!(!got.feasible && got.margin == f64::NEG_INFINITY, "{v:?}");
            }
        }
        assert_eq!(seen, [true, true], "{}", model.name());
    }
}
