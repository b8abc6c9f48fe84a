//! The joint commands of a compensation model: the one place where a pose (and the wrench the
//! cables must supply there) becomes the unstrained lengths `L0` the winches are told to pay
//! out, plus the planned tensions used as the controllers' feed-forward.
//!
//! Every [`Compensation`] maps to an [`IkSolver`] configuration (cable model + coupling), so
//! the commands are exactly what `cdpr ik` computes for the same pose and load. A
//! surrogate-based compensation (CSPA/ICSPA) plugs in here: a new [`Compensation`] variant and
//! one more arm in [`CommandModel::command`].

use nalgebra::Vector6;

use super::Compensation;
use crate::cable::CableModel;
use crate::ik::{IkReport, IkSettings, IkSolver, IkStatus};
use crate::sag::{CoupledSettings, Coupling};
use crate::statics::Load;
use crate::tension::TensionSettings;
use crate::trajectory::{DynamicsReport, InverseDynamics, InverseDynamicsSettings, StraightLength};
use crate::{Pose, Robot};

/// The commands at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// `ok`, `infeasible` (tensions out of bounds or the cable model failed) or `error`.
    pub status: IkStatus,
    /// Why the status is not `ok`.
    pub message: Option<String>,
    /// Unstrained lengths `L0` to pay out, m.
    pub length_m: Vec<f64>,
    /// Planned tensions at the platform end, N.
    pub tension_n: Vec<f64>,
    /// Planned tensions at the anchor end (what the winch feels), N.
    pub tension_anchor_n: Vec<f64>,
    /// Equilibrium residual the model leaves with its own end forces, N (decoupled sag
    /// models leave one; coupled ≤ 1e-9 N).
    pub residual_n: f64,
}

/// Computes [`Command`]s for one robot and one compensation (owns the IK pipeline and its
/// buffers; one per thread).
pub struct CommandModel {
    ik: IkSolver,
    load: Load,
    report: IkReport,
}

impl CommandModel {
    /// The commands of `compensation` with the tension method `tension` under `load`; a
    /// `surrogate` (ICSPA/CSPA) replaces the per-cable TRDA solve of the decoupled models.
    pub fn new(
        robot: &Robot,
        compensation: Compensation,
        tension: TensionSettings,
        load: Load,
        surrogate: Option<std::sync::Arc<crate::surrogate::SagPredictor>>,
    ) -> CommandModel {
        let (cable, coupling) = match compensation {
            Compensation::None => (CableModel::Straight, Coupling::Decoupled),
            Compensation::Trda => (CableModel::Catenary, Coupling::Decoupled),
            Compensation::ElasticTrda => (CableModel::ElasticCatenary, Coupling::Decoupled),
            Compensation::Coupled => (CableModel::ElasticCatenary, Coupling::Coupled),
        };
        let mut model = CommandModel::with_cable(robot, cable, coupling, tension, load);
        if surrogate.is_some() && coupling == Coupling::Decoupled {
            let mut settings = model.ik.settings().clone();
            settings.surrogate = surrogate;
            model.ik = IkSolver::new(robot, settings);
        }
        model
    }

    /// Commands from any cable model and coupling (what `cdpr trajectory --cable … --coupling …`
    /// uses).
    pub fn with_cable(
        robot: &Robot,
        cable: CableModel,
        coupling: Coupling,
        tension: TensionSettings,
        load: Load,
    ) -> CommandModel {
        let settings = IkSettings {
            tension,
            cable,
            coupling,
            coupled: CoupledSettings::default(),
            load,
            // Sequential use along a trajectory: warm starts are deterministic and faster.
            warm_start: true,
            surrogate: None,
        };
        let ik = IkSolver::new(robot, settings.clone());
        CommandModel {
            report: IkReport::error([f64::NAN; 6], &settings, String::new()),
            ik,
            load,
        }
    }

    /// The IK settings in use.
    pub fn settings(&self) -> &IkSettings {
        self.ik.settings()
    }

    /// The commands at `pose` when the platform's momentum rate is `momentum_rate`
    /// (`M v̇ + C v`, six components at `O_p` in B; zero for static equilibrium). The cables
    /// must then balance `w − (M v̇ + C v)`, passed to the IK as an extra wrench.
    pub fn command(&mut self, robot: &Robot, pose: &Pose, momentum_rate: &Vector6<f64>) -> Command {
        let mut load = self.load;
        for (k, w) in load.wrench.iter_mut().enumerate() {
            *w -= momentum_rate[k];
        }
        self.ik.set_load(load);
        self.ik
            .solve_into(robot, &pose.to_array(), &mut self.report);
        let r = &self.report;
        let m = robot.cable_count();
        let pick = |f: fn(&crate::ik::CableReport) -> f64| -> Vec<f64> {
            if r.cables.len() == m {
                r.cables.iter().map(f).collect()
            } else {
                vec![f64::NAN; m]
            }
        };
        Command {
            status: r.status,
            message: r.message.clone(),
            length_m: pick(|c| c.length_m),
            tension_n: pick(|c| c.tension_n),
            tension_anchor_n: pick(|c| c.tension_anchor_n),
            residual_n: r.equilibrium_residual,
        }
    }
}

/// Inverse dynamics with a whole-robot command model: [`InverseDynamics`] gives the wrench,
/// the cable speeds and the winch rates; the tensions and lengths are then replaced by the
/// commands of `model` at each sample's momentum rate (the only way to get coupled sag IK
/// along a trajectory, since the coupled tensions depend on the catenaries). Drum and motor
/// angles and the continuity figures are recomputed from the new lengths and tensions.
pub fn inverse_dynamics_with(
    robot: &Robot,
    trajectory: &crate::trajectory::Trajectory,
    settings: InverseDynamicsSettings,
    model: &mut CommandModel,
) -> Result<DynamicsReport, crate::TrajectoryError> {
    let home = settings.home_length_m.clone();
    let mut id = InverseDynamics::new(robot, settings)?;
    let mut report = id.solve(robot, trajectory, &mut StraightLength);
    let m = robot.cable_count();
    for (node, sample) in report.nodes.iter_mut().zip(&trajectory.samples) {
        if node.status == IkStatus::Error {
            continue;
        }
        let c = model.command(robot, &sample.pose, &node.momentum_rate);
        node.status = c.status;
        node.message = c.message;
        node.tensions_n = c.tension_n;
        node.length_m = c.length_m;
        node.residual_n = c.residual_n;
    }
    report.cable_model = model.settings().cable.name().to_string();
    if model.settings().coupling == Coupling::Coupled && model.settings().cable.is_heavy() {
        report.cable_model.push_str(" (coupled)");
    }
    let home = home.unwrap_or_else(|| {
        report
            .nodes
            .first()
            .map(|n| n.length_m.clone())
            .unwrap_or_else(|| vec![f64::NAN; m])
    });
    let (r, gear) = (robot.winch().drum_radius_m, robot.winch().gear_ratio);
    for node in &mut report.nodes {
        node.drum_angle_rad = (0..m).map(|i| (node.length_m[i] - home[i]) / r).collect();
        node.motor_angle_rad = node.drum_angle_rad.iter().map(|d| gear * d).collect();
    }
    let mut per_cable = vec![0.0f64; m];
    for pair in report.nodes.windows(2) {
        if pair[0].status == IkStatus::Ok && pair[1].status == IkStatus::Ok {
            for (i, step) in per_cable.iter_mut().enumerate() {
                *step = step.max((pair[1].tensions_n[i] - pair[0].tensions_n[i]).abs());
            }
        }
    }
    report.max_tension_step_n = per_cable.iter().copied().fold(0.0, f64::max);
    report.max_tension_step_per_cable_n = per_cable;
    report.failed_nodes = report
        .nodes
        .iter()
        .filter(|n| n.status != IkStatus::Ok)
        .count();
    report.home_length_m = home;
    Ok(report)
}
