//! A measured seed's outline (MODEL §13) as a planform kind: its span from
//! the nut end to the tip, its nut ellipsoid, the strips cut from the
//! outline polygon (exact slabs), the lamina between stations less the part
//! under the nut, and what only a measured seed has (its length unit, a
//! given pod volume, its weighings).

use crate::model::geometry::Geometry;
use crate::model::mass::{MassProperties, Part, PlaneMoments};
use crate::model::planform::Planform;
use crate::model::specimen::Specimen;
use nalgebra::{Matrix3, Vector3};

impl Planform for Specimen {
    fn specimen(&self) -> Option<&Specimen> {
        Some(self)
    }

    fn span_range(&self, _: &Geometry) -> (f64, f64) {
        self.y_range
    }

    fn nut_axes(&self, _: &Geometry) -> [f64; 3] {
        self.nut_axes
    }

    fn wing_area(&self, _: &Geometry) -> f64 {
        self.wing.a
    }

    fn volume(&self, g: &Geometry) -> f64 {
        // MODEL §13.5: the nut and the wing at its mean thickness.
        g.volume_wing() + g.volume_nut()
    }

    fn tip(&self, _: &Geometry) -> (f64, f64) {
        (self.tip[0], self.tip[1])
    }

    fn overall_length(&self, _: &Geometry) -> f64 {
        self.length()
    }

    fn own_chord_mm(&self) -> Option<f64> {
        Some(self.chord_m * 1e3)
    }

    fn given_plate(&self) -> Option<(f64, f64)> {
        self.volume_given
            .then_some((self.wing.a, self.wing_thickness))
    }

    fn cuts_anywhere(&self) -> bool {
        true
    }

    fn midpoint_cuts(&self, _: &Geometry, n: usize) -> (Vec<(f64, f64, f64)>, f64) {
        self.strips(n)
    }

    fn strip_samples(
        &self,
        _: &Geometry,
        (lo, hi): (f64, f64),
        k: usize,
        _nodes: &[f64],
        _weights: &[f64],
    ) -> Vec<(f64, f64, f64, f64)> {
        let (mid, dy) = (0.5 * (lo + hi), hi - lo);
        let (cuts, h) = self.slabs(lo, hi, k);
        cuts.into_iter()
            .map(|(y, c, x)| ((y - mid) / (0.5 * dy), c * h, c, x))
            .collect()
    }

    fn chord_across(
        &self,
        _: &Geometry,
        _: (f64, f64),
        t: f64,
        samples: &[(f64, f64, f64, f64)],
    ) -> (f64, f64) {
        samples
            .iter()
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
            .map_or((0.0, 0.0), |s| (s.2, s.3))
    }

    fn lamina_between(&self, _: &Geometry, one: &MassProperties, y: f64, hi: Option<f64>) -> Part {
        let top = hi.unwrap_or(f64::MAX);
        let piece = crate::plane::clip_slab(&self.outline, y, top);
        let mut w = PlaneMoments::of_polygon(&piece);
        if y < self.nut_axes[1] {
            w = w - PlaneMoments::of_polygon(&crate::plane::clip_slab(&self.nut_part, y, top));
        }
        // The lamina's areal density; it has no thickness (MODEL §13.3).
        let sigma = one.m_wing_quarter / self.wing.a;
        let j = Matrix3::new(w.sxx, w.sxy, 0.0, w.sxy, w.syy, 0.0, 0.0, 0.0, 0.0) * sigma;
        Part {
            mass: sigma * w.a,
            first: Vector3::new(sigma * w.sx, sigma * w.sy, 0.0),
            inertia_o: Matrix3::identity() * j.trace() - j,
        }
    }

    fn outline_sampled(&self, _: &Geometry, _: usize) -> Vec<[f64; 2]> {
        self.outline.clone()
    }

    fn outline_drawn(&self, _: &Geometry, _: usize) -> Vec<[f64; 2]> {
        self.outline.clone()
    }
}
