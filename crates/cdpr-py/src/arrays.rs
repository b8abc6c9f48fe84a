//! NumPy conversions shared by the bindings: array-likes in (copied into Rust memory before
//! the GIL is released, so Python threads may mutate their arrays meanwhile), arrays out.

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyArrayLikeDyn, PyFixedUnicode,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;

use cdpr::request::Opt;

use crate::args::bad;

/// Any array-like of numbers, cast to float64 by NumPy.
pub type FloatsLike<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// Width of the status strings (`<U16`): the longest status name fits.
pub const STATUS_WIDTH: usize = 16;

/// A status string array element.
pub type Status = PyFixedUnicode<STATUS_WIDTH>;

/// An input table of shape `(N, k)` or `(k,)` copied row-major; returns `(values, N)`.
pub fn table(a: &FloatsLike<'_>, k: usize, what: Opt) -> PyResult<(Vec<f64>, usize)> {
    let shape = a.shape().to_vec();
    let n = match shape.as_slice() {
        [c] if *c == k => 1,
        [n, c] if *c == k => *n,
        _ => {
            return Err(bad(
                what,
                format!(
                    "expected an array of shape (N, {k}) or ({k},), got shape {}",
                    shape_text(&shape)
                ),
            ))
        }
    };
    Ok((a.as_array().iter().copied().collect(), n))
}

/// A flat vector of exactly `k` numbers (any shape with `k` elements is refused unless 1-D).
pub fn vector(a: &FloatsLike<'_>, k: usize, what: Opt) -> PyResult<Vec<f64>> {
    let shape = a.shape().to_vec();
    if shape.len() != 1 || shape[0] != k {
        return Err(bad(
            what,
            format!(
                "expected {k} numbers (shape ({k},)), got shape {}",
                shape_text(&shape)
            ),
        ));
    }
    Ok(a.as_array().iter().copied().collect())
}

/// `(3, 5)` like Python prints a shape.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [] => "()".into(),
        [a] => format!("({a},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A row-major `(n, m)` float64 array.
pub fn matrix<'py>(py: Python<'py>, v: Vec<f64>, n: usize, m: usize) -> Bound<'py, PyArray2<f64>> {
    numpy::ndarray::Array2::from_shape_vec((n, m), v)
        .expect("n·m values")
        .into_pyarray(py)
}

/// A float64 array of any shape.
pub fn shaped<'py>(py: Python<'py>, v: Vec<f64>, shape: &[usize]) -> Bound<'py, PyArrayDyn<f64>> {
    ArrayD::from_shape_vec(IxDyn(shape), v)
        .expect("shape matches the values")
        .into_pyarray(py)
}

/// A fixed-width unicode element from an ASCII status name.
pub fn status(s: &str) -> Status {
    let mut out = [0u32; STATUS_WIDTH];
    for (d, c) in out.iter_mut().zip(s.chars()) {
        *d = c as u32;
    }
    PyFixedUnicode(out)
}

/// A `(n,)` `<U16` array of statuses.
pub fn statuses<'py>(py: Python<'py>, v: Vec<Status>) -> Bound<'py, PyArray1<Status>> {
    PyArray1::from_vec(py, v)
}

/// A `<U16` array of any shape.
pub fn statuses_shaped<'py>(
    py: Python<'py>,
    v: Vec<Status>,
    shape: &[usize],
) -> Bound<'py, PyArrayDyn<Status>> {
    ArrayD::from_shape_vec(IxDyn(shape), v)
        .expect("shape matches the values")
        .into_pyarray(py)
}
