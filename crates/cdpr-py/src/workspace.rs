//! `Robot.workspace`: `cdpr workspace` grids (WCW / WFW), evaluated by the library's
//! parallel [`evaluate_grid`] without the GIL, returned as arrays shaped like the grid.

use numpy::{PyArray1, PyArray2, PyArrayDyn};
use pyo3::prelude::*;

use cdpr::request::{self, opt, Arg, Opt, RequestError, WorkspaceOptions};
use cdpr::shard::Shard;
use cdpr::workspace::{
    evaluate_grid_points, GridAxis, GridSummary, WorkspaceGrid, WorkspaceSettings,
};
use cdpr::Robot;

use crate::args::{bad, req};
use crate::arrays::{matrix, shaped};
use crate::error;

/// The keyword arguments of `Robot.workspace`, already converted.
pub struct Args<'a> {
    pub criterion: &'a str,
    pub grid: Option<Vec<(f64, f64, usize)>>,
    pub orientation: Option<Vec<f64>>,
    pub position: Option<Vec<f64>>,
    pub orientation_grid: Option<Vec<(f64, f64, usize)>>,
    pub cable: &'a str,
    pub tension: Option<&'a str>,
    pub method: &'a str,
    pub margin: Option<&'a str>,
    pub payload_kg: f64,
    pub wrench: Option<Vec<f64>>,
    pub wrench_box: Option<Vec<f64>>,
    pub shard: Option<Shard>,
}

fn axes(v: &[(f64, f64, usize)], option: Opt) -> PyResult<[GridAxis; 3]> {
    if v.len() != 3 {
        return Err(bad(
            option,
            format!("expected 3 ranges (start, end, count), got {}", v.len()),
        ));
    }
    Ok([0, 1, 2].map(|i| GridAxis::new(v[i].0, v[i].1, v[i].2)))
}

fn array3(v: &Option<Vec<f64>>, option: Opt) -> PyResult<Option<[f64; 3]>> {
    v.as_deref()
        .map(|v| request::array::<3>(v, option).map_err(req))
        .transpose()
}

/// `"{a} {text} {b}"` with both options named for Python.
fn pair(a: Opt, text: &str, b: Opt) -> PyErr {
    req(RequestError::about(a).opt(a).text(text).opt(b))
}

impl Args<'_> {
    fn grid(&self) -> PyResult<WorkspaceGrid> {
        match (&self.grid, &self.orientation_grid) {
            (Some(_), Some(_)) => Err(pair(
                opt::GRID,
                " cannot be used with ",
                opt::ORIENTATION_GRID,
            )),
            (Some(g), None) => {
                if self.position.is_some() {
                    return Err(pair(opt::POSITION, " applies to ", opt::ORIENTATION_GRID));
                }
                let [x, y, z] = axes(g, opt::GRID)?;
                let angles = array3(&self.orientation, opt::ORIENTATION)?.unwrap_or([0.0; 3]);
                Ok(WorkspaceGrid::positions(x, y, z, angles))
            }
            (None, Some(o)) => {
                if self.orientation.is_some() {
                    return Err(pair(opt::ORIENTATION, " applies to ", opt::GRID));
                }
                let [rx, ry, rz] = axes(o, opt::ORIENTATION_GRID)?;
                let p = array3(&self.position, opt::POSITION)?
                    .ok_or_else(|| pair(opt::ORIENTATION_GRID, " needs ", opt::POSITION))?;
                Ok(WorkspaceGrid::orientations(p, rx, ry, rz))
            }
            (None, None) => Err(req(RequestError::about(opt::GRID)
                .text("give ")
                .opt(opt::GRID)
                .text(" or ")
                .opt(opt::POSITION)
                .text(" and ")
                .opt(opt::ORIENTATION_GRID))),
        }
    }

    /// The settings: the option names first, then how they go together (the checks of
    /// `cdpr workspace`).
    fn settings(&self) -> PyResult<WorkspaceSettings> {
        let options = WorkspaceOptions {
            criterion: request::criterion_name(self.criterion).map_err(req)?,
            cable: request::workspace_cable_name(self.cable).map_err(req)?,
            tension: self
                .tension
                .map(request::workspace_tension_name)
                .transpose()
                .map_err(req)?,
            method: request::method_name(self.method).map_err(req)?,
            margin: self
                .margin
                .map(request::margin_name)
                .transpose()
                .map_err(req)?,
            payload_kg: self.payload_kg,
            wrench: self.wrench.as_deref().map(Arg::Numbers),
            wrench_box: self.wrench_box.as_deref().map(Arg::Numbers),
        };
        options.settings().map_err(req)
    }
}

/// A workspace grid result. `feasible` and `margin` have the grid's shape
/// `(nx, ny, nz)` (or `(nrx, nry, nrz)` for an orientation grid), axis values in `axes`.
#[pyclass(module = "cdpr", name = "WorkspaceResult", frozen)]
pub struct WorkspaceResult {
    /// Grid-shaped bool: the pose belongs to the workspace.
    #[pyo3(get)]
    feasible: Py<PyArrayDyn<bool>>,
    /// Grid-shaped margin (capacity margin or tension distance, N; WCW: normalised in
    /// [0, 1]); negative outside, NaN where undefined.
    #[pyo3(get)]
    margin: Py<PyArrayDyn<f64>>,
    /// `(P, 6)` the poses of the grid points in grid (C) order.
    #[pyo3(get)]
    points: Py<PyArray2<f64>>,
    /// The three axis value arrays (x, y, z or rx, ry, rz), m or rad.
    #[pyo3(get)]
    axes: Vec<Py<PyArray1<f64>>>,
    /// `wcw` or `wfw`.
    #[pyo3(get)]
    criterion: &'static str,
    /// `hyperplane` or `lp`.
    #[pyo3(get)]
    method: &'static str,
    /// Margin name (`capacity`, `tension-distance`, or the WCW margin).
    #[pyo3(get)]
    margin_name: &'static str,
    /// Margin unit (`N`, or empty when normalised).
    #[pyo3(get)]
    margin_unit: &'static str,
    /// `(i, n)` when this is shard `i` of `n` of the grid (then `feasible`, `margin` and
    /// `points` hold its points only, `(P,)`, and the counts are over them), else None.
    #[pyo3(get)]
    shard: Option<(usize, usize)>,
    /// Grid index of the first point of `points` (0 unless a shard).
    #[pyo3(get)]
    first_point: usize,
    /// Number of points of the whole grid.
    #[pyo3(get)]
    grid_points: usize,
    /// Number of points evaluated (the grid's, or the shard's).
    #[pyo3(get)]
    points_count: usize,
    /// Number of feasible points.
    #[pyo3(get)]
    feasible_count: usize,
    /// Feasible fraction of the points.
    #[pyo3(get)]
    fraction: f64,
    /// Measure of the grid box over its varying axes (m³ for x, y, z).
    #[pyo3(get)]
    box_measure: f64,
    /// `fraction × box_measure`.
    #[pyo3(get)]
    feasible_measure: f64,
}

#[pymethods]
impl WorkspaceResult {
    fn __repr__(&self) -> String {
        format!(
            "WorkspaceResult({} {}, {} points, {} feasible ({:.2} %))",
            self.criterion,
            self.method,
            self.points_count,
            self.feasible_count,
            100.0 * self.fraction
        )
    }
}

/// Validates, evaluates without the GIL, wraps.
pub fn run(py: Python<'_>, robot: &Robot, a: &Args<'_>) -> PyResult<WorkspaceResult> {
    let settings = a.settings()?;
    let grid = a.grid()?;
    grid.check_for(robot).map_err(|e| {
        let grid = if a.grid.is_some() {
            opt::GRID
        } else {
            opt::ORIENTATION_GRID
        };
        bad(grid, e.to_string())
    })?;
    let range = a.shard.map_or(0..grid.len(), |s| s.range(grid.len()));
    let results = py
        .detach(|| evaluate_grid_points(robot, &settings, &grid, range.clone(), &|_| {}))
        .map_err(|e| error(format!("workspace: {e}")))?;
    let summary = GridSummary::new(&grid, &results);
    let k0 = if a.grid.is_some() { 0 } else { 3 };
    let shape: Vec<usize> = match a.shard {
        None => (k0..k0 + 3).map(|k| grid.axes[k].count).collect(),
        Some(_) => vec![range.len()],
    };
    let feasible: Vec<bool> = results.iter().map(|r| r.feasible).collect();
    let margin: Vec<f64> = results.iter().map(|r| r.margin).collect();
    let points: Vec<f64> = range.clone().flat_map(|i| grid.point(i)).collect();
    let axes = (k0..k0 + 3)
        .map(|k| {
            let ax = grid.axes[k];
            PyArray1::from_iter(py, (0..ax.count).map(|i| ax.value(i))).unbind()
        })
        .collect();
    let feasible = numpy::ndarray::ArrayD::from_shape_vec(numpy::ndarray::IxDyn(&shape), feasible)
        .expect("grid shape");
    Ok(WorkspaceResult {
        feasible: numpy::IntoPyArray::into_pyarray(feasible, py).unbind(),
        margin: shaped(py, margin, &shape).unbind(),
        points: matrix(py, points, range.len(), 6).unbind(),
        shard: a.shard.map(|s| (s.number(), s.count())),
        first_point: range.start,
        grid_points: grid.len(),
        axes,
        criterion: settings.criterion.name(),
        method: settings.method.name(),
        margin_name: settings.margin_name(),
        margin_unit: settings.margin_unit(),
        points_count: summary.points,
        feasible_count: summary.feasible,
        fraction: summary.fraction,
        box_measure: summary.box_measure,
        feasible_measure: summary.feasible_measure,
    })
}
