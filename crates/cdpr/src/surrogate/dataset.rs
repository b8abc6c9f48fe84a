//! Ground-truth data sets for the sag surrogates, computed with TRDA (thesis eq. 4.38, the
//! inextensible catenary) in parallel, in a fixed order: the same settings and seed give
//! bit-identical samples whatever the thread count.

use rayon::prelude::*;

use super::cspa::{CspaSample, PoseBox};
use super::icspa::{IcspaDomain, IcspaSample};
use super::sampling::{latin_hypercube, scale};
use super::scaled::{horizontal_from, steel_weight_per_m_n};
use crate::cable::{CableModel, CableParams, CableSolver};
use crate::pipeline::{IkStatus, Pipeline, PipelineSettings};
use crate::sag::Coupling;
use crate::tension::TensionSettings;
use crate::Robot;

/// Samples per parallel work unit (and per progress callback).
const CHUNK: usize = 256;

/// Settings of [`icspa_dataset`].
#[derive(Debug, Clone, PartialEq)]
pub struct IcspaDatasetSettings {
    /// Number of points drawn (≥ 1). Default 20 000.
    pub samples: usize,
    /// Seed of the Latin hypercube. Default 1.
    pub seed: u64,
    /// Domain sampled. Default: SPEC §3.6.
    pub domain: IcspaDomain,
}

impl Default for IcspaDatasetSettings {
    fn default() -> Self {
        Self {
            samples: 20_000,
            seed: 1,
            domain: IcspaDomain::default(),
        }
    }
}

/// A generated data set: the kept samples, in draw order, and how many draws were dropped
/// because TRDA found no cable shape (the sampler stays inside the domain, so normally 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Generated<T> {
    /// Kept samples.
    pub samples: Vec<T>,
    /// Draws dropped (infeasible or not converged).
    pub dropped: usize,
}

/// Maps a unit-cube point `(u_L, u_s, u_d, u_τ)` into the ICSPA domain.
///
/// Chord, slope and diameter are uniform over their ranges; the tension is uniform over
/// the part of its range the restriction `w·L_s/τ ≤ λ_max` allows,
/// `[max(τ_min, w·L_s/λ_max), τ_max]`. The map is onto the whole restricted domain, so a
/// Latin hypercube stays space-filling without rejection sampling.
pub fn icspa_point(domain: &IcspaDomain, u: &[f64]) -> (f64, f64, f64, f64) {
    let chord = scale(u[0], domain.chord_m.0, domain.chord_m.1);
    let slope = scale(u[1], domain.slope.0, domain.slope.1);
    let d = scale(u[2], domain.diameter_m.0, domain.diameter_m.1);
    let w = steel_weight_per_m_n(d);
    let lo = domain.tension_n.0.max(w * chord / domain.lambda_max);
    let tension = scale(u[3], lo, domain.tension_n.1.max(lo));
    (chord, slope * chord, tension, d)
}

/// The TRDA ground truth of one steel cable (`None` if it does not converge).
pub fn icspa_truth(
    chord_m: f64,
    vertical_m: f64,
    tension_n: f64,
    diameter_m: f64,
) -> Option<IcspaSample> {
    let horizontal_m = horizontal_from(chord_m, vertical_m);
    let params = CableParams::new(steel_weight_per_m_n(diameter_m), None);
    let sol = CableSolver::new(CableModel::Catenary, params).solve_tension(
        horizontal_m,
        vertical_m,
        tension_n,
    );
    sol.status.is_converged().then_some(IcspaSample {
        chord_m,
        vertical_m,
        horizontal_m,
        tension_n,
        diameter_m,
        sag_correction_m: sol.sag_correction_m,
    })
}

/// Generates an ICSPA data set; `progress(done)` is called (from worker threads) with the
/// number of draws finished so far, in steps of a few hundred.
pub fn icspa_dataset(
    settings: &IcspaDatasetSettings,
    progress: impl Fn(usize) + Sync,
) -> Generated<IcspaSample> {
    let n = settings.samples;
    let points = latin_hypercube(n, 4, settings.seed);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let chunks: Vec<Vec<Option<IcspaSample>>> = points
        .par_chunks(4 * CHUNK)
        .map(|chunk| {
            let out: Vec<_> = chunk
                .chunks_exact(4)
                .map(|u| {
                    let (l, z, t, d) = icspa_point(&settings.domain, u);
                    icspa_truth(l, z, t, d)
                })
                .collect();
            let k = out.len();
            progress(done.fetch_add(k, std::sync::atomic::Ordering::Relaxed) + k);
            out
        })
        .collect();
    collect(chunks)
}

fn collect<T>(chunks: Vec<Vec<Option<T>>>) -> Generated<T> {
    let mut samples = Vec::new();
    let mut dropped = 0;
    for s in chunks.into_iter().flatten() {
        match s {
            Some(s) => samples.push(s),
            None => dropped += 1,
        }
    }
    Generated { samples, dropped }
}

/// Settings of [`cspa_dataset`].
#[derive(Debug, Clone, PartialEq)]
pub struct CspaDatasetSettings {
    /// Number of poses drawn (≥ 1). Default 8000.
    pub samples: usize,
    /// Seed of the Latin hypercube. Default 1.
    pub seed: u64,
    /// Pose box. Default: SPEC §3.6 box for `tho8`.
    pub pose_box: PoseBox,
    /// Tension method whose tensions load the cables.
    pub tension: TensionSettings,
}

impl Default for CspaDatasetSettings {
    fn default() -> Self {
        Self {
            samples: 8000,
            seed: 1,
            pose_box: PoseBox::default(),
            tension: TensionSettings::default(),
        }
    }
}

/// The IK settings of the CSPA ground truth: decoupled (thesis), catenary cables, the given
/// tension method, gravity only, cold starts.
pub fn cspa_ik_settings(tension: TensionSettings) -> PipelineSettings {
    PipelineSettings {
        tension,
        cable: CableModel::Catenary,
        coupling: Coupling::Decoupled,
        ..PipelineSettings::default()
    }
}

/// Generates a CSPA data set for `robot`: poses from a Latin hypercube over the box; poses
/// whose tension distribution is infeasible (or whose cable solve fails) are dropped and
/// counted. `progress(done)` as for [`icspa_dataset`].
pub fn cspa_dataset(
    robot: &Robot,
    settings: &CspaDatasetSettings,
    progress: impl Fn(usize) + Sync,
) -> Generated<CspaSample> {
    let n = settings.samples;
    let points = latin_hypercube(n, 6, settings.seed);
    let ik = cspa_ik_settings(settings.tension.clone());
    let done = std::sync::atomic::AtomicUsize::new(0);
    let chunks: Vec<Vec<Option<CspaSample>>> = points
        .par_chunks(6 * CHUNK)
        .map(|chunk| {
            let mut solver = Pipeline::new(robot, ik.clone());
            let out: Vec<_> = chunk
                .chunks_exact(6)
                .map(|u| {
                    let pose = settings.pose_box.point(u);
                    let r = solver.solve(robot, &pose);
                    (r.status == IkStatus::Ok).then(|| CspaSample {
                        pose,
                        sag_correction_m: r.cables.iter().map(|c| c.sag_correction_m).collect(),
                    })
                })
                .collect();
            let k = out.len();
            progress(done.fetch_add(k, std::sync::atomic::Ordering::Relaxed) + k);
            out
        })
        .collect();
    collect(chunks)
}
