//! When a diagonal step between two free cells is allowed.

use serde::{Deserialize, Serialize};

/// The rule for diagonal moves. A diagonal step from `a` to `b` passes the corner shared by the
/// two cardinal neighbours `a + (dx, 0)` and `a + (0, dy)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DiagonalRule {
    /// Both cardinal neighbours must be free: the Moving AI benchmark rule, and safe for a robot.
    #[default]
    NoCornerCutting,
    /// At least one cardinal neighbour must be free: the path may touch an obstacle corner but
    /// never squeezes between two diagonal obstacle cells.
    OneFree,
    /// Any diagonal step between free cells, even between two diagonal obstacle cells (the
    /// paper's conventional A*, which touches obstacle corners: its Figure 7).
    Any,
}

impl DiagonalRule {
    /// Names as the CLI and config files spell them.
    pub const NAMES: [&'static str; 3] = ["no-corner-cutting", "one-free", "any"];

    /// Whether a diagonal step is allowed given whether its two cardinal side cells are free.
    #[inline]
    pub const fn allows(self, side_a_free: bool, side_b_free: bool) -> bool {
        match self {
            DiagonalRule::NoCornerCutting => side_a_free && side_b_free,
            DiagonalRule::OneFree => side_a_free || side_b_free,
            DiagonalRule::Any => true,
        }
    }

    /// The name as the CLI spells it.
    pub const fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

impl std::str::FromStr for DiagonalRule {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "no-corner-cutting" => Ok(Self::NoCornerCutting),
            "one-free" => Ok(Self::OneFree),
            "any" => Ok(Self::Any),
            _ => Err(format!(
                "unknown diagonal rule `{s}` (expected one of: {})",
                Self::NAMES.join(", ")
            )),
        }
    }
}
