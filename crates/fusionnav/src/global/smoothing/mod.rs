//! Post-processing of a grid path into a shorter polyline: the paper's turning-point folding
//! ([`fold`](mod@fold), section 3.1 (3), eq. 18-22, Figures 3-5) and line-of-sight shortcutting
//! ([`line_of_sight`](mod@line_of_sight), the Theta*-like post-processing of Table 2).
//!
//! # Collision model
//! Both smoothers check *new* segments on the **clearance grid** ([`clearance_grid`]): the map
//! inflated by the robot radius plus safety margin (the paper smooths "on the inflated obstacle
//! map"), in which the cells of the input path itself are passable again. A new segment is
//! accepted only when every cell it touches ([`supercover::supercover`], which includes both side
//! cells of any corner the segment passes exactly through) is passable there. Segments of the
//! input path are never re-checked: they are always acceptable, because the robot has to pass
//! there anyway (the search ran on the grid given, not on the inflated one, so inflation may
//! cover the path's own cells, and always covers its start and goal when they lie near a wall).
//!
//! Consequences, for a path whose cells are free on the grid given:
//! - every cell a smoothed segment touches is free on the grid given, and is either free on the
//!   inflated grid or a cell of the input path (or a free side cell of one of its diagonal steps);
//! - when the input path is free on the inflated grid (e.g. inflation 0), the smoothed path is
//!   free on the inflated grid;
//! - start and goal are kept, and the smoothed polyline is never longer than the input.
//!
//! ```
//! use fusionnav::global::smoothing::Smoothing;
//! use fusionnav::grid::{Cell, OccupancyGrid};
//! let grid = OccupancyGrid::new(6, 6, 1.0).unwrap();
//! let c = |x, y| Cell::new(x, y);
//! // An L-shaped path along two sides of an empty map: both smoothers pull it straight.
//! let cells: Vec<Cell> = (0..6).map(|y| c(0, 5 - y)).chain((1..6).map(|x| c(x, 0))).collect();
//! for method in [Smoothing::Fold, Smoothing::LineOfSight] {
//!     let s = method.apply(&grid, 0.0, &cells);
//!     assert_eq!(s.waypoints, vec![c(0, 5), c(5, 0)]);
//! }
//! let none = Smoothing::None.apply(&grid, 0.0, &cells);
//! assert_eq!(none.waypoints, vec![c(0, 5), c(0, 0), c(5, 0)]);
//! assert_eq!(none.cells, cells);
//! ```

pub mod fold;
pub mod line_of_sight;

use crate::global::metrics::turning_points;
use crate::grid::{Cell, CellState, Costmap, OccupancyGrid};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

pub use crate::grid::supercover::{self, segment_is_free, supercover};
pub use fold::fold;
pub use line_of_sight::shortcut;

/// Which post-processing turns the searched cell path into the final polyline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Smoothing {
    /// The paper's turning-point folding (section 3.1 (3), eq. 18-22): see [`fold`](mod@fold).
    #[default]
    Fold,
    /// Line-of-sight shortcutting ("string pulling", Table 2's Theta*-like post-processing):
    /// see [`line_of_sight`](mod@line_of_sight).
    LineOfSight,
    /// No smoothing: the polyline is the searched path's turning points.
    None,
}

impl Smoothing {
    /// Names as the CLI and config files spell them.
    pub const NAMES: [&'static str; 3] = ["fold", "line-of-sight", "none"];

    /// The name as the CLI spells it.
    ///
    /// ```
    /// use fusionnav::global::smoothing::Smoothing;
    /// assert_eq!(Smoothing::LineOfSight.name(), "line-of-sight");
    /// assert_eq!("fold".parse::<Smoothing>(), Ok(Smoothing::Fold));
    /// assert!("spline".parse::<Smoothing>().is_err());
    /// ```
    pub const fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// Smooths a cell path (consecutive cells 8-adjacent, start first) on `grid`, the grid the
    /// path was searched on, with new segments checked on `grid` inflated by `inflation_radius_m`
    /// metres (see the [module docs](self) for the collision model). A radius that is not a
    /// finite positive number checks on `grid` itself.
    pub fn apply(
        self,
        grid: &OccupancyGrid,
        inflation_radius_m: f64,
        cells: &[Cell],
    ) -> SmoothedPath {
        let inflate = inflation_radius_m.is_finite() && inflation_radius_m > 0.0;
        if self == Smoothing::None || !inflate {
            return self.apply_inflated(grid, grid, cells);
        }
        self.apply_inflated(grid, &grid.inflate(inflation_radius_m), cells)
    }

    /// [`apply_inflated`](Self::apply_inflated) without copying a grid: `inflated` is cleared
    /// along the path as [`clearance_grid`] would clear a copy, used, and put back as it was (for
    /// planners that keep the inflated map across queries).
    ///
    /// ```
    /// use fusionnav::global::smoothing::Smoothing;
    /// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
    /// let mut grid = OccupancyGrid::new(6, 3, 1.0).unwrap();
    /// grid.set(Cell::new(3, 2), CellState::Occupied);
    /// let mut inflated = grid.inflate(1.0);
    /// let before = inflated.clone();
    /// let path: Vec<Cell> = (0..6).map(|x| Cell::new(x, 1)).collect();
    /// let a = Smoothing::Fold.apply_in_place(&grid, &mut inflated, &path);
    /// assert_eq!(a, Smoothing::Fold.apply_inflated(&grid, &before, &path));
    /// assert_eq!(inflated, before);
    /// ```
    pub fn apply_in_place(
        self,
        grid: &OccupancyGrid,
        inflated: &mut OccupancyGrid,
        cells: &[Cell],
    ) -> SmoothedPath {
        let needs = clearance_cells(grid, inflated, cells);
        let saved: Vec<(Cell, CellState)> = needs.iter().map(|&c| (c, inflated.state(c))).collect();
        for &c in &needs {
            inflated.set(c, CellState::Free);
        }
        let out = self.apply_inflated(grid, inflated, cells);
        for &(c, state) in saved.iter().rev() {
            inflated.set(c, state);
        }
        out
    }

    /// Smooths a cell path searched on `costmap` (the [`Costmap`] of `grid`): new segments are
    /// checked on the grid of what the costmap blocks (inscribed, lethal, unknown unless
    /// allowed), with the path's own cells passable again as in [`clearance_grid`], and a
    /// shortcut is accepted only when it also costs no more ([`Costmap::segment_cost`]) than
    /// what it replaces ([`fold_with`](fold::fold_with),
    /// [`shortcut_with`](line_of_sight::shortcut_with)). So no new segment touches
    /// an inscribed or lethal cell the search did not pass, and the smoothed path is neither
    /// longer nor costlier than the searched one.
    pub fn apply_on_costmap(
        self,
        grid: &OccupancyGrid,
        costmap: &Costmap,
        cells: &[Cell],
    ) -> SmoothedPath {
        if self == Smoothing::None {
            return self.apply_inflated(grid, grid, cells);
        }
        // `clearance_grid` in place: the blocked grid is this call's own.
        let mut clear = costmap.blocked_grid(grid);
        for c in clearance_cells(grid, &clear, cells) {
            clear.set(c, CellState::Free);
        }
        let cost = |a: Cell, b: Cell| costmap.segment_cost(a, b);
        let waypoints = match self {
            Smoothing::Fold => fold::fold_with(&clear, &turning_points(cells), Some(&cost)),
            _ => line_of_sight::shortcut_with(&clear, cells, Some(&cost)),
        };
        SmoothedPath {
            cells: polyline_cells(grid, &waypoints),
            waypoints,
        }
    }

    /// [`apply`](Self::apply) with the inflated grid already at hand (`inflated` must have the
    /// size of `grid`; pass `grid` itself for no inflation).
    pub fn apply_inflated(
        self,
        grid: &OccupancyGrid,
        inflated: &OccupancyGrid,
        cells: &[Cell],
    ) -> SmoothedPath {
        let waypoints = match self {
            Smoothing::None => {
                return SmoothedPath {
                    waypoints: turning_points(cells),
                    cells: cells.to_vec(),
                }
            }
            Smoothing::Fold => {
                let clear = clearance_grid(grid, inflated, cells);
                fold(&clear, &turning_points(cells))
            }
            Smoothing::LineOfSight => {
                let clear = clearance_grid(grid, inflated, cells);
                shortcut(&clear, cells)
            }
        };
        SmoothedPath {
            cells: polyline_cells(grid, &waypoints),
            waypoints,
        }
    }
}

impl std::fmt::Display for Smoothing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Smoothing {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "fold" => Ok(Self::Fold),
            "line-of-sight" => Ok(Self::LineOfSight),
            "none" => Ok(Self::None),
            _ => Err(format!(
                "unknown smoothing `{s}` (expected one of: {})",
                Self::NAMES.join(", ")
            )),
        }
    }
}

/// A smoothed path.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct SmoothedPath {
    /// The polyline's vertices: start, every remaining turning point, goal.
    pub waypoints: Vec<Cell>,
    /// Every cell the polyline's segments touch, in order, consecutive duplicates removed (see
    /// [`polyline_cells`]); consecutive cells are 8-adjacent.
    pub cells: Vec<Cell>,
}

/// The cells [`clearance_grid`] makes passable: path cells and the side cells of its diagonal
/// steps that are blocked on `inflated` but free on `grid` (possibly repeated).
fn clearance_cells(grid: &OccupancyGrid, inflated: &OccupancyGrid, path: &[Cell]) -> Vec<Cell> {
    let same_size = grid.width() == inflated.width() && grid.height() == inflated.height();
    let inside = |c: Cell| c.x < grid.width() && c.y < grid.height();
    // The cells to clear: path cells and the side cells of diagonal steps, free on `grid`.
    let mut needs = Vec::new();
    let mut consider = |c: Cell| {
        if same_size && inside(c) && !grid.is_blocked(c) && inflated.is_blocked(c) {
            needs.push(c);
        }
    };
    for (i, &c) in path.iter().enumerate() {
        consider(c);
        if let Some(&n) = path.get(i + 1) {
            if c.x != n.x && c.y != n.y && c.x.abs_diff(n.x) == 1 && c.y.abs_diff(n.y) == 1 {
                consider(Cell::new(n.x, c.y));
                consider(Cell::new(c.x, n.y));
            }
        }
    }
    needs
}

/// The grid on which smoothers check new segments: `inflated`, with the cells of `path` made
/// passable again, and the side cells of the path's diagonal steps too; but only cells that are
/// passable on `grid` (the grid the path was searched on), so a real obstacle never becomes
/// passable. Borrows `inflated` when nothing needs clearing.
///
/// ```
/// use fusionnav::global::smoothing::clearance_grid;
/// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
/// let mut grid = OccupancyGrid::new(4, 3, 1.0).unwrap();
/// grid.set(Cell::new(3, 2), CellState::Occupied);
/// let inflated = grid.inflate(1.0);
/// let path = [Cell::new(0, 1), Cell::new(1, 1), Cell::new(2, 1), Cell::new(3, 1)];
/// let clear = clearance_grid(&grid, &inflated, &path);
/// assert_eq!(format!("{inflated:?}"), "..##\n...#\n....\n");
/// assert_eq!(format!("{clear:?}"), "..##\n....\n....\n");
/// ```
pub fn clearance_grid<'a>(
    grid: &OccupancyGrid,
    inflated: &'a OccupancyGrid,
    path: &[Cell],
) -> Cow<'a, OccupancyGrid> {
    let needs = clearance_cells(grid, inflated, path);
    if needs.is_empty() {
        return Cow::Borrowed(inflated);
    }
    let mut out = inflated.clone();
    for c in needs {
        out.set(c, CellState::Free);
    }
    Cow::Owned(out)
}

/// The cells of a polyline through cell centres: the [`supercover`](fn@supercover) of each
/// segment in order, consecutive duplicates removed (the vertex shared by two segments appears
/// once), so consecutive cells are 8-adjacent. A side cell that a segment only touches at a
/// corner and that is blocked on `grid` is left out (that happens only on diagonal steps of an
/// input path the diagonal rule let touch an obstacle's corner; the two cells around it stay
/// 8-adjacent); every other cell is kept. A cell touched by two segments near a sharp vertex may
/// appear twice, non-consecutively.
///
/// ```
/// use fusionnav::global::smoothing::polyline_cells;
/// use fusionnav::grid::{Cell, OccupancyGrid};
/// let grid = OccupancyGrid::new(4, 4, 1.0).unwrap();
/// let c = |x, y| Cell::new(x, y);
/// assert_eq!(
///     polyline_cells(&grid, &[c(0, 0), c(2, 0), c(2, 1)]),
///     vec![c(0, 0), c(1, 0), c(2, 0), c(2, 1)]
/// );
/// ```
pub fn polyline_cells(grid: &OccupancyGrid, waypoints: &[Cell]) -> Vec<Cell> {
    let mut out: Vec<Cell> = Vec::new();
    let inside = |c: Cell| c.x < grid.width() && c.y < grid.height();
    let mut push = |c: Cell| {
        if out.last() != Some(&c) {
            out.push(c);
        }
    };
    match waypoints {
        [] => {}
        [only] => push(*only),
        _ => {
            for w in waypoints.windows(2) {
                supercover::walk(w[0], w[1], |c, side| {
                    if !(side && inside(c) && grid.is_blocked(c)) {
                        push(c);
                    }
                    true
                });
            }
        }
    }
    out
}

/// Distance between two cell centres, in cells.
#[inline]
pub(crate) fn dist(a: Cell, b: Cell) -> f64 {
    let dx = a.x as f64 - b.x as f64;
    let dy = a.y as f64 - b.y as f64;
    dx.hypot(dy)
}

/// Consecutive duplicates removed.
pub(crate) fn dedup(cells: &[Cell]) -> Vec<Cell> {
    let mut out = cells.to_vec();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: u32, y: u32) -> Cell {
        Cell::new(x, y)
    }

    #[test]
    fn names_round_trip() {
        for s in [Smoothing::Fold, Smoothing::LineOfSight, Smoothing::None] {
            assert_eq!(s.name().parse::<Smoothing>(), Ok(s));
            assert_eq!(s.to_string(), s.name());
        }
        #[derive(Deserialize)]
        struct T {
            s: Smoothing,
        }
        let t: T = toml::from_str("s = \"line-of-sight\"").unwrap();
        assert_eq!(t.s, Smoothing::LineOfSight);
        assert!(toml::from_str::<T>("s = \"LineOfSight\"").is_err());
    }

    #[test]
    fn polyline_cells_skip_blocked_corner_sides() {
        let mut grid = OccupancyGrid::new(3, 3, 1.0).unwrap();
        grid.set(c(1, 0), CellState::Occupied);
        assert_eq!(
            polyline_cells(&grid, &[c(0, 0), c(1, 1)]),
            vec![c(0, 0), c(0, 1), c(1, 1)]
        );
        assert_eq!(polyline_cells(&grid, &[c(2, 2)]), vec![c(2, 2)]);
        assert!(polyline_cells(&grid, &[]).is_empty());
    }

    #[test]
    fn costmap_smoothing_neither_enters_inflation_nor_raises_the_cost() {
        use crate::grid::{Costmap, CostmapConfig};
        // A pillar in a room; the path goes around it close to the wall.
        let mut grid = OccupancyGrid::new(40, 30, 0.05).unwrap();
        for y in 10..20 {
            for x in 18..22 {
                grid.set(c(x, y), CellState::Occupied);
            }
        }
        let config = CostmapConfig {
            inflation_radius: Some(0.5),
            cost_scaling_factor: Some(4.0),
            ..CostmapConfig::default()
        };
        let costmap = Costmap::new(&grid, config.resolve(0.15, &grid).unwrap());
        let blocked = costmap.blocked_grid(&grid);
        // Left side down, along the bottom, up the right side: an L and a staircase.
        let mut cells: Vec<Cell> = (0..25).rev().map(|y| c(2, y + 3)).collect();
        cells.extend((3..37).map(|x| c(x, 3)));
        cells.extend((4..27).map(|y| c(36, y)));
        let cost = |pts: &[Cell]| -> f64 {
            pts.windows(2)
                .map(|w| costmap.segment_cost(w[0], w[1]))
                .sum()
        };
        for method in [Smoothing::Fold, Smoothing::LineOfSight] {
            let s = method.apply_on_costmap(&grid, &costmap, &cells);
            assert_eq!(s.waypoints.first(), cells.first());
            assert_eq!(s.waypoints.last(), cells.last());
            assert!(s.waypoints.len() < turning_points(&cells).len() + 1);
            for &p in &s.cells {
                assert!(
                    !blocked.is_blocked(p) || cells.contains(&p),
                    "{method}: {p}"
                );
            }
            let before = match method {
                Smoothing::Fold => cost(&turning_points(&cells)),
                _ => cost(&cells),
            };
            assert!(cost(&s.waypoints) <= before + 1e-6, "{method}");
            assert!(
                crate::global::polyline_length_cells(&s.waypoints)
                    <= crate::global::polyline_length_cells(&cells) + 1e-9
            );
        }
    }

    #[test]
    fn clearance_never_frees_real_obstacles() {
        let mut grid = OccupancyGrid::new(3, 3, 1.0).unwrap();
        grid.set(c(1, 0), CellState::Occupied);
        let inflated = grid.inflate(1.0);
        let path = [c(0, 0), c(1, 1), c(2, 2)];
        let clear = clearance_grid(&grid, &inflated, &path);
        assert!(clear.is_blocked(c(1, 0)));
        assert!(!clear.is_blocked(c(0, 0)) && !clear.is_blocked(c(1, 1)));
        assert!(
            !clear.is_blocked(c(0, 1)),
            "free side cell of a diagonal step"
        );
    }
}
