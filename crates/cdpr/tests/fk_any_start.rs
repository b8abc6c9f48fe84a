//! Forward kinematics from the default start on robots we did not design (SPEC §7.2, issue
//! #15.2): random robots (anchors anywhere around a box, uneven heights, random attachments)
//! and random wrench-feasible poses; the round trip ik → fk returns the pose to 1e-9 m in at
//! least 99.9 % of the cases, the rest carry a status other than `converged`. Straight
//! cables and every sagging model (lengths from the coupled IK, which leaves no model
//! error).

use cdpr::cable::CableModel;
use cdpr::kinematics::{forward_kinematics, FkSettings, FkStatus};
use cdpr::sag::{is_stable_equilibrium, sagging_fk, SagFkSettings, SagFkSolution};
use cdpr::statics::Load;
use cdpr::{Pose, StraightIk};
use cdpr_testkit::{fk_population, pose_distance, sagging_cables_can_hang, RoundTripIk};

#[test]
fn straight_fk_from_the_default_start_finds_the_pose_on_random_robots() {
    let (mut total, mut exact, mut wrong_converged) = (0, 0, 0);
    let mut statuses = std::collections::BTreeMap::new();
    let mut ambiguous_by_cables = std::collections::BTreeMap::new();
    for (robot, poses) in fk_population(15, 140, 20) {
        let mut ik = StraightIk::new(&robot);
        for pose in &poses {
            ik.compute(&robot, pose).unwrap();
            // The geometric solution: two poses may fit (a 6-cable robot's lengths have several
            // solutions); the user-facing FK keeps the one whose weight the cables hold.
            let geo =
                forward_kinematics(&robot, &ik.chord_m, None, &FkSettings::default()).unwrap();
            if geo.status == FkStatus::Ambiguous {
                *ambiguous_by_cables.entry(robot.cable_count()).or_insert(0) += 1;
                let other = geo.alternative.unwrap();
                assert!(
                    pose_distance(&geo.pose, pose) <= 1e-9 || pose_distance(&other, pose) <= 1e-9
                );
            }
            let fk = sagging_fk(
                &robot,
                CableModel::Straight,
                &ik.chord_m,
                &Load::default(),
                None,
                &SagFkSettings::default(),
            )
            .unwrap();
            total += 1;
            *statuses.entry(fk.status.name()).or_insert(0) += 1;
            let err = pose_distance(&fk.pose, pose);
            if fk.status == FkStatus::Converged {
                if err <= 1e-9 {
                    exact += 1;
                } else {
                    wrong_converged += 1;
                    println!("converged elsewhere: {} m at {:?}", err, pose.to_array());
                }
            }
        }
    }
    println!(
        "{total} poses: {exact} exact; statuses {statuses:?}; geometric ambiguity by cable \
         count {ambiguous_by_cables:?}"
    );
    assert!(total >= 1000, "{total} poses");
    assert_eq!(wrong_converged, 0, "converged to another pose");
    assert!(exact as f64 >= 0.999 * total as f64, "{exact} of {total}");
}

/// The population's seed: 16, or `CDPR_FK_SEED` for the held-out runs quoted below
/// (`CDPR_FK_SEED=17 cargo test --release -p cdpr --test fk_any_start -- --nocapture`).
fn seed() -> u64 {
    std::env::var("CDPR_FK_SEED").map_or(16, |s| s.parse().expect("CDPR_FK_SEED: a number"))
}

/// Round-trip counts of one population: poses, exact (`converged` within 1e-9), `ambiguous`
/// with the pose as one of its two equilibria, `ambiguous` with neither (lengths with three
/// or more rest poses), `converged` elsewhere.
#[derive(Debug, Default)]
struct Counts {
    poses: usize,
    exact: usize,
    ambiguous: usize,
    neither: usize,
    elsewhere: usize,
}

impl Counts {
    fn add(&mut self, fk: &SagFkSolution, pose: &Pose) {
        let err = pose_distance(&fk.pose, pose);
        self.poses += 1;
        match fk.status {
            FkStatus::Converged if err <= 1e-9 => self.exact += 1,
            FkStatus::Converged => self.elsewhere += 1,
            FkStatus::Ambiguous => {
                let other = (fk.alternatives.iter())
                    .fold(f64::INFINITY, |d, a| d.min(pose_distance(a, pose)));
                if err.min(other) <= 1e-9 {
                    self.ambiguous += 1;
                } else {
                    self.neither += 1;
                }
            }
            _ => {}
        }
    }
}

/// The round trip ik → fk over the random robots with `models`: counts of all poses and of
/// those whose cables are taut (weight over the chord below a fifth of the tension: no
/// nearly slack cable). Every `ambiguous` result's other pose is checked to be a stable
/// equilibrium of the lengths where Newton stays.
fn round_trips(models: &[CableModel]) -> (Counts, Counts) {
    let (mut all, mut taut) = (Counts::default(), Counts::default());
    let mut unstable = 0;
    let mut statuses = std::collections::BTreeMap::new();
    for (robot, poses) in fk_population(seed(), 240, 8) {
        if !sagging_cables_can_hang(&robot) {
            continue;
        }
        for &model in models {
            let mut ik = RoundTripIk::new(&robot, model);
            for pose in &poses {
                let Some((r, lengths)) = ik.solve(&robot, pose) else {
                    continue;
                };
                let slack = r
                    .cables
                    .iter()
                    .zip(robot.cables())
                    .fold(0.0_f64, |a, (c, rc)| {
                        let w = rc.props.weight_per_m_n(robot.gravity_m_s2());
                        a.max(w * c.chord_m / c.tension_n)
                    });
                // An IK pose the platform would not rest at (an unstable equilibrium of its
                // lengths) is not what a forward solve should return.
                let load = Load::default();
                if is_stable_equilibrium(&robot, model, &lengths, &load, pose) != Some(true) {
                    unstable += 1;
                    continue;
                }
                let fk = sagging_fk(
                    &robot,
                    model,
                    &lengths,
                    &load,
                    None,
                    &SagFkSettings::default(),
                )
                .unwrap();
                *statuses.entry(fk.status.name()).or_insert(0) += 1;
                let err = pose_distance(&fk.pose, pose);
                let converged = fk.status == FkStatus::Converged;
                if fk.status == FkStatus::Ambiguous {
                    // Every pose listed is a stable equilibrium of the lengths, distinct from
                    // the others: Newton started at it stays there.
                    assert_eq!(fk.alternative(), fk.alternatives.first().copied());
                    assert!(!fk.alternatives.is_empty(), "ambiguous carries the others");
                    for (k, other) in fk.alternatives.iter().enumerate() {
                        assert!(pose_distance(other, &fk.pose) > 1e-6);
                        for before in &fk.alternatives[..k] {
                            assert!(pose_distance(other, before) > 1e-6);
                        }
                        assert_eq!(
                            is_stable_equilibrium(&robot, model, &lengths, &load, other),
                            Some(true)
                        );
                        let again = SagFkSettings::default();
                        let at = sagging_fk(&robot, model, &lengths, &load, Some(other), &again);
                        let at = at.unwrap();
                        // (`singular` where the lengths pin it down less than
                        // `indeterminate_m`.)
                        assert!(
                            matches!(at.status, FkStatus::Converged | FkStatus::Singular),
                            "{:?}",
                            at.status
                        );
                        assert!(pose_distance(&at.pose, other) <= 1e-9, "{:?}", at.pose);
                    }
                }
                all.add(&fk, pose);
                if slack <= 0.2 {
                    taut.add(&fk, pose);
                }
                if converged && err > 1e-9 {
                    println!(
                        "{model}: converged {err:.3e} away (w L/τ {slack:.1e}) from {:?}",
                        pose.to_array()
                    );
                }
            }
        }
    }
    println!(
        "all {all:?}; taut {taut:?}; statuses {statuses:?}; {unstable} unstable IK poses skipped"
    );
    (all, taut)
}

#[test]
fn sagging_fk_from_the_default_start_finds_the_pose_on_random_robots() {
    let (all, taut) = round_trips(&[CableModel::Catenary, CableModel::ElasticCatenary]);
    assert!(all.poses >= 500 && taut.poses >= 350, "{all:?} {taut:?}");
    // Measured (seed 16): of 511 poses, 475 exact and 36 `ambiguous` with the pose as one of
    // the two equilibria (all returned), none ambiguous with neither, converged elsewhere or
    // with another status. The ambiguous ones are lengths with two or more stable rest poses
    // (both reported ones checked above), which no forward solve can tell apart; hence short
    // of issue #15's ≥ 99.9 % exact. Of three or more, those within the tension bounds are
    // reported first. Held-out seeds (`seed()`), exact / ambiguous / neither / elsewhere /
    // other: 17, 551/48/1/0/0 of 600 (the neither case, robot 43 pose 3, has three stable rest
    // poses within 26 cm, all within the tension bounds and all found; a solution reports one
    // alternative); 18, 574/91/0/0/0 of 665. History (seed 16 | 17 | 18): before the starts
    // around heavily sagging rest poses and the continuation from the coupled IK at the first
    // starts, 483/22/0/0/6; before the ±0.3 softest-direction pushes and the continuation from
    // points on the way to the anchors' box middle (session 6), 477/29/0/0/5 | 552/43/1/1/3 |
    // 575/88/0/0/2; before the starts from the level rest position on springs (session 7,
    // `heavy_sag_cases_no_start_reached_return_the_pose`), 473/36/0/0/2 | 550/47/1/0/2 |
    // 572/91/0/0/2.
    let returned = |c: &Counts| (c.exact + c.ambiguous) as f64;
    assert_eq!(returned(&all), all.poses as f64, "{all:?}");
    assert_eq!(returned(&taut), taut.poses as f64, "{taut:?}");
    assert_eq!(all.elsewhere + all.neither, 0, "{all:?}");
}

/// The heavy-sag lengths (catenary, one or two cables at `w·chord/τ` 0.67–1.33, the others
/// taut and nearly level) where no start of the search, nor the continuation from the coupled
/// IK, reached a rest pose (the straight fits lie 0.3–3 m out): the starts from the level
/// rest position on weightless springs return the pose. Seed, robot and pose indices of
/// `fk_population(seed, 240, 8)`.
#[test]
fn heavy_sag_cases_no_start_reached_return_the_pose() {
    let cases: [(u64, usize, usize); 6] = [
        (16, 89, 5),
        (16, 100, 3),
        (17, 47, 0),
        (17, 70, 6),
        (18, 102, 4),
        (18, 137, 0),
    ];
    for seed in [16, 17, 18] {
        let population = fk_population(seed, 240, 8);
        for &(_, r, p) in cases.iter().filter(|c| c.0 == seed) {
            let (robot, poses) = &population[r];
            let pose = &poses[p];
            let model = CableModel::Catenary;
            let (_, lengths) = RoundTripIk::new(robot, model).solve(robot, pose).unwrap();
            let load = Load::default();
            assert_eq!(
                is_stable_equilibrium(robot, model, &lengths, &load, pose),
                Some(true)
            );
            let fk = sagging_fk(
                robot,
                model,
                &lengths,
                &load,
                None,
                &SagFkSettings::default(),
            );
            let mut counts = Counts::default();
            counts.add(&fk.unwrap(), pose);
            assert_eq!(
                counts.exact + counts.ambiguous,
                1,
                "{seed} {r} {p}: {counts:?}"
            );
        }
    }
}

#[test]
fn elastic_fk_from_the_default_start_finds_the_pose_on_random_robots() {
    let (all, taut) = round_trips(&[CableModel::Elastic]);
    assert!(all.poses >= 250, "{all:?} {taut:?}");
    // Measured (seed 16): of 280 poses, 208 exact and 71 `ambiguous` with the pose as one of
    // the two stable equilibria (99.6 % returned; soft massless cables can also hold the
    // platform tilted with some cables slack: 66 of the 71 other poses have a cable below
    // `tension_min_n`, and the IK pose is the first answer in 69), none converged elsewhere,
    // 1 other status. Held-out seeds (`seed()`) 17 and 18: 301/58/0/0/0 of 359 and
    // 256/86/0/0/0 of 342. Before the descent both ways off an unstable equilibrium (and an
    // unstable one reported `converged`): 240/37/0/2 elsewhere (1.1 and 1.3 m away)/1 at
    // seed 16, 331/23/1/4/0 at 17, 295/47/0/0/0 at 18. (Before the search: the eliminating
    // method from the straight fit alone, 235 exact, 15 elsewhere, 30 other.)
    let returned = (all.exact + all.ambiguous) as f64;
    assert!(returned >= 0.98 * all.poses as f64, "{all:?}");
    assert_eq!(all.elsewhere + all.neither, 0, "{all:?}");
}

/// Lengths with three stable rest poses within 26 cm of each other, all within the tension
/// bounds (seed 17, robot 43, pose 3 of `fk_population`; coupled-IK lengths of both sagging
/// models): the answer lists every one, and the IK's pose is among them (a solution with
/// one alternative left it out).
#[test]
fn three_rest_poses_are_all_listed() {
    let (robot, poses) = fk_population(17, 240, 8).swap_remove(43);
    let pose = &poses[3];
    let mut most = 0;
    for model in [CableModel::Catenary, CableModel::ElasticCatenary] {
        let Some((_, lengths)) = RoundTripIk::new(&robot, model).solve(&robot, pose) else {
            continue;
        };
        let load = Load::default();
        if is_stable_equilibrium(&robot, model, &lengths, &load, pose) != Some(true) {
            continue;
        }
        let s = SagFkSettings::default();
        let fk = sagging_fk(&robot, model, &lengths, &load, None, &s).unwrap();
        let mut counts = Counts::default();
        counts.add(&fk, pose);
        assert_eq!(counts.exact + counts.ambiguous, 1, "{model}: {counts:?}");
        for other in &fk.alternatives {
            let stable = is_stable_equilibrium(&robot, model, &lengths, &load, other);
            assert_eq!(stable, Some(true), "{model}");
        }
        most = most.max(1 + fk.alternatives.len());
    }
    assert!(most >= 3, "{most} rest poses listed");
}
