//! The thesis's parametric planform (MODEL §3) as a planform kind: its
//! span from 0 to `b`, the nut of radius `r_n`, the straight leading edge
//! and the chord `c(y)` of `geometry.rs` (the trapezium to `y*`, then the
//! quarter circle), with the kink at `y*` honoured by every quadrature.

use crate::model::geometry::Geometry;
use crate::model::mass::{MassProperties, Part, PlaneMoments};
use crate::model::planform::{uniform_edges, Parametric, Planform};
use crate::model::quadrature::gauss_legendre;

impl Planform for Parametric {
    fn span_range(&self, g: &Geometry) -> (f64, f64) {
        (0.0, g.b)
    }

    fn nut_axes(&self, g: &Geometry) -> [f64; 3] {
        [g.r_n, g.r_n, g.h_n]
    }

    fn wing_area(&self, g: &Geometry) -> f64 {
        g.area_quarter() + g.area_trapezium_wing()
    }

    fn volume(&self, g: &Geometry) -> f64 {
        g.volume_wing() + g.volume_nut() + g.volume_rod()
    }

    fn tip(&self, g: &Geometry) -> (f64, f64) {
        (-g.r_n, g.b)
    }

    fn overall_length(&self, g: &Geometry) -> f64 {
        g.r_n + g.b
    }

    fn cuts_anywhere(&self) -> bool {
        false
    }

    fn midpoint_cuts(&self, g: &Geometry, n: usize) -> (Vec<(f64, f64, f64)>, f64) {
        let dy = g.b / n as f64;
        let p = (0..n)
            .map(|j| {
                let y = (j as f64 + 0.5) * dy;
                (y, g.chord(y), g.x_le())
            })
            .collect();
        (p, dy)
    }

    fn strip_edges(&self, g: &Geometry, n: usize) -> Vec<f64> {
        if n >= 2 && g.y_star > 0.0 && g.y_star < g.b {
            let n1 = ((n as f64 * g.y_star / g.b).round() as usize).clamp(1, n - 1);
            let n2 = n - n1;
            (0..=n1)
                .map(|i| g.y_star * i as f64 / n1 as f64)
                .chain((1..=n2).map(|i| g.y_star + (g.b - g.y_star) * i as f64 / n2 as f64))
                .collect()
        } else {
            uniform_edges(g, n)
        }
    }

    fn strip_samples(
        &self,
        g: &Geometry,
        (lo, hi): (f64, f64),
        _k: usize,
        nodes: &[f64],
        weights: &[f64],
    ) -> Vec<(f64, f64, f64, f64)> {
        let (mid, dy) = (0.5 * (lo + hi), hi - lo);
        parametric_nodes(g, lo, hi, nodes, weights)
            .into_iter()
            .map(|(y, w)| {
                let c = g.chord(y).max(0.0);
                ((y - mid) / (0.5 * dy), w * c, c, g.x_le())
            })
            .collect()
    }

    fn chord_across(
        &self,
        g: &Geometry,
        (lo, hi): (f64, f64),
        t: f64,
        _samples: &[(f64, f64, f64, f64)],
    ) -> (f64, f64) {
        let (mid, dy) = (0.5 * (lo + hi), hi - lo);
        (g.chord(mid + 0.5 * dy * t).max(0.0), g.x_le())
    }

    fn lamina_between(&self, g: &Geometry, _one: &MassProperties, y: f64, hi: Option<f64>) -> Part {
        match hi {
            None => parametric_beyond(g, y).plate(g.t_w),
            Some(h) => (parametric_beyond(g, y) - parametric_beyond(g, h.min(g.b))).plate(g.t_w),
        }
    }

    fn outline_sampled(&self, g: &Geometry, k: usize) -> Vec<[f64; 2]> {
        let ys = (0..=k).map(|i| g.b * i as f64 / k as f64);
        let le = ys.clone().map(|y| [g.x_le(), y]);
        let te: Vec<[f64; 2]> = ys.map(|y| [g.x_te(y), y]).collect();
        le.chain(te.into_iter().rev()).collect()
    }

    fn outline_drawn(&self, g: &Geometry, arc: usize) -> Vec<[f64; 2]> {
        let mut outline = vec![[g.x_le(), 0.0], [g.x_le(), g.b]];
        // The tip quarter circle about (−r_n, y*) of radius c = 1, from the
        // tip back to the maximum chord, then the straight trailing edge.
        for k in 1..arc {
            let phi = std::f64::consts::FRAC_PI_2 * (1.0 - k as f64 / arc as f64);
            outline.push([g.x_le() + phi.cos(), g.y_star + phi.sin()]);
        }
        outline.push([g.x_te(g.y_star), g.y_star]);
        outline.push([g.x_te(0.0), 0.0]);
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
