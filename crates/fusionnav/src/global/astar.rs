//! The conventional A* (and Dijkstra's algorithm) on the 8-connected grid.
//!
//! Straight steps cost 1 cell, diagonal steps `sqrt(2)`; a diagonal step must obey the
//! configured [`DiagonalRule`] exactly as [`OccupancyGrid::step`] defines it. With the default
//! octile heuristic and [`DiagonalRule::NoCornerCutting`] the path lengths are those of the Moving
//! AI benchmarks (the integration tests check every query of the shipped scenario files).
//!
//! The search runs in the grid search core shared with the improved A* ([`search`](super::search):
//! its loop, with this planner's successors and heuristic passed in) and a reused
//! [`SearchWorkspace`](super::search::SearchWorkspace): flat per-cell arrays with generation
//! stamps, no hashing and no allocation per node. The open list: with the octile heuristic and
//! Dijkstra's zero, `f` is an exact integer in fixed point (below) that never decreases, so a
//! [`RadixQueue`](super::search::RadixQueue) serves (equal keys last-in first-out); the Euclidean
//! estimate is not an integer, so it uses the workspace's heap (ties broken by larger `g`, then
//! smaller cell index); see [`OpenPolicy`]. Either way every result is
//! deterministic.
//!
//! **Costs in fixed point.** Inside the search a straight step costs [`UNIT`] = 2^26 and a
//! diagonal step [`DIAG_UNITS`] = round(sqrt(2) * 2^26); these are integers, and sums of integers
//! below 2^53 are exact in `f64`. So two paths with the same numbers of straight and diagonal steps
//! have bit-identical costs, `f = g + h` ties are exact (with float steps of 1 and sqrt(2), equal
//! paths differ in the last bits and the "larger `g` first" tie-break is defeated by rounding
//! noise, which costs many needless expansions in open areas), and the octile heuristic is exactly
//! consistent. The cost reported by [`AStar::last_cost`] is recomputed from the path's step counts
//! as `straight + sqrt(2) * diagonal`, so it carries no fixed-point error.
//!
//! **Ties skip the heap.** A successor whose `f` equals the `f` of the node being expanded (common:
//! every step that heads for the goal with nothing in the way keeps `f`) cannot be beaten by
//! anything on the heap, so it goes on a small LIFO stack that is drained before the heap is
//! popped again. With a consistent heuristic any order among the nodes of least `f` is optimal;
//! this one is deterministic and spares a heap push and pop for most expansions in open areas.

use super::limits::{search_outcome, Budget};
use super::search::{CostTerrain, OpenPolicy, Relax, SearchCore, Terrain, UniformTerrain};
use super::{
    cells_of_indices, check_costmap, check_endpoints, check_terrain, exact_plan, GlobalPlanner,
    LimitHit, Plan, PlanError, SearchLimits, SearchStats,
};
use crate::grid::{Cell, Costmap, DiagonalRule, OccupancyGrid};
use serde::{Deserialize, Serialize};
use std::f64::consts::SQRT_2;
use std::time::Instant;

pub use super::search::{DIAG_UNITS, UNIT};

/// The heuristic of an [`AStar`] search: an estimate of the remaining cost in cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Heuristic {
    /// `max(dx, dy) + (sqrt(2) - 1) * min(dx, dy)`: the exact cost on an empty 8-connected grid,
    /// so the tightest admissible (and consistent) choice.
    #[default]
    Octile,
    /// `sqrt(dx^2 + dy^2)`: the paper's Eq. (2); admissible and consistent, but weaker than octile.
    Euclidean,
    /// 0 everywhere: Dijkstra's algorithm.
    Zero,
}

impl Heuristic {
    /// Names as the CLI and config files spell them.
    pub const NAMES: [&'static str; 3] = ["octile", "euclidean", "zero"];

    /// The name as the CLI spells it.
    pub const fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// The estimate in cells for a cell `dx` columns and `dy` rows away from the goal.
    ///
    /// ```
    /// use fusionnav::global::astar::Heuristic;
    /// assert!((Heuristic::Octile.estimate(3, 1) - (2.0 + 2f64.sqrt())).abs() < 1e-12);
    /// assert_eq!(Heuristic::Euclidean.estimate(3, 4), 5.0);
    /// assert_eq!(Heuristic::Zero.estimate(3, 4), 0.0);
    /// ```
    pub fn estimate(self, dx: u32, dy: u32) -> f64 {
        match self {
            Heuristic::Octile => {
                let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
                hi as f64 + (SQRT_2 - 1.0) * lo as f64
            }
            Heuristic::Euclidean => (dx as f64).hypot(dy as f64),
            Heuristic::Zero => 0.0,
        }
    }

    /// The estimate in the search's fixed-point units ([`UNIT`] per cell; octile uses
    /// [`DIAG_UNITS`] so that it is exactly consistent with the step costs).
    #[inline]
    pub(super) fn estimate_units(self, dx: u32, dy: u32) -> f64 {
        match self {
            Heuristic::Octile => {
                let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
                hi as f64 * UNIT + lo as f64 * (DIAG_UNITS - UNIT)
            }
            Heuristic::Euclidean => (dx as f64 * dx as f64 + dy as f64 * dy as f64).sqrt() * UNIT,
            Heuristic::Zero => 0.0,
        }
    }
}

impl std::fmt::Display for Heuristic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Heuristic {
    type Err = String;

    /// Parses `octile`, `euclidean` or `zero`.
    ///
    /// ```
    /// use fusionnav::global::astar::Heuristic;
    /// assert_eq!("euclidean".parse::<Heuristic>(), Ok(Heuristic::Euclidean));
    /// assert!("manhattan".parse::<Heuristic>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "octile" => Ok(Self::Octile),
            "euclidean" => Ok(Self::Euclidean),
            "zero" => Ok(Self::Zero),
            _ => Err(format!(
                "unknown heuristic `{s}` (expected one of: {})",
                Self::NAMES.join(", ")
            )),
        }
    }
}

/// Configuration of the conventional A*.
///
/// In TOML (every field optional, unknown fields rejected):
///
/// ```
/// use fusionnav::global::astar::{AStarConfig, Heuristic};
/// use fusionnav::grid::DiagonalRule;
/// let c: AStarConfig = toml::from_str("heuristic = \"euclidean\"\ndiagonal = \"any\"").unwrap();
/// assert_eq!(c, AStarConfig { heuristic: Heuristic::Euclidean, diagonal: DiagonalRule::Any });
/// assert_eq!(toml::from_str::<AStarConfig>("").unwrap(), AStarConfig::default());
/// assert!(toml::from_str::<AStarConfig>("weight = 2").is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AStarConfig {
    /// Estimate of the remaining cost. Default: [`Heuristic::Octile`].
    pub heuristic: Heuristic,
    /// Which diagonal steps are allowed. Default: [`DiagonalRule::NoCornerCutting`] (the Moving
    /// AI rule; the paper's conventional A* of Figure 7 corresponds to [`DiagonalRule::Any`]).
    pub diagonal: DiagonalRule,
}

/// The conventional 8-connected A* (Dijkstra's algorithm with [`Heuristic::Zero`]).
///
/// Optimal for every heuristic offered, since each is consistent. Returns the cell path, and
/// keeps the cells it expanded (for pictures) and the path cost until the next call.
///
/// ```
/// use fusionnav::global::astar::{AStar, AStarConfig};
/// use fusionnav::global::{polyline_length_cells, GlobalPlanner};
/// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
/// let mut grid = OccupancyGrid::new(5, 3, 1.0).unwrap();
/// for y in 0..2 {
///     grid.set(Cell::new(2, y), CellState::Occupied); // a wall with a gap at the top
/// }
/// let mut astar = AStar::new(AStarConfig::default());
/// let plan = astar.plan(&grid, Cell::new(0, 0), Cell::new(4, 0)).unwrap();
/// assert_eq!(plan.cells.first(), Some(&Cell::new(0, 0)));
/// assert_eq!(plan.cells.last(), Some(&Cell::new(4, 0)));
/// // Up the left side, through the gap, down the right side: the gap's corners are not cut.
/// let cost = astar.last_cost().unwrap();
/// assert!((cost - (4.0 + 2.0 * 2f64.sqrt())).abs() < 1e-12);
/// assert!((polyline_length_cells(&plan.cells) - cost).abs() < 1e-9);
/// assert_eq!(astar.name(), "astar");
/// ```
#[derive(Clone, Debug, Default)]
pub struct AStar {
    config: AStarConfig,
    limits: SearchLimits,
    /// The shared search loop, its workspace and queues.
    core: SearchCore,
    /// Cell indices in expansion order, last query.
    explored: Vec<u32>,
    /// Width of the last query's grid (to turn `explored` into cells).
    width: u32,
    /// Cost of the last plan found.
    cost: Option<f64>,
}

impl AStar {
    /// A planner with this configuration.
    pub fn new(config: AStarConfig) -> Self {
        Self {
            config,
            ..Self::default()
        }
    }

    /// Dijkstra's algorithm (A* with [`Heuristic::Zero`]) under a diagonal rule.
    ///
    /// ```
    /// use fusionnav::global::astar::AStar;
    /// use fusionnav::global::GlobalPlanner;
    /// use fusionnav::grid::DiagonalRule;
    /// assert_eq!(AStar::dijkstra(DiagonalRule::NoCornerCutting).name(), "dijkstra");
    /// ```
    pub fn dijkstra(diagonal: DiagonalRule) -> Self {
        Self::new(AStarConfig {
            heuristic: Heuristic::Zero,
            diagonal,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &AStarConfig {
        &self.config
    }

    /// Cost in cells (1 per straight step, `sqrt(2)` per diagonal) of the path returned by the
    /// last successful [`plan`](GlobalPlanner::plan) call; `None` after an error.
    pub fn last_cost(&self) -> Option<f64> {
        self.cost
    }

    /// Indices (`y * width + x`) of the cells expanded by the last call, in expansion order.
    pub fn explored_indices(&self) -> &[u32] {
        &self.explored
    }

    /// The search proper, on checked endpoints, in the shared [`SearchCore`]: `Ok(true)` when the
    /// goal was reached. Fills `self.explored`, the core's path and `stats.expanded`,
    /// `stats.pushed`.
    fn search<T: Terrain>(
        &mut self,
        grid: &OccupancyGrid,
        terrain: &T,
        start: u32,
        goal: u32,
        budget: Budget,
        stats: &mut SearchStats,
    ) -> Result<bool, LimitHit> {
        let width = grid.width();
        let heuristic = self.config.heuristic;
        let (gx, gy) = (goal % width, goal / width);
        let h = move |c: Cell| heuristic.estimate_units(c.x.abs_diff(gx), c.y.abs_diff(gy));
        // Octile and zero estimates are integers in fixed point, so `f` is an exact integer and
        // never decreases along the search: a radix queue serves. Euclidean ones are not.
        let policy = if heuristic == Heuristic::Euclidean {
            OpenPolicy::Heap
        } else {
            OpenPolicy::Radix
        };
        let explored = &mut self.explored;
        let expanded = |i: u32| {
            explored.push(i);
            i == goal
        };
        let step = GridStep {
            terrain,
            width,
            height: grid.height(),
            rule: self.config.diagonal,
        };
        let root = Cell::new(start % width, start / width);
        let found = self.core.search(
            grid.len(),
            start,
            root,
            policy,
            h,
            expanded,
            |i, g, relax| step.successors(i, g, relax),
            budget,
            stats,
        );
        found.map(|goal| goal.is_some())
    }
}

/// The conventional A*'s successor function ([`GridStep::successors`]): the 8-connected grid
/// of a terrain under a diagonal rule; states are cell indices.
struct GridStep<'a, T> {
    terrain: &'a T,
    width: u32,
    height: u32,
    rule: DiagonalRule,
}

impl<T: Terrain> GridStep<'_, T> {
    /// Offers the successors of cell `i` (cost `g`) to the [`SearchCore`], in the order E, W, N,
    /// S, NE, NW, SW, SE: the passable neighbours on the terrain, diagonals under the rule, each
    /// at the terrain's step cost.
    #[inline(always)]
    fn successors<H: Fn(Cell) -> f64>(&self, i: u32, g: f64, relax: &mut Relax<'_, H>) {
        let (width, height, terrain) = (self.width, self.height, self.terrain);
        let w = width as usize;
        let free = |i: usize| terrain.passable(i);
        let (x, y) = (i % width, i / width);
        let iu = i as usize;
        let has_e = x + 1 < width;
        let has_w = x > 0;
        let has_n = y + 1 < height;
        let has_s = y > 0;
        let e_free = has_e && free(iu + 1);
        let w_free = has_w && free(iu - 1);
        let n_free = has_n && free(iu + w);
        let s_free = has_s && free(iu - w);
        let mut straight = |j: usize, jx: u32, jy: u32| {
            relax.offer(j as u32, Cell::new(jx, jy), g + terrain.straight(j));
        };
        if e_free {
            straight(iu + 1, x + 1, y);
        }
        if w_free {
            straight(iu - 1, x - 1, y);
        }
        if n_free {
            straight(iu + w, x, y + 1);
        }
        if s_free {
            straight(iu - w, x, y - 1);
        }
        let mut diagonal = |j: usize, jx: u32, jy: u32| {
            relax.offer(j as u32, Cell::new(jx, jy), g + terrain.diagonal(j));
        };
        // A diagonal is inside the grid iff both its side cells are; then the rule decides.
        let rule = self.rule;
        if has_n && has_e && rule.allows(e_free, n_free) && free(iu + w + 1) {
            diagonal(iu + w + 1, x + 1, y + 1);
        }
        if has_n && has_w && rule.allows(w_free, n_free) && free(iu + w - 1) {
            diagonal(iu + w - 1, x - 1, y + 1);
        }
        if has_s && has_w && rule.allows(w_free, s_free) && free(iu - w - 1) {
            diagonal(iu - w - 1, x - 1, y - 1);
        }
        if has_s && has_e && rule.allows(e_free, s_free) && free(iu - w + 1) {
            diagonal(iu - w + 1, x + 1, y - 1);
        }
    }
}

impl AStar {
    /// [`GlobalPlanner::plan`] on a terrain; `costed`: report the searched cost, not the length.
    fn plan_on<T: Terrain>(
        &mut self,
        grid: &OccupancyGrid,
        terrain: &T,
        start: Cell,
        goal: Cell,
        costed: bool,
    ) -> Result<Plan, PlanError> {
        let t0 = Instant::now();
        self.explored.clear();
        self.cost = None;
        self.width = grid.width();
        check_endpoints(grid, start, goal)?;
        check_terrain(grid, terrain, start, goal)?;
        let mut stats = SearchStats::default();
        let (s, g) = (grid.index(start) as u32, grid.index(goal) as u32);
        let budget = Budget::new(self.limits, t0);
        search_outcome(
            self.search(grid, terrain, s, g, budget, &mut stats),
            stats,
            t0,
        )?;
        let cells = self.core.path_cells(|i| grid.cell_of(i as usize));
        let (plan, length) = exact_plan(cells, stats, t0);
        self.cost = Some(if costed {
            self.core.workspace().g(g) / UNIT
        } else {
            length
        });
        Ok(plan)
    }
}

impl GlobalPlanner for AStar {
    fn name(&self) -> &'static str {
        match self.config.heuristic {
            Heuristic::Zero => "dijkstra",
            _ => "astar",
        }
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        self.plan_on(grid, &UniformTerrain::new(grid), start, goal, false)
    }

    /// The least-cost path under [`CostTerrain`]'s step costs; [`last_cost`](AStar::last_cost)
    /// is then that cost (in cells), not the length.
    fn plan_on_costmap(
        &mut self,
        grid: &OccupancyGrid,
        costmap: &Costmap,
        start: Cell,
        goal: Cell,
    ) -> Result<Plan, PlanError> {
        check_costmap(grid, costmap)?;
        self.plan_on(
            grid,
            &CostTerrain::new(costmap, start, goal),
            start,
            goal,
            true,
        )
    }

    fn explored(&self) -> Vec<Cell> {
        cells_of_indices(&self.explored, self.width)
    }

    fn set_limits(&mut self, limits: SearchLimits) {
        self.limits = limits;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::global::polyline_length_cells;
    use crate::grid::{CellState, UnknownPolicy};

    /// A grid from text rows, top row first: `#` occupied, `?` unknown, anything else free.
    fn grid(rows: &[&str]) -> OccupancyGrid {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        let mut g = OccupancyGrid::new(w, h, 1.0).unwrap();
        for (r, row) in rows.iter().enumerate() {
            for (x, ch) in row.chars().enumerate() {
                let state = match ch {
                    '#' => CellState::Occupied,
                    '?' => CellState::Unknown,
                    _ => CellState::Free,
                };
                g.set(Cell::new(x as u32, h - 1 - r as u32), state);
            }
        }
        g
    }

    fn planner(rule: DiagonalRule) -> AStar {
        AStar::new(AStarConfig {
            heuristic: Heuristic::Octile,
            diagonal: rule,
        })
    }

    #[test]
    fn start_equals_goal_is_one_cell() {
        let g = grid(&["..", ".."]);
        let mut a = AStar::default();
        let p = a.plan(&g, Cell::new(1, 1), Cell::new(1, 1)).unwrap();
        assert_eq!(p.cells, vec![Cell::new(1, 1)]);
        assert_eq!(p.stats.expanded, 1);
        assert_eq!(a.last_cost(), Some(0.0));
        assert_eq!(a.explored(), vec![Cell::new(1, 1)]);
    }

    #[test]
    fn fixed_point_diagonal_is_rounded_sqrt2() {
        assert_eq!(DIAG_UNITS, (SQRT_2 * UNIT).round());
        assert_eq!(UNIT, (1u64 << 26) as f64);
    }

    #[test]
    fn squeeze_between_diagonal_obstacles_depends_on_rule() {
        // (1,0) -> (0,1) passes between the obstacles (0,0) and (1,1), which touch at a corner.
        let g = grid(&[".#", "#."]);
        let (s, t) = (Cell::new(1, 0), Cell::new(0, 1));
        let mut any = planner(DiagonalRule::Any);
        let p = any.plan(&g, s, t).unwrap();
        assert_eq!(p.cells, vec![s, t]);
        assert_eq!(any.last_cost(), Some(SQRT_2));
        for rule in [DiagonalRule::OneFree, DiagonalRule::NoCornerCutting] {
            match planner(rule).plan(&g, s, t) {
                Err(PlanError::NoPath(stats)) => assert_eq!(stats.expanded, 1),
                other => panic!("{rule:?}: expected no path, got {other:?}"),
            }
        }
    }

    #[test]
    fn narrow_grid_costs_count_diagonals_right() {
        // Width 2: a diagonal step NW changes the index by width - 1 = 1, like a straight step.
        let g = grid(&["..", ".#", ".."]);
        let mut a = planner(DiagonalRule::OneFree);
        let p = a.plan(&g, Cell::new(1, 0), Cell::new(1, 2)).unwrap();
        assert_eq!(
            p.cells,
            vec![Cell::new(1, 0), Cell::new(0, 1), Cell::new(1, 2)]
        );
        assert!((a.last_cost().unwrap() - 2.0 * SQRT_2).abs() < 1e-15);
    }

    #[test]
    fn touching_one_corner_depends_on_rule() {
        // One obstacle beside the diagonal step.
        let g = grid(&["..", "#."]);
        let (s, t) = (Cell::new(1, 0), Cell::new(0, 1));
        let mut a = planner(DiagonalRule::OneFree);
        let p = a.plan(&g, s, t).unwrap();
        assert_eq!(p.cells, vec![s, t]);
        assert!((a.last_cost().unwrap() - SQRT_2).abs() < 1e-15);
        let mut a = planner(DiagonalRule::NoCornerCutting);
        let p = a.plan(&g, s, t).unwrap();
        assert_eq!(p.cells, vec![s, Cell::new(1, 1), t]);
        assert_eq!(a.last_cost(), Some(2.0));
    }

    #[test]
    fn unknown_cells_follow_the_grid_policy() {
        let g = grid(&["...", "???", "..."]);
        let (s, t) = (Cell::new(0, 0), Cell::new(0, 2));
        let mut a = AStar::default();
        assert!(matches!(a.plan(&g, s, t), Err(PlanError::NoPath(_))));
        assert_eq!(a.last_cost(), None);
        let g = g.with_unknown_policy(UnknownPolicy::Free);
        let p = a.plan(&g, s, t).unwrap();
        assert_eq!(p.cells.len(), 3);
    }

    #[test]
    fn endpoint_errors_name_the_cell() {
        let g = grid(&["#.", ".."]);
        let mut a = AStar::default();
        assert_eq!(
            a.plan(&g, Cell::new(2, 0), Cell::new(0, 0)),
            Err(PlanError::StartOutside(Cell::new(2, 0)))
        );
        assert_eq!(
            a.plan(&g, Cell::new(0, 0), Cell::new(0, 5)),
            Err(PlanError::GoalOutside(Cell::new(0, 5)))
        );
        assert_eq!(
            a.plan(&g, Cell::new(0, 1), Cell::new(0, 0)),
            Err(PlanError::StartBlocked(Cell::new(0, 1)))
        );
        assert_eq!(
            a.plan(&g, Cell::new(0, 0), Cell::new(0, 1)),
            Err(PlanError::GoalBlocked(Cell::new(0, 1)))
        );
        assert!(a.explored().is_empty());
    }

    #[test]
    fn open_grid_path_is_octile_and_matches_dijkstra() {
        let g = OccupancyGrid::new(20, 9, 1.0).unwrap();
        let (s, t) = (Cell::new(1, 1), Cell::new(18, 6));
        let mut a = AStar::default();
        let pa = a.plan(&g, s, t).unwrap();
        let ca = a.last_cost().unwrap();
        assert!((ca - (12.0 + 5.0 * SQRT_2)).abs() < 1e-12);
        assert!((polyline_length_cells(&pa.cells) - ca).abs() < 1e-9);
        let mut d = AStar::dijkstra(DiagonalRule::NoCornerCutting);
        let pd = d.plan(&g, s, t).unwrap();
        assert!((d.last_cost().unwrap() - ca).abs() < 1e-12);
        // A* with the octile heuristic on an open grid expands only cells on optimal paths.
        assert!(pa.stats.expanded < pd.stats.expanded);
        assert_eq!(pa.stats.expanded, a.explored().len());
        assert_eq!(pa.stats.expanded, pa.cells.len());
    }

    #[test]
    fn deterministic_across_repeats() {
        let g = grid(&[
            "..........",
            "..####....",
            ".....#..#.",
            ".##..#..#.",
            "......#...",
        ]);
        let mut a = AStar::default();
        let first = a.plan(&g, Cell::new(0, 0), Cell::new(9, 4)).unwrap();
        let explored = a.explored();
        for _ in 0..3 {
            let again = a.plan(&g, Cell::new(0, 0), Cell::new(9, 4)).unwrap();
            assert_eq!(again.cells, first.cells);
            assert_eq!(a.explored(), explored);
        }
    }
}
