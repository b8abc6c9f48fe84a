//! The pose → joint-commands pipeline (SPEC §3.4, §4; layer 6): straight IK → wrench →
//! tension distribution → per-cable [`SagModel`] (decoupled) or the coupled sag solve →
//! unstrained lengths `L0`, tensions and a report.
//!
//! One type, [`Pipeline`], serves every caller that turns poses into joint commands: the
//! `ik` and `tension` commands, the trajectory's inverse dynamics (with the inertial wrench,
//! [`Pipeline::solve_with_momentum`]), the accuracy simulation's compensation, the real-time
//! stream, the workspace with sagging cables, the surrogate data sets and the Python
//! bindings. The cable stage is a [`SagModel`]: the exact solvers ([`ExactSag`]) or a
//! surrogate given in [`PipelineSettings::surrogate`].
//!
//! A [`Pipeline`] owns every buffer (straight IK, tension solver, cable solutions, the sag
//! model's scratch), so a batch or a trajectory reuses them; one pipeline per thread.

mod report;

pub use report::{CableReport, IkReport, IkStatus};

use std::sync::Arc;

use nalgebra::{Vector3, Vector6};

use crate::cable::{
    CableModel, CableParams, CablePlane, CableSolution, CableStatus, ExactSag, SagInputs, SagModel,
    SagScratch,
};
use crate::sag::{
    equilibrium_residual, CoupledProblem, CoupledSettings, CoupledSolver, CoupledStatus, Coupling,
};
use crate::statics::{external_wrench, reduce_wrench, Load};
use crate::tension::{
    TensionProblem, TensionSettings, TensionSolution, TensionSolver, TensionStatus,
};
use crate::{Pose, Robot, StraightIk};

/// Settings of a [`Pipeline`].
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineSettings {
    /// Tension distribution method and reference.
    pub tension: TensionSettings,
    /// Cable physics (the exact [`SagModel`], and the model of the coupled solve).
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
    /// A sag surrogate (ICSPA, CSPA: [`crate::surrogate::SagPredictor`]) replacing the
    /// exact per-cable solve (`--cable icspa:FILE|cspa:FILE`). Default `None`. When set, the
    /// pipeline is decoupled whatever `coupling` says and `cable` is ignored; see
    /// [`crate::surrogate`] for what a surrogate reports per cable.
    pub surrogate: Option<Arc<dyn SagModel>>,
}

impl Default for PipelineSettings {
    /// QPA with `τ_ref = τ_min`, straight cables, decoupled, default coupled settings, no
    /// load beyond gravity, cold starts, no surrogate.
    fn default() -> Self {
        PipelineSettings {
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

impl PipelineSettings {
    /// Name of the cable model in reports: the surrogate's if one is set.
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

    /// The coupling reported: as set, except `decoupled` with a surrogate.
    pub fn effective_coupling(&self) -> Coupling {
        if self.surrogate.is_some() {
            Coupling::Decoupled
        } else {
            self.coupling
        }
    }
}

/// Reusable pose → joint-commands pipeline for one robot.
pub struct Pipeline {
    settings: PipelineSettings,
    ik: StraightIk,
    tension: TensionSolver,
    solution: TensionSolution,
    wrench: Vec<f64>,
    tmin: Vec<f64>,
    tmax: Vec<f64>,
    exact: ExactSag,
    params: Vec<CableParams>,
    scratch: SagScratch,
    planes: Vec<CablePlane>,
    cables: Vec<CableSolution>,
    forces: Vec<Vector3<f64>>,
    coupled: CoupledSolver,
}

impl Pipeline {
    /// A pipeline for `robot`.
    pub fn new(robot: &Robot, settings: PipelineSettings) -> Pipeline {
        let (n, m) = (robot.dof(), robot.cable_count());
        let exact = ExactSag::new(robot, settings.cable);
        let params = exact.solvers().iter().map(|s| s.params).collect();
        let scratch = match &settings.surrogate {
            Some(s) => s.scratch(),
            None => exact.scratch(),
        };
        Pipeline {
            tension: TensionSolver::new(settings.tension.clone(), n, m),
            coupled: CoupledSolver::new(robot, settings.coupled),
            ik: StraightIk::new(robot),
            solution: TensionSolution::new(m),
            wrench: vec![0.0; n],
            tmin: robot.tension_min_n(),
            tmax: robot.tension_max_n(),
            // Before the first pose a warm start has no previous solution: every cable starts
            // from a converged unit cable (a warm start that fails falls back to the cold one).
            cables: vec![exact.solvers()[0].forward(1.0, 0.0, 1.0); m],
            exact,
            params,
            scratch,
            planes: Vec::with_capacity(m),
            forces: vec![Vector3::zeros(); m],
            settings,
        }
    }

    /// The settings.
    pub fn settings(&self) -> &PipelineSettings {
        &self.settings
    }

    /// Replaces the load (payload and extra wrench) for the next poses.
    pub fn set_load(&mut self, load: Load) {
        self.settings.load = load;
    }

    /// The straight-cable kinematics of the last pose (`u_i`, `R b_i`, chords, `A`).
    pub fn straight(&self) -> &StraightIk {
        &self.ik
    }

    /// The tension solution of the last pose (straight `A` for decoupled, `A_cat` for coupled).
    pub fn tension_solution(&self) -> &TensionSolution {
        &self.solution
    }

    /// Per-cable solutions of the last pose.
    pub fn cable_solutions(&self) -> &[CableSolution] {
        &self.cables
    }

    /// A report sized for this pipeline's robot, to pass to [`Pipeline::solve_into`].
    pub fn empty_report(&self) -> IkReport {
        let mut r = IkReport::error([f64::NAN; 6], &self.settings, String::new());
        r.cables.reserve(self.cables.len());
        r
    }

    /// Solves one pose given as six numbers (validated here: finite, motion pattern).
    pub fn solve(&mut self, robot: &Robot, pose: &[f64]) -> IkReport {
        let mut report = self.empty_report();
        self.solve_into(robot, pose, &mut report);
        report
    }

    /// The pose under the load plus the inertial wrench of a trajectory sample: the cables
    /// balance `w − (M v̇ + C v)` (`momentum_rate` = `M v̇ + C v`, six components at `O_p` in
    /// B; zero for static equilibrium). The load of the settings is left unchanged.
    pub fn solve_with_momentum(
        &mut self,
        robot: &Robot,
        pose: &Pose,
        momentum_rate: &Vector6<f64>,
        report: &mut IkReport,
    ) {
        let load = self.settings.load;
        let mut moving = load;
        for (k, w) in moving.wrench.iter_mut().enumerate() {
            *w -= momentum_rate[k];
        }
        self.settings.load = moving;
        self.solve_into(robot, &pose.to_array(), report);
        self.settings.load = load;
    }

    /// [`Pipeline::solve`] writing into `report` (its buffers are reused: no allocation on
    /// the success path once `report.cables` has grown to `m`).
    pub fn solve_into(&mut self, robot: &Robot, pose: &[f64], report: &mut IkReport) {
        self.start_report(pose, report);
        let (pose, w6) = match self.prepare(robot, pose) {
            Ok(p) => p,
            Err(msg) => {
                report.status = IkStatus::Error;
                report.message = Some(msg);
                return;
            }
        };
        let (mut status, mut message) = self.solve_tension();
        let coupled = self.settings.is_coupled();
        let mut residual = self.solution.residual_n;
        if coupled {
            // The coupled solve fills every cable only when it converges: nothing of an
            // earlier pose may show in a row that fails (see `CableSolution::invalid`).
            for c in &mut self.cables {
                *c = CableSolution::invalid(self.settings.cable, CableStatus::InvalidInput);
            }
            if status == IkStatus::Ok {
                if let Some((r, msg)) = self.solve_coupled(robot, &w6) {
                    status = IkStatus::Infeasible;
                    message = Some(msg);
                    residual = r;
                } else {
                    residual = self.solution.residual_n;
                }
            }
        } else {
            let model: &dyn SagModel = match &self.settings.surrogate {
                Some(s) => {
                    if let Err(msg) = s.check(robot) {
                        report.status = IkStatus::Error;
                        report.message = Some(msg);
                        return;
                    }
                    s.as_ref()
                }
                None => &self.exact,
            };
            let inputs = SagInputs {
                pose: &pose.to_array(),
                planes: &self.planes,
                chords_m: &self.ik.chord_m,
                tensions_n: &self.solution.tensions_n,
                params: &self.params,
            };
            report.in_domain = model.solve(
                &inputs,
                self.settings.warm_start,
                &mut self.scratch,
                &mut self.cables,
            );
        }
        for (i, c) in self.cables.iter().enumerate() {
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
        self.finish_report(robot, report, status, message, residual);
    }

    fn start_report(&mut self, pose: &[f64], report: &mut IkReport) {
        let mut raw = [f64::NAN; 6];
        for (d, s) in raw.iter_mut().zip(pose) {
            *d = *s;
        }
        report.pose = raw;
        report.tension_method = self.settings.tension.method;
        report.cable_model = self.settings.cable_name();
        report.coupling = self.settings.effective_coupling();
        report.in_domain = None;
        report.message = None;
        report.iterations = 0;
        report.equilibrium_residual = f64::NAN;
        report.cables.clear();
    }

    /// Validates the pose, computes the straight IK, the cable planes and the wrench; returns
    /// the pose and the full external wrench, or the message of an `error` row.
    fn prepare(&mut self, robot: &Robot, pose: &[f64]) -> Result<(Pose, Vector6<f64>), String> {
        let pose = Pose::from_slice(pose)
            .and_then(|p| p.check_for(robot).map(|_| p))
            .map_err(|e| format!("pose: {e}"))?;
        self.ik
            .compute(robot, &pose)
            .map_err(|e| format!("pose: {e}"))?;
        self.planes.clear();
        let up = CablePlane::up(robot.gravity_m_s2());
        for (i, c) in robot.cables().iter().enumerate() {
            let plane = up
                .and_then(|up| CablePlane::with_up(&c.anchor_m, &self.ik.platform_point_m[i], &up));
            match plane {
                Some(p) => self.planes.push(p),
                None => return Err(format!("pose: cable {i} has no cable plane")),
            }
        }
        let w6 = external_wrench(robot, &self.ik.rotation, &self.settings.load);
        reduce_wrench(robot, &w6, &mut self.wrench);
        Ok((pose, w6))
    }

    /// The tension distribution on the straight `A`: the row status and message it gives.
    fn solve_tension(&mut self) -> (IkStatus, Option<String>) {
        let problem = TensionProblem {
            structure: &self.ik.structure,
            wrench: &self.wrench,
            tension_min_n: &self.tmin,
            tension_max_n: &self.tmax,
        };
        if !self.settings.warm_start {
            self.tension.reset_warm_start();
        }
        self.tension.solve(&problem, &mut self.solution);
        if self.solution.status == TensionStatus::Feasible {
            (IkStatus::Ok, None)
        } else {
            (
                IkStatus::Infeasible,
                Some(format!("tension distribution: {}", self.solution.status)),
            )
        }
    }

    /// The coupled solve from the straight solution; `None` when it converged, else the
    /// residual it reached and the message of the `infeasible` row.
    fn solve_coupled(&mut self, robot: &Robot, w6: &Vector6<f64>) -> Option<(f64, String)> {
        let problem = CoupledProblem {
            robot,
            ik: &self.ik,
            planes: &self.planes,
            solvers: self.exact.solvers(),
            w6,
            wrench: &self.wrench,
            tension_min_n: &self.tmin,
            tension_max_n: &self.tmax,
        };
        let out = self.coupled.solve(
            &problem,
            &mut self.tension,
            &mut self.solution,
            &mut self.cables,
        );
        if out.status == CoupledStatus::Converged {
            return None;
        }
        Some((
            out.residual_n,
            format!(
                "coupled sag IK: {} after {} iterations (residual {:.3e} N, tension method {})",
                out.status, out.iterations, out.residual_n, out.tension_status
            ),
        ))
    }

    fn finish_report(
        &self,
        robot: &Robot,
        report: &mut IkReport,
        status: IkStatus,
        message: Option<String>,
        residual: f64,
    ) {
        report
            .cables
            .extend(self.cables.iter().enumerate().map(|(i, c)| CableReport {
                index: i,
                chord_m: self.ik.chord_m[i],
                // The winch command: the model's unstrained length minus the cable's zero
                // offset (`length_offset_m`, SPEC §7.6; true length = command + offset).
                // The only place the offset enters the pipeline: `cable_solutions()` keep
                // the true unstrained lengths.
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
}
