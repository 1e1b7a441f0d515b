//! Every cell a straight segment between two cell centres touches.
//!
//! The walk is the exact grid traversal of Amanatides and Woo ("A Fast Voxel Traversal
//! Algorithm for Ray Tracing", Eurographics 1987) in integer arithmetic: from cell centre `a` to
//! cell centre `b`, the segment crosses the vertical cell boundaries at parameters
//! `(2i + 1) / (2 |dx|)` and the horizontal ones at `(2j + 1) / (2 |dy|)`; comparing
//! `(2i + 1) |dy|` with `(2j + 1) |dx|` tells which comes first. When they are equal the segment
//! passes *exactly through a cell corner*; it then touches all four cells around that corner, so
//! both side cells are reported as well as the diagonal one. A segment therefore never squeezes
//! between two obstacle cells that share only a corner (the paper's stop condition 4: "crosses an
//! obstacle corner"), and touching an obstacle's corner counts as touching the obstacle.
//!
//! ```
//! use fusionnav::grid::supercover::supercover;
//! use fusionnav::grid::Cell;
//! let c = |x, y| Cell::new(x, y);
//! // Through the corner between (0, 0) and (1, 1): both side cells are touched.
//! assert_eq!(supercover(c(0, 0), c(1, 1)), vec![c(0, 0), c(1, 0), c(0, 1), c(1, 1)]);
//! // A shallow segment crosses boundaries one at a time.
//! assert_eq!(
//!     supercover(c(0, 0), c(4, 1)),
//!     vec![c(0, 0), c(1, 0), c(2, 0), c(2, 1), c(3, 1), c(4, 1)]
//! );
//! ```

use crate::grid::{Cell, OccupancyGrid};

/// Walks the cells touched by the segment from the centre of `a` to the centre of `b`, in order
/// from `a`, calling `visit(cell, corner_side)` for each until it returns `false`.
/// `corner_side` is true for the two side cells the segment only touches at a corner it passes
/// exactly through. Returns false when `visit` stopped the walk.
///
/// Cells are yielded in an 8-connected order: at a corner `(x, y) -> (x + sx, y + sy)` the order
/// is `(x + sx, y)`, `(x, y + sy)`, `(x + sx, y + sy)`.
pub(crate) fn walk(a: Cell, b: Cell, mut visit: impl FnMut(Cell, bool) -> bool) -> bool {
    let (mut x, mut y) = (a.x as i64, a.y as i64);
    let dx = (b.x as i64 - x).abs();
    let dy = (b.y as i64 - y).abs();
    let sx = if b.x >= a.x { 1 } else { -1 };
    let sy = if b.y >= a.y { 1 } else { -1 };
    // Coordinates fit in u32, so the cells below lie in the bounding box of a and b.
    let cell = |x: i64, y: i64| Cell::new(x as u32, y as u32);
    if !visit(a, false) {
        return false;
    }
    let (mut i, mut j) = (0i64, 0i64);
    while i < dx || j < dy {
        // i128: (2i + 1) * dy can exceed i64 for coordinates near u32::MAX.
        let tx = (2 * i as i128 + 1) * dy as i128;
        let ty = (2 * j as i128 + 1) * dx as i128;
        match tx.cmp(&ty) {
            std::cmp::Ordering::Less => {
                x += sx;
                i += 1;
                if !visit(cell(x, y), false) {
                    return false;
                }
            }
            std::cmp::Ordering::Greater => {
                y += sy;
                j += 1;
                if !visit(cell(x, y), false) {
                    return false;
                }
            }
            std::cmp::Ordering::Equal => {
                if !visit(cell(x + sx, y), true) || !visit(cell(x, y + sy), true) {
                    return false;
                }
                x += sx;
                y += sy;
                i += 1;
                j += 1;
                if !visit(cell(x, y), false) {
                    return false;
                }
            }
        }
    }
    true
}

/// Every cell the segment from the centre of `a` to the centre of `b` touches, in order from `a`
/// to `b`, both included, each once; consecutive cells are 8-adjacent. A segment passing exactly
/// through a cell corner touches the two side cells of that corner too (see the
/// [module docs](self)).
///
/// ```
/// use fusionnav::grid::supercover::supercover;
/// use fusionnav::grid::Cell;
/// let c = |x, y| Cell::new(x, y);
/// assert_eq!(supercover(c(2, 2), c(2, 2)), vec![c(2, 2)]);
/// assert_eq!(supercover(c(2, 0), c(0, 0)), vec![c(2, 0), c(1, 0), c(0, 0)]);
/// assert_eq!(supercover(c(0, 0), c(2, 1)), vec![c(0, 0), c(1, 0), c(1, 1), c(2, 1)]);
/// // Exactly through the corners at (1, 1) and (2, 2) (in cell units from the lower-left).
/// assert_eq!(
///     supercover(c(0, 0), c(2, 2)),
///     vec![c(0, 0), c(1, 0), c(0, 1), c(1, 1), c(2, 1), c(1, 2), c(2, 2)]
/// );
/// ```
pub fn supercover(a: Cell, b: Cell) -> Vec<Cell> {
    let cap = a.x.abs_diff(b.x) as usize + a.y.abs_diff(b.y) as usize + 1;
    let mut out = Vec::with_capacity(cap.min(1 << 16));
    walk(a, b, |c, _| {
        out.push(c);
        true
    });
    out
}

/// Whether every cell the segment from the centre of `a` to the centre of `b` touches
/// ([`supercover`]) is inside `grid` and passable. False when `a` or `b` is outside the grid.
/// Stops at the first blocked cell; allocates nothing.
///
/// ```
/// use fusionnav::grid::supercover::segment_is_free;
/// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
/// let mut grid = OccupancyGrid::new(3, 3, 1.0).unwrap();
/// grid.set(Cell::new(1, 0), CellState::Occupied);
/// // The diagonal (0, 0) -> (1, 1) touches the obstacle's corner: not free.
/// assert!(!segment_is_free(&grid, Cell::new(0, 0), Cell::new(1, 1)));
/// assert!(segment_is_free(&grid, Cell::new(0, 1), Cell::new(2, 2)));
/// assert!(!segment_is_free(&grid, Cell::new(0, 0), Cell::new(5, 0)));
/// ```
pub fn segment_is_free(grid: &OccupancyGrid, a: Cell, b: Cell) -> bool {
    let inside = |c: Cell| c.x < grid.width() && c.y < grid.height();
    if !inside(a) || !inside(b) {
        return false;
    }
    walk(a, b, |c, _| !grid.is_blocked(c))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellState;

    fn c(x: u32, y: u32) -> Cell {
        Cell::new(x, y)
    }

    /// Brute force: a cell (as a closed unit square) is touched when the segment between the two
    /// centres comes within 1e-9 of it; sampled densely with exact-corner handling by distance.
    fn touched_brute(a: Cell, b: Cell) -> Vec<Cell> {
        let (ax, ay) = (a.x as f64 + 0.5, a.y as f64 + 0.5);
        let (bx, by) = (b.x as f64 + 0.5, b.y as f64 + 0.5);
        let mut out = Vec::new();
        for y in a.y.min(b.y)..=a.y.max(b.y) {
            for x in a.x.min(b.x)..=a.x.max(b.x) {
                // Distance from the segment to the square [x, x+1] x [y, y+1] is 0 iff the
                // segment intersects it; test by clipping (Liang-Barsky).
                let (mut t0, mut t1) = (0.0f64, 1.0f64);
                let (ddx, ddy) = (bx - ax, by - ay);
                let mut ok = true;
                for (p, q) in [
                    (-ddx, ax - x as f64),
                    (ddx, x as f64 + 1.0 - ax),
                    (-ddy, ay - y as f64),
                    (ddy, y as f64 + 1.0 - ay),
                ] {
                    if p == 0.0 {
                        if q < 0.0 {
                            ok = false;
                        }
                    } else {
                        let r = q / p;
                        if p < 0.0 {
                            t0 = t0.max(r);
                        } else {
                            t1 = t1.min(r);
                        }
                    }
                }
                if ok && t0 <= t1 + 1e-12 {
                    out.push(c(x, y));
                }
            }
        }
        out.sort();
        out
    }

    #[test]
    fn matches_brute_force_touching() {
        let o = c(6, 6);
        for x in 0..13 {
            for y in 0..13 {
                let b = c(x, y);
                let mut got = supercover(o, b);
                // 8-connected, ordered, no repeats.
                for w in got.windows(2) {
                    assert!(w[0].x.abs_diff(w[1].x) <= 1 && w[0].y.abs_diff(w[1].y) <= 1);
                    assert_ne!(w[0], w[1]);
                }
                assert_eq!(got.first(), Some(&o));
                assert_eq!(got.last(), Some(&b));
                got.sort();
                let n = got.len();
                got.dedup();
                assert_eq!(got.len(), n, "repeats for {b}");
                assert_eq!(got, touched_brute(o, b), "segment {o} -> {b}");
            }
        }
    }

    #[test]
    fn symmetric_as_sets() {
        for (a, b) in [
            (c(0, 0), c(7, 3)),
            (c(1, 5), c(4, 2)),
            (c(0, 0), c(4, 4)),
            (c(3, 0), c(0, 9)),
        ] {
            let mut f = supercover(a, b);
            let mut r = supercover(b, a);
            f.sort();
            r.sort();
            assert_eq!(f, r);
        }
    }

    #[test]
    fn corner_flags() {
        let mut flags = Vec::new();
        walk(c(0, 0), c(2, 2), |cell, side| {
            flags.push((cell, side));
            true
        });
        assert_eq!(
            flags,
            vec![
                (c(0, 0), false),
                (c(1, 0), true),
                (c(0, 1), true),
                (c(1, 1), false),
                (c(2, 1), true),
                (c(1, 2), true),
                (c(2, 2), false),
            ]
        );
    }

    #[test]
    fn never_squeezes_between_diagonal_obstacles() {
        let mut grid = OccupancyGrid::new(4, 4, 1.0).unwrap();
        grid.set(c(2, 1), CellState::Occupied);
        grid.set(c(1, 2), CellState::Occupied);
        assert!(!segment_is_free(&grid, c(0, 0), c(3, 3)));
        assert!(!segment_is_free(&grid, c(1, 1), c(2, 2)));
        assert!(segment_is_free(&grid, c(0, 0), c(3, 0)));
    }

    #[test]
    fn huge_coordinates_do_not_overflow() {
        let a = c(u32::MAX - 3, u32::MAX - 1);
        let b = c(u32::MAX, u32::MAX - 3);
        let cells = supercover(a, b);
        assert_eq!(cells.first(), Some(&a));
        assert_eq!(cells.last(), Some(&b));
    }
}
