//! One start of the rest-pose searches that run the eliminating method (the massless
//! elastic model's, `elastic.rs`, and every model's over guide pulleys, `over_pulleys.rs`):
//! the method from the start; a stable equilibrium is a rest pose; off an unstable one the
//! energy descent both ways along its most negative stiffness, and from the start itself
//! ([`StartDescent`]); each end polished by the method and kept if it is a new stable rest
//! pose. Inextensible catenaries, where the method finds no equilibrium from a start, first
//! go through the stiffening cables (`over_pulleys.rs` docs): this search from the start with
//! the stiff cables of each ladder's first stage, its rest poses carried up the ladder.

use super::descent::{descend, instability};
use super::{eliminated, eliminated_at, pose_gap, rest_tolerance, SagFkSettings, SagFkSolution};
use crate::cable::CableModel;
use crate::kinematics::{FkSolution, FkStatus};
use crate::statics::Load;
use crate::{Pose, Robot};

/// When a start's own energy descent runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum StartDescent {
    /// Always, before the descents off an unstable equilibrium (the massless elastic search:
    /// its first answer stays the one the descent from the start gives).
    First,
    /// Only where the method's own equilibrium and the descents off it give no rest pose
    /// (over pulleys).
    Fallback,
}

/// How a start where inextensible catenaries find no equilibrium goes through the stiffening
/// cables (`over_pulleys.rs` docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Stiffen {
    /// Not at all.
    No,
    /// Each ladder from the start (the method at every stage: from a guess, whose basin it
    /// keeps).
    Ladder,
    /// The search with the stiff cables of each ladder's first stage (its descents
    /// included), each rest pose it finds carried up the rest of the ladder.
    Search,
}

/// The first exponents `k` of the stiffening cables' ladders (module docs): from `EA = 10⁵ ‖w‖`
/// (stretch ~1e-5) and `10⁸ ‖w‖`. (Random pulley robots, seed 17: ladders from 10² or
/// 10³ end at other rest poses; from 10⁷ or stiffer alone they find fewer.)
pub(super) const STIFFENING_STARTS: [i32; 2] = [5, 8];

/// `solvers` (inextensible catenaries) made elastic catenaries of axial stiffness
/// `EA = 10^k w` (the stiffening cables, `over_pulleys.rs` docs).
fn stiffening(
    solvers: &[crate::cable::CableSolver],
    w: f64,
    k: i32,
) -> Vec<crate::cable::CableSolver> {
    let ea = w * 10f64.powi(k);
    (solvers.iter())
        .map(|base| {
            let mut s = *base;
            s.model = CableModel::ElasticCatenary;
            s.params = crate::cable::CableParams::new(base.params.weight_per_m_n, Some(ea));
            s
        })
        .collect()
}

/// The state of one search (module docs).
pub(super) struct Search<'a> {
    robot: &'a Robot,
    lengths_m: &'a [f64],
    load: &'a Load,
    straight: &'a FkSolution,
    settings: &'a SagFkSettings,
    /// The distinct stable rest poses found, in order.
    pub rests: Vec<SagFkSolution>,
    /// The first start's outcome that is no rest pose (an unconverged or unstable one).
    pub first_miss: Option<SagFkSolution>,
    pub iterations: usize,
}

impl<'a> Search<'a> {
    /// A search with nothing found yet.
    pub(super) fn new(
        robot: &'a Robot,
        lengths_m: &'a [f64],
        load: &'a Load,
        straight: &'a FkSolution,
        settings: &'a SagFkSettings,
    ) -> Search<'a> {
        Search {
            robot,
            lengths_m,
            load,
            straight,
            settings,
            rests: Vec::new(),
            first_miss: None,
            iterations: 0,
        }
    }
    /// The eliminating method from `from`; where some cable cannot reach there, from the
    /// straight fit (of shorter lengths) instead only if `retry` (the search's first start:
    /// a later start would repeat its work).
    fn eliminate_from(
        &mut self,
        solvers: &[crate::cable::CableSolver],
        from: &Pose,
        retry: bool,
    ) -> SagFkSolution {
        let (robot, lengths, load, settings) =
            (self.robot, self.lengths_m, self.load, self.settings);
        let out = if retry {
            eliminated(
                robot,
                solvers,
                lengths,
                load,
                Some(from),
                self.straight,
                settings,
            )
        } else {
            eliminated_at(robot, solvers, lengths, load, from, settings)
        };
        self.iterations += out.iterations;
        out
    }

    /// The eliminating method from `from` alone (a polish, a stage of the stiffening cables).
    fn eliminate(&mut self, solvers: &[crate::cable::CableSolver], from: &Pose) -> SagFkSolution {
        self.eliminate_from(solvers, from, false)
    }

    /// Inextensible catenaries: the stable rest pose the stiffening cables (`over_pulleys.rs`
    /// docs) carry `from` to — the eliminating method with the cables elastic catenaries of
    /// axial stiffness `EA = 10^k w` (`k` = `k0`, `k0` + 2, … ≤ 16), each stage from the last
    /// one's pose, then with the inextensible cables —, or `None`.
    fn stiffened(
        &mut self,
        solvers: &[crate::cable::CableSolver],
        from: &Pose,
        w: f64,
        k0: i32,
    ) -> Option<SagFkSolution> {
        let mut pose = *from;
        for k in (k0..=16).step_by(2) {
            let out = self.eliminate(&stiffening(solvers, w, k), &pose);
            if !out.residual.is_finite() {
                return None;
            }
            pose = out.pose;
        }
        let mut polished = self.eliminate(solvers, &pose);
        matches!(self.stability(solvers, &mut polished), Some(None)).then_some(polished)
    }

    /// Whether the method's outcome `out` is an equilibrium and a stable one: `Some(None)`
    /// yes, `Some(Some(d))` unstable along `d`, `None` no equilibrium (or no cable solution
    /// there). An outcome that stopped without converging (no decrease of the residual, or
    /// the iteration cap) at a stable pose that its stiffness pins down to the method's own
    /// stall tolerance — residual over the smallest stiffness ≤ `1e3 · step_tolerance` —
    /// is converged over pulleys: the residual is the floor of the per-cable solves (a taut
    /// inextensible catenary over a pulley turns its `1e-13` length round-off into
    /// millinewtons).
    fn stability(
        &self,
        solvers: &[crate::cable::CableSolver],
        out: &mut SagFkSolution,
    ) -> Option<Option<[f64; 6]>> {
        let stalled = self.robot.has_pulleys()
            && matches!(out.status, FkStatus::Singular | FkStatus::MaxIterations)
            && out.residual.is_finite();
        if out.status != FkStatus::Converged && !stalled {
            return None;
        }
        let (dir, smallest) =
            instability(self.robot, solvers, self.lengths_m, self.load, &out.pose)?;
        if out.status == FkStatus::Converged {
            return Some(dir);
        }
        let pinned =
            smallest > 0.0 && out.residual / smallest <= 1e3 * self.settings.step_tolerance;
        (dir.is_none() && pinned).then(|| {
            out.status = FkStatus::Converged;
            None
        })
    }

    /// Keeps `out` as a rest pose unless one within 1e-6 is known; the new rest poses.
    fn keep(&mut self, out: SagFkSolution, new: &mut Vec<SagFkSolution>) {
        if self
            .rests
            .iter()
            .all(|r| pose_gap(&r.pose, &out.pose) > 1e-6)
        {
            new.push(out.clone());
            self.rests.push(out);
        }
    }

    /// The descent from `from` (first along `direction`), polished: a rest pose or `None`.
    fn rest_from(
        &mut self,
        solvers: &[crate::cable::CableSolver],
        from: &Pose,
        direction: Option<[f64; 6]>,
        tolerance_n: f64,
    ) -> Option<SagFkSolution> {
        let (robot, lengths, load) = (self.robot, self.lengths_m, self.load);
        let q = from.to_array();
        let (rest, _) = descend(
            robot,
            solvers,
            lengths,
            load,
            &q,
            direction,
            tolerance_n,
            self.settings,
            &mut self.iterations,
        )?;
        let mut polished = self.eliminate(solvers, &Pose::from_slice(&rest).ok()?);
        matches!(self.stability(solvers, &mut polished), Some(None)).then_some(polished)
    }

    /// One start (module docs): the rest poses it finds that were not known. `first`: the
    /// search's first start (where some cable cannot reach, the method retries from the
    /// straight fit); `stiffen`: how inextensible catenaries that find no equilibrium from it
    /// go through the stiffening cables.
    pub(super) fn run_start(
        &mut self,
        solvers: &[crate::cable::CableSolver],
        start: &Pose,
        descent: StartDescent,
        first: bool,
        stiffen: Stiffen,
    ) -> Vec<SagFkSolution> {
        let mut new = Vec::new();
        let mut out = self.eliminate_from(solvers, start, first);
        let tol = rest_tolerance(self.robot, start, self.load);
        let mut found = false;
        let verdict = self.stability(solvers, &mut out);
        let inextensible = solvers.iter().all(|s| s.model == CableModel::Catenary);
        if verdict.is_none() && inextensible && stiffen != Stiffen::No {
            // No equilibrium from here (or no evaluation at all): the rest poses of each
            // ladder's first stage (this search with its stiff cables, their descents
            // included), each carried up the rest of its ladder.
            let w = crate::statics::external_wrench(self.robot, &start.rotation(), self.load)
                .norm()
                .max(1.0);
            for k0 in STIFFENING_STARTS {
                if stiffen == Stiffen::Ladder {
                    if let Some(rest) = self.stiffened(solvers, start, w, k0) {
                        self.keep(rest, &mut new);
                        found = true;
                    }
                    continue;
                }
                let stiff = stiffening(solvers, w, k0);
                let (robot, lengths, load) = (self.robot, self.lengths_m, self.load);
                let mut first = Search::new(robot, lengths, load, self.straight, self.settings);
                let rests =
                    first.run_start(&stiff, start, StartDescent::Fallback, false, Stiffen::No);
                self.iterations += first.iterations;
                for rest in rests {
                    if let Some(rest) = self.stiffened(solvers, &rest.pose, w, k0 + 2) {
                        self.keep(rest, &mut new);
                        found = true;
                    }
                }
            }
            if found {
                return new;
            }
        }
        let direction = match verdict {
            Some(None) => {
                self.keep(out, &mut new);
                return new;
            }
            Some(Some(dir)) => {
                out.status = FkStatus::Unstable;
                Some(dir)
            }
            None => None,
        };
        if descent == StartDescent::First {
            if let Some(rest) = self.rest_from(solvers, start, None, tol) {
                self.keep(rest, &mut new);
                found = true;
            }
        }
        if let Some(dir) = direction {
            // An unstable equilibrium: the energy falls both ways off it.
            for sign in [1.0, -1.0] {
                let d = dir.map(|x| sign * x);
                if let Some(rest) = self.rest_from(solvers, &out.pose, Some(d), tol) {
                    self.keep(rest, &mut new);
                    found = true;
                }
            }
        }
        if descent == StartDescent::Fallback && !found {
            if let Some(rest) = self.rest_from(solvers, start, None, tol) {
                self.keep(rest, &mut new);
                found = true;
            }
        }
        if !found && self.first_miss.is_none() {
            self.first_miss = Some(out);
        }
        new
    }
}
