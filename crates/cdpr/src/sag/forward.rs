//! The forward geometrico-static problem with sagging cables (SPEC §3.5): given the
//! unstrained lengths `L0` and the load, the pose where the platform is in equilibrium under
//! the cables' end forces.
//!
//! The 6 + 2m equations (catenary end points + equilibrium) in the unknowns (pose, `H_i`,
//! `V_i`) are solved by eliminating the cables: for a trial pose each cable's `(H_i, V_i)`
//! follows from its own `L0_i` and end point (the per-cable inverse "given L0 and the end
//! point"), which leaves the `n` equilibrium equations `R(q) = Σ [f_i ; (R b_i) × f_i] + w = 0`
//! in the `n` pose components of the motion pattern. They are solved by damped Newton with a
//! backtracking line search on `‖R‖`. The Jacobian is analytic: with `p_i = r + R b_i`, the
//! cable plane `(x̂, ẑ, x_m, z_m)` of `p_i` and the per-cable sensitivity `S = ∂(H,V)/∂(x_m,z_m)`
//! ([`crate::cable::CableSensitivity`]), the pull `f_i = −(H x̂ + V ẑ)` changes by
//! `K_i = ∂f_i/∂p_i = −[x̂ (S₀₀ x̂ + S₀₁ ẑ)ᵀ + ẑ (S₁₀ x̂ + S₁₁ ẑ)ᵀ + (H/x_m)(I − ẑẑᵀ − x̂x̂ᵀ)]`,
//! and `∂p_i/∂r = I`, `∂p_i/∂α_j = e_j × R b_i` (`e_j` the columns of `E(α)`, `ω = E α̇`), so
//! `∂F/∂q = Σ K_i ∂p_i/∂q` and `∂M/∂q = Σ [∂(R b_i)/∂q × f_i + R b_i × K_i ∂p_i/∂q]` plus the
//! turn of the weight's moment. Where a cable has no sensitivity (vertical, singular) the
//! Jacobian falls back to central differences (12 evaluations). A massless elastic
//! cable longer than its chord is slack (zero force); a straight (rigid) cable model has no
//! force law, so it is the geometric forward kinematics.

mod continuation;
mod descent;
mod elastic;
mod joint;
mod lowest;
mod over_pulleys;
mod rest_search;
mod spread;
mod warm;

pub use descent::is_stable_equilibrium;

use nalgebra::{DMatrix, DVector, Vector3, Vector6};

use super::equilibrium::{CablePull, WrenchJacobian};
use crate::cable::cable_solvers;
use crate::cable::pulley::{self, PulleyCable, PulleySolution};
use crate::cable::{CableModel, CablePlane, CableSolution, CableSolver, CableState, CableStatus};
use crate::kinematics::euler_rate_matrix;
use crate::kinematics::{
    default_starts, forward_kinematics, forward_kinematics_from, FkSettings, FkSolution, FkStatus,
};
use crate::statics::{external_wrench, reduce_wrench, Load};
use crate::tension::{TensionProblem, TensionSettings, TensionSolution, TensionSolver};
use crate::{Pose, PoseError, Robot, StraightIk};

/// Length residual, relative to the mean length, at which the straight forward kinematics
/// that starts the sagging solve stops (its lengths are the sagging cables' `L0`).
const STRAIGHT_START_TOLERANCE: f64 = 1e-4;

/// The sag, `w·chord/τ` of the most sagging cable, above which a rest pose's mirror tilt is
/// one more start of the search ([`SagFkSolver`]'s method). Taut cables (below it) hold
/// the platform near the straight geometry, whose starts find its rest poses.
const MIRROR_SAG_RATIO: f64 = 0.25;

/// The tilt, rad, above which a rest pose's mirror tilt is one more start whatever the sag
/// (taut cables can hold a platform turned far over, e.g. on its side, with lengths that
/// fit a level pose as well).
const MIRROR_TILT_RAD: f64 = 0.5;

/// Whether a rest pose hangs on heavily sagging cables (`w·chord/τ >` [`MIRROR_SAG_RATIO`]) or
/// is tilted far (> [`MIRROR_TILT_RAD`]): the rest poses the search looks around for more.
fn heavy_or_tilted(robot: &Robot, pose: &Pose, cables: &[CableSolution]) -> bool {
    sag_ratio(robot, cables) > MIRROR_SAG_RATIO || pose.rotation().angle() > MIRROR_TILT_RAD
}

/// The largest `w·chord/τ` of the cables (weight of the chord's length over the tension).
fn sag_ratio(robot: &Robot, cables: &[CableSolution]) -> f64 {
    let g = robot.gravity_m_s2();
    (cables.iter().zip(robot.cables())).fold(0.0, |a, (c, rc)| {
        a.max(rc.props.weight_per_m_n(g) * c.chord_m / c.tension_n)
    })
}

/// The tension bound, N, of "could straight cables hold the load here at all" (SPEC's largest
/// allowed `tension_max_n`).
const MAX_TENSION_N: f64 = 1e9;

/// Settings of [`sagging_fk`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagFkSettings {
    /// Equilibrium residual target, N, relative to `max(1, ‖w‖)`. Default `1e-12`: with cable
    /// stiffnesses of 10³–10⁶ N/m this places the platform to far better than 1e-9 m.
    pub relative_tolerance: f64,
    /// Newton iteration cap. Default 60.
    pub max_iterations: usize,
    /// Largest step per iteration, m or rad. Default 0.05 (keeps Newton inside the basin).
    pub max_step: f64,
    /// Also converged when the Newton step is below this, m or rad, and the residual is
    /// within `1e-6·max(1, ‖w‖)` (the round-off floor of nearly taut cables). Default `1e-12`.
    pub step_tolerance: f64,
    /// An equilibrium that the lengths do not pin down to this, m or rad — the residual
    /// tolerance over the platform's smallest stiffness — is [`FkStatus::Singular`] (a
    /// near-mechanism: other equilibria within that distance fit the lengths as well).
    /// Default `1e-6`.
    pub indeterminate_m: f64,
    /// Without a guess, this many more starts spread over the anchors' box and tilts up to
    /// ±0.6 rad (a Halton sequence: deterministic), for rest poses the default search does
    /// not look for — a flipped platform, a second rest pose no start's basin reaches; one
    /// more makes the answer [`FkStatus::Ambiguous`] (`spread.rs`). Sagging and elastic
    /// models; each start costs about one solve from a guess. Default 0.
    pub spread_starts: usize,
}

impl Default for SagFkSettings {
    fn default() -> Self {
        SagFkSettings {
            relative_tolerance: 1e-12,
            max_iterations: 60,
            max_step: 0.05,
            step_tolerance: 1e-12,
            indeterminate_m: 1e-6,
            spread_starts: 0,
        }
    }
}

/// Result of [`sagging_fk`].
#[derive(Debug, Clone, PartialEq)]
pub struct SagFkSolution {
    /// Equilibrium pose.
    pub pose: Pose,
    /// Status (`Singular`: the Jacobian lost rank, e.g. an unstable or indeterminate pose).
    pub status: FkStatus,
    /// Equilibrium residual `‖R(q)‖`, N (the length residual, m, for straight cables).
    pub residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Each cable at the final pose (H, V, tensions, sag quantities).
    pub cables: Vec<CableSolution>,
    /// [`FkStatus::Ambiguous`]: every other pose found that fits the lengths (for sagging
    /// cables, other stable equilibria — heavily sagging cables can have three or more; for
    /// straight cables, the geometric solution's other root whose load the cables can hold
    /// as well); empty otherwise.
    pub alternatives: Vec<Pose>,
}

impl SagFkSolution {
    /// [`FkStatus::Ambiguous`]: another pose that fits the lengths, the first of
    /// [`SagFkSolution::alternatives`].
    pub fn alternative(&self) -> Option<Pose> {
        self.alternatives.first().copied()
    }
}

/// How far apart two poses are: the largest position difference, m, or rotation-matrix
/// entry difference (≈ the angle between them, rad; Euler angles that differ by 2π, or
/// that name one rotation in two ways, are the same pose).
fn pose_gap(a: &Pose, b: &Pose) -> f64 {
    let dp = (a.position_m - b.position_m).amax();
    dp.max((a.rotation().matrix() - b.rotation().matrix()).amax())
}

/// How far a rest pose of heavily sagging cables is pushed along its softest direction
/// (largest component, m or rad), both ways, to look for another rest pose nearby. (The
/// random robots' lengths of heavily sagging cables have two rest poses 0.3 rad apart along
/// it, the second's basin reached by no other start: seed 17, issue #15.)
const SOFT_PUSHES: [f64; 6] = [0.03, -0.03, 0.1, -0.1, 0.3, -0.3];

/// The most starts the search appends around the rest poses it finds (each rest pose of
/// heavily sagging cables, or strongly tilted, adds up to eleven).
const MAX_SPAWNED: usize = 27;

/// A trial pose this close (m, or rad of rotation-matrix entries) to a rest pose already
/// found is in that pose's basin: the search's starts and Newton's iterates stop there.
/// (Lengths of heavily sagging cables can have two rest poses 2 cm apart.)
const JOIN_RADIUS: f64 = 3e-3;

/// Appends `p` to the search's starts unless it is within a centimetre (or 0.01 rad) of one
/// of them (then it is in that start's basin).
fn push_start(starts: &mut Vec<Pose>, p: Pose) {
    if starts.iter().all(|s| pose_gap(s, &p) > 1e-2) {
        starts.push(p);
    }
}

/// The pose with the opposite tilt (angles negated): a platform on sagging or soft cables
/// can rest tilted either way.
fn mirror_tilt(p: &Pose) -> Pose {
    Pose {
        angles_rad: -p.angles_rad,
        ..*p
    }
}

/// The pose with its tilt (angles) scaled by `factor` (0: level).
fn scaled_tilt(p: &Pose, factor: f64) -> Pose {
    Pose {
        angles_rad: p.angles_rad * factor,
        ..*p
    }
}

/// Appends the starts around a pose of heavily sagging cables: its mirror tilt, the pose
/// with its roll or its pitch alone negated, the level pose at its position and the pose
/// with half its tilt.
fn push_tilts(starts: &mut Vec<Pose>, p: &Pose) {
    push_start(starts, mirror_tilt(p));
    for axis in 0..2 {
        let mut one = *p;
        one.angles_rad[axis] = -one.angles_rad[axis];
        push_start(starts, one);
    }
    push_start(starts, scaled_tilt(p, 0.0));
    push_start(starts, scaled_tilt(p, 0.5));
}

/// The force residual, N, at which the energy descent from `start` has come to rest.
fn rest_tolerance(robot: &Robot, start: &Pose, load: &Load) -> f64 {
    1e-6 * external_wrench(robot, &start.rotation(), load)
        .norm()
        .max(1.0)
}

struct Evaluator<'a> {
    robot: &'a Robot,
    load: &'a Load,
    lengths: &'a [f64],
    solvers: Vec<CableSolver>,
    ik: StraightIk,
    warm: Vec<Option<CableState>>,
    /// Cables over pulleys: the solutions at the last accepted pose (warm starts).
    pulley_warm: Vec<Option<PulleySolution>>,
    /// Cables over pulleys: the solutions of the last evaluation.
    pulleys: Vec<Option<PulleySolution>>,
    /// `R(q)` of the last evaluation (the pattern's rows).
    residual: DVector<f64>,
    /// The cables of the last evaluation.
    cables: Vec<CableSolution>,
}

impl<'a> Evaluator<'a> {
    /// An evaluator of `solvers` for the unstrained `lengths` under `load`, no warm starts.
    fn new(
        robot: &'a Robot,
        load: &'a Load,
        lengths: &'a [f64],
        solvers: &[CableSolver],
    ) -> Evaluator<'a> {
        let m = robot.cable_count();
        Evaluator {
            robot,
            load,
            lengths,
            solvers: solvers.to_vec(),
            ik: StraightIk::new(robot),
            warm: vec![None; m],
            pulley_warm: vec![None; m],
            pulleys: vec![None; m],
            residual: DVector::zeros(robot.motion().rows().len()),
            cables: Vec::with_capacity(m),
        }
    }

    /// `R(q)` and the cables into `self.residual` and `self.cables` (buffers reused), or
    /// `false` if some cable has no solution at this pose (then they are not meaningful; the
    /// solutions of cables over pulleys are left in `self.pulleys`).
    fn eval(&mut self, q: &[f64; 6]) -> bool {
        self.eval_into(q).is_some()
    }

    fn eval_into(&mut self, q: &[f64; 6]) -> Option<()> {
        let pose = Pose::from_slice(q).ok()?;
        self.ik.compute(self.robot, &pose).ok()?;
        let w6: Vector6<f64> = external_wrench(self.robot, &self.ik.rotation, self.load);
        let mut total = w6;
        self.cables.clear();
        for (i, c) in self.robot.cables().iter().enumerate() {
            let point = &self.ik.platform_point_m[i];
            let (sol, plane, over) = pulley::solve_cable_length(
                c,
                &self.solvers[i],
                point,
                self.lengths[i],
                self.robot.gravity_m_s2(),
                self.warm[i].as_ref(),
                self.pulley_warm[i].as_ref(),
            )?;
            if over.is_some() {
                self.pulleys[i] = over;
            }
            let f: Vector3<f64> = match sol.status {
                CableStatus::Converged => plane.force_on_platform(sol.h_n, sol.v_n),
                CableStatus::Slack => Vector3::zeros(),
                _ => return None,
            };
            let mom = self.ik.rb[i].cross(&f);
            for k in 0..3 {
                total[k] += f[k];
                total[k + 3] += mom[k];
            }
            self.cables.push(sol);
        }
        let rows = self.robot.motion().rows();
        for (r, &k) in self.residual.iter_mut().zip(rows) {
            *r = total[k];
        }
        Some(())
    }
}

/// Solves the sagging forward problem for the winch commands `lengths_m` under `load`, from
/// `guess` (default: the straight-cable forward kinematics of the lengths, from its default
/// start; see [`SagFkSolver`]). Each cable's true unstrained length is its command plus its
/// `length_offset_m` (SPEC §7.6; the reported [`SagFkSolution::cables`] carry the true
/// lengths). Allocates its scratch: along a trajectory use a [`SagFkSolver`].
pub fn sagging_fk(
    robot: &Robot,
    model: CableModel,
    lengths_m: &[f64],
    load: &Load,
    guess: Option<&Pose>,
    settings: &SagFkSettings,
) -> Result<SagFkSolution, PoseError> {
    SagFkSolver::new(robot, model).solve(robot, lengths_m, load, guess, settings)
}

/// The sagging forward problem's solver for one robot and cable model, with its scratch and
/// (optionally) the previous solution as the next start.
///
/// **Method.** From the straight-cable forward kinematics of the lengths (its default start
/// does not depend on the anchors' layout, SPEC §7.2) and cable forces estimated there (the
/// tension distribution of the load at the lowest tensions above a floor of a tenth of the
/// load per cable, and each cable's physical guess at its tension), Newton's method on the
/// pose and all cable forces together (`joint.rs`: one evaluation of each cable per step).
/// Without a guess, also from the straight solution's alternative, from each root of the
/// closed-form estimate (starts within 1 cm of an earlier one skipped, those within 3 mm of
/// a rest pose found, and those where no cable pulls against gravity). Sagging cables'
/// lengths can have several stable equilibria, so around each rest pose found whose cables
/// sag heavily (`w·chord/τ > 0.25`) or that is tilted by more than 0.5 rad, and each
/// unstable equilibrium Newton ends at from a first start, more starts (at most 27 in all):
/// the opposite tilt (angles negated), the roll or the pitch alone negated, the level pose
/// and half the tilt at its position, and (rest poses) pushes of ±0.03, ±0.1 and ±0.3 along
/// its softest stiffness direction. Where cables sag heavily, also the equilibrium of the
/// coupled IK at each first start (the library's tension method, no upper bound; the start
/// first moved to where the IK's lengths fit the commanded ones better) carried along the
/// change of lengths to the commanded ones (`continuation.rs`); where no rest pose is found at
/// all, also from the level platform's lowest position the lengths allow (its rest position on
/// weightless springs: a convex problem) and the springs' rest pose from there (`lowest.rs`).
/// Two distinct stable
/// equilibria are [`FkStatus::Ambiguous`] ([`SagFkSolution::alternatives`] holds the
/// others); of three or more, those whose cables
/// stay within the robot's tension bounds come first. A start whose Newton ends at an
/// unstable equilibrium, or at none, is followed by the energy descent to where the platform
/// released there comes to rest (`descent.rs`; both ways off an unstable equilibrium), then
/// Newton again. A guess is first tried with each cable's forces for its length there (a
/// guess that is a rest pose stays). A heavy model whose joint Newton does not converge, and the
/// massless elastic model (whose cables may be slack; its search without a guess:
/// `elastic.rs`), use the eliminating method: each
/// cable's given-length solve at every trial pose, damped Newton on the equilibrium alone
/// (robust, ~10× slower). Massless straight cables are the geometric forward kinematics;
/// when it is ambiguous, the pose whose load the cables can hold (qpa) is kept. A robot with
/// guide pulleys runs this search with the eliminating method, with or without a guess
/// (`over_pulleys.rs`; inextensible catenaries, where it finds nothing from a start, first
/// through stiffening elastic cables).
///
/// **Warm start** ([`SagFkSolver::with_warm_start`]): given a guess, the previous converged
/// solution's cable forces are the start and the straight kinematics is skipped; when the
/// guess is the previous solution's pose, pose and forces are extrapolated through the last
/// two solutions along the change of lengths (`warm.rs`) — two Newton steps per pose along a
/// trajectory (falls back to the cold path if that fails).
#[derive(Debug, Clone)]
pub struct SagFkSolver {
    model: CableModel,
    solvers: Vec<CableSolver>,
    /// The elastic catenary's cables without their weight (a stage before the catenaries
    /// where their joint Newton from the start fails), `None` for the inextensible catenary.
    springs: Option<Vec<CableSolver>>,
    joint: joint::Joint,
    tension: TensionSolver,
    solution: TensionSolution,
    ik: StraightIk,
    wrench: Vec<f64>,
    warm_start: bool,
    history: warm::History,
    /// The warm start's cable forces (scratch).
    start_hv: Vec<(f64, f64)>,
    /// The coupled IK of the continuation starts and its cables (`continuation.rs`; made
    /// when first needed).
    coupled: Option<(super::CoupledSolver, Vec<CableSolution>)>,
}

impl SagFkSolver {
    /// A solver for `robot`'s cables with `model`.
    pub fn new(robot: &Robot, model: CableModel) -> SagFkSolver {
        let (n, m) = (robot.dof(), robot.cable_count());
        let solvers = cable_solvers(robot, model);
        let springs = (model == CableModel::ElasticCatenary).then(|| {
            (solvers.iter())
                .map(|s| {
                    let mut light = *s;
                    light.params.weight_per_m_n = 0.0;
                    light
                })
                .collect()
        });
        SagFkSolver {
            model,
            solvers,
            springs,
            joint: joint::Joint::default(),
            tension: TensionSolver::new(TensionSettings::default(), n, m),
            solution: TensionSolution::new(m),
            ik: StraightIk::new(robot),
            wrench: vec![0.0; n],
            warm_start: false,
            history: warm::History::default(),
            start_hv: Vec::new(),
            coupled: None,
        }
    }

    /// Starts from the previous converged solution's cable forces when a guess is given (a
    /// trajectory's plant: the guess is the previous pose, or a prediction). Off by default:
    /// then a solve does not depend on the ones before it.
    pub fn with_warm_start(mut self, on: bool) -> SagFkSolver {
        self.warm_start = on;
        self
    }

    /// Solves for the winch commands `lengths_m` under `load` (see the type docs and
    /// [`sagging_fk`]; the cables' `length_offset_m` are added here).
    pub fn solve(
        &mut self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        guess: Option<&Pose>,
        settings: &SagFkSettings,
    ) -> Result<SagFkSolution, PoseError> {
        let found = self.search(robot, lengths_m, load, guess, settings)?;
        let spread =
            settings.spread_starts > 0 && guess.is_none() && self.model != CableModel::Straight;
        if !spread {
            return Ok(found);
        }
        // (The stability check takes the true unstrained lengths.)
        let offset = with_offsets(robot, lengths_m);
        let true_lengths = offset.as_deref().unwrap_or(lengths_m);
        Ok(self.with_spread_starts(robot, lengths_m, true_lengths, load, settings, found))
    }

    /// The default start's search (the type docs), or the solve from `guess`.
    fn search(
        &mut self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        guess: Option<&Pose>,
        settings: &SagFkSettings,
    ) -> Result<SagFkSolution, PoseError> {
        let offset = with_offsets(robot, lengths_m);
        let lengths_m = offset.as_deref().unwrap_or(lengths_m);
        let model = self.model;
        // The joint Newton has no pulley physics: cables over guide pulleys (SPEC §7.3) take
        // the eliminating method, whose per-cable solve goes over the pulley.
        let heavy = model.is_heavy() && !robot.has_pulleys();
        if let (true, true, Some(g)) = (self.warm_start, heavy, guess) {
            let valid = lengths_m.len() == robot.cable_count()
                && lengths_m.iter().all(|l| l.is_finite() && *l > 0.0);
            let mut q = [0.0; 6];
            let mut hv = std::mem::take(&mut self.start_hv);
            let mut it = 0;
            if valid
                && self
                    .history
                    .start(lengths_m, &g.to_array(), &mut q, &mut hv)
            {
                let solvers = &self.solvers;
                let out = self
                    .joint
                    .solve(robot, solvers, lengths_m, load, &q, &hv, settings, &mut it);
                self.start_hv = hv;
                if let Some(c) = out.filter(|c| c.stable()) {
                    return Ok(self.converged(c, lengths_m, it, settings));
                }
            } else {
                self.start_hv = hv;
            }
        }
        self.history.clear();
        // Unstrained lengths of sagging (or stretched) cables are not chord lengths: no
        // pose fits them exactly, and the straight solve is only the start — a pose whose
        // chords match them to a few millimetres (a few steps) is as good as the
        // least-squares fit (dozens).
        let start_fk = match model {
            CableModel::Straight => FkSettings::default(),
            _ => FkSettings {
                tolerance_m: STRAIGHT_START_TOLERANCE
                    * (lengths_m.iter().sum::<f64>() / lengths_m.len().max(1) as f64),
                ..FkSettings::default()
            },
        };
        // Without a guess, the straight fit runs from the closed-form estimate's roots; for
        // heavy cables only from those where some cable pulls against gravity (the mirror
        // image above a suspended robot's anchors holds no weight, and its fit costs most of
        // the straight solve), unless that leaves none.
        let roots = match guess {
            None => default_starts(robot, lengths_m),
            Some(_) => [None, None],
        };
        let straight = if guess.is_some() {
            forward_kinematics(robot, lengths_m, guess, &start_fk)?
        } else if heavy {
            let mut pulling = roots;
            for r in pulling.iter_mut() {
                let holds = r.as_ref().is_some_and(|p| {
                    self.ik.compute(robot, p).is_ok() && self.pulls_up(robot) == Some(true)
                });
                if !holds {
                    *r = None;
                }
            }
            let from = if pulling.iter().any(Option::is_some) {
                &pulling
            } else {
                &roots
            };
            forward_kinematics_from(robot, lengths_m, from, &start_fk)?
        } else {
            forward_kinematics_from(robot, lengths_m, &roots, &start_fk)?
        };
        if model == CableModel::Straight {
            return Ok(self.straight(robot, load, straight));
        }
        let mut iterations = straight.iterations;
        if heavy {
            // Starts: the caller's estimate of the sagging pose, else the straight pose(s);
            // cable forces from the low tension distribution, then from a stiffer one when
            // that ends in an unstable equilibrium.
            let poses: Vec<Pose> = match guess {
                Some(g) => vec![*g],
                None => [Some(straight.pose), straight.alternative]
                    .into_iter()
                    .flatten()
                    .collect(),
            };
            let mut stable: Vec<(joint::Converged, Vec<CableSolution>)> = Vec::new();
            let mut unstable = None;
            // Without a guess, also from each root of the straight problem's closed-form
            // estimate (SPEC §7.2): lengths of sagging cables can have several stable
            // equilibria (e.g. one where some cables hang nearly slack), each start finds the
            // one whose basin it is in, and two distinct ones are [`FkStatus::Ambiguous`]. The
            // estimate is the better start where the cables sag much (the straight
            // least-squares fit of lengths far longer than the chords drifts by up to
            // metres), and where the straight fit sits on the wrong side — a suspended robot's
            // mirror image above the anchors fits sagging lengths better than the true pose
            // near the floor (large16 at z = 1 m). (The straight solution is the local fit
            // from these roots: their fits are no new starts.)
            // The starts in order, the first being the straight pose (or the guess).
            let mut starts: Vec<Pose> = Vec::with_capacity(poses.len() + 2);
            for p in poses.iter().chain(roots.iter().flatten()) {
                push_start(&mut starts, *p);
            }
            // Starts from the lengths alone; mirror starts are appended behind them.
            let first_starts = starts.len();
            let mut k = 0;
            // Rounds: the starts, then (heavily sagging cables) the continuation's, then the
            // starts its rest poses added.
            let mut continued = false;
            let mut lowered = false;
            loop {
                while k < starts.len() {
                    let start = starts[k];
                    k += 1;
                    let k = k - 1;
                    // A start within a centimetre of a rest pose already found is in its basin.
                    if stable
                        .iter()
                        .any(|(c, _)| pose_gap(&c.pose, &start) <= JOIN_RADIUS)
                    {
                        continue;
                    }
                    // The straight kinematics of the start (`self.ik`, for the start's forces).
                    if self.ik.compute(robot, &start).is_err() {
                        continue;
                    }
                    // None where no cable pulls against gravity at all (the mirror image above a
                    // suspended robot's anchors: Newton would walk metres at `max_step` per step
                    // to end where the other starts end).
                    if k > 0 && self.pulls_up(robot) != Some(true) {
                        continue;
                    }
                    // A guess first with each cable's forces for its length at the guess (exact
                    // where the guess is a rest pose: Newton stays there).
                    if k == 0 && guess.is_some() {
                        let q = start.to_array();
                        let solvers = &self.solvers;
                        if let Some(hv) =
                            descent::length_forces(robot, solvers, lengths_m, load, &q)
                        {
                            let mut it = 0;
                            let out = self
                                .joint
                                .solve(robot, solvers, lengths_m, load, &q, &hv, settings, &mut it);
                            iterations += it;
                            if let Some(c) = out.filter(|c| c.stable()) {
                                let cables = self.joint.cables(solvers, lengths_m, it);
                                stable.push((c, cables));
                                continue;
                            }
                        }
                    }
                    // This start's outcome: a stable equilibrium, else the first unstable one.
                    let (mut rests, mut tipping) = (false, None);
                    for stiff in [false, true] {
                        let Some((hv, holds)) = self.start_forces(robot, load, stiff) else {
                            continue;
                        };
                        // Where straight cables cannot hold the load, one try without the stiff
                        // retry.
                        if k > 0 && !holds && stiff {
                            break;
                        }
                        let (q, mut it) = (start.to_array(), 0);
                        let solvers = &self.solvers;
                        // Newton stops where it joins a rest pose already found.
                        let known = stable.iter().map(|(c, _)| c.pose);
                        self.joint.known.extend(known);
                        let mut out = self
                            .joint
                            .solve(robot, solvers, lengths_m, load, &q, &hv, settings, &mut it);
                        self.joint.known.clear();
                        if self.joint.joined {
                            iterations += it;
                            rests = true;
                            break;
                        }
                        let mut cables = out
                            .as_ref()
                            .map(|_| self.joint.cables(solvers, lengths_m, it));
                        // Elastic cables, where that fails or ends unstable: the weightless
                        // springs' equilibrium first (the straight pose of stretched lengths can be
                        // centimetres off), then the catenaries from there. Only as the second
                        // try: where the stretch is small, the springs (slack at the sagging
                        // lengths) cost more steps than they save.
                        let settled = out.as_ref().is_some_and(|c| c.stable());
                        if let (Some(springs), false) = (&self.springs, settled) {
                            let light = self
                                .joint
                                .solve(robot, springs, lengths_m, load, &q, &hv, settings, &mut it);
                            if let Some(c) = light {
                                let (q, hv) = (c.pose.to_array(), c.forces);
                                let retry = self.joint.solve(
                                    robot, solvers, lengths_m, load, &q, &hv, settings, &mut it,
                                );
                                if retry.is_some() {
                                    cables = Some(self.joint.cables(solvers, lengths_m, it));
                                    out = retry;
                                }
                            }
                        }
                        iterations += it;
                        let (Some(c), Some(cables)) = (out, cables) else {
                            continue;
                        };
                        if !c.stable() {
                            if tipping.is_none() {
                                tipping = Some((c.pose.to_array(), c.unstable_direction));
                            }
                            unstable.get_or_insert((c, cables));
                            continue;
                        }
                        rests = true;
                        let spawn = guess.is_none() && heavy_or_tilted(robot, &c.pose, &cables);
                        let cap = first_starts + MAX_SPAWNED;
                        let (lengths, rest) = (lengths_m, (c, cables));
                        self.keep_rest(
                            robot,
                            lengths,
                            load,
                            &mut stable,
                            &mut starts,
                            cap,
                            rest,
                            spawn,
                        );
                        break;
                    }
                    if rests {
                        continue;
                    }
                    // Newton ended at an unstable equilibrium from this start, or found none (a
                    // start far from every equilibrium): where the platform comes to rest from
                    // there — off an unstable equilibrium the energy falls both ways, and both
                    // are followed. (Lengths with two stable rest poses can leave a start
                    // between them.)
                    let (from, dir) = tipping.unwrap_or((start.to_array(), None));
                    if guess.is_none() && k < first_starts {
                        if let Ok(p) = Pose::from_slice(&from) {
                            push_tilts(&mut starts, &p);
                        }
                    }
                    let tol = rest_tolerance(robot, &start, load);
                    let signs: &[f64] = if dir.is_some() { &[1.0, -1.0] } else { &[1.0] };
                    for &sign in signs {
                        let dir = dir.map(|d| d.map(|x| sign * x));
                        let rest = self.rest_from(
                            robot,
                            lengths_m,
                            load,
                            &from,
                            dir,
                            tol,
                            settings,
                            &mut iterations,
                        );
                        if let Some(c) = rest {
                            let spawn = guess.is_none() && heavy_or_tilted(robot, &c.0.pose, &c.1);
                            let cap = first_starts + MAX_SPAWNED;
                            self.keep_rest(
                                robot,
                                lengths_m,
                                load,
                                &mut stable,
                                &mut starts,
                                cap,
                                c,
                                spawn,
                            );
                        }
                    }
                }
                // Heavily sagging cables (no rest pose found, or one whose cables sag heavily):
                // also where the equilibrium at each first start ends when the lengths move to
                // the commanded ones (`continuation.rs`), once.
                let sagging = stable.is_empty()
                    || (stable.iter())
                        .any(|(_, cables)| sag_ratio(robot, cables) > MIRROR_SAG_RATIO);
                // Still no rest pose (after the continuation): the starts from the level rest
                // position on springs (`lowest.rs`), once.
                if stable.is_empty() && continued && !lowered && guess.is_none() {
                    lowered = true;
                    let lows = self.lowest_starts(
                        robot,
                        lengths_m,
                        load,
                        &straight,
                        settings,
                        &mut iterations,
                    );
                    if !lows.is_empty() {
                        starts.extend(lows);
                        continue;
                    }
                }
                if continued || guess.is_some() || !sagging {
                    break;
                }
                continued = true;
                let mut rests = Vec::new();
                for start in &starts[..first_starts] {
                    let rest =
                        self.continued(robot, lengths_m, load, start, settings, &mut iterations);
                    rests.extend(rest);
                }
                // Nothing found at all: the continuation from points nearer the workspace.
                if stable.is_empty() && rests.is_empty() {
                    let firsts = &starts[..first_starts];
                    let rest = self.continued_inward(
                        robot,
                        lengths_m,
                        load,
                        firsts,
                        settings,
                        &mut iterations,
                    );
                    rests.extend(rest);
                }
                // (Every rest pose the continuation finds spawns starts: it runs only for
                // heavily sagging cables.)
                let cap = first_starts + MAX_SPAWNED;
                for c in rests {
                    self.keep_rest(
                        robot,
                        lengths_m,
                        load,
                        &mut stable,
                        &mut starts,
                        cap,
                        c,
                        true,
                    );
                }
            }
            // Of three or more rest poses, those whose cables stay within the robot's tension
            // bounds (the wrench-feasible workspace the lengths were commanded in) first.
            if stable.len() > 2 {
                stable.sort_by_key(|(_, cables)| !within_bounds(robot, cables));
            }
            let alternatives: Vec<Pose> = stable.iter().skip(1).map(|(c, _)| c.pose).collect();
            let pick = match (stable.len(), unstable) {
                (0, Some(u)) => Some((u, FkStatus::Unstable)),
                (0, None) => None,
                (1, _) => {
                    let c = stable.swap_remove(0);
                    let status = if c.0.uncertainty_m > settings.indeterminate_m {
                        FkStatus::Singular
                    } else {
                        FkStatus::Converged
                    };
                    Some((c, status))
                }
                _ => Some((stable.swap_remove(0), FkStatus::Ambiguous)),
            };
            if let Some(((c, cables), status)) = pick {
                if status == FkStatus::Converged {
                    let forces = cables.iter().map(|c| (c.h_n, c.v_n));
                    self.history.record(lengths_m, c.pose.to_array(), forces);
                }
                let ambiguous = status == FkStatus::Ambiguous;
                return Ok(SagFkSolution {
                    pose: c.pose,
                    status,
                    residual: c.residual_n,
                    iterations,
                    cables,
                    alternatives: if ambiguous { alternatives } else { Vec::new() },
                });
            }
        }
        let out = if robot.has_pulleys() {
            self.over_pulleys(robot, lengths_m, load, guess, &straight, &roots, settings)
        } else if model == CableModel::Elastic && guess.is_none() {
            self.elastic_search(robot, lengths_m, load, &straight, &roots, settings)
        } else {
            eliminated(
                robot,
                &self.solvers,
                lengths_m,
                load,
                guess,
                &straight,
                settings,
            )
        };
        if out.status == FkStatus::Converged && out.cables.iter().all(|c| c.status.is_converged()) {
            let forces = out.cables.iter().map(|c| (c.h_n, c.v_n));
            self.history.record(lengths_m, out.pose.to_array(), forces);
        }
        Ok(SagFkSolution {
            iterations: out.iterations + iterations,
            ..out
        })
    }

    /// Keeps the rest pose `rest` in `stable` unless it is one already there; a new one with
    /// `spawn` adds its tilts and softest-direction pushes ([`push_tilts`],
    /// [`SagFkSolver::push_soft`]) to `starts` while they are fewer than `cap`.
    #[allow(clippy::too_many_arguments)]
    fn keep_rest(
        &self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        stable: &mut Vec<(joint::Converged, Vec<CableSolution>)>,
        starts: &mut Vec<Pose>,
        cap: usize,
        rest: (joint::Converged, Vec<CableSolution>),
        spawn: bool,
    ) {
        let pose = rest.0.pose;
        if !stable.iter().all(|(f, _)| pose_gap(&f.pose, &pose) > 1e-6) {
            return;
        }
        if spawn && starts.len() < cap {
            push_tilts(starts, &pose);
            self.push_soft(robot, lengths_m, load, starts, &pose);
        }
        stable.push(rest);
    }

    /// Appends the starts `p` pushed along its softest direction, both ways
    /// ([`SOFT_PUSHES`]): heavily sagging cables can leave two rest poses a few centimetres
    /// apart, with a shallow barrier between.
    fn push_soft(
        &self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        starts: &mut Vec<Pose>,
        p: &Pose,
    ) {
        let q = p.to_array();
        let solvers = &self.solvers;
        let Some(v) = descent::softest_direction(robot, solvers, lengths_m, load, &q) else {
            return;
        };
        for push in SOFT_PUSHES {
            let to: [f64; 6] = std::array::from_fn(|k| q[k] + push * v[k]);
            if let Ok(pushed) = Pose::from_slice(&to) {
                push_start(starts, pushed);
            }
        }
    }

    /// Where the platform comes to rest from `from` (first along `direction`, off an unstable
    /// equilibrium): the energy descent, then the joint Newton to polish it. `None` if either
    /// fails or the rest pose is not stable.
    #[allow(clippy::too_many_arguments)]
    fn rest_from(
        &mut self,
        robot: &Robot,
        lengths_m: &[f64],
        load: &Load,
        from: &[f64; 6],
        direction: Option<[f64; 6]>,
        tolerance_n: f64,
        settings: &SagFkSettings,
        iterations: &mut usize,
    ) -> Option<(joint::Converged, Vec<CableSolution>)> {
        let solvers = &self.solvers;
        let (q, hv) = descent::descend(
            robot,
            solvers,
            lengths_m,
            load,
            from,
            direction,
            tolerance_n,
            settings,
            iterations,
        )?;
        let mut it = 0;
        let out = self
            .joint
            .solve(robot, solvers, lengths_m, load, &q, &hv, settings, &mut it);
        *iterations += it;
        let c = out.filter(|c| c.stable())?;
        let cables = self.joint.cables(solvers, lengths_m, it);
        Some((c, cables))
    }

    /// The joint Newton's converged solution, kept as the next warm start.
    fn converged(
        &mut self,
        c: joint::Converged,
        lengths: &[f64],
        it: usize,
        settings: &SagFkSettings,
    ) -> SagFkSolution {
        let cables = self.joint.cables(&self.solvers, lengths, it);
        let forces = cables.iter().map(|c| (c.h_n, c.v_n));
        self.history.record(lengths, c.pose.to_array(), forces);
        let status = if c.uncertainty_m > settings.indeterminate_m {
            FkStatus::Singular
        } else {
            FkStatus::Converged
        };
        SagFkSolution {
            pose: c.pose,
            status,
            residual: c.residual_n,
            iterations: c.iterations,
            cables,
            alternatives: Vec::new(),
        }
    }

    /// Whether some cable pulls against gravity at the pose of `self.ik` (its anchor above
    /// its platform point); `None` for a gravity that is not finite.
    fn pulls_up(&self, robot: &Robot) -> Option<bool> {
        let up = CablePlane::up(robot.gravity_m_s2())?;
        let points = &self.ik.platform_point_m;
        Some((robot.cables().iter().zip(points)).any(|(c, p)| (c.anchor_m - p).dot(&up) > 0.0))
    }

    /// The tension distribution of `self.wrench` on the straight structure matrix of
    /// `self.ik` within `lo ..= hi`, cold, into `self.solution`: whether it is feasible.
    fn straight_tensions(&mut self, lo: &[f64], hi: &[f64]) -> bool {
        let problem = TensionProblem {
            structure: &self.ik.structure,
            wrench: &self.wrench,
            tension_min_n: lo,
            tension_max_n: hi,
        };
        self.tension.reset_warm_start();
        self.tension.solve(&problem, &mut self.solution);
        self.solution.status == crate::tension::TensionStatus::Feasible
    }

    /// Cable forces to start Newton from at the pose of `self.ik` (computed by the caller):
    /// the load's tension distribution on the straight structure matrix (qpa, as low as
    /// possible above a floor of a tenth of the load per cable — `stiff`: the whole load per
    /// cable —, within the robot's bounds if it can be), each cable's physical guess at its
    /// tension, and whether straight cables could hold the load there at all (pulling,
    /// whatever the bounds). `None` if a cable has no plane there.
    fn start_forces(
        &mut self,
        robot: &Robot,
        load: &Load,
        stiff: bool,
    ) -> Option<(Vec<(f64, f64)>, bool)> {
        let m = robot.cable_count();
        let w6 = external_wrench(robot, &self.ik.rotation, load);
        reduce_wrench(robot, &w6, &mut self.wrench);
        let floor = if stiff { 1.0 } else { 0.1 } * w6.norm() / m as f64;
        let (tmin, tmax) = (robot.tension_min_n(), robot.tension_max_n());
        let lo: Vec<f64> = tmin
            .iter()
            .zip(&tmax)
            .map(|(l, h)| l.max(floor).min(*h))
            .collect();
        let feasible = self.straight_tensions(&lo, &tmax);
        // (Overwrites the solution, which is read below only where it was feasible.)
        let holds = feasible || self.straight_tensions(&vec![0.0; m], &vec![MAX_TENSION_N; m]);
        let up = CablePlane::up(robot.gravity_m_s2())?;
        let mut out = Vec::with_capacity(m);
        for (i, c) in robot.cables().iter().enumerate() {
            let plane = CablePlane::with_up(&c.anchor_m, &self.ik.platform_point_m[i], &up)?;
            let tau = if feasible {
                self.solution.tensions_n[i].max(floor.max(1e-9))
            } else {
                lo[i].max(floor.max(1e-9))
            };
            let st = self.solvers[i].cold_start_state(plane.x_m, plane.z_m, tau);
            out.push((st.h_n, st.v_n));
        }
        Some((out, holds))
    }

    /// Straight cables: the geometric solution; of two poses that fit, the one whose load
    /// the cables can hold (qpa on the straight structure matrix).
    fn straight(&mut self, robot: &Robot, load: &Load, fk: FkSolution) -> SagFkSolution {
        let mut pose = fk.pose;
        let mut status = fk.status;
        if let (FkStatus::Ambiguous, Some(other)) = (fk.status, fk.alternative) {
            let holds = |s: &mut SagFkSolver, p: &Pose| -> bool {
                if s.ik.compute(robot, p).is_err() {
                    return false;
                }
                let w6 = external_wrench(robot, &s.ik.rotation, load);
                reduce_wrench(robot, &w6, &mut s.wrench);
                s.straight_tensions(&robot.tension_min_n(), &robot.tension_max_n())
            };
            match (holds(self, &fk.pose), holds(self, &other)) {
                (true, false) => status = FkStatus::Converged,
                (false, true) => (pose, status) = (other, FkStatus::Converged),
                _ => {}
            }
        }
        SagFkSolution {
            pose,
            status,
            residual: fk.residual_m,
            iterations: fk.iterations,
            cables: Vec::new(),
            alternatives: (fk.alternative.into_iter())
                .filter(|_| status == FkStatus::Ambiguous)
                .collect(),
        }
    }
}

/// The eliminating method (the type docs of [`SagFkSolver`]) from the straight solution
/// `straight` (or the guess).
fn eliminated(
    robot: &Robot,
    solvers: &[CableSolver],
    lengths_m: &[f64],
    load: &Load,
    guess: Option<&Pose>,
    straight: &FkSolution,
    settings: &SagFkSettings,
) -> SagFkSolution {
    let mut ev = Evaluator::new(robot, load, lengths_m, solvers);
    // Start: the given pose, else the straight-cable pose of the lengths. A heavy cable spans
    // less than its length, so when some cable cannot reach at the start (an inextensible
    // cable exactly as long as its chord is taut), retry from the straight pose of slightly
    // shorter lengths.
    // A guess where some cable cannot reach starts from the straight pose instead.
    let mut start = guess.copied().unwrap_or(straight.pose);
    let mut first = ev.eval(&start.to_array());
    if !first && guess.is_some() {
        start = straight.pose;
        first = ev.eval(&start.to_array());
    }
    let mut shrink = 1e-4;
    while !first && shrink < 0.2 {
        let shorter: Vec<f64> = lengths_m.iter().map(|l| l * (1.0 - shrink)).collect();
        if let Ok(s) = forward_kinematics(
            robot,
            &shorter,
            Some(&straight.pose),
            &FkSettings::default(),
        ) {
            start = s.pose;
            first = ev.eval(&start.to_array());
        }
        shrink *= 4.0;
    }
    if !first {
        return failed(start, robot);
    }
    eliminated_newton(&mut ev, start, settings)
}

/// The eliminating method from `start` alone: a failure where some cable has no solution
/// there (no retry from another pose).
fn eliminated_at(
    robot: &Robot,
    solvers: &[CableSolver],
    lengths_m: &[f64],
    load: &Load,
    start: &Pose,
    settings: &SagFkSettings,
) -> SagFkSolution {
    let mut ev = Evaluator::new(robot, load, lengths_m, solvers);
    if !ev.eval(&start.to_array()) {
        return failed(*start, robot);
    }
    eliminated_newton(&mut ev, *start, settings)
}

/// The eliminating method's damped Newton from `start`, where `ev` has just been evaluated.
fn eliminated_newton(ev: &mut Evaluator, start: Pose, settings: &SagFkSettings) -> SagFkSolution {
    let (robot, load) = (ev.robot, ev.load);
    let rows = robot.motion().rows();
    // The accepted state; the evaluator's buffers hold the trials.
    let mut r = ev.residual.clone();
    let mut cables = ev.cables.clone();
    let mut pulleys = ev.pulleys.clone();
    let w_scale = external_wrench(robot, &start.rotation(), load)
        .norm()
        .max(1.0);
    let tol = settings.relative_tolerance * w_scale;
    let mut q = start.to_array();
    let mut status = FkStatus::MaxIterations;
    let mut iterations = 0;
    while iterations < settings.max_iterations {
        if r.norm() <= tol {
            status = FkStatus::Converged;
            break;
        }
        iterations += 1;
        ev.warm.clear();
        (ev.warm).extend(
            cables
                .iter()
                .map(|c| c.status.is_converged().then(|| c.state())),
        );
        ev.pulley_warm.clone_from(&pulleys);
        let jac =
            analytic_jacobian(ev, &q, rows, &cables, &pulleys).or_else(|| jacobian(ev, &q, rows));
        let Some(jac) = jac else {
            status = FkStatus::Singular;
            break;
        };
        let Some(mut step) = jac.lu().solve(&(-&r)) else {
            status = FkStatus::Singular;
            break;
        };
        let big = step.amax();
        if big <= settings.step_tolerance && r.norm() <= 1e-6 * w_scale {
            // The pose no longer moves: the residual is at the round-off floor of the
            // per-cable solves (a taut inextensible cable turns 1e-14 m into 1e-8 N).
            status = FkStatus::Converged;
            break;
        }
        if big > settings.max_step {
            step *= settings.max_step / big;
        }
        let mut accepted = false;
        let mut alpha = 1.0;
        for _ in 0..40 {
            let mut trial = q;
            for (c, &k) in rows.iter().enumerate() {
                trial[k] += alpha * step[c];
            }
            if ev.eval(&trial) && ev.residual.norm() < r.norm() {
                q = trial;
                std::mem::swap(&mut r, &mut ev.residual);
                std::mem::swap(&mut cables, &mut ev.cables);
                pulleys.clone_from(&ev.pulleys);
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if !accepted {
            // No decrease along the Newton direction: at round-off level or a singular pose.
            status = if r.norm() <= 1e-6 * w_scale && big <= 1e3 * settings.step_tolerance {
                FkStatus::Converged
            } else {
                FkStatus::Singular
            };
            break;
        }
    }
    SagFkSolution {
        pose: Pose::from_slice(&q).unwrap_or(start),
        status,
        residual: r.norm(),
        iterations,
        cables,
        alternatives: Vec::new(),
    }
}

/// Whether every cable's tension stays within the robot's bounds (to 1e-6 relative): a rest
/// pose in the wrench-feasible workspace the lengths were commanded in.
fn within_bounds(robot: &Robot, cables: &[CableSolution]) -> bool {
    let (tmin, tmax) = (robot.tension_min_n(), robot.tension_max_n());
    (cables.iter().enumerate()).all(|(i, c)| {
        c.tension_n >= tmin[i] * (1.0 - 1e-6)
            && c.tension_n.max(c.tension_anchor_n) <= tmax[i] * (1.0 + 1e-6)
    })
}

/// The true unstrained lengths of the winch commands `lengths_m` (each plus its cable's
/// `length_offset_m`); `None` where they are the commands (no offsets) or the count is not
/// the robot's (the solve reports that).
fn with_offsets(robot: &Robot, lengths_m: &[f64]) -> Option<Vec<f64>> {
    let offset = robot.cables().iter().any(|c| c.length_offset_m != 0.0);
    (offset && lengths_m.len() == robot.cable_count()).then(|| {
        (lengths_m.iter().zip(robot.cables()))
            .map(|(l, c)| l + c.length_offset_m)
            .collect()
    })
}

/// A search's answer from the distinct stable rest poses it found, in order: the first, and
/// [`FkStatus::Ambiguous`] with the others as the alternatives where there are two or more;
/// with none, its first miss (an unconverged or unstable outcome), else a failure at the
/// straight pose. `iterations` are the search's.
fn from_rests(
    mut rests: Vec<SagFkSolution>,
    first_miss: Option<SagFkSolution>,
    straight: &FkSolution,
    robot: &Robot,
    iterations: usize,
) -> SagFkSolution {
    let alternatives: Vec<Pose> = rests.iter().skip(1).map(|r| r.pose).collect();
    let mut out = match rests.len() {
        0 => first_miss.unwrap_or_else(|| failed(straight.pose, robot)),
        _ => rests.swap_remove(0),
    };
    if !alternatives.is_empty() {
        out.status = FkStatus::Ambiguous;
        out.alternatives = alternatives;
    }
    out.iterations = iterations;
    out
}

fn failed(start: Pose, robot: &Robot) -> SagFkSolution {
    SagFkSolution {
        pose: start,
        status: FkStatus::Singular,
        residual: f64::NAN,
        iterations: 0,
        cables: Vec::with_capacity(robot.cable_count()),
        alternatives: Vec::new(),
    }
}

/// Analytic Jacobian `∂R/∂q` (n × n) from the cables' sensitivities at the current pose
/// ([`super::equilibrium`], angle increments along the columns of `E(α)`); `None` when some
/// cable has none (a vertical or singular cable), and the caller falls back to central
/// differences.
fn analytic_jacobian(
    ev: &Evaluator,
    q: &[f64; 6],
    rows: &[usize],
    cables: &[CableSolution],
    pulleys: &[Option<PulleySolution>],
) -> Option<DMatrix<f64>> {
    let robot = ev.robot;
    let pose = Pose::from_slice(q).ok()?;
    let rot = pose.rotation();
    // ∂R/∂α_k = [e_k]× R with e_k the columns of E(α) (ω = E α̇).
    let e = euler_rate_matrix(&pose.angles_rad);
    let mut full =
        WrenchJacobian::new([e.column(0).into(), e.column(1).into(), e.column(2).into()]);
    for (i, c) in robot.cables().iter().enumerate() {
        let sol = cables.get(i)?;
        let rb = rot * c.attachment_m;
        let pull = match (&c.pulley, pulleys.get(i).copied().flatten()) {
            (Some(_), Some(ps)) => {
                let up = CablePlane::up(robot.gravity_m_s2())?;
                let cable = PulleyCable::of(c, &ev.solvers[i], up)?;
                CablePull::over_pulley(&cable, &(pose.position_m + rb), &ps)?
            }
            (Some(_), None) => return None,
            _ => {
                let plane =
                    CablePlane::new(&c.anchor_m, &(pose.position_m + rb), robot.gravity_m_s2())?;
                if sol.status.is_converged() && plane.x_m <= 1e-9 * plane.chord_m() {
                    return None;
                }
                CablePull::new(&plane, &ev.solvers[i], sol)?
            }
        };
        full.add_cable(&rb, &pull);
    }
    // The platform weight's moment (R c) × m g turns with the platform.
    full.add_weight(robot, &rot);
    let n = rows.len();
    let jac = DMatrix::from_fn(n, n, |a, b| full.matrix[(rows[a], rows[b])]);
    jac.iter().all(|x| x.is_finite()).then_some(jac)
}

/// Central-difference Jacobian `∂R/∂q` (n × n).
fn jacobian(ev: &mut Evaluator, q: &[f64; 6], rows: &[usize]) -> Option<DMatrix<f64>> {
    let n = rows.len();
    let mut jac = DMatrix::zeros(n, n);
    for (c, &k) in rows.iter().enumerate() {
        let h = 1e-6;
        let mut qp = *q;
        let mut qm = *q;
        qp[k] += h;
        qm[k] -= h;
        if !ev.eval(&qp) {
            return None;
        }
        jac.set_column(c, &ev.residual);
        if !ev.eval(&qm) {
            return None;
        }
        for (a, rm) in ev.residual.iter().enumerate() {
            jac[(a, c)] = (jac[(a, c)] - rm) / (2.0 * h);
        }
    }
    Some(jac)
}
