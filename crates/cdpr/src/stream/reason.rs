//! Why an answer is not `ok`: plain `Copy` enums (no strings, so building one allocates
//! nothing), each with a stable snake_case [`code`](StreamReason::code) for machines and a
//! [`Display`](std::fmt::Display) text for people.

use std::fmt;

use crate::cable::CableStatus;
use crate::model::motion::POSE_COMPONENTS;
use crate::tension::TensionStatus;

crate::named_enum! {
    /// A field of the input message.
    pub enum MessageField: "message field" {
        /// `seq`.
        Seq = "seq",
        /// `t`.
        T = "t",
        /// `pose`.
        Pose = "pose",
    }
}

/// A message that could not be read (found by the caller's parser).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MessageError {
    /// Not valid JSON (or not a JSON object); `offset` is the byte where reading stopped.
    Syntax {
        /// Byte offset in the message.
        offset: usize,
    },
    /// The message is longer than the reader accepts.
    TooLong {
        /// The limit, bytes.
        limit: usize,
    },
    /// Not UTF-8.
    NotUtf8,
    /// A required field is absent.
    MissingField(MessageField),
    /// A field appears twice.
    DuplicateField(MessageField),
    /// A field has the wrong JSON type (or `seq` is not an integer in `0..2⁶⁴`).
    WrongType(MessageField),
    /// `pose` does not have six numbers.
    WrongLength {
        /// Numbers found.
        got: usize,
    },
    /// A number overflows `f64` (e.g. `1e400`).
    NotFinite(MessageField),
}

impl fmt::Display for MessageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MessageError::Syntax { offset } => write!(f, "malformed JSON at byte {offset}"),
            MessageError::TooLong { limit } => write!(f, "message longer than {limit} bytes"),
            MessageError::NotUtf8 => write!(f, "message is not UTF-8"),
            MessageError::MissingField(k) => write!(f, "missing field `{}`", k.name()),
            MessageError::DuplicateField(k) => write!(f, "duplicate field `{}`", k.name()),
            MessageError::WrongType(MessageField::Seq) => {
                write!(f, "field `seq` must be an integer in 0..2^64")
            }
            MessageError::WrongType(MessageField::Pose) => {
                write!(f, "field `pose` must be an array of 6 numbers")
            }
            MessageError::WrongType(k) => write!(f, "field `{}` must be a number", k.name()),
            MessageError::WrongLength { got } => {
                write!(f, "field `pose` must have 6 numbers, got {got}")
            }
            MessageError::NotFinite(k) => write!(f, "field `{}` is not a finite number", k.name()),
        }
    }
}

/// Why the command solver could not produce a command for a pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rejection {
    /// The kinematics cannot use the pose (a cable of zero length, no cable plane).
    InvalidPose,
    /// The tension distribution is not feasible.
    Tension(TensionStatus),
    /// A cable model did not converge.
    Cable {
        /// Cable index.
        index: usize,
        /// Its status.
        status: CableStatus,
    },
    /// The coupled sag solve did not converge.
    Coupled,
    /// A tension outside its bounds or a non-finite length (the controller's own check).
    OutOfBounds {
        /// Cable index.
        index: usize,
    },
}

/// Why an answer has a status other than `ok`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StreamReason {
    /// The message could not be read.
    Message(MessageError),
    /// `t` is not finite or `|t|` exceeds [`super::MAX_TIME_S`].
    TimeOutOfRange {
        /// The stamp, s.
        t: f64,
    },
    /// `t` is not larger than the last accepted stamp.
    NonMonotonicTime {
        /// The stamp, s.
        t: f64,
        /// The last accepted stamp, s.
        previous_t: f64,
    },
    /// `t` jumps forward by more than the settings allow.
    TimeJump {
        /// The stamp, s.
        t: f64,
        /// The last accepted stamp, s.
        previous_t: f64,
    },
    /// A pose component is not finite or is outside the pose limits.
    PoseOutOfLimits {
        /// Component index (0..6: x, y, z, rx, ry, rz).
        component: usize,
        /// Its value.
        value: f64,
    },
    /// A component the motion pattern does not have is non-zero.
    NotInMotionPattern {
        /// Component index.
        component: usize,
        /// Its value.
        value: f64,
    },
    /// The command solver rejected the pose.
    Pose(Rejection),
    /// The pose the speed limit allows on the way to a feasible target is not feasible.
    RateLimitedPose(Rejection),
    /// Watchdog: no input for this long.
    Watchdog {
        /// Silence, s.
        silence_s: f64,
    },
}

impl StreamReason {
    /// A stable snake_case identifier (the JSON `reason`).
    pub fn code(&self) -> &'static str {
        match self {
            StreamReason::Message(MessageError::Syntax { .. }) => "malformed_json",
            StreamReason::Message(MessageError::TooLong { .. }) => "message_too_long",
            StreamReason::Message(MessageError::NotUtf8) => "not_utf8",
            StreamReason::Message(MessageError::MissingField(_)) => "missing_field",
            StreamReason::Message(MessageError::DuplicateField(_)) => "duplicate_field",
            StreamReason::Message(MessageError::WrongType(_)) => "wrong_type",
            StreamReason::Message(MessageError::WrongLength { .. }) => "wrong_length",
            StreamReason::Message(MessageError::NotFinite(_)) => "not_finite",
            StreamReason::TimeOutOfRange { .. } => "time_out_of_range",
            StreamReason::NonMonotonicTime { .. } => "non_monotonic_time",
            StreamReason::TimeJump { .. } => "time_jump",
            StreamReason::PoseOutOfLimits { .. } => "pose_out_of_limits",
            StreamReason::NotInMotionPattern { .. } => "not_in_motion_pattern",
            StreamReason::Pose(Rejection::InvalidPose) => "invalid_pose",
            StreamReason::Pose(Rejection::Tension(_)) => "tension_infeasible",
            StreamReason::Pose(Rejection::Cable { .. }) => "cable_model_failed",
            StreamReason::Pose(Rejection::Coupled) => "coupled_not_converged",
            StreamReason::Pose(Rejection::OutOfBounds { .. }) => "out_of_bounds",
            StreamReason::RateLimitedPose(_) => "rate_limited_pose_infeasible",
            StreamReason::Watchdog { .. } => "watchdog",
        }
    }
}

/// A number for a message: plain decimals for ordinary magnitudes, scientific otherwise
/// (so `1e300` does not print 301 digits).
struct Num(f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a != 0.0 && a.is_finite() && !(1e-4..1e6).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Rejection::InvalidPose => write!(f, "the kinematics cannot use the pose"),
            Rejection::Tension(s) => write!(f, "tension distribution {}", s.name()),
            Rejection::Cable { index, status } => {
                write!(f, "cable {index} model: {}", status.name())
            }
            Rejection::Coupled => write!(f, "coupled sag IK did not converge"),
            Rejection::OutOfBounds { index } => {
                write!(
                    f,
                    "cable {index}: tension outside its bounds or invalid length"
                )
            }
        }
    }
}

impl fmt::Display for StreamReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StreamReason::Message(e) => write!(f, "{e}"),
            StreamReason::TimeOutOfRange { t } => {
                write!(f, "t = {} is outside ±{:e} s", Num(*t), super::MAX_TIME_S)
            }
            StreamReason::NonMonotonicTime { t, previous_t } => write!(
                f,
                "t = {} s is not after the last accepted t = {} s",
                Num(*t),
                Num(*previous_t)
            ),
            StreamReason::TimeJump { t, previous_t } => write!(
                f,
                "t = {} s jumps {} s past the last accepted t = {} s",
                Num(*t),
                Num(t - previous_t),
                Num(*previous_t)
            ),
            StreamReason::PoseOutOfLimits { component, value } => write!(
                f,
                "pose component `{}` = {} is outside the pose limits",
                POSE_COMPONENTS[*component],
                Num(*value)
            ),
            StreamReason::NotInMotionPattern { component, value } => write!(
                f,
                "pose component `{}` = {} must be 0 for this motion pattern",
                POSE_COMPONENTS[*component],
                Num(*value)
            ),
            StreamReason::Pose(r) => write!(f, "{r}"),
            StreamReason::RateLimitedPose(r) => {
                write!(f, "the speed-limited pose towards the target: {r}")
            }
            StreamReason::Watchdog { silence_s } => {
                write!(f, "no input for {:.0} ms", silence_s * 1e3)
            }
        }
    }
}
