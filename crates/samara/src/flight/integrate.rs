//! Stage 5: time integration behind one trait.
//!
//! `ab4` (4-step Adams–Bashforth started by three RK4 steps — never Euler,
//! which is what cost the thesis its order), `rk4`, `dp5` (Dormand–Prince's
//! 5th-order solution at fixed step) and `adaptive` (Dormand–Prince 5(4)
//! with error control and 4th-order dense output). All are generic over the
//! state dimension so the same code integrates the 13-state flight and the
//! 9-state body-frame system of the steady solvers.
//!
//! Every method hands the driver the derivative and the auxiliary output
//! (the aerodynamic loads) of the *accepted* point, which the next step needs
//! anyway; sampling loads costs nothing extra for the fixed-step methods.

use crate::config::MethodKind;
use nalgebra::SVector;

/// A first-order system `dy/dt = f(t, y)` with optional auxiliary output of
/// each evaluation and an optional projection onto the constraint manifold.
pub trait OdeSystem<const N: usize> {
    /// What an evaluation reports besides the derivative.
    type Aux: Copy + Default;
    /// The derivative and the auxiliary output.
    fn eval(&self, t: f64, y: &SVector<f64, N>) -> (SVector<f64, N>, Self::Aux);
    /// Projects a state back onto the constraints after a step (default: none).
    fn project(&self, _y: &mut SVector<f64, N>) {}
    /// Readies what the right-hand side reads besides the state before a
    /// step from `(t, y)` that may reach `t + h` (default: nothing). This is
    /// the one place a system's own evolving data (the gusts a flight meets,
    /// drawn on their own grid) may change: every integrator calls it
    /// before each step it tries, so that [`OdeSystem::eval`] stays a pure
    /// function of `(t, y)` over the step.
    fn prepare(&mut self, _t: f64, _y: &SVector<f64, N>, _h: f64) {}
}

/// An accepted point of the solution.
#[derive(Debug, Clone, Copy)]
pub struct Point<const N: usize, A> {
    /// Time.
    pub t: f64,
    /// State.
    pub y: SVector<f64, N>,
    /// Derivative at `(t, y)`.
    pub f: SVector<f64, N>,
    /// Auxiliary output at `(t, y)`.
    pub aux: A,
}

/// Why integration stopped before the requested time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// The state became NaN or infinite at time `t`.
    NonFinite {
        /// Time of the first non-finite state.
        t: f64,
    },
    /// The adaptive step size fell below round-off at time `t`.
    StepTooSmall {
        /// Time reached.
        t: f64,
    },
}

/// Counters of work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive only).
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
}

/// One integration method.
pub trait Integrator<const N: usize, S: OdeSystem<N>> {
    /// The method's configuration name.
    fn name(&self) -> &'static str;
    /// The current point.
    fn current(&self) -> &Point<N, S::Aux>;
    /// Advances to exactly `t_next` (> current time) and returns the point
    /// there. Fixed-step methods take one step of `t_next − t`; the adaptive
    /// method takes as many as its tolerance needs and interpolates.
    fn advance(&mut self, sys: &mut S, t_next: f64) -> Result<Point<N, S::Aux>, Failure>;
    /// Work done so far.
    fn stats(&self) -> StepStats;
}

/// Tolerances of the adaptive method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
}

/// Builds the integrator a configuration names, started at `(t0, y0)`.
pub fn make<'s, const N: usize, S: OdeSystem<N> + 's>(
    method: MethodKind,
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    tol: Tolerances,
) -> Box<dyn Integrator<N, S> + 's> {
    match method {
        MethodKind::Ab4 => Box::new(Ab4::new(sys, t0, y0)),
        MethodKind::Rk4 => Box::new(Rk4::new(sys, t0, y0)),
        MethodKind::Dp5 => Box::new(Dp5Fixed::new(sys, t0, y0)),
        MethodKind::Adaptive => Box::new(Adaptive::new(sys, t0, y0, tol)),
    }
}

fn start<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    mut y0: SVector<f64, N>,
) -> Point<N, S::Aux> {
    sys.project(&mut y0);
    sys.prepare(t0, &y0, 0.0);
    let (f, aux) = sys.eval(t0, &y0);
    Point {
        t: t0,
        y: y0,
        f,
        aux,
    }
}

fn finite<const N: usize>(y: &SVector<f64, N>) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// One classical RK4 step from `p` of size `h`; returns the new point and
/// uses 4 evaluations (3 stages + the derivative at the new point).
#[inline]
fn rk4_step<const N: usize, S: OdeSystem<N>>(
    sys: &S,
    p: &Point<N, S::Aux>,
    h: f64,
) -> Point<N, S::Aux> {
    let (t, y) = (p.t, &p.y);
    let k1 = &p.f;
    let (k2, _) = sys.eval(t + 0.5 * h, &(y + k1 * (0.5 * h)));
    let (k3, _) = sys.eval(t + 0.5 * h, &(y + k2 * (0.5 * h)));
    let (k4, _) = sys.eval(t + h, &(y + k3 * h));
    let mut y1 = y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    sys.project(&mut y1);
    let (f, aux) = sys.eval(t + h, &y1);
    Point {
        t: t + h,
        y: y1,
        f,
        aux,
    }
}

/// Classical fixed-step RK4.
pub struct Rk4<const N: usize, A> {
    cur: Point<N, A>,
    stats: StepStats,
}

impl<const N: usize, A: Copy> Rk4<N, A> {
    /// Starts at `(t0, y0)`.
    pub fn new<S: OdeSystem<N, Aux = A>>(sys: &mut S, t0: f64, y0: SVector<f64, N>) -> Self {
        Rk4 {
            cur: start(sys, t0, y0),
            stats: StepStats {
                rhs_evals: 1,
                ..Default::default()
            },
        }
    }
}

impl<const N: usize, S: OdeSystem<N>> Integrator<N, S> for Rk4<N, S::Aux> {
    fn name(&self) -> &'static str {
        "rk4"
    }
    fn current(&self) -> &Point<N, S::Aux> {
        &self.cur
    }
    fn advance(&mut self, sys: &mut S, t_next: f64) -> Result<Point<N, S::Aux>, Failure> {
        let h = t_next - self.cur.t;
        sys.prepare(self.cur.t, &self.cur.y, h);
        let p = rk4_step(sys, &self.cur, h);
        self.stats.steps += 1;
        self.stats.rhs_evals += 4;
        if !finite(&p.y) {
            return Err(Failure::NonFinite { t: p.t });
        }
        self.cur = Point { t: t_next, ..p };
        Ok(self.cur)
    }
    fn stats(&self) -> StepStats {
        self.stats
    }
}

/// 4-step Adams–Bashforth, `y₊ = y + h/24 (55 f₀ − 59 f₋₁ + 37 f₋₂ − 9 f₋₃)`,
/// with the first three steps by RK4 so the start is 4th order too. Steps
/// must be equal (the driver guarantees it).
pub struct Ab4<const N: usize, A> {
    cur: Point<N, A>,
    /// Derivatives at the previous three points, a ring: the newest at
    /// `newest` (no copies of the history per step).
    past: [SVector<f64, N>; 3],
    newest: usize,
    filled: usize,
    stats: StepStats,
}

impl<const N: usize, A: Copy> Ab4<N, A> {
    /// Starts at `(t0, y0)`.
    pub fn new<S: OdeSystem<N, Aux = A>>(sys: &mut S, t0: f64, y0: SVector<f64, N>) -> Self {
        Ab4 {
            cur: start(sys, t0, y0),
            past: [SVector::zeros(); 3],
            newest: 0,
            filled: 0,
            stats: StepStats {
                rhs_evals: 1,
                ..Default::default()
            },
        }
    }
}

impl<const N: usize, S: OdeSystem<N>> Integrator<N, S> for Ab4<N, S::Aux> {
    fn name(&self) -> &'static str {
        "ab4"
    }
    fn current(&self) -> &Point<N, S::Aux> {
        &self.cur
    }
    fn advance(&mut self, sys: &mut S, t_next: f64) -> Result<Point<N, S::Aux>, Failure> {
        let h = t_next - self.cur.t;
        sys.prepare(self.cur.t, &self.cur.y, h);
        let p = if self.filled < 3 {
            self.stats.rhs_evals += 4;
            rk4_step(sys, &self.cur, h)
        } else {
            let n = self.newest;
            let (f1, f2, f3) = (
                &self.past[n],
                &self.past[(n + 2) % 3],
                &self.past[(n + 1) % 3],
            );
            let f0 = &self.cur.f;
            let mut y1 = self.cur.y + (f0 * 55.0 - f1 * 59.0 + f2 * 37.0 - f3 * 9.0) * (h / 24.0);
            sys.project(&mut y1);
            let (f, aux) = sys.eval(t_next, &y1);
            self.stats.rhs_evals += 1;
            Point {
                t: t_next,
                y: y1,
                f,
                aux,
            }
        };
        self.stats.steps += 1;
        if !finite(&p.y) {
            return Err(Failure::NonFinite { t: t_next });
        }
        self.newest = (self.newest + 1) % 3;
        self.past[self.newest] = self.cur.f;
        self.filled = (self.filled + 1).min(3);
        self.cur = Point { t: t_next, ..p };
        Ok(self.cur)
    }
    fn stats(&self) -> StepStats {
        self.stats
    }
}

/// Dormand–Prince 5(4) coefficients.
mod dp {
    pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    pub const A2: [f64; 1] = [1.0 / 5.0];
    pub const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
    pub const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
    pub const A5: [f64; 4] = [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
    ];
    pub const A6: [f64; 5] = [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
    ];
    /// 5th-order weights (also the last stage row, FSAL).
    pub const B: [f64; 6] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ];
    /// Error weights `b5 − b4` for stages 1..7.
    pub const E: [f64; 7] = [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];
    /// Dense-output weights (Hairer, Nørsett & Wanner).
    pub const D: [f64; 7] = [
        -12715105075.0 / 11282082432.0,
        0.0,
        87487479700.0 / 32700410799.0,
        -10690763975.0 / 1880347072.0,
        701980252875.0 / 199316789632.0,
        -1453857185.0 / 822651844.0,
        69997945.0 / 29380423.0,
    ];
}

/// The stages of one Dormand–Prince step from `p` with step `h`. Returns
/// the 5th-order solution (projected), its derivative and aux (the FSAL
/// stage), and the seven stage derivatives.
#[allow(clippy::type_complexity)]
fn dp_stages<const N: usize, S: OdeSystem<N>>(
    sys: &S,
    p: &Point<N, S::Aux>,
    h: f64,
) -> (
    SVector<f64, N>,
    SVector<f64, N>,
    S::Aux,
    [SVector<f64, N>; 7],
) {
    use dp::*;
    let (t, y) = (p.t, &p.y);
    let k1 = p.f;
    let (k2, _) = sys.eval(t + C[1] * h, &(y + k1 * (h * A2[0])));
    let (k3, _) = sys.eval(t + C[2] * h, &(y + (k1 * A3[0] + k2 * A3[1]) * h));
    let (k4, _) = sys.eval(
        t + C[3] * h,
        &(y + (k1 * A4[0] + k2 * A4[1] + k3 * A4[2]) * h),
    );
    let (k5, _) = sys.eval(
        t + C[4] * h,
        &(y + (k1 * A5[0] + k2 * A5[1] + k3 * A5[2] + k4 * A5[3]) * h),
    );
    let (k6, _) = sys.eval(
        t + h,
        &(y + (k1 * A6[0] + k2 * A6[1] + k3 * A6[2] + k4 * A6[3] + k5 * A6[4]) * h),
    );
    let mut y1 = y + (k1 * B[0] + k3 * B[2] + k4 * B[3] + k5 * B[4] + k6 * B[5]) * h;
    sys.project(&mut y1);
    // FSAL: the last stage is the derivative at the (projected) new point.
    let (k7, aux) = sys.eval(t + h, &y1);
    (y1, k7, aux, [k1, k2, k3, k4, k5, k6, k7])
}

/// Dormand–Prince's 5th-order solution at a fixed step (no error control).
pub struct Dp5Fixed<const N: usize, A> {
    cur: Point<N, A>,
    stats: StepStats,
}

impl<const N: usize, A: Copy> Dp5Fixed<N, A> {
    /// Starts at `(t0, y0)`.
    pub fn new<S: OdeSystem<N, Aux = A>>(sys: &mut S, t0: f64, y0: SVector<f64, N>) -> Self {
        Dp5Fixed {
            cur: start(sys, t0, y0),
            stats: StepStats {
                rhs_evals: 1,
                ..Default::default()
            },
        }
    }
}

impl<const N: usize, S: OdeSystem<N>> Integrator<N, S> for Dp5Fixed<N, S::Aux> {
    fn name(&self) -> &'static str {
        "dp5"
    }
    fn current(&self) -> &Point<N, S::Aux> {
        &self.cur
    }
    fn advance(&mut self, sys: &mut S, t_next: f64) -> Result<Point<N, S::Aux>, Failure> {
        let h = t_next - self.cur.t;
        sys.prepare(self.cur.t, &self.cur.y, h);
        let (y1, f1, aux, _) = dp_stages(sys, &self.cur, h);
        self.stats.steps += 1;
        self.stats.rhs_evals += 6;
        if !finite(&y1) {
            return Err(Failure::NonFinite { t: t_next });
        }
        self.cur = Point {
            t: t_next,
            y: y1,
            f: f1,
            aux,
        };
        Ok(self.cur)
    }
    fn stats(&self) -> StepStats {
        self.stats
    }
}

/// Dormand–Prince 5(4) with error control and dense output.
pub struct Adaptive<const N: usize, A> {
    cur: Point<N, A>,
    /// Start of the last accepted step and its dense-output coefficients.
    prev_t: f64,
    h_last: f64,
    rcont: [SVector<f64, N>; 5],
    h: f64,
    tol: Tolerances,
    stats: StepStats,
}

impl<const N: usize, A: Copy> Adaptive<N, A> {
    /// Starts at `(t0, y0)` with tolerances `tol`.
    pub fn new<S: OdeSystem<N, Aux = A>>(
        sys: &mut S,
        t0: f64,
        y0: SVector<f64, N>,
        tol: Tolerances,
    ) -> Self {
        let cur = start(sys, t0, y0);
        // Initial step from the scales of y and f (Hairer's heuristic, first part).
        let sc = cur.y.map(|v| tol.atol + tol.rtol * v.abs());
        let d0 = (cur.y.component_div(&sc)).norm() / (N as f64).sqrt();
        let d1 = (cur.f.component_div(&sc)).norm() / (N as f64).sqrt();
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        Adaptive {
            prev_t: t0,
            h_last: 0.0,
            rcont: [cur.y; 5],
            cur,
            h: h0.min(0.1),
            tol,
            stats: StepStats {
                rhs_evals: 1,
                ..Default::default()
            },
        }
    }

    /// Current step-size proposal.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    fn dense(&self, t: f64) -> SVector<f64, N> {
        let th = (t - self.prev_t) / self.h_last;
        let th1 = 1.0 - th;
        let [r1, r2, r3, r4, r5] = &self.rcont;
        r1 + (r2 + (r3 + (r4 + r5 * th1) * th) * th1) * th
    }

    /// Takes one accepted step (retrying with smaller steps as needed).
    fn step<S: OdeSystem<N, Aux = A>>(&mut self, sys: &mut S) -> Result<(), Failure> {
        loop {
            let h = self.h;
            if h.abs() <= 1e-14 * self.cur.t.abs().max(1.0) {
                return Err(Failure::StepTooSmall { t: self.cur.t });
            }
            sys.prepare(self.cur.t, &self.cur.y, h);
            let (y1, f1, aux, k) = dp_stages(sys, &self.cur, h);
            self.stats.rhs_evals += 6;
            // Max norm: every component within its own tolerance (an RMS
            // norm would let a few fast components exceed it).
            let mut err: f64 = 0.0;
            for i in 0..N {
                let e: f64 = (0..7).map(|s| dp::E[s] * k[s][i]).sum::<f64>() * h;
                let sc = self.tol.atol + self.tol.rtol * self.cur.y[i].abs().max(y1[i].abs());
                err = err.max((e / sc).abs());
            }
            if !err.is_finite() || !finite(&y1) {
                // Shrink hard; a state that is non-finite at every step size
                // ends the run through the underflow check above.
                self.h *= 0.1;
                self.stats.rejected += 1;
                if self.h.abs() <= 1e-14 * self.cur.t.abs().max(1.0) {
                    return Err(Failure::NonFinite { t: self.cur.t });
                }
                continue;
            }
            let fac = (0.9 * err.powf(-0.2)).clamp(0.2, 5.0);
            if err <= 1.0 {
                let y0 = self.cur.y;
                let dy = y1 - y0;
                let bspl = k[0] * h - dy;
                let r5 = (0..7).fold(SVector::<f64, N>::zeros(), |acc, s| {
                    acc + k[s] * (dp::D[s] * h)
                });
                self.rcont = [y0, dy, bspl, dy - k[6] * h - bspl, r5];
                self.prev_t = self.cur.t;
                self.h_last = h;
                self.cur = Point {
                    t: self.cur.t + h,
                    y: y1,
                    f: f1,
                    aux,
                };
                self.stats.steps += 1;
                self.h = h * fac;
                return Ok(());
            }
            self.stats.rejected += 1;
            self.h = h * fac.min(1.0);
        }
    }
}

impl<const N: usize, S: OdeSystem<N>> Integrator<N, S> for Adaptive<N, S::Aux> {
    fn name(&self) -> &'static str {
        "adaptive"
    }
    fn current(&self) -> &Point<N, S::Aux> {
        &self.cur
    }
    fn advance(&mut self, sys: &mut S, t_next: f64) -> Result<Point<N, S::Aux>, Failure> {
        while self.cur.t < t_next {
            self.step(sys)?;
        }
        let mut y = if self.cur.t == t_next {
            self.cur.y
        } else {
            self.dense(t_next)
        };
        sys.project(&mut y);
        let (f, aux) = sys.eval(t_next, &y);
        self.stats.rhs_evals += 1;
        Ok(Point {
            t: t_next,
            y,
            f,
            aux,
        })
    }
    fn stats(&self) -> StepStats {
        self.stats
    }
}

/// What the observer of [`run`] asks for next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Keep going.
    Continue,
    /// Stop here.
    Stop,
}

/// How a [`run`] ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// Reached the end time.
    EndTime,
    /// The observer stopped it.
    Stopped,
    /// The integrator failed.
    Failed(Failure),
}

/// Integrates from `(t0, y0)` on the grid `t_k = t0 + k dt` up to `t_end`
/// (the last grid point at or just past it), calling `observe` at `t0` and
/// at every grid point. Fixed-step methods step exactly on the grid; the
/// adaptive one interpolates onto it.
#[allow(clippy::too_many_arguments)]
pub fn run<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    method: MethodKind,
    t0: f64,
    y0: SVector<f64, N>,
    dt: f64,
    t_end: f64,
    tol: Tolerances,
    observe: impl FnMut(&Point<N, S::Aux>) -> Control,
) -> (End, Point<N, S::Aux>, StepStats) {
    run_late(sys, method, t0, y0, dt, None, t_end, tol, observe)
}

/// When a run's step grows, and to what: from the first grid point at or
/// past `from`, steps of `dt` (RK4 alone, whose steps need not be equal;
/// `integrator.late_dt`, MODEL §12.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateStep {
    /// The time it takes over.
    pub from: f64,
    /// The step.
    pub dt: f64,
}

/// [`run`] whose grid, with `late`, continues from the first point at or
/// past `late.from` in steps of `late.dt`: `t_k = t0 + k dt` up to there,
/// then `t_K + m late.dt` (the last point at or just past `t_end`).
#[allow(clippy::too_many_arguments)]
pub fn run_late<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    method: MethodKind,
    t0: f64,
    y0: SVector<f64, N>,
    dt: f64,
    late: Option<LateStep>,
    t_end: f64,
    tol: Tolerances,
    mut observe: impl FnMut(&Point<N, S::Aux>) -> Control,
) -> (End, Point<N, S::Aux>, StepStats) {
    let mut integ = make(method, sys, t0, y0, tol);
    let late = late.filter(|l| l.dt > 0.0 && l.from < t_end && method == MethodKind::Rk4);
    let n = match late {
        Some(l) => grid_steps(t0, l.from.max(t0), dt),
        None => grid_steps(t0, t_end, dt),
    };
    let mut last = *integ.current();
    if observe(&last) == Control::Stop {
        return (End::Stopped, last, integ.stats());
    }
    let grid = (1..=n).map(|k| t0 + k as f64 * dt);
    let t_k = if n == 0 { t0 } else { t0 + n as f64 * dt };
    let later = late.into_iter().flat_map(|l| {
        let m = grid_steps(t_k, t_end, l.dt);
        (1..=m).map(move |j| t_k + j as f64 * l.dt)
    });
    for t in grid.chain(later) {
        match integ.advance(sys, t) {
            Ok(p) => {
                last = p;
                if observe(&p) == Control::Stop {
                    return (End::Stopped, last, integ.stats());
                }
            }
            Err(f) => return (End::Failed(f), last, integ.stats()),
        }
    }
    (End::EndTime, last, integ.stats())
}

/// Number of grid steps of size `dt` from `t0` to `t_end` (see
/// [`crate::config::grid_step_count`], the one rule for it).
pub fn grid_steps(t0: f64, t_end: f64, dt: f64) -> u64 {
    crate::config::grid_step_count(t0, t_end, dt) as u64
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// Harmonic oscillator: y = (cos t, −sin t).
    struct Osc;
    impl OdeSystem<2> for Osc {
        type Aux = ();
        fn eval(&self, _t: f64, y: &SVector<f64, 2>) -> (SVector<f64, 2>, ()) {
            (Vector2::new(y[1], -y[0]), ())
        }
    }

    fn err_at(method: MethodKind, dt: f64) -> f64 {
        let tol = Tolerances {
            rtol: 1e-12,
            atol: 1e-14,
        };
        let (_, p, _) = run(
            &mut Osc,
            method,
            0.0,
            Vector2::new(1.0, 0.0),
            dt,
            5.0,
            tol,
            |_| Control::Continue,
        );
        (p.y - Vector2::new(5f64.cos(), -5f64.sin())).norm()
    }

    /// A run whose step grows at `t = 2` is the run to 2 at the first step
    /// continued from its end point at the second, bit for bit (a second
    /// method: two plain runs, here); its error lies between those of
    /// the two steps throughout.
    #[test]
    fn a_late_step_continues_the_grid_from_where_it_takes_over() {
        let tol = Tolerances {
            rtol: 1e-12,
            atol: 1e-14,
        };
        let late = LateStep {
            from: 2.0,
            dt: 0.02,
        };
        let mut seen = Vec::new();
        let (_, p, stats) = run_late(
            &mut Osc,
            MethodKind::Rk4,
            0.0,
            Vector2::new(1.0, 0.0),
            0.01,
            Some(late),
            5.0,
            tol,
            |q| {
                seen.push(q.t);
                Control::Continue
            },
        );
        let (_, mid, _) = run(
            &mut Osc,
            MethodKind::Rk4,
            0.0,
            Vector2::new(1.0, 0.0),
            0.01,
            2.0,
            tol,
            |_| Control::Continue,
        );
        let (_, two, _) = run(
            &mut Osc,
            MethodKind::Rk4,
            mid.t,
            mid.y,
            0.02,
            5.0,
            tol,
            |_| Control::Continue,
        );
        assert_eq!(p.y, two.y);
        assert_eq!(p.t, two.t);
        assert_eq!(stats.steps, 200 + 150);
        assert_eq!(seen.len(), 1 + 350);
        assert!((seen[200] - 2.0).abs() < 1e-12 && (seen[201] - 2.02).abs() < 1e-12);
        let exact = Vector2::new(5f64.cos(), -5f64.sin());
        let e = (p.y - exact).norm();
        assert!(err_at(MethodKind::Rk4, 0.01) < e && e < err_at(MethodKind::Rk4, 0.02));
        // Ignored where it cannot apply: a multistep method keeps its step.
        let (_, ab, _) = run_late(
            &mut Osc,
            MethodKind::Ab4,
            0.0,
            Vector2::new(1.0, 0.0),
            0.01,
            Some(late),
            5.0,
            tol,
            |_| Control::Continue,
        );
        let (_, ab_plain, _) = run(
            &mut Osc,
            MethodKind::Ab4,
            0.0,
            Vector2::new(1.0, 0.0),
            0.01,
            5.0,
            tol,
            |_| Control::Continue,
        );
        assert_eq!(ab.y, ab_plain.y);
    }

    #[test]
    fn fixed_step_orders_on_the_oscillator() {
        for (m, order) in [
            (MethodKind::Rk4, 4.0),
            (MethodKind::Ab4, 4.0),
            (MethodKind::Dp5, 5.0),
        ] {
            let e1 = err_at(m, 0.05);
            let e2 = err_at(m, 0.025);
            let p = (e1 / e2).log2();
            assert!((p - order).abs() < 0.3, "{m:?}: order {p}");
        }
    }

    #[test]
    fn adaptive_dense_output_is_accurate() {
        let tol = Tolerances {
            rtol: 1e-10,
            atol: 1e-12,
        };
        let mut worst: f64 = 0.0;
        let (end, _, stats) = run(
            &mut Osc,
            MethodKind::Adaptive,
            0.0,
            Vector2::new(1.0, 0.0),
            0.037,
            20.0,
            tol,
            |p| {
                worst = worst.max((p.y - Vector2::new(p.t.cos(), -p.t.sin())).norm());
                Control::Continue
            },
        );
        assert_eq!(end, End::EndTime);
        assert!(worst < 1e-8, "{worst}");
        assert!(stats.steps < 2000, "{stats:?}");
    }

    #[test]
    fn non_finite_state_is_reported() {
        struct Blow;
        impl OdeSystem<1> for Blow {
            type Aux = ();
            fn eval(&self, _t: f64, y: &SVector<f64, 1>) -> (SVector<f64, 1>, ()) {
                (y.map(|v| v * v * 1e10), ())
            }
        }
        let tol = Tolerances {
            rtol: 1e-6,
            atol: 1e-9,
        };
        let y0 = SVector::<f64, 1>::new(1.0);
        for m in [
            MethodKind::Ab4,
            MethodKind::Rk4,
            MethodKind::Dp5,
            MethodKind::Adaptive,
        ] {
            let (end, last, _) = run(&mut Blow, m, 0.0, y0, 0.1, 10.0, tol, |_| Control::Continue);
            assert!(matches!(end, End::Failed(_)), "{m:?}: {end:?}");
            assert!(last.y[0].is_finite());
        }
    }

    #[test]
    fn grid_steps_rounds_multiples() {
        assert_eq!(grid_steps(0.0, 60.0, 0.01), 6000);
        assert_eq!(grid_steps(0.0, 10.0, 0.0025), 4000);
        assert_eq!(grid_steps(0.0, 1.0, 0.3), 4);
    }
}
