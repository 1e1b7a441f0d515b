//! Exact Euclidean distance to the nearest obstacle, by the Felzenszwalb-Huttenlocher transform.

use super::{Cell, OccupancyGrid};

/// For every cell, the Euclidean distance in metres from its centre to the centre of the nearest
/// blocked cell (0 on blocked cells; `f64::INFINITY` everywhere when nothing is blocked). Cells
/// outside the grid are not obstacles. Exact, computed in O(cells) by two passes of the
/// Felzenszwalb-Huttenlocher 1-D squared distance transform (P. Felzenszwalb, D. Huttenlocher,
/// "Distance Transforms of Sampled Functions", Theory of Computing 8, 2012).
///
/// ```
/// use fusionnav::grid::{Cell, CellState, DistanceField, OccupancyGrid};
/// let mut grid = OccupancyGrid::new(5, 5, 0.1).unwrap();
/// grid.set(Cell::new(0, 0), CellState::Occupied);
/// let field = DistanceField::new(&grid);
/// assert_eq!(field.at(Cell::new(0, 0)), 0.0);
/// assert!((field.at(Cell::new(3, 4)) - 0.5).abs() < 1e-12); // 0.1 * sqrt(3^2 + 4^2)
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceField {
    width: u32,
    height: u32,
    resolution: f64,
    squared_cells: Vec<f64>,
}

impl DistanceField {
    /// The distance field of a grid's blocked cells (under its unknown policy).
    pub fn new(grid: &OccupancyGrid) -> Self {
        Self::from_mask(
            grid.width(),
            grid.height(),
            grid.resolution(),
            &grid.blocked_mask(),
        )
    }

    /// The distance field of the cells where `blocked` is true (row-major, `width * height`).
    pub fn from_mask(width: u32, height: u32, resolution: f64, blocked: &[bool]) -> Self {
        let (w, h) = (width as usize, height as usize);
        assert_eq!(blocked.len(), w * h, "mask size must match the grid");
        let mut f: Vec<f64> = blocked
            .iter()
            .map(|&b| if b { 0.0 } else { f64::INFINITY })
            .collect();
        let n = w.max(h);
        let mut buf = Buffers::new(n);
        // Columns, then rows.
        let mut line = vec![0.0; h];
        for x in 0..w {
            for y in 0..h {
                line[y] = f[y * w + x];
            }
            buf.transform(&line[..h]);
            for y in 0..h {
                f[y * w + x] = buf.d[y];
            }
        }
        for y in 0..h {
            buf.transform(&f[y * w..(y + 1) * w]);
            f[y * w..(y + 1) * w].copy_from_slice(&buf.d[..w]);
        }
        Self {
            width,
            height,
            resolution,
            squared_cells: f,
        }
    }

    /// Distance in metres from a cell's centre to the nearest blocked cell's centre.
    #[inline]
    pub fn at(&self, cell: Cell) -> f64 {
        self.at_index(cell.y as usize * self.width as usize + cell.x as usize)
    }

    /// Distance in metres for the cell with this row-major index.
    #[inline]
    pub fn at_index(&self, index: usize) -> f64 {
        self.squared_cells[index].sqrt() * self.resolution
    }

    /// Squared distance in cells (exact integers as f64) for the cell with this index.
    #[inline]
    pub fn squared_cells_at_index(&self, index: usize) -> f64 {
        self.squared_cells[index]
    }

    /// Distance in metres at a world-aligned point given in fractional cell units, read from the
    /// cell containing it; `None` outside the grid.
    pub fn at_grid_point(&self, gx: f64, gy: f64) -> Option<f64> {
        if !(gx >= 0.0 && gy >= 0.0 && gx < self.width as f64 && gy < self.height as f64) {
            return None;
        }
        Some(self.at(Cell::new(gx as u32, gy as u32)))
    }

    /// The squared distances (cells^2), row-major, for in-place updates by the dynamic field.
    pub(super) fn squared_cells_mut(&mut self) -> &mut [f64] {
        &mut self.squared_cells
    }

    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// Columns.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Rows.
    pub fn height(&self) -> u32 {
        self.height
    }
}

/// Scratch space of the 1-D transform.
#[derive(Clone, Debug)]
pub(super) struct Buffers {
    pub(super) d: Vec<f64>,
    v: Vec<usize>,
    z: Vec<f64>,
}

impl Buffers {
    pub(super) fn new(n: usize) -> Self {
        Self {
            d: vec![0.0; n],
            v: vec![0; n],
            z: vec![0.0; n + 1],
        }
    }

    /// Lower envelope of parabolas rooted at finite samples of `f`; writes `d[q] = min_p (q-p)^2 + f(p)`.
    pub(super) fn transform(&mut self, f: &[f64]) {
        let n = f.len();
        let mut k: usize = 0;
        let mut any = false;
        for q in 0..n {
            if !f[q].is_finite() {
                continue;
            }
            if !any {
                any = true;
                self.v[0] = q;
                self.z[0] = f64::NEG_INFINITY;
                self.z[1] = f64::INFINITY;
                k = 0;
                continue;
            }
            loop {
                let p = self.v[k];
                let s = ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64))
                    / (2.0 * (q as f64 - p as f64));
                if s <= self.z[k] && k > 0 {
                    k -= 1;
                    continue;
                }
                if s <= self.z[k] {
                    // k == 0 and the new parabola dominates everywhere.
                    self.v[0] = q;
                    self.z[0] = f64::NEG_INFINITY;
                    self.z[1] = f64::INFINITY;
                    break;
                }
                k += 1;
                self.v[k] = q;
                self.z[k] = s;
                self.z[k + 1] = f64::INFINITY;
                break;
            }
        }
        if !any {
            self.d[..n].fill(f64::INFINITY);
            return;
        }
        let mut k = 0;
        for q in 0..n {
            while self.z[k + 1] < q as f64 {
                k += 1;
            }
            let p = self.v[k];
            let dq = q as f64 - p as f64;
            self.d[q] = dq * dq + f[p];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellState;

    fn brute(grid: &OccupancyGrid) -> Vec<f64> {
        let obstacles: Vec<Cell> = (0..grid.len())
            .filter(|&i| grid.is_blocked_index(i))
            .map(|i| grid.cell_of(i))
            .collect();
        (0..grid.len())
            .map(|i| {
                let c = grid.cell_of(i);
                obstacles
                    .iter()
                    .map(|o| {
                        let dx = o.x as f64 - c.x as f64;
                        let dy = o.y as f64 - c.y as f64;
                        dx * dx + dy * dy
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .collect()
    }

    #[test]
    fn matches_brute_force_on_pseudo_random_grids() {
        let mut seed = 12345u64;
        for trial in 0..40 {
            let (w, h) = (1 + trial % 13, 1 + (trial * 7) % 11);
            let mut grid = OccupancyGrid::new(w, h, 1.0).unwrap();
            for i in 0..grid.len() {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                if (seed >> 33) % 100 < (trial as u64 * 3) % 60 {
                    let c = grid.cell_of(i);
                    grid.set(c, CellState::Occupied);
                }
            }
            let field = DistanceField::new(&grid);
            for (i, want) in brute(&grid).into_iter().enumerate() {
                assert_eq!(
                    field.squared_cells_at_index(i),
                    want,
                    "trial {trial} cell {i}"
                );
            }
        }
    }
}
