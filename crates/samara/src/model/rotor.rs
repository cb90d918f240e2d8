//! Rotors of several wings (MODEL §14): `N` identical copies of one wing
//! turned about the nut's axis `z_C` by `2πk/N`, each raised out of the
//! wing plane by a dihedral `δ` about its own root line (`x_C` turned with
//! it). The wing itself — its outline, strips and polar — stays the
//! single-wing seed's in the wing's own frame; a rotor is only the set of
//! rigid turns that place the copies, so its mass and its loads are sums of
//! one wing's, turned. A fold bends the part of every wing beyond a span
//! station about a line across it: that part is one more rigid turn, about
//! the fold line. `N = 1, δ = 0` is the single wing, and every path
//! then takes the single-wing code unchanged (bit for bit).
//!
//! All turns are about lines through the nut centre (the C origin), so a
//! wing's mass moments about the origin turn as `R I Rᵀ` with no shift.

use crate::config::{AeroConfig, RotorConfig};
use crate::error::{Error, Result};
use crate::model::geometry::Geometry;
use crate::model::mass::{parallel_axis, MassProperties, Part, Principal};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

pub use crate::config::{MAX_DIHEDRAL_DEG, MAX_WINGS};

/// The wings of a seed and where each sits.
#[derive(Debug, Clone, PartialEq)]
pub struct Rotor {
    /// Number of wings `N`.
    pub wings: usize,
    /// Dihedral `δ` [rad], positive with the tips raised toward `+z_C`.
    pub dihedral: f64,
    /// Each wing's axes (chord, span, normal) as the columns of a rotation,
    /// in C axes (which are B's).
    pub axes: Vec<Matrix3<f64>>,
    /// The hinges along every wing's spine, in order of station (a fold is
    /// one; a curved spine many): the wing is a chain of rigid pieces.
    pub hinges: Vec<Hinge>,
    /// Every section's pitch about its own span line (MODEL §15.2), as the
    /// turn about the piece's `y`; `None` without incidence.
    pub pitch: Option<Matrix3<f64>>,
}

/// A hinge across the wing (MODEL §14.1, §15.1): the part beyond `y` turned
/// by `angle` about the line `y = y`, `z = 0` of the piece before it.
#[derive(Debug, Clone, PartialEq)]
pub struct Hinge {
    /// Span station of the hinge line on the flat wing (C of the single
    /// wing) [c].
    pub y: f64,
    /// Hinge angle [rad], positive toward `+z`.
    pub angle: f64,
    /// The turn of the piece beyond it relative to the wing's own frame: the
    /// turns of this hinge and every one before it, about `x`.
    pub axes: Matrix3<f64>,
    /// Where this hinge's point sits in the wing's own frame [c].
    pub origin: Vector3<f64>,
}

/// The fold of MODEL §14.1: the one-hinge spine.
pub type Fold = Hinge;

/// One rigid piece of a rotor's wings as the loads see it: the part of a
/// wing between two hinges (or the root and the first, or the last and
/// the tip).
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Which wing it belongs to.
    pub wing: usize,
    /// Which piece of the wing's spine (0 at the root).
    pub piece: usize,
    /// Its axes in C.
    pub axes: Matrix3<f64>,
    /// The origin of its frame in C: the nut centre, or its hinge's point
    /// [c].
    pub origin: Vector3<f64>,
}

/// A turn by `a` about `x`: `y` toward `z`.
fn about_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// A turn by `a` about `y` that raises the leading edge (at `−x`) toward
/// `+z` for `a > 0`: `x` goes to `(cos a, 0, −sin a)`, the trailing edge down.
fn about_y_nose_up(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

impl Default for Rotor {
    fn default() -> Self {
        Rotor::single()
    }
}

/// The hinges of a spine given as `(station [c], angle [rad])` in order,
/// with each piece's turn and origin in the wing's frame.
pub fn chain(stations: &[(f64, f64)]) -> Vec<Hinge> {
    let mut out: Vec<Hinge> = Vec::with_capacity(stations.len());
    let (mut phi, mut yy, mut zz, mut y_prev) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (k, &(y, angle)) in stations.iter().enumerate() {
        if k == 0 {
            // The first piece lies along the flat span: its hinge point is
            // exactly (0, y, 0).
            yy = y;
        } else {
            let (sp, cp) = phi.sin_cos();
            yy += cp * (y - y_prev);
            zz += sp * (y - y_prev);
        }
        phi += angle;
        y_prev = y;
        out.push(Hinge {
            y,
            angle,
            axes: about_x(phi),
            origin: Vector3::new(0.0, yy, zz),
        });
    }
    out
}

impl Rotor {
    /// The single flat wing of MODEL §3.
    pub fn single() -> Rotor {
        Rotor {
            wings: 1,
            dihedral: 0.0,
            axes: vec![Matrix3::identity()],
            hinges: Vec::new(),
            pitch: None,
        }
    }

    /// The rotor of a configuration for the wing `geo` (the fold station is
    /// a share of its span; how the wings fit is [`Rotor::check_fit`]); a
    /// spine given in mm needs [`Rotor::with_chord`].
    pub fn new(cfg: &RotorConfig, geo: &Geometry) -> Result<Rotor> {
        Rotor::with_chord(cfg, geo, None)
    }

    /// [`Rotor::new`] with the length unit in mm for a spine in mm.
    pub fn with_chord(cfg: &RotorConfig, geo: &Geometry, chord_mm: Option<f64>) -> Result<Rotor> {
        cfg.validate()?;
        let n = cfg.wings as usize;
        let d = cfg.dihedral_deg.to_radians();
        let raise = about_x(d);
        let (y0, y1) = geo.span_range();
        let nut = geo.nut_axes()[1];
        let anywhere = geo.cuts_anywhere();
        // (station [c], angle [rad], the key that put it there, its value)
        let mut stations: Vec<(f64, f64, String, f64)> = Vec::new();
        if cfg.fold_deg != 0.0 {
            let y = y0 + cfg.fold_station * (y1 - y0);
            stations.push((
                y,
                cfg.fold_deg.to_radians(),
                "rotor.fold_station".into(),
                cfg.fold_station,
            ));
        }
        for (i, h) in cfg.hinges.iter().enumerate() {
            let y = y0 + h.station * (y1 - y0);
            stations.push((
                y,
                h.angle_deg.to_radians(),
                format!("rotor.hinges[{i}].station"),
                h.station,
            ));
        }
        if let Some(sp) = &cfg.spine {
            let c_mm = chord_mm.ok_or_else(|| {
                Error::invalid(
                    "rotor.spine",
                    "(set)",
                    "is given in mm and needs the seed's size: a [measured] seed, or [units] chord_m",
                )
            })?;
            let root = sp.root_offset_mm / c_mm;
            let arc0 = root + sp.root_length_mm / c_mm;
            let tip = arc0 + sp.arc_length_mm / c_mm;
            if tip > y1 * (1.0 + 1e-9) {
                return Err(Error::invalid(
                    "rotor.spine.arc_length_mm",
                    sp.arc_length_mm,
                    format!(
                        "puts the spine's end {} mm from the nut centre, beyond the wing's tip at {} mm",
                        crate::table::fmt_f64(tip * c_mm),
                        crate::table::fmt_f64(y1 * c_mm)
                    ),
                ));
            }
            let rise = (90.0 - sp.base_angle_deg).to_radians();
            if rise != 0.0 {
                stations.push((
                    root,
                    rise,
                    "rotor.spine.root_offset_mm".into(),
                    sp.root_offset_mm,
                ));
            }
            let m = sp.arc_hinges as usize;
            let turn = -(sp.arc_length_mm / sp.arc_radius_mm) / m as f64;
            let ds = (tip - arc0) / m as f64;
            if sp.arc_length_mm > 0.0 {
                for j in 0..m {
                    stations.push((
                        arc0 + (j as f64 + 0.5) * ds,
                        turn,
                        "rotor.spine.arc_length_mm".into(),
                        sp.arc_length_mm,
                    ));
                }
            }
        }
        for (y, _, key, value) in &stations {
            // The parametric wing's pieces are cut beyond its nut's half disk
            // (MODEL §14); a measured outline is cut anywhere, its part under
            // the nut taken out.
            if !anywhere && *y <= nut {
                return Err(Error::invalid(
                    key.as_str(),
                    *value,
                    format!(
                        "puts the fold line at y = {} c, on the nut (which reaches y = {} c): \
                         fold the wing beyond it",
                        crate::table::fmt_f64(*y),
                        crate::table::fmt_f64(nut)
                    ),
                ));
            }
        }
        for w in stations.windows(2) {
            if w[1].0 <= w[0].0 {
                return Err(Error::invalid(
                    w[1].2.as_str(),
                    w[1].3,
                    format!(
                        "the hinges must be in order of station along the span, each beyond \
                         the one before (this one is at y = {} c, the one before at {} c)",
                        crate::table::fmt_f64(w[1].0),
                        crate::table::fmt_f64(w[0].0)
                    ),
                ));
            }
        }
        let hinges = chain(
            &stations
                .iter()
                .map(|(y, a, ..)| (*y, *a))
                .collect::<Vec<_>>(),
        );
        let axes = (0..n)
            .map(|k| {
                if k == 0 {
                    return raise;
                }
                let (s, c) = (2.0 * PI * k as f64 / n as f64).sin_cos();
                Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0) * raise
            })
            .collect();
        let pitch =
            (cfg.incidence_deg != 0.0).then(|| about_y_nose_up(cfg.incidence_deg.to_radians()));
        Ok(Rotor {
            wings: n,
            dihedral: d,
            axes,
            hinges,
            pitch,
        })
    }

    /// The one hinge of a folded wing, if the spine is that.
    pub fn fold(&self) -> Option<&Fold> {
        match self.hinges.as_slice() {
            [f] => Some(f),
            _ => None,
        }
    }

    /// The span stations of the hinges [c].
    pub fn stations(&self) -> Vec<f64> {
        self.hinges.iter().map(|h| h.y).collect()
    }

    /// The rigid pieces of the wings: each wing's pieces from the root out.
    pub fn panels(&self) -> Vec<Panel> {
        let mut out = Vec::new();
        for (k, r) in self.axes.iter().enumerate() {
            let pitched = |a: Matrix3<f64>| match &self.pitch {
                Some(p) => a * p,
                None => a,
            };
            out.push(Panel {
                wing: k,
                piece: 0,
                axes: pitched(*r),
                origin: Vector3::zeros(),
            });
            for (j, h) in self.hinges.iter().enumerate() {
                out.push(Panel {
                    wing: k,
                    piece: j + 1,
                    axes: pitched(r * h.axes),
                    origin: r * h.origin,
                });
            }
        }
        out
    }

    /// A point `p` of the flat wing (its own frame) where wing `k` holds it
    /// in C: bent at its hinges, pitched, then turned into place.
    pub fn place(&self, k: usize, p: Vector3<f64>) -> Vector3<f64> {
        let piece = self
            .hinges
            .iter()
            .rposition(|h| p.y > h.y)
            .map_or(0, |j| j + 1);
        self.place_on(k, piece, p)
    }

    /// [`Rotor::place`] with the rigid piece named: `0` the root's, `j` the
    /// one beyond hinge `j − 1`. A point on a hinge line belongs to both
    /// pieces, and where the sections are pitched the two place it apart
    /// (each turns about its own span line).
    pub fn place_on(&self, k: usize, piece: usize, p: Vector3<f64>) -> Vector3<f64> {
        let q = match piece.checked_sub(1).and_then(|j| self.hinges.get(j)) {
            Some(h) => {
                let local = p - Vector3::new(0.0, h.y, 0.0);
                let local = match &self.pitch {
                    Some(pt) => pt * local,
                    None => local,
                };
                h.origin + h.axes * local
            }
            None => match &self.pitch {
                Some(pt) => pt * p,
                None => p,
            },
        };
        self.axes[k] * q
    }

    /// Whether this is the single flat wing, which every path flies with
    /// the single-wing code.
    pub fn is_single(&self) -> bool {
        self.wings == 1 && self.dihedral == 0.0 && self.hinges.is_empty() && self.pitch.is_none()
    }

    /// The axes of wing 0 in B when they are not B's own: the frame in
    /// which MODEL §7's coning and pitch are read for a rotor.
    pub fn reading_axes(&self) -> Option<Matrix3<f64>> {
        (!self.is_single()).then(|| self.axes[0])
    }

    /// Refuses wings that overlap each other, and the optional terms of
    /// MODEL §11 that are laid out for one flat wing.
    pub fn check_fit(&self, geo: &Geometry, aero: &AeroConfig) -> Result<()> {
        if self.is_single() {
            return Ok(());
        }
        let refuse = |key: &str, value: String| {
            Err(Error::invalid(
                key,
                value,
                format!(
                    "is laid out for one flat wing and is not yet available for a rotor \
                     (rotor.wings = {}, rotor.dihedral_deg = {}); set it off, or fly one flat wing",
                    self.wings,
                    crate::table::fmt_f64(self.dihedral.to_degrees())
                ),
            ))
        };
        for k in crate::model::terms::added_kinds()
            .iter()
            .filter(|k| !k.rotor)
        {
            if (k.on)(aero, geo) {
                return refuse(k.key, "true".into());
            }
        }
        if self.wings >= 2 {
            let width = angular_width(geo);
            let room = 2.0 * PI / self.wings as f64;
            if width > room + 1e-9 {
                return Err(Error::invalid(
                    "rotor.wings",
                    self.wings,
                    format!(
                        "the wings overlap: outside the nut each wing spans {:.1} deg about the \
                         nut's axis, and {} wings leave {:.1} deg each (at most {} fit; a wing \
                         narrower at the root, from [measured], fits more)",
                        width.to_degrees(),
                        self.wings,
                        room.to_degrees(),
                        ((2.0 * PI / width) + 1e-9).floor().max(1.0)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The mass properties of the whole rotor from those of the single-wing
    /// seed (with its overrides): the nut once, the rest — the wing, its
    /// rod or vein — once per wing, turned (MODEL §14.2).
    pub fn mass(&self, geo: &Geometry, one: MassProperties) -> Result<MassProperties> {
        if self.is_single() {
            return Ok(one);
        }
        let nut = Part::ellipsoid(one.m_nut, geo.nut_axes());
        let mut wing = Part {
            mass: one.m_total - one.m_nut,
            first: one.m_total * one.cg_c,
            inertia_o: one.inertia_c - nut.inertia_o,
        };
        for (j, h) in self.hinges.iter().enumerate() {
            // Each piece beyond a hinge leaves its flat place and takes its
            // bent one (a wing cut short of the hinge line has none there).
            let hi = self.hinges.get(j + 1).map(|n| n.y);
            let outer = between(geo, &one, h.y, hi);
            if outer.mass > 0.0 {
                let c = outer.first / outer.mass;
                let central = outer.inertia_o - parallel_axis(outer.mass, &c);
                let o = Vector3::new(0.0, h.y, 0.0);
                let moved = Part::from_central(
                    outer.mass,
                    h.origin + h.axes * (c - o),
                    h.axes * central * h.axes.transpose(),
                );
                wing = wing - outer + moved;
            }
        }
        if wing.mass.is_nan() || wing.mass <= 0.0 {
            return Err(Error::invalid(
                "mass.total",
                one.m_total,
                format!(
                    "leaves no mass for the wings of the rotor (the nut alone is {})",
                    crate::table::fmt_f64(one.m_nut)
                ),
            ));
        }
        let mut parts = vec![nut];
        parts.extend(self.axes.iter().map(|r| wing.turned(r)));
        let (m_total, cg, inertia_c, inertia_b) = Part::assemble(&parts);
        let n = self.wings as f64;
        Ok(MassProperties {
            m_wing_quarter: n * one.m_wing_quarter,
            m_wing_trapezium: n * one.m_wing_trapezium,
            m_rod: n * one.m_rod,
            // A given volume (a flooded nut's shell) is the nut's and one
            // wing's: each further wing adds its plate. Otherwise the seed's
            // material is uniform in density: its volume grows with its mass.
            volume: match geo.given_plate() {
                Some((area, thickness)) => one.volume + (n - 1.0) * area * thickness,
                None => one.volume * m_total / one.m_total,
            },
            m_total,
            cg_c: cg,
            inertia_b,
            inertia_c,
            principal: Principal::of(&inertia_b),
            ..one
        })
    }

    /// Wing 0's tip in B, from the tip `(tx, ty)` of the wing in its own
    /// frame and the CG `cg_c`.
    pub fn tip_from_cg(&self, tip: (f64, f64), cg_c: &Vector3<f64>) -> Vector3<f64> {
        self.place(0, Vector3::new(tip.0, tip.1, 0.0)) - cg_c
    }
}

/// The part of one wing between the span stations `y` and `hi` (to the tip
/// without `hi`): its lamina (less what lies under a measured seed's nut)
/// and the piece of its rod or vein there, exactly.
fn between(geo: &Geometry, one: &MassProperties, y: f64, hi: Option<f64>) -> Part {
    let top = hi.unwrap_or(f64::MAX);
    let lamina = geo.lamina_between(one, y, hi);
    match geo.rod {
        Some(r) if one.m_rod > 0.0 => {
            let (lo, rod_hi) = (r.y - 0.5 * r.length, r.y + 0.5 * r.length);
            let b = rod_hi.min(top);
            let a = lo.max(y);
            if b <= a {
                return lamina;
            }
            let m = one.m_rod * (b - a) / r.length;
            lamina + Part::rod(m, r.x, 0.5 * (a + b), r.diameter, b - a)
        }
        _ => lamina,
    }
}

/// The angle one wing spans about the nut's axis outside the nut (the
/// box of its in-plane semi-axes): on each straight edge of the outline the
/// azimuth is monotonic, so its extremes are at the ends of the parts of
/// the edge outside the box.
fn angular_width(geo: &Geometry) -> f64 {
    let [a, b, _] = geo.nut_axes();
    let outline = geo.outline_sampled(400);
    // The box's own edges belong to the nut (an outline traced round it).
    let inside = |x: f64, y: f64| x.abs() <= a * (1.0 + 1e-12) && y.abs() <= b * (1.0 + 1e-12);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let m = outline.len();
    for i in 0..m {
        let (p, q) = (outline[i], outline[(i + 1) % m]);
        let at = |t: f64| (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]));
        // Where the edge crosses the box's four lines.
        let mut ts = vec![0.0, 1.0];
        for (p0, d, c) in [
            (p[0], q[0] - p[0], a),
            (p[0], q[0] - p[0], -a),
            (p[1], q[1] - p[1], b),
            (p[1], q[1] - p[1], -b),
        ] {
            if d != 0.0 {
                let t = (c - p0) / d;
                if t > 0.0 && t < 1.0 {
                    ts.push(t);
                }
            }
        }
        ts.sort_by(f64::total_cmp);
        for w in ts.windows(2) {
            let (mx, my) = at(0.5 * (w[0] + w[1]));
            if inside(mx, my) {
                continue;
            }
            for t in [w[0], w[1]] {
                let (x, y) = at(t);
                let phi = x.atan2(y);
                lo = lo.min(phi);
                hi = hi.max(phi);
            }
        }
    }
    if hi >= lo {
        hi - lo
    } else {
        0.0
    }
}

/// MODEL §7's coning and pitch read on the axes `i, j, k` (chord, span,
/// normal) of one wing, with `down` the unit vertical, all in one frame.
pub fn coning_and_pitch(
    i: &Vector3<f64>,
    j: &Vector3<f64>,
    k: &Vector3<f64>,
    down: &Vector3<f64>,
) -> (f64, f64) {
    let beta = (-j.dot(down)).clamp(-1.0, 1.0).asin();
    let e = down.cross(j);
    let theta = e.dot(k).atan2(e.dot(i));
    (beta, theta)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_wing_is_a_rotation_and_wing_zero_carries_the_dihedral() {
        let geo = Geometry::new(&Default::default()).unwrap();
        let r = Rotor::new(
            &RotorConfig {
                wings: 3,
                dihedral_deg: 20.0,
                ..Default::default()
            },
            &geo,
        )
        .unwrap();
        for a in &r.axes {
            assert!((a.transpose() * a - Matrix3::identity()).norm() < 1e-14);
            assert!((a.determinant() - 1.0).abs() < 1e-14);
            // Every span is raised by the same dihedral.
            assert!((a.column(1).z - 20f64.to_radians().sin()).abs() < 1e-15);
        }
        // Wing 1's span is wing 0's turned by 120° about z.
        let s0 = r.axes[0].column(1);
        let s1 = r.axes[1].column(1);
        let cos = (s0.x * s1.x + s0.y * s1.y) / (s0.xy().norm() * s1.xy().norm());
        assert!((cos - (2.0 * PI / 3.0).cos()).abs() < 1e-14);
        assert!(Rotor::single().is_single());
    }

    #[test]
    fn coning_and_pitch_agree_with_the_single_wing_reading() {
        // In a lab frame with z down, the flat seed lies with k_B up:
        // i = x, j = −y, k = −z. Tilted tip-up by 10° about the chord, then
        // nose-up (trailing edge down) by 5° about the span.
        let (b, t) = (10f64.to_radians(), 5f64.to_radians());
        let i0 = Vector3::new(1.0, 0.0, 0.0);
        let j = Vector3::new(0.0, -b.cos(), -b.sin());
        let k0 = i0.cross(&j);
        assert!(k0.z < 0.0, "k points up");
        let i = i0 * t.cos() - k0 * t.sin();
        let k = i.cross(&j);
        assert!(i.z > 0.0, "the trailing edge is below the leading edge");
        let (beta, theta) = coning_and_pitch(&i, &j, &k, &Vector3::z());
        assert!((beta - b).abs() < 1e-14, "{beta}");
        assert!((theta - t).abs() < 1e-14, "{theta}");
    }
}
