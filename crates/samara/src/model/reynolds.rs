//! The chord Reynolds number of each strip (MODEL §15.4): `Re = |W| c / ν`,
//! the strip's wind and chord in SI over the fluid's kinematic viscosity,
//! so that a user can tell whether a polar measured at one Reynolds number
//! applies (Dickinson et al. 1999's fits are for `Re ≈ 10⁴`).

use crate::config::UnitsConfig;
use crate::model::seed::Seed;
use nalgebra::Vector3;
use serde::Serialize;

/// The strips' Reynolds numbers at one state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reynolds {
    /// The value below which 5 % of the wing's area lies (strip areas
    /// `c Δy` as weights: a sliver where a nut's edge cuts a strip does not
    /// set the range).
    pub p5: f64,
    /// The value below which 95 % of the area lies.
    pub p95: f64,
    /// Mean weighted by strip area.
    pub mean: f64,
    /// The kinematic viscosity used [m²/s].
    pub viscosity_m2_s: f64,
}

/// The Reynolds numbers of the strips of `seed` (wing 0's, on a rotor) at
/// the body velocity `u` relative to the fluid, the rotation `w` and the
/// gravity direction `down` (all in B), in the units `units`; `None` when
/// no strip has a chord.
pub fn of(
    seed: &Seed,
    u: &Vector3<f64>,
    w: &Vector3<f64>,
    down: &Vector3<f64>,
    units: &UnitsConfig,
) -> Option<Reynolds> {
    let mut detail = Vec::new();
    seed.aero.loads_detailed(u, w, down, &mut detail);
    // |W| in sqrt(g c), the chord in c: Re = |W| c_j sqrt(g c) c / ν.
    let nu = units.kinematic_viscosity();
    let scale = units.velocity_m_s() * units.chord_m / nu;
    let mut strips: Vec<(f64, f64)> = detail
        .iter()
        .filter(|d| d.chord > 0.0)
        .map(|d| ((2.0 * d.q).sqrt() * d.chord * scale, d.chord))
        .collect();
    let area: f64 = strips.iter().map(|s| s.1).sum();
    if area <= 0.0 || !area.is_finite() || strips.iter().any(|s| !s.0.is_finite()) {
        return None;
    }
    let mean = strips.iter().map(|s| s.0 * s.1).sum::<f64>() / area;
    strips.sort_by(|a, b| a.0.total_cmp(&b.0));
    let quantile = |p: f64| {
        let mut acc = 0.0;
        for s in &strips {
            acc += s.1;
            if acc >= p * area {
                return s.0;
            }
        }
        strips[strips.len() - 1].0
    };
    Some(Reynolds {
        p5: quantile(0.05),
        p95: quantile(0.95),
        mean,
        viscosity_m2_s: nu,
    })
}
