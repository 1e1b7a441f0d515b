//! Subcommands: each turns validated arguments into library calls and prints the results.

mod bench_nav;
mod compare;
mod demo;
mod experiment;
mod generate;
mod info;
mod plan;
mod scen;
pub mod shard;
mod simulate;
mod tune;
mod view;

use crate::args::{Cli, Command, FigureArgs};
use crate::config::RunConfig;
use crate::outputs::{Output, Outputs};
use anyhow::{bail, Context, Result};
use fusionnav::io::LoadedMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Runs a parsed command line: the global flags become the [`RunConfig`] first.
pub fn run(cli: Cli) -> Result<ExitCode> {
    let config = RunConfig::new(&cli.limits);
    let c = &config;
    match cli.command {
        Command::Info(a) => info::run(&a, c),
        Command::Plan(a) => plan::run(&a, c),
        Command::Scen(a) => scen::run(&a, c),
        Command::Demo(a) => demo::run(&a),
        Command::Experiment(a) => experiment::run(&a),
        Command::Simulate(a) => simulate::run(&a, c),
        Command::Tune(a) => tune::run(&a, c),
        Command::Compare(a) => compare::run(&a, c),
        Command::Generate(a) => generate::run(&a),
        Command::BenchNav(a) => bench_nav::run(&a, c),
        Command::View(a) => view::run(&a, c),
        Command::Merge(a) => merge(&a),
    }
}

/// `fusionnav merge`: the shards' report, by the command that made them.
fn merge(args: &crate::args::MergeArgs) -> Result<ExitCode> {
    let (kind, inputs, items) = shard::read_shards(&args.files)?;
    match kind.as_str() {
        "scen" => scen::merged(inputs, items, args.json),
        "compare" => compare::merged(inputs, items, args.json),
        other => bail!("shards of `{other}` cannot be merged by this version"),
    }
}

/// Checks the mover phases of `flag` (`--mover-phases`, `--mover-phase`): each a time >= 0.
pub fn check_mover_phases(flag: &str, phases: &[f64]) -> Result<()> {
    match phases.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
        Some(bad) => Err(crate::usage!("{flag}: {bad} is not a time >= 0 (s)")),
        None => Ok(()),
    }
}

/// The figure files of `--svg` and `--png`, declared in `outs` (checked now).
pub fn figure_outputs(outs: &mut Outputs, fig: &FigureArgs) -> Result<Vec<Output>> {
    Ok([
        outs.declare("--svg", fig.svg.as_deref(), &["svg"])?,
        outs.declare("--png", fig.png.as_deref(), &["png"])?,
    ]
    .into_iter()
    .flatten()
    .collect())
}

/// Draws the picture, built only when a file was asked for, into every file asked for.
pub fn save_figure<P: fusionnav_viz::Picture>(
    outs: &mut Outputs,
    files: &[Output],
    picture: impl FnOnce() -> P,
) -> Result<()> {
    if !files.is_empty() {
        let pic = picture();
        for f in files {
            outs.put_with(Some(f), |temp| pic.save(temp).map_err(anyhow::Error::from))?;
        }
    }
    Ok(())
}

/// A planning error with its cells in the map file's convention (`PlanError`'s own text shows
/// internal cells, row 0 at the bottom).
pub fn plan_error_text(e: &fusionnav::global::PlanError, map: &LoadedMap) -> String {
    use fusionnav::global::PlanError as E;
    let show = |c: fusionnav::grid::Cell| {
        let (x, y) = map.from_cell(c);
        format!("({x}, {y})")
    };
    match e {
        E::StartOutside(c) => format!("start cell {} is outside the map", show(*c)),
        E::GoalOutside(c) => format!("goal cell {} is outside the map", show(*c)),
        E::StartBlocked(c) => format!("start cell {} is blocked", show(*c)),
        E::GoalBlocked(c) => format!("goal cell {} is blocked", show(*c)),
        other => other.to_string(),
    }
}

/// The files named, and the files with extension `ext` (sorted) in the folders named.
pub fn collect_files(paths: &[PathBuf], ext: &str) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| format!("cannot read the folder {}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|e| e == ext))
                .collect();
            found.sort();
            if found.is_empty() {
                bail!("{} holds no .{ext} files", p.display());
            }
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// A progress bar of `len` steps on stderr, hidden when stderr is not a terminal.
pub fn progress(len: u64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(len);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:30.cyan/blue} {pos}/{len} {elapsed} {msg}")
    {
        pb.set_style(style);
    }
    pb
}

/// A spinner with a message on stderr for work of unknown length, hidden when stderr is not a
/// terminal.
pub fn spinner(message: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new_spinner();
    pb.set_message(message.to_string());
    pb.enable_steady_tick(std::time::Duration::from_millis(120));
    pb
}
