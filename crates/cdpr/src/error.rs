//! Error types of the library. `Err` is for malformed input only; a solver that does not
//! converge or a pose that cannot be held is a status in the solver's solution.

use std::borrow::Cow;

use thiserror::Error;

/// The longest piece of input text an error message quotes, characters.
pub const ECHO_CHARS: usize = 40;

/// `text` as an error message quotes it: at most [`ECHO_CHARS`] characters, longer text cut
/// and ended with `…` (a 10⁶-character bad field must not be echoed whole; issue 21).
pub fn clip(text: &str) -> Cow<'_, str> {
    clip_to(text, ECHO_CHARS)
}

/// [`clip`] to at most `max_chars` characters.
pub fn clip_to(text: &str, max_chars: usize) -> Cow<'_, str> {
    match text.char_indices().nth(max_chars) {
        None => Cow::Borrowed(text),
        Some((cut, _)) => Cow::Owned(format!("{}…", &text[..cut])),
    }
}

/// A robot model that cannot be loaded or validated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Io {
        /// File name as given.
        file: String,
        /// Operating-system reason.
        reason: String,
    },
    /// TOML syntax error, unknown key, missing key or wrong type.
    #[error("{file}: {reason}")]
    Parse {
        /// File name as given (or the built-in robot's name).
        file: String,
        /// The parser's message (names the key and the line).
        reason: String,
    },
    /// A value that parses but is not a valid robot.
    #[error("{file}: field `{field}`: {reason}")]
    Invalid {
        /// File name as given.
        file: String,
        /// The offending field, e.g. `cables[3].anchor_m`.
        field: String,
        /// Why it is rejected.
        reason: String,
    },
    /// Neither a built-in robot name nor an existing file.
    #[error("unknown robot `{name}`: not a built-in robot ({builtins}) and no such file")]
    UnknownRobot {
        /// What was asked for.
        name: String,
        /// Comma-separated built-in names.
        builtins: String,
    },
}

/// A pose (or another per-row input) that cannot be used with a robot.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PoseError {
    /// Wrong number of components.
    #[error("expected {expected} values, got {got}")]
    DimensionMismatch {
        /// Expected count.
        expected: usize,
        /// Count received.
        got: usize,
    },
    /// NaN or infinity.
    #[error("component `{component}` is not a finite number ({value})")]
    NotFinite {
        /// Name of the component (`x`, `rz`, `L3`, …).
        component: String,
        /// The value.
        value: f64,
    },
    /// A component the motion pattern does not have is non-zero.
    #[error("component `{component}` = {value} must be 0 for motion pattern {motion}")]
    NotInMotionPattern {
        /// Name of the component.
        component: String,
        /// The value.
        value: f64,
        /// Motion pattern name.
        motion: String,
    },
    /// A cable attachment coincides with its anchor at this pose.
    #[error("cable {cable} has zero length at this pose (platform point on the anchor)")]
    ZeroLengthCable {
        /// Cable index.
        cable: usize,
    },
    /// A platform point inside its cable's guide pulley (no cable can leave the pulley
    /// towards it).
    #[error("cable {cable}: the platform point is inside its pulley")]
    InsidePulley {
        /// Cable index.
        cable: usize,
    },
}

/// A trajectory (path, time scaling or sampling) that cannot be planned.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrajectoryError {
    /// A parameter outside its range, e.g. a non-positive radius or velocity.
    #[error("trajectory parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter, e.g. `radius_m`, `nodes`, `waypoints[2]`.
        name: String,
        /// Why it is rejected.
        reason: String,
    },
}
