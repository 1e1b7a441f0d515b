//! The middleware-neutral half of the ROS message conversions (ROS 1 and ROS 2 alike): what
//! goes into a `nav_msgs/OccupancyGrid`, its checks when one is read, the planar quaternion and
//! the poses of a `nav_msgs/Path`. Each ROS crate only moves these values into and out of its
//! own message types.
//!
//! **`nav_msgs/OccupancyGrid`** follows the ROS conventions exactly: `data` is row-major
//! starting with the cell at the map origin (the bottom-left cell, row 0 at the bottom, y up),
//! index `y * width + x`; `-1` is unknown, `0..=100` the occupancy in percent;
//! `info.resolution` is metres per cell and `info.origin` the pose of the corner of cell (0, 0)
//! in the map frame (only the yaw of its orientation is used: maps are planar). That is also
//! [`OccupancyGrid`]'s internal convention, so no row is flipped here; the flip of image-based
//! formats happens in [`crate::io`].
//!
//! Reading a message, `0` is free, `100` occupied and everything else unknown (the reading of
//! [`RosOccupancy::to_grid`]); writing a grid, free is `0`, occupied `100`, unknown `-1`.
//!
//! ```
//! use fusionnav::grid::{Cell, CellState, OccupancyGrid, Origin};
//! use fusionnav::local::Pose;
//! use fusionnav::node::map_msg::{grid_data, occupancy_from_msg, MapInfo};
//! let mut grid = OccupancyGrid::new(3, 2, 0.5)
//!     .unwrap()
//!     .with_origin(Origin { x: -1.0, y: 2.0, yaw: 0.0 });
//! grid.set(Cell::new(1, 0), CellState::Occupied);
//! grid.set(Cell::new(2, 1), CellState::Unknown);
//! let data = grid_data(&grid);
//! assert_eq!(data, vec![0, 100, 0, 0, 0, -1]); // bottom row first
//! let info = MapInfo::of_grid(&grid);
//! let origin = Pose::new(info.origin.x, info.origin.y, info.origin.yaw);
//! let occ = occupancy_from_msg(info.width, info.height, info.resolution as f32, origin, &data);
//! assert_eq!(occ.unwrap().to_grid().unwrap(), grid);
//! ```

use crate::grid::{CellState, Costmap, GridError, OccupancyGrid, Origin};
use crate::io::ros::{RosMapMeta, RosMode, RosOccupancy};
use crate::local::Pose;
use std::path::PathBuf;

/// Why a `nav_msgs/OccupancyGrid` could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapMsgError {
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
    Grid(#[from] GridError),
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

/// The `data` array of a costmap, as Nav2 publishes `global_costmap/costmap`: each cost through
/// Nav2's translation ([`Costmap::occupancy_value`]: 0 -> 0, 1..=252 -> 1..=98, 253 -> 99,
/// 254 -> 100, 255 -> -1).
pub fn costmap_data(costmap: &Costmap) -> Vec<i8> {
    costmap
        .costs()
        .iter()
        .map(|&c| Costmap::occupancy_value(c))
        .collect()
}

/// `nav_msgs/MapMetaData` without its load time: size, metres per cell, origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapInfo {
    /// Cells along x.
    pub width: u32,
    /// Cells along y.
    pub height: u32,
    /// Metres per cell (the message holds it as `f32`).
    pub resolution: f64,
    /// The pose of the corner of cell (0, 0).
    pub origin: Origin,
}

impl MapInfo {
    /// A grid's.
    pub fn of_grid(grid: &OccupancyGrid) -> Self {
        Self {
            width: grid.width(),
            height: grid.height(),
            resolution: grid.resolution(),
            origin: grid.origin(),
        }
    }

    /// A costmap's, at the origin of `grid`, its map.
    pub fn of_costmap(costmap: &Costmap, grid: &OccupancyGrid) -> Self {
        Self {
            width: costmap.width(),
            height: costmap.height(),
            resolution: costmap.resolution(),
            origin: grid.origin(),
        }
    }

    /// A map file's (as a map server publishes it).
    pub fn of_occupancy(occ: &RosOccupancy) -> Self {
        Self {
            width: occ.width,
            height: occ.height,
            resolution: occ.meta.resolution,
            origin: occ.meta.grid_origin(),
        }
    }
}

/// The quaternion `[x, y, z, w]` of a rotation by `yaw` radians about z.
pub fn yaw_to_quaternion(yaw: f64) -> [f64; 4] {
    let (s, c) = (0.5 * yaw).sin_cos();
    [0.0, 0.0, s, c]
}

/// The yaw (rotation about z, radians in `-pi..=pi`) of a quaternion `[x, y, z, w]`; an
/// all-zero quaternion (an uninitialised message) is the identity.
pub fn quaternion_to_yaw([x, y, z, w]: [f64; 4]) -> f64 {
    if x == 0.0 && y == 0.0 && z == 0.0 && w == 0.0 {
        return 0.0;
    }
    let siny = 2.0 * (w * z + x * y);
    let cosy = 1.0 - 2.0 * (y * y + z * z);
    siny.atan2(cosy)
}

/// The `f64` a message's `f32` resolution stands for: the shortest decimal that rounds to it
/// (`0.05f32` is read as `0.05`, not `0.05000000074505806`), so that world coordinates of a
/// map that went through a message match those of the file it came from.
pub fn resolution_from_f32(r: f32) -> f64 {
    r.to_string().parse().unwrap_or(r as f64)
}

/// The ROS occupancy values of a message's fields, checked: `width * height` values in
/// `-1..=100`, a usable resolution and a finite origin. Thresholds and mode take map_server's
/// defaults (they only matter for images).
pub fn occupancy_from_msg(
    width: u32,
    height: u32,
    resolution: f32,
    origin: Pose,
    data: &[i8],
) -> Result<RosOccupancy, MapMsgError> {
    let expected = width as usize * height as usize;
    if data.len() != expected {
        return Err(MapMsgError::DataLength {
            width,
            height,
            expected,
            got: data.len(),
        });
    }
    if let Some((index, &value)) = data
        .iter()
        .enumerate()
        .find(|(_, &v)| !(-1..=100).contains(&v))
    {
        let w = width.max(1) as usize;
        return Err(MapMsgError::BadValue {
            value,
            index,
            x: (index % w) as u32,
            y: (index / w) as u32,
        });
    }
    if !(origin.x.is_finite() && origin.y.is_finite() && origin.theta.is_finite()) {
        return Err(MapMsgError::BadOrigin {
            x: origin.x,
            y: origin.y,
            yaw: origin.theta,
        });
    }
    Ok(RosOccupancy {
        meta: RosMapMeta {
            image: PathBuf::new(),
            resolution: resolution_from_f32(resolution),
            origin: [origin.x, origin.y, origin.theta],
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            negate: false,
            mode: RosMode::Trinary,
        },
        width,
        height,
        data: data.to_vec(),
    })
}

/// The grid of a message's fields: 0 free, 100 occupied, anything else unknown.
pub fn grid_from_msg(
    width: u32,
    height: u32,
    resolution: f32,
    origin: Pose,
    data: &[i8],
) -> Result<OccupancyGrid, MapMsgError> {
    Ok(occupancy_from_msg(width, height, resolution, origin, data)?.to_grid()?)
}

/// A map file as a map server publishes it: a ROS map (YAML + PGM/PNG) with the occupancy
/// values of its pixels exactly as [`crate::io::ros`] reads them (trinary, scale or raw mode);
/// any other format as its grid (free 0, occupied 100, unknown -1) at its resolution with its
/// origin.
pub fn load_map(path: &std::path::Path) -> Result<(MapInfo, Vec<i8>), crate::io::FormatError> {
    match crate::io::MapFormat::from_path(path) {
        Some(crate::io::MapFormat::Ros) => {
            let occ = crate::io::ros::read_occupancy(path)?;
            Ok((MapInfo::of_occupancy(&occ), occ.data))
        }
        _ => {
            let loaded = crate::io::read_map(path, None)?;
            Ok((MapInfo::of_grid(&loaded.grid), grid_data(&loaded.grid)))
        }
    }
}

/// The poses of a `nav_msgs/Path` through `points` (world metres): each facing the next point,
/// the last (and any repeated point) facing like the one before it.
pub fn path_poses(points: &[(f64, f64)]) -> Vec<Pose> {
    let mut yaw = 0.0;
    points
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| {
            if let Some(&(nx, ny)) = points.get(i + 1) {
                if (nx, ny) != (x, y) {
                    yaw = (ny - y).atan2(nx - x);
                }
            }
            Pose::new(x, y, yaw)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, CostmapConfig};
    use crate::io::ros::read_occupancy;
    use std::path::Path;

    fn data_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ros")
    }

    /// The message fields of a map file, as a map server fills them.
    fn fields(occ: &RosOccupancy) -> (MapInfo, Vec<i8>) {
        (MapInfo::of_occupancy(occ), occ.data.clone())
    }

    fn read(info: &MapInfo, data: &[i8]) -> Result<OccupancyGrid, MapMsgError> {
        let o = info.origin;
        // Through the message's f32 resolution and quaternion, as a subscriber reads them.
        let yaw = quaternion_to_yaw(yaw_to_quaternion(o.yaw));
        let origin = Pose::new(o.x, o.y, yaw);
        grid_from_msg(
            info.width,
            info.height,
            info.resolution as f32,
            origin,
            data,
        )
    }

    #[test]
    fn maps_from_files_round_trip_through_message_fields() {
        for name in [
            "TenByTen.yaml",
            "depot.yaml",
            "tb3_sandbox.yaml",
            "testmap.yaml",
        ] {
            let occ = read_occupancy(&data_dir().join(name)).unwrap();
            let (info, data) = fields(&occ);
            assert_eq!((info.width, info.height), (occ.width, occ.height));
            let o = info.origin;
            let q = yaw_to_quaternion(o.yaw);
            let back = occupancy_from_msg(
                info.width,
                info.height,
                info.resolution as f32,
                Pose::new(o.x, o.y, quaternion_to_yaw(q)),
                &data,
            )
            .unwrap();
            assert_eq!(back.data, occ.data, "{name}");
            assert_eq!(back.meta.resolution, occ.meta.resolution, "{name}");
            for (a, b) in back.meta.origin.iter().zip(occ.meta.origin) {
                assert!((a - b).abs() < 1e-12, "{name}: origin {a} vs {b}");
            }
            let grid = occ.to_grid().unwrap();
            let from_msg = read(&info, &data).unwrap();
            assert_eq!(from_msg.states(), grid.states(), "{name}");
            // And back to message data from the grid: the same values where they are trinary.
            for (i, (&a, &b)) in grid_data(&from_msg).iter().zip(&occ.data).enumerate() {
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
        let grid = crate::io::ros::read_map(&path).unwrap();
        let (info, data) = fields(&occ);
        let from_msg = read(&info, &data).unwrap();
        let w = info.width as usize;
        for (i, &v) in data.iter().enumerate() {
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
        assert!((quaternion_to_yaw(yaw_to_quaternion(info.origin.yaw)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_top_image_row_is_the_last_data_row() {
        // TenByTen.pgm, read independently: the first pixel row is the top of the map.
        let path = data_dir().join("TenByTen.yaml");
        let occ = read_occupancy(&path).unwrap();
        let bytes = std::fs::read(data_dir().join("TenByTen.pgm")).unwrap();
        let img = crate::io::MapImage::decode(&bytes, Path::new("TenByTen.pgm")).unwrap();
        let (info, data) = fields(&occ);
        let (w, h) = (info.width as usize, info.height as usize);
        for row in 0..h {
            for x in 0..w {
                let value = crate::io::ros::occupancy_value(&occ.meta, &img, row * w + x);
                assert_eq!(data[(h - 1 - row) * w + x], value);
            }
        }
    }

    #[test]
    fn bad_messages_are_named() {
        let grid = OccupancyGrid::new(4, 3, 0.5).unwrap();
        let info = MapInfo::of_grid(&grid);
        let mut data = grid_data(&grid);
        data.pop();
        assert!(matches!(
            read(&info, &data),
            Err(MapMsgError::DataLength {
                expected: 12,
                got: 11,
                ..
            })
        ));
        let mut data = grid_data(&grid);
        data[6] = 101;
        let err = read(&info, &data).unwrap_err();
        assert_eq!(
            err,
            MapMsgError::BadValue {
                value: 101,
                index: 6,
                x: 2,
                y: 1
            }
        );
        assert!(err.to_string().contains("(2, 1)"));
        let data = grid_data(&grid);
        let zero = MapInfo {
            resolution: 0.0,
            ..info
        };
        assert!(matches!(read(&zero, &data), Err(MapMsgError::Grid(_))));
        let nan = Pose::new(f64::NAN, 0.0, 0.0);
        assert!(matches!(
            grid_from_msg(4, 3, 0.5, nan, &data),
            Err(MapMsgError::BadOrigin { .. })
        ));
    }

    #[test]
    fn scale_values_are_unknown_and_quaternions_round_trip() {
        let g = grid_from_msg(3, 1, 1.0, Pose::new(0.0, 0.0, 0.0), &[0, 50, 100]).unwrap();
        assert_eq!(format!("{g:?}"), ".?#\n");
        for yaw in [-3.0, -1.0, 0.0, 0.5, 3.1] {
            assert!((quaternion_to_yaw(yaw_to_quaternion(yaw)) - yaw).abs() < 1e-12);
        }
        assert_eq!(quaternion_to_yaw([0.0; 4]), 0.0);
        assert_eq!(resolution_from_f32(0.05), 0.05);
    }

    #[test]
    fn costmaps_use_nav2s_translation() {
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
        let info = MapInfo::of_costmap(&costmap, &grid);
        assert_eq!((info.width, info.height, info.resolution), (9, 5, 0.25));
        assert_eq!((info.origin.x, info.origin.y), (1.0, -2.0));
        let data = costmap_data(&costmap);
        let at = |x: usize, y: usize| data[y * 9 + x];
        assert_eq!(at(4, 2), 100, "lethal");
        assert_eq!(at(0, 0), -1, "unknown");
        assert_eq!(at(5, 2), 99, "inscribed");
        assert!((1..=98).contains(&at(6, 2)), "inflated: {}", at(6, 2));
        assert_eq!(at(8, 4), 0, "free, far");
        assert!(data.iter().all(|v| (-1..=100).contains(v)));
    }

    #[test]
    fn a_map_server_loads_ros_maps_raw_and_others_as_grids() {
        let occ = read_occupancy(&data_dir().join("TenByTen.yaml")).unwrap();
        let (info, data) = load_map(&data_dir().join("TenByTen.yaml")).unwrap();
        assert_eq!(
            (info, data),
            (MapInfo::of_occupancy(&occ), occ.data.clone())
        );
        let dir = std::env::temp_dir().join(format!("fusionnav-load-map-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let text = dir.join("small.txt");
        std::fs::write(&text, "..#\n...\n").unwrap();
        let (info, data) = load_map(&text).unwrap();
        assert_eq!((info.width, info.height), (3, 2));
        // The top text row is the last data row.
        assert_eq!(data, [0, 0, 0, 0, 0, 100]);
        assert!(load_map(&dir.join("missing.yaml")).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn path_poses_face_the_next_point() {
        let poses = path_poses(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (1.0, 2.0)]);
        let yaws: Vec<f64> = poses.iter().map(|p| p.theta).collect();
        let half_pi = std::f64::consts::FRAC_PI_2;
        assert_eq!(yaws, [0.0, 0.0, half_pi, half_pi]);
        assert_eq!((poses[3].x, poses[3].y), (1.0, 2.0));
        assert!(path_poses(&[]).is_empty());
    }
}
