//! What a navigation node built on the library shares, whatever its middleware (the ROS 1 and
//! ROS 2 nodes): its parameter table ([`NavParams`]), those parameters turned into a navigator
//! ([`NodeConfig`]), and the densified path it publishes ([`densify`]); its control loop
//! ([`navigate::NavNode`]) and the message-neutral half of its map, pose and path conversions
//! ([`map_msg`]). Each ROS crate keeps only the moves into and out of its message types.
//!
//! The parameters are the fusionnav TOML settings with the same names, units and defaults: the
//! scenario tables `[robot]`, `[dwa]` (with `[dwa.weights]`), `[navigator]`, the improved A*'s
//! `[improved]` (the `--config` file of `fusionnav plan`), the global plan's `[costmap]`, and a
//! few keys of the node itself. A middleware spells a table as a namespace: ROS 1 as
//! `~dwa/max_speed`, ROS 2 as `dwa.max_speed`. Unknown names are rejected with their name,
//! like unknown TOML keys.
//!
//! | parameter | default | meaning |
//! |---|---|---|
//! | `method` | `astar-ga-dwa` | `astar-dwa`, `m-astar-dwa` or `astar-ga-dwa` |
//! | `profile` | `robust` | `paper` or `robust`, as a scenario's `profile` |
//! | `weights` | none | DWA weights file (`[weights]`), as `fusionnav simulate --weights` |
//! | `goal_tolerance` | 0.5 m | goal reached when the robot's centre is this close (`[sim] goal_tolerance`) |
//! | `local_resolution` | 0.1 m | cell size of the DWA's local map (`[sim] local_resolution`) |
//! | `obstacle_inset` | 0.0 m | obstacle shrink on the local map (`[sim] obstacle_inset`) |
//! | `allow_unknown` | false | plan through unknown cells (Nav2's `allow_unknown`) |
//! | `odom_timeout` | 0.5 s | odometry older than this stops the robot |
//! | `scan_timeout` | 1.0 s | a scan older than this stops the robot (0 = scans not required) |
//! | `robot.radius` | 0.4 m | robot disc: inflation of the blocked-path check |
//! | `robot.sensor_range` | 5.0 m | scan returns farther than this are ignored |
//! | `robot.max_vel_x`, `min_vel_x`, `max_vel_theta`, `acc_lim_x`, `acc_lim_theta`, `footprint`, `rotate_in_place`, `can_reverse` | Table 8 | the robot's limits, Nav2 DWB names, SI units (the same as `dwa.max_speed`, ...; see [`crate::nav::robot`]) |
//! | `dwa.*` | Table 8 | velocity and acceleration limits, sampling, `control_period` (s; the control rate is its inverse) |
//! | `navigator.d_th`, `replan`, `lookahead` | 1.0 m, true, 2.0 m | key-node switching, replanning |
//! | `costmap.*` | derived | the global plan's Nav2-style costmap ([`CostmapConfig`], Nav2 names): `enabled` (default: robust profile yes, paper no), `inflation_radius` (derived: r_i + min(max(2 r, 3 res), ln(252) / k), see `nav::robot`), `cost_scaling_factor` (3.0 /m), `inscribed_radius` (the robot radius), `allow_unknown` (as `allow_unknown`), `cost_travel_multiplier` (2.0) |
//! | `improved.*` | `ImprovedConfig::default()` | the improved A* (exp-pos heuristic, detour guard 1.15), e.g. `inflation_radius_m` (0.0 m), `adaptive_heuristic` (`exp-neg` for the paper's) |
//!
//! In the robust profile every distance not set is derived from the robot and the map's
//! resolution when the map arrives ([`NavParams::resolve`], [`crate::nav::robot::resolve`]).
//! Errors name the parameter with dots (`navigator.d_th`), as ROS 2 and the TOML do.
//!
//! ```
//! use fusionnav::node::NavParams;
//! let p = NavParams::from_toml_str("method = \"astar-dwa\"\n[dwa]\nmax_speed = 1\n").unwrap();
//! assert_eq!((p.method.as_str(), p.dwa.max_speed, p.navigator.d_th), ("astar-dwa", 1.0, 1.0));
//! let err = NavParams::from_toml_str("[dwa]\nmax_sped = 1.0\n").unwrap_err();
//! assert!(err.to_string().contains("max_sped"));
//! ```

pub mod map_msg;
pub mod navigate;

use crate::config::InvalidField;
use crate::global::improved::ImprovedConfigError;
use crate::global::ImprovedConfig;
use crate::global::PlannerConfig;
use crate::grid::CostmapConfig;
use crate::local::{ConfigError, DwaConfig};
use crate::nav::{Method, Navigator, NavigatorConfig, ReplanClock};
use crate::sim::RobotConfig;
use serde::Deserialize;
use std::path::PathBuf;

/// The navigation node's settings (see the [module docs](self)).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NavParams {
    /// The navigation method's name.
    pub method: String,
    /// The behaviour profile (`paper` or `robust`, as a scenario's `profile`). Default robust.
    pub profile: crate::nav::Profile,
    /// DWA weights file; none = the method's own weights (for `astar-ga-dwa`, `[dwa.weights]`
    /// when given, as in a scenario).
    pub weights: Option<PathBuf>,
    /// Goal tolerance, m. Default 0.5.
    pub goal_tolerance: f64,
    /// Local map cell size, m. Default 0.1.
    pub local_resolution: f64,
    /// Obstacle inset on the local map, m. Default 0.0.
    pub obstacle_inset: f64,
    /// Plan through unknown cells. Default false.
    pub allow_unknown: bool,
    /// Odometry age that stops the robot, s. Default 0.5.
    pub odom_timeout: f64,
    /// Scan age that stops the robot, s; 0 = scans are optional. Default 1.0.
    pub scan_timeout: f64,
    /// The robot.
    pub robot: RobotConfig,
    /// The DWA.
    pub dwa: DwaConfig,
    /// The navigator.
    pub navigator: NavigatorConfig,
    /// The improved A* (method `astar-ga-dwa`).
    pub improved: ImprovedConfig,
    /// The global plan's costmap.
    pub costmap: CostmapConfig,
}

impl Default for NavParams {
    fn default() -> Self {
        Self {
            method: Method::AStarGaDwa.name().to_string(),
            profile: crate::nav::Profile::default(),
            weights: None,
            goal_tolerance: 0.5,
            local_resolution: 0.1,
            obstacle_inset: 0.0,
            allow_unknown: false,
            odom_timeout: 0.5,
            scan_timeout: 1.0,
            robot: RobotConfig::default(),
            dwa: DwaConfig::default(),
            navigator: NavigatorConfig::default(),
            improved: ImprovedConfig::default(),
            costmap: CostmapConfig::default(),
        }
    }
}

/// Why the parameters are not usable.
#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    /// Wrong name or type (the message names the key).
    #[error("parameters: {0}")]
    Parse(String),
    /// A value out of range (the parameter dotted, e.g. `dwa.max_speed`).
    #[error("parameter {0}")]
    Invalid(InvalidField),
    /// The weights file cannot be read.
    #[error("parameter `weights`: {0}")]
    Weights(#[from] crate::nav::WeightsError),
    /// The navigator refuses the settings.
    #[error("invalid navigator settings: {0}")]
    Navigator(String),
}

impl NavParams {
    /// Puts the resolved settings in (DWA, navigator, goal tolerance, local resolution).
    pub fn apply(&mut self, s: &crate::nav::robot::Resolved) {
        self.robot = s.robot.clone();
        self.dwa = s.dwa.clone();
        self.navigator = s.navigator;
        self.goal_tolerance = s.sim.goal_tolerance;
        self.local_resolution = s.sim.local_resolution;
        self.costmap = s.costmap;
    }

    /// The settings resolved for a map of `resolution` m/cell; `given` are the parameters set
    /// (dotted, `dwa.max_speed`); `goal_tolerance` and `local_resolution` are `sim.*` there.
    pub fn resolve(
        &self,
        resolution: f64,
        given: &crate::nav::robot::Given,
    ) -> Result<crate::nav::robot::Resolved, crate::nav::robot::RobotError> {
        let sim = crate::nav::robot::SimSettings {
            goal_tolerance: self.goal_tolerance,
            local_resolution: self.local_resolution,
            obstacle_inset: self.obstacle_inset,
            ..Default::default()
        };
        crate::nav::robot::resolve(&crate::nav::robot::Inputs {
            robot: &self.robot,
            dwa: &self.dwa,
            navigator: &self.navigator,
            sim,
            costmap: &self.costmap,
            resolution,
            profile: self.profile,
            given,
        })
    }

    /// Parses TOML text (the same keys as the parameters) and checks it.
    pub fn from_toml_str(text: &str) -> Result<Self, ParamError> {
        let value: toml::Value =
            toml::from_str(text).map_err(|e| ParamError::Parse(e.to_string()))?;
        Self::from_value(value)
    }

    /// Reads the settings from a TOML value (a table) and checks them.
    pub fn from_value(value: toml::Value) -> Result<Self, ParamError> {
        let p: NavParams = value
            .try_into()
            .map_err(|e: toml::de::Error| ParamError::Parse(e.message().to_string()))?;
        p.validate()?;
        Ok(p)
    }

    /// The method.
    pub fn method(&self) -> Result<Method, ParamError> {
        self.method.parse().map_err(|reason: String| {
            ParamError::Invalid(InvalidField::new("method", &self.method, reason))
        })
    }

    /// Checks every value; the error names the first parameter at fault.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.method()?;
        let invalid = |key: &'static str, value: f64, reason: &'static str| {
            ParamError::Invalid(InvalidField::new(key, value, reason))
        };
        for (key, v) in [
            ("goal_tolerance", self.goal_tolerance),
            ("local_resolution", self.local_resolution),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(key, v, "must be a positive number"));
            }
        }
        for (key, v) in [
            ("obstacle_inset", self.obstacle_inset),
            ("odom_timeout", self.odom_timeout),
            ("scan_timeout", self.scan_timeout),
            ("robot.radius", self.robot.radius),
            ("robot.sensor_range", self.robot.sensor_range),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(key, v, "must be a finite number >= 0"));
            }
        }
        if self.odom_timeout == 0.0 {
            return Err(invalid("odom_timeout", 0.0, "must be positive"));
        }
        self.dwa.validate().map_err(|e| match e {
            ConfigError::Invalid(f) => ParamError::Invalid(f.within("dwa")),
            other => ParamError::Parse(other.to_string()),
        })?;
        self.navigator
            .validate()
            .map_err(|f| ParamError::Invalid(f.within("navigator")))?;
        self.improved.validate().map_err(|e| match e {
            ImprovedConfigError::Invalid(f) => ParamError::Invalid(f.within("improved")),
            other => ParamError::Parse(other.to_string()),
        })?;
        // Checked against a map of the finest plausible resolution; the node resolves the
        // derived values again against the real map.
        let probe = crate::grid::OccupancyGrid::new(1, 1, 0.01)
            .map_err(|e| ParamError::Parse(e.to_string()))?;
        if let Err(crate::grid::CostmapError::Invalid(f)) =
            self.costmap.resolve(self.robot.radius, &probe)
        {
            return Err(ParamError::Invalid(f.within("costmap")));
        }
        Ok(())
    }
}

/// Overlays `top` on `base`: tables merge key by key, any other value of `top` replaces.
pub fn merge(base: &mut toml::Value, top: toml::Value) {
    match (base, top) {
        (toml::Value::Table(b), toml::Value::Table(t)) => {
            for (k, v) in t {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

/// A node's settings resolved: the parameters, which of them were set, the method and the
/// weights to use; it makes the navigator for each goal.
#[derive(Clone, Debug)]
pub struct NodeConfig {
    /// The parameters.
    pub params: NavParams,
    /// The parameters set (dotted keys; `goal_tolerance` as `sim.goal_tolerance`).
    pub given: crate::nav::robot::Given,
    /// The method.
    pub method: Method,
    /// The weights: from the weights file, else `dwa.weights` when given (for
    /// `astar-ga-dwa`), else the method's own.
    pub weights: Option<crate::local::DwaWeights>,
}

impl NodeConfig {
    /// Resolves the parameters given as a TOML value (the weights file is read here).
    pub fn from_value(value: toml::Value) -> Result<Self, ParamError> {
        let dwa_weights_given = value.get("dwa").and_then(|d| d.get("weights")).is_some();
        let mut given = match &value {
            toml::Value::Table(t) => crate::nav::robot::Given::from_table(t),
            _ => Default::default(),
        };
        for key in ["goal_tolerance", "local_resolution", "obstacle_inset"] {
            if value.get(key).is_some() {
                given.insert(&format!("sim.{key}"));
            }
        }
        let params = NavParams::from_value(value)?;
        let method = params.method()?;
        let weights = match &params.weights {
            Some(path) => Some(crate::nav::read_weights(path)?),
            None if dwa_weights_given && method == Method::AStarGaDwa => Some(params.dwa.weights),
            None => None,
        };
        Ok(Self {
            params,
            given,
            method,
            weights,
        })
    }

    /// A fresh navigator, replanning on the wall clock ([`ReplanClock::Wall`]) as a node does.
    pub fn navigator(&self) -> Result<Navigator, ParamError> {
        let mut spec = self.method.spec(self.weights);
        if self.method == Method::AStarGaDwa {
            spec.planner = PlannerConfig::Improved(self.params.improved);
        }
        if let PlannerConfig::Clearance { margin } = &mut spec.planner {
            *margin = self.params.navigator.mastar_margin;
        }
        Navigator::new(
            spec,
            self.params.navigator,
            self.params.dwa.clone(),
            self.params.robot.radius,
        )
        .map(|nav| {
            nav.with_profile(self.params.profile)
                .with_costmap(self.params.costmap)
                .with_replan_clock(ReplanClock::Wall)
        })
        .map_err(|e| ParamError::Navigator(e.to_string()))
    }
}

/// The points of a polyline with at most `spacing` metres between neighbours (every vertex
/// kept), as global planners publish dense paths.
///
/// ```
/// use fusionnav::node::densify;
/// let d = densify(&[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0)], 1.0);
/// assert_eq!(d, vec![(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 1.0)]);
/// ```
pub fn densify(points: &[(f64, f64)], spacing: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let Some(&first) = points.first() else {
        return out;
    };
    out.push(first);
    let spacing = if spacing.is_finite() && spacing > 0.0 {
        spacing
    } else {
        f64::INFINITY
    };
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let n = if len.is_finite() {
            ((len / spacing).ceil() as usize).clamp(1, 1_000_000)
        } else {
            1
        };
        for k in 1..=n {
            let f = k as f64 / n as f64;
            out.push((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_libraries() {
        let p = NavParams::from_toml_str("").unwrap();
        assert_eq!(p, NavParams::default());
        assert_eq!(p.dwa, DwaConfig::default());
        assert_eq!(p.dwa.control_period, 0.1);
        assert_eq!(p.robot.radius, 0.4);
        assert_eq!(p.method().unwrap(), Method::AStarGaDwa);
    }

    #[test]
    fn nested_tables_and_errors_name_the_key() {
        let p = NavParams::from_toml_str(
            "weights = \"w.toml\"\n[robot]\nradius = 0.1\n[navigator]\nd_th = 0.5\n[improved]\ninflation_radius_m = 0.2\n",
        )
        .unwrap();
        assert_eq!(p.robot.radius, 0.1);
        assert_eq!(p.navigator.d_th, 0.5);
        assert_eq!(p.improved.inflation_radius_m, 0.2);
        assert_eq!(p.weights, Some(PathBuf::from("w.toml")));
        let e = NavParams::from_toml_str("method = \"dwa\"").unwrap_err();
        assert!(e.to_string().contains("method"), "{e}");
        let e = NavParams::from_toml_str("[navigator]\nd_th = -1.0").unwrap_err();
        assert!(e.to_string().contains("navigator.d_th"), "{e}");
        let e = NavParams::from_toml_str("goal_tolerance = 0").unwrap_err();
        assert!(e.to_string().contains("goal_tolerance"), "{e}");
        let e = NavParams::from_toml_str("[robot]\nradius = \"big\"").unwrap_err();
        assert!(
            e.to_string().contains("radius") || e.to_string().contains("string"),
            "{e}"
        );
    }

    #[test]
    fn merging_overlays_tables() {
        let mut base: toml::Value =
            toml::from_str("method = \"astar-dwa\"\n[dwa]\nmax_speed = 1.0\nmin_speed = 0.0\n")
                .unwrap();
        let top: toml::Value = toml::from_str("[dwa]\nmax_speed = 2.0\n").unwrap();
        merge(&mut base, top);
        let p = NavParams::from_value(base).unwrap();
        assert_eq!((p.method.as_str(), p.dwa.max_speed), ("astar-dwa", 2.0));
    }
}
