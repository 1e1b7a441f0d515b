//! Integration tests: Jump Point Search, and the search limits every planner honours.
//!
//! Truth from outside: every query of every Moving AI scenario file shipped in
//! `tests/data/movingai/` comes back with the optimal length the file prints, unreachable pairs
//! as "no path". Invariants on random grids (small ones, and wide ones whose rows span several
//! 64-bit words): JPS's length equals the conventional A*'s and every path is valid under the
//! no-corner-cutting rule.

use super::astar::{arb_case, check_path, every_query_is_optimal};
use fusionnav::global::ClearanceAStar;
use fusionnav::global::{
    AStar, GlobalPlanner, ImprovedAStar, ImprovedConfig, JumpPointSearch, LimitHit, PlanError,
    SearchLimits,
};
use fusionnav::grid::stress::walled_off_goal;
use fusionnav::grid::{Cell, CellState, DiagonalRule, OccupancyGrid};
use proptest::prelude::*;

#[test]
fn every_moving_ai_query_is_optimal_with_jps() {
    every_query_is_optimal(&mut JumpPointSearch::default(), JumpPointSearch::last_cost);
}

/// A random grid up to 200 cells wide, start and goal made free.
fn arb_wide_case() -> impl Strategy<Value = (OccupancyGrid, Cell, Cell)> {
    (60u32..=200, 1u32..=12, 0.0f64..0.45, any::<u64>()).prop_map(|(w, h, density, seed)| {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut grid = OccupancyGrid::new(w, h, 1.0).unwrap();
        for i in 0..grid.len() {
            if rng.random_bool(density) {
                grid.set(grid.cell_of(i), CellState::Occupied);
            }
        }
        let s = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
        let g = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
        grid.set(s, CellState::Free);
        grid.set(g, CellState::Free);
        (grid, s, g)
    })
}

fn jps_matches_astar(grid: &OccupancyGrid, start: Cell, goal: Cell) -> Result<(), TestCaseError> {
    let mut astar = AStar::default();
    let mut jps = JumpPointSearch::default();
    let a = astar.plan(grid, start, goal);
    let j = jps.plan(grid, start, goal);
    match (&a, &j) {
        (Ok(_), Ok(p)) => {
            let (ca, cj) = (astar.last_cost().unwrap(), jps.last_cost().unwrap());
            prop_assert!(
                (ca - cj).abs() <= 1e-9 * ca.max(1.0),
                "A* {ca} vs JPS {cj}\n{grid:?}"
            );
            check_path(grid, DiagonalRule::NoCornerCutting, start, goal, p, cj);
        }
        (Err(PlanError::NoPath(_)), Err(PlanError::NoPath(_))) => {
            prop_assert_eq!(jps.last_cost(), None);
        }
        _ => prop_assert!(false, "A* {a:?} vs JPS {j:?}\n{grid:?}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn jps_length_equals_astar_and_paths_obey_the_corner_rule((grid, s, g) in arb_case()) {
        jps_matches_astar(&grid, s, g)?;
    }

    #[test]
    fn jps_equals_astar_on_wide_grids((grid, s, g) in arb_wide_case()) {
        jps_matches_astar(&grid, s, g)?;
    }
}

#[test]
fn a_reused_jps_follows_grid_changes() {
    let mut grid = OccupancyGrid::new(40, 10, 1.0).unwrap();
    let mut jps = JumpPointSearch::default();
    let (s, g) = (Cell::new(0, 5), Cell::new(39, 5));
    jps.plan(&grid, s, g).unwrap();
    assert_eq!(jps.last_cost(), Some(39.0));
    for y in 0..10 {
        grid.set(Cell::new(20, y), CellState::Occupied);
    }
    assert!(matches!(jps.plan(&grid, s, g), Err(PlanError::NoPath(_))));
    grid.set(Cell::new(20, 0), CellState::Free);
    jps.plan(&grid, s, g).unwrap();
    let mut astar = AStar::default();
    astar.plan(&grid, s, g).unwrap();
    assert_eq!(jps.last_cost(), astar.last_cost());
}

#[test]
fn every_planner_honours_the_expansion_limit() {
    let grid = OccupancyGrid::new(300, 300, 1.0).unwrap();
    let (s, g) = (Cell::new(0, 0), Cell::new(299, 150));
    let limits = SearchLimits {
        max_expansions: Some(25),
        time_limit: None,
    };
    let planners: Vec<Box<dyn GlobalPlanner>> = vec![
        Box::new(AStar::default()),
        Box::new(ImprovedAStar::new(ImprovedConfig::default())),
        Box::new(ClearanceAStar::new(1.0)),
    ];
    for mut p in planners {
        p.set_limits(limits);
        match p.plan(&grid, s, g) {
            Err(PlanError::LimitReached(LimitHit::Expansions(25), stats)) => {
                assert_eq!(stats.expanded, 25, "{}", p.name())
            }
            other => panic!("{}: {other:?}", p.name()),
        }
        // Unbounded again: the path is found.
        p.set_limits(SearchLimits::default());
        assert!(p.plan(&grid, s, g).is_ok(), "{}", p.name());
    }
    // JPS expands few jump points on an open map: a maze-like grid makes it work.
    let mut maze = OccupancyGrid::new(64, 64, 1.0).unwrap();
    for x in (2..62).step_by(4) {
        for y in 0..63 {
            let y = if (x / 4) % 2 == 0 { y } else { y + 1 };
            maze.set(Cell::new(x, y), CellState::Occupied);
        }
    }
    let mut jps = JumpPointSearch::new(SearchLimits {
        max_expansions: Some(3),
        time_limit: None,
    });
    let r = jps.plan(&maze, Cell::new(0, 0), Cell::new(63, 63));
    assert!(
        matches!(r, Err(PlanError::LimitReached(LimitHit::Expansions(3), _))),
        "{r:?}"
    );
    let e = r.unwrap_err().to_string();
    assert!(e.contains("limit of 3 expansions"), "{e}");
}

#[test]
fn a_time_limit_stops_a_long_search() {
    let (grid, s, g) = walled_off_goal(1024);
    let mut astar = AStar::default();
    astar.set_limits(SearchLimits {
        max_expansions: None,
        time_limit: Some(std::time::Duration::from_nanos(1)),
    });
    match astar.plan(&grid, s, g) {
        Err(PlanError::LimitReached(LimitHit::Time(_), stats)) => {
            // The clock is read every 1024 expansions.
            assert_eq!(stats.expanded, 1024);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_walled_off_goal_on_4096_squared_is_answered_without_a_search() {
    let (grid, s, g) = walled_off_goal(4096);
    for mut p in [
        Box::new(ImprovedAStar::new(ImprovedConfig::default())) as Box<dyn GlobalPlanner>,
        Box::new(JumpPointSearch::default()),
    ] {
        match p.plan(&grid, s, g) {
            Err(PlanError::NoPath(stats)) => assert_eq!(stats.expanded, 0, "{}", p.name()),
            other => panic!("{}: {other:?}", p.name()),
        }
    }
    // The conventional A* searches; a bound keeps it short.
    let mut astar = AStar::default();
    astar.set_limits(SearchLimits {
        max_expansions: Some(100_000),
        time_limit: None,
    });
    assert!(matches!(
        astar.plan(&grid, s, g),
        Err(PlanError::LimitReached(LimitHit::Expansions(100_000), _))
    ));
}
