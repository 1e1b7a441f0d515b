//! fusionnav on ROS 2: a navigation node, a map server and a simulated robot over DDS through
//! the pure-Rust `ros2-client` (RustDDS), with no ROS installation; and rosbag2 (MCAP)
//! recording of episodes.
//!
//! - [`msg`]: the ROS 2 Jazzy message types (serde, CDR), used on DDS and in bags.
//! - [`convert`]: `nav_msgs/OccupancyGrid`, poses, twists, paths, scans to and from
//!   fusionnav's models.
//! - [`params`]: `--ros-args` (`--params-file`, `-p name:=value`, `-r from:=to`).
//! - [`qos`]: the QoS of every topic.
//! - [`bag`]: the rosbag2 writer (also used by `fusionnav simulate --rosbag`).
//! - [`record`]: a simulated episode as a rosbag2 bag.
//! - `nodes` (feature `dds`, default): the three nodes of the `fusionnav-ros2` binary.

pub mod bag;
pub mod convert;
pub mod msg;
#[cfg(feature = "dds")]
pub mod nodes;
pub mod params;
pub mod qos;
pub mod record;
