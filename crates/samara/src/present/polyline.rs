//! Polylines as the figures draw them: thinned to a drawable number of
//! points, broken where an angle wraps or a value is missing, and clipped
//! to the axes, so that no line is drawn beyond its plot or across a gap.
//!
//! Used by the figure modules of `present`; uses nothing of samara.

/// Keeps at most about `n` points (uniform stride, last point kept), and
/// every break (a point that is not finite) with its two neighbours, so
/// that a thinned line breaks where the line does.
pub(crate) fn thin(p: &[(f64, f64)], n: usize) -> Vec<(f64, f64)> {
    if p.len() <= n {
        return p.to_vec();
    }
    let step = p.len().div_ceil(n);
    let finite = |q: &(f64, f64)| q.0.is_finite() && q.1.is_finite();
    let breaks = |i: usize| {
        !finite(&p[i]) || (i > 0 && !finite(&p[i - 1])) || (i + 1 < p.len() && !finite(&p[i + 1]))
    };
    (0..p.len())
        .filter(|&i| i % step == 0 || i + 1 == p.len() || breaks(i))
        .map(|i| p[i])
        .collect()
}

/// `p` with a break (a point of NaN) wherever `y` jumps by more than half
/// of `period` between neighbours: an angle wrapping from −180° to +180°
/// is not a vertical line across the plot.
pub(crate) fn break_wraps(p: &[(f64, f64)], period: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(p.len());
    for (i, &q) in p.iter().enumerate() {
        if i > 0 && (q.1 - p[i - 1].1).abs() > 0.5 * period {
            out.push((f64::NAN, f64::NAN));
        }
        out.push(q);
    }
    out
}

/// The part `[t0, t1]` of the segment `a + t (b − a)`, `0 ≤ t ≤ 1`, inside
/// the box `(x0, x1, y0, y1)` (Liang–Barsky), or `None` when it misses the
/// box. With `open`, the box's edges are not in it: a segment along an
/// edge or touching it at one point misses.
pub(crate) fn clip_interval(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
    open: bool,
) -> Option<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 || (open && q == 0.0) {
                return None;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    let inside = if open { t0 < t1 } else { t0 <= t1 };
    inside.then_some((t0, t1))
}

/// The pieces of the polyline `p` inside the box `[x0, x1] × [y0, y1]`:
/// broken at every point that is not finite, and each segment clipped to
/// the box (Liang–Barsky), a new piece starting where the line comes back
/// in. Each piece is drawn as one path, so nothing is drawn beyond the
/// axes and a break is never bridged.
pub(crate) fn pieces(
    p: &[(f64, f64)],
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let clip = |a: (f64, f64), b: (f64, f64)| {
        clip_interval(a, b, (x0, x1, y0, y1), false).map(|(t0, t1)| {
            let at = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            (
                if t0 > 0.0 { at(t0) } else { a },
                if t1 < 1.0 { at(t1) } else { b },
            )
        })
    };
    let finite = |q: &(f64, f64)| q.0.is_finite() && q.1.is_finite();
    let inside = |q: &(f64, f64)| (x0..=x1).contains(&q.0) && (y0..=y1).contains(&q.1);
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut flush = |cur: &mut Vec<(f64, f64)>| {
        if !cur.is_empty() {
            out.push(std::mem::take(cur));
        }
    };
    for (i, q) in p.iter().enumerate() {
        if !finite(q) {
            flush(&mut cur);
            continue;
        }
        let prev = i.checked_sub(1).map(|k| p[k]).filter(finite);
        match prev {
            None => {
                if inside(q) {
                    cur.push(*q);
                }
            }
            Some(a) => match clip(a, *q) {
                Some((s, e)) => {
                    if cur.last() != Some(&s) {
                        flush(&mut cur);
                        cur.push(s);
                    }
                    cur.push(e);
                    if e != *q {
                        flush(&mut cur);
                    }
                }
                None => flush(&mut cur),
            },
        }
    }
    flush(&mut cur);
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn lines_break_at_gaps_and_wraps_and_are_clipped_to_the_axes() {
        // A pitch wrapping from -170 to +170: two pieces, no vertical line.
        let theta = [(0.0, -150.0), (1.0, -170.0), (2.0, 170.0), (3.0, 150.0)];
        let wrapped = super::break_wraps(&theta, 360.0);
        assert_eq!(wrapped.len(), 5);
        let p = super::pieces(&wrapped, (0.0, 3.0, -180.0, 180.0));
        assert_eq!(p, vec![vec![theta[0], theta[1]], vec![theta[2], theta[3]]]);
        // A line leaving the box at y = 1 and coming back: cut exactly at
        // the edge, in two pieces.
        let up = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0)];
        let p = super::pieces(&up, (0.0, 2.0, -1.0, 1.0));
        assert_eq!(
            p,
            vec![vec![(0.0, 0.0), (0.5, 1.0)], vec![(1.5, 1.0), (2.0, 0.0)]]
        );
        // A segment crossing the whole box from outside to outside.
        let across = [(-1.0, 0.5), (3.0, 0.5)];
        assert_eq!(
            super::pieces(&across, (0.0, 2.0, 0.0, 1.0)),
            vec![vec![(0.0, 0.5), (2.0, 0.5)]]
        );
        // Thinning keeps the break.
        let long: Vec<(f64, f64)> = (0..10_000)
            .map(|i| {
                if i == 5001 {
                    (f64::NAN, f64::NAN)
                } else {
                    (i as f64, 0.0)
                }
            })
            .collect();
        let thin = super::thin(&long, 100);
        assert!(thin.len() < 200 && thin.iter().any(|q| q.0.is_nan()));
        assert_eq!(super::pieces(&thin, (0.0, 1e4, -1.0, 1.0)).len(), 2);
    }
}
