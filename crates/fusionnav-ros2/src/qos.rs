//! The QoS of every topic the nodes use, in one table, as ROS 2 and Nav2 set them.
//!
//! | topic | type | reliability | durability | depth | as |
//! |---|---|---|---|---|---|
//! | `/map` | nav_msgs/OccupancyGrid | reliable | transient local | 1 | Nav2's map_server: a subscriber joining late still gets the map |
//! | `/global_costmap/costmap` | nav_msgs/OccupancyGrid | reliable | transient local | 1 | Nav2's costmap publisher |
//! | `/plan`, `/fusionnav/key_nodes` | nav_msgs/Path | reliable | transient local | 1 | the latest plan also reaches a late RViz2 (volatile readers match) |
//! | `/odom` | nav_msgs/Odometry | reliable | volatile | 10 | a robot base's odometry |
//! | `/scan` (published) | sensor_msgs/LaserScan | reliable | volatile | 5 | a driver's scan; matches reliable and best-effort readers |
//! | `/scan` (navigator's subscription) | sensor_msgs/LaserScan | best effort | volatile | 5 | rclcpp's `SensorDataQoS`, as Nav2's costmap subscribes |
//! | `/goal_pose` | geometry_msgs/PoseStamped | reliable | volatile | 10 | what RViz2's "2D Goal Pose" publishes |
//! | `/cmd_vel` | geometry_msgs/Twist | reliable | volatile | 10 | Nav2's controller server |
//! | `/tf` | tf2_msgs/TFMessage | reliable | volatile | 100 | tf2's `TransformBroadcaster` |
//! | `/clock` | rosgraph_msgs/Clock | best effort | volatile | 1 | rclcpp's `ClockQoS` |
//! | `/fusionnav_sim/collisions` | std_msgs/UInt32 | reliable | transient local | 1 | a latched counter |
//! | `/fusionnav_sim/obstacles` | visualization_msgs/MarkerArray | reliable | volatile | 10 | RViz2's marker display default |
//!
//! ```
//! use fusionnav_ros2::qos::{Durability, Reliability, Topic};
//! let q = Topic::Map.qos();
//! assert_eq!((q.reliability, q.durability, q.depth), (Reliability::Reliable, Durability::TransientLocal, 1));
//! assert_eq!(Topic::ScanIn.qos().reliability, Reliability::BestEffort);
//! assert_eq!(Topic::GoalPose.name(), "/goal_pose");
//! ```

/// Delivery.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reliability {
    /// Resent until acknowledged.
    Reliable,
    /// Sent once.
    BestEffort,
}

/// Whether a late reader gets what was sent before it joined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Durability {
    /// Only what is sent after the reader joined.
    Volatile,
    /// The writer keeps its last `depth` samples for late readers.
    TransientLocal,
}

/// A topic's QoS: keep-last history of `depth` samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Qos {
    /// Reliability.
    pub reliability: Reliability,
    /// Durability.
    pub durability: Durability,
    /// History depth (keep last).
    pub depth: u32,
}

impl Qos {
    const fn new(reliability: Reliability, durability: Durability, depth: u32) -> Self {
        Self {
            reliability,
            durability,
            depth,
        }
    }

    /// As rosbag2 writes `offered_qos_profiles` in metadata.yaml (one profile, YAML).
    pub fn rosbag2_yaml(&self) -> String {
        let reliability = match self.reliability {
            Reliability::Reliable => "reliable",
            Reliability::BestEffort => "best_effort",
        };
        let durability = match self.durability {
            Durability::Volatile => "volatile",
            Durability::TransientLocal => "transient_local",
        };
        format!(
            "- history: keep_last\n  depth: {}\n  reliability: {reliability}\n  durability: {durability}\n  deadline:\n    sec: 0\n    nsec: 0\n  lifespan:\n    sec: 0\n    nsec: 0\n  liveliness: automatic\n  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n  avoid_ros_namespace_conventions: false\n",
            self.depth
        )
    }

    /// The ros2-client profile.
    #[cfg(feature = "dds")]
    pub fn profile(&self) -> ros2_client::QosProfile {
        use ros2_client::qos;
        let p = ros2_client::QosProfile::subscription_default()
            .history(qos::History::KeepLast {
                depth: self.depth as usize,
            })
            .durability(match self.durability {
                Durability::Volatile => qos::Durability::Volatile,
                Durability::TransientLocal => qos::Durability::TransientLocal,
            });
        match self.reliability {
            Reliability::Reliable => p.reliability_reliable(qos::WhenFull::DEFAULT),
            Reliability::BestEffort => p.reliability_best_effort(),
        }
    }
}

/// The topics of the nodes (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Topic {
    /// `/map`.
    Map,
    /// `/global_costmap/costmap`.
    Costmap,
    /// `/plan`.
    Plan,
    /// `/fusionnav/key_nodes`.
    KeyNodes,
    /// `/odom`.
    Odom,
    /// `/scan` as a laser publishes it.
    ScanOut,
    /// `/scan` as the navigator subscribes (sensor data QoS).
    ScanIn,
    /// `/goal_pose`.
    GoalPose,
    /// `/cmd_vel`.
    CmdVel,
    /// `/tf`.
    Tf,
    /// `/clock`.
    Clock,
    /// `/fusionnav_sim/collisions`.
    Collisions,
    /// `/fusionnav_sim/obstacles`.
    Obstacles,
}

impl Topic {
    /// The topic's name (absolute).
    pub fn name(self) -> &'static str {
        match self {
            Topic::Map => "/map",
            Topic::Costmap => "/global_costmap/costmap",
            Topic::Plan => "/plan",
            Topic::KeyNodes => "/fusionnav/key_nodes",
            Topic::Odom => "/odom",
            Topic::ScanOut | Topic::ScanIn => "/scan",
            Topic::GoalPose => "/goal_pose",
            Topic::CmdVel => "/cmd_vel",
            Topic::Tf => "/tf",
            Topic::Clock => "/clock",
            Topic::Collisions => "/fusionnav_sim/collisions",
            Topic::Obstacles => "/fusionnav_sim/obstacles",
        }
    }

    /// The topic's QoS.
    pub fn qos(self) -> Qos {
        use Durability::*;
        use Reliability::*;
        match self {
            Topic::Map | Topic::Costmap | Topic::Plan | Topic::KeyNodes | Topic::Collisions => {
                Qos::new(Reliable, TransientLocal, 1)
            }
            Topic::Odom | Topic::GoalPose | Topic::CmdVel | Topic::Obstacles => {
                Qos::new(Reliable, Volatile, 10)
            }
            Topic::ScanOut => Qos::new(Reliable, Volatile, 5),
            Topic::ScanIn => Qos::new(BestEffort, Volatile, 5),
            Topic::Tf => Qos::new(Reliable, Volatile, 100),
            Topic::Clock => Qos::new(BestEffort, Volatile, 1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_topic_has_the_qos_of_its_ros_2_counterpart() {
        use Durability::*;
        use Reliability::*;
        let table = [
            (Topic::Map, Reliable, TransientLocal, 1),
            (Topic::Costmap, Reliable, TransientLocal, 1),
            (Topic::Plan, Reliable, TransientLocal, 1),
            (Topic::KeyNodes, Reliable, TransientLocal, 1),
            (Topic::Odom, Reliable, Volatile, 10),
            (Topic::ScanOut, Reliable, Volatile, 5),
            (Topic::ScanIn, BestEffort, Volatile, 5),
            (Topic::GoalPose, Reliable, Volatile, 10),
            (Topic::CmdVel, Reliable, Volatile, 10),
            (Topic::Tf, Reliable, Volatile, 100),
            (Topic::Clock, BestEffort, Volatile, 1),
            (Topic::Collisions, Reliable, TransientLocal, 1),
            (Topic::Obstacles, Reliable, Volatile, 10),
        ];
        for (t, r, d, depth) in table {
            assert_eq!(t.qos(), Qos::new(r, d, depth), "{}", t.name());
            assert!(t.name().starts_with('/'));
        }
        // A best-effort reader matches the reliable scan writer (DDS request/offer rules):
        // the writer offers at least what the reader asks.
        assert_eq!(Topic::ScanOut.name(), Topic::ScanIn.name());
        let yaml = Topic::Map.qos().rosbag2_yaml();
        assert!(yaml.contains("durability: transient_local") && yaml.contains("depth: 1"));
        assert!(Topic::Clock
            .qos()
            .rosbag2_yaml()
            .contains("reliability: best_effort"));
    }

    #[cfg(feature = "dds")]
    #[test]
    fn profiles_carry_the_table() {
        use ros2_client::qos;
        let p = Topic::Map.qos().profile();
        assert_eq!(p.durability, qos::Durability::TransientLocal);
        assert_eq!(p.history, qos::History::KeepLast { depth: 1 });
        assert!(matches!(p.reliability, qos::Reliability::Reliable { .. }));
        let s = Topic::ScanIn.qos().profile();
        assert_eq!(s.reliability, qos::Reliability::BestEffort);
        assert_eq!(
            Topic::Tf.qos().profile().history,
            qos::History::KeepLast { depth: 100 }
        );
    }
}
