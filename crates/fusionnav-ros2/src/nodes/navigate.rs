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
//! Each control cycle is the library's [`NavNode`] (the ROS 1 node's too): this node only takes
//! the messages that arrived, converts them, and publishes what the cycle asks for
//! ([`NodeOutput`]), plus `/tf` each cycle once a map is there.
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
use fusionnav::grid::{Costmap, OccupancyGrid};
use fusionnav::local::{Pose, Twist};
use fusionnav::node::navigate::{Level, NavNode, NodeOutput};
use ros2_client::{Publisher, Subscription};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Runs the navigation node until it is ended (SIGINT or SIGTERM: a zero twist is sent and the
/// recording, if any, finished). With `record`, what the node takes and publishes is recorded
/// as a rosbag2 bag in that new directory ([`NodeRecorder`]).
pub fn run(args: RosArgs, record: Option<&Path>) -> Result<()> {
    let params = args.parameters(args.node("fusionnav"))?;
    let (resolved, use_sim_time) = nav_config(&params)?;
    let core = NavNode::new(resolved)?; // fails early on bad settings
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
        args: node.args.clone(),
        rec,
        rec_failed: false,
        now: Time::default(),
        name: name.clone(),
    };
    let result = control(&mut node, &mut io, core, use_sim_time, &ended);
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
    mut core: NavNode,
    use_sim_time: bool,
    ended: &AtomicBool,
) -> Result<()> {
    let mut clock = Clock::new(node, use_sim_time)?;
    let inputs = Inputs::subscribe(node)?;
    let p = core.params();
    io.log(
        Level::Info,
        &format!(
            "fusionnav navigator: method {}, control rate {} Hz, v <= {} m/s, |w| <= {} deg/s, robot radius {} m{}",
            p.method,
            1.0 / p.dwa.control_period,
            p.dwa.max_speed,
            p.dwa.max_yaw_rate_deg,
            p.robot.radius,
            if clock.simulated() { ", use_sim_time" } else { "" }
        ),
    );
    let period = Duration::from_secs_f64(p.dwa.control_period);
    let mut next = Instant::now() + period;
    while !ended.load(Ordering::SeqCst) {
        sleep_until(&mut next, period);
        let woke = Instant::now();
        let now = clock.now();
        io.now = now;
        inputs.deliver(&mut core, io);
        let sim_now = clock.simulated().then(|| now.secs_f64());
        core.cycle(sim_now, io)?;
        core.end_cycle(woke, io);
    }
    Ok(())
}

/// The node's subscriptions.
struct Inputs {
    map: Subscription<nav_msgs::OccupancyGrid>,
    odom: Subscription<nav_msgs::Odometry>,
    scan: Subscription<sensor_msgs::LaserScan>,
    goal: Subscription<geometry_msgs::PoseStamped>,
}

impl Inputs {
    /// Subscribes `/map`, `/odom`, `/scan` and `/goal_pose`.
    fn subscribe(node: &mut RosNode) -> Result<Self> {
        Ok(Self {
            map: node.subscription(Topic::Map)?,
            odom: node.subscription(Topic::Odom)?,
            scan: node.subscription(Topic::ScanIn)?,
            goal: node.subscription(Topic::GoalPose)?,
        })
    }

    /// Takes what arrived (all of it recorded; the newest map, goal and scan used) and hands it
    /// to `core`: odometry, then (once a map is there) `/tf`, the map, the goal and the scan.
    fn deliver(&self, core: &mut NavNode, io: &mut Io) {
        self.on_odom(core, io);
        if let Some(frame) = core.frame() {
            // map -> odom: the identity (odometry is taken as the map pose).
            let tf = tf_msg(frame, "odom", Pose::new(0.0, 0.0, 0.0), io.now);
            io.publish_tf(tf);
        }
        self.on_map(core, io);
        self.on_goal(core, io);
        self.on_scan(core, io);
    }

    fn on_odom(&self, core: &mut NavNode, io: &mut Io) {
        for m in take_all(&self.odom) {
            io.record(Topic::Odom, &m);
            let pose = pose_from_msg(&m.pose.pose);
            let twist = twist_from_msg(&m.twist.twist);
            core.odom(m.header.stamp.secs_f64(), pose, twist, Instant::now());
        }
    }

    /// The newest map, in its frame (`map` when it names none).
    fn on_map(&self, core: &mut NavNode, io: &mut Io) {
        if let Some(m) = io.take(&self.map, Topic::Map) {
            let frame = if m.header.frame_id.is_empty() {
                "map"
            } else {
                m.header.frame_id.as_str()
            };
            core.map(msg_to_grid(&m), frame, io);
        }
    }

    fn on_goal(&self, core: &mut NavNode, io: &mut Io) {
        if let Some(g) = io.take(&self.goal, Topic::GoalPose) {
            let pose = pose_from_msg(&g.pose);
            core.goal(pose.x, pose.y, &g.header.frame_id, io);
        }
    }

    fn on_scan(&self, core: &mut NavNode, io: &mut Io) {
        if let Some(m) = io.take(&self.scan, Topic::ScanOut) {
            let stamp = m.header.stamp.secs_f64();
            core.scan(&scan_geometry(&m), &m.ranges, stamp, Instant::now());
        }
    }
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
    /// Remappings, for the recorded topic names.
    args: RosArgs,
    rec: Option<NodeRecorder>,
    /// Recording failed last time (logged once).
    rec_failed: bool,
    /// The node's clock at this cycle.
    now: Time,
    /// The node's name, in its log lines.
    name: String,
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

    fn publish_tf(&mut self, msg: tf2_msgs::TFMessage) {
        self.record(Topic::Tf, &msg);
        send(&self.tf, msg, "/tf", &mut self.failed[4]);
    }
}

impl NodeOutput for Io {
    fn log(&mut self, level: Level, text: &str) {
        let name = &self.name;
        match level {
            Level::Info => eprintln!("[{name}] {text}"),
            Level::Warn => eprintln!("[{name}] warning: {text}"),
            Level::Error => eprintln!("[{name}] error: {text}"),
        }
    }

    fn twist(&mut self, t: Twist) {
        let msg = twist_to_msg(t);
        self.record(Topic::CmdVel, &msg);
        send(&self.cmd, msg, "/cmd_vel", &mut self.failed[0]);
    }

    fn plan(&mut self, path: &[(f64, f64)], key_nodes: &[(f64, f64)], frame: &str) {
        if !path.is_empty() {
            let msg = path_msg(path, frame, self.now);
            self.record(Topic::Plan, &msg);
            send(&self.plan, msg, "/plan", &mut self.failed[1]);
        }
        let msg = path_msg(key_nodes, frame, self.now);
        self.record(Topic::KeyNodes, &msg);
        send(
            &self.nodes,
            msg,
            "/fusionnav/key_nodes",
            &mut self.failed[3],
        );
    }

    fn costmap(&mut self, c: &Costmap, grid: &OccupancyGrid, frame: &str) {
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
