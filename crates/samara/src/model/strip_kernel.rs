//! The strip loop's arithmetic on one lane group, and a rotor's strips laid
//! out flat: every strip of every piece of every wing in one array, each
//! carrying its own piece's frame, so that a spine of many short pieces is
//! not padded to lane groups piece by piece (MODEL §15.1).
//!
//! Below `aero.rs`, which chooses between the pieces' own loops and the
//! flat one; uses only `lanes`, `polar` and `strips`.

use crate::model::lanes::{load, Lanes, Real, LANES};
use crate::model::polar::PolarEval;
use crate::model::strips::Strips;
use nalgebra::{Matrix3, Vector3};

/// The strip data of one lane group, in its piece's frame.
#[derive(Clone, Copy)]
pub struct StripGroup {
    /// Quarter-chord `x` from the piece's origin [c].
    pub rx: Lanes,
    /// Quarter-chord `y` from the piece's origin [c].
    pub ry: Lanes,
    /// The `x` of the chord point of the angle of attack [c].
    pub rk: Lanes,
    /// `½ c Δy`.
    pub kf: Lanes,
    /// `½ c² Δy`.
    pub km: Lanes,
}

impl StripGroup {
    /// The group of the strips `j .. j + LANES` of the arrays `rx, ry, rk,
    /// kf, km` (`rk` read only with `SPLIT`; else it is `rx`).
    #[inline(always)]
    pub fn at<const SPLIT: bool>(a: [&[f64]; 5], j: usize) -> StripGroup {
        let at = |v: &[f64]| load(&v[j..j + LANES]);
        let rx = at(a[0]);
        StripGroup {
            rx,
            ry: at(a[1]),
            rk: if SPLIT { at(a[2]) } else { rx },
            kf: at(a[3]),
            km: at(a[4]),
        }
    }
}

/// Force x, z and moment x, y, z (in the piece's frame, about its origin)
/// of one group for the motion `[u_x, u_z, ω_x, ω_y, ω_z]` of each lane's
/// piece. With `SPLIT` the coefficients are read at the wind of the chord
/// point `rk` and act along the quarter chord's wind, with the pitch
/// term's moment (MODEL §15.3).
#[inline(always)]
pub fn group_loads<P: PolarEval, const SPLIT: bool>(
    g: &StripGroup,
    polar: &P,
    motion: &[Lanes; 5],
) -> [Lanes; 5] {
    let [ux, uz, wx, wy, wz] = *motion;
    let (zero, one) = (Lanes::splat(0.0), Lanes::splat(1.0));
    let StripGroup { rx, ry, rk, kf, km } = *g;
    let wind_x = -(ux - wz * ry);
    let wind_z = -(uz + wx * ry - wy * rx);
    let w2 = wind_x * wind_x + wind_z * wind_z;
    let (wind_zk, w2k) = if SPLIT {
        let zk = -(uz + wx * ry - wy * rk);
        (zk, wind_x * wind_x + zk * zk)
    } else {
        (wind_z, w2)
    };
    let calm = w2k.eq(zero);
    let [cl, cd, cm] = polar.eval_lanes(
        Lanes::select(calm, one, wind_x),
        Lanes::select(calm, zero, wind_zk),
        Lanes::select(calm, one, w2k),
    );
    let wm = w2.sqrt();
    let k = kf * wm;
    let fx = k * (cd * wind_x - cl * wind_z);
    let fz = k * (cl * wind_x + cd * wind_z);
    // The pitch term's own moment about the quarter chord (MODEL §15.3):
    // `C_m = −(π/4) Δw/|W|`, `Δw` the normal wind's rise to `rk`.
    let my = if SPLIT {
        km * (w2 * cm - Lanes::splat(std::f64::consts::FRAC_PI_4) * (wind_zk - wind_z) * wm)
    } else {
        km * w2 * cm
    };
    [fx, fz, ry * fz, my - rx * fz, -(ry * fx)]
}

/// A rotor's strips in one array, each with its piece's axes (columns, in
/// B) and origin (relative to G, in B), padded once to whole lane groups
/// with strips that carry no load.
#[derive(Debug, Clone, PartialEq)]
pub struct FlatStrips {
    rx: Vec<f64>,
    ry: Vec<f64>,
    rk: Vec<f64>,
    kf: Vec<f64>,
    km: Vec<f64>,
    /// `axes[3c + r]`: row `r` of column `c` of each strip's piece axes.
    axes: [Vec<f64>; 9],
    origin: [Vec<f64>; 3],
    split: bool,
}

impl FlatStrips {
    /// The strips of the pieces `(axes, origin, strips)`.
    pub fn new<'a>(
        pieces: impl IntoIterator<Item = (&'a Matrix3<f64>, &'a Vector3<f64>, &'a Strips)>,
    ) -> FlatStrips {
        let mut f = FlatStrips {
            rx: Vec::new(),
            ry: Vec::new(),
            rk: Vec::new(),
            kf: Vec::new(),
            km: Vec::new(),
            axes: Default::default(),
            origin: Default::default(),
            split: false,
        };
        for (axes, origin, s) in pieces {
            f.split |= s.split;
            for j in 0..s.n {
                f.rx.push(s.rx[j]);
                f.ry.push(s.ry[j]);
                f.rk.push(s.rk[j]);
                f.kf.push(s.kf[j]);
                f.km.push(s.km[j]);
                for (k, a) in f.axes.iter_mut().enumerate() {
                    a.push(axes[(k % 3, k / 3)]);
                }
                for (k, o) in f.origin.iter_mut().enumerate() {
                    o.push(origin[k]);
                }
            }
        }
        while !f.kf.len().is_multiple_of(LANES) || f.kf.is_empty() {
            for v in [&mut f.rx, &mut f.ry, &mut f.rk, &mut f.kf, &mut f.km] {
                v.push(0.0);
            }
            for v in f.axes.iter_mut().chain(f.origin.iter_mut()) {
                v.push(0.0);
            }
        }
        f
    }

    /// Whether laying out `pieces` flat pays: their pieces padded one by
    /// one to lane groups hold over a quarter more load points than their
    /// strips padded once.
    pub fn pays<'a>(pieces: impl IntoIterator<Item = &'a Strips>) -> bool {
        let (padded, strips) = pieces
            .into_iter()
            .fold((0, 0), |(p, n), s| (p + s.kf.len(), n + s.n));
        4 * padded > 5 * strips.div_ceil(LANES).max(1) * LANES
    }

    /// Force and moment about G (in B) of every strip for the motion `u`,
    /// `w` of G relative to the air, in B.
    pub fn loads<P: PolarEval>(
        &self,
        polar: &P,
        u: &Vector3<f64>,
        w: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        if self.split {
            self.loads_as::<P, true>(polar, u, w)
        } else {
            self.loads_as::<P, false>(polar, u, w)
        }
    }

    #[inline(always)]
    fn loads_as<P: PolarEval, const SPLIT: bool>(
        &self,
        polar: &P,
        u: &Vector3<f64>,
        w: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let [ux, uy, uz, wx, wy, wz] = [u.x, u.y, u.z, w.x, w.y, w.z].map(Lanes::splat);
        let mut acc = [Lanes::splat(0.0); 6];
        for j in (0..self.kf.len()).step_by(LANES) {
            let at = |a: &[f64]| load(&a[j..j + LANES]);
            let r = |k: usize| at(&self.axes[k]);
            let (r00, r10, r20) = (r(0), r(1), r(2));
            let (r01, r11, r21) = (r(3), r(4), r(5));
            let (r02, r12, r22) = (r(6), r(7), r(8));
            let (ox, oy, oz) = (
                at(&self.origin[0]),
                at(&self.origin[1]),
                at(&self.origin[2]),
            );
            // The piece origin's velocity, u + ω × o, into the piece's frame.
            let (uox, uoy, uoz) = (
                ux + (wy * oz - wz * oy),
                uy + (wz * ox - wx * oz),
                uz + (wx * oy - wy * ox),
            );
            let motion = [
                r00 * uox + r10 * uoy + r20 * uoz,
                r02 * uox + r12 * uoy + r22 * uoz,
                r00 * wx + r10 * wy + r20 * wz,
                r01 * wx + r11 * wy + r21 * wz,
                r02 * wx + r12 * wy + r22 * wz,
            ];
            let g = StripGroup::at::<SPLIT>([&self.rx, &self.ry, &self.rk, &self.kf, &self.km], j);
            let [fx, fz, mx, my, mz] = group_loads::<P, SPLIT>(&g, polar, &motion);
            // Back into B: F = R (f_x, 0, f_z), M = R m + o × F.
            let (fbx, fby, fbz) = (
                r00 * fx + r02 * fz,
                r10 * fx + r12 * fz,
                r20 * fx + r22 * fz,
            );
            let sum = [
                fbx,
                fby,
                fbz,
                r00 * mx + r01 * my + r02 * mz + (oy * fbz - oz * fby),
                r10 * mx + r11 * my + r12 * mz + (oz * fbx - ox * fbz),
                r20 * mx + r21 * my + r22 * mz + (ox * fby - oy * fbx),
            ];
            for (a, v) in acc.iter_mut().zip(sum) {
                *a += v;
            }
        }
        let total = |q: usize| acc[q].to_array().into_iter().sum::<f64>();
        (
            Vector3::new(total(0), total(1), total(2)),
            Vector3::new(total(3), total(4), total(5)),
        )
    }
}
