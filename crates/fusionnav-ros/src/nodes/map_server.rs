//! `fusionnav-ros map-server MAP`: publishes a map latched on `map` (`nav_msgs/OccupancyGrid`)
//! and `map_metadata` (`nav_msgs/MapMetaData`), as ROS 1's `map_server` does.
//!
//! A ROS map (YAML + PGM/PNG) is published with the occupancy values of its pixels exactly as
//! `fusionnav::io::ros` reads them (trinary, scale or raw mode); a Moving AI or text map as its
//! grid (free 0, occupied 100, unknown -1) at its resolution (1 m) with its origin at (0, 0).

use crate::convert::map_msg;
use crate::msg::nav_msgs;
use anyhow::{Context, Result};
use std::path::Path;

/// Reads the map file into the message a map server publishes (stamped `stamp`; see
/// [`fusionnav::node::map_msg::load_map`]).
pub fn load_map_msg(
    path: &Path,
    frame_id: &str,
    stamp: rosrust::Time,
) -> Result<nav_msgs::OccupancyGrid> {
    let (info, data) = fusionnav::node::map_msg::load_map(path)?;
    Ok(map_msg(info, data, frame_id, stamp))
}

/// Runs the map server until shutdown.
pub fn run(path: &Path, frame_id: &str) -> Result<()> {
    super::init("map_server")?;
    let msg = load_map_msg(path, frame_id, rosrust::now())
        .with_context(|| format!("cannot load map {}", path.display()))?;
    let mut map_pub = rosrust::publish::<nav_msgs::OccupancyGrid>("map", 1)
        .map_err(|e| anyhow::anyhow!("cannot advertise map: {e}"))?;
    map_pub.set_latching(true);
    let mut meta_pub = rosrust::publish::<nav_msgs::MapMetaData>("map_metadata", 1)
        .map_err(|e| anyhow::anyhow!("cannot advertise map_metadata: {e}"))?;
    meta_pub.set_latching(true);
    let info = msg.info.clone();
    rosrust::ros_info!(
        "map {}: {} x {} cells at {} m/cell, origin ({}, {}), frame `{}`",
        path.display(),
        info.width,
        info.height,
        info.resolution,
        info.origin.position.x,
        info.origin.position.y,
        frame_id
    );
    map_pub
        .send(msg)
        .map_err(|e| anyhow::anyhow!("cannot publish map: {e}"))?;
    meta_pub
        .send(info)
        .map_err(|e| anyhow::anyhow!("cannot publish map_metadata: {e}"))?;
    rosrust::spin();
    Ok(())
}
