//! `fusionnav compare`: the three fusion methods on scenarios, as the paper's Table 9.

use super::{figure_outputs, save_figure};
use crate::args::CompareArgs;
use crate::config::RunConfig;
use crate::exit::Exit;
use crate::output::Table;
use crate::outputs::{Output, Outputs};
use crate::usage;
use anyhow::{Context, Result};
use fusionnav::local::DwaWeights;
use fusionnav::nav::{read_weights, Method, Profile};
use fusionnav_experiments::fusion::{
    jobs, report_of_runs, run_jobs, CompareError, CompareReport, MeanSd, RunRecord, BASELINES,
    BOOTSTRAP_SEED,
};
use fusionnav_experiments::paper;
use fusionnav_experiments::stats::MedianInterval;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::process::ExitCode;

fn mean_sd(m: &Option<MeanSd>, decimals: usize) -> String {
    match m {
        None => "n/a".into(),
        Some(m) => match m.sd {
            Some(sd) => format!("{:.*} ± {:.*}", decimals, m.mean, decimals, sd),
            None => format!("{:.*}", decimals, m.mean),
        },
    }
}

fn pct(p: Option<f64>) -> String {
    p.map_or("n/a".into(), |p| format!("{p:.2}%"))
}

/// What a `compare` run was run on: equal in every shard of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompareInputs {
    scenarios: Vec<String>,
    seeds: usize,
    weights: Option<DwaWeights>,
    weights_file: Option<PathBuf>,
    /// Every scenario is one of the paper's (`profile = "paper"` in its file): report Table 9's way.
    paper: bool,
}

/// `compare`'s flags, checked before any scenario is read: the number of seeds and every output
/// file declared.
struct CompareConfig {
    outs: Outputs,
    figures: Vec<Output>,
}

impl CompareConfig {
    fn new(args: &CompareArgs) -> Result<Self> {
        if args.seeds == 0 {
            return Err(usage!("--seeds: {}", CompareError::NoSeeds));
        }
        let mut outs = Outputs::new(args.out.force);
        let figures = figure_outputs(&mut outs, &args.out)?;
        Ok(Self { outs, figures })
    }
}

pub fn run(args: &CompareArgs, cfg: &RunConfig) -> Result<ExitCode> {
    let CompareConfig { mut outs, figures } = CompareConfig::new(args)?;
    // Whether these are the paper's scenarios is what their files say; `--profile` then only
    // chooses the navigator they are run with.
    let mut scenarios = cfg.load_scenarios(&args.scenarios, None)?;
    let paper = scenarios.iter().all(|s| s.profile == Profile::Paper);
    if let Some(p) = args.profile {
        for s in &mut scenarios {
            s.profile = p;
        }
    }
    let weights = args.weights.as_deref().map(read_weights).transpose()?;
    if scenarios.is_empty() {
        return Err(CompareError::NoScenarios.into());
    }
    let inputs = CompareInputs {
        scenarios: scenarios.iter().map(|s| s.name.clone()).collect(),
        seeds: args.seeds,
        weights,
        weights_file: args.weights.clone(),
        paper,
    };
    let all = jobs(&scenarios, args.seeds);
    let slice = args
        .sweep
        .shard
        .map_or(0..all.len(), |s| s.range(all.len()));
    let pb = super::spinner("running the three methods on every scenario");
    let mut runs = run_jobs(&scenarios, weights, &all[slice])?;
    pb.finish_and_clear();
    if args.sweep.no_timings {
        for r in &mut runs {
            r.metrics.planning_ms_total = 0.0;
            r.metrics.cycle_ms_mean = 0.0;
            r.metrics.cycle_ms_max = 0.0;
        }
    }
    if let Some(shard) = args.sweep.shard {
        super::shard::print_shard("compare", shard, all.len(), &inputs, &runs)?;
        return Ok(ExitCode::SUCCESS);
    }
    let report = report_of_runs(inputs.scenarios.clone(), weights, args.seeds, runs);
    print_report(&inputs, &report, args.json)?;
    save_figure(&mut outs, &figures, || {
        if inputs.paper {
            fusionnav_viz::experiment::table9_time_chart(&report)
        } else {
            fusionnav_viz::experiment::paired_ratio_chart(&report)
        }
    })?;
    outs.commit()?;
    Ok(exit_code(&report))
}

/// `fusionnav merge` of `compare` shards.
pub fn merged(
    inputs: serde_json::Value,
    items: Vec<serde_json::Value>,
    json: bool,
) -> Result<ExitCode> {
    let inputs: CompareInputs = serde_json::from_value(inputs).context("the shards' inputs")?;
    let runs: Vec<RunRecord> = super::shard::typed(items)?;
    let report = report_of_runs(inputs.scenarios.clone(), inputs.weights, inputs.seeds, runs);
    print_report(&inputs, &report, json)?;
    Ok(exit_code(&report))
}

fn exit_code(report: &CompareReport) -> ExitCode {
    let all_ok = report
        .method(Method::AStarGaDwa)
        .is_some_and(|m| m.successes == m.runs);
    if all_ok {
        Exit::Success
    } else {
        Exit::NotReached
    }
    .into()
}

fn ratio_text(r: &Option<MedianInterval>) -> String {
    r.map_or("n/a".into(), |r| {
        format!("{:.3} [{:.3}, {:.3}]", r.median, r.low, r.high)
    })
}

/// The per-scenario paired ratios of astar-ga-dwa to each baseline.
fn print_paired(report: &CompareReport) {
    println!("astar-ga-dwa / baseline, paired per scenario over the runs both completed (median over scenarios, bootstrap 95% interval, seed {BOOTSTRAP_SEED}):");
    let mut t = Table::new(&["against", "scenarios paired", "length ratio", "time ratio"]);
    for p in BASELINES.iter().filter_map(|&b| report.paired_with(b)) {
        t.row(vec![
            p.baseline.name().into(),
            format!(
                "{}/{}",
                p.scenarios.iter().filter(|s| s.paired_runs > 0).count(),
                p.scenarios.len()
            ),
            ratio_text(&p.length),
            ratio_text(&p.time),
        ]);
    }
    print!("{t}");
    let mut s = Table::new(&["scenario", "against", "runs", "length ratio", "time ratio"]);
    for p in BASELINES.iter().filter_map(|&b| report.paired_with(b)) {
        for r in &p.scenarios {
            s.row(vec![
                r.scenario.clone(),
                p.baseline.name().into(),
                r.paired_runs.to_string(),
                r.length_ratio.map_or("n/a".into(), |x| format!("{x:.3}")),
                r.time_ratio.map_or("n/a".into(), |x| format!("{x:.3}")),
            ]);
        }
    }
    print!("{s}");
}

fn print_report(inputs: &CompareInputs, report: &CompareReport, json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string(report)?);
        return Ok(());
    }
    println!(
        "{} scenario(s), {} run(s) each; astar-ga-dwa weights: {}",
        report.scenarios.len(),
        report.seeds,
        inputs
            .weights_file
            .as_ref()
            .map_or("the method's defaults".to_string(), |p| p
                .display()
                .to_string())
    );
    // Pooled mean ± sd only for the paper's scenarios (its Table 9); over unlike scenarios,
    // the per-scenario paired ratios instead.
    let pooled = inputs.paper;
    let mut head = vec!["method", "success", "collisions"];
    if pooled {
        head.extend(["path length/m", "nav time/s"]);
    }
    head.extend(["min clearance/m", "cycle CPU/ms"]);
    if pooled {
        head.extend(["paper length/m", "paper time/s"]);
    }
    let mut t = Table::new(&head);
    for m in &report.methods {
        let paper = paper::table9(m.method);
        let mut row = vec![
            m.method.name().into(),
            format!("{}/{}", m.successes, m.runs),
            m.collisions.to_string(),
        ];
        if pooled {
            row.extend([mean_sd(&m.path_length, 2), mean_sd(&m.nav_time_s, 1)]);
        }
        row.extend([
            m.min_clearance_min
                .map_or("n/a".into(), |c| format!("{c:.3}")),
            mean_sd(&m.cycle_ms, 4),
        ]);
        if pooled {
            row.extend([
                paper.map_or("".into(), |p| format!("{:.2}", p.path_length)),
                paper.map_or("".into(), |p| format!("{:.2}", p.nav_time_s)),
            ]);
        }
        t.row(row);
    }
    print!("{t}");
    if !pooled {
        print_paired(report);
        return Ok(());
    }
    println!("reductions of astar-ga-dwa (ours from the means; paired over runs both completed; the paper's):");
    let mut r = Table::new(&[
        "against",
        "length",
        "time",
        "paired length",
        "paired time",
        "paper length",
        "paper time",
    ]);
    for x in BASELINES.iter().filter_map(|&b| report.reduction(b)) {
        r.row(vec![
            x.baseline.name().into(),
            pct(x.path_length_pct),
            pct(x.nav_time_pct),
            pct(x.paired_path_length_pct),
            pct(x.paired_nav_time_pct),
            format!("{:.2}%", x.paper_quoted_path_length_pct),
            format!("{:.2}%", x.paper_quoted_nav_time_pct),
        ]);
    }
    print!("{r}");
    Ok(())
}
