//! `cdpr`: cable-driven parallel robots with sagging cables, from the command line.
//!
//! Exit codes: 0 success (per-row statuses inside the output), 2 bad usage or bad input
//! (message on stderr), 1 internal failure.

mod args;
mod batch;
mod chart;
mod commands;
mod error;
mod input;
mod json;
mod output;
mod plot;
mod progress;

use clap::{Parser, Subcommand};

use error::CliError;

/// Cable-driven parallel robots whose cables sag: kinematics, tensions, catenaries.
#[derive(Parser)]
#[command(name = "cdpr", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in robots.
    Robots,
    /// Print a robot model as TOML (loads back to the same robot).
    Show(commands::show::ShowArgs),
    /// Convert a model from another tool (CASPR) to a robot TOML.
    Import(commands::import::ImportArgs),
    /// Inverse kinematics: cable lengths, tensions and sag for poses.
    Ik(commands::ik::IkArgs),
    /// Forward kinematics: the pose for given cable lengths.
    Fk(commands::fk::FkArgs),
    /// Tension distribution only.
    Tension(commands::tension::TensionArgs),
    /// One sagging cable (or a CSV of them): H, V, unstrained length, sag.
    Sag(commands::sag::SagArgs),
    /// Reproduce the thesis scenarios: CSV, pictures and a report.
    Experiment(commands::experiment::ExperimentArgs),
    /// Workspace grid: wrench-closure or wrench-feasible poses, CSV and slice pictures.
    Workspace(commands::workspace::WorkspaceArgs),
    /// Real-time streaming: poses in (stdin lines or UDP datagrams), safe joint commands out.
    Stream(commands::stream::StreamArgs),
    /// Trajectory with inverse dynamics: tensions, cable lengths, cable speeds, winch angles.
    Trajectory(commands::trajectory::TrajectoryArgs),
    /// Accuracy simulation: platform error with and without sag compensation.
    Simulate(commands::simulate::SimulateArgs),
    /// Stiffness, natural frequencies and compliance of the platform at poses.
    Stiffness(commands::stiffness::StiffnessArgs),
    /// A 3D view in the browser (one offline HTML file): frame, platform, cables as their
    /// computed curves coloured by tension, for a pose, a trajectory file or a path.
    #[command(
        override_usage = "cdpr view ROBOT (--pose x,y,z,rx,ry,rz | --trajectory FILE.jsonl | --path line|circle|polyline …) --out FILE.html [OPTIONS]",
        mut_arg("path", |a| a.required(false))
    )]
    View(commands::view::ViewArgs),
    /// TRDA ground-truth data sets for the sag surrogates (ICSPA, CSPA).
    Dataset(commands::dataset::DatasetArgs),
    /// Train an ANFIS sag surrogate (icspa, icspa-scaled, cspa) from a data set.
    Train(commands::train::TrainArgs),
    /// Surrogate predictions for every row of a CSV file.
    Predict(commands::predict::PredictArgs),
    /// Accuracy and speed of a surrogate against TRDA on a (held-out) data set.
    Eval(commands::eval::EvalArgs),
    /// Join the outputs of `--shard 1/n … n/n` into the whole run's output.
    Merge(commands::merge::MergeArgs),
    /// Identify anchors, attachments, winch offsets and cable stiffness from measured poses.
    Calibrate(commands::calibrate::CalibrateArgs),
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Robots => commands::robots::run(),
        Command::Show(a) => commands::show::run(&a),
        Command::Import(a) => commands::import::run(&a),
        Command::Ik(a) => commands::ik::run(&a),
        Command::Fk(a) => commands::fk::run(&a),
        Command::Tension(a) => commands::tension::run(&a),
        Command::Sag(a) => commands::sag::run(&a),
        Command::Experiment(a) => commands::experiment::run_cmd(&a),
        Command::Workspace(a) => commands::workspace::run(&a),
        Command::Stream(a) => commands::stream::run(&a),
        Command::Trajectory(a) => commands::trajectory::run(&a),
        Command::Simulate(a) => commands::simulate::run(&a),
        Command::Stiffness(a) => commands::stiffness::run(&a),
        Command::View(a) => commands::view::run(&a),
        Command::Dataset(a) => commands::dataset::run(&a),
        Command::Train(a) => commands::train::run(&a),
        Command::Predict(a) => commands::predict::run(&a),
        Command::Eval(a) => commands::eval::run(&a),
        Command::Merge(a) => commands::merge::run(&a),
        Command::Calibrate(a) => commands::calibrate::run(&a),
    }
}

fn main() {
    let cli = Cli::parse();
    let code = match std::panic::catch_unwind(|| run(cli)) {
        Ok(Ok(())) => 0,
        Ok(Err(CliError::BrokenPipe)) => 0,
        Ok(Err(CliError::Usage(msg))) => {
            eprintln!("error: {msg}");
            2
        }
        Ok(Err(CliError::Internal(msg))) => {
            eprintln!("internal error: {msg}");
            1
        }
        Err(_) => {
            eprintln!("internal error: the program panicked (please report this)");
            1
        }
    };
    std::process::exit(code);
}
