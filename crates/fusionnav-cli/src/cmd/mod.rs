//! Subcommands: each turns validated arguments into library calls and prints the results.

mod bench_nav;
mod compare;
mod demo;
mod experiment;
mod generate;
mod info;
mod plan;
mod scen;
pub mod shard;
mod simulate;
mod tune;
mod view;

use crate::args::{
    AdaptiveArg, Cli, Command, DiagonalArg, FigureArgs, FormatArg, HeuristicArg, LimitArgs,
    MapArgs, PlannerArg, PlannerArgs, SmoothArg, UnknownArg,
};
use crate::outputs::{Output, Outputs};
use crate::usage;
use anyhow::{bail, Context, Result};
use fusionnav::global::astar::{AStar, AStarConfig, Heuristic};
use fusionnav::global::{
    AdaptiveHeuristic, GlobalPlanner, ImprovedAStar, ImprovedConfig, JumpPointSearch, SearchLimits,
    Smoothing,
};
use fusionnav::grid::{DiagonalRule, UnknownPolicy};
use fusionnav::io::{self, LoadedMap, MapFormat};
use fusionnav::limits::Budget;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

/// The budgets of this run (set once from the command line by [`run`]).
static BUDGET: std::sync::OnceLock<Budget> = std::sync::OnceLock::new();

/// The budgets of this run: `fusionnav::limits`'s defaults, raised or lowered by the flags.
pub fn budget() -> Budget {
    BUDGET.get().copied().unwrap_or_default()
}

fn budget_of(a: &LimitArgs) -> Budget {
    let d = Budget::default();
    Budget {
        max_cells: a.max_cells.unwrap_or(d.max_cells),
        max_input_bytes: a.max_input_bytes.unwrap_or(d.max_input_bytes),
        max_ga_evaluations: a.max_ga_evaluations.unwrap_or(d.max_ga_evaluations),
        max_rollout_steps: a.max_rollout_steps.unwrap_or(d.max_rollout_steps),
        max_sim_steps: a.max_sim_steps.unwrap_or(d.max_sim_steps),
    }
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode> {
    let _ = BUDGET.set(budget_of(&cli.limits));
    match cli.command {
        Command::Info(a) => info::run(&a),
        Command::Plan(a) => plan::run(&a),
        Command::Scen(a) => scen::run(&a),
        Command::Demo(a) => demo::run(&a),
        Command::Experiment(a) => experiment::run(&a),
        Command::Simulate(a) => simulate::run(&a),
        Command::Tune(a) => tune::run(&a),
        Command::Compare(a) => compare::run(&a),
        Command::Generate(a) => generate::run(&a),
        Command::BenchNav(a) => bench_nav::run(&a),
        Command::View(a) => view::run(&a),
        Command::Merge(a) => merge(&a),
    }
}

/// `fusionnav merge`: the shards' report, by the command that made them.
fn merge(args: &crate::args::MergeArgs) -> Result<ExitCode> {
    let (kind, inputs, items) = shard::read_shards(&args.files)?;
    match kind.as_str() {
        "scen" => scen::merged(inputs, items, args.json),
        "compare" => compare::merged(inputs, items, args.json),
        other => bail!("shards of `{other}` cannot be merged by this version"),
    }
}

/// Loads a map with the format and unknown policy the user asked for.
pub fn load_map(path: &Path, args: &MapArgs) -> Result<LoadedMap> {
    let format = args.format.map(|f| match f {
        FormatArg::Movingai => MapFormat::MovingAi,
        FormatArg::Ros => MapFormat::Ros,
        FormatArg::Ascii => MapFormat::Ascii,
    });
    let mut map = io::read_map_within(path, format, &budget())?;
    map.grid.set_unknown_policy(match args.unknown {
        UnknownArg::Blocked => UnknownPolicy::Blocked,
        UnknownArg::Free => UnknownPolicy::Free,
    });
    Ok(map)
}

/// Parses `X,Y` (integers, or reals when `real` is set).
pub fn parse_pair(flag: &str, text: &str) -> Result<(f64, f64)> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(usage!("{flag} `{text}`: expected X,Y"));
    }
    let num = |s: &str| -> Result<f64> {
        let v: f64 = s
            .parse()
            .map_err(|_| usage!("{flag} `{text}`: `{s}` is not a number"))?;
        if !v.is_finite() {
            return Err(usage!("{flag} `{text}`: `{s}` is not finite"));
        }
        Ok(v)
    };
    Ok((num(parts[0])?, num(parts[1])?))
}

/// Parses `X,Y` as integer cell coordinates.
pub fn parse_cell_pair(flag: &str, text: &str) -> Result<(i64, i64)> {
    let (x, y) = parse_pair(flag, text)?;
    if x.fract() != 0.0 || y.fract() != 0.0 || x.abs() > 1e12 || y.abs() > 1e12 {
        return Err(usage!(
            "{flag} `{text}`: cell coordinates must be integers (use --world for metres)"
        ));
    }
    Ok((x as i64, y as i64))
}

/// The diagonal rule chosen, or the default.
pub fn diagonal_rule(arg: Option<DiagonalArg>) -> DiagonalRule {
    match arg {
        None | Some(DiagonalArg::NoCornerCutting) => DiagonalRule::NoCornerCutting,
        Some(DiagonalArg::OneFree) => DiagonalRule::OneFree,
        Some(DiagonalArg::Any) => DiagonalRule::Any,
    }
}

/// The conventional heuristic chosen.
pub fn heuristic(arg: Option<HeuristicArg>, default: Heuristic) -> Heuristic {
    match arg {
        None => default,
        Some(HeuristicArg::Octile) => Heuristic::Octile,
        Some(HeuristicArg::Euclidean) => Heuristic::Euclidean,
    }
}

/// Builds the planner the arguments ask for.
pub fn build_planner(args: &PlannerArgs) -> Result<Box<dyn GlobalPlanner>> {
    let diagonal = diagonal_rule(args.diagonal);
    if args.planner != PlannerArg::Improved && has_improved_options(args) {
        return Err(usage!("--config, --no-prune, --no-adaptive-heuristic, --adaptive-heuristic, --no-detour-guard, --detour-bound, --no-turn-cost, --heading-states, --turn-weight, --no-fallback, --smooth and --inflate apply to --planner improved only"));
    }
    let mut planner: Box<dyn GlobalPlanner> = match args.planner {
        PlannerArg::Astar => Box::new(AStar::new(AStarConfig {
            heuristic: heuristic(args.heuristic, Heuristic::Octile),
            diagonal,
        })),
        PlannerArg::Dijkstra => {
            if args.heuristic.is_some() {
                return Err(usage!("--heuristic does not apply to dijkstra"));
            }
            Box::new(AStar::dijkstra(diagonal))
        }
        PlannerArg::Improved => Box::new(ImprovedAStar::new(improved_config(args)?)),
        PlannerArg::Jps => {
            if args.heuristic.is_some() {
                bail!("--heuristic does not apply to jps (it uses the octile distance)");
            }
            if diagonal != DiagonalRule::NoCornerCutting {
                bail!("--planner jps supports --diagonal no-corner-cutting only");
            }
            Box::new(JumpPointSearch::default())
        }
    };
    planner.set_limits(search_limits(args)?);
    Ok(planner)
}

/// The `--max-expansions` and `--time-limit` bounds.
pub fn search_limits(args: &PlannerArgs) -> Result<SearchLimits> {
    let time_limit = match args.time_limit {
        None => None,
        Some(t) if t.is_finite() && t > 0.0 && t < 1e9 => Some(Duration::from_secs_f64(t)),
        Some(t) => bail!("--time-limit {t}: expected a number of seconds > 0"),
    };
    if args.max_expansions == Some(0) {
        bail!("--max-expansions 0: expected at least 1");
    }
    Ok(SearchLimits {
        max_expansions: args.max_expansions,
        time_limit,
    })
}

/// The improved A*'s configuration: defaults, then `--config`, then the flags.
pub fn improved_config(args: &PlannerArgs) -> Result<ImprovedConfig> {
    let mut c = match &args.config {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
            ImprovedConfig::from_toml_str(text).with_context(|| format!("{}", path.display()))?
        }
        None => ImprovedConfig::default(),
    };
    if args.diagonal.is_some() {
        c.diagonal = diagonal_rule(args.diagonal);
    }
    c.heuristic = heuristic(args.heuristic, c.heuristic);
    c.prune &= !args.no_prune;
    if args.no_adaptive_heuristic {
        c.adaptive_heuristic = AdaptiveHeuristic::Off;
    }
    match args.adaptive_heuristic {
        Some(AdaptiveArg::ExpNeg) => c.adaptive_heuristic = AdaptiveHeuristic::ExpNeg,
        Some(AdaptiveArg::ExpPos) => c.adaptive_heuristic = AdaptiveHeuristic::ExpPos,
        None => {}
    }
    c.detour_guard &= !args.no_detour_guard;
    if let Some(b) = args.detour_bound {
        c.detour_guard = true;
        c.detour_bound = b;
    }
    c.turn_cost &= !args.no_turn_cost;
    c.heading_states |= args.heading_states;
    c.fallback &= !args.no_fallback;
    if let Some(w) = args.turn_weight {
        c.turn_weight = w;
    }
    if let Some(r) = args.inflate {
        c.inflation_radius_m = r;
    }
    if let Some(s) = args.smooth {
        c.smoothing = match s {
            SmoothArg::Fold => Smoothing::Fold,
            SmoothArg::LineOfSight => Smoothing::LineOfSight,
            SmoothArg::None => Smoothing::None,
        };
    }
    c.validate().map_err(|e| usage!("{e}"))?;
    Ok(c)
}

/// Whether any improved-A* option was given.
pub fn has_improved_options(a: &PlannerArgs) -> bool {
    a.config.is_some()
        || a.no_prune
        || a.no_adaptive_heuristic
        || a.adaptive_heuristic.is_some()
        || a.no_detour_guard
        || a.detour_bound.is_some()
        || a.no_turn_cost
        || a.heading_states
        || a.no_fallback
        || a.turn_weight.is_some()
        || a.smooth.is_some()
        || a.inflate.is_some()
}

/// The figure files of `--svg` and `--png`, declared in `outs` (checked now).
pub fn figure_outputs(outs: &mut Outputs, fig: &FigureArgs) -> Result<Vec<Output>> {
    Ok([
        outs.declare("--svg", fig.svg.as_deref(), &["svg"])?,
        outs.declare("--png", fig.png.as_deref(), &["png"])?,
    ]
    .into_iter()
    .flatten()
    .collect())
}

/// Draws the picture, built only when a file was asked for, into every file asked for.
pub fn save_figure<P: fusionnav_viz::Picture>(
    outs: &mut Outputs,
    files: &[Output],
    picture: impl FnOnce() -> P,
) -> Result<()> {
    if !files.is_empty() {
        let pic = picture();
        for f in files {
            outs.put_with(Some(f), |temp| pic.save(temp).map_err(anyhow::Error::from))?;
        }
    }
    Ok(())
}

/// A planning error with its cells in the map file's convention (`PlanError`'s own text shows
/// internal cells, row 0 at the bottom).
pub fn plan_error_text(e: &fusionnav::global::PlanError, map: &LoadedMap) -> String {
    use fusionnav::global::PlanError as E;
    let show = |c: fusionnav::grid::Cell| {
        let (x, y) = map.from_cell(c);
        format!("({x}, {y})")
    };
    match e {
        E::StartOutside(c) => format!("start cell {} is outside the map", show(*c)),
        E::GoalOutside(c) => format!("goal cell {} is outside the map", show(*c)),
        E::StartBlocked(c) => format!("start cell {} is blocked", show(*c)),
        E::GoalBlocked(c) => format!("goal cell {} is blocked", show(*c)),
        other => other.to_string(),
    }
}

/// The files named, and the files with extension `ext` (sorted) in the folders named.
pub fn collect_files(paths: &[PathBuf], ext: &str) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| format!("cannot read the folder {}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|e| e == ext))
                .collect();
            found.sort();
            if found.is_empty() {
                bail!("{} holds no .{ext} files", p.display());
            }
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Loads scenario files (or folders of them).
pub fn load_scenarios(
    paths: &[PathBuf],
    profile: Option<fusionnav::nav::Profile>,
) -> Result<Vec<fusionnav::sim::Scenario>> {
    collect_files(paths, "toml")?
        .iter()
        .map(|p| load_scenario(p, profile))
        .collect()
}

/// Loads one scenario file, with `--profile` (when given) replacing its `profile`, and checks
/// it against the run's budgets.
pub fn load_scenario(
    path: &Path,
    profile: Option<fusionnav::nav::Profile>,
) -> Result<fusionnav::sim::Scenario> {
    let mut s = fusionnav::sim::Scenario::load(path)?;
    if let Some(p) = profile {
        s.profile = p;
    }
    budget()
        .check_scenario(&s)
        .with_context(|| format!("{}", path.display()))?;
    Ok(s)
}

/// A progress bar of `len` steps on stderr, hidden when stderr is not a terminal.
pub fn progress(len: u64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(len);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:30.cyan/blue} {pos}/{len} {elapsed} {msg}")
    {
        pb.set_style(style);
    }
    pb
}

/// A spinner with a message on stderr for work of unknown length, hidden when stderr is not a
/// terminal.
pub fn spinner(message: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new_spinner();
    pb.set_message(message.to_string());
    pb.enable_steady_tick(std::time::Duration::from_millis(120));
    pb
}
