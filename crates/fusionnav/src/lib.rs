//! fusionnav: a navigation stack for mobile robots on occupancy grids.
//!
//! Data flows one way: map file -> [`io`] -> [`grid::OccupancyGrid`] -> [`global`] planners ->
//! path metrics.

pub mod experiment;
pub mod global;
pub mod grid;
pub mod io;
pub mod local;
pub mod nav;
pub mod sim;
