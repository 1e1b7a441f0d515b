//! The objective `J(x)` of the GA for DWA weights (eq. 23-24): run the complete navigation
//! episode(s) with the weights and return one scalar cost.
//!
//! - The genome is the paper's `x = [alpha, beta, gamma]` = `[velocity, heading, clearance]`
//!   ([`DwaWeights::to_vec`] order, eq. 11/29); the path weight is not tuned and stays at the
//!   base weights' value (0 for `astar-ga-dwa`). A longer genome is the critic-aligned vector
//!   ([`DwaWeights::from_slice`]): with five genes (`fusionnav tune --genes all`) every critic's
//!   weight is tuned, path and time_to_collision too.
//! - Each scenario is run with [`Method::AStarGaDwa`] (improved A*, key nodes, DWA with the
//!   weights) by [`run_episode`]. A run **succeeds** when it reaches the goal with no collision;
//!   a collision, a time-out, being stuck, no global path, or weights the DWA rejects is a
//!   **failure**.
//! - The cost of a successful run is [`ObjectiveKind::cost`] of its metrics; by default the
//!   navigation execution time in seconds plus the path length in metres (the two columns of
//!   Table 9, added as numbers). Over a set of scenarios `J` is the mean of the costs, and by
//!   default ([`SetAggregate::AnyFailure`]) a failure in any scenario makes `F(x)` the penalty,
//!   `1e6` (eq. 24 applied to the set). On a set where no weights succeed everywhere that
//!   landscape is flat; [`SetAggregate::MeanWithPenalties`] instead averages the runs' costs
//!   with each failed run costing the penalty, so fewer failures rank first, then the costs.
//!
//! `J` is a pure function of the genes (the simulator is deterministic: its CPU timings are not
//! used), so the GA's parallel evaluation stays bit-identical.
//!
//! ```
//! use fusionnav::grid::OccupancyGrid;
//! use fusionnav::local::Pose;
//! use fusionnav::sim::Scenario;
//! use fusionnav::tune::{DwaObjective, ObjectiveKind};
//! let map = OccupancyGrid::new(12, 6, 1.0).unwrap();
//! let scenario = Scenario::new(map, Pose::new(1.5, 3.0, 0.0), (10.5, 3.0));
//! let objective = DwaObjective::new(vec![scenario]).unwrap();
//! let j = objective.evaluate(&[0.3, 0.7, 0.3]); // [velocity, heading, clearance]
//! assert!(j > 9.0 && j < 1e6, "{j}"); // seconds + metres of one successful run
//! let detail = objective.evaluate_detailed(&[0.3, 0.7, 0.3]);
//! assert_eq!(detail.value, j);
//! assert!(!detail.failed);
//! // Weights that never move the robot: it is stuck, which is a failure.
//! assert_eq!(objective.evaluate(&[0.0, 0.0, 1.0]), 1e6);
//! assert_eq!(objective.clone().with_kind(ObjectiveKind::Length).kind(), ObjectiveKind::Length);
//! ```

use crate::local::DwaWeights;
use crate::nav::Method;
use crate::sim::{run_episode, Metrics, Outcome, Scenario};
use serde::{Deserialize, Serialize};

/// Which scalar a successful run costs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObjectiveKind {
    /// Navigation execution time (s) + path length (m). The default.
    #[default]
    TimePlusLength,
    /// Navigation execution time (s).
    Time,
    /// Path length (m).
    Length,
}

impl ObjectiveKind {
    /// All kinds.
    pub const ALL: [ObjectiveKind; 3] = [
        ObjectiveKind::TimePlusLength,
        ObjectiveKind::Time,
        ObjectiveKind::Length,
    ];

    /// The name as config files and the CLI spell it (`time-plus-length`, `time`, `length`).
    pub const fn name(self) -> &'static str {
        match self {
            ObjectiveKind::TimePlusLength => "time-plus-length",
            ObjectiveKind::Time => "time",
            ObjectiveKind::Length => "length",
        }
    }

    /// The cost of a successful run with these metrics.
    ///
    /// ```
    /// use fusionnav::tune::ObjectiveKind;
    /// assert_eq!(ObjectiveKind::TimePlusLength.of(140.0, 35.0), 175.0);
    /// assert_eq!(ObjectiveKind::Length.of(140.0, 35.0), 35.0);
    /// ```
    pub fn of(self, nav_time_s: f64, path_length: f64) -> f64 {
        match self {
            ObjectiveKind::TimePlusLength => nav_time_s + path_length,
            ObjectiveKind::Time => nav_time_s,
            ObjectiveKind::Length => path_length,
        }
    }

    /// The cost of a run's metrics (see [`of`](Self::of)).
    pub fn cost(self, m: &Metrics) -> f64 {
        self.of(m.nav_time_s, m.path_length)
    }
}

impl std::fmt::Display for ObjectiveKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ObjectiveKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ObjectiveKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown objective `{s}` (expected one of: {})",
                    ObjectiveKind::ALL.map(ObjectiveKind::name).join(", ")
                )
            })
    }
}

/// How the runs of a scenario set make one value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SetAggregate {
    /// The mean cost when every run succeeds, else the penalty (eq. 24 over the set). The
    /// default.
    #[default]
    AnyFailure,
    /// The mean over the runs of their cost, a failed run costing the penalty: with `k` of `n`
    /// runs failed, `F = (k * penalty + sum of the successful costs) / n`.
    MeanWithPenalties,
}

impl SetAggregate {
    /// All aggregates.
    pub const ALL: [SetAggregate; 2] = [SetAggregate::AnyFailure, SetAggregate::MeanWithPenalties];

    /// The name as config files and the CLI spell it (`any-failure`, `mean-with-penalties`).
    pub const fn name(self) -> &'static str {
        match self {
            SetAggregate::AnyFailure => "any-failure",
            SetAggregate::MeanWithPenalties => "mean-with-penalties",
        }
    }
}

impl std::fmt::Display for SetAggregate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for SetAggregate {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        SetAggregate::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown aggregate `{s}` (expected one of: {})",
                    SetAggregate::ALL.map(SetAggregate::name).join(", ")
                )
            })
    }
}

/// Why a [`DwaObjective`] could not be built.
#[derive(Debug, thiserror::Error)]
pub enum ObjectiveError {
    /// No scenario was given.
    #[error("the objective needs at least one scenario")]
    NoScenarios,
    /// A scenario failed its checks.
    #[error(transparent)]
    Scenario(#[from] crate::sim::ScenarioError),
    /// The penalty is not positive and finite.
    #[error("penalty = {0}: must be positive and finite")]
    Penalty(f64),
}

/// One scenario's run in [`DwaObjective::evaluate_detailed`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenarioCost {
    /// The scenario's name.
    pub scenario: String,
    /// How the run ended (`None` when the weights were rejected before it started).
    pub outcome: Option<Outcome>,
    /// Collisions.
    pub collisions: usize,
    /// Path length, m.
    pub path_length: f64,
    /// Navigation execution time, s.
    pub nav_time_s: f64,
    /// The run's cost, or the penalty when it failed.
    pub cost: f64,
    /// Whether it failed.
    pub failed: bool,
}

/// The value of `F(x)` with every scenario's run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObjectiveDetail {
    /// `F(x)` (see [`DwaObjective::evaluate`]).
    pub value: f64,
    /// Whether any run failed.
    pub failed: bool,
    /// The runs, in scenario order.
    pub runs: Vec<ScenarioCost>,
}

/// `F(x)` for DWA weights over a set of scenarios (see the [module docs](self)).
#[derive(Clone, Debug)]
pub struct DwaObjective {
    scenarios: Vec<Scenario>,
    kind: ObjectiveKind,
    aggregate: SetAggregate,
    penalty: f64,
    base: DwaWeights,
}

impl DwaObjective {
    /// The objective over these scenarios, with [`ObjectiveKind::TimePlusLength`], penalty
    /// `1e6` (eq. 24) and path weight 0. Every scenario is checked.
    pub fn new(scenarios: Vec<Scenario>) -> Result<Self, ObjectiveError> {
        if scenarios.is_empty() {
            return Err(ObjectiveError::NoScenarios);
        }
        for s in &scenarios {
            s.validate()?;
        }
        Ok(Self {
            scenarios,
            kind: ObjectiveKind::default(),
            aggregate: SetAggregate::default(),
            penalty: 1e6,
            base: Method::AStarGaDwa.default_weights(),
        })
    }

    /// The same objective costing successful runs by `kind`.
    pub fn with_kind(mut self, kind: ObjectiveKind) -> Self {
        self.kind = kind;
        self
    }

    /// The same objective aggregating the scenario set by `aggregate`.
    pub fn with_aggregate(mut self, aggregate: SetAggregate) -> Self {
        self.aggregate = aggregate;
        self
    }

    /// The set aggregate.
    pub fn aggregate(&self) -> SetAggregate {
        self.aggregate
    }

    /// The same objective with another failure penalty (use the GA's `penalty`).
    pub fn with_penalty(mut self, penalty: f64) -> Result<Self, ObjectiveError> {
        if !(penalty.is_finite() && penalty > 0.0) {
            return Err(ObjectiveError::Penalty(penalty));
        }
        self.penalty = penalty;
        Ok(self)
    }

    /// The cost kind.
    pub fn kind(&self) -> ObjectiveKind {
        self.kind
    }

    /// The failure penalty.
    pub fn penalty(&self) -> f64 {
        self.penalty
    }

    /// The scenarios.
    pub fn scenarios(&self) -> &[Scenario] {
        &self.scenarios
    }

    /// The weights of genes `[velocity, heading, clearance]` (the path weight from the base);
    /// `None` for a wrong gene count or a negative or non-finite gene.
    ///
    /// ```
    /// use fusionnav::grid::OccupancyGrid;
    /// use fusionnav::local::Pose;
    /// use fusionnav::sim::Scenario;
    /// use fusionnav::tune::DwaObjective;
    /// let s = Scenario::new(OccupancyGrid::new(4, 4, 1.0).unwrap(), Pose::new(0.5, 0.5, 0.0), (3.5, 3.5));
    /// let o = DwaObjective::new(vec![s]).unwrap();
    /// let w = o.weights(&[0.1, 0.2, 0.3]).unwrap();
    /// assert_eq!((w.velocity, w.heading, w.clearance, w.path), (0.1, 0.2, 0.3, 0.0));
    /// assert!(o.weights(&[0.1, -0.2, 0.3]).is_none());
    /// ```
    pub fn weights(&self, genes: &[f64]) -> Option<DwaWeights> {
        let mut w = DwaWeights::from_slice(genes).ok()?;
        if genes.len() == DwaWeights::GENOME_LEN {
            w.path = self.base.path;
        }
        Some(w)
    }

    /// `F(x)`: the mean cost over the scenarios, aggregated by [`SetAggregate`] (by default the
    /// penalty when any run fails; it then stops at the first failure).
    pub fn evaluate(&self, genes: &[f64]) -> f64 {
        let Some(w) = self.weights(genes) else {
            return self.penalty;
        };
        let mut sum = 0.0;
        for s in &self.scenarios {
            match self.run(s, w) {
                Some(c) => sum += c,
                None if self.aggregate == SetAggregate::AnyFailure => return self.penalty,
                None => sum += self.penalty,
            }
        }
        let j = sum / self.scenarios.len() as f64;
        if j.is_finite() {
            j
        } else {
            self.penalty
        }
    }

    /// `F(x)` with every scenario's run (all are run, also after a failure).
    pub fn evaluate_detailed(&self, genes: &[f64]) -> ObjectiveDetail {
        let weights = self.weights(genes);
        let mut runs = Vec::with_capacity(self.scenarios.len());
        for s in &self.scenarios {
            let episode = weights.and_then(|w| run_episode(s, Method::AStarGaDwa, Some(w)).ok());
            let run = match episode {
                Some(e) => {
                    let m = &e.metrics;
                    let failed = !m.succeeded();
                    ScenarioCost {
                        scenario: s.name.clone(),
                        outcome: Some(m.outcome),
                        collisions: m.collisions,
                        path_length: m.path_length,
                        nav_time_s: m.nav_time_s,
                        cost: if failed {
                            self.penalty
                        } else {
                            self.kind.cost(m)
                        },
                        failed,
                    }
                }
                None => ScenarioCost {
                    scenario: s.name.clone(),
                    outcome: None,
                    collisions: 0,
                    path_length: 0.0,
                    nav_time_s: 0.0,
                    cost: self.penalty,
                    failed: true,
                },
            };
            runs.push(run);
        }
        let failed = runs.iter().any(|r| r.failed);
        let mean = runs.iter().map(|r| r.cost).sum::<f64>() / runs.len() as f64;
        let any_failure = self.aggregate == SetAggregate::AnyFailure && failed;
        ObjectiveDetail {
            value: if any_failure || !mean.is_finite() {
                self.penalty
            } else {
                mean
            },
            failed,
            runs,
        }
    }

    /// The cost of one run, `None` on failure.
    fn run(&self, s: &Scenario, w: DwaWeights) -> Option<f64> {
        let e = run_episode(s, Method::AStarGaDwa, Some(w)).ok()?;
        e.metrics.succeeded().then(|| self.kind.cost(&e.metrics))
    }
}
