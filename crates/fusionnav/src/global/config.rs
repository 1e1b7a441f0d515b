//! Which global planner, with its settings: the one place planners are configured and built.
//!
//! The navigator's methods, the experiments, the CLI and the ROS nodes all name a planner by a
//! [`PlannerConfig`] and get it from [`PlannerConfig::build`]. In TOML (and JSON) the kind is the
//! `planner` key and the planner's own settings sit beside it:
//!
//! ```
//! use fusionnav::global::PlannerConfig;
//! let c: PlannerConfig = toml::from_str("planner = \"clearance\"\nmargin = 0.5").unwrap();
//! assert_eq!(c, PlannerConfig::Clearance { margin: 0.5 });
//! assert_eq!(c.build().name(), "clearance-astar");
//! let c: PlannerConfig = toml::from_str("planner = \"improved\"\nprune = false").unwrap();
//! assert_eq!(c.build().name(), "improved");
//! assert!(toml::from_str::<PlannerConfig>("planner = \"improved\"\nprun = false").is_err());
//! assert!(toml::from_str::<PlannerConfig>("planner = \"rrt\"").is_err());
//! ```

use super::{
    AStar, AStarConfig, ClearanceAStar, GlobalPlanner, ImprovedAStar, ImprovedConfig,
    JumpPointSearch,
};
use serde::{Deserialize, Serialize};

/// A built global planner, ready to move to the planner thread.
pub type BoxedPlanner = Box<dyn GlobalPlanner>;

/// Which planner to run, with its configuration.
///
/// ```
/// use fusionnav::global::{ImprovedConfig, PlannerConfig};
/// let config = PlannerConfig::Improved(ImprovedConfig::paper());
/// assert_eq!(config.build().name(), "improved");
/// assert_eq!(toml::to_string(&PlannerConfig::Jps).unwrap().trim(), "planner = \"jps\"");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "planner", rename_all = "kebab-case")]
pub enum PlannerConfig {
    /// The conventional A* ([`AStar`]; Dijkstra's algorithm with
    /// [`Heuristic::Zero`](super::Heuristic::Zero)).
    Astar(AStarConfig),
    /// The paper's improved A* ([`ImprovedAStar`]).
    Improved(ImprovedConfig),
    /// The clearance-keeping A* of `m-astar-dwa` ([`ClearanceAStar`]).
    Clearance {
        /// Inflation margin, m.
        margin: f64,
    },
    /// Jump Point Search ([`JumpPointSearch`]): the conventional A*'s paths, found faster.
    Jps,
}

impl PlannerConfig {
    /// A fresh planner of this kind and configuration, without search limits.
    pub fn build(&self) -> BoxedPlanner {
        match *self {
            PlannerConfig::Astar(c) => Box::new(AStar::new(c)),
            PlannerConfig::Improved(c) => Box::new(ImprovedAStar::new(c)),
            PlannerConfig::Clearance { margin } => Box::new(ClearanceAStar::new(margin)),
            PlannerConfig::Jps => Box::new(JumpPointSearch::default()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, OccupancyGrid};

    #[test]
    fn every_kind_round_trips_and_builds_its_planner() {
        let kinds = [
            (PlannerConfig::Astar(AStarConfig::default()), "astar"),
            (
                PlannerConfig::Astar(AStarConfig {
                    heuristic: crate::global::Heuristic::Zero,
                    ..AStarConfig::default()
                }),
                "dijkstra",
            ),
            (PlannerConfig::Improved(ImprovedConfig::paper()), "improved"),
            (PlannerConfig::Clearance { margin: 1.0 }, "clearance-astar"),
            (PlannerConfig::Jps, "jps"),
        ];
        let grid = OccupancyGrid::new(6, 4, 1.0).unwrap();
        for (config, name) in kinds {
            let text = toml::to_string(&config).unwrap();
            assert_eq!(
                toml::from_str::<PlannerConfig>(&text).unwrap(),
                config,
                "{text}"
            );
            let mut planner = config.build();
            assert_eq!(planner.name(), name);
            let plan = planner
                .plan(&grid, Cell::new(0, 0), Cell::new(5, 3))
                .unwrap();
            assert_eq!(plan.cells.last(), Some(&Cell::new(5, 3)));
        }
    }
}
