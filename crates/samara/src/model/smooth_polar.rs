//! `dickinson1999-smooth`: the Dickinson, Lehmann & Sane (1999) revolving-wing
//! fits where they were measured, blended into the flat-plate normal-force
//! law near 0° and 90° so that the full-circle polar is continuous with a
//! continuous first derivative.
//!
//! The folded fits of `dickinson1999` jump where the fold meets itself:
//! `C_L` is 0.027 at 0⁺ but must be odd about 0°, and 0.101 at 90⁻ but must
//! be odd about 90°, while `C_D` has a non-zero slope at both ends although
//! it is even about them. A flat plate whose force is normal to it,
//! `C_N = C_N,max sin α` over a base drag `C_D,0`, has none of these
//! faults: `C_L = C_N cos α = (C_N,max/2) sin 2α` and `C_D = C_D,0 +
//! C_N sin α = C_D,0 + (C_N,max/2)(1 − cos 2α)`. Its two constants are
//! taken from the fits themselves, `C_D,0 = C_D(0°) = 0.3927` and
//! `C_D,0 + C_N,max = C_D(90°) = 3.4609`, so that the plate and the fits
//! agree in drag at both ends. On the folded angle `a ∈ [0°, 90°]` the
//! polar is `w(a) · fit + (1 − w(a)) · plate`, with the weight a cubic
//! smoothstep `3s² − 2s³` that rises from 0 to 1 over the first
//! [`BLEND_DEG`] and falls back over the last: the weight and its slope
//! vanish at both ends (so the plate's symmetries carry over) and the
//! fits are used unchanged in [10°, 80°].

use crate::model::dickinson::{
    atan2_first_quadrant, dickinson_core, sign_of_alpha, Dickinson1999, PolarEval,
};
use crate::model::lanes::{Lanes, Real};

/// Width of each blend zone [deg].
pub const BLEND_DEG: f64 = 10.0;

/// The smooth Dickinson polar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dickinson1999Smooth {
    /// Constant pitching-moment coefficient.
    pub cm: f64,
    /// `C_N,max / 2` of the flat plate.
    half_cn: f64,
    /// `C_D,0` of the flat plate.
    cd0: f64,
}

impl Dickinson1999Smooth {
    /// The polar with the pitching-moment coefficient `cm`.
    pub fn new(cm: f64) -> Self {
        let (_, cd0) = Dickinson1999::fit(0.0);
        let (_, cd90) = Dickinson1999::fit(90.0);
        Dickinson1999Smooth {
            cm,
            half_cn: 0.5 * (cd90 - cd0),
            cd0,
        }
    }

    /// The flat plate's `(C_L, C_D)` at the folded angle `a` [deg], before
    /// the sign of `C_L`.
    pub fn plate(&self, a_deg: f64) -> (f64, f64) {
        let a2 = (2.0 * a_deg).to_radians();
        (
            self.half_cn * a2.sin(),
            self.cd0 + self.half_cn * (1.0 - a2.cos()),
        )
    }

    /// The blend weight of the fits at the folded angle `a` [deg].
    pub fn weight(a_deg: f64) -> f64 {
        let s = (a_deg.min(90.0 - a_deg) / BLEND_DEG).clamp(0.0, 1.0);
        s * s * (3.0 - 2.0 * s)
    }
}

/// The blend, written once for a strip and for a lane group.
#[inline(always)]
fn smooth_core<T: Real>(p: &Dickinson1999Smooth, wx: T, wz: T, w2: T) -> [T; 3] {
    use std::f64::consts::FRAC_PI_2;
    let [cl_fit, cd_fit, _] = dickinson_core(wx, wz, w2, p.cm);
    let (u, v) = (wx.abs(), wz.abs());
    let a = atan2_first_quadrant(v, u);
    let inv = T::splat(1.0) / w2;
    let sin2a = u * 2.0 * v * inv;
    let cos2a = (u * u - v * v) * inv;
    let sgn = sign_of_alpha(wx, wz);
    let s = (a.min(T::splat(FRAC_PI_2) - a) * (1.0 / BLEND_DEG.to_radians()))
        .max(T::splat(0.0))
        .min(T::splat(1.0));
    let w = s * s * (T::splat(3.0) - s * 2.0);
    let cl_plate = sgn * (sin2a * p.half_cn);
    let cd_plate = (T::splat(1.0) - cos2a) * p.half_cn + p.cd0;
    [
        w * cl_fit + (T::splat(1.0) - w) * cl_plate,
        w * cd_fit + (T::splat(1.0) - w) * cd_plate,
        T::splat(p.cm),
    ]
}

impl PolarEval for Dickinson1999Smooth {
    #[inline(always)]
    fn eval(&self, wx: f64, wz: f64, w2: f64) -> [f64; 3] {
        smooth_core(self, wx, wz, w2)
    }
    #[inline(always)]
    fn eval_lanes(&self, wx: Lanes, wz: Lanes, w2: Lanes) -> [Lanes; 3] {
        smooth_core(self, wx, wz, w2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(p: &Dickinson1999Smooth, deg: f64) -> [f64; 3] {
        let (s, c) = deg.to_radians().sin_cos();
        p.eval(c, s, 1.0)
    }

    #[test]
    fn equals_the_fits_between_the_blends_and_the_plate_at_the_ends() {
        let p = Dickinson1999Smooth::new(-0.01);
        let d = Dickinson1999 { cm: -0.01 };
        for deg in [10.0, 30.0, 45.0, 60.0, 80.0, 100.0, 135.0, -45.0, -120.0] {
            let (s, c) = f64::to_radians(deg).sin_cos();
            let (a, b) = (at(&p, deg), d.eval(c, s, 1.0));
            assert!(
                (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12,
                "{deg}"
            );
        }
        // The fits at the ends: C_D(0) and C_D(90) are the plate's.
        let (_, cd0) = Dickinson1999::fit(0.0);
        assert!((cd0 - 0.392_710).abs() < 1e-6);
        assert!((at(&p, 0.0)[1] - cd0).abs() < 1e-12);
        assert_eq!(at(&p, 0.0)[0], 0.0);
        assert!(at(&p, 90.0)[0].abs() < 1e-12);
    }

    #[test]
    fn continuous_with_a_continuous_slope_all_round() {
        // Sample the circle finely: no jump in value, and the one-sided
        // difference quotients agree everywhere (including across 0°, ±90°,
        // ±180° and the blend edges), unlike dickinson1999.
        let p = Dickinson1999Smooth::new(-0.01);
        let h = 1e-4;
        let mut worst_jump: f64 = 0.0;
        let mut worst_kink: f64 = 0.0;
        let mut deg = -180.0;
        while deg < 180.0 {
            let (m, c, q) = (at(&p, deg - h), at(&p, deg), at(&p, deg + h));
            for k in 0..2 {
                worst_jump = worst_jump.max((q[k] - c[k]).abs());
                let (left, right) = ((c[k] - m[k]) / h, (q[k] - c[k]) / h);
                worst_kink = worst_kink.max((left - right).abs());
            }
            deg += 0.25;
        }
        assert!(worst_jump < 1e-5, "jump {worst_jump}");
        assert!(worst_kink < 1e-3, "kink {worst_kink}");
        let d = Dickinson1999 { cm: -0.01 };
        let jump = (d.eval(-1e-9, 1.0, 1.0)[0] - d.eval(1e-9, 1.0, 1.0)[0]).abs();
        assert!(jump > 0.19, "the plain fits jump at 90°: {jump}");
    }
}
