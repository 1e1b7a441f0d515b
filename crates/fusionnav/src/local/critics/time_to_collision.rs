//! Time-to-collision aware clearance: prefers rollouts that stay clear of the moving obstacles'
//! predicted positions for longer.
//!
//! The rollout generator finds, for each rollout, the first time at which it comes within
//! `collision_radius + clearance_cap` of a moving obstacle's disc at its predicted (constant
//! velocity) position ([`Trajectory::time_to_collision`]). This critic scores `min(ttc,
//! horizon)`: a rollout that never comes close gets the full horizon, one that closes in on a
//! mover within a second gets about a second. Unlike the clearance term, which only sees the
//! closest approach, it tells "close now, moving apart" from "far now, about to meet".

use super::{Critic, CriticKind, CycleContext, Trajectory};

/// Scores a rollout by its predicted time to collision, capped at the horizon (s).
///
/// ```
/// use fusionnav::local::critics::{Critic, TimeToCollisionCritic, Trajectory};
/// use fusionnav::local::{Pose, Twist};
/// let critic = TimeToCollisionCritic::with_horizon(3.0);
/// let t = |ttc| Trajectory { twist: Twist::ZERO, end: Pose::new(0.0, 0.0, 0.0), clearance: 1.0, time_to_collision: ttc };
/// assert_eq!(critic.score(&t(f64::INFINITY)), 3.0);
/// assert_eq!(critic.score(&t(1.2)), 1.2);
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct TimeToCollisionCritic {
    horizon: f64,
}

impl TimeToCollisionCritic {
    /// The critic for a rollout horizon of `horizon` seconds (set by `prepare` each cycle).
    pub fn with_horizon(horizon: f64) -> Self {
        Self { horizon }
    }
}

impl Critic for TimeToCollisionCritic {
    fn kind(&self) -> CriticKind {
        CriticKind::TimeToCollision
    }

    fn prepare(&mut self, cycle: &CycleContext) {
        self.horizon = cycle.horizon;
    }

    fn score(&self, t: &Trajectory) -> f64 {
        t.time_to_collision.clamp(0.0, self.horizon)
    }

    fn clone_box(&self) -> Box<dyn Critic> {
        Box::new(*self)
    }
}
