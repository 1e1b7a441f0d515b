//! `fusionnav simulate SCENARIO.toml`.

use super::{check_outputs, check_writable, save_figure};
use crate::args::SimulateArgs;
use anyhow::{Context, Result};
use fusionnav::nav::{read_weights, Method};
use fusionnav::sim::{run_episode, Outcome, Scenario};
use std::process::ExitCode;

/// The method named on the command line.
pub fn parse_method(name: &str) -> Result<Method> {
    name.parse::<Method>()
        .map_err(|e| anyhow::anyhow!("--method: {e}"))
}

pub fn run(args: &SimulateArgs) -> Result<ExitCode> {
    let method = parse_method(&args.method)?;
    check_outputs(&args.out, &args.trace)?;
    if let Some(dir) = &args.episode {
        for f in [super::view::EPISODE_FILE, "viewer.html"] {
            check_writable(&dir.join(f), args.out.force)?;
        }
    }
    let scenario = Scenario::load(&args.scenario)?;
    let weights = args.weights.as_deref().map(read_weights).transpose()?;
    let episode = run_episode(&scenario, method, weights)
        .with_context(|| format!("{}", args.scenario.display()))?;
    let m = &episode.metrics;
    if args.json {
        let mut v = serde_json::to_value(m)?;
        v["method"] = serde_json::json!(method.name());
        v["scenario"] = serde_json::json!(args.scenario.display().to_string());
        v["weights"] = serde_json::to_value(episode.weights)?;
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
    }
    if let Some(p) = &args.trace {
        std::fs::write(p, episode.trace_csv())
            .with_context(|| format!("cannot write {}", p.display()))?;
    }
    if let Some(dir) = &args.episode {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let data = fusionnav_viz::viewer::episode_data(&scenario, &episode);
        let file = dir.join(super::view::EPISODE_FILE);
        std::fs::write(&file, data.to_string())
            .with_context(|| format!("cannot write {}", file.display()))?;
        let page = dir.join("viewer.html");
        std::fs::write(&page, fusionnav_viz::viewer::page(&data))
            .with_context(|| format!("cannot write {}", page.display()))?;
    }
    save_figure(&args.out, || {
        let mut fig = fusionnav_viz::episode::episode_figure(&scenario, &episode);
        if args.out.full_map {
            fig.full_extent();
        }
        fig
    })?;
    Ok(if m.outcome == Outcome::Reached {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(crate::EXIT_NOT_REACHED)
    })
}
