//! The `accuracy` scenario (SPEC §5): position error of the platform with and without sag
//! compensation, the plant being the platform on elastic-catenary cables (SPEC §3.5). The
//! quasi-static plant isolates the model error; the dynamic plant adds the winch loops and
//! the rigid-body dynamics.

use std::sync::Arc;

use nalgebra::Vector3;

use crate::{Figure, Section, Series, Table};
use cdpr::model::builtin;
use cdpr::simulation::{simulate, Compensation, SimulationMode, SimulationSettings};
use cdpr::statics::Load;
use cdpr::surrogate::SagPredictor;
use cdpr::trajectory::{Path, Sampling, TimedPath, TrajectorySettings};
use cdpr::ModelError;

struct Case {
    robot: &'static str,
    path_name: &'static str,
    path: Path,
}

fn cases() -> Vec<Case> {
    let circle = |c: [f64; 3], r: f64, tilt: f64| Path::Circle {
        center_m: Vector3::from(c),
        radius_m: r,
        tilt_x_deg: tilt,
        orientation_rad: Vector3::zeros(),
    };
    let line = |a: [f64; 3], b: [f64; 3]| Path::Line {
        start_m: Vector3::from(a),
        end_m: Vector3::from(b),
        orientation_rad: Vector3::zeros(),
    };
    vec![
        Case {
            robot: "tho8",
            path_name: "circle Ø 2 m",
            path: circle([0.0, 0.0, 1.0], 1.0, 0.0),
        },
        Case {
            robot: "tho8",
            path_name: "line",
            path: line([-1.0, -0.5, 0.8], [1.0, 0.5, 1.4]),
        },
        Case {
            robot: "large16",
            path_name: "circle Ø 5 m, 5°",
            path: circle([0.0, 0.0, 2.0], 2.5, 5.0),
        },
        Case {
            robot: "large16",
            path_name: "line",
            path: line([-4.0, -2.0, 1.5], [4.0, 2.0, 3.5]),
        },
    ]
}

/// Runs the scenario. `icspa` (if given) adds the ICSPA-compensated commands.
pub(crate) fn accuracy(
    icspa: Option<Arc<SagPredictor>>,
    progress: &mut dyn FnMut(f64),
) -> Result<Section, ModelError> {
    let mut comps: Vec<(String, Compensation, Option<Arc<SagPredictor>>)> = Compensation::ALL
        .iter()
        .map(|c| (c.name().to_string(), *c, None))
        .collect();
    if let Some(m) = &icspa {
        comps.push(("icspa".into(), Compensation::Trda, Some(m.clone())));
    }
    let payloads = [0.0, 50.0];
    let (mut rob, mut path_col, mut pay, mut comp_col, mut mode_col) =
        (vec![], vec![], vec![], vec![], vec![]);
    let (mut max_err, mut rms_err, mut failed) = (vec![], vec![], vec![]);
    let mut rows = Vec::new();
    let mut figure_series = Vec::new();
    let cases = cases();
    let total = (cases.len() * payloads.len() * comps.len() + 2 * 2) as f64;
    let mut done = 0.0;
    for case in &cases {
        let robot = builtin(case.robot).ok_or_else(|| ModelError::UnknownRobot {
            name: case.robot.into(),
            builtins: cdpr::model::builtin_names().join(", "),
        })?;
        let settings = TrajectorySettings {
            sampling: Sampling::Nodes(126),
            ..TrajectorySettings::default()
        };
        let timed = TimedPath::new(&case.path, &settings).map_err(|e| ModelError::Invalid {
            file: "accuracy".into(),
            field: "path".into(),
            reason: e.to_string(),
        })?;
        let nodes = timed
            .sample(settings.sampling)
            .map_err(|e| ModelError::Invalid {
                file: "accuracy".into(),
                field: "path".into(),
                reason: e.to_string(),
            })?;
        // Quasi-static for every compensation and payload; dynamic for none and coupled on the circles.
        let mut runs: Vec<(f64, usize, SimulationMode)> = Vec::new();
        for &p in &payloads {
            for k in 0..comps.len() {
                runs.push((p, k, SimulationMode::QuasiStatic));
            }
        }
        if case.path_name.starts_with("circle") {
            runs.push((0.0, 0, SimulationMode::Dynamic));
            runs.push((0.0, 3, SimulationMode::Dynamic));
        }
        for (payload, k, mode) in runs {
            let (name, comp, sur) = &comps[k];
            let s = SimulationSettings {
                compensation: *comp,
                surrogate: sur.clone().map(|s| s as Arc<dyn cdpr::cable::SagModel>),
                load: Load {
                    payload_kg: payload,
                    wrench: [0.0; 6],
                },
                mode,
                ..SimulationSettings::default()
            };
            let Ok(report) = simulate(&robot, &timed, &nodes, &s) else {
                continue;
            };
            let sm = report.summary;
            let mode_name = if mode == SimulationMode::Dynamic {
                "dynamic"
            } else {
                "quasi-static"
            };
            rob.push(case.robot.to_string());
            path_col.push(case.path_name.to_string());
            pay.push(payload);
            comp_col.push(name.clone());
            mode_col.push(mode_name.to_string());
            max_err.push(sm.max_position_error_m * 1e3);
            rms_err.push(sm.rms_position_error_m * 1e3);
            failed.push(sm.failed_nodes as f64);
            rows.push(format!(
                "| {} | {} | {} | {} | {} | {:.3} | {:.3} | {} |",
                case.robot,
                case.path_name,
                payload,
                mode_name,
                name,
                sm.max_position_error_m * 1e3,
                sm.rms_position_error_m * 1e3,
                sm.failed_nodes
            ));
            if case.robot == "large16"
                && case.path_name.starts_with("circle")
                && payload == 0.0
                && mode == SimulationMode::QuasiStatic
            {
                let x: Vec<f64> = (0..report.nodes.len())
                    .map(|i| 360.0 * i as f64 / report.nodes.len() as f64)
                    .collect();
                let y: Vec<f64> = report
                    .nodes
                    .iter()
                    .map(|n| n.position_error_m * 1e3)
                    .collect();
                figure_series.push(Series::line(name.clone(), x, y));
            }
            done += 1.0;
            progress(done / total);
        }
    }
    let mut table = Table::new("accuracy");
    table.text("robot", rob);
    table.text("path", path_col);
    table.num("payload_kg", pay);
    table.text("plant", mode_col);
    table.text("compensation", comp_col);
    table.num("max_position_error_mm", max_err);
    table.num("rms_position_error_mm", rms_err);
    table.num("failed_nodes", failed);
    // One row per node of the large16 circle (quasi-static, no payload): each compensation's error.
    let mut nodes_table = Table::new("accuracy-large16-circle");
    if let Some(first) = figure_series.first() {
        nodes_table.num("node", (0..first.x.len()).map(|k| k as f64).collect());
        nodes_table.num("position_deg", first.x.clone());
        for s in &figure_series {
            nodes_table.num(format!("position_error_{}_mm", s.label), s.y.clone());
        }
    }
    let text = format!(
        "Commands (cable lengths) from each compensation model, 126-node paths, `qpa` tensions, \
         80 kg platform plus the payload; the plant is the platform on elastic-catenary cables \
         (SPEC §3.5). Quasi-static: at every node the platform settles in static equilibrium \
         (sagging forward kinematics) — the error due to the model alone. Dynamic: rigid-body \
         dynamics, winch position loops with tension feed-forward, 1 ms steps, trapezoidal timing \
         0.5 m/s, 1 m/s². `none` commands chord lengths, `trda` the decoupled inextensible \
         catenary (the thesis), `elastic-trda` the decoupled elastic catenary, `coupled` the \
         coupled elastic catenary, `icspa` the thesis' robot-independent ANFIS predictor in place \
         of TRDA.\n\n\
         | robot | path | payload (kg) | plant | compensation | max error (mm) | RMS error (mm) | failed nodes |\n\
         |---|---|---|---|---|---|---|---|\n{}\n\n\
         A sagging cable paid out to its chord length spans less than its chord, so without \
         compensation the platform is pulled up; elastic stretch lets it down. On `tho8` the two \
         nearly cancel, so inextensible compensation (`trda`, `icspa`) alone does not help and \
         can be worse than none; compensating stretch as well (`elastic-trda`) removes most of \
         the error, and the coupled model removes the model error entirely (quasi-static error \
         at round-off). The thesis reports ±8 mm → ±5 mm on its robot; our uncompensated \
         `large16` (16 m frame) errors are of that order.\n",
        rows.join("\n")
    );
    Ok(Section {
        heatmaps: Vec::new(),
        name: "accuracy".into(),
        title: "Accuracy — position error with and without sag compensation".into(),
        text,
        tables: vec![table, nodes_table],
        figures: vec![Figure {
            name: "accuracy-large16-circle".into(),
            title: "large16 circle, quasi-static plant: position error per compensation".into(),
            x_label: "position on the circle (deg)".into(),
            y_label: "position error (mm)".into(),
            series: figure_series,
        }],
    })
}
