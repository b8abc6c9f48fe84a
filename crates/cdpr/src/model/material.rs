//! Cable materials (SPEC §2): linear density and Young's modulus on the nominal area `π d²/4`.

crate::named_enum! {
    /// A cable material with tabulated density and modulus.
    pub enum Material: "material" {
        /// Steel wire rope: `ρ_L = 4000·d²` kg/m, `E = 100 GPa`.
        Steel = "steel",
        /// Dyneema (UHMWPE) rope: `ρ_L = 640·d²` kg/m, `E = 30 GPa`.
        Dyneema = "dyneema",
    }
}

impl Material {
    /// Linear density in kg/m for a rope of diameter `d` (m): `k·d²`.
    pub fn linear_density_kg_per_m(self, diameter_m: f64) -> f64 {
        let k = match self {
            Material::Steel => 4000.0,
            Material::Dyneema => 640.0,
        };
        k * diameter_m * diameter_m
    }

    /// Young's modulus in Pa.
    pub fn youngs_modulus_pa(self) -> f64 {
        match self {
            Material::Steel => 100e9,
            Material::Dyneema => 30e9,
        }
    }
}
