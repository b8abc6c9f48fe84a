//! Trajectory → inverse dynamics → winch references on the thesis's circle (SPEC §5
//! `fig4-21`: tho8, circle Ø 2 m at (0, 0, 1), 126 nodes), then the joint controllers
//! tracking the same circle sampled at 1 kHz.
//!
//! `cargo run -p cdpr --release --example 06_trajectory_dynamics`

use cdpr::cable::CableModel;
use cdpr::control::WinchState;
use cdpr::model::builtin;
use cdpr::pipeline::PipelineSettings;
use cdpr::tension::{TensionMethod, TensionSettings};
use cdpr::trajectory::{
    plan, InverseDynamics, InverseDynamicsSettings, Path, Sampling, TrajectorySettings,
};
use nalgebra::Vector3;

fn main() {
    let robot = builtin("tho8").expect("built-in robot");
    let circle = Path::Circle {
        center_m: Vector3::new(0.0, 0.0, 1.0),
        radius_m: 1.0,
        tilt_x_deg: 0.0,
        orientation_rad: Vector3::zeros(),
    };
    let nodes = plan(
        &circle,
        &TrajectorySettings {
            sampling: Sampling::Nodes(126),
            ..TrajectorySettings::default()
        },
    )
    .expect("valid circle");
    println!(
        "circle: {} nodes, length {:.4} m, duration {:.3} s",
        nodes.samples.len(),
        nodes.length_m,
        nodes.duration_s
    );
    for method in [TensionMethod::Dsa, TensionMethod::Qpa] {
        let settings = InverseDynamicsSettings {
            pipeline: PipelineSettings {
                tension: TensionSettings {
                    method,
                    ..TensionSettings::default()
                },
                cable: CableModel::ElasticCatenary,
                ..PipelineSettings::default()
            },
            ..InverseDynamicsSettings::default()
        };
        let mut id = InverseDynamics::new(&robot, settings).expect("valid settings");
        let report = id.solve(&robot, &nodes);
        let max_sag = report
            .nodes
            .iter()
            .flat_map(|n| n.length_m.iter().zip(&n.chord_m).map(|(l, c)| l - c))
            .fold(f64::MIN, f64::max);
        println!(
            "{}: failed nodes {}, continuity max |Δτ| = {:.2} N, max L0 − L_s = {:.3} mm",
            report.tension_method,
            report.failed_nodes,
            report.max_tension_step_n,
            1e3 * max_sag
        );
    }

    let period = 1e-3;
    let fine = plan(
        &circle,
        &TrajectorySettings {
            sampling: Sampling::Period(period),
            ..TrajectorySettings::default()
        },
    )
    .expect("valid circle");
    let mut id =
        InverseDynamics::new(&robot, InverseDynamicsSettings::default()).expect("valid settings");
    let report = id.solve(&robot, &fine);
    let winch = robot.winch();
    let mut states = vec![WinchState::at_rest(0.0); robot.cable_count()];
    let (mut worst, mut peak_torque) = (0.0f64, 0.0f64);
    for node in &report.nodes {
        for (i, s) in states.iter_mut().enumerate() {
            let tau = node.tensions_n[i];
            let out = s.step(winch, &node.winch_reference(i), tau, tau, period);
            worst = worst.max(winch.paid_out_m(out.error_rad.abs()));
            peak_torque = peak_torque.max(out.torque_n_m.abs());
        }
    }
    println!(
        "winch loop at 1 kHz: worst cable-length error {:.2} µm, peak motor torque {:.2} N·m",
        1e6 * worst,
        peak_torque
    );
}
