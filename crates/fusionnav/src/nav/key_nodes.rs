//! Key nodes (eq. 30): the sub-goals the local planner drives to, one after the other.

use crate::global::metrics::turning_points;
use crate::grid::{Cell, OccupancyGrid};

/// The key nodes of a global path, in world metres: every turning point of the path (a vertex
/// where its direction changes) and its last cell, in order; the first cell (where the robot
/// stands) is not one. Repeated and collinear vertices are dropped, so a cell path and its
/// turning-point polyline ([`Plan::waypoints`](crate::global::Plan::waypoints)) give the same key
/// nodes. Each node is the centre of its cell.
///
/// ```
/// use fusionnav::grid::{Cell, OccupancyGrid};
/// use fusionnav::nav::key_nodes;
/// let grid = OccupancyGrid::new(10, 10, 1.0).unwrap();
/// // East three cells, then north-east two: one turn at (3, 0).
/// let path: Vec<Cell> = [(0, 0), (1, 0), (2, 0), (3, 0), (4, 1), (5, 2)]
///     .iter()
///     .map(|&(x, y)| Cell::new(x, y))
///     .collect();
/// assert_eq!(key_nodes(&grid, &path), vec![(3.5, 0.5), (5.5, 2.5)]);
/// assert!(key_nodes(&grid, &path[..1]).is_empty());
/// ```
pub fn key_nodes(grid: &OccupancyGrid, path: &[Cell]) -> Vec<(f64, f64)> {
    turning_points(path)
        .into_iter()
        .skip(1)
        .map(|c| grid.cell_center(c))
        .collect()
}
