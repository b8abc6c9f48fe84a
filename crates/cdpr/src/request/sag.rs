//! The options of one sagging cable (`cdpr sag`, `cdpr.sag`): the model and the cable's
//! properties from a diameter and a material, a linear density, a modulus or an axial
//! stiffness, or a cable of a robot.

use super::{opt, positive, RequestError};
use crate::cable::{CableModel, CableParams};
use crate::model::Cable;
use crate::{Material, Robot};

/// `model` of one cable: `straight`, `elastic`, `catenary` or `elastic-catenary`.
pub fn sag_model(s: &str) -> Result<CableModel, RequestError> {
    s.parse::<CableModel>().ok().ok_or_else(|| {
        RequestError::new(
            opt::MODEL,
            format!(
                "unknown cable model `{s}` (expected straight, elastic, catenary or elastic-catenary)"
            ),
        )
    })
}

/// `material`: `steel` or `dyneema`.
pub fn material(s: &str) -> Result<Material, RequestError> {
    s.parse::<Material>().ok().ok_or_else(|| {
        RequestError::new(
            opt::MATERIAL,
            format!("unknown material `{s}` (expected steel or dyneema)"),
        )
    })
}

/// `cable_index`: cable `index` of `robot`.
pub fn robot_cable(robot: &Robot, index: usize) -> Result<&Cable, RequestError> {
    robot.cables().get(index).ok_or_else(|| {
        RequestError::new(
            opt::CABLE_INDEX,
            format!(
                "robot {} has {} cables, got index {index}",
                robot.name(),
                robot.cable_count()
            ),
        )
    })
}

/// The cable options of `cdpr sag` / `cdpr.sag` (without a robot), as given.
#[derive(Debug, Clone, Copy)]
pub struct SagCableOptions<'a> {
    /// A diameter for every cable, m (else: per row, from a `diameter_m` column).
    pub diameter_m: Option<f64>,
    /// The material of a diameter (`steel`, `dyneema`): density and modulus (SPEC §2).
    pub material: &'a str,
    /// Mass per unstrained metre, kg/m (replaces the material's density).
    pub linear_density_kg_per_m: Option<f64>,
    /// Young's modulus on the nominal area `π d²/4`, Pa (needs a diameter).
    pub youngs_modulus_pa: Option<f64>,
    /// Axial stiffness `EA`, N.
    pub axial_stiffness_n: Option<f64>,
    /// Gravity magnitude, m/s².
    pub gravity_m_s2: f64,
}

/// Checked cable options: the parameters of a cable of any diameter
/// ([`SagCable::params`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagCable {
    diameter_m: Option<f64>,
    material: Material,
    linear_density_kg_per_m: Option<f64>,
    youngs_modulus_pa: Option<f64>,
    axial_stiffness_n: Option<f64>,
    gravity_m_s2: f64,
}

impl SagCableOptions<'_> {
    /// Checks the options; `None` when they do not give a cable (no diameter, no density and
    /// no `diameter_m` column: the front end says what to give). With a column, every row's
    /// diameter is checked by [`SagCable::params`].
    pub fn resolve(&self, has_diameter_column: bool) -> Result<Option<SagCable>, RequestError> {
        let g = positive(opt::GRAVITY_M_S2, self.gravity_m_s2)?;
        if self.youngs_modulus_pa.is_some() && self.axial_stiffness_n.is_some() {
            return Err(RequestError::about(opt::YOUNGS_MODULUS_PA)
                .opt(opt::YOUNGS_MODULUS_PA)
                .text(" and ")
                .opt(opt::AXIAL_STIFFNESS_N)
                .text(" cannot be used together"));
        }
        let given = self.diameter_m.is_some() || self.linear_density_kg_per_m.is_some();
        if !given && !has_diameter_column {
            return Ok(None);
        }
        let diameter_m = self
            .diameter_m
            .map(|d| positive(opt::DIAMETER_M, d))
            .transpose()?;
        let material = material(self.material)?;
        let rho = self
            .linear_density_kg_per_m
            .map(|r| positive(opt::LINEAR_DENSITY_KG_PER_M, r))
            .transpose()?;
        let ea = self
            .axial_stiffness_n
            .map(|ea| positive(opt::AXIAL_STIFFNESS_N, ea))
            .transpose()?;
        let e = self
            .youngs_modulus_pa
            .map(|e| positive(opt::YOUNGS_MODULUS_PA, e))
            .transpose()?;
        if e.is_some() && diameter_m.is_none() && !has_diameter_column {
            return Err(RequestError::about(opt::YOUNGS_MODULUS_PA)
                .opt(opt::YOUNGS_MODULUS_PA)
                .text(" needs ")
                .opt(opt::DIAMETER_M));
        }
        Ok(Some(SagCable {
            diameter_m,
            material,
            linear_density_kg_per_m: rho,
            youngs_modulus_pa: e,
            axial_stiffness_n: ea,
            gravity_m_s2: g,
        }))
    }
}

impl SagCable {
    /// Whether the parameters use a per-row diameter (no diameter given, and the density or
    /// the modulus come from one).
    pub fn needs_diameter(&self) -> bool {
        self.diameter_m.is_none()
            && (self.linear_density_kg_per_m.is_none() || self.youngs_modulus_pa.is_some())
    }

    /// The parameters when they need no per-row diameter.
    pub fn fixed(&self) -> Option<CableParams> {
        (!self.needs_diameter()).then(|| self.params(f64::NAN).expect("no diameter needed"))
    }

    /// The parameters of a cable whose row gives `column_diameter_m` (used only when no
    /// diameter was given): density `ρ_L` (given, or the material's `k d²`), weight `ρ_L g`,
    /// and `EA` from the axial stiffness, the modulus on `π d²/4`, or (with the material's
    /// density) the material's modulus; none of them: inextensible.
    pub fn params(&self, column_diameter_m: f64) -> Result<CableParams, String> {
        let d = match self.diameter_m {
            Some(d) => Some(d),
            None if !self.needs_diameter() => None,
            None if column_diameter_m.is_finite() && column_diameter_m > 0.0 => {
                Some(column_diameter_m)
            }
            None => {
                return Err(format!(
                    "column `diameter_m`: must be positive, got {column_diameter_m}"
                ))
            }
        };
        let area = d.map(|d| std::f64::consts::PI * d * d / 4.0);
        let rho = match (self.linear_density_kg_per_m, d) {
            (Some(rho), _) => rho,
            (None, Some(d)) => self.material.linear_density_kg_per_m(d),
            (None, None) => unreachable!("needs_diameter"),
        };
        let ea = match (self.axial_stiffness_n, self.youngs_modulus_pa, area) {
            (Some(ea), _, _) => Some(ea),
            (None, Some(e), Some(area)) => Some(e * area),
            (None, None, Some(area)) if self.linear_density_kg_per_m.is_none() => {
                Some(self.material.youngs_modulus_pa() * area)
            }
            _ => None,
        };
        Ok(CableParams::new(rho * self.gravity_m_s2, ea))
    }
}

#[cfg(test)]
mod tests {
    use super::super::Frontend;
    use super::*;

    fn options() -> SagCableOptions<'static> {
        SagCableOptions {
            diameter_m: None,
            material: "steel",
            linear_density_kg_per_m: None,
            youngs_modulus_pa: None,
            axial_stiffness_n: None,
            gravity_m_s2: 9.81,
        }
    }

    #[test]
    fn a_diameter_and_a_material_give_the_material_table() {
        let o = SagCableOptions {
            diameter_m: Some(0.005),
            ..options()
        };
        let c = o.resolve(false).unwrap().unwrap();
        assert_eq!(
            c.fixed().unwrap(),
            CableParams::of_material(Material::Steel, 0.005, 9.81)
        );
        // a column of diameters, row by row
        let c = options().resolve(true).unwrap().unwrap();
        assert!(c.needs_diameter() && c.fixed().is_none());
        assert_eq!(
            c.params(0.004).unwrap(),
            CableParams::of_material(Material::Steel, 0.004, 9.81)
        );
        assert_eq!(
            c.params(-1.0).unwrap_err(),
            "column `diameter_m`: must be positive, got -1"
        );
        assert!(options().resolve(false).unwrap().is_none());
    }

    #[test]
    fn density_modulus_and_stiffness() {
        let o = SagCableOptions {
            linear_density_kg_per_m: Some(0.2),
            ..options()
        };
        let c = o.resolve(true).unwrap().unwrap();
        assert_eq!(c.fixed().unwrap(), CableParams::new(0.2 * 9.81, None));
        let o = SagCableOptions {
            linear_density_kg_per_m: Some(0.2),
            axial_stiffness_n: Some(1e6),
            ..options()
        };
        let p = o.resolve(false).unwrap().unwrap().fixed().unwrap();
        assert_eq!(p, CableParams::new(0.2 * 9.81, Some(1e6)));
        let o = SagCableOptions {
            diameter_m: Some(0.002),
            youngs_modulus_pa: Some(50e9),
            material: "dyneema",
            ..options()
        };
        let p = o.resolve(false).unwrap().unwrap().fixed().unwrap();
        let area = std::f64::consts::PI * 0.002 * 0.002 / 4.0;
        assert_eq!(
            p,
            CableParams::new(640.0 * 0.002 * 0.002 * 9.81, Some(50e9 * area))
        );
    }

    #[test]
    fn errors_name_the_options() {
        let o = SagCableOptions {
            youngs_modulus_pa: Some(1e9),
            axial_stiffness_n: Some(1e6),
            ..options()
        };
        assert_eq!(
            o.resolve(false).unwrap_err().message(Frontend::Python),
            "youngs_modulus_pa= and axial_stiffness_n= cannot be used together"
        );
        let o = SagCableOptions {
            diameter_m: Some(0.005),
            material: "hemp",
            ..options()
        };
        assert_eq!(
            o.resolve(false).unwrap_err().to_string(),
            "--material: unknown material `hemp` (expected steel or dyneema)"
        );
        let o = SagCableOptions {
            gravity_m_s2: 0.0,
            ..options()
        };
        assert_eq!(
            o.resolve(true).unwrap_err().message(Frontend::Python),
            "gravity_m_s2=: must be a finite positive number, got 0"
        );
        assert_eq!(sag_model("rope").unwrap_err().option(), opt::MODEL);
        let robot = crate::model::builtin("tho8").unwrap();
        assert_eq!(
            robot_cable(&robot, 9).unwrap_err().to_string(),
            "--cable-index: robot tho8 has 8 cables, got index 9"
        );
    }
}
