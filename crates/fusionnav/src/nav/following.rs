//! Following the global path without orbiting (the robust profile): when to switch to the next
//! key node, how fast to go so that the robot can stop at the goal and turn at corners, and when
//! to rotate in place first.
//!
//! The paper switches sub-goals only inside `d_th` (eq. 31). A robot that comes in fast (Table 8's
//! robot needs 15 m to stop from 3 m/s) cannot turn inside `d_th` and circles the node. Here:
//! - **Switching** ([`passed_node`], [`segment_is_clear`]): the robot also moves on when it has
//!   passed the current node (it is beyond the line through the node perpendicular to the path
//!   segment arriving there), or when the node after it is in line of sight with the DWA's
//!   collision radius of room and the current one is within reach (`lookahead`).
//! - **Speed schedule** ([`approach_speed`], [`corner_speed`]): the speed cap is the speed from
//!   which the robot can still brake to the target speed at the target, `sqrt(v_t^2 + 2 a d)`,
//!   for the goal (`v_t = 0`) and for the current corner (`v_t` the speed at which a turn of the
//!   corner's angle at `max_yaw_rate` swings out at most `regulated_linear_scaling_min_radius`),
//!   never below `min_approach_linear_velocity`.
//! - **Rotate in place** ([`heading_error`]): while the sub-goal lies more than
//!   `angular_dist_threshold_deg` off the robot's heading, the speed cap is 0, so the DWA brakes
//!   and turns on the spot; it drives again once the error is below a third of the threshold.
//!   Not in a tracked mover's lane, where a patrol would come back to it: there the navigator
//!   keeps it going (see [`crossing`](super::crossing)).
//! - **Yield outside a mover's lane** ([`lane_exit`]): a robot that stands (or the DWA braked)
//!   on the line a tracked mover walks along, ahead of it, drives to the nearer clear side of
//!   that lane first (by any arc, no rotating in place), instead of waiting inside it.
//!
//! ```
//! use fusionnav::nav::following::{approach_speed, corner_speed, passed_node};
//! // 15 m from the goal at 0.3 m/s^2: at most 3 m/s.
//! assert!((approach_speed(15.0, 0.0, 0.3) - 3.0).abs() < 1e-12);
//! // A right-angle corner at 40 deg/s, 0.9 m swing-out allowed: about 0.63 m/s.
//! assert!((corner_speed(90f64.to_radians(), 40f64.to_radians(), 0.9) - 0.628).abs() < 1e-3);
//! // Path segment (0,0) -> (5,0): the robot at (5.2, 1) has passed the node (5, 0).
//! assert!(passed_node((0.0, 0.0), (5.0, 0.0), (5.2, 1.0)));
//! assert!(!passed_node((0.0, 0.0), (5.0, 0.0), (4.8, 1.0)));
//! ```

use crate::grid::{Cell, DistanceField, OccupancyGrid};
use crate::local::{normalize_angle, Circle, Pose};

/// Whether `pos` lies beyond the line through `node` perpendicular to the segment `prev -> node`.
pub fn passed_node(prev: (f64, f64), node: (f64, f64), pos: (f64, f64)) -> bool {
    let (ex, ey) = (node.0 - prev.0, node.1 - prev.1);
    if ex == 0.0 && ey == 0.0 {
        return false;
    }
    (pos.0 - node.0) * ex + (pos.1 - node.1) * ey > 0.0
}

/// Whether every point of the segment `a -> b` keeps at least `radius` (m) from the known
/// obstacles of `field` (the distance field of `grid`), sampled every half cell; off the map is
/// not clear.
pub fn segment_is_clear(
    field: &DistanceField,
    grid: &OccupancyGrid,
    a: (f64, f64),
    b: (f64, f64),
    radius: f64,
) -> bool {
    let len = (b.0 - a.0).hypot(b.1 - a.1);
    let n = ((len / (0.5 * grid.resolution())).ceil() as usize).max(1);
    (0..=n).all(|i| {
        let s = i as f64 / n as f64;
        let (gx, gy) = grid.world_to_grid(a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1));
        field.at_grid_point(gx, gy).is_some_and(|d| d >= radius)
    })
}

/// Moves `p` up the distance field's gradient (steps of one cell of `grid`) until it keeps
/// `clearance` (m) from the known obstacles, for at most `max_shift` metres; where the field has
/// no slope or the point leaves the map, the last good point. Key nodes and path points sit on
/// obstacle corners (a grid path hugs them); the DWA, which keeps its collision radius, can
/// reach the pushed point where it could not reach the corner.
///
/// ```
/// use fusionnav::grid::{Cell, CellState, DistanceField, OccupancyGrid};
/// use fusionnav::nav::following::push_clear;
/// let mut grid = OccupancyGrid::new(40, 40, 0.1).unwrap();
/// for x in 0..40 { grid.set(Cell::new(x, 20), CellState::Occupied); } // a wall at y = 2.05
/// let field = DistanceField::new(&grid);
/// let p = push_clear(&field, &grid, (2.0, 1.8), 0.6, 1.0);
/// let (gx, gy) = grid.world_to_grid(p.0, p.1);
/// assert!(field.at_grid_point(gx, gy).unwrap() >= 0.6); // the cell it lands in is clear
/// assert!(p.1 < 1.8 && p.0 == 2.0); // straight away from the wall
/// ```
pub fn push_clear(
    field: &DistanceField,
    grid: &OccupancyGrid,
    p: (f64, f64),
    clearance: f64,
    max_shift: f64,
) -> (f64, f64) {
    let res = grid.resolution();
    let at = |q: (f64, f64)| {
        let (gx, gy) = grid.world_to_grid(q.0, q.1);
        field.at_grid_point(gx, gy)
    };
    let mut q = p;
    let steps = (max_shift / res).ceil() as usize;
    for _ in 0..steps {
        let Some(d) = at(q) else { break };
        if d >= clearance {
            break;
        }
        let diff = |dx: f64, dy: f64| {
            let a = at((q.0 + dx, q.1 + dy)).unwrap_or(0.0);
            let b = at((q.0 - dx, q.1 - dy)).unwrap_or(0.0);
            a - b
        };
        let (gx, gy) = (diff(res, 0.0), diff(0.0, res));
        let norm = gx.hypot(gy);
        if norm <= 1e-12 {
            break;
        }
        let next = (q.0 + res * gx / norm, q.1 + res * gy / norm);
        match at(next) {
            Some(dn) if dn >= d => q = next,
            _ => break,
        }
    }
    q
}

/// The point to drive to for the path point `raw`: `raw` pushed off the obstacles by
/// [`push_clear`] (`clearance`, `max_shift`) or `raw` itself, the first of the two (`pushed_first`
/// says which) to which the straight way from `pos` keeps `radius`; `None` when neither is
/// reachable. A key node on an obstacle corner needs the push; a point of the path along a
/// passage narrower than `2 clearance` does not: the push moves it out of the passage along its
/// axis (up the distance field's slope) or toward a wall's end, where the robot in the passage
/// cannot reach it.
#[allow(clippy::too_many_arguments)]
pub fn reachable_point(
    field: &DistanceField,
    grid: &OccupancyGrid,
    pos: (f64, f64),
    raw: (f64, f64),
    radius: f64,
    clearance: f64,
    max_shift: f64,
    pushed_first: bool,
) -> Option<(f64, f64)> {
    let pushed = push_clear(field, grid, raw, clearance, max_shift);
    let order = if pushed_first {
        [pushed, raw]
    } else {
        [raw, pushed]
    };
    order
        .into_iter()
        .find(|&q| segment_is_clear(field, grid, pos, q, radius))
}

/// The largest clearance (m) that a robot centre anywhere in map cell `cell` of `known` can have:
/// the largest value of `field` (the distance field of the local map `fine`, which splits each
/// map cell into fine cells) over the fine cells inside it; 0 when none of them is on `fine`.
/// Below the DWA's collision radius, no rollout pose may lie in the cell (the DWA reads the
/// clearance of the fine cell containing a pose), so a path through it cannot be driven, however
/// the costmap the path was planned on rates the cell.
///
/// ```
/// use fusionnav::grid::{Cell, CellState, DistanceField, OccupancyGrid};
/// use fusionnav::nav::following::cell_clearance;
/// // 1 m map cells, 0.1 m local cells; an obstacle row at y = 2 leaves rows 0-1 free.
/// let mut known = OccupancyGrid::new(4, 3, 1.0).unwrap();
/// let mut fine = OccupancyGrid::new(40, 30, 0.1).unwrap();
/// for x in 0..40 { for y in 20..30 { fine.set(Cell::new(x, y), CellState::Occupied); } }
/// let field = DistanceField::new(&fine);
/// // From the lowest fine centres of row 1 (y = 1.05) to the obstacles' (y = 2.05): 1 m; row 0 2 m.
/// assert!((cell_clearance(&field, &fine, &known, Cell::new(1, 1)) - 1.0).abs() < 1e-9);
/// assert!((cell_clearance(&field, &fine, &known, Cell::new(1, 0)) - 2.0).abs() < 1e-9);
/// ```
pub fn cell_clearance(
    field: &DistanceField,
    fine: &OccupancyGrid,
    known: &OccupancyGrid,
    cell: Cell,
) -> f64 {
    let res = known.resolution();
    let k = (res / fine.resolution()).round().max(1.0) as u32;
    let l = res / k as f64;
    let (cx, cy) = known.cell_center(cell);
    let (x0, y0) = (cx - 0.5 * res, cy - 0.5 * res);
    let mut best: f64 = 0.0;
    for j in 0..k {
        for i in 0..k {
            let (wx, wy) = (x0 + (i as f64 + 0.5) * l, y0 + (j as f64 + 0.5) * l);
            let (gx, gy) = fine.world_to_grid(wx, wy);
            if let Some(d) = field.at_grid_point(gx, gy) {
                best = best.max(d);
            }
        }
    }
    best
}

/// The highest speed (m/s) from which braking at `accel` reaches `v_target` within `distance`:
/// `sqrt(v_target^2 + 2 accel distance)`.
pub fn approach_speed(distance: f64, v_target: f64, accel: f64) -> f64 {
    (v_target * v_target + 2.0 * accel * distance.max(0.0)).sqrt()
}

/// The distance (m) braking at `accel` takes to stop from `v`: `v^2 / (2 accel)`, the inverse of
/// [`approach_speed`] to a standstill.
///
/// ```
/// use fusionnav::nav::following::{approach_speed, braking_distance};
/// assert!((braking_distance(approach_speed(2.0, 0.0, 0.3), 0.3) - 2.0).abs() < 1e-12);
/// ```
pub fn braking_distance(v: f64, accel: f64) -> f64 {
    v * v / (2.0 * accel.max(1e-9))
}

/// The speed (m/s) at which turning by `angle` (rad) at `max_yaw_rate` (rad/s) swings out at most
/// `swing` metres: the arc of radius `v / max_yaw_rate` leaves the line by `r (1 - cos angle)`.
/// Unbounded (`f64::INFINITY`) for a straight continuation.
pub fn corner_speed(angle: f64, max_yaw_rate: f64, swing: f64) -> f64 {
    let bend = 1.0 - angle.abs().min(std::f64::consts::PI / 2.0).cos();
    if bend <= 1e-12 {
        f64::INFINITY
    } else {
        max_yaw_rate * swing / bend
    }
}

/// The turn (rad, in `[0, pi]`) at `b` of the polyline `a -> b -> c`; 0 when a segment is empty.
pub fn turn_angle(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    let (ux, uy) = (b.0 - a.0, b.1 - a.1);
    let (vx, vy) = (c.0 - b.0, c.1 - b.1);
    if (ux == 0.0 && uy == 0.0) || (vx == 0.0 && vy == 0.0) {
        return 0.0;
    }
    normalize_angle(vy.atan2(vx) - uy.atan2(ux)).abs()
}

/// The angle (rad, in `[0, pi]`) between the robot's heading and the direction to `target`.
pub fn heading_error(pose: Pose, target: (f64, f64)) -> f64 {
    let (dx, dy) = (target.0 - pose.x, target.1 - pose.y);
    if dx == 0.0 && dy == 0.0 {
        return 0.0;
    }
    normalize_angle(dy.atan2(dx) - pose.theta).abs()
}

/// Settings of [`lane_exit`], from the DWA's values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneRule {
    /// The DWA's collision radius (m): the way out keeps it from the known obstacles.
    pub collision_radius: f64,
    /// The DWA's collision radius against movers (m,
    /// [`DwaConfig::mover_radius`](crate::local::DwaConfig::mover_radius)): the lane's half
    /// width is the mover's radius plus this plus `margin`.
    pub mover_radius: f64,
    /// Extra half width of the lane (m).
    pub margin: f64,
    /// A mover that is not a patrol counts when it reaches the robot within this time (s).
    pub warn_time: f64,
    /// Slowest speed (m/s) of a tracked obstacle that counts as moving.
    pub min_speed: f64,
    /// The robot's acceleration (m/s^2) and yaw rate (rad/s), for the time it needs to get out.
    pub max_accel: f64,
    /// See `max_accel`.
    pub max_yaw_rate: f64,
}

/// The yield rule of the robust profile: the point just outside the lane of the most urgent
/// tracked mover whose lane the robot at `pose` stands in, or `None` when it
/// stands in none (or has no way out, below).
///
/// A mover's lane is the strip along its velocity, `radius + mover_radius + margin` to
/// each side of its line. The robot yields when it stands inside the narrower strip the DWA
/// keeps clear of the mover (`radius + mover_radius`, no margin) ahead of the mover (or beside
/// its disc) and the mover's disc gets there within `warn_time` at constant velocity; on the
/// margin it stays put (the mover passes it by), so that a robot waiting at a lane's edge is not
/// sent back and forth. The exit lies beyond the lane's nearer edge by half the collision
/// radius (at least a cell), or
/// beyond the other edge when the nearer is not reachable in a straight line (keeping the
/// collision radius, or the clearance the robot has where it stands); a point in another
/// mover's lane is no exit. When neither side can be reached before the mover (turning toward
/// it at `max_yaw_rate`, then driving from a standstill at `max_accel`), the robot runs ahead of
/// the mover along its lane instead, if the mover cannot close the gap while the robot turns and
/// speeds up to its speed and the way is clear.
///
/// ```
/// use fusionnav::grid::{DistanceField, OccupancyGrid};
/// use fusionnav::local::Circle;
/// use fusionnav::local::Pose;
/// use fusionnav::nav::following::{lane_exit, LaneRule};
/// let grid = OccupancyGrid::new(100, 100, 0.1).unwrap();
/// let field = DistanceField::new(&grid);
/// let rule = LaneRule {
///     collision_radius: 0.2, mover_radius: 0.2, margin: 0.1, warn_time: 6.0, min_speed: 0.05,
///     max_accel: 1.0, max_yaw_rate: 2.0,
/// };
/// // A mover 3 m west walking east at 1 m/s; the robot stands 0.1 m north of its line, facing
/// // east: turning north (0.8 s) and driving 0.6 m (1.1 s) beats the mover (2.4 s).
/// let mover = [Circle::new(2.0, 5.0, 0.3).with_velocity(1.0, 0.0)];
/// let exit = lane_exit(&field, &grid, Pose::new(5.0, 5.1, 0.0), &mover, &rule).unwrap();
/// assert!((exit.0 - 5.0).abs() < 1e-9 && exit.1 > 5.6); // steps north, out of the lane
/// // Turning at 1 rad/s it would not be out in time: it runs east, ahead of the mover.
/// let slow = LaneRule { max_yaw_rate: 1.0, ..rule };
/// let run = lane_exit(&field, &grid, Pose::new(5.0, 5.1, 0.0), &mover, &slow).unwrap();
/// assert!(run.0 > 5.5 && (run.1 - 5.1).abs() < 1e-9);
/// // Behind a mover that is walking away there is nothing to yield to.
/// assert_eq!(lane_exit(&field, &grid, Pose::new(1.0, 5.1, 0.0), &mover, &rule), None);
/// ```
pub fn lane_exit(
    field: &DistanceField,
    grid: &OccupancyGrid,
    pose: Pose,
    circles: &[Circle],
    rule: &LaneRule,
) -> Option<(f64, f64)> {
    let pos = (pose.x, pose.y);
    // (time until the mover is there, across-track offset, the lane's half width, normal) of a
    // point within `margin` of the strip the DWA keeps clear of the mover.
    let in_strip =
        |o: &Circle, p: (f64, f64), margin: f64| -> Option<(f64, f64, f64, (f64, f64))> {
            let speed = o.vx.hypot(o.vy);
            if !(speed >= rule.min_speed && speed.is_finite()) {
                return None;
            }
            let (ux, uy) = (o.vx / speed, o.vy / speed);
            let (qx, qy) = (p.0 - o.x, p.1 - o.y);
            let a = qx * ux + qy * uy;
            let l = qx * (-uy) + qy * ux;
            let strip = o.radius.max(0.0) + rule.mover_radius;
            let w = strip + rule.margin;
            if l.abs() >= strip + margin {
                return None;
            }
            // Ahead of the mover (or beside its disc): the time until its disc gets there.
            if a <= -w {
                return None;
            }
            let time = (a - w).max(0.0) / speed;
            (time <= rule.warn_time).then_some((time, l, w, (-uy, ux)))
        };
    let in_lane = |o: &Circle, p: (f64, f64)| in_strip(o, p, rule.margin);
    // The robot yields once it stands inside the strip the DWA keeps clear of the mover (no
    // margin), and leaves it by the margin: standing on the lane's margin, it stays put.
    let (time, l, w, n, o) = circles
        .iter()
        .filter_map(|o| in_strip(o, pos, 0.0).map(|(t, l, w, n)| (t, l, w, n, o)))
        .min_by(|x, y| x.0.total_cmp(&y.0))?;
    // Beyond the edge by half the collision radius (at least a cell), so the robot gets out
    // with room instead of stopping on the edge.
    let step = grid.resolution().max(0.5 * rule.collision_radius);
    // Room along the way out: the collision radius, or what the robot has where it stands.
    let (gx, gy) = grid.world_to_grid(pos.0, pos.1);
    let room = field
        .at_grid_point(gx, gy)
        .map_or(rule.collision_radius, |d| d.min(rule.collision_radius));
    let side = if l >= 0.0 { 1.0 } else { -1.0 };
    // Time to face `p` from a standstill, then drive there.
    let accel = rule.max_accel.max(1e-9);
    let turn_time = |p: (f64, f64)| heading_error(pose, p) / rule.max_yaw_rate.max(1e-9);
    let exits: Vec<((f64, f64), f64)> = [side, -side]
        .into_iter()
        .filter_map(|sgn| {
            let off = sgn * (w + step) - l;
            let p = (pos.0 + off * n.0, pos.1 + off * n.1);
            let free = circles.iter().all(|o| in_lane(o, p).is_none());
            let t = turn_time(p) + (2.0 * off.abs() / accel).sqrt();
            (free && segment_is_clear(field, grid, pos, p, room)).then_some((p, t))
        })
        .collect();
    if let Some(&(p, _)) = exits.iter().find(|&&(_, t)| t <= time) {
        return Some(p);
    }
    // Ahead of the mover along its lane: far enough to match its speed with room to spare.
    let speed = o.vx.hypot(o.vy);
    let u = (o.vx / speed, o.vy / speed);
    let ahead = (pos.0 - o.x) * u.0 + (pos.1 - o.y) * u.1;
    let run = speed * speed / (2.0 * accel);
    let far = run + w + step;
    let p = (pos.0 + far * u.0, pos.1 + far * u.1);
    let closing = speed * turn_time(p) + run;
    if ahead - closing > w && segment_is_clear(field, grid, pos, p, room) {
        return Some(p);
    }
    exits.first().map(|&(p, _)| p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellState;

    /// The yield rule of a 0.2 m robot (collision radius 0.2 m against movers too, a 0.1 m
    /// margin, warned 6 s ahead, 1 m/s^2) turning at `max_yaw_rate` rad/s.
    fn test_rule(max_yaw_rate: f64) -> LaneRule {
        LaneRule {
            collision_radius: 0.2,
            mover_radius: 0.2,
            margin: 0.1,
            warn_time: 6.0,
            min_speed: 0.05,
            max_accel: 1.0,
            max_yaw_rate,
        }
    }

    #[test]
    fn with_no_way_out_to_the_side_the_robot_runs_ahead_of_the_mover_when_it_can() {
        // A corridor along y = 5 between walls at y = 4.4 and 5.6 (0.1 m cells); a mover walks
        // east along it at 0.5 m/s toward the robot.
        let mut grid = OccupancyGrid::new(100, 100, 0.1).unwrap();
        for x in 0..100 {
            grid.set(Cell::new(x, 44), CellState::Occupied);
            grid.set(Cell::new(x, 56), CellState::Occupied);
        }
        let field = DistanceField::new(&grid);
        let rule = test_rule(1.0);
        let exit = |mover_x: f64, heading: f64| {
            let mover = [Circle::new(mover_x, 5.0, 0.3).with_velocity(0.5, 0.0)];
            lane_exit(&field, &grid, Pose::new(5.0, 5.0, heading), &mover, &rule)
        };
        // Facing east, 3 m ahead of it: run east, far enough to match its speed.
        let p = exit(2.0, 0.0).expect("runs ahead");
        assert!(p.0 > 5.5 && (p.1 - 5.0).abs() < 1e-9, "{p:?}");
        // Facing west, it would close the 1.5 m gap while the robot turns round: no way out.
        assert_eq!(exit(3.5, std::f64::consts::PI), None);
        // With 3 m it can turn round and still run.
        assert!(exit(2.0, std::f64::consts::PI).is_some());
    }

    #[test]
    fn a_robot_on_the_lanes_margin_stays_put_and_one_inside_the_strip_steps_out() {
        // A mover 3 m west walking east at 1 m/s along y = 5: the DWA keeps its centre 0.5 m
        // from the robot's (0.3 + 0.2), the lane adds the 0.1 m margin.
        let grid = OccupancyGrid::new(100, 100, 0.1).unwrap();
        let field = DistanceField::new(&grid);
        let rule = test_rule(2.0);
        let mover = [Circle::new(2.0, 5.0, 0.3).with_velocity(1.0, 0.0)];
        let north = std::f64::consts::FRAC_PI_2;
        // 0.55 m off the line: on the margin, where the mover passes it by; it stays put.
        let margin = Pose::new(5.0, 5.55, north);
        assert_eq!(lane_exit(&field, &grid, margin, &mover, &rule), None);
        // 0.45 m off: inside the strip; it steps out beyond the margin.
        let inside = Pose::new(5.0, 5.45, north);
        let exit = lane_exit(&field, &grid, inside, &mover, &rule).expect("steps out");
        assert!((exit.0 - 5.0).abs() < 1e-9 && exit.1 > 5.6, "{exit:?}");
    }

    #[test]
    fn a_wall_blocks_the_line_of_sight() {
        let mut grid = OccupancyGrid::new(10, 10, 1.0).unwrap();
        for y in 0..8 {
            grid.set(Cell::new(5, y), CellState::Occupied);
        }
        let field = DistanceField::new(&grid);
        assert!(!segment_is_clear(
            &field,
            &grid,
            (2.5, 2.5),
            (8.5, 2.5),
            0.3
        ));
        assert!(segment_is_clear(&field, &grid, (2.5, 9.0), (8.5, 9.0), 0.3));
        assert!(!segment_is_clear(
            &field,
            &grid,
            (2.5, 9.0),
            (12.5, 9.0),
            0.3
        ));
    }

    #[test]
    fn a_path_point_in_a_passage_is_taken_as_it_is_and_a_node_pushed_first() {
        // 4 m x 4 m at 0.1 m: a wall along row 20 with a 1 m door (columns 15-24).
        let mut grid = OccupancyGrid::new(40, 40, 0.1).unwrap();
        for x in (0..40).filter(|x| !(15..25).contains(x)) {
            grid.set(Cell::new(x, 20), CellState::Occupied);
        }
        let field = DistanceField::new(&grid);
        let (r, clearance, shift) = (0.3, 0.8, 1.2);
        let (pos, raw) = ((2.0, 2.8), (2.0, 1.9));
        // Pushed to 0.8 m of clearance (more than the door's half width), the point just
        // below the door leaves it down the door's axis.
        let pushed = push_clear(&field, &grid, raw, clearance, shift);
        assert!(
            pushed.1 < raw.1 - 0.3 && (pushed.0 - raw.0).abs() < 0.05,
            "{pushed:?}"
        );
        let path_point = reachable_point(&field, &grid, pos, raw, r, clearance, shift, false);
        assert_eq!(path_point, Some(raw));
        let node = reachable_point(&field, &grid, pos, raw, r, clearance, shift, true);
        assert_eq!(node, Some(pushed));
        // Through the wall neither is reachable.
        let blocked = reachable_point(
            &field,
            &grid,
            (0.5, 2.8),
            (0.5, 1.0),
            r,
            clearance,
            shift,
            true,
        );
        assert_eq!(blocked, None);
    }

    #[test]
    fn corners_and_headings() {
        assert_eq!(corner_speed(0.0, 0.7, 1.0), f64::INFINITY);
        assert!(corner_speed(3.0, 0.7, 1.0) < corner_speed(0.5, 0.7, 1.0));
        let right = turn_angle((0.0, 0.0), (1.0, 0.0), (1.0, -1.0));
        assert!((right - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let e = heading_error(Pose::new(0.0, 0.0, 0.0), (-1.0, 0.0));
        assert!((e - std::f64::consts::PI).abs() < 1e-12);
    }
}
