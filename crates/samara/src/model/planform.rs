//! What depends on the kind of planform, declared once (MODEL §3, §13).
//!
//! A wing's planform is a value behind the [`Planform`] trait: the
//! thesis's parametric one ([`Parametric`], its arms in `parametric.rs`,
//! its formulas in `geometry.rs`) or the outline of a measured seed
//! ([`Specimen`], its arms in `measured_planform.rs`). The trait is
//! everything that depends on the kind: the span and the nut, the wing's
//! area and the seed's volume, the tip and the overall length, the chord
//! and leading edge the strips sample (both strip rules), a piece of the
//! lamina between two span stations (a rotor's hinged pieces), the outline
//! as a polygon (the rotor's fit, the viewer), and what a measured seed
//! alone has (its length unit, a given pod volume). The rest of samara
//! asks [`Geometry`]'s methods below, which ask the planform. A new kind is
//! one file with its type and its `impl Planform` (as
//! `tests/planform_example.rs` does), plus its `[…]` section and its
//! construction in `Seed::from_config` when a configuration is to name it.

use crate::model::comparable::Comparable;
use crate::model::geometry::Geometry;
use crate::model::mass::{MassProperties, Part};
use crate::model::specimen::{Morphology, Specimen};
use std::fmt::Debug;

/// The thesis's parametric planform (MODEL §3): its data are the fields of
/// [`Geometry`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Parametric;

/// A kind of wing planform: what the seed's geometry asks of it. Every
/// method is given the seed's [`Geometry`] (its nut, rod, thickness and,
/// for the parametric kind, its planform's numbers), in C [c].
pub trait Planform: Comparable + Debug + Send + Sync {
    /// The measured seed this planform is the outline of, if it is one.
    fn specimen(&self) -> Option<&Specimen> {
        None
    }
    /// The span range: from the wing's root end to the tip.
    fn span_range(&self, g: &Geometry) -> (f64, f64);
    /// The nut's semi-axes: chordwise, spanwise, normal.
    fn nut_axes(&self, g: &Geometry) -> [f64; 3];
    /// The wing area, the reference area of the force coefficients.
    fn wing_area(&self, g: &Geometry) -> f64;
    /// The seed's total volume for buoyancy [c³].
    fn volume(&self, g: &Geometry) -> f64;
    /// The wing tip in C.
    fn tip(&self, g: &Geometry) -> (f64, f64);
    /// The overall length, nut end to wing tip.
    fn overall_length(&self, g: &Geometry) -> f64;
    /// The seed's own length unit in mm, when it has one.
    fn own_chord_mm(&self) -> Option<f64> {
        None
    }
    /// The area and mean thickness of one wing's plate, when the seed's
    /// volume is given rather than computed.
    fn given_plate(&self) -> Option<(f64, f64)> {
        None
    }
    /// Whether a rotor's hinge may cut the wing anywhere along its span.
    fn cuts_anywhere(&self) -> bool;
    /// `n` equal strips, each `(station, chord, leading edge)` at its
    /// middle, and their width.
    fn midpoint_cuts(&self, g: &Geometry, n: usize) -> (Vec<(f64, f64, f64)>, f64);
    /// The Gauss rule's `n + 1` strip edges: by default `n` equal widths
    /// over the span.
    fn strip_edges(&self, g: &Geometry, n: usize) -> Vec<f64> {
        uniform_edges(g, n)
    }
    /// The wing over the strip `(lo, hi)` sampled at `k` points (at the
    /// Gauss–Legendre `nodes` and `weights` of `k` points, or otherwise),
    /// each `(t, area, chord, leading edge)` with `t` in `−1..1`.
    fn strip_samples(
        &self,
        g: &Geometry,
        strip: (f64, f64),
        k: usize,
        nodes: &[f64],
        weights: &[f64],
    ) -> Vec<(f64, f64, f64, f64)>;
    /// The chord and leading edge at `t` across the strip, given its
    /// `samples`.
    fn chord_across(
        &self,
        g: &Geometry,
        strip: (f64, f64),
        t: f64,
        samples: &[(f64, f64, f64, f64)],
    ) -> (f64, f64);
    /// One wing's lamina between the stations `y` and `hi` (to the tip
    /// without `hi`), with the mass of one wing from `one`: mass, first
    /// moment and inertia about the C origin.
    fn lamina_between(&self, g: &Geometry, one: &MassProperties, y: f64, hi: Option<f64>) -> Part;
    /// The outline as a polygon for a geometric test (`k` samples where
    /// it is sampled).
    fn outline_sampled(&self, g: &Geometry, k: usize) -> Vec<[f64; 2]>;
    /// The outline as drawn (`arc` points along a curved edge).
    fn outline_drawn(&self, g: &Geometry, arc: usize) -> Vec<[f64; 2]>;
}

/// `n` equal strip widths over the span: `n + 1` edges.
pub(crate) fn uniform_edges(g: &Geometry, n: usize) -> Vec<f64> {
    let (y0, y1) = g.span_range();
    let dy = (y1 - y0) / n as f64;
    (0..=n).map(|i| y0 + dy * i as f64).collect()
}

impl Geometry {
    /// The measured seed this planform is the outline of, if it is one:
    /// for what only a measured seed has (its weighings, its SI sizes).
    pub fn specimen(&self) -> Option<&Specimen> {
        self.planform.specimen()
    }

    /// The wing's span range [c]: from its root end (0, or a measured
    /// outline's nut end) to the tip.
    pub fn span_range(&self) -> (f64, f64) {
        self.planform.span_range(self)
    }

    /// The nut's semi-axes: chordwise, spanwise, normal [c].
    pub fn nut_axes(&self) -> [f64; 3] {
        self.planform.nut_axes(self)
    }

    /// Wing area `S = A_1 + A_2`, the reference area of the force
    /// coefficients [c²].
    pub fn wing_area(&self) -> f64 {
        self.planform.wing_area(self)
    }

    /// Total volume `V_s` for buoyancy (parts superposed) [c³].
    pub fn volume(&self) -> f64 {
        self.planform.volume(self)
    }

    /// The wing tip `(−r_n, b)` in C [c].
    pub fn tip(&self) -> (f64, f64) {
        self.planform.tip(self)
    }

    /// The overall length, nut end to wing tip, as a botanist measures it
    /// [c]: the measured outline's, or `r_n + b` for the parametric seed.
    pub fn overall_length(&self) -> f64 {
        self.planform.overall_length(self)
    }

    /// The seed's own length unit in mm, when it has one (a measured seed's
    /// chord); the parametric seed's comes from `[units]`.
    pub fn own_chord_mm(&self) -> Option<f64> {
        self.planform.own_chord_mm()
    }

    /// A measured seed with its volume given (a flooded pod, MODEL
    /// §15.5): the area and mean thickness of one wing's plate [c², c].
    pub fn given_plate(&self) -> Option<(f64, f64)> {
        self.planform.given_plate()
    }

    /// A measured seed's morphology in SI (fluid density `rho_f`, gravity
    /// `g`); none for the parametric seed, which has no size of its own.
    pub fn morphology(&self, rho_f: f64, g: f64) -> Option<Morphology> {
        self.specimen().map(|sp| sp.morphology(rho_f, g))
    }

    /// Whether a rotor's hinge may cut the wing anywhere along its span:
    /// a measured outline is cut anywhere, its part under the nut taken
    /// out; the parametric wing only beyond its nut's half disk (MODEL
    /// §14).
    pub fn cuts_anywhere(&self) -> bool {
        self.planform.cuts_anywhere()
    }

    /// The midpoint rule's strips: `n` equal strips over the span, each
    /// `(station, chord, leading edge)` at its middle, and their width.
    pub(crate) fn midpoint_cuts(&self, n: usize) -> (Vec<(f64, f64, f64)>, f64) {
        self.planform.midpoint_cuts(self, n)
    }

    /// The Gauss rule's strip edges: `n` equal widths over the span,
    /// except that the parametric planform's kink at `y*` is an edge (the
    /// load per unit chord has a kink there, which inside a strip would
    /// cost the rule its order).
    pub(crate) fn strip_edges(&self, n: usize) -> Vec<f64> {
        self.planform.strip_edges(self, n)
    }

    /// The wing between the stations `lo` and `hi` sampled at `k` points
    /// (the parametric chord at the Gauss–Legendre `nodes` and `weights`
    /// of `k` points, or `k` exact slabs of an outline), each `(t, area,
    /// chord, leading edge)` with `t` in `−1..1` across the strip.
    pub(crate) fn strip_samples(
        &self,
        lo: f64,
        hi: f64,
        k: usize,
        nodes: &[f64],
        weights: &[f64],
    ) -> Vec<(f64, f64, f64, f64)> {
        self.planform
            .strip_samples(self, (lo, hi), k, nodes, weights)
    }

    /// The chord and leading edge at `t` (in `−1..1`) across the strip
    /// from `lo` to `hi`: the parametric chord there, or an outline's
    /// nearest of the strip's `samples` ([`Geometry::strip_samples`]).
    pub(crate) fn chord_across(
        &self,
        lo: f64,
        hi: f64,
        t: f64,
        samples: &[(f64, f64, f64, f64)],
    ) -> (f64, f64) {
        self.planform.chord_across(self, (lo, hi), t, samples)
    }

    /// The lamina of one wing between the stations `y` and `hi` (to the
    /// tip without `hi`), less what lies under a measured seed's nut, with
    /// the mass of one wing's lamina from `one`: its mass, first moment and
    /// inertia about the C origin, exactly.
    pub(crate) fn lamina_between(&self, one: &MassProperties, y: f64, hi: Option<f64>) -> Part {
        self.planform.lamina_between(self, one, y, hi)
    }

    /// The outline as a polygon in C [c] for a geometric test: a measured
    /// seed's own; the parametric planform's edges at `k + 1` stations.
    pub fn outline_sampled(&self, k: usize) -> Vec<[f64; 2]> {
        self.planform.outline_sampled(self, k)
    }

    /// The outline as a figure draws it: a measured seed's own (nut
    /// included), or the parametric planform with its tip arc in `arc`
    /// pieces.
    pub fn outline_drawn(&self, arc: usize) -> Vec<[f64; 2]> {
        self.planform.outline_drawn(self, arc)
    }
}
