//! The robot file as users write it (SPEC §2). Every struct rejects unknown keys; the
//! checks that need more than types live in `validate.rs`.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize};

/// An array of exactly `N` numbers. serde's own `[f64; N]` reads the first `N` elements of a
/// TOML array and ignores the rest, so `anchor_m = [1, 2, 3, 4]` would load as `[1, 2, 3]`.
fn exact<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    let got = v.len();
    v.try_into()
        .map_err(|_| D::Error::invalid_length(got, &format!("{N} numbers").as_str()))
}

/// [`exact`] for an optional key.
fn exact_opt<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    exact(d).map(Some)
}

/// A robot file: what users edit. Turn it into a [`crate::Robot`] with [`crate::Robot::from_spec`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Robot name.
    pub name: String,
    /// Motion pattern: `3R3T`, `2R3T`, `3T`, `1R2T` or `2T`.
    pub motion: String,
    /// Gravity in m/s², base frame; default `(0, 0, -9.81)`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact_opt"
    )]
    pub gravity_m_s2: Option<[f64; 3]>,
    /// The moving platform.
    pub platform: PlatformSpec,
    /// Defaults for every cable.
    #[serde(default)]
    pub cable: CableDefaultsSpec,
    /// The cables, in order.
    pub cables: Vec<CableSpec>,
    /// `[winch]`: winch and joint-controller parameters shared by every cable (optional;
    /// absent keys take the defaults documented on [`WinchSpec`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub winch: Option<WinchSpec>,
}

/// `[winch]`: the cable distributor (winch) and its position controller, thesis Fig. 5.6.
/// Every key is optional; the defaults describe a small servo winch suited to the built-in
/// robots (tensions up to ~1 kN) and are the values of [`crate::model::Winch::default`].
/// Angles are motor-shaft angles unless the name says otherwise.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WinchSpec {
    /// Drum radius `r_d`, m (> 0). Default 0.05 m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drum_radius_m: Option<f64>,
    /// Gear ratio `N` = motor angle / drum angle (> 0). Default 10.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gear_ratio: Option<f64>,
    /// Motor + gearbox + drum inertia reflected to the motor shaft, kg·m² (> 0). Default 1e-3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_kg_m2: Option<f64>,
    /// Viscous friction at the motor shaft, N·m·s/rad (≥ 0). Default 1e-3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscous_friction_n_m_s_per_rad: Option<f64>,
    /// Coulomb friction torque at the motor shaft, N·m (≥ 0). Default 0.05.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coulomb_friction_n_m: Option<f64>,
    /// Proportional gain of the position loop, N·m/rad (≥ 0). Default 15.8 (`J ω_n²`,
    /// ω_n = 2π·20 rad/s with the default inertia).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp_n_m_per_rad: Option<f64>,
    /// Integral gain, N·m/(rad·s) (≥ 0). Default 0 (PD: the feed-forward removes the
    /// steady-state error).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ki_n_m_per_rad_s: Option<f64>,
    /// Derivative gain, N·m·s/rad (≥ 0). Default 0.25 (`2 ζ ω_n J`, ζ = 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kd_n_m_s_per_rad: Option<f64>,
    /// Motor torque limit, N·m (> 0). Absent: no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit_n_m: Option<f64>,
    /// Feed-forward of the cable-tension torque `τ r_d / N` (default true).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feedforward_tension: Option<bool>,
    /// Feed-forward of the friction model at the reference velocity (default true).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feedforward_friction: Option<bool>,
    /// Feed-forward of the inertia torque `J θ̈_ref` (default true).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feedforward_inertia: Option<bool>,
}

/// `[platform]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformSpec {
    /// Mass in kg (> 0).
    pub mass_kg: f64,
    /// Centre of mass in the platform frame E, m; default the origin.
    #[serde(default, deserialize_with = "exact")]
    pub com_m: [f64; 3],
    /// `Ixx Iyy Izz Ixy Ixz Iyz` about the COM in E, kg·m² (tensor entries).
    #[serde(deserialize_with = "exact")]
    pub inertia_kg_m2: [f64; 6],
}

/// `[cable]`: properties shared by every cable unless a `[[cables]]` entry overrides them.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableDefaultsSpec {
    /// Diameter, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// `steel` or `dyneema`: fills density and modulus.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Mass per unstrained metre, kg/m (overrides the material).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear_density_kg_per_m: Option<f64>,
    /// Young's modulus, Pa (overrides the material). Absent and no material: inextensible.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_pa: Option<f64>,
    /// Minimum tension, N.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tension_min_n: Option<f64>,
    /// Maximum tension, N.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tension_max_n: Option<f64>,
    /// A guiding pulley at every anchor (SPEC §7.3); a cable's own `pulley` replaces it whole.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pulley: Option<PulleySpec>,
}

/// `pulley = { radius_m, axis }`: a swivelling guide pulley at the anchor (SPEC §7.3). With a
/// pulley, `anchor_m` is the entry point `A`, on the swivel axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PulleySpec {
    /// Pulley radius `r` (to the cable's centre line), m (> 0).
    pub radius_m: f64,
    /// Direction `e` in which the cable runs along the swivel axis *into* the pulley (from
    /// the winch), in B; any non-zero length (normalised on loading).
    pub axis: [f64; 3],
}

/// One `[[cables]]` entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CableSpec {
    /// Anchor `a_i` in the base frame B, m.
    #[serde(deserialize_with = "exact")]
    pub anchor_m: [f64; 3],
    /// Attachment `b_i` in the platform frame E, m.
    #[serde(deserialize_with = "exact")]
    pub attachment_m: [f64; 3],
    /// Override of `[cable].diameter_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// Override of `[cable].material`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Override of `[cable].linear_density_kg_per_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear_density_kg_per_m: Option<f64>,
    /// Override of `[cable].youngs_modulus_pa`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_pa: Option<f64>,
    /// Override of `[cable].tension_min_n`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tension_min_n: Option<f64>,
    /// Override of `[cable].tension_max_n`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tension_max_n: Option<f64>,
    /// Override of `[cable].pulley` (SPEC §7.3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pulley: Option<PulleySpec>,
    /// Winch zero offset, m (SPEC §7.6): the cable's true unstrained length is the
    /// commanded length plus this. Absent: 0. `ik` subtracts it from the lengths it
    /// reports, `fk` adds it to the lengths it is given; `cdpr calibrate` identifies it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_offset_m: Option<f64>,
}

impl CableSpec {
    /// The per-cable keys as a defaults block, so that merging is one function.
    pub fn overrides(&self) -> CableDefaultsSpec {
        CableDefaultsSpec {
            diameter_m: self.diameter_m,
            material: self.material.clone(),
            linear_density_kg_per_m: self.linear_density_kg_per_m,
            youngs_modulus_pa: self.youngs_modulus_pa,
            tension_min_n: self.tension_min_n,
            tension_max_n: self.tension_max_n,
            pulley: self.pulley,
        }
    }
}

impl CableDefaultsSpec {
    /// `self` with every key that `over` sets replaced.
    pub fn merged(&self, over: &CableDefaultsSpec) -> CableDefaultsSpec {
        CableDefaultsSpec {
            diameter_m: over.diameter_m.or(self.diameter_m),
            material: over.material.clone().or_else(|| self.material.clone()),
            linear_density_kg_per_m: over
                .linear_density_kg_per_m
                .or(self.linear_density_kg_per_m),
            youngs_modulus_pa: over.youngs_modulus_pa.or(self.youngs_modulus_pa),
            tension_min_n: over.tension_min_n.or(self.tension_min_n),
            tension_max_n: over.tension_max_n.or(self.tension_max_n),
            pulley: over.pulley.or(self.pulley),
        }
    }
}

impl RobotSpec {
    /// Parses a robot file's text. `file` names the source in error messages.
    pub fn from_toml(text: &str, file: &str) -> Result<RobotSpec, crate::ModelError> {
        toml::from_str(text).map_err(|e| crate::ModelError::Parse {
            file: file.to_string(),
            // The message shows the offending line: a long one is cut.
            reason: e
                .to_string()
                .trim_end()
                .lines()
                .map(|l| crate::error::clip_to(l, 160))
                .collect::<Vec<_>>()
                .join(" | "),
        })
    }

    /// The spec as TOML text (loads back to the same robot).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a RobotSpec always serialises")
    }
}
