//! Sag-aware robot-level problems (SPEC §3.4, §3.5, §7.5): the equilibrium a set of catenary
//! end forces leaves and its pose Jacobian ([`equilibrium`]), the coupled inverse kinematics
//! (catenary shapes and platform equilibrium solved together), the forward
//! geometrico-static problem with sagging cables, and the tangent stiffness ([`stiffness`]).

pub mod anderson;
mod coupled;
pub mod equilibrium;
mod forward;
pub mod stiffness;

pub use coupled::{CoupledOutcome, CoupledProblem, CoupledSettings, CoupledSolver, CoupledStatus};
pub use equilibrium::equilibrium_residual;
pub use forward::{sagging_fk, SagFkSettings, SagFkSolution};

crate::named_enum! {
    /// How the cable model and the tension distribution are combined (`--coupling`).
    pub enum Coupling: "coupling" {
        /// The thesis: straight IK → tension method on the straight `A` → per-cable model with
        /// `τ_i` as the platform-end tension. Leaves an equilibrium residual (the catenary end
        /// forces are not along `u_i`).
        Decoupled = "decoupled",
        /// Catenary shapes and platform equilibrium together: `A_cat(τ) τ + w = 0`, redundancy
        /// resolved by the tension method's objective (see [`CoupledSolver`]).
        Coupled = "coupled",
    }
}
