//! `fusionnav scen FILE.scen`: every query of a Moving AI scenario against its optimal length.

use super::{build_planner, diagonal_rule, load_map};
use crate::args::{MapArgs, PlannerArg, ScenArgs, UnknownArg};
use anyhow::{Context, Result};
use fusionnav::experiment::stats::{mean, median};
use fusionnav::global::astar::{AStar, AStarConfig};
use fusionnav::global::{polyline_length_cells, PlanError};
use fusionnav::global::{GlobalPlanner, SearchStats};
use fusionnav::io::movingai;
use std::path::PathBuf;
use std::process::ExitCode;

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
    let mut planner = build_planner(&args.planner)?;
    let optimal_planner = args.planner.planner != PlannerArg::Improved;
    let mut reference = AStar::new(AStarConfig {
        diagonal: diagonal_rule(args.planner.diagonal),
        ..AStarConfig::default()
    });
    let mut report = SuboptimalReport::default();
    let (mut passed, mut failed) = (0usize, 0usize);
    let (mut expanded_total, mut micros_total) = (0usize, 0f64);
    let pb = super::progress(scen.queries.len() as u64);
    for (index, q) in scen.queries.iter().enumerate() {
        pb.inc(1);
        let start = movingai::cell_of(&map.grid, q.start.0, q.start.1).with_context(|| {
            format!("{}:{}: start outside the map", args.scen.display(), q.line)
        })?;
        let goal = movingai::cell_of(&map.grid, q.goal.0, q.goal.1)
            .with_context(|| format!("{}:{}: goal outside the map", args.scen.display(), q.line))?;
        let (length, stats) = match planner.plan(&map.grid, start, goal) {
            Ok(p) => (Some(polyline_length_cells(&p.waypoints)), p.stats),
            Err(PlanError::NoPath(s)) => (None, s),
            Err(e) => anyhow::bail!(
                "{}:{}: {}",
                args.scen.display(),
                q.line,
                super::plan_error_text(&e, &map)
            ),
        };
        let ok = match length {
            Some(l) => !q.unreachable() && scen.matches(l, q.optimal),
            None => q.unreachable(),
        };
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
                length.map_or("no path".to_string(), |l| format!("{l:.8}"))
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
        eprintln!("{passed} passed, {failed} failed");
    } else {
        println!("{passed} passed, {failed} failed");
    }
    Ok(if failed == 0 {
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
