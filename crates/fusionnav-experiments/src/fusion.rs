//! The fusion comparison of the paper's sections 4.2-4.3 and Table 9: `astar-dwa`, `m-astar-dwa`
//! and `astar-ga-dwa` on the same scenarios, with the relative reductions the paper quotes.
//!
//! # Protocol of [`compare`]
//! - Every scenario is run with each of the three methods ([`Method::ALL`]). `astar-ga-dwa` uses
//!   the given weights (a tuned weights file), else the scenario's `[dwa.weights]`, else its
//!   defaults; the baselines always use their own weights (see [`nav::methods`](fusionnav::nav::methods)).
//! - **Seeds.** A scenario has randomness only when its sensor noise is positive (the episode's
//!   generator draws nothing else). Such a scenario is run `seeds` times per method, with the seed
//!   replaced by `seed, seed + 1, ..., seed + seeds - 1` (its own seed first); a deterministic
//!   scenario is run once, since more runs would repeat it exactly.
//! - **Per method** ([`MethodSummary`]): success (reached with no collision) rate; path length and
//!   navigation execution time as mean ± sample sd over the successful runs (Table 9's columns);
//!   outcomes; collisions; minimum clearance (mean over runs and the smallest, over every run);
//!   planning CPU per control cycle (mean ± sd of the runs' means) and per run.
//! - **Reductions** ([`Reduction`]) of `astar-ga-dwa` against each baseline,
//!   `100 (baseline - ours) / baseline`, of the mean length and time: over each method's
//!   successful runs (Table 9's way), and paired over the runs both methods completed (the fair
//!   way when success rates differ), next to the paper's quoted and its Table 9 values.
//!
//! Runs execute in parallel (rayon; wrap the call in a one-thread pool for undisturbed CPU
//! timings). Everything except the CPU-time fields is deterministic.
//!
//! ```
//! use fusionnav_experiments::fusion::compare;
//! use fusionnav_experiments::paper::TABLE9;
//! use fusionnav::grid::OccupancyGrid;
//! use fusionnav::local::Pose;
//! use fusionnav::nav::Method;
//! use fusionnav::sim::Scenario;
//! let map = OccupancyGrid::new(14, 6, 1.0).unwrap();
//! let scenario = Scenario::new(map, Pose::new(1.5, 3.0, 0.0), (12.5, 3.0));
//! let report = compare(&[scenario], None, 3).unwrap();
//! assert_eq!(report.methods.len(), 3);
//! assert_eq!(report.runs.len(), 3); // deterministic: one run per method
//! let ga = report.method(Method::AStarGaDwa).unwrap();
//! assert_eq!(ga.success_rate, 1.0);
//! assert!(ga.path_length.unwrap().mean > 10.0);
//! let r = report.reduction(Method::AStarDwa).unwrap();
//! assert_eq!(r.paper_quoted_path_length_pct, 14.07);
//! assert!(report.reduction(Method::AStarGaDwa).is_none());
//! assert_eq!(TABLE9[2].path_length, 34.76);
//! ```

use super::paper::{Table9Row, QUOTED_REDUCTIONS, TABLE9};
use super::stats::{mean, paired_ratio, sample_sd, MedianInterval};
use fusionnav::local::DwaWeights;
use fusionnav::nav::Method;
use fusionnav::sim::{run_episode, Metrics, Outcome, Scenario, SimError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Mean and sample standard deviation of `n` values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MeanSd {
    /// Mean.
    pub mean: f64,
    /// Sample sd (divisor `n - 1`); `None` for one value.
    pub sd: Option<f64>,
    /// Number of values.
    pub n: usize,
}

impl MeanSd {
    /// Of these values; `None` when there are none.
    ///
    /// ```
    /// use fusionnav_experiments::fusion::MeanSd;
    /// let m = MeanSd::of(&[1.0, 3.0]).unwrap();
    /// assert_eq!((m.mean, m.sd, m.n), (2.0, Some(2f64.sqrt()), 2));
    /// assert!(MeanSd::of(&[]).is_none());
    /// ```
    pub fn of(xs: &[f64]) -> Option<Self> {
        Some(Self {
            mean: mean(xs)?,
            sd: sample_sd(xs),
            n: xs.len(),
        })
    }
}

/// How many runs ended each way.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct OutcomeCounts {
    /// Reached the goal.
    pub reached: usize,
    /// Ended by a collision.
    pub collision: usize,
    /// Stuck.
    pub stuck: usize,
    /// Timed out.
    pub timeout: usize,
    /// No global path.
    pub no_path: usize,
}

impl OutcomeCounts {
    fn add(&mut self, o: Outcome) {
        match o {
            Outcome::Reached => self.reached += 1,
            Outcome::Collision => self.collision += 1,
            Outcome::Stuck => self.stuck += 1,
            Outcome::Timeout => self.timeout += 1,
            Outcome::NoPath => self.no_path += 1,
        }
    }
}

/// One episode of the comparison.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The scenario's name.
    pub scenario: String,
    /// The seed it ran with.
    pub seed: u64,
    /// The method.
    pub method: Method,
    /// The weights the method used.
    pub weights: DwaWeights,
    /// Reached the goal with no collision.
    pub success: bool,
    /// The episode's metrics.
    pub metrics: Metrics,
}

/// One method's results over every run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodSummary {
    /// The method.
    pub method: Method,
    /// Runs made.
    pub runs: usize,
    /// Runs that reached the goal with no collision.
    pub successes: usize,
    /// `successes / runs`.
    pub success_rate: f64,
    /// How the runs ended.
    pub outcomes: OutcomeCounts,
    /// Collisions over all runs.
    pub collisions: usize,
    /// Path length, m, over the successful runs.
    pub path_length: Option<MeanSd>,
    /// Navigation execution time, s, over the successful runs.
    pub nav_time_s: Option<MeanSd>,
    /// Mean over all runs of each run's minimum clearance, m (runs in an empty world, whose
    /// clearance is infinite, left out).
    pub min_clearance_mean: Option<f64>,
    /// Smallest minimum clearance of any run, m (negative: a contact).
    pub min_clearance_min: Option<f64>,
    /// Planning CPU per control cycle, ms: mean ± sd of the runs' per-cycle means. Not
    /// deterministic.
    pub cycle_ms: Option<MeanSd>,
    /// Largest planning CPU of one control cycle over all runs, ms. Not deterministic.
    pub cycle_ms_max: f64,
    /// Planning CPU per run (initial plan and every cycle), ms. Not deterministic.
    pub planning_ms_total: Option<MeanSd>,
    /// Mean number of global replans per run.
    pub replans_mean: f64,
}

/// Reductions of `astar-ga-dwa` against a baseline, percent: `100 (baseline - ours) / baseline`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Reduction {
    /// The baseline.
    pub baseline: Method,
    /// Of the mean path lengths over each method's successful runs.
    pub path_length_pct: Option<f64>,
    /// Of the mean navigation times over each method's successful runs.
    pub nav_time_pct: Option<f64>,
    /// Runs (scenario and seed) both methods completed.
    pub paired_runs: usize,
    /// Of the mean path lengths over the paired runs.
    pub paired_path_length_pct: Option<f64>,
    /// Of the mean navigation times over the paired runs.
    pub paired_nav_time_pct: Option<f64>,
    /// The paper's quoted length reduction (section 4.3).
    pub paper_quoted_path_length_pct: f64,
    /// The paper's quoted time reduction (section 4.3).
    pub paper_quoted_nav_time_pct: f64,
    /// The length reduction recomputed from the paper's Table 9.
    pub paper_table_path_length_pct: f64,
    /// The time reduction recomputed from the paper's Table 9.
    pub paper_table_nav_time_pct: f64,
}

/// What [`compare`] returns (serialisable for `--json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareReport {
    /// The scenarios, in the order given.
    pub scenarios: Vec<String>,
    /// Seeds asked for per scenario with randomness.
    pub seeds: usize,
    /// The weights given for `astar-ga-dwa` (`None`: the scenario's or the defaults).
    pub weights: Option<DwaWeights>,
    /// One per method, in Table 9's order.
    pub methods: Vec<MethodSummary>,
    /// Against `astar-dwa`, then `m-astar-dwa`.
    pub reductions: Vec<Reduction>,
    /// The paper's Table 9.
    pub paper: Vec<Table9Row>,
    /// `astar-ga-dwa` against each baseline, scenario by scenario (the summary to use when the
    /// scenarios are unlike: no pooling of a 4.5 m scenario with a 46 m one).
    pub paired: Vec<PairedComparison>,
    /// Every episode, by scenario, seed, then method.
    pub runs: Vec<RunRecord>,
}

/// `astar-ga-dwa`'s ratio to a baseline on one scenario: the mean over the runs (seeds) both
/// completed of ours, divided by the same mean of the baseline.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenarioRatio {
    /// The scenario.
    pub scenario: String,
    /// Runs both methods completed.
    pub paired_runs: usize,
    /// Path length, ours / baseline (`None` when no run was completed by both).
    pub length_ratio: Option<f64>,
    /// Navigation time, ours / baseline.
    pub time_ratio: Option<f64>,
}

/// `astar-ga-dwa` against one baseline: the per-scenario ratios and their medians with seeded
/// bootstrap 95% intervals over the scenarios ([`paired_ratio`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairedComparison {
    /// The baseline.
    pub baseline: Method,
    /// One per scenario, in the order given.
    pub scenarios: Vec<ScenarioRatio>,
    /// Median of the length ratios over the scenarios, with its interval.
    pub length: Option<MedianInterval>,
    /// Median of the time ratios, with its interval.
    pub time: Option<MedianInterval>,
}

/// Seed of the bootstrap intervals of [`PairedComparison`].
pub const BOOTSTRAP_SEED: u64 = 2026;

/// One episode to run: (scenario index, seed, method).
pub type Job = (usize, u64, Method);

/// The baselines `astar-ga-dwa` is compared with, in the order the reports print them (the
/// keys of [`CompareReport::reduction`] and [`CompareReport::paired_with`]).
pub const BASELINES: [Method; 2] = [QUOTED_REDUCTIONS[0].0, QUOTED_REDUCTIONS[1].0];

impl CompareReport {
    /// The summary of one method.
    pub fn method(&self, method: Method) -> Option<&MethodSummary> {
        self.methods.iter().find(|m| m.method == method)
    }

    /// The reductions against one baseline (`None` for a method that is not a baseline).
    pub fn reduction(&self, baseline: Method) -> Option<&Reduction> {
        self.reductions.iter().find(|r| r.baseline == baseline)
    }

    /// The paired comparison with one baseline.
    pub fn paired_with(&self, baseline: Method) -> Option<&PairedComparison> {
        self.paired.iter().find(|p| p.baseline == baseline)
    }
}

/// Why a comparison could not run.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// No scenario was given.
    #[error("the comparison needs at least one scenario")]
    NoScenarios,
    /// `seeds` was 0.
    #[error("seeds = 0: at least one run per scenario is needed")]
    NoSeeds,
    /// An episode could not run (invalid scenario or weights); names the scenario.
    #[error("scenario `{scenario}`, method {method}: {source}")]
    Sim {
        /// The scenario's name.
        scenario: String,
        /// The method.
        method: Method,
        /// The simulator's error.
        #[source]
        source: SimError,
    },
}

/// Runs the comparison (see the [module docs](self)).
pub fn compare(
    scenarios: &[Scenario],
    weights: Option<DwaWeights>,
    seeds: usize,
) -> Result<CompareReport, CompareError> {
    if scenarios.is_empty() {
        return Err(CompareError::NoScenarios);
    }
    if seeds == 0 {
        return Err(CompareError::NoSeeds);
    }
    let jobs = jobs(scenarios, seeds);
    let runs = run_jobs(scenarios, weights, &jobs)?;
    Ok(report(scenarios, weights, seeds, runs))
}

/// Every episode of [`compare`], in report order: by scenario, seed, then method. A
/// deterministic list, so that a slice of it (`fusionnav compare --shard K/N`) is the same on
/// every machine.
pub fn jobs(scenarios: &[Scenario], seeds: usize) -> Vec<Job> {
    let mut jobs = Vec::new();
    for (i, s) in scenarios.iter().enumerate() {
        let n = if s.robot.sensor_noise > 0.0 { seeds } else { 1 };
        for k in 0..n as u64 {
            for m in Method::ALL {
                jobs.push((i, s.seed.wrapping_add(k), m));
            }
        }
    }
    jobs
}

/// Runs these episodes (in parallel), returning their records in the jobs' order.
pub fn run_jobs(
    scenarios: &[Scenario],
    weights: Option<DwaWeights>,
    jobs: &[Job],
) -> Result<Vec<RunRecord>, CompareError> {
    let results: Vec<Result<RunRecord, CompareError>> = jobs
        .par_iter()
        .map(|&(i, seed, method)| {
            let mut s = scenarios[i].clone();
            s.seed = seed;
            let w = (method == Method::AStarGaDwa).then_some(weights).flatten();
            let e = run_episode(&s, method, w).map_err(|source| CompareError::Sim {
                scenario: s.name.clone(),
                method,
                source,
            })?;
            Ok(RunRecord {
                scenario: s.name,
                seed,
                method,
                weights: e.weights,
                success: e.metrics.succeeded(),
                metrics: e.metrics,
            })
        })
        .collect();
    results.into_iter().collect()
}

/// The report of every run of a comparison (from one run of [`compare`], or the runs of its
/// shards put back in order).
pub fn report_of_runs(
    scenario_names: Vec<String>,
    weights: Option<DwaWeights>,
    seeds: usize,
    runs: Vec<RunRecord>,
) -> CompareReport {
    let methods: Vec<MethodSummary> = Method::ALL.iter().map(|&m| summarise(m, &runs)).collect();
    let reductions = QUOTED_REDUCTIONS
        .iter()
        .map(|&(baseline, ql, qt)| reduction(baseline, ql, qt, &methods, &runs))
        .collect();
    let paired = QUOTED_REDUCTIONS
        .iter()
        .map(|&(baseline, _, _)| paired_comparison(baseline, &scenario_names, &runs))
        .collect();
    CompareReport {
        scenarios: scenario_names,
        seeds,
        weights,
        methods,
        reductions,
        paper: TABLE9.to_vec(),
        paired,
        runs,
    }
}

fn report(
    scenarios: &[Scenario],
    weights: Option<DwaWeights>,
    seeds: usize,
    runs: Vec<RunRecord>,
) -> CompareReport {
    let names = scenarios.iter().map(|s| s.name.clone()).collect();
    report_of_runs(names, weights, seeds, runs)
}

/// The runs (scenario, seed) `ours` and `baseline` both completed, as (baseline, ours) pairs.
fn completed_pairs<'a>(
    runs: &'a [RunRecord],
    baseline: Method,
    scenario: Option<&'a str>,
) -> impl Iterator<Item = (&'a RunRecord, &'a RunRecord)> + 'a {
    runs.iter()
        .filter(move |r| {
            r.method == Method::AStarGaDwa && r.success && scenario.is_none_or(|s| r.scenario == s)
        })
        .filter_map(move |o| {
            runs.iter()
                .find(|r| {
                    r.method == baseline
                        && r.success
                        && r.scenario == o.scenario
                        && r.seed == o.seed
                })
                .map(|b| (b, o))
        })
}

fn paired_comparison(
    baseline: Method,
    scenario_names: &[String],
    runs: &[RunRecord],
) -> PairedComparison {
    let ratio = |num: &[f64], den: &[f64]| Some(mean(num)? / mean(den)?).filter(|r| r.is_finite());
    let scenarios: Vec<ScenarioRatio> = scenario_names
        .iter()
        .map(|name| {
            let pairs: Vec<_> = completed_pairs(runs, baseline, Some(name)).collect();
            let of = |f: fn(&Metrics) -> f64, pick_ours: bool| -> Vec<f64> {
                pairs
                    .iter()
                    .map(|(b, o)| f(if pick_ours { &o.metrics } else { &b.metrics }))
                    .collect()
            };
            ScenarioRatio {
                scenario: name.clone(),
                paired_runs: pairs.len(),
                length_ratio: ratio(&of(|m| m.path_length, true), &of(|m| m.path_length, false)),
                time_ratio: ratio(&of(|m| m.nav_time_s, true), &of(|m| m.nav_time_s, false)),
            }
        })
        .collect();
    let ones_and = |f: fn(&ScenarioRatio) -> Option<f64>| -> (Vec<f64>, Vec<f64>) {
        let r: Vec<f64> = scenarios.iter().filter_map(f).collect();
        (vec![1.0; r.len()], r)
    };
    let (l1, l) = ones_and(|s| s.length_ratio);
    let (t1, t) = ones_and(|s| s.time_ratio);
    PairedComparison {
        baseline,
        length: paired_ratio(&l1, &l, BOOTSTRAP_SEED),
        time: paired_ratio(&t1, &t, BOOTSTRAP_SEED),
        scenarios,
    }
}

fn summarise(method: Method, runs: &[RunRecord]) -> MethodSummary {
    let mine: Vec<&RunRecord> = runs.iter().filter(|r| r.method == method).collect();
    let ok: Vec<&&RunRecord> = mine.iter().filter(|r| r.success).collect();
    let mut outcomes = OutcomeCounts::default();
    for r in &mine {
        outcomes.add(r.metrics.outcome);
    }
    let clearances: Vec<f64> = mine
        .iter()
        .map(|r| r.metrics.min_clearance)
        .filter(|c| c.is_finite())
        .collect();
    let cycling: Vec<f64> = mine
        .iter()
        .filter(|r| r.metrics.cycles > 0)
        .map(|r| r.metrics.cycle_ms_mean)
        .collect();
    let planning: Vec<f64> = mine.iter().map(|r| r.metrics.planning_ms_total).collect();
    let lengths: Vec<f64> = ok.iter().map(|r| r.metrics.path_length).collect();
    let times: Vec<f64> = ok.iter().map(|r| r.metrics.nav_time_s).collect();
    let n = mine.len();
    MethodSummary {
        method,
        runs: n,
        successes: ok.len(),
        success_rate: if n == 0 {
            0.0
        } else {
            ok.len() as f64 / n as f64
        },
        outcomes,
        collisions: mine.iter().map(|r| r.metrics.collisions).sum(),
        path_length: MeanSd::of(&lengths),
        nav_time_s: MeanSd::of(&times),
        min_clearance_mean: mean(&clearances),
        min_clearance_min: clearances.iter().copied().reduce(f64::min),
        cycle_ms: MeanSd::of(&cycling),
        cycle_ms_max: mine
            .iter()
            .map(|r| r.metrics.cycle_ms_max)
            .fold(0.0, f64::max),
        planning_ms_total: MeanSd::of(&planning),
        replans_mean: mean(
            &mine
                .iter()
                .map(|r| r.metrics.replans as f64)
                .collect::<Vec<_>>(),
        )
        .unwrap_or(0.0),
    }
}

/// `100 (baseline - ours) / baseline`; `None` without both values or with a zero baseline.
fn pct(baseline: Option<f64>, ours: Option<f64>) -> Option<f64> {
    let (b, o) = (baseline?, ours?);
    (b != 0.0).then(|| 100.0 * (b - o) / b)
}

fn reduction(
    baseline: Method,
    quoted_length: f64,
    quoted_time: f64,
    methods: &[MethodSummary],
    runs: &[RunRecord],
) -> Reduction {
    let get = |m: Method| methods.iter().find(|s| s.method == m);
    let (ours, base) = (get(Method::AStarGaDwa), get(baseline));
    let mean_of = |s: Option<&MethodSummary>, f: fn(&MethodSummary) -> Option<MeanSd>| {
        s.and_then(f).map(|v| v.mean)
    };
    // Paired: the runs (scenario, seed) both methods completed.
    let (mut bl, mut bt, mut ol, mut ot) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (b, o) in completed_pairs(runs, baseline, None) {
        bl.push(b.metrics.path_length);
        bt.push(b.metrics.nav_time_s);
        ol.push(o.metrics.path_length);
        ot.push(o.metrics.nav_time_s);
    }
    let table = |m: Method| TABLE9.iter().find(|r| r.method == m).copied();
    let (pb, po) = (table(baseline), table(Method::AStarGaDwa));
    Reduction {
        baseline,
        path_length_pct: pct(
            mean_of(base, |s| s.path_length),
            mean_of(ours, |s| s.path_length),
        ),
        nav_time_pct: pct(
            mean_of(base, |s| s.nav_time_s),
            mean_of(ours, |s| s.nav_time_s),
        ),
        paired_runs: bl.len(),
        paired_path_length_pct: pct(mean(&bl), mean(&ol)),
        paired_nav_time_pct: pct(mean(&bt), mean(&ot)),
        paper_quoted_path_length_pct: quoted_length,
        paper_quoted_nav_time_pct: quoted_time,
        paper_table_path_length_pct: pct(pb.map(|r| r.path_length), po.map(|r| r.path_length))
            .unwrap_or(f64::NAN),
        paper_table_nav_time_pct: pct(pb.map(|r| r.nav_time_s), po.map(|r| r.nav_time_s))
            .unwrap_or(f64::NAN),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_reductions_recompute_from_table9() {
        let r = |b: usize, f: fn(&Table9Row) -> f64| {
            pct(Some(f(&TABLE9[b])), Some(f(&TABLE9[2]))).unwrap()
        };
        assert!((r(0, |p| p.path_length) - 14.088).abs() < 1e-3);
        assert!((r(0, |p| p.nav_time_s) - 45.98).abs() < 5e-3);
        assert!((r(1, |p| p.path_length) - 0.344).abs() < 1e-3);
        assert!((r(1, |p| p.nav_time_s) - 21.235).abs() < 1e-3);
    }

    #[test]
    fn zero_seeds_and_no_scenarios_are_errors() {
        assert!(matches!(
            compare(&[], None, 1),
            Err(CompareError::NoScenarios)
        ));
        let map = fusionnav::grid::OccupancyGrid::new(6, 4, 1.0).unwrap();
        let s = Scenario::new(map, fusionnav::local::Pose::new(0.5, 1.5, 0.0), (5.5, 1.5));
        assert!(matches!(compare(&[s], None, 0), Err(CompareError::NoSeeds)));
    }

    fn run(scenario: &str, method: Method, length: f64, time: f64) -> RunRecord {
        RunRecord {
            scenario: scenario.into(),
            seed: 1,
            method,
            weights: method.default_weights(),
            success: true,
            metrics: Metrics {
                outcome: Outcome::Reached,
                path_length: length,
                nav_time_s: time,
                planning_ms_total: 0.0,
                cycle_ms_mean: 0.0,
                cycle_ms_max: 0.0,
                min_clearance: f64::INFINITY,
                replans: 0,
                collisions: 0,
                cycles: 1,
                braking_cycles: 0,
                replan_failures: 0,
                recoveries: 0,
                moving_collisions: 0,
            },
        }
    }

    #[test]
    fn paired_ratios_by_hand() {
        // Scenario a: astar-dwa 10 m / 20 s, ours 5 m / 10 s (ratios 0.5); scenario b: 2 m / 4 s
        // against ours 4 m / 2 s (2.0 and 0.5); scenario c: ours failed, so it has no pair.
        let mut runs = vec![
            run("a", Method::AStarDwa, 10.0, 20.0),
            run("a", Method::AStarGaDwa, 5.0, 10.0),
            run("b", Method::AStarDwa, 2.0, 4.0),
            run("b", Method::AStarGaDwa, 4.0, 2.0),
            run("c", Method::AStarDwa, 1.0, 1.0),
            run("c", Method::AStarGaDwa, 1.0, 1.0),
        ];
        runs[5].success = false;
        let names = vec!["a".to_string(), "b".to_string(), "c".to_string()];
        let r = report_of_runs(names, None, 1, runs);
        let p = r.paired_with(Method::AStarDwa).unwrap();
        assert_eq!(p.baseline, Method::AStarDwa);
        let ratios: Vec<_> = p
            .scenarios
            .iter()
            .map(|s| (s.paired_runs, s.length_ratio, s.time_ratio))
            .collect();
        assert_eq!(
            ratios,
            vec![
                (1, Some(0.5), Some(0.5)),
                (1, Some(2.0), Some(0.5)),
                (0, None, None)
            ]
        );
        // Medians over the two paired scenarios: length (0.5 + 2.0) / 2, time 0.5; the pooled
        // mean would say 9 m against 12 m instead.
        let (l, t) = (p.length.unwrap(), p.time.unwrap());
        assert_eq!((l.n, l.median), (2, 1.25));
        assert!(l.low >= 0.5 && l.high <= 2.0);
        assert_eq!((t.median, t.low, t.high), (0.5, 0.5, 0.5));
        // No m-astar-dwa runs: nothing paired.
        assert!(r.paired_with(Method::MAStarDwa).unwrap().length.is_none());
    }

    #[test]
    fn noisy_scenarios_run_once_per_seed() {
        let map = fusionnav::grid::OccupancyGrid::new(10, 5, 1.0).unwrap();
        let mut s = Scenario::new(map, fusionnav::local::Pose::new(1.5, 2.5, 0.0), (8.5, 2.5));
        s.robot.sensor_noise = 0.05;
        s.seed = 10;
        let report = compare(&[s], None, 2).unwrap();
        assert_eq!(report.runs.len(), 6);
        let seeds: Vec<u64> = report.runs.iter().map(|r| r.seed).collect();
        assert_eq!(seeds, vec![10, 10, 10, 11, 11, 11]);
        assert_eq!(report.methods[2].runs, 2);
    }
}
