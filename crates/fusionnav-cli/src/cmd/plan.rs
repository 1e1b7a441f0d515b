//! `fusionnav plan`.

use super::{figure_outputs, plan_error_text, save_figure};
use crate::args::PlanArgs;
use crate::config::{build_planner, parse_cell_pair, parse_pair, RunConfig};
use crate::exit::Exit;
use crate::outputs::Outputs;
use crate::usage;
use anyhow::{bail, Result};
use fusionnav::global::{PathMetrics, Plan, PlanError, SearchStats};
use fusionnav::grid::{Cell, Costmap, CostmapConfig};
use fusionnav::io::{LoadedMap, MapFormat};
use std::process::ExitCode;
use std::time::Duration;

/// A `--start`/`--goal` value, parsed before any work: metres (`--world`) or a cell in the
/// map file's convention.
#[derive(Clone, Copy, Debug)]
enum Endpoint {
    World(f64, f64),
    Cell(i64, i64),
}

impl Endpoint {
    fn parse(flag: &str, text: &str, world: bool) -> Result<Self> {
        Ok(if world {
            let (x, y) = parse_pair(flag, text)?;
            Self::World(x, y)
        } else {
            let (x, y) = parse_cell_pair(flag, text)?;
            Self::Cell(x, y)
        })
    }

    /// The internal cell on `map`.
    fn cell(self, map: &LoadedMap, flag: &str) -> Result<Cell> {
        match self {
            Self::World(x, y) => {
                if map.format != MapFormat::Ros {
                    return Err(usage!(
                        "{flag}: --world needs a ROS map (a map with a resolution and an origin)"
                    ));
                }
                map.grid
                    .world_to_cell(x, y)
                    .ok_or_else(|| usage!("{flag} ({x}, {y}) m lies outside the map"))
            }
            Self::Cell(x, y) => map.to_cell(x, y).ok_or_else(|| {
                usage!(
                    "{flag} cell ({x}, {y}) is outside the map ({} x {} cells)",
                    map.grid.width(),
                    map.grid.height()
                )
            }),
        }
    }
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

/// Refuses a start or goal that is free on the map but within the robot radius of an obstacle,
/// in the units the user gave.
fn check_clear_of_inflation(
    args: &PlanArgs,
    map: &LoadedMap,
    inflated: &fusionnav::grid::OccupancyGrid,
    ends: [(&str, &str, Cell); 2],
) -> Result<()> {
    let Some(r) = args.robot_radius else {
        return Ok(());
    };
    for (flag, text, c) in ends {
        if !map.grid.is_blocked(c) && inflated.is_blocked(c) {
            let unit = if args.world { " m" } else { "" };
            return Err(usage!(
                "{flag} {text}{unit} is a free cell, but within --robot-radius {r} m of an obstacle (the inflated map blocks it)"
            ));
        }
    }
    Ok(())
}

/// Minimum and mean distance (m) from the path's cell centres to the nearest blocked cell.
fn clearance(grid: &fusionnav::grid::OccupancyGrid, cells: &[Cell]) -> (f64, f64) {
    let field = fusionnav::grid::DistanceField::new(grid);
    let d: Vec<f64> = cells.iter().map(|&c| field.at(c)).collect();
    let min = d.iter().copied().fold(f64::INFINITY, f64::min);
    let mean = d.iter().sum::<f64>() / d.len().max(1) as f64;
    (min, mean)
}

/// A costmap built for the query, with its build time.
type BuiltCostmap = (Costmap, Duration);

/// What one `plan` query found, for the reports.
struct Report<'a> {
    map: &'a LoadedMap,
    planner: &'static str,
    start: Cell,
    goal: Cell,
    plan: Option<Plan>,
    metrics: Option<PathMetrics>,
    stats: SearchStats,
    costmap: Option<&'a BuiltCostmap>,
}

pub fn run(args: &PlanArgs, cfg: &RunConfig) -> Result<ExitCode> {
    let mut outs = Outputs::new(args.out.force);
    let figures = figure_outputs(&mut outs, &args.out)?;
    if let Some(r) = args.robot_radius {
        if !(r.is_finite() && r >= 0.0) {
            return Err(usage!(
                "--robot-radius {r}: expected a radius in metres >= 0"
            ));
        }
    }
    let mut planner = build_planner(&args.planner)?;
    let start = Endpoint::parse("--start", &args.start, args.world)?;
    let goal = Endpoint::parse("--goal", &args.goal, args.world)?;
    let mut map = cfg.load_map(&args.map, &args.map_args)?;
    // The map as read, for the figure (the inflation is drawn as its own layer).
    let as_read = map.grid.clone();
    let start = start.cell(&map, "--start")?;
    let goal = goal.cell(&map, "--goal")?;
    let costmap = robot_terrain(args, &mut map, start, goal)?;
    let result = match &costmap {
        Some((c, _)) => planner.plan_on_costmap(&map.grid, c, start, goal),
        None => planner.plan(&map.grid, start, goal),
    };
    let (plan, stats, metrics) = outcome(args, &map, result)?;
    let report = Report {
        map: &map,
        planner: planner.name(),
        start,
        goal,
        plan,
        metrics,
        stats,
        costmap: costmap.as_ref(),
    };
    if args.json {
        println!("{}", json_report(args, &report));
    } else {
        print_text(args, &report);
    }
    let plan = report.plan;
    save_figure(&mut outs, &figures, || {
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
    outs.commit()?;
    Ok(if plan.is_some() {
        Exit::Success
    } else {
        Exit::NoPath
    }
    .into())
}

/// The search's result as (plan, statistics, the plan's metrics): no path is an outcome; a
/// search limit, a blocked endpoint or a path of no finite length is an error.
fn outcome(
    args: &PlanArgs,
    map: &LoadedMap,
    result: Result<Plan, PlanError>,
) -> Result<(Option<Plan>, SearchStats, Option<PathMetrics>)> {
    let (plan, stats) = match result {
        Ok(plan) => {
            let stats = plan.stats;
            (Some(plan), stats)
        }
        Err(PlanError::NoPath(stats)) => (None, stats),
        // A bound given by --max-expansions or --time-limit: whether a path exists is not known.
        Err(e @ PlanError::LimitReached(..)) => bail!("{e}"),
        // The start and goal are command-line values: a blocked one is a usage error.
        Err(e) => return Err(usage!("{}", plan_error_text(&e, map))),
    };
    let metrics = plan.as_ref().map(|p| p.metrics(map.grid.resolution()));
    if let Some(m) = metrics {
        if !(m.length.is_finite() && m.turning_angle_deg.is_finite()) {
            bail!(
                "{}: the path's length is not a finite number (resolution {} m/cell)",
                args.map.display(),
                map.grid.resolution()
            );
        }
    }
    Ok((plan, stats, metrics))
}

/// What the robot's size makes of the map: with `--costmap`, a Nav2-style costmap (returned;
/// the map stays as read); else with `--robot-radius`, the map inflated in place, after
/// checking that start and goal stay clear of the inflation.
fn robot_terrain(
    args: &PlanArgs,
    map: &mut LoadedMap,
    start: Cell,
    goal: Cell,
) -> Result<Option<BuiltCostmap>> {
    if args.costmap {
        // Unset, the inflation radius follows the robot model's formula.
        let r = args.robot_radius.unwrap_or(0.0);
        let k = args
            .cost_scaling_factor
            .unwrap_or(fusionnav::grid::costmap::DEFAULT_COST_SCALING_FACTOR);
        let derived = fusionnav::nav::robot::inflation_radius(r, r, map.grid.resolution(), k);
        let config = CostmapConfig {
            inflation_radius: Some(args.inflation_radius.unwrap_or(derived)),
            cost_scaling_factor: args.cost_scaling_factor,
            cost_travel_multiplier: args.cost_travel_multiplier,
            ..CostmapConfig::default()
        };
        let params = config
            .resolve(args.robot_radius.unwrap_or(0.0), &map.grid)
            .map_err(|e| usage!("{e}"))?;
        let t = std::time::Instant::now();
        let built = Costmap::new(&map.grid, params);
        return Ok(Some((built, t.elapsed())));
    }
    if let Some(r) = args.robot_radius {
        let inflated = map.grid.inflate(r);
        check_clear_of_inflation(
            args,
            map,
            &inflated,
            [
                ("--start", &args.start, start),
                ("--goal", &args.goal, goal),
            ],
        )?;
        map.grid = inflated;
    }
    Ok(None)
}

/// The `--json` object.
fn json_report(args: &PlanArgs, r: &Report) -> serde_json::Value {
    let (map, plan, metrics, stats) = (r.map, &r.plan, r.metrics, r.stats);
    let mut v = serde_json::json!({
        "planner": r.planner,
        "found": plan.is_some(),
        "length": metrics.map(|m| m.length),
        "turns": metrics.map(|m| m.turns),
        "turning_angle_deg": metrics.map(|m| m.turning_angle_deg),
        "expanded": stats.expanded,
        "planning_ms": stats.planning_time.as_secs_f64() * 1e3,
        "fallback_used": stats.fallback_used,
        "cells": plan.as_ref().map(|p| cells_json(map, &p.cells)),
    });
    if let Some((c, built)) = r.costmap {
        let p = c.params();
        v["costmap"] = serde_json::json!({
            "inflation_radius": p.inflation_radius,
            "cost_scaling_factor": p.cost_scaling_factor,
            "inscribed_radius": p.inscribed_radius,
            "cost_travel_multiplier": p.cost_travel_multiplier,
            "build_ms": built.as_secs_f64() * 1e3,
        });
        if let Some(p) = plan {
            let (min, mean) = clearance(&map.grid, &p.cells);
            v["clearance_min"] = serde_json::json!(min);
            v["clearance_mean"] = serde_json::json!(mean);
        }
    }
    let (start, goal) = (r.start, r.goal);
    if args.world {
        // Positions in metres (map frame), the cells beside them.
        v["frame"] = serde_json::json!("map (metres)");
        v["start"] = world_json(map, &[start])[0].clone();
        v["goal"] = world_json(map, &[goal])[0].clone();
        v["start_cell"] = cells_json(map, &[start])[0].clone();
        v["goal_cell"] = cells_json(map, &[goal])[0].clone();
        v["path"] = serde_json::json!(plan.as_ref().map(|p| world_json(map, &p.cells)));
        v["waypoints"] = serde_json::json!(plan.as_ref().map(|p| world_json(map, &p.waypoints)));
        v["waypoint_cells"] =
            serde_json::json!(plan.as_ref().map(|p| cells_json(map, &p.waypoints)));
    } else {
        v["start"] = cells_json(map, &[start])[0].clone();
        v["goal"] = cells_json(map, &[goal])[0].clone();
        v["waypoints"] = serde_json::json!(plan.as_ref().map(|p| cells_json(map, &p.waypoints)));
    }
    v
}

/// The readable report.
fn print_text(args: &PlanArgs, r: &Report) {
    let (map, stats) = (r.map, r.stats);
    let (Some(p), Some(m)) = (&r.plan, r.metrics) else {
        println!("no path ({} nodes expanded)", stats.expanded);
        return;
    };
    println!("planner            {}", r.planner);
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
    if let Some((c, built)) = r.costmap {
        let q = c.params();
        let (min, mean) = clearance(&map.grid, &p.cells);
        println!(
            "costmap            inscribed {} m, inflation {} m, scaling {} /m, built in {:.3} ms",
            q.inscribed_radius,
            q.inflation_radius,
            q.cost_scaling_factor,
            built.as_secs_f64() * 1e3
        );
        println!("clearance          min {min:.4} m, mean {mean:.4} m");
    }
    let wp: Vec<String> = p
        .waypoints
        .iter()
        .map(|&c| {
            if args.world {
                let (x, y) = map.grid.cell_center(c);
                format!("({x:.3},{y:.3})")
            } else {
                let (x, y) = map.from_cell(c);
                format!("({x},{y})")
            }
        })
        .collect();
    let label = if args.world {
        "waypoints (m)      "
    } else {
        "waypoints          "
    };
    println!("{label}{}", wp.join(" "));
}
