//! The DWA's scoring terms ("critics", after Nav2's DWB controller): an ordered list, one file
//! each, one weight each, and the reasons a rollout can be illegal.
//!
//! Each cycle the planner calls every critic's [`Critic::prepare`] once (with the robot's state,
//! the sub-goal and what the robot knows), then [`Critic::score`] on every admissible rollout.
//! A score is raw and non-negative, **higher is better**. The planner then applies eq. 11 in
//! [`evaluate`](super::dwa::evaluate): each critic's raw scores are divided by their sum over the
//! cycle's admissible rollouts (the classic DWA normalisation, as in the MATLAB DWA code this
//! paper family uses), weighted and added. The weights are one vector aligned with
//! [`CriticKind::ALL`]: exactly the GA's genome ([`DwaWeights::to_critic_vector`](super::DwaWeights::to_critic_vector)).
//!
//! | # | critic | file | raw score |
//! |---|---|---|---|
//! | 0 | [`CriticKind::Velocity`] | `velocity.rs` | `vel` of eq. 11 |
//! | 1 | [`CriticKind::Heading`] | `heading.rs` | `head` of eq. 11 |
//! | 2 | [`CriticKind::Clearance`] | `clearance.rs` | `dist` of eq. 11 |
//! | 3 | [`CriticKind::Path`] | `path.rs` | M-A*-DWA's global-path term |
//! | 4 | [`CriticKind::TimeToCollision`] | `time_to_collision.rs` | time before a predicted mover comes close |
//!
//! A critic whose weight is 0 is not run; its raw score reads 0. Adding a critic is one file, one
//! entry in [`CriticKind`] and [`standard_critics`], and one weight.

mod clearance;
mod heading;
mod path;
mod time_to_collision;
mod velocity;

pub use clearance::{clearance_score, ClearanceCritic};
pub use heading::{heading_score, HeadingCritic};
pub use path::{distance_to_polyline, path_score, PathCritic};
pub use time_to_collision::TimeToCollisionCritic;
pub use velocity::{velocity_score, VelocityCritic};

use super::kinematics::{Pose, RobotState, Twist};
use super::view::LocalView;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Number of critics in the list.
pub const CRITIC_COUNT: usize = 5;

/// The critics, in their fixed order (the order of the weight vector).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CriticKind {
    /// `vel(v, omega)` of eq. 11 ([`VelocityCritic`]).
    Velocity,
    /// `head(v, omega)` of eq. 11 ([`HeadingCritic`]).
    Heading,
    /// `dist(v, omega)` of eq. 11 ([`ClearanceCritic`]).
    Clearance,
    /// Global-path guidance, the M-A*-DWA term ([`PathCritic`]).
    Path,
    /// Time before a moving obstacle, predicted at constant velocity, comes close to the rollout
    /// ([`TimeToCollisionCritic`]).
    TimeToCollision,
}

impl CriticKind {
    /// All critics in their fixed order.
    pub const ALL: [CriticKind; CRITIC_COUNT] = [
        CriticKind::Velocity,
        CriticKind::Heading,
        CriticKind::Clearance,
        CriticKind::Path,
        CriticKind::TimeToCollision,
    ];

    /// Name as used in files and reports.
    ///
    /// ```
    /// use fusionnav::local::CriticKind;
    /// assert_eq!(CriticKind::Heading.name(), "heading");
    /// assert_eq!(CriticKind::TimeToCollision.index(), 4);
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            CriticKind::Velocity => "velocity",
            CriticKind::Heading => "heading",
            CriticKind::Clearance => "clearance",
            CriticKind::Path => "path",
            CriticKind::TimeToCollision => "time_to_collision",
        }
    }

    /// Position in [`CriticKind::ALL`] (and in every score or weight vector).
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What a critic may look at once per cycle.
#[derive(Clone, Copy, Debug)]
pub struct CycleContext<'a> {
    /// The robot's state at the start of the cycle.
    pub state: RobotState,
    /// The sub-goal (world metres).
    pub goal: (f64, f64),
    /// What the robot knows.
    pub view: &'a LocalView<'a>,
    /// `collision_radius` of the DWA settings, m.
    pub collision_radius: f64,
    /// `clearance_cap` of the DWA settings, m.
    pub clearance_cap: f64,
    /// The rollouts' horizon, s.
    pub horizon: f64,
}

/// One admissible rollout, as the critics score it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory {
    /// The sampled velocity pair, held over the horizon.
    pub twist: Twist,
    /// Last pose of the rollout.
    pub end: Pose,
    /// Minimum clearance (m) over the rollout's poses: to known static obstacles, and to the
    /// moving ones (at their predicted positions when prediction is on).
    pub clearance: f64,
    /// Time (s) at which the rollout first comes within `collision_radius + clearance_cap` of a
    /// moving obstacle's predicted disc; `f64::INFINITY` if it never does (or nothing moves).
    pub time_to_collision: f64,
}

/// A scoring term of the DWA (Nav2 DWB's `TrajectoryCritic`).
pub trait Critic: fmt::Debug + Send + Sync {
    /// Which critic this is (its place in the list and its weight).
    fn kind(&self) -> CriticKind;

    /// Called once per cycle before any [`score`](Critic::score).
    fn prepare(&mut self, _cycle: &CycleContext) {}

    /// Raw score of one admissible rollout: finite, non-negative, higher is better.
    fn score(&self, trajectory: &Trajectory) -> f64;

    /// A boxed copy (critics are kept as `Box<dyn Critic>`).
    fn clone_box(&self) -> Box<dyn Critic>;
}

impl Clone for Box<dyn Critic> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// The standard critic list, in the order of [`CriticKind::ALL`].
///
/// ```
/// use fusionnav::local::critics::standard_critics;
/// use fusionnav::local::CriticKind;
/// let kinds: Vec<CriticKind> = standard_critics().iter().map(|c| c.kind()).collect();
/// assert_eq!(kinds, CriticKind::ALL);
/// ```
pub fn standard_critics() -> Vec<Box<dyn Critic>> {
    vec![
        Box::new(VelocityCritic),
        Box::new(HeadingCritic::default()),
        Box::new(ClearanceCritic::default()),
        Box::new(PathCritic::default()),
        Box::new(TimeToCollisionCritic::default()),
    ]
}

/// One value per critic, in the order of [`CriticKind::ALL`] (raw scores, normalised scores,
/// sums or weights).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct CriticScores(pub [f64; CRITIC_COUNT]);

impl CriticScores {
    /// The value of one critic.
    ///
    /// ```
    /// use fusionnav::local::{CriticKind, CriticScores};
    /// let s = CriticScores([1.0, 2.0, 3.0, 4.0, 5.0]);
    /// assert_eq!(s.get(CriticKind::Clearance), 3.0);
    /// ```
    pub fn get(&self, critic: CriticKind) -> f64 {
        self.0[critic.index()]
    }

    /// The values in the order of [`CriticKind::ALL`].
    pub fn as_array(&self) -> [f64; CRITIC_COUNT] {
        self.0
    }

    /// Component-wise sum.
    pub fn add(&mut self, other: &CriticScores) {
        for (a, b) in self.0.iter_mut().zip(other.0) {
            *a += b;
        }
    }

    /// Each component divided by the matching component of `sums` (0 where the sum is not
    /// positive): the classic DWA normalisation.
    ///
    /// ```
    /// use fusionnav::local::CriticScores;
    /// let raw = CriticScores([1.0, 90.0, 0.0, 0.0, 0.0]);
    /// let sums = CriticScores([4.0, 180.0, 0.0, 0.0, 0.0]);
    /// assert_eq!(raw.normalised_by(&sums).0, [0.25, 0.5, 0.0, 0.0, 0.0]);
    /// ```
    pub fn normalised_by(&self, sums: &CriticScores) -> CriticScores {
        let div = |a: f64, s: f64| if s > 0.0 && s.is_finite() { a / s } else { 0.0 };
        let mut out = [0.0; CRITIC_COUNT];
        for (i, o) in out.iter_mut().enumerate() {
            *o = div(self.0[i], sums.0[i]);
        }
        CriticScores(out)
    }
}

/// Why a sampled velocity pair was not admissible.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IllegalReason {
    /// The rollout comes closer than the collision radius to a known static obstacle (distance
    /// field).
    Obstacle,
    /// The rollout comes closer than the collision radius to a moving obstacle's circle (at its
    /// predicted position when prediction is on).
    DynamicObstacle,
    /// The rollout leaves the known map.
    OffMap,
    /// The rollout is collision-free over the horizon but violates V_a (eq. 9): the robot could
    /// not stop within the free distance known along it.
    CannotStop,
}

/// Illegal samples of one cycle, counted per reason (Nav2 DWB's per-critic rejection counts).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct IllegalCounts {
    /// [`IllegalReason::Obstacle`].
    pub obstacle: usize,
    /// [`IllegalReason::DynamicObstacle`].
    pub dynamic_obstacle: usize,
    /// [`IllegalReason::OffMap`].
    pub off_map: usize,
    /// [`IllegalReason::CannotStop`].
    pub cannot_stop: usize,
}

impl IllegalCounts {
    /// Adds one sample rejected for `reason`.
    pub fn count(&mut self, reason: IllegalReason) {
        match reason {
            IllegalReason::Obstacle => self.obstacle += 1,
            IllegalReason::DynamicObstacle => self.dynamic_obstacle += 1,
            IllegalReason::OffMap => self.off_map += 1,
            IllegalReason::CannotStop => self.cannot_stop += 1,
        }
    }

    /// All rejected samples.
    ///
    /// ```
    /// use fusionnav::local::{IllegalCounts, IllegalReason};
    /// let mut c = IllegalCounts::default();
    /// c.count(IllegalReason::Obstacle);
    /// c.count(IllegalReason::CannotStop);
    /// assert_eq!(c.total(), 2);
    /// ```
    pub fn total(&self) -> usize {
        self.obstacle + self.dynamic_obstacle + self.off_map + self.cannot_stop
    }

    /// The reason most samples were rejected for, if any were.
    pub fn dominant(&self) -> Option<IllegalReason> {
        [
            (self.obstacle, IllegalReason::Obstacle),
            (self.dynamic_obstacle, IllegalReason::DynamicObstacle),
            (self.off_map, IllegalReason::OffMap),
            (self.cannot_stop, IllegalReason::CannotStop),
        ]
        .into_iter()
        .filter(|&(n, _)| n > 0)
        .max_by_key(|&(n, _)| n)
        .map(|(_, r)| r)
    }
}
