//! The local stage: the unicycle model ([`kinematics`], eq. 4-6), the Dynamic Window Approach
//! ([`dwa`], eq. 7-11: the trajectory generator and eq. 11's evaluation), its scoring terms
//! ([`critics`], one file each, Nav2 DWB style) and what the planner sees ([`view`]).
//!
//! A local planner maps (robot state, sub-goal, what the robot knows) to a velocity command:
//!
//! ```
//! use fusionnav::grid::{Cell, CellState, DistanceField, OccupancyGrid};
//! use fusionnav::local::{Dwa, DwaConfig, LocalPlanner, LocalView, Pose, RobotState, Twist};
//!
//! let mut grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
//! grid.set(Cell::new(20, 15), CellState::Occupied);
//! let field = DistanceField::new(&grid);
//! let view = LocalView::new(&field, &grid);
//! let mut dwa = Dwa::new(DwaConfig::default()).unwrap();
//! let state = RobotState::new(Pose::new(5.0, 15.5, 0.0), Twist::new(1.0, 0.0));
//! let out = dwa.compute(&state, (25.0, 15.5), &view);
//! assert!(!out.braking);
//! assert!((out.twist.v - 1.0).abs() <= 0.03 + 1e-9); // within the dynamic window
//! assert_eq!(dwa.last_best_rollout().len(), 31); // start + 30 steps of 0.1 s
//! ```

pub mod critics;
pub mod dwa;
pub mod kinematics;
pub mod view;

pub use critics::{
    Critic, CriticKind, CriticScores, IllegalCounts, IllegalReason, Trajectory, CRITIC_COUNT,
};
pub use dwa::{ConfigError, Dwa, DwaConfig, DwaOutput, DwaWeights, Evaluation, LocalPlanner};
pub use kinematics::{integrate, normalize_angle, Pose, RobotState, Twist};
pub use view::{Circle, LocalView};
