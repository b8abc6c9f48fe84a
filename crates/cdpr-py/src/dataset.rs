//! `cdpr.icspa_dataset` and `Robot.cspa_dataset`: the TRDA ground-truth data sets of
//! `cdpr dataset icspa|cspa` as NumPy arrays (in parallel, without the GIL), whole or one
//! shard of the draws.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use cdpr::request::{self, Opt};
use cdpr::shard::Shard;
use cdpr::surrogate::{
    cspa_dataset_draws, icspa_dataset_draws, CspaDatasetSettings, IcspaDatasetSettings, PoseBox,
};
use cdpr::tension::TensionSettings;
use cdpr::Robot;

use crate::args::req;
use crate::arrays::matrix;

/// The draws of `shard` among `samples`.
fn draws(samples: usize, shard: Option<Shard>) -> std::ops::Range<usize> {
    shard.unwrap_or(Shard::whole()).range(samples)
}

/// The ICSPA data set (`cdpr dataset icspa`): a dict of `(K,)` arrays `chord_m`,
/// `vertical_m`, `horizontal_m`, `tension_n`, `diameter_m`, `sag_correction_m` (the kept
/// samples, in draw order), `dropped` (draws TRDA could not solve) and `draws` (the range of
/// draws computed). `shard=(i, n)` computes only shard `i` of `n` of the `samples` draws: the
/// shards' samples, joined in order, are the whole data set's, bit for bit.
#[pyfunction]
#[pyo3(signature = (samples = 20_000, seed = 1, shard = None))]
pub fn icspa_dataset(
    py: Python<'_>,
    samples: usize,
    seed: u64,
    shard: Option<(usize, usize)>,
) -> PyResult<Bound<'_, PyDict>> {
    request::samples(samples).map_err(req)?;
    let settings = IcspaDatasetSettings {
        samples,
        seed,
        ..IcspaDatasetSettings::default()
    };
    let range = draws(samples, crate::args::shard(shard)?);
    let data = py.detach(|| icspa_dataset_draws(&settings, range.clone(), |_| {}));
    let d = PyDict::new(py);
    let col = |f: fn(&cdpr::surrogate::IcspaSample) -> f64| {
        PyArray1::from_iter(py, data.samples.iter().map(f))
    };
    d.set_item("chord_m", col(|s| s.chord_m))?;
    d.set_item("vertical_m", col(|s| s.vertical_m))?;
    d.set_item("horizontal_m", col(|s| s.horizontal_m))?;
    d.set_item("tension_n", col(|s| s.tension_n))?;
    d.set_item("diameter_m", col(|s| s.diameter_m))?;
    d.set_item("sag_correction_m", col(|s| s.sag_correction_m))?;
    d.set_item("dropped", data.dropped)?;
    d.set_item("draws", (range.start, range.end))?;
    Ok(d)
}

/// The CSPA data set of `robot` (`cdpr dataset cspa`), see `Robot.cspa_dataset`.
pub fn cspa_dataset<'py>(
    py: Python<'py>,
    robot: &Robot,
    samples: usize,
    seed: u64,
    pose_box: Option<Vec<(f64, f64)>>,
    tension: TensionSettings,
    shard: Option<(usize, usize)>,
) -> PyResult<Bound<'py, PyDict>> {
    request::samples(samples).map_err(req)?;
    let pose_box = match pose_box {
        Some(b) => request::pose_box(&b, Opt::new("box")).map_err(req)?,
        None => PoseBox::default(),
    };
    let settings = CspaDatasetSettings {
        samples,
        seed,
        pose_box,
        tension,
    };
    let range = draws(samples, crate::args::shard(shard)?);
    let data = py.detach(|| cspa_dataset_draws(robot, &settings, range.clone(), |_| {}));
    let (k, m) = (data.samples.len(), robot.cable_count());
    let pose = data.samples.iter().flat_map(|s| s.pose).collect();
    let sag = data
        .samples
        .iter()
        .flat_map(|s| s.sag_correction_m.iter().copied())
        .collect();
    let d = PyDict::new(py);
    d.set_item("pose", matrix(py, pose, k, 6))?;
    d.set_item("sag_correction_m", matrix(py, sag, k, m))?;
    d.set_item("dropped", data.dropped)?;
    d.set_item("draws", (range.start, range.end))?;
    Ok(d)
}

/// The rows `(start, stop)` of shard `i` of `n` (`1 ≤ i ≤ n`) among `rows` rows: the rule
/// of `--shard i/n` and `cdpr.dask` (contiguous blocks whose sizes differ by at most one).
#[pyfunction]
pub fn shard_range(rows: usize, i: usize, n: usize) -> PyResult<(usize, usize)> {
    let s = crate::args::shard(Some((i, n)))?.expect("given");
    let r = s.range(rows);
    Ok((r.start, r.end))
}
