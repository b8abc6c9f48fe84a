//! CSPA: the robot- and tension-method-specific sag predictor (thesis §4.4): the pose
//! `(x, y, z, rx, ry, rz)` → the TRDA sag correction of every cable, one MISO ANFIS per
//! cable, trained over a pose box.
//!
//! **Out-of-domain policy** (as for ICSPA): a prediction is always computed; `in_domain` is
//! `true` only for poses inside the stored [`PoseBox`].

use anfis::{Anfis, Dataset, EpochReport, Scratch, TrainSettings, Variable};
use serde::{Deserialize, Serialize};

use super::{SagPrediction, SurrogateError};
use crate::tension::{TensionMethod, TensionReference, TensionSettings};

/// Names of the pose components (ANFIS input names of a CSPA model).
pub const POSE_NAMES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// An axis-aligned box of poses: `[lo, hi]` per component (m, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct PoseBox(pub [(f64, f64); 6]);

impl Default for PoseBox {
    /// The SPEC §3.6 box for `tho8`: `x, y ∈ [−1.2, 1.2]` m, `z ∈ [0.6, 1.6]` m,
    /// `rx, ry, rz ∈ [−0.06, 0.06]` rad.
    fn default() -> Self {
        let r = (-0.06, 0.06);
        PoseBox([(-1.2, 1.2), (-1.2, 1.2), (0.6, 1.6), r, r, r])
    }
}

impl PoseBox {
    /// The pose at unit-cube coordinates `u` (six values in `[0, 1]`).
    pub fn point(&self, u: &[f64]) -> [f64; 6] {
        let mut p = [0.0; 6];
        for (k, v) in p.iter_mut().enumerate() {
            let (lo, hi) = self.0[k];
            *v = super::sampling::scale(u[k], lo, hi);
        }
        p
    }

    /// Whether `pose` is inside the box (bounds inclusive, 1e-9 relative slack).
    pub fn contains(&self, pose: &[f64; 6]) -> bool {
        pose.iter().zip(&self.0).all(|(&v, &(lo, hi))| {
            let tol = 1e-9 * lo.abs().max(hi.abs()).max(1e-300);
            v >= lo - tol && v <= hi + tol
        })
    }

    /// Finite, ordered bounds.
    pub fn validate(&self) -> Result<(), SurrogateError> {
        if self
            .0
            .iter()
            .all(|&(lo, hi)| lo.is_finite() && hi.is_finite() && lo <= hi)
        {
            Ok(())
        } else {
            Err(SurrogateError::InvalidModel(
                "pose box: every bound must be finite with lo <= hi".into(),
            ))
        }
    }
}

/// `τ_ref` as written in a model file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReferenceFile {
    /// `τ_ref = τ_min`.
    Min,
    /// `τ_ref = (τ_min + τ_max)/2`.
    Mid,
    /// A given vector, N.
    Given(Vec<f64>),
}

impl From<&TensionReference> for ReferenceFile {
    fn from(r: &TensionReference) -> Self {
        match r {
            TensionReference::Min => ReferenceFile::Min,
            TensionReference::Mid => ReferenceFile::Mid,
            TensionReference::Given(v) => ReferenceFile::Given(v.clone()),
        }
    }
}

impl From<&ReferenceFile> for TensionReference {
    fn from(r: &ReferenceFile) -> Self {
        match r {
            ReferenceFile::Min => TensionReference::Min,
            ReferenceFile::Mid => TensionReference::Mid,
            ReferenceFile::Given(v) => TensionReference::Given(v.clone()),
        }
    }
}

/// A trained CSPA: one ANFIS per cable.
#[derive(Debug, Clone, PartialEq)]
pub struct CspaModel {
    /// Name of the robot it was trained for.
    pub robot: String,
    /// Tension method (and `τ_ref`) of the training data.
    pub tension: TensionSettings,
    /// Pose box of the training data (drives `in_domain`).
    pub pose_box: PoseBox,
    /// `models[i]`: pose → `sag_correction_m` of cable `i`.
    pub models: Vec<Anfis>,
}

impl CspaModel {
    /// Assembles a model, checking every ANFIS has the six pose inputs.
    pub fn new(
        robot: String,
        tension: TensionSettings,
        pose_box: PoseBox,
        models: Vec<Anfis>,
    ) -> Result<Self, SurrogateError> {
        pose_box.validate()?;
        if models.is_empty() {
            return Err(SurrogateError::InvalidModel(
                "CSPA model has no cable models".into(),
            ));
        }
        for (i, m) in models.iter().enumerate() {
            let names: Vec<&str> = m.inputs().iter().map(|v| v.name.as_str()).collect();
            if names != POSE_NAMES {
                return Err(SurrogateError::InvalidModel(format!(
                    "CSPA cable {i}: ANFIS inputs must be {POSE_NAMES:?}, found {names:?}"
                )));
            }
        }
        Ok(Self {
            robot,
            tension,
            pose_box,
            models,
        })
    }

    /// Number of cables.
    pub fn cable_count(&self) -> usize {
        self.models.len()
    }

    /// Predicts the sag correction of every cable at `pose` into `out` (length = cable
    /// count); returns whether the pose is in the training box. Allocation-free once
    /// `scratch` fits (all cable models share one layout).
    pub fn predict_into(&self, pose: &[f64; 6], scratch: &mut Scratch, out: &mut [f64]) -> bool {
        for (o, m) in out.iter_mut().zip(&self.models) {
            let y = m.predict_into(pose, scratch).unwrap_or(f64::NAN);
            *o = if y < 0.0 { 0.0 } else { y };
        }
        self.pose_box.contains(pose)
    }

    /// Predicts cable `i` at `pose`.
    pub fn predict_cable(&self, i: usize, pose: &[f64; 6], scratch: &mut Scratch) -> SagPrediction {
        let y = self
            .models
            .get(i)
            .and_then(|m| m.predict_into(pose, scratch).ok())
            .unwrap_or(f64::NAN);
        SagPrediction {
            sag_correction_m: if y < 0.0 { 0.0 } else { y },
            in_domain: self.pose_box.contains(pose),
        }
    }

    /// Trains one ANFIS per cable on `samples` (from [`super::dataset::cspa_dataset`]);
    /// `progress(cable, report)` is called after every epoch of every cable.
    pub fn train(
        robot: &str,
        tension: &TensionSettings,
        pose_box: PoseBox,
        samples: &[CspaSample],
        settings: &TrainSettings,
        mut progress: impl FnMut(usize, &EpochReport),
    ) -> Result<Self, SurrogateError> {
        let first = samples.first().ok_or(SurrogateError::EmptyData)?;
        let m = first.sag_correction_m.len();
        if let Some(bad) = samples.iter().find(|s| s.sag_correction_m.len() != m) {
            return Err(SurrogateError::InvalidData(format!(
                "every sample needs {m} sag values, found {}",
                bad.sag_correction_m.len()
            )));
        }
        let inputs: Vec<f64> = samples.iter().flat_map(|s| s.pose).collect();
        let vars: Vec<Variable> = POSE_NAMES
            .iter()
            .zip(["m", "m", "m", "rad", "rad", "rad"])
            .map(|(n, u)| Variable::new(*n, u))
            .collect();
        let mut models = Vec::with_capacity(m);
        for i in 0..m {
            let targets = samples.iter().map(|s| s.sag_correction_m[i]).collect();
            let data = Dataset::new(6, inputs.clone(), targets)?.with_variables(
                vars.clone(),
                Variable::new(format!("sag_correction_m_{i}"), "m"),
            )?;
            models.push(anfis::train_with_progress(&data, settings, |r| {
                progress(i, r)
            })?);
        }
        Self::new(robot.to_string(), tension.clone(), pose_box, models)
    }

    /// The tension method.
    pub fn tension_method(&self) -> TensionMethod {
        self.tension.method
    }
}

/// One CSPA sample: a pose and the TRDA sag correction of every cable.
#[derive(Debug, Clone, PartialEq)]
pub struct CspaSample {
    /// `x, y, z, rx, ry, rz` (m, rad).
    pub pose: [f64; 6],
    /// `sag_correction_m` per cable, m.
    pub sag_correction_m: Vec<f64>,
}
