//! Cross-flow drag on the leading-edge rod (MODEL §11.2): the rod is cut at
//! the wing's span stations; each piece feels a quadratic drag on the
//! velocity normal to the rod axis (`y_B`), the axial part being dropped
//! (the cross-flow principle for a slender cylinder).

use super::{AddedKind, AddedTerm, ADDED};
use crate::config::{Coefficient, TermSwitch, TERMS};
use crate::model::geometry::Rod;
use crate::model::strips::{Loads, Strips};
use linkme::distributed_slice;
use nalgebra::Vector3;
use std::sync::Arc;

/// The switch and coefficient of the rod's drag under `[aero]`.
#[distributed_slice(TERMS)]
static SWITCH: TermSwitch = TermSwitch {
    key: "aero.rod_drag",
    on: "true",
    off: "false",
    name: "rod drag",
    column: ("rod", 4),
    coefficients: &[Coefficient {
        key: "aero.rod_cd",
        default: 1.2,
    }],
    shown: 1,
};

/// The term, on a seed with a rod (laid out for one flat wing).
#[distributed_slice(ADDED)]
static KIND: AddedKind = AddedKind {
    key: "aero.rod_drag",
    rotor: false,
    summed: 2,
    on: |c, g| c.terms.is_on("aero.rod_drag") && g.rod.is_some(),
    build: |b| {
        let rod = b.geo.rod.as_ref().expect("on only with a rod");
        let cd = b.cfg.terms.coefficient("aero.rod_cd");
        Arc::new(RodDrag::new(rod, b.cg_c, b.strips, cd))
    },
};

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
}

impl AddedTerm for RodDrag {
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
