//! The crossing gate of the robust profile: wait outside a patrol's lane until the robot can
//! cross it before the patrol comes.
//!
//! A tracked obstacle that has been seen turning back is a [`Patrol`]: it walks to and fro along
//! the segment of the positions it was seen at. Its **lane** is every point within `radius +
//! collision_radius + margin` of that segment. When the robot's path ahead enters a lane the
//! robot is not in yet, [`hold_distance`] plays the crossing forward: the robot drives along the
//! path from its speed now (at full acceleration up to `max_speed`, and no faster than
//! `min_crossing_speed` at worst), the patrol goes on bouncing between the ends of its segment,
//! and the crossing is clear when at no time between entering and leaving the lane does the
//! robot come within the lane's half width of the patrol, whichever of the two speeds it drives
//! at. Otherwise the robot holds: it stops before the lane's edge, or where it stands on the
//! lane's margin, and asks again in the next cycle. Standing outside the strip the DWA keeps
//! clear of the patrol it cannot be hit by it; inside the strip the gate does not hold (the
//! DWA's prediction and the yield rule take over, and the navigator keeps the robot going at
//! the crossing speed at least while a way at that speed is admissible, without rotating in
//! place).
//!
//! ```
//! use fusionnav::nav::crossing::{hold_distance, CrossingRule, Mover, Patrol};
//! let rule = CrossingRule {
//!     collision_radius: 0.2, margin: 0.1, max_speed: 0.5, min_crossing_speed: 0.25,
//!     max_accel: 0.5, horizon: 10.0, reach_time: 6.0,
//! };
//! // A patrol walks x = 0..4 along y = 3 at 0.3 m/s; the robot drives north along x = 2.
//! let path = [(2.0, 2.0), (2.0, 6.0)];
//! let coming = Patrol { a: (0.0, 3.0), b: (4.0, 3.0), at: 0.5, toward_b: true, speed: 0.3, radius: 0.3 };
//! let hold = hold_distance(&path, 0.5, &[Mover::Patrol(coming)], &rule).unwrap();
//! assert!(hold > 0.3 && hold < 0.45); // stop before the lane's edge at y = 2.4
//! // Past the crossing and walking away, it comes back after the robot has crossed.
//! let leaving = Patrol { at: 3.0, ..coming };
//! assert_eq!(hold_distance(&path, 0.5, &[Mover::Patrol(leaving)], &rule), None);
//! ```

use super::following::braking_distance;
use crate::geom::{point_segment_distance, samples_along};
use crate::local::Circle;

/// A patrol as the tracker sees it: walking to and fro between `a` and `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patrol {
    /// One end of the segment (world m).
    pub a: (f64, f64),
    /// The other end.
    pub b: (f64, f64),
    /// Where it is now, metres from `a` along the segment.
    pub at: f64,
    /// Walking toward `b` (else toward `a`).
    pub toward_b: bool,
    /// Its walking speed (m/s).
    pub speed: f64,
    /// Its radius (m).
    pub radius: f64,
}

impl Patrol {
    /// The segment's length (m).
    pub fn length(&self) -> f64 {
        (self.b.0 - self.a.0).hypot(self.b.1 - self.a.1)
    }

    /// How far along its walk it is `t` seconds ahead, the to-and-fro walk unfolded onto a
    /// loop of twice the segment's length (walking toward `b` on the first half), or `None` for
    /// a segment of no length.
    fn unfolded(&self, t: f64) -> Option<f64> {
        let len = self.length();
        if len <= 1e-9 {
            return None;
        }
        let start = if self.toward_b {
            self.at
        } else {
            2.0 * len - self.at
        };
        Some((start + self.speed * t.max(0.0)).rem_euclid(2.0 * len))
    }

    /// Its centre `t` seconds ahead, bouncing between the ends.
    pub fn position_at(&self, t: f64) -> (f64, f64) {
        let Some(s) = self.unfolded(t) else {
            return self.a;
        };
        let len = self.length();
        let u = if s <= len { s } else { 2.0 * len - s } / len;
        (
            self.a.0 + u * (self.b.0 - self.a.0),
            self.a.1 + u * (self.b.1 - self.a.1),
        )
    }

    /// Where it is `t` seconds ahead, as the DWA predicts a disc: its circle there with its
    /// velocity then, expected to turn back at the end it walks toward.
    pub fn circle_at(&self, t: f64) -> Circle {
        let (x, y) = self.position_at(t);
        let c = Circle::new(x, y, self.radius);
        let Some(s) = self.unfolded(t) else {
            return c;
        };
        let len = self.length();
        let (ux, uy) = ((self.b.0 - self.a.0) / len, (self.b.1 - self.a.1) / len);
        let (sign, ahead) = if s <= len {
            (1.0, len - s)
        } else {
            (-1.0, 2.0 * len - s)
        };
        c.with_velocity(sign * self.speed * ux, sign * self.speed * uy)
            .with_turn_back(ahead)
    }
}

/// A tracked mover as the crossing gate predicts it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mover {
    /// Seen turning back: it goes on bouncing between the ends of its segment.
    Patrol(Patrol),
    /// Not seen turning yet: it may walk on or turn back at any time, so `t` seconds ahead it is
    /// somewhere on its line within `speed * t` of where it is now.
    Walking {
        /// Its centre now.
        at: (f64, f64),
        /// Its velocity (m/s).
        velocity: (f64, f64),
        /// Its radius (m).
        radius: f64,
    },
}

impl Mover {
    /// Its radius (m).
    pub fn radius(&self) -> f64 {
        match *self {
            Mover::Patrol(p) => p.radius,
            Mover::Walking { radius, .. } => radius,
        }
    }

    /// Where its centre may be `t` seconds ahead: a segment (a point for a patrol).
    pub fn reach(&self, t: f64) -> ((f64, f64), (f64, f64)) {
        match *self {
            Mover::Patrol(p) => {
                let c = p.position_at(t);
                (c, c)
            }
            Mover::Walking { at, velocity, .. } => {
                let (dx, dy) = (velocity.0 * t, velocity.1 * t);
                ((at.0 - dx, at.1 - dy), (at.0 + dx, at.1 + dy))
            }
        }
    }

    /// Everywhere it may be within `t_max` seconds.
    fn extent(&self, t_max: f64) -> ((f64, f64), (f64, f64)) {
        match *self {
            Mover::Patrol(p) => (p.a, p.b),
            Mover::Walking { .. } => self.reach(t_max),
        }
    }

    /// Whether `q` lies in the strip the DWA keeps clear of it: within its radius plus
    /// `collision_radius` of everywhere it may be within `reach_time` seconds.
    pub fn strip_contains(&self, q: (f64, f64), collision_radius: f64, reach_time: f64) -> bool {
        let (a, b) = self.extent(reach_time);
        point_segment_distance(q, a, b) < self.radius() + collision_radius
    }
}

/// Settings of [`hold_distance`], from the robot's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrossingRule {
    /// The DWA's collision radius against movers (m,
    /// [`DwaConfig::mover_radius`](crate::local::DwaConfig::mover_radius)).
    pub collision_radius: f64,
    /// Extra half width of a lane (m).
    pub margin: f64,
    /// Fastest the robot drives (m/s).
    pub max_speed: f64,
    /// The slowest the robot is expected to cross at (m/s); the crossing must be clear at this
    /// speed too.
    pub min_crossing_speed: f64,
    /// The robot's acceleration (m/s^2).
    pub max_accel: f64,
    /// Lanes farther along the path than this (m) are not looked at.
    pub horizon: f64,
    /// A walking mover's lane reaches as far along its line as it walks in this time (s).
    pub reach_time: f64,
}

/// Whether `path` (starting at the robot) runs along the lane of half width `w` round the patrol
/// segment `a`-`b` into one of its ends: inside the lane it covers at least `max(2 w, L / 2)`
/// along the segment (of length `L`) and comes within `w` of an end. There the patrol turns
/// back, so a robot following it down the lane meets it coming back, and one coming the other
/// way meets it head on; only a path that crosses the lane, or leaves it from its side before
/// an end, can be timed against the patrol. A path that starts in the lane is not judged.
///
/// ```
/// use fusionnav::nav::crossing::runs_along;
/// // A patrol walks x = 0..4 along y = 0; the lane is 0.8 m to each side.
/// let (a, b, w) = ((0.0, 0.0), (4.0, 0.0), 0.8);
/// assert!(runs_along(&[(2.0, 3.0), (2.0, 0.0), (6.0, 0.0)], a, b, w)); // down its lane, out at the end
/// assert!(!runs_along(&[(2.0, 3.0), (2.0, -3.0)], a, b, w)); // straight across
/// ```
pub fn runs_along(path: &[(f64, f64)], a: (f64, f64), b: (f64, f64), w: f64) -> bool {
    let len = (b.0 - a.0).hypot(b.1 - a.1);
    let Some(&start) = path.first() else {
        return false;
    };
    if len <= 1e-9 || point_segment_distance(start, a, b) < w {
        return false;
    }
    let u = ((b.0 - a.0) / len, (b.1 - a.1) / len);
    let step = (0.25 * w).clamp(0.02, 0.25);
    let pts = samples_along(path, step, f64::INFINITY);
    let Some(i_in) = pts
        .iter()
        .position(|&(_, q)| point_segment_distance(q, a, b) < w)
    else {
        return false;
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(_, q) in pts[i_in..]
        .iter()
        .take_while(|&&(_, q)| point_segment_distance(q, a, b) < w)
    {
        let t = (q.0 - a.0) * u.0 + (q.1 - a.1) * u.1;
        lo = lo.min(t);
        hi = hi.max(t);
    }
    hi - lo >= (2.0 * w).max(0.5 * len) && (lo <= w || hi >= len - w)
}

/// Time (s) to drive `s` metres from speed `v0`, accelerating at `accel` up to `v_max`.
fn time_to(s: f64, v0: f64, v_max: f64, accel: f64) -> f64 {
    let v0 = v0.clamp(0.0, v_max);
    if accel <= 0.0 {
        return s / v_max.max(1e-9);
    }
    let ramp = (v_max * v_max - v0 * v0) / (2.0 * accel);
    if s <= ramp {
        ((v0 * v0 + 2.0 * accel * s).sqrt() - v0) / accel
    } else {
        (v_max - v0) / accel + (s - ramp) / v_max.max(1e-9)
    }
}

/// How far (m) along `path` (which starts at the robot) the robot may still drive before it
/// must stand, because the next patrol lane on it cannot be crossed before its patrol comes
/// (see the [module docs](self)); `None` when every lane ahead is clear to cross, when the
/// robot already stands in the lane, or when it is too fast to stop before it (`v0`: its speed).
pub fn hold_distance(
    path: &[(f64, f64)],
    v0: f64,
    movers: &[Mover],
    rule: &CrossingRule,
) -> Option<f64> {
    let start = *path.first()?;
    let step = (0.25 * rule.collision_radius).clamp(0.02, 0.1);
    let pts = samples_along(path, step, rule.horizon);
    let v_slow = rule.min_crossing_speed.min(rule.max_speed).max(1e-3);
    let dt = 0.1;
    let mut hold: Option<f64> = None;
    for m in movers {
        let w = m.radius() + rule.collision_radius + rule.margin;
        let (ea, eb) = m.extent(rule.reach_time);
        let in_lane = |q: (f64, f64)| point_segment_distance(q, ea, eb) < w;
        // Inside the strip the DWA keeps clear of the mover the robot is in its way already;
        // on the margin it can still stand and wait.
        if m.strip_contains(start, rule.collision_radius, rule.reach_time) {
            continue;
        }
        let Some(i_in) = pts.iter().position(|&(_, q)| in_lane(q)) else {
            continue;
        };
        let s_in = pts[i_in].0;
        let i_out = pts[i_in..]
            .iter()
            .position(|&(_, q)| !in_lane(q))
            .map_or(pts.len(), |k| i_in + k);
        let clear = pts[i_in..i_out].iter().all(|&(s, q)| {
            let t0 = time_to(s, v0, rule.max_speed, rule.max_accel);
            let t1 = time_to(s, v0, v_slow, rule.max_accel).max(t0);
            let n = ((t1 - t0) / dt).ceil() as usize;
            (0..=n).all(|k| {
                let (a, b) = m.reach((t0 + k as f64 * dt).min(t1));
                point_segment_distance(q, a, b) >= w
            })
        });
        if clear {
            continue;
        }
        // Stop a step before the edge; too fast for that, the robot is committed.
        let stop = (s_in - step).max(0.0);
        let braking = braking_distance(v0, rule.max_accel);
        if braking > stop + step {
            continue;
        }
        hold = Some(hold.map_or(stop, |h: f64| h.min(stop)));
    }
    hold
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The module example's rule: a 0.2 m robot at up to 0.5 m/s, holding 10 s ahead.
    fn example_rule() -> CrossingRule {
        CrossingRule {
            collision_radius: 0.2,
            margin: 0.1,
            max_speed: 0.5,
            min_crossing_speed: 0.25,
            max_accel: 0.5,
            horizon: 10.0,
            reach_time: 6.0,
        }
    }

    /// A 0.3 m patrol at 1 m/s on y = 3 from x = 0 to 4, at x = 0.5 and walking toward x = 4.
    fn coming_along_y3() -> Patrol {
        Patrol {
            a: (0.0, 3.0),
            b: (4.0, 3.0),
            at: 0.5,
            toward_b: true,
            speed: 1.0,
            radius: 0.3,
        }
    }

    #[test]
    fn a_patrol_bounces_between_its_ends() {
        let p = Patrol {
            a: (0.0, 0.0),
            b: (4.0, 0.0),
            at: 3.0,
            toward_b: true,
            speed: 1.0,
            radius: 0.3,
        };
        assert_eq!(p.position_at(0.0), (3.0, 0.0));
        assert_eq!(p.position_at(1.0), (4.0, 0.0));
        assert_eq!(p.position_at(2.0), (3.0, 0.0));
        assert_eq!(p.position_at(6.0), (1.0, 0.0));
        assert_eq!(p.position_at(8.0), (3.0, 0.0)); // one period: 2 x 4 m at 1 m/s

        // As a disc: at 2 s it walks back toward `a` and turns there, 3 m ahead.
        let c = p.circle_at(2.0);
        assert_eq!(
            (c.x, c.y, c.vx, c.vy, c.turn_back),
            (3.0, 0.0, -1.0, 0.0, Some(3.0))
        );
        assert_eq!(p.circle_at(0.5).turn_back, Some(0.5));
        let back = Patrol {
            toward_b: false,
            ..p
        };
        assert_eq!(back.position_at(4.0), (1.0, 0.0));
    }

    #[test]
    fn the_time_to_drive_ramps_up_then_cruises() {
        assert!((time_to(0.5, 0.0, 1.0, 1.0) - 1.0).abs() < 1e-12);
        assert!((time_to(1.0, 0.0, 1.0, 1.0) - 1.5).abs() < 1e-12);
        assert!((time_to(2.5, 0.0, 1.0, 1.0) - 3.0).abs() < 1e-12);
        assert!((time_to(2.0, 1.0, 1.0, 1.0) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_robot_standing_on_the_lanes_margin_is_held_there() {
        // The lane is 0.6 m to each side of y = 3 (0.3 + 0.2 + 0.1), the strip the DWA keeps
        // clear 0.5 m. Standing 0.55 m south of the line, on the margin, with the patrol 1.5 m
        // off and coming at 1 m/s, the robot cannot cross before it: held where it stands.
        // Inside the strip, 0.45 m off, it is in the patrol's way already: not held.
        let rule = example_rule();
        let coming = Mover::Patrol(coming_along_y3());
        let hold = |y: f64| hold_distance(&[(2.0, y), (2.0, 6.0)], 0.0, &[coming], &rule);
        assert_eq!(hold(2.45), Some(0.0));
        assert_eq!(hold(2.55), None);
        assert!(coming.strip_contains((2.0, 2.55), 0.2, 6.0));
        assert!(!coming.strip_contains((2.0, 2.45), 0.2, 6.0));
    }

    #[test]
    fn a_robot_in_the_lane_or_too_fast_to_stop_is_not_held() {
        let rule = example_rule();
        let coming = coming_along_y3();
        assert_eq!(
            hold_distance(
                &[(2.0, 2.8), (2.0, 6.0)],
                0.0,
                &[Mover::Patrol(coming)],
                &rule
            ),
            None
        );
        // 0.3 m before the edge at 0.5 m/s needs 0.25 m to stop: held; at 0.7 m/s, committed.
        let path = [(2.0, 2.1), (2.0, 6.0)];
        assert!(hold_distance(&path, 0.5, &[Mover::Patrol(coming)], &rule).is_some());
        assert_eq!(
            hold_distance(&path, 0.7, &[Mover::Patrol(coming)], &rule),
            None
        );
    }
}
