//! Properties of the IK over guide pulleys on random robots (issue 16): robots of
//! `cdpr_testkit` (anchors around a box, random attachments and bounds) with a random pulley
//! at every anchor (radius 2–15 cm, vertical or tilted swivel axes, mixed per cable), random
//! wrench-feasible poses, every cable model, decoupled and coupled. In every `ok` row:
//!
//! - equilibrium to the documented residual: round-off for massless cables (straight,
//!   elastic) and the coupled sag IK (`CoupledSettings::tolerance_n`); the decoupled sag IK
//!   leaves a residual by design (the catenaries' end forces are not along the straight
//!   `u_i`), which must be finite;
//! - the tension bounds at both ends: platform end ≥ `tension_min_n`, the larger end
//!   (platform or anchor end; over a pulley the span's at the tangent point) ≤
//!   `tension_max_n`;
//! - `wrap_m ≥ 0`, and the lengths consistent: `arc = chord + wrap + sag_correction`,
//!   `elongation = arc − length` (the true unstrained length, command plus offset) and
//!   `≥ 0`, straight `length = chord + wrap`, elastic `length = (chord + wrap)/(1 + τ/EA)`;
//! - the forward kinematics of the IK lengths returns the pose wherever the IK is in
//!   equilibrium (straight FK for straight cables, the sagging FK for elastic and the coupled
//!   sagging models) and, for the sagging models, that equilibrium is stable (IK poses that
//!   are unstable equilibria of their own lengths are counted apart: the platform would not
//!   rest there), counted as exact / not converged / wrong (converged elsewhere). The
//!   straight round trip is always exact. The sagging FK from a guess 1 cm off (seed 16,
//!   58 poses; 19 elastic and 19 elastic-catenary IK poses unstable), with the search over
//!   pulleys (`sag/forward/over_pulleys.rs`: stability checked, descent where Newton ends
//!   unstable or nowhere): elastic 38 / 0 / 1, coupled catenary 22 / 36 / 0, coupled
//!   elastic catenary 38 / 1 / 0. Before it (the eliminating method alone, which returned
//!   unstable equilibria as `converged`): 28 / 3 / 8, 22 / 35 / 1, 32 / 0 / 7 on the same
//!   stable poses. The inextensible catenary's FK over pulleys is the weak case (from a
//!   start where some cable cannot reach, the eliminating method cannot evaluate). The test
//!   guards these counts against regressions.
//!
//! A seeded loop, about a second in release.

use cdpr::cable::CableModel;
use cdpr::kinematics::{forward_kinematics, FkSettings, FkStatus};
use cdpr::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{is_stable_equilibrium, sagging_fk, CoupledSettings, Coupling, SagFkSettings};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::{Pose, Robot};
use cdpr_testkit::{
    feasible_poses, random_robot_spec, with_random_pulleys, PulleyAxes, Rng, RobotShape,
};

const MODELS: [CableModel; 4] = [
    CableModel::Straight,
    CableModel::Elastic,
    CableModel::Catenary,
    CableModel::ElasticCatenary,
];

/// Random pulley robots (suspended and fully constrained; vertical, tilted and mixed axes)
/// with up to `poses` feasible poses each.
fn cases(seed: u64, robots: usize, poses: usize) -> Vec<(Robot, Vec<Pose>)> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    let mut k = 0;
    while out.len() < robots && k < 20 * robots {
        k += 1;
        let shape = if k % 2 == 0 {
            RobotShape::Suspended
        } else {
            RobotShape::FullyConstrained
        };
        let axes = [PulleyAxes::Vertical, PulleyAxes::Tilted, PulleyAxes::Mixed][k % 3];
        let m = [6, 7, 8][k % 3];
        let spec = random_robot_spec(&mut rng, shape, m);
        let spec = with_random_pulleys(&spec, &mut rng, axes);
        let robot = Robot::from_spec(spec, "random.toml").expect("valid pulley robot");
        let ps = feasible_poses(&robot, &mut rng, poses, 300);
        if !ps.is_empty() {
            out.push((robot, ps));
        }
    }
    out
}

fn settings(cable: CableModel, coupling: Coupling) -> PipelineSettings {
    PipelineSettings {
        tension: TensionSettings {
            method: TensionMethod::Qpa,
            reference: TensionReference::Mid,
        },
        cable,
        coupling,
        ..PipelineSettings::default()
    }
}

/// The checks of the module docs on an `ok` row, but the FK.
fn check_row(robot: &Robot, cable: CableModel, coupling: Coupling, r: &IkReport) {
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    let at = || format!("{cable} {coupling} {:?}", r.pose);
    let weight = robot.platform().mass_kg * robot.gravity_m_s2().norm();
    let residual = r.equilibrium_residual;
    if !cable.is_heavy() {
        assert!(residual <= 1e-7 * (1.0 + weight), "{}: {residual:e}", at());
    } else if coupling == Coupling::Coupled {
        let tol = CoupledSettings::default().tolerance_n;
        assert!(residual <= tol, "{}: {residual:e}", at());
    } else {
        assert!(residual.is_finite(), "{}", at());
    }
    for (k, c) in r.cables.iter().enumerate() {
        let tol = 1e-9 * (1.0 + hi[k]);
        let top = if c.tension_anchor_n.is_nan() {
            c.tension_n
        } else {
            c.tension_n.max(c.tension_anchor_n)
        };
        assert!(c.tension_n >= lo[k] - tol, "{} cable {k}", at());
        assert!(top <= hi[k] + tol, "{} cable {k}: {top} > {}", at(), hi[k]);
        let wrap = c.wrap_m.expect("a robot with pulleys reports wraps");
        assert!(wrap >= 0.0, "{} cable {k}: wrap {wrap}", at());
        let scale = 1e-9 * (1.0 + c.arc_length_m);
        let gap = c.chord_m + wrap + c.sag_correction_m - c.arc_length_m;
        assert!(gap.abs() <= scale, "{} cable {k}: arc gap {gap:e}", at());
        let length = c.length_m + robot.cables()[k].length_offset_m;
        let el = c.arc_length_m - length - c.elongation_m;
        assert!(
            el.abs() <= scale,
            "{} cable {k}: elongation gap {el:e}",
            at()
        );
        assert!(c.elongation_m >= -scale, "{} cable {k}", at());
        let straight = c.chord_m + wrap;
        let expected = match cable {
            CableModel::Straight => Some(straight),
            CableModel::Elastic => Some(
                robot.cables()[k]
                    .props
                    .axial_stiffness_n()
                    .map_or(straight, |ea| straight / (1.0 + c.tension_n / ea)),
            ),
            _ => None,
        };
        if let Some(e) = expected {
            let d = length - e;
            assert!(
                d.abs() <= scale,
                "{} cable {k}: length {length} vs {e}",
                at()
            );
        } else {
            assert!(c.sag_correction_m >= -scale, "{} cable {k}", at());
        }
    }
}

/// Exact, not converged, wrong (converged elsewhere).
#[derive(Debug, Default)]
struct FkCounts {
    exact: usize,
    not_converged: usize,
    wrong: usize,
    /// Sagging models: IK poses that are unstable equilibria of their own lengths (not
    /// counted above: the platform would not rest there).
    unstable: usize,
    worst_exact_m: f64,
}

/// The FK of the row's lengths from a guess near the pose (module docs).
fn round_trip(robot: &Robot, cable: CableModel, pose: &Pose, r: &IkReport, n: &mut FkCounts) {
    let lengths: Vec<f64> = r.cables.iter().map(|c| c.length_m).collect();
    let mut g = pose.to_array();
    g[0] += 0.01;
    g[2] -= 0.005;
    g[5] += 0.005;
    let guess = Pose::from_slice(&g).unwrap();
    let load = Load::default();
    let stable = || is_stable_equilibrium(robot, cable, &lengths, &load, pose) == Some(true);
    if cable != CableModel::Straight && !stable() {
        n.unstable += 1;
        return;
    }
    let (status, found) = if cable == CableModel::Straight {
        let fk = forward_kinematics(robot, &lengths, Some(&guess), &FkSettings::default())
            .expect("a valid guess");
        (fk.status, fk.pose)
    } else {
        let s = SagFkSettings::default();
        let fk =
            sagging_fk(robot, cable, &lengths, &load, Some(&guess), &s).expect("a valid guess");
        (fk.status, fk.pose)
    };
    let err = (found.position_m - pose.position_m).norm()
        + (found.rotation().matrix() - pose.rotation().matrix()).norm();
    match status {
        FkStatus::Converged if err < 1e-6 => {
            n.exact += 1;
            n.worst_exact_m = n.worst_exact_m.max(err);
        }
        FkStatus::Converged => n.wrong += 1,
        _ => n.not_converged += 1,
    }
}

#[test]
fn ik_over_random_pulleys_balances_bounds_and_inverts() {
    let cases = cases(16, 16, 4);
    assert!(cases.len() >= 12, "only {} robots with poses", cases.len());
    let mut ok = [0usize; 8];
    let mut rows = 0;
    // Per model: straight, elastic (decoupled: the coupled rows are the same), coupled
    // catenary, coupled elastic catenary.
    let mut fk: [FkCounts; 4] = Default::default();
    for (robot, poses) in &cases {
        for (j, cable) in MODELS.into_iter().enumerate() {
            for (l, coupling) in [Coupling::Decoupled, Coupling::Coupled]
                .into_iter()
                .enumerate()
            {
                let mut p = Pipeline::new(robot, settings(cable, coupling));
                for pose in poses {
                    let r = p.solve(robot, &pose.to_array());
                    rows += 1;
                    if r.status != IkStatus::Ok {
                        assert_eq!(r.status, IkStatus::Infeasible, "{:?}", r.message);
                        continue;
                    }
                    ok[2 * j + l] += 1;
                    check_row(robot, cable, coupling, &r);
                    // In equilibrium: the FK of its lengths is the pose.
                    let in_equilibrium = match cable {
                        CableModel::Straight | CableModel::Elastic => l == 0,
                        _ => coupling == Coupling::Coupled,
                    };
                    if in_equilibrium {
                        round_trip(robot, cable, pose, &r, &mut fk[j]);
                    }
                }
            }
        }
    }
    println!("{rows} rows, ok per model × coupling {ok:?}");
    for (cable, n) in MODELS.iter().zip(&fk) {
        println!("fk {cable}: {n:?}");
    }
    // Feasible poses with a margin: almost every row is ok.
    assert!(ok.iter().all(|&n| 4 * n >= 3 * ok[0]), "{ok:?}");
    let [straight, elastic, catenary, elastic_catenary] = &fk;
    assert!(fk.iter().all(|n| n.worst_exact_m < 1e-6), "{fk:?}");
    // Straight over pulleys: every round trip exact.
    assert!(
        straight.exact > 40 && straight.not_converged + straight.wrong == 0,
        "{straight:?}"
    );
    // Regression guards (the counts of this seed; see the module docs): the sagging FK
    // from a guess 1 cm off may stop or, rarely, settle on another stable equilibrium.
    let guard = |n: &FkCounts, exact: usize, wrong: usize| n.exact >= exact && n.wrong <= wrong;
    assert!(guard(elastic, 36, 1), "{elastic:?}");
    assert!(guard(catenary, 20, 0), "{catenary:?}");
    assert!(guard(elastic_catenary, 36, 0), "{elastic_catenary:?}");
}
