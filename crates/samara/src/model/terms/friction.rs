//! Skin friction of the spanwise flow (MODEL §11.3): blade-element theory
//! drops the velocity along the span; here it drags both wetted faces of
//! each strip, `f_y = −½ |v_y| v_y C_f (2 c_j Δy)`, at the strip's
//! mid-chord point. It is what resists a span-first slide.

use super::{AddedKind, AddedTerm, ADDED};
use crate::config::{Coefficient, TermSwitch, TERMS};
use crate::model::strips::{Loads, Strips};
use linkme::distributed_slice;
use nalgebra::Vector3;
use std::sync::Arc;

/// The switch and coefficient of the spanwise friction under `[aero]`.
#[distributed_slice(TERMS)]
static SWITCH: TermSwitch = TermSwitch {
    key: "aero.spanwise_friction",
    on: "true",
    off: "false",
    name: "spanwise friction",
    column: ("fric", 4),
    coefficients: &[Coefficient {
        key: "aero.spanwise_cf",
        default: 0.02,
    }],
    shown: 2,
};

/// The term, on the wind the wing sees (laid out for one flat wing).
#[distributed_slice(ADDED)]
static KIND: AddedKind = AddedKind {
    key: "aero.spanwise_friction",
    rotor: false,
    summed: 0,
    on: |c, _| c.terms.is_on("aero.spanwise_friction"),
    build: |b| {
        let cf = b.cfg.terms.coefficient("aero.spanwise_cf");
        Arc::new(SpanwiseFriction::new(b.cg_c, b.strips, cf))
    },
};

/// The wing's wetted strips.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanwiseFriction {
    /// Mid-chord points relative to G, in B [c].
    pub points: Vec<Vector3<f64>>,
    /// `½ C_f · 2 c_j Δy` per strip [c²].
    pub k: Vec<f64>,
}

impl SpanwiseFriction {
    /// The wing's `strips` seen from `cg_c`.
    pub fn new(cg_c: &Vector3<f64>, strips: &Strips, cf: f64) -> Self {
        let mut points = Vec::with_capacity(strips.n);
        let mut k = Vec::with_capacity(strips.n);
        for j in 0..strips.n {
            let c = strips.chord[j];
            points.push(Vector3::new(strips.x_le[j] + 0.5 * c, strips.y_c[j], 0.0) - cg_c);
            k.push(cf * strips.area(j));
        }
        SpanwiseFriction { points, k }
    }
}

impl AddedTerm for SpanwiseFriction {
    /// Adds the friction for the CG velocity `u_wing` relative to the air
    /// the wing sees and the spin `omega`, both in B.
    #[inline]
    fn add(
        &self,
        _u: &Vector3<f64>,
        u_wing: &Vector3<f64>,
        omega: &Vector3<f64>,
        loads: &mut Loads,
    ) {
        let (mut fy, mut mx, mut mz) = (0.0, 0.0, 0.0);
        for (r, k) in self.points.iter().zip(&self.k) {
            let vy = u_wing.y + omega.z * r.x - omega.x * r.z;
            let f = -k * vy.abs() * vy;
            fy += f;
            // r × (0, f, 0) = (−r_z f, 0, r_x f)
            mx -= r.z * f;
            mz += r.x * f;
        }
        loads.force.y += fy;
        loads.moment.x += mx;
        loads.moment.z += mz;
    }
}
