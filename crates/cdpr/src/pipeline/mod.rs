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
//!
//! **Guide pulleys** (SPEC §7.3). The straight IK starts each free span at its pulley's
//! tangent point (`A` from the tangent points, chords = free spans). A cable over a pulley is
//! then solved over it with the exact physics ([`crate::cable::pulley::solve_tension`]: a
//! sagging span leaves the pulley along the pulley's tangent, so its start moves with the
//! sag; decoupled and coupled alike), and its force acts along that span; `tension_max_n`
//! bounds the larger of its platform-end and span anchor-end tensions (the winch's, constant
//! round the frictionless pulley) as for a cable without a pulley. A surrogate
//! predicts the sag of the straight free span and the straight wrap `r β` is added. Robots
//! without pulleys take exactly the code paths (and give the bits) they took before.

mod report;

pub use report::{CableReport, IkReport, IkStatus};

use std::sync::Arc;

use nalgebra::{Vector3, Vector6};

use crate::cable::pulley::{PulleyBatch, PulleyInputs, PulleySolution};
use crate::cable::{
    CableModel, CableParams, CablePlane, CableSolution, CableStatus, ExactSag, SagInputs, SagModel,
    SagScratch, ZERO_TENSION_REASON,
};
use crate::sag::{
    equilibrium_residual, larger_end_excess, CoupledProblem, CoupledSettings, CoupledSolver,
    CoupledStatus, Coupling,
};
use crate::statics::{external_wrench, reduce_wrench, Load};
use crate::tension::{
    TensionProblem, TensionSettings, TensionSolution, TensionSolver, TensionStatus,
};
use crate::{Pose, Robot, StraightIk};

/// Rounds of [`Pipeline::bound_larger_ends`]: an inextensible catenary needs one (its
/// anchor-end excess `−w z_m` does not depend on the tension), an elastic one two (the excess
/// moves by ~1e-5 N per newton of tension change).
const LARGER_END_ROUNDS: usize = 4;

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
    /// the previous simplex basis / QP working set (trajectories: fewer iterations); the
    /// coupled solve from the last converged poses extrapolated to this one
    /// ([`CoupledSolver::solve_warm`]: one Newton step and no straight-cable tension solve
    /// per pose along a smooth trajectory; dsa may then follow another of the coupled
    /// problem's fixed points than a cold start picks, see `docs/performance.md`). Off by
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
    /// Platform-end upper bounds tightened by the anchor-end excess.
    upper: Vec<f64>,
    exact: ExactSag,
    params: Vec<CableParams>,
    scratch: SagScratch,
    planes: Vec<CablePlane>,
    cables: Vec<CableSolution>,
    forces: Vec<Vector3<f64>>,
    coupled: CoupledSolver,
    /// Per cable over a pulley: the last solution (warm starts).
    pulleys: Vec<Option<PulleySolution>>,
    /// The lockstep scratch of the decoupled solves over the pulleys.
    pulley_batch: PulleyBatch,
    /// Per cable: the arc on its pulley at this pose, m.
    wrap: Vec<f64>,
    /// Per cable: whether it runs over a pulley.
    over_pulley: Vec<bool>,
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
            coupled: CoupledSolver::new(robot, settings.coupled)
                .with_warm_start(settings.warm_start),
            ik: StraightIk::new(robot),
            solution: TensionSolution::new(m),
            wrench: vec![0.0; n],
            tmin: robot.tension_min_n(),
            tmax: robot.tension_max_n(),
            upper: robot.tension_max_n(),
            // Before the first pose a warm start has no previous solution: every cable starts
            // from a converged unit cable (a warm start that fails falls back to the cold one).
            cables: vec![exact.solvers()[0].forward(1.0, 0.0, 1.0); m],
            exact,
            params,
            scratch,
            planes: Vec::with_capacity(m),
            forces: vec![Vector3::zeros(); m],
            pulleys: vec![None; m],
            pulley_batch: PulleyBatch::default(),
            wrap: vec![0.0; m],
            over_pulley: robot.cables().iter().map(|c| c.pulley.is_some()).collect(),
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

    /// Cable `i`'s solution over its guide pulley at the last pose (exact models; `None` for a
    /// cable without a pulley, or under a surrogate, which has no pulley physics).
    pub fn pulley_solution(&self, i: usize) -> Option<&PulleySolution> {
        if !self.over_pulley.get(i).copied().unwrap_or(false) || self.settings.surrogate.is_some() {
            return None;
        }
        if self.settings.is_coupled() {
            self.coupled.pulley_solution(i)
        } else {
            self.pulleys[i].as_ref()
        }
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
        report.pulleys = robot.has_pulleys();
        let (pose, w6) = match self.prepare(robot, pose) {
            Ok(p) => p,
            Err(msg) => {
                report.status = IkStatus::Error;
                report.message = Some(msg);
                return;
            }
        };
        let coupled = self.settings.is_coupled();
        // Along a trajectory the coupled solve starts from the previous pose and needs no
        // straight-cable tensions; when that fails, the pose is solved cold below.
        let warm_done = coupled && self.solve_coupled_warm(robot, &w6);
        let (mut status, mut message) = if warm_done {
            (IkStatus::Ok, None)
        } else {
            self.solve_tension()
        };
        if status == IkStatus::Ok {
            if let Some(msg) = self.zero_tension() {
                status = IkStatus::Infeasible;
                message = Some(msg);
            }
        }
        let mut residual = self.solution.residual_n;
        if coupled && !warm_done {
            // The coupled solve writes every cable of this pose (the straight tensions'
            // catenaries when it does not converge): nothing of an earlier pose shows. It
            // also runs when the straight problem is infeasible: sag may make the pose
            // feasible (it then starts from mid-range tensions).
            match self.solve_coupled(robot, &w6) {
                None => {
                    (status, message) = (IkStatus::Ok, None);
                    residual = self.solution.residual_n;
                    // SPEC §7.1 on the coupled tensions too.
                    if let Some(msg) = self.zero_tension() {
                        (status, message) = (IkStatus::Infeasible, Some(msg));
                    }
                }
                Some((r, msg)) => {
                    if status == IkStatus::Ok {
                        (status, message) = (IkStatus::Infeasible, Some(msg));
                    }
                    residual = r;
                }
            }
        }
        if coupled {
            for i in 0..robot.cable_count() {
                if let Some(p) = self.coupled.pulley_solution(i) {
                    self.planes[i] = p.plane;
                    self.wrap[i] = p.wrap_m;
                }
            }
        } else if self.settings.surrogate.is_none() && robot.has_pulleys() {
            self.solve_over_pulleys(robot);
            if status == IkStatus::Ok {
                if let Some(msg) = self.bound_larger_ends(robot, &pose) {
                    (status, message) = (IkStatus::Infeasible, Some(msg));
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
            if robot.has_pulleys() {
                // A surrogate's sag is for the straight free span; the straight wrap adds.
                for (c, w) in self.cables.iter_mut().zip(&self.ik.wrap_m) {
                    c.length_m += w;
                    c.arc_length_m += w;
                }
            }
            if status == IkStatus::Ok && self.settings.surrogate.is_none() {
                if let Some(msg) = self.bound_larger_ends(robot, &pose) {
                    (status, message) = (IkStatus::Infeasible, Some(msg));
                }
            }
        }
        for (i, c) in self.cables.iter().enumerate() {
            // The coupled solve computed its residual with its own forces.
            if !coupled {
                self.forces[i] = match c.status {
                    CableStatus::Converged => self.planes[i].force_on_platform(c.h_n, c.v_n),
                    _ => Vector3::from_element(f64::NAN),
                };
            }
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
        for i in 0..robot.cable_count() {
            // The free span's plane: from the anchor, or from the straight tangent point on
            // the cable's pulley.
            let start = &self.ik.span_start_m[i];
            let plane =
                up.and_then(|up| CablePlane::with_up(start, &self.ik.platform_point_m[i], &up));
            match plane {
                Some(p) => self.planes.push(p),
                None => return Err(format!("pose: cable {i} has no cable plane")),
            }
        }
        self.wrap.copy_from_slice(&self.ik.wrap_m);
        let w6 = external_wrench(robot, &self.ik.rotation, &self.settings.load);
        reduce_wrench(robot, &w6, &mut self.wrench);
        Ok((pose, w6))
    }

    /// Decoupled per-cable solves on a robot with pulleys, exact physics: the cables over
    /// pulleys by [`crate::cable::pulley::solve_tension`], their Newton steps in lockstep
    /// ([`PulleyBatch`]; a free span's plane replaces the straight one), the others as
    /// without pulleys.
    fn solve_over_pulleys(&mut self, robot: &Robot) {
        let warm = self.settings.warm_start;
        let inputs = PulleyInputs {
            cables: robot.cables(),
            solvers: self.exact.solvers(),
            up: CablePlane::up(robot.gravity_m_s2()).unwrap_or_else(Vector3::z),
            points_m: &self.ik.platform_point_m,
            geometries: &self.ik.pulley_geometry,
            tensions_n: &self.solution.tensions_n,
        };
        self.pulley_batch
            .solve_tension(&inputs, warm, &mut self.pulleys);
        for (i, solver) in self.exact.solvers().iter().enumerate() {
            if !self.over_pulley[i] {
                let tau = self.solution.tensions_n[i];
                let (x, z) = (self.planes[i].x_m, self.planes[i].z_m);
                let prev = &self.cables[i];
                self.cables[i] = if warm && prev.status.is_converged() {
                    solver.solve_tension_warm(x, z, tau, &prev.state())
                } else {
                    solver.solve_tension(x, z, tau)
                };
                continue;
            }
            let Some(s) = &self.pulleys[i] else {
                continue;
            };
            if s.status.is_converged() {
                self.planes[i] = s.plane;
                self.wrap[i] = s.wrap_m;
            }
            self.cables[i] = s.cable();
        }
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

    /// SPEC §7.1 (robots with `tension_min_n = 0`): a cable at exactly 0 N is fine for
    /// straight and elastic cables (slack, as long as its chord); a sagging one (exact or
    /// surrogate) cannot hang at 0 N. The message of the row for the first such cable, said
    /// once here for the decoupled, coupled and surrogate paths alike.
    fn zero_tension(&self) -> Option<String> {
        let model: &dyn SagModel = match &self.settings.surrogate {
            Some(s) => s.as_ref(),
            None => &self.exact,
        };
        let tensions = &self.solution.tensions_n;
        let i =
            (0..tensions.len()).find(|&i| tensions[i] <= 0.0 && !model.holds_zero_tension(i))?;
        Some(format!(
            "cable {i}: {} model: {ZERO_TENSION_REASON}",
            model.name()
        ))
    }

    /// Decoupled sag: `tension_max_n` bounds the larger end tension
    /// ([`larger_end_excess`]). Where a cable's anchor end exceeds it, that cable's
    /// platform-end bound is lowered by the excess and the tensions (same objective) and
    /// cables are solved again — a few rounds, as an elastic catenary's excess depends
    /// weakly on its tension; a pose within the bound is left as it is. The message of the
    /// `infeasible` row when no distribution within the tightened bounds exists. Over a
    /// pulley the anchor end is the free span's at the tangent point (the wrap and the winch
    /// carry that tension); such a robot's cables are solved again by
    /// [`Pipeline::solve_over_pulleys`].
    fn bound_larger_ends(&mut self, robot: &Robot, pose: &Pose) -> Option<String> {
        for _ in 0..LARGER_END_ROUNDS {
            let (i, top) = larger_end_excess(
                &self.tmin,
                &self.tmax,
                &self.solution.tensions_n,
                &self.cables,
                &mut self.upper,
            )?;
            let problem = TensionProblem {
                structure: &self.ik.structure,
                wrench: &self.wrench,
                tension_min_n: &self.tmin,
                tension_max_n: &self.upper,
            };
            let refs = (self.tmin.as_slice(), self.tmax.as_slice());
            self.tension
                .solve_with_reference(&problem, refs, &mut self.solution);
            if self.solution.status != TensionStatus::Feasible {
                return Some(format!(
                    "tension distribution: {} with the larger end tensions within \
                     tension_max_n (cable {i}: {top:.6e} N > {:.6e} N at the straight solution)",
                    self.solution.status, self.tmax[i]
                ));
            }
            if robot.has_pulleys() {
                self.solve_over_pulleys(robot);
                continue;
            }
            let inputs = SagInputs {
                pose: &pose.to_array(),
                planes: &self.planes,
                chords_m: &self.ik.chord_m,
                tensions_n: &self.solution.tensions_n,
                params: &self.params,
            };
            let warm = self.settings.warm_start;
            self.exact
                .solve(&inputs, warm, &mut self.scratch, &mut self.cables);
        }
        let (i, top) = larger_end_excess(
            &self.tmin,
            &self.tmax,
            &self.solution.tensions_n,
            &self.cables,
            &mut self.upper,
        )?;
        Some(format!(
            "cable {i}: larger end tension {top:.6e} N exceeds tension_max_n {:.6e} N",
            self.tmax[i]
        ))
    }

    /// The warm-started coupled solve ([`CoupledSolver::solve_warm`]); whether it converged
    /// (then `solution` and `cables` hold the pose's coupled result).
    fn solve_coupled_warm(&mut self, robot: &Robot, w6: &Vector6<f64>) -> bool {
        if !self.coupled.has_warm_start() {
            return false;
        }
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
        let settings = self.tension.settings();
        (self.coupled)
            .solve_warm(&problem, settings, &mut self.solution, &mut self.cables)
            .is_some()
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
        let pulleys = report.pulleys;
        report
            .cables
            .extend(self.cables.iter().enumerate().map(|(i, c)| CableReport {
                index: i,
                // Over a pulley: the span actually solved (a sagging span starts where its
                // tangent meets the pulley's, not at the straight tangent point).
                chord_m: if self.over_pulley[i] && c.status.is_converged() {
                    c.chord_m
                } else {
                    self.ik.chord_m[i]
                },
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
                wrap_m: pulleys.then_some(self.wrap[i]),
            }));
        report.status = status;
        report.message = message;
        report.equilibrium_residual = residual;
        report.iterations = self.solution.iterations;
    }
}
