//! fusionnav: a navigation stack for mobile robots on occupancy grids.
//!
//! Data flows one way: map file -> [`io`] -> [`grid::OccupancyGrid`] -> [`global`] planners ->
//! [`nav`] key nodes -> the [`local`] DWA inside the [`sim`] episode loop -> metrics;
//! the paper's experiments live in the `fusionnav-experiments` crate on top.
//!
//! ```
//! use fusionnav::global::{AStar, AStarConfig, GlobalPlanner, ImprovedAStar, ImprovedConfig};
//! use fusionnav::io::ascii;
//! use std::path::Path;
//!
//! // A text grid: `.` free, `#` occupied; top row first.
//! let grid = ascii::parse("......\n.####.\n......\n", Path::new("inline.txt")).unwrap();
//! let (start, goal) = (grid.cell(0, 0).unwrap(), grid.cell(5, 2).unwrap()); // internal cells: y up
//!
//! let mut astar = AStar::new(AStarConfig::default()); // octile, no corner cutting
//! let plan = astar.plan(&grid, start, goal).unwrap();
//! let m = plan.metrics(grid.resolution());
//! assert_eq!(m.length, 7.0); // round the wall: diagonals may not cut its corners
//!
//! let mut improved = ImprovedAStar::new(ImprovedConfig::default()); // the paper's modules, exp-pos + detour guard
//! let smooth = improved.plan(&grid, start, goal).unwrap();
//! assert!(smooth.metrics(grid.resolution()).turns <= m.turns);
//! ```

pub mod config;
pub mod geom;
pub mod global;
pub mod grid;
pub mod io;
pub mod limits;
pub mod local;
pub mod nav;
pub mod node;
pub mod sim;
pub mod tune;
