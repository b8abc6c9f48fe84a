//! The options of the pose → cable pipeline (`ik`, `tension`, `trajectory`, `simulate`,
//! `stream`, `fk`): tension method and reference, cable model or surrogate file, coupling,
//! load, and forward-kinematics lengths and start.

use std::path::Path;
use std::sync::Arc;

use super::{opt, Arg, RequestError};
use crate::cable::{CableModel, SagModel};
use crate::pipeline::PipelineSettings;
use crate::sag::{CoupledSettings, Coupling};
use crate::statics::Load;
use crate::surrogate::SagPredictor;
use crate::tension::{TensionMethod, TensionReference, TensionSettings};
use crate::{Pose, Robot};

/// `tension`: `dsa`, `qpa`, `cf` (alias `fcdf`) or `icf`.
pub fn tension_method(s: &str) -> Result<TensionMethod, RequestError> {
    s.parse::<TensionMethod>().ok().ok_or_else(|| {
        let s = crate::error::clip(s);
        RequestError::new(
            opt::TENSION,
            format!("unknown tension method `{s}` (expected dsa, qpa, cf, fcdf or icf)"),
        )
    })
}

/// `tension_ref` for a robot with `m` cables: `min`, `mid`, or `m` tensions (N).
pub fn tension_reference(r: Arg<'_>, m: usize) -> Result<TensionReference, RequestError> {
    match r {
        Arg::Text("min") => return Ok(TensionReference::Min),
        Arg::Text("mid") => return Ok(TensionReference::Mid),
        _ => {}
    }
    let v = r.numbers(opt::TENSION_REF)?;
    if v.len() != m {
        return Err(RequestError::new(
            opt::TENSION_REF,
            format!(
                "expected min, mid or {m} comma-separated tensions, got {} values",
                v.len()
            ),
        ));
    }
    Ok(TensionReference::Given(v))
}

/// `cable` of the pipeline: a physical model name (`icspa:FILE` and `cspa:FILE` are
/// handled by [`surrogate`] first).
pub fn cable_model(s: &str) -> Result<CableModel, RequestError> {
    s.parse::<CableModel>().ok().ok_or_else(|| {
        let s = crate::error::clip(s);
        RequestError::new(
            opt::CABLE,
            format!(
                "unknown cable model `{s}` (expected straight, elastic, catenary, elastic-catenary, icspa:FILE or cspa:FILE)"
            ),
        )
    })
}

/// `coupling`: `decoupled` or `coupled`.
pub fn coupling(s: &str) -> Result<Coupling, RequestError> {
    s.parse::<Coupling>().ok().ok_or_else(|| {
        let s = crate::error::clip(s);
        RequestError::new(
            opt::COUPLING,
            format!("unknown value `{s}` (expected decoupled or coupled)"),
        )
    })
}

/// `payload_kg` (finite, ≥ 0) and `wrench` (6 finite numbers, N and N·m).
pub fn load(payload_kg: f64, wrench: Option<Arg<'_>>) -> Result<Load, RequestError> {
    if !payload_kg.is_finite() || payload_kg < 0.0 {
        return Err(RequestError::new(
            opt::PAYLOAD_KG,
            format!("must be a finite number ≥ 0, got {payload_kg}"),
        ));
    }
    let wrench = match wrench {
        None => [0.0; 6],
        Some(w) => w.array::<6>(opt::WRENCH)?,
    };
    Ok(Load { payload_kg, wrench })
}

/// `cable=icspa:FILE|cspa:FILE`: loads the surrogate and checks it against the robot and the
/// tension settings (a CSPA model is trained for one robot and one tension method); `None`
/// for a physical cable model.
pub fn surrogate(
    s: &str,
    robot: &Robot,
    tension: &TensionSettings,
) -> Result<Option<Arc<SagPredictor>>, RequestError> {
    let (prefix, file) = match s.split_once(':') {
        Some((p @ ("icspa" | "cspa"), f)) => (p, f),
        _ => return Ok(None),
    };
    let cable = |value: String| RequestError::about(opt::CABLE).opt_value(opt::CABLE, value);
    if file.is_empty() {
        return Err(cable(format!("{prefix}:FILE")).text(": the model file is missing"));
    }
    let model = SagPredictor::load(Path::new(file))
        .map_err(|e| RequestError::about(opt::CABLE).text(e.to_string()))?;
    match (&model, prefix) {
        (SagPredictor::Icspa(_), "icspa") => {}
        (SagPredictor::Cspa(m), "cspa") => {
            let here = || cable(format!("cspa:{file}"));
            if m.cable_count() != robot.cable_count() {
                return Err(here().text(format!(
                    ": the model has {} cables, robot `{}` has {}",
                    m.cable_count(),
                    robot.name(),
                    robot.cable_count()
                )));
            }
            if m.robot != robot.name() {
                return Err(here().text(format!(
                    ": the model was trained for robot `{}`, not `{}`",
                    m.robot,
                    robot.name()
                )));
            }
            if m.tension != *tension {
                return Err(here()
                    .text(": the model was trained with ")
                    .opt_value(opt::TENSION, m.tension.method.name())
                    .text(" (and its reference); this run uses ")
                    .opt_value(opt::TENSION, tension.method.name()));
            }
        }
        (m, p) => {
            return Err(
                cable(format!("{p}:{file}")).text(format!(": the file holds a {} model", m.name()))
            )
        }
    }
    Ok(Some(Arc::new(model)))
}

/// The options of the pose → cable pipeline as the front ends receive them (defaults: the
/// command line's, `qpa`, `min`, `straight`, `decoupled`, no load).
#[derive(Debug, Clone, Copy)]
pub struct IkOptions<'a> {
    /// Tension method (parsed first, by [`tension_method`]).
    pub tension: TensionMethod,
    /// `min`, `mid` or one tension per cable, N.
    pub tension_ref: Arg<'a>,
    /// A cable model name, `icspa:FILE` or `cspa:FILE`.
    pub cable: &'a str,
    /// `decoupled` or `coupled`.
    pub coupling: &'a str,
    /// A point mass at the platform origin, kg.
    pub payload_kg: f64,
    /// An extra wrench at the platform origin, N and N·m.
    pub wrench: Option<Arg<'a>>,
}

impl IkOptions<'_> {
    /// The tension settings for a robot with `m` cables.
    pub fn tension_settings(&self, m: usize) -> Result<TensionSettings, RequestError> {
        Ok(TensionSettings {
            method: self.tension,
            reference: tension_reference(self.tension_ref, m)?,
        })
    }

    /// The load.
    pub fn load(&self) -> Result<Load, RequestError> {
        load(self.payload_kg, self.wrench)
    }

    /// The pipeline settings for `robot` (cold starts), checked in a fixed order: tension
    /// reference, surrogate file, coupling, the surrogate's limits (decoupled only; CSPA:
    /// gravity alone), cable model, load.
    pub fn settings(&self, robot: &Robot) -> Result<PipelineSettings, RequestError> {
        let tension = self.tension_settings(robot.cable_count())?;
        let surrogate = surrogate(self.cable, robot, &tension)?;
        let coupling = coupling(self.coupling)?;
        if surrogate.is_some() && coupling == Coupling::Coupled {
            return Err(RequestError::about(opt::COUPLING)
                .opt_value(opt::COUPLING, "coupled")
                .text(" needs a physical cable model: a surrogate predicts sag only, not the end-force direction"));
        }
        if let Some(SagPredictor::Cspa(_)) = surrogate.as_deref() {
            if self.load()? != Load::default() {
                return Err(RequestError::about(opt::CABLE)
                    .opt_value(opt::CABLE, "cspa:FILE")
                    .text(": a CSPA model is trained for gravity alone; ")
                    .opt(opt::PAYLOAD_KG)
                    .text("/")
                    .opt(opt::WRENCH)
                    .text(" change the tensions it learned (use icspa)"));
            }
        }
        let cable = match surrogate {
            Some(_) => CableModel::Catenary,
            None => cable_model(self.cable)?,
        };
        Ok(PipelineSettings {
            tension,
            cable,
            coupling,
            coupled: CoupledSettings::default(),
            load: self.load()?,
            warm_start: false,
            surrogate: surrogate.map(|s| s as Arc<dyn SagModel>),
        })
    }
}

/// `lengths`: one finite unstrained length per cable of `robot`, m.
pub fn lengths(v: Arg<'_>, robot: &Robot) -> Result<Vec<f64>, RequestError> {
    let lengths = v.numbers(opt::LENGTHS)?;
    if lengths.len() != robot.cable_count() {
        return Err(RequestError::new(
            opt::LENGTHS,
            format!(
                "robot {} has {} cables, got {} lengths",
                robot.name(),
                robot.cable_count(),
                lengths.len()
            ),
        ));
    }
    Ok(lengths)
}

/// `guess`: an initial pose of forward kinematics, within `robot`'s motion pattern.
pub fn guess(v: Option<Arg<'_>>, robot: &Robot) -> Result<Option<Pose>, RequestError> {
    let Some(v) = v else { return Ok(None) };
    let bad = |e: crate::PoseError| RequestError::new(opt::GUESS, e.to_string());
    let p = Pose::from_slice(&v.array::<6>(opt::GUESS)?).map_err(bad)?;
    p.check_for(robot).map_err(bad)?;
    Ok(Some(p))
}

/// The most spread starts one forward solve takes (each costs about one solve from a guess:
/// 10,000 are seconds; more is a mistyped number).
pub const MAX_SPREAD_STARTS: usize = 10_000;

/// `spread_starts`: extra starts of forward kinematics (`SagFkSettings::spread_starts`), at
/// most [`MAX_SPREAD_STARTS`].
pub fn spread_starts(n: usize) -> Result<usize, RequestError> {
    if n > MAX_SPREAD_STARTS {
        return Err(RequestError::new(
            opt::SPREAD_STARTS,
            format!("at most {MAX_SPREAD_STARTS} (each is about one more solve), got {n}"),
        ));
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::super::Frontend;
    use super::*;
    use crate::model::builtin;

    fn options<'a>(cable: &'a str, coupling: &'a str) -> IkOptions<'a> {
        IkOptions {
            tension: TensionMethod::Qpa,
            tension_ref: Arg::Text("min"),
            cable,
            coupling,
            payload_kg: 0.0,
            wrench: None,
        }
    }

    #[test]
    fn messages_name_the_option_per_frontend() {
        let e = tension_method("foo").unwrap_err();
        assert_eq!(
            e.reason(Frontend::Cli),
            "unknown tension method `foo` (expected dsa, qpa, cf, fcdf or icf)"
        );
        assert_eq!(
            e.message(Frontend::Python),
            "tension=: unknown tension method `foo` (expected dsa, qpa, cf, fcdf or icf)"
        );
        let e = coupling("tight").unwrap_err();
        assert_eq!(
            e.to_string(),
            "--coupling: unknown value `tight` (expected decoupled or coupled)"
        );
        let e = load(-1.0, None).unwrap_err();
        assert_eq!(e.option(), opt::PAYLOAD_KG);
        assert_eq!(
            e.message(Frontend::Python),
            "payload_kg=: must be a finite number ≥ 0, got -1"
        );
        let e = load(0.0, Some(Arg::Numbers(&[1.0, 2.0]))).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--wrench: expected 6 comma-separated numbers, got 2"
        );
    }

    #[test]
    fn settings_check_in_order() {
        let robot = builtin("tho8").unwrap();
        let s = options("elastic-catenary", "coupled")
            .settings(&robot)
            .unwrap();
        assert_eq!(s.cable, CableModel::ElasticCatenary);
        assert_eq!(s.coupling, Coupling::Coupled);
        // the cable model is checked before the load
        let mut o = options("rope", "decoupled");
        o.payload_kg = f64::NAN;
        assert_eq!(o.settings(&robot).unwrap_err().option(), opt::CABLE);
        let e = options("icspa:", "decoupled").settings(&robot).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--cable icspa:FILE: the model file is missing"
        );
        assert_eq!(
            e.message(Frontend::Python),
            "cable='icspa:FILE': the model file is missing"
        );
        let icspa = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/icspa.json");
        let text = format!("icspa:{icspa}");
        let e = options(&text, "coupled").settings(&robot).unwrap_err();
        assert_eq!(
            e.message(Frontend::Python),
            "coupling='coupled' needs a physical cable model: a surrogate predicts sag only, not the end-force direction"
        );
        let s = options(&text, "decoupled").settings(&robot).unwrap();
        assert!(s.surrogate.is_some());
        let cspa = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../models/cspa-tho8-qpa.json"
        );
        let text = format!("cspa:{cspa}");
        let mut o = options(&text, "decoupled");
        o.payload_kg = 5.0;
        assert_eq!(
            o.settings(&robot).unwrap_err().message(Frontend::Python),
            "cable='cspa:FILE': a CSPA model is trained for gravity alone; payload_kg=/wrench= change the tensions it learned (use icspa)"
        );
        o.payload_kg = 0.0;
        o.tension = TensionMethod::Dsa;
        assert_eq!(
            o.settings(&robot).unwrap_err().message(Frontend::Python),
            format!("cable='cspa:{cspa}': the model was trained with tension='qpa' (and its reference); this run uses tension='dsa'")
        );
    }

    #[test]
    fn lengths_and_guess() {
        let robot = builtin("tho8").unwrap();
        let e = lengths(Arg::Text("4,4,4"), &robot).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--lengths: robot tho8 has 8 cables, got 3 lengths"
        );
        assert_eq!(lengths(Arg::Numbers(&[4.0; 8]), &robot).unwrap(), [4.0; 8]);
        assert!(guess(None, &robot).unwrap().is_none());
        let e = guess(Some(Arg::Numbers(&[0.0, 0.0])), &robot).unwrap_err();
        assert_eq!(
            e.message(Frontend::Python),
            "guess=: expected 6 comma-separated numbers, got 2"
        );
        let planar = builtin("planar4").unwrap();
        let e = guess(Some(Arg::Text("0,0.5,1,0,0,0")), &planar).unwrap_err();
        assert_eq!(e.option(), opt::GUESS);
    }

    #[test]
    fn spread_starts_are_bounded() {
        assert_eq!(spread_starts(0).unwrap(), 0);
        assert_eq!(spread_starts(MAX_SPREAD_STARTS).unwrap(), MAX_SPREAD_STARTS);
        let e = spread_starts(MAX_SPREAD_STARTS + 1).unwrap_err();
        assert_eq!(
            e.message(Frontend::Cli),
            "--spread-starts: at most 10000 (each is about one more solve), got 10001"
        );
    }
}
