//! Global-path guidance (the M-A*-DWA term): how close the rollout ends to the remaining path.

use super::{Critic, CriticKind, CycleContext, Trajectory};
use crate::geom::{closest_on_segment, dist2};

/// Scores a rollout by [`path_score`] of its end against the cycle's remaining global path.
#[derive(Clone, Debug, Default)]
pub struct PathCritic {
    path: Vec<(f64, f64)>,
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
            let p = (x, y);
            let best = path
                .windows(2)
                .map(|w| dist2(p, closest_on_segment(p, w[0], w[1]).1))
                .fold(f64::INFINITY, f64::min);
            best.sqrt()
        }
    }
}

/// Raw path score of a rollout ending at (`x`, `y`): `1 / (1 + d)` with `d` the distance to
/// `path`; 0 for an empty path.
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

impl Critic for PathCritic {
    fn kind(&self) -> CriticKind {
        CriticKind::Path
    }

    fn prepare(&mut self, cycle: &CycleContext) {
        self.path.clear();
        self.path.extend_from_slice(cycle.view.path);
    }

    fn score(&self, t: &Trajectory) -> f64 {
        path_score(t.end.x, t.end.y, &self.path)
    }

    fn clone_box(&self) -> Box<dyn Critic> {
        Box::new(self.clone())
    }
}
