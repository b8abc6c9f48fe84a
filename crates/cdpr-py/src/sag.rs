//! `cdpr.sag` and `Robot.sag`: one sagging cable (`cdpr sag`), vectorised over broadcast
//! NumPy arrays, solved in parallel without the GIL.

use numpy::ndarray::{ArrayViewD, IxDyn};
use numpy::PyUntypedArrayMethods;
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use cdpr::cable::{CableModel, CableSolver};
use cdpr::request::{self, SagCableOptions};

use crate::args::req;
use crate::arrays::{shape_text, shaped, status, statuses_shaped, FloatsLike};
use crate::error;

/// Output columns, in the order of the `cdpr sag` CSV.
const KEYS: [&str; 12] = [
    "H_n",
    "V_n",
    "chord_m",
    "length_m",
    "arc_length_m",
    "sag_correction_m",
    "elongation_m",
    "max_deflection_m",
    "tension_n",
    "tension_anchor_n",
    "horizontal_m",
    "vertical_m",
];

/// The result of `cdpr.sag`: arrays of the broadcast input shape, by attribute or by key
/// (`r.length_m` or `r["length_m"]`; `H_n`, `V_n` and the SPEC §1 per-cable keys, plus
/// `status`, `iterations`, `message`). Values are NaN where the status is not `"ok"`.
#[pyclass(module = "cdpr", name = "SagResult", frozen)]
pub struct SagResult {
    fields: Vec<(&'static str, Py<PyAny>)>,
    /// Cable model name.
    #[pyo3(get)]
    model: &'static str,
    /// Per element: why the status is not ok (None where ok), flattened in C order.
    #[pyo3(get)]
    message: Vec<Option<String>>,
}

#[pymethods]
impl SagResult {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        self.get(py, name).ok_or_else(|| {
            pyo3::exceptions::PyAttributeError::new_err(format!(
                "'SagResult' object has no attribute '{name}'"
            ))
        })
    }

    fn __getitem__(&self, py: Python<'_>, key: &str) -> PyResult<Py<PyAny>> {
        self.get(py, key)
            .ok_or_else(|| PyKeyError::new_err(key.to_string()))
    }

    fn __contains__(&self, key: &str) -> bool {
        self.fields.iter().any(|(k, _)| *k == key)
    }

    /// The array names.
    fn keys(&self) -> Vec<&'static str> {
        self.fields.iter().map(|(k, _)| *k).collect()
    }

    /// A plain dict of the arrays (and `message`, `model`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.fields {
            d.set_item(*k, v.clone_ref(py))?;
        }
        d.set_item("message", self.message.clone())?;
        d.set_item("model", self.model)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "SagResult(model={}, {} cables, keys={:?})",
            self.model,
            self.message.len(),
            self.keys()
        )
    }
}

impl SagResult {
    fn get(&self, py: Python<'_>, key: &str) -> Option<Py<PyAny>> {
        self.fields
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v.clone_ref(py))
    }
}

/// The common shape of NumPy broadcasting, or the message NumPy would give.
fn broadcast_shape(shapes: &[&[usize]]) -> PyResult<Vec<usize>> {
    let nd = shapes.iter().map(|s| s.len()).max().unwrap_or(0);
    let mut out = vec![1usize; nd];
    for s in shapes {
        for (k, &d) in s.iter().rev().enumerate() {
            let o = &mut out[nd - 1 - k];
            if *o == 1 {
                *o = d;
            } else if d != 1 && d != *o {
                let list: Vec<String> = shapes.iter().map(|s| shape_text(s)).collect();
                return Err(error(format!(
                    "sag: shapes {} cannot be broadcast together",
                    list.join(", ")
                )));
            }
        }
    }
    Ok(out)
}

fn flatten(v: &ArrayViewD<'_, f64>, shape: &[usize]) -> Vec<f64> {
    v.broadcast(IxDyn(shape))
        .expect("shape checked")
        .iter()
        .copied()
        .collect()
}

/// How each element's cable parameters are found.
type ParamsFor<'a> = dyn Fn(f64) -> Result<CableSolver, String> + Sync + 'a;

/// Solves broadcast `[horizontal, vertical, tension]` (and `diameter`, handed to `params`).
pub fn sag_table(
    py: Python<'_>,
    model: CableModel,
    inputs: [&FloatsLike<'_>; 3],
    diameter: Option<&FloatsLike<'_>>,
    params: &ParamsFor<'_>,
) -> PyResult<SagResult> {
    let mut shapes: Vec<&[usize]> = inputs.iter().map(|a| a.shape()).collect();
    if let Some(d) = diameter {
        shapes.push(d.shape());
    }
    let shape = broadcast_shape(&shapes)?;
    let views: Vec<ArrayViewD<'_, f64>> = inputs.iter().map(|a| a.as_array()).collect();
    let x = flatten(&views[0], &shape);
    let z = flatten(&views[1], &shape);
    let t = flatten(&views[2], &shape);
    let d = diameter.map(|d| flatten(&d.as_array(), &shape));
    let n = x.len();
    const W: usize = KEYS.len() + 1;
    let (rows, stat, message) = py.detach(|| {
        let mut rows = vec![f64::NAN; n * W];
        let mut stat = vec![status("error"); n];
        let mut message: Vec<Option<String>> = vec![None; n];
        rows.par_chunks_mut(W)
            .zip(stat.par_iter_mut())
            .zip(message.par_iter_mut())
            .enumerate()
            .with_min_len(64)
            .for_each(|(i, ((row, st), msg))| {
                row[10] = x[i];
                row[11] = z[i];
                let solver = match params(d.as_ref().map_or(f64::NAN, |d| d[i])) {
                    Ok(s) => s,
                    Err(e) => {
                        *msg = Some(e);
                        return;
                    }
                };
                let s = solver.solve_tension(x[i], z[i], t[i]);
                row[12] = s.iterations as f64;
                if !s.status.is_converged() {
                    *st = status(s.status.name());
                    *msg = Some(format!("{} model: {}", model.name(), s.status.name()));
                    return;
                }
                *st = status("ok");
                let vals = [
                    s.h_n,
                    s.v_n,
                    s.chord_m,
                    s.length_m,
                    s.arc_length_m,
                    s.sag_correction_m,
                    s.elongation_m,
                    s.max_deflection_m,
                    s.tension_n,
                    s.tension_anchor_n,
                ];
                row[..10].copy_from_slice(&vals);
            });
        (rows, stat, message)
    });
    let mut fields: Vec<(&'static str, Py<PyAny>)> = Vec::with_capacity(W + 1);
    fields.push((
        "status",
        statuses_shaped(py, stat, &shape).into_any().unbind(),
    ));
    for (k, key) in KEYS.iter().enumerate() {
        let col: Vec<f64> = rows.chunks_exact(W).map(|r| r[k]).collect();
        fields.push((key, shaped(py, col, &shape).into_any().unbind()));
    }
    let iters: Vec<f64> = rows.chunks_exact(W).map(|r| r[12]).collect();
    fields.push(("iterations", shaped(py, iters, &shape).into_any().unbind()));
    Ok(SagResult {
        fields,
        model: model.name(),
        message,
    })
}

/// One sagging cable (`cdpr sag`), vectorised: `horizontal_m` (≥ 0, m), `vertical_m` (m,
/// platform end above the anchor; negative: below) and `tension_n` (platform-end tension,
/// N) broadcast together (and with `diameter_m`, m).
///
/// The cable: `diameter_m` with `material` (density and modulus from SPEC §2), or
/// `linear_density_kg_per_m` (with `youngs_modulus_pa` on the nominal area, or
/// `axial_stiffness_n`; none: inextensible), exactly as the command-line flags combine.
/// Returns a `SagResult`; per-element problems are statuses, bad options raise `cdpr.Error`.
#[pyfunction]
#[pyo3(signature = (horizontal_m, vertical_m, tension_n, diameter_m = None, material = "steel",
                    model = "catenary", linear_density_kg_per_m = None, youngs_modulus_pa = None,
                    axial_stiffness_n = None, gravity_m_s2 = 9.81))]
#[allow(clippy::too_many_arguments)]
pub fn sag(
    py: Python<'_>,
    horizontal_m: FloatsLike<'_>,
    vertical_m: FloatsLike<'_>,
    tension_n: FloatsLike<'_>,
    diameter_m: Option<FloatsLike<'_>>,
    material: &str,
    model: &str,
    linear_density_kg_per_m: Option<f64>,
    youngs_modulus_pa: Option<f64>,
    axial_stiffness_n: Option<f64>,
    gravity_m_s2: f64,
) -> PyResult<SagResult> {
    let model = request::sag_model(model).map_err(req)?;
    // A scalar diameter is an option (`diameter_m=`, checked up front); an array is a column
    // (`diameter_m`, checked per element, like rows of `cdpr sag --input`).
    let default_d = numpy::PyArray0::<f64>::from_owned_array(py, numpy::ndarray::arr0(0.005))
        .into_any()
        .extract::<FloatsLike<'_>>()?;
    let d_arr = diameter_m.unwrap_or(default_d);
    let scalar_d = (d_arr.ndim() == 0).then(|| d_arr.as_array().iter().copied().next());
    let cable = SagCableOptions {
        diameter_m: scalar_d.map(|d| d.unwrap_or(f64::NAN)),
        material,
        linear_density_kg_per_m,
        youngs_modulus_pa,
        axial_stiffness_n,
        gravity_m_s2,
    }
    .resolve(scalar_d.is_none())
    .map_err(req)?
    .expect("a diameter is always given");
    let params = move |d: f64| -> Result<CableSolver, String> {
        Ok(CableSolver::new(model, cable.params(d)?))
    };
    sag_table(
        py,
        model,
        [&horizontal_m, &vertical_m, &tension_n],
        Some(&d_arr),
        &params,
    )
}
