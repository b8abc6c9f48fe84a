//! Spec → Robot: every check of SPEC §2 that the types alone do not make.

use nalgebra::{Matrix3, Vector3};

use super::{
    Cable, CableDefaultsSpec, CableProperties, Material, Motion, Platform, Pulley, PulleySpec,
    Robot, RobotSpec,
};
use crate::ModelError;

struct Ctx<'a> {
    file: &'a str,
}

impl Ctx<'_> {
    fn err(&self, field: impl Into<String>, reason: impl Into<String>) -> ModelError {
        ModelError::Invalid {
            file: self.file.to_string(),
            field: field.into(),
            reason: reason.into(),
        }
    }

    fn finite(&self, field: &str, values: &[f64]) -> Result<(), ModelError> {
        match values.iter().find(|v| !v.is_finite()) {
            Some(v) => Err(self.err(field, format!("not a finite number ({v})"))),
            None => Ok(()),
        }
    }

    fn positive(&self, field: &str, v: f64) -> Result<(), ModelError> {
        self.finite(field, &[v])?;
        if v > 0.0 {
            Ok(())
        } else {
            Err(self.err(field, format!("must be positive, got {v}")))
        }
    }
}

pub(super) fn validate(spec: RobotSpec, file: &str) -> Result<Robot, ModelError> {
    let cx = Ctx { file };
    if spec.name.trim().is_empty() {
        return Err(cx.err("name", "must not be empty"));
    }
    let motion = spec.motion.parse::<Motion>().ok().ok_or_else(|| {
        let names: Vec<_> = Motion::ALL.iter().map(|m| m.name()).collect();
        cx.err(
            "motion",
            format!(
                "unknown motion pattern `{}` (expected one of {})",
                spec.motion,
                names.join(", ")
            ),
        )
    })?;
    let gravity = spec.gravity_m_s2.unwrap_or([0.0, 0.0, -9.81]);
    cx.finite("gravity_m_s2", &gravity)?;

    let platform = validate_platform(&cx, &spec)?;

    if spec.cables.len() < motion.dof() {
        return Err(cx.err(
            "cables",
            format!(
                "motion pattern {} has {} degrees of freedom and needs at least {} cables, got {}",
                motion.name(),
                motion.dof(),
                motion.dof(),
                spec.cables.len()
            ),
        ));
    }
    let mut cables = Vec::with_capacity(spec.cables.len());
    for (i, c) in spec.cables.iter().enumerate() {
        let field = |k: &str| format!("cables[{i}].{k}");
        cx.finite(&field("anchor_m"), &c.anchor_m)?;
        cx.finite(&field("attachment_m"), &c.attachment_m)?;
        let anchor = Vector3::from(c.anchor_m);
        let attachment = Vector3::from(c.attachment_m);
        if (anchor - attachment).norm() <= 1e-12 * (1.0 + anchor.norm()) {
            return Err(cx.err(
                field("attachment_m"),
                "coincides with the anchor (a zero-length cable at the home pose)",
            ));
        }
        let merged = spec.cable.merged(&c.overrides());
        let props = resolve_props(&cx, i, &merged)?;
        let pulley = match &merged.pulley {
            None => None,
            Some(p) => Some(resolve_pulley(&cx, i, p, &anchor, &attachment)?),
        };
        let length_offset_m = c.length_offset_m.unwrap_or(0.0);
        cx.finite(&field("length_offset_m"), &[length_offset_m])?;
        cables.push(Cable {
            anchor_m: anchor,
            attachment_m: attachment,
            props,
            pulley,
            length_offset_m,
        });
    }
    let winch = match &spec.winch {
        None => super::Winch::default(),
        Some(w) => super::winch::resolve(w, &|field: &str, reason: String| cx.err(field, reason))?,
    };
    Ok(Robot {
        name: spec.name.clone(),
        winch,
        motion,
        gravity_m_s2: Vector3::from(gravity),
        platform,
        cables,
        spec,
    })
}

fn validate_platform(cx: &Ctx, spec: &RobotSpec) -> Result<Platform, ModelError> {
    let p = &spec.platform;
    cx.positive("platform.mass_kg", p.mass_kg)?;
    cx.finite("platform.com_m", &p.com_m)?;
    cx.finite("platform.inertia_kg_m2", &p.inertia_kg_m2)?;
    let [ixx, iyy, izz, ixy, ixz, iyz] = p.inertia_kg_m2;
    let inertia = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    // Sylvester's criterion: all leading principal minors positive.
    let m1 = ixx;
    let m2 = ixx * iyy - ixy * ixy;
    let m3 = inertia.determinant();
    if !(m1 > 0.0 && m2 > 0.0 && m3 > 0.0) {
        return Err(cx.err(
            "platform.inertia_kg_m2",
            format!(
                "inertia tensor is not positive definite (leading minors {m1:.6e}, {m2:.6e}, {m3:.6e})"
            ),
        ));
    }
    Ok(Platform {
        mass_kg: p.mass_kg,
        com_m: Vector3::from(p.com_m),
        inertia_kg_m2: inertia,
    })
}

/// A cable's pulley: radius > 0, a non-zero finite axis, and the platform point at the home
/// pose outside the pulley (the cable must be able to leave it towards the platform).
fn resolve_pulley(
    cx: &Ctx,
    i: usize,
    p: &PulleySpec,
    anchor: &Vector3<f64>,
    attachment: &Vector3<f64>,
) -> Result<Pulley, ModelError> {
    let field = |k: &str| format!("cables[{i}].pulley.{k}");
    cx.positive(&field("radius_m"), p.radius_m)?;
    cx.finite(&field("axis"), &p.axis)?;
    let pulley = Pulley::new(p.radius_m, Vector3::from(p.axis))
        .ok_or_else(|| cx.err(field("axis"), "must be a non-zero direction"))?;
    let d = pulley.centre_distance(anchor, attachment);
    if d <= p.radius_m {
        return Err(cx.err(
            format!("cables[{i}].pulley"),
            format!(
                "cable {i}: the platform point at the home pose is inside the pulley (distance \
                 {d} m from its centre, radius {} m)",
                p.radius_m
            ),
        ));
    }
    Ok(pulley)
}

fn resolve_props(cx: &Ctx, i: usize, s: &CableDefaultsSpec) -> Result<CableProperties, ModelError> {
    let field = |k: &str| format!("cables[{i}].{k}");
    let diameter_m = s.diameter_m.ok_or_else(|| {
        cx.err(
            field("diameter_m"),
            "missing (set it in [cable] or in the cable)",
        )
    })?;
    cx.positive(&field("diameter_m"), diameter_m)?;
    let material = match &s.material {
        None => None,
        Some(name) => Some(name.parse::<Material>().ok().ok_or_else(|| {
            cx.err(
                field("material"),
                format!(
                    "unknown material `{}` (expected steel or dyneema)",
                    crate::error::clip(name)
                ),
            )
        })?),
    };
    let linear_density_kg_per_m = match (s.linear_density_kg_per_m, material) {
        (Some(rho), _) => rho,
        (None, Some(m)) => m.linear_density_kg_per_m(diameter_m),
        (None, None) => {
            return Err(cx.err(
                field("linear_density_kg_per_m"),
                "missing (set linear_density_kg_per_m or a material)",
            ))
        }
    };
    cx.positive(&field("linear_density_kg_per_m"), linear_density_kg_per_m)?;
    let youngs_modulus_pa = s
        .youngs_modulus_pa
        .or(material.map(|m| m.youngs_modulus_pa()));
    if let Some(e) = youngs_modulus_pa {
        cx.positive(&field("youngs_modulus_pa"), e)?;
    }
    let tension_min_n = s.tension_min_n.ok_or_else(|| {
        cx.err(
            field("tension_min_n"),
            "missing (set it in [cable] or in the cable)",
        )
    })?;
    let tension_max_n = s.tension_max_n.ok_or_else(|| {
        cx.err(
            field("tension_max_n"),
            "missing (set it in [cable] or in the cable)",
        )
    })?;
    cx.finite(&field("tension_min_n"), &[tension_min_n])?;
    cx.finite(&field("tension_max_n"), &[tension_max_n])?;
    if tension_min_n < 0.0 {
        return Err(cx.err(
            field("tension_min_n"),
            format!("must be ≥ 0, got {tension_min_n}"),
        ));
    }
    if tension_max_n > super::MAX_TENSION_N {
        return Err(cx.err(
            field("tension_max_n"),
            format!(
                "{tension_max_n} N is beyond any cable's breaking load (at most {:e} N; \
                 the tension solvers lose precision with larger bounds)",
                super::MAX_TENSION_N
            ),
        ));
    }
    if tension_min_n > tension_max_n {
        return Err(cx.err(
            field("tension_max_n"),
            format!("tension_min_n = {tension_min_n} exceeds tension_max_n = {tension_max_n}"),
        ));
    }
    Ok(CableProperties {
        diameter_m,
        material,
        linear_density_kg_per_m,
        youngs_modulus_pa,
        tension_min_n,
        tension_max_n,
    })
}
