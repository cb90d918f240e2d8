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

pub use crate::config::wind_defaults::*;

/// A canopy of height `h` (MODEL §12.6): inside, the mean wind
/// `U_h e^{a (Z/h − 1)}` and the standard deviations `σ_h e^{α (Z/h − 1)}`;
/// above, the log profile with `d` and `z_0`, continuous at `h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Canopy {
    /// Height `h`.
    pub h: f64,
    /// Wind attenuation `a`.
    pub a: f64,
    /// Standard deviations' attenuation `α`.
    pub alpha: f64,
    /// Lagrangian time inside, `T_L u*/h`.
    pub t_l_scaled: f64,
}

/// How the turbulence statistics change with height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile {
    /// The same everywhere: `sigma` and `t_l`.
    Homogeneous,
    /// Thomson's model over a canopy and its surface layer (MODEL §12.6):
    /// the standard deviations decay into the canopy, `T_L` is
    /// `max(T_L u*/h · h/u*, κ u* max(Z − d, z_0)/σ_w²)`.
    Canopy {
        /// The canopy (height 0: none, only the surface layer).
        canopy: Canopy,
        /// Friction velocity.
        u_star: f64,
        /// Displacement height of the log profile.
        d: f64,
        /// Roughness length of the log profile.
        z0: f64,
    },
}

/// Turbulence statistics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turbulence {
    /// Standard deviations along the mean wind, across it, and vertical
    /// (above a canopy, or everywhere when homogeneous).
    pub sigma: [f64; 3],
    /// Lagrangian time scale `T_L` (of a homogeneous profile).
    pub t_l: f64,
    /// Seed of the generator.
    pub seed: u64,
    /// `"lsm"`: Thomson's well-mixed model with these height profiles;
    /// `None`: `"ou"`, independent Ornstein–Uhlenbeck processes.
    pub lsm: Option<Lsm>,
}

/// What Thomson's model needs beside the standard deviations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lsm {
    /// How the statistics change with height.
    pub profile: Profile,
    /// Csanady's `β` (0: no crossing-trajectory effect).
    pub beta: f64,
    /// Thomson's drift term; off only to show what it corrects.
    pub drift: bool,
}

/// The statistics at one height: standard deviations, the height
/// derivatives of the variances, and the Lagrangian time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Local {
    /// `σ_u, σ_v, σ_w`.
    pub sigma: [f64; 3],
    /// `dσ²/dZ` of each.
    pub dvar_dz: [f64; 3],
    /// `T_L`.
    pub t_l: f64,
}

impl Turbulence {
    /// The statistics at the height `z` above the ground.
    pub fn at(&self, z: f64) -> Local {
        match self.lsm.map(|l| l.profile) {
            None | Some(Profile::Homogeneous) => Local {
                sigma: self.sigma,
                dvar_dz: [0.0; 3],
                t_l: self.t_l,
            },
            Some(Profile::Canopy {
                canopy: c,
                u_star,
                d,
                z0,
            }) => {
                let z = z.max(0.0);
                let (mut sigma, mut dvar_dz) = (self.sigma, [0.0; 3]);
                if z < c.h {
                    let f = (c.alpha * (z / c.h - 1.0)).exp();
                    for k in 0..3 {
                        sigma[k] *= f;
                        dvar_dz[k] = 2.0 * c.alpha / c.h * sigma[k] * sigma[k];
                    }
                }
                let sw = self.sigma[2];
                let above = if sw > 0.0 {
                    KARMAN * u_star * (z - d).max(z0) / (sw * sw)
                } else {
                    0.0
                };
                Local {
                    sigma,
                    dvar_dz,
                    t_l: (c.t_l_scaled * c.h / u_star).max(above),
                }
            }
        }
    }

    /// The shortest Lagrangian time anywhere: at the ground, since `T_L`
    /// does not decrease with height (constant inside a canopy, growing in
    /// the surface layer above).
    pub fn shortest_t_l(&self) -> f64 {
        self.at(0.0).t_l
    }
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
    /// Roughness length (of the log profile, over a canopy the one above it).
    pub z0: f64,
    /// Displacement height (likewise).
    pub d: f64,
    /// Power-law exponent.
    pub p: f64,
    /// Power-law reference height.
    pub z_ref: f64,
    /// The canopy of `"canopy"` (none when its height is 0).
    pub canopy: Option<Canopy>,
    /// The fluctuations, when on.
    pub turbulence: Option<Turbulence>,
}

/// One height `z` of the log profile, with `1/(z − d)` and
/// `ln s = ln((z − d)/z_0)` ([`Wind::anchor`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogAnchor {
    z: f64,
    inv_above: f64,
    ln_s: f64,
}

/// `ln(1 + x)` for `|x| ≤ 1/128` from its Taylor series to `x⁸`
/// (alternating terms `(−1)^{k+1} x^k/k`), summed by Estrin's scheme: the
/// remainder is below `x⁹/9 < 2e-20`.
#[inline]
fn ln_1p_series(x: f64) -> f64 {
    let x2 = x * x;
    let x4 = x2 * x2;
    let a = x.mul_add(-1.0 / 2.0, 1.0);
    let b = x.mul_add(-1.0 / 4.0, 1.0 / 3.0);
    let c = x.mul_add(-1.0 / 6.0, 1.0 / 5.0);
    let d = x.mul_add(-1.0 / 8.0, 1.0 / 7.0);
    let ab = b.mul_add(x2, a);
    let cd = d.mul_add(x2, c);
    x * cd.mul_add(x4, ab)
}

impl Wind {
    /// The air of a (validated) case, its canopy height given in metres
    /// or in chords.
    pub fn of(cfg: &crate::config::Config) -> Wind {
        if cfg.wind.canopy_height_m.is_none() {
            return Wind::from_config(&cfg.wind);
        }
        let mut c = cfg.wind.clone();
        c.canopy_height = cfg.canopy_height();
        Wind::from_config(&c)
    }

    /// The air a (validated) `[wind]` describes (`wind.canopy_height` in
    /// chords; see [`Wind::of`] for metres).
    pub fn from_config(c: &WindConfig) -> Wind {
        let a = c.direction_deg.to_radians();
        let s = |given: Option<f64>, k: usize| given.unwrap_or(SIGMA_RATIOS[k] * c.u_star);
        let h = c.canopy_height.unwrap_or(0.0);
        let canopy = (c.model == WindModel::Canopy && h > 0.0).then(|| Canopy {
            h,
            a: c.canopy_attenuation.unwrap_or(CANOPY_ATTENUATION),
            alpha: c
                .canopy_sigma_attenuation
                .unwrap_or(CANOPY_SIGMA_ATTENUATION),
            t_l_scaled: c.canopy_lagrangian_time.unwrap_or(CANOPY_LAGRANGIAN_TIME),
        });
        let (d, z0) = match canopy {
            Some(cp) => (
                c.canopy_displacement.unwrap_or(CANOPY_DISPLACEMENT) * cp.h,
                c.canopy_roughness.unwrap_or(CANOPY_ROUGHNESS) * cp.h,
            ),
            None => (c.displacement, c.roughness),
        };
        let profile = if c.model == WindModel::Canopy {
            Profile::Canopy {
                canopy: canopy.unwrap_or(Canopy {
                    h: 0.0,
                    a: 0.0,
                    alpha: 0.0,
                    t_l_scaled: 0.0,
                }),
                u_star: c.u_star,
                d,
                z0,
            }
        } else {
            Profile::Homogeneous
        };
        let turbulence = match c.turbulence {
            TurbulenceKind::None => None,
            kind => Some(Turbulence {
                sigma: [s(c.sigma_u, 0), s(c.sigma_v, 1), s(c.sigma_w, 2)],
                t_l: c.lagrangian_time,
                seed: c.seed,
                lsm: (kind == TurbulenceKind::Lsm).then(|| Lsm {
                    profile,
                    beta: c.crossing_beta.unwrap_or(CROSSING_BETA),
                    drift: true,
                }),
            }),
        };
        Wind {
            model: c.model,
            dir: Vector3::new(a.cos(), a.sin(), 0.0),
            speed: c.speed,
            u_star: c.u_star,
            z0,
            d,
            p: c.exponent,
            z_ref: c.z_ref,
            canopy,
            turbulence,
        }
    }

    /// Whether the air is still everywhere, always.
    pub fn is_still(&self) -> bool {
        self.turbulence.is_none()
            && match self.model {
                WindModel::None => true,
                WindModel::Uniform | WindModel::Power => self.speed == 0.0,
                WindModel::Log | WindModel::Canopy => self.u_star == 0.0,
            }
    }

    /// The log profile's speed at `z` (zero below `d + z_0`).
    #[inline]
    fn log_speed(&self, z: f64) -> f64 {
        let s = (z - self.d) / self.z0;
        if s > 1.0 {
            self.u_star / KARMAN * s.ln()
        } else {
            0.0
        }
    }

    /// The log profile's logarithm at the height `z`, kept so that heights
    /// near it take theirs from a series ([`Wind::speed_near`]); none for a
    /// profile without a logarithm there.
    pub fn anchor(&self, z: f64) -> Option<LogAnchor> {
        let above = z - self.d;
        let s = above / self.z0;
        (self.is_log_at(z) && s > 1.0 && s.is_finite()).then(|| LogAnchor {
            z,
            inv_above: 1.0 / above,
            ln_s: s.ln(),
        })
    }

    /// Whether the mean wind at `z` is the log profile (the `"log"` model,
    /// or above a canopy).
    #[inline]
    fn is_log_at(&self, z: f64) -> bool {
        match self.model {
            WindModel::Log => true,
            WindModel::Canopy => self.canopy.is_none_or(|c| z >= c.h),
            _ => false,
        }
    }

    /// [`Wind::speed_at`], the logarithm of the log profile taken from the
    /// anchor's when the height is within a 128th of its `z − d`:
    /// `ln s = ln s_a + ln(1 + x)`, `x = (z − z_a)/(z_a − d)`, the second
    /// term from its series to `x⁸`, whose remainder (below `2e-20`) is far
    /// under the rounding of `ln s` itself. A step's evaluations stay
    /// within a 128th of its start above about 90 c (a seed falls less
    /// than a chord a step), so they take no logarithm of their own there;
    /// the speed equals [`Wind::speed_at`]'s to rounding (tested).
    #[inline]
    pub fn speed_near(&self, z: f64, anchor: Option<&LogAnchor>) -> f64 {
        let Some(a) = anchor else {
            return self.speed_at(z);
        };
        let x = (z - a.z) * a.inv_above;
        if x.abs() > 1.0 / 128.0 || z - self.d <= self.z0 || !self.is_log_at(z) {
            return self.speed_at(z);
        }
        self.u_star / KARMAN * (a.ln_s + ln_1p_series(x))
    }

    /// Mean wind speed at the height `z` above the ground.
    pub fn speed_at(&self, z: f64) -> f64 {
        match self.model {
            WindModel::None => 0.0,
            WindModel::Uniform => self.speed,
            WindModel::Log => self.log_speed(z),
            WindModel::Canopy => match self.canopy {
                Some(c) if z < c.h => self.log_speed(c.h) * (c.a * (z.max(0.0) / c.h - 1.0)).exp(),
                _ => self.log_speed(z),
            },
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

    /// The mean of `f` over heights `0..h` (trapezoidal, 1000 intervals).
    fn average_below(h: f64, f: impl Fn(f64) -> f64) -> f64 {
        let n = 1000;
        let g = |k: usize| f(h * k as f64 / n as f64);
        (0.5 * (g(0) + g(n)) + (1..n).map(g).sum::<f64>()) / n as f64
    }

    /// The mean speed averaged over heights `0..h`: the speed a seed
    /// falling at a constant rate meets on average.
    pub fn mean_speed_below(&self, h: f64) -> f64 {
        Self::average_below(h, |z| self.speed_at(z))
    }

    /// The vertical eddy diffusivity `σ_w² T_L` averaged over heights
    /// `0..h` (the profile-averaged statistic of the WALD kernel, Katul
    /// et al. 2005); for homogeneous turbulence, `σ_w² T_L` itself.
    pub fn mean_diffusivity_below(&self, h: f64) -> Option<f64> {
        let t = self.turbulence?;
        if t.lsm.is_none_or(|l| l.profile == Profile::Homogeneous) {
            return Some(t.sigma[2] * t.sigma[2] * t.t_l);
        }
        Some(Self::average_below(h, |z| {
            let l = t.at(z);
            l.sigma[2] * l.sigma[2] * l.t_l
        }))
    }
}

/// The fluctuations of one flight, produced one grid time after another:
/// along the mean wind `dir`, across it, and vertical. Started from the
/// stationary distribution at the release height; `"ou"` advances each by
/// `u'_{k+1} = e^{−dt/T_L} u'_k + σ sqrt(1 − e^{−2dt/T_L}) ξ_k`, `"lsm"`
/// by the same exact decay with the local `σ` and `T_L` of the height the
/// seed is at, plus Thomson's drift (MODEL §12.6).
#[derive(Debug, Clone)]
pub struct OuStream {
    rng: ChaCha8Rng,
    dt: f64,
    turbulence: Turbulence,
    dir: Vector3<f64>,
    u: Option<[f64; 3]>,
    /// The last time scale of each component and its decay `(T, a, b)`:
    /// `a = e^{−dt/T}`, `b = sqrt(1 − a²)` (`"ou"` keeps `T_L`'s).
    decay: [(f64, f64, f64); 3],
}

impl OuStream {
    /// The fluctuations of flight number `stream` on a grid of step `dt`.
    pub fn new(t: &Turbulence, dir: &Vector3<f64>, stream: u64, dt: f64) -> OuStream {
        let mut rng = ChaCha8Rng::seed_from_u64(t.seed);
        rng.set_stream(stream);
        let a = (-dt / t.t_l).exp();
        OuStream {
            rng,
            dt,
            turbulence: *t,
            dir: *dir,
            u: None,
            decay: [(t.t_l, a, (1.0 - a * a).sqrt()); 3],
        }
    }

    /// The fluctuation at the next grid time (lab frame), for a seed at
    /// height `z` above the ground falling through the air at `fall`
    /// (both used by `"lsm"` only).
    pub fn next_gust(&mut self, z: f64, fall: f64) -> Vector3<f64> {
        let u = match self.turbulence.lsm {
            None => self.next_ou(),
            Some(l) => self.next_lsm(&l, z, fall),
        };
        self.u = Some(u);
        let across = Vector3::new(-self.dir.y, self.dir.x, 0.0);
        u[0] * self.dir + u[1] * across + Vector3::new(0.0, 0.0, u[2])
    }

    fn next_ou(&mut self) -> [f64; 3] {
        let sigma = self.turbulence.sigma;
        let mut xi = || -> f64 { self.rng.sample(StandardNormal) };
        match self.u {
            None => [sigma[0] * xi(), sigma[1] * xi(), sigma[2] * xi()],
            Some(p) => {
                let (_, a, b) = self.decay[0];
                let mut n = [0.0; 3];
                for c in 0..3 {
                    n[c] = a * p[c] + sigma[c] * b * xi();
                }
                n
            }
        }
    }

    /// One step of Thomson's model in height `Z` (up; the third component
    /// is stored down, as the lab's `z`): for the vertical `w`,
    /// `dw = −w/T dt + ½ (1 + w²/σ_w²) dσ_w²/dZ dt + …`; for a horizontal
    /// `u` independent of `w`, `du = −u/T dt + ½ u w/σ_u² dσ_u²/dZ dt + …`
    /// (the drift that keeps its Gaussian of variance `σ_u²(Z)`), the
    /// decay and noise by the exact discretisation with the local `T`,
    /// shortened by the crossing-trajectory effect.
    fn next_lsm(&mut self, l: &Lsm, z: f64, fall: f64) -> [f64; 3] {
        let s = self.turbulence.at(z);
        let mut xi = || -> f64 { self.rng.sample(StandardNormal) };
        let Some(p) = self.u else {
            return [s.sigma[0] * xi(), s.sigma[1] * xi(), s.sigma[2] * xi()];
        };
        // Csanady (1963): along the fall (vertical) T/sqrt(1 + (β w_s/σ_w)²),
        // across it (horizontal) T/sqrt(1 + 4 (β w_s/σ_w)²).
        let c = if l.beta > 0.0 && s.sigma[2] > 0.0 {
            let r = l.beta * fall / s.sigma[2];
            r * r
        } else {
            0.0
        };
        let w_up = -p[2];
        let mut n = [0.0; 3];
        for k in 0..3 {
            let t = if c == 0.0 {
                s.t_l
            } else if k == 2 {
                s.t_l / (1.0 + c).sqrt()
            } else {
                s.t_l / (1.0 + 4.0 * c).sqrt()
            };
            let (a, b) = if t == self.decay[k].0 {
                (self.decay[k].1, self.decay[k].2)
            } else {
                let a = (-self.dt / t).exp();
                let b = (1.0 - a * a).sqrt();
                self.decay[k] = (t, a, b);
                (a, b)
            };
            let var = s.sigma[k] * s.sigma[k];
            let drift = if !l.drift || var == 0.0 || s.dvar_dz[k] == 0.0 {
                0.0
            } else if k == 2 {
                // Down is minus up: the drift of w_up, negated.
                -0.5 * (1.0 + w_up * w_up / var) * s.dvar_dz[k]
            } else {
                0.5 * p[k] * w_up / var * s.dvar_dz[k]
            };
            n[k] = a * p[k] + drift * self.dt + s.sigma[k] * b * xi();
        }
        n
    }

    /// Turns the vertical fluctuation around (a fluid particle reflected
    /// at a wall, as in the well-mixed test; a seed is never reflected).
    pub fn reflect_vertical(&mut self) {
        if let Some(u) = &mut self.u {
            u[2] = -u[2];
        }
    }
}

/// The first `n + 1` fluctuations of flight number `stream`, at `k dt`
/// (homogeneous turbulence: height and fall speed do not matter).
pub fn ou_path(
    t: &Turbulence,
    dir: &Vector3<f64>,
    stream: u64,
    dt: f64,
    n: usize,
) -> Vec<Vector3<f64>> {
    let mut s = OuStream::new(t, dir, stream, dt);
    (0..=n).map(|_| s.next_gust(0.0, 0.0)).collect()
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
    fn the_series_logarithm_is_the_logarithm_to_rounding() {
        let mut c = WindConfig {
            model: WindModel::Log,
            u_star: 0.55,
            ..Default::default()
        };
        for (model, canopy) in [(WindModel::Log, None), (WindModel::Canopy, Some(20.0))] {
            c.model = model;
            c.canopy_height = canopy;
            let w = Wind::from_config(&c);
            let mut worst = 0.0f64;
            let mut series = 0;
            for i in 0..4000 {
                let za = 0.05 + 600.0 * (i as f64 / 4000.0).powi(2);
                let a = w.anchor(za);
                for dz in [-1.3, -0.7, -0.2, -1e-6, 0.0, 1e-9, 0.3, 0.9] {
                    let z = za + dz;
                    let (exact, near) = (w.speed_at(z), w.speed_near(z, a.as_ref()));
                    if let Some(a) = &a {
                        series += usize::from((z - a.z).abs() * a.inv_above <= 1.0 / 128.0);
                    }
                    worst = worst.max((near - exact).abs() / exact.abs().max(1e-300));
                    if exact == 0.0 {
                        assert_eq!(near, 0.0, "z = {z}");
                    }
                }
            }
            // Both are within an ulp or two of the true value.
            assert!(worst < 1e-15, "{model:?}: {worst:e}");
            assert!(
                series > 20_000,
                "{model:?}: the series was taken {series} times"
            );
        }
        // Without an anchor, the profile's own logarithm, bit for bit.
        let w = Wind::from_config(&c);
        assert_eq!(w.speed_near(123.4, None), w.speed_at(123.4));
        assert_eq!(ln_1p_series(0.0), 0.0);
        let x = 1.0 / 128.0;
        assert!((ln_1p_series(x) - x.ln_1p()).abs() < 1e-18);
        assert!((ln_1p_series(-x) - (-x).ln_1p()).abs() < 1e-18);
    }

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
            lsm: None,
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
