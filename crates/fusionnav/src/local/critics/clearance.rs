//! `dist(v, omega)` of eq. 11: the rollout's clearance margin.

use super::{Critic, CriticKind, CycleContext, Trajectory};

/// Scores a rollout by [`clearance_score`] of its minimum clearance.
#[derive(Clone, Copy, Debug, Default)]
pub struct ClearanceCritic {
    radius: f64,
    cap: f64,
}

/// Raw clearance score (m): the margin `clearance - collision_radius`, clamped into `[0, cap]`.
///
/// ```
/// use fusionnav::local::critics::clearance_score;
/// assert_eq!(clearance_score(1.0, 0.65, 1.3), 0.35);
/// assert_eq!(clearance_score(f64::INFINITY, 0.65, 1.3), 1.3);
/// ```
#[inline]
pub fn clearance_score(clearance: f64, collision_radius: f64, cap: f64) -> f64 {
    (clearance - collision_radius).clamp(0.0, cap)
}

impl Critic for ClearanceCritic {
    fn kind(&self) -> CriticKind {
        CriticKind::Clearance
    }

    fn prepare(&mut self, cycle: &CycleContext) {
        self.radius = cycle.collision_radius;
        self.cap = cycle.clearance_cap;
    }

    fn score(&self, t: &Trajectory) -> f64 {
        clearance_score(t.clearance, self.radius, self.cap)
    }

    fn clone_box(&self) -> Box<dyn Critic> {
        Box::new(*self)
    }
}
