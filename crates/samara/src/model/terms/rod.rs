//! Cross-flow drag on the leading-edge rod (MODEL §11.2): the rod is cut at
//! the wing's span stations; each piece feels a quadratic drag on the
//! velocity normal to the rod axis (`y_B`), the axial part being dropped
//! (the cross-flow principle for a slender cylinder).

use crate::model::geometry::Rod;
use crate::model::strips::{Loads, Strips};
use nalgebra::Vector3;

/// The rod's pieces.
#[derive(Debug, Clone, PartialEq)]
pub struct RodDrag {
    /// Piece centres relative to G, in B [c].
    pub points: Vec<Vector3<f64>>,
    /// `½ C_D D w` per piece, `w` its length inside the rod [c²].
    pub k: Vec<f64>,
}

impl RodDrag {
    /// The pieces of `rod` at the stations of `strips`, seen from `cg_c`.
    pub fn new(rod: &Rod, cg_c: &Vector3<f64>, strips: &Strips, cd: f64) -> RodDrag {
        let (y0, y1) = rod.ends();
        let half = 0.5 * strips.dy;
        let mut points = Vec::new();
        let mut k = Vec::new();
        for y in (0..strips.count).map(|j| strips.middle(j)) {
            let width = ((y + half).min(y1) - (y - half).max(y0)).max(0.0);
            if width > 0.0 {
                points.push(Vector3::new(rod.x, y, 0.0) - cg_c);
                k.push(0.5 * cd * rod.diameter * width);
            }
        }
        RodDrag { points, k }
    }

    /// Adds the drag for the CG velocity `u` (relative to the air) and spin
    /// `omega`, both in B.
    #[inline]
    pub fn add(&self, u: &Vector3<f64>, omega: &Vector3<f64>, loads: &mut Loads) {
        for (r, k) in self.points.iter().zip(&self.k) {
            let v = u + omega.cross(r);
            let wind = Vector3::new(-v.x, 0.0, -v.z);
            let w = wind.norm();
            let f = k * w * wind;
            loads.force += f;
            loads.moment += r.cross(&f);
        }
    }
}
