//! The Runge–Kutta family at fixed step: classical RK4, and the 4-step
//! Adams–Bashforth method it starts.

use super::{finite, start, Failure, Integrator, OdeSystem, Point, StepStats};
use nalgebra::SVector;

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
