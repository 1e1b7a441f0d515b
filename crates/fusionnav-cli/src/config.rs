//! The run configuration: the command line turned into checked values before a command does
//! any work (ripgrep's "high" arguments beside the "low" ones of [`args`](crate::args)). The
//! global flags become the [`RunConfig`] every command runs under (its budgets, and the loaders
//! that apply them); the planner flags become a built planner ([`build_planner`]); points and
//! cells are parsed here. Errors are [`Usage`](crate::exit::Usage) errors (exit 2).

use crate::args::{
    AdaptiveArg, DiagonalArg, FormatArg, HeuristicArg, LimitArgs, MapArgs, PlannerArg, PlannerArgs,
    SmoothArg, UnknownArg,
};
use crate::usage;
use anyhow::{bail, Context, Result};
use fusionnav::global::astar::{AStarConfig, Heuristic};
use fusionnav::global::{
    AdaptiveHeuristic, GlobalPlanner, ImprovedConfig, PlannerConfig, SearchLimits, Smoothing,
};
use fusionnav::grid::{DiagonalRule, UnknownPolicy};
use fusionnav::io::{self, LoadedMap, MapFormat};
use fusionnav::limits::Budget;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// What every command runs under: the budgets of the global flags, applied by its loaders.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunConfig {
    /// The input and work limits.
    pub budget: Budget,
}

impl RunConfig {
    /// The budgets: `fusionnav::limits`'s defaults, raised or lowered by the flags.
    pub fn new(a: &LimitArgs) -> Self {
        let d = Budget::default();
        let budget = Budget {
            max_cells: a.max_cells.unwrap_or(d.max_cells),
            max_input_bytes: a.max_input_bytes.unwrap_or(d.max_input_bytes),
            max_ga_evaluations: a.max_ga_evaluations.unwrap_or(d.max_ga_evaluations),
            max_rollout_steps: a.max_rollout_steps.unwrap_or(d.max_rollout_steps),
            max_sim_steps: a.max_sim_steps.unwrap_or(d.max_sim_steps),
        };
        Self { budget }
    }

    /// Loads a map with the format and unknown policy the user asked for.
    pub fn load_map(&self, path: &Path, args: &MapArgs) -> Result<LoadedMap> {
        let format = args.format.map(|f| match f {
            FormatArg::Movingai => MapFormat::MovingAi,
            FormatArg::Ros => MapFormat::Ros,
            FormatArg::Ascii => MapFormat::Ascii,
        });
        let mut map = io::read_map_within(path, format, &self.budget)?;
        map.grid.set_unknown_policy(match args.unknown {
            UnknownArg::Blocked => UnknownPolicy::Blocked,
            UnknownArg::Free => UnknownPolicy::Free,
        });
        Ok(map)
    }

    /// Loads scenario files (or folders of them).
    pub fn load_scenarios(
        &self,
        paths: &[PathBuf],
        profile: Option<fusionnav::nav::Profile>,
    ) -> Result<Vec<fusionnav::sim::Scenario>> {
        crate::cmd::collect_files(paths, "toml")?
            .iter()
            .map(|p| self.load_scenario(p, profile))
            .collect()
    }

    /// Loads one scenario file, with `--profile` (when given) replacing its `profile`, and checks
    /// it against the run's budgets.
    pub fn load_scenario(
        &self,
        path: &Path,
        profile: Option<fusionnav::nav::Profile>,
    ) -> Result<fusionnav::sim::Scenario> {
        let mut s = fusionnav::sim::Scenario::load(path)?;
        if let Some(p) = profile {
            s.profile = p;
        }
        s.check_budget(&self.budget)
            .with_context(|| format!("{}", path.display()))?;
        Ok(s)
    }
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

/// Builds the planner the arguments ask for ([`planner_config`]), bounded by their search
/// limits.
pub fn build_planner(args: &PlannerArgs) -> Result<Box<dyn GlobalPlanner>> {
    let mut planner = planner_config(args)?.build();
    planner.set_limits(search_limits(args)?);
    Ok(planner)
}

/// The planner the arguments ask for, with its configuration.
pub fn planner_config(args: &PlannerArgs) -> Result<PlannerConfig> {
    let diagonal = diagonal_rule(args.diagonal);
    if args.planner != PlannerArg::Improved && has_improved_options(args) {
        return Err(usage!("--config, --no-prune, --no-adaptive-heuristic, --adaptive-heuristic, --no-detour-guard, --detour-bound, --no-turn-cost, --heading-states, --turn-weight, --no-fallback, --smooth and --inflate apply to --planner improved only"));
    }
    Ok(match args.planner {
        PlannerArg::Astar => PlannerConfig::Astar(AStarConfig {
            heuristic: heuristic(args.heuristic, Heuristic::Octile),
            diagonal,
        }),
        PlannerArg::Dijkstra => {
            if args.heuristic.is_some() {
                return Err(usage!("--heuristic does not apply to dijkstra"));
            }
            PlannerConfig::Astar(AStarConfig {
                heuristic: Heuristic::Zero,
                diagonal,
            })
        }
        PlannerArg::Improved => PlannerConfig::Improved(improved_config(args)?),
        PlannerArg::Jps => {
            if args.heuristic.is_some() {
                bail!("--heuristic does not apply to jps (it uses the octile distance)");
            }
            if diagonal != DiagonalRule::NoCornerCutting {
                bail!("--planner jps supports --diagonal no-corner-cutting only");
            }
            PlannerConfig::Jps
        }
    })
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
