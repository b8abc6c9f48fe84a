//! The `stiffness` scenario (SPEC §7.5, issue 17 item 3): the platform's stiffness and lowest
//! natural frequency over an x–y slice of tho8 and large16, with straight elastic cables vs
//! sagging (coupled elastic-catenary) cables, and the static deflection under the thesis's
//! load (800 N on the platform, winches locked) — linear `K⁻¹ δw` over the slice, and the
//! exact sagging forward problem at the slice's centre to show where the linear answer
//! holds.

use crate::{Figure, HeatMap, Section, Series, Table};
use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::pipeline::PipelineSettings;
use cdpr::sag::stiffness::pose_increment;
use cdpr::sag::{sagging_fk, Coupling, SagFkSettings};
use cdpr::statics::Load;
use cdpr::stiffness::{StiffnessReport, StiffnessSettings, StiffnessSolver, StiffnessStatus};
use cdpr::{ModelError, Pose};

/// The thesis's carried load (summary §5: "the carrying load is 800N"), N, downwards.
pub const THESIS_LOAD_N: f64 = 800.0;

/// One robot's slice: x, y ∈ [−h, h] at height `z`, orientation 0.
struct Slice {
    robot: &'static str,
    half_extent_m: f64,
    points: usize,
    z_m: f64,
}

const SLICES: [Slice; 2] = [
    Slice {
        robot: "tho8",
        half_extent_m: 1.5,
        points: 13,
        z_m: 1.0,
    },
    Slice {
        robot: "large16",
        half_extent_m: 6.0,
        points: 13,
        z_m: 2.0,
    },
];

const MODELS: [(CableModel, &str); 2] = [
    (CableModel::Elastic, "straight elastic"),
    (
        CableModel::ElasticCatenary,
        "sagging (elastic catenary, coupled)",
    ),
];

fn settings(model: CableModel) -> StiffnessSettings {
    StiffnessSettings {
        pipeline: PipelineSettings {
            cable: model,
            coupling: Coupling::Coupled,
            ..PipelineSettings::default()
        },
        wrench: Some([0.0, 0.0, -THESIS_LOAD_N, 0.0, 0.0, 0.0]),
    }
}

/// What the table keeps of one report.
struct Point {
    /// Exact δz under the load (sagging forward problem), mm.
    exact_dz_mm: f64,
    k_min: f64,
    f1: f64,
    k_zz: f64,
    dz_mm: f64,
    dnorm_mm: f64,
    ok: bool,
}

fn point(r: &StiffnessReport) -> Point {
    let ok = r.status == StiffnessStatus::Ok;
    let nan = f64::NAN;
    let dx = r.compliance_displacement.as_deref().filter(|_| ok);
    Point {
        exact_dz_mm: f64::NAN,
        k_min: if ok {
            r.min_translational_stiffness_n_per_m
        } else {
            nan
        },
        f1: r
            .natural_frequencies_hz
            .first()
            .copied()
            .filter(|_| ok)
            .unwrap_or(nan),
        k_zz: r
            .stiffness_matrix
            .get(2)
            .map(|row| row[2])
            .filter(|_| ok)
            .unwrap_or(nan),
        dz_mm: dx.map_or(nan, |d| d[2] * 1e3),
        dnorm_mm: dx.map_or(nan, |d| {
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() * 1e3
        }),
        ok,
    }
}

fn median(v: &[f64]) -> f64 {
    let mut v: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn min(v: &[f64]) -> f64 {
    v.iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::NAN, f64::min)
}

fn max(v: &[f64]) -> f64 {
    v.iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::NAN, f64::max)
}

/// The exact deflection of `O_p` along z (mm) under the thesis's load at `pose`, winches
/// locked at `lengths` (the IK's): the sagging forward problem under gravity + 800 N minus the
/// one under gravity alone. NaN if either solve fails.
fn exact_deflection_mm(
    robot: &cdpr::Robot,
    model: CableModel,
    lengths: &[f64],
    pose: &Pose,
) -> f64 {
    let fk = |load: &Load| {
        sagging_fk(
            robot,
            model,
            lengths,
            load,
            Some(pose),
            &SagFkSettings::default(),
        )
        .ok()
        .filter(|s| s.status == cdpr::kinematics::FkStatus::Converged)
        .map(|s| pose_increment(pose, &s.pose)[2])
    };
    let loaded = Load {
        payload_kg: 0.0,
        wrench: [0.0, 0.0, -THESIS_LOAD_N, 0.0, 0.0, 0.0],
    };
    match (fk(&Load::default()), fk(&loaded)) {
        (Some(a), Some(b)) => (b - a) * 1e3,
        _ => f64::NAN,
    }
}

/// Runs the scenario.
pub(crate) fn stiffness(progress: &mut dyn FnMut(f64)) -> Result<Section, ModelError> {
    let mut table = Table::new("stiffness");
    let (mut rob, mut model_col, mut xs, mut ys, mut zs, mut status) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let (mut kmin_col, mut f1_col, mut kzz_col, mut dz_col, mut dn_col, mut exact_col) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut heatmaps = Vec::new();
    let mut figures = Vec::new();
    let mut text = format!(
        "Tangent stiffness `K = −∂(w_cables + w_load)/∂x` at the unstrained lengths the inverse \
         kinematics commands (QPA, τ_ref = τ_min, gravity alone), winches locked; natural \
         frequencies from `K φ = ω² M φ` with the platform's mass matrix; deflection of `O_p` \
         under the thesis's load ({THESIS_LOAD_N} N downwards on the platform) by `K⁻¹ δw`. \
         Straight elastic cables (`EA/L0` along the chord, `τ/L` across) against sagging \
         elastic-catenary cables (each catenary's exact tangent flexibility, coupled sag IK, so \
         the platform is in equilibrium at the pose). `k_min` is the smallest translational \
         stiffness along any direction (a force at `O_p`, the platform free to rotate).\n\n\
         The exact deflection comes from the sagging forward problem at the same lengths under \
         gravity + {THESIS_LOAD_N} N minus gravity alone.\n\n\
         | robot | slice | cables | poses ok | k_min median (N/m) | k_min lowest (N/m) | \
         lowest frequency median / lowest (Hz) | δz linear median / largest (mm) | \
         δz exact median / largest (mm) | linear / exact median / largest |\n\
         |---|---|---|---|---|---|---|---|---|---|\n"
    );
    let total = (SLICES.len() * MODELS.len()) as f64;
    let mut done = 0.0;
    let mut ratio_lines = String::new();
    for slice in &SLICES {
        let robot = builtin(slice.robot).ok_or_else(|| ModelError::UnknownRobot {
            name: slice.robot.into(),
            builtins: cdpr::model::builtin_names().join(", "),
        })?;
        let n = slice.points;
        let h = slice.half_extent_m;
        let axis: Vec<f64> = (0..n)
            .map(|i| -h + 2.0 * h * i as f64 / (n - 1) as f64)
            .collect();
        let mut per_model: Vec<Vec<Point>> = Vec::new();
        for (model, label) in MODELS {
            let mut solver = StiffnessSolver::new(&robot, settings(model));
            let mut pts = Vec::with_capacity(n * n);
            for &y in &axis {
                for &x in &axis {
                    let pose = [x, y, slice.z_m, 0.0, 0.0, 0.0];
                    let r = solver.solve(&robot, &pose);
                    let mut p = point(&r);
                    if p.ok {
                        let pose = Pose::from_slice(&pose).expect("finite");
                        p.exact_dz_mm = exact_deflection_mm(&robot, model, &r.length_m, &pose);
                    }
                    exact_col.push(p.exact_dz_mm);
                    rob.push(slice.robot.to_string());
                    model_col.push(model.name().to_string());
                    xs.push(x);
                    ys.push(y);
                    zs.push(slice.z_m);
                    status.push(r.status.name().to_string());
                    kmin_col.push(p.k_min);
                    f1_col.push(p.f1);
                    kzz_col.push(p.k_zz);
                    dz_col.push(p.dz_mm);
                    dn_col.push(p.dnorm_mm);
                    pts.push(p);
                }
            }
            let k: Vec<f64> = pts.iter().map(|p| p.k_min).collect();
            let f: Vec<f64> = pts.iter().map(|p| p.f1).collect();
            let dz: Vec<f64> = pts.iter().map(|p| p.dz_mm.abs()).collect();
            let exact: Vec<f64> = pts.iter().map(|p| p.exact_dz_mm.abs()).collect();
            let over: Vec<f64> = pts.iter().map(|p| p.dz_mm / p.exact_dz_mm).collect();
            text.push_str(&format!(
                "| {} | z = {} m, x, y ∈ [−{h}, {h}] m | {label} | {} / {} | {:.4e} | {:.4e} | {:.2} / {:.2} | {:.3} / {:.3} | {:.3} / {:.3} | {:.3} / {:.3} |\n",
                slice.robot,
                slice.z_m,
                pts.iter().filter(|p| p.ok).count(),
                pts.len(),
                median(&k),
                min(&k),
                median(&f),
                min(&f),
                median(&dz),
                max(&dz),
                median(&exact),
                max(&exact),
                median(&over),
                max(&over),
            ));
            heatmaps.push(HeatMap {
                name: format!("stiffness-{}-{}", slice.robot, model.name()),
                title: format!(
                    "{}: smallest translational stiffness, {label}, z = {} m",
                    slice.robot, slice.z_m
                ),
                x_label: "x (m)".into(),
                y_label: "y (m)".into(),
                z_label: "k_min (N/m)".into(),
                x: axis.clone(),
                y: axis.clone(),
                z: k,
            });
            per_model.push(pts);
            done += 1.0;
            progress(done / total);
        }
        // Sag against straight elastic, point by point.
        let ratios: Vec<f64> = per_model[1]
            .iter()
            .zip(&per_model[0])
            .map(|(s, e)| s.k_min / e.k_min)
            .collect();
        let f_ratios: Vec<f64> = per_model[1]
            .iter()
            .zip(&per_model[0])
            .map(|(s, e)| s.f1 / e.f1)
            .collect();
        ratio_lines.push_str(&format!(
            "- {}: sagging / straight elastic `k_min` median {:.3}, lowest {:.3}, highest {:.3}; \
             lowest frequency median ratio {:.3} (lowest {:.3}).\n",
            slice.robot,
            median(&ratios),
            min(&ratios),
            max(&ratios),
            median(&f_ratios),
            min(&f_ratios),
        ));
        heatmaps.push(HeatMap {
            name: format!("stiffness-{}-ratio", slice.robot),
            title: format!(
                "{}: k_min sagging / straight elastic, z = {} m",
                slice.robot, slice.z_m
            ),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            z_label: "ratio".into(),
            x: axis.clone(),
            y: axis.clone(),
            z: ratios,
        });
        // Along y = 0: k_min and the lowest frequency of both models.
        let row = n / 2;
        let along = |pts: &[Point], f: fn(&Point) -> f64| -> Vec<f64> {
            (0..n).map(|i| f(&pts[row * n + i])).collect()
        };
        let mut series_k = Vec::new();
        let mut series_f = Vec::new();
        for ((_, label), pts) in MODELS.iter().zip(&per_model) {
            series_k.push(Series::line(*label, axis.clone(), along(pts, |p| p.k_min)));
            series_f.push(Series::line(*label, axis.clone(), along(pts, |p| p.f1)));
        }
        figures.push(Figure {
            name: format!("stiffness-{}-line", slice.robot),
            title: format!(
                "{}: smallest translational stiffness along y = 0, z = {} m",
                slice.robot, slice.z_m
            ),
            x_label: "x (m)".into(),
            y_label: "k_min (N/m)".into(),
            series: series_k,
        });
        figures.push(Figure {
            name: format!("stiffness-{}-frequency", slice.robot),
            title: format!(
                "{}: lowest natural frequency along y = 0, z = {} m",
                slice.robot, slice.z_m
            ),
            x_label: "x (m)".into(),
            y_label: "frequency (Hz)".into(),
            series: series_f,
        });
    }
    text.push('\n');
    text.push_str(&ratio_lines);
    text.push_str(&format!(
        "\nUnder {THESIS_LOAD_N} N the straight elastic robots deflect linearly (the two \
         columns agree), while sagging cables stiffen as the load raises their tensions (sag \
         falls as 1/τ²): the exact deflection is smaller than `K⁻¹ δw`, which is the \
         small-load stiffness.\n"
    ));
    table.text("robot", rob);
    table.text("cable_model", model_col);
    table.num("x", xs);
    table.num("y", ys);
    table.num("z", zs);
    table.text("status", status);
    table.num("min_translational_stiffness_n_per_m", kmin_col);
    table.num("lowest_frequency_hz", f1_col);
    table.num("k_zz_n_per_m", kzz_col);
    table.num("deflection_z_800n_mm", dz_col);
    table.num("deflection_norm_800n_mm", dn_col);
    table.num("exact_deflection_z_800n_mm", exact_col);
    Ok(Section {
        name: "stiffness".into(),
        title: "Stiffness and natural frequencies: straight elastic vs sagging cables".into(),
        text,
        tables: vec![table],
        figures,
        heatmaps,
    })
}
