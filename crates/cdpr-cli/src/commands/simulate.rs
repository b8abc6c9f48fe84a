//! `cdpr simulate ROBOT --path … --tension METHOD --compensation … [--quasi-static]`: the
//! accuracy simulation, one row per node, and a summary on stderr comparing the chosen
//! compensation with none.

use std::path::PathBuf;

use std::path::Path;
use std::sync::Arc;

use cdpr::error::clip;
use cdpr::surrogate::SagPredictor;
use clap::Args;

use super::surrogate_io::load_model;

use cdpr::simulation::{
    simulate, Compensation, SimulationMode, SimulationNode, SimulationReport, SimulationSettings,
};
use cdpr::Robot;

use super::path::PathArgs;
use super::trajectory::{per_cable_header, status_text, RowFormat};
use super::POSE_COLUMNS;
use crate::args::TensionFlags;
use crate::error::{usage, CliError};
use crate::output::{num, Emitter, Report};

/// Arguments of `cdpr simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// A built-in robot name or a path to a robot .toml file.
    pub robot: String,
    #[command(flatten)]
    pub path: PathArgs,
    #[command(flatten)]
    pub tension: TensionFlags,
    /// Commanded lengths: none (chords) | trda (decoupled inextensible catenary, the thesis) |
    /// elastic-trda (decoupled elastic catenary) | coupled (coupled elastic catenary) |
    /// icspa:FILE | cspa:FILE (surrogates).
    #[arg(long, default_value = "trda")]
    pub compensation: String,
    /// Quasi-static plant (static equilibrium at every node) instead of the closed-loop
    /// dynamic one.
    #[arg(long)]
    pub quasi_static: bool,
    /// Integration step and control period of the dynamic plant (s).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub step_s: f64,
    /// Do not also run the uncompensated (none) baseline for the summary.
    #[arg(long)]
    pub no_baseline: bool,
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    pub format: RowFormat,
    /// Write the rows to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Parses `--compensation`: a physical model, or `icspa:FILE|cspa:FILE` (the thesis' `trda`
/// with the surrogate in place of the per-cable TRDA solve).
pub fn parse_compensation(s: &str) -> Result<(Compensation, Option<Arc<SagPredictor>>), CliError> {
    if let Some((kind, file)) = s.split_once(':') {
        if kind == "icspa" || kind == "cspa" {
            if file.is_empty() {
                return Err(usage(format!(
                    "--compensation {kind}:FILE needs a model file"
                )));
            }
            let model = load_model(Path::new(file))?;
            let is_cspa = matches!(model, SagPredictor::Cspa(_));
            if is_cspa != (kind == "cspa") {
                return Err(usage(format!(
                    "--compensation {s}: {file} is a {} model, not {kind}",
                    model.name()
                )));
            }
            return Ok((Compensation::Trda, Some(Arc::new(model))));
        }
    }
    let c = s.parse::<Compensation>().ok().ok_or_else(|| {
        let s = clip(s);
        usage(format!(
            "--compensation: unknown value `{s}` (expected none, trda, elastic-trda, coupled, \
             icspa:FILE or cspa:FILE)"
        ))
    })?;
    Ok((c, None))
}

struct Row<'a>(&'a SimulationNode);

const PER_CABLE: [&str; 4] = [
    "commanded_length_m",
    "actual_length_m",
    "planned_tension_n",
    "tension_n",
];

impl serde::Serialize for Row<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(s)
    }
}

impl Report for Row<'_> {
    fn csv_header(&self) -> Vec<String> {
        let mut h: Vec<String> = ["node", "t", "status"].map(String::from).to_vec();
        h.extend(POSE_COLUMNS.map(|p| format!("{p}_desired")));
        h.extend(POSE_COLUMNS.map(String::from));
        h.push("position_error_m".into());
        h.push("orientation_error_rad".into());
        h.extend(per_cable_header(&PER_CABLE, self.0.tension_n.len()));
        h.push("message".into());
        h
    }

    fn csv_rows(&self, _row: usize) -> Vec<Vec<String>> {
        let n = self.0;
        let mut v = vec![n.node.to_string(), num(n.time_s), status_text(&n.status)];
        v.extend(n.desired.iter().chain(&n.actual).map(|x| num(*x)));
        v.push(num(n.position_error_m));
        v.push(num(n.orientation_error_rad));
        for col in [
            &n.commanded_length_m,
            &n.actual_length_m,
            &n.planned_tension_n,
            &n.tension_n,
        ] {
            v.extend(col.iter().map(|x| num(*x)));
        }
        v.push(n.message.as_deref().unwrap_or("").replace(',', ";"));
        vec![v]
    }

    fn table(&self) -> String {
        String::new()
    }
}

/// `v × 1000` with four decimals, or in scientific notation below 1e-4 (e.g. the coupled
/// model's 1e-9 m errors stay visible).
fn milli(v: f64) -> String {
    let x = v * 1e3;
    if x != 0.0 && x.abs() < 1e-4 {
        format!("{x:.2e}")
    } else {
        format!("{x:.4}")
    }
}

fn summary_line(r: &SimulationReport, seconds: f64) -> String {
    let s = &r.summary;
    format!(
        "  {:<13} max {:>9} mm  rms {:>9} mm  max orientation {:>9} mrad  failed {}/{}  ({:.2} s{})",
        r.compensation,
        milli(s.max_position_error_m),
        milli(s.rms_position_error_m),
        milli(s.max_orientation_error_rad),
        s.failed_nodes,
        s.nodes,
        seconds,
        if r.steps > 0 {
            let simulated_s = r.steps as f64 * r.step_s;
            format!(
                ", {} steps of {} ms, real-time factor {:.0}×",
                r.steps,
                r.step_s * 1e3,
                simulated_s / seconds
            )
        } else {
            String::new()
        }
    )
}

fn timed_run(
    robot: &Robot,
    path: &cdpr::trajectory::TimedPath,
    nodes: &cdpr::trajectory::Trajectory,
    settings: &SimulationSettings,
) -> Result<(SimulationReport, f64), CliError> {
    let start = std::time::Instant::now();
    let r = simulate(robot, path, nodes, settings).map_err(|e| {
        let cdpr::TrajectoryError::InvalidParameter { name, reason } = e;
        let flag = if name == "step_s" { "--step-s" } else { &name };
        usage(format!("{flag}: {reason}"))
    })?;
    Ok((r, start.elapsed().as_secs_f64()))
}

/// Runs the command.
pub fn run(a: &SimulateArgs) -> Result<(), CliError> {
    let robot = cdpr::model::load_robot(&a.robot)?;
    let (compensation, surrogate) = parse_compensation(&a.compensation)?;
    let settings = SimulationSettings {
        compensation,
        surrogate: surrogate.map(|s| s as Arc<dyn cdpr::cable::SagModel>),
        tension: a.tension.settings(robot.cable_count())?,
        load: a.tension.load()?,
        mode: if a.quasi_static {
            SimulationMode::QuasiStatic
        } else {
            SimulationMode::Dynamic
        },
        step_s: a.step_s,
        ..SimulationSettings::default()
    };
    let (path, nodes) = a.path.plan()?;
    let (report, seconds) = timed_run(&robot, &path, &nodes, &settings)?;
    let mut out = Emitter::to_file(a.format.format(), false, a.out.as_deref())?;
    for n in &report.nodes {
        out.emit(&Row(n))?;
    }
    out.finish()?;
    let mut lines = vec![summary_line(&report, seconds)];
    if compensation != Compensation::None && !a.no_baseline {
        let base = SimulationSettings {
            compensation: Compensation::None,
            surrogate: None,
            ..settings.clone()
        };
        let (r, s) = timed_run(&robot, &path, &nodes, &base)?;
        lines.push(summary_line(&r, s));
    }
    eprintln!(
        "simulate {} ({} plant, tension {}, payload {} kg): {} nodes over {:.3} s, {:.3} m; position error:",
        robot.name(),
        report.mode,
        report.tension_method,
        settings.load.payload_kg,
        nodes.samples.len(),
        nodes.duration_s,
        nodes.length_m
    );
    for l in lines {
        eprintln!("{l}");
    }
    Ok(())
}
