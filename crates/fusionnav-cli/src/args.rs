//! The raw command line, as typed; `cmd` validates it into library configurations.

use crate::cmd::shard::Shard;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// A `--profile` value.
fn parse_profile(s: &str) -> Result<fusionnav::nav::Profile, String> {
    s.parse()
}

/// A `--mover-visibility` value.
fn parse_mover_visibility(s: &str) -> Result<fusionnav::sim::sensor::MoverVisibility, String> {
    s.parse()
}

/// Navigation for mobile robots on occupancy-grid maps: the paper's improved A*, DWA and their
/// fusion, with the baselines, on ROS map_server maps, Moving AI maps and text grids.
#[derive(Parser, Debug)]
#[command(name = "fusionnav", version, about, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
    /// Limits on memory and work (any command).
    #[command(flatten)]
    pub limits: LimitArgs,
}

/// Subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Size, resolution, origin and cell counts of a map.
    Info(InfoArgs),
    /// Plan a path between two cells.
    Plan(PlanArgs),
    /// Run every query of a Moving AI scenario file and compare with the optimal lengths.
    Scen(ScenArgs),
    /// Show what fusionnav does on maps built into the binary.
    Demo(DemoArgs),
    /// Rerun the paper's experiments.
    Experiment(ExperimentArgs),
    /// Simulate one navigation episode of a scenario.
    Simulate(SimulateArgs),
    /// Tune the DWA weights of astar-ga-dwa offline with the paper's genetic algorithm.
    Tune(TuneArgs),
    /// Run astar-dwa, m-astar-dwa and astar-ga-dwa on scenarios: the paper's Table 9.
    Compare(CompareArgs),
    /// Generate random scenarios in the paper's style (map + scenario TOML per seed).
    Generate(GenerateArgs),
    /// Combine the shard files of a `--shard K/N` run into the report one run prints.
    Merge(MergeArgs),
    /// Play an episode in the browser: serves one self-contained page on 127.0.0.1.
    View(ViewArgs),
    /// The navigation benchmark: make a set (`--make`), or run every method in both profiles
    /// on a folder of scenarios and print reached / collision / stuck / timeout with 95% Wilson
    /// intervals, paired time ratios and the recoveries that fired.
    BenchNav(BenchNavArgs),
}

/// `fusionnav view`.
#[derive(Args, Debug)]
pub struct ViewArgs {
    /// A scenario file (TOML; the episode is simulated first) or a folder written by
    /// `simulate --episode DIR` (its `episode.json`).
    pub episode: PathBuf,
    /// The fusion method, for a scenario: astar-dwa, m-astar-dwa or astar-ga-dwa.
    #[arg(long, default_value = "astar-ga-dwa")]
    pub method: String,
    /// DWA weights file, for a scenario (as `simulate --weights`).
    #[arg(long, value_name = "FILE.toml")]
    pub weights: Option<PathBuf>,
    /// Port on 127.0.0.1 (0: any free port; the port is printed).
    #[arg(long, default_value_t = 0)]
    pub port: u16,
    /// Open the page in the desktop's browser (xdg-open, open or start).
    #[arg(long)]
    pub open: bool,
    /// Write the page to this file and exit instead of serving it.
    #[arg(long, value_name = "FILE.html")]
    pub html: Option<PathBuf>,
    /// Overwrite the --html file if it exists.
    #[arg(long)]
    pub force: bool,
}

/// `fusionnav bench-nav`.
#[derive(Args, Debug)]
pub struct BenchNavArgs {
    /// Folder of scenarios (written there with `--make`); not needed with `--barn`.
    #[arg(required_unless_present = "barn")]
    pub dir: Option<PathBuf>,
    /// Run the BARN worlds (`world_NNN.txt`) of this folder, built into scenarios in memory
    /// (with `--make`: write their scenario files into DIR), scored as the challenge scores.
    #[arg(long, value_name = "WORLDS")]
    pub barn: Option<PathBuf>,
    /// With `--barn`: which worlds (tune: index a multiple of 4; report: the other even ones).
    #[arg(long, default_value = "report", value_parser = parse_split)]
    pub split: fusionnav_experiments::barn::Split,
    /// Reference path lengths for the BARN score (`world,reference_path_m`); default with
    /// `--barn`: its `reference_paths.csv`.
    #[arg(long, value_name = "FILE.csv")]
    pub reference_paths: Option<PathBuf>,
    /// Make the set instead of running it: six map families x two scales x `--per-cell`.
    #[arg(long)]
    pub make: bool,
    /// With `--make`: seed of the first scenario of each (family, scale).
    #[arg(long, default_value_t = 1000)]
    pub first_seed: u64,
    /// With `--make`: scenarios per (family, scale).
    #[arg(long, default_value_t = 9)]
    pub per_cell: usize,
    /// With `--make`: put this before every scenario name.
    #[arg(long, default_value = "")]
    pub prefix: String,
    /// With `--make`: moving obstacles per scenario.
    #[arg(long, default_value_t = 1)]
    pub movers: usize,
    /// With `--make`: their speeds, uniform in MIN,MAX m/s.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.3,1.0",
        value_name = "MIN,MAX"
    )]
    pub mover_speed: Vec<f64>,
    /// With `--make`: movers cross the route next to a narrow place of the path.
    #[arg(long)]
    pub narrow_crossings: bool,
    /// With `--make`: the folder of the Moving AI maps the families are cut from.
    #[arg(long, default_value = "crates/fusionnav/tests/data/movingai")]
    pub maps: PathBuf,
    /// With `--make`: replace files that exist.
    #[arg(long)]
    pub force: bool,
    /// Profiles to run (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "paper,robust", value_parser = parse_profile)]
    pub profiles: Vec<fusionnav::nav::Profile>,
    /// Weights of astar-ga-dwa (from `tune`); default: the method's own.
    #[arg(long, value_name = "FILE.toml")]
    pub weights: Option<PathBuf>,
    /// Print the failed episodes with why they ended.
    #[arg(long)]
    pub failures: bool,
    /// Turn on the robust profile's crossing gate in every scenario (`[navigator]
    /// crossing_gate = true`, the default: wait outside a mover's lane until it can be crossed).
    #[arg(long, conflicts_with = "no_crossing_gate")]
    pub crossing_gate: bool,
    /// Turn the robust profile's crossing gate off in every scenario (`[navigator]
    /// crossing_gate = false`: the navigator before session 20).
    #[arg(long)]
    pub no_crossing_gate: bool,
    /// Turn on the robust profile's speed plan in every scenario (`[navigator] speed_plan =
    /// true`: the speed along the path planned around the movers' predicted walks).
    #[arg(long)]
    pub speed_plan: bool,
    /// Give the robot a perfect tracker in every scenario (`[sim] exact_movers = true`: each
    /// mover seen with its true velocity and turning point), to measure what better prediction
    /// could give.
    #[arg(long)]
    pub exact_movers: bool,
    /// Let the tracker's lost tracks coast in every scenario (`[navigator.tracker] coast =
    /// true`: a walker back in sight keeps its heading, a lost patrol is predicted on).
    #[arg(long)]
    pub coast: bool,
    /// Let the tracker expect every walker it has not seen turning to turn back within this
    /// many metres, in every scenario (`[navigator.tracker] walker_turn_back`; 0, the default:
    /// at any moment, so the robot keeps clear of where it would be if it came back; inf: it
    /// walks on at constant velocity).
    #[arg(long, value_name = "M")]
    pub walker_turn_back: Option<f64>,
    /// Set how fast (m/s) a mover hidden behind a corner may come out, in every scenario
    /// (`[navigator] hidden_mover_speed`; default 1.0: the robot drives slowly enough to stop
    /// for one; 0: no such cap, as before session 24).
    #[arg(long, value_name = "M/S")]
    pub hidden_mover_speed: Option<f64>,
    /// How the simulated sensor tells a mover in line of sight, in every scenario (`[sim]
    /// mover_visibility`): `silhouette` (part of its disc faces the robot; the robust
    /// profile's default) or `centre` (its centre; the paper profile's, and the sensor of the
    /// benchmarks before session 16).
    #[arg(long, value_name = "centre|silhouette", value_parser = parse_mover_visibility)]
    pub mover_visibility: Option<fusionnav::sim::sensor::MoverVisibility>,
    /// Each row then counts scenarios x phases episodes, and a second table gives the goals
    /// reached per phase, and the scenarios reached at some phase and at every phase.
    #[command(flatten)]
    pub phases: MoverPhases,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

fn parse_split(s: &str) -> Result<fusionnav_experiments::barn::Split, String> {
    s.parse()
}

/// `fusionnav generate`.
#[derive(Args, Debug)]
pub struct GenerateArgs {
    /// Folder to write `PREFIX-SEED.txt` (map) and `PREFIX-SEED.toml` (scenario) into.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// File name prefix.
    #[arg(long, default_value = "scenario")]
    pub prefix: String,
    /// Seeds: `N`, `A..B` (inclusive) or a comma list.
    #[arg(long, default_value = "1..8")]
    pub seeds: String,
    /// Fraction of the map's cells that are known obstacles (default 0.25, as the paper's 30 x 30).
    #[arg(long)]
    pub density: Option<f64>,
    /// Overwrite files that exist.
    #[arg(long)]
    pub force: bool,
}

/// What a tuning run minimises.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum ObjectiveArg {
    /// Navigation execution time (s) + path length (m).
    TimePlusLength,
    /// Navigation execution time (s).
    Time,
    /// Path length (m).
    Length,
}

/// How a set of scenarios makes one objective value.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum AggregateArg {
    /// The mean cost when every run succeeds, else the penalty (eq. 24 over the set).
    AnyFailure,
    /// The mean over runs, a failed run costing the penalty.
    MeanWithPenalties,
}

/// Which DWA weights the GA tunes.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GenesArg {
    /// The paper's genome [velocity, heading, clearance] (eq. 29); path and time_to_collision stay at astar-ga-dwa's defaults
    Paper,
    /// One gene per critic, in the DWA's critic order: [velocity, heading, clearance, path, time_to_collision]
    All,
}

/// `fusionnav tune`.
#[derive(Args, Debug)]
pub struct TuneArgs {
    /// Scenario files, or folders of `.toml` scenarios.
    #[arg(long, value_name = "FILES|DIR", num_args = 1.., required = true)]
    pub scenarios: Vec<PathBuf>,
    /// Generations, the random initial population included (paper: 30).
    #[arg(long, default_value_t = 30)]
    pub generations: usize,
    /// Individuals per generation (paper: 20).
    #[arg(long, default_value_t = 20)]
    pub population: usize,
    /// Seed of the GA's random generator.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Keep the best individual from one generation to the next (the paper has no elitism).
    #[arg(long)]
    pub elitism: bool,
    /// The scalar J a successful run costs.
    #[arg(long, value_enum, default_value_t = ObjectiveArg::TimePlusLength)]
    pub objective: ObjectiveArg,
    /// How several scenarios make one value.
    #[arg(long, value_enum, default_value_t = AggregateArg::AnyFailure)]
    pub aggregate: AggregateArg,
    /// Which weights are genes, each searched in [0, 1]
    #[arg(long, value_enum, default_value_t = GenesArg::Paper)]
    pub genes: GenesArg,
    /// Worker threads for the evaluations (default: one per core); results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Each phase counts as a scenario of its own (`NAME@3s`), so that the fitness is not the
    /// luck of one meeting with the movers.
    #[command(flatten)]
    pub phases: MoverPhases,
    /// Behaviour profile, overriding each scenario's `profile`: `paper` (the paper's navigator
    /// and values) or `robust` (following without orbiting, prediction, recovery).
    #[arg(long, value_name = "paper|robust", value_parser = parse_profile)]
    pub profile: Option<fusionnav::nav::Profile>,
    /// Write the tuned weights here (the file `simulate --weights` and `compare --weights` read).
    #[arg(long, value_name = "FILE.toml")]
    pub out: Option<PathBuf>,
    /// Write one CSV row per generation (best, mean, worst, best weights) for a convergence plot.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Draw the convergence curve (best, mean per generation) into this SVG or PNG file.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Overwrite output files that exist.
    #[arg(long)]
    pub force: bool,
}

/// `fusionnav compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Scenario files, or folders of `.toml` scenarios.
    #[arg(long, value_name = "FILES|DIR", num_args = 1.., required = true)]
    pub scenarios: Vec<PathBuf>,
    /// Weights of astar-ga-dwa (from `tune`); default: the method's documented defaults.
    #[arg(long, value_name = "FILE.toml")]
    pub weights: Option<PathBuf>,
    /// Runs per scenario with seeds seed, seed+1, ... (only scenarios with sensor noise differ).
    #[arg(long, default_value_t = 1)]
    pub seeds: usize,
    /// Behaviour profile, overriding each scenario's `profile`: `paper` (the paper's navigator
    /// and values) or `robust` (following without orbiting, prediction, recovery).
    #[arg(long, value_name = "paper|robust", value_parser = parse_profile)]
    pub profile: Option<fusionnav::nav::Profile>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Slicing and reproducible output.
    #[command(flatten)]
    pub sweep: SweepArgs,
    /// Chart: the navigation time per method beside the paper's Table 9 for the paper's
    /// scenarios, else astar-ga-dwa's paired ratios to each baseline per scenario.
    #[command(flatten)]
    pub out: FigureArgs,
}

/// `fusionnav merge`.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The shard files (`--shard K/N` output of one `scen` or `compare` run), in any order.
    #[arg(required = true, num_args = 1..)]
    pub files: Vec<PathBuf>,
    /// Print the report as one JSON object (as `--json` of a single run).
    #[arg(long)]
    pub json: bool,
}

/// `fusionnav simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// The fusion method: astar-dwa, m-astar-dwa or astar-ga-dwa.
    #[arg(long, default_value = "astar-ga-dwa")]
    pub method: String,
    /// DWA weights file (`[weights]` heading, clearance, velocity, path), e.g. from `tune`.
    #[arg(long, value_name = "FILE.toml")]
    pub weights: Option<PathBuf>,
    /// Behaviour profile, overriding each scenario's `profile`: `paper` (the paper's navigator
    /// and values) or `robust` (following without orbiting, prediction, recovery).
    #[arg(long, value_name = "paper|robust", value_parser = parse_profile)]
    pub profile: Option<fusionnav::nav::Profile>,
    /// Every moving obstacle this many seconds further into its walk at the start (added to
    /// each one's `phase`): a `bench-nav --mover-phases` run of the scenario.
    #[arg(long, value_name = "S")]
    pub mover_phase: Option<f64>,
    /// Print one JSON object with the metrics.
    #[arg(long)]
    pub json: bool,
    /// Print every resolved setting (robot, DWA, navigator, sim, costmap) with where it came
    /// from (`default`, `derived: <formula>`, `file`) and exit without simulating.
    #[arg(long)]
    pub print_config: bool,
    /// Write the per-cycle trace (time, pose, command, sub-goal) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<PathBuf>,
    /// Write the episode for `fusionnav view DIR` into this folder (`episode.json`, and
    /// `viewer.html`, the page itself, which opens without a server).
    #[arg(long, value_name = "DIR")]
    pub episode: Option<PathBuf>,
    /// Also print wall-clock statistics (not deterministic): per control cycle, per map update
    /// and per replan mean, p99 and max, the planner waits and the simulated / real time ratio.
    #[arg(long)]
    pub timing: bool,
    /// Record the episode as a rosbag2 directory (metadata.yaml + one MCAP file, CDR, ROS 2
    /// Jazzy types, simulated time) for `ros2 bag play` and Foxglove. DIR must not exist.
    #[arg(long, value_name = "DIR")]
    pub rosbag: Option<PathBuf>,
    /// Figure (map, obstacles, global path, key nodes, trajectory) and overwrite options.
    #[command(flatten)]
    pub out: FigureArgs,
}

/// `fusionnav experiment`.
#[derive(Args, Debug)]
pub struct ExperimentArgs {
    /// Which experiment.
    #[command(subcommand)]
    pub which: ExperimentKind,
}

/// The experiments.
#[derive(Subcommand, Debug)]
pub enum ExperimentKind {
    /// Conventional vs improved A* on the paper's four maps (Tables 3-7), the ablation, and the
    /// same comparison over Moving AI scenario files.
    Global(GlobalExperimentArgs),
}

/// `fusionnav experiment global`.
#[derive(Args, Debug)]
pub struct GlobalExperimentArgs {
    /// Folder with the paper's maps and `paper-maps.toml` (default: the copies built into the binary).
    #[arg(long, value_name = "DIR")]
    pub maps: Option<PathBuf>,
    /// Timed runs per method and map.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub repeats: u32,
    /// Moving AI scenario files (or folders of them) to aggregate over.
    #[arg(long, value_name = "FILES|DIR", num_args = 1..)]
    pub scen: Vec<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Bar chart of the ablation (expanded nodes, turning angle, length as % of 'none').
    #[command(flatten)]
    pub out: FigureArgs,
}

/// How to read a map file.
#[derive(Args, Debug, Clone)]
pub struct MapArgs {
    /// Map format, instead of guessing it from the extension (.map, .yaml/.yml, .txt/.grid).
    #[arg(long, value_enum)]
    pub format: Option<FormatArg>,
    /// How unknown cells are treated.
    #[arg(long, value_enum, default_value_t = UnknownArg::Blocked)]
    pub unknown: UnknownArg,
}

/// Map formats.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum FormatArg {
    /// Moving AI `.map`.
    Movingai,
    /// ROS map_server YAML + PGM/PNG.
    Ros,
    /// Plain text grid.
    Ascii,
}

/// Unknown-cell policies.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum UnknownArg {
    /// Unknown cells are obstacles.
    Blocked,
    /// Unknown cells may be crossed.
    Free,
}

/// `fusionnav info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// The map file.
    pub map: PathBuf,
    /// Map options.
    #[command(flatten)]
    pub map_args: MapArgs,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Global planners.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlannerArg {
    /// Conventional A* (8-connected, octile heuristic).
    Astar,
    /// Dijkstra's algorithm (A* with a zero heuristic): the reference.
    Dijkstra,
    /// The paper's improved A*.
    Improved,
    /// Jump Point Search: A*'s optimal lengths (no-corner-cutting rule only), much faster.
    Jps,
}

/// Diagonal rules.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum DiagonalArg {
    /// Both cardinal neighbours free (Moving AI rule).
    NoCornerCutting,
    /// At least one cardinal neighbour free.
    OneFree,
    /// Any diagonal between free cells.
    Any,
}

/// Heuristics of the conventional A*.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum HeuristicArg {
    /// Octile distance (exact on an empty 8-connected grid).
    Octile,
    /// Euclidean distance.
    Euclidean,
}

/// Planner choice and its options.
#[derive(Args, Debug, Clone)]
pub struct PlannerArgs {
    /// Which planner.
    #[arg(long, value_enum, default_value_t = PlannerArg::Astar)]
    pub planner: PlannerArg,
    /// Diagonal rule (default: no-corner-cutting).
    #[arg(long, value_enum)]
    pub diagonal: Option<DiagonalArg>,
    /// Heuristic (default: octile for astar, euclidean for improved, as the paper's eq. 2).
    #[arg(long, value_enum)]
    pub heuristic: Option<HeuristicArg>,
    /// Improved A*: settings from a TOML file (the keys of `ImprovedConfig`); flags override it.
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// Improved A*: keep all eight neighbours (no Table 1 pruning).
    #[arg(long)]
    pub no_prune: bool,
    /// Improved A*: plain heuristic instead of the adaptive one (eq. 15).
    #[arg(long, conflicts_with = "adaptive_heuristic")]
    pub no_adaptive_heuristic: bool,
    /// Improved A*: the adaptive heuristic's sign: exp-neg is eq. 15 as printed, exp(-P) h
    /// (keeps the optimal cost); exp-pos is exp(+P) h (a weighted A*, cost <= e x optimum;
    /// the default).
    #[arg(long, value_enum, value_name = "SIGN")]
    pub adaptive_heuristic: Option<AdaptiveArg>,
    /// Improved A*: no detour guard (the paper's behaviour).
    #[arg(long, conflicts_with = "detour_bound")]
    pub no_detour_guard: bool,
    /// Improved A*: the detour guard's bound on length / shortest length (default 1.15).
    #[arg(long, value_name = "RATIO")]
    pub detour_bound: Option<f64>,
    /// Improved A*: no turn count in g (eq. 16).
    #[arg(long)]
    pub no_turn_cost: bool,
    /// Improved A*: search (cell, heading) states so length + w * turns is minimised exactly.
    #[arg(long)]
    pub heading_states: bool,
    /// Improved A*: weight w of a turn in g' = g + w M (default 1).
    #[arg(long, value_name = "W")]
    pub turn_weight: Option<f64>,
    /// Improved A*: no eight-neighbour fallback when the pruned search fails (the paper's behaviour).
    #[arg(long)]
    pub no_fallback: bool,
    /// Improved A*: path smoothing.
    #[arg(long, value_enum)]
    pub smooth: Option<SmoothArg>,
    /// Improved A*: obstacle inflation in metres for the smoothing checks (robot radius + margin).
    #[arg(long, value_name = "METRES")]
    pub inflate: Option<f64>,
    /// Stop a search after this many expanded nodes (any planner; Nav2: max_iterations).
    #[arg(long, value_name = "N")]
    pub max_expansions: Option<usize>,
    /// Stop a search after this many seconds (any planner; Nav2: max_planning_time).
    #[arg(long, value_name = "SECONDS")]
    pub time_limit: Option<f64>,
}

/// Signs of the improved A*'s adaptive heuristic.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum AdaptiveArg {
    /// exp(-P(n)) h(n): eq. 15 as printed.
    ExpNeg,
    /// exp(+P(n)) h(n): the inverted sign.
    ExpPos,
}

/// Smoothing of the improved A*'s path.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum SmoothArg {
    /// The paper's turning-point folding (eq. 18-22).
    Fold,
    /// Line-of-sight shortcuts (Theta*-like post-processing).
    LineOfSight,
    /// No smoothing.
    None,
}

/// `fusionnav plan`.
#[derive(Args, Debug)]
pub struct PlanArgs {
    /// The map file.
    #[arg(long)]
    pub map: PathBuf,
    /// Start cell `X,Y` in the map file's convention (Moving AI and text: from the top-left,
    /// y down; ROS: from the lower-left, y up), or metres with `--world`.
    #[arg(long, allow_hyphen_values = true)]
    pub start: String,
    /// Goal cell `X,Y`, as `--start`.
    #[arg(long, allow_hyphen_values = true)]
    pub goal: String,
    /// Take `--start` and `--goal` in world metres (ROS maps: through resolution and origin).
    #[arg(long)]
    pub world: bool,
    /// Plan for a disc robot of this radius: obstacles are inflated by it (exact Euclidean)
    /// before the search, so the path keeps that far from them (any planner).
    #[arg(long, value_name = "METRES", allow_hyphen_values = true)]
    pub robot_radius: Option<f64>,
    /// Plan on a Nav2-style costmap instead: cells within `--robot-radius` (the inscribed
    /// radius) of an obstacle are blocked, and a cost decaying exponentially out to
    /// `--inflation-radius` is added to each step, so the path keeps clear of walls where there
    /// is room (astar, dijkstra and improved; jps refuses).
    #[arg(long)]
    pub costmap: bool,
    /// With `--costmap`: Nav2's `inflation_radius`, m. Default: the robot model's
    /// `r + min(max(2 r, 3 res), ln(252) / k)` (`r` the robot radius, `k` the scaling factor).
    #[arg(
        long,
        value_name = "METRES",
        requires = "costmap",
        allow_hyphen_values = true
    )]
    pub inflation_radius: Option<f64>,
    /// With `--costmap`: Nav2's `cost_scaling_factor`, 1/m. Default: 3.0.
    #[arg(
        long,
        value_name = "PER_METRE",
        requires = "costmap",
        allow_hyphen_values = true
    )]
    pub cost_scaling_factor: Option<f64>,
    /// With `--costmap`: Smac's `cost_travel_multiplier`. Default: 2.0.
    #[arg(
        long,
        value_name = "K",
        requires = "costmap",
        allow_hyphen_values = true
    )]
    pub cost_travel_multiplier: Option<f64>,
    /// Planner options.
    #[command(flatten)]
    pub planner: PlannerArgs,
    /// Map options.
    #[command(flatten)]
    pub map_args: MapArgs,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Figure (map, explored cells, path) and overwrite options.
    #[command(flatten)]
    pub out: FigureArgs,
}

/// `--mover-phases`, shared by `bench-nav` and `tune`.
#[derive(Args, Debug, Clone)]
pub struct MoverPhases {
    /// Run every scenario once per mover phase (s, comma-separated): every moving obstacle that
    /// many seconds further into its walk at the start, the same scenario met at another moment.
    #[arg(
        long = "mover-phases",
        value_delimiter = ',',
        default_value = "0",
        value_name = "S,S,.."
    )]
    pub list: Vec<f64>,
}

impl MoverPhases {
    /// Whether more than the scenarios as written (phase 0 alone) is asked for.
    pub fn given(&self) -> bool {
        fusionnav::sim::Scenario::is_phased(&self.list)
    }
}

/// Where to draw a command's figure.
#[derive(Args, Debug, Clone, Default)]
pub struct FigureArgs {
    /// Draw the figure into this SVG file.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Draw the same figure into this PNG file (rasterised from the SVG, text included).
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Draw the whole map, not only its known part (maps: cropped to the known cells by default).
    #[arg(long)]
    pub full_map: bool,
    /// Overwrite output files that exist.
    #[arg(long)]
    pub force: bool,
}

/// `fusionnav scen`.
#[derive(Args, Debug)]
pub struct ScenArgs {
    /// The Moving AI scenario file.
    pub scen: PathBuf,
    /// The map; by default the file named by the scenario's map field, beside the scenario.
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Planner options.
    #[command(flatten)]
    pub planner: PlannerArgs,
    /// Print one JSON line per query (only JSON lines on stdout; the summary goes to stderr).
    #[arg(long, conflicts_with = "json")]
    pub jsonl: bool,
    /// Also run our JPS, our A*, the `pathfinding` crate's A* and the `grid_pathfinding` crate's
    /// JPS on every query, check their lengths and print their times side by side.
    #[arg(long)]
    pub compare: bool,
    /// Print one JSON object: inputs, summary and every query.
    #[arg(long)]
    pub json: bool,
    /// Slicing and reproducible output.
    #[command(flatten)]
    pub sweep: SweepArgs,
}

/// Options of the commands that sweep a work list (`scen`, `compare`).
#[derive(Args, Debug, Clone, Copy, Default)]
pub struct SweepArgs {
    /// Run only the K-th of N deterministic slices of the work list and print its shard file
    /// (JSON) for `fusionnav merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// Write 0 for every time measured, so that the output is the same byte for byte on every
    /// run (merged shards then compare equal to one run).
    #[arg(long)]
    pub no_timings: bool,
}

/// `fusionnav demo`.
#[derive(Args, Debug)]
pub struct DemoArgs {
    /// Folder for the figures, the animation and `index.html` (created if missing).
    #[arg(long, value_name = "DIR", default_value = "fusionnav-demo")]
    pub out: PathBuf,
    /// Write into DIR even when it is not empty and was not made by `fusionnav demo` (files of
    /// the demo's names are overwritten; nothing else is touched).
    #[arg(long)]
    pub force: bool,
}

/// The budgets of `fusionnav::limits` (defaults there), accepted by every command.
#[derive(Args, Debug, Clone, Default)]
pub struct LimitArgs {
    /// Most cells of a map (default 2^28 = 268435456).
    #[arg(long, global = true, value_name = "N")]
    pub max_cells: Option<u64>,
    /// Most bytes read from one input file (default 2^30).
    #[arg(long, global = true, value_name = "BYTES")]
    pub max_input_bytes: Option<u64>,
    /// Most GA evaluations, population x generations (default 1000000).
    #[arg(long, global = true, value_name = "N")]
    pub max_ga_evaluations: Option<u64>,
    /// Most DWA rollout steps (samples x steps) per control cycle (default 1000000).
    #[arg(long, global = true, value_name = "N")]
    pub max_rollout_steps: Option<u64>,
    /// Most control cycles of one simulated episode (default 1000000).
    #[arg(long, global = true, value_name = "N")]
    pub max_sim_steps: Option<u64>,
}
