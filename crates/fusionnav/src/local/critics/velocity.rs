//! `vel(v, omega)` of eq. 11: the forward speed of the sample.

use super::{Critic, CriticKind, Trajectory};

/// Scores a rollout by its forward speed, [`velocity_score`].
#[derive(Clone, Copy, Debug, Default)]
pub struct VelocityCritic;

/// Raw velocity score of linear velocity `v` (m/s): `max(v, 0)`; reversing earns nothing.
///
/// ```
/// assert_eq!(fusionnav::local::critics::velocity_score(-0.2), 0.0);
/// assert_eq!(fusionnav::local::critics::velocity_score(1.5), 1.5);
/// ```
#[inline]
pub fn velocity_score(v: f64) -> f64 {
    v.max(0.0)
}

impl Critic for VelocityCritic {
    fn kind(&self) -> CriticKind {
        CriticKind::Velocity
    }

    fn score(&self, t: &Trajectory) -> f64 {
        velocity_score(t.twist.v)
    }

    fn clone_box(&self) -> Box<dyn Critic> {
        Box::new(*self)
    }
}
