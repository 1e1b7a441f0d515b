//! `fusionnav generate`: random scenarios in the paper's style, for tuning and held-out tests.

use crate::args::GenerateArgs;
use anyhow::{bail, Context, Result};
use fusionnav::experiment::scenario_gen::{write_set, GenConfig};
use std::process::ExitCode;

/// Parses `N`, `A..B` (inclusive) or `A,B,C`.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>> {
    let num = |s: &str| -> Result<u64> {
        s.trim()
            .parse()
            .with_context(|| format!("--seeds `{text}`: `{s}` is not a seed"))
    };
    let seeds: Vec<u64> = if let Some((a, b)) = text.split_once("..") {
        let (a, b) = (num(a)?, num(b)?);
        if a > b || b - a >= 10_000 {
            bail!("--seeds `{text}`: expected A..B with A <= B and at most 10000 seeds");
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
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let files = write_set(&args.out, &args.prefix, &config, &seeds, args.force)
        .map_err(|e| anyhow::anyhow!("{e}; --force overwrites"))?;
    for f in files {
        println!("{}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}
