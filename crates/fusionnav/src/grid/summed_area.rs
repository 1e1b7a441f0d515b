//! Obstacle counts over rectangles in O(1).

use super::{Cell, OccupancyGrid};

/// Summed-area table of blocked cells: [`count`](Self::count) answers "how many blocked cells in
/// this rectangle" in constant time (used by the improved A*'s obstacle ratio, paper eq. 14).
///
/// ```
/// use fusionnav::grid::{Cell, CellState, OccupancyGrid, ObstacleCounts};
/// let mut grid = OccupancyGrid::new(4, 4, 1.0).unwrap();
/// grid.set(Cell::new(1, 1), CellState::Occupied);
/// grid.set(Cell::new(3, 2), CellState::Occupied);
/// let table = ObstacleCounts::new(&grid);
/// assert_eq!(table.count(Cell::new(0, 0), Cell::new(3, 3)), 2);
/// assert_eq!(table.count(Cell::new(3, 3), Cell::new(2, 0)), 1); // corners in any order
/// assert_eq!(table.ratio(Cell::new(1, 1), Cell::new(1, 1)), 1.0);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObstacleCounts {
    stride: usize,
    sums: Vec<u32>,
}

impl ObstacleCounts {
    /// The table of a grid's blocked cells (under its unknown policy).
    pub fn new(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width() as usize, grid.height() as usize);
        let stride = w + 1;
        let mut counts = Self {
            stride,
            sums: vec![0u32; stride * (h + 1)],
        };
        counts.recount_rows(grid, 0);
        counts
    }

    /// Brings the table up to date with `grid` (of the size it was built for) when only cells in
    /// rows `from_row` and above changed: those rows are recounted in place (the table's
    /// entries below them do not depend on them), with no allocation.
    pub fn recount_rows(&mut self, grid: &OccupancyGrid, from_row: u32) {
        let (w, h) = (grid.width() as usize, grid.height() as usize);
        let stride = self.stride;
        debug_assert_eq!(self.sums.len(), stride * (h + 1));
        for y in (from_row as usize).min(h)..h {
            let mut row = 0u32;
            for x in 0..w {
                row += grid.is_blocked_index(y * w + x) as u32;
                self.sums[(y + 1) * stride + x + 1] = self.sums[y * stride + x + 1] + row;
            }
        }
    }

    /// Blocked cells in the rectangle with corners `a` and `b` (inclusive, any order).
    #[inline]
    pub fn count(&self, a: Cell, b: Cell) -> u32 {
        let (x0, x1) = (a.x.min(b.x) as usize, a.x.max(b.x) as usize + 1);
        let (y0, y1) = (a.y.min(b.y) as usize, a.y.max(b.y) as usize + 1);
        let s = self.stride;
        self.sums[y1 * s + x1] + self.sums[y0 * s + x0]
            - self.sums[y0 * s + x1]
            - self.sums[y1 * s + x0]
    }

    /// Blocked cells in the rectangle divided by its area: the paper's P(n) (eq. 14).
    #[inline]
    pub fn ratio(&self, a: Cell, b: Cell) -> f64 {
        let area = (a.x.abs_diff(b.x) as f64 + 1.0) * (a.y.abs_diff(b.y) as f64 + 1.0);
        self.count(a, b) as f64 / area
    }
}
