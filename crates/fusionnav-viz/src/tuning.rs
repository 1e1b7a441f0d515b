//! Pictures of a GA tuning run.

use crate::chart::LineChart;
use crate::palette;
use fusionnav::tune::GenerationStats;

/// The GA's best fitness so far and per generation, and the mean and worst of the generations
/// in which no individual failed (a failed run costs the penalty, which would flatten the rest).
/// The y axis covers every best value and those worst values; what lies above is clipped.
///
/// ```
/// use fusionnav::tune::GenerationStats;
/// let g = |generation, best, worst| GenerationStats {
///     generation, best, mean: (best + worst) / 2.0, worst, best_genes: vec![0.5; 3],
///     best_so_far: best, failures: 0, evaluations: 20 * (generation + 1),
/// };
/// let chart = fusionnav_viz::tuning::convergence_chart(&[g(0, 60.0, 90.0), g(1, 55.0, 80.0)], 1e6, "J");
/// assert!(chart.to_svg().contains("best"));
/// ```
pub fn convergence_chart(history: &[GenerationStats], penalty: f64, y_label: &str) -> LineChart {
    let pts = |f: fn(&GenerationStats) -> f64| -> Vec<(f64, f64)> {
        history
            .iter()
            .map(|g| (g.generation as f64, f(g)))
            .collect()
    };
    let best_lo = history.iter().map(|g| g.best).fold(f64::INFINITY, f64::min);
    let hi = history
        .iter()
        .map(|g| if g.failures == 0 { g.worst } else { g.best })
        .filter(|v| *v < penalty)
        .fold(f64::NEG_INFINITY, f64::max);
    let mut c = LineChart::new(
        format!("GA convergence ({} generations)", history.len()),
        "generation",
        y_label,
    );
    c.series("best so far", palette::GOAL, pts(|g| g.best_so_far));
    c.series("best of the generation", palette::PATH_B, pts(|g| g.best));
    // The mean and worst of a generation with a failed individual are the penalty's: not drawn.
    c.series(
        "mean (generations without failures)",
        palette::TRAJECTORY,
        pts(|g| if g.failures == 0 { g.mean } else { f64::NAN }),
    );
    c.series(
        "worst (generations without failures)",
        palette::PATH,
        pts(|g| if g.failures == 0 { g.worst } else { f64::NAN }),
    );
    if best_lo.is_finite() && hi.is_finite() && best_lo < penalty {
        let pad = ((hi - best_lo) * 0.1).max(1.0);
        c.y_range((best_lo - pad).max(0.0), hi + pad);
    }
    c
}
