//! Descent to a stable equilibrium of the sagging forward problem: where Newton (which
//! finds any equilibrium) ends at an unstable one — the lengths of a robot whose cables are
//! nearly slack can have several — or does not converge.
//!
//! The platform's potential energy `V(q)` decreases along the generalised force
//! `Q = −∇V = [F ; Eᵀ M]` (the wrench on the platform, its moment taken along each angle's
//! axis, the columns `e_k` of `E(α)`), with each cable solved for its fixed `L0` at every
//! trial pose ([`crate::cable::CableSolver::solve_length`]; a cable over a guide pulley,
//! SPEC §7.3, by [`crate::cable::pulley::solve_length`], its stiffness with the swivel and the
//! wrap moving, [`crate::cable::pulley::sensitivity`]). A step is Newton's on `Q = 0`
//! with the stiffness `K = −∂Q/∂q` made positive definite (its eigenvalues replaced by their
//! absolute values, floored at `1e-8` of the largest): `δq = K₊⁻¹ Q`, a descent direction for
//! `V`. A step is accepted when the energy falls, `ΔV ≈ −½ (Q₀ + Q₁)·δq < 0` (trapezoidal
//! rule on the work of `Q`: no energy function needed). From an unstable equilibrium
//! (`Q = 0`) the first step goes along the most negative stiffness direction, which lowers
//! the energy either way. It stops at `‖Q‖` below the tolerance with `K` positive definite.

use nalgebra::{DMatrix, DVector, Vector3};

use super::super::equilibrium::CablePull;
use super::SagFkSettings;
use crate::cable::pulley::{self, PulleyCable, PulleySolution};
use crate::cable::{CablePlane, CableSolver, CableState, CableStatus};
use crate::kinematics::euler_rate_matrix;
use crate::statics::{external_wrench, Load};
use crate::{Pose, Robot};

/// The state at one pose: generalised force and stiffness (pattern coordinates) and the
/// cables' forces.
struct State {
    force: DVector<f64>,
    stiffness: DMatrix<f64>,
    hv: Vec<(f64, f64)>,
}

struct Evaluator<'a> {
    robot: &'a Robot,
    solvers: &'a [CableSolver],
    lengths: &'a [f64],
    load: &'a Load,
    warm: Vec<Option<CableState>>,
    /// Cables over guide pulleys: the last converged solution (warm starts).
    pulley_warm: Vec<Option<PulleySolution>>,
}

impl<'a> Evaluator<'a> {
    /// An evaluator of the cables of unstrained `lengths` under `load`, with no warm starts.
    fn new(
        robot: &'a Robot,
        solvers: &'a [CableSolver],
        lengths: &'a [f64],
        load: &'a Load,
    ) -> Self {
        Evaluator {
            robot,
            solvers,
            lengths,
            load,
            warm: vec![None; robot.cable_count()],
            pulley_warm: vec![None; robot.cable_count()],
        }
    }

    fn state(&mut self, q: &[f64; 6]) -> Option<State> {
        let robot = self.robot;
        let pose = Pose::from_slice(q).ok()?;
        let rot = pose.rotation();
        let up = CablePlane::up(robot.gravity_m_s2())?;
        let e = euler_rate_matrix(&pose.angles_rad);
        let axes: [Vector3<f64>; 3] = [e.column(0).into(), e.column(1).into(), e.column(2).into()];
        let mut w = external_wrench(robot, &rot, self.load);
        let mut jac = nalgebra::Matrix6::<f64>::zeros();
        let mut hv = Vec::with_capacity(self.lengths.len());
        for (i, c) in robot.cables().iter().enumerate() {
            let rb = rot * c.attachment_m;
            let point = pose.position_m + rb;
            let l0 = self.lengths[i];
            let (f, k) = if let Some(cable) = PulleyCable::of(c, &self.solvers[i], up) {
                // Over a guide pulley: the whole length from the entry point, the free span's
                // pull and its stiffness with the swivel and the wrap moving.
                let sol = pulley::solve_length(&cable, &point, l0, self.pulley_warm[i].as_ref());
                let pull = CablePull::over_pulley(&cable, &point, &sol)?;
                self.pulley_warm[i] = sol.status.is_converged().then_some(sol);
                hv.push((sol.span.h_n, sol.span.v_n));
                (pull.force_n, pull.d_force_d_point)
            } else {
                let plane = CablePlane::with_up(&c.anchor_m, &point, &up)?;
                let (x, z) = (plane.x_m, plane.z_m);
                let sol = match &self.warm[i] {
                    Some(s) => self.solvers[i].solve_length_warm(x, z, l0, s),
                    None => self.solvers[i].solve_length(x, z, l0),
                };
                let fk = match sol.status {
                    CableStatus::Converged => {
                        let sens = self.solvers[i].sensitivity(&sol)?;
                        let (k, _) = plane.force_jacobian(sol.h_n, &sens);
                        (plane.force_on_platform(sol.h_n, sol.v_n), k)
                    }
                    CableStatus::Slack => (Vector3::zeros(), nalgebra::Matrix3::zeros()),
                    _ => return None,
                };
                self.warm[i] = sol.status.is_converged().then(|| sol.state());
                hv.push((sol.h_n, sol.v_n));
                fk
            };
            let m = rb.cross(&f);
            for a in 0..3 {
                w[a] += f[a];
                w[a + 3] += m[a];
            }
            let kr = rb.cross_matrix() * k;
            for a in 0..3 {
                for b in 0..3 {
                    jac[(a, b)] += k[(a, b)];
                    jac[(a + 3, b)] += kr[(a, b)];
                }
            }
            for (j, ej) in axes.iter().enumerate() {
                let dp = ej.cross(&rb);
                let df = k * dp;
                let dm = dp.cross(&f) + rb.cross(&df);
                for a in 0..3 {
                    jac[(a, 3 + j)] += df[a];
                    jac[(a + 3, 3 + j)] += dm[a];
                }
            }
        }
        let fg = robot.platform().mass_kg * robot.gravity_m_s2();
        let rc = rot * robot.platform().com_m;
        for (j, ej) in axes.iter().enumerate() {
            let dm = ej.cross(&rc).cross(&fg);
            for a in 0..3 {
                jac[(a + 3, 3 + j)] += dm[a];
            }
        }
        let rows = robot.motion().rows();
        let n = rows.len();
        // Q_k = F_k (positions), e_kᵀ M (angles); K = −∂Q/∂q (the ∂e_k/∂q · M terms vanish
        // at an equilibrium and are left out).
        let along = |row: usize, col: Option<usize>| -> f64 {
            let pick = |r: usize| match col {
                Some(c) => jac[(r, c)],
                None => w[r],
            };
            if row < 3 {
                pick(row)
            } else {
                (0..3).map(|j| e[(j, row - 3)] * pick(3 + j)).sum()
            }
        };
        let force = DVector::from_fn(n, |a, _| along(rows[a], None));
        let stiffness = DMatrix::from_fn(n, n, |a, b| -along(rows[a], Some(rows[b])));
        let finite = force.iter().chain(stiffness.iter()).all(|x| x.is_finite());
        finite.then_some(State {
            force,
            stiffness,
            hv,
        })
    }
}

/// A rest pose and its cables' `(H, V)`.
type RestPose = ([f64; 6], Vec<(f64, f64)>);

/// The descent from `start` (an unstable equilibrium, first along its most negative
/// stiffness direction `direction`, in that sense; or any pose): a stable equilibrium's pose (to a force residual
/// of `tolerance_n`) and its cables' forces, or `None`.
#[allow(clippy::too_many_arguments)]
pub(super) fn descend(
    robot: &Robot,
    solvers: &[CableSolver],
    lengths: &[f64],
    load: &Load,
    start: &[f64; 6],
    direction: Option<[f64; 6]>,
    tolerance_n: f64,
    settings: &SagFkSettings,
    iterations: &mut usize,
) -> Option<RestPose> {
    let rows = robot.motion().rows();
    let mut ev = Evaluator::new(robot, solvers, lengths, load);
    let work = |s0: &State, s1: &State, dq: &[f64]| -> f64 {
        // ΔV ≈ −½ (Q₀ + Q₁)·δq
        -0.5 * (0..dq.len())
            .map(|a| (s0.force[a] + s1.force[a]) * dq[a])
            .sum::<f64>()
    };
    let advance = |q: &[f64; 6], dq: &[f64], alpha: f64| -> [f64; 6] {
        let mut out = *q;
        for (c, &k) in rows.iter().enumerate() {
            out[k] += alpha * dq[c];
        }
        out
    };
    let mut q = *start;
    let mut cur = ev.state(&q)?;
    if let Some(d) = direction {
        let dq: Vec<f64> = rows.iter().map(|&k| d[k]).collect();
        let mut moved = false;
        for size in [1e-3, 1e-2, 1e-1] {
            let trial = advance(&q, &dq, size);
            if let Some(next) = ev.state(&trial) {
                let step: Vec<f64> = dq.iter().map(|x| size * x).collect();
                if work(&cur, &next, &step) < 0.0 {
                    (q, cur) = (trial, next);
                    moved = true;
                    break;
                }
            }
        }
        if !moved {
            return None;
        }
    }
    let start_it = *iterations;
    loop {
        let sym = (&cur.stiffness + cur.stiffness.transpose()) * 0.5;
        let eig = sym.symmetric_eigen();
        let top = eig.eigenvalues.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let positive = eig.eigenvalues.iter().all(|v| *v > 1e-9 * top);
        if cur.force.norm() <= tolerance_n && positive {
            return Some((q, cur.hv));
        }
        if *iterations - start_it >= settings.max_iterations || top == 0.0 {
            return None;
        }
        *iterations += 1;
        let mut dq = DVector::zeros(rows.len());
        for (k, lam) in eig.eigenvalues.iter().enumerate() {
            let v = eig.eigenvectors.column(k);
            dq += v * (v.dot(&cur.force) / lam.abs().max(1e-8 * top));
        }
        let big = dq.amax();
        if big > settings.max_step {
            dq *= settings.max_step / big;
        }
        let mut alpha = 1.0;
        let mut accepted = false;
        for _ in 0..20 {
            let trial = advance(&q, dq.as_slice(), alpha);
            if let Some(next) = ev.state(&trial) {
                let step: Vec<f64> = dq.iter().map(|x| alpha * x).collect();
                if work(&cur, &next, &step) < 0.0 || next.force.norm() < cur.force.norm() {
                    (q, cur) = (trial, next);
                    accepted = true;
                    break;
                }
            }
            alpha *= 0.5;
        }
        if !accepted {
            return None;
        }
    }
}

/// Whether `pose` is a stable rest pose of the platform with cables of unstrained lengths
/// `lengths_m` (`model`) under `load`: its stiffness in the generalised coordinates
/// (module docs) is positive definite. Meaningful at an equilibrium (e.g. the pose the
/// coupled sag IK computed the lengths for); `None` if a cable has no solution there.
pub fn is_stable_equilibrium(
    robot: &Robot,
    model: crate::cable::CableModel,
    lengths_m: &[f64],
    load: &Load,
    pose: &Pose,
) -> Option<bool> {
    let solvers = crate::cable::cable_solvers(robot, model);
    let mut ev = Evaluator::new(robot, &solvers, lengths_m, load);
    let state = ev.state(&pose.to_array())?;
    let sym = (&state.stiffness + state.stiffness.transpose()) * 0.5;
    let eig = sym.symmetric_eigenvalues();
    let top = eig.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    Some(eig.iter().all(|v| *v > -1e-9 * top))
}

/// The smallest eigenvalue of the stiffness' symmetric part at `q` (module docs), its pose
/// direction (all six components, largest entry 1) and the largest eigenvalue magnitude;
/// `None` if a cable has no solution there.
fn softest_mode(
    robot: &Robot,
    solvers: &[CableSolver],
    lengths: &[f64],
    load: &Load,
    q: &[f64; 6],
) -> Option<([f64; 6], f64, f64)> {
    let mut ev = Evaluator::new(robot, solvers, lengths, load);
    let state = ev.state(q)?;
    let sym = (&state.stiffness + state.stiffness.transpose()) * 0.5;
    let eig = sym.symmetric_eigen();
    let top = eig.eigenvalues.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let (soft, value) =
        (eig.eigenvalues.iter().enumerate()).fold((0, f64::INFINITY), |a, (i, v)| {
            if *v < a.1 {
                (i, *v)
            } else {
                a
            }
        });
    let v = eig.eigenvectors.column(soft);
    let big = v.amax().max(1e-300);
    let mut out = [0.0; 6];
    for (c, &k) in robot.motion().rows().iter().enumerate() {
        out[k] = v[c] / big;
    }
    Some((out, value, top))
}

/// Whether `pose` is a stable rest pose (as [`is_stable_equilibrium`], with the caller's
/// solvers): `None` if it is, `Some(d)` with `d` the pose direction (all six components,
/// largest entry 1) of its most negative stiffness if not — where the descent starts off
/// it —; with the smallest eigenvalue of the stiffness' symmetric part. `None` if a cable
/// has no solution there.
pub(super) fn instability(
    robot: &Robot,
    solvers: &[CableSolver],
    lengths_m: &[f64],
    load: &Load,
    pose: &Pose,
) -> Option<(Option<[f64; 6]>, f64)> {
    let (dir, value, top) = softest_mode(robot, solvers, lengths_m, load, &pose.to_array())?;
    Some(((value <= -1e-9 * top).then_some(dir), value))
}

/// The pose direction (full six components, largest entry 1) of the smallest stiffness at
/// `q` (module docs): where a platform on heavily sagging cables can swing furthest, and
/// where another rest pose of the same lengths lies if one is near. `None` if a cable has no
/// solution there.
pub(super) fn softest_direction(
    robot: &Robot,
    solvers: &[CableSolver],
    lengths: &[f64],
    load: &Load,
    q: &[f64; 6],
) -> Option<[f64; 6]> {
    softest_mode(robot, solvers, lengths, load, q).map(|(d, _, _)| d)
}

/// Each cable's `(H, V)` for its unstrained length at the pose `q` (its given-length solve);
/// `None` if a cable has no solution there.
pub(super) fn length_forces(
    robot: &Robot,
    solvers: &[CableSolver],
    lengths: &[f64],
    load: &Load,
    q: &[f64; 6],
) -> Option<Vec<(f64, f64)>> {
    let mut ev = Evaluator::new(robot, solvers, lengths, load);
    ev.state(q).map(|s| s.hv)
}
