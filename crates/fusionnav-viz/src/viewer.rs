//! The episode viewer: one self-contained HTML page (inline CSS, the JavaScript of
//! `assets/viewer.js`, the episode as inline JSON; no network, no external file) that plays an
//! episode with a time slider: the map (free, unknown, occupied, the inflation ramp), every
//! global plan, the key nodes, the robot, the DWA's chosen rollout, the sub-goal, the moving
//! obstacles, the unknown obstacles as they are seen, the events, the navigator's recoveries
//! with their reasons, and plots of speed, clearance and the critics' parts of the score over
//! time.
//!
//! [`episode_data`] is the JSON the page reads (also written as `episode.json` by `fusionnav
//! simulate --episode DIR`); every position in it is in grid units (cells from the lower-left,
//! y up), so the page needs no map frame maths.
//!
//! ```
//! use fusionnav::grid::OccupancyGrid;
//! use fusionnav::local::Pose;
//! use fusionnav::nav::Method;
//! use fusionnav::sim::{run_episode, Scenario};
//! use fusionnav_viz::viewer::{episode_data, page};
//! let scenario = Scenario::new(OccupancyGrid::new(12, 6, 1.0).unwrap(), Pose::new(1.5, 3.0, 0.0), (10.5, 3.0));
//! let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
//! let data = episode_data(&scenario, &episode);
//! assert_eq!(data["frames"].as_array().unwrap().len(), episode.trace.len() + 1);
//! let html = page(&data);
//! assert!(html.contains("<input type=\"range\"") && !html.contains("http://") && !html.contains("https://"));
//! ```

use crate::animation::chosen_rollout;
use crate::episode::episode_events;
use crate::escape;
use fusionnav::grid::{CellState, DistanceField};
use fusionnav::sim::{Episode, Scenario, World};
use serde_json::{json, Value};

/// The viewer's script, kept in the repository and inlined into every page.
pub const SCRIPT: &str = include_str!("../assets/viewer.js");

fn r3(v: f64) -> f64 {
    if v.is_finite() {
        (v * 1000.0).round() / 1000.0
    } else {
        v
    }
}

/// The episode as the viewer reads it (see the [module docs](self)).
pub fn episode_data(scenario: &Scenario, episode: &Episode) -> Value {
    let map = &scenario.map;
    let g = |p: (f64, f64)| {
        let (x, y) = map.world_to_grid(p.0, p.1);
        json!([r3(x), r3(y)])
    };
    let yaw = map.origin().yaw;
    let cells: String = map.states().iter().map(|s| s.symbol()).collect();
    // The inflation ramp as a digit per cell: 9 within the robot's radius of a known obstacle,
    // falling to 1 at the DWA's collision radius plus the clearance cap, 0 beyond.
    let field = DistanceField::new(map);
    let inscribed = scenario.robot.radius;
    let outer = (scenario.dwa.collision_radius + scenario.dwa.clearance_cap).max(inscribed + 1e-6);
    let cost: String = (0..map.len())
        .map(|i| {
            let d = field.at_index(i);
            if map.states()[i] != CellState::Free || d > outer || d.is_nan() {
                '0'
            } else if d <= inscribed {
                '9'
            } else {
                let t = 1.0 - (d - inscribed) / (outer - inscribed);
                char::from(b'1' + (t * 7.0).round() as u8)
            }
        })
        .collect();
    let world = World::new(
        map,
        &scenario.unknown_obstacles,
        scenario.moving_obstacles.clone(),
    );
    let mut rows: Vec<(f64, fusionnav::local::Pose, fusionnav::local::Twist)> = episode
        .trace
        .iter()
        .map(|r| (r.time, r.pose, r.twist))
        .collect();
    let end_time = episode
        .trace
        .last()
        .map_or(0.0, |r| r.time + scenario.dwa.control_period)
        .max(episode.metrics.nav_time_s);
    rows.push((end_time, episode.final_pose, fusionnav::local::Twist::ZERO));
    let frames: Vec<Value> = rows
        .iter()
        .enumerate()
        .map(|(i, &(t, pose, twist))| {
            let row = episode.trace.get(i);
            let (gx, gy) = map.world_to_grid(pose.x, pose.y);
            let clearance = world.clearance(pose.x, pose.y, t) - scenario.robot.radius;
            let rollout: Vec<Value> = match row {
                Some(_) => chosen_rollout(&scenario.dwa, pose, twist)
                    .into_iter()
                    .map(g)
                    .collect(),
                None => Vec::new(),
            };
            json!({
                "t": r3(t),
                "x": r3(gx),
                "y": r3(gy),
                "theta": r3(pose.theta - yaw),
                "v": r3(twist.v),
                "w": r3(twist.omega),
                "sub": row.map(|r| g(r.subgoal)),
                "braking": row.is_some_and(|r| r.braking),
                "clearance": if clearance.is_finite() { json!(r3(clearance)) } else { Value::Null },
                "critics": row.map(|r| r.critics.as_array().map(r3).to_vec()),
                "rollout": rollout,
            })
        })
        .collect();
    let movers: Vec<Value> = scenario
        .moving_obstacles
        .iter()
        .map(|m| {
            json!({
                "radius": r3(m.radius / map.resolution()),
                "path": m.path.iter().map(|&p| g(p)).collect::<Vec<_>>(),
                "track": rows.iter().map(|&(t, _, _)| g(m.position_at(t))).collect::<Vec<_>>(),
            })
        })
        .collect();
    let unknown: Vec<Value> = scenario
        .unknown_obstacles
        .iter()
        .map(|&c| {
            let seen = episode
                .discoveries
                .iter()
                .find(|d| d.cell == c)
                .map(|d| d.time);
            json!({ "cell": [c.x, c.y], "seen": seen })
        })
        .collect();
    let plans: Vec<Value> = episode
        .plans
        .iter()
        .map(|p| {
            json!({
                "time": r3(p.time),
                "waypoints": p.waypoints.iter().map(|&w| g(w)).collect::<Vec<_>>(),
                "key_nodes": p.key_nodes.iter().map(|&k| g(k)).collect::<Vec<_>>(),
            })
        })
        .collect();
    let events: Vec<Value> = episode_events(episode)
        .iter()
        .map(|e| json!({ "kind": e.kind.name(), "time": r3(e.time), "at": g(e.at) }))
        .collect();
    // The navigator's recoveries (and its giving up), with their reasons.
    let recoveries: Vec<Value> = episode
        .events
        .iter()
        .map(|e| json!({ "kind": e.kind, "time": r3(e.time), "at": g(e.at), "reason": e.reason }))
        .collect();
    let (x0, y0, x1, y1) = crate::known_view(map);
    let o = map.origin();
    json!({
        "title": format!("{}: {}", scenario.name, episode.method.name()),
        "outcome": episode.metrics.outcome.name(),
        "nav_time_s": r3(episode.metrics.nav_time_s),
        "map": {
            "width": map.width(),
            "height": map.height(),
            "resolution": map.resolution(),
            "origin": [o.x, o.y, o.yaw],
            "view": [x0, y0, x1, y1],
            "cells": cells,
            "cost": cost,
        },
        "robot": {
            "radius": r3(scenario.robot.radius / map.resolution()),
            "collision_radius": r3(scenario.dwa.collision_radius / map.resolution()),
            "max_speed": scenario.dwa.max_speed,
        },
        "critic_names": fusionnav::local::CriticKind::ALL.iter().map(|c| c.name()).collect::<Vec<_>>(),
        "weights": episode.weights,
        "start": g((scenario.start.x, scenario.start.y)),
        "goal": g(scenario.goal),
        "plans": plans,
        "frames": frames,
        "movers": movers,
        "unknown_obstacles": unknown,
        "events": events,
        "recoveries": recoveries,
    })
}

/// The self-contained viewer page of the data of [`episode_data`].
pub fn page(data: &Value) -> String {
    let title = data["title"].as_str().unwrap_or("episode");
    // Inside <script>, "</" would end the element: JSON allows "<\/" for it.
    let json = data.to_string().replace("</", "<\\/");
    format!(
        r##"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<link rel="icon" href="data:,">
<title>{t} - fusionnav viewer</title>
<style>
body {{ font-family: "DejaVu Sans", sans-serif; margin: 12px; color: #222; background: #fafafa; }}
h1 {{ font-size: 18px; margin: 0 0 8px; }}
#controls {{ display: flex; align-items: center; gap: 10px; margin-bottom: 8px; }}
#slider {{ width: 520px; }}
#clock {{ font-variant-numeric: tabular-nums; min-width: 90px; }}
#main {{ display: flex; gap: 14px; align-items: flex-start; }}
canvas {{ background: #fff; border: 1px solid #ccc; }}
#plots {{ display: flex; flex-direction: column; gap: 8px; }}
#legend {{ margin-top: 8px; font-size: 13px; display: flex; flex-wrap: wrap; gap: 4px 14px; max-width: 1200px; }}
#legend span.sw {{ display: inline-block; width: 12px; height: 12px; border: 1px solid #666; margin-right: 4px; vertical-align: -2px; }}
#status {{ font-size: 13px; color: #444; margin-top: 6px; }}
</style>
</head>
<body>
<h1 id="title">{t}</h1>
<div id="controls">
<button id="play" type="button">Play</button>
<input type="range" id="slider" min="0" max="0" value="0" step="1" aria-label="time">
<span id="clock">t = 0.0 s</span>
</div>
<div id="main">
<canvas id="map" width="720" height="560"></canvas>
<div id="plots">
<canvas id="plot-speed" width="440" height="170"></canvas>
<canvas id="plot-clearance" width="440" height="170"></canvas>
<canvas id="plot-critics" width="440" height="200"></canvas>
</div>
</div>
<div id="legend"></div>
<div id="status"></div>
<script type="application/json" id="episode-data">{json}</script>
<script>
{script}
</script>
</body>
</html>
"##,
        t = escape(title),
        json = json,
        script = SCRIPT
    )
}
