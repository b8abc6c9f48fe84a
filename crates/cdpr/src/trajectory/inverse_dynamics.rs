//! Inverse dynamics along a trajectory (SPEC §3.8): at every sample the wrench the cables must
//! supply, `A τ = M v̇ + C v − w` ([`crate::dynamics`]), the tensions by the chosen method
//! (warm-started from the previous sample by reusing one [`TensionSolver`]), the joint
//! commands from a pluggable [`CableLengthModel`], the cable speeds and the winch angles.
//!
//! # Sign
//! [`TensionProblem`] solves `A τ + w' = 0`; the wrench passed is therefore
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

use crate::cable::{CableModel, CablePlane, CableSolution, CableSolver};
use crate::control::WinchReference;
use crate::dynamics::RigidBody;
use crate::ik::IkStatus;
use crate::model::{CableProperties, Winch};
use crate::sag::cable_solvers;
use crate::statics::{external_wrench, reduce_wrench, Load};
use crate::tension::{
    TensionProblem, TensionSettings, TensionSolution, TensionSolver, TensionStatus,
};
use crate::trajectory::Trajectory;
use crate::{Robot, StraightIk, TrajectoryError};

/// The straight-cable geometry of one cable at one sample, handed to a [`CableLengthModel`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableGeometry<'a> {
    /// Cable index.
    pub index: usize,
    /// Anchor `a_i` in B, m.
    pub anchor_m: Vector3<f64>,
    /// Platform point `M_i = r + R b_i` in B, m.
    pub platform_point_m: Vector3<f64>,
    /// Chord `L_s,i = |a_i − M_i|`, m.
    pub chord_m: f64,
    /// Unit vector `u_i` from the platform towards the anchor.
    pub unit: Vector3<f64>,
    /// The cable's physical properties.
    pub props: &'a CableProperties,
    /// Gravity in B, m/s².
    pub gravity_m_s2: Vector3<f64>,
}

/// The hook that turns a platform-end tension and the geometry into the unstrained length
/// `L0` the winch must pay out. Implemented here by [`StraightLength`], [`ElasticLength`]
/// (closed forms) and [`SagLength`] (any [`crate::cable::CableModel`], decoupled);
/// surrogates (CSPA, ICSPA) can implement it too.
pub trait CableLengthModel {
    /// The model's name for reports.
    fn name(&self) -> &str;
    /// `L0` (m) for tension `tension_n` (N, at the platform end); `None` when the model
    /// cannot produce one (e.g. a non-converged solve), reported as an infeasible sample.
    fn unstrained_length_m(&mut self, geometry: &CableGeometry, tension_n: f64) -> Option<f64>;
}

/// Massless inextensible cable: `L0 = L_s`.
#[derive(Debug, Clone, Copy, Default)]
pub struct StraightLength;

impl CableLengthModel for StraightLength {
    fn name(&self) -> &str {
        "straight"
    }
    fn unstrained_length_m(&mut self, g: &CableGeometry, _tension_n: f64) -> Option<f64> {
        Some(g.chord_m)
    }
}

/// Massless linear spring: `L0 = L_s / (1 + τ/EA)` (straight for an inextensible cable).
#[derive(Debug, Clone, Copy, Default)]
pub struct ElasticLength;

impl CableLengthModel for ElasticLength {
    fn name(&self) -> &str {
        "elastic"
    }
    fn unstrained_length_m(&mut self, g: &CableGeometry, tension_n: f64) -> Option<f64> {
        Some(match g.props.axial_stiffness_n() {
            Some(ea) => g.chord_m / (1.0 + tension_n / ea),
            None => g.chord_m,
        })
    }
}

/// Any [`crate::cable::CableModel`] (straight, elastic, catenary, elastic catenary) applied
/// cable by cable with `τ_i` as the platform-end tension in the cable's vertical plane: the
/// thesis's decoupled sag IK (SPEC §3.4). Each cable's solve is warm-started from its
/// previous solution, so sample order matters only for speed. The last solution of every
/// cable (with `sag_correction_m`, `arc_length_m`, …) is kept for reports.
#[derive(Debug, Clone)]
pub struct SagLength {
    model: CableModel,
    solvers: Vec<CableSolver>,
    last: Vec<Option<CableSolution>>,
}

impl SagLength {
    /// One solver per cable of `robot` with `model`.
    pub fn new(robot: &Robot, model: CableModel) -> SagLength {
        SagLength {
            model,
            solvers: cable_solvers(robot, model),
            last: vec![None; robot.cable_count()],
        }
    }

    /// The last solution of cable `i` (`None` before the first call or after a failure).
    pub fn last_solution(&self, i: usize) -> Option<&CableSolution> {
        self.last.get(i).and_then(|s| s.as_ref())
    }
}

impl CableLengthModel for SagLength {
    fn name(&self) -> &str {
        self.model.name()
    }

    fn unstrained_length_m(&mut self, g: &CableGeometry, tension_n: f64) -> Option<f64> {
        let i = g.index;
        let plane = CablePlane::new(&g.anchor_m, &g.platform_point_m, &g.gravity_m_s2)?;
        let solver = self.solvers.get(i)?;
        let sol = match self.last[i] {
            Some(prev) => solver.solve_tension_warm(plane.x_m, plane.z_m, tension_n, &prev.state()),
            None => solver.solve_tension(plane.x_m, plane.z_m, tension_n),
        };
        if sol.status.is_converged() {
            self.last[i] = Some(sol);
            Some(sol.length_m)
        } else {
            self.last[i] = None;
            None
        }
    }
}

/// Settings of [`InverseDynamics`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct InverseDynamicsSettings {
    /// Tension method and reference. Default: `qpa` with `τ_ref = τ_min`.
    pub tension: TensionSettings,
    /// Payload (its mass also enters `M`) and extra wrench. Default: none.
    pub load: Load,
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
    /// Tension method name.
    pub tension_method: &'static str,
    /// Cable model name.
    pub cable_model: String,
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

/// Reusable inverse-dynamics pipeline for one robot (owns the straight IK, the tension solver
/// with its warm start, and the buffers). One per thread.
pub struct InverseDynamics {
    settings: InverseDynamicsSettings,
    body: RigidBody,
    winch: Winch,
    ik: StraightIk,
    solver: TensionSolver,
    solution: TensionSolution,
    wrench: Vec<f64>,
    tmin: Vec<f64>,
    tmax: Vec<f64>,
}

impl InverseDynamics {
    /// A pipeline for `robot`. Errors: `home_length_m` given with a count other than the
    /// number of cables, or with a non-finite value.
    pub fn new(
        robot: &Robot,
        settings: InverseDynamicsSettings,
    ) -> Result<InverseDynamics, TrajectoryError> {
        let (n, m) = (robot.dof(), robot.cable_count());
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
        Ok(InverseDynamics {
            body: RigidBody::for_robot(robot, &settings.load),
            winch: *robot.winch(),
            ik: StraightIk::new(robot),
            solver: TensionSolver::new(settings.tension.clone(), n, m),
            solution: TensionSolution::new(m),
            wrench: vec![0.0; n],
            tmin: robot.tension_min_n(),
            tmax: robot.tension_max_n(),
            settings,
        })
    }

    /// Runs the pipeline over every sample of `trajectory`, in order.
    pub fn solve(
        &mut self,
        robot: &Robot,
        trajectory: &Trajectory,
        model: &mut dyn CableLengthModel,
    ) -> DynamicsReport {
        let m = robot.cable_count();
        let mut nodes: Vec<DynamicsNode> = trajectory
            .samples
            .iter()
            .map(|s| self.node(robot, s, model))
            .collect();
        let home = match &self.settings.home_length_m {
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
        DynamicsReport {
            tension_method: self.settings.tension.method.name(),
            cable_model: model.name().to_string(),
            max_tension_step_n: per_cable.iter().copied().fold(0.0, f64::max),
            max_tension_step_per_cable_n: per_cable,
            failed_nodes: nodes.iter().filter(|n| n.status != IkStatus::Ok).count(),
            home_length_m: home,
            nodes,
        }
    }

    fn node(
        &mut self,
        robot: &Robot,
        s: &crate::trajectory::TrajectorySample,
        model: &mut dyn CableLengthModel,
    ) -> DynamicsNode {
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
        if let Err(e) = s
            .pose
            .check_for(robot)
            .and_then(|_| self.ik.compute(robot, &s.pose))
        {
            node.message = Some(format!("pose: {e}"));
            return node;
        }
        let rot = self.ik.rotation;
        let inertial = self.body.momentum_rate(&rot, &s.velocity, &s.acceleration);
        let w_ext = external_wrench(robot, &rot, &self.settings.load);
        node.momentum_rate = inertial;
        node.cable_wrench = inertial - w_ext;
        reduce_wrench(robot, &(w_ext - inertial), &mut self.wrench);
        let problem = TensionProblem {
            structure: &self.ik.structure,
            wrench: &self.wrench,
            tension_min_n: &self.tmin,
            tension_max_n: &self.tmax,
        };
        self.solver.solve(&problem, &mut self.solution);
        node.tension_status = Some(self.solution.status);
        node.residual_n = self.solution.residual_n;
        node.tensions_n.copy_from_slice(&self.solution.tensions_n);
        node.status = if self.solution.status == TensionStatus::Feasible {
            IkStatus::Ok
        } else {
            node.message = Some(format!(
                "tension distribution: {}",
                self.solution.status.name()
            ));
            IkStatus::Infeasible
        };
        let lin = Vector3::new(s.velocity[0], s.velocity[1], s.velocity[2]);
        let omega = Vector3::new(s.velocity[3], s.velocity[4], s.velocity[5]);
        let lin_acc = Vector3::new(s.acceleration[0], s.acceleration[1], s.acceleration[2]);
        let omega_dot = Vector3::new(s.acceleration[3], s.acceleration[4], s.acceleration[5]);
        let k = self.winch.gear_ratio / self.winch.drum_radius_m;
        for i in 0..m {
            let (u, rb, chord) = (self.ik.u[i], self.ik.rb[i], self.ik.chord_m[i]);
            let pd = lin + omega.cross(&rb);
            let pdd = lin_acc + omega_dot.cross(&rb) + omega.cross(&omega.cross(&rb));
            let along = u.dot(&pd);
            node.chord_m[i] = chord;
            node.chord_speed_m_s[i] = -along;
            node.chord_accel_m_s2[i] = (pd.norm_squared() - along * along) / chord - u.dot(&pdd);
            node.motor_speed_rad_s[i] = -k * along;
            node.motor_accel_rad_s2[i] = k * node.chord_accel_m_s2[i];
            let geometry = CableGeometry {
                index: i,
                anchor_m: robot.cables()[i].anchor_m,
                platform_point_m: self.ik.platform_point_m[i],
                chord_m: chord,
                unit: u,
                props: &robot.cables()[i].props,
                gravity_m_s2: *robot.gravity_m_s2(),
            };
            match model.unstrained_length_m(&geometry, node.tensions_n[i]) {
                Some(l0) => node.length_m[i] = l0,
                None => {
                    if node.status == IkStatus::Ok {
                        node.status = IkStatus::Infeasible;
                        node.message = Some(format!(
                            "cable model {}: no length for cable {i}",
                            model.name()
                        ));
                    }
                }
            }
        }
        node
    }
}
