//! Stage 1: the parametric seed (MODEL §3), validated.
//!
//! Everything is in the nut frame `C`: origin at the nut centre, `x` from the
//! leading edge to the trailing edge, `y` from root to tip, lengths in `c`.

use crate::config::GeometryConfig;
use crate::error::{Error, Result};
use crate::model::planform::{Parametric, Planform};
use crate::model::specimen::Specimen;
use std::f64::consts::PI;
use std::sync::Arc;

/// Fraction of the span at which the rod centroid sits nominally (MODEL §3.1).
pub const ROD_NOMINAL_Y_FRACTION: f64 = 0.4;

/// The leading-edge rod, placed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rod {
    /// Diameter `D_LER` [c].
    pub diameter: f64,
    /// Length `L_LER` [c].
    pub length: f64,
    /// Centroid `x` in C [c].
    pub x: f64,
    /// Centroid `y` in C [c].
    pub y: f64,
    /// Density over seed density.
    pub density_ratio: f64,
}

impl Rod {
    /// Spanwise ends `(y_root, y_tip)` in C [c].
    pub fn ends(&self) -> (f64, f64) {
        (self.y - 0.5 * self.length, self.y + 0.5 * self.length)
    }

    /// Solid volume [c³].
    pub fn volume(&self) -> f64 {
        PI * self.diameter * self.diameter / 4.0 * self.length
    }
}

/// The validated seed geometry with its derived planform quantities.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// Nut semi-major axis `r_n` [c].
    pub r_n: f64,
    /// Nut semi-minor axis `h_n` (along z) [c].
    pub h_n: f64,
    /// Spanwise position of the maximum chord over span, `R`.
    pub big_r: f64,
    /// Wing thickness `t_w` [c].
    pub t_w: f64,
    /// Span `b = c/(1 − R)` [c].
    pub b: f64,
    /// Spanwise position of the maximum chord `y* = R b` [c].
    pub y_star: f64,
    /// Trailing-edge growth `h = c − 2 r_n` over the trapezium [c].
    pub h: f64,
    /// Nut density over seed density.
    pub nut_density_ratio: f64,
    /// The rod, if the seed has one (a measured seed's vein).
    pub rod: Option<Rod>,
    /// Which planform this is: the parametric one above, or a measured
    /// seed's outline (MODEL §13), whose nut, span and vein the fields
    /// above then hold; any kind behind [`Planform`] (`planform.rs`).
    pub planform: Arc<dyn Planform>,
    /// How many copies of this wing the seed has and where each sits
    /// (MODEL §14); one flat wing unless `[rotor]` says otherwise.
    pub rotor: crate::model::rotor::Rotor,
}

impl PartialEq for Geometry {
    /// Field by field (the planform by its kind and data); every field is
    /// named, so a new one cannot be forgotten here.
    fn eq(&self, o: &Geometry) -> bool {
        let Geometry {
            r_n,
            h_n,
            big_r,
            t_w,
            b,
            y_star,
            h,
            nut_density_ratio,
            rod,
            planform,
            rotor,
        } = self;
        (
            *r_n,
            *h_n,
            *big_r,
            *t_w,
            *b,
            *y_star,
            *h,
            *nut_density_ratio,
        ) == (
            o.r_n,
            o.h_n,
            o.big_r,
            o.t_w,
            o.b,
            o.y_star,
            o.h,
            o.nut_density_ratio,
        ) && *rod == o.rod
            && (**planform).same((*o.planform).as_any())
            && *rotor == o.rotor
    }
}

fn check_finite(key: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(key, v, "must be a finite number"))
    }
}

fn check_positive(key: &str, v: f64) -> Result<()> {
    check_finite(key, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(key, v, "must be > 0"))
    }
}

impl Geometry {
    /// Builds and validates the geometry (MODEL §3.2 rules).
    pub fn new(cfg: &GeometryConfig) -> Result<Geometry> {
        check_positive("geometry.nut_radius", cfg.nut_radius)?;
        check_finite("geometry.nut_oblateness", cfg.nut_oblateness)?;
        if !(cfg.nut_oblateness > 0.0 && cfg.nut_oblateness <= 1.0) {
            return Err(Error::invalid(
                "geometry.nut_oblateness",
                cfg.nut_oblateness,
                "must be in (0, 1]",
            ));
        }
        check_finite("geometry.max_chord_position", cfg.max_chord_position)?;
        if !(cfg.max_chord_position > 0.0 && cfg.max_chord_position < 1.0) {
            return Err(Error::invalid(
                "geometry.max_chord_position",
                cfg.max_chord_position,
                "must be in (0, 1)",
            ));
        }
        check_positive("geometry.wing_thickness", cfg.wing_thickness)?;
        check_positive("geometry.nut_density_ratio", cfg.nut_density_ratio)?;
        let r_n = cfg.nut_radius;
        if r_n >= 0.5 {
            return Err(Error::invalid(
                "geometry.nut_radius",
                r_n,
                "must be < 0.5 (the root chord 2 r_n must be shorter than the maximum chord c = 1)",
            ));
        }
        let big_r = cfg.max_chord_position;
        let b = 1.0 / (1.0 - big_r);
        let y_star = big_r * b;
        if r_n > y_star {
            return Err(Error::invalid(
                "geometry.nut_radius",
                r_n,
                format!(
                    "must not exceed y* = R b = {y_star:.6} (the nut's half disk must lie inside the trapezium)"
                ),
            ));
        }
        if cfg.wing_thickness >= 2.0 * r_n * cfg.nut_oblateness {
            return Err(Error::invalid(
                "geometry.wing_thickness",
                cfg.wing_thickness,
                "must be thinner than the nut (2 h_n)",
            ));
        }
        let mut geo = Geometry {
            r_n,
            h_n: cfg.nut_oblateness * r_n,
            big_r,
            t_w: cfg.wing_thickness,
            b,
            y_star,
            h: 1.0 - 2.0 * r_n,
            nut_density_ratio: cfg.nut_density_ratio,
            rod: None,
            planform: Arc::new(Parametric),
            rotor: Default::default(),
        };
        let rc = &cfg.rod;
        if rc.enabled {
            check_positive("geometry.rod.diameter", rc.diameter)?;
            check_positive("geometry.rod.length_fraction", rc.length_fraction)?;
            check_finite("geometry.rod.dx", rc.dx)?;
            check_finite("geometry.rod.dy", rc.dy)?;
            check_positive("geometry.rod.density_ratio", rc.density_ratio)?;
            if rc.diameter >= 1.0 {
                return Err(Error::invalid(
                    "geometry.rod.diameter",
                    rc.diameter,
                    "must be < 1 (the rod lies in a wing whose largest chord is c = 1)",
                ));
            }
            if rc.length_fraction > 1.0 {
                return Err(Error::invalid(
                    "geometry.rod.length_fraction",
                    rc.length_fraction,
                    "must be <= 1 (the rod cannot be longer than the span)",
                ));
            }
            let rod = Rod {
                diameter: rc.diameter,
                length: rc.length_fraction * b,
                x: -r_n + rc.dx,
                y: ROD_NOMINAL_Y_FRACTION * b + rc.dy,
                density_ratio: rc.density_ratio,
            };
            geo.check_rod(&rod)?;
            geo.rod = Some(rod);
        }
        Ok(geo)
    }

    /// The planform of a measured seed: its nut, span, largest-chord
    /// station and vein in the fields of the parametric seed.
    pub fn measured(sp: Specimen) -> Geometry {
        let rho_s = sp.density();
        let c3 = sp.chord_m.powi(3);
        let [ax, ay, az] = sp.nut_axes;
        let nut_volume = 4.0 / 3.0 * PI * ax * ay * az * c3;
        let rod = sp.vein.map(|v| {
            let volume = PI * v.diameter * v.diameter / 4.0 * v.length * c3;
            Rod {
                diameter: v.diameter,
                length: v.length,
                x: v.x,
                y: v.y,
                density_ratio: sp.masses_kg[2] / volume / rho_s,
            }
        });
        Geometry {
            r_n: ax,
            h_n: az,
            big_r: sp.max_chord_y / sp.tip[1],
            t_w: sp.wing_thickness,
            b: sp.tip[1],
            y_star: sp.max_chord_y,
            h: 1.0 - 2.0 * ax,
            nut_density_ratio: sp.masses_kg[1] / nut_volume / rho_s,
            rod,
            planform: Arc::new(sp),
            rotor: Default::default(),
        }
    }

    /// The rod must stay inside the planform: both ends within `0 ≤ y ≤ b`
    /// and its axis inside the local chord at both ends (the chord is
    /// unimodal in `y`, so both ends suffice).
    fn check_rod(&self, rod: &Rod) -> Result<()> {
        const EPS: f64 = 1e-12;
        let (y0, y1) = rod.ends();
        let dy = rod.y - ROD_NOMINAL_Y_FRACTION * self.b;
        if y0 < -EPS {
            return Err(Error::invalid(
                "geometry.rod.dy",
                dy,
                format!("the rod's root end y = {y0:.6} would leave the planform (must be >= 0)"),
            ));
        }
        if y1 > self.b + EPS {
            return Err(Error::invalid(
                "geometry.rod.dy",
                dy,
                format!(
                    "the rod's tip end y = {y1:.6} would leave the planform (span b = {:.6})",
                    self.b
                ),
            ));
        }
        let dx = rod.x - self.x_le();
        if dx < -EPS {
            return Err(Error::invalid(
                "geometry.rod.dx",
                dx,
                "the rod would lie ahead of the leading edge x = -r_n (must be >= 0)",
            ));
        }
        for y in [y0.max(0.0), y1.min(self.b)] {
            let te = self.x_te(y);
            if rod.x > te + EPS {
                return Err(Error::invalid(
                    "geometry.rod.dx",
                    dx,
                    format!(
                        "the rod axis x = {:.6} would leave the planform at y = {y:.6}, where the trailing edge is at x = {te:.6}",
                        rod.x
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Leading-edge position `x_LE = −r_n` [c].
    pub fn x_le(&self) -> f64 {
        -self.r_n
    }

    /// Trailing-edge position at span station `y` [c] (0 outside `[0, b]`
    /// is not defined; the value is clamped to the planform).
    pub fn x_te(&self, y: f64) -> f64 {
        let y = y.clamp(0.0, self.b);
        if y <= self.y_star {
            self.r_n + self.h * y / self.y_star
        } else {
            let d = y - self.y_star;
            -self.r_n + (1.0 - d * d).max(0.0).sqrt()
        }
    }

    /// Local chord `c(y) = x_TE(y) − x_LE` [c].
    pub fn chord(&self, y: f64) -> f64 {
        self.x_te(y) - self.x_le()
    }

    /// Quarter-circle wing area `A_1 = π c²/4` [c²].
    pub fn area_quarter(&self) -> f64 {
        PI / 4.0
    }

    /// Trapezium minus the nut's half disk, `A_2` [c²].
    pub fn area_trapezium_wing(&self) -> f64 {
        self.area_trapezium() - PI * self.r_n * self.r_n / 2.0
    }

    /// Full trapezium `(2 r_n + c) y*/2` [c²].
    pub fn area_trapezium(&self) -> f64 {
        (2.0 * self.r_n + 1.0) * self.y_star / 2.0
    }

    /// Planform area including the nut's half disk, `∫ c(y) dy` [c²].
    pub fn planform_area(&self) -> f64 {
        self.area_quarter() + self.area_trapezium()
    }

    /// Wing volume `t_w S` [c³].
    pub fn volume_wing(&self) -> f64 {
        self.t_w * self.wing_area()
    }

    /// Nut volume `(4/3) π r_n² h_n` [c³].
    pub fn volume_nut(&self) -> f64 {
        let [a, b, c] = self.nut_axes();
        4.0 / 3.0 * PI * a * b * c
    }

    /// Rod volume [c³] (0 without a rod).
    pub fn volume_rod(&self) -> f64 {
        self.rod.map_or(0.0, |r| r.volume())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn nominal_derived_values() {
        let g = Geometry::new(&GeometryConfig::default()).unwrap();
        assert_relative_eq!(g.b, 2.173913, epsilon = 1e-6);
        assert_relative_eq!(g.y_star, 1.173913, epsilon = 1e-6);
        assert_relative_eq!(g.h, 0.4, epsilon = 1e-12);
        // MODEL §3.2: A_1 + A_2 = 1.583157.
        assert_relative_eq!(g.wing_area(), 1.583157, epsilon = 1e-6);
        // Chord is continuous at y* and equals c there; root chord 2 r_n; tip chord 0.
        assert_relative_eq!(g.chord(g.y_star), 1.0, epsilon = 1e-12);
        assert_relative_eq!(g.chord(0.0), 0.6, epsilon = 1e-12);
        assert_relative_eq!(g.chord(g.b), 0.0, epsilon = 1e-9);
        // MODEL §4.1: V_s = 0.0565332.
        assert_relative_eq!(g.volume(), 0.0565332, epsilon = 1e-7);
    }

    #[test]
    fn rod_limits() {
        let mut cfg = GeometryConfig::default();
        cfg.rod.dy = 0.43;
        assert!(Geometry::new(&cfg).is_ok());
        cfg.rod.dy = 0.44;
        let e = Geometry::new(&cfg).unwrap_err().to_string();
        assert!(e.starts_with("geometry.rod.dy = 0.44"), "{e}");
        cfg.rod.dy = 0.0;
        cfg.rod.dx = -0.01;
        assert!(Geometry::new(&cfg)
            .unwrap_err()
            .to_string()
            .starts_with("geometry.rod.dx"));
        cfg.rod.dx = 0.6;
        assert!(Geometry::new(&cfg).is_ok(), "root chord is 0.6");
        cfg.rod.dx = 0.61;
        assert!(Geometry::new(&cfg).is_err());
    }
}
