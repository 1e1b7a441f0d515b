//! How fast the robot may drive past places it cannot see into.
//!
//! A moving obstacle the robot has not seen may stand behind any corner: in the next room beyond
//! a door, round the end of a shelf. The sensor sees it only when it comes out, and then it may
//! be closer than the robot needs to stop. [`occlusion_speed`] caps the robot's speed so that,
//! braking now along its path, it stands still before a mover that comes out of any free cell
//! hidden from the robot, walking at [`OcclusionRule::hidden_speed`], could reach it: from speed
//! `v` the robot stops in `v / a` seconds over `v^2 / (2 a)` metres, and the nearest hidden cell
//! to that stretch of path, `h` metres from it, is `(h - contact) / u` seconds of walking away.
//! The cap is the fastest `v` with `u v / a <= h(v) - contact`. (Were the robot hit while
//! standing, a mover had walked into it.) The known map is what hides; cells
//! out of sensor range but in line of sight count as seen.
//!
//! ```
//! use fusionnav::grid::{Cell, CellState, DistanceField, OccupancyGrid};
//! use fusionnav::nav::occlusion::{occlusion_speed, OcclusionRule};
//! // 1 m cells; the robot drives east along y = 1.5 past a wall x = 4, y = 2..7 whose far side it
//! // cannot see: a mover there could come round the wall's end at (4, 2).
//! let mut known = OccupancyGrid::new(12, 8, 1.0).unwrap();
//! for y in 2..7 { known.set(Cell::new(4, y), CellState::Occupied); }
//! let rule = OcclusionRule { hidden_speed: 1.0, max_speed: 2.0, reachable: 2.0, max_accel: 0.5,
//!     contact: 0.2 };
//! let field = DistanceField::new(&known);
//! let far = occlusion_speed(&known, &field, &[(0.5, 1.5), (10.5, 1.5)], &rule);
//! let near = occlusion_speed(&known, &field, &[(3.5, 1.5), (10.5, 1.5)], &rule);
//! assert!(near < far && far < 2.0, "{near} {far}");
//! // With nothing to hide behind, only the robot's own limit is left.
//! let open = OccupancyGrid::new(12, 8, 1.0).unwrap();
//! let path = [(3.5, 1.5), (10.5, 1.5)];
//! assert_eq!(occlusion_speed(&open, &DistanceField::new(&open), &path, &rule), 2.0);
//! ```

use super::following::braking_distance;
use crate::geom::raycast::is_visible;
use crate::geom::{point_segment_distance, samples_along};
use crate::grid::{Cell, DistanceField, OccupancyGrid};

/// Settings of [`occlusion_speed`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OcclusionRule {
    /// How fast (m/s) a mover hidden from the robot may walk out toward it; 0 turns the cap off.
    pub hidden_speed: f64,
    /// The robot's fastest speed (m/s).
    pub max_speed: f64,
    /// The fastest speed (m/s) the robot can reach before the cap is next looked at (its speed
    /// and one control period's acceleration): no faster speed is checked; safe at this one,
    /// the cap is `max_speed`.
    pub reachable: f64,
    /// The robot's braking (m/s^2).
    pub max_accel: f64,
    /// How near (m) the robot's centre a mover's edge comes when they touch: the robot's radius
    /// against movers.
    pub contact: f64,
}

/// Hidden cells farther than this (m) from the path are not looked at, whatever the speeds: it
/// bounds the work of a cycle (the paper's robot, 3 m/s braking at 0.3 m/s^2, looks up to
/// 11.2 m out for a 1 m/s mover).
const MAX_REACH: f64 = 12.0;

/// A hidden cell closer than this (m, from its centre to the nearest obstacle cell's centre; or
/// one map cell, if more) to an obstacle holds no mover: a thin pocket behind clutter.
const MIN_HIDING_CLEARANCE: f64 = 0.1;

/// The fastest speed (m/s, at most `max_speed`) from which the robot at `path[0]`, braking along
/// `path`, stands still before a mover coming out of a free cell of `known` hidden from it could
/// reach it (see the [module docs](self)). Cells whose centre is out of the robot's line of
/// sight ([`is_visible`] on `known`) are hidden; a mover's edge may be half a cell nearer than
/// its cell's centre. `known_field` is `known`'s distance field (it may be capped at no less
/// than one cell and 0.1 m).
pub fn occlusion_speed(
    known: &OccupancyGrid,
    known_field: &DistanceField,
    path: &[(f64, f64)],
    rule: &OcclusionRule,
) -> f64 {
    let (u, a, v_max) = (rule.hidden_speed, rule.max_accel, rule.max_speed);
    let v_top = rule.reachable.clamp(0.0, v_max);
    let Some(&from) = path.first() else {
        return v_max;
    };
    if u <= 0.0 || a <= 0.0 || v_max <= 0.0 {
        return v_max;
    }
    let res = known.resolution();
    // The stretch of path the robot may brake over, and how far from it a hidden mover matters.
    let stretch = braking_distance(v_top, a);
    let reach = (u * v_top / a + rule.contact + res).min(MAX_REACH);
    // The path up to the stretch's end, as points every half cell: the first at or past it ends
    // them.
    let mut samples = samples_along(path, 0.5 * res, stretch);
    if let Some(k) = samples.iter().position(|&(s, _)| s >= stretch) {
        samples.truncate(k + 1);
    }
    // `nearest[k]`: the nearest hidden cell edge to the path up to sample `k`.
    let mut nearest = vec![f64::INFINITY; samples.len()];
    let (lo, hi) = samples.iter().fold(
        (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(lo, hi), &(_, q)| {
            (
                (lo.0.min(q.0), lo.1.min(q.1)),
                (hi.0.max(q.0), hi.1.max(q.1)),
            )
        },
    );
    let (x0, y0) = known.world_to_grid(lo.0 - reach, lo.1 - reach);
    let (x1, y1) = known.world_to_grid(hi.0 + reach, hi.1 + reach);
    let clamp_x = |g: f64| (g.floor().max(0.0) as i64).min(known.width() as i64 - 1);
    let clamp_y = |g: f64| (g.floor().max(0.0) as i64).min(known.height() as i64 - 1);
    let min_clearance = MIN_HIDING_CLEARANCE.max(res);
    let mut edges = vec![0.0; samples.len()];
    for y in clamp_y(y0)..=clamp_y(y1) {
        for x in clamp_x(x0)..=clamp_x(x1) {
            let cell = Cell::new(x as u32, y as u32);
            if known.is_blocked(cell) || known_field.at(cell) < min_clearance {
                continue;
            }
            // Its edge's distance to each piece of path, from the previous sample to this one.
            let c = known.cell_center(cell);
            let mut prev = samples[0].1;
            for (e, &(_, q)) in edges.iter_mut().zip(&samples) {
                *e = point_segment_distance(c, prev, q) - 0.5 * res;
                prev = q;
            }
            if edges.iter().all(|&e| e > reach) || is_visible(known, from, c, Some(cell)) {
                continue;
            }
            for (n, &e) in nearest.iter_mut().zip(&edges) {
                *n = n.min(e);
            }
        }
    }
    for k in 1..nearest.len() {
        nearest[k] = nearest[k].min(nearest[k - 1]);
    }
    // Whether the robot stops in time from `v`: the nearest hidden cell to the stretch it brakes
    // over (up to the first sample at or past its stop) is at least `u v / a + contact` away.
    let stops_in_time = |v: f64| {
        let s_stop = braking_distance(v, a);
        let k = samples
            .partition_point(|&(s, _)| s < s_stop)
            .min(samples.len() - 1);
        u * v / a <= nearest[k] - rule.contact
    };
    if stops_in_time(v_top) {
        return v_max;
    }
    let (mut ok, mut too_fast) = (0.0, v_top);
    for _ in 0..24 {
        let mid = 0.5 * (ok + too_fast);
        if stops_in_time(mid) {
            ok = mid;
        } else {
            too_fast = mid;
        }
    }
    ok
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::CellState;

    /// 1 m cells, a wall x = 4 for y = 2..7 hiding its east side from the south-west.
    fn wall() -> OccupancyGrid {
        let mut known = OccupancyGrid::new(12, 8, 1.0).unwrap();
        for y in 2..7 {
            known.set(Cell::new(4, y), CellState::Occupied);
        }
        known
    }

    fn cap(known: &OccupancyGrid, path: &[(f64, f64)], rule: &OcclusionRule) -> f64 {
        occlusion_speed(known, &DistanceField::new(known), path, rule)
    }

    const RULE: OcclusionRule = OcclusionRule {
        hidden_speed: 1.0,
        max_speed: 2.0,
        reachable: 2.0,
        max_accel: 0.5,
        contact: 0.2,
    };

    /// The nearest edge of a free cell hidden from `from` to the path `from`-`to`'s first `s`
    /// metres, by brute force.
    fn hidden_edge(known: &OccupancyGrid, from: (f64, f64), to: (f64, f64), s: f64) -> f64 {
        let len = (to.0 - from.0).hypot(to.1 - from.1);
        let k = (s / len).min(1.0);
        let end = (from.0 + k * (to.0 - from.0), from.1 + k * (to.1 - from.1));
        let mut best = f64::INFINITY;
        for y in 0..known.height() {
            for x in 0..known.width() {
                let cell = Cell::new(x, y);
                let c = known.cell_center(cell);
                if !known.is_blocked(cell) && !is_visible(known, from, c, Some(cell)) {
                    best = best.min(point_segment_distance(c, from, end) - 0.5);
                }
            }
        }
        best
    }

    #[test]
    fn from_the_cap_the_robot_stops_before_a_mover_out_of_hiding_reaches_it() {
        let (a, u, contact) = (RULE.max_accel, RULE.hidden_speed, RULE.contact);
        for from in [(1.5, 1.5), (2.5, 1.5), (3.2, 1.3), (0.5, 0.5)] {
            let to = (10.5, from.1);
            let v = cap(&wall(), &[from, to], &RULE);
            assert!(v > 0.0 && v < RULE.max_speed, "{from:?}: {v}");
            // Braking from the cap, it stops before a mover walking out of hiding reaches it;
            // a little faster, it might not, the stop rounded up to the next half cell.
            let h = hidden_edge(&wall(), from, to, braking_distance(v, a));
            assert!(u * v / a <= h - contact + 1e-9, "{from:?}: {v} {h}");
            let faster = v + 0.01;
            let h = hidden_edge(&wall(), from, to, braking_distance(faster, a) + 0.5);
            assert!(u * faster / a > h - contact, "{from:?}: {v} {h}");
        }
    }

    #[test]
    fn farther_from_the_corner_or_with_slower_movers_the_robot_may_go_faster() {
        let near = cap(&wall(), &[(2.5, 1.5), (10.5, 1.5)], &RULE);
        let far = cap(&wall(), &[(0.5, 0.5), (10.5, 0.5)], &RULE);
        let slow = OcclusionRule {
            hidden_speed: 0.5,
            ..RULE
        };
        let calm = cap(&wall(), &[(2.5, 1.5), (10.5, 1.5)], &slow);
        assert!(near < far && near < calm, "{near} {far} {calm}");
        let off = OcclusionRule {
            hidden_speed: 0.0,
            ..RULE
        };
        assert_eq!(cap(&wall(), &[(2.5, 1.5)], &off), 2.0);
    }

    #[test]
    fn a_pocket_too_thin_for_a_mover_hides_none() {
        // 0.05 m cells, a solid block over the north-east quarter (nothing behind it) with a
        // hole inside: one free cell holds nothing, three by three cells may hold a mover.
        let block = |hole: u32| {
            let mut known = OccupancyGrid::new(40, 40, 0.05).unwrap();
            for x in 20..40u32 {
                for y in 20..40u32 {
                    if x.abs_diff(25) > hole / 2 || y.abs_diff(25) > hole / 2 {
                        known.set(Cell::new(x, y), CellState::Occupied);
                    }
                }
            }
            known
        };
        let rule = OcclusionRule {
            hidden_speed: 1.0,
            max_speed: 0.5,
            reachable: 0.5,
            max_accel: 0.5,
            contact: 0.2,
        };
        let path = [(0.2, 0.5), (1.8, 0.5)];
        assert!(!block(1).is_blocked(Cell::new(25, 25)));
        assert_eq!(cap(&block(1), &path, &rule), 0.5);
        assert!(cap(&block(3), &path, &rule) < 0.5);
    }
}
