//! The `sensitivity` scenario's outputs: the tidy CSV, the figures and the report text.

use crate::sensitivity::{measure_all, settings, tension_methods, Factor, Level, Metrics, Setting};
use crate::{Figure, HeatMap, Section, Series, Table};
use cdpr::simulation::Compensation;
use cdpr::ModelError;

/// A quantity of the tidy table: name, unit, value (already in the unit).
type Quantity = (String, &'static str, f64);

fn quantities(m: &Metrics) -> Vec<Quantity> {
    let mut q = vec![
        ("sag_max".to_string(), "mm", m.sag_max_m * 1e3),
        ("sag_rms".to_string(), "mm", m.sag_rms_m * 1e3),
        ("elongation_max".to_string(), "mm", m.elongation_max_m * 1e3),
    ];
    for (k, c) in Compensation::ALL.iter().enumerate() {
        q.push((
            format!("error_max_{}", c.name()),
            "mm",
            m.error_max_m[k] * 1e3,
        ));
        q.push((
            format!("error_rms_{}", c.name()),
            "mm",
            m.error_rms_m[k] * 1e3,
        ));
    }
    q.push(("feasible_fraction".into(), "1", m.feasible_fraction));
    q
}

fn tidy(settings: &[Setting], metrics: &[Metrics]) -> Table {
    let (mut robot, mut factor, mut value, mut factor2, mut value2) =
        (vec![], vec![], vec![], vec![], vec![]);
    let (mut quantity, mut result, mut unit) = (vec![], vec![], vec![]);
    for (s, m) in settings.iter().zip(metrics) {
        for (name, u, v) in quantities(m) {
            robot.push(s.robot.clone());
            factor.push(s.factor.factor.to_string());
            value.push(s.factor.level.to_string());
            let second = s.second.as_ref();
            factor2.push(second.map_or("-".into(), |f| f.factor.to_string()));
            value2.push(second.map_or("-".into(), |f| f.level.to_string()));
            quantity.push(name);
            result.push(v);
            unit.push(u.to_string());
        }
    }
    let mut t = Table::new("sensitivity");
    t.text("robot", robot);
    t.text("factor", factor);
    t.text("value", value);
    t.text("factor2", factor2);
    t.text("value2", value2);
    t.text("quantity", quantity);
    t.num("result", result);
    t.text("unit", unit);
    t
}

/// Settings (with their metrics) that match a predicate.
fn select<'a>(
    settings: &'a [Setting],
    metrics: &'a [Metrics],
    f: impl Fn(&Setting) -> bool,
) -> Vec<(&'a Setting, &'a Metrics)> {
    settings.iter().zip(metrics).filter(|(s, _)| f(s)).collect()
}

fn figures(settings: &[Setting], metrics: &[Metrics]) -> Vec<Figure> {
    let mut figs = Vec::new();
    // Error vs frame size, one line per compensation.
    let frame = select(settings, metrics, |s| {
        s.robot == "scaled" && s.second.is_none()
    });
    let x: Vec<f64> = frame.iter().map(|(s, _)| s.factor.level.number()).collect();
    figs.push(Figure {
        name: "sensitivity-error-vs-frame".into(),
        title: "Scaled tho8 family (5 mm steel, qpa): max position error vs frame size".into(),
        x_label: "frame size (m)".into(),
        y_label: "max position error (mm)".into(),
        series: Compensation::ALL
            .iter()
            .enumerate()
            .map(|(k, c)| {
                Series::line(
                    c.name(),
                    x.clone(),
                    frame.iter().map(|(_, m)| m.error_max_m[k] * 1e3).collect(),
                )
            })
            .collect(),
    });
    // Sag vs tension method.
    let methods: Vec<&str> = tension_methods().iter().map(|(n, _)| *n).collect();
    let mut series = Vec::new();
    for robot in ["tho8", "large16"] {
        let sel = select(settings, metrics, |s| {
            s.robot == robot && s.factor.factor == Factor::TensionMethod
        });
        let xs = sel
            .iter()
            .map(|(s, _)| {
                let at = methods
                    .iter()
                    .position(|m| s.factor.level == Level::Name(m));
                1.0 + at.unwrap_or(0) as f64
            })
            .collect::<Vec<_>>();
        series.push(Series::line(
            format!("{robot} max"),
            xs.clone(),
            sel.iter().map(|(_, m)| m.sag_max_m * 1e3).collect(),
        ));
        let mut r = Series::line(
            format!("{robot} RMS"),
            xs,
            sel.iter().map(|(_, m)| m.sag_rms_m * 1e3).collect(),
        );
        r.dashed = true;
        series.push(r);
    }
    figs.push(Figure {
        name: "sensitivity-sag-vs-tension".into(),
        title: "Sag (TRDA) vs tension method".into(),
        x_label: format!(
            "tension method ({})",
            methods
                .iter()
                .enumerate()
                .map(|(i, m)| format!("{} {m}", i + 1))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        y_label: "sag ΔL (mm)".into(),
        series,
    });
    // Two-factor: frame × diameter.
    for (name, title, y_label, pick) in [
        (
            "sensitivity-frame-diameter-sag",
            "Frame size × steel diameter: max sag (TRDA)",
            "max sag ΔL (mm)",
            (|m: &Metrics| m.sag_max_m) as fn(&Metrics) -> f64,
        ),
        (
            "sensitivity-frame-diameter-error",
            "Frame size × steel diameter: max position error without compensation",
            "max position error, none (mm)",
            |m: &Metrics| m.error_max_m[0],
        ),
    ] {
        let mut series = Vec::new();
        for d in [2.0, 4.0, 6.0, 8.0] {
            let sel = select(settings, metrics, |s| {
                s.robot == "scaled" && s.second_level(Factor::DiameterMm) == Some(&Level::Number(d))
            });
            series.push(Series::line(
                format!("{d} mm"),
                sel.iter().map(|(s, _)| s.factor.level.number()).collect(),
                sel.iter().map(|(_, m)| pick(m) * 1e3).collect(),
            ));
        }
        figs.push(Figure {
            name: name.into(),
            title: title.into(),
            x_label: "frame size (m)".into(),
            y_label: y_label.into(),
            series,
        });
    }
    // Material × diameter on both robots.
    let mut series = Vec::new();
    for robot in ["tho8", "large16"] {
        for material in ["steel", "dyneema"] {
            let sel = select(settings, metrics, |s| {
                s.robot == robot
                    && s.factor.factor == Factor::DiameterMm
                    && s.second_level(Factor::Material) == Some(&Level::Name(material))
            });
            series.push(Series::line(
                format!("{robot} {material}"),
                sel.iter().map(|(s, _)| s.factor.level.number()).collect(),
                sel.iter().map(|(_, m)| m.sag_max_m * 1e3).collect(),
            ));
        }
    }
    figs.push(Figure {
        name: "sensitivity-diameter-material".into(),
        title: "Max sag (TRDA) vs cable diameter and material".into(),
        x_label: "cable diameter (mm)".into(),
        y_label: "max sag ΔL (mm)".into(),
        series,
    });
    figs
}

/// The factor (or factor pair) a setting belongs to.
fn group(s: &Setting) -> String {
    match &s.second {
        None => s.factor.factor.to_string(),
        Some(f2) => format!("{} × {}", s.factor.factor, f2.factor),
    }
}

/// The value of `pick` for the setting of `robot` at `factor = value` (and `value2`, if given).
fn at(
    settings: &[Setting],
    metrics: &[Metrics],
    robot: &str,
    factor: Factor,
    value: Level,
    material: Option<&'static str>,
    pick: fn(&Metrics) -> f64,
) -> f64 {
    settings
        .iter()
        .zip(metrics)
        .find(|(s, _)| {
            s.robot == robot
                && s.is(factor, &value)
                && material
                    .is_none_or(|m| s.second_level(Factor::Material) == Some(&Level::Name(m)))
        })
        .map_or(f64::NAN, |(_, m)| pick(m))
}

/// Data-driven sentences on payload, tension method, minimum tension and material.
fn findings(settings: &[Setting], metrics: &[Metrics]) -> String {
    let sag = |m: &Metrics| m.sag_max_m;
    let el = |m: &Metrics| m.elongation_max_m;
    let none = |m: &Metrics| m.error_max_m[0];
    let feas = |m: &Metrics| m.feasible_fraction;
    let mut out = String::from("Findings:\n\n");
    for robot in ["tho8", "large16"] {
        let g = |f: Factor, v: Level, v2: Option<&'static str>, p: fn(&Metrics) -> f64| {
            at(settings, metrics, robot, f, v, v2, p)
        };
        let n = Level::Number;
        let methods: Vec<(&str, f64)> = tension_methods()
            .iter()
            .map(|(name, _)| {
                (
                    *name,
                    g(Factor::TensionMethod, Level::Name(name), None, sag),
                )
            })
            .collect();
        let (worst, worst_sag) = methods.iter().copied().filter(|(_, v)| v.is_finite()).fold(
            ("-", f64::NEG_INFINITY),
            |a, b| if b.1 > a.1 { b } else { a },
        );
        let infeasible: Vec<String> = [10.0, 50.0, 100.0, 200.0]
            .into_iter()
            .filter(|&v| g(Factor::TensionMinN, n(v), None, feas) < 1.0)
            .map(|v| {
                format!(
                    "{v} N ({:.0} % feasible)",
                    100.0 * g(Factor::TensionMinN, n(v), None, feas)
                )
            })
            .collect();
        out.push_str(&format!(
            "- `{robot}`: a payload raises the tensions and so lowers the sag (max sag {} mm at \
             0 kg, {} mm at 100 kg) but stretches the cables more (elongation {} → {} mm). \
             `{worst}` gives the largest sag ({} mm against {} mm for `qpa-min`): it minimises the \
             tension sum, so the cables sit near τ_min. 6 mm steel sags {} mm, 6 mm dyneema {} mm but stretches \
             {} mm against {} mm; the uncompensated error at 2 mm dyneema is {} mm. Minimum \
             tension barely changes the sag (10 N: {} mm, 100 N: {} mm) but limits the \
             feasible path: {}.\n",
            mm(g(Factor::PayloadKg, n(0.0), None, sag)),
            mm(g(Factor::PayloadKg, n(100.0), None, sag)),
            mm(g(Factor::PayloadKg, n(0.0), None, el)),
            mm(g(Factor::PayloadKg, n(100.0), None, el)),
            mm(worst_sag),
            mm(g(Factor::TensionMethod, Level::Name("qpa-min"), None, sag)),
            mm(g(Factor::DiameterMm, n(6.0), Some("steel"), sag)),
            mm(g(Factor::DiameterMm, n(6.0), Some("dyneema"), sag)),
            mm(g(Factor::DiameterMm, n(6.0), Some("dyneema"), el)),
            mm(g(Factor::DiameterMm, n(6.0), Some("steel"), el)),
            mm(g(Factor::DiameterMm, n(2.0), Some("dyneema"), none)),
            mm(g(Factor::TensionMinN, n(10.0), None, sag)),
            mm(g(Factor::TensionMinN, n(100.0), None, sag)),
            if infeasible.is_empty() {
                "all levels feasible along the whole circle".to_string()
            } else {
                format!("infeasible nodes at {}", infeasible.join(", "))
            },
        ));
    }
    out.push_str(
        "- The uncompensated error does not depend on the tension method (the plant settles \
         wherever the chord-length commands put it); the compensated ones do, through the \
         tensions the commands assume.\n\n",
    );
    out
}

fn level(s: &Setting) -> String {
    let first = format!("{} = {}", s.factor.factor, s.factor.level);
    match &s.second {
        None => first,
        Some(f2) => format!("{first}, {} = {}", f2.factor, f2.level),
    }
}

fn mm(v: f64) -> String {
    if v.is_finite() {
        format!("{:.3}", v * 1e3)
    } else {
        "–".into()
    }
}

/// `(min, max)` of the finite values.
fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        })
}

fn text(settings: &[Setting], metrics: &[Metrics]) -> String {
    let mut out = format!(
        "One-factor sweeps on `tho8` (5 m frame, 5 mm steel) and `large16` (16 m frame, 6 mm \
         steel) — cable material × diameter, payload, tension method, minimum tension — plus a \
         family with `tho8`'s geometry (anchors and attachments) scaled to frames of 4, 8, 16 \
         and 32 m, alone and crossed with the steel diameter. Defaults: `qpa` with τ_ref = τ_min, \
         no payload, the robot's own cable. Every setting is measured along its reference circle \
         ({n} nodes; `tho8` family: the fig4-21 circle scaled with the frame, `large16`: the \
         large16-circle): the sag ΔL = arc − chord by TRDA (decoupled inextensible catenary), \
         the elastic elongation (decoupled elastic catenary), the feasible fraction of the path, \
         and the position error of the quasi-static plant (elastic-catenary cables, SPEC §3.5) \
         commanded by each compensation. {count} settings; CSV `sensitivity.csv` (one row per \
         setting × quantity).\n\n",
        n = settings.first().map_or(0, |s| s.circle.nodes),
        count = settings.len(),
    );
    // Which factor dominates, per robot.
    out.push_str(
        "**What each factor does** (range over its levels; max over the path):\n\n\
         | robot | factor | levels | max sag (mm) | max elongation (mm) | max error, none (mm) | max error, trda (mm) | feasible |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    let mut dominant = Vec::new();
    for robot in ["tho8", "large16", "scaled"] {
        let mut factors: Vec<String> = Vec::new();
        for s in settings.iter().filter(|s| s.robot == robot) {
            let f = group(s);
            if !factors.contains(&f) {
                factors.push(f);
            }
        }
        // (factor, spread, min, max) of the max sag and of the uncompensated max error.
        let mut best_sag: Option<(String, f64, f64, f64)> = None;
        let mut best_err: Option<(String, f64, f64, f64)> = None;
        for f in &factors {
            let sel = select(settings, metrics, |s| s.robot == robot && group(s) == *f);
            let sag = range(sel.iter().map(|(_, m)| m.sag_max_m));
            let el = range(sel.iter().map(|(_, m)| m.elongation_max_m));
            let en = range(sel.iter().map(|(_, m)| m.error_max_m[0]));
            let et = range(sel.iter().map(|(_, m)| m.error_max_m[1]));
            let fe = range(sel.iter().map(|(_, m)| m.feasible_fraction));
            out.push_str(&format!(
                "| {robot} | {f} | {} | {}–{} | {}–{} | {}–{} | {}–{} | {:.0}–{:.0} % |\n",
                sel.len(),
                mm(sag.0),
                mm(sag.1),
                mm(el.0),
                mm(el.1),
                mm(en.0),
                mm(en.1),
                mm(et.0),
                mm(et.1),
                fe.0 * 100.0,
                fe.1 * 100.0
            ));
            for (best, r) in [(&mut best_sag, sag), (&mut best_err, en)] {
                let spread = r.1 - r.0;
                if spread.is_finite() && best.as_ref().is_none_or(|b| spread > b.1) {
                    *best = Some((f.clone(), spread, r.0, r.1));
                }
            }
        }
        if let (Some((fs, _, ls, hs)), Some((fe, _, le, he))) = (best_sag, best_err) {
            dominant.push(format!(
                "on `{robot}` the sag is driven most by **{fs}** (max sag {}–{} mm) and the \
                 uncompensated error by **{fe}** ({}–{} mm)",
                mm(ls),
                mm(hs),
                mm(le),
                mm(he)
            ));
        }
    }
    out.push_str(&format!("\nIn short, {}.\n\n", dominant.join("; ")));
    out.push_str(&findings(settings, metrics));
    // Frame sweep.
    let frame = select(settings, metrics, |s| {
        s.robot == "scaled" && s.second.is_none()
    });
    out.push_str(
        "**Frame size** (scaled `tho8`, 5 mm steel, `qpa`):\n\n\
         | frame (m) | max sag (mm) | max elongation (mm) | none (mm) | trda (mm) | elastic-trda (mm) | coupled (mm) | feasible |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for (s, m) in &frame {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {:.0} % |\n",
            s.factor.level,
            mm(m.sag_max_m),
            mm(m.elongation_max_m),
            mm(m.error_max_m[0]),
            mm(m.error_max_m[1]),
            mm(m.error_max_m[2]),
            mm(m.error_max_m[3]),
            m.feasible_fraction * 100.0
        ));
    }
    if let (Some((s0, m0)), Some((s1, m1))) = (frame.first(), frame.last()) {
        let ratio = |a: f64, b: f64| if a > 0.0 { b / a } else { f64::NAN };
        out.push_str(&format!(
            "\nFrom {} m to {} m (×{:.0}) the max sag grows ×{:.1} and the elongation ×{:.1}: the \
             sag of a catenary grows with the square of the span at a given tension, the stretch \
             only linearly, so sag takes over on large frames.\n\n",
            s0.factor.level,
            s1.factor.level,
            s1.factor.level.number() / s0.factor.level.number(),
            ratio(m0.sag_max_m, m1.sag_max_m),
            ratio(m0.elongation_max_m, m1.elongation_max_m),
        ));
    }
    // Where inextensible compensation hurts.
    let worse: Vec<(&Setting, &Metrics)> = settings
        .iter()
        .zip(metrics)
        .filter(|(_, m)| m.error_max_m[1].abs() > m.error_max_m[0].abs())
        .collect();
    let with_plant = metrics
        .iter()
        .filter(|m| m.error_max_m[0].is_finite())
        .count();
    out.push_str(&format!(
        "**Where inextensible compensation makes things worse** (max |error(trda)| > max \
         |error(none)|): {} of {} settings. Without compensation the sagging cables, paid out \
         to their chords, pull the platform up while their elastic stretch lets it down; where \
         the stretch rivals the sag the two cancel, and removing only the sag (TRDA) leaves the \
         stretch uncompensated.\n\n",
        worse.len(),
        with_plant
    ));
    if !worse.is_empty() {
        out.push_str(
            "| robot | setting | max sag (mm) | max elongation (mm) | elongation / sag | none (mm) | trda (mm) | trda vs none | elastic-trda (mm) |\n\
             |---|---|---|---|---|---|---|---|---|\n",
        );
        for (s, m) in &worse {
            out.push_str(&format!(
                "| {} | {} | {} | {} | {:.2} | {} | {} | {:+.1} % | {} |\n",
                s.robot,
                level(s),
                mm(m.sag_max_m),
                mm(m.elongation_max_m),
                m.elongation_max_m / m.sag_max_m,
                mm(m.error_max_m[0]),
                mm(m.error_max_m[1]),
                100.0 * (m.error_max_m[1] / m.error_max_m[0] - 1.0),
                mm(m.error_max_m[2]),
            ));
        }
        let clear = worse
            .iter()
            .filter(|(_, m)| m.error_max_m[1] > 1.1 * m.error_max_m[0])
            .count();
        let ratio = |m: &Metrics| m.elongation_max_m / m.sag_max_m;
        let worse_min = range(worse.iter().map(|(_, m)| ratio(m))).0;
        let helped = range(
            settings
                .iter()
                .zip(metrics)
                .filter(|(_, m)| m.error_max_m[1].abs() < m.error_max_m[0].abs())
                .map(|(_, m)| ratio(m)),
        );
        out.push_str(&format!(
            "\nIn {clear} of them TRDA is worse by more than 10 %, in the others by less. \
             Everywhere TRDA is worse the max elongation is at least {worse_min:.2} × the max \
             sag; where it helps the ratio is {:.3}–{:.2}: once the stretch is of the order of \
             half the sag or more, inextensible compensation stops paying off.\n",
            helped.0, helped.1
        ));
        out.push('\n');
    }
    let better = with_plant - worse.len();
    out.push_str(&format!(
        "TRDA helps in the other {better} settings — those where the sag dominates the stretch. \
         `elastic-trda` and `coupled` compensate both; the coupled model is exact on the \
         quasi-static plant (its residual error is round-off and FK tolerance).\n\n"
    ));
    // Every setting.
    out.push_str(
        "**All settings** (max over the path):\n\n\
         | robot | setting | max sag (mm) | RMS sag (mm) | max elongation (mm) | none (mm) | trda (mm) | elastic-trda (mm) | coupled (mm) | feasible |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (s, m) in settings.iter().zip(metrics) {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.0} % |\n",
            s.robot,
            level(s),
            mm(m.sag_max_m),
            mm(m.sag_rms_m),
            mm(m.elongation_max_m),
            mm(m.error_max_m[0]),
            mm(m.error_max_m[1]),
            mm(m.error_max_m[2]),
            mm(m.error_max_m[3]),
            m.feasible_fraction * 100.0
        ));
    }
    out
}

/// The report section of the scenario.
pub(crate) fn section(settings: &[Setting], metrics: &[Metrics]) -> Section {
    Section {
        name: "sensitivity".into(),
        title: "Sensitivity — what drives sag and position error".into(),
        text: text(settings, metrics),
        tables: vec![tidy(settings, metrics)],
        figures: figures(settings, metrics),
        heatmaps: heatmaps(settings, metrics),
    }
}

/// The two-factor sweep (frame size × steel diameter) as heat maps: max sag and the
/// uncompensated max position error.
fn heatmaps(settings: &[Setting], metrics: &[Metrics]) -> Vec<HeatMap> {
    let diameters = [2.0, 4.0, 6.0, 8.0];
    let at_diameter = |s: &Setting, d: f64| {
        s.robot == "scaled" && s.second_level(Factor::DiameterMm) == Some(&Level::Number(d))
    };
    let frames: Vec<f64> = {
        let sel = select(settings, metrics, |s| at_diameter(s, diameters[0]));
        sel.iter().map(|(s, _)| s.factor.level.number()).collect()
    };
    let mut out = Vec::new();
    for (name, title, z_label, pick) in [
        (
            "sensitivity-heatmap-sag",
            "Frame size × steel diameter: max sag ΔL (TRDA)",
            "max sag (mm)",
            (|m: &Metrics| m.sag_max_m) as fn(&Metrics) -> f64,
        ),
        (
            "sensitivity-heatmap-error",
            "Frame size × steel diameter: max position error without compensation",
            "max error, none (mm)",
            |m: &Metrics| m.error_max_m[0],
        ),
    ] {
        let mut z = Vec::with_capacity(frames.len() * diameters.len());
        for d in diameters {
            let sel = select(settings, metrics, |s| at_diameter(s, d));
            for f in &frames {
                let v = sel
                    .iter()
                    .find(|(s, _)| s.factor.level.number() == *f)
                    .map_or(f64::NAN, |(_, m)| pick(m) * 1e3);
                z.push(v);
            }
        }
        out.push(HeatMap {
            name: name.into(),
            title: title.into(),
            x_label: "frame size (m)".into(),
            y_label: "steel diameter (mm)".into(),
            z_label: z_label.into(),
            x: frames.clone(),
            y: diameters.to_vec(),
            z,
        });
    }
    out
}

/// Runs the scenario: the sweep of [`crate::sensitivity`], then its report.
pub(crate) fn sensitivity(progress: &mut dyn FnMut(f64)) -> Result<Section, ModelError> {
    let settings = settings()?;
    let metrics = measure_all(&settings, true, progress)?;
    Ok(section(&settings, &metrics))
}
