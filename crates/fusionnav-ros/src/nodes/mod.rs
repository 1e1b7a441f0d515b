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

/// The points of a polyline with at most `spacing` metres between neighbours (every vertex
/// kept), as global planners publish dense paths.
///
/// ```
/// use fusionnav_ros::nodes::densify;
/// let d = densify(&[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0)], 1.0);
/// assert_eq!(d, vec![(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 1.0)]);
/// ```
pub fn densify(points: &[(f64, f64)], spacing: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let Some(&first) = points.first() else {
        return out;
    };
    out.push(first);
    let spacing = if spacing.is_finite() && spacing > 0.0 {
        spacing
    } else {
        f64::INFINITY
    };
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let n = if len.is_finite() {
            ((len / spacing).ceil() as usize).clamp(1, 1_000_000)
        } else {
            1
        };
        for k in 1..=n {
            let f = k as f64 / n as f64;
            out.push((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)));
        }
    }
    out
}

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
