//! Sweeps split over machines: `--shard K/N` runs the K-th of N deterministic slices of a
//! command's work list and prints a shard file (JSON); `fusionnav merge FILES...` checks that
//! the files are the N shards of one run and prints the report a single run prints.
//!
//! A work list (the queries of a scenario file, the episodes of a comparison) has `len` items in
//! a fixed order; shard K of N takes items `[(K-1) len / N, K len / N)`, so the N slices cover it
//! exactly once, and the merged items are the single run's items in the same order. No
//! scheduler here: a Slurm job array or a Kubernetes Indexed Job runs the N shards
//! (`deploy/`, README).

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// `K/N`: the K-th (1-based) of N slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// K, `1..=count`.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("--shard `{s}`: expected K/N with 1 <= K <= N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl Shard {
    /// The items of a list of `len` this shard runs.
    pub fn range(&self, len: usize) -> Range<usize> {
        (self.index - 1) * len / self.count..self.index * len / self.count
    }
}

/// What a shard file holds.
#[derive(Serialize, Deserialize, Debug)]
pub struct ShardFile {
    /// The command (`scen`, `compare`).
    pub fusionnav_shard: String,
    /// `[K, N]`.
    pub shard: [usize; 2],
    /// Items in the whole work list.
    pub total: usize,
    /// What was run (files, planner, seeds, ...): equal in every shard of one run.
    pub inputs: serde_json::Value,
    /// This shard's items, in work-list order.
    pub items: Vec<serde_json::Value>,
}

/// Prints the shard file of `items`, the slice `shard` of a run of `kind` over `total` items.
pub fn print_shard<T: Serialize>(
    kind: &str,
    shard: Shard,
    total: usize,
    inputs: &impl Serialize,
    items: &[T],
) -> Result<()> {
    let file = ShardFile {
        fusionnav_shard: kind.into(),
        shard: [shard.index, shard.count],
        total,
        inputs: serde_json::to_value(inputs)?,
        items: items
            .iter()
            .map(serde_json::to_value)
            .collect::<Result<_, _>>()?,
    };
    println!("{}", serde_json::to_string(&file)?);
    Ok(())
}

/// Reads shard files and checks that they are every shard of one run, exactly once: returns
/// the command, its inputs and all items in work-list order.
pub fn read_shards(
    files: &[PathBuf],
) -> Result<(String, serde_json::Value, Vec<serde_json::Value>)> {
    let mut shards: Vec<(PathBuf, ShardFile)> = Vec::with_capacity(files.len());
    for f in files {
        shards.push((f.clone(), read_one(f)?));
    }
    let Some((first_path, first)) = shards.first() else {
        bail!("merge needs at least one shard file");
    };
    let (kind, count, total) = (first.fusionnav_shard.clone(), first.shard[1], first.total);
    for (path, s) in &shards {
        let what = if s.fusionnav_shard != kind {
            Some(format!(
                "is a `{}` shard, {} a `{kind}` one",
                s.fusionnav_shard,
                first_path.display()
            ))
        } else if s.shard[1] != count || s.total != total {
            Some(format!(
                "is shard {}/{} of {} items, {} is of {count} shards of {total}",
                s.shard[0],
                s.shard[1],
                s.total,
                first_path.display()
            ))
        } else if s.inputs != first.inputs {
            Some(format!(
                "was run on other inputs than {}",
                first_path.display()
            ))
        } else {
            None
        };
        if let Some(w) = what {
            bail!("{}: {w}", path.display());
        }
    }
    let inputs = first.inputs.clone();
    shards.sort_by_key(|(_, s)| s.shard[0]);
    let indices: Vec<usize> = shards.iter().map(|(_, s)| s.shard[0]).collect();
    if indices != (1..=count).collect::<Vec<_>>() {
        bail!("merge needs shards 1 to {count} once each; got {indices:?}");
    }
    let items: Vec<serde_json::Value> = shards.into_iter().flat_map(|(_, s)| s.items).collect();
    if items.len() != total {
        bail!("the shards hold {} items, the run has {total}", items.len());
    }
    Ok((kind, inputs, items))
}

fn read_one(path: &Path) -> Result<ShardFile> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let file: ShardFile = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a fusionnav shard file", path.display()))?;
    let [k, n] = file.shard;
    if k == 0 || k > n {
        bail!("{}: shard {k}/{n} is not a valid K/N", path.display());
    }
    Ok(file)
}

/// The typed items of a merged run.
pub fn typed<T: serde::de::DeserializeOwned>(items: Vec<serde_json::Value>) -> Result<Vec<T>> {
    items
        .into_iter()
        .enumerate()
        .map(|(i, v)| serde_json::from_value(v).with_context(|| format!("item {i} of the shards")))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slices_cover_the_list_once() {
        for len in [0, 1, 2, 7, 100] {
            for n in 1..=9 {
                let mut all = Vec::new();
                for k in 1..=n {
                    all.extend(Shard { index: k, count: n }.range(len));
                }
                assert_eq!(all, (0..len).collect::<Vec<_>>(), "{len} items, {n} shards");
            }
        }
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(bad.parse::<Shard>().unwrap_err().contains("K/N"), "{bad}");
        }
    }
}
