//! Drag on the nut (MODEL §11.1): a quadratic drag on the oblate spheroid's
//! area projected normal to its relative wind, applied at its centre.

use crate::model::aero::Loads;
use crate::model::geometry::Geometry;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// The nut as a bluff body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NutDrag {
    /// Nut centre (the C origin) relative to G, in B [c].
    pub r: Vector3<f64>,
    /// In-plane semi-axis `r_n` [c].
    pub r_n: f64,
    /// Semi-axis along `z`, `h_n` [c].
    pub h_n: f64,
    /// Drag coefficient on the projected area.
    pub cd: f64,
}

impl NutDrag {
    /// The nut of `geo` seen from the CG `cg_c`.
    pub fn new(geo: &Geometry, cg_c: &Vector3<f64>, cd: f64) -> NutDrag {
        NutDrag {
            r: -cg_c,
            r_n: geo.r_n,
            h_n: geo.h_n,
            cd,
        }
    }

    /// Area of the spheroid's shadow on a plane normal to the unit vector
    /// `n`: `π sqrt((r h n_x)² + (r h n_y)² + (r² n_z)²)`.
    pub fn projected_area(&self, n: &Vector3<f64>) -> f64 {
        let (r, h) = (self.r_n, self.h_n);
        PI * ((r * h * n.x).powi(2) + (r * h * n.y).powi(2) + (r * r * n.z).powi(2)).sqrt()
    }

    /// Adds the drag for the CG velocity `u` (relative to the air) and spin
    /// `omega`, both in B.
    #[inline]
    pub fn add(&self, u: &Vector3<f64>, omega: &Vector3<f64>, loads: &mut Loads) {
        let wind = -(u + omega.cross(&self.r));
        let w2 = wind.norm_squared();
        if w2 == 0.0 {
            return;
        }
        let w = w2.sqrt();
        let f = 0.5 * w * self.cd * self.projected_area(&(wind / w)) * wind;
        loads.force += f;
        loads.moment += self.r.cross(&f);
    }
}
