//! The navigation benchmark: scenarios on maps of several families at two scales, made by the
//! [`scenario_gen`](super::scenario_gen) generator, and the report that `fusionnav bench-nav`
//! prints (outcome counts with 95% Wilson intervals, paired time ratios, recoveries fired).
//!
//! # What a set holds
//! For every family of [`FAMILIES`] (a Moving AI map shipped under `tests/data/movingai`) and
//! both [`Scale`]s, `per_cell` scenarios with consecutive seeds from `first_seed`:
//! - **1 m cells** (`{family}-1m-{seed}`): a window of the map (the whole map where it is
//!   smaller) as the known map, start and goal at least half the window apart in one region, one
//!   unknown block of up to 2 x 2 cells on or beside the known shortest path, one obstacle of
//!   radius 0.5 m walking 5 m back and forth across the path at a speed uniform in 0.3-1.0 m/s;
//!   the paper's physics (Table 8, a 0.1 m robot, a 10 m sensor, obstacle cells drawn as their
//!   centres, as `paper-dynamic.toml`).
//! - **0.05 m cells, SLAM-style** (`{family}-5cm-{seed}`): the same draw with every map cell
//!   split into 20 x 20 cells of 0.05 m, written as a ROS `map_server` map (YAML + PNG, the
//!   pixel values a SLAM map saver writes), positions in world metres, and a small indoor robot whose values
//!   are all set in the file ([`SLAM_ROBOT`]): radius 0.15 m, 0.5 m/s, 0.5 m/s^2, 90 deg/s, a
//!   3.5 m sensor; the moving obstacle is a 0.3 m disc.
//!
//! A seed for which the generator finds no valid draw is left out (the names show the gaps).
//! A draw is kept when at least one method, in either profile, reaches its goal without a
//! collision (the generator's check, at each scale). The training set and the held-out set are
//! the same recipe with disjoint seeds: no map window, start, goal or obstacle is shared.
//!
//! ```no_run
//! use fusionnav_experiments::nav_bench::{make_set, Movers, SetSpec};
//! use std::path::Path;
//! let spec = SetSpec { first_seed: 1000, per_cell: 9, prefix: String::new(), movers: Movers::HELDOUT };
//! let files = make_set(Path::new("crates/fusionnav/tests/data/movingai"), Path::new("bench"), &spec, false).unwrap();
//! assert!(files.len() <= 6 * 2 * 9);
//! ```

use super::scenario_gen::{generate, GenConfig, GenError, Generated};
use super::stats;
use fusionnav::grid::{Cell, CellState, OccupancyGrid};
use fusionnav::nav::{Method, Profile};
use fusionnav::sim::{run_episode, Episode, Outcome, Scenario};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A map family of the benchmark: a name, the Moving AI map it is cut from, the window size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Family {
    /// Name used in scenario names.
    pub name: &'static str,
    /// The map file under `tests/data/movingai`.
    pub map: &'static str,
    /// Window side, cells of 1 m.
    pub window: u32,
}

/// The six families: mazes, rooms with doors, random clutter, caves, city streets, open floor.
pub const FAMILIES: [Family; 6] = [
    Family {
        name: "maze",
        map: "maze-32-32-2.map",
        window: 32,
    },
    Family {
        name: "rooms",
        map: "room-32-32-4.map",
        window: 32,
    },
    Family {
        name: "random",
        map: "random-32-32-20.map",
        window: 32,
    },
    Family {
        name: "caves",
        map: "den312d.map",
        window: 40,
    },
    Family {
        name: "city",
        map: "Berlin_0_256.map",
        window: 40,
    },
    Family {
        name: "open",
        map: "arena.map",
        window: 40,
    },
];

/// The two scales of the benchmark.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Scale {
    /// 1 m cells, the paper's physics.
    Grid1m,
    /// 0.05 m cells (each 1 m cell split 20 x 20), a small indoor robot.
    Slam5cm,
}

impl Scale {
    /// Both scales.
    pub const ALL: [Scale; 2] = [Scale::Grid1m, Scale::Slam5cm];

    /// Name used in scenario names.
    pub fn tag(self) -> &'static str {
        match self {
            Scale::Grid1m => "1m",
            Scale::Slam5cm => "5cm",
        }
    }
}

/// The robot and settings of the 0.05 m scale, as written into each scenario file.
pub const SLAM_ROBOT: &str = "\
[robot]
radius = 0.15
sensor_range = 3.5

[dwa]
max_speed = 0.5
max_yaw_rate_deg = 90.0
max_accel = 0.5
max_yaw_accel_deg = 180.0
speed_resolution = 0.025
yaw_rate_resolution_deg = 5.0
predict_time = 2.0
collision_radius = 0.22
clearance_cap = 0.3

[navigator]
d_th = 0.3
lookahead = 0.8
min_approach_linear_velocity = 0.05
regulated_linear_scaling_min_radius = 0.3

[navigator.recovery]
required_movement_radius = 0.15

[sim]
time_limit = 300.0
goal_tolerance = 0.2
stuck_distance = 0.05
local_resolution = 0.05
obstacle_inset = 0.0
";

/// The moving obstacles of a set's draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Movers {
    /// Moving obstacles per scenario.
    pub count: usize,
    /// Their speeds are uniform in `[speed_min, speed_max]`, m/s.
    pub speed_min: f64,
    /// See `speed_min`.
    pub speed_max: f64,
    /// Cross the route next to a narrow place of the path where it has one
    /// ([`GenConfig::moving_near_narrow`]).
    pub near_narrow: bool,
}

impl Movers {
    /// The held-out recipe: one mover at 0.3-1.0 m/s crossing the middle of the path anywhere.
    pub const HELDOUT: Movers = Movers {
        count: 1,
        speed_min: 0.3,
        speed_max: 1.0,
        near_narrow: false,
    };
}

/// Which seeds and names a set uses.
#[derive(Clone, Debug, PartialEq)]
pub struct SetSpec {
    /// Seed of the first scenario of each (family, scale) cell.
    pub first_seed: u64,
    /// Scenarios per (family, scale).
    pub per_cell: usize,
    /// Put before every name (e.g. `train-`).
    pub prefix: String,
    /// The moving obstacles (the held-out recipe: [`Movers::HELDOUT`]).
    pub movers: Movers,
}

/// Why a benchmark set could not be made.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The generator failed.
    #[error(transparent)]
    Gen(#[from] GenError),
    /// A map could not be written.
    #[error(transparent)]
    Map(#[from] fusionnav::io::FormatError),
    /// A scenario file could not be written or read back.
    #[error("{}: {message}", .path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// The generator settings of one family at 1 m.
pub fn family_config(movingai_dir: &Path, f: &Family) -> GenConfig {
    GenConfig {
        width: f.window,
        height: f.window,
        min_start_goal_distance: 0.5 * f.window as f64,
        unknown_obstacles: 1,
        unknown_max_size: 2,
        moving_obstacles: 1,
        moving_speed: 0.3,
        moving_speed_max: 1.0,
        base_map: Some(movingai_dir.join(f.map)),
        max_attempts: 60,
        ..GenConfig::default()
    }
}

/// Makes a set into `out` (see the [module docs](self)); returns the scenario files, in
/// (family, scale, seed) order. Refuses to replace files unless `overwrite`.
pub fn make_set(
    movingai_dir: &Path,
    out: &Path,
    spec: &SetSpec,
    overwrite: bool,
) -> Result<Vec<PathBuf>, BenchError> {
    std::fs::create_dir_all(out).map_err(|e| BenchError::File {
        path: out.to_path_buf(),
        message: e.to_string(),
    })?;
    let jobs: Vec<(Family, Scale, u64)> = FAMILIES
        .iter()
        .flat_map(|&f| {
            Scale::ALL.into_iter().flat_map(move |s| {
                (0..spec.per_cell as u64).map(move |i| (f, s, spec.first_seed + i))
            })
        })
        .collect();
    let made: Vec<Result<Option<PathBuf>, BenchError>> = jobs
        .par_iter()
        .map(|&(f, scale, seed)| {
            let prefix = format!("{}{}-{}", spec.prefix, f.name, scale.tag());
            let config = GenConfig {
                moving_obstacles: spec.movers.count,
                moving_speed: spec.movers.speed_min,
                moving_speed_max: spec.movers.speed_max,
                moving_near_narrow: spec.movers.near_narrow,
                ..family_config(movingai_dir, &f)
            };
            let made = match scale {
                Scale::Grid1m => generate(&config, seed, &prefix)
                    .and_then(|g| g.write(out, overwrite))
                    .map_err(BenchError::from),
                Scale::Slam5cm => write_slam(&config, seed, &prefix, out, overwrite),
            };
            match made {
                Ok(p) => Ok(Some(p)),
                // A seed without a valid draw is left out (the set says which by its names).
                Err(BenchError::Gen(GenError::Exhausted { .. })) => Ok(None),
                Err(e) => Err(e),
            }
        })
        .collect();
    Ok(made
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .flatten()
        .collect())
}

/// The 0.05 m version of a draw: generated at 1 m, split 20 x 20, checked and written.
fn write_slam(
    config: &GenConfig,
    seed: u64,
    prefix: &str,
    out: &Path,
    overwrite: bool,
) -> Result<PathBuf, BenchError> {
    let mut attempt_seed = seed;
    for _ in 0..20 {
        let g = generate(config, attempt_seed, prefix)?;
        let name = format!("{prefix}-{seed:03}");
        let fine = upsample(&g.scenario.map, 20);
        let toml = slam_toml(&g, &name, attempt_seed);
        let dir = std::env::temp_dir().join(format!(
            "fusionnav-bench-{}-{name}-{attempt_seed}",
            std::process::id()
        ));
        let file = |path: &Path, message: String| BenchError::File {
            path: path.to_path_buf(),
            message,
        };
        std::fs::create_dir_all(&dir).map_err(|e| file(&dir, e.to_string()))?;
        write_png_map(&fine, &dir, &name)?;
        let toml_path = dir.join(format!("{name}.toml"));
        std::fs::write(&toml_path, &toml).map_err(|e| file(&toml_path, e.to_string()))?;
        let scenario = Scenario::load(&toml_path).map_err(|e| file(&toml_path, e.to_string()))?;
        let ok = solvable(&scenario);
        let _ = std::fs::remove_dir_all(&dir);
        if ok {
            let target = out.join(format!("{name}.toml"));
            if !overwrite && target.exists() {
                return Err(GenError::Exists { path: target }.into());
            }
            if !overwrite && out.join(format!("{name}.yaml")).exists() {
                return Err(GenError::Exists {
                    path: out.join(format!("{name}.yaml")),
                }
                .into());
            }
            write_png_map(&fine, out, &name)?;
            std::fs::write(&target, &toml).map_err(|e| file(&target, e.to_string()))?;
            return Ok(target);
        }
        attempt_seed += 10_000;
    }
    Err(GenError::Exhausted { seed, attempts: 20 }.into())
}

/// Writes `grid` as `{name}.yaml` and `{name}.png` in `dir`: a ROS map with a PNG image (254
/// free, 0 occupied, 205 unknown, as `map_saver` writes its PGM), which compresses the large
/// flat areas of these maps about 25-fold against a PGM.
pub(crate) fn write_png_map(
    grid: &OccupancyGrid,
    dir: &Path,
    name: &str,
) -> Result<(), BenchError> {
    let file = |path: PathBuf, message: String| BenchError::File { path, message };
    let w = grid.width() as usize;
    let pixels: Vec<u8> = grid
        .states()
        .chunks(w)
        .rev()
        .flatten()
        .map(|s| match s {
            CellState::Free => 254u8,
            CellState::Occupied => 0,
            CellState::Unknown => 205,
        })
        .collect();
    let png = dir.join(format!("{name}.png"));
    let img = image::GrayImage::from_raw(grid.width(), grid.height(), pixels)
        .ok_or_else(|| file(png.clone(), "image size mismatch".into()))?;
    img.save(&png)
        .map_err(|e| file(png.clone(), e.to_string()))?;
    let yaml = dir.join(format!("{name}.yaml"));
    std::fs::write(
        &yaml,
        fusionnav::io::ros::yaml_text(grid, &format!("{name}.png")),
    )
    .map_err(|e| file(yaml, e.to_string()))
}

/// At least one method, in either profile, reaches the goal without a collision.
pub fn solvable(s: &Scenario) -> bool {
    Profile::ALL.into_iter().any(|p| {
        let mut s = s.clone();
        s.profile = p;
        Method::ALL.iter().any(|&m| {
            run_episode(&s, m, None)
                .map(|e| e.metrics.outcome == Outcome::Reached && e.metrics.collisions == 0)
                .unwrap_or(false)
        })
    })
}

/// `grid` with every cell split into `k x k` cells of `resolution / k`.
pub fn upsample(grid: &OccupancyGrid, k: u32) -> OccupancyGrid {
    let mut fine = OccupancyGrid::new(
        grid.width() * k,
        grid.height() * k,
        grid.resolution() / k as f64,
    )
    .expect("a valid grid split into a valid grid");
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            let st = grid.state(Cell::new(x, y));
            if st != CellState::Free {
                for j in 0..k {
                    for i in 0..k {
                        fine.set(Cell::new(x * k + i, y * k + j), st);
                    }
                }
            }
        }
    }
    fine
}

/// The scenario file of the 0.05 m version, world coordinates.
fn slam_toml(g: &Generated, name: &str, seed: u64) -> String {
    let s = &g.scenario;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "# Generated by fusionnav_experiments::nav_bench (generator seed {seed}): the 1 m draw\n\
         # split into 0.05 m cells, world coordinates (metres), a small indoor robot."
    );
    let _ = writeln!(t, "name = \"{name}\"");
    let _ = writeln!(t, "description = \"{} (0.05 m cells)\"", s.description);
    let _ = writeln!(
        t,
        "map = \"{name}.yaml\"\ncoordinates = \"world\"\nseed = {seed}"
    );
    let _ = writeln!(
        t,
        "\n[start]\nx = {:?}\ny = {:?}\nyaw_deg = {:?}",
        s.start.x,
        s.start.y,
        s.start.theta.to_degrees().round()
    );
    let _ = writeln!(t, "\n[goal]\nx = {:?}\ny = {:?}", s.goal.0, s.goal.1);
    for c in &s.unknown_obstacles {
        let (x, y) = (c.x as f64, c.y as f64);
        let _ = writeln!(
            t,
            "\n[[unknown_obstacles]]\nmin = [{:?}, {:?}]\nmax = [{:?}, {:?}]",
            x + 0.025,
            y + 0.025,
            x + 0.975,
            y + 0.975
        );
    }
    for o in &s.moving_obstacles {
        let pts: Vec<String> = o
            .path
            .iter()
            .map(|p| format!("[{:?}, {:?}]", p.0, p.1))
            .collect();
        let _ = writeln!(
            t,
            "\n[[moving_obstacles]]\npath = [{}]\nspeed = {:?}\nradius = 0.3\nend = \"reverse\"",
            pts.join(", "),
            o.speed
        );
    }
    t.push('\n');
    t.push_str(SLAM_ROBOT);
    t
}

/// A proportion with its 95% Wilson score interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Proportion {
    /// Successes.
    pub count: usize,
    /// Trials.
    pub total: usize,
    /// Lower end of the interval.
    pub low: f64,
    /// Upper end of the interval.
    pub high: f64,
}

/// `count` of `total` with the 95% Wilson score interval (z = 1.96).
///
/// ```
/// use fusionnav_experiments::nav_bench::wilson;
/// let p = wilson(98, 100);
/// assert!((p.low - 0.9300).abs() < 1e-3 && (p.high - 0.9945).abs() < 1e-3);
/// assert_eq!(wilson(0, 0).high, 1.0);
/// ```
pub fn wilson(count: usize, total: usize) -> Proportion {
    if total == 0 {
        return Proportion {
            count,
            total,
            low: 0.0,
            high: 1.0,
        };
    }
    let z = 1.96f64;
    let n = total as f64;
    let p = count as f64 / n;
    let denom = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / denom;
    let half = z * ((p * (1.0 - p) + z * z / (4.0 * n)) / n).sqrt() / denom;
    Proportion {
        count,
        total,
        low: (centre - half).max(0.0),
        high: (centre + half).min(1.0),
    }
}

/// One (method, profile) row of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodRow {
    /// The method.
    pub method: String,
    /// The profile.
    pub profile: Profile,
    /// Goals reached.
    pub reached: Proportion,
    /// Episodes ended by a collision.
    pub collision: Proportion,
    /// Of those, collisions in which the robot was moving.
    pub moving_collisions: usize,
    /// Episodes ended stuck (the simulator's judge or the navigator giving up).
    pub stuck: Proportion,
    /// Episodes ended by the time limit.
    pub timeout: Proportion,
    /// Median over the scenarios both reached of this row's time / the reference row's time.
    pub median_time_ratio: Option<f64>,
    /// Scenarios in that median.
    pub paired: usize,
    /// Recoveries fired, per behaviour name (and `gave-up`).
    pub recoveries: BTreeMap<String, usize>,
    /// Mean navigation time of the goals reached, s.
    pub mean_time: Option<f64>,
    /// Mean BARN score over every episode ([`barn::score`](super::barn::score)), when the run
    /// was given reference path lengths for every scenario.
    pub score: Option<f64>,
    /// Goals reached at each mover phase, in the order of [`BenchReport::phases`].
    pub reached_per_phase: Vec<usize>,
    /// Scenarios reached at one mover phase at least: in hindsight, had the robot been free to
    /// pick the moment it meets the movers.
    pub reached_at_some_phase: usize,
    /// Scenarios reached at every mover phase.
    pub reached_at_every_phase: usize,
}

/// The benchmark's report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchReport {
    /// Scenarios run.
    pub scenarios: Vec<String>,
    /// The mover phases (s) every scenario was run at
    /// ([`MovingObstacle::phase`](fusionnav::sim::world::MovingObstacle::phase) added to each
    /// mover's own); each row counts scenarios x phases episodes.
    pub phases: Vec<f64>,
    /// The reference of the time ratios (`m-astar-dwa`, robust profile).
    pub reference: String,
    /// One row per (method, profile).
    pub rows: Vec<MethodRow>,
    /// Failures per row: `method/profile scenario: reason`.
    pub failures: Vec<String>,
}

/// Runs every scenario with every method in each profile, once per mover phase (`phases`, s:
/// every mover that much further into its walk; `[0.0]` runs each scenario as written), in
/// parallel (the result does not depend on the thread count), and summarises. `weights`
/// replaces `astar-ga-dwa`'s own; `reference_lengths` (m, by scenario name) adds the BARN score
/// when it has every scenario.
pub fn run_benchmark(
    scenarios: &[Scenario],
    profiles: &[Profile],
    phases: &[f64],
    weights: Option<fusionnav::local::DwaWeights>,
    reference_lengths: Option<&BTreeMap<String, f64>>,
) -> Result<BenchReport, fusionnav::sim::SimError> {
    let phases = if phases.is_empty() {
        &[0.0][..]
    } else {
        phases
    };
    let lengths: Option<Vec<f64>> =
        reference_lengths.and_then(|r| scenarios.iter().map(|s| r.get(&s.name).copied()).collect());
    let jobs: Vec<(usize, Method, Profile, usize)> = (0..scenarios.len())
        .flat_map(|i| {
            Method::ALL.into_iter().flat_map(move |m| {
                profiles
                    .iter()
                    .flat_map(move |&p| (0..phases.len()).map(move |k| (i, m, p, k)))
            })
        })
        .collect();
    let episodes: Vec<Episode> = jobs
        .par_iter()
        .map(|&(i, m, p, k)| {
            let mut s = scenarios[i].clone().with_mover_phase(phases[k]);
            s.profile = p;
            let w = if m == Method::AStarGaDwa {
                weights
            } else {
                None
            };
            run_episode(&s, m, w)
        })
        .collect::<Result<_, _>>()?;
    let labelled = Scenario::is_phased(phases);
    let reference = (
        Method::MAStarDwa,
        *profiles.last().unwrap_or(&Profile::Robust),
    );
    let time_of = |m: Method, p: Profile, i: usize, k: usize| -> Option<f64> {
        let j = jobs.iter().position(|&j| j == (i, m, p, k))?;
        let e = &episodes[j];
        (e.metrics.outcome == Outcome::Reached && e.metrics.collisions == 0)
            .then_some(e.metrics.nav_time_s)
    };
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for m in Method::ALL {
        for &p in profiles {
            let mut counts = [0usize; 4];
            let mut moving = 0;
            let mut recoveries = BTreeMap::new();
            let mut ratios = Vec::new();
            let mut times = Vec::new();
            let mut scores = Vec::new();
            let mut per_phase = vec![0usize; phases.len()];
            let mut per_scenario = vec![0usize; scenarios.len()];
            for (j, &(i, jm, jp, k)) in jobs.iter().enumerate() {
                if (jm, jp) != (m, p) {
                    continue;
                }
                let e = &episodes[j];
                let slot = match e.metrics.outcome {
                    Outcome::Reached if e.metrics.collisions == 0 => 0,
                    Outcome::Collision | Outcome::Reached => 1,
                    Outcome::Stuck | Outcome::NoPath => 2,
                    Outcome::Timeout => 3,
                };
                counts[slot] += 1;
                if slot == 0 {
                    times.push(e.metrics.nav_time_s);
                    per_phase[k] += 1;
                    per_scenario[i] += 1;
                }
                if let Some(l) = &lengths {
                    scores.push(super::barn::score(slot == 0, e.metrics.nav_time_s, l[i]));
                }
                moving += e.metrics.moving_collisions;
                for ev in &e.events {
                    *recoveries.entry(ev.kind.clone()).or_insert(0) += 1;
                }
                if slot != 0 {
                    let phase = if labelled {
                        Scenario::phase_label(phases[k])
                    } else {
                        String::new()
                    };
                    let name = &scenarios[i].name;
                    failures.push(format!("{m}/{p} {name}{phase}: {}", e.reason));
                }
                if let (Some(a), Some(b)) =
                    (time_of(m, p, i, k), time_of(reference.0, reference.1, i, k))
                {
                    if b > 0.0 {
                        ratios.push(a / b);
                    }
                }
            }
            let n = counts.iter().sum();
            rows.push(MethodRow {
                method: m.name().to_string(),
                profile: p,
                reached: wilson(counts[0], n),
                collision: wilson(counts[1], n),
                moving_collisions: moving,
                stuck: wilson(counts[2], n),
                timeout: wilson(counts[3], n),
                median_time_ratio: stats::median(&ratios),
                paired: ratios.len(),
                recoveries,
                mean_time: stats::mean(&times),
                score: lengths.as_ref().and_then(|_| stats::mean(&scores)),
                reached_at_some_phase: per_scenario.iter().filter(|&&n| n > 0).count(),
                reached_at_every_phase: per_scenario.iter().filter(|&&n| n == phases.len()).count(),
                reached_per_phase: per_phase,
            });
        }
    }
    Ok(BenchReport {
        scenarios: scenarios.iter().map(|s| s.name.clone()).collect(),
        phases: phases.to_vec(),
        reference: format!("{}/{}", reference.0, reference.1),
        rows,
        failures,
    })
}
