//! Real-time streaming mode (`cdpr stream`): one pose in, one safe joint command out.
//!
//! A motion simulator or an external controller sends a stream of messages
//! `{seq, t, pose}`; for each one the [`StreamController`] answers the cable lengths, tensions
//! and sag corrections to command, or — when the message or the pose cannot be used — the
//! last safe command with a status and a [`StreamReason`]. The controller is pure (no I/O, no
//! clock): the caller parses messages, measures time and writes answers (the CLI does it for
//! stdin/stdout and UDP).
//!
//! # Safety policy
//! 1. **Only feasible commands are ever sent.** A command is the output of the inverse
//!    kinematics pipeline at some pose whose tension distribution is feasible
//!    (`τ_min ≤ τ ≤ τ_max`, checked again by the controller) and whose every cable model
//!    converged. An invalid message or an infeasible pose produces an answer with status
//!    [`StreamStatus::Error`] / [`StreamStatus::Infeasible`], a reason, and the **last
//!    feasible command** (empty before the first feasible pose: nothing is safe to send).
//! 2. **Cable speed limit.** Between two commands, no cable length changes by more than
//!    `v_max · Δt`, with `Δt` the difference of the messages' `t` stamps (capped at the
//!    watchdog time, so a pause in the stream does not allow a jump). A target that needs a
//!    faster motion is replaced by the pose on the straight segment from the last commanded
//!    pose towards the target that meets the limit (re-solved, so the limited command is
//!    itself feasible and consistent); the answer is flagged `rate_limited`. If the lengths
//!    jump even for a tiny pose step (the tension distribution itself switched, as `dsa`
//!    does between LP vertices, which moves the sag), the limited command is the blend of
//!    the last command and the target's by the allowed fraction: both are feasible, so the
//!    blended tensions are within the bounds too. The first
//!    command of a session is not limited (the controller does not know the winches' state:
//!    start the stream at the robot's current pose).
//! 3. **Watchdog.** With no input for the watchdog time, the caller asks
//!    [`StreamController::hold`] for a [`StreamStatus::Hold`] answer carrying the last
//!    command (repeated every watchdog period while the silence lasts).
//! 4. **Bad messages never stop the stream**: malformed JSON, missing fields, wrong lengths,
//!    non-finite or huge numbers (outside [`PoseLimits`] or `|t| > 10⁹ s`), components the
//!    motion pattern does not have, and non-increasing `t` each get an error answer; the
//!    next message is processed normally. A message with a bad time stamp does not move the
//!    stream's clock; a forward jump of `t` larger than
//!    [`StreamSettings::max_time_jump_s`] is rejected (one bogus stamp cannot lock the stream).
//!
//! # Allocation
//! After the first message (which sizes the buffers), [`StreamController::step`] allocates
//! nothing on the feasible, rate-limited, error and hold paths (measured by
//! `tests/stream_alloc.rs`). An infeasible pose makes the inverse kinematics pipeline format
//! its status message (one `String`).

mod controller;
mod reason;

pub use controller::{JointCommand, StreamController};
pub use reason::{MessageError, MessageField, Rejection, StreamReason};

use nalgebra::Vector3;

use crate::Robot;

/// Largest accepted `|t|`, s (about 31 years): larger stamps are garbage.
pub const MAX_TIME_S: f64 = 1e9;

/// One input message: `{"seq": n, "t": seconds, "pose": [x, y, z, rx, ry, rz]}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamMessage {
    /// Sequence number chosen by the sender, echoed in the answer.
    pub seq: u64,
    /// Time stamp, s (any origin; must increase strictly along the stream).
    pub t: f64,
    /// Desired pose `[x, y, z, rx, ry, rz]`, m and rad (SPEC §1).
    pub pose: [f64; 6],
}

crate::named_enum! {
    /// Status of an answer.
    pub enum StreamStatus: "stream status", success = Ok {
        /// A new command for this message's pose (or, if `rate_limited`, for a pose towards it).
        Ok = "ok",
        /// The pose cannot be held within the tension bounds: the last command is repeated.
        Infeasible = "infeasible",
        /// The message is invalid: the last command is repeated.
        Error = "error",
        /// Watchdog: no input for the watchdog time; the last command is repeated.
        Hold = "hold",
    }
}

/// A box of accepted poses; anything outside is an invalid message (this is what catches
/// absurd numbers such as `1e300` before they reach the solvers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseLimits {
    /// Lower corner of the accepted platform positions, m.
    pub position_min_m: Vector3<f64>,
    /// Upper corner of the accepted platform positions, m.
    pub position_max_m: Vector3<f64>,
    /// Largest accepted `|rx|`, `|ry|`, `|rz|`, rad.
    pub max_angle_rad: f64,
}

impl PoseLimits {
    /// The default for `robot`: the bounding box of its anchors enlarged on every side by its
    /// largest extent (at least 1 m; suspended robots hang below their anchors) — a platform
    /// origin outside it is certainly a bad message, not a pose — and angles up to `π/2`.
    pub fn for_robot(robot: &Robot) -> PoseLimits {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for c in robot.cables() {
            lo = lo.inf(&c.anchor_m);
            hi = hi.sup(&c.anchor_m);
        }
        let margin = (hi - lo).max().max(1.0);
        PoseLimits {
            position_min_m: lo.add_scalar(-margin),
            position_max_m: hi.add_scalar(margin),
            max_angle_rad: std::f64::consts::FRAC_PI_2,
        }
    }

    /// The first component (0..6) of `pose` outside the limits, if any (NaN counts as outside).
    pub fn violation(&self, pose: &[f64; 6]) -> Option<usize> {
        (0..6).find(|&k| {
            let v = pose[k];
            let inside = if k < 3 {
                v >= self.position_min_m[k] && v <= self.position_max_m[k]
            } else {
                v.abs() <= self.max_angle_rad
            };
            !inside
        })
    }
}

/// Settings of a [`StreamController`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamSettings {
    /// Largest cable length change per second, m/s (> 0; `+∞` disables the limit). Default
    /// 1.0 m/s: a typical winch speed of a cable robot of the `tho8` class.
    pub max_cable_speed_m_s: f64,
    /// Watchdog time, s (> 0): the caller sends a hold after this much silence, and the
    /// speed limit never uses a `Δt` longer than this. Default 0.2 s: five missed messages
    /// of a slow 25 Hz client, far above the 1–10 ms period of a motion simulator.
    pub watchdog_s: f64,
    /// Largest accepted forward jump of `t` between two accepted messages, s (> 0). Default
    /// 60 s: longer than any pause of a running simulator, short enough that one bogus
    /// stamp (e.g. `1e8`) is rejected instead of becoming the stream's clock.
    pub max_time_jump_s: f64,
    /// Accepted poses; `None` (the default) uses [`PoseLimits::for_robot`].
    pub pose_limits: Option<PoseLimits>,
    /// Tolerance of the controller's own check of the tension bounds, N (≥ 0). Default
    /// 1e-6 N: far above the solvers' round-off (≈ 1e-12 N), far below any physical effect.
    pub tension_tolerance_n: f64,
    /// Attempts at a speed-limited pose (each shrinking the step towards the target) before
    /// the stream gives up and holds the last command (≥ 1). Default 4: lengths are nearly
    /// linear in the pose over one step, so the first attempt nearly always fits.
    pub rate_limit_tries: usize,
}

impl StreamSettings {
    /// The name of the first field with an unusable value (see each field's range), if any.
    pub fn invalid_field(&self) -> Option<&'static str> {
        let positive = |v: f64| v > 0.0 && !v.is_nan();
        if !positive(self.max_cable_speed_m_s) {
            Some("max_cable_speed_m_s")
        } else if !positive(self.watchdog_s) || !self.watchdog_s.is_finite() {
            Some("watchdog_s")
        } else if !positive(self.max_time_jump_s) {
            Some("max_time_jump_s")
        } else if self.tension_tolerance_n.is_nan() || self.tension_tolerance_n < 0.0 {
            Some("tension_tolerance_n")
        } else {
            None
        }
    }
}

impl Default for StreamSettings {
    fn default() -> Self {
        StreamSettings {
            max_cable_speed_m_s: 1.0,
            watchdog_s: 0.2,
            max_time_jump_s: 60.0,
            pose_limits: None,
            tension_tolerance_n: 1e-6,
            rate_limit_tries: 4,
        }
    }
}

/// One answer (the CLI writes it as one JSON object). Before the first feasible pose the
/// command vectors are empty.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamAnswer {
    /// The message's `seq` (`None` if the message had none that could be read, and for holds).
    pub seq: Option<u64>,
    /// The message's `t`, s (NaN if unreadable; for holds the `t` of the last accepted message).
    pub t: f64,
    /// Status.
    pub status: StreamStatus,
    /// Why the status is not `ok` (`None` for `ok`).
    pub reason: Option<StreamReason>,
    /// The command was limited by the maximum cable speed (status `ok`).
    pub rate_limited: bool,
    /// Commanded unstrained cable lengths `L0`, m (one per cable).
    pub length_m: Vec<f64>,
    /// Tensions at the platform end that the command was computed for, N.
    pub tension_n: Vec<f64>,
    /// Sag corrections `arc length − chord`, m.
    pub sag_correction_m: Vec<f64>,
    /// Compute time of this answer, µs: filled by the caller (the controller has no clock);
    /// NaN until then.
    pub compute_us: f64,
}

impl StreamAnswer {
    /// An empty answer with room for `m` cables (reuse it for every step).
    pub fn with_capacity(m: usize) -> StreamAnswer {
        StreamAnswer {
            seq: None,
            t: f64::NAN,
            status: StreamStatus::Error,
            reason: None,
            rate_limited: false,
            length_m: Vec::with_capacity(m),
            tension_n: Vec::with_capacity(m),
            sag_correction_m: Vec::with_capacity(m),
            compute_us: f64::NAN,
        }
    }
}
