//! `cdpr trajectory ROBOT --path … --tension METHOD --cable MODEL …`: inverse dynamics along
//! a path, one row per node, and a summary (duration, continuity per tension method) on
//! stderr.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde::Serialize;

use cdpr::cable::CableModel;
use cdpr::pipeline::IkStatus;
use cdpr::pipeline::PipelineSettings;
use cdpr::sag::Coupling;
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionSettings};
use cdpr::trajectory::{
    DynamicsNode, DynamicsReport, InverseDynamics, InverseDynamicsSettings, Trajectory,
};
use cdpr::Robot;

use super::ik::{parse_cable, parse_coupling};
use super::path::PathArgs;
use super::POSE_COLUMNS;
use crate::args::{Format, TensionFlags};
use crate::error::{usage, CliError};
use crate::output::{num, Emitter, Report};

/// Row output format of `trajectory` and `simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RowFormat {
    /// Comma-separated values with a header, one row per node.
    Csv,
    /// One JSON object per node.
    Jsonl,
}

impl RowFormat {
    /// The emitter format.
    pub fn format(self) -> Format {
        match self {
            RowFormat::Csv => Format::Csv,
            RowFormat::Jsonl => Format::Jsonl,
        }
    }
}

/// Arguments of `cdpr trajectory`.
#[derive(Debug, Args)]
pub struct TrajectoryArgs {
    /// A built-in robot name or a path to a robot .toml file.
    pub robot: String,
    #[command(flatten)]
    pub path: PathArgs,
    #[command(flatten)]
    pub tension: TensionFlags,
    /// Cable model: straight | elastic | catenary | elastic-catenary.
    #[arg(long, default_value = "straight")]
    pub cable: String,
    /// Sag IK: decoupled (thesis) | coupled (catenary end forces in the equilibrium).
    #[arg(long, default_value = "decoupled")]
    pub coupling: String,
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    pub format: RowFormat,
    /// Write the rows to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// One node of the trajectory output.
#[derive(Debug, Serialize)]
struct Row<'a> {
    node: usize,
    t_s: f64,
    pose: [f64; 6],
    status: IkStatus,
    #[serde(skip_serializing_if = "Option::is_none")]
    message: Option<&'a str>,
    residual_n: f64,
    tension_n: &'a [f64],
    length_m: &'a [f64],
    chord_m: &'a [f64],
    cable_speed_m_s: &'a [f64],
    motor_angle_rad: &'a [f64],
    motor_speed_rad_s: &'a [f64],
}

const PER_CABLE: [&str; 6] = [
    "tension_n",
    "length_m",
    "chord_m",
    "cable_speed_m_s",
    "motor_angle_rad",
    "motor_speed_rad_s",
];

impl Row<'_> {
    fn of(k: usize, n: &DynamicsNode) -> Row<'_> {
        Row {
            node: k,
            t_s: n.time_s,
            pose: n.pose,
            status: n.status,
            message: n.message.as_deref(),
            residual_n: n.residual_n,
            tension_n: &n.tensions_n,
            length_m: &n.length_m,
            chord_m: &n.chord_m,
            cable_speed_m_s: &n.chord_speed_m_s,
            motor_angle_rad: &n.motor_angle_rad,
            motor_speed_rad_s: &n.motor_speed_rad_s,
        }
    }
}

/// `name_0, …, name_{m−1}` for each per-cable quantity.
pub fn per_cable_header(names: &[&str], m: usize) -> Vec<String> {
    names
        .iter()
        .flat_map(|n| (0..m).map(move |i| format!("{n}_{i}")))
        .collect()
}

/// The status as its JSON string.
pub fn status_text<S: Serialize>(s: &S) -> String {
    serde_json::to_value(s)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}

impl Report for Row<'_> {
    fn csv_header(&self) -> Vec<String> {
        let mut h: Vec<String> = ["node", "t"]
            .into_iter()
            .chain(POSE_COLUMNS)
            .chain(["status"])
            .map(String::from)
            .collect();
        h.push("residual_n".into());
        h.extend(per_cable_header(&PER_CABLE, self.tension_n.len()));
        h.push("message".into());
        h
    }

    fn csv_rows(&self, _row: usize) -> Vec<Vec<String>> {
        let mut v = vec![self.node.to_string(), num(self.t_s)];
        v.extend(self.pose.iter().map(|x| num(*x)));
        v.push(status_text(&self.status));
        v.push(num(self.residual_n));
        for col in [
            self.tension_n,
            self.length_m,
            self.chord_m,
            self.cable_speed_m_s,
            self.motor_angle_rad,
            self.motor_speed_rad_s,
        ] {
            v.extend(col.iter().map(|x| num(*x)));
        }
        v.push(self.message.unwrap_or("").replace(',', ";"));
        vec![v]
    }

    fn table(&self) -> String {
        String::new()
    }
}

/// Inverse dynamics of `traj` with the given tensions, load, cable model and coupling.
fn solve(
    robot: &Robot,
    traj: &Trajectory,
    tension: TensionSettings,
    load: Load,
    cable: CableModel,
    coupling: Coupling,
) -> Result<DynamicsReport, CliError> {
    let settings = InverseDynamicsSettings {
        pipeline: PipelineSettings {
            tension,
            cable,
            coupling,
            load,
            ..PipelineSettings::default()
        },
        home_length_m: None,
    };
    let mut id = InverseDynamics::new(robot, settings).map_err(|e| usage(e.to_string()))?;
    Ok(id.solve(robot, traj))
}

/// Runs the command.
pub fn run(a: &TrajectoryArgs) -> Result<(), CliError> {
    let robot = cdpr::model::load_robot(&a.robot)?;
    let cable = parse_cable(&a.cable)?;
    let coupling = parse_coupling(&a.coupling)?;
    let tension = a.tension.settings(robot.cable_count())?;
    let load = a.tension.load()?;
    let (_, traj) = a.path.plan()?;
    let start = std::time::Instant::now();
    let report = solve(&robot, &traj, tension.clone(), load, cable, coupling)?;
    let elapsed = start.elapsed().as_secs_f64();
    let mut out = Emitter::to_file(a.format.format(), false, a.out.as_deref())?;
    for (k, n) in report.nodes.iter().enumerate() {
        out.emit(&Row::of(k, n))?;
    }
    out.finish()?;
    // Continuity of every tension method on the same trajectory (straight cables: the
    // decoupled tensions do not depend on the cable model).
    let mut by_method = Vec::new();
    for method in TensionMethod::ALL {
        let t = TensionSettings {
            method,
            reference: tension.reference.clone(),
        };
        let r = solve(
            &robot,
            &traj,
            t,
            load,
            CableModel::Straight,
            Coupling::Decoupled,
        )?;
        by_method.push(format!(
            "{} {:.3} N{}",
            method.name(),
            r.max_tension_step_n,
            if r.failed_nodes > 0 {
                format!(" ({} infeasible nodes)", r.failed_nodes)
            } else {
                String::new()
            }
        ));
    }
    let worst = report
        .max_tension_step_per_cable_n
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |b, (i, &s)| if s > b.1 { (i, s) } else { b });
    eprintln!(
        "trajectory: {} nodes over {:.3} s, {:.3} m; tension {} cable {}: {} failed nodes; \
         continuity max |Δτ| = {:.3} N (cable {}); {:.1} ms",
        report.nodes.len(),
        traj.duration_s,
        traj.length_m,
        report.tension_method,
        cable_label(&report),
        report.failed_nodes,
        report.max_tension_step_n,
        worst.0,
        elapsed * 1e3
    );
    eprintln!(
        "continuity by tension method (straight A): {}",
        by_method.join(", ")
    );
    Ok(())
}

/// The cable model as the summary names it: `elastic-catenary (coupled)` for a coupled run.
fn cable_label(report: &DynamicsReport) -> String {
    match report.coupling {
        Coupling::Coupled => format!("{} (coupled)", report.cable_model),
        Coupling::Decoupled => report.cable_model.to_string(),
    }
}
