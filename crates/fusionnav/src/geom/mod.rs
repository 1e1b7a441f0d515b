//! Plane geometry: world points, angles, segments, polylines with arc lengths ([`Polyline`]),
//! and the one grid raycast ([`GridRay`]).
//!
//! World points are [`Point`]s, `(x, y)` in metres in the world frame (a documented alias of a
//! tuple, so every existing `(f64, f64)` is one). Angles are radians, counter-clockwise from the
//! world +x axis.
//!
//! Every function here keeps the exact floating-point operations of the code it replaced, so
//! traces stay byte-identical; where two forms round differently (see [`angle_diff`] and
//! [`point_segment_distance`]) each says which one it is and why both exist.
//!
//! ```
//! use fusionnav::geom::{closest_on_segment, normalize_angle, point_segment_distance};
//! use std::f64::consts::PI;
//! assert_eq!(point_segment_distance((3.0, 2.0), (0.0, 0.0), (10.0, 0.0)), 2.0);
//! assert_eq!(closest_on_segment((-1.0, 1.0), (0.0, 0.0), (10.0, 0.0)), (0.0, (0.0, 0.0)));
//! assert!((normalize_angle(3.0 * PI) - PI).abs() < 1e-12);
//! ```

pub mod polyline;
pub mod raycast;

pub use polyline::{samples_along, Polyline};
pub use raycast::GridRay;

use std::f64::consts::{PI, TAU};

/// A world point `(x, y)`, metres.
pub type Point = (f64, f64);

/// The same angle wrapped into (-pi, pi]: the one angle wrap of the crate (headings, eq. 4-6's
/// integration, heading errors). Non-finite input is returned unchanged.
///
/// ```
/// use fusionnav::geom::normalize_angle;
/// use std::f64::consts::PI;
/// assert!((normalize_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// assert_eq!(normalize_angle(-PI), PI);
/// assert_eq!(normalize_angle(0.5), 0.5); // in range: unchanged, bit for bit
/// ```
pub fn normalize_angle(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    if a > -PI && a <= PI {
        return a;
    }
    let r = (a + PI).rem_euclid(TAU) - PI; // in [-pi, pi)
    if r <= -PI {
        r + TAU
    } else {
        r
    }
}

/// The signed smallest difference `a - b`, in (-pi, pi] for finite input (headings of a path's
/// segments, [`PathMetrics`](crate::global::PathMetrics)).
///
/// Not `normalize_angle(a - b)`: for `a`, `b` in [-pi, pi] this subtracts 2 pi from `a - b`
/// without rounding (Sterbenz), where [`normalize_angle`] first shifts by pi and rounds; the
/// two differ in the last bit, and each is kept where it was used so results stay identical.
///
/// ```
/// use fusionnav::geom::angle_diff;
/// use std::f64::consts::PI;
/// assert!((angle_diff(0.9 * PI, -0.9 * PI) + 0.2 * PI).abs() < 1e-12);
/// assert_eq!(angle_diff(0.25, 0.5), -0.25);
/// ```
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let mut d = (a - b) % TAU;
    if d > PI {
        d -= TAU;
    } else if d <= -PI {
        d += TAU;
    }
    d
}

/// Squared distance between two points.
///
/// ```
/// assert_eq!(fusionnav::geom::dist2((1.0, 1.0), (4.0, 5.0)), 25.0);
/// ```
#[inline]
pub fn dist2(p: Point, q: Point) -> f64 {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    dx * dx + dy * dy
}

/// The parameter `t` in [0, 1] of the point of segment `a`-`b` nearest to `p` (`a + t (b - a)`);
/// 0 for a segment of zero length.
///
/// ```
/// use fusionnav::geom::segment_parameter;
/// assert_eq!(segment_parameter((2.0, 5.0), (0.0, 0.0), (4.0, 0.0)), 0.5);
/// assert_eq!(segment_parameter((9.0, 5.0), (0.0, 0.0), (4.0, 0.0)), 1.0);
/// assert_eq!(segment_parameter((9.0, 5.0), (1.0, 1.0), (1.0, 1.0)), 0.0);
/// ```
#[inline]
pub fn segment_parameter(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The point of segment `a`-`b` nearest to `p`, with its [`segment_parameter`]: `(t, a + t (b -
/// a))`.
///
/// ```
/// use fusionnav::geom::closest_on_segment;
/// assert_eq!(closest_on_segment((2.0, 5.0), (0.0, 0.0), (4.0, 0.0)), (0.5, (2.0, 0.0)));
/// ```
#[inline]
pub fn closest_on_segment(p: Point, a: Point, b: Point) -> (f64, Point) {
    let t = segment_parameter(p, a, b);
    (t, (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)))
}

/// Distance from `p` to the segment `a`-`b`, as `hypot(p - a - t (b - a))` with `t` the
/// [`segment_parameter`] (the offset taken from `a`; [`closest_on_segment`] and [`dist2`] round
/// the other way, through the nearest point).
///
/// ```
/// use fusionnav::geom::point_segment_distance;
/// assert_eq!(point_segment_distance((-3.0, 4.0), (0.0, 0.0), (10.0, 0.0)), 5.0);
/// assert_eq!(point_segment_distance((3.0, 4.0), (0.0, 0.0), (0.0, 0.0)), 5.0);
/// ```
#[inline]
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let t = segment_parameter(p, a, b);
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_angle_range() {
        for i in -100..100 {
            let a = i as f64 * 0.37;
            let n = normalize_angle(a);
            assert!(n > -PI && n <= PI, "{a} -> {n}");
            assert!(((a - n) / TAU - ((a - n) / TAU).round()).abs() < 1e-9);
        }
        assert!(normalize_angle(f64::NAN).is_nan());
        assert_eq!(normalize_angle(f64::INFINITY), f64::INFINITY);
    }

    #[test]
    fn angle_diff_is_exact_for_headings() {
        for i in -20..=20 {
            for j in -20..=20 {
                let (a, b) = (i as f64 * PI / 20.0, j as f64 * PI / 20.0);
                let d = angle_diff(a, b);
                assert!(d > -PI && d <= PI, "{a} - {b} -> {d}");
                let raw = a - b;
                let expect = if raw > PI {
                    raw - TAU
                } else if raw <= -PI {
                    raw + TAU
                } else {
                    raw
                };
                assert_eq!(d, expect);
            }
        }
    }

    #[test]
    fn segment_distance_forms_agree_within_rounding() {
        let pts = [(0.3, -1.7), (2.0, 2.0), (-4.1, 0.2), (10.0, 3.3)];
        for &p in &pts {
            for &a in &pts {
                for &b in &pts {
                    let (_, q) = closest_on_segment(p, a, b);
                    let d = point_segment_distance(p, a, b);
                    assert!((dist2(p, q).sqrt() - d).abs() < 1e-12);
                    // The nearest point is no farther than either end.
                    assert!(d <= dist2(p, a).sqrt() + 1e-12 && d <= dist2(p, b).sqrt() + 1e-12);
                }
            }
        }
    }
}
