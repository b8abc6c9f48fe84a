//! `cdpr sag`: one cable (from flags) or a CSV of cables, solved by the chosen cable model.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use cdpr::cable::{CableModel, CableParams, CableSolution, CableSolver};
use cdpr::pipeline::CableReport;
use cdpr::Material;

use crate::args::Format;
use crate::error::{usage, CliError};
use crate::input::{CsvRows, Row};
use crate::output::{num, render, Emitter, Report};

/// Arguments of `cdpr sag`.
#[derive(Debug, Args)]
pub struct SagArgs {
    /// Horizontal distance anchor → platform end, m (≥ 0).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "input")]
    pub horizontal_m: Option<f64>,
    /// Height of the platform end above the anchor, m (negative: below).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "input")]
    pub vertical_m: Option<f64>,
    /// Tension at the platform end, N.
    #[arg(long, allow_hyphen_values = true, required_unless_present = "input")]
    pub tension_n: Option<f64>,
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
    /// A CSV with header `horizontal_m,vertical_m,tension_n`[,`diameter_m`]; one output row per row.
    #[arg(long, value_name = "FILE.csv")]
    pub input: Option<PathBuf>,
    /// Output format (default: table for one cable, jsonl for a file).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Gravity, m/s² (magnitude) for --diameter-m / --linear-density-kg-per-m.
    #[arg(long, default_value_t = 9.81)]
    pub gravity_m_s2: f64,
}

/// One cable's result: inputs, status, `H_n`, `V_n` and the SPEC §1 keys.
#[derive(Debug, Serialize)]
pub struct SagReport {
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    message: Option<String>,
    model: &'static str,
    horizontal_m: f64,
    vertical_m: f64,
    #[serde(rename = "H_n")]
    h_n: f64,
    #[serde(rename = "V_n")]
    v_n: f64,
    chord_m: f64,
    length_m: f64,
    arc_length_m: f64,
    sag_correction_m: f64,
    elongation_m: f64,
    max_deflection_m: f64,
    tension_n: f64,
    tension_anchor_n: f64,
    iterations: usize,
}

impl SagReport {
    fn from_solution(model: CableModel, x: f64, z: f64, s: &CableSolution) -> SagReport {
        let ok = s.status.is_converged();
        SagReport {
            status: if ok { "ok" } else { s.status.name() },
            message: (!ok).then(|| format!("{} model: {}", model.name(), s.status.name())),
            model: model.name(),
            horizontal_m: x,
            vertical_m: z,
            h_n: s.h_n,
            v_n: s.v_n,
            chord_m: s.chord_m,
            length_m: s.length_m,
            arc_length_m: s.arc_length_m,
            sag_correction_m: s.sag_correction_m,
            elongation_m: s.elongation_m,
            max_deflection_m: s.max_deflection_m,
            tension_n: s.tension_n,
            tension_anchor_n: s.tension_anchor_n,
            iterations: s.iterations,
        }
    }

    fn error(model: CableModel, message: String) -> SagReport {
        let nan = f64::NAN;
        SagReport {
            status: "error",
            message: Some(message),
            model: model.name(),
            horizontal_m: nan,
            vertical_m: nan,
            h_n: nan,
            v_n: nan,
            chord_m: nan,
            length_m: nan,
            arc_length_m: nan,
            sag_correction_m: nan,
            elongation_m: nan,
            max_deflection_m: nan,
            tension_n: nan,
            tension_anchor_n: nan,
            iterations: 0,
        }
    }
}

/// How the cable parameters are found.
enum Source {
    Fixed(CableParams),
    ByDiameter(Material, f64),
}

fn positive(flag: &str, v: f64) -> Result<f64, CliError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(usage(format!(
            "{flag}: must be a finite positive number, got {v}"
        )))
    }
}

fn material(a: &SagArgs) -> Result<Material, CliError> {
    a.material.parse::<Material>().ok().ok_or_else(|| {
        usage(format!(
            "--material: unknown material `{}` (expected steel or dyneema)",
            a.material
        ))
    })
}

fn source(a: &SagArgs, has_diameter_column: bool) -> Result<Source, CliError> {
    let g = positive("--gravity-m-s2", a.gravity_m_s2)?;
    if let Some(r) = &a.robot {
        let robot = cdpr::model::load_robot(r)?;
        let c = robot.cables().get(a.cable_index).ok_or_else(|| {
            usage(format!(
                "--cable-index: robot {} has {} cables, got index {}",
                robot.name(),
                robot.cable_count(),
                a.cable_index
            ))
        })?;
        return Ok(Source::Fixed(CableParams::from_properties(
            &c.props,
            robot.gravity_m_s2(),
        )));
    }
    if a.diameter_m.is_some() || a.linear_density_kg_per_m.is_some() {
        let d = a
            .diameter_m
            .map(|d| positive("--diameter-m", d))
            .transpose()?;
        let mat = material(a)?;
        let rho = match (a.linear_density_kg_per_m, d) {
            (Some(rho), _) => positive("--linear-density-kg-per-m", rho)?,
            (None, Some(d)) => mat.linear_density_kg_per_m(d),
            (None, None) => return Err(usage("give --diameter-m or --linear-density-kg-per-m")),
        };
        let area = d.map(|d| std::f64::consts::PI * d * d / 4.0);
        let ea = match (a.axial_stiffness_n, a.youngs_modulus_pa, area) {
            (Some(ea), _, _) => Some(positive("--axial-stiffness-n", ea)?),
            (None, Some(e), Some(area)) => Some(positive("--youngs-modulus-pa", e)? * area),
            // A diameter with a material: the material's modulus.
            (None, None, Some(area)) if a.linear_density_kg_per_m.is_none() => {
                Some(mat.youngs_modulus_pa() * area)
            }
            _ => None,
        };
        return Ok(Source::Fixed(CableParams::new(rho * g, ea)));
    }
    if has_diameter_column {
        return Ok(Source::ByDiameter(material(a)?, g));
    }
    Err(usage(
        "give the cable: --robot R [--cable-index i], --diameter-m D [--material M], \
         --linear-density-kg-per-m P, or a diameter_m column in --input",
    ))
}

fn solve(model: CableModel, params: CableParams, x: f64, z: f64, t: f64) -> SagReport {
    let s = CableSolver::new(model, params).solve_tension(x, z, t);
    SagReport::from_solution(model, x, z, &s)
}

/// Runs `cdpr sag`.
pub fn run(a: &SagArgs) -> Result<(), CliError> {
    let model = a.model.parse::<CableModel>().ok().ok_or_else(|| {
        usage(format!(
            "--model: unknown cable model `{}` (expected straight, elastic, catenary or elastic-catenary)",
            a.model
        ))
    })?;
    let Some(path) = &a.input else {
        let x = a.horizontal_m.unwrap_or(f64::NAN);
        let z = a.vertical_m.unwrap_or(f64::NAN);
        let t = a.tension_n.unwrap_or(f64::NAN);
        let Source::Fixed(p) = source(a, false)? else {
            return Err(CliError::Internal("diameter source without a file".into()));
        };
        let mut out = Emitter::new(a.format.unwrap_or(Format::Table), true);
        out.emit(&solve(model, p, x, z, t))?;
        return out.finish();
    };
    let rows = CsvRows::open(
        path,
        &["horizontal_m", "vertical_m", "tension_n"],
        &["diameter_m"],
    )?;
    let src = source(a, rows.has_optional(0))?;
    let format = a.format.unwrap_or(Format::Jsonl);
    let mut out = Emitter::new(format, false);
    crate::batch::run(
        rows,
        || (),
        |_, row: &Row, index| {
            let report = match &row.values {
                Err(m) => SagReport::error(model, m.clone()),
                Ok(v) => {
                    let params = match (&src, v[3]) {
                        (Source::ByDiameter(mat, g), d) if d.is_finite() && d > 0.0 => {
                            CableParams::of_material(*mat, d, *g)
                        }
                        (Source::ByDiameter(..), d) => {
                            let msg = format!("column `diameter_m`: must be positive, got {d}");
                            return render(format, false, &SagReport::error(model, msg), index);
                        }
                        (Source::Fixed(p), _) => *p,
                    };
                    solve(model, params, v[0], v[1], v[2])
                }
            };
            render(format, false, &report, index)
        },
        |text| out.emit_rendered(&text?),
    )?;
    out.finish()
}

impl Report for SagReport {
    fn csv_header(&self) -> Vec<String> {
        let head = [
            "row",
            "status",
            "model",
            "horizontal_m",
            "vertical_m",
            "H_n",
            "V_n",
        ];
        head.into_iter()
            .chain(CableReport::FIELDS)
            .chain(["iterations", "message"])
            .map(String::from)
            .collect()
    }

    fn csv_rows(&self, row: usize) -> Vec<Vec<String>> {
        let mut v = vec![
            row.to_string(),
            self.status.to_string(),
            self.model.to_string(),
        ];
        v.extend(
            [
                self.horizontal_m,
                self.vertical_m,
                self.h_n,
                self.v_n,
                self.chord_m,
                self.length_m,
                self.arc_length_m,
                self.sag_correction_m,
                self.elongation_m,
                self.max_deflection_m,
                self.tension_n,
                self.tension_anchor_n,
            ]
            .map(num),
        );
        v.push(self.iterations.to_string());
        v.push(self.message.as_deref().unwrap_or("").replace(',', ";"));
        vec![v]
    }

    fn table(&self) -> String {
        let mut s = format!(
            "status {}  model {}  iterations {}\n",
            self.status, self.model, self.iterations
        );
        if let Some(m) = &self.message {
            s.push_str(&format!("  {m}\n"));
        }
        let rows = [
            ("H_n", self.h_n),
            ("V_n", self.v_n),
            ("chord_m", self.chord_m),
            ("length_m", self.length_m),
            ("arc_length_m", self.arc_length_m),
            ("sag_correction_m", self.sag_correction_m),
            ("elongation_m", self.elongation_m),
            ("max_deflection_m", self.max_deflection_m),
            ("tension_n", self.tension_n),
            ("tension_anchor_n", self.tension_anchor_n),
        ];
        for (k, v) in rows {
            s.push_str(&format!("  {k:<18} {v:.12}\n"));
        }
        s
    }
}
