//! Stiffness, compliance and natural frequencies of the platform at a pose (SPEC §7.5, the
//! `stiffness` command): inverse kinematics → the unstrained lengths `L0` held fixed → the
//! tangent stiffness `K` ([`crate::sag::stiffness`]) → `K φ = ω² M φ` and `δx = K⁻¹ δw`.
//!
//! **Which equilibrium.** The lengths are those the inverse kinematics computes at the pose
//! with the chosen tension method, cable model and coupling, under gravity and the payload.
//! With the coupled sag IK (the default here for sagging cables) the platform is in
//! equilibrium at the pose to 1e-9 N, so `K` is the tangent stiffness of that equilibrium:
//! symmetric, and `K⁻¹ δw` is what the sagging forward problem gives for a small `δw`. With
//! the decoupled (thesis) IK the catenary end forces leave an equilibrium residual (reported,
//! N): `K` is then the derivative of the wrench at the commanded pose, not at the pose the
//! platform settles in, and not symmetric in general. Massless elastic cables are always in
//! equilibrium (the coupling does not apply).
//!
//! **Cable models.** `elastic`, `catenary` and `elastic-catenary`. Straight (massless,
//! inextensible) cables have no finite stiffness: the status is [`StiffnessStatus::Rigid`]
//! (so is an elastic model of a cable without Young's modulus).
//!
//! `δw` ([`StiffnessSettings::wrench`]) is a small extra wrench applied with the winches
//! locked: it is not part of the load the lengths are computed for.

use nalgebra::Vector6;
use serde::Serialize;

use crate::cable::cable_solvers;
use crate::cable::{CableModel, CableSolver};
use crate::dynamics::RigidBody;
use crate::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use crate::sag::stiffness::{analyse, tangent_stiffness, PatternMatrix, StiffnessIssue};
use crate::sag::Coupling;
use crate::tension::TensionMethod;
use crate::{Pose, Robot};

/// Settings of a [`StiffnessSolver`].
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessSettings {
    /// The inverse kinematics that gives the lengths held fixed: tension method and
    /// reference, cable model, coupling, payload (its `load.wrench` is added to gravity for
    /// the equilibrium; use [`StiffnessSettings::wrench`] for the perturbation).
    pub pipeline: PipelineSettings,
    /// `δw = [fx, fy, fz, mx, my, mz]` at `O_p` in B, N and N·m, for the compliance
    /// displacement `δx = K⁻¹ δw` (rows outside the motion pattern ignored). Default `None`.
    pub wrench: Option<[f64; 6]>,
}

impl Default for StiffnessSettings {
    /// QPA with `τ_ref = τ_min`, elastic-catenary cables, coupled, gravity alone, no `δw`.
    fn default() -> Self {
        StiffnessSettings {
            pipeline: PipelineSettings {
                cable: CableModel::ElasticCatenary,
                coupling: Coupling::Coupled,
                ..PipelineSettings::default()
            },
            wrench: None,
        }
    }
}

crate::named_enum! {
    /// Per-pose outcome (the JSON value of `status`).
    pub enum StiffnessStatus: "status", success = Ok {
        /// Stiffness computed and positive definite (stable equilibrium).
        Ok = "ok",
        /// The inverse kinematics found no tensions within bounds (or the cable model cannot
        /// hold the pose): no lengths to hold fixed.
        Infeasible = "infeasible",
        /// Computed, but `K` is not positive definite: the platform is unstable (a frequency
        /// `≤ 0` shows the direction).
        Unstable = "unstable",
        /// A taut inextensible massless cable: no finite stiffness (use an elastic or sagging
        /// cable model).
        Rigid = "rigid",
        /// The pose (or row) is invalid, or a cable solution has no derivative.
        Error = "error",
    }
}

/// One pose's result, serialised as the `stiffness` JSON object (SPEC §7.5).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StiffnessReport {
    /// The pose as given.
    pub pose: [f64; 6],
    /// Outcome.
    pub status: StiffnessStatus,
    /// Why the status is not `ok`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// The tension method (serialised as `dsa`, `qpa`, `cf`, `icf`).
    pub tension_method: TensionMethod,
    /// Cable model name.
    pub cable_model: &'static str,
    /// `decoupled` or `coupled` (as given; massless cables are always in equilibrium).
    pub coupling: Coupling,
    /// `‖A τ + w‖` the inverse kinematics leaves at the pose, N (≈ 0 coupled or massless).
    pub equilibrium_residual: f64,
    /// `K`, `n × n` rows in motion-pattern order (x, y, z, rx, ry, rz): N/m, N/rad (force
    /// per rotation), N (moment per metre), N·m/rad. Empty when not computed.
    pub stiffness_matrix: Vec<Vec<f64>>,
    /// The unstrained lengths held fixed, m (one per cable).
    pub length_m: Vec<f64>,
    /// Natural frequencies, Hz, ascending (`−√|ω²|/2π` for an unstable direction).
    pub natural_frequencies_hz: Vec<f64>,
    /// Smallest translational stiffness along any direction (a force at `O_p`, the platform
    /// free to rotate), N/m; 0 when unstable, NaN when not computed.
    pub min_translational_stiffness_n_per_m: f64,
    /// `‖K − Kᵀ‖_F / ‖K‖_F` (0 at an equilibrium under conservative loads).
    pub asymmetry: f64,
    /// `δx = K⁻¹ δw` for [`StiffnessSettings::wrench`], pattern order, m and rad; `None`
    /// without a wrench or when `K` is singular.
    pub compliance_displacement: Option<Vec<f64>>,
}

impl StiffnessReport {
    /// A report for a row that could not be used at all.
    pub fn error(pose: [f64; 6], settings: &StiffnessSettings, message: String) -> Self {
        StiffnessReport {
            pose,
            status: StiffnessStatus::Error,
            message: Some(message),
            tension_method: settings.pipeline.tension.method,
            cable_model: settings.pipeline.cable_name(),
            coupling: settings.pipeline.effective_coupling(),
            equilibrium_residual: f64::NAN,
            stiffness_matrix: Vec::new(),
            length_m: Vec::new(),
            natural_frequencies_hz: Vec::new(),
            min_translational_stiffness_n_per_m: f64::NAN,
            asymmetry: f64::NAN,
            compliance_displacement: None,
        }
    }
}

/// The stiffness at one pose in matrix form (what [`StiffnessSolver::stiffness`] returns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseStiffness {
    /// `K` on the pattern's rows.
    pub stiffness: PatternMatrix,
    /// `M` on the pattern's rows, kg, kg·m, kg·m².
    pub mass: PatternMatrix,
}

/// Reusable stiffness pipeline for one robot; one per thread.
pub struct StiffnessSolver {
    settings: StiffnessSettings,
    ik: Pipeline,
    ik_report: IkReport,
    solvers: Vec<CableSolver>,
    body: RigidBody,
}

impl StiffnessSolver {
    /// A solver for `robot`.
    pub fn new(robot: &Robot, settings: StiffnessSettings) -> StiffnessSolver {
        let ik = Pipeline::new(robot, settings.pipeline.clone());
        let ik_report = IkReport::error([f64::NAN; 6], &settings.pipeline, String::new());
        StiffnessSolver {
            solvers: cable_solvers(robot, settings.pipeline.cable),
            body: RigidBody::for_robot(robot, &settings.pipeline.load),
            settings,
            ik,
            ik_report,
        }
    }

    /// The settings.
    pub fn settings(&self) -> &StiffnessSettings {
        &self.settings
    }

    /// The inverse-kinematics report of the last pose (lengths, tensions, sag).
    pub fn ik_report(&self) -> &IkReport {
        &self.ik_report
    }

    /// The pipeline (its cable solutions, tension solution and straight kinematics of the
    /// last pose).
    pub fn pipeline(&self) -> &Pipeline {
        &self.ik
    }

    /// Runs the inverse kinematics at `pose` (six numbers) and computes `K` and `M` there:
    /// the matrix part of [`StiffnessSolver::solve`], allocation-free. `Err` carries the
    /// status and message.
    pub fn stiffness(
        &mut self,
        robot: &Robot,
        pose: &[f64],
    ) -> Result<PoseStiffness, (StiffnessStatus, String)> {
        self.ik.solve_into(robot, pose, &mut self.ik_report);
        let r = &self.ik_report;
        match r.status {
            IkStatus::Ok => {}
            IkStatus::Infeasible => {
                return Err((
                    StiffnessStatus::Infeasible,
                    r.message.clone().unwrap_or_default(),
                ))
            }
            IkStatus::Error => {
                return Err((
                    StiffnessStatus::Error,
                    r.message.clone().unwrap_or_default(),
                ))
            }
        }
        let pose = Pose::from_slice(pose).map_err(|e| (StiffnessStatus::Error, e.to_string()))?;
        let k6 = tangent_stiffness(
            robot,
            &pose,
            &self.solvers,
            self.ik.cable_solutions(),
            |i| self.ik.pulley_solution(i),
        )
        .map_err(|issue| match issue {
            StiffnessIssue::Rigid { cable } => (
                StiffnessStatus::Rigid,
                format!(
                    "cable {cable} is inextensible and massless under the {} model: no finite \
                         stiffness (use --cable elastic, catenary or elastic-catenary with a \
                         Young's modulus)",
                    self.settings.pipeline.cable.name()
                ),
            ),
            StiffnessIssue::Cable { cable, status } => (
                StiffnessStatus::Error,
                format!("cable {cable}: no tangent stiffness ({})", status.name()),
            ),
            StiffnessIssue::Geometry { cable } => (
                StiffnessStatus::Error,
                format!("pose: cable {cable} has no cable plane"),
            ),
        })?;
        let motion = robot.motion();
        Ok(PoseStiffness {
            stiffness: PatternMatrix::reduce(motion, &k6),
            mass: PatternMatrix::reduce(motion, &self.body.mass_matrix(&pose.rotation())),
        })
    }

    /// Solves one pose given as six numbers (validated here: finite, motion pattern).
    pub fn solve(&mut self, robot: &Robot, pose: &[f64]) -> StiffnessReport {
        let mut report = StiffnessReport::error([f64::NAN; 6], &self.settings, String::new());
        self.solve_into(robot, pose, &mut report);
        report
    }

    /// [`StiffnessSolver::solve`] writing into `report` (its buffers are reused).
    pub fn solve_into(&mut self, robot: &Robot, pose: &[f64], report: &mut StiffnessReport) {
        let raw = self.stiffness(robot, pose);
        let ik = &self.ik_report;
        report.pose = ik.pose;
        report.tension_method = ik.tension_method;
        report.cable_model = ik.cable_model;
        report.coupling = ik.coupling;
        report.equilibrium_residual = ik.equilibrium_residual;
        report.length_m.clear();
        report.length_m.extend(ik.cables.iter().map(|c| c.length_m));
        let mut compliance = report.compliance_displacement.take().unwrap_or_default();
        report.natural_frequencies_hz.clear();
        report.min_translational_stiffness_n_per_m = f64::NAN;
        report.asymmetry = f64::NAN;
        report.message = None;
        let ps = match raw {
            Ok(ps) => ps,
            Err((status, message)) => {
                report.stiffness_matrix.clear();
                report.status = status;
                report.message = Some(message);
                return;
            }
        };
        let (k, n) = (&ps.stiffness, ps.stiffness.n);
        // Rows reused from the previous pose (no allocation once they exist).
        report.stiffness_matrix.resize_with(n, Vec::new);
        for (i, row) in report.stiffness_matrix.iter_mut().enumerate() {
            row.clear();
            row.extend((0..n).map(|j| k.get(i, j)));
        }
        let Some(an) = analyse(robot.motion(), k, &ps.mass) else {
            report.status = StiffnessStatus::Error;
            report.message = Some("stiffness or mass matrix not finite".into());
            return;
        };
        report
            .natural_frequencies_hz
            .extend_from_slice(&an.frequencies_hz[..n]);
        report.min_translational_stiffness_n_per_m = an.min_translational_n_per_m;
        report.asymmetry = an.asymmetry;
        if let Some(w) = &self.settings.wrench {
            let mut dw = Vector6::zeros();
            for (r, &row) in robot.motion().rows().iter().enumerate() {
                dw[r] = w[row];
            }
            if let Some(x) = k.solve(&dw) {
                compliance.clear();
                compliance.extend_from_slice(&x.as_slice()[..n]);
                report.compliance_displacement = Some(compliance);
            }
        }
        if an.stable {
            report.status = StiffnessStatus::Ok;
        } else {
            report.status = StiffnessStatus::Unstable;
            report.message = Some(format!(
                "the stiffness is not positive definite: lowest frequency {:.4} Hz",
                an.frequencies_hz[0]
            ));
        }
    }
}
