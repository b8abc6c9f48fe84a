//! `Robot.calibrate(measurements, …)` (SPEC §7.6): sag-aware calibration from measured
//! poses, returning the calibrated robot and the report (the JSON of `cdpr calibrate
//! --report` as a dict).
//!
//! The method is attached to `Robot` at module initialisation ([`register`]) as a
//! `functools.partialmethod` of the module function `_cdpr.calibrate(robot, …)`, so this
//! file needs nothing from the rest of the bindings but `Robot` itself.

use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use pyo3::types::PyString;

use cdpr::calibration::{
    calibrate as run, CalibrationError, CalibrationSettings, Measurement, ParamGroup,
};
use cdpr::Pose;

use crate::args::req;
use crate::arrays::{table, FloatsLike};
use crate::error;
use crate::robot::Robot;

/// The measurements argument of `Robot.calibrate`.
const MEASUREMENTS: cdpr::request::Opt = cdpr::request::Opt::new("measurements");

/// `params`: `"anchors,length-offsets"` or a sequence of group names.
fn groups(ob: &Bound<'_, PyAny>) -> PyResult<Vec<ParamGroup>> {
    let names: Vec<String> = if ob.cast::<PyString>().is_ok() {
        let s: String = ob.extract()?;
        s.split(',').map(|t| t.trim().to_string()).collect()
    } else {
        ob.extract()?
    };
    names
        .iter()
        .map(|n| {
            n.parse::<ParamGroup>()
                .map_err(|e| error(format!("params: {e}")))
        })
        .collect()
}

/// Calibrates `robot` from `measurements` (see `Robot.calibrate`).
#[pyfunction]
#[pyo3(signature = (robot, measurements, params = None, cable = "elastic-catenary",
    holdout_fraction = 0.0, orientation_weight_m = None, only_cables = None))]
#[allow(clippy::too_many_arguments)]
pub fn calibrate(
    py: Python<'_>,
    robot: &Robot,
    measurements: FloatsLike<'_>,
    params: Option<&Bound<'_, PyAny>>,
    cable: &str,
    holdout_fraction: f64,
    orientation_weight_m: Option<f64>,
    only_cables: Option<Vec<usize>>,
) -> PyResult<(Robot, Py<PyAny>)> {
    let nominal = &robot.inner;
    let m = nominal.cable_count();
    let cols = measurements.shape().get(1).copied().unwrap_or(0);
    let with_payload = cols == m + 7;
    let width = if with_payload { m + 7 } else { m + 6 };
    let (values, n) = table(&measurements, width, MEASUREMENTS)?;
    let mut rows = Vec::with_capacity(n);
    for (j, v) in values.chunks(width).enumerate() {
        let pose = Pose::from_slice(&v[m..m + 6])
            .map_err(|e| error(format!("measurements: row {j}: pose: {e}")))?;
        rows.push(Measurement {
            lengths_m: v[..m].to_vec(),
            pose,
            payload_kg: if with_payload { v[m + 6] } else { 0.0 },
        });
    }
    let settings = CalibrationSettings {
        groups: match params {
            Some(p) => groups(p)?,
            None => ParamGroup::DEFAULT.to_vec(),
        },
        cables: only_cables,
        cable_model: cdpr::request::cable_model(cable).map_err(req)?,
        orientation_weight_m,
        holdout_fraction,
        ..CalibrationSettings::default()
    };
    let cal = py
        .detach(|| run(nominal, &rows, &settings))
        .map_err(|e| match e {
            CalibrationError::Measurement { index, reason } => {
                error(format!("measurements: row {index}: {reason}"))
            }
            e => error(e.to_string()),
        })?;
    let report = py
        .import("json")?
        .call_method1("loads", (cal.report.to_json(),))?
        .unbind();
    Ok((Robot { inner: cal.robot }, report))
}

/// Adds `_cdpr.calibrate` and the method `Robot.calibrate` to the module `m` (after `Robot`).
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let f = wrap_pyfunction!(calibrate, m)?;
    m.add_function(f.clone())?;
    let method = m
        .py()
        .import("functools")?
        .getattr("partialmethod")?
        .call1((f,))?;
    method.setattr("__doc__", DOC)?;
    m.getattr("Robot")?.setattr("calibrate", method)?;
    Ok(())
}

const DOC: &str = "calibrate(measurements, params=None, cable='elastic-catenary', \
holdout_fraction=0.0, orientation_weight_m=None, only_cables=None)

Sag-aware calibration from measured poses (`cdpr calibrate`, SPEC §7.6).

`measurements` is an (N, m+6) or (N, m+7) array laid out like the CSV of `cdpr calibrate`:
the m commanded unstrained lengths l0..l{m-1} (m), the measured pose x, y, z, rx, ry, rz
(m, rad), and optionally the payload (kg). `params` names the parameter groups (a
comma-separated string or a list): anchors, attachments, length-offsets, axial-stiffness,
linear-density (default anchors and length-offsets); `only_cables` restricts them to some
cables. The platform settles where the forward problem with `cable` puts it, the true
unstrained length being l + length_offset_m.

Returns `(calibrated_robot, report)`: a `Robot` with the estimates written in as per-cable
overrides, and the report as a dict (keys `parameters` [name, nominal, value, std],
`rms_residual_m` {before, after}, `holdout`, `rank`, `condition_number`,
`unidentifiable`, …). Raises `cdpr.Error` on malformed input or too few distinct poses.";
