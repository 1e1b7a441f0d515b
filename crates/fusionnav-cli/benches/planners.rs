//! Our Jump Point Search, our A*, the `pathfinding` crate's A* and the `grid_pathfinding` crate's
//! JPS side by side on the same queries: every query of every Moving AI scenario file in
//! `crates/fusionnav/tests/data/movingai/`, each length checked against the file's optimal one.
//! Also the improved A*'s time per expanded node against the conventional A*'s, and all three of
//! ours on a 4096 x 4096 open map whose goal is walled off (built here).
//!
//! The setup prints `summary` lines (totals over all files, best of three interleaved rounds, and
//! the ratios); criterion then times every 10th query per planner (`planners/<planner>`).
//!
//! Run: `cargo bench -p fusionnav-cli --bench planners`.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

#[path = "../src/baselines.rs"]
#[allow(dead_code, unused_imports)]
mod baselines;

use baselines::{pathfinding_astar, GridPathfindingJps};
use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use fusionnav::global::{AStar, GlobalPlanner, ImprovedAStar, ImprovedConfig, JumpPointSearch};
use fusionnav::grid::stress::walled_off_goal;
use fusionnav::grid::{Cell, OccupancyGrid};
use fusionnav::io::movingai;
use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

struct Case {
    grid: OccupancyGrid,
    theirs: GridPathfindingJps,
    /// Start, goal, optimal length (`None`: unreachable).
    queries: Vec<(Cell, Cell, Option<f64>)>,
    scen: movingai::Scenario,
}

fn cases() -> Vec<Case> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fusionnav/tests/data/movingai");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("data folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "scen"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|f| {
            let scen = movingai::read_scen(&f).expect("scenario");
            let name = scen.queries[0].map.replace('\\', "/");
            let map = dir.join(Path::new(&name).file_name().expect("map name"));
            let grid = movingai::read_map(&map).expect("map");
            let queries = scen
                .queries
                .iter()
                .map(|q| {
                    let (s, g) = q.cells(&grid).expect("inside");
                    (s, g, (!q.unreachable()).then_some(q.optimal))
                })
                .collect();
            Case {
                theirs: GridPathfindingJps::new(&grid),
                grid,
                queries,
                scen,
            }
        })
        .collect()
}

const NAMES: [&str; 4] = ["jps", "astar", "pathfinding::astar", "grid_pathfinding JPS"];

/// Runs planner `k` on one query: its length.
fn run(
    k: usize,
    case: &Case,
    jps: &mut JumpPointSearch,
    astar: &mut AStar,
    s: Cell,
    g: Cell,
) -> Option<f64> {
    match k {
        0 => jps.plan(&case.grid, s, g).ok().and(jps.last_cost()),
        1 => astar.plan(&case.grid, s, g).ok().and(astar.last_cost()),
        2 => pathfinding_astar(&case.grid, s, g),
        _ => case.theirs.plan(s, g),
    }
}

fn bench(c: &mut Criterion) {
    let cases = cases();
    let mut jps = JumpPointSearch::default();
    let mut astar = AStar::default();
    // Lengths: ours and pathfinding's must be optimal; grid_pathfinding's are counted.
    let mut wrong = [0usize; 4];
    let mut queries = 0usize;
    for case in &cases {
        for &(s, g, optimal) in &case.queries {
            queries += 1;
            for (k, w) in wrong.iter_mut().enumerate() {
                let l = run(k, case, &mut jps, &mut astar, s, g);
                let right = match (l, optimal) {
                    (Some(l), Some(o)) => case.scen.matches(l, o),
                    (None, None) => true,
                    _ => false,
                };
                *w += usize::from(!right);
            }
        }
    }
    assert_eq!(wrong[..3], [0, 0, 0], "{} queries", queries);
    // Totals, best of three rounds; within a round the planners take turns per file.
    let mut best = [Duration::MAX; 4];
    for _ in 0..3 {
        let mut total = [Duration::ZERO; 4];
        for case in &cases {
            for (k, t) in total.iter_mut().enumerate() {
                let t0 = Instant::now();
                for &(s, g, _) in &case.queries {
                    black_box(run(k, case, &mut jps, &mut astar, s, g));
                }
                *t += t0.elapsed();
            }
        }
        for k in 0..4 {
            best[k] = best[k].min(total[k]);
        }
    }
    eprintln!(
        "summary: {queries} queries of {} Moving AI files (every query, lengths checked)",
        cases.len()
    );
    for k in 0..4 {
        eprintln!(
            "summary: {:<22} {:>9.1} ms  {:>6.2}x jps's time  {:>5} wrong lengths",
            NAMES[k],
            best[k].as_secs_f64() * 1e3,
            best[k].as_secs_f64() / best[0].as_secs_f64(),
            wrong[k]
        );
    }

    // The improved A* per expanded node against the conventional A*.
    let mut improved = ImprovedAStar::new(ImprovedConfig::default());
    let (mut t_imp, mut n_imp, mut t_ast, mut n_ast) = (0.0, 0usize, 0.0, 0usize);
    for case in &cases {
        for &(s, g, _) in &case.queries {
            let t0 = Instant::now();
            let r = astar.plan(&case.grid, s, g);
            t_ast += t0.elapsed().as_secs_f64();
            n_ast += r.map_or(0, |p| p.stats.expanded);
            let t0 = Instant::now();
            let r = improved.plan(&case.grid, s, g);
            t_imp += t0.elapsed().as_secs_f64();
            n_imp += r.map_or(0, |p| p.stats.expanded);
        }
    }
    let (per_imp, per_ast) = (t_imp / n_imp as f64, t_ast / n_ast as f64);
    eprintln!(
        "summary: per expanded node: improved {:.1} ns, astar {:.1} ns, ratio {:.2}x (whole queries: improved {:.1} ms, astar {:.1} ms)",
        per_imp * 1e9,
        per_ast * 1e9,
        per_imp / per_ast,
        t_imp * 1e3,
        t_ast * 1e3
    );

    // The walled-off 4096 x 4096 map: first query (the per-grid set-up included), then a
    // second one on the same grid.
    let (grid, s, g) = walled_off_goal(4096);
    let planners: [(&str, Box<dyn GlobalPlanner>); 3] = [
        ("astar", Box::new(AStar::default())),
        ("improved", Box::new(ImprovedAStar::default())),
        ("jps", Box::new(JumpPointSearch::default())),
    ];
    for (name, mut p) in planners {
        let t0 = Instant::now();
        let r = p.plan(&grid, s, g);
        let first = t0.elapsed();
        let t0 = Instant::now();
        let again = p.plan(&grid, s, g);
        let second = t0.elapsed();
        assert!(r.is_err() && again.is_err());
        eprintln!(
            "summary: walled-off 4096 x 4096: {name:<8} first query {:>9.1} ms, again {:>9.3} ms",
            first.as_secs_f64() * 1e3,
            second.as_secs_f64() * 1e3
        );
    }

    let mut group = c.benchmark_group("planners");
    group.sample_size(10);
    group.sampling_mode(SamplingMode::Flat);
    group.measurement_time(Duration::from_secs(5));
    let tenth = |case: &Case| case.queries.iter().step_by(10).count() as u64;
    group.throughput(Throughput::Elements(cases.iter().map(tenth).sum()));
    for (k, name) in NAMES.iter().enumerate() {
        group.bench_function(*name, |b| {
            b.iter(|| {
                for case in &cases {
                    for &(s, g, _) in case.queries.iter().step_by(10) {
                        black_box(run(k, case, &mut jps, &mut astar, s, g));
                    }
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
