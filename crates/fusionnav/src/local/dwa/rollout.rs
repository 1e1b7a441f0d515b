//! Rollouts: constant-velocity trajectories over the horizon (eq. 4-6) checked against the
//! distance field and the moving obstacles.
//!
//! A rollout holds `(v, omega)` for the horizon in `n` equal Euler steps of `h` (the same
//! positions as `n` calls of [`integrate`]) and stops at the first pose
//! that comes closer than the collision radius to a known obstacle cell (distance field), closer
//! than the collision radius against movers
//! ([`DwaConfig::mover_radius`](crate::local::DwaConfig::mover_radius)) to a moving obstacle's
//! disc, or leaves the map. The moving obstacles are checked where they are now (the paper:
//! standing still over the horizon) or, with [`LocalView::predict`], where their
//! constant-velocity prediction puts them at the time of each pose, `k h` seconds ahead.

use super::super::critics::IllegalReason;
use super::super::kinematics::{integrate, normalize_angle, Pose, Twist};
use super::super::view::{Circle, LocalView};
use crate::grid::{DistanceField, OccupancyGrid};

/// Cheap squared-distance lookups in the distance field at world points.
pub(super) struct FieldLookup<'a> {
    field: &'a DistanceField,
    ox: f64,
    oy: f64,
    cos: f64,
    sin: f64,
    inv_res: f64,
    pub(super) res2: f64,
    width: usize,
    wf: f64,
    hf: f64,
}

impl<'a> FieldLookup<'a> {
    pub(super) fn new(field: &'a DistanceField, grid: &OccupancyGrid) -> Self {
        let o = grid.origin();
        let (sin, cos) = o.yaw.sin_cos();
        let res = grid.resolution();
        Self {
            field,
            ox: o.x,
            oy: o.y,
            cos,
            sin,
            inv_res: 1.0 / res,
            res2: res * res,
            width: field.width() as usize,
            wf: field.width().min(grid.width()) as f64,
            hf: field.height().min(grid.height()) as f64,
        }
    }

    /// A world displacement in grid cell units (rotated into the grid frame).
    #[inline]
    pub(super) fn rotate(&self, dx: f64, dy: f64) -> (f64, f64) {
        (
            (self.cos * dx + self.sin * dy) * self.inv_res,
            (-self.sin * dx + self.cos * dy) * self.inv_res,
        )
    }

    /// A world point in fractional cell units.
    #[inline]
    pub(super) fn to_grid(&self, x: f64, y: f64) -> (f64, f64) {
        self.rotate(x - self.ox, y - self.oy)
    }

    /// Squared distance in cells^2 at a point in fractional cell units; `None` off the map.
    #[inline]
    fn squared_cells(&self, gx: f64, gy: f64) -> Option<f64> {
        if !(gx >= 0.0 && gy >= 0.0 && gx < self.wf && gy < self.hf) {
            return None;
        }
        let index = gy as usize * self.width + gx as usize;
        Some(self.field.squared_cells_at_index(index))
    }

    /// Squared distance (m^2) to the nearest known obstacle cell centre; `None` off the map.
    #[inline]
    pub(super) fn squared(&self, x: f64, y: f64) -> Option<f64> {
        let (gx, gy) = self.to_grid(x, y);
        self.squared_cells(gx, gy).map(|d2| d2 * self.res2)
    }
}

/// What a rollout found.
pub(super) struct RolloutResult {
    pub illegal: Option<IllegalReason>,
    pub end: Pose,
    pub clearance: f64,
    /// Margin to the (possibly escape-lowered) thresholds at the end pose.
    pub end_margin: f64,
    /// First time (s) within `mover_radius + clearance_cap` of a moving obstacle's disc.
    pub time_to_collision: f64,
    /// Time (s) of the pose that came too close to a moving obstacle (infinite when none did).
    pub hit_time: f64,
}

/// Per-cycle constants of the rollouts.
pub(super) struct RolloutCtx<'a> {
    pub lookup: FieldLookup<'a>,
    pub circles: &'a [Circle],
    pub circle_thr2: &'a [f64],
    /// `(mover_radius + radius + clearance_cap)^2` per circle: the time-to-collision zone.
    pub circle_near2: &'a [f64],
    /// Speed (m/s) per circle, `vx.hypot(vy)`, for [`Circle::squared_distance_with_speed`].
    pub circle_speed: &'a [f64],
    /// Static threshold, squared, in cells^2.
    pub static_thr2_cells: f64,
    /// Added to a mover's distance (centre to disc edge) to put it on the static collision
    /// radius' scale for the clearance: `collision_radius - mover_radius`.
    pub circle_shift: f64,
    pub start: Pose,
    /// The start in fractional cell units.
    pub g0: (f64, f64),
    pub h: f64,
    /// Move the circles along their velocities over the horizon.
    pub predict: bool,
    /// The stopping check of the predicted movers (see [`BrakeCheck`]); `None` without
    /// prediction or without a moving obstacle. Its times also follow a committed rollout on
    /// ([`Self::continuation_hit`]).
    pub check: Option<BrakeCheck>,
    /// Whether this pass applies the stopping check (off in the committed second pass).
    pub stop_check: bool,
    /// Braking now fails the stopping check: a predicted mover reaches the robot wherever it
    /// stops.
    pub committed: bool,
}

/// With prediction on, a legal rollout must also leave the robot a safe way on from its end,
/// checked against every mover's constant-velocity prediction at the same times (every `step`
/// s; a patrol's swept prediction here made the robot stop short of every lane on `nav-train`):
/// - **stop:** braking straight on from the end at `accel` until it stands, then standing for
///   `hold` seconds, it keeps the collision radius from every mover; or
/// - **pass:** driving straight on at the end's speed for `hold` seconds, clear of the known
///   obstacles and of every mover, and then the stop above: the robot may cross a mover's lane
///   ahead of it when it gets out on the far side in time, where stopping in the lane is unsafe.
///
/// Without it the robot, waiting for a mover, stops where the mover is about to pass (in its
/// lane) and is run into. When neither way is safe from the current pose and speed the robot is
/// committed, and a rollout that passes the check (one that leads out of the way) still wins;
/// when none passes, the check is dropped for the cycle and the rollouts' own checks, each
/// committed rollout's straight continuation ([`RolloutCtx::continuation_hit`]) and the escape
/// rule decide. (Dropping the check as soon as the robot was committed, as before, left a robot
/// standing on a lane's edge free to creep into the lane: on the development sets it reached
/// fewer goals, with all three methods.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct BrakeCheck {
    /// Deceleration, m/s^2 (positive).
    pub accel: f64,
    /// Standing time after the stop, s.
    pub hold: f64,
    /// Check interval, s (positive).
    pub step: f64,
    /// Check against the rollouts' prediction ([`Circle::squared_distance_at`]: a patrol may
    /// turn back) instead of the constant-velocity centre.
    pub swept: bool,
}

impl BrakeCheck {
    /// Whether braking from `pose` at speed `v` (m/s, negative when reversing), starting `t0` s
    /// from now, and then standing keeps `thr2` (m^2, squared centre distance, per circle) from
    /// every circle.
    pub(super) fn is_safe(
        &self,
        pose: Pose,
        v: f64,
        t0: f64,
        circles: &[Circle],
        thr2: &[f64],
    ) -> bool {
        let dir = v.signum();
        let v = v.abs();
        let (s, c) = pose.theta.sin_cos();
        let t_stop = v / self.accel;
        let s_stop = 0.5 * v * t_stop;
        let total = t_stop + self.hold;
        let n = (total / self.step).ceil().max(1.0) as usize;
        (1..=n).all(|i| {
            let tau = (i as f64 * self.step).min(total);
            let dist = if tau < t_stop {
                v * tau - 0.5 * self.accel * tau * tau
            } else {
                s_stop
            } * dir;
            let (x, y) = (pose.x + dist * c, pose.y + dist * s);
            !hits(circles, thr2, x, y, t0 + tau, self.swept)
        })
    }
}

/// Whether a pose at (`x`, `y`) at time `t` comes closer than `thr2` to any circle's prediction
/// (as the rollouts' own check: a hit is a squared distance below the threshold): its
/// constant-velocity centre, or with `swept` the rollouts' prediction.
#[inline]
fn hits(circles: &[Circle], thr2: &[f64], x: f64, y: f64, t: f64, swept: bool) -> bool {
    circles.iter().zip(thr2).any(|(o, &t2)| {
        let d2 = if swept {
            o.squared_distance_at(x, y, t)
        } else {
            let (ox, oy) = o.at(t);
            let (dx, dy) = (x - ox, y - oy);
            dx * dx + dy * dy
        };
        d2 < t2
    })
}

impl<'a> RolloutCtx<'a> {
    /// The per-cycle context; `circle_thr2` and `circle_near2` are filled here (escape rule:
    /// an obstacle already inside the collision radius is held to the current distance).
    /// `radius` is kept from the known obstacles, `mover_radius` from the movers' discs.
    /// Returns it with the start's clearance (m).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        view: &LocalView<'a>,
        start: Pose,
        radius: f64,
        mover_radius: f64,
        cap: f64,
        h: f64,
        brake: Option<(BrakeCheck, f64)>,
        circle_thr2: &'a mut Vec<f64>,
        circle_near2: &'a mut Vec<f64>,
        circle_speed: &'a mut Vec<f64>,
    ) -> (Self, f64) {
        let lookup = FieldLookup::new(view.field, view.grid);
        let r = radius;
        let start_static2 = lookup.squared(start.x, start.y);
        let static_thr2 = (r * r).min(start_static2.unwrap_or(f64::INFINITY));
        let mut start_clearance = start_static2.unwrap_or(0.0).sqrt();
        circle_thr2.clear();
        circle_near2.clear();
        circle_speed.clear();
        circle_speed.extend(view.dynamic.iter().map(|o| o.vx.hypot(o.vy)));
        for o in view.dynamic {
            let rad = circle_radius(o);
            let (dx, dy) = (start.x - o.x, start.y - o.y);
            let d2 = dx * dx + dy * dy;
            let reach = mover_radius + rad;
            let thr2 = if d2.is_nan() {
                f64::NEG_INFINITY
            } else {
                (reach * reach).min(d2)
            };
            circle_thr2.push(thr2);
            circle_near2.push((reach + cap).powi(2));
            if d2.is_finite() {
                start_clearance = start_clearance.min(shifted(d2.sqrt() - rad, r - mover_radius));
            }
        }
        // The stopping check, unless braking now (at the current speed `v0`) already fails it.
        let brake = brake.filter(|_| view.predict && view.dynamic.iter().any(Circle::is_moving));
        let mut ctx = RolloutCtx {
            check: brake.map(|(check, _)| check),
            stop_check: brake.is_some(),
            committed: false,
            circles: view.dynamic,
            circle_thr2,
            circle_near2,
            circle_speed,
            static_thr2_cells: static_thr2 / lookup.res2,
            circle_shift: r - mover_radius,
            g0: lookup.to_grid(start.x, start.y),
            lookup,
            start,
            h,
            predict: view.predict,
        };
        if let (Some(check), Some((_, v0))) = (ctx.check, brake) {
            if !ctx.has_safe_way(&check, start, v0, 0.0) {
                ctx.committed = true;
            }
        }
        (ctx, start_clearance)
    }

    /// Whether braking now from `pose` at speed `v` (m/s) straight on and standing keeps the
    /// collision radius from the known obstacles and from every mover as the rollouts predict
    /// it (a patrol may turn back: [`BrakeCheck::swept`]; a mover seen as a point, the clearance
    /// cap more); true without the stopping check. `thr2` is scratch.
    pub(super) fn brakes_safely(&self, pose: Pose, v: f64, thr2: &mut Vec<f64>) -> bool {
        let Some(check) = self.check else {
            return true;
        };
        let (s, c) = pose.theta.sin_cos();
        let stop = 0.5 * v * v.abs() / check.accel;
        let static_thr2 = self.static_thr2_cells * self.lookup.res2;
        // Every half cell along the way.
        let n = (2.0 * stop.abs() / self.lookup.res2.sqrt()).ceil() as usize;
        let clear = (1..=n).all(|i| {
            let d = stop * i as f64 / n as f64;
            self.lookup
                .squared(pose.x + d * c, pose.y + d * s)
                .is_some_and(|d2| d2 >= static_thr2)
        });
        let swept = BrakeCheck {
            swept: true,
            ..check
        };
        // A point (radius 0: a scan return on a body of unknown size, as the ROS nodes hand
        // them on) is held to its time-to-collision zone, a clearance cap farther.
        thr2.clear();
        thr2.extend(
            self.circles
                .iter()
                .zip(self.circle_thr2.iter().zip(self.circle_near2))
                .map(|(o, (&t2, &near2))| if circle_radius(o) > 0.0 { t2 } else { near2 }),
        );
        clear && swept.is_safe(pose, v, 0.0, self.circles, thr2)
    }

    /// Whether the robot at `pose` moving at `v` (m/s), `t0` s from now, can stop or pass safely
    /// (see [`BrakeCheck`]).
    pub(super) fn has_safe_way(&self, check: &BrakeCheck, pose: Pose, v: f64, t0: f64) -> bool {
        let (circles, thr2) = (self.circles, self.circle_thr2);
        if check.is_safe(pose, v, t0, circles, thr2) {
            return true;
        }
        if v == 0.0 {
            return false;
        }
        let (s, c) = pose.theta.sin_cos();
        let static_thr2 = self.static_thr2_cells * self.lookup.res2;
        let n = (check.hold / check.step).ceil().max(1.0) as usize;
        let clear = (1..=n).all(|i| {
            let tau = (i as f64 * check.step).min(check.hold);
            let (x, y) = (pose.x + v * tau * c, pose.y + v * tau * s);
            self.lookup
                .squared(x, y)
                .is_some_and(|d2| d2 >= static_thr2)
                && !hits(circles, thr2, x, y, t0 + tau, check.swept)
        });
        let d = v * check.hold;
        let on = Pose::new(pose.x + d * c, pose.y + d * s, pose.theta);
        clear && check.is_safe(on, v, t0 + check.hold, circles, thr2)
    }

    /// The time (s) at which the robot, going on straight from `end` (reached `t_end` s from
    /// now) at speed `v` for the stopping [`check`](Self::check)'s hold, and standing where a
    /// known obstacle stops it, first comes too close to a mover's constant-velocity
    /// prediction; infinite when it does not (or without the check). A committed rollout
    /// that keeps clear over its own horizon only because a faster mover has not caught it up
    /// yet is no way out.
    pub(super) fn continuation_hit(&self, end: Pose, v: f64, t_end: f64) -> f64 {
        let Some(check) = self.check else {
            return f64::INFINITY;
        };
        let (s, c) = end.theta.sin_cos();
        let static_thr2 = self.static_thr2_cells * self.lookup.res2;
        let n = (check.hold / check.step).ceil().max(1.0) as usize;
        let mut at = (end.x, end.y);
        let mut driving = true;
        for i in 1..=n {
            let tau = (i as f64 * check.step).min(check.hold);
            if driving {
                let next = (end.x + v * tau * c, end.y + v * tau * s);
                if self
                    .lookup
                    .squared(next.0, next.1)
                    .is_some_and(|d2| d2 >= static_thr2)
                {
                    at = next;
                } else {
                    driving = false;
                }
            }
            if hits(
                self.circles,
                self.circle_thr2,
                at.0,
                at.1,
                t_end + tau,
                check.swept,
            ) {
                return t_end + tau;
            }
        }
        f64::INFINITY
    }

    /// The time (s) at which driving at full acceleration from `v0` (up to `v_max`) while
    /// turning at `omega` first comes too close to a predicted mover (infinite when it never
    /// does over the `steps`, nor on straight at the last speed after them:
    /// [`continuation_hit`](Self::continuation_hit)), with the pose it has reached then, or
    /// `None` when it comes too close to a known obstacle or leaves the map first: the way out
    /// that no constant-speed rollout of a slow robot shows.
    pub(super) fn ramp_hit_time(
        &self,
        v0: f64,
        omega: f64,
        accel: f64,
        v_max: f64,
        steps: usize,
    ) -> Option<(f64, Pose)> {
        let h = self.h;
        let mut pose = self.start;
        let static_thr2 = self.static_thr2_cells * self.lookup.res2;
        for k in 0..steps {
            let v = (v0 + accel * h * (k + 1) as f64).min(v_max);
            pose = integrate(pose, Twist::new(v, omega), h);
            let (x, y) = (pose.x, pose.y);
            if !self
                .lookup
                .squared(x, y)
                .is_some_and(|d2| d2 >= static_thr2)
            {
                return None;
            }
            let hit = self
                .circles
                .iter()
                .zip(self.circle_thr2)
                .zip(self.circle_speed)
                .any(|((o, &thr2), &speed)| self.circle_d2(o, speed, x, y, k) < thr2);
            if hit {
                return Some((h * (k + 1) as f64, pose));
            }
        }
        let v_end = (v0 + accel * h * steps as f64).min(v_max);
        Some((self.continuation_hit(pose, v_end, h * steps as f64), pose))
    }

    /// Squared distance from (`x`, `y`) to circle `o`'s centre at rollout step `k` (0-based:
    /// time `(k + 1) h`): where it stands, or its prediction
    /// ([`Circle::squared_distance_at`]).
    #[inline]
    fn circle_d2(&self, o: &Circle, speed: f64, x: f64, y: f64, k: usize) -> f64 {
        if self.predict {
            o.squared_distance_with_speed(x, y, self.h * (k + 1) as f64, speed)
        } else {
            let (dx, dy) = (x - o.x, y - o.y);
            dx * dx + dy * dy
        }
    }

    /// Rolls (v, omega) out along `unit` (see [`unit_offsets`]), stopping at the first
    /// violation; `circle_min2` is scratch.
    pub fn run(
        &self,
        v: f64,
        omega: f64,
        unit: &[[f64; 4]],
        circle_min2: &mut [f64],
    ) -> RolloutResult {
        let (mut x, mut y) = (self.start.x, self.start.y);
        let mut min_static2 = f64::INFINITY;
        let mut last_static2 = f64::INFINITY;
        circle_min2.fill(f64::INFINITY);
        let mut illegal = None;
        let mut k_done = 0;
        let mut ttc = f64::INFINITY;
        let mut hit_time = f64::INFINITY;
        for (k, &[ux, uy, gux, guy]) in unit.iter().enumerate() {
            x = self.start.x + v * ux;
            y = self.start.y + v * uy;
            k_done = k + 1;
            let gx = self.g0.0 + v * gux;
            let gy = self.g0.1 + v * guy;
            let Some(d2) = self.lookup.squared_cells(gx, gy) else {
                illegal = Some(IllegalReason::OffMap);
                break;
            };
            if d2 < self.static_thr2_cells {
                illegal = Some(IllegalReason::Obstacle);
                last_static2 = d2;
                min_static2 = d2;
                break;
            }
            if d2 < min_static2 {
                min_static2 = d2;
            }
            last_static2 = d2;
            let mut hit = false;
            for ((((o, &thr2), &near2), m), &speed) in self
                .circles
                .iter()
                .zip(self.circle_thr2)
                .zip(self.circle_near2)
                .zip(circle_min2.iter_mut())
                .zip(self.circle_speed)
            {
                let c2 = self.circle_d2(o, speed, x, y, k);
                if c2 < *m {
                    *m = c2;
                }
                if c2 < thr2 {
                    hit = true;
                }
                if c2 < near2 && ttc.is_infinite() {
                    ttc = self.h * (k + 1) as f64;
                }
            }
            if hit {
                illegal = Some(IllegalReason::DynamicObstacle);
                hit_time = self.h * (k + 1) as f64;
                break;
            }
        }
        let end = Pose::new(
            x,
            y,
            normalize_angle(self.start.theta + omega * self.h * k_done as f64),
        );
        if let (None, Some(check), true) = (illegal, &self.check, self.stop_check) {
            let t_end = self.h * k_done as f64;
            if !self.has_safe_way(check, end, v, t_end) {
                illegal = Some(IllegalReason::DynamicObstacle);
            }
        } else if illegal.is_none() && self.committed {
            hit_time = self.continuation_hit(end, v, self.h * k_done as f64);
            if hit_time.is_finite() {
                illegal = Some(IllegalReason::DynamicObstacle);
            }
        }
        let res2 = self.lookup.res2;
        let mut clearance = (min_static2 * res2).sqrt();
        let mut end_margin = (last_static2 * res2).sqrt() - (self.static_thr2_cells * res2).sqrt();
        for (((o, &thr2), &m), &speed) in self
            .circles
            .iter()
            .zip(self.circle_thr2)
            .zip(circle_min2.iter())
            .zip(self.circle_speed)
        {
            clearance = clearance.min(shifted(m.sqrt() - circle_radius(o), self.circle_shift));
            if illegal.is_none() {
                let c2 = self.circle_d2(o, speed, x, y, k_done.saturating_sub(1));
                end_margin = end_margin.min(c2.sqrt() - thr2.sqrt());
            }
        }
        RolloutResult {
            illegal,
            end,
            clearance,
            end_margin: end_margin.max(0.0),
            time_to_collision: ttc,
            hit_time,
        }
    }
}

/// `d + shift`, and `d` itself (to the bit) when there is no shift.
#[inline]
fn shifted(d: f64, shift: f64) -> f64 {
    if shift == 0.0 {
        d
    } else {
        d + shift
    }
}

/// A circle's radius, sanitised (non-finite or negative radii count as 0).
#[inline]
pub(super) fn circle_radius(c: &Circle) -> f64 {
    if c.radius.is_finite() {
        c.radius.max(0.0)
    } else {
        0.0
    }
}

/// Unit-speed offsets of a constant-`omega` rollout from `theta0`: entry `k - 1` is
/// `h * sum_{i<k} (cos, sin)(theta0 + i omega h)` in world metres, then the same in grid cells,
/// so the pose after `k` steps at speed `v` is the start plus `v` times it (the same positions as
/// `k` calls of `integrate`). Shared by every `v` of the same `omega`, which removes the
/// step-to-step dependency chain and the world-to-grid transform from the rollouts.
pub(super) fn unit_offsets(
    theta0: f64,
    omega: f64,
    h: f64,
    steps: usize,
    lookup: &FieldLookup,
    out: &mut Vec<[f64; 4]>,
) {
    out.clear();
    let (mut s, mut c) = theta0.sin_cos();
    let (sw, cw) = (omega * h).sin_cos();
    let (mut ux, mut uy) = (0.0, 0.0);
    for _ in 0..steps {
        ux += h * c;
        uy += h * s;
        let (gx, gy) = lookup.rotate(ux, uy);
        out.push([ux, uy, gx, gy]);
        let nc = c * cw - s * sw;
        s = s * cw + c * sw;
        c = nc;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `f` of the rollouts' context on `grid` with predicted `movers`, from `start` (collision
    /// radius 0.2 m for both, cap 0.3 m, steps of 0.1 s).
    fn with_ctx<R>(
        grid: &OccupancyGrid,
        movers: &[Circle],
        start: Pose,
        brake: Option<(BrakeCheck, f64)>,
        f: impl FnOnce(&mut RolloutCtx<'_>) -> R,
    ) -> R {
        let field = DistanceField::new(grid);
        let view = LocalView::new(&field, grid)
            .with_dynamic(movers)
            .with_prediction(true);
        let (mut thr2, mut near2, mut speed) = (Vec::new(), Vec::new(), Vec::new());
        let (mut ctx, _) = RolloutCtx::new(
            &view, start, 0.2, 0.2, 0.3, 0.1, brake, &mut thr2, &mut near2, &mut speed,
        );
        f(&mut ctx)
    }

    #[test]
    fn stopping_in_an_approaching_movers_lane_is_unsafe_and_short_of_it_safe() {
        let check = BrakeCheck {
            accel: 0.5,
            hold: 2.0,
            step: 0.1,
            swept: false,
        };
        // A mover 3 m to the east of the crossing at (0, 2), walking west at 1 m/s along y = 2.
        let mover = [Circle::new(3.0, 2.0, 0.3).with_velocity(-1.0, 0.0)];
        let thr2 = [(0.2f64 + 0.3).powi(2)];
        let north = Pose::new(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        // At 1.4 m/s the robot stops 1.96 m on, at y = 1.96: in the lane when the mover passes.
        assert!(!check.is_safe(north, 1.4, 0.0, &mover, &thr2));
        // At 0.6 m/s it stops at y = 0.36, well short of the lane.
        assert!(check.is_safe(north, 0.6, 0.0, &mover, &thr2));
        // Later starts see the mover farther on: from t0 = 5 s it has passed the crossing.
        assert!(check.is_safe(north, 1.4, 5.0, &mover, &thr2));
        // A mover walking away never comes back under constant velocity.
        let away = [Circle::new(3.0, 2.0, 0.3).with_velocity(1.0, 0.0)];
        assert!(check.is_safe(north, 1.4, 0.0, &away, &thr2));
    }

    #[test]
    fn a_lane_where_stopping_is_unsafe_may_be_crossed_when_the_way_on_is_clear() {
        use crate::grid::{Cell, CellState};
        let check = BrakeCheck {
            accel: 0.5,
            hold: 2.0,
            step: 0.1,
            swept: false,
        };
        // The robot at (5, 4) drives north at 1 m/s; a mover walks west along y = 5 at 1 m/s
        // and reaches x = 5 after 3.5 s: braking stops the robot at y = 5, in its way, while
        // driving on for 2 s and then braking leaves the lane (y = 7) before it comes.
        let mover = [Circle::new(8.5, 5.0, 0.3).with_velocity(-1.0, 0.0)];
        let north = Pose::new(5.0, 4.0, std::f64::consts::FRAC_PI_2);
        let safe_way = |grid: &OccupancyGrid| {
            with_ctx(grid, &mover, north, Some((check, 1.0)), |ctx| {
                assert!(!check.is_safe(north, 1.0, 0.0, &mover, ctx.circle_thr2));
                (ctx.has_safe_way(&check, north, 1.0, 0.0), ctx.committed)
            })
        };
        let open = OccupancyGrid::new(100, 100, 0.1).unwrap();
        assert_eq!(safe_way(&open), (true, false));
        // A wall across the way on at y = 5.85: no pass, and braking is unsafe: committed.
        let mut walled = open.clone();
        for x in 0..100 {
            walled.set(Cell::new(x, 58), CellState::Occupied);
        }
        assert_eq!(safe_way(&walled), (false, true));
    }

    #[test]
    fn a_committed_robot_is_let_out_of_a_faster_movers_lane_not_ahead_along_it() {
        // The robot at (5, 5) drives east at 0.5 m/s; a mover 1.8 m behind it walks east at
        // 1 m/s along y = 5. Braking and driving on both end in its way: the robot is committed.
        let check = BrakeCheck {
            accel: 0.5,
            hold: 2.0,
            step: 0.1,
            swept: false,
        };
        let mover = [Circle::new(3.2, 5.0, 0.3).with_velocity(1.0, 0.0)];
        let east = Pose::new(5.0, 5.0, 0.0);
        let open = OccupancyGrid::new(200, 100, 0.1).unwrap();
        with_ctx(&open, &mover, east, Some((check, 0.5)), |ctx| {
            assert!(ctx.committed);
            // 1 s rollouts: on at 0.5 m/s along the lane, and turning north out of it.
            let roll = |ctx: &RolloutCtx<'_>, omega: f64| {
                let mut unit = Vec::new();
                unit_offsets(0.0, omega, 0.1, 10, &ctx.lookup, &mut unit);
                ctx.run(0.5, omega, &unit, &mut [f64::INFINITY])
            };
            let turn = std::f64::consts::FRAC_PI_2;
            // With the stopping check kept, the way out of the lane passes it and the way along
            // does not.
            assert_eq!(roll(ctx, 0.0).illegal, Some(IllegalReason::DynamicObstacle));
            assert_eq!(roll(ctx, turn).illegal, None);
            // Without it, the way along keeps clear over its own second, but the mover catches
            // it up on straight (0.5 m closer every second, within 0.5 m after 2.6 s): no way
            // out.
            ctx.stop_check = false;
            let along = roll(ctx, 0.0);
            assert_eq!(along.illegal, Some(IllegalReason::DynamicObstacle));
            assert!((along.hit_time - 2.7).abs() < 0.15, "{}", along.hit_time);
            assert_eq!(roll(ctx, turn).illegal, None);
            // Speeding up is no way out either when the robot is already at its top speed.
            let (t, _) = ctx.ramp_hit_time(0.5, 0.0, 0.5, 0.5, 10).unwrap();
            assert!(t.is_finite() && t > 1.0, "{t}");
        });
    }

    #[test]
    fn speeding_up_gets_a_standing_robot_out_of_a_movers_way_where_no_constant_speed_does() {
        // The robot stands at (5, 5) facing east; a mover 2 m behind it walks east at 1 m/s.
        // Any speed it can reach in one cycle (0.2 m/s at 2 m/s^2) is overtaken within the 3 s
        // horizon; speeding up at 2 m/s^2 keeps ahead.
        let mover = [Circle::new(3.0, 5.0, 0.3).with_velocity(1.0, 0.0)];
        // (the constant 0.2 m/s rollout's verdict, the ramp's hit time at `accel`)
        let escape = |grid: &OccupancyGrid, accel: f64| {
            with_ctx(grid, &mover, Pose::new(5.0, 5.0, 0.0), None, |ctx| {
                let mut unit = Vec::new();
                unit_offsets(0.0, 0.0, 0.1, 30, &ctx.lookup, &mut unit);
                let constant = ctx.run(0.2, 0.0, &unit, &mut [f64::INFINITY]).illegal;
                (
                    constant,
                    ctx.ramp_hit_time(0.0, 0.0, accel, 3.0, 30).map(|(t, _)| t),
                )
            })
        };
        let open = OccupancyGrid::new(200, 100, 0.1).unwrap();
        assert_eq!(
            escape(&open, 2.0),
            (Some(IllegalReason::DynamicObstacle), Some(f64::INFINITY))
        );
        // At 0.3 m/s^2 (Table 8) it is overtaken too; into a wall 1 m ahead it is no way out.
        assert!(escape(&open, 0.3).1.unwrap() < 3.0);
        let mut walled = open.clone();
        for y in 0..100 {
            walled.set(
                crate::grid::Cell::new(60, y),
                crate::grid::CellState::Occupied,
            );
        }
        assert_eq!(escape(&walled, 2.0).1, None);
    }
}
