//! Keyword arguments → library settings, with the messages of the `cdpr` command line
//! (crates/cdpr-cli/src/args.rs and commands/*.rs): a Python caller sees the same text as a
//! CLI user, flag names included, so documentation and bug reports carry over.

use std::sync::Arc;

use cdpr::cable::CableModel;
use cdpr::sag::Coupling;
use cdpr::statics::Load;
use cdpr::surrogate::SagPredictor;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::Material;
use cdpr::Robot;

/// A bad argument: the message becomes a `cdpr.Error` (a `ValueError`).
pub type ArgResult<T> = Result<T, String>;

/// `--tension` (clap's value parser message of the CLI, prefixed with the flag).
pub fn tension_method(s: &str) -> ArgResult<TensionMethod> {
    s.parse::<TensionMethod>().ok().ok_or_else(|| {
        format!("--tension: unknown tension method `{s}` (expected dsa, qpa, cf, fcdf or icf)")
    })
}

/// The `--tension-ref` value: `min`, `mid`, a comma-separated list (as on the command line)
/// or numbers given directly.
pub enum RefArg {
    /// A string: `min`, `mid` or `v0,v1,…`.
    Text(String),
    /// Numbers from a sequence or an array.
    Values(Vec<f64>),
}

/// `--tension-ref` for a robot with `m` cables.
pub fn tension_reference(r: RefArg, m: usize) -> ArgResult<TensionReference> {
    let v = match r {
        RefArg::Text(s) => match s.as_str() {
            "min" => return Ok(TensionReference::Min),
            "mid" => return Ok(TensionReference::Mid),
            s => parse_list(s, "--tension-ref")?,
        },
        RefArg::Values(v) => {
            check_finite(&v, "--tension-ref")?;
            v
        }
    };
    if v.len() != m {
        return Err(format!(
            "--tension-ref: expected min, mid or {m} comma-separated tensions, got {} values",
            v.len()
        ));
    }
    Ok(TensionReference::Given(v))
}

/// Tension settings from `--tension` and `--tension-ref`.
pub fn tension_settings(method: &str, reference: RefArg, m: usize) -> ArgResult<TensionSettings> {
    Ok(TensionSettings {
        method: tension_method(method)?,
        reference: tension_reference(reference, m)?,
    })
}

/// `--cable` of `ik` and `fk`.
pub fn cable_model(s: &str) -> ArgResult<CableModel> {
    s.parse::<CableModel>().ok().ok_or_else(|| {
        format!(
            "--cable: unknown cable model `{s}` (expected straight, elastic, catenary, elastic-catenary, icspa:FILE or cspa:FILE)"
        )
    })
}

/// `--cable icspa:FILE|cspa:FILE` of `ik`: the surrogate, checked against the robot and the
/// tension settings like the CLI does; `None` for a physical cable model.
pub fn surrogate(
    s: &str,
    robot: &Robot,
    tension: &TensionSettings,
) -> ArgResult<Option<Arc<SagPredictor>>> {
    let (prefix, file) = match s.split_once(':') {
        Some((p @ ("icspa" | "cspa"), f)) => (p, f),
        _ => return Ok(None),
    };
    if file.is_empty() {
        return Err(format!("--cable {prefix}:FILE: the model file is missing"));
    }
    let model = SagPredictor::load(file).map_err(|e| e.to_string())?;
    match (&model, prefix) {
        (SagPredictor::Icspa(_), "icspa") => {}
        (SagPredictor::Cspa(m), "cspa") => {
            if m.cable_count() != robot.cable_count() {
                return Err(format!(
                    "--cable cspa:{file}: the model has {} cables, robot `{}` has {}",
                    m.cable_count(),
                    robot.name(),
                    robot.cable_count()
                ));
            }
            if m.robot != robot.name() {
                return Err(format!(
                    "--cable cspa:{file}: the model was trained for robot `{}`, not `{}`",
                    m.robot,
                    robot.name()
                ));
            }
            if m.tension != *tension {
                return Err(format!(
                    "--cable cspa:{file}: the model was trained with --tension {} (and its reference); this run uses --tension {}",
                    m.tension.method.name(),
                    tension.method.name()
                ));
            }
        }
        (m, p) => {
            return Err(format!(
                "--cable {p}:{file}: the file holds a {} model",
                m.name()
            ))
        }
    }
    Ok(Some(Arc::new(model)))
}

/// The CLI's checks of a surrogate against `--coupling` and the load.
pub fn check_surrogate_use(
    surrogate: &Option<Arc<SagPredictor>>,
    coupling: Coupling,
    load: &Load,
) -> ArgResult<()> {
    if surrogate.is_some() && coupling == Coupling::Coupled {
        return Err("--coupling coupled needs a physical cable model: a surrogate predicts sag only, not the end-force direction".into());
    }
    if let (Some(SagPredictor::Cspa(_)), true) = (surrogate.as_deref(), *load != Load::default()) {
        return Err("--cable cspa:FILE: a CSPA model is trained for gravity alone; --payload-kg/--wrench change the tensions it learned (use icspa)".into());
    }
    Ok(())
}

/// `--model` of `sag`.
pub fn sag_model(s: &str) -> ArgResult<CableModel> {
    s.parse::<CableModel>().ok().ok_or_else(|| {
        format!(
            "--model: unknown cable model `{s}` (expected straight, elastic, catenary or elastic-catenary)"
        )
    })
}

/// `--coupling`.
pub fn coupling(s: &str) -> ArgResult<Coupling> {
    s.parse::<Coupling>()
        .ok()
        .ok_or_else(|| format!("--coupling: unknown value `{s}` (expected decoupled or coupled)"))
}

/// `--material`.
pub fn material(s: &str) -> ArgResult<Material> {
    s.parse::<Material>()
        .ok()
        .ok_or_else(|| format!("--material: unknown material `{s}` (expected steel or dyneema)"))
}

/// `--payload-kg` and `--wrench`.
pub fn load(payload_kg: f64, wrench: Option<&[f64]>) -> ArgResult<Load> {
    if !payload_kg.is_finite() || payload_kg < 0.0 {
        return Err(format!(
            "--payload-kg: must be a finite number ≥ 0, got {payload_kg}"
        ));
    }
    let wrench = match wrench {
        None => [0.0; 6],
        Some(w) => array::<6>(w, "--wrench")?,
    };
    Ok(Load { payload_kg, wrench })
}

/// A flag that takes a finite positive number.
pub fn positive(flag: &str, v: f64) -> ArgResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{flag}: must be a finite positive number, got {v}"))
    }
}

/// Finite numbers, the message naming the flag and the 1-based position.
pub fn check_finite(v: &[f64], flag: &str) -> ArgResult<()> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!("{flag}: value {} `{}` is not finite", i + 1, v[i])),
    }
}

/// Exactly `N` finite numbers.
pub fn array<const N: usize>(v: &[f64], flag: &str) -> ArgResult<[f64; N]> {
    check_finite(v, flag)?;
    v.try_into().map_err(|_| {
        format!(
            "{flag}: expected {N} comma-separated numbers, got {}",
            v.len()
        )
    })
}

/// `a,b,c` into finite numbers (the CLI's `parse_list`).
pub fn parse_list(s: &str, flag: &str) -> ArgResult<Vec<f64>> {
    s.split(',')
        .enumerate()
        .map(|(i, t)| {
            let t = t.trim();
            let v: f64 = t
                .parse()
                .map_err(|_| format!("{flag}: value {} `{t}` is not a number", i + 1))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("{flag}: value {} `{t}` is not finite", i + 1))
            }
        })
        .collect()
}
