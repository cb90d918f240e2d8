//! The model judged against measured samaras on a common basis
//! (docs/MODEL.md §11.2): each physics variant is flown from rest and solved
//! for its equilibrium; its length-free groups `λ, β, |θ|, w_d Ω` are set
//! beside the maples of Table 3.1 (whose `w_d` and `Ω` rest on reference
//! lengths that differ from source to source, so are shown, not judged),
//! and every seed of the library is predicted from its morphology alone and
//! set beside what was observed of it, in SI and as the descent factor `F`.
//!
//! `judge.rs` flies and predicts; `files.rs` writes the folder's files and
//! reads `validation.json` back.

mod files;
mod judge;

pub use files::*;
pub use judge::*;
