//! The paper's improved A* (section 3.1): directional six-neighbour pruning (eq. 12-13,
//! Table 1), the obstacle-aware adaptive heuristic (eq. 14-15), the turn cost (eq. 16-17) and
//! turning-point smoothing (eq. 18-22), each switchable.
//!
//! # The search
//! The search is the grid search core shared with the conventional A*
//! ([`search`](mod@super::search)), the paper's modules entering it as named functions:
//!
//! - **Pruning** ([`pruned_neighbours`], [`pruning`](mod@super::pruning)): a node `n` is
//!   expanded only in the six directions of Table 1's row for the sector of the angle from `n` to
//!   the goal; the two pointing away from the goal are dropped. The search stops when the goal is taken off the
//!   open list (counted as expanded, as in the conventional A*), so the goal needs no sector.
//! - **Adaptive heuristic** ([`adaptive_heuristic`], [`AdaptiveHeuristic`]): `h'(n) =
//!   exp(-P(n)) * h(n)` (eq. 15 as printed, `exp-neg`) or `exp(+P(n)) * h(n)` (the inverted sign,
//!   `exp-pos`), with `P(n)` the fraction of blocked cells in the rectangle spanned by `n` and
//!   the goal, both included (eq. 14, [`ObstacleCounts::ratio`]) and `h` the Euclidean distance
//!   (eq. 2) or the octile distance.
//! - **Detour guard** ([`ImprovedConfig::detour_guard`]): when the final path is longer than
//!   [`ImprovedConfig::detour_bound`] times the shortest 8-connected path, search again without
//!   pruning, and if that is still too long take the shortest path (smoothed). The returned
//!   path is then never longer than `detour_bound` times the shortest path of the 8-connected
//!   grid under the diagonal rule.
//! - **Turn cost** ([`turn_penalty`]): `g'(n) = g(n) + w * M(n)` (eq. 16), `g` the length in
//!   cells (1 per straight step, `sqrt(2)` per diagonal), `M(n)` the number of direction changes
//!   from the start and `w` = [`ImprovedConfig::turn_weight`] (the paper: `w = 1`). `M` depends on how a cell was
//!   entered, so with the turn cost on, the search runs over *(cell, incoming direction)* states,
//!   numbered `cell * 8 + direction`, plus one start state without a direction; a cell may then be
//!   expanded once per heading. With the turn cost off the states are the cells; with
//!   [`ImprovedConfig::heading_states`] false they are the cells too, and `M` is counted along
//!   each cell's current parent chain (textbook bookkeeping; no optimality for `g'`).
//!
//! # What holds
//! **"The optimum" of a configuration** is the least cost (`length`, plus `w * turns` with the
//! turn cost on) over the paths of *the graph that configuration searches*: the 8-connected grid
//! under the diagonal rule, and with pruning on its sub-graph in which a cell is left only in the
//! six Table 1 directions of its sector (a directed graph: its optimum can be longer than the
//! grid's, or not exist, and then the fallback searches the full grid, whose optimum it is).
//! With heading states off and the turn cost on, the search keeps one state per cell while the
//! cost depends on the heading: there is no graph whose optimum it finds, and nothing below is
//! claimed for it. On that graph, with the module's re-opening of closed states:
//! - `exp-neg` (and `off`): `0 <= h' <= h`: admissible, so the result's cost **equals** the
//!   optimum;
//! - `exp-pos`: `h <= h' <= e h`, a weighted A* with a weight in `[1, e]`: the result costs **at
//!   most `e` times** the optimum (when the goal is taken off the open list, an open state `n` of
//!   an optimal path has `g(n) = g*(n)`, so `C <= g*(n) + e h*(n) <= e C*`). In exchange it
//!   heads for the goal much harder and expands far fewer nodes.
//!
//! The integration tests check both against a brute-force Dijkstra on random grids.
//!
//! Costs are exact fixed point as in [`astar`](super::astar) ([`UNIT`] per cell). A state whose
//! cost improves after it was expanded is re-opened, so the search returns a path that
//! **minimises `g' = length + w * turns` (just the length when the turn cost is off) among the
//! paths of the search graph** (with heading states on): the 8-connected grid under
//! the diagonal rule, restricted to the Table 1 directions when pruning is on. This holds
//! because `0 <= h' <= h <=` the remaining length `<=` the remaining `g'` on every graph
//! considered, i.e. the heuristic is admissible;
//! `exp(-P)` can make it *inconsistent* (a neighbour in a denser rectangle has a much smaller
//! estimate), which is what the re-opening is for. Precisely:
//! - all switches off with the octile heuristic: exactly the conventional A*: a shortest path;
//! - the adaptive heuristic alone never changes the cost of the result, only which of the
//!   equally short paths is found and how many nodes are expanded (a smaller estimate is a
//!   weaker guide, so usually more);
//! - pruning can make the result longer than the shortest 8-connected path, or find none even
//!   though a path exists (a goal reachable only by first moving away from it): then the
//!   [fallback](ImprovedConfig::fallback) reruns the search with all eight directions;
//! - the turn cost trades length for turns: for any path `Q` of the same graph,
//!   `length(result) - length(Q) <= w * (turns(Q) - turns(result))`, so the result may be longer
//!   than the shortest path by at most `w` cells per turn it saves;
//! - smoothing ([`smoothing`](super::smoothing)) never lengthens the searched path.
//!
//! [`SearchStats::expanded`] counts state expansions (re-expansions and the fallback search
//! included); [`GlobalPlanner::explored`] lists the distinct cells expanded, in order.
//!
//! ```
//! use fusionnav::global::improved::{ImprovedAStar, ImprovedConfig};
//! use fusionnav::global::GlobalPlanner;
//! use fusionnav::grid::{Cell, CellState, OccupancyGrid};
//! let mut grid = OccupancyGrid::new(10, 10, 1.0).unwrap();
//! for y in 0..7 {
//!     grid.set(Cell::new(5, y), CellState::Occupied);
//! }
//! let mut planner = ImprovedAStar::new(ImprovedConfig::default());
//! let plan = planner.plan(&grid, Cell::new(0, 0), Cell::new(9, 0)).unwrap();
//! assert_eq!(planner.name(), "improved");
//! assert_eq!(plan.waypoints.first(), Some(&Cell::new(0, 0)));
//! assert_eq!(plan.waypoints.last(), Some(&Cell::new(9, 0)));
//! assert!(plan.waypoints.len() <= 5); // up, over the wall's end, down: few turns
//! assert!(!plan.stats.fallback_used);
//! ```

use super::astar::{Heuristic, UNIT};
use super::detour::ShorterPath;
use super::limits::{timed, Budget};
use super::metrics::polyline_length_cells;
use super::search::{
    move_masks, step_offsets, update_move_masks, CostTerrain, OpenPolicy, Relax, SearchCore,
    Terrain, UniformTerrain,
};
use super::smoothing::Smoothing;
use super::{
    cells_of_indices, check_costmap, check_endpoints, check_terrain, pruning, GlobalPlanner,
    LimitHit, Plan, PlanError, SearchLimits, SearchStats,
};
use crate::config::InvalidField;
use crate::grid::{
    Cell, CellState, Components, Costmap, DiagonalRule, ObstacleCounts, OccupancyGrid,
    UnknownPolicy,
};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Which form of the obstacle-aware heuristic (eq. 14-15) the improved A* uses.
///
/// In TOML: `adaptive_heuristic = "exp-neg" | "exp-pos" | "off"`; `false` means `"off"` and
/// `true` `"exp-neg"` (the keys' older boolean form).
///
/// ```
/// use fusionnav::global::improved::{AdaptiveHeuristic, ImprovedConfig};
/// let c = ImprovedConfig::from_toml_str("adaptive_heuristic = \"exp-neg\"").unwrap();
/// assert_eq!(c.adaptive_heuristic, AdaptiveHeuristic::ExpNeg);
/// let c = ImprovedConfig::from_toml_str("adaptive_heuristic = false").unwrap();
/// assert_eq!(c.adaptive_heuristic, AdaptiveHeuristic::Off);
/// let e = ImprovedConfig::from_toml_str("adaptive_heuristic = \"exp\"").unwrap_err();
/// assert!(e.to_string().contains("exp-neg, exp-pos, off"), "{e}");
/// assert_eq!("exp-pos".parse::<AdaptiveHeuristic>(), Ok(AdaptiveHeuristic::ExpPos));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", try_from = "AdaptiveHeuristicToml")]
pub enum AdaptiveHeuristic {
    /// `h' = h`: the base heuristic unchanged.
    Off,
    /// Eq. 15 as printed, `h' = exp(-P) h`: admissible, the result keeps the optimal cost of the
    /// search graph (see the [module docs](self)); a weaker guide, so more expansions.
    ExpNeg,
    /// The inverted sign, `h' = exp(+P) h <= e h`: a weighted A* with weight at most `e`, so the
    /// result costs at most `e` times the optimum of the search graph; far fewer expansions.
    ExpPos,
}

impl AdaptiveHeuristic {
    /// Every form, in the order the docs list them.
    pub const ALL: [AdaptiveHeuristic; 3] = [Self::Off, Self::ExpNeg, Self::ExpPos];

    /// The name in TOML and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Off => "off",
            Self::ExpNeg => "exp-neg",
            Self::ExpPos => "exp-pos",
        }
    }
}

impl std::fmt::Display for AdaptiveHeuristic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for AdaptiveHeuristic {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                format!("unknown adaptive_heuristic `{s}`: expected exp-neg, exp-pos, off")
            })
    }
}

/// The TOML forms of [`AdaptiveHeuristic`]: a name, or the older boolean.
#[derive(Deserialize)]
#[serde(untagged)]
enum AdaptiveHeuristicToml {
    Bool(bool),
    Name(String),
}

impl TryFrom<AdaptiveHeuristicToml> for AdaptiveHeuristic {
    type Error = String;

    fn try_from(v: AdaptiveHeuristicToml) -> Result<Self, Self::Error> {
        match v {
            AdaptiveHeuristicToml::Bool(false) => Ok(Self::Off),
            AdaptiveHeuristicToml::Bool(true) => Ok(Self::ExpNeg),
            AdaptiveHeuristicToml::Name(s) => s.parse(),
        }
    }
}

/// Eq. 15 and its inverted sign: the base estimate `h` of a node whose rectangle to the goal has
/// obstacle ratio `p` (eq. 14), scaled by `exp(-p)` ([`AdaptiveHeuristic::ExpNeg`]) or
/// `exp(+p)` ([`AdaptiveHeuristic::ExpPos`]).
///
/// ```
/// use fusionnav::global::improved::{adaptive_heuristic, AdaptiveHeuristic};
/// assert_eq!(adaptive_heuristic(AdaptiveHeuristic::Off, 0.5, 10.0), 10.0);
/// assert!((adaptive_heuristic(AdaptiveHeuristic::ExpNeg, 0.5, 10.0) - 10.0 * (-0.5f64).exp()).abs() < 1e-12);
/// assert!(adaptive_heuristic(AdaptiveHeuristic::ExpPos, 1.0, 10.0) <= std::f64::consts::E * 10.0);
/// ```
#[inline]
pub fn adaptive_heuristic(kind: AdaptiveHeuristic, p: f64, h: f64) -> f64 {
    match kind {
        AdaptiveHeuristic::Off => h,
        AdaptiveHeuristic::ExpNeg => (-p).exp() * h,
        AdaptiveHeuristic::ExpPos => p.exp() * h,
    }
}

/// Configuration of the [`ImprovedAStar`]. `Default` is the configuration this project
/// recommends (the paper's modules with the `exp-pos` heuristic and the detour guard; see
/// [`ImprovedConfig::default`]); [`ImprovedConfig::paper`] is the method as the paper prints it.
/// Every switch can be turned off to measure its effect (with all of them off and
/// [`Heuristic::Octile`] it is the conventional A*).
///
/// In TOML every field is optional (missing ones take the default) and unknown fields are
/// rejected:
///
/// ```
/// use fusionnav::global::improved::ImprovedConfig;
/// use fusionnav::global::smoothing::Smoothing;
/// let c = ImprovedConfig::from_toml_str("prune = false\nsmoothing = \"line-of-sight\"").unwrap();
/// assert!(!c.prune && c.adaptive_heuristic == Default::default() && c.turn_cost);
/// assert_eq!(c.smoothing, Smoothing::LineOfSight);
/// assert_eq!(ImprovedConfig::from_toml_str("").unwrap(), ImprovedConfig::default());
/// assert!(ImprovedConfig::from_toml_str("weight = 2").is_err());
/// assert!(ImprovedConfig::from_toml_str("turn_weight = -1.0").is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImprovedConfig {
    /// Directional six-neighbour pruning (eq. 12-13, Table 1). Default: true.
    pub prune: bool,
    /// Obstacle-aware adaptive heuristic (eq. 14-15): `exp-neg` as printed, `exp-pos` the
    /// inverted sign, or `off`. Default: [`AdaptiveHeuristic::ExpPos`] (the paper's node
    /// reductions; see [`ImprovedConfig::default`]).
    pub adaptive_heuristic: AdaptiveHeuristic,
    /// Turn cost `g' = g + w M` (eq. 16-17). Default: true.
    pub turn_cost: bool,
    /// With the turn cost on: search over (cell, incoming direction) states, so that the result
    /// minimises `length + w * turns` exactly (see the [module docs](self)), at the price of
    /// 5-40 times more expansions on the Moving AI maps. Default: false, the bookkeeping of a
    /// textbook cell-based A*, and likely the paper's (it reports *fewer* nodes): one state per
    /// cell, `M(n)` counted along the cell's current parent chain; each cell is expanded about
    /// once, but a cell keeps only its cheapest arrival whatever its heading, so the result need
    /// not minimise `g'`. Grids of more than 2^29 cells always use false.
    pub heading_states: bool,
    /// `w`, the cost of one direction change in cell lengths (on the paper's 1 m grids: metres).
    /// Eq. 16 adds `M(n)` unweighted: default 1.0. Must be finite and `>= 0`.
    pub turn_weight: f64,
    /// The base heuristic `h` that eq. 15 scales. Default: [`Heuristic::Euclidean`] (eq. 2).
    pub heuristic: Heuristic,
    /// Which diagonal steps are allowed. Default: [`DiagonalRule::NoCornerCutting`]: the paper's
    /// improved paths keep clear of obstacle corners (section 4.1, Figure 7: the conventional A*
    /// "may pass through obstacle vertices", the improved one does not).
    pub diagonal: DiagonalRule,
    /// Post-processing of the searched path. Default: [`Smoothing::Fold`] (section 3.1 (3)).
    pub smoothing: Smoothing,
    /// Radius in metres (robot radius plus safety margin) by which obstacles are inflated for
    /// the smoothing checks only; the search runs on the grid given (inflate it beforehand to
    /// search in configuration space). Default: 0.0, the grid as given. The paper inflates for
    /// smoothing but gives no radius; its only robot size is the DWA's 0.65 m collision radius
    /// (Table 8), and on its 1 m cells inflating by any radius below 1 m changes nothing
    /// (inflation compares cell-centre distances, and the nearest centres are 1 m apart), so 0.0
    /// is the paper's behaviour. Must be finite and `>= 0`.
    pub inflation_radius_m: f64,
    /// When the pruned search exhausts without reaching the goal, search again with all eight
    /// directions (and set [`SearchStats::fallback_used`]). Default: true; false is the paper's
    /// exact behaviour (it reports no path).
    pub fallback: bool,
    /// Bound the pruning's (and the turn cost's) detours: see the [module docs](self) and
    /// [`detour_bound`](Self::detour_bound). Default: true; the paper has no guard.
    pub detour_guard: bool,
    /// With [`detour_guard`](Self::detour_guard): the largest allowed ratio of the returned
    /// path's length to the shortest 8-connected path under the diagonal rule. Default: 1.15.
    /// Must be finite and `>= 1`.
    pub detour_bound: f64,
}

impl Default for AdaptiveHeuristic {
    /// [`AdaptiveHeuristic::ExpPos`], the default of [`ImprovedConfig`].
    fn default() -> Self {
        Self::ExpPos
    }
}

impl Default for ImprovedConfig {
    /// The paper's modules (pruning, adaptive heuristic, turn cost, folding), with two changes
    /// chosen from the measurements of `fusionnav experiment global` (README, "The verdict"):
    /// - the heuristic is `exp-pos`: it is the sign that reproduces the paper's node reductions
    ///   (eq. 15 as printed expands more nodes than the conventional A*, on every map), at a
    ///   bounded price in length;
    /// - the detour guard is on with bound 1.15, so that no path is more than 15% longer than
    ///   the shortest one (the paper-faithful planner's worst is 1.45 on the Moving AI maps of
    ///   the tests, from the pruning; the default's 1.1497).
    fn default() -> Self {
        Self {
            prune: true,
            adaptive_heuristic: AdaptiveHeuristic::ExpPos,
            turn_cost: true,
            heading_states: false,
            turn_weight: 1.0,
            heuristic: Heuristic::Euclidean,
            diagonal: DiagonalRule::NoCornerCutting,
            smoothing: Smoothing::Fold,
            inflation_radius_m: 0.0,
            fallback: true,
            detour_guard: true,
            detour_bound: 1.15,
        }
    }
}

/// Why an [`ImprovedConfig`] was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ImprovedConfigError {
    /// The TOML text did not parse or has an unknown or mistyped key (the message names it and
    /// its line).
    #[error("improved A* config: {0}")]
    Toml(String),
    /// A numeric field is out of range (named as in TOML).
    #[error("improved A* config: {0}")]
    Invalid(InvalidField),
}

impl ImprovedConfig {
    /// Every switch off, octile heuristic, no smoothing: the conventional A* (same path length),
    /// under the given diagonal rule.
    ///
    /// ```
    /// use fusionnav::global::improved::ImprovedConfig;
    /// let c = ImprovedConfig::conventional(Default::default());
    /// assert!(!c.prune && !c.turn_cost && !c.detour_guard);
    /// ```
    pub fn conventional(diagonal: DiagonalRule) -> Self {
        Self {
            prune: false,
            adaptive_heuristic: AdaptiveHeuristic::Off,
            turn_cost: false,
            detour_guard: false,
            heuristic: Heuristic::Octile,
            diagonal,
            smoothing: Smoothing::None,
            ..Self::default()
        }
    }

    /// The improved A* as the paper prints it: every module on, eq. 15 with its printed sign
    /// (`exp-neg`), no detour guard (the fallback stays on: without it the paper reports no path
    /// where one exists).
    ///
    /// ```
    /// use fusionnav::global::improved::{AdaptiveHeuristic, ImprovedConfig};
    /// let p = ImprovedConfig::paper();
    /// assert_eq!(p.adaptive_heuristic, AdaptiveHeuristic::ExpNeg);
    /// assert!(p.prune && p.turn_cost && !p.detour_guard);
    /// ```
    pub fn paper() -> Self {
        Self {
            adaptive_heuristic: AdaptiveHeuristic::ExpNeg,
            detour_guard: false,
            ..Self::default()
        }
    }

    /// Checks the numeric fields: `turn_weight` and `inflation_radius_m` finite and `>= 0`,
    /// `detour_bound` finite and `>= 1`.
    pub fn validate(&self) -> Result<(), ImprovedConfigError> {
        let check = |key: &'static str, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(ImprovedConfigError::Invalid(InvalidField::new(
                    key,
                    value,
                    "must be a finite number >= 0",
                )))
            }
        };
        check("turn_weight", self.turn_weight)?;
        if self.turn_weight > MAX_TURN_WEIGHT {
            return Err(ImprovedConfigError::Invalid(InvalidField::new("turn_weight", self.turn_weight, "must be at most 1000 (a turn worth 1000 cells of path; larger weights leave the range of the search's fixed-point costs)")));
        }
        check("inflation_radius_m", self.inflation_radius_m)?;
        if !(self.detour_bound.is_finite() && self.detour_bound >= 1.0) {
            return Err(ImprovedConfigError::Invalid(InvalidField::new(
                "detour_bound",
                self.detour_bound,
                "must be a finite number >= 1",
            )));
        }
        Ok(())
    }

    /// Parses a TOML table of these fields (all optional) and [validates](Self::validate) it.
    pub fn from_toml_str(text: &str) -> Result<Self, ImprovedConfigError> {
        let c: Self = toml::from_str(text).map_err(|e| ImprovedConfigError::Toml(e.to_string()))?;
        c.validate()?;
        Ok(c)
    }
}

/// Largest [`ImprovedConfig::turn_weight`] accepted.
const MAX_TURN_WEIGHT: f64 = 1000.0;

/// The start state of a heading-aware search: `states - 1`.
#[inline]
fn start_state(cells: usize) -> u32 {
    (cells * 8) as u32
}

/// The cell of a search state: with `heading`, states are `cell * 8 + direction` plus the start
/// state; otherwise they are the cells.
#[inline]
fn cell_of_state(grid: &OccupancyGrid, heading: bool, start: Cell, s: u32) -> Cell {
    if !heading {
        grid.cell_of(s as usize)
    } else if s == start_state(grid.len()) {
        start
    } else {
        grid.cell_of(s as usize / 8)
    }
}

/// Largest grid (cells) whose `cells * 8 + 1` heading states are numbered in a `u32`.
const MAX_HEADING_CELLS: usize = (u32::MAX as usize - 1) / 8;

/// What the improved A* derives from the last grid planned on, kept while its
/// [`revision`](OccupancyGrid::revision) is the same (so a query never compares or copies the
/// grid): the connected components under the diagonal rule (an unreachable goal is answered
/// without a search), each cell's allowed steps ([`move_masks`]), the obstacle counts when the
/// adaptive heuristic is on, the inflated map when smoothing inflates.
///
/// When the grid changes in a few cells (a robot's map as it sees obstacles: a replan after
/// each), [`refresh`](Self::refresh) updates the masks around them instead of rebuilding, and
/// keeps the components if no cell became passable: cells that only became blocked cannot join
/// two components, so "not connected" stays true, while "connected" may have become false
/// (`components_stale`); a query that finds no path then relabels before answering, so every
/// answer is the one a fresh cache gives.
#[derive(Clone, Debug)]
struct GridCache {
    revision: u64,
    diagonal: DiagonalRule,
    unknown: UnknownPolicy,
    width: u32,
    /// The grid's states when the cache was last brought up to date.
    states: Vec<CellState>,
    components: Components,
    components_stale: bool,
    moves: Vec<u8>,
    counts: Option<ObstacleCounts>,
    inflated: Option<(f64, OccupancyGrid)>,
    /// The change stamps of the grid `states` were last brought up to date with.
    stamps: Vec<u64>,
    /// Scratch: the cells that changed.
    changed: Vec<Cell>,
}

impl GridCache {
    fn new(grid: &OccupancyGrid, diagonal: DiagonalRule) -> Self {
        let mut states = grid.states().to_vec();
        let (mut stamps, mut changed) = (Vec::new(), Vec::new());
        grid.refresh_copy(&mut states, &mut stamps, &mut changed);
        Self {
            revision: grid.revision(),
            diagonal,
            unknown: grid.unknown_policy(),
            width: grid.width(),
            states,
            components: Components::new(grid, diagonal),
            components_stale: false,
            moves: move_masks(grid, diagonal),
            counts: None,
            inflated: None,
            stamps,
            changed,
        }
    }

    /// Whether [`refresh`](Self::refresh) can bring this cache to `grid`: same size and policy.
    fn fits(&self, grid: &OccupancyGrid, diagonal: DiagonalRule) -> bool {
        self.diagonal == diagonal
            && self.unknown == grid.unknown_policy()
            && self.width == grid.width()
            && self.states.len() == grid.len()
    }

    /// Brings the cache up to date with `grid`, which [`fits`](Self::fits) it.
    fn refresh(&mut self, grid: &OccupancyGrid) {
        self.revision = grid.revision();
        grid.refresh_copy(&mut self.states, &mut self.stamps, &mut self.changed);
        if self.changed.is_empty() {
            return;
        }
        update_move_masks(&mut self.moves, grid, self.diagonal, &self.changed);
        if self.changed.iter().any(|&c| !grid.is_blocked(c)) {
            self.components = Components::new(grid, self.diagonal);
            self.components_stale = false;
        } else {
            self.components_stale = true;
        }
        if let Some(counts) = &mut self.counts {
            counts.apply_changes(grid, &self.changed);
        }
        self.inflated = None;
    }

    /// Whether `a` and `b` are in one component, relabelling first when the labels are stale.
    fn connected_fresh(&mut self, grid: &OccupancyGrid, a: usize, b: usize) -> bool {
        if self.components_stale {
            self.components = Components::new(grid, self.diagonal);
            self.components_stale = false;
        }
        self.components.connected(a, b)
    }
}

/// What a search pass reads from the [`GridCache`].
#[derive(Clone, Copy)]
struct Derived<'a> {
    moves: &'a [u8],
    counts: Option<&'a ObstacleCounts>,
}

/// What one search pass runs on: the grid with what is derived from it, the endpoints, the
/// pass's switches and its budget.
#[derive(Clone, Copy)]
struct Pass<'a> {
    grid: &'a OccupancyGrid,
    derived: Derived<'a>,
    start: Cell,
    goal: Cell,
    /// Table 1's pruning (off for the fallback and the detour guard's retry).
    prune: bool,
    /// (cell, incoming direction) states instead of cells.
    heading: bool,
    budget: Budget,
}

/// The paper's improved A* (see the [module docs](self)), a [`GlobalPlanner`] named
/// `improved`. Holds the shared search loop with its reusable
/// [`SearchWorkspace`](super::search::SearchWorkspace), and what it derives from the last grid
/// (rebuilt only when the grid changes).
#[derive(Clone, Debug, Default)]
pub struct ImprovedAStar {
    config: ImprovedConfig,
    limits: SearchLimits,
    /// The shared search loop, its workspace and the last path's states (boxed: the planner
    /// sits in an enum beside smaller ones).
    core: Box<SearchCore>,
    cache: Option<GridCache>,
    /// Distinct cell indices expanded by the last call, in order of first expansion.
    explored: Vec<u32>,
    /// Per cell: `seen_stamp` when it is in `explored`.
    seen: Vec<u32>,
    seen_stamp: u32,
    width: u32,
    /// With one state per cell: the direction (index) of the step by which each cell reached
    /// this pass got its current cost, 8 for the start. Written with the cost, so it is never
    /// read stale.
    entered: Vec<u8>,
    /// The detour guard's bounded shortest-path search.
    shorter: Box<ShorterPath>,
}

/// The estimate `h'` of the remaining cost from `c`, in fixed-point units ([`UNIT`] per cell):
/// the base heuristic, scaled by [`adaptive_heuristic`] (eq. 15, with the sign `kind` says) when
/// `counts` is given (the adaptive heuristic is on). The one place the improved A*'s heuristic is
/// computed.
#[inline]
fn heuristic_units(
    base: Heuristic,
    kind: AdaptiveHeuristic,
    counts: Option<&ObstacleCounts>,
    c: Cell,
    goal: Cell,
) -> f64 {
    let (dx, dy) = (c.x.abs_diff(goal.x), c.y.abs_diff(goal.y));
    // Fixed point as the conventional A* computes it, so octile is exactly consistent.
    let h = base.estimate_units(dx, dy);
    match counts {
        Some(counts) if h > 0.0 => adaptive_heuristic(kind, counts.ratio(c, goal), h),
        _ => h,
    }
}

/// Index offsets and coordinate steps of the eight directions, in [`Direction::ALL`] order.
const STEPS: [(i32, i32); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

impl ImprovedAStar {
    /// A planner with this configuration. Out-of-range numbers (see
    /// [`ImprovedConfig::validate`]) are treated as 0 by [`plan`](GlobalPlanner::plan).
    pub fn new(config: ImprovedConfig) -> Self {
        Self {
            config,
            ..Self::default()
        }
    }

    /// The configuration.
    pub fn config(&self) -> &ImprovedConfig {
        &self.config
    }

    /// Indices (`y * width + x`) of the distinct cells expanded by the last call, in order of
    /// first expansion (both searches when the fallback ran).
    pub fn explored_indices(&self) -> &[u32] {
        &self.explored
    }

    /// Takes the cache out of `self`, brought up to date with `grid` (put it back after use).
    fn take_cache(&mut self, grid: &OccupancyGrid) -> GridCache {
        let diagonal = self.config.diagonal;
        let mut cache = match self.cache.take() {
            Some(c) if c.revision == grid.revision() && c.diagonal == diagonal => c,
            Some(mut c) if c.fits(grid, diagonal) => {
                c.refresh(grid);
                c
            }
            _ => GridCache::new(grid, diagonal),
        };
        if self.config.adaptive_heuristic != AdaptiveHeuristic::Off && cache.counts.is_none() {
            cache.counts = Some(ObstacleCounts::new(grid));
        }
        cache
    }

    /// One search pass, [`search`](Self::search) on the costmap's terrain when `costed` is given,
    /// else on the grid's (uniform steps; nothing beyond the move masks is read).
    fn search_on(
        &mut self,
        pass: Pass,
        costed: Option<&CostTerrain>,
        stats: &mut SearchStats,
    ) -> Result<Option<u32>, LimitHit> {
        match costed {
            Some(terrain) => self.search(pass, terrain, stats),
            None => self.search(pass, &UniformTerrain::new(pass.grid), stats),
        }
    }

    /// One search pass on `terrain` (over `pass.grid`, whose move masks `pass.derived` holds)
    /// in the shared [`SearchCore`]: the successors of [`ImprovedStep::successors`] (Table 1's
    /// pruning when `pass.prune`, eq. 16-17's turn penalty), the heuristic of
    /// [`heuristic_units`] (eq. 15), closed states re-opened ([`OpenPolicy::Reopening`]);
    /// `pass.heading` selects (cell, direction) states. Returns the goal state reached; adds to
    /// `stats`.
    fn search<T: Terrain>(
        &mut self,
        pass: Pass,
        terrain: &T,
        stats: &mut SearchStats,
    ) -> Result<Option<u32>, LimitHit> {
        let Pass {
            grid,
            derived,
            start,
            goal,
            prune,
            heading,
            budget,
        } = pass;
        let cfg = self.config;
        let n = grid.len();
        let counts = if cfg.adaptive_heuristic != AdaptiveHeuristic::Off {
            derived.counts
        } else {
            None
        };
        let h =
            move |c: Cell| heuristic_units(cfg.heuristic, cfg.adaptive_heuristic, counts, c, goal);
        let states = if heading { n * 8 + 1 } else { n };
        let root = if heading {
            start_state(n)
        } else {
            grid.index(start) as u32
        };
        let start_index = grid.index(start) as u32;
        let goal_index = grid.index(goal) as u32;
        let turn_units = if cfg.turn_cost && cfg.turn_weight.is_finite() && cfg.turn_weight > 0.0 {
            cfg.turn_weight * UNIT
        } else {
            0.0
        };
        // With one state per cell the turn cost needs the direction each cell was entered by.
        let track_entry = !heading && turn_units > 0.0;
        if track_entry {
            if self.entered.len() < n {
                self.entered.resize(n, 8);
            }
            self.entered[start_index as usize] = 8;
        }
        let states_of = StateCells {
            heading,
            root,
            start_index,
        };
        let (seen, seen_stamp, explored) = (&mut self.seen, self.seen_stamp, &mut self.explored);
        let expanded = |s: u32| {
            let ci = states_of.cell_index(s);
            // Distinct cells in order of first expansion, for `explored`.
            let mark = &mut seen[ci as usize];
            if *mark != seen_stamp {
                *mark = seen_stamp;
                explored.push(ci);
            }
            ci == goal_index
        };
        let mut step = ImprovedStep {
            terrain,
            width: grid.width(),
            moves: derived.moves,
            offsets: step_offsets(grid.width()),
            diagonal: cfg.diagonal,
            goal,
            prune,
            states: states_of,
            turn_units,
            entered: track_entry.then_some(&mut self.entered),
        };
        self.core.search(
            states,
            root,
            start,
            OpenPolicy::Reopening,
            h,
            expanded,
            |s, g, relax| step.successors(s, g, relax),
            budget,
            stats,
        )
    }
}

/// How the states of one improved-A* pass map to cells: with `heading`, `cell * 8 + incoming
/// direction` plus the start state `root`; else the cells.
#[derive(Clone, Copy)]
struct StateCells {
    heading: bool,
    root: u32,
    start_index: u32,
}

impl StateCells {
    /// The cell index of state `s`.
    #[inline]
    fn cell_index(self, s: u32) -> u32 {
        if !self.heading {
            s
        } else if s == self.root {
            self.start_index
        } else {
            s / 8
        }
    }
}

/// One improved-A* pass's successor function ([`ImprovedStep::successors`]): the terrain and
/// move masks, and the pass's switches.
struct ImprovedStep<'a, T> {
    terrain: &'a T,
    width: u32,
    moves: &'a [u8],
    offsets: [i64; 8],
    diagonal: DiagonalRule,
    goal: Cell,
    prune: bool,
    states: StateCells,
    /// Eq. 16-17's `w` in fixed point; 0 with the turn cost off.
    turn_units: f64,
    /// With one state per cell and the turn cost on: the direction each cell was last reached by
    /// (8 for the start).
    entered: Option<&'a mut Vec<u8>>,
}

/// Table 1 of the paper: the six of the eight neighbour directions of `cell` kept for the
/// sector of the goal's direction (eq. 12-13), as a bit mask over
/// [`Direction::ALL`](crate::grid::Direction::ALL) (bit `i` for direction `i`): the two pointing
/// away from the goal are dropped ([`pruning::kept_mask`] of [`pruning::sector`]).
///
/// ```
/// use fusionnav::global::improved::pruned_neighbours;
/// use fusionnav::grid::Cell;
/// // Goal due east ([0, 45)): W (bit 4) and SW (bit 5) dropped.
/// assert_eq!(pruned_neighbours(Cell::new(2, 2), Cell::new(9, 2)), 0b1100_1111);
/// ```
#[inline]
pub fn pruned_neighbours(cell: Cell, goal: Cell) -> u8 {
    pruning::kept_mask(pruning::sector(cell, goal))
}

/// Eq. 16-17's turn cost of one step: `w` (in the search's fixed-point units) when the step
/// leaves in direction `outgoing` after entering in another direction `incoming` (both indices
/// of [`Direction::ALL`](crate::grid::Direction::ALL)), 0 when it goes straight on or starts the
/// path (`incoming` `None`). Summed along a path it is the `w * M(n)` of
/// `g'(n) = g(n) + w * M(n)`.
///
/// ```
/// use fusionnav::global::improved::turn_penalty;
/// assert_eq!(turn_penalty(Some(0), 0, 5.0), 0.0); // straight on
/// assert_eq!(turn_penalty(Some(0), 1, 5.0), 5.0); // one turn
/// assert_eq!(turn_penalty(None, 3, 5.0), 0.0); // the start has no heading
/// ```
#[inline]
pub fn turn_penalty(incoming: Option<usize>, outgoing: usize, w_units: f64) -> f64 {
    match incoming {
        Some(i) if i != outgoing => w_units,
        _ => 0.0,
    }
}

impl<T: Terrain> ImprovedStep<'_, T> {
    /// Offers the successors of state `s` (cost `g_s`) to the [`SearchCore`]: the allowed steps
    /// of its cell (its move mask on the terrain), restricted to [`pruned_neighbours`] when
    /// pruning, in direction order, each at the terrain's step cost plus [`turn_penalty`]; a
    /// successor taken records its entry direction in `entered`.
    #[inline]
    fn successors<H: Fn(Cell) -> f64>(&mut self, s: u32, g_s: f64, relax: &mut Relax<'_, H>) {
        let ci = self.states.cell_index(s);
        let cell = Cell::new(ci % self.width, ci / self.width);
        // The direction this state was entered with (None at the start): part of the state,
        // or, with one state per cell, the step from the cell's current parent.
        let incoming: Option<usize> = if self.states.heading {
            (s != self.states.root).then_some(s as usize % 8)
        } else if let Some(entered) = self.entered.as_deref() {
            let d = entered[ci as usize] as usize;
            (d < 8).then_some(d)
        } else {
            None
        };
        let kept = if self.prune {
            pruned_neighbours(cell, self.goal)
        } else {
            0xff
        };
        let moves = self.terrain.restrict_moves(
            self.moves[ci as usize],
            ci as usize,
            &self.offsets,
            self.diagonal,
        );
        let mut dirs = moves & kept;
        while dirs != 0 {
            let d = dirs.trailing_zeros() as usize;
            dirs &= dirs - 1;
            let next_index = (ci as i64 + self.offsets[d]) as u32;
            // The terrain's step cost (a costmap's, search.rs CostTerrain), else its length.
            let cost = if d % 2 == 1 {
                self.terrain.diagonal(next_index as usize)
            } else {
                self.terrain.straight(next_index as usize)
            };
            let g = g_s + cost + turn_penalty(incoming, d, self.turn_units);
            let ns = if self.states.heading {
                next_index * 8 + d as u32
            } else {
                next_index
            };
            let (dx, dy) = STEPS[d];
            let next = Cell::new(
                cell.x.wrapping_add_signed(dx),
                cell.y.wrapping_add_signed(dy),
            );
            // Re-opens closed states too: h' may be inconsistent (module docs).
            if relax.offer(ns, next, g) {
                if let Some(entered) = self.entered.as_deref_mut() {
                    entered[next_index as usize] = d as u8;
                }
            }
        }
    }
}

impl GlobalPlanner for ImprovedAStar {
    fn name(&self) -> &'static str {
        "improved"
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        self.plan_on(grid, None, start, goal)
    }

    /// The improved A* on a costmap (see [`CostTerrain`] for the step cost); the detour guard is
    /// off there (a costmap's path is longer than the shortest on purpose), and smoothing checks
    /// its shortcuts against the costmap ([`Smoothing::apply_on_costmap`]).
    fn plan_on_costmap(
        &mut self,
        grid: &OccupancyGrid,
        costmap: &Costmap,
        start: Cell,
        goal: Cell,
    ) -> Result<Plan, PlanError> {
        check_costmap(grid, costmap)?;
        check_endpoints(grid, start, goal)?;
        let terrain = CostTerrain::new(costmap, start, goal);
        check_terrain(grid, &terrain, start, goal)?;
        self.plan_on(grid, Some(&terrain), start, goal)
    }

    fn explored(&self) -> Vec<Cell> {
        cells_of_indices(&self.explored, self.width)
    }

    fn set_limits(&mut self, limits: SearchLimits) {
        self.limits = limits;
    }
}

impl ImprovedAStar {
    /// [`GlobalPlanner::plan`], on a costmap when `costed` is given.
    fn plan_on(
        &mut self,
        grid: &OccupancyGrid,
        costed: Option<&CostTerrain>,
        start: Cell,
        goal: Cell,
    ) -> Result<Plan, PlanError> {
        let t0 = Instant::now();
        self.explored.clear();
        self.width = grid.width();
        check_endpoints(grid, start, goal)?;
        if self.seen.len() < grid.len() {
            self.seen.resize(grid.len(), 0);
        }
        self.seen_stamp = self.seen_stamp.wrapping_add(1);
        if self.seen_stamp == 0 {
            self.seen.iter_mut().for_each(|s| *s = 0);
            self.seen_stamp = 1;
        }
        let mut cache = self.take_cache(grid);
        let budget = Budget::new(self.limits, t0);
        let result = self.plan_with(grid, costed, &mut cache, start, goal, budget);
        self.cache = Some(cache);
        timed(result, t0)
    }
}

impl ImprovedAStar {
    /// Search (with fallback) and smoothing on checked endpoints; `planning_time` is left to the
    /// caller.
    fn plan_with(
        &mut self,
        grid: &OccupancyGrid,
        costed: Option<&CostTerrain>,
        cache: &mut GridCache,
        start: Cell,
        goal: Cell,
        budget: Budget,
    ) -> Result<Plan, PlanError> {
        let (a, b) = (grid.index(start), grid.index(goal));
        if !cache.components.connected(a, b) {
            return Err(PlanError::NoPath(SearchStats::default()));
        }
        let result = self.plan_connected(grid, costed, cache, start, goal, budget);
        // Stale labels said "connected": a failed query answers as fresh labels would.
        if result.is_err() && cache.components_stale && !cache.connected_fresh(grid, a, b) {
            return Err(PlanError::NoPath(SearchStats::default()));
        }
        result
    }

    /// [`plan_with`](Self::plan_with) once the components say `start` and `goal` may be joined.
    fn plan_connected(
        &mut self,
        grid: &OccupancyGrid,
        costed: Option<&CostTerrain>,
        cache: &mut GridCache,
        start: Cell,
        goal: Cell,
        budget: Budget,
    ) -> Result<Plan, PlanError> {
        let cfg = self.config;
        let heading = cfg.turn_cost && cfg.heading_states && grid.len() <= MAX_HEADING_CELLS;
        let mut stats = SearchStats::default();
        let derived = Derived {
            moves: &cache.moves,
            counts: cache.counts.as_ref(),
        };
        let pass = Pass {
            grid,
            derived,
            start,
            goal,
            prune: cfg.prune,
            heading,
            budget,
        };
        let mut found = self
            .search_on(pass, costed, &mut stats)
            .map_err(|hit| PlanError::LimitReached(hit, stats))?;
        if found.is_none() && cfg.prune && cfg.fallback {
            stats.fallback_used = true;
            let unpruned = Pass {
                prune: false,
                ..pass
            };
            found = self
                .search_on(unpruned, costed, &mut stats)
                .map_err(|hit| PlanError::LimitReached(hit, stats))?;
        }
        if found.is_none() {
            return Err(PlanError::NoPath(stats));
        }
        let inflated = &mut cache.inflated;
        if let Some(terrain) = costed {
            let cells = self.path_cells(grid, start);
            let smoothed = cfg
                .smoothing
                .apply_on_costmap(grid, terrain.costmap(), &cells);
            return Ok(Plan {
                cells: smoothed.cells,
                waypoints: smoothed.waypoints,
                stats,
                start_substitute: None,
            });
        }
        let plan = self.finish(grid, inflated, start, stats);
        if !cfg.detour_guard {
            return Ok(plan);
        }
        self.guard_detour(pass, inflated, plan)
    }

    /// The detour guard (see the [module docs](self)): `plan` unless it is longer than
    /// `detour_bound` times the shortest path (checked by the octile distance, then by a
    /// [`ShorterPath`] search bounded by `length / detour_bound`); then the unpruned search's
    /// path if that is short enough, else the shortest path, smoothed. Every search's
    /// expansions are counted.
    fn guard_detour(
        &mut self,
        pass: Pass,
        inflated: &mut Option<(f64, OccupancyGrid)>,
        plan: Plan,
    ) -> Result<Plan, PlanError> {
        let (grid, start, goal) = (pass.grid, pass.start, pass.goal);
        let bound = self.config.detour_bound.max(1.0);
        let length = polyline_length_cells(&plan.waypoints);
        let slack = 1e-9 * length.max(1.0);
        let (dx, dy) = (start.x.abs_diff(goal.x), start.y.abs_diff(goal.y));
        // The octile distance is a lower bound of the shortest path: most paths stop here.
        if length <= bound * Heuristic::Octile.estimate(dx, dy) + slack {
            return Ok(plan);
        }
        let mut stats = plan.stats;
        let limit = length / bound - slack;
        let diagonal = self.config.diagonal;
        let shorter = self.shorter.below(grid, start, goal, diagonal, limit);
        stats.expanded += self.shorter.expanded;
        let Some((cells, best)) = shorter else {
            return Ok(Plan { stats, ..plan });
        };
        stats.detour_guard_used = true;
        if self.config.prune {
            let unpruned = Pass {
                prune: false,
                ..pass
            };
            let found = self
                .search_on(unpruned, None, &mut stats)
                .map_err(|hit| PlanError::LimitReached(hit, stats))?;
            if found.is_some() {
                let retry = self.finish(grid, inflated, start, stats);
                if polyline_length_cells(&retry.waypoints) <= bound * best + slack {
                    return Ok(retry);
                }
                stats = retry.stats;
            }
        }
        Ok(self.smooth(grid, inflated, cells, stats))
    }

    /// The plan of the last search's path, smoothed.
    fn finish(
        &mut self,
        grid: &OccupancyGrid,
        inflated: &mut Option<(f64, OccupancyGrid)>,
        start: Cell,
        stats: SearchStats,
    ) -> Plan {
        let cells = self.path_cells(grid, start);
        self.smooth(grid, inflated, cells, stats)
    }

    /// The cells of the last search's path (the core's).
    fn path_cells(&self, grid: &OccupancyGrid, start: Cell) -> Vec<Cell> {
        let heading =
            self.config.turn_cost && self.config.heading_states && grid.len() <= MAX_HEADING_CELLS;
        self.core
            .path_cells(|s| cell_of_state(grid, heading, start, s))
    }

    /// `cells` smoothed as configured (on the inflated map when a radius is set).
    fn smooth(
        &self,
        grid: &OccupancyGrid,
        inflated: &mut Option<(f64, OccupancyGrid)>,
        cells: Vec<Cell>,
        stats: SearchStats,
    ) -> Plan {
        let cfg = self.config;
        if cfg.smoothing == Smoothing::None {
            return Plan::from_cells(cells, stats);
        }
        let radius = cfg.inflation_radius_m;
        let smoothed = if radius.is_finite() && radius > 0.0 {
            let mut map = match inflated.take() {
                Some((r, g)) if r == radius => g,
                _ => grid.inflate(radius),
            };
            let smoothed = cfg.smoothing.apply_in_place(grid, &mut map, &cells);
            *inflated = Some((radius, map));
            smoothed
        } else {
            cfg.smoothing.apply_inflated(grid, grid, &cells)
        };
        Plan {
            cells: smoothed.cells,
            waypoints: smoothed.waypoints,
            stats,
            start_substitute: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::global::astar::{AStar, AStarConfig};
    use crate::global::polyline_length_cells;
    use crate::grid::CellState;

    #[test]
    fn a_refreshed_cache_answers_as_a_fresh_one() {
        // One planner kept across a changing grid (cells blocked as a robot sees them, now and
        // then one cleared) against a new planner per query: the same plans, the same errors,
        // the same work done; the queries include walled-off goals.
        let without_time = |r: Result<Plan, PlanError>| match r {
            Ok(mut p) => {
                p.stats.planning_time = Default::default();
                Ok(p)
            }
            Err(PlanError::NoPath(mut st)) => {
                st.planning_time = Default::default();
                Err(format!("no path {st:?}"))
            }
            Err(e) => Err(e.to_string()),
        };
        let mut k: u32 = 9;
        let mut next = |n: u32| {
            k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            (k >> 16) % n
        };
        let (w, h) = (23, 17);
        for config in [ImprovedConfig::default(), ImprovedConfig::paper()] {
            let mut grid = OccupancyGrid::new(w, h, 1.0).unwrap();
            let mut kept = ImprovedAStar::new(config);
            let mut no_paths = 0;
            for round in 0..120 {
                for _ in 0..next(8) {
                    grid.set(Cell::new(next(w), next(h)), CellState::Occupied);
                }
                if round % 7 == 0 {
                    grid.set(Cell::new(next(w), next(h)), CellState::Free);
                }
                let (a, b) = (Cell::new(next(w), next(h)), Cell::new(next(w), next(h)));
                if grid.is_blocked(a) || grid.is_blocked(b) {
                    continue;
                }
                let fresh = without_time(ImprovedAStar::new(config).plan(&grid, a, b));
                no_paths += fresh.is_err() as usize;
                assert_eq!(without_time(kept.plan(&grid, a, b)), fresh, "round {round}");
            }
            assert!(no_paths > 3, "only {no_paths} queries without a path");
        }
    }

    /// A grid from text rows, top row first: `#` occupied, anything else free.
    fn grid(rows: &[&str]) -> OccupancyGrid {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        let mut g = OccupancyGrid::new(w, h, 1.0).unwrap();
        for (r, row) in rows.iter().enumerate() {
            for (x, ch) in row.chars().enumerate() {
                if ch == '#' {
                    g.set(Cell::new(x as u32, h - 1 - r as u32), CellState::Occupied);
                }
            }
        }
        g
    }

    fn turns(cells: &[Cell]) -> usize {
        crate::global::metrics::turning_points(cells)
            .len()
            .saturating_sub(2)
    }

    fn unsmoothed(mut c: ImprovedConfig) -> ImprovedConfig {
        c.smoothing = Smoothing::None;
        c
    }

    #[test]
    fn default_is_the_papers_modules_with_exp_pos_and_the_guard() {
        let c = ImprovedConfig::default();
        assert!(c.prune && c.turn_cost && c.fallback && c.detour_guard);
        assert_eq!(c.adaptive_heuristic, AdaptiveHeuristic::ExpPos);
        assert_eq!(c.detour_bound, 1.15);
        assert_eq!(c.turn_weight, 1.0);
        assert_eq!(c.heuristic, Heuristic::Euclidean);
        assert_eq!(c.diagonal, DiagonalRule::NoCornerCutting);
        assert_eq!(c.smoothing, Smoothing::Fold);
        assert_eq!(c.inflation_radius_m, 0.0);
        assert!(c.validate().is_ok());
        let bad = ImprovedConfig {
            inflation_radius_m: f64::NAN,
            ..c
        };
        assert!(matches!(
            bad.validate(),
            Err(ImprovedConfigError::Invalid(InvalidField { field, .. })) if field == "inflation_radius_m"
        ));
        let e = ImprovedConfig::from_toml_str("prune = 3").unwrap_err();
        assert!(e.to_string().contains("prune"), "{e}");
    }

    #[test]
    fn start_equals_goal() {
        let g = grid(&["...", "..."]);
        let mut p = ImprovedAStar::default();
        let plan = p.plan(&g, Cell::new(1, 1), Cell::new(1, 1)).unwrap();
        assert_eq!(plan.cells, vec![Cell::new(1, 1)]);
        assert_eq!(plan.waypoints, vec![Cell::new(1, 1)]);
        assert_eq!(plan.stats.expanded, 1);
    }

    #[test]
    fn conventional_config_matches_astar() {
        let g = grid(&[
            "..........",
            "..####....",
            ".....#..#.",
            ".##..#..#.",
            "......#...",
        ]);
        let mut imp =
            ImprovedAStar::new(ImprovedConfig::conventional(DiagonalRule::NoCornerCutting));
        let mut a = AStar::new(AStarConfig::default());
        for (s, t) in [((0, 0), (9, 4)), ((9, 0), (0, 4)), ((4, 2), (7, 1))] {
            let (s, t) = (Cell::new(s.0, s.1), Cell::new(t.0, t.1));
            let pi = imp.plan(&g, s, t).unwrap();
            a.plan(&g, s, t).unwrap();
            let li = polyline_length_cells(&pi.cells);
            assert!((li - a.last_cost().unwrap()).abs() < 1e-9, "{s} -> {t}");
        }
    }

    #[test]
    fn turn_cost_trades_length_for_turns() {
        // Open field, goal off the axes: the shortest paths can have one turn (diagonal then
        // straight), but tie-breaking may produce a staircase; with turn cost exactly 1 turn.
        let g = OccupancyGrid::new(12, 8, 1.0).unwrap();
        let (s, t) = (Cell::new(0, 0), Cell::new(11, 5));
        let base = ImprovedConfig::conventional(DiagonalRule::NoCornerCutting);
        let mut p = ImprovedAStar::new(ImprovedConfig {
            turn_cost: true,
            ..base
        });
        let plan = p.plan(&g, s, t).unwrap();
        assert_eq!(turns(&plan.cells), 1);
        let len = polyline_length_cells(&plan.cells);
        assert!((len - (6.0 + 5.0 * 2f64.sqrt())).abs() < 1e-9);
    }

    #[test]
    fn heading_states_count_turns_exactly() {
        // A corridor that forces two turns.
        let g = grid(&["#####...", "#####.##", "......##"]);
        let mut p = ImprovedAStar::new(unsmoothed(ImprovedConfig {
            prune: false,
            ..ImprovedConfig::default()
        }));
        let plan = p.plan(&g, Cell::new(0, 0), Cell::new(7, 2)).unwrap();
        assert_eq!(turns(&plan.cells), 2);
        assert_eq!(
            plan.waypoints,
            vec![
                Cell::new(0, 0),
                Cell::new(5, 0),
                Cell::new(5, 2),
                Cell::new(7, 2)
            ]
        );
    }

    #[test]
    fn cell_states_count_turns_along_the_parent_chain() {
        let g = grid(&["#####...", "#####.##", "......##"]);
        let mut p = ImprovedAStar::new(unsmoothed(ImprovedConfig {
            heading_states: false,
            ..ImprovedConfig::default()
        }));
        let plan = p.plan(&g, Cell::new(0, 0), Cell::new(7, 2)).unwrap();
        assert_eq!(turns(&plan.cells), 2);
        // One state per cell: no cell is expanded twice here.
        assert_eq!(plan.stats.expanded, p.explored().len());
        // An open field: the turn cost still straightens the path.
        let open = OccupancyGrid::new(12, 8, 1.0).unwrap();
        let plan = p.plan(&open, Cell::new(0, 0), Cell::new(11, 5)).unwrap();
        assert!(turns(&plan.cells) <= 2, "{:?}", plan.waypoints);
    }

    #[test]
    fn fallback_rescues_a_goal_behind_the_start() {
        // The goal (right) is reachable only by going left around a wall: in sector 0 the
        // pruned search may not step W or SW, so it is stuck in the pocket.
        let g = grid(&[".......", ".#####.", "..S#.G.", ".####.."]);
        let s = Cell::new(2, 1);
        let t = Cell::new(5, 1);
        let mut exact = ImprovedAStar::new(ImprovedConfig {
            fallback: false,
            ..ImprovedConfig::default()
        });
        match exact.plan(&g, s, t) {
            Err(PlanError::NoPath(stats)) => assert!(!stats.fallback_used),
            other => panic!("expected no path, got {other:?}"),
        }
        let mut p = ImprovedAStar::default();
        let plan = p.plan(&g, s, t).unwrap();
        assert!(plan.stats.fallback_used);
        assert_eq!(plan.cells.first(), Some(&s));
        assert_eq!(plan.cells.last(), Some(&t));
    }

    #[test]
    fn explored_lists_distinct_cells() {
        let g = grid(&["....", ".##.", "...."]);
        let mut p = ImprovedAStar::default();
        p.plan(&g, Cell::new(0, 0), Cell::new(3, 2)).unwrap();
        let e = p.explored();
        let mut d = e.clone();
        d.sort();
        d.dedup();
        assert_eq!(d.len(), e.len());
        assert_eq!(e.first(), Some(&Cell::new(0, 0)));
        assert_eq!(p.explored_indices().len(), e.len());
    }

    #[test]
    fn endpoint_errors() {
        let g = grid(&["#.", ".."]);
        let mut p = ImprovedAStar::default();
        assert_eq!(
            p.plan(&g, Cell::new(0, 1), Cell::new(1, 0)),
            Err(PlanError::StartBlocked(Cell::new(0, 1)))
        );
        assert_eq!(
            p.plan(&g, Cell::new(0, 0), Cell::new(9, 0)),
            Err(PlanError::GoalOutside(Cell::new(9, 0)))
        );
    }

    #[test]
    fn invalid_numbers_do_not_panic() {
        let g = grid(&["....", ".##.", "...."]);
        for (w, r) in [
            (f64::NAN, f64::INFINITY),
            (-5.0, -1.0),
            (f64::INFINITY, f64::NAN),
        ] {
            let mut p = ImprovedAStar::new(ImprovedConfig {
                turn_weight: w,
                inflation_radius_m: r,
                ..ImprovedConfig::default()
            });
            let plan = p.plan(&g, Cell::new(0, 0), Cell::new(3, 2)).unwrap();
            assert_eq!(plan.waypoints.last(), Some(&Cell::new(3, 2)));
        }
    }
}
