//! The `pulleys` scenario (issue 16, SPEC §7.3): how much guiding pulleys matter, and how much
//! their coupling with sag does. A real robot — the platform on elastic-catenary cables that
//! run over swivelling pulleys (quasi-static plant: at every node the platform settles in the
//! equilibrium of the commanded unstrained lengths, [`cdpr::sag::sagging_fk`]) — follows a
//! path commanded by controllers that model the cables more or less completely:
//!
//! | controller | pulleys | cable |
//! |---|---|---|
//! | `neither` | ignored (cables from the entry points) | straight |
//! | `sag-only` | ignored | coupled elastic catenary |
//! | `pulleys-only` | modelled | elastic, no sag |
//! | `pulleys+elastic-trda` | modelled | decoupled elastic catenary |
//! | `pulleys+sag` | modelled | coupled elastic catenary (the plant's physics) |
//!
//! on a large robot (`large16` with 7.5 cm pulleys, vertical swivel axes) and a small one
//! (`tho8` with 3 cm pulleys on axes tilted 45°: the general-axis case), both from
//! `examples/robots/`.

use nalgebra::Vector3;

use crate::{Figure, Section, Series, Table};
use cdpr::cable::CableModel;
use cdpr::kinematics::FkStatus;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{sagging_fk, Coupling, SagFkSettings};
use cdpr::simulation::pose_error;
use cdpr::statics::Load;
use cdpr::tension::TensionSettings;
use cdpr::trajectory::{Path, Sampling, TimedPath, TrajectorySettings};
use cdpr::{ModelError, Pose, Robot};

/// The pulley robots of the scenario (the files in `examples/robots/`).
const LARGE: &str = include_str!("../../../examples/robots/large16-pulleys.toml");
const SMALL: &str = include_str!("../../../examples/robots/tho8-pulleys.toml");

/// One controller: whether its model has the pulleys, its cable model and coupling.
struct Controller {
    name: &'static str,
    pulleys: bool,
    cable: CableModel,
    coupling: Coupling,
}

const CONTROLLERS: [Controller; 5] = [
    Controller {
        name: "neither",
        pulleys: false,
        cable: CableModel::Straight,
        coupling: Coupling::Decoupled,
    },
    Controller {
        name: "sag-only",
        pulleys: false,
        cable: CableModel::ElasticCatenary,
        coupling: Coupling::Coupled,
    },
    Controller {
        name: "pulleys-only",
        pulleys: true,
        cable: CableModel::Elastic,
        coupling: Coupling::Decoupled,
    },
    Controller {
        name: "pulleys+elastic-trda",
        pulleys: true,
        cable: CableModel::ElasticCatenary,
        coupling: Coupling::Decoupled,
    },
    Controller {
        name: "pulleys+sag",
        pulleys: true,
        cable: CableModel::ElasticCatenary,
        coupling: Coupling::Coupled,
    },
];

/// The same robot without its pulleys (cables from the entry points): what a controller that
/// ignores them believes.
fn without_pulleys(robot: &Robot) -> Result<Robot, ModelError> {
    let mut spec = robot.spec().clone();
    spec.cable.pulley = None;
    for c in &mut spec.cables {
        c.pulley = None;
    }
    spec.name.push_str("-no-pulleys");
    Robot::from_spec(spec, robot.name())
}

struct Case {
    robot: Robot,
    path_name: &'static str,
    path: Path,
}

fn invalid(reason: String) -> ModelError {
    ModelError::Invalid {
        file: "pulleys".into(),
        field: "path".into(),
        reason,
    }
}

/// Per node of one controller: position error (m; NaN where the command or the plant
/// failed), and the commanded lengths.
struct Run {
    error_m: Vec<f64>,
    failed: usize,
}

fn run_controller(
    plant: &Robot,
    model: &Robot,
    c: &Controller,
    poses: &[Pose],
    progress: &mut dyn FnMut(),
) -> Run {
    let settings = PipelineSettings {
        tension: TensionSettings::default(),
        cable: c.cable,
        coupling: c.coupling,
        warm_start: true,
        ..PipelineSettings::default()
    };
    let mut ik = Pipeline::new(model, settings);
    let fk = SagFkSettings::default();
    let mut out = Run {
        error_m: Vec::with_capacity(poses.len()),
        failed: 0,
    };
    for pose in poses {
        let report = ik.solve(model, &pose.to_array());
        let err = if report.status == IkStatus::Ok {
            let lengths: Vec<f64> = report.cables.iter().map(|c| c.length_m).collect();
            match sagging_fk(
                plant,
                CableModel::ElasticCatenary,
                &lengths,
                &Load::default(),
                Some(pose),
                &fk,
            ) {
                Ok(s) if s.status == FkStatus::Converged => pose_error(pose, &s.pose).0,
                _ => f64::NAN,
            }
        } else {
            f64::NAN
        };
        if err.is_nan() {
            out.failed += 1;
        }
        out.error_m.push(err);
        progress();
    }
    out
}

fn max_rms(v: &[f64]) -> (f64, f64) {
    let ok: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if ok.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let max = ok.iter().copied().fold(0.0, f64::max);
    let rms = (ok.iter().map(|x| x * x).sum::<f64>() / ok.len() as f64).sqrt();
    (max, rms)
}

/// Runs the scenario.
pub(crate) fn pulleys(progress: &mut dyn FnMut(f64)) -> Result<Section, ModelError> {
    let large = Robot::from_toml(LARGE, "examples/robots/large16-pulleys.toml")?;
    let small = Robot::from_toml(SMALL, "examples/robots/tho8-pulleys.toml")?;
    let cases = [
        Case {
            robot: large,
            path_name: "circle Ø 5 m at (0, 0, 2), 5°",
            path: Path::Circle {
                center_m: Vector3::new(0.0, 0.0, 2.0),
                radius_m: 2.5,
                tilt_x_deg: 5.0,
                orientation_rad: Vector3::zeros(),
            },
        },
        Case {
            robot: small,
            path_name: "circle Ø 2 m at (0, 0, 1)",
            path: Path::Circle {
                center_m: Vector3::new(0.0, 0.0, 1.0),
                radius_m: 1.0,
                tilt_x_deg: 0.0,
                orientation_rad: Vector3::zeros(),
            },
        },
    ];
    let nodes = 126;
    let total = (cases.len() * CONTROLLERS.len() * nodes) as f64;
    let mut done = 0.0;
    let (mut rob, mut path_col, mut ctl_col) = (vec![], vec![], vec![]);
    let (mut pulley_col, mut cable_col) = (vec![], vec![]);
    let (mut max_col, mut rms_col, mut failed_col) = (vec![], vec![], vec![]);
    let mut rows = Vec::new();
    let mut figures = Vec::new();
    let mut node_tables = Vec::new();
    let mut wrap_notes = Vec::new();
    for case in &cases {
        let plant = &case.robot;
        let bare = without_pulleys(plant)?;
        let settings = TrajectorySettings {
            sampling: Sampling::Nodes(nodes),
            ..TrajectorySettings::default()
        };
        let timed = TimedPath::new(&case.path, &settings).map_err(|e| invalid(e.to_string()))?;
        let traj = timed
            .sample(settings.sampling)
            .map_err(|e| invalid(e.to_string()))?;
        let poses: Vec<Pose> = traj.samples.iter().map(|s| s.pose).collect();
        // How much the pulleys change the straight lengths along the path.
        let (mut max_wrap, mut max_diff) = (0.0_f64, 0.0_f64);
        {
            let mut a = cdpr::StraightIk::new(plant);
            let mut b = cdpr::StraightIk::new(&bare);
            for p in &poses {
                if a.compute(plant, p).is_ok() && b.compute(&bare, p).is_ok() {
                    for i in 0..plant.cable_count() {
                        max_wrap = max_wrap.max(a.wrap_m[i]);
                        let d = a.chord_m[i] + a.wrap_m[i] - b.chord_m[i];
                        max_diff = max_diff.max(d.abs());
                    }
                }
            }
        }
        wrap_notes.push(format!(
            "`{}`: wrap up to {:.1} mm, straight length changed by up to {:.1} mm",
            plant.name(),
            max_wrap * 1e3,
            max_diff * 1e3
        ));
        let x: Vec<f64> = (0..nodes)
            .map(|k| 360.0 * k as f64 / nodes as f64)
            .collect();
        let mut series = Vec::new();
        let mut node_table = Table::new(format!("pulleys-{}", plant.name()));
        node_table.num("node", (0..nodes).map(|k| k as f64).collect());
        node_table.num("position_deg", x.clone());
        for c in &CONTROLLERS {
            let model = if c.pulleys { plant } else { &bare };
            let run = run_controller(plant, model, c, &poses, &mut || {
                done += 1.0;
                progress(done / total);
            });
            let (max, rms) = max_rms(&run.error_m);
            rob.push(plant.name().to_string());
            path_col.push(case.path_name.to_string());
            ctl_col.push(c.name.to_string());
            pulley_col.push(if c.pulleys { "modelled" } else { "ignored" }.to_string());
            let cable = match c.coupling {
                Coupling::Coupled if c.cable.is_heavy() => format!("{} (coupled)", c.cable.name()),
                _ => c.cable.name().to_string(),
            };
            rows.push(format!(
                "| {} | {} | {} | {} | {:.3} | {:.3} | {} |",
                plant.name(),
                c.name,
                pulley_col.last().unwrap(),
                cable,
                max * 1e3,
                rms * 1e3,
                run.failed
            ));
            cable_col.push(cable);
            max_col.push(max * 1e3);
            rms_col.push(rms * 1e3);
            failed_col.push(run.failed as f64);
            let mm: Vec<f64> = run.error_m.iter().map(|e| e * 1e3).collect();
            node_table.num(format!("position_error_{}_mm", c.name), mm.clone());
            series.push(Series::line(c.name, x.clone(), mm));
        }
        node_tables.push(node_table);
        figures.push(Figure {
            name: format!("pulleys-{}", plant.name()),
            title: format!(
                "{}, {}: position error of the pulley + sag plant per controller",
                plant.name(),
                case.path_name
            ),
            x_label: "position on the circle (deg)".into(),
            y_label: "position error (mm)".into(),
            series,
        });
    }
    let mut table = Table::new("pulleys");
    table.text("robot", rob);
    table.text("path", path_col);
    table.text("controller", ctl_col);
    table.text("pulleys", pulley_col);
    table.text("cable_model", cable_col);
    table.num("max_position_error_mm", max_col);
    table.num("rms_position_error_mm", rms_col);
    table.num("failed_nodes", failed_col);
    let text = format!(
        "Guiding pulleys (SPEC §7.3). The plant is the platform (80 kg) on elastic-catenary \
         cables running over swivelling pulleys, quasi-static: at each of 126 nodes of the path \
         it settles where the commanded unstrained lengths put it (sagging forward kinematics \
         over the pulleys: each free span is a catenary leaving its pulley along the pulley's \
         tangent, the wrapped part stretched by the span's anchor-end tension). The controllers \
         command lengths from models that ignore or include the pulleys and the sag; `qpa` \
         tensions (τ_ref = τ_min). Robots: `large16-pulleys` (16 m frame, 7.5 cm pulleys, \
         vertical swivel axes) and `tho8-pulleys` (5 m frame, 3 cm pulleys, axes tilted 45° — \
         the general-axis solve), from `examples/robots/`. {}.\n\n\
         | robot | controller | pulleys | cable model | max error (mm) | RMS error (mm) | failed nodes |\n\
         |---|---|---|---|---|---|---|\n{}\n\n\
         Ignoring the pulleys costs as much as (on the large robot, more than) ignoring the sag: \
         the wrap and the moved exit point change every length by millimetres to centimetres. \
         Modelling the pulleys without the sag leaves the sag error; the decoupled elastic \
         catenary over the pulleys leaves the decoupling's equilibrium error; modelling both, \
         coupled, reproduces the plant (error at solver round-off).\n",
        wrap_notes.join("; "),
        rows.join("\n")
    );
    let mut tables = vec![table];
    tables.extend(node_tables);
    Ok(Section {
        heatmaps: Vec::new(),
        name: "pulleys".into(),
        title:
            "Pulleys — position error when the controller ignores or models the pulleys and the sag"
                .into(),
        text,
        tables,
        figures,
    })
}
