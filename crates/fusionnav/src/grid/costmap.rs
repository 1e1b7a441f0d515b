//! A Nav2-style costmap for the global plan: lethal cells, the inscribed radius and an
//! exponentially decaying cost out to an inflation radius, as `nav2_costmap_2d`'s
//! `InflationLayer` computes it.
//!
//! **Cost values** (Nav2's): [`FREE_SPACE`] 0, graded costs 1..=[`MAX_NON_OBSTACLE`] 252,
//! [`INSCRIBED_INFLATED_OBSTACLE`] 253, [`LETHAL_OBSTACLE`] 254, [`NO_INFORMATION`] 255.
//! For a cell whose centre lies at Euclidean distance `d` (m, between cell centres) from the
//! nearest occupied cell's centre:
//! - `d = 0` (the cell is occupied): 254;
//! - `0 < d <= inscribed_radius`: 253 (the robot's disc centred here would overlap the obstacle);
//! - `inscribed_radius < d <= inflation_radius`:
//!   `floor(252 * exp(-cost_scaling_factor * (d - inscribed_radius)))`
//!   (`InflationLayer::computeCost`);
//! - beyond the inflation radius: 0.
//!
//! Unknown cells are always 255 and are not obstacles (Nav2 does not inflate unknown space):
//! distances are to occupied cells only. Distances within 1e-9 m of the inscribed or the
//! inflation radius count as on it.
//!
//! **Building** is linear in the number of cells: one exact Euclidean distance transform
//! ([`DistanceField`], Felzenszwalb-Huttenlocher) of the occupied cells, then one table look-up
//! per cell (squared distances between cell centres are integers, so the cost of every squared
//! distance up to the inflation radius is tabulated once).
//!
//! **Local update** ([`Costmap::update`]): when some cells of the grid change, only the cells
//! within the inflation radius of a changed cell can change cost. Changed cells are grouped by
//! tiles of [`TILE`] x [`TILE`] cells; for each group the box of its changed cells grown by the
//! inflation radius is recomputed from a distance transform of that box grown once more by the
//! radius (every obstacle that can be within the radius of a recomputed cell lies in it). The
//! result equals a full rebuild (a property test checks it).
//!
//! ```
//! use fusionnav::grid::{Cell, CellState, Costmap, CostmapConfig, OccupancyGrid};
//! use fusionnav::grid::costmap::{INSCRIBED_INFLATED_OBSTACLE, LETHAL_OBSTACLE};
//! let mut grid = OccupancyGrid::new(12, 3, 0.1).unwrap();
//! grid.set(Cell::new(0, 1), CellState::Occupied);
//! let params = CostmapConfig {
//!     inflation_radius: Some(0.5),
//!     cost_scaling_factor: Some(3.0),
//!     ..CostmapConfig::default()
//! }
//! .resolve(0.2, &grid)
//! .unwrap();
//! let costmap = Costmap::new(&grid, params);
//! assert_eq!(costmap.cost(Cell::new(0, 1)), LETHAL_OBSTACLE);
//! assert_eq!(costmap.cost(Cell::new(2, 1)), INSCRIBED_INFLATED_OBSTACLE); // 0.2 m away
//! // 0.3 m away: 252 * exp(-3 * (0.3 - 0.2)) = 186.7
//! assert_eq!(costmap.cost(Cell::new(3, 1)), 186);
//! assert_eq!(costmap.cost(Cell::new(6, 1)), 0); // 0.6 m: beyond the inflation radius
//! ```

use super::{Cell, CellState, DistanceField, OccupancyGrid, UnknownPolicy};
use crate::config::InvalidField;
use serde::{Deserialize, Serialize};

/// Nav2's cost of a cell no obstacle's inflation reaches.
pub const FREE_SPACE: u8 = 0;
/// The largest graded (non-obstacle) cost.
pub const MAX_NON_OBSTACLE: u8 = 252;
/// Nav2's cost of a cell within the inscribed radius of an obstacle: the robot centred there
/// collides.
pub const INSCRIBED_INFLATED_OBSTACLE: u8 = 253;
/// Nav2's cost of an occupied cell.
pub const LETHAL_OBSTACLE: u8 = 254;
/// Nav2's cost of an unknown cell.
pub const NO_INFORMATION: u8 = 255;

/// Distances this close (m) to the inscribed or inflation radius count as on it.
const EPS_M: f64 = 1e-9;

/// Side of the tiles by which [`Costmap::update`] groups changed cells.
pub const TILE: u32 = 32;

/// Costmap settings, with Nav2's names; every field optional, resolved against the robot and the
/// map by [`resolve`](Self::resolve) (so that a robot model can supply the derived values).
///
/// In TOML (a scenario's `[costmap]` table; unknown fields rejected):
///
/// ```
/// use fusionnav::grid::CostmapConfig;
/// let c: CostmapConfig = toml::from_str("inflation_radius = 0.6\ncost_scaling_factor = 5.0").unwrap();
/// assert_eq!(c.inflation_radius, Some(0.6));
/// assert!(toml::from_str::<CostmapConfig>("inflation = 1.0").is_err());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CostmapConfig {
    /// Whether the navigator plans on the costmap (Nav2's layer parameter `enabled`). Default:
    /// in the robust profile yes, in the paper's no (the paper plans on the map as it is).
    pub enabled: Option<bool>,
    /// Distance (m) out to which obstacles raise the cost. Unset here: Nav2's default 0.55 m
    /// (the inscribed radius when that is larger); a robot model derives it instead (the one
    /// formula, [`nav::robot::inflation_radius`](crate::nav::robot::inflation_radius), which
    /// scenarios, the ROS node and `plan --costmap` use). Must be finite and `>= inscribed_radius`.
    pub inflation_radius: Option<f64>,
    /// Exponential decay rate (1/m) of the cost beyond the inscribed radius. Default 3.0 (the
    /// value of Nav2's `nav2_params.yaml` for the global costmap). Must be finite and `>= 0`.
    pub cost_scaling_factor: Option<f64>,
    /// Radius (m) within which a cell is [`INSCRIBED_INFLATED_OBSTACLE`]. Default (derived): the
    /// robot's radius. Must be finite and `>= 0`.
    pub inscribed_radius: Option<f64>,
    /// Whether the planners may enter unknown cells ([`NO_INFORMATION`]) (Nav2's planner
    /// parameter `allow_unknown`). Default (derived): as the grid's [`UnknownPolicy`] says.
    pub allow_unknown: Option<bool>,
    /// Weight of a cell's cost in the step cost of the global search (Nav2 Smac's
    /// `cost_travel_multiplier`): a step of length `l` (1 or `sqrt(2)` cells) into a cell of cost
    /// `c <= 252` costs `l * (1 + cost_travel_multiplier * c / 252)`. Default 2.0 (Smac's). Must be
    /// finite, `>= 0` and `<= 50`.
    pub cost_travel_multiplier: Option<f64>,
}

/// Nav2's default `inflation_radius`, m.
pub const DEFAULT_INFLATION_RADIUS: f64 = 0.55;
/// Default `cost_scaling_factor`, 1/m.
pub const DEFAULT_COST_SCALING_FACTOR: f64 = 3.0;
/// Default `cost_travel_multiplier`.
pub const DEFAULT_COST_TRAVEL_MULTIPLIER: f64 = 2.0;
/// Largest accepted `cost_travel_multiplier` (keeps the search's fixed-point costs exact).
pub const MAX_COST_TRAVEL_MULTIPLIER: f64 = 50.0;

/// Resolved costmap settings: every value set (see [`CostmapConfig`] for each).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CostmapParams {
    /// m.
    pub inflation_radius: f64,
    /// 1/m.
    pub cost_scaling_factor: f64,
    /// m.
    pub inscribed_radius: f64,
    /// Whether unknown cells are passable.
    pub allow_unknown: bool,
    /// Cost weight in the search's step cost.
    pub cost_travel_multiplier: f64,
}

/// Why costmap settings were rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CostmapError {
    /// A value is out of range (named as in `[costmap]`).
    #[error("costmap: {0}")]
    Invalid(InvalidField),
    /// The grid given to [`Costmap::update`] has another size than the costmap.
    #[error("costmap is {width}x{height} cells but the grid is {grid_width}x{grid_height}")]
    SizeMismatch {
        /// Costmap columns.
        width: u32,
        /// Costmap rows.
        height: u32,
        /// Grid columns.
        grid_width: u32,
        /// Grid rows.
        grid_height: u32,
    },
}

impl CostmapConfig {
    /// Every unset value filled in (see the fields) for a robot of `robot_radius` m on `grid`,
    /// and every value checked.
    ///
    /// ```
    /// use fusionnav::grid::{CostmapConfig, OccupancyGrid};
    /// let grid = OccupancyGrid::new(4, 4, 0.05).unwrap();
    /// let p = CostmapConfig::default().resolve(0.3, &grid).unwrap();
    /// assert_eq!(p.inscribed_radius, 0.3);
    /// assert!((p.inflation_radius - 0.55).abs() < 1e-12); // Nav2's default
    /// let big = CostmapConfig::default().resolve(0.6, &grid).unwrap();
    /// assert!((big.inflation_radius - 0.6).abs() < 1e-12); // never inside the robot
    /// assert!(CostmapConfig { inflation_radius: Some(0.1), ..Default::default() }.resolve(0.3, &grid).is_err());
    /// ```
    pub fn resolve(
        &self,
        robot_radius: f64,
        grid: &OccupancyGrid,
    ) -> Result<CostmapParams, CostmapError> {
        let invalid = |key: &'static str, value: f64, reason: &'static str| {
            Err(CostmapError::Invalid(InvalidField::new(key, value, reason)))
        };
        let inscribed = self.inscribed_radius.unwrap_or(robot_radius);
        if !(inscribed.is_finite() && inscribed >= 0.0) {
            return invalid(
                "inscribed_radius",
                inscribed,
                "must be a finite number >= 0",
            );
        }
        let inflation = self
            .inflation_radius
            .unwrap_or(DEFAULT_INFLATION_RADIUS.max(inscribed));
        if !(inflation.is_finite() && inflation >= inscribed) {
            return invalid(
                "inflation_radius",
                inflation,
                "must be a finite number >= inscribed_radius (the robot's radius)",
            );
        }
        let scaling = self
            .cost_scaling_factor
            .unwrap_or(DEFAULT_COST_SCALING_FACTOR);
        if !(scaling.is_finite() && scaling >= 0.0) {
            return invalid(
                "cost_scaling_factor",
                scaling,
                "must be a finite number >= 0",
            );
        }
        let multiplier = self
            .cost_travel_multiplier
            .unwrap_or(DEFAULT_COST_TRAVEL_MULTIPLIER);
        if !(multiplier.is_finite() && (0.0..=MAX_COST_TRAVEL_MULTIPLIER).contains(&multiplier)) {
            return invalid(
                "cost_travel_multiplier",
                multiplier,
                "must be a finite number in [0, 50]",
            );
        }
        Ok(CostmapParams {
            inflation_radius: inflation,
            cost_scaling_factor: scaling,
            inscribed_radius: inscribed,
            allow_unknown: self
                .allow_unknown
                .unwrap_or(grid.unknown_policy() == UnknownPolicy::Free),
            cost_travel_multiplier: multiplier,
        })
    }
}

/// Nav2's `InflationLayer::computeCost` for a cell at `distance_m` from the nearest obstacle:
/// 254 at 0, 253 within the inscribed radius, `floor(252 exp(-k (d - r_i)))` out to the
/// inflation radius, 0 beyond.
///
/// ```
/// use fusionnav::grid::costmap::{compute_cost, CostmapParams};
/// let p = CostmapParams { inflation_radius: 1.0, cost_scaling_factor: 10.0, inscribed_radius: 0.2,
///     allow_unknown: false, cost_travel_multiplier: 2.0 };
/// assert_eq!(compute_cost(0.0, &p), 254);
/// assert_eq!(compute_cost(0.2, &p), 253);
/// assert_eq!(compute_cost(0.25, &p), (252.0 * (-0.5f64).exp()) as u8);
/// assert_eq!(compute_cost(1.01, &p), 0);
/// ```
pub fn compute_cost(distance_m: f64, p: &CostmapParams) -> u8 {
    if distance_m <= 0.0 {
        LETHAL_OBSTACLE
    } else if distance_m <= p.inscribed_radius {
        INSCRIBED_INFLATED_OBSTACLE
    } else if distance_m <= p.inflation_radius {
        let factor = (-p.cost_scaling_factor * (distance_m - p.inscribed_radius)).exp();
        (MAX_NON_OBSTACLE as f64 * factor) as u8
    } else {
        FREE_SPACE
    }
}

/// A grid of Nav2 costs built from an [`OccupancyGrid`] (see the [module docs](self)).
/// Equal when size, resolution, settings and every cost agree (revisions are ignored).
#[derive(Debug)]
pub struct Costmap {
    width: u32,
    height: u32,
    resolution: f64,
    params: CostmapParams,
    costs: Vec<u8>,
    /// Cost of every squared distance in cells `0..=max_sq` (beyond: 0).
    table: Vec<u8>,
    /// See [`Costmap::revision`].
    revision: u64,
}

/// `clone_from` reuses the target's buffers (no allocation when the sizes agree).
impl Clone for Costmap {
    fn clone(&self) -> Self {
        Self {
            width: self.width,
            height: self.height,
            resolution: self.resolution,
            params: self.params,
            costs: self.costs.clone(),
            table: self.table.clone(),
            revision: self.revision,
        }
    }

    fn clone_from(&mut self, source: &Self) {
        self.width = source.width;
        self.height = source.height;
        self.resolution = source.resolution;
        self.params = source.params;
        self.costs.clone_from(&source.costs);
        self.table.clone_from(&source.table);
        self.revision = source.revision;
    }
}

impl PartialEq for Costmap {
    fn eq(&self, other: &Self) -> bool {
        self.width == other.width
            && self.height == other.height
            && self.resolution == other.resolution
            && self.params == other.params
            && self.costs == other.costs
    }
}

impl Costmap {
    /// The costmap of `grid` (linear time; see the [module docs](self)).
    pub fn new(grid: &OccupancyGrid, params: CostmapParams) -> Self {
        let table = cost_table(&params, grid.resolution());
        let occupied: Vec<bool> = grid
            .states()
            .iter()
            .map(|&s| s == CellState::Occupied)
            .collect();
        let field =
            DistanceField::from_mask(grid.width(), grid.height(), grid.resolution(), &occupied);
        let costs = grid
            .states()
            .iter()
            .enumerate()
            .map(|(i, &s)| cost_of(s, field.squared_cells_at_index(i), &table))
            .collect();
        Self {
            width: grid.width(),
            height: grid.height(),
            resolution: grid.resolution(),
            params,
            costs,
            table,
            revision: fresh_revision(),
        }
    }

    /// Recomputes the costs near `changed`, the cells of `grid` whose state changed since this
    /// costmap was built or last updated: only cells within the inflation radius of a changed
    /// cell (see the [module docs](self)). Returns how many costs changed (0: the costmap is as
    /// it was, and its [`revision`](Self::revision) is unchanged). Changed cells outside the grid
    /// are ignored.
    pub fn update(
        &mut self,
        grid: &OccupancyGrid,
        changed: &[Cell],
    ) -> Result<usize, CostmapError> {
        if grid.width() != self.width || grid.height() != self.height {
            return Err(CostmapError::SizeMismatch {
                width: self.width,
                height: self.height,
                grid_width: grid.width(),
                grid_height: grid.height(),
            });
        }
        let mut inside: Vec<Cell> = changed
            .iter()
            .copied()
            .filter(|c| c.x < self.width && c.y < self.height)
            .collect();
        if inside.is_empty() {
            return Ok(0);
        }
        // Group by tile, deterministically.
        inside.sort_by_key(|c| (c.y / TILE, c.x / TILE, c.y, c.x));
        inside.dedup();
        let reach = self.reach_cells();
        let mut altered = 0;
        let mut start = 0;
        while start < inside.len() {
            let tile = |c: &Cell| (c.y / TILE, c.x / TILE);
            let key = tile(&inside[start]);
            let mut end = start;
            let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
            while end < inside.len() && tile(&inside[end]) == key {
                let c = inside[end];
                x0 = x0.min(c.x);
                y0 = y0.min(c.y);
                x1 = x1.max(c.x);
                y1 = y1.max(c.y);
                end += 1;
            }
            altered += self.recompute_box(grid, (x0, y0, x1, y1), reach);
            start = end;
        }
        if altered > 0 {
            self.revision = fresh_revision();
        }
        Ok(altered)
    }

    /// Cells (Chebyshev) an obstacle's influence reaches: `ceil(inflation_radius / resolution)`.
    fn reach_cells(&self) -> u32 {
        let r = (self.params.inflation_radius / self.resolution).ceil();
        if r.is_finite() && r >= 0.0 {
            (r as u32).min(self.width.max(self.height))
        } else {
            self.width.max(self.height)
        }
    }

    /// Recomputes the cells of the box `(x0, y0, x1, y1)` (inclusive) grown by `reach`; returns
    /// how many costs changed.
    fn recompute_box(
        &mut self,
        grid: &OccupancyGrid,
        b: (u32, u32, u32, u32),
        reach: u32,
    ) -> usize {
        let (w, h) = (self.width, self.height);
        let grow =
            |lo: u32, hi: u32, by: u32, n: u32| (lo.saturating_sub(by), (hi + by).min(n - 1));
        // Inner: the cells that may change; outer: every obstacle that may reach them.
        let (ix0, ix1) = grow(b.0, b.2, reach, w);
        let (iy0, iy1) = grow(b.1, b.3, reach, h);
        let (ox0, ox1) = grow(ix0, ix1, reach, w);
        let (oy0, oy1) = grow(iy0, iy1, reach, h);
        let (ow, oh) = (ox1 - ox0 + 1, oy1 - oy0 + 1);
        let states = grid.states();
        let gw = w as usize;
        let mut occupied = Vec::with_capacity(ow as usize * oh as usize);
        for y in oy0..=oy1 {
            let row = y as usize * gw;
            occupied.extend(
                states[row + ox0 as usize..=row + ox1 as usize]
                    .iter()
                    .map(|&s| s == CellState::Occupied),
            );
        }
        let field = DistanceField::from_mask(ow, oh, self.resolution, &occupied);
        let mut altered = 0;
        for y in iy0..=iy1 {
            for x in ix0..=ix1 {
                let i = y as usize * gw + x as usize;
                let local = (y - oy0) as usize * ow as usize + (x - ox0) as usize;
                let c = cost_of(states[i], field.squared_cells_at_index(local), &self.table);
                if self.costs[i] != c {
                    self.costs[i] = c;
                    altered += 1;
                }
            }
        }
        altered
    }

    /// The cost of a cell; [`NO_INFORMATION`] outside the grid.
    #[inline]
    pub fn cost(&self, cell: Cell) -> u8 {
        if cell.x < self.width && cell.y < self.height {
            self.costs[cell.y as usize * self.width as usize + cell.x as usize]
        } else {
            NO_INFORMATION
        }
    }

    /// Every cost, row-major from the bottom-left cell (as [`OccupancyGrid::states`]).
    #[inline]
    pub fn costs(&self) -> &[u8] {
        &self.costs
    }

    /// The resolved settings.
    pub fn params(&self) -> &CostmapParams {
        &self.params
    }

    /// Columns.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Cell size, m.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// A number that identifies these costs: never handed out before in this process, renewed
    /// by every [`update`](Self::update) that changes a cost (a clone keeps it). What a
    /// publisher compares to decide whether to send the costmap again.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Whether a cell of this cost blocks the global search: inscribed and lethal always,
    /// unknown unless [`CostmapParams::allow_unknown`].
    #[inline]
    pub fn blocks(&self, cost: u8) -> bool {
        match cost {
            NO_INFORMATION => !self.params.allow_unknown,
            c => c >= INSCRIBED_INFLATED_OBSTACLE,
        }
    }

    /// Whether a cell of this cost is a safe place for the robot's centre: neither lethal nor
    /// inscribed (graded costs 0..=252), or unknown when unknown space is allowed. What the
    /// global search may pass through without exemption.
    #[inline]
    pub fn is_safe(&self, cost: u8) -> bool {
        !self.blocks(cost)
    }

    /// The way from `start` to the nearest [safe](Self::is_safe) cell within `max_radius_m` of
    /// it: `start` first, the safe cell last, every step 8-adjacent, through cells that are not
    /// lethal (nor unknown when unknown is not allowed) and never cutting the corner between
    /// two of them. The nearest is by Euclidean distance between cell centres among the safe
    /// cells so reachable (ties: the lower row, then the lower column); `start` alone when it is
    /// safe itself. `None` when no safe cell is so reachable within the radius, or `start` is
    /// off the costmap.
    ///
    /// A robot whose centre stands on a lethal or inscribed cell (it has grazed an obstacle, or
    /// one was seen next to it) plans from this cell instead of failing, the way out prefixed
    /// to the path (see `nav::Navigator`'s start rule).
    ///
    /// ```
    /// use fusionnav::grid::{Cell, CellState, Costmap, CostmapConfig, OccupancyGrid};
    /// let mut grid = OccupancyGrid::new(12, 1, 0.1).unwrap();
    /// grid.set(Cell::new(0, 0), CellState::Occupied);
    /// let p = CostmapConfig::default().resolve(0.2, &grid).unwrap();
    /// let costmap = Costmap::new(&grid, p);
    /// // From the obstacle itself: the nearest cell more than 0.2 m from it is 0.3 m east.
    /// let way = costmap.way_to_safe_cell(Cell::new(0, 0), 0.5).unwrap();
    /// assert_eq!(way, [0, 1, 2, 3].map(|x| Cell::new(x, 0)));
    /// assert!(costmap.way_to_safe_cell(Cell::new(0, 0), 0.25).is_none()); // none within 0.25 m
    /// assert_eq!(costmap.way_to_safe_cell(Cell::new(5, 0), 0.0).unwrap(), [Cell::new(5, 0)]);
    /// ```
    pub fn way_to_safe_cell(&self, start: Cell, max_radius_m: f64) -> Option<Vec<Cell>> {
        if start.x >= self.width || start.y >= self.height || !max_radius_m.is_finite() {
            return None;
        }
        if self.is_safe(self.cost(start)) {
            return Some(vec![start]);
        }
        let r = (max_radius_m.max(0.0) / self.resolution).floor() as i64;
        let r2 = max_radius_m.max(0.0) / self.resolution;
        let r2 = r2 * r2 + 1e-9;
        let side = (2 * r + 1) as usize;
        let (x0, y0) = (start.x as i64 - r, start.y as i64 - r);
        // Parent of each cell of the (2r+1)^2 window, as a window index; usize::MAX: unreached.
        let mut parent = vec![usize::MAX; side * side];
        let local = |x: i64, y: i64| ((y - y0) as usize) * side + (x - x0) as usize;
        let passable = |x: i64, y: i64| {
            x >= 0 && y >= 0 && (x as u32) < self.width && (y as u32) < self.height && {
                let c = self.cost(Cell::new(x as u32, y as u32));
                c != LETHAL_OBSTACLE && (c != NO_INFORMATION || self.params.allow_unknown)
            }
        };
        let s = local(start.x as i64, start.y as i64);
        parent[s] = s;
        let mut queue = std::collections::VecDeque::from([(start.x as i64, start.y as i64)]);
        let mut best: Option<(f64, i64, i64)> = None;
        while let Some((x, y)) = queue.pop_front() {
            for (dx, dy) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let (nx, ny) = (x + dx, y + dy);
                let (ex, ey) = ((nx - start.x as i64) as f64, (ny - start.y as i64) as f64);
                if ex * ex + ey * ey > r2 || !passable(nx, ny) {
                    continue;
                }
                if dx != 0 && dy != 0 && !(passable(x + dx, y) && passable(x, y + dy)) {
                    continue;
                }
                let n = local(nx, ny);
                if parent[n] != usize::MAX {
                    continue;
                }
                parent[n] = local(x, y);
                queue.push_back((nx, ny));
                if self.is_safe(self.cost(Cell::new(nx as u32, ny as u32))) {
                    let d = ex * ex + ey * ey;
                    if best.is_none_or(|(bd, bx, by)| (d, ny, nx) < (bd, by, bx)) {
                        best = Some((d, nx, ny));
                    }
                }
            }
        }
        let (_, bx, by) = best?;
        let mut way = Vec::new();
        let mut i = local(bx, by);
        loop {
            let (x, y) = (x0 + (i % side) as i64, y0 + (i / side) as i64);
            way.push(Cell::new(x as u32, y as u32));
            if i == s {
                break;
            }
            i = parent[i];
        }
        way.reverse();
        Some(way)
    }

    /// The grid of what blocks the search: `grid` with every free (or allowed unknown) cell that
    /// this costmap [`blocks`](Self::blocks) occupied. What smoothing checks its segments on.
    /// A grid of another size is returned as it is.
    pub fn blocked_grid(&self, grid: &OccupancyGrid) -> OccupancyGrid {
        if grid.len() != self.costs.len() {
            return grid.clone();
        }
        // One pass building the states (a `set` per blocked cell would take a revision each).
        let states = grid
            .states()
            .iter()
            .zip(&self.costs)
            .map(|(&s, &c)| {
                if self.blocks(c) && !grid.blocks(s) {
                    CellState::Occupied
                } else {
                    s
                }
            })
            .collect();
        OccupancyGrid::from_states(grid.width(), grid.height(), grid.resolution(), states)
            .map(|g| {
                g.with_origin(grid.origin())
                    .with_unknown_policy(grid.unknown_policy())
            })
            .unwrap_or_else(|_| grid.clone())
    }

    /// The Nav2 cost of travelling the straight segment between two cell centres, in cells:
    /// its length times `1 + cost_travel_multiplier * mean cost / 252`, the mean over the cells
    /// the segment touches (costs above 252 count as 252). The measure by which smoothing
    /// compares a shortcut with the path it replaces.
    pub fn segment_cost(&self, a: Cell, b: Cell) -> f64 {
        let (mut sum, mut n) = (0.0, 0usize);
        super::supercover::walk(a, b, |c, _| {
            sum += self.cost(c).min(MAX_NON_OBSTACLE) as f64;
            n += 1;
            true
        });
        let mean = if n > 0 { sum / n as f64 } else { 0.0 };
        let dx = a.x as f64 - b.x as f64;
        let dy = a.y as f64 - b.y as f64;
        dx.hypot(dy) * (1.0 + self.params.cost_travel_multiplier * mean / MAX_NON_OBSTACLE as f64)
    }

    /// Nav2's translation of a cost to a `nav_msgs/OccupancyGrid` value (its
    /// `cost_translation_table`): 0 -> 0, 1..=252 -> 1..=98, 253 -> 99, 254 -> 100, 255 -> -1.
    ///
    /// ```
    /// use fusionnav::grid::Costmap;
    /// assert_eq!(Costmap::occupancy_value(0), 0);
    /// assert_eq!(Costmap::occupancy_value(1), 1);
    /// assert_eq!(Costmap::occupancy_value(252), 98);
    /// assert_eq!(Costmap::occupancy_value(253), 99);
    /// assert_eq!(Costmap::occupancy_value(254), 100);
    /// assert_eq!(Costmap::occupancy_value(255), -1);
    /// ```
    pub fn occupancy_value(cost: u8) -> i8 {
        match cost {
            FREE_SPACE => 0,
            INSCRIBED_INFLATED_OBSTACLE => 99,
            LETHAL_OBSTACLE => 100,
            NO_INFORMATION => -1,
            // Nav2: 1 + (97 * (i - 1)) / 251.
            c => (1 + (97 * (c as i32 - 1)) / 251) as i8,
        }
    }
}

/// A number never handed out before in this process.
fn fresh_revision() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// The cost of every squared distance in cells up to the inflation radius.
fn cost_table(p: &CostmapParams, resolution: f64) -> Vec<u8> {
    let r = p.inflation_radius / resolution;
    let max_sq = if r.is_finite() {
        (r * r + 1e-9).floor().min(1e8) as usize
    } else {
        0
    };
    (0..=max_sq)
        .map(|sq| {
            let d = (sq as f64).sqrt() * resolution;
            if sq > 0 && d <= p.inscribed_radius + EPS_M {
                INSCRIBED_INFLATED_OBSTACLE
            } else {
                // Within max_sq the cell is inside the inflation radius.
                compute_cost(d.min(p.inflation_radius), p)
            }
        })
        .collect()
}

/// The cost of a cell of state `state` whose squared distance to the nearest occupied cell is
/// `sq` cells^2.
#[inline]
fn cost_of(state: CellState, sq: f64, table: &[u8]) -> u8 {
    match state {
        CellState::Occupied => LETHAL_OBSTACLE,
        CellState::Unknown => NO_INFORMATION,
        CellState::Free => {
            if sq < table.len() as f64 {
                table[sq as usize]
            } else {
                FREE_SPACE
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn params(inflation: f64, scaling: f64, inscribed: f64) -> CostmapParams {
        CostmapParams {
            inflation_radius: inflation,
            cost_scaling_factor: scaling,
            inscribed_radius: inscribed,
            allow_unknown: false,
            cost_travel_multiplier: 2.0,
        }
    }

    /// The costs by the formula, with the nearest obstacle found by brute force.
    fn brute(grid: &OccupancyGrid, p: &CostmapParams) -> Vec<u8> {
        let obstacles: Vec<Cell> = (0..grid.len())
            .map(|i| grid.cell_of(i))
            .filter(|&c| grid.state(c) == CellState::Occupied)
            .collect();
        (0..grid.len())
            .map(|i| {
                let c = grid.cell_of(i);
                match grid.state(c) {
                    CellState::Occupied => 254,
                    CellState::Unknown => 255,
                    CellState::Free => {
                        let d = obstacles
                            .iter()
                            .map(|o| {
                                (o.x as f64 - c.x as f64).hypot(o.y as f64 - c.y as f64)
                                    * grid.resolution()
                            })
                            .fold(f64::INFINITY, f64::min);
                        if d <= p.inscribed_radius + 1e-9 {
                            253
                        } else if d <= p.inflation_radius + 1e-9 {
                            (252.0 * (-p.cost_scaling_factor * (d - p.inscribed_radius)).exp())
                                as u8
                        } else {
                            0
                        }
                    }
                }
            })
            .collect()
    }

    fn random_grid(w: u32, h: u32, res: f64, cells: &[(u8, u8)]) -> OccupancyGrid {
        let mut g = OccupancyGrid::new(w, h, res).unwrap();
        for &(v, kind) in cells {
            let i = v as usize * 7919 % g.len();
            let state = if kind % 5 == 0 {
                CellState::Unknown
            } else {
                CellState::Occupied
            };
            g.set(g.cell_of(i), state);
        }
        g
    }

    #[test]
    fn values_follow_nav2s_formula() {
        let mut seed = 99u64;
        for trial in 0..20u32 {
            let (w, h) = (5 + trial % 17, 4 + (trial * 5) % 13);
            let mut g = OccupancyGrid::new(w, h, 0.05).unwrap();
            for i in 0..g.len() {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                if (seed >> 33) % 100 < 4 {
                    g.set(g.cell_of(i), CellState::Occupied);
                }
            }
            let p = params(
                0.05 * (2.0 + trial as f64 % 6.0),
                2.0 + trial as f64,
                0.05 * (trial % 3) as f64,
            );
            let costmap = Costmap::new(&g, p);
            assert_eq!(costmap.costs(), &brute(&g, &p)[..], "trial {trial}");
        }
    }

    #[test]
    fn no_obstacle_is_all_free_and_unknown_stays_unknown() {
        let mut g = OccupancyGrid::new(6, 4, 0.1).unwrap();
        g.set(Cell::new(3, 3), CellState::Unknown);
        let c = Costmap::new(&g, params(0.5, 3.0, 0.2));
        assert_eq!(c.cost(Cell::new(3, 3)), NO_INFORMATION);
        assert_eq!(c.cost(Cell::new(3, 2)), FREE_SPACE);
        assert_eq!(c.cost(Cell::new(30, 2)), NO_INFORMATION);
        assert!(c.blocks(NO_INFORMATION) && c.blocks(253) && !c.blocks(252));
    }

    #[test]
    fn update_reports_a_size_mismatch() {
        let g = OccupancyGrid::new(6, 4, 0.1).unwrap();
        let mut c = Costmap::new(&g, params(0.5, 3.0, 0.2));
        let other = OccupancyGrid::new(5, 4, 0.1).unwrap();
        assert!(matches!(
            c.update(&other, &[Cell::new(0, 0)]),
            Err(CostmapError::SizeMismatch { .. })
        ));
        let before = c.revision();
        assert_eq!(c.update(&g, &[Cell::new(0, 0), Cell::new(99, 0)]), Ok(0));
        assert_eq!(c.revision(), before);
        let mut g2 = g.clone();
        g2.set(Cell::new(0, 0), CellState::Occupied);
        assert!(c.update(&g2, &[Cell::new(0, 0)]).unwrap() > 0);
        assert_ne!(c.revision(), before);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// A local update equals a full rebuild.
        #[test]
        fn update_equals_rebuild(
            w in 1u32..80, h in 1u32..70,
            before in prop::collection::vec((any::<u8>(), any::<u8>()), 0..60),
            changes in prop::collection::vec((any::<u16>(), 0u8..3), 0..40),
            inflation in 0.0f64..0.8, inscribed in 0.0f64..0.3, scaling in 0.0f64..12.0,
        ) {
            let mut g = random_grid(w, h, 0.05, &before);
            let p = params(inflation.max(inscribed), scaling, inscribed);
            let mut costmap = Costmap::new(&g, p);
            let mut changed = Vec::new();
            for &(v, s) in &changes {
                let c = g.cell_of(v as usize % g.len());
                let state = [CellState::Free, CellState::Occupied, CellState::Unknown][s as usize];
                if g.state(c) != state {
                    g.set(c, state);
                    changed.push(c);
                }
            }
            costmap.update(&g, &changed).unwrap();
            let rebuilt = Costmap::new(&g, p);
            prop_assert_eq!(costmap.costs(), rebuilt.costs());
        }
    }
}
