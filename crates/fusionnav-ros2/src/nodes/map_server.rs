//! `fusionnav-ros2 map-server MAP` (node `map_server`): publishes a map once on `/map`
//! (`nav_msgs/OccupancyGrid`, reliable + transient local, as Nav2's map_server), so that every
//! subscriber, also one that joins later, receives it.
//!
//! A ROS map (YAML + PGM/PNG) is published with the occupancy values of its pixels exactly as
//! `fusionnav::io::ros` reads them (trinary, scale or raw mode); a Moving AI or text map as its
//! grid (free 0, occupied 100, unknown -1) at its resolution (1 m) with its origin at (0, 0).
//! Parameters: `frame_id` (default `map`), `use_sim_time` (the map's stamp is then the first
//! `/clock`, or zero).

use super::{send, Clock, RosNode};
use crate::convert::map_msg;
use crate::msg::builtin_interfaces::Time;
use crate::msg::nav_msgs;
use crate::params::RosArgs;
use crate::qos::Topic;
use anyhow::{Context, Result};
use std::path::Path;

/// Reads the map file into the message a map server publishes (stamped `stamp`; see
/// [`fusionnav::node::map_msg::load_map`]).
pub fn load_map_msg(path: &Path, frame_id: &str, stamp: Time) -> Result<nav_msgs::OccupancyGrid> {
    let (info, data) = fusionnav::node::map_msg::load_map(path)?;
    Ok(map_msg(info, data, frame_id, stamp))
}

/// Runs the map server until it is ended.
pub fn run(path: &Path, args: RosArgs) -> Result<()> {
    let mut params = args.parameters("map_server")?;
    let use_sim_time = params.take_use_sim_time()?;
    let frame_id = params
        .take_string("frame_id")?
        .unwrap_or_else(|| "map".into());
    params.reject_rest()?;
    let mut node = RosNode::new("map_server", args)?;
    let mut clock = Clock::new(&mut node, use_sim_time)?;
    let msg = load_map_msg(path, &frame_id, clock.now())
        .with_context(|| format!("cannot load map {}", path.display()))?;
    let map_pub = node.publisher::<nav_msgs::OccupancyGrid>(Topic::Map)?;
    let info = msg.info;
    eprintln!(
        "[{}] map {}: {} x {} cells at {} m/cell, origin ({}, {}), frame `{frame_id}`",
        node.name,
        path.display(),
        info.width,
        info.height,
        info.resolution,
        info.origin.position.x,
        info.origin.position.y,
    );
    let mut failed = false;
    send(&map_pub, msg, "/map", &mut failed);
    // Transient local: the writer keeps the map for every reader that joins; nothing else to do.
    loop {
        std::thread::sleep(std::time::Duration::from_secs(1));
    }
}
