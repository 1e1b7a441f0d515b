//! Line-of-sight shortcutting ("string pulling"): the post-processing counterpart of Theta*
//! (the paper's Table 2).
//!
//! Greedy from the start: from the current anchor, the path is followed cell by cell while the
//! straight segment from the anchor to the next path cell is collision-free on the clearance
//! grid ([`segment_is_free`]: every touched cell passable, corners
//! included); the last visible cell becomes a vertex and the next anchor. The step to the very
//! next path cell is always taken, visible or not (a segment of the input path is always
//! acceptable). Visibility along a path is not monotone, so this is "the farthest cell before the
//! first invisible one", which keeps the pass at O(path length x segment length); collinear
//! vertices are merged at the end. Every segment replaces the sub-path between its ends, so the
//! result is never longer than the input; start and goal are kept.
//!
//! ```
//! use fusionnav::global::smoothing::shortcut;
//! use fusionnav::grid::{Cell, CellState, OccupancyGrid};
//! let c = |x, y| Cell::new(x, y);
//! let mut grid = OccupancyGrid::new(5, 3, 1.0).unwrap();
//! grid.set(c(2, 1), CellState::Occupied);
//! grid.set(c(2, 0), CellState::Occupied);
//! // Around the wall (2, 0)-(2, 1) through (2, 2), without cutting its corners.
//! let path = [c(0, 0), c(1, 1), c(1, 2), c(2, 2), c(3, 2), c(4, 1), c(4, 0)];
//! assert_eq!(shortcut(&grid, &path), vec![c(0, 0), c(1, 2), c(3, 2), c(4, 0)]);
//! let path = [c(0, 2), c(1, 2), c(2, 2), c(3, 2), c(4, 1)];
//! assert_eq!(shortcut(&grid, &path), vec![c(0, 2), c(3, 2), c(4, 1)]);
//! ```

use super::{dedup, segment_is_free};
use crate::global::metrics::turning_points;
use crate::grid::{Cell, OccupancyGrid};

/// Shortcuts the cell path `cells` (start first) on `clear`, the grid new segments are checked
/// on (usually a [`clearance_grid`](super::clearance_grid)); returns the polyline's vertices.
/// See the [module docs](self).
pub fn shortcut(clear: &OccupancyGrid, cells: &[Cell]) -> Vec<Cell> {
    shortcut_with(clear, cells, None)
}

/// [`shortcut`] with a segment cost (on a costmap,
/// [`Costmap::segment_cost`](crate::grid::Costmap::segment_cost)): a shortcut is then taken only
/// when it costs no more than the part of the path it replaces (that part's steps summed), so the
/// result costs no more than the input.
pub fn shortcut_with(
    clear: &OccupancyGrid,
    cells: &[Cell],
    cost: Option<&dyn Fn(Cell, Cell) -> f64>,
) -> Vec<Cell> {
    let cells = dedup(cells);
    if cells.len() < 3 {
        return cells;
    }
    // Cost of the input path up to each cell.
    let along: Vec<f64> = match cost {
        Some(f) => std::iter::once(0.0)
            .chain(cells.windows(2).scan(0.0, |acc, w| {
                *acc += f(w[0], w[1]);
                Some(*acc)
            }))
            .collect(),
        None => Vec::new(),
    };
    let affordable = |a: usize, b: usize| match cost {
        Some(f) => f(cells[a], cells[b]) <= along[b] - along[a] + 1e-9,
        None => true,
    };
    let mut out = vec![cells[0]];
    let mut anchor = 0;
    while anchor + 1 < cells.len() {
        let mut j = anchor + 1;
        while j + 1 < cells.len()
            && segment_is_free(clear, cells[anchor], cells[j + 1])
            && affordable(anchor, j + 1)
        {
            j += 1;
        }
        out.push(cells[j]);
        anchor = j;
    }
    turning_points(&out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellState;

    fn c(x: u32, y: u32) -> Cell {
        Cell::new(x, y)
    }

    #[test]
    fn open_map_gives_one_segment() {
        let grid = OccupancyGrid::new(8, 8, 1.0).unwrap();
        let path: Vec<Cell> = (0..8)
            .map(|x| c(x, 0))
            .chain((1..8).map(|y| c(7, y)))
            .collect();
        assert_eq!(shortcut(&grid, &path), vec![c(0, 0), c(7, 7)]);
    }

    #[test]
    fn blocked_original_steps_are_still_taken() {
        // The path squeezes diagonally between two obstacles (a diagonal rule that allows it):
        // the original steps stay, even though their segments touch obstacle corners.
        let mut grid = OccupancyGrid::new(3, 3, 1.0).unwrap();
        grid.set(c(1, 0), CellState::Occupied);
        grid.set(c(0, 1), CellState::Occupied);
        let path = [c(0, 0), c(1, 1), c(2, 2)];
        assert_eq!(shortcut(&grid, &path), vec![c(0, 0), c(2, 2)]);
    }

    #[test]
    fn short_paths_pass_through() {
        let grid = OccupancyGrid::new(3, 3, 1.0).unwrap();
        assert_eq!(shortcut(&grid, &[c(0, 0), c(1, 1)]), vec![c(0, 0), c(1, 1)]);
        assert_eq!(shortcut(&grid, &[c(0, 0), c(0, 0)]), vec![c(0, 0)]);
        assert!(shortcut(&grid, &[]).is_empty());
    }
}
