//! Test support shared by the cdpr crates' integration tests (a dev-dependency only):
//! deterministic random robots "we did not design" and random wrench-feasible poses.
//!
//! A random robot has its anchors anywhere around a box (suspended: all near the top;
//! fully constrained: top and bottom; with heights that differ by centimetres, as on real
//! frames), random attachments on a random platform, random mass and centre-of-mass offset,
//! random cable material and diameter, and random tension bounds — including
//! `tension_min_n = 0` and very large `tension_max_n`.
//!
//! ```
//! use cdpr_testkit::{random_robot, feasible_poses, Rng, RobotShape};
//! let mut rng = Rng::new(7);
//! let robot = random_robot(&mut rng, RobotShape::Suspended, 8);
//! let poses = feasible_poses(&robot, &mut rng, 5, 2000);
//! assert!(poses.len() <= 5);
//! ```

#![warn(missing_docs)]

pub mod alloc;

use cdpr::cable::CableModel;
use cdpr::kinematics::Pose;
use cdpr::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::Coupling;
use cdpr::statics::{external_wrench, reduce_wrench, Load};
use cdpr::tension::{
    TensionMethod, TensionProblem, TensionReference, TensionSettings, TensionSolution,
    TensionSolver,
};
use cdpr::{Robot, RobotSpec, StraightIk};

/// xorshift64*: deterministic, no dependency.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed (any value; 0 is mapped to a fixed non-zero state).
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform integer in [lo, hi] (inclusive).
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + ((hi - lo + 1) as f64 * self.unit()) as usize
    }

    /// `true` with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// Where the anchors are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobotShape {
    /// All anchors near the top of the box (camera and warehouse robots, tho8-like).
    Suspended,
    /// Anchors near the top and near the bottom (motion simulators, IPAnema-like).
    FullyConstrained,
}

/// A random 6-DOF (`3R3T`) robot spec with `m` cables (m ≥ 6).
///
/// The frame is a box of random size (x, y half-extents 1–10 m, height 2–10 m); the cables
/// come in crossed pairs near the box's corners (every coordinate perturbed by up to 15 % of
/// the box, so anchor heights differ), attachments are random points on a platform of
/// half-size 0.05–0.6 m; mass 2–150 kg with a centre-of-mass offset up to a third of the
/// platform; steel or dyneema, d = 1–8 mm; `tension_min_n` ∈ {0, 0.1–30 N} and
/// `tension_max_n` 500 N – 10 kN (one robot in ten: 1e6 N), possibly per cable.
pub fn random_robot_spec(rng: &mut Rng, shape: RobotShape, m: usize) -> RobotSpec {
    let hx = rng.range(1.0, 10.0);
    let hy = hx * rng.range(0.6, 1.4);
    let height = rng.range(2.0, 10.0).max(0.5 * hx);
    let p = rng.range(0.05, 0.6);
    let mass = rng.range(2.0, 150.0);
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let mut cables = Vec::with_capacity(m);
    for i in 0..m {
        let (sx, sy) = corners[(i / 2) % 4];
        let top = match shape {
            RobotShape::Suspended => true,
            RobotShape::FullyConstrained => i % 2 == 0,
        };
        let jitter = |rng: &mut Rng, s: f64| s * rng.range(-0.15, 0.15);
        let anchor = [
            sx * hx + jitter(rng, hx),
            sy * hy + jitter(rng, hy),
            if top {
                height + jitter(rng, 0.05 * height)
            } else {
                jitter(rng, 0.05 * height)
            },
        ];
        let attachment = [rng.range(-p, p), rng.range(-p, p), rng.range(-p, p) * 0.5];
        cables.push((anchor, attachment));
    }
    let (d, material) = (
        rng.range(0.001, 0.008),
        if rng.chance(0.7) { "steel" } else { "dyneema" },
    );
    let tmin = if rng.chance(0.4) {
        0.0
    } else {
        rng.range(0.1, 30.0)
    };
    let tmax = if rng.chance(0.1) {
        1e6
    } else {
        rng.range(500.0, 10_000.0)
    };
    let com = [
        rng.range(-p, p) / 3.0,
        rng.range(-p, p) / 3.0,
        rng.range(-p, p) / 3.0,
    ];
    let i_diag = mass * (2.0 * p) * (2.0 * p) / 6.0;
    let mut text = format!(
        "name = \"random\"\nmotion = \"3R3T\"\n[platform]\nmass_kg = {mass:?}\ncom_m = {com:?}\n\
         inertia_kg_m2 = [{i_diag:?}, {i_diag:?}, {:?}, 0.0, 0.0, 0.0]\n[cable]\ndiameter_m = {d:?}\n\
         material = \"{material}\"\ntension_min_n = {tmin:?}\ntension_max_n = {tmax:?}\n",
        1.2 * i_diag
    );
    for (a, b) in &cables {
        text.push_str(&format!(
            "[[cables]]\nanchor_m = {a:?}\nattachment_m = {b:?}\n"
        ));
        if rng.chance(0.1) {
            text.push_str(&format!(
                "tension_max_n = {:?}\n",
                tmax * rng.range(0.5, 1.0)
            ));
        }
    }
    RobotSpec::from_toml(&text, "random.toml").expect("generated robot file parses")
}

/// A random validated robot (see [`random_robot_spec`]).
pub fn random_robot(rng: &mut Rng, shape: RobotShape, m: usize) -> Robot {
    let spec = random_robot_spec(rng, shape, m);
    Robot::from_spec(spec, "random.toml").expect("generated robot is valid")
}

/// The forward-kinematics test population (`fk_any_start.rs`, `fk_rest_poses.rs`):
/// `robots` random robots from `seed` — every third fully constrained, the others suspended;
/// every fourth with 6–10 cables, the others 8 — each with up to `per` [`feasible_poses`]
/// (from `40 per` draws); robots without a feasible pose are left out.
pub fn fk_population(seed: u64, robots: usize, per: usize) -> Vec<(Robot, Vec<Pose>)> {
    let mut rng = Rng::new(seed);
    (0..robots)
        .map(|k| {
            let shape = if k % 3 == 2 {
                RobotShape::FullyConstrained
            } else {
                RobotShape::Suspended
            };
            let m = if k % 4 == 3 { 6 + k % 5 } else { 8 };
            let robot = random_robot(&mut rng, shape, m);
            let poses = feasible_poses(&robot, &mut rng, per, 40 * per);
            (robot, poses)
        })
        .filter(|(_, p)| !p.is_empty())
        .collect()
}

/// Whether a robot's tension floor lets sagging cables hang: every `tension_min_n ≥ 1 N`
/// (a sagging cable cannot hang at 0 N, SPEC §7.1; the sagging FK round trips skip the rest).
pub fn sagging_cables_can_hang(robot: &Robot) -> bool {
    robot.tension_min_n().iter().all(|&t| t >= 1.0)
}

/// The exact inverse kinematics the forward-kinematics round trips start from: the coupled
/// IK (straight cables: the plain one) with `qpa` at the lowest tensions, for one robot and
/// cable model.
pub struct RoundTripIk(Pipeline);

impl RoundTripIk {
    /// The IK of `robot` with cables of `model`.
    pub fn new(robot: &Robot, model: CableModel) -> RoundTripIk {
        let settings = PipelineSettings {
            tension: TensionSettings {
                method: TensionMethod::Qpa,
                reference: TensionReference::Min,
            },
            cable: model,
            coupling: Coupling::Coupled,
            ..PipelineSettings::default()
        };
        RoundTripIk(Pipeline::new(robot, settings))
    }

    /// The report at `pose` and its unstrained lengths `L0`, m; `None` unless it is `ok`.
    pub fn solve(&mut self, robot: &Robot, pose: &Pose) -> Option<(IkReport, Vec<f64>)> {
        let r = self.0.solve(robot, &pose.to_array());
        if r.status != IkStatus::Ok {
            return None;
        }
        let lengths = r.cables.iter().map(|c| c.length_m).collect();
        Some((r, lengths))
    }
}

/// The distance between two poses: the largest position difference, m, and the largest
/// rotation-matrix entry difference (≈ the rotation angle between them, rad; equal rotations
/// with other Euler angles, e.g. `rx + 2π`, are the same pose — `angle()` of `R₁ᵀR₂` goes
/// through acos, whose round-off near 0 is 1e-8).
pub fn pose_distance(a: &Pose, b: &Pose) -> f64 {
    let dp = (a.position_m - b.position_m).amax();
    dp.max((a.rotation().matrix() - b.rotation().matrix()).amax())
}

/// A random pose inside the anchors' bounding box (shrunk to its central 70 % horizontally,
/// between 15 % and 75 % of its height), orientation angles up to ±0.15 rad; components
/// outside the robot's motion pattern are 0.
pub fn random_pose(robot: &Robot, rng: &mut Rng) -> Pose {
    let (lo, hi) = robot.anchor_box();
    let mut q = [0.0; 6];
    for k in 0..2 {
        let c = 0.5 * (lo[k] + hi[k]);
        let h = 0.35 * (hi[k] - lo[k]);
        q[k] = rng.range(c - h, c + h);
    }
    let height = (hi[2] - lo[2]).max(1.0);
    let base = if hi[2] - lo[2] < 1.0 {
        hi[2] - height
    } else {
        lo[2]
    };
    q[2] = base + rng.range(0.15, 0.75) * height;
    for v in q.iter_mut().skip(3) {
        *v = rng.range(-0.15, 0.15);
    }
    // Components outside the robot's motion pattern (a planar or translational robot) are 0.
    let rows = robot.motion().rows();
    for (k, v) in q.iter_mut().enumerate() {
        if !rows.contains(&k) {
            *v = 0.0;
        }
    }
    Pose::from_slice(&q).expect("finite pose")
}

/// Up to `n` random poses (from at most `tries` draws of [`random_pose`]) at which the
/// straight-cable tension distribution under gravity is feasible with a margin: `qpa` with
/// `τ_ref = mid` finds tensions at least 1 % of the range inside both bounds.
pub fn feasible_poses(robot: &Robot, rng: &mut Rng, n: usize, tries: usize) -> Vec<Pose> {
    let (dof, m) = (robot.dof(), robot.cable_count());
    let settings = TensionSettings {
        method: TensionMethod::Qpa,
        reference: cdpr::tension::TensionReference::Mid,
    };
    let mut solver = TensionSolver::new(settings, dof, m);
    let mut ik = StraightIk::new(robot);
    let mut sol = TensionSolution::new(m);
    let (tmin, tmax) = (robot.tension_min_n(), robot.tension_max_n());
    let mut wrench = vec![0.0; dof];
    let mut out = Vec::new();
    for _ in 0..tries {
        if out.len() == n {
            break;
        }
        let pose = random_pose(robot, rng);
        if ik.compute(robot, &pose).is_err() {
            continue;
        }
        let w6 = external_wrench(robot, &ik.rotation, &Load::default());
        reduce_wrench(robot, &w6, &mut wrench);
        let problem = TensionProblem {
            structure: &ik.structure,
            wrench: &wrench,
            tension_min_n: &tmin,
            tension_max_n: &tmax,
        };
        solver.solve(&problem, &mut sol);
        let margin_ok = sol.status.is_feasible()
            && (0..m).all(|i| {
                let band = 0.01 * (tmax[i] - tmin[i]).min(1e4);
                sol.tensions_n[i] >= tmin[i] + band && sol.tensions_n[i] <= tmax[i] - band
            });
        if margin_ok {
            out.push(pose);
        }
    }
    out
}

/// How [`with_random_pulleys`] orients the swivel axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PulleyAxes {
    /// Vertical swivel axes (`axis = (0, 0, ±1)`, random sign), as on most frames.
    Vertical,
    /// Axes tilted up to 60° from the vertical in a random direction (random sign).
    Tilted,
    /// Per cable, vertical or tilted at random (even odds).
    Mixed,
}

/// A random swivel axis as `axes` asks.
fn random_axis(rng: &mut Rng, axes: PulleyAxes) -> [f64; 3] {
    let sign = if rng.chance(0.5) { 1.0 } else { -1.0 };
    let tilted = match axes {
        PulleyAxes::Vertical => false,
        PulleyAxes::Tilted => true,
        PulleyAxes::Mixed => rng.chance(0.5),
    };
    if !tilted {
        return [0.0, 0.0, sign];
    }
    let tilt = rng.range(0.0, 60f64.to_radians());
    let az = rng.range(0.0, std::f64::consts::TAU);
    [
        tilt.sin() * az.cos(),
        tilt.sin() * az.sin(),
        sign * tilt.cos(),
    ]
}

/// `spec` with a guide pulley at every anchor (SPEC §7.3): radius 2–15 cm, axes as asked.
/// The anchors become the pulleys' entry points, so the robot keeps its geometry up to the
/// pulleys. A pulley that would hold the home platform point inside it (an invalid robot)
/// is drawn again, at most 20 times, then halved in radius until the point is outside; the
/// result is a valid robot whenever `spec` is (no home platform point at an anchor).
pub fn with_random_pulleys(spec: &RobotSpec, rng: &mut Rng, axes: PulleyAxes) -> RobotSpec {
    let mut out = spec.clone();
    for c in &mut out.cables {
        let (anchor, point) = (c.anchor_m.into(), c.attachment_m.into());
        let outside = |r: f64, axis: [f64; 3]| {
            cdpr::model::Pulley::new(r, axis.into())
                .is_some_and(|p| p.centre_distance(&anchor, &point) > r)
        };
        // (Axis first, then radius: the draws of the generator before `Mixed`.)
        let draw = |rng: &mut Rng| {
            let axis = random_axis(rng, axes);
            (rng.range(0.02, 0.15), axis)
        };
        let (mut radius_m, mut axis) = draw(rng);
        for _ in 0..20 {
            if outside(radius_m, axis) {
                break;
            }
            (radius_m, axis) = draw(rng);
        }
        while !outside(radius_m, axis) && radius_m > 1e-6 {
            radius_m *= 0.5;
        }
        c.pulley = Some(cdpr::model::PulleySpec { radius_m, axis });
    }
    out
}

/// The path of `name` in this test process's own temporary folder (`<temp>/cdpr-<tag>-<pid>/`,
/// created if needed); nothing is written.
pub fn temp_path(tag: &str, name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cdpr-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create the test's temporary folder");
    dir.join(name)
}

/// Writes `bytes` to `name` in this test process's own temporary folder (`temp_path`) and
/// returns the path.
pub fn temp_file(tag: &str, name: &str, bytes: impl AsRef<[u8]>) -> std::path::PathBuf {
    let path = temp_path(tag, name);
    std::fs::write(&path, bytes).expect("write a temporary test file");
    path
}
