//! The three ROS nodes of the `fusionnav-ros` binary, and what they share.
//!
//! Each node is one process (rosrust keeps one node per process). Topic names are relative, so
//! they resolve in the node's namespace (`/map` with none) and can be remapped with the usual
//! `from:=to` arguments; private parameters are `_name:=value` arguments or set beforehand with
//! `rosparam`.

pub mod map_server;
pub mod navigate;
pub mod sim_robot;

use crate::convert::{header, pose_to_msg};
use crate::msg::{geometry_msgs, nav_msgs};
use fusionnav::local::Twist;

/// A `geometry_msgs/Twist` of a planar twist (linear x, angular z).
pub fn twist_to_msg(t: Twist) -> geometry_msgs::Twist {
    geometry_msgs::Twist {
        linear: geometry_msgs::Vector3 {
            x: t.v,
            y: 0.0,
            z: 0.0,
        },
        angular: geometry_msgs::Vector3 {
            x: 0.0,
            y: 0.0,
            z: t.omega,
        },
    }
}

/// The planar twist of a `geometry_msgs/Twist` (linear x, angular z; the rest is ignored).
pub fn twist_from_msg(t: &geometry_msgs::Twist) -> Twist {
    Twist::new(t.linear.x, t.angular.z)
}

/// A `nav_msgs/Path` through `points` (world metres), each pose facing the next point (the
/// last facing like the one before it).
pub fn path_msg(points: &[(f64, f64)], frame_id: &str, stamp: rosrust::Time) -> nav_msgs::Path {
    let h = header(frame_id, stamp);
    let mut yaw = 0.0;
    let poses = points
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| {
            if let Some(&(nx, ny)) = points.get(i + 1) {
                if (nx, ny) != (x, y) {
                    yaw = (ny - y).atan2(nx - x);
                }
            }
            geometry_msgs::PoseStamped {
                header: h.clone(),
                pose: pose_to_msg(x, y, yaw),
            }
        })
        .collect();
    nav_msgs::Path { header: h, poses }
}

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
