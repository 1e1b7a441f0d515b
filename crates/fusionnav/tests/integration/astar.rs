//! Integration tests: the conventional A* and Dijkstra.
//!
//! Truth from outside: every query of every Moving AI scenario file shipped in
//! `tests/data/movingai/` must come back with the optimal length the file prints, and the pairs the
//! file marks unreachable must come back as "no path". Invariants on random grids: A* (octile and
//! Euclidean) and Dijkstra agree on every length; every path is connected, stays in free cells and
//! obeys the diagonal rule; a reused planner answers exactly as a fresh one.

use fusionnav::global::astar::{AStar, AStarConfig, Heuristic};
use fusionnav::global::{polyline_length_cells, GlobalPlanner, Plan, PlanError};
use fusionnav::grid::{Cell, CellState, DiagonalRule, Direction, OccupancyGrid};
use fusionnav::io::movingai;
use proptest::prelude::*;
use std::path::{Path, PathBuf};

pub(crate) fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/movingai")
}

/// Every scenario file in the data folder with the map it names (looked up by file name beside
/// it), sorted by name.
pub(crate) fn scenarios() -> Vec<(movingai::Scenario, OccupancyGrid)> {
    let dir = data_dir();
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "scen"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no scenario files in {}", dir.display());
    files
        .into_iter()
        .map(|path| {
            let scen = movingai::read_scen(&path).unwrap_or_else(|e| panic!("{e}"));
            let first = scen.queries.first().expect("scenario has queries");
            let name = Path::new(&first.map.replace('\\', "/"))
                .file_name()
                .expect("map name")
                .to_owned();
            let grid = movingai::read_map(&dir.join(&name)).unwrap_or_else(|e| panic!("{e}"));
            scen.check_map(&grid).unwrap_or_else(|e| panic!("{e}"));
            (scen, grid)
        })
        .collect()
}

/// Checks that `plan` is a valid path from `start` to `goal` on `grid` under `rule`, and that its
/// polyline length equals `cost`.
pub(crate) fn check_path(
    grid: &OccupancyGrid,
    rule: DiagonalRule,
    start: Cell,
    goal: Cell,
    plan: &Plan,
    cost: f64,
) {
    let cells = &plan.cells;
    assert_eq!(cells.first(), Some(&start), "path must start at the start");
    assert_eq!(cells.last(), Some(&goal), "path must end at the goal");
    for &c in cells {
        assert!(!grid.is_blocked(c), "path enters blocked cell {c}");
    }
    for w in cells.windows(2) {
        let (dx, dy) = (w[1].x as i32 - w[0].x as i32, w[1].y as i32 - w[0].y as i32);
        let dir = Direction::from_delta(dx, dy)
            .unwrap_or_else(|| panic!("step {} -> {} is not 8-adjacent", w[0], w[1]));
        assert_eq!(
            grid.step(w[0], dir, rule),
            Some(w[1]),
            "step {} -> {} breaks {rule:?}",
            w[0],
            w[1]
        );
    }
    let length = polyline_length_cells(cells);
    assert!(
        (length - cost).abs() <= 1e-9 * cost.max(1.0),
        "polyline length {length} != cost {cost}"
    );
}

/// Runs `planner` on every query of the shipped Moving AI files: each reachable pair must come
/// back as a valid path of the file's optimal length (`last_cost`, the planner's exact length of
/// its last path) with one expansion per explored cell, each unreachable pair as "no path".
pub(crate) fn every_query_is_optimal<P: GlobalPlanner>(
    planner: &mut P,
    last_cost: fn(&P) -> Option<f64>,
) {
    let mut checked = 0;
    let mut unreachable = 0;
    for (scen, grid) in scenarios() {
        for q in &scen.queries {
            let at = format!("{}:{}", scen.path.display(), q.line);
            let (start, goal) = q.cells(&grid).unwrap_or_else(|| panic!("{at}: outside"));
            let result = planner.plan(&grid, start, goal);
            if q.unreachable() {
                assert!(
                    matches!(result, Err(PlanError::NoPath(_))),
                    "{at}: file says unreachable, got {result:?}"
                );
                unreachable += 1;
            } else {
                let plan = result.unwrap_or_else(|e| panic!("{at}: {e}"));
                let cost = last_cost(planner).expect("cost of a found path");
                assert!(
                    scen.matches(cost, q.optimal),
                    "{at}: length {cost}, optimal {}",
                    q.optimal
                );
                check_path(
                    &grid,
                    DiagonalRule::NoCornerCutting,
                    start,
                    goal,
                    &plan,
                    cost,
                );
                assert_eq!(plan.stats.expanded, planner.explored().len(), "{at}");
            }
            checked += 1;
        }
    }
    // The shipped files hold 7340 queries, some of them unreachable (den200d's bucket 0).
    assert!(checked > 7000, "only {checked} queries checked");
    assert!(unreachable > 0, "no unreachable pair was checked");
}

#[test]
fn every_moving_ai_query_gives_the_optimal_length() {
    let mut astar = AStar::new(AStarConfig {
        heuristic: Heuristic::Octile,
        diagonal: DiagonalRule::NoCornerCutting,
    });
    every_query_is_optimal(&mut astar, AStar::last_cost);
}

/// A random grid with a start and a goal, both made free.
pub(crate) fn arb_case() -> impl Strategy<Value = (OccupancyGrid, Cell, Cell)> {
    (1u32..=24, 1u32..=24, 0.0f64..0.6)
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
            let start = grid.cell_of(s);
            let goal = grid.cell_of(g);
            grid.set(start, CellState::Free);
            grid.set(goal, CellState::Free);
            (grid, start, goal)
        })
}

const RULES: [DiagonalRule; 3] = [
    DiagonalRule::NoCornerCutting,
    DiagonalRule::OneFree,
    DiagonalRule::Any,
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn astar_equals_dijkstra_and_paths_are_valid((grid, start, goal) in arb_case()) {
        for rule in RULES {
            let mut dijkstra = AStar::dijkstra(rule);
            let truth = dijkstra.plan(&grid, start, goal);
            for heuristic in [Heuristic::Octile, Heuristic::Euclidean] {
                let mut astar = AStar::new(AStarConfig { heuristic, diagonal: rule });
                let got = astar.plan(&grid, start, goal);
                match (&truth, &got) {
                    (Ok(d), Ok(a)) => {
                        let (cd, ca) = (dijkstra.last_cost().unwrap(), astar.last_cost().unwrap());
                        prop_assert!((cd - ca).abs() <= 1e-9 * cd.max(1.0),
                            "{rule:?} {heuristic:?}: A* {ca} vs Dijkstra {cd}\n{grid:?}");
                        check_path(&grid, rule, start, goal, a, ca);
                        check_path(&grid, rule, start, goal, d, cd);
                    }
                    (Err(PlanError::NoPath(_)), Err(PlanError::NoPath(_))) => {
                        prop_assert_eq!(astar.last_cost(), None);
                    }
                    _ => prop_assert!(false, "{rule:?} {heuristic:?}: {got:?} vs {truth:?}\n{grid:?}"),
                }
            }
        }
    }

    #[test]
    fn reused_planner_answers_like_a_fresh_one(
        cases in prop::collection::vec(arb_case(), 1..8),
        rule_index in 0usize..3,
    ) {
        let config = AStarConfig { heuristic: Heuristic::Octile, diagonal: RULES[rule_index] };
        let mut reused = AStar::new(config);
        // Twice over, so grids shrink and grow between queries.
        for (grid, start, goal) in cases.iter().chain(cases.iter().rev()) {
            let mut fresh = AStar::new(config);
            let a = reused.plan(grid, *start, *goal);
            let b = fresh.plan(grid, *start, *goal);
            match (a, b) {
                (Ok(a), Ok(b)) => {
                    prop_assert_eq!(&a.cells, &b.cells);
                    prop_assert_eq!(a.stats.expanded, b.stats.expanded);
                    prop_assert_eq!(a.stats.pushed, b.stats.pushed);
                }
                (Err(PlanError::NoPath(a)), Err(PlanError::NoPath(b))) => {
                    prop_assert_eq!(a.expanded, b.expanded);
                }
                (a, b) => prop_assert!(false, "reused {a:?} vs fresh {b:?}"),
            }
            prop_assert_eq!(reused.explored(), fresh.explored());
            prop_assert_eq!(reused.last_cost(), fresh.last_cost());
        }
    }
}

#[test]
fn reused_planner_on_moving_ai_maps_of_different_sizes() {
    // Interleave queries of a large and a small map in one planner.
    let all = scenarios();
    let mut reused = AStar::default();
    for round in 0..20 {
        for (scen, grid) in &all {
            let q = &scen.queries[(round * 37) % scen.queries.len()];
            let (s, g) = q.cells(grid).unwrap();
            let a = reused.plan(grid, s, g);
            let b = AStar::default().plan(grid, s, g);
            match (a, b) {
                (Ok(a), Ok(b)) => assert_eq!(a.cells, b.cells),
                (Err(PlanError::NoPath(a)), Err(PlanError::NoPath(b))) => {
                    assert_eq!(a.expanded, b.expanded)
                }
                (a, b) => panic!("reused {a:?} vs fresh {b:?}"),
            }
        }
    }
}
