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
//! the eliminating method again. A pose is a rest pose when the method converged there and
//! its stiffness is positive definite ([`super::is_stable_equilibrium`]); a converged
//! equilibrium that is not stable is reported [`FkStatus::Unstable`], never `converged`.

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
        match self.stability(solvers, &mut out) {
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
