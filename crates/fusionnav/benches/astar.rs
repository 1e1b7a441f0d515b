//! Speed of the conventional A* against the `pathfinding` crate's `astar` on the same queries.
//!
//! Queries: every 10th query of the Moving AI scenario files of `brc202d` (530 x 481, Dragon Age)
//! and `AR0011SR` (512 x 512, Baldur's Gate II) shipped in `tests/data/movingai/`.
//!
//! Both searches use the same graph: 8-connected, no corner cutting, Moving AI passability.
//! `pathfinding::prelude::astar` needs `Ord` costs, so its costs are `u64` fixed point in the units
//! fusionnav's A* uses inside (straight step `2^26`, diagonal `round(sqrt(2) * 2^26)`), with the
//! octile heuristic in the same units; it therefore finds paths of exactly the same length, which
//! the setup checks for every query. Its successors come from a fixed array on the stack, so no
//! successor list is allocated per node; passability is `OccupancyGrid::is_passable`.
//!
//! Besides criterion's groups (`astar/<map>`: time per batch of queries, throughput in queries;
//! `expansions/<map>`: our A* with throughput in expanded nodes), the setup prints a summary line
//! per map with the mean time per query of each, their ratio and our expansions per second.
//!
//! Run: `cargo bench -p fusionnav --bench astar`.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use fusionnav::global::astar::{AStar, AStarConfig, DIAG_UNITS, UNIT};
use fusionnav::global::GlobalPlanner;
use fusionnav::grid::{Cell, OccupancyGrid};
use fusionnav::io::movingai;
use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

const STRAIGHT: u64 = UNIT as u64;
const DIAGONAL: u64 = DIAG_UNITS as u64;

struct Case {
    name: &'static str,
    grid: OccupancyGrid,
    queries: Vec<(Cell, Cell)>,
}

fn load(name: &'static str, scen_file: &str) -> Case {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/movingai");
    let grid = movingai::read_map(&dir.join(format!("{name}.map"))).expect("map");
    let scen = movingai::read_scen(&dir.join(scen_file)).expect("scenario");
    let queries = scen
        .queries
        .iter()
        .step_by(10)
        .filter(|q| !q.unreachable())
        .map(|q| q.cells(&grid).expect("query inside the map"))
        .collect();
    Case {
        name,
        grid,
        queries,
    }
}

/// `pathfinding`'s A* on the same graph; returns the path and its fixed-point cost.
fn pathfinding_astar(grid: &OccupancyGrid, start: Cell, goal: Cell) -> Option<(Vec<Cell>, u64)> {
    let free = |x: i64, y: i64| grid.is_passable(x, y);
    pathfinding::prelude::astar(
        &start,
        |&c| {
            let (x, y) = (c.x as i64, c.y as i64);
            let mut out = [(Cell::default(), 0u64); 8];
            let mut n = 0;
            let e = free(x + 1, y);
            let w = free(x - 1, y);
            let no = free(x, y + 1);
            let s = free(x, y - 1);
            let mut add = |dx: i64, dy: i64, cost: u64| {
                out[n] = (Cell::new((x + dx) as u32, (y + dy) as u32), cost);
                n += 1;
            };
            if e {
                add(1, 0, STRAIGHT);
            }
            if w {
                add(-1, 0, STRAIGHT);
            }
            if no {
                add(0, 1, STRAIGHT);
            }
            if s {
                add(0, -1, STRAIGHT);
            }
            if e && no && free(x + 1, y + 1) {
                add(1, 1, DIAGONAL);
            }
            if w && no && free(x - 1, y + 1) {
                add(-1, 1, DIAGONAL);
            }
            if w && s && free(x - 1, y - 1) {
                add(-1, -1, DIAGONAL);
            }
            if e && s && free(x + 1, y - 1) {
                add(1, -1, DIAGONAL);
            }
            out.into_iter().take(n)
        },
        |&c| {
            let (dx, dy) = (c.x.abs_diff(goal.x) as u64, c.y.abs_diff(goal.y) as u64);
            let (lo, hi) = (dx.min(dy), dx.max(dy));
            hi * STRAIGHT + lo * (DIAGONAL - STRAIGHT)
        },
        |&c| c == goal,
    )
}

/// Length in cells of a cell path from its step counts.
fn length(cells: &[Cell]) -> f64 {
    cells
        .windows(2)
        .map(|w| {
            if w[0].x != w[1].x && w[0].y != w[1].y {
                std::f64::consts::SQRT_2
            } else {
                1.0
            }
        })
        .sum()
}

/// Checks that both planners find paths of the same length; returns our total expansions.
fn sanity_check(case: &Case) -> usize {
    let mut astar = AStar::new(AStarConfig::default());
    let mut expanded = 0;
    for &(s, g) in &case.queries {
        let ours = astar.plan(&case.grid, s, g).expect("our A* finds the path");
        expanded += ours.stats.expanded;
        let (path, cost) = pathfinding_astar(&case.grid, s, g).expect("pathfinding finds the path");
        let ours_cost = astar.last_cost().unwrap();
        assert!(
            (length(&path) - ours_cost).abs() <= 1e-9 * ours_cost.max(1.0),
            "{}: {s} -> {g}: pathfinding {} vs ours {ours_cost}",
            case.name,
            length(&path)
        );
        assert_eq!(cost, cost_units(&ours.cells), "{}: {s} -> {g}", case.name);
    }
    expanded
}

/// Fixed-point cost of a cell path.
fn cost_units(cells: &[Cell]) -> u64 {
    cells
        .windows(2)
        .map(|w| {
            if w[0].x != w[1].x && w[0].y != w[1].y {
                DIAGONAL
            } else {
                STRAIGHT
            }
        })
        .sum()
}

/// Mean wall time per query of `f` over all queries, best of `rounds` rounds.
fn time_per_query(case: &Case, rounds: usize, mut f: impl FnMut(Cell, Cell)) -> Duration {
    let mut best = Duration::MAX;
    for _ in 0..rounds {
        let t = Instant::now();
        for &(s, g) in &case.queries {
            f(s, g);
        }
        best = best.min(t.elapsed());
    }
    best / case.queries.len() as u32
}

fn bench(c: &mut Criterion) {
    for case in [
        load("brc202d", "brc202d.map.scen"),
        load("AR0011SR", "AR0011SR.map.scen"),
    ] {
        let expanded = sanity_check(&case);
        let mut astar = AStar::new(AStarConfig::default());
        let ours = time_per_query(&case, 3, |s, g| {
            black_box(astar.plan(&case.grid, s, g).ok());
        });
        let theirs = time_per_query(&case, 3, |s, g| {
            black_box(pathfinding_astar(&case.grid, s, g));
        });
        let per_query_expanded = expanded as f64 / case.queries.len() as f64;
        eprintln!(
            "summary {}: {} queries, {:.0} expansions/query; fusionnav {:.1} us/query, \
             pathfinding {:.1} us/query, ratio {:.2}x; fusionnav {:.1} M expansions/s",
            case.name,
            case.queries.len(),
            per_query_expanded,
            ours.as_secs_f64() * 1e6,
            theirs.as_secs_f64() * 1e6,
            theirs.as_secs_f64() / ours.as_secs_f64(),
            per_query_expanded / ours.as_secs_f64() / 1e6,
        );

        let mut group = c.benchmark_group(format!("astar/{}", case.name));
        group.sample_size(10);
        group.sampling_mode(SamplingMode::Flat);
        group.measurement_time(Duration::from_secs(8));
        group.throughput(Throughput::Elements(case.queries.len() as u64));
        group.bench_function("fusionnav", |b| {
            b.iter(|| {
                for &(s, g) in &case.queries {
                    black_box(astar.plan(&case.grid, s, g).ok());
                }
            })
        });
        group.bench_function("pathfinding", |b| {
            b.iter(|| {
                for &(s, g) in &case.queries {
                    black_box(pathfinding_astar(&case.grid, s, g));
                }
            })
        });
        group.finish();

        let mut group = c.benchmark_group(format!("expansions/{}", case.name));
        group.sample_size(10);
        group.sampling_mode(SamplingMode::Flat);
        group.measurement_time(Duration::from_secs(5));
        group.throughput(Throughput::Elements(expanded as u64));
        let mut astar = AStar::new(AStarConfig::default());
        group.bench_function("fusionnav", |b| {
            b.iter(|| {
                for &(s, g) in &case.queries {
                    black_box(astar.plan(&case.grid, s, g).ok());
                }
            })
        });
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
