//! The paper's turning-point folding (section 3.1 (3), eq. 18-22, Figures 3-5), made precise.
//!
//! The paper folds each turning point of the path one grid cell at a time toward its *turning
//! direction* - the diagonal of the rectangle spanned by its two neighbouring nodes - until a
//! step is blocked, and finally replaces the folded corner by the diagonal of the "improvement
//! rectangle" (eq. 22). Its five stop conditions are listed in the text. This module implements
//! that on the polyline of the path's vertices, as follows.
//!
//! **Turning points** (eq. 18-19) are the interior vertices of the polyline where the direction
//! changes: the input waypoints, as [`turning_points`](crate::global::metrics::turning_points)
//! computes them.
//!
//! **Turning direction.** For a turning point `P` with previous vertex `Q` and next vertex `R`,
//! `d = (sign(Qx + Rx - 2 Px), sign(Qy + Ry - 2 Py))`: the unit grid step from `P` toward the
//! midpoint of `QR`, i.e. into the quadrant that the two segments `P -> Q` and `P -> R` open
//! (Figure 3: "determined by the quadrant in which the line segments connecting the turning point
//! to its adjacent upper and lower nodes are located"). For an L-shaped corner it is the diagonal
//! of the rectangle with corners `Q` and `R`.
//!
//! **Folding** (eq. 20). Candidates are `P^(m) = P + m d`, `m = 1, 2, ...`. The polyline
//! `Q -> P^(m) -> R` replaces `Q -> P -> R` when the candidate passes the stop conditions; the
//! last accepted candidate is the folded vertex. The conditions, checked in this order:
//! 1. `P^(m)` lies outside the map: stop;
//! 5. (collinearity) `P^(m)` lies on or beyond the line through `Q` and `R`: the corner is folded
//!    flat. If the segment `Q -> R` is collision-free, `P` is dropped (eq. 22: the diagonal of the
//!    improvement rectangle replaces the turning segment); otherwise stop;
//! 2. `P^(m)` is blocked on the clearance grid (the inflated map, eq. 21): stop;
//! 3. and 4. a new segment `Q -> P^(m)` or `P^(m) -> R` touches a blocked cell of the clearance
//!    grid; touching includes passing exactly through a cell corner, so a segment that would
//!    cross an obstacle corner or squeeze between two diagonal obstacle cells is rejected
//!    ([`supercover`](fn@super::supercover)): stop;
//! 5. `|Q P^(m)| + |P^(m) R|` is not shorter (by more than 1e-9 cells) than the best so far:
//!    further folding no longer reduces the local turning structure: stop. (The length is a
//!    convex function of `m`, so once it stops decreasing it never decreases again.)
//!
//! A turning point that is collinear with its neighbours (a straight pass or a spike) is dropped
//! at once: the segment `Q -> R` touches only cells its two parts already touched.
//!
//! **Sweeps.** The turning points are visited from the start to the goal, each with its *current*
//! neighbours (moves and drops take effect at once), and sweeps repeat until one changes nothing
//! (at most [`MAX_SWEEPS`]). Every accepted change strictly shortens the polyline, so the result
//! is never longer than the input; start and goal are never moved.
//!
//! ```
//! use fusionnav::global::smoothing::fold;
//! use fusionnav::grid::{Cell, CellState, OccupancyGrid};
//! let c = |x, y| Cell::new(x, y);
//! // An obstacle near the straight line from (0, 4) to (6, 0) keeps one corner.
//! let mut grid = OccupancyGrid::new(7, 5, 1.0).unwrap();
//! grid.set(c(3, 2), CellState::Occupied);
//! let folded = fold(&grid, &[c(0, 4), c(0, 0), c(6, 0)]);
//! assert_eq!(folded.first(), Some(&c(0, 4)));
//! assert_eq!(folded.last(), Some(&c(6, 0)));
//! // (2, 2) would be the next fold, but (2, 2) -> (6, 0) would touch the obstacle.
//! assert_eq!(folded, vec![c(0, 4), c(1, 1), c(6, 0)]);
//! ```

use super::{dedup, dist, segment_is_free};
use crate::global::metrics::polyline_length_cells;
use crate::grid::{Cell, OccupancyGrid};

/// Upper bound on the sweeps of [`fold`]; each sweep that changes something shortens the path,
/// so in practice a handful suffice.
pub const MAX_SWEEPS: usize = 1000;

/// Shortening below this (cells) does not count as a reduction (stop condition 5).
const EPS: f64 = 1e-9;

/// What folding one turning point does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fold {
    /// Nothing to fold.
    Keep,
    /// The vertex moves here.
    Move(Cell),
    /// The vertex is removed (the corner folded flat).
    Drop,
}

/// Folds the turning points of the polyline `waypoints` on `clear`, the grid new segments are
/// checked on (usually a [`clearance_grid`](super::clearance_grid)). See the
/// [module docs](self) for the exact procedure. Consecutive duplicates are removed first; the
/// result keeps the first and last point.
pub fn fold(clear: &OccupancyGrid, waypoints: &[Cell]) -> Vec<Cell> {
    fold_with(clear, waypoints, None)
}

/// [`fold`] with a segment cost (on a costmap, [`Costmap::segment_cost`](crate::grid::Costmap::segment_cost)):
/// a fold is then also stopped when the two new segments cost more than the two they replace,
/// and a corner is dropped only when the chord costs no more than its two sides (a vertex
/// collinear with its neighbours is still dropped: the path does not change). So the result
/// costs no more than the input, and is no longer.
pub fn fold_with(
    clear: &OccupancyGrid,
    waypoints: &[Cell],
    cost: Option<&dyn Fn(Cell, Cell) -> f64>,
) -> Vec<Cell> {
    let mut pts = dedup(waypoints);
    if pts.len() < 3 {
        return pts;
    }
    let before = polyline_length_cells(&pts);
    for _ in 0..MAX_SWEEPS {
        let mut changed = false;
        let mut i = 1;
        while i + 1 < pts.len() {
            match fold_vertex(clear, cost, pts[i - 1], pts[i], pts[i + 1]) {
                Fold::Keep => i += 1,
                Fold::Move(c) => {
                    pts[i] = c;
                    changed = true;
                    i += 1;
                }
                Fold::Drop => {
                    pts.remove(i);
                    if pts[i - 1] == pts[i] {
                        pts.remove(i);
                    }
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    debug_assert!(polyline_length_cells(&pts) <= before + EPS);
    pts
}

/// Folds the turning point `p` between `q` and `r` (stop conditions in the module docs).
fn fold_vertex(
    clear: &OccupancyGrid,
    cost: Option<&dyn Fn(Cell, Cell) -> f64>,
    q: Cell,
    p: Cell,
    r: Cell,
) -> Fold {
    let (qx, qy) = (q.x as i64, q.y as i64);
    let (px, py) = (p.x as i64, p.y as i64);
    let (rx, ry) = (r.x as i64, r.y as i64);
    // Side of a point relative to the directed line q -> r.
    let side = |x: i64, y: i64| -> i128 {
        (rx - qx) as i128 * (y - qy) as i128 - (ry - qy) as i128 * (x - qx) as i128
    };
    let s0 = side(px, py);
    if s0 == 0 {
        // Collinear: a straight pass or a spike; q -> r touches a subset of the cells.
        return Fold::Drop;
    }
    let (dx, dy) = ((qx + rx - 2 * px).signum(), (qy + ry - 2 * py).signum());
    if (dx, dy) == (0, 0) {
        return Fold::Keep;
    }
    // With a cost: what the corner costs now; no change may cost more.
    let budget = cost.map(|f| f(q, p) + f(p, r) + EPS);
    let affordable = |a: Cell, b: Option<Cell>| match (cost, budget) {
        (Some(f), Some(limit)) => match b {
            Some(b) => f(q, a) + f(a, b) <= limit,
            None => f(q, a) <= limit,
        },
        _ => true,
    };
    let mut best = p;
    let mut best_len = dist(q, p) + dist(p, r);
    let mut m: i64 = 1;
    loop {
        let (cx, cy) = (px + m * dx, py + m * dy);
        // 1. Outside the map.
        let Some(c) = clear.cell(cx, cy) else { break };
        // 5. Folded flat: on or beyond the chord q -> r.
        let s = side(cx, cy);
        if s == 0 || (s > 0) != (s0 > 0) {
            if segment_is_free(clear, q, r) && affordable(r, None) {
                return Fold::Drop;
            }
            break;
        }
        // 2. On an (inflated) obstacle.
        if clear.is_blocked(c) {
            break;
        }
        // 3, 4. New segments collide or cross an obstacle corner.
        if !segment_is_free(clear, q, c) || !segment_is_free(clear, c, r) {
            break;
        }
        // 5. No further reduction.
        let len = dist(q, c) + dist(c, r);
        if len >= best_len - EPS {
            break;
        }
        // With a cost: not dearer than the corner it replaces.
        if !affordable(c, Some(r)) {
            break;
        }
        best = c;
        best_len = len;
        m += 1;
    }
    if best == p {
        Fold::Keep
    } else {
        Fold::Move(best)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellState;

    fn c(x: u32, y: u32) -> Cell {
        Cell::new(x, y)
    }

    #[test]
    fn open_corner_folds_flat() {
        let grid = OccupancyGrid::new(10, 10, 1.0).unwrap();
        assert_eq!(
            fold(&grid, &[c(0, 9), c(0, 0), c(9, 0)]),
            vec![c(0, 9), c(9, 0)]
        );
        assert_eq!(
            fold(&grid, &[c(0, 0), c(9, 0), c(9, 9)]),
            vec![c(0, 0), c(9, 9)]
        );
    }

    #[test]
    fn blocked_first_step_keeps_the_corner() {
        let mut grid = OccupancyGrid::new(5, 5, 1.0).unwrap();
        grid.set(c(1, 1), CellState::Occupied);
        grid.set(c(1, 2), CellState::Occupied);
        grid.set(c(2, 1), CellState::Occupied);
        let path = [c(0, 4), c(0, 0), c(4, 0)];
        assert_eq!(fold(&grid, &path), path.to_vec());
    }

    #[test]
    fn corner_crossing_is_rejected() {
        // Folding (0, 0) flat would need (0, 2) -> (2, 0), which passes exactly through the
        // lower-left corner of the obstacle (1, 2): rejected, the corner stays.
        let mut grid = OccupancyGrid::new(3, 3, 1.0).unwrap();
        grid.set(c(1, 2), CellState::Occupied);
        let path = [c(0, 2), c(0, 0), c(2, 0)];
        assert_eq!(fold(&grid, &path), path.to_vec());
        grid.set(c(1, 2), CellState::Free);
        assert_eq!(fold(&grid, &path), vec![c(0, 2), c(2, 0)]);
    }

    #[test]
    fn collinear_and_duplicate_vertices_are_dropped() {
        let grid = OccupancyGrid::new(6, 6, 1.0).unwrap();
        assert_eq!(
            fold(&grid, &[c(0, 0), c(0, 0), c(2, 2), c(4, 4), c(4, 4)]),
            vec![c(0, 0), c(4, 4)]
        );
        // A spike out and back.
        assert_eq!(
            fold(&grid, &[c(0, 0), c(4, 0), c(2, 0)]),
            vec![c(0, 0), c(2, 0)]
        );
        assert_eq!(fold(&grid, &[c(1, 1), c(3, 1), c(1, 1)]), vec![c(1, 1)]);
        assert_eq!(fold(&grid, &[c(1, 1)]), vec![c(1, 1)]);
        assert!(fold(&grid, &[]).is_empty());
    }

    #[test]
    fn folds_toward_the_chord_until_blocked() {
        // Obstacle on the diagonal of the rectangle: the fold stops one step before it.
        let mut grid = OccupancyGrid::new(9, 9, 1.0).unwrap();
        grid.set(c(4, 4), CellState::Occupied);
        let out = fold(&grid, &[c(0, 8), c(0, 0), c(8, 0)]);
        assert_eq!(out.first(), Some(&c(0, 8)));
        assert_eq!(out.last(), Some(&c(8, 0)));
        assert!(
            out.len() >= 3,
            "the obstacle on the chord keeps a vertex: {out:?}"
        );
        for w in out.windows(2) {
            assert!(segment_is_free(&grid, w[0], w[1]), "{out:?}");
        }
        assert!(polyline_length_cells(&out) < 16.0);
    }
}
