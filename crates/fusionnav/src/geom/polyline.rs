//! A path polyline in world metres with arc lengths, and where the robot is along it.

use crate::geom::{closest_on_segment, dist2, Point};

/// A polyline with cumulative arc lengths.
///
/// ```
/// use fusionnav::nav::Polyline;
/// let p = Polyline::new(vec![(0.0, 0.0), (3.0, 0.0), (3.0, 4.0)]);
/// assert_eq!(p.length(), 7.0);
/// assert_eq!(p.point_at(5.0), (3.0, 2.0));
/// let (seg, s) = p.project((1.0, 1.0), 0, f64::INFINITY);
/// assert_eq!((seg, s), (0, 1.0));
/// ```
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Polyline {
    points: Vec<Point>,
    cum: Vec<f64>,
}

impl Polyline {
    /// The polyline through these points (consecutive duplicates kept; they have zero length).
    pub fn new(points: Vec<Point>) -> Self {
        let mut cum = Vec::with_capacity(points.len());
        let mut s = 0.0;
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                let q = points[i - 1];
                s += (p.0 - q.0).hypot(p.1 - q.1);
            }
            cum.push(s);
        }
        Self { points, cum }
    }

    /// The vertices.
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// Total length, m.
    pub fn length(&self) -> f64 {
        self.cum.last().copied().unwrap_or(0.0)
    }

    /// Arc length at vertex `i`.
    pub fn arc_at_vertex(&self, i: usize) -> f64 {
        self.cum.get(i).copied().unwrap_or_else(|| self.length())
    }

    /// The point at arc length `s` (clamped to the ends). An empty polyline gives (0, 0).
    pub fn point_at(&self, s: f64) -> Point {
        let n = self.points.len();
        if n == 0 {
            return (0.0, 0.0);
        }
        if s.is_nan() || s <= 0.0 {
            return self.points[0];
        }
        if s >= self.length() {
            return self.points[n - 1];
        }
        let i = self.cum.partition_point(|&c| c <= s).clamp(1, n - 1);
        let (a, b) = (self.points[i - 1], self.points[i]);
        let len = self.cum[i] - self.cum[i - 1];
        if len <= 0.0 {
            return b;
        }
        let f = (s - self.cum[i - 1]) / len;
        (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1))
    }

    /// The nearest point of the polyline to `p` among the segments from `from_segment` on whose
    /// start lies at arc length `max_arc` or less (so a path that doubles back near itself is not
    /// short-cut): `(segment, arc length)`. Ties go to the earlier segment. A polyline of fewer
    /// than two points gives `(0, 0)`.
    pub fn project(&self, p: Point, from_segment: usize, max_arc: f64) -> (usize, f64) {
        let n = self.points.len();
        if n < 2 {
            return (0, 0.0);
        }
        let first = from_segment.min(n - 2);
        let limit = max_arc.max(self.cum[first]);
        let mut best = (first, self.cum[first], f64::INFINITY);
        for i in first..n - 1 {
            if self.cum[i] > limit {
                break;
            }
            let (a, b) = (self.points[i], self.points[i + 1]);
            let (f, q) = closest_on_segment(p, a, b);
            let d2 = dist2(p, q);
            if d2 < best.2 {
                best = (i, self.cum[i] + f * dist2(a, b).sqrt(), d2);
            }
        }
        (best.0, best.1)
    }

    /// The part of the polyline from arc length `s` (starting at the point there) to the end,
    /// written into `out` (cleared first).
    pub fn remaining_from(&self, segment: usize, s: f64, out: &mut Vec<Point>) {
        out.clear();
        if self.points.is_empty() {
            return;
        }
        out.push(self.point_at(s));
        let start = (segment + 1).min(self.points.len());
        out.extend_from_slice(&self.points[start..]);
    }
}

/// Points along the polyline `path` every `step` metres (each segment split evenly, its end the
/// next one's start) up to `limit`, and its last point: (arc length, point).
///
/// ```
/// use fusionnav::geom::samples_along;
/// let pts = samples_along(&[(0.0, 0.0), (1.0, 0.0)], 0.5, f64::INFINITY);
/// assert_eq!(pts, vec![(0.0, (0.0, 0.0)), (0.5, (0.5, 0.0)), (1.0, (1.0, 0.0))]);
/// ```
pub fn samples_along(path: &[(f64, f64)], step: f64, limit: f64) -> Vec<(f64, (f64, f64))> {
    let mut out = Vec::new();
    let mut base = 0.0;
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let n = (len / step).ceil().max(1.0) as usize;
        for k in 0..n {
            let u = k as f64 / n as f64;
            out.push((
                base + u * len,
                (a.0 + u * (b.0 - a.0), a.1 + u * (b.1 - a.1)),
            ));
        }
        base += len;
        if base > limit {
            return out;
        }
    }
    if let Some(&last) = path.last() {
        out.push((base, last));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_respects_the_window() {
        // A U: out along y = 0, back along y = 1.
        let p = Polyline::new(vec![(0.0, 0.0), (10.0, 0.0), (10.0, 1.0), (0.0, 1.0)]);
        let (seg, s) = p.project((2.0, 0.9), 0, 3.0); // segment 2 starts at arc 11
        assert_eq!(seg, 0);
        assert!((s - 2.0).abs() < 1e-12);
        let (seg, s) = p.project((2.0, 0.9), 0, f64::INFINITY);
        assert_eq!(seg, 2);
        assert!((s - 19.0).abs() < 1e-12);
        // From segment 1 on, with segment 2 allowed: the far leg.
        assert_eq!(p.project((2.0, 0.9), 1, 11.0).0, 2);
        assert_eq!(p.project((9.0, 0.2), 1, 10.5).0, 1);
        let mut out = Vec::new();
        p.remaining_from(1, 10.5, &mut out);
        assert_eq!(out, vec![(10.0, 0.5), (10.0, 1.0), (0.0, 1.0)]);
    }

    #[test]
    fn degenerate_polylines() {
        let p = Polyline::new(vec![(1.0, 1.0)]);
        assert_eq!(p.project((5.0, 5.0), 3, 1.0), (0, 0.0));
        assert_eq!(p.point_at(3.0), (1.0, 1.0));
        assert_eq!(Polyline::default().point_at(1.0), (0.0, 0.0));
    }
}
