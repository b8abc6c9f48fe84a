//! `cdpr.Robot`: a validated robot model with `ik`, `fk`, `sag` and `workspace`.

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use cdpr::cable::{CableParams, CableSolver};
use cdpr::request::{self, opt, Arg, IkOptions};

use crate::args::{optional_flat, req, TextOrNumbers};
use crate::arrays::{matrix, vector, FloatsLike};
use crate::fk::FkSolution;
use crate::sag::{sag_table, SagResult};
use crate::{error, workspace};

/// A validated cable robot model (SPEC §2): a built-in robot or a `.toml` file.
#[pyclass(module = "cdpr", name = "Robot", frozen)]
pub struct Robot {
    pub(crate) inner: cdpr::Robot,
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

    /// Pickling (to send a robot to other processes, e.g. Dask workers): rebuilt from its TOML.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let from_toml = py.get_type::<Robot>().getattr("from_toml")?;
        Ok((
            from_toml,
            (self.inner.to_toml(), self.inner.name().to_string()),
        ))
    }

    /// The CSPA data set of this robot (`cdpr dataset cspa`): poses drawn from a Latin
    /// hypercube over `box` (six `(lo, hi)` ranges, m and rad; default the SPEC box for
    /// tho8), loaded with the tension method's tensions (gravity alone), the TRDA sag of
    /// every cable. A dict: `pose` `(K, 6)`, `sag_correction_m` `(K, m)`, `dropped`
    /// (infeasible draws), `draws`. `shard=(i, n)`: only shard `i` of `n` of the draws
    /// (joined in order, the shards are the whole data set, bit for bit).
    #[pyo3(signature = (samples = 8000, seed = 1, r#box = None, tension = "qpa", tension_ref = None, shard = None))]
    #[allow(clippy::too_many_arguments)]
    fn cspa_dataset<'py>(
        &self,
        py: Python<'py>,
        samples: usize,
        seed: u64,
        r#box: Option<Vec<(f64, f64)>>,
        tension: &str,
        tension_ref: Option<&Bound<'_, PyAny>>,
        shard: Option<(usize, usize)>,
    ) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let method = request::tension_method(tension).map_err(req)?;
        let reference = match tension_ref {
            None => TextOrNumbers::Text("min".into()),
            Some(ob) => TextOrNumbers::extract(ob)?,
        };
        let tension = cdpr::tension::TensionSettings {
            method,
            reference: request::tension_reference(reference.arg(), self.inner.cable_count())
                .map_err(req)?,
        };
        crate::dataset::cspa_dataset(py, &self.inner, samples, seed, r#box, tension, shard)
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
        let tension = request::tension_method(tension).map_err(req)?;
        let reference = match tension_ref {
            None => TextOrNumbers::Text("min".into()),
            Some(ob) => TextOrNumbers::extract(ob)?,
        };
        let wrench = optional_flat(wrench, opt::WRENCH)?;
        let settings = IkOptions {
            tension,
            tension_ref: reference.arg(),
            cable,
            coupling,
            payload_kg,
            wrench: wrench.as_deref().map(Arg::Numbers),
        }
        .settings(&self.inner)
        .map_err(req)?;
        let (flat, _) = crate::arrays::table(&poses, 6, crate::args::POSES)?;
        crate::ik::run(py, &self.inner, settings, flat)
    }

    /// Forward kinematics (`cdpr fk`): the pose for `m` unstrained cable lengths (m), or for
    /// every row of an `(N, m)` array (in parallel, without the GIL).
    ///
    /// `cable="straight"` solves the geometric problem; a sagging model lets the platform
    /// settle in static equilibrium under the cables' end forces and the load (SPEC §3.5).
    /// `guess` is the initial pose (default: a closed-form estimate from the lengths, SPEC
    /// §7.2): `(6,)`, or `(N, 6)` one per row. For `(N, m)` lengths the results gain a
    /// leading `N` axis and a row that cannot be solved (a NaN length, a guess outside the
    /// motion pattern) has status `"error"` and a message instead of raising.
    /// `spread_starts` (no guess, elastic and sagging cables): this many more
    /// starts over the anchors' box and tilts up to ±0.6 rad, for rest poses the default
    /// search does not look for (`cdpr fk --spread-starts`; at most 10,000); one more makes
    /// the status `"ambiguous"`.
    #[pyo3(signature = (lengths, cable = "straight", guess = None, payload_kg = 0.0, wrench = None, spread_starts = 0))]
    #[allow(clippy::too_many_arguments)] // the Python keyword arguments
    fn fk(
        &self,
        py: Python<'_>,
        lengths: FloatsLike<'_>,
        cable: &str,
        guess: Option<FloatsLike<'_>>,
        payload_kg: f64,
        wrench: Option<FloatsLike<'_>>,
        spread_starts: usize,
    ) -> PyResult<FkSolution> {
        let model = request::cable_model(cable).map_err(req)?;
        let wrench = optional_flat(wrench, opt::WRENCH)?;
        let load = request::load(payload_kg, wrench.as_deref().map(Arg::Numbers)).map_err(req)?;
        let settings = cdpr::sag::SagFkSettings {
            spread_starts: request::spread_starts(spread_starts).map_err(req)?,
            ..Default::default()
        };
        crate::fk::run(
            py,
            &self.inner,
            model,
            &load,
            &lengths,
            guess.as_ref(),
            &settings,
        )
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
        let model = request::sag_model(model).map_err(req)?;
        let robot = &self.inner;
        let c = request::robot_cable(robot, cable_index).map_err(req)?;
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

    /// Stiffness, natural frequencies and compliance at `(N, 6)` or `(6,)` poses (`cdpr
    /// stiffness`, SPEC §7.5): the same as `cdpr.stiffness(robot, poses, …)`, in parallel
    /// without the GIL.
    #[pyo3(signature = (poses, tension = "qpa", tension_ref = None, cable = "elastic-catenary",
                        coupling = "coupled", payload_kg = 0.0, wrench = None))]
    #[allow(clippy::too_many_arguments)]
    fn stiffness(
        &self,
        py: Python<'_>,
        poses: FloatsLike<'_>,
        tension: &str,
        tension_ref: Option<&Bound<'_, PyAny>>,
        cable: &str,
        coupling: &str,
        payload_kg: f64,
        wrench: Option<FloatsLike<'_>>,
    ) -> PyResult<crate::stiffness::StiffnessResult> {
        crate::stiffness::stiffness(
            py,
            self,
            poses,
            tension,
            tension_ref,
            cable,
            coupling,
            payload_kg,
            wrench,
        )
    }

    /// Workspace grid (`cdpr workspace`): WCW or WFW over a position grid
    /// `((x0, x1, nx), (y0, y1, ny), (z0, z1, nz))` (m, endpoints included) at a fixed
    /// `orientation` (rad), or over an `orientation_grid` of (rx, ry, rz) ranges at a fixed
    /// `position`. `cable="catenary"|"elastic-catenary"` decides WFW with the coupled sag IK
    /// (`tension`: dsa | qpa, default qpa). Runs in parallel without the GIL.
    ///
    /// `shard=(i, n)` evaluates only shard `i` of `n` of the grid's points (`1 ≤ i ≤ n`, a
    /// contiguous block in grid order, as `cdpr workspace --shard i/n`): its results are bit
    /// for bit those of the same points of the whole grid (`cdpr.dask.workspace` joins them).
    ///
    /// `criterion="stiffness"` with `min_stiffness_n_per_m=K` (and `cable="elastic"`,
    /// `"catenary"` or `"elastic-catenary"`): the smallest translational stiffness ≥ K (SPEC
    /// §7.5; margin: that stiffness minus K, N/m).
    #[pyo3(signature = (criterion = "wfw", grid = None, orientation = None, position = None,
                        orientation_grid = None, cable = "straight", tension = None, method = "hyperplane",
                        margin = None, payload_kg = 0.0, wrench = None, wrench_box = None, shard = None,
                        min_stiffness_n_per_m = None))]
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
        shard: Option<(usize, usize)>,
        min_stiffness_n_per_m: Option<f64>,
    ) -> PyResult<workspace::WorkspaceResult> {
        let args = workspace::Args {
            criterion,
            grid,
            orientation: orientation
                .map(|o| vector(&o, 3, opt::ORIENTATION))
                .transpose()?,
            position: position.map(|p| vector(&p, 3, opt::POSITION)).transpose()?,
            orientation_grid,
            cable,
            tension,
            method,
            margin,
            payload_kg,
            wrench: optional_flat(wrench, opt::WRENCH)?,
            wrench_box: optional_flat(wrench_box, opt::WRENCH_BOX)?,
            min_stiffness_n_per_m,
            shard: crate::args::shard(shard)?,
        };
        workspace::run(py, &self.inner, &args)
    }
}
