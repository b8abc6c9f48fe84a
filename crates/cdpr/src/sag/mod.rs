//! Sag-aware robot-level problems (SPEC §3.4, §3.5, §7.5): the equilibrium a set of catenary
//! end forces leaves and its pose Jacobian ([`equilibrium`]), the coupled inverse kinematics
//! (catenary shapes and platform equilibrium solved together), the forward
//! geometrico-static problem with sagging cables, and the tangent stiffness ([`stiffness`]).

pub mod anderson;
mod coupled;
pub mod equilibrium;
mod forward;
pub mod stiffness;

pub use coupled::{CoupledOutcome, CoupledSettings, CoupledSolver, CoupledStatus};
pub use equilibrium::equilibrium_residual;
pub use forward::{sagging_fk, SagFkSettings, SagFkSolution};

use crate::cable::{CableModel, CableParams, CableSolver};
use crate::Robot;

/// How the cable model and the tension distribution are combined (`--coupling`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Coupling {
    /// The thesis: straight IK → tension method on the straight `A` → per-cable model with
    /// `τ_i` as the platform-end tension. Leaves an equilibrium residual (the catenary end
    /// forces are not along `u_i`).
    Decoupled,
    /// Catenary shapes and platform equilibrium together: `A_cat(τ) τ + w = 0`, redundancy
    /// resolved by the tension method's objective (see [`CoupledSolver`]).
    Coupled,
}

impl Coupling {
    /// `decoupled`, `coupled`.
    pub fn name(self) -> &'static str {
        match self {
            Coupling::Decoupled => "decoupled",
            Coupling::Coupled => "coupled",
        }
    }

    /// Parses `decoupled` / `coupled`.
    pub fn from_name(s: &str) -> Option<Coupling> {
        [Coupling::Decoupled, Coupling::Coupled]
            .into_iter()
            .find(|c| c.name() == s)
    }
}

/// One [`CableSolver`] per cable of `robot` with `model`.
pub fn cable_solvers(robot: &Robot, model: CableModel) -> Vec<CableSolver> {
    robot
        .cables
        .iter()
        .map(|c| {
            CableSolver::new(
                model,
                CableParams::from_properties(&c.props, &robot.gravity_m_s2),
            )
        })
        .collect()
}
