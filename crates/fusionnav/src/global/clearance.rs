//! The clearance-keeping A* of the `m-astar-dwa` method (Zhu et al. as the paper describes it;
//! see [`nav::methods`](crate::nav::methods) for the method): the conventional [`AStar`] on the
//! map inflated by a margin, falling back to the plain map.

use super::limits::timed;
use super::{check_endpoints, AStar, AStarConfig, GlobalPlanner, Plan, PlanError, SearchLimits};
use crate::grid::{Cell, CellState, Costmap, OccupancyGrid};

/// The default inflation margin (m): 1 m, the margin of `m-astar-dwa` (see
/// [`MASTAR_MARGIN_M`](crate::nav::MASTAR_MARGIN_M)).
pub const DEFAULT_MARGIN_M: f64 = 1.0;

/// The clearance-keeping A* of `m-astar-dwa`: the conventional A* on the map inflated by a
/// margin (start and goal cells kept free), and on the plain map when that finds no path
/// ([`SearchStats::fallback_used`](crate::global::SearchStats::fallback_used) is then set).
///
/// ```
/// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
/// use fusionnav::global::GlobalPlanner;
/// use fusionnav::global::ClearanceAStar;
/// let mut grid = OccupancyGrid::new(9, 5, 1.0).unwrap();
/// grid.set(Cell::new(4, 1), CellState::Occupied);
/// let mut planner = ClearanceAStar::new(1.0);
/// let plan = planner.plan(&grid, Cell::new(0, 1), Cell::new(8, 1)).unwrap();
/// // The plain A* would pass right beside the obstacle at (4, 0) or (4, 2); this one keeps a
/// // cell away from it.
/// assert!(!plan.cells.contains(&Cell::new(4, 2)) && !plan.cells.contains(&Cell::new(4, 0)));
/// assert!(!plan.stats.fallback_used);
/// ```
#[derive(Clone, Debug)]
pub struct ClearanceAStar {
    inner: AStar,
    margin_m: f64,
}

impl ClearanceAStar {
    /// The planner with this inflation margin in metres.
    pub fn new(margin_m: f64) -> Self {
        Self {
            inner: AStar::new(AStarConfig::default()),
            margin_m,
        }
    }

    /// The margin, m.
    pub fn margin_m(&self) -> f64 {
        self.margin_m
    }
}

impl GlobalPlanner for ClearanceAStar {
    fn name(&self) -> &'static str {
        "clearance-astar"
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        check_endpoints(grid, start, goal)?;
        let t0 = std::time::Instant::now();
        let mut inflated = grid.inflate(self.margin_m);
        inflated.set(start, CellState::Free);
        inflated.set(goal, CellState::Free);
        let result = match self.inner.plan(&inflated, start, goal) {
            Err(e @ PlanError::LimitReached(..)) => Err(e),
            Err(_) => self.inner.plan(grid, start, goal).map(|mut plan| {
                plan.stats.fallback_used = true;
                plan
            }),
            ok => ok,
        };
        timed(result, t0)
    }

    /// On a costmap the costmap's inflation takes the margin's place: the conventional A* on
    /// it, without the margin and without the fallback (the navigator decides what to do when
    /// the costmap has no path).
    fn plan_on_costmap(
        &mut self,
        grid: &OccupancyGrid,
        costmap: &Costmap,
        start: Cell,
        goal: Cell,
    ) -> Result<Plan, PlanError> {
        self.inner.plan_on_costmap(grid, costmap, start, goal)
    }

    fn explored(&self) -> Vec<Cell> {
        self.inner.explored()
    }

    fn set_limits(&mut self, limits: SearchLimits) {
        self.inner.set_limits(limits);
    }
}
