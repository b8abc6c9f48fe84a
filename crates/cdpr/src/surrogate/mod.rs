//! ANFIS sag surrogates (SPEC §3.6, thesis §4.4): ground-truth data sets from TRDA, the
//! robot-independent ICSPA (plain and physics-scaled) and the per-robot CSPA, their model
//! files, and accuracy metrics.
//!
//! A [`SagPredictor`] replaces the per-cable TRDA solve of the decoupled inverse kinematics
//! (`crate::pipeline::PipelineSettings::surrogate`): it predicts each cable's `sag_correction_m = arc − chord` of
//! the inextensible catenary (thesis eq. 4.38, the ground truth of every data set here), and
//! the joint command becomes `length_m = chord + predicted sag`.
//!
//! ## Model file
//! A JSON document wrapping the ANFIS model(s) of the `anfis` crate:
//! ```text
//! { "format": "cdpr-sag-surrogate", "version": 1, "kind": "icspa" | "icspa-scaled" | "cspa",
//!   "ground_truth": "catenary",
//!   "icspa": { "domain": {…} },                                   (ICSPA kinds)
//!   "cspa": { "robot": "tho8", "tension_method": "qpa", "tension_reference": "min",
//!             "pose_box": [[lo, hi] × 6] },                          (CSPA)
//!   "models": [ <anfis model>, … ] }                   (1 for ICSPA, one per cable for CSPA)
//! ```
//! Loading validates everything and fails with a [`SurrogateError`] naming the problem.

pub mod cspa;
pub mod dataset;
pub mod icspa;
pub mod metrics;
mod sag_model;
pub mod sampling;
pub mod scaled;

pub use cspa::{CspaModel, CspaSample, PoseBox};
pub use dataset::{
    cspa_dataset, icspa_dataset, CspaDatasetSettings, Generated, IcspaDatasetSettings,
};
pub use icspa::{IcspaDomain, IcspaKind, IcspaModel, IcspaSample};
pub use metrics::Metrics;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::tension::{TensionMethod, TensionSettings};

/// Value of the `format` field of a surrogate file.
pub const FORMAT: &str = "cdpr-sag-surrogate";
/// Current surrogate file version.
pub const VERSION: u32 = 1;

/// Errors of the surrogate module: malformed data or model files, and training failures.
#[derive(Debug, thiserror::Error)]
pub enum SurrogateError {
    /// The ANFIS layer rejected the data, settings or model.
    #[error("ANFIS: {0}")]
    Anfis(#[from] anfis::AnfisError),
    /// The model file is valid JSON but not a valid surrogate.
    #[error("invalid surrogate model: {0}")]
    InvalidModel(String),
    /// The file is not valid JSON of the expected shape.
    #[error("bad surrogate JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// Reading or writing a file failed.
    #[error("{file}: {reason}")]
    Io {
        /// File name.
        file: String,
        /// Operating-system reason.
        reason: String,
    },
    /// No samples to train on.
    #[error("no training samples")]
    EmptyData,
    /// Samples of inconsistent shape.
    #[error("invalid training data: {0}")]
    InvalidData(String),
}

/// One predicted sag correction with its domain flag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagPrediction {
    /// Predicted `arc_length − chord`, m (≥ 0; NaN only for non-finite inputs).
    pub sag_correction_m: f64,
    /// Whether the input lies in the model's training domain. Out-of-domain predictions are
    /// still computed but must be flagged by the caller.
    pub in_domain: bool,
}

/// A trained sag surrogate: what `--cable icspa:FILE|cspa:FILE` loads.
#[derive(Debug, Clone, PartialEq)]
pub enum SagPredictor {
    /// Robot-independent single-cable predictor (plain or scaled target).
    Icspa(Box<IcspaModel>),
    /// Per-robot pose predictor.
    Cspa(CspaModel),
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct IcspaInfo {
    domain: IcspaDomain,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CspaInfo {
    robot: String,
    tension_method: String,
    tension_reference: cspa::ReferenceFile,
    pose_box: PoseBox,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SurrogateFile {
    format: String,
    version: u32,
    kind: String,
    ground_truth: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    icspa: Option<IcspaInfo>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cspa: Option<CspaInfo>,
    models: Vec<serde_json::Value>,
}

fn invalid(msg: impl Into<String>) -> SurrogateError {
    SurrogateError::InvalidModel(msg.into())
}

impl SagPredictor {
    /// `icspa`, `icspa-scaled` or `cspa`.
    pub fn name(&self) -> &'static str {
        match self {
            SagPredictor::Icspa(m) => m.kind.name(),
            SagPredictor::Cspa(_) => "cspa",
        }
    }

    /// A scratch buffer for predictions with this model.
    pub fn scratch(&self) -> anfis::Scratch {
        match self {
            SagPredictor::Icspa(m) => m.anfis.scratch(),
            SagPredictor::Cspa(m) => m.models[0].scratch(),
        }
    }

    /// The model as pretty-printed JSON (byte-identical for equal models).
    pub fn to_json(&self) -> Result<String, SurrogateError> {
        let value = |a: &anfis::Anfis| -> Result<serde_json::Value, SurrogateError> {
            Ok(serde_json::from_str(&a.to_json()?)?)
        };
        let file = match self {
            SagPredictor::Icspa(m) => SurrogateFile {
                format: FORMAT.into(),
                version: VERSION,
                kind: m.kind.name().into(),
                ground_truth: "catenary".into(),
                icspa: Some(IcspaInfo { domain: m.domain }),
                cspa: None,
                models: vec![value(&m.anfis)?],
            },
            SagPredictor::Cspa(m) => SurrogateFile {
                format: FORMAT.into(),
                version: VERSION,
                kind: "cspa".into(),
                ground_truth: "catenary".into(),
                icspa: None,
                cspa: Some(CspaInfo {
                    robot: m.robot.clone(),
                    tension_method: m.tension.method.name().into(),
                    tension_reference: (&m.tension.reference).into(),
                    pose_box: m.pose_box,
                }),
                models: m.models.iter().map(value).collect::<Result<_, _>>()?,
            },
        };
        let mut s = serde_json::to_string_pretty(&file)?;
        s.push('\n');
        Ok(s)
    }

    /// A model from JSON written by [`Self::to_json`], fully validated.
    pub fn from_json(text: &str) -> Result<Self, SurrogateError> {
        let f: SurrogateFile = serde_json::from_str(text)?;
        if f.format != FORMAT {
            return Err(invalid(format!(
                "`format` is `{}`, expected `{FORMAT}`",
                f.format
            )));
        }
        if f.version != VERSION {
            return Err(invalid(format!(
                "unsupported version {} (expected {VERSION})",
                f.version
            )));
        }
        if f.ground_truth != "catenary" {
            return Err(invalid(format!(
                "unsupported ground truth `{}` (expected catenary)",
                f.ground_truth
            )));
        }
        let models = f
            .models
            .iter()
            .enumerate()
            .map(|(i, v)| {
                anfis::Anfis::from_json(&v.to_string())
                    .map_err(|e| invalid(format!("models[{i}]: {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        match f.kind.as_str() {
            "icspa" | "icspa-scaled" => {
                let kind = if f.kind == "icspa" {
                    IcspaKind::Plain
                } else {
                    IcspaKind::Scaled
                };
                let info = f
                    .icspa
                    .ok_or_else(|| invalid(format!("kind {} needs an `icspa` section", f.kind)))?;
                if f.cspa.is_some() {
                    return Err(invalid("an ICSPA model must not have a `cspa` section"));
                }
                let [anfis]: [anfis::Anfis; 1] = models.try_into().map_err(|m: Vec<_>| {
                    invalid(format!("ICSPA needs exactly 1 model, found {}", m.len()))
                })?;
                let model = IcspaModel::new(kind, info.domain, anfis)?;
                Ok(SagPredictor::Icspa(Box::new(model)))
            }
            "cspa" => {
                let info = f
                    .cspa
                    .ok_or_else(|| invalid("kind cspa needs a `cspa` section"))?;
                if f.icspa.is_some() {
                    return Err(invalid("a CSPA model must not have an `icspa` section"));
                }
                let method = info
                    .tension_method
                    .parse::<TensionMethod>()
                    .ok()
                    .ok_or_else(|| {
                        invalid(format!("unknown tension method `{}`", info.tension_method))
                    })?;
                let tension = TensionSettings {
                    method,
                    reference: (&info.tension_reference).into(),
                };
                Ok(SagPredictor::Cspa(CspaModel::new(
                    info.robot,
                    tension,
                    info.pose_box,
                    models,
                )?))
            }
            k => Err(invalid(format!(
                "unknown kind `{k}` (expected icspa, icspa-scaled or cspa)"
            ))),
        }
    }

    /// Writes the model file.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), SurrogateError> {
        let path = path.as_ref();
        std::fs::write(path, self.to_json()?).map_err(|e| SurrogateError::Io {
            file: path.display().to_string(),
            reason: e.to_string(),
        })
    }

    /// Reads and validates a model file; errors name the file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SurrogateError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SurrogateError::Io {
            file: file.clone(),
            reason: format!("cannot read: {e}"),
        })?;
        Self::from_json(&text).map_err(|e| SurrogateError::Io {
            file,
            reason: e.to_string(),
        })
    }
}
