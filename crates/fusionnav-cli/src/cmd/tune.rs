//! `fusionnav tune`: offline GA tuning of the DWA weights (paper eq. 23-29).

use crate::args::{AggregateArg, GenesArg, ObjectiveArg, TuneArgs};
use crate::config::RunConfig;
use crate::exit::Exit;
use crate::outputs::{Output, Outputs};
use crate::usage;
use anyhow::{Context, Result};
use fusionnav::local::DwaWeights;
use fusionnav::sim::Scenario;
use fusionnav::tune::{
    minimise, DwaObjective, GaConfig, GenerationStats, ObjectiveKind, SetAggregate,
};
use std::fmt::Write as _;
use std::process::ExitCode;
use std::time::Instant;

/// The text of a weights file, with where it came from in comments.
pub fn weights_file_text(w: &DwaWeights, provenance: &str) -> Result<String> {
    #[derive(serde::Serialize)]
    struct File<'a> {
        weights: &'a DwaWeights,
    }
    let mut s = String::new();
    for line in provenance.lines() {
        let _ = writeln!(s, "# {line}");
    }
    s.push_str(&toml::to_string(&File { weights: w })?);
    Ok(s)
}

/// The names of the genes, in genome order ([`DwaWeights::from_slice`]).
const GENE_NAMES: [&str; 5] = [
    "velocity",
    "heading",
    "clearance",
    "path",
    "time_to_collision",
];

/// One CSV row per generation: best, mean, worst J and the generation's best weights.
fn history_csv(history: &[GenerationStats], genes: usize) -> String {
    let mut s = format!(
        "generation,best,mean,worst,best_so_far,failures,evaluations,{}\n",
        GENE_NAMES[..genes].join(",")
    );
    for g in history {
        let _ = write!(
            s,
            "{},{},{},{},{},{},{}",
            g.generation, g.best, g.mean, g.worst, g.best_so_far, g.failures, g.evaluations
        );
        for x in &g.best_genes {
            let _ = write!(s, ",{x}");
        }
        s.push('\n');
    }
    s
}

/// `tune`'s flags, checked before any scenario is read: the GA's sizes (against the run's
/// budget), the thread count, then every output file declared.
struct TuneConfig {
    ga: GaConfig,
    outs: Outputs,
    out: Option<Output>,
    csv: Option<Output>,
    plot: Option<Output>,
}

impl TuneConfig {
    fn new(args: &TuneArgs, cfg: &RunConfig) -> Result<Self> {
        let genes = match args.genes {
            GenesArg::Paper => DwaWeights::GENOME_LEN,
            GenesArg::All => GENE_NAMES.len(),
        };
        let ga = GaConfig {
            lower: vec![0.0; genes],
            upper: vec![1.0; genes],
            population: args.population,
            generations: args.generations,
            elitism: args.elitism,
            seed: args.seed,
            ..GaConfig::default()
        };
        ga.validate().map_err(|e| usage!("{e}"))?;
        cfg.budget
            .check_ga(ga.population, ga.generations)
            .map_err(|e| usage!("{e}"))?;
        if args.threads == Some(0) {
            return Err(usage!("--threads 0: expected at least 1"));
        }
        super::check_mover_phases("--mover-phases", &args.phases.list)?;
        let mut outs = Outputs::new(args.force);
        let out = outs.declare("--out", args.out.as_deref(), &["toml"])?;
        let csv = outs.declare("--csv", args.csv.as_deref(), &["csv"])?;
        let plot = outs.declare("--plot", args.plot.as_deref(), &["svg", "png"])?;
        Ok(Self {
            ga,
            outs,
            out,
            csv,
            plot,
        })
    }
}

pub fn run(args: &TuneArgs, cfg: &RunConfig) -> Result<ExitCode> {
    let TuneConfig {
        ga: config,
        mut outs,
        out,
        csv,
        plot,
    } = TuneConfig::new(args, cfg)?;
    let mut scenarios = cfg.load_scenarios(&args.scenarios, args.profile)?;
    if args.phases.given() {
        scenarios = scenarios
            .into_iter()
            .flat_map(|s| {
                args.phases.list.iter().map(move |&t| {
                    let mut p = s.clone().with_mover_phase(t);
                    p.name = format!("{}{}", s.name, Scenario::phase_label(t));
                    p
                })
            })
            .collect();
    }
    let names: Vec<String> = scenarios.iter().map(|s| s.name.clone()).collect();
    let objective = DwaObjective::new(scenarios)?
        .with_kind(match args.objective {
            ObjectiveArg::TimePlusLength => ObjectiveKind::TimePlusLength,
            ObjectiveArg::Time => ObjectiveKind::Time,
            ObjectiveArg::Length => ObjectiveKind::Length,
        })
        .with_aggregate(match args.aggregate {
            AggregateArg::AnyFailure => SetAggregate::AnyFailure,
            AggregateArg::MeanWithPenalties => SetAggregate::MeanWithPenalties,
        });
    let bar = super::progress(config.generations as u64);
    let started = Instant::now();
    let run_ga = || {
        minimise(
            &config,
            |x| objective.evaluate(x),
            |g| {
                let rate = g.evaluations as f64 / started.elapsed().as_secs_f64().max(1e-9);
                bar.set_message(format!(
                    "best J {:.3}  {:.0} evaluations/s",
                    g.best_so_far, rate
                ));
                bar.inc(1);
            },
        )
    };
    let result = match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("cannot start the worker threads")?
            .install(run_ga)?,
        None => run_ga()?,
    };
    bar.finish_and_clear();
    let secs = started.elapsed().as_secs_f64();
    let weights = objective
        .weights(&result.best)
        .context("the GA's best genes are not valid DWA weights")?;
    let detail = objective.evaluate_detailed(&result.best);
    println!("scenarios          {}", names.join(", "));
    println!(
        "GA                 population {}, {} generations, seed {}, elitism {}, {} evaluations in {:.2} s ({:.0} episodes/s)",
        config.population,
        config.generations,
        config.seed,
        if config.elitism { "on" } else { "off" },
        result.evaluations,
        secs,
        (result.evaluations * names.len()) as f64 / secs.max(1e-9)
    );
    println!(
        "best J             {:.4}{}",
        result.best_fitness,
        if detail.failed {
            "  (FAILED: the penalty)"
        } else {
            ""
        }
    );
    print!(
        "tuned weights      velocity (alpha) {:.4}, heading (beta) {:.4}, clearance (gamma) {:.4}",
        weights.velocity, weights.heading, weights.clearance
    );
    if args.genes == GenesArg::All {
        print!(
            ", path {:.4}, time_to_collision {:.4}",
            weights.path, weights.time_to_collision
        );
    }
    println!();
    for r in &detail.runs {
        println!(
            "  {:<28} {:<9} length {:>6.2} m  time {:>6.1} s",
            r.scenario,
            r.outcome
                .map_or("error".to_string(), |o| serde_json::to_value(o)
                    .ok()
                    .and_then(|v| v.as_str().map(String::from))
                    .unwrap_or_default()),
            r.path_length,
            r.nav_time_s
        );
    }
    if detail.failed {
        let failed: Vec<&str> = detail
            .runs
            .iter()
            .filter(|r| r.outcome != Some(fusionnav::sim::Outcome::Reached))
            .map(|r| r.scenario.as_str())
            .collect();
        // Under `any-failure` a failed run makes J the penalty, so the weights say nothing; under
        // `mean-with-penalties` J still ranks them by the runs that succeed and how many fail.
        if objective.aggregate() == SetAggregate::AnyFailure {
            eprintln!(
                "error: the best weights found do not reach the goal on {}; no output written (try more generations or a larger population)",
                failed.join(", ")
            );
            return Ok(Exit::NotReached.into());
        }
        eprintln!(
            "warning: the best weights found do not reach the goal on {} of {} scenarios: {}",
            failed.len(),
            detail.runs.len(),
            failed.join(", ")
        );
    }
    if let Some(p) = &out {
        let p = p.path();
        let provenance = format!(
            "DWA weights of astar-ga-dwa, tuned by `fusionnav tune` (paper eq. 23-29)\nscenarios: {}\ngenes {}, population {}, generations {}, seed {}, elitism {}, objective {}, aggregate {}\nbest J {}",
            names.join(", "),
            GENE_NAMES[..config.lower.len()].join(", "),
            config.population,
            config.generations,
            config.seed,
            config.elitism,
            objective.kind().name(),
            objective.aggregate().name(),
            result.best_fitness
        );
        outs.put(out.as_ref(), weights_file_text(&weights, &provenance)?)?;
        println!("weights file       {}", p.display());
    }
    outs.put(
        csv.as_ref(),
        history_csv(&result.history, config.lower.len()),
    )?;
    if plot.is_some() {
        let chart = fusionnav_viz::tuning::convergence_chart(
            &result.history,
            config.penalty,
            &format!("J: {}", objective.kind().name()),
        );
        outs.put_with(plot.as_ref(), |t| {
            chart.save(t).map_err(anyhow::Error::from)
        })?;
    }
    outs.commit()?;
    Ok(Exit::Success.into())
}
