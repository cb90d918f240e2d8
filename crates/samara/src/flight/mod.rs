//! Layer 2, flight: flying one seed from one initial state.
//!
//! [`dynamics`] (the 6-DOF right-hand side) is stepped by [`integrate`]
//! (AB4, RK4, DP5, adaptive DP5(4)); [`analysis`] turns the stream of states
//! into flight quantities, steady averages and an outcome; [`sim`] drives the
//! three; [`output`] writes a run folder.
//!
//! May use: [`crate::model`] and the foundation ([`crate::config`],
//! [`crate::error`], [`crate::table`]).

pub mod analysis;
pub mod dynamics;
pub mod integrate;
pub mod output;
pub mod sim;
