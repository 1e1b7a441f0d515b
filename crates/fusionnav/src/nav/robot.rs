//! The robot model, and the defaults that follow from it and the map.
//!
//! [`RobotConfig`] (a scenario's `[robot]` table, the ROS node's `~robot/*`) holds the robot:
//! its size and its limits, with Nav2's DWB names where the concept is the same. [`resolve`]
//! turns it, the map's resolution and the settings of `[dwa]`, `[navigator]` and `[sim]` into
//! the values a run uses, each with where it came from ([`Source`]): a value the file (or the
//! caller) set is kept; in [`Profile::Robust`] every other distance is *derived* from the robot
//! and the map by the formulas below; in [`Profile::Paper`] it keeps its default (the paper's
//! 1 m-cell values). This is the one place those formulas live.
//!
//! # The robot's limits
//! `max_vel_x`, `min_vel_x`, `max_vel_theta`, `acc_lim_x`, `acc_lim_theta` are the same limits as
//! `[dwa]`'s older `max_speed`, `min_speed`, `max_yaw_rate_deg`, `max_accel`,
//! `max_yaw_accel_deg` (degrees there, radians here): give either name; giving both with
//! different values is an error naming both. Unset, they are Table 8's (3 m/s, 0, 40 deg/s,
//! 0.3 m/s², 100 deg/s²). `rotate_in_place` is `[navigator]`'s; `can_reverse = true` without a
//! `min_vel_x` allows reversing at a quarter of `max_vel_x`. With a `footprint` and no `radius`,
//! the radius is the footprint's circumscribed radius (the simulator and the DWA model the robot
//! as a disc; the inscribed radius is reported for the costmap).
//!
//! # Derived defaults (robust profile)
//! `r` robot radius, `res` map resolution, `v`, `v_min`, `a`, `w`, `alpha` the limits above,
//! `dt` the control period, `l` the local map's cell (`res / k`, `k = max(1, round(res /
//! local_resolution))`, as [`Knowledge`](super::Knowledge) splits cells), `R` the collision
//! radius. Each formula is also the text of its [`Source::Derived`].
//!
//! | value | formula | why |
//! |---|---|---|
//! | `sim.local_resolution` | `min(res, max(r / 4, res / 10))` | four local cells across the robot's radius, never coarser than the map nor finer than a tenth of its cell (the cost of the local map) |
//! | `dwa.collision_radius` | `r + obstacle_inset + sqrt(2) l` | the distance field reads cell centres: up to a cell diagonal of error |
//! | `dwa.moving_collision_radius` | `r + l` (`R` derived), `max(r, R - obstacle_inset)` (`R` given) | a mover is a true disc whose distance is exact: neither the inset added back for the shrunk cells nor the distance field's cell-centre term is kept from it, one local cell is, for the tracker's lag (on 1 m cells with the paper's inset, 0.2 m instead of 0.74 m for the 0.1 m robot); a given `R` is kept, less the inset |
//! | `dwa.clearance_cap` | `2 R` | Table 8's ratio (1.3 = 2 x 0.65), the MATLAB code's cap |
//! | `dwa.speed_resolution` | `min(2 a dt, v - v_min) / 10` | ten steps across the dynamic window |
//! | `dwa.yaw_rate_resolution_deg` | `min(2 alpha dt, 2 w) / 20` | twenty steps across it (Table 8's 1 deg/s for Table 8's robot) |
//! | `navigator.d_th` | `max(2 r, res)` | a robot diameter, at least a cell (the paper's 1 m on 1 m cells) |
//! | `navigator.lookahead` | `2 d_th` | the paper's two cells for one |
//! | `dwa.predict_time` | `max(lookahead / v, min(v / a, 3 s))` | a rollout at full speed ends at the look-ahead point, not past it (the heading term scores a rollout's end: with a closer sub-goal every fast rollout points away from it and the robot crawls, then stops, in open space), and lasts the time to stop from full speed, up to Table 8's 3 s (beyond, V_a's stopping check covers it) |
//! | `navigator.mastar_margin` | `max(2 r, res)` | M-A*-DWA keeps a robot diameter from obstacles (1 m on 1 m cells) |
//! | `navigator.regulated_linear_scaling_min_radius` | `max(2 r, res)` | a corner may swing out by a robot diameter |
//! | `navigator.min_approach_linear_velocity` | `v / 10` | Nav2's 0.05 m/s for its 0.5 m/s robot |
//! | `navigator.recovery.required_movement_radius` | `max(r, res / 2)` | Nav2's 0.5 m for a 0.5 m robot; half a cell at least |
//! | `sim.goal_tolerance` | `max(r, res / 2)` | within a robot radius (the paper's 0.5 on 1 m cells) |
//! | `sim.stuck_distance` | `max(r / 4, res / 10)` | progress of a quarter radius |
//! | `sim.stuck_time` | `3 movement_time_allowance` | room for the progress checker to fire twice and a recovery to act |
//! | `costmap.inscribed_radius` | `r_i` | the robot's inscribed radius (the disc's without a footprint) |
//! | `costmap.inflation_radius` | `r_i + min(max(2 r, 3 res), ln(252) / k)` | graded cost one robot diameter past the inscribed radius (0.66 m for the TurtleBot3 Waffle, r = 0.22 m, of Nav2's default parameters, which set 0.55 m; 0.315 m for a Burger), at least three cells so that coarse maps still grade it, and never past where `252 exp(-k d)` has fallen below one (`k` = `cost_scaling_factor`: beyond, every cost is 0 anyway) |
//!
//! ```
//! use fusionnav::nav::robot::{resolve, Given, Inputs, RobotConfig, SimSettings};
//! use fusionnav::nav::{NavigatorConfig, Profile};
//! use fusionnav::local::DwaConfig;
//! use fusionnav::grid::CostmapConfig;
//! // A TurtleBot3 Burger on a 0.05 m map, given only its size and limits.
//! let given = Given::from_toml_str("[robot]\nradius = 0.105\nmax_vel_x = 0.22\nmax_vel_theta = 2.84\nacc_lim_x = 2.5\nacc_lim_theta = 3.2\n").unwrap();
//! let robot: RobotConfig = toml::from_str("radius = 0.105\nmax_vel_x = 0.22\nmax_vel_theta = 2.84\nacc_lim_x = 2.5\nacc_lim_theta = 3.2").unwrap();
//! let r = resolve(&Inputs {
//!     robot: &robot,
//!     dwa: &DwaConfig::default(),
//!     navigator: &NavigatorConfig::default(),
//!     sim: SimSettings::default(),
//!     costmap: &CostmapConfig::default(),
//!     resolution: 0.05,
//!     profile: Profile::Robust,
//!     given: &given,
//! })
//! .unwrap();
//! assert_eq!(r.dwa.max_speed, 0.22);
//! assert!((r.navigator.d_th - 0.21).abs() < 1e-12); // 2 r
//! assert_eq!(r.entry("navigator.d_th").unwrap().source.to_string(), "derived: max(2 r, res)");
//! assert_eq!(r.entry("robot.max_vel_x").unwrap().source.to_string(), "file");
//! ```

use super::navigator::NavigatorConfig;
use super::profile::Profile;
use crate::config::InvalidField;
use crate::geom::point_segment_distance;
use crate::grid::costmap::{DEFAULT_COST_SCALING_FACTOR, DEFAULT_INFLATION_RADIUS};
use crate::grid::CostmapConfig;
use crate::local::{ConfigError, DwaConfig};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fmt;

/// The robot, the `[robot]` table of a scenario (`~robot/*` on the ROS node). SI units; every
/// field optional in TOML, unknown keys rejected.
///
/// ```
/// use fusionnav::nav::robot::RobotConfig;
/// let r: RobotConfig = toml::from_str("radius = 0.105\nmax_vel_x = 0.22").unwrap();
/// assert_eq!((r.radius, r.max_vel_x, r.acc_lim_x), (0.105, Some(0.22), None));
/// assert!(toml::from_str::<RobotConfig>("max_speed = 1").is_err());
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotConfig {
    /// Radius of the robot's disc, m (Nav2's `robot_radius`), for collisions with the true world
    /// and every derived distance. Default 0.4 (with Table 8's 0.65 m collision radius, a 0.25 m
    /// margin); with a `footprint` and no radius, its circumscribed radius.
    pub radius: f64,
    /// Footprint polygon, m, in the robot's frame (x forward), as Nav2's `footprint`: at least
    /// three `[x, y]` vertices. Optional.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub footprint: Option<Vec<[f64; 2]>>,
    /// Range of the sensor, m. Default 5.0 (a small 2-D lidar; the paper gives none).
    pub sensor_range: f64,
    /// Noise on the positions of moving obstacles as seen, m: each coordinate gets a uniform
    /// error in `[-sensor_noise, sensor_noise]` from the seeded generator. Default 0 (off).
    pub sensor_noise: f64,
    /// Fastest forward speed, m/s (Nav2 DWB `max_vel_x`; `[dwa] max_speed`). Default 3.0 (Table 8).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_vel_x: Option<f64>,
    /// Slowest speed, m/s, negative to reverse (DWB `min_vel_x`; `[dwa] min_speed`). Default 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_vel_x: Option<f64>,
    /// Fastest yaw rate, rad/s (DWB `max_vel_theta`; `[dwa] max_yaw_rate_deg`). Default 40 deg/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_vel_theta: Option<f64>,
    /// Linear acceleration and deceleration limit, m/s² (DWB `acc_lim_x`; `[dwa] max_accel`).
    /// Default 0.3 (Table 8).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acc_lim_x: Option<f64>,
    /// Yaw acceleration limit, rad/s² (DWB `acc_lim_theta`; `[dwa] max_yaw_accel_deg`).
    /// Default 100 deg/s².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acc_lim_theta: Option<f64>,
    /// Whether the robot can turn on the spot (`[navigator] rotate_in_place`). Default true.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotate_in_place: Option<bool>,
    /// Whether the robot can drive backwards; `true` without `min_vel_x` gives
    /// `min_vel_x = -max_vel_x / 4`. Default: whether `min_vel_x < 0`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub can_reverse: Option<bool>,
}

impl Default for RobotConfig {
    fn default() -> Self {
        Self {
            radius: 0.4,
            footprint: None,
            sensor_range: 5.0,
            sensor_noise: 0.0,
            max_vel_x: None,
            min_vel_x: None,
            max_vel_theta: None,
            acc_lim_x: None,
            acc_lim_theta: None,
            rotate_in_place: None,
            can_reverse: None,
        }
    }
}

impl RobotConfig {
    /// Checks the fields; the error names the first one at fault (as `robot.<key>`).
    ///
    /// ```
    /// use fusionnav::nav::robot::RobotConfig;
    /// let r = RobotConfig { max_vel_x: Some(-1.0), ..RobotConfig::default() };
    /// assert!(r.validate().unwrap_err().to_string().contains("robot.max_vel_x"));
    /// ```
    pub fn validate(&self) -> Result<(), RobotError> {
        let bad = |field: &'static str, value: f64, reason: &'static str| {
            RobotError::Invalid(InvalidField::new(field, value, reason))
        };
        for (field, v) in [
            ("robot.radius", self.radius),
            ("robot.sensor_range", self.sensor_range),
            ("robot.sensor_noise", self.sensor_noise),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(field, v, "must be a finite number >= 0"));
            }
        }
        for (field, v) in [
            ("robot.max_vel_x", self.max_vel_x),
            ("robot.max_vel_theta", self.max_vel_theta),
            ("robot.acc_lim_x", self.acc_lim_x),
            ("robot.acc_lim_theta", self.acc_lim_theta),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(field, v, "must be a positive finite number"));
                }
            }
        }
        if let Some(v) = self.min_vel_x {
            if !(v.is_finite() && v <= 0.0 && v >= -self.max_vel_x.unwrap_or(f64::INFINITY)) {
                return Err(bad(
                    "robot.min_vel_x",
                    v,
                    "must lie in [-max_vel_x, 0] (negative to reverse)",
                ));
            }
            if self.can_reverse == Some(false) && v < 0.0 {
                return Err(bad(
                    "robot.min_vel_x",
                    v,
                    "is negative but can_reverse = false",
                ));
            }
        }
        if let Some(fp) = &self.footprint {
            if fp.len() < 3 {
                return Err(RobotError::Invalid(InvalidField::new(
                    "robot.footprint",
                    format!("{} vertices", fp.len()),
                    "needs at least three [x, y] vertices",
                )));
            }
            if let Some(p) = fp.iter().find(|p| !(p[0].is_finite() && p[1].is_finite())) {
                return Err(RobotError::Invalid(InvalidField::new(
                    "robot.footprint",
                    format!("[{}, {}]", p[0], p[1]),
                    "vertices must be finite",
                )));
            }
        }
        Ok(())
    }

    /// The footprint's circumscribed radius (largest vertex distance from the centre), m.
    pub fn circumscribed_radius(&self) -> Option<f64> {
        let fp = self.footprint.as_ref()?;
        Some(fp.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max))
    }

    /// The footprint's inscribed radius (distance from the centre to the nearest edge), m; the
    /// disc radius without a footprint.
    ///
    /// ```
    /// use fusionnav::nav::robot::RobotConfig;
    /// let r = RobotConfig { footprint: Some(vec![[0.2, 0.1], [-0.2, 0.1], [-0.2, -0.1], [0.2, -0.1]]), ..RobotConfig::default() };
    /// assert!((r.inscribed_radius() - 0.1).abs() < 1e-12);
    /// assert!((r.circumscribed_radius().unwrap() - 0.05f64.sqrt()).abs() < 1e-12);
    /// ```
    pub fn inscribed_radius(&self) -> f64 {
        let Some(fp) = self.footprint.as_ref().filter(|f| f.len() >= 3) else {
            return self.radius;
        };
        let mut best = f64::INFINITY;
        for (i, a) in fp.iter().enumerate() {
            let b = fp[(i + 1) % fp.len()];
            best = best.min(point_segment_distance(
                (0.0, 0.0),
                (a[0], a[1]),
                (b[0], b[1]),
            ));
        }
        best
    }

    /// Sets `radius` to the footprint's circumscribed radius when a footprint is given and the
    /// radius is not (`radius_given`); what a scenario does after reading `[robot]`.
    pub fn apply_footprint(&mut self, radius_given: bool) {
        if !radius_given {
            if let Some(r) = self.circumscribed_radius() {
                self.radius = r;
            }
        }
    }
}

/// Why a robot or its resolved settings are not usable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RobotError {
    /// A value out of range (the key dotted, e.g. `robot.max_vel_x`).
    #[error("{0}")]
    Invalid(InvalidField),
    /// Two names of the same limit set to different values.
    #[error("`{a}` = {va} and `{b}` = {vb} set the same limit; give one")]
    Conflict {
        /// The `[robot]` key.
        a: &'static str,
        /// Its value.
        va: f64,
        /// The older `[dwa]` / `[navigator]` key.
        b: &'static str,
        /// Its value.
        vb: f64,
    },
    /// A resolved DWA setting is invalid.
    #[error("resolved DWA settings: {0}")]
    Dwa(#[from] ConfigError),
    /// A resolved navigator setting is invalid.
    #[error("resolved navigator setting {0}")]
    Navigator(InvalidField),
}

/// The keys a settings file gave, dotted (`robot.radius`, `dwa.max_speed`,
/// `navigator.recovery.required_movement_radius`): what makes a value's source `file`.
///
/// ```
/// use fusionnav::nav::robot::Given;
/// let g = Given::from_toml_str("[dwa]\nmax_speed = 1\n[dwa.weights]\nheading = 1\n").unwrap();
/// assert!(g.contains("dwa.max_speed") && g.contains("dwa.weights.heading"));
/// assert!(!g.contains("dwa.min_speed"));
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Given(BTreeSet<String>);

impl Given {
    /// The keys of a TOML table, nested tables flattened with dots.
    pub fn from_table(table: &toml::Table) -> Self {
        fn walk(prefix: &str, t: &toml::Table, out: &mut BTreeSet<String>) {
            for (k, v) in t {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                match v {
                    toml::Value::Table(sub) => walk(&key, sub, out),
                    _ => {
                        out.insert(key);
                    }
                }
            }
        }
        let mut out = BTreeSet::new();
        walk("", table, &mut out);
        Self(out)
    }

    /// [`from_table`](Self::from_table) of TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, toml::de::Error> {
        Ok(Self::from_table(&text.parse::<toml::Table>()?))
    }

    /// Whether the file gave this dotted key.
    pub fn contains(&self, key: &str) -> bool {
        self.0.contains(key)
    }

    /// The keys under `table` (`radius` for `robot.radius`), in order.
    pub fn under<'a>(&'a self, table: &'a str) -> impl Iterator<Item = &'a str> + 'a {
        self.0.iter().filter_map(move |k| {
            k.strip_prefix(table)
                .and_then(|rest| rest.strip_prefix('.'))
        })
    }

    /// Adds a key (a value set by other means, e.g. a ROS parameter).
    pub fn insert(&mut self, key: &str) {
        self.0.insert(key.to_string());
    }
}

/// Where a resolved value came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    /// The built-in default (for the paper profile, the paper's value).
    Default,
    /// Derived from the robot and the map by this formula.
    Derived(&'static str),
    /// Given in the file under this key (the value's own key, or an older name of it).
    File(&'static str),
    /// Set by the caller in code (differs from the default, not in any file).
    Set,
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Source::Default => f.write_str("default"),
            Source::Derived(formula) => write!(f, "derived: {formula}"),
            Source::File(_) => f.write_str("file"),
            Source::Set => f.write_str("set"),
        }
    }
}

/// One resolved value.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// Its key, dotted as in a scenario file (`costmap.inflation_radius` for the costmap's).
    pub key: &'static str,
    /// The value as printed.
    pub value: String,
    /// Where it came from.
    pub source: Source,
}

/// The `[sim]` settings that [`resolve`] may derive (the rest of `[sim]` is not a distance).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimSettings {
    /// Goal tolerance, m.
    pub goal_tolerance: f64,
    /// Stuck time, s.
    pub stuck_time: f64,
    /// Stuck distance, m.
    pub stuck_distance: f64,
    /// Local map cell size asked for, m.
    pub local_resolution: f64,
    /// Obstacle inset on the local map, m (never derived; it enters the collision radius).
    pub obstacle_inset: f64,
}

impl Default for SimSettings {
    /// `SimConfig::default()`'s values (0.5 m, 30 s, 0.1 m, 0.1 m, 0 m).
    fn default() -> Self {
        Self {
            goal_tolerance: 0.5,
            stuck_time: 30.0,
            stuck_distance: 0.1,
            local_resolution: 0.1,
            obstacle_inset: 0.0,
        }
    }
}

/// What [`resolve`] works on.
#[derive(Clone, Copy, Debug)]
pub struct Inputs<'a> {
    /// The robot (`radius` already from the footprint, see [`RobotConfig::apply_footprint`]).
    pub robot: &'a RobotConfig,
    /// The DWA settings as read (defaults filled in).
    pub dwa: &'a DwaConfig,
    /// The navigator settings as read.
    pub navigator: &'a NavigatorConfig,
    /// The `[sim]` settings as read.
    pub sim: SimSettings,
    /// The costmap settings as read (`[costmap]`, `~costmap/*`).
    pub costmap: &'a CostmapConfig,
    /// The map's resolution, m per cell.
    pub resolution: f64,
    /// The behaviour profile: only [`Profile::Robust`] derives.
    pub profile: Profile,
    /// The keys the file gave.
    pub given: &'a Given,
}

/// The values a run uses, each in [`entries`](Self::entries) with its source.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    /// The robot, every limit filled in.
    pub robot: RobotConfig,
    /// The DWA settings (limits from the robot).
    pub dwa: DwaConfig,
    /// The navigator settings.
    pub navigator: NavigatorConfig,
    /// The derived `[sim]` settings.
    pub sim: SimSettings,
    /// Inflation radius for the costmap, m (Nav2's `inflation_radius`).
    pub inflation_radius: f64,
    /// Inscribed radius of the robot, m (the footprint's, else the disc's).
    pub inscribed_radius: f64,
    /// The costmap settings with `inscribed_radius`, `cost_scaling_factor` and
    /// `inflation_radius` filled in (what the navigator's costmap is built with).
    pub costmap: CostmapConfig,
    /// Every value with where it came from, in the order of the module docs.
    pub entries: Vec<Entry>,
}

impl Resolved {
    /// The entry of a key.
    pub fn entry(&self, key: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.key == key)
    }

    /// The entries as an aligned text table: `key  value  source`, one per line.
    pub fn table(&self) -> String {
        let kw = self.entries.iter().map(|e| e.key.len()).max().unwrap_or(0);
        let vw = self
            .entries
            .iter()
            .map(|e| e.value.len())
            .max()
            .unwrap_or(0);
        let mut s = String::new();
        for e in &self.entries {
            s.push_str(&format!("{:<kw$}  {:<vw$}  {}\n", e.key, e.value, e.source));
        }
        s
    }
}

/// The local map's actual cell size for a requested one, as
/// [`Knowledge::new`](super::Knowledge::new) splits map cells: `res / max(1, round(res / l))`.
pub fn local_cell(resolution: f64, local_resolution: f64) -> f64 {
    let k = if local_resolution.is_finite() && local_resolution > 0.0 {
        (resolution / local_resolution).round().clamp(1.0, 1000.0)
    } else {
        1.0
    };
    resolution / k
}

/// Formulas, as printed in the sources (one place; the module docs' table says the same).
pub mod formula {
    /// `sim.local_resolution`.
    pub const LOCAL_RESOLUTION: &str = "min(res, max(r / 4, res / 10))";
    /// `dwa.collision_radius`.
    pub const COLLISION_RADIUS: &str = "r + obstacle_inset + sqrt(2) l";
    /// `dwa.moving_collision_radius`.
    pub const MOVING_COLLISION_RADIUS: &str =
        "r + l (R derived), max(r, R - obstacle_inset) (R given)";
    /// `dwa.clearance_cap`.
    pub const CLEARANCE_CAP: &str = "2 R";
    /// `dwa.speed_resolution`.
    pub const SPEED_RESOLUTION: &str = "min(2 a dt, v - v_min) / 10";
    /// `dwa.yaw_rate_resolution_deg`.
    pub const YAW_RATE_RESOLUTION: &str = "min(2 alpha dt, 2 w) / 20";
    /// `navigator.d_th`.
    pub const D_TH: &str = "max(2 r, res)";
    /// `navigator.lookahead`.
    pub const LOOKAHEAD: &str = "2 d_th";
    /// `dwa.predict_time`.
    pub const PREDICT_TIME: &str = "max(lookahead / v, min(v / a, 3 s))";
    /// `navigator.mastar_margin`.
    pub const MASTAR_MARGIN: &str = "max(2 r, res)";
    /// `navigator.regulated_linear_scaling_min_radius`.
    pub const MIN_RADIUS: &str = "max(2 r, res)";
    /// `navigator.min_approach_linear_velocity`.
    pub const MIN_APPROACH: &str = "v / 10";
    /// `navigator.recovery.required_movement_radius`.
    pub const MOVEMENT_RADIUS: &str = "max(r, res / 2)";
    /// `sim.goal_tolerance`.
    pub const GOAL_TOLERANCE: &str = "max(r, res / 2)";
    /// `sim.stuck_distance`.
    pub const STUCK_DISTANCE: &str = "max(r / 4, res / 10)";
    /// `sim.stuck_time`.
    pub const STUCK_TIME: &str = "3 movement_time_allowance";
    /// `costmap.inflation_radius`.
    pub const INFLATION_RADIUS: &str = "r_i + min(max(2 r, 3 res), ln(252) / k)";
    /// `robot.radius` from a footprint.
    pub const RADIUS: &str = "circumscribed radius of footprint";
    /// `robot.min_vel_x` from `can_reverse = true`.
    pub const MIN_VEL_X: &str = "-max_vel_x / 4";
}

/// Collects entries and knows the profile and the file's keys.
struct Book<'a> {
    given: &'a Given,
    derive: bool,
    entries: Vec<Entry>,
}

impl Book<'_> {
    /// The source of a value that is not derived: `file` when the file gave `key`, `set` when it
    /// differs from `default`, else `default`.
    fn plain(&self, key: &'static str, value: f64, default: f64) -> Source {
        if self.given.contains(key) {
            Source::File(key)
        } else if value != default {
            Source::Set
        } else {
            Source::Default
        }
    }

    /// A value that the robust profile derives: kept when set, else `derived()` (robust) or
    /// `value` (paper). Records and returns it.
    fn num(
        &mut self,
        key: &'static str,
        value: f64,
        default: f64,
        formula: &'static str,
        derived: impl FnOnce() -> f64,
    ) -> f64 {
        let mut source = self.plain(key, value, default);
        let mut v = value;
        if source == Source::Default && self.derive {
            v = derived();
            source = Source::Derived(formula);
        }
        self.push(key, fmt_num(v), source);
        v
    }

    fn push(&mut self, key: &'static str, value: String, source: Source) {
        self.entries.push(Entry { key, value, source });
    }
}

/// Prints a number without binary noise (up to 6 significant decimals).
fn fmt_num(v: f64) -> String {
    let s = format!("{:.6}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// One robot limit given in `[robot]` (SI) and/or under an older name (`scale` converts that
/// one to SI). Returns the value (in SI) and its source.
fn limit(
    book: &Book,
    robot_key: &'static str,
    robot_value: Option<f64>,
    old_key: &'static str,
    old_value: f64,
    old_default: f64,
    scale: f64,
) -> Result<(f64, Source), RobotError> {
    let old = book.plain(old_key, old_value, old_default);
    match (robot_value, old) {
        (Some(v), Source::Default) => Ok((v, Source::File(robot_key))),
        (Some(v), _) if (v - old_value * scale).abs() > 1e-9 * v.abs().max(1.0) => {
            Err(RobotError::Conflict {
                a: robot_key,
                va: v,
                b: old_key,
                vb: old_value,
            })
        }
        (Some(v), _) => Ok((v, Source::File(robot_key))),
        (None, source) => Ok((old_value * scale, source)),
    }
}

/// The derived `costmap.inflation_radius` (m): `r_i + min(max(2 r, 3 res), ln(252) / k)` for
/// the inscribed radius `r_i`, the robot radius `r`, the map's resolution `res` and the
/// `cost_scaling_factor` `k` (see the [module docs](self); `k = 0`, no decay, drops the cap).
///
/// ```
/// use fusionnav::nav::robot::inflation_radius;
/// // A TurtleBot3 Burger on a 0.05 m map: a diameter past its radius.
/// assert!((inflation_radius(0.105, 0.105, 0.05, 3.0) - 0.315).abs() < 1e-12);
/// // Table 8's robot on 1 m cells: three cells, capped where the cost reaches 0.
/// assert!((inflation_radius(0.4, 0.4, 1.0, 3.0) - (0.4 + 252f64.ln() / 3.0)).abs() < 1e-12);
/// ```
pub fn inflation_radius(inscribed: f64, radius: f64, resolution: f64, k: f64) -> f64 {
    let band = (2.0 * radius).max(3.0 * resolution);
    let cap = if k > 0.0 {
        (f64::from(crate::grid::costmap::MAX_NON_OBSTACLE)).ln() / k
    } else {
        f64::INFINITY
    };
    inscribed + band.min(cap)
}

/// Resolves every setting of a run (see the [module docs](self)): the robot's limits from
/// `[robot]` or their older `[dwa]` names, then, in the robust profile, every distance not set
/// from its formula. The paper profile changes nothing: each value is the one read.
///
/// Fails when two names of a limit disagree, or a resolved setting is out of range.
pub fn resolve(inp: &Inputs) -> Result<Resolved, RobotError> {
    inp.robot.validate()?;
    let mut book = Book {
        given: inp.given,
        derive: inp.profile == Profile::Robust,
        entries: Vec::new(),
    };
    let mut robot = inp.robot.clone();
    let mut dwa = inp.dwa.clone();
    let mut nav = *inp.navigator;
    let res = inp.resolution;
    // The robot, its limits written into the DWA and the navigator.
    let (r, inscribed) = robot_radius(&mut book, &robot);
    let (v, v_min) = speed_limits(&mut book, &robot, &dwa)?;
    let (w, a, alpha) = turn_and_acceleration_limits(&mut book, &robot, &dwa)?;
    let rip = rotate_in_place(&mut book, &robot, &nav)?;
    let body = Body {
        r,
        res,
        v,
        v_min,
        w,
        a,
        alpha,
    };
    apply_limits(&mut book, &mut robot, &mut dwa, &mut nav, body, rip);
    let local = local_map_and_dwa(&mut book, inp, &mut dwa, body);
    let allowance = navigator_distances(&mut book, &mut nav, &mut dwa, body);
    let sim = judge(&mut book, inp, body, local, allowance);
    let (costmap, inflation_radius) = global_costmap(&mut book, inp, body);
    dwa.validate()?;
    nav.validate().map_err(RobotError::Navigator)?;
    Ok(Resolved {
        robot,
        dwa,
        navigator: nav,
        sim,
        inflation_radius,
        inscribed_radius: inscribed,
        costmap,
        entries: book.entries,
    })
}

/// The robot's resolved size and limits (SI) and the map's resolution: what the distances of
/// [`resolve`] derive from.
#[derive(Clone, Copy)]
struct Body {
    /// `robot.radius`, m.
    r: f64,
    /// The map's resolution, m per cell.
    res: f64,
    /// `robot.max_vel_x`, m/s.
    v: f64,
    /// `robot.min_vel_x`, m/s.
    v_min: f64,
    /// `robot.max_vel_theta`, rad/s.
    w: f64,
    /// `robot.acc_lim_x`, m/s².
    a: f64,
    /// `robot.acc_lim_theta`, rad/s².
    alpha: f64,
}

/// Degrees to radians.
const DEG: f64 = std::f64::consts::PI / 180.0;

/// `robot.radius` (and the footprint's inscribed radius): (radius, inscribed radius).
fn robot_radius(book: &mut Book, robot: &RobotConfig) -> (f64, f64) {
    let r = robot.radius;
    let radius_source = if book.given.contains("robot.radius") {
        Source::File("robot.radius")
    } else if robot.footprint.is_some() {
        Source::Derived(formula::RADIUS)
    } else {
        book.plain("robot.radius", r, RobotConfig::default().radius)
    };
    book.push("robot.radius", fmt_num(r), radius_source);
    let inscribed = robot.inscribed_radius();
    if robot.footprint.is_some() {
        book.push(
            "robot.inscribed_radius",
            fmt_num(inscribed),
            Source::Derived("inscribed radius of footprint"),
        );
    }
    (r, inscribed)
}

/// `robot.max_vel_x` and `robot.min_vel_x` (negative by the formula when the robot can reverse
/// and no minimum is given).
fn speed_limits(
    book: &mut Book,
    robot: &RobotConfig,
    dwa: &DwaConfig,
) -> Result<(f64, f64), RobotError> {
    let dd = DwaConfig::default();
    let (v, s) = limit(
        book,
        "robot.max_vel_x",
        robot.max_vel_x,
        "dwa.max_speed",
        dwa.max_speed,
        dd.max_speed,
        1.0,
    )?;
    book.push("robot.max_vel_x", fmt_num(v), s);
    let (mut v_min, mut s_min) = limit(
        book,
        "robot.min_vel_x",
        robot.min_vel_x,
        "dwa.min_speed",
        dwa.min_speed,
        dd.min_speed,
        1.0,
    )?;
    if robot.can_reverse == Some(true) && s_min == Source::Default {
        v_min = -v / 4.0;
        s_min = Source::Derived(formula::MIN_VEL_X);
    }
    if robot.can_reverse == Some(false) && v_min < 0.0 {
        return Err(RobotError::Invalid(InvalidField::new(
            "robot.can_reverse",
            "false",
            "but the minimum speed (dwa.min_speed) is negative",
        )));
    }
    book.push("robot.min_vel_x", fmt_num(v_min), s_min);
    Ok((v, v_min))
}

/// `robot.max_vel_theta`, `robot.acc_lim_x` and `robot.acc_lim_theta` (angles in radians).
fn turn_and_acceleration_limits(
    book: &mut Book,
    robot: &RobotConfig,
    dwa: &DwaConfig,
) -> Result<(f64, f64, f64), RobotError> {
    let dd = DwaConfig::default();
    let (w, s) = limit(
        book,
        "robot.max_vel_theta",
        robot.max_vel_theta,
        "dwa.max_yaw_rate_deg",
        dwa.max_yaw_rate_deg,
        dd.max_yaw_rate_deg,
        DEG,
    )?;
    book.push("robot.max_vel_theta", fmt_num(w), s);
    let (a, s) = limit(
        book,
        "robot.acc_lim_x",
        robot.acc_lim_x,
        "dwa.max_accel",
        dwa.max_accel,
        dd.max_accel,
        1.0,
    )?;
    book.push("robot.acc_lim_x", fmt_num(a), s);
    let (alpha, s) = limit(
        book,
        "robot.acc_lim_theta",
        robot.acc_lim_theta,
        "dwa.max_yaw_accel_deg",
        dwa.max_yaw_accel_deg,
        dd.max_yaw_accel_deg,
        DEG,
    )?;
    book.push("robot.acc_lim_theta", fmt_num(alpha), s);
    Ok((w, a, alpha))
}

/// `robot.rotate_in_place`, which must agree with `navigator.rotate_in_place` when both are
/// given.
fn rotate_in_place(
    book: &mut Book,
    robot: &RobotConfig,
    nav: &NavigatorConfig,
) -> Result<bool, RobotError> {
    let nd = NavigatorConfig::default();
    let nav_rip_given = book.given.contains("navigator.rotate_in_place")
        || nav.rotate_in_place != nd.rotate_in_place;
    let (rip, s) = match (robot.rotate_in_place, nav_rip_given) {
        (Some(x), true) if x != nav.rotate_in_place => {
            return Err(RobotError::Invalid(InvalidField::new(
                "robot.rotate_in_place",
                x.to_string(),
                "disagrees with navigator.rotate_in_place",
            )))
        }
        (Some(x), _) => (x, Source::File("robot.rotate_in_place")),
        (None, true) if book.given.contains("navigator.rotate_in_place") => (
            nav.rotate_in_place,
            Source::File("navigator.rotate_in_place"),
        ),
        (None, true) => (nav.rotate_in_place, Source::Set),
        (None, false) => (nav.rotate_in_place, Source::Default),
    };
    book.push("robot.rotate_in_place", rip.to_string(), s);
    Ok(rip)
}

/// `robot.can_reverse`, then the resolved limits written into the robot, the DWA (its older
/// names) and the navigator.
fn apply_limits(
    book: &mut Book,
    robot: &mut RobotConfig,
    dwa: &mut DwaConfig,
    nav: &mut NavigatorConfig,
    body: Body,
    rip: bool,
) {
    let Body {
        v,
        v_min,
        w,
        a,
        alpha,
        ..
    } = body;
    book.push(
        "robot.can_reverse",
        (v_min < 0.0).to_string(),
        match robot.can_reverse {
            Some(_) => Source::File("robot.can_reverse"),
            None => Source::Derived("min_vel_x < 0"),
        },
    );
    robot.max_vel_x = Some(v);
    robot.min_vel_x = Some(v_min);
    robot.max_vel_theta = Some(w);
    robot.acc_lim_x = Some(a);
    robot.acc_lim_theta = Some(alpha);
    robot.rotate_in_place = Some(rip);
    robot.can_reverse = Some(v_min < 0.0);
    dwa.max_speed = v;
    dwa.min_speed = v_min;
    dwa.max_yaw_rate_deg = w / DEG;
    dwa.max_accel = a;
    dwa.max_yaw_accel_deg = alpha / DEG;
    nav.rotate_in_place = rip;
}

/// The local map (`sim.local_resolution`, `sim.obstacle_inset`) and the DWA's distances and
/// resolutions; returns the local map's resolution.
fn local_map_and_dwa(book: &mut Book, inp: &Inputs, dwa: &mut DwaConfig, body: Body) -> f64 {
    let (dd, sd) = (DwaConfig::default(), SimSettings::default());
    let Body {
        r,
        res,
        v,
        v_min,
        w,
        a,
        alpha,
    } = body;
    let local = book.num(
        "sim.local_resolution",
        inp.sim.local_resolution,
        sd.local_resolution,
        formula::LOCAL_RESOLUTION,
        || res.min((r / 4.0).max(res / 10.0)),
    );
    let l = local_cell(res, local);
    let inset = inp.sim.obstacle_inset;
    book.push(
        "sim.obstacle_inset",
        fmt_num(inset),
        book.plain("sim.obstacle_inset", inset, sd.obstacle_inset),
    );
    let big_r = book.num(
        "dwa.collision_radius",
        dwa.collision_radius,
        dd.collision_radius,
        formula::COLLISION_RADIUS,
        || r + inset + std::f64::consts::SQRT_2 * l,
    );
    // Whether `R` is this derivation's own (and so its cell-centre term is known).
    let own_r = book.derive
        && book.plain(
            "dwa.collision_radius",
            dwa.collision_radius,
            dd.collision_radius,
        ) == Source::Default;
    dwa.collision_radius = big_r;
    let key = "dwa.moving_collision_radius";
    let (mover, source) = match dwa.moving_collision_radius {
        Some(m) if book.given.contains(key) => (Some(m), Source::File(key)),
        Some(m) => (Some(m), Source::Set),
        None if book.derive => (
            Some(if own_r { r + l } else { r.max(big_r - inset) }),
            Source::Derived(formula::MOVING_COLLISION_RADIUS),
        ),
        None => (None, Source::Default),
    };
    dwa.moving_collision_radius = mover;
    book.push(key, fmt_num(dwa.mover_radius()), source);
    dwa.clearance_cap = book.num(
        "dwa.clearance_cap",
        dwa.clearance_cap,
        dd.clearance_cap,
        formula::CLEARANCE_CAP,
        || 2.0 * big_r,
    );
    let dt = dwa.control_period;
    dwa.speed_resolution = book.num(
        "dwa.speed_resolution",
        dwa.speed_resolution,
        dd.speed_resolution,
        formula::SPEED_RESOLUTION,
        || (2.0 * a * dt).min(v - v_min) / 10.0,
    );
    dwa.yaw_rate_resolution_deg = book.num(
        "dwa.yaw_rate_resolution_deg",
        dwa.yaw_rate_resolution_deg,
        dd.yaw_rate_resolution_deg,
        formula::YAW_RATE_RESOLUTION,
        || (2.0 * alpha * dt).min(2.0 * w) / 20.0 / DEG,
    );
    local
}

/// The navigator's distances (and the DWA's `predict_time`, which follows its lookahead);
/// returns `navigator.recovery.movement_time_allowance`.
fn navigator_distances(
    book: &mut Book,
    nav: &mut NavigatorConfig,
    dwa: &mut DwaConfig,
    body: Body,
) -> f64 {
    let (dd, nd) = (DwaConfig::default(), NavigatorConfig::default());
    let Body { r, res, v, a, .. } = body;
    nav.d_th = book.num("navigator.d_th", nav.d_th, nd.d_th, formula::D_TH, || {
        (2.0 * r).max(res)
    });
    let d_th = nav.d_th;
    nav.lookahead = book.num(
        "navigator.lookahead",
        nav.lookahead,
        nd.lookahead,
        formula::LOOKAHEAD,
        || 2.0 * d_th,
    );
    let lookahead = nav.lookahead;
    dwa.predict_time = book.num(
        "dwa.predict_time",
        dwa.predict_time,
        dd.predict_time,
        formula::PREDICT_TIME,
        || (lookahead / v).max((v / a).min(dd.predict_time)),
    );
    nav.mastar_margin = book.num(
        "navigator.mastar_margin",
        nav.mastar_margin,
        nd.mastar_margin,
        formula::MASTAR_MARGIN,
        || (2.0 * r).max(res),
    );
    nav.regulated_linear_scaling_min_radius = book.num(
        "navigator.regulated_linear_scaling_min_radius",
        nav.regulated_linear_scaling_min_radius,
        nd.regulated_linear_scaling_min_radius,
        formula::MIN_RADIUS,
        || (2.0 * r).max(res),
    );
    nav.min_approach_linear_velocity = book.num(
        "navigator.min_approach_linear_velocity",
        nav.min_approach_linear_velocity,
        nd.min_approach_linear_velocity,
        formula::MIN_APPROACH,
        || v / 10.0,
    );
    nav.recovery.required_movement_radius = book.num(
        "navigator.recovery.required_movement_radius",
        nav.recovery.required_movement_radius,
        nd.recovery.required_movement_radius,
        formula::MOVEMENT_RADIUS,
        || r.max(res / 2.0),
    );
    let allowance = nav.recovery.movement_time_allowance;
    book.push(
        "navigator.recovery.movement_time_allowance",
        fmt_num(allowance),
        book.plain(
            "navigator.recovery.movement_time_allowance",
            allowance,
            nd.recovery.movement_time_allowance,
        ),
    );
    allowance
}

/// The episode's judge (`[sim]`'s goal tolerance and stuck rule), with the local map's settings.
fn judge(book: &mut Book, inp: &Inputs, body: Body, local: f64, allowance: f64) -> SimSettings {
    let sd = SimSettings::default();
    let Body { r, res, .. } = body;
    SimSettings {
        goal_tolerance: book.num(
            "sim.goal_tolerance",
            inp.sim.goal_tolerance,
            sd.goal_tolerance,
            formula::GOAL_TOLERANCE,
            || r.max(res / 2.0),
        ),
        stuck_time: book.num(
            "sim.stuck_time",
            inp.sim.stuck_time,
            sd.stuck_time,
            formula::STUCK_TIME,
            || 3.0 * allowance,
        ),
        stuck_distance: book.num(
            "sim.stuck_distance",
            inp.sim.stuck_distance,
            sd.stuck_distance,
            formula::STUCK_DISTANCE,
            || (r / 4.0).max(res / 10.0),
        ),
        local_resolution: local,
        obstacle_inset: inp.sim.obstacle_inset,
    }
}

/// The global plan's costmap (the navigator's rule for `enabled`: robust yes, paper no), every
/// value filled in; with its inflation radius.
fn global_costmap(book: &mut Book, inp: &Inputs, body: Body) -> (CostmapConfig, f64) {
    let Body { r, res, .. } = body;
    let cm = inp.costmap;
    book.push(
        "costmap.enabled",
        cm.enabled
            .unwrap_or(inp.profile == Profile::Robust)
            .to_string(),
        match cm.enabled {
            Some(_) => Source::File("costmap.enabled"),
            None => Source::Default,
        },
    );
    let costmap_inscribed = match cm.inscribed_radius {
        Some(x) => x,
        None => r,
    };
    book.push(
        "costmap.inscribed_radius",
        fmt_num(costmap_inscribed),
        match cm.inscribed_radius {
            Some(_) => Source::File("costmap.inscribed_radius"),
            None => Source::Derived("r"),
        },
    );
    let k = cm
        .cost_scaling_factor
        .unwrap_or(DEFAULT_COST_SCALING_FACTOR);
    book.push(
        "costmap.cost_scaling_factor",
        fmt_num(k),
        match cm.cost_scaling_factor {
            Some(_) => Source::File("costmap.cost_scaling_factor"),
            None => Source::Default,
        },
    );
    let (inflation_radius, source) = match cm.inflation_radius {
        Some(x) => (x, Source::File("costmap.inflation_radius")),
        None if book.derive => (
            inflation_radius(costmap_inscribed, r, res, k),
            Source::Derived(formula::INFLATION_RADIUS),
        ),
        None => (
            DEFAULT_INFLATION_RADIUS.max(costmap_inscribed),
            Source::Default,
        ),
    };
    book.push(
        "costmap.inflation_radius",
        fmt_num(inflation_radius),
        source,
    );
    let costmap = CostmapConfig {
        inscribed_radius: Some(costmap_inscribed),
        cost_scaling_factor: Some(k),
        inflation_radius: Some(inflation_radius),
        ..*cm
    };
    (costmap, inflation_radius)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TB3: &str = "radius = 0.105\nmax_vel_x = 0.22\nmax_vel_theta = 2.84\nacc_lim_x = 2.5\nacc_lim_theta = 3.2\n";

    /// Resolves `[robot]` text (plus other tables) on a map of `res` in `profile`.
    fn run(text: &str, res: f64, profile: Profile) -> Result<Resolved, RobotError> {
        let table: toml::Table = text.parse().unwrap();
        let given = Given::from_table(&table);
        let get = |k: &str| {
            table
                .get(k)
                .cloned()
                .unwrap_or(toml::Value::Table(Default::default()))
        };
        let mut robot: RobotConfig = get("robot").try_into().unwrap();
        robot.apply_footprint(given.contains("robot.radius"));
        let dwa: DwaConfig = get("dwa").try_into().unwrap();
        let navigator: NavigatorConfig = get("navigator").try_into().unwrap();
        let costmap: CostmapConfig = get("costmap").try_into().unwrap();
        resolve(&Inputs {
            robot: &robot,
            dwa: &dwa,
            navigator: &navigator,
            sim: SimSettings::default(),
            costmap: &costmap,
            resolution: res,
            profile,
            given: &given,
        })
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    fn derived(r: &Resolved, key: &str, formula: &'static str) {
        let e = r.entry(key).unwrap_or_else(|| panic!("no entry {key}"));
        assert_eq!(e.source, Source::Derived(formula), "{key}");
    }

    #[test]
    fn every_derived_default_follows_its_formula_for_a_turtlebot3() {
        let x = run(&format!("[robot]\n{TB3}"), 0.05, Profile::Robust).unwrap();
        let (r, res, v, v_min, a, w, alpha, dt): (f64, f64, f64, f64, f64, f64, f64, f64) =
            (0.105, 0.05, 0.22, 0.0, 2.5, 2.84, 3.2, 0.1);
        // l: min(res, max(r / 4, res / 10)) = 0.02625 asked, k = round(0.05 / 0.02625) = 2.
        let asked = res.min((r / 4.0f64).max(res / 10.0));
        assert!(close(x.sim.local_resolution, asked));
        derived(&x, "sim.local_resolution", formula::LOCAL_RESOLUTION);
        let l = 0.025;
        assert!(close(local_cell(res, asked), l));
        let big_r = r + 0.0 + 2f64.sqrt() * l;
        assert!(close(x.dwa.collision_radius, big_r));
        derived(&x, "dwa.collision_radius", formula::COLLISION_RADIUS);
        // No inset: movers are kept the robot's radius and one local cell.
        assert!(close(x.dwa.mover_radius(), r + l));
        derived(
            &x,
            "dwa.moving_collision_radius",
            formula::MOVING_COLLISION_RADIUS,
        );
        assert!(close(x.dwa.clearance_cap, 2.0 * big_r));
        derived(&x, "dwa.clearance_cap", formula::CLEARANCE_CAP);
        // The window (2 a dt = 0.5) is wider than the speed range: ten steps over 0.22.
        assert!(close(
            x.dwa.speed_resolution,
            (2.0 * a * dt).min(v - v_min) / 10.0
        ));
        assert!(close(x.dwa.speed_resolution, 0.022));
        derived(&x, "dwa.speed_resolution", formula::SPEED_RESOLUTION);
        let dw = (2.0 * alpha * dt).min(2.0 * w) / 20.0;
        assert!(close(x.dwa.yaw_rate_resolution_deg.to_radians(), dw));
        derived(
            &x,
            "dwa.yaw_rate_resolution_deg",
            formula::YAW_RATE_RESOLUTION,
        );
        assert!(close(x.navigator.d_th, 2.0 * r));
        derived(&x, "navigator.d_th", formula::D_TH);
        assert!(close(x.navigator.lookahead, 4.0 * r));
        derived(&x, "navigator.lookahead", formula::LOOKAHEAD);
        // max(lookahead / v, min(v / a, 3)): 0.42 / 0.22 = 1.909 s > 0.088 s.
        assert!(close(
            x.dwa.predict_time,
            (4.0 * r / v).max((v / a).min(3.0))
        ));
        assert!(close(x.dwa.predict_time, 0.42 / 0.22));
        derived(&x, "dwa.predict_time", formula::PREDICT_TIME);
        assert!(close(x.navigator.mastar_margin, 2.0 * r));
        derived(&x, "navigator.mastar_margin", formula::MASTAR_MARGIN);
        assert!(close(
            x.navigator.regulated_linear_scaling_min_radius,
            2.0 * r
        ));
        derived(
            &x,
            "navigator.regulated_linear_scaling_min_radius",
            formula::MIN_RADIUS,
        );
        assert!(close(x.navigator.min_approach_linear_velocity, v / 10.0));
        derived(
            &x,
            "navigator.min_approach_linear_velocity",
            formula::MIN_APPROACH,
        );
        assert!(close(x.navigator.recovery.required_movement_radius, r));
        derived(
            &x,
            "navigator.recovery.required_movement_radius",
            formula::MOVEMENT_RADIUS,
        );
        assert!(close(x.sim.goal_tolerance, r));
        derived(&x, "sim.goal_tolerance", formula::GOAL_TOLERANCE);
        assert!(close(x.sim.stuck_distance, r / 4.0));
        derived(&x, "sim.stuck_distance", formula::STUCK_DISTANCE);
        assert!(close(x.sim.stuck_time, 30.0));
        derived(&x, "sim.stuck_time", formula::STUCK_TIME);
        // r_i + min(max(2 r, 3 res), ln(252) / k): a diameter (0.21 m > 0.15 m, < 1.84 m).
        let k = 3.0f64;
        assert!(close(
            x.inflation_radius,
            r + (2.0 * r).max(3.0 * res).min(252f64.ln() / k)
        ));
        assert!(close(x.inflation_radius, 0.315));
        derived(&x, "costmap.inflation_radius", formula::INFLATION_RADIUS);
        assert_eq!(x.costmap.inflation_radius, Some(x.inflation_radius));
        assert_eq!(x.costmap.inscribed_radius, Some(r));
        derived(&x, "costmap.inscribed_radius", "r");
        assert_eq!(x.costmap.cost_scaling_factor, Some(k));
        assert_eq!(x.entry("costmap.enabled").unwrap().value, "true");
        assert_eq!(
            x.entry("costmap.cost_scaling_factor").unwrap().source,
            Source::Default
        );
        // The limits reach the DWA, in its units.
        assert_eq!(
            (x.dwa.max_speed, x.dwa.min_speed, x.dwa.max_accel),
            (v, 0.0, a)
        );
        assert!(close(x.dwa.max_yaw_rate_deg, w.to_degrees()));
        assert!(close(x.dwa.max_yaw_accel_deg, alpha.to_degrees()));
        assert_eq!(
            x.entry("robot.radius").unwrap().source,
            Source::File("robot.radius")
        );
    }

    #[test]
    fn the_cell_terms_win_on_coarse_maps_and_the_speed_terms_for_fast_robots() {
        // Table 8's robot (0.4 m) on 1 m cells: the paper's values where the formulas meet them.
        let x = run("", 1.0, Profile::Robust).unwrap();
        assert!(close(x.sim.local_resolution, 0.1)); // r / 4
        assert!(close(x.navigator.d_th, 1.0)); // res
        assert!(close(x.navigator.lookahead, 2.0));
        assert!(close(x.navigator.mastar_margin, 1.0));
        // Stopping from 3 m/s at 0.3 m/s^2 takes 10 s: Table 8's 3 s horizon (> 2 m / 3 m/s).
        assert!(close(x.dwa.predict_time, 3.0));
        assert!(close(x.sim.goal_tolerance, 0.5)); // res / 2
        assert!(close(x.sim.stuck_distance, 0.1)); // r / 4 = res / 10
        assert!(close(x.dwa.yaw_rate_resolution_deg, 1.0)); // Table 8's
        assert!(close(x.dwa.collision_radius, 0.4 + 2f64.sqrt() * 0.1));
        // Three cells (3 m > 2 r) would be the band, but the cost is 0 past ln(252) / 3 m.
        assert!(close(x.inflation_radius, 0.4 + 252f64.ln() / 3.0));
        // A 0.25 m robot at 1 m/s and 1 m/s^2: the window (0.2 m/s) sets the speed step.
        let x = run(
            "[robot]\nradius = 0.25\nmax_vel_x = 1.0\nacc_lim_x = 1.0\n[sim]\n",
            0.05,
            Profile::Robust,
        )
        .unwrap();
        assert!(close(x.dwa.speed_resolution, 0.02));
        assert!(close(x.sim.local_resolution, 0.05)); // the map's cell
                                                      // lookahead 4 r = 1 m at 1 m/s, and 1 s to stop: 1 s.
        assert!(close(x.dwa.predict_time, 1.0));
        assert!(close(x.inflation_radius, 0.25 + 0.5)); // r + 2 r
        let x = run(
            "[robot]\nradius = 0.1\nmax_vel_x = 2.0\nacc_lim_x = 1.0\n",
            0.05,
            Profile::Robust,
        )
        .unwrap();
        // The speed does not enter: the costmap shapes the global path, braking is the DWA's.
        assert!(close(x.inflation_radius, 0.1 + 0.2));
        // Three cells when they are wider than the robot: 0.1 + 0.3 on 0.1 m cells.
        let x = run("[robot]\nradius = 0.1\n", 0.1, Profile::Robust).unwrap();
        assert!(close(x.inflation_radius, 0.1 + 0.3));
        // A set scaling factor moves the cap; a set inscribed radius is the base.
        let x = run(
            "[robot]\nradius = 0.25\n[costmap]\ncost_scaling_factor = 20.0\ninscribed_radius = 0.2\n",
            0.05,
            Profile::Robust,
        )
        .unwrap();
        assert!(close(x.inflation_radius, 0.2 + 252f64.ln() / 20.0)); // 0.276 m < 2 r
        assert_eq!(
            x.entry("costmap.cost_scaling_factor").unwrap().source,
            Source::File("costmap.cost_scaling_factor")
        );
        let x = run(
            "[robot]\nradius = 0.25\n[costmap]\ninflation_radius = 0.7\n",
            0.05,
            Profile::Robust,
        )
        .unwrap();
        assert_eq!(x.costmap.inflation_radius, Some(0.7));
        assert_eq!(
            x.entry("costmap.inflation_radius").unwrap().source,
            Source::File("costmap.inflation_radius")
        );
    }

    #[test]
    fn set_values_are_kept_and_named_file() {
        let x = run(
            &format!("[robot]\n{TB3}\n[dwa]\ncollision_radius = 0.3\n[navigator]\nd_th = 0.5\n"),
            0.05,
            Profile::Robust,
        )
        .unwrap();
        assert_eq!(x.dwa.collision_radius, 0.3);
        assert_eq!(
            x.entry("dwa.collision_radius").unwrap().source.to_string(),
            "file"
        );
        assert_eq!(x.navigator.d_th, 0.5);
        // What follows from a set value uses it: lookahead = 2 d_th, cap = 2 R, and the
        // horizon lookahead / v.
        assert!(close(x.navigator.lookahead, 1.0));
        assert!(close(x.dwa.predict_time, 1.0 / 0.22));
        assert!(close(x.dwa.clearance_cap, 0.6));
    }

    #[test]
    fn movers_are_kept_the_robot_s_distance_not_the_inset_cells() {
        // The paper's robot on 1 m cells shrunk by half a cell (the generated 1 m scenarios).
        let text = "[robot]\nradius = 0.1\n";
        let table: toml::Table = text.parse().unwrap();
        let given = Given::from_table(&table);
        let robot: RobotConfig = toml::from_str("radius = 0.1").unwrap();
        let resolved = |dwa: &DwaConfig, profile| {
            resolve(&Inputs {
                robot: &robot,
                dwa,
                navigator: &NavigatorConfig::default(),
                sim: SimSettings {
                    obstacle_inset: 0.5,
                    ..SimSettings::default()
                },
                costmap: &CostmapConfig::default(),
                resolution: 1.0,
                profile,
                given: &given,
            })
            .unwrap()
        };
        let x = resolved(&DwaConfig::default(), Profile::Robust);
        let l = 0.1; // r / 4 = 0.025 asked, a tenth of the cell at least
        assert!(close(x.dwa.collision_radius, 0.1 + 0.5 + 2f64.sqrt() * l));
        assert!(close(x.dwa.mover_radius(), 0.1 + l));
        // With a collision radius given, movers are kept that radius less the inset.
        let given_r = DwaConfig {
            collision_radius: 0.9,
            ..DwaConfig::default()
        };
        let x = resolved(&given_r, Profile::Robust);
        assert!(close(x.dwa.mover_radius(), 0.9 - 0.5));
        // Set in code, it is kept; the paper profile keeps one radius for both.
        let set = DwaConfig {
            moving_collision_radius: Some(0.3),
            ..DwaConfig::default()
        };
        let x = resolved(&set, Profile::Robust);
        assert_eq!(x.dwa.mover_radius(), 0.3);
        assert_eq!(
            x.entry("dwa.moving_collision_radius").unwrap().source,
            Source::Set
        );
        let x = resolved(&DwaConfig::default(), Profile::Paper);
        assert_eq!(x.dwa.moving_collision_radius, None);
        assert_eq!(x.dwa.mover_radius(), x.dwa.collision_radius);
    }

    #[test]
    fn the_paper_profile_keeps_every_value() {
        let x = run(&format!("[robot]\n{TB3}"), 0.05, Profile::Paper).unwrap();
        let (d, n) = (DwaConfig::default(), NavigatorConfig::default());
        assert_eq!(x.navigator.d_th, n.d_th);
        assert_eq!(x.navigator.lookahead, n.lookahead);
        assert_eq!(x.dwa.collision_radius, d.collision_radius);
        assert_eq!(x.sim, SimSettings::default());
        // The robot's own limits still apply: they are the robot's, not defaults.
        assert_eq!(x.dwa.max_speed, 0.22);
        let plain = run("", 1.0, Profile::Paper).unwrap();
        // The costmap (off in this profile) keeps Nav2's default.
        assert_eq!(plain.entry("costmap.enabled").unwrap().value, "false");
        assert_eq!(plain.inflation_radius, 0.55);
        assert_eq!(
            plain.entry("costmap.inflation_radius").unwrap().source,
            Source::Default
        );
        assert_eq!(plain.dwa, d);
        assert_eq!(plain.navigator, n);
        assert!(plain
            .entries
            .iter()
            .all(|e| !matches!(e.source, Source::Derived(_))
                || e.key.starts_with("costmap.")
                || e.key == "robot.can_reverse"));
    }

    #[test]
    fn old_and_new_names_of_a_limit_agree_or_fail() {
        let x = run(
            "[dwa]\nmax_speed = 0.5\nmax_yaw_rate_deg = 90\n",
            0.05,
            Profile::Robust,
        )
        .unwrap();
        assert_eq!(x.robot.max_vel_x, Some(0.5));
        assert_eq!(
            x.entry("robot.max_vel_x").unwrap().source,
            Source::File("dwa.max_speed")
        );
        assert!(close(x.robot.max_vel_theta.unwrap(), 90f64.to_radians()));
        assert!(run(
            "[robot]\nmax_vel_x = 0.5\n[dwa]\nmax_speed = 0.5\n",
            0.05,
            Profile::Robust
        )
        .is_ok());
        let err = run(
            "[robot]\nmax_vel_x = 0.5\n[dwa]\nmax_speed = 0.6\n",
            0.05,
            Profile::Robust,
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("robot.max_vel_x") && err.contains("dwa.max_speed"),
            "{err}"
        );
        let err = run(
            "[robot]\nrotate_in_place = false\n[navigator]\nrotate_in_place = true\n",
            0.05,
            Profile::Robust,
        )
        .unwrap_err();
        assert!(err.to_string().contains("rotate_in_place"));
    }

    #[test]
    fn reversing_and_turning_in_place_follow_the_flags() {
        let x = run(
            "[robot]\nmax_vel_x = 0.4\ncan_reverse = true\nrotate_in_place = false\n",
            0.05,
            Profile::Robust,
        )
        .unwrap();
        assert!(close(x.dwa.min_speed, -0.1)); // -max_vel_x / 4
        assert_eq!(x.robot.can_reverse, Some(true));
        assert!(!x.navigator.rotate_in_place);
        let x = run("[robot]\nmin_vel_x = -0.2\n", 0.05, Profile::Robust).unwrap();
        assert_eq!((x.dwa.min_speed, x.robot.can_reverse), (-0.2, Some(true)));
        assert!(run(
            "[robot]\nmin_vel_x = -0.2\ncan_reverse = false\n",
            0.05,
            Profile::Robust
        )
        .is_err());
        assert!(run("[robot]\nmin_vel_x = 0.1\n", 0.05, Profile::Robust).is_err());
    }

    #[test]
    fn a_footprint_gives_the_radius_when_none_is_set() {
        let fp = "footprint = [[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]";
        let x = run(&format!("[robot]\n{fp}\n"), 0.05, Profile::Robust).unwrap();
        assert!(close(x.robot.radius, 0.13f64.sqrt()));
        assert_eq!(
            x.entry("robot.radius").unwrap().source,
            Source::Derived(formula::RADIUS)
        );
        assert!(close(x.inscribed_radius, 0.2));
        let x = run(
            &format!("[robot]\nradius = 0.25\n{fp}\n"),
            0.05,
            Profile::Robust,
        )
        .unwrap();
        assert_eq!(x.robot.radius, 0.25);
        assert!(run(
            "[robot]\nfootprint = [[0.1, 0.0], [0.0, 0.1]]\n",
            0.05,
            Profile::Robust
        )
        .is_err());
    }

    #[test]
    fn the_sim_defaults_are_the_scenarios() {
        assert_eq!(
            crate::sim::SimConfig::default().settings(),
            SimSettings::default()
        );
    }

    #[test]
    fn the_table_lists_every_entry_with_its_source() {
        let x = run(&format!("[robot]\n{TB3}"), 0.05, Profile::Robust).unwrap();
        let t = x.table();
        assert_eq!(t.lines().count(), x.entries.len());
        assert!(t
            .lines()
            .any(|l| l.starts_with("navigator.d_th") && l.ends_with("derived: max(2 r, res)")));
        assert!(t
            .lines()
            .any(|l| l.starts_with("robot.max_vel_x") && l.ends_with("file")));
    }
}
