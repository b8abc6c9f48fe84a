//! [`SagModel`]: the per-cable stage of the pose → joint-command pipeline, "given each
//! cable's end point and platform-end tension, what does it look like": the exact solvers
//! ([`ExactSag`]: TRDA on eq. 4.38 / Irvine, or the massless closed forms) and the ANFIS
//! surrogates (ICSPA, CSPA, in [`crate::surrogate`]) implement it, so the pipeline, the
//! trajectory, the simulation and the stream call one interface whatever the model.

use std::any::Any;
use std::fmt::Debug;

use super::{CableModel, CableParams, CablePlane, CableSolution, CableSolver, TensionBatch};
use crate::Robot;

/// What every cable of one pose is given.
#[derive(Debug, Clone, Copy)]
pub struct SagInputs<'a> {
    /// The pose `[x, y, z, rx, ry, rz]` (a per-robot surrogate predicts from it).
    pub pose: &'a [f64; 6],
    /// Each cable's vertical plane (anchor → platform point).
    pub planes: &'a [CablePlane],
    /// Each cable's chord `L_s`, m.
    pub chords_m: &'a [f64],
    /// Each cable's platform-end tension `τ_i`, N.
    pub tensions_n: &'a [f64],
    /// Each cable's weight per metre and axial stiffness.
    pub params: &'a [CableParams],
}

/// Per-thread scratch of a [`SagModel`] (made by [`SagModel::scratch`]; opaque to callers).
pub type SagScratch = Box<dyn Any + Send>;

/// A model of the cables' shapes for given end points and platform-end tensions.
///
/// Implementations are immutable and shared between threads; per-thread buffers live in the
/// [`SagScratch`] the caller owns.
pub trait SagModel: Debug + Send + Sync {
    /// The model's name in reports (`straight`, `catenary`, `icspa`, `cspa`, …).
    fn name(&self) -> &'static str;

    /// The exact physics this model is, or `None` for a surrogate (which the coupled
    /// pipeline cannot use: it gives no end-force direction).
    fn exact_model(&self) -> Option<CableModel>;

    /// Why the model cannot be used for `robot` (e.g. a per-robot surrogate trained for
    /// another cable count), or `Ok`.
    fn check(&self, robot: &Robot) -> Result<(), String>;

    /// A fresh scratch for [`SagModel::solve`].
    fn scratch(&self) -> SagScratch;

    /// Fills `out[i]` with cable `i`'s solution for `inputs`. With `warm`, `out` holds the
    /// previous pose's solutions and a model may start from them (faster along a
    /// trajectory; the result is the same to round-off). Returns `Some(in_domain)` for a
    /// surrogate (whether every input was inside its training domain), `None` for exact
    /// models. A cable that cannot be solved gets a non-converged status.
    fn solve(
        &self,
        inputs: &SagInputs,
        warm: bool,
        scratch: &mut SagScratch,
        out: &mut [CableSolution],
    ) -> Option<bool>;
}

/// Two models are equal when they are the same object (a shared surrogate): settings that
/// hold an `Arc<dyn SagModel>` compare equal when they share it.
impl PartialEq for dyn SagModel {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::addr_eq(self, other)
    }
}

/// The exact cable models (SPEC §3.3) as a [`SagModel`]: one [`CableSolver`] per cable.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactSag {
    model: CableModel,
    solvers: Vec<CableSolver>,
}

impl ExactSag {
    /// The solvers of `robot`'s cables with `model`.
    pub fn new(robot: &Robot, model: CableModel) -> ExactSag {
        ExactSag {
            model,
            solvers: cable_solvers(robot, model),
        }
    }

    /// The per-cable solvers.
    pub fn solvers(&self) -> &[CableSolver] {
        &self.solvers
    }
}

/// One [`CableSolver`] per cable of `robot` with `model`.
pub fn cable_solvers(robot: &Robot, model: CableModel) -> Vec<CableSolver> {
    robot
        .cables()
        .iter()
        .map(|c| {
            CableSolver::new(
                model,
                CableParams::from_properties(&c.props, robot.gravity_m_s2()),
            )
        })
        .collect()
}

/// The scratch of [`ExactSag`]: the lockstep batch and its end points.
#[derive(Default)]
struct ExactScratch {
    batch: TensionBatch,
    ends: Vec<(f64, f64, f64)>,
}

impl SagModel for ExactSag {
    fn name(&self) -> &'static str {
        self.model.name()
    }

    fn exact_model(&self) -> Option<CableModel> {
        Some(self.model)
    }

    fn check(&self, robot: &Robot) -> Result<(), String> {
        if self.solvers.len() == robot.cable_count() {
            Ok(())
        } else {
            Err(format!(
                "{} cable solvers for a robot with {} cables",
                self.solvers.len(),
                robot.cable_count()
            ))
        }
    }

    fn scratch(&self) -> SagScratch {
        Box::new(ExactScratch::default())
    }

    fn solve(
        &self,
        inputs: &SagInputs,
        warm: bool,
        scratch: &mut SagScratch,
        out: &mut [CableSolution],
    ) -> Option<bool> {
        let ends = inputs
            .planes
            .iter()
            .zip(inputs.tensions_n)
            .map(|(p, &t)| (p.x_m, p.z_m, t));
        if warm {
            for (i, (x, z, tau)) in ends.enumerate() {
                let prev = &out[i];
                out[i] = if prev.status.is_converged() {
                    self.solvers[i].solve_tension_warm(x, z, tau, &prev.state())
                } else {
                    self.solvers[i].solve_tension(x, z, tau)
                };
            }
        } else {
            if !scratch.is::<ExactScratch>() {
                *scratch = self.scratch();
            }
            let s = scratch
                .downcast_mut::<ExactScratch>()
                .expect("scratch replaced above");
            s.ends.clear();
            s.ends.extend(ends);
            s.batch.solve_cold(&self.solvers, &s.ends, out);
        }
        None
    }
}
