//! The polar evaluation trait and the Dickinson et al. (1999) fits
//! (MODEL §5.1), with the branch-free arithmetic they are evaluated with on
//! a strip or a group of strips. Below both `polar` (which chooses among
//! the polars) and `smooth_polar` (which blends these fits into a flat
//! plate), so that neither needs the other's internals.

use crate::model::lanes::{Lanes, Real, LANES};

/// A polar evaluated from the wind components; `w2 = W_x² + W_z² > 0`.
pub trait PolarEval {
    /// `[C_L, C_D, C_m]` for the wind `(wx, wz)`.
    fn eval(&self, wx: f64, wz: f64, w2: f64) -> [f64; 3];

    /// The same for a group of [`LANES`] independent winds. Polars whose
    /// formula is branch-free override it with that formula on [`Lanes`];
    /// the others are evaluated strip by strip.
    #[inline(always)]
    fn eval_lanes(&self, wx: Lanes, wz: Lanes, w2: Lanes) -> [Lanes; 3] {
        let (x, z, q) = (wx.to_array(), wz.to_array(), w2.to_array());
        let mut out = [[0.0; LANES]; 3];
        for l in 0..LANES {
            let [cl, cd, cm] = self.eval(x[l], z[l], q[l]);
            out[0][l] = cl;
            out[1][l] = cd;
            out[2][l] = cm;
        }
        out.map(Lanes::from)
    }
}

/// Dickinson et al. (1999): `C_L = 0.225 + 1.58 sin(2.13 a − 7.20)`,
/// `C_D = 1.92 − 1.55 cos(2.04 a − 9.82)`, `a` in degrees in [0, 90],
/// extended to the circle as a symmetric flat plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dickinson1999 {
    /// Constant pitching-moment coefficient.
    pub cm: f64,
}

impl Dickinson1999 {
    /// The fits on the folded angle `a` [deg] in [0, 90]: `(C_L, C_D)`
    /// before the sign of `C_L` is applied.
    #[inline]
    pub fn fit(a_deg: f64) -> (f64, f64) {
        let cl = 0.225 + 1.58 * (2.13 * a_deg - 7.20).to_radians().sin();
        let cd = 1.92 - 1.55 * (2.04 * a_deg - 9.82).to_radians().cos();
        (cl, cd)
    }
}

impl PolarEval for Dickinson1999 {
    #[inline]
    fn eval(&self, wx: f64, wz: f64, w2: f64) -> [f64; 3] {
        dickinson_core(wx, wz, w2, self.cm)
    }

    #[inline(always)]
    fn eval_lanes(&self, wx: Lanes, wz: Lanes, w2: Lanes) -> [Lanes; 3] {
        dickinson_core(wx, wz, w2, self.cm)
    }
}

/// `sin, cos` of `c_L = 0.13·π/4 − 7.20°`, the centre of the lift fit's
/// small phase (checked against libm in the tests).
pub(crate) const DK_SIN_CL: f64 = -0.023_559_764_833_610_157;
pub(crate) const DK_COS_CL: f64 = 0.999_722_430_218_000_6;
/// `sin, cos` of `c_D = 0.04·π/4 − 9.82°`, the centre of the drag fit's.
pub(crate) const DK_SIN_CD: f64 = -0.139_518_761_239_673_7;
pub(crate) const DK_COS_CD: f64 = 0.990_219_427_835_137_4;

/// The Dickinson fits without a libm call, branch-free so the lane loop
/// vectorises. With `u = |W_x|`, `v = |W_z|` the folded angle is
/// `a = atan2(v, u)` and `cos 2a`, `sin 2a` follow exactly from `(u, v)`.
/// Then `2.13 a − 7.20° = 2a + c_L + 0.13 (a − π/4)` and
/// `2.04 a − 9.82° = 2a + c_D + 0.04 (a − π/4)`: constant phases plus
/// small angles (|·| ≤ 0.103) whose sine and cosine short Taylor series
/// give to rounding. Agrees with [`Dickinson1999::fit`] to ~1e-15 (tested).
#[inline(always)]
pub(crate) fn dickinson_core<T: Real>(wx: T, wz: T, w2: T, cm: f64) -> [T; 3] {
    use std::f64::consts::FRAC_PI_4;
    let (u, v) = (wx.abs(), wz.abs());
    let a = atan2_first_quadrant(v, u);
    let inv = T::splat(1.0) / w2;
    let cos2a = (u * u - v * v) * inv;
    let sin2a = u * 2.0 * v * inv;
    let d = a - FRAC_PI_4;
    let (sb, cb) = sin_cos_small(d * 0.13);
    let (sd, cd) = sin_cos_small_tiny(d * 0.04);
    let s_l = sin2a * DK_COS_CL + cos2a * DK_SIN_CL;
    let c_l = cos2a * DK_COS_CL - sin2a * DK_SIN_CL;
    let s_d = sin2a * DK_COS_CD + cos2a * DK_SIN_CD;
    let c_d = cos2a * DK_COS_CD - sin2a * DK_SIN_CD;
    let sin_lift = s_l * cb + c_l * sb;
    let cos_drag = c_d * cd - s_d * sd;
    let sgn = sign_of_alpha(wx, wz);
    [
        sgn * (sin_lift * 1.58 + 0.225),
        T::splat(1.92) - cos_drag * 1.55,
        T::splat(cm),
    ]
}

/// The sign of `α = atan2(W_z, W_x)` folded to the flat-plate quarter:
/// `sign W_z`, flipped past ±90°; 0 with the wind along the plate.
#[inline(always)]
pub(crate) fn sign_of_alpha<T: Real>(wx: T, wz: T) -> T {
    let (zero, one) = (T::splat(0.0), T::splat(1.0));
    let sgn = T::select(wz.gt(zero), one, zero) - T::select(wz.lt(zero), one, zero);
    T::select(wx.lt(zero), -sgn, sgn)
}

/// `atan2(v, u)` for `u, v ≥ 0`, not both zero, in [0, π/2], to rounding.
/// With `x = min/max ≤ 1`, the nearest of the centres `φ = 0°, 15°, 30°,
/// 45°` is taken out (`atan x = φ + atan((x − tan φ)/(1 + x tan φ))`, one
/// division), leaving `|y| ≤ tan 7.5°` for 10 Taylor terms (first omitted
/// term below 1e-18).
#[inline(always)]
pub fn atan2_first_quadrant<T: Real>(v: T, u: T) -> T {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_6};
    const TAN_7_5: f64 = 0.131_652_497_587_395_83;
    const TAN_22_5: f64 = 0.414_213_562_373_095_03;
    const TAN_37_5: f64 = 0.767_326_987_978_960_4;
    const TAN_15: f64 = 0.267_949_192_431_122_7;
    const TAN_30: f64 = 0.577_350_269_189_625_7;
    const PI_12: f64 = std::f64::consts::PI / 12.0;
    let (mn, mx) = (u.min(v), u.max(v));
    let pick = |a: f64, b: f64, c: f64, d: f64| {
        let (a, b, c, d) = (T::splat(a), T::splat(b), T::splat(c), T::splat(d));
        T::select(
            mn.gt(mx * TAN_37_5),
            a,
            T::select(
                mn.gt(mx * TAN_22_5),
                b,
                T::select(mn.gt(mx * TAN_7_5), c, d),
            ),
        )
    };
    let t = pick(1.0, TAN_30, TAN_15, 0.0);
    let phi = pick(FRAC_PI_4, FRAC_PI_6, PI_12, 0.0);
    let y = (mn - t * mx) / (mx + t * mn);
    let at = phi + y * atan_series(y * y);
    T::select(v.gt(u), T::splat(FRAC_PI_2) - at, at)
}

/// `atan(y)/y = Σ (−y²)^k/(2k+1)`, k = 0..9, for `|y| ≤ tan 7.5°`.
#[inline(always)]
pub(crate) fn atan_series<T: Real>(z: T) -> T {
    const C: [f64; 10] = [
        1.0,
        -1.0 / 3.0,
        1.0 / 5.0,
        -1.0 / 7.0,
        1.0 / 9.0,
        -1.0 / 11.0,
        1.0 / 13.0,
        -1.0 / 15.0,
        1.0 / 17.0,
        -1.0 / 19.0,
    ];
    horner(z, &C)
}

/// `(sin x, cos x)` for `|x| ≤ 0.103` by Taylor series to `x⁹`/`x¹⁰`
/// (first omitted terms below 1e-18).
#[inline(always)]
pub(crate) fn sin_cos_small<T: Real>(x: T) -> (T, T) {
    let z = x * x;
    let s = x * horner(
        z,
        &[1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0],
    );
    let c = horner(
        z,
        &[
            1.0,
            -0.5,
            1.0 / 24.0,
            -1.0 / 720.0,
            1.0 / 40_320.0,
            -1.0 / 3_628_800.0,
        ],
    );
    (s, c)
}

/// `(sin x, cos x)` for `|x| ≤ 0.032` by Taylor series to `x⁷`/`x⁸`
/// (first omitted terms below 1e-19).
#[inline(always)]
pub(crate) fn sin_cos_small_tiny<T: Real>(x: T) -> (T, T) {
    let z = x * x;
    let s = x * horner(z, &[1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0]);
    let c = horner(z, &[1.0, -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40_320.0]);
    (s, c)
}

/// `Σ c_k z^k` by Horner's rule with fused steps.
#[inline(always)]
pub(crate) fn horner<T: Real, const K: usize>(z: T, c: &[f64; K]) -> T {
    let mut p = T::splat(c[K - 1]);
    for &ck in c[..K - 1].iter().rev() {
        p = z.fma(p, T::splat(ck));
    }
    p
}
