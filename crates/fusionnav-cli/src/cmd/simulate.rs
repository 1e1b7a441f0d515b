//! `fusionnav simulate SCENARIO.toml`.

use super::{figure_outputs, load_scenario, save_figure};
use crate::args::SimulateArgs;
use crate::exit::Exit;
use crate::outputs::Outputs;
use crate::usage;
use anyhow::{Context, Result};
use fusionnav::nav::{read_weights, Method};
use fusionnav::sim::{run_episode, Outcome};
use std::process::ExitCode;

/// The method named on the command line.
pub fn parse_method(name: &str) -> Result<Method> {
    name.parse::<Method>().map_err(|e| usage!("--method: {e}"))
}

pub fn run(args: &SimulateArgs) -> Result<ExitCode> {
    let method = parse_method(&args.method)?;
    let mut outs = Outputs::new(args.out.force);
    let trace = outs.declare("--trace", args.trace.as_deref(), &["csv"])?;
    let figures = figure_outputs(&mut outs, &args.out)?;
    // --episode DIR: the folder is made now, its two files are declared like any output.
    let (episode_json, episode_page) = match &args.episode {
        Some(dir) => {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("--episode: cannot create {}", dir.display()))?;
            (
                outs.declare(
                    "--episode",
                    Some(&dir.join(super::view::EPISODE_FILE)),
                    &["json"],
                )?,
                outs.declare("--episode", Some(&dir.join("viewer.html")), &["html"])?,
            )
        }
        None => (None, None),
    };
    let scenario = load_scenario(&args.scenario, args.profile)?;
    if args.print_config {
        let resolved = scenario.resolve()?;
        if args.json {
            let rows: Vec<_> = resolved
                .entries
                .iter()
                .map(|e| serde_json::json!({"key": e.key, "value": e.value, "source": e.source.to_string()}))
                .collect();
            println!(
                "{}",
                serde_json::json!({"scenario": args.scenario.display().to_string(), "profile": scenario.profile.name(), "settings": rows})
            );
        } else {
            println!(
                "# {} (profile {})",
                args.scenario.display(),
                scenario.profile
            );
            print!("{}", resolved.table());
        }
        return Ok(Exit::Success.into());
    }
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
    if trace.is_some() {
        outs.put(trace.as_ref(), episode.trace_csv())?;
    }
    if episode_json.is_some() {
        let data = fusionnav_viz::viewer::episode_data(&scenario, &episode);
        outs.put(episode_json.as_ref(), data.to_string())?;
        outs.put(episode_page.as_ref(), fusionnav_viz::viewer::page(&data))?;
    }
    save_figure(&mut outs, &figures, || {
        let mut fig = fusionnav_viz::episode::episode_figure(&scenario, &episode);
        if args.out.full_map {
            fig.full_extent();
        }
        fig
    })?;
    outs.commit()?;
    Ok(if m.outcome == Outcome::Reached {
        Exit::Success
    } else {
        Exit::NotReached
    }
    .into())
}
