//! Drag on the nut (MODEL §11.1): a quadratic drag on the oblate spheroid's
//! area projected normal to its relative wind, applied at its centre.

use super::{AddedKind, AddedTerm, ADDED};
use crate::config::{Coefficient, TermSwitch, TERMS};
use crate::model::geometry::Geometry;
use crate::model::strips::Loads;
use linkme::distributed_slice;
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::sync::Arc;

/// The switch and coefficient of the nut's drag under `[aero]`.
#[distributed_slice(TERMS)]
static SWITCH: TermSwitch = TermSwitch {
    key: "aero.nut_drag",
    on: "true",
    off: "false",
    name: "nut drag",
    column: ("nut", 4),
    coefficients: &[Coefficient {
        key: "aero.nut_cd",
        default: 0.5,
    }],
    shown: 0,
};

/// The term, for one wing and a rotor alike (the nut is the rotor's hub).
#[distributed_slice(ADDED)]
static KIND: AddedKind = AddedKind {
    key: "aero.nut_drag",
    rotor: true,
    summed: 1,
    on: |c, _| c.terms.is_on("aero.nut_drag"),
    build: |b| {
        Arc::new(NutDrag::new(
            b.geo,
            b.cg_c,
            b.cfg.terms.coefficient("aero.nut_cd"),
        ))
    },
};

/// The nut as a bluff body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NutDrag {
    /// Nut centre (the C origin) relative to G, in B [c].
    pub r: Vector3<f64>,
    /// Semi-axes along `x`, `y`, `z` (`r_n, r_n, h_n` on the parametric
    /// seed) [c].
    pub axes: [f64; 3],
    /// Drag coefficient on the projected area.
    pub cd: f64,
}

impl NutDrag {
    /// The nut of `geo` seen from the CG `cg_c`.
    pub fn new(geo: &Geometry, cg_c: &Vector3<f64>, cd: f64) -> NutDrag {
        NutDrag {
            r: -cg_c,
            axes: geo.nut_axes(),
            cd,
        }
    }

    /// Area of the ellipsoid's shadow on a plane normal to the unit vector
    /// `n`: `π sqrt((b c n_x)² + (a c n_y)² + (a b n_z)²)` for semi-axes
    /// `a, b, c` (for the spheroid `r, r, h`: `(r h n_x)² + (r h n_y)² + (r² n_z)²`).
    pub fn projected_area(&self, n: &Vector3<f64>) -> f64 {
        let [a, b, c] = self.axes;
        PI * ((b * c * n.x).powi(2) + (a * c * n.y).powi(2) + (a * b * n.z).powi(2)).sqrt()
    }
}

impl AddedTerm for NutDrag {
    /// Adds the drag for the CG velocity `u` (relative to the air) and spin
    /// `omega`, both in B.
    #[inline]
    fn add(
        &self,
        u: &Vector3<f64>,
        _u_wing: &Vector3<f64>,
        omega: &Vector3<f64>,
        loads: &mut Loads,
    ) {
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
