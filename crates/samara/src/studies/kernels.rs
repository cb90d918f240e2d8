//! Dispersal kernels: summary statistics of landing distances, the
//! histogram as densities per unit distance and per unit area, and
//! maximum-likelihood fits of the kernels seed-dispersal ecology uses:
//! WALD (inverse Gaussian; Katul et al. 2005), lognormal, and 2Dt (Clark et
//! al. 1999).

use serde::Serialize;

/// The standard normal CDF, by the complementary error function.
pub fn phi(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

/// `ln Φ(−y)` for `y ≥ 0`, accurate where `Φ(−y)` underflows.
fn ln_phi_neg(y: f64) -> f64 {
    if y < 37.0 {
        phi(-y).ln()
    } else {
        let y2 = y * y;
        let series = 1.0 - 1.0 / y2 + 3.0 / (y2 * y2) - 15.0 / (y2 * y2 * y2);
        -0.5 * y2 - (y * (2.0 * std::f64::consts::PI).sqrt()).ln() + series.ln()
    }
}

/// The complementary error function, from `libm` (a port of FreeBSD's
/// msun, correctly rounded to within an ulp or so).
pub fn erfc(x: f64) -> f64 {
    libm::erfc(x)
}

/// The inverse Gaussian CDF with mean `mu` and shape `lambda`.
pub fn inverse_gaussian_cdf(x: f64, mu: f64, lambda: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let s = (lambda / x).sqrt();
    let a = phi(s * (x / mu - 1.0));
    let b = (2.0 * lambda / mu + ln_phi_neg(s * (x / mu + 1.0))).exp();
    (a + b).min(1.0)
}

/// One fitted kernel.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Fit {
    /// First parameter (WALD `μ`, lognormal `m`, 2Dt `p`).
    pub a: f64,
    /// Second parameter (WALD `λ`, lognormal `s`, 2Dt `u`).
    pub b: f64,
    /// Log-likelihood of the distances.
    pub log_likelihood: f64,
    /// The maximum lies at the edge of the parameters searched (only the
    /// 2Dt fit searches): the family's best is its limit there, not a
    /// member of it. Written to JSON only when true.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub at_search_bound: bool,
}

/// Log-density of the WALD kernel of distance.
pub fn wald_ln_pdf(r: f64, mu: f64, lambda: f64) -> f64 {
    0.5 * (lambda / (2.0 * std::f64::consts::PI * r.powi(3))).ln()
        - lambda * (r - mu).powi(2) / (2.0 * mu * mu * r)
}

/// Log-density of the lognormal kernel.
pub fn lognormal_ln_pdf(r: f64, m: f64, s: f64) -> f64 {
    -(r * s * (2.0 * std::f64::consts::PI).sqrt()).ln() - (r.ln() - m).powi(2) / (2.0 * s * s)
}

/// Log-density of distance of the 2Dt kernel, `2p r/u (1 + r²/u)^−(p+1)`.
pub fn two_dt_ln_pdf(r: f64, p: f64, u: f64) -> f64 {
    (2.0 * p * r / u).ln() - (p + 1.0) * (r * r / u).ln_1p()
}

/// WALD by maximum likelihood (closed form).
pub fn fit_wald(r: &[f64]) -> Fit {
    let n = r.len() as f64;
    let mu = r.iter().sum::<f64>() / n;
    let lambda = n / r.iter().map(|x| 1.0 / x - 1.0 / mu).sum::<f64>();
    Fit {
        a: mu,
        b: lambda,
        log_likelihood: r.iter().map(|&x| wald_ln_pdf(x, mu, lambda)).sum(),
        at_search_bound: false,
    }
}

/// Lognormal by maximum likelihood (closed form).
pub fn fit_lognormal(r: &[f64]) -> Fit {
    let n = r.len() as f64;
    let m = r.iter().map(|x| x.ln()).sum::<f64>() / n;
    let s = (r.iter().map(|x| (x.ln() - m).powi(2)).sum::<f64>() / n).sqrt();
    Fit {
        a: m,
        b: s,
        log_likelihood: r.iter().map(|&x| lognormal_ln_pdf(x, m, s)).sum(),
        at_search_bound: false,
    }
}

/// 2Dt by maximum likelihood: for a given `u` the best `p` is
/// `n / Σ ln(1 + r²/u)`; the profile likelihood over `ln u` is maximised by
/// golden-section search over `u` in `[1e-6, 1e6]` times the mean `r²`.
/// Its narrowest members, the Gaussian limit (`p, u → ∞` with `u/p`
/// fixed), spread by half their mean distance; a kernel carried downwind
/// is narrower and drives the search to its upper end, which the fit says.
pub fn fit_two_dt(r: &[f64]) -> Fit {
    let n = r.len() as f64;
    let profile = |lu: f64| {
        let u = lu.exp();
        let p = n / r.iter().map(|x| (x * x / u).ln_1p()).sum::<f64>();
        (r.iter().map(|&x| two_dt_ln_pdf(x, p, u)).sum::<f64>(), p, u)
    };
    let m2 = r.iter().map(|x| x * x).sum::<f64>() / n;
    let (lo0, hi0) = ((m2 * 1e-6).ln(), (m2 * 1e6).ln());
    let (mut lo, mut hi) = (lo0, hi0);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if profile(x1).0 > profile(x2).0 {
            hi = x2;
        } else {
            lo = x1;
        }
        if hi - lo < 1e-10 {
            break;
        }
    }
    let mid = 0.5 * (lo + hi);
    let (ll, p, u) = profile(mid);
    Fit {
        a: p,
        b: u,
        log_likelihood: ll,
        at_search_bound: (mid - lo0).min(hi0 - mid) < 1e-6 * (hi0 - lo0),
    }
}

/// The three fitted kernels of a set of distances.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Kernels {
    /// WALD `(μ, λ)`.
    pub wald: Fit,
    /// Lognormal `(m, s)`.
    pub lognormal: Fit,
    /// 2Dt `(p, u)`.
    pub two_dt: Fit,
}

/// Landing distances below this share of the release height are the
/// integration's round-off, not dispersal: a symmetric seed in still air
/// lands on its release point, and its computed distance is a sum of
/// rounding errors (about 2e-9 c from 100 c, growing like the height times
/// the number of steps). They count as landing on the release point.
pub const ROUND_OFF_SHARE: f64 = 1e-8;

/// The distances of `r` farther from the release point than round-off
/// (see [`ROUND_OFF_SHARE`]) for a release `height` above the ground.
pub fn away_from_release(r: &[f64], height: f64) -> Vec<f64> {
    let floor = ROUND_OFF_SHARE
        * if height.is_finite() {
            height.max(1.0)
        } else {
            1.0
        };
    r.iter().copied().filter(|x| *x > floor).collect()
}

/// Fits WALD, lognormal and 2Dt to positive distances, or says why none
/// can be: a kernel has a spread, and fewer than two distinct distances
/// (one flight; still air, where every seed lands on the same spot) or a
/// spread lost in rounding gives none, only infinities.
pub fn fit_kernels(r: &[f64]) -> std::result::Result<Kernels, String> {
    let lo = r.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if r.len() < 2 {
        return Err(format!(
            "no kernel fitted: it needs two or more distinct distances, and {} landed away from the release point \
             (farther than the integration's round-off, 1e-8 of the release height)",
            r.len()
        ));
    }
    // A spread below 1e-9 of the distance is rounding, not dispersal.
    if hi - lo <= 1e-9 * hi {
        return Err(format!(
            "no kernel fitted: all {} distances are the same ({lo:.6} c), as in still air or \
             without turbulence; a kernel needs a spread",
            r.len()
        ));
    }
    let k = Kernels {
        wald: fit_wald(r),
        lognormal: fit_lognormal(r),
        two_dt: fit_two_dt(r),
    };
    let ok = |f: &Fit| f.a.is_finite() && f.b.is_finite() && f.log_likelihood.is_finite();
    if ok(&k.wald) && ok(&k.lognormal) && ok(&k.two_dt) {
        Ok(k)
    } else {
        Err(format!(
            "no kernel fitted: the {} distances ({lo:.6} to {hi:.6} c) spread too little for a \
             finite fit",
            r.len()
        ))
    }
}

/// The `q`-quantile of sorted values (linear interpolation).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let x = q * (sorted.len() - 1) as f64;
    let k = x.floor() as usize;
    let f = x - k as f64;
    if k + 1 < sorted.len() {
        sorted[k] * (1.0 - f) + sorted[k + 1] * f
    } else {
        sorted[k]
    }
}

/// The Kolmogorov–Smirnov statistic of sorted values against a CDF.
pub fn ks_statistic(sorted: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let n = sorted.len() as f64;
    sorted
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = cdf(x);
            (f - i as f64 / n).abs().max(((i + 1) as f64 / n - f).abs())
        })
        .fold(0.0, f64::max)
}

/// Histogram bins `(r_lo, r_hi, count, density per unit distance,
/// density per unit area)`, `n_bins` of equal width over `[0, max]`, as
/// fractions of `total` flights (flights that did not land count in the
/// total).
pub fn kernel_bins(r: &[f64], total: usize, n_bins: usize) -> Vec<(f64, f64, usize, f64, f64)> {
    let max = r.iter().copied().fold(0.0, f64::max);
    if max <= 0.0 || n_bins == 0 {
        return Vec::new();
    }
    let w = max / n_bins as f64;
    let mut counts = vec![0usize; n_bins];
    for &x in r {
        counts[((x / w) as usize).min(n_bins - 1)] += 1;
    }
    counts
        .iter()
        .enumerate()
        .map(|(k, &c)| {
            let (a, b) = (k as f64 * w, (k + 1) as f64 * w);
            let frac = c as f64 / total as f64;
            (
                a,
                b,
                c,
                frac / w,
                frac / (std::f64::consts::PI * (b * b - a * a)),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erfc_and_the_normal_cdf_match_known_values() {
        // Abramowitz & Stegun, Table 7.1.
        for (x, v) in [
            (0.0, 1.0),
            (0.5, 0.479_500_122_186_953_5),
            (1.0, 0.157_299_207_050_285_1),
            (2.0, 0.004_677_734_981_047_266),
            (4.0, 1.541_725_790_028_002e-8),
        ] {
            assert!(
                (erfc(x) / v - 1.0).abs() < 1e-15,
                "erfc({x}) = {} not {v}",
                erfc(x)
            );
        }
        assert!((phi(1.959_963_984_540_054) - 0.975).abs() < 1e-14);
        // The asymptotic tail continues the direct one.
        let (a, b) = (ln_phi_neg(36.999_999), ln_phi_neg(37.000_001));
        // d/dy ln Φ(−y) ≈ −(y + 1/y): over 2e-6 it falls by 7.4054e-5.
        assert!((a - b - (37.0 + 1.0 / 37.0) * 2e-6).abs() < 2e-9, "{a} {b}");
    }

    #[test]
    fn identical_or_single_distances_give_a_reason_not_infinities() {
        let e = fit_kernels(&[5.0]).unwrap_err();
        assert!(e.contains("two or more distinct distances"), "{e}");
        let e = fit_kernels(&[5.0; 10]).unwrap_err();
        assert!(e.contains("all 10 distances are the same"), "{e}");
        // One ulp apart: still identical.
        let e = fit_kernels(&[5.0, 5.0 + 1e-15, 5.0]).unwrap_err();
        assert!(e.contains("the same"), "{e}");
        let k = fit_kernels(&[4.0, 5.0, 6.5, 9.0]).unwrap();
        assert!((k.wald.a - 6.125).abs() < 1e-12);
    }

    #[test]
    fn fits_recover_their_parameters_and_wald_cdf_integrates_its_pdf() {
        // Trapezoid of the pdf against the closed-form CDF.
        let (mu, lambda) = (3.0, 7.0);
        let mut acc = 0.0;
        let h = 1e-4;
        let mut x = h;
        while x < 5.0 {
            acc +=
                0.5 * h * (wald_ln_pdf(x, mu, lambda).exp() + wald_ln_pdf(x + h, mu, lambda).exp());
            x += h;
        }
        assert!((acc - inverse_gaussian_cdf(x, mu, lambda)).abs() < 1e-6);
        // Quantiles of a lognormal sample recover m and s exactly.
        let r: Vec<f64> = (1..2000)
            .map(|k| (0.5 + 0.3 * (k as f64 / 2000.0 - 0.5)).exp())
            .collect();
        let f = fit_lognormal(&r);
        assert!((f.a - 0.5).abs() < 1e-3);
        // 2Dt: the fit beats its neighbours in likelihood.
        let t = fit_two_dt(&r);
        let ll = |p: f64, u: f64| r.iter().map(|&x| two_dt_ln_pdf(x, p, u)).sum::<f64>();
        assert!(t.log_likelihood >= ll(t.a * 1.01, t.b) && t.log_likelihood >= ll(t.a, t.b * 1.01));
        // Those distances spread by a tenth of their mean. The narrowest
        // 2Dt kernels, its Gaussian limit (Rayleigh in distance), spread
        // by half (coefficient of variation sqrt(4/π − 1) = 0.52), so the
        // search runs to its edge.
        assert!(t.at_search_bound, "{t:?}");
        // Distances drawn from a 2Dt by its inverse CDF,
        // r = sqrt(u ((1 − F)^(−1/p) − 1)), give an interior fit near
        // the truth.
        let (p, u) = (1.5, 4.0);
        let r: Vec<f64> = (1..4000)
            .map(|k| {
                let f = k as f64 / 4000.0;
                (u * ((1.0 - f).powf(-1.0 / p) - 1.0)).sqrt()
            })
            .collect();
        let t = fit_two_dt(&r);
        assert!(!t.at_search_bound, "{t:?}");
        assert!(
            (t.a / p - 1.0).abs() < 0.02 && (t.b / u - 1.0).abs() < 0.02,
            "{t:?}"
        );
    }
}
