//! The paper's experiments as library code that returns plain data (the CLI prints it).
//!
//! - [`global`]: the four maps of section 4.1 and the comparison of Tables 3-7 (planning time
//!   mean and sd over interleaved repeated runs, turning angle, turns, length, expanded nodes,
//!   the paired t-test of planning times), plus an ablation of the improved A*'s modules;
//! - [`movingai`]: the same planners over every query of Moving AI scenario files, aggregated
//!   (length relative to optimal, expanded nodes relative to the conventional A*);
//! - [`stats`]: mean, sample sd, median, the paired t-test.
//! - [`fusion`]: the three navigation methods on the same scenarios, Table 9 and the relative
//!   reductions of section 4.3;
//! - [`scenario_gen`]: seeded random scenarios in the paper's style (training and held-out sets).
//!
//! Every result is deterministic except the timing columns.

pub mod assets;
pub mod barn;
pub mod fusion;
pub mod global;
pub mod movingai;
pub mod nav_bench;
pub mod paper;
pub mod scenario_gen;
pub mod stats;

use fusionnav::config::FileError;
use fusionnav::io::FormatError;
use std::path::PathBuf;

/// Why an experiment's inputs could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A file could not be read, or the map list (`paper-maps.toml`) is malformed (the message
    /// names the key and line).
    #[error(transparent)]
    File(#[from] FileError),
    /// A map or scenario file is malformed.
    #[error(transparent)]
    Format(#[from] FormatError),
    /// A start or goal of the manifest is outside its map or blocked.
    #[error("{}: map `{map}`: {what} ({x}, {y}) (paper coordinates, 1-based, y up) is {reason}", .path.display())]
    BadCell {
        /// The manifest file.
        path: PathBuf,
        /// The map's name.
        map: String,
        /// `paper_start` or `paper_goal`.
        what: &'static str,
        /// Paper x.
        x: u32,
        /// Paper y.
        y: u32,
        /// "outside the map" or "an obstacle".
        reason: &'static str,
    },
    /// A map file does not hold the number of obstacle cells its manifest entry states.
    #[error("{}: map `{map}` states {expected} obstacle cells (ratio {ratio}), the file has {got}", .path.display())]
    ObstacleCount {
        /// The map file.
        path: PathBuf,
        /// The map's name.
        map: String,
        /// `obstacle_cells` of the manifest.
        expected: usize,
        /// `obstacle_ratio` of the manifest.
        ratio: f64,
        /// Obstacle cells in the file.
        got: usize,
    },
}
