//! `fusionnav scen FILE.scen`: every query of a Moving AI scenario against its optimal length.

use crate::args::{MapArgs, PlannerArg, ScenArgs, UnknownArg};
use crate::baselines::{pathfinding_astar, GridPathfindingJps};
use crate::config::{build_planner, diagonal_rule, search_limits, RunConfig};
use anyhow::{Context, Result};
use fusionnav::global::astar::{AStar, AStarConfig};
use fusionnav::global::GlobalPlanner;
use fusionnav::global::JumpPointSearch;
use fusionnav::global::{polyline_length_cells, PlanError};
use fusionnav::grid::OccupancyGrid;
use fusionnav::io::movingai;
use fusionnav_experiments::stats::{mean, median};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// One query's result: the items of `scen --json` and of its shards.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct QueryRecord {
    index: usize,
    line: usize,
    start: [u32; 2],
    goal: [u32; 2],
    optimal: Option<f64>,
    length: Option<f64>,
    expanded: usize,
    /// Expansions of the conventional A* (octile, same diagonal rule), for planners that need
    /// not be optimal.
    conventional_expanded: Option<usize>,
    micros: f64,
    ok: bool,
    fallback_used: bool,
    detour_guard_used: bool,
    /// The search bound that stopped the planner, when one did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    limit: Option<String>,
}

/// What a `scen` run was run on: equal in every shard of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScenInputs {
    scen: PathBuf,
    map: PathBuf,
    planner: String,
    /// Checked against the optimal lengths (pass/fail) rather than summarised as ratios.
    optimal_planner: bool,
    queries: usize,
}

pub fn run(args: &ScenArgs, cfg: &RunConfig) -> Result<ExitCode> {
    let mut planner = build_planner(&args.planner)?;
    if args.compare && (planner.name() != "astar" || args.planner.diagonal.is_some()) {
        anyhow::bail!("--compare runs its own four planners: drop --planner, --diagonal and the planner options");
    }
    let scen = movingai::read_scen(&args.scen)?;
    one_map(&args.scen, &scen)?;
    let map_path = match &args.map {
        Some(p) => p.clone(),
        None => default_map_path(&args.scen, &scen)?,
    };
    let map = cfg.load_map(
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
    let optimal_planner = args.planner.planner != PlannerArg::Improved;
    let mut reference = AStar::new(AStarConfig {
        diagonal: diagonal_rule(args.planner.diagonal),
        ..AStarConfig::default()
    });
    let inputs = ScenInputs {
        scen: args.scen.clone(),
        map: map_path,
        planner: planner.name().to_string(),
        optimal_planner,
        queries: scen.queries.len(),
    };
    let range = args
        .sweep
        .shard
        .map_or(0..scen.queries.len(), |s| s.range(scen.queries.len()));
    let mut records = Vec::with_capacity(range.len());
    let pb = super::progress(range.len() as u64);
    for index in range {
        let q = &scen.queries[index];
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
        let conventional_expanded = if optimal_planner {
            None
        } else {
            Some(match reference.plan(&map.grid, start, goal) {
                Ok(p) => p.stats.expanded,
                Err(PlanError::NoPath(s)) => s.expanded,
                Err(e) => anyhow::bail!(
                    "{}:{}: {}",
                    args.scen.display(),
                    q.line,
                    super::plan_error_text(&e, &map)
                ),
            })
        };
        records.push(QueryRecord {
            index,
            line: q.line,
            start: [q.start.0, q.start.1],
            goal: [q.goal.0, q.goal.1],
            optimal: (!q.unreachable()).then_some(q.optimal),
            length,
            expanded: stats.expanded,
            conventional_expanded,
            micros: if args.sweep.no_timings {
                0.0
            } else {
                stats.planning_time.as_secs_f64() * 1e6
            },
            ok,
            fallback_used: stats.fallback_used,
            detour_guard_used: stats.detour_guard_used,
            limit: limit.map(|hit| hit.to_string()),
        });
    }
    pb.finish_and_clear();
    if let Some(shard) = args.sweep.shard {
        super::shard::print_shard("scen", shard, inputs.queries, &inputs, &records)?;
        return Ok(ExitCode::SUCCESS);
    }
    report(&inputs, &records, args.json, args.jsonl)
}

/// Prints the report of a run's records (a single run's, or its merged shards'): one JSON
/// object, JSON lines, or text; exit code 1 when an optimal planner missed an optimum.
pub fn report(
    inputs: &ScenInputs,
    records: &[QueryRecord],
    json: bool,
    jsonl: bool,
) -> Result<ExitCode> {
    let passed = records.iter().filter(|r| r.ok).count();
    let failed = records.len() - passed;
    let mut summary = SuboptimalReport::default();
    for r in records {
        if let Some(conventional) = r.conventional_expanded {
            summary.add(r, conventional);
        }
    }
    let expanded_total: usize = records.iter().map(|r| r.expanded).sum();
    let micros_total: f64 = records.iter().map(|r| r.micros).sum();
    let n = records.len();
    let timing = if micros_total > 0.0 {
        format!(
            "{:.1} ms planning in all, {:.1} us per query, {:.2} M expansions/s",
            micros_total / 1e3,
            micros_total / n.max(1) as f64,
            expanded_total as f64 / micros_total
        )
    } else {
        "timings omitted".to_string()
    };
    eprintln!(
        "{}: {} queries with {} on {}; {timing}",
        inputs.scen.display(),
        n,
        inputs.planner,
        inputs.map.display(),
    );
    if json {
        let v = serde_json::json!({
            "inputs": inputs,
            "passed": passed,
            "failed": failed,
            "summary": (!inputs.optimal_planner).then(|| summary.json()),
            "queries": records,
        });
        println!("{}", serde_json::to_string(&v)?);
    } else if jsonl {
        for r in records {
            println!("{}", serde_json::to_string(r)?);
        }
    } else if inputs.optimal_planner {
        for r in records.iter().filter(|r| !r.ok) {
            println!(
                "line {}: start ({}, {}) goal ({}, {}): optimal {} got {}",
                r.line,
                r.start[0],
                r.start[1],
                r.goal[0],
                r.goal[1],
                r.optimal.map_or("no path".to_string(), |o| o.to_string()),
                match (r.length, &r.limit) {
                    (Some(l), _) => format!("{l:.8}"),
                    (None, Some(hit)) => format!("nothing: the search stopped at its {hit}"),
                    (None, None) => "no path".to_string(),
                }
            );
        }
    }
    // With --jsonl stdout holds only JSON lines: the summary goes to stderr.
    if !inputs.optimal_planner {
        if jsonl {
            eprint!("{}", summary.text(&inputs.planner));
        } else if !json {
            print!("{}", summary.text(&inputs.planner));
        }
        return Ok(ExitCode::SUCCESS);
    }
    let unreachable_reported = records
        .iter()
        .filter(|r| r.optimal.is_none() && r.ok)
        .count();
    if jsonl {
        eprintln!("{unreachable_reported} unreachable pairs reported as no path");
        eprintln!("{passed} passed, {failed} failed");
    } else if !json {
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
    let limits = search_limits(&args.planner)?;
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

/// `fusionnav merge` of `scen` shards.
pub fn merged(
    inputs: serde_json::Value,
    items: Vec<serde_json::Value>,
    json: bool,
) -> Result<ExitCode> {
    let inputs: ScenInputs = serde_json::from_value(inputs).context("the shards' inputs")?;
    let records: Vec<QueryRecord> = super::shard::typed(items)?;
    report(&inputs, &records, json, false)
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
    guards: usize,
    missed: usize,
    false_paths: usize,
    queries: usize,
}

impl SuboptimalReport {
    fn add(&mut self, r: &QueryRecord, conventional: usize) {
        self.queries += 1;
        self.fallbacks += r.fallback_used as usize;
        self.guards += r.detour_guard_used as usize;
        match (r.optimal, r.length) {
            (None, Some(_)) => self.false_paths += 1,
            (Some(_), None) => self.missed += 1,
            (Some(o), Some(l)) if o > 0.0 => self.ratios.push(l / o),
            _ => {}
        }
        if conventional > 0 {
            self.expanded_ratios
                .push(r.expanded as f64 / conventional as f64);
        }
    }

    fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "queries": self.queries,
            "length_ratio_median": median(&self.ratios),
            "length_ratio_worst": self.ratios.iter().copied().reduce(f64::max),
            "expanded_ratio_median": median(&self.expanded_ratios),
            "expanded_ratio_mean": mean(&self.expanded_ratios),
            "fallback_used": self.fallbacks,
            "detour_guard_used": self.guards,
            "missed": self.missed,
            "false_paths": self.false_paths,
        })
    }

    fn text(&self, name: &str) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let median = |v: &[f64]| median(v).unwrap_or(f64::NAN);
        let worst = self.ratios.iter().copied().fold(f64::NAN, f64::max);
        let mean_exp = mean(&self.expanded_ratios).unwrap_or(0.0);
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
        let _ = writeln!(s, "detour guard used            {}", self.guards);
        let _ = writeln!(s, "no path found (path exists)  {}", self.missed);
        let _ = writeln!(s, "path where none exists       {}", self.false_paths);
        s
    }
}
