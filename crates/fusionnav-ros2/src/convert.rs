//! Conversions between fusionnav's models and ROS 2 messages (the same conventions as the ROS 1
//! node's, on the Jazzy types of [`crate::msg`]).
//!
//! The logic is the library's ([`fusionnav::node::map_msg`], shared with the ROS 1 node: the
//! `nav_msgs/OccupancyGrid` conventions, its checks, the planar quaternion, the path's poses);
//! here the values only move into and out of the Jazzy types.
//!
//! ```
//! use fusionnav::grid::{Cell, CellState, OccupancyGrid, Origin};
//! use fusionnav_ros2::convert::{grid_to_msg, msg_to_grid};
//! use fusionnav_ros2::msg::builtin_interfaces::Time;
//! let mut grid = OccupancyGrid::new(3, 2, 0.5)
//!     .unwrap()
//!     .with_origin(Origin { x: -1.0, y: 2.0, yaw: 0.0 });
//! grid.set(Cell::new(1, 0), CellState::Occupied);
//! grid.set(Cell::new(2, 1), CellState::Unknown);
//! let msg = grid_to_msg(&grid, "map", Time::default());
//! assert_eq!(msg.data, vec![0, 100, 0, 0, 0, -1]); // bottom row first
//! assert_eq!((msg.info.width, msg.info.height, msg.info.resolution), (3, 2, 0.5));
//! assert_eq!(msg_to_grid(&msg).unwrap(), grid);
//! ```

use crate::msg::builtin_interfaces::Time;
use crate::msg::{geometry_msgs, nav_msgs, std_msgs};
use fusionnav::grid::{Costmap, OccupancyGrid};
use fusionnav::io::ros::RosOccupancy;
use fusionnav::local::{Pose, Twist};
use fusionnav::node::map_msg::{self, MapInfo};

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
    Pose::new(
        p.position.x,
        p.position.y,
        quaternion_to_yaw(&p.orientation),
    )
}

/// A header in `frame_id` at `stamp`.
pub fn header(frame_id: &str, stamp: Time) -> std_msgs::Header {
    std_msgs::Header {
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
    let info = MapInfo::of_costmap(costmap, grid);
    map_msg(info, map_msg::costmap_data(costmap), frame_id, stamp)
}

/// The ROS occupancy values of a message, checked ([`map_msg::occupancy_from_msg`]).
pub fn msg_to_occupancy(msg: &nav_msgs::OccupancyGrid) -> Result<RosOccupancy, ConvertError> {
    let i = &msg.info;
    let origin = pose_from_msg(&i.origin);
    map_msg::occupancy_from_msg(i.width, i.height, i.resolution, origin, &msg.data)
}

/// The grid of a message: 0 free, 100 occupied, anything else unknown.
pub fn msg_to_grid(msg: &nav_msgs::OccupancyGrid) -> Result<OccupancyGrid, ConvertError> {
    Ok(msg_to_occupancy(msg)?.to_grid()?)
}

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

/// A `tf2_msgs/TFMessage` of one planar transform `parent -> child` at (x, y, yaw).
pub fn tf_msg(
    parent: &str,
    child: &str,
    pose: Pose,
    stamp: Time,
) -> crate::msg::tf2_msgs::TFMessage {
    crate::msg::tf2_msgs::TFMessage {
        transforms: vec![geometry_msgs::TransformStamped {
            header: header(parent, stamp),
            child_frame_id: child.to_string(),
            transform: geometry_msgs::Transform {
                translation: geometry_msgs::Vector3 {
                    x: pose.x,
                    y: pose.y,
                    z: 0.0,
                },
                rotation: yaw_to_quaternion(pose.theta),
            },
        }],
    }
}

/// An `nav_msgs/Odometry` of a planar pose and twist (zero covariances).
pub fn odom_msg(
    frame: &str,
    child: &str,
    pose: Pose,
    twist: Twist,
    stamp: Time,
) -> nav_msgs::Odometry {
    nav_msgs::Odometry {
        header: header(frame, stamp),
        child_frame_id: child.to_string(),
        pose: geometry_msgs::PoseWithCovariance {
            pose: pose_to_msg(pose.x, pose.y, pose.theta),
            covariance: Default::default(),
        },
        twist: geometry_msgs::TwistWithCovariance {
            twist: twist_to_msg(twist),
            covariance: Default::default(),
        },
    }
}

/// A `sensor_msgs/LaserScan` of ranges cast with `geometry` (frame `frame`, `scan_time` s
/// between scans).
pub fn scan_msg(
    geometry: &fusionnav::sim::scan::ScanGeometry,
    ranges: Vec<f32>,
    frame: &str,
    scan_time: f64,
    stamp: Time,
) -> crate::msg::sensor_msgs::LaserScan {
    crate::msg::sensor_msgs::LaserScan {
        header: header(frame, stamp),
        angle_min: geometry.angle_min as f32,
        angle_max: geometry.angle(geometry.beams.saturating_sub(1)) as f32,
        angle_increment: geometry.angle_increment as f32,
        time_increment: 0.0,
        scan_time: scan_time as f32,
        range_min: geometry.range_min as f32,
        range_max: geometry.range_max as f32,
        ranges,
        intensities: Vec::new(),
    }
}

/// The scan geometry of a `sensor_msgs/LaserScan`.
pub fn scan_geometry(
    msg: &crate::msg::sensor_msgs::LaserScan,
) -> fusionnav::sim::scan::ScanGeometry {
    fusionnav::sim::scan::ScanGeometry {
        angle_min: msg.angle_min as f64,
        angle_increment: msg.angle_increment as f64,
        beams: msg.ranges.len(),
        range_min: msg.range_min as f64,
        range_max: msg.range_max as f64,
    }
}

/// The moving obstacles at time `t` as a `visualization_msgs/MarkerArray` of cylinders 0.2 m
/// high (namespace `moving_obstacles`, id = the obstacle's index), as RViz2 and Foxglove draw
/// them.
pub fn obstacles_msg(
    world: &fusionnav::sim::World,
    t: f64,
    frame: &str,
    stamp: Time,
) -> crate::msg::visualization_msgs::MarkerArray {
    use crate::msg::visualization_msgs::Marker;
    let markers = world
        .moving()
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let c = o.circle_at(t);
            Marker {
                header: header(frame, stamp),
                ns: "moving_obstacles".into(),
                id: i as i32,
                kind: Marker::CYLINDER,
                action: Marker::ADD,
                pose: pose_to_msg(c.x, c.y, 0.0),
                scale: geometry_msgs::Vector3 {
                    x: 2.0 * c.radius,
                    y: 2.0 * c.radius,
                    z: 0.2,
                },
                color: crate::msg::std_msgs::ColorRGBA {
                    r: 0.9,
                    g: 0.3,
                    b: 0.1,
                    a: 0.8,
                },
                ..Default::default()
            }
        })
        .collect();
    crate::msg::visualization_msgs::MarkerArray { markers }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fusionnav::grid::{CellState, CostmapConfig, Origin};
    use fusionnav::io::ros::read_occupancy;

    /// The message layer only: the checks and the map conventions are tested in the library.
    #[test]
    fn jazzy_messages_carry_the_library_values() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../fusionnav/tests/data/ros/testmap.yaml");
        let occ = read_occupancy(&path).unwrap();
        let msg = occupancy_to_msg(&occ, "map", Time { sec: 7, nanosec: 0 });
        assert_eq!(
            (msg.header.frame_id.as_str(), msg.info.map_load_time.sec),
            ("map", 7)
        );
        assert_eq!(msg.data, occ.data);
        assert!((quaternion_to_yaw(&msg.info.origin.orientation) - 1.0).abs() < 1e-12);
        let back = msg_to_occupancy(&msg).unwrap();
        assert_eq!(
            (back.data, back.meta.resolution),
            (occ.data.clone(), occ.meta.resolution)
        );
        assert_eq!(
            msg_to_grid(&msg).unwrap().states(),
            occ.to_grid().unwrap().states()
        );
        let mut bad = msg.clone();
        bad.data.pop();
        assert!(matches!(
            msg_to_grid(&bad),
            Err(ConvertError::DataLength { .. })
        ));

        let mut grid = OccupancyGrid::new(9, 5, 0.25).unwrap().with_origin(Origin {
            x: 1.0,
            y: -2.0,
            yaw: 0.0,
        });
        grid.set(fusionnav::grid::Cell::new(4, 2), CellState::Occupied);
        let cfg = CostmapConfig {
            enabled: Some(true),
            ..Default::default()
        };
        let costmap = Costmap::new(&grid, cfg.resolve(0.3, &grid).unwrap());
        let c = costmap_to_msg(&costmap, &grid, "map", Time::default());
        assert_eq!(
            (c.info.width, c.info.origin.position.y, c.data[2 * 9 + 4]),
            (9, -2.0, 100)
        );

        let p = path_msg(&[(0.0, 0.0), (0.0, 1.0)], "map", Time::default());
        assert_eq!(p.poses.len(), 2);
        assert!(
            (quaternion_to_yaw(&p.poses[1].pose.orientation) - std::f64::consts::FRAC_PI_2).abs()
                < 1e-12
        );
        assert_eq!(
            twist_from_msg(&twist_to_msg(Twist::new(0.5, -0.2))),
            Twist::new(0.5, -0.2)
        );
    }
}
