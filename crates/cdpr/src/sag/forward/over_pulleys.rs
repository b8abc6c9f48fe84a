//! The sagging forward problem of a robot with guide pulleys (SPEC §7.3), every model with a
//! force law (massless elastic, catenary, elastic catenary): the search of
//! [`super::SagFkSolver`] with the eliminating method (each cable's given-length solve over
//! its pulley at every trial pose; the joint Newton has no pulley physics) in place of the
//! joint Newton.
//!
//! **Starts.** Without a guess: the straight fit of the lengths, its alternative, the roots
//! of its closed-form estimate (a start within 1 cm of an earlier one skipped, and those
//! where no cable pulls against gravity). The massless elastic model adds the mirror tilt
//! (angles negated) of each rest pose they find; the sagging ones, around each rest pose
//! whose cables sag heavily or that is tilted far, the starts of the heavy models' search
//! without pulleys (at most 27 in all: the mirror tilt, the roll or the pitch alone negated,
//! the level pose and half the tilt, pushes along the softest stiffness direction). Every
//! start is run: two distinct stable rest poses are [`FkStatus::Ambiguous`], the others in
//! [`SagFkSolution::alternatives`] (of three or more, those whose cables stay within the
//! tension bounds first). With a guess: the guess, then the straight fit from it; the first
//! start that finds a rest pose ends the search (the guess picks the basin: a trajectory's
//! plant).
//!
//! **Per start.** The eliminating method; where it ends at an unstable equilibrium, the
//! energy descent (`descent.rs`) both ways along its most negative stiffness, and where it
//! ends at none (or both ways fail), the descent from the start; each rest pose polished by
//! the eliminating method again. A start other than the straight fit where some cable cannot
//! reach gives no equilibrium (the method's retry from the straight fit of shorter lengths
//! would repeat the first start's). Inextensible catenaries, where the eliminating method
//! ends at no equilibrium from a start (or cannot evaluate there at all): first the
//! stiffening cables (below) — from the straight fit, the starts around rest poses, and any
//! start while no rest pose is known. A pose is a rest pose when the method converged there
//! and its stiffness is positive definite ([`super::is_stable_equilibrium`]); a converged
//! equilibrium that is not stable is reported [`FkStatus::Unstable`], never `converged`.
//!
//! **Stiffening cables.** An inextensible catenary has no solution for its length where its
//! straight path over the pulley is longer, and a nearly taut one (`w·L/τ ~ 1e-4`) is only
//! `L (w·L/τ)²/24 ~ 1e-9 L` shorter than that path at its rest pose: the poses where every
//! cable can be evaluated are a sliver that the straight fit of the lengths misses by
//! millimetres, and the method stalls against its edge or cannot start. Elastic catenaries
//! reach everywhere: the cables are made elastic of axial stiffness `EA = 10^k ‖w‖`, `k`
//! from [`super::rest_search::STIFFENING_STARTS`] up to 16 in steps of 2. At the first stage
//! the whole per-start search above runs with the stiff cables (the method, the descents
//! off an unstable equilibrium or from the start); each rest pose it finds goes up the
//! ladder, each stage from the last one's pose (the stretch `τ L/EA` shrinks by 100 per
//! stage, to below the sliver's width), and the inextensible method polishes the last pose.
//! Each stable rest pose is kept (two distinct ones make the answer ambiguous). (The ladder
//! alone, the method at every stage from the start, stalled at the first stage on heavily
//! sagging lengths — residuals of 1e2–1e4 N after 60 iterations — where the descent reaches
//! the rest pose.)

use super::rest_search::{Search, StartDescent, Stiffen};
use super::{
    from_rests, heavy_or_tilted, mirror_tilt, pose_gap, push_start, push_tilts, within_bounds,
    SagFkSettings, SagFkSolution, SagFkSolver, MAX_SPAWNED,
};
use crate::cable::CableModel;
use crate::kinematics::FkSolution;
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
        let mut search = Search::new(robot, lengths_m, load, straight, settings);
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
            // The stiffening cables from the straight fit (or the guess), from the starts
            // spawned around a rest pose, and from any start while none is known: a later
            // first start (the straight fit's alternative, a closed-form root) where some
            // cable cannot reach is no nearer a rest pose than the straight fit.
            // From a guess each ladder alone (the descents could leave the guess's basin).
            let stiffen = if guess.is_some() {
                Stiffen::Ladder
            } else if k == 1 || k > first_starts || search.rests.is_empty() {
                Stiffen::Search
            } else {
                Stiffen::No
            };
            let found = search.run_start(
                &self.solvers,
                &start,
                StartDescent::Fallback,
                k == 1,
                stiffen,
            );
            if guess.is_some() {
                if !search.rests.is_empty() {
                    break;
                }
                continue;
            }
            for rest in found {
                if self.model == CableModel::Elastic {
                    if k <= first_starts {
                        push_start(&mut starts, mirror_tilt(&rest.pose));
                    }
                } else if heavy_or_tilted(robot, &rest.pose, &rest.cables)
                    && starts.len() < first_starts + MAX_SPAWNED
                {
                    push_tilts(&mut starts, &rest.pose);
                    self.push_soft(robot, lengths_m, load, &mut starts, &rest.pose);
                }
            }
        }
        let Search {
            mut rests,
            first_miss,
            iterations,
            ..
        } = search;
        // Of three or more rest poses, those whose cables stay within the robot's tension
        // bounds first (as without pulleys).
        if rests.len() > 2 {
            rests.sort_by_key(|r| !within_bounds(robot, &r.cables));
        }
        from_rests(rests, first_miss, straight, robot, iterations)
    }
}
