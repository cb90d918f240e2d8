//! Optional physics beyond the thesis (MODEL §11): drag on the nut and the
//! rod, skin friction of the spanwise flow, and the wing's induced inflow
//! with its tip loss. Each term is one file and one switch under `[aero]`;
//! all are off in the thesis presets, and [`crate::model::aero::Aero`]
//! adds the ones that are on to every load evaluation, so the time
//! simulation and the equilibrium, continuation and orbit solvers see the
//! same physics.
//!
//! Every term takes the velocities relative to the ambient air; none
//! produces a load when the seed moves with the air.

pub mod friction;
pub mod inflow;
pub mod nut;
pub mod rod;

use crate::config::{AeroConfig, InflowKind};
use crate::model::geometry::Geometry;
use crate::model::strips::Strips;
use nalgebra::Vector3;

pub use friction::SpanwiseFriction;
pub use inflow::{InflowState, Momentum, TipLoss};
pub use nut::NutDrag;
pub use rod::RodDrag;

/// The optional terms of one seed, laid out once.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Terms {
    /// Nut drag, when on.
    pub nut: Option<NutDrag>,
    /// Rod cross-flow drag, when on and the seed has a rod.
    pub rod: Option<RodDrag>,
    /// Spanwise skin friction, when on.
    pub friction: Option<SpanwiseFriction>,
    /// Momentum inflow, when on.
    pub inflow: Option<Momentum>,
}

impl Terms {
    /// The terms `cfg` switches on, for the seed `geo` with its CG at `cg_c`
    /// (C frame) and the wing cut into `strips`; a rotor gives the load
    /// points of all its strips (relative to G, in B), whose outermost
    /// sweep its inflow's disk.
    pub fn new(
        geo: &Geometry,
        cg_c: &Vector3<f64>,
        strips: &Strips,
        cfg: &AeroConfig,
        rotor_points: Option<Vec<Vector3<f64>>>,
    ) -> Terms {
        Terms {
            nut: cfg.nut_drag.then(|| NutDrag::new(geo, cg_c, cfg.nut_cd)),
            rod: if cfg.rod_drag {
                geo.rod
                    .as_ref()
                    .map(|r| RodDrag::new(r, cg_c, strips, cfg.rod_cd))
            } else {
                None
            },
            friction: cfg
                .spanwise_friction
                .then(|| SpanwiseFriction::new(cg_c, strips, cfg.spanwise_cf)),
            inflow: (cfg.inflow == InflowKind::Momentum).then(|| match rotor_points {
                Some(p) => Momentum::rotor(p, geo.rotor.wings, cfg.tip_loss),
                None => Momentum::new(geo, cg_c, cfg.tip_loss),
            }),
        }
    }

    /// Whether any term is on.
    pub fn any(&self) -> bool {
        self.nut.is_some() || self.rod.is_some() || self.friction.is_some() || self.inflow.is_some()
    }
}
