//! The navigation node's parameters: the library's node parameter table
//! ([`fusionnav::node`], shared with the ROS 2 node), under the node's private namespace.
//!
//! On the parameter server a table is a namespace: `~dwa/max_speed`, `~navigator/d_th`,
//! `~improved/inflation_radius_m`, `~robot/radius`; the names, units and defaults are those of
//! the scenario TOML (the table is in [`fusionnav::node`]). Unknown names are rejected with
//! their name, like unknown TOML keys.
//!
//! ```
//! use fusionnav_ros::params::NavParams;
//! let p = NavParams::from_toml_str("method = \"astar-dwa\"\n[dwa]\nmax_speed = 1\n").unwrap();
//! assert_eq!((p.method.as_str(), p.dwa.max_speed), ("astar-dwa", 1.0));
//! ```

pub use fusionnav::node::{merge, NavParams, ParamError};
