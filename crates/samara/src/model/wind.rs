//! The ambient air (MODEL §12): a mean wind profile over the height above
//! the ground, and the statistics of its turbulent fluctuations. Lab frame,
//! `z_L` down; heights `Z` above the ground in `c`, speeds in `sqrt(g c)`.
//!
//! The fluctuations are sampled along a flight as three independent
//! Ornstein–Uhlenbeck processes by their exact discretisation, from a
//! ChaCha8 stream that the configuration's seed and the flight's number
//! select: the same flight draws the same gusts on any machine and with
//! any number of threads.

use crate::config::{TurbulenceKind, WindConfig, WindModel};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// von Kármán's constant.
pub const KARMAN: f64 = 0.41;

/// Neutral surface-layer ratios `σ_u/u*`, `σ_v/u*`, `σ_w/u*`.
pub const SIGMA_RATIOS: [f64; 3] = [2.4, 1.9, 1.25];

/// Turbulence statistics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turbulence {
    /// Standard deviations along the mean wind, across it, and vertical.
    pub sigma: [f64; 3],
    /// Lagrangian time scale `T_L`.
    pub t_l: f64,
    /// Seed of the generator.
    pub seed: u64,
}

/// The ambient air of a case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wind {
    /// The mean profile.
    pub model: WindModel,
    /// Unit horizontal direction the air moves toward, in the lab.
    pub dir: Vector3<f64>,
    /// Uniform speed, or `U_ref` of the power law.
    pub speed: f64,
    /// Friction velocity.
    pub u_star: f64,
    /// Roughness length.
    pub z0: f64,
    /// Displacement height.
    pub d: f64,
    /// Power-law exponent.
    pub p: f64,
    /// Power-law reference height.
    pub z_ref: f64,
    /// The fluctuations, when on.
    pub turbulence: Option<Turbulence>,
}

impl Wind {
    /// The air a (validated) configuration describes.
    pub fn from_config(c: &WindConfig) -> Wind {
        let a = c.direction_deg.to_radians();
        let s = |given: Option<f64>, k: usize| given.unwrap_or(SIGMA_RATIOS[k] * c.u_star);
        Wind {
            model: c.model,
            dir: Vector3::new(a.cos(), a.sin(), 0.0),
            speed: c.speed,
            u_star: c.u_star,
            z0: c.roughness,
            d: c.displacement,
            p: c.exponent,
            z_ref: c.z_ref,
            turbulence: (c.turbulence == TurbulenceKind::Ou).then(|| Turbulence {
                sigma: [s(c.sigma_u, 0), s(c.sigma_v, 1), s(c.sigma_w, 2)],
                t_l: c.lagrangian_time,
                seed: c.seed,
            }),
        }
    }

    /// Whether the air is still everywhere, always.
    pub fn is_still(&self) -> bool {
        self.turbulence.is_none()
            && match self.model {
                WindModel::None => true,
                WindModel::Uniform | WindModel::Power => self.speed == 0.0,
                WindModel::Log => self.u_star == 0.0,
            }
    }

    /// Mean wind speed at the height `z` above the ground.
    pub fn speed_at(&self, z: f64) -> f64 {
        match self.model {
            WindModel::None => 0.0,
            WindModel::Uniform => self.speed,
            WindModel::Log => {
                let s = (z - self.d) / self.z0;
                if s > 1.0 {
                    self.u_star / KARMAN * s.ln()
                } else {
                    0.0
                }
            }
            WindModel::Power => {
                if z > 0.0 {
                    self.speed * (z / self.z_ref).powf(self.p)
                } else {
                    0.0
                }
            }
        }
    }

    /// Mean wind velocity (lab) at the height `z` above the ground.
    pub fn mean(&self, z: f64) -> Vector3<f64> {
        self.speed_at(z) * self.dir
    }

    /// The mean speed averaged over heights `0..h` (trapezoidal, 1000
    /// intervals): the speed a seed falling at a constant rate meets on
    /// average.
    pub fn mean_speed_below(&self, h: f64) -> f64 {
        let n = 1000;
        let f = |k: usize| self.speed_at(h * k as f64 / n as f64);
        (0.5 * (f(0) + f(n)) + (1..n).map(f).sum::<f64>()) / n as f64
    }
}

/// The fluctuations of one flight, produced one grid time after another:
/// along the mean wind `dir`, across it, and vertical. Started from the
/// stationary distribution and advanced by
/// `u'_{k+1} = e^{−dt/T_L} u'_k + σ sqrt(1 − e^{−2dt/T_L}) ξ_k`.
#[derive(Debug, Clone)]
pub struct OuStream {
    rng: ChaCha8Rng,
    a: f64,
    b: f64,
    sigma: [f64; 3],
    dir: Vector3<f64>,
    u: Option<[f64; 3]>,
}

impl OuStream {
    /// The fluctuations of flight number `stream` on a grid of step `dt`.
    pub fn new(t: &Turbulence, dir: &Vector3<f64>, stream: u64, dt: f64) -> OuStream {
        let mut rng = ChaCha8Rng::seed_from_u64(t.seed);
        rng.set_stream(stream);
        let a = (-dt / t.t_l).exp();
        OuStream {
            rng,
            a,
            b: (1.0 - a * a).sqrt(),
            sigma: t.sigma,
            dir: *dir,
            u: None,
        }
    }

    /// The fluctuation at the next grid time (lab frame).
    pub fn next_gust(&mut self) -> Vector3<f64> {
        let mut xi = || -> f64 { self.rng.sample(StandardNormal) };
        let u = match self.u {
            None => [
                self.sigma[0] * xi(),
                self.sigma[1] * xi(),
                self.sigma[2] * xi(),
            ],
            Some(p) => {
                let mut n = [0.0; 3];
                for c in 0..3 {
                    n[c] = self.a * p[c] + self.sigma[c] * self.b * xi();
                }
                n
            }
        };
        self.u = Some(u);
        let across = Vector3::new(-self.dir.y, self.dir.x, 0.0);
        u[0] * self.dir + u[1] * across + Vector3::new(0.0, 0.0, u[2])
    }
}

/// The first `n + 1` fluctuations of flight number `stream`, at `k dt`.
pub fn ou_path(
    t: &Turbulence,
    dir: &Vector3<f64>,
    stream: u64,
    dt: f64,
    n: usize,
) -> Vec<Vector3<f64>> {
    let mut s = OuStream::new(t, dir, stream, dt);
    (0..=n).map(|_| s.next_gust()).collect()
}

/// A rotation drawn uniformly (Shoemake 1992) from flight `stream`'s own
/// generator (not the gusts' stream), as a quaternion `(w, x, y, z)`.
pub fn random_attitude(seed: u64, stream: u64) -> [f64; 4] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_a771_70de);
    rng.set_stream(stream);
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let (t2, t3) = (std::f64::consts::TAU * u2, std::f64::consts::TAU * u3);
    [b * t3.cos(), a * t2.sin(), a * t2.cos(), b * t3.sin()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_have_their_closed_forms() {
        let mut c = WindConfig {
            model: WindModel::Log,
            u_star: 0.5,
            roughness: 2.0,
            displacement: 3.0,
            ..Default::default()
        };
        let w = Wind::from_config(&c);
        let z = 3.0 + 2.0 * std::f64::consts::E.powi(3);
        assert!((w.speed_at(z) - 0.5 / 0.41 * 3.0).abs() < 1e-12);
        assert_eq!(w.speed_at(4.0), 0.0);
        c.model = WindModel::Power;
        c.speed = 2.0;
        c.z_ref = 100.0;
        c.exponent = 0.25;
        let w = Wind::from_config(&c);
        assert!((w.speed_at(1600.0) - 4.0).abs() < 1e-12);
        c.direction_deg = 90.0;
        let m = Wind::from_config(&c).mean(100.0);
        assert!(m.x.abs() < 1e-15 && (m.y - 2.0).abs() < 1e-15 && m.z == 0.0);
    }

    #[test]
    fn the_ou_path_has_its_variance_and_correlation_and_repeats() {
        let t = Turbulence {
            sigma: [1.0, 0.5, 2.0],
            t_l: 1.0,
            seed: 9,
        };
        let dir = Vector3::x();
        let p = ou_path(&t, &dir, 3, 0.1, 200_000);
        assert_eq!(p, ou_path(&t, &dir, 3, 0.1, 200_000));
        assert_ne!(p[5], ou_path(&t, &dir, 4, 0.1, 200_000)[5]);
        let n = p.len() as f64;
        for (k, s) in [(0usize, 1.0f64), (1, 0.5), (2, 2.0)] {
            let var = p.iter().map(|v| v[k] * v[k]).sum::<f64>() / n;
            assert!(
                (var / (s * s) - 1.0).abs() < 0.05,
                "variance {var} vs {}",
                s * s
            );
            // Lag-one correlation e^{−dt/T_L}.
            let c = p.windows(2).map(|w| w[0][k] * w[1][k]).sum::<f64>() / (n - 1.0) / var;
            assert!((c - (-0.1f64).exp()).abs() < 0.01, "{c}");
        }
    }

    #[test]
    fn random_attitudes_are_unit_and_spread() {
        let qs: Vec<[f64; 4]> = (0..2000).map(|i| random_attitude(1, i)).collect();
        assert!(qs
            .iter()
            .all(|q| (q.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12));
        // The body z axis points anywhere: its mean is near zero.
        let mean_w2: f64 = qs.iter().map(|q| q[0] * q[0]).sum::<f64>() / 2000.0;
        assert!((mean_w2 - 0.25).abs() < 0.03, "{mean_w2}");
    }
}
