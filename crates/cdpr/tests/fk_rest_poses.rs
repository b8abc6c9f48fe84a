//! The sagging FK's default-start search against an exhaustive multi-start (issue #15.2,
//! SPEC §7.2): which IK lengths have more than one stable rest pose, and does the forward
//! solve say so?
//!
//! The reference is independent of the search's start rules: for each round-trip case of
//! `fk_any_start.rs`'s population (random robots, coupled IK at the lowest tensions, IK pose a
//! stable equilibrium of its lengths), the FK is run from [`STARTS`] random poses spread over
//! the anchors' whole bounding box with tilts up to ±0.6 rad, each a guess (Newton, and the
//! energy descent where Newton ends unstable or nowhere). Every distinct stable equilibrium
//! found (checked by `is_stable_equilibrium`) is a rest pose of the lengths. Then:
//!
//! - `converged` from the default start must be the IK pose, and no rest pose other than the
//!   IK pose may be known (else the status hides a second answer);
//! - `ambiguous` must carry two rest poses, one of them the IK pose (every `ambiguous`
//!   answer's poses are rest poses: `fk_any_start.rs` checks that);
//! - where the IK pose is the only rest pose found, the default start returns it exactly.
//!
//! The default start's search does not look for flipped platforms: a `converged` answer can
//! hide a second rest pose far off in orientation (counts in the test). The FK's spread
//! starts (`SagFkSettings::spread_starts`, `cdpr fk --spread-starts N`) look for them; the
//! test runs both.

use cdpr::cable::CableModel;
use cdpr::kinematics::FkStatus;
use cdpr::sag::{is_stable_equilibrium, sagging_fk, SagFkSettings, SagFkSolution};
use cdpr::statics::Load;
use cdpr::{Pose, Robot};
use cdpr_testkit::{fk_population, pose_distance, sagging_cables_can_hang, Rng, RoundTripIk};

/// Random starts per case.
const STARTS: usize = 24;

/// The FK's own spread starts (`SagFkSettings::spread_starts`) in the second run.
const SPREAD: usize = 16;

/// A start anywhere in the anchors' box (tilts up to ±0.6 rad; components outside the motion
/// pattern 0).
fn spread_start(robot: &Robot, rng: &mut Rng) -> Pose {
    let (lo, hi) = robot.anchor_box();
    let mut q = [0.0; 6];
    for k in 0..3 {
        let pad = if hi[k] - lo[k] < 1.0 { 0.5 } else { 0.0 };
        q[k] = rng.range(lo[k] - pad, hi[k] + pad);
    }
    for v in q.iter_mut().skip(3) {
        *v = rng.range(-0.6, 0.6);
    }
    let rows = robot.motion().rows();
    for (k, v) in q.iter_mut().enumerate() {
        if !rows.contains(&k) {
            *v = 0.0;
        }
    }
    Pose::from_slice(&q).expect("finite start")
}

/// A rest pose this close to the IK pose ([`pose_distance`]: m, or ≈ rad) is near it.
const NEAR: f64 = 0.5;

/// What the default start said, against the rest poses the multi-start found.
#[derive(Debug, Default)]
struct Tally {
    cases: usize,
    /// Cases where the multi-start found a rest pose other than the IK pose.
    several: usize,
    /// Only the IK pose: returned exactly / other status / converged elsewhere.
    unique_exact: usize,
    unique_other: usize,
    unique_elsewhere: usize,
    /// Several: `ambiguous` with the IK pose / `converged` at the IK pose (a second rest pose
    /// unreported) / converged elsewhere / other status.
    several_ambiguous: usize,
    several_converged: usize,
    /// Of those, with the other rest pose within [`NEAR`] of the IK pose.
    several_converged_near: usize,
    several_elsewhere: usize,
    several_other: usize,
    /// `ambiguous` where neither pose is the IK pose.
    ambiguous_without_pose: usize,
}

impl Tally {
    /// One case: the FK's answer `fk` for the lengths of `pose`, whose known rest poses are
    /// `found` (the IK pose first).
    fn add(&mut self, fk: &SagFkSolution, pose: &Pose, found: &[Pose]) {
        let at_pose = pose_distance(&fk.pose, pose) <= 1e-9;
        let alt_at_pose = fk
            .alternative()
            .is_some_and(|a| pose_distance(&a, pose) <= 1e-9);
        self.cases += 1;
        let several = found.len() > 1;
        self.several += usize::from(several);
        match (several, fk.status) {
            (false, FkStatus::Converged) if at_pose => self.unique_exact += 1,
            (false, FkStatus::Converged) => self.unique_elsewhere += 1,
            (false, _) => self.unique_other += 1,
            (true, FkStatus::Ambiguous) if at_pose || alt_at_pose => self.several_ambiguous += 1,
            (true, FkStatus::Ambiguous) => self.ambiguous_without_pose += 1,
            (true, FkStatus::Converged) if at_pose => {
                self.several_converged += 1;
                let other = found.iter().skip(1).map(|f| pose_distance(f, pose));
                let gap = other.fold(f64::INFINITY, f64::min);
                self.several_converged_near += usize::from(gap <= NEAR);
            }
            (true, FkStatus::Converged) => self.several_elsewhere += 1,
            (true, _) => self.several_other += 1,
        }
    }

    /// Never `converged` at a pose that is not the IK's; `ambiguous` always with it.
    fn check_honest(&self) {
        assert_eq!(
            self.unique_elsewhere + self.several_elsewhere,
            0,
            "{self:?}"
        );
        assert_eq!(self.ambiguous_without_pose, 0, "{self:?}");
    }
}

fn rest_poses_of(
    robot: &Robot,
    model: CableModel,
    lengths: &[f64],
    rng: &mut Rng,
    found: &mut Vec<Pose>,
) {
    let load = Load::default();
    let settings = SagFkSettings::default();
    let add = |p: Pose, found: &mut Vec<Pose>| {
        if found.iter().all(|f| pose_distance(f, &p) > 1e-6)
            && is_stable_equilibrium(robot, model, lengths, &load, &p) == Some(true)
        {
            found.push(p);
        }
    };
    for _ in 0..STARTS {
        let start = spread_start(robot, rng);
        let Ok(fk) = sagging_fk(robot, model, lengths, &load, Some(&start), &settings) else {
            continue;
        };
        if matches!(fk.status, FkStatus::Converged | FkStatus::Ambiguous) {
            add(fk.pose, found);
        }
        if let Some(a) = fk.alternative() {
            add(a, found);
        }
    }
}

#[test]
fn default_start_reports_every_second_rest_pose_the_multi_start_finds() {
    let mut rng = Rng::new(1601);
    let (mut tally, mut wide_tally) = (Tally::default(), Tally::default());
    let load = Load::default();
    // Every third robot of fk_any_start's population (both shapes, 6–10 cables).
    for (robot, poses) in fk_population(16, 240, 8).into_iter().step_by(3) {
        if !sagging_cables_can_hang(&robot) {
            continue;
        }
        for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
            let mut ik = RoundTripIk::new(&robot, model);
            for pose in &poses {
                let Some((_, lengths)) = ik.solve(&robot, pose) else {
                    continue;
                };
                if is_stable_equilibrium(&robot, model, &lengths, &load, pose) != Some(true) {
                    continue;
                }
                let s = SagFkSettings::default();
                let fk = sagging_fk(&robot, model, &lengths, &load, None, &s).unwrap();
                let wide = SagFkSettings {
                    spread_starts: SPREAD,
                    ..s
                };
                let fk_wide = sagging_fk(&robot, model, &lengths, &load, None, &wide).unwrap();
                let mut found = vec![*pose];
                rest_poses_of(&robot, model, &lengths, &mut rng, &mut found);
                // Both answers' `ambiguous` poses are rest poses too (checked in
                // fk_any_start.rs, and by the spread search): they count as known.
                for f in [&fk, &fk_wide] {
                    if f.status == FkStatus::Ambiguous {
                        for p in [Some(f.pose), f.alternative()].into_iter().flatten() {
                            if found.iter().all(|k| pose_distance(k, &p) > 1e-6) {
                                found.push(p);
                            }
                        }
                    }
                }
                tally.add(&fk, pose, &found);
                wide_tally.add(&fk_wide, pose, &found);
            }
        }
    }
    println!("default start: {tally:?}");
    println!("{SPREAD} spread starts: {wide_tally:?}");
    assert!(tally.cases >= 150, "{tally:?}");
    tally.check_honest();
    wide_tally.check_honest();
    // Measured (seed 16, every third robot): 191 cases. The more starts, the more rest poses:
    // with this test's 24 random starts and the FK's 16 spread starts, 24 cases (13 %) have a
    // second stable rest pose; the default start reports 9 of them `ambiguous` (with the IK
    // pose), 1 other status and 14 `converged` at the IK pose — 12 of those with the other
    // rest pose at 0.5–2 (m or rad) from it (a flipped or shifted platform), 2 within 0.5 of
    // it (0.27 and 0.38, both on taut cables, w·chord/τ 0.02 and 0.001, where the search adds
    // no starts); with the 16 spread starts 14 are `ambiguous` and 10 `converged`. (Before the
    // ±0.3 pushes along the softest direction: 23 cases with a second rest pose, 7 / 13
    // `ambiguous`. With 48 spread starts: 34 cases with a second rest pose, 29 of them reported
    // `ambiguous`.) Of the 167 cases with one rest pose known, 166 are returned exactly, 1 has
    // another status (heavy sag). Guards at these counts.
    let unique = tally.cases - tally.several;
    assert!(
        tally.unique_exact as f64 >= 0.99 * unique as f64,
        "{tally:?}"
    );
    assert!(tally.several_converged_near <= 2, "{tally:?}");
    assert!(tally.several_ambiguous >= 9, "{tally:?}");
    assert!(wide_tally.several_ambiguous >= 14, "{wide_tally:?}");
}
