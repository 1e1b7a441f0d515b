//! Behaviour profiles: the paper's navigator, reproduced as published, or the robust one users get.
//!
//! A profile is one switch over many settings. [`Profile::Paper`] keeps every behaviour and value
//! the paper describes (Table 8's physics, sub-goal switching inside `d_th` only, obstacles taken
//! as standing still over the DWA's horizon, no recovery, defaults in the paper's 1 m-cell units),
//! so the paper's experiments stay reproducible. [`Profile::Robust`], the default, is what a robot
//! on a user's own map gets: defaults derived from the robot and the map, and the navigation
//! behaviours that keep it moving. Scenario files choose with the top-level key
//! `profile = "paper" | "robust"`; the CLI's `--profile` overrides the file.
//!
//! ```
//! use fusionnav::nav::Profile;
//! assert_eq!(Profile::default(), Profile::Robust);
//! assert_eq!("paper".parse::<Profile>(), Ok(Profile::Paper));
//! assert_eq!(Profile::Paper.to_string(), "paper");
//! assert!("nav2".parse::<Profile>().unwrap_err().contains("paper, robust"));
//! ```

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Which behaviour set a run uses (see the [module docs](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Profile {
    /// The paper's navigator and its 1 m-cell values, for reproducing its experiments.
    Paper,
    /// Defaults derived from the robot and the map, with the robust navigation behaviours.
    #[default]
    Robust,
}

impl Profile {
    /// Every profile, in the order the docs list them.
    pub const ALL: [Profile; 2] = [Profile::Paper, Profile::Robust];

    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Paper => "paper",
            Profile::Robust => "robust",
        }
    }
}

impl fmt::Display for Profile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Profile {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Profile::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| format!("unknown profile `{s}`: expected one of paper, robust"))
    }
}
