#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod cable;
pub mod calibration;
pub mod control;
pub mod dynamics;
pub mod error;
pub mod kinematics;
pub mod model;
pub mod pipeline;
pub mod request;
pub mod sag;
pub mod shard;
pub mod simulation;
pub mod statics;
pub mod stiffness;
pub mod stream;
pub mod surrogate;
pub mod tension;
pub mod trajectory;
pub mod vocab;
pub mod workspace;

pub use error::{ModelError, PoseError, TrajectoryError};
pub use kinematics::{Pose, StraightIk};
pub use model::{Cable, CableProperties, Material, Motion, Platform, Robot, RobotSpec};
