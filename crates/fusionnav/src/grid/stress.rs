//! Maps built in code for the worst cases of the planners.

use crate::grid::{Cell, CellState, OccupancyGrid};

/// An open `n` x `n` map (`n >= 16`) whose goal, near the top right corner, is enclosed by a ring
/// of obstacles, with a start near the opposite corner: a search without a reachability check
/// expands every other cell before it can answer "no path".
///
/// ```
/// use fusionnav::grid::stress::walled_off_goal;
/// let (grid, start, goal) = walled_off_goal(64);
/// assert_eq!(grid.counts().occupied, 16);
/// assert!(!grid.is_blocked(start) && !grid.is_blocked(goal));
/// ```
pub fn walled_off_goal(n: u32) -> (OccupancyGrid, Cell, Cell) {
    let n = n.max(16);
    let mut grid = OccupancyGrid::new(n, n, 1.0).expect("a valid size");
    let goal = Cell::new(n - 10, n - 10);
    for d in 0..=4 {
        for (x, y) in [(d, 0), (d, 4), (0, d), (4, d)] {
            grid.set(
                Cell::new(goal.x - 2 + x, goal.y - 2 + y),
                CellState::Occupied,
            );
        }
    }
    (grid, Cell::new(5, 5), goal)
}
