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

mod dormand_prince;
mod rk;

pub use dormand_prince::{Adaptive, Dp5Fixed};
pub use rk::{Ab4, Rk4};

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

    const TOL: Tolerances = Tolerances {
        rtol: 1e-12,
        atol: 1e-14,
    };

    /// The oscillator from `(t0, y0)` to `t_end`: the last point, the
    /// step count and the times observed.
    fn osc(
        method: MethodKind,
        (t0, y0): (f64, SVector<f64, 2>),
        dt: f64,
        late: Option<LateStep>,
        t_end: f64,
    ) -> (Point<2, ()>, u64, Vec<f64>) {
        let mut seen = Vec::new();
        let (_, p, stats) = run_late(&mut Osc, method, t0, y0, dt, late, t_end, TOL, |q| {
            seen.push(q.t);
            Control::Continue
        });
        (p, stats.steps, seen)
    }

    const START: (f64, SVector<f64, 2>) = (0.0, SVector::<f64, 2>::new(1.0, 0.0));

    fn err_at(method: MethodKind, dt: f64) -> f64 {
        let (p, _, _) = osc(method, START, dt, None, 5.0);
        (p.y - Vector2::new(5f64.cos(), -5f64.sin())).norm()
    }

    /// A run whose step grows at `t = 2` is the run to 2 at the first step
    /// continued from its end point at the second, bit for bit (a second
    /// method: two plain runs, here); its error lies between those of
    /// the two steps throughout.
    #[test]
    fn a_late_step_continues_the_grid_from_where_it_takes_over() {
        let late = Some(LateStep {
            from: 2.0,
            dt: 0.02,
        });
        let (p, steps, seen) = osc(MethodKind::Rk4, START, 0.01, late, 5.0);
        let (mid, _, _) = osc(MethodKind::Rk4, START, 0.01, None, 2.0);
        let (two, _, _) = osc(MethodKind::Rk4, (mid.t, mid.y), 0.02, None, 5.0);
        assert_eq!(p.y, two.y);
        assert_eq!(p.t, two.t);
        assert_eq!(steps, 200 + 150);
        assert_eq!(seen.len(), 1 + 350);
        assert!((seen[200] - 2.0).abs() < 1e-12 && (seen[201] - 2.02).abs() < 1e-12);
        let exact = Vector2::new(5f64.cos(), -5f64.sin());
        let e = (p.y - exact).norm();
        assert!(err_at(MethodKind::Rk4, 0.01) < e && e < err_at(MethodKind::Rk4, 0.02));
        // Ignored where it cannot apply: a multistep method keeps its step.
        let (ab, _, _) = osc(MethodKind::Ab4, START, 0.01, late, 5.0);
        let (ab_plain, _, _) = osc(MethodKind::Ab4, START, 0.01, None, 5.0);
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
