//! Requests from the front ends: the options a user gives the `cdpr` command line or the
//! Python bindings (tension method and reference, cable model or surrogate file, coupling,
//! load, lengths, one-cable properties, workspace choices, shards), checked and turned into
//! the library's typed settings.
//!
//! Both front ends call these functions, so a mistake gets the same reason everywhere. The
//! reason is a [`RequestError`] that knows which option it is about and renders the option's
//! name the way the user spelled it: `--tension-ref` on the command line, `tension_ref=` in
//! Python ([`Frontend`]). The library never prints; the front ends do.
//!
//! ```
//! use cdpr::request::{self, Arg, Frontend};
//! let e = request::tension_reference(Arg::Text("1,2"), 8).unwrap_err();
//! assert_eq!(
//!     e.message(Frontend::Cli),
//!     "--tension-ref: expected min, mid or 8 comma-separated tensions, got 2 values"
//! );
//! assert_eq!(
//!     e.message(Frontend::Python),
//!     "tension_ref=: expected min, mid or 8 comma-separated tensions, got 2 values"
//! );
//! ```

mod dataset;
mod ik;
mod numbers;
mod sag;
mod shard;
mod stiffness;
mod workspace;

pub use dataset::{pose_box, pose_range, samples};
pub use ik::{
    cable_model, coupling, guess, lengths, load, spread_starts, surrogate, tension_method,
    tension_reference, IkOptions, MAX_SPREAD_STARTS,
};
pub use numbers::{array, check_finite, parse_array, parse_list, positive};
pub use sag::{material, robot_cable, sag_model, stiffness_for, SagCable, SagCableOptions};
pub use shard::shard;
pub use stiffness::StiffnessOptions;
pub use workspace::{
    criterion_name, margin_name, method_name, workspace_cable_name, workspace_tension_name,
    CriterionKind, WorkspaceOptions,
};

use std::fmt;

/// Which front end a message is for: how an option is named in it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frontend {
    /// The `cdpr` command line: `--tension-ref`, `--cable cspa:FILE`.
    Cli,
    /// The Python bindings: the keyword arguments `tension_ref=`, `cable='cspa:FILE'`.
    Python,
}

/// An option of a request, by its Python keyword (`tension_ref`); the command-line flag is the
/// same name with dashes (`--tension-ref`). A *label* is a name that is not an option (e.g.
/// `tension_ref metadata` of a data file) and reads the same in every front end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Opt {
    name: &'static str,
    label: bool,
}

impl Opt {
    /// The option whose Python keyword is `keyword` (`snake_case`).
    pub const fn new(keyword: &'static str) -> Opt {
        Opt {
            name: keyword,
            label: false,
        }
    }

    /// A name printed as is by every front end (a command-line flag only the CLI has, a
    /// metadata key …).
    pub const fn label(text: &'static str) -> Opt {
        Opt {
            name: text,
            label: true,
        }
    }

    /// The Python keyword (or the label).
    pub fn keyword(self) -> &'static str {
        self.name
    }

    /// The option as `frontend` names it: `--tension-ref` or `tension_ref=`.
    pub fn render(self, frontend: Frontend) -> String {
        match (self.label, frontend) {
            (true, _) => self.name.to_string(),
            (false, Frontend::Cli) => format!("--{}", self.name.replace('_', "-")),
            (false, Frontend::Python) => format!("{}=", self.name),
        }
    }

    /// The option with a value as a user would write it: `--cable cspa:FILE` or
    /// `cable='cspa:FILE'`.
    pub fn render_value(self, value: &str, frontend: Frontend) -> String {
        match (self.label, frontend) {
            (true, _) | (false, Frontend::Cli) => format!("{} {value}", self.render(frontend)),
            (false, Frontend::Python) => format!("{}='{value}'", self.name),
        }
    }
}

/// The options of the requests, by name.
pub mod opt {
    use super::Opt;

    /// `--tension` / `tension=`: the tension distribution method.
    pub const TENSION: Opt = Opt::new("tension");
    /// `--tension-ref` / `tension_ref=`: the QP reference.
    pub const TENSION_REF: Opt = Opt::new("tension_ref");
    /// `--cable` / `cable=`: the cable model (or surrogate file).
    pub const CABLE: Opt = Opt::new("cable");
    /// `--coupling` / `coupling=`.
    pub const COUPLING: Opt = Opt::new("coupling");
    /// `--payload-kg` / `payload_kg=`.
    pub const PAYLOAD_KG: Opt = Opt::new("payload_kg");
    /// `--wrench` / `wrench=`.
    pub const WRENCH: Opt = Opt::new("wrench");
    /// `--lengths` / `lengths=` (forward kinematics).
    pub const LENGTHS: Opt = Opt::new("lengths");
    /// `--guess` / `guess=` (forward kinematics).
    pub const GUESS: Opt = Opt::new("guess");
    /// `--spread-starts` / `spread_starts=` (forward kinematics).
    pub const SPREAD_STARTS: Opt = Opt::new("spread_starts");
    /// `--model` / `model=` (one cable).
    pub const MODEL: Opt = Opt::new("model");
    /// `--material` / `material=`.
    pub const MATERIAL: Opt = Opt::new("material");
    /// `--gravity-m-s2` / `gravity_m_s2=`.
    pub const GRAVITY_M_S2: Opt = Opt::new("gravity_m_s2");
    /// `--diameter-m` / `diameter_m=`.
    pub const DIAMETER_M: Opt = Opt::new("diameter_m");
    /// `--linear-density-kg-per-m` / `linear_density_kg_per_m=`.
    pub const LINEAR_DENSITY_KG_PER_M: Opt = Opt::new("linear_density_kg_per_m");
    /// `--youngs-modulus-pa` / `youngs_modulus_pa=`.
    pub const YOUNGS_MODULUS_PA: Opt = Opt::new("youngs_modulus_pa");
    /// `--axial-stiffness-n` / `axial_stiffness_n=`.
    pub const AXIAL_STIFFNESS_N: Opt = Opt::new("axial_stiffness_n");
    /// `--cable-index` / `cable_index=`.
    pub const CABLE_INDEX: Opt = Opt::new("cable_index");
    /// `--criterion` / `criterion=` (workspace).
    pub const CRITERION: Opt = Opt::new("criterion");
    /// `--method` / `method=` (workspace).
    pub const METHOD: Opt = Opt::new("method");
    /// `--margin` / `margin=` (workspace).
    pub const MARGIN: Opt = Opt::new("margin");
    /// `--wrench-box` / `wrench_box=` (workspace).
    pub const WRENCH_BOX: Opt = Opt::new("wrench_box");
    /// `--min-stiffness-n-per-m` / `min_stiffness_n_per_m=` (workspace, stiffness criterion).
    pub const MIN_STIFFNESS_N_PER_M: Opt = Opt::new("min_stiffness_n_per_m");
    /// `--grid` / `grid=` (workspace).
    pub const GRID: Opt = Opt::new("grid");
    /// `--orientation` / `orientation=` (workspace).
    pub const ORIENTATION: Opt = Opt::new("orientation");
    /// `--position` / `position=` (workspace).
    pub const POSITION: Opt = Opt::new("position");
    /// `--orientation-grid` / `orientation_grid=` (workspace).
    pub const ORIENTATION_GRID: Opt = Opt::new("orientation_grid");
    /// `--shard` / `shard=`.
    pub const SHARD: Opt = Opt::new("shard");
}

/// A piece of a message.
#[derive(Debug, Clone, PartialEq)]
enum Part {
    Text(String),
    Opt(Opt),
    OptValue(Opt, String),
}

/// A bad option: which option, and why, in words that name options the way each front end
/// spells them ([`RequestError::message`]). `Display` gives the command-line text.
#[derive(Debug, Clone, PartialEq)]
pub struct RequestError {
    option: Opt,
    parts: Vec<Part>,
}

impl RequestError {
    /// `"{option}: {reason}"`, the usual shape.
    pub fn new(option: Opt, reason: impl Into<String>) -> RequestError {
        RequestError {
            option,
            parts: vec![
                Part::Opt(option),
                Part::Text(format!(": {}", reason.into())),
            ],
        }
    }

    /// A message that starts with free text (or is only text): build it with
    /// [`RequestError::text`], [`RequestError::opt`] and [`RequestError::opt_value`].
    pub fn about(option: Opt) -> RequestError {
        RequestError {
            option,
            parts: Vec::new(),
        }
    }

    /// Appends text.
    pub fn text(mut self, s: impl Into<String>) -> RequestError {
        self.parts.push(Part::Text(s.into()));
        self
    }

    /// Appends an option's name.
    pub fn opt(mut self, o: Opt) -> RequestError {
        self.parts.push(Part::Opt(o));
        self
    }

    /// Appends an option with its value (`--coupling coupled` / `coupling='coupled'`).
    pub fn opt_value(mut self, o: Opt, value: impl Into<String>) -> RequestError {
        self.parts.push(Part::OptValue(o, value.into()));
        self
    }

    /// The option the error is about.
    pub fn option(&self) -> Opt {
        self.option
    }

    /// The whole message for `frontend`.
    pub fn message(&self, frontend: Frontend) -> String {
        self.render(&self.parts, frontend)
    }

    /// The message without its leading `"{option}: "` (for a front end that names the option
    /// itself, like a command-line parser's "invalid value for '--tension'").
    pub fn reason(&self, frontend: Frontend) -> String {
        match self.parts.as_slice() {
            [Part::Opt(o), Part::Text(t), rest @ ..] if *o == self.option => {
                let mut s = t.strip_prefix(": ").unwrap_or(t).to_string();
                s.push_str(&self.render(rest, frontend));
                s
            }
            _ => self.message(frontend),
        }
    }

    fn render(&self, parts: &[Part], frontend: Frontend) -> String {
        let mut s = String::new();
        for p in parts {
            match p {
                Part::Text(t) => s.push_str(t),
                Part::Opt(o) => s.push_str(&o.render(frontend)),
                Part::OptValue(o, v) => s.push_str(&o.render_value(v, frontend)),
            }
        }
        s
    }
}

impl fmt::Display for RequestError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message(Frontend::Cli))
    }
}

impl std::error::Error for RequestError {}

/// An option's value as the front end received it: the text of a command-line flag
/// (`"1,2,3"`, `"min"`) or numbers (a Python sequence or array).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Arg<'a> {
    /// Text, numbers separated by commas (or a keyword like `min`).
    Text(&'a str),
    /// Numbers given directly.
    Numbers(&'a [f64]),
}

impl Arg<'_> {
    /// The finite numbers of the value; the error names `option` and the 1-based position.
    pub fn numbers(self, option: Opt) -> Result<Vec<f64>, RequestError> {
        match self {
            Arg::Text(s) => parse_list(s, option),
            Arg::Numbers(v) => {
                check_finite(v, option)?;
                Ok(v.to_vec())
            }
        }
    }

    /// Exactly `N` finite numbers.
    pub fn array<const N: usize>(self, option: Opt) -> Result<[f64; N], RequestError> {
        array::<N>(&self.numbers(option)?, option)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn option_names_per_frontend() {
        assert_eq!(opt::TENSION_REF.render(Frontend::Cli), "--tension-ref");
        assert_eq!(opt::TENSION_REF.render(Frontend::Python), "tension_ref=");
        assert_eq!(
            opt::CABLE.render_value("cspa:m.json", Frontend::Cli),
            "--cable cspa:m.json"
        );
        assert_eq!(
            opt::CABLE.render_value("cspa:m.json", Frontend::Python),
            "cable='cspa:m.json'"
        );
        let l = Opt::label("tension_ref metadata");
        assert_eq!(l.render(Frontend::Python), "tension_ref metadata");
        assert_eq!(l.render(Frontend::Cli), "tension_ref metadata");
    }

    #[test]
    fn reason_drops_the_leading_option_only() {
        let e = RequestError::new(opt::TENSION, "unknown tension method `x`");
        assert_eq!(e.reason(Frontend::Cli), "unknown tension method `x`");
        assert_eq!(
            e.message(Frontend::Python),
            "tension=: unknown tension method `x`"
        );
        let e = RequestError::about(opt::COUPLING)
            .opt_value(opt::COUPLING, "coupled")
            .text(" needs a physical cable model");
        assert_eq!(
            e.reason(Frontend::Python),
            "coupling='coupled' needs a physical cable model"
        );
        assert_eq!(
            e.to_string(),
            "--coupling coupled needs a physical cable model"
        );
        assert_eq!(e.option(), opt::COUPLING);
    }
}
