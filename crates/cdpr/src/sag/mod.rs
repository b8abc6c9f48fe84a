//! Sag-aware robot-level problems (SPEC §3.4, §3.5): the equilibrium a set of catenary end
//! forces leaves, the coupled inverse kinematics (catenary shapes and platform equilibrium
//! solved together), and the forward geometrico-static problem with sagging cables.

pub mod anderson;
mod coupled;
mod forward;

pub use coupled::{CoupledOutcome, CoupledProblem, CoupledSettings, CoupledSolver, CoupledStatus};
pub use forward::{sagging_fk, SagFkSettings, SagFkSolution};

use nalgebra::{Vector3, Vector6};

use crate::Robot;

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

/// `‖Σ_i [f_i ; (R b_i) × f_i] + w‖₂` over the motion pattern's rows: the equilibrium residual
/// left by the cable forces `f_i` (N, in B) applied at the platform points, with `w` the full
/// six-component external wrench.
pub fn equilibrium_residual(
    robot: &Robot,
    rb: &[Vector3<f64>],
    forces: &[Vector3<f64>],
    w6: &Vector6<f64>,
) -> f64 {
    let mut total = *w6;
    for (r, f) in rb.iter().zip(forces) {
        let m = r.cross(f);
        for k in 0..3 {
            total[k] += f[k];
            total[k + 3] += m[k];
        }
    }
    robot
        .motion()
        .rows()
        .iter()
        .map(|&k| total[k] * total[k])
        .sum::<f64>()
        .sqrt()
}
