//! The global planners over every query of Moving AI scenario files, aggregated: what the
//! improved A*'s trade-off costs on maps nobody tuned for.
//!
//! For each method and every query: the length of its path relative to the file's optimal
//! length (8-connected, no corner cutting: a method allowed to touch corners can score below 1),
//! and its expanded nodes relative to the **first** method's on the same query (put the
//! conventional A* first, as [`movingai_methods`] does). Queries the file marks as having no
//! path, and those whose start is the goal, are left out of the length ratios. Each method
//! reuses one planner per map (warm workspace), and `total_ms` sums its `plan` calls.
//!
//! ```
//! use fusionnav_experiments::movingai::{load_scen_set, movingai_aggregate, movingai_methods};
//! use std::path::Path;
//! let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fusionnav/tests/data/movingai");
//! let set = load_scen_set(&dir.join("room-32-32-4-random-1.scen")).unwrap();
//! let rows = movingai_aggregate(&[set], &movingai_methods()[..2]);
//! assert_eq!(rows[0].no_path, 0);
//! assert!((rows[0].length_ratio_worst - 1.0).abs() < 1e-6); // the Moving AI rule: optimal
//! assert_eq!(rows[0].expanded_ratio_median, 1.0);
//! ```

use super::global::{ablation_configs, exp_pos_paper, Ablation, GlobalMethod, Module, RowKey};
use super::stats::{mean, median};
use super::ExperimentError;
use fusionnav::global::astar::AStarConfig;
use fusionnav::global::improved::ImprovedConfig;
use fusionnav::global::PlannerConfig;
use fusionnav::global::{Plan, PlanError};
use fusionnav::grid::OccupancyGrid;
use fusionnav::io::movingai::{read_map, read_scen, ScenQuery, Scenario};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A map with its scenario file.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenSet {
    /// The map (internal convention).
    pub grid: OccupancyGrid,
    /// The map file read.
    pub map_path: PathBuf,
    /// The scenario.
    pub scenario: Scenario,
}

/// Reads a scenario file and its map: the file named on its first query line, looked up by
/// its base name in the scenario's folder (scenario files name maps with folders of the
/// benchmark's own tree), or else the scenario's path without `.scen`. Checks that every query
/// is for a map of that size.
pub fn load_scen_set(scen: &Path) -> Result<ScenSet, ExperimentError> {
    let scenario = read_scen(scen)?;
    let dir = scen.parent().unwrap_or(Path::new(""));
    let named = scenario
        .queries
        .first()
        .and_then(|q| q.map.rsplit(['/', '\\']).next())
        .map(|base| dir.join(base))
        .filter(|p| p.is_file());
    let map_path = named.unwrap_or_else(|| scen.with_extension(""));
    let grid = read_map(&map_path)?;
    scenario.check_map(&grid)?;
    Ok(ScenSet {
        grid,
        map_path,
        scenario,
    })
}

/// A method of the aggregate ([`movingai_methods`]): the typed key of an [`AggregateRow`].
/// Displayed (and serialised) as the tables name it.
///
/// ```
/// use fusionnav_experiments::global::{Ablation, GlobalMethod};
/// use fusionnav_experiments::movingai::MovingAiMethod;
/// assert_eq!(MovingAiMethod::Ablation(Ablation::None).to_string(), "improved: none");
/// assert_eq!(MovingAiMethod::Global(GlobalMethod::ImprovedPaper).to_string(), "improved A* (paper)");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MovingAiMethod {
    /// The conventional A* under the Moving AI rule (octile, no corner cutting): optimal for
    /// these files, the baseline of the expansion ratios.
    OptimalAstar,
    /// A method of Tables 3-6 ([`paper_methods`](super::global::paper_methods)).
    Global(GlobalMethod),
    /// A configuration of the ablation of the paper's improved A* (`exp-neg`).
    Ablation(Ablation),
    /// A configuration of the ablation with the inverted sign of eq. 15 (`exp-pos`).
    AblationExpPos(Ablation),
    /// Jump Point Search under the Moving AI rule.
    Jps,
}

impl std::fmt::Display for MovingAiMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MovingAiMethod::OptimalAstar => {
                f.write_str("conventional A* (Moving AI rule: octile, no corner cutting)")
            }
            MovingAiMethod::Global(m) => m.fmt(f),
            MovingAiMethod::Ablation(a) => write!(f, "improved: {a}"),
            MovingAiMethod::AblationExpPos(a) => write!(f, "improved: {a} (exp-pos)"),
            MovingAiMethod::Jps => f.write_str("jump point search (Moving AI rule)"),
        }
    }
}

/// Serialised as its display name (the JSON reports keep their `method` strings).
impl Serialize for MovingAiMethod {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// The methods of the aggregate, baseline first: the conventional A* under the Moving AI rule
/// (octile, no corner cutting: optimal for these files), the paper's conventional A*
/// (Euclidean, any diagonal), the paper's improved A* (`exp-neg`), the same with `exp-pos`, the
/// default improved A* (`exp-pos` + detour guard), then the ablation of
/// [`ablation_configs`] of the paper's improved A* without its `all` row (that is the paper's
/// improved A* again), the `exp-pos` heuristic alone, and last Jump Point Search.
pub fn movingai_methods() -> Vec<(MovingAiMethod, PlannerConfig)> {
    let mut out = vec![(
        MovingAiMethod::OptimalAstar,
        PlannerConfig::Astar(AStarConfig::default()),
    )];
    out.extend(
        [
            GlobalMethod::ConventionalPaper,
            GlobalMethod::ImprovedPaper,
            GlobalMethod::ImprovedExpPos,
            GlobalMethod::ImprovedDefault,
        ]
        .map(|m| (MovingAiMethod::Global(m), m.spec())),
    );
    let ablation = |base: &ImprovedConfig, key: fn(Ablation) -> MovingAiMethod| {
        ablation_configs(base)
            .into_iter()
            .filter_map(move |(row, spec)| match row {
                RowKey::Ablation(a) => Some((key(a), spec)),
                RowKey::Method(_) => None,
            })
    };
    out.extend(
        ablation(&ImprovedConfig::paper(), MovingAiMethod::Ablation)
            .filter(|(m, _)| *m != MovingAiMethod::Ablation(Ablation::All)),
    );
    let pos_alone = MovingAiMethod::AblationExpPos(Ablation::Only(Module::AdaptiveHeuristic));
    out.extend(
        ablation(&exp_pos_paper(), MovingAiMethod::AblationExpPos).filter(|(m, _)| *m == pos_alone),
    );
    out.push((MovingAiMethod::Jps, PlannerConfig::Jps));
    out
}

/// One method's aggregate over the queries.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AggregateRow {
    /// Which method (serialised as its display name).
    pub method: MovingAiMethod,
    /// What was run.
    pub config: PlannerConfig,
    /// Queries run (every line of every file).
    pub queries: usize,
    /// Queries with a path found.
    pub found: usize,
    /// Queries the file says have a path but the method found none (or rejected the query).
    pub no_path: usize,
    /// Queries where the improved A*'s pruned search failed and the fallback ran.
    pub fallback_used: usize,
    /// Queries where the improved A*'s detour guard replaced the path.
    pub detour_guard_used: usize,
    /// Median of length / optimal over the queries with a path of positive optimal length
    /// (0 when there are none).
    pub length_ratio_median: f64,
    /// Mean of length / optimal.
    pub length_ratio_mean: f64,
    /// Largest length / optimal.
    pub length_ratio_worst: f64,
    /// Median of expanded nodes / the first method's expanded nodes on the same query (over
    /// queries where the first method expanded at least one node; 0 when there are none).
    pub expanded_ratio_median: f64,
    /// Mean of that ratio.
    pub expanded_ratio_mean: f64,
    /// Expanded nodes, summed over the queries.
    pub expanded_total: usize,
    /// Planning time summed over the queries, milliseconds (the only non-deterministic field).
    pub total_ms: f64,
}

/// Runs every method on every query of every set (see the [module docs](self)). One row per
/// method, in order.
pub fn movingai_aggregate(
    sets: &[ScenSet],
    configs: &[(MovingAiMethod, PlannerConfig)],
) -> Vec<AggregateRow> {
    let mut acc: Vec<Acc> = configs.iter().map(|_| Acc::default()).collect();
    let mut queries = 0;
    for set in sets {
        let mut planners: Vec<_> = configs.iter().map(|(_, s)| s.build()).collect();
        for q in &set.scenario.queries {
            queries += 1;
            let Some((start, goal)) = q.cells(&set.grid) else {
                if !q.unreachable() {
                    acc.iter_mut().for_each(|a| a.no_path += 1);
                }
                continue;
            };
            let mut base_expanded = None;
            for (planner, a) in planners.iter_mut().zip(&mut acc) {
                let t0 = Instant::now();
                let result = planner.plan(&set.grid, start, goal);
                a.ms += t0.elapsed().as_secs_f64() * 1e3;
                let expanded = a.add(q, &result);
                let base = *base_expanded.get_or_insert(expanded);
                if base > 0 {
                    a.expanded_ratios.push(expanded as f64 / base as f64);
                }
            }
        }
    }
    configs
        .iter()
        .zip(acc)
        .map(|(&(method, spec), a)| a.row(method, spec, queries))
        .collect()
}

/// One method's sums over the queries of [`movingai_aggregate`].
#[derive(Default)]
struct Acc {
    found: usize,
    no_path: usize,
    fallback: usize,
    guard: usize,
    length_ratios: Vec<f64>,
    expanded_ratios: Vec<f64>,
    expanded_total: usize,
    ms: f64,
}

impl Acc {
    /// Adds the result of query `q` (but its time and expansion ratio); returns its expanded
    /// nodes.
    fn add(&mut self, q: &ScenQuery, result: &Result<Plan, PlanError>) -> usize {
        let expanded = match result {
            Ok(plan) => {
                self.found += 1;
                self.fallback += usize::from(plan.stats.fallback_used);
                self.guard += usize::from(plan.stats.detour_guard_used);
                if q.optimal > 0.0 {
                    let len = plan.metrics(1.0).length;
                    self.length_ratios.push(len / q.optimal);
                }
                plan.stats.expanded
            }
            Err(e) => {
                if !q.unreachable() {
                    self.no_path += 1;
                }
                match e {
                    PlanError::NoPath(stats) => {
                        self.fallback += usize::from(stats.fallback_used);
                        stats.expanded
                    }
                    _ => 0,
                }
            }
        };
        self.expanded_total += expanded;
        expanded
    }

    /// The row of `method` over `queries` queries.
    fn row(self, method: MovingAiMethod, config: PlannerConfig, queries: usize) -> AggregateRow {
        AggregateRow {
            method,
            config,
            queries,
            found: self.found,
            no_path: self.no_path,
            fallback_used: self.fallback,
            detour_guard_used: self.guard,
            length_ratio_median: median(&self.length_ratios).unwrap_or(0.0),
            length_ratio_mean: mean(&self.length_ratios).unwrap_or(0.0),
            length_ratio_worst: self.length_ratios.iter().copied().fold(0.0, f64::max),
            expanded_ratio_median: median(&self.expanded_ratios).unwrap_or(0.0),
            expanded_ratio_mean: mean(&self.expanded_ratios).unwrap_or(0.0),
            expanded_total: self.expanded_total,
            total_ms: self.ms,
        }
    }
}

/// [`load_scen_set`] on each file, then [`movingai_aggregate`].
pub fn movingai_aggregate_files(
    scen_files: &[PathBuf],
    configs: &[(MovingAiMethod, PlannerConfig)],
) -> Result<Vec<AggregateRow>, ExperimentError> {
    let sets = scen_files
        .iter()
        .map(|p| load_scen_set(p))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(movingai_aggregate(&sets, configs))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fusionnav::global::astar::Heuristic;
    use fusionnav::grid::DiagonalRule;

    fn data(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../fusionnav/tests/data/movingai")
            .join(name)
    }

    #[test]
    fn small_files_aggregate() {
        let files: Vec<PathBuf> = [
            "random-32-32-20-random-1.scen",
            "maze-32-32-2-random-1.scen",
            "room-32-32-4-random-1.scen",
            "arena.map.scen",
        ]
        .iter()
        .map(|f| data(f))
        .collect();
        let methods = movingai_methods();
        assert_eq!(methods.len(), 5 + 9 + 1 + 1);
        let rows = movingai_aggregate_files(&files, &methods).unwrap();
        assert_eq!(rows.len(), methods.len());
        let total = 409 + 333 + 341 + 160;
        for r in &rows {
            assert_eq!(r.queries, total, "{}", r.method);
            // Every query of these files has a path; the fallback makes sure it is found.
            assert_eq!(r.no_path, 0, "{}", r.method);
            assert_eq!(r.found, total, "{}", r.method);
        }
        // The baseline is optimal (to the old arena file's 6 printed digits) and its own
        // reference.
        let b = &rows[0];
        assert!((b.length_ratio_worst - 1.0).abs() < 1e-4);
        assert!((b.length_ratio_median - 1.0).abs() < 1e-4);
        assert_eq!((b.expanded_ratio_median, b.expanded_ratio_mean), (1.0, 1.0));
        assert_eq!(b.fallback_used, 0);
        // Jump Point Search: the baseline's lengths with fewer expansions.
        let jps = rows.last().unwrap();
        assert_eq!(jps.config, PlannerConfig::Jps);
        assert!((jps.length_ratio_worst - 1.0).abs() < 1e-4);
        assert!(
            jps.expanded_ratio_median < 0.5,
            "{}",
            jps.expanded_ratio_median
        );
        // Corner touching can only shorten paths; without smoothing (whose polyline is
        // any-angle) a no-corner-cutting planner never beats the optimal grid path.
        assert!(rows[1].length_ratio_worst <= 1.0 + 1e-4);
        for r in &rows[2..] {
            if let PlannerConfig::Improved(c) = r.config {
                if c.smoothing == fusionnav::global::smoothing::Smoothing::None {
                    assert!(r.length_ratio_median >= 1.0 - 1e-4, "{}", r.method);
                }
            }
        }
        // `improved: none` is a conventional A* (Euclidean): optimal lengths.
        let none = rows
            .iter()
            .find(|r| r.method == MovingAiMethod::Ablation(Ablation::None))
            .unwrap();
        assert!((none.length_ratio_worst - 1.0).abs() < 1e-4);
        // Deterministic apart from time.
        let again = movingai_aggregate_files(&files[..1], &methods[..3]).unwrap();
        let once = movingai_aggregate_files(&files[..1], &methods[..3]).unwrap();
        for (a, b) in again.iter().zip(&once) {
            assert_eq!(
                AggregateRow {
                    total_ms: 0.0,
                    ..a.clone()
                },
                AggregateRow {
                    total_ms: 0.0,
                    ..b.clone()
                }
            );
        }
    }

    #[test]
    fn methods_keep_the_tables_names_and_configs() {
        let methods = movingai_methods();
        let names: Vec<String> = methods.iter().map(|(m, _)| m.to_string()).collect();
        // The ablation's names are pinned by the global experiment's tests.
        let paper = ablation_configs(&ImprovedConfig::paper());
        let ablation = paper[..9].iter().map(|(a, _)| format!("improved: {a}"));
        let mut want: Vec<String> = [
            "conventional A* (Moving AI rule: octile, no corner cutting)",
            "conventional A* (paper: Euclidean, any diagonal)",
            "improved A* (paper)",
            "improved A* (exp-pos)",
            "improved A* (default: exp-pos + detour guard)",
        ]
        .map(String::from)
        .to_vec();
        want.extend(ablation);
        want.push("improved: adaptive heuristic only (exp-pos)".into());
        want.push("jump point search (Moving AI rule)".into());
        assert_eq!(names, want);
        assert_eq!(
            methods[1].1,
            PlannerConfig::Astar(AStarConfig {
                heuristic: Heuristic::Euclidean,
                diagonal: DiagonalRule::Any,
            })
        );
        assert_eq!(
            methods[5..14].iter().map(|m| m.1).collect::<Vec<_>>(),
            paper[..9].iter().map(|r| r.1).collect::<Vec<_>>()
        );
        assert_eq!(methods[14].1, ablation_configs(&exp_pos_paper())[2].1);
    }

    #[test]
    fn missing_files_are_named() {
        let e = load_scen_set(&data("nope.scen")).unwrap_err();
        assert!(e.to_string().contains("nope.scen"), "{e}");
    }
}
