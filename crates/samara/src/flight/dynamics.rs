//! Stage 4: 6-DOF rigid-body dynamics (MODEL §6), non-dimensional.
//!
//! State layout (13 numbers): CG position `x_lab` (3), CG velocity `u_lab`
//! (3), attitude quaternion `q = (w, x, y, z)` mapping body to lab vectors
//! (4), angular velocity `omega_body` (3). The lab `z` axis points down.

use crate::config::InitialConfig;
use crate::error::Result;
use crate::flight::integrate::OdeSystem;
use crate::model::aero::Loads;
use crate::model::seed::Seed;
use crate::model::wind::{LogAnchor, OuStream, Wind};
use nalgebra::{Matrix3, SVector, Vector3};

/// Number of state components.
pub const STATE_DIM: usize = 13;

/// The state as a flat vector for the integrators.
pub type StateVec = SVector<f64, STATE_DIM>;

/// The state of the seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// CG position in the lab frame [c].
    pub x_lab: Vector3<f64>,
    /// CG velocity in the lab frame [sqrt(g c)].
    pub u_lab: Vector3<f64>,
    /// Attitude quaternion `(w, x, y, z)`, body → lab.
    pub q: [f64; 4],
    /// Angular velocity in the body frame [sqrt(g/c)].
    pub omega_body: Vector3<f64>,
}

impl State {
    /// The nominal initial state (MODEL §6.1) or the configured full state.
    pub fn initial(cfg: &InitialConfig) -> Result<State> {
        cfg.validate()?;
        if let Some(s) = &cfg.state {
            let n = s.q.iter().map(|v| v * v).sum::<f64>().sqrt();
            return Ok(State {
                x_lab: Vector3::from(s.x_lab),
                u_lab: Vector3::from(s.u_lab),
                q: [s.q[0] / n, s.q[1] / n, s.q[2] / n, s.q[3] / n],
                omega_body: Vector3::from(s.omega_body),
            });
        }
        // A rotation of π about y_L: x_B = −x_L, y_B = y_L, z_B = −z_L (up).
        Ok(State {
            x_lab: Vector3::zeros(),
            u_lab: Vector3::zeros(),
            q: [0.0, 0.0, 1.0, 0.0],
            omega_body: Vector3::new(0.0, 0.0, cfg.omega0),
        })
    }

    /// Packs into the integrator's vector.
    pub fn to_vec(&self) -> StateVec {
        let mut y = StateVec::zeros();
        y.fixed_rows_mut::<3>(0).copy_from(&self.x_lab);
        y.fixed_rows_mut::<3>(3).copy_from(&self.u_lab);
        for k in 0..4 {
            y[6 + k] = self.q[k];
        }
        y.fixed_rows_mut::<3>(10).copy_from(&self.omega_body);
        y
    }

    /// Unpacks from the integrator's vector.
    pub fn from_vec(y: &StateVec) -> State {
        State {
            x_lab: y.fixed_rows::<3>(0).into(),
            u_lab: y.fixed_rows::<3>(3).into(),
            q: [y[6], y[7], y[8], y[9]],
            omega_body: y.fixed_rows::<3>(10).into(),
        }
    }

    /// The rotation matrix body → lab.
    pub fn rotation(&self) -> Matrix3<f64> {
        rotation(&self.q)
    }
}

/// Rotation matrix of a quaternion `(w, x, y, z)`, normalised on the fly so
/// that a slightly non-unit `q` (inside a step) still gives a rotation.
#[inline]
pub fn rotation(q: &[f64; 4]) -> Matrix3<f64> {
    let [w, x, y, z] = *q;
    let s = 2.0 / (w * w + x * x + y * y + z * z);
    Matrix3::new(
        1.0 - s * (y * y + z * z),
        s * (x * y - w * z),
        s * (x * z + w * y),
        s * (x * y + w * z),
        1.0 - s * (x * x + z * z),
        s * (y * z - w * x),
        s * (x * z - w * y),
        s * (y * z + w * x),
        1.0 - s * (x * x + y * y),
    )
}

/// The air one flight meets: the mean wind over the height above the
/// ground, plus the turbulent fluctuations sampled along this flight on
/// their own time grid (see [`gust_step`]), drawn ahead of each step by
/// [`Air::prepare`] and interpolated linearly between grid points: the
/// gusts a flight meets do not depend on the integrator or its step, and
/// [`Air::velocity`] is a pure function of time and place (to rounding:
/// the log profile's logarithm is taken from the step's start,
/// [`Wind::speed_near`]).
#[derive(Debug, Clone)]
pub struct Air {
    /// The mean profile and the turbulence statistics.
    pub wind: Wind,
    /// Release height `H` of G above the ground [c] (heights are
    /// `Z = H − z_lab`); without a ground, the mean wind must not depend
    /// on height.
    pub ground: Option<f64>,
    /// Spacing of the fluctuations' grid.
    pub gust_dt: f64,
    gusts: Gusts,
    /// The log profile's logarithm at the height where the current step
    /// starts ([`Wind::speed_near`]).
    anchor: Option<LogAnchor>,
}

/// The part of a flight's gust path the current step can reach: grid
/// points `first..first + path.len()` (older ones are dropped as the
/// flight moves on; no evaluation goes back before the step it is in).
#[derive(Debug, Clone)]
struct Gusts {
    first: usize,
    path: std::collections::VecDeque<Vector3<f64>>,
    source: Option<OuStream>,
}

/// Fraction of the Lagrangian time `T_L` between two gust grid points.
pub const GUST_STEPS_PER_TL: f64 = 50.0;

/// Finest gust grid [sqrt(c/g)]: far below the seed's own time scales
/// (a spin period is about 2), so a finer one would change nothing it
/// responds to, only the cost.
pub const MIN_GUST_STEP: f64 = 0.002;

/// The spacing of the gust grid for a Lagrangian time `t_l`:
/// `T_L / 50`, no finer than [`MIN_GUST_STEP`]. Linear interpolation of
/// the exact Ornstein–Uhlenbeck values keeps at least 99 % of the
/// variance between grid points (`(1 + e^{−1/50})/2` at mid-grid).
pub fn gust_step(t_l: f64) -> f64 {
    (t_l / GUST_STEPS_PER_TL).max(MIN_GUST_STEP)
}

impl Air {
    /// The air of flight number `stream`.
    pub fn new(wind: Wind, ground: Option<f64>, stream: u64) -> Air {
        let gust_dt = wind
            .turbulence
            .as_ref()
            .map_or(1.0, |t| gust_step(t.shortest_t_l()));
        let source = wind
            .turbulence
            .as_ref()
            .map(|t| OuStream::new(t, &wind.dir, stream, gust_dt));
        Air {
            wind,
            ground,
            gust_dt,
            gusts: Gusts {
                first: 0,
                path: std::collections::VecDeque::new(),
                source,
            },
            anchor: None,
        }
    }

    /// The grid cell of time `t`: its index and the fraction through it.
    #[inline]
    fn cell(&self, t: f64) -> (usize, f64) {
        let s = (t / self.gust_dt).max(0.0);
        let k = s.floor();
        (k as usize, s - k)
    }

    /// Draws the gusts a step from time `t` to `t + h` meets, with G at
    /// `z_lab` moving down at `u_z` when it starts, and forgets those
    /// before `t`. Thomson's model draws them for the height and the fall
    /// speed through the air at the step's start (MODEL §12.6).
    pub fn prepare(&mut self, t: f64, h: f64, z_lab: f64, u_z: f64) {
        if let Some(g) = self.ground {
            self.anchor = self.wind.anchor(g - z_lab);
        }
        let (from, _) = self.cell(t);
        let (to, _) = self.cell(t + h.max(0.0));
        if self.gusts.source.is_some() && self.gusts.first + self.gusts.path.len() < to + 2 {
            let z = self.ground.map_or(0.0, |g| g - z_lab);
            let lsm = self.wind.turbulence.is_some_and(|t| t.lsm.is_some());
            let fall = if lsm {
                (u_z - self.velocity(t, z_lab).z).abs()
            } else {
                0.0
            };
            let g = &mut self.gusts;
            if let Some(src) = &mut g.source {
                while g.first + g.path.len() < to + 2 {
                    g.path.push_back(src.next_gust(z, fall));
                }
            }
        }
        // Forget the gusts before the step.
        let g = &mut self.gusts;
        while g.first < from && g.path.len() > 2 {
            g.path.pop_front();
            g.first += 1;
        }
    }

    /// Air velocity (lab) at time `t` where G is at `z_lab`, from the
    /// gusts [`Air::prepare`] drew (a time outside them takes the nearest
    /// drawn point; no integrator asks for one).
    #[inline]
    pub fn velocity(&self, t: f64, z_lab: f64) -> Vector3<f64> {
        let z = self.ground.map_or(0.0, |h| h - z_lab);
        let mut v = self.wind.speed_near(z, self.anchor.as_ref()) * self.wind.dir;
        let g = &self.gusts;
        if g.source.is_some() && !g.path.is_empty() {
            let (k, f) = self.cell(t);
            let last = g.path.len() - 1;
            let (j, f) = match k.checked_sub(g.first) {
                Some(j) if j < last => (j, f),
                Some(_) => (last, 0.0),
                None => (0, 0.0),
            };
            let next = g.path[(j + 1).min(last)];
            v += g.path[j] * (1.0 - f) + next * f;
        }
        v
    }
}

/// The equations of motion of one seed, with the air it flies through.
#[derive(Debug, Clone)]
pub struct Dynamics<'a> {
    /// The seed.
    pub seed: &'a Seed,
    /// The ambient air, when it moves.
    pub air: Option<Air>,
}

/// What one evaluation of [`Dynamics`] reports besides the derivative.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Evaluated {
    /// The aerodynamic loads.
    pub loads: Loads,
    /// The air's velocity (lab) at G.
    pub air: Vector3<f64>,
}

impl<'a> Dynamics<'a> {
    /// Equations of motion of `seed` in still air.
    pub fn new(seed: &'a Seed) -> Self {
        Dynamics { seed, air: None }
    }

    /// Equations of motion of `seed` in the air `air`.
    pub fn in_air(seed: &'a Seed, air: Air) -> Self {
        Dynamics {
            seed,
            air: Some(air),
        }
    }
}

impl OdeSystem<STATE_DIM> for Dynamics<'_> {
    type Aux = Evaluated;

    /// `dx/dt = u`; `rho m du/dt = Q F + (rho m − V) ẑ_L`;
    /// `dq/dt = ½ q ⊗ (0, ω)`; `rho I dω/dt = M − ω × (rho I ω)`; with the
    /// fluid's added mass (MODEL §15.5) the two rates come from one 6 × 6
    /// solve in the body frame.
    #[inline]
    fn eval(&self, t: f64, y: &StateVec) -> (StateVec, Evaluated) {
        let seed = self.seed;
        let q = [y[6], y[7], y[8], y[9]];
        let r = rotation(&q);
        let u_lab = Vector3::new(y[3], y[4], y[5]);
        let omega = Vector3::new(y[10], y[11], y[12]);
        // Every aerodynamic term sees the velocity relative to the air.
        let air = match &self.air {
            Some(a) => a.velocity(t, y[2]),
            None => Vector3::zeros(),
        };
        let u_rel = u_lab - air;
        let u_body = r.transpose() * u_rel;
        // Gravity (lab z, down) seen in the body: the third row of r.
        let down_body = Vector3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)]);
        let loads = seed.aero.loads(&u_body, &omega, &down_body);
        let moment = match seed.buoyancy_moment(&down_body) {
            Some(b) => loads.moment + b,
            None => loads.moment,
        };
        let (acc, omega_dot) =
            match seed.added_mass_rates(&loads.force, &moment, &u_body, &omega, &down_body) {
                None => {
                    let mut acc = r * loads.force;
                    acc.z += seed.net_weight;
                    acc /= seed.dyn_mass;
                    let h = seed.inertia_dyn * omega;
                    (acc, seed.inertia_dyn_inv * (moment - omega.cross(&h)))
                }
                // MODEL §15.5: the rate of the body-frame velocity relative
                // to the air (its own acceleration left out) turned back to
                // the lab's acceleration of G.
                Some((du_b, dw)) => (r * (du_b + omega.cross(&u_body)), dw),
            };
        let [w, x, yq, z] = q;
        let (p, qq, rr) = (omega.x, omega.y, omega.z);
        let mut d = StateVec::zeros();
        d[0] = u_lab.x;
        d[1] = u_lab.y;
        d[2] = u_lab.z;
        d[3] = acc.x;
        d[4] = acc.y;
        d[5] = acc.z;
        d[6] = -0.5 * (x * p + yq * qq + z * rr);
        d[7] = 0.5 * (w * p + yq * rr - z * qq);
        d[8] = 0.5 * (w * qq + z * p - x * rr);
        d[9] = 0.5 * (w * rr + x * qq - yq * p);
        d[10] = omega_dot.x;
        d[11] = omega_dot.y;
        d[12] = omega_dot.z;
        (d, Evaluated { loads, air })
    }

    /// Draws the gusts the step meets.
    #[inline]
    fn prepare(&mut self, t: f64, y: &StateVec, h: f64) {
        if let Some(a) = &mut self.air {
            a.prepare(t, h, y[2], y[5]);
        }
    }

    /// Renormalises the quaternion.
    #[inline]
    fn project(&self, y: &mut StateVec) {
        let n = (y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]).sqrt();
        if n > 0.0 && n.is_finite() {
            for k in 6..10 {
                y[k] /= n;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn initial_attitude_is_flat_upper_surface_up() {
        let s = State::initial(&InitialConfig::default()).unwrap();
        let r = s.rotation();
        assert!((r * Vector3::x() - -Vector3::x()).norm() < 1e-15);
        assert!((r * Vector3::y() - Vector3::y()).norm() < 1e-15);
        assert!((r * Vector3::z() - -Vector3::z()).norm() < 1e-15);
        assert_eq!(State::from_vec(&s.to_vec()), s);
    }

    #[test]
    fn the_equations_of_motion_can_be_shared_between_threads() {
        fn shared<T: Sync + Send>() {}
        shared::<Dynamics<'static>>();
        shared::<Air>();
    }

    #[test]
    fn rotation_is_orthonormal_for_non_unit_quaternions() {
        let r = rotation(&[1.3, -0.2, 0.7, 0.4]);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
        assert!((r.determinant() - 1.0).abs() < 1e-14);
    }
}
