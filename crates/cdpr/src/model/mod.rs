//! Robot models: the TOML file users edit ([`RobotSpec`]) and the validated, immutable
//! [`Robot`] every algorithm takes. See SPEC §2.

mod builtin;
pub mod import;
mod material;
pub(crate) mod motion;
mod robot;
mod spec;
mod validate;
mod winch;

pub use builtin::{builtin, builtin_names, load_robot};
pub use material::Material;
pub use motion::Motion;
pub use robot::{Cable, CableProperties, Platform, Robot};
pub use spec::{CableDefaultsSpec, CableSpec, PlatformSpec, RobotSpec, WinchSpec};
pub use winch::Winch;
