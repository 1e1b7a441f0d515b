//! Measures the costmap: build time (the map and a 2x upsampled copy), local update time, and
//! the clearance of global paths with and without it.
//!
//! ```text
//! cargo run --release -p fusionnav --example costmap_measure -- MAP.yaml [ROBOT_RADIUS] [QUERIES]
//! ```

use fusionnav::global::{AStar, GlobalPlanner, ImprovedAStar, ImprovedConfig, Plan};
use fusionnav::grid::{
    Cell, CellState, Components, Costmap, CostmapConfig, DiagonalRule, DistanceField, OccupancyGrid,
};
use std::time::{Duration, Instant};

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn upsample(grid: &OccupancyGrid) -> OccupancyGrid {
    let (w, h) = (grid.width() * 2, grid.height() * 2);
    let mut out = OccupancyGrid::new(w, h, grid.resolution() / 2.0)
        .unwrap()
        .with_unknown_policy(grid.unknown_policy());
    for y in 0..h {
        for x in 0..w {
            out.set(Cell::new(x, y), grid.state(Cell::new(x / 2, y / 2)));
        }
    }
    out
}

fn build_time(grid: &OccupancyGrid, radius: f64) -> (Duration, Duration) {
    let params = CostmapConfig::default().resolve(radius, grid).unwrap();
    let build = median(
        (0..7)
            .map(|_| {
                let t = Instant::now();
                std::hint::black_box(Costmap::new(grid, params));
                t.elapsed()
            })
            .collect(),
    );
    let field = median(
        (0..7)
            .map(|_| {
                let t = Instant::now();
                std::hint::black_box(DistanceField::new(grid));
                t.elapsed()
            })
            .collect(),
    );
    (build, field)
}

fn clearance(field: &DistanceField, plan: &Plan) -> (f64, f64) {
    let d: Vec<f64> = plan.cells.iter().map(|&c| field.at(c)).collect();
    (
        d.iter().copied().fold(f64::INFINITY, f64::min),
        d.iter().sum::<f64>() / d.len() as f64,
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .expect("usage: costmap_measure MAP.yaml [RADIUS] [QUERIES]");
    let radius: f64 = args.get(2).map_or(0.25, |s| s.parse().unwrap());
    let queries: usize = args.get(3).map_or(20, |s| s.parse().unwrap());
    let grid = fusionnav::io::ros::read_map(std::path::Path::new(path)).unwrap();
    let params = CostmapConfig::default().resolve(radius, &grid).unwrap();
    println!(
        "map {path}: {} x {} = {} cells at {} m; robot radius {radius} m, inflation {} m, scaling {} /m, multiplier {}",
        grid.width(),
        grid.height(),
        grid.len(),
        grid.resolution(),
        params.inflation_radius,
        params.cost_scaling_factor,
        params.cost_travel_multiplier
    );
    let (b, f) = build_time(&grid, radius);
    println!(
        "build: costmap {:.2} ms (of which distance transform {:.2} ms), median of 7",
        b.as_secs_f64() * 1e3,
        f.as_secs_f64() * 1e3
    );
    let up = upsample(&grid);
    let (b2, f2) = build_time(&up, radius);
    println!(
        "build 2x upsampled ({} cells): costmap {:.2} ms (distance transform {:.2} ms)",
        up.len(),
        b2.as_secs_f64() * 1e3,
        f2.as_secs_f64() * 1e3
    );

    let costmap = Costmap::new(&grid, params);
    let blocked = costmap.blocked_grid(&grid);
    let comps = Components::new(&blocked, DiagonalRule::NoCornerCutting);
    let free: Vec<usize> = (0..grid.len())
        .filter(|&i| !blocked.is_blocked_index(i))
        .collect();
    let mut s = 42u64;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        free[(s >> 33) as usize % free.len()]
    };

    // Local update: a 0.5 m x 0.5 m box of new obstacle cells, as a scan might add.
    let mut updates = Vec::new();
    for _ in 0..20 {
        let c = grid.cell_of(next());
        let side = (0.5 / grid.resolution()).round() as u32;
        let mut g2 = grid.clone();
        let mut changed = Vec::new();
        for y in c.y..(c.y + side).min(grid.height()) {
            for x in c.x..(c.x + side).min(grid.width()) {
                if g2.state(Cell::new(x, y)) == CellState::Free {
                    g2.set(Cell::new(x, y), CellState::Occupied);
                    changed.push(Cell::new(x, y));
                }
            }
        }
        let mut cm = costmap.clone();
        let t = Instant::now();
        cm.update(&g2, &changed).unwrap();
        updates.push(t.elapsed());
    }
    println!(
        "local update (0.5 m box of new obstacles): median {:.3} ms, max {:.3} ms over 20",
        median(updates.clone()).as_secs_f64() * 1e3,
        updates.iter().max().unwrap().as_secs_f64() * 1e3
    );

    let field = DistanceField::new(&grid);
    let mut pairs = Vec::new();
    while pairs.len() < queries {
        let (a, b) = (next(), next());
        if a != b && comps.connected(a, b) {
            pairs.push((grid.cell_of(a), grid.cell_of(b)));
        }
    }
    let mut planners: Vec<(&str, Box<dyn GlobalPlanner>)> = vec![
        ("astar", Box::new(AStar::default())),
        ("improved", Box::new(ImprovedAStar::default())),
        (
            "improved-paper",
            Box::new(ImprovedAStar::new(ImprovedConfig::paper())),
        ),
        (
            "clearance",
            Box::new(fusionnav::global::ClearanceAStar::new(1.0)),
        ),
    ];
    println!("clearance of path cells over {queries} queries (m): min of mins, mean of means; length ratio costmap/plain");
    for (name, p) in &mut planners {
        let (mut min0, mut mean0, mut min1, mut mean1, mut len0, mut len1) =
            (f64::INFINITY, 0.0, f64::INFINITY, 0.0, 0.0, 0.0);
        let (mut t0, mut t1) = (Duration::ZERO, Duration::ZERO);
        for &(a, b) in &pairs {
            let plain = p.plan(&grid, a, b).unwrap();
            let costed = p.plan_on_costmap(&grid, &costmap, a, b).unwrap();
            t0 += plain.stats.planning_time;
            t1 += costed.stats.planning_time;
            let (m0, e0) = clearance(&field, &plain);
            let (m1, e1) = clearance(&field, &costed);
            min0 = min0.min(m0);
            min1 = min1.min(m1);
            mean0 += e0 / queries as f64;
            mean1 += e1 / queries as f64;
            len0 += plain.metrics(grid.resolution()).length;
            len1 += costed.metrics(grid.resolution()).length;
        }
        println!(
            "  {name:15} plain: min {min0:.3} mean {mean0:.3} ({:.1} ms/query) | costmap: min {min1:.3} mean {mean1:.3} ({:.1} ms/query) | length x{:.3}",
            t0.as_secs_f64() * 1e3 / queries as f64,
            t1.as_secs_f64() * 1e3 / queries as f64,
            len1 / len0
        );
    }
}
