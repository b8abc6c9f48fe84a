//! Shared CSV plumbing of the surrogate commands (`dataset`, `train`, `predict`, `eval`):
//! column sets, the `# key=value` metadata lines a CSPA data set starts with, and loading
//! model files with clear errors.

use std::io::{BufRead, BufReader};
use std::path::Path;

use cdpr::surrogate::{CspaSample, IcspaSample, PoseBox, SagPredictor};
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};

use super::POSE_COLUMNS;
use crate::error::{usage, CliError};
use crate::input::CsvRows;

/// Required columns of an ICSPA file (inputs and target).
pub const ICSPA_INPUTS: [&str; 4] = ["chord_m", "vertical_m", "tension_n", "diameter_m"];
/// Target column of every surrogate file.
pub const TARGET: &str = "sag_correction_m";

/// Per-cable target column of a CSPA file.
pub fn cspa_column(i: usize) -> String {
    format!("{TARGET}_{i}")
}

/// The `# key=value` lines at the top of a CSV file.
pub fn metadata(path: &Path) -> Result<Vec<(String, String)>, CliError> {
    let file = path.display().to_string();
    let f = std::fs::File::open(path).map_err(|e| usage(format!("{file}: cannot open: {e}")))?;
    let mut out = Vec::new();
    for line in BufReader::new(f).lines() {
        let line = line.map_err(|e| usage(format!("{file}: cannot read: {e}")))?;
        let Some(rest) = line.strip_prefix('#') else {
            break;
        };
        for kv in rest.split_whitespace() {
            if let Some((k, v)) = kv.split_once('=') {
                out.push((k.to_string(), v.to_string()));
            }
        }
    }
    Ok(out)
}

/// `x0:x1,y0:y1,…` (six ranges) as a pose box.
pub fn parse_box(s: &str, flag: &str) -> Result<PoseBox, CliError> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 6 {
        return Err(usage(format!(
            "{flag}: expected 6 comma-separated ranges lo:hi (x,y,z,rx,ry,rz), got {}",
            parts.len()
        )));
    }
    let mut b = [(0.0, 0.0); 6];
    for (k, p) in parts.iter().enumerate() {
        let (lo, hi) = p
            .split_once(':')
            .ok_or_else(|| usage(format!("{flag}: range {} `{p}` is not lo:hi", k + 1)))?;
        let num = |t: &str| -> Result<f64, CliError> {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    usage(format!(
                        "{flag}: `{t}` in range {} is not a finite number",
                        k + 1
                    ))
                })
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        if lo > hi {
            return Err(usage(format!(
                "{flag}: range {} has lo > hi ({lo} > {hi})",
                k + 1
            )));
        }
        b[k] = (lo, hi);
    }
    Ok(PoseBox(b))
}

/// A pose box as `x0:x1,…`.
pub fn box_text(b: &PoseBox) -> String {
    b.0.iter()
        .map(|(lo, hi)| format!("{lo}:{hi}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// Reads every row of an ICSPA file; a bad row is a usage error naming the line.
pub fn read_icspa(path: &Path) -> Result<Vec<IcspaSample>, CliError> {
    let mut cols = ICSPA_INPUTS.to_vec();
    cols.push(TARGET);
    let rows = CsvRows::open(path, &cols, &[])?;
    let mut out = Vec::new();
    for row in rows {
        let v = row.values.map_err(usage)?;
        out.push(IcspaSample {
            chord_m: v[0],
            vertical_m: v[1],
            horizontal_m: cdpr::surrogate::scaled::horizontal_from(v[0], v[1]),
            tension_n: v[2],
            diameter_m: v[3],
            sag_correction_m: v[4],
        });
    }
    if out.is_empty() {
        return Err(usage(format!("{}: no data rows", path.display())));
    }
    Ok(out)
}

/// Number of `sag_correction_m_<i>` columns (0, 1, … without gaps) in a CSV header.
pub fn cspa_cables(path: &Path) -> Result<usize, CliError> {
    let file = path.display().to_string();
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| usage(format!("{file}: cannot open: {e}")))?;
    let h = r
        .headers()
        .map_err(|e| usage(format!("{file}: cannot read the header: {e}")))?;
    let mut m = 0;
    while h.iter().any(|c| c == cspa_column(m)) {
        m += 1;
    }
    Ok(m)
}

/// Reads every row of a CSPA file; a bad row is a usage error naming the line.
pub fn read_cspa(path: &Path) -> Result<Vec<CspaSample>, CliError> {
    let m = cspa_cables(path)?;
    if m == 0 {
        return Err(usage(format!(
            "{}: no `{}` columns: not a CSPA data set",
            path.display(),
            cspa_column(0)
        )));
    }
    let names: Vec<String> = (0..m).map(cspa_column).collect();
    let mut cols: Vec<&str> = POSE_COLUMNS.to_vec();
    cols.extend(names.iter().map(String::as_str));
    let mut out = Vec::new();
    for row in CsvRows::open(path, &cols, &[])? {
        let v = row.values.map_err(usage)?;
        let mut pose = [0.0; 6];
        pose.copy_from_slice(&v[..6]);
        out.push(CspaSample {
            pose,
            sag_correction_m: v[6..].to_vec(),
        });
    }
    if out.is_empty() {
        return Err(usage(format!("{}: no data rows", path.display())));
    }
    Ok(out)
}

/// The robot, tension settings and box recorded in a CSPA file's metadata.
pub fn cspa_metadata(path: &Path) -> Result<(String, TensionSettings, PoseBox), CliError> {
    let meta = metadata(path)?;
    let get = |k: &str| {
        meta.iter()
            .find(|(key, _)| key == k)
            .map(|(_, v)| v.clone())
            .ok_or_else(|| {
                usage(format!(
                    "{}: missing `# {k}=…` metadata line (write CSPA data with `cdpr dataset cspa`)",
                    path.display()
                ))
            })
    };
    let robot = get("robot")?;
    let method = get("tension")?;
    let method = method.parse::<TensionMethod>().ok().ok_or_else(|| {
        usage(format!(
            "{}: unknown tension method `{method}`",
            path.display()
        ))
    })?;
    let reference = match get("tension_ref")?.as_str() {
        "min" => TensionReference::Min,
        "mid" => TensionReference::Mid,
        s => TensionReference::Given(crate::args::parse_list(s, "tension_ref metadata")?),
    };
    let b = parse_box(&get("box")?, "box metadata")?;
    Ok((robot, TensionSettings { method, reference }, b))
}

/// Loads a surrogate model file (usage error with the file and reason on failure).
pub fn load_model(path: &Path) -> Result<SagPredictor, CliError> {
    SagPredictor::load(path).map_err(usage)
}
