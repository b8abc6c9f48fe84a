//! Starts for lengths where no other start reaches a rest pose: where the platform comes to
//! rest on weightless springs, found from where it would hang level.
//!
//! Where cables sag heavily, the straight least-squares fit of lengths far longer than the
//! chords (and the closed-form estimate's roots) can lie metres out, farther than Newton or the
//! energy descent travel (`max_iterations · max_step`), in a region where the cables' forces
//! cannot hold the load. But a platform cannot be farther from an anchor than its cable is
//! long, and comes to rest as low as its cables let it: the taut cables' lengths are their
//! chords to `(w·L/τ)²/24`, so the rest pose is near the lowest pose those lengths allow.
//!
//! **Level.** Each cable made a weightless spring of its axial stiffness `EA` (the robot's:
//! the material's own stretch, also for the inextensible model; springs of `10⁵ ‖w‖`,
//! [`STIFFENING_STARTS`]' first stiffness and the stiffness of a cable without `EA`, are so
//! stiff on the random robots' tensions that the search on them stalls and gives no start
//! for two of the six lengths this start exists for: `fk_any_start`), the level platform's
//! position `r` minimising its height plus the springs' energy over the load's weight,
//! `up·r + Σ k_i/2 max(0, |c_i − r| − L_i)²` (`c_i = A_i − b_i`, `k_i = EA_i/(L_i ‖w‖)`): a
//! convex, piecewise quadratic problem with one minimum whatever the anchors' layout — the
//! rest position of the level platform with its moments ignored. Newton with a backtracking
//! line search (a step of one mean length down where no spring is stretched), the
//! stiffnesses scaled down at first so that the stiffest is `1/L̄` and raised by 10 per stage
//! to their values (each stage from the last one's point, the first from the mean of the
//! `c_i`): a well-scaled first stage, each later one starting near its minimum.
//!
//! **Tilt.** From there, one start of the massless elastic search on the springs
//! (`rest_search.rs`: the eliminating method; off an unstable equilibrium the energy descent
//! both ways; the descent from the level pose). The starts of the sagging search are its rest
//! poses, else the unstable equilibrium it ended at (slack springs lack the restoring forces
//! of the sagging cables, which can make it stable: seed 18 robot 102 pose 4), then the level
//! pose.

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::rest_search::{Search, StartDescent, Stiffen, STIFFENING_STARTS};
use super::{SagFkSettings, SagFkSolver};
use crate::cable::{CableModel, CableParams, CablePlane, CableSolver};
use crate::kinematics::{FkSolution, FkStatus};
use crate::statics::{external_wrench, Load};
use crate::{Pose, Robot};

/// Newton steps per stage of the level problem, at most (piecewise quadratic: Newton ends in
/// a few once the set of stretched springs settles; the bound only stops a stage that cycles).
const STEPS: usize = 50;

impl SagFkSolver {
    /// The starts of the module docs (the springs' rest poses or equilibrium first, then the
    /// level pose); none where the motion pattern cannot move the platform vertically.
    pub(super) fn lowest_starts(
        &self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        straight: &FkSolution,
        settings: &SagFkSettings,
        iterations: &mut usize,
    ) -> Vec<Pose> {
        let w = external_wrench(robot, &Rotation3::identity(), load)
            .norm()
            .max(1.0);
        let springs: Vec<CableSolver> = (self.solvers.iter())
            .map(|s| {
                let ea =
                    (s.params.axial_stiffness_n).unwrap_or(w * 10f64.powi(STIFFENING_STARTS[0]));
                CableSolver {
                    model: CableModel::Elastic,
                    params: CableParams::new(0.0, Some(ea)),
                    ..*s
                }
            })
            .collect();
        let Some(level) = level_rest(robot, &springs, lengths_m, w) else {
            return Vec::new();
        };
        let mut search = Search::new(robot, lengths_m, load, straight, settings);
        // (Springs, not inextensible catenaries: no stiffening; not the search's first start.)
        let rests = search.run_start(&springs, &level, StartDescent::First, false, Stiffen::No);
        *iterations += search.iterations;
        // The springs' rest poses, else the unstable equilibrium the method ended at (the
        // sagging cables' restoring forces, which slack springs lack, can make it stable).
        let mut starts: Vec<Pose> = rests.iter().map(|r| r.pose).collect();
        let tipping = search.first_miss.filter(|m| m.status == FkStatus::Unstable);
        if starts.is_empty() {
            starts.extend(tipping.map(|m| m.pose));
        }
        starts.push(level);
        starts
    }
}

/// The level rest pose on `springs` of the module docs (position components outside the
/// motion pattern 0) under a load of weight `w`; `None` where the pattern cannot move the
/// platform vertically or a length or stiffness is not finite and positive.
fn level_rest(robot: &Robot, springs: &[CableSolver], lengths_m: &[f64], w: f64) -> Option<Pose> {
    let up = CablePlane::up(robot.gravity_m_s2())?;
    let rows = robot.motion().rows();
    let free: Vector3<f64> = Vector3::from_fn(|k, _| if rows.contains(&k) { 1.0 } else { 0.0 });
    let up = up.component_mul(&free);
    let stiffness: Vec<f64> = (springs.iter().zip(lengths_m))
        .map(|(s, l)| s.params.axial_stiffness_n.unwrap_or(f64::NAN) / (l * w))
        .collect();
    let valid = lengths_m.iter().all(|l| l.is_finite() && *l > 0.0)
        && stiffness.iter().all(|k| k.is_finite() && *k > 0.0);
    if up.norm() < 1e-6 || !valid {
        return None;
    }
    let c: Vec<Vector3<f64>> = (robot.cables().iter())
        .map(|c| (c.anchor_m - c.attachment_m).component_mul(&free))
        .collect();
    let scale = lengths_m.iter().sum::<f64>() / lengths_m.len() as f64;
    let top = stiffness.iter().fold(0.0_f64, |a, k| a.max(*k));
    // The stages' factors on the stiffnesses: 1/(L̄ k_max), ×10 each, then 1.
    let mut factor = (1.0 / (scale * top)).min(1.0);
    let energy = |r: &Vector3<f64>, s: f64| -> f64 {
        let stretch = (c.iter().zip(lengths_m).zip(&stiffness))
            .map(|((ci, l), k)| 0.5 * s * k * ((ci - r).norm() - l).max(0.0).powi(2));
        up.dot(r) + stretch.sum::<f64>()
    };
    let fixed = Matrix3::from_diagonal(&free.map(|x| 1.0 - x));
    let mut r = c.iter().sum::<Vector3<f64>>() / c.len() as f64;
    loop {
        for _ in 0..STEPS {
            let mut g = up;
            let mut h = Matrix3::zeros();
            for ((ci, l), k) in c.iter().zip(lengths_m).zip(&stiffness) {
                let v = r - ci;
                let d = v.norm();
                if d > *l {
                    let u = v / d;
                    let uu = u * u.transpose();
                    g += factor * k * (d - l) * u;
                    h += factor * k * (uu + (d - l) / d * (Matrix3::identity() - uu));
                }
            }
            // (On the pattern's position components alone.)
            let g = g.component_mul(&free);
            let h = h.component_mul(&(free * free.transpose())) + fixed;
            // No spring stretched (or too few to pin `r`): a step of a mean length down.
            let step = match h.try_inverse() {
                Some(inv) => -(inv * g),
                None => -g * scale,
            };
            let (e0, mut t) = (energy(&r, factor), 1.0);
            while energy(&(r + t * step), factor) > e0 && t > 1e-12 {
                t *= 0.5;
            }
            r += t * step;
            if (t * step).amax() <= 1e-12 * scale {
                break;
            }
        }
        if factor == 1.0 {
            break;
        }
        factor = (10.0 * factor).min(1.0);
    }
    let mut q = [0.0; 6];
    q[..3].copy_from_slice(r.as_slice());
    Pose::from_slice(&q).ok()
}
