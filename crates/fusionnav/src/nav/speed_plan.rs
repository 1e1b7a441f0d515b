//! The speed plan of the robust profile: when to drive along the path so as to meet no tracked
//! mover, planned in (arc length, time) — the path-velocity decomposition of Kant and Zucker
//! (1986).
//!
//! The path ahead is fixed (the global path from the robot on); what is left to choose is the
//! speed along it. [`SpeedPlanner::plan`] searches the robot's states `(s, v)` every `dt`
//! seconds over a horizon: from each state it may brake, keep its speed or speed up by
//! `max_accel * dt`, never faster than it can take the path's corners and stop at the goal
//! (the navigator's speed schedule, [`corner_speed`] and [`approach_speed`]). A state is
//! illegal when the path point it stands at comes within `mover radius + clearance` of a mover
//! at that time, the mover predicted as the crossing gate predicts it
//! ([`Mover::reach`]: a patrol bounces between the ends of its segment; a walker, not seen
//! turning yet, may walk on or turn back at any time, so `t` seconds ahead it is anywhere on
//! its line within `speed * t` of where it is now).
//! (Each prediction is also widened in time by `time_margin`.) The plan is the earliest way
//! past every place a mover's predicted walk touches the path; of the ways that arrive then,
//! the robot does now the most any of them does in its first step (it is replanned every
//! cycle). When no way gets past within the horizon, the robot brakes to stand at the farthest
//! place it can reach and stay clear through the whole horizon. The navigator turns the plan
//! into the DWA's speed limit ([`NavigatorConfig::speed_plan`](super::NavigatorConfig::speed_plan)).
//!
//! ```
//! use fusionnav::nav::crossing::{Mover, Patrol};
//! use fusionnav::nav::speed_plan::{SpeedPlanner, SpeedRule};
//! let rule = SpeedRule {
//!     clearance: 0.2, max_speed: 1.0, max_accel: 0.5, max_yaw_rate: 1.0, swing: 1.0,
//!     min_speed: 0.1, dt: 0.25, horizon_time: 12.0, horizon_distance: 10.0,
//!     time_margin: 0.5,
//! };
//! let mut planner = SpeedPlanner::default();
//! // The robot drives north along x = 2 at full speed, 1 m/s; a patrol walks x = -2..6 along
//! // y = 1.6 at 0.5 m/s and is 1 m before the crossing: the robot brakes now, to cross once
//! // the patrol has passed.
//! let path = [(2.0, 0.0), (2.0, 9.0)];
//! let coming = Patrol { a: (-2.0, 1.6), b: (6.0, 1.6), at: 3.0, toward_b: true, speed: 0.5, radius: 0.3 };
//! let limit = planner.plan(&path, 1.0, 0.0, true, &[Mover::Patrol(coming)], &rule);
//! assert!(limit.is_some_and(|v| v < 1.0));
//! // Walking away, 2 m past the crossing, it leaves the robot free to go on.
//! let leaving = Patrol { at: 6.0, ..coming };
//! assert_eq!(planner.plan(&path, 1.0, 0.0, true, &[Mover::Patrol(leaving)], &rule), None);
//! ```

use super::crossing::Mover;
use super::following::{approach_speed, braking_distance, corner_speed, turn_angle};
use crate::geom::{point_segment_distance, Polyline};

/// Settings of [`SpeedPlanner::plan`], from the robot's and the DWA's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedRule {
    /// How far (m) the robot's centre keeps from a mover's disc: the DWA's collision radius
    /// against movers plus a margin.
    pub clearance: f64,
    /// Fastest the robot drives (m/s).
    pub max_speed: f64,
    /// The robot's acceleration and braking (m/s^2).
    pub max_accel: f64,
    /// The robot's turn rate (rad/s), for the corner speeds.
    pub max_yaw_rate: f64,
    /// How far (m) a corner may swing out at its speed
    /// ([`regulated_linear_scaling_min_radius`](super::NavigatorConfig::regulated_linear_scaling_min_radius)).
    pub swing: f64,
    /// The speed (m/s) the corners do not slow the robot below
    /// ([`min_approach_linear_velocity`](super::NavigatorConfig::min_approach_linear_velocity)).
    pub min_speed: f64,
    /// The plan's time step (s).
    pub dt: f64,
    /// How far ahead in time it plans (s).
    pub horizon_time: f64,
    /// How far along the path it looks (m).
    pub horizon_distance: f64,
    /// How much earlier and later (s) than predicted a mover may be anywhere: the plan keeps
    /// clear of each place it comes to over that much longer, so a robot a little slower than
    /// planned is still clear.
    pub time_margin: f64,
}

/// Most speed levels of the search; a robot with more is planned with a longer `dt`.
const MAX_LEVELS: usize = 48;
/// Fewest speed levels; a robot with fewer is planned speeding up more slowly than it can.
const MIN_LEVELS: usize = 8;
/// Most arc units along the path (at most 20 MB of search state).
const MAX_UNITS: usize = 50_000;

/// The search's reusable buffers (see the [module docs](self)).
#[derive(Clone, Debug, Default)]
pub struct SpeedPlanner {
    /// Per half step and path bin, whether a mover is too close.
    occupied: Vec<bool>,
    /// The states of the current and the next step: (arc in units, speed level, first level).
    frontier: Vec<(u32, u8, u8)>,
    next: Vec<(u32, u8, u8)>,
    /// Per (arc unit, level): the step stamp it was last reached at and its index in `next`.
    seen: Vec<(u32, u32)>,
    stamp: u32,
}

impl SpeedPlanner {
    /// The speed limit (m/s) the plan asks for now, for a robot at the start of `path` driving
    /// at `v0`; `None` when it may speed up as it likes: no mover's predicted walk touches the
    /// path within the horizon, the fastest way on is clear, or no plan keeps clear of them
    /// (then the DWA's own prediction is all there is). `to_goal`: the path ends at the goal,
    /// where the robot must stop. `standing`: how long (s) the robot cannot drive on yet (it
    /// turns toward the path first).
    pub fn plan(
        &mut self,
        path: &[(f64, f64)],
        v0: f64,
        standing: f64,
        to_goal: bool,
        movers: &[Mover],
        rule: &SpeedRule,
    ) -> Option<f64> {
        if movers.is_empty() || path.len() < 2 || !(rule.max_speed > 0.0 && rule.max_accel > 0.0) {
            return None;
        }
        let line = Polyline::new(path.to_vec());
        let length = line.length().min(rule.horizon_distance);
        // Speed levels dv apart; one level per step of dt at full acceleration.
        let levels = ((rule.max_speed / (rule.max_accel * rule.dt)).ceil() as usize)
            .clamp(MIN_LEVELS, MAX_LEVELS);
        let dv = rule.max_speed / levels as f64;
        let dt = (dv / rule.max_accel).max(rule.dt);
        let steps = (rule.horizon_time / dt).ceil().clamp(1.0, 400.0) as usize;
        // Arc units: what one level covers in half a step, so every move is a whole number.
        let unit = dv * dt / 2.0;
        let units = (length / unit).floor() as usize;
        // A path this finely resolved would cost too much memory per cycle: not planned.
        if units == 0 || units > MAX_UNITS {
            return None;
        }
        // Occupancy on bins of `bin` m, at every half step.
        let bin = (0.25 * rule.clearance).clamp(0.02, 0.1).max(unit);
        let bins = (length / bin).floor() as usize + 1;
        let half_steps = 2 * steps + 1;
        self.occupied.clear();
        self.occupied.resize(half_steps * bins, false);
        let points: Vec<(f64, f64)> = (0..bins).map(|i| line.point_at(i as f64 * bin)).collect();
        let mut last_touched = None;
        for h in 0..half_steps {
            let t = h as f64 * dt / 2.0;
            for m in movers {
                let (a, b) = m.reach(t);
                let reach = m.radius() + rule.clearance;
                for (i, &p) in points.iter().enumerate() {
                    if point_segment_distance(p, a, b) < reach {
                        self.occupied[h * bins + i] = true;
                        last_touched = Some(last_touched.map_or(i, |l: usize| l.max(i)));
                    }
                }
            }
        }
        let last_touched = last_touched?;
        // Widened in time by `time_margin` either way.
        let widen = (rule.time_margin.max(0.0) / (dt / 2.0)).round() as usize;
        if widen > 0 {
            for i in 0..bins {
                let column: Vec<bool> = (0..half_steps)
                    .map(|h| self.occupied[h * bins + i])
                    .collect();
                for h in 0..half_steps {
                    let lo = h.saturating_sub(widen);
                    let hi = (h + widen).min(half_steps - 1);
                    self.occupied[h * bins + i] = column[lo..=hi].iter().any(|&o| o);
                }
            }
        }
        // Past every touched bin, or at the end of what is looked at.
        let goal_units = (((last_touched + 1) as f64 * bin) / unit).ceil() as u32;
        let goal_units = goal_units.min(units as u32);
        // The speed schedule: the corners ahead and, at the goal, a stop. A corner farther than
        // braking from `max_speed` beyond what is looked at never caps it.
        let binding = length + braking_distance(rule.max_speed, rule.max_accel);
        let vertices: Vec<(f64, f64)> = (1..path.len() - 1)
            .take_while(|&i| line.arc_at_vertex(i) < binding)
            .map(|i| {
                let v = corner_speed(
                    turn_angle(path[i - 1], path[i], path[i + 1]),
                    rule.max_yaw_rate,
                    rule.swing,
                );
                (line.arc_at_vertex(i), v)
            })
            .collect();
        let cap_at = |s: f64| -> u8 {
            let mut cap = rule.max_speed;
            for &(at, v) in &vertices {
                if at >= s {
                    cap = cap.min(approach_speed(at - s, v, rule.max_accel));
                }
            }
            if to_goal {
                cap = cap.min(approach_speed(line.length() - s, 0.0, rule.max_accel));
            }
            let cap = cap.max(rule.min_speed.min(rule.max_speed));
            ((cap / dv + 1e-9).floor() as usize).min(levels) as u8
        };
        let caps: Vec<u8> = (0..=units).map(|u| cap_at(u as f64 * unit)).collect();
        let occupied = |h: usize, u: u32| -> bool {
            let i = ((u as f64 * unit) / bin).round() as usize;
            self.occupied[h * bins + i.min(bins - 1)]
        };
        let n0 = ((v0.max(0.0) / dv).round() as usize).min(levels) as u8;

        // Breadth-first over the steps; each state keeps the speed level of its first step
        // (the highest of the ways that reach it).
        let width = levels + 1;
        self.seen.clear();
        self.seen.resize((units + 1) * width, (0, 0));
        self.frontier.clear();
        self.frontier.push((0, n0, u8::MAX));
        let mut arrived: Option<u8> = None;
        for k in 0..steps {
            self.stamp = self.stamp.wrapping_add(1).max(1);
            self.next.clear();
            for idx in 0..self.frontier.len() {
                let (u, n, first) = self.frontier[idx];
                let lo = n.saturating_sub(1);
                let hi = if (k as f64) * dt < standing {
                    0
                } else {
                    n.saturating_add(1).min(levels as u8)
                };
                for n1 in lo..=hi {
                    let u1 = u + n as u32 + n1 as u32;
                    let u1c = u1.min(units as u32);
                    if n1 > caps[u1c as usize] {
                        continue;
                    }
                    let u_mid = (u + (u1 - u) / 2).min(units as u32);
                    if occupied(2 * k + 1, u_mid) || occupied(2 * k + 2, u1c) {
                        continue;
                    }
                    let first = if k == 0 { n1 } else { first };
                    if u1 >= goal_units {
                        arrived = Some(arrived.map_or(first, |a| a.max(first)));
                        continue;
                    }
                    let cell = u1 as usize * width + n1 as usize;
                    let (stamp, at) = self.seen[cell];
                    if stamp == self.stamp {
                        let e = &mut self.next[at as usize];
                        e.2 = e.2.max(first);
                    } else {
                        self.seen[cell] = (self.stamp, self.next.len() as u32);
                        self.next.push((u1, n1, first));
                    }
                }
            }
            if arrived.is_some() {
                break;
            }
            std::mem::swap(&mut self.frontier, &mut self.next);
            if self.frontier.is_empty() {
                break;
            }
        }
        match arrived {
            Some(first) if first > n0 || first as usize == levels => None,
            Some(first) if first == n0 => Some(v0.max(0.0)),
            Some(first) => Some(first as f64 * dv),
            // No way past within the horizon: brake to stand at the farthest place kept clear
            // all through it.
            None => {
                let Some(&(u, _, _)) = self
                    .frontier
                    .iter()
                    .filter(|&&(_, n, _)| n == 0)
                    .max_by_key(|&&(u, _, _)| u)
                else {
                    // Every way meets a mover: the DWA's own prediction decides.
                    return None;
                };
                // Three bins short, braking at 80%: the robot follows a limit a cycle late.
                let room = (u as f64 * unit - 3.0 * bin).max(0.0);
                Some(approach_speed(room, 0.0, 0.8 * rule.max_accel))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::crossing::Patrol;

    const RULE: SpeedRule = SpeedRule {
        clearance: 0.2,
        max_speed: 1.0,
        max_accel: 0.5,
        max_yaw_rate: 1.0,
        swing: 1.0,
        min_speed: 0.1,
        dt: 0.25,
        horizon_time: 12.0,
        horizon_distance: 10.0,
        time_margin: 0.5,
    };

    /// North along x = 2, from y = 0.
    const PATH: [(f64, f64); 2] = [(2.0, 0.0), (2.0, 9.0)];

    #[test]
    fn nothing_near_the_path_leaves_the_robot_free() {
        let mut planner = SpeedPlanner::default();
        let far = Mover::Walking {
            at: (8.0, 3.0),
            velocity: (0.0, 0.5),
            radius: 0.3,
        };
        assert_eq!(planner.plan(&PATH, 0.5, 0.0, true, &[far], &RULE), None);
        assert_eq!(planner.plan(&PATH, 0.5, 0.0, true, &[], &RULE), None);
    }

    #[test]
    fn a_walker_at_the_crossing_holds_the_robot_before_its_line() {
        // It may turn back at any time, so its line at y = 3 stays closed: the robot brakes to
        // stand before it (the line less 0.3 + 0.2 m, less three bins of 5 cm).
        let mut planner = SpeedPlanner::default();
        let walker = Mover::Walking {
            at: (2.3, 3.0),
            velocity: (0.5, 0.0),
            radius: 0.3,
        };
        let limit = planner
            .plan(&PATH, 0.5, 0.0, true, &[walker], &RULE)
            .unwrap();
        let edge = 3.0 - 0.5;
        assert!(
            limit < approach_speed(edge - 0.1, 0.0, RULE.max_accel),
            "{limit}"
        );
        assert!(
            limit > approach_speed(edge - 0.4, 0.0, 0.8 * RULE.max_accel),
            "{limit}"
        );
    }

    #[test]
    fn a_patrol_that_has_passed_lets_the_robot_go_and_one_coming_makes_it_brake() {
        let mut planner = SpeedPlanner::default();
        let patrol = |y: f64, at: f64| {
            Mover::Patrol(Patrol {
                a: (-2.0, y),
                b: (6.0, y),
                at,
                toward_b: true,
                speed: 0.5,
                radius: 0.3,
            })
        };
        // Walking away east along y = 3, 2 m past the crossing at x = 2: free.
        assert_eq!(
            planner.plan(&PATH, 0.5, 0.0, true, &[patrol(3.0, 6.0)], &RULE),
            None
        );
        // Coming from 1 m west of the crossing along y = 1.6, where the robot at full speed
        // would enter its lane after 1.1 m, 0.1 m beyond its braking distance: it brakes now,
        // to cross once the patrol has passed.
        let limit = planner.plan(&PATH, 1.0, 0.0, true, &[patrol(1.6, 3.0)], &RULE);
        assert!(limit.is_some_and(|v| v < 1.0), "{limit:?}");
    }

    #[test]
    fn a_robot_that_must_turn_first_is_planned_standing_until_then() {
        // A patrol 2.2 m west of the crossing walks toward it at 0.5 m/s: driving now, the
        // robot is across well before; after turning for 3 s, it is not, so it holds.
        let mut planner = SpeedPlanner::default();
        let patrol = Mover::Patrol(Patrol {
            a: (-2.0, 1.5),
            b: (6.0, 1.5),
            at: 1.8,
            toward_b: true,
            speed: 0.5,
            radius: 0.3,
        });
        assert_eq!(planner.plan(&PATH, 1.0, 0.0, true, &[patrol], &RULE), None);
        let turning = planner.plan(&PATH, 0.0, 3.0, true, &[patrol], &RULE);
        assert!(turning.is_some_and(|v| v < 1.0), "{turning:?}");
    }
}
