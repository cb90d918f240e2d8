//! Induced inflow by momentum theory (MODEL §11.4) and Prandtl's tip loss
//! (§11.5).
//!
//! The spinning wing is a one-bladed rotor in the windmill-brake state: it
//! pushes the air it meets along `−n̂` (down the spin axis) at the induced
//! speed `v_i`, so every wing strip sees the air moving with `−v_i n̂`.
//! `v_i` is solved quasi-steadily inside each load evaluation: the thrust
//! `T = F_w · n̂` of the wing strips depends on `v_i`, and `v_i` on `T`
//! through [`induced_velocity`]; a safeguarded secant iteration on that
//! scalar equation converges in a few strip passes.

use crate::model::aero::Loads;
use crate::model::geometry::Geometry;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Below this spin rate [sqrt(g/c)] there is no disk yet and no inflow.
pub const OMEGA_MIN: f64 = 0.05;

/// The induced speed of a disk of area `area` carrying thrust `thrust`
/// while moving at `axial` along `−n̂` relative to the far air (positive
/// in descent), all non-dimensional.
///
/// With `v_h = sqrt(T / (2 A))` and `x = V / v_h`:
/// - `x ≥ 2` (windmill brake): momentum theory, `T = 2 A v_i (V − v_i)`,
///   the smaller root `v_i = v_h / (x/2 + sqrt(x²/4 − 1))`;
/// - `1.5 ≤ x < 2` and `0 ≤ x < 1.5` (turbulent wake and vortex ring, where
///   momentum theory has no solution): Young's (1978) linear fit to measured
///   induced velocities, `v_i/v_h = 7 − 3x` and `1 + x`, as given by
///   Leishman, *Principles of Helicopter Aerodynamics* (2nd ed., 2006,
///   §2.14); it meets momentum theory at `x = 2` and hover at `x = 0`;
/// - `x < 0` (climb): momentum theory, `v_i/v_h = x/2 + sqrt(x²/4 + 1)`.
///
/// No positive thrust, no inflow.
pub fn induced_velocity(thrust: f64, area: f64, axial: f64) -> f64 {
    if !(thrust > 0.0 && area > 0.0) {
        return 0.0;
    }
    let vh = (thrust / (2.0 * area)).sqrt();
    let x = axial / vh;
    let ratio = if x >= 2.0 {
        1.0 / (0.5 * x + (0.25 * x * x - 1.0).sqrt())
    } else if x >= 1.5 {
        7.0 - 3.0 * x
    } else if x >= 0.0 {
        1.0 + x
    } else {
        0.5 * x + (0.25 * x * x + 1.0).sqrt()
    };
    vh * ratio
}

/// The disk a spinning wing sweeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipLoss {
    /// Unit spin axis, pointing up (against gravity), in B.
    pub n_hat: Vector3<f64>,
    /// Disk radius `R_d` [c].
    pub r_d: f64,
}

impl TipLoss {
    /// Prandtl's factor for one blade at the point `r` (relative to G, in
    /// B) seeing the wind `wind`:
    /// `F = (2/π) arccos(exp(−(R_d − r⊥)/(2 r⊥ sin φ)))`, `r⊥` the point's
    /// distance from the axis and `φ` the wind's angle to the disk plane.
    #[inline]
    pub fn factor(&self, r: &Vector3<f64>, wind: &Vector3<f64>) -> f64 {
        let radial = r - r.dot(&self.n_hat) * self.n_hat;
        let rr = radial.norm();
        if rr >= self.r_d {
            return 0.0;
        }
        let w = wind.norm();
        let sin_phi = if w > 0.0 {
            wind.dot(&self.n_hat).abs() / w
        } else {
            0.0
        };
        let d = 2.0 * rr * sin_phi;
        if d <= 0.0 {
            return 1.0;
        }
        2.0 / PI * (-(self.r_d - rr) / d).exp().min(1.0).acos()
    }
}

/// Momentum inflow of one seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Momentum {
    /// The wing tip relative to G, in B [c].
    pub tip: Vector3<f64>,
    /// Whether Prandtl's tip loss multiplies the strips' lift and drag.
    pub tip_loss: bool,
}

/// The solved inflow of one load evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InflowState {
    /// Induced speed `v_i` [sqrt(g c)].
    pub v_i: f64,
    /// Unit spin axis, up, in B.
    pub n_hat: Vector3<f64>,
    /// Disk radius `R_d` [c].
    pub r_d: f64,
    /// Disk area `A_d = π R_d²` [c²].
    pub area: f64,
    /// Thrust `T = F_w · n̂` of the wing strips [rho_f g c³].
    pub thrust: f64,
    /// Axial speed of the disk relative to the far air, `V = −u_G · n̂`.
    pub axial: f64,
    /// Spin rate `|ω|`.
    pub omega: f64,
}

impl InflowState {
    /// Thrust coefficient `C_T = T / (A_d (Ω R_d)²)` (fluid density 1).
    pub fn thrust_coefficient(&self) -> f64 {
        self.thrust / (self.area * (self.omega * self.r_d).powi(2))
    }
}

impl Momentum {
    /// The inflow model of `geo` seen from `cg_c`.
    pub fn new(geo: &Geometry, cg_c: &Vector3<f64>, tip_loss: bool) -> Momentum {
        let (tx, ty) = geo.tip();
        Momentum {
            tip: Vector3::new(tx, ty, 0.0) - cg_c,
            tip_loss,
        }
    }

    /// The disk for the spin `omega` with gravity along `down` (both in B):
    /// its up-pointing axis and radius, or `None` when the seed barely
    /// spins.
    pub fn disk(&self, omega: &Vector3<f64>, down: &Vector3<f64>) -> Option<TipLoss> {
        let w = omega.norm();
        if w.is_nan() || w < OMEGA_MIN {
            return None;
        }
        let mut n_hat = omega / w;
        if n_hat.dot(down) > 0.0 {
            n_hat = -n_hat;
        }
        let r_d = (self.tip - self.tip.dot(&n_hat) * n_hat).norm();
        Some(TipLoss { n_hat, r_d })
    }

    /// Solves `v_i` for the CG velocity `u` (relative to the ambient air),
    /// spin `omega` and gravity direction `down`, all in B. `wing(u_eff,
    /// disk)` must return the wing strips' loads at the CG velocity `u_eff`
    /// relative to the air the wing sees. Returns those loads at the solved
    /// `v_i` and the inflow.
    pub fn solve<F>(
        &self,
        u: &Vector3<f64>,
        omega: &Vector3<f64>,
        down: &Vector3<f64>,
        mut wing: F,
    ) -> (Loads, InflowState)
    where
        F: FnMut(&Vector3<f64>, &TipLoss) -> Loads,
    {
        let Some(disk) = self.disk(omega, down) else {
            let tl = TipLoss {
                n_hat: Vector3::zeros(),
                r_d: f64::INFINITY,
            };
            return (wing(u, &tl), InflowState::default());
        };
        let n = disk.n_hat;
        let area = PI * disk.r_d * disk.r_d;
        let axial = -u.dot(&n);
        let mut eval = |v: f64| {
            let loads = wing(&(u + v * n), &disk);
            let thrust = loads.force.dot(&n);
            (v - induced_velocity(thrust, area, axial), loads, thrust)
        };
        let (g0, l0, t0) = eval(0.0);
        let state = |v: f64, thrust: f64| InflowState {
            v_i: v,
            n_hat: n,
            r_d: disk.r_d,
            area,
            thrust,
            axial,
            omega: omega.norm(),
        };
        if g0 >= 0.0 || !g0.is_finite() {
            return (l0, state(0.0, t0));
        }
        // g(0) < 0; find g(hi) > 0 (more inflow, less thrust, so g rises).
        let (mut lo, mut glo) = (0.0, g0);
        let mut hi = -g0;
        let (mut ghi, mut lhi, mut thi) = eval(hi);
        let mut expand = 0;
        while ghi < 0.0 && expand < 60 {
            lo = hi;
            glo = ghi;
            hi *= 2.0;
            (ghi, lhi, thi) = eval(hi);
            expand += 1;
        }
        if ghi < 0.0 || !ghi.is_finite() {
            return (lhi, state(hi, thi));
        }
        let tol = 1e-14 * hi.max(axial.abs()).max(1e-300);
        let (mut best, mut gbest, mut lbest, mut tbest) = (hi, ghi, lhi, thi);
        // Illinois-style regula falsi: the secant inside the bracket, with
        // the stale end's value halved so both ends move.
        let mut side = 0i8;
        for _ in 0..100 {
            if gbest == 0.0 || hi - lo <= tol {
                break;
            }
            let v = (lo * ghi - hi * glo) / (ghi - glo);
            let v = if v > lo && v < hi { v } else { 0.5 * (lo + hi) };
            let (g, l, t) = eval(v);
            (best, gbest, lbest, tbest) = (v, g, l, t);
            if g > 0.0 {
                hi = v;
                ghi = g;
                if side == 1 {
                    glo *= 0.5;
                }
                side = 1;
            } else {
                lo = v;
                glo = g;
                if side == -1 {
                    ghi *= 0.5;
                }
                side = -1;
            }
            if g.abs() <= tol {
                break;
            }
        }
        (lbest, state(best, tbest))
    }
}
