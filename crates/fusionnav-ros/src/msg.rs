//! The ROS message types, generated at build time by `rosrust::rosmsg_include!` from the
//! vendored definitions in `msg/` (see `build.rs` and `msg/SOURCE.md`).
#![allow(missing_docs, clippy::all, non_snake_case, unused_qualifications)]

rosrust::rosmsg_include!(
    std_msgs / Header,
    std_msgs / UInt32,
    geometry_msgs / Point,
    geometry_msgs / Pose,
    geometry_msgs / PoseStamped,
    geometry_msgs / Quaternion,
    geometry_msgs / Twist,
    geometry_msgs / Vector3,
    nav_msgs / MapMetaData,
    nav_msgs / OccupancyGrid,
    nav_msgs / Odometry,
    nav_msgs / Path,
    sensor_msgs / LaserScan
);
