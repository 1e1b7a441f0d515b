//! Global planners and what they return.
//!
//! Every planner implements [`GlobalPlanner`] and returns a [`Plan`]; path quality is measured by
//! the functions of [`metrics`], the same for every planner.

pub mod astar;
pub mod clearance;
pub mod config;
pub mod detour;
pub mod improved;
pub mod jps;
pub mod limits;
pub mod metrics;
pub mod pruning;
pub mod search;
pub mod smoothing;

use crate::grid::{Cell, Costmap, OccupancyGrid};
use search::Terrain;
use std::time::{Duration, Instant};

pub use astar::{AStar, AStarConfig, Heuristic};
pub use clearance::ClearanceAStar;
pub use config::{BoxedPlanner, PlannerConfig};
pub use improved::{AdaptiveHeuristic, ImprovedAStar, ImprovedConfig, ImprovedConfigError};
pub use jps::JumpPointSearch;
pub use limits::{LimitHit, SearchLimits};
pub use metrics::{polyline_length_cells, PathMetrics};
pub use search::SearchWorkspace;
pub use smoothing::Smoothing;

/// Work done by one search, filled as it runs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SearchStats {
    /// Nodes taken off the open list and expanded (each counted once).
    pub expanded: usize,
    /// Successors pushed onto the open list.
    pub pushed: usize,
    /// Wall-clock time of the whole `plan` call, smoothing included.
    pub planning_time: Duration,
    /// True when a pruned search found nothing and the full eight-neighbour search was run.
    pub fallback_used: bool,
    /// True when the improved A*'s detour guard replaced a path that was too long
    /// ([`ImprovedConfig::detour_guard`]).
    pub detour_guard_used: bool,
}

/// A planned path.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Every cell the path passes, start and goal included, each consecutive pair 8-adjacent
    /// for grid searches (for smoothed paths: every cell the polyline's segments touch).
    pub cells: Vec<Cell>,
    /// The polyline's vertices: start, every turning point, goal.
    pub waypoints: Vec<Cell>,
    /// Work done.
    pub stats: SearchStats,
    /// The cell the search started from when the start itself was not safe (lethal or
    /// inscribed on the costmap): the nearest safe cell, reached from the start by the first
    /// cells of [`cells`](Self::cells) ([`Costmap::way_to_safe_cell`](crate::grid::Costmap::way_to_safe_cell)).
    /// `None` when the search started at the start.
    pub start_substitute: Option<Cell>,
}

impl Plan {
    /// A plan whose polyline is a cell path: waypoints are its turning points.
    pub fn from_cells(cells: Vec<Cell>, stats: SearchStats) -> Self {
        let waypoints = metrics::turning_points(&cells);
        Self {
            cells,
            waypoints,
            stats,
            start_substitute: None,
        }
    }

    /// This plan (searched from the last cell of `way`) preceded by `way`, the way out from a
    /// start that was not safe: the cells and waypoints begin at `way[0]`, and
    /// [`start_substitute`](Self::start_substitute) names the cell the search started from.
    /// `way` of one cell (the start was safe) leaves the plan as it is.
    pub fn after_way_out(mut self, way: &[Cell]) -> Self {
        let (Some(&first), Some(&safe)) = (way.first(), way.last()) else {
            return self;
        };
        if way.len() < 2 {
            return self;
        }
        let mut cells = way[..way.len() - 1].to_vec();
        cells.append(&mut self.cells);
        self.cells = cells;
        if self.waypoints.first() != Some(&first) {
            self.waypoints.insert(0, first);
        }
        self.start_substitute = Some(safe);
        self
    }

    /// Path metrics of the waypoint polyline, in metres at the grid's resolution.
    pub fn metrics(&self, resolution: f64) -> PathMetrics {
        PathMetrics::of_cells(&self.waypoints, resolution)
    }
}

/// Why a planner returned no plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The start cell is outside the grid.
    #[error("start cell {0} is outside the map")]
    StartOutside(Cell),
    /// The goal cell is outside the grid.
    #[error("goal cell {0} is outside the map")]
    GoalOutside(Cell),
    /// The start cell is an obstacle (or unknown, when unknown cells are blocked).
    #[error("start cell {0} is blocked")]
    StartBlocked(Cell),
    /// The start is lethal or inscribed on the costmap and no safe cell lies within the search
    /// radius of it (the navigator's nearest-safe-cell start rule).
    #[error("start cell {start} is not safe and no safe cell lies within {radius_m:.3} m of it")]
    NoSafeStart {
        /// The start cell.
        start: Cell,
        /// The search radius, m.
        radius_m: f64,
    },
    /// The goal cell is an obstacle (or unknown, when unknown cells are blocked).
    #[error("goal cell {0} is blocked")]
    GoalBlocked(Cell),
    /// The search exhausted every reachable cell without reaching the goal: an answer, not a fault.
    #[error("no path from the start to the goal ({} nodes expanded)", .0.expanded)]
    NoPath(SearchStats),
    /// The search hit a [`SearchLimits`] bound before it reached the goal: whether a path exists
    /// is not known.
    #[error("the search stopped at its {} before reaching the goal ({} nodes expanded)", .0, .1.expanded)]
    LimitReached(LimitHit, SearchStats),
    /// This planner cannot search a costmap (its pruning assumes uniform step costs).
    #[error("the `{0}` planner cannot search a costmap (it assumes uniform step costs); use astar, dijkstra, improved or the clearance A*")]
    CostmapUnsupported(&'static str),
    /// The costmap was built for a grid of another size.
    #[error(
        "the costmap is {costmap_width}x{costmap_height} cells but the map is {width}x{height}"
    )]
    CostmapMismatch {
        /// Map columns.
        width: u32,
        /// Map rows.
        height: u32,
        /// Costmap columns.
        costmap_width: u32,
        /// Costmap rows.
        costmap_height: u32,
    },
}

/// A planner from one cell to another on an occupancy grid. `Send`, so that a navigator can
/// search on its planner thread.
pub trait GlobalPlanner: Send + std::fmt::Debug {
    /// Short name as the CLI spells it (`astar`, `dijkstra`, `improved`).
    fn name(&self) -> &'static str;

    /// Plans from `start` to `goal` on `grid`.
    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError>;

    /// Plans from `start` to `goal` on `costmap`, the [`Costmap`] of `grid`: cells it blocks
    /// are not entered and each step costs more the higher the cost of the cell it enters
    /// ([`search::CostTerrain`] gives the rule). Planners whose search assumes uniform step
    /// costs refuse with [`PlanError::CostmapUnsupported`] (the default).
    fn plan_on_costmap(
        &mut self,
        grid: &OccupancyGrid,
        costmap: &Costmap,
        start: Cell,
        goal: Cell,
    ) -> Result<Plan, PlanError> {
        let _ = (grid, costmap, start, goal);
        Err(PlanError::CostmapUnsupported(self.name()))
    }

    /// Cells expanded by the last `plan` call, in expansion order (for pictures).
    fn explored(&self) -> Vec<Cell>;

    /// Bounds every later `plan` call: past them it returns [`PlanError::LimitReached`].
    fn set_limits(&mut self, limits: SearchLimits);
}

/// The plan of an optimal cell path (consecutive cells 8-adjacent), with `planning_time` since
/// `t0`, and its length in cells counted from its steps, `straight + sqrt(2) * diagonal`, so that
/// it carries no fixed-point error (what [`AStar::last_cost`] and [`JumpPointSearch::last_cost`]
/// report).
pub(crate) fn exact_plan(cells: Vec<Cell>, mut stats: SearchStats, t0: Instant) -> (Plan, f64) {
    let diagonal = cells
        .windows(2)
        .filter(|p| p[0].x != p[1].x && p[0].y != p[1].y)
        .count();
    let straight = cells.len().saturating_sub(1) - diagonal;
    let cost = straight as f64 + diagonal as f64 * std::f64::consts::SQRT_2;
    stats.planning_time = t0.elapsed();
    (Plan::from_cells(cells, stats), cost)
}

/// The cells of cell indices (`y * width + x`), for [`GlobalPlanner::explored`].
pub(crate) fn cells_of_indices(indices: &[u32], width: u32) -> Vec<Cell> {
    let w = width.max(1);
    indices.iter().map(|&i| Cell::new(i % w, i / w)).collect()
}

/// Checks that start and goal lie inside the grid and are passable.
pub fn check_endpoints(grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<(), PlanError> {
    let inside = |c: Cell| c.x < grid.width() && c.y < grid.height();
    if !inside(start) {
        return Err(PlanError::StartOutside(start));
    }
    if !inside(goal) {
        return Err(PlanError::GoalOutside(goal));
    }
    if grid.is_blocked(start) {
        return Err(PlanError::StartBlocked(start));
    }
    if grid.is_blocked(goal) {
        return Err(PlanError::GoalBlocked(goal));
    }
    Ok(())
}

/// Checks that `costmap` has the size of `grid`.
pub fn check_costmap(grid: &OccupancyGrid, costmap: &Costmap) -> Result<(), PlanError> {
    if grid.width() == costmap.width() && grid.height() == costmap.height() {
        Ok(())
    } else {
        Err(PlanError::CostmapMismatch {
            width: grid.width(),
            height: grid.height(),
            costmap_width: costmap.width(),
            costmap_height: costmap.height(),
        })
    }
}

/// Checks that start and goal (inside `grid`) are passable on `terrain`.
pub(crate) fn check_terrain<T: Terrain>(
    grid: &OccupancyGrid,
    terrain: &T,
    start: Cell,
    goal: Cell,
) -> Result<(), PlanError> {
    if !terrain.passable(grid.index(start)) {
        return Err(PlanError::StartBlocked(start));
    }
    if !terrain.passable(grid.index(goal)) {
        return Err(PlanError::GoalBlocked(goal));
    }
    Ok(())
}
