//! The true world: the map, the unknown static obstacles, and the moving obstacles.
//!
//! Everything here is *truth*: what the robot may collide with, whether it knows it or not. What
//! the robot knows is [`Knowledge`](crate::nav::Knowledge).
//!
//! Geometry: an occupied cell is the full square of its cell (under the grid's origin and
//! resolution); a moving obstacle is a disc; the map's outer border is a wall (the world ends
//! there, as in the MATLAB simulations, which fence the map with obstacles). The robot is a disc
//! of [`RobotConfig::radius`](super::scenario::RobotConfig::radius) metres.

use crate::grid::{Cell, CellState, DistanceField, OccupancyGrid};
use crate::local::Circle;
use serde::{Deserialize, Serialize};

/// What a moving obstacle does when it reaches the last waypoint of its path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PathEnd {
    /// Turn around and walk the path backwards, then forwards again, forever (a patrol). The
    /// default: the paper's obstacle "moves from (23, 8) to (27, 5)" and must still be there, and
    /// still moving, when the robot arrives a minute later.
    #[default]
    Reverse,
    /// Go on from the last waypoint straight back to the first (the path is a closed loop) and
    /// round again, forever.
    Loop,
    /// Stop at the last waypoint and stay there.
    Stop,
}

/// A disc of `radius` metres moving along a polyline of waypoints (world metres) at a constant
/// `speed` (m/s), starting at the first waypoint at time 0 (or [`phase`](Self::phase) seconds
/// into its walk). Its position is a closed-form
/// function of time, so it never drifts and every run sees it in the same place.
///
/// ```
/// use fusionnav::sim::world::{MovingObstacle, PathEnd};
/// let o = MovingObstacle::new(vec![(0.0, 0.0), (4.0, 0.0)], 1.0, 0.5, PathEnd::Reverse);
/// assert_eq!(o.position_at(1.0), (1.0, 0.0));
/// assert_eq!(o.position_at(5.0), (3.0, 0.0)); // on the way back
/// let s = MovingObstacle { end: PathEnd::Stop, ..o.clone() };
/// assert_eq!(s.position_at(9.0), (4.0, 0.0));
/// let l = MovingObstacle { end: PathEnd::Loop, ..o };
/// assert_eq!(l.position_at(6.0), (2.0, 0.0)); // back along the closing segment
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MovingObstacle {
    /// Waypoints in world metres; at least one.
    pub path: Vec<(f64, f64)>,
    /// Speed along the path, m/s (`>= 0`).
    pub speed: f64,
    /// Radius of the disc, m (`>= 0`).
    pub radius: f64,
    /// What happens at the end of the path.
    pub end: PathEnd,
    /// How far into its walk it is at time 0, in seconds (`>= 0`; default 0: at the first
    /// waypoint). The same obstacle met at another moment: `fusionnav bench-nav --mover-phases`
    /// runs every scenario at several.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub phase: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl MovingObstacle {
    /// An obstacle from its parts (see the field docs).
    pub fn new(path: Vec<(f64, f64)>, speed: f64, radius: f64, end: PathEnd) -> Self {
        Self {
            path,
            speed,
            radius,
            end,
            phase: 0.0,
        }
    }

    /// The same obstacle `phase` seconds into its walk at time 0 (see [`phase`](Self::phase)).
    ///
    /// ```
    /// use fusionnav::sim::world::{MovingObstacle, PathEnd};
    /// let o = MovingObstacle::new(vec![(0.0, 0.0), (4.0, 0.0)], 1.0, 0.5, PathEnd::Reverse);
    /// assert_eq!(o.clone().with_phase(5.0).position_at(0.0), o.position_at(5.0));
    /// ```
    pub fn with_phase(mut self, phase: f64) -> Self {
        self.phase = phase;
        self
    }

    /// Length of one pass along the path in metres (the closing segment included for
    /// [`PathEnd::Loop`]).
    pub fn cycle_length(&self) -> f64 {
        let mut len: f64 = self
            .path
            .windows(2)
            .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
            .sum();
        if self.end == PathEnd::Loop && self.path.len() > 1 {
            let (a, b) = (self.path[self.path.len() - 1], self.path[0]);
            len += (b.0 - a.0).hypot(b.1 - a.1);
        }
        len
    }

    /// Centre at time `t` seconds (world metres). An empty path gives (0, 0).
    pub fn position_at(&self, t: f64) -> (f64, f64) {
        self.motion_at(t).0
    }

    /// The centre at time `t`, the unit direction it walks in then ((0, 0) standing or at a
    /// [`PathEnd::Stop`] end), and for a straight walk to and fro (two waypoints,
    /// [`PathEnd::Reverse`]) the distance (m) ahead at which it turns back.
    fn motion_at(&self, t: f64) -> ((f64, f64), (f64, f64), Option<f64>) {
        let Some(&first) = self.path.first() else {
            return ((0.0, 0.0), (0.0, 0.0), None);
        };
        let len = self.cycle_length();
        let travelled = self.speed * (t.max(0.0) + self.phase);
        if !(len > 0.0 && travelled.is_finite() && travelled > 0.0) {
            return (first, (0.0, 0.0), None);
        }
        let (s, sign) = match self.end {
            PathEnd::Stop if travelled >= len => (len, 0.0),
            PathEnd::Stop => (travelled, 1.0),
            PathEnd::Loop => (travelled % len, 1.0),
            PathEnd::Reverse => {
                let s = travelled % (2.0 * len);
                if s > len {
                    (2.0 * len - s, -1.0)
                } else {
                    (s, 1.0)
                }
            }
        };
        let turn_back = (self.end == PathEnd::Reverse && self.path.len() == 2)
            .then_some(if sign > 0.0 { len - s } else { s });
        let closing = (self.end == PathEnd::Loop).then_some(first);
        let mut left = s;
        let points = self.path.iter().copied().chain(closing);
        let mut prev = first;
        let mut dir = (0.0, 0.0);
        for p in points.skip(1) {
            let seg = (p.0 - prev.0).hypot(p.1 - prev.1);
            if seg > 0.0 {
                dir = (sign * (p.0 - prev.0) / seg, sign * (p.1 - prev.1) / seg);
                if left <= seg {
                    let f = left / seg;
                    let at = (prev.0 + f * (p.0 - prev.0), prev.1 + f * (p.1 - prev.1));
                    return (at, dir, turn_back);
                }
            }
            left -= seg;
            prev = p;
        }
        (prev, dir, turn_back)
    }

    /// The disc at time `t`.
    pub fn circle_at(&self, t: f64) -> Circle {
        let (x, y) = self.position_at(t);
        Circle::new(x, y, self.radius)
    }

    /// The disc at time `t` with its true velocity, and for a straight walk to and fro the
    /// distance ahead at which it turns back ([`Circle::turn_back`]): what a perfect tracker
    /// would report (`[sim] exact_movers`).
    ///
    /// ```
    /// use fusionnav::sim::world::{MovingObstacle, PathEnd};
    /// let o = MovingObstacle::new(vec![(0.0, 0.0), (4.0, 0.0)], 0.5, 0.3, PathEnd::Reverse);
    /// let c = o.exact_circle_at(2.0); // 1 m along, walking on toward x = 4
    /// assert_eq!((c.x, c.vx, c.vy, c.turn_back), (1.0, 0.5, 0.0, Some(3.0)));
    /// let back = o.exact_circle_at(10.0); // turned at x = 4 at 8 s, walking back
    /// assert_eq!((back.x, back.vx, back.turn_back), (3.0, -0.5, Some(3.0)));
    /// ```
    pub fn exact_circle_at(&self, t: f64) -> Circle {
        let ((x, y), dir, turn_back) = self.motion_at(t);
        let c =
            Circle::new(x, y, self.radius).with_velocity(self.speed * dir.0, self.speed * dir.1);
        Circle { turn_back, ..c }
    }
}

/// The true world of an episode.
///
/// ```
/// use fusionnav::grid::{Cell, OccupancyGrid};
/// use fusionnav::sim::world::World;
/// let map = OccupancyGrid::new(10, 10, 1.0).unwrap();
/// let world = World::new(&map, &[Cell::new(5, 5)], Vec::new());
/// assert!(world.truth().is_blocked(Cell::new(5, 5)));
/// assert!((world.static_clearance(3.5, 5.5) - 1.5).abs() < 1e-12); // to the square's face
/// assert!((world.static_clearance(4.0, 4.0) - 2f64.sqrt()).abs() < 1e-12); // to its corner
/// assert!((world.static_clearance(9.7, 1.0) - 0.3).abs() < 1e-12); // to the border
/// ```
#[derive(Clone, Debug)]
pub struct World {
    truth: OccupancyGrid,
    field: DistanceField,
    moving: Vec<MovingObstacle>,
}

impl World {
    /// The world of a map with these unknown obstacle cells (cells outside the map are ignored)
    /// and moving obstacles.
    pub fn new(map: &OccupancyGrid, unknown: &[Cell], moving: Vec<MovingObstacle>) -> Self {
        let mut truth = map.clone();
        for &c in unknown {
            if c.x < truth.width() && c.y < truth.height() {
                truth.set(c, CellState::Occupied);
            }
        }
        let field = DistanceField::new(&truth);
        Self {
            truth,
            field,
            moving,
        }
    }

    /// The true occupancy: the map plus the unknown obstacles.
    pub fn truth(&self) -> &OccupancyGrid {
        &self.truth
    }

    /// The moving obstacles.
    pub fn moving(&self) -> &[MovingObstacle] {
        &self.moving
    }

    /// Whether the world point lies on the map.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let (gx, gy) = self.truth.world_to_grid(x, y);
        gx >= 0.0 && gy >= 0.0 && gx < self.truth.width() as f64 && gy < self.truth.height() as f64
    }

    /// Exact distance (m) from a world point to the nearest blocked cell's square or the map's
    /// border (0 inside a blocked cell or off the map).
    pub fn static_clearance(&self, x: f64, y: f64) -> f64 {
        let g = &self.truth;
        let (gx, gy) = g.world_to_grid(x, y);
        if !(gx.is_finite() && gy.is_finite()) {
            return 0.0;
        }
        let (w, h) = (g.width() as f64, g.height() as f64);
        let border = gx.min(gy).min(w - gx).min(h - gy);
        if border <= 0.0 {
            return 0.0;
        }
        self.cell_clearance(gx, gy).min(border * g.resolution())
    }

    /// Distance (m) from a point in grid units to the nearest blocked square (`INFINITY` when
    /// none is blocked).
    fn cell_clearance(&self, gx: f64, gy: f64) -> f64 {
        let g = &self.truth;
        let (w, h) = (g.width() as f64, g.height() as f64);
        // An upper bound on the distance (in cells) to the nearest blocked square, from the
        // distance field at the nearest cell on the map.
        let (cx, cy) = (gx.clamp(0.0, w - 0.5), gy.clamp(0.0, h - 0.5));
        let cell = Cell::new(cx as u32, cy as u32);
        let centre_d = self.field.at(cell) / g.resolution();
        if !centre_d.is_finite() {
            return f64::INFINITY;
        }
        if centre_d == 0.0 && (gx, gy) == (cx, cy) {
            return 0.0;
        }
        let off = (gx - cx).hypot(gy - cy);
        let reach = centre_d + off + std::f64::consts::SQRT_2;
        let x0 = (gx - reach).floor().max(0.0) as u32;
        let y0 = (gy - reach).floor().max(0.0) as u32;
        let x1 = ((gx + reach).floor().min(w - 1.0)).max(0.0) as u32;
        let y1 = ((gy + reach).floor().min(h - 1.0)).max(0.0) as u32;
        let mut best2 = f64::INFINITY;
        let wi = g.width() as usize;
        for yy in y0..=y1 {
            let dy = axis_gap(gy, yy as f64);
            if dy * dy >= best2 {
                continue;
            }
            for xx in x0..=x1 {
                if !g.is_blocked_index(yy as usize * wi + xx as usize) {
                    continue;
                }
                let dx = axis_gap(gx, xx as f64);
                best2 = best2.min(dx * dx + dy * dy);
            }
        }
        best2.sqrt() * g.resolution()
    }

    /// Distance (m) from a world point to the nearest moving disc's edge at time `t` (negative
    /// inside one; `f64::INFINITY` with no moving obstacles).
    pub fn moving_clearance(&self, x: f64, y: f64, t: f64) -> f64 {
        self.moving
            .iter()
            .map(|o| {
                let (ox, oy) = o.position_at(t);
                (x - ox).hypot(y - oy) - o.radius
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Distance (m) from a point to the nearest true obstacle at time `t`: the smaller of
    /// [`static_clearance`](Self::static_clearance) and
    /// [`moving_clearance`](Self::moving_clearance).
    pub fn clearance(&self, x: f64, y: f64, t: f64) -> f64 {
        self.static_clearance(x, y)
            .min(self.moving_clearance(x, y, t))
    }

    /// Sweeps a disc of `radius` along the straight step from `from` to `to`, taken between
    /// times `t0` and `t0 + dt`, at sub-steps of at most a quarter radius (at most 1000): the
    /// smallest gap between the disc and the obstacles, and whether it touched one or left the
    /// map at any sub-step.
    pub fn sweep(
        &self,
        from: (f64, f64),
        to: (f64, f64),
        radius: f64,
        t0: f64,
        dt: f64,
    ) -> (f64, bool) {
        let len = (to.0 - from.0).hypot(to.1 - from.1);
        let max_sub = (0.25 * radius).max(1e-3);
        let n = ((len / max_sub).ceil() as usize).clamp(1, 1000);
        let mut min_gap = f64::INFINITY;
        let mut contact = false;
        for j in 1..=n {
            let f = j as f64 / n as f64;
            let (x, y) = (from.0 + f * (to.0 - from.0), from.1 + f * (to.1 - from.1));
            let gap = self.clearance(x, y, t0 + f * dt) - radius;
            min_gap = min_gap.min(gap);
            if gap < 0.0 || !self.contains(x, y) {
                contact = true;
            }
        }
        (min_gap, contact)
    }

    /// Whether a robot disc of `radius` centred at (`x`, `y`) touches a true obstacle or the
    /// map's border at time `t`.
    pub fn collides(&self, x: f64, y: f64, radius: f64, t: f64) -> bool {
        !self.contains(x, y) || self.clearance(x, y, t) < radius
    }
}

/// Distance from coordinate `p` to the interval `[lo, lo + 1]`.
#[inline]
fn axis_gap(p: f64, lo: f64) -> f64 {
    if p < lo {
        lo - p
    } else if p > lo + 1.0 {
        p - lo - 1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_clearance_matches_brute_force() {
        let mut map = OccupancyGrid::new(12, 9, 0.5).unwrap();
        for c in [(2, 2), (3, 2), (8, 6), (11, 0), (0, 8)] {
            map.set(Cell::new(c.0, c.1), CellState::Occupied);
        }
        let world = World::new(&map, &[Cell::new(6, 3)], Vec::new());
        let brute = |x: f64, y: f64| {
            let mut best = f64::INFINITY;
            for i in 0..world.truth().len() {
                if world.truth().is_blocked_index(i) {
                    let c = world.truth().cell_of(i);
                    let (lx, ly) = (c.x as f64 * 0.5, c.y as f64 * 0.5);
                    let dx = (lx - x).max(0.0).max(x - lx - 0.5);
                    let dy = (ly - y).max(0.0).max(y - ly - 0.5);
                    best = best.min(dx.hypot(dy));
                }
            }
            best.min(x.min(y).min(6.0 - x).min(4.5 - y))
        };
        for i in 0..60 {
            for j in 0..45 {
                let (x, y) = (i as f64 * 0.1 + 0.013, j as f64 * 0.1 + 0.007);
                let (a, b) = (world.static_clearance(x, y), brute(x, y));
                assert!((a - b).abs() < 1e-9, "({x}, {y}): {a} vs {b}");
            }
        }
    }

    #[test]
    fn the_border_is_a_wall() {
        let map = OccupancyGrid::new(4, 4, 1.0).unwrap();
        let world = World::new(&map, &[], Vec::new());
        assert_eq!(world.clearance(2.0, 2.0, 0.0), 2.0); // to the border
        assert!(!world.collides(1.0, 1.0, 0.4, 0.0));
        assert!(world.collides(0.3, 1.0, 0.4, 0.0));
        assert!(world.collides(-0.1, 1.0, 0.4, 0.0));
    }

    #[test]
    fn moving_obstacles_collide_by_disc() {
        let map = OccupancyGrid::new(10, 10, 1.0).unwrap();
        let o = MovingObstacle::new(vec![(2.0, 5.0), (8.0, 5.0)], 0.5, 0.5, PathEnd::Stop);
        let world = World::new(&map, &[], vec![o]);
        assert!(world.collides(4.0, 5.0, 0.4, 4.0)); // obstacle at (4, 5)
        assert!(!world.collides(4.0, 5.0, 0.4, 0.0));
        assert!((world.moving_clearance(4.0, 6.0, 4.0) - 0.5).abs() < 1e-12);
        assert_eq!(
            world.moving_clearance(4.0, 6.0, 4.0),
            world.clearance(4.0, 6.0, 4.0)
        );
    }

    #[test]
    fn degenerate_paths_stand_still() {
        let o = MovingObstacle::new(vec![(1.0, 2.0)], 1.0, 0.5, PathEnd::Loop);
        assert_eq!(o.position_at(10.0), (1.0, 2.0));
        let z = MovingObstacle::new(vec![(1.0, 2.0), (3.0, 2.0)], 0.0, 0.5, PathEnd::Loop);
        assert_eq!(z.position_at(10.0), (1.0, 2.0));
        let e = MovingObstacle::new(Vec::new(), 1.0, 0.5, PathEnd::Loop);
        assert_eq!(e.position_at(1.0), (0.0, 0.0));
    }

    #[test]
    fn the_exact_velocity_is_the_motion_and_the_turning_point_the_walks_end() {
        let walks = [
            MovingObstacle::new(vec![(1.0, 2.0), (4.0, 6.0)], 0.7, 0.3, PathEnd::Reverse),
            MovingObstacle::new(
                vec![(0.0, 0.0), (3.0, 0.0), (3.0, 2.0)],
                0.5,
                0.3,
                PathEnd::Loop,
            ),
            MovingObstacle::new(vec![(0.0, 0.0), (2.0, 0.0)], 0.5, 0.3, PathEnd::Stop),
        ];
        let h = 1e-4;
        for o in &walks {
            for k in 0..200 {
                let t = 0.137 * k as f64 + 0.01;
                let c = o.exact_circle_at(t);
                assert_eq!((c.x, c.y), o.position_at(t));
                // The motion by finite differences on each side of t: where they differ, t is
                // at a corner or an end.
                let (a, m, b) = (o.position_at(t - h), o.position_at(t), o.position_at(t + h));
                let left = ((m.0 - a.0) / h, (m.1 - a.1) / h);
                let right = ((b.0 - m.0) / h, (b.1 - m.1) / h);
                if (left.0 - right.0).hypot(left.1 - right.1) < 1e-6 {
                    let err = (right.0 - c.vx).hypot(right.1 - c.vy);
                    assert!(err < 1e-6, "t {t}: {right:?} vs ({}, {})", c.vx, c.vy);
                }
                if let Some(d) = c.turn_back {
                    assert_eq!(o.end, PathEnd::Reverse);
                    let speed = c.vx.hypot(c.vy);
                    let end = (c.x + c.vx / speed * d, c.y + c.vy / speed * d);
                    let at_end = [o.path[0], o.path[1]]
                        .iter()
                        .any(|p| (p.0 - end.0).hypot(p.1 - end.1) < 1e-9);
                    assert!(at_end, "t {t}: turns at {end:?}");
                }
            }
        }
        assert_eq!(walks[2].exact_circle_at(10.0).vx, 0.0); // stopped at its end
        assert!(walks[1].exact_circle_at(1.0).turn_back.is_none());
    }
}
