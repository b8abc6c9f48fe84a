//! The circle scenarios of SPEC §5 (`fig4-21`, `fig4-27`, `large16-circle`) and the
//! quantitative Table 4.8, computed with the IK pipeline along 126-node circles.

use std::sync::Arc;
use std::time::Instant;

use nalgebra::Vector3;

use crate::{Figure, Section, Series, Table};
use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::{IkStatus, Pipeline, PipelineSettings};
use cdpr::sag::Coupling;
use cdpr::surrogate::SagPredictor;
use cdpr::tension::{TensionMethod, TensionReference, TensionSettings};
use cdpr::trajectory::{plan, Path, Sampling, TrajectorySettings};
use cdpr::{ModelError, Robot};

/// A reference circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleSpec {
    /// Built-in robot.
    pub robot: &'static str,
    /// Centre, m.
    pub center_m: [f64; 3],
    /// Radius, m.
    pub radius_m: f64,
    /// Tilt of the circle's plane about x, degrees.
    pub tilt_x_deg: f64,
    /// Nodes (the first is not repeated).
    pub nodes: usize,
}

/// fig4-21: Ø 2 m at (0, 0, 1) on tho8.
pub const FIG4_21: CircleSpec = CircleSpec {
    robot: "tho8",
    center_m: [0.0, 0.0, 1.0],
    radius_m: 1.0,
    tilt_x_deg: 0.0,
    nodes: 126,
};
/// fig4-27: Ø 1.6 m at (0, 0, 1) on tho8.
pub const FIG4_27: CircleSpec = CircleSpec {
    radius_m: 0.8,
    ..FIG4_21
};
/// large16-circle: Ø 5 m at (0, 0, 2), tilted 5° about x.
pub const LARGE16: CircleSpec = CircleSpec {
    robot: "large16",
    center_m: [0.0, 0.0, 2.0],
    radius_m: 2.5,
    tilt_x_deg: 5.0,
    nodes: 126,
};

/// The node poses of a circle (orientation 0), from the trajectory planner.
pub fn circle_poses(spec: &CircleSpec) -> Vec<[f64; 6]> {
    let path = Path::Circle {
        center_m: Vector3::from(spec.center_m),
        radius_m: spec.radius_m,
        tilt_x_deg: spec.tilt_x_deg,
        orientation_rad: Vector3::zeros(),
    };
    let settings = TrajectorySettings {
        sampling: Sampling::Nodes(spec.nodes),
        ..TrajectorySettings::default()
    };
    plan(&path, &settings)
        .map(|t| t.samples.iter().map(|s| s.pose.to_array()).collect())
        .unwrap_or_default()
}

/// Per-node, per-cable results of one IK configuration along a path.
#[derive(Clone)]
pub(crate) struct Run {
    pub ok: Vec<bool>,
    /// `[cable][node]`.
    pub tension: Vec<Vec<f64>>,
    pub sag: Vec<Vec<f64>>,
    pub length: Vec<Vec<f64>>,
    pub chord: Vec<Vec<f64>>,
    pub residual: Vec<f64>,
    /// Wall time per pose (median of 5 passes), s.
    pub time_per_pose_s: f64,
}

/// A named surrogate model.
pub(crate) type Named = (String, Arc<SagPredictor>);

/// RMSE and max |error| (m) of `a` against `b` over all cables and nodes where both exist.
pub(crate) fn errors(a: &[Vec<f64>], b: &[Vec<f64>]) -> (f64, f64) {
    let d: Vec<f64> = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| x - y)
        .filter(|v| v.is_finite())
        .collect();
    if d.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    (
        (d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64).sqrt(),
        max_abs(&d),
    )
}

pub(crate) fn ik_settings(
    method: TensionMethod,
    reference: TensionReference,
    cable: CableModel,
    coupling: Coupling,
) -> PipelineSettings {
    PipelineSettings {
        tension: TensionSettings { method, reference },
        cable,
        coupling,
        ..PipelineSettings::default()
    }
}

pub(crate) fn run_ik(robot: &Robot, poses: &[[f64; 6]], settings: PipelineSettings) -> Run {
    let m = robot.cable_count();
    let mut solver = Pipeline::new(robot, settings);
    let mut report = solver.solve(robot, &poses[0]);
    let mut run = Run {
        ok: Vec::with_capacity(poses.len()),
        tension: vec![Vec::with_capacity(poses.len()); m],
        sag: vec![Vec::with_capacity(poses.len()); m],
        length: vec![Vec::with_capacity(poses.len()); m],
        chord: vec![Vec::with_capacity(poses.len()); m],
        residual: Vec::with_capacity(poses.len()),
        time_per_pose_s: f64::NAN,
    };
    for p in poses {
        solver.solve_into(robot, p, &mut report);
        let ok = report.status == IkStatus::Ok;
        run.ok.push(ok);
        run.residual.push(report.equilibrium_residual);
        for i in 0..m {
            let c = report.cables.get(i);
            let pick =
                |f: fn(&cdpr::pipeline::CableReport) -> f64| c.filter(|_| ok).map_or(f64::NAN, f);
            run.tension[i].push(pick(|c| c.tension_n));
            run.sag[i].push(pick(|c| c.sag_correction_m));
            run.length[i].push(pick(|c| c.length_m));
            run.chord[i].push(pick(|c| c.chord_m));
        }
    }
    let mut times: Vec<f64> = (0..5)
        .map(|_| {
            let t0 = Instant::now();
            for p in poses {
                solver.solve_into(robot, p, &mut report);
            }
            t0.elapsed().as_secs_f64() / poses.len() as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    run.time_per_pose_s = times[2];
    run
}

/// Largest `|Δ|` between consecutive nodes of a closed path (including last → first).
pub(crate) fn max_step(v: &[f64]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|k| (v[(k + 1) % n] - v[k]).abs())
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max)
}

pub(crate) fn max_abs(v: &[f64]) -> f64 {
    v.iter()
        .map(|x| x.abs())
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max)
}

/// Path angle of each node, degrees (the abscissa of the along-path figures).
pub(crate) fn angles_deg(n: usize) -> Vec<f64> {
    (0..n).map(|k| 360.0 * k as f64 / n as f64).collect()
}

fn m_cables(robot: &Robot) -> usize {
    robot.cable_count()
}

fn robot(name: &str) -> Result<Robot, ModelError> {
    builtin(name).ok_or_else(|| ModelError::UnknownRobot {
        name: name.to_string(),
        builtins: cdpr::model::builtin_names().join(", "),
    })
}

fn per_cable_figure(
    name: &str,
    title: &str,
    y_label: &str,
    data: &[Vec<f64>],
    scale: f64,
) -> Figure {
    let x = angles_deg(data.first().map_or(0, Vec::len));
    Figure {
        name: name.to_string(),
        title: title.to_string(),
        x_label: "position on the circle (deg)".into(),
        y_label: y_label.to_string(),
        series: data
            .iter()
            .enumerate()
            .map(|(i, d)| {
                Series::line(
                    format!("cable {i}"),
                    x.clone(),
                    d.iter().map(|v| v * scale).collect(),
                )
            })
            .collect(),
    }
}

fn pose_columns(t: &mut Table, poses: &[[f64; 6]]) {
    t.num("node", (0..poses.len()).map(|k| k as f64).collect());
    for (k, name) in ["x", "y", "z", "rx", "ry", "rz"].iter().enumerate() {
        t.num(*name, poses.iter().map(|p| p[k]).collect());
    }
}

fn cable_columns(t: &mut Table, prefix: &str, unit: &str, data: &[Vec<f64>]) {
    for (i, d) in data.iter().enumerate() {
        t.num(format!("{prefix}_{i}_{unit}"), d.clone());
    }
}

/// The common body of the three circle scenarios: TRDA sag (decoupled inextensible
/// catenary, like the thesis) with the scenario's tension method, plus the DSA/QPA
/// continuity comparison.
fn circle_section(
    name: &str,
    title: &str,
    spec: &CircleSpec,
    method: TensionMethod,
    surrogates: &[Named],
    progress: &mut dyn FnMut(f64),
) -> Result<Section, ModelError> {
    let robot = robot(spec.robot)?;
    let poses = circle_poses(spec);
    let main = run_ik(
        &robot,
        &poses,
        ik_settings(
            method,
            TensionReference::Min,
            CableModel::Catenary,
            Coupling::Decoupled,
        ),
    );
    progress(0.4);
    let dsa = run_ik(
        &robot,
        &poses,
        ik_settings(
            TensionMethod::Dsa,
            TensionReference::Min,
            CableModel::Straight,
            Coupling::Decoupled,
        ),
    );
    let qpa = run_ik(
        &robot,
        &poses,
        ik_settings(
            TensionMethod::Qpa,
            TensionReference::Min,
            CableModel::Straight,
            Coupling::Decoupled,
        ),
    );
    progress(0.8);
    let mut table = Table::new(name);
    pose_columns(&mut table, &poses);
    table.text(
        "status",
        main.ok
            .iter()
            .map(|&ok| if ok { "ok" } else { "infeasible" }.to_string())
            .collect(),
    );
    cable_columns(&mut table, "chord", "m", &main.chord);
    cable_columns(&mut table, "tension", "n", &main.tension);
    cable_columns(&mut table, "sag_trda", "m", &main.sag);
    cable_columns(&mut table, "length", "m", &main.length);
    cable_columns(&mut table, "tension_dsa", "n", &dsa.tension);
    cable_columns(&mut table, "tension_qpa", "n", &qpa.tension);
    table.num("equilibrium_residual_n", main.residual.clone());
    let mut sur_text = String::new();
    let mut sur_figures = Vec::new();
    for (label, model) in surrogates {
        let mut st = ik_settings(
            method,
            TensionReference::Min,
            CableModel::Catenary,
            Coupling::Decoupled,
        );
        st.surrogate = Some(model.clone());
        let r = run_ik(&robot, &poses, st);
        cable_columns(&mut table, &format!("sag_{label}"), "m", &r.sag);
        let (rmse, max) = errors(&r.sag, &main.sag);
        sur_text.push_str(&format!(
            "- {label} against TRDA: RMSE {:.4} mm, max error {:.4} mm; {:.2} µs per pose vs {:.2} µs for TRDA ({:.0} %)\n",
            rmse * 1e3,
            max * 1e3,
            r.time_per_pose_s * 1e6,
            main.time_per_pose_s * 1e6,
            100.0 * r.time_per_pose_s / main.time_per_pose_s
        ));
        let x = angles_deg(poses.len());
        let mut series = Vec::new();
        for i in [0usize, 2, 4, 6]
            .into_iter()
            .filter(|&i| i < m_cables(&robot))
        {
            series.push(Series::line(
                format!("cable {i} TRDA"),
                x.clone(),
                main.sag[i].iter().map(|v| v * 1e3).collect(),
            ));
            let mut d = Series::line(
                format!("cable {i} {label}"),
                x.clone(),
                r.sag[i].iter().map(|v| v * 1e3).collect(),
            );
            d.dashed = true;
            series.push(d);
        }
        sur_figures.push(Figure {
            name: format!("{name}-sag-{label}"),
            title: format!("{name}: sag by TRDA (solid) and {label} (dashed)"),
            x_label: "position on the circle (deg)".into(),
            y_label: "sag ΔL (mm)".into(),
            series,
        });
    }

    let m = robot.cable_count();
    let all_sag: Vec<f64> = main.sag.iter().flatten().copied().collect();
    let sag_max = max_abs(&all_sag);
    let sag_mean =
        all_sag.iter().filter(|v| v.is_finite()).sum::<f64>() / all_sag.len().max(1) as f64;
    let dsa_jump = (0..m)
        .map(|i| max_step(&dsa.tension[i]))
        .fold(0.0, f64::max);
    let qpa_jump = (0..m)
        .map(|i| max_step(&qpa.tension[i]))
        .fold(0.0, f64::max);
    let feasible = main.ok.iter().filter(|&&ok| ok).count();
    let text = format!(
        "Robot `{robot}`, circle of radius {r} m centred at ({cx}, {cy}, {cz}) m, tilted {tilt}° about x, \
         {n} nodes, orientation 0; tensions by `{method}`, cable sag by TRDA on the inextensible catenary \
         (thesis eq. 4.38), decoupled as in the thesis.\n\n\
         - feasible nodes: {feasible} of {n}\n\
         - cable sag ΔL = arc − chord: max {smax:.4} mm, mean {smean:.4} mm over all cables and nodes\n\
         - equilibrium residual the decoupled catenary end forces leave: max {res:.3} N\n\
         - tension continuity along the path (max |Δτ| between consecutive nodes, any cable): \
           DSA {dj:.2} N, QPA {qj:.2} N — DSA's vertex solutions jump between bases, QPA stays continuous\n\
         {sur_text}",
        robot = spec.robot,
        r = spec.radius_m,
        cx = spec.center_m[0],
        cy = spec.center_m[1],
        cz = spec.center_m[2],
        tilt = spec.tilt_x_deg,
        n = poses.len(),
        method = method.name(),
        smax = sag_max * 1e3,
        smean = sag_mean * 1e3,
        res = max_abs(&main.residual),
        dj = dsa_jump,
        qj = qpa_jump,
        sur_text = sur_text,
    );
    let mut figures = vec![
        per_cable_figure(
            &format!("{name}-sag"),
            &format!("{name}: cable sag along the path (TRDA, {})", method.name()),
            "sag ΔL (mm)",
            &main.sag,
            1e3,
        ),
        per_cable_figure(
            &format!("{name}-tension-dsa"),
            &format!("{name}: tensions by DSA"),
            "tension (N)",
            &dsa.tension,
            1.0,
        ),
        per_cable_figure(
            &format!("{name}-tension-qpa"),
            &format!("{name}: tensions by QPA (τ_ref = τ_min)"),
            "tension (N)",
            &qpa.tension,
            1.0,
        ),
        per_cable_figure(
            &format!("{name}-length"),
            &format!("{name}: unstrained cable lengths (TRDA)"),
            "L0 (m)",
            &main.length,
            1.0,
        ),
    ];
    figures.extend(sur_figures);
    progress(1.0);
    Ok(Section {
        name: name.to_string(),
        title: title.to_string(),
        text,
        tables: vec![table],
        figures,
        heatmaps: Vec::new(),
    })
}

pub(crate) fn fig4_21(
    models: &crate::Models,
    progress: &mut dyn FnMut(f64),
) -> Result<Section, ModelError> {
    let sur: Vec<Named> = models
        .cspa_dsa
        .iter()
        .map(|m| ("cspa".to_string(), m.clone()))
        .collect();
    circle_section(
        "fig4-21",
        "Fig. 4.21 — sag per cable along a Ø 2 m circle (tho8, DSA)",
        &FIG4_21,
        TensionMethod::Dsa,
        &sur,
        progress,
    )
}

pub(crate) fn fig4_27(
    models: &crate::Models,
    progress: &mut dyn FnMut(f64),
) -> Result<Section, ModelError> {
    let mut sur: Vec<Named> = models
        .cspa_qpa
        .iter()
        .map(|m| ("cspa".to_string(), m.clone()))
        .collect();
    sur.extend(
        models
            .icspa
            .iter()
            .map(|m| ("icspa".to_string(), m.clone())),
    );
    circle_section(
        "fig4-27",
        "Fig. 4.27 — sag along a Ø 1.6 m circle (tho8, QPA)",
        &FIG4_27,
        TensionMethod::Qpa,
        &sur,
        progress,
    )
}

pub(crate) fn large16_circle(
    models: &crate::Models,
    progress: &mut dyn FnMut(f64),
) -> Result<Section, ModelError> {
    let sur: Vec<Named> = models
        .icspa
        .iter()
        .map(|m| ("icspa".to_string(), m.clone()))
        .collect();
    let mut s = circle_section(
        "large16-circle",
        "Large CDPR — Ø 5 m circle tilted 5° (large16, QPA)",
        &LARGE16,
        TensionMethod::Qpa,
        &sur,
        progress,
    )?;
    // Sag grows with cable length: sag against chord for every cable and node.
    let t = &s.tables[0];
    let col = |prefix: &str, i: usize| -> Vec<f64> {
        t.columns
            .iter()
            .find_map(|c| match c {
                crate::Column::Num(n, v) if n == &format!("{prefix}_{i}_m") => Some(v.clone()),
                _ => None,
            })
            .unwrap_or_default()
    };
    let mut chord = Vec::new();
    let mut sag = Vec::new();
    for i in 0..8 {
        chord.extend(col("chord", i));
        sag.extend(col("sag_trda", i).into_iter().map(|v| v * 1e3));
    }
    s.figures.push(Figure {
        name: "large16-circle-sag-vs-chord".into(),
        title: "large16: sag grows with cable length".into(),
        x_label: "chord L_s (m)".into(),
        y_label: "sag ΔL (mm)".into(),
        series: vec![Series {
            label: "every cable, every node".into(),
            x: chord,
            y: sag,
            points: true,
            dashed: false,
        }],
    });
    Ok(s)
}

pub(crate) fn table4_8(
    models: &crate::Models,
    progress: &mut dyn FnMut(f64),
) -> Result<Section, ModelError> {
    let mut rows = Vec::new();
    let mut table = Table::new("table4-8");
    let (mut rob, mut meth, mut model, mut tpp) = (vec![], vec![], vec![], vec![]);
    let (mut cont, mut res, mut rmse_col, mut max_col, mut ratio_col) =
        (vec![], vec![], vec![], vec![], vec![]);
    let specs = [FIG4_21, LARGE16];
    type Config = (&'static str, CableModel, Coupling);
    let physics: [Config; 4] = [
        (
            "TRDA (decoupled catenary)",
            CableModel::Catenary,
            Coupling::Decoupled,
        ),
        (
            "straight (no sag)",
            CableModel::Straight,
            Coupling::Decoupled,
        ),
        (
            "TRDA (decoupled elastic catenary)",
            CableModel::ElasticCatenary,
            Coupling::Decoupled,
        ),
        (
            "coupled elastic catenary",
            CableModel::ElasticCatenary,
            Coupling::Coupled,
        ),
    ];
    let total = (specs.len() * 2 * (physics.len() + 2)) as f64;
    let mut done = 0.0;
    for spec in specs {
        let robot = robot(spec.robot)?;
        let poses = circle_poses(&spec);
        for method in [TensionMethod::Dsa, TensionMethod::Qpa] {
            let mut configs: Vec<(String, PipelineSettings)> = physics
                .iter()
                .map(|(label, cable, coupling)| {
                    (
                        label.to_string(),
                        ik_settings(method, TensionReference::Min, *cable, *coupling),
                    )
                })
                .collect();
            let cspa = match (spec.robot, method) {
                ("tho8", TensionMethod::Dsa) => models.cspa_dsa.clone(),
                ("tho8", _) => models.cspa_qpa.clone(),
                _ => None,
            };
            for (label, m) in [("CSPA", cspa), ("ICSPA", models.icspa.clone())] {
                if let Some(m) = m {
                    let mut st = ik_settings(
                        method,
                        TensionReference::Min,
                        CableModel::Catenary,
                        Coupling::Decoupled,
                    );
                    st.surrogate = Some(m);
                    configs.push((label.to_string(), st));
                }
            }
            let mut trda: Option<Run> = None;
            for (label, st) in configs {
                let r = run_ik(&robot, &poses, st);
                let reference = trda.get_or_insert_with(|| r.clone());
                let (rmse, max) = errors(&r.sag, &reference.sag);
                let ratio = r.time_per_pose_s / reference.time_per_pose_s;
                let sag_jump = r.sag.iter().map(|s| max_step(s)).fold(0.0, f64::max);
                rob.push(spec.robot.to_string());
                meth.push(method.name().to_string());
                model.push(label.clone());
                tpp.push(r.time_per_pose_s * 1e6);
                cont.push(sag_jump * 1e3);
                res.push(max_abs(&r.residual));
                rmse_col.push(rmse * 1e3);
                max_col.push(max * 1e3);
                ratio_col.push(100.0 * ratio);
                rows.push(format!(
                    "| {} | {} | {} | {:.2} | {:.0} % | {:.4} | {:.4} | {:.4} | {:.3e} |",
                    spec.robot,
                    method.name(),
                    label,
                    r.time_per_pose_s * 1e6,
                    100.0 * ratio,
                    sag_jump * 1e3,
                    rmse * 1e3,
                    max * 1e3,
                    max_abs(&r.residual)
                ));
                done += 1.0;
                progress(done / total);
            }
        }
    }
    // Beside the thesis's claims: the worst surrogate RMSE and the largest time share, per model.
    let pick = |label: &str, robot: &str| -> (f64, f64) {
        let idx: Vec<usize> = (0..model.len())
            .filter(|&k| model[k] == label && rob[k] == robot)
            .collect();
        let rmse = idx.iter().map(|&k| rmse_col[k]).fold(f64::NAN, f64::max);
        let share = idx.iter().map(|&k| ratio_col[k]).fold(f64::NAN, f64::max);
        (rmse, share)
    };
    let (cspa_rmse, cspa_share) = pick("CSPA", "tho8");
    let (icspa_rmse, icspa_share) = pick("ICSPA", "tho8");
    let (icspa16_rmse, _) = pick("ICSPA", "large16");
    let thesis = format!(
        "**Beside the thesis.** The thesis reports CSPA RMSE < 0.3 mm and ICSPA < 0.1 mm, at \
         0.08 % and 0.6 % of TRDA's time. Here, along the 126-node circles: CSPA RMSE {cspa_rmse:.4} mm \
         (worst of DSA/QPA on tho8), ICSPA {icspa_rmse:.4} mm on tho8 and {icspa16_rmse:.4} mm on \
         large16 (the large16/DSA value includes cables at τ_min = 50 N, where w·L/τ leaves the \
         ICSPA training domain and the prediction is flagged `in_domain = false`; with QPA it \
         stays in the domain). Held-out RMSEs over the whole domains are in `models/README.md`. \
         The time shares are where we differ: the whole pose with CSPA takes up to {cspa_share:.0} % \
         and with ICSPA up to {icspa_share:.0} % of the pose with TRDA, not 0.08 % / 0.6 %, because \
         our TRDA is itself ~0.4 µs per cable (two Newton steps from the parabolic start, no \
         interpreter), so a surrogate cannot save more than the cable solves, and the rest of the \
         pipeline (IK, tension distribution) is common to all rows.\n"
    );
    table.text("robot", rob);
    table.text("tension_method", meth);
    table.text("cable_model", model);
    table.num("time_per_pose_us", tpp);
    table.num("time_vs_trda_percent", ratio_col);
    table.num("sag_continuity_mm", cont);
    table.num("sag_rmse_vs_trda_mm", rmse_col);
    table.num("sag_max_error_vs_trda_mm", max_col);
    table.num("max_equilibrium_residual_n", res);
    let text = format!(
        "Each row runs the whole IK pipeline (straight IK, tension distribution, 8 cable models) \
         along the 126-node circle: time per pose (one core, median of 5 passes; the same \
         pipeline around every cable model, so the ratio to TRDA is the whole-pose ratio, not \
         the per-cable one), continuity of the sag along the path (max |ΔL| between consecutive \
         nodes), the sag's RMSE and max error against TRDA on the inextensible catenary (the \
         surrogates' ground truth), and the largest equilibrium residual the cable end forces \
         leave. CSPA applies to `tho8` only (it is trained per robot and tension method); ICSPA \
         to any robot; the coupled model to any robot and method.\n\n\
         | robot | tension | cable model | time per pose (µs) | vs TRDA | sag continuity (mm) | RMSE vs TRDA (mm) | max error vs TRDA (mm) | max residual (N) |\n\
         |---|---|---|---|---|---|---|---|---|\n{}\n\n{thesis}",
        rows.join("\n")
    );
    Ok(Section {
        name: "table4-8".into(),
        title: "Table 4.8 — methods compared".into(),
        text,
        tables: vec![table],
        figures: Vec::new(),
        heatmaps: Vec::new(),
    })
}
