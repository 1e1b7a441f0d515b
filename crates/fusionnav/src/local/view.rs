//! What the local planner sees in one control cycle: the known obstacles as a distance field,
//! the moving obstacles in sight (with their estimated velocities) and the remaining global path.

use crate::grid::{DistanceField, OccupancyGrid};
use serde::{Deserialize, Serialize};

/// A moving obstacle as the robot sees it: a disc in the world frame, with the velocity the
/// robot estimates for it (zero when it has none: the paper's model, an obstacle standing still
/// over the horizon).
///
/// ```
/// use fusionnav::local::Circle;
/// let c = Circle::new(1.0, 2.0, 0.5).with_velocity(0.3, 0.0);
/// assert_eq!(c.at(2.0), (1.6, 2.0)); // constant-velocity prediction 2 s ahead
/// assert_eq!(Circle::new(1.0, 2.0, 0.5).at(5.0), (1.0, 2.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    /// Centre x, metres.
    pub x: f64,
    /// Centre y, metres.
    pub y: f64,
    /// Radius, metres.
    pub radius: f64,
    /// Estimated velocity along x, m/s (0 unless tracked).
    #[serde(default)]
    pub vx: f64,
    /// Estimated velocity along y, m/s (0 unless tracked).
    #[serde(default)]
    pub vy: f64,
    /// Distance (m) ahead along its velocity at which the obstacle is expected to turn back,
    /// when the tracker has seen it patrol (turn back at the ends of the stretch it was seen
    /// on); `None`: constant velocity. See [`squared_distance_at`](Self::squared_distance_at).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn_back: Option<f64>,
}

impl Circle {
    /// The disc of `radius` metres centred at (`x`, `y`), standing still.
    pub const fn new(x: f64, y: f64, radius: f64) -> Self {
        Self {
            x,
            y,
            radius,
            vx: 0.0,
            vy: 0.0,
            turn_back: None,
        }
    }

    /// The same disc moving at (`vx`, `vy`) m/s.
    pub const fn with_velocity(mut self, vx: f64, vy: f64) -> Self {
        self.vx = vx;
        self.vy = vy;
        self
    }

    /// The centre predicted `t` seconds ahead at constant velocity.
    #[inline]
    pub fn at(&self, t: f64) -> (f64, f64) {
        (self.x + self.vx * t, self.y + self.vy * t)
    }

    /// The same disc, expected to turn back `distance` metres ahead (see
    /// [`turn_back`](Self::turn_back)).
    pub const fn with_turn_back(mut self, distance: f64) -> Self {
        self.turn_back = Some(distance);
        self
    }

    /// Squared distance (m^2) from (`x`, `y`) to the centre's predicted place `t` seconds ahead.
    ///
    /// Without [`turn_back`](Self::turn_back), the constant-velocity centre ([`at`](Self::at)).
    /// With it, once the obstacle has covered the distance `d` to its turning point (`s = |v| t >
    /// d`), the place is the stretch of its line between "turned back at the point and walks
    /// back" (`2 d - s` ahead) and "went on" (`s` ahead): a swept prediction that holds wherever
    /// beyond the point it actually turns (a patrol's end seen so far is no farther than its true
    /// end). Only the rollouts use it; the DWA's stopping check keeps the constant-velocity centre
    /// (over its longer hold, the sweep covered a patrol's whole lane, the robot stopped in
    /// narrow places and reached fewer goals on `nav-train`; bouncing at the point alone was worse).
    ///
    /// ```
    /// use fusionnav::local::Circle;
    /// let c = Circle::new(0.0, 0.0, 0.3).with_velocity(1.0, 0.0);
    /// assert_eq!(c.squared_distance_at(-1.0, 0.0, 2.0), 9.0); // constant velocity: at x = 2
    /// let p = c.with_turn_back(0.5); // turns back 0.5 m ahead: after 2 s somewhere on [-1, 2]
    /// assert_eq!(p.squared_distance_at(-1.0, 0.0, 2.0), 0.0);
    /// assert_eq!(p.squared_distance_at(-1.0, 1.0, 2.0), 1.0);
    /// assert!((p.squared_distance_at(-1.0, 0.0, 0.4) - 1.96).abs() < 1e-12); // not there yet
    /// ```
    #[inline]
    pub fn squared_distance_at(&self, x: f64, y: f64, t: f64) -> f64 {
        self.squared_distance_with_speed(x, y, t, self.vx.hypot(self.vy))
    }

    /// [`squared_distance_at`](Self::squared_distance_at) with the obstacle's speed
    /// `vx.hypot(vy)` computed once by the caller (the rollouts ask it at every step).
    #[inline]
    pub fn squared_distance_with_speed(&self, x: f64, y: f64, t: f64, speed: f64) -> f64 {
        let (px, py) = self.at(t);
        let (dx, dy) = (x - px, y - py);
        let d2 = dx * dx + dy * dy;
        let Some(d) = self.turn_back else {
            return d2;
        };
        let s = speed * t;
        if !(s > d && speed > 0.0) {
            return d2;
        }
        // Along-track (a) and across-track (l) offsets of the point from the current centre.
        let (ux, uy) = (self.vx / speed, self.vy / speed);
        let (qx, qy) = (x - self.x, y - self.y);
        let a = qx * ux + qy * uy;
        let l = qx * uy - qy * ux;
        let lo = (2.0 * d - s).min(s);
        let da = a - a.clamp(lo, s);
        l * l + da * da
    }

    /// Whether the disc has a non-zero estimated velocity.
    pub fn is_moving(&self) -> bool {
        self.vx != 0.0 || self.vy != 0.0
    }
}

/// What the robot knows when it plans locally.
///
/// `field` must be the [`DistanceField`] of `grid` (same size and resolution); `grid` gives the
/// world <-> cell transform. Poses outside `grid` count as leaving the map.
#[derive(Clone, Copy, Debug)]
pub struct LocalView<'a> {
    /// Distance field of the obstacles the robot knows (the given map plus what it has sensed).
    pub field: &'a DistanceField,
    /// The known map, for the world <-> grid transform.
    pub grid: &'a OccupancyGrid,
    /// Obstacles seen moving, world frame.
    pub dynamic: &'a [Circle],
    /// The remaining global path in world metres (may be empty); used by the path critic.
    pub path: &'a [(f64, f64)],
    /// Check rollouts against the moving obstacles' predicted positions at the rollout's times
    /// (constant velocity); false takes them as standing still over the horizon (the paper).
    pub predict: bool,
}

impl<'a> LocalView<'a> {
    /// A view with no moving obstacles, no global path and no prediction.
    pub fn new(field: &'a DistanceField, grid: &'a OccupancyGrid) -> Self {
        Self {
            field,
            grid,
            dynamic: &[],
            path: &[],
            predict: false,
        }
    }

    /// The same view with these moving obstacles.
    pub fn with_dynamic(mut self, dynamic: &'a [Circle]) -> Self {
        self.dynamic = dynamic;
        self
    }

    /// The same view with this remaining global path.
    pub fn with_path(mut self, path: &'a [(f64, f64)]) -> Self {
        self.path = path;
        self
    }

    /// The same view, predicting the moving obstacles' positions over the horizon (or not).
    pub fn with_prediction(mut self, predict: bool) -> Self {
        self.predict = predict;
        self
    }
}
