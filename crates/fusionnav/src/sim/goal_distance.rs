//! The judge's measure of progress: how far the goal is *through the free space* of the true
//! world, not in a straight line. In a maze the route often leads away from the goal for a long
//! stretch; a robot driving it well would look stuck to a straight-line rule ("not 0.1 m closer
//! to the goal for 30 s"), and the benchmark would count a good run as a failure.
//!
//! [`GoalDistance::new`] runs Dijkstra's algorithm once from the goal's cell over the true map
//! (the known map with the unknown obstacles; moving obstacles do not count), 8-connected
//! without cutting corners, straight steps one cell and diagonal ones `sqrt(2)` cells long.
//! [`GoalDistance::at`] reads it at a point: the least, over the point's cell and its eight
//! neighbours, of the cell's distance plus the straight line from the point to the cell's
//! centre, so it changes continuously as the robot drives. Where no free cell around the point
//! reaches the goal it is `None`, and the straight line counts instead.
//!
//! ```
//! use fusionnav::grid::{Cell, CellState, OccupancyGrid};
//! use fusionnav::sim::GoalDistance;
//! // A wall x = 2 from y = 0 to y = 3 of a 5 x 5 map (1 m cells): around it, not through it.
//! let mut map = OccupancyGrid::new(5, 5, 1.0).unwrap();
//! for y in 0..4 {
//!     map.set(Cell::new(2, y), CellState::Occupied);
//! }
//! let d = GoalDistance::new(&map, (4.5, 0.5));
//! assert_eq!(d.at(4.5, 0.5), Some(0.0));
//! // Up past the wall's end at y = 4 and down again: 8 straight and 2 diagonal steps.
//! let around = d.at(0.5, 0.5).unwrap();
//! assert!((around - (8.0 + 2.0 * 2f64.sqrt())).abs() < 1e-9, "{around}"); // the line is 4 m
//! assert_eq!(d.at(9.0, 9.0), None); // far off the map: no cell around it
//! ```

use crate::global::search::{move_masks, step_offsets, SearchWorkspace, NO_PARENT};
use crate::grid::{DiagonalRule, Direction, OccupancyGrid};

/// Distances (m) from every cell of a map to one goal through its free cells.
#[derive(Clone, Debug)]
pub struct GoalDistance {
    /// The map's world <-> grid transform: a one-cell grid with its origin and resolution (the
    /// map itself is not kept).
    frame: OccupancyGrid,
    width: u32,
    height: u32,
    /// Metres per cell index; `f64::INFINITY` for cells that do not reach the goal.
    metres: Vec<f64>,
}

impl GoalDistance {
    /// Dijkstra's algorithm from the cell of `goal` (world metres) over the free cells of `map`.
    /// A goal off the map or on a blocked cell reaches nothing.
    pub fn new(map: &OccupancyGrid, goal: (f64, f64)) -> Self {
        let mut metres = vec![f64::INFINITY; map.len()];
        let root = map
            .world_to_cell(goal.0, goal.1)
            .filter(|&c| !map.is_blocked(c));
        if let Some(root) = root {
            let masks = move_masks(map, DiagonalRule::NoCornerCutting);
            let offsets = step_offsets(map.width());
            let mut ws = SearchWorkspace::new(map.len());
            let root = map.index(root) as u32;
            ws.set(root, 0.0, NO_PARENT);
            ws.push(root, 0.0, 0.0);
            let res = map.resolution();
            while let Some(e) = ws.pop() {
                ws.close(e.state);
                metres[e.state as usize] = e.g;
                let mask = masks[e.state as usize];
                for (d, dir) in Direction::ALL.into_iter().enumerate() {
                    if mask & (1 << d) == 0 {
                        continue;
                    }
                    let next = (e.state as i64 + offsets[d]) as u32;
                    let g = e.g + dir.cost() * res;
                    if !ws.is_closed(next) && ws.improve(next, g, e.state) {
                        ws.push(next, g, g);
                    }
                }
            }
        }
        let frame = OccupancyGrid::new(1, 1, map.resolution())
            .expect("the resolution of a valid map")
            .with_origin(map.origin());
        Self {
            frame,
            width: map.width(),
            height: map.height(),
            metres,
        }
    }

    /// The distance (m) to the goal from the point (`x`, `y`) through the free space; `None`
    /// when no free cell around it reaches the goal.
    pub fn at(&self, x: f64, y: f64) -> Option<f64> {
        let (gx, gy) = self.frame.world_to_grid(x, y);
        let (cx, cy) = (gx.floor() as i64, gy.floor() as i64);
        let mut best = f64::INFINITY;
        for ny in cy - 1..=cy + 1 {
            for nx in cx - 1..=cx + 1 {
                if !(0..self.width as i64).contains(&nx) || !(0..self.height as i64).contains(&ny) {
                    continue;
                }
                let m = self.metres[ny as usize * self.width as usize + nx as usize];
                if m.is_finite() {
                    let (px, py) = self.frame.grid_to_world(nx as f64 + 0.5, ny as f64 + 0.5);
                    best = best.min(m + (px - x).hypot(py - y));
                }
            }
        }
        best.is_finite().then_some(best)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn on_an_empty_map_it_is_the_octile_distance_between_cell_centres() {
        let map = OccupancyGrid::new(20, 10, 0.5).unwrap();
        let d = GoalDistance::new(&map, (0.25, 0.25));
        // From cell (6, 3): 3 diagonal and 3 straight steps of 0.5 m.
        let want = 0.5 * (3.0 * std::f64::consts::SQRT_2 + 3.0);
        let got = d.at(3.25, 1.75).unwrap();
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    }

    #[test]
    fn a_goal_on_a_blocked_cell_reaches_nothing() {
        let mut map = OccupancyGrid::new(4, 4, 1.0).unwrap();
        map.set(
            crate::grid::Cell::new(3, 3),
            crate::grid::CellState::Occupied,
        );
        let d = GoalDistance::new(&map, (3.5, 3.5));
        assert_eq!(d.at(0.5, 0.5), None);
        assert_eq!(GoalDistance::new(&map, (9.0, 9.0)).at(0.5, 0.5), None);
    }
}
