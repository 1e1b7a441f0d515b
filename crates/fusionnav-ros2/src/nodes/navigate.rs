//! `fusionnav-ros2 navigate` (node `fusionnav`): the navigation node.
//!
//! Subscribes `/map` (`nav_msgs/OccupancyGrid`, reliable + transient local), `/odom`
//! (`nav_msgs/Odometry`), `/scan` (`sensor_msgs/LaserScan`, sensor data QoS) and `/goal_pose`
//! (`geometry_msgs/PoseStamped`, RViz2's "2D Goal Pose"); publishes `/plan` (`nav_msgs/Path`,
//! the global path densified to the map resolution), `/fusionnav/key_nodes` (`nav_msgs/Path`,
//! the sub-goals), `/global_costmap/costmap` (`nav_msgs/OccupancyGrid`, Nav2's cost
//! translation, sent again when it changes), `/cmd_vel` (`geometry_msgs/Twist`) at the control
//! rate `1 / dwa.control_period` while a goal is active, and `/tf` (`map -> odom`, the identity:
//! odometry poses are taken as map poses, a localised robot) so RViz2 can draw the robot.
//! Parameters: [`crate::params`] and the table in [`fusionnav::node`]; QoS: [`crate::qos`].
//!
//! Each control cycle is the ROS 1 node's (`fusionnav-ros`), on the same library parts:
//! 1. A new map replaces the known map (scan marks are dropped) and replans an active goal; a
//!    new goal starts a fresh [`Navigator`] and plans from the robot's pose on a planner thread
//!    (zero twist until the plan is there).
//! 2. A new scan, placed at the odometry pose closest to its stamp, marks and clears the cells
//!    of obstacles the map lacks ([`ScanMarks`]) and updates what the robot knows locally
//!    ([`Knowledge::set_cells`]); its unexplained points go to the DWA as obstacles.
//! 3. Stop (zero twist, logged once per cause) when the map, odometry or a fresh scan is
//!    missing; finish (zero twist, logged) when the goal is within `goal_tolerance`, or abort
//!    when no path exists.
//! 4. Otherwise [`Navigator::step`] gives the twist, the same call the simulator makes.
//!
//! The control timer is the wall clock; with `use_sim_time` the stamps and the navigator's
//! time are `/clock`'s (the simulated robot runs in real time).
//!
//! With `--record DIR` every message the node takes or publishes also goes to a rosbag2 bag
//! ([`NodeRecorder`]), logged at the cycle's clock; SIGINT or SIGTERM end the loop, send a zero
//! twist and finish the bag.

use super::{send, sleep_until, take_all, Clock, RosNode};
use crate::convert::{
    costmap_to_msg, msg_to_grid, path_msg, pose_from_msg, scan_geometry, tf_msg, twist_from_msg,
    twist_to_msg,
};
use crate::msg::builtin_interfaces::Time;
use crate::msg::{geometry_msgs, nav_msgs, sensor_msgs, tf2_msgs, RosMsg};
use crate::params::{nav_config, RosArgs};
use crate::qos::Topic;
use crate::record::NodeRecorder;
use anyhow::{anyhow, Result};
use fusionnav::global::PlanError;
use fusionnav::grid::{CellState, OccupancyGrid, UnknownPolicy};
use fusionnav::local::{Circle, Pose, RobotState, Twist};
use fusionnav::nav::{Navigator, Perception};
use fusionnav::node::{densify, NavParams};
use fusionnav::sim::scan::ScanMarks;
use fusionnav::sim::sensor::{distance_cap, subdivision_for};
use fusionnav::sim::Knowledge;
use ros2_client::{Publisher, Subscription};
use std::collections::VecDeque;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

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

/// Runs the navigation node until it is ended (SIGINT or SIGTERM: a zero twist is sent and the
/// recording, if any, finished). With `record`, what the node takes and publishes is recorded
/// as a rosbag2 bag in that new directory ([`NodeRecorder`]).
pub fn run(args: RosArgs, record: Option<&Path>) -> Result<()> {
    let params = args.parameters(args.node("fusionnav"))?;
    let (resolved, use_sim_time) = nav_config(&params)?;
    resolved.navigator()?; // fail early on bad settings
    let rec = record.map(NodeRecorder::create).transpose()?;
    let ended = Arc::new(AtomicBool::new(false));
    {
        let ended = Arc::clone(&ended);
        ctrlc::set_handler(move || ended.store(true, Ordering::SeqCst))
            .map_err(|e| anyhow!("cannot handle SIGINT/SIGTERM: {e}"))?;
    }
    let mut node = RosNode::new("fusionnav", args)?;
    let name = node.name.clone();
    let mut io = Io {
        cmd: node.publisher(Topic::CmdVel)?,
        plan: node.publisher(Topic::Plan)?,
        nodes: node.publisher(Topic::KeyNodes)?,
        costmap: node.publisher(Topic::Costmap)?,
        tf: node.publisher(Topic::Tf)?,
        failed: [false; 5],
        costmap_sent: None,
        args: node.args.clone(),
        rec,
        rec_failed: false,
        now: Time::default(),
    };
    let result = control(&mut node, &mut io, &resolved, use_sim_time, &ended);
    io.twist(Twist::ZERO);
    if let Some(rec) = io.rec.take() {
        match rec.finish() {
            Ok(sum) => eprintln!(
                "[{name}] recorded {} messages on {} topics in {}",
                sum.message_count,
                sum.topics.len(),
                record.map_or_else(String::new, |d| d.display().to_string())
            ),
            Err(e) => {
                eprintln!("[{name}] error: the recording: {e}");
                result?;
                return Err(e.into());
            }
        }
    }
    result
}

/// The control loop, until `ended`.
fn control(
    node: &mut RosNode,
    io: &mut Io,
    resolved: &fusionnav::node::NodeConfig,
    use_sim_time: bool,
    ended: &AtomicBool,
) -> Result<()> {
    let mut active = resolved.clone(); // with the settings resolved for the map
    let mut p = resolved.params.clone();
    let name = node.name.clone();
    let mut clock = Clock::new(node, use_sim_time)?;
    let map_sub = node.subscription::<nav_msgs::OccupancyGrid>(Topic::Map)?;
    let odom_sub = node.subscription::<nav_msgs::Odometry>(Topic::Odom)?;
    let scan_sub = node.subscription::<sensor_msgs::LaserScan>(Topic::ScanIn)?;
    let goal_sub = node.subscription::<geometry_msgs::PoseStamped>(Topic::GoalPose)?;

    eprintln!(
        "[{name}] fusionnav navigator: method {}, control rate {} Hz, v <= {} m/s, |w| <= {} deg/s, robot radius {} m{}",
        resolved.method,
        1.0 / p.dwa.control_period,
        p.dwa.max_speed,
        p.dwa.max_yaw_rate_deg,
        p.robot.radius,
        if clock.simulated() { ", use_sim_time" } else { "" }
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
    let mut started_at = Time::default();
    // Recent odometry: stamp (s), pose, twist, arrival.
    let mut odom_hist: VecDeque<(f64, Pose, Twist, Instant)> = VecDeque::new();
    let mut points: Vec<(f64, f64)> = Vec::new();
    let period = Duration::from_secs_f64(p.dwa.control_period);
    let mut next = Instant::now() + period;
    while !ended.load(Ordering::SeqCst) {
        sleep_until(&mut next, period);
        let now = clock.now();
        io.now = now;

        // 1. Take what arrived (all of it recorded; the newest map, goal and scan used).
        let map_msg = io.take(&map_sub, Topic::Map);
        let goal_msg = io.take(&goal_sub, Topic::GoalPose);
        let scan = io
            .take(&scan_sub, Topic::ScanOut)
            .map(|m| (m, Instant::now()));
        for m in take_all(&odom_sub) {
            io.record(Topic::Odom, &m);
            let pose = pose_from_msg(&m.pose.pose);
            let twist = twist_from_msg(&m.twist.twist);
            odom_hist.push_back((m.header.stamp.secs_f64(), pose, twist, Instant::now()));
            while odom_hist.len() > 100 {
                odom_hist.pop_front();
            }
        }
        let odom = odom_hist.back().copied();
        if let Some(k) = &st.known {
            // map -> odom: the identity (odometry is taken as the map pose).
            io.publish_tf(tf_msg(&k.frame, "odom", Pose::new(0.0, 0.0, 0.0), now));
        }
        if let Some(m) = map_msg {
            match msg_to_grid(&m) {
                Ok(grid) => {
                    let policy = if p.allow_unknown {
                        UnknownPolicy::Free
                    } else {
                        UnknownPolicy::Blocked
                    };
                    let grid = grid.with_unknown_policy(policy);
                    eprintln!(
                        "[{name}] map: {} x {} cells at {} m/cell, origin ({}, {})",
                        grid.width(),
                        grid.height(),
                        grid.resolution(),
                        grid.origin().x,
                        grid.origin().y
                    );
                    match resolved.params.resolve(grid.resolution(), &resolved.given) {
                        Ok(s) => {
                            eprintln!("[{name}] resolved settings:\n{}", s.table());
                            active.params.apply(&s);
                            p = active.params.clone();
                        }
                        Err(e) => eprintln!("[{name}] error: settings for this map: {e}"),
                    }
                    let frame = if m.header.frame_id.is_empty() {
                        "map".to_string()
                    } else {
                        m.header.frame_id.clone()
                    };
                    st.known = Some(Known::new(grid, frame, &p));
                    st.generation += 1;
                    if st.goal.is_some() {
                        st.need_plan = true;
                    }
                }
                Err(e) => eprintln!("[{name}] error: ignoring the map: {e}"),
            }
        }
        if let Some(g) = goal_msg {
            let pose = pose_from_msg(&g.pose);
            if let Some(k) = &st.known {
                if !g.header.frame_id.is_empty() && g.header.frame_id != k.frame {
                    eprintln!(
                        "[{name}] warning: goal in frame `{}`, map in `{}`: no tf lookups here, taking it as a map position",
                        g.header.frame_id, k.frame
                    );
                }
            }
            if pose.x.is_finite() && pose.y.is_finite() {
                eprintln!("[{name}] new goal ({:.3}, {:.3})", pose.x, pose.y);
                st.goal = Some((pose.x, pose.y));
                st.need_plan = true;
                st.stop_reason = None;
            } else {
                eprintln!("[{name}] error: ignoring a goal that is not finite");
            }
        }
        if let Some((_, at)) = &scan {
            st.last_scan = Some(*at);
        }
        if let (Some((msg, _)), Some(k)) = (&scan, st.known.as_mut()) {
            let geometry = scan_geometry(msg);
            let stamp = msg.header.stamp.secs_f64();
            let at = odom_hist
                .iter()
                .min_by(|a, b| (a.0 - stamp).abs().total_cmp(&(b.0 - stamp).abs()))
                .map(|&(_, pose, _, _)| pose);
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
            continue;
        };
        let stop = |st: &mut State, why: String, io: &mut Io| {
            if st.stop_reason.as_deref() != Some(why.as_str()) {
                eprintln!("[{name}] stopping: {why}");
                st.stop_reason = Some(why);
            }
            io.twist(Twist::ZERO);
        };
        let Some(known) = st.known.as_ref() else {
            stop(&mut st, "no map received yet".into(), io);
            continue;
        };
        let Some((_, pose, twist, at)) = odom else {
            stop(&mut st, "no odometry received yet".into(), io);
            continue;
        };
        if at.elapsed().as_secs_f64() > p.odom_timeout {
            stop(
                &mut st,
                format!(
                    "odometry is stale (none for more than {} s)",
                    p.odom_timeout
                ),
                io,
            );
            continue;
        }
        let resolution = known.marks.map().resolution();
        let frame = known.frame.clone();

        // 3. Plan when asked, on a planner thread: the control timer never waits for it.
        if st.need_plan {
            st.need_plan = false;
            st.nav = None;
            let mut nav = active.navigator()?;
            let grid = known.knowledge.grid().clone();
            st.starting = Some(std::thread::spawn(move || {
                let result = nav.start(&grid, pose, goal);
                (nav, result)
            }));
        }
        if st.starting.as_ref().is_some_and(|h| h.is_finished()) {
            let Some(handle) = st.starting.take() else {
                continue;
            };
            let (nav, result) = handle
                .join()
                .map_err(|_| anyhow!("the planner thread panicked"))?;
            match result {
                Ok(()) => {
                    if let Some(plan) = nav.plans().first() {
                        eprintln!(
                            "[{name}] planned: {} waypoints, {} key nodes, {:.2} m",
                            plan.waypoints.len(),
                            plan.key_nodes.len(),
                            fusionnav::nav::Polyline::new(plan.waypoints.clone()).length()
                        );
                    }
                    io.publish_plan(&nav, &frame, resolution);
                    io.publish_costmap(&nav, known.knowledge.grid(), &frame);
                    st.nav = Some(nav);
                    st.started = Instant::now();
                    started_at = now;
                    st.stop_reason = None;
                }
                Err(e) => {
                    eprintln!(
                        "[{name}] error: no path to the goal ({:.3}, {:.3}): {e}; goal aborted",
                        goal.0, goal.1
                    );
                    io.twist(Twist::ZERO);
                    st.goal = None;
                    st.nav = None;
                    continue;
                }
            }
        }
        if st.starting.is_some() {
            io.twist(Twist::ZERO);
            continue;
        }
        let elapsed = if clock.simulated() {
            (now.nanos() - started_at.nanos()) as f64 * 1e-9
        } else {
            st.started.elapsed().as_secs_f64()
        };

        // 4. Arrived?
        let dist = pose.distance_to(goal.0, goal.1);
        if dist <= p.goal_tolerance {
            eprintln!(
                "[{name}] goal reached: ({:.3}, {:.3}) is {:.3} m from the goal, after {:.1} s",
                pose.x, pose.y, dist, elapsed
            );
            io.twist(Twist::ZERO);
            st.goal = None;
            st.nav = None;
            continue;
        }

        // 5. Scans fresh?
        let scan_age = st
            .last_scan
            .map_or(f64::INFINITY, |at| at.elapsed().as_secs_f64());
        if !(p.scan_timeout <= 0.0 || scan_age <= p.scan_timeout) {
            stop(
                &mut st,
                format!(
                    "laser scans are stale (none for more than {} s)",
                    p.scan_timeout
                ),
                io,
            );
            continue;
        }

        // 6. One navigator cycle.
        let (Some(nav), Some(known)) = (st.nav.as_mut(), st.known.as_ref()) else {
            continue;
        };
        let k = &known.knowledge;
        let perception = Perception {
            known: k.grid(),
            fine: k.fine(),
            field: k.field(),
            known_field: k.grid_field(),
            dynamic: &st.circles,
            generation: st.generation,
        };
        let cmd = nav.step(elapsed, &RobotState::new(pose, twist), &perception);
        io.twist(cmd.twist);
        io.publish_costmap(nav, k.grid(), &frame);
        if cmd.replanned {
            eprintln!(
                "[{name}] new plan at ({:.2}, {:.2}): an obstacle was seen on the path",
                pose.x, pose.y
            );
            io.publish_plan(nav, &frame, resolution);
        }
        if st.stop_reason.take().is_some() {
            eprintln!("[{name}] moving again");
        }
    }
    Ok(())
}

/// The node's outputs (publishers), and its recording when `--record` is given: every message
/// published or taken goes through here, so the bag holds exactly what went over DDS.
struct Io {
    cmd: Publisher<geometry_msgs::Twist>,
    plan: Publisher<nav_msgs::Path>,
    nodes: Publisher<nav_msgs::Path>,
    costmap: Publisher<nav_msgs::OccupancyGrid>,
    tf: Publisher<tf2_msgs::TFMessage>,
    /// A publish failed last time, per output (logged once).
    failed: [bool; 5],
    /// The costmap revision last sent.
    costmap_sent: Option<u64>,
    /// Remappings, for the recorded topic names.
    args: RosArgs,
    rec: Option<NodeRecorder>,
    /// Recording failed last time (logged once).
    rec_failed: bool,
    /// The node's clock at this cycle.
    now: Time,
}

impl Io {
    /// Records `msg` on `topic` (as remapped), at the cycle's time.
    fn record<M: RosMsg>(&mut self, topic: Topic, msg: &M) {
        let Some(rec) = self.rec.as_mut() else {
            return;
        };
        // The bag offers what a publisher offers (/scan reliable, not the sensor-data reader's).
        let name = self.args.topic(topic.name());
        match rec.write(&name, topic.qos(), self.now, msg) {
            Ok(()) => self.rec_failed = false,
            Err(e) => {
                if !self.rec_failed {
                    eprintln!("warning: cannot record {name}: {e}");
                }
                self.rec_failed = true;
            }
        }
    }

    /// Every message waiting on `sub`, recorded; the newest one.
    fn take<M: RosMsg + 'static>(&mut self, sub: &Subscription<M>, topic: Topic) -> Option<M> {
        let all = take_all(sub);
        for m in &all {
            self.record(topic, m);
        }
        all.into_iter().last()
    }

    fn twist(&mut self, t: Twist) {
        let msg = twist_to_msg(t);
        self.record(Topic::CmdVel, &msg);
        send(&self.cmd, msg, "/cmd_vel", &mut self.failed[0]);
    }

    fn publish_tf(&mut self, msg: tf2_msgs::TFMessage) {
        self.record(Topic::Tf, &msg);
        send(&self.tf, msg, "/tf", &mut self.failed[4]);
    }

    /// Publishes the navigator's latest plan (densified to the map resolution) and its key nodes.
    fn publish_plan(&mut self, nav: &Navigator, frame: &str, res: f64) {
        if let Some(plan) = nav.plans().last() {
            let msg = path_msg(&densify(&plan.waypoints, res), frame, self.now);
            self.record(Topic::Plan, &msg);
            send(&self.plan, msg, "/plan", &mut self.failed[1]);
        }
        let msg = path_msg(nav.key_nodes(), frame, self.now);
        self.record(Topic::KeyNodes, &msg);
        send(
            &self.nodes,
            msg,
            "/fusionnav/key_nodes",
            &mut self.failed[3],
        );
    }

    /// Publishes the navigator's costmap when it changed since the last time.
    fn publish_costmap(&mut self, nav: &Navigator, grid: &OccupancyGrid, frame: &str) {
        if let Some(c) = nav
            .costmap()
            .filter(|c| self.costmap_sent != Some(c.revision()))
        {
            self.costmap_sent = Some(c.revision());
            let msg = costmap_to_msg(c, grid, frame, self.now);
            self.record(Topic::Costmap, &msg);
            send(
                &self.costmap,
                msg,
                "/global_costmap/costmap",
                &mut self.failed[2],
            );
        }
    }
}
