//! The fluid's added mass (MODEL §15.5): the non-circulatory reaction of
//! the fluid a plate pushes aside as it accelerates across itself.
//!
//! Strip by strip, a chord `c` and width `Δs` carries `m_a = π c² Δs / 4`
//! (the fluid in the circle on its chord, per unit span: Sedov 1965,
//! Newman 1977 §4.13) along its normal `n`, at mid-chord `p`; its force is
//! `−m_a (d v_n/dt) n` with `v_n = n · (u + ω × p)` the normal velocity
//! relative to the fluid, the derivative taken in the body's own frame.
//! The pod (the nut's ellipsoid, taken as a sphere of its volume) adds
//! half the fluid mass it displaces, `V_pod / 2`, in every direction at
//! its centre. With the body velocities `ν = (u_B, ω)` each term is a row
//! `J = (nᵀ, (p × n)ᵀ)`, so the fluid adds `A = Σ m_a Jᵀ J` to the body's
//! 6 × 6 mass matrix; the equations stay explicit after one solve with the
//! constant inverse of `diag(ρ m 1, ρ I) + A`, found once per seed.
//!
//! Every term is linear in the accelerations and vanishes when `ν` is
//! constant in the body frame: steady autorotation and every equilibrium
//! are the same with and without it; transients and eigenvalues move.

use crate::config::AddedMassRule;
use crate::model::aero::Aero;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// A 6 × 6 matrix on the body velocities `(u_B, ω)`.
pub type Matrix6 = SMatrix<f64, 6, 6>;
/// A vector of the body velocities or of their rates.
pub type Vector6 = SVector<f64, 6>;

/// Below this mean density ratio (seed over fluid) `fluid.added_mass =
/// "auto"` turns the added mass on: MODEL §15.5 calls it important below
/// about 10 and negligible in air (ratios in the hundreds).
pub const AUTO_BELOW_RATIO: f64 = 10.0;

/// The fluid's share of a seed's inertia.
#[derive(Debug, Clone, PartialEq)]
pub struct AddedMass {
    /// `A`, the added mass matrix on `(u_B, ω)` about G in B [ρ_f c³,
    /// ρ_f c⁴, ρ_f c⁵ by block].
    pub matrix: Matrix6,
    /// The inverse of the body's mass matrix plus `A`.
    pub inverse: Matrix6,
    /// Sum of the strips' `m_a` [ρ_f c³].
    pub strips: f64,
    /// The pod's `V_pod / 2` [ρ_f c³].
    pub pod: f64,
}

impl AddedMass {
    /// The added mass of the strips of `aero` (every piece of every wing)
    /// and of a pod of volume `pod_volume` centred at `pod` (relative to G,
    /// in B), for a body of mass `mass` and inertia `inertia` about G.
    /// `None` if the total matrix cannot be inverted (it is positive
    /// definite whenever the body's own is).
    pub fn new(
        aero: &Aero,
        pod: &Vector3<f64>,
        pod_volume: f64,
        mass: f64,
        inertia: &Matrix3<f64>,
    ) -> Option<AddedMass> {
        let mut a = Matrix6::zeros();
        let mut strips = 0.0;
        for_each_strip(aero, |p, n, m_a| {
            let j = row(&p, &n);
            a += m_a * j * j.transpose();
            strips += m_a;
        });
        let pod_mass = 0.5 * pod_volume;
        for n in [Vector3::x(), Vector3::y(), Vector3::z()] {
            let j = row(pod, &n);
            a += pod_mass * j * j.transpose();
        }
        let mut total = a;
        for k in 0..3 {
            total[(k, k)] += mass;
        }
        for r in 0..3 {
            for c in 0..3 {
                total[(3 + r, 3 + c)] += inertia[(r, c)];
            }
        }
        let inverse = total.try_inverse()?;
        inverse.iter().all(|v| v.is_finite()).then_some(AddedMass {
            matrix: a,
            inverse,
            strips,
            pod: pod_mass,
        })
    }

    /// The body-frame rates `(du_B/dt, dω/dt)` under the generalised force
    /// `f` (force and moment about G, in B, with the rigid body's own
    /// velocity terms `−ρ m ω × u` and `−ω × ρ I ω` already in it).
    #[inline]
    pub fn rates(&self, f: &Vector6) -> (Vector3<f64>, Vector3<f64>) {
        let x = self.inverse * f;
        (
            Vector3::new(x[0], x[1], x[2]),
            Vector3::new(x[3], x[4], x[5]),
        )
    }
}

/// Whether `rule` turns the added mass on for a seed of mean density ratio
/// `ratio`.
pub fn applies(rule: AddedMassRule, ratio: f64) -> bool {
    match rule {
        AddedMassRule::On => true,
        AddedMassRule::Off => false,
        AddedMassRule::Auto => ratio < AUTO_BELOW_RATIO,
    }
}

/// The row `J = (nᵀ, (p × n)ᵀ)`: the normal velocity at `p` per body
/// velocity.
fn row(p: &Vector3<f64>, n: &Vector3<f64>) -> Vector6 {
    let m = p.cross(n);
    Vector6::from_column_slice(&[n.x, n.y, n.z, m.x, m.y, m.z])
}

/// Calls `f(p, n, m_a)` for every load point: its mid-chord `p` relative
/// to G and its normal `n`, in B, and its `m_a = π c² Δs / 4` [ρ_f c³].
/// Gauss-rule strips carry two points each, whose `c² Δs` weights sum to
/// the strip's `∫ c² dy`.
pub fn for_each_strip(aero: &Aero, mut f: impl FnMut(Vector3<f64>, Vector3<f64>, f64)) {
    // `km = ½ c² Δs`, so `m_a = (π/2) km`.
    let weight = std::f64::consts::FRAC_PI_2;
    let wings = &aero.wings;
    for (pn, s, j) in wings.points() {
        let local = Vector3::new(s.rx[j] + 0.25 * s.chord[j], s.ry[j], 0.0);
        let weight = weight * s.km[j];
        f(
            pn.origin + pn.axes * local,
            pn.axes.column(2).into_owned(),
            weight,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_turns_on_below_ten_only_when_automatic() {
        assert!(applies(AddedMassRule::Auto, 1.4));
        assert!(!applies(AddedMassRule::Auto, 10.0));
        assert!(!applies(AddedMassRule::Auto, 300.0));
        assert!(applies(AddedMassRule::On, 300.0));
        assert!(!applies(AddedMassRule::Off, 1.4));
    }

    #[test]
    fn a_row_gives_the_normal_velocity_of_a_point() {
        let (p, n) = (Vector3::new(0.3, -1.2, 0.4), Vector3::new(0.0, 0.6, 0.8));
        let (u, w) = (Vector3::new(0.1, 0.2, -0.7), Vector3::new(1.5, -0.3, 2.0));
        let j = row(&p, &n);
        let nu = Vector6::from_column_slice(&[u.x, u.y, u.z, w.x, w.y, w.z]);
        let direct = n.dot(&(u + w.cross(&p)));
        assert!((j.dot(&nu) - direct).abs() < 1e-15);
    }
}
