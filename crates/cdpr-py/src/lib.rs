//! Python bindings of `cdpr` (`import cdpr`): robots, inverse kinematics with sag, forward
//! kinematics, one-cable sag, ANFIS surrogates and workspace grids, with NumPy arrays in and
//! out. Batch calls release the GIL and run on rayon's thread pool, one solver per thread,
//! results in input order.
//!
//! Build and install with maturin (see `docs/python.md`); the Python-side tests are in
//! `tests/test_cdpr.py` (run by `run_tests.sh`).

mod args;
mod arrays;
mod calibrate;
mod dataset;
mod fk;
mod ik;
mod robot;
mod sag;
mod stiffness;
mod surrogate;
mod workspace;

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    cdpr,
    Error,
    PyValueError,
    "Bad input (unknown option, wrong shape, invalid robot file …). A subclass of ValueError; \
     the reason is the one the `cdpr` command line gives for the same mistake, the option named \
     as the keyword argument (`tension_ref=` for `--tension-ref`)."
);

/// A `cdpr.Error` with `msg`.
pub(crate) fn error(msg: impl Into<String>) -> PyErr {
    Error::new_err(msg.into())
}

/// The names of the built-in robots (`cdpr robots`).
#[pyfunction]
fn robots() -> Vec<&'static str> {
    cdpr::model::builtin_names()
}

/// The compiled part of the `cdpr` package (re-exported by `cdpr/__init__.py`).
#[pymodule]
fn _cdpr(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(robots, m)?)?;
    m.add_function(wrap_pyfunction!(sag::sag, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::icspa_dataset, m)?)?;
    m.add_function(wrap_pyfunction!(dataset::shard_range, m)?)?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<ik::IkSolution>()?;
    m.add_class::<fk::FkSolution>()?;
    m.add_class::<sag::SagResult>()?;
    m.add_class::<surrogate::Surrogate>()?;
    m.add_class::<workspace::WorkspaceResult>()?;
    stiffness::register(m)?;
    calibrate::register(m)?;
    Ok(())
}
