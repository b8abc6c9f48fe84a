//! Robot models: the TOML file users edit ([`RobotSpec`]) and the validated, immutable
//! [`Robot`] every algorithm takes. See SPEC §2.

mod builtin;
mod material;
pub(crate) mod motion;
mod pulley;
mod robot;
mod spec;
mod validate;
mod winch;

pub use builtin::{builtin, builtin_names, load_robot};
pub use material::Material;
pub use motion::Motion;
pub use pulley::Pulley;
pub use robot::{Cable, CableProperties, Platform, Robot};
pub use spec::{CableDefaultsSpec, CableSpec, PlatformSpec, PulleySpec, RobotSpec, WinchSpec};
pub use winch::Winch;
