//! The `sensitivity` scenario: what drives cable sag and the platform's position error.
//!
//! One-factor sweeps on `tho8` and `large16` (cable material and diameter, payload, tension
//! method, minimum tension), a family of robots with `tho8`'s geometry scaled to frames of
//! 4–32 m, and a two-factor sweep (frame size × cable diameter). Every setting is measured
//! along its reference circle: TRDA sag (decoupled inextensible catenary), elastic
//! elongation (decoupled elastic catenary), the quasi-static position error with each
//! compensation, and the feasible fraction of the path. Settings run in parallel (rayon).

use std::sync::mpsc;

use nalgebra::Vector3;
use rayon::prelude::*;

use crate::circles::{circle_poses, CircleSpec, FIG4_21, LARGE16};
use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::simulation::{simulate, Compensation, SimulationMode, SimulationSettings};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::trajectory::{Path, Sampling, TimedPath, TrajectorySettings};
use cdpr::{ModelError, Robot, RobotSpec};

/// Nodes per reference circle in the study (fewer than the thesis' 126, to keep it fast).
pub const STUDY_NODES: usize = 36;

/// Frame sizes (m) of the scaled `tho8` family.
pub const FRAMES_M: [f64; 4] = [4.0, 8.0, 16.0, 32.0];

/// Frame size of `tho8` itself, m (its anchors span 5 m).
pub const THO8_FRAME_M: f64 = 5.0;

cdpr::named_enum! {
    /// A factor of the study (the names are the `factor` column of `sensitivity.csv`).
    pub enum Factor: "sensitivity factor" {
        /// Cable diameter, mm.
        DiameterMm = "diameter_mm",
        /// Cable material (`steel`, `dyneema`).
        Material = "material",
        /// Payload at the platform origin, kg.
        PayloadKg = "payload_kg",
        /// Tension method and reference (the names of [`tension_methods`]).
        TensionMethod = "tension_method",
        /// Minimum cable tension, N.
        TensionMinN = "tension_min_n",
        /// Frame size of the scaled `tho8` family, m.
        FrameM = "frame_m",
    }
}

/// The level of a factor: a number in the factor's unit, or a name.
#[derive(Debug, Clone, PartialEq)]
pub enum Level {
    /// A number (mm, kg, N or m: see [`Factor`]).
    Number(f64),
    /// A name (a material or a tension method).
    Name(&'static str),
}

impl Level {
    /// The number, or NaN for a name.
    pub fn number(&self) -> f64 {
        match self {
            Level::Number(v) => *v,
            Level::Name(_) => f64::NAN,
        }
    }
}

impl std::fmt::Display for Level {
    /// A number as Rust writes it (`2`, `0.5`), a name as it is.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Level::Number(v) => write!(f, "{v}"),
            Level::Name(n) => f.write_str(n),
        }
    }
}

/// A factor at a level.
#[derive(Debug, Clone, PartialEq)]
pub struct FactorLevel {
    /// The factor.
    pub factor: Factor,
    /// Its level.
    pub level: Level,
}

/// One setting of the study: a robot, a circle, tensions and a payload, and the factor
/// levels it stands for.
#[derive(Debug, Clone)]
pub struct Setting {
    /// Robot label (`tho8`, `large16`, `scaled`).
    pub robot: String,
    /// The robot's description.
    pub spec: RobotSpec,
    /// The reference circle (its `robot` field is not used).
    pub circle: CircleSpec,
    /// Tension method and reference of the IK and of the commands.
    pub tension: TensionSettings,
    /// Payload at the platform origin, kg.
    pub payload_kg: f64,
    /// The swept factor and its level.
    pub factor: FactorLevel,
    /// The second factor of a two-factor sweep (`None` for one-factor sweeps).
    pub second: Option<FactorLevel>,
}

impl Setting {
    /// Whether this setting is `factor` at `level` (any second factor).
    pub fn is(&self, factor: Factor, level: &Level) -> bool {
        self.factor.factor == factor && self.factor.level == *level
    }

    /// The second factor's level if it is `factor`.
    pub fn second_level(&self, factor: Factor) -> Option<&Level> {
        self.second
            .as_ref()
            .filter(|s| s.factor == factor)
            .map(|s| &s.level)
    }
}

/// What was measured for one setting (lengths in m; NaN: not available).
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// Largest `sag_correction_m` (TRDA, inextensible catenary, decoupled), any cable and node.
    pub sag_max_m: f64,
    /// RMS `sag_correction_m` over all cables and feasible nodes.
    pub sag_rms_m: f64,
    /// Largest elastic elongation (decoupled elastic catenary).
    pub elongation_max_m: f64,
    /// Largest quasi-static position error per compensation, in [`Compensation::ALL`] order.
    pub error_max_m: [f64; 4],
    /// RMS quasi-static position error per compensation, in [`Compensation::ALL`] order.
    pub error_rms_m: [f64; 4],
    /// Fraction of the path's nodes whose IK (catenary, decoupled) is feasible.
    pub feasible_fraction: f64,
}

/// `spec` with every cable of `material` and `diameter_m` (per-cable overrides removed).
pub fn with_cable(spec: &RobotSpec, material: &str, diameter_m: f64) -> RobotSpec {
    let mut s = spec.clone();
    s.cable.material = Some(material.to_string());
    s.cable.diameter_m = Some(diameter_m);
    s.cable.linear_density_kg_per_m = None;
    s.cable.youngs_modulus_pa = None;
    for c in &mut s.cables {
        c.material = None;
        c.diameter_m = None;
        c.linear_density_kg_per_m = None;
        c.youngs_modulus_pa = None;
    }
    s
}

/// `spec` with minimum cable tension `tension_min_n` (per-cable overrides removed).
pub fn with_tension_min(spec: &RobotSpec, tension_min_n: f64) -> RobotSpec {
    let mut s = spec.clone();
    s.cable.tension_min_n = Some(tension_min_n);
    for c in &mut s.cables {
        c.tension_min_n = None;
    }
    s
}

/// `spec` with anchors and attachments scaled by `factor` (same platform and cables).
pub fn scaled(spec: &RobotSpec, factor: f64) -> RobotSpec {
    let mut s = spec.clone();
    for c in &mut s.cables {
        c.anchor_m = c.anchor_m.map(|v| v * factor);
        c.attachment_m = c.attachment_m.map(|v| v * factor);
    }
    s.name = format!("{}-x{factor}", spec.name);
    s
}

/// The `FIG4_21` circle scaled with the frame (`frame_m / 5 m`), [`STUDY_NODES`] nodes.
pub fn scaled_circle(frame_m: f64) -> CircleSpec {
    let k = frame_m / THO8_FRAME_M;
    CircleSpec {
        center_m: FIG4_21.center_m.map(|v| v * k),
        radius_m: FIG4_21.radius_m * k,
        nodes: STUDY_NODES,
        ..FIG4_21
    }
}

fn builtin_spec(name: &str) -> Result<RobotSpec, ModelError> {
    builtin(name)
        .map(|r| r.spec().clone())
        .ok_or_else(|| ModelError::UnknownRobot {
            name: name.into(),
            builtins: cdpr::model::builtin_names().join(", "),
        })
}

fn qpa_min() -> TensionSettings {
    TensionSettings {
        method: TensionMethod::Qpa,
        reference: TensionReference::Min,
    }
}

/// The tension methods of the study: label and settings.
pub fn tension_methods() -> Vec<(&'static str, TensionSettings)> {
    let t = |method, reference| TensionSettings { method, reference };
    vec![
        ("dsa", t(TensionMethod::Dsa, TensionReference::Min)),
        ("qpa-min", t(TensionMethod::Qpa, TensionReference::Min)),
        ("qpa-mid", t(TensionMethod::Qpa, TensionReference::Mid)),
        ("cf", t(TensionMethod::ClosedForm, TensionReference::Min)),
        (
            "icf",
            t(TensionMethod::ImprovedClosedForm, TensionReference::Min),
        ),
    ]
}

/// All settings of the study (one-factor sweeps on `tho8` and `large16`, the frame-size
/// sweep of the scaled family and the frame × diameter sweep).
pub fn settings() -> Result<Vec<Setting>, ModelError> {
    let tho8 = builtin_spec("tho8")?;
    let large16 = builtin_spec("large16")?;
    let tho8_circle = scaled_circle(THO8_FRAME_M);
    let large16_circle = CircleSpec {
        nodes: STUDY_NODES,
        ..LARGE16
    };
    let mut out = Vec::new();
    for (label, base, circle) in [
        ("tho8", &tho8, tho8_circle),
        ("large16", &large16, large16_circle),
    ] {
        let one = |spec: RobotSpec, factor: Factor, level: Level| Setting {
            robot: label.into(),
            spec,
            circle,
            tension: qpa_min(),
            payload_kg: 0.0,
            factor: FactorLevel { factor, level },
            second: None,
        };
        for material in ["steel", "dyneema"] {
            for d_mm in [2.0, 4.0, 6.0, 8.0] {
                let mut s = one(
                    with_cable(base, material, d_mm * 1e-3),
                    Factor::DiameterMm,
                    Level::Number(d_mm),
                );
                s.second = Some(FactorLevel {
                    factor: Factor::Material,
                    level: Level::Name(material),
                });
                out.push(s);
            }
        }
        for payload in [0.0, 25.0, 50.0, 100.0] {
            let mut s = one(base.clone(), Factor::PayloadKg, Level::Number(payload));
            s.payload_kg = payload;
            out.push(s);
        }
        for (name, t) in tension_methods() {
            let mut s = one(base.clone(), Factor::TensionMethod, Level::Name(name));
            s.tension = t;
            out.push(s);
        }
        for tmin in [10.0, 50.0, 100.0, 200.0] {
            out.push(one(
                with_tension_min(base, tmin),
                Factor::TensionMinN,
                Level::Number(tmin),
            ));
        }
    }
    for frame in FRAMES_M {
        let spec = scaled(&tho8, frame / THO8_FRAME_M);
        let one = |spec: RobotSpec, second: Option<FactorLevel>| Setting {
            robot: "scaled".into(),
            spec,
            circle: scaled_circle(frame),
            tension: qpa_min(),
            payload_kg: 0.0,
            factor: FactorLevel {
                factor: Factor::FrameM,
                level: Level::Number(frame),
            },
            second,
        };
        out.push(one(spec.clone(), None));
        for d_mm in [2.0, 4.0, 6.0, 8.0] {
            out.push(one(
                with_cable(&spec, "steel", d_mm * 1e-3),
                Some(FactorLevel {
                    factor: Factor::DiameterMm,
                    level: Level::Number(d_mm),
                }),
            ));
        }
    }
    Ok(out)
}

fn ik(settings: &Setting, cable: CableModel) -> PipelineSettings {
    PipelineSettings {
        tension: settings.tension.clone(),
        cable,
        coupling: Coupling::Decoupled,
        coupled: CoupledSettings::default(),
        load: Load {
            payload_kg: settings.payload_kg,
            wrench: [0.0; 6],
        },
        warm_start: false,
        surrogate: None,
    }
}

/// Per node: feasible, and the per-cable values `pick` takes from the report.
fn along(
    robot: &Robot,
    poses: &[[f64; 6]],
    settings: PipelineSettings,
    pick: fn(&cdpr::pipeline::CableReport) -> f64,
) -> (usize, Vec<f64>) {
    let mut solver = Pipeline::new(robot, settings);
    let mut report = solver.solve(robot, &poses[0]);
    let mut ok = 0;
    let mut values = Vec::new();
    for p in poses {
        solver.solve_into(robot, p, &mut report);
        if report.status == IkStatus::Ok {
            ok += 1;
            values.extend(report.cables.iter().map(pick));
        }
    }
    (ok, values)
}

fn max_abs(v: &[f64]) -> f64 {
    let m = v
        .iter()
        .filter(|x| x.is_finite())
        .map(|x| x.abs())
        .fold(f64::NEG_INFINITY, f64::max);
    if m.is_finite() {
        m
    } else {
        f64::NAN
    }
}

fn rms(v: &[f64]) -> f64 {
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if f.is_empty() {
        return f64::NAN;
    }
    (f.iter().map(|x| x * x).sum::<f64>() / f.len() as f64).sqrt()
}

/// Measures one setting along its circle. `with_plant`: also simulate the quasi-static
/// plant for every compensation (otherwise the errors are NaN).
pub fn measure(setting: &Setting, with_plant: bool) -> Result<Metrics, ModelError> {
    let robot = Robot::from_spec(setting.spec.clone(), &setting.spec.name)?;
    let poses = circle_poses(&setting.circle);
    if poses.is_empty() {
        return Err(ModelError::Invalid {
            file: "sensitivity".into(),
            field: "circle".into(),
            reason: "the circle could not be planned".into(),
        });
    }
    let (ok, sag) = along(&robot, &poses, ik(setting, CableModel::Catenary), |c| {
        c.sag_correction_m
    });
    let (_, elong) = along(
        &robot,
        &poses,
        ik(setting, CableModel::ElasticCatenary),
        |c| c.elongation_m,
    );
    let mut error_max_m = [f64::NAN; 4];
    let mut error_rms_m = [f64::NAN; 4];
    if with_plant {
        let c = &setting.circle;
        let path = Path::Circle {
            center_m: Vector3::from(c.center_m),
            radius_m: c.radius_m,
            tilt_x_deg: c.tilt_x_deg,
            orientation_rad: Vector3::zeros(),
        };
        let ts = TrajectorySettings {
            sampling: Sampling::Nodes(c.nodes),
            ..TrajectorySettings::default()
        };
        let invalid = |e: cdpr::TrajectoryError| ModelError::Invalid {
            file: "sensitivity".into(),
            field: "path".into(),
            reason: e.to_string(),
        };
        let timed = TimedPath::new(&path, &ts).map_err(invalid)?;
        let nodes = timed.sample(ts.sampling).map_err(invalid)?;
        for (k, comp) in Compensation::ALL.iter().enumerate() {
            let s = SimulationSettings {
                compensation: *comp,
                tension: setting.tension.clone(),
                load: Load {
                    payload_kg: setting.payload_kg,
                    wrench: [0.0; 6],
                },
                mode: SimulationMode::QuasiStatic,
                ..SimulationSettings::default()
            };
            if let Ok(r) = simulate(&robot, &timed, &nodes, &s) {
                error_max_m[k] = r.summary.max_position_error_m;
                error_rms_m[k] = r.summary.rms_position_error_m;
            }
        }
    }
    Ok(Metrics {
        sag_max_m: max_abs(&sag),
        sag_rms_m: rms(&sag),
        elongation_max_m: max_abs(&elong),
        error_max_m,
        error_rms_m,
        feasible_fraction: ok as f64 / poses.len() as f64,
    })
}

/// Measures all `settings` in parallel; `progress` gets the completed fraction (called on
/// the caller's thread).
pub fn measure_all(
    settings: &[Setting],
    with_plant: bool,
    progress: &mut dyn FnMut(f64),
) -> Result<Vec<Metrics>, ModelError> {
    let n = settings.len().max(1);
    let (tx, rx) = mpsc::channel::<()>();
    std::thread::scope(|scope| {
        let worker = scope.spawn(move || {
            settings
                .par_iter()
                .map_with(tx, |tx, s| {
                    let m = measure(s, with_plant);
                    // The receiver outlives the workers; a failed send only loses a tick.
                    let _ = tx.send(());
                    m
                })
                .collect::<Result<Vec<Metrics>, ModelError>>()
        });
        let mut done = 0;
        for () in rx.iter() {
            done += 1;
            progress(done as f64 / n as f64);
        }
        worker.join().unwrap_or_else(|_| {
            Err(ModelError::Invalid {
                file: "sensitivity".into(),
                field: "worker".into(),
                reason: "a sweep thread panicked".into(),
            })
        })
    })
}
