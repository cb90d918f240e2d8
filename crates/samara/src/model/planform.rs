//! What depends on the kind of planform, in one place (MODEL §3, §13).
//!
//! A wing's planform is the thesis's parametric one (its formulas in
//! `geometry.rs`: the straight leading edge, the chord `c(y)`) or the
//! outline of a measured seed (`specimen.rs`). Everything that asks which
//! one it is lives here, one `match` arm per kind: the span and the nut,
//! the wing's area and the seed's volume, the tip and the overall length,
//! the chord and leading edge the strips sample (both strip rules), a
//! piece of the lamina between two span stations (a rotor's hinged
//! pieces), the outline as a polygon (the rotor's fit, the viewer), and
//! what a measured seed alone has (its length unit, a given pod volume,
//! its morphology in SI). A new kind is its own file, a variant of
//! [`PlanformKind`] (in `geometry.rs`), and an arm in each function here.

use crate::model::geometry::{Geometry, PlanformKind};
use crate::model::mass::{MassProperties, Part, PlaneMoments};
use crate::model::quadrature::gauss_legendre;
use crate::model::specimen::{Morphology, Specimen};
use nalgebra::{Matrix3, Vector3};

impl Geometry {
    /// The measured seed this planform is the outline of, if it is one:
    /// for what only a measured seed has (its weighings, its SI sizes).
    pub fn specimen(&self) -> Option<&Specimen> {
        match &self.planform {
            PlanformKind::Measured(sp) => Some(sp),
            PlanformKind::Parametric => None,
        }
    }

    /// The wing's span range [c]: from its root end (0, or a measured
    /// outline's nut end) to the tip.
    pub fn span_range(&self) -> (f64, f64) {
        match &self.planform {
            PlanformKind::Measured(sp) => sp.y_range,
            PlanformKind::Parametric => (0.0, self.b),
        }
    }

    /// The nut's semi-axes: chordwise, spanwise, normal [c].
    pub fn nut_axes(&self) -> [f64; 3] {
        match &self.planform {
            PlanformKind::Measured(sp) => sp.nut_axes,
            PlanformKind::Parametric => [self.r_n, self.r_n, self.h_n],
        }
    }

    /// Wing area `S = A_1 + A_2`, the reference area of the force
    /// coefficients [c²].
    pub fn wing_area(&self) -> f64 {
        match &self.planform {
            PlanformKind::Measured(sp) => sp.wing.a,
            PlanformKind::Parametric => self.area_quarter() + self.area_trapezium_wing(),
        }
    }

    /// Total volume `V_s` for buoyancy (parts superposed) [c³].
    pub fn volume(&self) -> f64 {
        match &self.planform {
            // MODEL §13.5: the nut and the wing at its mean thickness.
            PlanformKind::Measured(_) => self.volume_wing() + self.volume_nut(),
            PlanformKind::Parametric => self.volume_wing() + self.volume_nut() + self.volume_rod(),
        }
    }

    /// The wing tip `(−r_n, b)` in C [c].
    pub fn tip(&self) -> (f64, f64) {
        match &self.planform {
            PlanformKind::Measured(sp) => (sp.tip[0], sp.tip[1]),
            PlanformKind::Parametric => (-self.r_n, self.b),
        }
    }

    /// The overall length, nut end to wing tip, as a botanist measures it
    /// [c]: the measured outline's, or `r_n + b` for the parametric seed.
    pub fn overall_length(&self) -> f64 {
        match &self.planform {
            PlanformKind::Measured(sp) => sp.length(),
            PlanformKind::Parametric => self.r_n + self.b,
        }
    }

    /// The seed's own length unit in mm, when it has one (a measured seed's
    /// chord); the parametric seed's comes from `[units]`.
    pub fn own_chord_mm(&self) -> Option<f64> {
        match &self.planform {
            PlanformKind::Measured(sp) => Some(sp.chord_m * 1e3),
            PlanformKind::Parametric => None,
        }
    }

    /// A measured seed with its volume given (a flooded pod, MODEL
    /// §15.5): the area and mean thickness of one wing's plate [c², c].
    pub fn given_plate(&self) -> Option<(f64, f64)> {
        match &self.planform {
            PlanformKind::Measured(sp) if sp.volume_given => Some((sp.wing.a, sp.wing_thickness)),
            _ => None,
        }
    }

    /// A measured seed's morphology in SI (fluid density `rho_f`, gravity
    /// `g`); none for the parametric seed, which has no size of its own.
    pub fn morphology(&self, rho_f: f64, g: f64) -> Option<Morphology> {
        self.specimen().map(|sp| sp.morphology(rho_f, g))
    }

    /// Whether a rotor's hinge may cut the wing anywhere along its span:
    /// a measured outline is cut anywhere, its part under the nut taken
    /// out; the parametric wing only beyond its nut's half disk (MODEL
    /// §14).
    pub fn cuts_anywhere(&self) -> bool {
        matches!(self.planform, PlanformKind::Measured(_))
    }

    /// The midpoint rule's strips: `n` equal strips over the span, each
    /// `(station, chord, leading edge)` at its middle, and their width.
    pub(crate) fn midpoint_cuts(&self, n: usize) -> (Vec<(f64, f64, f64)>, f64) {
        match &self.planform {
            PlanformKind::Measured(sp) => sp.strips(n),
            PlanformKind::Parametric => {
                let dy = self.b / n as f64;
                let p = (0..n)
                    .map(|j| {
                        let y = (j as f64 + 0.5) * dy;
                        (y, self.chord(y), self.x_le())
                    })
                    .collect();
                (p, dy)
            }
        }
    }

    /// The Gauss rule's strip edges: `n` equal widths over the span,
    /// except that the parametric planform's kink at `y*` is an edge (the
    /// load per unit chord has a kink there, which inside a strip would
    /// hold the rule to second order).
    pub(crate) fn strip_edges(&self, n: usize) -> Vec<f64> {
        let (y0, y1) = self.span_range();
        let dy = (y1 - y0) / n as f64;
        match &self.planform {
            PlanformKind::Parametric if n >= 2 && self.y_star > 0.0 && self.y_star < self.b => {
                let n1 = ((n as f64 * self.y_star / self.b).round() as usize).clamp(1, n - 1);
                let n2 = n - n1;
                (0..=n1)
                    .map(|i| self.y_star * i as f64 / n1 as f64)
                    .chain(
                        (1..=n2)
                            .map(|i| self.y_star + (self.b - self.y_star) * i as f64 / n2 as f64),
                    )
                    .collect()
            }
            _ => (0..=n).map(|i| y0 + dy * i as f64).collect(),
        }
    }

    /// The wing between the stations `lo` and `hi` sampled at `k` points
    /// (the parametric chord at the Gauss–Legendre `nodes` and `weights`
    /// of `k` points, or `k` exact slabs of an outline), each `(t, area,
    /// chord, leading edge)` with `t` in `−1..1` across the strip.
    pub(crate) fn strip_samples(
        &self,
        lo: f64,
        hi: f64,
        k: usize,
        nodes: &[f64],
        weights: &[f64],
    ) -> Vec<(f64, f64, f64, f64)> {
        let (mid, dy) = (0.5 * (lo + hi), hi - lo);
        match &self.planform {
            PlanformKind::Parametric => parametric_nodes(self, lo, hi, nodes, weights)
                .into_iter()
                .map(|(y, w)| {
                    let c = self.chord(y).max(0.0);
                    ((y - mid) / (0.5 * dy), w * c, c, self.x_le())
                })
                .collect(),
            PlanformKind::Measured(sp) => {
                let (cuts, h) = sp.slabs(lo, hi, k);
                cuts.into_iter()
                    .map(|(y, c, x)| ((y - mid) / (0.5 * dy), c * h, c, x))
                    .collect()
            }
        }
    }

    /// The chord and leading edge at `t` (in `−1..1`) across the strip
    /// from `lo` to `hi`: the parametric chord there, or an outline's
    /// nearest of the strip's `samples` ([`Geometry::strip_samples`]).
    pub(crate) fn chord_across(
        &self,
        lo: f64,
        hi: f64,
        t: f64,
        samples: &[(f64, f64, f64, f64)],
    ) -> (f64, f64) {
        let (mid, dy) = (0.5 * (lo + hi), hi - lo);
        match &self.planform {
            PlanformKind::Parametric => (self.chord(mid + 0.5 * dy * t).max(0.0), self.x_le()),
            PlanformKind::Measured(_) => samples
                .iter()
                .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
                .map_or((0.0, 0.0), |s| (s.2, s.3)),
        }
    }

    /// The lamina of one wing between the stations `y` and `hi` (to the
    /// tip without `hi`), less what lies under a measured seed's nut, with
    /// the mass of one wing's lamina from `one`: its mass, first moment and
    /// inertia about the C origin, exactly.
    pub(crate) fn lamina_between(&self, one: &MassProperties, y: f64, hi: Option<f64>) -> Part {
        let top = hi.unwrap_or(f64::MAX);
        match &self.planform {
            PlanformKind::Measured(sp) => {
                let piece = crate::plane::clip_slab(&sp.outline, y, top);
                let mut w = PlaneMoments::of_polygon(&piece);
                if y < sp.nut_axes[1] {
                    w = w - PlaneMoments::of_polygon(&crate::plane::clip_slab(
                        &sp.nut_part,
                        y,
                        top,
                    ));
                }
                // The lamina's areal density; it has no thickness (MODEL §13.3).
                let sigma = one.m_wing_quarter / sp.wing.a;
                let j = Matrix3::new(w.sxx, w.sxy, 0.0, w.sxy, w.syy, 0.0, 0.0, 0.0, 0.0) * sigma;
                Part {
                    mass: sigma * w.a,
                    first: Vector3::new(sigma * w.sx, sigma * w.sy, 0.0),
                    inertia_o: Matrix3::identity() * j.trace() - j,
                }
            }
            PlanformKind::Parametric => match hi {
                None => parametric_beyond(self, y).plate(self.t_w),
                Some(h) => (parametric_beyond(self, y) - parametric_beyond(self, h.min(self.b)))
                    .plate(self.t_w),
            },
        }
    }

    /// The outline as a polygon in C [c] for a geometric test: a measured
    /// seed's own; the parametric planform's edges at `k + 1` stations.
    pub fn outline_sampled(&self, k: usize) -> Vec<[f64; 2]> {
        match &self.planform {
            PlanformKind::Measured(sp) => sp.outline.clone(),
            PlanformKind::Parametric => {
                let ys = (0..=k).map(|i| self.b * i as f64 / k as f64);
                let le = ys.clone().map(|y| [self.x_le(), y]);
                let te: Vec<[f64; 2]> = ys.map(|y| [self.x_te(y), y]).collect();
                le.chain(te.into_iter().rev()).collect()
            }
        }
    }

    /// The outline as a figure draws it: a measured seed's own (nut
    /// included), or the parametric planform with its tip arc in `arc`
    /// pieces.
    pub fn outline_drawn(&self, arc: usize) -> Vec<[f64; 2]> {
        if let PlanformKind::Measured(sp) = &self.planform {
            return sp.outline.clone();
        }
        let mut outline = vec![[self.x_le(), 0.0], [self.x_le(), self.b]];
        // The tip quarter circle about (−r_n, y*) of radius c = 1, from the
        // tip back to the maximum chord, then the straight trailing edge.
        for k in 1..arc {
            let phi = std::f64::consts::FRAC_PI_2 * (1.0 - k as f64 / arc as f64);
            outline.push([self.x_le() + phi.cos(), self.y_star + phi.sin()]);
        }
        outline.push([self.x_te(self.y_star), self.y_star]);
        outline.push([self.x_te(0.0), 0.0]);
        outline
    }
}

/// Quadrature nodes and weights for `∫ f dy` over `[a, b]` of the
/// parametric planform: Gauss–Legendre on each piece between the chord's
/// kink at `y*`, and on the piece that ends at the tip in `s` with
/// `y = b_tip − s²`, which makes the quarter circle's `sqrt(b_tip − y)`
/// smooth. Exact to rounding for the chord's own integrals.
fn parametric_nodes(
    geo: &Geometry,
    a: f64,
    b: f64,
    nodes: &[f64],
    weights: &[f64],
) -> Vec<(f64, f64)> {
    let mut cuts = vec![a];
    if geo.y_star > a && geo.y_star < b {
        cuts.push(geo.y_star);
    }
    cuts.push(b);
    let mut out = Vec::new();
    for p in cuts.windows(2) {
        let (lo, hi) = (p[0], p[1]);
        if hi >= geo.b * (1.0 - 1e-12) && lo >= geo.y_star {
            // s from 0 (the tip) to sqrt(b_tip − lo).
            let top = (geo.b - lo).max(0.0).sqrt();
            for (u, w) in nodes.iter().zip(weights) {
                let sv = 0.5 * top * (u + 1.0);
                out.push((geo.b - sv * sv, 0.5 * top * w * 2.0 * sv));
            }
        } else {
            for (u, w) in nodes.iter().zip(weights) {
                out.push((0.5 * (lo + hi) + 0.5 * (hi - lo) * u, 0.5 * (hi - lo) * w));
            }
        }
    }
    out
}

/// Area moments of the parametric planform beyond `y` (`y > r_n`, so the
/// nut's half disk is behind it): Gauss–Legendre in `y` on the trapezium's
/// piece (polynomial: exact) and on the quarter circle's in `s` with
/// `y = b − s²`, where its chord `s √(2 − s²)` is smooth — rounding-exact.
fn parametric_beyond(geo: &Geometry, y: f64) -> PlaneMoments {
    let (nodes, weights) = gauss_legendre(24);
    let mut pts: Vec<(f64, f64)> = Vec::new();
    if y < geo.y_star {
        for (u, w) in nodes.iter().zip(&weights) {
            let h = geo.y_star - y;
            pts.push((y + 0.5 * h * (u + 1.0), 0.5 * h * w));
        }
    }
    let top = (geo.b - y.max(geo.y_star)).max(0.0).sqrt();
    for (u, w) in nodes.iter().zip(&weights) {
        let sv = 0.5 * top * (u + 1.0);
        pts.push((geo.b - sv * sv, 0.5 * top * w * 2.0 * sv));
    }
    let x0 = geo.x_le();
    let mut m = PlaneMoments::default();
    for (yy, w) in pts {
        let x1 = geo.x_te(yy);
        let (c, sx, sxx) = (
            x1 - x0,
            0.5 * (x1 * x1 - x0 * x0),
            (x1.powi(3) - x0.powi(3)) / 3.0,
        );
        m.a += w * c;
        m.sx += w * sx;
        m.sy += w * yy * c;
        m.sxx += w * sxx;
        m.syy += w * yy * yy * c;
        m.sxy += w * yy * sx;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_planform_beyond_the_maximum_chord_is_the_quarter_disk() {
        let geo = Geometry::new(&Default::default()).unwrap();
        let got = parametric_beyond(&geo, geo.y_star);
        let want = PlaneMoments::quarter_disk(1.0, geo.x_le(), geo.y_star);
        for (g, w) in [
            (got.a, want.a),
            (got.sx, want.sx),
            (got.sy, want.sy),
            (got.sxx, want.sxx),
            (got.syy, want.syy),
            (got.sxy, want.sxy),
        ] {
            assert!((g - w).abs() < 1e-14 * w.abs().max(1.0), "{g} vs {w}");
        }
        // And beyond y = r_n it is the whole wing less the trapezium's first
        // r_n of span (closed forms of MODEL §3.2, the nut's half disk lying
        // wholly before it).
        let y = geo.r_n;
        let whole = PlaneMoments::quarter_disk(1.0, geo.x_le(), geo.y_star)
            + PlaneMoments::trapezium(geo.r_n, geo.h / geo.y_star, geo.y_star)
            - PlaneMoments::trapezium(geo.r_n, geo.h / geo.y_star, y);
        let got = parametric_beyond(&geo, y);
        assert!((got.a - whole.a).abs() < 1e-14 && (got.syy - whole.syy).abs() < 1e-13);
        assert!((got.sxy - whole.sxy).abs() < 1e-14 && (got.sxx - whole.sxx).abs() < 1e-14);
    }
}
