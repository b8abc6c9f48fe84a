//! Sag-aware robot-level problems (SPEC §3.4, §3.5, §7.5): the equilibrium a set of catenary
//! end forces leaves and its pose Jacobian ([`equilibrium`]), the coupled inverse kinematics
//! (catenary shapes and platform equilibrium solved together), the forward
//! geometrico-static problem with sagging cables, and the tangent stiffness ([`stiffness`]).

mod coupled;
pub mod equilibrium;
mod extrapolate;
mod forward;
pub mod stiffness;

pub use coupled::{CoupledOutcome, CoupledProblem, CoupledSettings, CoupledSolver, CoupledStatus};
pub use equilibrium::equilibrium_residual;
pub use forward::{is_stable_equilibrium, sagging_fk, SagFkSettings, SagFkSolution, SagFkSolver};

use crate::cable::CableSolution;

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

/// The larger-end upper bound of the sag-aware pipelines (SPEC §1: `τ_max` limits the larger
/// of a cable's two end tensions — for a cable hanging from a high anchor the anchor end,
/// which also carries the cable's weight; `τ_min` limits the platform-end tension). Given
/// the solved `cables` at the platform-end `tensions_n`, writes into `upper` the platform-end
/// bounds `τ_max,i − max(0, τ_a,i − τ_i)` that put each anchor end at `τ_max` at most (never
/// below `tension_min_n`), and returns the cable whose larger end exceeds its bound most by
/// more than `1e-10 (1 + τ_max)` N, with that end tension; `None` if all are within. Cables
/// without an anchor-end tension (massless, surrogates: NaN) are taken as within.
pub fn larger_end_excess(
    tension_min_n: &[f64],
    tension_max_n: &[f64],
    tensions_n: &[f64],
    cables: &[CableSolution],
    upper: &mut [f64],
) -> Option<(usize, f64)> {
    let mut worst: Option<(usize, f64)> = None;
    let mut worst_excess = 0.0;
    for (i, c) in cables.iter().enumerate() {
        let (tau, ta, hi) = (tensions_n[i], c.tension_anchor_n, tension_max_n[i]);
        let excess = if ta.is_finite() {
            (ta - tau).max(0.0)
        } else {
            0.0
        };
        upper[i] = (hi - excess).max(tension_min_n[i]);
        let over = tau.max(ta) - hi;
        if over > 1e-10 * (1.0 + hi.abs()) && over > worst_excess {
            worst_excess = over;
            worst = Some((i, tau.max(ta)));
        }
    }
    worst
}
