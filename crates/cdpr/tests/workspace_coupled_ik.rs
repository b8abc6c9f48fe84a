//! Issue #19 item 1: the coupled sag IK never reports a pose the sagging workspace finds
//! feasible as infeasible. The workspace evaluator runs the same coupled pipeline with no
//! retries of its own, so every feasible grid point must be `ok` in a fresh
//! `cdpr ik --coupling coupled` pipeline with the same settings (and every infeasible one
//! not `ok`) — on the built-in robots' workspace grids and on random robots.

use cdpr::cable::CableModel;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::Coupling;
use cdpr::tension::{TensionMethod, TensionSettings};
use cdpr::workspace::{
    evaluate_grid, CableChoice, GridAxis, SaggingCables, WorkspaceGrid, WorkspaceSettings,
};
use cdpr::Robot;
use cdpr_testkit::{random_robot, Rng, RobotShape};

/// A grid over the inner 80 % of the anchor box at the default orientation (an axis the
/// anchors do not span: fixed, except below anchors all at one height, where the grid runs
/// from 10 % to 75 % of the box's width below them).
fn anchor_grid(robot: &Robot, n: usize) -> WorkspaceGrid {
    let (lo, hi) = robot.anchor_box();
    let width = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let axis = |k: usize| {
        let span = hi[k] - lo[k];
        if span > 1e-9 {
            GridAxis::new(lo[k] + 0.1 * span, hi[k] - 0.1 * span, n)
        } else if k == 2 {
            GridAxis::new(hi[2] - 0.75 * width, hi[2] - 0.1 * width, n)
        } else {
            GridAxis::fixed(lo[k])
        }
    };
    WorkspaceGrid::positions(axis(0), axis(1), axis(2), [0.0; 3])
}

/// Checks every grid point of `robot` for both methods and both heavy models; returns the
/// number of feasible points seen.
fn check(name: &str, robot: &Robot, grid: &WorkspaceGrid) -> usize {
    let mut feasible = 0;
    for method in [TensionMethod::Qpa, TensionMethod::Dsa] {
        for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
            let tension = TensionSettings {
                method,
                ..TensionSettings::default()
            };
            let settings = WorkspaceSettings {
                cable: CableChoice::Sagging(SaggingCables {
                    model,
                    tension: tension.clone(),
                    ..SaggingCables::default()
                }),
                ..WorkspaceSettings::default()
            };
            let Ok(results) = evaluate_grid(robot, &settings, grid, &|_| {}) else {
                panic!("{name}: the workspace grid is refused");
            };
            let mut ik = Pipeline::new(
                robot,
                PipelineSettings {
                    tension,
                    cable: model,
                    coupling: Coupling::Coupled,
                    ..PipelineSettings::default()
                },
            );
            for (i, r) in results.iter().enumerate() {
                let pose = grid.point(i);
                let report = ik.solve(robot, &pose);
                if r.feasible {
                    feasible += 1;
                    assert_eq!(
                        report.status,
                        IkStatus::Ok,
                        "{name} {method:?} {model:?} at {pose:?}: feasible in the workspace, \
                         ik says {:?}",
                        report.message
                    );
                } else {
                    assert_ne!(
                        report.status,
                        IkStatus::Ok,
                        "{name} {method:?} {model:?} {pose:?}"
                    );
                }
            }
        }
    }
    feasible
}

#[test]
fn builtin_workspace_grids_are_ok_in_the_coupled_ik() {
    for name in cdpr::model::builtin_names() {
        let robot = cdpr::model::builtin(name).unwrap();
        let grid = anchor_grid(&robot, 6);
        let feasible = check(name, &robot, &grid);
        assert!(feasible > 0, "{name}: the grid has feasible points");
    }
}

#[test]
fn random_robot_workspace_grids_are_ok_in_the_coupled_ik() {
    let mut rng = Rng::new(19);
    let mut total = 0;
    for k in 0..4 {
        let shape = if k % 2 == 0 {
            RobotShape::Suspended
        } else {
            RobotShape::FullyConstrained
        };
        let robot = random_robot(&mut rng, shape, 8);
        total += check(
            &format!("random robot {k}"),
            &robot,
            &anchor_grid(&robot, 5),
        );
    }
    assert!(total > 0, "some random grid point is feasible");
}
