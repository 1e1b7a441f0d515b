//! Conversions between fusionnav's models and ROS messages.
//!
//! The logic is the library's ([`fusionnav::node::map_msg`], shared with the ROS 2 node: the
//! `nav_msgs/OccupancyGrid` conventions, its checks, the planar quaternion, the path's poses);
//! here the values only move into and out of the ROS 1 types.
//!
//! ```
//! use fusionnav::grid::{Cell, CellState, OccupancyGrid, Origin};
//! use fusionnav_ros::convert::{grid_to_msg, msg_to_grid};
//! let mut grid = OccupancyGrid::new(3, 2, 0.5)
//!     .unwrap()
//!     .with_origin(Origin { x: -1.0, y: 2.0, yaw: 0.0 });
//! grid.set(Cell::new(1, 0), CellState::Occupied);
//! grid.set(Cell::new(2, 1), CellState::Unknown);
//! let msg = grid_to_msg(&grid, "map", rosrust::Time::new());
//! assert_eq!(msg.data, vec![0, 100, 0, 0, 0, -1]); // bottom row first
//! assert_eq!((msg.info.width, msg.info.height, msg.info.resolution), (3, 2, 0.5));
//! assert_eq!(msg_to_grid(&msg).unwrap(), grid);
//! ```

use crate::msg::{geometry_msgs, nav_msgs, std_msgs};
use fusionnav::grid::{Costmap, OccupancyGrid};
use fusionnav::io::ros::RosOccupancy;
use fusionnav::local::{Pose, Twist};
use fusionnav::node::map_msg::{self, MapInfo};
use rosrust::Time;

pub use fusionnav::node::map_msg::{
    grid_data, occupancy_value, resolution_from_f32, MapMsgError as ConvertError,
};

/// The quaternion of a rotation by `yaw` radians about z.
pub fn yaw_to_quaternion(yaw: f64) -> geometry_msgs::Quaternion {
    let [x, y, z, w] = map_msg::yaw_to_quaternion(yaw);
    geometry_msgs::Quaternion { x, y, z, w }
}

/// The yaw of a quaternion ([`map_msg::quaternion_to_yaw`]).
pub fn quaternion_to_yaw(q: &geometry_msgs::Quaternion) -> f64 {
    map_msg::quaternion_to_yaw([q.x, q.y, q.z, q.w])
}

/// A planar pose as a `geometry_msgs/Pose` (z = 0).
pub fn pose_to_msg(x: f64, y: f64, yaw: f64) -> geometry_msgs::Pose {
    geometry_msgs::Pose {
        position: geometry_msgs::Point { x, y, z: 0.0 },
        orientation: yaw_to_quaternion(yaw),
    }
}

/// The planar pose (x, y, yaw) of a `geometry_msgs/Pose`.
pub fn pose_from_msg(p: &geometry_msgs::Pose) -> Pose {
    let yaw = quaternion_to_yaw(&p.orientation);
    Pose::new(p.position.x, p.position.y, yaw)
}

/// A header in `frame_id` at `stamp`.
pub fn header(frame_id: &str, stamp: Time) -> std_msgs::Header {
    std_msgs::Header {
        seq: 0,
        stamp,
        frame_id: frame_id.to_string(),
    }
}

/// A `nav_msgs/OccupancyGrid` of `info` and `data` (`info.map_load_time` = `stamp`).
pub fn map_msg(
    info: MapInfo,
    data: Vec<i8>,
    frame_id: &str,
    stamp: Time,
) -> nav_msgs::OccupancyGrid {
    let o = info.origin;
    nav_msgs::OccupancyGrid {
        header: header(frame_id, stamp),
        info: nav_msgs::MapMetaData {
            map_load_time: stamp,
            resolution: info.resolution as f32,
            width: info.width,
            height: info.height,
            origin: pose_to_msg(o.x, o.y, o.yaw),
        },
        data,
    }
}

/// A `nav_msgs/OccupancyGrid` of ROS occupancy values (as a map server publishes them).
pub fn occupancy_to_msg(
    occ: &RosOccupancy,
    frame_id: &str,
    stamp: Time,
) -> nav_msgs::OccupancyGrid {
    map_msg(
        MapInfo::of_occupancy(occ),
        occ.data.clone(),
        frame_id,
        stamp,
    )
}

/// A `nav_msgs/OccupancyGrid` of a grid (free 0, occupied 100, unknown -1).
pub fn grid_to_msg(grid: &OccupancyGrid, frame_id: &str, stamp: Time) -> nav_msgs::OccupancyGrid {
    map_msg(MapInfo::of_grid(grid), grid_data(grid), frame_id, stamp)
}

/// A costmap as `nav_msgs/OccupancyGrid`, as Nav2 publishes `global_costmap/costmap`
/// ([`map_msg::costmap_data`]), in the frame and at the origin of `grid`, its map.
pub fn costmap_to_msg(
    costmap: &Costmap,
    grid: &OccupancyGrid,
    frame_id: &str,
    stamp: Time,
) -> nav_msgs::OccupancyGrid {
    let data = map_msg::costmap_data(costmap);
    map_msg(MapInfo::of_costmap(costmap, grid), data, frame_id, stamp)
}

/// The ROS occupancy values of a message, checked ([`map_msg::occupancy_from_msg`]).
pub fn msg_to_occupancy(msg: &nav_msgs::OccupancyGrid) -> Result<RosOccupancy, ConvertError> {
    let (w, h, res) = (msg.info.width, msg.info.height, msg.info.resolution);
    map_msg::occupancy_from_msg(w, h, res, pose_from_msg(&msg.info.origin), &msg.data)
}

/// The grid of a message: 0 free, 100 occupied, anything else unknown.
pub fn msg_to_grid(msg: &nav_msgs::OccupancyGrid) -> Result<OccupancyGrid, ConvertError> {
    Ok(msg_to_occupancy(msg)?.to_grid()?)
}

/// A `geometry_msgs/Twist` of a planar twist (linear x, angular z).
pub fn twist_to_msg(t: Twist) -> geometry_msgs::Twist {
    let v = |x, z| geometry_msgs::Vector3 { x, y: 0.0, z };
    geometry_msgs::Twist {
        linear: v(t.v, 0.0),
        angular: v(0.0, t.omega),
    }
}

/// The planar twist of a `geometry_msgs/Twist` (linear x, angular z; the rest is ignored).
pub fn twist_from_msg(t: &geometry_msgs::Twist) -> Twist {
    Twist::new(t.linear.x, t.angular.z)
}

/// A `nav_msgs/Path` through `points` (world metres), each pose facing the next point
/// ([`map_msg::path_poses`]).
pub fn path_msg(points: &[(f64, f64)], frame_id: &str, stamp: Time) -> nav_msgs::Path {
    let h = header(frame_id, stamp);
    let poses = map_msg::path_poses(points)
        .into_iter()
        .map(|p| geometry_msgs::PoseStamped {
            header: h.clone(),
            pose: pose_to_msg(p.x, p.y, p.theta),
        })
        .collect();
    nav_msgs::Path { header: h, poses }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ROS 1 message layer only (the checks and conventions are tested in the library).
    #[test]
    fn ros1_messages_carry_the_library_values() {
        let yaml = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../fusionnav/tests/data/ros/depot.yaml"
        );
        let occ = fusionnav::io::ros::read_occupancy(std::path::Path::new(yaml)).unwrap();
        let msg = occupancy_to_msg(&occ, "map", Time::from_seconds(7));
        assert_eq!(msg.info.map_load_time, Time::from_seconds(7));
        assert_eq!((msg.info.width, msg.info.height), (occ.width, occ.height));
        let back = msg_to_occupancy(&msg).unwrap();
        assert_eq!(back.meta.origin, occ.meta.origin);
        assert_eq!(back.data, occ.data);
        let mut bad = msg;
        bad.data[3] = -7;
        assert!(matches!(
            msg_to_grid(&bad),
            Err(ConvertError::BadValue { index: 3, .. })
        ));
        let p = path_msg(&[(1.0, 1.0), (0.0, 1.0)], "odom", Time::new());
        let yaw = quaternion_to_yaw(&p.poses[1].pose.orientation);
        assert!((yaw - std::f64::consts::PI).abs() < 1e-12 && p.header.frame_id == "odom");
        let t = twist_to_msg(Twist::new(-0.1, 0.3));
        assert_eq!((t.linear.x, t.angular.z, t.linear.y), (-0.1, 0.3, 0.0));
    }
}
