//! A simulated episode as a rosbag2 bag ([`record_episode`]), with the topics and types the
//! ROS 2 nodes use, stamped with simulated time (0 = the episode's start):
//!
//! | topic | type | messages |
//! |---|---|---|
//! | `/map` | nav_msgs/OccupancyGrid | 1, at 0: the map the robot is given |
//! | `/plan` | nav_msgs/Path | one per global plan (the first and each replan), densified to the map's resolution |
//! | `/cmd_vel` | geometry_msgs/Twist | one per control cycle, at the cycle's time |
//! | `/odom` | nav_msgs/Odometry | one per control cycle (the pose the cycle saw), and the final pose at the episode's end |
//! | `/tf` | tf2_msgs/TFMessage | with each `/odom`: `map -> odom` (identity: perfect odometry) and `odom -> base_link` |
//! | `/scan` | sensor_msgs/LaserScan | one per control cycle: 360 beams cast in the true world at that time ([`cast_scan`]) |
//! | `/fusionnav_sim/obstacles` | visualization_msgs/MarkerArray | one per control cycle: the moving obstacles as cylinders |
//!
//! A running node records with [`NodeRecorder`] (`fusionnav-ros2 navigate --record DIR`): the
//! same [`BagWriter`], each message on the topic the node takes it from or publishes it on.

use crate::bag::{BagError, BagSummary, BagWriter};
use crate::convert::{
    grid_to_msg, obstacles_msg, odom_msg, path_msg, scan_msg, tf_msg, twist_to_msg,
};
use crate::msg::builtin_interfaces::Time;
use crate::msg::{geometry_msgs, nav_msgs, sensor_msgs, tf2_msgs, visualization_msgs, RosMsg};
use crate::qos::{Qos, Topic};
use fusionnav::local::{Pose, Twist};
use fusionnav::node::densify;
use fusionnav::sim::scan::{cast_scan, ScanGeometry};
use fusionnav::sim::{Episode, Scenario, World};
use std::collections::BTreeMap;
use std::path::Path;

/// Beams of the recorded scans (a full turn).
pub const SCAN_BEAMS: usize = 360;

fn ns(t: f64) -> u64 {
    Time::from_secs_f64(t).nanos().max(0) as u64
}

/// Writes `episode` of `scenario` as a bag in the new directory `dir`.
pub fn record_episode(
    scenario: &Scenario,
    episode: &Episode,
    dir: &Path,
) -> Result<BagSummary, BagError> {
    let mut bag = BagWriter::create(dir)?;
    let map_ch = bag.add_topic::<nav_msgs::OccupancyGrid>(Topic::Map.name(), Topic::Map.qos())?;
    let plan_ch = bag.add_topic::<nav_msgs::Path>(Topic::Plan.name(), Topic::Plan.qos())?;
    let cmd_ch =
        bag.add_topic::<geometry_msgs::Twist>(Topic::CmdVel.name(), Topic::CmdVel.qos())?;
    let odom_ch = bag.add_topic::<nav_msgs::Odometry>(Topic::Odom.name(), Topic::Odom.qos())?;
    let tf_ch = bag.add_topic::<tf2_msgs::TFMessage>(Topic::Tf.name(), Topic::Tf.qos())?;
    let scan_ch =
        bag.add_topic::<sensor_msgs::LaserScan>(Topic::ScanOut.name(), Topic::ScanOut.qos())?;
    let obst_ch = bag.add_topic::<visualization_msgs::MarkerArray>(
        Topic::Obstacles.name(),
        Topic::Obstacles.qos(),
    )?;

    let map = &scenario.map;
    bag.write(map_ch, 0, &grid_to_msg(map, "map", Time::default()))?;
    let world = World::new(
        map,
        &scenario.unknown_obstacles,
        scenario.moving_obstacles.clone(),
    );
    let geometry = ScanGeometry::full_circle(SCAN_BEAMS, scenario.robot.sensor_range);
    let period = scenario.dwa.control_period;

    // Messages in time order: plans are interleaved with the cycles at their times.
    let mut plans = episode.plans.iter().peekable();
    let write_odom =
        |bag: &mut BagWriter, t: f64, pose: Pose, twist: Twist| -> Result<(), BagError> {
            let stamp = Time::from_secs_f64(t);
            bag.write(
                odom_ch,
                ns(t),
                &odom_msg("odom", "base_link", pose, twist, stamp),
            )?;
            let mut tf = tf_msg("map", "odom", Pose::new(0.0, 0.0, 0.0), stamp);
            tf.transforms
                .extend(tf_msg("odom", "base_link", pose, stamp).transforms);
            bag.write(tf_ch, ns(t), &tf)
        };
    let mut last_twist = Twist::ZERO;
    for row in &episode.trace {
        while let Some(p) = plans.next_if(|p| p.time <= row.time) {
            let msg = path_msg(
                &densify(&p.waypoints, map.resolution()),
                "map",
                Time::from_secs_f64(p.time),
            );
            bag.write(plan_ch, ns(p.time), &msg)?;
        }
        let stamp = Time::from_secs_f64(row.time);
        write_odom(&mut bag, row.time, row.pose, last_twist)?;
        let ranges = cast_scan(&world, row.time, row.pose, &geometry);
        bag.write(
            scan_ch,
            ns(row.time),
            &scan_msg(&geometry, ranges, "base_link", period, stamp),
        )?;
        bag.write(
            obst_ch,
            ns(row.time),
            &obstacles_msg(&world, row.time, "map", stamp),
        )?;
        bag.write(cmd_ch, ns(row.time), &twist_to_msg(row.twist))?;
        last_twist = row.twist;
    }
    for p in plans {
        let msg = path_msg(
            &densify(&p.waypoints, map.resolution()),
            "map",
            Time::from_secs_f64(p.time),
        );
        bag.write(plan_ch, ns(p.time), &msg)?;
    }
    let end = episode
        .metrics
        .nav_time_s
        .max(episode.trace.last().map_or(0.0, |r| r.time));
    write_odom(&mut bag, end, episode.final_pose, last_twist)?;
    bag.finish()
}

/// A running node's recording: every message it takes or publishes, on its topic (as remapped),
/// logged at the node's clock when the node handles it (simulated time with `use_sim_time`, zero
/// before the first `/clock`), as `ros2 bag record` logs the time a message is received. A topic
/// is added to the bag with its first message, offered with the QoS given.
pub struct NodeRecorder {
    bag: BagWriter,
    /// (topic, type) -> channel id.
    channels: BTreeMap<(String, String), u16>,
}

impl NodeRecorder {
    /// Starts a bag in the new directory `dir` (an existing one is an error: never overwritten).
    pub fn create(dir: &Path) -> Result<Self, BagError> {
        Ok(Self {
            bag: BagWriter::create(dir)?,
            channels: BTreeMap::new(),
        })
    }

    /// Records `msg` on `topic` at `stamp`.
    pub fn write<M: RosMsg>(
        &mut self,
        topic: &str,
        qos: Qos,
        stamp: Time,
        msg: &M,
    ) -> Result<(), BagError> {
        let key = (topic.to_string(), M::type_name());
        let channel = match self.channels.get(&key) {
            Some(&c) => c,
            None => {
                let c = self.bag.add_topic::<M>(topic, qos)?;
                self.channels.insert(key, c);
                c
            }
        };
        self.bag.write(channel, stamp.nanos().max(0) as u64, msg)
    }

    /// Finishes the bag (the MCAP file's summary and `metadata.yaml`).
    pub fn finish(self) -> Result<BagSummary, BagError> {
        self.bag.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fusionnav::grid::OccupancyGrid;
    use fusionnav::nav::Method;
    use fusionnav::sim::run_episode;

    #[test]
    fn an_episode_bag_has_one_message_per_cycle_and_the_final_pose() {
        let map = OccupancyGrid::new(12, 6, 0.5).unwrap();
        let mut s = Scenario::new(map, Pose::new(0.75, 1.5, 0.0), (5.0, 1.5));
        s.robot.radius = 0.2;
        let e = run_episode(&s, Method::AStarDwa, None).unwrap();
        let dir = std::env::temp_dir().join(format!("fusionnav-record-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let sum = record_episode(&s, &e, &dir).unwrap();
        let count = |name: &str| sum.topics.iter().find(|t| t.name == name).unwrap().count;
        let n = e.trace.len() as u64;
        assert_eq!(n as usize, e.metrics.cycles);
        assert_eq!(count("/map"), 1);
        assert_eq!(count("/cmd_vel"), n);
        assert_eq!(count("/scan"), n);
        assert_eq!(count("/odom"), n + 1);
        assert_eq!(count("/tf"), n + 1);
        assert_eq!(count("/plan"), e.plans.len() as u64);
        assert_eq!(sum.end_ns, ns(e.metrics.nav_time_s));
        // The last /odom is the episode's final pose.
        let bytes = std::fs::read(dir.join(format!(
            "{}_0.mcap",
            dir.file_name().unwrap().to_string_lossy()
        )))
        .unwrap();
        let last = mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| m.unwrap())
            .filter(|m| m.channel.topic == "/odom")
            .last()
            .unwrap();
        let odom: nav_msgs::Odometry = crate::msg::from_cdr(&last.data).unwrap();
        assert_eq!(odom.pose.pose.position.x, e.final_pose.x);
        assert_eq!(odom.pose.pose.position.y, e.final_pose.y);
        // Never overwritten.
        assert!(matches!(
            record_episode(&s, &e, &dir),
            Err(BagError::Exists(_))
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_node_recording_adds_each_topic_once_and_keeps_the_stamps() {
        let dir = std::env::temp_dir().join(format!("fusionnav-noderec-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut rec = NodeRecorder::create(&dir).unwrap();
        let twist = twist_to_msg(Twist::new(0.5, 0.1));
        for i in 0..3 {
            let t = Time::from_secs_f64(1.0 + 0.1 * i as f64);
            rec.write("/cmd_vel", Topic::CmdVel.qos(), t, &twist)
                .unwrap();
        }
        let path = path_msg(&[(0.0, 0.0), (1.0, 0.0)], "map", Time::default());
        rec.write(
            "/robot/plan",
            Topic::Plan.qos(),
            Time::from_secs_f64(1.05),
            &path,
        )
        .unwrap();
        let sum = rec.finish().unwrap();
        assert_eq!(sum.message_count, 4);
        let names: Vec<_> = sum
            .topics
            .iter()
            .map(|t| (t.name.as_str(), t.count))
            .collect();
        assert_eq!(names, [("/cmd_vel", 3), ("/robot/plan", 1)]);
        assert_eq!((sum.start_ns, sum.end_ns), (1_000_000_000, 1_200_000_000));
        assert!(matches!(
            NodeRecorder::create(&dir),
            Err(BagError::Exists(_))
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
