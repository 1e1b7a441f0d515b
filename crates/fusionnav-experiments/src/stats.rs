//! Small statistics for the experiments: mean, sample standard deviation, median, the paired
//! t-test of the paper's Table 7, and the tests that one outlier cannot flip: the Wilcoxon
//! signed-rank test with its effect size, and seeded bootstrap intervals of a median.
//!
//! The t distribution's tail comes from the regularised incomplete beta function,
//! `P(|T| > t) = I_{v/(v+t^2)}(v/2, 1/2)` for `v` degrees of freedom, evaluated with the
//! continued fraction of Numerical Recipes (`betacf`, modified Lentz) and a Lanczos `ln Gamma`;
//! accurate to about 1e-12 relative, which the tests check against closed forms (1 and 2 degrees
//! of freedom) and scipy values. No dependency beyond `std`.
//!
//! ```
//! use fusionnav_experiments::stats::{mean, paired_t_test, sample_sd};
//! assert_eq!(mean(&[1.0, 2.0, 3.0]), Some(2.0));
//! assert_eq!(sample_sd(&[1.0, 2.0, 3.0]), Some(1.0));
//! let t = paired_t_test(&[1.0, 2.0, 3.0, 4.0], &[1.5, 2.4, 3.6, 4.3]).unwrap();
//! assert_eq!(t.dof, 3);
//! assert!(t.p_value < 0.05);
//! ```

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Arithmetic mean; `None` for an empty slice.
pub fn mean(xs: &[f64]) -> Option<f64> {
    (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
}

/// Sample standard deviation (divisor `n - 1`); `None` for fewer than two values.
///
/// ```
/// use fusionnav_experiments::stats::sample_sd;
/// assert!((sample_sd(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap() - 2.13808993529939).abs() < 1e-12);
/// assert_eq!(sample_sd(&[1.0]), None);
/// ```
pub fn sample_sd(xs: &[f64]) -> Option<f64> {
    if xs.len() < 2 {
        return None;
    }
    let m = mean(xs)?;
    let ss: f64 = xs.iter().map(|x| (x - m) * (x - m)).sum();
    Some((ss / (xs.len() - 1) as f64).sqrt())
}

/// Median (mean of the two middle values for an even count); `None` for an empty slice or
/// when a value is NaN.
///
/// ```
/// use fusionnav_experiments::stats::median;
/// assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
/// assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
/// assert_eq!(median(&[]), None);
/// ```
pub fn median(xs: &[f64]) -> Option<f64> {
    if xs.is_empty() || xs.iter().any(|x| x.is_nan()) {
        return None;
    }
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    })
}

/// Result of a paired two-sided t-test of `b - a`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PairedTTest {
    /// Number of pairs.
    pub n: usize,
    /// Mean of the differences `b - a`.
    pub mean_diff: f64,
    /// Sample standard deviation of the differences.
    pub sd_diff: f64,
    /// The t statistic `mean_diff / (sd_diff / sqrt(n))` (infinite when every difference is
    /// the same non-zero value, 0 when all are zero).
    pub t: f64,
    /// Degrees of freedom, `n - 1`.
    pub dof: usize,
    /// Two-sided p-value from Student's t distribution with `dof` degrees of freedom.
    pub p_value: f64,
}

impl PairedTTest {
    /// Whether the difference is significant at level `alpha` (the paper: 0.05).
    pub fn significant(&self, alpha: f64) -> bool {
        self.p_value < alpha
    }
}

/// Paired two-sided t-test of the differences `b[i] - a[i]` (the paper's Table 7 compares the
/// per-run planning times of two planners). `None` when the slices differ in length, hold fewer
/// than two pairs, or a difference is not finite.
pub fn paired_t_test(a: &[f64], b: &[f64]) -> Option<PairedTTest> {
    if a.len() != b.len() || a.len() < 2 {
        return None;
    }
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
    if d.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let n = d.len();
    let mean_diff = mean(&d)?;
    let sd_diff = sample_sd(&d)?;
    let dof = n - 1;
    let (t, p_value) = if sd_diff == 0.0 {
        if mean_diff == 0.0 {
            (0.0, 1.0)
        } else {
            (f64::INFINITY.copysign(mean_diff), 0.0)
        }
    } else {
        let t = mean_diff / (sd_diff / (n as f64).sqrt());
        (t, t_two_sided_p(t, dof as f64)?)
    };
    Some(PairedTTest {
        n,
        mean_diff,
        sd_diff,
        t,
        dof,
        p_value,
    })
}

/// Two-sided p-value `P(|T| >= |t|)` of Student's t distribution with `dof > 0` degrees of
/// freedom; `None` for a non-positive or non-finite `dof` or a NaN `t`.
///
/// ```
/// use fusionnav_experiments::stats::t_two_sided_p;
/// assert!((t_two_sided_p(2.0, 10.0).unwrap() - 0.073388).abs() < 1e-6);
/// ```
pub fn t_two_sided_p(t: f64, dof: f64) -> Option<f64> {
    if t.is_nan() || !(dof.is_finite() && dof > 0.0) {
        return None;
    }
    if t.is_infinite() {
        return Some(0.0);
    }
    let x = dof / (dof + t * t);
    Some(reg_incomplete_beta(dof / 2.0, 0.5, x)?.clamp(0.0, 1.0))
}

/// The regularised incomplete beta function `I_x(a, b)` for `a, b > 0`, `0 <= x <= 1`;
/// `None` outside that domain.
///
/// ```
/// use fusionnav_experiments::stats::reg_incomplete_beta;
/// assert!((reg_incomplete_beta(2.0, 1.0, 0.3).unwrap() - 0.09).abs() < 1e-14);
/// assert!((reg_incomplete_beta(3.0, 3.0, 0.5).unwrap() - 0.5).abs() < 1e-14);
/// ```
pub fn reg_incomplete_beta(a: f64, b: f64, x: f64) -> Option<f64> {
    let domain = a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite() && (0.0..=1.0).contains(&x);
    if !domain {
        return None;
    }
    if x == 0.0 || x == 1.0 {
        return Some(x);
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    // The continued fraction converges fast for x < (a + 1) / (a + b + 2); use the symmetry
    // I_x(a, b) = 1 - I_{1-x}(b, a) on the other side.
    Some(if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, 1.0 - x) / b
    })
}

/// Continued fraction of the incomplete beta function (Numerical Recipes `betacf`, modified
/// Lentz's method).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const MAX_ITER: usize = 300;
    const EPS: f64 = 1e-15;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 / lentz_nonzero(1.0 - qab * x / qap);
    let mut h = d;
    for m in 1..=MAX_ITER {
        let m = m as f64;
        let m2 = 2.0 * m;
        // Even step.
        h *= lentz_step(m * (b - m) * x / ((qam + m2) * (a + m2)), &mut c, &mut d);
        // Odd step.
        let del = lentz_step(
            -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)),
            &mut c,
            &mut d,
        );
        h *= del;
        if (del - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// `v`, or a tiny positive number in its place when it is (nearly) zero.
fn lentz_nonzero(v: f64) -> f64 {
    const TINY: f64 = 1e-300;
    if v.abs() < TINY {
        TINY
    } else {
        v
    }
}

/// One step of the modified Lentz method with coefficient `aa`: updates `c` and `d` and returns
/// the factor the fraction's value is multiplied by.
fn lentz_step(aa: f64, c: &mut f64, d: &mut f64) -> f64 {
    *d = 1.0 / lentz_nonzero(1.0 + aa * *d);
    *c = lentz_nonzero(1.0 + aa / *c);
    *d * *c
}

/// `ln Gamma(x)` for `x > 0`: Lanczos approximation (g = 7, 9 terms), with the reflection
/// formula below 0.5; relative error about 1e-15.
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const COEF: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Gamma(x) Gamma(1 - x) = pi / sin(pi x); x > 0 here, so sin(pi x) > 0.
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut sum = COEF[0];
    for (i, &c) in COEF.iter().enumerate().skip(1) {
        sum += c / (x + i as f64);
    }
    let t = x + G + 0.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// Result of the Wilcoxon signed-rank test of the differences `b[i] - a[i]` (two-sided).
///
/// Zero differences are dropped (Wilcoxon's convention); the others are ranked by absolute
/// value, ties sharing their mean rank. One preempted run changes one difference, so it moves
/// one rank: unlike the t-test's mean and sd, it cannot swamp the others.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wilcoxon {
    /// Non-zero differences ranked.
    pub n: usize,
    /// Sum of the ranks of the positive differences (`b > a`).
    pub w_plus: f64,
    /// Sum of the ranks of the negative differences.
    pub w_minus: f64,
    /// Two-sided p-value: exact (every sign pattern counted) without ties for `n <= 60`, else
    /// the normal approximation with tie and continuity corrections.
    pub p_value: f64,
    /// Whether `p_value` is exact.
    pub exact: bool,
    /// Effect size, the matched-pairs rank-biserial correlation
    /// `(w_plus - w_minus) / (w_plus + w_minus)`, in `[-1, 1]`: +1 when every `b` exceeds its `a`.
    pub rank_biserial: f64,
}

/// The Wilcoxon signed-rank test of `b[i] - a[i]` (see [`Wilcoxon`]); `None` when the slices
/// differ in length, a difference is not finite, or every difference is zero.
///
/// ```
/// use fusionnav_experiments::stats::wilcoxon_signed_rank;
/// // Differences 1, 2, -0.5, 3, 4: |d| ranks 2, 3, 1, 4, 5; W- = 1, W+ = 14.
/// let w = wilcoxon_signed_rank(&[10.0; 5], &[11.0, 12.0, 9.5, 13.0, 14.0]).unwrap();
/// assert_eq!((w.w_plus, w.w_minus), (14.0, 1.0));
/// // P(W- <= 1) = 2 / 32 sign patterns (none or only rank 1 negative), doubled: 0.125.
/// assert!((w.p_value - 0.125).abs() < 1e-12 && w.exact);
/// assert!((w.rank_biserial - 13.0 / 15.0).abs() < 1e-12);
/// ```
pub fn wilcoxon_signed_rank(a: &[f64], b: &[f64]) -> Option<Wilcoxon> {
    if a.len() != b.len() {
        return None;
    }
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
    if d.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let mut nz: Vec<f64> = d.into_iter().filter(|&x| x != 0.0).collect();
    if nz.is_empty() {
        return None;
    }
    nz.sort_by(|x, y| x.abs().total_cmp(&y.abs()));
    let n = nz.len();
    let (mut w_plus, mut w_minus, mut ties, mut tie_term) = (0.0, 0.0, false, 0.0);
    let mut i = 0;
    while i < n {
        let mut j = i + 1;
        while j < n && nz[j].abs() == nz[i].abs() {
            j += 1;
        }
        let rank = (i + 1 + j) as f64 / 2.0; // mean of ranks i+1 ..= j
        let t = (j - i) as f64;
        if j - i > 1 {
            ties = true;
            tie_term += t * t * t - t;
        }
        for x in &nz[i..j] {
            if *x > 0.0 {
                w_plus += rank;
            } else {
                w_minus += rank;
            }
        }
        i = j;
    }
    let total = w_plus + w_minus;
    let exact = !ties && n <= 60;
    let p_value = if exact {
        exact_signed_rank_p(n, w_plus.min(w_minus) as usize)
    } else {
        let nf = n as f64;
        let mean = nf * (nf + 1.0) / 4.0;
        let var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - tie_term / 48.0;
        if var <= 0.0 {
            1.0
        } else {
            let z = ((w_plus - mean).abs() - 0.5).max(0.0) / var.sqrt();
            (2.0 * normal_upper_tail(z)).min(1.0)
        }
    };
    Some(Wilcoxon {
        n,
        w_plus,
        w_minus,
        p_value,
        exact,
        rank_biserial: (w_plus - w_minus) / total,
    })
}

/// Two-sided exact p-value `2 P(W <= w)` of the signed-rank statistic of `n` untied ranks
/// (capped at 1): the sign patterns counted by dynamic programming over the rank sums.
fn exact_signed_rank_p(n: usize, w: usize) -> f64 {
    let max = n * (n + 1) / 2;
    let mut ways = vec![0f64; max + 1];
    ways[0] = 1.0;
    for r in 1..=n {
        for s in (r..=max).rev() {
            ways[s] += ways[s - r];
        }
    }
    let below: f64 = ways[..=w.min(max)].iter().sum();
    (2.0 * below / 2f64.powi(n as i32)).min(1.0)
}

/// `P(Z > z)` of the standard normal distribution (`erfc` by its Chebyshev fit, Numerical
/// Recipes' `erfcc`: relative error below 1.2e-7).
///
/// ```
/// use fusionnav_experiments::stats::normal_upper_tail;
/// assert!((normal_upper_tail(1.959963984540054) - 0.025).abs() < 1e-7);
/// assert!((normal_upper_tail(0.0) - 0.5).abs() < 1e-6);
/// ```
pub fn normal_upper_tail(z: f64) -> f64 {
    let x = z / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.5 * x.abs());
    let poly = -x * x - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let erfc = t * poly.exp();
    let erfc = if x >= 0.0 { erfc } else { 2.0 - erfc };
    erfc / 2.0
}

/// A median with a bootstrap confidence interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MedianInterval {
    /// Values.
    pub n: usize,
    /// The sample's median.
    pub median: f64,
    /// Lower end of the percentile bootstrap interval.
    pub low: f64,
    /// Upper end.
    pub high: f64,
    /// Its level (0.95).
    pub level: f64,
}

/// Resamples of [`bootstrap_median`].
pub const BOOTSTRAP_RESAMPLES: usize = 2000;

/// The median of `xs` and its percentile bootstrap interval at `level` (e.g. 0.95):
/// [`BOOTSTRAP_RESAMPLES`] resamples with replacement drawn by a `ChaCha8Rng` seeded with
/// `seed`, so the same values and seed give the same interval. `None` for no values or a NaN.
///
/// ```
/// use fusionnav_experiments::stats::bootstrap_median;
/// let m = bootstrap_median(&[0.9, 1.1, 1.0, 0.95, 1.2], 0.95, 7).unwrap();
/// assert_eq!(m.median, 1.0);
/// assert!(m.low <= m.median && m.median <= m.high);
/// assert!(m.low >= 0.9 && m.high <= 1.2);
/// assert_eq!(bootstrap_median(&[0.9, 1.1, 1.0, 0.95, 1.2], 0.95, 7), Some(m));
/// ```
pub fn bootstrap_median(xs: &[f64], level: f64, seed: u64) -> Option<MedianInterval> {
    let m = median(xs)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut sample = vec![0.0; xs.len()];
    let mut medians: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| {
            for v in sample.iter_mut() {
                *v = xs[rng.random_range(0..xs.len())];
            }
            median(&sample).unwrap_or(m)
        })
        .collect();
    medians.sort_by(f64::total_cmp);
    let tail = (1.0 - level.clamp(0.0, 1.0)) / 2.0;
    let at = |q: f64| {
        medians[((q * (medians.len() - 1) as f64).round() as usize).min(medians.len() - 1)]
    };
    Some(MedianInterval {
        n: xs.len(),
        median: m,
        low: at(tail),
        high: at(1.0 - tail),
        level,
    })
}

/// The paired ratios `b[i] / a[i]` over the pairs with `a[i] > 0` and both finite, summarised by
/// their median and its bootstrap interval ([`bootstrap_median`], 95%, `seed`): the fair
/// summary of a method against a baseline over unlike scenarios (each scenario is its own
/// unit, so a 46 m scenario weighs as much as a 4.5 m one). `None` without a usable pair.
///
/// ```
/// use fusionnav_experiments::stats::paired_ratio;
/// // Ratios 0.5, 1.0, 2.0 (the pair with a = 0 is left out): median 1.0.
/// let r = paired_ratio(&[2.0, 3.0, 1.0, 0.0], &[1.0, 3.0, 2.0, 5.0], 1).unwrap();
/// assert_eq!((r.n, r.median), (3, 1.0));
/// ```
pub fn paired_ratio(a: &[f64], b: &[f64], seed: u64) -> Option<MedianInterval> {
    let ratios: Vec<f64> = a
        .iter()
        .zip(b)
        .filter(|(x, y)| **x > 0.0 && x.is_finite() && y.is_finite())
        .map(|(x, y)| y / x)
        .collect();
    bootstrap_median(&ratios, 0.95, seed)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1e-300)
    }

    #[test]
    fn ln_gamma_known_values() {
        // Gamma(n) = (n-1)!, Gamma(1/2) = sqrt(pi).
        let mut fact = 1.0f64;
        for n in 1..30 {
            assert!((ln_gamma(n as f64) - fact.ln()).abs() <= 1e-12 * fact.ln().max(1.0));
            fact *= n as f64;
        }
        assert!(close(
            ln_gamma(0.5),
            std::f64::consts::PI.sqrt().ln(),
            1e-13
        ));
        assert!(close(ln_gamma(0.1), 2.252_712_651_734_206, 1e-13));
        assert!(close(ln_gamma(100.5), 361.435_540_467_777_6, 1e-13));
    }

    #[test]
    fn incomplete_beta_closed_forms() {
        for &x in &[0.01, 0.2, 0.5, 0.77, 0.99] {
            // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 - (1-x)^b.
            assert!(close(reg_incomplete_beta(1.0, 1.0, x).unwrap(), x, 1e-13));
            assert!(close(
                reg_incomplete_beta(3.5, 1.0, x).unwrap(),
                x.powf(3.5),
                1e-12
            ));
            assert!(close(
                reg_incomplete_beta(1.0, 4.0, x).unwrap(),
                1.0 - (1.0 - x).powi(4),
                1e-12
            ));
        }
        for &a in &[0.5, 1.0, 7.0, 40.0] {
            assert!(close(reg_incomplete_beta(a, a, 0.5).unwrap(), 0.5, 1e-12));
        }
        assert_eq!(reg_incomplete_beta(2.0, 3.0, 0.0), Some(0.0));
        assert_eq!(reg_incomplete_beta(2.0, 3.0, 1.0), Some(1.0));
        assert_eq!(reg_incomplete_beta(0.0, 3.0, 0.5), None);
        assert_eq!(reg_incomplete_beta(2.0, 3.0, 1.5), None);
        assert_eq!(reg_incomplete_beta(2.0, f64::NAN, 0.5), None);
    }

    #[test]
    fn t_p_values_closed_forms() {
        for &t in &[0.0, 0.3, 1.0, 2.5, 12.706_204_736, 100.0] {
            // dof 1 (Cauchy): p = 1 - 2 atan(t) / pi; dof 2: p = 1 - t / sqrt(2 + t^2).
            let p1 = 1.0 - 2.0 * f64::atan(t) / std::f64::consts::PI;
            let p2 = 1.0 - t / (2.0 + t * t).sqrt();
            assert!(close(t_two_sided_p(t, 1.0).unwrap(), p1, 1e-11), "t={t}");
            assert!(close(t_two_sided_p(t, 2.0).unwrap(), p2, 1e-11), "t={t}");
            assert_eq!(t_two_sided_p(t, 5.0), t_two_sided_p(-t, 5.0));
        }
        assert!(close(
            t_two_sided_p(12.706_204_736, 1.0).unwrap(),
            0.05,
            1e-8
        ));
    }

    #[test]
    fn t_p_values_match_scipy() {
        // 2 * integral of the t density from |t| to infinity (Simpson, 2e5 panels; the
        // first two agree with scipy.stats.t.sf(|t|, dof) * 2 to 1e-14)
        let cases = [
            (2.0, 10.0, 0.073_388_034_770_740_7),
            (2.228_138_851_986_274, 10.0, 0.05),
            (1.0, 5.0, 0.363_217_467_649_130_8),
            (3.0, 5.0, 0.030_099_247_897_463_21),
            (2.0, 30.0, 0.054_625_044_962_979_98),
            (-4.5, 29.0, 0.000_101_534_888_064_853_9),
            (0.5, 100.0, 0.618_173_565_830_855_5),
            (10.0, 3.0, 0.002_128_399_058_414_165),
        ];
        for (t, dof, p) in cases {
            let got = t_two_sided_p(t, dof).unwrap();
            assert!(close(got, p, 1e-8), "t={t} dof={dof}: {got} vs {p}");
        }
        assert_eq!(t_two_sided_p(f64::INFINITY, 3.0), Some(0.0));
        assert_eq!(t_two_sided_p(1.0, 0.0), None);
        assert_eq!(t_two_sided_p(f64::NAN, 3.0), None);
    }

    #[test]
    fn paired_test_by_hand() {
        // Differences 1, 2, 3, 4, 5: mean 3, sd sqrt(2.5), t = 3 / (sqrt(2.5)/sqrt(5)) = 4.2426.
        let a = [10.0, 10.0, 10.0, 10.0, 10.0];
        let b = [11.0, 12.0, 13.0, 14.0, 15.0];
        let r = paired_t_test(&a, &b).unwrap();
        assert_eq!((r.n, r.dof), (5, 4));
        assert!(close(r.mean_diff, 3.0, 1e-15));
        assert!(close(r.sd_diff, 2.5f64.sqrt(), 1e-15));
        assert!(close(r.t, 18f64.sqrt(), 1e-14));
        // the two-sided tail of t = sqrt(18) with 4 dof, by numerical integration
        assert!(close(r.p_value, 0.013_235_599_563_682_613, 1e-8));
        assert!(r.significant(0.05));
        let back = paired_t_test(&b, &a).unwrap();
        assert!(close(back.t, -r.t, 1e-15) && close(back.p_value, r.p_value, 1e-15));
    }

    #[test]
    fn paired_test_edge_cases() {
        assert_eq!(paired_t_test(&[1.0], &[2.0]), None);
        assert_eq!(paired_t_test(&[1.0, 2.0], &[2.0]), None);
        assert_eq!(paired_t_test(&[1.0, f64::NAN], &[2.0, 3.0]), None);
        let same = paired_t_test(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0]).unwrap();
        assert_eq!((same.t, same.p_value), (0.0, 1.0));
        let shift = paired_t_test(&[1.0, 2.0, 3.0], &[2.0, 3.0, 4.0]).unwrap();
        assert_eq!((shift.t, shift.p_value), (f64::INFINITY, 0.0));
    }

    #[test]
    fn wilcoxon_by_hand_and_one_preempted_run_cannot_flip_it() {
        // Ten runs, b slower than a by 1..10 ms except run 3 (0.5 ms faster): |d| ranks
        // 0.5 -> 1, 1 -> 2, 2 -> 3, 4 -> 4, ..., 10 -> 10 (3 is missing); W- = 1, W+ = 54.
        let a = [5.0; 10];
        let mut b: Vec<f64> = [1.0, 2.0, -0.5, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0]
            .iter()
            .map(|d| 5.0 + d)
            .collect();
        let w = wilcoxon_signed_rank(&a, &b).unwrap();
        assert_eq!((w.n, w.w_plus, w.w_minus), (10, 54.0, 1.0));
        // P(W- <= 1) = 2 / 1024, doubled.
        assert!(close(w.p_value, 4.0 / 1024.0, 1e-12));
        assert!(close(w.rank_biserial, 53.0 / 55.0, 1e-12));
        // Thirty runs (d = -0.5, 2, 3, ..., 30), one of them preempted by 600 ms either way
        // round: the t-test loses its significance, the signed-rank test cannot (the run moves
        // to rank 30 at most, so W- <= 30 and p < 1e-5).
        let a30 = [5.0; 30];
        let b30: Vec<f64> = (1..=30)
            .map(|i| 5.0 + if i == 1 { -0.5 } else { i as f64 })
            .collect();
        for (i, delta) in [(0, -600.0), (5, -600.0), (29, 600.0)] {
            let mut hit = b30.clone();
            hit[i] += delta;
            let w = wilcoxon_signed_rank(&a30, &hit).unwrap();
            assert!(w.p_value < 1e-5 && w.rank_biserial > 0.8, "{w:?}");
            if delta < 0.0 {
                assert!(!paired_t_test(&a30, &hit).unwrap().significant(0.05));
            }
        }
        // Ties and zeros: d = 0, 1, 1, -2: zero dropped; ranks 1.5, 1.5, 3; W+ = 3, W- = 3.
        b = vec![5.0, 6.0, 6.0, 3.0];
        let w = wilcoxon_signed_rank(&a[..4], &b).unwrap();
        assert_eq!((w.n, w.w_plus, w.w_minus, w.exact), (3, 3.0, 3.0, false));
        assert_eq!(w.rank_biserial, 0.0);
        assert!(w.p_value > 0.5);
        assert_eq!(wilcoxon_signed_rank(&[1.0], &[1.0]), None);
        assert_eq!(wilcoxon_signed_rank(&[1.0], &[1.0, 2.0]), None);
    }

    #[test]
    fn exact_and_normal_signed_rank_agree_for_large_n() {
        // n = 40 untied: exact vs the normal approximation (continuity-corrected).
        let a = vec![0.0; 40];
        let b: Vec<f64> = (1..=40)
            .map(|i| if i % 3 == 0 { -(i as f64) } else { i as f64 })
            .collect();
        let w = wilcoxon_signed_rank(&a, &b).unwrap();
        assert!(w.exact);
        let n = 40.0f64;
        let var = n * (n + 1.0) * (2.0 * n + 1.0) / 24.0;
        let z = ((w.w_plus - n * (n + 1.0) / 4.0).abs() - 0.5) / var.sqrt();
        let approx = 2.0 * normal_upper_tail(z);
        assert!(
            (w.p_value - approx).abs() < 2e-3,
            "{} vs {approx}",
            w.p_value
        );
    }

    #[test]
    fn bootstrap_is_seeded_and_brackets_the_median() {
        let xs: Vec<f64> = (0..25).map(|i| 1.0 + (i as f64 * 0.37).sin()).collect();
        let a = bootstrap_median(&xs, 0.95, 3).unwrap();
        assert_eq!(bootstrap_median(&xs, 0.95, 3).unwrap(), a);
        assert!(a.low < a.median && a.median < a.high);
        let narrow = bootstrap_median(&xs, 0.5, 3).unwrap();
        assert!(narrow.low >= a.low && narrow.high <= a.high);
        let flat = bootstrap_median(&[2.0; 7], 0.95, 1).unwrap();
        assert_eq!((flat.low, flat.median, flat.high), (2.0, 2.0, 2.0));
        assert_eq!(bootstrap_median(&[], 0.95, 1), None);
        assert_eq!(paired_ratio(&[0.0], &[1.0], 1), None);
    }

    #[test]
    fn mean_sd_median() {
        assert_eq!(mean(&[]), None);
        assert_eq!(sample_sd(&[]), None);
        assert_eq!(sample_sd(&[5.0, 5.0]), Some(0.0));
        assert_eq!(median(&[1.0, f64::NAN]), None);
        assert_eq!(median(&[7.0]), Some(7.0));
    }
}
