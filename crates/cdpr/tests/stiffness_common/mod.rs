//! Shared helpers of the stiffness tests: settings, robot variants, the equilibrium residual
//! evaluated directly (each cable solved for its fixed `L0`), and its central differences.

#![allow(dead_code)]

use cdpr::cable::cable_solvers;
use cdpr::cable::{CableModel, CablePlane};
use cdpr::pipeline::{IkStatus, PipelineSettings};
use cdpr::sag::{CoupledSettings, Coupling};
use cdpr::statics::{external_wrench, Load};
use cdpr::stiffness::{StiffnessReport, StiffnessSettings, StiffnessSolver};
use cdpr::tension::TensionSettings;
use cdpr::{Pose, Robot};
use nalgebra::{DMatrix, Matrix6, Rotation3, Vector3, Vector6};

/// Stiffness settings: QPA (τ_ref = τ_min), `cable`, `coupling`, `load`, no δw.
pub fn settings(cable: CableModel, coupling: Coupling, load: Load) -> StiffnessSettings {
    StiffnessSettings {
        pipeline: PipelineSettings {
            tension: TensionSettings::default(),
            cable,
            coupling,
            coupled: CoupledSettings::default(),
            load,
            warm_start: false,
            surrogate: None,
        },
        wrench: None,
    }
}

/// What the stiffness tests need from one pose.
pub struct Case {
    /// The report.
    pub report: StiffnessReport,
    /// The lengths held fixed.
    pub lengths: Vec<f64>,
    /// The smallest cable tension, N.
    pub min_tension_n: f64,
    /// The smallest sag correction, m.
    pub min_sag_m: f64,
}

/// The report at `pose` (`None` unless both the IK and `K` succeed).
pub fn solve(robot: &Robot, s: &StiffnessSettings, pose: &Pose) -> Option<Case> {
    let mut solver = StiffnessSolver::new(robot, s.clone());
    let report = solver.solve(robot, &pose.to_array());
    let ik = solver.ik_report();
    if ik.status != IkStatus::Ok || report.stiffness_matrix.is_empty() {
        return None;
    }
    let min = |f: fn(&cdpr::pipeline::CableReport) -> f64| {
        ik.cables.iter().map(f).fold(f64::INFINITY, f64::min)
    };
    Some(Case {
        lengths: report.length_m.clone(),
        min_tension_n: min(|c| c.tension_n),
        min_sag_m: min(|c| c.sag_correction_m),
        report,
    })
}

/// The finite-difference step for a case: `1e-7` m (rad), or a hundredth of the smallest
/// sag correction for an inextensible catenary (a taut one cannot be stretched further than
/// its sag: beyond it the cable has no solution).
pub fn fd_step(model: CableModel, case: &Case) -> f64 {
    if model == CableModel::Catenary {
        (1e-2 * case.min_sag_m).min(1e-7)
    } else {
        1e-7
    }
}

/// The report's `K` as an `n × n` matrix.
pub fn k_matrix(r: &StiffnessReport) -> DMatrix<f64> {
    let n = r.stiffness_matrix.len();
    DMatrix::from_fn(n, n, |i, j| r.stiffness_matrix[i][j])
}

/// A robot from `robot`'s TOML with `edit` applied to the parsed table.
pub fn variant(robot: &Robot, edit: impl FnOnce(&mut toml::Table)) -> Robot {
    let mut t: toml::Table = toml::from_str(&robot.to_toml()).expect("model TOML");
    edit(&mut t);
    Robot::from_toml(&toml::to_string(&t).unwrap(), "variant.toml").expect("valid variant")
}

/// Sets `[cable] key = value` and removes per-cable overrides of `key`.
pub fn set_cable(t: &mut toml::Table, key: &str, value: f64) {
    let cable = t
        .entry("cable")
        .or_insert_with(|| toml::Value::Table(Default::default()))
        .as_table_mut()
        .unwrap();
    cable.insert(key.into(), toml::Value::Float(value));
    if let Some(list) = t.get_mut("cables").and_then(|c| c.as_array_mut()) {
        for c in list {
            if let Some(c) = c.as_table_mut() {
                c.remove(key);
            }
        }
    }
}

/// Sets `[platform] com_m`.
pub fn set_com(t: &mut toml::Table, com: [f64; 3]) {
    let p = t.get_mut("platform").unwrap().as_table_mut().unwrap();
    p.insert(
        "com_m".into(),
        toml::Value::Array(com.iter().map(|&v| toml::Value::Float(v)).collect()),
    );
}

/// `R(x) = Σ [f_i ; (R b_i) × f_i] + w` (all six rows) at position `r` and rotation `rot`,
/// each cable solved for its own `lengths[i]` at its platform point.
pub fn residual(
    robot: &Robot,
    model: CableModel,
    lengths: &[f64],
    load: &Load,
    r: &Vector3<f64>,
    rot: &Rotation3<f64>,
) -> Vector6<f64> {
    let solvers = cable_solvers(robot, model);
    let mut total = external_wrench(robot, rot, load);
    for (i, c) in robot.cables().iter().enumerate() {
        let rb = rot * c.attachment_m;
        let plane = CablePlane::new(&c.anchor_m, &(r + rb), robot.gravity_m_s2()).unwrap();
        let sol = solvers[i].solve_length(plane.x_m, plane.z_m, lengths[i]);
        let f = match sol.status {
            cdpr::cable::CableStatus::Converged => plane.force_on_platform(sol.h_n, sol.v_n),
            cdpr::cable::CableStatus::Slack => Vector3::zeros(),
            s => panic!("cable {i}: {}", s.name()),
        };
        let m = rb.cross(&f);
        for k in 0..3 {
            total[k] += f[k];
            total[k + 3] += m[k];
        }
    }
    total
}

/// `−∂R/∂x` by central differences with Richardson extrapolation (steps `h` and `h/2`, m and
/// rad; rotations `exp([h e_j]×) R`: error O(h⁴), which matters for inextensible catenaries,
/// whose force grows like τ³ with the stretch: plain central differences converge as h² from
/// 4e-5 at h = 1e-6), the pattern's rows and columns.
pub fn fd_stiffness(
    robot: &Robot,
    model: CableModel,
    lengths: &[f64],
    load: &Load,
    pose: &Pose,
    h: f64,
) -> DMatrix<f64> {
    let (r0, rot0) = (pose.position_m, pose.rotation());
    let mut full = Matrix6::zeros();
    for j in 0..6 {
        let eval = |s: f64| {
            let mut r = r0;
            let mut rot = rot0;
            if j < 3 {
                r[j] += s;
            } else {
                let mut axis = Vector3::zeros();
                axis[j - 3] = s;
                rot = Rotation3::from_scaled_axis(axis) * rot0;
            }
            residual(robot, model, lengths, load, &r, &rot)
        };
        let central = |h: f64| -(eval(h) - eval(-h)) / (2.0 * h);
        let col = (central(0.5 * h) * 4.0 - central(h)) / 3.0;
        full.set_column(j, &col);
    }
    let rows = robot.motion().rows();
    DMatrix::from_fn(rows.len(), rows.len(), |a, b| full[(rows[a], rows[b])])
}

/// `‖a − b‖_F / ‖b‖_F`.
pub fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm()
}
