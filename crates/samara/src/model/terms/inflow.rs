//! Induced inflow by momentum theory (MODEL §11.4) and Prandtl's tip loss
//! (§11.5).
//!
//! The spinning wing is a one-bladed rotor in the windmill-brake state: it
//! pushes the air it meets along `−n̂` (down the spin axis) at the induced
//! speed `v_i`, so every wing strip sees the air moving with `−v_i n̂`.
//! `v_i` is solved quasi-steadily inside each load evaluation: the thrust
//! `T = F_w · n̂` of the wing strips depends on `v_i`, and `v_i` on `T`
//! through [`induced_velocity`]; a safeguarded secant iteration on that
//! scalar equation converges in about four strip passes.

use crate::model::geometry::Geometry;
use crate::model::strips::Loads;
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

/// The induced speed on the windmill-brake branch when the thrust is the
/// line `T = a + s v`: momentum theory `a + s v = 2 A v (V − v)` is then a
/// quadratic, whose smaller root is the physical one. `None` when that
/// root is not on the branch (`V < 2 v_h`) or does not exist.
fn windmill_on_line(a: f64, s: f64, area: f64, axial: f64) -> Option<f64> {
    let b = 2.0 * area * axial - s;
    let disc = b * b - 8.0 * area * a;
    if !(disc >= 0.0 && b > 0.0) {
        return None;
    }
    let v = 2.0 * a / (b + disc.sqrt());
    let t = a + s * v;
    (v >= 0.0 && t > 0.0 && axial * axial >= 2.0 * t / area).then_some(v)
}

/// The disk a spinning wing sweeps, in the frame its strips are given in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipLoss {
    /// Unit spin axis, pointing up (against gravity), in B (or in a rotor
    /// piece's frame, [`TipLoss::in_frame`]).
    pub n_hat: Vector3<f64>,
    /// Disk radius `R_d` [c].
    pub r_d: f64,
    /// Blades `N` sweeping it (the wings of a rotor; 1 for one wing).
    pub blades: f64,
    /// Where the strips' origin sits relative to G, in the same frame
    /// (zero in B; a rotor piece's origin in its own frame).
    pub offset: Vector3<f64>,
}

impl TipLoss {
    /// The same disk seen from a rotor piece with axes `axes` (columns in
    /// B) and origin `origin` (relative to G, in B).
    #[inline]
    pub fn in_frame(&self, axes: &nalgebra::Matrix3<f64>, origin: &Vector3<f64>) -> TipLoss {
        TipLoss {
            n_hat: axes.tr_mul(&self.n_hat),
            offset: axes.tr_mul(origin),
            ..*self
        }
    }

    /// Prandtl's factor for `N` blades at the point `r` (relative to the
    /// strips' origin) seeing the wind `wind`:
    /// `F = (2/π) arccos(exp(−N (R_d − r⊥)/(2 r⊥ sin φ)))`, `r⊥` the point's
    /// distance from the axis and `φ` the wind's angle to the disk plane
    /// (MODEL §11.5, §15.6).
    #[inline]
    pub fn factor(&self, r: &Vector3<f64>, wind: &Vector3<f64>) -> f64 {
        let r = r + self.offset;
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
        2.0 / PI * (-self.blades * (self.r_d - rr) / d).exp().min(1.0).acos()
    }
}

/// Momentum inflow of one seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Momentum {
    /// The points whose largest distance from the spin axis is the disk
    /// radius, relative to G, in B [c]: the wing tip of one wing; every
    /// strip's load point of every wing of a rotor (MODEL §15.6: the disk
    /// swept by its outermost strips).
    pub edge: Vec<Vector3<f64>>,
    /// Whether Prandtl's tip loss multiplies the strips' lift and drag.
    pub tip_loss: bool,
    /// Blades `N` (the wings).
    pub blades: f64,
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
    /// The inflow model of the one wing of `geo` seen from `cg_c`.
    pub fn new(geo: &Geometry, cg_c: &Vector3<f64>, tip_loss: bool) -> Momentum {
        let (tx, ty) = geo.tip();
        Momentum {
            edge: vec![Vector3::new(tx, ty, 0.0) - cg_c],
            tip_loss,
            blades: 1.0,
        }
    }

    /// The inflow model of a rotor of `blades` wings whose strips' load
    /// points (relative to G, in B) are `points`.
    pub fn rotor(points: Vec<Vector3<f64>>, blades: usize, tip_loss: bool) -> Momentum {
        Momentum {
            edge: points,
            tip_loss,
            blades: blades as f64,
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
        let r_d = self
            .edge
            .iter()
            .map(|p| (p - p.dot(&n_hat) * n_hat).norm())
            .fold(0.0, f64::max);
        Some(TipLoss {
            n_hat,
            r_d,
            blades: self.blades,
            offset: Vector3::zeros(),
        })
    }

    /// The disk of a solved inflow `st` (for a last pass that keeps each
    /// strip's details).
    pub fn disk_of(&self, st: &InflowState) -> TipLoss {
        TipLoss {
            n_hat: st.n_hat,
            r_d: st.r_d,
            blades: self.blades,
            offset: Vector3::zeros(),
        }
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
                blades: self.blades,
                offset: Vector3::zeros(),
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
        // g(0) < 0. The thrust is a smooth, nearly linear function of v_i,
        // while v(T) is not (a square root): so each step fits a line
        // T(v) through the last two evaluations and solves v = v(T(v)) on
        // that line exactly (a scalar fixed point, no strip pass), kept
        // inside a bracket [lo, hi] with g(lo) < 0 < g(hi) (more inflow,
        // less thrust: g rises) by falling back to bisection. The error
        // falls superlinearly (each about a constant times the product of
        // the last two); once small, the last two evaluations interpolate
        // the loads at the final v_i without another pass.
        let on_line = |vc: f64, tc: f64, slope: f64| {
            if let Some(v) = windmill_on_line(tc - slope * vc, slope, area, axial) {
                return v;
            }
            let mut v = vc;
            for _ in 0..60 {
                let next = induced_velocity(tc + slope * (v - vc), area, axial);
                if (next - v).abs() <= 1e-15 * next.abs() {
                    return next;
                }
                v = next;
            }
            v
        };
        // First guess: a blade whose thrust falls with the axial speed it
        // sees, between a lift ∝ speed, T(0)(1 − v/V), and a drag ∝ speed²,
        // T(0)(1 − v/V)²; both solve in closed form, and their mean brackets
        // the strips closely.
        let mut v1 = -g0;
        if axial > 0.0 {
            let linear = windmill_on_line(t0, -t0 / axial, area, axial);
            let square = t0 * axial / (2.0 * area * axial * axial + t0);
            if let Some(l) = linear {
                v1 = 0.5 * (l + square);
            }
        }
        let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
        let mut prev = (0.0, g0, l0, t0);
        let (g1, l1, t1) = eval(v1);
        let mut cur = (v1, g1, l1, t1);
        for _ in 0..60 {
            let (vp, _, lp, tp) = prev;
            let (vc, gc, lc, tc) = cur;
            if gc < 0.0 {
                lo = lo.max(vc);
            } else {
                hi = hi.min(vc);
            }
            if gc == 0.0 {
                break;
            }
            let mut v = if vc != vp {
                on_line(vc, tc, (tc - tp) / (vc - vp))
            } else {
                f64::NAN
            };
            if !(v > lo && v < hi) {
                v = if hi.is_finite() {
                    0.5 * (lo + hi)
                } else {
                    2.0 * vc.max(lo)
                };
            }
            // The interpolated loads are off by about ½ L'' (v − v_c)(v − v_p)
            // and the next step would move v by about as much relative to
            // the line's curvature: stop once that product is below 1e-11 v².
            if (v - vc).abs() * (v - vp).abs() <= 1e-11 * v * v {
                let k = (v - vc) / (vc - vp);
                let loads = Loads {
                    force: lc.force + k * (lc.force - lp.force),
                    moment: lc.moment + k * (lc.moment - lp.moment),
                };
                return (loads, state(v, loads.force.dot(&n)));
            }
            let (g, l, t) = eval(v);
            prev = cur;
            cur = (v, g, l, t);
        }
        let (v, _, l, _) = cur;
        (l, state(v, l.force.dot(&n)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_secant_solve_converges_in_a_few_passes() {
        // A wing whose thrust falls linearly and then quadratically with
        // the inflow, as the strips' does: T(v) = T0 (1 − k v − m v²).
        let m = Momentum::rotor(vec![Vector3::new(0.0, 2.0, 0.0)], 1, false);
        let (t0, k, q) = (20.0, 0.2, 0.01);
        let mut passes = 0;
        let (l, st) = m.solve(
            &Vector3::new(0.0, 0.0, -3.0),
            &Vector3::new(0.0, 0.0, 3.5),
            &Vector3::new(0.0, 0.0, -1.0),
            |ue, _| {
                passes += 1;
                let v = ue.z + 3.0;
                Loads {
                    force: Vector3::new(0.0, 0.0, t0 * (1.0 - k * v - q * v * v)),
                    moment: Vector3::zeros(),
                }
            },
        );
        assert!(passes <= 5, "{passes} passes");
        let momentum = 2.0 * st.area * st.v_i * (st.axial - st.v_i);
        assert!((momentum / st.thrust - 1.0).abs() < 1e-12);
        assert!((l.force.z / st.thrust - 1.0).abs() < 1e-15);
        let v = st.v_i;
        assert!((st.thrust / (t0 * (1.0 - k * v - q * v * v)) - 1.0).abs() < 1e-13);
    }
}
