//! `cdpr fk ROBOT --lengths L0,…,Lm-1 [--guess POSE] [--spread-starts N]`.

use clap::Args;
use serde::Serialize;

use cdpr::request::{self, opt, Arg, RequestError};
use cdpr::sag::{sagging_fk, SagFkSettings};

use super::POSE_COLUMNS;
use crate::args::Format;
use crate::error::CliError;
use crate::output::{num, pose_text, Emitter, Report};

/// Arguments of `cdpr fk`.
#[derive(Debug, Args)]
pub struct FkArgs {
    /// A built-in robot name or a path to a robot .toml file.
    pub robot: String,
    /// Cable lengths, one per cable, m.
    #[arg(long, allow_hyphen_values = true, value_name = "L0,L1,…")]
    pub lengths: String,
    /// Initial pose x,y,z,rx,ry,rz (default: a search that does not depend on the anchors'
    /// layout — both roots of a closed-form estimate from the lengths, restarts, and for
    /// elastic and sagging cables descents to where the platform comes to rest and
    /// mirror-tilt starts; two or more distinct poses that fit are `status ambiguous`, the
    /// others printed as `alternative_poses`, the first also as `alternative_pose`; SPEC §7.2).
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,z,rx,ry,rz")]
    pub guess: Option<String>,
    /// Cable model: straight (geometric) | elastic | catenary | elastic-catenary (the platform
    /// settles in static equilibrium under the cables' end forces and the load).
    #[arg(long, default_value = "straight")]
    pub cable: String,
    /// A point mass at the platform origin, kg (sagging models).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub payload_kg: f64,
    /// Extra wrench at the platform origin: fx,fy,fz,mx,my,mz (sagging models).
    #[arg(long, allow_hyphen_values = true, value_name = "fx,fy,fz,mx,my,mz")]
    pub wrench: Option<String>,
    /// Without --guess, this many more starts spread over the anchors' box and tilts up to
    /// ±0.6 rad (deterministic), for rest poses the default search does not look for (a
    /// flipped platform, a second rest pose far from every estimate): one more makes the status
    /// `ambiguous`. Elastic and sagging cables; each start costs about one solve from a
    /// guess (at most 10,000).
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub spread_starts: usize,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// The forward-kinematics result.
#[derive(Debug, Serialize)]
pub struct FkReport {
    pose: [f64; 6],
    status: &'static str,
    residual: f64,
    iterations: usize,
    cable_model: String,
    /// Status `ambiguous`: the other pose that fits the lengths (the first of
    /// `alternative_poses`).
    #[serde(skip_serializing_if = "Option::is_none")]
    alternative_pose: Option<[f64; 6]>,
    /// Status `ambiguous`: every other pose found that fits the lengths (heavily sagging
    /// cables can have three or more rest poses).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    alternative_poses: Vec<[f64; 6]>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    cables: Vec<FkCable>,
}

/// A cable at the forward-kinematics pose.
#[derive(Debug, Serialize)]
struct FkCable {
    index: usize,
    #[serde(rename = "H_n")]
    h_n: f64,
    #[serde(rename = "V_n")]
    v_n: f64,
    tension_n: f64,
    chord_m: f64,
    sag_correction_m: f64,
}

/// Solves forward kinematics for one set of lengths.
pub fn run(a: &FkArgs) -> Result<(), CliError> {
    let robot = cdpr::model::load_robot(&a.robot)?;
    let model = request::cable_model(&a.cable)?;
    let load = crate::args::load_from(a.payload_kg, a.wrench.as_deref())?;
    let lengths = request::lengths(Arg::Text(&a.lengths), &robot)?;
    let guess = request::guess(a.guess.as_deref().map(Arg::Text), &robot)?;
    let settings = SagFkSettings {
        spread_starts: request::spread_starts(a.spread_starts)?,
        ..SagFkSettings::default()
    };
    let sol = sagging_fk(&robot, model, &lengths, &load, guess.as_ref(), &settings)
        .map_err(|e| RequestError::new(opt::LENGTHS, e.to_string()))?;
    let report = FkReport {
        pose: sol.pose.to_array(),
        status: sol.status.name(),
        residual: sol.residual,
        iterations: sol.iterations,
        cable_model: a.cable.clone(),
        alternative_pose: sol.alternative().map(|p| p.to_array()),
        alternative_poses: sol.alternatives.iter().map(|p| p.to_array()).collect(),
        cables: sol
            .cables
            .iter()
            .enumerate()
            .map(|(index, c)| FkCable {
                index,
                h_n: c.h_n,
                v_n: c.v_n,
                tension_n: c.tension_n,
                chord_m: c.chord_m,
                sag_correction_m: c.sag_correction_m,
            })
            .collect(),
    };
    let mut out = Emitter::new(a.format, true);
    out.emit(&report)?;
    out.finish()
}

impl Report for FkReport {
    fn csv_header(&self) -> Vec<String> {
        POSE_COLUMNS
            .into_iter()
            .chain(["status", "residual", "iterations"])
            .map(String::from)
            .collect()
    }

    fn csv_rows(&self, _row: usize) -> Vec<Vec<String>> {
        let mut v: Vec<String> = self.pose.iter().map(|x| num(*x)).collect();
        v.extend([
            self.status.to_string(),
            num(self.residual),
            self.iterations.to_string(),
        ]);
        vec![v]
    }

    fn table(&self) -> String {
        let mut t = format!(
            "pose ({})\nstatus {}  residual {:.3e}  iterations {}  cable {}\n",
            pose_text(&self.pose),
            self.status,
            self.residual,
            self.iterations,
            self.cable_model
        );
        for other in &self.alternative_poses {
            t.push_str(&format!("also fits: pose ({})\n", pose_text(other)));
        }
        t
    }
}
