//! What a load evaluation reports strip by strip ([`StripDetail`]), and
//! where it puts it ([`DetailSink`]): the one load evaluation
//! ([`crate::model::aero::Aero::evaluate`]) takes a sink, so that the hot
//! path ([`NoDetails`]) and the detailed one (a list) are one code.

use nalgebra::{Matrix3, Vector3};

/// What one strip sees and carries.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StripDetail {
    /// Mid-span station in C [c].
    pub y_c: f64,
    /// Local chord [c].
    pub chord: f64,
    /// Angle of attack [rad] in (−π, π] (0 when the strip sees no wind).
    pub alpha: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Pitching-moment coefficient.
    pub cm: f64,
    /// Dynamic pressure `½ |W|²`.
    pub q: f64,
    /// Strip force in B.
    pub force: Vector3<f64>,
    /// Strip pitching moment about its quarter chord (along `y_B`).
    pub pitch_moment: f64,
    /// Prandtl's tip-loss factor applied (1 without tip loss).
    pub tip_factor: f64,
}

/// Where a load evaluation puts what each strip sees ([`Aero::evaluate`]):
/// nowhere ([`NoDetails`], the time simulation's and the solvers' path, in
/// which every detail branch compiles away) or a list of [`StripDetail`]s
/// (`Vec<StripDetail>`, cleared first, a rotor's wing 0 strip by strip).
pub trait DetailSink {
    /// Whether this sink keeps details.
    const WANTED: bool;
    /// Forgets what it holds.
    fn clear(&mut self);
    /// Keeps one strip's detail.
    fn push(&mut self, d: StripDetail);
    /// How many it holds.
    fn held(&self) -> usize;
    /// Turns the forces of those from `from` on by `r` (a rotor piece's
    /// details, computed in its own frame, into B).
    fn turn_from(&mut self, from: usize, r: &Matrix3<f64>);
}

/// Keeps no details.
pub struct NoDetails;

impl DetailSink for NoDetails {
    const WANTED: bool = false;
    #[inline(always)]
    fn clear(&mut self) {}
    #[inline(always)]
    fn push(&mut self, _d: StripDetail) {}
    #[inline(always)]
    fn held(&self) -> usize {
        0
    }
    #[inline(always)]
    fn turn_from(&mut self, _from: usize, _r: &Matrix3<f64>) {}
}

impl DetailSink for Vec<StripDetail> {
    const WANTED: bool = true;
    fn clear(&mut self) {
        Vec::clear(self);
    }
    fn push(&mut self, d: StripDetail) {
        Vec::push(self, d);
    }
    fn held(&self) -> usize {
        self.len()
    }
    fn turn_from(&mut self, from: usize, r: &Matrix3<f64>) {
        for sd in &mut self[from..] {
            sd.force = r * sd.force;
        }
    }
}
