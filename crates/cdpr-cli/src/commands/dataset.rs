//! `cdpr dataset icspa|cspa …`: TRDA ground-truth data sets for the sag surrogates, written
//! as CSV (numbers in shortest round-trip form, so training reads back the exact values).

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, Subcommand};

use cdpr::surrogate::{
    cspa_dataset, icspa_dataset, CspaDatasetSettings, IcspaDatasetSettings, PoseBox,
};

use super::surrogate_io::{box_text, cspa_column, parse_box, TARGET};
use super::POSE_COLUMNS;
use crate::args::TensionFlags;
use crate::error::{usage, CliError};
use crate::output::num;

/// Arguments of `cdpr dataset`.
#[derive(Debug, Args)]
pub struct DatasetArgs {
    #[command(subcommand)]
    pub kind: DatasetKind,
}

/// Which data set.
#[derive(Debug, Subcommand)]
pub enum DatasetKind {
    /// Single steel cables over the SPEC domain (chord 0.5–20 m, vertical/chord −1…1,
    /// tension 50–1000 N, d 2–8 mm, w·chord/τ ≤ 0.2): columns
    /// chord_m,vertical_m,horizontal_m,tension_n,diameter_m,sag_correction_m.
    Icspa(IcspaDatasetArgs),
    /// Poses of one robot over a box, sag of every cable with the tension method's τ
    /// (decoupled): columns x,y,z,rx,ry,rz,sag_correction_m_0..m-1.
    Cspa(CspaDatasetArgs),
}

/// Arguments of `cdpr dataset icspa`.
#[derive(Debug, Args)]
pub struct IcspaDatasetArgs {
    /// Number of samples (Latin hypercube).
    #[arg(long, default_value_t = 20_000)]
    pub samples: usize,
    /// Seed of the sampler.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
}

/// Arguments of `cdpr dataset cspa`.
#[derive(Debug, Args)]
pub struct CspaDatasetArgs {
    /// A built-in robot name or a path to a robot .toml file.
    pub robot: String,
    #[command(flatten)]
    pub tension: TensionFlags,
    /// Number of poses drawn (Latin hypercube); infeasible ones are dropped and counted.
    #[arg(long, default_value_t = 8000)]
    pub samples: usize,
    /// Seed of the sampler.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Pose box x0:x1,y0:y1,z0:z1,rx0:rx1,ry0:ry1,rz0:rz1 (m, rad). Default: the SPEC box
    /// for tho8 (x, y ±1.2, z 0.6–1.6, rotations ±0.06).
    #[arg(long = "box", allow_hyphen_values = true, value_name = "RANGES")]
    pub pose_box: Option<String>,
    /// Output CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
}

/// Runs `cdpr dataset`.
pub fn run(a: &DatasetArgs) -> Result<(), CliError> {
    match &a.kind {
        DatasetKind::Icspa(a) => icspa(a),
        DatasetKind::Cspa(a) => cspa(a),
    }
}

fn create(path: &PathBuf) -> Result<BufWriter<std::fs::File>, CliError> {
    std::fs::File::create(path)
        .map(|f| BufWriter::with_capacity(1 << 16, f))
        .map_err(|e| usage(format!("{}: cannot create: {e}", path.display())))
}

fn write_err(path: &std::path::Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| CliError::Internal(format!("{}: writing: {e}", path.display()))
}

fn check_samples(n: usize) -> Result<(), CliError> {
    if n == 0 {
        return Err(usage("--samples: must be at least 1"));
    }
    Ok(())
}

fn icspa(a: &IcspaDatasetArgs) -> Result<(), CliError> {
    check_samples(a.samples)?;
    let settings = IcspaDatasetSettings {
        samples: a.samples,
        seed: a.seed,
        ..IcspaDatasetSettings::default()
    };
    let mut f = create(&a.out)?;
    let pb = crate::progress::bar(a.samples as u64, "icspa data");
    let start = Instant::now();
    let data = icspa_dataset(&settings, |done| pb.set_position(done as u64));
    pb.finish_and_clear();
    let we = write_err(&a.out);
    writeln!(
        f,
        "# cdpr dataset icspa samples={} seed={} truth=catenary",
        a.samples, a.seed
    )
    .map_err(&we)?;
    writeln!(
        f,
        "chord_m,vertical_m,horizontal_m,tension_n,diameter_m,{TARGET}"
    )
    .map_err(&we)?;
    for s in &data.samples {
        writeln!(
            f,
            "{},{},{},{},{},{}",
            num(s.chord_m),
            num(s.vertical_m),
            num(s.horizontal_m),
            num(s.tension_n),
            num(s.diameter_m),
            num(s.sag_correction_m)
        )
        .map_err(&we)?;
    }
    f.flush().map_err(&we)?;
    eprintln!(
        "wrote {} samples to {} ({} dropped: TRDA did not converge) in {:.2} s",
        data.samples.len(),
        a.out.display(),
        data.dropped,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn cspa(a: &CspaDatasetArgs) -> Result<(), CliError> {
    check_samples(a.samples)?;
    let robot = cdpr::model::load_robot(&a.robot)?;
    let pose_box = match &a.pose_box {
        Some(s) => parse_box(s, "--box")?,
        None => PoseBox::default(),
    };
    let tension = a.tension.settings(robot.cable_count())?;
    if a.tension.payload_kg != 0.0 || a.tension.wrench.is_some() {
        return Err(usage(
            "dataset cspa: --payload-kg and --wrench are not supported (a CSPA model is trained for gravity alone)",
        ));
    }
    let settings = CspaDatasetSettings {
        samples: a.samples,
        seed: a.seed,
        pose_box,
        tension: tension.clone(),
    };
    let mut f = create(&a.out)?;
    let pb = crate::progress::bar(a.samples as u64, "cspa data");
    let start = Instant::now();
    let data = cspa_dataset(&robot, &settings, |done| pb.set_position(done as u64));
    pb.finish_and_clear();
    let we = write_err(&a.out);
    let reference = match &tension.reference {
        cdpr::tension::TensionReference::Min => "min".to_string(),
        cdpr::tension::TensionReference::Mid => "mid".to_string(),
        cdpr::tension::TensionReference::Given(v) => {
            v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(",")
        }
    };
    writeln!(
        f,
        "# cdpr dataset cspa robot={} tension={} tension_ref={reference} box={} samples={} seed={} truth=catenary",
        robot.name(),
        tension.method.name(),
        box_text(&pose_box),
        a.samples,
        a.seed
    )
    .map_err(&we)?;
    let m = robot.cable_count();
    let mut header: Vec<String> = POSE_COLUMNS.iter().map(|s| s.to_string()).collect();
    header.extend((0..m).map(cspa_column));
    writeln!(f, "{}", header.join(",")).map_err(&we)?;
    for s in &data.samples {
        let row: Vec<String> = s
            .pose
            .iter()
            .chain(&s.sag_correction_m)
            .map(|v| num(*v))
            .collect();
        writeln!(f, "{}", row.join(",")).map_err(&we)?;
    }
    f.flush().map_err(&we)?;
    eprintln!(
        "wrote {} poses to {} ({} of {} dropped: infeasible tension distribution or cable solve) in {:.2} s",
        data.samples.len(),
        a.out.display(),
        data.dropped,
        a.samples,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
