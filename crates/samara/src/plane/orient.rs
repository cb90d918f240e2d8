//! An outline in an image's frame turned into the seed's frame (MODEL
//! §13.1): the area's long principal axis is the span, the nut end the
//! span's end farther from the centroid (a samara's area gathers towards
//! the tip), the trailing edge on the side of the chordwise skew (it
//! bulges), and the span axis then turned onto the straight leading edge
//! where there is one. The photograph's tracer (`model::trace`) and an
//! outline table in image coordinates (ImageJ's `X,Y`) use the same rules.

use super::PlaneMoments;

/// How an outline was read into the seed's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Angle of the span axis (nut end to tip) in the input's frame, from
    /// its x axis towards its y axis [deg].
    pub axis_deg: f64,
    /// How many times farther from the area's centroid the end taken as
    /// the nut's lies than the tip (above 1 when the rule chose it).
    pub nut_end_ratio: f64,
    /// The area's chordwise skewness (third central moment over the
    /// second's 3/2 power) towards the side taken as trailing (positive
    /// when the rule chose it).
    pub chord_skewness: f64,
}

/// `(∫u dA, ∫u² dA, ∫u³ dA)` about `u = 0` of the polygon `uv` (any
/// orientation), by Green's theorem edge by edge: `∫∫uⁿ dA = ∮uⁿ⁺¹/(n+1) dv`.
fn moments_u(uv: &[[f64; 2]]) -> (f64, f64, f64, f64) {
    let n = uv.len();
    let (mut a, mut m1, mut m2, mut m3) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let [u0, v0] = uv[i];
        let [u1, v1] = uv[(i + 1) % n];
        let dv = v1 - v0;
        a += dv * (u0 + u1) / 2.0;
        m1 += dv * (u0 * u0 + u0 * u1 + u1 * u1) / 6.0;
        m2 += dv * (u0 + u1) * (u0 * u0 + u1 * u1) / 12.0;
        m3 += dv
            * (u0.powi(4) + u0.powi(3) * u1 + u0 * u0 * u1 * u1 + u0 * u1.powi(3) + u1.powi(4))
            / 20.0;
    }
    let s = if a < 0.0 { -1.0 } else { 1.0 };
    (s * a, s * m1, s * m2, s * m3)
}

/// The rules' measures of an outline already in a frame with `y` along
/// the span and `x` across: (nut-end ratio of the `y = min` end, chordwise
/// skewness towards `+x`).
pub fn hints(p: &[[f64; 2]]) -> (f64, f64) {
    let m = PlaneMoments::of_polygon(p);
    let (cx, cy) = (m.sx / m.a, m.sy / m.a);
    let (lo, hi) = p
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
            (a.min(q[1]), b.max(q[1]))
        });
    let uv: Vec<[f64; 2]> = p.iter().map(|q| [q[0] - cx, q[1] - cy]).collect();
    let (a, _, m2, m3) = moments_u(&uv);
    let var = m2 / a;
    ((cy - lo) / (hi - cy), m3 / a / var.powf(1.5))
}

/// Turns `p`, an outline in any frame (an image's: `x` right, `y` down),
/// into the seed's frame by the rules of the module doc, in the same
/// length unit: `y` from the nut end (0) to the tip, `x` across from the
/// leading edge's side, through the centroid. `flip_span` and
/// `flip_chord` turn either choice over. The area's moments are the
/// polygon's, exact.
pub fn to_seed_frame(
    p: &[[f64; 2]],
    flip_span: bool,
    flip_chord: bool,
) -> (Vec<[f64; 2]>, Reading) {
    let m = PlaneMoments::of_polygon(p);
    let (cx, cy) = (m.sx / m.a, m.sy / m.a);
    let cxx = m.sxx / m.a - cx * cx;
    let cyy = m.syy / m.a - cy * cy;
    let cxy = m.sxy / m.a - cx * cy;
    // The long axis: the eigenvector of the larger eigenvalue.
    let angle = 0.5 * (2.0 * cxy).atan2(cxx - cyy);
    // The skewness along (fx, fy), in the frame whose other axis is the
    // span (fy, −fx) (the area's sign is taken care of by `moments_u`).
    let skewness = |fx: f64, fy: f64| {
        let uv: Vec<[f64; 2]> = p
            .iter()
            .map(|q| {
                let (dx, dy) = (q[0] - cx, q[1] - cy);
                [dx * fx + dy * fy, dx * fy - dy * fx]
            })
            .collect();
        let (a, _, m2, m3) = moments_u(&uv);
        m3 / a / (m2 / a).powf(1.5)
    };
    orient_outline(p, (cx, cy), angle, &skewness, flip_span, flip_chord)
}

/// The rules of the module doc on an outline `p` whose area has its
/// centroid at `c` and its long principal axis at `angle` (from `x`
/// towards `y`), and `skew(fx, fy)` its chordwise skewness along the unit
/// vector `(fx, fy)` (or any quantity of the same sign): the seed-frame
/// outline (`y` from 0 at the nut end) and how it was read. The polygon
/// ([`to_seed_frame`]) and the photograph's pixels (`model::trace`) both
/// come here, each with its own moments.
pub fn orient_outline(
    p: &[[f64; 2]],
    c: (f64, f64),
    angle: f64,
    skew: &dyn Fn(f64, f64) -> f64,
    flip_span: bool,
    flip_chord: bool,
) -> (Vec<[f64; 2]>, Reading) {
    let (cx, cy) = c;
    let (mut ex, mut ey) = (angle.cos(), angle.sin());
    let along = |q: &[f64; 2], ex: f64, ey: f64| (q[0] - cx) * ex + (q[1] - cy) * ey;
    let (lo, hi) = p
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
            let d = along(q, ex, ey);
            (a.min(d), b.max(d))
        });
    // The nut end is the one farther from the centroid.
    let mut ratio = -lo / hi;
    if (-lo < hi) != flip_span {
        ex = -ex;
        ey = -ey;
        ratio = 1.0 / ratio;
    }
    // Across: the span axis turned a quarter; the trailing edge on the
    // side of the longer tail.
    let (mut fx, mut fy) = (-ey, ex);
    let mut skewness = skew(fx, fy);
    if (skewness < 0.0) != flip_chord {
        fx = -fx;
        fy = -fy;
        skewness = -skewness;
    }
    let principal: Vec<[f64; 2]> = p
        .iter()
        .map(|q| [along(q, fx, fy), along(q, ex, ey)])
        .collect();
    // The span axis of a seed is its leading edge's line (the thesis's
    // straight leading edge, the vein), which the area's principal axis
    // misses by a few degrees on an asymmetric wing (MODEL §13.1).
    let (ux, uy) = leading_edge_direction(&principal);
    let turned: Vec<[f64; 2]> = principal
        .iter()
        .map(|q| [q[0] * uy - q[1] * ux, q[0] * ux + q[1] * uy])
        .collect();
    let (ax, ay) = (ux * fx + uy * ex, ux * fy + uy * ey);
    let y0 = turned.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min);
    let out = turned.iter().map(|q| [q[0], q[1] - y0]).collect();
    (
        out,
        Reading {
            axis_deg: ay.atan2(ax).to_degrees(),
            nut_end_ratio: ratio,
            chord_skewness: skewness,
        },
    )
}

/// Most a leading edge may lean from the principal axis [deg] and still be
/// taken as the span axis.
const LEADING_EDGE_LEAN_DEG: f64 = 20.0;

/// The least share of the span a straight leading edge must run along to
/// be taken as the span axis.
const LEADING_EDGE_SHARE: f64 = 0.25;

/// The unit direction `(x, y)` (with `y > 0`) of the seed's leading edge in
/// a frame whose `y` is the principal axis from the nut end and whose `−x`
/// side is the leading one: the longest edge of the outline's convex hull
/// on that side, if it leans at most [`LEADING_EDGE_LEAN_DEG`] from `y` and
/// runs along at least [`LEADING_EDGE_SHARE`] of the span; `(0, 1)`, the
/// principal axis itself, otherwise.
fn leading_edge_direction(p: &[[f64; 2]]) -> (f64, f64) {
    let hull = convex_hull(p);
    let span = {
        let (lo, hi) = p
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                (a.min(q[1]), b.max(q[1]))
            });
        hi - lo
    };
    let lean = LEADING_EDGE_LEAN_DEG.to_radians().tan();
    let mut best: Option<(f64, f64, f64)> = None;
    for i in 0..hull.len() {
        let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
        // Oriented from the nut end towards the tip.
        let (dx, dy) = if b[1] >= a[1] {
            (b[0] - a[0], b[1] - a[1])
        } else {
            (a[0] - b[0], a[1] - b[1])
        };
        let mid_x = 0.5 * (a[0] + b[0]);
        // On the leading side: the hull lies to its +x.
        let leading = p.iter().all(|q| {
            let side = (q[0] - a[0]) * dy - (q[1] - a[1]) * dx;
            side >= -1e-9 * span * span
        }) && mid_x < 0.0;
        if leading && dy > 0.0 && dx.abs() <= lean * dy && dy >= LEADING_EDGE_SHARE * span {
            let len = dx.hypot(dy);
            if best.is_none_or(|(l, _, _)| len > l) {
                best = Some((len, dx / len, dy / len));
            }
        }
    }
    best.map_or((0.0, 1.0), |(_, ux, uy)| (ux, uy))
}

/// The convex hull of `p`, anticlockwise, without collinear points
/// (Andrew's monotone chain).
fn convex_hull(p: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut pts = p.to_vec();
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wing with a straight leading edge (x = −1 over the whole span)
    /// and a bulging trailing edge, turned by 3°: its leading edge's
    /// direction is the turn, to round-off; a wing whose leading edge is
    /// a curve leaning more than 20° keeps the principal axis.
    #[test]
    fn the_leading_edge_line_is_found_whatever_the_turn() {
        let mut wing: Vec<[f64; 2]> = vec![[-1.0, -5.0], [-1.0, 5.0]];
        for k in 0..=20 {
            let y = 5.0 - 10.0 * k as f64 / 20.0;
            wing.push([
                -1.0 + 3.0 * (1.0 - (y / 5.0) * (y / 5.0)).max(0.0).sqrt() + 0.5,
                y,
            ]);
        }
        for turn_deg in [-7.0f64, 0.0, 3.0, 15.0] {
            let (s, c) = turn_deg.to_radians().sin_cos();
            let turned: Vec<[f64; 2]> = wing
                .iter()
                .map(|q| [q[0] * c + q[1] * s, -q[0] * s + q[1] * c])
                .collect();
            let (ux, uy) = leading_edge_direction(&turned);
            assert!(
                (ux - s).abs() < 1e-12 && (uy - c).abs() < 1e-12,
                "{turn_deg}: {ux} {uy}"
            );
        }
        // A leading edge of two straight halves at ±30°: no long straight
        // edge within 20°, so the principal axis stays.
        let chevron = vec![[0.0, -5.0], [-2.9, 0.0], [0.0, 5.0], [3.0, 0.0]];
        assert_eq!(leading_edge_direction(&chevron), (0.0, 1.0));
    }

    /// The hull by the monotone chain has every point on or inside each of
    /// its edges, and every hull vertex is a point of the set.
    #[test]
    fn the_convex_hull_holds_every_point() {
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let pts: Vec<[f64; 2]> = (0..300).map(|_| [next() * 10.0, next() * 4.0]).collect();
        let hull = convex_hull(&pts);
        assert!(hull.len() >= 3);
        for i in 0..hull.len() {
            let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
            assert!(pts.contains(&a));
            for q in &pts {
                let cross = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
                assert!(cross >= -1e-12, "{q:?} outside edge {a:?}-{b:?}");
            }
        }
    }

    /// The right triangle (0,0), (a,0), (0,b): its third central moment
    /// in x is `a⁴ b / 270` (integrated by hand), its second `a³ b / 36`.
    #[test]
    fn the_third_moment_of_a_triangle_is_the_closed_form() {
        let (a, b) = (3.0, 2.0);
        let p = [[0.0 - a / 3.0, 0.0], [a - a / 3.0, 0.0], [0.0 - a / 3.0, b]];
        let (area, m1, m2, m3) = moments_u(&p);
        assert!((area - a * b / 2.0).abs() < 1e-14);
        assert!(m1.abs() < 1e-14);
        assert!((m2 - a.powi(3) * b / 36.0).abs() < 1e-13);
        assert!((m3 - a.powi(4) * b / 270.0).abs() < 1e-13);
        // Clockwise, the same.
        let q = [p[2], p[1], p[0]];
        assert!((moments_u(&q).3 - a.powi(4) * b / 270.0).abs() < 1e-13);
    }

    /// A seed-like outline in the seed's frame, put into an image (turned
    /// by 35°, scaled, moved, `y` down), comes back to the seed's frame to
    /// round-off; with either flag it comes back turned over.
    #[test]
    fn an_outline_in_an_image_comes_back_to_the_seed_frame() {
        // Nut end narrow at y = 0, a straight leading edge at x = 0, the
        // trailing edge bulging towards the tip.
        let mut seed: Vec<[f64; 2]> = vec![[0.0, 0.0], [0.0, 40.0]];
        for k in 0..=40 {
            let y = 40.0 - k as f64;
            let t = y / 40.0;
            seed.push([2.0 + 10.0 * (t * (1.0 - t) * 4.0).powf(0.7) * t.sqrt(), y]);
        }
        let (h0, s0) = hints(&seed);
        assert!(
            h0 > 1.0 && s0 > 0.0,
            "the rules hold on the seed itself: {h0} {s0}"
        );
        let m = PlaneMoments::of_polygon(&seed);
        let cx = m.sx / m.a;
        let (s, c) = 35f64.to_radians().sin_cos();
        let image: Vec<[f64; 2]> = seed
            .iter()
            .map(|q| {
                let (x, y) = (q[0] * 8.0, q[1] * 8.0);
                [300.0 + x * c - y * s, 200.0 - (x * s + y * c)]
            })
            .collect();
        let (back, r) = to_seed_frame(&image, false, false);
        assert!(r.nut_end_ratio > 1.0 && r.chord_skewness > 0.0, "{r:?}");
        for (q, b) in seed.iter().zip(&back) {
            assert!(
                ((q[0] - cx) * 8.0 - b[0]).abs() < 1e-9 && (q[1] * 8.0 - b[1]).abs() < 1e-9,
                "{q:?} -> {b:?}"
            );
        }
        let (flipped, r) = to_seed_frame(&image, true, false);
        assert!(r.nut_end_ratio < 1.0, "{r:?}");
        let top = flipped.iter().map(|q| q[1]).fold(0.0, f64::max);
        assert!((top - 320.0).abs() < 1e-9);
        let (_, r) = to_seed_frame(&image, false, true);
        assert!(r.chord_skewness < 0.0, "{r:?}");
    }
}
