//! The dynamic window (eq. 7-8), its samples and the stopping distance of V_a (eq. 9).

/// Stopping distance (m) of the discrete controller from speed `v` braking at `accel` every
/// period `dt`: `dt * sum_k max(|v| - k accel dt, 0)`.
#[inline]
pub(super) fn stopping_distance(v: f64, accel: f64, dt: f64) -> f64 {
    let v = v.abs();
    let dv = accel * dt;
    let n = (v / dv).ceil();
    if n <= 0.0 {
        return 0.0;
    }
    dt * (n * v - dv * n * (n - 1.0) / 2.0)
}

/// `[lo, hi]` = `[lim_lo, lim_hi] ∩ [cur - d, cur + d]`, or the reachable point nearest the limits.
pub(super) fn window(cur: f64, lim_lo: f64, lim_hi: f64, d: f64) -> (f64, f64) {
    let lo = lim_lo.max(cur - d);
    let hi = lim_hi.min(cur + d);
    if lo <= hi {
        (lo, hi)
    } else if cur + d < lim_lo {
        (cur + d, cur + d)
    } else {
        (cur - d, cur - d)
    }
}

/// Samples of `[lo, hi]` at `res` (or `max_n` evenly), end points and `cur` included, ascending.
pub(super) fn axis_samples(lo: f64, hi: f64, cur: f64, res: f64, max_n: usize, out: &mut Vec<f64>) {
    out.clear();
    let span = hi - lo;
    let eps = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
    if span.is_nan() {
        return;
    }
    if span <= eps {
        out.push(lo);
    } else {
        let mut steps = (span / res + 1e-9).floor();
        let mut step = res;
        if steps + 1.0 > max_n as f64 {
            steps = (max_n - 1) as f64;
            step = span / steps;
        }
        let n = steps as usize;
        for i in 0..=n {
            out.push(lo + i as f64 * step);
        }
        match out.last_mut() {
            Some(last) if hi - *last <= eps => *last = hi,
            _ => out.push(hi),
        }
    }
    if cur >= lo && cur <= hi {
        let pos = out.partition_point(|&s| s < cur - eps);
        let present = out.get(pos).is_some_and(|&s| (s - cur).abs() <= eps);
        if !present {
            out.insert(pos, cur);
        }
    }
}
