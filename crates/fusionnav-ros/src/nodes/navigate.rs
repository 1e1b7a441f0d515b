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
    let _subscribers = subscribe(&inbox)?;
    let mut out = Ros1Output::advertise()?;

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
        let arrived =
            std::mem::take(&mut *inbox.lock().map_err(|_| anyhow!("a callback panicked"))?);
        arrived.deliver(&mut core, &mut out);
        core.cycle(None, &mut out)?;
        core.end_cycle(woke, &mut out);
        rate.sleep();
    }
    out.twist(Twist::ZERO);
    Ok(())
}

/// The subscribers of `map`, `odom`, `scan` and `move_base_simple/goal`, whose callbacks put
/// what arrives into `inbox` (the newest map, scan and goal; the last 100 odometry messages).
fn subscribe(inbox: &Arc<Mutex<Inbox>>) -> Result<[rosrust::Subscriber; 4]> {
    /// A subscriber of `topic` whose callback hands each message and the inbox to `put`.
    fn on<M: rosrust::Message>(
        inbox: &Arc<Mutex<Inbox>>,
        topic: &str,
        queue: usize,
        put: fn(&mut Inbox, M),
    ) -> Result<rosrust::Subscriber> {
        let inbox = Arc::clone(inbox);
        rosrust::subscribe(topic, queue, move |m: M| {
            if let Ok(mut i) = inbox.lock() {
                put(&mut i, m);
            }
        })
        .map_err(|e| anyhow!("cannot subscribe to {topic}: {e}"))
    }
    Ok([
        on(inbox, "map", 1, |i, m: nav_msgs::OccupancyGrid| {
            i.map = Some(m)
        })?,
        on(inbox, "odom", 50, Inbox::on_odom)?,
        on(inbox, "scan", 2, |i, m: sensor_msgs::LaserScan| {
            i.scan = Some((m, Instant::now()))
        })?,
        on(
            inbox,
            "move_base_simple/goal",
            1,
            |i, m: geometry_msgs::PoseStamped| i.goal = Some(m),
        )?,
    ])
}

impl Inbox {
    /// An odometry message, kept with its arrival (the last 100).
    fn on_odom(&mut self, m: nav_msgs::Odometry) {
        let pose = pose_from_msg(&m.pose.pose);
        let twist = twist_from_msg(&m.twist.twist);
        self.odom
            .push_back((seconds(m.header.stamp), pose, twist, Instant::now()));
        while self.odom.len() > 100 {
            self.odom.pop_front();
        }
    }

    /// Hands what arrived to `core`: odometry, then the map, the goal and the scan.
    fn deliver(self, core: &mut NavNode, out: &mut Ros1Output) {
        for (stamp, pose, twist, at) in self.odom {
            core.odom(stamp, pose, twist, at);
        }
        if let Some(m) = self.map {
            core.map(msg_to_grid(&m), &m.header.frame_id, out);
        }
        if let Some(g) = self.goal {
            let pose = pose_from_msg(&g.pose);
            core.goal(pose.x, pose.y, &g.header.frame_id, out);
        }
        if let Some((msg, at)) = self.scan {
            let geometry = ScanGeometry {
                angle_min: msg.angle_min as f64,
                angle_increment: msg.angle_increment as f64,
                beams: msg.ranges.len(),
                range_min: msg.range_min as f64,
                range_max: msg.range_max as f64,
            };
            core.scan(&geometry, &msg.ranges, seconds(msg.header.stamp), at);
        }
    }
}

/// The node's publishers, and rosout as its log.
struct Ros1Output {
    cmd: rosrust::Publisher<geometry_msgs::Twist>,
    plan: rosrust::Publisher<nav_msgs::Path>,
    nodes: rosrust::Publisher<nav_msgs::Path>,
    costmap: rosrust::Publisher<nav_msgs::OccupancyGrid>,
}

impl Ros1Output {
    /// Advertises `cmd_vel`, and latched `plan`, `~key_nodes` and `global_costmap/costmap`.
    fn advertise() -> Result<Self> {
        fn latched<M: rosrust::Message>(
            topic: &str,
            queue: usize,
        ) -> Result<rosrust::Publisher<M>> {
            let mut p = rosrust::publish::<M>(topic, queue)
                .map_err(|e| anyhow!("cannot advertise {topic}: {e}"))?;
            p.set_latching(true);
            Ok(p)
        }
        let cmd = rosrust::publish::<geometry_msgs::Twist>("cmd_vel", 10)
            .map_err(|e| anyhow!("cannot advertise cmd_vel: {e}"))?;
        Ok(Self {
            cmd,
            plan: latched("plan", 1)?,
            nodes: latched("~key_nodes", 1)?,
            // The global plan's costmap, as Nav2's global costmap publishes it; sent when it
            // changes.
            costmap: latched("global_costmap/costmap", 1)?,
        })
    }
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
