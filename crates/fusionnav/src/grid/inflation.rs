//! Obstacle inflation by a radius in metres.

use super::{CellState, DistanceField, OccupancyGrid};

impl OccupancyGrid {
    /// A copy in which every free cell whose centre lies within `radius_m` (Euclidean, between
    /// cell centres, inclusive) of a blocked cell's centre is occupied: the configuration space of
    /// a disc robot of that radius. Unknown cells keep their state. A radius of 0 changes nothing.
    ///
    /// ```
    /// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
    /// let mut grid = OccupancyGrid::new(5, 5, 1.0).unwrap();
    /// grid.set(Cell::new(2, 2), CellState::Occupied);
    /// let inflated = grid.inflate(1.5);
    /// assert_eq!(format!("{inflated:?}"), ".....\n.###.\n.###.\n.###.\n.....\n");
    /// ```
    pub fn inflate(&self, radius_m: f64) -> OccupancyGrid {
        self.inflate_with(&DistanceField::new(self), radius_m)
    }

    /// [`inflate`](Self::inflate) with a distance field of this grid already at hand.
    pub fn inflate_with(&self, field: &DistanceField, radius_m: f64) -> OccupancyGrid {
        let mut out = self.clone();
        if radius_m.is_nan() || radius_m <= 0.0 {
            return out;
        }
        let r_cells = radius_m / self.resolution();
        // Squared distances are exact integers; compare with a little slack for rounding.
        let limit = r_cells * r_cells + 1e-9;
        for i in 0..self.len() {
            if self.states()[i] == CellState::Free && field.squared_cells_at_index(i) <= limit {
                let c = self.cell_of(i);
                out.set(c, CellState::Occupied);
            }
        }
        out
    }
}
