//! The simulator, the scenario files and the navigation methods, end to end.

use fusionnav::global::{GlobalPlanner, ImprovedAStar, ImprovedConfig};
use fusionnav::grid::{Cell, CellState, OccupancyGrid};
use fusionnav::local::{DwaWeights, Pose};
use fusionnav::nav::{key_nodes, Method};
use fusionnav::sim::{
    run_episode, Episode, MovingObstacle, Outcome, PathEnd, Scenario, ScenarioError,
};
use std::path::{Path, PathBuf};

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/scenarios")
}

fn load(name: &str) -> Scenario {
    let path = scenarios_dir().join(format!("{name}.toml"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

const PAPER: [&str; 3] = ["paper-static", "paper-dynamic", "paper-static-blocked"];

/// Every command of the trace lies in V_s and within one control period of acceleration of the
/// previous one (the first of rest).
fn assert_limits(scenario: &Scenario, episode: &Episode) {
    let c = &scenario.dwa;
    let eps = 1e-9;
    let dv = c.max_accel * c.control_period + eps;
    let dw = c.max_yaw_accel_deg.to_radians() * c.control_period + eps;
    let w_max = c.max_yaw_rate_deg.to_radians() + eps;
    let (mut v0, mut w0) = (0.0, 0.0);
    for (i, r) in episode.trace.iter().enumerate() {
        let (v, w) = (r.twist.v, r.twist.omega);
        let at = || {
            format!(
                "{} / {} cycle {i} t = {}",
                scenario.name, episode.method, r.time
            )
        };
        assert!(
            v >= c.min_speed - eps && v <= c.max_speed + eps,
            "v = {v} at {}",
            at()
        );
        assert!(w.abs() <= w_max, "omega = {w} at {}", at());
        assert!((v - v0).abs() <= dv, "dv = {} at {}", v - v0, at());
        assert!((w - w0).abs() <= dw, "domega = {} at {}", w - w0, at());
        (v0, w0) = (v, w);
    }
}

#[test]
fn every_step_respects_the_velocity_and_acceleration_limits() {
    for name in PAPER {
        let s = load(name);
        for method in Method::ALL {
            let e = run_episode(&s, method, None).unwrap();
            assert!(!e.trace.is_empty());
            assert_limits(&s, &e);
        }
    }
}

#[test]
fn the_paper_scenarios_reach_the_goal_with_astar_ga_dwa() {
    for name in ["paper-static", "paper-dynamic"] {
        let s = load(name);
        let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
        let m = &e.metrics;
        assert_eq!(m.outcome, Outcome::Reached, "{name}: {m:?}");
        assert_eq!(m.collisions, 0, "{name}");
        assert!(m.min_clearance > 0.0, "{name}: {}", m.min_clearance);
        let end = e.final_pose;
        let last = e.trace.last().unwrap().pose;
        // The last cycle's motion brought the robot within the tolerance.
        assert!(end.distance_to(s.goal.0, s.goal.1) <= s.sim.goal_tolerance);
        assert!(last.distance_to(s.goal.0, s.goal.1) > s.sim.goal_tolerance);
        // The robot cannot be shorter than the straight line nor faster than V_max.
        let straight = s.start.distance_to(s.goal.0, s.goal.1);
        assert!(m.path_length > straight, "{name}: {}", m.path_length);
        assert!(m.nav_time_s >= m.path_length / s.dwa.max_speed);
        assert!(m.cycles as f64 * s.dwa.control_period - m.nav_time_s < 1e-6);
        assert_eq!(e.key_nodes().last(), Some(&s.goal));
    }
}

#[test]
fn the_same_scenario_and_seed_give_byte_identical_traces() {
    for name in ["paper-dynamic", "paper-static-blocked"] {
        let mut s = load(name);
        s.robot.sensor_noise = 0.05; // randomness from the seeded generator
        for method in Method::ALL {
            let a = run_episode(&s, method, None).unwrap();
            let b = run_episode(&s, method, None).unwrap();
            assert_eq!(a.trace_csv(), b.trace_csv(), "{name} / {method}");
            assert_eq!(a.metrics.outcome, b.metrics.outcome);
            assert_eq!(
                a.metrics.path_length.to_bits(),
                b.metrics.path_length.to_bits()
            );
            assert_eq!(a.plans, b.plans);
        }
    }
}

#[test]
fn sensor_noise_follows_the_seed() {
    let mut s = load("paper-dynamic");
    s.robot.sensor_noise = 0.3;
    let a = run_episode(&s, Method::AStarGaDwa, None)
        .unwrap()
        .trace_csv();
    s.seed += 1;
    let b = run_episode(&s, Method::AStarGaDwa, None)
        .unwrap()
        .trace_csv();
    assert_ne!(a, b, "noise on the seen obstacle should change the run");
}

#[test]
fn trace_csv_has_one_row_per_cycle() {
    let s = load("paper-static");
    let e = run_episode(&s, Method::AStarDwa, None).unwrap();
    let csv = e.trace_csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("time,x,y,yaw,v,omega,subgoal_x,subgoal_y,braking")
    );
    assert_eq!(lines.count(), e.metrics.cycles);
    assert!(csv
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("0.000,0.500000,29.500000,-0.785398,"));
}

#[test]
fn metrics_serialise_with_the_json_names() {
    let s = load("paper-static");
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    let text = toml::to_string(&e.metrics).unwrap();
    for key in [
        "outcome",
        "path_length",
        "nav_time_s",
        "planning_ms_total",
        "cycle_ms_mean",
        "cycle_ms_max",
        "min_clearance",
        "replans",
        "collisions",
    ] {
        assert!(
            text.contains(&format!("{key} = ")),
            "{key} missing in\n{text}"
        );
    }
    assert!(text.contains("outcome = \"reached\""), "{text}");
    assert!(e.metrics.planning_ms_total >= e.metrics.cycle_ms_mean);
    assert!(e.metrics.cycle_ms_max >= e.metrics.cycle_ms_mean);
}

#[test]
fn a_replan_happens_when_an_unknown_obstacle_blocks_the_path_and_not_when_off() {
    let mut s = load("paper-static-blocked");
    // m-astar-dwa's clearance-keeping path goes west of the block and never sees it.
    for method in [Method::AStarDwa, Method::AStarGaDwa] {
        let on = run_episode(&s, method, None).unwrap();
        assert!(!on.discoveries.is_empty(), "{method}: the block is seen");
        assert!(on.metrics.replans >= 1, "{method}: {:?}", on.metrics);
        assert_eq!(on.plans.len(), on.metrics.replans + 1);
        assert!(on.plans[1].time > 0.0);
        assert_eq!(on.metrics.outcome, Outcome::Reached, "{method}");
    }
    s.navigator.replan = false;
    for method in Method::ALL {
        let off = run_episode(&s, method, None).unwrap();
        assert_eq!(off.metrics.replans, 0, "{method}");
        assert_eq!(off.plans.len(), 1);
    }
}

#[test]
fn a_replan_goes_round_a_pillar_in_a_corridor() {
    // A 4-cell corridor, an unknown pillar on the straight path.
    let map = OccupancyGrid::new(20, 4, 1.0).unwrap();
    let mut s = Scenario::new(map, Pose::new(1.5, 1.5, 0.0), (18.5, 1.5));
    s.unknown_obstacles = vec![Cell::new(10, 1)];
    // Slow enough to stop within the 5 m sensor range (from 3 m/s at 0.3 m/s^2: 15 m).
    s.dwa.max_speed = 1.0;
    // The paper's navigator: this checks the replan itself. (The robust profile's replan comes
    // at another place and takes the 1 m gap below the pillar, narrower than the DWA's 1.3 m
    // collision diameter; its recovery then marks that gap impassable.)
    s.profile = fusionnav::nav::Profile::Paper;
    let on = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(on.metrics.outcome, Outcome::Reached);
    assert_eq!(on.metrics.replans, 1);
    assert!(!on.plans[1].cells.contains(&Cell::new(10, 1)));
    assert_eq!(on.discoveries.len(), 1);
    assert!(
        on.discoveries[0].time > 0.0,
        "seen on the way, not from the start"
    );
    s.navigator.replan = false;
    let off = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(off.metrics.replans, 0);
    assert!(off.plans[0].cells.contains(&Cell::new(10, 1)));
}

#[test]
fn key_nodes_of_the_improved_path_on_the_paper_map() {
    let s = load("paper-static");
    // astar-ga-dwa plans with the paper's improved A*.
    let mut planner = ImprovedAStar::new(ImprovedConfig::paper());
    let start = s.map.world_to_cell(s.start.x, s.start.y).unwrap();
    let goal = s.map.world_to_cell(s.goal.0, s.goal.1).unwrap();
    assert_eq!((start, goal), (Cell::new(0, 29), Cell::new(23, 4)));
    let plan = planner.plan(&s.map, start, goal).unwrap();
    let nodes = key_nodes(&s.map, &plan.waypoints);
    // The turning points and the goal; the start is not a key node.
    let want: Vec<(f64, f64)> = plan.waypoints[1..]
        .iter()
        .map(|&c| s.map.cell_center(c))
        .collect();
    assert_eq!(nodes, want);
    assert_eq!(nodes.last(), Some(&(23.5, 4.5)));
    // The same key nodes from the full cell path of a grid search.
    let cells_nodes = key_nodes(&s.map, &plan.cells);
    assert_eq!(cells_nodes.last(), nodes.last());
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(e.plans[0].key_nodes, nodes);
}

#[test]
fn an_unreachable_goal_is_no_path() {
    let mut map = OccupancyGrid::new(10, 10, 1.0).unwrap();
    for i in 6..10 {
        map.set(Cell::new(i, 6), CellState::Occupied);
        map.set(Cell::new(6, i), CellState::Occupied);
    }
    let s = Scenario::new(map, Pose::new(1.5, 1.5, 0.0), (8.5, 8.5));
    for method in Method::ALL {
        let e = run_episode(&s, method, None).unwrap();
        assert_eq!(e.metrics.outcome, Outcome::NoPath, "{method}");
        assert!(e.trace.is_empty() && e.plans.is_empty());
    }
}

#[test]
fn a_moving_obstacle_that_runs_the_robot_down_is_a_collision() {
    let map = OccupancyGrid::new(30, 5, 1.0).unwrap();
    let mut s = Scenario::new(map, Pose::new(10.5, 2.5, 0.0), (28.5, 2.5));
    // Charging from behind at 3 m/s; the DWA takes it as standing still.
    s.moving_obstacles = vec![MovingObstacle::new(
        vec![(1.0, 2.5), (29.0, 2.5)],
        3.0,
        0.5,
        PathEnd::Stop,
    )];
    let e = run_episode(&s, Method::AStarDwa, None).unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Collision);
    assert_eq!(e.metrics.collisions, 1);
    assert!(e.metrics.min_clearance < 0.0);
    s.sim.stop_on_collision = false;
    let e = run_episode(&s, Method::AStarDwa, None).unwrap();
    assert!(e.metrics.collisions >= 1);
    assert_ne!(e.metrics.outcome, Outcome::Collision);
}

#[test]
fn the_time_limit_ends_an_episode() {
    let mut s = load("paper-static");
    s.sim.time_limit = 5.0;
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Timeout);
    assert!((e.metrics.nav_time_s - 5.0).abs() < 1e-9);
    assert_eq!(e.metrics.cycles, 50);
}

#[test]
fn a_robot_that_cannot_get_closer_is_stuck() {
    // The goal behind an unknown wall across the whole corridor: once it is seen there is no
    // path, the replan fails, and the robot waits in front of it.
    let map = OccupancyGrid::new(20, 4, 1.0).unwrap();
    let mut s = Scenario::new(map, Pose::new(1.5, 1.5, 0.0), (18.5, 1.5));
    s.unknown_obstacles = (0..4).map(|y| Cell::new(12, y)).collect();
    s.sim.stuck_time = 10.0;
    s.dwa.max_speed = 1.0;
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Stuck, "{:?}", e.metrics);
    assert_eq!(e.metrics.collisions, 0);
    assert!(e.metrics.replan_failures >= 1);
}

#[test]
fn a_route_that_leads_away_from_the_goal_is_progress_not_stuck() {
    // A hairpin: the goal 4 m north of the start behind a wall with its only gap at the east
    // end, so the robot drives 16 m away from the goal first, far longer than `stuck_time`.
    let mut map = OccupancyGrid::new(20, 9, 1.0).unwrap();
    for x in 0..18 {
        map.set(Cell::new(x, 4), CellState::Occupied);
    }
    let mut s = Scenario::new(map, Pose::new(1.5, 2.5, 0.0), (1.5, 6.5));
    s.sim.stuck_time = 8.0;
    s.dwa.max_speed = 1.0;
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
    // The straight line to the goal grew for longer than `stuck_time`: a straight-line rule
    // would have called the run stuck.
    let d0 = 4.0f64;
    let closer =
        |r: &fusionnav::sim::TraceRow| r.pose.distance_to(1.5, 6.5) < d0 - s.sim.stuck_distance;
    let first_closer = e.trace.iter().find(|r| closer(r)).unwrap().time;
    assert!(first_closer > 2.0 * s.sim.stuck_time, "{first_closer}");
}

#[test]
fn given_weights_replace_the_methods_own() {
    let s = load("paper-static");
    let w = DwaWeights::from_slice(&[0.3, 1.0, 0.3]).unwrap();
    let e = run_episode(&s, Method::AStarGaDwa, Some(w)).unwrap();
    assert_eq!(e.weights, w);
    let d = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(d.weights, Method::AStarGaDwa.default_weights());
    let bad = DwaWeights { heading: -1.0, ..w };
    let err = run_episode(&s, Method::AStarGaDwa, Some(bad)).unwrap_err();
    assert!(err.to_string().contains("weights.heading"), "{err}");
}

// ---- malformed scenarios ----

const GOOD: &str = r#"
map = "../maps/paper-30x30.txt"
coordinates = "paper"

[start]
x = 1
y = 30

[goal]
x = 24
y = 5

[[moving_obstacles]]
path = [[23, 8], [27, 5]]
speed = 0.3
radius = 0.5
"#;

fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml_str(text, &scenarios_dir().join("malformed.toml"))
}

fn error_of(text: &str) -> String {
    match parse(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_good_scenario_parses() {
    let s = parse(GOOD).unwrap();
    assert_eq!(s.name, "malformed");
    assert_eq!((s.start.x, s.start.y, s.start.theta), (0.5, 29.5, 0.0));
    assert_eq!(s.moving_obstacles[0].end, PathEnd::Reverse);
    assert!(s.dwa_weights.is_none());
    // A mover may start partway into its walk: 2 s in, at 0.3 m/s, it is 0.6 m along.
    let phased = parse(&GOOD.replace("radius = 0.5", "radius = 0.5\nphase = 2.0")).unwrap();
    let (m, m0) = (&phased.moving_obstacles[0], &s.moving_obstacles[0]);
    assert_eq!(m.phase, 2.0);
    assert_eq!(m.position_at(1.0), m0.position_at(3.0));
}

#[test]
fn unknown_keys_are_named_with_file_and_line() {
    let cases = [
        (
            GOOD.replace("coordinates", "seed2 = 3\ncoordinates"),
            "seed2",
        ),
        (format!("{GOOD}\n[sim]\ntime_limt = 5\n"), "time_limt"),
        (format!("{GOOD}\n[dwa]\nmax_sped = 1.0\n"), "max_sped"),
        (format!("{GOOD}\n[dwa.weights]\nheadin = 1.0\n"), "headin"),
        (format!("{GOOD}\n[navigator]\ndth = 1.0\n"), "dth"),
        (format!("{GOOD}\n[robot]\nsize = 1.0\n"), "size"),
        (
            GOOD.replace("radius = 0.5", "radius = 0.5\ncolour = \"yellow\""),
            "colour",
        ),
        (GOOD.replace("y = 30", "y = 30\nyaw = 1"), "yaw"),
    ];
    for (text, key) in cases {
        let err = error_of(&text);
        assert!(err.contains("malformed.toml"), "{err}");
        assert!(err.contains(key), "{key}: {err}");
        assert!(err.contains("line"), "{key}: {err}");
    }
}

#[test]
fn bad_values_are_named() {
    let cases: Vec<(String, &str)> = vec![
        (GOOD.replace("\"paper\"", "\"polar\""), "polar"),
        (GOOD.replace("speed = 0.3", "speed = \"fast\""), "speed"),
        (
            GOOD.replace("speed = 0.3", "speed = -0.3"),
            "moving_obstacles[0].speed",
        ),
        (
            GOOD.replace("radius = 0.5", "radius = -1"),
            "moving_obstacles[0].radius",
        ),
        (
            GOOD.replace("[27, 5]", "[31, 5]"),
            "moving_obstacles[0].path[1]",
        ),
        (
            GOOD.replace("radius = 0.5", "radius = 0.5\nphase = -2.0"),
            "moving_obstacles[0].phase",
        ),
        (
            format!("{GOOD}\n[navigator.tracker]\nwalker_turn_back = -1.0\n"),
            "navigator.tracker.walker_turn_back",
        ),
        (
            format!("{GOOD}\n[navigator.tracker]\nalpha = 0\n"),
            "navigator.tracker.alpha",
        ),
        (
            format!("{GOOD}\n[dwa]\npredict_time = -3.0\n"),
            "dwa.predict_time",
        ),
        (
            format!("{GOOD}\n[dwa.weights]\nvelocity = -0.1\n"),
            "dwa.weights.velocity",
        ),
        (format!("{GOOD}\n[sim]\ntime_limit = 0\n"), "sim.time_limit"),
        (
            format!("{GOOD}\n[navigator]\nd_th = -1.0\n"),
            "navigator.d_th",
        ),
        (
            format!("{GOOD}\n[robot]\nsensor_range = -5.0\n"),
            "robot.sensor_range",
        ),
        (
            format!("{GOOD}\n[[unknown_obstacles]]\ncell = [21.5, 12]\n"),
            "unknown_obstacles[0].cell",
        ),
        (
            format!("{GOOD}\n[[unknown_obstacles]]\ncell = [0, 12]\n"),
            "unknown_obstacles[0].cell",
        ),
        (
            format!("{GOOD}\n[[unknown_obstacles]]\nmin = [1, 1]\n"),
            "unknown_obstacles[0]",
        ),
        (GOOD.replace("x = 24", "x = 40"), "`goal`"),
        (
            GOOD.replace("../maps/paper-30x30.txt", "../maps/missing.txt"),
            "missing.txt",
        ),
    ];
    for (text, needle) in cases {
        let err = error_of(&text);
        assert!(err.contains("malformed.toml"), "{err}");
        assert!(err.contains(needle), "{needle}: {err}");
    }
}

#[test]
fn a_start_in_an_obstacle_names_the_field_and_cell() {
    // Paper cell (2, 27) is occupied on the 30x30 map (file row 3, column 1).
    let err = error_of(&GOOD.replace("x = 1\ny = 30", "x = 2\ny = 27"));
    assert!(err.contains("`start` = (2, 27)"), "{err}");
    assert!(err.contains("blocked map cell (2, 27)"), "{err}");
    // In an unknown obstacle.
    let text = format!("{GOOD}\n[[unknown_obstacles]]\ncell = [24, 5]\n");
    let err = error_of(&text);
    assert!(
        err.contains("`goal`") && err.contains("unknown obstacle (24, 5)"),
        "{err}"
    );
    // A robot too big for its start cell.
    let err = error_of(&format!("{GOOD}\n[robot]\nradius = 0.6\n"));
    assert!(err.contains("`start`") && err.contains("touches"), "{err}");
}

/// Issue 10's corridor regression: the improved `astar-ga-dwa` gave up in this 16 x 4 m
/// corridor with one unknown pillar. The replan round the pillar ran along the one-cell row
/// between it and the map's border, which the costmap allows for the 0.4 m robot but in which
/// no pose keeps the DWA's 0.54 m collision radius; the robot stopped at the pillar's corner.
/// Now the navigator marks such path cells impassable and replans before it gets there.
#[test]
fn corridor_pillar_regression() {
    let map = OccupancyGrid::new(16, 4, 1.0).unwrap();
    let mut scenario = Scenario::new(map, Pose::new(1.5, 1.5, 0.0), (14.5, 1.5));
    scenario.unknown_obstacles = vec![Cell::new(8, 1)];
    let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
    assert_eq!(
        episode.metrics.outcome,
        Outcome::Reached,
        "{}",
        episode.reason
    );
    // Round the pillar's open side at once, not after a recovery.
    assert_eq!(episode.metrics.recoveries, 0, "{:?}", episode.events);
    assert!(episode
        .trace
        .iter()
        .all(|s| s.pose.y > 1.0 || s.pose.x < 7.0 || s.pose.x > 10.0));
}

/// Issue 10's stuck runs in 1 m corridors along the map's border (nav-train's mazes and rooms):
/// with the paper's obstacle model (obstacles inset to their centres, the collision radius grown
/// by the inset) the local map's fence stood right at the border, so a one-cell corridor
/// between a wall and the border was 0.7 m wide for the 0.74 m collision radius of a 0.1 m
/// robot, and the robot stopped in it. The robust profile draws the border where a wall of map
/// cells beyond it would be, as wide as a corridor between two walls.
#[test]
fn a_one_cell_corridor_along_the_border_is_driven_through() {
    // 14 x 5 cells: open for x = 0..=1, walled above row 0 for x >= 2, so the way runs from the
    // open end into the row along the bottom border (the robot enters it from outside).
    let mut map = OccupancyGrid::new(14, 5, 1.0).unwrap();
    for x in 2..14 {
        for y in 1..5 {
            map.set(Cell::new(x, y), CellState::Occupied);
        }
    }
    let text = "map = \"border.txt\"\ncoordinates = \"world\"\n[start]\nx = 0.9\ny = 3.5\n\
                yaw_deg = -90.0\n[goal]\nx = 12.5\ny = 0.5\n[robot]\nradius = 0.1\n\
                sensor_range = 10.0\n[sim]\nobstacle_inset = 0.5\n";
    let scenario = Scenario::from_toml_str_with_map(text, Path::new("border.toml"), map).unwrap();
    let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
    assert_eq!(
        episode.metrics.outcome,
        Outcome::Reached,
        "{}",
        episode.reason
    );
    assert_eq!(episode.metrics.collisions, 0);
    assert_eq!(episode.metrics.recoveries, 0, "{:?}", episode.events);
}

/// Every value a loaded scenario holds, exactly (`{:?}` of `f64` round-trips).
fn values(s: &Scenario) -> String {
    format!(
        "{:?}",
        (
            (&s.name, &s.description, s.coordinates, s.seed, s.profile),
            (s.start, s.goal, &s.unknown_obstacles, &s.moving_obstacles),
            (&s.robot, &s.dwa, &s.dwa_weights, &s.navigator),
            (&s.costmap, &s.sim, &s.given, &s.map_path),
        )
    )
}

#[test]
fn every_committed_scenario_file_survives_being_written_through_the_schema() {
    use fusionnav::sim::scenario::ScenarioFile;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments");
    let mut checked = 0;
    for set in [
        "scenarios",
        "train",
        "heldout",
        "nav-train",
        "nav-heldout",
        "robot-scale",
    ] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(root.join(set))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        files.sort();
        for path in files {
            let text = std::fs::read_to_string(&path).unwrap();
            let Ok(loaded) = Scenario::from_toml_str(&text, &path) else {
                continue; // not a scenario (a weights or settings file)
            };
            let file = ScenarioFile::from_toml_str(&text, &path).unwrap();
            let written = file.to_toml().unwrap();
            let again = Scenario::from_toml_str_with_map(&written, &path, loaded.map.clone())
                .unwrap_or_else(|e| panic!("{}: {e}\n{written}", path.display()));
            assert_eq!(values(&again), values(&loaded), "{}", path.display());
            assert_eq!(
                ScenarioFile::from_toml_str(&written, &path).unwrap(),
                file,
                "{}",
                path.display()
            );
            checked += 1;
        }
    }
    assert!(checked >= 100, "only {checked} scenario files");
}

#[test]
fn a_bad_navigator_setting_is_named_as_the_navigators() {
    let text = std::fs::read_to_string(scenarios_dir().join("paper-static.toml")).unwrap();
    let path = scenarios_dir().join("paper-static.toml");
    let bad = format!("{text}\n[navigator]\nlookahead = -2\n");
    let bad = if text.contains("[navigator]") {
        text.replace("[navigator]", "[navigator]\nlookahead = -2")
    } else {
        bad
    };
    let err = Scenario::from_toml_str(&bad, &path).unwrap_err();
    let field = err.field().expect("a field error");
    assert_eq!(field.field, "navigator.lookahead");
    assert_eq!(field.value, "-2");
    let msg = err.to_string();
    assert!(
        msg.contains("paper-static.toml") && msg.contains("`navigator.lookahead` = -2"),
        "{msg}"
    );
    assert!(!msg.contains("DWA"), "{msg}");
    // Built in code, the navigator names it too.
    let config = fusionnav::nav::NavigatorConfig {
        lookahead: -2.0,
        ..Default::default()
    };
    let Err(e) =
        Method::AStarDwa.navigator(None, config, fusionnav::local::DwaConfig::default(), 0.3)
    else {
        panic!("a negative lookahead was accepted");
    };
    assert!(matches!(e, fusionnav::nav::NavigatorError::Invalid(ref f) if f.field == "lookahead"));
    assert_eq!(
        e.to_string(),
        "navigator setting `lookahead` = -2: must be a positive finite number"
    );
}
