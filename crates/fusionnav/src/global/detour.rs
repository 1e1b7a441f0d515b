//! The improved A*'s detour guard: is there a path shorter than a limit, and which?
//!
//! [`ShorterPath::below`] runs the conventional A* (8-connected under a diagonal rule, the
//! octile heuristic, exact fixed-point costs) but stops as soon as the smallest `f` on the open
//! list reaches the limit: with a consistent heuristic every path through an open node then costs
//! at least the limit, so no shorter path exists. It expands only the nodes with `f < limit`,
//! so checking a path of length `L` against a bound `b` (limit `L / b`) costs less than a full
//! search, and nothing beyond the octile check when the path is near the straight line.
//!
//! ```
//! use fusionnav::global::detour::ShorterPath;
//! use fusionnav::grid::{Cell, DiagonalRule, OccupancyGrid};
//! let grid = OccupancyGrid::new(10, 3, 1.0).unwrap();
//! let mut check = ShorterPath::default();
//! let (s, g) = (Cell::new(0, 0), Cell::new(9, 0));
//! assert!(check.below(&grid, s, g, DiagonalRule::NoCornerCutting, 9.0).is_none());
//! let (cells, length) = check.below(&grid, s, g, DiagonalRule::NoCornerCutting, 9.5).unwrap();
//! assert_eq!((cells.len(), length), (10, 9.0));
//! ```

use super::astar::{Heuristic, DIAG_UNITS, UNIT};
use super::search::{SearchWorkspace, NO_PARENT};
use crate::grid::{Cell, DiagonalRule, Direction, OccupancyGrid};

/// A reusable bounded shortest-path search (see the [module docs](self)).
#[derive(Clone, Debug, Default)]
pub struct ShorterPath {
    workspace: SearchWorkspace,
    path: Vec<u32>,
    /// Nodes expanded by the last call.
    pub expanded: usize,
}

impl ShorterPath {
    /// The shortest path from `start` to `goal` and its length in cells, if it is shorter than
    /// `limit` cells; `None` when every path is at least `limit` long or none exists.
    pub fn below(
        &mut self,
        grid: &OccupancyGrid,
        start: Cell,
        goal: Cell,
        diagonal: DiagonalRule,
        limit: f64,
    ) -> Option<(Vec<Cell>, f64)> {
        self.expanded = 0;
        let limit_units = limit * UNIT;
        let h =
            |c: Cell| Heuristic::Octile.estimate_units(c.x.abs_diff(goal.x), c.y.abs_diff(goal.y));
        let ws = &mut self.workspace;
        ws.begin_query(grid.len());
        let root = grid.index(start) as u32;
        let target = grid.index(goal) as u32;
        ws.set(root, 0.0, NO_PARENT);
        ws.push(root, 0.0, h(start));
        while let Some(e) = ws.pop() {
            if e.g + h(grid.cell_of(e.state as usize)) >= limit_units {
                return None;
            }
            ws.close(e.state);
            self.expanded += 1;
            if e.state == target {
                ws.path_to(target, &mut self.path);
                let cells = self
                    .path
                    .iter()
                    .map(|&i| grid.cell_of(i as usize))
                    .collect();
                return Some((cells, e.g / UNIT));
            }
            let cell = grid.cell_of(e.state as usize);
            for dir in Direction::ALL {
                if let Some(next) = grid.step(cell, dir, diagonal) {
                    let step = if dir.is_diagonal() { DIAG_UNITS } else { UNIT };
                    ws.relax(grid.index(next) as u32, e.g + step, e.state, || h(next));
                }
            }
        }
        None
    }
}
