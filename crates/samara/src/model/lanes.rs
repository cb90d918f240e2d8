//! The lane group of the strip loop, and the few numeric operations that
//! let one polar formula be written once for a single strip (`f64`) and for
//! a group of [`LANES`] strips ([`Lanes`]).
//!
//! The group is `wide::f64x8`: one AVX-512 register where the machine has
//! AVX-512, two AVX registers or four SSE/NEON registers elsewhere. Writing
//! the loop on it, rather than on arrays the compiler may vectorise, is what
//! makes the compiler use the full register width on AVX-512 machines (it
//! otherwise prefers 256-bit vectors there).
//!
//! Every operation is IEEE-exact (`+ − × ÷ √` correctly rounded, `fma` fused
//! exactly where the scalar one is), so a strip gives the same bits alone and
//! in a group, on every machine.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Strips evaluated together.
pub const LANES: usize = 8;

/// [`LANES`] strips' values.
pub type Lanes = wide::f64x8;

/// What the polar formulas use of a number: `f64` for one strip, [`Lanes`]
/// for a group.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    /// Per-lane truth values.
    type Mask: Copy;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// `|self|`.
    fn abs(self) -> Self;
    /// The smaller (operands are never NaN here).
    fn min(self, o: Self) -> Self;
    /// The larger (operands are never NaN here).
    fn max(self, o: Self) -> Self;
    /// `self · b + c`, fused where the target has FMA.
    fn fma(self, b: Self, c: Self) -> Self;
    /// `√self`.
    fn sqrt(self) -> Self;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::Mask;
    /// `self < o`.
    fn lt(self, o: Self) -> Self::Mask;
    /// `self == o`.
    fn eq(self, o: Self) -> Self::Mask;
    /// `t` where `m`, else `f`.
    fn select(m: Self::Mask, t: Self, f: Self) -> Self;
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn min(self, o: f64) -> f64 {
        f64::min(self, o)
    }
    #[inline(always)]
    fn max(self, o: f64) -> f64 {
        f64::max(self, o)
    }
    #[inline(always)]
    fn fma(self, b: f64, c: f64) -> f64 {
        // A software fused multiply-add would be far slower than two
        // roundings; `wide` makes the same choice for the lanes.
        #[cfg(any(target_feature = "fma", target_arch = "aarch64"))]
        {
            self.mul_add(b, c)
        }
        #[cfg(not(any(target_feature = "fma", target_arch = "aarch64")))]
        {
            self * b + c
        }
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn gt(self, o: f64) -> bool {
        self > o
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn eq(self, o: f64) -> bool {
        self == o
    }
    #[inline(always)]
    fn select(m: bool, t: f64, f: f64) -> f64 {
        if m {
            t
        } else {
            f
        }
    }
}

impl Real for Lanes {
    type Mask = Lanes;
    #[inline(always)]
    fn splat(x: f64) -> Lanes {
        Lanes::splat(x)
    }
    #[inline(always)]
    fn abs(self) -> Lanes {
        Lanes::abs(self)
    }
    #[inline(always)]
    fn min(self, o: Lanes) -> Lanes {
        self.fast_min(o)
    }
    #[inline(always)]
    fn max(self, o: Lanes) -> Lanes {
        self.fast_max(o)
    }
    #[inline(always)]
    fn fma(self, b: Lanes, c: Lanes) -> Lanes {
        self.mul_add(b, c)
    }
    #[inline(always)]
    fn sqrt(self) -> Lanes {
        Lanes::sqrt(self)
    }
    #[inline(always)]
    fn gt(self, o: Lanes) -> Lanes {
        self.simd_gt(o)
    }
    #[inline(always)]
    fn lt(self, o: Lanes) -> Lanes {
        self.simd_lt(o)
    }
    #[inline(always)]
    fn eq(self, o: Lanes) -> Lanes {
        self.simd_eq(o)
    }
    #[inline(always)]
    fn select(m: Lanes, t: Lanes, f: Lanes) -> Lanes {
        wide::Select::select(m, t, f)
    }
}

/// The group of strips `j .. j + LANES` of a padded strip array.
#[inline(always)]
pub fn load(chunk: &[f64]) -> Lanes {
    let mut a = [0.0; LANES];
    a.copy_from_slice(chunk);
    Lanes::from(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn each(x: Lanes) -> [f64; LANES] {
        x.to_array()
    }

    #[test]
    fn lanes_give_the_scalar_bits() {
        let a = [-3.5, -0.0, 0.0, 1e-300, 2.25, 7.0, -1e10, 0.3];
        let b = [0.7, 2.0, -0.0, 1e-300, 2.25, -7.5, 3.0, 0.1];
        let c = [1.0, -1.0, 0.5, 3.0, -2.0, 0.0, 1e-5, 0.2];
        let (x, y, z) = (Lanes::from(a), Lanes::from(b), Lanes::from(c));
        for l in 0..LANES {
            let (p, q, r) = (a[l], b[l], c[l]);
            assert_eq!(each(Real::fma(x, y, z))[l].to_bits(), p.fma(q, r).to_bits());
            assert_eq!(each(Real::min(x, y))[l], Real::min(p, q));
            assert_eq!(each(Real::max(x, y))[l], Real::max(p, q));
            assert_eq!(each(Real::abs(x))[l].to_bits(), p.abs().to_bits());
            assert_eq!(each(Real::sqrt(Real::abs(x)))[l], p.abs().sqrt());
            let pick = |m: <Lanes as Real>::Mask| each(Lanes::select(m, x, y))[l];
            assert_eq!(pick(x.gt(y)), f64::select(p.gt(q), p, q));
            assert_eq!(pick(x.lt(y)), f64::select(p.lt(q), p, q));
            assert_eq!(pick(x.eq(y)), f64::select(p.eq(q), p, q));
        }
        assert_eq!(each(load(&a)), a);
    }
}
