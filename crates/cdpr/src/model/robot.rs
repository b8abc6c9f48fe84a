//! The validated robot model.

use nalgebra::{Matrix3, Vector3};

use super::{Material, Motion, Pulley, RobotSpec, Winch};
use crate::ModelError;

/// Resolved physical properties of one cable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableProperties {
    /// Diameter, m.
    pub diameter_m: f64,
    /// The material named in the file, if any.
    pub material: Option<Material>,
    /// Mass per unstrained metre, kg/m.
    pub linear_density_kg_per_m: f64,
    /// Young's modulus, Pa; `None`: inextensible.
    pub youngs_modulus_pa: Option<f64>,
    /// Minimum tension, N.
    pub tension_min_n: f64,
    /// Maximum tension, N.
    pub tension_max_n: f64,
}

impl CableProperties {
    /// Nominal area `π d²/4`, m².
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m * self.diameter_m / 4.0
    }

    /// Axial stiffness `EA`, N; `None` for an inextensible cable.
    pub fn axial_stiffness_n(&self) -> Option<f64> {
        self.youngs_modulus_pa.map(|e| e * self.area_m2())
    }

    /// Weight per unstrained metre `w = ρ_L |g|`, N/m.
    pub fn weight_per_m_n(&self, gravity_m_s2: &Vector3<f64>) -> f64 {
        self.linear_density_kg_per_m * gravity_m_s2.norm()
    }
}

/// One cable of a robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cable {
    /// Anchor `a_i` in the base frame, m.
    pub anchor_m: Vector3<f64>,
    /// Attachment `b_i` in the platform frame, m.
    pub attachment_m: Vector3<f64>,
    /// Physical properties.
    pub props: CableProperties,
    /// The guide pulley at the anchor, if any (SPEC §7.3; `anchor_m` is then its entry
    /// point `A`).
    pub pulley: Option<Pulley>,
    /// Winch zero offset, m: true unstrained length = commanded length + this
    /// (`length_offset_m`, default 0; SPEC §7.6).
    pub length_offset_m: f64,
}

/// The rigid moving platform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Platform {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the platform frame, m.
    pub com_m: Vector3<f64>,
    /// Inertia tensor about the COM in the platform frame, kg·m² (symmetric, positive definite).
    pub inertia_kg_m2: Matrix3<f64>,
}

/// A validated robot: never half-valid. Build with [`Robot::from_spec`] or
/// [`crate::model::load_robot`]. The fields are private: a robot is changed by editing its
/// [`RobotSpec`] ([`Robot::spec`]) and validating again, so [`Robot::to_toml`] always writes
/// the robot that is in use.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub(super) name: String,
    pub(super) motion: Motion,
    pub(super) gravity_m_s2: Vector3<f64>,
    pub(super) platform: Platform,
    pub(super) cables: Vec<Cable>,
    pub(super) winch: Winch,
    pub(super) spec: RobotSpec,
}

impl Robot {
    /// Validates a spec. `file` names the source in error messages.
    pub fn from_spec(spec: RobotSpec, file: &str) -> Result<Robot, ModelError> {
        super::validate::validate(spec, file)
    }

    /// Parses and validates robot-file text.
    pub fn from_toml(text: &str, file: &str) -> Result<Robot, ModelError> {
        Robot::from_spec(RobotSpec::from_toml(text, file)?, file)
    }

    /// Name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Motion pattern.
    pub fn motion(&self) -> Motion {
        self.motion
    }

    /// Gravity, m/s², base frame.
    pub fn gravity_m_s2(&self) -> &Vector3<f64> {
        &self.gravity_m_s2
    }

    /// The platform.
    pub fn platform(&self) -> &Platform {
        &self.platform
    }

    /// The cables (at least `motion().dof()`).
    pub fn cables(&self) -> &[Cable] {
        &self.cables
    }

    /// The bounding box of the anchors (the entry points `A` of cables over pulleys) in B,
    /// `(lo, hi)`, m.
    pub fn anchor_box(&self) -> ([f64; 3], [f64; 3]) {
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for c in &self.cables {
            for d in 0..3 {
                lo[d] = lo[d].min(c.anchor_m[d]);
                hi[d] = hi[d].max(c.anchor_m[d]);
            }
        }
        (lo, hi)
    }

    /// Winch and joint-controller parameters (`[winch]`, defaults where absent).
    pub fn winch(&self) -> &Winch {
        &self.winch
    }

    /// The spec this robot was built from (edit a clone and validate it again with
    /// [`Robot::from_spec`] to change the robot).
    pub fn spec(&self) -> &RobotSpec {
        &self.spec
    }

    /// The model as TOML text; it loads back to an equal robot.
    pub fn to_toml(&self) -> String {
        self.spec.to_toml()
    }

    /// Number of cables `m`.
    pub fn cable_count(&self) -> usize {
        self.cables.len()
    }

    /// Degrees of freedom `n`.
    pub fn dof(&self) -> usize {
        self.motion.dof()
    }

    /// Per-cable minimum tensions, N.
    pub fn tension_min_n(&self) -> Vec<f64> {
        self.cables.iter().map(|c| c.props.tension_min_n).collect()
    }

    /// Per-cable maximum tensions, N.
    pub fn tension_max_n(&self) -> Vec<f64> {
        self.cables.iter().map(|c| c.props.tension_max_n).collect()
    }

    /// Whether some cable runs over a guide pulley.
    pub fn has_pulleys(&self) -> bool {
        self.cables.iter().any(|c| c.pulley.is_some())
    }
}
