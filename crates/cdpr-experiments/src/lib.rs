#![warn(missing_docs)]
//! The thesis' reference scenarios (SPEC §5) as data: each scenario computes tables (one row
//! per trajectory node), figure data (series to plot) and a short text with the measured
//! numbers. Rendering (CSV, pictures, Markdown/HTML report) is the caller's job — the library
//! never prints or draws.

mod accuracy;
mod calibration;
mod circles;
mod data;
mod pulleys;
pub mod sensitivity;
mod sensitivity_report;
mod stiffness;
mod workspace;

use std::path::Path;
use std::sync::Arc;

use cdpr::surrogate::SagPredictor;

pub use circles::{circle_poses, CircleSpec, FIG4_21, FIG4_27, LARGE16};
pub use data::{Column, Figure, HeatMap, Section, Series, Table};
pub use workspace::{WorkspaceSpec, LARGE16_WORKSPACE, THO8_WORKSPACE};

use cdpr::ModelError;

cdpr::named_enum! {
    /// The scenarios of SPEC §5.
    pub enum Scenario: "scenario" {
        /// tho8, circle Ø 2 m at (0, 0, 1), 126 nodes: sag per cable, TRDA vs CSPA, DSA tensions.
        Fig421 = "fig4-21",
        /// tho8, circle Ø 1.6 m at (0, 0, 1), 126 nodes: TRDA vs CSPA vs ICSPA, QPA tensions.
        Fig427 = "fig4-27",
        /// large16, circle Ø 5 m at (0, 0, 2) tilted 5° about x, 126 nodes: ICSPA vs TRDA.
        Large16Circle = "large16-circle",
        /// Table 4.8 made quantitative: time per pose, continuity, RMSE/max error per method.
        Table48 = "table4-8",
        /// Position error with and without sag compensation (tho8 and large16, circle and line).
        Accuracy = "accuracy",
        /// tho8 and large16, z-slices: WFW with straight vs sagging cables, DSA vs QPA.
        Workspace = "workspace",
        /// Sensitivity study: which factor (cable, payload, tensions, frame size) drives sag and
        /// position error.
        Sensitivity = "sensitivity",
        /// Guiding pulleys: position error when the controller ignores the pulleys, models
        /// them without sag, or models both (large16 and tho8 with pulleys).
        Pulleys = "pulleys",
        /// tho8 and large16, x–y slices: stiffness and lowest natural frequency, straight
        /// elastic vs sagging cables, deflection under the thesis's 800 N load (SPEC §7.5).
        Stiffness = "stiffness",
        /// tho8 and large16 as built, measured with noise: held-out position error of the
        /// nominal model, a straight-cable calibration and the sag-aware calibration.
        Calibration = "calibration",
    }
}

/// The shipped surrogate models the scenarios compare with TRDA (`None`: not found; the
/// sections then say so).
#[derive(Debug, Clone, Default)]
pub struct Models {
    /// `icspa.json`.
    pub icspa: Option<Arc<SagPredictor>>,
    /// `cspa-tho8-dsa.json`.
    pub cspa_dsa: Option<Arc<SagPredictor>>,
    /// `cspa-tho8-qpa.json`.
    pub cspa_qpa: Option<Arc<SagPredictor>>,
    /// Files that were looked for and not loaded, with the reason.
    pub missing: Vec<String>,
}

impl Models {
    /// Loads the shipped models from `dir` (e.g. `models/`).
    pub fn load(dir: &Path) -> Models {
        let mut models = Models::default();
        let mut get = |file: &str| match SagPredictor::load(dir.join(file)) {
            Ok(m) => Some(Arc::new(m)),
            Err(e) => {
                models
                    .missing
                    .push(format!("{}: {e}", dir.join(file).display()));
                None
            }
        };
        let icspa = get("icspa.json");
        let cspa_dsa = get("cspa-tho8-dsa.json");
        let cspa_qpa = get("cspa-tho8-qpa.json");
        models.icspa = icspa;
        models.cspa_dsa = cspa_dsa;
        models.cspa_qpa = cspa_qpa;
        models
    }
}

/// Runs one scenario with the surrogate `models`. `progress` receives the completed
/// fraction in `[0, 1]`.
pub fn run(
    scenario: Scenario,
    models: &Models,
    progress: &mut dyn FnMut(f64),
) -> Result<Section, ModelError> {
    let mut section = match scenario {
        Scenario::Fig421 => circles::fig4_21(models, progress),
        Scenario::Fig427 => circles::fig4_27(models, progress),
        Scenario::Large16Circle => circles::large16_circle(models, progress),
        Scenario::Table48 => circles::table4_8(models, progress),
        Scenario::Accuracy => accuracy::accuracy(models.icspa.clone(), progress),
        Scenario::Workspace => workspace::workspace(progress),
        Scenario::Sensitivity => sensitivity_report::sensitivity(progress),
        Scenario::Pulleys => pulleys::pulleys(progress),
        Scenario::Stiffness => stiffness::stiffness(progress),
        Scenario::Calibration => calibration::calibration(progress),
    }?;
    let uses_models = !matches!(
        scenario,
        Scenario::Accuracy
            | Scenario::Workspace
            | Scenario::Sensitivity
            | Scenario::Pulleys
            | Scenario::Stiffness
            | Scenario::Calibration
    );
    if !models.missing.is_empty() && uses_models {
        section.text.push_str(&format!(
            "\nSurrogate models not available for this run (their comparisons are left out): {}\n",
            models.missing.join("; ")
        ));
    }
    Ok(section)
}
