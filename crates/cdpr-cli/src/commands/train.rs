//! `cdpr train --data FILE.csv --kind icspa|icspa-scaled|cspa …`: trains a sag surrogate
//! and writes its model file.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};

use anfis::{MembershipKind, Partition, TrainSettings};
use cdpr::error::clip;
use cdpr::surrogate::{CspaModel, IcspaDomain, IcspaKind, IcspaModel, SagPredictor};

use super::surrogate_io::{cspa_metadata, read_cspa, read_icspa};
use crate::error::{usage, CliError};

/// Surrogate kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Kind {
    /// Single cable, target ΔL/chord on (λ = w·chord/τ, vertical/chord).
    Icspa,
    /// Single cable, target ΔL/ΔL_parabolic on (λ, vertical/chord).
    IcspaScaled,
    /// One robot: pose → sag of every cable.
    Cspa,
}

/// Membership function family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Mf {
    /// Generalized bell.
    Gbell,
    /// Gaussian.
    Gauss,
}

/// Arguments of `cdpr train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Training data from `cdpr dataset`.
    #[arg(long, value_name = "FILE.csv")]
    pub data: PathBuf,
    /// Surrogate kind.
    #[arg(long, value_enum)]
    pub kind: Kind,
    /// Membership function family.
    #[arg(long, value_enum, default_value = "gbell")]
    pub mf: Mf,
    /// Membership functions per ANFIS input: one count for all, or one per input
    /// (ICSPA: 2 inputs λ, vertical/chord; CSPA: 6 inputs x,y,z,rx,ry,rz).
    #[arg(long, default_value = "3")]
    pub mf_count: String,
    /// Maximum epochs of hybrid learning.
    #[arg(long, default_value_t = 100)]
    pub epochs: usize,
    /// Initial premise step size κ₀ (normalised input units).
    #[arg(long, default_value_t = 0.01)]
    pub step_size: f64,
    /// Seed of the train/validation split.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Fraction of the rows held out for early stopping, in [0, 1).
    #[arg(long, default_value_t = 0.2)]
    pub validation_fraction: f64,
    /// Epochs without validation improvement before stopping (0: never stop early).
    #[arg(long, default_value_t = 20)]
    pub patience: usize,
    /// Output model file (JSON).
    #[arg(long, value_name = "MODEL.json")]
    pub out: PathBuf,
}

fn counts(s: &str) -> Result<Vec<usize>, CliError> {
    s.split(',')
        .map(|t| {
            t.trim()
                .parse::<usize>()
                .ok()
                .filter(|&c| c >= 1)
                .ok_or_else(|| usage(format!("--mf-count: `{}` is not an integer >= 1", clip(t))))
        })
        .collect()
}

/// Runs `cdpr train`.
pub fn run(a: &TrainArgs) -> Result<(), CliError> {
    let membership = match a.mf {
        Mf::Gbell => MembershipKind::GeneralizedBell,
        Mf::Gauss => MembershipKind::Gaussian,
    };
    let mfs = counts(&a.mf_count)?;
    let n_inputs = if a.kind == Kind::Cspa { 6 } else { 2 };
    if mfs.len() != 1 && mfs.len() != n_inputs {
        return Err(usage(format!(
            "--mf-count: give 1 count or {n_inputs} (one per ANFIS input of {}), got {}",
            a.kind
                .to_possible_value()
                .map_or(String::new(), |v| v.get_name().to_string()),
            mfs.len()
        )));
    }
    let settings = TrainSettings {
        epochs: a.epochs,
        initial_step_size: a.step_size,
        validation_fraction: a.validation_fraction,
        patience: (a.patience > 0).then_some(a.patience),
        seed: a.seed,
        partition: Partition::Grid {
            mfs_per_input: mfs,
            membership,
        },
        ..TrainSettings::default()
    };
    settings.validate().map_err(usage)?;
    let start = Instant::now();
    let model = match a.kind {
        Kind::Icspa | Kind::IcspaScaled => {
            let kind = if a.kind == Kind::Icspa {
                IcspaKind::Plain
            } else {
                IcspaKind::Scaled
            };
            let samples = read_icspa(&a.data)?;
            let pb = crate::progress::bar(a.epochs as u64, "epochs");
            let m = IcspaModel::train(kind, IcspaDomain::default(), &samples, &settings, |r| {
                pb.set_position(r.epoch as u64)
            })
            .map_err(usage)?;
            pb.finish_and_clear();
            SagPredictor::Icspa(Box::new(m))
        }
        Kind::Cspa => {
            let (robot, tension, pose_box) = cspa_metadata(&a.data)?;
            let samples = read_cspa(&a.data)?;
            let m = samples[0].sag_correction_m.len();
            let pb = crate::progress::bar((a.epochs * m) as u64, "cable epochs");
            let model =
                CspaModel::train(&robot, &tension, pose_box, &samples, &settings, |i, r| {
                    pb.set_position((i * a.epochs + r.epoch) as u64)
                })
                .map_err(usage)?;
            pb.finish_and_clear();
            SagPredictor::Cspa(model)
        }
    };
    model.save(&a.out).map_err(usage)?;
    let secs = start.elapsed().as_secs_f64();
    let summary = |m: &anfis::Anfis| {
        m.metadata().map_or(String::new(), |t| {
            format!(
                "{} rules, best epoch {}/{} ({:?}), train RMSE {:.3e}, validation RMSE {}",
                t.rules,
                t.best_epoch,
                t.epochs_run,
                t.stop_reason,
                t.train_rmse,
                t.validation_rmse.map_or("-".into(), |v| format!("{v:.3e}"))
            )
        })
    };
    match &model {
        SagPredictor::Icspa(m) => eprintln!(
            "trained {} in {secs:.1} s: {} (ANFIS target units); wrote {}",
            m.kind.name(),
            summary(&m.anfis),
            a.out.display()
        ),
        SagPredictor::Cspa(m) => {
            eprintln!(
                "trained cspa for {} ({} cables) in {secs:.1} s; wrote {}",
                m.robot,
                m.cable_count(),
                a.out.display()
            );
            for (i, c) in m.models.iter().enumerate() {
                eprintln!("  cable {i}: {} (m)", summary(c));
            }
        }
    }
    Ok(())
}
