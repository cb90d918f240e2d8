//! Layer 3, stability: steady and periodic autorotation solved for directly.
//!
//! [`steady`] solves the equilibrium of the body-frame equations and its
//! eigenvalues; [`continuation`] follows it along a parameter with fold and
//! Hopf detection; [`orbit`] finds periodic (wobbling) flight with Floquet
//! multipliers; [`frontier`] traces two-parameter stability frontiers.
//!
//! May use: [`crate::flight`], [`crate::model`] and the foundation.

pub mod continuation;
pub mod frontier;
pub mod orbit;
pub mod steady;
