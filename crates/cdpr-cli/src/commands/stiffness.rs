//! `cdpr stiffness ROBOT --pose …|--poses FILE [--tension …] [--cable …] [--coupling …]
//! [--wrench …]`: tangent stiffness, natural frequencies and compliance (SPEC §7.5).

use clap::Args;

use cdpr::request::StiffnessOptions;
use cdpr::stiffness::{StiffnessReport, StiffnessSettings, StiffnessSolver};

use super::{pose_rows, row_pose, POSE_COLUMNS};
use crate::args::{PoseArgs, TensionFlags};
use crate::error::CliError;
use crate::output::{num, pose_text, render, Emitter, Report};

/// Arguments of `cdpr stiffness`.
///
/// The unstrained lengths held fixed are those `cdpr ik` computes at the pose with the same
/// --tension, --cable, --coupling and --payload-kg. `--wrench` is the small extra wrench whose
/// displacement `compliance_displacement = K⁻¹ δw` is reported, with the winches locked: it
/// is not part of the load the lengths are computed for.
#[derive(Debug, Args)]
pub struct StiffnessArgs {
    /// A built-in robot name or a path to a robot .toml file.
    pub robot: String,
    #[command(flatten)]
    pub poses: PoseArgs,
    #[command(flatten)]
    pub tension: TensionFlags,
    /// Cable model: elastic | catenary | elastic-catenary (straight cables are rigid: no
    /// finite stiffness).
    #[arg(long, default_value = "elastic-catenary")]
    pub cable: String,
    /// Sag IK that gives the lengths: coupled (default: the platform is in equilibrium at the
    /// pose) | decoupled (the thesis; leaves an equilibrium residual, reported).
    #[arg(long, default_value = "coupled")]
    pub coupling: String,
}

impl StiffnessArgs {
    fn settings(&self, robot: &cdpr::Robot) -> Result<StiffnessSettings, CliError> {
        let options = StiffnessOptions {
            ik: self.tension.options(&self.cable, &self.coupling),
        };
        Ok(options.settings(robot)?)
    }
}

/// Runs the stiffness analysis on every pose, streaming.
pub fn run(a: &StiffnessArgs) -> Result<(), CliError> {
    let robot = cdpr::model::load_robot(&a.robot)?;
    let settings = a.settings(&robot)?;
    let rows = pose_rows(a.poses.pose.as_deref(), a.poses.poses.as_deref())?;
    let (format, single) = (a.poses.format(), a.poses.poses.is_none());
    let mut out = Emitter::new(format, single);
    crate::batch::run(
        rows,
        || StiffnessSolver::new(&robot, settings.clone()),
        |s, row, index| {
            let r = match &row.values {
                Ok(v) => s.solve(&robot, v),
                Err(msg) => StiffnessReport::error(row_pose(row), &settings, msg.clone()),
            };
            render(format, single, &Table(&r, robot.motion()), index)
        },
        |text| out.emit_rendered(&text?),
    )?;
    out.finish()
}

/// A report with the names of its pattern's components (for the table and CSV).
struct Table<'a>(&'a StiffnessReport, cdpr::Motion);

impl serde::Serialize for Table<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(s)
    }
}

impl Table<'_> {
    fn names(&self) -> Vec<&'static str> {
        self.1.rows().iter().map(|&k| POSE_COLUMNS[k]).collect()
    }
}

impl Report for Table<'_> {
    fn csv_header(&self) -> Vec<String> {
        let names = self.names();
        let mut h: Vec<String> = ["row"]
            .into_iter()
            .chain(POSE_COLUMNS)
            .chain(["status", "equilibrium_residual"])
            .map(String::from)
            .collect();
        for a in &names {
            for b in &names {
                h.push(format!("k_{a}_{b}"));
            }
        }
        h.extend((0..names.len()).map(|i| format!("frequency_{i}_hz")));
        h.push("min_translational_stiffness_n_per_m".into());
        h.push("asymmetry".into());
        h.extend(names.iter().map(|a| format!("compliance_{a}")));
        h.push("message".into());
        h
    }

    fn csv_rows(&self, row: usize) -> Vec<Vec<String>> {
        let r = self.0;
        let n = self.1.dof();
        let mut v = vec![row.to_string()];
        v.extend(r.pose.iter().map(|x| num(*x)));
        v.push(r.status.name().to_string());
        v.push(num(r.equilibrium_residual));
        for i in 0..n {
            for j in 0..n {
                v.push(num(r
                    .stiffness_matrix
                    .get(i)
                    .and_then(|k| k.get(j))
                    .copied()
                    .unwrap_or(f64::NAN)));
            }
        }
        for i in 0..n {
            v.push(num(r
                .natural_frequencies_hz
                .get(i)
                .copied()
                .unwrap_or(f64::NAN)));
        }
        v.push(num(r.min_translational_stiffness_n_per_m));
        v.push(num(r.asymmetry));
        for i in 0..n {
            v.push(num(r
                .compliance_displacement
                .as_ref()
                .and_then(|c| c.get(i))
                .copied()
                .unwrap_or(f64::NAN)));
        }
        v.push(r.message.as_deref().unwrap_or("").replace(',', ";"));
        vec![v]
    }

    fn table(&self) -> String {
        let r = self.0;
        let names = self.names();
        let mut s = format!(
            "pose ({})  status {}  tension {}  cable {} ({})  equilibrium residual {:.3e} N\n",
            pose_text(&r.pose),
            r.status.name(),
            r.tension_method,
            r.cable_model,
            r.coupling,
            r.equilibrium_residual
        );
        if let Some(m) = &r.message {
            s.push_str(&format!("  {m}\n"));
        }
        if !r.length_m.is_empty() {
            let l: Vec<String> = r.length_m.iter().map(|l| format!("{l:.6}")).collect();
            s.push_str(&format!("lengths held fixed (m): {}\n", l.join(" ")));
        }
        if r.stiffness_matrix.is_empty() {
            return s;
        }
        s.push_str("stiffness K (N/m, N/rad; N, N·m/rad):\n      ");
        for b in &names {
            s.push_str(&format!(" {b:>12}"));
        }
        s.push('\n');
        for (a, row) in names.iter().zip(&r.stiffness_matrix) {
            s.push_str(&format!("{a:>6}"));
            for k in row {
                s.push_str(&format!(" {k:>12.5e}"));
            }
            s.push('\n');
        }
        let f: Vec<String> = r
            .natural_frequencies_hz
            .iter()
            .map(|f| format!("{f:.4}"))
            .collect();
        s.push_str(&format!("natural frequencies (Hz): {}\n", f.join(" ")));
        s.push_str(&format!(
            "smallest translational stiffness {:.6e} N/m  asymmetry {:.2e}\n",
            r.min_translational_stiffness_n_per_m, r.asymmetry
        ));
        if let Some(c) = &r.compliance_displacement {
            let d: Vec<String> = names
                .iter()
                .zip(c)
                .map(|(a, v)| {
                    if a.starts_with('r') {
                        format!("{a} {:.6e} rad", v)
                    } else {
                        format!("{a} {:.6e} m", v)
                    }
                })
                .collect();
            s.push_str(&format!("compliance displacement: {}\n", d.join("  ")));
        }
        s
    }
}
