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

use std::ops::AddAssign;

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector3, Vector6};

use crate::cable::cable_solvers;
use crate::cable::{CableModel, CablePlane, CableSolution, CableSolver, CableState, CableStatus};
use crate::kinematics::euler_rate_matrix;
use crate::kinematics::{forward_kinematics, FkSettings, FkStatus};
use crate::statics::{external_wrench, Load};
use crate::{Pose, PoseError, Robot, StraightIk};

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
}

impl Default for SagFkSettings {
    fn default() -> Self {
        SagFkSettings {
            relative_tolerance: 1e-12,
            max_iterations: 60,
            max_step: 0.05,
            step_tolerance: 1e-12,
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
}

struct Evaluator<'a> {
    robot: &'a Robot,
    load: &'a Load,
    lengths: &'a [f64],
    solvers: Vec<CableSolver>,
    ik: StraightIk,
    warm: Vec<Option<CableState>>,
}

impl Evaluator<'_> {
    /// `R(q)` and the cables, or `None` if some cable has no solution at this pose.
    fn eval(&mut self, q: &[f64; 6]) -> Option<(DVector<f64>, Vec<CableSolution>)> {
        let pose = Pose::from_slice(q).ok()?;
        self.ik.compute(self.robot, &pose).ok()?;
        let w6: Vector6<f64> = external_wrench(self.robot, &self.ik.rotation, self.load);
        let mut total = w6;
        let mut cables = Vec::with_capacity(self.lengths.len());
        for (i, c) in self.robot.cables().iter().enumerate() {
            let plane = CablePlane::new(
                &c.anchor_m,
                &self.ik.platform_point_m[i],
                self.robot.gravity_m_s2(),
            )?;
            let sol = match &self.warm[i] {
                Some(s) => {
                    self.solvers[i].solve_length_warm(plane.x_m, plane.z_m, self.lengths[i], s)
                }
                None => self.solvers[i].solve_length(plane.x_m, plane.z_m, self.lengths[i]),
            };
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
            cables.push(sol);
        }
        let rows = self.robot.motion().rows();
        Some((
            DVector::from_iterator(rows.len(), rows.iter().map(|&k| total[k])),
            cables,
        ))
    }
}

/// Solves the sagging forward problem for the winch commands `lengths_m` under `load`, from
/// `guess` (default: the straight-cable forward kinematics of the lengths). Each cable's
/// true unstrained length is its command plus its `length_offset_m` (SPEC §7.6; the
/// reported [`SagFkSolution::cables`] carry the true lengths).
pub fn sagging_fk(
    robot: &Robot,
    model: CableModel,
    lengths_m: &[f64],
    load: &Load,
    guess: Option<&Pose>,
    settings: &SagFkSettings,
) -> Result<SagFkSolution, PoseError> {
    let true_lengths: Vec<f64>;
    let offset = robot.cables().iter().any(|c| c.length_offset_m != 0.0);
    let lengths_m = if offset && lengths_m.len() == robot.cable_count() {
        true_lengths = (lengths_m.iter().zip(robot.cables()))
            .map(|(l, c)| l + c.length_offset_m)
            .collect();
        &true_lengths[..]
    } else {
        lengths_m
    };
    // The straight pose is the answer for straight cables and the start without a guess;
    // with a guess, zero iterations only validate the inputs (a least-squares fit of
    // inconsistent sagging lengths runs to its iteration cap: most of a warm solve's time).
    let iterations = if model == CableModel::Straight || guess.is_none() {
        FkSettings::default().max_iterations
    } else {
        0
    };
    let straight = forward_kinematics(
        robot,
        lengths_m,
        guess,
        &FkSettings {
            max_iterations: iterations,
            ..FkSettings::default()
        },
    )?;
    if model == CableModel::Straight {
        return Ok(SagFkSolution {
            pose: straight.pose,
            status: straight.status,
            residual: straight.residual_m,
            iterations: straight.iterations,
            cables: Vec::new(),
        });
    }
    let rows = robot.motion().rows();
    let mut ev = Evaluator {
        robot,
        load,
        lengths: lengths_m,
        solvers: cable_solvers(robot, model),
        ik: StraightIk::new(robot),
        warm: vec![None; robot.cable_count()],
    };
    // Start: the given pose, else the straight-cable pose of the lengths. A heavy cable spans
    // less than its length, so when some cable cannot reach at the start (an inextensible
    // cable exactly as long as its chord is taut), retry from the straight pose of slightly
    // shorter lengths.
    let mut start = guess.copied().unwrap_or(straight.pose);
    let mut first = ev.eval(&start.to_array());
    let mut shrink = 1e-4;
    while first.is_none() && guess.is_none() && shrink < 0.2 {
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
    let Some((mut r, mut cables)) = first else {
        return Ok(failed(start, robot));
    };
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
        ev.warm = cables
            .iter()
            .map(|c| c.status.is_converged().then(|| c.state()))
            .collect();
        let jac = analytic_jacobian(&ev, &q, rows, &cables).or_else(|| jacobian(&mut ev, &q, rows));
        let Some(jac) = jac else {
            status = FkStatus::Singular;
            break;
        };
        let Some(mut step) = jac.clone().lu().solve(&(-&r)) else {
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
            if let Some((rt, ct)) = ev.eval(&trial) {
                if rt.norm() < r.norm() {
                    q = trial;
                    r = rt;
                    cables = ct;
                    accepted = true;
                    break;
                }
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
    Ok(SagFkSolution {
        pose: Pose::from_slice(&q).unwrap_or(start),
        status,
        residual: r.norm(),
        iterations,
        cables,
    })
}

fn failed(start: Pose, robot: &Robot) -> SagFkSolution {
    SagFkSolution {
        pose: start,
        status: FkStatus::Singular,
        residual: f64::NAN,
        iterations: 0,
        cables: Vec::with_capacity(robot.cable_count()),
    }
}

/// Analytic Jacobian `∂R/∂q` (n × n) from the cables' sensitivities at the current pose
/// (see the module docs); `None` when some cable has none (a vertical or singular cable),
/// and the caller falls back to central differences.
fn analytic_jacobian(
    ev: &Evaluator,
    q: &[f64; 6],
    rows: &[usize],
    cables: &[CableSolution],
) -> Option<DMatrix<f64>> {
    let robot = ev.robot;
    let pose = Pose::from_slice(q).ok()?;
    let rot = pose.rotation();
    // ∂R/∂α_k = [e_k]× R with e_k the columns of E(α) (ω = E α̇).
    let e = euler_rate_matrix(&pose.angles_rad);
    let cols: [Vector3<f64>; 3] = [e.column(0).into(), e.column(1).into(), e.column(2).into()];
    let mut full = Matrix6::<f64>::zeros();
    for (i, c) in robot.cables().iter().enumerate() {
        let sol = cables.get(i)?;
        let rb = rot * c.attachment_m;
        let k = match sol.status {
            CableStatus::Slack => Matrix3::zeros(),
            CableStatus::Converged => {
                let plane =
                    CablePlane::new(&c.anchor_m, &(pose.position_m + rb), robot.gravity_m_s2())?;
                if plane.x_m <= 1e-9 * plane.chord_m() {
                    return None;
                }
                let s = ev.solvers[i].sensitivity(sol)?.d_force_d_end;
                let (x, z) = (plane.x_hat, plane.z_hat);
                let turn = (Matrix3::identity() - z * z.transpose() - x * x.transpose())
                    * (sol.h_n / plane.x_m);
                // f = −(H x̂ + V ẑ): ∂f/∂p = −[x̂ ∂H/∂p + H ∂x̂/∂p + ẑ ∂V/∂p].
                -(x * (s[(0, 0)] * x + s[(0, 1)] * z).transpose()
                    + z * (s[(1, 0)] * x + s[(1, 1)] * z).transpose()
                    + turn)
            }
            _ => return None,
        };
        let f = plane_force(robot, c, &pose, &rb, sol)?;
        let rbx = rb.cross_matrix();
        // Position columns: ∂p/∂r = I.
        full.fixed_view_mut::<3, 3>(0, 0).add_assign(&k);
        full.fixed_view_mut::<3, 3>(3, 0).add_assign(&(rbx * k));
        // Angle columns: ∂p/∂α_j = e_j × R b.
        for (j, ej) in cols.iter().enumerate() {
            let dp = ej.cross(&rb);
            let df = k * dp;
            let dm = dp.cross(&f) + rb.cross(&df);
            for r in 0..3 {
                full[(r, 3 + j)] += df[r];
                full[(r + 3, 3 + j)] += dm[r];
            }
        }
    }
    // The platform weight's moment (R c) × m g turns with the platform.
    let fg = robot.platform().mass_kg * robot.gravity_m_s2();
    let rc = rot * robot.platform().com_m;
    for (j, ej) in cols.iter().enumerate() {
        let dm = ej.cross(&rc).cross(&fg);
        for r in 0..3 {
            full[(r + 3, 3 + j)] += dm[r];
        }
    }
    let n = rows.len();
    let jac = DMatrix::from_fn(n, n, |a, b| full[(rows[a], rows[b])]);
    jac.iter().all(|x| x.is_finite()).then_some(jac)
}

/// The force of a solved cable on the platform, in B.
fn plane_force(
    robot: &Robot,
    c: &crate::model::Cable,
    pose: &Pose,
    rb: &Vector3<f64>,
    sol: &CableSolution,
) -> Option<Vector3<f64>> {
    if sol.status == CableStatus::Slack {
        return Some(Vector3::zeros());
    }
    let plane = CablePlane::new(&c.anchor_m, &(pose.position_m + rb), robot.gravity_m_s2())?;
    Some(plane.force_on_platform(sol.h_n, sol.v_n))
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
        let (rp, _) = ev.eval(&qp)?;
        let (rm, _) = ev.eval(&qm)?;
        let col = (rp - rm) / (2.0 * h);
        jac.set_column(c, &col);
    }
    Some(jac)
}
