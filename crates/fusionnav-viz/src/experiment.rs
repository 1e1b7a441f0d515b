//! Charts of the experiments: the improved A*'s ablation and the paper's Table 9.

use crate::chart::{BarChart, SERIES_COLORS};
use fusionnav_experiments::fusion::{CompareReport, BASELINES};
use fusionnav_experiments::global::{Ablation, MapReport, MethodRow, RowKey};
use fusionnav_experiments::paper;

/// The ablation of the improved A*: expanded nodes, turning angle and path length of each
/// configuration as % of `none` (the conventional A* with the improved one's heuristic and
/// diagonal rule), averaged over the maps of `reports`.
pub fn ablation_chart(reports: &[&MapReport]) -> BarChart {
    let configs: Vec<RowKey> = reports
        .first()
        .map(|r| r.ablation.iter().map(|a| a.method).collect())
        .unwrap_or_default();
    let rel = |key: RowKey, f: fn(&MethodRow) -> f64| -> Option<f64> {
        let v: Vec<f64> = reports
            .iter()
            .filter_map(|r| {
                let find = |k: RowKey| r.ablation.iter().find(|a| a.method == k);
                let base = f(find(Ablation::None.into())?);
                let x = f(find(key)?);
                (base > 0.0).then(|| 100.0 * x / base)
            })
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    let mut chart = BarChart::new(
        format!(
            "Ablation of the improved A*: mean over {} map(s), % of 'none'",
            reports.len()
        ),
        "% of 'none' (conventional A*)",
        configs.iter().map(RowKey::to_string).collect(),
    );
    type Metric = fn(&MethodRow) -> f64;
    let metrics: [(&str, Metric); 3] = [
        ("expanded nodes", |r| r.expanded as f64),
        ("turning angle", |r| r.turning_angle_deg),
        ("path length", |r| r.length),
    ];
    for (k, (name, f)) in metrics.iter().enumerate() {
        let values = configs.iter().map(|&c| rel(c, *f)).collect();
        chart.series(*name, SERIES_COLORS[k], values);
    }
    chart
}

/// Navigation time per method of a comparison, as means over its successful runs, beside the
/// paper's Table 9.
pub fn table9_time_chart(report: &CompareReport) -> BarChart {
    let names: Vec<String> = report
        .methods
        .iter()
        .map(|m| m.method.name().to_string())
        .collect();
    let mut c = BarChart::new(
        "Navigation execution time (Table 9)",
        "navigation time / s",
        names,
    );
    c.value_decimals(1);
    c.series(
        "paper",
        SERIES_COLORS[4],
        report
            .methods
            .iter()
            .map(|m| paper::table9(m.method).map(|p| p.nav_time_s))
            .collect(),
    );
    c.series(
        "fusionnav",
        SERIES_COLORS[0],
        report
            .methods
            .iter()
            .map(|m| m.nav_time_s.map(|t| t.mean))
            .collect(),
    );
    c
}

/// astar-ga-dwa against each baseline, scenario by scenario: its path length and navigation
/// time as a ratio to the baseline's on the same scenario (1 = equal, below 1 = better), one
/// group of bars per scenario. The chart for scenario sets that are not the paper's, where a
/// pooled mean would mix unlike scenarios.
pub fn paired_ratio_chart(report: &CompareReport) -> BarChart {
    let mut c = BarChart::new(
        "astar-ga-dwa / baseline, per scenario (paired runs)",
        "ratio to the baseline (1 = equal)",
        report.scenarios.clone(),
    );
    c.value_decimals(2);
    let mut k = 0;
    for p in BASELINES.iter().filter_map(|&b| report.paired_with(b)) {
        type Pick = fn(&fusionnav_experiments::fusion::ScenarioRatio) -> Option<f64>;
        let picks: [(&str, Pick); 2] = [("length", |s| s.length_ratio), ("time", |s| s.time_ratio)];
        for (what, pick) in picks {
            let values = report
                .scenarios
                .iter()
                .map(|name| {
                    p.scenarios
                        .iter()
                        .find(|s| &s.scenario == name)
                        .and_then(pick)
                })
                .collect();
            c.series(
                format!("{what} vs {}", p.baseline.name()),
                SERIES_COLORS[k % SERIES_COLORS.len()],
                values,
            );
            k += 1;
        }
    }
    c
}

/// Navigation time per scenario and method of a comparison: each bar the mean over the seeds
/// the method reached the goal in ("n/a" when it never did), grouped by scenario so the methods
/// are compared on the same scenario and seeds. For scenario sets that are not the paper's,
/// where the paper's Table 9 values do not apply.
///
/// ```
/// use fusionnav_experiments::fusion::compare;
/// use fusionnav::grid::OccupancyGrid;
/// use fusionnav::local::Pose;
/// use fusionnav::sim::Scenario;
/// let mut s = Scenario::new(OccupancyGrid::new(12, 6, 1.0).unwrap(), Pose::new(1.5, 3.0, 0.0), (10.5, 3.0));
/// s.name = "open".into();
/// let report = compare(&[s], None, 1).unwrap();
/// let svg = fusionnav_viz::experiment::per_scenario_time_chart(&report).to_svg();
/// assert!(svg.contains(">open<") && svg.contains(">astar-ga-dwa<"));
/// ```
pub fn per_scenario_time_chart(report: &CompareReport) -> BarChart {
    let mut c = BarChart::new(
        format!(
            "Navigation time per scenario ({} seed(s), reached runs)",
            report.seeds
        ),
        "navigation time / s",
        report.scenarios.clone(),
    );
    c.value_decimals(1);
    for (k, m) in report.methods.iter().enumerate() {
        let values = report
            .scenarios
            .iter()
            .map(|s| {
                let t: Vec<f64> = report
                    .runs
                    .iter()
                    .filter(|r| &r.scenario == s && r.method == m.method && r.success)
                    .map(|r| r.metrics.nav_time_s)
                    .collect();
                (!t.is_empty()).then(|| t.iter().sum::<f64>() / t.len() as f64)
            })
            .collect();
        c.series(
            m.method.name(),
            SERIES_COLORS[k % SERIES_COLORS.len()],
            values,
        );
    }
    c
}
