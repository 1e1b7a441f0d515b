//! Small statistics for the experiments: mean, sample standard deviation, median and the paired
//! t-test of the paper's Table 7.
//!
//! The t distribution's tail comes from the regularised incomplete beta function,
//! `P(|T| > t) = I_{v/(v+t^2)}(v/2, 1/2)` for `v` degrees of freedom, evaluated with the
//! continued fraction of Numerical Recipes (`betacf`, modified Lentz) and a Lanczos `ln Gamma`;
//! accurate to about 1e-12 relative, which the tests check against closed forms (1 and 2 degrees
//! of freedom) and scipy values. No dependency beyond `std`.
//!
//! ```
//! use fusionnav::experiment::stats::{mean, paired_t_test, sample_sd};
//! assert_eq!(mean(&[1.0, 2.0, 3.0]), Some(2.0));
//! assert_eq!(sample_sd(&[1.0, 2.0, 3.0]), Some(1.0));
//! let t = paired_t_test(&[1.0, 2.0, 3.0, 4.0], &[1.5, 2.4, 3.6, 4.3]).unwrap();
//! assert_eq!(t.dof, 3);
//! assert!(t.p_value < 0.05);
//! ```

use serde::Serialize;

/// Arithmetic mean; `None` for an empty slice.
pub fn mean(xs: &[f64]) -> Option<f64> {
    (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64)
}

/// Sample standard deviation (divisor `n - 1`); `None` for fewer than two values.
///
/// ```
/// use fusionnav::experiment::stats::sample_sd;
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
/// use fusionnav::experiment::stats::median;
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
/// use fusionnav::experiment::stats::t_two_sided_p;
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
/// use fusionnav::experiment::stats::reg_incomplete_beta;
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
    fn mean_sd_median() {
        assert_eq!(mean(&[]), None);
        assert_eq!(sample_sd(&[]), None);
        assert_eq!(sample_sd(&[5.0, 5.0]), Some(0.0));
        assert_eq!(median(&[1.0, f64::NAN]), None);
        assert_eq!(median(&[7.0]), Some(7.0));
    }
}
