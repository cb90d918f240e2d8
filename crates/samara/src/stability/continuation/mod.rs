//! Pseudo-arclength continuation of equilibrium branches in one parameter,
//! with fold (saddle-node) and Hopf detection and location.
//!
//! The engine works on any [`Problem`] (residual `F(x, p)` and the
//! eigenvalues of the linearised dynamics at an equilibrium), so it is
//! tested on textbook systems with known answers and used on the seed
//! ([`SeedProblem`]: any numeric configuration key, or the inertia
//! homotopy from the published to the exact tensor).
//!
//! Test functions: a fold is where the parameter component of the branch
//! tangent changes sign; a Hopf point is where a complex pair of
//! eigenvalues crosses the imaginary axis; a real eigenvalue crossing zero
//! without a fold is reported as a branch point. Each is located by
//! bisection along the branch to a tolerance in the parameter.

use crate::error::{Error, Result};
use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

mod seed;
pub use seed::*;

/// An equilibrium problem `F(x, p) = 0`.
pub trait Problem {
    /// Number of unknowns.
    fn dim(&self) -> usize;
    /// The residual.
    fn residual(&self, x: &DVector<f64>, p: f64) -> Result<DVector<f64>>;
    /// Eigenvalues of the dynamics linearised at the equilibrium `(x, p)`
    /// (trivial modes removed).
    fn eigenvalues(&self, x: &DVector<f64>, p: f64) -> Result<Vec<Complex<f64>>>;
    /// The parameter's name, as messages give it.
    fn param_name(&self) -> String {
        "p".into()
    }
}

/// Kind of a point on a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PointKind {
    /// The first point.
    Start,
    /// An ordinary point.
    Regular,
    /// Saddle-node: the branch turns back in the parameter.
    Fold,
    /// A complex pair crosses the imaginary axis.
    Hopf,
    /// A real eigenvalue crosses zero without a fold.
    BranchPoint,
    /// The last point.
    End,
}

impl PointKind {
    /// The CSV/JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            PointKind::Start => "start",
            PointKind::Regular => "regular",
            PointKind::Fold => "fold",
            PointKind::Hopf => "hopf",
            PointKind::BranchPoint => "branch_point",
            PointKind::End => "end",
        }
    }
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// Arclength from the start (in the scaled variables).
    pub s: f64,
    /// The parameter.
    pub p: f64,
    /// The unknowns.
    pub x: DVector<f64>,
    /// `dp/ds` (scaled): its sign change marks a fold.
    pub dp_ds: f64,
    /// Eigenvalues, least damped first.
    pub eigenvalues: Vec<Complex<f64>>,
    /// Eigenvalues with positive real part.
    pub unstable: usize,
    /// Kind.
    pub kind: PointKind,
}

impl BranchPoint {
    /// The least-damped eigenvalue.
    pub fn lead(&self) -> Complex<f64> {
        self.eigenvalues
            .first()
            .copied()
            .unwrap_or(Complex::new(f64::NAN, 0.0))
    }
}

/// A computed branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// Points in order, special points included where they were located.
    pub points: Vec<BranchPoint>,
    /// Why the continuation stopped.
    pub end_reason: String,
}

impl Branch {
    /// The located bifurcations.
    pub fn bifurcations(&self) -> Vec<&BranchPoint> {
        self.points
            .iter()
            .filter(|p| {
                matches!(
                    p.kind,
                    PointKind::Fold | PointKind::Hopf | PointKind::BranchPoint
                )
            })
            .collect()
    }
}

/// Most points a branch may have (`--max-points`).
pub const MAX_BRANCH_POINTS: usize = 1_000_000;

/// Settings of a continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Parameter at the start.
    pub p_start: f64,
    /// Parameter to reach.
    pub p_stop: f64,
    /// First step (scaled arclength; the parameter range is 1).
    pub h0: f64,
    /// Smallest step before giving up.
    pub h_min: f64,
    /// Largest step.
    pub h_max: f64,
    /// Most points.
    pub max_points: usize,
    /// Newton tolerance on the residual.
    pub tol: f64,
    /// Tolerance of located special points, in the parameter.
    pub locate_tol: f64,
}

impl Options {
    /// Checks the options a user sets (`--max-step`, `--max-points`).
    pub fn validate(&self) -> Result<()> {
        if !(self.h_max.is_finite() && self.h_max > 0.0 && self.h_max <= 1.0) {
            return Err(Error::Request(format!(
                "--max-step {}: must be a number in (0, 1] (a fraction of the parameter range)",
                self.h_max
            )));
        }
        if !(2..=MAX_BRANCH_POINTS).contains(&self.max_points) {
            return Err(Error::Request(format!(
                "--max-points {}: must be in 2..={MAX_BRANCH_POINTS}",
                self.max_points
            )));
        }
        Ok(())
    }

    /// Defaults for a parameter range.
    pub fn new(p_start: f64, p_stop: f64) -> Options {
        Options {
            p_start,
            p_stop,
            h0: 0.01,
            h_min: 1e-7,
            h_max: 0.05,
            max_points: 2000,
            tol: 1e-11,
            locate_tol: 1e-7 * (p_stop - p_start).abs().max(1e-300),
        }
    }
}

/// Engine state for one branch.
struct Engine<'a, P: Problem> {
    prob: &'a P,
    scale: f64,
    tol: f64,
}

/// `Y = (x, P)` with `p = P · scale`.
type Y = DVector<f64>;

impl<P: Problem> Engine<'_, P> {
    fn n(&self) -> usize {
        self.prob.dim()
    }

    fn f(&self, y: &Y) -> Result<DVector<f64>> {
        let n = self.n();
        self.prob
            .residual(&y.rows(0, n).into_owned(), y[n] * self.scale)
    }

    /// `[F_x | F_P]` by central differences.
    fn jac(&self, y: &Y) -> Result<DMatrix<f64>> {
        let n = self.n();
        let mut j = DMatrix::zeros(n, n + 1);
        let mut f0: Option<DVector<f64>> = None;
        for k in 0..=n {
            let h = 1e-6 * y[k].abs().max(1.0);
            let (mut a, mut b) = (y.clone(), y.clone());
            a[k] += h;
            b[k] -= h;
            // At the edge of the valid parameter range (a rod on the leading
            // edge, say) one side may not exist: use the other.
            let col = match (self.f(&a), self.f(&b)) {
                (Ok(fa), Ok(fb)) => (fa - fb) / (2.0 * h),
                (Ok(fa), Err(_)) => {
                    let c = f0.get_or_insert(self.f(y)?).clone();
                    (fa - c) / h
                }
                (Err(_), Ok(fb)) => {
                    let c = f0.get_or_insert(self.f(y)?).clone();
                    (c - fb) / h
                }
                (Err(e), Err(_)) => return Err(e),
            };
            j.set_column(k, &col);
        }
        Ok(j)
    }

    /// Newton at fixed parameter.
    fn fixed(&self, y0: &Y) -> Result<Y> {
        let n = self.n();
        let mut y = y0.clone();
        for _ in 0..60 {
            let r = self.f(&y)?;
            if r.norm() < self.tol {
                return Ok(y);
            }
            let j = self.jac(&y)?;
            let fx = j.columns(0, n).into_owned();
            let dx = fx.lu().solve(&(-r)).ok_or_else(|| {
                Error::Numerical("continuation: singular Jacobian at the start".into())
            })?;
            let mut step = 1.0;
            let norm = self.f(&y)?.norm();
            loop {
                let mut t = y.clone();
                for k in 0..n {
                    t[k] += step * dx[k];
                }
                if let Ok(rt) = self.f(&t) {
                    if rt.norm().is_finite() && rt.norm() < norm {
                        y = t;
                        break;
                    }
                }
                step *= 0.5;
                if step < 1e-6 {
                    return Err(Error::Numerical(format!(
                        "continuation: no equilibrium at the start (|residual| = {norm:.3e})"
                    )));
                }
            }
        }
        Err(Error::Numerical(
            "continuation: Newton did not converge at the start".into(),
        ))
    }

    /// The unit tangent at `y`, oriented along `reference` (or towards
    /// increasing `P` when there is none).
    fn tangent(&self, y: &Y, reference: Option<&Y>) -> Result<Y> {
        let n = self.n();
        let j = self.jac(y)?;
        let mut a = DMatrix::zeros(n + 1, n + 1);
        a.view_mut((0, 0), (n, n + 1)).copy_from(&j);
        let mut rhs = DVector::zeros(n + 1);
        rhs[n] = 1.0;
        match reference {
            Some(t) => a.row_mut(n).copy_from(&t.transpose()),
            None => a[(n, n)] = 1.0,
        }
        let t = a
            .lu()
            .solve(&rhs)
            .ok_or_else(|| Error::Numerical("continuation: singular augmented Jacobian".into()))?;
        Ok(&t / t.norm())
    }

    /// Corrector: Newton on `[F(Y); tᵀ (Y − Y_pred)] = 0`.
    fn correct(&self, pred: &Y, t: &Y) -> Result<(Y, usize)> {
        let n = self.n();
        let mut y = pred.clone();
        for it in 0..12 {
            let r = self.f(&y)?;
            let arc = t.dot(&(&y - pred));
            let norm = (r.norm_squared() + arc * arc).sqrt();
            if !norm.is_finite() {
                break;
            }
            if r.norm() < self.tol && arc.abs() < 1e-12 {
                return Ok((y, it));
            }
            let j = self.jac(&y)?;
            let mut a = DMatrix::zeros(n + 1, n + 1);
            a.view_mut((0, 0), (n, n + 1)).copy_from(&j);
            a.row_mut(n).copy_from(&t.transpose());
            let mut rhs = DVector::zeros(n + 1);
            rhs.rows_mut(0, n).copy_from(&(-&r));
            rhs[n] = -arc;
            let Some(d) = a.lu().solve(&rhs) else { break };
            y += d;
        }
        Err(Error::Numerical(
            "continuation: corrector did not converge".into(),
        ))
    }

    fn point(&self, y: &Y, t: &Y, s: f64, kind: PointKind) -> Result<BranchPoint> {
        let n = self.n();
        let x = y.rows(0, n).into_owned();
        let p = y[n] * self.scale;
        let mut ev = self.prob.eigenvalues(&x, p)?;
        ev.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
        let unstable = ev.iter().filter(|e| e.re > 0.0).count();
        Ok(BranchPoint {
            s,
            p,
            x,
            dp_ds: t[n],
            eigenvalues: ev,
            unstable,
            kind,
        })
    }
}

/// Upper-half-plane complex eigenvalues (`im > tol`).
fn complex_upper(ev: &[Complex<f64>]) -> Vec<Complex<f64>> {
    ev.iter()
        .copied()
        .filter(|e| e.im > 1e-6 * (1.0 + e.re.abs()))
        .collect()
}

/// The imaginary part of the complex eigenvalue that changed stability
/// between `a` and `b`.
fn crossing_frequency(a: &[Complex<f64>], b: &[Complex<f64>]) -> Option<f64> {
    let (ua, ub) = (complex_upper(a), complex_upper(b));
    ub.iter()
        .filter_map(|eb| {
            let ea = ua
                .iter()
                .min_by(|x, y| (x.im - eb.im).abs().total_cmp(&(y.im - eb.im).abs()))?;
            ((ea.re > 0.0) != (eb.re > 0.0)).then_some(eb.im)
        })
        .min_by(|x, y| x.total_cmp(y))
}

/// Continues the branch through `(x0, p_start)` towards `p_stop`.
pub fn continue_branch<P: Problem>(prob: &P, x0: &DVector<f64>, opts: &Options) -> Result<Branch> {
    let n = prob.dim();
    let range = opts.p_stop - opts.p_start;
    if range == 0.0 || !range.is_finite() {
        return Err(Error::Request(
            "continuation: the parameter range is empty".into(),
        ));
    }
    let eng = Engine {
        prob,
        scale: range.abs(),
        tol: opts.tol,
    };
    let (p_lo, p_hi) = (opts.p_start.min(opts.p_stop), opts.p_start.max(opts.p_stop));
    let margin = 1e-9 * range.abs();
    let mut y = DVector::zeros(n + 1);
    y.rows_mut(0, n).copy_from(x0);
    y[n] = opts.p_start / eng.scale;
    let mut y = eng.fixed(&y)?;
    let mut t = eng.tangent(&y, None)?;
    if t[n] * range < 0.0 {
        t = -t;
    }
    let mut points = vec![eng.point(&y, &t, 0.0, PointKind::Start)?];
    let mut s = 0.0;
    let mut h = opts.h0;
    let end_reason;
    loop {
        if points.len() >= opts.max_points {
            end_reason = format!("stopped after {} points", opts.max_points);
            break;
        }
        let pred = &y + &t * h;
        let step = eng.correct(&pred, &t).and_then(|(yn, it)| {
            let tn = eng.tangent(&yn, Some(&t))?;
            Ok((yn, tn, it))
        });
        let (yn, tn, iters) = match step {
            Ok(v) => v,
            Err(e) => {
                h *= 0.5;
                if h < opts.h_min {
                    // Not a failure of the user's request: the branch cannot
                    // be followed further (it ends, or turns too sharply).
                    end_reason = format!(
                        "the branch ends at {} = {:.6}: no equilibrium beyond it could be \
                         converged, even at the smallest step ({e})",
                        prob.param_name(),
                        y[n] * eng.scale
                    );
                    break;
                }
                continue;
            }
        };
        let prev = points.last().cloned().expect("start point");
        let mut next = match eng.point(&yn, &tn, s + h, PointKind::Regular) {
            Ok(p) => p,
            Err(e) => {
                end_reason = format!(
                    "stopped at {} = {:.6}: {e}",
                    prob.param_name(),
                    yn[n] * eng.scale
                );
                break;
            }
        };
        // Special points between `prev` and `next`: a bifurcation changes
        // the number of unstable eigenvalues — by one for a real crossing
        // (a fold, or a branch point without one), by two for a complex
        // pair (Hopf). Collisions inside a half-plane change nothing.
        let fold = (prev.dp_ds > 0.0) != (next.dp_ds > 0.0);
        let du = next.unstable as i64 - prev.unstable as i64;
        let pair = crossing_frequency(&prev.eigenvalues, &next.eigenvalues).is_some();
        let mut specials = Vec::new();
        let mut kinds = Vec::new();
        if fold {
            kinds.push(PointKind::Fold);
        } else if du % 2 != 0 {
            kinds.push(PointKind::BranchPoint);
        }
        if du != 0 && (du % 2 == 0 || du.abs() > 1) && pair {
            kinds.push(PointKind::Hopf);
        }
        for kind in kinds {
            if let Some(sp) = locate(&eng, &y, &t, h, s, kind, &prev, opts)? {
                specials.push(sp);
            }
        }
        specials.sort_by(|a, b| a.s.total_cmp(&b.s));
        points.extend(specials);
        // Leaving the range: finish exactly at its end, or stop.
        let pn = next.p;
        if pn > p_hi + margin || pn < p_lo - margin {
            let target = if (pn - opts.p_stop).abs() < (pn - opts.p_start).abs() {
                opts.p_stop
            } else {
                opts.p_start
            };
            let frac = (target - prev.p) / (pn - prev.p);
            let mut guess = &y + (&yn - &y) * frac;
            guess[n] = target / eng.scale;
            match eng.fixed(&guess).and_then(|ye| {
                let te = eng.tangent(&ye, Some(&t))?;
                eng.point(&ye, &te, s + frac * h, PointKind::End)
            }) {
                Ok(end) => points.push(end),
                Err(_) => {
                    if let Some(last) = points.last_mut() {
                        last.kind = PointKind::End;
                    }
                }
            }
            end_reason = if (target - opts.p_stop).abs() <= margin.max(1e-15) {
                "reached the end of the parameter range".into()
            } else {
                "the branch turned back past the start of the parameter range".into()
            };
            return Ok(Branch { points, end_reason });
        }
        s += h;
        next.s = s;
        points.push(next);
        y = yn;
        t = tn;
        h = if iters <= 2 {
            (h * 1.5).min(opts.h_max)
        } else if iters >= 5 {
            h * 0.6
        } else {
            h
        };
    }
    if let Some(last) = points.last_mut() {
        if last.kind == PointKind::Regular {
            last.kind = PointKind::End;
        }
    }
    Ok(Branch { points, end_reason })
}

/// Bisection along the step from `y` (tangent `t`) for the special point
/// of `kind` inside `(0, h)`.
#[allow(clippy::too_many_arguments)]
fn locate<P: Problem>(
    eng: &Engine<P>,
    y: &Y,
    t: &Y,
    h: f64,
    s: f64,
    kind: PointKind,
    prev: &BranchPoint,
    opts: &Options,
) -> Result<Option<BranchPoint>> {
    let n = eng.n();
    let at = |sig: f64| -> Result<(Y, Y, BranchPoint)> {
        let (yc, _) = eng.correct(&(y + t * sig), t)?;
        let tc = eng.tangent(&yc, Some(t))?;
        let pt = eng.point(&yc, &tc, s + sig, kind)?;
        Ok((yc, tc, pt))
    };
    let (_, _, end) = match at(h) {
        Ok(v) => v,
        Err(_) => return Ok(None),
    };
    let omega = crossing_frequency(&prev.eigenvalues, &end.eigenvalues);
    // The test function, signed so that it changes sign across the point.
    let test = |pt: &BranchPoint| -> f64 {
        match kind {
            PointKind::Fold => pt.dp_ds,
            PointKind::Hopf => {
                let w = omega.unwrap_or(0.0);
                complex_upper(&pt.eigenvalues)
                    .iter()
                    .min_by(|a, b| (a.im - w).abs().total_cmp(&(b.im - w).abs()))
                    .map_or(0.0, |e| e.re)
            }
            _ => pt
                .eigenvalues
                .iter()
                .filter(|e| e.im.abs() <= 1e-6 * (1.0 + e.re.abs()))
                .map(|e| e.re)
                .min_by(|a, b| a.abs().total_cmp(&b.abs()))
                .unwrap_or(0.0),
        }
    };
    let (mut lo, mut hi) = (0.0, h);
    let (mut f_lo, f_hi) = (test(prev), test(&end));
    if f_lo == 0.0 {
        let mut p = prev.clone();
        p.kind = kind;
        return Ok(Some(p));
    }
    if (f_lo > 0.0) == (f_hi > 0.0) {
        // The crossing is not bracketed by this test function (for example
        // two eigenvalues crossing at once): report the end of the step.
        let mut p = end;
        p.kind = kind;
        return Ok(Some(p));
    }
    let mut best = end;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let (_, _, pm) = match at(mid) {
            Ok(v) => v,
            Err(_) => break,
        };
        let fm = test(&pm);
        let p_lo_ = y[n] * eng.scale + (lo * t[n]) * eng.scale;
        let p_hi_ = y[n] * eng.scale + (hi * t[n]) * eng.scale;
        if (fm > 0.0) == (f_lo > 0.0) {
            lo = mid;
            f_lo = fm;
        } else {
            hi = mid;
        }
        best = pm;
        if (p_hi_ - p_lo_).abs() < opts.locate_tol && (hi - lo) < 1e-9 {
            break;
        }
        if (hi - lo) * eng.scale.max(1.0) < opts.locate_tol * 1e-3 {
            break;
        }
    }
    best.kind = kind;
    Ok(Some(best))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x' = μ − x²`: equilibria `x = ±sqrt(μ)`, a fold at `μ = 0`;
    /// the eigenvalue is `−2x` (stable on the upper branch).
    struct SaddleNode;
    impl Problem for SaddleNode {
        fn dim(&self) -> usize {
            1
        }
        fn residual(&self, x: &DVector<f64>, p: f64) -> Result<DVector<f64>> {
            Ok(DVector::from_element(1, p - x[0] * x[0]))
        }
        fn eigenvalues(&self, x: &DVector<f64>, _p: f64) -> Result<Vec<Complex<f64>>> {
            Ok(vec![Complex::new(-2.0 * x[0], 0.0)])
        }
    }

    #[test]
    fn saddle_node_fold_is_located() {
        // Start on the stable branch at μ = 1, head towards μ = −1: the
        // branch folds at μ = 0 and returns along x = −sqrt(μ).
        let opts = Options::new(1.0, -1.0);
        let b = continue_branch(&SaddleNode, &DVector::from_element(1, 1.0), &opts).unwrap();
        let folds: Vec<_> = b
            .points
            .iter()
            .filter(|p| p.kind == PointKind::Fold)
            .collect();
        assert_eq!(
            folds.len(),
            1,
            "{:?}",
            b.points.iter().map(|p| (p.p, p.kind)).collect::<Vec<_>>()
        );
        assert!(folds[0].p.abs() < 1e-6, "fold at {}", folds[0].p);
        assert!(
            folds[0].x[0].abs() < 2e-3,
            "x at the fold {}",
            folds[0].x[0]
        );
        // Stability changes at the fold: stable before, unstable after.
        let before = b
            .points
            .iter()
            .take_while(|p| p.kind != PointKind::Fold)
            .all(|p| p.unstable == 0);
        let after = b
            .points
            .iter()
            .skip_while(|p| p.kind != PointKind::Fold)
            .skip(1)
            .filter(|p| p.x[0] < -1e-3)
            .all(|p| p.unstable == 1);
        assert!(before && after);
        // Every point lies on x² = μ.
        assert!(b
            .points
            .iter()
            .all(|p| (p.x[0] * p.x[0] - p.p).abs() < 1e-9));
        assert!(b.end_reason.contains("turned back"), "{}", b.end_reason);
    }

    /// Hopf normal form `x' = μx − y − x r²`, `y' = x + μy − y r²`: the
    /// origin is an equilibrium for every μ, eigenvalues `μ ± i`.
    struct HopfNormal;
    impl Problem for HopfNormal {
        fn dim(&self) -> usize {
            2
        }
        fn residual(&self, x: &DVector<f64>, p: f64) -> Result<DVector<f64>> {
            let r2 = x[0] * x[0] + x[1] * x[1];
            Ok(DVector::from_column_slice(&[
                p * x[0] - x[1] - x[0] * r2,
                x[0] + p * x[1] - x[1] * r2,
            ]))
        }
        fn eigenvalues(&self, x: &DVector<f64>, p: f64) -> Result<Vec<Complex<f64>>> {
            let j = nalgebra::Matrix2::new(
                p - 3.0 * x[0] * x[0] - x[1] * x[1],
                -1.0 - 2.0 * x[0] * x[1],
                1.0 - 2.0 * x[0] * x[1],
                p - x[0] * x[0] - 3.0 * x[1] * x[1],
            );
            Ok(j.complex_eigenvalues().iter().copied().collect())
        }
    }

    #[test]
    fn hopf_point_is_located() {
        let opts = Options::new(-0.5, 0.7);
        let b = continue_branch(&HopfNormal, &DVector::from_element(2, 0.0), &opts).unwrap();
        let hopf: Vec<_> = b
            .points
            .iter()
            .filter(|p| p.kind == PointKind::Hopf)
            .collect();
        assert_eq!(hopf.len(), 1);
        assert!(hopf[0].p.abs() < 1e-6, "Hopf at {}", hopf[0].p);
        assert!((hopf[0].lead().im.abs() - 1.0).abs() < 1e-6);
        assert!(b
            .points
            .iter()
            .filter(|p| p.p < -1e-3)
            .all(|p| p.unstable == 0));
        assert!(b
            .points
            .iter()
            .filter(|p| p.p > 1e-3)
            .all(|p| p.unstable == 2));
        assert!(b.bifurcations().iter().all(|p| p.kind != PointKind::Fold));
        assert!(b.end_reason.contains("end of the parameter range"));
        assert!((b.points.last().unwrap().p - 0.7).abs() < 1e-12);
    }
}
