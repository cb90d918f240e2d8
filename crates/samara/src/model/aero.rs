//! Stage 3: blade-element aerodynamics on span strips (MODEL §5).
//!
//! The strips are laid out once per seed; a load evaluation is one pass over
//! flat arrays with no allocation. All vectors are in the body frame B
//! (origin at G, axes parallel to C).
//!
//! One frame convention holds whatever the number of wings: the wing's
//! strips ([`Aero::strips`]) are laid out in C, from the nut centre; the
//! loads are taken on rigid pieces ([`Wings`]), each with its own strips
//! measured from its own origin in its own axes, and each piece's origin
//! and axes given relative to G in B. One flat wing is one piece whose
//! origin is G and whose axes are B's; a rotor's pieces are its wings and
//! their parts beyond a fold, with origins at the nut centre or a hinge.
//! A term that needs the CG is given it explicitly (`TermBuild::cg_c`).

use crate::config::AeroConfig;
use crate::error::Result;
use crate::model::geometry::Geometry;
use crate::model::polar::{Polar, PolarEval};
use crate::model::strip_kernel::{self, FlatStrips, StripGroup};
use crate::model::terms::{InflowState, Terms, TipLoss};
use nalgebra::{Matrix3, Vector3};

pub use crate::model::strips::{gauss_legendre, Loads, Strips, MAX_STRIPS};

use crate::model::lanes::{Lanes, LANES};

pub use crate::model::strip_detail::{DetailSink, NoDetails, StripDetail};

/// The aerodynamic model of a seed: strips, polar and the optional terms.
#[derive(Debug, Clone, PartialEq)]
pub struct Aero {
    /// The wing's strips in C, measured from the nut centre (the C origin):
    /// its stations, chords and areas, which the terms and the details
    /// read. The loads are taken on [`Aero::wings`].
    pub strips: Strips,
    /// The polar.
    pub polar: Polar,
    /// False: no aerodynamic loads (vacuum), for physics checks.
    pub enabled: bool,
    /// False: the wing strips carry no load while the other terms act (for
    /// checks of a term alone).
    pub wing: bool,
    /// The optional terms of MODEL §11.
    pub terms: Terms,
    /// The rigid pieces the loads are taken on: one at G for one flat wing,
    /// a rotor's wings and their folded parts (MODEL §14).
    pub wings: Wings,
    /// The polar's drag scale and angle shift, when not the identity.
    pub adjust: Option<Adjust>,
}

/// Where the copies of the wing sit, as the loads need it: every rigid
/// piece of every wing (MODEL §14) and the strips each carries.
#[derive(Debug, Clone, PartialEq)]
pub struct Wings {
    /// The pieces, wing by wing (a folded wing's part beyond the fold after
    /// the rest of it).
    pub panels: Vec<WingPanel>,
    /// The strips of a piece, measured from its origin in its own frame:
    /// the whole wing, or the parts before and beyond the fold.
    pub parts: Vec<Strips>,
    /// Every piece's strips in one array, when padding the pieces to lane
    /// groups one by one would cost more than a quarter more strips (a
    /// spine of many short pieces): the grouped loop then runs over it.
    pub flat: Option<FlatStrips>,
    /// True for one flat wing: a single piece whose origin is G and whose
    /// axes are B's, so the loads take its strips with no transform.
    pub at_g: bool,
}

impl Wings {
    /// One flat wing: its `strips`, measured from G, as the one piece.
    pub fn at_g(strips: Strips) -> Wings {
        Wings {
            panels: vec![WingPanel {
                wing: 0,
                axes: Matrix3::identity(),
                origin: Vector3::zeros(),
                part: 0,
            }],
            parts: vec![strips],
            flat: None,
            at_g: true,
        }
    }

    /// Every load point of every piece, piece by piece: the piece, its
    /// strips and the point's index in them (its quarter chord, relative
    /// to G in B, is `origin + axes · strips.r(j)`).
    pub fn points(&self) -> impl Iterator<Item = (&WingPanel, &Strips, usize)> {
        self.panels.iter().flat_map(move |pn| {
            let s = &self.parts[pn.part];
            (0..s.n).map(move |j| (pn, s, j))
        })
    }

    /// The one flat wing's strips, measured from G (`None` on a rotor).
    pub fn single(&self) -> Option<&Strips> {
        self.at_g.then(|| &self.parts[0])
    }
}

/// One rigid piece of a rotor as the loads see it.
#[derive(Debug, Clone, PartialEq)]
pub struct WingPanel {
    /// The wing it belongs to.
    pub wing: usize,
    /// Its axes (chord, span, normal) as columns, in B.
    pub axes: Matrix3<f64>,
    /// Its origin relative to G, in B [c].
    pub origin: Vector3<f64>,
    /// Which of [`Wings::parts`] it carries.
    pub part: usize,
}

/// Dispatches a strip loop on the polar type, so each is monomorphised.
/// With a drag scale or an angle shift (MODEL §15.4), the polar is taken
/// through [`Adjusted`].
macro_rules! with_polar {
    ($aero:expr, $p:ident => $body:expr) => {
        match ($aero.adjust, &$aero.polar) {
            (None, Polar::Dickinson1999($p)) => $body,
            (None, Polar::Dickinson1999Smooth($p)) => $body,
            (None, Polar::Sinusoidal($p)) => $body,
            (None, Polar::Table($p)) => $body,
            (Some(a), Polar::Dickinson1999(q)) => {
                let $p = &a.on(q);
                $body
            }
            (Some(a), Polar::Dickinson1999Smooth(q)) => {
                let $p = &a.on(q);
                $body
            }
            (Some(a), Polar::Sinusoidal(q)) => {
                let $p = &a.on(q);
                $body
            }
            (Some(a), Polar::Table(q)) => {
                let $p = &a.on(q);
                $body
            }
        }
    };
}

/// A polar's drag scale `k_D` and angle shift `Δα` (MODEL §15.4): the
/// coefficients are read at the wind turned by `Δα` (so `C(α + Δα)`; `|W|`
/// is unchanged) and the drag multiplied by `k_D`. The force still acts
/// along and across the strip's own wind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adjust {
    /// `cos Δα`, `sin Δα`.
    pub cos: f64,
    /// `sin Δα`.
    pub sin: f64,
    /// `k_D`.
    pub drag_scale: f64,
    /// Added to `C_m`: the camber's `−π h/c`.
    pub cm: f64,
}

impl Adjust {
    /// The adjustment of a configuration; `None` when it changes nothing.
    /// The angle is `Δα + 2h/c`: the shift and thin-aerofoil theory's
    /// zero-lift angle of the camber `h/c` (MODEL §15.4).
    pub fn of(cfg: &AeroConfig) -> Option<Adjust> {
        (cfg.drag_scale != 1.0 || cfg.alpha_shift_deg != 0.0 || cfg.camber != 0.0).then(|| {
            let shift = cfg.alpha_shift_deg.to_radians() + 2.0 * cfg.camber;
            let (sin, cos) = shift.sin_cos();
            Adjust {
                cos,
                sin,
                drag_scale: cfg.drag_scale,
                cm: -std::f64::consts::PI * cfg.camber,
            }
        })
    }

    fn on<P: PolarEval>(self, inner: &P) -> Adjusted<'_, P> {
        Adjusted { inner, a: self }
    }
}

/// A polar seen through an [`Adjust`].
pub struct Adjusted<'a, P> {
    inner: &'a P,
    a: Adjust,
}

impl<P: PolarEval> PolarEval for Adjusted<'_, P> {
    #[inline]
    fn eval(&self, wx: f64, wz: f64, w2: f64) -> [f64; 3] {
        let (c, s) = (self.a.cos, self.a.sin);
        let [cl, cd, cm] = self.inner.eval(wx * c - wz * s, wx * s + wz * c, w2);
        [cl, self.a.drag_scale * cd, cm + self.a.cm]
    }

    #[inline(always)]
    fn eval_lanes(&self, wx: Lanes, wz: Lanes, w2: Lanes) -> [Lanes; 3] {
        let (c, s) = (Lanes::splat(self.a.cos), Lanes::splat(self.a.sin));
        let [cl, cd, cm] = self.inner.eval_lanes(wx * c - wz * s, wx * s + wz * c, w2);
        [
            cl,
            Lanes::splat(self.a.drag_scale) * cd,
            cm + Lanes::splat(self.a.cm),
        ]
    }
}

impl Aero {
    /// Builds strips, polar and terms from the configuration.
    pub fn new(geo: &Geometry, cg_c: &Vector3<f64>, cfg: &AeroConfig) -> Result<Aero> {
        let rotor = &geo.rotor;
        let mut strips = Strips::with_rule(geo, &Vector3::zeros(), cfg.strips, cfg.strip_rule)?;
        if cfg.kinematics == crate::config::Kinematics::ThreeQuarterChord {
            strips.at_three_quarter_chord();
        }
        let wings = if rotor.is_single() {
            // One piece whose origin is G itself, with B's axes.
            Wings::at_g(strips.measured_from(cg_c))
        } else {
            let parts = strips.split_at_stations(&rotor.stations());
            let panels = rotor
                .panels()
                .into_iter()
                .map(|p| WingPanel {
                    wing: p.wing,
                    axes: p.axes,
                    origin: p.origin - cg_c,
                    part: p.piece,
                })
                .collect::<Vec<_>>();
            let flat = FlatStrips::pays(panels.iter().map(|p| &parts[p.part])).then(|| {
                FlatStrips::new(panels.iter().map(|p| (&p.axes, &p.origin, &parts[p.part])))
            });
            Wings {
                panels,
                parts,
                flat,
                at_g: false,
            }
        };
        // A rotor's inflow disk is swept by the outermost of its strips:
        // the disk radius is the largest distance from the spin axis of
        // their load points and of the wing tips (the one wing's disk).
        let rotor_points = (!wings.at_g).then(|| {
            let (tx, ty) = geo.tip();
            let tips = (0..rotor.wings).map(|k| rotor.place(k, Vector3::new(tx, ty, 0.0)) - cg_c);
            wings
                .points()
                .filter(|(_, s, j)| s.chord[*j] > 0.0)
                .map(|(pn, s, j)| pn.origin + pn.axes * s.r(j))
                .chain(tips)
                .collect()
        });
        let terms = Terms::new(geo, cg_c, &strips, cfg, rotor_points);
        Ok(Aero {
            strips,
            polar: Polar::from_config(cfg)?,
            enabled: cfg.enabled,
            wing: true,
            terms,
            wings,
            adjust: Adjust::of(cfg),
        })
    }

    /// Total loads for the CG velocity `u_b` relative to the ambient air,
    /// the angular velocity `omega_b` and the unit gravity direction
    /// `down_b` (which only the inflow's disk orientation needs), all in B:
    /// [`Aero::evaluate`] without details, one flat wing without terms
    /// going straight to the grouped strip loop.
    #[inline]
    pub fn loads(
        &self,
        u_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        down_b: &Vector3<f64>,
    ) -> Loads {
        if self.enabled && self.wings.at_g && !self.terms.any() {
            return self.wing_pass(u_b, omega_b, None, &mut NoDetails);
        }
        self.evaluate(u_b, omega_b, down_b, &mut NoDetails).0
    }

    /// [`Aero::evaluate`] into a list: total loads plus what every strip
    /// sees (`out` is cleared and filled) and the solved inflow when it is
    /// on.
    pub fn loads_detailed(
        &self,
        u_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        down_b: &Vector3<f64>,
        out: &mut Vec<StripDetail>,
    ) -> (Loads, Option<InflowState>) {
        self.evaluate(u_b, omega_b, down_b, out)
    }

    /// The one load evaluation, for one wing and a rotor alike (MODEL §5,
    /// §11, §14.3): the wings' strips (each rigid piece in its own frame,
    /// summed about G in B), at the wind of the solved momentum inflow when
    /// it is on, then the additive terms ([`crate::model::terms::added_kinds`];
    /// on a rotor only those laid out for one). What each strip sees goes
    /// to `details` (cleared first; a rotor's are wing 0's), in one more
    /// pass at the solved inflow.
    pub fn evaluate<D: DetailSink>(
        &self,
        u_b: &Vector3<f64>,
        omega_b: &Vector3<f64>,
        down_b: &Vector3<f64>,
        details: &mut D,
    ) -> (Loads, Option<InflowState>) {
        details.clear();
        if !self.enabled {
            self.blank_details(details);
            return (Loads::default(), None);
        }
        let (u, w) = (u_b, omega_b);
        let (mut loads, inflow, u_wing) = match &self.terms.inflow {
            None => (self.wing_pass(u, w, None, details), None, *u),
            Some(m) => {
                let tip_loss = m.tip_loss;
                let (l, st) = m.solve(u, w, down_b, |ue, disk| {
                    let tip = (tip_loss && disk.r_d.is_finite()).then_some(disk);
                    self.wing_pass(ue, w, tip, &mut NoDetails)
                });
                let u_wing = u + st.v_i * st.n_hat;
                let l = if D::WANTED {
                    let disk = m.disk_of(&st);
                    let tip = (tip_loss && st.r_d > 0.0).then_some(&disk);
                    self.wing_pass(&u_wing, w, tip, details)
                } else {
                    l
                };
                (l, (st.omega > 0.0).then_some(st), u_wing)
            }
        };
        let rotor = !self.wings.at_g;
        for (term, for_rotors) in &self.terms.added {
            if !rotor || *for_rotors {
                term.add(u, &u_wing, w, &mut loads);
            }
        }
        (loads, inflow)
    }

    /// The wing strips alone (one wing, or a rotor's pieces) at the motion
    /// `u`, `w` relative to the air they see, with an optional tip loss.
    #[inline]
    fn wing_pass<D: DetailSink>(
        &self,
        u: &Vector3<f64>,
        w: &Vector3<f64>,
        tip: Option<&TipLoss>,
        details: &mut D,
    ) -> Loads {
        details.clear();
        if !self.wing {
            self.blank_details(details);
            return Loads::default();
        }
        match self.wings.single() {
            None => self.rotor_wings(&self.wings, u, w, tip, details),
            Some(s) if D::WANTED => with_polar!(self, p => accumulate(s, p, u, w, tip, details)),
            Some(s) => self.wing_loads(s, u, w, tip),
        }
    }

    /// The wing strips of a rotor alone at the nut-centre-and-G motion
    /// `u`, `w` (relative to the air the wings see), with an optional tip
    /// loss (given in B); details are wing 0's.
    fn rotor_wings<D: DetailSink>(
        &self,
        wings: &Wings,
        u: &Vector3<f64>,
        w: &Vector3<f64>,
        tip: Option<&TipLoss>,
        details: &mut D,
    ) -> Loads {
        let mut total = Loads::default();
        if let (Some(flat), false, None) = (&wings.flat, D::WANTED, tip) {
            let (force, moment) = with_polar!(self, p => flat.loads(p, u, w));
            return Loads { force, moment };
        }
        for pn in &wings.panels {
            let r = &pn.axes;
            let u_o = u + w.cross(&pn.origin);
            let (uk, wk) = (r.tr_mul(&u_o), r.tr_mul(w));
            let s = &wings.parts[pn.part];
            let local = tip.map(|t| t.in_frame(r, &pn.origin));
            let l = if pn.wing == 0 && D::WANTED {
                let from = details.held();
                let l = with_polar!(self, p => accumulate(s, p, &uk, &wk, local.as_ref(), details));
                details.turn_from(from, r);
                l
            } else if let Some(t) = &local {
                with_polar!(self, p => accumulate(s, p, &uk, &wk, Some(t), &mut NoDetails))
            } else {
                with_polar!(self, p => accumulate_lanes(s, p, &uk, &wk))
            };
            let f = r * l.force;
            total.force += f;
            total.moment += r * l.moment + pn.origin.cross(&f);
        }
        total
    }

    /// Details of strips that carry no load.
    fn blank_details<D: DetailSink>(&self, out: &mut D) {
        if !D::WANTED {
            return;
        }
        for j in 0..self.strips.n {
            out.push(StripDetail {
                y_c: self.strips.y_c[j],
                chord: self.strips.chord[j],
                tip_factor: 1.0,
                ..Default::default()
            });
        }
    }

    /// One flat wing's strips `s` (measured from G) alone at the CG
    /// velocity `u` relative to the air the wing sees, with an optional
    /// tip loss.
    #[inline]
    fn wing_loads(
        &self,
        s: &Strips,
        u: &Vector3<f64>,
        w: &Vector3<f64>,
        tip: Option<&TipLoss>,
    ) -> Loads {
        match tip {
            None => with_polar!(self, p => accumulate_lanes(s, p, u, w)),
            Some(t) => with_polar!(self, p => accumulate(s, p, u, w, Some(t), &mut NoDetails)),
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
    if s.split {
        accumulate_lanes_as::<P, true>(s, polar, u, w)
    } else {
        accumulate_lanes_as::<P, false>(s, polar, u, w)
    }
}

/// [`accumulate_lanes`] with the chord point of the angle of attack apart
/// from the force's (`SPLIT`) or the same.
#[inline(always)]
fn accumulate_lanes_as<P: PolarEval, const SPLIT: bool>(
    s: &Strips,
    polar: &P,
    u: &Vector3<f64>,
    w: &Vector3<f64>,
) -> Loads {
    let motion = [u.x, u.z, w.x, w.y, w.z].map(Lanes::splat);
    let add = |acc: &mut [Lanes; 5], g: [Lanes; 5]| {
        for (a, g) in acc.iter_mut().zip(g) {
            *a += g;
        }
    };
    // Two accumulators, even and odd groups: independent work for the
    // out-of-order core, and partial sums over strips `j mod 2·LANES`.
    let zero = Lanes::splat(0.0);
    let (mut even, mut odd) = ([zero; 5], [zero; 5]);
    let n = s.kf.len();
    let mut j = 0;
    while j + 2 * LANES <= n {
        add(&mut even, strip_group::<P, SPLIT>(s, polar, &motion, j));
        add(
            &mut odd,
            strip_group::<P, SPLIT>(s, polar, &motion, j + LANES),
        );
        j += 2 * LANES;
    }
    if j < n {
        add(&mut even, strip_group::<P, SPLIT>(s, polar, &motion, j));
    }
    let sum = |q: usize| {
        even[q]
            .to_array()
            .into_iter()
            .chain(odd[q].to_array())
            .sum::<f64>()
    };
    Loads {
        force: Vector3::new(sum(0), 0.0, sum(1)),
        moment: Vector3::new(sum(2), sum(3), sum(4)),
    }
}

/// Force x, z and moment x, y, z of the strips `j .. j + LANES`, for the
/// motion `[u_x, u_z, ω_x, ω_y, ω_z]` (each in every lane). With `SPLIT`
/// the coefficients are read at the wind of the chord point `rk` and act
/// along the quarter chord's wind (MODEL §15.3).
#[inline(always)]
fn strip_group<P: PolarEval, const SPLIT: bool>(
    s: &Strips,
    polar: &P,
    motion: &[Lanes; 5],
    j: usize,
) -> [Lanes; 5] {
    let group = StripGroup::at::<SPLIT>([&s.rx, &s.ry, &s.rk, &s.kf, &s.km], j);
    strip_kernel::group_loads::<P, SPLIT>(&group, polar, motion)
}

/// The reference strip loop (one strip at a time, with per-strip detail),
/// monomorphised per polar. With `r_j = (rx, ry, 0)`:
/// `v = u + ω × r`, spanwise part dropped; `W = −v`;
/// `f = ½ c Δy |W| [C_L (−W_z, 0, W_x) + C_D (W_x, 0, W_z)]`;
/// `r × f = (ry f_z, −rx f_z, −ry f_x)`; `m = ½ |W|² c² Δy C_m ŷ`.
#[inline(always)]
fn accumulate<P: PolarEval, D: DetailSink>(
    s: &Strips,
    polar: &P,
    u: &Vector3<f64>,
    w: &Vector3<f64>,
    tip: Option<&TipLoss>,
    detail: &mut D,
) -> Loads {
    let (ux, uz) = (u.x, u.z);
    let (wx, wy, wz) = (w.x, w.y, w.z);
    let (mut fx_t, mut fz_t, mut mx_t, mut my_t, mut mz_t) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for j in 0..s.n {
        let (rx, ry) = (s.rx[j], s.ry[j]);
        let wind_x = -(ux - wz * ry);
        let wind_z = -(uz + wx * ry - wy * rx);
        let w2 = wind_x * wind_x + wind_z * wind_z;
        // The wind whose angle the coefficients are read at (MODEL §15.3).
        let (wind_zk, w2k) = if s.split {
            let zk = -(uz + wx * ry - wy * s.rk[j]);
            (zk, wind_x * wind_x + zk * zk)
        } else {
            (wind_z, w2)
        };
        if w2 == 0.0 {
            if D::WANTED {
                detail.push(StripDetail {
                    y_c: s.y_c[j],
                    chord: s.chord[j],
                    tip_factor: 1.0,
                    ..Default::default()
                });
            }
            continue;
        }
        let wmag = w2.sqrt();
        // (A strip calm at `rk` but not at its quarter chord takes the
        // coefficients of a chordwise wind, as the grouped loop does.)
        let [cl, cd, cm] = if w2k == 0.0 {
            polar.eval(1.0, 0.0, 1.0)
        } else {
            polar.eval(wind_x, wind_zk, w2k)
        };
        let tip_factor = match tip {
            Some(t) => t.factor(&s.r(j), &Vector3::new(wind_x, 0.0, wind_z)),
            None => 1.0,
        };
        let (cl, cd) = (tip_factor * cl, tip_factor * cd);
        let cm = if s.split {
            cm - std::f64::consts::FRAC_PI_4 * (wind_zk - wind_z) / wmag
        } else {
            cm
        };
        let k = s.kf[j] * wmag;
        let fx = k * (cd * wind_x - cl * wind_z);
        let fz = k * (cl * wind_x + cd * wind_z);
        let my = s.km[j] * w2 * cm;
        fx_t += fx;
        fz_t += fz;
        mx_t += ry * fz;
        my_t += my - rx * fz;
        mz_t -= ry * fx;
        if D::WANTED {
            detail.push(StripDetail {
                y_c: s.y_c[j],
                chord: s.chord[j],
                alpha: wind_zk.atan2(wind_x),
                cl,
                cd,
                cm,
                q: 0.5 * w2,
                force: Vector3::new(fx, 0.0, fz),
                pitch_moment: my,
                tip_factor,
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
        let l = aero.loads(&Vector3::zeros(), &Vector3::zeros(), &Vector3::z());
        assert_eq!(l, Loads::default());
        let mut d = Vec::new();
        let l = aero
            .loads_detailed(&Vector3::zeros(), &Vector3::zeros(), &Vector3::z(), &mut d)
            .0;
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
        let l = aero
            .loads_detailed(
                &Vector3::zeros(),
                &Vector3::new(0.0, 0.0, 2.0),
                &Vector3::z(),
                &mut d,
            )
            .0;
        assert!(d.iter().all(|s| s.cl.abs() < 1e-12));
        assert!(l.moment.z < 0.0);
        assert!(l.force.z.abs() < 1e-12);
    }

    #[test]
    fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
        for n in [1, 2, 5, 16] {
            let (x, w) = gauss_legendre(n);
            for d in 0..2 * n {
                let got: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(d as i32)).sum();
                let want = if d % 2 == 0 {
                    2.0 / (d as f64 + 1.0)
                } else {
                    0.0
                };
                assert!(
                    (got - want).abs() < 1e-14,
                    "n {n} degree {d}: {got} vs {want}"
                );
            }
        }
        // The 2-point rule's nodes are ±1/√3.
        let (x, _) = gauss_legendre(2);
        assert!((x[1].abs() - 3f64.sqrt().recip()).abs() < 1e-15);
    }

    #[test]
    fn strip_count_is_validated() {
        let geo = Geometry::new(&GeometryConfig::default()).unwrap();
        let e = Strips::new(&geo, &Vector3::zeros(), 0).unwrap_err();
        assert!(e.to_string().starts_with("aero.strips = 0"));
    }
}
