//! `fusionnav scen FILE.scen`: every query of a Moving AI scenario against its optimal length.

use super::{build_planner, diagonal_rule, load_map};
use crate::args::{MapArgs, PlannerArg, ScenArgs, UnknownArg};
use crate::baselines::{pathfinding_astar, GridPathfindingJps};
use anyhow::{Context, Result};
use fusionnav::experiment::stats::{mean, median};
use fusionnav::global::astar::{AStar, AStarConfig};
use fusionnav::global::{polyline_length_cells, PlanError};
use fusionnav::global::{GlobalPlanner, JumpPointSearch, SearchStats};
use fusionnav::grid::OccupancyGrid;
use fusionnav::io::movingai;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

pub fn run(args: &ScenArgs) -> Result<ExitCode> {
    let scen = movingai::read_scen(&args.scen)?;
    one_map(&args.scen, &scen)?;
    let map_path = match &args.map {
        Some(p) => p.clone(),
        None => default_map_path(&args.scen, &scen)?,
    };
    let map = load_map(
        &map_path,
        &MapArgs {
            format: None,
            unknown: UnknownArg::Blocked,
        },
    )?;
    scen.check_map(&map.grid)?;
    if args.compare {
        return compare(args, &scen, &map.grid);
    }
    let mut planner = build_planner(&args.planner)?;
    let optimal_planner = args.planner.planner != PlannerArg::Improved;
    let mut reference = AStar::new(AStarConfig {
        diagonal: diagonal_rule(args.planner.diagonal),
        ..AStarConfig::default()
    });
    let mut report = SuboptimalReport::default();
    let (mut passed, mut failed) = (0usize, 0usize);
    let (mut expanded_total, mut micros_total) = (0usize, 0f64);
    let mut unreachable_reported = 0usize;
    let pb = super::progress(scen.queries.len() as u64);
    for (index, q) in scen.queries.iter().enumerate() {
        pb.inc(1);
        let start = movingai::cell_of(&map.grid, q.start.0, q.start.1).with_context(|| {
            format!("{}:{}: start outside the map", args.scen.display(), q.line)
        })?;
        let goal = movingai::cell_of(&map.grid, q.goal.0, q.goal.1)
            .with_context(|| format!("{}:{}: goal outside the map", args.scen.display(), q.line))?;
        let (length, stats, limit) = match planner.plan(&map.grid, start, goal) {
            Ok(p) => (Some(polyline_length_cells(&p.waypoints)), p.stats, None),
            Err(PlanError::NoPath(s)) => (None, s, None),
            Err(PlanError::LimitReached(hit, s)) => (None, s, Some(hit)),
            Err(e) => anyhow::bail!(
                "{}:{}: {}",
                args.scen.display(),
                q.line,
                super::plan_error_text(&e, &map)
            ),
        };
        let ok = match length {
            Some(l) => !q.unreachable() && scen.matches(l, q.optimal),
            None => q.unreachable() && limit.is_none(),
        };
        unreachable_reported += usize::from(q.unreachable() && ok);
        if !optimal_planner {
            let conventional = match reference.plan(&map.grid, start, goal) {
                Ok(p) => p.stats.expanded,
                Err(PlanError::NoPath(s)) => s.expanded,
                Err(e) => anyhow::bail!(
                    "{}:{}: {}",
                    args.scen.display(),
                    q.line,
                    super::plan_error_text(&e, &map)
                ),
            };
            report.add(q.unreachable(), q.optimal, length, stats, conventional);
        }
        if ok {
            passed += 1;
        } else {
            failed += 1;
        }
        let micros = stats.planning_time.as_secs_f64() * 1e6;
        expanded_total += stats.expanded;
        micros_total += micros;
        if args.jsonl {
            let v = serde_json::json!({
                "index": index,
                "start": [q.start.0, q.start.1],
                "goal": [q.goal.0, q.goal.1],
                "optimal": if q.unreachable() { None } else { Some(q.optimal) },
                "length": length,
                "expanded": stats.expanded,
                "micros": micros,
                "ok": ok,
            });
            println!("{v}");
        } else if !ok && optimal_planner {
            println!(
                "line {}: start ({}, {}) goal ({}, {}): optimal {} got {}",
                q.line,
                q.start.0,
                q.start.1,
                q.goal.0,
                q.goal.1,
                if q.unreachable() {
                    "no path".to_string()
                } else {
                    q.optimal.to_string()
                },
                match (length, limit) {
                    (Some(l), _) => format!("{l:.8}"),
                    (None, Some(hit)) => format!("nothing: the search stopped at its {hit}"),
                    (None, None) => "no path".to_string(),
                }
            );
        }
    }
    pb.finish_and_clear();
    let n = scen.queries.len();
    eprintln!(
        "{}: {} queries with {} on {}; {:.1} ms planning in all, {:.1} us per query, {:.2} M expansions/s",
        args.scen.display(),
        n,
        planner.name(),
        map_path.display(),
        micros_total / 1e3,
        micros_total / n.max(1) as f64,
        expanded_total as f64 / micros_total.max(1e-9)
    );
    if !optimal_planner {
        let text = report.text(planner.name());
        if args.jsonl {
            eprint!("{text}");
        } else {
            print!("{text}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    if args.jsonl {
        eprintln!("{unreachable_reported} unreachable pairs reported as no path");
        eprintln!("{passed} passed, {failed} failed");
    } else {
        println!("{unreachable_reported} unreachable pairs reported as no path");
        println!("{passed} passed, {failed} failed");
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// `scen --compare`: our JPS, our A*, `pathfinding`'s A* and `grid_pathfinding`'s JPS on every
/// query, timed one query at a time in turn (so load on the machine hits all alike), lengths
/// checked against the file's optimal ones. Fails unless our two planners and `pathfinding`'s are
/// right on every query; `grid_pathfinding`'s wrong lengths are counted.
fn compare(args: &ScenArgs, scen: &movingai::Scenario, grid: &OccupancyGrid) -> Result<ExitCode> {
    if build_planner(&args.planner)?.name() != "astar" || args.planner.diagonal.is_some() {
        anyhow::bail!("--compare runs its own four planners: drop --planner, --diagonal and the planner options");
    }
    let limits = super::search_limits(&args.planner)?;
    let mut jps = JumpPointSearch::new(limits);
    let mut astar = AStar::default();
    astar.set_limits(limits);
    let theirs = GridPathfindingJps::new(grid);
    const NAMES: [&str; 4] = [
        "jps (fusionnav)",
        "astar (fusionnav)",
        "pathfinding::astar",
        "grid_pathfinding JPS",
    ];
    let mut seconds = [0f64; 4];
    let mut wrong = [0usize; 4];
    let pb = super::progress(scen.queries.len() as u64);
    for q in &scen.queries {
        pb.inc(1);
        let (start, goal) = q
            .cells(grid)
            .with_context(|| format!("{}:{}: outside the map", args.scen.display(), q.line))?;
        let ours = |r: Result<_, PlanError>, cost: Option<f64>| match r {
            Ok(_) => Ok(cost),
            Err(PlanError::NoPath(_)) => Ok(None),
            Err(e) => Err(anyhow::anyhow!("{}:{}: {e}", args.scen.display(), q.line)),
        };
        let mut lengths = [None; 4];
        let t = Instant::now();
        let r = jps.plan(grid, start, goal);
        seconds[0] += t.elapsed().as_secs_f64();
        lengths[0] = ours(r.map(|_| ()), jps.last_cost())?;
        let t = Instant::now();
        let r = astar.plan(grid, start, goal);
        seconds[1] += t.elapsed().as_secs_f64();
        lengths[1] = ours(r.map(|_| ()), astar.last_cost())?;
        let t = Instant::now();
        lengths[2] = pathfinding_astar(grid, start, goal);
        seconds[2] += t.elapsed().as_secs_f64();
        let t = Instant::now();
        lengths[3] = theirs.plan(start, goal);
        seconds[3] += t.elapsed().as_secs_f64();
        for (k, l) in lengths.iter().enumerate() {
            let right = match l {
                Some(l) => !q.unreachable() && scen.matches(*l, q.optimal),
                None => q.unreachable(),
            };
            wrong[k] += usize::from(!right);
        }
    }
    pb.finish_and_clear();
    let n = scen.queries.len();
    println!(
        "{}: {n} queries ({} unreachable)",
        args.scen.display(),
        scen.queries.iter().filter(|q| q.unreachable()).count()
    );
    println!(
        "{:<22} {:>10} {:>12} {:>12} {:>14}",
        "planner", "total ms", "us/query", "time / jps", "wrong lengths"
    );
    for k in 0..4 {
        println!(
            "{:<22} {:>10.2} {:>12.2} {:>12.2} {:>14}",
            NAMES[k],
            seconds[k] * 1e3,
            seconds[k] * 1e6 / n.max(1) as f64,
            seconds[k] / seconds[0].max(1e-12),
            wrong[k]
        );
    }
    Ok(if wrong[..3].iter().all(|&w| w == 0) {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// Refuses a scenario file whose queries name different maps: they would all run on one.
fn one_map(path: &std::path::Path, scen: &movingai::Scenario) -> Result<()> {
    let name = |q: &movingai::ScenQuery| {
        std::path::Path::new(&q.map)
            .file_name()
            .map(|n| n.to_os_string())
    };
    if let Some(first) = scen.queries.first() {
        if let Some(q) = scen.queries.iter().find(|q| name(q) != name(first)) {
            anyhow::bail!(
                "{}:{}: names the map `{}`, but line {} names `{}`; one run takes the queries of one map (split the file per map)",
                path.display(),
                q.line,
                q.map,
                first.line,
                first.map
            );
        }
    }
    Ok(())
}

/// The map named in the scenario's first query, looked for beside the scenario file.
fn default_map_path(scen_path: &std::path::Path, scen: &movingai::Scenario) -> Result<PathBuf> {
    let first = scen
        .queries
        .first()
        .with_context(|| format!("{} holds no queries; pass --map", scen_path.display()))?;
    let name = std::path::Path::new(&first.map)
        .file_name()
        .with_context(|| format!("{}:{}: empty map name", scen_path.display(), first.line))?;
    let dir = scen_path
        .parent()
        .unwrap_or_else(|| std::path::Path::new("."));
    let p = dir.join(name);
    if !p.exists() {
        anyhow::bail!(
            "{}: the map {} named by line {} is not beside it; pass --map",
            scen_path.display(),
            p.display(),
            first.line
        );
    }
    Ok(p)
}

/// What a planner that need not be optimal did over a scenario file.
#[derive(Default)]
struct SuboptimalReport {
    ratios: Vec<f64>,
    expanded_ratios: Vec<f64>,
    fallbacks: usize,
    missed: usize,
    false_paths: usize,
    queries: usize,
}

impl SuboptimalReport {
    fn add(
        &mut self,
        unreachable: bool,
        optimal: f64,
        length: Option<f64>,
        stats: SearchStats,
        conventional: usize,
    ) {
        self.queries += 1;
        self.fallbacks += stats.fallback_used as usize;
        match (unreachable, length) {
            (true, Some(_)) => self.false_paths += 1,
            (false, None) => self.missed += 1,
            (false, Some(l)) if optimal > 0.0 => self.ratios.push(l / optimal),
            _ => {}
        }
        if conventional > 0 {
            self.expanded_ratios
                .push(stats.expanded as f64 / conventional as f64);
        }
    }

    fn text(&self, name: &str) -> String {
        use std::fmt::Write as _;
        let median = |v: &[f64]| median(v).unwrap_or(f64::NAN);
        let worst = self.ratios.iter().copied().fold(f64::NAN, f64::max);
        let mean_exp = mean(&self.expanded_ratios).unwrap_or(0.0);
        let mut s = String::new();
        let _ = writeln!(s, "planner                      {name}");
        let _ = writeln!(s, "queries                      {}", self.queries);
        let _ = writeln!(
            s,
            "length / optimal             median {:.4}, worst {:.4}",
            median(&self.ratios),
            worst
        );
        let _ = writeln!(
            s,
            "expanded / conventional A*   median {:.3}, mean {:.3}",
            median(&self.expanded_ratios),
            mean_exp
        );
        let _ = writeln!(s, "fallback to 8 neighbours     {}", self.fallbacks);
        let _ = writeln!(s, "no path found (path exists)  {}", self.missed);
        let _ = writeln!(s, "path where none exists       {}", self.false_paths);
        s
    }
}
