//! Eq. 11: normalise, weight, sum, pick the best.

use super::super::critics::{CriticScores, CRITIC_COUNT};
use super::Evaluation;

/// Eq. 11 over one cycle's samples: each critic's raw score of every admissible sample is divided
/// by that critic's sum over the admissible samples (0 where the sum is not positive), multiplied
/// by the critic's weight, and the products are added into `G` (stored in each admissible
/// [`Evaluation::score`]). Returns the index and `G` of the best sample, the first one on ties;
/// `None` when no sample is admissible.
///
/// ```
/// use fusionnav::local::{dwa::evaluate, CriticScores, Evaluation, Pose, Twist};
/// let sample = |v: f64, heading: f64| Evaluation {
///     twist: Twist::new(v, 0.0), illegal: None, end: Pose::new(0.0, 0.0, 0.0),
///     clearance: 1.0, free_distance: 1.0, raw: CriticScores([v, heading, 0.0, 0.0, 0.0]), score: 0.0,
/// };
/// let mut evals = [sample(1.0, 90.0), sample(3.0, 30.0)];
/// // velocity 1/4 vs 3/4, heading 90/120 vs 30/120: heading-weighted picks the first.
/// let best = evaluate(&mut evals, &CriticScores([0.1, 1.0, 0.0, 0.0, 0.0]));
/// assert_eq!(best.map(|(i, _)| i), Some(0));
/// assert!((evals[0].score - (0.1 * 0.25 + 0.75)).abs() < 1e-12);
/// ```
pub fn evaluate(evals: &mut [Evaluation], weights: &CriticScores) -> Option<(usize, f64)> {
    let mut sums = CriticScores([0.0; CRITIC_COUNT]);
    for e in evals.iter().filter(|e| e.illegal.is_none()) {
        sums.add(&e.raw);
    }
    let mut best: Option<(usize, f64)> = None;
    for (i, e) in evals.iter_mut().enumerate() {
        if e.illegal.is_some() {
            continue;
        }
        let n = e.raw.normalised_by(&sums);
        let g = weights.0.iter().zip(n.0).map(|(w, x)| w * x).sum::<f64>();
        e.score = g;
        if best.is_none_or(|(_, s)| g > s) {
            best = Some((i, g));
        }
    }
    best
}
