//! WFW with sagging cables (coupled sag model): the straight limit as the cable weight
//! vanishes, the difference on large16 near the boundary, box vertices, settings checks and
//! determinism.

use cdpr::cable::CableModel;
use cdpr::tension::{TensionMethod, TensionSettings};
use cdpr::workspace::{
    evaluate_grid, CableChoice, Criterion, GridAxis, PointResult, SaggingCables, WfwMargin,
    WorkspaceError, WorkspaceEvaluator, WorkspaceGrid, WorkspaceSettings, WrenchSet,
};
use cdpr::{Pose, Robot};

const THO8: &str = include_str!("../src/model/builtin/tho8.toml");

/// tho8 with (practically) weightless cables.
fn weightless_tho8() -> Robot {
    let text = THO8.replacen("[cable]\n", "[cable]\nlinear_density_kg_per_m = 1e-9\n", 1);
    assert_ne!(text, THO8, "the [cable] table was found");
    Robot::from_toml(&text, "tho8-weightless.toml").unwrap()
}

fn sagging(model: CableModel, method: TensionMethod) -> WorkspaceSettings {
    WorkspaceSettings {
        cable: CableChoice::Sagging(SaggingCables {
            model,
            tension: TensionSettings {
                method,
                ..TensionSettings::default()
            },
            ..SaggingCables::default()
        }),
        ..WorkspaceSettings::default()
    }
}

fn straight_exact() -> WorkspaceSettings {
    WorkspaceSettings {
        wfw_margin: WfwMargin::TensionDistance,
        ..WorkspaceSettings::default()
    }
}

fn run(robot: &Robot, settings: &WorkspaceSettings, grid: &WorkspaceGrid) -> Vec<PointResult> {
    evaluate_grid(robot, settings, grid, &|_| {}).unwrap()
}

fn tho8_grid() -> WorkspaceGrid {
    WorkspaceGrid::positions(
        GridAxis::new(-2.4, 2.4, 7),
        GridAxis::new(-2.4, 2.4, 7),
        GridAxis::new(1.0, 2.5, 2),
        [0.0; 3],
    )
}

#[test]
fn vanishing_cable_weight_gives_the_straight_workspace() {
    let robot = weightless_tho8();
    let grid = tho8_grid();
    let exact = run(&robot, &straight_exact(), &grid);
    let feasible = exact.iter().filter(|r| r.feasible).count();
    assert!(
        feasible > 10 && feasible < exact.len() - 10,
        "the grid crosses the boundary: {feasible} of {}",
        exact.len()
    );
    for method in [TensionMethod::Qpa, TensionMethod::Dsa] {
        let straight = run(&robot, &sagging(CableModel::Straight, method), &grid);
        for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
            let sag = run(&robot, &sagging(model, method), &grid);
            for (i, ((e, s), t)) in exact.iter().zip(&sag).zip(&straight).enumerate() {
                let p = grid.point(i);
                // points on the boundary itself may go either way
                if e.margin.abs() > 1e-6 {
                    assert_eq!(e.feasible, s.feasible, "{model:?} {method:?} at {p:?}");
                }
                assert_eq!(t.feasible, s.feasible, "{model:?} {method:?} at {p:?}");
                if s.feasible {
                    assert!(
                        (s.margin - t.margin).abs() < 1e-4,
                        "{model:?} {method:?} at {p:?}: slack {} vs straight {}",
                        s.margin,
                        t.margin
                    );
                    assert!(s.margin >= -1e-9 && s.margin <= e.margin + 1e-6);
                } else {
                    assert_eq!(s.margin, f64::NEG_INFINITY);
                }
            }
        }
    }
}

/// Index of the first infeasible point of a line that is feasible, then infeasible.
fn boundary(r: &[PointResult]) -> usize {
    let b = r.iter().position(|p| !p.feasible).unwrap_or(r.len());
    assert!(b > 0, "the line starts inside the workspace");
    assert!(
        r[b..].iter().all(|p| !p.feasible),
        "one crossing along the line"
    );
    b
}

#[test]
fn sagging_moves_the_large16_boundary_by_centimetres() {
    let robot = cdpr::model::builtin("large16").unwrap();
    // Lines towards the wall at y = 0 (5 mm steps) across the WFW boundary, at two heights.
    let step = 0.005;
    for (z, x0) in [(0.5, 5.5), (4.0, 6.4)] {
        let grid = WorkspaceGrid::positions(
            GridAxis::new(x0, x0 + 100.0 * step, 101),
            GridAxis::fixed(0.0),
            GridAxis::fixed(z),
            [0.0; 3],
        );
        let exact = run(&robot, &straight_exact(), &grid);
        let sag = run(
            &robot,
            &sagging(CableModel::ElasticCatenary, TensionMethod::Qpa),
            &grid,
        );
        let (bs, bg) = (boundary(&exact), boundary(&sag));
        let shift = (bg as f64 - bs as f64) * step;
        // Measured: the sagging WFW reaches 1–5 cm further towards the wall (x ≈ 5.96 m at
        // z = 0.5 m, ≈ 6.78 m at z = 4 m): a cable going slack at τ_min limits the straight
        // workspace, and the catenary's pull direction at 50 N lets it hold slightly further.
        // (The Anderson-accelerated fixed point of earlier versions stalled beyond 6.74 m at
        // z = 4 m; the plain iteration converges there too, e.g. at 6.77 m in 14 steps.)
        assert!(
            shift > 0.0 && shift <= 0.05,
            "z = {z}: straight boundary x = {}, sagging x = {}",
            grid.point(bs)[0],
            grid.point(bg)[0]
        );
        // both agree away from the boundary band; the sagging margin is the QPA slack (≥ 0)
        assert!(sag[0].feasible && sag[0].margin >= 0.0);
    }
}

#[test]
fn wrench_box_vertices_are_checked_with_sagging_cables() {
    let robot = cdpr::model::builtin("tho8").unwrap();
    let pose = Pose::from_slice(&[0.0, 0.0, 1.5, 0.0, 0.0, 0.0]).unwrap();
    let boxed = |h: f64| WorkspaceSettings {
        criterion: Criterion::Wfw(WrenchSet {
            half_widths: [h, h, h, 0.0, 0.0, 0.0],
            ..WrenchSet::default()
        }),
        ..sagging(CableModel::ElasticCatenary, TensionMethod::Qpa)
    };
    let mut single = WorkspaceEvaluator::new(&robot, boxed(0.0)).unwrap();
    let mut small = WorkspaceEvaluator::new(&robot, boxed(20.0)).unwrap();
    let mut huge = WorkspaceEvaluator::new(&robot, boxed(5000.0)).unwrap();
    let (a, b, c) = (
        single.evaluate(&robot, &pose),
        small.evaluate(&robot, &pose),
        huge.evaluate(&robot, &pose),
    );
    assert!(a.feasible && b.feasible, "{a:?} {b:?}");
    assert!(b.margin <= a.margin, "a box is harder than its centre");
    assert!(!c.feasible, "5 kN beyond the 1 kN tension limits");
    assert_eq!(c.margin, f64::NEG_INFINITY);
}

#[test]
fn sagging_cables_reject_wcw() {
    let robot = cdpr::model::builtin("tho8").unwrap();
    let settings = WorkspaceSettings {
        criterion: Criterion::Wcw,
        ..sagging(CableModel::Catenary, TensionMethod::Qpa)
    };
    let err = WorkspaceEvaluator::new(&robot, settings).err().unwrap();
    assert!(matches!(err, WorkspaceError::InvalidSettings(_)), "{err}");
    assert!(err.to_string().contains("wrench-feasible"), "{err}");
}

#[test]
fn grid_results_do_not_depend_on_the_evaluation_order() {
    let robot = cdpr::model::builtin("large16").unwrap();
    let grid = WorkspaceGrid::positions(
        GridAxis::new(-7.0, 7.0, 5),
        GridAxis::new(-7.0, 7.0, 5),
        GridAxis::fixed(6.5),
        [0.0; 3],
    );
    let settings = sagging(CableModel::ElasticCatenary, TensionMethod::Dsa);
    let parallel = run(&robot, &settings, &grid);
    let mut e = WorkspaceEvaluator::new(&robot, settings).unwrap();
    for i in (0..grid.len()).rev() {
        let pose = Pose::from_slice(&grid.point(i)).unwrap();
        let r = e.evaluate(&robot, &pose);
        assert_eq!(r.feasible, parallel[i].feasible, "{:?}", grid.point(i));
        assert!(
            r.margin == parallel[i].margin || (r.margin - parallel[i].margin).abs() < 1e-9,
            "{:?}: {} vs {}",
            grid.point(i),
            r.margin,
            parallel[i].margin
        );
    }
    assert!(parallel.iter().any(|r| r.feasible));
}
