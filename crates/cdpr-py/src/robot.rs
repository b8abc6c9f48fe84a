//! `cdpr.Robot`: a validated robot model with `ik`, `fk`, `sag` and `workspace`.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyString;

use cdpr::cable::{CableParams, CableSolver};
use cdpr::pipeline::PipelineSettings;
use cdpr::sag::{sagging_fk, CoupledSettings, SagFkSettings};
use cdpr::Pose;

use crate::arrays::{matrix, vector, FloatsLike};
use crate::parse::{self, RefArg};
use crate::sag::{sag_table, SagResult};
use crate::{error, workspace};

/// A validated cable robot model (SPEC §2): a built-in robot or a `.toml` file.
#[pyclass(module = "cdpr", name = "Robot", frozen)]
pub struct Robot {
    pub(crate) inner: cdpr::Robot,
}

/// `tension_ref`: `"min"`, `"mid"`, `"v0,v1,…"` or a sequence/array of `m` tensions (N).
fn reference_arg(ob: &Bound<'_, PyAny>) -> PyResult<RefArg> {
    if ob.cast::<PyString>().is_ok() {
        return Ok(RefArg::Text(ob.extract()?));
    }
    let v: FloatsLike<'_> = ob.extract()?;
    Ok(RefArg::Values(v.as_array().iter().copied().collect()))
}

/// An optional 6-vector argument (`wrench`, `guess`), checked like the CLI flag.
pub(crate) fn optional6(v: Option<FloatsLike<'_>>, flag: &str) -> PyResult<Option<Vec<f64>>> {
    v.map(|v| {
        let flat: Vec<f64> = v.as_array().iter().copied().collect();
        if v.shape().len() > 1 {
            return Err(error(format!(
                "{flag}: expected 6 comma-separated numbers, got shape {}",
                crate::arrays::shape_text(v.shape())
            )));
        }
        parse::array::<6>(&flat, flag)
            .map(|a| a.to_vec())
            .map_err(error)
    })
    .transpose()
}

#[pymethods]
impl Robot {
    /// Loads a robot: a built-in name (`cdpr.robots()`) or a path to a robot `.toml` file.
    ///
    /// Raises `cdpr.Error` (a `ValueError`) naming the file, the field and the reason.
    #[staticmethod]
    fn load(name_or_path: &str) -> PyResult<Robot> {
        cdpr::model::load_robot(name_or_path)
            .map(|inner| Robot { inner })
            .map_err(|e| error(e.to_string()))
    }

    /// Parses a robot model from TOML text; `file` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, file = "<string>"))]
    fn from_toml(text: &str, file: &str) -> PyResult<Robot> {
        cdpr::Robot::from_toml(text, file)
            .map(|inner| Robot { inner })
            .map_err(|e| error(e.to_string()))
    }

    /// The model as TOML (`cdpr show`); loads back to the same robot.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Robot name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Motion pattern: `3R3T`, `2R3T`, `3T`, `1R2T` or `2T`.
    #[getter]
    fn motion(&self) -> &'static str {
        self.inner.motion().name()
    }

    /// Number of cables `m`.
    #[getter]
    fn cable_count(&self) -> usize {
        self.inner.cable_count()
    }

    /// Degrees of freedom `n` (rows of the structure matrix).
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    /// Platform mass, kg.
    #[getter]
    fn mass_kg(&self) -> f64 {
        self.inner.platform().mass_kg
    }

    /// `(m, 3)` anchors `a_i` in the base frame, m.
    #[getter]
    fn anchors_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v = self
            .inner
            .cables()
            .iter()
            .flat_map(|c| c.anchor_m.iter().copied());
        matrix(py, v.collect(), self.inner.cable_count(), 3)
    }

    /// `(m, 3)` attachments `b_i` in the platform frame, m.
    #[getter]
    fn attachments_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v = self
            .inner
            .cables()
            .iter()
            .flat_map(|c| c.attachment_m.iter().copied());
        matrix(py, v.collect(), self.inner.cable_count(), 3)
    }

    /// `(m,)` cable diameters, m.
    #[getter]
    fn diameters_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.inner.cables().iter().map(|c| c.props.diameter_m))
    }

    /// `(m,)` lower tension bounds, N.
    #[getter]
    fn tension_min_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.tension_min_n())
    }

    /// `(m,)` upper tension bounds, N.
    #[getter]
    fn tension_max_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.tension_max_n())
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot(name={:?}, motion={}, cables={})",
            self.inner.name(),
            self.inner.motion().name(),
            self.inner.cable_count()
        )
    }

    /// Inverse kinematics with tensions and sag (`cdpr ik`) for `(N, 6)` or `(6,)` poses
    /// `[x, y, z, rx, ry, rz]` (m, rad). Same defaults as the command line.
    ///
    /// Per-pose problems (infeasible tensions, a pose outside the motion pattern, NaN) are
    /// statuses; bad options raise `cdpr.Error` with the CLI's message. Runs in parallel
    /// without the GIL.
    #[pyo3(signature = (poses, tension = "qpa", tension_ref = None, cable = "straight",
                        coupling = "decoupled", payload_kg = 0.0, wrench = None))]
    #[allow(clippy::too_many_arguments)]
    fn ik(
        &self,
        py: Python<'_>,
        poses: FloatsLike<'_>,
        tension: &str,
        tension_ref: Option<&Bound<'_, PyAny>>,
        cable: &str,
        coupling: &str,
        payload_kg: f64,
        wrench: Option<FloatsLike<'_>>,
    ) -> PyResult<crate::ik::IkSolution> {
        let m = self.inner.cable_count();
        let reference = match tension_ref {
            None => RefArg::Text("min".into()),
            Some(ob) => reference_arg(ob)?,
        };
        let tension = parse::tension_settings(tension, reference, m).map_err(error)?;
        let surrogate = parse::surrogate(cable, &self.inner, &tension).map_err(error)?;
        let coupling = parse::coupling(coupling).map_err(error)?;
        let load =
            parse::load(payload_kg, optional6(wrench, "--wrench")?.as_deref()).map_err(error)?;
        parse::check_surrogate_use(&surrogate, coupling, &load).map_err(error)?;
        let settings = PipelineSettings {
            tension,
            cable: match surrogate {
                Some(_) => cdpr::cable::CableModel::Catenary,
                None => parse::cable_model(cable).map_err(error)?,
            },
            coupling,
            coupled: CoupledSettings::default(),
            load,
            warm_start: false,
            surrogate: surrogate.map(|s| s as std::sync::Arc<dyn cdpr::cable::SagModel>),
        };
        let (flat, _) = crate::arrays::table(&poses, 6, "poses")?;
        crate::ik::run(py, &self.inner, settings, flat)
    }

    /// Forward kinematics (`cdpr fk`): the pose for `m` unstrained cable lengths (m).
    ///
    /// `cable="straight"` solves the geometric problem; a sagging model lets the platform
    /// settle in static equilibrium under the cables' end forces and the load (SPEC §3.5).
    /// `guess` is the initial pose (default: below the centroid of the anchors).
    #[pyo3(signature = (lengths, cable = "straight", guess = None, payload_kg = 0.0, wrench = None))]
    fn fk(
        &self,
        py: Python<'_>,
        lengths: FloatsLike<'_>,
        cable: &str,
        guess: Option<FloatsLike<'_>>,
        payload_kg: f64,
        wrench: Option<FloatsLike<'_>>,
    ) -> PyResult<FkSolution> {
        let robot = &self.inner;
        let model = parse::cable_model(cable).map_err(error)?;
        let load =
            parse::load(payload_kg, optional6(wrench, "--wrench")?.as_deref()).map_err(error)?;
        let lengths: Vec<f64> = lengths.as_array().iter().copied().collect();
        parse::check_finite(&lengths, "--lengths").map_err(error)?;
        if lengths.len() != robot.cable_count() {
            return Err(error(format!(
                "--lengths: robot {} has {} cables, got {} lengths",
                robot.name(),
                robot.cable_count(),
                lengths.len()
            )));
        }
        let guess = match optional6(guess, "--guess")? {
            None => None,
            Some(g) => {
                let p = Pose::from_slice(&g).map_err(|e| error(format!("--guess: {e}")))?;
                p.check_for(robot)
                    .map_err(|e| error(format!("--guess: {e}")))?;
                Some(p)
            }
        };
        let sol = py
            .detach(|| {
                sagging_fk(
                    robot,
                    model,
                    &lengths,
                    &load,
                    guess.as_ref(),
                    &SagFkSettings::default(),
                )
            })
            .map_err(|e| error(format!("--lengths: {e}")))?;
        let per = |f: fn(&cdpr::cable::CableSolution) -> f64| {
            PyArray1::from_iter(py, sol.cables.iter().map(f)).unbind()
        };
        Ok(FkSolution {
            pose: PyArray1::from_slice(py, &sol.pose.to_array()).unbind(),
            status: sol.status.name(),
            residual: sol.residual,
            iterations: sol.iterations,
            cable_model: model.name(),
            h_n: per(|c| c.h_n),
            v_n: per(|c| c.v_n),
            tension_n: per(|c| c.tension_n),
            chord_m: per(|c| c.chord_m),
            sag_correction_m: per(|c| c.sag_correction_m),
        })
    }

    /// One cable of this robot under `cdpr sag --robot … --cable-index i`: vectorised over
    /// broadcast arrays of horizontal/vertical offsets (m) and platform-end tensions (N).
    #[pyo3(signature = (horizontal_m, vertical_m, tension_n, cable_index = 0, model = "catenary"))]
    fn sag(
        &self,
        py: Python<'_>,
        horizontal_m: FloatsLike<'_>,
        vertical_m: FloatsLike<'_>,
        tension_n: FloatsLike<'_>,
        cable_index: usize,
        model: &str,
    ) -> PyResult<SagResult> {
        let model = parse::sag_model(model).map_err(error)?;
        let robot = &self.inner;
        let c = robot.cables().get(cable_index).ok_or_else(|| {
            error(format!(
                "--cable-index: robot {} has {} cables, got index {}",
                robot.name(),
                robot.cable_count(),
                cable_index
            ))
        })?;
        let params = CableParams::from_properties(&c.props, robot.gravity_m_s2());
        let solver = CableSolver::new(model, params);
        sag_table(
            py,
            model,
            [&horizontal_m, &vertical_m, &tension_n],
            None,
            &|_| Ok(solver),
        )
    }

    /// Workspace grid (`cdpr workspace`): WCW or WFW over a position grid
    /// `((x0, x1, nx), (y0, y1, ny), (z0, z1, nz))` (m, endpoints included) at a fixed
    /// `orientation` (rad), or over an `orientation_grid` of (rx, ry, rz) ranges at a fixed
    /// `position`. `cable="catenary"|"elastic-catenary"` decides WFW with the coupled sag IK
    /// (`tension`: dsa | qpa, default qpa). Runs in parallel without the GIL.
    #[pyo3(signature = (criterion = "wfw", grid = None, orientation = None, position = None,
                        orientation_grid = None, cable = "straight", tension = None, method = "hyperplane",
                        margin = None, payload_kg = 0.0, wrench = None, wrench_box = None))]
    #[allow(clippy::too_many_arguments)]
    fn workspace(
        &self,
        py: Python<'_>,
        criterion: &str,
        grid: Option<Vec<(f64, f64, usize)>>,
        orientation: Option<FloatsLike<'_>>,
        position: Option<FloatsLike<'_>>,
        orientation_grid: Option<Vec<(f64, f64, usize)>>,
        cable: &str,
        tension: Option<&str>,
        method: &str,
        margin: Option<&str>,
        payload_kg: f64,
        wrench: Option<FloatsLike<'_>>,
        wrench_box: Option<FloatsLike<'_>>,
    ) -> PyResult<workspace::WorkspaceResult> {
        let args = workspace::Args {
            criterion,
            grid,
            orientation: orientation
                .map(|o| vector(&o, 3, "--orientation"))
                .transpose()?,
            position: position.map(|p| vector(&p, 3, "--position")).transpose()?,
            orientation_grid,
            cable,
            tension,
            method,
            margin,
            payload_kg,
            wrench: optional6(wrench, "--wrench")?,
            wrench_box: optional6(wrench_box, "--wrench-box")?,
        };
        workspace::run(py, &self.inner, &args)
    }
}

/// Forward-kinematics result (`cdpr fk`).
#[pyclass(module = "cdpr", name = "FkSolution", frozen)]
pub struct FkSolution {
    /// `(6,)` pose `[x, y, z, rx, ry, rz]`, m and rad.
    #[pyo3(get)]
    pose: Py<PyArray1<f64>>,
    /// `converged`, `max_iterations` or `singular`.
    #[pyo3(get)]
    status: &'static str,
    /// Straight: largest length residual, m; sagging: equilibrium/endpoint residual.
    #[pyo3(get)]
    residual: f64,
    /// Solver iterations.
    #[pyo3(get)]
    iterations: usize,
    /// Cable model name.
    #[pyo3(get)]
    cable_model: &'static str,
    /// `(m,)` horizontal tension components at the platform end, N (empty for straight).
    #[pyo3(get, name = "H_n")]
    h_n: Py<PyArray1<f64>>,
    /// `(m,)` vertical tension components at the platform end, N (empty for straight).
    #[pyo3(get, name = "V_n")]
    v_n: Py<PyArray1<f64>>,
    /// `(m,)` platform-end tensions, N (empty for straight).
    #[pyo3(get)]
    tension_n: Py<PyArray1<f64>>,
    /// `(m,)` chords at the found pose, m (empty for straight).
    #[pyo3(get)]
    chord_m: Py<PyArray1<f64>>,
    /// `(m,)` sag corrections at the found pose, m (empty for straight).
    #[pyo3(get)]
    sag_correction_m: Py<PyArray1<f64>>,
}

#[pymethods]
impl FkSolution {
    fn __repr__(&self, py: Python<'_>) -> String {
        let p = self.pose.bind(py).readonly();
        format!(
            "FkSolution(pose={:?}, status={}, residual={:.3e})",
            p.as_slice().unwrap_or(&[]),
            self.status,
            self.residual
        )
    }
}
