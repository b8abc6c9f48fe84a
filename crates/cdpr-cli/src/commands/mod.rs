//! One module per subcommand; each parses its flags, calls the library and prints.

pub mod calibrate;
pub mod dataset;
pub mod eval;
pub mod experiment;
pub mod fk;
pub mod ik;
pub mod import;
pub mod merge;
pub mod path;
pub mod predict;
pub mod robots;
pub mod sag;
pub mod show;
pub mod simulate;
pub mod stiffness;
pub mod stream;
pub mod surrogate_io;
pub mod tension;
pub mod train;
pub mod trajectory;
pub mod view;
pub mod workspace;

use std::path::Path;

use crate::error::CliError;
use crate::input::{CsvRows, Row};

/// Pose column names of a `--poses` file.
pub const POSE_COLUMNS: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// The rows of `--pose` (one) or `--poses FILE`.
pub fn pose_rows(
    pose: Option<&str>,
    poses: Option<&Path>,
) -> Result<Box<dyn Iterator<Item = Row> + Send>, CliError> {
    match (pose, poses) {
        (Some(p), _) => {
            let v = crate::args::parse_array::<6>(p, "--pose")?;
            Ok(Box::new(std::iter::once(Row {
                values: Ok(v.to_vec()),
            })))
        }
        (None, Some(f)) => Ok(Box::new(CsvRows::open(f, &POSE_COLUMNS, &[])?)),
        (None, None) => Err(crate::error::usage(
            "give --pose x,y,z,rx,ry,rz or --poses FILE.csv",
        )),
    }
}

/// The six pose numbers of a row (NaN where the row is unusable), for error reports.
pub fn row_pose(row: &Row) -> [f64; 6] {
    let mut p = [f64::NAN; 6];
    if let Ok(v) = &row.values {
        for (d, s) in p.iter_mut().zip(v) {
            *d = *s;
        }
    }
    p
}
