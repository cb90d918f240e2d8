//! A seed from its bench measurements (MODEL §13): the traced outline,
//! the nut as an ellipsoid, the weighings, an optional leading-edge vein.
//! It becomes a [`Geometry`] whose planform is the outline, so every later
//! layer flies it like the parametric seed.
//!
//! Lengths inside are in `c`, the outline's largest chord; masses in
//! `rho_s c³` with `rho_s` the seed's mean density `m / V`, so that the
//! dynamic mass `m / (rho_f c³)` is exact.

use crate::config::MeasuredConfig;
use crate::error::{Error, Result};
use crate::plane::{self as outline, largest_chord, PlaneMoments};
use std::f64::consts::PI;

/// Vertices of the polygon that stands for the nut's elliptic footprint
/// where it overlaps the outline (its area is within 4e-7 of the ellipse's).
const FOOTPRINT_VERTICES: usize = 4096;

pub use crate::plane::MAX_OUTLINE_POINTS;

/// The part of the outline `poly` under the nut's elliptic footprint of
/// semi-axes `axes`, centred at C. Clipping by the footprint's 4096 edges
/// costs about 10 ms, most of an evaluation when a search or sweep varies
/// the masses of one outline; so each thread keeps its last answer and
/// gives it back, the same bits, when the outline and the nut's size are
/// the same bits.
fn footprint_part(poly: &[[f64; 2]], axes: [f64; 2]) -> Vec<[f64; 2]> {
    type Last = Option<(Vec<[f64; 2]>, [f64; 2], Vec<[f64; 2]>)>;
    thread_local! {
        static LAST: std::cell::RefCell<Last> = const { std::cell::RefCell::new(None) };
    }
    let same = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(p, q)| p[0].to_bits() == q[0].to_bits() && p[1].to_bits() == q[1].to_bits())
    };
    let hit = LAST.with_borrow(|last| {
        last.as_ref()
            .filter(|(p, a, _)| {
                same(p, poly)
                    && a[0].to_bits() == axes[0].to_bits()
                    && a[1].to_bits() == axes[1].to_bits()
            })
            .map(|(_, _, part)| part.clone())
    });
    hit.unwrap_or_else(|| {
        let foot = outline::ellipse_polygon(axes[0], axes[1], 0.0, 0.0, FOOTPRINT_VERTICES);
        let part = outline::clip_convex(poly, &foot);
        LAST.set(Some((poly.to_vec(), axes, part.clone())));
        part
    })
}

/// The leading-edge vein, placed [c].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vein {
    /// Diameter.
    pub diameter: f64,
    /// Length.
    pub length: f64,
    /// Centroid `x` in C.
    pub x: f64,
    /// Centroid `y` in C.
    pub y: f64,
}

/// A measured seed, resolved: everything in the nut frame C [c].
#[derive(Debug, Clone, PartialEq)]
pub struct Specimen {
    /// The reference length `c`, the largest chord [m].
    pub chord_m: f64,
    /// The outline, counter-clockwise [c].
    pub outline: Vec<[f64; 2]>,
    /// The nut's semi-axes: chordwise, spanwise, normal [c].
    pub nut_axes: [f64; 3],
    /// The part of the outline inside the nut's footprint [c].
    pub nut_part: Vec<[f64; 2]>,
    /// Area moments of the wing (outline less the nut) [c].
    pub wing: PlaneMoments,
    /// Span extent of the outline, nut end to tip [c].
    pub y_range: (f64, f64),
    /// The tip: the outline's point farthest along the span [c].
    pub tip: [f64; 2],
    /// Where the chord is largest, `y` [c].
    pub max_chord_y: f64,
    /// Mean wing thickness, for the volume [c].
    pub wing_thickness: f64,
    /// The vein, if any.
    pub vein: Option<Vein>,
    /// Total, nut, vein and lamina masses [kg].
    pub masses_kg: [f64; 4],
    /// Whether the nut's mass was found from the measured CG.
    pub nut_mass_from_cg: bool,
    /// The volume for buoyancy: nut ellipsoid plus wing area times the
    /// mean wing thickness, or `measured.volume_mm3` [m³].
    pub volume_m3: f64,
    /// Whether the volume was given (`measured.volume_mm3`): a rotor then
    /// adds each further wing's own volume (area times thickness) to it,
    /// instead of scaling it with the mass.
    pub volume_given: bool,
}

fn bad(key: &str, v: impl std::fmt::Display, why: impl Into<String>) -> Error {
    Error::invalid(format!("measured.{key}"), v, why)
}

fn positive(key: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(key, v, "must be a finite number > 0"))
    }
}

/// The middle of the outline's extent at station `y`.
fn middle_at(p: &[[f64; 2]], y: f64) -> Option<f64> {
    let n = p.len();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let ([x0, y0], [x1, y1]) = (p[i], p[(i + 1) % n]);
        if (y0 > y) != (y1 > y) {
            let x = x0 + (y - y0) / (y1 - y0) * (x1 - x0);
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    (lo <= hi).then_some(0.5 * (lo + hi))
}

/// The heaviest seed accepted [mg]: a tonne, far beyond any seed or small
/// rotor (a maple seed is 30–250 mg).
pub const MAX_MASS_MG: f64 = 1e9;

impl Specimen {
    /// Resolves and checks the measurements. The outline is in the seed's
    /// own frame (`y` along the span towards the tip, `x` from the leading
    /// to the trailing edge), in mm, at any origin.
    pub fn new(m: &MeasuredConfig) -> Result<Specimen> {
        if m.outline_mm.len() > MAX_OUTLINE_POINTS {
            return Err(bad(
                "outline_mm",
                format!("{} points", m.outline_mm.len()),
                format!("at most {MAX_OUTLINE_POINTS} points"),
            ));
        }
        positive("scale", m.scale)?;
        positive("mass_mg", m.mass_mg)?;
        if m.mass_mg > MAX_MASS_MG {
            return Err(bad(
                "mass_mg",
                m.mass_mg,
                format!("at most {MAX_MASS_MG:e} mg (a tonne); check the units (mg)"),
            ));
        }
        positive("nut_length_mm", m.nut_length_mm)?;
        positive("nut_width_mm", m.nut_width_mm)?;
        positive("nut_thickness_mm", m.nut_thickness_mm)?;
        positive("wing_thickness_mm", m.wing_thickness_mm)?;
        if m.wing_thickness_mm >= m.nut_thickness_mm {
            return Err(bad(
                "wing_thickness_mm",
                m.wing_thickness_mm,
                format!(
                    "must be thinner than the nut (measured.nut_thickness_mm = {})",
                    m.nut_thickness_mm
                ),
            ));
        }
        if !(m.vein_share.is_finite() && (0.0..1.0).contains(&m.vein_share)) {
            return Err(bad("vein_share", m.vein_share, "must be in [0, 1)"));
        }
        if !(m.vein_diameter_mm.is_finite() && m.vein_diameter_mm >= 0.0) {
            return Err(bad("vein_diameter_mm", m.vein_diameter_mm, "must be >= 0"));
        }
        if !(m.vein_length_fraction > 0.0 && m.vein_length_fraction <= 1.0) {
            return Err(bad(
                "vein_length_fraction",
                m.vein_length_fraction,
                "must be in (0, 1]",
            ));
        }
        let line = |i: usize| format!("point {}", i + 1);
        let mm = outline::validate("measured.outline_mm", m.outline_mm.clone(), &line)?;
        let k = m.scale;
        let mm: Vec<[f64; 2]> = mm.iter().map(|q| [k * q[0], k * q[1]]).collect();
        let (c_mm, y_cmax) = largest_chord(&mm);
        let y_end = mm.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min);
        let y_top = mm.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max);
        let length_mm = y_top - y_end;
        let (lo, hi) = crate::plane::SEED_LENGTH_MM;
        if !(lo..=hi).contains(&length_mm) {
            return Err(bad(
                "outline_mm",
                format!("{} mm long", crate::table::fmt_sig(length_mm, 6)),
                format!(
                    "a seed's length (nut end to tip) must lie in {lo}..={hi} mm: check the \
                     outline's units, measured.scale, or the image's scale"
                ),
            ));
        }
        let (nl, nw, nt) = (
            k * m.nut_length_mm,
            k * m.nut_width_mm,
            k * m.nut_thickness_mm,
        );
        if nl >= length_mm {
            return Err(bad(
                "nut_length_mm",
                m.nut_length_mm,
                format!("the nut must be shorter than the seed ({length_mm:.3} mm long)"),
            ));
        }
        // The nut sits at the nut end, centred across the outline there.
        let y_nut = y_end + 0.5 * nl;
        let x_nut = middle_at(&mm, y_nut).unwrap_or(0.0);
        // To C, in units of c.
        let to_c = |q: &[f64; 2]| [(q[0] - x_nut) / c_mm, (q[1] - y_nut) / c_mm];
        let poly: Vec<[f64; 2]> = mm.iter().map(to_c).collect();
        let axes = [0.5 * nw / c_mm, 0.5 * nl / c_mm, 0.5 * nt / c_mm];
        let nut_part = footprint_part(&poly, [axes[0], axes[1]]);
        let inside = PlaneMoments::of_polygon(&nut_part).a / (PI * axes[0] * axes[1]);
        if inside < 0.9 {
            return Err(bad(
                "nut_width_mm",
                m.nut_width_mm,
                format!(
                    "the nut's footprint ({} x {} mm) lies {:.0} % outside the outline: the nut \
                     is larger than the seed there",
                    m.nut_width_mm,
                    m.nut_length_mm,
                    100.0 * (1.0 - inside)
                ),
            ));
        }
        let wing = PlaneMoments::of_polygon(&poly) - PlaneMoments::of_polygon(&nut_part);
        let tip = *poly
            .iter()
            .max_by(|a, b| a[1].total_cmp(&b[1]).then(b[0].total_cmp(&a[0])))
            .expect("at least 3 points");
        let c_m = c_mm * 1e-3;
        let t_w = k * m.wing_thickness_mm / c_mm;
        let vein = (m.vein_diameter_mm > 0.0).then(|| {
            let length = m.vein_length_fraction * tip[1];
            Vein {
                diameter: k * m.vein_diameter_mm / c_mm,
                length,
                x: leading_edge(&poly, 0.0, length),
                y: 0.5 * length,
            }
        });
        if vein.is_none() && m.vein_share > 0.0 {
            return Err(bad(
                "vein_share",
                m.vein_share,
                "needs a vein (measured.vein_diameter_mm > 0)",
            ));
        }

        // Masses: total, nut (given or from the CG), and the wing's rest.
        let total = m.mass_mg * 1e-6 * k.powi(3);
        let s = m.vein_share;
        let y_wing = (1.0 - s) * wing.sy / wing.a + s * vein.map_or(0.0, |v| v.y);
        let nut_from_cg = m.cg_mm.map(|cg| {
            // The balance point along the span from the nut end, in C.
            let y_g = (k * cg - 0.5 * nl) / c_mm;
            (cg, total * (1.0 - y_g / y_wing))
        });
        let nut = match (m.nut_mass_mg, nut_from_cg) {
            (None, None) => {
                return Err(bad(
                    "nut_mass_mg",
                    "unset",
                    "give the nut's mass or the seed's balance point measured.cg_mm",
                ))
            }
            (Some(n), None) => n * 1e-6 * k.powi(3),
            (None, Some((cg, n))) => {
                if !(n > 0.0 && n < total) {
                    return Err(bad(
                        "cg_mm",
                        cg,
                        format!(
                            "this balance point cannot be reached by any nut mass between 0 and \
                             the seed's mass (the wing alone balances at {:.3} mm from the nut end)",
                            (y_wing * c_mm + 0.5 * nl) / k
                        ),
                    ));
                }
                n
            }
            (Some(n), Some((cg, from_cg))) => {
                let n = n * 1e-6 * k.powi(3);
                // Compare where each puts the CG, within 2 % of the length.
                let y_of = |nut: f64| (total - nut) * y_wing / total * c_mm;
                if (y_of(n) - y_of(from_cg)).abs() > 0.02 * length_mm {
                    return Err(Error::Request(format!(
                        "measured.nut_mass_mg = {} and measured.cg_mm = {cg} disagree: that nut \
                         mass puts the balance point {:.3} mm from the nut end, more than 2 % of \
                         the length ({length_mm:.3} mm) from the measured one; give one of them, \
                         or check both",
                        m.nut_mass_mg.unwrap_or(0.0),
                        (y_of(n) + 0.5 * nl) / k
                    )));
                }
                n
            }
        };
        if !(nut > 0.0 && nut < total) {
            return Err(bad(
                "nut_mass_mg",
                m.nut_mass_mg.unwrap_or(0.0),
                format!(
                    "must be > 0 and below the seed's mass (measured.mass_mg = {})",
                    m.mass_mg
                ),
            ));
        }
        let vein_mass = s * (total - nut);
        let lamina = total - nut - vein_mass;
        // Perturbations of the weighed seed (the robustness study): mass
        // added at the nut, and the wing cut square from the tip.
        if let Some(v) = m.volume_mm3 {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad("volume_mm3", v, "must be a volume > 0 mm³"));
            }
        }
        let added = m.added_mass_mg;
        if !(added.is_finite() && added >= 0.0) {
            return Err(bad("added_mass_mg", added, "must be >= 0"));
        }
        let kept = m.wing_area_kept;
        if !(kept > 0.0 && kept <= 1.0) {
            return Err(bad("wing_area_kept", kept, "must be in (0, 1]"));
        }
        let nut = nut + added * 1e-6 * k.powi(3);
        let (poly, wing, tip, vein, vein_mass, lamina, y_top) = if kept < 1.0 {
            let cut = trim_tip(&poly, &nut_part, wing, axes[1], kept)?;
            let lamina = lamina * cut.wing.a / wing.a;
            let (vein, vein_mass) = match vein {
                Some(v) if v.length > cut.y => (
                    Some(Vein {
                        length: cut.y,
                        y: 0.5 * cut.y,
                        ..v
                    }),
                    vein_mass * cut.y / v.length,
                ),
                other => (other, vein_mass),
            };
            (
                cut.outline,
                cut.wing,
                cut.tip,
                vein,
                vein_mass,
                lamina,
                y_nut + cut.y * c_mm,
            )
        } else {
            (poly, wing, tip, vein, vein_mass, lamina, y_top)
        };
        let total = nut + vein_mass + lamina;
        let sp = Specimen {
            chord_m: c_m,
            outline: poly,
            nut_axes: axes,
            nut_part,
            wing,
            y_range: ((y_end - y_nut) / c_mm, (y_top - y_nut) / c_mm),
            tip,
            max_chord_y: ((y_cmax - y_nut) / c_mm).min((y_top - y_nut) / c_mm),
            wing_thickness: t_w,
            vein,
            masses_kg: [total, nut, vein_mass, lamina],
            nut_mass_from_cg: nut_from_cg.is_some() && m.nut_mass_mg.is_none(),
            volume_given: m.volume_mm3.is_some(),
            volume_m3: match m.volume_mm3 {
                Some(v) => v * 1e-9 * k.powi(3),
                None => (4.0 / 3.0 * PI * axes[0] * axes[1] * axes[2] + wing.a * t_w) * c_m.powi(3),
            },
        };
        let cg = sp.cg();
        if !outline::contains(&sp.outline, cg) {
            return Err(bad(
                if m.cg_mm.is_some() {
                    "cg_mm"
                } else {
                    "nut_mass_mg"
                },
                m.cg_mm.or(m.nut_mass_mg).unwrap_or(0.0),
                format!(
                    "puts the centre of gravity at ({:.3}, {:.3}) mm from the nut centre, outside \
                     the outline",
                    cg[0] * c_mm,
                    cg[1] * c_mm
                ),
            ));
        }
        Ok(sp)
    }

    /// The seed's mean density `m / V` [kg/m³].
    pub fn density(&self) -> f64 {
        self.masses_kg[0] / self.volume_m3
    }

    /// A mass in `rho_s c³`.
    pub fn nondimensional_mass(&self, kg: f64) -> f64 {
        kg / (self.density() * self.chord_m.powi(3))
    }

    /// Overall length, nut end to tip [c].
    pub fn length(&self) -> f64 {
        self.y_range.1 - self.y_range.0
    }

    /// The CG in C [c] (in the plane).
    pub fn cg(&self) -> [f64; 2] {
        let [m, _, mv, ml] = self.masses_kg;
        let [xw, yw] = [self.wing.sx / self.wing.a, self.wing.sy / self.wing.a];
        let (xv, yv) = self.vein.map_or((0.0, 0.0), |v| (v.x, v.y));
        [(ml * xw + mv * xv) / m, (ml * yw + mv * yv) / m]
    }

    /// The strips' chords and leading edges over the span extent cut into
    /// `n` equal widths (MODEL §13.4): the chord is the wing's area in the
    /// strip over its width, the leading edge its area centroid less half
    /// the chord. Returns `(y_mid, chord, x_le)` per strip and the width.
    pub fn strips(&self, n: usize) -> (Vec<(f64, f64, f64)>, f64) {
        let (y0, y1) = self.y_range;
        let (slabs, dy) = self.slabs(y0, y1, n);
        let out = slabs
            .into_iter()
            .enumerate()
            .map(|(j, (_, chord, x_le))| {
                let (a, b) = (y0 + j as f64 * dy, y0 + (j + 1) as f64 * dy);
                (0.5 * (a + b), chord, x_le)
            })
            .collect();
        (out, dy)
    }

    /// The wing between `a` and `b` cut into `k` equal slabs: each slab's
    /// area centroid `y`, chord (area over width) and leading edge, and
    /// the width.
    pub fn slabs(&self, a: f64, b: f64, k: usize) -> (Vec<(f64, f64, f64)>, f64) {
        let h = (b - a) / k as f64;
        let out = (0..k)
            .map(|i| {
                let (lo, hi) = (a + i as f64 * h, a + (i + 1) as f64 * h);
                let m = PlaneMoments::of_polygon(&outline::clip_slab(&self.outline, lo, hi))
                    - PlaneMoments::of_polygon(&outline::clip_slab(&self.nut_part, lo, hi));
                if m.a <= 1e-14 * h {
                    (0.5 * (lo + hi), 0.0, 0.0)
                } else {
                    let chord = m.a / h;
                    (m.sy / m.a, chord, m.sx / m.a - 0.5 * chord)
                }
            })
            .collect();
        (out, h)
    }
}

/// The vein's line: the mean of the outline's leading edge (its most
/// forward point at each station) over `y0 ≤ y ≤ y1`, at 64 stations.
fn leading_edge(p: &[[f64; 2]], y0: f64, y1: f64) -> f64 {
    const STATIONS: usize = 64;
    let n = p.len();
    let mut sum = 0.0;
    for k in 0..STATIONS {
        let y = y0 + (k as f64 + 0.5) / STATIONS as f64 * (y1 - y0);
        let mut lo = f64::INFINITY;
        for i in 0..n {
            let ([xa, ya], [xb, yb]) = (p[i], p[(i + 1) % n]);
            if (ya > y) != (yb > y) {
                lo = lo.min(xa + (y - ya) / (yb - ya) * (xb - xa));
            }
        }
        sum += lo;
    }
    sum / STATIONS as f64
}

impl crate::model::mass::MassProperties {
    /// Exact mass properties of a measured seed (MODEL §13.3): the wing a
    /// lamina of uniform areal density (`I_zz = I_xx + I_yy`), the nut an
    /// ellipsoid at the C origin, the vein a solid rod; in `rho_s c³` and
    /// `rho_s c⁵` with `rho_s` the seed's mean density.
    pub fn measured(sp: &Specimen) -> crate::model::mass::MassProperties {
        use crate::model::mass::{Part, Principal, Source};
        use nalgebra::{Matrix3, Vector3};
        let nd = |kg: f64| sp.nondimensional_mass(kg);
        let [_, m_nut, m_vein, m_lam] = sp.masses_kg.map(nd);
        let w = &sp.wing;
        let sigma = m_lam / w.a;
        // J = ∫ r rᵀ dm over the plane; the lamina has no thickness.
        let j = Matrix3::new(w.sxx, w.sxy, 0.0, w.sxy, w.syy, 0.0, 0.0, 0.0, 0.0) * sigma;
        let lamina = Part {
            mass: m_lam,
            first: Vector3::new(sigma * w.sx, sigma * w.sy, 0.0),
            inertia_o: Matrix3::identity() * j.trace() - j,
        };
        let [ax, ay, az] = sp.nut_axes;
        let nut = Part::ellipsoid(m_nut, sp.nut_axes);
        let mut parts = vec![lamina, nut];
        let mut rod_density = 0.0;
        if let Some(v) = sp.vein {
            rod_density = m_vein / (PI * v.diameter * v.diameter / 4.0 * v.length);
            parts.push(Part::rod(m_vein, v.x, v.y, v.diameter, v.length));
        }
        let (m_total, cg, inertia_c, inertia_b) = Part::assemble(&parts);
        crate::model::mass::MassProperties {
            m_wing_quarter: m_lam,
            m_wing_trapezium: 0.0,
            m_nut,
            m_rod: m_vein,
            m_total,
            volume: sp.volume_m3 / sp.chord_m.powi(3),
            cg_c: cg,
            inertia_b,
            inertia_c,
            principal: Principal::of(&inertia_b),
            inertia_source: Source::Geometry,
            cg_source: Source::Geometry,
            rod_density_ratio: rod_density,
            nut_density_ratio: m_nut / (4.0 / 3.0 * PI * ax * ay * az),
        }
    }
}

/// What `samara seed` reports of a measured seed, in SI (MODEL §13).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Morphology {
    /// Overall length, nut end to tip [mm].
    pub length_mm: f64,
    /// Largest chord, the reference length `c` [mm].
    pub chord_mm: f64,
    /// Area of the outline (nut included) [mm²].
    pub outline_area_mm2: f64,
    /// Area of the wing (the outline less the nut) [mm²].
    pub wing_area_mm2: f64,
    /// Aspect ratio `L² / A` (length over the outline's area).
    pub aspect_ratio: f64,
    /// Total, nut, vein and wing-lamina masses [mg].
    pub mass_mg: f64,
    /// The nut's mass [mg].
    pub nut_mass_mg: f64,
    /// The vein's mass [mg].
    pub vein_mass_mg: f64,
    /// Whether the nut's mass was found from the balance point.
    pub nut_mass_from_cg: bool,
    /// Wing loading `m g / A` (over the outline's area) [N/m²].
    pub wing_loading_n_m2: f64,
    /// Disk loading `m g / (π L²)` [N/m²].
    pub disk_loading_n_m2: f64,
    /// The disk-loading speed `sqrt(2 W / (ρ_f π L²))`, `W` the weight
    /// less buoyancy: the descent factor `F` is the descent speed over it
    /// (MODEL §11.2) [m/s].
    pub disk_speed_m_s: f64,
    /// The CG from the nut end along the span, and from the nut centre
    /// along the chord (towards the trailing edge) [mm].
    pub cg_mm: [f64; 2],
    /// Principal moments about the CG: chordwise, spanwise, normal [kg m²].
    pub principal_kg_m2: [f64; 3],
    /// Angle of the spanwise principal axis from the span [deg].
    pub gamma_deg: f64,
    /// Mean density of the seed `m / V` [kg/m³], and the volume [mm³].
    pub density_kg_m3: f64,
    /// The volume for buoyancy [mm³].
    pub volume_mm3: f64,
}

impl Specimen {
    /// The morphology, for the fluid density `rho_f` [kg/m³] and gravity
    /// `g` [m/s²].
    pub fn morphology(&self, rho_f: f64, g: f64) -> Morphology {
        let c = self.chord_m * 1e3;
        let l = self.length() * c;
        let outline = PlaneMoments::of_polygon(&self.outline).a * c * c;
        let [m, mn, mv, _] = self.masses_kg;
        let weight = m * g;
        let net = (m - rho_f * self.volume_m3) * g;
        let mp = crate::model::mass::MassProperties::measured(self);
        let si = self.density() * self.chord_m.powi(5);
        let cg = self.cg();
        Morphology {
            length_mm: l,
            chord_mm: c,
            outline_area_mm2: outline,
            wing_area_mm2: self.wing.a * c * c,
            aspect_ratio: l * l / outline,
            mass_mg: m * 1e6,
            nut_mass_mg: mn * 1e6,
            vein_mass_mg: mv * 1e6,
            nut_mass_from_cg: self.nut_mass_from_cg,
            wing_loading_n_m2: weight / (outline * 1e-6),
            disk_loading_n_m2: weight / (PI * (l * 1e-3).powi(2)),
            disk_speed_m_s: (2.0 * net / (rho_f * PI * (l * 1e-3).powi(2))).sqrt(),
            cg_mm: [(cg[1] - self.y_range.0) * c, cg[0] * c],
            principal_kg_m2: [
                mp.principal.i_px * si,
                mp.principal.i_py * si,
                mp.principal.i_pz * si,
            ],
            gamma_deg: mp.principal.gamma_deg,
            density_kg_m3: self.density(),
            volume_mm3: self.volume_m3 * 1e9,
        }
    }
}

/// An outline cut square across the span.
struct Cut {
    outline: Vec<[f64; 2]>,
    wing: PlaneMoments,
    tip: [f64; 2],
    /// Where the cut is, in C [c].
    y: f64,
}

/// Cuts the outline at the `y` that keeps `kept` of the wing's area (the
/// outline less the nut's footprint), found by bisection: the kept area
/// grows monotonically with `y`. The cut must stay beyond the nut.
fn trim_tip(
    poly: &[[f64; 2]],
    nut_part: &[[f64; 2]],
    wing: PlaneMoments,
    nut_half_length: f64,
    kept: f64,
) -> Result<Cut> {
    let nut = PlaneMoments::of_polygon(nut_part);
    let low = poly.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min) - 1.0;
    let below = |y: f64| PlaneMoments::of_polygon(&outline::clip_slab(poly, low, y)) - nut;
    let want = kept * wing.a;
    let mut lo = nut_half_length;
    let mut hi = poly.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max);
    if below(lo).a >= want {
        return Err(bad(
            "wing_area_kept",
            kept,
            format!(
                "the cut would reach the nut: keep more than {:.3} of the wing",
                below(lo).a / wing.a
            ),
        ));
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if below(mid).a < want {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-13 {
            break;
        }
    }
    let y = 0.5 * (lo + hi);
    let outline = outline::clip_slab(poly, low, y);
    let tip = *outline
        .iter()
        .max_by(|a, b| a[1].total_cmp(&b[1]).then(b[0].total_cmp(&a[0])))
        .expect("a cut outline has points");
    Ok(Cut {
        wing: PlaneMoments::of_polygon(&outline) - nut,
        outline,
        tip,
        y,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The remembered footprint is the one clipping gives, for the outline
    /// and nut it was asked for, and only for those.
    #[test]
    fn the_remembered_footprint_is_the_clipped_one() {
        let direct = |poly: &[[f64; 2]], a: [f64; 2]| {
            let foot = outline::ellipse_polygon(a[0], a[1], 0.0, 0.0, FOOTPRINT_VERTICES);
            outline::clip_convex(poly, &foot)
        };
        let square = vec![[-0.5, -0.3], [0.5, -0.3], [0.5, 3.0], [-0.5, 3.0]];
        let (small, large) = ([0.3, 0.2], [0.6, 0.4]);
        for (poly, axes) in [
            (&square, small),
            (&square, small),
            (&square, large),
            (&square, small),
        ] {
            assert_eq!(footprint_part(poly, axes), direct(poly, axes));
        }
        let moved: Vec<[f64; 2]> = square.iter().map(|p| [p[0] + 0.25, p[1]]).collect();
        let part = footprint_part(&moved, small);
        assert_eq!(part, direct(&moved, small));
        assert_ne!(part, direct(&square, small));
    }
}
