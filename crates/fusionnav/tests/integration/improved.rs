//! Integration tests: the paper's improved A* and the smoothers.
//!
//! - Table 1 (six-neighbour pruning) row by row, with the sector edges exact;
//! - the obstacle ratio P(n) of eq. 14 against a brute-force count on random grids;
//! - with every module off the improved A* gives the conventional A*'s length; with any switches
//!   on, its path minimises `length + w * turns` over the (pruned) graph, checked against a
//!   brute-force Dijkstra over (cell, heading) states;
//! - with the fallback on it finds a path exactly when the conventional A* does;
//! - both smoothers keep start and goal, never lengthen the path, never collide on the inflated
//!   map (beyond the input path's own cells) and never squeeze between diagonal obstacles;
//! - determinism.

use fusionnav::global::astar::{AStar, AStarConfig, Heuristic};
use fusionnav::global::improved::{ImprovedAStar, ImprovedConfig};
use fusionnav::global::pruning::{discarded_directions, kept_directions, sector};
use fusionnav::global::smoothing::{clearance_grid, supercover, Smoothing};
use fusionnav::global::{polyline_length_cells, GlobalPlanner, PlanError};
use fusionnav::grid::{Cell, CellState, DiagonalRule, Direction, ObstacleCounts, OccupancyGrid};
use proptest::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

const RULES: [DiagonalRule; 3] = [
    DiagonalRule::NoCornerCutting,
    DiagonalRule::OneFree,
    DiagonalRule::Any,
];

/// A grid from text rows, top row first: `#` occupied, anything else free.
fn grid(rows: &[&str]) -> OccupancyGrid {
    let h = rows.len() as u32;
    let w = rows[0].len() as u32;
    let mut g = OccupancyGrid::new(w, h, 1.0).unwrap();
    for (r, row) in rows.iter().enumerate() {
        for (x, ch) in row.chars().enumerate() {
            if ch == '#' {
                g.set(Cell::new(x as u32, h - 1 - r as u32), CellState::Occupied);
            }
        }
    }
    g
}

/// A random grid with a start and a goal, both made free.
fn arb_case(max: u32) -> impl Strategy<Value = (OccupancyGrid, Cell, Cell)> {
    (1u32..=max, 1u32..=max, 0.0f64..0.5)
        .prop_flat_map(|(w, h, density)| {
            let n = (w * h) as usize;
            (
                Just(w),
                Just(h),
                prop::collection::vec(prop::bool::weighted(density), n),
                0..n,
                0..n,
            )
        })
        .prop_map(|(w, h, blocked, s, g)| {
            let states = blocked
                .iter()
                .map(|&b| {
                    if b {
                        CellState::Occupied
                    } else {
                        CellState::Free
                    }
                })
                .collect();
            let mut grid = OccupancyGrid::from_states(w, h, 1.0, states).unwrap();
            let (start, goal) = (grid.cell_of(s), grid.cell_of(g));
            grid.set(start, CellState::Free);
            grid.set(goal, CellState::Free);
            (grid, start, goal)
        })
}

/// The direction of each step of a cell path.
fn steps(cells: &[Cell]) -> Vec<Direction> {
    cells
        .windows(2)
        .map(|w| {
            let (dx, dy) = (w[1].x as i32 - w[0].x as i32, w[1].y as i32 - w[0].y as i32);
            Direction::from_delta(dx, dy).expect("8-adjacent step")
        })
        .collect()
}

/// `length + w * turns` of a cell path (turns = direction changes between steps).
fn turn_cost(cells: &[Cell], w: f64) -> f64 {
    let s = steps(cells);
    let turns = s.windows(2).filter(|p| p[0] != p[1]).count();
    s.iter().map(|d| d.cost()).sum::<f64>() + w * turns as f64
}

/// Brute force: the least `length + w * turns` from `start` to `goal` over (cell, heading)
/// states, optionally only along Table 1's directions. Plain Dijkstra with integer-scaled keys.
fn brute_min_cost(
    grid: &OccupancyGrid,
    rule: DiagonalRule,
    start: Cell,
    goal: Cell,
    prune: bool,
    w: f64,
) -> Option<f64> {
    let n = grid.len();
    let mut best = vec![f64::INFINITY; n * 9];
    // State: cell * 9 + heading (8 = none, the start).
    let key = |c: f64| (c * 1e9).round() as u64;
    let mut heap = BinaryHeap::new();
    let s0 = grid.index(start) * 9 + 8;
    best[s0] = 0.0;
    heap.push(Reverse((0u64, s0)));
    while let Some(Reverse((k, s))) = heap.pop() {
        let g = best[s];
        if key(g) != k {
            continue;
        }
        let cell = grid.cell_of(s / 9);
        if cell == goal {
            return Some(g);
        }
        let heading = s % 9;
        let kept = if prune {
            kept_directions(sector(cell, goal)).to_vec()
        } else {
            Direction::ALL.to_vec()
        };
        for d in kept {
            if let Some(next) = grid.step(cell, d, rule) {
                let turn = if heading != 8 && heading != d.index() {
                    w
                } else {
                    0.0
                };
                let ns = grid.index(next) * 9 + d.index();
                let ng = g + d.cost() + turn;
                if ng < best[ns] - 1e-12 {
                    best[ns] = ng;
                    heap.push(Reverse((key(ng), ns)));
                }
            }
        }
    }
    None
}

fn check_grid_path(
    grid: &OccupancyGrid,
    rule: DiagonalRule,
    start: Cell,
    goal: Cell,
    cells: &[Cell],
) {
    assert_eq!(cells.first(), Some(&start));
    assert_eq!(cells.last(), Some(&goal));
    for (w, d) in cells.windows(2).zip(steps(cells)) {
        assert_eq!(
            grid.step(w[0], d, rule),
            Some(w[1]),
            "step {} -> {}",
            w[0],
            w[1]
        );
    }
}

#[test]
fn table_1_for_every_sector_including_the_edges() {
    use Direction::*;
    // Table 1, row by row: retained and discarded directions.
    let table: [([Direction; 6], [Direction; 2]); 8] = [
        ([E, NE, N, NW, S, SE], [W, SW]),
        ([E, NE, N, NW, W, SE], [SW, S]),
        ([E, NE, N, NW, W, SW], [S, SE]),
        ([NE, N, NW, W, SW, S], [E, SE]),
        ([N, NW, W, SW, S, SE], [E, NE]),
        ([E, NW, W, SW, S, SE], [NE, N]),
        ([E, NE, W, SW, S, SE], [N, NW]),
        ([E, NE, N, SW, S, SE], [NW, W]),
    ];
    let o = Cell::new(20, 20);
    let at = |dx: i64, dy: i64| Cell::new((20 + dx) as u32, (20 + dy) as u32);
    for (k, (kept, discarded)) in table.iter().enumerate() {
        assert_eq!(&kept_directions(k), kept, "row {k}");
        assert_eq!(&discarded_directions(k), discarded, "row {k}");
        // The row's lower edge (45 k degrees exactly) and points strictly inside it.
        let (ex, ey) = Direction::from_index(k).delta();
        for r in 1..=7i64 {
            assert_eq!(
                sector(o, at(ex as i64 * r, ey as i64 * r)),
                k,
                "edge {} deg",
                45 * k
            );
        }
    }
    // Off the edges the sector is floor(atan2 / 45 degrees).
    let mut seen = [0usize; 8];
    for dx in -9i64..=9 {
        for dy in -9i64..=9 {
            if dx == 0 || dy == 0 || dx.abs() == dy.abs() {
                continue;
            }
            let alpha = (dy as f64).atan2(dx as f64).to_degrees().rem_euclid(360.0);
            let k = (alpha / 45.0).floor() as usize;
            assert_eq!(sector(o, at(dx, dy)), k, "offset ({dx}, {dy})");
            seen[k] += 1;
        }
    }
    assert!(seen.iter().all(|&n| n > 0));
}

#[test]
fn fallback_finds_a_goal_reachable_only_by_going_away_from_it() {
    // Start in a pocket open only to the west; the goal lies east (sector 0 discards W and SW).
    let g = grid(&[
        "..........",
        ".######...",
        "..S#...G..",
        ".####.....",
        "..........",
    ]);
    let (s, t) = (Cell::new(2, 2), Cell::new(7, 2));
    let exact = ImprovedConfig {
        fallback: false,
        ..ImprovedConfig::default()
    };
    let mut paper = ImprovedAStar::new(exact);
    let failed = match paper.plan(&g, s, t) {
        Err(PlanError::NoPath(stats)) => {
            assert!(!stats.fallback_used);
            stats.expanded
        }
        other => panic!("the pruned search should find nothing, got {other:?}"),
    };
    let mut planner = ImprovedAStar::default();
    let plan = planner.plan(&g, s, t).unwrap();
    assert!(plan.stats.fallback_used);
    assert!(
        plan.stats.expanded > failed,
        "expanded counts both searches"
    );
    assert_eq!(plan.waypoints.first(), Some(&s));
    assert_eq!(plan.waypoints.last(), Some(&t));
    for &c in &plan.cells {
        assert!(!g.is_blocked(c), "{c}");
    }
    // Without pruning there is nothing to fall back from.
    let mut unpruned = ImprovedAStar::new(ImprovedConfig {
        prune: false,
        ..exact
    });
    assert!(!unpruned.plan(&g, s, t).unwrap().stats.fallback_used);
}

#[test]
fn deterministic_on_repeats_and_across_planners() {
    let g = grid(&[
        "....................",
        "..####.......#####..",
        ".....#..#.......#...",
        ".##..#..#..###..#...",
        "......#.....#.......",
        "..#.........#..##...",
    ]);
    for smoothing in [Smoothing::Fold, Smoothing::LineOfSight, Smoothing::None] {
        let cfg = ImprovedConfig {
            smoothing,
            inflation_radius_m: 0.5,
            ..ImprovedConfig::default()
        };
        let mut a = ImprovedAStar::new(cfg);
        let first = a.plan(&g, Cell::new(0, 0), Cell::new(19, 5)).unwrap();
        let explored = a.explored();
        let again = a.plan(&g, Cell::new(0, 0), Cell::new(19, 5)).unwrap();
        let fresh = ImprovedAStar::new(cfg)
            .plan(&g, Cell::new(0, 0), Cell::new(19, 5))
            .unwrap();
        for p in [&again, &fresh] {
            assert_eq!(p.cells, first.cells);
            assert_eq!(p.waypoints, first.waypoints);
            assert_eq!(p.stats.expanded, first.stats.expanded);
            assert_eq!(p.stats.pushed, first.stats.pushed);
        }
        assert_eq!(a.explored(), explored);
    }
}

#[test]
fn smoothing_respects_inflation_beyond_the_input_path() {
    // A corridor along the bottom: the searched path hugs the wall; inflated by 1 cell, the
    // obstacle's neighbours become blocked, so the shortcut over the obstacle's corner is refused
    // while the input path's own (inflated) cells stay acceptable.
    let g = grid(&[
        "..........",
        "..........",
        "....#.....",
        "....#.....",
        "..........",
    ]);
    let (s, t) = (Cell::new(0, 1), Cell::new(9, 3));
    for smoothing in [Smoothing::Fold, Smoothing::LineOfSight] {
        for r in [0.0, 1.0, 1.5] {
            let base = ImprovedConfig {
                smoothing: Smoothing::None,
                ..ImprovedConfig::default()
            };
            let raw = ImprovedAStar::new(base).plan(&g, s, t).unwrap();
            let plan = ImprovedAStar::new(ImprovedConfig {
                smoothing,
                inflation_radius_m: r,
                ..base
            })
            .plan(&g, s, t)
            .unwrap();
            let inflated = g.inflate(r);
            let clear = clearance_grid(&g, &inflated, &raw.cells);
            for w in plan.waypoints.windows(2) {
                for c in supercover(w[0], w[1]) {
                    assert!(
                        !clear.is_blocked(c),
                        "{smoothing} r={r}: {c} on {:?}",
                        plan.waypoints
                    );
                }
            }
            assert!(
                polyline_length_cells(&plan.waypoints) <= polyline_length_cells(&raw.cells) + 1e-9
            );
        }
    }
}

/// Whether `a -> b` is a straight run of the path `cells` (all steps in one direction).
fn is_original_run(cells: &[Cell], a: Cell, b: Cell) -> bool {
    let Some(i) = cells.iter().position(|&c| c == a) else {
        return false;
    };
    let Some(j) = cells[i..].iter().position(|&c| c == b).map(|j| i + j) else {
        return false;
    };
    let s = steps(&cells[i..=j]);
    s.windows(2).all(|p| p[0] == p[1])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn obstacle_ratio_matches_brute_force((grid, a, b) in arb_case(24)) {
        let table = ObstacleCounts::new(&grid);
        let mut n = 0u32;
        for y in a.y.min(b.y)..=a.y.max(b.y) {
            for x in a.x.min(b.x)..=a.x.max(b.x) {
                n += grid.is_blocked(Cell::new(x, y)) as u32;
            }
        }
        let area = (a.x.abs_diff(b.x) + 1) as f64 * (a.y.abs_diff(b.y) + 1) as f64;
        prop_assert_eq!(table.count(a, b), n);
        prop_assert!((table.ratio(a, b) - n as f64 / area).abs() < 1e-15);
        prop_assert_eq!(table.ratio(b, a), table.ratio(a, b));
    }

    #[test]
    fn all_modules_off_equals_conventional_astar((grid, start, goal) in arb_case(24)) {
        for rule in RULES {
            let mut astar = AStar::new(AStarConfig { heuristic: Heuristic::Octile, diagonal: rule });
            let mut off = ImprovedAStar::new(ImprovedConfig::conventional(rule));
            match (astar.plan(&grid, start, goal), off.plan(&grid, start, goal)) {
                (Ok(_), Ok(p)) => {
                    let cost = astar.last_cost().unwrap();
                    let len = polyline_length_cells(&p.cells);
                    prop_assert!((len - cost).abs() <= 1e-9 * cost.max(1.0),
                        "{rule:?}: improved-off {len} vs A* {cost}\n{grid:?}");
                    check_grid_path(&grid, rule, start, goal, &p.cells);
                    prop_assert!(!p.stats.fallback_used);
                }
                (Err(PlanError::NoPath(_)), Err(PlanError::NoPath(_))) => {}
                (x, y) => prop_assert!(false, "{rule:?}: A* {x:?} vs improved-off {y:?}"),
            }
        }
    }

    #[test]
    fn search_minimises_length_plus_turns_on_its_graph(
        (grid, start, goal) in arb_case(20),
        rule_index in 0usize..3,
        prune in any::<bool>(),
        adaptive in any::<bool>(),
        euclid in any::<bool>(),
        w in prop_oneof![Just(0.0), Just(1.0), Just(0.5), Just(2.5)],
    ) {
        let rule = RULES[rule_index];
        let cfg = ImprovedConfig {
            prune,
            adaptive_heuristic: adaptive,
            turn_cost: true,
            heading_states: true,
            turn_weight: w,
            heuristic: if euclid { Heuristic::Euclidean } else { Heuristic::Octile },
            diagonal: rule,
            smoothing: Smoothing::None,
            inflation_radius_m: 0.0,
            fallback: false,
        };
        let truth = brute_min_cost(&grid, rule, start, goal, prune, w);
        match (ImprovedAStar::new(cfg).plan(&grid, start, goal), truth) {
            (Ok(p), Some(best)) => {
                check_grid_path(&grid, rule, start, goal, &p.cells);
                let got = turn_cost(&p.cells, w);
                prop_assert!((got - best).abs() <= 1e-6 * best.max(1.0),
                    "{cfg:?}: cost {got} vs best {best}\n{grid:?}");
                if prune {
                    for (c, d) in p.cells.iter().zip(steps(&p.cells)) {
                        prop_assert!(kept_directions(sector(*c, goal)).contains(&d));
                    }
                }
            }
            (Err(PlanError::NoPath(_)), None) => {}
            (x, y) => prop_assert!(false, "{cfg:?}: planner {x:?} vs brute force {y:?}\n{grid:?}"),
        }
    }

    #[test]
    fn with_fallback_a_path_is_found_exactly_when_one_exists(
        (grid, start, goal) in arb_case(24),
        rule_index in 0usize..3,
        heading_states in any::<bool>(),
    ) {
        let rule = RULES[rule_index];
        let cfg = ImprovedConfig {
            diagonal: rule,
            heading_states,
            smoothing: Smoothing::None,
            ..ImprovedConfig::default()
        };
        let exists = AStar::new(AStarConfig { heuristic: Heuristic::Octile, diagonal: rule })
            .plan(&grid, start, goal)
            .is_ok();
        match ImprovedAStar::new(cfg).plan(&grid, start, goal) {
            Ok(p) => {
                prop_assert!(exists);
                check_grid_path(&grid, rule, start, goal, &p.cells);
            }
            Err(PlanError::NoPath(stats)) => {
                prop_assert!(!exists);
                // Unreachable goals are answered by the components check, without a search.
                prop_assert_eq!(stats.expanded, 0);
                prop_assert!(!stats.fallback_used);
            }
            Err(e) => prop_assert!(false, "{e}"),
        }
    }

    #[test]
    fn smoothed_paths_are_safe_short_and_keep_their_ends(
        (grid, start, goal) in arb_case(24),
        rule_index in 0usize..3,
        radius in prop_oneof![Just(0.0), Just(0.5), Just(1.0), Just(1.5)],
    ) {
        let rule = RULES[rule_index];
        let base = ImprovedConfig { diagonal: rule, smoothing: Smoothing::None, ..ImprovedConfig::default() };
        let Ok(raw) = ImprovedAStar::new(base).plan(&grid, start, goal) else {
            return Ok(());
        };
        let inflated = grid.inflate(radius);
        let clear = clearance_grid(&grid, &inflated, &raw.cells);
        let raw_len = polyline_length_cells(&raw.cells);
        for smoothing in [Smoothing::Fold, Smoothing::LineOfSight] {
            let plan = ImprovedAStar::new(ImprovedConfig { smoothing, inflation_radius_m: radius, ..base })
                .plan(&grid, start, goal)
                .unwrap();
            // Same as smoothing the raw path directly.
            let direct = smoothing.apply(&grid, radius, &raw.cells);
            prop_assert_eq!(&plan.waypoints, &direct.waypoints);
            prop_assert_eq!(&plan.cells, &direct.cells);
            // Ends kept, never longer.
            prop_assert_eq!(plan.waypoints.first(), Some(&start));
            prop_assert_eq!(plan.waypoints.last(), Some(&goal));
            prop_assert_eq!(plan.cells.first(), Some(&start));
            prop_assert_eq!(plan.cells.last(), Some(&goal));
            let len = polyline_length_cells(&plan.waypoints);
            prop_assert!(len <= raw_len + 1e-9, "{smoothing}: {len} > {raw_len}");
            // Cells connected and never on an obstacle of the grid given.
            for w in plan.cells.windows(2) {
                prop_assert!(w[0] != w[1] && w[0].x.abs_diff(w[1].x) <= 1 && w[0].y.abs_diff(w[1].y) <= 1,
                    "{smoothing}: cells {} -> {} not adjacent", w[0], w[1]);
            }
            for &c in &plan.cells {
                prop_assert!(!grid.is_blocked(c), "{smoothing}: cell {c} blocked");
            }
            // Every touched cell of every segment is free on the inflated map or on the input
            // path: so no segment crosses an obstacle corner or a diagonal gap. The one exception:
            // a run of the input path kept as it is, which touches whatever corners the diagonal
            // rule allowed.
            for w in plan.waypoints.windows(2) {
                if rule != DiagonalRule::NoCornerCutting && is_original_run(&raw.cells, w[0], w[1]) {
                    continue;
                }
                for c in supercover(w[0], w[1]) {
                    prop_assert!(!clear.is_blocked(c),
                        "{smoothing} r={radius}: segment {} -> {} touches {c}\n{grid:?}", w[0], w[1]);
                }
            }
        }
    }
}
