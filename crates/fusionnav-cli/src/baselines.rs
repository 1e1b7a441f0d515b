//! The grid planners of other crates on the same queries as ours, for `scen --compare` and the
//! `planners` bench: the `pathfinding` crate's A* on our exact graph (8-connected, no corner
//! cutting, fixed-point octile costs as our A* uses inside, so its lengths must be optimal) and
//! the `grid_pathfinding` crate's Jump Point Search on the same blocked cells (its own rules: its
//! lengths are checked and counted, not required to be optimal).

use fusionnav::global::astar::{DIAG_UNITS, UNIT};
use fusionnav::grid::{Cell, OccupancyGrid};
use grid_pathfinding::PathingGrid;
use grid_util::grid::ValueGrid;
use grid_util::point::Point;

const STRAIGHT: u64 = UNIT as u64;
const DIAGONAL: u64 = DIAG_UNITS as u64;

/// Length in cells of a path of 8-adjacent cells (1 straight, `sqrt(2)` diagonal).
pub fn path_length(cells: impl IntoIterator<Item = (i64, i64)>) -> f64 {
    let mut it = cells.into_iter();
    let Some(mut prev) = it.next() else {
        return 0.0;
    };
    let mut length = 0.0;
    for c in it {
        let (dx, dy) = ((c.0 - prev.0).abs(), (c.1 - prev.1).abs());
        let (lo, hi) = (dx.min(dy), dx.max(dy));
        length += (hi - lo) as f64 + lo as f64 * std::f64::consts::SQRT_2;
        prev = c;
    }
    length
}

/// `pathfinding::prelude::astar` on our graph: the path length in cells, `None` without a path.
/// Successors come from a fixed array on the stack (no allocation per node).
pub fn pathfinding_astar(grid: &OccupancyGrid, start: Cell, goal: Cell) -> Option<f64> {
    let free = |x: i64, y: i64| grid.is_passable(x, y);
    let (path, _) = pathfinding::prelude::astar(
        &start,
        |&c| {
            let (x, y) = (c.x as i64, c.y as i64);
            let mut out = [(Cell::default(), 0u64); 8];
            let mut n = 0;
            let (e, w, no, s) = (
                free(x + 1, y),
                free(x - 1, y),
                free(x, y + 1),
                free(x, y - 1),
            );
            let mut add = |ok: bool, dx: i64, dy: i64, cost: u64| {
                if ok {
                    out[n] = (Cell::new((x + dx) as u32, (y + dy) as u32), cost);
                    n += 1;
                }
            };
            add(e, 1, 0, STRAIGHT);
            add(w, -1, 0, STRAIGHT);
            add(no, 0, 1, STRAIGHT);
            add(s, 0, -1, STRAIGHT);
            add(e && no && free(x + 1, y + 1), 1, 1, DIAGONAL);
            add(w && no && free(x - 1, y + 1), -1, 1, DIAGONAL);
            add(w && s && free(x - 1, y - 1), -1, -1, DIAGONAL);
            add(e && s && free(x + 1, y - 1), 1, -1, DIAGONAL);
            out.into_iter().take(n)
        },
        |&c| {
            let (dx, dy) = (c.x.abs_diff(goal.x) as u64, c.y.abs_diff(goal.y) as u64);
            dx.max(dy) * STRAIGHT + dx.min(dy) * (DIAGONAL - STRAIGHT)
        },
        |&c| c == goal,
    )?;
    Some(path_length(path.iter().map(|c| (c.x as i64, c.y as i64))))
}

/// The `grid_pathfinding` crate's JPS over one grid (built once: its set-up is not timed).
pub struct GridPathfindingJps {
    grid: PathingGrid,
}

impl GridPathfindingJps {
    /// Its grid with our blocked cells (under the grid's unknown policy).
    pub fn new(grid: &OccupancyGrid) -> Self {
        let mut g = PathingGrid::new(grid.width() as usize, grid.height() as usize, false);
        for i in 0..grid.len() {
            if grid.is_blocked_index(i) {
                let c = grid.cell_of(i);
                g.set(c.x as i32, c.y as i32, true);
            }
        }
        g.generate_components();
        Self { grid: g }
    }

    /// Its path's length in cells, `None` without a path.
    pub fn plan(&self, start: Cell, goal: Cell) -> Option<f64> {
        let p = |c: Cell| Point::new(c.x as i32, c.y as i32);
        let path = self.grid.get_path_single_goal(p(start), p(goal), false)?;
        Some(path_length(path.iter().map(|q| (q.x as i64, q.y as i64))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fusionnav::grid::CellState;

    #[test]
    fn both_find_the_way_around_a_wall() {
        let mut grid = OccupancyGrid::new(6, 4, 1.0).unwrap();
        for y in 0..3 {
            grid.set(Cell::new(3, y), CellState::Occupied);
        }
        let (s, t) = (Cell::new(0, 0), Cell::new(5, 0));
        let expected = 5.0 + 3.0 * 2f64.sqrt(); // up, through the gap at the top, down
        let l = pathfinding_astar(&grid, s, t).unwrap();
        assert!((l - expected).abs() < 1e-9, "{l}");
        let l = GridPathfindingJps::new(&grid).plan(s, t).unwrap();
        assert!(l <= expected + 1e-9, "{l}");
        grid.set(Cell::new(3, 3), CellState::Occupied);
        assert_eq!(pathfinding_astar(&grid, s, t), None);
        assert_eq!(GridPathfindingJps::new(&grid).plan(s, t), None);
    }
}
