//! Plane polygons: the measured outline of a seed (MODEL §13.1, §13.3,
//! §13.4). Validation of a traced outline, its exact area moments by
//! Green's theorem, clipping by a convex polygon (Sutherland–Hodgman),
//! and the span strips cut from it.
//!
//! Pure geometry in whatever length unit the points are in. Foundation:
//! used by the configuration (a measured seed's reference chord) and the
//! model; uses only [`crate::error`].

use std::f64::consts::PI;

mod check;
mod orient;
mod table;
pub use check::validate;
#[cfg(test)]
use check::{first_crossing, segments_meet};
pub use orient::{hints, orient_outline, to_seed_frame, Reading};
pub use table::{
    outline_from_csv, outline_from_csv_text, read_outline_table, read_outline_table_file,
    OutlineFrame, OutlineTable,
};

/// Most outline points accepted.
pub const MAX_OUTLINE_POINTS: usize = 100_000;

/// Area moments of a plane region about the origin:
/// `∫dA, ∫x dA, ∫y dA, ∫x² dA, ∫y² dA, ∫xy dA`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlaneMoments {
    /// Area.
    pub a: f64,
    /// First moment in x.
    pub sx: f64,
    /// First moment in y.
    pub sy: f64,
    /// Second moment `∫x²`.
    pub sxx: f64,
    /// Second moment `∫y²`.
    pub syy: f64,
    /// Product moment `∫xy`.
    pub sxy: f64,
}

impl std::ops::Sub for PlaneMoments {
    type Output = PlaneMoments;
    fn sub(self, o: PlaneMoments) -> PlaneMoments {
        PlaneMoments {
            a: self.a - o.a,
            sx: self.sx - o.sx,
            sy: self.sy - o.sy,
            sxx: self.sxx - o.sxx,
            syy: self.syy - o.syy,
            sxy: self.sxy - o.sxy,
        }
    }
}

impl std::ops::Add for PlaneMoments {
    type Output = PlaneMoments;
    fn add(self, o: PlaneMoments) -> PlaneMoments {
        PlaneMoments {
            a: self.a + o.a,
            sx: self.sx + o.sx,
            sy: self.sy + o.sy,
            sxx: self.sxx + o.sxx,
            syy: self.syy + o.syy,
            sxy: self.sxy + o.sxy,
        }
    }
}

impl PlaneMoments {
    /// The exact moments of a polygon (either orientation; the signed
    /// result is made positive).
    pub fn of_polygon(p: &[[f64; 2]]) -> PlaneMoments {
        let mut m = PlaneMoments::default();
        let n = p.len();
        for i in 0..n {
            let [x0, y0] = p[i];
            let [x1, y1] = p[(i + 1) % n];
            let cr = x0 * y1 - x1 * y0;
            m.a += cr;
            m.sx += cr * (x0 + x1);
            m.sy += cr * (y0 + y1);
            m.sxx += cr * (x0 * x0 + x0 * x1 + x1 * x1);
            m.syy += cr * (y0 * y0 + y0 * y1 + y1 * y1);
            m.sxy += cr * (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0);
        }
        let s = if m.a < 0.0 { -1.0 } else { 1.0 };
        PlaneMoments {
            a: s * m.a / 2.0,
            sx: s * m.sx / 6.0,
            sy: s * m.sy / 6.0,
            sxx: s * m.sxx / 12.0,
            syy: s * m.syy / 12.0,
            sxy: s * m.sxy / 24.0,
        }
    }

    /// The exact moments of the ellipse with semi-axes `ax` (along x) and
    /// `ay` centred at `(x0, y0)`.
    pub fn of_ellipse(ax: f64, ay: f64, x0: f64, y0: f64) -> PlaneMoments {
        let a = PI * ax * ay;
        PlaneMoments {
            a,
            sx: a * x0,
            sy: a * y0,
            sxx: a * (ax * ax / 4.0 + x0 * x0),
            syy: a * (ay * ay / 4.0 + y0 * y0),
            sxy: a * x0 * y0,
        }
    }

    /// The centroid `(x̄, ȳ)`.
    pub fn centroid(&self) -> [f64; 2] {
        [self.sx / self.a, self.sy / self.a]
    }
}

/// Twice the signed area (positive counter-clockwise).
pub fn signed_area2(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let ([x0, y0], [x1, y1]) = (p[i], p[(i + 1) % n]);
            x0 * y1 - x1 * y0
        })
        .sum()
}

/// Twice the signed area of the triangle `a b c` (positive when it turns
/// counter-clockwise).
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether `q` lies inside the polygon `p` (even-odd rule).
pub fn contains(p: &[[f64; 2]], q: [f64; 2]) -> bool {
    let n = p.len();
    let mut inside = false;
    for i in 0..n {
        let ([x0, y0], [x1, y1]) = (p[i], p[(i + 1) % n]);
        if (y0 > q[1]) != (y1 > q[1]) {
            let x = x0 + (q[1] - y0) / (y1 - y0) * (x1 - x0);
            if q[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// The part of `input` where `side(p) >= 0` (one Sutherland–Hodgman pass).
fn clip_half(input: &[[f64; 2]], side: &dyn Fn([f64; 2]) -> f64) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity(input.len() + 4);
    for k in 0..input.len() {
        let (p, q) = (input[k], input[(k + 1) % input.len()]);
        let (sp, sq) = (side(p), side(q));
        if sp >= 0.0 {
            out.push(p);
        }
        if (sp >= 0.0) != (sq >= 0.0) {
            let t = sp / (sp - sq);
            out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
        }
    }
    out
}

/// The part of `subject` inside the convex counter-clockwise polygon
/// `clip` (Sutherland–Hodgman). For a non-convex subject the result may
/// hold zero-width bridges, which carry no area: its moments are exact.
pub fn clip_convex(subject: &[[f64; 2]], clip: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut out = subject.to_vec();
    for i in 0..clip.len() {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clip[i], clip[(i + 1) % clip.len()]);
        out = clip_half(&out, &|p| orient(a, b, p));
    }
    out
}

/// The part of `subject` with `y0 <= y <= y1` (a slab, clipped by its two
/// lines only).
pub fn clip_slab(subject: &[[f64; 2]], y0: f64, y1: f64) -> Vec<[f64; 2]> {
    let lower = clip_half(subject, &|p| p[1] - y0);
    if lower.is_empty() {
        return lower;
    }
    clip_half(&lower, &|p| y1 - p[1])
}

/// A convex polygon of `n` vertices on the ellipse with semi-axes `ax`,
/// `ay` centred at `(x0, y0)`, counter-clockwise.
pub fn ellipse_polygon(ax: f64, ay: f64, x0: f64, y0: f64, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / n as f64;
            [x0 + ax * t.cos(), y0 + ay * t.sin()]
        })
        .collect()
}

/// Douglas–Peucker simplification of an open or closed chain: every
/// dropped point lies within `tol` of the kept chain.
pub fn simplify(p: &[[f64; 2]], tol: f64) -> Vec<[f64; 2]> {
    if p.len() < 4 {
        return p.to_vec();
    }
    // Split the closed loop at its first point and the point farthest from
    // it, and simplify the two chains.
    let far = (1..p.len())
        .max_by(|&a, &b| dist2(p[0], p[a]).total_cmp(&dist2(p[0], p[b])))
        .unwrap_or(1);
    let mut keep = vec![false; p.len()];
    keep[0] = true;
    keep[far] = true;
    let mut closed: Vec<[f64; 2]> = p.to_vec();
    closed.push(p[0]);
    let mut keep_c = keep.clone();
    keep_c.push(true);
    dp(&closed, 0, far, tol, &mut keep_c);
    dp(&closed, far, p.len(), tol, &mut keep_c);
    (0..p.len()).filter(|&i| keep_c[i]).map(|i| p[i]).collect()
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

fn dp(p: &[[f64; 2]], i: usize, j: usize, tol: f64, keep: &mut [bool]) {
    let mut stack = vec![(i, j)];
    while let Some((i, j)) = stack.pop() {
        if j <= i + 1 {
            continue;
        }
        let (a, b) = (p[i], p[j]);
        let len = dist2(a, b).sqrt();
        let mut best = (0.0, i);
        for (k, &q) in p.iter().enumerate().take(j).skip(i + 1) {
            let d = if len == 0.0 {
                dist2(a, q).sqrt()
            } else {
                orient(a, b, q).abs() / len
            };
            if d > best.0 {
                best = (d, k);
            }
        }
        if best.0 > tol {
            keep[best.1] = true;
            stack.push((i, best.1));
            stack.push((best.1, j));
        }
    }
}

/// The chord (total length of the outline's intervals) at station `y`
/// through the edges `active`: those crossing the station (`from_above`:
/// the edges over `[y, y + ε)`; otherwise over `(y − ε, y]`).
fn chord_through(
    p: &[[f64; 2]],
    active: &[usize],
    y: f64,
    from_above: bool,
    xs: &mut Vec<f64>,
) -> f64 {
    let n = p.len();
    xs.clear();
    for &i in active {
        let ([x0, y0], [x1, y1]) = (p[i], p[(i + 1) % n]);
        xs.push(if from_above {
            x0 + (y - y0) / (y1 - y0) * (x1 - x0)
        } else {
            // The same interpolation on the outline mirrored in y.
            x0 + (-y - -y0) / (-y1 - -y0) * (x1 - x0)
        });
    }
    xs.sort_by(f64::total_cmp);
    xs.chunks(2)
        .map(|c| if c.len() == 2 { c[1] - c[0] } else { 0.0 })
        .sum()
}

/// The largest chord and where it is: the chord is linear between the
/// vertices' stations, so its maximum is the larger of its limits from
/// above and from below at one of them. One sweep up the stations keeps
/// the edges crossing the current interval between two of them (a few for
/// a seed), so an outline of `n` points costs `O(n log n)`, not `n²`.
pub fn largest_chord(p: &[[f64; 2]]) -> (f64, f64) {
    let n = p.len();
    let mut ys: Vec<f64> = p.iter().map(|q| q[1]).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    let at = |y: f64| ys.partition_point(|&v| v < y);
    // Each edge that is not horizontal crosses the intervals from the
    // station of its lower end up to that of its upper end.
    let mut starts: Vec<Vec<usize>> = vec![Vec::new(); ys.len()];
    let mut ends: Vec<Vec<usize>> = vec![Vec::new(); ys.len()];
    for i in 0..n {
        let (y0, y1) = (p[i][1], p[(i + 1) % n][1]);
        if y0 != y1 {
            starts[at(y0.min(y1))].push(i);
            ends[at(y0.max(y1))].push(i);
        }
    }
    let mut active: Vec<usize> = Vec::new();
    let mut slot = vec![usize::MAX; n];
    let mut xs = Vec::new();
    let mut best = (0.0, ys[0]);
    for (k, &y) in ys.iter().enumerate() {
        let below = chord_through(p, &active, y, false, &mut xs);
        for &e in &ends[k] {
            let s = slot[e];
            active.swap_remove(s);
            if s < active.len() {
                slot[active[s]] = s;
            }
        }
        for &e in &starts[k] {
            slot[e] = active.len();
            active.push(e);
        }
        let above = chord_through(p, &active, y, true, &mut xs);
        let c = above.max(below);
        if c > best.0 {
            best = (c, y);
        }
    }
    best
}

/// The lengths a seed's outline may have, nut end to tip [mm]: a tenth of
/// a millimetre to ten metres (seeds are 5–150 mm; a small rotor blade is
/// inside). Outside, the outline's units or scale are wrong.
pub const SEED_LENGTH_MM: (f64, f64) = (0.1, 1e4);

/// Largest outline CSV accepted [bytes].
pub const MAX_CSV_BYTES: u64 = 10_000_000;

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(w: f64, h: f64, x0: f64, y0: f64) -> Vec<[f64; 2]> {
        vec![[x0, y0], [x0 + w, y0], [x0 + w, y0 + h], [x0, y0 + h]]
    }

    #[test]
    fn a_rectangle_has_the_textbook_moments_in_either_orientation() {
        let (w, h, x0, y0) = (2.0, 3.0, 1.0, -0.5);
        let mut p = rect(w, h, x0, y0);
        for _ in 0..2 {
            let m = PlaneMoments::of_polygon(&p);
            let (cx, cy) = (x0 + w / 2.0, y0 + h / 2.0);
            let a = w * h;
            assert!((m.a - a).abs() < 1e-12);
            assert!((m.sx - a * cx).abs() < 1e-12 && (m.sy - a * cy).abs() < 1e-12);
            assert!((m.sxx - (a * w * w / 12.0 + a * cx * cx)).abs() < 1e-12);
            assert!((m.syy - (a * h * h / 12.0 + a * cy * cy)).abs() < 1e-12);
            assert!((m.sxy - a * cx * cy).abs() < 1e-12);
            p.reverse();
        }
    }

    #[test]
    fn a_fine_ellipse_polygon_tends_to_the_ellipse_at_second_order() {
        let exact = PlaneMoments::of_ellipse(2.0, 1.0, 0.3, 0.7);
        let err = |n| {
            let m = PlaneMoments::of_polygon(&ellipse_polygon(2.0, 1.0, 0.3, 0.7, n));
            ((m.sxx - exact.sxx) / exact.sxx).abs()
        };
        let (e1, e2) = (err(200), err(400));
        let order = (e1 / e2).log2();
        assert!((order - 2.0).abs() < 0.02, "order {order}");
    }

    /// A fixed xorshift stream in `[0, 1)`.
    fn stream(mut s: u64) -> impl FnMut() -> f64 {
        move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The swept largest chord is, to the bit, the chord of every station
    /// evaluated by the direct sum over all edges (a second method, written
    /// here), on star polygons with many edges crossing a station.
    #[test]
    fn the_swept_largest_chord_is_the_direct_one() {
        let direct = |p: &[[f64; 2]]| {
            let chord = |q: &[[f64; 2]], y: f64| {
                let n = q.len();
                let mut xs: Vec<f64> = (0..n)
                    .filter_map(|i| {
                        let ([x0, y0], [x1, y1]) = (q[i], q[(i + 1) % n]);
                        ((y0 > y) != (y1 > y)).then(|| x0 + (y - y0) / (y1 - y0) * (x1 - x0))
                    })
                    .collect();
                xs.sort_by(f64::total_cmp);
                xs.chunks(2)
                    .map(|c| if c.len() == 2 { c[1] - c[0] } else { 0.0 })
                    .sum::<f64>()
            };
            let mirrored: Vec<[f64; 2]> = p.iter().map(|q| [q[0], -q[1]]).collect();
            let mut best = (0.0, f64::NAN);
            let mut ys: Vec<f64> = p.iter().map(|q| q[1]).collect();
            ys.sort_by(f64::total_cmp);
            ys.dedup();
            best.1 = ys[0];
            for &y in &ys {
                let c = chord(p, y).max(chord(&mirrored, -y));
                if c > best.0 {
                    best = (c, y);
                }
            }
            best
        };
        let mut r = stream(0x5EED_0001);
        for n in [3usize, 4, 7, 40, 333] {
            // A star: radius random at evenly spaced angles, some stations
            // repeated (a horizontal edge) by rounding.
            let p: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    let rad = 0.2 + r();
                    [rad * a.cos(), (rad * a.sin() * 8.0).round() / 8.0]
                })
                .collect();
            let (c, y) = largest_chord(&p);
            let (c0, y0) = direct(&p);
            assert_eq!(
                (c.to_bits(), y.to_bits()),
                (c0.to_bits(), y0.to_bits()),
                "{n}"
            );
        }
        assert_eq!(largest_chord(&rect(2.0, 3.0, 0.0, 0.0)), (2.0, 0.0));
    }

    /// The R-tree search finds the same first crossing as the test of every
    /// pair of edges (a second method, written here), on random polygons
    /// (most of which cross themselves) and on simple ones.
    #[test]
    fn the_first_crossing_is_the_one_every_pair_finds() {
        let brute = |p: &[[f64; 2]]| {
            let n = p.len();
            let edge = |i: usize| (p[i], p[(i + 1) % n]);
            for i in 0..n {
                for j in i + 1..n {
                    if (i + 1) % n == j || (j + 1) % n == i {
                        let (a, b) = edge(i);
                        let (c, d) = edge(j);
                        let (sh, oi, oj) = if b == c { (b, a, d) } else { (a, b, c) };
                        if orient(sh, oi, oj) == 0.0
                            && (oi[0] - sh[0]) * (oj[0] - sh[0]) + (oi[1] - sh[1]) * (oj[1] - sh[1])
                                > 0.0
                        {
                            return Some((i, j));
                        }
                        continue;
                    }
                    let ((a, b), (c, d)) = (edge(i), edge(j));
                    if segments_meet(a, b, c, d) {
                        return Some((i, j));
                    }
                }
            }
            None
        };
        let mut r = stream(0x5EED_0002);
        for n in [4usize, 5, 9, 30, 120] {
            for _ in 0..20 {
                let p: Vec<[f64; 2]> = (0..n).map(|_| [r(), r()]).collect();
                assert_eq!(first_crossing(&p), brute(&p), "{p:?}");
            }
            let circle = ellipse_polygon(1.0, 0.5, 0.0, 0.0, n);
            assert_eq!(first_crossing(&circle), None);
        }
    }

    #[test]
    fn bad_outlines_are_named_with_their_line() {
        let line = |i: usize| format!("line {}", i + 2);
        let bowtie = vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        let e = validate("o.csv", bowtie, &line).unwrap_err().to_string();
        assert!(e.contains("crosses itself") && e.contains("line 2"), "{e}");
        // Points on a line enclose nothing (issue 38, item 18: this was
        // called a crossing); a point folding back over an edge crosses.
        let e = validate("o.csv", vec![[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]], &line)
            .unwrap_err()
            .to_string();
        assert!(e.contains("lie on one line"), "{e}");
        let e = validate(
            "o.csv",
            vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
            &line,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("crosses itself"), "{e}");
        // A sliver of no area that does not cross: refused for its area.
        let e = validate("o.csv", vec![[0.0, 0.0], [1.0, 1e-20], [2.0, 0.0]], &line)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no area"), "{e}");
        let e = validate("o.csv", vec![[0.0, 0.0], [1.0, 0.0]], &line)
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least 3"), "{e}");
        let e = validate(
            "o.csv",
            vec![[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]],
            &line,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 3") && e.contains("not finite"), "{e}");
        // Closed with a repeated first point, clockwise: accepted, reoriented.
        let mut cw = rect(1.0, 1.0, 0.0, 0.0);
        cw.reverse();
        cw.push(cw[0]);
        let ok = validate("o.csv", cw, &line).unwrap();
        assert_eq!(ok.len(), 4);
        assert!(signed_area2(&ok) > 0.0);
    }

    #[test]
    fn clipping_a_non_convex_outline_keeps_exact_area() {
        // An L shape, clipped by a square over its corner.
        let l = vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let sq = rect(1.5, 1.5, 0.5, 0.5);
        let m = PlaneMoments::of_polygon(&clip_convex(&l, &sq));
        // Inside the square: [0.5,2]x[0.5,1] and [0.5,1]x[1,2] = 0.75 + 0.5.
        assert!((m.a - 1.25).abs() < 1e-12, "{}", m.a);
        let s = PlaneMoments::of_polygon(&clip_slab(&l, 0.5, 1.5));
        assert!((s.a - (1.0 + 0.5)).abs() < 1e-12, "{}", s.a);
        assert!(contains(&l, [0.5, 1.5]) && !contains(&l, [1.5, 1.5]));
    }

    #[test]
    fn simplification_keeps_corners_and_drops_collinear_points() {
        let mut p = Vec::new();
        for k in 0..10 {
            p.push([k as f64 / 10.0, 0.0]);
        }
        for k in 0..10 {
            p.push([1.0, k as f64 / 10.0]);
        }
        for k in 0..10 {
            p.push([1.0 - k as f64 / 10.0, 1.0]);
        }
        for k in 0..10 {
            p.push([0.0, 1.0 - k as f64 / 10.0]);
        }
        let s = simplify(&p, 1e-9);
        assert_eq!(s.len(), 4, "{s:?}");
    }
}
