//! The simulator: the true world versus what the robot knows, scenario files, and the episode
//! runner that drives a navigation method through a scenario.
//!
//! - [`world`]: the truth — the map, the unknown static obstacles, the moving obstacles
//!   ([`MovingObstacle`], [`PathEnd`]); exact clearance and collision of the robot's disc.
//! - [`sensor`]: line of sight on the truth, which feeds the robot's
//!   [`Knowledge`](crate::nav::Knowledge) (the given map plus what it has seen, at the map's
//!   resolution and at a finer local resolution for the DWA).
//! - [`scenario`]: the TOML scenario schema and its checks ([`Scenario`]).
//! - [`episode`]: [`run_episode`], the one entry point, and what it returns ([`Episode`],
//!   [`Metrics`], [`Outcome`], the trace).
//! - [`goal_distance`]: the judge's distance to the goal through the true free space, by which
//!   the episode tells a robot that makes no progress ([`GoalDistance`]).
//!
//! ```
//! use fusionnav::grid::{Cell, CellState, OccupancyGrid};
//! use fusionnav::local::Pose;
//! use fusionnav::nav::Method;
//! use fusionnav::sim::{run_episode, Outcome, Scenario};
//!
//! // A corridor 4 cells high; an unknown pillar on the straight path.
//! let map = OccupancyGrid::new(16, 4, 1.0).unwrap();
//! let mut scenario = Scenario::new(map, Pose::new(1.5, 1.5, 0.0), (14.5, 1.5));
//! scenario.unknown_obstacles = vec![Cell::new(8, 1)];
//! let episode = run_episode(&scenario, Method::AStarGaDwa, None).unwrap();
//! assert_eq!(episode.metrics.outcome, Outcome::Reached);
//! assert_eq!(episode.metrics.collisions, 0);
//! assert!(episode.metrics.replans >= 1); // the pillar blocked the path: replanned round it
//! assert_eq!(episode.discoveries[0].cell, Cell::new(8, 1));
//! ```

pub mod episode;
pub mod goal_distance;
pub mod robot;
pub mod scan;
pub mod scenario;
pub mod sensor;
pub mod world;

pub use episode::{
    run_episode, summary, Discovery, Episode, Metrics, Outcome, SimError, Timing, TraceRow,
};
pub use goal_distance::GoalDistance;
pub use scenario::{Coordinates, RobotConfig, Scenario, ScenarioError, SimConfig};
pub use sensor::is_visible;
pub use world::{MovingObstacle, PathEnd, World};
