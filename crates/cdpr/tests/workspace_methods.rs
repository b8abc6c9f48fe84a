//! Hyperplane shifting against linear programs on random robots of every motion pattern:
//! the library's LP method (dual simplex, one LP per box vertex) and an independent reference
//! LP (microlp) must agree with the hyperplane facets on feasibility and on the margins; plus
//! the set relations between the criteria.

mod workspace_common;

use cdpr::statics::{external_wrench, reduce_wrench, Load};
use cdpr::workspace::{
    Criterion, Method, PointResult, WfwMargin, WorkspaceEvaluator, WorkspaceSettings, WrenchSet,
};
use cdpr::{Motion, Pose, Robot, StraightIk};
use workspace_common::{
    lp_feasible, lp_max_shift, perturbed_tho8, random_robot, robot_with_mass, Rng,
};

const PATTERNS: [&str; 5] = ["3R3T", "2R3T", "3T", "1R2T", "2T"];

fn random_pose(rng: &mut Rng, robot: &Robot) -> Pose {
    let raw = [
        rng.range(-1.5, 1.5),
        rng.range(-1.5, 1.5),
        rng.range(-0.5, 2.5),
        rng.range(-0.3, 0.3),
        rng.range(-0.3, 0.3),
        rng.range(-0.3, 0.3),
    ];
    let rows = robot.motion().rows();
    let v: Vec<f64> = (0..6)
        .map(|k| if rows.contains(&k) { raw[k] } else { 0.0 })
        .collect();
    Pose::from_slice(&v).unwrap()
}

fn settings(criterion: Criterion, method: Method, margin: WfwMargin) -> WorkspaceSettings {
    WorkspaceSettings {
        criterion,
        method,
        wfw_margin: margin,
        ..WorkspaceSettings::default()
    }
}

fn eval(robot: &Robot, s: WorkspaceSettings, pose: &Pose) -> PointResult {
    WorkspaceEvaluator::new(robot, s)
        .unwrap()
        .evaluate(robot, pose)
}

/// The external wrench (reduced) and `A` at a pose.
fn statics(robot: &Robot, pose: &Pose, load: &Load) -> (nalgebra::DMatrix<f64>, Vec<f64>) {
    let mut ik = StraightIk::new(robot);
    ik.compute(robot, pose).unwrap();
    let w6 = external_wrench(robot, &ik.rotation, load);
    let mut w = vec![0.0; robot.dof()];
    reduce_wrench(robot, &w6, &mut w);
    (ik.structure.clone(), w)
}

/// Reference: every vertex of the box feasible (microlp).
fn reference_box_feasible(
    a: &nalgebra::DMatrix<f64>,
    w: &[f64],
    half: &[f64],
    tmin: &[f64],
    tmax: &[f64],
) -> bool {
    let n = w.len();
    (0..1usize << n).all(|mask| {
        let b: Vec<f64> = (0..n)
            .map(|j| {
                let s = if mask >> j & 1 == 1 { 1.0 } else { -1.0 };
                -(w[j] + s * half[j])
            })
            .collect();
        lp_feasible(a, &b, tmin, tmax)
    })
}

#[test]
fn wfw_methods_agree_on_random_robots_and_boxes() {
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let mut counts = [[0usize; 2]; 5];
    for (p, motion) in PATTERNS.iter().enumerate() {
        let n = motion.parse::<Motion>().ok().unwrap().dof();
        for trial in 0..6 {
            let m = n + trial % 4;
            let robot = if n >= 5 && trial % 2 == 0 {
                perturbed_tho8(&mut rng, motion)
            } else {
                random_robot(&mut rng, motion, m)
            };
            let m = robot.cable_count();
            let (tmin, tmax) = (robot.tension_min_n(), robot.tension_max_n());
            for _ in 0..12 {
                let pose = random_pose(&mut rng, &robot);
                let with_box = rng.unit() < 0.5;
                let mut half = [0.0; 6];
                if with_box {
                    for h in half.iter_mut() {
                        *h = rng.range(0.0, 40.0);
                    }
                }
                let wrenches = WrenchSet {
                    load: Load::default(),
                    half_widths: half,
                };
                let crit = Criterion::Wfw(wrenches);
                let hp_cap = eval(
                    &robot,
                    settings(crit, Method::HyperplaneShifting, WfwMargin::Capacity),
                    &pose,
                );
                let hp_td = eval(
                    &robot,
                    settings(crit, Method::HyperplaneShifting, WfwMargin::TensionDistance),
                    &pose,
                );
                let lp = eval(
                    &robot,
                    settings(crit, Method::LinearProgram, WfwMargin::TensionDistance),
                    &pose,
                );
                // the two hyperplane margins have the same sign
                assert_eq!(hp_cap.feasible, hp_td.feasible, "{motion} {pose:?}");
                if hp_td.margin.is_finite() && hp_td.margin.abs() < 1e-6 {
                    continue; // on the boundary: rounding decides
                }
                assert_eq!(
                    hp_td.feasible, lp.feasible,
                    "{motion} m={m} {pose:?}: {hp_td:?} {lp:?}"
                );
                let (a, w) = statics(&robot, &pose, &Load::default());
                let reduced: Vec<f64> = robot.motion().rows().iter().map(|&k| half[k]).collect();
                let reference = reference_box_feasible(&a, &w, &reduced, &tmin, &tmax);
                assert_eq!(
                    hp_td.feasible, reference,
                    "{motion} m={m} {pose:?} reference"
                );
                if hp_td.margin.is_finite() && hp_td.margin > -1e3 {
                    let tol = 1e-6 * (1.0 + hp_td.margin.abs());
                    assert!(
                        (hp_td.margin - lp.margin).abs() < tol,
                        "{motion} m={m}: hyperplane {} vs LP {}",
                        hp_td.margin,
                        lp.margin
                    );
                }
                counts[p][usize::from(hp_td.feasible)] += 1;
            }
        }
    }
    for (p, c) in counts.iter().enumerate() {
        assert!(
            c[0] > 0 && c[1] > 0,
            "{}: {c:?} (need both outcomes)",
            PATTERNS[p]
        );
    }
}

#[test]
fn gravity_tension_distance_matches_the_reference_lp() {
    let mut rng = Rng(0x0dd_ba11_2024);
    for motion in PATTERNS {
        let n = motion.parse::<Motion>().ok().unwrap().dof();
        for trial in 0..5 {
            let robot = random_robot(&mut rng, motion, n + 1 + trial % 3);
            let (tmin, tmax) = (robot.tension_min_n(), robot.tension_max_n());
            let cap = tmin
                .iter()
                .zip(&tmax)
                .map(|(a, b)| 0.5 * (b - a))
                .fold(f64::INFINITY, f64::min);
            for _ in 0..10 {
                let pose = random_pose(&mut rng, &robot);
                let (a, w) = statics(&robot, &pose, &Load::default());
                let b: Vec<f64> = w.iter().map(|v| -v).collect();
                let reference = lp_max_shift(&a, &b, &tmin, &tmax, 1.0, 1.0, cap);
                let crit = Criterion::Wfw(WrenchSet::default());
                let hp = eval(
                    &robot,
                    settings(crit, Method::HyperplaneShifting, WfwMargin::TensionDistance),
                    &pose,
                );
                match reference {
                    Some(t) if t > -1e5 => assert!(
                        (hp.margin - t).abs() < 1e-6 * (1.0 + t.abs()),
                        "{motion}: hyperplane {} vs reference {t}",
                        hp.margin
                    ),
                    _ => assert!(hp.margin < -1e5 || hp.margin == f64::NEG_INFINITY),
                }
            }
        }
    }
}

#[test]
fn wcw_margin_matches_both_lps() {
    let mut rng = Rng(0xc105_ed00_0003);
    let mut wcw_seen = 0;
    for motion in PATTERNS {
        let n = motion.parse::<Motion>().ok().unwrap().dof();
        for trial in 0..6 {
            let robot = random_robot(&mut rng, motion, n + 1 + trial % 3);
            let m = robot.cable_count();
            for _ in 0..10 {
                let pose = random_pose(&mut rng, &robot);
                let hp = eval(
                    &robot,
                    settings(
                        Criterion::Wcw,
                        Method::HyperplaneShifting,
                        WfwMargin::Capacity,
                    ),
                    &pose,
                );
                let lp = eval(
                    &robot,
                    settings(Criterion::Wcw, Method::LinearProgram, WfwMargin::Capacity),
                    &pose,
                );
                let (a, _) = statics(&robot, &pose, &Load::default());
                let reference = lp_max_shift(
                    &a,
                    &vec![0.0; n],
                    &vec![0.0; m],
                    &vec![1.0; m],
                    1.0,
                    0.0,
                    1.0,
                )
                .unwrap();
                assert!(
                    (hp.margin - lp.margin).abs() < 1e-8,
                    "{motion}: {hp:?} {lp:?}"
                );
                assert!(
                    (hp.margin - reference).abs() < 1e-7,
                    "{motion}: {hp:?} vs {reference}"
                );
                assert_eq!(hp.feasible, lp.feasible);
                wcw_seen += usize::from(hp.feasible);
            }
        }
    }
    assert!(wcw_seen > 10, "only {wcw_seen} WCW poses");
}

#[test]
fn wcw_is_inside_the_wfw_of_huge_bounds_and_boxes_shrink_the_wfw() {
    let mut rng = Rng(0x7e1a_7105);
    for motion in PATTERNS {
        let n = motion.parse::<Motion>().ok().unwrap().dof();
        for trial in 0..4 {
            let base = random_robot(&mut rng, motion, n + 1 + trial % 3);
            let cables: Vec<([f64; 3], [f64; 3])> = base
                .cables()
                .iter()
                .map(|c| (c.anchor_m.into(), c.attachment_m.into()))
                .collect();
            let huge = robot_with_mass(motion, &cables, 1.0, 1e9, 10.0, [0.0; 3]);
            for _ in 0..15 {
                let pose = random_pose(&mut rng, &huge);
                let wcw = eval(
                    &huge,
                    settings(
                        Criterion::Wcw,
                        Method::HyperplaneShifting,
                        WfwMargin::Capacity,
                    ),
                    &pose,
                );
                let box_set = WrenchSet {
                    load: Load::default(),
                    half_widths: [500.0; 6],
                };
                let wfw_box = eval(
                    &huge,
                    settings(
                        Criterion::Wfw(box_set),
                        Method::HyperplaneShifting,
                        WfwMargin::Capacity,
                    ),
                    &pose,
                );
                if wcw.feasible {
                    assert!(
                        wfw_box.feasible,
                        "{motion}: WCW but not WFW with huge bounds"
                    );
                }
                // a box around the gravity wrench is harder than gravity alone
                let small = eval(
                    &base,
                    settings(
                        Criterion::Wfw(WrenchSet::default()),
                        Method::HyperplaneShifting,
                        WfwMargin::Capacity,
                    ),
                    &pose,
                );
                let boxed = eval(
                    &base,
                    settings(
                        Criterion::Wfw(WrenchSet {
                            load: Load::default(),
                            half_widths: [5.0; 6],
                        }),
                        Method::HyperplaneShifting,
                        WfwMargin::Capacity,
                    ),
                    &pose,
                );
                assert!(boxed.margin <= small.margin + 1e-9);
                if boxed.feasible {
                    assert!(small.feasible);
                }
            }
        }
    }
}

#[test]
fn null_space_and_direct_facet_enumerations_agree() {
    use cdpr::workspace::hyperplane::HyperplaneShifting;
    let mut rng = Rng(0x000f_ace7_2026);
    for n in 2..=6 {
        for r in 0..=5 {
            let m = n + r;
            let mut fast = HyperplaneShifting::new(n, m);
            let mut slow = HyperplaneShifting::new(n, m);
            slow.set_null_space_enumeration(false);
            for _ in 0..8 {
                let a = nalgebra::DMatrix::from_fn(n, m, |_, _| rng.range(-1.0, 1.0));
                fast.set_structure(&a);
                slow.set_structure(&a);
                let tmin: Vec<f64> = (0..m).map(|_| rng.range(0.0, 10.0)).collect();
                let tmax: Vec<f64> = tmin.iter().map(|t| t + rng.range(50.0, 500.0)).collect();
                let mut w = [0.0; 6];
                let mut half = [0.0; 6];
                for j in 0..n {
                    w[j] = rng.range(-200.0, 200.0);
                    half[j] = rng.range(0.0, 30.0);
                }
                let (x, y) = (
                    fast.wrench_set_margins(&w, &half, &tmin, &tmax),
                    slow.wrench_set_margins(&w, &half, &tmin, &tmax),
                );
                let close = |p: f64, q: f64| (p - q).abs() <= 1e-8 * (1.0 + p.abs());
                assert!(
                    close(x.capacity_n, y.capacity_n),
                    "n={n} m={m}: {x:?} {y:?}"
                );
                assert!(
                    close(x.tension_distance_n, y.tension_distance_n),
                    "n={n} m={m}"
                );
                assert_eq!(x.full_rank, y.full_rank);
                // a single wrench (the allocation-free fast path for m = n + 2)
                let (x, y) = (
                    fast.wrench_set_margins(&w, &[0.0; 6], &tmin, &tmax),
                    slow.wrench_set_margins(&w, &[0.0; 6], &tmin, &tmax),
                );
                assert!(
                    close(x.capacity_n, y.capacity_n),
                    "n={n} m={m}: {x:?} {y:?}"
                );
                assert!(
                    close(x.tension_distance_n, y.tension_distance_n),
                    "n={n} m={m}"
                );
                let (p, q) = (fast.wrench_closure_margin(), slow.wrench_closure_margin());
                assert!(close(p.unwrap(), q.unwrap()), "n={n} m={m}: {p:?} {q:?}");
                // and the same number of facets
                assert_eq!(
                    fast.for_each_facet(|_, _, _| {}),
                    slow.for_each_facet(|_, _, _| {})
                );
            }
        }
    }
}
