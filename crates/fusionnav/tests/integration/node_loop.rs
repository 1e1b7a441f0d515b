//! The ROS nodes' pipeline without ROS, on the simulated clock: a 360-beam scan cast in the true
//! world, marking and clearing and what the robot knows updated with the changed cells only
//! ([`ScanKnowledge`], as the node keeps it), the scan's unexplained points handed to the
//! navigator as moving obstacles, and the navigator the node makes ([`NodeConfig::navigator`]) stepping at the control rate. This is
//! `crates/fusionnav-ros/tests/e2e-willow.sh` with the transport and the wall clock left out.

use fusionnav::grid::UnknownPolicy;
use fusionnav::local::{Circle, RobotState};
use fusionnav::nav::{Perception, ReplanClock};
use fusionnav::node::navigate::ScanKnowledge;
use fusionnav::node::NodeConfig;
use fusionnav::sim::robot::SimRobot;
use fusionnav::sim::scan::{cast_scan, ScanGeometry};
use fusionnav::sim::Scenario;
use std::path::Path;

/// Where one drive ended: `Ok((time, recoveries))` at the goal, else `Err((distance to the goal,
/// why))`. With `lagging_pose`, every other scan is placed at the pose of one physics step (20
/// ms) before it was taken, as a node placing scans at the nearest odometry sample would.
fn drive(
    scenario: &Scenario,
    params: &str,
    limit_s: f64,
    lagging_pose: bool,
) -> Result<(f64, usize), (f64, String)> {
    let cfg = NodeConfig::from_value(toml::from_str(params).unwrap()).unwrap();
    let grid = scenario
        .map
        .clone()
        .with_unknown_policy(UnknownPolicy::Blocked);
    let resolved = cfg.params.resolve(grid.resolution(), &cfg.given).unwrap();
    let mut active = cfg.clone();
    active.params.apply(&resolved);
    let p = active.params.clone();
    let mut scans = ScanKnowledge::new(grid, &p);
    // The simulated replan clock, so that the drive is deterministic.
    let mut nav = active
        .navigator()
        .unwrap()
        .with_replan_clock(ReplanClock::Simulated);
    let mut robot = SimRobot::new(scenario);
    let geometry = ScanGeometry::full_circle(360, scenario.robot.sensor_range);
    nav.start(scans.knowledge().grid(), robot.pose(), scenario.goal)
        .unwrap();
    let period = p.dwa.control_period;
    let (mut generation, mut circles, mut points) = (0u64, vec![], vec![]);
    let mut before_last_step = robot.pose();
    for k in 0..(limit_s / period) as u32 {
        let t = k as f64 * period;
        let pose = robot.pose();
        let d = pose.distance_to(scenario.goal.0, scenario.goal.1);
        if d <= p.goal_tolerance {
            assert_eq!(robot.summary().collisions, 0, "no collision on the way");
            return Ok((t, nav.recoveries()));
        }
        let ranges = cast_scan(robot.world(), robot.time(), pose, &geometry);
        points.clear();
        let placed = if lagging_pose && k % 2 == 1 {
            before_last_step
        } else {
            pose
        };
        if scans.update(
            placed,
            &geometry,
            &ranges,
            p.robot.sensor_range,
            &mut points,
        ) {
            generation += 1;
        }
        circles.clear();
        circles.extend(points.iter().map(|&(x, y)| Circle::new(x, y, 0.0)));
        let knowledge = scans.knowledge();
        let perception = Perception {
            generation,
            ..knowledge.perception(&circles)
        };
        let cmd = nav.step(t, &RobotState::new(pose, robot.twist()), &perception);
        for _ in 0..5 {
            before_last_step = robot.pose();
            robot.step(cmd.twist, period / 5.0);
        }
    }
    let pose = robot.pose();
    let why = nav.gave_up().unwrap_or("time limit").to_string();
    Err((pose.distance_to(scenario.goal.0, scenario.goal.1), why))
}

/// The Willow corridor of `e2e-willow.sh`, with its navigator parameters. The boxes the map
/// lacks used to come back in every scan as unexplained points: the navigator took them for
/// people in the way and waited in front of a box until it gave up (7.4 m short, at the second
/// box; with only the static-mark rule 17.2 m short at the first, where returns on the box's
/// face rounded into the free cell before it, whose mark the next scan cleared).
/// The Willow corridor's navigator parameters, as `e2e-willow.sh` gives them.
const WILLOW_PARAMS: &str = "goal_tolerance = 0.25\nlocal_resolution = 0.05\n\
                  [robot]\nradius = 0.2\nsensor_range = 4.0\n\
                  [dwa]\nmax_speed = 0.6\ncollision_radius = 0.28\nclearance_cap = 0.5\n\
                  [navigator]\nd_th = 0.4\nlookahead = 1.0\n";

fn willow_corridor() -> Scenario {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    Scenario::load(&dir.join("../../experiments/robot-scale/willow-corridor.toml")).unwrap()
}

/// The Willow corridor of `e2e-willow.sh`, with its navigator parameters. The boxes the map
/// lacks used to come back in every scan as unexplained points: the navigator took them for
/// people in the way and waited in front of a box until it gave up (7.4 m short, at the second
/// box; with only the static-mark rule 17.2 m short at the first, where returns on the box's
/// face rounded into the free cell before it, whose mark the next scan cleared).
#[test]
fn the_node_pipeline_drives_past_the_boxes_on_the_willow_corridor() {
    match drive(&willow_corridor(), WILLOW_PARAMS, 240.0, false) {
        // `fusionnav simulate` arrives after 152-156 s with the three methods (75-87 s before
        // session 24's cap for movers hidden behind the corridor's doors; here 178.8 s).
        Ok((t, _)) => assert!(t < 200.0, "reached, but only after {t:.1} s"),
        Err((d, why)) => panic!("stopped {d:.1} m short of the goal: {why}"),
    }
}

/// The same with every other scan placed 20 ms off (what the ROS e2e did under load, when a
/// scan came before the odometry of its stamp): those scans put the returns on the boxes' faces
/// in the free cells before them, and the walls' returns beside the walls. Taken for people,
/// they held the robot before the second box until it gave up 7.5 m short (and the ROS e2e
/// 30 s or more); now returns next to a static mark are static, and returns within
/// 5 cm of the map's walls are the walls'.
#[test]
fn scans_placed_a_little_off_are_not_taken_for_people_on_the_willow_corridor() {
    match drive(&willow_corridor(), WILLOW_PARAMS, 240.0, true) {
        Ok((t, recoveries)) => {
            assert!(t < 200.0, "reached, but only after {t:.1} s");
            assert_eq!(recoveries, 0, "reached after {t:.1} s");
        }
        Err((d, why)) => panic!("stopped {d:.1} m short of the goal: {why}"),
    }
}
