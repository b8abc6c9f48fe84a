//! Argument types shared by several commands, and their parsers (with messages that name the
//! flag and the reason).

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use cdpr::request::{self, Arg, Frontend, IkOptions, Opt};
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionSettings};

use crate::error::CliError;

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
        Ok(self.options("straight", "decoupled").tension_settings(m)?)
    }

    /// The load.
    pub fn load(&self) -> Result<Load, CliError> {
        load_from(self.payload_kg, self.wrench.as_deref())
    }

    /// The pipeline options with `--cable` and `--coupling`.
    pub fn options<'a>(&'a self, cable: &'a str, coupling: &'a str) -> IkOptions<'a> {
        IkOptions {
            tension: self.tension,
            tension_ref: Arg::Text(&self.tension_ref),
            cable,
            coupling,
            payload_kg: self.payload_kg,
            wrench: self.wrench.as_deref().map(Arg::Text),
        }
    }
}

/// The load from `--payload-kg` and `--wrench`.
pub fn load_from(payload_kg: f64, wrench: Option<&str>) -> Result<Load, CliError> {
    Ok(request::load(payload_kg, wrench.map(Arg::Text))?)
}

fn parse_method(s: &str) -> Result<TensionMethod, String> {
    request::tension_method(s).map_err(|e| e.reason(Frontend::Cli))
}

/// Parses `a,b,c` into finite numbers; the message names the flag.
pub fn parse_list(s: &str, flag: &'static str) -> Result<Vec<f64>, CliError> {
    Ok(request::parse_list(s, Opt::label(flag))?)
}

/// Parses exactly `N` comma-separated finite numbers.
pub fn parse_array<const N: usize>(s: &str, flag: &'static str) -> Result<[f64; N], CliError> {
    Ok(request::parse_array::<N>(s, Opt::label(flag))?)
}
