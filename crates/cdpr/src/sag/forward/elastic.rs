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

use super::descent::{descend, instability};
use super::{
    eliminated, from_rests, mirror_tilt, pose_gap, push_start, rest_tolerance, within_bounds,
    SagFkSettings, SagFkSolution, SagFkSolver,
};
use crate::kinematics::{FkSolution, FkStatus};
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
        let mut search = Search {
            robot,
            solvers: &self.solvers,
            lengths_m,
            load,
            straight,
            settings,
            rests: Vec::new(),
            first_miss: None,
            iterations: 0,
        };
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
            for rest in search.run_start(&start) {
                // As with sagging cables, a rest pose's mirror tilt is one more start.
                if k <= first_starts {
                    push_start(&mut starts, mirror_tilt(&rest));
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

/// The state of one search (module docs).
struct Search<'a> {
    robot: &'a Robot,
    solvers: &'a [crate::cable::CableSolver],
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
    fn eliminate(&mut self, from: &Pose) -> SagFkSolution {
        let out = eliminated(
            self.robot,
            self.solvers,
            self.lengths_m,
            self.load,
            Some(from),
            self.straight,
            self.settings,
        );
        self.iterations += out.iterations;
        out
    }

    /// Whether the method's outcome `out` is a converged equilibrium and a stable one:
    /// `Some(None)` yes, `Some(Some(d))` unstable along `d`, `None` no converged equilibrium
    /// (or no cable solution there).
    fn stability(&self, out: &SagFkSolution) -> Option<Option<[f64; 6]>> {
        if out.status != FkStatus::Converged {
            return None;
        }
        let (robot, lengths, load) = (self.robot, self.lengths_m, self.load);
        instability(robot, self.solvers, lengths, load, &out.pose).map(|(dir, _)| dir)
    }

    /// Keeps `out` as a rest pose unless one within 1e-6 is known; its pose if it is new.
    fn keep(&mut self, out: SagFkSolution) -> Option<Pose> {
        let new = (self.rests.iter()).all(|r| pose_gap(&r.pose, &out.pose) > 1e-6);
        new.then(|| {
            let pose = out.pose;
            self.rests.push(out);
            pose
        })
    }

    /// The descent from `from` (first along `direction`), polished: a rest pose or `None`.
    fn rest_from(
        &mut self,
        from: &Pose,
        direction: Option<[f64; 6]>,
        tolerance_n: f64,
    ) -> Option<SagFkSolution> {
        let (robot, lengths, load) = (self.robot, self.lengths_m, self.load);
        let q = from.to_array();
        let (rest, _) = descend(
            robot,
            self.solvers,
            lengths,
            load,
            &q,
            direction,
            tolerance_n,
            self.settings,
            &mut self.iterations,
        )?;
        let polished = self.eliminate(&Pose::from_slice(&rest).ok()?);
        matches!(self.stability(&polished), Some(None)).then_some(polished)
    }

    /// One start (module docs): the rest poses it finds that were not known.
    fn run_start(&mut self, start: &Pose) -> Vec<Pose> {
        let mut out = self.eliminate(start);
        let direction = match self.stability(&out) {
            Some(None) => return self.keep(out).into_iter().collect(),
            Some(Some(d)) => {
                out.status = FkStatus::Unstable;
                Some(d)
            }
            None => None,
        };
        let tol = rest_tolerance(self.robot, start, self.load);
        let mut ends = vec![self.rest_from(start, None, tol)];
        if let Some(d) = direction {
            for sign in [1.0, -1.0] {
                let d = d.map(|x| sign * x);
                ends.push(self.rest_from(&out.pose, Some(d), tol));
            }
        }
        let mut new = Vec::new();
        let mut found = false;
        for rest in ends.into_iter().flatten() {
            found = true;
            new.extend(self.keep(rest));
        }
        if !found && self.first_miss.is_none() {
            self.first_miss = Some(out);
        }
        new
    }
}
