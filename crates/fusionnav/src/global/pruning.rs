//! The paper's directional six-neighbour pruning (section 3.1 (1), eq. 12-13, Table 1).
//!
//! The plane around the current node `s` is cut into eight 45-degree sectors by the angle
//! `alpha = atan2(y_t - y_s, x_t - x_s)` of the line to the target `t`, mapped to `[0, 360)`
//! degrees (eq. 12); sector `k` is `[45 k, 45 (k + 1))`. In sector `k` the two directions that
//! point away from the target, `n_(k+5)` and `n_(k+6)` (1-based, modulo 8), i.e. the direction
//! indices `(k + 4) % 8` and `(k + 5) % 8` of [`Direction::ALL`], are discarded (the set `N_r(P)`)
//! and the other six are kept (`N_e(P) = N(P) - N_r(P)`, eq. 13). Directions are `n1..n8` =
//! E, NE, N, NW, W, SW, S, SE, with y up, as everywhere in this crate.
//!
//! The sector is computed from the integer offsets exactly, without floating-point `atan2`, so
//! the sector edges are exact: `(1, 0)` is 0 degrees (sector 0), `(1, 1)` is exactly 45 degrees
//! (sector 1), `(0, 1)` is 90 degrees (sector 2), and so on.
//!
//! ```
//! use fusionnav::global::pruning::{discarded_directions, kept_directions, sector};
//! use fusionnav::grid::{Cell, Direction};
//! // Target up and to the right, below the diagonal: sector [0, 45).
//! let k = sector(Cell::new(2, 2), Cell::new(9, 4));
//! assert_eq!(k, 0);
//! assert_eq!(discarded_directions(k), [Direction::W, Direction::SW]);
//! assert_eq!(
//!     kept_directions(k),
//!     [Direction::E, Direction::NE, Direction::N, Direction::NW, Direction::S, Direction::SE]
//! );
//! // Exactly on the diagonal: 45 degrees opens sector 1.
//! assert_eq!(sector(Cell::new(0, 0), Cell::new(3, 3)), 1);
//! ```

use crate::grid::{Cell, Direction};

/// Number of sectors (45 degrees each).
pub const SECTORS: usize = 8;

/// The sector `k` in `0..8` of the direction from `from` to `to`: the angle
/// `alpha = atan2(to.y - from.y, to.x - from.x)` in `[0, 360)` degrees lies in
/// `[45 k, 45 (k + 1))` (paper eq. 12, rows of Table 1).
///
/// Exact for every integer offset (no floating point). When `from == to` the node is the target
/// itself and needs no expansion; the function then returns 0 (and callers should not prune).
///
/// ```
/// use fusionnav::global::pruning::sector;
/// use fusionnav::grid::Cell;
/// let o = Cell::new(5, 5);
/// assert_eq!(sector(o, Cell::new(6, 5)), 0); //   0 degrees
/// assert_eq!(sector(o, Cell::new(6, 6)), 1); //  45
/// assert_eq!(sector(o, Cell::new(5, 9)), 2); //  90
/// assert_eq!(sector(o, Cell::new(4, 6)), 3); // 135
/// assert_eq!(sector(o, Cell::new(0, 5)), 4); // 180
/// assert_eq!(sector(o, Cell::new(4, 4)), 5); // 225
/// assert_eq!(sector(o, Cell::new(5, 0)), 6); // 270
/// assert_eq!(sector(o, Cell::new(6, 4)), 7); // 315
/// assert_eq!(sector(o, Cell::new(9, 4)), 7); // about 346
/// ```
pub fn sector(from: Cell, to: Cell) -> usize {
    let dx = to.x as i64 - from.x as i64;
    let dy = to.y as i64 - from.y as i64;
    sector_of_offset(dx, dy)
}

/// [`sector`] of a signed offset `(dx, dy)` (y up); 0 for `(0, 0)`.
pub fn sector_of_offset(dx: i64, dy: i64) -> usize {
    // Rotate the offset by -90 degrees per quadrant until it lies in [0, 90): u > 0, v >= 0.
    let (quadrant, u, v) = if dx > 0 && dy >= 0 {
        (0, dx, dy)
    } else if dx <= 0 && dy > 0 {
        (1, dy, -dx)
    } else if dx < 0 && dy <= 0 {
        (2, -dx, -dy)
    } else if dx >= 0 && dy < 0 {
        (3, -dy, dx)
    } else {
        return 0; // (0, 0): the target itself
    };
    // Within the quadrant: [0, 45) when v < u, [45, 90) when v >= u (45 degrees exactly: v == u).
    2 * quadrant + usize::from(v >= u)
}

/// The two directions of sector `k` (taken modulo 8) that point away from the target and are
/// discarded: `N_r(P)` of Table 1, direction indices `(k + 4) % 8` and `(k + 5) % 8`, in
/// ascending `n` order as the table lists them.
///
/// ```
/// use fusionnav::global::pruning::discarded_directions;
/// use fusionnav::grid::Direction;
/// assert_eq!(discarded_directions(3), [Direction::E, Direction::SE]); // [135, 180): n1, n8
/// ```
pub fn discarded_directions(sector: usize) -> [Direction; 2] {
    let a = Direction::from_index(sector % SECTORS + 4);
    let b = Direction::from_index(sector % SECTORS + 5);
    if a.index() < b.index() {
        [a, b]
    } else {
        [b, a]
    }
}

/// The six directions of sector `k` (taken modulo 8) that are kept: `N_e(P)` of Table 1, in
/// ascending `n` order (the order the search expands them in).
///
/// ```
/// use fusionnav::global::pruning::kept_directions;
/// use fusionnav::grid::Direction::*;
/// assert_eq!(kept_directions(6), [E, NE, W, SW, S, SE]); // [270, 315): n1, n2, n5, n6, n7, n8
/// ```
pub fn kept_directions(sector: usize) -> [Direction; 6] {
    let mask = kept_mask(sector);
    let mut out = [Direction::E; 6];
    let mut n = 0;
    for d in Direction::ALL {
        if mask & (1 << d.index()) != 0 {
            out[n] = d;
            n += 1;
        }
    }
    out
}

/// The kept directions of sector `k` (modulo 8) as a bit mask: bit `i` set when
/// `Direction::from_index(i)` is kept. Six bits are set.
///
/// ```
/// use fusionnav::global::pruning::kept_mask;
/// assert_eq!(kept_mask(0), 0b1100_1111); // W (bit 4) and SW (bit 5) discarded
/// ```
#[inline]
pub const fn kept_mask(sector: usize) -> u8 {
    let k = sector % SECTORS;
    let discarded = (1u16 << ((k + 4) % 8)) | (1u16 << ((k + 5) % 8));
    !(discarded as u8)
}

#[cfg(test)]
mod tests {
    use super::*;
    use Direction::*;

    /// Table 1 of the paper, transcribed: (retained n-numbers, discarded n-numbers) per row.
    const TABLE_1: [([usize; 6], [usize; 2]); 8] = [
        ([1, 2, 3, 4, 7, 8], [5, 6]), // [0, 45)
        ([1, 2, 3, 4, 5, 8], [6, 7]), // [45, 90)
        ([1, 2, 3, 4, 5, 6], [7, 8]), // [90, 135)
        ([2, 3, 4, 5, 6, 7], [1, 8]), // [135, 180)
        ([3, 4, 5, 6, 7, 8], [1, 2]), // [180, 225)
        ([1, 4, 5, 6, 7, 8], [2, 3]), // [225, 270)
        ([1, 2, 5, 6, 7, 8], [3, 4]), // [270, 315)
        ([1, 2, 3, 6, 7, 8], [4, 5]), // [315, 360)
    ];

    fn n(i: usize) -> Direction {
        Direction::from_index(i - 1)
    }

    #[test]
    fn table_1_every_row() {
        for (k, (kept, discarded)) in TABLE_1.iter().enumerate() {
            assert_eq!(kept_directions(k), kept.map(n), "row {k} kept");
            assert_eq!(
                discarded_directions(k),
                discarded.map(n),
                "row {k} discarded"
            );
            let mask = kept_mask(k);
            assert_eq!(mask.count_ones(), 6);
            for d in kept.map(n) {
                assert_ne!(mask & (1 << d.index()), 0);
            }
        }
    }

    #[test]
    fn discarded_point_away_from_the_sector() {
        // The sector's bisector is at 45 k + 22.5 degrees; both discarded directions are more
        // than 135 degrees away from it, every kept one at most 112.5.
        for k in 0..8 {
            let bisector = 45.0 * k as f64 + 22.5;
            let away = |d: Direction| {
                let diff = (d.angle_deg() - bisector).rem_euclid(360.0);
                diff.min(360.0 - diff)
            };
            for d in discarded_directions(k) {
                assert!(away(d) > 135.0, "sector {k} discards {d:?}");
            }
            for d in kept_directions(k) {
                assert!(away(d) < 135.0, "sector {k} keeps {d:?}");
            }
        }
    }

    #[test]
    fn sector_edges_are_exact() {
        let o = Cell::new(10, 10);
        // Exact multiples of 45 degrees at several distances.
        for r in 1..=5u32 {
            let edges = [
                (Cell::new(10 + r, 10), 0),
                (Cell::new(10 + r, 10 + r), 1),
                (Cell::new(10, 10 + r), 2),
                (Cell::new(10 - r, 10 + r), 3),
                (Cell::new(10 - r, 10), 4),
                (Cell::new(10 - r, 10 - r), 5),
                (Cell::new(10, 10 - r), 6),
                (Cell::new(10 + r, 10 - r), 7),
            ];
            for (t, k) in edges {
                assert_eq!(sector(o, t), k, "target {t}");
            }
        }
        // Just below each edge (counter-clockwise) stays in the previous sector.
        assert_eq!(sector(o, Cell::new(14, 13)), 0);
        assert_eq!(sector(o, Cell::new(11, 14)), 1);
        assert_eq!(sector(o, Cell::new(6, 13)), 3);
        assert_eq!(sector(o, Cell::new(6, 9)), 4);
        assert_eq!(sector(o, Cell::new(9, 6)), 5);
        assert_eq!(sector(o, Cell::new(11, 6)), 6);
        assert_eq!(sector(o, Cell::new(14, 9)), 7);
        assert_eq!(sector(o, o), 0);
    }

    #[test]
    fn sector_agrees_with_atan2_off_the_edges() {
        for dx in -12i64..=12 {
            for dy in -12i64..=12 {
                if (dx, dy) == (0, 0) || dx == 0 || dy == 0 || dx.abs() == dy.abs() {
                    continue;
                }
                let alpha = (dy as f64).atan2(dx as f64).to_degrees().rem_euclid(360.0);
                let expected = (alpha / 45.0).floor() as usize;
                assert_eq!(sector_of_offset(dx, dy), expected, "({dx}, {dy})");
            }
        }
    }

    #[test]
    fn out_of_range_sectors_wrap() {
        assert_eq!(kept_directions(9), kept_directions(1));
        assert_eq!(discarded_directions(12), discarded_directions(4));
        assert_eq!(discarded_directions(8), [W, SW]);
    }
}
