//! [`StreamController`]: the safety policy of the streaming mode (see the module docs of
//! [`crate::stream`]) on top of the pose → joint-commands [`Pipeline`] (any cable model or
//! surrogate).

use crate::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use crate::tension::TensionStatus;
use crate::Robot;

use super::{
    MessageError, PoseLimits, Rejection, StreamAnswer, StreamMessage, StreamReason, StreamSettings,
    StreamStatus, MAX_TIME_S,
};

/// A joint command: one value per cable.
#[derive(Debug, Clone, PartialEq)]
pub struct JointCommand {
    /// Unstrained cable lengths `L0`, m.
    pub length_m: Vec<f64>,
    /// Tensions at the platform end, N.
    pub tension_n: Vec<f64>,
    /// Sag corrections `arc length − chord`, m.
    pub sag_correction_m: Vec<f64>,
}

impl JointCommand {
    /// Zeros for `m` cables.
    pub fn new(m: usize) -> JointCommand {
        JointCommand {
            length_m: vec![0.0; m],
            tension_n: vec![0.0; m],
            sag_correction_m: vec![0.0; m],
        }
    }

    /// Largest `|ΔL0|` between two commands, m (NaN-free inputs assumed).
    pub fn max_length_change_m(&self, other: &JointCommand) -> f64 {
        self.length_m
            .iter()
            .zip(&other.length_m)
            .fold(0.0, |s, (a, b)| s.max((a - b).abs()))
    }

    fn copy_from(&mut self, other: &JointCommand) {
        self.length_m.copy_from_slice(&other.length_m);
        self.tension_n.copy_from_slice(&other.tension_n);
        self.sag_correction_m
            .copy_from_slice(&other.sag_correction_m);
    }
}

/// The pipeline of a stream with its report buffer and the robot it runs on.
struct StreamSolver {
    robot: Robot,
    pipeline: Pipeline,
    report: IkReport,
    tension_min_n: Vec<f64>,
    tension_max_n: Vec<f64>,
}

impl StreamSolver {
    fn new(robot: &Robot, mut settings: PipelineSettings) -> StreamSolver {
        settings.warm_start = true;
        let pipeline = Pipeline::new(robot, settings);
        StreamSolver {
            robot: robot.clone(),
            report: pipeline.empty_report(),
            pipeline,
            tension_min_n: robot.tension_min_n(),
            tension_max_n: robot.tension_max_n(),
        }
    }

    /// Writes the command for `pose` into `out` (sized for the robot's cables) or says why
    /// there is none. The pose has been checked: finite, within the limits, in the motion
    /// pattern.
    fn solve(&mut self, pose: &[f64; 6], out: &mut JointCommand) -> Result<(), Rejection> {
        self.pipeline
            .solve_into(&self.robot, pose, &mut self.report);
        match self.report.status {
            IkStatus::Ok => {}
            IkStatus::Error => return Err(Rejection::InvalidPose),
            IkStatus::Infeasible => {
                let ts = self.pipeline.tension_solution().status;
                if ts != TensionStatus::Feasible {
                    return Err(Rejection::Tension(ts));
                }
                let failed = self
                    .pipeline
                    .cable_solutions()
                    .iter()
                    .enumerate()
                    .find(|(_, c)| !c.status.is_converged());
                return Err(match failed {
                    Some((index, c)) => Rejection::Cable {
                        index,
                        status: c.status,
                    },
                    None => Rejection::Coupled,
                });
            }
        }
        for (i, c) in self.report.cables.iter().enumerate() {
            out.length_m[i] = c.length_m;
            out.tension_n[i] = c.tension_n;
            out.sag_correction_m[i] = c.sag_correction_m;
        }
        Ok(())
    }
}

/// The streaming safety policy: validates each message, solves the pose, limits the cable
/// speed and remembers the last safe command. Pure: no I/O and no clock.
///
/// ```
/// use cdpr::cable::CableModel;
/// use cdpr::pipeline::PipelineSettings;
/// use cdpr::sag::{CoupledSettings, Coupling};
/// use cdpr::stream::{StreamAnswer, StreamController, StreamMessage, StreamSettings, StreamStatus};
///
/// let robot = cdpr::model::builtin("tho8").unwrap();
/// let ik = PipelineSettings {
///     cable: CableModel::Catenary,
///     coupling: Coupling::Decoupled,
///     coupled: CoupledSettings::default(),
///     warm_start: true,
///     ..PipelineSettings::default()
/// };
/// let mut ctl = StreamController::new(&robot, ik, StreamSettings::default());
/// let mut answer = StreamAnswer::with_capacity(8);
/// let msg = StreamMessage { seq: 0, t: 0.0, pose: [0.0, 0.0, 1.0, 0.0, 0.0, 0.0] };
/// ctl.step(&msg, &mut answer);
/// assert_eq!(answer.status, StreamStatus::Ok);
/// assert_eq!(answer.length_m.len(), 8);
/// // Far away 1 ms later: the speed limit (1 m/s) allows 1 mm per cable.
/// let msg = StreamMessage { seq: 1, t: 0.001, pose: [0.5, 0.0, 1.0, 0.0, 0.0, 0.0] };
/// let before = answer.length_m.clone();
/// ctl.step(&msg, &mut answer);
/// assert!(answer.rate_limited);
/// assert!(answer.length_m.iter().zip(&before).all(|(a, b)| (a - b).abs() <= 1e-3 + 1e-12));
/// ```
pub struct StreamController {
    solver: StreamSolver,
    settings: StreamSettings,
    limits: PoseLimits,
    in_pattern: [bool; 6],
    command: JointCommand,
    has_command: bool,
    command_pose: [f64; 6],
    command_t: f64,
    target: JointCommand,
    trial: JointCommand,
    last_t: Option<f64>,
}

impl StreamController {
    /// A controller running the pipeline with `pipeline` settings on `robot`;
    /// `pipeline.warm_start` is forced on (consecutive stream poses are close: the catenary
    /// solves start from the previous solution, and the tension solver always keeps its
    /// simplex basis / QP working set).
    pub fn new(robot: &Robot, pipeline: PipelineSettings, settings: StreamSettings) -> Self {
        let solver = StreamSolver::new(robot, pipeline);
        let robot = &solver.robot;
        let m = robot.cable_count();
        let limits = settings
            .pose_limits
            .unwrap_or_else(|| PoseLimits::for_robot(robot));
        let mut in_pattern = [false; 6];
        for &k in robot.motion().rows() {
            in_pattern[k] = true;
        }
        StreamController {
            solver,
            settings,
            limits,
            in_pattern,
            command: JointCommand::new(m),
            has_command: false,
            command_pose: [0.0; 6],
            command_t: f64::NAN,
            target: JointCommand::new(m),
            trial: JointCommand::new(m),
            last_t: None,
        }
    }

    /// The settings.
    pub fn settings(&self) -> &StreamSettings {
        &self.settings
    }

    /// The pose limits in force.
    pub fn pose_limits(&self) -> &PoseLimits {
        &self.limits
    }

    /// The pipeline.
    pub fn pipeline(&self) -> &Pipeline {
        &self.solver.pipeline
    }

    /// The pipeline's full report of the last pose solved.
    pub fn last_report(&self) -> &IkReport {
        &self.solver.report
    }

    /// The last command sent, if any.
    pub fn command(&self) -> Option<&JointCommand> {
        self.has_command.then_some(&self.command)
    }

    /// The pose of the last command sent (the speed-limited pose when it was limited; after
    /// a blend of two commands, the same blend of their poses).
    pub fn command_pose(&self) -> Option<&[f64; 6]> {
        self.has_command.then_some(&self.command_pose)
    }

    /// Forgets the last command and the stream's clock (a new session).
    pub fn reset(&mut self) {
        self.has_command = false;
        self.last_t = None;
        self.command_t = f64::NAN;
    }

    /// Answers one parsed message into `out` (see the safety policy in [`crate::stream`]).
    pub fn step(&mut self, msg: &StreamMessage, out: &mut StreamAnswer) {
        out.seq = Some(msg.seq);
        out.t = msg.t;
        out.rate_limited = false;
        let t = msg.t;
        if !t.is_finite() || t.abs() > MAX_TIME_S {
            return self.finish(StreamStatus::Error, StreamReason::TimeOutOfRange { t }, out);
        }
        if let Some(previous_t) = self.last_t {
            if t <= previous_t {
                let reason = StreamReason::NonMonotonicTime { t, previous_t };
                return self.finish(StreamStatus::Error, reason, out);
            }
            if t - previous_t > self.settings.max_time_jump_s {
                let reason = StreamReason::TimeJump { t, previous_t };
                return self.finish(StreamStatus::Error, reason, out);
            }
        }
        let pose = &msg.pose;
        if let Some(component) = self.limits.violation(pose) {
            let value = pose[component];
            let reason = StreamReason::PoseOutOfLimits { component, value };
            return self.finish(StreamStatus::Error, reason, out);
        }
        if let Some(component) = (0..6).find(|&k| !self.in_pattern[k] && pose[k] != 0.0) {
            let value = pose[component];
            let reason = StreamReason::NotInMotionPattern { component, value };
            return self.finish(StreamStatus::Error, reason, out);
        }
        self.last_t = Some(t);
        if let Err(r) = self.solve_checked(pose, true) {
            return self.finish(StreamStatus::Infeasible, StreamReason::Pose(r), out);
        }
        if !self.has_command {
            return self.accept_target(pose, t, out);
        }
        let dt = (t - self.command_t).min(self.settings.watchdog_s);
        let allowed = self.settings.max_cable_speed_m_s * dt;
        let needed = self.target.max_length_change_m(&self.command);
        if needed <= allowed {
            return self.accept_target(pose, t, out);
        }
        // Too fast: walk along the straight segment from the commanded pose towards the
        // target; lengths are nearly linear in the pose over one step, so `s = allowed/needed`
        // nearly meets the limit, and a few shrinking retries absorb the curvature.
        out.rate_limited = true;
        let mut s = allowed / needed;
        for _ in 0..self.settings.rate_limit_tries.max(1) {
            let mut p = [0.0; 6];
            for (k, pk) in p.iter_mut().enumerate() {
                let c = self.command_pose[k];
                *pk = c + s * (pose[k] - c);
            }
            if let Err(r) = self.solve_checked(&p, false) {
                let reason = StreamReason::RateLimitedPose(r);
                return self.finish(StreamStatus::Infeasible, reason, out);
            }
            let moved = self.trial.max_length_change_m(&self.command);
            if moved <= allowed {
                self.command.copy_from(&self.trial);
                self.command_pose = p;
                self.command_t = t;
                return self.finish_ok(out);
            }
            s *= 0.98 * allowed / moved;
        }
        // The lengths jump even for a tiny pose step: the tension distribution itself moved
        // (dsa switching LP vertices changes the sag). Blend the two feasible commands
        // (tensions stay within the bounds: they are convex) by the allowed fraction.
        let s = allowed / needed;
        let blend = |c: &mut Vec<f64>, target: &[f64]| {
            for (ci, ti) in c.iter_mut().zip(target) {
                *ci += s * (ti - *ci);
            }
        };
        blend(&mut self.command.length_m, &self.target.length_m);
        blend(&mut self.command.tension_n, &self.target.tension_n);
        blend(
            &mut self.command.sag_correction_m,
            &self.target.sag_correction_m,
        );
        for (k, c) in self.command_pose.iter_mut().enumerate() {
            *c += s * (pose[k] - *c);
        }
        self.command_t = t;
        self.finish_ok(out)
    }

    /// Answers a message the caller could not parse: error status, the last command.
    /// `seq` and `t` are whatever the parser could recover.
    pub fn reject(
        &mut self,
        seq: Option<u64>,
        t: Option<f64>,
        error: MessageError,
        out: &mut StreamAnswer,
    ) {
        out.seq = seq;
        out.t = t.unwrap_or(f64::NAN);
        out.rate_limited = false;
        self.finish(StreamStatus::Error, StreamReason::Message(error), out);
    }

    /// The watchdog answer after `silence_s` seconds without input: status hold, the last
    /// command, no `seq`, `t` of the last accepted message.
    pub fn hold(&mut self, silence_s: f64, out: &mut StreamAnswer) {
        out.seq = None;
        out.t = self.last_t.unwrap_or(f64::NAN);
        out.rate_limited = false;
        self.finish(
            StreamStatus::Hold,
            StreamReason::Watchdog { silence_s },
            out,
        );
    }

    /// Solves `pose` into `target` (or `trial`) and checks the result against the bounds.
    fn solve_checked(&mut self, pose: &[f64; 6], into_target: bool) -> Result<(), Rejection> {
        let out = if into_target {
            &mut self.target
        } else {
            &mut self.trial
        };
        self.solver.solve(pose, out)?;
        let (lo, hi) = (&self.solver.tension_min_n, &self.solver.tension_max_n);
        let tol = self.settings.tension_tolerance_n;
        for i in 0..out.length_m.len() {
            let tau = out.tension_n[i];
            let ok = out.length_m[i].is_finite()
                && out.length_m[i] > 0.0
                && out.sag_correction_m[i].is_finite()
                && tau >= lo[i] - tol
                && tau <= hi[i] + tol;
            if !ok {
                return Err(Rejection::OutOfBounds { index: i });
            }
        }
        Ok(())
    }

    fn accept_target(&mut self, pose: &[f64; 6], t: f64, out: &mut StreamAnswer) {
        self.command.copy_from(&self.target);
        self.has_command = true;
        self.command_pose = *pose;
        self.command_t = t;
        self.finish_ok(out)
    }

    fn finish_ok(&self, out: &mut StreamAnswer) {
        out.status = StreamStatus::Ok;
        out.reason = None;
        self.write_command(out);
    }

    fn finish(&self, status: StreamStatus, reason: StreamReason, out: &mut StreamAnswer) {
        out.status = status;
        out.reason = Some(reason);
        self.write_command(out);
    }

    fn write_command(&self, out: &mut StreamAnswer) {
        out.compute_us = f64::NAN;
        out.length_m.clear();
        out.tension_n.clear();
        out.sag_correction_m.clear();
        if self.has_command {
            out.length_m.extend_from_slice(&self.command.length_m);
            out.tension_n.extend_from_slice(&self.command.tension_n);
            out.sag_correction_m
                .extend_from_slice(&self.command.sag_correction_m);
        }
    }
}
