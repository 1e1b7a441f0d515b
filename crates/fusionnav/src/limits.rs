//! Budgets: the documented limits on how much memory and work one input may ask for.
//!
//! A hostile or careless input (a 20000 x 20000 image, `/dev/zero` read as a map, a GA of a
//! billion individuals, a DWA sampled at 1e-9 m/s) must be refused before it exhausts memory or
//! runs without end. Each limit has a default large enough for any real use and a command-line
//! flag to raise it; a refusal is a [`LimitError`] naming the limit, the value asked for and the
//! flag.
//!
//! | limit | default | flag | what it bounds |
//! |---|---|---|---|
//! | [`Budget::max_cells`] | 2^28 (268 M cells, e.g. 16384 x 16384) | `--max-cells` | cells of a map (checked from the header, before the grid is allocated) |
//! | [`Budget::max_input_bytes`] | 2^30 (1 GiB) | `--max-input-bytes` | bytes read from one input file |
//! | [`Budget::max_ga_evaluations`] | 10^6 | `--max-ga-evaluations` | GA population x generations |
//! | [`Budget::max_rollout_steps`] | 10^6 | `--max-rollout-steps` | DWA samples x rollout steps per control cycle |
//! | [`Budget::max_sim_steps`] | 10^6 | `--max-sim-steps` | control cycles of one episode (`time_limit / control_period`) |
//!
//! Map YAML files may not use anchors or aliases at all (a map YAML never needs them, and alias
//! expansion is the "billion laughs" memory bomb), and may nest at most [`MAX_YAML_DEPTH`] levels.
//!
//! ```
//! use fusionnav::limits::Budget;
//! let b = Budget::default();
//! assert!(b.check_cells(16384, 16384).is_ok());
//! let err = b.check_cells(20000, 20000).unwrap_err().to_string();
//! assert!(err.contains("--max-cells") && err.contains("400000000"));
//! ```

use crate::local::DwaConfig;
use std::io::Read;
use std::path::Path;

/// Deepest nesting of lists and mappings accepted in a map YAML.
pub const MAX_YAML_DEPTH: usize = 32;

/// The limits; `Default` is the documented defaults (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Most cells of one map. Default 2^28.
    pub max_cells: u64,
    /// Most bytes read from one input file. Default 2^30.
    pub max_input_bytes: u64,
    /// Most GA evaluations (population x generations). Default 10^6.
    pub max_ga_evaluations: u64,
    /// Most rollout steps (samples x steps per rollout) in one DWA control cycle. Default 10^6.
    pub max_rollout_steps: u64,
    /// Most control cycles of one simulated episode. Default 10^6.
    pub max_sim_steps: u64,
}

impl Default for Budget {
    fn default() -> Self {
        Self {
            max_cells: 1 << 28,
            max_input_bytes: 1 << 30,
            max_ga_evaluations: 1_000_000,
            max_rollout_steps: 1_000_000,
            max_sim_steps: 1_000_000,
        }
    }
}

/// A request over one of the [`Budget`]'s limits.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{what} is {asked}, over the limit of {limit} {unit}; raise it with {flag} N if this is intended")]
pub struct LimitError {
    /// What was asked for, e.g. "the map's size 20000 x 20000".
    pub what: String,
    /// The amount asked for (`inf` when it does not fit a number).
    pub asked: String,
    /// The limit.
    pub limit: u64,
    /// Unit of the limit, e.g. "cells".
    pub unit: &'static str,
    /// The command-line flag that raises it.
    pub flag: &'static str,
}

fn over(
    what: String,
    asked: f64,
    limit: u64,
    unit: &'static str,
    flag: &'static str,
) -> LimitError {
    LimitError {
        what,
        asked: if asked.is_finite() && asked < 1e18 {
            format!("{}", asked.ceil() as u64)
        } else {
            format!("{asked:e}")
        },
        limit,
        unit,
        flag,
    }
}

impl Budget {
    /// Refuses a map of more than [`max_cells`](Self::max_cells) cells.
    pub fn check_cells(&self, width: u64, height: u64) -> Result<(), LimitError> {
        let cells = width.saturating_mul(height);
        if cells > self.max_cells {
            return Err(over(
                format!("the map's size {width} x {height}"),
                cells as f64,
                self.max_cells,
                "cells",
                "--max-cells",
            ));
        }
        Ok(())
    }

    /// Refuses a GA of more than [`max_ga_evaluations`](Self::max_ga_evaluations) evaluations.
    ///
    /// ```
    /// use fusionnav::limits::Budget;
    /// assert!(Budget::default().check_ga(20, 30).is_ok());
    /// assert!(Budget::default().check_ga(1_000_000_000, 30).is_err());
    /// ```
    pub fn check_ga(&self, population: usize, generations: usize) -> Result<(), LimitError> {
        let n = (population as u64).saturating_mul(generations as u64);
        if n > self.max_ga_evaluations {
            return Err(over(
                format!("the GA's population x generations ({population} x {generations})"),
                n as f64,
                self.max_ga_evaluations,
                "evaluations",
                "--max-ga-evaluations",
            ));
        }
        Ok(())
    }

    /// Refuses DWA settings whose control cycle could roll out more than
    /// [`max_rollout_steps`](Self::max_rollout_steps) steps, and episodes of more than
    /// [`max_sim_steps`](Self::max_sim_steps) control cycles.
    ///
    /// ```
    /// use fusionnav::limits::Budget;
    /// use fusionnav::local::DwaConfig;
    /// let b = Budget::default();
    /// assert!(b.check_dwa(&DwaConfig::default(), 600.0).is_ok());
    /// let fine = DwaConfig { speed_resolution: 1e-9, yaw_rate_resolution_deg: 1e-9,
    ///     max_speed_samples: 10_000, max_yaw_rate_samples: 10_000, ..DwaConfig::default() };
    /// assert!(b.check_dwa(&fine, 600.0).unwrap_err().to_string().contains("--max-rollout-steps"));
    /// assert!(b.check_dwa(&DwaConfig::default(), 1e20).unwrap_err().to_string().contains("--max-sim-steps"));
    /// ```
    pub fn check_dwa(&self, dwa: &DwaConfig, time_limit: f64) -> Result<(), LimitError> {
        let per_cycle = dwa_samples_bound(dwa) * (dwa.predict_time / dwa.rollout_dt).ceil();
        if per_cycle.is_nan() || per_cycle > self.max_rollout_steps as f64 {
            return Err(over(
                "a DWA control cycle's samples x rollout steps".into(),
                per_cycle,
                self.max_rollout_steps,
                "rollout steps per cycle",
                "--max-rollout-steps",
            ));
        }
        let cycles = (time_limit / dwa.control_period).ceil();
        if cycles.is_nan() || cycles > self.max_sim_steps as f64 {
            return Err(over(
                format!(
                    "an episode's time_limit / control_period ({time_limit:?} s / {:?} s)",
                    dwa.control_period
                ),
                cycles,
                self.max_sim_steps,
                "control cycles",
                "--max-sim-steps",
            ));
        }
        Ok(())
    }

    /// Reads a whole file, refusing one of more than [`max_input_bytes`](Self::max_input_bytes)
    /// bytes without reading past the limit (so `/dev/zero` or a FIFO cannot exhaust memory).
    pub fn read_file(&self, path: &Path) -> Result<Vec<u8>, ReadError> {
        let file = std::fs::File::open(path).map_err(ReadError::Io)?;
        let hint = file.metadata().map(|m| m.len()).unwrap_or(0);
        if hint > self.max_input_bytes {
            return Err(self.too_big(hint as f64));
        }
        let mut bytes = Vec::with_capacity(hint as usize);
        file.take(self.max_input_bytes.saturating_add(1))
            .read_to_end(&mut bytes)
            .map_err(ReadError::Io)?;
        if bytes.len() as u64 > self.max_input_bytes {
            return Err(self.too_big(f64::INFINITY));
        }
        Ok(bytes)
    }

    fn too_big(&self, size: f64) -> ReadError {
        let mut e = over(
            "the file's size".into(),
            size,
            self.max_input_bytes,
            "bytes",
            "--max-input-bytes",
        );
        if size.is_infinite() {
            e.asked = format!("more than {}", self.max_input_bytes);
        }
        ReadError::Limit(e)
    }
}

/// Why [`Budget::read_file`] failed.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// What the operating system said.
    #[error(transparent)]
    Io(std::io::Error),
    /// The file is larger than the limit.
    #[error(transparent)]
    Limit(LimitError),
}

/// An upper bound on the samples of one DWA cycle: per axis, the dynamic window's width over
/// the resolution plus the two ends and the current velocity, capped by the configured maximum.
fn dwa_samples_bound(c: &DwaConfig) -> f64 {
    let axis = |range: f64, accel: f64, res: f64, max_n: usize| {
        let width = (2.0 * accel * c.control_period).min(range);
        ((width / res).floor() + 3.0).min(max_n as f64 + 1.0)
    };
    axis(
        c.max_speed - c.min_speed,
        c.max_accel,
        c.speed_resolution,
        c.max_speed_samples,
    ) * axis(
        2.0 * c.max_yaw_rate_deg,
        c.max_yaw_accel_deg,
        c.yaw_rate_resolution_deg,
        c.max_yaw_rate_samples,
    )
}
