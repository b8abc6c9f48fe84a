//! The quasi-static plant: static equilibrium of the elastic-catenary robot at every node.

use nalgebra::Vector6;

use super::{
    command_status, empty_report, pose_error, Command, NodeStatus, SimulationNode,
    SimulationReport, SimulationSettings,
};
use crate::cable::CableModel;
use crate::kinematics::FkStatus;
use crate::pipeline::Pipeline;
use crate::sag::sagging_fk;
use crate::trajectory::Trajectory;
use crate::{Pose, Robot};

pub(super) fn run(
    robot: &Robot,
    nodes: &Trajectory,
    settings: &SimulationSettings,
) -> SimulationReport {
    let mut pipeline = Pipeline::new(
        robot,
        settings.compensation.pipeline_settings(
            settings.tension.clone(),
            settings.load,
            settings.surrogate.clone(),
        ),
    );
    let mut report = pipeline.empty_report();
    let m = robot.cable_count();
    let mut out = Vec::with_capacity(nodes.samples.len());
    // Warm start: the desired pose shifted by the previous node's error (the equilibrium
    // moves with the desired pose; its offset from it changes slowly along a path).
    let mut offset: Option<[f64; 6]> = None;
    let mut max_residual: f64 = 0.0;
    for (k, s) in nodes.samples.iter().enumerate() {
        let desired = s.pose;
        pipeline.solve_with_momentum(robot, &desired, &Vector6::zeros(), &mut report);
        let cmd = Command::from_report(&report, m);
        let (mut status, mut message) = command_status(&cmd);
        let mut node = SimulationNode {
            node: k,
            time_s: s.time_s,
            status,
            message: None,
            desired: desired.to_array(),
            actual: [f64::NAN; 6],
            position_error_m: f64::NAN,
            orientation_error_rad: f64::NAN,
            commanded_length_m: cmd.length_m.clone(),
            actual_length_m: cmd.length_m.clone(),
            planned_tension_n: cmd.tension_n.clone(),
            tension_n: vec![f64::NAN; m],
        };
        let usable = cmd.length_m.iter().all(|l| l.is_finite() && *l > 0.0);
        if usable {
            let start = match offset {
                Some(o) => {
                    let d = desired.to_array();
                    Pose::from_slice(&std::array::from_fn::<f64, 6, _>(|k| d[k] + o[k]))
                        .unwrap_or(desired)
                }
                None => desired,
            };
            match sagging_fk(
                robot,
                CableModel::ElasticCatenary,
                &cmd.length_m,
                &settings.load,
                Some(&start),
                &settings.fk,
            ) {
                Ok(fk) if fk.status == FkStatus::Converged => {
                    let (dp, dr) = pose_error(&desired, &fk.pose);
                    node.actual = fk.pose.to_array();
                    node.position_error_m = dp;
                    node.orientation_error_rad = dr;
                    node.tension_n = fk.cables.iter().map(|c| c.tension_n).collect();
                    max_residual = max_residual.max(fk.residual);
                    let (a, d) = (fk.pose.to_array(), desired.to_array());
                    offset = Some(std::array::from_fn(|k| a[k] - d[k]));
                }
                Ok(fk) => {
                    status = NodeStatus::PlantFailed;
                    message = Some(format!(
                        "plant equilibrium: {} after {} iterations (residual {:.3e} N)",
                        fk.status.name(),
                        fk.iterations,
                        fk.residual
                    ));
                }
                Err(e) => {
                    status = NodeStatus::PlantFailed;
                    message = Some(format!("plant equilibrium: {e}"));
                }
            }
        } else if status == NodeStatus::Ok {
            status = NodeStatus::CommandFailed;
            message = Some("command model gave no lengths".into());
        }
        node.status = status;
        node.message = message;
        out.push(node);
    }
    let mut report = empty_report(settings, out);
    report.max_plant_residual_n = Some(max_residual);
    report
}
