//! `cdpr calibrate ROBOT --measurements FILE.csv [--params …] [--cable …] --out FILE.toml
//! [--report FILE.json] [--holdout-fraction F]` (SPEC §7.6).

use std::path::PathBuf;

use clap::Args;

use cdpr::calibration::{
    calibrate, CalibrationError, CalibrationReport, CalibrationSettings, Measurement, ParamGroup,
};
use cdpr::Pose;

use super::POSE_COLUMNS;
use crate::error::{usage, CliError};
use crate::input::CsvRows;

/// Arguments of `cdpr calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// A built-in robot name or a path to a robot .toml file (the nominal model).
    pub robot: String,
    /// Measurements: header `l0,…,l{m-1},x,y,z,rx,ry,rz[,payload_kg]` (commanded unstrained
    /// lengths, measured pose, optional payload).
    #[arg(long, value_name = "FILE.csv")]
    pub measurements: PathBuf,
    /// Parameter groups: anchors, attachments, length-offsets, axial-stiffness,
    /// linear-density (comma-separated; every group is per cable).
    #[arg(long, default_value = "anchors,length-offsets")]
    pub params: String,
    /// Cable model of the forward problem: straight | elastic | catenary | elastic-catenary.
    #[arg(long, default_value = "elastic-catenary")]
    pub cable: String,
    /// Only these cables' parameters are identified (comma-separated indices; default all).
    #[arg(long, value_name = "i,j,…")]
    pub only_cables: Option<String>,
    /// Fraction of the rows held out of the fit to measure the prediction error, [0, 1).
    #[arg(long, default_value_t = 0.0)]
    pub holdout_fraction: f64,
    /// Weight of the orientation residuals, m per rad (default: the largest attachment
    /// radius).
    #[arg(long)]
    pub orientation_weight_m: Option<f64>,
    /// Where to write the calibrated robot file.
    #[arg(long, value_name = "FILE.toml")]
    pub out: PathBuf,
    /// Where to write the JSON report.
    #[arg(long, value_name = "FILE.json")]
    pub report: Option<PathBuf>,
}

/// Runs the calibration, writes the model and the report, prints a summary.
pub fn run(a: &CalibrateArgs) -> Result<(), CliError> {
    let robot = cdpr::model::load_robot(&a.robot)?;
    let cable_model = cdpr::request::cable_model(&a.cable)?;
    let groups = parse_groups(&a.params)?;
    let cables = match &a.only_cables {
        None => None,
        Some(s) => Some(
            s.split(',')
                .map(|t| {
                    t.trim()
                        .parse::<usize>()
                        .map_err(|_| usage(format!("--only-cables: `{t}` is not a cable index")))
                })
                .collect::<Result<Vec<_>, _>>()?,
        ),
    };
    let measurements = read_measurements(&a.measurements, robot.cable_count())?;
    let settings = CalibrationSettings {
        groups,
        cables,
        cable_model,
        orientation_weight_m: a.orientation_weight_m,
        holdout_fraction: a.holdout_fraction,
        ..CalibrationSettings::default()
    };
    let file = a.measurements.display();
    let cal = calibrate(&robot, &measurements, &settings).map_err(|e| match e {
        CalibrationError::Measurement { index, reason } => {
            usage(format!("{file}: data row {}: {reason}", index + 1))
        }
        CalibrationError::Settings { field, reason } => {
            usage(format!("{}: {reason}", flag(&field)))
        }
        e @ CalibrationError::TooFewMeasurements { .. } => usage(format!("{file}: {e}")),
    })?;
    let out = a.out.display();
    std::fs::write(&a.out, cal.spec.to_toml())
        .map_err(|e| usage(format!("--out {out}: cannot write: {e}")))?;
    if let Some(path) = &a.report {
        std::fs::write(path, cal.report.to_json() + "\n")
            .map_err(|e| usage(format!("--report {}: cannot write: {e}", path.display())))?;
    }
    print!("{}", summary(&cal.report));
    Ok(())
}

fn flag(field: &str) -> String {
    match field {
        "holdout_fraction" => "--holdout-fraction".into(),
        "orientation_weight_m" => "--orientation-weight-m".into(),
        "groups" | "parameters" => "--params".into(),
        f => f.to_string(),
    }
}

fn parse_groups(s: &str) -> Result<Vec<ParamGroup>, CliError> {
    s.split(',')
        .map(|t| {
            t.trim()
                .parse::<ParamGroup>()
                .map_err(|e| usage(format!("--params: {e}")))
        })
        .collect()
}

/// Reads every row; the first malformed one is an error naming it.
fn read_measurements(path: &std::path::Path, m: usize) -> Result<Vec<Measurement>, CliError> {
    let lengths: Vec<String> = (0..m).map(|i| format!("l{i}")).collect();
    let mut columns: Vec<&str> = lengths.iter().map(String::as_str).collect();
    columns.extend(POSE_COLUMNS);
    let rows = CsvRows::open(path, &columns, &["payload_kg"])?;
    let has_payload = rows.has_optional(0);
    let mut out = Vec::new();
    for (k, row) in rows.enumerate() {
        let v = row
            .values
            .map_err(|e| usage(format!("{e} (data row {})", k + 1)))?;
        let pose = Pose::from_slice(&v[m..m + 6])
            .map_err(|e| usage(format!("{}: data row {}: pose: {e}", path.display(), k + 1)))?;
        out.push(Measurement {
            lengths_m: v[..m].to_vec(),
            pose,
            payload_kg: if has_payload { v[m + 6] } else { 0.0 },
        });
    }
    if out.is_empty() {
        return Err(usage(format!("{}: no measurements", path.display())));
    }
    Ok(out)
}

fn summary(r: &CalibrationReport) -> String {
    let mm = |x: f64| format!("{:.3} mm", x * 1e3);
    let mut s = format!(
        "status {}  iterations {}  cable {}\n\
         parameters {}  identified {}  rank {}  condition {:.3e}\n\
         fit: {} measurements  rms position {} → {}  max {} → {}  noise σ̂ {}\n",
        r.status.name(),
        r.iterations,
        r.cable_model,
        r.parameter_count,
        r.identified,
        r.rank,
        r.condition_number,
        r.fit.measurements,
        mm(r.fit.rms_position_m.before),
        mm(r.fit.rms_position_m.after),
        mm(r.fit.max_position_m.before),
        mm(r.fit.max_position_m.after),
        mm(r.noise_std_m),
    );
    if let Some(h) = &r.holdout {
        s.push_str(&format!(
            "held out: {} measurements  rms position {} → {}  max {} → {}\n",
            h.measurements,
            mm(h.rms_position_m.before),
            mm(h.rms_position_m.after),
            mm(h.max_position_m.before),
            mm(h.max_position_m.after),
        ));
    }
    if let Some(m) = &r.message {
        s.push_str(&format!("note: {m}\n"));
    }
    for e in &r.excluded {
        s.push_str(&format!(
            "excluded data row {}: {}\n",
            e.index + 1,
            e.reason
        ));
    }
    for d in &r.unidentifiable {
        s.push_str(&format!(
            "not identifiable (kept at the nominal model): {}\n",
            d.description
        ));
    }
    s
}
