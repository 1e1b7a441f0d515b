//! The grid model: cells, directions, the occupancy grid, inflation, the Nav2-style costmap, the
//! distance field, the summed-area table of obstacles and the supercover walk of a segment.

mod cell;
mod components;
pub mod costmap;
mod diagonal;
mod distance_field;
mod dynamic_distance;
mod inflation;
mod occupancy;
pub mod stress;
mod summed_area;
pub mod supercover;

pub use cell::{Cell, CellState, Direction};
pub use components::Components;
pub use costmap::{Costmap, CostmapConfig, CostmapError, CostmapParams};
pub use diagonal::DiagonalRule;
pub use distance_field::DistanceField;
pub use dynamic_distance::{DynamicDistanceField, UpdateStats};
pub use occupancy::{CellCounts, GridError, OccupancyGrid, Origin, UnknownPolicy};
pub use summed_area::ObstacleCounts;
