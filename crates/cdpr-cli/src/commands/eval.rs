//! `cdpr eval --model FILE --input FILE.csv`: accuracy of a surrogate against the TRDA
//! values in a data set (RMSE, MAE, max error, correlation R, scatter index), and its time
//! per prediction against TRDA on the same inputs.
//!
//! Timing (one thread, release build recommended): ICSPA — one prediction vs one TRDA
//! catenary solve per cable; CSPA — one pose prediction (all cables) vs the decoupled TRDA
//! pipeline it replaces (straight IK, tension distribution, one TRDA solve per cable).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use serde::Serialize;

use cdpr::pipeline::Pipeline;
use cdpr::surrogate::dataset::{cspa_ik_settings, icspa_truth};
use cdpr::surrogate::{Metrics, SagPredictor};

use super::predict::predict_row;
use super::surrogate_io::{load_model, read_cspa, read_icspa};
use crate::error::{usage, CliError};

/// Arguments of `cdpr eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// Model file.
    #[arg(long, value_name = "MODEL.json")]
    pub model: PathBuf,
    /// A data set from `cdpr dataset` (held out: not the training file).
    #[arg(long, value_name = "FILE.csv")]
    pub input: PathBuf,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Repetitions of the timing loops (the best of them is reported).
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
}

#[derive(Serialize)]
struct MetricsMm {
    count: usize,
    rmse_mm: f64,
    mae_mm: f64,
    max_error_mm: f64,
    r: f64,
    scatter_index: f64,
}

impl From<Metrics> for MetricsMm {
    fn from(m: Metrics) -> Self {
        MetricsMm {
            count: m.count,
            rmse_mm: m.rmse * 1e3,
            mae_mm: m.mae * 1e3,
            max_error_mm: m.max_abs * 1e3,
            r: m.r,
            scatter_index: m.scatter_index,
        }
    }
}

#[derive(Serialize)]
struct EvalReport {
    model: String,
    kind: &'static str,
    rows: usize,
    in_domain_rows: usize,
    all: MetricsMm,
    in_domain: MetricsMm,
    per_cable: Vec<MetricsMm>,
    predict_ns: f64,
    trda_ns: f64,
    time_ratio_percent: f64,
    timing_unit: &'static str,
}

fn best_ns(repeat: usize, count: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..repeat.max(1) {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64() * 1e9 / count.max(1) as f64);
    }
    best
}

/// Runs `cdpr eval`.
pub fn run(a: &EvalArgs) -> Result<(), CliError> {
    let model = load_model(&a.model)?;
    let mut scratch = model.scratch();
    // (prediction, truth, in_domain, cable)
    let mut pairs: Vec<(f64, f64, bool, usize)> = Vec::new();
    let (predict_ns, trda_ns, unit, cables);
    match &model {
        SagPredictor::Icspa(_) => {
            let data = read_icspa(&a.input)?;
            let rows: Vec<[f64; 4]> = data
                .iter()
                .map(|s| [s.chord_m, s.vertical_m, s.tension_n, s.diameter_m])
                .collect();
            for (s, r) in data.iter().zip(&rows) {
                let (p, inside) = predict_row(&model, r, &mut scratch);
                pairs.push((p[0], s.sag_correction_m, inside, 0));
            }
            let SagPredictor::Icspa(m) = &model else {
                unreachable!()
            };
            let mut sink = 0.0;
            predict_ns = best_ns(a.repeat, rows.len(), || {
                for r in &rows {
                    sink += m
                        .predict(r[0], r[1], r[2], r[3], &mut scratch)
                        .sag_correction_m;
                }
            });
            trda_ns = best_ns(a.repeat, rows.len(), || {
                for r in &rows {
                    sink += icspa_truth(r[0], r[1], r[2], r[3]).map_or(0.0, |s| s.sag_correction_m);
                }
            });
            std::hint::black_box(sink);
            unit = "per cable";
            cables = 1;
        }
        SagPredictor::Cspa(m) => {
            let robot = cdpr::model::load_robot(&m.robot).map_err(|e| {
                usage(format!(
                    "{}: the model's robot `{}` cannot be loaded for the TRDA timing: {e}",
                    a.model.display(),
                    m.robot
                ))
            })?;
            let data = read_cspa(&a.input)?;
            if data[0].sag_correction_m.len() != m.cable_count() {
                return Err(usage(format!(
                    "{}: {} sag columns, but the model has {} cables",
                    a.input.display(),
                    data[0].sag_correction_m.len(),
                    m.cable_count()
                )));
            }
            let mut out = vec![0.0; m.cable_count()];
            for s in &data {
                let inside = m.predict_into(&s.pose, &mut scratch, &mut out);
                for (i, (&p, &t)) in out.iter().zip(&s.sag_correction_m).enumerate() {
                    pairs.push((p, t, inside, i));
                }
            }
            let mut sink = 0.0;
            predict_ns = best_ns(a.repeat, data.len(), || {
                for s in &data {
                    m.predict_into(&s.pose, &mut scratch, &mut out);
                    sink += out[0];
                }
            });
            let mut solver = Pipeline::new(&robot, cspa_ik_settings(m.tension.clone()));
            trda_ns = best_ns(a.repeat, data.len(), || {
                for s in &data {
                    let r = solver.solve(&robot, &s.pose);
                    sink += r.cables.first().map_or(0.0, |c| c.sag_correction_m);
                }
            });
            std::hint::black_box(sink);
            unit = "per pose (all cables; TRDA side includes the tension distribution)";
            cables = m.cable_count();
        }
    }
    let all = Metrics::of(pairs.iter().map(|p| (p.0, p.1)));
    let inside = Metrics::of(pairs.iter().filter(|p| p.2).map(|p| (p.0, p.1)));
    let per_cable: Vec<MetricsMm> = if cables > 1 {
        (0..cables)
            .map(|i| Metrics::of(pairs.iter().filter(|p| p.3 == i).map(|p| (p.0, p.1))).into())
            .collect()
    } else {
        Vec::new()
    };
    let rows = pairs.len() / cables;
    let report = EvalReport {
        model: a.model.display().to_string(),
        kind: model.name(),
        rows,
        in_domain_rows: pairs.iter().filter(|p| p.2).count() / cables,
        all: all.into(),
        in_domain: inside.into(),
        per_cable,
        predict_ns,
        trda_ns,
        time_ratio_percent: 100.0 * predict_ns / trda_ns,
        timing_unit: unit,
    };
    if a.json {
        let s = serde_json::to_string_pretty(&report)
            .map_err(|e| CliError::Internal(format!("JSON: {e}")))?;
        println!("{s}");
        return Ok(());
    }
    let line = |name: &str, m: &MetricsMm| {
        println!(
            "{name:<10} {:>8} {:>12.5} {:>12.5} {:>12.5} {:>10.6} {:>10.3e}",
            m.count, m.rmse_mm, m.mae_mm, m.max_error_mm, m.r, m.scatter_index
        )
    };
    println!(
        "model {} ({}), {} rows, {} in domain",
        report.model, report.kind, report.rows, report.in_domain_rows
    );
    println!(
        "{:<10} {:>8} {:>12} {:>12} {:>12} {:>10} {:>10}",
        "set", "n", "rmse_mm", "mae_mm", "max_mm", "R", "scatter"
    );
    line("all", &report.all);
    line("in-domain", &report.in_domain);
    for (i, m) in report.per_cable.iter().enumerate() {
        line(&format!("cable {i}"), m);
    }
    println!(
        "time {unit}: surrogate {:.1} ns, TRDA {:.1} ns, ratio {:.3} %",
        report.predict_ns, report.trda_ns, report.time_ratio_percent
    );
    Ok(())
}
