//! The identified parameters: which ones (groups × cables), their names, how the solver
//! sees them and how they are written back into the robot file.
//!
//! Internally every parameter is a number `θ` that is 0 at the nominal model: the metre
//! offset from the nominal value for anchor and attachment coordinates and length offsets;
//! the relative change of the compliance `c = 1/EA` for the axial stiffness,
//! `EA = EA₀/(1 + θ)` (the stretch `τ L0 c` is linear in it, so Gauss–Newton steps on a
//! weakly determined `EA` are not thrown by the `1/EA` curvature; `θ ≤ −1`, a non-positive
//! compliance, is an invalid model that the fit rejects); and `ln(ρ/ρ₀)` for the linear
//! density (positive by construction). Both material parameters are relative: 0.1 is
//! about 10 % whatever the cable.

use crate::model::{Robot, RobotSpec};

crate::named_enum! {
    /// A group of per-cable parameters (`--params`).
    pub enum ParamGroup: "parameter group" {
        /// Anchor `a_i` in B: 3 per cable, m.
        Anchors = "anchors",
        /// Attachment `b_i` in E: 3 per cable, m.
        Attachments = "attachments",
        /// Winch zero offset `length_offset_m`: 1 per cable, m.
        LengthOffsets = "length-offsets",
        /// Axial stiffness `EA`: 1 per cable, N (written back as `youngs_modulus_pa` with the
        /// cable's diameter kept).
        AxialStiffness = "axial-stiffness",
        /// Mass per unstrained metre: 1 per cable, kg/m (`linear_density_kg_per_m`).
        LinearDensity = "linear-density",
    }
}

impl ParamGroup {
    /// The default of `--params`: anchors and length offsets.
    pub const DEFAULT: [ParamGroup; 2] = [ParamGroup::Anchors, ParamGroup::LengthOffsets];

    /// `groups` in the order of [`ParamGroup::ALL`], each once.
    pub fn normalised(groups: &[ParamGroup]) -> Vec<ParamGroup> {
        ParamGroup::ALL
            .into_iter()
            .filter(|g| groups.contains(g))
            .collect()
    }
}

/// One scalar parameter of one cable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum ParamKind {
    /// Anchor coordinate `k` (0 = x, 1 = y, 2 = z), m.
    Anchor(usize),
    /// Attachment coordinate `k`, m.
    Attachment(usize),
    /// Length offset, m.
    LengthOffset,
    /// `EA`, N (`θ` = relative change of the compliance).
    AxialStiffness,
    /// Linear density, kg/m (`θ = ln(ρ/ρ₀)`).
    LinearDensity,
}

impl ParamKind {
    /// A material parameter (relative `θ`), not a length?
    pub(crate) fn is_material(self) -> bool {
        matches!(self, ParamKind::AxialStiffness | ParamKind::LinearDensity)
    }
}

/// A parameter: its cable and kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Param {
    pub cable: usize,
    pub kind: ParamKind,
    /// Nominal physical value (SI).
    pub nominal: f64,
}

const AXES: [&str; 3] = ["x", "y", "z"];

impl Param {
    /// `cables[3].anchor_m.x`, `cables[3].length_offset_m`, `cables[3].axial_stiffness_n`…
    pub(crate) fn name(&self) -> String {
        let i = self.cable;
        match self.kind {
            ParamKind::Anchor(k) => format!("cables[{i}].anchor_m.{}", AXES[k]),
            ParamKind::Attachment(k) => format!("cables[{i}].attachment_m.{}", AXES[k]),
            ParamKind::LengthOffset => format!("cables[{i}].length_offset_m"),
            ParamKind::AxialStiffness => format!("cables[{i}].axial_stiffness_n"),
            ParamKind::LinearDensity => format!("cables[{i}].linear_density_kg_per_m"),
        }
    }

    /// Physical value at `θ` (an `EA` at `θ ≤ −1` is infinite or negative: invalid).
    pub(crate) fn value(&self, theta: f64) -> f64 {
        match self.kind {
            ParamKind::AxialStiffness => self.nominal / (1.0 + theta),
            ParamKind::LinearDensity => self.nominal * theta.exp(),
            _ => self.nominal + theta,
        }
    }

    /// A typical change of `θ`: 1 cm, or 10 % for the material parameters.
    pub(crate) fn typical(&self) -> f64 {
        if self.kind.is_material() {
            0.1
        } else {
            0.01
        }
    }

    /// `d value / d θ` at `θ`.
    pub(crate) fn derivative(&self, theta: f64) -> f64 {
        match self.kind {
            ParamKind::AxialStiffness => -self.nominal / ((1.0 + theta) * (1.0 + theta)),
            ParamKind::LinearDensity => self.value(theta),
            _ => 1.0,
        }
    }
}

/// Why a parameter set cannot be built.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum LayoutError {
    /// A cable index outside the robot.
    CableIndex { cable: usize, count: usize },
    /// `axial-stiffness` for a cable without a modulus (inextensible).
    NoModulus { cable: usize },
    /// Nothing to identify.
    Empty,
}

impl std::fmt::Display for LayoutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LayoutError::CableIndex { cable, count } => {
                write!(
                    f,
                    "cable {cable} does not exist (the robot has {count} cables)"
                )
            }
            LayoutError::NoModulus { cable } => write!(
                f,
                "cable {cable} has no youngs_modulus_pa (inextensible): its axial stiffness \
                 cannot be identified"
            ),
            LayoutError::Empty => write!(f, "no parameters to identify"),
        }
    }
}

/// The parameters being identified, in a fixed order (cable by cable, group by group).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    pub params: Vec<Param>,
    /// Per cable: the indices into `params` of its parameters.
    pub by_cable: Vec<Vec<usize>>,
}

impl Layout {
    /// The parameters of `groups` for `cables` (all cables if `None`).
    pub(crate) fn new(
        robot: &Robot,
        groups: &[ParamGroup],
        cables: Option<&[usize]>,
    ) -> Result<Layout, LayoutError> {
        let m = robot.cable_count();
        let all: Vec<usize> = (0..m).collect();
        let cables = cables.unwrap_or(&all);
        let groups = ParamGroup::normalised(groups);
        let mut chosen: Vec<usize> = cables.to_vec();
        chosen.sort_unstable();
        chosen.dedup();
        let mut params = Vec::new();
        let mut by_cable = vec![Vec::new(); m];
        for &i in &chosen {
            let Some(c) = robot.cables().get(i) else {
                return Err(LayoutError::CableIndex { cable: i, count: m });
            };
            for &g in &groups {
                let mut push = |kind: ParamKind, nominal: f64| {
                    by_cable[i].push(params.len());
                    params.push(Param {
                        cable: i,
                        kind,
                        nominal,
                    });
                };
                match g {
                    ParamGroup::Anchors => {
                        (0..3).for_each(|k| push(ParamKind::Anchor(k), c.anchor_m[k]))
                    }
                    ParamGroup::Attachments => {
                        (0..3).for_each(|k| push(ParamKind::Attachment(k), c.attachment_m[k]))
                    }
                    ParamGroup::LengthOffsets => push(ParamKind::LengthOffset, c.length_offset_m),
                    ParamGroup::AxialStiffness => {
                        let ea = c
                            .props
                            .axial_stiffness_n()
                            .filter(|ea| ea.is_finite() && *ea > 0.0)
                            .ok_or(LayoutError::NoModulus { cable: i })?;
                        push(ParamKind::AxialStiffness, ea)
                    }
                    ParamGroup::LinearDensity => {
                        push(ParamKind::LinearDensity, c.props.linear_density_kg_per_m)
                    }
                }
            }
        }
        if params.is_empty() {
            return Err(LayoutError::Empty);
        }
        Ok(Layout { params, by_cable })
    }

    pub(crate) fn len(&self) -> usize {
        self.params.len()
    }

    /// The robot file with the parameters at `theta` written in as per-cable overrides.
    /// Every override is exact: `EA` becomes `youngs_modulus_pa = EA / (π d²/4)` with the
    /// cable's diameter unchanged (so the density a material derives from the diameter does
    /// not move), the density `linear_density_kg_per_m`.
    pub(crate) fn apply(&self, robot: &Robot, theta: &[f64]) -> RobotSpec {
        let mut spec = robot.spec().clone();
        for (p, &t) in self.params.iter().zip(theta) {
            let v = p.value(t);
            let c = &mut spec.cables[p.cable];
            match p.kind {
                ParamKind::Anchor(k) => c.anchor_m[k] = v,
                ParamKind::Attachment(k) => c.attachment_m[k] = v,
                ParamKind::LengthOffset => c.length_offset_m = Some(v),
                ParamKind::AxialStiffness => {
                    let area = robot.cables()[p.cable].props.area_m2();
                    c.youngs_modulus_pa = Some(v / area);
                }
                ParamKind::LinearDensity => c.linear_density_kg_per_m = Some(v),
            }
        }
        spec
    }
}
