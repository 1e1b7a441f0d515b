//! Robots given only their size and limits reach goals on ROS maps made by real robots (issue 11):
//! a TurtleBot3 Burger (0.105 m, 0.22 m/s, 2.84 rad/s, 2.5 m/s², 3.2 rad/s²: turtlebot3_navigation's
//! `dwa_local_planner_params_burger.yaml`, rotating in place) and a 0.25 m robot at 1 m/s, on
//! `tb3_sandbox` and `depot`, with all three methods in the robust profile (every other setting
//! derived by `nav::robot::resolve`).
//!
//! The scenarios are `tests/data/robot/*-1-*.toml` (seed 1 of `tests/data/robot/pairs.py`), the
//! set the derived defaults were debugged on; the held-out set (seed 100, also on the Willow
//! Garage map) is `experiments/robot-scale/heldout-*`, run with `fusionnav bench-nav`.
//! `depot-r25-1-0` is the narrow-passage goal: every route from its start to its goal passes
//! closer than 3 r to a wall, so through a gap narrower than three robot diameters (checked
//! below from the map).

use fusionnav::grid::{Cell, DistanceField};
use fusionnav::nav::robot::inflation_radius;
use fusionnav::nav::Method;
use fusionnav::sim::{run_episode, Outcome, Scenario};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};

fn robot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/robot")
}

fn load(name: &str) -> Scenario {
    let path = robot_dir().join(format!("{name}.toml"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// One scenario per (map, robot), the narrow one among them.
const REACH: [&str; 4] = [
    "tb3_sandbox-tb3-1-0",
    "tb3_sandbox-r25-1-2",
    "depot-tb3-1-0",
    "depot-r25-1-0",
];

#[test]
fn a_turtlebot3_and_a_0_25_m_robot_reach_their_goals_with_every_method() {
    let mut failed = Vec::new();
    for name in REACH {
        let s = load(name);
        // Given only the size and limits: no [dwa], [navigator] or [costmap] in the file.
        for key in [
            "dwa.predict_time",
            "navigator.d_th",
            "costmap.inflation_radius",
        ] {
            assert!(!s.given.contains(key), "{name} sets {key}");
        }
        for m in Method::ALL {
            let e = run_episode(&s, m, None).unwrap();
            if e.metrics.outcome != Outcome::Reached || e.metrics.collisions > 0 {
                failed.push(format!("{name} {m}: {}", e.reason));
            }
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

/// Cells reachable from `from` (8-connected) through cells whose distance to the nearest
/// blocked cell is at least `min` m.
fn component(field: &DistanceField, w: u32, h: u32, from: Cell, min: f64) -> Vec<bool> {
    let mut seen = vec![false; (w * h) as usize];
    let ok = |c: Cell| field.at(c) >= min;
    if !ok(from) {
        return seen;
    }
    let mut queue = VecDeque::from([from]);
    seen[(from.y * w + from.x) as usize] = true;
    while let Some(c) = queue.pop_front() {
        for dy in -1i64..=1 {
            for dx in -1i64..=1 {
                let (x, y) = (c.x as i64 + dx, c.y as i64 + dy);
                if x < 0 || y < 0 || x >= w as i64 || y >= h as i64 {
                    continue;
                }
                let n = Cell::new(x as u32, y as u32);
                let i = (n.y * w + n.x) as usize;
                if !seen[i] && ok(n) {
                    seen[i] = true;
                    queue.push_back(n);
                }
            }
        }
    }
    seen
}

#[test]
fn the_narrow_goal_lies_behind_a_gap_narrower_than_three_robot_diameters() {
    let s = load("depot-r25-1-0");
    let r = s.robot.radius;
    let resolved = s.resolve().unwrap();
    let big_r = resolved.dwa.collision_radius;
    let grid = &s.map;
    let field = DistanceField::new(grid);
    let (w, h) = (grid.width(), grid.height());
    let start = grid.world_to_cell(s.start.x, s.start.y).unwrap();
    let goal = grid.world_to_cell(s.goal.0, s.goal.1).unwrap();
    let idx = (goal.y * w + goal.x) as usize;
    // Connected for the robot's collision radius, but not for 3 r: every route has a point
    // closer than 3 r to a wall, i.e. passes a gap narrower than 6 r.
    assert!(component(&field, w, h, start, big_r)[idx]);
    assert!(field.at(start) >= 3.0 * r && field.at(goal) >= 3.0 * r);
    assert!(!component(&field, w, h, start, 3.0 * r)[idx]);
}

#[test]
fn the_navigators_costmap_is_inflated_by_the_robot_models_formula() {
    for name in ["tb3_sandbox-tb3-1-0", "depot-r25-1-0"] {
        let s = load(name);
        let resolved = s.resolve().unwrap();
        let (r, res) = (s.robot.radius, s.map.resolution());
        let want = inflation_radius(r, r, res, 3.0);
        assert!((resolved.inflation_radius - want).abs() < 1e-12, "{name}");
        let mut nav = Method::AStarDwa
            .navigator(None, resolved.navigator, resolved.dwa.clone(), r)
            .unwrap()
            .with_profile(s.profile)
            .with_costmap(resolved.costmap);
        nav.start(&s.map, s.start, s.goal).unwrap();
        let built = nav.costmap().unwrap();
        assert!(
            (built.params().inflation_radius - want).abs() < 1e-12,
            "{name}"
        );
        assert_eq!(built.params().inscribed_radius, r);
    }
}
