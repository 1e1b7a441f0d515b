//! Random scenarios in the style of the paper's sections 4.2-4.3, for tuning on one set and
//! testing on another: a block-obstacle map, a start and goal far apart, unknown static
//! obstacles on or beside the known shortest path, and moving obstacles crossing it.
//!
//! # How [`generate`] draws a scenario (all from one `ChaCha8Rng` seeded with the seed)
//! 1. **Start and goal**: uniform cells at least `min_start_goal_distance` apart (straight
//!    line between centres); the 3 x 3 cells around each are kept free.
//! 2. **Map**: rectangular blocks of 1..=`max_block` cells a side at uniform positions, each
//!    rejected when it would disconnect start and goal (8-connected, no corner cutting), until
//!    the next block would exceed `obstacle_density` of the cells; then single cells up to the
//!    exact count (`round(density * width * height)`), with the same rejection. This is the
//!    generator of `experiments/maps/generate.py`, which made the paper's 30 x 30 map.
//! 3. **Known path**: the conventional A* (octile, no corner cutting) on the map.
//! 4. **Moving obstacles**: each crosses the path at a path cell drawn from the middle of the
//!    path (30-80% of its cells), at 90° ± 30° to the local path direction, over
//!    `moving_span` metres centred on the path, waypoints rounded to cell centres, walking back
//!    and forth (`end = "reverse"`) at `moving_speed`. Its segment must lie over cells free on the
//!    map and keep 2 m plus both radii from the start and 1.5 m plus its radius from the goal.
//! 5. **Unknown static obstacles**: each a rectangle of 1..=`unknown_max_size` cells a side with
//!    its corner on a path cell (25-75% of the path) or a cell next to it, on cells free on the
//!    map, outside the 5 x 5 around start and goal, clear of the moving obstacles' sweep, and
//!    leaving start and goal connected in the true world.
//! 6. **Check**: the scenario must pass [`Scenario::validate`] and at least one of the three
//!    methods ([`Method::ALL`], default weights) must reach the goal without a collision.
//!
//! A draw that fails any step is thrown away and the next one is drawn from the same generator
//! (up to `max_attempts`), so a seed always gives the same scenario. Positions in the written
//! file are the paper's 1-based cells (`coordinates = "paper"`), the robot, sensor and obstacle
//! model is that of `experiments/scenarios/paper-dynamic.toml` (robot radius 0.1 m, sensor range
//! 10 m, `obstacle_inset = 0.5`), and the scenario's own seed is the generator's seed.
//!
//! ```
//! use fusionnav_experiments::scenario_gen::{generate, GenConfig};
//! let a = generate(&GenConfig::default(), 5, "demo").unwrap();
//! let b = generate(&GenConfig::default(), 5, "demo").unwrap();
//! assert_eq!(a.scenario_toml, b.scenario_toml);
//! assert_eq!(a.map_text, b.map_text);
//! assert_eq!(a.scenario.map.counts().occupied, 225); // 25% of 30 x 30
//! assert!(a.scenario_toml.contains("coordinates = \"paper\""));
//! assert_eq!(a.scenario.moving_obstacles.len(), 1);
//! ```

use fusionnav::config::InvalidField;
use fusionnav::geom::point_segment_distance as seg_dist;
use fusionnav::global::{AStar, AStarConfig, GlobalPlanner};
use fusionnav::grid::{Cell, CellState, DiagonalRule, Direction, OccupancyGrid};
use fusionnav::io::ascii;
use fusionnav::nav::Method;
use fusionnav::sim::scenario::{
    FileMoving, FilePoint, FileStart, FileUnknown, ScenarioFile, Settings,
};
use fusionnav::sim::{run_episode, Coordinates, PathEnd, RobotConfig, Scenario, SimConfig};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Settings of the generator; `Default` matches the paper's 30 x 30 fusion scenarios.
///
/// ```
/// use fusionnav_experiments::scenario_gen::GenConfig;
/// let c: GenConfig = toml::from_str("obstacle_density = 0.2").unwrap();
/// assert_eq!((c.width, c.obstacle_density), (30, 0.2));
/// assert!(toml::from_str::<GenConfig>("density = 0.2").is_err());
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GenConfig {
    /// Map width, cells of 1 m. Default 30 (the paper's fusion map). At least 8.
    pub width: u32,
    /// Map height, cells of 1 m. Default 30. At least 8.
    pub height: u32,
    /// Fraction of the cells that are known obstacles. Default 0.25 (the paper's 30 x 30 map,
    /// Table 4: 225 cells). In `[0, 0.5]`.
    pub obstacle_density: f64,
    /// Largest side of an obstacle block, cells. Default 6 (as the paper's maps were rebuilt).
    pub max_block: u32,
    /// Smallest straight-line distance between start and goal, m. Default 25 (the paper's pair
    /// is 33.6 m apart).
    pub min_start_goal_distance: f64,
    /// Unknown static obstacles (rectangles). Default 2.
    pub unknown_obstacles: usize,
    /// Largest side of an unknown obstacle, cells. Default 2. At least 1.
    pub unknown_max_size: u32,
    /// Moving obstacles. Default 1 (section 4.3).
    pub moving_obstacles: usize,
    /// Their speed, m/s. Default 0.3 (as `paper-dynamic.toml`; the paper gives none).
    pub moving_speed: f64,
    /// Their radius, m. Default 0.5 (one cell).
    pub moving_radius: f64,
    /// Length of their back-and-forth walk, m. Default 5 (the paper's (23,8)-(27,5)).
    pub moving_span: f64,
    /// The robot's radius, m (`[robot] radius`). Default 0.1 (as the paper scenarios).
    pub robot_radius: f64,
    /// The sensor's range, m (`[robot] sensor_range`). Default 10 (as the paper scenarios: at
    /// Table 8's speeds the robot needs far more than the library's default 5 m to stop for an
    /// obstacle it has just seen; see `paper-static.toml`).
    pub sensor_range: f64,
    /// `[sim] obstacle_inset`, m. Default 0.5 (the paper's obstacle model, see
    /// `paper-dynamic.toml`).
    pub obstacle_inset: f64,
    /// Draws before giving up on a seed. Default 200.
    pub max_attempts: usize,
    /// A map to take the known map from instead of random blocks (any format
    /// [`read_map`](fusionnav::io::read_map) reads; its cells are taken as 1 m cells): a
    /// `width x height` window at a uniform position (the whole map where it is smaller), every
    /// cell not free an obstacle; `obstacle_density` and `max_block` are then unused, and start
    /// and goal are uniform free cells of one connected region. Default none.
    pub base_map: Option<PathBuf>,
    /// With a value above `moving_speed`, each moving obstacle's speed is uniform in
    /// `[moving_speed, moving_speed_max]`, m/s. Default 0 (all at `moving_speed`).
    pub moving_speed_max: f64,
    /// Place each moving obstacle where the known path runs through a narrow passage (a path
    /// cell with a known obstacle 8-adjacent, or within two path cells of one) when the path has
    /// such a place, so that it crosses the route at a door or a gap. Default false (anywhere
    /// on the middle of the path).
    pub moving_near_narrow: bool,
}

impl Default for GenConfig {
    fn default() -> Self {
        Self {
            width: 30,
            height: 30,
            obstacle_density: 0.25,
            max_block: 6,
            min_start_goal_distance: 25.0,
            unknown_obstacles: 2,
            unknown_max_size: 2,
            moving_obstacles: 1,
            moving_speed: 0.3,
            moving_radius: 0.5,
            moving_span: 5.0,
            robot_radius: 0.1,
            sensor_range: 10.0,
            obstacle_inset: 0.5,
            max_attempts: 200,
            base_map: None,
            moving_speed_max: 0.0,
            moving_near_narrow: false,
        }
    }
}

/// Why scenarios could not be generated or written.
#[derive(Debug, thiserror::Error)]
pub enum GenError {
    /// A setting is out of range.
    #[error("generator setting {0}")]
    Invalid(InvalidField),
    /// No draw passed the checks.
    #[error("seed {seed}: no valid scenario in {attempts} draws (relax the settings)")]
    Exhausted {
        /// The seed.
        seed: u64,
        /// Draws made.
        attempts: usize,
    },
    /// A file exists and overwriting was not asked for.
    #[error("{}: exists (pass overwrite to replace it)", .path.display())]
    Exists {
        /// The file.
        path: PathBuf,
    },
    /// The base map could not be read.
    #[error("base map: {0}")]
    Map(#[from] fusionnav::io::FormatError),
    /// The scenario file could not be serialised.
    #[error("scenario file: {0}")]
    Toml(String),
    /// A file or folder could not be written.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
}

impl GenConfig {
    /// Checks the settings; the error names the first field at fault.
    pub fn validate(&self) -> Result<(), GenError> {
        let bad = |field: &'static str, value: String, reason: &'static str| {
            GenError::Invalid(InvalidField::new(field, value, reason))
        };
        if self.width < 8 || self.width > 4096 {
            return Err(bad("width", self.width.to_string(), "must be in 8..=4096"));
        }
        if self.height < 8 || self.height > 4096 {
            return Err(bad(
                "height",
                self.height.to_string(),
                "must be in 8..=4096",
            ));
        }
        if !(0.0..=0.5).contains(&self.obstacle_density) {
            return Err(bad(
                "obstacle_density",
                self.obstacle_density.to_string(),
                "must be in [0, 0.5]",
            ));
        }
        if self.max_block < 1 {
            return Err(bad("max_block", "0".into(), "must be at least 1"));
        }
        if self.unknown_max_size < 1 {
            return Err(bad("unknown_max_size", "0".into(), "must be at least 1"));
        }
        let diag = (self.width as f64).hypot(self.height as f64);
        if !(self.min_start_goal_distance.is_finite()
            && self.min_start_goal_distance >= 0.0
            && self.min_start_goal_distance < 0.9 * diag)
        {
            return Err(bad(
                "min_start_goal_distance",
                self.min_start_goal_distance.to_string(),
                "must be >= 0 and below 0.9 x the map's diagonal",
            ));
        }
        for (field, v) in [
            ("moving_speed", self.moving_speed),
            ("moving_radius", self.moving_radius),
            ("robot_radius", self.robot_radius),
            ("sensor_range", self.sensor_range),
            ("obstacle_inset", self.obstacle_inset),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(field, v.to_string(), "must be finite and >= 0"));
            }
        }
        if !(self.moving_span.is_finite() && self.moving_span > 0.0) {
            return Err(bad(
                "moving_span",
                self.moving_span.to_string(),
                "must be positive and finite",
            ));
        }
        if self.robot_radius >= 0.5 {
            return Err(bad(
                "robot_radius",
                self.robot_radius.to_string(),
                "must be below 0.5 m (half a cell)",
            ));
        }
        if self.max_attempts < 1 {
            return Err(bad("max_attempts", "0".into(), "must be at least 1"));
        }
        Ok(())
    }
}

/// A generated scenario and its two files' text.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The name (`{prefix}-{seed:03}`): the stem of both files.
    pub name: String,
    /// The seed.
    pub seed: u64,
    /// Draws it took (1 when the first one passed).
    pub attempts: usize,
    /// The scenario as loading the files gives it (read from the scenario file's types, on
    /// the map in memory; `source` is `{name}.toml`).
    pub scenario: Scenario,
    /// The map file (`{name}.txt`, a text grid).
    pub map_text: String,
    /// The scenario file (`{name}.toml`).
    pub scenario_toml: String,
}

impl Generated {
    /// Writes `{name}.txt` and `{name}.toml` into `dir` (created if missing); refuses to replace
    /// an existing file unless `overwrite`. Returns the scenario file's path.
    pub fn write(&self, dir: &Path, overwrite: bool) -> Result<PathBuf, GenError> {
        let map = dir.join(format!("{}.txt", self.name));
        let toml = dir.join(format!("{}.toml", self.name));
        if !overwrite {
            for p in [&map, &toml] {
                if p.exists() {
                    return Err(GenError::Exists { path: p.clone() });
                }
            }
        }
        std::fs::create_dir_all(dir).map_err(|source| GenError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        for (p, text) in [(&map, &self.map_text), (&toml, &self.scenario_toml)] {
            std::fs::write(p, text).map_err(|source| GenError::Io {
                path: p.clone(),
                source,
            })?;
        }
        Ok(toml)
    }
}

/// Generates and writes one scenario per seed into `dir` as `{prefix}-{seed:03}.txt/.toml`.
/// Every scenario is generated and every target checked before anything is written, so an
/// error leaves the folder as it was (an I/O error midway aside). Returns the scenario files.
pub fn write_set(
    dir: &Path,
    prefix: &str,
    config: &GenConfig,
    seeds: &[u64],
    overwrite: bool,
) -> Result<Vec<PathBuf>, GenError> {
    let generated = seeds
        .iter()
        .map(|&s| generate(config, s, prefix))
        .collect::<Result<Vec<_>, _>>()?;
    if !overwrite {
        for g in &generated {
            for ext in ["txt", "toml"] {
                let p = dir.join(format!("{}.{ext}", g.name));
                if p.exists() {
                    return Err(GenError::Exists { path: p });
                }
            }
        }
    }
    generated.iter().map(|g| g.write(dir, overwrite)).collect()
}

/// Refuses a file-name prefix that could leave the output folder or break the files it names:
/// empty, holding `/`, `\\` or a control character, or starting with `.`.
///
/// ```
/// use fusionnav_experiments::scenario_gen::check_prefix;
/// assert!(check_prefix("train").is_ok() && check_prefix("a\"b").is_ok());
/// assert!(check_prefix("../x").is_err() && check_prefix("a/b").is_err() && check_prefix("").is_err());
/// ```
pub fn check_prefix(prefix: &str) -> Result<(), GenError> {
    if prefix.is_empty()
        || prefix.starts_with('.')
        || prefix
            .chars()
            .any(|c| c == '/' || c == '\\' || c.is_control())
    {
        return Err(GenError::Invalid(InvalidField::new(
            "prefix",
            format!("{prefix:?}"),
            "must be a file-name prefix: not empty, no `/` or `\\`, no control characters, not starting with `.`",
        )));
    }
    Ok(())
}

/// Generates the scenario of `seed` (see the [module docs](self)); its name is
/// `{prefix}-{seed:03}`.
pub fn generate(config: &GenConfig, seed: u64, prefix: &str) -> Result<Generated, GenError> {
    config.validate()?;
    check_prefix(prefix)?;
    let base = match &config.base_map {
        Some(p) => Some(fusionnav::io::read_map(p, None)?.grid),
        None => None,
    };
    let name = format!("{prefix}-{seed:03}");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for attempt in 1..=config.max_attempts {
        let drawn = match &base {
            Some(b) => draw_on(config, b, &mut rng),
            None => draw(config, &mut rng),
        };
        let Some(draw) = drawn else {
            continue;
        };
        let file = scenario_file(&draw, config, &name, seed);
        let source = PathBuf::from(format!("{name}.toml"));
        let Ok(scenario) = Scenario::from_file(file.clone(), &source, Some(draw.map.clone()))
        else {
            continue;
        };
        if !solvable(&scenario) {
            continue;
        }
        let map_text = map_text(&draw.map, &name, seed, config);
        let scenario_toml = scenario_toml(&file, seed, attempt)?;
        return Ok(Generated {
            name,
            seed,
            attempts: attempt,
            scenario,
            map_text,
            scenario_toml,
        });
    }
    Err(GenError::Exhausted {
        seed,
        attempts: config.max_attempts,
    })
}

/// At least one method reaches the goal without a collision.
fn solvable(s: &Scenario) -> bool {
    Method::ALL.iter().any(|&m| {
        run_episode(s, m, None)
            .map(|e| e.metrics.succeeded())
            .unwrap_or(false)
    })
}

/// One draw, before the check.
struct Draw {
    map: OccupancyGrid,
    start: Cell,
    goal: Cell,
    yaw_deg: f64,
    /// Rectangles `(min, max)`, inclusive.
    unknown: Vec<(Cell, Cell)>,
    /// Segments `(a, b)` between cell centres, and the speed.
    moving: Vec<(Cell, Cell, f64)>,
}

fn description(config: &GenConfig, seed: u64) -> String {
    format!(
        "generated: {}x{} map, {}% block obstacles, {} unknown static and {} moving obstacles, seed {seed}",
        config.width,
        config.height,
        (config.obstacle_density * 100.0).round(),
        config.unknown_obstacles,
        config.moving_obstacles
    )
}

fn draw(config: &GenConfig, rng: &mut ChaCha8Rng) -> Option<Draw> {
    let (w, h) = (config.width, config.height);
    let mut map = OccupancyGrid::new(w, h, 1.0).ok()?;
    // 1. Start and goal.
    let (start, goal) = (0..1000).find_map(|_| {
        let a = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
        let b = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
        let d = (a.x as f64 - b.x as f64).hypot(a.y as f64 - b.y as f64);
        (d >= config.min_start_goal_distance && d > 0.0).then_some((a, b))
    })?;
    let near = |c: Cell, r: u32| {
        let cheb = |p: Cell| c.x.abs_diff(p.x).max(c.y.abs_diff(p.y));
        cheb(start) <= r || cheb(goal) <= r
    };
    // 2. Blocks, then single cells.
    let target = (config.obstacle_density * (w as f64) * (h as f64)).round() as usize;
    let mut count = 0usize;
    let mut tries = 0;
    while count < target && tries < 20_000 {
        tries += 1;
        let bw = rng.random_range(1..=config.max_block.min(w));
        let bh = rng.random_range(1..=config.max_block.min(h));
        let x0 = rng.random_range(0..=w - bw);
        let y0 = rng.random_range(0..=h - bh);
        let cells: Vec<Cell> = (y0..y0 + bh)
            .flat_map(|y| (x0..x0 + bw).map(move |x| Cell::new(x, y)))
            .collect();
        if cells.iter().any(|&c| near(c, 1)) {
            continue;
        }
        let new: Vec<Cell> = cells.into_iter().filter(|&c| !map.is_blocked(c)).collect();
        if count + new.len() > target {
            continue;
        }
        set_all(&mut map, &new, CellState::Occupied);
        if connected(&map, start, goal) {
            count += new.len();
        } else {
            set_all(&mut map, &new, CellState::Free);
        }
    }
    while count < target && tries < 40_000 {
        tries += 1;
        let c = Cell::new(rng.random_range(0..w), rng.random_range(0..h));
        if map.is_blocked(c) || near(c, 1) {
            continue;
        }
        map.set(c, CellState::Occupied);
        if connected(&map, start, goal) {
            count += 1;
        } else {
            map.set(c, CellState::Free);
        }
    }
    if count < target {
        return None;
    }
    place_obstacles(config, map, start, goal, rng)
}

/// A draw on a window of `base` (see [`GenConfig::base_map`]).
fn draw_on(config: &GenConfig, base: &OccupancyGrid, rng: &mut ChaCha8Rng) -> Option<Draw> {
    let (w, h) = (
        config.width.min(base.width()),
        config.height.min(base.height()),
    );
    let x0 = rng.random_range(0..=base.width() - w);
    let y0 = rng.random_range(0..=base.height() - h);
    let mut map = OccupancyGrid::new(w, h, 1.0).ok()?;
    let mut free = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let c = Cell::new(x, y);
            if base.state(Cell::new(x0 + x, y0 + y)) == CellState::Free {
                free.push(c);
            } else {
                map.set(c, CellState::Occupied);
            }
        }
    }
    if (free.len() as f64) < 0.3 * (w * h) as f64 {
        return None;
    }
    let (start, goal) = (0..1000).find_map(|_| {
        let a = free[rng.random_range(0..free.len())];
        let b = free[rng.random_range(0..free.len())];
        let d = (a.x as f64 - b.x as f64).hypot(a.y as f64 - b.y as f64);
        (d >= config.min_start_goal_distance && d > 0.0 && connected(&map, a, b)).then_some((a, b))
    })?;
    place_obstacles(config, map, start, goal, rng)
}

/// Steps 3-5 of a draw: the known path, the moving and the unknown obstacles.
fn place_obstacles(
    config: &GenConfig,
    map: OccupancyGrid,
    start: Cell,
    goal: Cell,
    rng: &mut ChaCha8Rng,
) -> Option<Draw> {
    let near = |c: Cell, r: u32| {
        let cheb = |p: Cell| c.x.abs_diff(p.x).max(c.y.abs_diff(p.y));
        cheb(start) <= r || cheb(goal) <= r
    };
    // 3. The known shortest path.
    let path = AStar::new(AStarConfig::default())
        .plan(&map, start, goal)
        .ok()?
        .cells;
    if path.len() < 6 {
        return None;
    }
    let ahead = path[3.min(path.len() - 1)];
    let yaw_deg = (ahead.y as f64 - start.y as f64)
        .atan2(ahead.x as f64 - start.x as f64)
        .to_degrees()
        .round();
    let centre = |c: Cell| (c.x as f64 + 0.5, c.y as f64 + 0.5);
    // 4. Moving obstacles crossing the path.
    let mut moving: Vec<(Cell, Cell, f64)> = Vec::new();
    let (lo, hi) = (
        path.len() * 3 / 10,
        (path.len() * 8 / 10).max(path.len() * 3 / 10 + 1),
    );
    let narrow: Vec<usize> = if config.moving_near_narrow {
        let tight = |c: Cell| {
            (-1i64..=1).any(|dy| {
                (-1i64..=1).any(|dx| {
                    map.cell(c.x as i64 + dx, c.y as i64 + dy)
                        .is_none_or(|n| map.is_blocked(n))
                })
            })
        };
        let tight_at: Vec<bool> = path.iter().map(|&c| tight(c)).collect();
        (lo..hi)
            .filter(|&i| (i.saturating_sub(2)..=(i + 2).min(path.len() - 1)).any(|j| tight_at[j]))
            .collect()
    } else {
        Vec::new()
    };
    for _ in 0..config.moving_obstacles {
        let found = (0..50).find_map(|attempt| {
            // Near a narrow place for the first 40 tries when there is one, then anywhere.
            let i = if !narrow.is_empty() && attempt < 40 {
                narrow[rng.random_range(0..narrow.len())]
            } else {
                rng.random_range(lo..hi)
            }
            .clamp(1, path.len() - 2);
            let (p0, p1) = (centre(path[i - 1]), centre(path[i + 1]));
            let along = (p1.1 - p0.1).atan2(p1.0 - p0.0);
            let angle = along
                + std::f64::consts::FRAC_PI_2
                + rng.random_range(-30.0f64..=30.0).to_radians();
            let flip = rng.random::<bool>();
            let p = centre(path[i]);
            let half = 0.5 * config.moving_span;
            let (dx, dy) = (half * angle.cos(), half * angle.sin());
            let a = map.cell((p.0 - dx).floor() as i64, (p.1 - dy).floor() as i64)?;
            let b = map.cell((p.0 + dx).floor() as i64, (p.1 + dy).floor() as i64)?;
            if a == b {
                return None;
            }
            let (a, b) = if flip { (b, a) } else { (a, b) };
            let (ca, cb) = (centre(a), centre(b));
            // Over free cells only.
            let len = (cb.0 - ca.0).hypot(cb.1 - ca.1);
            let n = (len / 0.25).ceil() as usize;
            for k in 0..=n {
                let f = k as f64 / n as f64;
                let q = (ca.0 + f * (cb.0 - ca.0), ca.1 + f * (cb.1 - ca.1));
                let cell = map.cell(q.0.floor() as i64, q.1.floor() as i64)?;
                if map.is_blocked(cell) {
                    return None;
                }
            }
            let ds = seg_dist(centre(start), ca, cb);
            let dg = seg_dist(centre(goal), ca, cb);
            (ds >= 2.0 + config.moving_radius + config.robot_radius
                && dg >= 1.5 + config.moving_radius)
                .then_some((a, b))
        });
        let (a, b) = found?;
        let speed = if config.moving_speed_max > config.moving_speed {
            rng.random_range(config.moving_speed..=config.moving_speed_max)
        } else {
            config.moving_speed
        };
        moving.push((a, b, speed));
    }
    // 5. Unknown static obstacles on or beside the path.
    let mut truth = map.clone();
    let mut unknown: Vec<(Cell, Cell)> = Vec::new();
    for _ in 0..config.unknown_obstacles {
        let found = (0..50).find_map(|_| {
            let lo = path.len() / 4;
            let hi = (path.len() * 3 / 4).max(lo + 1);
            let p = path[rng.random_range(lo..hi)];
            let (ox, oy) = if rng.random::<bool>() {
                (0, 0)
            } else {
                (rng.random_range(-1i64..=1), rng.random_range(-1i64..=1))
            };
            let sw = rng.random_range(1..=config.unknown_max_size) as i64;
            let sh = rng.random_range(1..=config.unknown_max_size) as i64;
            let (x0, y0) = (p.x as i64 + ox, p.y as i64 + oy);
            let lo_c = map.cell(x0, y0)?;
            let hi_c = map.cell(x0 + sw - 1, y0 + sh - 1)?;
            let cells: Vec<Cell> = (lo_c.y..=hi_c.y)
                .flat_map(|y| (lo_c.x..=hi_c.x).map(move |x| Cell::new(x, y)))
                .collect();
            let clear_of_moving = |c: Cell| {
                moving.iter().all(|&(a, b, _)| {
                    seg_dist(centre(c), centre(a), centre(b))
                        > config.moving_radius + std::f64::consts::FRAC_1_SQRT_2
                })
            };
            if cells
                .iter()
                .any(|&c| truth.is_blocked(c) || near(c, 2) || !clear_of_moving(c))
            {
                return None;
            }
            set_all(&mut truth, &cells, CellState::Occupied);
            if connected(&truth, start, goal) {
                Some((lo_c, hi_c))
            } else {
                set_all(&mut truth, &cells, CellState::Free);
                None
            }
        });
        unknown.push(found?);
    }
    Some(Draw {
        map,
        start,
        goal,
        yaw_deg,
        unknown,
        moving,
    })
}

fn set_all(map: &mut OccupancyGrid, cells: &[Cell], state: CellState) {
    for &c in cells {
        map.set(c, state);
    }
}

/// 8-connected, no corner cutting (the rule of the planners' defaults).
fn connected(map: &OccupancyGrid, a: Cell, b: Cell) -> bool {
    if map.is_blocked(a) || map.is_blocked(b) {
        return false;
    }
    let mut seen = vec![false; map.len()];
    let mut queue = VecDeque::from([a]);
    seen[map.index(a)] = true;
    while let Some(c) = queue.pop_front() {
        if c == b {
            return true;
        }
        for d in Direction::ALL {
            if let Some(n) = map.step(c, d, DiagonalRule::NoCornerCutting) {
                let i = map.index(n);
                if !seen[i] {
                    seen[i] = true;
                    queue.push_back(n);
                }
            }
        }
    }
    false
}

fn map_text(map: &OccupancyGrid, name: &str, seed: u64, config: &GenConfig) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "; {name}: {}",
        description(config, seed).trim_start_matches("generated: ")
    );
    let _ = writeln!(
        s,
        "; made by fusionnav_experiments::scenario_gen::generate; `.` free, `#` occupied, top row first."
    );
    s.push_str(&ascii::write(map));
    s
}

/// A cell in the paper's 1-based coordinates.
fn paper(c: Cell) -> (u64, u64) {
    (c.x as u64 + 1, c.y as u64 + 1)
}

/// The scenario file of a draw, built from the types [`Scenario::load`] reads.
fn scenario_file(d: &Draw, config: &GenConfig, name: &str, seed: u64) -> ScenarioFile {
    let cell = |c: Cell| {
        let (x, y) = paper(c);
        [x as f64, y as f64]
    };
    let [sx, sy] = cell(d.start);
    let [gx, gy] = cell(d.goal);
    let mut file = ScenarioFile::new(
        &format!("{name}.txt"),
        Coordinates::Paper,
        FileStart {
            x: sx,
            y: sy,
            yaw_deg: d.yaw_deg,
        },
        FilePoint { x: gx, y: gy },
    );
    file.name = Some(name.to_string());
    file.description = Some(description(config, seed));
    file.seed = seed;
    file.unknown_obstacles = d
        .unknown
        .iter()
        .map(|&(lo, hi)| FileUnknown {
            cell: None,
            min: Some(cell(lo)),
            max: Some(cell(hi)),
        })
        .collect();
    file.moving_obstacles = d
        .moving
        .iter()
        .map(|&(a, b, speed)| FileMoving {
            path: vec![cell(a), cell(b)],
            speed,
            radius: config.moving_radius,
            end: PathEnd::Reverse,
            phase: None,
        })
        .collect();
    let robot = RobotConfig {
        radius: config.robot_radius,
        sensor_range: config.sensor_range,
        ..RobotConfig::default()
    };
    file.robot = Settings::new(robot, ["radius", "sensor_range"]);
    let sim = SimConfig {
        obstacle_inset: config.obstacle_inset,
        ..SimConfig::default()
    };
    file.sim = Settings::new(sim, ["obstacle_inset"]);
    file
}

/// The scenario file's text: a comment naming the draw, then the file.
fn scenario_toml(file: &ScenarioFile, seed: u64, attempt: usize) -> Result<String, GenError> {
    let body = file.to_toml().map_err(|e| GenError::Toml(e.to_string()))?;
    Ok(format!(
        "# Generated by fusionnav_experiments::scenario_gen::generate (seed {seed}, draw {attempt}).\n\
         # Paper coordinates: 1-based cells, (1, 1) the bottom-left cell, y up, 1 m cells.\n{body}"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distance() {
        assert_eq!(seg_dist((0.0, 1.0), (-1.0, 0.0), (1.0, 0.0)), 1.0);
        assert_eq!(seg_dist((3.0, 0.0), (-1.0, 0.0), (1.0, 0.0)), 2.0);
        assert_eq!(seg_dist((3.0, 4.0), (0.0, 0.0), (0.0, 0.0)), 5.0);
    }

    #[test]
    fn connectivity_respects_corners() {
        let mut g = OccupancyGrid::new(2, 2, 1.0).unwrap();
        g.set(Cell::new(1, 0), CellState::Occupied);
        g.set(Cell::new(0, 1), CellState::Occupied);
        assert!(!connected(&g, Cell::new(0, 0), Cell::new(1, 1)));
        g.set(Cell::new(0, 1), CellState::Free);
        assert!(connected(&g, Cell::new(0, 0), Cell::new(1, 1)));
    }

    #[test]
    fn bad_settings_are_named() {
        let c = GenConfig {
            obstacle_density: 0.9,
            ..GenConfig::default()
        };
        assert!(matches!(
            generate(&c, 1, "x"),
            Err(GenError::Invalid(InvalidField { field, .. })) if field == "obstacle_density"
        ));
    }

    #[test]
    fn the_written_file_loads_to_the_generated_scenario() {
        for seed in [2, 7] {
            let g = generate(&GenConfig::default(), seed, "t").unwrap();
            let source = PathBuf::from(format!("{}.toml", g.name));
            let loaded =
                Scenario::from_toml_str_with_map(&g.scenario_toml, &source, g.scenario.map.clone())
                    .unwrap();
            assert_eq!(format!("{loaded:?}"), format!("{:?}", g.scenario));
            for key in ["robot.radius", "robot.sensor_range", "sim.obstacle_inset"] {
                assert!(loaded.given.contains(key), "{key}");
            }
            assert!(!loaded.given.contains("sim.goal_tolerance"));
            assert!(g.scenario_toml.starts_with("# Generated by"));
        }
    }

    #[test]
    fn generated_scenario_has_its_parts() {
        let g = generate(&GenConfig::default(), 3, "t").unwrap();
        let s = &g.scenario;
        assert_eq!(g.name, "t-003");
        assert!(!s.unknown_obstacles.is_empty());
        let d = s.start.distance_to(s.goal.0, s.goal.1);
        assert!(d >= 25.0, "{d}");
        for &c in &s.unknown_obstacles {
            assert!(!s.map.is_blocked(c));
        }
    }
}
