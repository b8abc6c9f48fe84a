//! Inverse dynamics along a trajectory (SPEC §3.8): at every sample the wrench the cables must
//! supply, `A τ = M v̇ + C v − w` ([`crate::dynamics`]), the tensions by the chosen method
//! and the joint commands from the [`Pipeline`] (any cable model, decoupled or coupled, or a
//! surrogate; warm-started from the previous sample), the cable speeds and the winch angles.
//!
//! # Sign
//! The tension problem is `A τ + w' = 0`; the wrench the pipeline balances is therefore
//! `w' = w − (M v̇ + C v)` (external wrench minus momentum rate), restricted to the pattern's
//! rows. At rest this is the static problem of `ik`.
//!
//! # Winch angles
//! Drum angle `θ_d = (L0 − L0_home) / r_d` (positive = cable paid out), motor angle
//! `θ_m = N θ_d`, with `r_d`, `N` from the robot's [`crate::model::Winch`] and `L0_home` the
//! lengths at the first sample unless given. The motor speed and acceleration are
//! `N l̇ / r_d` and `N l̈ / r_d` with `l̇`, `l̈` the chord rates below — exact for straight
//! cables; for the other models the rate of change of `L0 − L_s` (sag correction, stretch) is
//! not included (differentiate `length_m` between samples where it matters).
//! [`DynamicsNode::winch_reference`] packs them for the joint controller.
//!
//! # Cable speed and acceleration
//! With `p_i = r + R b_i`, `ṗ = ṙ + ω × R b_i`, `p̈ = r̈ + ω̇ × R b_i + ω × (ω × R b_i)`:
//! `l̇_i = −u_i · ṗ` (= `(J v)_i`, `J = −Aᵀ`) and `l̈_i = (|ṗ|² − (u_i·ṗ)²)/L_s,i − u_i · p̈`.

use nalgebra::{Vector3, Vector6};

use crate::control::WinchReference;
use crate::dynamics::RigidBody;
use crate::model::Winch;
use crate::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use crate::sag::Coupling;
use crate::tension::{TensionMethod, TensionStatus};
use crate::trajectory::Trajectory;
use crate::{Robot, TrajectoryError};

/// Settings of [`InverseDynamics`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct InverseDynamicsSettings {
    /// The pose → joint-commands pipeline: tension method and reference (default `qpa`
    /// with `τ_ref = τ_min`), cable model and coupling (default straight), surrogate, and
    /// the load — payload (its mass also enters `M`) and extra wrench (default none).
    /// `warm_start` is forced on: consecutive samples start from the previous one.
    pub pipeline: PipelineSettings,
    /// `L0_home` per cable for the winch angles, m. Default `None`: the first sample's lengths.
    pub home_length_m: Option<Vec<f64>>,
}

/// One sample's inverse dynamics.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicsNode {
    /// Time, s.
    pub time_s: f64,
    /// The pose, `[x, y, z, rx, ry, rz]`.
    pub pose: [f64; 6],
    /// `ok`, `infeasible` (tensions or cable model) or `error` (invalid pose).
    pub status: IkStatus,
    /// Tension solver status (`None` on `error`).
    pub tension_status: Option<TensionStatus>,
    /// Why the status is not `ok`.
    pub message: Option<String>,
    /// Wrench the cables must supply, `M v̇ + C v − w`, all six components at `O_p` in B.
    pub cable_wrench: Vector6<f64>,
    /// The inertial part `M v̇ + C v`.
    pub momentum_rate: Vector6<f64>,
    /// Equilibrium residual `‖A τ + w − (M v̇ + C v)‖` on the pattern's rows, N.
    pub residual_n: f64,
    /// Tensions τ at the platform end, N.
    pub tensions_n: Vec<f64>,
    /// Chords `L_s`, m.
    pub chord_m: Vec<f64>,
    /// Unstrained lengths `L0` from the cable model, m (NaN where it failed).
    pub length_m: Vec<f64>,
    /// Chord rates `l̇ = J v`, m/s.
    pub chord_speed_m_s: Vec<f64>,
    /// Chord accelerations `l̈`, m/s².
    pub chord_accel_m_s2: Vec<f64>,
    /// Drum angles `(L0 − L0_home)/r_d`, rad.
    pub drum_angle_rad: Vec<f64>,
    /// Motor angles `N (L0 − L0_home)/r_d`, rad.
    pub motor_angle_rad: Vec<f64>,
    /// Motor speeds `N l̇ / r_d`, rad/s.
    pub motor_speed_rad_s: Vec<f64>,
    /// Motor accelerations `N l̈ / r_d`, rad/s².
    pub motor_accel_rad_s2: Vec<f64>,
}

impl DynamicsNode {
    /// The joint-controller reference of cable `i` at this sample (motor angle, speed and
    /// acceleration), e.g. for [`crate::control::WinchState::step`] with `tensions_n[i]` as
    /// the feed-forward tension.
    pub fn winch_reference(&self, i: usize) -> WinchReference {
        WinchReference {
            angle_rad: self.motor_angle_rad[i],
            velocity_rad_s: self.motor_speed_rad_s[i],
            acceleration_rad_s2: self.motor_accel_rad_s2[i],
        }
    }
}

/// Inverse dynamics of a whole trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicsReport {
    /// Tension method.
    pub tension_method: TensionMethod,
    /// Cable model name (the surrogate's with one).
    pub cable_model: &'static str,
    /// The coupling actually used (see [`PipelineSettings::is_coupled`]).
    pub coupling: Coupling,
    /// One entry per sample.
    pub nodes: Vec<DynamicsNode>,
    /// `L0_home` used for the winch angles, m.
    pub home_length_m: Vec<f64>,
    /// Continuity: `max_k max_i |τ_i(k+1) − τ_i(k)|` over consecutive samples that are both
    /// `ok`, N (0 with fewer than two such samples).
    pub max_tension_step_n: f64,
    /// The same per cable, N.
    pub max_tension_step_per_cable_n: Vec<f64>,
    /// Samples whose status is not `ok`.
    pub failed_nodes: usize,
}

/// Reusable inverse dynamics for one robot (owns the rigid body and the [`Pipeline`] with its
/// warm starts). One per thread.
pub struct InverseDynamics {
    home_length_m: Option<Vec<f64>>,
    body: RigidBody,
    winch: Winch,
    pipeline: Pipeline,
    report: IkReport,
}

impl InverseDynamics {
    /// Inverse dynamics for `robot`. Errors: `home_length_m` given with a count other than
    /// the number of cables, or with a non-finite value.
    pub fn new(
        robot: &Robot,
        settings: InverseDynamicsSettings,
    ) -> Result<InverseDynamics, TrajectoryError> {
        let m = robot.cable_count();
        if let Some(home) = &settings.home_length_m {
            let reason = if home.len() != m {
                Some(format!(
                    "expected {m} values (one per cable), got {}",
                    home.len()
                ))
            } else {
                home.iter()
                    .find(|x| !x.is_finite())
                    .map(|x| format!("not a finite number ({x})"))
            };
            if let Some(reason) = reason {
                return Err(TrajectoryError::InvalidParameter {
                    name: "home_length_m".into(),
                    reason,
                });
            }
        }
        let mut pipeline_settings = settings.pipeline;
        // Sequential use along a trajectory: warm starts are deterministic and faster.
        pipeline_settings.warm_start = true;
        let pipeline = Pipeline::new(robot, pipeline_settings);
        Ok(InverseDynamics {
            body: RigidBody::for_robot(robot, &pipeline.settings().load),
            winch: *robot.winch(),
            report: pipeline.empty_report(),
            pipeline,
            home_length_m: settings.home_length_m,
        })
    }

    /// Runs the pipeline over every sample of `trajectory`, in order.
    pub fn solve(&mut self, robot: &Robot, trajectory: &Trajectory) -> DynamicsReport {
        let m = robot.cable_count();
        let mut nodes: Vec<DynamicsNode> = trajectory
            .samples
            .iter()
            .map(|s| self.node(robot, s))
            .collect();
        let home = match &self.home_length_m {
            Some(h) => h.clone(),
            None => nodes
                .first()
                .map(|n| n.length_m.clone())
                .unwrap_or_else(|| vec![f64::NAN; m]),
        };
        let (r, gear) = (self.winch.drum_radius_m, self.winch.gear_ratio);
        for node in &mut nodes {
            node.drum_angle_rad = (0..m).map(|i| (node.length_m[i] - home[i]) / r).collect();
            node.motor_angle_rad = node.drum_angle_rad.iter().map(|d| gear * d).collect();
        }
        let mut per_cable = vec![0.0f64; m];
        for pair in nodes.windows(2) {
            if pair[0].status == IkStatus::Ok && pair[1].status == IkStatus::Ok {
                for (i, step) in per_cable.iter_mut().enumerate() {
                    *step = step.max((pair[1].tensions_n[i] - pair[0].tensions_n[i]).abs());
                }
            }
        }
        let settings = self.pipeline.settings();
        DynamicsReport {
            tension_method: settings.tension.method,
            cable_model: settings.cable_name(),
            coupling: if settings.is_coupled() {
                Coupling::Coupled
            } else {
                Coupling::Decoupled
            },
            max_tension_step_n: per_cable.iter().copied().fold(0.0, f64::max),
            max_tension_step_per_cable_n: per_cable,
            failed_nodes: nodes.iter().filter(|n| n.status != IkStatus::Ok).count(),
            home_length_m: home,
            nodes,
        }
    }

    fn node(&mut self, robot: &Robot, s: &crate::trajectory::TrajectorySample) -> DynamicsNode {
        let m = robot.cable_count();
        let nan = vec![f64::NAN; m];
        let mut node = DynamicsNode {
            time_s: s.time_s,
            pose: s.pose.to_array(),
            status: IkStatus::Error,
            tension_status: None,
            message: None,
            cable_wrench: Vector6::repeat(f64::NAN),
            momentum_rate: Vector6::repeat(f64::NAN),
            residual_n: f64::NAN,
            tensions_n: nan.clone(),
            chord_m: nan.clone(),
            length_m: nan.clone(),
            chord_speed_m_s: nan.clone(),
            chord_accel_m_s2: nan.clone(),
            drum_angle_rad: nan.clone(),
            motor_angle_rad: nan.clone(),
            motor_speed_rad_s: nan.clone(),
            motor_accel_rad_s2: nan,
        };
        if let Err(e) = s.pose.check_for(robot) {
            node.message = Some(format!("pose: {e}"));
            return node;
        }
        let rot = s.pose.rotation();
        let inertial = self.body.momentum_rate(&rot, &s.velocity, &s.acceleration);
        let w_ext = crate::statics::external_wrench(robot, &rot, &self.pipeline.settings().load);
        node.momentum_rate = inertial;
        node.cable_wrench = inertial - w_ext;
        self.pipeline
            .solve_with_momentum(robot, &s.pose, &inertial, &mut self.report);
        let r = &self.report;
        if r.status == IkStatus::Error {
            node.message = r.message.clone();
            return node;
        }
        let solution = self.pipeline.tension_solution();
        node.tension_status = Some(solution.status);
        node.residual_n = solution.residual_n;
        node.status = r.status;
        node.message = r.message.clone();
        let cables = self.pipeline.cable_solutions();
        for (i, c) in r.cables.iter().enumerate() {
            node.tensions_n[i] = c.tension_n;
            if cables[i].status.is_converged() {
                node.length_m[i] = c.length_m;
            }
        }
        let ik = self.pipeline.straight();
        let lin = Vector3::new(s.velocity[0], s.velocity[1], s.velocity[2]);
        let omega = Vector3::new(s.velocity[3], s.velocity[4], s.velocity[5]);
        let lin_acc = Vector3::new(s.acceleration[0], s.acceleration[1], s.acceleration[2]);
        let omega_dot = Vector3::new(s.acceleration[3], s.acceleration[4], s.acceleration[5]);
        let k = self.winch.gear_ratio / self.winch.drum_radius_m;
        for i in 0..m {
            let (u, rb, chord) = (ik.u[i], ik.rb[i], ik.chord_m[i]);
            let pd = lin + omega.cross(&rb);
            let pdd = lin_acc + omega_dot.cross(&rb) + omega.cross(&omega.cross(&rb));
            let along = u.dot(&pd);
            node.chord_m[i] = chord;
            node.chord_speed_m_s[i] = -along;
            node.chord_accel_m_s2[i] = (pd.norm_squared() - along * along) / chord - u.dot(&pdd);
            node.motor_speed_rad_s[i] = -k * along;
            node.motor_accel_rad_s2[i] = k * node.chord_accel_m_s2[i];
        }
        node
    }
}
