//! The BARN benchmark (Perille, Truong, Xiao and Stone, "Benchmarking Metric Ground Navigation",
//! 2020; the ICRA BARN Navigation Challenge): its static worlds as fusionnav scenarios, and the
//! challenge's score.
//!
//! # A world
//! A world file (`world_NNN.txt`, see `tests/data/barn/SOURCE.md`) is 30 columns x 64 rows of
//! `#` (a cylinder of 0.15 m diameter centred in its 0.15 m cell) and `.`, top row north. Column
//! `c`, row `r` is centred at `x = -4.425 + 0.15 c`, `y = 9.525 - 0.15 r` in the challenge's
//! world frame (metres, x east, y north).
//!
//! # The scenario
//! - The map: the field `x in [-4.5, 0]` extended north to `y = 15` ([`FIELD_NORTH`]), free, at
//!   0.05 m cells (90 x 300); the map's edge is the field's east and west wall.
//! - Every cylinder is an unknown obstacle: the 3 x 3 cells of 0.05 m of its 0.15 m cell (a
//!   square around the 0.075 m disc: conservative by at most 0.031 m at its corners).
//! - The task of the challenge's `run.py`: start (-2.25, 3.0) heading north, goal (-2.25, 13.0),
//!   success within 1 m of the goal without a collision before 100 s.
//! - The robot: a Clearpath Jackal, 0.42 m x 0.33 m, modelled as its circumscribed disc
//!   ([`JACKAL_RADIUS`], 0.267 m: collisions are never missed, a few are counted that the
//!   rectangle would not have had); the limits of the challenge's move_base baseline (0.5 m/s,
//!   1.57 rad/s, a 2 s horizon, 20 Hz), the Jackal's 2 m/s^2 and 3 rad/s^2, a sensor that sees
//!   2.5 m (the baseline costmap's obstacle range).
//! - `astar-ga-dwa`'s DWA weights: [`TUNED_WEIGHTS`], the GA's result on the tune split.
//! - Every world of the challenge is passable by the Jackal; with these cells the narrowest
//!   bottleneck of the 150 worlds here keeps 0.375 m from every cylinder square, so the disc
//!   passes every world (checked by [`passable`]).
//!
//! # The score
//! Per run, `success * optimal_time / clip(time, 2 optimal_time, 8 optimal_time)` with
//! `optimal_time = reference_path_length / 2` ([`score`]); the reference lengths are the kit's,
//! in `reference_paths.csv`.
//!
//! ```
//! use fusionnav_experiments::barn::{parse_world, score};
//! let mut text = String::new();
//! for r in 0..64 {
//!     text.push_str(if r == 40 { "#....#.......................#\n" } else { "#............................#\n" });
//! }
//! let world = parse_world(&text, std::path::Path::new("world_000.txt")).unwrap();
//! assert_eq!(world.cylinders.len(), 64 * 2 + 1);
//! let s = world.scenario().unwrap();
//! assert_eq!((s.map.width(), s.map.height()), (90, 300));
//! assert_eq!(s.unknown_obstacles.len(), 9 * world.cylinders.len());
//! // A 10 m reference path: optimal time 5 s, so 20 s scores 5 / 20.
//! assert!((score(true, 20.0, 10.0) - 0.25).abs() < 1e-12);
//! assert_eq!(score(false, 20.0, 10.0), 0.0);
//! ```

use fusionnav::grid::{CellState, Components, DiagonalRule, OccupancyGrid, Origin};
use fusionnav::sim::{Scenario, ScenarioError};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Columns of a world file.
pub const COLUMNS: usize = 30;
/// Rows of a world file.
pub const ROWS: usize = 64;
/// Side of a world cell (and diameter of a cylinder), m.
pub const WORLD_CELL: f64 = 0.15;
/// Cell size of the scenario map, m.
pub const MAP_RESOLUTION: f64 = 0.05;
/// West edge of the field, m.
pub const FIELD_WEST: f64 = -4.5;
/// North edge of the scenario map (the field is 9.6 m deep; the goal is at 13 m), m.
pub const FIELD_NORTH: f64 = 15.0;
/// Radius of the disc that models the Jackal: the circumscribed circle of its 0.42 x 0.33 m
/// footprint, m.
pub const JACKAL_RADIUS: f64 = 0.267;
/// The start of the challenge's task (world frame, m).
pub const START: (f64, f64) = (-2.25, 3.0);
/// The goal of the challenge's task (world frame, m).
pub const GOAL: (f64, f64) = (-2.25, 13.0);

/// What can go wrong reading BARN files.
#[derive(Debug, Error)]
pub enum BarnError {
    /// A file could not be read.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A world file's content is not a 30 x 64 grid of `#` and `.`.
    #[error("{path}:{line}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The scenario built from a world is invalid (a cylinder on the start, say).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

/// One BARN world: its index and the centres of its cylinders (world frame, m).
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    /// The world's number (from the file name `world_NNN.txt`; 0 when the name has none).
    pub index: u32,
    /// Cylinder centres, m, in file order (row by row from the north).
    pub cylinders: Vec<(f64, f64)>,
}

/// Reads a world file's text; `path` names it in errors and gives the index.
pub fn parse_world(text: &str, path: &Path) -> Result<World, BarnError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let format = |line: usize, message: String| BarnError::Format {
        path: path.to_path_buf(),
        line,
        message,
    };
    let lines: Vec<&str> = text.lines().collect();
    if lines.len() != ROWS {
        return Err(format(
            lines.len().min(ROWS) + 1,
            format!("expected {ROWS} rows, found {}", lines.len()),
        ));
    }
    let mut cylinders = Vec::new();
    for (r, line) in lines.iter().enumerate() {
        let line = line.trim_end_matches('\r');
        if line.chars().count() != COLUMNS {
            return Err(format(
                r + 1,
                format!("expected {COLUMNS} columns, found {}", line.chars().count()),
            ));
        }
        for (c, ch) in line.chars().enumerate() {
            match ch {
                '#' => cylinders.push((
                    FIELD_WEST + WORLD_CELL * (c as f64 + 0.5),
                    WORLD_CELL * (ROWS as f64 - r as f64 - 0.5),
                )),
                '.' => {}
                other => {
                    return Err(format(
                        r + 1,
                        format!("column {}: {other:?} is neither '#' nor '.'", c + 1),
                    ))
                }
            }
        }
    }
    let index = path
        .file_stem()
        .and_then(|s| s.to_str())
        .and_then(|s| s.strip_prefix("world_"))
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    Ok(World { index, cylinders })
}

/// Reads a world file.
pub fn read_world(path: &Path) -> Result<World, BarnError> {
    let text = fusionnav::io::read_text(path).map_err(|e| BarnError::File {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    parse_world(&text, path)
}

/// The empty field map (90 x 300 cells of 0.05 m, origin (-4.5, 0)).
pub fn field_map() -> OccupancyGrid {
    let width = ((-FIELD_WEST) / MAP_RESOLUTION).round() as u32;
    let height = (FIELD_NORTH / MAP_RESOLUTION).round() as u32;
    OccupancyGrid::new(width, height, MAP_RESOLUTION)
        .expect("the field's size is a valid grid")
        .with_origin(Origin {
            x: FIELD_WEST,
            y: 0.0,
            yaw: 0.0,
        })
}

/// The robot, its limits and the task, as a scenario file's tables (shared by every world).
pub const JACKAL: &str = "\
[robot]
radius = 0.267 # the circumscribed disc of the Jackal's 0.42 x 0.33 m footprint
sensor_range = 2.5 # the baseline costmap's obstacle range

[dwa]
max_speed = 0.5
max_yaw_rate_deg = 90.0
max_accel = 2.0
max_yaw_accel_deg = 171.9
speed_resolution = 0.025
yaw_rate_resolution_deg = 5.0
predict_time = 2.0
control_period = 0.05
collision_radius = 0.3
clearance_cap = 0.5

[navigator]
d_th = 0.4
lookahead = 1.0
min_approach_linear_velocity = 0.1
regulated_linear_scaling_min_radius = 0.3

[navigator.recovery]
required_movement_radius = 0.15

[sim]
time_limit = 100.0
goal_tolerance = 1.0
stuck_distance = 0.05
local_resolution = 0.05
obstacle_inset = 0.0
";

/// The DWA weights of `astar-ga-dwa` in every BARN scenario (its `[dwa.weights]`): the GA's
/// result on the tune split (robust profile), `experiments/weights/barn-robust.toml`, whose
/// header says how it was made. Nothing was tuned on the report split.
pub const TUNED_WEIGHTS: fusionnav::local::DwaWeights = fusionnav::local::DwaWeights {
    heading: 0.13324391242530798,
    clearance: 0.10045458891458559,
    velocity: 0.9471174769069746,
    path: 0.0,
    time_to_collision: 0.0,
};

impl World {
    /// The world's name, `world_NNN`.
    pub fn name(&self) -> String {
        format!("world_{:03}", self.index)
    }

    /// The scenario file of this world (see the [module docs](self)); `map` is the map file it
    /// names.
    pub fn scenario_toml(&self, map: &str) -> String {
        let mut t = String::new();
        let _ = writeln!(
            t,
            "# BARN world {} (fusionnav_experiments::barn): the challenge's task, every\n\
             # cylinder unknown to the robot, the Jackal as its circumscribed disc.",
            self.index
        );
        let _ = writeln!(t, "name = \"{}\"", self.name());
        let _ = writeln!(
            t,
            "description = \"BARN world {}: {} cylinders, 10 m through the field\"",
            self.index,
            self.cylinders.len()
        );
        let _ = writeln!(
            t,
            "map = {}\ncoordinates = \"world\"\nseed = {}\n",
            toml::Value::String(map.to_string()),
            self.index
        );
        let _ = writeln!(
            t,
            "[start]\nx = {:?}\ny = {:?}\nyaw_deg = 90.0\n\n[goal]\nx = {:?}\ny = {:?}",
            START.0, START.1, GOAL.0, GOAL.1
        );
        let h = WORLD_CELL / 2.0 - MAP_RESOLUTION / 2.0 + 1e-3;
        for &(x, y) in &self.cylinders {
            let _ = writeln!(
                t,
                "\n[[unknown_obstacles]]\nmin = [{:.3}, {:.3}]\nmax = [{:.3}, {:.3}]",
                x - h,
                y - h,
                x + h,
                y + h
            );
        }
        t.push('\n');
        t.push_str(JACKAL);
        let w = TUNED_WEIGHTS;
        let _ = writeln!(
            t,
            "\n# astar-ga-dwa's weights: experiments/weights/barn-robust.toml (tuned on the tune split)\n\
             [dwa.weights]\nheading = {:?}\nclearance = {:?}\nvelocity = {:?}\npath = {:?}\n\
             time_to_collision = {:?}",
            w.heading, w.clearance, w.velocity, w.path, w.time_to_collision
        );
        t
    }

    /// The scenario of this world on [`field_map`], built in memory.
    pub fn scenario(&self) -> Result<Scenario, BarnError> {
        let name = format!("{}.toml", self.name());
        Ok(Scenario::from_toml_str_with_map(
            &self.scenario_toml("barn-field.yaml"),
            Path::new(&name),
            field_map(),
        )?)
    }
}

/// Whether a disc of `radius` can pass from the start to the goal among the world's cylinders
/// (the map's edge a wall): the widest path's narrowest clearance is at least `radius`.
pub fn passable(scenario: &Scenario, radius: f64) -> bool {
    let mut truth = scenario.map.clone();
    for &c in &scenario.unknown_obstacles {
        truth.set(c, CellState::Occupied);
    }
    let free = truth.inflate(radius);
    let (Some(a), Some(b)) = (
        truth.world_to_cell(scenario.start.x, scenario.start.y),
        truth.world_to_cell(scenario.goal.0, scenario.goal.1),
    ) else {
        return false;
    };
    Components::new(&free, DiagonalRule::NoCornerCutting).connected(free.index(a), free.index(b))
}

/// The challenge's score of one run: `success * optimal_time / clip(time, 2 optimal_time, 8
/// optimal_time)`, `optimal_time = reference_length / 2` (m, s).
pub fn score(success: bool, time: f64, reference_length: f64) -> f64 {
    let optimal = reference_length / 2.0;
    if !success || optimal.is_nan() || optimal <= 0.0 || !time.is_finite() {
        return 0.0;
    }
    optimal / time.clamp(2.0 * optimal, 8.0 * optimal)
}

/// Reads `reference_paths.csv` (`world,reference_path_m` per line after a header) into lengths
/// keyed by scenario name (`world_NNN`).
pub fn read_reference_lengths(path: &Path) -> Result<BTreeMap<String, f64>, BarnError> {
    let text = fusionnav::io::read_text(path).map_err(|e| BarnError::File {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut out = BTreeMap::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let bad = |message: String| BarnError::Format {
            path: path.to_path_buf(),
            line: i + 1,
            message,
        };
        let (w, len) = line
            .split_once(',')
            .ok_or_else(|| bad("expected `world,reference_path_m`".into()))?;
        let w: u32 = w
            .trim()
            .parse()
            .map_err(|_| bad(format!("world {w:?} is not a number")))?;
        let len: f64 = len
            .trim()
            .parse()
            .ok()
            .filter(|l: &f64| l.is_finite() && *l > 0.0)
            .ok_or_else(|| bad(format!("length {len:?} is not a positive number")))?;
        out.insert(format!("world_{w:03}"), len);
    }
    Ok(out)
}

/// Which worlds a run takes: the challenge's honest split of the even worlds held here.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Split {
    /// Worlds whose index is a multiple of 4: the only ones anything is tuned on.
    Tune,
    /// The other even worlds (index 2 mod 4): the ones results are reported on.
    Report,
    /// Every world in the folder.
    All,
}

impl Split {
    /// Whether the world with this index belongs to the split.
    pub fn contains(self, index: u32) -> bool {
        match self {
            Split::Tune => index % 4 == 0,
            Split::Report => index % 4 == 2,
            Split::All => true,
        }
    }
}

impl std::str::FromStr for Split {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "tune" => Ok(Split::Tune),
            "report" => Ok(Split::Report),
            "all" => Ok(Split::All),
            _ => Err(format!("unknown split {s:?} (tune, report, all)")),
        }
    }
}

/// The worlds of a folder (`world_NNN.txt`, by index) in a split.
pub fn read_worlds(dir: &Path, split: Split) -> Result<Vec<World>, BarnError> {
    let entries = std::fs::read_dir(dir).map_err(|e| BarnError::File {
        path: dir.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension().is_some_and(|x| x == "txt")
                && p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("world_"))
        })
        .collect();
    paths.sort();
    let mut worlds = Vec::new();
    for p in paths {
        let w = read_world(&p)?;
        if split.contains(w.index) {
            worlds.push(w);
        }
    }
    worlds.sort_by_key(|w| w.index);
    Ok(worlds)
}

/// Writes the scenario file of every world (`world_NNN.toml`) and the field map they share
/// (`barn-field.yaml` + `.png`) into `out`; refuses to replace a file unless `overwrite`.
/// Returns the scenario files.
pub fn write_set(worlds: &[World], out: &Path, overwrite: bool) -> Result<Vec<PathBuf>, BarnError> {
    let file = |path: &Path, message: String| BarnError::File {
        path: path.to_path_buf(),
        message,
    };
    std::fs::create_dir_all(out).map_err(|e| file(out, e.to_string()))?;
    let mut targets: Vec<PathBuf> = worlds
        .iter()
        .map(|w| out.join(format!("{}.toml", w.name())))
        .collect();
    if !overwrite {
        for p in targets
            .iter()
            .chain([out.join("barn-field.yaml"), out.join("barn-field.png")].iter())
        {
            if p.exists() {
                return Err(file(p, "exists (give --force to replace it)".into()));
            }
        }
    }
    super::nav_bench::write_png_map(&field_map(), out, "barn-field")
        .map_err(|e| file(out, e.to_string()))?;
    for (w, p) in worlds.iter().zip(&targets) {
        std::fs::write(p, w.scenario_toml("barn-field.yaml"))
            .map_err(|e| file(p, e.to_string()))?;
    }
    targets.sort();
    Ok(targets)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world(rows: &[(usize, &str)]) -> String {
        let mut t = String::new();
        for r in 0..ROWS {
            let line = rows
                .iter()
                .find(|(i, _)| *i == r)
                .map_or("#............................#", |(_, l)| *l);
            t.push_str(line);
            t.push('\n');
        }
        t
    }

    #[test]
    fn bad_files_name_the_line() {
        let e = parse_world("#..\n", Path::new("w.txt")).unwrap_err();
        assert!(e.to_string().contains("expected 64 rows"), "{e}");
        let text = world(&[(5, "#...x........................#")]);
        let e = parse_world(&text, Path::new("w.txt")).unwrap_err();
        assert!(e.to_string().starts_with("w.txt:6: column 5"), "{e}");
        let text = world(&[(7, "#..#")]);
        let e = parse_world(&text, Path::new("w.txt")).unwrap_err();
        assert!(
            e.to_string().starts_with("w.txt:8: expected 30 columns"),
            "{e}"
        );
    }

    #[test]
    fn cylinders_land_on_their_cells() {
        // Column 15, row 20: x = -4.425 + 2.25 = -2.175, y = 9.525 - 3.0 = 6.525.
        let text = world(&[(20, "#..............#.............#")]);
        let w = parse_world(&text, Path::new("world_042.txt")).unwrap();
        assert_eq!(w.index, 42);
        assert!(w
            .cylinders
            .iter()
            .any(|&(x, y)| (x + 2.175).abs() < 1e-9 && (y - 6.525).abs() < 1e-9));
        let s = w.scenario().unwrap();
        let c = s.map.world_to_cell(-2.175, 6.525).unwrap();
        for dy in -1i64..=1 {
            for dx in -1i64..=1 {
                let n = s.map.cell(c.x as i64 + dx, c.y as i64 + dy).unwrap();
                assert!(s.unknown_obstacles.contains(&n));
            }
        }
        assert!(!s
            .unknown_obstacles
            .contains(&s.map.cell(c.x as i64 + 2, c.y as i64).unwrap()));
        assert!(passable(&s, JACKAL_RADIUS));
    }

    #[test]
    fn a_closed_row_is_not_passable() {
        let text = world(&[(30, "##############################")]);
        let s = parse_world(&text, Path::new("w.txt"))
            .unwrap()
            .scenario()
            .unwrap();
        assert!(!passable(&s, 0.1));
    }

    #[test]
    fn score_clips_as_the_challenge_does() {
        assert!((score(true, 1.0, 10.0) - 0.5).abs() < 1e-12); // faster than 2x optimal: clipped
        assert!((score(true, 100.0, 10.0) - 0.125).abs() < 1e-12); // slower than 8x: clipped
        assert_eq!(score(true, 10.0, 0.0), 0.0);
    }

    #[test]
    fn splits_are_disjoint() {
        for i in (0..300).step_by(2) {
            assert_ne!(Split::Tune.contains(i), Split::Report.contains(i));
        }
        assert!("nope".parse::<Split>().is_err());
    }
}
