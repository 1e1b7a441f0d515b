//! The navigation node's control loop, whatever its middleware: the ROS 1 (`fusionnav-ros`) and
//! ROS 2 (`fusionnav-ros2`) `navigate` nodes feed it what arrived, in fusionnav's types, call
//! [`NavNode::cycle`] at the control rate and turn what it asks for ([`NodeOutput`]) into their
//! own messages.
//!
//! # Each control cycle
//! 1. A new map ([`NavNode::map`]) replaces the known map (scan marks are dropped) and replans
//!    an active goal; a new goal ([`NavNode::goal`]) starts a fresh [`Navigator`] and plans from
//!    the robot's pose.
//! 2. A new scan ([`NavNode::scan`]), placed at the pose of its stamp (odometry interpolated,
//!    as tf would give it), marks
//!    and clears the cells of obstacles the map lacks ([`ScanMarks`]), and only those cells are
//!    updated in what the robot knows, its distance fields locally ([`Knowledge::set_cells`],
//!    capped at [`distance_cap`]); the known map at the map's resolution feeds the global
//!    planner and the navigator's blocked-path check (so an obstacle seen on the path replans),
//!    and its fine copy the DWA. The scan's unexplained points are also given to the DWA as
//!    moving obstacles (points), exactly where they were seen, and to its tracker once, at the
//!    time the scan arrived (`Perception::seen_at`), however the scan and control timers fall.
//! 3. Stop (zero twist, logged once per cause) when the map, odometry or a fresh scan is
//!    missing; finish (zero twist, logged) when the goal is within `goal_tolerance`, or abort
//!    when no path exists.
//! 4. Otherwise [`Navigator::step`] gives the twist, the same call the simulator makes; each
//!    recovery the navigator starts is logged (`navigator: spin at (x, y) after t s: reason`),
//!    and when it gives up the goal is aborted with its reason (`goal aborted: ...`).
//!
//! Planning never holds up the control timer: the first plan for a goal is made on a planner
//! thread (zero twist until it is there), and replans run on the navigator's planner thread
//! ([`crate::nav::ReplanClock::Wall`]) while the robot follows the previous plan.
//!
//! Frames: no tf is used. Odometry poses are taken as poses in the map's frame (a localised
//! robot, or the simulated one whose odometry is perfect); scans as taken at the robot's centre
//! in its heading frame; a goal in another frame than the map's is used as is, with a warning.

use super::map_msg::MapMsgError;
use super::{densify, NavParams, NodeConfig, ParamError};
use crate::geom::normalize_angle;
use crate::global::PlanError;
use crate::grid::{Cell, CellState, Costmap, OccupancyGrid, UnknownPolicy};
use crate::local::{integrate, Circle, Pose, RobotState, Twist};
use crate::nav::knowledge::{distance_cap, subdivision_for, Knowledge};
use crate::nav::{Navigator, Perception};
use crate::sim::scan::{ScanGeometry, ScanMarks};
use std::collections::VecDeque;
use std::time::Instant;

/// How much a log line matters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// What the node does.
    Info,
    /// Something the user may want to fix; the node goes on.
    Warn,
    /// Something that stops or aborts navigation.
    Error,
}

/// What the node publishes and logs, in its middleware's types.
pub trait NodeOutput {
    /// A log line.
    fn log(&mut self, level: Level, text: &str);
    /// The velocity command of this cycle.
    fn twist(&mut self, twist: Twist);
    /// A new global plan: its path densified to the map's resolution, and the key nodes
    /// (sub-goals), in `frame`.
    fn plan(&mut self, path: &[(f64, f64)], key_nodes: &[(f64, f64)], frame: &str);
    /// The global plan's costmap, when it changed, on `grid`'s origin, in `frame`.
    fn costmap(&mut self, costmap: &Costmap, grid: &OccupancyGrid, frame: &str);
}

/// Why the control loop cannot go on.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// The settings do not make a navigator.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// The first plan's thread panicked.
    #[error("the planner thread panicked")]
    PlannerPanicked,
}

/// Odometry kept to place scans: stamp (s), pose, twist, arrival.
type OdomSample = (f64, Pose, Twist, Instant);

/// The most odometry samples kept.
const ODOM_HISTORY: usize = 100;

/// The longest a scan's pose is carried on from the newest odometry, s (see
/// [`NavNode::pose_at`]).
const MAX_EXTRAPOLATION: f64 = 0.2;

/// The map and what the robot has seen on it.
struct Known {
    frame: String,
    scans: ScanKnowledge,
}

/// What a robot knows from a map and the scans it takes, as the navigation node keeps it: the
/// scan's marks on the map ([`ScanMarks`]) and, updated with the cells they change only, the
/// robot's [`Knowledge`] (distance fields capped at [`distance_cap`]).
pub struct ScanKnowledge {
    marks: ScanMarks,
    knowledge: Knowledge,
    /// Scratch: the cells the last scan changed and their new states.
    changes: Vec<(Cell, CellState)>,
}

impl ScanKnowledge {
    /// Knowledge of `grid` for a robot with the (resolved) parameters `p`.
    pub fn new(grid: OccupancyGrid, p: &NavParams) -> Self {
        let res = grid.resolution();
        let fine = res / subdivision_for(&grid, p.local_resolution) as f64;
        let cap = distance_cap(&p.dwa, p.robot.radius, res, fine);
        let knowledge =
            Knowledge::with_distance_cap(&grid, p.local_resolution, p.obstacle_inset, cap);
        Self {
            marks: ScanMarks::new(grid),
            knowledge,
            changes: Vec::new(),
        }
    }

    /// Marks and clears the cells of one scan taken at `pose` ([`ScanMarks::update`], which
    /// leaves the scan's unexplained points in `points`) and brings what the robot knows up to
    /// date with the cells it changed; true when what the robot knows changed.
    pub fn update(
        &mut self,
        pose: Pose,
        geometry: &ScanGeometry,
        ranges: &[f32],
        sensor_range: f64,
        points: &mut Vec<(f64, f64)>,
    ) -> bool {
        if !self
            .marks
            .update(pose, geometry, ranges, sensor_range, points)
        {
            return false;
        }
        self.changes.clear();
        self.changes
            .extend(self.marks.last_changes().iter().map(|&(c, marked)| {
                let state = if marked {
                    CellState::Occupied
                } else {
                    self.marks.map().state(c)
                };
                (c, state)
            }));
        self.knowledge.set_cells(&self.changes)
    }

    /// What the robot knows.
    pub fn knowledge(&self) -> &Knowledge {
        &self.knowledge
    }

    /// The map with the scans' marks.
    pub fn marks(&self) -> &ScanMarks {
        &self.marks
    }
}

/// The navigation node's state and control cycle (see the [module docs](self)).
pub struct NavNode {
    resolved: NodeConfig,
    /// With the settings resolved for the current map.
    active: NodeConfig,
    known: Option<Known>,
    goal: Option<(f64, f64)>,
    nav: Option<Navigator>,
    need_plan: bool,
    /// The first plan for the goal, being made on a planner thread.
    starting: Option<std::thread::JoinHandle<(Navigator, Result<(), PlanError>)>>,
    started: Instant,
    /// The node's clock when the plan came (with a simulated clock).
    started_sim: f64,
    generation: u64,
    circles: Vec<Circle>,
    stop_reason: Option<String>,
    /// The last scan's arrival and stamp (s, the node's clock).
    last_scan: Option<(Instant, f64)>,
    odom: VecDeque<OdomSample>,
    points: Vec<(f64, f64)>,
    costmap_sent: Option<u64>,
    /// The navigator's events logged so far (recoveries, giving up).
    events_logged: usize,
    cycles: CycleTimes,
}

impl NavNode {
    /// A node with `resolved` settings; fails early when they do not make a navigator.
    pub fn new(resolved: NodeConfig) -> Result<Self, ParamError> {
        resolved.navigator()?;
        Ok(Self {
            active: resolved.clone(),
            resolved,
            known: None,
            goal: None,
            nav: None,
            need_plan: false,
            starting: None,
            started: Instant::now(),
            started_sim: 0.0,
            generation: 0,
            circles: Vec::new(),
            stop_reason: None,
            last_scan: None,
            odom: VecDeque::new(),
            points: Vec::new(),
            costmap_sent: None,
            events_logged: 0,
            cycles: CycleTimes::default(),
        })
    }

    /// The parameters in force (resolved for the map once one arrived).
    pub fn params(&self) -> &NavParams {
        &self.active.params
    }

    /// The map's frame, once a map arrived.
    pub fn frame(&self) -> Option<&str> {
        self.known.as_ref().map(|k| k.frame.as_str())
    }

    /// Whether a goal is being pursued.
    pub fn has_goal(&self) -> bool {
        self.goal.is_some()
    }

    /// An odometry message: pose and twist stamped `stamp` (s), arrived `at`.
    pub fn odom(&mut self, stamp: f64, pose: Pose, twist: Twist, at: Instant) {
        self.odom.push_back((stamp, pose, twist, at));
        while self.odom.len() > ODOM_HISTORY {
            self.odom.pop_front();
        }
    }

    /// A map message, read (or why it could not be), in `frame`.
    pub fn map(
        &mut self,
        grid: Result<OccupancyGrid, MapMsgError>,
        frame: &str,
        out: &mut dyn NodeOutput,
    ) {
        let grid = match grid {
            Ok(g) => g,
            Err(e) => return out.log(Level::Error, &format!("ignoring the map: {e}")),
        };
        let policy = if self.active.params.allow_unknown {
            UnknownPolicy::Free
        } else {
            UnknownPolicy::Blocked
        };
        let grid = grid.with_unknown_policy(policy);
        out.log(
            Level::Info,
            &format!(
                "map: {} x {} cells at {} m/cell, origin ({}, {})",
                grid.width(),
                grid.height(),
                grid.resolution(),
                grid.origin().x,
                grid.origin().y
            ),
        );
        match self
            .resolved
            .params
            .resolve(grid.resolution(), &self.resolved.given)
        {
            Ok(s) => {
                out.log(Level::Info, &format!("resolved settings:\n{}", s.table()));
                self.active.params.apply(&s);
            }
            Err(e) => out.log(Level::Error, &format!("settings for this map: {e}")),
        }
        self.known = Some(Known {
            frame: frame.to_string(),
            scans: ScanKnowledge::new(grid, &self.active.params),
        });
        self.generation += 1;
        if self.goal.is_some() {
            self.need_plan = true;
        }
    }

    /// A goal at (x, y) in `frame` (an empty frame is the map's).
    pub fn goal(&mut self, x: f64, y: f64, frame: &str, out: &mut dyn NodeOutput) {
        if let Some(k) = &self.known {
            if !frame.is_empty() && frame != k.frame {
                out.log(
                    Level::Warn,
                    &format!(
                        "goal in frame `{frame}`, map in `{}`: no tf lookups here, taking it as a map position",
                        k.frame
                    ),
                );
            }
        }
        if !(x.is_finite() && y.is_finite()) {
            return out.log(Level::Error, "ignoring a goal that is not finite");
        }
        out.log(Level::Info, &format!("new goal ({x:.3}, {y:.3})"));
        self.goal = Some((x, y));
        self.need_plan = true;
        self.stop_reason = None;
    }

    /// A laser scan of `geometry` stamped `stamp` (s), arrived `at`.
    pub fn scan(&mut self, geometry: &ScanGeometry, ranges: &[f32], stamp: f64, at: Instant) {
        self.last_scan = Some((at, stamp));
        let Some(pose) = self.pose_at(stamp) else {
            return;
        };
        let Some(k) = self.known.as_mut() else {
            return;
        };
        let p = &self.active.params;
        self.points.clear();
        if k.scans.update(
            pose,
            geometry,
            ranges,
            p.robot.sensor_range,
            &mut self.points,
        ) {
            self.generation += 1;
        }
        let spacing = 0.5 * p.local_resolution;
        self.circles.clear();
        for &(x, y) in &self.points {
            if self
                .circles
                .last()
                .is_some_and(|c| (c.x - x).hypot(c.y - y) < spacing)
            {
                continue;
            }
            self.circles.push(Circle::new(x, y, 0.0));
        }
    }

    /// The robot's pose at `stamp`, as tf gives a scan's pose: interpolated between the two
    /// odometry samples around it, or, when the scan came before the odometry of its time,
    /// carried on from the newest sample with its twist (at most [`MAX_EXTRAPOLATION`] s).
    /// The sample nearest in time would place a scan up to half an odometry period off, which
    /// at 0.5 m/s and 40 deg/s puts returns 4 m away several centimetres beside the walls that
    /// made them: unexplained points, taken for people.
    fn pose_at(&self, stamp: f64) -> Option<Pose> {
        let after = self.odom.iter().position(|s| s.0 >= stamp);
        match after {
            Some(0) => Some(self.odom[0].1),
            Some(i) => {
                let ((ta, a, _, _), (tb, b, _, _)) = (self.odom[i - 1], self.odom[i]);
                let f = if tb > ta {
                    (stamp - ta) / (tb - ta)
                } else {
                    1.0
                };
                Some(Pose::new(
                    a.x + f * (b.x - a.x),
                    a.y + f * (b.y - a.y),
                    normalize_angle(a.theta + f * normalize_angle(b.theta - a.theta)),
                ))
            }
            None => {
                let &(t, pose, twist, _) = self.odom.back()?;
                Some(integrate(pose, twist, (stamp - t).min(MAX_EXTRAPOLATION)))
            }
        }
    }

    fn stop(&mut self, why: String, level: Level, out: &mut dyn NodeOutput) {
        if self.stop_reason.as_deref() != Some(why.as_str()) {
            out.log(level, &format!("stopping: {why}"));
            self.stop_reason = Some(why);
        }
        out.twist(Twist::ZERO);
    }

    fn publish_plan(nav: &Navigator, frame: &str, res: f64, out: &mut dyn NodeOutput) {
        let path = nav
            .plans()
            .last()
            .map(|p| densify(&p.waypoints, res))
            .unwrap_or_default();
        out.plan(&path, nav.key_nodes(), frame);
    }

    fn publish_costmap(
        sent: &mut Option<u64>,
        nav: &Navigator,
        grid: &OccupancyGrid,
        frame: &str,
        out: &mut dyn NodeOutput,
    ) {
        if let Some(c) = nav.costmap().filter(|c| *sent != Some(c.revision())) {
            *sent = Some(c.revision());
            out.costmap(c, grid, frame);
        }
    }

    /// One control cycle on what arrived so far. `sim_now` is the node's simulated clock (s,
    /// `use_sim_time`), the navigator's time then; without it, the wall clock since the plan.
    ///
    /// The steps of the [module docs](self): `ready` (a goal, a map and fresh
    /// odometry), the first plan started and taken in, `arrived`,
    /// `scans_fresh`, then `drive`.
    pub fn cycle(
        &mut self,
        sim_now: Option<f64>,
        out: &mut dyn NodeOutput,
    ) -> Result<(), NodeError> {
        let Some((goal, pose, twist)) = self.ready(out) else {
            return Ok(());
        };
        // A previous goal's first plan still running is abandoned (its thread finishes alone).
        if self.need_plan {
            self.start_plan(pose, goal)?;
        }
        if !self.take_first_plan(sim_now, goal, out)? {
            return Ok(());
        }
        if self.starting.is_some() {
            out.twist(Twist::ZERO);
            return Ok(());
        }
        let elapsed = match sim_now {
            Some(t) => t - self.started_sim,
            None => self.started.elapsed().as_secs_f64(),
        };
        if self.arrived(pose, goal, elapsed, out) || !self.scans_fresh(out) {
            return Ok(());
        }
        // When the scan's points were seen, on the navigator's clock: its stamp on the
        // simulated clock, its arrival on the wall clock.
        let seen_at = self.last_scan.map(|(at, stamp)| match sim_now {
            Some(_) => stamp - self.started_sim,
            None => elapsed - at.elapsed().as_secs_f64(),
        });
        self.drive(elapsed, seen_at, pose, twist, out);
        Ok(())
    }

    /// Step 2 (is there anything to do?): the goal and the latest odometry pose and twist, or
    /// `None` (stopping, with the cause logged, when the map or fresh odometry is missing).
    fn ready(&mut self, out: &mut dyn NodeOutput) -> Option<((f64, f64), Pose, Twist)> {
        let goal = self.goal?;
        if self.known.is_none() {
            self.stop("no map received yet".into(), Level::Warn, out);
            return None;
        }
        let Some(&(_, pose, twist, at)) = self.odom.back() else {
            self.stop("no odometry received yet".into(), Level::Warn, out);
            return None;
        };
        let timeout = self.active.params.odom_timeout;
        if at.elapsed().as_secs_f64() > timeout {
            let why = format!("odometry is stale (none for more than {timeout} s)");
            self.stop(why, Level::Error, out);
            return None;
        }
        Some((goal, pose, twist))
    }

    /// Step 3, asked for a plan: a fresh navigator makes the first plan from `pose` on a
    /// planner thread, so that the control timer never waits for it.
    fn start_plan(&mut self, pose: Pose, goal: (f64, f64)) -> Result<(), NodeError> {
        self.need_plan = false;
        self.nav = None;
        let mut nav = self.active.navigator()?;
        let Some(known) = self.known.as_ref() else {
            return Ok(());
        };
        let grid = known.scans.knowledge().grid().clone();
        self.starting = Some(std::thread::spawn(move || {
            let result = nav.start(&grid, pose, goal);
            (nav, result)
        }));
        Ok(())
    }

    /// Step 3, when the planner thread has finished: its navigator drives from now on, its plan
    /// and costmap are published; or, with no path, the goal is aborted. False when aborted.
    fn take_first_plan(
        &mut self,
        sim_now: Option<f64>,
        goal: (f64, f64),
        out: &mut dyn NodeOutput,
    ) -> Result<bool, NodeError> {
        let (Some(known), Some(handle)) = (
            self.known.as_ref(),
            self.starting.take_if(|h| h.is_finished()),
        ) else {
            return Ok(true);
        };
        let (nav, result) = handle.join().map_err(|_| NodeError::PlannerPanicked)?;
        if let Err(e) = result {
            out.log(
                Level::Error,
                &format!(
                    "no path to the goal ({:.3}, {:.3}): {e}; goal aborted",
                    goal.0, goal.1
                ),
            );
            out.twist(Twist::ZERO);
            self.goal = None;
            self.nav = None;
            return Ok(false);
        }
        if let Some(plan) = nav.plans().first() {
            out.log(
                Level::Info,
                &format!(
                    "planned: {} waypoints, {} key nodes, {:.2} m",
                    plan.waypoints.len(),
                    plan.key_nodes.len(),
                    crate::nav::Polyline::new(plan.waypoints.clone()).length()
                ),
            );
        }
        let grid = known.scans.knowledge().grid();
        let resolution = known.scans.marks().map().resolution();
        Self::publish_plan(&nav, &known.frame, resolution, out);
        Self::publish_costmap(&mut self.costmap_sent, &nav, grid, &known.frame, out);
        self.nav = Some(nav);
        self.events_logged = 0;
        self.started = Instant::now();
        self.started_sim = sim_now.unwrap_or(0.0);
        self.stop_reason = None;
        Ok(true)
    }

    /// Step 4: true (the goal done, zero twist, logged) when `pose` is within `goal_tolerance`
    /// of the goal.
    fn arrived(
        &mut self,
        pose: Pose,
        goal: (f64, f64),
        elapsed: f64,
        out: &mut dyn NodeOutput,
    ) -> bool {
        let dist = pose.distance_to(goal.0, goal.1);
        if dist > self.active.params.goal_tolerance {
            return false;
        }
        out.log(
            Level::Info,
            &format!(
                "goal reached: ({:.3}, {:.3}) is {:.3} m from the goal, after {:.1} s",
                pose.x, pose.y, dist, elapsed
            ),
        );
        out.twist(Twist::ZERO);
        self.goal = None;
        self.nav = None;
        true
    }

    /// Step 5: whether a scan came within `scan_timeout` (or the check is off); stopping when
    /// not.
    fn scans_fresh(&mut self, out: &mut dyn NodeOutput) -> bool {
        let timeout = self.active.params.scan_timeout;
        let scan_age = self
            .last_scan
            .map_or(f64::INFINITY, |(at, _)| at.elapsed().as_secs_f64());
        if timeout <= 0.0 || scan_age <= timeout {
            return true;
        }
        let why = format!("laser scans are stale (none for more than {timeout} s)");
        self.stop(why, Level::Error, out);
        false
    }

    /// Step 6: one navigator cycle at `elapsed` from `pose` moving at `twist`, the scan's
    /// points seen at `seen_at`; its twist, a
    /// changed costmap and a new plan published.
    fn drive(
        &mut self,
        elapsed: f64,
        seen_at: Option<f64>,
        pose: Pose,
        twist: Twist,
        out: &mut dyn NodeOutput,
    ) {
        let (Some(nav), Some(known)) = (self.nav.as_mut(), self.known.as_ref()) else {
            return;
        };
        let k = known.scans.knowledge();
        let perception = Perception {
            generation: self.generation,
            seen_at,
            ..k.perception(&self.circles)
        };
        let cmd = nav.step(elapsed, &RobotState::new(pose, twist), &perception);
        out.twist(cmd.twist);
        Self::publish_costmap(&mut self.costmap_sent, nav, k.grid(), &known.frame, out);
        if cmd.replanned {
            out.log(
                Level::Info,
                &format!(
                    "new plan at ({:.2}, {:.2}): an obstacle was seen on the path",
                    pose.x, pose.y
                ),
            );
            let resolution = known.scans.marks().map().resolution();
            Self::publish_plan(nav, &known.frame, resolution, out);
        }
        if self.stop_reason.take().is_some() {
            out.log(Level::Info, "moving again");
        }
        for e in &nav.events()[self.events_logged..] {
            out.log(
                Level::Warn,
                &format!(
                    "navigator: {} at ({:.2}, {:.2}) after {:.1} s: {}",
                    e.kind, e.at.0, e.at.1, e.time, e.reason
                ),
            );
        }
        self.events_logged = nav.events().len();
        if let Some(why) = nav.gave_up() {
            out.log(Level::Error, &format!("goal aborted: {why}"));
            self.goal = None;
            self.nav = None;
        }
    }

    /// Ends a cycle that woke at `woke`: its time is kept while a goal is active, and when the
    /// goal ends the summary of its cycles is logged ([`CycleTimes::take_summary`]).
    pub fn end_cycle(&mut self, woke: Instant, out: &mut dyn NodeOutput) {
        if self.goal.is_some() {
            self.cycles.push(woke.elapsed().as_secs_f64());
        } else if let Some(summary) = self
            .cycles
            .take_summary(self.active.params.dwa.control_period)
        {
            out.log(Level::Info, &summary);
        }
    }
}

/// How long the control cycles of one goal took, from the timer's wake-up to the command sent.
#[derive(Default)]
pub struct CycleTimes(Vec<f64>);

impl CycleTimes {
    /// One cycle's time, s.
    pub fn push(&mut self, seconds: f64) {
        self.0.push(seconds);
    }

    /// The line the node logs when a goal ends (median, p99 and worst cycle against the period),
    /// and a fresh start for the next goal; `None` when no cycle ran.
    pub fn take_summary(&mut self, period: f64) -> Option<String> {
        let mut t = std::mem::take(&mut self.0);
        if t.is_empty() {
            return None;
        }
        t.sort_by(f64::total_cmp);
        let at = |q: f64| 1e3 * t[((t.len() - 1) as f64 * q).round() as usize];
        let over = t.iter().filter(|&&x| x > period).count();
        Some(format!(
            "control cycles: {}, work median {:.2} ms, p99 {:.2} ms, max {:.2} ms, {} over the {:.0} ms period",
            t.len(),
            at(0.5),
            at(0.99),
            at(1.0),
            over,
            1e3 * period
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A published plan: path, key nodes, frame.
    type PlanOut = (Vec<(f64, f64)>, Vec<(f64, f64)>, String);

    /// What the node asked for.
    #[derive(Default)]
    struct Recorded {
        logs: Vec<(Level, String)>,
        twists: Vec<Twist>,
        plans: Vec<PlanOut>,
        costmaps: usize,
    }

    impl NodeOutput for Recorded {
        fn log(&mut self, level: Level, text: &str) {
            self.logs.push((level, text.to_string()));
        }
        fn twist(&mut self, twist: Twist) {
            self.twists.push(twist);
        }
        fn plan(&mut self, path: &[(f64, f64)], key_nodes: &[(f64, f64)], frame: &str) {
            self.plans
                .push((path.to_vec(), key_nodes.to_vec(), frame.to_string()));
        }
        fn costmap(&mut self, _: &Costmap, _: &OccupancyGrid, _: &str) {
            self.costmaps += 1;
        }
    }

    impl Recorded {
        fn count(&self, text: &str) -> usize {
            self.logs.iter().filter(|(_, t)| t.contains(text)).count()
        }
    }

    fn node(toml: &str) -> NavNode {
        let value: toml::Value = toml::from_str(toml).unwrap();
        NavNode::new(NodeConfig::from_value(value).unwrap()).unwrap()
    }

    const SETTINGS: &str = "method = \"astar-dwa\"\nscan_timeout = 0.0\n[robot]\nradius = 0.2\n";

    #[test]
    fn it_stops_until_it_has_a_map_and_odometry_and_logs_each_cause_once() {
        let mut n = node(SETTINGS);
        let mut out = Recorded::default();
        n.cycle(None, &mut out).unwrap();
        assert!(out.twists.is_empty(), "no goal: nothing sent");
        n.goal(5.0, 1.5, "map", &mut out);
        n.goal(f64::NAN, 1.5, "map", &mut out);
        assert_eq!(out.count("not finite"), 1);
        for _ in 0..3 {
            n.cycle(None, &mut out).unwrap();
        }
        assert_eq!(out.count("stopping: no map received yet"), 1);
        assert_eq!(out.twists, [Twist::ZERO; 3]);
        let bad = crate::node::map_msg::grid_from_msg(2, 2, 1.0, Pose::new(0.0, 0.0, 0.0), &[0]);
        n.map(bad, "map", &mut out);
        assert!(out
            .logs
            .iter()
            .any(|(l, t)| *l == Level::Error
                && t.starts_with("ignoring the map: map data has 1 values")));
        n.map(Ok(OccupancyGrid::new(12, 6, 0.5).unwrap()), "map", &mut out);
        assert_eq!(n.frame(), Some("map"));
        n.cycle(None, &mut out).unwrap();
        assert_eq!(out.count("stopping: no odometry received yet"), 1);
        n.goal(5.0, 1.5, "odom", &mut out);
        assert_eq!(out.count("no tf lookups here"), 1);
    }

    #[test]
    fn it_drives_a_simulated_robot_to_the_goal() {
        let mut n = node(SETTINGS);
        let mut out = Recorded::default();
        let geometry = ScanGeometry::full_circle(36, 5.0);
        let ranges = vec![f32::INFINITY; 36];
        n.map(Ok(OccupancyGrid::new(12, 6, 0.5).unwrap()), "map", &mut out);
        let mut pose = Pose::new(0.75, 1.5, 0.0);
        let mut twist = Twist::ZERO;
        let dt = n.params().dwa.control_period;
        n.odom(0.0, pose, twist, Instant::now());
        n.goal(5.0, 1.5, "", &mut out);
        let mut t = 0.0;
        for _ in 0..2000 {
            n.odom(t, pose, twist, Instant::now());
            n.scan(&geometry, &ranges, t, Instant::now());
            let sent = out.twists.len();
            n.cycle(Some(t), &mut out).unwrap();
            n.end_cycle(Instant::now(), &mut out);
            if !n.has_goal() {
                break;
            }
            if n.starting.is_some() {
                std::thread::sleep(std::time::Duration::from_millis(2));
                continue; // the first plan: the simulated time waits for it
            }
            assert_eq!(out.twists.len(), sent + 1, "one twist per cycle");
            twist = *out.twists.last().unwrap();
            pose = Pose::new(
                pose.x + twist.v * pose.theta.cos() * dt,
                pose.y + twist.v * pose.theta.sin() * dt,
                pose.theta + twist.omega * dt,
            );
            t += dt;
        }
        assert_eq!(out.count("goal reached"), 1, "{:?}", out.logs);
        assert!(pose.distance_to(5.0, 1.5) <= n.params().goal_tolerance);
        assert_eq!(out.twists.last(), Some(&Twist::ZERO));
        let (path, key_nodes, frame) = &out.plans[0];
        assert_eq!(frame, "map");
        assert!(path.len() >= 2 && !key_nodes.is_empty());
        let end = path.last().unwrap();
        assert!((end.0 - 5.0).abs() < 0.5 && (end.1 - 1.5).abs() < 0.5);
        // Densified to the map's resolution.
        assert!(path
            .windows(2)
            .all(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1) <= 0.5 + 1e-9));
        assert_eq!(out.count("control cycles:"), 1);
    }

    #[test]
    fn a_scan_is_placed_at_the_pose_of_its_stamp() {
        let mut n = node(SETTINGS);
        let at = Instant::now();
        let turning = Twist { v: 0.5, omega: 1.0 };
        n.odom(1.0, Pose::new(1.0, 2.0, 3.1), turning, at);
        n.odom(1.02, Pose::new(1.01, 2.0, -3.1), turning, at);
        let close = |a: Pose, b: Pose| {
            a.distance_to(b.x, b.y) < 1e-9 && normalize_angle(a.theta - b.theta).abs() < 1e-9
        };
        // Between two samples (the heading across +-pi).
        let mid = n.pose_at(1.015).unwrap();
        let pi = std::f64::consts::PI;
        assert!(
            close(mid, Pose::new(1.0075, 2.0, 3.1 + 0.75 * (2.0 * pi - 6.2))),
            "{mid:?}"
        );
        // Before the first, and after the newest (carried on with its twist, at most 0.2 s).
        assert!(close(n.pose_at(0.5).unwrap(), Pose::new(1.0, 2.0, 3.1)));
        let ahead = integrate(Pose::new(1.01, 2.0, -3.1), turning, 0.01);
        assert!(close(n.pose_at(1.03).unwrap(), ahead));
        let far = integrate(Pose::new(1.01, 2.0, -3.1), turning, MAX_EXTRAPOLATION);
        assert!(close(n.pose_at(9.0).unwrap(), far));
    }

    #[test]
    fn a_robot_that_never_moves_gets_its_recoveries_logged_and_the_goal_aborted() {
        let mut n = node(SETTINGS); // the robust profile, the default
        let mut out = Recorded::default();
        let geometry = ScanGeometry::full_circle(36, 5.0);
        let ranges = vec![f32::INFINITY; 36];
        n.map(Ok(OccupancyGrid::new(12, 6, 0.5).unwrap()), "map", &mut out);
        // Odometry frozen at the start, whatever is commanded.
        let pose = Pose::new(0.75, 1.5, 0.0);
        n.goal(5.0, 1.5, "", &mut out);
        let dt = n.params().dwa.control_period;
        let mut t = 0.0;
        while n.has_goal() && t < 600.0 {
            n.odom(t, pose, Twist::ZERO, Instant::now());
            n.scan(&geometry, &ranges, t, Instant::now());
            n.cycle(Some(t), &mut out).unwrap();
            if n.starting.is_some() {
                std::thread::sleep(std::time::Duration::from_millis(2));
                continue;
            }
            t += dt;
        }
        assert!(!n.has_goal(), "{:?}", out.logs);
        assert!(out.count("navigator: clear-and-replan at (0.75, 1.50)") >= 1);
        assert!(out.count("navigator: spin") >= 1, "{:?}", out.logs);
        assert_eq!(out.count("goal aborted: "), 1);
        assert_eq!(out.twists.last(), Some(&Twist::ZERO));
    }
}
