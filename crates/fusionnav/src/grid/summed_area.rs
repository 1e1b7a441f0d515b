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

    /// Brings the table up to date with `grid` (of the size it was built for) when only cells
    /// at columns `from_col` and right of it, in rows `from_row` and above, changed: only the
    /// entries those cells count in (`x >= from_col`, `y >= from_row`) are recounted, each row
    /// starting from the unchanged count of its cells left of `from_col`
    /// (`sums[y + 1][from_col] - sums[y][from_col]`). Cost `(w - from_col) (h - from_row)`.
    pub fn recount_from(&mut self, grid: &OccupancyGrid, from_col: u32, from_row: u32) {
        let (w, h) = (grid.width() as usize, grid.height() as usize);
        let stride = self.stride;
        debug_assert_eq!(self.sums.len(), stride * (h + 1));
        let x0 = (from_col as usize).min(w);
        for y in (from_row as usize).min(h)..h {
            let (above, here) = (y * stride, (y + 1) * stride);
            let mut row = self.sums[here + x0] - self.sums[above + x0];
            for x in x0..w {
                row += grid.is_blocked_index(y * w + x) as u32;
                self.sums[here + x + 1] = self.sums[above + x + 1] + row;
            }
        }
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

    /// Brings the table up to date with `grid` (of the size it was built for) when only the
    /// cells `changed` may differ from the grid it last counted: each one's change (+1, 0 or -1,
    /// the old state read back from the table itself) is summed over their bounding box
    /// `[x0, x1] x [y0, y1]`, and every entry right of and above `(x0, y0)` gets the box's
    /// cumulative change at its clamped corner `(min(x, x1), min(y, y1))` added: the same
    /// `(w - x0) (h - y0)` entries as [`recount_from`](Self::recount_from), but by a plain add
    /// per entry (no read of the grid, no carried row sum), so it vectorises.
    pub fn apply_changes(&mut self, grid: &OccupancyGrid, changed: &[Cell]) {
        let (w, h) = (grid.width() as usize, grid.height() as usize);
        let inside = |c: &&Cell| (c.x as usize) < w && (c.y as usize) < h;
        let Some(first) = changed.iter().find(inside) else {
            return;
        };
        let (mut x0, mut y0, mut x1, mut y1) = (first.x, first.y, first.x, first.y);
        for c in changed.iter().filter(inside) {
            (x0, y0) = (x0.min(c.x), y0.min(c.y));
            (x1, y1) = (x1.max(c.x), y1.max(c.y));
        }
        let (x0, y0, x1, y1) = (x0 as usize, y0 as usize, x1 as usize, y1 as usize);
        let (bw, bh) = (x1 - x0 + 1, y1 - y0 + 1);
        // Each changed cell's change, then its 2-D prefix sum over the box.
        let mut delta = vec![0i32; bw * bh];
        for c in changed.iter().filter(inside) {
            let (x, y) = (c.x as usize, c.y as usize);
            let old = self.count(*c, *c) as i32;
            delta[(y - y0) * bw + (x - x0)] = grid.is_blocked_index(y * w + x) as i32 - old;
        }
        for y in 0..bh {
            let mut row = 0i32;
            for x in 0..bw {
                row += delta[y * bw + x];
                let above = if y > 0 { delta[(y - 1) * bw + x] } else { 0 };
                delta[y * bw + x] = row + above;
            }
        }
        let stride = self.stride;
        for y in y0..h {
            let d = &delta[(y.min(y1) - y0) * bw..][..bw];
            let row = &mut self.sums[(y + 1) * stride + x0 + 1..(y + 1) * stride + w + 1];
            let (boxed, beyond) = row.split_at_mut(bw);
            for (v, &dv) in boxed.iter_mut().zip(d) {
                *v = v.wrapping_add_signed(dv);
            }
            let last = d[bw - 1];
            for v in beyond {
                *v = v.wrapping_add_signed(last);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellState;
    use rand::{Rng, SeedableRng};

    #[test]
    fn recount_from_the_changed_corner_equals_a_new_table() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let states = [CellState::Free, CellState::Occupied, CellState::Unknown];
        let mut grid = OccupancyGrid::new(47, 39, 1.0).unwrap();
        let mut table = ObstacleCounts::new(&grid);
        for round in 0..50 {
            let (mut x0, mut y0) = (u32::MAX, u32::MAX);
            for _ in 0..rng.random_range(1..12) {
                let c = Cell::new(rng.random_range(0..47), rng.random_range(0..39));
                grid.set(c, states[rng.random_range(0..3)]);
                (x0, y0) = (x0.min(c.x), y0.min(c.y));
            }
            table.recount_from(&grid, x0, y0);
            assert_eq!(table, ObstacleCounts::new(&grid), "round {round}");
        }
    }

    #[test]
    fn applied_changes_equal_a_new_table() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let states = [CellState::Free, CellState::Occupied, CellState::Unknown];
        let mut grid = OccupancyGrid::new(53, 41, 1.0).unwrap();
        let mut table = ObstacleCounts::new(&grid);
        for round in 0..60 {
            // Listed cells may be unchanged, listed twice, or (the last) outside the grid.
            let mut changed = Vec::new();
            for _ in 0..rng.random_range(0..15) {
                let c = Cell::new(rng.random_range(0..53), rng.random_range(0..41));
                grid.set(c, states[rng.random_range(0..3)]);
                changed.push(c);
                if rng.random_range(0..4) == 0 {
                    changed.push(c);
                }
            }
            changed.push(Cell::new(60, 3));
            table.apply_changes(&grid, &changed);
            assert_eq!(table, ObstacleCounts::new(&grid), "round {round}");
        }
    }
}
