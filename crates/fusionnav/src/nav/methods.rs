//! The three navigation methods compared in the paper's section 4.2-4.3, each a named, documented
//! configuration of the same [`Navigator`], sharing the scenario's DWA settings
//! (Table 8) as the paper requires.
//!
//! | name | global planner | sub-goal | DWA weights |
//! |---|---|---|---|
//! | `astar-dwa` | conventional A* ([`AStar`](crate::global::AStar), octile, no corner cutting) | look-ahead point | fixed hand weights, [`CLASSIC_WEIGHTS`] |
//! | `m-astar-dwa` | [`ClearanceAStar`](crate::global::ClearanceAStar): A* on the map inflated by [`MASTAR_MARGIN_M`], falling back to the plain map | look-ahead point | [`MASTAR_WEIGHTS`] (path term on) with a distance-dependent heading weight, [`MASTAR_HEADING`] |
//! | `astar-ga-dwa` | the paper's improved A* ([`ImprovedAStar`](crate::global::ImprovedAStar), defaults) | key nodes (eq. 30-31) | from a weights file, else the scenario's `[dwa.weights]`, else [`GA_DEFAULT_WEIGHTS`] |
//!
//! **`astar-dwa`** is the conventional combination: A* and the classic DWA with the hand weights
//! of the MATLAB DWA code this paper family builds on (Atsushi Sakai's `DynamicWindowApproach.m`,
//! `evalParam = [0.05, 0.2, 0.1]` for heading, dist, velocity), driving toward a point
//! [`lookahead`](super::NavigatorConfig::lookahead) metres ahead along the global path.
//!
//! **`m-astar-dwa`** is Zhu et al. as the paper describes it; the paper gives no detail, so each
//! part is our assumption:
//! - *An A\* that keeps away from dense obstacle regions*: the conventional A* on the known map
//!   inflated by [`MASTAR_MARGIN_M`] (1 m: on 1 m cells, the cells 4-adjacent to an obstacle are
//!   avoided), start and goal cells kept free; where that finds no path, the plain map (the
//!   plan's `fallback_used` says so). It reuses the conventional A* rather than adding a cost
//!   term to a third search.
//! - *A global-path guidance term*: the DWA's [`CriticKind::Path`](crate::local::critics::CriticKind::Path) with
//!   weight `MASTAR_WEIGHTS.path` = 0.1, scoring how close each rollout ends to the remaining
//!   global path.
//! - *A distance-dependent heading weight*: the heading weight is scaled each cycle by
//!   [`HeadingSchedule::factor`] of the distance to the goal (1 far away, up to 3 at the goal).
//! - The sub-goal is the same look-ahead point as `astar-dwa`'s.
//!
//! **`astar-ga-dwa`** is the paper's method: the improved A*, its key nodes as sub-goals switched
//! at `d_th` (eq. 31), and GA-tuned weights. Until a tuned weights file is given, it uses
//! [`GA_DEFAULT_WEIGHTS`] (hand-picked, see there).

use super::navigator::{Guidance, HeadingSchedule, MethodSpec, Navigator, NavigatorConfig};
use crate::global::{AStarConfig, ImprovedConfig, PlannerConfig};
use crate::local::{ConfigError, DwaConfig, DwaWeights};
use serde::Deserialize;
use std::path::Path;

/// The classic hand weights of the MATLAB DWA code (heading 0.05, clearance 0.2, velocity 0.1),
/// used by `astar-dwa`.
pub const CLASSIC_WEIGHTS: DwaWeights = DwaWeights {
    heading: 0.05,
    clearance: 0.2,
    velocity: 0.1,
    path: 0.0,
    time_to_collision: 0.0,
};

/// `m-astar-dwa`'s weights: the classic ones plus the global-path term at 0.1.
pub const MASTAR_WEIGHTS: DwaWeights = DwaWeights {
    heading: 0.05,
    clearance: 0.2,
    velocity: 0.1,
    path: 0.1,
    time_to_collision: 0.0,
};

/// `m-astar-dwa`'s distance-dependent heading weight: up to 3x at the goal, decaying over 2 m.
pub const MASTAR_HEADING: HeadingSchedule = HeadingSchedule {
    gain: 2.0,
    scale: 2.0,
};

/// Inflation margin (m) of `m-astar-dwa`'s clearance-keeping A*.
pub const MASTAR_MARGIN_M: f64 = crate::global::clearance::DEFAULT_MARGIN_M;

/// The weights `astar-ga-dwa` uses when no weights file and no scenario `[dwa.weights]` are
/// given: heading 0.7, clearance 0.3, velocity 0.3 — a stand-in until the GA tuner's result is
/// given as a weights file. Picked by hand from a coarse grid search (each weight in {0.05, 0.1,
/// 0.2, 0.3, 0.5, 0.7, 1}) on the two paper scenarios: 249 of the 343 vectors reach the goal in
/// both, every heading-dominated one (heading >= 0.7) among them, and this one lies inside that
/// region with all its grid neighbours succeeding too. The classic weights reach the goal on
/// `paper-static` but overshoot it on `paper-dynamic` (at up to 3 m/s with 0.3 m/s^2 the robot
/// cannot turn in time).
pub const GA_DEFAULT_WEIGHTS: DwaWeights = DwaWeights {
    heading: 0.7,
    clearance: 0.3,
    velocity: 0.3,
    path: 0.0,
    time_to_collision: 0.0,
};

/// A navigation method.
///
/// ```
/// use fusionnav::nav::Method;
/// let m: Method = "m-astar-dwa".parse().unwrap();
/// assert_eq!(m, Method::MAStarDwa);
/// assert_eq!(m.name(), "m-astar-dwa");
/// assert!("dwa".parse::<Method>().unwrap_err().contains("astar-ga-dwa"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum Method {
    /// `astar-dwa`: conventional A* + classic DWA following a look-ahead point.
    AStarDwa,
    /// `m-astar-dwa`: Zhu et al.'s M-A*-DWA as the paper describes it.
    MAStarDwa,
    /// `astar-ga-dwa`: the paper's improved A* + key nodes + GA-weighted DWA.
    #[default]
    AStarGaDwa,
}

impl Method {
    /// All methods, in the order of the paper's Table 9.
    pub const ALL: [Method; 3] = [Method::AStarDwa, Method::MAStarDwa, Method::AStarGaDwa];

    /// The name as the CLI spells it.
    pub const fn name(self) -> &'static str {
        match self {
            Method::AStarDwa => "astar-dwa",
            Method::MAStarDwa => "m-astar-dwa",
            Method::AStarGaDwa => "astar-ga-dwa",
        }
    }

    /// A one-line description.
    pub const fn description(self) -> &'static str {
        match self {
            Method::AStarDwa => "conventional A* + classic DWA (hand weights) following a look-ahead point",
            Method::MAStarDwa => "clearance-keeping A* + DWA with a global-path term and a distance-dependent heading weight",
            Method::AStarGaDwa => "improved A* + key-node sub-goals + DWA with GA-tuned weights",
        }
    }

    /// The method's own weights (before any override).
    pub const fn default_weights(self) -> DwaWeights {
        match self {
            Method::AStarDwa => CLASSIC_WEIGHTS,
            Method::MAStarDwa => MASTAR_WEIGHTS,
            Method::AStarGaDwa => GA_DEFAULT_WEIGHTS,
        }
    }

    /// The method's parts; `weights`, when given, replace its own weights as they are (for
    /// `m-astar-dwa` the heading schedule still scales the given heading weight).
    ///
    /// ```
    /// use fusionnav::nav::{Guidance, Method};
    /// let spec = Method::AStarGaDwa.spec(None);
    /// assert_eq!(spec.guidance, Guidance::KeyNodes);
    /// assert!(spec.heading.is_none());
    /// ```
    pub fn spec(self, weights: Option<DwaWeights>) -> MethodSpec {
        let weights = weights.unwrap_or(self.default_weights());
        match self {
            Method::AStarDwa => MethodSpec {
                planner: PlannerConfig::Astar(AStarConfig::default()),
                guidance: Guidance::Lookahead,
                weights,
                heading: None,
            },
            Method::MAStarDwa => MethodSpec {
                planner: PlannerConfig::Clearance {
                    margin: MASTAR_MARGIN_M,
                },
                guidance: Guidance::Lookahead,
                weights,
                heading: Some(MASTAR_HEADING),
            },
            Method::AStarGaDwa => MethodSpec {
                // The paper's improved A* as printed (exp-neg, no detour guard): the tuned DWA
                // weights and every navigation result were measured with it.
                planner: PlannerConfig::Improved(ImprovedConfig::paper()),
                guidance: Guidance::KeyNodes,
                weights,
                heading: None,
            },
        }
    }

    /// A navigator running this method (`m-astar-dwa`'s margin is `config.mastar_margin`).
    pub fn navigator(
        self,
        weights: Option<DwaWeights>,
        config: NavigatorConfig,
        dwa: DwaConfig,
        robot_radius: f64,
    ) -> Result<Navigator, super::NavigatorError> {
        let mut spec = self.spec(weights);
        if let PlannerConfig::Clearance { margin } = &mut spec.planner {
            *margin = config.mastar_margin;
        }
        Navigator::new(spec, config, dwa, robot_radius)
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Method {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown method `{s}` (expected one of: {})",
                    Method::ALL.map(Method::name).join(", ")
                )
            })
    }
}

impl serde::Serialize for Method {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for Method {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}

/// Why a weights file could not be read: the file, its TOML (a missing weight among them), or a
/// weight that is negative or not finite (`weights.velocity`).
pub type WeightsError = crate::config::FileError;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WeightsFile {
    weights: DwaWeights,
}

/// Parses a weights file: a TOML document with one table `[weights]` holding every weight
/// (`heading`, `clearance`, `velocity`, `path`; `time_to_collision` may be left out and is then 0: a missing one is an error naming it, not a
/// silent default); `path` names the file in errors. A leading byte-order mark is accepted.
///
/// ```
/// use fusionnav::nav::parse_weights;
/// use std::path::Path;
/// let w = parse_weights("[weights]\nheading = 0.3\nclearance = 0.5\nvelocity = 0.2\npath = 0.0\n", Path::new("w.toml")).unwrap();
/// assert_eq!((w.heading, w.clearance, w.velocity, w.path), (0.3, 0.5, 0.2, 0.0));
/// let err = parse_weights("[weights]\nheading = 0.3\nclearance = 0.5\npath = 0.0\n", Path::new("w.toml")).unwrap_err();
/// assert!(err.to_string().contains("missing weight `velocity`"));
/// let err = parse_weights("[weights]\nheadng = 0.3\n", Path::new("w.toml")).unwrap_err();
/// assert!(err.to_string().contains("w.toml") && err.to_string().contains("headng"));
/// assert!(parse_weights("[weights]\nvelocity = -1.0\n", Path::new("w.toml")).is_err());
/// ```
pub fn parse_weights(text: &str, path: &Path) -> Result<DwaWeights, WeightsError> {
    let file: WeightsFile = WeightsError::parse(text, path)?;
    let table: toml::Table = WeightsError::parse(text, path)?;
    let given = table.get("weights").and_then(toml::Value::as_table);
    let mut every = toml::Table::try_from(DwaWeights::default()).unwrap_or_default();
    // The time-to-collision critic came after the weights files of the paper's protocol; it
    // defaults to 0 (off), as those files were tuned without it.
    every.remove("time_to_collision");
    let missing: Vec<&str> = every
        .keys()
        .filter(|k| !given.is_some_and(|g| g.contains_key(*k)))
        .map(String::as_str)
        .collect();
    if !missing.is_empty() {
        return Err(WeightsError::Toml {
            path: path.to_path_buf(),
            message: format!(
                "missing weight `{}` in [weights] (every weight must be given: {})",
                missing.join("`, `"),
                every.keys().cloned().collect::<Vec<_>>().join(", ")
            ),
        });
    }
    file.weights.validate().map_err(|e| match e {
        ConfigError::Invalid(f) => WeightsError::invalid(path, f.within("weights")),
        other => WeightsError::toml(path, &other),
    })?;
    Ok(file.weights)
}

/// Reads a weights file (see [`parse_weights`]).
pub fn read_weights(path: &Path) -> Result<DwaWeights, WeightsError> {
    parse_weights(&WeightsError::read(path)?, path)
}
