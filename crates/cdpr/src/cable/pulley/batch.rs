//! [`PulleyBatch`]: the given-tension solves of a pose's cables over their pulleys with their
//! Newton steps in lockstep (one step of each cable in turn), as
//! [`crate::cable::TensionBatch`] does for cables without pulleys: the long dependency chains
//! of independent cables (square roots, divisions, the 4 × 4 step) then overlap in the CPU
//! instead of following one another. Bit for bit what [`super::solve_tension_at`] gives
//! cable by cable.

use nalgebra::{Vector3, Vector4};

use super::span::{SpanNewton, SpanSystem};
use super::{solve_tension, solve_tension_at, Given, PulleyCable, PulleySolution};
use crate::cable::trda::LaneState;
use crate::cable::{CablePlane, CableSolver, CableStatus};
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

/// One cable of a [`PulleyBatch::solve_tension`]: its span system and Newton iteration,
/// updated in place.
#[derive(Debug)]
struct Lane {
    sys: Option<SpanSystem>,
    /// The straight free span's plane.
    plane: CablePlane,
    /// The start (unscaled unknowns).
    start: Vector4<f64>,
    newton: SpanNewton,
    state: LaneState,
}

impl Default for Lane {
    fn default() -> Lane {
        Lane {
            sys: None,
            plane: CablePlane {
                anchor_m: Vector3::zeros(),
                x_hat: Vector3::x(),
                z_hat: Vector3::z(),
                x_m: 0.0,
                z_m: 0.0,
            },
            start: Vector4::zeros(),
            newton: SpanNewton::General(Default::default()),
            state: LaneState::Scalar,
        }
    }
}

impl Lane {
    /// The span system and its straight plane where [`super::solve_tension_at`] starts with
    /// Newton; `false` where it does not (a massless model, a non-positive tension, no
    /// straight plane).
    fn prepare(
        &mut self,
        cable: &PulleyCable,
        point: &Vector3<f64>,
        g: &PulleyGeometry,
        tension_n: f64,
    ) -> bool {
        let solver = cable.solver;
        let (w, c) = solver.model.effective(&solver.params);
        if !(tension_n.is_finite() && tension_n > 0.0 && w != 0.0) {
            return false;
        }
        let sys = self.sys.insert(SpanSystem::new(
            cable,
            point,
            g,
            Given::Tension(tension_n),
            w,
            c,
        ));
        sys.straight_plane(g).map(|p| self.plane = p).is_some()
    }

    /// The first start of [`super::solve_tension_at`]'s Newton iteration: the warm one,
    /// else the physical guess; `false` if neither is finite.
    fn guess(&mut self, g: &PulleyGeometry, warm: Option<&PulleySolution>) -> bool {
        let Some(sys) = &self.sys else {
            return false;
        };
        let finite = |x: &Vector4<f64>| x.iter().all(|v| v.is_finite());
        let x0 = (sys.warm_guess(warm).filter(finite))
            .or_else(|| sys.physical_guess(&self.plane, g).filter(finite));
        x0.map(|x0| self.start = x0).is_some()
    }
}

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
            self.lanes.resize_with(count, Lane::default);
        }
        let lanes = &mut self.lanes[..count];
        let cable = |i: usize| PulleyCable::of(&inputs.cables[i], &inputs.solvers[i], inputs.up);
        // Each phase runs in its own pass over the lanes: shorter stretches of code per lane,
        // so that the CPU overlaps more of neighbouring lanes' dependency chains.
        for (i, lane) in lanes.iter_mut().enumerate() {
            lane.state = LaneState::Scalar;
            let (Some(c), Some(g)) = (cable(i), &inputs.geometries[i]) else {
                continue;
            };
            if lane.prepare(&c, &inputs.points_m[i], g, inputs.tensions_n[i]) {
                lane.state = LaneState::Running;
            }
        }
        for (i, lane) in lanes.iter_mut().enumerate() {
            if let (LaneState::Running, Some(g)) = (lane.state, &inputs.geometries[i]) {
                if !lane.guess(g, out[i].as_ref().filter(|_| warm)) {
                    lane.state = LaneState::Scalar;
                }
            }
        }
        for lane in lanes.iter_mut() {
            if let (LaneState::Running, Some(sys)) = (lane.state, &lane.sys) {
                if !lane.newton.restart(sys, &lane.start) {
                    lane.state = LaneState::Scalar;
                }
            }
        }
        let mut running = true;
        while running {
            running = false;
            for (lane, solver) in lanes.iter_mut().zip(inputs.solvers) {
                let (LaneState::Running, Some(sys)) = (lane.state, &lane.sys) else {
                    continue;
                };
                lane.state = match lane.newton.propose(sys, &solver.settings.dogleg) {
                    Some(false) => LaneState::Running,
                    Some(true) => LaneState::Converged,
                    None => LaneState::Scalar,
                };
            }
            for lane in lanes.iter_mut() {
                let (LaneState::Running, Some(sys)) = (lane.state, &lane.sys) else {
                    continue;
                };
                match lane.newton.try_trial(sys) {
                    Some(()) => running = true,
                    None => lane.state = LaneState::Scalar,
                }
            }
        }
        for (i, lane) in lanes.iter().enumerate() {
            let Some(c) = cable(i) else {
                continue;
            };
            if let (LaneState::Converged, Some(sys)) = (lane.state, &lane.sys) {
                if let Some((x, residual, iterations)) = lane.newton.converged(sys) {
                    out[i] = Some(sys.finish(&c, x, CableStatus::Converged, residual, iterations));
                    continue;
                }
            }
            let (point, tau) = (&inputs.points_m[i], inputs.tensions_n[i]);
            let start = out[i].as_ref().filter(|_| warm);
            let sol = match &inputs.geometries[i] {
                Some(g) => solve_tension_at(&c, point, g, tau, start),
                None => solve_tension(&c, point, tau, start),
            };
            out[i] = Some(sol);
        }
    }
}
