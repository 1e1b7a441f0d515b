//! Conversions between fusionnav's models and ROS 2 messages (the same conventions as the ROS 1
//! node's, on the Jazzy types of [`crate::msg`]).
//!
//! **`nav_msgs/OccupancyGrid`** follows the ROS conventions exactly: `data` is row-major
//! starting with the cell at the map origin (the bottom-left cell, row 0 at the bottom, y up),
//! index `y * width + x`; `-1` is unknown, `0..=100` the occupancy in percent;
//! `info.resolution` is metres per cell and `info.origin` the pose of the corner of cell (0, 0)
//! in the map frame (only the yaw of its orientation is used: maps are planar). That is also
//! [`OccupancyGrid`]'s internal convention, so no row is flipped here; the flip of image-based
//! formats happens in `fusionnav::io`.
//!
//! Reading a message, `0` is free, `100` occupied and everything else unknown (the reading of
//! [`RosOccupancy::to_grid`]); writing a grid, free is `0`, occupied `100`, unknown `-1`.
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
use fusionnav::grid::{CellState, Costmap, OccupancyGrid, Origin};
use fusionnav::io::ros::{RosMapMeta, RosMode, RosOccupancy};
use fusionnav::local::{Pose, Twist};
use std::path::PathBuf;

/// Why a `nav_msgs/OccupancyGrid` could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConvertError {
    /// `data` does not hold `width * height` values.
    #[error("map data has {got} values, expected width {width} x height {height} = {expected}")]
    DataLength {
        /// `info.width`.
        width: u32,
        /// `info.height`.
        height: u32,
        /// `width * height`.
        expected: usize,
        /// `data.len()`.
        got: usize,
    },
    /// A value outside `-1..=100`.
    #[error("map value {value} at cell ({x}, {y}) (data index {index}) is outside -1..=100")]
    BadValue {
        /// The value.
        value: i8,
        /// Its index in `data`.
        index: usize,
        /// Its column.
        x: u32,
        /// Its row (from the bottom).
        y: u32,
    },
    /// The size or resolution cannot make a grid.
    #[error("map info: {0}")]
    Grid(#[from] fusionnav::grid::GridError),
    /// The origin is not finite.
    #[error("map origin ({x}, {y}, yaw {yaw}) is not finite")]
    BadOrigin {
        /// Origin x, m.
        x: f64,
        /// Origin y, m.
        y: f64,
        /// Origin yaw, rad.
        yaw: f64,
    },
}

/// The ROS occupancy value of a cell state: free 0, occupied 100, unknown -1.
pub fn occupancy_value(state: CellState) -> i8 {
    match state {
        CellState::Free => 0,
        CellState::Occupied => 100,
        CellState::Unknown => -1,
    }
}

/// The `data` array of a grid: row-major from the bottom-left cell (see the module docs).
pub fn grid_data(grid: &OccupancyGrid) -> Vec<i8> {
    grid.states().iter().map(|&s| occupancy_value(s)).collect()
}

/// The quaternion of a rotation by `yaw` radians about z.
pub fn yaw_to_quaternion(yaw: f64) -> geometry_msgs::Quaternion {
    let (s, c) = (0.5 * yaw).sin_cos();
    geometry_msgs::Quaternion {
        x: 0.0,
        y: 0.0,
        z: s,
        w: c,
    }
}

/// The yaw (rotation about z, radians in `-pi..=pi`) of a quaternion; an all-zero quaternion (an
/// uninitialised message) is the identity.
pub fn quaternion_to_yaw(q: &geometry_msgs::Quaternion) -> f64 {
    let siny = 2.0 * (q.w * q.z + q.x * q.y);
    let cosy = 1.0 - 2.0 * (q.y * q.y + q.z * q.z);
    if siny == 0.0 && q.w == 0.0 && q.z == 0.0 && q.x == 0.0 && q.y == 0.0 {
        return 0.0;
    }
    siny.atan2(cosy)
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

/// The `f64` a message's `f32` resolution stands for: the shortest decimal that rounds to it
/// (`0.05f32` is read as `0.05`, not `0.05000000074505806`), so that world coordinates of a
/// map that went through a message match those of the file it came from.
pub fn resolution_from_f32(r: f32) -> f64 {
    r.to_string().parse().unwrap_or(r as f64)
}

/// A header in `frame_id` at `stamp`.
pub fn header(frame_id: &str, stamp: Time) -> std_msgs::Header {
    std_msgs::Header {
        stamp,
        frame_id: frame_id.to_string(),
    }
}

/// The map metadata of a `width` x `height` map (`nav_msgs/MapMetaData`).
pub fn map_meta(
    width: u32,
    height: u32,
    resolution: f64,
    origin: Origin,
    load_time: Time,
) -> nav_msgs::MapMetaData {
    nav_msgs::MapMetaData {
        map_load_time: load_time,
        resolution: resolution as f32,
        width,
        height,
        origin: pose_to_msg(origin.x, origin.y, origin.yaw),
    }
}

/// A `nav_msgs/OccupancyGrid` of ROS occupancy values (as a map server publishes them).
pub fn occupancy_to_msg(
    occ: &RosOccupancy,
    frame_id: &str,
    stamp: Time,
) -> nav_msgs::OccupancyGrid {
    nav_msgs::OccupancyGrid {
        header: header(frame_id, stamp),
        info: map_meta(
            occ.width,
            occ.height,
            occ.meta.resolution,
            occ.meta.grid_origin(),
            stamp,
        ),
        data: occ.data.clone(),
    }
}

/// A `nav_msgs/OccupancyGrid` of a grid (free 0, occupied 100, unknown -1).
pub fn grid_to_msg(grid: &OccupancyGrid, frame_id: &str, stamp: Time) -> nav_msgs::OccupancyGrid {
    nav_msgs::OccupancyGrid {
        header: header(frame_id, stamp),
        info: map_meta(
            grid.width(),
            grid.height(),
            grid.resolution(),
            grid.origin(),
            stamp,
        ),
        data: grid_data(grid),
    }
}

/// A costmap as `nav_msgs/OccupancyGrid`, as Nav2 publishes `global_costmap/costmap`: each cost
/// through Nav2's translation ([`Costmap::occupancy_value`]: 0 -> 0, 1..=252 -> 1..=98,
/// 253 -> 99, 254 -> 100, 255 -> -1), in the frame and at the origin of `grid`, its map.
pub fn costmap_to_msg(
    costmap: &Costmap,
    grid: &OccupancyGrid,
    frame_id: &str,
    stamp: Time,
) -> nav_msgs::OccupancyGrid {
    nav_msgs::OccupancyGrid {
        header: header(frame_id, stamp),
        info: map_meta(
            costmap.width(),
            costmap.height(),
            costmap.resolution(),
            grid.origin(),
            stamp,
        ),
        data: costmap
            .costs()
            .iter()
            .map(|&c| Costmap::occupancy_value(c))
            .collect(),
    }
}

/// The ROS occupancy values of a message, checked: `width * height` values in `-1..=100`, a
/// usable resolution and a finite origin. Thresholds and mode take map_server's defaults (they
/// only matter for images).
pub fn msg_to_occupancy(msg: &nav_msgs::OccupancyGrid) -> Result<RosOccupancy, ConvertError> {
    let (width, height) = (msg.info.width, msg.info.height);
    let expected = width as usize * height as usize;
    if msg.data.len() != expected {
        return Err(ConvertError::DataLength {
            width,
            height,
            expected,
            got: msg.data.len(),
        });
    }
    if let Some((index, &value)) = msg
        .data
        .iter()
        .enumerate()
        .find(|(_, &v)| !(-1..=100).contains(&v))
    {
        let w = width.max(1) as usize;
        return Err(ConvertError::BadValue {
            value,
            index,
            x: (index % w) as u32,
            y: (index / w) as u32,
        });
    }
    let origin = pose_from_msg(&msg.info.origin);
    if !(origin.x.is_finite() && origin.y.is_finite() && origin.theta.is_finite()) {
        return Err(ConvertError::BadOrigin {
            x: origin.x,
            y: origin.y,
            yaw: origin.theta,
        });
    }
    Ok(RosOccupancy {
        meta: RosMapMeta {
            image: PathBuf::new(),
            resolution: resolution_from_f32(msg.info.resolution),
            origin: [origin.x, origin.y, origin.theta],
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            negate: false,
            mode: RosMode::Trinary,
        },
        width,
        height,
        data: msg.data.clone(),
    })
}

/// The grid of a message: 0 free, 100 occupied, anything else unknown (see the module docs).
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
    use fusionnav::grid::Cell;
    use fusionnav::io::ros::read_occupancy;
    use std::path::Path;

    fn data_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../fusionnav/tests/data/ros")
    }

    const MAPS: [&str; 4] = [
        "TenByTen.yaml",
        "depot.yaml",
        "tb3_sandbox.yaml",
        "testmap.yaml",
    ];

    #[test]
    fn maps_from_files_round_trip_through_messages() {
        for name in MAPS {
            let occ = read_occupancy(&data_dir().join(name)).unwrap();
            let msg = occupancy_to_msg(&occ, "map", Time { sec: 7, nanosec: 0 });
            assert_eq!(msg.header.frame_id, "map");
            assert_eq!(msg.info.map_load_time, Time { sec: 7, nanosec: 0 });
            assert_eq!((msg.info.width, msg.info.height), (occ.width, occ.height));
            assert_eq!(msg.data, occ.data, "{name}");
            let back = msg_to_occupancy(&msg).unwrap();
            assert_eq!(back.data, occ.data, "{name}");
            assert_eq!(back.meta.resolution, occ.meta.resolution, "{name}");
            for (a, b) in back.meta.origin.iter().zip(occ.meta.origin) {
                assert!((a - b).abs() < 1e-12, "{name}: origin {a} vs {b}");
            }
            let grid = occ.to_grid().unwrap();
            let from_msg = msg_to_grid(&msg).unwrap();
            assert_eq!(from_msg.states(), grid.states(), "{name}");
            // And back to a message from the grid: the same values where they are trinary.
            let again = grid_to_msg(&from_msg, "map", Time::default());
            for (i, (&a, &b)) in again.data.iter().zip(&occ.data).enumerate() {
                let expect = if b == 0 || b == 100 { b } else { -1 };
                assert_eq!(a, expect, "{name} index {i}");
            }
        }
    }

    #[test]
    fn data_starts_at_the_origin_cell_and_world_positions_match() {
        // testmap.yaml: resolution 0.1, origin [2.0, 3.0, 1.0] (rotated), a PNG.
        let path = data_dir().join("testmap.yaml");
        let occ = read_occupancy(&path).unwrap();
        let grid = fusionnav::io::ros::read_map(&path).unwrap();
        let msg = occupancy_to_msg(&occ, "map", Time::default());
        let from_msg = msg_to_grid(&msg).unwrap();
        let w = msg.info.width as usize;
        for (i, &v) in msg.data.iter().enumerate() {
            let cell = Cell::new((i % w) as u32, (i / w) as u32);
            let expect = occupancy_value(grid.state(cell));
            if v == 0 || v == 100 {
                assert_eq!(v, expect, "cell {cell:?}");
            } else {
                assert_eq!(expect, -1, "cell {cell:?}");
            }
            let (a, b) = (grid.cell_center(cell), from_msg.cell_center(cell));
            assert!((a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
        }
        // The origin cell's centre is half a cell from the origin along the rotated axes.
        let (cx, cy) = from_msg.cell_center(Cell::new(0, 0));
        let (s, c) = 1.0f64.sin_cos();
        assert!((cx - (2.0 + 0.05 * c - 0.05 * s)).abs() < 1e-9);
        assert!((cy - (3.0 + 0.05 * s + 0.05 * c)).abs() < 1e-9);
        assert!((quaternion_to_yaw(&msg.info.origin.orientation) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_top_image_row_is_the_last_data_row() {
        // TenByTen.pgm, read independently: the first pixel row is the top of the map.
        let path = data_dir().join("TenByTen.yaml");
        let occ = read_occupancy(&path).unwrap();
        let bytes = std::fs::read(data_dir().join("TenByTen.pgm")).unwrap();
        let img = fusionnav::io::MapImage::decode(&bytes, Path::new("TenByTen.pgm")).unwrap();
        let meta = &occ.meta;
        let msg = occupancy_to_msg(&occ, "map", Time::default());
        let (w, h) = (msg.info.width as usize, msg.info.height as usize);
        for row in 0..h {
            for x in 0..w {
                let pixel = row * w + x;
                let value = fusionnav::io::ros::occupancy_value(meta, &img, pixel);
                assert_eq!(msg.data[(h - 1 - row) * w + x], value);
            }
        }
    }

    #[test]
    fn bad_messages_are_named() {
        let grid = OccupancyGrid::new(4, 3, 0.5).unwrap();
        let mut msg = grid_to_msg(&grid, "map", Time::default());
        msg.data.pop();
        assert!(matches!(
            msg_to_grid(&msg),
            Err(ConvertError::DataLength {
                expected: 12,
                got: 11,
                ..
            })
        ));
        let mut msg = grid_to_msg(&grid, "map", Time::default());
        msg.data[6] = 101;
        let err = msg_to_grid(&msg).unwrap_err();
        assert_eq!(
            err,
            ConvertError::BadValue {
                value: 101,
                index: 6,
                x: 2,
                y: 1
            }
        );
        assert!(err.to_string().contains("(2, 1)"));
        let mut msg = grid_to_msg(&grid, "map", Time::default());
        msg.info.resolution = 0.0;
        assert!(matches!(msg_to_grid(&msg), Err(ConvertError::Grid(_))));
        let mut msg = grid_to_msg(&grid, "map", Time::default());
        msg.info.origin.position.x = f64::NAN;
        assert!(matches!(
            msg_to_grid(&msg),
            Err(ConvertError::BadOrigin { .. })
        ));
    }

    #[test]
    fn scale_values_are_unknown_and_quaternions_round_trip() {
        let grid = OccupancyGrid::new(3, 1, 1.0).unwrap();
        let mut msg = grid_to_msg(&grid, "map", Time::default());
        msg.data = vec![0, 50, 100];
        let g = msg_to_grid(&msg).unwrap();
        assert_eq!(format!("{g:?}"), ".?#\n");
        for yaw in [-3.0, -1.0, 0.0, 0.5, 3.1] {
            assert!((quaternion_to_yaw(&yaw_to_quaternion(yaw)) - yaw).abs() < 1e-12);
        }
        assert_eq!(
            quaternion_to_yaw(&geometry_msgs::Quaternion::default()),
            0.0
        );
        assert_eq!(resolution_from_f32(0.05), 0.05);
    }

    #[test]
    fn costmaps_use_nav2s_translation() {
        use fusionnav::grid::{Cell, CostmapConfig};
        let mut grid = OccupancyGrid::new(9, 5, 0.25).unwrap().with_origin(Origin {
            x: 1.0,
            y: -2.0,
            yaw: 0.0,
        });
        grid.set(Cell::new(4, 2), CellState::Occupied);
        grid.set(Cell::new(0, 0), CellState::Unknown);
        let cfg = CostmapConfig {
            enabled: Some(true),
            ..Default::default()
        };
        let costmap = Costmap::new(&grid, cfg.resolve(0.3, &grid).unwrap());
        let msg = costmap_to_msg(&costmap, &grid, "map", Time::default());
        assert_eq!(
            (msg.info.width, msg.info.height, msg.info.resolution),
            (9, 5, 0.25)
        );
        assert_eq!(
            (msg.info.origin.position.x, msg.info.origin.position.y),
            (1.0, -2.0)
        );
        let at = |x: usize, y: usize| msg.data[y * 9 + x];
        assert_eq!(at(4, 2), 100, "lethal");
        assert_eq!(at(0, 0), -1, "unknown");
        assert_eq!(at(5, 2), 99, "inscribed");
        assert!((1..=98).contains(&at(6, 2)), "inflated: {}", at(6, 2));
        assert_eq!(at(8, 4), 0, "free, far");
        assert!(msg.data.iter().all(|v| (-1..=100).contains(v)));
    }
}
