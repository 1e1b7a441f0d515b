//! `fusionnav simulate SCENARIO.toml`.

use super::{check_outputs, save_figure};
use crate::args::SimulateArgs;
use anyhow::{Context, Result};
use fusionnav::nav::{read_weights, Method};
use fusionnav::sim::{run_episode, Outcome};
use std::process::ExitCode;

/// The method named on the command line.
pub fn parse_method(name: &str) -> Result<Method> {
    name.parse::<Method>()
        .map_err(|e| anyhow::anyhow!("--method: {e}"))
}

pub fn run(args: &SimulateArgs) -> Result<ExitCode> {
    let method = parse_method(&args.method)?;
    check_outputs(&args.out, &args.trace)?;
    let scenario = super::load_scenario(&args.scenario, args.profile)?;
    let weights = args.weights.as_deref().map(read_weights).transpose()?;
    let episode = run_episode(&scenario, method, weights)
        .with_context(|| format!("{}", args.scenario.display()))?;
    let m = &episode.metrics;
    if args.json {
        let mut v = serde_json::to_value(m)?;
        v["method"] = serde_json::json!(method.name());
        v["scenario"] = serde_json::json!(args.scenario.display().to_string());
        v["weights"] = serde_json::to_value(episode.weights)?;
        v["profile"] = serde_json::json!(scenario.profile.name());
        v["reason"] = serde_json::json!(episode.reason);
        v["events"] = serde_json::to_value(&episode.events)?;
        println!("{v}");
    } else {
        println!("scenario           {}", args.scenario.display());
        println!("method             {}", method.name());
        println!(
            "outcome            {}",
            serde_json::to_value(m.outcome)?.as_str().unwrap_or("?")
        );
        println!("path length        {:.2} m", m.path_length);
        println!("navigation time    {:.1} s (simulated)", m.nav_time_s);
        println!(
            "planning CPU       {:.2} ms in all; per cycle {:.4} ms mean, {:.4} ms max",
            m.planning_ms_total, m.cycle_ms_mean, m.cycle_ms_max
        );
        println!("min clearance      {:.3} m", m.min_clearance);
        println!("global replans     {}", m.replans);
        println!("collisions         {}", m.collisions);
        println!("braking cycles     {} of {}", m.braking_cycles, m.cycles);
        println!("profile            {}", scenario.profile);
        println!("recoveries         {}", m.recoveries);
        for e in &episode.events {
            println!(
                "  {:>7.1} s  {:<16} at ({:.2}, {:.2}): {}",
                e.time, e.kind, e.at.0, e.at.1, e.reason
            );
        }
        println!("why it ended       {}", episode.reason);
    }
    if let Some(p) = &args.trace {
        std::fs::write(p, episode.trace_csv())
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    save_figure(&args.out, || {
        fusionnav_viz::episode::episode_figure(&scenario, &episode)
    })?;
    Ok(if m.outcome == Outcome::Reached {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(crate::EXIT_NOT_REACHED)
    })
}
