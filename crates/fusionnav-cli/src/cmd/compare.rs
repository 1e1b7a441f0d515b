//! `fusionnav compare`: the three fusion methods on scenarios, as the paper's Table 9.

use super::{figure_outputs, load_scenarios, save_figure};
use crate::args::CompareArgs;
use crate::exit::Exit;
use crate::output::Table;
use crate::outputs::Outputs;
use anyhow::Result;
use fusionnav::experiment::fusion::{compare, MeanSd, PAPER_TABLE9};
use fusionnav::nav::{read_weights, Method};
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

pub fn run(args: &CompareArgs) -> Result<ExitCode> {
    let mut outs = Outputs::new(args.out.force);
    let figures = figure_outputs(&mut outs, &args.out)?;
    let scenarios = load_scenarios(&args.scenarios, args.profile)?;
    let weights = args.weights.as_deref().map(read_weights).transpose()?;
    let pb = super::spinner("running the three methods on every scenario");
    let report = compare(&scenarios, weights, args.seeds)?;
    pb.finish_and_clear();
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        println!(
            "{} scenario(s), {} run(s) each; astar-ga-dwa weights: {}",
            report.scenarios.len(),
            report.seeds,
            args.weights
                .as_ref()
                .map_or("the method's defaults".to_string(), |p| p
                    .display()
                    .to_string())
        );
        let mut t = Table::new(&[
            "method",
            "success",
            "collisions",
            "path length/m",
            "nav time/s",
            "min clearance/m",
            "cycle CPU/ms",
            "paper length/m",
            "paper time/s",
        ]);
        for m in &report.methods {
            let paper = PAPER_TABLE9.iter().find(|p| p.method == m.method);
            t.row(vec![
                m.method.name().into(),
                format!("{}/{}", m.successes, m.runs),
                m.collisions.to_string(),
                mean_sd(&m.path_length, 2),
                mean_sd(&m.nav_time_s, 1),
                m.min_clearance_min
                    .map_or("n/a".into(), |c| format!("{c:.3}")),
                mean_sd(&m.cycle_ms, 4),
                paper.map_or("".into(), |p| format!("{:.2}", p.path_length)),
                paper.map_or("".into(), |p| format!("{:.2}", p.nav_time_s)),
            ]);
        }
        print!("{t}");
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
        for x in &report.reductions {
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
    }
    save_figure(&mut outs, &figures, || {
        fusionnav_viz::experiment::table9_time_chart(&report)
    })?;
    outs.commit()?;
    let all_ok = report
        .method(Method::AStarGaDwa)
        .is_some_and(|m| m.successes == m.runs);
    Ok(if all_ok {
        Exit::Success
    } else {
        Exit::NotReached
    }
    .into())
}
