//! Quasi-static accuracy simulation: the coupled elastic-catenary commands reproduce the
//! plant's pose; uncompensated (chord) commands leave a larger error than the elastic TRDA.

use cdpr::model::builtin;
use cdpr::simulation::{simulate, Compensation, NodeStatus, SimulationMode, SimulationSettings};
use cdpr::statics::Load;
use cdpr::trajectory::{Path, Sampling, TimedPath, TrajectorySettings};
use cdpr::Robot;
use nalgebra::Vector3;

fn circle(
    center: [f64; 3],
    radius: f64,
    nodes: usize,
) -> (TimedPath, cdpr::trajectory::Trajectory) {
    let path = Path::Circle {
        center_m: Vector3::from(center),
        radius_m: radius,
        tilt_x_deg: 0.0,
        orientation_rad: Vector3::zeros(),
    };
    let timed = TimedPath::new(&path, &TrajectorySettings::default()).unwrap();
    let traj = timed.sample(Sampling::Nodes(nodes)).unwrap();
    (timed, traj)
}

fn quasi_static(
    robot: &Robot,
    compensation: Compensation,
    payload_kg: f64,
    nodes: usize,
) -> cdpr::simulation::SimulationReport {
    let (center, radius) = match robot.name() {
        "tho8" => ([0.0, 0.0, 1.0], 0.8),
        _ => ([0.0, 0.0, 2.0], 2.5),
    };
    let (timed, traj) = circle(center, radius, nodes);
    let settings = SimulationSettings {
        compensation,
        mode: SimulationMode::QuasiStatic,
        load: Load {
            payload_kg,
            wrench: [0.0; 6],
        },
        ..Default::default()
    };
    simulate(robot, &timed, &traj, &settings).unwrap()
}

#[test]
fn one_row_per_node_and_coupled_matches_the_plant() {
    let robot = builtin("tho8").unwrap();
    let r = quasi_static(&robot, Compensation::Coupled, 20.0, 12);
    assert_eq!(r.nodes.len(), 12);
    assert_eq!(
        r.summary.failed_nodes,
        0,
        "{:?}",
        r.nodes.iter().find(|n| n.status != NodeStatus::Ok)
    );
    for (k, n) in r.nodes.iter().enumerate() {
        assert_eq!(n.node, k);
        assert!(
            n.position_error_m <= 1e-6,
            "node {k}: {} m",
            n.position_error_m
        );
        assert!(
            n.orientation_error_rad <= 1e-6,
            "node {k}: {} rad",
            n.orientation_error_rad
        );
        for (a, b) in n.tension_n.iter().zip(&n.planned_tension_n) {
            assert!((a - b).abs() <= 1e-4 * b, "plant {a} N vs planned {b} N");
        }
    }
    assert!(r.summary.max_position_error_m <= 1e-6);
}

#[test]
fn compensation_reduces_the_error_on_large16() {
    let robot = builtin("large16").unwrap();
    let none = quasi_static(&robot, Compensation::None, 0.0, 6);
    let elastic = quasi_static(&robot, Compensation::ElasticTrda, 0.0, 6);
    let trda = quasi_static(&robot, Compensation::Trda, 0.0, 6);
    for r in [&none, &elastic, &trda] {
        assert_eq!(r.summary.failed_nodes, 0);
    }
    // Every node, not only the summary.
    for (a, b) in none.nodes.iter().zip(&elastic.nodes) {
        assert!(
            a.position_error_m > 2.0 * b.position_error_m,
            "{} vs {}",
            a.position_error_m,
            b.position_error_m
        );
        // Chord-long cables that sag span less than their chord: the platform rises.
        assert!(
            a.actual[2] > a.desired[2],
            "{:?} vs {:?}",
            a.actual,
            a.desired
        );
    }
    assert!(none.summary.max_position_error_m > trda.summary.max_position_error_m);
    eprintln!(
        "large16 quasi-static max error: none {:.3} mm, trda {:.3} mm, elastic-trda {:.3} mm",
        none.summary.max_position_error_m * 1e3,
        trda.summary.max_position_error_m * 1e3,
        elastic.summary.max_position_error_m * 1e3
    );
}
