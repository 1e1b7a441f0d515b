//! The robust navigator (following without orbiting, moving obstacles predicted, recovery) on
//! scenarios built to provoke each failure the paper's navigator shows.

use fusionnav::grid::{Cell, CellState, OccupancyGrid};
use fusionnav::local::Pose;
use fusionnav::nav::{Method, Profile};
use fusionnav::sim::sensor::MoverVisibility;
use fusionnav::sim::{run_episode, Episode, MovingObstacle, Outcome, PathEnd, Scenario};

/// A `w` x `h` map of 1 m cells, every cell occupied except those `free` says.
fn carve(w: u32, h: u32, free: impl Fn(u32, u32) -> bool) -> OccupancyGrid {
    let mut g = OccupancyGrid::new(w, h, 1.0).unwrap();
    for y in 0..h {
        for x in 0..w {
            if !free(x, y) {
                g.set(Cell::new(x, y), CellState::Occupied);
            }
        }
    }
    g
}

/// Total heading change (rad) over the trace: one orbit adds 2 pi.
fn turning(e: &Episode) -> f64 {
    e.trace
        .windows(2)
        .map(|w| fusionnav::local::normalize_angle(w[1].pose.theta - w[0].pose.theta).abs())
        .sum()
}

fn run(s: &Scenario, profile: Profile) -> Episode {
    let mut s = s.clone();
    s.profile = profile;
    run_episode(&s, Method::AStarGaDwa, None).unwrap()
}

#[test]
fn a_sharp_key_node_approached_at_full_speed_is_passed_without_orbiting() {
    // 43 m straight east along a 5 m corridor (Table 8's robot reaches 3 m/s, from which it
    // needs 15 m to stop), then a right angle north up a 5 m corridor.
    let map = carve(50, 50, |x, y| y < 5 || x >= 45);
    let mut s = Scenario::new(map, Pose::new(2.5, 2.5, 0.0), (47.5, 45.5));
    s.robot.sensor_range = 10.0;
    let e = run(&s, Profile::Robust);
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
    assert_eq!(e.metrics.collisions, 0);
    let top = e.trace.iter().map(|r| r.twist.v).fold(0.0, f64::max);
    assert!(top > 2.0, "came in at speed: {top} m/s");
    // No orbit: the heading turns through the corner's quarter turn and little else, and the
    // robot drives hardly more than the 86 m of the path.
    let turned = turning(&e);
    assert!(turned < std::f64::consts::PI, "turned {turned} rad");
    assert!(
        e.metrics.path_length < 1.1 * 86.0,
        "{}",
        e.metrics.path_length
    );
    assert_eq!(e.metrics.recoveries, 0);
}

#[test]
fn a_mover_crossing_a_narrow_passage_at_1_m_s_is_waited_for_or_passed_without_collision() {
    // A 3 m corridor north, crossed at its middle by a 3 m corridor east-west in which an
    // obstacle walks back and forth at 1 m/s.
    let map = carve(31, 21, |x, y| {
        (14..=16).contains(&x) || (9..=11).contains(&y)
    });
    let mut s = Scenario::new(map, Pose::new(15.5, 1.5, 90f64.to_radians()), (15.5, 19.5));
    s.robot.sensor_range = 10.0;
    s.sim.obstacle_inset = 0.5;
    s.moving_obstacles = vec![MovingObstacle::new(
        vec![(1.5, 10.5), (29.5, 10.5)],
        1.0,
        0.4,
        PathEnd::Reverse,
    )];
    for phase in 0..6 {
        // Shift the walk so that the robot meets the obstacle at different moments.
        let mut s = s.clone();
        let x0 = 1.5 + 4.5 * phase as f64;
        s.moving_obstacles[0].path = vec![(x0, 10.5), (29.5, 10.5), (1.5, 10.5)];
        s.moving_obstacles[0].end = PathEnd::Loop;
        let e = run(&s, Profile::Robust);
        assert_eq!(
            e.metrics.moving_collisions, 0,
            "phase {phase}: {}",
            e.reason
        );
        assert_eq!(
            e.metrics.outcome,
            Outcome::Reached,
            "phase {phase}: {}",
            e.reason
        );
    }
}

#[test]
fn a_sub_goal_behind_a_newly_seen_wall_makes_a_recovery_fire_then_the_goal_is_reached() {
    // An unknown U-shaped wall, open toward the robot, across the straight path; the navigator's
    // blocked-path replanning is off, so only a recovery can get the robot out.
    let map = OccupancyGrid::new(32, 17, 1.0).unwrap();
    let mut s = Scenario::new(map, Pose::new(3.5, 8.5, 0.0), (28.5, 8.5));
    s.robot.sensor_range = 10.0;
    s.navigator.replan = false;
    s.dwa.max_speed = 1.0;
    // The way round the U leads away from the goal for longer than the default 30 s.
    s.sim.stuck_time = 90.0;
    let mut wall: Vec<Cell> = (3..=13).map(|y| Cell::new(17, y)).collect();
    for x in 13..17 {
        wall.push(Cell::new(x, 3));
        wall.push(Cell::new(x, 13));
    }
    s.unknown_obstacles = wall;
    let robust = run(&s, Profile::Robust);
    let kinds: Vec<&str> = robust.events.iter().map(|e| e.kind.as_str()).collect();
    assert!(
        kinds.contains(&"clear-and-replan"),
        "{kinds:?}: {}",
        robust.reason
    );
    let first = &robust.events[0];
    assert!(first.reason.contains("behind an obstacle"), "{first:?}");
    assert_eq!(
        robust.metrics.outcome,
        Outcome::Reached,
        "{}",
        robust.reason
    );
    assert!(robust.metrics.recoveries >= 1);
    // The paper's navigator stays in the U, and the episode says why.
    let paper = run(&s, Profile::Paper);
    assert_ne!(paper.metrics.outcome, Outcome::Reached);
    assert!(paper.reason.starts_with("stuck"), "{}", paper.reason);
    assert_eq!(paper.metrics.recoveries, 0);
}

#[test]
fn a_patrol_that_turns_back_behind_the_crossing_robot_is_foreseen() {
    // Two nav-train scenarios (a 0.5 m/s robot, a patrol walking back and forth at 0.96 m/s
    // across its route): the robot crosses the lane behind the patrol, which turns back at the
    // end of its stretch. With constant-velocity prediction only (patrol detection off) the
    // robot is run into while moving; expecting the turn back where the tracker saw it turn
    // before, it waits and reaches the goal. (Since the yield rule and the pass check of the
    // DWA, the blind robot also gets through train2-open-5cm-105; the contrast is kept on the
    // maze one.) The sensor is the one these runs were made with, which sees a mover's centre
    // only. With the silhouette sensor (the robust default since session 16) the robot saw the
    // patrol at the maze's junction sooner, waited there for it and was hit at 135.5 s; since
    // the yield rule holds on (also session 16) it reaches the goal at 94.3 s with it too, and
    // at 108.8 s since session 17 (README, "Session 16" and "Session 17").
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-train");
    for name in ["train2-maze-5cm-102", "train2-open-5cm-105"] {
        let mut s = Scenario::load(&dir.join(format!("{name}.toml"))).unwrap();
        s.sim.mover_visibility = Some(MoverVisibility::Centre);
        if name == "train2-maze-5cm-102" {
            // (Since session 24 the robot drives slowly enough for what may come out of the
            // maze's side passages, and then even the blind robot gets through; with that cap
            // off it is hit as before.)
            let mut blind = s.clone();
            blind.navigator.tracker.turn_speed = f64::INFINITY;
            blind.navigator.hidden_mover_speed = 0.0;
            let e = run(&blind, Profile::Robust);
            assert_eq!(e.metrics.moving_collisions, 1, "{name}: {}", e.reason);
        }
        let e = run(&s, Profile::Robust);
        assert_eq!(e.metrics.moving_collisions, 0, "{name}: {}", e.reason);
        assert_eq!(e.metrics.outcome, Outcome::Reached, "{name}: {}", e.reason);
    }
}

#[test]
fn a_robot_in_a_patrols_lane_drives_out_of_it_instead_of_standing_there() {
    // nav-train's rooms-5cm-001: an unknown block turns the route east along the lane of a
    // patrol (0.44 m/s between x = 25.5 and 29.5, y = 17.5); the robot, turning into the lane
    // behind it, used to stop there and be run into standing at 31.8 s when it came back. Now
    // it follows the patrol out of the lane's far end before it turns back (the DWA's pass
    // check), and reaches the goal. That is with walkers walking on at constant velocity. With
    // the defaults of session 16 (they may turn back at any moment, and the yield rule, once it
    // drives the robot out of a lane, goes on doing so while it moves) the robot, yielding
    // north, loses its way out as it turns and is hit standing at 32.0 s (README, "Session 16");
    // since session 17 it reaches the goal with the defaults too, at 78.3 s. (The cap for
    // movers hidden behind corners, session 24, is off here: it slows the robot past the rooms'
    // doors, and it meets the patrol at another moment of its walk, reaching the goal at 98.4 s
    // with every default.)
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-train");
    let mut s = Scenario::load(&dir.join("train-rooms-5cm-001.toml")).unwrap();
    s.navigator.tracker.walker_turn_back = f64::INFINITY;
    s.navigator.hidden_mover_speed = 0.0;
    let e = run(&s, Profile::Robust);
    assert_eq!(e.metrics.collisions, 0, "{}", e.reason);
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
    // It is past the lane's east end (x > 29.5 + 0.3 + 0.22) by 34 s.
    let out = e
        .trace
        .iter()
        .find(|r| r.pose.x > 30.02)
        .map(|r| r.time)
        .unwrap();
    assert!(out < 34.5, "{out}");
}

#[test]
fn a_robot_yielding_to_a_patrol_goes_on_yielding_once_it_moves() {
    // nav-train3's maze-1m-10006: the route climbs through a gap into a patrol's lane (0.54 m/s
    // between x = 15.5 and 19.5) and runs east along it. The robot, turning into the lane as the
    // patrol came back, yielded while standing; as soon as it moved, the yield rule let go, the
    // DWA's sub-goal took it back into the lane, it braked, yielded again, and was hit standing
    // at 77.9 s. Yielding now goes on at any speed until the robot is out of the lane.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-train3");
    let s = Scenario::load(&dir.join("train3-maze-1m-10006.toml")).unwrap();
    let e = run(&s, Profile::Robust);
    assert_eq!(e.metrics.collisions, 0, "{}", e.reason);
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
}

/// The crossing tests' floor: an open 20 x 20 m floor, the route north along x = 10, and an
/// obstacle patrolling 5 m across it along y = 10 at 0.6 m/s, `phase` (0-9) tenths of its walk
/// on. Run with `switch(scenario, on)` for `on` true and false: each episode with the closest
/// the robot came to the patrol.
fn cross_a_patrol(phase: usize, switch: impl Fn(&mut Scenario, bool)) -> [(Episode, f64); 2] {
    let map = OccupancyGrid::new(20, 20, 1.0).unwrap();
    let mut s = Scenario::new(map, Pose::new(10.0, 1.5, 90f64.to_radians()), (10.0, 18.5));
    s.robot.sensor_range = 10.0;
    s.sim.obstacle_inset = 0.5;
    let x0 = 7.5 + 0.5 * phase as f64;
    s.moving_obstacles = vec![MovingObstacle::new(
        vec![(x0, 10.0), (12.5, 10.0), (7.5, 10.0), (x0, 10.0)],
        0.6,
        0.5,
        PathEnd::Loop,
    )];
    [true, false].map(|on| {
        let mut s = s.clone();
        switch(&mut s, on);
        let e = run(&s, Profile::Robust);
        let m = &s.moving_obstacles[0];
        let gap = e
            .trace
            .iter()
            .map(|r| {
                let (x, y) = m.position_at(r.time);
                (r.pose.x - x).hypot(r.pose.y - y)
            })
            .fold(f64::INFINITY, f64::min);
        (e, gap)
    })
}

/// Reached, without a collision, in at most 1.5 times the time without the switch.
fn assert_crossed(phase: usize, on: &Episode, off: &Episode) {
    assert_eq!(
        on.metrics.outcome,
        Outcome::Reached,
        "phase {phase}: {}",
        on.reason
    );
    assert_eq!(on.metrics.collisions, 0, "phase {phase}");
    assert!(
        on.metrics.nav_time_s <= 1.5 * off.metrics.nav_time_s,
        "phase {phase}: {} s vs {} s",
        on.metrics.nav_time_s,
        off.metrics.nav_time_s
    );
}

#[test]
fn the_crossing_gate_lets_the_robot_cross_a_patrols_lane_at_every_phase_of_its_walk() {
    // Met at ten phases of its walk (`cross_a_patrol`). With the gate on, the robot waits
    // outside the lane only as long as the crossing is not clear: it reaches the goal every
    // time, hits nothing and comes no closer to the patrol than without the gate (less 5 cm)
    // unless it stays outside the lane (the patrol's 0.5 m plus the 0.2 m the DWA keeps from
    // movers, `r + l`), in at most 1.5 times the time.
    for phase in 0..10 {
        let [(on, gap_on), (off, gap_off)] =
            cross_a_patrol(phase, |s, on| s.navigator.crossing_gate = on);
        assert_crossed(phase, &on, &off);
        assert!(
            gap_on > (gap_off - 0.05).min(0.7),
            "phase {phase}: {gap_on} vs {gap_off}"
        );
    }
}

#[test]
fn the_speed_plan_lets_the_robot_cross_a_patrols_lane_at_every_phase_of_its_walk() {
    // Met at ten phases of its walk (`cross_a_patrol`). With the speed plan on, the robot
    // reaches the goal every time, hits nothing, never comes within the plan's lane of the
    // patrol (its 0.5 m, the 0.2 m the DWA keeps from movers and two 0.1 m cells) and takes
    // at most 1.5 times the time it takes without.
    for phase in 0..10 {
        let [(on, gap_on), (off, gap_off)] =
            cross_a_patrol(phase, |s, on| s.navigator.speed_plan = on);
        assert_crossed(phase, &on, &off);
        assert!(gap_on > 0.9, "phase {phase}: {gap_on} (without: {gap_off})");
    }
}

#[test]
fn a_robot_let_across_a_patrols_lane_keeps_going_at_the_crossing_speed() {
    // nav-train3's rooms-5cm-10005 at mover phase 9 s, with the crossing gate on (opt-in then,
    // the default since session 20): a patrol walks 4 m to and fro across the route at 0.98
    // m/s. The gate let the robot into the lane timing the crossing at 0.4 m/s (the look-ahead
    // over the DWA's horizon), but the DWA's critics then crept through it at 0.18 m/s and the
    // patrol came back: hit while moving at 34.6 s. In a tracked mover's lane the navigator now
    // keeps V_s at or above the crossing speed and does not rotate in place
    // (`Dwa::set_speed_floor`).
    reached_without_collision(
        "nav-train3",
        "train3-rooms-5cm-10005",
        9.0,
        Method::AStarGaDwa,
    );
}

/// `method`'s episode of the development scenario `name` of `experiments/{set}` at mover phase
/// `phase` s, with the defaults (the crossing gate on), which must reach the goal unhit.
fn reached_without_collision(set: &str, name: &str, phase: f64, method: Method) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../experiments")
        .join(set);
    let s = Scenario::load(&dir.join(format!("{name}.toml")))
        .unwrap_or_else(|e| panic!("{e}"))
        .with_mover_phase(phase);
    assert!(s.navigator.crossing_gate);
    let e = run_episode(&s, method, None).unwrap();
    assert_eq!(e.metrics.collisions, 0, "{}", e.reason);
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
}

#[test]
fn a_sub_goal_pushed_off_a_corner_behind_the_robot_is_not_taken() {
    // nav-train's rooms-1m-001 at mover phase 9 s, astar-ga-dwa: the robot waits for a patrol
    // walking along y = 17.5 beside a corner of the path. A path point ahead of it, pushed off
    // the corner to the DWA's collision radius and a map cell, landed behind the robot; it
    // turned to face that point and back, and the judge's progress rule ended the run (stuck
    // at 59.9 s). A pushed point is now taken only when it lies ahead along the path; when the
    // nearest reachable path point is nearer than `d_th`, the grid path's cell centres are
    // looked at too (reached at 133.6 s).
    reached_without_collision("nav-train", "train-rooms-1m-001", 9.0, Method::AStarGaDwa);
}

#[test]
fn the_crossing_gate_times_a_wait_from_when_the_robot_reaches_the_hold_point() {
    // nav-dev2's rooms-1m-4002 at mover phase 15 s, astar-ga-dwa: the path runs along the edge
    // of a patrol's lane before it crosses it, so the gate's hold point moved on with the robot
    // for 10 s while it drove toward it; that counted as a hold longer than
    // `movement_time_allowance`, the gate went off, and the robot drove into the lane as the
    // patrol turned back (hit while moving at 65.6 s). A wait is now timed from when the robot
    // comes to the hold point or stands.
    reached_without_collision("nav-dev2", "dev2-rooms-1m-4002", 15.0, Method::AStarGaDwa);
}

#[test]
fn a_robot_in_a_lane_slows_down_when_nothing_at_the_crossing_speed_is_admissible() {
    // nav-train3's caves-5cm-10005 at mover phase 9 s, m-astar-dwa: in a tracked mover's lane
    // the DWA's speeds start at the crossing speed (`Dwa::set_speed_floor`). When none of them
    // is admissible the cycle is run again without that floor, so that slower ways are weighed
    // too; with the floor kept the robot was hit moving at 32.5 s.
    reached_without_collision(
        "nav-train3",
        "train3-caves-5cm-10005",
        9.0,
        Method::MAStarDwa,
    );
}

#[test]
fn a_mover_that_keeps_closing_the_way_is_planned_round() {
    // Development scenarios (experiments/nav-dev3, made by `bench-nav --make`; nothing was
    // tuned on them). In city-5cm-7001 (open ground at 0.05 m cells, a mover walking 4 m to and
    // fro across the route) astar-dwa used to wait at the edge of its lane until the progress
    // checker fired; the clear-and-replan recovery then planned round the lane's cells ahead
    // (all but those next to the robot), so the new path crossed the lane straight from where
    // the robot stood rather than along it, and the robot crossed between two passes. Before the
    // lane was planned round, the robot kept waiting and gave up after 6 recoveries. Since
    // session 16 it crosses behind the mover without waiting (75 s instead of 126 s); the
    // recovery was then seen in maze-1m-7004, where the robot waited at a patrol's lane. Since
    // session 17 (a patrol slowed in its turn is still predicted coming back) it crosses there
    // too, and the recovery was seen in maze-1m-7005; since session 18 (a robot on a lane's
    // margin is not sent back from it) it crosses there too, and the recovery is seen in
    // city-1m-7002, where the robot waits at a patrol's lane across a street. Since session 20
    // the crossing gate is on by default and holds city-5cm-7001's robot at the lane's edge for
    // one pass of the mover (80.8 s; 75.0 s with `crossing_gate = false`), city-1m-7002's robot
    // crosses without a recovery, and the recovery is seen in maze-1m-7001, where the robot
    // waits at a patrol's lane in the maze. Since session 24 the robot drives slowly enough for
    // what may come out of the maze's side passages and meets that patrol at another moment of
    // its walk; the recovery is seen with that cap (`hidden_mover_speed`) off.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-dev3");
    let s = Scenario::load(&dir.join("dev3-city-5cm-7001.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.profile, Profile::Robust);
    let by_default = run_episode(&s, Method::AStarDwa, None).unwrap();
    assert_eq!(by_default.metrics.outcome, Outcome::Reached);
    assert_eq!(by_default.metrics.recoveries, 0);
    assert!(by_default.metrics.nav_time_s < 85.0);
    let mut s =
        Scenario::load(&dir.join("dev3-maze-1m-7001.toml")).unwrap_or_else(|e| panic!("{e}"));
    s.navigator.hidden_mover_speed = 0.0;
    let e = run_episode(&s, Method::AStarDwa, None).unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
    let recovery = e
        .events
        .iter()
        .find(|ev| ev.kind == "clear-and-replan")
        .expect("a clear-and-replan recovery");
    assert!(
        recovery.reason.contains("a moving obstacle is in the way"),
        "{}",
        recovery.reason
    );
    // The plan made by that recovery leads away from where the robot waited.
    let replan = e
        .plans
        .iter()
        .find(|p| p.time >= recovery.time)
        .expect("the recovery's plan");
    let before = e
        .plans
        .iter()
        .rev()
        .find(|p| p.time < recovery.time)
        .unwrap();
    assert_ne!(replan.waypoints, before.waypoints);
}

/// astar-ga-dwa's episode of the development scenario `name` (experiments/nav-dev3) at mover
/// phase `phase` s, which must reach the goal.
fn reached_in_dev3(name: &str, phase: f64) -> Episode {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-dev3");
    let s = Scenario::load(&dir.join(format!("{name}.toml")))
        .unwrap_or_else(|e| panic!("{e}"))
        .with_mover_phase(phase);
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
    e
}

#[test]
fn a_robot_waiting_for_a_patrol_is_not_turned_away_by_a_blind_recovery() {
    // Development scenario dev2-open-1m-4003 at mover phase 0 s (experiments/nav-dev2), with
    // the crossing gate off: the robot waits for a mover and the progress checker fires twice
    // (29.7 s, 39.7 s). Near a tracked mover, spin and wait leave the command to the DWA
    // (`wait-for-mover`), which watches the mover and goes when the way is clear (59.1 s).
    // With session 17's recoveries the second was a spin, which on dev3-maze-1m-7004 turned
    // the robot on a lane's edge, where the patrol hit it standing; that scenario ran this
    // test until session 23, when the DWA braked instead of taking an escape it did not need
    // and the robot got through there with one clear-and-replan (before session 19 the same
    // happened on maze-1m-7005). The crossing gate, on by default since
    // session 20, holds robots outside a lane before the progress checker fires; with it, no
    // nav-dev3 run at any of the seven phases waited for a mover in a recovery when that was
    // looked at in session 20. Since session 24 the robot drives slowly enough for what may
    // come out from behind the blocks and gets there without waiting in a recovery; the test
    // runs with that cap (`hidden_mover_speed`) off.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-dev2");
    let mut s = Scenario::load(&dir.join("dev2-open-1m-4003.toml"))
        .unwrap_or_else(|e| panic!("{e}"))
        .with_mover_phase(0.0);
    s.navigator.crossing_gate = false;
    s.navigator.hidden_mover_speed = 0.0;
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
    assert!(e.metrics.nav_time_s < 100.0, "{}", e.metrics.nav_time_s);
    let kinds: Vec<&str> = e.events.iter().map(|ev| ev.kind.as_str()).collect();
    assert!(kinds.contains(&"wait-for-mover"), "{kinds:?}");
    assert!(
        !kinds.contains(&"spin") && !kinds.contains(&"wait"),
        "{kinds:?}"
    );
}

#[test]
fn a_way_round_a_patrols_lane_much_longer_than_the_way_along_it_is_not_taken() {
    // nav-heldout7's rooms-1m-13007 at mover phase 0 s (a held-out set until session 23, which
    // debugged it): the path runs along a patrol's lane, and the way round it is more than
    // twice as long. Taken, it ended stuck by the judge's 30 s progress rule; now the robot
    // keeps its path, waits for the patrol where it must, and reaches the goal (120.6 s). With
    // session 24's cap for movers hidden behind corners (off here) the robot comes to the
    // patrol's lane later, runs ahead of it along the lane and is hit moving at 107.5 s: a
    // failure left open (README, "Session 24").
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-heldout7");
    let mut s = Scenario::load(&dir.join("rooms-1m-13007.toml"))
        .unwrap_or_else(|e| panic!("{e}"))
        .with_mover_phase(0.0);
    s.navigator.hidden_mover_speed = 0.0;
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
}

#[test]
fn a_robot_driving_into_rooms_it_cannot_see_into_can_stop_for_what_comes_out() {
    // nav-heldout3's rooms-1m-8006 at mover phase 3 s (a held-out set until session 24, which
    // debugged it): the path runs north through the doors of a row of rooms, and a patrol walks
    // across one of them, out of sight behind its walls until the robot stands in its door.
    // At 1.8 m/s the robot (braking at 0.3 m/s^2) could not stop and was hit moving at 1.42
    // m/s. Capped by what may come out of the places it cannot see into
    // (`hidden_mover_speed`), it drives slowly enough and reaches the goal.
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-heldout3");
    let s = Scenario::load(&dir.join("rooms-1m-8006.toml"))
        .unwrap_or_else(|e| panic!("{e}"))
        .with_mover_phase(3.0);
    assert_eq!(s.navigator.hidden_mover_speed, 1.0);
    let e = run_episode(&s, Method::AStarGaDwa, None).unwrap();
    assert_eq!(e.metrics.outcome, Outcome::Reached, "{}", e.reason);
    let mut blind = s.clone();
    blind.navigator.hidden_mover_speed = 0.0;
    let e = run_episode(&blind, Method::AStarGaDwa, None).unwrap();
    assert_eq!(e.metrics.moving_collisions, 1, "{}", e.reason);
}

#[test]
fn a_path_along_a_patrols_lane_into_its_end_is_planned_round() {
    // Development scenario dev3-rooms-5cm-7000 at mover phase 9 s (experiments/nav-dev3): after
    // the unknown block is seen, the path runs south down a corridor that a patrol walks
    // from end to end, and on past its far end. Up to session 18 the robot followed the patrol
    // down and was hit standing when it came back (52.0 s). Once the tracker has seen the
    // patrol turn, the lane's cells on the path are planned round (`patrol-lane`).
    let e = reached_in_dev3("dev3-rooms-5cm-7000", 9.0);
    assert!(
        e.replan_log
            .iter()
            .any(|r| r.reason == "patrol-lane" && r.found),
        "{:?}",
        e.replan_log.iter().map(|r| r.reason).collect::<Vec<_>>()
    );
}

#[test]
fn a_goal_closer_to_an_obstacle_corner_than_the_collision_radius_is_still_reached() {
    // nav-train3's caves-1m-10006, its mover left out: the goal cell's centre lies 0.71 m from
    // a block's corner, inside the DWA's collision radius (0.74 m: r 0.1 + obstacle_inset 0.5 +
    // a local cell's diagonal). The robust navigator pushes sub-goals off the obstacles; it
    // used to push the goal as far as any key node (a map cell beyond the collision radius),
    // 0.50 m away, just outside the 0.5 m goal tolerance, and two of the methods stood there
    // until they gave up. The goal is now pushed only to the collision radius.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/nav-train3");
    let mut s = Scenario::load(&dir.join("train3-caves-1m-10006.toml")).unwrap();
    s.moving_obstacles.clear();
    s.profile = Profile::Robust;
    for method in Method::ALL {
        let e = run_episode(&s, method, None).unwrap();
        assert_eq!(
            e.metrics.outcome,
            Outcome::Reached,
            "{method}: {}",
            e.reason
        );
        assert_eq!(e.metrics.collisions, 0, "{method}");
    }
}
