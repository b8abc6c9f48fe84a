//! The inverse-kinematics pipeline of the `ik` command (SPEC §3.4, §4): pose → straight IK →
//! wrench → tension distribution → per-cable model → joint commands and a report.
//!
//! [`IkSolver`] owns every buffer (straight IK, tension solver, wrench) so a batch or a
//! trajectory reuses them; one solver per thread.

use std::sync::Arc;

use nalgebra::Vector3;
use serde::Serialize;

use crate::cable::{CableModel, CablePlane, CableSolution, CableSolver, CableStatus, TensionBatch};
use crate::sag::{
    cable_solvers, equilibrium_residual, CoupledSettings, CoupledSolver, CoupledStatus, Coupling,
};
use crate::statics::{external_wrench, reduce_wrench, Load};
use crate::surrogate::SagPredictor;
use crate::tension::{
    TensionProblem, TensionSettings, TensionSolution, TensionSolver, TensionStatus,
};
use crate::{Pose, Robot, StraightIk};

/// Settings of an [`IkSolver`].
#[derive(Debug, Clone, PartialEq)]
pub struct IkSettings {
    /// Tension distribution method and reference.
    pub tension: TensionSettings,
    /// Cable model.
    pub cable: CableModel,
    /// Decoupled (thesis) or coupled sag IK; irrelevant for massless cables.
    pub coupling: Coupling,
    /// Settings of the coupled solve.
    pub coupled: CoupledSettings,
    /// Payload and extra wrench.
    pub load: Load,
    /// Start each cable solve from the previous pose's solution and the tension solve from
    /// the previous simplex basis / QP working set (trajectories: fewer iterations). Off by
    /// default: cold starts make every row independent of the others,
    /// so batch output is bit-identical whatever the thread count or chunking.
    pub warm_start: bool,
    /// An ANFIS sag surrogate replacing the per-cable solve (`--cable icspa:FILE|cspa:FILE`).
    /// Default `None`. When set, the pipeline is decoupled whatever `coupling` says and
    /// `cable` is ignored; per cable: `sag_correction_m` = the prediction,
    /// `length_m = arc_length_m = chord + sag` (the surrogates learn the inextensible
    /// catenary), `elongation_m = 0`, `max_deflection_m` and `tension_anchor_n` = NaN (a
    /// surrogate does not know them), and the equilibrium residual is that of the straight
    /// cable forces `τ_i u_i` (the surrogate gives no end-force direction).
    pub surrogate: Option<Arc<SagPredictor>>,
}

impl Default for IkSettings {
    /// QPA with `τ_ref = τ_min`, straight cables, decoupled, default coupled settings, no
    /// load beyond gravity, cold starts, no surrogate.
    fn default() -> Self {
        IkSettings {
            tension: TensionSettings::default(),
            cable: CableModel::Straight,
            coupling: Coupling::Decoupled,
            coupled: CoupledSettings::default(),
            load: Load::default(),
            warm_start: false,
            surrogate: None,
        }
    }
}

impl IkSettings {
    /// Name of the cable model in reports: the surrogate's kind if one is set.
    pub fn cable_name(&self) -> &'static str {
        match &self.surrogate {
            Some(s) => s.name(),
            None => self.cable.name(),
        }
    }

    /// Whether the pipeline actually runs coupled.
    pub fn is_coupled(&self) -> bool {
        self.surrogate.is_none() && self.coupling == Coupling::Coupled && self.cable.is_heavy()
    }
}

crate::named_enum! {
    /// Per-pose outcome.
    pub enum IkStatus: "status", success = Ok {
        /// Tensions within bounds, cable lengths computed.
        Ok = "ok",
        /// No tension distribution within bounds (or the cable model cannot hold the pose).
        Infeasible = "infeasible",
        /// The pose (or row) is invalid.
        Error = "error",
    }
}

/// One cable's joint command and sag quantities (SPEC §1 table; also the JSON keys).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CableReport {
    /// Cable index.
    pub index: usize,
    /// Straight distance anchor → platform point, m.
    pub chord_m: f64,
    /// The joint command: the unstrained length the winch pays out, minus the cable's
    /// `length_offset_m` (so `elongation_m` = arc − command − offset), m.
    pub length_m: f64,
    /// Strained arc length, m.
    pub arc_length_m: f64,
    /// `arc_length − chord`, m.
    pub sag_correction_m: f64,
    /// `arc_length − length`, m.
    pub elongation_m: f64,
    /// Largest distance between cable curve and chord, m.
    pub max_deflection_m: f64,
    /// Tension at the platform end, N.
    pub tension_n: f64,
    /// Tension at the anchor end, N.
    pub tension_anchor_n: f64,
}

impl CableReport {
    /// The names of the numbers of [`CableReport::values`] (the JSON keys after `index`).
    pub const FIELDS: [&'static str; 8] = [
        "chord_m",
        "length_m",
        "arc_length_m",
        "sag_correction_m",
        "elongation_m",
        "max_deflection_m",
        "tension_n",
        "tension_anchor_n",
    ];

    /// The numbers, in the order of [`CableReport::FIELDS`].
    pub fn values(&self) -> [f64; 8] {
        [
            self.chord_m,
            self.length_m,
            self.arc_length_m,
            self.sag_correction_m,
            self.elongation_m,
            self.max_deflection_m,
            self.tension_n,
            self.tension_anchor_n,
        ]
    }
}

/// One pose's result, serialised as the `ik` JSON object of SPEC §4.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IkReport {
    /// The pose as given.
    pub pose: [f64; 6],
    /// `ok`, `infeasible` or `error`.
    pub status: IkStatus,
    /// Why the status is not `ok`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// `dsa`, `qpa`, `cf`, `icf`.
    pub tension_method: &'static str,
    /// Cable model name.
    pub cable_model: &'static str,
    /// `decoupled` or `coupled`.
    pub coupling: &'static str,
    /// `‖A τ + w‖` with the model's end forces, N.
    pub equilibrium_residual: f64,
    /// Tension solver iterations.
    pub iterations: usize,
    /// With a surrogate: whether every cable's input was in the surrogate's training domain
    /// (predictions outside it are still made, and flagged here). Absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub in_domain: Option<bool>,
    /// One entry per cable (empty on `error`).
    pub cables: Vec<CableReport>,
}

impl IkReport {
    /// A report for a row that could not be used at all.
    pub fn error(pose: [f64; 6], settings: &IkSettings, message: String) -> IkReport {
        IkReport {
            pose,
            status: IkStatus::Error,
            message: Some(message),
            tension_method: settings.tension.method.name(),
            cable_model: settings.cable_name(),
            coupling: coupling_name(settings),
            equilibrium_residual: f64::NAN,
            iterations: 0,
            in_domain: None,
            cables: Vec::new(),
        }
    }
}

fn coupling_name(settings: &IkSettings) -> &'static str {
    if settings.surrogate.is_some() {
        Coupling::Decoupled.name()
    } else {
        settings.coupling.name()
    }
}

/// Reusable inverse-kinematics pipeline for one robot.
pub struct IkSolver {
    settings: IkSettings,
    ik: StraightIk,
    tension: TensionSolver,
    solution: TensionSolution,
    wrench: Vec<f64>,
    tmin: Vec<f64>,
    tmax: Vec<f64>,
    solvers: Vec<CableSolver>,
    planes: Vec<CablePlane>,
    /// Per cable `(x_m, z_m, τ)` of the given-tension solves.
    ends: Vec<(f64, f64, f64)>,
    batch: TensionBatch,
    cables: Vec<CableSolution>,
    forces: Vec<Vector3<f64>>,
    coupled: CoupledSolver,
    scratch: anfis::Scratch,
    sag: Vec<f64>,
}

impl IkSolver {
    /// A solver for `robot`.
    pub fn new(robot: &Robot, settings: IkSettings) -> IkSolver {
        let (n, m) = (robot.dof(), robot.cable_count());
        let solvers = cable_solvers(robot, settings.cable);
        let probe = solvers[0].forward(1.0, 0.0, 1.0);
        let settings_surrogate = settings.surrogate.clone();
        IkSolver {
            tension: TensionSolver::new(settings.tension.clone(), n, m),
            coupled: CoupledSolver::new(robot, settings.coupled),
            settings,
            ik: StraightIk::new(robot),
            solution: TensionSolution::new(m),
            wrench: vec![0.0; n],
            tmin: robot.tension_min_n(),
            tmax: robot.tension_max_n(),
            solvers,
            planes: Vec::with_capacity(m),
            ends: Vec::with_capacity(m),
            batch: TensionBatch::default(),
            cables: vec![probe; m],
            forces: vec![Vector3::zeros(); m],
            scratch: settings_scratch(&settings_surrogate),
            sag: vec![0.0; m],
        }
    }

    /// The settings.
    pub fn settings(&self) -> &IkSettings {
        &self.settings
    }

    /// Replaces the load (payload and extra wrench) for the next poses, e.g. the inertial
    /// wrench `−(M v̇ + C v)` of a trajectory sample added to the extra wrench.
    pub fn set_load(&mut self, load: Load) {
        self.settings.load = load;
    }

    /// The tension solution of the last pose (straight `A` for decoupled, `A_cat` for coupled).
    pub fn tension_solution(&self) -> &TensionSolution {
        &self.solution
    }

    /// Per-cable solutions of the last pose.
    pub fn cable_solutions(&self) -> &[CableSolution] {
        &self.cables
    }

    /// Solves one pose given as six numbers (validated here: finite, motion pattern).
    pub fn solve(&mut self, robot: &Robot, pose: &[f64]) -> IkReport {
        let mut report = IkReport::error([f64::NAN; 6], &self.settings, String::new());
        self.solve_into(robot, pose, &mut report);
        report
    }

    /// [`IkSolver::solve`] writing into `report` (its buffers are reused: no allocation on
    /// the success path once `report.cables` has grown to `m`).
    pub fn solve_into(&mut self, robot: &Robot, pose: &[f64], report: &mut IkReport) {
        let mut raw = [f64::NAN; 6];
        for (d, s) in raw.iter_mut().zip(pose) {
            *d = *s;
        }
        report.pose = raw;
        report.tension_method = self.settings.tension.method.name();
        report.cable_model = self.settings.cable_name();
        report.coupling = coupling_name(&self.settings);
        report.in_domain = None;
        report.message = None;
        report.iterations = 0;
        report.equilibrium_residual = f64::NAN;
        report.cables.clear();
        let fail = |report: &mut IkReport, msg: String| {
            report.status = IkStatus::Error;
            report.message = Some(msg);
        };
        let pose = match Pose::from_slice(pose).and_then(|p| p.check_for(robot).map(|_| p)) {
            Ok(p) => p,
            Err(e) => return fail(report, format!("pose: {e}")),
        };
        if let Err(e) = self.ik.compute(robot, &pose) {
            return fail(report, format!("pose: {e}"));
        }
        self.planes.clear();
        let up = CablePlane::up(robot.gravity_m_s2());
        for (i, c) in robot.cables().iter().enumerate() {
            match up
                .and_then(|up| CablePlane::with_up(&c.anchor_m, &self.ik.platform_point_m[i], &up))
            {
                Some(p) => self.planes.push(p),
                None => return fail(report, format!("pose: cable {i} has no cable plane")),
            }
        }
        let w6 = external_wrench(robot, &self.ik.rotation, &self.settings.load);
        reduce_wrench(robot, &w6, &mut self.wrench);
        let problem = TensionProblem {
            structure: &self.ik.structure,
            wrench: &self.wrench,
            tension_min_n: &self.tmin,
            tension_max_n: &self.tmax,
        };
        if !self.settings.warm_start {
            // Cold start: the row's result must not depend on the rows solved before it
            // (batch output identical whatever the thread count or chunking).
            self.tension.reset_warm_start();
        }
        self.tension.solve(&problem, &mut self.solution);
        let mut status = IkStatus::Ok;
        let mut message = None;
        if self.solution.status != TensionStatus::Feasible {
            status = IkStatus::Infeasible;
            message = Some(format!(
                "tension distribution: {}",
                self.solution.status.name()
            ));
        }
        let coupled = self.settings.is_coupled();
        let mut residual = self.solution.residual_n;
        if coupled && status == IkStatus::Ok {
            let out = self.coupled.solve(
                robot,
                &self.ik,
                &self.planes,
                &self.solvers,
                &w6,
                &self.wrench,
                (&self.tmin, &self.tmax),
                &mut self.tension,
                &mut self.solution,
                &mut self.cables,
            );
            residual = out.residual_n;
            if out.status != CoupledStatus::Converged {
                status = IkStatus::Infeasible;
                message = Some(format!(
                    "coupled sag IK: {} after {} iterations (residual {:.3e} N, tension method {})",
                    out.status.name(),
                    out.iterations,
                    out.residual_n,
                    out.tension_status.name()
                ));
            }
        } else if let Some(surrogate) = self.settings.surrogate.clone() {
            if let SagPredictor::Cspa(m) = surrogate.as_ref() {
                if m.cable_count() != robot.cable_count() {
                    return fail(
                        report,
                        format!(
                            "CSPA model has {} cables, robot `{}` has {}",
                            m.cable_count(),
                            robot.name(),
                            robot.cable_count()
                        ),
                    );
                }
            }
            report.in_domain = Some(self.predict_sag(robot, &pose, &surrogate));
        } else {
            self.ends.clear();
            self.ends.extend(
                (self.planes.iter().zip(&self.solution.tensions_n))
                    .map(|(p, &t)| (p.x_m, p.z_m, t)),
            );
            if self.settings.warm_start {
                for (i, &(x, z, tau)) in self.ends.iter().enumerate() {
                    let prev = &self.cables[i];
                    self.cables[i] = if prev.status.is_converged() {
                        self.solvers[i].solve_tension_warm(x, z, tau, &prev.state())
                    } else {
                        self.solvers[i].solve_tension(x, z, tau)
                    };
                }
            } else {
                self.batch
                    .solve_cold(&self.solvers, &self.ends, &mut self.cables);
            }
        }
        for i in 0..robot.cable_count() {
            let c = &self.cables[i];
            self.forces[i] = match c.status {
                CableStatus::Converged => self.planes[i].force_on_platform(c.h_n, c.v_n),
                _ => Vector3::from_element(f64::NAN),
            };
            if status == IkStatus::Ok && !c.status.is_converged() {
                status = IkStatus::Infeasible;
                message = Some(format!(
                    "cable {i}: {} model: {}",
                    self.settings.cable.name(),
                    c.status.name()
                ));
            }
        }
        if !coupled {
            residual = equilibrium_residual(robot, &self.ik.rb, &self.forces, &w6);
        }
        report
            .cables
            .extend(self.cables.iter().enumerate().map(|(i, c)| CableReport {
                index: i,
                chord_m: self.ik.chord_m[i],
                // The winch command: the model's unstrained length minus the cable's zero
                // offset (`length_offset_m`, SPEC §7.6; true length = command + offset).
                // The only place the offset enters the IK: `cable_solutions()` keep the
                // true unstrained lengths.
                length_m: c.length_m - robot.cables()[i].length_offset_m,
                arc_length_m: c.arc_length_m,
                sag_correction_m: c.sag_correction_m,
                elongation_m: c.elongation_m,
                max_deflection_m: c.max_deflection_m,
                tension_n: self.solution.tensions_n[i],
                tension_anchor_n: c.tension_anchor_n,
            }));
        report.status = status;
        report.message = message;
        report.equilibrium_residual = residual;
        report.iterations = self.solution.iterations;
    }

    /// Fills `self.cables` from the surrogate (see [`IkSettings::surrogate`]); returns
    /// whether every input was in the training domain.
    fn predict_sag(&mut self, robot: &Robot, pose: &Pose, surrogate: &SagPredictor) -> bool {
        let m = robot.cable_count();
        let mut in_domain = true;
        match surrogate {
            SagPredictor::Cspa(model) => {
                in_domain = model.predict_into(&pose.to_array(), &mut self.scratch, &mut self.sag);
            }
            SagPredictor::Icspa(model) => {
                for i in 0..m {
                    let plane = &self.planes[i];
                    let w = self.solvers[i].params.weight_per_m_n;
                    let p = model.predict_weight(
                        self.ik.chord_m[i],
                        plane.x_m,
                        plane.z_m,
                        self.solution.tensions_n[i],
                        w,
                        &mut self.scratch,
                    );
                    self.sag[i] = p.sag_correction_m;
                    in_domain &= p.in_domain;
                }
            }
        }
        for i in 0..m {
            let plane = &self.planes[i];
            let chord = self.ik.chord_m[i];
            let tau = self.solution.tensions_n[i];
            let sag = self.sag[i];
            let ok = sag.is_finite() && tau.is_finite() && tau > 0.0;
            let c = &mut self.cables[i];
            c.status = if ok {
                CableStatus::Converged
            } else {
                CableStatus::InvalidInput
            };
            c.model = CableModel::Catenary;
            c.h_n = tau * plane.x_m / chord;
            c.v_n = tau * plane.z_m / chord;
            c.x_m = plane.x_m;
            c.z_m = plane.z_m;
            c.chord_m = chord;
            c.length_m = chord + sag;
            c.arc_length_m = chord + sag;
            c.sag_correction_m = sag;
            c.elongation_m = 0.0;
            c.max_deflection_m = f64::NAN;
            c.tension_n = tau;
            c.tension_anchor_n = f64::NAN;
            c.residual = 0.0;
            c.iterations = 0;
        }
        in_domain
    }
}

fn settings_scratch(s: &Option<Arc<SagPredictor>>) -> anfis::Scratch {
    s.as_ref().map(|s| s.scratch()).unwrap_or_default()
}
