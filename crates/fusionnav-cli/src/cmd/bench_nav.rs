//! `fusionnav bench-nav DIR`: the navigation benchmark.

use crate::args::BenchNavArgs;
use crate::config::RunConfig;
use crate::output::Table;
use crate::usage;
use anyhow::Result;
use fusionnav::nav::read_weights;
use fusionnav::nav::tracker::TrackerConfig;
use fusionnav_experiments::barn;
use fusionnav_experiments::nav_bench::{make_set, run_benchmark, Movers, Proportion, SetSpec};
use std::path::{Path, PathBuf};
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

/// What `bench-nav` was asked to do, checked before any world or scenario is read.
enum BenchNavConfig<'a> {
    /// `--make --barn WORLDS DIR`: write the BARN worlds' scenario files into DIR.
    WriteBarn { worlds: &'a Path, dir: &'a Path },
    /// `--make DIR`: generate the set from the Moving AI maps into DIR.
    Make { dir: &'a Path, spec: SetSpec },
    /// Run the scenarios of DIR, or the BARN worlds (`barn`) in memory; `dir` is what the
    /// report names.
    Run {
        dir: &'a Path,
        barn: Option<&'a Path>,
        reference: Option<PathBuf>,
    },
}

impl<'a> BenchNavConfig<'a> {
    fn new(args: &'a BenchNavArgs) -> Result<Self> {
        if args.make {
            for (flag, given) in [
                ("--reference-paths", args.reference_paths.is_some()),
                ("--weights", args.weights.is_some()),
                ("--crossing-gate", args.crossing_gate),
                ("--no-crossing-gate", args.no_crossing_gate),
                ("--speed-plan", args.speed_plan),
                ("--exact-movers", args.exact_movers),
                ("--coast", args.coast),
                ("--walker-turn-back", args.walker_turn_back.is_some()),
                ("--hidden-mover-speed", args.hidden_mover_speed.is_some()),
                ("--mover-visibility", args.mover_visibility.is_some()),
                ("--mover-phases", args.phases.given()),
            ] {
                if given {
                    return Err(usage!(
                        "{flag} is for running the set; --make only writes it"
                    ));
                }
            }
            let [lo, hi] = args.mover_speed[..] else {
                return Err(usage!("--mover-speed: expected MIN,MAX"));
            };
            if !(lo.is_finite() && lo > 0.0 && hi >= lo) {
                return Err(usage!("--mover-speed {lo},{hi}: expected 0 < MIN <= MAX"));
            }
            if args.per_cell == 0 {
                return Err(usage!("--per-cell 0: expected at least 1"));
            }
            let Some(dir) = args.dir.as_deref() else {
                return Err(usage!(
                    "--make needs the folder DIR to write the scenario files into"
                ));
            };
            return Ok(match args.barn.as_deref() {
                Some(worlds) => BenchNavConfig::WriteBarn { worlds, dir },
                None => BenchNavConfig::Make {
                    dir,
                    spec: SetSpec {
                        first_seed: args.first_seed,
                        per_cell: args.per_cell,
                        prefix: args.prefix.clone(),
                        movers: Movers {
                            count: args.movers,
                            speed_min: args.mover_speed[0],
                            speed_max: args.mover_speed[1],
                            near_narrow: args.narrow_crossings,
                        },
                    },
                },
            });
        }
        super::check_mover_phases("--mover-phases", &args.phases.list)?;
        if let Some(d) = args.walker_turn_back {
            // The tracker's own rule for the field, named by the flag.
            let tracker = TrackerConfig {
                walker_turn_back: d,
                ..TrackerConfig::default()
            };
            if let Err((_, _, rule)) = tracker.validate() {
                return Err(usage!("--walker-turn-back {d}: {rule} (m)"));
            }
        }
        if let Some(u) = args.hidden_mover_speed {
            // The navigator's own rule for the field, named by the flag.
            let nav = fusionnav::nav::NavigatorConfig {
                hidden_mover_speed: u,
                ..Default::default()
            };
            if let Err(e) = nav.validate() {
                return Err(usage!("--hidden-mover-speed {u}: {}", e.reason));
            }
        }
        let Some(dir) = args.dir.as_deref().or(args.barn.as_deref()) else {
            return Err(usage!("give a folder of scenarios or --barn WORLDS"));
        };
        let reference = args
            .reference_paths
            .clone()
            .or_else(|| args.barn.as_ref().map(|d| d.join("reference_paths.csv")));
        Ok(BenchNavConfig::Run {
            dir,
            barn: args.barn.as_deref(),
            reference,
        })
    }
}

pub fn run(args: &BenchNavArgs, cfg: &RunConfig) -> Result<ExitCode> {
    let (dir, barn_worlds, reference) = match BenchNavConfig::new(args)? {
        BenchNavConfig::WriteBarn { worlds, dir } => {
            let worlds = barn::read_worlds(worlds, args.split)?;
            let files = barn::write_set(&worlds, dir, args.force)?;
            println!("{} scenario(s) written to {}", files.len(), dir.display());
            return Ok(ExitCode::SUCCESS);
        }
        BenchNavConfig::Make { dir, spec } => {
            let pb = super::spinner("generating and checking the scenarios");
            let files = make_set(&args.maps, dir, &spec, args.force)?;
            pb.finish_and_clear();
            println!("{} scenario(s) written to {}", files.len(), dir.display());
            return Ok(ExitCode::SUCCESS);
        }
        BenchNavConfig::Run {
            dir,
            barn,
            reference,
        } => (dir, barn, reference),
    };
    let worlds = barn_worlds
        .map(|worlds| barn::read_worlds(worlds, args.split))
        .transpose()?;
    let scenarios = match &worlds {
        Some(worlds) => worlds
            .iter()
            .map(|w| w.scenario())
            .collect::<Result<Vec<_>, _>>()?,
        None => cfg.load_scenarios(&[dir.to_path_buf()], None)?,
    };
    if scenarios.is_empty() {
        anyhow::bail!("{}: no scenario files (*.toml) to run", dir.display());
    }
    let mut scenarios = scenarios;
    for s in &mut scenarios {
        s.navigator.crossing_gate =
            (s.navigator.crossing_gate || args.crossing_gate) && !args.no_crossing_gate;
        s.navigator.speed_plan |= args.speed_plan;
        s.sim.exact_movers |= args.exact_movers;
        s.navigator.tracker.coast |= args.coast;
        s.sim.mover_visibility = args.mover_visibility.or(s.sim.mover_visibility);
        if let Some(d) = args.walker_turn_back {
            s.navigator.tracker.walker_turn_back = d;
        }
        if let Some(u) = args.hidden_mover_speed {
            s.navigator.hidden_mover_speed = u;
        }
    }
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
    let report = run_benchmark(
        &scenarios,
        &args.profiles,
        &args.phases.list,
        weights,
        lengths.as_ref(),
    )?;
    pb.finish_and_clear();
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
        return Ok(ExitCode::SUCCESS);
    }
    let phased = fusionnav::sim::Scenario::is_phased(&report.phases);
    let phases: Vec<String> = report.phases.iter().map(|t| t.to_string()).collect();
    println!(
        "{} scenario(s) in {}{}; time ratio: median over {} both reached of time / {}'s",
        report.scenarios.len(),
        dir.display(),
        if phased {
            format!(
                ", each at mover phases {} s ({} episodes per row)",
                phases.join(", "),
                report.scenarios.len() * report.phases.len()
            )
        } else {
            String::new()
        },
        if phased { "episodes" } else { "scenarios" },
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
    if phased {
        let mut t = Table::new(&[
            "method",
            "profile",
            &format!("reached at phase {} s", phases.join(" / ")),
            "at some phase (hindsight)",
            "at every phase",
        ]);
        let n = report.scenarios.len();
        for r in &report.rows {
            let per: Vec<String> = r.reached_per_phase.iter().map(|c| c.to_string()).collect();
            t.row(vec![
                r.method.clone(),
                r.profile.to_string(),
                per.join(" / "),
                format!("{}/{n}", r.reached_at_some_phase),
                format!("{}/{n}", r.reached_at_every_phase),
            ]);
        }
        print!("{t}");
    }
    if args.failures {
        for f in &report.failures {
            println!("{f}");
        }
    }
    Ok(ExitCode::SUCCESS)
}
