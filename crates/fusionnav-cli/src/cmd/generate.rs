//! `fusionnav generate`: random scenarios in the paper's style, for tuning and held-out tests.

use crate::args::GenerateArgs;
use crate::outputs::Outputs;
use crate::usage;
use anyhow::{Context, Result};
use fusionnav_experiments::scenario_gen::{check_prefix, generate, GenConfig};
use std::process::ExitCode;

/// Parses `N`, `A..B` (inclusive) or `A,B,C`.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>> {
    let num = |s: &str| -> Result<u64> {
        s.trim()
            .parse()
            .map_err(|_| usage!("--seeds `{text}`: `{s}` is not a seed"))
    };
    let seeds: Vec<u64> = if let Some((a, b)) = text.split_once("..") {
        let (a, b) = (num(a)?, num(b)?);
        if a > b || b - a >= 10_000 {
            return Err(usage!(
                "--seeds `{text}`: expected A..B with A <= B and at most 10000 seeds"
            ));
        }
        (a..=b).collect()
    } else {
        text.split(',').map(num).collect::<Result<_>>()?
    };
    Ok(seeds)
}

pub fn run(args: &GenerateArgs) -> Result<ExitCode> {
    let seeds = parse_seeds(&args.seeds)?;
    let mut config = GenConfig::default();
    if let Some(d) = args.density {
        config.obstacle_density = d;
    }
    config.validate().map_err(|e| usage!("--density: {e}"))?;
    check_prefix(&args.prefix).map_err(|e| usage!("--prefix: {e}"))?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let mut outs = Outputs::new(args.force);
    let mut planned = Vec::new();
    for &seed in &seeds {
        let name = format!("{}-{seed:03}", args.prefix);
        let map = args.out.join(format!("{name}.txt"));
        let toml = args.out.join(format!("{name}.toml"));
        let m = outs.declare("--out", Some(&map), &["txt"])?;
        let t = outs.declare("--out", Some(&toml), &["toml"])?;
        planned.push((seed, m, t, toml));
    }
    for (seed, m, t, _) in &planned {
        let g = generate(&config, *seed, &args.prefix)?;
        outs.put(m.as_ref(), &g.map_text)?;
        outs.put(t.as_ref(), &g.scenario_toml)?;
    }
    outs.commit()?;
    for (.., toml) in planned {
        println!("{}", toml.display());
    }
    Ok(ExitCode::SUCCESS)
}
