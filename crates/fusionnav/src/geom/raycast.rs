//! The one grid raycast: the cell-by-cell traversal of Amanatides and Woo ("A Fast Voxel
//! Traversal Algorithm for Ray Tracing", Eurographics 1987) in floating point, in grid units.
//!
//! A [`GridRay`] starts in the cell holding its start point and steps into the next cell across
//! the edge the ray crosses first; its parameter `t` advances by `1 / |d|` per cell boundary on
//! each axis (`d` the direction in cells). Callers decide what a step means: the simulated
//! sensor's line of sight ([`is_visible`]) takes corner crossings
//! diagonally ([`GridRay::at_corner`], [`GridRay::step_corner`]); the laser scan
//! ([`cast_static`](crate::sim::scan::cast_static), the marking and clearing of
//! [`ScanMarks`](crate::sim::scan::ScanMarks)) always steps across an edge.
//!
//! The smoothing's [`supercover`](mod@crate::grid::supercover) walk is not this ray: it
//! runs between two cell *centres* in exact integer arithmetic, so it finds every corner a
//! segment passes through without a tolerance; floating point would decide some corners of long
//! segments the other way and change smoothed paths.
//!
//! ```
//! use fusionnav::geom::GridRay;
//! // From (0.5, 0.5) towards +x, a little up: two cells right, one up, one right.
//! let mut ray = GridRay::new((0.5, 0.5), (1.0, 0.3));
//! let mut cells = vec![ray.cell()];
//! for _ in 0..4 {
//!     ray.step();
//!     cells.push(ray.cell());
//! }
//! assert_eq!(cells, vec![(0, 0), (1, 0), (2, 0), (2, 1), (3, 1)]);
//! assert_eq!(ray.exit(), 3.5); // it leaves (3, 1) across x = 4, at t = 3.5
//! ```

use super::Point;
use crate::grid::{Cell, OccupancyGrid};

/// The state of a ray walking a grid cell by cell (see the [module docs](self)). Cells may lie
/// off any grid; the caller checks them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridRay {
    x: i64,
    y: i64,
    step_x: i64,
    step_y: i64,
    /// Ray parameter at which the next vertical (x) and horizontal (y) cell boundary is crossed.
    t_max_x: f64,
    t_max_y: f64,
    /// Parameter between two boundaries on each axis.
    t_delta_x: f64,
    t_delta_y: f64,
}

impl GridRay {
    /// A ray from `start` (grid units: cells from the grid's lower-left corner, as
    /// [`OccupancyGrid::world_to_grid`](crate::grid::OccupancyGrid::world_to_grid) gives) along
    /// `dir` (grid units; its length sets the unit of the parameter: a unit vector measures it in
    /// cells, the segment's own extent measures it as 0..1 along the segment). A zero component
    /// never crosses a boundary on that axis. `start` must be finite.
    pub fn new(start: (f64, f64), dir: (f64, f64)) -> Self {
        let (x, y) = (start.0.floor() as i64, start.1.floor() as i64);
        let axis = |p: f64, c: i64, d: f64| -> (f64, f64) {
            if d > 0.0 {
                ((c as f64 + 1.0 - p) / d, 1.0 / d)
            } else if d < 0.0 {
                ((p - c as f64) / -d, -1.0 / d)
            } else {
                (f64::INFINITY, f64::INFINITY)
            }
        };
        let (t_max_x, t_delta_x) = axis(start.0, x, dir.0);
        let (t_max_y, t_delta_y) = axis(start.1, y, dir.1);
        Self {
            x,
            y,
            step_x: if dir.0 > 0.0 { 1 } else { -1 },
            step_y: if dir.1 > 0.0 { 1 } else { -1 },
            t_max_x,
            t_max_y,
            t_delta_x,
            t_delta_y,
        }
    }

    /// The cell the ray is in, `(x, y)`.
    #[inline]
    pub fn cell(&self) -> (i64, i64) {
        (self.x, self.y)
    }

    /// The parameter at which the ray leaves the current cell.
    #[inline]
    pub fn exit(&self) -> f64 {
        self.t_max_x.min(self.t_max_y)
    }

    /// Whether the ray leaves the current cell through a corner: both boundaries are crossed at
    /// the same parameter, to within a relative `1e-12` (never along an axis, where one of them
    /// is never crossed).
    #[inline]
    pub fn at_corner(&self) -> bool {
        let (x, y) = (self.t_max_x, self.t_max_y);
        x.is_finite() && y.is_finite() && (x - y).abs() <= 1e-12 * (1.0 + x.abs())
    }

    /// The two cells beside the corner the ray leaves through: the next cell along x, then the
    /// next along y.
    #[inline]
    pub fn corner_sides(&self) -> [(i64, i64); 2] {
        [
            (self.x + self.step_x, self.y),
            (self.x, self.y + self.step_y),
        ]
    }

    /// Steps into the next cell across an edge: along x when its boundary comes strictly first,
    /// else along y.
    #[inline]
    pub fn step(&mut self) {
        if self.t_max_x < self.t_max_y {
            self.x += self.step_x;
            self.t_max_x += self.t_delta_x;
        } else {
            self.y += self.step_y;
            self.t_max_y += self.t_delta_y;
        }
    }

    /// Steps diagonally through the corner (both axes at once).
    #[inline]
    pub fn step_corner(&mut self) {
        self.x += self.step_x;
        self.y += self.step_y;
        self.t_max_x += self.t_delta_x;
        self.t_max_y += self.t_delta_y;
    }
}

/// Whether the straight segment from world point `from` to world point `to` crosses no blocked
/// cell of `grid` other than `target` (the cell being looked at) and the cell `from` lies in.
///
/// The segment is traced cell by cell ([`GridRay`], Amanatides-Woo). Where it passes exactly through a cell
/// corner it is blocked only if both cells beside the corner are blocked. Segments leaving the
/// grid are blocked.
///
/// ```
/// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
/// use fusionnav::geom::raycast::is_visible;
/// let mut grid = OccupancyGrid::new(5, 5, 1.0).unwrap();
/// grid.set(Cell::new(2, 2), CellState::Occupied);
/// grid.set(Cell::new(4, 2), CellState::Occupied);
/// assert!(!is_visible(&grid, (0.5, 2.5), (4.5, 2.5), Some(Cell::new(4, 2)))); // hidden
/// assert!(is_visible(&grid, (0.5, 2.5), (2.5, 2.5), Some(Cell::new(2, 2)))); // the wall
/// assert!(is_visible(&grid, (0.5, 0.5), (4.5, 0.5), None));
/// assert!(is_visible(&grid, (0.5, 0.5), (0.5, 4.5), None)); // along a column too
/// ```
pub fn is_visible(grid: &OccupancyGrid, from: Point, to: Point, target: Option<Cell>) -> bool {
    let (ax, ay) = grid.world_to_grid(from.0, from.1);
    let (bx, by) = grid.world_to_grid(to.0, to.1);
    if !(ax.is_finite() && ay.is_finite() && bx.is_finite() && by.is_finite()) {
        return false;
    }
    let inside = |(x, y): (i64, i64)| grid.contains(x, y);
    let end = (bx.floor() as i64, by.floor() as i64);
    let mut ray = GridRay::new((ax, ay), (bx - ax, by - ay));
    if !inside(ray.cell()) || !inside(end) {
        return false;
    }
    let blocked = |(x, y): (i64, i64)| -> bool {
        if !inside((x, y)) {
            return true;
        }
        let c = Cell::new(x as u32, y as u32);
        Some(c) != target && grid.is_blocked(c)
    };
    // At most |dx| + |dy| steps in cells; the bound guards against rounding.
    let (x, y) = ray.cell();
    let budget = (end.0 - x).abs() + (end.1 - y).abs() + 2;
    for _ in 0..budget {
        if ray.cell() == end {
            return true;
        }
        if ray.at_corner() {
            let [side_x, side_y] = ray.corner_sides();
            if blocked(side_x) && blocked(side_y) {
                return false;
            }
            ray.step_corner();
        } else {
            ray.step();
        }
        if ray.cell() != end && blocked(ray.cell()) {
            return false;
        }
    }
    ray.cell() == end
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_aligned_rays_step_one_axis() {
        let mut east = GridRay::new((0.25, 0.75), (1.0, 0.0));
        let mut west = GridRay::new((0.25, 0.75), (-1.0, 0.0));
        assert_eq!((east.exit(), west.exit()), (0.75, 0.25));
        for k in 1..=5 {
            east.step();
            west.step();
            assert_eq!(east.cell(), (k, 0));
            assert_eq!(west.cell(), (-k, 0));
            assert!(!east.at_corner());
        }
        // Along a column, the x boundary is never crossed: no corner (it once looked like one,
        // both parameters infinite apart by an infinite tolerance).
        let mut north = GridRay::new((0.5, 0.5), (0.0, 1.0));
        for k in 1..=5 {
            assert!(!north.at_corner());
            north.step();
            assert_eq!(north.cell(), (0, k));
        }
    }

    #[test]
    fn exact_diagonal_is_a_corner_every_cell() {
        let mut ray = GridRay::new((0.5, 0.5), (2.0, 2.0));
        for k in 1..=4 {
            assert!(ray.at_corner());
            assert_eq!(ray.corner_sides(), [(k, k - 1), (k - 1, k)]);
            ray.step_corner();
            assert_eq!(ray.cell(), (k, k));
        }
        let mut down = GridRay::new((0.5, 0.5), (-1.0, -1.0));
        down.step_corner();
        assert_eq!(down.cell(), (-1, -1));
    }

    #[test]
    fn every_step_moves_to_an_edge_neighbour_in_the_rays_direction() {
        for i in 0..64 {
            let a = i as f64 * std::f64::consts::TAU / 64.0 + 0.01;
            let (s, c) = a.sin_cos();
            let mut ray = GridRay::new((3.3, 4.6), (c, s));
            let mut t = 0.0;
            for _ in 0..50 {
                let (x, y) = ray.cell();
                let exit = ray.exit();
                assert!(exit >= t);
                // The point at the middle of the cell's stretch of ray lies in the cell.
                let m = 0.5 * (t + exit);
                let (px, py) = (3.3 + m * c, 4.6 + m * s);
                assert_eq!((px.floor() as i64, py.floor() as i64), (x, y), "angle {a}");
                t = exit;
                ray.step();
                let (nx, ny) = ray.cell();
                assert_eq!((nx - x).abs() + (ny - y).abs(), 1);
            }
        }
    }
}
