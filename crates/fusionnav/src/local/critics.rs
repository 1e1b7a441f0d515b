//! The DWA's scoring terms ("critics", after Nav2's DWB controller): a fixed, ordered list, one
//! weight each, and the reasons a rollout can be illegal.
//!
//! Every critic maps an admissible rollout to a raw, non-negative score where **higher is better**.
//! The planner then divides each critic's raw scores by their sum over the cycle's admissible
//! rollouts (the classic DWA normalisation, as in the MATLAB DWA code this paper family uses) and
//! adds them up with the weights of [`DwaWeights`](super::DwaWeights): eq. 11,
//! `G = alpha * vel + beta * head + gamma * dist (+ delta * path)`.

use super::kinematics::Pose;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The scoring terms, in their fixed order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Critic {
    /// `vel(v, omega)` of eq. 11: the forward speed of the sample, `max(v, 0)` (m/s); reversing
    /// earns nothing.
    Velocity,
    /// `head(v, omega)` of eq. 11: `180 - |angle|` in degrees, where `angle` is between the
    /// rollout's final heading and the direction from its final position to the goal.
    Heading,
    /// `dist(v, omega)` of eq. 11: the rollout's clearance margin, `min(clearance -
    /// collision_radius, clearance_cap)` clamped at 0 (m).
    Clearance,
    /// Global-path guidance (the M-A*-DWA term): `1 / (1 + d)` with `d` the distance (m) from the
    /// rollout's end to the remaining global path polyline; 0 when there is no path.
    Path,
}

impl Critic {
    /// All critics in their fixed order (the order of [`CriticScores::as_array`]).
    pub const ALL: [Critic; 4] = [
        Critic::Velocity,
        Critic::Heading,
        Critic::Clearance,
        Critic::Path,
    ];

    /// Name as used in files and reports.
    ///
    /// ```
    /// use fusionnav::local::Critic;
    /// assert_eq!(Critic::Heading.name(), "heading");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Critic::Velocity => "velocity",
            Critic::Heading => "heading",
            Critic::Clearance => "clearance",
            Critic::Path => "path",
        }
    }
}

/// One value per critic (raw scores, normalised scores, or sums).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct CriticScores {
    /// [`Critic::Velocity`].
    pub velocity: f64,
    /// [`Critic::Heading`].
    pub heading: f64,
    /// [`Critic::Clearance`].
    pub clearance: f64,
    /// [`Critic::Path`].
    pub path: f64,
}

impl CriticScores {
    /// The value of one critic.
    ///
    /// ```
    /// use fusionnav::local::{Critic, CriticScores};
    /// let s = CriticScores { velocity: 1.0, heading: 2.0, clearance: 3.0, path: 4.0 };
    /// assert_eq!(s.get(Critic::Clearance), 3.0);
    /// assert_eq!(s.as_array(), [1.0, 2.0, 3.0, 4.0]);
    /// ```
    pub fn get(&self, critic: Critic) -> f64 {
        match critic {
            Critic::Velocity => self.velocity,
            Critic::Heading => self.heading,
            Critic::Clearance => self.clearance,
            Critic::Path => self.path,
        }
    }

    /// The values in the order of [`Critic::ALL`].
    pub fn as_array(&self) -> [f64; 4] {
        [self.velocity, self.heading, self.clearance, self.path]
    }

    /// Component-wise sum.
    pub fn add(&mut self, other: &CriticScores) {
        self.velocity += other.velocity;
        self.heading += other.heading;
        self.clearance += other.clearance;
        self.path += other.path;
    }

    /// Each component divided by the matching component of `sums` (0 where the sum is not
    /// positive): the classic DWA normalisation.
    ///
    /// ```
    /// use fusionnav::local::CriticScores;
    /// let raw = CriticScores { velocity: 1.0, heading: 90.0, clearance: 0.0, path: 0.0 };
    /// let sums = CriticScores { velocity: 4.0, heading: 180.0, clearance: 0.0, path: 0.0 };
    /// let n = raw.normalised_by(&sums);
    /// assert_eq!((n.velocity, n.heading, n.clearance), (0.25, 0.5, 0.0));
    /// ```
    pub fn normalised_by(&self, sums: &CriticScores) -> CriticScores {
        let div = |a: f64, s: f64| if s > 0.0 && s.is_finite() { a / s } else { 0.0 };
        CriticScores {
            velocity: div(self.velocity, sums.velocity),
            heading: div(self.heading, sums.heading),
            clearance: div(self.clearance, sums.clearance),
            path: div(self.path, sums.path),
        }
    }
}

/// Why a sampled velocity pair was not admissible.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IllegalReason {
    /// The rollout comes closer than the collision radius to a known static obstacle (distance
    /// field).
    Obstacle,
    /// The rollout comes closer than the collision radius to a moving obstacle's circle.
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
}

/// Raw [`Critic::Velocity`] score of linear velocity `v` (m/s): `max(v, 0)`.
///
/// ```
/// assert_eq!(fusionnav::local::critics::velocity_score(-0.2), 0.0);
/// ```
#[inline]
pub fn velocity_score(v: f64) -> f64 {
    v.max(0.0)
}

/// Raw [`Critic::Heading`] score of a rollout ending at `end` for the goal (`gx`, `gy`), in
/// degrees: `180 - |wrap(atan2(gy - y, gx - x) - theta)|`; 180 when the end is on the goal.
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
    let diff = super::normalize_angle(dy.atan2(dx) - end.theta).abs();
    (180.0 - diff * (180.0 / PI)).max(0.0)
}

/// Raw [`Critic::Clearance`] score (m): the margin `clearance - collision_radius`, clamped into
/// `[0, cap]`.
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

/// Distance (m) from (`x`, `y`) to the polyline `path` (its segments; a single point if it has one
/// vertex); `f64::INFINITY` for an empty path.
///
/// ```
/// use fusionnav::local::critics::distance_to_polyline;
/// let path = [(0.0, 0.0), (10.0, 0.0)];
/// assert_eq!(distance_to_polyline(3.0, 2.0, &path), 2.0);
/// assert_eq!(distance_to_polyline(-3.0, 4.0, &path), 5.0);
/// ```
pub fn distance_to_polyline(x: f64, y: f64, path: &[(f64, f64)]) -> f64 {
    match path {
        [] => f64::INFINITY,
        [p] => (x - p.0).hypot(y - p.1),
        _ => {
            let mut best = f64::INFINITY;
            for w in path.windows(2) {
                let (ax, ay) = w[0];
                let (bx, by) = w[1];
                let (ex, ey) = (bx - ax, by - ay);
                let len2 = ex * ex + ey * ey;
                let t = if len2 > 0.0 {
                    (((x - ax) * ex + (y - ay) * ey) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let (px, py) = (ax + t * ex - x, ay + t * ey - y);
                best = best.min(px * px + py * py);
            }
            best.sqrt()
        }
    }
}

/// Raw [`Critic::Path`] score of a rollout ending at (`x`, `y`): `1 / (1 + d)` with `d` the
/// distance to `path`; 0 for an empty path.
///
/// ```
/// use fusionnav::local::critics::path_score;
/// assert_eq!(path_score(0.0, 1.0, &[(0.0, 0.0), (5.0, 0.0)]), 0.5);
/// assert_eq!(path_score(0.0, 1.0, &[]), 0.0);
/// ```
#[inline]
pub fn path_score(x: f64, y: f64, path: &[(f64, f64)]) -> f64 {
    if path.is_empty() {
        0.0
    } else {
        1.0 / (1.0 + distance_to_polyline(x, y, path))
    }
}
