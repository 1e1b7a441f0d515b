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
//! Each control cycle is the library's [`NavNode`] (the ROS 2 node's too; its docs list the
//! steps): this node only takes what its callbacks received, converts it, and publishes what
//! the cycle asks for ([`NodeOutput`]). Frames: no tf is used (see [`fusionnav::node::navigate`]).

use super::{path_msg, seconds, twist_from_msg, twist_to_msg};
use crate::convert::{costmap_to_msg, msg_to_grid, pose_from_msg};
use crate::msg::{geometry_msgs, nav_msgs, sensor_msgs};
use crate::scan::ScanGeometry;
use anyhow::{anyhow, Result};
use fusionnav::grid::{Costmap, OccupancyGrid};
use fusionnav::local::{Pose, Twist};
use fusionnav::node::navigate::{Level, NavNode, NodeOutput};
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

/// Runs the navigation node until shutdown. `file_params` (from `--config`) are overlaid by
/// the private parameters on the server.
pub fn run(file_params: toml::Value) -> Result<()> {
    super::init("fusionnav")?;
    let mut value = file_params;
    crate::params::merge(&mut value, private_params()?);
    let resolved = Resolved::from_value(value)?;
    let method = resolved.method;
    let mut core = NavNode::new(resolved)?; // fails early on bad settings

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
    let cmd = rosrust::publish::<geometry_msgs::Twist>("cmd_vel", 10)
        .map_err(|e| pub_err("cmd_vel", e))?;
    let mut plan = rosrust::publish::<nav_msgs::Path>("plan", 1).map_err(|e| pub_err("plan", e))?;
    plan.set_latching(true);
    let mut nodes = rosrust::publish::<nav_msgs::Path>("~key_nodes", 1)
        .map_err(|e| pub_err("~key_nodes", e))?;
    nodes.set_latching(true);
    // The global plan's costmap, as Nav2's global costmap publishes it; sent when it changes.
    let mut costmap = rosrust::publish::<nav_msgs::OccupancyGrid>("global_costmap/costmap", 1)
        .map_err(|e| pub_err("global_costmap/costmap", e))?;
    costmap.set_latching(true);
    let mut out = Ros1Output {
        cmd,
        plan,
        nodes,
        costmap,
    };

    let p = core.params();
    rosrust::ros_info!(
        "fusionnav navigator: method {}, control rate {} Hz, v <= {} m/s, |w| <= {} deg/s, robot radius {} m",
        method,
        1.0 / p.dwa.control_period,
        p.dwa.max_speed,
        p.dwa.max_yaw_rate_deg,
        p.robot.radius
    );
    let rate = rosrust::rate(1.0 / p.dwa.control_period);
    while rosrust::is_ok() {
        let woke = Instant::now();
        // Take what arrived.
        let (map_msg, scan, goal_msg, odom) = {
            let mut i = inbox.lock().map_err(|_| anyhow!("a callback panicked"))?;
            (
                i.map.take(),
                i.scan.take(),
                i.goal.take(),
                std::mem::take(&mut i.odom),
            )
        };
        for (stamp, pose, twist, at) in odom {
            core.odom(stamp, pose, twist, at);
        }
        if let Some(m) = map_msg {
            core.map(msg_to_grid(&m), &m.header.frame_id, &mut out);
        }
        if let Some(g) = goal_msg {
            let pose = pose_from_msg(&g.pose);
            core.goal(pose.x, pose.y, &g.header.frame_id, &mut out);
        }
        if let Some((msg, at)) = scan {
            let geometry = ScanGeometry {
                angle_min: msg.angle_min as f64,
                angle_increment: msg.angle_increment as f64,
                beams: msg.ranges.len(),
                range_min: msg.range_min as f64,
                range_max: msg.range_max as f64,
            };
            core.scan(&geometry, &msg.ranges, seconds(msg.header.stamp), at);
        }
        core.cycle(None, &mut out)?;
        core.end_cycle(woke, &mut out);
        rate.sleep();
    }
    out.twist(Twist::ZERO);
    Ok(())
}

/// The node's publishers, and rosout as its log.
struct Ros1Output {
    cmd: rosrust::Publisher<geometry_msgs::Twist>,
    plan: rosrust::Publisher<nav_msgs::Path>,
    nodes: rosrust::Publisher<nav_msgs::Path>,
    costmap: rosrust::Publisher<nav_msgs::OccupancyGrid>,
}

impl NodeOutput for Ros1Output {
    fn log(&mut self, level: Level, text: &str) {
        match level {
            Level::Info => {
                rosrust::ros_info!("{text}");
            }
            Level::Warn => {
                rosrust::ros_warn!("{text}");
            }
            Level::Error => {
                rosrust::ros_err!("{text}");
            }
        }
    }

    fn twist(&mut self, t: Twist) {
        let _ = self.cmd.send(twist_to_msg(t));
    }

    fn plan(&mut self, path: &[(f64, f64)], key_nodes: &[(f64, f64)], frame: &str) {
        let stamp = rosrust::now();
        if !path.is_empty() {
            let _ = self.plan.send(path_msg(path, frame, stamp));
        }
        let _ = self.nodes.send(path_msg(key_nodes, frame, stamp));
    }

    fn costmap(&mut self, c: &Costmap, grid: &OccupancyGrid, frame: &str) {
        let _ = self
            .costmap
            .send(costmap_to_msg(c, grid, frame, rosrust::now()));
    }
}
