//! A distance field kept up to date as cells become blocked or free, without a whole-map rebuild.
//!
//! # The capped field
//! [`DynamicDistanceField`] holds, for every cell, `min(d^2, cap^2)` in cells^2, `d` the exact
//! Euclidean distance from its centre to the nearest blocked cell's centre (what
//! [`DistanceField`] computes) and `cap` a distance in metres given at construction. Whoever reads
//! it must only need distances up to the cap (the DWA needs its collision radius plus its
//! clearance cap and its stopping distance, see
//! [`Knowledge::with_distance_cap`](crate::nav::Knowledge::with_distance_cap)); a value of
//! `cap` means "at least `cap`". Capping is what makes an update local: a cell whose blocked state
//! changes can only change the value of cells within `cap` of it.
//!
//! # An update (exact, windowed)
//! [`set`](DynamicDistanceField::set) changes the mask at once and queues the cell;
//! [`update`](DynamicDistanceField::update) brings the distances up to date:
//! 1. **Cleared cells** are grouped by tiles of `R = ceil(cap / resolution)` cells. For each group,
//!    every cell of its window (the group's bounding box grown by `R`) is recomputed exactly from
//!    the mask of the window grown by `R` again (every obstacle that can be within `cap` of a
//!    window cell), by the Felzenszwalb-Huttenlocher transform of [`DistanceField`] on that patch.
//! 2. **Newly blocked cells** can only lower distances: each one takes the minimum with its own
//!    squared distance over the disc of radius `cap` around it (`pi R^2` cells); a group for which
//!    that is dearer than the windowed recomputation is recomputed instead.
//!
//! Both steps are exact, so after any sequence of updates the field equals a full recomputation
//! capped at the same `cap` (a property test checks it). An infinite cap gives the exact field of
//! [`DistanceField`], rebuilt whole on every update (the old behaviour). This is an exact
//! windowed alternative to the incremental brushfire of B. Lau, C. Sprunk and W. Burgard
//! ("Efficient grid-based spatial representations for robot navigation in dynamic environments",
//! RAS 61(10), 2013), whose propagation of nearest obstacles is not always exact.
//!
//! ```
//! use fusionnav::grid::{Cell, DynamicDistanceField, OccupancyGrid};
//! let grid = OccupancyGrid::new(50, 50, 0.1).unwrap();
//! let mut f = DynamicDistanceField::new(&grid, 1.0); // distances up to 1 m
//! assert_eq!(f.field().at(Cell::new(10, 10)), 1.0); // nothing within the cap
//! f.set(Cell::new(10, 13), true);
//! let stats = f.update();
//! assert_eq!(stats.blocked, 1);
//! assert!((f.field().at(Cell::new(10, 10)) - 0.3).abs() < 1e-12);
//! f.set(Cell::new(10, 13), false);
//! f.update();
//! assert_eq!(f.field().at(Cell::new(10, 10)), 1.0);
//! ```

use super::distance_field::Buffers;
use super::{Cell, DistanceField, OccupancyGrid};
use std::collections::BTreeMap;

/// How many disc cells (a `min` each, vectorised) cost as much as one cell of a windowed
/// recomputation's source patch (two passes of the Felzenszwalb-Huttenlocher transform):
/// newly blocked cells of a group are lowered disc by disc unless their discs hold more than
/// this many times the patch's cells. Measured on the 4.4 M-cell Willow copy (a box's face of
/// 14 cells seen at once, reach 40 cells): its 69 k disc cells took 0.17 ms, the recomputation
/// of its window (a 28 k-cell patch) 0.47 ms, about 8 times as much per cell. (It was 2, which
/// recomputed windows that cost three times the discs.)
const RECOMPUTE_PER_DISC_CELL: f64 = 8.0;

/// What one [`DynamicDistanceField::update`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UpdateStats {
    /// Cells that became blocked.
    pub blocked: usize,
    /// Cells that became free.
    pub cleared: usize,
    /// Cells whose distance was recomputed or lowered (work done; a cell may count twice).
    pub cells_touched: usize,
    /// Whether the whole field was recomputed (an infinite cap).
    pub full: bool,
}

/// A capped Euclidean distance field updated locally (see the module docs).
#[derive(Clone, Debug)]
pub struct DynamicDistanceField {
    field: DistanceField,
    blocked: Vec<bool>,
    /// The cap in cells, squared (`f64::INFINITY` when uncapped).
    cap2: f64,
    /// `ceil(cap)` in cells (the grid's larger side when uncapped).
    reach: usize,
    cap_m: f64,
    /// Cells queued since the last update, and whether they were blocked then.
    queued_blocked: Vec<usize>,
    queued_cleared: Vec<usize>,
    scratch: Vec<f64>,
    line: Vec<f64>,
    buf: Buffers,
}

impl DynamicDistanceField {
    /// The field of a grid's blocked cells (under its unknown policy), distances capped at
    /// `cap_m` metres (`f64::INFINITY`, or a non-positive or NaN cap, for no cap).
    pub fn new(grid: &OccupancyGrid, cap_m: f64) -> Self {
        Self::from_mask(
            grid.width(),
            grid.height(),
            grid.resolution(),
            grid.blocked_mask(),
            cap_m,
        )
    }

    /// The field of the cells where `blocked` is true (row-major, `width * height`).
    pub fn from_mask(
        width: u32,
        height: u32,
        resolution: f64,
        blocked: Vec<bool>,
        cap_m: f64,
    ) -> Self {
        let mut field = DistanceField::from_mask(width, height, resolution, &blocked);
        let capped = cap_m.is_finite() && cap_m > 0.0;
        let side = width.max(height) as usize;
        let (cap2, reach, cap_m) = if capped {
            let c = cap_m / resolution;
            let reach = (c.ceil() as usize).min(side);
            (c * c, reach, cap_m)
        } else {
            (f64::INFINITY, side, f64::INFINITY)
        };
        if capped {
            for v in field.squared_cells_mut() {
                *v = v.min(cap2);
            }
        }
        Self {
            field,
            blocked,
            cap2,
            reach,
            cap_m,
            queued_blocked: Vec::new(),
            queued_cleared: Vec::new(),
            scratch: Vec::new(),
            line: Vec::new(),
            buf: Buffers::new(side.max(1)),
        }
    }

    /// The distances, for reading (the DWA reads them as from any [`DistanceField`]); a value of
    /// [`cap`](Self::cap) means at least that far.
    pub fn field(&self) -> &DistanceField {
        &self.field
    }

    /// The cap, m (`f64::INFINITY` when uncapped).
    pub fn cap(&self) -> f64 {
        self.cap_m
    }

    /// Whether the cell is blocked in the mask (queued changes included). Cells outside the grid
    /// are not.
    pub fn is_blocked(&self, cell: Cell) -> bool {
        self.index(cell).is_some_and(|i| self.blocked[i])
    }

    /// Whether the queue holds changes not yet applied by [`update`](Self::update).
    pub fn is_dirty(&self) -> bool {
        !(self.queued_blocked.is_empty() && self.queued_cleared.is_empty())
    }

    fn index(&self, cell: Cell) -> Option<usize> {
        (cell.x < self.field.width() && cell.y < self.field.height())
            .then(|| cell.y as usize * self.field.width() as usize + cell.x as usize)
    }

    /// Marks a cell blocked or free (cells outside the grid are ignored); returns whether its
    /// state changed. Distances change at the next [`update`](Self::update).
    pub fn set(&mut self, cell: Cell, blocked: bool) -> bool {
        let Some(i) = self.index(cell) else {
            return false;
        };
        if self.blocked[i] == blocked {
            return false;
        }
        self.blocked[i] = blocked;
        if blocked {
            self.queued_blocked.push(i);
        } else {
            self.queued_cleared.push(i);
        }
        true
    }

    /// Brings the distances up to date with every [`set`](Self::set) since the last update.
    pub fn update(&mut self) -> UpdateStats {
        let mut stats = UpdateStats::default();
        if !self.is_dirty() {
            return stats;
        }
        let mut blocked = std::mem::take(&mut self.queued_blocked);
        let mut cleared = std::mem::take(&mut self.queued_cleared);
        // A cell set and cleared again before the update is in both lists: count final states.
        stats.blocked = blocked.iter().filter(|&&i| self.blocked[i]).count();
        stats.cleared = cleared.iter().filter(|&&i| !self.blocked[i]).count();
        if !self.cap2.is_finite() {
            let (w, h, res) = (
                self.field.width(),
                self.field.height(),
                self.field.resolution(),
            );
            self.field = DistanceField::from_mask(w, h, res, &self.blocked);
            stats.full = true;
            stats.cells_touched = self.blocked.len();
        } else {
            let w = self.field.width() as usize;
            let tile = self.reach.max(8);
            // 1. Cleared cells: exact recomputation of their windows.
            for (x0, y0, x1, y1) in groups(&cleared, w, tile) {
                stats.cells_touched += self.recompute(x0, y0, x1, y1);
            }
            // 2. Newly blocked cells (still blocked): the disc minimum, or the window when dearer.
            blocked.retain(|&i| self.blocked[i]);
            let r = self.reach as f64;
            let disc = std::f64::consts::PI * r * r + 4.0 * r + 1.0;
            let groups_blocked = groups_with_members(&blocked, w, tile);
            for ((x0, y0, x1, y1), members) in groups_blocked {
                let window = self.patch_area(x0, y0, x1, y1);
                if members.len() as f64 * disc > RECOMPUTE_PER_DISC_CELL * window as f64 {
                    stats.cells_touched += self.recompute(x0, y0, x1, y1);
                } else {
                    for i in members {
                        stats.cells_touched += self.lower_disc(i);
                    }
                }
            }
        }
        blocked.clear();
        cleared.clear();
        self.queued_blocked = blocked;
        self.queued_cleared = cleared;
        stats
    }

    /// Cells of the source patch of the window of bounding box (x0, y0)..=(x1, y1).
    fn patch_area(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> usize {
        let (w, h) = (self.field.width() as usize, self.field.height() as usize);
        let r2 = 2 * self.reach;
        let sw = (x1 + r2).min(w - 1) + 1 - x0.saturating_sub(r2);
        let sh = (y1 + r2).min(h - 1) + 1 - y0.saturating_sub(r2);
        sw * sh
    }

    /// Lowers the distances around the newly blocked cell `i` to its own; returns cells visited.
    fn lower_disc(&mut self, i: usize) -> usize {
        let (w, h) = (self.field.width() as i64, self.field.height() as i64);
        let (cx, cy) = ((i as i64) % w, (i as i64) / w);
        let r = self.reach as i64;
        let cap2 = self.cap2;
        let f = self.field.squared_cells_mut();
        let mut n = 0;
        for dy in -r..=r {
            let y = cy + dy;
            if y < 0 || y >= h {
                continue;
            }
            let dy2 = (dy * dy) as f64;
            if dy2 > cap2 {
                continue;
            }
            let dx_max = ((cap2 - dy2).sqrt().floor() as i64).min(r);
            let (xa, xb) = ((cx - dx_max).max(0), (cx + dx_max).min(w - 1));
            let row = (y * w) as usize;
            // Branch-free (the compiler vectorises it): squared distances are exact integers.
            let mut dx = (xa - cx) as f64;
            for v in &mut f[row + xa as usize..=row + xb as usize] {
                *v = v.min(dx * dx + dy2);
                dx += 1.0;
            }
            n += (xb - xa + 1) as usize;
        }
        n
    }

    /// Recomputes exactly every cell within `reach` of the box (x0, y0)..=(x1, y1), from the
    /// mask within `2 reach`; returns the cells recomputed.
    fn recompute(&mut self, x0: usize, y0: usize, x1: usize, y1: usize) -> usize {
        let (w, h) = (self.field.width() as usize, self.field.height() as usize);
        let r = self.reach;
        // Window W (written) and source patch S (read).
        let (wx0, wy0, wx1, wy1) = (
            x0.saturating_sub(r),
            y0.saturating_sub(r),
            (x1 + r).min(w - 1),
            (y1 + r).min(h - 1),
        );
        let (sx0, sy0, sx1, sy1) = (
            wx0.saturating_sub(r),
            wy0.saturating_sub(r),
            (wx1 + r).min(w - 1),
            (wy1 + r).min(h - 1),
        );
        let (sw, sh) = (sx1 - sx0 + 1, sy1 - sy0 + 1);
        self.scratch.clear();
        self.scratch.resize(sw * sh, f64::INFINITY);
        self.line.clear();
        self.line.resize(sh, f64::INFINITY);
        // Columns of S.
        for x in sx0..=sx1 {
            for y in sy0..=sy1 {
                self.line[y - sy0] = if self.blocked[y * w + x] {
                    0.0
                } else {
                    f64::INFINITY
                };
            }
            self.buf.transform(&self.line[..sh]);
            for yy in 0..sh {
                self.scratch[yy * sw + (x - sx0)] = self.buf.d[yy];
            }
        }
        // Rows of W (over S's columns), written back capped.
        let cap2 = self.cap2;
        let f = self.field.squared_cells_mut();
        for y in wy0..=wy1 {
            let row = (y - sy0) * sw;
            self.buf.transform(&self.scratch[row..row + sw]);
            for x in wx0..=wx1 {
                f[y * w + x] = self.buf.d[x - sx0].min(cap2);
            }
        }
        (wx1 - wx0 + 1) * (wy1 - wy0 + 1)
    }
}

/// A bounding box of cells: (x0, y0, x1, y1), inclusive.
type BBox = (usize, usize, usize, usize);

/// Bounding boxes of the cells `indices` grouped by `tile x tile` tiles, in tile order
/// (deterministic).
fn groups(indices: &[usize], width: usize, tile: usize) -> Vec<BBox> {
    groups_with_members(indices, width, tile)
        .into_iter()
        .map(|(b, _)| b)
        .collect()
}

/// [`groups`] with the members of each group.
fn groups_with_members(indices: &[usize], width: usize, tile: usize) -> Vec<(BBox, Vec<usize>)> {
    let mut map: BTreeMap<(usize, usize), (BBox, Vec<usize>)> = BTreeMap::new();
    for &i in indices {
        let (x, y) = (i % width, i / width);
        let e = map
            .entry((y / tile, x / tile))
            .or_insert(((x, y, x, y), Vec::new()));
        let b = &mut e.0;
        b.0 = b.0.min(x);
        b.1 = b.1.min(y);
        b.2 = b.2.max(x);
        b.3 = b.3.max(y);
        e.1.push(i);
    }
    map.into_values().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The full recomputation, capped.
    fn full(w: u32, h: u32, mask: &[bool], cap_cells: f64) -> Vec<f64> {
        let f = DistanceField::from_mask(w, h, 1.0, mask);
        (0..mask.len())
            .map(|i| f.squared_cells_at_index(i).min(cap_cells * cap_cells))
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// After every batch of random set / clear updates the field equals a full recomputation
        /// capped at the same cap (and, uncapped, the exact field).
        #[test]
        fn equals_full_recomputation(
            w in 1u32..40,
            h in 1u32..40,
            cap in prop_oneof![Just(f64::INFINITY), 0.5f64..12.0],
            initial in proptest::collection::vec(any::<bool>(), 1600),
            density in 0u32..40,
            batches in proptest::collection::vec(
                proptest::collection::vec((0u32..40, 0u32..40, any::<bool>()), 0..30), 1..6),
        ) {
            let n = (w * h) as usize;
            let mask: Vec<bool> = initial[..n]
                .iter()
                .enumerate()
                .map(|(i, &b)| b && (i as u32 * 7919) % 40 < density)
                .collect();
            let mut f = DynamicDistanceField::from_mask(w, h, 1.0, mask.clone(), cap);
            let mut truth = mask;
            let cap_cells = if cap.is_finite() { cap } else { f64::INFINITY };
            prop_assert_eq!(f.field().squared_cells_at_index(0), full(w, h, &truth, cap_cells)[0]);
            for batch in batches {
                for (x, y, b) in batch {
                    let changed = f.set(Cell::new(x, y), b);
                    if x < w && y < h {
                        let i = (y * w + x) as usize;
                        prop_assert_eq!(changed, truth[i] != b);
                        truth[i] = b;
                    } else {
                        prop_assert!(!changed);
                    }
                }
                f.update();
                let want = full(w, h, &truth, cap_cells);
                for (i, want) in want.iter().enumerate() {
                    prop_assert_eq!(f.field().squared_cells_at_index(i), *want, "cell {}", i);
                }
            }
        }
    }

    #[test]
    fn a_lone_change_touches_only_its_neighbourhood() {
        let grid = OccupancyGrid::new(400, 400, 0.05).unwrap();
        let mut f = DynamicDistanceField::new(&grid, 0.5); // 10 cells
        f.set(Cell::new(200, 200), true);
        let s = f.update();
        assert!(!s.full && s.cells_touched <= 21 * 21, "{s:?}");
        f.set(Cell::new(200, 200), false);
        let s = f.update();
        assert_eq!((s.cleared, s.cells_touched), (1, 21 * 21));
        assert_eq!(f.field().at(Cell::new(200, 200)), 0.5);
    }
}
