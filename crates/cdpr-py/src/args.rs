//! Python arguments → the library's request parser ([`cdpr::request`]): the same checks and
//! reasons as the `cdpr` command line, with the options named as the Python keyword
//! arguments (`tension_ref=` where the CLI says `--tension-ref`).

use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use pyo3::types::PyString;

use cdpr::request::{opt, Frontend, Opt, RequestError};
use cdpr::shard::Shard;

use crate::arrays::{shape_text, FloatsLike};
use crate::error;

/// The poses argument of `Robot.ik` (and the pose-taking calls).
pub const POSES: Opt = Opt::new("poses");
/// The input table of `Surrogate.predict` / `Surrogate.in_domain`.
pub const X: Opt = Opt::new("x");

/// A request error as a `cdpr.Error`, worded for Python.
pub fn req(e: RequestError) -> PyErr {
    error(e.message(Frontend::Python))
}

/// A bad argument `option`: `"{option}: {reason}"`, worded for Python.
pub fn bad(option: Opt, reason: impl Into<String>) -> PyErr {
    req(RequestError::new(option, reason))
}

/// A value that is text (`"min"`, `"1,2,3"`) or numbers (a sequence or an array).
pub enum TextOrNumbers {
    /// A str.
    Text(String),
    /// Numbers, flattened.
    Numbers(Vec<f64>),
}

impl TextOrNumbers {
    /// Reads a str or an array-like of numbers.
    pub fn extract(ob: &Bound<'_, PyAny>) -> PyResult<TextOrNumbers> {
        if ob.cast::<PyString>().is_ok() {
            return Ok(TextOrNumbers::Text(ob.extract()?));
        }
        let v: FloatsLike<'_> = ob.extract()?;
        Ok(TextOrNumbers::Numbers(
            v.as_array().iter().copied().collect(),
        ))
    }

    /// As a request argument.
    pub fn arg(&self) -> cdpr::request::Arg<'_> {
        match self {
            TextOrNumbers::Text(s) => cdpr::request::Arg::Text(s),
            TextOrNumbers::Numbers(v) => cdpr::request::Arg::Numbers(v),
        }
    }
}

/// The numbers of a one-dimensional array-like argument (a scalar counts as one number).
pub fn flat(v: &FloatsLike<'_>, option: Opt) -> PyResult<Vec<f64>> {
    if v.shape().len() > 1 {
        return Err(bad(
            option,
            format!(
                "expected a sequence of numbers, got shape {}",
                shape_text(v.shape())
            ),
        ));
    }
    Ok(v.as_array().iter().copied().collect())
}

/// An optional one-dimensional argument (`wrench`, `guess`, `wrench_box`).
pub fn optional_flat(v: Option<FloatsLike<'_>>, option: Opt) -> PyResult<Option<Vec<f64>>> {
    v.map(|v| flat(&v, option)).transpose()
}

/// `shard=(i, n)`: shard `i` of `n` (`1 ≤ i ≤ n`, as `--shard i/n`).
pub fn shard(v: Option<(usize, usize)>) -> PyResult<Option<Shard>> {
    v.map(|(i, n)| {
        Shard::new(i, n).ok_or_else(|| {
            bad(
                opt::SHARD,
                format!("expected (i, n) with 1 ≤ i ≤ n, got ({i}, {n})"),
            )
        })
    })
    .transpose()
}
