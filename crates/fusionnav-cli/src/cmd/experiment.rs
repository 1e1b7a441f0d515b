//! `fusionnav experiment global`: the paper's Tables 3-7, the ablation, and a Moving AI aggregate.

use crate::args::{ExperimentArgs, ExperimentKind, GlobalExperimentArgs};
use crate::output::Table;
use anyhow::Result;
use fusionnav_experiments::global::{
    global_report, paper_maps, paper_maps_embedded, verdict, GlobalMethod, MapReport, MethodRow,
    VerdictRow, RUN_BATCH, VERDICT_METHODS,
};
use fusionnav_experiments::movingai::{
    movingai_aggregate_files, movingai_methods, AggregateRow, MovingAiMethod,
};
use fusionnav_experiments::paper::PlannerRow;
use fusionnav_experiments::stats::{MedianInterval, PairedTTest, Wilcoxon};
use std::path::PathBuf;
use std::process::ExitCode;

pub fn run(args: &ExperimentArgs) -> Result<ExitCode> {
    match &args.which {
        ExperimentKind::Global(a) => global(a),
    }
}

fn global(args: &GlobalExperimentArgs) -> Result<ExitCode> {
    let mut outs = crate::outputs::Outputs::new(args.out.force);
    let figures = super::figure_outputs(&mut outs, &args.out)?;
    let maps = match &args.maps {
        Some(dir) => paper_maps(dir)?,
        None => paper_maps_embedded()?,
    };
    let repeats = args.repeats as usize;
    let pb = super::progress(maps.len() as u64 + 1);
    let reports: Vec<MapReport> = maps
        .iter()
        .map(|m| {
            pb.set_message(m.name.clone());
            let r = global_report(m, repeats);
            pb.inc(1);
            r
        })
        .collect();
    let files = super::collect_files(&args.scen, "scen")?;
    let aggregate = if files.is_empty() {
        Vec::new()
    } else {
        pb.set_message("Moving AI aggregate");
        movingai_aggregate_files(&files, &movingai_methods())?
    };
    pb.finish_and_clear();
    super::save_figure(&mut outs, &figures, || {
        fusionnav_viz::experiment::ablation_chart(&reports.iter().collect::<Vec<_>>())
    })?;
    outs.commit()?;
    let verdict_rows = verdict(&reports);
    if args.json {
        let v = serde_json::json!({
            "repeats": repeats,
            "verdict": verdict_rows,
            "maps": reports,
            "movingai": { "files": files, "rows": aggregate },
        });
        println!("{v}");
        return Ok(ExitCode::SUCCESS);
    }
    for r in &reports {
        print_map_report(r);
    }
    if !aggregate.is_empty() {
        print_aggregate(&files, &aggregate);
    }
    print_verdict(&verdict_rows, &aggregate);
    Ok(ExitCode::SUCCESS)
}

fn paper_row(t: &mut Table, name: &str, p: &PlannerRow) {
    t.row(vec![
        name.to_string(),
        format!("{:.1} ± {:.1}", p.time_mean_s * 1e3, p.time_sd_s * 1e3),
        format!("{:.2}", p.turning_angle_deg),
        p.turns.to_string(),
        format!("{:.2}", p.length_m),
        p.nodes.to_string(),
    ]);
}

fn method_row(t: &mut Table, r: &MethodRow) {
    t.row(vec![
        r.method.to_string(),
        format!("{:.4} ± {:.4}", r.planning_ms_mean, r.planning_ms_sd),
        format!("{:.2}", r.turning_angle_deg),
        r.turns.to_string(),
        if r.found {
            format!("{:.2}", r.length)
        } else {
            "no path".into()
        },
        format!(
            "{}{}",
            r.expanded,
            if r.fallback_used { " (fallback)" } else { "" }
        ),
    ]);
}

const HEADER: [&str; 6] = [
    "method",
    "planning time/ms",
    "turning angle/°",
    "turns",
    "length/m",
    "expanded",
];

fn p_text(t: &Option<PairedTTest>) -> String {
    t.map_or("n/a".into(), |t| {
        format!(
            "t = {:.2}, dof {}, p = {:.3e} ({})",
            t.t,
            t.dof,
            t.p_value,
            if t.p_value < 0.05 {
                "significant at 0.05"
            } else {
                "not significant at 0.05"
            }
        )
    })
}

fn print_map_report(r: &MapReport) {
    let m = &r.map;
    println!(
        "== {} ({} x {}, {:.2}% obstacles), start {:?} goal {:?} (paper coordinates), {} timed runs",
        m.name,
        r.width,
        r.height,
        m.obstacle_ratio * 100.0,
        m.paper_start,
        m.paper_goal,
        r.repeats
    );
    let mut t = Table::new(&HEADER);
    paper_row(&mut t, "paper: conventional A*", &m.paper.conventional);
    paper_row(&mut t, "paper: improved A*", &m.paper.improved);
    for row in &r.methods {
        method_row(&mut t, row);
    }
    print!("{t}");
    println!(
        "paired t-test of planning times (Table 7; paper p = {}):",
        m.paper.p_value
    );
    println!(
        "  improved vs conventional (paper's rules): {}",
        p_text(&r.t_test)
    );
    println!(
        "  improved vs conventional (same rule):     {}",
        p_text(&r.t_test_same_rule)
    );
    println!(
        "Table 7 by the Wilcoxon signed-rank test ({} runs of {} plans each; one preempted run cannot flip it):",
        r.repeats, RUN_BATCH
    );
    println!(
        "  improved (paper) vs conventional (paper): {}",
        wilcoxon_text(&r.wilcoxon, &r.time_ratio)
    );
    for row in r.methods.iter().skip(1) {
        if row.method != GlobalMethod::ImprovedPaper.into() {
            println!(
                "  {} vs conventional (paper): {}",
                row.method,
                wilcoxon_text(&row.vs_baseline_wilcoxon, &row.time_ratio_vs_baseline)
            );
        }
    }
    for (sign, rows) in [("exp-neg", &r.ablation), ("exp-pos", &r.ablation_exp_pos)] {
        println!("ablation, adaptive heuristic {sign} (improved A* modules; 'none' is the conventional A* with the improved one's heuristic and rule):");
        let mut a = Table::new(&HEADER);
        for row in rows {
            method_row(&mut a, row);
        }
        print!("{a}");
    }
    println!();
}

fn wilcoxon_text(w: &Option<Wilcoxon>, ratio: &Option<MedianInterval>) -> String {
    let Some(w) = w else {
        return "n/a".into();
    };
    let ratio = ratio.map_or("n/a".into(), |r| {
        format!("{:.2}x [{:.2}, {:.2}]", r.median, r.low, r.high)
    });
    format!(
        "W+ = {}, W- = {}, p = {:.3e}{} ({}), rank-biserial r = {:+.2}; time ratio median {ratio} (95% bootstrap)",
        w.w_plus,
        w.w_minus,
        w.p_value,
        if w.exact { " exact" } else { "" },
        if w.p_value < 0.05 {
            "significant at 0.05"
        } else {
            "not significant at 0.05"
        },
        w.rank_biserial
    )
}

fn print_verdict(rows: &[VerdictRow], aggregate: &[AggregateRow]) {
    println!("== verdict: which sign of eq. 15 reproduces the paper's node reductions, and at what cost in length");
    let mut t = Table::new(&[
        "map",
        "configuration",
        "nodes vs conventional",
        "paper",
        "length vs conventional",
        "paper",
        "reduction reproduced",
    ]);
    for r in rows {
        t.row(vec![
            r.map.clone(),
            r.method.to_string(),
            format!("{:+.1}%", r.nodes_pct),
            format!("{:+.1}%", r.paper_nodes_pct),
            format!("{:+.1}%", r.length_pct),
            format!("{:+.1}%", r.paper_length_pct),
            if r.reproduces_reduction { "yes" } else { "no" }.into(),
        ]);
    }
    print!("{t}");
    let mine: Vec<&AggregateRow> = aggregate
        .iter()
        .filter(|r| matches!(r.method, MovingAiMethod::Global(m) if VERDICT_METHODS.contains(&m)))
        .collect();
    if mine.is_empty() {
        return;
    }
    println!("on the Moving AI files (against the optimal conventional A*):");
    let mut m = Table::new(&[
        "configuration",
        "length/optimal median",
        "worst",
        "expanded/A* median",
        "detour guard used",
    ]);
    for r in mine {
        m.row(vec![
            r.method.to_string(),
            format!("{:.4}", r.length_ratio_median),
            format!("{:.4}", r.length_ratio_worst),
            format!("{:.3}", r.expanded_ratio_median),
            r.detour_guard_used.to_string(),
        ]);
    }
    print!("{m}");
}

fn print_aggregate(files: &[PathBuf], rows: &[AggregateRow]) {
    println!(
        "== Moving AI aggregate over {} scenario files:",
        files.len()
    );
    for f in files {
        println!("   {}", f.display());
    }
    let mut t = Table::new(&[
        "method",
        "queries",
        "length/optimal median",
        "worst",
        "expanded/A* median",
        "mean",
        "fallback",
        "no path",
        "time/ms",
    ]);
    for r in rows {
        t.row(vec![
            r.method.to_string(),
            r.queries.to_string(),
            format!("{:.4}", r.length_ratio_median),
            format!("{:.4}", r.length_ratio_worst),
            format!("{:.3}", r.expanded_ratio_median),
            format!("{:.3}", r.expanded_ratio_mean),
            r.fallback_used.to_string(),
            r.no_path.to_string(),
            format!("{:.1}", r.total_ms),
        ]);
    }
    print!("{t}");
}
