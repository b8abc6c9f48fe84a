//! What the pipeline reports for one pose: the `ik` JSON object of SPEC §4.

use serde::Serialize;

use super::PipelineSettings;
use crate::sag::Coupling;
use crate::tension::TensionMethod;

crate::named_enum! {
    /// Per-pose outcome.
    pub enum IkStatus: "status", success = Ok {
        /// Tensions within bounds, cable lengths computed.
        Ok = "ok",
        /// No tension distribution within bounds (or the cable model cannot hold the pose).
        Infeasible = "infeasible",
        /// The pose (or row) is invalid.
        Error = "error",
    }
}

/// One cable's joint command and sag quantities (SPEC §1 table; also the JSON keys). Over a
/// guide pulley (SPEC §7.3) `chord_m` is the free span from the tangent point, `length_m` the
/// whole unstrained length from the entry point, `arc_length_m = chord_m + wrap_m +
/// sag_correction_m` the whole strained length, and `wrap_m` the arc on the pulley.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CableReport {
    /// Cable index.
    pub index: usize,
    /// Straight distance anchor (or tangent point) → platform point, m.
    pub chord_m: f64,
    /// The joint command: the unstrained length the winch pays out, minus the cable's
    /// `length_offset_m` (so `elongation_m` = arc − command − offset), m.
    pub length_m: f64,
    /// Strained arc length, m.
    pub arc_length_m: f64,
    /// `arc_length − chord`, m.
    pub sag_correction_m: f64,
    /// `arc_length − length`, m.
    pub elongation_m: f64,
    /// Largest distance between cable curve and chord, m.
    pub max_deflection_m: f64,
    /// Tension at the platform end, N.
    pub tension_n: f64,
    /// Tension at the anchor end, N.
    pub tension_anchor_n: f64,
    /// Arc wrapped on the cable's pulley `r β`, m: present for every cable of a robot with
    /// pulleys (0 for a cable without one), absent otherwise (so output without pulleys is
    /// unchanged).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wrap_m: Option<f64>,
}

impl CableReport {
    /// The names of the numbers of [`CableReport::values`] (the JSON keys after `index`).
    pub const FIELDS: [&'static str; 8] = [
        "chord_m",
        "length_m",
        "arc_length_m",
        "sag_correction_m",
        "elongation_m",
        "max_deflection_m",
        "tension_n",
        "tension_anchor_n",
    ];

    /// The numbers, in the order of [`CableReport::FIELDS`].
    pub fn values(&self) -> [f64; 8] {
        [
            self.chord_m,
            self.length_m,
            self.arc_length_m,
            self.sag_correction_m,
            self.elongation_m,
            self.max_deflection_m,
            self.tension_n,
            self.tension_anchor_n,
        ]
    }
}

/// One pose's result, serialised as the `ik` JSON object of SPEC §4.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IkReport {
    /// The pose as given.
    pub pose: [f64; 6],
    /// `ok`, `infeasible` or `error`.
    pub status: IkStatus,
    /// Why the status is not `ok`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// The tension method (serialised as `dsa`, `qpa`, `cf`, `icf`).
    pub tension_method: TensionMethod,
    /// Cable model name.
    pub cable_model: &'static str,
    /// The coupling actually used (`decoupled` for massless cables and surrogates).
    pub coupling: Coupling,
    /// `‖A τ + w‖` with the model's end forces, N.
    pub equilibrium_residual: f64,
    /// Tension solver iterations.
    pub iterations: usize,
    /// With a surrogate: whether every cable's input was in the surrogate's training domain
    /// (predictions outside it are still made, and flagged here). Absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub in_domain: Option<bool>,
    /// One entry per cable (empty on `error`).
    pub cables: Vec<CableReport>,
    /// The robot has guide pulleys: the cables carry `wrap_m` (and CSV has its column). Set
    /// by the pipeline; a report made with [`IkReport::error`] must be told.
    #[serde(skip)]
    pub pulleys: bool,
}

impl IkReport {
    /// A report for a row that could not be used at all.
    pub fn error(pose: [f64; 6], settings: &PipelineSettings, message: String) -> IkReport {
        IkReport {
            pose,
            status: IkStatus::Error,
            message: Some(message),
            tension_method: settings.tension.method,
            cable_model: settings.cable_name(),
            coupling: settings.effective_coupling(),
            equilibrium_residual: f64::NAN,
            iterations: 0,
            in_domain: None,
            cables: Vec::new(),
            pulleys: false,
        }
    }
}
