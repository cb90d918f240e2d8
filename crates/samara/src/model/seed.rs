//! The immutable model of one seed: geometry, mass properties, strips and
//! polar, and the dynamic constants derived from them. Built once from a
//! configuration by running the stages `geometry → mass → aero` in order.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::model::added_mass::{self, AddedMass, Vector6};
use crate::model::aero::Aero;
use crate::model::geometry::Geometry;
use crate::model::mass::{with_rod_mass_fraction, MassProperties};
use crate::model::specimen::Specimen;
use nalgebra::{Matrix3, Vector3};

/// Below this mean density ratio (seed over fluid) the fluid's added mass,
/// which samara leaves out, matters (MODEL §15.5: "important below ~10").
pub const DENSE_FLUID_RATIO: f64 = 10.0;

/// A seed ready to fly. Nothing in it changes during a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Seed {
    /// The validated geometry (C frame), with the densities actually used.
    pub geometry: Geometry,
    /// Mass properties (CG in C, inertia about G in B).
    pub mass: MassProperties,
    /// Strips (relative to G, B axes) and polar.
    pub aero: Aero,
    /// Density ratio `rho = rho_s/rho_f`.
    pub density_ratio: f64,
    /// Whether buoyancy acts.
    pub buoyancy: bool,
    /// Dynamic mass `rho m_s` [rho_f c³].
    pub dyn_mass: f64,
    /// Net weight `rho m_s − V_s` (gravity minus buoyancy) [rho_f g c³].
    pub net_weight: f64,
    /// Dynamic inertia `rho I` about G in B [rho_f c⁵].
    pub inertia_dyn: Matrix3<f64>,
    /// Its inverse.
    pub inertia_dyn_inv: Matrix3<f64>,
    /// Distance from G to the wing tip `r_t` [c] (wing 0's, on a rotor).
    pub tip_radius: f64,
    /// Reference area of the coefficients, the wing area `S` [c²] (of
    /// every wing, on a rotor).
    pub ref_area: f64,
    /// The centre of buoyancy relative to G, in B [c], when buoyancy acts
    /// there rather than at G (MODEL §15.5: a seed whose displaced volume
    /// was given, `measured.volume_mm3`); the buoyancy `V` then turns the
    /// seed about G by `(B − G) × (−V ĝ)`.
    pub buoyancy_arm: Option<Vector3<f64>>,
    /// The fluid's added mass, when it acts (MODEL §15.5,
    /// `fluid.added_mass`).
    pub added_mass: Option<AddedMass>,
}

impl Seed {
    /// Runs `geometry → mass → aero` on a configuration.
    pub fn from_config(cfg: &Config) -> Result<Seed> {
        // Every key's own range first (a configuration's fields are public,
        // so it may not have come through `Config::from_table`).
        cfg.validate()?;
        let (geometry, mass, rho) = match &cfg.measured {
            Some(m) => {
                if cfg.geometry.rod.mass_fraction.is_some() {
                    return Err(Error::invalid(
                        "geometry.rod.mass_fraction",
                        cfg.geometry.rod.mass_fraction.unwrap_or(0.0),
                        "applies to the parametric seed; a measured seed's vein has \
                         measured.vein_share",
                    ));
                }
                let sp = Specimen::new(m)?;
                // MODEL §13.5: the density ratio follows from the weighings.
                let rho_f = cfg.units.as_ref().map_or(1.204, |u| u.fluid_density);
                let rho = sp.density() / rho_f;
                let mass = MassProperties::measured(&sp).with_overrides(&cfg.mass)?;
                (Geometry::measured(sp), mass, rho)
            }
            None => {
                let mut geometry = Geometry::new(&cfg.geometry)?;
                if let Some(f) = cfg.geometry.rod.mass_fraction {
                    geometry = with_rod_mass_fraction(&geometry, f)?;
                }
                let mass = MassProperties::exact(&geometry).with_overrides(&cfg.mass)?;
                (geometry, mass, cfg.fluid.density_ratio)
            }
        };
        // MODEL §14: the wing repeated about the nut, its mass with it.
        let mut geometry = geometry;
        // A spine given in mm needs the length unit: a measured seed's
        // chord, or [units] chord_m.
        let chord_mm = geometry
            .own_chord_mm()
            .or_else(|| cfg.units.as_ref().map(|u| u.chord_m * 1e3));
        geometry.rotor = crate::model::rotor::Rotor::with_chord(&cfg.rotor, &geometry, chord_mm)?;
        geometry.rotor.check_fit(&geometry, &cfg.aero)?;
        let mass = geometry.rotor.mass(&geometry, mass)?;
        let aero = Aero::new(&geometry, &mass.cg_c, &cfg.aero)?;
        // Each value may be in range and their product still overflow (a
        // density of 1e300): a seed whose mass properties are not finite
        // numbers cannot fly.
        let finite = mass.m_total.is_finite()
            && mass.m_total > 0.0
            && mass.inertia_b.iter().all(|v| v.is_finite())
            && mass.cg_c.iter().all(|v| v.is_finite());
        if !finite {
            return Err(Error::invalid(
                "mass",
                format!("total {:e}", mass.m_total),
                "the mass properties are not finite positive numbers (a density or size under \
                 [geometry] or [mass] is too large)",
            ));
        }
        // MODEL §15.5: with a given volume (a flooded pod), the nut's part
        // of it sits at the nut centre and each wing's plate at its wing's
        // centroid, so B lies on the line from the nut centre through G:
        // `Σ_k c_k = m cg / m_w` (the nut's mass centred on the origin).
        let arm = match geometry.given_plate() {
            Some((area, thickness)) if cfg.fluid.buoyancy => {
                let n = geometry.rotor.wings as f64;
                let m_w = (mass.m_total - mass.m_nut) / n;
                let v_plate = area * thickness;
                (m_w > 0.0 && mass.volume > 0.0)
                    .then(|| mass.cg_c * (v_plate * mass.m_total / (m_w * mass.volume) - 1.0))
            }
            _ => None,
        };
        let mut seed = Seed::assemble(geometry, mass, aero, rho, cfg.fluid.buoyancy);
        seed.buoyancy_arm = arm;
        if seed.aero.enabled && added_mass::applies(cfg.fluid.added_mass, seed.mean_density_ratio())
        {
            seed = seed.with_added_mass()?;
        }
        // A seed no denser than the fluid rises: there is no descent to
        // simulate, and saying so beats integrating one.
        if seed.buoyancy && seed.net_weight <= 0.0 {
            let (key, value) = if cfg.measured.is_some() {
                let u = cfg.units.clone().unwrap_or_default();
                ("units.fluid_density", u.fluid_density)
            } else {
                ("fluid.density_ratio", cfg.fluid.density_ratio)
            };
            return Err(Error::invalid(
                key,
                value,
                format!(
                    "the seed is lighter than the fluid (its mean density is {} of the \
                     fluid's): buoyancy exceeds its weight and it rises, while samara models a \
                     descent",
                    crate::table::fmt_sig(seed.mean_density_ratio(), 4)
                ),
            ));
        }
        Ok(seed)
    }

    /// The seed's mean density over the fluid's, `ρ m / V` (its mass over
    /// the fluid's mass in the seed's volume); the configured ratio where
    /// the volume is not known.
    pub fn mean_density_ratio(&self) -> f64 {
        if self.mass.volume > 0.0 {
            self.dyn_mass / self.mass.volume
        } else {
            self.density_ratio
        }
    }

    /// What a user should know about this seed and fluid, in a sentence,
    /// or `None`: below a mean density ratio of [`DENSE_FLUID_RATIO`] the
    /// fluid's added mass (MODEL §15.5) matters, and the explicit default
    /// step may not be stable.
    pub fn dense_fluid_note(&self) -> Option<String> {
        let r = self.mean_density_ratio();
        (r < DENSE_FLUID_RATIO).then(|| {
            let added = match &self.added_mass {
                Some(a) => format!(
                    "the fluid's added mass ({} of the seed's mass along the wing normal, \
                     docs/MODEL.md §15.5) is in its inertia",
                    crate::table::fmt_sig((a.strips + a.pod) / self.dyn_mass, 3)
                ),
                None => "fluid.added_mass = \"off\" leaves out the fluid's added mass \
                         (docs/MODEL.md §15.5), which at this ratio changes transients and \
                         stability though no steady state"
                    .to_string(),
            };
            format!(
                "the seed is only {} times as dense as the fluid: {added}; a time simulation \
                 may need a smaller integrator.dt or integrator.method = \"adaptive\"",
                crate::table::fmt_sig(r, 3)
            )
        })
    }

    /// Puts the parts together and derives the dynamic constants.
    pub fn assemble(
        geometry: Geometry,
        mass: MassProperties,
        aero: Aero,
        rho: f64,
        buoyancy: bool,
    ) -> Seed {
        let dyn_mass = rho * mass.m_total;
        let net_weight = if buoyancy {
            dyn_mass - mass.volume
        } else {
            dyn_mass
        };
        let inertia_dyn = rho * mass.inertia_b;
        // Overrides are validated positive definite, so the inverse exists.
        let inertia_dyn_inv = inertia_dyn.try_inverse().unwrap_or_else(Matrix3::zeros);
        let tip_radius = if geometry.rotor.is_single() {
            let (tx, ty) = geometry.tip();
            (Vector3::new(tx, ty, 0.0) - mass.cg_c).norm()
        } else {
            geometry
                .rotor
                .tip_from_cg(geometry.tip(), &mass.cg_c)
                .norm()
        };
        // The coefficients of a rotor are on the area of all its wings.
        let ref_area = geometry.wing_area() * geometry.rotor.wings as f64;
        Seed {
            geometry,
            mass,
            aero,
            density_ratio: rho,
            buoyancy,
            dyn_mass,
            net_weight,
            inertia_dyn,
            inertia_dyn_inv,
            tip_radius,
            ref_area,
            buoyancy_arm: None,
            added_mass: None,
        }
    }

    /// The same seed with the fluid's added mass in its inertia (MODEL
    /// §15.5): the strips of every wing and the pod, a sphere of the nut's
    /// volume at the nut centre.
    pub fn with_added_mass(mut self) -> Result<Seed> {
        let pod = -self.mass.cg_c;
        let am = AddedMass::new(
            &self.aero,
            &pod,
            self.geometry.volume_nut(),
            self.dyn_mass,
            &self.inertia_dyn,
        )
        .ok_or_else(|| {
            Error::invalid(
                "fluid.added_mass",
                "on",
                "the seed's mass matrix with the fluid's added mass cannot be inverted",
            )
        })?;
        self.added_mass = Some(am);
        Ok(self)
    }

    /// With the fluid's added mass (MODEL §15.5), the body-frame rates
    /// `(du_B/dt, dω/dt)` under the loads `force`, `moment` (about G, the
    /// buoyancy's moment in it) at the velocities `u` (relative to the
    /// fluid), `w` and the gravity direction `down`, all in B: one solve of
    /// `(M + A) ν̇ = (F + W g − ρ m ω × u, M − ω × ρ I ω)`. `None` without
    /// added mass.
    #[inline]
    pub fn added_mass_rates(
        &self,
        force: &Vector3<f64>,
        moment: &Vector3<f64>,
        u: &Vector3<f64>,
        w: &Vector3<f64>,
        down: &Vector3<f64>,
    ) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let a = self.added_mass.as_ref()?;
        let f = force + self.net_weight * down - self.dyn_mass * w.cross(u);
        let m = moment - w.cross(&(self.inertia_dyn * w));
        Some(a.rates(&Vector6::from_column_slice(&[f.x, f.y, f.z, m.x, m.y, m.z])))
    }

    /// The moment of buoyancy about G for the unit gravity direction
    /// `down_b` in B (zero where buoyancy acts at G).
    #[inline]
    pub fn buoyancy_moment(&self, down_b: &Vector3<f64>) -> Option<Vector3<f64>> {
        self.buoyancy_arm
            .map(|arm| arm.cross(&(-self.mass.volume * down_b)))
    }

    /// What `samara inertia --json` reports: the mass properties, and for
    /// a measured seed its morphology in SI (`si`).
    pub fn inertia_json(&self, cfg: &Config) -> serde_json::Value {
        let mut v = serde_json::to_value(self.mass.report(self.geometry.r_n))
            .expect("the mass report serialises");
        let r = &self.geometry.rotor;
        if !r.is_single() {
            v["rotor"] = serde_json::json!({
                "wings": r.wings,
                "dihedral_deg": r.dihedral.to_degrees(),
                "fold_y": r.fold().map(|f| f.y),
                "fold_deg": r.fold().map_or(0.0, |f| f.angle.to_degrees()),
                "hinges": r.hinges.len(),
                "incidence_deg": r.pitch.map_or(0.0, |p| p[(2, 0)].atan2(p[(0, 0)]).to_degrees()),
            });
        }
        let u = cfg.units.clone().unwrap_or_default();
        if let Some(m) = self.geometry.morphology(u.fluid_density, u.g) {
            v["si"] = serde_json::to_value(m).expect("the morphology serialises");
        }
        v
    }

    /// The overall length, nut end to wing tip, as a botanist measures it
    /// [c]: the measured outline's, or `r_n + b` for the parametric seed.
    pub fn overall_length(&self) -> f64 {
        self.geometry.overall_length()
    }

    /// The descent factor `F = w_d / sqrt(2 W / (ρ_f π L²))` of a descent
    /// speed `w_d` [sqrt(g c)] (MODEL §11.2), `W` the weight less buoyancy
    /// and `L` the overall length.
    pub fn descent_factor(&self, w_d: f64) -> f64 {
        let l = self.overall_length();
        w_d / (2.0 * self.net_weight / (std::f64::consts::PI * l * l)).sqrt()
    }

    /// The same seed with another inertia tensor about G in B axes (used by
    /// the inertia homotopy); everything else is kept.
    pub fn with_inertia(&self, inertia_b: Matrix3<f64>) -> Seed {
        let mut mass = self.mass.clone();
        mass.inertia_b = inertia_b;
        mass.inertia_c = inertia_b + crate::model::mass::parallel_axis(mass.m_total, &mass.cg_c);
        mass.principal = crate::model::mass::Principal::of(&inertia_b);
        mass.inertia_source = crate::model::mass::Source::Override;
        let seed = Seed {
            buoyancy_arm: self.buoyancy_arm,
            ..Seed::assemble(
                self.geometry.clone(),
                mass,
                self.aero.clone(),
                self.density_ratio,
                self.buoyancy,
            )
        };
        // The fluid's share is the same; the body's part of the matrix
        // changed. An inertia the homotopy passes through that cannot be
        // inverted with it keeps the seed without it.
        match self.added_mass {
            Some(_) => seed.clone().with_added_mass().unwrap_or(seed),
            None => seed,
        }
    }
}
