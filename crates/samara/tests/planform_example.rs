//! Issue 41, item 8: a new kind of planform written once, in this file
//! alone, as ARCHITECTURE.md's "A new planform kind" says (in the library
//! it is this file's type and `impl Planform` as a file of `model/`, with
//! its `[…]` section and its construction in `Seed::from_config` when a
//! configuration is to name it). Nothing else names it, and the strips
//! (both rules), the loads, the rotor's fit and the viewer's outline all
//! take it up through `Geometry`.
//!
//! The kind is a rectangular wing of chord `c_r` from the span station
//! `y_0` to `y_1`, its leading edge at `x_0`. In pure descent every strip
//! sees `α = 90°`, where the sinusoidal polar gives `C_L = 0` and
//! `C_D = b + c` (MODEL §5.2), so the loads are closed forms in the
//! rectangle's moments: `F_z = q C_D A`, `M_x = q C_D (∫y c − y_G A)`,
//! `M_y = −q C_D (∫x_qc c − x_G A) + q C_M ∫c²`, with `A = c_r (y_1 − y_0)`,
//! `∫y c = c_r (y_1² − y_0²)/2`, `x_qc = x_0 + c_r/4` and
//! `∫c² = c_r² (y_1 − y_0)`.

use nalgebra::Vector3;
use samara::config::{AeroConfig, GeometryConfig, PolarKind, SinusoidalConfig, StripRule};
use samara::model::aero::Aero;
use samara::model::geometry::Geometry;
use samara::model::mass::{MassProperties, Part, PlaneMoments};
use samara::model::planform::Planform;
use std::sync::Arc;

#[derive(Debug, Clone, PartialEq)]
struct Rectangle {
    chord: f64,
    y0: f64,
    y1: f64,
    x0: f64,
}

impl Rectangle {
    fn polygon(&self, lo: f64, hi: f64) -> Vec<[f64; 2]> {
        let (lo, hi) = (lo.max(self.y0), hi.min(self.y1));
        let (a, b) = (self.x0, self.x0 + self.chord);
        vec![[a, lo], [a, hi], [b, hi], [b, lo]]
    }
}

impl Planform for Rectangle {
    fn span_range(&self, _: &Geometry) -> (f64, f64) {
        (self.y0, self.y1)
    }
    fn nut_axes(&self, g: &Geometry) -> [f64; 3] {
        [g.r_n, g.r_n, g.h_n]
    }
    fn wing_area(&self, _: &Geometry) -> f64 {
        self.chord * (self.y1 - self.y0)
    }
    fn volume(&self, g: &Geometry) -> f64 {
        g.volume_wing() + g.volume_nut()
    }
    fn tip(&self, _: &Geometry) -> (f64, f64) {
        (self.x0, self.y1)
    }
    fn overall_length(&self, g: &Geometry) -> f64 {
        g.r_n + self.y1
    }
    fn cuts_anywhere(&self) -> bool {
        true
    }
    fn midpoint_cuts(&self, _: &Geometry, n: usize) -> (Vec<(f64, f64, f64)>, f64) {
        let dy = (self.y1 - self.y0) / n as f64;
        let cuts = (0..n)
            .map(|j| (self.y0 + (j as f64 + 0.5) * dy, self.chord, self.x0))
            .collect();
        (cuts, dy)
    }
    fn strip_samples(
        &self,
        _: &Geometry,
        (lo, hi): (f64, f64),
        _k: usize,
        nodes: &[f64],
        weights: &[f64],
    ) -> Vec<(f64, f64, f64, f64)> {
        // Gauss–Legendre over the strip: t in −1..1, area w c dy/2.
        nodes
            .iter()
            .zip(weights)
            .map(|(&t, &w)| (t, 0.5 * (hi - lo) * w * self.chord, self.chord, self.x0))
            .collect()
    }
    fn chord_across(
        &self,
        _: &Geometry,
        _: (f64, f64),
        _t: f64,
        _: &[(f64, f64, f64, f64)],
    ) -> (f64, f64) {
        (self.chord, self.x0)
    }
    fn lamina_between(&self, g: &Geometry, _: &MassProperties, y: f64, hi: Option<f64>) -> Part {
        PlaneMoments::of_polygon(&self.polygon(y, hi.unwrap_or(self.y1))).plate(g.t_w)
    }
    fn outline_sampled(&self, _: &Geometry, _: usize) -> Vec<[f64; 2]> {
        self.polygon(self.y0, self.y1)
    }
    fn outline_drawn(&self, _: &Geometry, _: usize) -> Vec<[f64; 2]> {
        self.polygon(self.y0, self.y1)
    }
}

const RECT: Rectangle = Rectangle {
    chord: 0.8,
    y0: 0.2,
    y1: 1.8,
    x0: -0.3,
};

fn geometry() -> Geometry {
    let mut g = Geometry::new(&GeometryConfig::default()).unwrap();
    g.planform = Arc::new(RECT);
    g
}

#[test]
fn a_planform_declared_in_one_file_is_cut_into_strips_loaded_and_drawn() {
    let g = geometry();
    let area = RECT.chord * (RECT.y1 - RECT.y0);
    assert_eq!(g.wing_area(), area);
    assert_eq!(g.span_range(), (RECT.y0, RECT.y1));
    // A geometry compares by its planform's kind and data.
    assert_eq!(g, geometry());
    assert_ne!(g, Geometry::new(&GeometryConfig::default()).unwrap());

    let cg = Vector3::new(-0.05, 0.9, 0.0);
    let sin = SinusoidalConfig::default();
    let (cd, cm) = (sin.b + sin.c, -0.01);
    let w = 1.7;
    let q = 0.5 * w * w;
    let first = RECT.chord * (RECT.y1 * RECT.y1 - RECT.y0 * RECT.y0) / 2.0;
    let x_qc = RECT.x0 + RECT.chord / 4.0;
    let c2 = RECT.chord * RECT.chord * (RECT.y1 - RECT.y0);
    let fz = q * cd * area;
    let mx = q * cd * (first - cg.y * area);
    let my = -q * cd * (x_qc * area - cg.x * area) + q * cm * c2;
    for rule in [StripRule::Midpoint, StripRule::Gauss] {
        let cfg = AeroConfig {
            strips: 7,
            strip_rule: rule,
            polar: PolarKind::Sinusoidal,
            ..Default::default()
        };
        let a = Aero::new(&g, &cg, &cfg).unwrap();
        // The strips carry the rectangle's area and first moment exactly
        // (a constant chord: any rule is exact).
        let s = &a.strips;
        let got: f64 = (0..s.n).map(|j| s.area(j)).sum();
        let got_first: f64 = (0..s.n).map(|j| s.area(j) * s.y_c[j]).sum();
        assert!((got - area).abs() < 1e-14, "{rule:?}: {got} vs {area}");
        assert!((got_first - first).abs() < 1e-14, "{rule:?}");
        let l = a.loads(
            &Vector3::new(0.0, 0.0, -w),
            &Vector3::zeros(),
            &Vector3::z(),
        );
        assert!(
            (l.force.z - fz).abs() < 1e-13 * fz,
            "{rule:?}: {} vs {fz}",
            l.force.z
        );
        assert!((l.moment.x - mx).abs() < 1e-13 * fz, "{rule:?}");
        assert!((l.moment.y - my).abs() < 1e-13 * fz, "{rule:?}");
        assert!(l.force.x.abs() < 1e-13 * fz && l.moment.z.abs() < 1e-13 * fz);
    }

    // The viewer draws its outline; the rotor's overlap check reads it too.
    // Outside the nut's box (|x|, |y| ≤ r_n = 0.3) the rectangle spans
    // from its leading edge at (−0.3, 0.3), 45° to one side of the span
    // axis, to its root corner (0.5, 0.2), atan(0.5/0.2) = 68.2° to the
    // other: 113.2° about the nut's axis. Three wings fit (120° each), four
    // do not (90°).
    let v = samara::present::viewer::seed_geometry(&g, [cg.x, cg.y, 0.0]);
    let drawn: Vec<[f64; 2]> = serde_json::from_value(v["planform"].clone()).unwrap();
    assert_eq!(drawn, RECT.polygon(RECT.y0, RECT.y1));
    let fits = |n: u64| {
        let cfg = samara::config::RotorConfig {
            wings: n,
            ..Default::default()
        };
        samara::model::rotor::Rotor::new(&cfg, &g)
            .and_then(|r| r.check_fit(&g, &AeroConfig::default()))
    };
    assert!(fits(3).is_ok());
    let e = fits(4).unwrap_err().to_string();
    assert!(e.contains("113.2 deg"), "{e}");
}
