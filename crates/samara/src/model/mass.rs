//! Stage 2: exact mass properties (MODEL §4) and their overrides (§4.5, §4.7).
//!
//! The wing is a thin plate over the exact planform (quarter disk plus
//! trapezium minus the nut's half disk); its area moments are closed-form,
//! so no quadrature error enters. Masses are in `rho_s c³`, inertias in
//! `rho_s c⁵`, positions in `c`.

use crate::config::{CgSource, InertiaSource, MassConfig};
use crate::error::{Error, Result};
use crate::model::geometry::Geometry;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde::Serialize;
use std::f64::consts::PI;

pub use crate::plane::PlaneMoments;

impl PlaneMoments {
    /// Quarter disk of radius `r` centred at `(x0, y0)` occupying
    /// `x ≥ x0, y ≥ y0`.
    pub fn quarter_disk(r: f64, x0: f64, y0: f64) -> PlaneMoments {
        let a = PI * r * r / 4.0;
        let su = r.powi(3) / 3.0;
        let suu = PI * r.powi(4) / 16.0;
        let suv = r.powi(4) / 8.0;
        PlaneMoments {
            a,
            sx: x0 * a + su,
            sy: y0 * a + su,
            sxx: x0 * x0 * a + 2.0 * x0 * su + suu,
            syy: y0 * y0 * a + 2.0 * y0 * su + suu,
            sxy: x0 * y0 * a + x0 * su + y0 * su + suv,
        }
    }

    /// The trapezium `0 ≤ y ≤ Y`, `−a ≤ x ≤ a + s y`.
    pub fn trapezium(a: f64, s: f64, big_y: f64) -> PlaneMoments {
        let y = big_y;
        let (y2, y3, y4) = (y * y, y * y * y, y * y * y * y);
        PlaneMoments {
            a: 2.0 * a * y + s * y2 / 2.0,
            sx: 0.5 * (a * s * y2 + s * s * y3 / 3.0),
            sy: a * y2 + s * y3 / 3.0,
            sxx: (2.0 * a.powi(3) * y
                + 1.5 * a * a * s * y2
                + a * s * s * y3
                + s.powi(3) * y4 / 4.0)
                / 3.0,
            syy: 2.0 * a * y3 / 3.0 + s * y4 / 4.0,
            sxy: 0.5 * (2.0 * a * s * y3 / 3.0 + s * s * y4 / 4.0),
        }
    }

    /// Half disk `x² + y² < r²`, `y ≥ 0`.
    pub fn half_disk(r: f64) -> PlaneMoments {
        PlaneMoments {
            a: PI * r * r / 2.0,
            sx: 0.0,
            sy: 2.0 * r.powi(3) / 3.0,
            sxx: PI * r.powi(4) / 8.0,
            syy: PI * r.powi(4) / 8.0,
            sxy: 0.0,
        }
    }

    /// A thin plate of thickness `t` and unit density over this region,
    /// symmetric about `z = 0`: mass, first moment, inertia about the origin.
    pub fn plate(&self, t: f64) -> Part {
        let m = t * self.a;
        // Second-moment matrix J = ∫ r rᵀ dm; the z² term is t³/12 per area.
        let j = Matrix3::new(
            t * self.sxx,
            t * self.sxy,
            0.0,
            t * self.sxy,
            t * self.syy,
            0.0,
            0.0,
            0.0,
            self.a * t.powi(3) / 12.0,
        );
        Part {
            mass: m,
            first: Vector3::new(t * self.sx, t * self.sy, 0.0),
            inertia_o: Matrix3::identity() * j.trace() - j,
        }
    }
}

/// A rigid part: mass, first moment `m r_c` and inertia about the C origin.
#[derive(Debug, Clone, Copy)]
pub struct Part {
    /// Its mass.
    pub mass: f64,
    /// Its first moment `m r_c` in C.
    pub first: Vector3<f64>,
    /// Its inertia about the C origin, in C.
    pub inertia_o: Matrix3<f64>,
}

impl Part {
    /// A solid rod along `y` of diameter `d` and length `l`, centred at
    /// `(x, y, 0)` (MODEL §4.3).
    pub(crate) fn rod(m: f64, x: f64, y: f64, d: f64, l: f64) -> Part {
        let (d2, l2) = (d * d, l * l);
        let i_perp = m * (3.0 * d2 + 4.0 * l2) / 48.0;
        Part::from_central(
            m,
            Vector3::new(x, y, 0.0),
            Matrix3::from_diagonal(&Vector3::new(i_perp, m * d2 / 8.0, i_perp)),
        )
    }

    /// A solid ellipsoid of mass `m` at the C origin with semi-axes
    /// `[a, b, c]` along `x, y, z` (the nut, MODEL §4.3 and §13.3).
    pub(crate) fn ellipsoid(m: f64, [a, b, c]: [f64; 3]) -> Part {
        Part::from_central(
            m,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(
                m * (b * b + c * c) / 5.0,
                m * (a * a + c * c) / 5.0,
                m * (a * a + b * b) / 5.0,
            )),
        )
    }

    /// The same part turned by `r` about the C origin.
    pub(crate) fn turned(&self, r: &Matrix3<f64>) -> Part {
        Part {
            mass: self.mass,
            first: r * self.first,
            inertia_o: r * self.inertia_o * r.transpose(),
        }
    }

    /// The parts together: total mass, CG, inertia about the C origin and
    /// about G.
    pub(crate) fn assemble(parts: &[Part]) -> (f64, Vector3<f64>, Matrix3<f64>, Matrix3<f64>) {
        let m_total: f64 = parts.iter().map(|p| p.mass).sum();
        let first: Vector3<f64> = parts.iter().map(|p| p.first).sum();
        let inertia_c: Matrix3<f64> = parts.iter().map(|p| p.inertia_o).sum();
        let cg = first / m_total;
        (
            m_total,
            cg,
            inertia_c,
            inertia_c - parallel_axis(m_total, &cg),
        )
    }

    /// A part with a known central inertia, moved to the origin.
    pub(crate) fn from_central(mass: f64, centroid: Vector3<f64>, central: Matrix3<f64>) -> Part {
        Part {
            mass,
            first: mass * centroid,
            inertia_o: central + parallel_axis(mass, &centroid),
        }
    }
}

impl std::ops::Add for Part {
    type Output = Part;
    fn add(self, o: Part) -> Part {
        Part {
            mass: self.mass + o.mass,
            first: self.first + o.first,
            inertia_o: self.inertia_o + o.inertia_o,
        }
    }
}

impl std::ops::Sub for Part {
    type Output = Part;
    fn sub(self, o: Part) -> Part {
        Part {
            mass: self.mass - o.mass,
            first: self.first - o.first,
            inertia_o: self.inertia_o - o.inertia_o,
        }
    }
}

/// `m (|d|² U − d dᵀ)`: the parallel-axis term for a shift `d`.
pub fn parallel_axis(m: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    m * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
}

/// Principal moments, axes and angle (MODEL §4.4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Principal {
    /// Chordwise principal moment [rho_s c⁵].
    #[serde(rename = "I_px")]
    pub i_px: f64,
    /// Spanwise principal moment [rho_s c⁵].
    #[serde(rename = "I_py")]
    pub i_py: f64,
    /// Normal principal moment [rho_s c⁵].
    #[serde(rename = "I_pz")]
    pub i_pz: f64,
    /// Principal axes as columns (chordwise, spanwise, normal), in B axes,
    /// right-handed, spanwise axis with positive `y`.
    #[serde(skip)]
    pub axes: Matrix3<f64>,
    /// Rotation about `+z` taking `y_C` onto the spanwise principal axis
    /// [deg], positive towards the leading edge.
    pub gamma_deg: f64,
}

impl Principal {
    /// Diagonalises a symmetric tensor and labels the axes: the normal axis
    /// is the eigenvector closest to `z`, the spanwise one the remaining
    /// eigenvector closest to `y` (for a seed this is also the smallest
    /// moment; labelling by direction keeps sweeps continuous).
    pub fn of(tensor: &Matrix3<f64>) -> Principal {
        let eig = SymmetricEigen::new(*tensor);
        let mut idx = [0usize, 1, 2];
        let vz = (0..3)
            .max_by(|&a, &b| {
                eig.eigenvectors[(2, a)]
                    .abs()
                    .total_cmp(&eig.eigenvectors[(2, b)].abs())
            })
            .unwrap_or(2);
        let rest: Vec<usize> = (0..3).filter(|&k| k != vz).collect();
        let (vy, vx) =
            if eig.eigenvectors[(1, rest[0])].abs() >= eig.eigenvectors[(1, rest[1])].abs() {
                (rest[0], rest[1])
            } else {
                (rest[1], rest[0])
            };
        idx[0] = vx;
        idx[1] = vy;
        idx[2] = vz;
        let mut ey: Vector3<f64> = eig.eigenvectors.column(vy).into();
        if ey.y < 0.0 {
            ey = -ey;
        }
        let mut ez: Vector3<f64> = eig.eigenvectors.column(vz).into();
        if ez.z < 0.0 {
            ez = -ez;
        }
        let ex = ey.cross(&ez);
        let gamma = (-ey.x).atan2(ey.y);
        Principal {
            i_px: eig.eigenvalues[idx[0]],
            i_py: eig.eigenvalues[idx[1]],
            i_pz: eig.eigenvalues[idx[2]],
            axes: Matrix3::from_columns(&[ex, ey, ez]),
            gamma_deg: gamma.to_degrees(),
        }
    }

    /// The tensor in B axes of planar-symmetric principal moments rotated
    /// by `gamma` about `z`.
    pub fn tensor_from(i_px: f64, i_py: f64, i_pz: f64, gamma_deg: f64) -> Matrix3<f64> {
        let g = gamma_deg.to_radians();
        let (s, c) = g.sin_cos();
        let ex = Vector3::new(c, s, 0.0);
        let ey = Vector3::new(-s, c, 0.0);
        i_px * ex * ex.transpose()
            + i_py * ey * ey.transpose()
            + i_pz * Vector3::z() * Vector3::z().transpose()
    }
}

/// Where a mass property came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Source {
    /// Computed from the geometry.
    Geometry,
    /// Imposed by the user or a preset.
    Override,
}

/// The seed's mass properties.
#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    /// Quarter-circle wing mass `m_w1` [rho_s c³].
    pub m_wing_quarter: f64,
    /// Trapezium-minus-half-disk wing mass `m_w2` [rho_s c³].
    pub m_wing_trapezium: f64,
    /// Nut mass [rho_s c³].
    pub m_nut: f64,
    /// Rod mass [rho_s c³].
    pub m_rod: f64,
    /// Total mass `m_s` [rho_s c³] (overridable).
    pub m_total: f64,
    /// Volume `V_s` for buoyancy [c³].
    pub volume: f64,
    /// Centre of gravity in the C frame [c].
    pub cg_c: Vector3<f64>,
    /// Inertia tensor about G in B axes [rho_s c⁵].
    pub inertia_b: Matrix3<f64>,
    /// Inertia tensor about the nut centre in C axes [rho_s c⁵].
    pub inertia_c: Matrix3<f64>,
    /// Principal moments, axes and `gamma` of `inertia_b`.
    pub principal: Principal,
    /// Origin of the inertia.
    pub inertia_source: Source,
    /// Origin of the CG.
    pub cg_source: Source,
    /// Rod density over seed density actually used (after §4.7 tuning).
    pub rod_density_ratio: f64,
    /// Nut density over seed density actually used (after §4.7 tuning).
    pub nut_density_ratio: f64,
}

impl MassProperties {
    /// Exact mass properties of a geometry (MODEL §4.1–4.4).
    pub fn exact(geo: &Geometry) -> MassProperties {
        let t = geo.t_w;
        let quarter = PlaneMoments::quarter_disk(1.0, geo.x_le(), geo.y_star);
        let trap_wing = PlaneMoments::trapezium(geo.r_n, geo.h / geo.y_star, geo.y_star)
            - PlaneMoments::half_disk(geo.r_n);
        let w1 = quarter.plate(t);
        let w2 = trap_wing.plate(t);

        let m_nut = geo.nut_density_ratio * geo.volume_nut();
        let nut = Part::ellipsoid(m_nut, [geo.r_n, geo.r_n, geo.h_n]);
        let mut parts = vec![w1, w2, nut];
        let mut m_rod = 0.0;
        let mut rod_density = 0.0;
        if let Some(rod) = geo.rod {
            m_rod = rod.density_ratio * rod.volume();
            rod_density = rod.density_ratio;
            parts.push(Part::rod(m_rod, rod.x, rod.y, rod.diameter, rod.length));
        }
        let (m_total, cg, inertia_c, inertia_b) = Part::assemble(&parts);
        MassProperties {
            m_wing_quarter: w1.mass,
            m_wing_trapezium: w2.mass,
            m_nut,
            m_rod,
            m_total,
            volume: geo.volume(),
            cg_c: cg,
            inertia_b,
            inertia_c,
            principal: Principal::of(&inertia_b),
            inertia_source: Source::Geometry,
            cg_source: Source::Geometry,
            rod_density_ratio: rod_density,
            nut_density_ratio: geo.nut_density_ratio,
        }
    }

    /// Wing mass `m_w1 + m_w2`.
    pub fn m_wing(&self) -> f64 {
        self.m_wing_quarter + self.m_wing_trapezium
    }

    /// Replaces computed properties by the configured overrides (MODEL §4.5).
    pub fn with_overrides(mut self, cfg: &MassConfig) -> Result<MassProperties> {
        // Every value set must be in its range, whether or not `inertia`
        // selects it: a bad value the case ignores is still a mistake.
        let p = &cfg.principal;
        for (k, v) in [("I_px", p.i_px), ("I_py", p.i_py), ("I_pz", p.i_pz)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(
                    format!("mass.principal.{k}"),
                    v,
                    "must be a finite number > 0",
                ));
            }
        }
        if !p.gamma_deg.is_finite() {
            return Err(Error::invalid(
                "mass.principal.gamma_deg",
                p.gamma_deg,
                "must be a finite number",
            ));
        }
        match cfg.inertia {
            InertiaSource::Geometry => {}
            InertiaSource::Principal => {
                check_triangle("mass.principal", [p.i_px, p.i_py, p.i_pz])?;
                self.inertia_b = Principal::tensor_from(p.i_px, p.i_py, p.i_pz, p.gamma_deg);
                self.inertia_source = Source::Override;
            }
            InertiaSource::Tensor => {
                let t = &cfg.tensor;
                for (k, v) in [
                    ("xx", t.xx),
                    ("yy", t.yy),
                    ("zz", t.zz),
                    ("xy", t.xy),
                    ("xz", t.xz),
                    ("yz", t.yz),
                ] {
                    if !v.is_finite() {
                        return Err(Error::invalid(
                            format!("mass.tensor.{k}"),
                            v,
                            "must be a finite number",
                        ));
                    }
                }
                let m = Matrix3::new(t.xx, t.xy, t.xz, t.xy, t.yy, t.yz, t.xz, t.yz, t.zz);
                let ev = SymmetricEigen::new(m).eigenvalues;
                if ev.iter().any(|&e| e <= 0.0) {
                    return Err(Error::invalid(
                        "mass.tensor",
                        format!("[{}, {}, {}]", ev[0], ev[1], ev[2]),
                        "must be positive definite (the principal moments listed must all be > 0)",
                    ));
                }
                check_triangle("mass.tensor", [ev[0], ev[1], ev[2]])?;
                self.inertia_b = m;
                self.inertia_source = Source::Override;
            }
        }
        if cfg.cg == CgSource::Fixed {
            for (k, v) in [("cg_x", cfg.cg_x), ("cg_y", cfg.cg_y)] {
                if !v.is_finite() {
                    return Err(Error::invalid(
                        format!("mass.{k}"),
                        v,
                        "must be a finite number",
                    ));
                }
            }
            self.cg_c = Vector3::new(cfg.cg_x, cfg.cg_y, 0.0);
            self.cg_source = Source::Override;
        }
        if let Some(m) = cfg.total {
            if !(m.is_finite() && m > 0.0) {
                return Err(Error::invalid(
                    "mass.total",
                    m,
                    "must be a finite number > 0",
                ));
            }
            self.m_total = m;
        }
        if self.inertia_source == Source::Override || self.cg_source == Source::Override {
            self.inertia_c = self.inertia_b + parallel_axis(self.m_total, &self.cg_c);
        }
        self.principal = Principal::of(&self.inertia_b);
        Ok(self)
    }

    /// `"override"` when anything was imposed, else `"geometry"`.
    pub fn source(&self) -> Source {
        if self.inertia_source == Source::Override || self.cg_source == Source::Override {
            Source::Override
        } else {
            Source::Geometry
        }
    }
}

/// The JSON shape of `samara inertia --json` (and of `mass` in run summaries).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MassReport {
    /// Part and total masses [rho_s c³].
    pub mass: MassBreakdown,
    /// Volume for buoyancy [c³].
    pub volume: f64,
    /// Centre of gravity in the C frame [c].
    pub cg: [f64; 3],
    /// Inertia about G.
    pub inertia: InertiaReport,
    /// `"geometry"` or `"override"` (anything imposed).
    pub source: Source,
    /// Origin of the inertia.
    pub inertia_source: Source,
    /// Origin of the CG.
    pub cg_source: Source,
    /// Rod and nut densities over seed density actually used.
    pub density_ratios: DensityRatios,
    /// Norberg ratio `(x_G + r_n)/c`: CG position behind the leading edge.
    pub norberg_ratio: f64,
}

/// Part masses [rho_s c³].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MassBreakdown {
    /// `m_s`.
    pub total: f64,
    /// `m_w1 + m_w2`.
    pub wing: f64,
    /// `m_w1` (quarter circle).
    pub wing_quarter: f64,
    /// `m_w2` (trapezium minus half disk).
    pub wing_trapezium: f64,
    /// `m_n`.
    pub nut: f64,
    /// `m_LER`.
    pub rod: f64,
}

/// Inertia about G [rho_s c⁵].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InertiaReport {
    /// Tensor elements about G in B axes (`xy` = −∫xy dm), row-major.
    pub tensor: [[f64; 3]; 3],
    /// Tensor elements about the nut centre in C axes.
    pub tensor_c: [[f64; 3]; 3],
    /// Principal moments.
    pub principal: Principal,
    /// Principal angle [deg].
    pub gamma_deg: f64,
    /// Principal axes (chordwise, spanwise, normal) as rows, in B.
    pub principal_axes: [[f64; 3]; 3],
}

/// Density ratios over the seed density.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DensityRatios {
    /// `rho_LER/rho_s`.
    pub rod: f64,
    /// `rho_nut/rho_s`.
    pub nut: f64,
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
    ]
}

impl MassProperties {
    /// The report, given the nut radius for the Norberg ratio.
    pub fn report(&self, r_n: f64) -> MassReport {
        MassReport {
            mass: MassBreakdown {
                total: self.m_total,
                wing: self.m_wing(),
                wing_quarter: self.m_wing_quarter,
                wing_trapezium: self.m_wing_trapezium,
                nut: self.m_nut,
                rod: self.m_rod,
            },
            volume: self.volume,
            cg: [self.cg_c.x, self.cg_c.y, self.cg_c.z],
            inertia: InertiaReport {
                tensor: rows(&self.inertia_b),
                tensor_c: rows(&self.inertia_c),
                principal: self.principal,
                gamma_deg: self.principal.gamma_deg,
                principal_axes: rows(&self.principal.axes.transpose()),
            },
            source: self.source(),
            inertia_source: self.inertia_source,
            cg_source: self.cg_source,
            density_ratios: DensityRatios {
                rod: self.rod_density_ratio,
                nut: self.nut_density_ratio,
            },
            norberg_ratio: self.cg_c.x + r_n,
        }
    }
}

fn check_triangle(key: &str, m: [f64; 3]) -> Result<()> {
    let tol = 1e-12 * (m[0] + m[1] + m[2]);
    for i in 0..3 {
        let (a, b) = (m[(i + 1) % 3], m[(i + 2) % 3]);
        if m[i] > a + b + tol {
            return Err(Error::invalid(
                key,
                format!("[{}, {}, {}]", m[0], m[1], m[2]),
                "principal moments must satisfy the triangle inequality (each at most the sum of the other two)",
            ));
        }
    }
    Ok(())
}

/// MODEL §4.7: tunes the rod and nut densities so that the rod carries the
/// fraction `f` of the total mass while the total mass and every volume stay
/// those of `geo`.
pub fn with_rod_mass_fraction(geo: &Geometry, f: f64) -> Result<Geometry> {
    const KEY: &str = "geometry.rod.mass_fraction";
    if !f.is_finite() || f < 0.0 {
        return Err(Error::invalid(KEY, f, "must be a finite number >= 0"));
    }
    let rod = geo
        .rod
        .ok_or_else(|| Error::invalid(KEY, f, "needs a rod (geometry.rod.enabled = true)"))?;
    let base = MassProperties::exact(geo);
    let m_rod = f * base.m_total;
    let m_nut = base.m_total - base.m_wing() - m_rod;
    if m_nut <= 0.0 {
        let f_max = (base.m_total - base.m_wing()) / base.m_total;
        return Err(Error::invalid(
            KEY,
            f,
            format!("leaves no mass for the nut (m_nut = {m_nut:.6} <= 0); must be < {f_max:.6}"),
        ));
    }
    let mut out = geo.clone();
    out.nut_density_ratio = m_nut / geo.volume_nut();
    out.rod = Some(crate::model::geometry::Rod {
        density_ratio: m_rod / rod.volume(),
        ..rod
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::GeometryConfig;
    use approx::assert_relative_eq;

    #[test]
    fn trapezium_moments_match_a_grid() {
        // Independent midpoint sum over a fine grid.
        let (a, s, yy) = (0.3, 0.4 / 1.17, 1.17);
        let exact = PlaneMoments::trapezium(a, s, yy);
        let n = 2000;
        let mut sum = PlaneMoments::default();
        for i in 0..n {
            let y = (i as f64 + 0.5) * yy / n as f64;
            let (x0, x1) = (-a, a + s * y);
            for j in 0..n {
                let x = x0 + (j as f64 + 0.5) * (x1 - x0) / n as f64;
                let da = (yy / n as f64) * (x1 - x0) / n as f64;
                sum.a += da;
                sum.sx += x * da;
                sum.sy += y * da;
                sum.sxx += x * x * da;
                sum.syy += y * y * da;
                sum.sxy += x * y * da;
            }
        }
        for (e, g) in [
            (exact.a, sum.a),
            (exact.sx, sum.sx),
            (exact.sy, sum.sy),
            (exact.sxx, sum.sxx),
            (exact.syy, sum.syy),
            (exact.sxy, sum.sxy),
        ] {
            assert_relative_eq!(e, g, max_relative = 1e-5);
        }
    }

    #[test]
    fn principal_round_trip() {
        let t = Principal::tensor_from(0.0201, 0.0017, 0.0215, 9.5797);
        let p = Principal::of(&t);
        assert_relative_eq!(p.i_px, 0.0201, epsilon = 1e-14);
        assert_relative_eq!(p.i_py, 0.0017, epsilon = 1e-14);
        assert_relative_eq!(p.i_pz, 0.0215, epsilon = 1e-14);
        assert_relative_eq!(p.gamma_deg, 9.5797, epsilon = 1e-10);
        // MODEL §4.6: the same in B axes.
        assert_relative_eq!(t[(0, 0)], 0.0195904, epsilon = 1e-7);
        assert_relative_eq!(t[(1, 1)], 0.0022096, epsilon = 1e-7);
        assert_relative_eq!(t[(0, 1)], 0.0030194, epsilon = 1e-7);
    }

    #[test]
    fn mass_fraction_at_nominal_is_identity() {
        let geo = Geometry::new(&GeometryConfig::default()).unwrap();
        let mp = MassProperties::exact(&geo);
        let f = mp.m_rod / mp.m_total;
        let tuned = MassProperties::exact(&with_rod_mass_fraction(&geo, f).unwrap());
        assert_relative_eq!(tuned.m_total, mp.m_total, max_relative = 1e-14);
        assert_relative_eq!(tuned.cg_c, mp.cg_c, epsilon = 1e-14);
        assert!(with_rod_mass_fraction(&geo, 0.95).is_err());
    }
}
