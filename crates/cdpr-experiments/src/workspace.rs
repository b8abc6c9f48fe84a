//! The `workspace` scenario of SPEC §5: the wrench-feasible workspace (gravity alone) of tho8
//! and large16 on z-slices, with straight vs sagging (coupled elastic catenary) cables and DSA
//! vs QPA resolving the redundancy.
//!
//! Five evaluations per robot on the same grid: the exact straight-cable WFW (hyperplane
//! shifting, tension-distance margin), the per-pose tension method on the straight `A`
//! (`straight_dsa`, `straight_qpa`: a cross-check, they must agree with the exact one), and
//! the coupled sag model ([`cdpr::workspace::sagging`]) with each method (`sag_dsa`,
//! `sag_qpa`). Then, per z-slice, the boundary along `y = 0` (x > 0) by bisection for the
//! exact straight WFW and the sagging DSA/QPA ones: sag moves it by millimetres to
//! centimetres, far below the grid step, so the grid tables rarely show a changed point while
//! the boundary table measures the shift.

use std::time::Instant;

use crate::{Figure, Section, Series, Table};
use cdpr::cable::CableModel;
use cdpr::model::builtin;
use cdpr::tension::{TensionMethod, TensionSettings};
use cdpr::workspace::{
    evaluate_grid, CableChoice, Criterion, GridAxis, PointResult, SaggingCables, WfwMargin,
    WorkspaceEvaluator, WorkspaceGrid, WorkspaceSettings, WrenchSet,
};
use cdpr::{ModelError, Pose, Robot};

/// Bisection steps of the boundary search along `y = 0` (2⁻³⁰ of the wall distance: µm).
const BISECTION_STEPS: usize = 30;

/// One robot's grid of the scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceSpec {
    /// Built-in robot.
    pub robot: &'static str,
    /// Half-extent of the square x–y grid, m (x, y ∈ [−h, h]).
    pub half_extent_m: f64,
    /// Points per x and y axis.
    pub xy_points: usize,
    /// The z-slices, m: from, to, count.
    pub z: (f64, f64, usize),
}

/// tho8: x, y ∈ [−2.4, 2.4] m (step 0.2 m), z = 0.5 … 3.5 m in 5 slices.
pub const THO8_WORKSPACE: WorkspaceSpec = WorkspaceSpec {
    robot: "tho8",
    half_extent_m: 2.4,
    xy_points: 25,
    z: (0.5, 3.5, 5),
};

/// large16: x, y ∈ [−7.5, 7.5] m (step 0.625 m), z = 1 … 7 m in 5 slices.
pub const LARGE16_WORKSPACE: WorkspaceSpec = WorkspaceSpec {
    robot: "large16",
    half_extent_m: 7.5,
    xy_points: 25,
    z: (1.0, 7.0, 5),
};

impl WorkspaceSpec {
    /// The grid (orientation 0).
    pub fn grid(&self) -> WorkspaceGrid {
        let h = self.half_extent_m;
        WorkspaceGrid::positions(
            GridAxis::new(-h, h, self.xy_points),
            GridAxis::new(-h, h, self.xy_points),
            GridAxis::new(self.z.0, self.z.1, self.z.2),
            [0.0; 3],
        )
    }
}

/// The four variants' names, in table order.
const VARIANTS: [&str; 4] = ["straight_dsa", "straight_qpa", "sag_dsa", "sag_qpa"];

fn variant_settings(k: usize) -> WorkspaceSettings {
    let model = if k < 2 {
        CableModel::Straight
    } else {
        CableModel::ElasticCatenary
    };
    let method = if k % 2 == 0 {
        TensionMethod::Dsa
    } else {
        TensionMethod::Qpa
    };
    WorkspaceSettings {
        criterion: Criterion::Wfw(WrenchSet::default()),
        cable: CableChoice::Sagging(SaggingCables {
            model,
            tension: TensionSettings {
                method,
                ..TensionSettings::default()
            },
            ..SaggingCables::default()
        }),
        ..WorkspaceSettings::default()
    }
}

/// One robot's results.
struct RobotRun {
    spec: WorkspaceSpec,
    grid: WorkspaceGrid,
    exact: Vec<PointResult>,
    variants: [Vec<PointResult>; 4],
    /// Seconds: exact, then the four variants.
    seconds: [f64; 5],
    /// Per z-slice: the WFW boundary along `y = 0`, `x > 0` (m) for exact straight, sag DSA,
    /// sag QPA (NaN when the centre is infeasible).
    boundary: Vec<[f64; 3]>,
}

/// The last feasible `x` on the ray `(x, 0, z)`, `0 ≤ x ≤ wall`, by bisection (assumes one
/// crossing; NaN when `x = 0` is infeasible, `wall` when everything is feasible).
fn boundary_x(robot: &Robot, e: &mut WorkspaceEvaluator, z: f64, wall: f64) -> f64 {
    let mut ok = |x: f64| {
        Pose::from_slice(&[x, 0.0, z, 0.0, 0.0, 0.0])
            .map(|p| e.evaluate(robot, &p).feasible)
            .unwrap_or(false)
    };
    if !ok(0.0) {
        return f64::NAN;
    }
    if ok(wall) {
        return wall;
    }
    let (mut lo, mut hi) = (0.0, wall);
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

fn feasible(r: &[PointResult]) -> usize {
    r.iter().filter(|p| p.feasible).count()
}

fn differ(a: &[PointResult], b: &[PointResult]) -> (usize, usize) {
    let only_a = a.iter().zip(b).filter(|(x, y)| x.feasible && !y.feasible);
    let only_b = a.iter().zip(b).filter(|(x, y)| !x.feasible && y.feasible);
    (only_a.count(), only_b.count())
}

fn run_robot(
    spec: WorkspaceSpec,
    progress: &mut dyn FnMut(f64),
    (base, share): (f64, f64),
) -> Result<RobotRun, ModelError> {
    let robot: Robot = builtin(spec.robot).ok_or_else(|| ModelError::UnknownRobot {
        name: spec.robot.to_string(),
        builtins: cdpr::model::builtin_names().join(", "),
    })?;
    let grid = spec.grid();
    let eval = |settings: &WorkspaceSettings| -> (Vec<PointResult>, f64) {
        let t0 = Instant::now();
        // the built-in robots and these grids are valid: an error here is a bug
        let r = evaluate_grid(&robot, settings, &grid, &|_| {}).expect("valid scenario grid");
        (r, t0.elapsed().as_secs_f64())
    };
    let mut seconds = [0.0; 5];
    let (exact, t) = eval(&straight_exact_settings());
    seconds[0] = t;
    let mut variants: [Vec<PointResult>; 4] = Default::default();
    for (k, v) in variants.iter_mut().enumerate() {
        let (r, t) = eval(&variant_settings(k));
        *v = r;
        seconds[k + 1] = t;
        progress(base + share * (k + 1) as f64 / 5.0);
    }
    let wall = robot
        .cables()
        .iter()
        .map(|c| c.anchor_m.x.abs())
        .fold(0.0, f64::max);
    let mut evaluators = [
        straight_exact_settings(),
        variant_settings(2),
        variant_settings(3),
    ]
    .map(|s| WorkspaceEvaluator::new(&robot, s).expect("valid scenario settings"));
    let boundary = (0..grid.axes[2].count)
        .map(|k| {
            let z = grid.axes[2].value(k);
            let mut b = [0.0; 3];
            for (v, e) in b.iter_mut().zip(&mut evaluators) {
                *v = boundary_x(&robot, e, z, wall);
            }
            b
        })
        .collect();
    progress(base + share);
    Ok(RobotRun {
        spec,
        grid,
        exact,
        variants,
        seconds,
        boundary,
    })
}

fn straight_exact_settings() -> WorkspaceSettings {
    WorkspaceSettings {
        wfw_margin: WfwMargin::TensionDistance,
        ..WorkspaceSettings::default()
    }
}

/// The boundary along `y = 0` against z.
fn boundary_figure(run: &RobotRun) -> Figure {
    let z_axis = run.grid.axes[2];
    let zs: Vec<f64> = (0..z_axis.count).map(|k| z_axis.value(k)).collect();
    let labels = ["straight (exact)", "sag DSA", "sag QPA"];
    Figure {
        name: format!("workspace-{}-boundary", run.spec.robot),
        title: format!(
            "{}: WFW boundary along y = 0, sag − straight",
            run.spec.robot
        ),
        x_label: "z (m)".into(),
        y_label: "boundary shift x_sag − x_straight (mm)".into(),
        series: (1..3)
            .map(|k| {
                Series::line(
                    labels[k],
                    zs.clone(),
                    run.boundary.iter().map(|b| 1e3 * (b[k] - b[0])).collect(),
                )
            })
            .collect(),
    }
}

fn tf(r: &[PointResult]) -> Vec<String> {
    r.iter().map(|p| p.feasible.to_string()).collect()
}

fn margins(r: &[PointResult]) -> Vec<f64> {
    r.iter()
        .map(|p| if p.feasible { p.margin } else { f64::NAN })
        .collect()
}

fn pct(k: usize, n: usize) -> f64 {
    100.0 * k as f64 / n.max(1) as f64
}

/// The middle z-slice: points feasible with both cable models, only straight, only sagging
/// (QPA).
fn slice_figure(run: &RobotRun) -> Figure {
    let z_axis = run.grid.axes[2];
    let mid = z_axis.count / 2;
    let z = z_axis.value(mid);
    let (mut both, mut only_straight, mut only_sag) =
        ((vec![], vec![]), (vec![], vec![]), (vec![], vec![]));
    for (i, (s, g)) in run.variants[1].iter().zip(&run.variants[3]).enumerate() {
        let p = run.grid.point(i);
        if p[2] != z {
            continue;
        }
        let target = match (s.feasible, g.feasible) {
            (true, true) => &mut both,
            (true, false) => &mut only_straight,
            (false, true) => &mut only_sag,
            (false, false) => continue,
        };
        target.0.push(p[0]);
        target.1.push(p[1]);
    }
    let scatter = |label: &str, (x, y): (Vec<f64>, Vec<f64>)| Series {
        label: label.to_string(),
        x,
        y,
        points: true,
        dashed: false,
    };
    Figure {
        name: format!("workspace-{}-slice", run.spec.robot),
        title: format!(
            "{}: WFW at z = {z} m, straight vs sagging cables (QPA)",
            run.spec.robot
        ),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        series: vec![
            scatter("feasible with both", both),
            scatter("only straight", only_straight),
            scatter("only sagging (elastic catenary)", only_sag),
        ],
    }
}

/// Feasible fraction per z-slice for the four variants.
fn fraction_figure(run: &RobotRun) -> Figure {
    let z_axis = run.grid.axes[2];
    let zs: Vec<f64> = (0..z_axis.count).map(|k| z_axis.value(k)).collect();
    let series = VARIANTS
        .iter()
        .zip(&run.variants)
        .map(|(name, r)| {
            let y = zs
                .iter()
                .map(|&z| {
                    let (mut n, mut f) = (0usize, 0usize);
                    for (i, p) in r.iter().enumerate() {
                        if run.grid.point(i)[2] == z {
                            n += 1;
                            f += usize::from(p.feasible);
                        }
                    }
                    pct(f, n)
                })
                .collect();
            Series {
                dashed: name.ends_with("dsa"),
                ..Series::line(name.replace('_', " "), zs.clone(), y)
            }
        })
        .collect();
    Figure {
        name: format!("workspace-{}-fraction", run.spec.robot),
        title: format!("{}: feasible fraction per z-slice", run.spec.robot),
        x_label: "z (m)".into(),
        y_label: "feasible points of the slice (%)".into(),
        series,
    }
}

pub(crate) fn workspace(progress: &mut dyn FnMut(f64)) -> Result<Section, ModelError> {
    let specs = [THO8_WORKSPACE, LARGE16_WORKSPACE];
    let mut runs = Vec::new();
    for (k, spec) in specs.into_iter().enumerate() {
        let share = 1.0 / specs.len() as f64;
        runs.push(run_robot(spec, progress, (k as f64 * share, share))?);
    }
    let mut table = Table::new("workspace");
    let (mut robot, mut cols) = (Vec::new(), [vec![], vec![], vec![]]);
    let mut flags: [Vec<String>; 5] = Default::default();
    let mut margin_cols: [Vec<f64>; 3] = Default::default();
    let mut text = String::from(
        "Wrench-feasible workspace under gravity alone (platform 80 kg, no payload), orientation \
         0, on x–y grids at five heights. A point is feasible with sagging cables iff the coupled \
         elastic-catenary sag IK `A_cat(τ) τ + w = 0` converges with tensions within the bounds \
         for the method (DSA: min Σ τ; QPA: min ½‖τ − τ_min‖²); with straight cables the same \
         methods run on the straight `A`, and the exact hyperplane-shifting test checks them. \
         Margins: `margin_straight_n` is the straight tension distance (the largest shrink of \
         the bounds that stays feasible), `slack_*_n` the distance of the method's own solution \
         to the bounds (0 for DSA, whose vertex solutions have m − n cables at a bound).\n\n\
         | robot | points | exact straight | straight DSA | straight QPA | sag DSA | sag QPA | \
         straight→sag changes (DSA) | straight→sag changes (QPA) | DSA↔QPA changes (sag) | time exact / sag DSA / sag QPA (s) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for run in &runs {
        let n = run.exact.len();
        for i in 0..n {
            let p = run.grid.point(i);
            robot.push(run.spec.robot.to_string());
            for (c, v) in cols.iter_mut().zip(p) {
                c.push(v);
            }
        }
        flags[0].extend(tf(&run.exact));
        for k in 0..4 {
            flags[k + 1].extend(tf(&run.variants[k]));
        }
        margin_cols[0].extend(margins(&run.exact));
        margin_cols[1].extend(margins(&run.variants[1]));
        margin_cols[2].extend(margins(&run.variants[3]));
        let f: Vec<usize> = run.variants.iter().map(|r| feasible(r)).collect();
        let d_dsa = differ(&run.variants[0], &run.variants[2]);
        let d_qpa = differ(&run.variants[1], &run.variants[3]);
        let d_method = differ(&run.variants[2], &run.variants[3]);
        text.push_str(&format!(
            "| {} | {n} | {:.1} % | {:.1} % | {:.1} % | {:.1} % | {:.1} % | {} ({} only straight, {} only sag) | {} ({} only straight, {} only sag) | {} | {:.2} / {:.2} / {:.2} |\n",
            run.spec.robot,
            pct(feasible(&run.exact), n),
            pct(f[0], n),
            pct(f[1], n),
            pct(f[2], n),
            pct(f[3], n),
            d_dsa.0 + d_dsa.1,
            d_dsa.0,
            d_dsa.1,
            d_qpa.0 + d_qpa.1,
            d_qpa.0,
            d_qpa.1,
            d_method.0 + d_method.1,
            run.seconds[0],
            run.seconds[3],
            run.seconds[4],
        ));
    }
    text.push('\n');
    for run in &runs {
        let (a, b) = differ(&run.exact, &run.variants[1]);
        let (c, d) = differ(&run.variants[0], &run.variants[1]);
        let h = run.spec.half_extent_m;
        // how deep inside the straight workspace the changed points lie
        let deepest = |k: usize| {
            run.exact
                .iter()
                .zip(&run.variants[k])
                .filter(|(e, s)| e.feasible != s.feasible)
                .map(|(e, _)| e.margin)
                .fold(f64::NAN, f64::max)
        };
        let show = |v: f64| {
            if v.is_nan() {
                "–".to_string()
            } else {
                format!("{v:.1} N")
            }
        };
        text.push_str(&format!(
            "- {}: grid x, y ∈ [−{h}, {h}] m ({} × {}), z = {} … {} m ({} slices); straight \
             cables: exact vs QPA differ at {} points, DSA vs QPA at {}; largest straight \
             tension distance of a point that changes with sag: DSA {}, QPA {}\n",
            run.spec.robot,
            run.spec.xy_points,
            run.spec.xy_points,
            run.spec.z.0,
            run.spec.z.1,
            run.spec.z.2,
            a + b,
            c + d,
            show(deepest(2)),
            show(deepest(3)),
        ));
    }
    text.push_str(
        "\nThe boundary itself, found by bisection along `y = 0` towards the wall (x > 0, to \
         µm), moves by (x_sag − x_straight):\n\n| robot | z (m) | straight x (m) | sag DSA − \
         straight (mm) | sag QPA − straight (mm) |\n|---|---|---|---|---|\n",
    );
    for run in &runs {
        for (k, b) in run.boundary.iter().enumerate() {
            text.push_str(&format!(
                "| {} | {} | {:.4} | {:+.2} | {:+.2} |\n",
                run.spec.robot,
                run.grid.axes[2].value(k),
                b[0],
                1e3 * (b[1] - b[0]),
                1e3 * (b[2] - b[0]),
            ));
        }
    }
    let changes: usize = runs
        .iter()
        .map(|r| {
            let (a, b) = differ(&r.variants[1], &r.variants[3]);
            let (c, d) = differ(&r.variants[0], &r.variants[2]);
            a + b + c + d
        })
        .sum();
    text.push_str(&format!(
        "\nStraight→sag changes summed over both robots and both methods: {changes}. Physically, \
         sag moves the boundary by millimetres to centimetres (table above), so a grid sees \
         only the few points in that band; `cdpr workspace ROBOT --criterion wfw --cable \
         elastic-catenary --grid …` resolves it on a finer grid and prints the changed points. \
         A changed point deep inside the straight workspace (a large straight tension distance \
         above) is a point where the method's coupled fixed point is not reached from either \
         start — seen with DSA, whose vertex solutions jump and drop long cables to τ_min — not \
         a physical boundary when the other method's coupled solution exists there.\n",
    ));
    table.text("robot", robot);
    let [x, y, z] = cols;
    table.num("x", x);
    table.num("y", y);
    table.num("z", z);
    table.text("feasible_straight_exact", std::mem::take(&mut flags[0]));
    for (k, name) in VARIANTS.iter().enumerate() {
        table.text(
            format!("feasible_{name}"),
            std::mem::take(&mut flags[k + 1]),
        );
    }
    let [m0, m1, m2] = margin_cols;
    table.num("margin_straight_n", m0);
    table.num("slack_straight_qpa_n", m1);
    table.num("slack_sag_qpa_n", m2);
    let mut figures = Vec::new();
    for run in &runs {
        figures.push(slice_figure(run));
        figures.push(fraction_figure(run));
        figures.push(boundary_figure(run));
    }
    progress(1.0);
    Ok(Section {
        name: "workspace".into(),
        title: "Workspace — straight vs sagging cables, DSA vs QPA (tho8, large16)".into(),
        text,
        tables: vec![table],
        figures,
        heatmaps: Vec::new(),
    })
}
