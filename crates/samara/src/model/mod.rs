//! Layer 1, the model: the immutable seed and what it is made of.
//!
//! [`geometry`] (the parametric planform, validated) → [`mass`] (exact mass
//! properties) → [`aero`] (blade-element strips over a [`polar`], plus the
//! optional [`terms`] of MODEL §11) are built once, in that order, into a
//! [`seed::Seed`]; [`rotor`] repeats the wing about the nut for seeds of
//! several wings (MODEL §14). [`smooth_polar`] is the full-circle polar without jumps;
//! [`lanes`] is the group of strips the hot loop computes on at once;
//! [`thesis`] and [`measured`] hold the published values the reports
//! compare against; [`library`] the seeds of known morphology, with what
//! was observed of their flight kept apart from what flies.
//!
//! May use: [`crate::config`], [`crate::error`], [`crate::table`]. Nothing
//! here knows about time, flights, sweeps or files of results.

pub mod added_mass;
pub mod aero;
pub mod comparable;
pub mod dickinson;
pub mod geometry;
pub mod lanes;
pub mod library;
pub mod mass;
pub mod measured;
pub mod measured_planform;
pub mod parametric;
pub mod planform;
pub mod polar;
pub mod quadrature;
pub mod reynolds;
pub mod rotor;
pub mod seed;
pub mod smooth_polar;
pub mod specimen;
pub mod strip_detail;
pub mod strip_kernel;
pub mod strips;
pub mod terms;
pub mod thesis;
pub mod trace;
pub mod wind;
