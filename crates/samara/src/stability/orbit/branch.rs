//! Pseudo-arclength continuation of periodic-orbit branches, started
//! from a Hopf point.

use super::*;
use crate::error::{Error, Result};
use nalgebra::{Complex, DMatrix, DVector};

/// One point of an orbit branch.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitPoint {
    /// The orbit.
    pub orbit: Orbit,
    /// Amplitude measure: `|c₀ − c_eq|` is not available in general, so the
    /// peak-to-peak of the first chart coordinate over the orbit.
    pub amplitude: f64,
    /// `dp/ds` along the branch.
    pub dp_ds: f64,
    /// `"regular"`, `"period_doubling"`, `"fold_of_cycles"` or `"neimark_sacker"`.
    pub kind: &'static str,
}

/// An orbit branch and how its Hopf point behaves.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitBranch {
    /// Points from the Hopf point outwards.
    pub points: Vec<OrbitPoint>,
    /// `"supercritical"` (stable small orbits on the side where the
    /// equilibrium is unstable) or `"subcritical"`.
    pub criticality: &'static str,
    /// Why the continuation stopped.
    pub end_reason: String,
}

/// Settings of an orbit continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitOptions {
    /// First step (scaled arclength).
    pub h0: f64,
    /// Largest step.
    pub h_max: f64,
    /// Smallest step before giving up.
    pub h_min: f64,
    /// Most points.
    pub max_points: usize,
    /// Parameter range (the branch stops when it leaves it).
    pub p_range: (f64, f64),
    /// Scale of the parameter in the arclength.
    pub p_scale: f64,
}

pub(crate) fn amplitude_of<S: OrbitSystem>(sys: &S, o: &Orbit) -> Result<f64> {
    let mut pts = Vec::new();
    sys.flow(&o.c0, o.p, o.period, Some((128, &mut pts)))?;
    // Largest peak-to-peak over the coordinates.
    let m = sys.dim();
    Ok((0..m)
        .map(|k| {
            let (lo, hi) = pts
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), c| {
                    (l.min(c[k]), h.max(c[k]))
                });
            hi - lo
        })
        .fold(0.0, f64::max))
}

/// Continues the orbits born at a Hopf point: the equilibrium `c_eq` at
/// parameter `p_h`, the critical eigenvector `v` (chart coordinates,
/// complex) and its frequency `omega`. The branch starts along the
/// eigenvector (the small-amplitude orbit `c_eq + ε Re(v e^{iωt})`).
#[allow(clippy::too_many_arguments)]
pub fn continue_from_hopf<S: OrbitSystem>(
    sys: &S,
    c_eq: &DVector<f64>,
    p_h: f64,
    v: &[Complex<f64>],
    omega: f64,
    eq_unstable_side: f64,
    opts: &OrbitOptions,
) -> Result<OrbitBranch> {
    let m = sys.dim();
    let vre = DVector::from_iterator(m, v.iter().map(|x| x.re));
    let vre = &vre / vre.norm().max(1e-300);
    let period0 = std::f64::consts::TAU / omega;
    // Unknowns Y = (c₀, T, P) with P = p/p_scale.
    let ps = opts.p_scale;
    let mut y = DVector::zeros(m + 2);
    y.rows_mut(0, m).copy_from(c_eq);
    y[m] = period0;
    y[m + 1] = p_h / ps;
    let mut tan = DVector::zeros(m + 2);
    tan.rows_mut(0, m).copy_from(&vre);
    let mut points: Vec<OrbitPoint> = Vec::new();
    let mut h = opts.h0;
    let mut c_ref = c_eq + &vre * opts.h0;
    let mut end_reason = format!("stopped after {} points", opts.max_points);
    // The residual of the augmented system at Y with phase reference.
    let resid =
        |yy: &DVector<f64>, c_ref: &DVector<f64>, f_ref: &DVector<f64>| -> Result<DVector<f64>> {
            let c = yy.rows(0, m).into_owned();
            let end = sys.flow(&c, yy[m + 1] * ps, yy[m], None)?;
            let mut r = DVector::zeros(m + 1);
            r.rows_mut(0, m).copy_from(&(end - &c));
            r[m] = (&c - c_ref).dot(f_ref) / f_ref.norm().max(1e-300);
            Ok(r)
        };
    let jac =
        |yy: &DVector<f64>, c_ref: &DVector<f64>, f_ref: &DVector<f64>| -> Result<DMatrix<f64>> {
            let mut j = DMatrix::zeros(m + 1, m + 2);
            let rel = sys.fd_step(yy[m + 1] * ps);
            for k in 0..m + 2 {
                let hh = rel * yy[k].abs().max(1.0);
                let (mut a, mut b) = (yy.clone(), yy.clone());
                a[k] += hh;
                b[k] -= hh;
                let col = (resid(&a, c_ref, f_ref)? - resid(&b, c_ref, f_ref)?) / (2.0 * hh);
                j.set_column(k, &col);
            }
            Ok(j)
        };
    while points.len() < opts.max_points {
        let pred = &y + &tan * h;
        let f_ref = sys.field(&c_ref, pred[m + 1] * ps)?;
        // Corrector.
        let mut yc = pred.clone();
        let mut ok = false;
        let mut iters = 0;
        for it in 0..20 {
            iters = it;
            let r = match resid(&yc, &c_ref, &f_ref) {
                Ok(r) => r,
                Err(_) => break,
            };
            let arc = tan.dot(&(&yc - &pred));
            if r.norm() < 1e-9 && arc.abs() < 1e-12 {
                ok = true;
                break;
            }
            let j = match jac(&yc, &c_ref, &f_ref) {
                Ok(j) => j,
                Err(_) => break,
            };
            let mut a = DMatrix::zeros(m + 2, m + 2);
            a.view_mut((0, 0), (m + 1, m + 2)).copy_from(&j);
            a.row_mut(m + 1).copy_from(&tan.transpose());
            let mut rhs = DVector::zeros(m + 2);
            rhs.rows_mut(0, m + 1).copy_from(&(-&r));
            rhs[m + 1] = -arc;
            let Some(d) = a.lu().solve(&rhs) else { break };
            yc += d;
        }
        if !ok {
            h *= 0.5;
            if h < opts.h_min {
                end_reason = format!(
                    "the orbit branch ends at parameter {:.6}: no orbit beyond it could be \
                     converged, even at the smallest step",
                    y[m + 1] * ps
                );
                break;
            }
            continue;
        }
        // New tangent from the Jacobian at the solution.
        let j = jac(&yc, &c_ref, &f_ref)?;
        let mut a = DMatrix::zeros(m + 2, m + 2);
        a.view_mut((0, 0), (m + 1, m + 2)).copy_from(&j);
        a.row_mut(m + 1).copy_from(&tan.transpose());
        let mut rhs = DVector::zeros(m + 2);
        rhs[m + 1] = 1.0;
        let tn = a
            .lu()
            .solve(&rhs)
            .ok_or_else(|| Error::Numerical("orbit: singular tangent system".into()))?;
        let tn = &tn / tn.norm();
        let c = yc.rows(0, m).into_owned();
        let p = yc[m + 1] * ps;
        let (mono, _) = monodromy(sys, &c, p, yc[m])?;
        let f0 = sys.field(&c, p)?;
        let (multipliers, trivial) = split_multipliers(&mono, Some(&f0));
        let orbit = Orbit {
            c0: c.clone(),
            period: yc[m],
            p,
            residual: resid(&yc, &c_ref, &f_ref)?.norm(),
            multipliers,
            trivial,
            iterations: iters,
            multiplier_tol: sys.multiplier_tol(p),
        };
        let amplitude = amplitude_of(sys, &orbit)?;
        let mut kind = "regular";
        if let Some(prev) = points.last() {
            // Count multipliers clearly outside the unit circle (beyond the
            // accuracy band), so noise near |μ| = 1 flags nothing.
            let tol = orbit.multiplier_tol;
            let crossed = |f: &dyn Fn(&Complex<f64>) -> bool| {
                prev.orbit.multipliers.iter().filter(|x| f(x)).count()
                    != orbit.multipliers.iter().filter(|x| f(x)).count()
            };
            let outside = |x: &Complex<f64>| x.norm() > 1.0 + tol;
            if crossed(&|x| outside(x) && x.re < 0.0 && x.im.abs() < 1e-6) {
                kind = "period_doubling";
            } else if crossed(&|x| outside(x) && x.re > 0.0 && x.im.abs() < 1e-6)
                || ((prev.dp_ds > 0.0) != (tn[m + 1] > 0.0) && tol < 1e-4)
            {
                kind = "fold_of_cycles";
            } else if crossed(&|x| outside(x) && x.im.abs() >= 1e-6) {
                kind = "neimark_sacker";
            }
        }
        points.push(OrbitPoint {
            orbit,
            amplitude,
            dp_ds: tn[m + 1],
            kind,
        });
        if p < opts.p_range.0.min(opts.p_range.1) || p > opts.p_range.0.max(opts.p_range.1) {
            end_reason = "the orbit branch left the parameter range".into();
            break;
        }
        c_ref = c;
        y = yc;
        tan = tn;
        h = if iters <= 4 {
            (h * 1.4).min(opts.h_max)
        } else if iters <= 10 {
            h
        } else {
            h * 0.7
        };
    }
    // Criticality: the small orbits lie on the side where the equilibrium
    // is unstable (supercritical) or stable (subcritical). The very first
    // orbit sits so close to the Hopf point that the accuracy of the flow
    // map decides its side; judge by the first orbit whose amplitude is
    // three times that of the first (the branch's direction by then).
    let criticality = match points.first() {
        Some(first) => {
            let settled = points
                .iter()
                .find(|q| q.amplitude >= 3.0 * first.amplitude)
                .unwrap_or_else(|| points.last().expect("a first point"));
            if (settled.orbit.p - p_h) * eq_unstable_side > 0.0 {
                "supercritical"
            } else {
                "subcritical"
            }
        }
        None => "undetermined",
    };
    Ok(OrbitBranch {
        points,
        criticality,
        end_reason,
    })
}
