//! Layer 4, studies: many cases at once.
//!
//! [`engine`] runs a parallel, resumable grid over configuration keys into
//! a sweep folder; [`evaluate`] says what one grid point computes (a time
//! simulation, optionally with the steady solver); [`builtin`] defines the
//! thesis's studies over the engine; [`regime`] classifies the points of a
//! 2-D sweep as steady, oscillating or none; [`validation`] judges physics
//! variants against measured samaras.
//!
//! May use: [`crate::stability`], [`crate::flight`], [`crate::model`] and
//! the foundation.

pub mod builtin;
pub mod dataset;
pub mod design;
pub mod disperse;
pub mod engine;
pub mod evaluate;
pub mod kernels;
pub mod regime;
pub mod validation;
