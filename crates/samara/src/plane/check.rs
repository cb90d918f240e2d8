//! The checks of a traced outline (MODEL §13.1): enough distinct finite
//! points, a non-zero area, counter-clockwise order, and no edge crossing
//! another (the first crossing found by a sweep over the edges).

use super::{orient, signed_area2};
use crate::error::{Error, Result};

/// Checks a traced outline and returns it counter-clockwise without a
/// repeated closing point: at least 3 distinct points, finite, a non-zero
/// area, no edge crossing another. `what` names the input in errors
/// (`outline.csv`), and `line(i)` the line of point `i` in it.
pub fn validate(
    what: &str,
    mut p: Vec<[f64; 2]>,
    line: &dyn Fn(usize) -> String,
) -> Result<Vec<[f64; 2]>> {
    let bad = |msg: String| Error::Request(format!("{what}: {msg}"));
    if let Some(i) = p
        .iter()
        .position(|q| !q[0].is_finite() || !q[1].is_finite())
    {
        return Err(bad(format!("{}: the point is not finite", line(i))));
    }
    // Beyond this the products of the checks below overflow; no outline of
    // a seed reaches it, whatever its origin.
    const FAR: f64 = 1e12;
    if let Some(i) = p.iter().position(|q| q[0].abs() > FAR || q[1].abs() > FAR) {
        return Err(bad(format!(
            "{}: ({:e}, {:e}) lies beyond {FAR:e} of the origin, far outside any seed: check \
             the outline's units",
            line(i),
            p[i][0],
            p[i][1]
        )));
    }
    if p.len() > 1 && p[0] == p[p.len() - 1] {
        p.pop();
    }
    // Repeated consecutive points carry no edge.
    let mut q: Vec<[f64; 2]> = Vec::with_capacity(p.len());
    let mut lines = Vec::with_capacity(p.len());
    for (i, pt) in p.iter().enumerate() {
        if q.last() != Some(pt) {
            q.push(*pt);
            lines.push(i);
        }
    }
    if q.len() < 3 {
        return Err(bad(format!(
            "an outline needs at least 3 distinct points, not {}",
            q.len()
        )));
    }
    // Points all on one line fold back over themselves, but what is wrong
    // is that they enclose nothing: said so, not as a crossing.
    let far = q
        .iter()
        .map(|v| (v[0] - q[0][0]).hypot(v[1] - q[0][1]))
        .enumerate()
        .fold((0, 0.0), |b, (i, d)| if d > b.1 { (i, d) } else { b });
    if q.iter()
        .all(|v| orient(q[0], q[far.0], *v).abs() <= 1e-12 * far.1 * far.1)
    {
        return Err(bad(
            "the outline's points all lie on one line: it encloses no area".into(),
        ));
    }
    if let Some((i, j)) = first_crossing(&q) {
        return Err(bad(format!(
            "the outline crosses itself: the edge from {} meets the edge from {}; trace the \
             silhouette once around, in order",
            line(lines[i]),
            line(lines[j])
        )));
    }
    let extent = q
        .iter()
        .flat_map(|v| [v[0].abs(), v[1].abs()])
        .fold(0.0, f64::max);
    let a2 = signed_area2(&q);
    if a2.abs() <= 1e-12 * extent * extent {
        return Err(bad(
            "the outline encloses no area (its points lie on a line)".into(),
        ));
    }
    if a2 < 0.0 {
        q.reverse();
    }
    Ok(q)
}

fn on_segment(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    c[0] >= a[0].min(b[0])
        && c[0] <= a[0].max(b[0])
        && c[1] >= a[1].min(b[1])
        && c[1] <= a[1].max(b[1])
}

pub(super) fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(c, d, a))
        || (d2 == 0.0 && on_segment(c, d, b))
        || (d3 == 0.0 && on_segment(a, b, c))
        || (d4 == 0.0 && on_segment(a, b, d))
}

/// The first pair (lowest indices) of edges that meet other than at their
/// shared end. The edges' bounding boxes go into an R-tree (the `rstar`
/// crate, bulk-loaded); each edge is tested only against the edges whose
/// boxes overlap its own, so a traced outline of `n` points costs
/// `O(n log n)`, not the `n²/2` pairs (100 000 points took 208 s that way).
pub(super) fn first_crossing(p: &[[f64; 2]]) -> Option<(usize, usize)> {
    use rstar::primitives::{GeomWithData, Rectangle};
    use rstar::{RTree, AABB};
    let n = p.len();
    let edge = |i: usize| (p[i], p[(i + 1) % n]);
    let boxed = |i: usize| {
        let (a, b) = edge(i);
        [
            [a[0].min(b[0]), a[1].min(b[1])],
            [a[0].max(b[0]), a[1].max(b[1])],
        ]
    };
    let tree = RTree::bulk_load(
        (0..n)
            .map(|i| {
                let [lo, hi] = boxed(i);
                GeomWithData::new(Rectangle::from_corners(lo, hi), i)
            })
            .collect(),
    );
    let mut found: Option<(usize, usize)> = None;
    for i in 0..n {
        let [lo, hi] = boxed(i);
        for other in tree.locate_in_envelope_intersecting(&AABB::from_corners(lo, hi)) {
            let j = other.data;
            if j <= i {
                continue;
            }
            let adjacent = (i + 1) % n == j || (j + 1) % n == i;
            if adjacent {
                // Adjacent edges share a point; they cross only by folding
                // back over each other.
                let (a, b) = edge(i.min(j));
                let (c, d) = edge(i.max(j));
                let (shared, other_i, other_j) = if b == c { (b, a, d) } else { (a, b, c) };
                let back = orient(shared, other_i, other_j) == 0.0
                    && (other_i[0] - shared[0]) * (other_j[0] - shared[0])
                        + (other_i[1] - shared[1]) * (other_j[1] - shared[1])
                        > 0.0;
                if back {
                    found = Some(pair(found, i, j));
                }
                continue;
            }
            let ((a, b), (c, d)) = (edge(i), edge(j));
            if segments_meet(a, b, c, d) {
                found = Some(pair(found, i, j));
            }
        }
    }
    found
}

fn pair(found: Option<(usize, usize)>, i: usize, j: usize) -> (usize, usize) {
    let new = (i.min(j), i.max(j));
    match found {
        Some(old) if old <= new => old,
        _ => new,
    }
}
