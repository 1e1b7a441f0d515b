//! The range sensor and what the robot knows.
//!
//! The sensor sees, from the robot's centre, every cell whose centre lies within
//! [`RobotConfig::sensor_range`](super::scenario::RobotConfig::sensor_range) metres and in line of
//! sight, and every moving obstacle whose nearest point is within range and which is in line of
//! sight ([`MoverVisibility`]: by default in the robust profile, any of its centre and the two
//! points `0.9 r` to either side of it across the line of sight, a laser scanner's view of a disc;
//! in the paper profile, its centre). Lines of sight are cast on the *true* static world
//! ([`is_visible`]); moving obstacles do not hide anything.
//!
//! The given map is trusted: seeing a cell can only add an obstacle the map lacked (the unknown
//! static obstacles); it never clears one. So sensing only ever needs to look at the unknown
//! obstacle cells not yet seen, which is what the episode runner does (equivalent to scanning
//! every cell in range, and much cheaper).
//!
//! What the robot makes of what it sees is its [`Knowledge`](crate::nav::Knowledge), beside the
//! navigator that reads it.

use crate::geom::Point;
use crate::grid::{Cell, OccupancyGrid};
use serde::{Deserialize, Serialize};

pub use crate::geom::raycast::is_visible;

/// How the sensor tells whether a moving obstacle (a disc) is in line of sight, the `[sim]`
/// table's `mover_visibility`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MoverVisibility {
    /// Its centre is in line of sight (the paper profile's default, and fusionnav's sensor
    /// before session 16).
    Centre,
    /// Its centre, or a point `0.9 r` to either side of it across the line of sight, is: part of
    /// the disc faces the robot, as a laser scanner sees it (the robust profile's default).
    Silhouette,
}

impl std::str::FromStr for MoverVisibility {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "centre" => Ok(Self::Centre),
            "silhouette" => Ok(Self::Silhouette),
            _ => Err(format!(
                "unknown mover visibility `{s}`: expected centre or silhouette"
            )),
        }
    }
}

impl MoverVisibility {
    /// Whether the disc at `centre` with `radius` is seen from `from` on `grid`.
    ///
    /// ```
    /// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
    /// use fusionnav::sim::sensor::MoverVisibility;
    /// let mut grid = OccupancyGrid::new(6, 6, 1.0).unwrap();
    /// grid.set(Cell::new(3, 2), CellState::Occupied);
    /// // Its centre is hidden behind the wall cell, its upper side is not.
    /// let (from, centre) = ((0.5, 2.5), (4.5, 2.9));
    /// assert!(!MoverVisibility::Centre.sees(&grid, from, centre, 0.5));
    /// assert!(MoverVisibility::Silhouette.sees(&grid, from, centre, 0.5));
    /// ```
    pub fn sees(self, grid: &OccupancyGrid, from: Point, centre: Point, radius: f64) -> bool {
        if is_visible(grid, from, centre, None) {
            return true;
        }
        if self == Self::Centre {
            return false;
        }
        let (dx, dy) = (centre.0 - from.0, centre.1 - from.1);
        let d = dx.hypot(dy);
        if d <= 1e-12 {
            return false;
        }
        let (px, py) = (-dy / d * 0.9 * radius, dx / d * 0.9 * radius);
        [1.0, -1.0]
            .into_iter()
            .any(|k| is_visible(grid, from, (centre.0 + k * px, centre.1 + k * py), None))
    }
}

/// Whether every edge neighbour of `cell` is blocked on `grid` or off it. A line of sight
/// ([`is_visible`]) to such a cell is then false unless it starts in the cell or one of its eight neighbours:
/// the traversal steps along edges, checking each cell it enters, and diagonally only where one
/// of the two cells beside the step is free; so the sim skips these rays.
///
/// ```
/// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
/// use fusionnav::sim::sensor::enclosed;
/// let mut grid = OccupancyGrid::new(5, 5, 1.0).unwrap();
/// for c in [(2, 1), (1, 2), (3, 2), (2, 3)] {
///     grid.set(Cell::new(c.0, c.1), CellState::Occupied);
/// }
/// assert!(enclosed(&grid, Cell::new(2, 2)) && !enclosed(&grid, Cell::new(2, 1)));
/// assert!(enclosed(&OccupancyGrid::new(1, 1, 1.0).unwrap(), Cell::new(0, 0)));
/// ```
pub fn enclosed(grid: &OccupancyGrid, cell: Cell) -> bool {
    let (x, y) = (cell.x as i64, cell.y as i64);
    [(x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)]
        .into_iter()
        .all(|(nx, ny)| !grid.contains(nx, ny) || grid.is_blocked(Cell::new(nx as u32, ny as u32)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellState;

    #[test]
    fn no_sight_line_reaches_an_enclosed_cell_from_afar() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut checked = 0;
        for _ in 0..60 {
            let (w, h) = (rng.random_range(3..24u32), rng.random_range(3..24u32));
            let mut grid = OccupancyGrid::new(w, h, 0.5).unwrap();
            for _ in 0..(w * h) / 2 {
                let c = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
                grid.set(c, CellState::Occupied);
            }
            for _ in 0..1000 {
                let c = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
                if !enclosed(&grid, c) {
                    continue;
                }
                // Random points, and points on cell corners and edges (the traversal's ties).
                let mut coord = |n: u32| {
                    let v = rng.random_range(0.0..n as f64 * 0.5);
                    if rng.random_bool(0.5) {
                        (v * 2.0).round() / 2.0
                    } else {
                        v
                    }
                };
                let from = (coord(w), coord(h));
                let (fx, fy) = grid.world_to_grid(from.0, from.1);
                let near = (c.x as f64 - fx.floor()).abs() <= 1.0
                    && (c.y as f64 - fy.floor()).abs() <= 1.0;
                if !near {
                    checked += 1;
                    let to = grid.cell_center(c);
                    assert!(!is_visible(&grid, from, to, Some(c)), "{from:?} -> {c:?}");
                }
            }
        }
        assert!(checked > 1000, "only {checked} cases");
    }

    #[test]
    fn corners_block_only_when_both_sides_do() {
        let mut grid = OccupancyGrid::new(4, 4, 1.0).unwrap();
        grid.set(Cell::new(1, 0), CellState::Occupied);
        assert!(is_visible(&grid, (0.5, 0.5), (2.5, 2.5), None));
        grid.set(Cell::new(0, 1), CellState::Occupied);
        assert!(!is_visible(&grid, (0.5, 0.5), (2.5, 2.5), None));
    }

    #[test]
    fn symmetric_on_random_grids() {
        let mut seed = 7u64;
        let mut grid = OccupancyGrid::new(15, 15, 1.0).unwrap();
        for i in 0..grid.len() {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            if (seed >> 33) % 5 == 0 {
                let c = grid.cell_of(i);
                grid.set(c, CellState::Occupied);
            }
        }
        let free: Vec<Cell> = (0..grid.len())
            .filter(|&i| !grid.is_blocked_index(i))
            .map(|i| grid.cell_of(i))
            .collect();
        let mut visible = 0;
        for (n, &a) in free.iter().enumerate().step_by(7) {
            for &b in free.iter().skip(n % 3).step_by(5) {
                let (pa, pb) = (grid.cell_center(a), grid.cell_center(b));
                let ab = is_visible(&grid, pa, pb, None);
                assert_eq!(ab, is_visible(&grid, pb, pa, None), "{a} {b}");
                visible += ab as usize;
            }
        }
        assert!(visible > 0);
    }

    #[test]
    fn segments_off_the_map_are_blocked() {
        let grid = OccupancyGrid::new(3, 3, 1.0).unwrap();
        assert!(!is_visible(&grid, (0.5, 0.5), (5.0, 0.5), None));
        assert!(!is_visible(&grid, (f64::NAN, 0.5), (1.0, 0.5), None));
    }
}
