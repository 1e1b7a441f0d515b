//! The paper's global-planning experiment (section 4.1, Tables 3-7) on our versions of its four
//! maps, with an ablation of the improved A*'s modules.
//!
//! **Maps.** The paper does not publish its maps; `experiments/maps/` holds four built to its
//! description and frozen, listed in `paper-maps.toml` ([`paper_maps`]; [`paper_maps_embedded`]
//! carries the same files inside the library). Starts and goals there are the paper's: 1-based
//! (x, y) with (1, 1) the **bottom-left** cell and y up, i.e. internal `Cell::new(x - 1, y - 1)`
//! ([`paper_cell`]).
//!
//! **Methods** ([`paper_methods`]). The paper's conventional A* uses the Euclidean heuristic
//! (eq. 2) and its Figure 7 path touches obstacle corners: [`DiagonalRule::Any`]. Its improved A*
//! keeps clear of corners ([`ImprovedConfig::default`]: no corner cutting). That pairing mixes
//! the modules' effect with the diagonal rule's, so two more rows compare each planner under the
//! other's rule.
//!
//! **Timing.** [`compare_global`] times every method `repeats` times, interleaved (run 1 of
//! every method, then run 2 of every method, ...) so that drift in the machine's speed hits all
//! alike, after one untimed warm-up run of each. Every timed run builds a fresh planner and times
//! its `plan` call, so the time includes what a one-off query pays (workspace allocation and, for
//! the improved A*, the obstacle-count table), as a MATLAB script planning once per run would.
//! The other columns are deterministic; they are taken from the first run.
//!
//! ```
//! use fusionnav_experiments::global::{
//!     compare_global, paper_maps_embedded, paper_methods, PAPER_BASELINE,
//! };
//! let maps = paper_maps_embedded().unwrap();
//! assert_eq!(maps.len(), 4);
//! let rows = compare_global(&maps[0], 3, &paper_methods(), PAPER_BASELINE);
//! assert_eq!(rows.len(), paper_methods().len());
//! assert!(rows.iter().all(|r| r.found));
//! assert_eq!(rows[0].turns, 4); // the 10x10 map: 4 turns, like the paper's Table 3
//! ```

use super::paper::{self, MapId, MapTables};
use super::stats::{
    mean, paired_ratio, paired_t_test, sample_sd, wilcoxon_signed_rank, MedianInterval,
    PairedTTest, Wilcoxon,
};
use super::ExperimentError;
use fusionnav::config::FileError;
use fusionnav::global::astar::{AStarConfig, Heuristic};
use fusionnav::global::improved::{AdaptiveHeuristic, ImprovedConfig};
use fusionnav::global::smoothing::Smoothing;
use fusionnav::global::PlanError;
use fusionnav::global::PlannerConfig;
use fusionnav::grid::{Cell, DiagonalRule, OccupancyGrid};
use fusionnav::io::ascii;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One of the paper's maps, loaded.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PaperMap {
    /// Name as the paper's tables print it (`10x10`, `50x50 extreme`, ...).
    pub name: String,
    /// The map file, relative to the manifest's folder.
    pub file: String,
    /// The grid (internal convention, row 0 at the bottom).
    #[serde(skip)]
    pub grid: OccupancyGrid,
    /// Start, internal cell.
    #[serde(skip)]
    pub start: Cell,
    /// Goal, internal cell.
    #[serde(skip)]
    pub goal: Cell,
    /// Start in the paper's coordinates (1-based, (1,1) bottom-left, y up).
    pub paper_start: [u32; 2],
    /// Goal in the paper's coordinates.
    pub paper_goal: [u32; 2],
    /// The obstacle ratio the paper states (or, for the 30x30 map, ours).
    pub obstacle_ratio: f64,
    /// Obstacle cells in the file (checked on loading).
    pub obstacle_cells: usize,
    /// Which of the paper's maps this is.
    pub id: MapId,
    /// The paper's numbers for this map (Tables 3-7).
    pub paper: MapTables,
}

/// `paper-maps.toml`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    #[allow(dead_code)]
    coordinates: Option<String>,
    map: Vec<ManifestEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestEntry {
    name: String,
    file: String,
    paper_start: [u32; 2],
    paper_goal: [u32; 2],
    obstacle_ratio: f64,
    obstacle_cells: usize,
}

/// The internal cell of the paper's 1-based cell (x, y) ((1, 1) the bottom-left, y up), `None`
/// outside the grid.
///
/// ```
/// use fusionnav_experiments::global::paper_cell;
/// use fusionnav::grid::{Cell, OccupancyGrid};
/// let grid = OccupancyGrid::new(30, 30, 1.0).unwrap();
/// assert_eq!(paper_cell(&grid, 1, 30), Some(Cell::new(0, 29))); // top-left
/// assert_eq!(paper_cell(&grid, 24, 5), Some(Cell::new(23, 4)));
/// assert_eq!(paper_cell(&grid, 0, 5), None);
/// assert_eq!(paper_cell(&grid, 31, 5), None);
/// ```
pub fn paper_cell(grid: &OccupancyGrid, x: u32, y: u32) -> Option<Cell> {
    let (x, y) = (x.checked_sub(1)?, y.checked_sub(1)?);
    (x < grid.width() && y < grid.height()).then(|| Cell::new(x, y))
}

/// Name of the manifest in the maps folder.
pub const MANIFEST: &str = "paper-maps.toml";

/// Reads `paper-maps.toml` in `dir` and the four map files it names (text grids, relative to
/// `dir`). Checks that each file holds the stated number of obstacle cells and that start and
/// goal are inside and free.
pub fn paper_maps(dir: &Path) -> Result<Vec<PaperMap>, ExperimentError> {
    let manifest = dir.join(MANIFEST);
    let text = read(&manifest)?;
    load(&text, &manifest, |file| {
        let path = dir.join(file);
        Ok((read(&path)?, path))
    })
}

/// The same maps as [`paper_maps`] on `experiments/maps/`, compiled into the library, so that a
/// binary runs from any folder.
pub fn paper_maps_embedded() -> Result<Vec<PaperMap>, ExperimentError> {
    const DIR: &str = "experiments/maps";
    const FILES: [(&str, &str); 4] = [
        (
            "paper-10x10.txt",
            include_str!("../assets/maps/paper-10x10.txt"),
        ),
        (
            "paper-30x30.txt",
            include_str!("../assets/maps/paper-30x30.txt"),
        ),
        (
            "paper-50x50.txt",
            include_str!("../assets/maps/paper-50x50.txt"),
        ),
        (
            "paper-50x50-extreme.txt",
            include_str!("../assets/maps/paper-50x50-extreme.txt"),
        ),
    ];
    let manifest = include_str!("../assets/maps/paper-maps.toml");
    let dir = Path::new(DIR);
    load(manifest, &dir.join(MANIFEST), |file| {
        let path = dir.join(file);
        match FILES.iter().find(|(name, _)| *name == file) {
            Some((_, text)) => Ok(((*text).to_string(), path)),
            None => Err(FileError::Io {
                path,
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "not among the embedded paper maps",
                ),
            }
            .into()),
        }
    })
}

fn read(path: &Path) -> Result<String, ExperimentError> {
    Ok(FileError::read(path)?)
}

fn load(
    manifest_text: &str,
    manifest: &Path,
    mut open: impl FnMut(&str) -> Result<(String, PathBuf), ExperimentError>,
) -> Result<Vec<PaperMap>, ExperimentError> {
    let m: Manifest = FileError::parse(manifest_text, manifest)?;
    let mut out = Vec::with_capacity(m.map.len());
    for e in m.map {
        let id = MapId::from_name(&e.name).ok_or_else(|| FileError::Toml {
            path: manifest.to_path_buf(),
            message: format!(
                "map `{}` is not one of the paper's maps ({})",
                e.name,
                MapId::ALL.map(MapId::name).join(", ")
            ),
        })?;
        let (text, path) = open(&e.file)?;
        let grid = ascii::parse(&text, &path)?;
        let got = grid.counts().occupied;
        let ratio_ok =
            (got as f64 / grid.len() as f64 - e.obstacle_ratio).abs() <= 0.5 / grid.len() as f64;
        if got != e.obstacle_cells || !ratio_ok {
            return Err(ExperimentError::ObstacleCount {
                path,
                map: e.name,
                expected: e.obstacle_cells,
                ratio: e.obstacle_ratio,
                got,
            });
        }
        let cell = |what: &'static str, [x, y]: [u32; 2]| match paper_cell(&grid, x, y) {
            None => Err(("outside the map", what, x, y)),
            Some(c) if grid.is_blocked(c) => Err(("an obstacle", what, x, y)),
            Some(c) => Ok(c),
        };
        let endpoints = cell("paper_start", e.paper_start)
            .and_then(|s| cell("paper_goal", e.paper_goal).map(|g| (s, g)));
        let (start, goal) = match endpoints {
            Ok(sg) => sg,
            Err((reason, what, x, y)) => {
                return Err(ExperimentError::BadCell {
                    path: manifest.to_path_buf(),
                    map: e.name,
                    what,
                    x,
                    y,
                    reason,
                })
            }
        };
        out.push(PaperMap {
            name: e.name,
            file: e.file,
            grid,
            start,
            goal,
            paper_start: e.paper_start,
            paper_goal: e.paper_goal,
            obstacle_ratio: e.obstacle_ratio,
            obstacle_cells: got,
            id,
            paper: paper::tables_3_to_7(id),
        });
    }
    Ok(out)
}

/// Method name of the paper's conventional A* in [`paper_methods`].
pub const CONVENTIONAL_PAPER: &str = "conventional A* (paper: Euclidean, any diagonal)";
/// Method name of the paper's improved A* in [`paper_methods`].
pub const IMPROVED_PAPER: &str = "improved A* (paper)";
/// Method name of the conventional A* under the improved one's diagonal rule.
pub const CONVENTIONAL_SAME_RULE: &str = "conventional A* (Euclidean, no corner cutting)";
/// Method name of the improved A* under the paper's conventional diagonal rule.
pub const IMPROVED_ANY: &str = "improved A* (any diagonal)";
/// Method name of the improved A* with the inverted sign of eq. 15 (no detour guard).
pub const IMPROVED_EXP_POS: &str = "improved A* (exp-pos)";
/// Method name of the improved A* as this project configures it by default.
pub const IMPROVED_DEFAULT: &str = "improved A* (default: exp-pos + detour guard)";

/// The methods of Tables 3-6 ([`paper_methods`]), in their order: the typed key of a row of
/// [`MapReport::methods`] and of a [`VerdictRow`]; [`GlobalMethod::name`] is its display name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum GlobalMethod {
    /// [`CONVENTIONAL_PAPER`].
    ConventionalPaper,
    /// [`IMPROVED_PAPER`].
    ImprovedPaper,
    /// [`CONVENTIONAL_SAME_RULE`].
    ConventionalSameRule,
    /// [`IMPROVED_ANY`].
    ImprovedAny,
    /// [`IMPROVED_EXP_POS`].
    ImprovedExpPos,
    /// [`IMPROVED_DEFAULT`].
    ImprovedDefault,
}

impl GlobalMethod {
    /// Every method, in the order of [`paper_methods`].
    pub const ALL: [GlobalMethod; 6] = [
        GlobalMethod::ConventionalPaper,
        GlobalMethod::ImprovedPaper,
        GlobalMethod::ConventionalSameRule,
        GlobalMethod::ImprovedAny,
        GlobalMethod::ImprovedExpPos,
        GlobalMethod::ImprovedDefault,
    ];

    /// The display name the tables print.
    pub fn name(self) -> &'static str {
        match self {
            GlobalMethod::ConventionalPaper => CONVENTIONAL_PAPER,
            GlobalMethod::ImprovedPaper => IMPROVED_PAPER,
            GlobalMethod::ConventionalSameRule => CONVENTIONAL_SAME_RULE,
            GlobalMethod::ImprovedAny => IMPROVED_ANY,
            GlobalMethod::ImprovedExpPos => IMPROVED_EXP_POS,
            GlobalMethod::ImprovedDefault => IMPROVED_DEFAULT,
        }
    }

    /// What the method runs.
    ///
    /// ```
    /// use fusionnav_experiments::global::GlobalMethod;
    /// use fusionnav::global::PlannerConfig;
    /// use fusionnav::global::improved::ImprovedConfig;
    /// assert_eq!(GlobalMethod::ImprovedPaper.spec(), PlannerConfig::Improved(ImprovedConfig::paper()));
    /// ```
    pub fn spec(self) -> PlannerConfig {
        let conv = |diagonal| {
            PlannerConfig::Astar(AStarConfig {
                heuristic: Heuristic::Euclidean,
                diagonal,
            })
        };
        match self {
            GlobalMethod::ConventionalPaper => conv(DiagonalRule::Any),
            GlobalMethod::ImprovedPaper => PlannerConfig::Improved(ImprovedConfig::paper()),
            GlobalMethod::ConventionalSameRule => conv(DiagonalRule::NoCornerCutting),
            GlobalMethod::ImprovedAny => PlannerConfig::Improved(ImprovedConfig {
                diagonal: DiagonalRule::Any,
                ..ImprovedConfig::paper()
            }),
            GlobalMethod::ImprovedExpPos => PlannerConfig::Improved(exp_pos_paper()),
            GlobalMethod::ImprovedDefault => PlannerConfig::Improved(ImprovedConfig::default()),
        }
    }
}

impl std::fmt::Display for GlobalMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Serialised as its display name (the JSON reports keep their `method` strings).
impl Serialize for GlobalMethod {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// One of the improved A*'s four modules, in the order the ablation names them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Module {
    /// Table 1's neighbour pruning.
    Prune,
    /// Eq. 15's adaptive heuristic.
    AdaptiveHeuristic,
    /// Eq. 16-17's turn cost.
    TurnCost,
    /// The path smoothing.
    Smoothing,
}

impl Module {
    /// The four modules, in the ablation's order.
    pub const ALL: [Module; 4] = [
        Module::Prune,
        Module::AdaptiveHeuristic,
        Module::TurnCost,
        Module::Smoothing,
    ];

    /// The name the ablation prints.
    pub fn name(self) -> &'static str {
        match self {
            Module::Prune => "prune",
            Module::AdaptiveHeuristic => "adaptive heuristic",
            Module::TurnCost => "turn cost",
            Module::Smoothing => "smoothing",
        }
    }
}

/// A configuration of the ablation ([`ablation_configs`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Ablation {
    /// No module: the conventional A* with the base's heuristic and diagonal rule.
    None,
    /// One module alone.
    Only(Module),
    /// Every module but one.
    AllBut(Module),
    /// Every module.
    All,
}

impl std::fmt::Display for Ablation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Ablation::None => f.write_str("none"),
            Ablation::Only(m) => write!(f, "{} only", m.name()),
            Ablation::AllBut(m) => write!(f, "all but {}", m.name()),
            Ablation::All => f.write_str("all"),
        }
    }
}

/// The typed key of a row of the global experiment ([`MethodRow::method`]): rows are found by
/// key, never by display name or position. Displayed (and serialised) as the tables name it.
///
/// ```
/// use fusionnav_experiments::global::{Ablation, GlobalMethod, Module, RowKey};
/// assert_eq!(RowKey::from(GlobalMethod::ImprovedPaper).to_string(), "improved A* (paper)");
/// assert_eq!(RowKey::from(Ablation::AllBut(Module::TurnCost)).to_string(), "all but turn cost");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RowKey {
    /// A method of [`paper_methods`].
    Method(GlobalMethod),
    /// A configuration of the ablation.
    Ablation(Ablation),
}

impl From<GlobalMethod> for RowKey {
    fn from(m: GlobalMethod) -> Self {
        RowKey::Method(m)
    }
}

impl From<Ablation> for RowKey {
    fn from(a: Ablation) -> Self {
        RowKey::Ablation(a)
    }
}

impl std::fmt::Display for RowKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RowKey::Method(m) => m.fmt(f),
            RowKey::Ablation(a) => a.fmt(f),
        }
    }
}

impl Serialize for RowKey {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// The methods of Tables 3-6, in this order:
/// 1. [`CONVENTIONAL_PAPER`]: A* with the Euclidean heuristic (eq. 2) and [`DiagonalRule::Any`]
///    (the paper's Figure 7 path touches obstacle corners);
/// 2. [`IMPROVED_PAPER`]: [`ImprovedConfig::paper`] (every module on, eq. 15 as printed
///    (`exp-neg`), no corner cutting);
/// 3. [`CONVENTIONAL_SAME_RULE`]: the conventional A* under the improved one's rule;
/// 4. [`IMPROVED_ANY`]: the paper's improved A* under the conventional one's rule;
/// 5. [`IMPROVED_EXP_POS`]: the paper's improved A* with the inverted sign (`exp-pos`);
/// 6. [`IMPROVED_DEFAULT`]: [`ImprovedConfig::default`] (`exp-pos` and the detour guard).
///
/// Rows 1-2 are the paper's comparison; 2 vs 3 and 1 vs 4 separate the modules' effect from
/// the diagonal rule's; 5 and 6 against 1 show which sign gives the paper's figures.
pub fn paper_methods() -> Vec<(RowKey, PlannerConfig)> {
    GlobalMethod::ALL
        .iter()
        .map(|&m| (m.into(), m.spec()))
        .collect()
}

/// The ablation of the improved A*: `base` with no module (the conventional A* with `base`'s
/// heuristic and diagonal rule), each module alone, all but one, and all: 1 + 4 + 4 + 1 = 10
/// configurations, named `none`, `prune only`, ..., `all but smoothing`, `all`. Smoothing "on"
/// is `base.smoothing`, or [`Smoothing::Fold`] when that is `None`; the adaptive heuristic "on"
/// is `base.adaptive_heuristic`, or `exp-neg` when that is `off`; the other fields (turn
/// weight, fallback, inflation, detour guard) are `base`'s.
///
/// ```
/// use fusionnav_experiments::global::ablation_configs;
/// use fusionnav::global::improved::ImprovedConfig;
/// let a = ablation_configs(&ImprovedConfig::paper());
/// assert_eq!(a.len(), 10);
/// assert_eq!(a[0].0.to_string(), "none");
/// assert_eq!(a[1].0.to_string(), "prune only");
/// assert_eq!(a[5].0.to_string(), "all but prune");
/// assert_eq!(a[9].0.to_string(), "all");
/// ```
pub fn ablation_configs(base: &ImprovedConfig) -> Vec<(RowKey, PlannerConfig)> {
    let smoothing = match base.smoothing {
        Smoothing::None => Smoothing::Fold,
        s => s,
    };
    let adaptive = match base.adaptive_heuristic {
        AdaptiveHeuristic::Off => AdaptiveHeuristic::ExpNeg,
        a => a,
    };
    let with = |on: [bool; 4]| {
        PlannerConfig::Improved(ImprovedConfig {
            prune: on[0],
            adaptive_heuristic: if on[1] {
                adaptive
            } else {
                AdaptiveHeuristic::Off
            },
            turn_cost: on[2],
            smoothing: if on[3] { smoothing } else { Smoothing::None },
            ..*base
        })
    };
    let mut out = vec![(Ablation::None.into(), with([false; 4]))];
    for (i, &m) in Module::ALL.iter().enumerate() {
        let mut on = [false; 4];
        on[i] = true;
        out.push((Ablation::Only(m).into(), with(on)));
    }
    for (i, &m) in Module::ALL.iter().enumerate() {
        let mut on = [true; 4];
        on[i] = false;
        out.push((Ablation::AllBut(m).into(), with(on)));
    }
    out.push((Ablation::All.into(), with([true; 4])));
    out
}

/// One method's row of Tables 3-6.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodRow {
    /// Which row this is (serialised as its display name).
    pub method: RowKey,
    /// What was run.
    pub config: PlannerConfig,
    /// Whether a path was found (when false, the path columns are 0).
    pub found: bool,
    /// Planning time of the `plan` call, mean over the timed runs, milliseconds.
    pub planning_ms_mean: f64,
    /// Planning time, sample standard deviation, milliseconds (0 for a single run).
    pub planning_ms_sd: f64,
    /// Total turning angle of the waypoint polyline, degrees.
    pub turning_angle_deg: f64,
    /// Number of turns of the waypoint polyline.
    pub turns: usize,
    /// Length of the waypoint polyline, metres.
    pub length: f64,
    /// Expanded nodes ([`SearchStats::expanded`](fusionnav::global::SearchStats::expanded)).
    pub expanded: usize,
    /// Whether the improved A*'s pruned search failed and the eight-neighbour fallback ran.
    pub fallback_used: bool,
    /// Paired t-test of this method's run times against the baseline's (the row
    /// [`compare_on`] is told to compare with; `None` for the baseline itself, without a
    /// baseline and with fewer than two runs). JSON: `vs_first` (the baseline row comes first
    /// in every report).
    #[serde(rename = "vs_first")]
    pub vs_baseline: Option<PairedTTest>,
    /// Wilcoxon signed-rank test of the same pairs, with its effect size (`None` for the
    /// baseline or when every pair ties). JSON: `vs_first_wilcoxon`.
    #[serde(rename = "vs_first_wilcoxon")]
    pub vs_baseline_wilcoxon: Option<Wilcoxon>,
    /// Median over the runs of this method's time / the baseline's, with its seeded bootstrap
    /// 95% interval. JSON: `time_ratio_vs_first`.
    #[serde(rename = "time_ratio_vs_first")]
    pub time_ratio_vs_baseline: Option<MedianInterval>,
    /// The planning time of every timed run, milliseconds, in run order (not serialised).
    #[serde(skip)]
    pub times_ms: Vec<f64>,
}

impl MethodRow {
    /// Paired t-test of `other`'s run times against this row's (`other - self`): meaningful for
    /// two rows of the same [`compare_global`] call, whose runs were interleaved.
    pub fn t_test(&self, other: &MethodRow) -> Option<PairedTTest> {
        paired_t_test(&self.times_ms, &other.times_ms)
    }
}

/// Plans per timed run: a run's time is the mean of this many `plan` calls, each on a fresh
/// planner, so that one run is a batch and one preemption is diluted within it.
pub const RUN_BATCH: usize = 5;

/// The baseline of [`paper_methods`]: the paper's conventional A*, which Table 7 tests the
/// improved A* against.
pub const PAPER_BASELINE: RowKey = RowKey::Method(GlobalMethod::ConventionalPaper);
/// The baseline of an ablation ([`ablation_configs`]): no module.
pub const ABLATION_BASELINE: RowKey = RowKey::Ablation(Ablation::None);

/// Runs every configuration on `map` from its start to its goal: one untimed warm-up each,
/// then `repeats` (at least 1) interleaved timed runs of [`RUN_BATCH`] plans (see the
/// [module docs](self)); every other row's times are tested against those of the row keyed
/// `baseline` (no tests when no row is). One row per configuration, in order.
pub fn compare_global(
    map: &PaperMap,
    repeats: usize,
    configs: &[(RowKey, PlannerConfig)],
    baseline: RowKey,
) -> Vec<MethodRow> {
    compare_on(&map.grid, map.start, map.goal, repeats, configs, baseline)
}

/// [`compare_global`] on any grid, start and goal (internal cells).
pub fn compare_on(
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    repeats: usize,
    configs: &[(RowKey, PlannerConfig)],
    baseline: RowKey,
) -> Vec<MethodRow> {
    let mut rows: Vec<MethodRow> = configs
        .iter()
        .map(|&(key, spec)| {
            let result = spec.build().plan(grid, start, goal);
            let mut row = MethodRow {
                method: key,
                config: spec,
                found: false,
                planning_ms_mean: 0.0,
                planning_ms_sd: 0.0,
                turning_angle_deg: 0.0,
                turns: 0,
                length: 0.0,
                expanded: 0,
                fallback_used: false,
                vs_baseline: None,
                vs_baseline_wilcoxon: None,
                time_ratio_vs_baseline: None,
                times_ms: Vec::with_capacity(repeats.max(1)),
            };
            match result {
                Ok(plan) => {
                    let m = plan.metrics(grid.resolution());
                    row.found = true;
                    row.turning_angle_deg = m.turning_angle_deg;
                    row.turns = m.turns;
                    row.length = m.length;
                    row.expanded = plan.stats.expanded;
                    row.fallback_used = plan.stats.fallback_used;
                }
                Err(PlanError::NoPath(stats)) => {
                    row.expanded = stats.expanded;
                    row.fallback_used = stats.fallback_used;
                }
                Err(_) => {}
            }
            row
        })
        .collect();
    for _ in 0..repeats.max(1) {
        for (row, (_, spec)) in rows.iter_mut().zip(configs) {
            let t0 = Instant::now();
            for _ in 0..RUN_BATCH {
                let mut planner = spec.build();
                drop(planner.plan(grid, start, goal));
            }
            let ms = t0.elapsed().as_secs_f64() * 1e3 / RUN_BATCH as f64;
            row.times_ms.push(ms);
        }
    }
    let base = find_row(&rows, baseline).map(|r| r.times_ms.clone());
    for (i, row) in rows.iter_mut().enumerate() {
        row.planning_ms_mean = mean(&row.times_ms).unwrap_or(0.0);
        row.planning_ms_sd = sample_sd(&row.times_ms).unwrap_or(0.0);
        if let Some(base) = base.as_deref().filter(|_| row.method != baseline) {
            row.vs_baseline = paired_t_test(base, &row.times_ms);
            row.vs_baseline_wilcoxon = wilcoxon_signed_rank(base, &row.times_ms);
            // Seeded by the row's position, as when the baseline was always the first row.
            row.time_ratio_vs_baseline = paired_ratio(base, &row.times_ms, i as u64);
        }
    }
    rows
}

/// Everything `fusionnav experiment global` prints for one map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MapReport {
    /// The map (name, file, start, goal, obstacle ratio, the paper's numbers).
    pub map: PaperMap,
    /// Width in cells.
    pub width: u32,
    /// Height in cells.
    pub height: u32,
    /// Timed runs per method.
    pub repeats: usize,
    /// The rows of [`paper_methods`].
    pub methods: Vec<MethodRow>,
    /// Table 7: paired t-test of planning times, improved (paper) minus conventional (paper).
    pub t_test: Option<PairedTTest>,
    /// Table 7 by a test one preempted run cannot flip: Wilcoxon signed-rank of the same runs,
    /// with its rank-biserial effect size.
    pub wilcoxon: Option<Wilcoxon>,
    /// Median per-run time ratio improved (paper) / conventional (paper), bootstrap 95%.
    pub time_ratio: Option<MedianInterval>,
    /// The same with both planners under the improved one's diagonal rule.
    pub t_test_same_rule: Option<PairedTTest>,
    /// The rows of [`ablation_configs`] of [`ImprovedConfig::paper`] (`exp-neg`, no corner
    /// cutting); each row's `vs_baseline` compares it with `none` ([`ABLATION_BASELINE`]).
    pub ablation: Vec<MethodRow>,
    /// The same ablation with the inverted sign (`exp-pos`).
    pub ablation_exp_pos: Vec<MethodRow>,
}

/// Runs [`paper_methods`] and the ablation of [`ImprovedConfig::default`] on one map, `repeats`
/// timed runs each.
pub fn global_report(map: &PaperMap, repeats: usize) -> MapReport {
    let methods = compare_global(map, repeats, &paper_methods(), PAPER_BASELINE);
    let find = |m: GlobalMethod| find_row(&methods, m.into());
    let pair = |a, b| find(a).zip(find(b)).and_then(|(a, b)| a.t_test(b));
    let t_test = pair(GlobalMethod::ConventionalPaper, GlobalMethod::ImprovedPaper);
    // Against PAPER_BASELINE, the conventional A* (paper).
    let improved = find(GlobalMethod::ImprovedPaper);
    let wilcoxon = improved.and_then(|r| r.vs_baseline_wilcoxon);
    let time_ratio = improved.and_then(|r| r.time_ratio_vs_baseline);
    let t_test_same_rule = pair(
        GlobalMethod::ConventionalSameRule,
        GlobalMethod::ImprovedPaper,
    );
    let ablation = compare_global(
        map,
        repeats,
        &ablation_configs(&ImprovedConfig::paper()),
        ABLATION_BASELINE,
    );
    let ablation_exp_pos = compare_global(
        map,
        repeats,
        &ablation_configs(&exp_pos_paper()),
        ABLATION_BASELINE,
    );
    MapReport {
        width: map.grid.width(),
        height: map.grid.height(),
        map: map.clone(),
        repeats: repeats.max(1),
        methods,
        t_test,
        wilcoxon,
        time_ratio,
        t_test_same_rule,
        ablation,
        ablation_exp_pos,
    }
}

fn find_row(rows: &[MethodRow], key: RowKey) -> Option<&MethodRow> {
    rows.iter().find(|r| r.method == key)
}

impl MapReport {
    /// The row of one of [`paper_methods`].
    pub fn method(&self, method: GlobalMethod) -> Option<&MethodRow> {
        find_row(&self.methods, method.into())
    }

    /// The row of one configuration of the ablation of [`ImprovedConfig::paper`].
    pub fn ablation_row(&self, config: Ablation) -> Option<&MethodRow> {
        find_row(&self.ablation, config.into())
    }
}

/// [`ImprovedConfig::paper`] with the inverted sign of eq. 15 (`exp-pos`), no detour guard.
pub fn exp_pos_paper() -> ImprovedConfig {
    ImprovedConfig {
        adaptive_heuristic: AdaptiveHeuristic::ExpPos,
        ..ImprovedConfig::paper()
    }
}

/// One row of the verdict: a configuration of the improved A* on one map, against the paper's
/// conventional A* ([`CONVENTIONAL_PAPER`]), beside the paper's own figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VerdictRow {
    /// The map.
    pub map: String,
    /// The configuration ([`IMPROVED_PAPER`], [`IMPROVED_EXP_POS`] or [`IMPROVED_DEFAULT`]).
    pub method: GlobalMethod,
    /// Expanded nodes, % change against the conventional A* (negative: fewer).
    pub nodes_pct: f64,
    /// The paper's change of expanded nodes, % (Tables 3-6).
    pub paper_nodes_pct: f64,
    /// Path length, % change against the conventional A*.
    pub length_pct: f64,
    /// The paper's change of path length, %.
    pub paper_length_pct: f64,
    /// Whether the node count falls, as the paper's does.
    pub reproduces_reduction: bool,
}

/// The configurations of the improved A* the verdict compares, in its order.
pub const VERDICT_METHODS: [GlobalMethod; 3] = [
    GlobalMethod::ImprovedPaper,
    GlobalMethod::ImprovedExpPos,
    GlobalMethod::ImprovedDefault,
];

/// The verdict table of the reports: for each map, the paper's improved A* (`exp-neg`), the
/// inverted sign (`exp-pos`) and the default, against the paper's conventional A*.
pub fn verdict(reports: &[MapReport]) -> Vec<VerdictRow> {
    let pct = |ours: f64, base: f64| 100.0 * (ours - base) / base;
    let mut out = Vec::new();
    for r in reports {
        let Some(conv) = r.method(GlobalMethod::ConventionalPaper) else {
            continue;
        };
        let (pc, pi) = (&r.map.paper.conventional, &r.map.paper.improved);
        for name in VERDICT_METHODS {
            let Some(m) = r.method(name) else { continue };
            let nodes_pct = pct(m.expanded as f64, conv.expanded as f64);
            out.push(VerdictRow {
                map: r.map.name.clone(),
                method: name,
                nodes_pct,
                paper_nodes_pct: pct(pi.nodes as f64, pc.nodes as f64),
                length_pct: pct(m.length, conv.length),
                paper_length_pct: pct(pi.length_m, pc.length_m),
                reproduces_reduction: nodes_pct < 0.0,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use fusionnav::global::astar::AStar;
    use fusionnav::global::GlobalPlanner;

    fn maps_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/maps")
    }

    #[test]
    fn four_maps_load_with_exact_obstacle_counts() {
        let maps = paper_maps(&maps_dir()).unwrap();
        assert_eq!(maps, paper_maps_embedded().unwrap());
        let want = [
            ("10x10", 10, 23, [1, 10], [10, 1]),
            ("30x30", 30, 225, [1, 30], [24, 5]),
            ("50x50", 50, 675, [49, 49], [1, 6]),
            ("50x50 extreme", 50, 939, [1, 50], [50, 1]),
        ];
        for (m, (name, size, cells, s, g)) in maps.iter().zip(want) {
            assert_eq!(m.name, name);
            assert_eq!((m.grid.width(), m.grid.height()), (size, size));
            let blocked = m
                .grid
                .states()
                .iter()
                .filter(|&&s| m.grid.blocks(s))
                .count();
            assert_eq!(blocked, cells, "{name}");
            assert_eq!((m.paper_start, m.paper_goal), (s, g));
            assert_eq!(m.start, Cell::new(s[0] - 1, s[1] - 1));
            assert_eq!(m.goal, Cell::new(g[0] - 1, g[1] - 1));
            assert!(!m.grid.is_blocked(m.start) && !m.grid.is_blocked(m.goal));
        }
        // The paper's ratios: 23%, 27%, 37.56% (and ours for the 30x30 map: 25%).
        let ratios: Vec<f64> = maps.iter().map(|m| m.grid.obstacle_ratio()).collect();
        assert_eq!(ratios, vec![0.23, 0.25, 0.27, 0.3756]);
    }

    #[test]
    fn start_and_goal_connected_under_every_diagonal_rule() {
        for m in paper_maps_embedded().unwrap() {
            for rule in [
                DiagonalRule::Any,
                DiagonalRule::OneFree,
                DiagonalRule::NoCornerCutting,
            ] {
                let mut a = AStar::new(AStarConfig {
                    heuristic: Heuristic::Octile,
                    diagonal: rule,
                });
                assert!(
                    a.plan(&m.grid, m.start, m.goal).is_ok(),
                    "{} {rule:?}",
                    m.name
                );
            }
        }
    }

    #[test]
    fn fusion_obstacle_cells_are_free_and_on_the_way() {
        let maps = paper_maps_embedded().unwrap();
        let m = &maps[1];
        for (x, y) in [(21, 12), (23, 8), (27, 5), (24, 7), (25, 6), (26, 6)] {
            let c = paper_cell(&m.grid, x, y).unwrap();
            assert!(!m.grid.is_blocked(c), "({x}, {y})");
        }
        // The unknown obstacle (21, 12) lies on the conventional (paper) path.
        let mut a = PlannerConfig::Astar(AStarConfig {
            heuristic: Heuristic::Euclidean,
            diagonal: DiagonalRule::Any,
        })
        .build();
        let plan = a.plan(&m.grid, m.start, m.goal).unwrap();
        assert!(plan.cells.contains(&paper_cell(&m.grid, 21, 12).unwrap()));
    }

    #[test]
    fn ten_by_ten_matches_table_3_conventional_shape() {
        let maps = paper_maps_embedded().unwrap();
        let rows = compare_global(&maps[0], 1, &paper_methods()[..1], PAPER_BASELINE);
        let r = &rows[0];
        // 4 straight + 7 diagonal steps, 4 turns of 45 degrees (paper: 13.89 m, 4, 180).
        assert!((r.length - (4.0 + 7.0 * 2f64.sqrt())).abs() < 1e-9);
        assert_eq!(r.turns, 4);
        assert!((r.turning_angle_deg - 180.0).abs() < 1e-9);
    }

    #[test]
    fn compare_global_rows_and_conventional_length() {
        let maps = paper_maps_embedded().unwrap();
        for m in &maps {
            let methods = paper_methods();
            let rows = compare_global(m, 2, &methods, PAPER_BASELINE);
            assert_eq!(rows.len(), methods.len());
            for (r, (name, spec)) in rows.iter().zip(&methods) {
                assert_eq!(&r.method, name);
                assert_eq!(&r.config, spec);
                assert!(r.found && r.length > 0.0 && r.expanded > 0);
                assert_eq!(r.times_ms.len(), 2);
                assert!(r.planning_ms_mean >= 0.0 && r.planning_ms_sd >= 0.0);
            }
            assert!(rows[0].vs_baseline.is_none() && rows[1].vs_baseline.is_some());
            // A named baseline anywhere in the list: its row has no test, the others do.
            let improved = RowKey::from(GlobalMethod::ImprovedPaper);
            let again = compare_global(m, 2, &methods[..3], improved);
            assert!(again[1].vs_baseline.is_none());
            assert!(again[0].vs_baseline.is_some() && again[2].vs_baseline.is_some());
            let none = compare_global(m, 2, &methods[2..], PAPER_BASELINE);
            assert!(none.iter().all(|r| r.vs_baseline.is_none()));
            for (i, rule) in [(0, DiagonalRule::Any), (2, DiagonalRule::NoCornerCutting)] {
                let mut a = AStar::new(AStarConfig {
                    heuristic: Heuristic::Octile,
                    diagonal: rule,
                });
                a.plan(&m.grid, m.start, m.goal).unwrap();
                let best = a.last_cost().unwrap();
                assert!((rows[i].length - best).abs() < 1e-9, "{} row {i}", m.name);
            }
        }
    }

    #[test]
    fn ablation_rows_and_none_is_conventional() {
        let a = ablation_configs(&ImprovedConfig::paper());
        let names: Vec<String> = a.iter().map(|(n, _)| n.to_string()).collect();
        assert_eq!(
            names,
            [
                "none",
                "prune only",
                "adaptive heuristic only",
                "turn cost only",
                "smoothing only",
                "all but prune",
                "all but adaptive heuristic",
                "all but turn cost",
                "all but smoothing",
                "all"
            ]
        );
        assert_eq!(a[9].1, PlannerConfig::Improved(ImprovedConfig::paper()));
        let b = ablation_configs(&exp_pos_paper());
        assert_eq!(b[9].1, PlannerConfig::Improved(exp_pos_paper()));
        let maps = paper_maps_embedded().unwrap();
        let m = &maps[2];
        let rows = compare_global(m, 1, &a, ABLATION_BASELINE);
        assert_eq!(rows.len(), 10);
        let mut conv = AStar::new(AStarConfig {
            heuristic: Heuristic::Euclidean,
            diagonal: DiagonalRule::NoCornerCutting,
        });
        conv.plan(&m.grid, m.start, m.goal).unwrap();
        assert!((rows[0].length - conv.last_cost().unwrap()).abs() < 1e-9);
        // Adaptive heuristic alone keeps the optimal length; without smoothing no module makes
        // the path shorter than the grid's shortest (smoothing may: its polyline is any-angle).
        assert!((rows[2].length - rows[0].length).abs() < 1e-9);
        for i in [1, 2, 3, 8] {
            assert!(
                rows[i].length >= rows[0].length - 1e-9,
                "{}",
                rows[i].method
            );
        }
    }

    #[test]
    fn global_report_is_deterministic_apart_from_times() {
        let maps = paper_maps_embedded().unwrap();
        let strip = |r: &MapReport| {
            let mut r = r.clone();
            for row in r
                .methods
                .iter_mut()
                .chain(r.ablation.iter_mut())
                .chain(r.ablation_exp_pos.iter_mut())
            {
                row.planning_ms_mean = 0.0;
                row.planning_ms_sd = 0.0;
                row.vs_baseline = None;
                row.vs_baseline_wilcoxon = None;
                row.time_ratio_vs_baseline = None;
                row.times_ms.clear();
            }
            r.t_test = None;
            r.wilcoxon = None;
            r.time_ratio = None;
            r.t_test_same_rule = None;
            r
        };
        let a = global_report(&maps[1], 2);
        let b = global_report(&maps[1], 2);
        assert_eq!(strip(&a), strip(&b));
        assert_eq!(a.repeats, 2);
        assert!(a.t_test.is_some() && a.t_test_same_rule.is_some());
        assert_eq!(a.ablation.len(), 10);
        assert_eq!(a.ablation_exp_pos.len(), 10);
        let v = verdict(std::slice::from_ref(&a));
        assert_eq!(v.len(), 3);
        assert_eq!(v[0].method, GlobalMethod::ImprovedPaper);
        let none = a.ablation_row(Ablation::None).unwrap();
        assert_eq!(none.method, RowKey::Ablation(Ablation::None));
        assert_eq!(
            a.method(GlobalMethod::ImprovedDefault).unwrap().config,
            GlobalMethod::ImprovedDefault.spec()
        );
        // The paper's 30x30 figures: 278 -> 104 nodes, 38.69 -> 40.83 m.
        assert!((v[0].paper_nodes_pct - 100.0 * (104.0 - 278.0) / 278.0).abs() < 1e-9);
        // Eq. 15 as printed expands more than the conventional A*; the inverted sign fewer.
        assert!(
            !v[0].reproduces_reduction && v[1].reproduces_reduction,
            "{v:?}"
        );
    }

    #[test]
    fn manifest_errors_name_the_problem() {
        let dir = Path::new("m");
        let toml = |ratio: &str, cells: usize, start: &str| {
            format!(
                "[[map]]\nname = \"10x10\"\nfile = \"t.txt\"\npaper_start = {start}\npaper_goal = [3, 1]\n\
                 obstacle_ratio = {ratio}\nobstacle_cells = {cells}\n"
            )
        };
        let open = |_: &str| Ok(("...\n.#.\n...\n".to_string(), dir.join("t.txt")));
        let ok = load(&toml("0.1111", 1, "[1, 3]"), &dir.join(MANIFEST), open).unwrap();
        assert_eq!(ok[0].start, Cell::new(0, 2));
        let e = load(&toml("0.1111", 2, "[1, 3]"), &dir.join(MANIFEST), open).unwrap_err();
        assert!(matches!(
            e,
            ExperimentError::ObstacleCount {
                expected: 2,
                got: 1,
                ..
            }
        ));
        let e = load(&toml("0.1111", 1, "[2, 2]"), &dir.join(MANIFEST), open).unwrap_err();
        assert!(e.to_string().contains("paper_start (2, 2)"), "{e}");
        assert!(e.to_string().contains("an obstacle"), "{e}");
        let e = load(&toml("0.1111", 1, "[4, 3]"), &dir.join(MANIFEST), open).unwrap_err();
        assert!(e.to_string().contains("outside the map"), "{e}");
        let other = toml("0.1111", 1, "[1, 3]").replace("10x10", "mine");
        let e = load(&other, &dir.join(MANIFEST), open).unwrap_err();
        assert!(
            e.to_string()
                .contains("map `mine` is not one of the paper's maps"),
            "{e}"
        );
        let old = format!("{}paper_p_value = 0.5\n", toml("0.1111", 1, "[1, 3]"));
        let e = load(&old, &dir.join(MANIFEST), open).unwrap_err();
        assert!(e.to_string().contains("paper_p_value"), "{e}");
        let e = load("[[map]]\nname = 3\n", &dir.join(MANIFEST), open).unwrap_err();
        assert!(matches!(e, ExperimentError::File(FileError::Toml { .. })));
        assert!(e.to_string().starts_with("m/paper-maps.toml:"), "{e}");
    }
}
