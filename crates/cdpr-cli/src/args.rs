//! Argument types shared by several commands, and their parsers (with messages that name the
//! flag and the reason).

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};

use crate::error::{usage, CliError};

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Human-readable table.
    Table,
    /// One JSON document (an array for a file of poses).
    Json,
    /// One JSON object per line, one per input row, in order.
    Jsonl,
    /// Comma-separated values with a header.
    Csv,
}

/// `--pose` or `--poses`.
#[derive(Debug, Args)]
pub struct PoseArgs {
    /// One pose `x,y,z,rx,ry,rz` (m, rad).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "x,y,z,rx,ry,rz",
        required_unless_present = "poses"
    )]
    pub pose: Option<String>,
    /// A CSV file of poses with header `x,y,z,rx,ry,rz` (streamed, one output row per row).
    #[arg(long, value_name = "FILE.csv", conflicts_with = "pose")]
    pub poses: Option<PathBuf>,
    /// Output format (default: table for one pose, jsonl for a file).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
}

impl PoseArgs {
    /// The effective output format.
    pub fn format(&self) -> Format {
        self.format.unwrap_or(if self.poses.is_some() {
            Format::Jsonl
        } else {
            Format::Table
        })
    }
}

/// Tension method, reference and load.
#[derive(Debug, Args)]
pub struct TensionFlags {
    /// Tension distribution: dsa | qpa | cf (alias fcdf) | icf.
    #[arg(long, default_value = "qpa", value_parser = parse_method)]
    pub tension: TensionMethod,
    /// Reference of the qpa objective: min | mid | v0,v1,… (N, one per cable).
    #[arg(long, default_value = "min", allow_hyphen_values = true)]
    pub tension_ref: String,
    /// Extra wrench at the platform origin in the base frame: fx,fy,fz,mx,my,mz (N, N·m).
    #[arg(long, allow_hyphen_values = true, value_name = "fx,fy,fz,mx,my,mz")]
    pub wrench: Option<String>,
    /// A point mass at the platform origin, kg.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub payload_kg: f64,
}

impl TensionFlags {
    /// The tension settings for a robot with `m` cables.
    pub fn settings(&self, m: usize) -> Result<TensionSettings, CliError> {
        let reference = match self.tension_ref.as_str() {
            "min" => TensionReference::Min,
            "mid" => TensionReference::Mid,
            s => {
                let v = parse_list(s, "--tension-ref")?;
                if v.len() != m {
                    return Err(usage(format!(
                        "--tension-ref: expected min, mid or {m} comma-separated tensions, got {} values",
                        v.len()
                    )));
                }
                TensionReference::Given(v)
            }
        };
        Ok(TensionSettings {
            method: self.tension,
            reference,
        })
    }

    /// The load.
    pub fn load(&self) -> Result<Load, CliError> {
        load_from(self.payload_kg, self.wrench.as_deref())
    }
}

/// The load from `--payload-kg` and `--wrench`.
pub fn load_from(payload_kg: f64, wrench: Option<&str>) -> Result<Load, CliError> {
    if !payload_kg.is_finite() || payload_kg < 0.0 {
        return Err(usage(format!(
            "--payload-kg: must be a finite number ≥ 0, got {payload_kg}"
        )));
    }
    let wrench = match wrench {
        None => [0.0; 6],
        Some(s) => parse_array::<6>(s, "--wrench")?,
    };
    Ok(Load { payload_kg, wrench })
}

fn parse_method(s: &str) -> Result<TensionMethod, String> {
    s.parse::<TensionMethod>()
        .ok()
        .ok_or_else(|| format!("unknown tension method `{s}` (expected dsa, qpa, cf, fcdf or icf)"))
}

/// Parses `a,b,c` into finite numbers; the message names the flag.
pub fn parse_list(s: &str, flag: &str) -> Result<Vec<f64>, CliError> {
    s.split(',')
        .enumerate()
        .map(|(i, t)| {
            let t = t.trim();
            let v: f64 = t
                .parse()
                .map_err(|_| usage(format!("{flag}: value {} `{t}` is not a number", i + 1)))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(usage(format!(
                    "{flag}: value {} `{t}` is not finite",
                    i + 1
                )))
            }
        })
        .collect()
}

/// Parses exactly `N` comma-separated finite numbers.
pub fn parse_array<const N: usize>(s: &str, flag: &str) -> Result<[f64; N], CliError> {
    let v = parse_list(s, flag)?;
    v.as_slice().try_into().map_err(|_| {
        usage(format!(
            "{flag}: expected {N} comma-separated numbers, got {}",
            v.len()
        ))
    })
}
