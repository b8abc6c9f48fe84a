//! `cdpr ik ROBOT --pose …|--poses FILE …`.

use std::path::Path;
use std::sync::Arc;

use clap::Args;

use cdpr::cable::{CableModel, SagModel};
use cdpr::pipeline::{CableReport, IkReport, Pipeline, PipelineSettings};
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::surrogate::SagPredictor;
use cdpr::tension::TensionSettings;
use cdpr::Robot;

use super::surrogate_io::load_model;
use super::{pose_rows, row_pose, POSE_COLUMNS};
use crate::args::{Format, PoseArgs, TensionFlags};
use crate::error::{usage, CliError};
use crate::output::{num, pose_text, render, Emitter, Report};

/// Arguments of `cdpr ik`.
#[derive(Debug, Args)]
pub struct IkArgs {
    /// A built-in robot name or a path to a robot .toml file.
    pub robot: String,
    #[command(flatten)]
    pub poses: PoseArgs,
    #[command(flatten)]
    pub tension: TensionFlags,
    /// Cable model: straight | elastic | catenary | elastic-catenary | icspa:MODEL.json |
    /// cspa:MODEL.json (an ANFIS surrogate in place of the per-cable TRDA solve; decoupled
    /// only; max_deflection_m and tension_anchor_n are null, elongation_m 0, and the
    /// equilibrium residual is that of the straight cable forces).
    #[arg(long, default_value = "straight")]
    pub cable: String,
    /// Sag IK: decoupled (thesis: tensions from straight cables) | coupled (catenary end
    /// forces in the equilibrium).
    #[arg(long, default_value = "decoupled")]
    pub coupling: String,
}

/// Parses `--cable`.
pub fn parse_cable(s: &str) -> Result<CableModel, CliError> {
    s.parse::<CableModel>().ok().ok_or_else(|| {
        usage(format!(
            "--cable: unknown cable model `{s}` (expected straight, elastic, catenary, elastic-catenary, icspa:FILE or cspa:FILE)"
        ))
    })
}

/// Parses `--coupling`.
pub fn parse_coupling(s: &str) -> Result<Coupling, CliError> {
    s.parse::<Coupling>().ok().ok_or_else(|| {
        usage(format!(
            "--coupling: unknown value `{s}` (expected decoupled or coupled)"
        ))
    })
}

/// Loads `--cable icspa:FILE|cspa:FILE` for `robot` (checks kind, robot and tension method);
/// `None` for a physical cable model.
pub fn parse_surrogate(
    s: &str,
    robot: &Robot,
    tension: &TensionSettings,
) -> Result<Option<Arc<SagPredictor>>, CliError> {
    let (prefix, file) = match s.split_once(':') {
        Some((p @ ("icspa" | "cspa"), f)) => (p, f),
        _ => return Ok(None),
    };
    if file.is_empty() {
        return Err(usage(format!(
            "--cable {prefix}:FILE: the model file is missing"
        )));
    }
    let model = load_model(Path::new(file))?;
    match (&model, prefix) {
        (SagPredictor::Icspa(_), "icspa") => {}
        (SagPredictor::Cspa(m), "cspa") => {
            if m.cable_count() != robot.cable_count() {
                return Err(usage(format!(
                    "--cable cspa:{file}: the model has {} cables, robot `{}` has {}",
                    m.cable_count(),
                    robot.name(),
                    robot.cable_count()
                )));
            }
            if m.robot != robot.name() {
                return Err(usage(format!(
                    "--cable cspa:{file}: the model was trained for robot `{}`, not `{}`",
                    m.robot,
                    robot.name()
                )));
            }
            if m.tension != *tension {
                return Err(usage(format!(
                    "--cable cspa:{file}: the model was trained with --tension {} (and its reference); this run uses --tension {}",
                    m.tension.method.name(),
                    tension.method.name()
                )));
            }
        }
        (m, p) => {
            return Err(usage(format!(
                "--cable {p}:{file}: the file holds a {} model",
                m.name()
            )))
        }
    }
    Ok(Some(Arc::new(model)))
}

/// Runs the inverse kinematics on every pose, streaming.
pub fn run(a: &IkArgs) -> Result<(), CliError> {
    let robot = cdpr::model::load_robot(&a.robot)?;
    let tension = a.tension.settings(robot.cable_count())?;
    let surrogate = parse_surrogate(&a.cable, &robot, &tension)?;
    let coupling = parse_coupling(&a.coupling)?;
    if surrogate.is_some() && coupling == Coupling::Coupled {
        return Err(usage(
            "--coupling coupled needs a physical cable model: a surrogate predicts sag only, not the end-force direction",
        ));
    }
    if surrogate.is_some() && a.tension.load()? != Default::default() {
        if let Some(SagPredictor::Cspa(_)) = surrogate.as_deref() {
            return Err(usage(
                "--cable cspa:FILE: a CSPA model is trained for gravity alone; --payload-kg/--wrench change the tensions it learned (use icspa)",
            ));
        }
    }
    let settings = PipelineSettings {
        tension,
        cable: match surrogate {
            Some(_) => CableModel::Catenary,
            None => parse_cable(&a.cable)?,
        },
        coupling,
        coupled: CoupledSettings::default(),
        warm_start: false,
        load: a.tension.load()?,
        surrogate: surrogate.map(|s| s as Arc<dyn SagModel>),
    };
    let rows = pose_rows(a.poses.pose.as_deref(), a.poses.poses.as_deref())?;
    let (format, single) = (a.poses.format(), a.poses.poses.is_none());
    let mut out = Emitter::new(format, single);
    crate::batch::run_blocks(
        rows,
        || {
            let solver = Pipeline::new(&robot, settings.clone());
            let report = IkReport::error([f64::NAN; 6], solver.settings(), String::new());
            (solver, report)
        },
        |(solver, report), row, index, buf| {
            match &row.values {
                Ok(v) => solver.solve_into(&robot, v, report),
                Err(msg) => {
                    *report = IkReport::error(row_pose(row), solver.settings(), msg.clone())
                }
            }
            match format {
                Format::Jsonl => {
                    write_json(report, buf);
                    buf.push(b'\n');
                }
                Format::Json if !single => {
                    buf.extend_from_slice(if index == 0 { b"[\n" } else { b",\n" });
                    write_json(report, buf);
                }
                _ => buf.extend_from_slice(render(format, single, &*report, index)?.as_bytes()),
            }
            Ok(())
        },
        |text, count| out.emit_block(text, count),
    )?;
    out.finish()
}

/// Appends the compact JSON of `r` to `buf`: the bytes `serde_json::to_string(r)` gives
/// (same keys, order and number formatting), without a `String` per row.
pub fn write_json(r: &IkReport, buf: &mut Vec<u8>) {
    use crate::json::{f64 as num_json, keyed_f64s, str as str_json, usize as int_json};
    keyed_f64s(buf, [b"{\"pose\":[", b",", b",", b",", b",", b","], r.pose);
    buf.extend_from_slice(b"],\"status\":");
    str_json(buf, r.status.name());
    if let Some(m) = &r.message {
        buf.extend_from_slice(b",\"message\":");
        str_json(buf, m);
    }
    buf.extend_from_slice(b",\"tension_method\":");
    str_json(buf, r.tension_method.name());
    buf.extend_from_slice(b",\"cable_model\":");
    str_json(buf, r.cable_model);
    buf.extend_from_slice(b",\"coupling\":");
    str_json(buf, r.coupling.name());
    buf.extend_from_slice(b",\"equilibrium_residual\":");
    num_json(buf, r.equilibrium_residual);
    buf.extend_from_slice(b",\"iterations\":");
    int_json(buf, r.iterations);
    if let Some(d) = r.in_domain {
        buf.extend_from_slice(if d {
            b",\"in_domain\":true"
        } else {
            b",\"in_domain\":false"
        });
    }
    buf.extend_from_slice(b",\"cables\":[");
    for (k, c) in r.cables.iter().enumerate() {
        buf.extend_from_slice(if k > 0 {
            b",{\"index\":"
        } else {
            b"{\"index\":"
        });
        int_json(buf, c.index);
        keyed_f64s(
            buf,
            [
                b",\"chord_m\":",
                b",\"length_m\":",
                b",\"arc_length_m\":",
                b",\"sag_correction_m\":",
                b",\"elongation_m\":",
                b",\"max_deflection_m\":",
                b",\"tension_n\":",
                b",\"tension_anchor_n\":",
            ],
            c.values(),
        );
        buf.push(b'}');
    }
    buf.extend_from_slice(b"]}");
}

impl Report for IkReport {
    fn csv_header(&self) -> Vec<String> {
        ["row"]
            .into_iter()
            .chain(POSE_COLUMNS)
            .chain(["status", "cable"])
            .chain(CableReport::FIELDS)
            .chain(["equilibrium_residual", "message"])
            .map(String::from)
            .collect()
    }

    fn csv_rows(&self, row: usize) -> Vec<Vec<String>> {
        let head = |cable: String| {
            let mut v = vec![row.to_string()];
            v.extend(self.pose.iter().map(|x| num(*x)));
            v.push(self.status.name().to_string());
            v.push(cable);
            v
        };
        let msg = self.message.as_deref().unwrap_or("").replace(',', ";");
        if self.cables.is_empty() {
            let mut v = head(String::new());
            v.extend(std::iter::repeat_n(String::new(), 8));
            v.push(num(self.equilibrium_residual));
            v.push(msg);
            return vec![v];
        }
        self.cables
            .iter()
            .map(|c| {
                let mut v = head(c.index.to_string());
                v.extend(c.values().map(num));
                v.push(num(self.equilibrium_residual));
                v.push(msg.clone());
                v
            })
            .collect()
    }

    fn table(&self) -> String {
        let status = self.status.name();
        let mut s = format!(
            "pose ({})  status {status}  tension {}  cable {} ({})  equilibrium residual {:.3e} N\n",
            pose_text(&self.pose),
            self.tension_method,
            self.cable_model,
            self.coupling,
            self.equilibrium_residual
        );
        if let Some(m) = &self.message {
            s.push_str(&format!("  {m}\n"));
        }
        if self.in_domain == Some(false) {
            s.push_str("  warning: surrogate inputs outside its training domain (extrapolated)\n");
        }
        if !self.cables.is_empty() {
            s.push_str(&format!(
                "{:>5} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}\n",
                "cable", "chord_m", "length_m", "sag_mm", "stretch_mm", "tension_n", "anchor_n"
            ));
            for c in &self.cables {
                s.push_str(&format!(
                    "{:>5} {:>12.6} {:>12.6} {:>12.4} {:>12.4} {:>12.3} {:>12.3}\n",
                    c.index,
                    c.chord_m,
                    c.length_m,
                    c.sag_correction_m * 1e3,
                    c.elongation_m * 1e3,
                    c.tension_n,
                    c.tension_anchor_n
                ));
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cdpr::model::builtin;

    fn check(r: &IkReport) {
        let mut b = Vec::new();
        write_json(r, &mut b);
        assert_eq!(
            String::from_utf8(b).unwrap(),
            serde_json::to_string(r).unwrap()
        );
    }

    #[test]
    fn write_json_matches_serde_json() {
        let robot = builtin("tho8").unwrap();
        let icspa = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/icspa.json");
        let surrogate = std::sync::Arc::new(cdpr::surrogate::SagPredictor::load(icspa).unwrap());
        for cable in ["straight", "catenary", "icspa"] {
            let sur = (cable == "icspa").then(|| surrogate.clone());
            let cable = if cable == "icspa" { "catenary" } else { cable };
            let settings = PipelineSettings {
                tension: cdpr::tension::TensionSettings::default(),
                cable: parse_cable(cable).unwrap(),
                coupling: Coupling::Decoupled,
                coupled: CoupledSettings::default(),
                warm_start: false,
                load: Default::default(),
                surrogate: sur.map(|s| s as Arc<dyn SagModel>),
            };
            let mut solver = Pipeline::new(&robot, settings.clone());
            // ok, infeasible (far outside), error (NaN pose), and a quoted message.
            for p in [
                [0.1, -0.2, 1.0, 0.01, 0.02, -0.03],
                [2.4, 0.0, 0.2, 0.0, 0.0, 0.0],
                [0.0, 0.0, 50.0, 0.0, 0.0, 0.0],
                [f64::NAN, 0.0, 1.0, 0.0, 0.0, 0.0],
            ] {
                check(&solver.solve(&robot, &p));
            }
            check(&IkReport::error(
                [1.0, f64::NAN, 2.5e-9, 0.0, -0.0, 1e21],
                &settings,
                "file.csv: line 3: column `x`: \"a\" is not a number\n".into(),
            ));
        }
    }
}
