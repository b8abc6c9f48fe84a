//! Line and scatter charts of experiment figures (PNG and SVG) with plotters and the
//! embedded font of [`crate::plot`].

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use cdpr_experiments::{Figure, HeatMap};

use crate::error::CliError;

const W: u32 = 960;
const H: u32 = 560;

/// Ten distinguishable colours (Tableau 10).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn bounds(fig: &Figure) -> ((f64, f64), (f64, f64)) {
    let mut xr = (f64::INFINITY, f64::NEG_INFINITY);
    let mut yr = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &fig.series {
        for (&x, &y) in s.x.iter().zip(&s.y) {
            if x.is_finite() && y.is_finite() {
                xr = (xr.0.min(x), xr.1.max(x));
                yr = (yr.0.min(y), yr.1.max(y));
            }
        }
    }
    let pad = |r: (f64, f64)| {
        if !r.0.is_finite() {
            return (0.0, 1.0);
        }
        let d = (r.1 - r.0).abs().max(1e-12 * r.1.abs().max(1.0));
        (r.0 - 0.05 * d, r.1 + 0.05 * d)
    };
    (pad(xr), pad(yr))
}

fn draw<DB: DrawingBackend>(fig: &Figure, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let ((x0, x1), (y0, y1)) = bounds(fig);
    let mut chart = ChartBuilder::on(root)
        .caption(&fig.title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(46)
        .y_label_area_size(72)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    for (k, s) in fig.series.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let pts: Vec<(f64, f64)> =
            s.x.iter()
                .zip(&s.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(&x, &y)| (x, y))
                .collect();
        let legend = |c: RGBColor| {
            move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(3))
        };
        if s.points {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 2, colour.filled())))
                .map_err(|e| e.to_string())?
                .label(s.label.as_str())
                .legend(legend(colour));
        } else if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(pts, 6, 4, colour.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(s.label.as_str())
                .legend(legend(colour));
        } else {
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(s.label.as_str())
                .legend(legend(colour));
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// Writes `DIR/NAME.png` and `DIR/NAME.svg`.
pub fn write_figure(fig: &Figure, dir: &Path) -> Result<(), CliError> {
    crate::plot::register();
    let fail = |p: &Path, e: String| CliError::Internal(format!("{}: {e}", p.display()));
    let png = dir.join(format!("{}.png", fig.name));
    draw(fig, &BitMapBackend::new(&png, (W, H)).into_drawing_area()).map_err(|e| fail(&png, e))?;
    let svg = dir.join(format!("{}.svg", fig.name));
    draw(fig, &SVGBackend::new(&svg, (W, H)).into_drawing_area()).map_err(|e| fail(&svg, e))?;
    Ok(())
}

/// The level of the cell whose centre is at `v` (`i + 0.5`), else nothing.
fn centre_label(levels: &[f64], v: f64) -> String {
    let k = v - 0.5;
    if (k - k.round()).abs() > 1e-6 || k < -1e-6 {
        return String::new();
    }
    levels
        .get(k.round() as usize)
        .map_or(String::new(), |x| format!("{x}"))
}

fn draw_heatmap<DB: DrawingBackend>(
    h: &HeatMap,
    root: &DrawingArea<DB, Shift>,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (nx, ny) = (h.x.len(), h.y.len());
    let finite: Vec<f64> = h.z.iter().copied().filter(|v| v.is_finite()).collect();
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    // Values span orders of magnitude (sag ∝ span²): colour by log10 when all are positive.
    let log = lo > 0.0 && hi / lo > 20.0;
    let t = |v: f64| {
        let (v, lo, hi) = if log {
            (v.log10(), lo.log10(), hi.log10())
        } else {
            (v, lo, hi)
        };
        if hi > lo {
            (v - lo) / (hi - lo)
        } else {
            0.5
        }
    };
    let (main, bar) = root.split_horizontally(W - 190);
    let mut chart = ChartBuilder::on(&main)
        .caption(&h.title, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(46)
        .y_label_area_size(72)
        .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)
        .map_err(|e| e.to_string())?;
    let xs = h.x.clone();
    let ys = h.y.clone();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(h.x_label.as_str())
        .y_desc(h.y_label.as_str())
        .x_labels(4 * nx + 1)
        .y_labels(4 * ny + 1)
        // Cells span [i, i+1): label the cell centres only.
        .x_label_formatter(&move |v| centre_label(&xs, *v))
        .y_label_formatter(&move |v| centre_label(&ys, *v))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(|e| e.to_string())?;
    for j in 0..ny {
        for i in 0..nx {
            let v = h.z[j * nx + i];
            let colour = if v.is_finite() {
                crate::plot::viridis(t(v))
            } else {
                RGBColor(205, 205, 205)
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(i as f64, j as f64), (i as f64 + 1.0, j as f64 + 1.0)],
                    colour.filled(),
                )))
                .map_err(|e| e.to_string())?;
            if v.is_finite() {
                let text_colour = if t(v) > 0.6 { BLACK } else { WHITE };
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{v:.3}"),
                        (i as f64 + 0.3, j as f64 + 0.55),
                        ("sans-serif", 14).into_font().color(&text_colour),
                    )))
                    .map_err(|e| e.to_string())?;
            }
        }
    }
    // Colour bar.
    let steps = 50;
    let top = 60;
    let height = H as i32 - 140;
    for k in 0..steps {
        let f = k as f64 / (steps - 1) as f64;
        let y0 = top + height - ((k + 1) * height / steps);
        let y1 = top + height - (k * height / steps);
        bar.draw(&Rectangle::new(
            [(20, y0), (50, y1)],
            crate::plot::viridis(f).filled(),
        ))
        .map_err(|e| e.to_string())?;
    }
    let label = |v: f64| format!("{v:.3}");
    let font = ("sans-serif", 13).into_font();
    bar.draw(&Text::new(label(hi), (55, top), font.clone()))
        .map_err(|e| e.to_string())?;
    bar.draw(&Text::new(label(lo), (55, top + height - 14), font.clone()))
        .map_err(|e| e.to_string())?;
    let scale = if log { ", log" } else { "" };
    bar.draw(&Text::new(format!("{}{scale}", h.z_label), (5, 30), font))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// Writes `DIR/NAME.png` and `DIR/NAME.svg` of a heat map.
pub fn write_heatmap(h: &HeatMap, dir: &Path) -> Result<(), CliError> {
    crate::plot::register();
    let fail = |p: &Path, e: String| CliError::Internal(format!("{}: {e}", p.display()));
    let png = dir.join(format!("{}.png", h.name));
    draw_heatmap(h, &BitMapBackend::new(&png, (W, H)).into_drawing_area())
        .map_err(|e| fail(&png, e))?;
    let svg = dir.join(format!("{}.svg", h.name));
    draw_heatmap(h, &SVGBackend::new(&svg, (W, H)).into_drawing_area())
        .map_err(|e| fail(&svg, e))?;
    Ok(())
}
