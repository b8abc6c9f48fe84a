//! Shards: the points of a workspace grid and the draws of a surrogate data set, evaluated
//! shard by shard (`--shard i/n`, `cdpr.dask`), concatenate to the whole run bit for bit, on
//! random robots and the built-ins, for every workspace method (including the warm-started
//! linear programs, whose shards start inside the evaluator's blocks of 2048 points).

use cdpr::model::builtin;
use cdpr::shard::Shard;
use cdpr::surrogate::{
    cspa_dataset, cspa_dataset_draws, icspa_dataset, icspa_dataset_draws, CspaDatasetSettings,
    IcspaDatasetSettings,
};
use cdpr::tension::{TensionMethod, TensionSettings};
use cdpr::workspace::{
    evaluate_grid, evaluate_grid_points, CableChoice, Criterion, GridAxis, Method, PointResult,
    SaggingCables, WfwMargin, WorkspaceGrid, WorkspaceSettings, WrenchSet,
};
use cdpr::Robot;
use cdpr_testkit::{feasible_poses, random_robot, Rng, RobotShape};

fn bits(r: &[PointResult]) -> Vec<(bool, u64)> {
    r.iter().map(|p| (p.feasible, p.margin.to_bits())).collect()
}

/// Random robots of `shape` with enough wrench-feasible poses for a grid around them.
fn random_robots(seed: u64, shape: RobotShape, m: usize, count: usize) -> Vec<Robot> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    while out.len() < count {
        let robot = random_robot(&mut rng, shape, m);
        if feasible_poses(&robot, &mut Rng::new(8), 20, 5000).len() >= 10 {
            out.push(robot);
        }
    }
    out
}

/// The box around some wrench-feasible positions of `robot`, enlarged by a quarter.
fn feasible_box(robot: &Robot) -> [(f64, f64); 3] {
    let poses = feasible_poses(robot, &mut Rng::new(8), 20, 5000);
    let mut b = [(f64::INFINITY, f64::NEG_INFINITY); 3];
    for p in &poses {
        let a = p.to_array();
        for k in 0..3 {
            b[k] = (b[k].0.min(a[k]), b[k].1.max(a[k]));
        }
    }
    b.map(|(lo, hi)| {
        let pad = 0.25 * (hi - lo) + 1e-3;
        (lo - pad, hi + pad)
    })
}

/// A position grid over [`feasible_box`] at a small tilt.
fn grid(robot: &Robot, n: [usize; 3]) -> WorkspaceGrid {
    let b = feasible_box(robot);
    let axis = |k: usize| GridAxis::new(b[k].0, b[k].1, n[k]);
    WorkspaceGrid::positions(axis(0), axis(1), axis(2), [0.01, -0.02, 0.03])
}

fn check_shards(robot: &Robot, settings: &WorkspaceSettings, grid: &WorkspaceGrid) {
    let whole = evaluate_grid(robot, settings, grid, &|_| {}).expect("valid grid");
    // (a suspended robot has no wrench-closure pose: its WCW margins are what is compared)
    let feasible = whole.iter().filter(|p| p.feasible).count();
    let wcw = settings.criterion == Criterion::Wcw;
    assert!(
        (feasible > 0 || wcw) && feasible < whole.len(),
        "{} {:?}: {feasible} of {} feasible",
        robot.name(),
        settings.method,
        whole.len()
    );
    for n in [3] {
        let mut joined = Vec::new();
        for i in 1..=n {
            let range = Shard::new(i, n).unwrap().range(grid.len());
            joined.extend(evaluate_grid_points(robot, settings, grid, range, &|_| {}).unwrap());
        }
        assert_eq!(
            bits(&joined),
            bits(&whole),
            "{} in {n} shards",
            robot.name()
        );
    }
    // any range, e.g. one that starts and ends inside a block
    let (a, b) = (grid.len() / 3 + 5, grid.len() - 17);
    let part = evaluate_grid_points(robot, settings, grid, a..b, &|_| {}).unwrap();
    assert_eq!(bits(&part), bits(&whole[a..b]));
}

fn wfw(method: Method, margin: WfwMargin, half_widths: [f64; 6]) -> WorkspaceSettings {
    WorkspaceSettings {
        criterion: Criterion::Wfw(WrenchSet {
            half_widths,
            ..WrenchSet::default()
        }),
        method,
        wfw_margin: margin,
        ..WorkspaceSettings::default()
    }
}

#[test]
fn workspace_shards_join_to_the_whole_grid() {
    let mut robots = vec![builtin("tho8").unwrap()];
    robots.extend(random_robots(20, RobotShape::Suspended, 8, 2));
    robots.extend(random_robots(21, RobotShape::FullyConstrained, 7, 1));
    let lp = wfw(Method::LinearProgram, WfwMargin::TensionDistance, [0.0; 6]);
    let lp_box = wfw(
        Method::LinearProgram,
        WfwMargin::TensionDistance,
        [10.0, 10.0, 10.0, 0.0, 0.0, 1.0],
    );
    let hyperplane = wfw(
        Method::HyperplaneShifting,
        WfwMargin::Capacity,
        [5.0, 5.0, 5.0, 1.0, 1.0, 1.0],
    );
    let wcw_lp = WorkspaceSettings {
        criterion: Criterion::Wcw,
        method: Method::LinearProgram,
        ..WorkspaceSettings::default()
    };
    for robot in &robots {
        // more than one block of 2048 points: the shards start inside blocks
        let big = grid(robot, [19, 17, 9]);
        check_shards(robot, &lp, &big);
        check_shards(robot, &wcw_lp, &big);
        let small = grid(robot, [9, 9, 5]);
        check_shards(robot, &hyperplane, &small);
        check_shards(robot, &lp_box, &small);
    }
}

#[test]
fn sagging_workspace_shards_join_to_the_whole_grid() {
    let robot = builtin("tho8").unwrap();
    let settings = WorkspaceSettings {
        cable: CableChoice::Sagging(SaggingCables {
            tension: TensionSettings {
                method: TensionMethod::Dsa,
                ..TensionSettings::default()
            },
            ..SaggingCables::default()
        }),
        ..wfw(Method::HyperplaneShifting, WfwMargin::Capacity, [0.0; 6])
    };
    check_shards(&robot, &settings, &grid(&robot, [7, 6, 3]));
}

#[test]
fn points_outside_the_grid_are_an_error() {
    let robot = builtin("tho8").unwrap();
    let g = grid(&robot, [2, 2, 2]);
    let s = WorkspaceSettings::default();
    assert!(evaluate_grid_points(&robot, &s, &g, 3..9, &|_| {}).is_err());
    assert!(evaluate_grid_points(&robot, &s, &g, 8..8, &|_| {})
        .unwrap()
        .is_empty());
}

#[test]
fn dataset_shards_join_to_the_whole_data_set() {
    let icspa = IcspaDatasetSettings {
        samples: 1500,
        seed: 9,
        ..IcspaDatasetSettings::default()
    };
    let whole = icspa_dataset(&icspa, |_| {});
    let mut robots = vec![builtin("tho8").unwrap()];
    robots.extend(random_robots(4, RobotShape::Suspended, 8, 1));
    for n in [2, 5] {
        let mut joined = Vec::new();
        let mut dropped = 0;
        for i in 1..=n {
            let r = Shard::new(i, n).unwrap().range(icspa.samples);
            let part = icspa_dataset_draws(&icspa, r, |_| {});
            joined.extend(part.samples);
            dropped += part.dropped;
        }
        assert_eq!(joined, whole.samples);
        assert_eq!(dropped, whole.dropped);
    }
    for robot in &robots {
        let b = feasible_box(robot);
        let mut cspa = CspaDatasetSettings {
            samples: 700,
            seed: 3,
            ..CspaDatasetSettings::default()
        };
        cspa.pose_box.0[..3].copy_from_slice(&b);
        let whole = cspa_dataset(robot, &cspa, |_| {});
        assert!(!whole.samples.is_empty(), "{}", robot.name());
        for n in [3, 4] {
            let mut joined = Vec::new();
            for i in 1..=n {
                let r = Shard::new(i, n).unwrap().range(cspa.samples);
                joined.extend(cspa_dataset_draws(robot, &cspa, r, |_| {}).samples);
            }
            assert_eq!(joined, whole.samples, "{}", robot.name());
        }
    }
    // ranges are clamped to the draws
    assert_eq!(
        icspa_dataset_draws(&icspa, 1400..9999, |_| {}).samples,
        whole_tail(&icspa, 1400)
    );
}

fn whole_tail(s: &IcspaDatasetSettings, from: usize) -> Vec<cdpr::surrogate::IcspaSample> {
    let kept = icspa_dataset_draws(s, 0..from, |_| {}).samples.len();
    icspa_dataset(s, |_| {}).samples[kept..].to_vec()
}
