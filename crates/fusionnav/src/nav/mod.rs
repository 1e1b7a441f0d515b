//! The fusion stage (section 3.3): key nodes of the global path as sub-goals, and the navigator
//! that couples the global plan, the sub-goals, the DWA and replanning.
//!
//! # The navigator, per control cycle
//! 1. **Replan check.** When the known map has changed since the last cycle (the sensor saw a new
//!    obstacle) and [`NavigatorConfig::replan`] is on, the cells of the global path the robot has
//!    not yet passed are checked against the known map inflated by the robot radius; if one is
//!    blocked, the global planner plans again from the robot's cell to the goal and that path
//!    replaces the old one (counted in [`Navigator::replans`]; a failed replan keeps the old path
//!    and is counted in [`Navigator::replan_failures`]). With `replan = false` — the paper's
//!    exact behaviour — the first path is kept and the DWA alone avoids what is new. The check
//!    reads the known map's distance field at the remaining path cells only. In the robust
//!    profile the replan runs off the control path ([`replanner`]): the robot keeps following the
//!    old path until the new one arrives; the paper profile replans inside the cycle.
//! 2. **Progress.** The robot's position is projected onto the path polyline (monotonically: it
//!    never moves back along the path, and never jumps more than a window ahead, so a path that
//!    doubles back is not short-cut), and the nearest path cell ahead is found.
//! 3. **Sub-goal.** [`Guidance::KeyNodes`]: the current key node `k_j` (eq. 30); while the robot is
//!    closer than `d_th` to it and it is not the last, the next one (eq. 31).
//!    [`Guidance::Lookahead`]: the point `lookahead` metres along the path beyond the robot's
//!    projection (the goal itself once that passes the end).
//! 4. **Local plan.** The DWA runs toward the sub-goal on the fine known map with the moving
//!    obstacles in sight; with a path weight the remaining path (from the projection on) is the
//!    path term's polyline; with a [`HeadingSchedule`] the heading weight is rescaled first.
//!
//! The final key node and the end of the path are the exact goal point, not its cell centre.
//!
//! ```
//! use fusionnav::grid::{DistanceField, OccupancyGrid};
//! use fusionnav::local::{DwaConfig, Pose, RobotState, Twist};
//! use fusionnav::nav::{Method, NavigatorConfig, Perception};
//!
//! let grid = OccupancyGrid::new(20, 10, 1.0).unwrap();
//! let field = DistanceField::new(&grid);
//! let mut nav = Method::AStarGaDwa
//!     .navigator(None, NavigatorConfig::default(), DwaConfig::default(), 0.4)
//!     .unwrap();
//! nav.start(&grid, Pose::new(1.5, 1.5, 0.0), (15.5, 8.5)).unwrap();
//! assert_eq!(nav.key_nodes().last(), Some(&(15.5, 8.5)));
//! let p = Perception {
//!     known: &grid, fine: &grid, field: &field, known_field: &field, dynamic: &[], seen_at: None,
//!     generation: 0,
//! };
//! let state = RobotState::new(Pose::new(1.5, 1.5, 0.0), Twist::ZERO);
//! let cmd = nav.step(0.0, &state, &p);
//! assert_eq!(cmd.subgoal, nav.key_nodes()[0]);
//! assert!(cmd.twist.v <= 0.03 + 1e-9); // one control period of acceleration
//! ```

pub mod crossing;
pub mod following;
pub mod key_nodes;
pub mod knowledge;
pub mod methods;
pub mod navigator;
pub mod occlusion;
/// The path polyline, in [`geom`](crate::geom) (re-exported here, where it used to be).
pub use crate::geom::polyline;
pub mod profile;
pub mod recovery;
pub mod replanner;
pub mod robot;
pub mod speed_plan;
pub mod tracker;

pub use key_nodes::key_nodes;
pub use knowledge::Knowledge;
pub use methods::{
    parse_weights, read_weights, Method, WeightsError, CLASSIC_WEIGHTS, GA_DEFAULT_WEIGHTS,
    MASTAR_HEADING, MASTAR_MARGIN_M, MASTAR_WEIGHTS,
};
pub use navigator::{
    Guidance, HeadingSchedule, MethodSpec, NavCommand, Navigator, NavigatorConfig, NavigatorError,
    Perception, PlanRecord,
};
pub use polyline::Polyline;
pub use profile::Profile;
pub use replanner::{PlanInput, ReplanClock, ReplanRecord, Replanner};
