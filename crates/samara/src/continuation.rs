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

use crate::config::Config;
use crate::error::{Error, Result};
use crate::seed::Seed;
use crate::steady::{self, Equilibrium, X};
use nalgebra::{Complex, DMatrix, DVector, Matrix3};
use serde::Serialize;
use std::cell::RefCell;
use std::rc::Rc;

/// An equilibrium problem `F(x, p) = 0`.
pub trait Problem {
    /// Number of unknowns.
    fn dim(&self) -> usize;
    /// The residual.
    fn residual(&self, x: &DVector<f64>, p: f64) -> Result<DVector<f64>>;
    /// Eigenvalues of the dynamics linearised at the equilibrium `(x, p)`
    /// (trivial modes removed).
    fn eigenvalues(&self, x: &DVector<f64>, p: f64) -> Result<Vec<Complex<f64>>>;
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
                    end_reason = format!("continuation failed at p = {:.6}: {e}", y[n] * eng.scale);
                    break;
                }
                continue;
            }
        };
        let prev = points.last().cloned().expect("start point");
        let mut next = match eng.point(&yn, &tn, s + h, PointKind::Regular) {
            Ok(p) => p,
            Err(e) => {
                end_reason = format!("stopped at p = {:.6}: {e}", yn[n] * eng.scale);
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

/// What a seed's continuation parameter is.
#[derive(Debug, Clone)]
pub enum Param {
    /// A numeric configuration key.
    Key {
        /// The base configuration.
        base: Box<Config>,
        /// The key path.
        key: String,
    },
    /// `I(s) = (1 − s) I_0 + s I_1` in B axes, everything else of `seed`.
    Homotopy {
        /// The seed at `s = 0` (its CG and geometry are kept).
        seed: Box<Seed>,
        /// Inertia at `s = 0`.
        i0: Matrix3<f64>,
        /// Inertia at `s = 1`.
        i1: Matrix3<f64>,
    },
}

impl Param {
    /// The seed at parameter `p`.
    pub fn seed(&self, p: f64) -> Result<Seed> {
        match self {
            Param::Key { base, key } => Seed::from_config(&base.with_number(key, p)?),
            Param::Homotopy { seed, i0, i1 } => Ok(seed.with_inertia(i0 * (1.0 - p) + i1 * p)),
        }
    }

    /// A short name for output (`s` for the homotopy).
    pub fn name(&self) -> String {
        match self {
            Param::Key { key, .. } => key.clone(),
            Param::Homotopy { .. } => "s".into(),
        }
    }
}

/// The seed's steady autorotation as a continuation problem.
pub struct SeedProblem {
    /// The parameter.
    pub param: Param,
    cache: RefCell<Vec<(u64, Rc<Seed>)>>,
}

impl SeedProblem {
    /// A problem over `param`.
    pub fn new(param: Param) -> SeedProblem {
        SeedProblem {
            param,
            cache: RefCell::new(Vec::new()),
        }
    }

    /// The (cached) seed at `p`.
    pub fn seed(&self, p: f64) -> Result<Rc<Seed>> {
        let key = p.to_bits();
        if let Some((_, s)) = self.cache.borrow().iter().find(|(k, _)| *k == key) {
            return Ok(s.clone());
        }
        let s = Rc::new(self.param.seed(p)?);
        let mut c = self.cache.borrow_mut();
        if c.len() >= 6 {
            c.remove(0);
        }
        c.push((key, s.clone()));
        Ok(s)
    }
}

fn to_x(x: &DVector<f64>) -> X {
    X::from_column_slice(x.as_slice())
}

impl Problem for SeedProblem {
    fn dim(&self) -> usize {
        6
    }
    fn residual(&self, x: &DVector<f64>, p: f64) -> Result<DVector<f64>> {
        let seed = self.seed(p)?;
        let r = steady::residual(&seed, &to_x(x));
        Ok(DVector::from_column_slice(r.as_slice()))
    }
    fn eigenvalues(&self, x: &DVector<f64>, p: f64) -> Result<Vec<Complex<f64>>> {
        let seed = self.seed(p)?;
        let eq = Equilibrium {
            x: to_x(x),
            residual: 0.0,
            iterations: 0,
        };
        Ok(steady::stability(&seed, &eq)
            .eigenvalues
            .iter()
            .map(|e| Complex::new(e[0], e[1]))
            .collect())
    }
}

/// Where to start a branch in `[start, stop]`: `start` itself when it has
/// a stable steady autorotation, else the first of `tries` evenly spaced
/// values that has a stable one, else the first that has any (a
/// simulation of the case provides each guess). Several branches can
/// coexist; the stable one is the one that matters for autorotation.
pub fn find_start(
    prob: &SeedProblem,
    cfg: &Config,
    start: f64,
    stop: f64,
    tries: usize,
) -> Result<(f64, Equilibrium)> {
    let mut last = None;
    let mut first_any: Option<(f64, Equilibrium)> = None;
    for k in 0..=tries.max(1) {
        let p = start + (stop - start) * k as f64 / tries.max(1) as f64;
        let seed = match prob.seed(p) {
            Ok(s) => s,
            Err(e) => {
                last = Some(e);
                continue;
            }
        };
        match steady::solve_case(&seed, cfg, 30.0) {
            Ok(eq) => {
                if steady::stability(&seed, &eq).stable {
                    return Ok((p, eq));
                }
                first_any.get_or_insert((p, eq));
            }
            Err(e) => last = Some(e),
        }
    }
    first_any.ok_or_else(|| {
        Error::Numerical(format!(
            "no steady autorotation anywhere in {} = {start}..{stop} ({} tries); the last attempt: {}",
            prob.param.name(),
            tries + 1,
            last.map_or_else(|| "no attempt".to_string(), |e| e.to_string())
        ))
    })
}

/// Continues over `[start, stop]`: from `start` if it has a steady
/// autorotation, otherwise from the first value inside the range that has
/// one, in both directions (the two halves joined, in parameter order at
/// the joint).
pub fn continue_range(
    prob: &SeedProblem,
    cfg: &Config,
    start: f64,
    stop: f64,
    opts: &Options,
) -> Result<Branch> {
    let (p0, eq) = find_start(prob, cfg, start, stop, 40)?;
    let forward = continue_branch(
        prob,
        &DVector::from_column_slice(eq.x.as_slice()),
        &Options {
            p_start: p0,
            p_stop: stop,
            ..*opts
        },
    )?;
    if p0 == start {
        return Ok(forward);
    }
    let backward = continue_branch(
        prob,
        &DVector::from_column_slice(eq.x.as_slice()),
        &Options {
            p_start: p0,
            p_stop: start,
            ..*opts
        },
    )?;
    // Backward branch reversed, then the forward one from its second point.
    let s_max = backward.points.last().map_or(0.0, |p| p.s);
    let mut points: Vec<BranchPoint> = backward
        .points
        .into_iter()
        .rev()
        .map(|mut p| {
            p.s = s_max - p.s;
            p.dp_ds = -p.dp_ds;
            if p.kind == PointKind::Start {
                p.kind = PointKind::Regular;
            } else if p.kind == PointKind::End {
                p.kind = PointKind::Start;
            }
            p
        })
        .collect();
    for mut p in forward.points.into_iter().skip(1) {
        p.s += s_max;
        points.push(p);
    }
    Ok(Branch {
        points,
        end_reason: format!(
            "started inside the range at {} = {p0} (none at {start}); towards {start}: {}; towards {stop}: {}",
            prob.param.name(),
            backward.end_reason,
            forward.end_reason
        ),
    })
}

/// Continues a seed's branch from a solved equilibrium.
pub fn continue_equilibrium(
    prob: &SeedProblem,
    eq: &Equilibrium,
    opts: &Options,
) -> Result<Branch> {
    continue_branch(prob, &DVector::from_column_slice(eq.x.as_slice()), opts)
}

/// Columns of `branch.csv`.
pub const BRANCH_COLUMNS: &[&str] = &[
    "index",
    "kind",
    "p",
    "s",
    "u_x",
    "u_y",
    "u_z",
    "omega",
    "beta_deg",
    "theta_deg",
    "w_d",
    "lambda",
    "r_gyration",
    "stable",
    "unstable",
    "lead_re",
    "lead_im",
    "dp_ds",
];

/// A branch point's row.
pub fn branch_row(prob: &SeedProblem, i: usize, pt: &BranchPoint) -> Vec<String> {
    use crate::study::fmt_f64;
    let eq = Equilibrium {
        x: to_x(&pt.x),
        residual: 0.0,
        iterations: 0,
    };
    let q = prob.seed(pt.p).map(|s| eq.quantities(&s));
    let lead = pt.lead();
    let mut row = vec![
        i.to_string(),
        pt.kind.as_str().to_string(),
        fmt_f64(pt.p),
        fmt_f64(pt.s),
    ];
    row.extend(pt.x.iter().take(4).map(|&v| fmt_f64(v)));
    row.push(fmt_f64(pt.x[4].to_degrees()));
    row.push(fmt_f64(pt.x[5].to_degrees()));
    match q {
        Ok(q) => {
            row.push(fmt_f64(q.w_d));
            row.push(fmt_f64(q.lambda));
            row.push(fmt_f64(q.r_gyration));
        }
        Err(_) => row.extend((0..3).map(|_| String::new())),
    }
    row.push((pt.unstable == 0).to_string());
    row.push(pt.unstable.to_string());
    row.push(fmt_f64(lead.re));
    row.push(fmt_f64(lead.im));
    row.push(fmt_f64(pt.dp_ds));
    row
}

/// The JSON summary of a special point.
#[derive(Debug, Clone, Serialize)]
pub struct Special {
    /// `"fold"`, `"hopf"` or `"branch_point"`.
    #[serde(rename = "type")]
    pub kind: PointKind,
    /// Parameter value.
    pub p: f64,
    /// Steady quantities there.
    pub steady: Option<steady::Quantities>,
    /// The least-damped eigenvalue `[re, im]` there.
    pub lead_eigenvalue: [f64; 2],
}

/// Writes `branch.csv` and `continuation.json` into `dir` and returns the
/// JSON summary (bifurcations listed with their type and the parameter
/// under its own name, `s` for the homotopy).
pub fn write_outputs(
    dir: &std::path::Path,
    prob: &SeedProblem,
    branch: &Branch,
    range: (f64, f64),
    wall_s: f64,
    command: &str,
) -> Result<serde_json::Value> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let table = crate::study::Table {
        header: BRANCH_COLUMNS.iter().map(|c| c.to_string()).collect(),
        rows: branch
            .points
            .iter()
            .enumerate()
            .map(|(i, p)| branch_row(prob, i, p))
            .collect(),
    };
    table.write(&dir.join("branch.csv"))?;
    let name = prob.param.name();
    let specials: Vec<serde_json::Value> = branch
        .bifurcations()
        .into_iter()
        .map(|pt| {
            let eq = Equilibrium {
                x: to_x(&pt.x),
                residual: 0.0,
                iterations: 0,
            };
            let q = prob.seed(pt.p).ok().map(|s| eq.quantities(&s));
            let lead = pt.lead();
            let mut m = serde_json::Map::new();
            m.insert("type".into(), serde_json::json!(pt.kind.as_str()));
            m.insert(name.clone(), serde_json::json!(pt.p));
            m.insert("p".into(), serde_json::json!(pt.p));
            m.insert("steady".into(), serde_json::to_value(q).unwrap_or_default());
            m.insert(
                "lead_eigenvalue".into(),
                serde_json::json!([lead.re, lead.im]),
            );
            m.insert("unstable_after".into(), serde_json::json!(pt.unstable));
            serde_json::Value::Object(m)
        })
        .collect();
    // Stability along the branch as intervals of the parameter, in branch order.
    let mut segments = Vec::new();
    let mut start = 0;
    for i in 1..=branch.points.len() {
        let stable = |k: usize| branch.points[k].unstable == 0;
        if i == branch.points.len() || stable(i) != stable(start) {
            segments.push(serde_json::json!({
                "stable": stable(start),
                "from": branch.points[start].p,
                "to": branch.points[i - 1].p,
            }));
            start = i;
        }
    }
    let v = serde_json::json!({
        "command": command,
        "parameter": name,
        "range": [range.0, range.1],
        "points": branch.points.len(),
        "end": branch.end_reason,
        "bifurcations": specials,
        "stability_segments": segments,
        "wall_s": wall_s,
        "branch_csv": dir.join("branch.csv"),
    });
    let path = dir.join("continuation.json");
    std::fs::write(
        &path,
        serde_json::to_string_pretty(&v).expect("json") + "\n",
    )
    .map_err(|e| Error::io(&path, e))?;
    Ok(v)
}

/// The inertia homotopy of a case: from its imposed inertia (`s = 0`) to
/// the exact inertia of its geometry (`s = 1`), CG and everything else
/// kept.
pub fn inertia_homotopy(cfg: &Config) -> Result<Param> {
    if cfg.mass.inertia == crate::config::InertiaSource::Geometry {
        return Err(Error::Request(
            "--homotopy thesis-inertia needs a case with imposed inertia (mass.inertia = \"principal\" or \"tensor\"), \
             such as the thesis preset; this case already uses the exact inertia"
                .into(),
        ));
    }
    let seed = Seed::from_config(cfg)?;
    let mut exact_cfg = cfg.clone();
    exact_cfg.mass.inertia = crate::config::InertiaSource::Geometry;
    let exact = Seed::from_config(&exact_cfg)?;
    Ok(Param::Homotopy {
        i0: seed.mass.inertia_b,
        i1: exact.mass.inertia_b,
        seed: Box::new(seed),
    })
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
