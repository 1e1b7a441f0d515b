//! The unicycle (differential-drive) model of the paper's eq. 4-6: pose, twist and one time step.
//!
//! SI units throughout: metres, seconds, radians (counter-clockwise from the world +x axis).

/// The one angle wrap, in [`geom`](crate::geom).
pub use crate::geom::normalize_angle;
use serde::{Deserialize, Serialize};

/// A robot pose in the world frame.
///
/// ```
/// use fusionnav::local::Pose;
/// let p = Pose::new(1.0, 2.0, 0.5);
/// assert_eq!(p.distance_to(4.0, 6.0), 5.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// World x, metres.
    pub x: f64,
    /// World y, metres.
    pub y: f64,
    /// Heading, radians counter-clockwise from the world +x axis.
    pub theta: f64,
}

impl Pose {
    /// The pose at (`x`, `y`) metres with heading `theta` radians.
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// Euclidean distance in metres from this pose's position to the point (`x`, `y`).
    pub fn distance_to(&self, x: f64, y: f64) -> f64 {
        (self.x - x).hypot(self.y - y)
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

/// A velocity command or state of a unicycle: the paper's velocity pair (v, omega).
///
/// ```
/// use fusionnav::local::Twist;
/// assert_eq!(Twist::ZERO, Twist::new(0.0, 0.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Twist {
    /// Linear velocity along the heading, m/s (negative = reversing).
    pub v: f64,
    /// Angular velocity, rad/s counter-clockwise.
    pub omega: f64,
}

impl Twist {
    /// Standing still.
    pub const ZERO: Twist = Twist { v: 0.0, omega: 0.0 };

    /// The twist (`v` m/s, `omega` rad/s).
    pub const fn new(v: f64, omega: f64) -> Self {
        Self { v, omega }
    }

    /// True when both components are finite.
    pub fn is_finite(&self) -> bool {
        self.v.is_finite() && self.omega.is_finite()
    }
}

/// What the local planner knows of the robot: where it is and how fast it moves.
///
/// ```
/// use fusionnav::local::{Pose, RobotState, Twist};
/// let s = RobotState::new(Pose::new(0.0, 0.0, 0.0), Twist::new(1.0, 0.0));
/// assert_eq!(s.twist.v, 1.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotState {
    /// Current pose.
    pub pose: Pose,
    /// Current velocity (the last command executed).
    pub twist: Twist,
}

impl RobotState {
    /// A state from its pose and twist.
    pub const fn new(pose: Pose, twist: Twist) -> Self {
        Self { pose, twist }
    }
}

/// One step of the unicycle model, eq. 4-6, by explicit (forward) Euler with the heading at the
/// *start* of the step (eq. 4 writes `v_t cos(theta_t)`; the MATLAB DWA code of this paper
/// family does the same):
///
/// ```text
/// x'     = x + v dt cos(theta)
/// y'     = y + v dt sin(theta)
/// theta' = wrap(theta + omega dt)        wrap into (-pi, pi]
/// ```
///
/// The DWA's rollouts use exactly this step (with `rollout_dt`), so a simulator that moves the
/// robot with `integrate` at the same step follows the predicted trajectory.
///
/// ```
/// use fusionnav::local::{integrate, Pose, Twist};
/// let p = integrate(Pose::new(0.0, 0.0, 0.0), Twist::new(1.0, 0.5), 0.1);
/// assert!((p.x - 0.1).abs() < 1e-12 && p.y == 0.0 && (p.theta - 0.05).abs() < 1e-12);
/// ```
pub fn integrate(pose: Pose, twist: Twist, dt: f64) -> Pose {
    let (s, c) = pose.theta.sin_cos();
    Pose {
        x: pose.x + twist.v * dt * c,
        y: pose.y + twist.v * dt * s,
        theta: normalize_angle(pose.theta + twist.omega * dt),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn integrate_matches_eq_4_to_6() {
        let p = Pose::new(1.0, 2.0, PI / 2.0);
        let q = integrate(p, Twist::new(2.0, -1.0), 0.5);
        assert!((q.x - 1.0).abs() < 1e-12);
        assert!((q.y - 3.0).abs() < 1e-12);
        assert!((q.theta - (PI / 2.0 - 0.5)).abs() < 1e-12);
    }

    #[test]
    fn integrate_wraps_heading() {
        let q = integrate(Pose::new(0.0, 0.0, 3.1), Twist::new(0.0, 1.0), 0.1);
        assert!(q.theta < 0.0 && (q.theta - (3.2 - TAU)).abs() < 1e-12);
    }
}
