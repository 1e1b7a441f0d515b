//! fusionnav on ROS 1: a navigation node, a map server and a simulated robot, talking to a
//! real ROS master through the pure-Rust `rosrust` client, with no ROS build system.
//!
//! - [`convert`]: `nav_msgs/OccupancyGrid` and poses to and from fusionnav's models.
//! - [`params`]: the navigation node's parameters (the fusionnav TOML settings).
//! - [`scan`]: laser ray casting in a simulated world; marking and clearing from scans.
//! - [`nodes`]: the three nodes of the `fusionnav-ros` binary.
//! - [`msg`]: the generated ROS message types.

pub mod convert;
pub mod msg;
pub mod nodes;
pub mod params;
pub mod scan;
