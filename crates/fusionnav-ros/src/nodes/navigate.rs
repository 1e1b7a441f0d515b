//! `fusionnav-ros navigate`: the navigation node.
//!
//! Subscribes `map` (`nav_msgs/OccupancyGrid`, latched), `odom` (`nav_msgs/Odometry`), `scan`
//! (`sensor_msgs/LaserScan`) and `move_base_simple/goal` (`geometry_msgs/PoseStamped`, RViz's
//! "2D Nav Goal"); publishes `global_costmap/costmap` (`nav_msgs/OccupancyGrid`, latched, Nav2's
//! cost translation, sent again when it changes) and `plan` (`nav_msgs/Path`, the global path densified to the map
//! resolution), `~key_nodes` (`nav_msgs/Path`, the sub-goals) and `cmd_vel`
//! (`geometry_msgs/Twist`) at the control rate `1 / dwa/control_period` while a goal is active.
//! Parameters: see [`params`](crate::params).
//!
//! # Each control cycle
//! 1. A new map replaces the known map (scan marks are dropped) and replans an active goal; a
//!    new goal starts a fresh [`Navigator`] and plans from the robot's pose.
//! 2. A new scan, placed at the odometry pose closest to its stamp, marks and clears the cells
//!    of obstacles the map lacks ([`ScanMarks`]), and only those cells are updated in what the
//!    robot knows, its distance fields locally ([`Knowledge::set_cells`], capped at
//!    [`distance_cap`]); the known map at the map's resolution feeds
//!    the global planner and the navigator's blocked-path check (so an obstacle seen on the path
//!    replans), and its fine copy the DWA. The scan's unexplained points are also given to the
//!    DWA as moving obstacles (points), exactly where they were seen.
//! 3. Stop (zero twist, logged once per cause) when the map, odometry or a fresh scan is
//!    missing; finish (zero twist, logged) when the goal is within `goal_tolerance`, or abort
//!    when no path exists.
//! 4. Otherwise [`Navigator::step`] gives the twist, the same call the simulator makes.
//!
//! Planning never holds up the control timer: the first plan for a goal is made on a planner
//! thread (zero twist until it is there), and replans run on the navigator's planner thread
//! ([`ReplanClock::Wall`]) while the robot follows the previous plan.
//!
//! Frames: no tf is used. Odometry poses are taken as poses in the map's frame (a localised
//! robot, or the simulated one whose odometry is perfect); scans as taken at the robot's centre
//! in its heading frame; a goal in another frame than the map's is used as is, with a warning.

use super::{densify, path_msg, seconds, twist_from_msg, twist_to_msg};
use crate::convert::{costmap_to_msg, msg_to_grid, pose_from_msg};
use crate::msg::{geometry_msgs, nav_msgs, sensor_msgs};
use crate::params::NavParams;
use crate::scan::{ScanGeometry, ScanMarks};
use anyhow::{anyhow, Result};
use fusionnav::global::PlanError;
use fusionnav::grid::{CellState, OccupancyGrid, UnknownPolicy};
use fusionnav::local::{Circle, Pose, RobotState, Twist};
use fusionnav::nav::{Navigator, Perception};
use fusionnav::sim::sensor::{distance_cap, subdivision_for};
use fusionnav::sim::Knowledge;
use std::collections::VecDeque;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Everything the callbacks received since the control loop last looked.
#[derive(Default)]
struct Inbox {
    map: Option<nav_msgs::OccupancyGrid>,
    scan: Option<(sensor_msgs::LaserScan, Instant)>,
    goal: Option<geometry_msgs::PoseStamped>,
    /// Recent odometry: stamp (s), pose, twist, arrival.
    odom: VecDeque<(f64, Pose, Twist, Instant)>,
}

/// The node's settings resolved: the method's parts and the weights to use (the library's
/// [`NodeConfig`](fusionnav::node::NodeConfig), shared with the ROS 2 node).
pub use fusionnav::node::NodeConfig as Resolved;

/// Reads the private parameters (`~...`) as a TOML value (an empty table when none is set).
pub fn private_params() -> Result<toml::Value> {
    let Some(param) = rosrust::param("~") else {
        return Err(anyhow!("cannot resolve the private namespace"));
    };
    match param.get::<toml::Value>() {
        Ok(v @ toml::Value::Table(_)) => Ok(v),
        Ok(other) => Err(anyhow!("private parameters are not a namespace: {other:?}")),
        Err(_) if !param.exists().unwrap_or(false) => Ok(toml::Value::Table(Default::default())),
        Err(e) => Err(anyhow!("cannot read the private parameters: {e}")),
    }
}

/// The navigation state between cycles.
struct State {
    known: Option<Known>,
    goal: Option<(f64, f64)>,
    nav: Option<Navigator>,
    need_plan: bool,
    /// The first plan for the goal, being made on a planner thread.
    starting: Option<std::thread::JoinHandle<(Navigator, Result<(), PlanError>)>>,
    started: Instant,
    generation: u64,
    circles: Vec<Circle>,
    stop_reason: Option<String>,
    last_scan: Option<Instant>,
}

/// The map and what the robot has seen on it.
struct Known {
    frame: String,
    marks: ScanMarks,
    knowledge: Knowledge,
    /// Scratch: the cells the last scan changed and their new states.
    changes: Vec<(fusionnav::grid::Cell, CellState)>,
}

impl Known {
    fn new(grid: OccupancyGrid, frame: String, p: &NavParams) -> Self {
        let res = grid.resolution();
        let fine = res / subdivision_for(&grid, p.local_resolution) as f64;
        let cap = distance_cap(&p.dwa, p.robot.radius, res, fine);
        let knowledge =
            Knowledge::with_distance_cap(&grid, p.local_resolution, p.obstacle_inset, cap);
        Self {
            frame,
            marks: ScanMarks::new(grid),
            knowledge,
            changes: Vec::new(),
        }
    }

    /// Brings what the robot knows up to date with the marks the last scan changed (locally).
    fn apply_scan(&mut self) -> bool {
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
}

/// Runs the navigation node until shutdown. `file_params` (from `--config`) are overlaid by
/// the private parameters on the server.
pub fn run(file_params: toml::Value) -> Result<()> {
    super::init("fusionnav")?;
    let mut value = file_params;
    crate::params::merge(&mut value, private_params()?);
    let resolved = Resolved::from_value(value)?;
    resolved.navigator()?; // fail early on bad settings
    let mut active = resolved.clone(); // with the settings resolved for the map
    let mut p = resolved.params.clone();

    let inbox = Arc::new(Mutex::new(Inbox::default()));
    let sub_err =
        |topic: &str, e: rosrust::error::Error| anyhow!("cannot subscribe to {topic}: {e}");
    let _map_sub = {
        let inbox = Arc::clone(&inbox);
        rosrust::subscribe("map", 1, move |m: nav_msgs::OccupancyGrid| {
            if let Ok(mut i) = inbox.lock() {
                i.map = Some(m);
            }
        })
        .map_err(|e| sub_err("map", e))?
    };
    let _odom_sub = {
        let inbox = Arc::clone(&inbox);
        rosrust::subscribe("odom", 50, move |m: nav_msgs::Odometry| {
            if let Ok(mut i) = inbox.lock() {
                let pose = pose_from_msg(&m.pose.pose);
                let twist = twist_from_msg(&m.twist.twist);
                i.odom
                    .push_back((seconds(m.header.stamp), pose, twist, Instant::now()));
                while i.odom.len() > 100 {
                    i.odom.pop_front();
                }
            }
        })
        .map_err(|e| sub_err("odom", e))?
    };
    let _scan_sub = {
        let inbox = Arc::clone(&inbox);
        rosrust::subscribe("scan", 2, move |m: sensor_msgs::LaserScan| {
            if let Ok(mut i) = inbox.lock() {
                i.scan = Some((m, Instant::now()));
            }
        })
        .map_err(|e| sub_err("scan", e))?
    };
    let _goal_sub = {
        let inbox = Arc::clone(&inbox);
        rosrust::subscribe(
            "move_base_simple/goal",
            1,
            move |m: geometry_msgs::PoseStamped| {
                if let Ok(mut i) = inbox.lock() {
                    i.goal = Some(m);
                }
            },
        )
        .map_err(|e| sub_err("move_base_simple/goal", e))?
    };
    let pub_err = |topic: &str, e: rosrust::error::Error| anyhow!("cannot advertise {topic}: {e}");
    let cmd_pub = rosrust::publish::<geometry_msgs::Twist>("cmd_vel", 10)
        .map_err(|e| pub_err("cmd_vel", e))?;
    let mut plan_pub =
        rosrust::publish::<nav_msgs::Path>("plan", 1).map_err(|e| pub_err("plan", e))?;
    plan_pub.set_latching(true);
    let mut nodes_pub = rosrust::publish::<nav_msgs::Path>("~key_nodes", 1)
        .map_err(|e| pub_err("~key_nodes", e))?;
    nodes_pub.set_latching(true);
    // The global plan's costmap, as Nav2's global costmap publishes it; sent when it changes.
    let mut costmap_pub = rosrust::publish::<nav_msgs::OccupancyGrid>("global_costmap/costmap", 1)
        .map_err(|e| pub_err("global_costmap/costmap", e))?;
    costmap_pub.set_latching(true);
    let mut costmap_sent = None;

    rosrust::ros_info!(
        "fusionnav navigator: method {}, control rate {} Hz, v <= {} m/s, |w| <= {} deg/s, robot radius {} m",
        resolved.method,
        1.0 / p.dwa.control_period,
        p.dwa.max_speed,
        p.dwa.max_yaw_rate_deg,
        p.robot.radius
    );

    let mut st = State {
        known: None,
        goal: None,
        nav: None,
        need_plan: false,
        starting: None,
        started: Instant::now(),
        generation: 0,
        circles: Vec::new(),
        stop_reason: None,
        last_scan: None,
    };
    let send = |t: Twist| {
        let _ = cmd_pub.send(twist_to_msg(t));
    };
    let publish_plan = |nav: &Navigator, frame: &str, res: f64| {
        let stamp = rosrust::now();
        if let Some(plan) = nav.plans().last() {
            let _ = plan_pub.send(path_msg(&densify(&plan.waypoints, res), frame, stamp));
        }
        let _ = nodes_pub.send(path_msg(nav.key_nodes(), frame, stamp));
    };
    let mut publish_costmap = |nav: &Navigator, grid: &OccupancyGrid, frame: &str| {
        if let Some(c) = nav.costmap().filter(|c| costmap_sent != Some(c.revision())) {
            costmap_sent = Some(c.revision());
            let _ = costmap_pub.send(costmap_to_msg(c, grid, frame, rosrust::now()));
        }
    };
    let rate = rosrust::rate(1.0 / p.dwa.control_period);
    let mut points: Vec<(f64, f64)> = Vec::new();
    let mut cycles = CycleTimes::default();
    while rosrust::is_ok() {
        let woke = Instant::now();
        'cycle: {
            // 1. Take what arrived.
            let (map_msg, scan, goal_msg, odom, odom_hist) = {
                let mut i = inbox.lock().map_err(|_| anyhow!("a callback panicked"))?;
                (
                    i.map.take(),
                    i.scan.take(),
                    i.goal.take(),
                    i.odom.back().copied(),
                    i.odom
                        .iter()
                        .map(|&(s, pose, _, _)| (s, pose))
                        .collect::<Vec<_>>(),
                )
            };
            if let Some(m) = map_msg {
                match msg_to_grid(&m) {
                    Ok(grid) => {
                        let policy = if p.allow_unknown {
                            UnknownPolicy::Free
                        } else {
                            UnknownPolicy::Blocked
                        };
                        let grid = grid.with_unknown_policy(policy);
                        rosrust::ros_info!(
                            "map: {} x {} cells at {} m/cell, origin ({}, {})",
                            grid.width(),
                            grid.height(),
                            grid.resolution(),
                            grid.origin().x,
                            grid.origin().y
                        );
                        match resolved.params.resolve(grid.resolution(), &resolved.given) {
                            Ok(s) => {
                                rosrust::ros_info!("resolved settings:\n{}", s.table());
                                active.params.apply(&s);
                                p = active.params.clone();
                            }
                            Err(e) => {
                                rosrust::ros_err!("settings for this map: {e}");
                            }
                        }
                        st.known = Some(Known::new(grid, m.header.frame_id.clone(), &p));
                        st.generation += 1;
                        if st.goal.is_some() {
                            st.need_plan = true;
                        }
                    }
                    Err(e) => {
                        rosrust::ros_err!("ignoring the map: {e}");
                    }
                }
            }
            if let Some(g) = goal_msg {
                let pose = pose_from_msg(&g.pose);
                if let Some(k) = &st.known {
                    if !g.header.frame_id.is_empty() && g.header.frame_id != k.frame {
                        rosrust::ros_warn!(
                        "goal in frame `{}`, map in `{}`: no tf here, taking it as a map position",
                        g.header.frame_id,
                        k.frame
                    );
                    }
                }
                rosrust::ros_info!("new goal ({:.3}, {:.3})", pose.x, pose.y);
                st.goal = Some((pose.x, pose.y));
                st.need_plan = true;
                st.stop_reason = None;
            }
            if let Some((_, at)) = &scan {
                st.last_scan = Some(*at);
            }
            if let (Some((msg, _)), Some(k)) = (&scan, st.known.as_mut()) {
                let geometry = ScanGeometry {
                    angle_min: msg.angle_min as f64,
                    angle_increment: msg.angle_increment as f64,
                    beams: msg.ranges.len(),
                    range_min: msg.range_min as f64,
                    range_max: msg.range_max as f64,
                };
                let stamp = seconds(msg.header.stamp);
                let at = odom_hist
                    .iter()
                    .min_by(|a, b| (a.0 - stamp).abs().total_cmp(&(b.0 - stamp).abs()))
                    .map(|&(_, pose)| pose);
                if let Some(pose) = at {
                    points.clear();
                    if k.marks.update(
                        pose,
                        &geometry,
                        &msg.ranges,
                        p.robot.sensor_range,
                        &mut points,
                    ) && k.apply_scan()
                    {
                        st.generation += 1;
                    }
                    let spacing = 0.5 * p.local_resolution;
                    st.circles.clear();
                    for &(x, y) in &points {
                        if st
                            .circles
                            .last()
                            .is_some_and(|c| (c.x - x).hypot(c.y - y) < spacing)
                        {
                            continue;
                        }
                        st.circles.push(Circle::new(x, y, 0.0));
                    }
                }
            }

            // 2. Is there anything to do?
            let Some(goal) = st.goal else {
                break 'cycle;
            };
            let stop = |st: &mut State, why: String, level_err: bool| {
                if st.stop_reason.as_deref() != Some(why.as_str()) {
                    if level_err {
                        rosrust::ros_err!("stopping: {why}");
                    } else {
                        rosrust::ros_warn!("stopping: {why}");
                    }
                    st.stop_reason = Some(why);
                }
                send(Twist::ZERO);
            };
            let Some(known) = st.known.as_ref() else {
                stop(&mut st, "no map received yet".into(), false);
                break 'cycle;
            };
            let Some((_, pose, twist, at)) = odom else {
                stop(&mut st, "no odometry received yet".into(), false);
                break 'cycle;
            };
            let odom_age = at.elapsed().as_secs_f64();
            if odom_age > p.odom_timeout {
                stop(
                    &mut st,
                    format!(
                        "odometry is stale (none for more than {} s)",
                        p.odom_timeout
                    ),
                    true,
                );
                break 'cycle;
            }
            let resolution = known.marks.map().resolution();
            let frame = known.frame.clone();

            // 3. Plan when asked, on a planner thread: the control timer never waits for it.
            if st.need_plan {
                st.need_plan = false;
                st.nav = None;
                let mut nav = active.navigator()?;
                let grid = known.knowledge.grid().clone();
                // A previous goal's first plan still running is abandoned (its thread finishes alone).
                st.starting = Some(std::thread::spawn(move || {
                    let result = nav.start(&grid, pose, goal);
                    (nav, result)
                }));
            }
            if st.starting.as_ref().is_some_and(|h| h.is_finished()) {
                let handle = st.starting.take().expect("checked above");
                let (nav, result) = handle
                    .join()
                    .map_err(|_| anyhow!("the planner thread panicked"))?;
                match result {
                    Ok(()) => {
                        let plan = &nav.plans()[0];
                        rosrust::ros_info!(
                            "planned: {} waypoints, {} key nodes, {:.2} m",
                            plan.waypoints.len(),
                            plan.key_nodes.len(),
                            fusionnav::nav::Polyline::new(plan.waypoints.clone()).length()
                        );
                        publish_plan(&nav, &frame, resolution);
                        publish_costmap(&nav, known.knowledge.grid(), &frame);
                        st.nav = Some(nav);
                        st.started = Instant::now();
                        st.stop_reason = None;
                    }
                    Err(e) => {
                        rosrust::ros_err!(
                            "no path to the goal ({:.3}, {:.3}): {e}; goal aborted",
                            goal.0,
                            goal.1
                        );
                        send(Twist::ZERO);
                        st.goal = None;
                        st.nav = None;
                        break 'cycle;
                    }
                }
            }
            if st.starting.is_some() {
                send(Twist::ZERO);
                break 'cycle;
            }

            // 4. Arrived?
            let dist = pose.distance_to(goal.0, goal.1);
            if dist <= p.goal_tolerance {
                rosrust::ros_info!(
                    "goal reached: ({:.3}, {:.3}) is {:.3} m from the goal, after {:.1} s",
                    pose.x,
                    pose.y,
                    dist,
                    st.started.elapsed().as_secs_f64()
                );
                send(Twist::ZERO);
                st.goal = None;
                st.nav = None;
                break 'cycle;
            }

            // 5. Scans fresh?
            let scan_age = st
                .last_scan
                .map_or(f64::INFINITY, |at| at.elapsed().as_secs_f64());
            let scan_fresh = p.scan_timeout <= 0.0 || scan_age <= p.scan_timeout;
            if !scan_fresh {
                stop(
                    &mut st,
                    format!(
                        "laser scans are stale (none for more than {} s)",
                        p.scan_timeout
                    ),
                    true,
                );
                break 'cycle;
            }

            // 6. One navigator cycle.
            let Some(nav) = st.nav.as_mut() else {
                break 'cycle;
            };
            let k = &st.known.as_ref().expect("checked above").knowledge;
            let perception = Perception {
                known: k.grid(),
                fine: k.fine(),
                field: k.field(),
                known_field: k.grid_field(),
                dynamic: &st.circles,
                generation: st.generation,
            };
            let state = RobotState::new(pose, twist);
            let cmd = nav.step(st.started.elapsed().as_secs_f64(), &state, &perception);
            send(cmd.twist);
            publish_costmap(nav, k.grid(), &frame);
            if cmd.replanned {
                rosrust::ros_info!(
                    "new plan at ({:.2}, {:.2}): an obstacle was seen on the path",
                    pose.x,
                    pose.y
                );
                publish_plan(nav, &frame, resolution);
            }
            if st.stop_reason.take().is_some() {
                rosrust::ros_info!("moving again");
            }
        }
        if st.goal.is_some() {
            cycles.push(woke.elapsed().as_secs_f64());
        } else if let Some(summary) = cycles.take_summary(p.dwa.control_period) {
            rosrust::ros_info!("{summary}");
        }
        rate.sleep();
    }
    send(Twist::ZERO);
    Ok(())
}

/// How long the control cycles of one goal took, from the timer's wake-up to the command sent.
#[derive(Default)]
struct CycleTimes(Vec<f64>);

impl CycleTimes {
    fn push(&mut self, seconds: f64) {
        self.0.push(seconds);
    }

    /// The line the node logs when a goal ends (median, p99 and worst cycle against the period),
    /// and a fresh start for the next goal; `None` when no cycle ran.
    fn take_summary(&mut self, period: f64) -> Option<String> {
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
