//! Stage 3: blade-element aerodynamics on span strips (MODEL §5).
//!
//! The strips are laid out once per seed; a load evaluation is one pass over
//! flat arrays with no allocation. All vectors are in the body frame B
//! (origin at G, axes parallel to C).

use crate::config::AeroConfig;
use crate::error::{Error, Result};
use crate::model::geometry::Geometry;
use crate::model::polar::{Polar, PolarEval};
use nalgebra::Vector3;

/// Largest strip count accepted.
pub use crate::config::MAX_STRIPS;

use crate::model::polar::LANES;

/// The span strips of one seed, stored as parallel arrays.
#[derive(Debug, Clone, PartialEq)]
pub struct Strips {
    /// Number of strips `N`.
    pub n: usize,
    /// Strip width `Δy = b/N` [c].
    pub dy: f64,
    /// Strip mid-span station `y_j` in C [c].
    pub y_c: Vec<f64>,
    /// Local chord `c_j` [c].
    pub chord: Vec<f64>,
    /// Quarter-chord point relative to G, x component in B [c].
    pub rx: Vec<f64>,
    /// Quarter-chord point relative to G, y component in B [c].
    pub ry: Vec<f64>,
    /// `½ c_j Δy`: force per `|W| × (coefficient-weighted wind)`; the
    /// arrays `rx, ry, kf, km` are padded to a multiple of the lane count
    /// with zero-chord strips that carry no load.
    kf: Vec<f64>,
    /// `½ c_j² Δy`: pitching moment per `|W|² C_m`.
    km: Vec<f64>,
}

impl Strips {
    /// Lays out `n` equal strips over `0 ≤ y ≤ b` with quarter-chord points
    /// relative to the CG `cg_c` (C frame; its z component is 0 for this
    /// planar-symmetric seed).
    pub fn new(geo: &Geometry, cg_c: &Vector3<f64>, n: usize) -> Result<Strips> {
        if n == 0 || n > MAX_STRIPS {
            return Err(Error::invalid(
                "aero.strips",
                n,
                format!("must be in 1..={MAX_STRIPS}"),
            ));
        }
        let dy = geo.b / n as f64;
        let mut s = Strips {
            n,
            dy,
            y_c: Vec::with_capacity(n),
            chord: Vec::with_capacity(n),
            rx: Vec::with_capacity(n),
            ry: Vec::with_capacity(n),
            kf: Vec::with_capacity(n),
            km: Vec::with_capacity(n),
        };
        for j in 0..n {
            let y = (j as f64 + 0.5) * dy;
            let c = geo.chord(y);
            s.y_c.push(y);
            s.chord.push(c);
            s.rx.push(geo.x_le() + 0.25 * c - cg_c.x);
            s.ry.push(y - cg_c.y);
            s.kf.push(0.5 * c * dy);
            s.km.push(0.5 * c * c * dy);
        }
        while !s.kf.len().is_multiple_of(LANES) {
            s.rx.push(0.0);
            s.ry.push(0.0);
            s.kf.push(0.0);
            s.km.push(0.0);
        }
        Ok(s)
    }

    /// Quarter-chord point of strip `j` relative to G in B [c].
    pub fn r(&self, j: usize) -> Vector3<f64> {
        Vector3::new(self.rx[j], self.ry[j], 0.0)
    }
}

/// Total aerodynamic force and moment about G, in B
/// (force in `rho_f g c³`, moment in `rho_f g c⁴`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Force in B.
    pub force: Vector3<f64>,
    /// Moment about G in B.
    pub moment: Vector3<f64>,
}

/// What one strip sees and carries.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StripDetail {
    /// Mid-span station in C [c].
    pub y_c: f64,
    /// Local chord [c].
    pub chord: f64,
    /// Angle of attack [rad] in (−π, π] (0 when the strip sees no wind).
    pub alpha: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Pitching-moment coefficient.
    pub cm: f64,
    /// Dynamic pressure `½ |W|²`.
    pub q: f64,
    /// Strip force in B.
    pub force: Vector3<f64>,
    /// Strip pitching moment about its quarter chord (along `y_B`).
    pub pitch_moment: f64,
}

/// The aerodynamic model of a seed: strips and polar.
#[derive(Debug, Clone, PartialEq)]
pub struct Aero {
    /// The strips.
    pub strips: Strips,
    /// The polar.
    pub polar: Polar,
    /// False: no aerodynamic loads (vacuum), for physics checks.
    pub enabled: bool,
}

impl Aero {
    /// Builds strips and polar from the configuration.
    pub fn new(geo: &Geometry, cg_c: &Vector3<f64>, cfg: &AeroConfig) -> Result<Aero> {
        Ok(Aero {
            strips: Strips::new(geo, cg_c, cfg.strips)?,
            polar: Polar::from_config(cfg)?,
            enabled: cfg.enabled,
        })
    }

    /// Total loads for the CG velocity `u_b` and angular velocity `omega_b`,
    /// both in B.
    #[inline]
    pub fn loads(&self, u_b: &Vector3<f64>, omega_b: &Vector3<f64>) -> Loads {
        if !self.enabled {
            return Loads::default();
        }
        match &self.polar {
            Polar::Dickinson1999(p) => accumulate_lanes(&self.strips, p, u_b, omega_b),
            Polar::Sinusoidal(p) => accumulate_lanes(&self.strips, p, u_b, omega_b),
            Polar::Table(p) => accumulate_lanes(&self.strips, p, u_b, omega_b),
        }
    }

    /// Total loads plus what every strip sees; `out` is cleared and filled.
    pub fn loads_detailed(
        &self,
        u_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        out: &mut Vec<StripDetail>,
    ) -> Loads {
        out.clear();
        if !self.enabled {
            out.extend((0..self.strips.n).map(|j| StripDetail {
                y_c: self.strips.y_c[j],
                chord: self.strips.chord[j],
                ..Default::default()
            }));
            return Loads::default();
        }
        match &self.polar {
            Polar::Dickinson1999(p) => accumulate(&self.strips, p, u_b, omega_b, Some(out)),
            Polar::Sinusoidal(p) => accumulate(&self.strips, p, u_b, omega_b, Some(out)),
            Polar::Table(p) => accumulate(&self.strips, p, u_b, omega_b, Some(out)),
        }
    }
}

/// The hot strip loop, monomorphised per polar: the same sums as
/// [`accumulate`], taken over groups of independent lanes. A strip with no
/// wind is evaluated at a harmless dummy wind and carries no load because
/// its force and moment scale with `|W|`.
#[inline(always)]
fn accumulate_lanes<P: PolarEval>(
    s: &Strips,
    polar: &P,
    u: &Vector3<f64>,
    w: &Vector3<f64>,
) -> Loads {
    let (ux, uz) = (u.x, u.z);
    let (wx, wy, wz) = (w.x, w.y, w.z);
    let mut acc = [[0.0f64; LANES]; 5];
    for (((rx, ry), kf), km) in
        s.rx.chunks_exact(LANES)
            .zip(s.ry.chunks_exact(LANES))
            .zip(s.kf.chunks_exact(LANES))
            .zip(s.km.chunks_exact(LANES))
    {
        let mut wind_x = [0.0; LANES];
        let mut wind_z = [0.0; LANES];
        let mut w2 = [0.0; LANES];
        for l in 0..LANES {
            wind_x[l] = -(ux - wz * ry[l]);
            wind_z[l] = -(uz + wx * ry[l] - wy * rx[l]);
            w2[l] = wind_x[l] * wind_x[l] + wind_z[l] * wind_z[l];
        }
        let (mut ex, mut ez, mut e2) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for l in 0..LANES {
            let calm = w2[l] == 0.0;
            ex[l] = if calm { 1.0 } else { wind_x[l] };
            ez[l] = if calm { 0.0 } else { wind_z[l] };
            e2[l] = if calm { 1.0 } else { w2[l] };
        }
        let mut coef = [[0.0; LANES]; 3];
        polar.eval_lanes(&ex, &ez, &e2, &mut coef);
        for l in 0..LANES {
            let (cl, cd, cm) = (coef[0][l], coef[1][l], coef[2][l]);
            let k = kf[l] * w2[l].sqrt();
            let fx = k * (cd * wind_x[l] - cl * wind_z[l]);
            let fz = k * (cl * wind_x[l] + cd * wind_z[l]);
            acc[0][l] += fx;
            acc[1][l] += fz;
            acc[2][l] += ry[l] * fz;
            acc[3][l] += km[l] * w2[l] * cm - rx[l] * fz;
            acc[4][l] -= ry[l] * fx;
        }
    }
    let sum = |a: &[f64; LANES]| a.iter().sum::<f64>();
    Loads {
        force: Vector3::new(sum(&acc[0]), 0.0, sum(&acc[1])),
        moment: Vector3::new(sum(&acc[2]), sum(&acc[3]), sum(&acc[4])),
    }
}

/// The reference strip loop (one strip at a time, with per-strip detail),
/// monomorphised per polar. With `r_j = (rx, ry, 0)`:
/// `v = u + ω × r`, spanwise part dropped; `W = −v`;
/// `f = ½ c Δy |W| [C_L (−W_z, 0, W_x) + C_D (W_x, 0, W_z)]`;
/// `r × f = (ry f_z, −rx f_z, −ry f_x)`; `m = ½ |W|² c² Δy C_m ŷ`.
#[inline(always)]
fn accumulate<P: PolarEval>(
    s: &Strips,
    polar: &P,
    u: &Vector3<f64>,
    w: &Vector3<f64>,
    mut detail: Option<&mut Vec<StripDetail>>,
) -> Loads {
    let (ux, uz) = (u.x, u.z);
    let (wx, wy, wz) = (w.x, w.y, w.z);
    let (mut fx_t, mut fz_t, mut mx_t, mut my_t, mut mz_t) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for j in 0..s.n {
        let (rx, ry) = (s.rx[j], s.ry[j]);
        let wind_x = -(ux - wz * ry);
        let wind_z = -(uz + wx * ry - wy * rx);
        let w2 = wind_x * wind_x + wind_z * wind_z;
        if w2 == 0.0 {
            if let Some(d) = detail.as_deref_mut() {
                d.push(StripDetail {
                    y_c: s.y_c[j],
                    chord: s.chord[j],
                    ..Default::default()
                });
            }
            continue;
        }
        let wmag = w2.sqrt();
        let [cl, cd, cm] = polar.eval(wind_x, wind_z, w2);
        let k = s.kf[j] * wmag;
        let fx = k * (cd * wind_x - cl * wind_z);
        let fz = k * (cl * wind_x + cd * wind_z);
        let my = s.km[j] * w2 * cm;
        fx_t += fx;
        fz_t += fz;
        mx_t += ry * fz;
        my_t += my - rx * fz;
        mz_t -= ry * fx;
        if let Some(d) = detail.as_deref_mut() {
            d.push(StripDetail {
                y_c: s.y_c[j],
                chord: s.chord[j],
                alpha: wind_z.atan2(wind_x),
                cl,
                cd,
                cm,
                q: 0.5 * w2,
                force: Vector3::new(fx, 0.0, fz),
                pitch_moment: my,
            });
        }
    }
    Loads {
        force: Vector3::new(fx_t, 0.0, fz_t),
        moment: Vector3::new(mx_t, my_t, mz_t),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{GeometryConfig, PolarKind};

    #[test]
    fn zero_wind_carries_no_load_and_no_nan() {
        let geo = Geometry::new(&GeometryConfig::default()).unwrap();
        let aero = Aero::new(
            &geo,
            &Vector3::new(-0.0186, 0.19, 0.0),
            &AeroConfig::default(),
        )
        .unwrap();
        let l = aero.loads(&Vector3::zeros(), &Vector3::zeros());
        assert_eq!(l, Loads::default());
        let mut d = Vec::new();
        let l = aero.loads_detailed(&Vector3::zeros(), &Vector3::zeros(), &mut d);
        assert_eq!(l, Loads::default());
        assert_eq!(d.len(), 100);
        assert!(d.iter().all(|s| s.alpha == 0.0 && s.q == 0.0));
    }

    #[test]
    fn spin_without_descent_has_no_lift_and_resists() {
        let geo = Geometry::new(&GeometryConfig::default()).unwrap();
        let cfg = AeroConfig {
            polar: PolarKind::Sinusoidal,
            ..Default::default()
        };
        let aero = Aero::new(&geo, &Vector3::new(-0.0186, 0.19, 0.0), &cfg).unwrap();
        let mut d = Vec::new();
        let l = aero.loads_detailed(&Vector3::zeros(), &Vector3::new(0.0, 0.0, 2.0), &mut d);
        assert!(d.iter().all(|s| s.cl.abs() < 1e-12));
        assert!(l.moment.z < 0.0);
        assert!(l.force.z.abs() < 1e-12);
    }

    #[test]
    fn strip_count_is_validated() {
        let geo = Geometry::new(&GeometryConfig::default()).unwrap();
        let e = Strips::new(&geo, &Vector3::zeros(), 0).unwrap_err();
        assert!(e.to_string().starts_with("aero.strips = 0"));
    }
}
