//! Cable models (SPEC §1, §3.3): straight, elastic, catenary (thesis eq. 4.38), elastic
//! catenary (Irvine), and the TRDA solver (Powell's hybrid trust-region dogleg).
//!
//! Every model works in the vertical *cable plane* through the anchor `a_i` and the
//! platform point `M_i` ([`CablePlane`]): origin at the anchor, `x̂` horizontal towards the
//! platform, `ẑ` up, platform end at `(x_m, z_m)` with `x_m ≥ 0`. `(H, V)` are the tension
//! components at the platform end along the tangent pointing away from the anchor; the
//! cable pulls the platform with `−(H x̂ + V ẑ)`. So a taut cable from a high anchor down
//! to the platform has `V < 0` (its end tangent points down, away from the anchor), while
//! a slack one that dips below the platform has `V > 0`; `V − w L0` is the vertical
//! component at the anchor. Tensions at the two ends: `τ = √(H² + V²)`,
//! `τ_a = √(H² + (V − w L0)²)`.
//!
//! A [`CableSolver`] (model + [`CableParams`] + [`CableSettings`], plain `Copy` data, no
//! hidden state) answers the three questions the robot-level code asks:
//!
//! | method | given | finds |
//! |---|---|---|
//! | [`CableSolver::forward`] | `H, V, L0` | end point, arc length, tensions, deflection |
//! | [`CableSolver::solve_tension`] | `τ`, `(x_m, z_m)` | `H, V, L0` (TRDA on eq. 4.38 / Irvine) |
//! | [`CableSolver::solve_length`] | `L0`, `(x_m, z_m)` | `H, V` |
//!
//! [`CableSolver::sensitivity`] gives the derivatives of a solution (in-plane stiffness,
//! force per metre of cable, turn of the pull with the tension) for robot-level Newton
//! methods. Each solve has a warm-started variant (`*_warm`) taking a previous
//! [`CableState`] (and [`CableSolver::solve_tension_next`], predicting from the previous
//! trajectory node). All return a [`CableSolution`] carrying every SPEC §1 key and a
//! [`CableStatus`]: impossible inputs are a status, never a panic or a silently wrong number.
//!
//! [`CableSolver::solve_tension_branch`] returns either root of the given-tension problem
//! (the taut one, or the slack one past the tension minimum) and
//! [`CableSolver::branch_info`] says which one a solution is ([`branch`]).
//!
//! Files: [`plane`] (the cable plane), [`dogleg`] (generic Powell hybrid solver),
//! [`elastic_catenary`] (Irvine's forward map and Jacobian, `EA = ∞` giving eq. 4.38),
//! [`catenary`] (parabolic approximation and exact inextensible reductions used as initial
//! guesses and feasibility certificates), [`straight`] (massless models), `trda` (the
//! solve strategies), [`sensitivity`], [`pulley`] (a cable over a swivelling guide pulley:
//! the free span's start and the wrap, for every model, given tension or given length).
//!
//! ```
//! use cdpr::cable::{CableModel, CableParams, CableSolver};
//! let solver = CableSolver::new(CableModel::ElasticCatenary, CableParams::new(0.62784, Some(820510.0)));
//! let sol = solver.solve_tension(7.0, -3.0, 200.0);
//! assert!(sol.status.is_converged());
//! let back = solver.forward(sol.h_n, sol.v_n, sol.length_m);
//! assert!((back.x_m - 7.0).abs() < 1e-11 && (back.z_m + 3.0).abs() < 1e-11);
//! ```

pub mod branch;
pub mod catenary;
pub mod dogleg;
pub mod elastic_catenary;
pub mod plane;
pub mod pulley;
mod sag_model;
pub mod sensitivity;
pub mod straight;
mod trda;

pub use branch::{BranchInfo, CatenaryBranch};
pub use dogleg::{DoglegSettings, DoglegSolution, DoglegStatus, DoglegSystem};
pub use plane::CablePlane;
pub use pulley::{PulleyCable, PulleySensitivity, PulleySolution};
pub use sag_model::{cable_solvers, ExactSag, SagInputs, SagModel, SagScratch};
pub use sensitivity::{CableSensitivity, ParameterSensitivity};
pub use trda::{LengthSystem, TensionBatch, TensionSystem};

use nalgebra::{Matrix2x3, Vector2, Vector3};
use serde::Serialize;

use crate::model::CableProperties;

crate::named_enum! {
    /// Which physics a cable follows (SPEC §3.3, `--cable`). Serialises as its name.
    pub enum CableModel: "cable model" {
        /// Massless, inextensible: `L0 = L_s`.
        Straight = "straight",
        /// Massless linear spring: `L0 = L_s / (1 + τ/EA)`.
        Elastic = "elastic",
        /// Heavy inextensible cable, thesis eq. 4.38: `L0` = arc length.
        Catenary = "catenary",
        /// Heavy elastic cable (Irvine): `L0` unstrained.
        ElasticCatenary = "elastic-catenary",
    }
}

impl CableModel {
    /// Whether the model includes the cable's weight.
    pub fn is_heavy(self) -> bool {
        matches!(self, CableModel::Catenary | CableModel::ElasticCatenary)
    }

    /// Whether the model includes the cable's elasticity.
    pub fn is_elastic(self) -> bool {
        matches!(self, CableModel::Elastic | CableModel::ElasticCatenary)
    }

    /// The `(w, c)` this model uses from `params`: weight per metre (0 if massless) and
    /// compliance `1/EA` (0 if inextensible).
    pub fn effective(self, params: &CableParams) -> (f64, f64) {
        let w = if self.is_heavy() {
            params.weight_per_m_n
        } else {
            0.0
        };
        let c = if self.is_elastic() {
            params.compliance_per_n()
        } else {
            0.0
        };
        (w, c)
    }
}

/// Why a sagging cable's given-tension solve at `τ = 0` is infeasible (SPEC §7.1), for
/// messages: robots whose model sets `tension_min_n = 0` get tension distributions with
/// cables at exactly 0 N, which straight and elastic cables carry but sagging ones cannot.
pub const ZERO_TENSION_REASON: &str =
    "0 N at the platform end: a sagging cable cannot hang at zero tension (sagging models need tension_min_n > 0)";

/// Physical parameters of one cable for the sag models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableParams {
    /// `w = ρ_L |g|`, weight per unstrained metre, N/m (≥ 0).
    pub weight_per_m_n: f64,
    /// Axial stiffness `EA`, N (> 0); `None` (or `+∞`): inextensible.
    pub axial_stiffness_n: Option<f64>,
}

impl CableParams {
    /// Parameters from the weight per metre (N/m) and the axial stiffness (N).
    pub fn new(weight_per_m_n: f64, axial_stiffness_n: Option<f64>) -> CableParams {
        CableParams {
            weight_per_m_n,
            axial_stiffness_n,
        }
    }

    /// Parameters of a robot cable under the given gravity (m/s²).
    pub fn from_properties(props: &CableProperties, gravity_m_s2: &Vector3<f64>) -> CableParams {
        CableParams::new(
            props.weight_per_m_n(gravity_m_s2),
            props.axial_stiffness_n(),
        )
    }

    /// Steel wire rope of diameter `d` (SPEC §2: `ρ_L = 4000 d²` kg/m, `E = 100 GPa` on
    /// `π d²/4`) under gravity `g` (m/s²).
    pub fn steel(diameter_m: f64, g_m_s2: f64) -> CableParams {
        CableParams::of_material(crate::Material::Steel, diameter_m, g_m_s2)
    }

    /// A rope of `material` and diameter `d` (SPEC §2 table, nominal area `π d²/4`) under
    /// gravity `g` (m/s²).
    pub fn of_material(material: crate::Material, diameter_m: f64, g_m_s2: f64) -> CableParams {
        let area = std::f64::consts::PI * diameter_m * diameter_m / 4.0;
        CableParams::new(
            material.linear_density_kg_per_m(diameter_m) * g_m_s2,
            Some(material.youngs_modulus_pa() * area),
        )
    }

    /// Compliance `1/EA`, 1/N (0 for an inextensible cable).
    pub fn compliance_per_n(&self) -> f64 {
        match self.axial_stiffness_n {
            Some(ea) => 1.0 / ea,
            None => 0.0,
        }
    }

    /// `w` finite and ≥ 0, `EA` absent or > 0 (`+∞` allowed).
    pub fn is_valid(&self) -> bool {
        let w_ok = self.weight_per_m_n.is_finite() && self.weight_per_m_n >= 0.0;
        let ea_ok = self.axial_stiffness_n.is_none_or(|ea| ea > 0.0);
        w_ok && ea_ok
    }
}

crate::named_enum! {
    /// Outcome of a cable solve. Serialises as its name.
    pub enum CableStatus: "cable status", success = Converged {
        /// Solved: closed form, or TRDA residual within tolerance.
        Converged = "converged",
        /// No cable shape satisfies the inputs: the tension is too small to hold the hanging
        /// cable over this span, or the length is shorter than an inextensible cable can span.
        Infeasible = "infeasible",
        /// A massless cable longer than the chord: it is slack, with zero tension.
        Slack = "slack",
        /// The tension is not determined (an inextensible, massless cable exactly as long as
        /// its chord).
        Indeterminate = "indeterminate",
        /// Non-finite, negative or zero inputs where positive ones are needed, or inputs so
        /// extreme that the equations overflow.
        InvalidInput = "invalid_input",
        /// TRDA ran out of evaluations.
        MaxIterations = "max_iterations",
        /// TRDA stalled away from a root.
        NotProgressing = "not_progressing",
    }
}

impl CableStatus {
    /// `true` only for [`CableStatus::Converged`].
    pub fn is_converged(self) -> bool {
        self == CableStatus::Converged
    }
}

/// The unknowns of a cable: platform-end force and unstrained length (for warm starts).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableState {
    /// Horizontal tension component at the platform end, N.
    pub h_n: f64,
    /// Vertical tension component at the platform end, N (SPEC §1 sign).
    pub v_n: f64,
    /// Unstrained length `L0`, m.
    pub length_m: f64,
}

/// One cable's solution, with every SPEC §1 key (same names as the JSON keys) plus
/// `H_n`/`V_n`, the end point and the solver's bookkeeping. When the status is not
/// converged the numbers are the last iterate (or NaN for invalid input). Serialises
/// (serde) with the SPEC key names, `H_n` and `V_n` included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CableSolution {
    /// Outcome.
    pub status: CableStatus,
    /// Model used.
    pub model: CableModel,
    /// `H`, horizontal tension component at the platform end, N.
    #[serde(rename = "H_n")]
    pub h_n: f64,
    /// `V`, vertical tension component at the platform end, N.
    #[serde(rename = "V_n")]
    pub v_n: f64,
    /// Platform end `x_m` in the cable plane, m.
    pub x_m: f64,
    /// Platform end `z_m` in the cable plane, m.
    pub z_m: f64,
    /// `L_s`, straight distance anchor → platform point, m.
    pub chord_m: f64,
    /// Unstrained length `L0` (the joint command), m.
    pub length_m: f64,
    /// Strained arc length, m.
    pub arc_length_m: f64,
    /// `arc_length − chord` (≥ 0), m.
    pub sag_correction_m: f64,
    /// `arc_length − length` (elastic stretch), m.
    pub elongation_m: f64,
    /// Largest perpendicular distance between the curve and the chord, m.
    pub max_deflection_m: f64,
    /// `τ = √(H² + V²)` at the platform end, N.
    pub tension_n: f64,
    /// `√(H² + (V − wL0)²)` at the anchor, N.
    pub tension_anchor_n: f64,
    /// Scaled residual `max(|Δx|/L_s, |Δz|/L_s, |Δτ|/τ)` of the solved equations.
    pub residual: f64,
    /// Accepted TRDA steps (0 for closed forms).
    pub iterations: usize,
}

impl CableSolution {
    /// The unknowns, e.g. to warm-start the next solve along a trajectory.
    pub fn state(&self) -> CableState {
        CableState {
            h_n: self.h_n,
            v_n: self.v_n,
            length_m: self.length_m,
        }
    }

    /// The force vector `(H, V)` at the platform end, N.
    pub fn force_n(&self) -> Vector2<f64> {
        Vector2::new(self.h_n, self.v_n)
    }

    /// A solution with all numbers NaN.
    pub(crate) fn invalid(model: CableModel, status: CableStatus) -> CableSolution {
        let nan = f64::NAN;
        CableSolution {
            status,
            model,
            h_n: nan,
            v_n: nan,
            x_m: nan,
            z_m: nan,
            chord_m: nan,
            length_m: nan,
            arc_length_m: nan,
            sag_correction_m: nan,
            elongation_m: nan,
            max_deflection_m: nan,
            tension_n: nan,
            tension_anchor_n: nan,
            residual: nan,
            iterations: 0,
        }
    }
}

/// The end forces of a cable of given length ([`CableSolver::solve_length_forces`]): what a
/// dynamic plant needs of a solve, without the sag quantities of a [`CableSolution`], and
/// what the next solve of the same cable starts from ([`CableEndForces::predict`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableEndForces {
    /// Horizontal tension component `H`, N.
    pub h_n: f64,
    /// Vertical tension component at the platform end `V`, N.
    pub v_n: f64,
    /// Tension at the platform end, N.
    pub tension_n: f64,
    /// Tension at the anchor end, N.
    pub tension_anchor_n: f64,
    /// The end point `(x_m, z_m)` and unstrained length `L0` solved for, m.
    pub end_m: (f64, f64, f64),
    /// `∂(x_m, z_m)/∂(H, V, L0)` at the solution (columns; NaN for a massless cable).
    pub end_jacobian: Matrix2x3<f64>,
}

impl CableEndForces {
    /// The state of the solution of length `length_m`.
    pub fn state(&self, length_m: f64) -> CableState {
        CableState {
            h_n: self.h_n,
            v_n: self.v_n,
            length_m,
        }
    }

    /// The first-order guess of the solution at a nearby end point and length:
    /// `(H, V) + E_HV⁻¹ (Δe − E_L ΔL0)` with `E` = [`CableEndForces::end_jacobian`] (no
    /// evaluation: the Jacobian is the solve's last); this solution's state where `E_HV` is
    /// singular or unknown.
    pub fn predict(&self, x_m: f64, z_m: f64, length_m: f64) -> CableState {
        let j = &self.end_jacobian;
        let (x0, z0, l0) = self.end_m;
        let dl = length_m - l0;
        let (dx, dz) = (x_m - x0 - j[(0, 2)] * dl, z_m - z0 - j[(1, 2)] * dl);
        match elastic_catenary::hv_step(j, dx, dz) {
            Some((dh, dv)) => {
                let (h, v) = (self.h_n + dh, self.v_n + dv);
                if h.is_finite() && v.is_finite() && h > 0.0 {
                    CableState {
                        h_n: h,
                        v_n: v,
                        length_m,
                    }
                } else {
                    self.state(length_m)
                }
            }
            None => self.state(length_m),
        }
    }
}

/// Settings of the cable solvers.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CableSettings {
    /// TRDA settings; `ftol` is the scaled residual of [`CableSolution::residual`].
    pub dogleg: DoglegSettings,
}

/// One cable: model, parameters and settings (plain data; see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableSolver {
    /// Physics.
    pub model: CableModel,
    /// Weight and stiffness.
    pub params: CableParams,
    /// Solver settings.
    pub settings: CableSettings,
}

impl CableSolver {
    /// A solver with default settings.
    pub fn new(model: CableModel, params: CableParams) -> CableSolver {
        CableSolver {
            model,
            params,
            settings: CableSettings::default(),
        }
    }

    /// Whether this cable can carry `τ = 0` at the platform end (SPEC §7.1): a massless
    /// cable can (slack, as long as its chord); a heavy cable cannot hang at 0 N (its
    /// given-tension solve at 0 N is [`CableStatus::Infeasible`], for
    /// [`ZERO_TENSION_REASON`]).
    pub fn holds_zero_tension(&self) -> bool {
        self.model.effective(&self.params).0 == 0.0
    }

    /// Replaces the settings.
    pub fn with_settings(mut self, settings: CableSettings) -> CableSolver {
        self.settings = settings;
        self
    }

    /// Forward map: given the platform-end force `(H, V)` (N, `H ≥ 0`) and the unstrained
    /// length `L0` (m, > 0), the end point and all sag quantities. Massless models need
    /// `τ > 0` (the force fixes the cable's direction).
    pub fn forward(&self, h_n: f64, v_n: f64, length_m: f64) -> CableSolution {
        trda::finalize(self, trda::forward(self, h_n, v_n, length_m))
    }

    /// Inverse for a given platform-end tension `τ` (N, ≥ 0) and end point `(x_m ≥ 0, z_m)`:
    /// `H, V, L0`. Massless models: closed form along the chord. Heavy models: TRDA on
    /// thesis eq. 4.38 (plus Irvine's elastic terms), cold-started from the parabolic
    /// approximation (or from the exact inextensible catenary for very slack cables);
    /// vertical cables (`x_m = 0`) in closed form. The taut root (the shorter `L0`); see
    /// [`CableSolver::solve_tension_branch`] for the slack one.
    ///
    /// `τ = 0` (SPEC §7.1): a massless cable is slack with a length, `L0 = L_s`, `H = V = 0`
    /// ([`CableStatus::Converged`]); a heavy one is [`CableStatus::Infeasible`]
    /// ([`ZERO_TENSION_REASON`], [`CableSolver::holds_zero_tension`]).
    pub fn solve_tension(&self, x_m: f64, z_m: f64, tension_n: f64) -> CableSolution {
        trda::finalize(
            self,
            trda::solve_tension(self, x_m, z_m, tension_n, trda::Start::Cold),
        )
    }

    /// [`CableSolver::solve_tension`] warm-started from `guess` (its force rescaled to the new
    /// tension); falls back to the cold start if the warm start does not converge. Along a
    /// trajectory prefer [`CableSolver::solve_tension_next`], whose prediction is better.
    pub fn solve_tension_warm(
        &self,
        x_m: f64,
        z_m: f64,
        tension_n: f64,
        guess: &CableState,
    ) -> CableSolution {
        trda::finalize(
            self,
            trda::solve_tension(self, x_m, z_m, tension_n, trda::Start::State(guess)),
        )
    }

    /// [`CableSolver::solve_tension`] for the next node of a trajectory, predicted from the
    /// `previous` node's solution: the physical guess at the new inputs corrected by the
    /// previous node's defect (its solution minus its physical guess). Along a 126-node
    /// circle this lands within ~1e-7 (relative) of the answer, so one or two Newton steps
    /// converge. Falls back to the cold start if this does not converge.
    pub fn solve_tension_next(
        &self,
        x_m: f64,
        z_m: f64,
        tension_n: f64,
        previous: &CableSolution,
    ) -> CableSolution {
        trda::finalize(
            self,
            trda::solve_tension(self, x_m, z_m, tension_n, trda::Start::Previous(previous)),
        )
    }

    /// Inverse for a given unstrained length `L0` (m, > 0) and end point: `H, V` (and so
    /// the tension). Needed by forward kinematics and simulation.
    pub fn solve_length(&self, x_m: f64, z_m: f64, length_m: f64) -> CableSolution {
        trda::finalize(
            self,
            trda::solve_length(self, x_m, z_m, length_m, trda::Start::Cold),
        )
    }

    /// [`CableSolver::solve_length`] warm-started from `guess` (its `h_n`, `v_n`); falls back
    /// to the cold start if the warm start does not converge.
    pub fn solve_length_warm(
        &self,
        x_m: f64,
        z_m: f64,
        length_m: f64,
        guess: &CableState,
    ) -> CableSolution {
        trda::finalize(
            self,
            trda::solve_length(self, x_m, z_m, length_m, trda::Start::State(guess)),
        )
    }

    /// [`CableSolver::solve_length`] for the next node of a trajectory or the next Newton
    /// iterate of a robot-level solve, predicted to first order from the `previous`
    /// solution: `(H, V) + E_HV⁻¹ (Δe − E_L ΔL0)`, `E` the end-point Jacobian there. Falls
    /// back to the cold start if this does not converge.
    pub fn solve_length_next(
        &self,
        x_m: f64,
        z_m: f64,
        length_m: f64,
        previous: &CableSolution,
    ) -> CableSolution {
        trda::finalize(
            self,
            trda::solve_length(self, x_m, z_m, length_m, trda::Start::Previous(previous)),
        )
    }

    /// The end forces of [`CableSolver::solve_length_warm`] (of [`CableSolver::solve_length`]
    /// without `guess`), for time integration: from a nearby `guess` (the previous step's)
    /// a heavy cable takes plain Newton steps on the same equations to the same tolerance,
    /// skipping the trust region and the sag quantities; anything else (massless or vertical
    /// cables, a guess that does not converge, bad input) goes through the full solve.
    /// Start from [`CableEndForces::predict`] of the previous solve for the fewest steps.
    /// `Err` with the full solve's status where it did not converge (e.g.
    /// [`CableStatus::Slack`]).
    pub fn solve_length_forces(
        &self,
        x_m: f64,
        z_m: f64,
        length_m: f64,
        guess: Option<&CableState>,
    ) -> Result<CableEndForces, CableStatus> {
        if let Some(f) = guess.and_then(|g| trda::length_newton(self, x_m, z_m, length_m, g)) {
            return Ok(f);
        }
        let sol = match guess {
            Some(g) => self.solve_length_warm(x_m, z_m, length_m, g),
            None => self.solve_length(x_m, z_m, length_m),
        };
        if sol.status.is_converged() {
            let (w, c) = self.model.effective(&self.params);
            let end_jacobian = if w > 0.0 {
                elastic_catenary::end_point_jacobian(sol.h_n, sol.v_n, length_m, w, c).1
            } else {
                Matrix2x3::from_element(f64::NAN)
            };
            Ok(CableEndForces {
                h_n: sol.h_n,
                v_n: sol.v_n,
                tension_n: sol.tension_n,
                tension_anchor_n: sol.tension_anchor_n,
                end_m: (x_m, z_m, length_m),
                end_jacobian,
            })
        } else {
            Err(sol.status)
        }
    }

    /// The state a cold given-tension solve of a heavy cable starts from (see
    /// [`CableSolver::solve_tension`]), for robot-level Newton methods that carry the cable
    /// unknowns themselves.
    pub(crate) fn cold_start_state(&self, x_m: f64, z_m: f64, tension_n: f64) -> CableState {
        trda::cold_start_state(self, x_m, z_m, tension_n)
    }

    /// The solution at a known heavy-cable state `st` ending at `(x_m, z_m)`, given the
    /// integrals `it` at `st` ([`elastic_catenary`]'s) and the scaled residual the caller
    /// solved the end point to: every SPEC §1 quantity, status converged (invalid input if
    /// not finite or the residual exceeds the tolerance, as for every solve).
    #[inline]
    pub(crate) fn solution_from(
        &self,
        st: CableState,
        it: &elastic_catenary::Integrals,
        (x_m, z_m): (f64, f64),
        residual: f64,
        iterations: usize,
    ) -> CableSolution {
        let status = CableStatus::Converged;
        let sol = trda::heavy_solution_from(self, status, st, it, x_m, z_m, residual, iterations);
        trda::finalize(self, sol)
    }

    /// Fills `out` with points `(x, z)` of the cable curve in the cable plane, equally spaced
    /// in unstrained arc length from the anchor (`out[0] = (0, 0)`) to the platform end.
    pub fn sample_curve(&self, h_n: f64, v_n: f64, length_m: f64, out: &mut [Vector2<f64>]) {
        let (w, c) = self.model.effective(&self.params);
        elastic_catenary::sample_curve(h_n, v_n, length_m, w, c, out);
    }

    /// `n` points of the cable curve (see [`CableSolver::sample_curve`]).
    pub fn curve_points(&self, h_n: f64, v_n: f64, length_m: f64, n: usize) -> Vec<Vector2<f64>> {
        let mut out = vec![Vector2::zeros(); n];
        self.sample_curve(h_n, v_n, length_m, &mut out);
        out
    }
}

/// Whether every entry is finite, by `Σ 0·x == 0` (a finite `x` gives ±0, an infinite or
/// NaN one NaN): one multiply and add per entry and a single branch, where
/// `iter().all(is_finite)` branches per entry.
#[inline(always)]
pub(crate) fn all_finite<const N: usize>(xs: [f64; N]) -> bool {
    all_finite_slice(&xs)
}

/// [`all_finite`] of a slice.
#[inline(always)]
pub(crate) fn all_finite_slice(xs: &[f64]) -> bool {
    xs.iter().fold(0.0, |s, x| s + 0.0 * x) == 0.0
}

/// `acc.max(x)` for an accumulator that is not NaN (a running maximum from a number): a
/// NaN `x` leaves it, as `f64::max` does, without `f64::max`'s handling of a NaN `acc`.
#[inline(always)]
pub(crate) fn max_into(acc: f64, x: f64) -> f64 {
    if x > acc {
        x
    } else {
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::{all_finite, all_finite_slice, max_into};

    #[test]
    fn all_finite_is_every_entry_finite() {
        let values = [
            0.0,
            -0.0,
            1.0,
            -3.5e300,
            1e-310,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
        ];
        for &a in &values {
            for &b in &values {
                for &c in &values {
                    let each = a.is_finite() && b.is_finite() && c.is_finite();
                    assert_eq!(all_finite([a, b, c]), each, "{a} {b} {c}");
                    assert_eq!(all_finite_slice(&[a, b, c]), each);
                }
            }
        }
        assert!(all_finite([f64::MAX, f64::MAX]) && all_finite_slice(&[]));
        assert!(!all_finite([f64::NEG_INFINITY]));
    }

    #[test]
    fn max_into_is_f64_max_from_a_number() {
        let values = [0.0, -0.0, 2.0, -1.0, 1e300, f64::INFINITY, f64::NAN];
        for acc in [0.0, 1.0, -5.0, 1e300] {
            for &x in &values {
                assert_eq!(max_into(acc, x), acc.max(x), "{acc} {x}");
            }
        }
    }
}
