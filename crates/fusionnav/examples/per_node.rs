//! Time per expanded node of the improved A* against the conventional A*, on every query of the
//! Moving AI files in `tests/data/movingai` (or every `--step`-th), measured as the planners
//! benchmark measures it (`cargo bench -p fusionnav-cli --bench planners`): the whole `plan`
//! call's time over the expansions it reports. Also a load-independent measure: run under
//! `valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*run_queries*'` once per
//! planner and divide the instructions by the expansions printed.
//!
//! ```text
//! cargo run --release -p fusionnav --example per_node -- [time|dump|walled] [astar|improved|paper|both] [STEP]
//! ```
//! `dump` prints every query's expansions, pushes and waypoints (to check that a change keeps the
//! results bit-identical); `time` (the default) prints the totals; `walled` times the planners
//! on the 4096 x 4096 open map whose goal is walled off, as the planners bench does.

use fusionnav::global::{AStar, GlobalPlanner, ImprovedAStar, ImprovedConfig, Plan, PlanError};
use fusionnav::grid::stress::walled_off_goal;
use fusionnav::grid::{Cell, OccupancyGrid};
use fusionnav::io::movingai;
use std::path::Path;
use std::time::Instant;

type Queries = Vec<(OccupancyGrid, Vec<(Cell, Cell)>)>;

fn load(step: usize) -> Queries {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/movingai");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("data folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "scen"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|f| {
            let scen = movingai::read_scen(f).expect("scenario");
            let name = scen.queries[0].map.replace('\\', "/");
            let map = dir.join(Path::new(&name).file_name().expect("map name"));
            let grid = movingai::read_map(&map).expect("map");
            let queries = scen
                .queries
                .iter()
                .step_by(step)
                .map(|q| q.cells(&grid).expect("inside"))
                .collect();
            (grid, queries)
        })
        .collect()
}

/// Every query once: (seconds, expansions, results).
#[inline(never)]
fn run_queries(
    p: &mut dyn GlobalPlanner,
    cases: &Queries,
    keep: bool,
) -> (f64, usize, Vec<Result<Plan, PlanError>>) {
    let (mut t, mut n, mut out) = (0.0, 0usize, Vec::new());
    for (grid, queries) in cases {
        for &(s, g) in queries {
            let t0 = Instant::now();
            let r = p.plan(grid, s, g);
            t += t0.elapsed().as_secs_f64();
            n += match &r {
                Ok(p) => p.stats.expanded,
                Err(PlanError::NoPath(s)) => s.expanded,
                Err(_) => 0,
            };
            if keep {
                out.push(r);
            }
        }
    }
    (t, n, out)
}

fn planner(name: &str) -> Box<dyn GlobalPlanner> {
    match name {
        "astar" => Box::new(AStar::default()),
        "improved" => Box::new(ImprovedAStar::new(ImprovedConfig::default())),
        "paper" => Box::new(ImprovedAStar::new(ImprovedConfig::paper())),
        other => panic!("unknown planner {other}"),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mode = args.first().map_or("time", String::as_str);
    let which = args.get(1).map_or("both", String::as_str);
    let step = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    if mode == "walled" {
        let (grid, s, g) = walled_off_goal(4096);
        for name in ["astar", "improved"] {
            if which != "both" && which != name {
                continue;
            }
            let mut p = planner(name);
            let t0 = Instant::now();
            let first = p.plan(&grid, s, g);
            let t1 = t0.elapsed();
            let t0 = Instant::now();
            let again = p.plan(&grid, s, g);
            let t2 = t0.elapsed();
            assert!(first.is_err() && again.is_err());
            println!(
                "walled-off 4096 x 4096: {name:<8} first query {:>9.1} ms, again {:>9.3} ms",
                t1.as_secs_f64() * 1e3,
                t2.as_secs_f64() * 1e3
            );
        }
        return;
    }
    let cases = load(step);
    let names: Vec<&str> = if which == "both" {
        vec!["astar", "improved"]
    } else {
        vec![which]
    };
    if mode == "dump" {
        for name in names {
            let mut p = planner(name);
            let (_, _, out) = run_queries(p.as_mut(), &cases, true);
            for r in out {
                match r {
                    Ok(plan) => println!(
                        "{name} ok {} {} {} {} {} {:?}",
                        plan.stats.expanded,
                        plan.stats.pushed,
                        plan.stats.fallback_used,
                        plan.stats.detour_guard_used,
                        plan.cells.len(),
                        plan.waypoints
                    ),
                    Err(e) => println!("{name} err {e}"),
                }
            }
        }
        return;
    }
    if names.len() == 2 {
        // As the planners bench does: the two planners take turns, query by query.
        for round in 0..3 {
            let (mut a, mut b) = (planner(names[0]), planner(names[1]));
            let (mut t, mut n) = ([0.0; 2], [0usize; 2]);
            for (grid, queries) in &cases {
                for &(s, g) in queries {
                    for (k, p) in [a.as_mut(), b.as_mut()].into_iter().enumerate() {
                        let t0 = Instant::now();
                        let r = p.plan(grid, s, g);
                        t[k] += t0.elapsed().as_secs_f64();
                        n[k] += r.map_or(0, |p| p.stats.expanded);
                    }
                }
            }
            let per = [t[0] / n[0] as f64, t[1] / n[1] as f64];
            println!(
                "round {round}: {} {:.1} ns/node ({:.1} ms), {} {:.1} ns/node ({:.1} ms), ratio {:.3}",
                names[0],
                per[0] * 1e9,
                t[0] * 1e3,
                names[1],
                per[1] * 1e9,
                t[1] * 1e3,
                per[1] / per[0]
            );
        }
        return;
    }
    let mut per = Vec::new();
    for name in &names {
        let mut p = planner(name);
        let (t, n, _) = run_queries(p.as_mut(), &cases, false);
        println!(
            "{name}: {:.1} ms, {n} expansions, {:.1} ns per expanded node",
            t * 1e3,
            t / n as f64 * 1e9
        );
        per.push(t / n as f64);
    }
    if per.len() == 2 {
        println!("ratio {:.3}", per[1] / per[0]);
    }
}
