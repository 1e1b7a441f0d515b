//! `fusionnav demo`: plans on a map built into the binary and prints what it found.

use crate::args::DemoArgs;
use anyhow::{Context, Result};
use fusionnav::global::astar::{AStar, AStarConfig};
use fusionnav::global::GlobalPlanner;
use fusionnav::io::{ascii, LoadedMap, MapFormat};
use std::path::Path;
use std::process::ExitCode;

/// A 30 x 20 warehouse-like map in the text grid format.
const DEMO_MAP: &str = include_str!("../../assets/demo-warehouse.txt");

pub fn run(_args: &DemoArgs) -> Result<ExitCode> {
    let map = LoadedMap {
        grid: ascii::parse(DEMO_MAP, Path::new("<built-in demo map>"))?,
        format: MapFormat::Ascii,
    };
    let grid = &map.grid;
    let start = map
        .to_cell(1, 18)
        .context("demo start outside the built-in map")?;
    let goal = map
        .to_cell(28, 1)
        .context("demo goal outside the built-in map")?;
    println!(
        "fusionnav demo: conventional A* on a built-in {} x {} map",
        grid.width(),
        grid.height()
    );
    println!("(S start, G goal, * path, # obstacle; cells of 1 m)\n");
    let mut planner = AStar::new(AStarConfig::default());
    let plan = planner.plan(grid, start, goal)?;
    print!("{}", fusionnav_viz::text_picture(grid, &plan.cells));
    let m = plan.metrics(grid.resolution());
    println!();
    println!("planner        {}", planner.name());
    println!("length         {:.2} m", m.length);
    println!("turns          {}", m.turns);
    println!("turning angle  {:.1} deg", m.turning_angle_deg);
    println!("expanded       {}", plan.stats.expanded);
    println!(
        "planning time  {:.3} ms",
        plan.stats.planning_time.as_secs_f64() * 1e3
    );
    Ok(ExitCode::SUCCESS)
}
