//! `head(v, omega)` of eq. 11: how well the rollout's final heading points at the sub-goal.

use super::{Critic, CriticKind, CycleContext, Trajectory};
use crate::local::kinematics::{normalize_angle, Pose};
use std::f64::consts::PI;

/// Scores a rollout by [`heading_score`] of its end pose for the cycle's sub-goal.
#[derive(Clone, Copy, Debug, Default)]
pub struct HeadingCritic {
    goal: (f64, f64),
}

/// Raw heading score of a rollout ending at `end` for the goal (`gx`, `gy`), in degrees:
/// `180 - |wrap(atan2(gy - y, gx - x) - theta)|`; 180 when the end is on the goal.
///
/// ```
/// use fusionnav::local::{critics::heading_score, Pose};
/// assert_eq!(heading_score(Pose::new(0.0, 0.0, 0.0), (5.0, 0.0)), 180.0);
/// assert!(heading_score(Pose::new(0.0, 0.0, 0.0), (-5.0, 0.0)).abs() < 1e-9);
/// ```
#[inline]
pub fn heading_score(end: Pose, goal: (f64, f64)) -> f64 {
    let (dx, dy) = (goal.0 - end.x, goal.1 - end.y);
    if dx == 0.0 && dy == 0.0 {
        return 180.0;
    }
    let diff = normalize_angle(dy.atan2(dx) - end.theta).abs();
    (180.0 - diff * (180.0 / PI)).max(0.0)
}

impl Critic for HeadingCritic {
    fn kind(&self) -> CriticKind {
        CriticKind::Heading
    }

    fn prepare(&mut self, cycle: &CycleContext) {
        self.goal = cycle.goal;
    }

    fn score(&self, t: &Trajectory) -> f64 {
        heading_score(t.end, self.goal)
    }

    fn clone_box(&self) -> Box<dyn Critic> {
        Box::new(*self)
    }
}
