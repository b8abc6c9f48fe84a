//! Workspace slice pictures (PNG or SVG) with plotters: one panel per slice of the grid's
//! third varying axis (up to six, evenly spaced), feasible cells coloured by margin, infeasible
//! cells grey, cable anchors projected onto position slices, a colour bar and a legend. The
//! font (DejaVu Sans, `assets/`) is embedded, so no system font library is needed.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use cdpr::workspace::{PointResult, WorkspaceGrid, WorkspaceSettings};
use cdpr::Robot;

use crate::commands::POSE_COLUMNS;
use crate::error::{usage, CliError};

/// DejaVu Sans (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`).
const FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// At most this many slices are drawn.
const MAX_PANELS: usize = 6;
const PANEL_W: u32 = 440;
const PANEL_H: u32 = 420;
const BAR_W: u32 = 150;
const TITLE_H: u32 = 50;
const INFEASIBLE: RGBColor = RGBColor(205, 205, 205);
const ANCHOR: RGBColor = RGBColor(200, 30, 30);

/// Picture file format, from the extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotFormat {
    /// Bitmap.
    Png,
    /// Vector.
    Svg,
}

impl PlotFormat {
    /// `.png` or `.svg` (case-insensitive); anything else is a usage error.
    pub fn from_path(p: &Path) -> Result<PlotFormat, CliError> {
        match p
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(PlotFormat::Png),
            Some("svg") => Ok(PlotFormat::Svg),
            _ => Err(usage(format!(
                "--plot {}: the file name must end in .png or .svg",
                p.display()
            ))),
        }
    }
}

pub(crate) fn register() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // the embedded font is a valid TTF (checked by the CLI tests)
        let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Viridis, 9 stops, linear interpolation; `t ∈ [0, 1]`.
pub(crate) fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// A slice picture of an evaluated grid.
pub struct SlicePlot<'a> {
    /// The robot (anchors, name).
    pub robot: &'a Robot,
    /// The grid.
    pub grid: &'a WorkspaceGrid,
    /// One result per grid point, in grid order.
    pub results: &'a [PointResult],
    /// What was computed (title, margin label).
    pub settings: &'a WorkspaceSettings,
}

impl SlicePlot<'_> {
    /// Writes the picture.
    pub fn write(&self, path: &Path, format: PlotFormat) -> Result<(), CliError> {
        register();
        let (w, h) = self.size();
        let fail = |e: String| usage(format!("--plot {}: {e}", path.display()));
        match format {
            PlotFormat::Png => {
                let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
                self.draw(&root).map_err(fail)?;
                root.present().map_err(|e| fail(e.to_string()))
            }
            PlotFormat::Svg => {
                let root = SVGBackend::new(path, (w, h)).into_drawing_area();
                self.draw(&root).map_err(fail)?;
                root.present().map_err(|e| fail(e.to_string()))
            }
        }
    }

    /// (horizontal axis, vertical axis, slice axis) of the picture.
    fn layout(&self) -> (usize, usize, Option<usize>) {
        let v = self.grid.varying_axes();
        (v[0], v[1], v.get(2).copied())
    }

    fn slices(&self) -> Vec<usize> {
        let (_, _, s) = self.layout();
        let count = s.map_or(1, |k| self.grid.axes[k].count);
        if count <= MAX_PANELS {
            (0..count).collect()
        } else {
            (0..MAX_PANELS)
                .map(|i| ((i * (count - 1)) as f64 / (MAX_PANELS - 1) as f64).round() as usize)
                .collect()
        }
    }

    fn size(&self) -> (u32, u32) {
        let panels = self.slices().len() as u32;
        let cols = panels.min(3);
        let rows = panels.div_ceil(3);
        (cols * PANEL_W + BAR_W, rows * PANEL_H + TITLE_H)
    }

    fn margin_range(&self) -> (f64, f64) {
        let max = self
            .results
            .iter()
            .filter(|r| r.feasible && r.margin.is_finite())
            .map(|r| r.margin)
            .fold(0.0, f64::max);
        (0.0, if max > 0.0 { max } else { 1.0 })
    }

    /// Index of the grid point with indices `idx[k]` on each axis.
    fn index(&self, idx: &[usize; 6]) -> usize {
        (0..6).fold(0, |acc, k| acc * self.grid.axes[k].count + idx[k])
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(err)?;
        let (hk, vk, sk) = self.layout();
        let (w, h) = root.dim_in_pixel();
        let (title_area, body) = root.split_vertically(TITLE_H);
        let fixed: Vec<String> = (0..6)
            .filter(|&k| self.grid.axes[k].count == 1 && self.robot.motion().rows().contains(&k))
            .map(|k| format!("{} = {}", POSE_COLUMNS[k], fmt(self.grid.axes[k].start)))
            .collect();
        let mut load = String::new();
        if let cdpr::workspace::Criterion::Wfw(set) = &self.settings.criterion {
            if set.load.payload_kg > 0.0 {
                load.push_str(&format!(", payload {} kg", fmt(set.load.payload_kg)));
            }
            if set.load.wrench.iter().any(|v| *v != 0.0) {
                load.push_str(", extra wrench");
            }
            if set.half_widths.iter().any(|v| *v != 0.0) {
                let h: Vec<String> = set.half_widths.iter().map(|v| fmt(*v)).collect();
                load.push_str(&format!(", box ±({})", h.join(", ")));
            }
        }
        let method = match &self.settings.cable {
            cdpr::workspace::CableChoice::Sagging(s) => format!(
                "{} cables, coupled {}",
                s.model.name(),
                s.tension.method.name()
            ),
            _ => self.settings.method.name().to_string(),
        };
        let title = format!(
            "{} — {} workspace ({}, {}{})   {}",
            self.robot.name(),
            self.settings.criterion.name().to_uppercase(),
            self.settings.margin_name(),
            method,
            load,
            fixed.join(", ")
        );
        title_area
            .draw(&Text::new(
                title,
                (12, 14),
                ("sans-serif", 20).into_font().color(&BLACK),
            ))
            .map_err(err)?;
        let (panels_area, bar_area) = body.split_horizontally(w - BAR_W);
        let slices = self.slices();
        let cols = slices.len().min(3);
        let rows = slices.len().div_ceil(3);
        let cells = panels_area.split_evenly((rows, cols));
        let (mlo, mhi) = self.margin_range();
        let position_plane = hk < 3 && vk < 3;
        let (hr, vr) = self.ranges(hk, vk, position_plane);
        for (panel, &s) in cells.iter().zip(&slices) {
            let caption = match sk {
                Some(k) => format!(
                    "{} = {} {}",
                    POSE_COLUMNS[k],
                    fmt(self.grid.axes[k].value(s)),
                    unit(k)
                ),
                None => String::new(),
            };
            let mut chart = ChartBuilder::on(panel)
                .caption(caption, ("sans-serif", 17))
                .margin(8)
                .x_label_area_size(38)
                .y_label_area_size(52)
                .build_cartesian_2d(hr.0..hr.1, vr.0..vr.1)
                .map_err(err)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(format!("{} ({})", POSE_COLUMNS[hk], unit(hk)))
                .y_desc(format!("{} ({})", POSE_COLUMNS[vk], unit(vk)))
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 15))
                .draw()
                .map_err(err)?;
            let (ha, va) = (self.grid.axes[hk], self.grid.axes[vk]);
            let (dh, dv) = (0.5 * cell(&ha, hr), 0.5 * cell(&va, vr));
            let mut idx = [0usize; 6];
            if let Some(k) = sk {
                idx[k] = s;
            }
            let mut rects = Vec::with_capacity(ha.count * va.count);
            for i in 0..ha.count {
                for j in 0..va.count {
                    idx[hk] = i;
                    idx[vk] = j;
                    let r = self.results[self.index(&idx)];
                    let colour = if r.feasible {
                        viridis((r.margin - mlo) / (mhi - mlo))
                    } else {
                        INFEASIBLE
                    };
                    let (x, y) = (ha.value(i), va.value(j));
                    rects.push(Rectangle::new(
                        [(x - dh, y - dv), (x + dh, y + dv)],
                        colour.filled(),
                    ));
                }
            }
            chart.draw_series(rects).map_err(err)?;
            if position_plane {
                let anchors = self.robot.cables().iter().map(|c| {
                    let a = [c.anchor_m.x, c.anchor_m.y, c.anchor_m.z];
                    TriangleMarker::new((a[hk], a[vk]), 7, ANCHOR.filled())
                });
                chart.draw_series(anchors).map_err(err)?;
            }
        }
        self.colour_bar(&bar_area, (mlo, mhi), position_plane)
            .map_err(err)?;
        let _ = h;
        Ok(())
    }

    /// Axis ranges: the grid box (half a cell beyond the end points), widened to show the
    /// projected anchors on position slices.
    fn ranges(&self, hk: usize, vk: usize, anchors: bool) -> ((f64, f64), (f64, f64)) {
        let span = |k: usize| {
            let a = self.grid.axes[k];
            let half = 0.5 * a.step();
            let (mut lo, mut hi) = (a.start - half, a.end + half);
            if anchors {
                for c in self.robot.cables() {
                    let v = [c.anchor_m.x, c.anchor_m.y, c.anchor_m.z][k];
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
                let pad = 0.04 * (hi - lo);
                lo -= pad;
                hi += pad;
            }
            if hi - lo <= 0.0 {
                (lo - 0.5, hi + 0.5)
            } else {
                (lo, hi)
            }
        };
        (span(hk), span(vk))
    }

    fn colour_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (lo, hi): (f64, f64),
        anchors: bool,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (_, h) = area.dim_in_pixel();
        let bar_h = (h as f64 * 0.55).max(120.0) as u32;
        let (top, legend) = area.split_vertically(bar_h + 40);
        let mut chart = ChartBuilder::on(&top)
            .caption(
                format!(
                    "{} ({})",
                    self.settings.margin_name(),
                    self.settings.margin_unit()
                ),
                ("sans-serif", 13),
            )
            .margin_top(10)
            .margin_right(70)
            .margin_left(10)
            .y_label_area_size(0)
            .right_y_label_area_size(55)
            .build_cartesian_2d(0.0..1.0, lo..hi)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .label_style(("sans-serif", 12))
            .draw()?;
        let steps = 64;
        chart.draw_series((0..steps).map(|i| {
            let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
            Rectangle::new(
                [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
                viridis(0.5 * (a + b)).filled(),
            )
        }))?;
        let font = ("sans-serif", 13).into_font().color(&BLACK);
        legend.draw(&Rectangle::new([(12, 10), (28, 26)], INFEASIBLE.filled()))?;
        legend.draw(&Text::new("infeasible", (34, 12), font.clone()))?;
        if anchors {
            legend.draw(&TriangleMarker::new((20, 44), 7, ANCHOR.filled()))?;
            legend.draw(&Text::new("anchor", (34, 37), font))?;
        }
        Ok(())
    }
}

/// Width of a grid cell on an axis (a fixed axis fills a tenth of the range).
fn cell(a: &cdpr::workspace::GridAxis, range: (f64, f64)) -> f64 {
    if a.count > 1 {
        a.step()
    } else {
        0.1 * (range.1 - range.0)
    }
}

fn unit(k: usize) -> &'static str {
    if k < 3 {
        "m"
    } else {
        "rad"
    }
}

fn fmt(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}
