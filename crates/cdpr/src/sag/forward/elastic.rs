//! The massless elastic model's forward problem from the default start (robots without guide
//! pulleys; those take `over_pulleys.rs`): soft massless cables can hold the platform at
//! several rest poses, some tilted far with cables slack, so the search runs from several
//! starts and says [`FkStatus::Ambiguous`] when it finds two. (Stretched lengths fit no
//! straight pose: with soft cables the straight least-squares fit can be a rotated pose far
//! from any equilibrium.)
//!
//! **Starts.** The heavy models' first starts — the straight fit of the lengths, its
//! alternative, the roots of its closed-form estimate (a start within 1 cm of an earlier one
//! or of a rest pose found skipped, and after the first those where no cable pulls against
//! gravity) — and the mirror tilt (angles negated) of each rest pose they find. Of the rest
//! poses found, those whose cables stay within the robot's tension bounds come first.
//!
//! **Per start.** The eliminating method. Where it ends at a stable equilibrium
//! ([`super::is_stable_equilibrium`]), that is a rest pose. Otherwise the energy descent
//! (`descent.rs`) from the start, and where the method ended at an unstable equilibrium, also
//! the descent both ways along its most negative stiffness (the energy falls either way off
//! it: the IK pose can lie on the side the descent from the start does not take); each
//! end polished by the eliminating method and kept if it is a stable rest pose. A converged
//! equilibrium that is not stable is [`FkStatus::Unstable`], never `converged`.
//!
//! **No rest pose from any start.** The starts from the level rest position on the cables
//! (`lowest.rs`: the lowest position the lengths let a level platform reach, one minimum
//! whatever the straight fit) and the rest pose the search finds from there.

use super::rest_search::{Search, StartDescent, Stiffen};
use super::{
    from_rests, mirror_tilt, pose_gap, push_start, within_bounds, SagFkSettings, SagFkSolution,
    SagFkSolver,
};
use crate::kinematics::FkSolution;
use crate::statics::Load;
use crate::{Pose, Robot};

impl SagFkSolver {
    /// The search of the module docs from the straight fit `straight` and the closed-form
    /// `roots`.
    pub(super) fn elastic_search(
        &mut self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        straight: &FkSolution,
        roots: &[Option<Pose>; 2],
        settings: &SagFkSettings,
    ) -> SagFkSolution {
        let mut starts: Vec<Pose> = Vec::with_capacity(4);
        let candidates = [Some(straight.pose), straight.alternative];
        for p in candidates.iter().chain(roots.iter()).flatten() {
            push_start(&mut starts, *p);
        }
        let mut search = Search::new(robot, lengths_m, load, straight, settings);
        let first_starts = starts.len();
        let mut k = 0;
        while k < starts.len() {
            let start = starts[k];
            k += 1;
            if (search.rests.iter()).any(|r| pose_gap(&r.pose, &start) <= 1e-2)
                || self.ik.compute(robot, &start).is_err()
                || (k > 1 && self.pulls_up(robot) != Some(true))
            {
                continue;
            }
            for rest in search.run_start(
                &self.solvers,
                &start,
                StartDescent::First,
                k == 1,
                Stiffen::No,
            ) {
                // As with sagging cables, a rest pose's mirror tilt is one more start.
                if k <= first_starts {
                    push_start(&mut starts, mirror_tilt(&rest.pose));
                }
            }
        }
        // No rest pose from any start: the level rest position on the cables (weightless
        // springs already) and their rest pose from there (`lowest.rs`), as for sagging
        // cables.
        if search.rests.is_empty() {
            let mut spent = 0;
            let lows = self.lowest_starts(robot, lengths_m, load, straight, settings, &mut spent);
            search.iterations += spent;
            for start in lows {
                if self.ik.compute(robot, &start).is_ok() {
                    search.run_start(
                        &self.solvers,
                        &start,
                        StartDescent::First,
                        false,
                        Stiffen::No,
                    );
                }
            }
        }
        let Search {
            mut rests,
            first_miss,
            iterations,
            ..
        } = search;
        // Those whose cables stay within the tension bounds first (a pose of the
        // wrench-feasible workspace the lengths were commanded in; the others hang on slack
        // cables).
        rests.sort_by_key(|r| !within_bounds(robot, &r.cables));
        from_rests(rests, first_miss, straight, robot, iterations)
    }
}
