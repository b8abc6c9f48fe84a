//! `cdpr tension ROBOT --pose …|--poses FILE --tension METHOD`.

use clap::Args;
use serde::Serialize;

use cdpr::cable::CableModel;
use cdpr::pipeline::{IkReport, IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::{CoupledSettings, Coupling};

use super::{pose_rows, row_pose, POSE_COLUMNS};
use crate::args::{PoseArgs, TensionFlags};
use crate::error::CliError;
use crate::output::{num, pose_text, render, Emitter, Report};

/// Arguments of `cdpr tension`.
#[derive(Debug, Args)]
pub struct TensionArgs {
    /// A built-in robot name or a path to a robot .toml file.
    pub robot: String,
    #[command(flatten)]
    pub poses: PoseArgs,
    #[command(flatten)]
    pub tension: TensionFlags,
}

/// One pose's tension distribution.
#[derive(Debug, Serialize)]
pub struct TensionReport {
    pose: [f64; 6],
    status: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    message: Option<String>,
    tension_method: &'static str,
    tension_n: Vec<f64>,
    objective: f64,
    residual: f64,
    iterations: usize,
}

impl TensionReport {
    fn error(pose: [f64; 6], method: &'static str, message: String) -> TensionReport {
        TensionReport {
            pose,
            status: "error".into(),
            message: Some(message),
            tension_method: method,
            tension_n: Vec::new(),
            objective: f64::NAN,
            residual: f64::NAN,
            iterations: 0,
        }
    }

    /// The tension part of the straight-cable IK pipeline's result.
    fn from_ik(solver: &Pipeline, ik: &IkReport) -> TensionReport {
        if ik.status == IkStatus::Error {
            return TensionReport::error(
                ik.pose,
                ik.tension_method.name(),
                ik.message.clone().unwrap_or_default(),
            );
        }
        let s = solver.tension_solution();
        TensionReport {
            pose: ik.pose,
            status: s.status.name().to_string(),
            message: None,
            tension_method: ik.tension_method.name(),
            tension_n: s.tensions_n.clone(),
            objective: s.objective,
            residual: s.residual_n,
            iterations: s.iterations,
        }
    }
}

/// Runs the tension distribution on every pose, streaming.
pub fn run(a: &TensionArgs) -> Result<(), CliError> {
    let robot = cdpr::model::load_robot(&a.robot)?;
    let settings = PipelineSettings {
        tension: a.tension.settings(robot.cable_count())?,
        cable: CableModel::Straight,
        coupling: Coupling::Decoupled,
        coupled: CoupledSettings::default(),
        load: a.tension.load()?,
        warm_start: false,
        surrogate: None,
    };
    let rows = pose_rows(a.poses.pose.as_deref(), a.poses.poses.as_deref())?;
    let (format, single) = (a.poses.format(), a.poses.poses.is_none());
    let mut out = Emitter::new(format, single);
    let m = robot.cable_count();
    crate::batch::run(
        rows,
        || Pipeline::new(&robot, settings.clone()),
        |s, row, index| {
            let mut r = match &row.values {
                Ok(v) => {
                    let ik = s.solve(&robot, v);
                    TensionReport::from_ik(s, &ik)
                }
                Err(msg) => {
                    TensionReport::error(row_pose(row), settings.tension.method.name(), msg.clone())
                }
            };
            if r.tension_n.is_empty() {
                r.tension_n = vec![f64::NAN; m];
            }
            render(format, single, &r, index)
        },
        |text| out.emit_rendered(&text?),
    )?;
    out.finish()
}

impl Report for TensionReport {
    fn csv_header(&self) -> Vec<String> {
        let mut h: Vec<String> = ["row"]
            .into_iter()
            .chain(POSE_COLUMNS)
            .chain(["status", "tension_method"])
            .map(String::from)
            .collect();
        h.extend((0..self.tension_n.len()).map(|i| format!("tension_{i}_n")));
        h.extend(["objective", "residual", "iterations", "message"].map(String::from));
        h
    }

    fn csv_rows(&self, row: usize) -> Vec<Vec<String>> {
        let mut v = vec![row.to_string()];
        v.extend(self.pose.iter().map(|x| num(*x)));
        v.push(self.status.clone());
        v.push(self.tension_method.to_string());
        v.extend(self.tension_n.iter().map(|x| num(*x)));
        v.extend([
            num(self.objective),
            num(self.residual),
            self.iterations.to_string(),
        ]);
        v.push(self.message.as_deref().unwrap_or("").replace(',', ";"));
        vec![v]
    }

    fn table(&self) -> String {
        let mut s = format!(
            "pose ({})  status {}  method {}  objective {:.6}  residual {:.3e} N  iterations {}\n",
            pose_text(&self.pose),
            self.status,
            self.tension_method,
            self.objective,
            self.residual,
            self.iterations
        );
        if let Some(m) = &self.message {
            s.push_str(&format!("  {m}\n"));
        }
        for (i, t) in self.tension_n.iter().enumerate() {
            s.push_str(&format!("  cable {i}: {t:>10.3} N\n"));
        }
        s
    }
}
