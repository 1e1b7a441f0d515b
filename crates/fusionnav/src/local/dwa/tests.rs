//! Unit tests of the DWA.

use super::rollout::FieldLookup;
use super::window::{axis_samples, stopping_distance, window};
use super::*;
use crate::grid::{Cell, CellState, DistanceField, OccupancyGrid};
use crate::local::integrate;
use crate::local::Circle;
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;

const EPS: f64 = 1e-9;

/// A `w` x `h` grid at `res` with a full-height wall in column `wall_x` (if any).
fn wall_grid(w: u32, h: u32, res: f64, wall_x: Option<u32>) -> OccupancyGrid {
    let mut g = OccupancyGrid::new(w, h, res).unwrap();
    if let Some(x) = wall_x {
        for y in 0..h {
            g.set(Cell::new(x, y), CellState::Occupied);
        }
    }
    g
}

/// A 30 x 30 1 m map with a few blocks, like the paper's.
fn cluttered() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(30, 30, 1.0).unwrap();
    for &(x0, y0, x1, y1) in &[
        (5, 5, 8, 9),
        (12, 18, 14, 27),
        (20, 3, 26, 5),
        (18, 12, 21, 14),
    ] {
        for x in x0..=x1 {
            for y in y0..=y1 {
                g.set(Cell::new(x, y), CellState::Occupied);
            }
        }
    }
    g
}

fn clearance_at(field: &DistanceField, grid: &OccupancyGrid, x: f64, y: f64) -> f64 {
    FieldLookup::new(field, grid)
        .squared(x, y)
        .map_or(0.0, f64::sqrt)
}

#[test]
fn table_8_window_has_3_by_21_samples() {
    let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
    let field = DistanceField::new(&grid);
    let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    let state = RobotState::new(Pose::new(15.0, 15.0, 0.0), Twist::new(1.0, 0.0));
    let out = dwa.compute(&state, (25.0, 15.0), &LocalView::new(&field, &grid));
    assert_eq!(out.sampled, 3 * 21);
    assert_eq!(out.admissible, 63);
    assert_eq!(dwa.rollout_steps(), 30);
    let vs: Vec<f64> = dwa.v_samples.clone();
    assert!((vs[0] - 0.97).abs() < EPS && (vs[1] - 1.0).abs() < EPS && (vs[2] - 1.03).abs() < EPS);
    // Open space, goal straight ahead: keep the heading and speed up.
    assert!((out.twist.v - 1.03).abs() < EPS && out.twist.omega.abs() < EPS);
}

#[test]
fn axis_samples_include_ends_and_current_and_respect_the_cap() {
    let mut out = Vec::new();
    axis_samples(0.0, 1.0, 0.55, 0.3, 100, &mut out);
    assert_eq!(out.len(), 6);
    for (a, b) in out.iter().zip([0.0, 0.3, 0.55, 0.6, 0.9, 1.0]) {
        assert!((a - b).abs() < EPS, "{out:?}");
    }
    axis_samples(-1.0, 1.0, 0.0, 1e-6, 20, &mut out);
    assert_eq!(out.len(), 21); // 20 evenly + the current velocity
    assert_eq!((out[0], out[20]), (-1.0, 1.0));
    assert!(out.windows(2).all(|w| w[0] < w[1]));
    axis_samples(0.5, 0.5, 0.5, 0.1, 10, &mut out);
    assert_eq!(out, vec![0.5]);
}

#[test]
fn window_beyond_the_limits_is_the_nearest_reachable_velocity() {
    assert_eq!(window(5.0, 0.0, 3.0, 0.5), (4.5, 4.5));
    assert_eq!(window(-2.0, 0.0, 3.0, 0.5), (-1.5, -1.5));
    assert_eq!(window(2.9, 0.0, 3.0, 0.5), (2.4, 3.0));
}

#[test]
fn stopping_distance_is_the_discrete_sum() {
    // 0.3 m/s^2 * 0.1 s = 0.03 m/s per cycle: from 0.09: 0.1 * (0.09 + 0.06 + 0.03).
    assert!((stopping_distance(0.09, 0.3, 0.1) - 0.018).abs() < 1e-12);
    assert_eq!(stopping_distance(0.0, 0.3, 0.1), 0.0);
    let v: f64 = 1.0;
    let continuous = v * v / (2.0 * 0.3);
    let d = stopping_distance(v, 0.3, 0.1);
    assert!(d >= continuous && d <= continuous + v * 0.1);
}

#[test]
fn best_rollout_follows_integrate() {
    let grid = OccupancyGrid::new(40, 40, 0.5).unwrap();
    let field = DistanceField::new(&grid);
    let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    let state = RobotState::new(Pose::new(10.0, 10.0, 0.3), Twist::new(0.6, 0.1));
    let out = dwa.compute(&state, (2.0, 18.0), &LocalView::new(&field, &grid));
    let rollout = dwa.last_best_rollout();
    assert_eq!(rollout.len(), 31);
    let mut p = state.pose;
    for q in &rollout[1..] {
        p = integrate(p, out.twist, 0.1);
        assert!((p.x - q.x).abs() < 1e-9 && (p.y - q.y).abs() < 1e-9);
        assert!((p.theta - q.theta).abs() < 1e-9);
    }
}

#[test]
fn nothing_admissible_in_front_of_a_wall_means_braking() {
    // 10 m x 4 m at 0.1 m, wall at x = 6.0..6.1 m; robot 1.05 m from the wall's cell centres.
    let grid = wall_grid(100, 40, 0.1, Some(60));
    let field = DistanceField::new(&grid);
    let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    let state = RobotState::new(Pose::new(5.0, 2.0, 0.0), Twist::new(1.5, 0.0));
    let out = dwa.compute(&state, (9.0, 2.0), &LocalView::new(&field, &grid));
    assert!(out.braking);
    assert_eq!(out.admissible, 0);
    assert_eq!(out.illegal.total(), out.sampled);
    assert!(out.illegal.obstacle > 0);
    assert!((out.twist.v - 1.47).abs() < EPS && out.twist.omega == 0.0);
    assert!(dwa.last_best_rollout().is_empty());
}

#[test]
fn repeated_cycles_stop_short_of_the_wall() {
    // Open 10 m x 4 m room, wall at x = 6.0..6.1 m, goal behind it: the robot may wander in
    // front of the wall (the classic DWA local minimum) but never comes within R of it.
    let grid = wall_grid(100, 40, 0.1, Some(60));
    let field = DistanceField::new(&grid);
    let config = DwaConfig::default();
    let r = config.collision_radius;
    let mut dwa = Dwa::new(config).unwrap();
    let view = LocalView::new(&field, &grid);
    let mut state = RobotState::new(Pose::new(1.5, 2.0, 0.0), Twist::new(1.0, 0.0));
    for _ in 0..600 {
        let out = dwa.compute(&state, (9.0, 2.0), &view);
        let pose = integrate(state.pose, out.twist, 0.1);
        state = RobotState::new(pose, out.twist);
        let clear = clearance_at(&field, &grid, pose.x, pose.y);
        assert!(clear >= r, "came within {clear} m of the wall at {pose:?}");
        assert!(pose.x < 6.05 - r);
    }
}

#[test]
fn dead_end_corridor_brings_the_robot_to_rest() {
    // A 1.6 m corridor (walls in rows 0 and 16 at 0.1 m) closed at x = 6 m; goal behind it.
    let mut grid = wall_grid(100, 17, 0.1, Some(60));
    for x in 0..100 {
        grid.set(Cell::new(x, 0), CellState::Occupied);
        grid.set(Cell::new(x, 16), CellState::Occupied);
    }
    let field = DistanceField::new(&grid);
    // Heading-dominated weights: the robot keeps facing the goal instead of turning back.
    let weights = DwaWeights::from_slice(&[0.1, 1.0, 0.1]).unwrap();
    let mut dwa = Dwa::new(DwaConfig {
        weights,
        ..DwaConfig::default()
    })
    .unwrap();
    let view = LocalView::new(&field, &grid);
    let mut state = RobotState::new(Pose::new(1.5, 0.85, 0.0), Twist::new(1.0, 0.0));
    let mut braked = false;
    for _ in 0..600 {
        let out = dwa.compute(&state, (9.0, 0.85), &view);
        braked |= out.braking;
        assert_eq!(out.braking, out.admissible == 0);
        let pose = integrate(state.pose, out.twist, 0.1);
        state = RobotState::new(pose, out.twist);
        assert!(
            clearance_at(&field, &grid, pose.x, pose.y) >= 0.65,
            "{pose:?}"
        );
    }
    assert!(state.pose.x < 6.05 - 0.65);
    assert!(
        state.twist.v.abs() < 0.031,
        "still moving at {}",
        state.twist.v
    );
    let _ = braked;
}

#[test]
fn braking_from_speed_in_a_dead_end_keeps_the_margin() {
    // Fast toward the wall from far enough to stop at 0.3 m/s^2: V_a must slow it in time.
    let grid = wall_grid(200, 40, 0.1, Some(150));
    let field = DistanceField::new(&grid);
    let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    let view = LocalView::new(&field, &grid);
    let mut state = RobotState::new(Pose::new(1.0, 2.0, 0.0), Twist::new(1.8, 0.0));
    for _ in 0..800 {
        let out = dwa.compute(&state, (19.0, 2.0), &view);
        let pose = integrate(state.pose, out.twist, 0.1);
        state = RobotState::new(pose, out.twist);
        assert!(
            clearance_at(&field, &grid, pose.x, pose.y) >= 0.65,
            "{pose:?}"
        );
    }
}

#[test]
fn heading_term_prefers_the_goal_direction() {
    let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
    let field = DistanceField::new(&grid);
    let weights = DwaWeights {
        heading: 1.0,
        clearance: 0.0,
        velocity: 0.0,
        path: 0.0,
        time_to_collision: 0.0,
    };
    let mut dwa = Dwa::new(DwaConfig {
        weights,
        ..DwaConfig::default()
    })
    .unwrap();
    let view = LocalView::new(&field, &grid);
    let state = RobotState::new(Pose::new(15.0, 15.0, 0.0), Twist::new(0.5, 0.0));
    let left = dwa.compute(&state, (15.0, 25.0), &view);
    assert!((left.twist.omega.to_degrees() - 10.0).abs() < 1e-6);
    let right = dwa.compute(&state, (15.0, 5.0), &view);
    assert!((right.twist.omega.to_degrees() + 10.0).abs() < 1e-6);
    let ahead = dwa.compute(&state, (28.0, 15.0), &view);
    assert!(ahead.twist.omega.abs() < EPS);
}

#[test]
fn path_term_pulls_toward_the_global_path() {
    let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
    let field = DistanceField::new(&grid);
    let weights = DwaWeights {
        heading: 0.0,
        clearance: 0.0,
        velocity: 0.0,
        path: 1.0,
        time_to_collision: 0.0,
    };
    let mut dwa = Dwa::new(DwaConfig {
        weights,
        ..DwaConfig::default()
    })
    .unwrap();
    let path = [(10.0, 18.0), (25.0, 18.0)];
    let view = LocalView::new(&field, &grid).with_path(&path);
    let state = RobotState::new(Pose::new(10.0, 15.0, 0.0), Twist::new(1.0, 0.0));
    let out = dwa.compute(&state, (25.0, 15.0), &view);
    assert!(out.twist.omega > 0.0);
}

#[test]
fn moving_obstacles_make_rollouts_illegal() {
    let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
    let field = DistanceField::new(&grid);
    let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    let circles = [Circle::new(13.0, 10.6, 0.5)];
    let view = LocalView::new(&field, &grid).with_dynamic(&circles);
    let state = RobotState::new(Pose::new(10.0, 10.0, 0.0), Twist::new(1.0, 0.0));
    let out = dwa.compute(&state, (20.0, 10.0), &view);
    assert!(out.illegal.dynamic_obstacle > 0);
    assert!(!out.braking);
    assert!(out.clearance >= 0.65);
    for e in dwa.last_evaluations() {
        if e.illegal.is_none() {
            assert!(e.clearance >= 0.65 - EPS);
        }
    }
}

#[test]
fn movers_are_kept_their_own_collision_radius() {
    // A mover's disc 0.4 m beside the straight line ahead: inside the collision radius (0.65)
    // but outside a mover radius of 0.3.
    let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
    let field = DistanceField::new(&grid);
    let circles = [Circle::new(12.0, 10.9, 0.5)];
    let view = LocalView::new(&field, &grid).with_dynamic(&circles);
    let state = RobotState::new(Pose::new(10.0, 10.0, 0.0), Twist::new(1.0, 0.0));
    let straight = |config: DwaConfig| {
        let mut dwa = Dwa::new(config).unwrap();
        dwa.compute(&state, (20.0, 10.0), &view);
        // The sample nearest to driving straight on at 1 m/s.
        let off = |t: Twist| (t.v - 1.0).abs() + t.omega.abs();
        dwa.last_evaluations()
            .iter()
            .min_by(|a, b| off(a.twist).total_cmp(&off(b.twist)))
            .map(|e| e.illegal)
            .unwrap()
    };
    assert_eq!(
        straight(DwaConfig::default()),
        Some(IllegalReason::DynamicObstacle)
    );
    let own = DwaConfig {
        moving_collision_radius: Some(0.3),
        ..DwaConfig::default()
    };
    assert_eq!(straight(own.clone()), None);
    // The TOML key round-trips, and a negative radius is refused by name.
    assert_eq!(
        DwaConfig::from_toml_str(&own.to_toml_string().unwrap()).unwrap(),
        own
    );
    let err = DwaConfig::from_toml_str("moving_collision_radius = -1.0\n").unwrap_err();
    assert!(err.to_string().contains("moving_collision_radius"), "{err}");
}

#[test]
fn leaving_the_map_is_illegal() {
    let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
    let field = DistanceField::new(&grid);
    let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    let state = RobotState::new(Pose::new(28.5, 15.0, 0.0), Twist::new(1.0, 0.0));
    let out = dwa.compute(&state, (40.0, 15.0), &LocalView::new(&field, &grid));
    assert!(out.illegal.off_map > 0);
}

#[test]
fn escape_rule_lets_the_robot_back_off() {
    let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
    let field = DistanceField::new(&grid);
    let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    // A moving obstacle has come within 0.3 m of the robot's margin, from behind.
    let circles = [Circle::new(9.5, 10.0, 0.3)];
    let view = LocalView::new(&field, &grid).with_dynamic(&circles);
    let state = RobotState::new(Pose::new(10.0, 10.0, 0.0), Twist::new(0.5, 0.0));
    let out = dwa.compute(&state, (20.0, 10.0), &view);
    assert!(out.start_clearance < 0.65);
    assert!(!out.braking && out.twist.v > 0.0);
}

#[test]
fn non_finite_input_brakes_to_zero_without_samples() {
    let grid = OccupancyGrid::new(5, 5, 1.0).unwrap();
    let field = DistanceField::new(&grid);
    let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    let state = RobotState::new(Pose::new(f64::NAN, 1.0, 0.0), Twist::ZERO);
    let out = dwa.compute(&state, (1.0, 1.0), &LocalView::new(&field, &grid));
    assert!(out.braking && out.sampled == 0 && out.twist == Twist::ZERO);
}

#[test]
fn deterministic() {
    let grid = cluttered();
    let field = DistanceField::new(&grid);
    let circles = [Circle::new(17.0, 20.0, 0.5)];
    let run = || {
        let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
        let view = LocalView::new(&field, &grid).with_dynamic(&circles);
        let mut state = RobotState::new(Pose::new(2.0, 28.0, -0.5), Twist::ZERO);
        let mut bits = Vec::new();
        for _ in 0..300 {
            let out = dwa.compute(&state, (27.0, 2.0), &view);
            let pose = integrate(state.pose, out.twist, 0.1);
            state = RobotState::new(pose, out.twist);
            bits.extend([pose.x, pose.y, pose.theta, out.score].map(f64::to_bits));
            bits.push(out.admissible as u64);
        }
        bits
    };
    assert_eq!(run(), run());
}

#[test]
fn validation_names_the_field() {
    let d = DwaConfig::default;
    let cases: Vec<(DwaConfig, &str)> = vec![
        (
            DwaConfig {
                max_speed: 0.0,
                ..d()
            },
            "max_speed",
        ),
        (
            DwaConfig {
                min_speed: 5.0,
                ..d()
            },
            "min_speed",
        ),
        (
            DwaConfig {
                max_yaw_rate_deg: -1.0,
                ..d()
            },
            "max_yaw_rate_deg",
        ),
        (
            DwaConfig {
                max_accel: f64::NAN,
                ..d()
            },
            "max_accel",
        ),
        (
            DwaConfig {
                max_yaw_accel_deg: 0.0,
                ..d()
            },
            "max_yaw_accel_deg",
        ),
        (
            DwaConfig {
                speed_resolution: 0.0,
                ..d()
            },
            "speed_resolution",
        ),
        (
            DwaConfig {
                yaw_rate_resolution_deg: -0.1,
                ..d()
            },
            "yaw_rate_resolution_deg",
        ),
        (
            DwaConfig {
                predict_time: 0.0,
                ..d()
            },
            "predict_time",
        ),
        (
            DwaConfig {
                collision_radius: -0.1,
                ..d()
            },
            "collision_radius",
        ),
        (
            DwaConfig {
                control_period: f64::INFINITY,
                ..d()
            },
            "control_period",
        ),
        (
            DwaConfig {
                rollout_dt: 4.0,
                ..d()
            },
            "rollout_dt",
        ),
        (
            DwaConfig {
                rollout_dt: 1e-6,
                ..d()
            },
            "rollout_dt",
        ),
        (
            DwaConfig {
                clearance_cap: 0.0,
                ..d()
            },
            "clearance_cap",
        ),
        (
            DwaConfig {
                max_speed_samples: 1,
                ..d()
            },
            "max_speed_samples",
        ),
        (
            DwaConfig {
                max_yaw_rate_samples: 0,
                ..d()
            },
            "max_yaw_rate_samples",
        ),
        (
            DwaConfig {
                weights: DwaWeights {
                    heading: -1.0,
                    ..DwaWeights::default()
                },
                ..d()
            },
            "weights.heading",
        ),
    ];
    for (config, field) in cases {
        let err = Dwa::new(config).unwrap_err();
        match &err {
            ConfigError::Invalid(e) => assert_eq!(e.field, field),
            other => panic!("unexpected {other:?}"),
        }
        assert!(err.to_string().contains(field), "{err}");
    }
    assert!(DwaWeights::from_slice(&[0.1, f64::NAN, 0.2]).is_err());
    assert_eq!(
        DwaWeights::from_slice(&[0.1]).unwrap_err(),
        ConfigError::WeightCount { got: 1 }
    );
    let mut dwa = Dwa::new(d()).unwrap();
    assert!(dwa
        .set_weights(DwaWeights {
            path: -1.0,
            ..DwaWeights::default()
        })
        .is_err());
}

#[test]
fn toml_round_trip_and_unknown_keys() {
    let config = DwaConfig {
        max_speed: 1.2,
        min_speed: -0.2,
        control_period: 0.05,
        max_speed_samples: 20,
        weights: DwaWeights::from_slice(&[0.3, 0.2, 0.5, 0.1]).unwrap(),
        ..DwaConfig::default()
    };
    let text = config.to_toml_string().unwrap();
    assert!(text.contains("[weights]"));
    assert_eq!(DwaConfig::from_toml_str(&text).unwrap(), config);
    assert_eq!(DwaConfig::from_toml_str("").unwrap(), DwaConfig::default());
    let err = DwaConfig::from_toml_str("[weights]\nheadin = 1.0\n").unwrap_err();
    assert!(err.to_string().contains("headin"), "{err}");
    let err = DwaConfig::from_toml_str("predict_time = -3.0\n").unwrap_err();
    assert!(err.to_string().contains("predict_time"), "{err}");
    let err = DwaConfig::from_toml_str("predict_time = \"long\"\n").unwrap_err();
    assert!(err.to_string().contains("predict_time"), "{err}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn commands_respect_velocity_and_acceleration_limits(
        x in 0.5f64..29.5, y in 0.5f64..29.5, theta in -3.2f64..3.2,
        v in 0.0f64..3.0, w_deg in -40.0f64..40.0,
        gx in 0.0f64..30.0, gy in 0.0f64..30.0,
        cx in 0.0f64..30.0, cy in 0.0f64..30.0,
    ) {
        let grid = cluttered();
        let field = DistanceField::new(&grid);
        let config = DwaConfig::default();
        let mut dwa = Dwa::new(config.clone()).unwrap();
        let circles = [Circle::new(cx, cy, 0.4)];
        let view = LocalView::new(&field, &grid).with_dynamic(&circles);
        let w = w_deg.to_radians();
        let mut state = RobotState::new(Pose::new(x, y, theta), Twist::new(v, w));
        let dv = config.max_accel * config.control_period + EPS;
        let dw = config.max_yaw_accel_deg.to_radians() * config.control_period + EPS;
        let w_max = config.max_yaw_rate_deg.to_radians() + EPS;
        for _ in 0..5 {
            let out = dwa.compute(&state, (gx, gy), &view);
            let t = out.twist;
            prop_assert!(t.v >= config.min_speed - EPS && t.v <= config.max_speed + EPS);
            prop_assert!(t.omega.abs() <= w_max);
            prop_assert!((t.v - state.twist.v).abs() <= dv, "{:?} -> {:?}", state.twist, t);
            prop_assert!((t.omega - state.twist.omega).abs() <= dw);
            prop_assert_eq!(out.admissible + out.illegal.total(), out.sampled);
            prop_assert_eq!(out.braking, out.admissible == 0);
            state = RobotState::new(integrate(state.pose, t, 0.1), t);
        }
    }
}

#[test]
fn a_committed_robot_turns_toward_its_goal_when_every_escape_meets_the_mover_as_late() {
    // Standing at (10, 10) facing north, a mover 2.5 m ahead walks south at it at 1 m/s: no
    // stop is safe and no way gets clear in time, so every turn in place meets it at the same
    // moment. The robot turns toward its sub-goal, not the way the samples are ordered.
    let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
    let field = DistanceField::new(&grid);
    let circles = [Circle::new(10.0, 12.5, 0.5).with_velocity(0.0, -1.0)];
    let view = LocalView::new(&field, &grid)
        .with_dynamic(&circles)
        .with_prediction(true);
    let state = RobotState::new(Pose::new(10.0, 10.0, FRAC_PI_2), Twist::ZERO);
    for (goal, turn) in [((5.0, 10.0), 1.0), ((15.0, 10.0), -1.0)] {
        let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
        let out = dwa.compute(&state, goal, &view);
        assert!(out.braking, "{out:?}");
        assert!(out.twist.omega * turn > 0.0, "goal {goal:?}: {out:?}");
    }
}

#[test]
fn a_robot_that_can_stop_clear_of_a_patrol_brakes_rather_than_drive_into_its_lane() {
    // Driving west at 0.3 m/s, 1.5 m east of a patrol's lane (x = 8.5) that the patrol walks
    // north along toward the robot's line, and may turn back on at any moment: every rollout
    // (3 s, 0.8 m or more) ends in the lane as the patrol comes, while braking stops the robot
    // 1.35 m from the lane, clear of it (1.15 m). Before, nothing admissible meant the
    // committed escape, and the robot drove on into the lane; now it brakes until a way at
    // its lower speed is admissible.
    let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
    let field = DistanceField::new(&grid);
    let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
    let west = std::f64::consts::PI;
    let mut state = RobotState::new(Pose::new(10.0, 10.0, west), Twist::new(0.3, 0.0));
    let mut stopped_braking = false;
    for k in 0..100 {
        let t = k as f64 * 0.1;
        let patrol = [Circle::new(8.5, 8.0 + 0.5 * t, 0.5)
            .with_velocity(0.0, 0.5)
            .with_turn_back(0.0)];
        let view = LocalView::new(&field, &grid)
            .with_dynamic(&patrol)
            .with_prediction(true);
        let out = dwa.compute(&state, (2.0, 10.0), &view);
        if !out.braking {
            stopped_braking = true;
            break;
        }
        assert_eq!(out.twist, dwa.brake(state.twist), "cycle {k}");
        state = RobotState::new(integrate(state.pose, out.twist, 0.1), out.twist);
    }
    assert!(stopped_braking, "still braking after 10 s: {state:?}");
    assert!(state.twist.v < 0.1, "{state:?}");
    assert!(state.pose.x - 8.5 > 1.15, "{state:?}");
}
