//! Asynchronous replanning and what the robot knows, updated incrementally: episodes stay
//! deterministic (across runs and thread counts), a replan does not hold up the control loop.

use fusionnav::grid::{Cell, CellState, OccupancyGrid};
use fusionnav::local::{DwaConfig, Pose, RobotState, Twist};
use fusionnav::nav::Knowledge;
use fusionnav::nav::{Method, NavigatorConfig, Profile};
use fusionnav::sim::{run_episode, Episode, MovingObstacle, PathEnd, Scenario};
use rayon::prelude::*;

/// A 30 m x 6 m hall at 0.1 m with an unknown wall across most of it on the straight route and
/// a person walking across; the robust profile, replanning asynchronously with a slow modelled
/// planner (so that every replan takes several control periods to arrive).
fn hall(seed: u64) -> Scenario {
    let mut map = OccupancyGrid::new(300, 60, 0.1).unwrap();
    for x in 0..300 {
        map.set(Cell::new(x, 0), CellState::Occupied);
        map.set(Cell::new(x, 59), CellState::Occupied);
    }
    let mut s = Scenario::new(map, Pose::new(2.0, 3.0, 0.0), (27.0, 3.0));
    s.unknown_obstacles = (1..42).map(|y| Cell::new(150, y)).collect();
    s.moving_obstacles = vec![MovingObstacle::new(
        vec![(20.0, 1.0), (20.0, 5.0)],
        0.3,
        0.2,
        PathEnd::Reverse,
    )];
    s.robot.radius = 0.2;
    s.robot.sensor_range = 4.0;
    s.dwa.collision_radius = 0.3;
    s.dwa.clearance_cap = 0.6;
    s.dwa.max_speed = 0.8;
    s.navigator.d_th = 0.5;
    s.navigator.lookahead = 1.0;
    s.navigator.planner_seconds_per_expansion = 2e-4;
    s.sim.local_resolution = 0.1;
    s.sim.goal_tolerance = 0.3;
    s.sim.time_limit = 200.0;
    s.profile = Profile::Robust;
    s.seed = seed;
    s
}

/// Everything deterministic an episode produced, as text.
fn fingerprint(e: &Episode) -> String {
    format!(
        "{}\n{:?}\n{:?}\n{:?}\n{:?}",
        e.trace_csv(),
        e.final_pose,
        e.plans,
        e.replan_log,
        (
            e.metrics.outcome,
            e.metrics.replans,
            e.metrics.cycles,
            e.metrics.path_length
        )
    )
}

fn batch(threads: usize) -> Vec<String> {
    let jobs: Vec<(Method, u64)> = Method::ALL
        .into_iter()
        .flat_map(|m| [(m, 1), (m, 2)])
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        jobs.par_iter()
            .map(|&(m, seed)| fingerprint(&run_episode(&hall(seed), m, None).unwrap()))
            .collect()
    })
}

#[test]
fn asynchronous_replans_arrive_later_and_episodes_stay_byte_identical() {
    let e = run_episode(&hall(1), Method::AStarGaDwa, None).unwrap();
    assert!(
        e.replan_log.iter().any(|r| r.asynchronous),
        "{:?}",
        e.replan_log
    );
    for r in e.replan_log.iter().filter(|r| r.asynchronous) {
        let arrived = r.arrived.expect("arrived before the end");
        let period = 0.1;
        assert!(arrived >= r.requested + period - 1e-9, "{r:?}");
        // Rounded up to whole periods, at least one.
        let periods = ((r.modelled_s / period) - 1e-9).ceil().max(1.0);
        assert!(
            (arrived - (r.requested + periods * period)).abs() < 1e-6,
            "{r:?}"
        );
        assert!(r.expansions > 0 && r.found);
    }
    // Each adopted replan is a plan made at its arrival.
    let arrivals: Vec<f64> = e.replan_log.iter().filter_map(|r| r.arrived).collect();
    let plan_times: Vec<f64> = e.plans.iter().skip(1).map(|p| p.time).collect();
    assert_eq!(arrivals, plan_times);
    assert_eq!(
        fingerprint(&e),
        fingerprint(&run_episode(&hall(1), Method::AStarGaDwa, None).unwrap())
    );
    // Across thread counts (the planner threads run beside rayon's workers).
    let one = batch(1);
    let two = batch(2);
    assert_eq!(one, two);
}

#[test]
fn while_a_replan_is_pending_the_navigator_follows_the_old_path() {
    let map = OccupancyGrid::new(200, 40, 0.1).unwrap();
    let config = NavigatorConfig {
        // 100 us per expansion: a replan of ~150 expansions takes over a period.
        planner_seconds_per_expansion: 1e-2,
        d_th: 0.5,
        lookahead: 1.0,
        ..NavigatorConfig::default()
    };
    let dwa = DwaConfig {
        collision_radius: 0.3,
        clearance_cap: 0.6,
        ..DwaConfig::default()
    };
    let mut nav = Method::AStarDwa
        .navigator(None, config, dwa.clone(), 0.2)
        .unwrap()
        .with_profile(Profile::Robust);
    assert!(nav.replans_asynchronously());
    let mut k = Knowledge::with_distance_cap(&map, 0.1, 0.0, 2.0);
    let start = Pose::new(1.0, 2.0, 0.0);
    nav.start(k.grid(), start, (19.0, 2.0)).unwrap();
    let old = nav.plans()[0].clone();
    let mut state = RobotState::new(start, Twist::ZERO);
    let step = |nav: &mut fusionnav::nav::Navigator, k: &Knowledge, t: f64, s: &RobotState| {
        let p = k.perception(&[]);
        nav.step(t, s, &p)
    };
    let first = step(&mut nav, &k, 0.0, &state);
    assert!(!first.replanned && !nav.replan_pending());
    // A wall across the straight path, with a way round above it.
    let wall: Vec<Cell> = (0..25).map(|y| Cell::new(100, y)).collect();
    assert!(k.add_obstacles(&wall));
    let mut t = 0.1;
    let cmd = step(&mut nav, &k, t, &state);
    assert!(nav.replan_pending(), "the replan is on the planner thread");
    assert!(!cmd.replanned);
    assert_eq!(
        nav.plans().len(),
        1,
        "the old path is still the one followed"
    );
    assert!(
        cmd.twist.v > 0.0 || cmd.twist.omega != 0.0,
        "and the robot is commanded"
    );
    let mut cycles_pending = 1;
    while nav.replan_pending() {
        state = RobotState::new(
            fusionnav::local::integrate(state.pose, cmd.twist, 0.1),
            cmd.twist,
        );
        t += 0.1;
        let c = step(&mut nav, &k, t, &state);
        if nav.replan_pending() {
            cycles_pending += 1;
            assert_eq!(nav.plans().len(), 1);
            assert_eq!(nav.plans()[0], old);
            assert!(!c.replanned);
        } else {
            assert!(c.replanned, "the new plan arrives in this cycle");
        }
        assert!(t < 100.0, "the replan never arrived");
    }
    assert!(cycles_pending >= 2, "{cycles_pending}");
    assert_eq!(nav.plans().len(), 2);
    assert!(!nav.plans()[1].cells.contains(&Cell::new(100, 20)));
    let rec = &nav.replan_records()[0];
    assert!(rec.asynchronous && rec.found);
    assert_eq!(rec.arrived, Some(nav.plans()[1].time));
}
