//! Accuracy simulation (SPEC §3.5, §3.8, §5 `accuracy`): command the winches with the lengths
//! of a [`Compensation`] model, let the "real robot" — the platform hanging from
//! elastic-catenary cables (Irvine's model, the most complete physics here) — respond, and
//! measure the platform's position and orientation error against the desired trajectory.
//!
//! # Commands
//! At each instant the desired pose and the wrench the cables must supply go through
//! [`crate::pipeline::Pipeline`] (the `cdpr ik` pipeline): the chosen tension method on the straight
//! structure matrix, then per cable
//!
//! | [`Compensation`] | `L0` commanded |
//! |---|---|
//! | `none` | the chord `L_s` (no sag, no stretch) |
//! | `trda` | decoupled inextensible catenary, thesis eq. 4.38 (sag, no stretch) |
//! | `elastic-trda` | decoupled elastic catenary (sag and stretch; tensions from straight `A`) |
//! | `coupled` | coupled elastic catenary (SPEC §3.4: catenary end forces in the equilibrium) |
//!
//! `coupled` uses the plant's own physics, so in the quasi-static plant it reproduces the
//! desired pose to the solver tolerance.
//!
//! # Plants
//! - [`SimulationMode::QuasiStatic`]: at every node the platform settles in static
//!   equilibrium with the commanded `L0` ([`crate::sag::sagging_fk`], elastic catenary,
//!   warm-started from the previous node's pose; the commands use the static wrench). The
//!   error is due to the cable model alone.
//! - [`SimulationMode::Dynamic`]: closed loop. The platform is a rigid body
//!   ([`crate::dynamics::RigidBody::rk4_step`], full Newton–Euler with the payload's mass);
//!   the cables are quasi-static elastic catenaries whose unstrained lengths are what the
//!   winches have paid out (per-cable given-length solve at the current platform points,
//!   warm-started; a slack cable pulls nothing). Each winch is driven by its joint controller
//!   ([`crate::control::WinchState::step`]) tracking the commanded `L0` along the trajectory
//!   (commands with the inverse-dynamics wrench `M v̇ + C v − w`), with the planned anchor-end
//!   tension as feed-forward, while the actual anchor-end tension loads the drum. See
//!   [`dynamic`](self#dynamic-integration) below.
//!
//! # Dynamic integration
//! Fixed step `Δt` = [`SimulationSettings::step_s`] (default 1 ms), equal to the control
//! period. The commands are planned first on the grid `t_j = j Δt` (reference speed and
//! acceleration by central differences of `L0`). Each step: (1) every winch controller
//! computes its torque from its state, the reference at `t_j` and the feed-forward, and the
//! winch advances with the actual cable tension at `t_j` (zero-order hold); (2) the platform
//! advances by one RK4 step with the cable lengths interpolated linearly between the winch
//! positions at `t_j` and `t_{j+1}` (its first stage is the wrench the step before ended
//! with, [`crate::dynamics::RigidBody::rk4_step_from`]: 4 cable wrenches per step, each
//! cable solved by Newton from the prediction of its previous solve,
//! [`crate::cable::CableSolver::solve_length_forces`]). The run starts at rest in the plant's static equilibrium
//! under the first commands (the winches at their home angle 0). Where the planned
//! feed-forward tension differs from the plant's (every model but `coupled`), each position
//! loop gives way by `(τ − τ_ff) r_d / (N k_p)` of cable: a small start-up transient and a
//! persistent part of the dynamic error (~10 µm on tho8), besides the winches' stiction band
//! `f_c r_d / (N k_p)`. Node states are interpolated
//! between the grid points around each node time (linear in position, slerp in orientation:
//! an `O(a Δt²)` error, ~1e-7 m at 1 m/s² and 1 ms). Everything is sequential with fixed
//! order: the same inputs give bit-identical output.
//!
//! # Measured (SPEC §5 `accuracy`)
//! Max position error in mm (quasi-static / dynamic), `qpa` with `τ_ref = τ_min`, trapezoidal
//! 0.5 m/s, 1 m/s², 126 nodes; tho8 circle Ø 2 m at (0, 0, 1) and line (−1, −0.5, 0.8) →
//! (1, 0.5, 1.4); large16 circle Ø 5 m at (0, 0, 2) tilted 5° and line (−4, −2, 1.5) →
//! (4, 2, 3.5); platform 80 kg plus the payload:
//!
//! | robot, path, payload | none | trda | elastic-trda | coupled |
//! |---|---|---|---|---|
//! | tho8 circle, 0 kg | 0.53 / 0.53 | 0.52 / 0.53 | 0.011 / 0.020 | 0 / 0.010 |
//! | tho8 circle, 50 kg | 0.79 / 0.82 | 0.84 / 0.85 | 0.008 / 0.018 | 0 / 0.010 |
//! | tho8 line, 0 kg | 0.56 / 0.61 | 0.56 / 0.57 | 0.012 / 0.037 | 0 / 0.036 |
//! | large16 circle, 0 kg | 7.5 / 7.3 | 3.0 / 3.1 | 1.26 / 1.26 | 0 / 0.060 |
//! | large16 circle, 50 kg | 2.2 / 2.1 | 3.5 / 3.5 | 0.39 / 0.44 | 0 / 0.023 |
//! | large16 line, 0 kg | 18.3 / 20.2 | 3.8 / 4.0 | 2.0 / 2.9 | 0 / 0.58 |
//!
//! On tho8 the sag (which lifts the platform: a sagging cable spans less than its length)
//! and the stretch (which lowers it) nearly cancel, so the inextensible TRDA alone does not
//! help; the elastic catenary does. The dynamic error of `coupled` is the response of the
//! lightly damped cable–platform modes to the trapezoidal profile's acceleration steps
//! (large16 line: 0.58 mm; with `quintic` timing 0.0004 mm).
//!
//! # Errors reported
//! Position error `|r_actual − r_desired|` (m) and orientation error, the angle of
//! `R_desiredᵀ R_actual` (rad), per node; max and RMS over the nodes whose status is `ok`.

mod command;
mod dynamic;
mod quasi_static;

pub use command::Command;

use serde::Serialize;

use crate::pipeline::IkStatus;
use crate::sag::SagFkSettings;
use crate::statics::Load;
use crate::tension::TensionSettings;
use crate::trajectory::{TimedPath, Trajectory};
use crate::{Pose, Robot, TrajectoryError};

crate::named_enum! {
    /// Which cable model computes the commanded lengths (`--compensation`).
    pub enum Compensation: "compensation" {
        /// Chord lengths: no sag compensation.
        None = "none",
        /// Decoupled inextensible catenary (the thesis's TRDA).
        Trda = "trda",
        /// Decoupled elastic catenary.
        ElasticTrda = "elastic-trda",
        /// Coupled elastic catenary (catenary end forces in the platform equilibrium).
        Coupled = "coupled",
    }
}

crate::named_enum! {
    /// Quasi-static or dynamic plant.
    pub enum SimulationMode: "simulation mode" {
        /// Static equilibrium at every node.
        QuasiStatic = "quasi-static",
        /// Closed-loop rigid-body dynamics with winch controllers.
        Dynamic = "dynamic",
    }
}

/// Settings of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSettings {
    /// The command model. Default: [`Compensation::Trda`] (the thesis).
    pub compensation: Compensation,
    /// Tension method of the commands. Default: `qpa`, `τ_ref = τ_min`.
    pub tension: TensionSettings,
    /// Payload (a point mass at `O_p`, also in the dynamics) and extra wrench. Default: none.
    pub load: Load,
    /// Plant. Default: [`SimulationMode::Dynamic`].
    pub mode: SimulationMode,
    /// Integration step and control period of the dynamic plant, s (> 0, at most
    /// [`crate::control::max_control_period_s`] of the robot's winch). Default 1e-3: the
    /// winch loop (`J/k_d` = 4 ms, `√(J/k_p)` = 8 ms for the default winch) and the
    /// cable–platform modes (~30 Hz for the built-ins) are resolved, and a 13 s circle takes
    /// 13 000 steps.
    pub step_s: f64,
    /// Settings of the sagging forward kinematics (quasi-static plant, initial equilibrium).
    pub fk: SagFkSettings,
    /// An ICSPA/CSPA surrogate replacing the per-cable solve of a decoupled compensation
    /// (`--compensation icspa:FILE|cspa:FILE` = `trda` with the surrogate). Default: none.
    pub surrogate: Option<std::sync::Arc<dyn crate::cable::SagModel>>,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            compensation: Compensation::Trda,
            tension: TensionSettings::default(),
            load: Load::default(),
            mode: SimulationMode::Dynamic,
            step_s: 1e-3,
            fk: SagFkSettings::default(),
            surrogate: None,
        }
    }
}

/// Per-node outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeStatus {
    /// Commands computed, plant solved.
    Ok,
    /// The compensation model gave no valid command (infeasible tensions or cable failure).
    CommandFailed,
    /// The plant has no equilibrium (quasi-static) or the integration failed (dynamic).
    PlantFailed,
}

/// One node of a simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationNode {
    /// Node index.
    pub node: usize,
    /// Time, s.
    pub time_s: f64,
    /// Status.
    pub status: NodeStatus,
    /// Why the status is not `ok`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// Desired pose `[x, y, z, rx, ry, rz]`.
    pub desired: [f64; 6],
    /// Actual pose of the plant.
    pub actual: [f64; 6],
    /// `|r_actual − r_desired|`, m.
    pub position_error_m: f64,
    /// Angle of `R_desiredᵀ R_actual`, rad.
    pub orientation_error_rad: f64,
    /// Commanded unstrained lengths, m.
    pub commanded_length_m: Vec<f64>,
    /// Unstrained lengths actually paid out, m (= commanded in the quasi-static plant).
    pub actual_length_m: Vec<f64>,
    /// Planned tensions of the command model (platform end), N.
    pub planned_tension_n: Vec<f64>,
    /// Plant tensions at the platform end, N.
    pub tension_n: Vec<f64>,
}

/// Max and RMS errors over the `ok` nodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorSummary {
    /// Number of nodes.
    pub nodes: usize,
    /// Nodes whose status is not `ok`.
    pub failed_nodes: usize,
    /// Largest position error, m (NaN if no node is `ok`).
    pub max_position_error_m: f64,
    /// RMS position error, m.
    pub rms_position_error_m: f64,
    /// Largest orientation error, rad.
    pub max_orientation_error_rad: f64,
    /// RMS orientation error, rad.
    pub rms_orientation_error_rad: f64,
}

impl ErrorSummary {
    /// The summary of `nodes`.
    pub fn of(nodes: &[SimulationNode]) -> ErrorSummary {
        let ok: Vec<&SimulationNode> = nodes
            .iter()
            .filter(|n| n.status == NodeStatus::Ok)
            .collect();
        let k = ok.len() as f64;
        let stats = |f: fn(&SimulationNode) -> f64| {
            if ok.is_empty() {
                return (f64::NAN, f64::NAN);
            }
            let max = ok.iter().map(|n| f(n)).fold(0.0, f64::max);
            let rms = (ok.iter().map(|n| f(n) * f(n)).sum::<f64>() / k).sqrt();
            (max, rms)
        };
        let (max_p, rms_p) = stats(|n| n.position_error_m);
        let (max_o, rms_o) = stats(|n| n.orientation_error_rad);
        ErrorSummary {
            nodes: nodes.len(),
            failed_nodes: nodes.len() - ok.len(),
            max_position_error_m: max_p,
            rms_position_error_m: rms_p,
            max_orientation_error_rad: max_o,
            rms_orientation_error_rad: rms_o,
        }
    }
}

/// A whole simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationReport {
    /// Compensation name.
    pub compensation: &'static str,
    /// `quasi-static` or `dynamic`.
    pub mode: &'static str,
    /// Tension method name.
    pub tension_method: crate::tension::TensionMethod,
    /// Integration steps taken (0 for quasi-static).
    pub steps: usize,
    /// Integration step, s (dynamic).
    pub step_s: f64,
    /// Largest equilibrium residual of the quasi-static plant, N (`None` for dynamic).
    pub max_plant_residual_n: Option<f64>,
    /// One entry per node.
    pub nodes: Vec<SimulationNode>,
    /// Errors.
    pub summary: ErrorSummary,
}

/// Runs the simulation of `settings.mode` along `path`, reporting at the samples of `nodes`
/// (a sampling of the same `path`, e.g. `path.sample(Sampling::Nodes(126))`; nodes after
/// the end time `T` see the end pose held at rest). Errors: a non-positive step, a step
/// too long for the winch loop (dynamic plant), or nodes before 0 or out of time order.
pub fn simulate(
    robot: &Robot,
    path: &TimedPath,
    nodes: &Trajectory,
    settings: &SimulationSettings,
) -> Result<SimulationReport, TrajectoryError> {
    let invalid = |name: &str, reason: String| TrajectoryError::InvalidParameter {
        name: name.into(),
        reason,
    };
    if !(settings.step_s.is_finite() && settings.step_s > 0.0) {
        return Err(invalid(
            "step_s",
            format!("must be positive, got {}", settings.step_s),
        ));
    }
    let max_step = crate::control::max_control_period_s(robot.winch());
    if settings.mode == SimulationMode::Dynamic && settings.step_s > max_step {
        return Err(invalid(
            "step_s",
            format!(
                "{} s does not resolve the winch position loop of robot `{}` \
                 (min(J/k_d, √(J/k_p)) = {max_step:.3e} s); use a step of at most {max_step:.3e} s",
                settings.step_s,
                robot.name()
            ),
        ));
    }
    let mut last = 0.0;
    for (k, s) in nodes.samples.iter().enumerate() {
        let t = s.time_s;
        if !(t.is_finite() && t >= last) {
            return Err(invalid(
                "nodes",
                format!("node {k} at t = {t} s is before t = 0 or out of time order"),
            ));
        }
        last = t;
    }
    let steps = (last / settings.step_s - 1e-9).ceil().max(0.0);
    if settings.mode == SimulationMode::Dynamic && steps > crate::trajectory::MAX_SAMPLES as f64 {
        return Err(invalid(
            "step_s",
            format!("{} s steps over {last} s is too many", settings.step_s),
        ));
    }
    let mut report = match settings.mode {
        SimulationMode::QuasiStatic => quasi_static::run(robot, nodes, settings),
        SimulationMode::Dynamic => dynamic::run(robot, path, nodes, settings, steps as usize),
    };
    report.summary = ErrorSummary::of(&report.nodes);
    Ok(report)
}

/// Position and orientation error of `actual` against `desired`: `(m, rad)`.
pub fn pose_error(desired: &Pose, actual: &Pose) -> (f64, f64) {
    let dp = (actual.position_m - desired.position_m).norm();
    let rot = desired.rotation().inverse() * actual.rotation();
    (dp, rot.angle())
}

fn empty_report(settings: &SimulationSettings, nodes: Vec<SimulationNode>) -> SimulationReport {
    SimulationReport {
        compensation: settings.compensation.name(),
        mode: settings.mode.name(),
        tension_method: settings.tension.method,
        steps: 0,
        step_s: settings.step_s,
        max_plant_residual_n: None,
        summary: ErrorSummary::of(&nodes),
        nodes,
    }
}

fn command_status(c: &Command) -> (NodeStatus, Option<String>) {
    if c.status == IkStatus::Ok {
        (NodeStatus::Ok, None)
    } else {
        (
            NodeStatus::CommandFailed,
            Some(c.message.clone().unwrap_or_else(|| "command failed".into())),
        )
    }
}
