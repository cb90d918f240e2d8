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
use crate::model::strips::{Loads, Strips};
use linkme::distributed_slice;
use nalgebra::Vector3;
use std::fmt::Debug;
use std::sync::{Arc, OnceLock};

pub use friction::SpanwiseFriction;
pub use inflow::{InflowState, Momentum, TipLoss};
pub use nut::NutDrag;
pub use rod::RodDrag;

/// An optional term that adds loads of its own to the wing's (every term
/// but the inflow, which changes the wind the wing sees): part of the
/// immutable seed, its coefficients and points laid out once.
pub trait AddedTerm: Comparable + Debug + Send + Sync {
    /// Adds the term's loads for G's velocity `u` relative to the ambient
    /// air, `u_wing` relative to the air the wing sees (with the inflow)
    /// and the spin `omega`, all in B.
    fn add(&self, u: &Vector3<f64>, u_wing: &Vector3<f64>, omega: &Vector3<f64>, loads: &mut Loads);
}

pub use crate::model::comparable::Comparable;

/// What building a term may use: the seed, its CG (C frame), its strips and
/// the `[aero]` section.
pub struct Build<'a> {
    /// The seed.
    pub geo: &'a Geometry,
    /// Its CG in C [c].
    pub cg_c: &'a Vector3<f64>,
    /// The wing's strips.
    pub strips: &'a Strips,
    /// `[aero]`.
    pub cfg: &'a AeroConfig,
}

/// One additive term, declared once in its own file beside this one (with
/// its switch, a [`crate::config::TermSwitch`] in
/// [`crate::config::TERMS`]): whether a rotor of several wings can have
/// it, whether a seed has it on, and how it is built.
pub struct AddedKind {
    /// Its switch (`aero.nut_drag`).
    pub key: &'static str,
    /// Whether it is laid out for rotors too ([`crate::model::rotor::Rotor::check_fit`]
    /// refuses the others on a rotor).
    pub rotor: bool,
    /// Its place in the sum of the loads: the terms are added in this
    /// order, so that a sum does not depend on how the program was linked.
    pub summed: u8,
    /// Whether the seed `geo` has it on under `cfg`.
    pub on: fn(&AeroConfig, &Geometry) -> bool,
    /// The term of a seed that has it on.
    pub build: fn(&Build) -> Arc<dyn AddedTerm>,
}

/// Every additive term, filled by the files that declare them. A new term
/// is its file beside this one (its physics, its `TermSwitch` and its
/// `AddedKind`) and its `mod` line here.
#[distributed_slice]
pub static ADDED: [AddedKind];

/// The additive terms in the order their loads are summed.
pub fn added_kinds() -> &'static [&'static AddedKind] {
    static SORTED: OnceLock<Vec<&'static AddedKind>> = OnceLock::new();
    SORTED.get_or_init(|| {
        let mut v: Vec<&'static AddedKind> = ADDED.iter().collect();
        v.sort_by_key(|k| (k.summed, k.key));
        v
    })
}

/// The optional terms of one seed, laid out once.
#[derive(Debug, Clone, Default)]
pub struct Terms {
    /// The additive terms that are on, in the order of [`added_kinds`],
    /// each with whether a rotor has it.
    pub added: Vec<(Arc<dyn AddedTerm>, bool)>,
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
        let b = Build {
            geo,
            cg_c,
            strips,
            cfg,
        };
        Terms {
            added: added_kinds()
                .iter()
                .filter(|k| (k.on)(cfg, geo))
                .map(|k| ((k.build)(&b), k.rotor))
                .collect(),
            inflow: (cfg.inflow == InflowKind::Momentum).then(|| match rotor_points {
                Some(p) => Momentum::rotor(p, geo.rotor.wings, cfg.tip_loss),
                None => Momentum::new(geo, cg_c, cfg.tip_loss),
            }),
        }
    }

    /// Whether any term is on.
    pub fn any(&self) -> bool {
        !self.added.is_empty() || self.inflow.is_some()
    }
}

impl PartialEq for Terms {
    fn eq(&self, other: &Terms) -> bool {
        self.inflow == other.inflow
            && self.added.len() == other.added.len()
            && self
                .added
                .iter()
                .zip(&other.added)
                .all(|((a, ra), (b, rb))| ra == rb && a.same(b.as_any()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_added_term_has_its_switch_declared() {
        for k in added_kinds() {
            let s = crate::config::term_switches()
                .iter()
                .find(|s| s.key == k.key);
            assert!(s.is_some_and(|s| s.is_flag()), "{} has no switch", k.key);
        }
    }
}
