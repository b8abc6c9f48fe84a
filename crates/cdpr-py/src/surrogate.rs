//! `cdpr.Surrogate`: an ANFIS sag surrogate file (`cdpr train`, `models/*.json`: ICSPA,
//! icspa-scaled, CSPA) or a plain single-output ANFIS file of the `anfis` crate, evaluated in
//! parallel without the GIL.

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use rayon::prelude::*;

use anfis::Anfis;
use cdpr::surrogate::SagPredictor;

use crate::arrays::{matrix, table, FloatsLike};
use crate::error;

/// ICSPA input columns (`cdpr predict`).
const ICSPA_INPUTS: [&str; 4] = ["chord_m", "vertical_m", "tension_n", "diameter_m"];
/// CSPA input columns: a pose.
const POSE_COLUMNS: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

enum Model {
    Sag(SagPredictor),
    Plain(Box<Anfis>),
}

/// A trained surrogate loaded from its JSON file.
#[pyclass(module = "cdpr", name = "Surrogate", frozen)]
pub struct Surrogate {
    model: Model,
    path: String,
}

impl Surrogate {
    fn n_in(&self) -> usize {
        match &self.model {
            Model::Sag(SagPredictor::Icspa(_)) => ICSPA_INPUTS.len(),
            Model::Sag(SagPredictor::Cspa(_)) => POSE_COLUMNS.len(),
            Model::Plain(a) => a.n_inputs(),
        }
    }

    fn n_out(&self) -> usize {
        match &self.model {
            Model::Sag(SagPredictor::Cspa(m)) => m.cable_count(),
            _ => 1,
        }
    }

    fn scratch(&self) -> anfis::Scratch {
        match &self.model {
            Model::Sag(m) => m.scratch(),
            Model::Plain(a) => a.scratch(),
        }
    }

    /// One row: outputs into `out`, returns the in-domain flag (false for a bad row, whose
    /// outputs are NaN).
    fn row(&self, x: &[f64], s: &mut anfis::Scratch, out: &mut [f64]) -> bool {
        if x.iter().any(|v| !v.is_finite()) {
            out.fill(f64::NAN);
            return false;
        }
        match &self.model {
            Model::Sag(SagPredictor::Icspa(m)) => {
                let p = m.predict(x[0], x[1], x[2], x[3], s);
                out[0] = p.sag_correction_m;
                p.in_domain
            }
            Model::Sag(SagPredictor::Cspa(m)) => {
                let mut pose = [0.0; 6];
                pose.copy_from_slice(x);
                m.predict_into(&pose, s, out)
            }
            Model::Plain(a) => {
                out[0] = a.predict_into(x, s).unwrap_or(f64::NAN);
                a.in_domain(x).unwrap_or(false)
            }
        }
    }

    /// Every row of `x` without the GIL: (outputs row-major, in-domain flags, rows).
    fn run(&self, py: Python<'_>, x: &FloatsLike<'_>) -> PyResult<(Vec<f64>, Vec<bool>, usize)> {
        let (k, m) = (self.n_in(), self.n_out());
        let (flat, n) = table(x, k, crate::args::X)?;
        let (y, inside) = py.detach(|| {
            let mut y = vec![f64::NAN; n * m];
            let mut inside = vec![false; n];
            y.par_chunks_mut(m)
                .zip(inside.par_iter_mut())
                .zip(flat.par_chunks_exact(k))
                .with_min_len(64)
                .for_each_init(
                    || self.scratch(),
                    |s, ((out, dom), row)| *dom = self.row(row, s, out),
                );
            (y, inside)
        });
        Ok((y, inside, n))
    }
}

#[pymethods]
impl Surrogate {
    /// Loads a surrogate file written by `cdpr train` (ICSPA, icspa-scaled or CSPA, e.g.
    /// `models/icspa.json`), or a plain single-output ANFIS JSON file of the `anfis` crate.
    ///
    /// Raises `cdpr.Error` (the CLI's message) if the file cannot be read or is not a model.
    #[staticmethod]
    fn load(path: &str) -> PyResult<Surrogate> {
        let model = match SagPredictor::load(path) {
            Ok(m) => Model::Sag(m),
            Err(e) => match Anfis::load(path) {
                Ok(a) if a.n_inputs() > 0 => Model::Plain(Box::new(a)),
                _ => return Err(error(e.to_string())),
            },
        };
        Ok(Surrogate {
            model,
            path: path.to_string(),
        })
    }

    /// Predicted sag corrections (m; a plain ANFIS file: its output unit) for `X` of shape
    /// `(N, n_inputs)` or `(n_inputs,)`:
    /// ICSPA columns `chord_m, vertical_m, tension_n, diameter_m` (m, m, N, m) → `(N,)`;
    /// CSPA poses `x, y, z, rx, ry, rz` → `(N, m)` (one column per cable).
    /// NaN in rows with a non-finite input. Outside the training domain the value is still
    /// computed (never clamped): see `in_domain`.
    fn predict<'py>(&self, py: Python<'py>, x: FloatsLike<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (y, _, n) = self.run(py, &x)?;
        Ok(match self.n_out() {
            1 => PyArray1::from_vec(py, y).into_any(),
            m => matrix(py, y, n, m).into_any(),
        })
    }

    /// `(N,)` bool: the row lies in the surrogate's training domain (ICSPA: its chord,
    /// slope, tension, diameter and `w·L/τ` box; CSPA: its pose box; plain ANFIS: every input
    /// within its training range).
    fn in_domain<'py>(
        &self,
        py: Python<'py>,
        x: FloatsLike<'py>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let (_, inside, _) = self.run(py, &x)?;
        Ok(PyArray1::from_vec(py, inside))
    }

    /// `icspa`, `icspa-scaled`, `cspa` or `anfis` (a plain ANFIS file).
    #[getter]
    fn kind(&self) -> &'static str {
        match &self.model {
            Model::Sag(m) => m.name(),
            Model::Plain(_) => "anfis",
        }
    }

    /// Number of input columns of `X`.
    #[getter]
    fn n_inputs(&self) -> usize {
        self.n_in()
    }

    /// Number of outputs per row (CSPA: the cable count).
    #[getter]
    fn n_outputs(&self) -> usize {
        self.n_out()
    }

    /// Input column names, in the order of `X`.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        match &self.model {
            Model::Sag(SagPredictor::Icspa(_)) => ICSPA_INPUTS.map(String::from).to_vec(),
            Model::Sag(SagPredictor::Cspa(_)) => POSE_COLUMNS.map(String::from).to_vec(),
            Model::Plain(a) => a.inputs().iter().map(|v| v.name.clone()).collect(),
        }
    }

    /// Plain ANFIS only: `(n_inputs, 2)` training range `[min, max]` of each input (None
    /// for the sag surrogates, whose domain is not a box of their columns).
    #[getter]
    fn input_ranges<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        match &self.model {
            Model::Plain(a) => {
                let v = a.inputs().iter().flat_map(|i| [i.min, i.max]);
                Some(matrix(py, v.collect(), a.n_inputs(), 2))
            }
            Model::Sag(_) => None,
        }
    }

    /// Robot a CSPA model was trained for (None otherwise).
    #[getter]
    fn robot(&self) -> Option<String> {
        match &self.model {
            Model::Sag(SagPredictor::Cspa(m)) => Some(m.robot.clone()),
            _ => None,
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "Surrogate({:?}, kind={}, inputs={:?}, outputs={})",
            self.path,
            self.kind(),
            self.input_names(),
            self.n_out()
        )
    }
}
