//! ICSPA: the robot-independent sag predictor (thesis §4.4). Inputs: chord, vertical offset,
//! platform-end tension and steel diameter; output: the TRDA sag correction `ΔL`.
//!
//! The fuzzy model does not see the four raw inputs: they are mapped to the two
//! dimensionless groups that determine an inextensible catenary exactly (see
//! [`super::scaled`]), `λ = w·L_s/τ` and the slope `s = z_m/L_s`, and the target is made
//! dimensionless too:
//!
//! | kind | ANFIS inputs | ANFIS target | prediction |
//! |---|---|---|---|
//! | [`IcspaKind::Plain`] (`icspa`) | `λ`, `s` | `ΔL / L_s` | `L_s · ŷ` |
//! | [`IcspaKind::Scaled`] (`icspa-scaled`) | `λ`, `s` | `ΔL / ΔL_par` | `ΔL_par · ŷ` |
//!
//! with `ΔL_par = w² L_s³ cos²θ / 24τ²`. Because only `w` enters, a cable of any material is
//! predicted exactly as well through its steel-equivalent diameter
//! ([`IcspaModel::predict_weight`]).
//!
//! **Out-of-domain policy.** A prediction is always computed (the ANFIS output is a smooth
//! function everywhere), and `in_domain` says whether the input lies in the domain the model
//! was trained on ([`IcspaDomain`], stored in the model file). Callers flag or reject
//! out-of-domain rows; nothing is clamped or silently extrapolated without the flag.

use anfis::{Anfis, Dataset, EpochReport, Scratch, TrainSettings, Variable};
use serde::{Deserialize, Serialize};

use super::scaled::{lambda, parabolic_sag_m, steel_equivalent_diameter_m, steel_weight_per_m_n};
use super::{SagPrediction, SurrogateError};

/// Relative tolerance on the domain bounds (rounding in CSV round trips).
const DOMAIN_TOL: f64 = 1e-9;
/// Samples with `cos θ` below this are left out of `icspa-scaled` training: the ratio
/// `ΔL/ΔL_par` is 0/0 for a vertical cable.
const MIN_COS_SCALED: f64 = 1e-3;

/// The ICSPA domain (SPEC §3.6); every range inclusive.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IcspaDomain {
    /// Chord range, m. Default `[0.5, 20]`.
    pub chord_m: (f64, f64),
    /// Range of `vertical/chord`. Default `[−1, 1]` (every direction).
    pub slope: (f64, f64),
    /// Platform-end tension range, N. Default `[50, 1000]`.
    pub tension_n: (f64, f64),
    /// Steel diameter range, m. Default `[0.002, 0.008]`.
    pub diameter_m: (f64, f64),
    /// Largest `w·chord/τ`. Default 0.2 (taut cables, as in the thesis).
    pub lambda_max: f64,
}

impl Default for IcspaDomain {
    fn default() -> Self {
        Self {
            chord_m: (0.5, 20.0),
            slope: (-1.0, 1.0),
            tension_n: (50.0, 1000.0),
            diameter_m: (0.002, 0.008),
            lambda_max: 0.2,
        }
    }
}

fn within(v: f64, (lo, hi): (f64, f64)) -> bool {
    let tol = DOMAIN_TOL * lo.abs().max(hi.abs()).max(1e-300);
    v >= lo - tol && v <= hi + tol
}

impl IcspaDomain {
    /// Whether `(chord, vertical, tension, diameter)` lies in the domain.
    pub fn contains(&self, chord_m: f64, vertical_m: f64, tension_n: f64, diameter_m: f64) -> bool {
        let all_finite = [chord_m, vertical_m, tension_n, diameter_m]
            .iter()
            .all(|v| v.is_finite());
        all_finite
            && chord_m > 0.0
            && tension_n > 0.0
            && within(chord_m, self.chord_m)
            && within(vertical_m / chord_m, self.slope)
            && within(tension_n, self.tension_n)
            && within(diameter_m, self.diameter_m)
            && lambda(steel_weight_per_m_n(diameter_m), chord_m, tension_n)
                <= self.lambda_max * (1.0 + DOMAIN_TOL)
    }

    /// Checks the ranges (finite, ordered, positive where physical).
    pub fn validate(&self) -> Result<(), SurrogateError> {
        let ok = |(lo, hi): (f64, f64)| lo.is_finite() && hi.is_finite() && lo <= hi;
        let good = ok(self.chord_m)
            && ok(self.slope)
            && ok(self.tension_n)
            && ok(self.diameter_m)
            && self.chord_m.0 > 0.0
            && self.tension_n.0 > 0.0
            && self.diameter_m.0 > 0.0
            && self.slope.0 >= -1.0
            && self.slope.1 <= 1.0
            && self.lambda_max.is_finite()
            && self.lambda_max > 0.0;
        if good {
            Ok(())
        } else {
            Err(SurrogateError::InvalidModel(
                "ICSPA domain: ranges must be finite and ordered, chord/tension/diameter > 0, slope within [-1, 1], lambda_max > 0".into(),
            ))
        }
    }
}

crate::named_enum! {
    /// Which target the fuzzy model learns (see the module docs).
    pub enum IcspaKind: "surrogate kind" {
        /// `icspa`: target `ΔL / L_s`.
        Plain = "icspa",
        /// `icspa-scaled`: target `ΔL / ΔL_par`.
        Scaled = "icspa-scaled",
    }
}

impl IcspaKind {
    /// Name of the ANFIS target.
    fn target(self) -> Variable {
        match self {
            IcspaKind::Plain => Variable::new("sag_over_chord", ""),
            IcspaKind::Scaled => Variable::new("sag_over_parabolic_sag", ""),
        }
    }

    /// The divisor that makes `ΔL` the target (`L_s` or `ΔL_par`).
    fn scale(self, w: f64, chord: f64, horizontal: f64, tension: f64) -> f64 {
        match self {
            IcspaKind::Plain => chord,
            IcspaKind::Scaled => parabolic_sag_m(w, chord, horizontal, tension),
        }
    }
}

/// Names of the ANFIS inputs of an ICSPA model.
pub const ICSPA_FEATURES: [&str; 2] = ["lambda", "slope"];

/// A trained ICSPA (plain or scaled).
#[derive(Debug, Clone, PartialEq)]
pub struct IcspaModel {
    /// Which target.
    pub kind: IcspaKind,
    /// Domain the training data covered (drives `in_domain`).
    pub domain: IcspaDomain,
    /// The fuzzy model on `(λ, s)`.
    pub anfis: Anfis,
}

impl IcspaModel {
    /// Assembles a model, checking that the ANFIS has the ICSPA inputs.
    pub fn new(kind: IcspaKind, domain: IcspaDomain, anfis: Anfis) -> Result<Self, SurrogateError> {
        domain.validate()?;
        let names: Vec<&str> = anfis.inputs().iter().map(|v| v.name.as_str()).collect();
        if names != ICSPA_FEATURES {
            return Err(SurrogateError::InvalidModel(format!(
                "ICSPA model needs ANFIS inputs {ICSPA_FEATURES:?}, found {names:?}"
            )));
        }
        if anfis.output().name != kind.target().name {
            return Err(SurrogateError::InvalidModel(format!(
                "{} model needs ANFIS output `{}`, found `{}`",
                kind.name(),
                kind.target().name,
                anfis.output().name
            )));
        }
        Ok(Self {
            kind,
            domain,
            anfis,
        })
    }

    /// Predicts `ΔL` (m) of a steel cable of diameter `d` (m), with the domain flag.
    pub fn predict(
        &self,
        chord_m: f64,
        vertical_m: f64,
        tension_n: f64,
        diameter_m: f64,
        scratch: &mut Scratch,
    ) -> SagPrediction {
        let horizontal = super::scaled::horizontal_from(chord_m, vertical_m);
        self.predict_weight(
            chord_m,
            horizontal,
            vertical_m,
            tension_n,
            steel_weight_per_m_n(diameter_m),
            scratch,
        )
    }

    /// Predicts `ΔL` (m) of a cable of any material from its weight per metre `w` (N/m); the
    /// domain check uses its steel-equivalent diameter. Allocation-free once `scratch` fits.
    pub fn predict_weight(
        &self,
        chord_m: f64,
        horizontal_m: f64,
        vertical_m: f64,
        tension_n: f64,
        weight_per_m_n: f64,
        scratch: &mut Scratch,
    ) -> SagPrediction {
        let in_domain = self.domain.contains(
            chord_m,
            vertical_m,
            tension_n,
            steel_equivalent_diameter_m(weight_per_m_n),
        );
        let x = [
            lambda(weight_per_m_n, chord_m, tension_n),
            vertical_m / chord_m,
        ];
        let y = self.anfis.predict_into(&x, scratch).unwrap_or(f64::NAN);
        let scale = self
            .kind
            .scale(weight_per_m_n, chord_m, horizontal_m, tension_n);
        let sag = y * scale;
        SagPrediction {
            // A sag correction is never negative; NaN (a non-finite input) stays NaN.
            sag_correction_m: if sag < 0.0 { 0.0 } else { sag },
            in_domain,
        }
    }

    /// Trains an ICSPA of `kind` on `samples` (from [`super::dataset::icspa_dataset`]);
    /// `progress` is called after every epoch.
    pub fn train(
        kind: IcspaKind,
        domain: IcspaDomain,
        samples: &[IcspaSample],
        settings: &TrainSettings,
        progress: impl FnMut(&EpochReport),
    ) -> Result<Self, SurrogateError> {
        let mut rows = Vec::with_capacity(samples.len() * 2);
        let mut targets = Vec::with_capacity(samples.len());
        for s in samples {
            let w = steel_weight_per_m_n(s.diameter_m);
            if kind == IcspaKind::Scaled && s.horizontal_m < MIN_COS_SCALED * s.chord_m {
                continue;
            }
            rows.push(lambda(w, s.chord_m, s.tension_n));
            rows.push(s.vertical_m / s.chord_m);
            targets
                .push(s.sag_correction_m / kind.scale(w, s.chord_m, s.horizontal_m, s.tension_n));
        }
        let data = Dataset::new(2, rows, targets)?.with_variables(
            vec![Variable::new("lambda", ""), Variable::new("slope", "")],
            kind.target(),
        )?;
        let anfis = anfis::train_with_progress(&data, settings, progress)?;
        Self::new(kind, domain, anfis)
    }
}

/// One ICSPA sample: a single steel cable and its TRDA sag correction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IcspaSample {
    /// Chord `L_s`, m.
    pub chord_m: f64,
    /// Height of the platform end above the anchor `z_m`, m.
    pub vertical_m: f64,
    /// Horizontal distance `x_m = √(L_s² − z_m²)`, m.
    pub horizontal_m: f64,
    /// Platform-end tension `τ`, N.
    pub tension_n: f64,
    /// Steel cable diameter, m.
    pub diameter_m: f64,
    /// TRDA `arc_length − chord`, m.
    pub sag_correction_m: f64,
}
