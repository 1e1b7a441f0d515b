//! The three ROS nodes of the `fusionnav-ros` binary, and what they share.
//!
//! Each node is one process (rosrust keeps one node per process). Topic names are relative, so
//! they resolve in the node's namespace (`/map` with none) and can be remapped with the usual
//! `from:=to` arguments; private parameters are `_name:=value` arguments or set beforehand with
//! `rosparam`.

pub mod map_server;
pub mod navigate;
pub mod sim_robot;

pub use crate::convert::{path_msg, twist_from_msg, twist_to_msg};

/// The points of a polyline with at most `spacing` metres between neighbours (see
/// [`fusionnav::node::densify`]).
pub use fusionnav::node::densify;

/// Starts the node, turning rosrust's error into an `anyhow` one that names the master.
pub fn init(name: &str) -> anyhow::Result<()> {
    rosrust::try_init(name).map_err(|e| {
        anyhow::anyhow!(
            "cannot start ROS node `{name}` (is a master running at ROS_MASTER_URI={}?): {e}",
            std::env::var("ROS_MASTER_URI").unwrap_or_else(|_| "http://localhost:11311/".into())
        )
    })
}

/// Seconds of a ROS time.
pub fn seconds(t: rosrust::Time) -> f64 {
    t.sec as f64 + t.nsec as f64 * 1e-9
}
