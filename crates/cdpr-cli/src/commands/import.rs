//! `cdpr import caspr BODIES.xml CABLES.xml …`: a robot model from another tool, as our TOML
//! (SPEC §7.4; what is mapped: docs/import.md).

use std::path::PathBuf;

use clap::{Args, Subcommand};

use cdpr::model::import::caspr::{self, CasprOptions, PlanarGravity};
use cdpr::Material;

use crate::error::{usage, CliError};

/// Arguments of `cdpr import`.
#[derive(Debug, Args)]
pub struct ImportArgs {
    #[command(subcommand)]
    pub from: ImportFrom,
}

/// The tools we import from.
#[derive(Debug, Subcommand)]
pub enum ImportFrom {
    /// A single-rigid-body CASPR model (bodies XML + cables XML), spatial or planar.
    Caspr(CasprArgs),
}

/// Arguments of `cdpr import caspr`.
#[derive(Debug, Args)]
pub struct CasprArgs {
    /// CASPR bodies file (`<bodies_system>`, one `<link_rigid>`).
    pub bodies: PathBuf,
    /// CASPR cables file (`<cables>`).
    pub cables: PathBuf,
    /// The `<cable_set id>` to import (default: the file's default_cable_set).
    #[arg(long)]
    pub cable_set: Option<String>,
    /// Cable diameter, m (CASPR models have none).
    #[arg(long, default_value_t = 0.004)]
    pub diameter_m: f64,
    /// Cable material: steel | dyneema.
    #[arg(long, default_value = "steel")]
    pub material: String,
    /// Raise every cable's minimum tension to at least this, N (CASPR's force_min is often
    /// 0, at which a sagging cable cannot hang).
    #[arg(long)]
    pub tension_min_n: Option<f64>,
    /// Robot name (default: the bodies file's name without `_bodies.xml`).
    #[arg(long)]
    pub name: Option<String>,
    /// Gravity of a planar x–y model: out-of-plane (as in CASPR, default) | in-plane (the
    /// robot stands in a vertical plane).
    #[arg(long, default_value = "out-of-plane")]
    pub planar_gravity: String,
    /// Write the TOML here instead of stdout.
    #[arg(long, value_name = "FILE.toml")]
    pub out: Option<PathBuf>,
}

/// Runs `cdpr import`.
pub fn run(a: &ImportArgs) -> Result<(), CliError> {
    match &a.from {
        ImportFrom::Caspr(c) => run_caspr(c),
    }
}

fn run_caspr(a: &CasprArgs) -> Result<(), CliError> {
    if !(a.diameter_m.is_finite() && a.diameter_m > 0.0) {
        return Err(usage(format!(
            "--diameter-m: must be a finite positive number, got {}",
            a.diameter_m
        )));
    }
    if let Some(t) = a.tension_min_n {
        if !(t.is_finite() && t >= 0.0) {
            return Err(usage(format!(
                "--tension-min-n: must be a finite number ≥ 0, got {t}"
            )));
        }
    }
    let material = a
        .material
        .parse::<Material>()
        .map_err(|e| usage(format!("--material: {e}")))?;
    let planar_gravity = a
        .planar_gravity
        .parse::<PlanarGravity>()
        .map_err(|e| usage(format!("--planar-gravity: {e}")))?;
    let options = CasprOptions {
        cable_set: a.cable_set.clone(),
        diameter_m: a.diameter_m,
        material,
        tension_min_n: a.tension_min_n,
        name: a.name.clone(),
        planar_gravity,
    };
    let imported = caspr::import_files(&a.bodies, &a.cables, &options).map_err(usage)?;
    let text = imported.to_toml();
    match &a.out {
        Some(path) => std::fs::write(path, text)
            .map_err(|e| usage(format!("--out {}: cannot write: {e}", path.display()))),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}
