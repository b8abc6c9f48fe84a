//! The sagging forward problem of a robot with guide pulleys (SPEC §7.3), every model with a
//! force law (massless elastic, catenary, elastic catenary): the search of
//! [`super::SagFkSolver`] with the eliminating method (each cable's given-length solve over
//! its pulley at every trial pose; the joint Newton has no pulley physics) in place of the
//! joint Newton.
//!
//! **Starts.** Without a guess: the straight fit of the lengths, its alternative, the roots
//! of its closed-form estimate (a start within 1 cm of an earlier one skipped, and those
//! where no cable pulls against gravity), and the mirror tilt (angles negated) of each rest
//! pose they find — always for the massless elastic model, for the sagging ones where the
//! cables sag heavily or the pose is tilted far (as the heavy models' search without
//! pulleys). Every start is run: two distinct stable rest poses are
//! [`FkStatus::Ambiguous`], the second in [`SagFkSolution::alternative`]. With a guess: the
//! guess, then the straight fit from it; the first start that finds a rest pose ends the
//! search (the guess picks the basin: a trajectory's plant).
//!
//! **Per start.** The eliminating method; where it ends at an unstable equilibrium, the
//! energy descent (`descent.rs`) both ways along its most negative stiffness, and where it
//! ends at none (or both ways fail), the descent from the start; each rest pose polished by
//! the eliminating method again. Inextensible catenaries, where the eliminating method ends
//! at no equilibrium from a start (or cannot evaluate there at all): first the stiffening
//! cables (below). A pose is a rest pose when the method converged there and
//! its stiffness is positive definite ([`super::is_stable_equilibrium`]); a converged
//! equilibrium that is not stable is reported [`FkStatus::Unstable`], never `converged`.
//!
//! **Stiffening cables.** An inextensible catenary has no solution for its length where its
//! straight path over the pulley is longer, and a nearly taut one (`w·L/τ ~ 1e-4`) is only
//! `L (w·L/τ)²/24 ~ 1e-9 L` shorter than that path at its rest pose: the poses where every
//! cable can be evaluated are a sliver that the straight fit of the lengths misses by
//! millimetres, and the method stalls against its edge or cannot start. Elastic catenaries
//! reach everywhere: the method runs from the start with the cables made elastic of axial
//! stiffness `EA = 10^k ‖w‖`, `k` from [`STIFFENING_STARTS`] up to 16 in steps of 2, each
//! stage from the last one's pose (the stretch `τ L/EA` shrinks by 100 per stage, to below
//! the sliver's width), and the inextensible method polishes the last pose. Each ladder's
//! rest pose is kept (two distinct ones make the answer ambiguous).

use super::descent::{descend, instability};
use super::{
    eliminated, from_rests, mirror_tilt, pose_gap, push_start, rest_tolerance, sag_ratio,
    SagFkSettings, SagFkSolution, SagFkSolver, MIRROR_SAG_RATIO, MIRROR_TILT_RAD,
};
use crate::cable::CableModel;
use crate::kinematics::{FkSolution, FkStatus};
use crate::statics::Load;
use crate::{Pose, Robot};

impl SagFkSolver {
    /// The search of the module docs from `guess` (or the default starts: the straight fit
    /// `straight` and the closed-form `roots`).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn over_pulleys(
        &mut self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        guess: Option<&Pose>,
        straight: &FkSolution,
        roots: &[Option<Pose>; 2],
        settings: &SagFkSettings,
    ) -> SagFkSolution {
        let mut starts: Vec<Pose> = Vec::with_capacity(4);
        let candidates = match guess {
            Some(g) => [Some(*g), Some(straight.pose), None, None],
            None => [
                Some(straight.pose),
                straight.alternative,
                roots[0],
                roots[1],
            ],
        };
        for p in candidates.into_iter().flatten() {
            push_start(&mut starts, p);
        }
        let first_starts = starts.len();
        let mut search = Search {
            robot,
            lengths_m,
            load,
            straight,
            settings,
            rests: Vec::new(),
            first_miss: None,
            iterations: 0,
        };
        let mut k = 0;
        while k < starts.len() {
            let start = starts[k];
            k += 1;
            if search
                .rests
                .iter()
                .any(|r| pose_gap(&r.pose, &start) <= 1e-2)
                || self.ik.compute(robot, &start).is_err()
                || (guess.is_none() && k > 1 && self.pulls_up(robot) != Some(true))
            {
                continue;
            }
            let found = search.run_start(&self.solvers, &start);
            if guess.is_some() && !search.rests.is_empty() {
                break;
            }
            for rest in found {
                let heavy_sag = sag_ratio(robot, &rest.cables) > MIRROR_SAG_RATIO;
                let tilted = rest.pose.rotation().angle() > MIRROR_TILT_RAD;
                let elastic = self.model == CableModel::Elastic;
                if guess.is_none() && k <= first_starts && (elastic || heavy_sag || tilted) {
                    push_start(&mut starts, mirror_tilt(&rest.pose));
                }
            }
        }
        let Search {
            rests,
            first_miss,
            iterations,
            ..
        } = search;
        from_rests(rests, first_miss, straight, robot, iterations)
    }
}

/// The first exponents `k` of the stiffening cables' ladders (module docs): from `EA = 10⁵ ‖w‖`
/// (stretch ~1e-5) and `10⁸ ‖w‖`. (Random pulley robots, seed 17: ladders from 10² or
/// 10³ end at other rest poses; from 10⁷ or stiffer alone they find fewer.)
const STIFFENING_STARTS: [i32; 2] = [5, 8];

/// The state of one search (module docs).
struct Search<'a> {
    robot: &'a Robot,
    lengths_m: &'a [f64],
    load: &'a Load,
    straight: &'a FkSolution,
    settings: &'a SagFkSettings,
    /// The distinct stable rest poses found, in order.
    rests: Vec<SagFkSolution>,
    /// The first start's outcome that is no rest pose (an unconverged or unstable one).
    first_miss: Option<SagFkSolution>,
    iterations: usize,
}

impl Search<'_> {
    /// The eliminating method from `from`.
    fn eliminate(&mut self, solvers: &[crate::cable::CableSolver], from: &Pose) -> SagFkSolution {
        let out = eliminated(
            self.robot,
            solvers,
            self.lengths_m,
            self.load,
            Some(from),
            self.straight,
            self.settings,
        );
        self.iterations += out.iterations;
        out
    }

    /// Inextensible catenaries (module docs): the eliminating method from `from` with the
    /// cables made elastic catenaries of axial stiffness `EA = 10^k ‖w‖` (`k` = `k0`, `k0` + 2,
    /// … ≤ 16),
    /// each stage from the last one's pose; the last pose, or `None` where a stage cannot
    /// evaluate.
    fn stiffened(
        &mut self,
        solvers: &[crate::cable::CableSolver],
        from: &Pose,
        k0: i32,
    ) -> Option<Pose> {
        let w = crate::statics::external_wrench(self.robot, &from.rotation(), self.load)
            .norm()
            .max(1.0);
        let mut pose = *from;
        let mut stiff = solvers.to_vec();
        for k in (k0..=16).step_by(2) {
            let ea = w * 10f64.powi(k);
            for (s, base) in stiff.iter_mut().zip(solvers) {
                s.model = CableModel::ElasticCatenary;
                s.params = crate::cable::CableParams::new(base.params.weight_per_m_n, Some(ea));
            }
            let out = self.eliminate(&stiff, &pose);
            if !out.residual.is_finite() {
                return None;
            }
            pose = out.pose;
        }
        Some(pose)
    }

    /// Whether the method's outcome `out` is an equilibrium and a stable one: `Some(None)`
    /// yes, `Some(Some(d))` unstable along `d`, `None` no equilibrium (or no cable solution
    /// there). An outcome that stopped without converging (no decrease of the residual, or
    /// the iteration cap) at a stable pose that its stiffness pins down to the method's own
    /// stall tolerance — residual over the smallest stiffness ≤ `1e3 · step_tolerance` —
    /// is converged: the residual is the floor of the per-cable solves (a taut inextensible
    /// catenary over a pulley turns its `1e-13` length round-off into millinewtons).
    fn stability(
        &self,
        solvers: &[crate::cable::CableSolver],
        out: &mut SagFkSolution,
    ) -> Option<Option<[f64; 6]>> {
        let stalled = matches!(out.status, FkStatus::Singular | FkStatus::MaxIterations)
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

    /// One start (module docs): the rest poses it finds that were not known.
    fn run_start(
        &mut self,
        solvers: &[crate::cable::CableSolver],
        start: &Pose,
    ) -> Vec<SagFkSolution> {
        let mut new = Vec::new();
        let mut out = self.eliminate(solvers, start);
        let tol = rest_tolerance(self.robot, start, self.load);
        let mut found = false;
        let mut verdict = self.stability(solvers, &mut out);
        let inextensible = solvers.iter().all(|s| s.model == CableModel::Catenary);
        if verdict.is_none() && inextensible {
            // No equilibrium from here (or no evaluation at all): the stiffening cables' poses,
            // polished by the eliminating method.
            for k0 in STIFFENING_STARTS {
                let Some(p) = self.stiffened(solvers, start, k0) else {
                    continue;
                };
                let mut polished = self.eliminate(solvers, &p);
                match self.stability(solvers, &mut polished) {
                    Some(None) => {
                        self.keep(polished, &mut new);
                        found = true;
                    }
                    Some(v) if verdict.is_none() => (out, verdict) = (polished, Some(v)),
                    _ => {}
                }
            }
            if found {
                return new;
            }
        }
        match verdict {
            Some(None) => {
                self.keep(out, &mut new);
                return new;
            }
            Some(Some(dir)) => {
                // An unstable equilibrium: the energy falls both ways off it.
                out.status = FkStatus::Unstable;
                for sign in [1.0, -1.0] {
                    let d = dir.map(|x| sign * x);
                    if let Some(rest) = self.rest_from(solvers, &out.pose, Some(d), tol) {
                        self.keep(rest, &mut new);
                        found = true;
                    }
                }
            }
            None => {}
        }
        if !found {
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
