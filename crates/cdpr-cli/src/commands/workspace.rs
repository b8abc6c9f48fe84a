//! `cdpr workspace ROBOT --criterion wcw|wfw (--grid … [--orientation …] | --position …
//! --orientation-grid …) --out FILE.csv [--plot FILE.png|FILE.svg]`.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Args, ValueEnum};

use cdpr::cable::CableModel;
use cdpr::statics::Load;
use cdpr::tension::{TensionMethod, TensionSettings};
use cdpr::workspace::{
    evaluate_grid, CableChoice, Criterion, GridAxis, GridSummary, Method, PointResult,
    SaggingCables, WfwMargin, WorkspaceGrid, WorkspaceSettings, WrenchSet,
};

use crate::args::parse_array;
use crate::error::{usage, CliError};
use crate::plot::{PlotFormat, SlicePlot};

/// Grids with at least this many points show a progress bar (when stderr is a terminal).
const PROGRESS_MIN_POINTS: usize = 100_000;

/// Workspace criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CriterionArg {
    /// Wrench-closure workspace.
    Wcw,
    /// Wrench-feasible workspace (gravity, payload, --wrench, --wrench-box).
    Wfw,
}

/// How the criterion is decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Hyperplane shifting (exact facets of the available wrench set).
    Hyperplane,
    /// Linear programs by the dual simplex (WFW: one per wrench-box vertex).
    Lp,
}

/// WFW margin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MarginArg {
    /// Capacity margin, N (hyperplane method only).
    Capacity,
    /// Tension distance to the bounds, N.
    TensionDistance,
}

/// Cable model of the workspace.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CableArg {
    /// Massless straight cables (exact facets or LPs).
    Straight,
    /// Heavy inextensible cables: feasibility through the coupled sag model.
    Catenary,
    /// Heavy elastic cables (Irvine): feasibility through the coupled sag model.
    ElasticCatenary,
}

/// Tension method of the coupled sag model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TensionArg {
    /// Linear program min Σ τ (dual simplex).
    Dsa,
    /// Quadratic program min ½‖τ − τ_min‖² (active set).
    Qpa,
}

/// Arguments of `cdpr workspace`.
#[derive(Debug, Args)]
pub struct WorkspaceArgs {
    /// A built-in robot name or a path to a robot .toml file.
    pub robot: String,
    /// wcw | wfw.
    #[arg(long, value_enum)]
    pub criterion: CriterionArg,
    /// Position grid x0:x1:nx,y0:y1:ny,z0:z1:nz (m; endpoints included).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "x0:x1:nx,y0:y1:ny,z0:z1:nz",
        required_unless_present = "orientation_grid"
    )]
    pub grid: Option<String>,
    /// Fixed orientation rx,ry,rz (rad) of a position grid (default 0,0,0).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "rx,ry,rz",
        requires = "grid"
    )]
    pub orientation: Option<String>,
    /// Fixed position x,y,z (m) of an orientation grid.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "x,y,z",
        requires = "orientation_grid"
    )]
    pub position: Option<String>,
    /// Orientation grid rx0:rx1:n,ry0:ry1:n,rz0:rz1:n (rad; endpoints included).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "rx0:rx1:n,ry0:ry1:n,rz0:rz1:n",
        conflicts_with = "grid",
        requires = "position"
    )]
    pub orientation_grid: Option<String>,
    /// Cable model. Sagging models (catenary, elastic-catenary) decide WFW with the coupled
    /// sag IK (a point is feasible iff it converges within the tension bounds for every
    /// required wrench; margin: the coupled solution's tension slack, N) and also run the
    /// straight criterion on the same grid for comparison (CSV column feasible_straight).
    #[arg(long, value_enum, default_value = "straight")]
    pub cable: CableArg,
    /// Tension method of the coupled sag model (sagging cables only; default qpa).
    #[arg(long, value_enum)]
    pub tension: Option<TensionArg>,
    /// hyperplane | lp.
    #[arg(long, value_enum, default_value = "hyperplane")]
    pub method: MethodArg,
    /// WFW margin: capacity (default with hyperplane) | tension-distance (default with lp).
    #[arg(long, value_enum)]
    pub margin: Option<MarginArg>,
    /// Extra wrench at the platform origin in the base frame: fx,fy,fz,mx,my,mz (N, N·m).
    #[arg(long, allow_hyphen_values = true, value_name = "fx,fy,fz,mx,my,mz")]
    pub wrench: Option<String>,
    /// A point mass at the platform origin, kg.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub payload_kg: f64,
    /// Half-widths of a box of wrenches around the external wrench (N, N·m, ≥ 0).
    #[arg(long, allow_hyphen_values = true, value_name = "fx,fy,fz,mx,my,mz")]
    pub wrench_box: Option<String>,
    /// CSV output with columns x,y,z,rx,ry,rz,feasible,margin.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Slice picture (.png or .svg).
    #[arg(long, value_name = "FILE.png|FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// Parses `a:b:n,c:d:n,e:f:n` (the message names the flag).
fn parse_axes(s: &str, flag: &str) -> Result<[GridAxis; 3], CliError> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(usage(format!(
            "{flag}: expected 3 comma-separated ranges start:end:count, got {}",
            parts.len()
        )));
    }
    let mut axes = [GridAxis::fixed(0.0); 3];
    for (i, p) in parts.iter().enumerate() {
        let f: Vec<&str> = p.split(':').map(str::trim).collect();
        if f.len() != 3 {
            return Err(usage(format!(
                "{flag}: range {} `{p}` is not start:end:count",
                i + 1
            )));
        }
        let number = |t: &str| -> Result<f64, CliError> {
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    usage(format!(
                        "{flag}: range {} `{p}`: `{t}` is not a finite number",
                        i + 1
                    ))
                })
        };
        let count: usize = f[2].parse().map_err(|_| {
            usage(format!(
                "{flag}: range {} `{p}`: count `{}` is not a positive integer",
                i + 1,
                f[2]
            ))
        })?;
        axes[i] = GridAxis::new(number(f[0])?, number(f[1])?, count);
    }
    Ok(axes)
}

impl WorkspaceArgs {
    fn grid(&self) -> Result<WorkspaceGrid, CliError> {
        match (&self.grid, &self.orientation_grid) {
            (Some(g), _) => {
                let [x, y, z] = parse_axes(g, "--grid")?;
                let angles = match &self.orientation {
                    Some(o) => parse_array::<3>(o, "--orientation")?,
                    None => [0.0; 3],
                };
                Ok(WorkspaceGrid::positions(x, y, z, angles))
            }
            (None, Some(o)) => {
                let [rx, ry, rz] = parse_axes(o, "--orientation-grid")?;
                let p = self
                    .position
                    .as_deref()
                    .ok_or_else(|| usage("--orientation-grid needs --position x,y,z"))?;
                Ok(WorkspaceGrid::orientations(
                    parse_array::<3>(p, "--position")?,
                    rx,
                    ry,
                    rz,
                ))
            }
            (None, None) => Err(usage("give --grid … or --position … --orientation-grid …")),
        }
    }

    fn settings(&self) -> Result<WorkspaceSettings, CliError> {
        let model = match self.cable {
            CableArg::Straight => None,
            CableArg::Catenary => Some(CableModel::Catenary),
            CableArg::ElasticCatenary => Some(CableModel::ElasticCatenary),
        };
        let cable = match model {
            None => {
                if self.tension.is_some() {
                    return Err(usage(
                        "--tension applies to sagging cables (--cable catenary|elastic-catenary) only",
                    ));
                }
                CableChoice::Straight
            }
            Some(model) => {
                if self.criterion == CriterionArg::Wcw {
                    return Err(usage(
                        "--cable: sagging cables apply to --criterion wfw only (WCW allows unbounded \
                         tensions, under which sagging cables become straight)",
                    ));
                }
                if self.margin.is_some() {
                    return Err(usage(
                        "--margin: with sagging cables the margin is the coupled solution's tension slack",
                    ));
                }
                let method = match self.tension.unwrap_or(TensionArg::Qpa) {
                    TensionArg::Dsa => TensionMethod::Dsa,
                    TensionArg::Qpa => TensionMethod::Qpa,
                };
                CableChoice::Sagging(SaggingCables {
                    model,
                    tension: TensionSettings {
                        method,
                        ..TensionSettings::default()
                    },
                    ..SaggingCables::default()
                })
            }
        };
        let method = match self.method {
            MethodArg::Hyperplane => Method::HyperplaneShifting,
            MethodArg::Lp => Method::LinearProgram,
        };
        let wfw_margin = match (self.margin, method) {
            (Some(MarginArg::Capacity), Method::LinearProgram) => {
                return Err(usage(
                    "--margin capacity needs --method hyperplane (the LP method computes the tension distance)",
                ))
            }
            (Some(MarginArg::Capacity), _) | (None, Method::HyperplaneShifting) => {
                WfwMargin::Capacity
            }
            (Some(MarginArg::TensionDistance), _) | (None, Method::LinearProgram) => {
                WfwMargin::TensionDistance
            }
        };
        let criterion = match self.criterion {
            CriterionArg::Wcw => {
                if self.wrench.is_some() || self.wrench_box.is_some() || self.payload_kg != 0.0 {
                    return Err(usage(
                        "--wrench, --wrench-box and --payload-kg apply to --criterion wfw only",
                    ));
                }
                if self.margin.is_some() {
                    return Err(usage("--margin applies to --criterion wfw only"));
                }
                Criterion::Wcw
            }
            CriterionArg::Wfw => {
                if !self.payload_kg.is_finite() || self.payload_kg < 0.0 {
                    return Err(usage(format!(
                        "--payload-kg: must be a finite number ≥ 0, got {}",
                        self.payload_kg
                    )));
                }
                let wrench = match &self.wrench {
                    Some(s) => parse_array::<6>(s, "--wrench")?,
                    None => [0.0; 6],
                };
                let half_widths = match &self.wrench_box {
                    Some(s) => parse_array::<6>(s, "--wrench-box")?,
                    None => [0.0; 6],
                };
                if let Some(v) = half_widths.iter().find(|v| **v < 0.0) {
                    return Err(usage(format!(
                        "--wrench-box: half-widths must be ≥ 0, got {v}"
                    )));
                }
                Criterion::Wfw(WrenchSet {
                    load: Load {
                        payload_kg: self.payload_kg,
                        wrench,
                    },
                    half_widths,
                })
            }
        };
        Ok(WorkspaceSettings {
            criterion,
            method,
            wfw_margin,
            cable,
            ..WorkspaceSettings::default()
        })
    }
}

/// Runs the grid, writes the CSV (and the picture), prints the summary.
pub fn run(a: &WorkspaceArgs) -> Result<(), CliError> {
    let robot = cdpr::model::load_robot(&a.robot)?;
    let settings = a.settings()?;
    let grid = a.grid()?;
    grid.check_for(&robot)
        .map_err(|e| usage(format!("grid: {e}")))?;
    let plot_format = match &a.plot {
        Some(p) => Some(PlotFormat::from_path(p)?),
        None => None,
    };
    if plot_format.is_some() && grid.varying_axes().len() < 2 {
        return Err(usage(
            "--plot: the grid must vary along at least two axes to draw slices",
        ));
    }
    let file = File::create(&a.out)
        .map_err(|e| usage(format!("--out {}: cannot create: {e}", a.out.display())))?;

    let bar = (grid.len() >= PROGRESS_MIN_POINTS && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(grid.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {human_pos}/{human_len} points, eta {eta}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        bar
    });
    let start = Instant::now();
    let results = evaluate_grid(&robot, &settings, &grid, &|k| {
        if let Some(b) = &bar {
            b.inc(k as u64);
        }
    })
    .map_err(|e| usage(format!("workspace: {e}")))?;
    // With sagging cables: the straight criterion on the same grid, for the comparison.
    let straight = if settings.cable.is_sagging() {
        let s = WorkspaceSettings {
            cable: CableChoice::Straight,
            ..settings.clone()
        };
        Some(
            evaluate_grid(&robot, &s, &grid, &|_| {})
                .map_err(|e| usage(format!("workspace: {e}")))?,
        )
    } else {
        None
    };
    let compute_s = start.elapsed().as_secs_f64();
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    write_csv(file, &a.out, &grid, &results, straight.as_deref())?;
    let summary = GridSummary::new(&grid, &results);
    if let (Some(path), Some(format)) = (&a.plot, plot_format) {
        SlicePlot {
            robot: &robot,
            grid: &grid,
            results: &results,
            settings: &settings,
        }
        .write(path, format)?;
    }
    let total_s = start.elapsed().as_secs_f64();
    print_summary(a, &robot, &settings, &grid, &summary, compute_s, total_s)?;
    if let Some(st) = &straight {
        print_comparison(&grid, &results, st)?;
    }
    Ok(())
}

fn write_csv(
    file: File,
    path: &Path,
    grid: &WorkspaceGrid,
    results: &[PointResult],
    straight: Option<&[PointResult]>,
) -> Result<(), CliError> {
    let fail = |e: std::io::Error| usage(format!("--out {}: cannot write: {e}", path.display()));
    let mut out = BufWriter::with_capacity(1 << 16, file);
    let extra = if straight.is_some() {
        ",feasible_straight"
    } else {
        ""
    };
    writeln!(out, "x,y,z,rx,ry,rz,feasible,margin{extra}").map_err(fail)?;
    let mut line = String::with_capacity(160);
    for (i, r) in results.iter().enumerate() {
        use std::fmt::Write as _;
        line.clear();
        for v in grid.point(i) {
            // shortest round-trip representation, like `num`, without an allocation
            let _ = write!(line, "{v},");
        }
        line.push_str(if r.feasible { "true," } else { "false," });
        if !r.margin.is_nan() {
            let _ = write!(line, "{}", r.margin);
        }
        if let Some(st) = straight {
            line.push_str(if st[i].feasible { ",true" } else { ",false" });
        }
        line.push('\n');
        out.write_all(line.as_bytes()).map_err(fail)?;
    }
    out.flush().map_err(fail)
}

fn print_summary(
    a: &WorkspaceArgs,
    robot: &cdpr::Robot,
    settings: &WorkspaceSettings,
    grid: &WorkspaceGrid,
    s: &GridSummary,
    compute_s: f64,
    total_s: f64,
) -> Result<(), CliError> {
    let names = super::POSE_COLUMNS;
    let varying = grid.varying_axes();
    let dims: Vec<String> = varying
        .iter()
        .map(|&k| format!("{} {}", names[k], short(grid.axes[k].extent())))
        .collect();
    let (unit, kind) = if varying.iter().all(|&k| k < 3) {
        ("m", "volume")
    } else if varying.iter().all(|&k| k >= 3) {
        ("rad", "orientation volume")
    } else {
        ("", "measure")
    };
    let power = match varying.len() {
        0 | 1 => String::new(),
        2 => "²".into(),
        _ => "³".into(),
    };
    let mut out = std::io::stdout().lock();
    let margin = match settings.criterion {
        Criterion::Wcw => format!("{} (normalised)", settings.margin_name()),
        Criterion::Wfw(_) => format!("{}, {}", settings.margin_name(), settings.margin_unit()),
    };
    let method = match &settings.cable {
        CableChoice::Sagging(s) => format!("coupled sag IK ({})", s.tension.method.name()),
        _ => settings.method.name().to_string(),
    };
    writeln!(
        out,
        "robot {}  criterion {}  method {}  margin: {}  cable {}",
        robot.name(),
        settings.criterion.name(),
        method,
        margin,
        settings.cable.name()
    )?;
    writeln!(
        out,
        "points {}  feasible {} ({:.2} %)",
        s.points,
        s.feasible,
        100.0 * s.fraction
    )?;
    writeln!(
        out,
        "feasible {kind} {:.6} {unit}{power}  (fraction × box {} = {:.6} {unit}{power})",
        s.feasible_measure,
        dims.join(" × "),
        s.box_measure
    )?;
    writeln!(
        out,
        "time {:.3} s ({:.3} s evaluating, {} threads)  {:.0} points/s",
        total_s,
        compute_s,
        rayon::current_num_threads(),
        s.points as f64 / total_s.max(1e-12)
    )?;
    write!(out, "csv {}", a.out.display())?;
    if let Some(p) = &a.plot {
        write!(out, "  plot {}", p.display())?;
    }
    writeln!(out)?;
    Ok(())
}

/// The sagging-vs-straight summary line.
fn print_comparison(
    grid: &WorkspaceGrid,
    sag: &[PointResult],
    straight: &[PointResult],
) -> Result<(), CliError> {
    let only_straight = sag
        .iter()
        .zip(straight)
        .filter(|(s, t)| t.feasible && !s.feasible)
        .count();
    let only_sag = sag
        .iter()
        .zip(straight)
        .filter(|(s, t)| s.feasible && !t.feasible)
        .count();
    let st = GridSummary::new(grid, straight);
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "straight cables: feasible {} ({:.2} %)",
        st.feasible,
        100.0 * st.fraction
    )?;
    writeln!(
        out,
        "{} points change: {} feasible only with straight cables, {} only with sagging",
        only_straight + only_sag,
        only_straight,
        only_sag
    )?;
    Ok(())
}

/// A length for the summary: at most 6 significant decimals, no trailing zeros.
fn short(v: f64) -> String {
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
