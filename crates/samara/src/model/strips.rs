//! The span strips of a seed (MODEL §5, §13.4): where the blade-element
//! loads are taken — by the midpoint rule, or two load points per strip
//! at the Gauss nodes of `c dy` — laid out once as flat arrays; and the
//! loads they sum to. Below both the wing loop (`aero`) and the optional
//! terms (`terms/`), which use these and nothing else of each other's.

use crate::config::StripRule;
use crate::error::{Error, Result};
use crate::model::geometry::Geometry;
use crate::model::lanes::LANES;
pub use crate::model::quadrature::gauss_legendre;
use nalgebra::Vector3;

/// Largest strip count accepted.
pub use crate::config::MAX_STRIPS;

/// The span strips of one seed, stored as parallel arrays.
#[derive(Debug, Clone, PartialEq)]
pub struct Strips {
    /// Number of load points: the strips `N`, or `2N` with the Gauss rule.
    pub n: usize,
    /// Number of strips `N`.
    pub count: usize,
    /// Strip width `Δy = b/N` [c].
    pub dy: f64,
    /// Root end of the first strip in C [c].
    pub y0: f64,
    /// Strip mid-span station `y_j` in C [c].
    pub y_c: Vec<f64>,
    /// Local chord `c_j` [c].
    pub chord: Vec<f64>,
    /// Leading edge `x` of strip `j` in C [c] (constant on the parametric
    /// seed, from the outline on a measured one).
    pub x_le: Vec<f64>,
    /// Quarter-chord point, x component [c], relative to the strips'
    /// origin in their piece's axes: the nut centre, in C, for the wing as
    /// laid out ([`crate::model::aero::Aero::strips`]); a piece's own origin
    /// for the strips the loads are taken on
    /// ([`crate::model::aero::Wings::parts`]: G for one flat wing, the nut
    /// centre or a hinge on a rotor). The stations `y_c` and `x_le` are in
    /// C whatever the origin.
    pub rx: Vec<f64>,
    /// Quarter-chord point, y component [c], from the same origin as `rx`.
    pub ry: Vec<f64>,
    /// The `x` in B of the chord point whose normal velocity sets the
    /// strip's angle of attack (MODEL §15.3): `rx` at the quarter chord,
    /// `rx + c/2` at the three-quarter chord [c]. Padded like `rx`.
    pub(crate) rk: Vec<f64>,
    /// Whether `rk` differs from `rx` (the three-quarter-chord rule): the
    /// coefficients are then read at `rk`'s wind, the force directions
    /// and dynamic pressure taken at the quarter chord's.
    pub(crate) split: bool,
    /// `½ c_j Δy`: force per `|W| × (coefficient-weighted wind)`; the
    /// arrays `rx, ry, kf, km` are padded to a multiple of [`LANES`]
    /// with zero-chord strips that carry no load.
    pub(crate) kf: Vec<f64>,
    /// `½ c_j² Δy`: pitching moment per `|W|² C_m`.
    pub(crate) km: Vec<f64>,
}

impl Strips {
    /// Lays out `n` equal strips over `0 ≤ y ≤ b` with quarter-chord points
    /// relative to the point `origin` (C frame; its z component is 0 for
    /// this planar-symmetric seed).
    pub fn new(geo: &Geometry, origin: &Vector3<f64>, n: usize) -> Result<Strips> {
        Strips::with_rule(geo, origin, n, StripRule::Midpoint)
    }

    /// The same, each strip taking its chord by `rule`.
    pub fn with_rule(
        geo: &Geometry,
        origin: &Vector3<f64>,
        n: usize,
        rule: StripRule,
    ) -> Result<Strips> {
        if n == 0 || n > MAX_STRIPS {
            return Err(Error::invalid(
                "aero.strips",
                n,
                format!("must be in 1..={MAX_STRIPS}"),
            ));
        }
        let (points, dy): (Vec<LoadPoint>, f64) = match rule {
            StripRule::Midpoint => {
                let (cuts, dy) = geo.midpoint_cuts(n);
                let p = cuts
                    .into_iter()
                    .map(|(y, c, x)| (y, c, x, c * dy, c * c * dy))
                    .collect();
                (p, dy)
            }
            StripRule::Gauss => gauss_points(geo, n),
        };
        let count = n;
        let n = points.len();
        let y0 = geo.span_range().0;
        let mut s = Strips {
            n,
            count,
            dy,
            y0,
            y_c: Vec::with_capacity(n),
            chord: Vec::with_capacity(n),
            x_le: Vec::with_capacity(n),
            rx: Vec::with_capacity(n),
            ry: Vec::with_capacity(n),
            rk: Vec::new(),
            split: false,
            kf: Vec::with_capacity(n),
            km: Vec::with_capacity(n),
        };
        for (y, c, x_le, area, cc) in points {
            s.y_c.push(y);
            s.chord.push(c);
            s.x_le.push(x_le);
            s.rx.push(x_le + 0.25 * c - origin.x);
            s.ry.push(y - origin.y);
            s.kf.push(0.5 * area);
            s.km.push(0.5 * cc);
        }
        while !s.kf.len().is_multiple_of(LANES) {
            s.rx.push(0.0);
            s.ry.push(0.0);
            s.kf.push(0.0);
            s.km.push(0.0);
        }
        s.rk = s.rx.clone();
        Ok(s)
    }

    /// The load points cut at the hinge stations `ys` (increasing): the
    /// pieces from the root out, each measured from its hinge's point
    /// `(0, y)` (the first from the origin): a strip at a station belongs to
    /// the piece beyond it. Each piece is padded to whole lane groups.
    pub fn split_at_stations(&self, ys: &[f64]) -> Vec<Strips> {
        if ys.is_empty() {
            return vec![self.clone()];
        }
        let empty = Strips {
            y_c: Vec::new(),
            chord: Vec::new(),
            x_le: Vec::new(),
            rx: Vec::new(),
            ry: Vec::new(),
            rk: Vec::new(),
            kf: Vec::new(),
            km: Vec::new(),
            n: 0,
            ..self.clone()
        };
        let mut out = vec![empty; ys.len() + 1];
        for j in 0..self.n {
            let k = ys.iter().take_while(|&&y| self.y_c[j] >= y).count();
            let dy = if k == 0 { 0.0 } else { ys[k - 1] };
            let t = &mut out[k];
            t.n += 1;
            t.y_c.push(self.y_c[j]);
            t.chord.push(self.chord[j]);
            t.x_le.push(self.x_le[j]);
            t.rx.push(self.rx[j]);
            t.ry.push(self.ry[j] - dy);
            t.rk.push(self.rk[j]);
            t.kf.push(self.kf[j]);
            t.km.push(self.km[j]);
        }
        for t in &mut out {
            while !t.kf.len().is_multiple_of(LANES) || t.kf.is_empty() {
                t.rx.push(0.0);
                t.ry.push(0.0);
                t.rk.push(0.0);
                t.kf.push(0.0);
                t.km.push(0.0);
            }
        }
        out
    }

    /// The same strips with their points measured from `o` (in the same
    /// axes) instead: `r − o`, the angle-of-attack point kept on the same
    /// chord point (`rx + c/2` at the three-quarter chord). From the nut
    /// centre, this is the layout [`Strips::with_rule`] gives from `o`, to
    /// the last bit.
    pub fn measured_from(&self, o: &Vector3<f64>) -> Strips {
        let mut t = self.clone();
        for j in 0..self.n {
            t.rx[j] = self.rx[j] - o.x;
            t.ry[j] = self.ry[j] - o.y;
        }
        t.rk = t.rx.clone();
        if self.split {
            t.split = false;
            t.at_three_quarter_chord();
        }
        t
    }

    /// Takes each strip's normal velocity at the three-quarter chord
    /// (MODEL §15.3) instead of the quarter chord.
    pub fn at_three_quarter_chord(&mut self) {
        for j in 0..self.n {
            self.rk[j] = self.rx[j] + 0.5 * self.chord[j];
        }
        self.split = true;
    }

    /// Quarter-chord point of strip `j` relative to the strips' origin, in
    /// their piece's axes [c] (relative to G in B for one flat wing).
    pub fn r(&self, j: usize) -> Vector3<f64> {
        Vector3::new(self.rx[j], self.ry[j], 0.0)
    }

    /// The wing area load point `j` carries [c²].
    pub fn area(&self, j: usize) -> f64 {
        2.0 * self.kf[j]
    }
}

/// A load point: span station, chord, leading edge, the area it carries,
/// and the `∫ c² dy` it carries.
type LoadPoint = (f64, f64, f64, f64, f64);

/// Sub-samples of a strip for its moments.
const STRIP_SAMPLES: usize = 16;

/// The load points of the Gauss rule: two per strip, at the nodes and
/// with the weights of the two-point Gauss rule of the measure `c(y) dy`
/// on the strip, so that `∫ c(y) h(y) dy` over the strip is exact for
/// every cubic `h`, whatever the chord does inside it (the nut, the tip's
/// square root). The strip's moments come from 16 Gauss–Legendre points
/// of the parametric chord, or from 16 exact slabs of a measured outline.
fn gauss_points(geo: &Geometry, n: usize) -> (Vec<LoadPoint>, f64) {
    let (y0, y1) = geo.span_range();
    let dy = (y1 - y0) / n as f64;
    let (nodes, weights) = gauss_legendre(STRIP_SAMPLES);
    let edges = geo.strip_edges(n);
    let mut out = Vec::with_capacity(2 * n);
    for e in edges.windows(2) {
        let (lo, hi) = (e[0], e[1]);
        let (mid, dy) = (0.5 * (lo + hi), hi - lo);
        // (t in −1..1, area, chord, leading edge) of each sub-sample.
        let samples = geo.strip_samples(lo, hi, STRIP_SAMPLES, &nodes, &weights);
        let m = |k: i32| samples.iter().map(|s| s.1 * s.0.powi(k)).sum::<f64>();
        let (m0, m1, m2, m3) = (m(0), m(1), m(2), m(3));
        let chord_at = |t: f64| geo.chord_across(lo, hi, t, &samples);
        let cc = samples.iter().map(|s| s.1 * s.2).sum::<f64>();
        let det = m0 * m2 - m1 * m1;
        let nodes2 = (m0 > 1e-14 * dy && det > 1e-14 * m0 * m0)
            .then(|| {
                // The monic orthogonal polynomial t² + α t + β of the measure.
                let beta = (m1 * m3 - m2 * m2) / det;
                let alpha = (m1 * m2 - m0 * m3) / det;
                let disc = alpha * alpha - 4.0 * beta;
                (disc > 0.0).then(|| {
                    let r = disc.sqrt();
                    ((-alpha - r) / 2.0, (-alpha + r) / 2.0)
                })
            })
            .flatten()
            .filter(|(a, b)| (-1.0..=1.0).contains(a) && (-1.0..=1.0).contains(b) && a < b);
        match nodes2 {
            Some((ta, tb)) => {
                let wa = (m1 - m0 * tb) / (ta - tb);
                let wb = m0 - wa;
                for (t, w) in [(ta, wa), (tb, wb)] {
                    let (c, x) = chord_at(t);
                    // `∫ c² h dy` by the same rule: the weight times the
                    // chord at the node.
                    out.push((mid + 0.5 * dy * t, c, x, w, w * c));
                }
            }
            None => {
                // A strip with (almost) no wing, or all of it at one
                // station: one point at its centroid, and an empty one.
                let t = if m0 > 0.0 { m1 / m0 } else { 0.0 };
                let (c, x) = chord_at(t);
                out.push((mid + 0.5 * dy * t, c, x, m0.max(0.0), cc.max(0.0)));
                out.push((mid, 0.0, x, 0.0, 0.0));
            }
        }
    }
    (out, dy)
}

impl Strips {
    /// The middle of strip `j` (of [`Strips::count`]) in C [c].
    pub fn middle(&self, j: usize) -> f64 {
        self.y0 + (j as f64 + 0.5) * self.dy
    }
}

/// Total aerodynamic force and moment about G, in B
/// (force in `rho_f g c³`, moment in `rho_f g c⁴`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Force in B.
    pub force: Vector3<f64>,
    /// Moment about G in B.
    pub moment: Vector3<f64>,
}
