//! # samara
//!
//! A simulator of the autorotating descent of winged seeds (maple-type
//! samaras): a parametric seed with exact mass properties, blade-element
//! aerodynamics with pluggable polars, 6-DOF rigid-body dynamics, correct
//! high-order integrators, flight analysis, parametric sweeps, steady
//! autorotation as an equilibrium with its stability, and figures.
//!
//! The physics stages run in a fixed order:
//! [`geometry`] → [`mass`] → [`aero`] (together the immutable [`Seed`]) →
//! [`dynamics`] → [`integrate`] → [`analysis`], driven by [`sim::simulate`].
//! On top sit [`study`] and [`studies`] (sweeps), [`steady`] and
//! [`continuation`] (equilibria, their stability and bifurcations),
//! [`orbit`] and [`frontier`] (wobbling autorotation, stability frontiers,
//! regime maps), and [`output`], [`plot`] and [`report`] (files, figures,
//! pages).
//!
//! Everything is non-dimensional (MODEL §1): lengths in the maximum chord
//! `c`, velocities in `sqrt(g c)`, times in `sqrt(c/g)`.

#![warn(missing_docs)]
// Units are written in brackets, `[c]`, `[deg]`, as in the specification;
// rustdoc would read them as links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod aero;
pub mod analysis;
pub mod config;
pub mod continuation;
pub mod dynamics;
pub mod error;
pub mod frontier;
pub mod geometry;
pub mod integrate;
pub mod mass;
pub mod orbit;
pub mod output;
pub mod plot;
pub mod polar;
pub mod report;
pub mod seed;
pub mod sim;
pub mod steady;
pub mod studies;
pub mod study;
pub mod thesis;

pub use config::Config;
pub use error::{Error, Result};
pub use seed::Seed;
