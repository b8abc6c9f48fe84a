//! Trajectories (SPEC §3.8, thesis ch. 5): a geometric [`Path`] in pose space, a rest-to-rest
//! [`TimeScaling`] of its length, and a [`Sampling`] (a number of nodes or a fixed control
//! period) give a [`Trajectory`]: samples of time, pose, twist `v = [ṙ ; ω]` and its
//! derivative `v̇`, with `ω` the angular velocity in the base frame B.
//!
//! # Path parameter and time scaling
//! Every path is parametrised by its length `σ` (m). For the polyline, a segment's length is
//! `√(|Δr|² + (ρ_rot |Δα|)²)` with `Δα` the change of the roll-pitch-yaw angles and
//! `ρ_rot` = [`TrajectorySettings::rotation_scale_m_per_rad`], so pure rotations have a
//! length too. Line and circle are one segment, time-scaled as a whole; the polyline is
//! time-scaled segment by segment (rest at each waypoint). With `s(t)` the scaled parameter,
//! `q̇ = q' ṡ` and `q̈ = q'' ṡ² + q' s̈`.
//!
//! # Orientation rates
//! The pose angles `α = [rx, ry, rz]` (`R = Rz(rz) Ry(ry) Rx(rx)`) map to the angular
//! velocity in B by `ω = E(α) α̇`, see [`euler_rate_matrix`]; `ω̇ = E α̈ + Ė α̇`.
//!
//! # Node placement
//! With [`Sampling::Nodes`]`(N)` the nodes are placed at equal *path length*, not at equal
//! time: open paths at `σ_k = L k/(N−1)`, `k = 0..N−1` (both ends included); the closed
//! circle at `φ_k = 2πk/N`, `k = 0..N−1`, i.e. `σ_k = L k/N` — N distinct poses, the first not
//! repeated (the return to `φ = 0` at `t = T` is not a node). Each node's time is the
//! inverse of the time scaling, `t_k = s⁻¹(σ_k)`, so node times are not uniform (dense near
//! the ends where the platform accelerates). With [`Sampling::Period`]`(Δt)` the samples are at
//! `t_j = j Δt`, `j = 0..=⌈T/Δt⌉`; the last one (at or after `T`) holds the end pose at rest —
//! for the circle that is the start pose again.
//!
//! # Example: the thesis's circle with inverse dynamics
//! ```
//! use cdpr::trajectory::{plan, InverseDynamics, InverseDynamicsSettings, Path, Sampling,
//!     TrajectorySettings};
//! use nalgebra::Vector3;
//!
//! let robot = cdpr::model::builtin("tho8").unwrap();
//! let circle = Path::Circle {
//!     center_m: Vector3::new(0.0, 0.0, 1.0),
//!     radius_m: 1.0,
//!     tilt_x_deg: 0.0,
//!     orientation_rad: Vector3::zeros(),
//! };
//! let settings = TrajectorySettings { sampling: Sampling::Nodes(126), ..Default::default() };
//! let trajectory = plan(&circle, &settings).unwrap();
//! assert_eq!(trajectory.samples.len(), 126);
//! let mut id = InverseDynamics::new(&robot, InverseDynamicsSettings::default()).unwrap();
//! let report = id.solve(&robot, &trajectory);
//! assert_eq!(report.failed_nodes, 0);
//! assert!(report.max_tension_step_n > 0.0);
//! ```

mod inverse_dynamics;
mod path;
mod timing;

pub use inverse_dynamics::{
    DynamicsNode, DynamicsReport, InverseDynamics, InverseDynamicsSettings,
};
pub use path::Path;
pub use timing::{Profile, TimeScaling};

use nalgebra::{Vector3, Vector6};

use crate::error::TrajectoryError;
use crate::kinematics::{euler_rate_matrix, euler_rate_matrix_dot};
use crate::Pose;
use path::Segment;

/// Largest number of samples a trajectory may have (guards against absurd allocations).
pub const MAX_SAMPLES: usize = 100_000_000;

/// How a trajectory is sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sampling {
    /// Exactly `N` poses (`2 ≤ N ≤` [`MAX_SAMPLES`]) at equal path length (see the module docs for closed paths).
    Nodes(usize),
    /// A fixed control period, s (> 0).
    Period(f64),
}

/// Settings of [`plan`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectorySettings {
    /// Time scaling of the path length. Default: trapezoidal, 0.5 m/s, 1 m/s².
    pub time_scaling: TimeScaling,
    /// Sampling. Default: `Period(0.01)` (a 100 Hz control loop).
    pub sampling: Sampling,
    /// Length per radian of orientation change in a polyline segment, m/rad (> 0). Default
    /// 1 m/rad (a metre-sized platform: a point 1 m from `O_p` moves ~1 m per radian).
    pub rotation_scale_m_per_rad: f64,
}

impl Default for TrajectorySettings {
    fn default() -> Self {
        TrajectorySettings {
            time_scaling: TimeScaling::default(),
            sampling: Sampling::Period(0.01),
            rotation_scale_m_per_rad: 1.0,
        }
    }
}

/// One sample of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectorySample {
    /// Time since the start, s.
    pub time_s: f64,
    /// Path length travelled, m.
    pub path_m: f64,
    /// The pose.
    pub pose: Pose,
    /// Twist `v = [ṙ ; ω]`, m/s and rad/s, `ω` in B.
    pub velocity: Vector6<f64>,
    /// `v̇ = [r̈ ; ω̇]`, m/s² and rad/s².
    pub acceleration: Vector6<f64>,
}

/// A sampled trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The samples, in time order.
    pub samples: Vec<TrajectorySample>,
    /// Duration `T` of the motion, s.
    pub duration_s: f64,
    /// Total path length `L`, m.
    pub length_m: f64,
    /// Whether the path is closed (circle).
    pub closed: bool,
}

/// A path with its time scaling: evaluable at any time (for a controller or a simulation)
/// and sampled into a [`Trajectory`] by [`TimedPath::sample`].
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    segments: Vec<Segment>,
    profiles: Vec<Profile>,
    start_time_s: Vec<f64>,
    start_length_m: Vec<f64>,
    closed: bool,
    duration_s: f64,
    length_m: f64,
}

impl TimedPath {
    /// Validates the path and the time scaling and sets up the motion law.
    pub fn new(path: &Path, settings: &TrajectorySettings) -> Result<TimedPath, TrajectoryError> {
        settings.time_scaling.validate()?;
        let scale = settings.rotation_scale_m_per_rad;
        if !(scale.is_finite() && scale > 0.0) {
            return Err(TrajectoryError::InvalidParameter {
                name: "rotation_scale_m_per_rad".into(),
                reason: format!("must be positive, got {scale}"),
            });
        }
        let segments = path.segments(scale)?;
        let mut profiles = Vec::with_capacity(segments.len());
        let (mut start_time_s, mut start_length_m) = (Vec::new(), Vec::new());
        let (mut t, mut l) = (0.0, 0.0);
        for seg in &segments {
            let p = settings.time_scaling.profile(seg.length());
            start_time_s.push(t);
            start_length_m.push(l);
            t += p.duration_s;
            l += p.length_m;
            profiles.push(p);
        }
        Ok(TimedPath {
            segments,
            profiles,
            start_time_s,
            start_length_m,
            closed: path.is_closed(),
            duration_s: t,
            length_m: l,
        })
    }

    /// Duration `T`, s.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// Total length `L`, m.
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// The sample at time `t` (before 0: the start at rest; after `T`: the end at rest).
    pub fn evaluate(&self, t: f64) -> TrajectorySample {
        let i = self.start_time_s.partition_point(|&t0| t0 <= t).max(1) - 1;
        let local_t = t - self.start_time_s[i];
        let (sigma, sd, sdd) = self.profiles[i].eval(local_t);
        let (q, d1, d2) = self.segments[i].eval(sigma);
        compose(t, self.start_length_m[i] + sigma, q, d1, d2, sd, sdd)
    }

    /// The sample at path length `s` (clamped to `[0, L]`); its time is the inverse of the
    /// time scaling. The pose is evaluated at `s` directly (exact node positions).
    pub fn at_length(&self, s: f64) -> TrajectorySample {
        let s = s.clamp(0.0, self.length_m);
        let i = self.start_length_m.partition_point(|&l0| l0 <= s).max(1) - 1;
        let sigma = (s - self.start_length_m[i]).min(self.profiles[i].length_m);
        self.at_segment(i, sigma, None)
    }

    fn at_segment(&self, i: usize, sigma: f64, angle: Option<f64>) -> TrajectorySample {
        let local_t = self.profiles[i].time_at(sigma);
        let (_, sd, sdd) = self.profiles[i].eval(local_t);
        let (q, d1, d2) = match angle {
            Some(phi) => self.segments[i].eval_angle(phi),
            None => self.segments[i].eval(sigma),
        };
        let t = self.start_time_s[i] + local_t;
        compose(t, self.start_length_m[i] + sigma, q, d1, d2, sd, sdd)
    }

    /// Samples the trajectory (see the module docs for where the samples are).
    pub fn sample(&self, sampling: Sampling) -> Result<Trajectory, TrajectoryError> {
        let samples = match sampling {
            Sampling::Nodes(n) => {
                if !(2..=MAX_SAMPLES).contains(&n) {
                    return Err(TrajectoryError::InvalidParameter {
                        name: "nodes".into(),
                        reason: format!("need 2 to {MAX_SAMPLES} nodes, got {n}"),
                    });
                }
                if self.closed {
                    let radius = self.length_m / (2.0 * std::f64::consts::PI);
                    (0..n)
                        .map(|k| {
                            let phi = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                            self.at_segment(0, radius * phi, Some(phi))
                        })
                        .collect()
                } else {
                    (0..n)
                        .map(|k| {
                            if k + 1 == n {
                                self.at_length(self.length_m)
                            } else {
                                self.at_length(self.length_m * k as f64 / (n - 1) as f64)
                            }
                        })
                        .collect()
                }
            }
            Sampling::Period(dt) => {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(TrajectoryError::InvalidParameter {
                        name: "period_s".into(),
                        reason: format!("must be positive, got {dt}"),
                    });
                }
                let steps = (self.duration_s / dt - 1e-9).ceil().max(0.0);
                if steps >= MAX_SAMPLES as f64 {
                    return Err(TrajectoryError::InvalidParameter {
                        name: "period_s".into(),
                        reason: format!(
                            "{dt} s gives {steps} samples over {} s (limit {MAX_SAMPLES})",
                            self.duration_s
                        ),
                    });
                }
                (0..=steps as usize)
                    .map(|j| self.evaluate(j as f64 * dt))
                    .collect()
            }
        };
        Ok(Trajectory {
            samples,
            duration_s: self.duration_s,
            length_m: self.length_m,
            closed: self.closed,
        })
    }
}

/// Plans and samples: [`TimedPath::new`] then [`TimedPath::sample`] with `settings.sampling`.
pub fn plan(path: &Path, settings: &TrajectorySettings) -> Result<Trajectory, TrajectoryError> {
    TimedPath::new(path, settings)?.sample(settings.sampling)
}

fn compose(
    t: f64,
    path_m: f64,
    q: [f64; 6],
    d1: [f64; 6],
    d2: [f64; 6],
    sd: f64,
    sdd: f64,
) -> TrajectorySample {
    let qd: [f64; 6] = std::array::from_fn(|k| d1[k] * sd);
    let qdd: [f64; 6] = std::array::from_fn(|k| d2[k] * sd * sd + d1[k] * sdd);
    let angles = Vector3::new(q[3], q[4], q[5]);
    let rates = Vector3::new(qd[3], qd[4], qd[5]);
    let accels = Vector3::new(qdd[3], qdd[4], qdd[5]);
    let e = euler_rate_matrix(&angles);
    let omega = e * rates;
    let omega_dot = e * accels + euler_rate_matrix_dot(&angles, &rates) * rates;
    TrajectorySample {
        time_s: t,
        path_m,
        pose: Pose {
            position_m: Vector3::new(q[0], q[1], q[2]),
            angles_rad: angles,
        },
        velocity: Vector6::new(qd[0], qd[1], qd[2], omega.x, omega.y, omega.z),
        acceleration: Vector6::new(
            qdd[0],
            qdd[1],
            qdd[2],
            omega_dot.x,
            omega_dot.y,
            omega_dot.z,
        ),
    }
}
