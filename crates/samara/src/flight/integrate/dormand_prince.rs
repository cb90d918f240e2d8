//! Dormand–Prince 5(4): its fifth-order solution at fixed step (`dp5`),
//! and with error control and 4th-order dense output (`adaptive`).

use super::{finite, start, Failure, Integrator, OdeSystem, Point, StepStats, Tolerances};
use nalgebra::SVector;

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
