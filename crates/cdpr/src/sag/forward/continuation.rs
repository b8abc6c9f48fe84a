//! A start for heavily sagging cables: the equilibrium at a start pose, carried along the
//! change of lengths to the commanded ones.
//!
//! At the start pose the coupled sag IK (the library's tension method, within the robot's
//! lower bounds and no upper bound) gives the unstrained lengths `L_s` for which the platform
//! rests there, and the cables' forces. The lengths are then moved to the commanded `L` in
//! steps, `L(t) = L_s + t (L − L_s)`, the joint Newton from each step's stable equilibrium
//! to the next's (the step halved where Newton fails or ends at an unstable equilibrium):
//! the rest pose the platform reaches when its winches move from `L_s` to `L` slowly.
//! Where cables sag heavily, Newton from a straight-cable estimate often ends at an unstable
//! equilibrium or none, while the lengths of a nearby pose's IK differ little from `L`.
//!
//! Where the search found no rest pose at all, the first starts (a straight fit of lengths
//! far longer than the chords) can lie a metre or more outside the workspace, where the
//! coupled IK finds no tensions that hold the platform: the continuation then starts from
//! points on the way from them to the middle of the anchors' box, its fit rounds halve a
//! step that ends where the IK fails or fits worse, and its steps in `t` go down to 1/4096
//! (the lengths there can differ from `L` by metres).

use super::{joint, SagFkSolver};
use crate::cable::{CablePlane, CableSolution};
use crate::kinematics::{forward_kinematics, FkSettings};
use crate::sag::{CoupledProblem, CoupledSettings, CoupledSolver, CoupledStatus};
use crate::statics::{external_wrench, reduce_wrench, Load};
use crate::{Pose, Robot};

/// The first step in `t`.
const FIRST_STEP: f64 = 0.25;

/// Each cable's unstrained length, m, and `(H, V)`, N.
type LengthsAndForces = (Vec<f64>, Vec<(f64, f64)>);

/// Rounds of moving the start to where the IK's lengths fit better.
const FIT_ROUNDS: usize = 6;

/// How cautiously a continuation moves: the fractions of a fit round's step tried in turn,
/// and the smallest step in `t` before it gives up.
struct Pace {
    fit_steps: &'static [f64],
    smallest_step: f64,
}

/// From the first starts: full fit steps only (halving them there turns some lengths' second
/// rest pose into none on held-out random robots).
const PLAIN: Pace = Pace {
    fit_steps: &[1.0],
    smallest_step: 1.0 / 64.0,
};

/// From the inward points: metres of length change, whose path can need steps of a
/// millimetre.
const DAMPED: Pace = Pace {
    fit_steps: &[1.0, 0.5, 0.25],
    smallest_step: 1.0 / 4096.0,
};

/// Where on the way from a start to the middle of the anchors' box the inward
/// continuation tries the coupled IK.
const INWARD_FRACTIONS: [f64; 4] = [0.25, 0.5, 0.75, 1.0];

/// The centre of the anchors' bounding box (at least 1 m tall, extended downwards), level.
fn box_centre(robot: &Robot) -> Option<Pose> {
    let (mut lo, hi) = robot.anchor_box();
    lo[2] = lo[2].min(hi[2] - 1.0);
    let rows = robot.motion().rows();
    let mut q = [0.0; 6];
    for d in 0..3 {
        if rows.contains(&d) {
            q[d] = 0.5 * (lo[d] + hi[d]);
        }
    }
    Pose::from_slice(&q).ok()
}

impl SagFkSolver {
    /// The stable rest pose reached from the equilibrium at `start` (module docs), with its
    /// cables; `None` where the coupled IK at `start` or a step fails.
    pub(super) fn continued(
        &mut self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        start: &Pose,
        settings: &super::SagFkSettings,
        iterations: &mut usize,
    ) -> Option<(joint::Converged, Vec<CableSolution>)> {
        let (from, hv) = self.coupled_at(robot, load, start, iterations)?;
        self.carried(
            robot, lengths_m, load, *start, from, hv, &PLAIN, settings, iterations,
        )
    }

    /// Where the search found no rest pose at all (module docs): the continuation from the
    /// points on the way from each of `starts` to the middle of the anchors' box
    /// ([`INWARD_FRACTIONS`]) at which the coupled IK converges, at the [`DAMPED`] pace; the
    /// first rest pose reached.
    pub(super) fn continued_inward(
        &mut self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        starts: &[Pose],
        settings: &super::SagFkSettings,
        iterations: &mut usize,
    ) -> Option<(joint::Converged, Vec<CableSolution>)> {
        let centre = box_centre(robot)?.to_array();
        for (k, start) in starts.iter().enumerate() {
            let a = start.to_array();
            for f in INWARD_FRACTIONS {
                // The middle itself once.
                if f == 1.0 && k > 0 {
                    continue;
                }
                let v: [f64; 6] = std::array::from_fn(|k| a[k] + f * (centre[k] - a[k]));
                let Ok(q) = Pose::from_slice(&v) else {
                    continue;
                };
                let Some((from, hv)) = self.coupled_at(robot, load, &q, iterations) else {
                    continue;
                };
                let out = self.carried(
                    robot, lengths_m, load, q, from, hv, &DAMPED, settings, iterations,
                );
                if out.is_some() {
                    return out;
                }
            }
        }
        None
    }

    /// The continuation from the equilibrium at `q` with the coupled IK's lengths `from` and
    /// forces `hv` (module docs), at `pace`.
    #[allow(clippy::too_many_arguments)]
    fn carried(
        &mut self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        mut q: Pose,
        mut from: Vec<f64>,
        mut hv: Vec<(f64, f64)>,
        pace: &Pace,
        settings: &super::SagFkSettings,
        iterations: &mut usize,
    ) -> Option<(joint::Converged, Vec<CableSolution>)> {
        let m = robot.cable_count();
        // The start moved to where the IK's lengths fit the commanded ones better: the
        // straight fit of the chords changed by the lengths' mismatch (Gauss–Newton on the
        // IK's lengths with the straight length Jacobian), a few rounds; each round takes the
        // first of the pace's fractions of its step at whose end the IK converges and fits
        // better.
        let scale = lengths_m.iter().sum::<f64>() / m as f64;
        let gap = |from: &[f64]| -> f64 {
            (from.iter().zip(lengths_m)).fold(0.0_f64, |a, (f, l)| a.max((f - l).abs()))
        };
        'rounds: for _ in 0..FIT_ROUNDS {
            let now = gap(&from);
            if now <= 1e-9 * scale || self.ik.compute(robot, &q).is_err() {
                break;
            }
            let chords: Vec<f64> = (self.ik.chord_m.iter().zip(lengths_m).zip(&from))
                .map(|((c, l), f)| c + l - f)
                .collect();
            let Ok(fit) = forward_kinematics(robot, &chords, Some(&q), &FkSettings::default())
            else {
                break;
            };
            *iterations += fit.iterations;
            let (a, b) = (q.to_array(), fit.pose.to_array());
            for &lambda in pace.fit_steps {
                let v: [f64; 6] = std::array::from_fn(|k| a[k] + lambda * (b[k] - a[k]));
                let Ok(p) = Pose::from_slice(&v) else {
                    break 'rounds;
                };
                if let Some((f2, hv2)) = self.coupled_at(robot, load, &p, iterations) {
                    if gap(&f2) < now {
                        (q, from, hv) = (p, f2, hv2);
                        continue 'rounds;
                    }
                }
            }
            break;
        }
        let mut q = q.to_array();
        let (mut t, mut dt) = (0.0, FIRST_STEP);
        let mut at = vec![0.0; m];
        let solvers = &self.solvers;
        loop {
            let next = (t + dt).min(1.0);
            for ((a, f), l) in at.iter_mut().zip(&from).zip(lengths_m) {
                *a = if next == 1.0 { *l } else { f + next * (l - f) };
            }
            let mut it = 0;
            let out = self
                .joint
                .solve(robot, solvers, &at, load, &q, &hv, settings, &mut it);
            *iterations += it;
            match out {
                Some(c) if c.stable() => {
                    if next == 1.0 {
                        let cables = self.joint.cables(solvers, lengths_m, it);
                        return Some((c, cables));
                    }
                    (q, hv, t) = (c.pose.to_array(), c.forces, next);
                    dt = (2.0 * dt).min(FIRST_STEP);
                }
                _ => {
                    dt *= 0.5;
                    if dt < pace.smallest_step {
                        return None;
                    }
                }
            }
        }
    }

    /// The coupled IK at `pose` (the library's tension method, the robot's lower bounds, no
    /// upper bound): each cable's unstrained length and `(H, V)`; `None` where it does not
    /// converge. Leaves the pose's straight kinematics in `self.ik`.
    fn coupled_at(
        &mut self,
        robot: &Robot,
        load: &Load,
        pose: &Pose,
        iterations: &mut usize,
    ) -> Option<LengthsAndForces> {
        let m = robot.cable_count();
        self.ik.compute(robot, pose).ok()?;
        let up = CablePlane::up(robot.gravity_m_s2())?;
        let planes: Vec<CablePlane> = (robot.cables().iter().zip(&self.ik.platform_point_m))
            .map(|(c, p)| CablePlane::with_up(&c.anchor_m, p, &up))
            .collect::<Option<_>>()?;
        let w6 = external_wrench(robot, &self.ik.rotation, load);
        reduce_wrench(robot, &w6, &mut self.wrench);
        let floor = 1e-3 * w6.norm() / m as f64;
        let lo: Vec<f64> = robot.tension_min_n().iter().map(|t| t.max(floor)).collect();
        let hi = vec![super::MAX_TENSION_N; m];
        // The start of the coupled solve (whose own status decides).
        self.straight_tensions(&lo, &hi);
        let solvers = &self.solvers;
        let (coupled, cables) = self.coupled.get_or_insert_with(|| {
            let placeholder = solvers.iter().map(|s| s.forward(1.0, 0.0, 1.0)).collect();
            (
                CoupledSolver::new(robot, CoupledSettings::default()),
                placeholder,
            )
        });
        let problem = CoupledProblem {
            robot,
            ik: &self.ik,
            planes: &planes,
            solvers: &self.solvers,
            w6: &w6,
            wrench: &self.wrench,
            tension_min_n: &lo,
            tension_max_n: &hi,
        };
        let out = coupled.solve(&problem, &mut self.tension, &mut self.solution, cables);
        *iterations += out.iterations;
        if out.status != CoupledStatus::Converged {
            return None;
        }
        let lengths = cables.iter().map(|c| c.length_m).collect();
        let hv = cables.iter().map(|c| (c.h_n, c.v_n)).collect();
        Some((lengths, hv))
    }
}
