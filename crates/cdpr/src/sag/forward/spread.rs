//! Spread starts ([`SagFkSettings::spread_starts`]): rest poses the default start's search
//! does not look for.
//!
//! The default search starts from the lengths' straight solutions, the closed-form
//! estimate's roots and their mirror tilts. Lengths of sagging or soft cables can also fit a
//! stable rest pose far off in orientation (a platform flipped by 1–3 rad, found on about one
//! random robot pose in eight by an exhaustive multi-start, `tests/fk_rest_poses.rs`) or a
//! second one a few tenths of a radian away that no start's basin reaches. Asked for, `n`
//! more starts spread over the anchors' bounding box (padded by 0.5 m where it is thinner
//! than 1 m) and over tilts up to ±0.6 rad per angle — the first `n` points of the Halton
//! sequence in bases 2, 3, 5, 7, 11, 13, so the result is deterministic — each solved as a
//! guess (Newton; the energy descent where Newton ends unstable or nowhere). Every distinct
//! stable equilibrium they find (`is_stable_equilibrium`) joins the default search's:
//!
//! - the default search's answer stays the answer (it is the pose the lengths' own estimate
//!   leads to); a second rest pose makes it [`FkStatus::Ambiguous`]: the rest poses it did
//!   not list join its alternatives, nearest first, after its own;
//! - where the default search found no rest pose, the first spread start's rest pose is the
//!   answer — `converged`, or `ambiguous` with the nearest other.

use super::{is_stable_equilibrium, pose_gap, SagFkSettings, SagFkSolution, SagFkSolver};
use crate::kinematics::FkStatus;
use crate::statics::Load;
use crate::{Pose, Robot};

/// Largest start tilt per angle, rad.
const SPREAD_TILT_RAD: f64 = 0.6;

/// Two rest poses closer than this (m, or ≈ rad) are one.
const SAME_POSE: f64 = 1e-6;

/// Element `k` (from 1) of the van der Corput sequence in `base`, in `[0, 1)`.
fn van_der_corput(mut k: usize, base: usize) -> f64 {
    let (mut x, mut scale) = (0.0, 1.0);
    while k > 0 {
        scale /= base as f64;
        x += (k % base) as f64 * scale;
        k /= base;
    }
    x
}

/// The first `n` spread starts: Halton points 1..=n mapped to the padded anchor box and the
/// tilt range; components outside the motion pattern 0.
fn spread_starts(robot: &Robot, n: usize) -> Vec<Pose> {
    const BASES: [usize; 6] = [2, 3, 5, 7, 11, 13];
    let (lo, hi) = robot.anchor_box();
    let rows = robot.motion().rows();
    let start = |k: usize| {
        let mut q = [0.0; 6];
        for (d, v) in q.iter_mut().enumerate() {
            if !rows.contains(&d) {
                continue;
            }
            let u = van_der_corput(k, BASES[d]);
            *v = if d < 3 {
                let pad = if hi[d] - lo[d] < 1.0 { 0.5 } else { 0.0 };
                lo[d] - pad + u * (hi[d] - lo[d] + 2.0 * pad)
            } else {
                SPREAD_TILT_RAD * (2.0 * u - 1.0)
            };
        }
        Pose::from_slice(&q).ok()
    };
    (1..=n).filter_map(start).collect()
}

impl SagFkSolver {
    /// The default search's answer `found` for the winch commands `lengths_m` (true
    /// unstrained lengths `true_lengths_m`) with the rest poses of `settings.spread_starts`
    /// spread starts merged in (module docs). Iterations add up.
    pub(super) fn with_spread_starts(
        &mut self,
        robot: &Robot,
        lengths_m: &[f64],
        true_lengths_m: &[f64],
        load: &Load,
        settings: &SagFkSettings,
        found: SagFkSolution,
    ) -> SagFkSolution {
        let model = self.model;
        let own = SagFkSettings {
            spread_starts: 0,
            ..*settings
        };
        let rests_found = matches!(found.status, FkStatus::Converged | FkStatus::Ambiguous);
        // Rest poses known so far (the default search's are checked by it), and the first
        // spread start's solution that rests.
        let mut rests: Vec<Pose> = Vec::new();
        if rests_found {
            rests.push(found.pose);
            rests.extend(&found.alternatives);
        }
        let mut first: Option<SagFkSolution> = None;
        let mut iterations = found.iterations;
        for start in spread_starts(robot, settings.spread_starts) {
            let Ok(sol) = self.solve(robot, lengths_m, load, Some(&start), &own) else {
                continue;
            };
            iterations += sol.iterations;
            if !matches!(sol.status, FkStatus::Converged | FkStatus::Ambiguous) {
                continue;
            }
            for p in std::iter::once(sol.pose).chain(sol.alternatives.iter().copied()) {
                let new = rests.iter().all(|r| pose_gap(r, &p) > SAME_POSE);
                if new
                    && is_stable_equilibrium(robot, model, true_lengths_m, load, &p) == Some(true)
                {
                    rests.push(p);
                    if !rests_found && first.is_none() && pose_gap(&p, &sol.pose) <= SAME_POSE {
                        first = Some(sol.clone());
                    }
                }
            }
        }
        let mut out = match (rests_found, first) {
            (true, _) => found,
            (false, Some(f)) => f,
            (false, None) => {
                self.history.clear();
                return SagFkSolution {
                    iterations,
                    ..found
                };
            }
        };
        out.iterations = iterations;
        // The rest poses the answer does not list yet, nearest first, after its own.
        let mut others: Vec<Pose> = (rests.iter())
            .filter(|r| pose_gap(r, &out.pose) > SAME_POSE)
            .filter(|r| out.alternatives.iter().all(|a| pose_gap(r, a) > SAME_POSE))
            .copied()
            .collect();
        others.sort_by(|a, b| pose_gap(a, &out.pose).total_cmp(&pose_gap(b, &out.pose)));
        if !others.is_empty() {
            out.status = FkStatus::Ambiguous;
            out.alternatives.extend(others);
        }
        // The spread solves are no trajectory: a warm start predicts from this answer only.
        self.history.clear();
        if out.status == FkStatus::Converged && out.cables.iter().all(|c| c.status.is_converged()) {
            let forces = out.cables.iter().map(|c| (c.h_n, c.v_n));
            self.history
                .record(true_lengths_m, out.pose.to_array(), forces);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halton_points_fill_the_unit_interval() {
        let xs: Vec<f64> = (1..=7).map(|k| van_der_corput(k, 2)).collect();
        assert_eq!(xs, [0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875]);
        assert!((van_der_corput(4, 3) - (1.0 / 3.0 + 1.0 / 9.0)).abs() < 1e-15);
    }

    #[test]
    fn spread_starts_cover_the_anchor_box_and_the_tilts() {
        let robot = crate::model::builtin("tho8").unwrap();
        let starts = spread_starts(&robot, 64);
        assert_eq!(starts.len(), 64);
        let (mut lo, mut hi) = ([f64::INFINITY; 6], [f64::NEG_INFINITY; 6]);
        for s in &starts {
            for (d, v) in s.to_array().into_iter().enumerate() {
                lo[d] = lo[d].min(v);
                hi[d] = hi[d].max(v);
            }
        }
        for d in 3..6 {
            assert!(lo[d] >= -SPREAD_TILT_RAD && hi[d] <= SPREAD_TILT_RAD);
            assert!(hi[d] - lo[d] > SPREAD_TILT_RAD, "{d}: {lo:?} {hi:?}");
        }
        let anchors_x = robot.cables().iter().map(|c| c.anchor_m[0]);
        let (ax_lo, ax_hi) = anchors_x.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        assert!(lo[0] >= ax_lo - 0.5 && hi[0] <= ax_hi + 0.5);
        assert!(hi[0] - lo[0] > 0.8 * (ax_hi - ax_lo));
    }
}
