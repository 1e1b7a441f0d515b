//! The global planners on a Nav2-style costmap: clearance, narrow doors, JPS's refusal.

use fusionnav::global::ClearanceAStar;
use fusionnav::global::{
    AStar, AStarConfig, GlobalPlanner, ImprovedAStar, ImprovedConfig, JumpPointSearch, Plan,
    PlanError,
};
use fusionnav::grid::costmap::INSCRIBED_INFLATED_OBSTACLE;
use fusionnav::grid::{
    Cell, CellState, Components, Costmap, CostmapConfig, DiagonalRule, DistanceField, OccupancyGrid,
};
use fusionnav::io::ros;
use std::path::Path;

fn ros_map(name: &str) -> OccupancyGrid {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ros")
        .join(name);
    ros::read_map(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The three global planners of the navigation methods (the improved A* twice: the default and
/// the paper's configuration), and the line-of-sight smoother.
fn planners() -> Vec<(&'static str, Box<dyn GlobalPlanner>)> {
    vec![
        ("astar", Box::new(AStar::new(AStarConfig::default()))),
        ("improved", Box::new(ImprovedAStar::default())),
        (
            "improved-paper",
            Box::new(ImprovedAStar::new(ImprovedConfig::paper())),
        ),
        (
            "improved-los",
            Box::new(ImprovedAStar::new(ImprovedConfig {
                smoothing: fusionnav::global::Smoothing::LineOfSight,
                ..ImprovedConfig::default()
            })),
        ),
        ("clearance", Box::new(ClearanceAStar::new(1.0))),
    ]
}

fn costmap(grid: &OccupancyGrid, robot_radius: f64) -> Costmap {
    let params = CostmapConfig::default()
        .resolve(robot_radius, grid)
        .unwrap();
    Costmap::new(grid, params)
}

/// Every cell of the plan (the smoothed polyline's cells included) is farther than the
/// inscribed radius from every obstacle, and free.
fn assert_clear(name: &str, grid: &OccupancyGrid, field: &DistanceField, plan: &Plan, r: f64) {
    for &c in &plan.cells {
        assert!(!grid.is_blocked(c), "{name}: path cell {c} is blocked");
        assert!(
            field.at(c) > r,
            "{name}: path cell {c} is {:.4} m from an obstacle, inside the inscribed radius {r}",
            field.at(c)
        );
    }
}

/// Deterministic pairs of cells, both passable on the costmap and connected there.
fn pairs(grid: &OccupancyGrid, costmap: &Costmap, n: usize, seed: u64) -> Vec<(Cell, Cell)> {
    let blocked = costmap.blocked_grid(grid);
    let comps = Components::new(&blocked, DiagonalRule::NoCornerCutting);
    let free: Vec<usize> = (0..grid.len())
        .filter(|&i| !blocked.is_blocked_index(i))
        .collect();
    assert!(!free.is_empty());
    let mut s = seed;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        free[(s >> 33) as usize % free.len()]
    };
    let mut out = Vec::new();
    let mut tries = 0;
    while out.len() < n && tries < 100 * n {
        tries += 1;
        let (a, b) = (next(), next());
        if a != b && comps.connected(a, b) {
            out.push((grid.cell_of(a), grid.cell_of(b)));
        }
    }
    out
}

fn check_map(grid: &OccupancyGrid, robot_radius: f64, queries: usize, seed: u64) {
    let costmap = costmap(grid, robot_radius);
    let field = DistanceField::new(grid);
    let r = costmap.params().inscribed_radius;
    let pairs = pairs(grid, &costmap, queries, seed);
    assert!(!pairs.is_empty());
    for (name, mut planner) in planners() {
        for &(s, g) in &pairs {
            let plan = planner
                .plan_on_costmap(grid, &costmap, s, g)
                .unwrap_or_else(|e| panic!("{name} {s} -> {g}: {e}"));
            assert_eq!(plan.cells.first(), Some(&s));
            assert_eq!(plan.cells.last(), Some(&g));
            assert_clear(name, grid, &field, &plan, r);
        }
    }
}

#[test]
fn paths_keep_the_inscribed_radius_on_ros_maps() {
    for (map, radius) in [
        ("tb3_sandbox.yaml", 0.2),
        ("tb3_sandbox.yaml", 0.3),
        ("depot.yaml", 0.25),
        ("testmap.yaml", 0.2),
    ] {
        check_map(&ros_map(map), radius, 6, 17);
    }
}

#[test]
fn paths_keep_the_inscribed_radius_on_random_grids() {
    let mut s = 5u64;
    for trial in 0..12u32 {
        let (w, h) = (30 + trial * 3, 25 + trial * 2);
        let mut grid = OccupancyGrid::new(w, h, 0.05).unwrap();
        for _ in 0..(w * h / 60) {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let (x, y) = ((s >> 33) as u32 % w, (s >> 45) as u32 % h);
            // Short walls, horizontal or vertical.
            for k in 0..4 {
                let c = if s & 1 == 0 {
                    Cell::new((x + k).min(w - 1), y)
                } else {
                    Cell::new(x, (y + k).min(h - 1))
                };
                grid.set(c, CellState::Occupied);
            }
        }
        check_map(&grid, 0.1 + 0.02 * (trial % 5) as f64, 4, trial as u64);
    }
}

/// A wall across a room with a door 0.5 m wide: narrower than twice the inflation radius
/// (0.55 m), wider than the robot (0.2 m radius).
fn door_map() -> (OccupancyGrid, Cell, Cell) {
    let mut grid = OccupancyGrid::new(60, 40, 0.05).unwrap();
    for y in 0..40 {
        if !(15..25).contains(&y) {
            grid.set(Cell::new(30, y), CellState::Occupied);
        }
    }
    (grid, Cell::new(5, 5), Cell::new(55, 35))
}

#[test]
fn paths_pass_a_door_narrower_than_the_inflation() {
    let (grid, s, g) = door_map();
    let costmap = costmap(&grid, 0.2);
    assert!(costmap.params().inflation_radius > 0.25);
    let field = DistanceField::new(&grid);
    for (name, mut planner) in planners() {
        let plan = planner.plan_on_costmap(&grid, &costmap, s, g).unwrap();
        assert!(
            plan.cells
                .iter()
                .any(|c| c.x == 30 && (15..25).contains(&c.y)),
            "{name}: not through the door"
        );
        assert_clear(name, &grid, &field, &plan, 0.2);
        // And not through the door's edge: the best clearance in the door is 0.25 m (5 cells).
        let in_door: Vec<f64> = plan
            .cells
            .iter()
            .filter(|c| c.x == 30)
            .map(|&c| field.at(c))
            .collect();
        assert!(in_door.iter().all(|&d| d > 0.2), "{name}: {in_door:?}");
    }
    // A robot wider than the door: the costmap has no path.
    let wide = costmap_for(&grid, 0.3);
    let mut astar = AStar::default();
    assert!(matches!(
        astar.plan_on_costmap(&grid, &wide, s, g),
        Err(PlanError::NoPath(_))
    ));
}

fn costmap_for(grid: &OccupancyGrid, r: f64) -> Costmap {
    costmap(grid, r)
}

#[test]
fn costmap_paths_keep_farther_from_walls_than_plain_ones() {
    let grid = ros_map("tb3_sandbox.yaml");
    let cm = costmap(&grid, 0.2);
    let field = DistanceField::new(&grid);
    let pairs = pairs(&grid, &cm, 6, 3);
    let mut astar = AStar::default();
    let (mut plain, mut costed) = (0.0, 0.0);
    for &(s, g) in &pairs {
        let p = astar.plan(&grid, s, g).unwrap();
        plain += p.cells.iter().map(|&c| field.at(c)).sum::<f64>() / p.cells.len() as f64;
        let q = astar.plan_on_costmap(&grid, &cm, s, g).unwrap();
        costed += q.cells.iter().map(|&c| field.at(c)).sum::<f64>() / q.cells.len() as f64;
    }
    assert!(costed > plain, "mean clearance {costed} vs {plain}");
}

#[test]
fn an_inscribed_start_can_leave_and_jps_refuses() {
    let (grid, _, g) = door_map();
    let cm = costmap(&grid, 0.2);
    // Two cells from the wall: inscribed.
    let s = Cell::new(28, 5);
    assert_eq!(cm.cost(s), INSCRIBED_INFLATED_OBSTACLE);
    let mut astar = AStar::default();
    let plan = astar.plan_on_costmap(&grid, &cm, s, g).unwrap();
    assert_eq!(plan.cells.first(), Some(&s));
    let mut jps = JumpPointSearch::default();
    let e = jps
        .plan_on_costmap(&grid, &cm, Cell::new(5, 5), g)
        .unwrap_err();
    assert_eq!(e, PlanError::CostmapUnsupported("jps"));
    assert!(e.to_string().contains("cannot search a costmap"), "{e}");
    // A costmap of another map is refused.
    let other = costmap(&OccupancyGrid::new(10, 10, 0.05).unwrap(), 0.2);
    assert!(matches!(
        astar.plan_on_costmap(&grid, &other, Cell::new(5, 5), g),
        Err(PlanError::CostmapMismatch { .. })
    ));
}

#[test]
fn costmap_cost_is_optimal_against_dijkstra() {
    // A* (octile) and Dijkstra on the same costmap find the same least cost.
    let grid = ros_map("tb3_sandbox.yaml");
    let cm = costmap(&grid, 0.15);
    let mut astar = AStar::default();
    let mut dijkstra = AStar::dijkstra(DiagonalRule::NoCornerCutting);
    for (s, g) in pairs(&grid, &cm, 5, 11) {
        astar.plan_on_costmap(&grid, &cm, s, g).unwrap();
        dijkstra.plan_on_costmap(&grid, &cm, s, g).unwrap();
        let (a, d) = (astar.last_cost().unwrap(), dijkstra.last_cost().unwrap());
        assert!((a - d).abs() < 1e-6, "{s} -> {g}: {a} vs {d}");
    }
}

#[test]
fn the_robust_navigator_plans_on_the_costmap_and_the_papers_does_not() {
    use fusionnav::local::{DwaConfig, Pose};
    use fusionnav::nav::{Method, NavigatorConfig, Profile};
    let grid = ros_map("tb3_sandbox.yaml");
    let field = DistanceField::new(&grid);
    let (start, goal) = (Pose::new(-1.5, -0.5, 0.0), (1.5, 0.5));
    for method in Method::ALL {
        let nav = || {
            method
                .navigator(None, NavigatorConfig::default(), DwaConfig::default(), 0.2)
                .unwrap()
        };
        let mut robust = nav();
        assert!(robust.uses_costmap());
        robust.start(&grid, start, goal).unwrap();
        let costmap = robust
            .costmap()
            .expect("the robust profile plans on a costmap");
        assert_eq!(costmap.params().inscribed_radius, 0.2);
        let plan = &robust.plans()[0];
        assert!(!plan.fallback_used, "{method}");
        for &c in &plan.cells {
            assert!(field.at(c) > 0.2, "{method}: {c} at {}", field.at(c));
        }
        let mut paper = nav().with_profile(Profile::Paper);
        assert!(!paper.uses_costmap());
        paper.start(&grid, start, goal).unwrap();
        assert!(paper.costmap().is_none());
        // Asked for explicitly, the paper profile plans on it too.
        let mut asked = nav()
            .with_profile(Profile::Paper)
            .with_costmap(CostmapConfig {
                enabled: Some(true),
                ..CostmapConfig::default()
            });
        asked.start(&grid, start, goal).unwrap();
        assert!(asked.costmap().is_some());
    }
}
