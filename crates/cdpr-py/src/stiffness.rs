//! `cdpr.stiffness(robot, poses, …)`: the `cdpr stiffness` pipeline ([`StiffnessSolver`],
//! SPEC §7.5) over a table of poses, in parallel without the GIL.

use numpy::{PyArray1, PyArray2, PyArrayDyn};
use pyo3::prelude::*;
use rayon::prelude::*;

use cdpr::request::{self, opt, Arg, IkOptions, StiffnessOptions};
use cdpr::stiffness::{StiffnessReport, StiffnessSettings, StiffnessSolver, StiffnessStatus};
use cdpr::Robot;

use crate::args::{optional_flat, req, TextOrNumbers};
use crate::arrays::{matrix, shaped, status, statuses, FloatsLike, Status};

/// Stiffness, natural frequencies and compliance of `N` poses (`cdpr stiffness`).
///
/// `n` is the robot's motion-pattern dimension (rows x, y, z, rx, ry, rz of the pattern),
/// `m` its cable count. Arrays are NaN in the rows whose status is not `"ok"` (except
/// `length_m` and `equilibrium_residual`, kept whenever the inverse kinematics ran).
#[pyclass(module = "cdpr", name = "StiffnessResult", frozen)]
pub struct StiffnessResult {
    /// `(N,)` str: `"ok"`, `"infeasible"`, `"unstable"`, `"rigid"` or `"error"`.
    #[pyo3(get)]
    status: Py<PyArray1<Status>>,
    /// `(N,)` list of str or None: why the status is not ok.
    #[pyo3(get)]
    message: Vec<Option<String>>,
    /// `(N, 6)` the poses as given (m, rad).
    #[pyo3(get)]
    pose: Py<PyArray2<f64>>,
    /// `(N, n, n)` tangent stiffness `K = −∂(w_cables + w_load)/∂x` at fixed unstrained
    /// lengths (rotations: small angles about the base axes): N/m, N/rad, N, N·m/rad.
    #[pyo3(get)]
    stiffness_matrix: Py<PyArrayDyn<f64>>,
    /// `(N, m)` the unstrained lengths held fixed, m.
    #[pyo3(get)]
    length_m: Py<PyArray2<f64>>,
    /// `(N, n)` natural frequencies, Hz, ascending (negative: an unstable direction).
    #[pyo3(get)]
    natural_frequencies_hz: Py<PyArray2<f64>>,
    /// `(N,)` smallest translational stiffness along any direction, N/m.
    #[pyo3(get)]
    min_translational_stiffness_n_per_m: Py<PyArray1<f64>>,
    /// `(N,)` `‖K − Kᵀ‖_F / ‖K‖_F`.
    #[pyo3(get)]
    asymmetry: Py<PyArray1<f64>>,
    /// `(N,)` equilibrium residual the inverse kinematics leaves at the pose, N.
    #[pyo3(get)]
    equilibrium_residual: Py<PyArray1<f64>>,
    /// `(N, n)` `δx = K⁻¹ δw` for `wrench` (m, rad); None without `wrench`.
    #[pyo3(get)]
    compliance_displacement: Option<Py<PyArray2<f64>>>,
    /// Tension method name.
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
impl StiffnessResult {
    /// Number of poses.
    fn __len__(&self) -> usize {
        self.rows
    }

    fn __repr__(&self) -> String {
        format!(
            "StiffnessResult({} poses, {} ok, tension {}, cable {}, {})",
            self.rows, self.ok_count, self.tension_method, self.cable_model, self.coupling
        )
    }
}

/// Stiffness of the platform at `(N, 6)` or `(6,)` poses (`cdpr stiffness`, SPEC §7.5).
///
/// The unstrained lengths held fixed are those the inverse kinematics computes at each pose
/// with `tension`, `cable`, `coupling` and `payload_kg`; `wrench` (fx, fy, fz, mx, my, mz; N,
/// N·m) is the small extra wrench whose displacement `K⁻¹ δw` is returned, not part of that
/// load. `cable="straight"` is refused (rigid). Same defaults as the command line.
#[pyfunction]
#[pyo3(signature = (robot, poses, tension = "qpa", tension_ref = None, cable = "elastic-catenary",
                    coupling = "coupled", payload_kg = 0.0, wrench = None))]
#[allow(clippy::too_many_arguments)]
pub fn stiffness(
    py: Python<'_>,
    robot: &crate::robot::Robot,
    poses: FloatsLike<'_>,
    tension: &str,
    tension_ref: Option<&Bound<'_, PyAny>>,
    cable: &str,
    coupling: &str,
    payload_kg: f64,
    wrench: Option<FloatsLike<'_>>,
) -> PyResult<StiffnessResult> {
    let robot = &robot.inner;
    let tension = request::tension_method(tension).map_err(req)?;
    let reference = match tension_ref {
        None => TextOrNumbers::Text("min".into()),
        Some(ob) => TextOrNumbers::extract(ob)?,
    };
    let wrench = optional_flat(wrench, opt::WRENCH)?;
    let settings = StiffnessOptions {
        ik: IkOptions {
            tension,
            tension_ref: reference.arg(),
            cable,
            coupling,
            payload_kg,
            wrench: wrench.as_deref().map(Arg::Numbers),
        },
    }
    .settings(robot)
    .map_err(req)?;
    let (flat, n_poses) = crate::arrays::table(&poses, 6, crate::args::POSES)?;
    let reports = py.detach(|| solve_all(robot, &settings, &flat));
    let (n, m) = (robot.dof(), robot.cable_count());
    let mut k = Vec::with_capacity(n_poses * n * n);
    let mut lengths = Vec::with_capacity(n_poses * m);
    let mut freq = Vec::with_capacity(n_poses * n);
    let mut comp = Vec::with_capacity(n_poses * n);
    let (mut kmin, mut asym, mut resid) = (vec![], vec![], vec![]);
    let mut status_names = Vec::with_capacity(n_poses);
    let mut message = Vec::with_capacity(n_poses);
    let mut ok_count = 0;
    for r in &reports {
        let ok = r.status == StiffnessStatus::Ok;
        ok_count += ok as usize;
        let get = |v: &[f64], i: usize| {
            if ok {
                v.get(i).copied().unwrap_or(f64::NAN)
            } else {
                f64::NAN
            }
        };
        for i in 0..n {
            for j in 0..n {
                k.push(if ok {
                    r.stiffness_matrix[i][j]
                } else {
                    f64::NAN
                });
            }
            freq.push(get(&r.natural_frequencies_hz, i));
            comp.push(get(r.compliance_displacement.as_deref().unwrap_or(&[]), i));
        }
        lengths.extend((0..m).map(|i| r.length_m.get(i).copied().unwrap_or(f64::NAN)));
        kmin.push(if ok {
            r.min_translational_stiffness_n_per_m
        } else {
            f64::NAN
        });
        asym.push(if ok { r.asymmetry } else { f64::NAN });
        resid.push(r.equilibrium_residual);
        status_names.push(status(r.status.name()));
        message.push(r.message.clone());
    }
    let p = &settings.pipeline;
    Ok(StiffnessResult {
        status: statuses(py, status_names).unbind(),
        message,
        pose: matrix(py, flat, n_poses, 6).unbind(),
        stiffness_matrix: shaped(py, k, &[n_poses, n, n]).unbind(),
        length_m: matrix(py, lengths, n_poses, m).unbind(),
        natural_frequencies_hz: matrix(py, freq, n_poses, n).unbind(),
        min_translational_stiffness_n_per_m: PyArray1::from_vec(py, kmin).unbind(),
        asymmetry: PyArray1::from_vec(py, asym).unbind(),
        equilibrium_residual: PyArray1::from_vec(py, resid).unbind(),
        compliance_displacement: settings
            .wrench
            .map(|_| matrix(py, comp, n_poses, n).unbind()),
        tension_method: p.tension.method.name(),
        cable_model: p.cable_name(),
        coupling: p.effective_coupling().name(),
        rows: n_poses,
        ok_count,
    })
}

/// Consecutive poses per solver (a solver costs about a pose to build); fixed blocks keep the
/// results independent of the thread count.
const BLOCK: usize = 64;

fn solve_all(robot: &Robot, settings: &StiffnessSettings, poses: &[f64]) -> Vec<StiffnessReport> {
    poses
        .par_chunks(6 * BLOCK)
        .flat_map_iter(|block| {
            let mut solver = StiffnessSolver::new(robot, settings.clone());
            block
                .chunks_exact(6)
                .map(|p| solver.solve(robot, p))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Adds `stiffness` and `StiffnessResult` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(stiffness, m)?)?;
    m.add_class::<StiffnessResult>()
}
