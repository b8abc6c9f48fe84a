//! [`PulleyBatch`]: the given-tension solves of a pose's cables over their pulleys with their
//! Newton steps in lockstep (one step of each cable in turn), as
//! [`crate::cable::TensionBatch`] does for cables without pulleys: the long dependency chains
//! of independent cables (integrals, 4 × 4 elimination) then overlap in the CPU instead of
//! following one another. Bit for bit what [`super::solve_tension_at`] gives cable by cable.

use nalgebra::{Vector3, Vector4};

use super::span::{SpanNewton, SpanSystem};
use super::{solve_tension, solve_tension_at, Given, PulleyCable, PulleySolution};
use crate::cable::{CableSolver, CableStatus};
use crate::kinematics::pulley::PulleyGeometry;
use crate::model::Cable;

/// What a pose's cables are given: per cable `i`, the robot's cable, its solver, its
/// platform point, the straight geometry over its pulley ([`crate::StraightIk`]'s, `None`
/// to compute it) and its platform-end tension.
#[derive(Debug, Clone, Copy)]
pub struct PulleyInputs<'a> {
    /// The robot's cables (those without a pulley are left to the caller).
    pub cables: &'a [Cable],
    /// Each cable's model and parameters.
    pub solvers: &'a [CableSolver],
    /// Unit vertical `ẑ = −g/|g|` ([`crate::cable::CablePlane::up`]).
    pub up: Vector3<f64>,
    /// Each cable's platform point `M`, B, m.
    pub points_m: &'a [Vector3<f64>],
    /// Each cable's straight pulley geometry at its platform point.
    pub geometries: &'a [Option<PulleyGeometry>],
    /// Each cable's platform-end tension `τ`, N.
    pub tensions_n: &'a [f64],
}

/// Scratch of [`PulleyBatch::solve_tension`], reused from pose to pose.
#[derive(Debug, Default)]
pub struct PulleyBatch {
    lanes: Vec<Lane>,
}

/// One cable's span system and Newton iteration, or `None` off the fast path (or when it
/// failed): that cable takes the whole scalar solve.
type Lane = Option<(SpanSystem, SpanNewton, bool)>;

impl PulleyBatch {
    /// Given-tension solves of every cable over a pulley into `out[i]` (cables without one
    /// are left as they are): [`super::solve_tension_at`] (or [`super::solve_tension`]
    /// without a geometry) from `out[i]` as the warm start when `warm`, with the Newton
    /// steps of all the cables in lockstep. A cable off that path (a massless model, an
    /// invalid input) or whose Newton phase fails takes the whole scalar solve. Solves the
    /// first `min` of the inputs' and `out`'s lengths.
    pub fn solve_tension(
        &mut self,
        inputs: &PulleyInputs,
        warm: bool,
        out: &mut [Option<PulleySolution>],
    ) {
        let count = (inputs.cables.len())
            .min(inputs.solvers.len())
            .min(inputs.points_m.len())
            .min(inputs.geometries.len())
            .min(inputs.tensions_n.len())
            .min(out.len());
        if self.lanes.len() < count {
            self.lanes.resize_with(count, || None);
        }
        let lanes = &mut self.lanes[..count];
        let cable = |i: usize| PulleyCable::of(&inputs.cables[i], &inputs.solvers[i], inputs.up);
        for (i, lane) in lanes.iter_mut().enumerate() {
            *lane = None;
            let (Some(c), Some(g)) = (cable(i), &inputs.geometries[i]) else {
                continue;
            };
            let start = out[i].as_ref().filter(|_| warm);
            let tau = inputs.tensions_n[i];
            *lane = newton_start(&c, &inputs.points_m[i], g, tau, start).map(|(s, n)| (s, n, false));
        }
        let mut running = true;
        while running {
            running = false;
            for (lane, solver) in lanes.iter_mut().zip(inputs.solvers) {
                let Some((sys, newton, done)) = lane else {
                    continue;
                };
                if *done {
                    continue;
                }
                match newton.advance(sys, &solver.settings.dogleg) {
                    Some(false) => running = true,
                    Some(true) => *done = true,
                    None => *lane = None,
                }
            }
        }
        for (i, lane) in lanes.iter().enumerate() {
            let Some(c) = cable(i) else {
                continue;
            };
            let fast = lane.as_ref().and_then(|(sys, newton, _)| {
                let (x, residual, iterations) = newton.converged(sys)?;
                Some(sys.finish(&c, x, CableStatus::Converged, residual, iterations))
            });
            let (point, tau) = (&inputs.points_m[i], inputs.tensions_n[i]);
            let sol = fast.unwrap_or_else(|| {
                let start = out[i].as_ref().filter(|_| warm);
                match &inputs.geometries[i] {
                    Some(g) => solve_tension_at(&c, point, g, tau, start),
                    None => solve_tension(&c, point, tau, start),
                }
            });
            out[i] = Some(sol);
        }
    }
}

/// The span system and its Newton iteration started where [`super::solve_tension_at`] starts
/// Newton (its first start: the warm one, else the physical guess); `None` where it does
/// not (a massless model, a non-positive tension, no straight plane, no finite start).
fn newton_start(
    cable: &PulleyCable,
    point: &Vector3<f64>,
    g: &PulleyGeometry,
    tension_n: f64,
    warm: Option<&PulleySolution>,
) -> Option<(SpanSystem, SpanNewton)> {
    let solver = cable.solver;
    let (w, c) = solver.model.effective(&solver.params);
    if !(tension_n.is_finite() && tension_n > 0.0 && w != 0.0) {
        return None;
    }
    let sys = SpanSystem::new(cable, point, g, Given::Tension(tension_n), w, c);
    let plane0 = sys.straight_plane(g)?;
    let finite = |x: &Vector4<f64>| x.iter().all(|v| v.is_finite());
    let x0 = match sys.warm_guess(warm).filter(finite) {
        Some(x) => x,
        None => sys.physical_guess(&plane0, g).filter(finite)?,
    };
    let newton = SpanNewton::start(&sys, &x0)?;
    Some((sys, newton))
}
