//! WFW with sagging cables: feasibility through the coupled sag model (SPEC §3.4, §3.7).
//!
//! A pose is feasible iff, for every required wrench, the coupled sag IK
//! `A_cat(τ) τ + w = 0` ([`crate::sag::CoupledSolver`]) converges with tensions within
//! `[τ_min, τ_max]` for the chosen tension method (the fixed point `τ* = T(τ*)` of that method
//! on the tension-dependent structure matrix). The required wrenches are the external wrench
//! (gravity, payload, extra wrench) and, with a wrench box, each of its `2ᵏ` vertices (`k`
//! rows with a positive half-width).
//!
//! **The vertex method is approximate here.** With straight cables the set of feasible
//! wrenches is convex (a zonotope cut by the bounds), so a box is feasible iff its vertices
//! are. With sagging cables `A_cat` depends on `τ`: the set of wrenches the coupled model can
//! balance need not be convex, so a box whose vertices are all feasible may still contain an
//! infeasible wrench. The check is exact for a single wrench (no box).
//!
//! **Margin.** The tension distance to the bounds of the coupled solution,
//! `min_v min_i min(τ*_i − τ_min,i, τ_max,i − max(τ*_i, τ*_a,i))` over the required wrenches
//! `v` (`τ*_a,i` the anchor-end tension: the upper bound limits the larger end), N: how
//! far the solution the method actually picks stays from the bounds. It is `≥ 0` inside the
//! workspace and `−∞` outside (no solution, no distance). Note that it depends on the method:
//! a dual-simplex (DSA) solution is a vertex with `m − n` cables at a bound, so its margin is
//! 0 whenever `m > n`; a QPA solution with `τ_ref = τ_min` is 0 whenever a cable rests on
//! `τ_min`. Use the straight-cable tension distance ([`super::WfwMargin::TensionDistance`])
//! for a method-independent margin.
//!
//! **One pipeline.** Each required wrench is solved by the pose → commands
//! [`Pipeline`] with `--coupling coupled` (the load's extra wrench shifted to the box
//! vertex), so the workspace and `cdpr ik --coupling coupled` agree pose by pose: a pose is
//! feasible here iff the pipeline's row is `ok`, with no retries of its own. The coupled solve
//! starts from the method's straight-cable solution, or, when the straight problem is
//! infeasible (a pose that sag might still make feasible), from mid-range tensions (see
//! [`crate::sag::CoupledSolver`]: a feasibility phase on the linearised coupled equilibrium
//! finds balancing tensions first). A rank-deficient straight `A` is infeasible. The pipeline
//! runs with cold starts, so a grid's result does not depend on the order or the thread its
//! points run on.
//!
//! **DSA vs QPA.** Feasibility is per method (the fixed point of *that* method must exist
//! within the bounds), so the two can differ even though both are exact on a frozen matrix:
//! DSA's vertex solution drops cables to `τ_min`, where their sag is largest.

use super::PointResult;
use crate::cable::CableModel;
use crate::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use crate::sag::{CoupledSettings, Coupling};
use crate::statics::Load;
use crate::tension::TensionSettings;
use crate::{Pose, Robot};

/// The sagging-cable model a workspace is computed with.
#[derive(Debug, Clone, PartialEq)]
pub struct SaggingCables {
    /// Cable physics. Default: elastic catenary (Irvine). A massless model (straight,
    /// elastic) makes the coupled solve a plain tension solve on the straight `A`: the
    /// per-wrench check of the chosen tension method, a cross-check of the straight path.
    pub model: CableModel,
    /// Tension method and reference that resolve the redundancy. Default: QPA with
    /// `τ_ref = τ_min`.
    pub tension: TensionSettings,
    /// Tolerances and iteration caps of the coupled solve. Default:
    /// [`CoupledSettings::default`] (residual `1e-9` N, 100 Newton steps).
    pub coupled: CoupledSettings,
}

impl Default for SaggingCables {
    fn default() -> Self {
        SaggingCables {
            model: CableModel::ElasticCatenary,
            tension: TensionSettings::default(),
            coupled: CoupledSettings::default(),
        }
    }
}

/// Per-thread state of the sagging-cable check: the coupled pipeline and its report.
pub(super) struct SagState {
    pipeline: Pipeline,
    report: IkReport,
    tmin: Vec<f64>,
    tmax: Vec<f64>,
}

impl SagState {
    pub(super) fn new(robot: &Robot, s: &SaggingCables) -> SagState {
        let pipeline = Pipeline::new(
            robot,
            PipelineSettings {
                tension: s.tension.clone(),
                cable: s.model,
                coupling: Coupling::Coupled,
                coupled: s.coupled,
                ..PipelineSettings::default()
            },
        );
        SagState {
            report: pipeline.empty_report(),
            pipeline,
            tmin: robot.tension_min_n(),
            tmax: robot.tension_max_n(),
        }
    }

    /// WFW at `pose` for the wrench box `w(load) ± half_widths` (`half_widths` in reduced
    /// rows).
    pub(super) fn evaluate(
        &mut self,
        robot: &Robot,
        pose: &Pose,
        load: &Load,
        half_widths: &[f64; 6],
    ) -> PointResult {
        let rows = robot.motion().rows();
        let mut active = [0usize; 6];
        let mut count = 0;
        for (r, &h) in half_widths.iter().enumerate().take(rows.len()) {
            if h > 0.0 {
                active[count] = r;
                count += 1;
            }
        }
        let pose = pose.to_array();
        let mut margin = f64::INFINITY;
        for mask in 0..1usize << count {
            let mut vertex = *load;
            for (bit, &r) in active[..count].iter().enumerate() {
                let delta = if mask >> bit & 1 == 1 { 1.0 } else { -1.0 } * half_widths[r];
                vertex.wrench[rows[r]] += delta;
            }
            self.pipeline.set_load(vertex);
            self.pipeline.solve_into(robot, &pose, &mut self.report);
            match self.report.status {
                IkStatus::Ok => margin = margin.min(self.slack()),
                // A pose without cable planes (a zero-length cable).
                IkStatus::Error => {
                    return PointResult {
                        feasible: false,
                        margin: f64::NAN,
                    }
                }
                IkStatus::Infeasible => {
                    return PointResult {
                        feasible: false,
                        margin: f64::NEG_INFINITY,
                    }
                }
            }
        }
        PointResult {
            feasible: true,
            margin,
        }
    }

    /// The tension slack of the last (ok) row; the upper bound limits the larger end (the
    /// anchor end of a hanging cable). An ok row is within the bounds to the tension
    /// solver's round-off, which counts as 0.
    fn slack(&self) -> f64 {
        (self.report.cables.iter().zip(&self.tmin).zip(&self.tmax))
            .map(|((c, lo), hi)| (c.tension_n - lo).min(hi - c.tension_n.max(c.tension_anchor_n)))
            .fold(f64::INFINITY, f64::min)
            .max(0.0)
    }
}
