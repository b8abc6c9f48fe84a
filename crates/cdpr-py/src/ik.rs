//! `Robot.ik`: the `cdpr ik` pipeline ([`Pipeline`]) over a table of poses, in parallel.

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use rayon::prelude::*;

use cdpr::pipeline::{CableReport, IkReport, IkStatus, Pipeline, PipelineSettings};
use cdpr::Robot;

use crate::arrays::{matrix, status, statuses, Status};

/// Per-cable output fields, in the order of the SPEC §1 table ([`CableReport::FIELDS`]).
const FIELDS: usize = CableReport::FIELDS.len();

/// The inverse kinematics of `N` poses (one row per pose, one column per cable).
///
/// Every `(N, m)` array is NaN in the rows whose status is not `"ok"`; `message` says why.
#[pyclass(module = "cdpr", name = "IkSolution", frozen)]
pub struct IkSolution {
    /// `(N,)` str: `"ok"`, `"infeasible"` or `"error"`.
    #[pyo3(get)]
    status: Py<PyArray1<Status>>,
    /// `(N,)` list of str or None: why the status is not ok.
    #[pyo3(get)]
    message: Vec<Option<String>>,
    /// `(N, 6)` the poses as given (m, rad).
    #[pyo3(get)]
    pose: Py<PyArray2<f64>>,
    /// `(N, m)` chord, straight distance anchor → platform point, m.
    #[pyo3(get)]
    chord_m: Py<PyArray2<f64>>,
    /// `(N, m)` unstrained length the winch pays out (the joint command), m.
    #[pyo3(get)]
    length_m: Py<PyArray2<f64>>,
    /// `(N, m)` strained arc length, m.
    #[pyo3(get)]
    arc_length_m: Py<PyArray2<f64>>,
    /// `(N, m)` sag correction `arc_length − chord` (≥ 0), m.
    #[pyo3(get)]
    sag_correction_m: Py<PyArray2<f64>>,
    /// `(N, m)` elastic stretch `arc_length − length`, m.
    #[pyo3(get)]
    elongation_m: Py<PyArray2<f64>>,
    /// `(N, m)` largest distance between the cable curve and its chord, m.
    #[pyo3(get)]
    max_deflection_m: Py<PyArray2<f64>>,
    /// `(N, m)` tension at the platform end, N.
    #[pyo3(get)]
    tension_n: Py<PyArray2<f64>>,
    /// `(N, m)` tension at the anchor end, N.
    #[pyo3(get)]
    tension_anchor_n: Py<PyArray2<f64>>,
    /// `(N,)` equilibrium residual `‖A τ + w‖` with the model's end forces, N (NaN on error).
    #[pyo3(get)]
    equilibrium_residual: Py<PyArray1<f64>>,
    /// `(N,)` bool with a surrogate (`cable="icspa:FILE"`/`"cspa:FILE"`): every cable's input
    /// lay in the surrogate's training domain (predictions outside are still made). None
    /// without a surrogate.
    #[pyo3(get)]
    in_domain: Option<Py<PyArray1<bool>>>,
    /// `(N,)` tension-solver iterations.
    #[pyo3(get)]
    iterations: Py<PyArray1<u64>>,
    /// Tension method name (`dsa`, `qpa`, `cf`, `icf`).
    #[pyo3(get)]
    tension_method: &'static str,
    /// Cable model name.
    #[pyo3(get)]
    cable_model: &'static str,
    /// `decoupled` or `coupled`.
    #[pyo3(get)]
    coupling: &'static str,
    rows: usize,
    ok_count: usize,
}

#[pymethods]
impl IkSolution {
    /// Number of poses.
    fn __len__(&self) -> usize {
        self.rows
    }

    /// `(N,)` bool: status is `"ok"`.
    #[getter]
    fn ok<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.status
            .bind(py)
            .as_any()
            .rich_compare("ok", pyo3::basic::CompareOp::Eq)
    }

    fn __repr__(&self) -> String {
        format!(
            "IkSolution({} poses, {} ok, tension {}, cable {}, {})",
            self.rows, self.ok_count, self.tension_method, self.cable_model, self.coupling
        )
    }
}

/// One pose's flat output row: `FIELDS` blocks of `m` values, then the residual and the
/// iterations.
fn fill_row(report: &IkReport, m: usize, row: &mut [f64]) {
    let ok = report.status == IkStatus::Ok;
    for (i, c) in report.cables.iter().enumerate().take(m) {
        for (k, v) in c.values().into_iter().enumerate() {
            row[k * m + i] = if ok { v } else { f64::NAN };
        }
    }
    row[FIELDS * m] = report.equilibrium_residual;
    row[FIELDS * m + 1] = report.iterations as f64;
}

/// What the GIL-free part produces.
struct Batch {
    rows: Vec<f64>,
    in_domain: Vec<bool>,
    status: Vec<IkStatus>,
    message: Vec<Option<String>>,
}

/// Consecutive poses solved by one [`Pipeline`]: creating a solver costs about as much as
/// solving a pose, so a block amortises it. Fixed blocks (instead of rayon's adaptive
/// splits) make every result depend only on the input, never on the thread count or
/// scheduling (with `warm_start` off the solver also cold-starts each pose's tension solve,
/// so a row equals the same pose solved alone).
const BLOCK: usize = 256;

/// Solves every pose of `poses` (row-major, 6 per pose) in parallel, order preserved.
fn solve_all(robot: &Robot, settings: &PipelineSettings, poses: &[f64]) -> Batch {
    let n = poses.len() / 6;
    let m = robot.cable_count();
    let stride = FIELDS * m + 2;
    let mut rows = vec![f64::NAN; n * stride];
    let mut status = vec![IkStatus::Error; n];
    let mut message: Vec<Option<String>> = vec![None; n];
    let mut in_domain = vec![false; n];
    rows.par_chunks_mut(stride * BLOCK)
        .zip(in_domain.par_chunks_mut(BLOCK))
        .zip(status.par_chunks_mut(BLOCK))
        .zip(message.par_chunks_mut(BLOCK))
        .zip(poses.par_chunks(6 * BLOCK))
        .for_each(|((((rows, inside), status), message), poses)| {
            let mut solver = Pipeline::new(robot, settings.clone());
            let mut report = IkReport::error([f64::NAN; 6], settings, String::new());
            for ((((row, dom), st), msg), pose) in rows
                .chunks_exact_mut(stride)
                .zip(inside.iter_mut())
                .zip(status.iter_mut())
                .zip(message.iter_mut())
                .zip(poses.chunks_exact(6))
            {
                solver.solve_into(robot, pose, &mut report);
                fill_row(&report, m, row);
                *st = report.status;
                *msg = report.message.take();
                *dom = report.in_domain.unwrap_or(false);
            }
        });
    Batch {
        rows,
        in_domain,
        status,
        message,
    }
}

/// Runs the batch without the GIL and wraps the arrays.
pub fn run(
    py: Python<'_>,
    robot: &Robot,
    settings: PipelineSettings,
    poses: Vec<f64>,
) -> PyResult<IkSolution> {
    let n = poses.len() / 6;
    let m = robot.cable_count();
    let batch = py.detach(|| solve_all(robot, &settings, &poses));
    let stride = FIELDS * m + 2;
    let mut fields: Vec<Vec<f64>> = (0..FIELDS).map(|_| Vec::with_capacity(n * m)).collect();
    let mut residual = Vec::with_capacity(n);
    let mut iterations = Vec::with_capacity(n);
    for row in batch.rows.chunks_exact(stride) {
        for (k, f) in fields.iter_mut().enumerate() {
            f.extend_from_slice(&row[k * m..(k + 1) * m]);
        }
        residual.push(row[FIELDS * m]);
        iterations.push(row[FIELDS * m + 1] as u64);
    }
    let mut it = fields.into_iter().map(|f| matrix(py, f, n, m).unbind());
    let mut next = || it.next().expect("FIELDS arrays");
    let status_names: Vec<Status> = batch.status.iter().map(|s| status(s.name())).collect();
    Ok(IkSolution {
        status: statuses(py, status_names).unbind(),
        message: batch.message,
        pose: matrix(py, poses, n, 6).unbind(),
        chord_m: next(),
        length_m: next(),
        arc_length_m: next(),
        sag_correction_m: next(),
        elongation_m: next(),
        max_deflection_m: next(),
        tension_n: next(),
        tension_anchor_n: next(),
        equilibrium_residual: PyArray1::from_vec(py, residual).unbind(),
        iterations: PyArray1::from_vec(py, iterations).unbind(),
        in_domain: settings
            .surrogate
            .is_some()
            .then(|| PyArray1::from_vec(py, batch.in_domain).unbind()),
        tension_method: settings.tension.method.name(),
        cable_model: settings.cable_name(),
        coupling: settings.coupling.name(),
        rows: n,
        ok_count: batch.status.iter().filter(|s| **s == IkStatus::Ok).count(),
    })
}
