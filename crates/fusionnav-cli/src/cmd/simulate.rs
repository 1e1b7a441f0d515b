//! `fusionnav simulate SCENARIO.toml`.

use super::{figure_outputs, save_figure};
use crate::args::SimulateArgs;
use crate::config::RunConfig;
use crate::exit::Exit;
use crate::outputs::{Output, Outputs};
use crate::usage;
use anyhow::{Context, Result};
use fusionnav::nav::{read_weights, Method};
use fusionnav::sim::{run_episode, summary, Episode, Outcome, Scenario};
use std::process::ExitCode;

/// The method named on the command line.
pub fn parse_method(name: &str) -> Result<Method> {
    name.parse::<Method>().map_err(|e| usage!("--method: {e}"))
}

/// `simulate`'s flags, checked before any work: the method, `--rosbag` not there yet, and every
/// output file declared (the `--episode` folder is made last, once every other flag passed).
struct SimulateConfig {
    method: Method,
    outs: Outputs,
    trace: Option<Output>,
    figures: Vec<Output>,
    episode_json: Option<Output>,
    episode_page: Option<Output>,
}

impl SimulateConfig {
    fn new(args: &SimulateArgs) -> Result<Self> {
        let method = parse_method(&args.method)?;
        // --rosbag DIR: never overwritten.
        if let Some(dir) = &args.rosbag {
            if dir.exists() {
                return Err(usage!(
                    "--rosbag: {} exists already: a bag is never overwritten (remove it or choose another directory)",
                    dir.display()
                ));
            }
        }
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
        Ok(Self {
            method,
            outs,
            trace,
            figures,
            episode_json,
            episode_page,
        })
    }
}

pub fn run(args: &SimulateArgs, cfg: &RunConfig) -> Result<ExitCode> {
    let SimulateConfig {
        method,
        mut outs,
        trace,
        figures,
        episode_json,
        episode_page,
    } = SimulateConfig::new(args)?;
    let mut scenario = cfg.load_scenario(&args.scenario, args.profile)?;
    if let Some(phase) = args.mover_phase {
        super::check_mover_phases("--mover-phase", &[phase])?;
        scenario = scenario.with_mover_phase(phase);
    }
    if args.print_config {
        print_config(args, &scenario)?;
        return Ok(Exit::Success.into());
    }
    let weights = args.weights.as_deref().map(read_weights).transpose()?;
    let episode = run_episode(&scenario, method, weights)
        .with_context(|| format!("{}", args.scenario.display()))?;
    if args.json {
        println!(
            "{}",
            episode_report_json(args, method, &scenario, &episode)?
        );
    } else {
        print_episode(args, method, &scenario, &episode)?;
    }
    if let Some(dir) = &args.rosbag {
        write_rosbag(dir, &scenario, &episode)?;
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
    Ok(if episode.metrics.outcome == Outcome::Reached {
        Exit::Success
    } else {
        Exit::NotReached
    }
    .into())
}

/// `--print-config`: every resolved value with where it came from.
fn print_config(args: &SimulateArgs, scenario: &Scenario) -> Result<()> {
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
    Ok(())
}

/// The `--json` object of an episode.
fn episode_report_json(
    args: &SimulateArgs,
    method: Method,
    scenario: &Scenario,
    episode: &Episode,
) -> Result<serde_json::Value> {
    let mut v = serde_json::to_value(episode.metrics)?;
    v["method"] = serde_json::json!(method.name());
    v["scenario"] = serde_json::json!(args.scenario.display().to_string());
    v["weights"] = serde_json::to_value(episode.weights)?;
    v["profile"] = serde_json::json!(scenario.profile.name());
    v["reason"] = serde_json::json!(episode.reason);
    v["events"] = serde_json::to_value(&episode.events)?;
    v["replan_log"] = serde_json::to_value(&episode.replan_log)?;
    v["final_pose"] = serde_json::json!([
        episode.final_pose.x,
        episode.final_pose.y,
        episode.final_pose.theta
    ]);
    v["plans"] = serde_json::json!(episode.plans.len());
    if args.timing {
        v["timing"] = timing_json(episode);
    }
    Ok(v)
}

/// The readable report of an episode: metrics, events, replans, why it ended.
fn print_episode(
    args: &SimulateArgs,
    method: Method,
    scenario: &Scenario,
    episode: &Episode,
) -> Result<()> {
    let m = &episode.metrics;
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
    for r in &episode.replan_log {
        let arrived = r
            .arrived
            .map_or("not arrived".to_string(), |a| format!("arrived {a:.1} s"));
        println!(
            "  replan ({}) requested {:.1} s, {arrived}: {} expansions, modelled {:.1} ms, {}{}{}",
            r.reason,
            r.requested,
            r.expansions,
            r.modelled_s * 1e3,
            if r.found { "found" } else { "no path" },
            r.start_substitute.map_or(String::new(), |c| format!(
                " from the nearest safe cell {c}"
            )),
            if r.asynchronous {
                ""
            } else {
                " (in the cycle)"
            }
        );
    }
    println!("why it ended       {}", episode.reason);
    if args.timing {
        print_timing(episode, scenario.dwa.control_period);
    }
    Ok(())
}

/// `--rosbag DIR`: the episode recorded as a ROS 2 bag; its topics' counts on stderr.
fn write_rosbag(dir: &std::path::Path, scenario: &Scenario, episode: &Episode) -> Result<()> {
    let bag = fusionnav_ros2::record::record_episode(scenario, episode, dir)
        .with_context(|| format!("--rosbag {}", dir.display()))?;
    let counts: Vec<String> = bag
        .topics
        .iter()
        .map(|t| format!("{} {}", t.name, t.count))
        .collect();
    eprintln!(
        "rosbag {}: {} messages ({})",
        dir.display(),
        bag.message_count,
        counts.join(", ")
    );
    Ok(())
}

/// The wall-clock statistics of an episode as JSON (mean, p99, max in ms).
fn timing_json(e: &Episode) -> serde_json::Value {
    let t = &e.timing;
    let stat = |xs: &[f64]| {
        let (mean, p99, max) = summary(xs);
        serde_json::json!({ "n": xs.len(), "mean_ms": mean, "p99_ms": p99, "max_ms": max })
    };
    serde_json::json!({
        "cycle": stat(&t.cycle_ms),
        "step": stat(&t.step_ms),
        "map_update": stat(&t.update_ms),
        "replan": stat(&t.replan_ms),
        "planner_wait_ms": t.planner_wait_ms,
        "wall_s": t.wall_s,
        "sim_over_real": sim_over_real(e),
    })
}

/// Simulated seconds per wall second.
fn sim_over_real(e: &Episode) -> f64 {
    if e.timing.wall_s > 0.0 {
        e.metrics.nav_time_s / e.timing.wall_s
    } else {
        0.0
    }
}

/// `--timing` in text.
fn print_timing(e: &Episode, period: f64) {
    let t = &e.timing;
    println!("wall-clock timing  (not deterministic; mean / p99 / max, ms)");
    for (label, xs) in [
        ("navigator cycle", &t.cycle_ms),
        ("whole sim step", &t.step_ms),
        ("map update/scan", &t.update_ms),
        ("replan search", &t.replan_ms),
    ] {
        let (mean, p99, max) = summary(xs);
        println!(
            "  {label:<17}{mean:>9.3} {p99:>9.3} {max:>9.3}   (n = {})",
            xs.len()
        );
    }
    println!(
        "  planner waits    {:.1} ms in all (the simulated clock ahead of the planner thread)",
        t.planner_wait_ms
    );
    println!(
        "  sim / real       {:.1}x ({:.1} s simulated in {:.2} s; control period {:.0} ms)",
        sim_over_real(e),
        e.metrics.nav_time_s,
        t.wall_s,
        period * 1e3
    );
}
