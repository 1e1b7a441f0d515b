//! Offline tuning of the DWA weights by a genetic algorithm (the paper's section 3.2, eq. 23-29).
//!
//! - [`ga`]: a generic genetic algorithm over bounded real vectors ([`minimise`], [`GaConfig`]
//!   with the paper's settings as defaults), seeded and bit-identical whatever the thread count;
//! - [`objective`]: `F(x)` for the DWA weights `x = [alpha, beta, gamma]`: full navigation
//!   episodes with `astar-ga-dwa`, costed by navigation time plus path length, a failure being the
//!   penalty `1e6` (eq. 24) ([`DwaObjective`]).
//!
//! ```
//! use fusionnav::grid::OccupancyGrid;
//! use fusionnav::local::{DwaWeights, Pose};
//! use fusionnav::sim::Scenario;
//! use fusionnav::tune::{minimise, DwaObjective, GaConfig};
//! let map = OccupancyGrid::new(12, 6, 1.0).unwrap();
//! let scenario = Scenario::new(map, Pose::new(1.5, 3.0, 0.0), (10.5, 3.0));
//! let objective = DwaObjective::new(vec![scenario]).unwrap();
//! let config = GaConfig { population: 4, generations: 2, ..GaConfig::default() };
//! let result = minimise(&config, |x| objective.evaluate(x), |_| {}).unwrap();
//! assert_eq!(result.evaluations, 8);
//! let tuned = DwaWeights::from_slice(&result.best).unwrap(); // [velocity, heading, clearance]
//! assert!(tuned.validate().is_ok());
//! ```

pub mod ga;
pub mod objective;

pub use ga::{minimise, GaConfig, GaError, GaResult, GenerationStats, MutationScope};
pub use objective::{
    DwaObjective, ObjectiveDetail, ObjectiveError, ObjectiveKind, ScenarioCost, SetAggregate,
};
