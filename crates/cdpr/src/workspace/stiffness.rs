//! The stiffness criterion (SPEC §7.5, `--criterion stiffness`): a pose belongs to the
//! workspace iff the inverse kinematics holds it within the tension bounds (the coupled sag
//! IK for sagging cables) and the platform's smallest translational stiffness along any
//! direction, with the winches locked at the unstrained lengths it computes, is at least the
//! limit ([`crate::sag::stiffness::min_translational_stiffness`]: a force at `O_p`, the
//! platform free to rotate; an unstable equilibrium has none).
//!
//! **Margin**: that stiffness minus the limit, N/m; `−∞` where the inverse kinematics fails
//! (no lengths to hold) and `−limit` where the equilibrium is unstable.

use super::{PointResult, SaggingCables, StiffnessLimit};
use crate::cable::cable_solvers;
use crate::cable::CableSolver;
use crate::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use crate::sag::stiffness::{min_translational_stiffness, tangent_stiffness, PatternMatrix};
use crate::sag::Coupling;
use crate::{Pose, Robot};

/// Per-thread state of the stiffness criterion.
pub(super) struct StiffnessState {
    ik: Pipeline,
    report: IkReport,
    solvers: Vec<CableSolver>,
    limit_n_per_m: f64,
}

impl StiffnessState {
    pub(super) fn new(robot: &Robot, cables: &SaggingCables, limit: &StiffnessLimit) -> Self {
        let settings = PipelineSettings {
            tension: cables.tension.clone(),
            cable: cables.model,
            coupling: Coupling::Coupled,
            coupled: cables.coupled,
            load: limit.load,
            ..PipelineSettings::default()
        };
        StiffnessState {
            report: IkReport::error([f64::NAN; 6], &settings, String::new()),
            ik: Pipeline::new(robot, settings),
            solvers: cable_solvers(robot, cables.model),
            limit_n_per_m: limit.min_n_per_m,
        }
    }

    /// The smallest translational stiffness at `pose`, N/m (`None`: no lengths or no `K`; 0:
    /// unstable).
    pub(super) fn stiffness(&mut self, robot: &Robot, pose: &Pose) -> Option<f64> {
        self.ik
            .solve_into(robot, &pose.to_array(), &mut self.report);
        if self.report.status != IkStatus::Ok {
            return None;
        }
        let k6 = tangent_stiffness(robot, pose, &self.solvers, self.ik.cable_solutions(), |i| {
            self.ik.pulley_solution(i)
        })
        .ok()?;
        let k = PatternMatrix::reduce(robot.motion(), &k6);
        Some(min_translational_stiffness(robot.motion(), &k).unwrap_or(0.0))
    }

    pub(super) fn evaluate(&mut self, robot: &Robot, pose: &Pose) -> PointResult {
        match self.stiffness(robot, pose) {
            Some(k) => PointResult {
                feasible: k >= self.limit_n_per_m && k > 0.0,
                margin: k - self.limit_n_per_m,
            },
            None => PointResult {
                feasible: false,
                margin: f64::NEG_INFINITY,
            },
        }
    }
}
