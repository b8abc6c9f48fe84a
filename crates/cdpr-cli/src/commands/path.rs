//! The path, timing and sampling flags shared by `trajectory` and `simulate`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use nalgebra::Vector3;

use cdpr::trajectory::{Path, Sampling, TimeScaling, TimedPath, Trajectory, TrajectorySettings};
use cdpr::Pose;

use super::POSE_COLUMNS;
use crate::args::parse_array;
use crate::error::{usage, CliError};
use crate::input::CsvRows;

/// Path kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PathKind {
    /// Straight line `--start` → `--end`.
    Line,
    /// Closed circle `--center`, `--radius` (`--tilt-x-deg`).
    Circle,
    /// Waypoints of `--waypoints FILE.csv` (header x,y,z,rx,ry,rz).
    Polyline,
}

/// Time scaling kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Timing {
    /// Trapezoidal velocity.
    Trapezoidal,
    /// Quintic polynomial (zero velocity and acceleration at the ends).
    Quintic,
}

/// Path, time scaling and sampling.
#[derive(Debug, Args)]
pub struct PathArgs {
    /// Path: line | circle | polyline.
    #[arg(long, value_enum, required = true)]
    pub path: Option<PathKind>,
    /// Circle centre x,y,z (m).
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,z")]
    pub center: Option<String>,
    /// Circle radius (m).
    #[arg(long, allow_hyphen_values = true)]
    pub radius: Option<f64>,
    /// Tilt of the circle's plane about the base x axis (degrees).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub tilt_x_deg: f64,
    /// Line start x,y,z (m).
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,z")]
    pub start: Option<String>,
    /// Line end x,y,z (m).
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,z")]
    pub end: Option<String>,
    /// Polyline waypoints: CSV with header x,y,z,rx,ry,rz.
    #[arg(long, value_name = "FILE.csv")]
    pub waypoints: Option<PathBuf>,
    /// Constant orientation rx,ry,rz (rad) of line and circle.
    #[arg(long, allow_hyphen_values = true, value_name = "rx,ry,rz")]
    pub orientation: Option<String>,
    /// Time scaling.
    #[arg(long, value_enum, default_value = "trapezoidal")]
    pub timing: Timing,
    /// Largest path speed (m/s).
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub max_velocity_m_s: f64,
    /// Largest path acceleration (m/s²).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub max_acceleration_m_s2: f64,
    /// Number of nodes (circle: N distinct poses, the first not repeated; open paths: both
    /// ends included). Default 126 unless --period-s is given.
    #[arg(long, conflicts_with = "period_s")]
    pub nodes: Option<usize>,
    /// Sample at a fixed control period instead of nodes (s).
    #[arg(long, allow_hyphen_values = true)]
    pub period_s: Option<f64>,
}

fn flag_for(name: &str) -> &str {
    match name {
        "radius_m" => "--radius",
        "nodes" => "--nodes",
        "period_s" => "--period-s",
        "max_velocity_m_s" => "--max-velocity-m-s",
        "max_acceleration_m_s2" => "--max-acceleration-m-s2",
        "end_m" => "--end (it equals --start)",
        "tilt_x_deg" => "--tilt-x-deg",
        _ => name,
    }
}

fn need<'a>(v: &'a Option<String>, flag: &str, path: &str) -> Result<&'a str, CliError> {
    v.as_deref()
        .ok_or_else(|| usage(format!("--path {path} needs {flag}")))
}

impl PathArgs {
    /// The geometric path.
    pub fn geometric(&self) -> Result<Path, CliError> {
        let orientation = match &self.orientation {
            Some(s) => Vector3::from(parse_array::<3>(s, "--orientation")?),
            None => Vector3::zeros(),
        };
        let ignored = |flags: &[(&str, bool)], path: &str| -> Result<(), CliError> {
            match flags.iter().find(|(_, given)| *given) {
                Some((f, _)) => Err(usage(format!("{f} does not apply to --path {path}"))),
                None => Ok(()),
            }
        };
        let kind = self
            .path
            .ok_or_else(|| usage("give --path line|circle|polyline"))?;
        Ok(match kind {
            PathKind::Line => {
                ignored(
                    &[
                        ("--center", self.center.is_some()),
                        ("--radius", self.radius.is_some()),
                        ("--waypoints", self.waypoints.is_some()),
                    ],
                    "line",
                )?;
                Path::Line {
                    start_m: Vector3::from(parse_array::<3>(
                        need(&self.start, "--start x,y,z", "line")?,
                        "--start",
                    )?),
                    end_m: Vector3::from(parse_array::<3>(
                        need(&self.end, "--end x,y,z", "line")?,
                        "--end",
                    )?),
                    orientation_rad: orientation,
                }
            }
            PathKind::Circle => {
                ignored(
                    &[
                        ("--start", self.start.is_some()),
                        ("--end", self.end.is_some()),
                        ("--waypoints", self.waypoints.is_some()),
                    ],
                    "circle",
                )?;
                Path::Circle {
                    center_m: Vector3::from(parse_array::<3>(
                        need(&self.center, "--center x,y,z", "circle")?,
                        "--center",
                    )?),
                    radius_m: self
                        .radius
                        .ok_or_else(|| usage("--path circle needs --radius R"))?,
                    tilt_x_deg: self.tilt_x_deg,
                    orientation_rad: orientation,
                }
            }
            PathKind::Polyline => {
                ignored(
                    &[
                        ("--center", self.center.is_some()),
                        ("--radius", self.radius.is_some()),
                        ("--start", self.start.is_some()),
                        ("--end", self.end.is_some()),
                        ("--orientation", self.orientation.is_some()),
                    ],
                    "polyline",
                )?;
                let file = self
                    .waypoints
                    .as_ref()
                    .ok_or_else(|| usage("--path polyline needs --waypoints FILE.csv"))?;
                let mut waypoints = Vec::new();
                for row in CsvRows::open(file, &POSE_COLUMNS, &[])? {
                    let v = row.values.map_err(usage)?;
                    waypoints.push(Pose::from_slice(&v).map_err(|e| {
                        usage(format!(
                            "{}: waypoint {}: {e}",
                            file.display(),
                            waypoints.len() + 1
                        ))
                    })?);
                }
                Path::Polyline { waypoints }
            }
        })
    }

    /// The trajectory settings.
    pub fn settings(&self) -> TrajectorySettings {
        let (v, a) = (self.max_velocity_m_s, self.max_acceleration_m_s2);
        TrajectorySettings {
            time_scaling: match self.timing {
                Timing::Trapezoidal => TimeScaling::Trapezoidal {
                    max_velocity_m_s: v,
                    max_acceleration_m_s2: a,
                },
                Timing::Quintic => TimeScaling::Quintic {
                    max_velocity_m_s: v,
                    max_acceleration_m_s2: a,
                },
            },
            sampling: match self.period_s {
                Some(dt) => Sampling::Period(dt),
                None => Sampling::Nodes(self.nodes.unwrap_or(126)),
            },
            ..TrajectorySettings::default()
        }
    }

    /// The timed path and its samples; invalid parameters are usage errors naming the flag.
    pub fn plan(&self) -> Result<(TimedPath, Trajectory), CliError> {
        let path = self.geometric()?;
        let settings = self.settings();
        let err = |e: cdpr::TrajectoryError| {
            let cdpr::TrajectoryError::InvalidParameter { name, reason } = e;
            usage(format!("{}: {reason}", flag_for(&name)))
        };
        let timed = TimedPath::new(&path, &settings).map_err(err)?;
        let traj = timed.sample(settings.sampling).map_err(err)?;
        Ok((timed, traj))
    }
}
