//! Averages over the kept samples of the last revolutions: windows in
//! azimuth or time, and trapezoidal means over them.

use super::*;
use std::collections::VecDeque;

pub(crate) fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(1e-12)
}

/// A point between retained samples: index `i` and fraction towards `i + 1`.
pub(crate) type Start = (usize, f64);

pub(crate) fn at(buf: &VecDeque<Kept>, s: Start, k: usize) -> f64 {
    let (i, f) = s;
    if f == 0.0 || i + 1 >= buf.len() {
        buf[i][k]
    } else {
        buf[i][k] + f * (buf[i + 1][k] - buf[i][k])
    }
}

pub(crate) fn window_has_nan(buf: &VecDeque<Kept>, s: Start, k: usize) -> bool {
    at(buf, s, k).is_nan() || (s.0 + 1..buf.len()).any(|i| buf[i][k].is_nan())
}

/// The latest point at which `ψ` was `span` below its final value.
pub(crate) fn by_psi(buf: &VecDeque<Kept>, span: f64) -> Option<Start> {
    let n = buf.len();
    let target = buf[n - 1][PSI] - span;
    let i = (0..n - 1).rev().find(|&i| buf[i][PSI] <= target)?;
    let (p0, p1) = (buf[i][PSI], buf[i + 1][PSI]);
    let f = if p1 > p0 {
        ((target - p0) / (p1 - p0)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Some((i, f))
}

/// The point at time `t` (clamped to the retained samples).
pub(crate) fn by_time(buf: &VecDeque<Kept>, t: f64) -> Start {
    let n = buf.len();
    if t <= buf[0][T] {
        return (0, 0.0);
    }
    let i = (0..n - 1).rev().find(|&i| buf[i][T] <= t).unwrap_or(0);
    let (t0, t1) = (buf[i][T], buf[i + 1][T]);
    (i, ((t - t0) / (t1 - t0)).clamp(0.0, 1.0))
}

/// Trapezoidal mean of field `k` between the interpolated points `a` < `b`.
pub(crate) fn trapezoid_mean(buf: &VecDeque<Kept>, a: Start, b: Start, k: usize) -> f64 {
    let (ta, va) = (at(buf, a, T), at(buf, a, k));
    let (tb, vb) = (at(buf, b, T), at(buf, b, k));
    if tb <= ta {
        return va;
    }
    let mut integral = 0.0;
    let (mut tp, mut vp) = (ta, va);
    for row in buf.range(a.0 + 1..=b.0) {
        let (t, v) = (row[T], row[k]);
        if t > tp {
            integral += 0.5 * (t - tp) * (v + vp);
        }
        tp = t;
        vp = v;
    }
    if tb > tp {
        integral += 0.5 * (tb - tp) * (vb + vp);
    }
    integral / (tb - ta)
}
