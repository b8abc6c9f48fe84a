//! Workspace analysis (SPEC §3.7, thesis §3.6): which poses a robot can hold.
//!
//! Criteria ([`Criterion`]):
//! - **WCW** (wrench-closure workspace): every wrench can be balanced by positive tensions
//!   ⇔ `rank A = n` and some `τ > 0` has `A τ = 0`. Margin: the normalised
//!   `t* = max t` s.t. `A τ = 0`, `t ≤ τ_i ≤ 1` (in `[0, 1]`); the pose is WCW iff
//!   `t* > ` [`WorkspaceSettings::wcw_tolerance`].
//! - **WFW** (wrench-feasible workspace): for every wrench of a set — the external wrench of
//!   gravity, payload and an extra wrench ([`WrenchSet::load`]) plus a box of half-widths
//!   around it ([`WrenchSet::half_widths`]) — tensions within `[τ_min, τ_max]` balance it.
//!   Decided exactly by hyperplane shifting ([`hyperplane`]) or, independently, by one
//!   linear program per box vertex ([`vertices`], solved by the dual simplex, [`lp`]). Margin ([`WfwMargin`]): the capacity
//!   margin (default; N, the signed distance from the required wrench set to the nearest
//!   facet of the available wrench set, unit facet normals) or the tension distance to the
//!   bounds (N, `max t` s.t. the set is feasible with `τ_min + t ≤ τ ≤ τ_max − t`). Both are
//!   negative outside the workspace.
//!
//! Cables ([`CableChoice`]): straight (the default; everything above) or sagging
//! ([`CableChoice::Sagging`], WFW only): a pose is feasible iff the coupled sag IK converges
//! within the tension bounds for every required wrench (box vertices: approximate for
//! sagging cables), margin = the coupled solution's tension slack; see [`sagging`].
//!
//! Grids: [`WorkspaceGrid`] and [`evaluate_grid`] (parallel, progress through a callback).
//! Per-pose: [`WorkspaceEvaluator`] (owns every buffer; allocation-free per pose with the
//! hyperplane method).

mod grid;
pub mod hyperplane;
pub mod lp;
pub mod sagging;
pub mod vertices;

pub use grid::{evaluate_grid, GridAxis, GridSummary, WorkspaceGrid};

use thiserror::Error;

use crate::statics::{external_wrench, reduce_wrench, Load};
use crate::{Pose, Robot, StraightIk};
use hyperplane::HyperplaneShifting;
use sagging::SagState;
pub use sagging::SaggingCables;
use vertices::{ClosureLp, VertexMethod};

/// Largest number of `(n−1)`-subsets the hyperplane method enumerates per pose (2·10⁶:
/// about 20 MB of subset lists and a few ms per pose; e.g. 30 cables on 6 DOF give 142 506).
pub const MAX_FACET_SUBSETS: u64 = 2_000_000;

/// `C(m, k)`, saturating.
fn binomial(m: usize, k: usize) -> u64 {
    let mut c: u64 = 1;
    for i in 0..k.min(m - k.min(m)) as u64 {
        c = c.saturating_mul(m as u64 - i) / (i + 1);
    }
    c
}

/// Invalid workspace settings or grid (malformed input, never a per-pose status).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WorkspaceError {
    /// A grid axis that cannot be used.
    #[error("grid axis `{axis}`: {reason}")]
    InvalidAxis {
        /// Component name (`x`, …, `rz`).
        axis: &'static str,
        /// Why.
        reason: String,
    },
    /// Settings that cannot be used with this robot.
    #[error("{0}")]
    InvalidSettings(String),
}

/// Which cables the feasibility is computed with.
///
/// With the coupled catenary model (SPEC §3.4) the pull of cable `i` at the platform depends
/// on its own tension, so the available wrench set is no longer a zonotope and the facets do
/// not apply: [`CableChoice::Sagging`] decides WFW per required wrench (the external wrench,
/// or each box vertex) with the coupled tension distribution `A_cat(τ) τ + w = 0` within the
/// bounds ([`sagging`]). [`WorkspaceEvaluator::evaluate`] dispatches on this enum before
/// choosing the method; the straight path is untouched.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub enum CableChoice {
    /// Massless straight cables: the structure matrix of [`StraightIk`].
    #[default]
    Straight,
    /// Sagging cables through the coupled model (WFW only; [`WorkspaceSettings::method`] and
    /// [`WorkspaceSettings::wfw_margin`] are ignored: the margin is the coupled solution's
    /// tension slack, N).
    Sagging(SaggingCables),
}

impl CableChoice {
    /// Name used on the command line: `straight` or the sagging model's name.
    pub fn name(&self) -> &'static str {
        match self {
            CableChoice::Straight => "straight",
            CableChoice::Sagging(s) => s.model.name(),
        }
    }

    /// Whether this is [`CableChoice::Sagging`].
    pub fn is_sagging(&self) -> bool {
        matches!(self, CableChoice::Sagging(_))
    }
}

/// The set of external wrenches a WFW pose must withstand: `w(load) + δ`, `|δ_j| ≤ r_j`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WrenchSet {
    /// Payload and extra wrench added to the platform's weight (default: none — gravity
    /// alone).
    pub load: Load,
    /// Box half-widths `r = [fx, fy, fz, mx, my, mz]` around the external wrench, N and N·m,
    /// `≥ 0` (default zeros: the single wrench). Rows the motion pattern lacks are ignored.
    pub half_widths: [f64; 6],
}

crate::named_enum! {
    /// The margin reported by the hyperplane method for WFW.
    #[derive(Default)]
    pub enum WfwMargin: "margin" {
        /// Capacity margin, N (the default: it accounts for the whole wrench set geometrically).
        #[default]
        Capacity = "capacity",
        /// Tension distance to the bounds, N.
        TensionDistance = "tension-distance",
    }
}

crate::named_enum! {
    /// How a criterion is decided.
    #[derive(Default)]
    pub enum Method: "workspace method" {
        /// Hyperplane shifting: exact facets of the available wrench set, no LP,
        /// allocation-free (the default).
        #[default]
        HyperplaneShifting = "hyperplane",
        /// Linear programs on the dual simplex ([`lp`]): WCW `max t` s.t. `A τ = 0`, `t ≤ τ ≤ 1`;
        /// WFW one tension-distance LP per wrench-box vertex (margin: always the tension
        /// distance). Independent of the facets, much slower (~34 simplex solves per LP).
        LinearProgram = "lp",
    }
}

/// A workspace criterion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Criterion {
    /// Wrench-closure workspace.
    Wcw,
    /// Wrench-feasible workspace for a wrench set.
    Wfw(WrenchSet),
}

impl Criterion {
    /// `wcw` or `wfw`.
    pub fn name(&self) -> &'static str {
        match self {
            Criterion::Wcw => "wcw",
            Criterion::Wfw(_) => "wfw",
        }
    }
}

/// Settings of a workspace evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceSettings {
    /// The criterion. Default: WFW under gravity alone.
    pub criterion: Criterion,
    /// How to decide it. Default: hyperplane shifting.
    pub method: Method,
    /// The WFW margin. Default: capacity margin (only the hyperplane method computes it; the
    /// LP method needs [`WfwMargin::TensionDistance`]).
    pub wfw_margin: WfwMargin,
    /// Cable model. Default: straight.
    pub cable: CableChoice,
    /// A pose is WCW iff its normalised margin exceeds this. Default `1e-9`: rounding of the
    /// facet normals is ~1e-14, so only exactly-on-the-boundary poses are affected.
    pub wcw_tolerance: f64,
    /// A pose is WFW iff its margin is `≥ −` this, N. Default `1e-9` N: above the rounding
    /// of support values of ~10⁴ N, far below any physical force.
    pub wfw_tolerance_n: f64,
}

impl Default for WorkspaceSettings {
    fn default() -> Self {
        WorkspaceSettings {
            criterion: Criterion::Wfw(WrenchSet::default()),
            method: Method::HyperplaneShifting,
            wfw_margin: WfwMargin::Capacity,
            cable: CableChoice::Straight,
            wcw_tolerance: 1e-9,
            wfw_tolerance_n: 1e-9,
        }
    }
}

impl WorkspaceSettings {
    /// Unit of the margin: `1` (wcw, normalised) or `N`.
    pub fn margin_unit(&self) -> &'static str {
        match self.criterion {
            Criterion::Wcw => "1",
            Criterion::Wfw(_) => "N",
        }
    }

    /// Human-readable name of the margin.
    pub fn margin_name(&self) -> &'static str {
        match self.criterion {
            Criterion::Wcw => "closure margin",
            Criterion::Wfw(_) if self.cable.is_sagging() => "tension slack of the coupled solution",
            Criterion::Wfw(_) => match self.wfw_margin {
                WfwMargin::Capacity => "capacity margin",
                WfwMargin::TensionDistance => "tension distance",
            },
        }
    }
}

/// The outcome at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointResult {
    /// Whether the pose belongs to the workspace.
    pub feasible: bool,
    /// The criterion's margin (see [`Criterion`], [`WfwMargin`], [`sagging`]); positive
    /// inside, `≤ 0` outside, `−∞` for a rank-deficient structure matrix under WFW (and for
    /// any infeasible pose with sagging cables), NaN when the pose has a zero-length cable.
    pub margin: f64,
}

/// Evaluates the criterion pose by pose; one per thread.
pub struct WorkspaceEvaluator {
    settings: WorkspaceSettings,
    ik: StraightIk,
    /// Built only for the hyperplane method (its subset lists grow as `C(m, n−1)`).
    facets: Option<HyperplaneShifting>,
    vertices: VertexMethod,
    closure: ClosureLp,
    /// Built only for sagging cables.
    sag: Option<SagState>,
    wrench: Vec<f64>,
    half_widths: [f64; 6],
    tmin: Vec<f64>,
    tmax: Vec<f64>,
}

impl WorkspaceEvaluator {
    /// An evaluator for `robot`; errors on unusable settings (negative or non-finite box
    /// half-widths or loads, non-positive tolerances, sagging cables with WCW).
    pub fn new(
        robot: &Robot,
        settings: WorkspaceSettings,
    ) -> Result<WorkspaceEvaluator, WorkspaceError> {
        let (n, m) = (robot.dof(), robot.cable_count());
        let mut half_widths = [0.0; 6];
        if !(settings.wcw_tolerance >= 0.0 && settings.wfw_tolerance_n >= 0.0) {
            return Err(WorkspaceError::InvalidSettings(
                "tolerances must be ≥ 0".into(),
            ));
        }
        if let Criterion::Wfw(wrenches) = &settings.criterion {
            let load = &wrenches.load;
            if !(load.payload_kg.is_finite() && load.payload_kg >= 0.0) {
                return Err(WorkspaceError::InvalidSettings(format!(
                    "payload must be a finite mass ≥ 0 kg, got {}",
                    load.payload_kg
                )));
            }
            if load.wrench.iter().any(|v| !v.is_finite()) {
                return Err(WorkspaceError::InvalidSettings(
                    "extra wrench must be finite".into(),
                ));
            }
            if wrenches
                .half_widths
                .iter()
                .any(|v| !(v.is_finite() && *v >= 0.0))
            {
                return Err(WorkspaceError::InvalidSettings(format!(
                    "wrench box half-widths must be finite and ≥ 0, got {:?}",
                    wrenches.half_widths
                )));
            }
            for (r, &k) in robot.motion().rows().iter().enumerate() {
                half_widths[r] = wrenches.half_widths[k];
            }
            if settings.method == Method::LinearProgram
                && settings.wfw_margin == WfwMargin::Capacity
                && !settings.cable.is_sagging()
            {
                return Err(WorkspaceError::InvalidSettings(
                    "the LP method computes the tension-distance margin, not the capacity margin"
                        .into(),
                ));
            }
        }
        let sag = match (&settings.cable, &settings.criterion) {
            (CableChoice::Straight, _) => None,
            (CableChoice::Sagging(_), Criterion::Wcw) => {
                return Err(WorkspaceError::InvalidSettings(
                    "sagging cables apply to the wrench-feasible workspace only: WCW allows \
                     unbounded tensions, under which sagging cables become straight (use WFW, \
                     or WCW with straight cables)"
                        .into(),
                ))
            }
            (CableChoice::Sagging(s), Criterion::Wfw(_)) => Some(SagState::new(robot, s)),
        };
        let facets = match settings.method {
            _ if sag.is_some() => None,
            Method::HyperplaneShifting => {
                let subsets = binomial(m, n - 1);
                if subsets > MAX_FACET_SUBSETS {
                    return Err(WorkspaceError::InvalidSettings(format!(
                        "{m} cables and {n} DOF give {subsets} facet subsets (more than \
                         {MAX_FACET_SUBSETS}): use the LP method"
                    )));
                }
                Some(HyperplaneShifting::new(n, m))
            }
            Method::LinearProgram => None,
        };
        Ok(WorkspaceEvaluator {
            settings,
            ik: StraightIk::new(robot),
            facets,
            vertices: VertexMethod::new(n, m),
            closure: ClosureLp::new(n, m),
            sag,
            wrench: vec![0.0; n],
            half_widths,
            tmin: robot.tension_min_n(),
            tmax: robot.tension_max_n(),
        })
    }

    /// The settings.
    pub fn settings(&self) -> &WorkspaceSettings {
        &self.settings
    }

    /// The straight-cable kinematics of the last pose evaluated.
    pub fn kinematics(&self) -> &StraightIk {
        &self.ik
    }

    /// Evaluates one pose. The pose is not checked against the motion pattern (see
    /// [`Pose::check_for`]; [`WorkspaceGrid::check_for`] does it once for a grid).
    pub fn evaluate(&mut self, robot: &Robot, pose: &Pose) -> PointResult {
        if self.ik.compute(robot, pose).is_err() {
            return PointResult {
                feasible: false,
                margin: f64::NAN,
            };
        }
        if let (Some(sag), Criterion::Wfw(wrenches)) = (&mut self.sag, &self.settings.criterion) {
            let w6 = external_wrench(robot, &self.ik.rotation, &wrenches.load);
            reduce_wrench(robot, &w6, &mut self.wrench);
            return sag.evaluate(
                robot,
                &self.ik,
                &w6,
                &self.wrench,
                &self.half_widths,
                (&self.tmin, &self.tmax),
            );
        }
        let a = &self.ik.structure;
        match (&self.settings.criterion, self.settings.method) {
            (Criterion::Wcw, method) => {
                let margin = match method {
                    Method::HyperplaneShifting => {
                        let facets = self.facets.as_mut().expect("built for this method");
                        facets.set_structure(a);
                        facets.wrench_closure_margin()
                    }
                    Method::LinearProgram => self.closure.margin(a),
                };
                match margin {
                    Some(t) => PointResult {
                        feasible: t > self.settings.wcw_tolerance,
                        margin: t,
                    },
                    None => PointResult {
                        feasible: false,
                        margin: 0.0,
                    },
                }
            }
            (Criterion::Wfw(wrenches), method) => {
                let w6 = external_wrench(robot, &self.ik.rotation, &wrenches.load);
                reduce_wrench(robot, &w6, &mut self.wrench);
                let mut w = [0.0; 6];
                w[..self.wrench.len()].copy_from_slice(&self.wrench);
                let margin = match method {
                    Method::HyperplaneShifting => {
                        let facets = self.facets.as_mut().expect("built for this method");
                        facets.set_structure(a);
                        let r = facets.wrench_set_margins(
                            &w.map(|v| -v),
                            &self.half_widths,
                            &self.tmin,
                            &self.tmax,
                        );
                        match self.settings.wfw_margin {
                            WfwMargin::Capacity => r.capacity_n,
                            WfwMargin::TensionDistance => r.tension_distance_n,
                        }
                    }
                    Method::LinearProgram => {
                        self.vertices
                            .margin(a, &w, &self.half_widths, &self.tmin, &self.tmax)
                    }
                };
                PointResult {
                    feasible: margin >= -self.settings.wfw_tolerance_n,
                    margin,
                }
            }
        }
    }
}
