//! The joint commands of a compensation model: a [`Compensation`] is a [`PipelineSettings`]
//! (cable model + coupling, optionally a surrogate), so the commands are exactly what
//! `cdpr ik` computes for the same pose and load; [`Command`] is the part of the pipeline's
//! report the plants use.

use std::sync::Arc;

use super::Compensation;
use crate::cable::{CableModel, SagModel};
use crate::pipeline::{IkReport, IkStatus, PipelineSettings};
use crate::sag::{CoupledSettings, Coupling};
use crate::statics::Load;
use crate::tension::TensionSettings;

impl Compensation {
    /// The cable model and coupling of this compensation.
    pub fn cable(self) -> (CableModel, Coupling) {
        match self {
            Compensation::None => (CableModel::Straight, Coupling::Decoupled),
            Compensation::Trda => (CableModel::Catenary, Coupling::Decoupled),
            Compensation::ElasticTrda => (CableModel::ElasticCatenary, Coupling::Decoupled),
            Compensation::Coupled => (CableModel::ElasticCatenary, Coupling::Coupled),
        }
    }

    /// The pipeline that computes this compensation's commands with the tension method
    /// `tension` under `load`, warm-started along the path; a `surrogate` (ICSPA/CSPA)
    /// replaces the per-cable solve of the decoupled compensations (ignored by `coupled`).
    pub fn pipeline_settings(
        self,
        tension: TensionSettings,
        load: Load,
        surrogate: Option<Arc<dyn SagModel>>,
    ) -> PipelineSettings {
        let (cable, coupling) = self.cable();
        PipelineSettings {
            tension,
            cable,
            coupling,
            coupled: CoupledSettings::default(),
            load,
            // Sequential use along a trajectory: warm starts are deterministic and faster.
            warm_start: true,
            surrogate: surrogate.filter(|_| coupling == Coupling::Decoupled),
        }
    }
}

/// The commands at one pose, from the pipeline's report.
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

impl Command {
    /// The commands in `report` for a robot with `m` cables (NaN where the report has none).
    pub fn from_report(report: &IkReport, m: usize) -> Command {
        let pick = |f: fn(&crate::pipeline::CableReport) -> f64| -> Vec<f64> {
            if report.cables.len() == m {
                report.cables.iter().map(f).collect()
            } else {
                vec![f64::NAN; m]
            }
        };
        Command {
            status: report.status,
            message: report.message.clone(),
            length_m: pick(|c| c.length_m),
            tension_n: pick(|c| c.tension_n),
            tension_anchor_n: pick(|c| c.tension_anchor_n),
            residual_n: report.equilibrium_residual,
        }
    }
}
