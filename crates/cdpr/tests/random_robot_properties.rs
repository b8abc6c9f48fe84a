//! The pipeline's promises on robots nobody designed (issue 21, acceptance 3): random robots
//! from `cdpr-testkit` (anchors anywhere around a box, random attachments, `tension_min_n`
//! 0 or positive, `tension_max_n` up to 10⁶ N and, one robot in four, the largest accepted
//! 10⁹ N) × random poses (feasible and not) × every tension method (dsa, qpa min/mid, cf,
//! icf) × every cable model (straight, elastic, catenary, elastic-catenary) × both couplings:
//!
//! - no panic, no hang: every call runs on a worker thread and must answer within 1 s;
//! - `ok` rows: finite numbers, platform-end tensions within their bounds to the documented
//!   tolerance of the tension solvers, and equilibrium to the documented residual —
//!   coupled ≤ 1e-9 N (SPEC §3.4); decoupled straight/elastic at round-off; decoupled
//!   catenary/elastic-catenary: exactly the residual `‖Σ F_cat,i + w‖` the catenary end
//!   forces leave, recomputed here from each cable's `(H, V)` and the pose (the decoupled
//!   pipeline does not make it small: it reports it);
//! - every row's output is independent of the rows before it: solving the poses in order
//!   with one solver, in reverse order with one solver, and each with a fresh solver gives
//!   byte-identical reports.
//!
//! The thread-count and row-order independence of the batch CLI is
//! crates/cdpr-cli/tests/random_robot_cli.rs.

use std::sync::mpsc;
use std::sync::Arc;
use std::time::Duration;

use cdpr::cable::{CableModel, CableStatus};
use cdpr::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::Coupling;
use cdpr::statics::{external_wrench, Load};
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::{Pose, Robot};
use cdpr_testkit::{feasible_poses, random_pose, random_robot_spec, Rng, RobotShape};
use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed, TestRunner};

/// Time budget of one IK call.
const BUDGET: Duration = Duration::from_secs(1);

/// Check the tension at the anchor end against `tension_max_n` too. Off until the perf
/// helper's anchor-end bound (issue 21) is merged; then switch it on.
const ANCHOR_END_BOUND: bool = true;

/// Check that failed (non-`ok`) coupled rows are row-independent too. Off until the perf
/// helper's fix of F7 (a failed cable reporting the previous row's values) is merged.
const FAILED_COUPLED_ROWS_INDEPENDENT: bool = true;

fn methods() -> [TensionSettings; 5] {
    let s = |method, reference| TensionSettings { method, reference };
    [
        s(TensionMethod::Dsa, TensionReference::Min),
        s(TensionMethod::Qpa, TensionReference::Min),
        s(TensionMethod::Qpa, TensionReference::Mid),
        s(TensionMethod::ClosedForm, TensionReference::Mid),
        s(TensionMethod::ImprovedClosedForm, TensionReference::Mid),
    ]
}

const MODELS: [CableModel; 4] = [
    CableModel::Straight,
    CableModel::Elastic,
    CableModel::Catenary,
    CableModel::ElasticCatenary,
];

/// What one IK call gives back: the report and each cable's `(H, V)`.
struct Answer {
    report: IkReport,
    json: String,
    hv: Vec<(f64, f64, CableStatus)>,
}

/// How a worker solves a list of poses.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Order {
    /// In order, one solver.
    Forward,
    /// In reverse order, one solver (answers sent in reverse order).
    Reverse,
    /// A fresh solver per pose.
    Fresh,
}

struct Job {
    robot: Arc<Robot>,
    settings: PipelineSettings,
    poses: Vec<[f64; 6]>,
    order: Order,
}

/// A worker thread solving jobs; `run` waits at most [`BUDGET`] for each answer.
struct Worker {
    jobs: mpsc::Sender<Job>,
    answers: mpsc::Receiver<Answer>,
}

impl Worker {
    fn new() -> Worker {
        let (jobs, job_rx) = mpsc::channel::<Job>();
        let (tx, answers) = mpsc::channel();
        std::thread::spawn(move || {
            for job in job_rx {
                let mut shared = Pipeline::new(&job.robot, job.settings.clone());
                let idx: Vec<usize> = match job.order {
                    Order::Reverse => (0..job.poses.len()).rev().collect(),
                    _ => (0..job.poses.len()).collect(),
                };
                for k in idx {
                    let report = if job.order == Order::Fresh {
                        let mut fresh = Pipeline::new(&job.robot, job.settings.clone());
                        let r = fresh.solve(&job.robot, &job.poses[k]);
                        shared = fresh;
                        r
                    } else {
                        shared.solve(&job.robot, &job.poses[k])
                    };
                    let hv = shared
                        .cable_solutions()
                        .iter()
                        .map(|c| (c.h_n, c.v_n, c.status))
                        .collect();
                    let json = serde_json::to_string(&report).expect("report serialises");
                    if tx.send(Answer { report, json, hv }).is_err() {
                        return;
                    }
                }
            }
        });
        Worker { jobs, answers }
    }

    /// Answers in pose order.
    fn run(&self, job: Job) -> Vec<Answer> {
        let (n, order) = (job.poses.len(), job.order);
        let what = format!(
            "{} {} {} {}",
            job.settings.tension.method.name(),
            if job.settings.tension.reference == TensionReference::Mid {
                "mid"
            } else {
                "min"
            },
            job.settings.cable.name(),
            job.settings.coupling.name()
        );
        self.jobs.send(job).expect("worker alive");
        let mut out: Vec<Answer> = (0..n)
            .map(|k| {
                self.answers.recv_timeout(BUDGET).unwrap_or_else(|e| {
                    panic!("{what}: pose {k} ({order:?}) gave no answer within {BUDGET:?}: {e}")
                })
            })
            .collect();
        if order == Order::Reverse {
            out.reverse();
        }
        out
    }
}

/// The random robot of `seed`: shape, 6–8 cables; one in four with `tension_max_n` = 10⁹ N.
fn robot_of(seed: u64) -> (Robot, Vec<[f64; 6]>) {
    let mut rng = Rng::new(seed);
    let shape = if rng.chance(0.5) {
        RobotShape::Suspended
    } else {
        RobotShape::FullyConstrained
    };
    let m = rng.int(6, 8);
    let mut spec = random_robot_spec(&mut rng, shape, m);
    if rng.chance(0.25) {
        spec.cable.tension_max_n = Some(cdpr::tension::MAX_TENSION_N);
        for c in &mut spec.cables {
            c.tension_max_n = None;
        }
    }
    let robot = Robot::from_spec(spec, "random.toml").expect("valid");
    let mut poses: Vec<[f64; 6]> = feasible_poses(&robot, &mut rng, 4, 2000)
        .iter()
        .map(Pose::to_array)
        .collect();
    for _ in 0..2 {
        poses.push(random_pose(&robot, &mut rng).to_array());
    }
    (robot, poses)
}

/// `‖Σ_i F_i + w‖` over the pattern's rows with `F_i = −(H x̂ + V ẑ)` applied at the platform
/// point: the decoupled residual, computed without the library's cable planes.
fn catenary_residual(robot: &Robot, pose: &[f64; 6], hv: &[(f64, f64, CableStatus)]) -> f64 {
    let p = Pose::from_slice(pose).unwrap();
    let rot = p.rotation();
    let up = -robot.gravity_m_s2().normalize();
    let mut total: Vector6<f64> = external_wrench(robot, &rot, &Load::default());
    for (c, &(h, v, _)) in robot.cables().iter().zip(hv) {
        let rb = rot * c.attachment_m;
        let d = p.position_m + rb - c.anchor_m;
        let horizontal = d - up * up.dot(&d);
        let x_hat = if horizontal.norm() > 0.0 {
            horizontal.normalize()
        } else {
            Vector3::zeros()
        };
        let f = -(x_hat * h + up * v);
        let m = rb.cross(&f);
        for k in 0..3 {
            total[k] += f[k];
            total[k + 3] += m[k];
        }
    }
    robot
        .motion()
        .rows()
        .iter()
        .map(|&k| total[k] * total[k])
        .sum::<f64>()
        .sqrt()
}

fn check_ok_row(
    robot: &Robot,
    pose: &[f64; 6],
    settings: &PipelineSettings,
    a: &Answer,
) -> Result<(), String> {
    let r = &a.report;
    let (lo, hi) = (robot.tension_min_n(), robot.tension_max_n());
    let max = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0f64, |m, x| m.max(x.abs()));
    let tau_max = max(&mut r.cables.iter().map(|c| c.tension_n));
    let w = external_wrench(
        robot,
        &Pose::from_slice(pose).unwrap().rotation(),
        &Load::default(),
    );
    let scale = 1.0 + max(&mut lo.iter().copied()).max(w.amax()).max(tau_max);
    // Tension solvers: 1e-10 of the numbers in play (+ round-off of τ_ref); 10× margin.
    let mid_ref = if settings.tension.reference == TensionReference::Mid
        || settings.tension.method != TensionMethod::Qpa
    {
        max(&mut lo.iter().zip(&hi).map(|(l, h)| 0.5 * (l + h)))
    } else {
        0.0
    };
    let eps = 1e-9 * scale + 640.0 * f64::EPSILON * mid_ref;
    for (i, c) in r.cables.iter().enumerate() {
        let numbers = [
            c.chord_m,
            c.length_m,
            c.arc_length_m,
            c.sag_correction_m,
            c.elongation_m,
            c.tension_n,
            c.tension_anchor_n,
        ];
        if numbers.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "cable {i}: a non-finite number in an ok row: {c:?}"
            ));
        }
        if c.tension_n < lo[i] - eps || c.tension_n > hi[i] + eps {
            return Err(format!(
                "cable {i}: platform-end tension {} outside [{}, {}] (ε {eps:e})",
                c.tension_n, lo[i], hi[i]
            ));
        }
        if ANCHOR_END_BOUND && c.tension_anchor_n > hi[i] + eps {
            return Err(format!(
                "cable {i}: anchor-end tension {} above {}",
                c.tension_anchor_n, hi[i]
            ));
        }
    }
    let res = r.equilibrium_residual;
    // Above the limit, or NaN.
    let over = |x: f64, limit: f64| x.is_nan() || x > limit;
    if settings.is_coupled() {
        if over(res, 1e-9) {
            return Err(format!("coupled residual {res:e} N > 1e-9 N"));
        }
    } else if settings.cable.is_heavy() {
        let reference = catenary_residual(robot, pose, &a.hv);
        if over((res - reference).abs(), 1e-9 * (1.0 + reference + scale)) {
            return Err(format!(
                "decoupled residual {res:e} N, recomputed {reference:e} N"
            ));
        }
    } else if over(res, 1e-9 * scale) {
        return Err(format!(
            "straight/elastic residual {res:e} N (scale {scale:e} N)"
        ));
    }
    Ok(())
}

fn check_robot(worker: &Worker, seed: u64, counts: &mut [usize; 3]) -> Result<(), String> {
    let (robot, poses) = robot_of(seed);
    let robot = Arc::new(robot);
    for tension in methods() {
        for cable in MODELS {
            for coupling in [Coupling::Decoupled, Coupling::Coupled] {
                let settings = PipelineSettings {
                    tension: tension.clone(),
                    cable,
                    coupling,
                    ..PipelineSettings::default()
                };
                let job = |order| Job {
                    robot: robot.clone(),
                    settings: settings.clone(),
                    poses: poses.clone(),
                    order,
                };
                let forward = worker.run(job(Order::Forward));
                let reverse = worker.run(job(Order::Reverse));
                let fresh = worker.run(job(Order::Fresh));
                let label = format!(
                    "seed {seed}: {} {:?} {} {}",
                    tension.method.name(),
                    tension.reference,
                    cable.name(),
                    coupling.name()
                );
                for (k, a) in forward.iter().enumerate() {
                    let ok = a.report.status == IkStatus::Ok;
                    counts[usize::from(ok)] += 1;
                    let compare = ok || !settings.is_coupled() || FAILED_COUPLED_ROWS_INDEPENDENT;
                    if compare && (a.json != reverse[k].json || a.json != fresh[k].json) {
                        return Err(format!(
                            "{label}: pose {k} depends on the rows before it:\n  in order {}\n  \
                             reversed {}\n  fresh    {}",
                            a.json, reverse[k].json, fresh[k].json
                        ));
                    }
                    if ok {
                        check_ok_row(&robot, &poses[k], &settings, a)
                            .map_err(|e| format!("{label}: pose {:?}: {e}", poses[k]))?;
                    } else {
                        counts[2] += usize::from(a.report.message.is_some());
                    }
                }
            }
        }
    }
    Ok(())
}

#[test]
fn random_robots_keep_the_pipeline_promises() {
    let worker = Worker::new();
    let counts = std::cell::RefCell::new([0usize; 3]);
    let mut runner = TestRunner::new(Config {
        cases: 40,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/random_robot_properties.txt",
        ))),
        rng_seed: RngSeed::Fixed(0x21),
        max_shrink_iters: 0,
        ..Config::default()
    });
    runner
        .run(&any::<u64>(), |seed| {
            check_robot(&worker, seed, &mut counts.borrow_mut()).map_err(TestCaseError::fail)
        })
        .unwrap();
    let [failed, ok, with_message] = counts.into_inner();
    eprintln!("random robots: {ok} ok rows, {failed} not ok ({with_message} with a message)");
    assert!(ok > 1000, "too few ok rows ({ok}) to mean anything");
    assert_eq!(failed, with_message, "every row that is not ok says why");
}
