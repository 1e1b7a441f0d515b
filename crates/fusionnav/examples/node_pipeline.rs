//! The ROS nodes' pipeline without ROS (as `tests/integration/node_loop.rs` drives it) on the
//! robot-scale held-out sets, each scenario twice: scans placed at the true pose, and every other
//! scan placed at the pose of one physics step (20 ms) before it was taken. Prints the outcome,
//! the recoveries and the most unexplained points (taken for people) in one scan.
//!
//! `cargo run --release -p fusionnav --example node_pipeline` (from the repository root).
use fusionnav::grid::UnknownPolicy;
use fusionnav::local::{Circle, RobotState};
use fusionnav::nav::{Perception, ReplanClock};
use fusionnav::node::navigate::ScanKnowledge;
use fusionnav::node::NodeConfig;
use fusionnav::sim::robot::SimRobot;
use fusionnav::sim::scan::{cast_scan, ScanGeometry};
use fusionnav::sim::Scenario;

/// One drive of the scenario at `path`; `lag`: every other scan placed 20 ms off.
fn drive(path: &std::path::Path, lag: bool) -> String {
    let scenario = Scenario::load(path).unwrap();
    let file: toml::Value = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut t = toml::map::Map::new();
    t.insert("robot".into(), file["robot"].clone());
    let cfg = NodeConfig::from_value(toml::Value::Table(t)).unwrap();
    let grid = scenario
        .map
        .clone()
        .with_unknown_policy(UnknownPolicy::Blocked);
    let resolved = cfg.params.resolve(grid.resolution(), &cfg.given).unwrap();
    let mut active = cfg.clone();
    active.params.apply(&resolved);
    let p = active.params.clone();
    let mut scans = ScanKnowledge::new(grid, &p);
    let mut nav = active
        .navigator()
        .unwrap()
        .with_replan_clock(ReplanClock::Simulated);
    let mut robot = SimRobot::new(&scenario);
    let geometry = ScanGeometry::full_circle(360, scenario.robot.sensor_range);
    if nav
        .start(scans.knowledge().grid(), robot.pose(), scenario.goal)
        .is_err()
    {
        return "no plan".into();
    }
    let period = p.dwa.control_period;
    let (mut generation, mut circles, mut points) = (0u64, vec![], vec![]);
    let mut before = robot.pose();
    let mut max_pts = 0usize;
    for k in 0..(scenario.sim.time_limit / period) as u32 {
        let t = k as f64 * period;
        let pose = robot.pose();
        if pose.distance_to(scenario.goal.0, scenario.goal.1) <= p.goal_tolerance {
            return format!(
                "reached {t:.1} s coll {} rec {} maxpts {max_pts}",
                robot.summary().collisions,
                nav.recoveries()
            );
        }
        let ranges = cast_scan(robot.world(), robot.time(), pose, &geometry);
        points.clear();
        let placed = if lag && k % 2 == 1 { before } else { pose };
        if scans.update(
            placed,
            &geometry,
            &ranges,
            p.robot.sensor_range,
            &mut points,
        ) {
            generation += 1;
        }
        max_pts = max_pts.max(points.len());
        circles.clear();
        circles.extend(points.iter().map(|&(x, y)| Circle::new(x, y, 0.0)));
        let perception = Perception {
            generation,
            ..scans.knowledge().perception(&circles)
        };
        let cmd = nav.step(t, &RobotState::new(pose, robot.twist()), &perception);
        for _ in 0..5 {
            before = robot.pose();
            robot.step(cmd.twist, period / 5.0);
        }
    }
    format!(
        "FAILED coll {} rec {} maxpts {max_pts}: {}",
        robot.summary().collisions,
        nav.recoveries(),
        nav.gave_up().unwrap_or("time limit")
    )
}

fn main() {
    for set in [
        "experiments/robot-scale/heldout-tb3",
        "experiments/robot-scale/heldout-r25",
    ] {
        let mut files: Vec<_> = std::fs::read_dir(set)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        files.sort();
        for f in files {
            let name = f.file_stem().unwrap().to_string_lossy().to_string();
            println!(
                "{name:24} exact: {:50} | lag: {}",
                drive(&f, false),
                drive(&f, true)
            );
        }
    }
}
