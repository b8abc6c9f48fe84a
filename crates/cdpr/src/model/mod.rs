//! Robot models: the TOML file users edit ([`RobotSpec`]) and the validated, immutable
//! [`Robot`] every algorithm takes. See SPEC §2.

mod builtin;
pub mod import;
mod material;
pub(crate) mod motion;
mod pulley;
mod robot;
mod spec;
mod validate;
mod winch;

/// The largest accepted tension bound, N (10⁹ N, the weight of 100 000 t: beyond the
/// breaking load of any cable). The validator rejects a larger `tension_max_n`, and the
/// tension solvers report larger bounds as invalid input: with `τ_ref = mid` the closed forms
/// subtract numbers of that size, and far beyond it (10¹⁵⁴ N) their squares overflow — a
/// bound of 10¹² N let `ok` rows fall 0.85 N short of `tension_min_n` (issue 21, F4).
pub const MAX_TENSION_N: f64 = 1e9;

pub use builtin::{builtin, builtin_names, load_robot};
pub use material::Material;
pub use motion::Motion;
pub use pulley::Pulley;
pub use robot::{Cable, CableProperties, Platform, Robot};
pub use spec::{CableDefaultsSpec, CableSpec, PlatformSpec, PulleySpec, RobotSpec, WinchSpec};
pub use winch::Winch;
