//! `cdpr view ROBOT (--pose … | --trajectory FILE.jsonl | --path …) --out scene.html`: a
//! self-contained 3D page of the robot with its cables' computed curves (crate `cdpr-view`;
//! cables over guide pulleys are drawn over their pulleys).

use std::path::{Path, PathBuf};

use clap::Args;
use serde_json::Value;

use cdpr::cable::CableModel;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::request;
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::Robot;
use cdpr_view::{NodeInput, SceneBuilder, SceneLabels, SceneSettings, SceneSummary};

use super::path::PathArgs;
use crate::args::TensionFlags;
use crate::error::{usage, CliError};

/// Arguments of `cdpr view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// A built-in robot name or a path to a robot .toml file.
    pub robot: String,
    /// One pose `x,y,z,rx,ry,rz` (m, rad): inverse kinematics with --tension/--cable/--coupling.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "x,y,z,rx,ry,rz",
        conflicts_with_all = ["trajectory", "path"]
    )]
    pub pose: Option<String>,
    /// Nodes from a file: the rows of `cdpr trajectory --format jsonl` or `cdpr ik --format
    /// jsonl` (pose, platform-end tensions, t_s, status); the curves are solved for those
    /// tensions with --cable.
    #[arg(long, value_name = "FILE.jsonl", conflicts_with = "path")]
    pub trajectory: Option<PathBuf>,
    /// `--path` is optional here (main.rs: `mut_arg`): one of --pose, --trajectory, --path.
    #[command(flatten)]
    pub path: PathArgs,
    #[command(flatten)]
    pub tension: TensionFlags,
    /// Cable model of the drawn curves: straight | elastic | catenary | elastic-catenary.
    #[arg(long, default_value = "catenary")]
    pub cable: String,
    /// Sag IK of --pose and --path: decoupled (thesis) | coupled (catenary end forces in the
    /// equilibrium).
    #[arg(long, default_value = "decoupled")]
    pub coupling: String,
    /// Points per cable curve, both ends included (3 to 257).
    #[arg(long, default_value_t = SceneSettings::default().curve_points)]
    pub curve_points: usize,
    /// The HTML file to write (one file, works offline).
    #[arg(long, value_name = "FILE.html")]
    pub out: PathBuf,
}

/// One node read or computed before drawing.
pub struct Node {
    time_s: Option<f64>,
    pose: [f64; 6],
    tensions_n: Vec<f64>,
    status: IkStatus,
    message: Option<String>,
}

/// Runs the command.
pub fn run(a: &ViewArgs) -> Result<(), CliError> {
    let robot = cdpr::model::load_robot(&a.robot)?;
    let model = request::cable_model(&a.cable).map_err(|e| match a.cable.split_once(':') {
        Some(("icspa" | "cspa", _)) => usage(
            "--cable: a surrogate predicts the sag only, not the cable's shape; draw with straight, elastic, catenary or elastic-catenary",
        ),
        _ => e.into(),
    })?;
    let coupling = request::coupling(&a.coupling)?;
    let settings = SceneSettings {
        curve_points: a.curve_points,
    };
    // Checked before the (possibly long) computation of the nodes.
    SceneBuilder::new(&robot, model, settings).map_err(|e| usage(format!("--{e}")))?;
    let (nodes, mut labels) = nodes(a, &robot, model, coupling)?;
    labels.title = format!("{} — {}", robot.name(), labels.source);
    let (page, s) = page(&robot, model, &nodes, labels, settings)?;
    std::fs::write(&a.out, &page)
        .map_err(|e| usage(format!("--out {}: cannot write: {e}", a.out.display())))?;
    eprintln!(
        "view: {} node(s) ({} not ok), {} cables × {} points, {} curve(s) not solved (drawn as chords); \
         largest deflection {:.3} mm (cable {}, node {}); {} ({:.1} MB)",
        s.nodes,
        s.failed_nodes,
        robot.cable_count(),
        a.curve_points,
        s.unsolved_cables,
        1e3 * s.max_deflection_m,
        s.max_deflection_cable,
        s.max_deflection_node,
        a.out.display(),
        page.len() as f64 / 1e6
    );
    Ok(())
}

/// The page of `nodes` drawn with `model`, and what it holds.
pub fn page(
    robot: &Robot,
    model: CableModel,
    nodes: &[Node],
    labels: SceneLabels,
    settings: SceneSettings,
) -> Result<(String, SceneSummary), CliError> {
    let mut builder =
        SceneBuilder::new(robot, model, settings).map_err(|e| usage(format!("--{e}")))?;
    for n in nodes {
        builder.push(&NodeInput {
            time_s: n.time_s,
            pose: n.pose,
            tensions_n: &n.tensions_n,
            status: n.status,
            message: n.message.as_deref(),
        });
    }
    let scene = builder.finish(labels);
    Ok((cdpr_view::page::html(&scene), scene.summary()))
}

/// Untimed nodes of `poses` with the IK's tensions (`settings.cable` solves the sag; a
/// coupled IK gives the tensions of the catenary structure matrix).
pub fn ik_nodes(robot: &Robot, poses: &[[f64; 6]], settings: PipelineSettings) -> Vec<Node> {
    let mut solver = Pipeline::new(robot, settings);
    poses
        .iter()
        .map(|p| {
            let report = solver.solve(robot, p);
            Node {
                time_s: None,
                pose: *p,
                tensions_n: solver.tension_solution().tensions_n.clone(),
                status: report.status,
                message: report.message,
            }
        })
        .collect()
}

/// The nodes of `--pose`, `--path` or `--trajectory`, and what they are.
fn nodes(
    a: &ViewArgs,
    robot: &Robot,
    model: CableModel,
    coupling: Coupling,
) -> Result<(Vec<Node>, SceneLabels), CliError> {
    let tension = a.tension.settings(robot.cable_count())?;
    let load = a.tension.load()?;
    let mut labels = SceneLabels {
        tension_method: tension.method.name().to_string(),
        coupling: coupling.name().to_string(),
        ..SceneLabels::default()
    };
    if let Some(pose) = &a.pose {
        let v = crate::args::parse_array::<6>(pose, "--pose")?;
        let settings = PipelineSettings {
            tension,
            cable: model,
            coupling,
            coupled: CoupledSettings::default(),
            warm_start: false,
            load,
            surrogate: None,
        };
        let node = ik_nodes(robot, &[v], settings).remove(0);
        if node.status == IkStatus::Error {
            return Err(usage(format!(
                "--pose: {}",
                node.message.unwrap_or_default()
            )));
        }
        labels.source = format!("pose {}", crate::output::pose_text(&v));
        return Ok((vec![node], labels));
    }
    if let Some(kind) = a.path.path {
        let (_, traj) = a.path.plan()?;
        let report = super::trajectory::solve(robot, &traj, tension, load, model, coupling)?;
        labels.source = format!(
            "{} path, {} nodes, {:.2} s",
            format!("{kind:?}").to_lowercase(),
            report.nodes.len(),
            traj.duration_s
        );
        let nodes = report
            .nodes
            .into_iter()
            .map(|n| Node {
                time_s: Some(n.time_s),
                pose: n.pose,
                tensions_n: n.tensions_n,
                status: n.status,
                message: n.message,
            })
            .collect();
        return Ok((nodes, labels));
    }
    if let Some(file) = &a.trajectory {
        let (nodes, method) = read_jsonl(file, robot)?;
        labels.tension_method = method.unwrap_or_default();
        labels.coupling = String::new();
        labels.source = format!(
            "{}, {} nodes",
            file.file_name().unwrap_or_default().to_string_lossy(),
            nodes.len()
        );
        return Ok((nodes, labels));
    }
    Err(usage(
        "give --pose x,y,z,rx,ry,rz, --trajectory FILE.jsonl or --path line|circle|polyline",
    ))
}

/// Reads the rows of `cdpr trajectory --format jsonl` (`tension_n` array, `t_s`) or `cdpr
/// ik --format jsonl` (`cables[].tension_n`); also returns the file's tension method if its
/// rows name one. A row that is not such an object is an error naming the line.
fn read_jsonl(file: &Path, robot: &Robot) -> Result<(Vec<Node>, Option<String>), CliError> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| usage(format!("--trajectory {}: {e}", file.display())))?;
    let m = robot.cable_count();
    let mut nodes = Vec::new();
    let mut method = None;
    for (k, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let at = |what: String| usage(format!("{}: line {}: {what}", file.display(), k + 1));
        let row: Value =
            serde_json::from_str(line).map_err(|e| at(format!("not a JSON object: {e}")))?;
        let pose = numbers(&row["pose"])
            .ok_or_else(|| at("`pose` must be an array of 6 numbers (null for NaN)".to_string()))?;
        let pose: [f64; 6] = pose
            .try_into()
            .map_err(|p: Vec<f64>| at(format!("`pose` has {} numbers, expected 6", p.len())))?;
        let tensions = match (&row["tension_n"], &row["cables"]) {
            (Value::Array(_), _) => numbers(&row["tension_n"]),
            (_, Value::Array(cables)) => cables.iter().map(|c| number(&c["tension_n"])).collect(),
            _ => None,
        }
        .ok_or_else(|| {
            at(
                "no tensions: expected a `tension_n` array (cdpr trajectory --format jsonl) \
                or `cables` objects with `tension_n` (cdpr ik --format jsonl)"
                    .to_string(),
            )
        })?;
        let status = match row["status"].as_str() {
            None => IkStatus::Ok,
            Some(s) => [IkStatus::Ok, IkStatus::Infeasible, IkStatus::Error]
                .into_iter()
                .find(|x| x.name() == s)
                .ok_or_else(|| {
                    at(format!(
                        "unknown status `{s}` (expected ok, infeasible or error)"
                    ))
                })?,
        };
        // A row the pipeline could not solve may carry no tensions (`ik`: `"cables":[]`).
        let tensions = if tensions.is_empty() && status != IkStatus::Ok {
            vec![f64::NAN; m]
        } else {
            tensions
        };
        if tensions.len() != m {
            return Err(at(format!(
                "{} tensions, but robot `{}` has {m} cables",
                tensions.len(),
                robot.name()
            )));
        }
        let time_s = match &row["t_s"] {
            Value::Null => None,
            t => Some(number(t).ok_or_else(|| at("`t_s` must be a number".to_string()))?),
        };
        if let Some(mth) = row["tension_method"].as_str() {
            method.get_or_insert_with(|| mth.to_string());
        }
        nodes.push(Node {
            time_s,
            pose,
            tensions_n: tensions,
            status,
            message: row["message"].as_str().map(String::from),
        });
    }
    if nodes.is_empty() {
        return Err(usage(format!("--trajectory {}: no rows", file.display())));
    }
    let timed = nodes.iter().filter(|n| n.time_s.is_some()).count();
    if timed != 0 && timed != nodes.len() {
        return Err(usage(format!(
            "--trajectory {}: {timed} of {} rows have `t_s`: give it on every row or on none",
            file.display(),
            nodes.len()
        )));
    }
    if let Some(w) = nodes.windows(2).position(|w| w[1].time_s < w[0].time_s) {
        return Err(usage(format!(
            "--trajectory {}: `t_s` decreases at row {}",
            file.display(),
            w + 2
        )));
    }
    Ok((nodes, method))
}

/// A JSON number, or NaN for `null` (how serde writes NaN); `None` for anything else.
fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Null => Some(f64::NAN),
        v => v.as_f64(),
    }
}

/// An array of [`number`]s.
fn numbers(v: &Value) -> Option<Vec<f64>> {
    v.as_array()?.iter().map(number).collect()
}
