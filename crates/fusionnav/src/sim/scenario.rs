//! Scenario files: a map, a start and a goal, the obstacles the robot does not know, and the
//! settings of the robot, the planners and the simulation.
//!
//! # Schema
//! A scenario is a TOML file, read and written through one set of serde types, [`ScenarioFile`]
//! (the scenario generator writes its files through them). Unknown keys are rejected everywhere
//! with their name and line; missing optional keys take the defaults below. Lengths are metres, speeds m/s, times s,
//! angles degrees where the name says `_deg`.
//!
//! | key | type | meaning |
//! |---|---|---|
//! | `name` | string, optional | defaults to the file stem |
//! | `description` | string, optional | free text |
//! | `map` | string, **required** | map file, relative to the scenario file (any format [`read_map`] reads) |
//! | `coordinates` | string, **required** | `"paper"`, `"cells"` or `"world"`: how every position below is given |
//! | `seed` | integer ≥ 0, default 0 | seeds the `ChaCha8Rng` of the episode (sensor noise) |
//! | `profile` | string, default `"robust"` | [`Profile`]: `"paper"` reproduces the paper's navigator and values, `"robust"` is what users get |
//! | `[start]` `x`, `y` | numbers, **required** | start position |
//! | `[start]` `yaw_deg` | number, default 0 | start heading, counter-clockwise from +x |
//! | `[goal]` `x`, `y` | numbers, **required** | goal position |
//! | `[[unknown_obstacles]]` | array of tables | static obstacles missing from the map: `cell = [x, y]`, or `min = [x, y]` and `max = [x, y]` (an inclusive rectangle of cells) |
//! | `[[moving_obstacles]]` | array of tables | `path = [[x, y], ...]` (≥ 1 waypoint), `speed` (m/s, ≥ 0), `radius` (m, ≥ 0), `end` = `"reverse"` (default: back and forth), `"loop"` or `"stop"` ([`PathEnd`]), `phase` (s into its walk at time 0, ≥ 0, default 0) |
//! | `[robot]` | table | [`RobotConfig`]: `radius`, `footprint`, `sensor_range`, `sensor_noise`, and the limits `max_vel_x`, `min_vel_x`, `max_vel_theta` (rad/s), `acc_lim_x`, `acc_lim_theta` (rad/s²), `rotate_in_place`, `can_reverse` (Nav2 DWB names; see [`nav::robot`](crate::nav::robot)) |
//! | `[dwa]` | table | [`DwaConfig`] overrides (Table 8 defaults); `[dwa.weights]` are the weights `astar-ga-dwa` uses when no weights file is given |
//! | `[navigator]` | table | [`NavigatorConfig`]: `d_th`, `replan`, `lookahead`, `mastar_margin`, ... |
//! | `[costmap]` | table | [`CostmapConfig`] (Nav2 names): `enabled` (default: robust profile yes, paper no), `inflation_radius`, `cost_scaling_factor`, `inscribed_radius` (default the robot's radius), `allow_unknown` (`true`: the map's unknown cells are free space, so a goal beyond the known map is accepted and reached through them), `cost_travel_multiplier` |
//! | `[sim]` | table | [`SimConfig`]: `time_limit`, `goal_tolerance`, `stuck_time`, `stuck_distance`, `local_resolution`, `obstacle_inset`, `stop_on_collision`, `exact_movers`, `mover_visibility` |
//!
//! **Coordinates.** `"paper"`: the paper's 1-based cells, (1, 1) the bottom-left cell, y up; a
//! position is a cell centre (fractions allowed: `x = 1.25` is a quarter cell right of the
//! centre of column 1), a cell must be integral. `"cells"`: the library's 0-based cells (row 0 at
//! the bottom); positions are cell centres likewise. `"world"`: metres in the map's frame; a cell
//! is the one containing the point, a rectangle the cells from the one containing `min` to the one
//! containing `max`. Whatever the convention, `radius`, `speed` and every setting are in metres
//! and seconds.
//!
//! **Defaults.** A key the file leaves out takes its default; in the robust profile every
//! distance among them is derived from the robot and the map instead ([`Scenario::resolve`],
//! formulas in [`nav::robot`](crate::nav::robot); `fusionnav simulate --print-config` prints
//! them). The paper profile keeps the paper's values.
//!
//! **Checks.** After parsing, a scenario is checked and the error names the file, the field and
//! its value ([`FileError::Invalid`]; every settings table reports the same way):
//! start and goal on the map and in free cells (neither in an unknown obstacle), the robot's disc
//! not touching a true obstacle at the start, every waypoint on the map, speeds and radii finite
//! and non-negative, every setting in range.
//!
//! # Example
//! ```
//! use fusionnav::sim::scenario::{Coordinates, Scenario};
//! let dir = std::env::temp_dir().join(format!("fusionnav-doc-scenario-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! std::fs::write(dir.join("room.txt"), "..........\n..........\n....##....\n....##....\n..........\n").unwrap();
//! let text = r#"
//! name = "room"
//! description = "a 10 x 5 room with a pillar"
//! map = "room.txt"
//! coordinates = "paper"      # 1-based cells, (1, 1) bottom-left, y up
//! seed = 7
//!
//! [start]
//! x = 1
//! y = 3
//! yaw_deg = 0
//!
//! [goal]
//! x = 10
//! y = 3
//!
//! [[unknown_obstacles]]
//! cell = [8, 3]
//!
//! [[unknown_obstacles]]
//! min = [8, 5]
//! max = [9, 5]
//!
//! [[moving_obstacles]]
//! path = [[3, 1], [3, 5]]
//! speed = 0.3
//! radius = 0.4
//! end = "reverse"
//!
//! [robot]
//! radius = 0.3
//! sensor_range = 4.0
//!
//! [dwa]
//! max_speed = 1.0
//! collision_radius = 0.4
//!
//! [dwa.weights]
//! heading = 0.2
//! clearance = 0.2
//! velocity = 0.2
//!
//! [navigator]
//! d_th = 0.8
//! replan = true
//!
//! [sim]
//! time_limit = 120.0
//! goal_tolerance = 0.3
//! "#;
//! let s = Scenario::from_toml_str(text, &dir.join("room.toml")).unwrap();
//! assert_eq!(s.coordinates, Coordinates::Paper);
//! assert_eq!((s.start.x, s.start.y), (0.5, 2.5)); // paper (1, 3) = the centre of cell (0, 2)
//! assert_eq!(s.goal, (9.5, 2.5));
//! assert_eq!(s.unknown_obstacles.len(), 3);
//! assert_eq!(s.moving_obstacles[0].path, vec![(2.5, 0.5), (2.5, 4.5)]);
//! assert_eq!(s.dwa.max_speed, 1.0);
//! assert_eq!(s.dwa_weights.unwrap().heading, 0.2);
//! assert_eq!(s.seed, 7);
//!
//! // An unknown key is named, with the file and line:
//! let bad = text.replace("d_th = 0.8", "dth = 0.8");
//! let err = Scenario::from_toml_str(&bad, &dir.join("room.toml")).unwrap_err().to_string();
//! assert!(err.contains("room.toml") && err.contains("dth"), "{err}");
//! ```

use super::sensor::MoverVisibility;
use super::world::{MovingObstacle, PathEnd, World};
use crate::config::{FileError, InvalidField};
use crate::grid::{Cell, CostmapConfig, OccupancyGrid};
use crate::io::{read_map, FormatError};
use crate::limits::{Budget, LimitError};
use crate::local::{ConfigError, DwaConfig, DwaWeights, Pose};
use crate::nav::robot::{Given, Resolved, SimSettings};
use crate::nav::{NavigatorConfig, Profile};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// How a scenario file gives positions (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coordinates {
    /// The paper's 1-based cells, (1, 1) bottom-left, y up; positions are cell centres.
    Paper,
    /// 0-based internal cells (row 0 at the bottom); positions are cell centres.
    #[default]
    Cells,
    /// World metres.
    World,
}

pub use crate::nav::robot::RobotConfig;

/// The simulation, the `[sim]` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// The episode ends with [`Outcome::Timeout`](super::Outcome::Timeout) at this simulated
    /// time, s. Default 600 (more than twice the slowest time of Table 9, 260 s).
    pub time_limit: f64,
    /// The goal is reached when the robot's centre is this close to it, m. Default 0.5 (the
    /// MATLAB DWA code's arrival test, `norm(x(1:2) - goal) < 0.5`).
    pub goal_tolerance: f64,
    /// The episode ends with [`Outcome::Stuck`](super::Outcome::Stuck) when the robot has not
    /// come `stuck_distance` closer to the goal than ever before for this long, s. Default 30.
    pub stuck_time: f64,
    /// Progress toward the goal that resets the stuck clock, m. Default 0.1.
    pub stuck_distance: f64,
    /// Cell size of the robot's local map, m (see [`Knowledge`](crate::nav::Knowledge)).
    /// Default 0.1: map cells of 1 m are split 10 x 10.
    pub local_resolution: f64,
    /// How far (m) known obstacle cells are shrunk on each side on the robot's local map, which
    /// the DWA's collision radius is measured to (see [`Knowledge::new`](crate::nav::Knowledge::new)).
    /// Default 0: full squares, so the collision radius keeps the robot that far from the cells
    /// themselves. Only matters on maps whose cells are large next to the robot; at half the
    /// map resolution or more, obstacles are their cell centres, the paper's model.
    pub obstacle_inset: f64,
    /// End the episode at the first collision. Default true; when false the robot carries on
    /// and `collisions` counts the contacts.
    pub stop_on_collision: bool,
    /// The sensor reports each moving obstacle with its true velocity and, for a straight walk
    /// to and fro, where it turns back ([`MovingObstacle::exact_circle_at`](super::world::MovingObstacle::exact_circle_at)),
    /// and the navigator takes them as they are (`tracker.external`): a perfect tracker, to
    /// measure what better prediction could give. Default false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub exact_movers: bool,
    /// How the sensor tells a moving obstacle in line of sight: `"silhouette"` (part of its disc
    /// faces the robot) or `"centre"` (its centre). Default: `silhouette` in the robust profile,
    /// `centre` in the paper profile (see [`mover_visibility`](Self::mover_visibility)).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mover_visibility: Option<MoverVisibility>,
}

impl SimConfig {
    /// The sensor's test for moving obstacles in `profile`: the one given, else
    /// [`MoverVisibility::Silhouette`] in the robust profile and [`MoverVisibility::Centre`] in
    /// the paper profile (whose pinned traces were made with it).
    ///
    /// ```
    /// use fusionnav::nav::Profile;
    /// use fusionnav::sim::scenario::SimConfig;
    /// use fusionnav::sim::sensor::MoverVisibility;
    /// let sim = SimConfig::default();
    /// assert_eq!(sim.mover_visibility(Profile::Robust), MoverVisibility::Silhouette);
    /// assert_eq!(sim.mover_visibility(Profile::Paper), MoverVisibility::Centre);
    /// ```
    pub fn mover_visibility(&self, profile: Profile) -> MoverVisibility {
        self.mover_visibility.unwrap_or(match profile {
            Profile::Robust => MoverVisibility::Silhouette,
            Profile::Paper => MoverVisibility::Centre,
        })
    }

    /// The settings [`nav::robot::resolve`](crate::nav::robot::resolve) may derive.
    pub fn settings(&self) -> SimSettings {
        SimSettings {
            goal_tolerance: self.goal_tolerance,
            stuck_time: self.stuck_time,
            stuck_distance: self.stuck_distance,
            local_resolution: self.local_resolution,
            obstacle_inset: self.obstacle_inset,
        }
    }

    /// These settings with the resolved ones put in.
    pub fn with(mut self, s: SimSettings) -> Self {
        self.goal_tolerance = s.goal_tolerance;
        self.stuck_time = s.stuck_time;
        self.stuck_distance = s.stuck_distance;
        self.local_resolution = s.local_resolution;
        self.obstacle_inset = s.obstacle_inset;
        self
    }
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            time_limit: 600.0,
            goal_tolerance: 0.5,
            stuck_time: 30.0,
            stuck_distance: 0.1,
            local_resolution: 0.1,
            obstacle_inset: 0.0,
            stop_on_collision: true,
            exact_movers: false,
            mover_visibility: None,
        }
    }
}

/// Why a scenario could not be loaded. Every variant names the scenario file.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read, its TOML is malformed (an unknown key, a value of the wrong
    /// type: the message gives the line, the column and the key), or a value is out of range or
    /// inconsistent with the map (the field as in the file: `start`,
    /// `moving_obstacles[0].speed`, `dwa.max_speed`).
    #[error(transparent)]
    File(#[from] FileError),
    /// The map file could not be read.
    #[error("{}: map: {source}", .path.display())]
    Map {
        /// The scenario file.
        path: PathBuf,
        /// The map reader's error (it names the map file and line).
        #[source]
        source: Box<FormatError>,
    },
}

impl ScenarioError {
    /// The bad field, when that is what is wrong.
    pub fn field(&self) -> Option<&InvalidField> {
        match self {
            Self::File(f) => f.field(),
            Self::Map { .. } => None,
        }
    }
}

/// A scenario file as written: the schema of the [module docs](self), read by
/// [`Scenario::load`] and written by the scenario generator through the same serde types.
/// Positions are in the file's `coordinates`.
///
/// ```
/// use fusionnav::sim::scenario::{Coordinates, FilePoint, FileStart, ScenarioFile, Settings};
/// use fusionnav::sim::RobotConfig;
/// use std::path::Path;
/// let mut file = ScenarioFile::new("room.txt", Coordinates::Paper, FileStart { x: 1.0, y: 3.0, yaw_deg: 0.0 }, FilePoint { x: 10.0, y: 3.0 });
/// file.robot = Settings::new(RobotConfig { radius: 0.3, ..RobotConfig::default() }, ["radius"]);
/// let text = file.to_toml().unwrap();
/// assert!(text.contains("[robot]\nradius = 0.3\n") && !text.contains("sensor_range"), "{text}");
/// let back = ScenarioFile::from_toml_str(&text, Path::new("room.toml")).unwrap();
/// assert_eq!(back, file);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// `name`; the file stem when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `description`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// `map`: the map file, relative to the scenario file.
    pub map: String,
    /// `coordinates`.
    pub coordinates: Coordinates,
    /// `seed`.
    #[serde(default)]
    pub seed: u64,
    /// `profile`; [`Profile::Robust`] when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<Profile>,
    /// `[start]`.
    pub start: FileStart,
    /// `[goal]`.
    pub goal: FilePoint,
    /// `[[unknown_obstacles]]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unknown_obstacles: Vec<FileUnknown>,
    /// `[[moving_obstacles]]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub moving_obstacles: Vec<FileMoving>,
    /// `[robot]`.
    #[serde(default, skip_serializing_if = "Settings::is_empty")]
    pub robot: Settings<RobotConfig>,
    /// `[dwa]` (and `[dwa.weights]`).
    #[serde(default, skip_serializing_if = "Settings::is_empty")]
    pub dwa: Settings<DwaConfig>,
    /// `[navigator]`.
    #[serde(default, skip_serializing_if = "Settings::is_empty")]
    pub navigator: Settings<NavigatorConfig>,
    /// `[costmap]`.
    #[serde(default, skip_serializing_if = "Settings::is_empty")]
    pub costmap: Settings<CostmapConfig>,
    /// `[sim]`.
    #[serde(default, skip_serializing_if = "Settings::is_empty")]
    pub sim: Settings<SimConfig>,
}

/// The `[start]` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileStart {
    /// Position.
    pub x: f64,
    /// Position.
    pub y: f64,
    /// Heading, degrees counter-clockwise from +x. Default 0.
    #[serde(default)]
    pub yaw_deg: f64,
}

/// The `[goal]` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilePoint {
    /// Position.
    pub x: f64,
    /// Position.
    pub y: f64,
}

/// One `[[unknown_obstacles]]` entry: `cell`, or `min` and `max` (an inclusive rectangle).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileUnknown {
    /// One cell.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell: Option<[f64; 2]>,
    /// A rectangle's first corner.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<[f64; 2]>,
    /// Its opposite corner.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<[f64; 2]>,
}

/// One `[[moving_obstacles]]` entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileMoving {
    /// Waypoints.
    pub path: Vec<[f64; 2]>,
    /// m/s.
    pub speed: f64,
    /// m.
    pub radius: f64,
    /// What it does at the last waypoint. Default [`PathEnd::Reverse`].
    #[serde(default)]
    pub end: PathEnd,
    /// Seconds into its walk at time 0 ([`MovingObstacle::phase`]). Default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase: Option<f64>,
}

/// A settings table of a scenario file: the settings (defaults where the file is silent) and
/// the keys the file sets (dotted inside the table: `radius`, `weights.heading`), which are the
/// keys it writes. A key left out is derived in the robust profile, a key given is kept, so the
/// keys matter as much as the values.
///
/// Reading one alone with serde records no keys; [`ScenarioFile::from_toml_str`] records them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Settings<T> {
    /// The settings.
    pub value: T,
    /// The keys given.
    pub keys: BTreeSet<String>,
}

impl<T> Settings<T> {
    /// `value`, of which the file gives `keys`.
    pub fn new<'a>(value: T, keys: impl IntoIterator<Item = &'a str>) -> Self {
        Self {
            value,
            keys: keys.into_iter().map(str::to_string).collect(),
        }
    }

    /// Whether the file gives no key of the table.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }
}

impl<T: Serialize> Serialize for Settings<T> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut table = toml::Table::try_from(&self.value).map_err(serde::ser::Error::custom)?;
        keep_keys(&mut table, "", &self.keys);
        table.serialize(serializer)
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Settings<T> {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        Ok(Self {
            value: T::deserialize(deserializer)?,
            keys: BTreeSet::new(),
        })
    }
}

/// Keeps the entries of `table` whose dotted key (after `prefix`) is in `keys`, or under one.
fn keep_keys(table: &mut toml::Table, prefix: &str, keys: &BTreeSet<String>) {
    table.retain(|k, v| {
        let key = format!("{prefix}{k}");
        if keys.contains(&key) {
            return true;
        }
        match v {
            toml::Value::Table(sub) => {
                keep_keys(sub, &format!("{key}."), keys);
                !sub.is_empty()
            }
            _ => false,
        }
    });
}

impl ScenarioFile {
    /// A file with these required keys and nothing else.
    pub fn new(map: &str, coordinates: Coordinates, start: FileStart, goal: FilePoint) -> Self {
        Self {
            name: None,
            description: None,
            map: map.to_string(),
            coordinates,
            seed: 0,
            profile: None,
            start,
            goal,
            unknown_obstacles: Vec::new(),
            moving_obstacles: Vec::new(),
            robot: Settings::default(),
            dwa: Settings::default(),
            navigator: Settings::default(),
            costmap: Settings::default(),
            sim: Settings::default(),
        }
    }

    /// Parses the text of the scenario file at `path` (a leading byte-order mark skipped),
    /// recording the keys each settings table gives. Checks nothing beyond the schema.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, FileError> {
        let mut file: Self = FileError::parse(text, path)?;
        let table: toml::Table = FileError::parse(text, path)?;
        let given = Given::from_table(&table);
        let keys = |name: &str| -> BTreeSet<String> {
            let mut keys: BTreeSet<String> = given.under(name).map(str::to_string).collect();
            // An empty sub-table (`[dwa.weights]`) is given too.
            if let Some(toml::Value::Table(t)) = table.get(name) {
                for (k, v) in t {
                    if matches!(v, toml::Value::Table(sub) if sub.is_empty()) {
                        keys.insert(k.clone());
                    }
                }
            }
            keys
        };
        file.robot.keys = keys("robot");
        file.dwa.keys = keys("dwa");
        file.navigator.keys = keys("navigator");
        file.costmap.keys = keys("costmap");
        file.sim.keys = keys("sim");
        Ok(file)
    }

    /// The file's TOML text; of each settings table, only the keys it gives.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    /// The keys of the file, dotted (`robot.radius`): what makes a resolved value's source `file`.
    pub fn given(&self) -> Result<Given, toml::ser::Error> {
        Ok(Given::from_table(&toml::Table::try_from(self)?))
    }
}

/// A checked scenario, every position in world metres.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Name (the file stem unless the file says otherwise).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The scenario file (or a placeholder for scenarios built in code), for messages.
    pub source: PathBuf,
    /// The map file, when loaded from one.
    pub map_path: Option<PathBuf>,
    /// The map the robot is given.
    pub map: OccupancyGrid,
    /// The convention the file used (for messages and reports).
    pub coordinates: Coordinates,
    /// Start pose, world frame.
    pub start: Pose,
    /// Goal, world metres.
    pub goal: (f64, f64),
    /// Cells occupied in truth but free on the map.
    pub unknown_obstacles: Vec<Cell>,
    /// Moving obstacles, world metres.
    pub moving_obstacles: Vec<MovingObstacle>,
    /// The robot.
    pub robot: RobotConfig,
    /// DWA settings shared by every method.
    pub dwa: DwaConfig,
    /// The file's `[dwa.weights]`, when it has them (the weights of `astar-ga-dwa` when no
    /// weights file is given).
    pub dwa_weights: Option<DwaWeights>,
    /// Navigator settings.
    pub navigator: NavigatorConfig,
    /// The global plan's costmap (the file's `[costmap]`; unset values derived).
    pub costmap: CostmapConfig,
    /// Simulation settings.
    pub sim: SimConfig,
    /// Seed of the episode's random generator.
    pub seed: u64,
    /// The behaviour profile (the file's `profile`, [`Profile::Robust`] when it has none).
    pub profile: Profile,
    /// The keys the file gave (empty for scenarios built in code), for [`resolve`](Self::resolve).
    pub given: Given,
}

impl Scenario {
    /// [`Budget::check_dwa`] on the scenario's DWA settings and time limit, the error naming
    /// the scenario.
    pub fn check_budget(&self, budget: &Budget) -> Result<(), LimitError> {
        budget
            .check_dwa(&self.dwa, self.sim.time_limit)
            .map_err(|mut e| {
                e.what = format!("scenario `{}`: {}", self.name, e.what);
                e
            })
    }

    /// A scenario on `map` from `start` to `goal` (world frame) with every default and no
    /// unknown or moving obstacles; check it with [`validate`](Self::validate) after editing.
    ///
    /// ```
    /// use fusionnav::grid::OccupancyGrid;
    /// use fusionnav::local::Pose;
    /// use fusionnav::sim::Scenario;
    /// let map = OccupancyGrid::new(10, 10, 1.0).unwrap();
    /// let s = Scenario::new(map, Pose::new(0.5, 0.5, 0.0), (9.5, 9.5));
    /// assert!(s.validate().is_ok());
    /// let outside = Scenario { goal: (10.5, 9.5), ..s };
    /// assert!(outside.validate().unwrap_err().to_string().contains("`goal`"));
    /// ```
    pub fn new(map: OccupancyGrid, start: Pose, goal: (f64, f64)) -> Self {
        Self {
            name: "scenario".into(),
            description: String::new(),
            source: PathBuf::from("<scenario>"),
            map_path: None,
            map,
            coordinates: Coordinates::World,
            start,
            goal,
            unknown_obstacles: Vec::new(),
            moving_obstacles: Vec::new(),
            robot: RobotConfig::default(),
            dwa: DwaConfig::default(),
            dwa_weights: None,
            navigator: NavigatorConfig::default(),
            costmap: CostmapConfig::default(),
            sim: SimConfig::default(),
            seed: 0,
            profile: Profile::default(),
            given: Given::default(),
        }
    }

    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = FileError::read(path)?;
        Self::from_toml_str(&text, path)
    }

    /// Parses and checks scenario text; `path` is where it lives (the map file is relative to
    /// its directory) and names it in errors.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, ScenarioError> {
        Self::parse(text, path, None)
    }

    /// [`from_toml_str`](Self::from_toml_str) on an already-loaded `map` instead of the file
    /// the `map` key names (the key is still required; `map_path` keeps what it resolves to):
    /// for scenarios built into a binary together with their map.
    ///
    /// ```
    /// use fusionnav::grid::OccupancyGrid;
    /// use fusionnav::sim::Scenario;
    /// use std::path::Path;
    /// let text = "map = \"nowhere.txt\"\ncoordinates = \"cells\"\n[start]\nx = 0\ny = 0\n[goal]\nx = 5\ny = 2\n";
    /// let map = OccupancyGrid::new(6, 3, 1.0).unwrap();
    /// let s = Scenario::from_toml_str_with_map(text, Path::new("<built-in>"), map).unwrap();
    /// assert_eq!(s.goal, (5.5, 2.5));
    /// ```
    pub fn from_toml_str_with_map(
        text: &str,
        path: &Path,
        map: OccupancyGrid,
    ) -> Result<Self, ScenarioError> {
        Self::parse(text, path, Some(map))
    }

    fn parse(text: &str, path: &Path, map: Option<OccupancyGrid>) -> Result<Self, ScenarioError> {
        Self::from_file(ScenarioFile::from_toml_str(text, path)?, path, map)
    }

    /// Checks a parsed scenario file: its positions to world metres, the map loaded (or `map`),
    /// every field [validated](Self::validate). `path` is where it lives (the map file is
    /// relative to its directory) and names it in errors.
    pub fn from_file(
        raw: ScenarioFile,
        path: &Path,
        map: Option<OccupancyGrid>,
    ) -> Result<Self, ScenarioError> {
        let toml_err = |e: toml::ser::Error| FileError::toml(path, &e);
        let given = raw.given().map_err(toml_err)?;
        let has_weights = raw
            .dwa
            .keys
            .iter()
            .any(|k| k == "weights" || k.starts_with("weights."));
        let mut robot = raw.robot.value;
        robot.apply_footprint(given.contains("robot.radius"));
        let map_path = path
            .parent()
            .unwrap_or_else(|| Path::new(""))
            .join(&raw.map);
        let map = match map {
            Some(m) => m,
            None => {
                read_map(&map_path, None)
                    .map_err(|source| ScenarioError::Map {
                        path: path.to_path_buf(),
                        source: Box::new(source),
                    })?
                    .grid
            }
        };
        // Unknown space allowed to the planner is free space everywhere: the checks accept a
        // goal in it and the world has nothing there but the obstacles the file lists.
        let map = if raw.costmap.value.allow_unknown == Some(true) {
            map.with_unknown_policy(crate::grid::UnknownPolicy::Free)
        } else {
            map
        };
        let conv = Converter {
            grid: &map,
            coords: raw.coordinates,
            path,
        };
        let (sx, sy) = conv.point("start", raw.start.x, raw.start.y)?;
        if !raw.start.yaw_deg.is_finite() {
            return Err(invalid(
                path,
                InvalidField::new(
                    "start.yaw_deg",
                    raw.start.yaw_deg,
                    "must be a finite number",
                ),
            ));
        }
        let goal = conv.point("goal", raw.goal.x, raw.goal.y)?;
        let mut unknown = Vec::new();
        for (i, u) in raw.unknown_obstacles.iter().enumerate() {
            let field = format!("unknown_obstacles[{i}]");
            match (u.cell, u.min, u.max) {
                (Some(c), None, None) => unknown.push(conv.cell(&format!("{field}.cell"), c)?),
                (None, Some(lo), Some(hi)) => {
                    let a = conv.cell(&format!("{field}.min"), lo)?;
                    let b = conv.cell(&format!("{field}.max"), hi)?;
                    for y in a.y.min(b.y)..=a.y.max(b.y) {
                        for x in a.x.min(b.x)..=a.x.max(b.x) {
                            unknown.push(Cell::new(x, y));
                        }
                    }
                }
                _ => {
                    return Err(invalid(
                        path,
                        InvalidField::new(
                            field,
                            "{..}",
                            "give either `cell = [x, y]` or both `min = [x, y]` and `max = [x, y]`",
                        ),
                    ))
                }
            }
        }
        unknown.sort();
        unknown.dedup();
        let mut moving = Vec::new();
        for (i, m) in raw.moving_obstacles.iter().enumerate() {
            let mut pts = Vec::new();
            for (j, p) in m.path.iter().enumerate() {
                pts.push(conv.point(&format!("moving_obstacles[{i}].path[{j}]"), p[0], p[1])?);
            }
            moving.push(
                MovingObstacle::new(pts, m.speed, m.radius, m.end)
                    .with_phase(m.phase.unwrap_or(0.0)),
            );
        }
        let name = raw.name.unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into())
        });
        let scenario = Scenario {
            name,
            description: raw.description.unwrap_or_default(),
            source: path.to_path_buf(),
            map_path: Some(map_path),
            map,
            coordinates: raw.coordinates,
            start: Pose::new(sx, sy, raw.start.yaw_deg.to_radians()),
            goal,
            unknown_obstacles: unknown,
            moving_obstacles: moving,
            robot,
            dwa_weights: has_weights.then_some(raw.dwa.value.weights),
            dwa: raw.dwa.value,
            navigator: raw.navigator.value,
            costmap: raw.costmap.value,
            sim: raw.sim.value,
            seed: raw.seed,
            profile: raw.profile.unwrap_or_default(),
            given,
        };
        scenario.validate()?;
        Ok(scenario)
    }

    /// The same scenario with every moving obstacle `phase` seconds further into its walk at
    /// the start ([`MovingObstacle::phase`]): the same obstacles met at another moment.
    pub fn with_mover_phase(mut self, phase: f64) -> Self {
        for o in &mut self.moving_obstacles {
            o.phase += phase;
        }
        self
    }

    /// How a run at mover phase `phase` (s) is named after its scenario's name, in every
    /// report: `" (mover phase 3 s)"`.
    ///
    /// ```
    /// use fusionnav::sim::Scenario;
    /// assert_eq!(Scenario::phase_label(3.0), " (mover phase 3 s)");
    /// assert!(Scenario::is_phased(&[0.0, 3.0]) && !Scenario::is_phased(&[0.0]));
    /// ```
    pub fn phase_label(phase: f64) -> String {
        format!(" (mover phase {phase} s)")
    }

    /// Whether the mover phases `phases` (s) ask for more than the scenarios as written (phase 0
    /// alone, or none): runs then carry [`phase_label`](Self::phase_label).
    pub fn is_phased(phases: &[f64]) -> bool {
        !(phases.is_empty() || phases == [0.0])
    }

    /// Checks everything the module docs list; the error names the field and its value (in the
    /// scenario's coordinates).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let world = World::new(
            &self.map,
            &self.unknown_obstacles,
            self.moving_obstacles.clone(),
        );
        self.validate_with(&world)
    }

    /// [`validate`](Self::validate) against this scenario's true world, already built.
    pub(crate) fn validate_with(&self, world: &World) -> Result<(), ScenarioError> {
        let path = &self.source;
        let err = |field: &str, value: String, reason: &str| {
            invalid(
                path,
                InvalidField::new(field.to_string(), value, reason.to_string()),
            )
        };
        let grid = &self.map;
        // Points: start and goal.
        for (field, (x, y)) in [("start", (self.start.x, self.start.y)), ("goal", self.goal)] {
            let shown = self.show_point(x, y);
            let Some(cell) = grid.world_to_cell(x, y) else {
                return Err(err(field, shown, "lies outside the map"));
            };
            if grid.is_blocked(cell) {
                return Err(err(
                    field,
                    shown,
                    &format!("lies in the blocked map cell {}", self.show_cell(cell)),
                ));
            }
            if self.unknown_obstacles.contains(&cell) {
                return Err(err(
                    field,
                    shown,
                    &format!("lies in the unknown obstacle {}", self.show_cell(cell)),
                ));
            }
        }
        if !self.start.theta.is_finite() {
            return Err(err(
                "start.yaw_deg",
                self.start.theta.to_degrees().to_string(),
                "must be a finite number",
            ));
        }
        for (i, &c) in self.unknown_obstacles.iter().enumerate() {
            if c.x >= grid.width() || c.y >= grid.height() {
                return Err(err(
                    &format!("unknown_obstacles[{i}]"),
                    self.show_cell(c),
                    "lies outside the map",
                ));
            }
        }
        for (i, m) in self.moving_obstacles.iter().enumerate() {
            let f = |name: &str| format!("moving_obstacles[{i}].{name}");
            if m.path.is_empty() {
                return Err(err(&f("path"), "[]".into(), "needs at least one waypoint"));
            }
            for (j, &(x, y)) in m.path.iter().enumerate() {
                if !world.contains(x, y) {
                    return Err(err(
                        &format!("moving_obstacles[{i}].path[{j}]"),
                        self.show_point(x, y),
                        "lies outside the map",
                    ));
                }
            }
            if !(m.speed.is_finite() && m.speed >= 0.0) {
                return Err(err(
                    &f("speed"),
                    m.speed.to_string(),
                    "must be a finite speed >= 0 (m/s)",
                ));
            }
            if !(m.radius.is_finite() && m.radius >= 0.0) {
                return Err(err(
                    &f("radius"),
                    m.radius.to_string(),
                    "must be a finite radius >= 0 (m)",
                ));
            }
            if !(m.phase.is_finite() && m.phase >= 0.0) {
                return Err(err(
                    &f("phase"),
                    m.phase.to_string(),
                    "must be a finite time >= 0 (s)",
                ));
            }
        }
        let r = &self.robot;
        if let Err(e) = r.validate() {
            return Err(robot_err(path, e));
        }
        let s = &self.sim;
        for (field, v) in [
            ("sim.time_limit", s.time_limit),
            ("sim.goal_tolerance", s.goal_tolerance),
            ("sim.stuck_time", s.stuck_time),
            ("sim.local_resolution", s.local_resolution),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(err(
                    field,
                    v.to_string(),
                    "must be a positive finite number",
                ));
            }
        }
        for (field, v) in [
            ("sim.stuck_distance", s.stuck_distance),
            ("sim.obstacle_inset", s.obstacle_inset),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(err(field, v.to_string(), "must be a finite number >= 0"));
            }
        }
        let dwa_err = |e: ConfigError| match e {
            ConfigError::Invalid(f) => invalid(path, f.within("dwa")),
            other => err("dwa", String::new(), &other.to_string()),
        };
        self.dwa.validate().map_err(dwa_err)?;
        if let Some(w) = &self.dwa_weights {
            w.validate().map_err(dwa_err)?;
        }
        self.navigator
            .validate()
            .map_err(|f| invalid(path, f.within("navigator")))?;
        // The robot must not start in contact with anything true.
        let gap = world.clearance(self.start.x, self.start.y, 0.0);
        if gap < r.radius {
            return Err(err(
                "start",
                self.show_point(self.start.x, self.start.y),
                &format!(
                    "the robot's disc (radius {} m) touches an obstacle: the nearest is {:.3} m from its centre",
                    r.radius, gap
                ),
            ));
        }
        self.resolve()?;
        if let Err(crate::grid::CostmapError::Invalid(f)) = self.costmap.resolve(r.radius, grid) {
            return Err(invalid(path, f.within("costmap")));
        }
        Ok(())
    }

    /// The values a run of this scenario uses, each with where it came from (see
    /// [`nav::robot::resolve`](crate::nav::robot::resolve)): the robot's limits from `[robot]` or
    /// `[dwa]`, and in the robust profile every distance the file does not set derived from the
    /// robot and the map's resolution.
    ///
    /// ```
    /// use fusionnav::grid::OccupancyGrid;
    /// use fusionnav::local::Pose;
    /// use fusionnav::sim::Scenario;
    /// let map = OccupancyGrid::new(100, 100, 0.05).unwrap();
    /// let mut s = Scenario::new(map, Pose::new(1.0, 1.0, 0.0), (4.0, 4.0));
    /// s.robot.radius = 0.2;
    /// let r = s.resolve().unwrap();
    /// assert!((r.navigator.d_th - 0.4).abs() < 1e-12); // max(2 r, res)
    /// assert!((r.sim.goal_tolerance - 0.2).abs() < 1e-12); // max(r, res / 2)
    /// ```
    pub fn resolve(&self) -> Result<Resolved, ScenarioError> {
        crate::nav::robot::resolve(&crate::nav::robot::Inputs {
            robot: &self.robot,
            dwa: &self.dwa,
            navigator: &self.navigator,
            sim: self.sim.settings(),
            costmap: &self.costmap,
            resolution: self.map.resolution(),
            profile: self.profile,
            given: &self.given,
        })
        .map_err(|e| robot_err(&self.source, e))
    }

    /// A world point in the scenario's coordinates, as `(x, y)`.
    pub fn show_point(&self, x: f64, y: f64) -> String {
        let (gx, gy) = self.map.world_to_grid(x, y);
        let (a, b) = match self.coordinates {
            Coordinates::Paper => (gx + 0.5, gy + 0.5),
            Coordinates::Cells => (gx - 0.5, gy - 0.5),
            Coordinates::World => (x, y),
        };
        let mut s = String::new();
        let _ = write!(s, "({}, {})", round6(a), round6(b));
        s
    }

    /// A cell in the scenario's coordinates (1-based for `paper`).
    pub fn show_cell(&self, c: Cell) -> String {
        match self.coordinates {
            Coordinates::Paper => format!("({}, {})", c.x as u64 + 1, c.y as u64 + 1),
            _ => format!("({}, {})", c.x, c.y),
        }
    }
}

/// A robot or resolution error as the scenario's.
fn robot_err(path: &Path, e: crate::nav::robot::RobotError) -> ScenarioError {
    use crate::nav::robot::RobotError;
    let field = match e {
        RobotError::Invalid(f) => f,
        RobotError::Navigator(f) => f.within("navigator"),
        RobotError::Dwa(ConfigError::Invalid(f)) => f.within("dwa"),
        RobotError::Conflict { a, va, b, vb } => InvalidField::new(
            a,
            va,
            format!("and `{b}` = {vb} set the same limit; give one"),
        ),
        other => InvalidField::new("settings", "", other.to_string()),
    };
    invalid(path, field)
}

/// Rounds away binary noise for messages.
fn round6(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

fn invalid(path: &Path, field: InvalidField) -> ScenarioError {
    FileError::invalid(path, field).into()
}

/// Turns file positions into world metres and cells.
struct Converter<'a> {
    grid: &'a OccupancyGrid,
    coords: Coordinates,
    path: &'a Path,
}

impl Converter<'_> {
    fn point(&self, field: &str, x: f64, y: f64) -> Result<(f64, f64), ScenarioError> {
        if !(x.is_finite() && y.is_finite()) {
            return Err(invalid(
                self.path,
                InvalidField::new(
                    field.to_string(),
                    format!("({x}, {y})"),
                    "coordinates must be finite numbers",
                ),
            ));
        }
        Ok(match self.coords {
            Coordinates::Paper => self.grid.grid_to_world(x - 0.5, y - 0.5),
            Coordinates::Cells => self.grid.grid_to_world(x + 0.5, y + 0.5),
            Coordinates::World => (x, y),
        })
    }

    fn cell(&self, field: &str, c: [f64; 2]) -> Result<Cell, ScenarioError> {
        let bad = |reason: &str| {
            invalid(
                self.path,
                InvalidField::new(
                    field.to_string(),
                    format!("[{}, {}]", c[0], c[1]),
                    reason.to_string(),
                ),
            )
        };
        let (x, y) = match self.coords {
            Coordinates::World => {
                if !(c[0].is_finite() && c[1].is_finite()) {
                    return Err(bad("coordinates must be finite numbers"));
                }
                let (gx, gy) = self.grid.world_to_grid(c[0], c[1]);
                (gx.floor(), gy.floor())
            }
            Coordinates::Paper | Coordinates::Cells => {
                if c.iter().any(|v| !v.is_finite() || v.fract() != 0.0) {
                    return Err(bad("a cell needs whole numbers"));
                }
                let base = if self.coords == Coordinates::Paper {
                    1.0
                } else {
                    0.0
                };
                (c[0] - base, c[1] - base)
            }
        };
        if !(x >= 0.0 && y >= 0.0 && x < self.grid.width() as f64 && y < self.grid.height() as f64)
        {
            return Err(bad(&format!(
                "lies outside the {} x {} map",
                self.grid.width(),
                self.grid.height()
            )));
        }
        Ok(Cell::new(x as u32, y as u32))
    }
}
