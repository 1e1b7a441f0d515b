//! The navigator of section 3.3: global plan, sub-goals, the local planner, and replanning.

use super::key_nodes::key_nodes;
use super::polyline::Polyline;
use crate::global::{GlobalPlanner, Plan, PlanError};
use crate::grid::{Cell, DistanceField, OccupancyGrid};
use crate::local::{
    Circle, ConfigError, Dwa, DwaConfig, DwaWeights, LocalPlanner, LocalView, Pose, RobotState,
    Twist,
};
use serde::{Deserialize, Serialize};

/// Navigator settings, the `[navigator]` table of a scenario. Every field is optional in TOML
/// and unknown keys are rejected.
///
/// ```
/// use fusionnav::nav::NavigatorConfig;
/// let c: NavigatorConfig = toml::from_str("d_th = 0.5\nreplan = false").unwrap();
/// assert_eq!((c.d_th, c.replan, c.lookahead), (0.5, false, 2.0));
/// assert!(toml::from_str::<NavigatorConfig>("dth = 1").is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NavigatorConfig {
    /// `d_th` of eq. 31, m: the robot switches to the next key node when it is closer than this
    /// to the current one. Default 1.0 (one cell of the paper's maps; the paper gives no value).
    /// Must be positive.
    pub d_th: f64,
    /// Replan from the current pose when a newly seen obstacle blocks the rest of the global
    /// path. Default true; false is the paper's exact behaviour (the DWA alone goes round).
    pub replan: bool,
    /// Distance (m) along the global path from the robot's projection onto it to the look-ahead
    /// point that the look-ahead methods (`astar-dwa`, `m-astar-dwa`) drive to (a pure-pursuit
    /// style carrot). Default 2.0 (two cells). Must be positive.
    pub lookahead: f64,
}

impl Default for NavigatorConfig {
    fn default() -> Self {
        Self {
            d_th: 1.0,
            replan: true,
            lookahead: 2.0,
        }
    }
}

impl NavigatorConfig {
    /// Checks the fields; the error names the first one at fault.
    ///
    /// ```
    /// use fusionnav::nav::NavigatorConfig;
    /// let c = NavigatorConfig { d_th: -1.0, ..NavigatorConfig::default() };
    /// assert_eq!(c.validate().unwrap_err().0, "d_th");
    /// ```
    pub fn validate(&self) -> Result<(), (&'static str, f64)> {
        for (field, v) in [("d_th", self.d_th), ("lookahead", self.lookahead)] {
            if !(v.is_finite() && v > 0.0) {
                return Err((field, v));
            }
        }
        Ok(())
    }
}

/// How the navigator chooses the local planner's sub-goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Guidance {
    /// The key nodes of the global path, in turn (eq. 30-31).
    KeyNodes,
    /// The point [`NavigatorConfig::lookahead`] metres along the global path ahead of the robot.
    Lookahead,
}

/// A heading weight that grows as the robot nears the goal:
/// `heading(d) = heading_0 * (1 + gain * exp(-d / scale))`, `d` the distance (m) from the
/// robot to the final goal. Far away the other terms (the path term) dominate; near the goal the
/// heading term is up to `1 + gain` times stronger, so the robot turns in rather than orbiting.
///
/// ```
/// use fusionnav::nav::HeadingSchedule;
/// let h = HeadingSchedule { gain: 2.0, scale: 2.0 };
/// assert_eq!(h.factor(0.0), 3.0);
/// assert!(h.factor(20.0) < 1.001);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeadingSchedule {
    /// Extra factor at the goal.
    pub gain: f64,
    /// Decay length, m.
    pub scale: f64,
}

impl HeadingSchedule {
    /// The factor on the heading weight at distance `d` m from the goal.
    pub fn factor(&self, d: f64) -> f64 {
        if !(self.scale > 0.0 && d.is_finite()) {
            return 1.0;
        }
        1.0 + self.gain * (-d.max(0.0) / self.scale).exp()
    }
}

/// The global planners a navigator can use.
///
/// Any method can be given another planner, e.g. Jump Point Search for fast replanning on large
/// maps:
///
/// ```
/// use fusionnav::global::JumpPointSearch;
/// use fusionnav::grid::{Cell, CellState, OccupancyGrid};
/// use fusionnav::local::{DwaConfig, Pose};
/// use fusionnav::nav::{Method, MethodSpec, Navigator, NavigatorConfig, Planner};
/// let mut map = OccupancyGrid::new(20, 10, 1.0).unwrap();
/// for y in 0..8 {
///     map.set(Cell::new(10, y), CellState::Occupied);
/// }
/// let spec = MethodSpec {
///     planner: Planner::Jps(JumpPointSearch::default()),
///     ..Method::AStarDwa.spec(None)
/// };
/// let mut nav = Navigator::new(spec, NavigatorConfig::default(), DwaConfig::default(), 0.3).unwrap();
/// nav.start(&map, Pose::new(1.5, 1.5, 0.0), (18.5, 1.5)).unwrap();
/// let plan = &nav.plans()[0];
/// assert!(plan.cells.iter().any(|c| c.y >= 8)); // over the wall's end
/// assert_eq!(plan.cells.last(), Some(&Cell::new(18, 1)));
/// ```
#[derive(Clone, Debug)]
pub enum Planner {
    /// The conventional A*.
    AStar(crate::global::AStar),
    /// The paper's improved A*.
    Improved(crate::global::ImprovedAStar),
    /// The clearance-keeping A* of `m-astar-dwa`.
    Clearance(super::methods::ClearanceAStar),
    /// Jump Point Search: the conventional A*'s paths, found faster.
    Jps(crate::global::JumpPointSearch),
}

impl GlobalPlanner for Planner {
    fn name(&self) -> &'static str {
        match self {
            Planner::AStar(p) => p.name(),
            Planner::Improved(p) => p.name(),
            Planner::Clearance(p) => p.name(),
            Planner::Jps(p) => p.name(),
        }
    }

    fn plan(&mut self, grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<Plan, PlanError> {
        match self {
            Planner::AStar(p) => p.plan(grid, start, goal),
            Planner::Improved(p) => p.plan(grid, start, goal),
            Planner::Clearance(p) => p.plan(grid, start, goal),
            Planner::Jps(p) => p.plan(grid, start, goal),
        }
    }

    fn explored(&self) -> Vec<Cell> {
        match self {
            Planner::AStar(p) => p.explored(),
            Planner::Improved(p) => p.explored(),
            Planner::Clearance(p) => p.explored(),
            Planner::Jps(p) => p.explored(),
        }
    }

    fn set_limits(&mut self, limits: crate::global::SearchLimits) {
        match self {
            Planner::AStar(p) => p.set_limits(limits),
            Planner::Improved(p) => p.set_limits(limits),
            Planner::Clearance(p) => p.set_limits(limits),
            Planner::Jps(p) => p.set_limits(limits),
        }
    }
}

/// The parts that make a navigation method: which global planner, how sub-goals are chosen, the
/// DWA weights and an optional distance-dependent heading weight.
#[derive(Clone, Debug)]
pub struct MethodSpec {
    /// The global planner.
    pub planner: Planner,
    /// How the sub-goal is chosen.
    pub guidance: Guidance,
    /// The DWA weights (the heading weight before any schedule).
    pub weights: DwaWeights,
    /// Scales the heading weight each cycle by the distance to the goal, when set.
    pub heading: Option<HeadingSchedule>,
}

/// What the robot knows in one control cycle.
#[derive(Clone, Copy, Debug)]
pub struct Perception<'a> {
    /// The known map at the map's resolution (global planning, the blocked-path check).
    pub known: &'a OccupancyGrid,
    /// The known map at the local resolution.
    pub fine: &'a OccupancyGrid,
    /// Distance field of `fine`.
    pub field: &'a DistanceField,
    /// Moving obstacles in sight.
    pub dynamic: &'a [Circle],
    /// Changes whenever the known map changes (see
    /// [`Knowledge::generation`](crate::sim::sensor::Knowledge::generation)).
    pub generation: u64,
}

/// One global plan of an episode, for records and pictures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanRecord {
    /// Simulated time at which it was made, s.
    pub time: f64,
    /// The path polyline in world metres: start cell centre, vertices, the goal.
    pub waypoints: Vec<(f64, f64)>,
    /// Every cell of the path (serialised as `[x, y]` pairs).
    #[serde(serialize_with = "serialize_cells")]
    pub cells: Vec<Cell>,
    /// Its key nodes (eq. 30), world metres; the last is the goal.
    pub key_nodes: Vec<(f64, f64)>,
    /// Whether the planner had to fall back (pruned search failed, or the clearance-keeping
    /// search found nothing).
    pub fallback_used: bool,
}

/// The command of one control cycle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct NavCommand {
    /// Velocity command for the next control period.
    pub twist: Twist,
    /// The sub-goal the local planner drove toward (world metres).
    pub subgoal: (f64, f64),
    /// The local planner found no admissible sample and braked.
    pub braking: bool,
    /// A global replan happened in this cycle.
    pub replanned: bool,
}

/// The navigator: a global plan, the current sub-goal, the DWA, and replanning when a newly
/// seen obstacle blocks the remaining path (see the [module docs](super)).
#[derive(Clone, Debug)]
pub struct Navigator {
    config: NavigatorConfig,
    spec: MethodSpec,
    dwa: Dwa,
    robot_radius: f64,
    goal: (f64, f64),
    goal_cell: Cell,
    plans: Vec<PlanRecord>,
    polyline: Polyline,
    nodes: Vec<(f64, f64)>,
    cells: Vec<Cell>,
    node_index: usize,
    segment: usize,
    arc: f64,
    cell_index: usize,
    generation: u64,
    replans: usize,
    replan_failures: usize,
    path_buf: Vec<(f64, f64)>,
}

impl Navigator {
    /// A navigator for a method. `robot_radius` (m) inflates the known map for the blocked-path
    /// check. Fails when the DWA settings or weights are invalid, or `config` is (reported as
    /// the DWA error of the field).
    pub fn new(
        spec: MethodSpec,
        config: NavigatorConfig,
        dwa: DwaConfig,
        robot_radius: f64,
    ) -> Result<Self, ConfigError> {
        if let Err((field, value)) = config.validate() {
            return Err(ConfigError::Invalid {
                field,
                value,
                reason: "navigator setting must be a positive finite number",
            });
        }
        let mut dwa = Dwa::new(dwa)?;
        dwa.set_weights(spec.weights)?;
        Ok(Self {
            config,
            spec,
            dwa,
            robot_radius: if robot_radius.is_finite() {
                robot_radius.max(0.0)
            } else {
                0.0
            },
            goal: (0.0, 0.0),
            goal_cell: Cell::default(),
            plans: Vec::new(),
            polyline: Polyline::default(),
            nodes: Vec::new(),
            cells: Vec::new(),
            node_index: 0,
            segment: 0,
            arc: 0.0,
            cell_index: 0,
            generation: 0,
            replans: 0,
            replan_failures: 0,
            path_buf: Vec::new(),
        })
    }

    /// Plans the first global path from `start` to `goal` (world metres) on the known map.
    pub fn start(
        &mut self,
        known: &OccupancyGrid,
        start: Pose,
        goal: (f64, f64),
    ) -> Result<(), PlanError> {
        self.goal = goal;
        let goal_cell = cell_at(known, goal.0, goal.1).map_err(PlanError::GoalOutside)?;
        self.goal_cell = goal_cell;
        self.plan_from(known, start, 0.0)
    }

    /// Plans from `pose` to the goal and makes it the current path.
    fn plan_from(&mut self, known: &OccupancyGrid, pose: Pose, time: f64) -> Result<(), PlanError> {
        let from = cell_at(known, pose.x, pose.y).map_err(PlanError::StartOutside)?;
        let plan = self.spec.planner.plan(known, from, self.goal_cell)?;
        let mut waypoints: Vec<(f64, f64)> = plan
            .waypoints
            .iter()
            .map(|&c| known.cell_center(c))
            .collect();
        if let Some(last) = waypoints.last_mut() {
            *last = self.goal;
        }
        let mut nodes = key_nodes(known, &plan.waypoints);
        match nodes.last_mut() {
            Some(last) => *last = self.goal,
            None => nodes.push(self.goal),
        }
        self.polyline = Polyline::new(waypoints.clone());
        self.nodes = nodes.clone();
        self.cells = plan.cells.clone();
        self.node_index = 0;
        self.segment = 0;
        self.arc = 0.0;
        self.cell_index = 0;
        self.plans.push(PlanRecord {
            time,
            waypoints,
            cells: plan.cells,
            key_nodes: nodes,
            fallback_used: plan.stats.fallback_used,
        });
        Ok(())
    }

    /// Whether a remaining path cell is blocked on `known` inflated by the robot radius.
    fn path_blocked(&self, known: &OccupancyGrid) -> bool {
        let inflated = known.inflate(self.robot_radius);
        self.cells[self.cell_index.min(self.cells.len())..]
            .iter()
            .any(|&c| inflated.is_blocked(c))
    }

    /// Moves the path progress (segment, arc length, cell index) to the robot's position.
    fn track(&mut self, known: &OccupancyGrid, x: f64, y: f64) {
        let window = 2.0 * self.config.lookahead + 2.0 * known.resolution() + 1.0;
        let (segment, arc) = self
            .polyline
            .project((x, y), self.segment, self.arc + window);
        self.segment = segment;
        self.arc = self.arc.max(arc);
        let cells_window = 10 + (window / known.resolution()).ceil() as usize;
        let end = (self.cell_index + cells_window).min(self.cells.len());
        let mut best = (self.cell_index, f64::INFINITY);
        for (i, &c) in self.cells[self.cell_index.min(end)..end].iter().enumerate() {
            let (cx, cy) = known.cell_center(c);
            let d2 = (cx - x).powi(2) + (cy - y).powi(2);
            if d2 < best.1 {
                best = (self.cell_index + i, d2);
            }
        }
        self.cell_index = best.0;
    }

    /// One control cycle at simulated time `time`: replan if needed, choose the sub-goal, run
    /// the DWA.
    pub fn step(&mut self, time: f64, state: &RobotState, p: &Perception) -> NavCommand {
        let pose = state.pose;
        let mut replanned = false;
        if p.generation != self.generation {
            self.generation = p.generation;
            if self.config.replan && !self.cells.is_empty() && self.path_blocked(p.known) {
                match self.plan_from(p.known, pose, time) {
                    Ok(()) => {
                        self.replans += 1;
                        replanned = true;
                    }
                    Err(_) => self.replan_failures += 1,
                }
            }
        }
        self.track(p.known, pose.x, pose.y);
        let subgoal = match self.spec.guidance {
            Guidance::KeyNodes => {
                while self.node_index + 1 < self.nodes.len()
                    && pose
                        .distance_to(self.nodes[self.node_index].0, self.nodes[self.node_index].1)
                        < self.config.d_th
                {
                    self.node_index += 1;
                }
                self.nodes
                    .get(self.node_index)
                    .copied()
                    .unwrap_or(self.goal)
            }
            Guidance::Lookahead => {
                let s = self.arc + self.config.lookahead;
                if s >= self.polyline.length() {
                    self.goal
                } else {
                    self.polyline.point_at(s)
                }
            }
        };
        if let Some(schedule) = self.spec.heading {
            let mut w = self.spec.weights;
            w.heading *= schedule.factor(pose.distance_to(self.goal.0, self.goal.1));
            // Valid by construction: a non-negative weight times a factor >= 1.
            let _ = self.dwa.set_weights(w);
        }
        let mut view = LocalView::new(p.field, p.fine).with_dynamic(p.dynamic);
        if self.dwa.weights().path > 0.0 {
            self.polyline
                .remaining_from(self.segment, self.arc, &mut self.path_buf);
            view = view.with_path(&self.path_buf);
        }
        let out = self.dwa.compute(state, subgoal, &view);
        NavCommand {
            twist: out.twist,
            subgoal,
            braking: out.braking,
            replanned,
        }
    }

    /// Every global plan so far, the first one first.
    pub fn plans(&self) -> &[PlanRecord] {
        &self.plans
    }

    /// The key nodes of the current plan (world metres).
    pub fn key_nodes(&self) -> &[(f64, f64)] {
        &self.nodes
    }

    /// Index into [`key_nodes`](Self::key_nodes) of the current sub-goal.
    pub fn key_node_index(&self) -> usize {
        self.node_index
    }

    /// Successful global replans.
    pub fn replans(&self) -> usize {
        self.replans
    }

    /// Replans attempted that found no path (the old path was kept).
    pub fn replan_failures(&self) -> usize {
        self.replan_failures
    }

    /// The local planner.
    pub fn dwa(&self) -> &Dwa {
        &self.dwa
    }

    /// The method's parts.
    pub fn spec(&self) -> &MethodSpec {
        &self.spec
    }
}

/// Serialises cells as `[x, y]` pairs (the grid's `Cell` has no serde form of its own).
pub(crate) fn serialize_cells<S: serde::Serializer>(
    cells: &[Cell],
    s: S,
) -> Result<S::Ok, S::Error> {
    s.collect_seq(cells.iter().map(|c| [c.x, c.y]))
}

/// Serialises a cell as an `[x, y]` pair.
pub(crate) fn serialize_cell<S: serde::Serializer>(cell: &Cell, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&[cell.x, cell.y], s)
}

/// The cell of a world point, or the (clamped) cell it would be for the error.
fn cell_at(grid: &OccupancyGrid, x: f64, y: f64) -> Result<Cell, Cell> {
    grid.world_to_cell(x, y).ok_or_else(|| {
        let (gx, gy) = grid.world_to_grid(x, y);
        let clamp = |v: f64| {
            if v.is_finite() {
                v.floor().clamp(0.0, u32::MAX as f64) as u32
            } else {
                u32::MAX
            }
        };
        Cell::new(clamp(gx), clamp(gy))
    })
}
