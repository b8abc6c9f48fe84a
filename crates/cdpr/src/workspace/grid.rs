//! Regular grids of poses and their parallel evaluation.
//!
//! A [`WorkspaceGrid`] has one [`GridAxis`] per pose component `[x, y, z, rx, ry, rz]`; an
//! axis with one value is fixed. Endpoints are included (`-1:1:3` is −1, 0, 1). Points are
//! ordered like nested loops with `x` outermost and `rz` innermost (row-major).

use rayon::prelude::*;

use super::{PointResult, WorkspaceError, WorkspaceEvaluator, WorkspaceSettings};
use crate::model::motion::POSE_COMPONENTS;
use crate::{Pose, Robot};

/// Points per parallel task: large enough to amortise scheduling, small enough for the
/// progress callback to move smoothly.
const CHUNK: usize = 2048;

/// Evenly spaced values from `start` to `end`, both included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridAxis {
    /// First value (m or rad).
    pub start: f64,
    /// Last value (m or rad).
    pub end: f64,
    /// Number of values, `≥ 1`; with 1 the axis is fixed at `start` (and `end` must equal
    /// it).
    pub count: usize,
}

impl GridAxis {
    /// A fixed value.
    pub fn fixed(value: f64) -> GridAxis {
        GridAxis {
            start: value,
            end: value,
            count: 1,
        }
    }

    /// `count` values from `start` to `end`.
    pub fn new(start: f64, end: f64, count: usize) -> GridAxis {
        GridAxis { start, end, count }
    }

    /// Value `i` (`0 ≤ i < count`): `start + (end − start)·i/(count − 1)`, exactly `end`
    /// for the last.
    pub fn value(&self, i: usize) -> f64 {
        if self.count <= 1 {
            self.start
        } else if i + 1 == self.count {
            self.end
        } else {
            self.start + (self.end - self.start) * i as f64 / (self.count - 1) as f64
        }
    }

    /// Spacing between values (0 for a fixed axis).
    pub fn step(&self) -> f64 {
        if self.count <= 1 {
            0.0
        } else {
            (self.end - self.start) / (self.count - 1) as f64
        }
    }

    /// `end − start`.
    pub fn extent(&self) -> f64 {
        self.end - self.start
    }

    fn check(&self, axis: &'static str) -> Result<(), WorkspaceError> {
        let bad = |reason: String| Err(WorkspaceError::InvalidAxis { axis, reason });
        if !(self.start.is_finite() && self.end.is_finite()) {
            return bad(format!(
                "bounds must be finite, got {}:{}",
                self.start, self.end
            ));
        }
        if self.count == 0 {
            return bad("needs at least 1 point".into());
        }
        if self.count == 1 && self.start != self.end {
            return bad(format!(
                "one point but start {} ≠ end {} (use {}:{}:2 or more points)",
                self.start, self.end, self.start, self.end
            ));
        }
        if self.end < self.start {
            return bad(format!("end {} < start {}", self.end, self.start));
        }
        Ok(())
    }
}

/// A regular grid over the six pose components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceGrid {
    /// Axes for `x, y, z, rx, ry, rz`.
    pub axes: [GridAxis; 6],
}

impl WorkspaceGrid {
    /// Positions over `x, y, z` at a fixed orientation `[rx, ry, rz]`.
    pub fn positions(x: GridAxis, y: GridAxis, z: GridAxis, angles_rad: [f64; 3]) -> Self {
        let [rx, ry, rz] = angles_rad.map(GridAxis::fixed);
        WorkspaceGrid {
            axes: [x, y, z, rx, ry, rz],
        }
    }

    /// Orientations over `rx, ry, rz` at a fixed position.
    pub fn orientations(position_m: [f64; 3], rx: GridAxis, ry: GridAxis, rz: GridAxis) -> Self {
        let [x, y, z] = position_m.map(GridAxis::fixed);
        WorkspaceGrid {
            axes: [x, y, z, rx, ry, rz],
        }
    }

    /// Number of points (saturating).
    pub fn len(&self) -> usize {
        self.axes
            .iter()
            .fold(1usize, |acc, a| acc.saturating_mul(a.count))
    }

    /// Whether the grid has no points (an axis with count 0).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The pose components of point `index` (row-major, `rz` fastest).
    pub fn point(&self, index: usize) -> [f64; 6] {
        let mut rest = index;
        let mut p = [0.0; 6];
        for k in (0..6).rev() {
            let a = &self.axes[k];
            p[k] = a.value(rest % a.count);
            rest /= a.count;
        }
        p
    }

    /// Indices (0..6) of the axes with more than one value.
    pub fn varying_axes(&self) -> Vec<usize> {
        (0..6).filter(|&k| self.axes[k].count > 1).collect()
    }

    /// The measure of the grid's box over its varying axes (m³ for an x, y, z grid, m² for a
    /// planar one, rad³ for an orientation grid; mixed units if both vary), 1 for a single
    /// point.
    pub fn box_measure(&self) -> f64 {
        self.varying_axes()
            .iter()
            .map(|&k| self.axes[k].extent())
            .product()
    }

    /// Checks the axes (finite, ordered, counts) and that components the robot's motion
    /// pattern lacks are fixed at 0.
    pub fn check_for(&self, robot: &Robot) -> Result<(), WorkspaceError> {
        let rows = robot.motion().rows();
        for (k, a) in self.axes.iter().enumerate() {
            a.check(POSE_COMPONENTS[k])?;
            if !rows.contains(&k) && (a.start != 0.0 || a.end != 0.0) {
                return Err(WorkspaceError::InvalidAxis {
                    axis: POSE_COMPONENTS[k],
                    reason: format!(
                        "must be 0 for motion pattern {} (got {}:{}:{})",
                        robot.motion().name(),
                        a.start,
                        a.end,
                        a.count
                    ),
                });
            }
        }
        if self.len() == usize::MAX {
            return Err(WorkspaceError::InvalidSettings("grid too large".into()));
        }
        Ok(())
    }
}

/// Feasible count, fraction and measure of an evaluated grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSummary {
    /// Points evaluated.
    pub points: usize,
    /// Points in the workspace.
    pub feasible: usize,
    /// `feasible / points` (0 for an empty grid).
    pub fraction: f64,
    /// The box measure over the varying axes ([`WorkspaceGrid::box_measure`]).
    pub box_measure: f64,
    /// `fraction × box_measure`: the feasible volume (area, …) estimate.
    pub feasible_measure: f64,
}

impl GridSummary {
    /// Summarises `results` of `grid`.
    pub fn new(grid: &WorkspaceGrid, results: &[PointResult]) -> GridSummary {
        let feasible = results.iter().filter(|r| r.feasible).count();
        let fraction = if results.is_empty() {
            0.0
        } else {
            feasible as f64 / results.len() as f64
        };
        let box_measure = grid.box_measure();
        GridSummary {
            points: results.len(),
            feasible,
            fraction,
            box_measure,
            feasible_measure: fraction * box_measure,
        }
    }
}

/// Evaluates every point of `grid` in parallel (rayon), in grid order. `progress(k)` is called
/// (from worker threads) each time `k` more points are done. Errors on an invalid grid or
/// settings; per-point problems are results, never errors.
pub fn evaluate_grid(
    robot: &Robot,
    settings: &WorkspaceSettings,
    grid: &WorkspaceGrid,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<PointResult>, WorkspaceError> {
    grid.check_for(robot)?;
    // validates the settings once, before any thread starts
    WorkspaceEvaluator::new(robot, settings.clone())?;
    let mut results = vec![
        PointResult {
            feasible: false,
            margin: f64::NAN,
        };
        grid.len()
    ];
    results.par_chunks_mut(CHUNK).enumerate().for_each_init(
        || WorkspaceEvaluator::new(robot, settings.clone()).expect("settings checked above"),
        |evaluator, (c, chunk)| {
            for (i, out) in chunk.iter_mut().enumerate() {
                let p = grid.point(c * CHUNK + i);
                let pose = Pose::from_slice(&p).expect("grid values are finite (checked)");
                *out = evaluator.evaluate(robot, &pose);
            }
            progress(chunk.len());
        },
    );
    Ok(results)
}
