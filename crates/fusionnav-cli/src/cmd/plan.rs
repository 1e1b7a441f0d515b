//! `fusionnav plan`.

use super::{build_planner, check_outputs, load_map, parse_cell_pair, parse_pair, save_figure};
use crate::args::PlanArgs;
use crate::EXIT_NO_PATH;
use anyhow::{bail, Result};
use fusionnav::global::PlanError;
use fusionnav::grid::Cell;
use fusionnav::io::{LoadedMap, MapFormat};
use std::process::ExitCode;

/// Resolves a `--start`/`--goal` value to an internal cell.
fn endpoint(map: &LoadedMap, flag: &str, text: &str, world: bool) -> Result<Cell> {
    if world {
        if map.format != MapFormat::Ros {
            bail!("{flag}: --world needs a ROS map (a map with a resolution and an origin)");
        }
        let (x, y) = parse_pair(flag, text)?;
        return map
            .grid
            .world_to_cell(x, y)
            .ok_or_else(|| anyhow::anyhow!("{flag} ({x}, {y}) m lies outside the map"));
    }
    let (x, y) = parse_cell_pair(flag, text)?;
    map.to_cell(x, y).ok_or_else(|| {
        anyhow::anyhow!(
            "{flag} cell ({x}, {y}) is outside the map ({} x {} cells)",
            map.grid.width(),
            map.grid.height()
        )
    })
}

/// World metres (map frame) of cell centres as `[[x, y], ...]`, rounded to a micrometre.
pub fn world_json(map: &LoadedMap, cells: &[Cell]) -> serde_json::Value {
    cells
        .iter()
        .map(|&c| {
            let (x, y) = map.grid.cell_center(c);
            serde_json::json!([round_um(x), round_um(y)])
        })
        .collect()
}

fn round_um(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// Cells as `[[x, y], ...]` in the map file's convention.
pub fn cells_json(map: &LoadedMap, cells: &[Cell]) -> serde_json::Value {
    cells
        .iter()
        .map(|&c| {
            let (x, y) = map.from_cell(c);
            serde_json::json!([x, y])
        })
        .collect()
}

pub fn run(args: &PlanArgs) -> Result<ExitCode> {
    let mut map = load_map(&args.map, &args.map_args)?;
    // The map as read, for the figure (the inflation is drawn as its own layer).
    let as_read = map.grid.clone();
    if let Some(r) = args.robot_radius {
        if !(r.is_finite() && r >= 0.0) {
            bail!("--robot-radius {r}: expected a radius in metres >= 0");
        }
        map.grid = map.grid.inflate(r);
    }
    let start = endpoint(&map, "--start", &args.start, args.world)?;
    let goal = endpoint(&map, "--goal", &args.goal, args.world)?;
    check_outputs(&args.out, [])?;
    let mut planner = build_planner(&args.planner)?;
    let result = planner.plan(&map.grid, start, goal);
    let file_cell = |c: Cell| map.from_cell(c);
    let (plan, stats) = match result {
        Ok(plan) => {
            let stats = plan.stats;
            (Some(plan), stats)
        }
        Err(PlanError::NoPath(stats)) => (None, stats),
        Err(e) => {
            let (sx, sy) = file_cell(start);
            let (gx, gy) = file_cell(goal);
            bail!("{e} (start given as ({sx}, {sy}), goal as ({gx}, {gy}) in the map file's convention)")
        }
    };
    let metrics = plan.as_ref().map(|p| p.metrics(map.grid.resolution()));
    if args.json {
        let v = serde_json::json!({
            "planner": planner.name(),
            "found": plan.is_some(),
            "length": metrics.map(|m| m.length),
            "turns": metrics.map(|m| m.turns),
            "turning_angle_deg": metrics.map(|m| m.turning_angle_deg),
            "expanded": stats.expanded,
            "planning_ms": stats.planning_time.as_secs_f64() * 1e3,
            "fallback_used": stats.fallback_used,
            "cells": plan.as_ref().map(|p| cells_json(&map, &p.cells)),
        });
        let mut v = v;
        if args.world {
            // Positions in metres (map frame), the cells beside them.
            v["frame"] = serde_json::json!("map (metres)");
            v["start"] = world_json(&map, &[start])[0].clone();
            v["goal"] = world_json(&map, &[goal])[0].clone();
            v["start_cell"] = cells_json(&map, &[start])[0].clone();
            v["goal_cell"] = cells_json(&map, &[goal])[0].clone();
            v["path"] = serde_json::json!(plan.as_ref().map(|p| world_json(&map, &p.cells)));
            v["waypoints"] =
                serde_json::json!(plan.as_ref().map(|p| world_json(&map, &p.waypoints)));
            v["waypoint_cells"] =
                serde_json::json!(plan.as_ref().map(|p| cells_json(&map, &p.waypoints)));
        } else {
            v["start"] = cells_json(&map, &[start])[0].clone();
            v["goal"] = cells_json(&map, &[goal])[0].clone();
            v["waypoints"] =
                serde_json::json!(plan.as_ref().map(|p| cells_json(&map, &p.waypoints)));
        }
        println!("{v}");
    } else if let (Some(p), Some(m)) = (&plan, metrics) {
        println!("planner            {}", planner.name());
        println!("length             {:.4} m", m.length);
        println!("turns              {}", m.turns);
        println!("turning angle      {:.2} deg", m.turning_angle_deg);
        println!("expanded           {}", stats.expanded);
        println!(
            "planning time      {:.3} ms",
            stats.planning_time.as_secs_f64() * 1e3
        );
        if stats.fallback_used {
            println!("fallback           eight-neighbour search was needed");
        }
        if args.world {
            let wp: Vec<String> = p
                .waypoints
                .iter()
                .map(|&c| {
                    let (x, y) = map.grid.cell_center(c);
                    format!("({x:.3},{y:.3})")
                })
                .collect();
            println!("waypoints (m)      {}", wp.join(" "));
        } else {
            let wp: Vec<String> = p
                .waypoints
                .iter()
                .map(|&c| {
                    let (x, y) = file_cell(c);
                    format!("({x},{y})")
                })
                .collect();
            println!("waypoints          {}", wp.join(" "));
        }
    } else {
        println!("no path ({} nodes expanded)", stats.expanded);
    }
    save_figure(&args.out, || {
        let mut fig = fusionnav_viz::search_figure(
            &as_read,
            planner.explored(),
            plan.as_ref().map(|p| &p.waypoints[..]),
            start,
            goal,
            planner.name(),
        );
        if let Some(r) = args.robot_radius.filter(|&r| r > 0.0) {
            fig.inflation(&as_read, r, r);
        }
        if args.out.full_map {
            fig.full_extent();
        }
        fig
    })?;
    Ok(if plan.is_some() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_NO_PATH)
    })
}
