//! `cdpr sag`: one cable (from flags) or a CSV of cables, solved by the chosen cable model,
//! in either direction: given the platform-end tension (`--tension-n`, on the taut or the
//! slack branch, `--branch`) or given the unstrained length (`--length-m`).

mod report;

use std::path::PathBuf;

use clap::Args;

use cdpr::cable::{CableModel, CableParams, CableSolver, CatenaryBranch};
use cdpr::request::{self, opt, SagCable, SagCableOptions};

use crate::args::Format;
use crate::error::{usage, CliError};
use crate::input::{CsvRows, Row};
use crate::output::{render, Emitter};

use report::Asked;
pub use report::SagReport;

/// Arguments of `cdpr sag`.
#[derive(Debug, Args)]
pub struct SagArgs {
    /// Horizontal distance anchor → platform end, m (≥ 0).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "input")]
    pub horizontal_m: Option<f64>,
    /// Height of the platform end above the anchor, m (negative: below).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "input")]
    pub vertical_m: Option<f64>,
    /// Tension at the platform end, N (the given-tension problem).
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present_any = ["input", "length_m"],
        conflicts_with = "length_m"
    )]
    pub tension_n: Option<f64>,
    /// Unstrained length L0, m, instead of a tension: solves for H, V and the tensions (the
    /// plant's problem).
    #[arg(long, allow_hyphen_values = true)]
    pub length_m: Option<f64>,
    /// Which root of the given-tension problem: taut (the shorter cable, default) | slack
    /// (the longer cable past the tension minimum, with the same platform-end tension).
    #[arg(long, default_value = "taut", conflicts_with = "length_m")]
    pub branch: String,
    /// Take the cable properties from this robot (built-in name or .toml).
    #[arg(long, conflicts_with_all = ["diameter_m", "linear_density_kg_per_m", "axial_stiffness_n", "youngs_modulus_pa"])]
    pub robot: Option<String>,
    /// Which cable of --robot.
    #[arg(long, default_value_t = 0, requires = "robot")]
    pub cable_index: usize,
    /// Cable diameter, m (density and modulus from --material unless given).
    #[arg(long, allow_hyphen_values = true)]
    pub diameter_m: Option<f64>,
    /// Material for --diameter-m (or a `diameter_m` CSV column): steel | dyneema.
    #[arg(long, default_value = "steel")]
    pub material: String,
    /// Mass per unstrained metre, kg/m.
    #[arg(long, allow_hyphen_values = true)]
    pub linear_density_kg_per_m: Option<f64>,
    /// Young's modulus, Pa, on the nominal area π d²/4 (needs --diameter-m).
    #[arg(
        long,
        allow_hyphen_values = true,
        requires = "diameter_m",
        conflicts_with = "axial_stiffness_n"
    )]
    pub youngs_modulus_pa: Option<f64>,
    /// Axial stiffness EA, N (instead of a modulus and a diameter).
    #[arg(long, allow_hyphen_values = true)]
    pub axial_stiffness_n: Option<f64>,
    /// Cable model: straight | elastic | catenary | elastic-catenary.
    #[arg(long, default_value = "catenary")]
    pub model: String,
    /// A CSV with header `horizontal_m,vertical_m` and `tension_n` or `length_m`
    /// [,`diameter_m`]; one output row per row.
    #[arg(long, value_name = "FILE.csv")]
    pub input: Option<PathBuf>,
    /// Output format (default: table for one cable, jsonl for a file).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Gravity, m/s² (magnitude) for --diameter-m / --linear-density-kg-per-m.
    #[arg(long, default_value_t = 9.81)]
    pub gravity_m_s2: f64,
}

/// How the cable parameters are found.
enum Source {
    Fixed(CableParams),
    PerRow(SagCable),
}

/// What is given besides the end point.
#[derive(Clone, Copy)]
enum Given {
    /// The platform-end tension, N, and the branch of the root.
    Tension(CatenaryBranch),
    /// The unstrained length, m.
    Length,
}

fn source(a: &SagArgs, model: CableModel, has_diameter_column: bool) -> Result<Source, CliError> {
    if let Some(r) = &a.robot {
        request::positive(opt::GRAVITY_M_S2, a.gravity_m_s2)?;
        let robot = cdpr::model::load_robot(r)?;
        let c = request::robot_cable(&robot, a.cable_index)?;
        let params = CableParams::from_properties(&c.props, robot.gravity_m_s2());
        let whose = format!(
            "cable {} of robot {} (no Young's modulus)",
            a.cable_index,
            robot.name()
        );
        request::stiffness_for(model, &params, &whose)?;
        return Ok(Source::Fixed(params));
    }
    let options = SagCableOptions {
        diameter_m: a.diameter_m,
        material: &a.material,
        linear_density_kg_per_m: a.linear_density_kg_per_m,
        youngs_modulus_pa: a.youngs_modulus_pa,
        axial_stiffness_n: a.axial_stiffness_n,
        gravity_m_s2: a.gravity_m_s2,
    };
    match options.resolve(has_diameter_column)? {
        Some(c) => match c.fixed() {
            Some(params) => {
                let whose = "a cable given by --linear-density-kg-per-m";
                request::stiffness_for(model, &params, whose)?;
                Ok(Source::Fixed(params))
            }
            // Per-row diameters take the material's modulus: always a stiffness.
            None => Ok(Source::PerRow(c)),
        },
        None => Err(usage(
            "give the cable: --robot R [--cable-index i], --diameter-m D [--material M], \
             --linear-density-kg-per-m P, or a diameter_m column in --input",
        )),
    }
}

/// One cable: end point `(x, z)` and the tension or length `q`.
fn solve(
    model: CableModel,
    params: CableParams,
    x: f64,
    z: f64,
    q: f64,
    given: Given,
) -> SagReport {
    let solver = CableSolver::new(model, params);
    match given {
        Given::Tension(branch) => {
            let s = match branch {
                CatenaryBranch::Taut => solver.solve_tension(x, z, q),
                slack => solver.solve_tension_branch(x, z, q, slack),
            };
            let asked = Asked {
                tension_n: Some(q),
                slack: branch == CatenaryBranch::Slack,
            };
            SagReport::from_solution(&solver, x, z, &s, asked)
        }
        Given::Length => {
            let s = solver.solve_length(x, z, q);
            let asked = Asked {
                tension_n: None,
                slack: false,
            };
            SagReport::from_solution(&solver, x, z, &s, asked)
        }
    }
}

/// Runs `cdpr sag`.
pub fn run(a: &SagArgs) -> Result<(), CliError> {
    let model = request::sag_model(&a.model)?;
    let branch = a
        .branch
        .parse::<CatenaryBranch>()
        .map_err(|e| usage(format!("--branch: {e}")))?;
    let Some(path) = &a.input else {
        let x = a.horizontal_m.unwrap_or(f64::NAN);
        let z = a.vertical_m.unwrap_or(f64::NAN);
        let (q, given) = match (a.tension_n, a.length_m) {
            (_, Some(l)) => (l, Given::Length),
            (t, None) => (t.unwrap_or(f64::NAN), Given::Tension(branch)),
        };
        let Source::Fixed(p) = source(a, model, false)? else {
            return Err(CliError::Internal("diameter source without a file".into()));
        };
        let mut out = Emitter::new(a.format.unwrap_or(Format::Table), true);
        out.emit(&solve(model, p, x, z, q, given))?;
        return out.finish();
    };
    let rows = CsvRows::open(
        path,
        &["horizontal_m", "vertical_m"],
        &["tension_n", "length_m", "diameter_m"],
    )?;
    let given = match (rows.has_optional(0), rows.has_optional(1)) {
        (true, false) => Given::Tension(branch),
        (false, true) if a.branch == "taut" => Given::Length,
        (false, true) => {
            return Err(usage(format!(
                "{}: --branch applies to a given tension (a `tension_n` column), not to a `length_m` column",
                path.display()
            )))
        }
        (has_t, _) => {
            return Err(usage(format!(
                "{}: the header needs exactly one of the columns `tension_n` and `length_m` ({})",
                path.display(),
                if has_t { "both found" } else { "neither found" }
            )))
        }
    };
    let column = match given {
        Given::Tension(_) => 2,
        Given::Length => 3,
    };
    let src = source(a, model, rows.has_optional(2))?;
    let format = a.format.unwrap_or(Format::Jsonl);
    let mut out = Emitter::new(format, false);
    crate::batch::run_blocks(
        rows,
        || (),
        |_, row: &Row, index, buf| {
            let report = match &row.values {
                Err(m) => SagReport::error(model, m.clone()),
                Ok(v) => {
                    let params = match &src {
                        Source::PerRow(c) => c.params(v[4]),
                        Source::Fixed(p) => Ok(*p),
                    };
                    match params {
                        Ok(p) => solve(model, p, v[0], v[1], v[column], given),
                        Err(msg) => SagReport::error(model, msg),
                    }
                }
            };
            match format {
                Format::Jsonl => {
                    report.write_json(buf);
                    buf.push(b'\n');
                }
                Format::Json => {
                    buf.extend_from_slice(if index == 0 { b"[\n" } else { b",\n" });
                    report.write_json(buf);
                }
                Format::Csv => report.write_csv(index, buf),
                _ => buf.extend_from_slice(render(format, false, &report, index)?.as_bytes()),
            }
            Ok(())
        },
        |text, count| out.emit_block(text, count),
    )?;
    out.finish()
}
