//! Speed of one DWA control cycle (`Dwa::compute`).
//!
//! The map: 30 x 30 cells of 1 m with a few rectangular blocks (about 10 % occupied, like the
//! paper's map), one moving obstacle, the robot mid-map at (12.5, 10.5) heading 45 degrees at
//! 1 m/s toward a goal at (27, 27).
//!
//! Configurations (`dwa/<name>`):
//! - `table8`: the paper's Table 8 with a 0.1 s control period: window ±0.03 m/s x ±10 deg/s, 3 x 21
//!   = 63 rollouts of 30 steps (3 s at 0.1 s).
//! - `table8+path`: the same with the global-path term on (a 40-vertex remaining path).
//! - `nav2-20x20-1.7s`: a Nav2-DWB-like sampling: 20 x 20 samples over a wide window (acc_lim_x 2.5
//!   m/s^2, acc_lim_theta 3.2 rad/s^2, max_vel_theta 1 rad/s) plus the current velocity (21 x 21 =
//!   441 rollouts) over a 1.7 s horizon at 0.1 s (17 steps).
//! - `table8+prediction`, `nav2-20x20-1.7s+prediction`: the same with the robust profile's
//!   moving-obstacle prediction (the obstacle tracked at 1 m/s, checked at its predicted
//!   position at every rollout step) and the time-to-collision critic on.
//! - `table8+patrol`, `nav2-20x20-1.7s+patrol`: the same with the obstacle tracked as a patrol
//!   expected to turn back 1 m ahead (the swept prediction of `Circle::squared_distance_at`).
//! - `20x20-3s`: the same 441 samples over the 3 s / 0.1 s horizon of the common Python DWA (which
//!   takes about 35 ms for 400 rollouts).
//!
//! The setup prints, per configuration, the rollouts and admissible samples of the cycle and the
//! mean time per cycle over a fixed number of calls.
//!
//! Run: `cargo bench -p fusionnav --bench dwa`.

use criterion::{criterion_main, Criterion};
use fusionnav::grid::{Cell, CellState, DistanceField, OccupancyGrid};
use fusionnav::local::{
    Circle, Dwa, DwaConfig, DwaWeights, LocalPlanner, LocalView, Pose, RobotState, Twist,
};
use std::hint::black_box;
use std::time::Instant;

fn map() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(30, 30, 1.0).expect("valid grid");
    let blocks = [
        (5, 5, 8, 9),
        (12, 18, 14, 27),
        (20, 3, 26, 5),
        (18, 12, 21, 14),
        (2, 14, 6, 15),
        (24, 20, 27, 22),
    ];
    for (x0, y0, x1, y1) in blocks {
        for x in x0..=x1 {
            for y in y0..=y1 {
                g.set(Cell::new(x, y), CellState::Occupied);
            }
        }
    }
    g
}

/// How the moving obstacle is given to the DWA.
#[derive(Clone, Copy, PartialEq)]
enum Mover {
    /// Standing still, no prediction (the paper).
    Still,
    /// Tracked at constant velocity, prediction on.
    Predicted,
    /// Tracked as a patrol that turns back ahead, prediction on.
    Patrol,
}

/// `(name, settings, path term on, how the mover is given)`.
fn configs() -> Vec<(&'static str, DwaConfig, bool, Mover)> {
    let table8 = DwaConfig::default();
    let nav2 = DwaConfig {
        max_speed: 3.0,
        max_yaw_rate_deg: 1.0f64.to_degrees(),
        max_accel: 2.5,
        max_yaw_accel_deg: 3.2f64.to_degrees(),
        speed_resolution: 1e-4,
        yaw_rate_resolution_deg: 1e-3,
        max_speed_samples: 20,
        max_yaw_rate_samples: 20,
        predict_time: 1.7,
        rollout_dt: 0.1,
        ..DwaConfig::default()
    };
    let long = DwaConfig {
        predict_time: 3.0,
        ..nav2.clone()
    };
    let with_path = DwaConfig {
        weights: DwaWeights {
            path: 0.1,
            ..DwaWeights::default()
        },
        ..table8.clone()
    };
    let with_ttc = |c: &DwaConfig| DwaConfig {
        weights: DwaWeights {
            time_to_collision: 0.1,
            ..c.weights
        },
        ..c.clone()
    };
    vec![
        ("table8", table8.clone(), false, Mover::Still),
        (
            "table8+prediction",
            with_ttc(&table8),
            false,
            Mover::Predicted,
        ),
        ("table8+patrol", with_ttc(&table8), false, Mover::Patrol),
        ("table8+path", with_path, true, Mover::Still),
        ("nav2-20x20-1.7s", nav2.clone(), false, Mover::Still),
        (
            "nav2-20x20-1.7s+prediction",
            with_ttc(&nav2),
            false,
            Mover::Predicted,
        ),
        (
            "nav2-20x20-1.7s+patrol",
            with_ttc(&nav2),
            false,
            Mover::Patrol,
        ),
        ("20x20-3s", long, false, Mover::Still),
    ]
}

fn bench(c: &mut Criterion) {
    let grid = map();
    let field = DistanceField::new(&grid);
    let circles = [Circle::new(17.0, 16.0, 0.5)];
    // The same obstacle as the tracker would give it: walking at 1 m/s across the robot's way.
    let moving = [Circle::new(17.0, 16.0, 0.5).with_velocity(-0.7, -0.7)];
    let patrol = [moving[0].with_turn_back(1.0)];
    // A remaining global path from the robot toward the goal, 40 vertices.
    let path: Vec<(f64, f64)> = (0..40)
        .map(|i| {
            let t = i as f64 / 39.0;
            (12.5 + 14.5 * t, 10.5 + 16.5 * t * t)
        })
        .collect();
    let state = RobotState::new(
        Pose::new(12.5, 10.5, std::f64::consts::FRAC_PI_4),
        Twist::new(1.0, 0.0),
    );
    let goal = (27.0, 27.0);
    let mut group = c.benchmark_group("dwa");
    for (name, config, use_path, mover) in configs() {
        let mut dwa = Dwa::new(config).expect("valid config");
        let view = match mover {
            Mover::Still => LocalView::new(&field, &grid).with_dynamic(&circles),
            Mover::Predicted => LocalView::new(&field, &grid)
                .with_dynamic(&moving)
                .with_prediction(true),
            Mover::Patrol => LocalView::new(&field, &grid)
                .with_dynamic(&patrol)
                .with_prediction(true),
        };
        let view = if use_path {
            view.with_path(&path)
        } else {
            view
        };
        let out = dwa.compute(&state, goal, &view);
        let calls = 2000;
        let t0 = Instant::now();
        for _ in 0..calls {
            black_box(dwa.compute(black_box(&state), goal, &view));
        }
        let per = t0.elapsed().as_secs_f64() / calls as f64;
        println!(
            "dwa/{name}: {} rollouts x {} steps, {} admissible, braking {}: {:.2} us per cycle",
            out.sampled,
            dwa.rollout_steps(),
            out.admissible,
            out.braking,
            per * 1e6
        );
        group.bench_function(name, |b| {
            b.iter(|| dwa.compute(black_box(&state), black_box(goal), &view))
        });
    }
    group.finish();
}

/// `criterion_group!` defines an undocumented `pub fn`; keep it out of the crate's docs lint.
mod group {
    #![allow(missing_docs)]
    criterion::criterion_group!(benches, super::bench);
}
criterion_main!(group::benches);
