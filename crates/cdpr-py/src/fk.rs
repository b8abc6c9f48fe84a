//! `Robot.fk`: the `cdpr fk` forward problem for one set of cable lengths, or for every row of
//! an `(N, m)` array in parallel without the GIL.

use numpy::{PyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyList;
use rayon::prelude::*;

use cdpr::cable::{CableModel, CableSolution};
use cdpr::request::{self, opt, Arg, RequestError};
use cdpr::sag::{sagging_fk, SagFkSettings, SagFkSolution};
use cdpr::statics::Load;
use cdpr::{Pose, Robot};

use crate::args::{bad, req};
use crate::arrays::{matrix, shape_text, status, statuses, FloatsLike};

/// Forward-kinematics result (`cdpr fk`). For lengths of shape `(m,)`: `pose` `(6,)`, `status`
/// a str, `residual` and `iterations` numbers, per-cable arrays `(m,)`. For `(N, m)`: every
/// field gains a leading `N` axis (`status` a `(N,)` str array) and `message` says why a
/// row's status is `"error"`.
#[pyclass(module = "cdpr", name = "FkSolution", frozen)]
pub struct FkSolution {
    /// `[x, y, z, rx, ry, rz]`, m and rad: `(6,)` or `(N, 6)` (NaN in rows with an error).
    #[pyo3(get)]
    pose: Py<PyAny>,
    /// `converged`, `ambiguous` (two poses fit the lengths; the other is `alternative_pose`),
    /// `max_iterations`, `singular` or `unstable` (`error` in a batch row
    /// that could not be solved): a str or a `(N,)` array.
    #[pyo3(get)]
    status: Py<PyAny>,
    /// With `ambiguous`: the other pose that fits the lengths (`(6,)`, else None; `(N, 6)`
    /// for a table, NaN in rows that are not ambiguous).
    #[pyo3(get)]
    alternative_pose: Py<PyAny>,
    /// With `ambiguous`: every other pose found that fits the lengths, `alternative_pose`
    /// first (`(k, 6)`, `k = 0` otherwise: heavily sagging cables can have three or more
    /// rest poses); for a table, a list of `N` such arrays.
    #[pyo3(get)]
    alternative_poses: Py<PyAny>,
    /// None, or per row why its status is `error` (None where it was solved).
    #[pyo3(get)]
    message: Option<Vec<Option<String>>>,
    /// Straight: largest length residual, m; sagging: equilibrium/endpoint residual.
    #[pyo3(get)]
    residual: Py<PyAny>,
    /// Solver iterations.
    #[pyo3(get)]
    iterations: Py<PyAny>,
    /// Cable model name.
    #[pyo3(get)]
    cable_model: &'static str,
    /// Horizontal tension components at the platform end, N (`(m,)` or `(N, m)`; no
    /// columns for straight cables).
    #[pyo3(get, name = "H_n")]
    h_n: Py<PyAny>,
    /// Vertical tension components at the platform end, N.
    #[pyo3(get, name = "V_n")]
    v_n: Py<PyAny>,
    /// Platform-end tensions, N.
    #[pyo3(get)]
    tension_n: Py<PyAny>,
    /// Chords at the found pose, m.
    #[pyo3(get)]
    chord_m: Py<PyAny>,
    /// Sag corrections at the found pose, m.
    #[pyo3(get)]
    sag_correction_m: Py<PyAny>,
    rows: Option<usize>,
}

#[pymethods]
impl FkSolution {
    fn __repr__(&self, py: Python<'_>) -> String {
        match self.rows {
            Some(n) => format!("FkSolution({n} rows, cable {})", self.cable_model),
            None => format!(
                "FkSolution(pose={}, status={}, residual={})",
                self.pose.bind(py),
                self.status.bind(py),
                self.residual.bind(py)
            ),
        }
    }
}

/// Per-cable columns of a solution, in the order of the `FkSolution` fields.
const PER_CABLE: [fn(&CableSolution) -> f64; 5] = [
    |c| c.h_n,
    |c| c.v_n,
    |c| c.tension_n,
    |c| c.chord_m,
    |c| c.sag_correction_m,
];

fn solve(
    robot: &Robot,
    model: CableModel,
    load: &Load,
    lengths: Arg<'_>,
    guess: Option<Arg<'_>>,
    settings: &SagFkSettings,
) -> Result<SagFkSolution, RequestError> {
    let lengths = request::lengths(lengths, robot)?;
    let guess = request::guess(guess, robot)?;
    sagging_fk(robot, model, &lengths, load, guess.as_ref(), settings)
        .map_err(|e| RequestError::new(opt::LENGTHS, e.to_string()))
}

/// Solves one set of lengths or a table of them.
pub fn run(
    py: Python<'_>,
    robot: &Robot,
    model: CableModel,
    load: &Load,
    lengths: &FloatsLike<'_>,
    guess: Option<&FloatsLike<'_>>,
    settings: &SagFkSettings,
) -> PyResult<FkSolution> {
    let m = robot.cable_count();
    let flat = |a: &FloatsLike<'_>| -> Vec<f64> { a.as_array().iter().copied().collect() };
    let guess_flat = guess.map(flat);
    match lengths.shape() {
        [_] => {
            if guess.is_some_and(|g| g.shape().len() != 1) {
                return Err(bad(
                    opt::GUESS,
                    format!(
                        "expected 6 numbers for one set of lengths, got shape {}",
                        shape_text(guess.map_or(&[][..], |g| g.shape()))
                    ),
                ));
            }
            let v = flat(lengths);
            let g = guess_flat.as_deref().map(Arg::Numbers);
            let sol = py
                .detach(|| solve(robot, model, load, Arg::Numbers(&v), g, settings))
                .map_err(req)?;
            let per = |f: fn(&CableSolution) -> f64| {
                PyArray1::from_iter(py, sol.cables.iter().map(f))
                    .into_any()
                    .unbind()
            };
            let [h_n, v_n, tension_n, chord_m, sag_correction_m] = PER_CABLE.map(per);
            Ok(FkSolution {
                pose: PyArray1::from_slice(py, &sol.pose.to_array())
                    .into_any()
                    .unbind(),
                status: sol.status.name().into_pyobject(py)?.into_any().unbind(),
                alternative_pose: match sol.alternative() {
                    Some(a) => PyArray1::from_slice(py, &a.to_array()).into_any().unbind(),
                    None => py.None(),
                },
                alternative_poses: poses_matrix(py, &sol.alternatives),
                message: None,
                residual: sol.residual.into_pyobject(py)?.into_any().unbind(),
                iterations: sol.iterations.into_pyobject(py)?.into_any().unbind(),
                cable_model: model.name(),
                h_n,
                v_n,
                tension_n,
                chord_m,
                sag_correction_m,
                rows: None,
            })
        }
        [n, k] if *k == m => {
            let n = *n;
            let guesses = match guess.map(|g| g.shape()) {
                None => None,
                Some([6]) => Some(false),
                Some([r, 6]) if *r == n => Some(true),
                Some(s) => {
                    return Err(bad(
                        opt::GUESS,
                        format!(
                            "expected shape (6,) or ({n}, 6), got shape {}",
                            shape_text(s)
                        ),
                    ))
                }
            };
            let v = flat(lengths);
            let g = guess_flat.unwrap_or_default();
            let results: Vec<Result<SagFkSolution, RequestError>> = py.detach(|| {
                (0..n)
                    .into_par_iter()
                    .map(|i| {
                        let guess = guesses.map(|per_row| {
                            Arg::Numbers(if per_row { &g[6 * i..6 * i + 6] } else { &g })
                        });
                        solve(
                            robot,
                            model,
                            load,
                            Arg::Numbers(&v[m * i..m * (i + 1)]),
                            guess,
                            settings,
                        )
                    })
                    .collect()
            });
            Ok(batch(py, model, m, results))
        }
        s => Err(bad(
            opt::LENGTHS,
            format!(
                "expected an array of shape (N, {m}) or ({m},), got shape {}",
                shape_text(s)
            ),
        )),
    }
}

fn batch(
    py: Python<'_>,
    model: CableModel,
    m: usize,
    results: Vec<Result<SagFkSolution, RequestError>>,
) -> FkSolution {
    let n = results.len();
    let k = if model == CableModel::Straight { 0 } else { m };
    let mut pose = Vec::with_capacity(6 * n);
    let mut alternative = Vec::with_capacity(6 * n);
    let mut alternatives = Vec::with_capacity(n);
    let mut stat = Vec::with_capacity(n);
    let mut message = Vec::with_capacity(n);
    let mut residual = Vec::with_capacity(n);
    let mut iterations = Vec::with_capacity(n);
    let mut cols: [Vec<f64>; 5] = std::array::from_fn(|_| Vec::with_capacity(k * n));
    for r in &results {
        match r {
            Ok(sol) => {
                pose.extend(sol.pose.to_array());
                alternative.extend(sol.alternative().map_or([f64::NAN; 6], |a| a.to_array()));
                alternatives.push(poses_matrix(py, &sol.alternatives));
                stat.push(status(sol.status.name()));
                message.push(None);
                residual.push(sol.residual);
                iterations.push(sol.iterations as u64);
                for (col, f) in cols.iter_mut().zip(PER_CABLE) {
                    let start = col.len();
                    col.extend(sol.cables.iter().take(k).map(f));
                    col.resize(start + k, f64::NAN);
                }
            }
            Err(e) => {
                pose.extend([f64::NAN; 6]);
                alternative.extend([f64::NAN; 6]);
                alternatives.push(poses_matrix(py, &[]));
                stat.push(status("error"));
                message.push(Some(e.message(cdpr::request::Frontend::Python)));
                residual.push(f64::NAN);
                iterations.push(0);
                for col in cols.iter_mut() {
                    col.resize(col.len() + k, f64::NAN);
                }
            }
        }
    }
    let [h_n, v_n, tension_n, chord_m, sag_correction_m] =
        cols.map(|c| matrix(py, c, n, k).into_any().unbind());
    FkSolution {
        pose: matrix(py, pose, n, 6).into_any().unbind(),
        status: statuses(py, stat).into_any().unbind(),
        alternative_pose: matrix(py, alternative, n, 6).into_any().unbind(),
        alternative_poses: PyList::new(py, alternatives)
            .map_or_else(|_| py.None(), |l| l.into_any().unbind()),
        message: Some(message),
        residual: PyArray1::from_vec(py, residual).into_any().unbind(),
        iterations: PyArray1::from_vec(py, iterations).into_any().unbind(),
        cable_model: model.name(),
        h_n,
        v_n,
        tension_n,
        chord_m,
        sag_correction_m,
        rows: Some(n),
    }
}

/// Poses as a `(k, 6)` array.
fn poses_matrix(py: Python<'_>, poses: &[Pose]) -> Py<PyAny> {
    let flat = poses.iter().flat_map(|p| p.to_array()).collect();
    matrix(py, flat, poses.len(), 6).into_any().unbind()
}
