//! Path metrics as the paper's Tables 3-6 define them, shared by every planner.

use crate::grid::Cell;
use serde::Serialize;

/// Geometric quality of a path.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PathMetrics {
    /// Length of the polyline in metres.
    pub length: f64,
    /// Vertices where the direction changes (the paper's "number of turns").
    pub turns: usize,
    /// Sum of the absolute heading changes at those vertices, degrees (the paper's "turning angle").
    pub turning_angle_deg: f64,
}

/// Heading changes smaller than this (radians) are not turns: collinear within rounding.
const TURN_EPS: f64 = 1e-9;

impl PathMetrics {
    /// Metrics of a polyline of points in metres. Repeated points are skipped.
    ///
    /// ```
    /// use fusionnav::global::PathMetrics;
    /// let m = PathMetrics::of_points(&[(0.0, 0.0), (2.0, 0.0), (3.0, 1.0), (3.0, 2.0)]);
    /// assert!((m.length - (3.0 + 2f64.sqrt())).abs() < 1e-12);
    /// assert_eq!(m.turns, 2);
    /// assert!((m.turning_angle_deg - 90.0).abs() < 1e-9);
    /// ```
    pub fn of_points(points: &[(f64, f64)]) -> Self {
        let mut m = PathMetrics::default();
        let mut last_heading: Option<f64> = None;
        for w in points.windows(2) {
            let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            let len = dx.hypot(dy);
            if len == 0.0 {
                continue;
            }
            m.length += len;
            let heading = dy.atan2(dx);
            if let Some(prev) = last_heading {
                let turn = angle_diff(heading, prev).abs();
                if turn > TURN_EPS {
                    m.turns += 1;
                    m.turning_angle_deg += turn.to_degrees();
                }
            }
            last_heading = Some(heading);
        }
        m
    }

    /// Metrics of a polyline through cell centres, at `resolution` metres per cell.
    pub fn of_cells(cells: &[Cell], resolution: f64) -> Self {
        let pts: Vec<(f64, f64)> = cells
            .iter()
            .map(|c| (c.x as f64 * resolution, c.y as f64 * resolution))
            .collect();
        Self::of_points(&pts)
    }
}

pub use crate::geom::angle_diff;

/// Length in cells of the polyline through these cells' centres.
pub fn polyline_length_cells(cells: &[Cell]) -> f64 {
    PathMetrics::of_cells(cells, 1.0).length
}

/// The start, every vertex where the direction changes, and the end of a cell path
/// (repeated cells dropped).
///
/// ```
/// use fusionnav::grid::Cell;
/// use fusionnav::global::metrics::turning_points;
/// let path = [Cell::new(0, 0), Cell::new(1, 0), Cell::new(2, 0), Cell::new(3, 1), Cell::new(4, 2)];
/// assert_eq!(turning_points(&path), vec![Cell::new(0, 0), Cell::new(2, 0), Cell::new(4, 2)]);
/// ```
pub fn turning_points(cells: &[Cell]) -> Vec<Cell> {
    let mut out: Vec<Cell> = Vec::new();
    for &c in cells {
        if out.last() == Some(&c) {
            continue;
        }
        if out.len() >= 2 {
            let a = out[out.len() - 2];
            let b = out[out.len() - 1];
            let cross = (b.x as i64 - a.x as i64) * (c.y as i64 - b.y as i64)
                - (b.y as i64 - a.y as i64) * (c.x as i64 - b.x as i64);
            let dot = (b.x as i64 - a.x as i64) * (c.x as i64 - b.x as i64)
                + (b.y as i64 - a.y as i64) * (c.y as i64 - b.y as i64);
            if cross == 0 && dot > 0 {
                out.pop();
            }
        }
        out.push(c);
    }
    out
}
