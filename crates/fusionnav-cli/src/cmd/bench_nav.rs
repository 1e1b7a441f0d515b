//! `fusionnav bench-nav DIR`: the navigation benchmark.

use crate::args::BenchNavArgs;
use crate::config::RunConfig;
use crate::output::Table;
use anyhow::Result;
use fusionnav::nav::read_weights;
use fusionnav_experiments::barn;
use fusionnav_experiments::nav_bench::{make_set, run_benchmark, Proportion, SetSpec};
use std::process::ExitCode;

fn prop(p: &Proportion) -> String {
    format!(
        "{}/{} [{:.0}-{:.0}%]",
        p.count,
        p.total,
        100.0 * p.low,
        100.0 * p.high
    )
}

pub fn run(args: &BenchNavArgs, cfg: &RunConfig) -> Result<ExitCode> {
    let worlds = args
        .barn
        .as_deref()
        .map(|dir| barn::read_worlds(dir, args.split))
        .transpose()?;
    if let (true, Some(worlds), Some(dir)) = (args.make, &worlds, &args.dir) {
        let files = barn::write_set(worlds, dir, args.force)?;
        println!("{} scenario(s) written to {}", files.len(), dir.display());
        return Ok(ExitCode::SUCCESS);
    }
    let Some(dir) = args.dir.as_ref().or(args.barn.as_ref()) else {
        anyhow::bail!("give a folder of scenarios or --barn WORLDS");
    };
    if args.make {
        let spec = SetSpec {
            first_seed: args.first_seed,
            per_cell: args.per_cell,
            prefix: args.prefix.clone(),
        };
        let pb = super::spinner("generating and checking the scenarios");
        let files = make_set(&args.maps, dir, &spec, args.force)?;
        pb.finish_and_clear();
        println!("{} scenario(s) written to {}", files.len(), dir.display());
        return Ok(ExitCode::SUCCESS);
    }
    let scenarios = match &worlds {
        Some(worlds) => worlds
            .iter()
            .map(|w| w.scenario())
            .collect::<Result<Vec<_>, _>>()?,
        None => cfg.load_scenarios(std::slice::from_ref(dir), None)?,
    };
    if scenarios.is_empty() {
        anyhow::bail!("{}: no scenario files (*.toml) to run", dir.display());
    }
    let reference = args
        .reference_paths
        .clone()
        .or_else(|| args.barn.as_ref().map(|d| d.join("reference_paths.csv")));
    let lengths = reference
        .as_deref()
        .map(barn::read_reference_lengths)
        .transpose()?;
    if let (Some(lengths), Some(file)) = (&lengths, &reference) {
        if let Some(s) = scenarios.iter().find(|s| !lengths.contains_key(&s.name)) {
            anyhow::bail!(
                "{}: no reference length for scenario {}",
                file.display(),
                s.name
            );
        }
    }
    let weights = args.weights.as_deref().map(read_weights).transpose()?;
    let pb = super::spinner("running every method in every profile on every scenario");
    let report = run_benchmark(&scenarios, &args.profiles, weights, lengths.as_ref())?;
    pb.finish_and_clear();
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{} scenario(s) in {}; time ratio: median over scenarios both reached of time / {}'s",
        report.scenarios.len(),
        dir.display(),
        report.reference
    );
    let mut t = Table::new(&[
        "method",
        "profile",
        "reached [95% CI]",
        "collision",
        "(moving)",
        "stuck",
        "timeout",
        "time ratio",
        "mean time",
        "score",
        "recoveries fired",
    ]);
    for r in &report.rows {
        let rec: Vec<String> = r
            .recoveries
            .iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect();
        t.row(vec![
            r.method.clone(),
            r.profile.to_string(),
            prop(&r.reached),
            prop(&r.collision),
            r.moving_collisions.to_string(),
            prop(&r.stuck),
            prop(&r.timeout),
            r.median_time_ratio
                .map_or("n/a".into(), |x| format!("{x:.3} ({})", r.paired)),
            r.mean_time.map_or("n/a".into(), |t| format!("{t:.1} s")),
            r.score.map_or("-".into(), |s| format!("{s:.3}")),
            if rec.is_empty() {
                "-".into()
            } else {
                rec.join(", ")
            },
        ]);
    }
    print!("{t}");
    if args.failures {
        for f in &report.failures {
            println!("{f}");
        }
    }
    Ok(ExitCode::SUCCESS)
}
